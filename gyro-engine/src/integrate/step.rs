//! What an observer sees after every accepted step: the step's end points and a dense
//! (continuous) interpolant over it.

use std::cell::{Cell, RefCell};
use std::fmt;

/// One accepted step `[t_old, t_new]`, handed to the observer by reference.
///
/// Besides the end points it offers [`dense`](Step::dense), a continuous approximation of
/// the solution anywhere in the step: for [`Dop853`](super::Dop853) the order-7
/// interpolant of Hairer's `contd8`, for [`Rk4`](super::Rk4) the cubic Hermite
/// interpolant through the end values and derivatives, for [`Taylor`](super::Taylor) the
/// step's own Taylor polynomial.
///
/// The DOP853 interpolant needs three extra right-hand-side evaluations per step. They
/// are made on the first call to `dense`/`dense_derivative` in a step, and not at all
/// for steps in which the observer never asks, so an observer that only looks at the
/// end points costs nothing extra. They are counted in [`Stats::rhs_evals`](super::Stats).
pub struct Step<'a, const N: usize = 2> {
    /// Start of the step, s.
    pub t_old: f64,
    /// End of the step, s.
    pub t_new: f64,
    /// State at `t_old` (`[ε, ε̇]` for one coordinate).
    pub y_old: [f64; N],
    /// State at `t_new`.
    pub y_new: [f64; N],
    /// Right-hand side (time derivative of the state) at `t_old`.
    pub f_old: [f64; N],
    /// Right-hand side at `t_new`.
    pub f_new: [f64; N],
    /// Whether this is the last step of the integration (`t_new == t_end`).
    pub last: bool,
    /// The step size used in the stages (`t_new - t_old` up to rounding), s.
    pub(crate) h: f64,
    pub(crate) interp: Interp<'a, N>,
}

/// The method-specific part of the interpolant.
pub(crate) enum Interp<'a, const N: usize> {
    /// Cubic Hermite from the end values and derivatives.
    Hermite,
    /// Hairer's order-7 interpolant of DOP853: the cubic Hermite part plus four higher
    /// coefficients, which cost extra right-hand-side evaluations and so are made on the
    /// first call that needs them, by the method's own closure (so this module knows no
    /// method).
    Hairer {
        /// Makes `rcont5..rcont8`.
        make: RefCell<&'a mut dyn FnMut() -> [[f64; N]; 4]>,
        /// Right-hand-side evaluations one call of `make` costs.
        cost: u64,
        /// The coefficients, once made.
        high: Cell<Option<[[f64; N]; 4]>>,
    },
    /// The step's own Taylor polynomial `Σ c_k (t − t_old)^k` (the Taylor method's).
    Taylor {
        /// `c_0 … c_p`, normalised coefficients at `t_old`.
        coeffs: &'a [[f64; N]],
    },
}

impl<const N: usize> Step<'_, N> {
    /// The step size `t_new - t_old`, s.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The interpolated state at time `t`, meant for `t_old ≤ t ≤ t_new`
    /// (outside, the polynomial is extrapolated and quickly loses accuracy). It equals
    /// `y_old` at `t_old` and `y_new` at `t_new` (up to rounding).
    pub fn dense(&self, t: f64) -> [f64; N] {
        self.dense_both(t).0
    }

    /// The time derivative of the interpolant at `t` (one order less accurate than
    /// [`dense`](Step::dense)).
    pub fn dense_derivative(&self, t: f64) -> [f64; N] {
        self.dense_both(t).1
    }

    /// Interpolated state and its time derivative at `t`, from one evaluation.
    pub fn dense_both(&self, t: f64) -> ([f64; N], [f64; N]) {
        if let Interp::Taylor { coeffs } = &self.interp {
            return taylor_polynomial(coeffs, t - self.t_old);
        }
        let s = (t - self.t_old) / self.h;
        let mut c = [[0.0; N]; 8];
        c[..4].copy_from_slice(&self.hermite_coefficients());
        let n = match &self.interp {
            Interp::Hermite => 4,
            Interp::Hairer { .. } => {
                c[4..].copy_from_slice(&self.high_coefficients());
                8
            }
            Interp::Taylor { .. } => unreachable!("evaluated above"),
        };
        let (y, dy_ds) = eval_nested(&c[..n], s);
        (y, dy_ds.map(|d| d / self.h))
    }

    /// Hairer's `rcont1..rcont4`, which are the cubic Hermite interpolant.
    fn hermite_coefficients(&self) -> [[f64; N]; 4] {
        let h = self.h;
        let dy: [f64; N] = std::array::from_fn(|i| self.y_new[i] - self.y_old[i]);
        let bspl: [f64; N] = std::array::from_fn(|i| h * self.f_old[i] - dy[i]);
        let c3: [f64; N] = std::array::from_fn(|i| dy[i] - h * self.f_new[i] - bspl[i]);
        [self.y_old, dy, bspl, c3]
    }

    /// This step seen through the components `idx` of the state (a chosen coordinate's
    /// `[q_k, q̇_k]` of a multi-body run), shown to `f`. Its dense output is this step's,
    /// projected: the interpolant's coefficients are made at most once, in this step,
    /// and their evaluations counted here.
    pub fn project<const M: usize, R>(
        &self,
        idx: [usize; M],
        f: impl FnOnce(&Step<'_, M>) -> R,
    ) -> R {
        let pick = |v: &[f64; N]| idx.map(|i| v[i]);
        let mut make = || self.high_coefficients().map(|c| pick(&c));
        let mut taylor = [[0.0; M]; crate::series::MAX_ORDER + 1];
        let interp = match &self.interp {
            Interp::Hermite => Interp::Hermite,
            Interp::Taylor { coeffs } => {
                for (p, c) in taylor.iter_mut().zip(coeffs.iter()) {
                    *p = pick(c);
                }
                Interp::Taylor {
                    coeffs: &taylor[..coeffs.len()],
                }
            }
            Interp::Hairer { .. } => Interp::Hairer {
                make: RefCell::new(&mut make),
                // Counted by this step, whose coefficients `make` fills.
                cost: 0,
                high: Cell::new(None),
            },
        };
        let step = Step {
            t_old: self.t_old,
            t_new: self.t_new,
            y_old: pick(&self.y_old),
            y_new: pick(&self.y_new),
            f_old: pick(&self.f_old),
            f_new: pick(&self.f_new),
            last: self.last,
            h: self.h,
            interp,
        };
        f(&step)
    }

    /// This step shown to `f` as an inner step of a longer run (`last` false), with the
    /// same end points and dense output: a switched run (`simulate::run_switched`) is a
    /// chain of integrations, and only the chain's last step is the run's last.
    pub(crate) fn as_inner<R>(&self, f: impl FnOnce(&Step<'_, N>) -> R) -> R {
        let mut make = || self.high_coefficients();
        let interp = match &self.interp {
            Interp::Hermite => Interp::Hermite,
            Interp::Hairer { .. } => Interp::Hairer {
                make: RefCell::new(&mut make),
                // Counted by this step, whose coefficients `make` fills.
                cost: 0,
                high: Cell::new(None),
            },
            Interp::Taylor { coeffs } => Interp::Taylor { coeffs },
        };
        let step = Step {
            t_old: self.t_old,
            t_new: self.t_new,
            y_old: self.y_old,
            y_new: self.y_new,
            f_old: self.f_old,
            f_new: self.f_new,
            last: false,
            h: self.h,
            interp,
        };
        f(&step)
    }

    /// Hairer's `rcont5..rcont8`, made on first use (DOP853 only).
    fn high_coefficients(&self) -> [[f64; N]; 4] {
        match &self.interp {
            Interp::Hermite | Interp::Taylor { .. } => [[0.0; N]; 4],
            Interp::Hairer { make, high, .. } => match high.get() {
                Some(h) => h,
                None => {
                    let h = (make.borrow_mut())();
                    high.set(Some(h));
                    h
                }
            },
        }
    }

    /// Right-hand-side evaluations made for the dense output of this step.
    pub(crate) fn dense_evals(&self) -> u64 {
        match &self.interp {
            Interp::Hairer { cost, high, .. } if high.get().is_some() => *cost,
            _ => 0,
        }
    }
}

impl<const N: usize> fmt::Debug for Step<'_, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Step")
            .field("t_old", &self.t_old)
            .field("t_new", &self.t_new)
            .field("y_old", &self.y_old)
            .field("y_new", &self.y_new)
            .field("last", &self.last)
            .finish_non_exhaustive()
    }
}

/// The polynomial `Σ c_k τ^k` and its derivative in τ, by Horner's rule.
#[inline]
pub(crate) fn taylor_polynomial<const N: usize>(c: &[[f64; N]], tau: f64) -> ([f64; N], [f64; N]) {
    let n = c.len();
    let mut p = c[n - 1];
    let mut dp = [0.0; N];
    for k in (0..n - 1).rev() {
        for j in 0..N {
            dp[j] = p[j] + tau * dp[j];
            p[j] = c[k][j] + tau * p[j];
        }
    }
    (p, dp)
}

/// Evaluates `c0 + s(c1 + s1(c2 + s(c3 + s1(c4 + …))))` with `s1 = 1 - s`, the form of
/// Hairer's dense output, and its derivative with respect to `s`.
#[inline]
fn eval_nested<const N: usize>(c: &[[f64; N]], s: f64) -> ([f64; N], [f64; N]) {
    let s1 = 1.0 - s;
    let n = c.len();
    let mut p = c[n - 1];
    let mut dp = [0.0; N];
    // Between c_i and c_{i+1} stands s1 for odd i, s for even i.
    for i in (1..n - 1).rev() {
        let (f, df) = if i % 2 == 1 { (s1, -1.0) } else { (s, 1.0) };
        for j in 0..N {
            dp[j] = df * p[j] + f * dp[j];
            p[j] = c[i][j] + f * p[j];
        }
    }
    (
        std::array::from_fn(|j| c[0][j] + s * p[j]),
        std::array::from_fn(|j| p[j] + s * dp[j]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_derivative_matches_finite_difference() {
        let c: [[f64; 2]; 8] = [
            [0.3, -1.0],
            [1.5, 0.2],
            [-0.7, 2.0],
            [0.9, -0.4],
            [0.1, 0.3],
            [-2.0, 0.05],
            [0.6, -0.8],
            [1.1, 0.7],
        ];
        for n in [4, 8] {
            for &s in &[0.0, 0.13, 0.5, 0.77, 1.0] {
                let (_, d) = eval_nested(&c[..n], s);
                let e = 1e-6;
                let (yp, _) = eval_nested(&c[..n], s + e);
                let (ym, _) = eval_nested(&c[..n], s - e);
                for j in 0..2 {
                    let fd = (yp[j] - ym[j]) / (2.0 * e);
                    assert!(
                        (fd - d[j]).abs() < 1e-8,
                        "n={n} s={s} j={j}: {fd} vs {}",
                        d[j]
                    );
                }
            }
            // Ends: y(0) = c0, y(1) = c0 + c1.
            assert_eq!(eval_nested(&c[..n], 0.0).0, c[0]);
            let y1 = eval_nested(&c[..n], 1.0).0;
            assert!((y1[0] - (c[0][0] + c[1][0])).abs() < 1e-15);
        }
    }
}
