//! Responses to slow chirps (`gyro-sim chirp-map`, the paper's Figs. 8–11): along an up or
//! down chirp of pitch, per window of forcing cycles, the largest ε̇_a, the mean ε̄, the
//! branch counts and rotation, against the instantaneous frequency; optionally the raw
//! series ε̇_a, ε̄ and ε̇_m against frequency for plotting.

use super::{Progress, StudyError, TimeFn, count};
use crate::analysis::{
    ExtremaTracker, StroboscopicSampler, WindowAnalyzer, amplitude_mean_series,
    boundaries_by_cycles,
};
use crate::excitation::{Chirp, Direction, Excitation, Sweep};
use crate::integrate::{Observer, Step};
use crate::model::EquationOfMotion;
use crate::pto::PtoLaw;
use crate::simulate::batch::run_batch;
use crate::simulate::{OneCoordinate, RunConfig, study_integrator};
use serde::Serialize;
use std::ops::ControlFlow;

/// Settings of a chirp study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChirpMapOptions {
    /// Run length, s (the paper: 30,000).
    pub duration: f64,
    /// Shortest and longest period, s (the paper: 3 to 15).
    pub period_range: (f64, f64),
    /// Which of frequency or period is linear in time.
    pub sweep: Sweep,
    /// Forcing cycles per analysis window (48 admits branch counts up to 16).
    pub window_cycles: usize,
    /// Constant PTO damping, N m s/rad (the paper's free response: 0).
    pub c_pto: f64,
    /// DOP853's relative tolerance.
    pub rtol: f64,
    /// DOP853's absolute tolerance.
    pub atol: f64,
    /// Keep the raw series for plotting.
    pub keep_series: bool,
}

impl Default for ChirpMapOptions {
    fn default() -> Self {
        ChirpMapOptions {
            duration: 30_000.0,
            period_range: (3.0, 15.0),
            sweep: Sweep::Frequency,
            window_cycles: 48,
            c_pto: 0.0,
            rtol: 1e-9,
            atol: 1e-9,
            keep_series: false,
        }
    }
}

/// One analysis window along a chirp.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ChirpWindow {
    /// The instantaneous forcing frequency at the window centre, Hz.
    pub frequency_hz: f64,
    /// The instantaneous forcing period at the window centre, s.
    pub period_s: f64,
    /// Largest ε̇_a,k in the window, rad/s (none without two extremes).
    pub eps_dot_amplitude_max: Option<f64>,
    /// Mean of |ε̄_k| in the window, rad/s.
    pub eps_bar_mean: Option<f64>,
    /// Branch count of ε̇_m (none when chaotic or undetermined).
    pub branches: Option<usize>,
    /// Branch count of ε̇_a.
    pub branches_amplitude: Option<usize>,
    /// Whether the ε̇_m series has more than 16 branches.
    pub chaotic: bool,
    /// `periodic`, `chaotic` or `undetermined`: what the ε̇_m series of the window is.
    pub classification: &'static str,
    /// Whether ε̇ never changes sign in the window.
    pub rotation: bool,
}

/// A raw series point against the instantaneous frequency.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeriesPoint {
    /// The instantaneous forcing frequency at the window centre, Hz.
    pub frequency_hz: f64,
    /// The series value (ε̇_a, ε̄ or ε̇_m), rad/s.
    pub value: f64,
}

/// The response to one chirp.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChirpResponse {
    /// Pitch amplitude θ_a, degrees.
    pub amplitude_deg: f64,
    /// `up` or `down`.
    pub direction: String,
    /// The analysis windows in time order.
    pub windows: Vec<ChirpWindow>,
    /// ε̇_a against frequency (only with `keep_series`).
    #[serde(skip)]
    pub amplitude: Vec<SeriesPoint>,
    /// ε̄ against frequency (only with `keep_series`).
    #[serde(skip)]
    pub mean: Vec<SeriesPoint>,
    /// ε̇_m (ε̇ at the pitch maxima) against frequency (only with `keep_series`).
    #[serde(skip)]
    pub strobe: Vec<SeriesPoint>,
}

/// The pitch chirp of `amplitude_deg` and the run along it (by the Taylor method where
/// `equation`, the model's one-coordinate equation if it is one, has series).
fn chirp_case(
    equation: Option<&(dyn EquationOfMotion + Sync)>,
    amplitude_deg: f64,
    direction: Direction,
    opts: &ChirpMapOptions,
) -> Result<(Chirp, RunConfig), StudyError> {
    let amplitude = [0.0, amplitude_deg.to_radians(), 0.0];
    let chirp = Chirp::new(
        amplitude,
        opts.period_range,
        opts.duration,
        direction,
        opts.sweep,
    )?;
    let pto = PtoLaw::Constant(opts.c_pto);
    let integrator = study_integrator(equation, &chirp, opts.rtol, opts.atol);
    let cfg = RunConfig::new(opts.duration, pto).with_integrator(integrator);
    Ok((chirp, cfg))
}

/// What a chirp's run is watched for: its windows, and the raw series when kept.
struct Analysis<'e> {
    chirp: &'e Chirp,
    keep_series: bool,
    windows: WindowAnalyzer<TimeFn<'static>, TimeFn<'e>>,
    extrema: ExtremaTracker,
    strobe: StroboscopicSampler,
}

impl<'e> Analysis<'e> {
    fn new(chirp: &'e Chirp, opts: &ChirpMapOptions) -> Self {
        let marks = chirp.pitch_maxima(0.0, opts.duration);
        let bounds = boundaries_by_cycles(&marks, opts.window_cycles);
        let c = opts.c_pto;
        let strobe_times = if opts.keep_series { marks } else { Vec::new() };
        Analysis {
            chirp,
            keep_series: opts.keep_series,
            windows: WindowAnalyzer::for_excitation(chirp, bounds, Box::new(move |_| c)),
            extrema: ExtremaTracker::new(),
            strobe: StroboscopicSampler::new(strobe_times),
        }
    }

    /// The response, once the run is over.
    fn finish(self, amplitude_deg: f64, direction: Direction) -> ChirpResponse {
        let windows = self
            .windows
            .finish()
            .into_iter()
            .map(|w| ChirpWindow {
                frequency_hz: w.frequency_hz,
                period_s: w.forcing_period,
                eps_dot_amplitude_max: w.eps_dot_amplitude_max,
                eps_bar_mean: w.eps_bar_mean,
                branches: count(w.branches),
                branches_amplitude: count(w.branches_amplitude),
                chaotic: w.branches.is_chaotic(),
                classification: w.branches.classification(),
                rotation: w.rotation,
            })
            .collect();
        let chirp = self.chirp;
        let at = |t: f64, value: f64| SeriesPoint {
            frequency_hz: chirp.frequency(t),
            value,
        };
        let series = amplitude_mean_series(self.extrema.extremes());
        ChirpResponse {
            amplitude_deg,
            direction: direction.to_string(),
            windows,
            amplitude: series.iter().map(|p| at(p.t, p.amplitude)).collect(),
            mean: series.iter().map(|p| at(p.t, p.mean)).collect(),
            strobe: self
                .strobe
                .samples()
                .iter()
                .map(|s| at(s.t, s.eps_dot))
                .collect(),
        }
    }
}

impl Observer for Analysis<'_> {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        if self.keep_series {
            let _ = self.extrema.observe(step);
            let _ = self.strobe.observe(step);
        }
        self.windows.observe(step)
    }
}

/// The response of `model` to a pitch chirp of `amplitude_deg`.
pub fn chirp_response<R: OneCoordinate + ?Sized>(
    model: &R,
    amplitude_deg: f64,
    direction: Direction,
    opts: &ChirpMapOptions,
) -> Result<ChirpResponse, StudyError> {
    Ok(chirp_group(model, &[(amplitude_deg, direction)], opts)?.remove(0))
}

/// The responses to `cases` (amplitude in degrees, direction) on one thread: in one
/// batch of lockstep lanes where the Taylor method runs them and there are three or four
/// (`simulate::batch`: each the same to the last bit as alone), one at a time otherwise.
pub fn chirp_group<R: OneCoordinate + ?Sized>(
    model: &R,
    cases: &[(f64, Direction)],
    opts: &ChirpMapOptions,
) -> Result<Vec<ChirpResponse>, StudyError> {
    let runs = cases
        .iter()
        .map(|&(a, d)| chirp_case(model.equation(), a, d, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let mut analyses: Vec<Analysis<'_>> =
        runs.iter().map(|(c, _)| Analysis::new(c, opts)).collect();
    match super::lockstep(model.equation(), runs.iter().map(|r| &r.1)) {
        Some(m) => {
            let batch: Vec<(&Chirp, RunConfig)> = runs.iter().map(|(c, cfg)| (c, *cfg)).collect();
            for outcome in run_batch(m, &batch, &mut analyses)? {
                outcome?;
            }
        }
        None => {
            for ((chirp, cfg), analysis) in runs.iter().zip(&mut analyses) {
                model.run_coordinate(chirp, cfg, analysis)?;
            }
        }
    }
    Ok(analyses
        .into_iter()
        .zip(cases)
        .map(|(an, &(a, d))| an.finish(a, d))
        .collect())
}

/// Responses for every amplitude and direction, in parallel, in input order
/// (amplitude-major). Where the Taylor method runs them (a model with series), they run
/// in batches of [`LANES`](crate::series::LANES) lanes (`par_batched`); the responses
/// are the same to the last bit.
pub fn chirp_map<R: OneCoordinate + ?Sized>(
    model: &R,
    amplitudes_deg: &[f64],
    directions: &[Direction],
    opts: &ChirpMapOptions,
    progress: &dyn Progress,
) -> Result<Vec<ChirpResponse>, StudyError> {
    let cases = super::grid(amplitudes_deg, directions);
    let batched = match cases.first() {
        Some(&(a, d)) => super::taylor(&chirp_case(model.equation(), a, d, opts)?.1),
        None => false,
    };
    super::par_batched(
        &cases,
        progress,
        batched,
        |&(a, d)| chirp_response(model, a, d, opts),
        |group| chirp_group(model, group, opts),
    )
}
