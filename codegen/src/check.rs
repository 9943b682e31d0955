//! Numeric cross-checks shared by the tests: random evaluation points and agreement.

use crate::expr::{Evaluator, ExprId};
use crate::mechanics::System;
use crate::mechanics::tree::TreeSystem;
use crate::models::tree::TreeDerivation;

/// A small deterministic generator (SplitMix64): test points must be reproducible
/// from a seed on every machine, and no crate is needed for that.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// Symbol values with the parameters at their spec values and random runtime inputs:
/// ε ∈ [−π, π], ε̇ ∈ [−3, 3], platform angles ∈ [−0.6, 0.6] rad, rates and
/// accelerations ∈ [−1.5, 1.5], c_PTO ∈ [0, 10⁴].
pub fn random_point(sys: &System, rng: &mut Rng) -> Vec<f64> {
    let mut v = sys.values();
    let mut set = |e: ExprId, x: f64| {
        if let Some(s) = sys.pool.as_symbol(e) {
            v[s.index()] = x;
        }
    };
    let pi = std::f64::consts::PI;
    set(sys.inputs.eps.angle, rng.uniform(-pi, pi));
    set(sys.inputs.eps.rate, rng.uniform(-3.0, 3.0));
    for c in sys.inputs.platform {
        set(c.angle, rng.uniform(-0.6, 0.6));
        set(c.rate, rng.uniform(-1.5, 1.5));
        set(c.accel, rng.uniform(-1.5, 1.5));
    }
    set(sys.inputs.c_pto, rng.uniform(0.0, 1e4));
    v
}

/// The worst relative difference between `a` and `b` over `n` random points, measured
/// against `max(|a|, |b|, floor, 10⁻³·max|a|)`, the maximum over all the points.
///
/// Why the last term: where the function crosses zero, its value is the small difference
/// of large terms, and two algebraically equal forms evaluated in floating point differ by
/// the rounding of those terms, not of their difference. Measuring against a thousandth of
/// the function's own range keeps the comparison about the expressions (as the branch-count
/// rule of the analyses does with its `10⁻³·max|p|`), instead of about how close a random
/// point fell to a root.
pub fn worst_relative_difference(
    sys: &System,
    a: ExprId,
    b: ExprId,
    n: usize,
    seed: u64,
    floor: f64,
) -> f64 {
    let ev = Evaluator::new(&sys.pool, &[a, b]);
    let mut rng = Rng::new(seed);
    let values: Vec<[f64; 2]> = (0..n)
        .map(|_| {
            let r = ev.eval(&random_point(sys, &mut rng));
            [r[0], r[1]]
        })
        .collect();
    let range = values.iter().fold(0.0f64, |m, r| m.max(r[0].abs()));
    let mut worst = 0.0f64;
    for r in values {
        let scale = r[0].abs().max(r[1].abs()).max(floor).max(1e-3 * range);
        let d = (r[0] - r[1]).abs() / scale;
        worst = if d.is_nan() {
            f64::INFINITY
        } else {
            worst.max(d)
        };
    }
    worst
}

/// A runtime point of a tree's equations, in the emitted functions' order: the state,
/// the platform motion (a free rotation's entries are ignored: they are coordinates),
/// and the loads.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TreePoint {
    pub q: Vec<f64>,
    pub q_dot: Vec<f64>,
    /// Angles, rates and accelerations of roll, pitch, yaw.
    pub motion: [[f64; 3]; 3],
    pub c_pto: Vec<f64>,
    pub wave: Vec<f64>,
    pub locked: Vec<f64>,
}

impl TreePoint {
    /// A random point: q ∈ [−π, π], q̇ ∈ [−2, 2], platform angles ∈ [−0.6, 0.6] rad, rates
    /// and accelerations ∈ [−1.5, 1.5], c_PTO ∈ [0, 10⁴], wave moments ∈ [−10⁵, 10⁵] N m,
    /// locked angles ∈ [−π, π].
    pub fn random(sys: &TreeSystem, rng: &mut Rng) -> TreePoint {
        let pi = std::f64::consts::PI;
        let n = sys.coordinates.len();
        let mut draw = |k: usize, lo: f64, hi: f64| (0..k).map(|_| rng.uniform(lo, hi)).collect();
        let q = draw(n, -pi, pi);
        let q_dot = draw(n, -2.0, 2.0);
        let angle: Vec<f64> = draw(3, -0.6, 0.6);
        let rate: Vec<f64> = draw(3, -1.5, 1.5);
        let accel: Vec<f64> = draw(3, -1.5, 1.5);
        let c_pto = draw(sys.joint_coordinates().count(), 0.0, 1e4);
        let wave = draw(sys.free_rotations().count(), -1e5, 1e5);
        let locked = draw(sys.locked_joints().count(), -pi, pi);
        let arr = |v: Vec<f64>| [v[0], v[1], v[2]];
        TreePoint {
            q,
            q_dot,
            motion: [arr(angle), arr(rate), arr(accel)],
            c_pto,
            wave,
            locked,
        }
    }

    /// The symbol values of `sys` at this point (parameters at their spec values).
    pub fn values(&self, sys: &TreeSystem) -> Vec<f64> {
        let mut v = sys.values();
        let mut set = |e: ExprId, x: f64| {
            if let Some(s) = sys.pool.as_symbol(e) {
                v[s.index()] = x;
            }
        };
        for (a, c) in sys.platform.iter().enumerate() {
            set(c.angle, self.motion[0][a]);
            set(c.rate, self.motion[1][a]);
            set(c.accel, self.motion[2][a]);
        }
        // After the platform's: a free rotation's symbols are coordinates.
        for (i, c) in sys.coordinates.iter().enumerate() {
            set(c.symbols.angle, self.q[i]);
            set(c.symbols.rate, self.q_dot[i]);
        }
        for (j, f) in sys.joint_coordinates().enumerate() {
            set(sys.frames[f].c_pto, self.c_pto[j]);
        }
        for (w, r) in sys.free_rotations().enumerate() {
            set(sys.wave[r.index()], self.wave[w]);
        }
        for (l, f) in sys.locked_joints().enumerate() {
            set(sys.frames[f].angle.angle, self.locked[l]);
        }
        v
    }

    /// The same loads, state and motion zero: the reduced models' expansion point.
    pub fn at_rest(&self) -> TreePoint {
        TreePoint {
            q: vec![0.0; self.q.len()],
            q_dot: vec![0.0; self.q_dot.len()],
            motion: [[0.0; 3]; 3],
            wave: vec![0.0; self.wave.len()],
            ..self.clone()
        }
    }
}

/// `x` with `M x = f` for a small dense M (row-major, n×n), by Gaussian elimination
/// with partial pivoting: an independent check of the emitted LDLᵀ.
pub fn solve_dense(m: &[f64], f: &[f64]) -> Vec<f64> {
    let n = f.len();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row = m[i * n..(i + 1) * n].to_vec();
            row.push(f[i]);
            row
        })
        .collect();
    for c in 0..n {
        let pivot = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, pivot);
        for r in c + 1..n {
            let factor = a[r][c] / a[c][c];
            let (above, below) = a.split_at_mut(r);
            for (x, y) in below[0][c..].iter_mut().zip(&above[c][c..]) {
                *x -= factor * y;
            }
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| a[i][k] * x[k]).sum();
        x[i] = (a[i][n] - s) / a[i][i];
    }
    x
}

/// A tree derivation evaluated numerically from its (unhoisted) expressions: what the
/// emitted code must reproduce.
pub struct TreeEvaluation {
    n: usize,
    /// M row-major and F.
    equations: Evaluator,
    /// The Jacobian's coefficients (`TreeJacobian::outputs`).
    jacobian: Evaluator,
    linear: Evaluator,
    mathieu: Evaluator,
    /// c, A, B of the linear model.
    matrices: Evaluator,
    /// The size of the excitation u.
    pub inputs: usize,
}

/// q̈ and the blocks of the Jacobian `[∂q̈/∂q, ∂q̈/∂q̇]` (`[block][i][k]`).
pub type JacobianValue = (Vec<f64>, [Vec<Vec<f64>>; 2]);

impl TreeEvaluation {
    pub fn new(d: &TreeDerivation) -> TreeEvaluation {
        let pool = &d.system.pool;
        let eq = &d.equations;
        let mut roots: Vec<ExprId> = eq.mass.iter().flatten().copied().collect();
        roots.extend(&eq.force);
        let r = &d.reduced;
        TreeEvaluation {
            n: d.n(),
            equations: Evaluator::new(pool, &roots),
            jacobian: Evaluator::new(pool, &d.jacobian.outputs),
            linear: Evaluator::new(pool, &r.linear.accelerations),
            mathieu: Evaluator::new(pool, &r.mathieu.accelerations),
            matrices: Evaluator::new(pool, &r.matrices.roots()),
            inputs: r.matrices.b.first().map_or(0, Vec::len),
        }
    }

    /// q̈ of the full model, by a dense solve of `M q̈ = F`.
    pub fn accelerations(&self, values: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mf = self.equations.eval(values);
        solve_dense(&mf[..n * n], &mf[n * n..])
    }

    /// q̈ and `∂q̈/∂q`, `∂q̈/∂q̇` from the symbolic coefficients: `M⁻¹(∂F/∂x − ∂M/∂x q̈)`.
    pub fn jacobian(&self, d: &TreeDerivation, values: &[f64]) -> JacobianValue {
        let n = self.n;
        let j = &d.jacobian;
        let c = self.jacobian.eval(values);
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..n {
                m[i * n + k] = c[j.mass_index(i, k)];
            }
        }
        let f: Vec<f64> = (0..n).map(|i| c[j.force_index(i)]).collect();
        let x = solve_dense(&m, &f);
        let column = |k: usize| {
            let rhs: Vec<f64> = (0..n)
                .map(|i| {
                    let dm: f64 = (0..n)
                        .map(|l| c[j.mass_derivative_index(i, l, k)] * x[l])
                        .sum();
                    c[j.force_derivative_index(i, k)] - dm
                })
                .collect();
            solve_dense(&m, &rhs)
        };
        let columns: Vec<Vec<f64>> = (0..2 * n).map(column).collect();
        let block = |b: usize| {
            (0..n)
                .map(|i| (0..n).map(|k| columns[b * n + k][i]).collect())
                .collect()
        };
        (x, [block(0), block(1)])
    }

    /// q̈ of the linear model.
    pub fn linear(&self, values: &[f64]) -> Vec<f64> {
        self.linear.eval(values)
    }

    /// q̈ of the Mathieu model.
    pub fn mathieu(&self, values: &[f64]) -> Vec<f64> {
        self.mathieu.eval(values)
    }

    /// The linear model's c (n), A (n rows of 2n) and B (n rows of `inputs`): the q̈ rows.
    pub fn matrices(&self, values: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let n = self.n;
        let v = self.matrices.eval(values);
        let c = v[..n].to_vec();
        let a = (0..n)
            .map(|i| v[n + i * 2 * n..n + (i + 1) * 2 * n].to_vec())
            .collect();
        let start = n + 2 * n * n;
        let u = self.inputs;
        let b = (0..n)
            .map(|i| v[start + i * u..start + (i + 1) * u].to_vec())
            .collect();
        (c, a, b)
    }
}
