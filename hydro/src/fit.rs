//! The radiation memory of the Cummins equation as a state-space system, fitted in the
//! frequency domain.
//!
//! The convolution `∫₀ᵗ K(t − τ) θ̇(τ) dτ`, `K(t) = (2/π) ∫₀^∞ B(ω) cos ωt dω`, has the
//! transfer function `K̂(iω) = B(ω) + iω (A(ω) − A∞)` from θ̇ to the moment. It is fitted
//! by a rational function of s in pole–residue form,
//!
//! ```text
//! K̂(s) ≈ Σ_k r_k / (s − p_k)      (complex poles in conjugate pairs, strictly proper)
//! ```
//!
//! by vector fitting (Gustavsen & Semlyen, IEEE Trans. Power Delivery 14(3), 1999): a
//! linear least-squares problem for the zeros of a weighting function σ(s), whose zeros
//! become the next poles (the eigenvalues of `A − b c̃ᵀ`), repeated until the poles
//! settle, then a last least-squares problem for the residues. Poles that come out in the
//! right half-plane are reflected into the left one each iteration (Gustavsen's rule), so
//! the fit is **stable by construction**. The equations of the real and imaginary parts
//! are weighted by the scales of B and of A − A∞ (the imaginary part divided by ω), so
//! that the fit serves the two R² it is judged by. faer does the least squares
//! (column-pivoted QR) and the eigenvalues.
//!
//! Written here because no maintained Rust crate does vector fitting or any rational fit
//! of frequency responses (Python has `scikit-rf`'s and `vectfit`, MATLAB the original);
//! the linear algebra under it is faer's.
//!
//! The result is realised as a real state space `ẋ = A_r x + B_r θ̇`, `M = C_r x`, with
//! A_r block diagonal: a 1 × 1 block `[p]` for a real pole, `[[σ, β], [−β, σ]]` for a pair
//! σ ± iβ, B_r = 1 or [2, 0] and C_r = r or [Re r, Im r] ([`StateSpace`]).

use faer::linalg::solvers::SolveLstsq;
use faer::{Mat, c64};

/// The frequency response of one entry of the radiation data: `B(ω)` and `A(ω) − A∞`
/// at increasing frequencies ω (rad/s).
#[derive(Clone, Copy, Debug)]
pub struct RadiationResponse<'a> {
    /// ω, rad/s, increasing, > 0.
    pub omega: &'a [f64],
    /// B(ω).
    pub damping: &'a [f64],
    /// A(ω) − A∞.
    pub added_mass: &'a [f64],
}

impl RadiationResponse<'_> {
    /// K̂(iω_k) = B + iω (A − A∞).
    fn response(&self, k: usize) -> c64 {
        c64::new(self.damping[k], self.omega[k] * self.added_mass[k])
    }
}

/// How to fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// The R² the fit must reach on B(ω) and on A(ω) − A∞ (0.99).
    pub target_r2: f64,
    /// The largest order (number of states) tried (24); orders 2, 4, … are tried in turn.
    pub max_order: usize,
    /// Vector-fitting iterations per order (30; they stop early when the poles settle).
    pub iterations: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            target_r2: 0.99,
            max_order: 24,
            iterations: 30,
        }
    }
}

/// A pole of the fit: real, or one of a conjugate pair (stored with Im > 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pole {
    /// A real pole p < 0 with its real residue.
    Real { pole: f64, residue: f64 },
    /// The pair σ ± iβ (σ < 0, β > 0), residues r and r̄.
    Pair { pole: c64, residue: c64 },
}

impl Pole {
    /// The number of states it takes: 1 or 2.
    pub fn states(&self) -> usize {
        match self {
            Pole::Real { .. } => 1,
            Pole::Pair { .. } => 2,
        }
    }

    /// Its contribution to K̂(s).
    pub fn eval(&self, s: c64) -> c64 {
        match *self {
            Pole::Real { pole, residue } => c64::new(residue, 0.0) / (s - pole),
            Pole::Pair { pole, residue } => {
                residue / (s - pole) + residue.conj() / (s - pole.conj())
            }
        }
    }

    fn real_part(&self) -> f64 {
        match *self {
            Pole::Real { pole, .. } => pole,
            Pole::Pair { pole, .. } => pole.re,
        }
    }
}

/// A fitted radiation model: its poles and residues, and how well it fits.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiationFit {
    /// The poles (every real part < 0) with their residues.
    pub poles: Vec<Pole>,
    /// R² of Re K̂(iω) against B(ω) over the data.
    pub r2_damping: f64,
    /// R² of Im K̂(iω)/ω against A(ω) − A∞ over the data.
    pub r2_added_mass: f64,
}

impl RadiationFit {
    /// The number of states (the order of the fit).
    pub fn order(&self) -> usize {
        self.poles.iter().map(Pole::states).sum()
    }

    /// K̂(s) of the fit.
    pub fn eval(&self, s: c64) -> c64 {
        self.poles.iter().map(|p| p.eval(s)).sum()
    }

    /// Whether every pole is in the open left half-plane.
    pub fn is_stable(&self) -> bool {
        self.poles.iter().all(|p| p.real_part() < 0.0)
    }

    /// The real state-space realisation.
    pub fn state_space(&self) -> StateSpace {
        StateSpace {
            blocks: self
                .poles
                .iter()
                .map(|p| match *p {
                    Pole::Real { pole, residue } => Block::Real {
                        a: pole,
                        c: residue,
                    },
                    Pole::Pair { pole, residue } => Block::Pair {
                        sigma: pole.re,
                        beta: pole.im,
                        c: [residue.re, residue.im],
                    },
                })
                .collect(),
        }
    }
}

/// One block of a block-diagonal realisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Block {
    /// `ẋ = a x + u`, output `c x`.
    Real { a: f64, c: f64 },
    /// `ẋ = [[σ, β], [−β, σ]] x + [2, 0] u`, output `c · x`.
    Pair { sigma: f64, beta: f64, c: [f64; 2] },
}

/// `ẋ = A_r x + B_r u`, `y = C_r x` with A_r block diagonal: the radiation memory of one
/// entry, input the rotation rate θ̇ (rad/s), output the moment (N m) that the Cummins
/// equation subtracts.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// The blocks, in state order.
    pub blocks: Vec<Block>,
}

impl StateSpace {
    /// The number of states.
    pub fn states(&self) -> usize {
        self.blocks
            .iter()
            .map(|b| match b {
                Block::Real { .. } => 1,
                Block::Pair { .. } => 2,
            })
            .sum()
    }

    /// ẋ into `dx` for the state `x` and input `u`; returns the output `C_r x`.
    #[inline]
    pub fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) -> f64 {
        let mut y = 0.0;
        let mut i = 0;
        for b in &self.blocks {
            match *b {
                Block::Real { a, c } => {
                    dx[i] = a * x[i] + u;
                    y += c * x[i];
                    i += 1;
                }
                Block::Pair { sigma, beta, c } => {
                    let (x0, x1) = (x[i], x[i + 1]);
                    dx[i] = sigma * x0 + beta * x1 + 2.0 * u;
                    dx[i + 1] = -beta * x0 + sigma * x1;
                    y += c[0] * x0 + c[1] * x1;
                    i += 2;
                }
            }
        }
        y
    }

    /// The output `C_r x` alone.
    #[inline]
    pub fn output(&self, x: &[f64]) -> f64 {
        let mut y = 0.0;
        let mut i = 0;
        for b in &self.blocks {
            match *b {
                Block::Real { c, .. } => {
                    y += c * x[i];
                    i += 1;
                }
                Block::Pair { c, .. } => {
                    y += c[0] * x[i] + c[1] * x[i + 1];
                    i += 2;
                }
            }
        }
        y
    }

    /// The transfer function `C_r (sI − A_r)⁻¹ B_r` at s, block by block.
    pub fn eval(&self, s: c64) -> c64 {
        self.blocks
            .iter()
            .map(|b| match *b {
                Block::Real { a, c } => c64::new(c, 0.0) / (s - a),
                Block::Pair { sigma, beta, c } => {
                    let d = s - sigma;
                    let det = d * d + beta * beta;
                    (c64::new(c[0], 0.0) * d - c[1] * beta) * 2.0 / det
                }
            })
            .sum()
    }
}

/// Why a fit failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Too few frequencies, or data that is not finite.
    #[error("{0}")]
    Data(String),
    /// No order up to the maximum reached the target.
    #[error(
        "expected a fit with R² ≥ {target} on B(ω) and on A(ω) − A∞ at an order ≤ {max_order}, found at best R² = {r2_damping:.4} and {r2_added_mass:.4} (order {order})"
    )]
    Target {
        target: f64,
        max_order: usize,
        order: usize,
        r2_damping: f64,
        r2_added_mass: f64,
    },
}

/// Fits the lowest even order that reaches `opts.target_r2` on both B and A − A∞.
///
/// # Errors
/// Fewer than 4 frequencies or non-finite data; no order up to `opts.max_order`
/// reaches the target ([`FitError::Target`], with the best found).
pub fn fit(data: &RadiationResponse<'_>, opts: &FitOptions) -> Result<RadiationFit, FitError> {
    check_data(data)?;
    let mut best: Option<RadiationFit> = None;
    for order in (2..=opts.max_order).step_by(2) {
        if order > data.omega.len() {
            break;
        }
        let f = fit_order(data, order, opts.iterations);
        if f.r2_damping >= opts.target_r2 && f.r2_added_mass >= opts.target_r2 {
            return Ok(f);
        }
        let score = |f: &RadiationFit| f.r2_damping.min(f.r2_added_mass);
        if best.as_ref().is_none_or(|b| score(&f) > score(b)) {
            best = Some(f);
        }
    }
    let b = best.expect("order 2 is always tried");
    Err(FitError::Target {
        target: opts.target_r2,
        max_order: opts.max_order,
        order: b.order(),
        r2_damping: b.r2_damping,
        r2_added_mass: b.r2_added_mass,
    })
}

fn check_data(data: &RadiationResponse<'_>) -> Result<(), FitError> {
    let n = data.omega.len();
    if n < 4 || data.damping.len() != n || data.added_mass.len() != n {
        return Err(FitError::Data(format!(
            "expected at least 4 frequencies with B and A − A∞ at each, found {n}, {} and {}",
            data.damping.len(),
            data.added_mass.len()
        )));
    }
    let increasing = data.omega.windows(2).all(|w| w[1] > w[0]) && data.omega[0] > 0.0;
    let finite = data
        .omega
        .iter()
        .chain(data.damping)
        .chain(data.added_mass)
        .all(|v| v.is_finite());
    if !increasing || !finite {
        return Err(FitError::Data(
            "expected finite data at positive, strictly increasing frequencies".into(),
        ));
    }
    Ok(())
}

/// Vector fitting at one order (even): pairs of starting poles spread over the data's
/// band, the pole relocation iterated, the residues last.
pub fn fit_order(data: &RadiationResponse<'_>, order: usize, iterations: usize) -> RadiationFit {
    let w = Weights::of(data);
    let (lo, hi) = (data.omega[0], data.omega[data.omega.len() - 1]);
    let pairs = order / 2;
    let mut poles: Vec<Pole> = (0..pairs)
        .map(|k| {
            let beta = lo + (hi - lo) * (k as f64 + 0.5) / pairs as f64;
            Pole::Pair {
                pole: c64::new(-beta / 100.0, beta),
                residue: c64::new(0.0, 0.0),
            }
        })
        .collect();
    for _ in 0..iterations {
        let next = relocate(data, &w, &poles);
        let settled = max_change(&poles, &next) < 1e-10;
        poles = next;
        if settled {
            break;
        }
    }
    let poles = residues(data, &w, &poles);
    let mut f = RadiationFit {
        poles,
        r2_damping: 0.0,
        r2_added_mass: 0.0,
    };
    (f.r2_damping, f.r2_added_mass) = r_squared(data, &f);
    f
}

/// R² of the fit against B and A − A∞.
pub fn r_squared(data: &RadiationResponse<'_>, f: &RadiationFit) -> (f64, f64) {
    let fitted: Vec<c64> = data
        .omega
        .iter()
        .map(|&w| f.eval(c64::new(0.0, w)))
        .collect();
    let b: Vec<f64> = fitted.iter().map(|z| z.re).collect();
    let a: Vec<f64> = fitted
        .iter()
        .zip(data.omega)
        .map(|(z, w)| z.im / w)
        .collect();
    (r2(data.damping, &b), r2(data.added_mass, &a))
}

/// The coefficient of determination 1 − SS_res/SS_tot.
pub fn r2(data: &[f64], fit: &[f64]) -> f64 {
    let mean = data.iter().sum::<f64>() / data.len() as f64;
    let ss_tot: f64 = data.iter().map(|y| (y - mean).powi(2)).sum();
    let ss_res: f64 = data.iter().zip(fit).map(|(y, f)| (y - f).powi(2)).sum();
    if ss_tot == 0.0 {
        return if ss_res == 0.0 {
            1.0
        } else {
            f64::NEG_INFINITY
        };
    }
    1.0 - ss_res / ss_tot
}

/// The row weights of the real and imaginary equations: 1/scale(B) and
/// 1/(ω scale(A − A∞)), the scales root-mean-square values.
struct Weights {
    re: f64,
    im: Vec<f64>,
}

impl Weights {
    fn of(data: &RadiationResponse<'_>) -> Self {
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let positive = |x: f64, other: f64| {
            if x > 0.0 {
                x
            } else if other > 0.0 {
                other
            } else {
                1.0
            }
        };
        let (sb, sa) = (rms(data.damping), rms(data.added_mass));
        let (sb, sa) = (positive(sb, sa), positive(sa, sb));
        Self {
            re: 1.0 / sb,
            im: data.omega.iter().map(|w| 1.0 / (w * sa)).collect(),
        }
    }
}

/// The real basis functions of the poles at s: one for a real pole, two for a pair
/// (`1/(s−p) + 1/(s−p̄)` and `i/(s−p) − i/(s−p̄)`).
fn basis(poles: &[Pole], s: c64) -> Vec<c64> {
    let mut out = Vec::with_capacity(2 * poles.len());
    for p in poles {
        match *p {
            Pole::Real { pole, .. } => out.push(c64::new(1.0, 0.0) / (s - pole)),
            Pole::Pair { pole, .. } => {
                let (a, b) = (
                    c64::new(1.0, 0.0) / (s - pole),
                    c64::new(1.0, 0.0) / (s - pole.conj()),
                );
                out.push(a + b);
                out.push(c64::new(0.0, 1.0) * (a - b));
            }
        }
    }
    out
}

/// Least squares `M x ≈ rhs` (column-pivoted QR), columns scaled to unit norm first.
fn least_squares(m: &Mat<f64>, rhs: &[f64]) -> Vec<f64> {
    let (rows, cols) = (m.nrows(), m.ncols());
    let scale: Vec<f64> = (0..cols)
        .map(|j| {
            let n = (0..rows).map(|i| m[(i, j)].powi(2)).sum::<f64>().sqrt();
            if n > 0.0 { 1.0 / n } else { 1.0 }
        })
        .collect();
    let scaled = Mat::from_fn(rows, cols, |i, j| m[(i, j)] * scale[j]);
    let b = Mat::from_fn(rows, 1, |i, _| rhs[i]);
    let x = scaled.col_piv_qr().solve_lstsq(&b);
    (0..cols).map(|j| x[(j, 0)] * scale[j]).collect()
}

/// One pole relocation: solve `Σ c φ − H Σ c̃ φ ≈ H` for c and c̃, then the zeros of
/// σ = 1 + Σ c̃ φ, reflected into the left half-plane.
fn relocate(data: &RadiationResponse<'_>, w: &Weights, poles: &[Pole]) -> Vec<Pole> {
    let n = poles.iter().map(Pole::states).sum::<usize>();
    let k = data.omega.len();
    let mut m = Mat::<f64>::zeros(2 * k, 2 * n);
    let mut rhs = vec![0.0; 2 * k];
    for i in 0..k {
        let s = c64::new(0.0, data.omega[i]);
        let h = data.response(i);
        let phi = basis(poles, s);
        for (j, f) in phi.iter().enumerate() {
            let g = -h * f;
            m[(2 * i, j)] = w.re * f.re;
            m[(2 * i + 1, j)] = w.im[i] * f.im;
            m[(2 * i, n + j)] = w.re * g.re;
            m[(2 * i + 1, n + j)] = w.im[i] * g.im;
        }
        rhs[2 * i] = w.re * h.re;
        rhs[2 * i + 1] = w.im[i] * h.im;
    }
    let x = least_squares(&m, &rhs);
    let c_tilde = &x[n..];
    // Zeros of σ: the eigenvalues of A − b c̃ᵀ in the real block realisation.
    let (a, b) = realisation(poles);
    let z = Mat::from_fn(n, n, |i, j| a[i * n + j] - b[i] * c_tilde[j]);
    let eig = z.eigenvalues().unwrap_or_default();
    if eig.len() != n || eig.iter().any(|e| !e.re.is_finite() || !e.im.is_finite()) {
        return poles.to_vec();
    }
    to_poles(&eig)
}

/// A (row-major n × n) and b of the real block realisation of the basis.
fn realisation(poles: &[Pole]) -> (Vec<f64>, Vec<f64>) {
    let n = poles.iter().map(Pole::states).sum::<usize>();
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n];
    let mut i = 0;
    for p in poles {
        match *p {
            Pole::Real { pole, .. } => {
                a[i * n + i] = pole;
                b[i] = 1.0;
                i += 1;
            }
            Pole::Pair { pole, .. } => {
                a[i * n + i] = pole.re;
                a[i * n + i + 1] = pole.im;
                a[(i + 1) * n + i] = -pole.im;
                a[(i + 1) * n + i + 1] = pole.re;
                b[i] = 2.0;
                i += 2;
            }
        }
    }
    (a, b)
}

/// Eigenvalues as poles: pairs (kept once, Im > 0) and reals, each reflected into the
/// open left half-plane (a pole on the imaginary axis is moved to −1e-6 |p|).
fn to_poles(eig: &[c64]) -> Vec<Pole> {
    let left = |re: f64, m: f64| {
        if re < 0.0 {
            re
        } else if re > 0.0 {
            -re
        } else {
            -1e-6 * m.max(1e-12)
        }
    };
    let mut out = Vec::new();
    for e in eig {
        let m = e.norm();
        if e.im.abs() <= 1e-9 * m {
            out.push(Pole::Real {
                pole: left(e.re, m),
                residue: 0.0,
            });
        } else if e.im > 0.0 {
            out.push(Pole::Pair {
                pole: c64::new(left(e.re, m), e.im),
                residue: c64::new(0.0, 0.0),
            });
        }
    }
    out.sort_by(|a, b| pole_key(a).total_cmp(&pole_key(b)));
    out
}

fn pole_key(p: &Pole) -> f64 {
    match *p {
        Pole::Real { pole, .. } => pole.abs(),
        Pole::Pair { pole, .. } => pole.norm(),
    }
}

/// The largest relative change of the poles between iterations (∞ if their structure
/// changed).
fn max_change(a: &[Pole], b: &[Pole]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.iter()
        .zip(b)
        .map(|(p, q)| match (*p, *q) {
            (Pole::Real { pole: x, .. }, Pole::Real { pole: y, .. }) => {
                (x - y).abs() / x.abs().max(y.abs())
            }
            (Pole::Pair { pole: x, .. }, Pole::Pair { pole: y, .. }) => {
                (x - y).norm() / x.norm().max(y.norm())
            }
            _ => f64::INFINITY,
        })
        .fold(0.0, f64::max)
}

/// The residues at fixed poles: `Σ c φ ≈ H`, weighted.
fn residues(data: &RadiationResponse<'_>, w: &Weights, poles: &[Pole]) -> Vec<Pole> {
    let n = poles.iter().map(Pole::states).sum::<usize>();
    let k = data.omega.len();
    let mut m = Mat::<f64>::zeros(2 * k, n);
    let mut rhs = vec![0.0; 2 * k];
    for i in 0..k {
        let s = c64::new(0.0, data.omega[i]);
        let h = data.response(i);
        for (j, f) in basis(poles, s).iter().enumerate() {
            m[(2 * i, j)] = w.re * f.re;
            m[(2 * i + 1, j)] = w.im[i] * f.im;
        }
        rhs[2 * i] = w.re * h.re;
        rhs[2 * i + 1] = w.im[i] * h.im;
    }
    let c = least_squares(&m, &rhs);
    let mut j = 0;
    poles
        .iter()
        .map(|p| match *p {
            Pole::Real { pole, .. } => {
                j += 1;
                Pole::Real {
                    pole,
                    residue: c[j - 1],
                }
            }
            Pole::Pair { pole, .. } => {
                j += 2;
                Pole::Pair {
                    pole,
                    residue: c64::new(c[j - 2], c[j - 1]),
                }
            }
        })
        .collect()
}
