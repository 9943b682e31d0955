//! The paper's studies, as library functions that the commands and the figures share:
//! the steady regime of one harmonic case ([`regime`]), PTO damping sweeps with fixed
//! values or a slow ramp ([`sweep`]), responses to chirps ([`chirp_map`]) and the map of
//! the best mean power over periods and amplitudes ([`power_map`]); the mean power against
//! the waves' heading ([`heading`]); and beyond the paper,
//! the coexisting attractors of a case and their basins ([`attractors`]) and the
//! continuation of its periodic orbits with their Floquet multipliers and bifurcations
//! ([`continuation`]).
//!
//! Sweeps run their cases in parallel with rayon. Every case is computed independently
//! of the others and collected in input order, so the results do not depend on the
//! number of threads.

pub mod attractors;
pub mod chirp_map;
pub mod continuation;
pub mod heading;
pub mod optimize;
pub mod power_map;
pub mod regime;
pub mod sweep;

#[cfg(test)]
pub(crate) mod taylor_tests;

use crate::integrate::IntegrateError;

pub use attractors::{
    Attractor, AttractorOptions, Census, attractors, census, census_from, converged_steady_state,
    grid_states, quasi_random_states,
};
pub use chirp_map::{
    ChirpMapOptions, ChirpResponse, ChirpWindow, SeriesPoint, chirp_group, chirp_map,
    chirp_response,
};
pub use heading::{
    HeadingOptions, HeadingPoint, hull_heading_sweep, prescribed_heading_sweep, slope_split,
};
pub use optimize::{
    Bound, Evaluate, Evaluation, Objective, OptimizeCase, OptimizeOptions, OptimizeReport, Point,
    Robustness, SeaState, Variable, optimize,
};
pub use power_map::{
    PowerMapOptions, PowerPoint, hull_power_map, hull_power_point, power_map, power_point,
};
pub use regime::{RegimeOptions, RegimeReport, SteadyState, regime};
pub use sweep::{
    RampOptimum, RampPoint, RampSweep, SweepOptimum, best, optimum, ramp_group, ramp_sweep,
    sweep_fixed,
};

/// A study that could not be carried out.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A run failed.
    #[error("integration failed: {0}")]
    Integrate(#[from] IntegrateError),
    /// The excitation could not be built.
    #[error("{0}")]
    Excitation(#[from] crate::excitation::ExcitationError),
    /// The Lyapunov exponent could not be estimated.
    #[error("Lyapunov exponent: {0}")]
    Lyapunov(#[from] crate::analysis::LyapunovError),
    /// A continuation could not start or go on.
    #[error("continuation: {0}")]
    Continuation(String),
    /// A hull run could not be set up (a heading outside the BEM data, a state that
    /// does not fit).
    #[error("{0}")]
    Hull(String),
    /// An optimisation could not start or go on.
    #[error("{0}")]
    Optimize(String),
    /// The run ended before the analysis window did.
    #[error("the run did not cover the analysis window [{t0}, {t1}] s")]
    NoWindow {
        /// Start of the window, s.
        t0: f64,
        /// End of the window, s.
        t1: f64,
    },
}

/// Something that shows how far a long job has got (a progress bar): told the amount of
/// work once, then ticked per finished case. `()` shows nothing.
pub trait Progress: Sync {
    /// The total number of cases about to run.
    fn begin(&self, _total: u64) {}
    /// One case done.
    fn tick(&self) {}
    /// What is being worked on.
    fn message(&self, _msg: &str) {}
}

impl Progress for () {}

/// Runs `case` on every element of `cases` in parallel, ticking `progress` as each
/// finishes; results come back in input order, so they do not depend on the thread count.
pub(crate) fn par_cases<C, R>(
    cases: &[C],
    progress: &dyn Progress,
    case: impl Fn(&C) -> Result<R, StudyError> + Sync,
) -> Result<Vec<R>, StudyError>
where
    C: Sync,
    R: Send,
{
    use rayon::prelude::*;
    cases
        .par_iter()
        .map(|c| {
            let r = case(c);
            progress.tick();
            r
        })
        .collect()
}

/// As [`par_cases`], with `batch` running groups of [`LANES`](crate::series::LANES)
/// consecutive cases together when `batched` (the Taylor method's lockstep lanes,
/// `simulate::batch`): a batch's round costs the same however many lanes it fills, so a
/// remainder of fewer than three cases runs one at a time. Results in input order.
pub(crate) fn par_batched<C, R>(
    cases: &[C],
    progress: &dyn Progress,
    batched: bool,
    one: impl Fn(&C) -> Result<R, StudyError> + Sync,
    batch: impl Fn(&[C]) -> Result<Vec<R>, StudyError> + Sync,
) -> Result<Vec<R>, StudyError>
where
    C: Sync,
    R: Send,
{
    if !batched {
        return par_cases(cases, progress, one);
    }
    let groups: Vec<&[C]> = cases
        .chunks(crate::series::LANES)
        .flat_map(|g| {
            if batch_fits(g.len()) {
                vec![g]
            } else {
                g.chunks(1).collect()
            }
        })
        .collect();
    let done = par_cases(&groups, &(), |g| {
        let r = match g {
            [c] => one(c).map(|r| vec![r]),
            _ => batch(g),
        };
        for _ in 0..g.len() {
            progress.tick();
        }
        r
    })?;
    Ok(done.into_iter().flatten().collect())
}

/// Whether `n` cases are worth a batch: at most [`LANES`](crate::series::LANES), and at
/// least three (a round costs the same however many lanes it fills).
pub(crate) fn batch_fits(n: usize) -> bool {
    (3..=crate::series::LANES).contains(&n)
}

/// Whether a case's run takes the Taylor method with the damper (and so may join a
/// batch: the lanes build no other law's torque).
pub(crate) fn taylor(cfg: &crate::simulate::RunConfig) -> bool {
    matches!(cfg.integrator, crate::simulate::Integrator::Taylor(_)) && cfg.pto.is_damper()
}

/// The model's one-coordinate equation when the runs `cfgs` can go in one batch of
/// lockstep lanes: there is such an equation, the runs fill a batch ([`batch_fits`])
/// and each takes the Taylor method.
pub(crate) fn lockstep<'m, 'c>(
    equation: Option<&'m (dyn crate::model::EquationOfMotion + Sync)>,
    cfgs: impl ExactSizeIterator<Item = &'c crate::simulate::RunConfig>,
) -> Option<&'m (dyn crate::model::EquationOfMotion + Sync)> {
    let mut cfgs = cfgs;
    let fits = batch_fits(cfgs.len());
    equation.filter(|_| fits && cfgs.all(taylor))
}

/// A function of time (c_PTO, the forcing period) boxed for a window analyser.
pub(crate) type TimeFn<'a> = Box<dyn Fn(f64) -> f64 + 'a>;

/// Every pair `(a, b)` of `outer × inner`, `outer`-major in input order (the cases of a
/// grid).
pub(crate) fn grid<A: Copy, B: Copy>(outer: &[A], inner: &[B]) -> Vec<(A, B)> {
    outer
        .iter()
        .flat_map(|&a| inner.iter().map(move |&b| (a, b)))
        .collect()
}

/// The count of a branch classification as JSON wants it: the number, or none.
pub(crate) fn count(b: crate::analysis::BranchCount) -> Option<usize> {
    b.branches()
}
