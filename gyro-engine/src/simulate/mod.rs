//! The simulation engine: one time-domain run of the precession equation over a prescribed
//! platform motion and a PTO law, with observers for whoever consumes the solution.
//!
//! The state is `y = [ε, ε̇]` (rad, rad/s) and the right-hand side ([`Rhs`]) is
//!
//! ```text
//! y' = [ ε̇,  model.eps_ddot(ε, ε̇, excitation.motion(t), pto.c_pto(t)) ]
//! ```
//!
//! for the linear damper; a PTO with another torque law τ_PTO(t, ε, ε̇) enters the same
//! equations through its exact equivalent damping (`pto::law::eps_ddot`, docs/pto.md).
//!
//! [`run`] integrates it with the [`Solver`] a [`RunConfig`] names (DOP853 by default,
//! or fixed-step RK4) and hands every accepted [`Step`] to an [`Observer`]: a closure,
//! or a tuple of observers such as a [`GridSampler`] (the dense output on a fixed grid,
//! the CSV rows of `gyro-sim simulate`), a [`PowerMeter`] (absorbed energy and largest
//! power) and the analysis trackers. Everything is generic and monomorphised: the model,
//! the excitation and the observer are type parameters, so nothing in the stage loop is
//! dispatched dynamically (the [`Equations`](crate::equations::Equations) enum's `match` aside).
//!
//! ```
//! use std::ops::ControlFlow;
//! use gyro_engine::equations::{Equations, ModelKind};
//! use gyro_engine::excitation::Harmonic;
//! use gyro_engine::integrate::GridSampler;
//! use gyro_engine::pto::PtoLaw;
//! use gyro_engine::simulate::{self, PowerMeter, RunConfig};
//! use model_spec::Spec;
//!
//! let spec = Spec::default_spec();
//! let model = Equations::new(&spec, "default", ModelKind::Full).unwrap();
//! let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], std::f64::consts::TAU).unwrap();
//! let cfg = RunConfig::new(10.0, PtoLaw::Constant(4000.0));
//! let mut rows = 0;
//! let mut grid = GridSampler::new(0.5, |_t, _y: [f64; 2]| {
//!     rows += 1;
//!     ControlFlow::Continue(())
//! });
//! let mut meter = PowerMeter::new(cfg.pto);
//! let end = simulate::run(&model, &waves, &cfg, &mut (&mut grid, &mut meter)).unwrap();
//! assert_eq!(end.t, 10.0);
//! assert_eq!(rows, 21);
//! assert!(meter.mean_w() > 0.0 && meter.max_w() >= meter.mean_w());
//! ```

use std::ops::ControlFlow;

use crate::analysis::extremes::brent;
use crate::analysis::power::energy;

use crate::excitation::Excitation;
use crate::integrate::{
    Dop853, IntegrateError, Observer, Options, Outcome, Rk4, Solver, State, Step, System, Taylor,
};
use crate::model::{EquationOfMotion, PlatformMotion};
use crate::pto::{self, Control, Pto};

pub mod batch;
pub mod coordinate;
pub mod switched;
pub mod tree;

pub use coordinate::{DynCoordinate, OneCoordinate, StudyModel, TreeCoordinate};
pub use switched::{
    FollowsPto, Ignoring, MpptWindow, PtoCell, Switch, SwitchKind, SwitchedOutcome, run_switched,
};

#[cfg(test)]
mod tests;

/// Which integrator a run uses: a [`Solver`] chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// Adaptive DOP853 with its [`Options`] (tolerances, step budget, …). The default,
    /// with `rtol = atol = 1e-9`.
    Dop853(Options),
    /// Classical RK4 with the fixed step `step` (s).
    Rk4 {
        /// Step size, s.
        step: f64,
    },
    /// The adaptive Taylor method ([`Taylor`]): only for systems with series (the
    /// specialised full model of a one-coordinate structure, harmonic/chirp/irregular
    /// motion, the damper with a constant or ramped c_PTO); others are refused.
    Taylor(Taylor),
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Dop853(Options::default())
    }
}

impl Integrator {
    /// DOP853 with the given tolerances and the default step budget.
    pub fn dop853(rtol: f64, atol: f64) -> Self {
        Integrator::Dop853(Options::with_tolerances(rtol, atol))
    }
}

/// The integrator a study runs its cases with, at tolerances `rtol`, `atol`: the Taylor
/// method where the case has series — a model with generated series code (the
/// specialised full model of a one-coordinate structure), an excitation with its own
/// (harmonic, chirp, irregular), tolerances in (0, 1) — and DOP853
/// otherwise. On the paper's workloads the Taylor method is the faster of the two at the
/// same tolerance (README, "Our Taylor method against heyoka") and agrees with DOP853
/// to the tolerances the studies' tests state (studies/taylor_tests.rs).
pub fn study_integrator<M: EquationOfMotion + ?Sized, E: Excitation + ?Sized>(
    model: Option<&M>,
    excitation: &E,
    rtol: f64,
    atol: f64,
) -> Integrator {
    let series = model.is_some_and(|m| m.series().is_some())
        && excitation
            .series(0.0, 2, &mut crate::series::MotionSeries::default())
            .is_some();
    let in_range = |v: f64| v > 0.0 && v < 1.0;
    if series && in_range(rtol) && in_range(atol) {
        Integrator::Taylor(Taylor::new(rtol, atol))
    } else {
        Integrator::dop853(rtol, atol)
    }
}

impl Solver for Integrator {
    fn name(&self) -> &'static str {
        match self {
            Integrator::Dop853(_) => "dop853",
            Integrator::Rk4 { .. } => "rk4",
            Integrator::Taylor(_) => "taylor",
        }
    }

    fn integrate<const N: usize, S: System<N>, O: Observer<N>>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: [f64; N],
        t_end: f64,
        observer: &mut O,
    ) -> Result<Outcome<N>, IntegrateError> {
        match *self {
            Integrator::Dop853(opts) => Dop853::new(opts).integrate(sys, t0, y0, t_end, observer),
            Integrator::Rk4 { step } => Rk4::new(step).integrate(sys, t0, y0, t_end, observer),
            Integrator::Taylor(mut t) => t.integrate(sys, t0, y0, t_end, observer),
        }
    }
}

/// The settings of one run: time span, initial state, PTO law and integrator. The model
/// and the excitation are passed to [`run`] separately (they are type parameters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig {
    /// Start time, s (0 for `gyro-sim simulate`; an analysis may continue a run from a
    /// later time).
    pub t0: f64,
    /// End time, s (`t0` + the `--duration`).
    pub t_end: f64,
    /// Initial state `[ε, ε̇]` at `t0` (rad, rad/s).
    pub y0: State,
    /// The PTO: its damping law c_PTO(t) and torque law.
    pub pto: Pto,
    /// The integrator and its settings.
    pub integrator: Integrator,
}

impl RunConfig {
    /// A run over `[0, duration]` from rest (`ε = ε̇ = 0`) with DOP853 at the default
    /// tolerances (`1e-9`); `pto` a [`Pto`] or a damping law ([`PtoLaw`](crate::pto::PtoLaw)).
    pub fn new(duration: f64, pto: impl Into<Pto>) -> Self {
        RunConfig {
            t0: 0.0,
            t_end: duration,
            y0: [0.0, 0.0],
            pto: pto.into(),
            integrator: Integrator::default(),
        }
    }

    /// The same run from another initial state.
    pub fn with_initial_state(mut self, y0: State) -> Self {
        self.y0 = y0;
        self
    }

    /// The same run with another integrator.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// The length of the run, `t_end − t0`, s.
    pub fn duration(&self) -> f64 {
        self.t_end - self.t0
    }
}

/// The right-hand side `y' = [ε̇, ε̈]` of a model driven by an excitation and a PTO law,
/// as an integrator [`System`].
pub struct Rhs<'a, M: ?Sized, E: ?Sized> {
    /// The equation of motion.
    pub model: &'a M,
    /// The prescribed platform motion.
    pub excitation: &'a E,
    /// The PTO.
    pub pto: Pto,
}

impl<M: EquationOfMotion + ?Sized, E: Excitation + ?Sized> Rhs<'_, M, E> {
    /// ε̈ at `(t, ε, ε̇)`, rad/s².
    #[inline(always)]
    pub fn eps_ddot(&self, t: f64, y: &State) -> f64 {
        let motion = self.excitation.motion(t);
        pto::law::eps_ddot(self.model, &self.pto, t, y[0], y[1], &motion)
    }
}

impl<M: EquationOfMotion + ?Sized, E: Excitation + ?Sized> System for Rhs<'_, M, E> {
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &State) -> State {
        [y[1], self.eps_ddot(t, y)]
    }

    /// The model's generated series with the excitation's, c_PTO's and the law's torque
    /// (`pto::series`).
    fn series(
        &mut self,
        t: f64,
        y: &State,
        order: usize,
        ws: &mut crate::series::Workspace,
        out: &mut [State],
    ) -> Result<f64, crate::integrate::NoSeries> {
        crate::series::rhs_series(self.model, self.excitation, &self.pto, t, y, order, ws, out)
    }

    /// Where a saturated or rated law reaches or leaves its limit within the step.
    fn series_switch(
        &mut self,
        t: f64,
        coeffs: &[State],
        ws: &crate::series::Workspace,
        h: &dyn Fn() -> f64,
    ) -> Option<f64> {
        ws.torque.exit_within(t, coeffs, &ws.c_pto, h)
    }
}

/// Integrates one run: `model` driven by `excitation` and `cfg.pto` from `(cfg.t0,
/// cfg.y0)` to `cfg.t_end` with `cfg.integrator`, showing every accepted step to
/// `observer`.
///
/// The observer may stop the run early by returning `ControlFlow::Break(())` (the result
/// is then `Ok` with `stopped_early` set — e.g. when a writer inside it failed; keep the
/// reason in the observer's own state).
///
/// # Errors
/// The integrator's: step-size underflow, step budget exceeded ([`Options::max_steps`])
/// and a non-finite state, each carrying the time and the state where it happened
/// ([`IntegrateError::time`], [`IntegrateError::state`]); invalid arguments (tolerances,
/// step size, time span) as [`IntegrateError::InvalidArgument`], and a switching law
/// (latching, declutching), whose runs are [`run_switched`]'s.
pub fn run<M, E, O>(
    model: &M,
    excitation: &E,
    cfg: &RunConfig,
    observer: &mut O,
) -> Result<Outcome, IntegrateError>
where
    M: EquationOfMotion + ?Sized,
    E: Excitation + ?Sized,
    O: Observer,
{
    if cfg.pto.control.is_switching() {
        return Err(IntegrateError::InvalidArgument(format!(
            "the PTO law {} switches at events: run it with simulate::run_switched",
            cfg.pto.control.name()
        )));
    }
    let mut rhs = Rhs {
        model,
        excitation,
        pto: cfg.pto,
    };
    let mut solver = cfg.integrator;
    solver.integrate(&mut rhs, cfg.t0, cfg.y0, cfg.t_end, observer)
}

/// One output row: the state at `t` and what is derived from it. The columns of the CSV
/// (`t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Precession angle ε, rad (unwrapped: not reduced mod 2π).
    pub eps: f64,
    /// Precession rate ε̇, rad/s.
    pub eps_dot: f64,
    /// Absorbed power `−τ_PTO ε̇` (`c_PTO ε̇²` for the damper), W.
    pub power_w: f64,
    /// Platform angles `[δ, θ, ψ]` (roll, pitch, yaw), rad.
    pub angle: [f64; 3],
    /// PTO damping c_PTO(t), N m s/rad.
    pub c_pto: f64,
}

impl Sample {
    /// The row at `t` for state `y`, with the platform angles from `excitation` and the
    /// damping from `pto`.
    pub fn new<E: Excitation + ?Sized>(t: f64, y: State, excitation: &E, pto: &Pto) -> Self {
        let motion: PlatformMotion = excitation.motion(t);
        let c = pto.c_pto(t);
        Sample {
            t,
            eps: y[0],
            eps_dot: y[1],
            power_w: pto.power(t, y[0], y[1]),
            angle: motion.angle,
            c_pto: c,
        }
    }
}

/// Accumulates the energy absorbed by the PTO, `∫ c_PTO(t) ε̇² dt` (J), and the largest
/// absorbed power `c_PTO ε̇²` (W), from the steps of a run: an [`Observer`] that never
/// stops it.
///
/// The energy of a step needs no extra right-hand-side evaluation: over the step, ε̇ is
/// taken as the quartic that matches ε̇ and ε̈ at both ends *and* has the step's exact
/// integral `ε_new − ε_old` (five conditions the integrator's accepted states provide),
/// and `c_PTO ε̇²` on it is integrated by the crate's one power quadrature
/// ([`energy`], exact here). Its error is of the order of the integration's own: on
/// the 20 s test case at `rtol = atol = 1e-9` the energy is 6e-8 relative off the
/// converged value (a quadrature on DOP853's order-7 dense output: 2e-8, for three more
/// right-hand-side evaluations per step, ~20 % of a run's cost), at 1e-11 2e-9 (dense:
/// 2e-10).
///
/// The largest power is taken at the step ends and at the extremes of ε̇ inside steps,
/// where ε̈ (the dense output's derivative) changes sign, located as the analysis's
/// extremes are (Brent's method on the interpolant); with a ramped c_PTO it is evaluated
/// at the extremes of ε̇ (the ramp is slow compared with ε̇).
///
/// Other torque laws: the spring–damper adds its spring's exact share `k Δ(ε²)/2` to the
/// damper's; the clipped and Coulomb laws integrate `P = −τ ε̇` on the dense output (8-point
/// Gauss–Legendre, as [`PtoMeter`](crate::pto::PtoMeter) does).
#[derive(Clone, Debug)]
pub struct PowerMeter {
    pto: Pto,
    /// Where in the state the coordinate's angle and rate are.
    angle: usize,
    rate: usize,
    t_first: Option<f64>,
    t_last: f64,
    energy_j: f64,
    max_w: f64,
    t_max: f64,
}

/// ε̇ on a step as the quartic in `s = (t − t_old)/h` with the end values `u0`, `u1`,
/// end slopes `h·a0`, `h·a1` and mean `mean` over the step.
#[derive(Clone, Copy, Debug)]
struct RateQuartic {
    t_old: f64,
    h: f64,
    u0: f64,
    u1: f64,
    d0: f64,
    d1: f64,
    c4: f64,
}

impl RateQuartic {
    /// The quartic of the rate at `rate` whose angle is at `angle` in the state.
    fn new<const N: usize>(step: &Step<'_, N>, angle: usize, rate: usize) -> Self {
        let h = step.t_new - step.t_old;
        let (u0, u1) = (step.y_old[rate], step.y_new[rate]);
        let (d0, d1) = (h * step.f_old[rate], h * step.f_new[rate]);
        let mean = (step.y_new[angle] - step.y_old[angle]) / h;
        // The cubic Hermite part has mean (u0 + u1)/2 + (d0 − d1)/12; s²(1 − s)² has 1/30.
        let c4 = 30.0 * (mean - (0.5 * (u0 + u1) + (d0 - d1) / 12.0));
        RateQuartic {
            t_old: step.t_old,
            h,
            u0,
            u1,
            d0,
            d1,
            c4,
        }
    }

    /// ε̇ at time `t` inside the step.
    #[inline]
    fn at(&self, t: f64) -> f64 {
        let s = (t - self.t_old) / self.h;
        let s1 = 1.0 - s;
        let (s2, s12) = (s * s, s1 * s1);
        // Hermite basis: h00 = (1 + 2s)(1 − s)², h10 = s(1 − s)², h01 = s²(3 − 2s),
        // h11 = −s²(1 − s).
        (1.0 + 2.0 * s) * s12 * self.u0 + s * s12 * self.d0 + s2 * (3.0 - 2.0 * s) * self.u1
            - s2 * s1 * self.d1
            + self.c4 * s2 * s12
    }
}

impl PowerMeter {
    /// A meter for the PTO of a run of one coordinate (state `[ε, ε̇]`).
    pub fn new(pto: impl Into<Pto>) -> Self {
        Self::of_coordinate(pto.into(), 0, 1)
    }

    /// A meter for the PTO on coordinate `i` of a run of `n` coordinates (state
    /// `[q, q̇]`: the angle at `i`, the rate at `n + i`).
    pub fn for_coordinate(pto: impl Into<Pto>, i: usize, n: usize) -> Self {
        Self::of_coordinate(pto.into(), i, n + i)
    }

    fn of_coordinate(pto: Pto, angle: usize, rate: usize) -> Self {
        PowerMeter {
            pto,
            angle,
            rate,
            t_first: None,
            t_last: 0.0,
            energy_j: 0.0,
            max_w: 0.0,
            t_max: f64::NAN,
        }
    }

    fn candidate(&mut self, t: f64, eps: f64, eps_dot: f64) {
        let p = self.pto.power(t, eps, eps_dot);
        if p > self.max_w || self.t_max.is_nan() {
            self.max_w = p;
            self.t_max = t;
        }
    }

    /// The energy absorbed so far, J.
    pub fn energy_j(&self) -> f64 {
        self.energy_j
    }

    /// The time span observed so far, s.
    pub fn span(&self) -> f64 {
        self.t_first.map_or(0.0, |t0| self.t_last - t0)
    }

    /// The mean absorbed power over the span observed, `energy / span`, W (0 before any
    /// step).
    pub fn mean_w(&self) -> f64 {
        let span = self.span();
        if span > 0.0 {
            self.energy_j / span
        } else {
            0.0
        }
    }

    /// The largest absorbed power seen, W (0 before any step).
    pub fn max_w(&self) -> f64 {
        self.max_w
    }

    /// When the largest power was seen, s (NaN before any step).
    pub fn t_max(&self) -> f64 {
        self.t_max
    }
}

impl PowerMeter {
    /// The energy absorbed in one step, J.
    fn step_energy<const N: usize>(&self, step: &Step<'_, N>) -> f64 {
        let (t0, t1) = (step.t_old, step.t_new);
        let (a, r) = (self.angle, self.rate);
        let damper = |pto: &Pto| {
            let rate = RateQuartic::new(step, a, r);
            energy(|t| rate.at(t), t0, t1, |t| pto.c_pto(t))
        };
        match self.pto.control {
            Control::Damper => damper(&self.pto),
            // ∫ k ε ε̇ dt = k Δ(ε²)/2 exactly.
            Control::SpringDamper { stiffness } => {
                let (e0, e1) = (step.y_old[a], step.y_new[a]);
                damper(&self.pto) + 0.5 * stiffness * (e1 - e0) * (e1 + e0)
            }
            _ => crate::analysis::power::gauss_legendre_8(
                |t| {
                    let y = step.dense(t);
                    self.pto.power(t, y[a], y[r])
                },
                t0,
                t1,
            ),
        }
    }
}

impl<const N: usize> Observer<N> for PowerMeter {
    fn observe(&mut self, step: &Step<'_, N>) -> ControlFlow<()> {
        let (t0, t1) = (step.t_old, step.t_new);
        let r = self.rate;
        if self.t_first.is_none() {
            self.t_first = Some(t0);
            self.candidate(t0, step.y_old[self.angle], step.y_old[r]);
        }
        self.t_last = t1;
        self.energy_j += self.step_energy(step);
        self.candidate(t1, step.y_new[self.angle], step.y_new[r]);
        // An extreme of the rate inside the step: its derivative changes sign.
        let (a0, a1) = (step.f_old[r], step.f_new[r]);
        if a0 * a1 < 0.0 {
            let t = brent(|t| step.dense_derivative(t)[r], t0, t1, a0, a1);
            let y = step.dense(t);
            self.candidate(t, y[self.angle], y[r]);
        }
        ControlFlow::Continue(())
    }
}
