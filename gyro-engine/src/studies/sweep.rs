//! PTO damping sweeps (`gyro-sim sweep-pto`): the steady regime at fixed values of c_PTO,
//! and the paper's way (§4.3, Figs. 12–13), one long run with c_PTO varying slowly and
//! linearly in time, the mean power taken as the moving average over 24 forcing periods.

use super::regime::{RegimeOptions, RegimeReport, lyapunov_at, regime};
use super::{Progress, StudyError, TimeFn};
use crate::analysis::{
    MeanPowerPoint, MovingMeanPower, WindowAnalyzer, WindowSummary, boundaries_by_cycles,
};
use crate::equations::Jacobian;
use crate::excitation::{Excitation, Harmonic};
use crate::integrate::{Observer, Step};
use crate::model::EquationOfMotion;
use crate::pto::PtoLaw;
use crate::simulate::batch::run_batch;
use crate::simulate::{OneCoordinate, RunConfig, study_integrator};
use serde::Serialize;
use std::ops::ControlFlow;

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
    // The steady states in batches of lockstep lanes where the Taylor method runs them
    // (each the same to the last bit as alone), then each one's Lyapunov exponent.
    let batched = c_values
        .first()
        .is_some_and(|&c| super::taylor(&super::regime::steady_run(model, excitation, c, opts).1));
    super::par_batched(
        c_values,
        progress,
        batched,
        |&c| regime(model, jacobian, excitation, c, opts),
        |group| {
            let cases: Vec<(f64, RegimeOptions)> = group.iter().map(|&c| (c, *opts)).collect();
            let steady = super::regime::steady_group(model, excitation, &cases)?;
            steady
                .iter()
                .zip(group)
                .map(|(s, &c)| {
                    let lyapunov = lyapunov_at(model, jacobian, excitation, c, opts, s)?;
                    Ok(s.report(excitation, c, lyapunov))
                })
                .collect()
        },
    )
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
    let one = std::slice::from_ref(excitation);
    Ok(ramp_group(model, one, c0, c1, ramp_periods, opts)?.remove(0))
}

/// The ramps `c0 → c1` over `ramp_periods` periods of each of `excitations`, on one
/// thread: in one batch of lockstep lanes where the Taylor method runs them and there are
/// three or four (each the same to the last bit as [`ramp_sweep`]), one at a time
/// otherwise.
pub fn ramp_group<R: OneCoordinate + ?Sized>(
    model: &R,
    excitations: &[Harmonic],
    c0: f64,
    c1: f64,
    ramp_periods: usize,
    opts: &RegimeOptions,
) -> Result<Vec<RampSweep>, StudyError> {
    let ramps: Vec<Ramp<'_>> = excitations
        .iter()
        .map(|e| Ramp::new(model.equation(), e, c0, c1, ramp_periods, opts))
        .collect();
    let mut analyses: Vec<RampAnalysis<'_>> = ramps.iter().map(RampAnalysis::new).collect();
    match super::lockstep(model.equation(), ramps.iter().map(|r| &r.cfg)) {
        Some(m) => {
            let cases: Vec<(&Harmonic, RunConfig)> =
                ramps.iter().map(|r| (r.excitation, r.cfg)).collect();
            for outcome in run_batch(m, &cases, &mut analyses)? {
                outcome?;
            }
        }
        None => {
            for (ramp, analysis) in ramps.iter().zip(&mut analyses) {
                model.run_coordinate(ramp.excitation, &ramp.cfg, analysis)?;
            }
        }
    }
    Ok(analyses.into_iter().map(RampAnalysis::finish).collect())
}

/// One ramp run: its excitation, law and configuration.
pub(crate) struct Ramp<'e> {
    excitation: &'e Harmonic,
    law: PtoLaw,
    pub(crate) cfg: RunConfig,
}

impl<'e> Ramp<'e> {
    /// The ramp `c0 → c1` over `ramp_periods` periods of `excitation`, by the Taylor method
    /// where `equation` (the model's one-coordinate equation, if it is one) has series.
    pub(crate) fn new(
        equation: Option<&(dyn EquationOfMotion + Sync)>,
        excitation: &'e Harmonic,
        c0: f64,
        c1: f64,
        ramp_periods: usize,
        opts: &RegimeOptions,
    ) -> Self {
        let duration = ramp_periods as f64 * excitation.period();
        let law = PtoLaw::Ramp { c0, c1, duration };
        let integrator = study_integrator(equation, excitation, opts.rtol, opts.atol);
        let cfg = RunConfig::new(duration, law)
            .with_initial_state(opts.y0)
            .with_integrator(integrator);
        Ramp {
            excitation,
            law,
            cfg,
        }
    }
}

/// What a ramp's run is watched for: the moving mean power and the windows.
pub(crate) struct RampAnalysis<'e> {
    period: f64,
    law: PtoLaw,
    meter: MovingMeanPower,
    windows: WindowAnalyzer<TimeFn<'static>, TimeFn<'e>>,
}

impl<'e> RampAnalysis<'e> {
    pub(crate) fn new(ramp: &Ramp<'e>) -> Self {
        let (excitation, law) = (ramp.excitation, ramp.law);
        let marks = excitation.pitch_maxima(0.0, ramp.cfg.t_end);
        let meter = MovingMeanPower::new(marks.clone(), MovingMeanPower::PAPER_CYCLES);
        let bounds = boundaries_by_cycles(&marks, MovingMeanPower::PAPER_CYCLES);
        let windows = WindowAnalyzer::for_excitation(
            excitation,
            bounds,
            Box::new(move |t| law.c_pto(t)) as TimeFn<'static>,
        );
        RampAnalysis {
            period: excitation.period(),
            law,
            meter,
            windows,
        }
    }

    /// The sweep, once the run is over.
    pub(crate) fn finish(mut self) -> RampSweep {
        let points: Vec<RampPoint> = self
            .meter
            .take()
            .into_iter()
            .map(|p: MeanPowerPoint| RampPoint {
                t_s: p.t_centre(),
                c_pto: p.c_pto,
                mean_power_w: p.mean_w,
            })
            .collect();
        let warm = MovingMeanPower::PAPER_CYCLES as f64 * self.period;
        let optimum = best(
            points
                .iter()
                .filter(|p| p.t_s > warm)
                .map(|p| (p.c_pto, p.mean_power_w)),
        );
        RampSweep {
            points,
            windows: self.windows.finish(),
            optimum,
        }
    }
}

impl Observer for RampAnalysis<'_> {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        let law = self.law;
        self.meter.observe(step, |t| law.c_pto(t));
        self.windows.observe(step)
    }
}
