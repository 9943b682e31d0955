//! An adaptive Taylor method for systems that supply their own series
//! ([`System::series`]): the generated series code of a model (generated/<spec>/taylor.rs)
//! with the excitation's and the PTO's series.
//!
//! Order and step follow Jorba & Zou (2005), as heyoka does: one order for the run,
//! `p = ⌈−ln(tol)/2 + 1⌉`, and at every step, from the last two coefficients' norms,
//!
//! ```text
//! ρ = min( (A/‖y_{p−1}‖)^{1/(p−1)}, (A/‖y_p‖)^{1/p} ),   h = ρ/e² · exp(−0.7/(p−1)),
//! ```
//!
//! with `A = ‖y‖∞` when `rtol·‖y‖∞ > atol` (relative control, `tol = rtol`) and `A = 1`
//! otherwise (absolute control, `tol = atol`); `‖·‖` is the max norm over the state.
//! No step is rejected. Each step is the polynomial `Σ y_k τ^k`, which is also the
//! dense output ([`Step::dense`]); steps end at the inputs' non-analytic points (a
//! chirp's ends), which the series report.

use super::step::{Interp, Step, taylor_polynomial};
use super::{IntegrateError, Observer, Outcome, Solver, System, error::num, finite};
use crate::series::{MAX_ORDER, Workspace};

/// The adaptive Taylor method (see the module doc). `Stats::rhs_evals` counts series
/// evaluations (one per step, each of `p` orders); `Stats::rejected` is always 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Taylor {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Budget of steps (10⁸ by default, as DOP853's).
    pub max_steps: u64,
}

impl Taylor {
    /// A method for tolerances `rtol`, `atol` (checked when integrating).
    pub fn new(rtol: f64, atol: f64) -> Self {
        Taylor {
            rtol,
            atol,
            max_steps: super::Options::default().max_steps,
        }
    }

    /// The order for these tolerances: `⌈−ln(tol)/2 + 1⌉` with the smaller tolerance,
    /// at least 2, at most [`MAX_ORDER`].
    pub fn order(&self) -> usize {
        let tol = self.rtol.min(self.atol);
        ((-tol.ln() / 2.0 + 1.0).ceil() as usize).clamp(2, MAX_ORDER)
    }

    pub(crate) fn check(&self) -> Result<(), IntegrateError> {
        for (name, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(v > 0.0 && v < 1.0) {
                return Err(IntegrateError::InvalidArgument(format!(
                    "Taylor: {name} = {} must be in (0, 1)",
                    num(v)
                )));
            }
        }
        Ok(())
    }

    /// The step size from the series `c` (orders 0…p) at state `y`.
    fn step_size<const N: usize>(&self, y: &[f64; N], c: &[[f64; N]]) -> f64 {
        let p = c.len() - 1;
        let norm = |v: &[f64; N]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let size = norm(y);
        let scale = if self.rtol * size > self.atol {
            size
        } else {
            1.0
        };
        let radius = |k: usize| (scale / norm(&c[k])).powf(1.0 / k as f64);
        let rho = radius(p - 1).min(radius(p));
        rho * (-2.0 - 0.7 / (p as f64 - 1.0)).exp()
    }
}

impl Taylor {
    /// One step from `(out.t, out.y)` with the series `coeffs` there (valid up to
    /// `horizon`) towards `t_end`, shown to `observer`: `out` moves to the step's end.
    /// True when the run is over (at `t_end`, or the observer stopped it).
    pub(crate) fn advance<const N: usize, O: Observer<N>>(
        &self,
        coeffs: &[[f64; N]],
        horizon: f64,
        t_end: f64,
        out: &mut Outcome<N>,
        observer: &mut O,
    ) -> Result<bool, IntegrateError> {
        let (t, y) = (out.t, out.y);
        if super::interrupt::requested() {
            return Err(IntegrateError::Interrupted { t });
        }
        if out.stats.accepted >= self.max_steps {
            return Err(IntegrateError::StepBudgetExceeded {
                t,
                y: y.to_vec(),
                max_steps: self.max_steps,
                t_end,
            });
        }
        if !coeffs.iter().all(finite) {
            return Err(IntegrateError::non_finite(t, &y, 0.0));
        }
        let h_free = self.step_size(&y, coeffs);
        out.h_next = h_free;
        let stop = if horizon > t {
            horizon.min(t_end)
        } else {
            t_end
        };
        let last = t + h_free >= stop;
        let t_new = if last { stop } else { t + h_free };
        let h = t_new - t;
        if h <= 0.0 || h.is_nan() {
            let h_min = t.abs() * f64::EPSILON;
            return Err(IntegrateError::StepSizeUnderflow {
                t,
                y: y.to_vec(),
                h: h_free,
                h_min,
            });
        }
        let (y_new, f_new) = taylor_polynomial(coeffs, h);
        if !finite(&y_new) {
            return Err(IntegrateError::non_finite(t, &y, h));
        }
        out.stats.accepted += 1;
        let at_end = t_new == t_end;
        let step = Step {
            t_old: t,
            t_new,
            y_old: y,
            y_new,
            f_old: coeffs[1],
            f_new,
            last: at_end,
            h,
            interp: Interp::Taylor { coeffs },
        };
        let flow = observer.observe(&step);
        out.t = t_new;
        out.y = y_new;
        if !at_end && flow.is_break() {
            out.stopped_early = true;
        }
        Ok(at_end || flow.is_break())
    }
}

impl Solver for Taylor {
    fn name(&self) -> &'static str {
        "taylor"
    }

    /// Integrates under the [`Solver`] contract; a system without series is refused
    /// with [`IntegrateError::InvalidArgument`] naming the part that has none.
    fn integrate<const N: usize, S: System<N>, O: Observer<N>>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: [f64; N],
        t_end: f64,
        observer: &mut O,
    ) -> Result<Outcome<N>, IntegrateError> {
        self.check()?;
        super::check_span(t0, &y0, t_end)?;
        let p = self.order();
        let mut ws = Workspace::new();
        let mut c = [[0.0; N]; MAX_ORDER + 1];
        let mut out = Outcome::at_start(t0, y0);
        let series = |sys: &mut S, t: f64, y: &[f64; N], c: &mut [[f64; N]], ws: &mut Workspace| {
            sys.series(t, y, p, ws, &mut c[..=p])
                .map_err(|e| IntegrateError::InvalidArgument(format!("Taylor: {}", e.0)))
        };
        // The first series before `begin`, so a system without series fails first.
        let mut horizon = series(sys, t0, &y0, &mut c, &mut ws)?;
        out.stats.rhs_evals += 1;
        observer.begin(t0, &y0, t_end);
        if t_end == t0 {
            return Ok(out);
        }
        loop {
            let h = || self.step_size(&out.y, &c[..=p]);
            let switch = sys.series_switch(out.t, &c[..=p], &ws, &h);
            let ends = switch.map_or(horizon, |s| horizon.min(s));
            if self.advance(&c[..=p], ends, t_end, &mut out, observer)? {
                break;
            }
            horizon = series(sys, out.t, &out.y, &mut c, &mut ws)?;
            out.stats.rhs_evals += 1;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::test_problems::{DAMPED_Y0, W, ZETA, damped_exact};
    use crate::integrate::{NoObserver, NoSeries, State};
    use crate::series::Workspace;

    /// The damped oscillator with its series by the recurrence `y_{k+1} = f(y)_k/(k+1)`
    /// (linear, so exact).
    struct DampedSeries;
    impl System for DampedSeries {
        fn rhs(&mut self, _t: f64, y: &State) -> State {
            crate::integrate::test_problems::damped_oscillator(0.0, y)
        }
        fn series(
            &mut self,
            _t: f64,
            y: &State,
            order: usize,
            _ws: &mut Workspace,
            out: &mut [State],
        ) -> Result<f64, NoSeries> {
            out[0] = *y;
            for k in 0..order {
                let f = [out[k][1], -2.0 * ZETA * W * out[k][1] - W * W * out[k][0]];
                let n = 1.0 / (k as f64 + 1.0);
                out[k + 1] = [f[0] * n, f[1] * n];
            }
            Ok(f64::INFINITY)
        }
    }

    #[test]
    fn order_follows_the_tolerance() {
        assert_eq!(Taylor::new(1e-9, 1e-9).order(), 12);
        assert_eq!(Taylor::new(1e-12, 1e-12).order(), 15);
        assert_eq!(Taylor::new(1e-16, 1e-16).order(), 20);
    }

    #[test]
    fn damped_oscillator_to_the_tolerance() {
        for tol in [1e-6, 1e-9, 1e-12] {
            let mut dense_err = 0.0f64;
            let mut check = |s: &Step<'_>| {
                let tm = 0.5 * (s.t_old + s.t_new);
                let e = damped_exact(tm);
                let d = s.dense(tm);
                dense_err = dense_err.max((d[0] - e[0]).abs().max((d[1] - e[1]).abs()));
                std::ops::ControlFlow::Continue(())
            };
            let o = Taylor::new(tol, tol)
                .integrate(&mut DampedSeries, 0.0, DAMPED_Y0, 20.0, &mut check)
                .unwrap();
            let e = damped_exact(20.0);
            let err = (o.y[0] - e[0]).abs().max((o.y[1] - e[1]).abs());
            assert_eq!(o.t, 20.0);
            assert!(err < 10.0 * tol, "tol {tol:e}: error {err:e}");
            assert!(
                dense_err < 10.0 * tol,
                "tol {tol:e}: dense error {dense_err:e}"
            );
            assert_eq!(o.stats.rejected, 0);
        }
    }

    #[test]
    fn a_system_without_series_is_refused() {
        let mut rhs = |_t: f64, y: &State| [y[1], -y[0]];
        let e = Taylor::new(1e-9, 1e-9)
            .integrate(&mut rhs, 0.0, [1.0, 0.0], 1.0, &mut NoObserver)
            .unwrap_err();
        assert!(
            matches!(&e, IntegrateError::InvalidArgument(m) if m.contains("no Taylor series")),
            "{e}"
        );
    }
}
