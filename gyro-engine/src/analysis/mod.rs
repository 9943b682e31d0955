//! Analysis of the precession rate ε̇(t) the way the paper's Section 4 does it (docs/analyses.md):
//! extremes, amplitude and mean series, rotation versus oscillation, the stroboscopic
//! series ε̇_m, branch counts, mean absorbed power, windowed summaries along a chirp or a
//! c_PTO ramp, and — beyond the paper — the largest Lyapunov exponent.
//!
//! Everything that looks at a trajectory does so *streaming*: the trackers are fed one
//! accepted integrator step at a time (from the observer `FnMut(&Step) -> ControlFlow<()>`)
//! and work on the step's dense output, so a 30,000 s chirp never has to be stored.
//!
//! | module | what | paper |
//! |---|---|---|
//! | [`extremes`] | extremes p_k of ε̇: roots of ε̈ on the dense output, Brent-refined ([`ExtremaTracker`]) | §4.2 |
//! | [`series`] | ε̇_a,k = \|p_{k+1} − p_k\|/2, ε̄_k = \|p_{k+1} + p_k\|/2, rotation vs oscillation | §4.2, §4.3 |
//! | [`strobe`] | ε̇_m: ε̇ at every maximum of the prescribed pitch ([`StroboscopicSampler`]) | §4.2, Fig. 8 |
//! | [`branches`] | number of branches of a series, "> 16" ⇒ chaotic ([`branch_count`]) | §4.2, Fig. 11 |
//! | [`power`] | P = c_PTO ε̇² integrated exactly on the dense output; 24-period moving mean | §4.3, Figs. 12–14 |
//! | [`windows`] | per-window summaries (branches, rotation, power, …) along a run ([`WindowAnalyzer`]) | Figs. 10–13 |
//! | [`lyapunov`] | largest Lyapunov exponent from the variational equations (Benettin) | — (the paper has none) |
//!
//! The trackers accept any [`DenseStep`]: the integrator's [`Step`] implements it, and so can
//! a test's exact analytic signal.

pub mod branches;
pub mod extremes;
pub mod isolate;
pub mod lyapunov;
pub mod power;
pub mod series;
pub mod strobe;
pub mod windows;

pub use branches::{
    BranchCount, BranchCriterion, branch_count, branch_count_at, branch_count_with, branch_counts,
};
pub use extremes::{ExtremaTracker, Extremum, root_of_eps_ddot};
pub use lyapunov::{
    LyapunovError, LyapunovOptions, LyapunovResult, Matrix2, Variational, gyro_variational,
    largest_lyapunov,
};
pub use power::{EnergyMeter, MeanPowerPoint, MovingMeanPower, energy, power_integral};
pub use series::{
    AmplitudePoint, AmplitudeSeries, amplitude_mean, amplitude_mean_series, is_rotation,
    never_changes_sign,
};
pub use strobe::{StrobeSample, StroboscopicSampler};
pub use windows::{WindowAnalyzer, WindowSummary, boundaries_by_cycles, boundaries_by_duration};

use crate::integrate::{State, Step};

/// One interval `[t_old, t_new]` of a trajectory with a continuous interpolant of the state
/// `[ε, ε̇]` and of its time derivative `[ε̇, ε̈]`: what every tracker here consumes.
///
/// Implemented by the integrator's [`Step`] (DOP853's order-7 interpolant, or RK4's cubic
/// Hermite). Consecutive steps must share their end points (`t_new` of one is `t_old` of
/// the next), as the integrators' steps do.
pub trait DenseStep {
    /// Start of the interval, s.
    fn t_old(&self) -> f64;
    /// End of the interval, s.
    fn t_new(&self) -> f64;
    /// Whether this is the last interval of the run (grid points that land on its end up
    /// to rounding are then admitted).
    fn is_last(&self) -> bool {
        false
    }
    /// The interpolated state `[ε, ε̇]` and its time derivative `[ε̇, ε̈]` at `t`.
    fn dense_both(&self, t: f64) -> (State, State);
    /// The interpolated state `[ε, ε̇]` at `t`.
    fn dense(&self, t: f64) -> State {
        self.dense_both(t).0
    }
    /// ε̈ of the interpolant at `t` (the derivative of its ε̇ component).
    fn eps_ddot(&self, t: f64) -> f64 {
        self.dense_both(t).1[1]
    }
    /// The interpolant as a Taylor polynomial `Σ c_k (t − t_old)^k`, `c_k = [ε_k, ε̇_k]`,
    /// when it is one (a step of the Taylor method), whose roots can then be isolated.
    fn taylor_coefficients(&self) -> Option<&[State]> {
        None
    }
}

impl DenseStep for Step<'_> {
    fn t_old(&self) -> f64 {
        self.t_old
    }
    fn t_new(&self) -> f64 {
        self.t_new
    }
    fn is_last(&self) -> bool {
        self.last
    }
    fn dense_both(&self, t: f64) -> (State, State) {
        Step::dense_both(self, t)
    }
    fn dense(&self, t: f64) -> State {
        Step::dense(self, t)
    }
    fn taylor_coefficients(&self) -> Option<&[State]> {
        match &self.interp {
            crate::integrate::step::Interp::Taylor { coeffs } => Some(coeffs),
            _ => None,
        }
    }
}

impl<S: DenseStep + ?Sized> DenseStep for &S {
    fn t_old(&self) -> f64 {
        (**self).t_old()
    }
    fn t_new(&self) -> f64 {
        (**self).t_new()
    }
    fn is_last(&self) -> bool {
        (**self).is_last()
    }
    fn dense_both(&self, t: f64) -> (State, State) {
        (**self).dense_both(t)
    }
    fn dense(&self, t: f64) -> State {
        (**self).dense(t)
    }
    fn taylor_coefficients(&self) -> Option<&[State]> {
        (**self).taylor_coefficients()
    }
}

/// The trackers that look at nothing but the trajectory are integrator observers too, so
/// that they compose in tuples with samplers and meters.
macro_rules! tracker_observer {
    ($($t:ty),+) => {
        $(impl crate::integrate::Observer for $t {
            fn observe(&mut self, step: &Step<'_>) -> std::ops::ControlFlow<()> {
                <$t>::observe(self, step)
            }
        })+
    };
}

tracker_observer!(ExtremaTracker, StroboscopicSampler);

impl<C: Fn(f64) -> f64, P: Fn(f64) -> f64> crate::integrate::Observer for WindowAnalyzer<C, P> {
    fn observe(&mut self, step: &Step<'_>) -> std::ops::ControlFlow<()> {
        WindowAnalyzer::observe(self, step)
    }
}

/// How far past a step's end a grid time may lie and still count as inside it, on the last
/// step of a run: a few ulps of the magnitudes involved.
pub(crate) fn end_tolerance<S: DenseStep + ?Sized>(step: &S) -> f64 {
    if step.is_last() {
        8.0 * f64::EPSILON * step.t_new().abs().max(step.t_old().abs()).max(1.0)
    } else {
        0.0
    }
}

/// `times` sorted, without repeats and without the ones that are not finite (a tracker's
/// marks: sampling times, cycle or window boundaries).
pub(crate) fn sorted_times(mut times: Vec<f64>) -> Vec<f64> {
    times.retain(|t| t.is_finite());
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

#[cfg(test)]
pub(crate) mod testing {
    //! Signals with known answers, as [`DenseStep`]s (exact) and through a real DOP853 run.
    use super::DenseStep;
    use crate::integrate::{ControlFlow, Dop853, Options, Solver, State, Step};

    /// An exact interval of the signal ε̇ = s(t): ε = `eps(t)`, ε̇ = `s(t)`, ε̈ = `ds(t)`.
    pub struct Exact<'a> {
        pub t_old: f64,
        pub t_new: f64,
        pub last: bool,
        pub eps: &'a dyn Fn(f64) -> f64,
        pub s: &'a dyn Fn(f64) -> f64,
        pub ds: &'a dyn Fn(f64) -> f64,
    }

    impl DenseStep for Exact<'_> {
        fn t_old(&self) -> f64 {
            self.t_old
        }
        fn t_new(&self) -> f64 {
            self.t_new
        }
        fn is_last(&self) -> bool {
            self.last
        }
        fn dense_both(&self, t: f64) -> (State, State) {
            let s = (self.s)(t);
            ([(self.eps)(t), s], [s, (self.ds)(t)])
        }
    }

    /// Feeds `visit` exact intervals of `s` covering `[t0, t1]` with steps of `h` (the last
    /// one shortened), each one a fresh [`Exact`], until it breaks.
    pub fn exact_steps(
        t0: f64,
        t1: f64,
        h: f64,
        eps: &dyn Fn(f64) -> f64,
        s: &dyn Fn(f64) -> f64,
        ds: &dyn Fn(f64) -> f64,
        mut visit: impl FnMut(&Exact<'_>) -> ControlFlow<()>,
    ) {
        let n = ((t1 - t0) / h).ceil().max(1.0) as usize;
        for k in 0..n {
            let a = t0 + k as f64 * h;
            let b = if k + 1 == n {
                t1
            } else {
                t0 + (k + 1) as f64 * h
            };
            let step = Exact {
                t_old: a,
                t_new: b,
                last: k + 1 == n,
                eps,
                s,
                ds,
            };
            if visit(&step).is_break() {
                return;
            }
        }
    }

    /// Integrates `y = [∫s, s]`, `y' = [s(t), s'(t)]` with DOP853 (rtol = atol = `tol`,
    /// steps at most `h_max`) from `t0` to `t1`, so that the run's ε̇ is `s(t)` up to the
    /// tolerance, and shows every step to `observe` (which may stop the run).
    pub fn run_signal(
        s: impl Fn(f64) -> f64,
        ds: impl Fn(f64) -> f64,
        t0: f64,
        t1: f64,
        tol: f64,
        h_max: f64,
        mut observe: impl FnMut(&Step<'_>) -> ControlFlow<()>,
    ) {
        let mut rhs = |t: f64, _y: &State| [s(t), ds(t)];
        let opts = Options {
            h_max,
            ..Options::with_tolerances(tol, tol)
        };
        let y0 = [0.0, s(t0)];
        Dop853::new(opts)
            .integrate(&mut rhs, t0, y0, t1, &mut |st: &Step<'_>| observe(st))
            .unwrap();
    }
}
