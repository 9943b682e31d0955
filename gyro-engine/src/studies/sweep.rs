//! PTO damping sweeps (`gyro-sim sweep-pto`): the steady regime at fixed values of c_PTO,
//! and the paper's way (§4.3, Figs. 12–13), one long run with c_PTO varying slowly and
//! linearly in time, the mean power taken as the moving average over 24 forcing periods.

use super::regime::{RegimeOptions, RegimeReport, regime};
use super::{Progress, StudyError};
use crate::analysis::{
    MeanPowerPoint, MovingMeanPower, WindowAnalyzer, WindowSummary, boundaries_by_cycles,
};
use crate::equations::Jacobian;
use crate::excitation::{Excitation, Harmonic};
use crate::integrate::Step;
use crate::pto::PtoLaw;
use crate::simulate::{OneCoordinate, RunConfig, study_integrator};
use serde::Serialize;

/// The best of a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepOptimum {
    /// PTO damping, N m s/rad.
    pub c_pto: f64,
    /// Mean absorbed power, W.
    pub mean_power_w: f64,
}

/// The steady regime at each damping of `c_values`, in parallel, in input order.
pub fn sweep_fixed<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_values: &[f64],
    opts: &RegimeOptions,
    progress: &dyn Progress,
) -> Result<Vec<RegimeReport>, StudyError> {
    super::par_cases(c_values, progress, |&c| {
        regime(model, jacobian, excitation, c, opts)
    })
}

/// The point of largest mean power (the first of equals).
pub fn optimum(points: &[RegimeReport]) -> Option<SweepOptimum> {
    best(points.iter().map(|p| (p.c_pto, p.mean_power_w)))
}

/// Of the points `(c_PTO, mean power)`, the one of largest mean power (the first of
/// equals).
pub fn best(points: impl Iterator<Item = (f64, f64)>) -> Option<SweepOptimum> {
    points.fold(None, |best, (c_pto, mean_power_w)| match best {
        Some(b) if b.mean_power_w >= mean_power_w => Some(b),
        _ => Some(SweepOptimum {
            c_pto,
            mean_power_w,
        }),
    })
}

/// One point of a ramp: the 24-period moving mean power and the c_PTO at its centre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RampPoint {
    /// Centre of the averaging window, s.
    pub t_s: f64,
    /// PTO damping, N m s/rad.
    pub c_pto: f64,
    /// Mean absorbed power, W.
    pub mean_power_w: f64,
}

/// The ramp's optimum: the largest moving-mean power and where it is.
pub type RampOptimum = SweepOptimum;

/// The outcome of a ramp run.
#[derive(Clone, Debug, PartialEq)]
pub struct RampSweep {
    /// The moving mean power along the ramp.
    pub points: Vec<RampPoint>,
    /// Per-window classification (windows of 24 forcing periods).
    pub windows: Vec<WindowSummary>,
    /// The best point after the start-up window, if any.
    pub optimum: Option<RampOptimum>,
}

/// One run of `ramp_periods` forcing periods with c_PTO rising linearly from `c0` to
/// `c1` (the paper's slowly varying damping). The first moving window is the transient
/// from rest and is not a candidate for the optimum.
pub fn ramp_sweep<R: OneCoordinate + ?Sized>(
    model: &R,
    excitation: &Harmonic,
    c0: f64,
    c1: f64,
    ramp_periods: usize,
    opts: &RegimeOptions,
) -> Result<RampSweep, StudyError> {
    let duration = ramp_periods as f64 * excitation.period();
    let law = PtoLaw::Ramp { c0, c1, duration };
    let integrator = study_integrator(
        model.equation(),
        excitation,
        &law.into(),
        opts.rtol,
        opts.atol,
    );
    let cfg = RunConfig::new(duration, law)
        .with_initial_state(opts.y0)
        .with_integrator(integrator);
    let marks = excitation.pitch_maxima(0.0, duration);
    let mut meter = MovingMeanPower::new(marks.clone(), MovingMeanPower::PAPER_CYCLES);
    let bounds = boundaries_by_cycles(&marks, MovingMeanPower::PAPER_CYCLES);
    let mut windows = WindowAnalyzer::for_excitation(excitation, bounds, |t| law.c_pto(t));
    model.run_coordinate(excitation, &cfg, &mut |step: &Step<'_>| {
        meter.observe(step, |t| law.c_pto(t));
        windows.observe(step)
    })?;
    let points: Vec<RampPoint> = meter
        .take()
        .into_iter()
        .map(|p: MeanPowerPoint| RampPoint {
            t_s: p.t_centre(),
            c_pto: p.c_pto,
            mean_power_w: p.mean_w,
        })
        .collect();
    let warm = MovingMeanPower::PAPER_CYCLES as f64 * excitation.period();
    let optimum = best(
        points
            .iter()
            .filter(|p| p.t_s > warm)
            .map(|p| (p.c_pto, p.mean_power_w)),
    );
    Ok(RampSweep {
        points,
        windows: windows.finish(),
        optimum,
    })
}
