//! Time integration of a first-order system `y' = f(t, y)` with a state of `N` numbers —
//! for one precession coordinate `y = [ε, ε̇]` (N = 2), for n coordinates `[q, q̇]`
//! (N = 2n), for variational equations `[y, δy]`.
//!
//! The problem, the method and the output are separate things:
//!
//! * the problem is a [`System`] (closures `FnMut(f64, &[f64; N]) -> [f64; N]` included);
//! * the method is a [`Solver`]: [`Dop853`] (Hairer's adaptive Dormand–Prince 8(5,3) with
//!   order-7 dense output, the integrator for production runs) and [`Rk4`] (classical
//!   fixed-step RK4 with cubic Hermite dense output, the simple cross-check) and
//!   [`Taylor`] (adaptive Taylor series of the order the tolerance asks, for systems
//!   that supply their series, [`System::series`]; dense output is the step's polynomial);
//! * the output goes to an [`Observer`], which after every accepted [`Step`] can
//!   interpolate inside it ([`Step::dense`]) or stop the run. Observers compose as tuples
//!   `(&mut a, &mut b)`; [`GridSampler`] turns the dense output into samples on a fixed
//!   grid.
//!
//! Everything is monomorphised, with the state a fixed `[f64; N]` on the stack: no
//! allocation and no dynamic dispatch in the stage loop.
//!
//! # Evaluation of ODE crates (why this is hand-written)
//!
//! The issue asked to evaluate `ode_solvers`, `diffsol` and `russell_ode`, and to use one
//! if it gives dense output and runs within 1.2× of a hand-written loop on our 2-state
//! system. None qualifies, so the integrators here are hand-written. Measured in a
//! throw-away cargo project outside the repository (release build, rustc 1.95, the
//! 2-core dev machine), on the forced pendulum `ε̈ = −sin ε − 0.1 ε̇ + 1.2 cos(0.7 t)`,
//! `y0 = [0.3, 0]`, 0 → 30,000 s, rtol = atol = 1e-9, median of 9 runs (ode_solvers:
//! 1 run); one bare RHS evaluation costs ≈ 31 ns there:
//!
//! | implementation                                   | end state only | dense, every 0.1 s | steps acc./rej. |
//! |--------------------------------------------------|---------------:|-------------------:|----------------:|
//! | this module, `Dop853`                            |        80.6 ms |           111.3 ms | 105,425 / 41,779 |
//! | `russell_ode` 5.0.0, `Method::DoPri8`            |  188 ms (2.3×) |      233 ms (2.1×) | 105,539 / 40,997 |
//! | `diffsol` 0.19.0, `tsit45` (its only explicit RK)|  297 ms (3.7×) |      334 ms (3.0×) |         381,985 |
//! | `ode_solvers` 0.6.2, `Dop853`                    |  61.8 s (770×) |    78.0 s (700×) | 83,750,471 / 9,153 |
//!
//! * `ode_solvers` 0.6.2: state as nalgebra `SVector` (no heap per step, but clones), dense
//!   output only as samples at a fixed `dx` pushed into a `Vec` (no interpolant an
//!   observer can call at arbitrary t). Disqualified on correctness: its DOP853 tableau
//!   has c₁₂ = c₁₃ = 0 instead of 1, so every time-dependent right-hand side (ours is
//!   forced by the platform motion) is integrated wrongly — `y' = [cos t, t²]` over 10 s
//!   at 1e-9 takes 45,455 steps and still ends 1.2e-3 off; on the pendulum it takes 800×
//!   the steps and lands on a different trajectory. With the default `n_stiff` its
//!   stiffness detector also aborts the (non-stiff) pendulum, at t ≈ 0.5 s (1e-9) or
//!   11 s (1e-6); the timings above have it switched off. On the autonomous `y'' = −y`
//!   it reproduces this module's step sequence and error (895 steps at 1e-6).
//! * `russell_ode` 5.0.0: a faithful Hairer port (same step statistics as ours), but the
//!   state is a heap `Vector`, the system an `Arc<dyn Fn>` called through `&Vector`, and
//!   dense output is delivered only at preset stations (`set_dense_h_out`/`x_out`) to a
//!   callback; 2.1–2.3× slower. It also needs the system OpenBLAS/LAPACKE (`cblas.h`):
//!   the build fails without `libopenblas-dev`/`liblapacke-dev`.
//! * `diffsol` 0.19.0: built for large/stiff systems (BDF, SDIRK; explicit only Tsit45,
//!   order 5), dynamic nalgebra/faer vectors, `interpolate(t)` allocates a vector per
//!   call; at rtol 1e-9 the order-5 method needs 3.6× the steps and is 3–3.7× slower.
//!
//! (Hand-written here is also cheap to keep right: the tests below check the tableau's
//! consistency, the local orders 8 and 7 of step and interpolant, and the global
//! convergence against exact solutions.)

mod dop853;
mod error;
mod grid;
pub mod interrupt;
mod observer;
mod rk4;
pub(crate) mod step;
mod taylor;
#[cfg(test)]
mod taylor_runs;

pub use dop853::{Dop853, Options};
pub use error::IntegrateError;
pub use grid::GridSampler;
pub use observer::{NoObserver, Observer, Projected};
pub use rk4::Rk4;
pub use std::ops::ControlFlow;
pub use step::Step;
pub use taylor::Taylor;

/// A state of `N` numbers (`[ε, ε̇]` for one coordinate, rad and rad/s), or its time
/// derivative.
pub type State<const N: usize = 2> = [f64; N];

/// A first-order system `y' = rhs(t, y)` with a state of `N` numbers.
///
/// Implemented for every closure `FnMut(f64, &[f64; N]) -> [f64; N]`; implement it on a
/// struct to carry parameters or counters.
pub trait System<const N: usize = 2> {
    /// The time derivative of the state `y` at time `t` (s).
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> [f64; N];

    /// The normalised Taylor coefficients `out[k] = y⁽ᵏ⁾(t)/k!`, k = 0…`order`
    /// (`out.len() > order`, `order ≤ series::MAX_ORDER`), of the solution through
    /// `(t, y)`, using `ws` as working memory; `Ok` with the time up to which they hold
    /// (the inputs' next non-analytic point, or ∞).
    ///
    /// The default has none, and says so: only [`Taylor`] asks, and refuses such a
    /// system with [`IntegrateError::InvalidArgument`]. An optional method rather than a
    /// trait of its own, so that every solver keeps taking every `System` (closures
    /// included) and [`crate::simulate::Integrator`] chooses the method at run time.
    fn series(
        &mut self,
        _t: f64,
        _y: &[f64; N],
        _order: usize,
        _ws: &mut crate::series::Workspace,
        _out: &mut [[f64; N]],
    ) -> Result<f64, NoSeries> {
        Err(NoSeries("this system provides no Taylor series"))
    }

    /// The first instant in `(t, t + h]` where the series `coeffs` that [`System::series`]
    /// gave at `t` (with `ws`) stop being the solution's, because a part of the right-hand
    /// side switches there (a PTO law's limit), if one is; `h()` is the step the
    /// integrator would take. The Taylor step then ends on it. The default switches
    /// never, and asks for no step.
    fn series_switch(
        &mut self,
        _t: f64,
        _coeffs: &[[f64; N]],
        _ws: &crate::series::Workspace,
        _h: &dyn Fn() -> f64,
    ) -> Option<f64> {
        None
    }
}

/// Why a [`System`] has no Taylor series: which of its parts has none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoSeries(pub &'static str);

impl<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]> System<N> for F {
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> [f64; N] {
        self(t, y)
    }
}

/// A method of time integration: it advances a [`System`] from `(t0, y0)` to `t_end`
/// and shows every accepted step to an [`Observer`].
///
/// Every method honours the same contract: forward integration only (`t_end ≥ t0`,
/// finite times, a finite initial state, else [`IntegrateError::InvalidArgument`] or
/// [`IntegrateError::NonFinite`]); the observer's `begin` is called once before the first
/// step, its `observe` after every accepted step, the last of which ends exactly at
/// `t_end`; an observer's `Break` stops the run there with `Ok` and
/// [`Outcome::stopped_early`] set; if `t_end == t0` nothing is integrated and `observe`
/// is not called.
pub trait Solver {
    /// A short name for reports (`dop853`, `rk4`).
    fn name(&self) -> &'static str;

    /// Integrates `y' = sys.rhs(t, y)` from `(t0, y0)` to `t_end`.
    fn integrate<const N: usize, S: System<N>, O: Observer<N>>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: [f64; N],
        t_end: f64,
        observer: &mut O,
    ) -> Result<Outcome<N>, IntegrateError>;
}

/// What an integration did: counts of steps and evaluations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (always 0 for [`Rk4`]).
    pub rejected: u64,
    /// Right-hand-side evaluations, those for the initial step guess and for dense
    /// output included.
    pub rhs_evals: u64,
}

/// Where an integration ended, and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize = 2> {
    /// Time reached: `t_end`, or where the observer stopped the run, s.
    pub t: f64,
    /// State reached at `t`.
    pub y: [f64; N],
    /// Whether the observer stopped the run before `t_end`.
    pub stopped_early: bool,
    /// The step size the method proposes for the next step (for [`Rk4`]: its step
    /// size), s. Feed it to [`Options::h0`] to continue a run without a new guess.
    pub h_next: f64,
    /// Steps and evaluations.
    pub stats: Stats,
}

impl<const N: usize> Outcome<N> {
    /// The outcome of a run that has not moved from `(t0, y0)`.
    pub(crate) fn at_start(t0: f64, y0: [f64; N]) -> Self {
        Outcome {
            t: t0,
            y: y0,
            stopped_early: false,
            h_next: 0.0,
            stats: Stats::default(),
        }
    }
}

/// The time span and initial state every method accepts: finite times, forward
/// only, a finite initial state.
pub(crate) fn check_span<const N: usize>(
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
) -> Result<(), IntegrateError> {
    if !t0.is_finite() || !t_end.is_finite() {
        return Err(IntegrateError::InvalidArgument(format!(
            "t0 = {} and t_end = {} must be finite",
            crate::text::compact(t0),
            crate::text::compact(t_end)
        )));
    }
    if t_end < t0 {
        return Err(IntegrateError::InvalidArgument(format!(
            "t_end = {} < t0 = {}: only forward integration is supported",
            crate::text::compact(t_end),
            crate::text::compact(t0)
        )));
    }
    if !finite(y0) {
        return Err(IntegrateError::non_finite(t0, y0, 0.0));
    }
    Ok(())
}

#[inline(always)]
fn finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

#[cfg(test)]
pub(crate) mod test_problems {
    //! Problems with known solutions, shared by the integrators' tests.
    use super::State;

    /// Damped harmonic oscillator `y'' + 2ζω y' + ω² y = 0` with ω = 1.3, ζ = 0.05.
    pub const W: f64 = 1.3;
    pub const ZETA: f64 = 0.05;
    pub const DAMPED_Y0: State = [1.0, 0.5];

    pub fn damped_oscillator(_t: f64, y: &State) -> State {
        [y[1], -2.0 * ZETA * W * y[1] - W * W * y[0]]
    }

    /// The exact solution from `DAMPED_Y0` at t = 0.
    pub fn damped_exact(t: f64) -> State {
        damped_exact_from(0.0, DAMPED_Y0, t)
    }

    /// The exact solution through `(t0, y0)`.
    pub fn damped_exact_from(t0: f64, y0: State, t: f64) -> State {
        let t = t - t0;
        let a = ZETA * W;
        let wd = W * (1.0 - ZETA * ZETA).sqrt();
        let c1 = y0[0];
        let c2 = (y0[1] + a * c1) / wd;
        let e = (-a * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let y = e * (c1 * c + c2 * s);
        let dy = -a * y + e * (-c1 * wd * s + c2 * wd * c);
        [y, dy]
    }

    /// Nonlinear damped, forced pendulum `ε̈ = −sin ε − 0.1 ε̇ + 1.2 cos(0.7 t)`.
    pub fn pendulum(t: f64, y: &State) -> State {
        [y[1], -y[0].sin() - 0.1 * y[1] + 1.2 * (0.7 * t).cos()]
    }

    /// A tiny deterministic generator of numbers in [0, 1).
    pub struct Lcg(pub u64);
    impl Lcg {
        pub fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_problems::*;
    use super::*;

    #[test]
    fn dop853_and_rk4_agree_on_a_nonlinear_pendulum() {
        let y0 = [0.3, 0.0];
        let a = Dop853::new(Options::with_tolerances(1e-12, 1e-12))
            .integrate(&mut pendulum, 0.0, y0, 20.0, &mut NoObserver)
            .unwrap();
        let b = Rk4::new(1e-3)
            .integrate(&mut pendulum, 0.0, y0, 20.0, &mut NoObserver)
            .unwrap();
        assert_eq!((a.t, b.t), (20.0, 20.0));
        let d = (a.y[0] - b.y[0]).abs().max((a.y[1] - b.y[1]).abs());
        assert!(d < 1e-8, "DOP853 {:?} vs RK4 {:?}: {d:e}", a.y, b.y);
        // and they are far from trivially equal: the pendulum moved.
        assert!((a.y[0] - y0[0]).abs() > 0.1);
    }

    #[test]
    fn struct_systems_work_too() {
        struct Counting {
            n: u64,
        }
        impl System for Counting {
            fn rhs(&mut self, _t: f64, y: &State) -> State {
                self.n += 1;
                [y[1], -y[0]]
            }
        }
        let mut sys = Counting { n: 0 };
        let s = Dop853::new(Options::default())
            .integrate(&mut sys, 0.0, [1.0, 0.0], 3.0, &mut NoObserver)
            .unwrap();
        assert_eq!(s.stats.rhs_evals, sys.n);
        assert!((s.y[0] - 3f64.cos()).abs() < 1e-8);
    }
}
