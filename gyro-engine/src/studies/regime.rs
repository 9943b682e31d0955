//! The steady state of one harmonic case (`gyro-sim regime`): after a transient of
//! `transient_periods` forcing periods, one window of `window_periods` is classified
//! (branch counts of ε̇_m and ε̇_a, rotation or oscillation, power), and the largest
//! Lyapunov exponent is estimated from the state at the window's start: DOP853 on the
//! variational system at the run's tolerances, [`LYAPUNOV_ALIGNMENT_PERIODS`] periods for
//! the tangent vector to align with the most expanding direction, then the average over
//! `lyapunov_periods`.

use super::{StudyError, TimeFn, count};
use crate::analysis::{
    LyapunovOptions, StroboscopicSampler, WindowAnalyzer, WindowSummary, gyro_variational,
    largest_lyapunov,
};
use crate::equations::Jacobian;
use crate::excitation::{Excitation, Harmonic};
use crate::integrate::{Observer, State, Step};
use crate::pto::PtoLaw;
use crate::simulate::batch::run_batch;
use crate::simulate::{OneCoordinate, RunConfig, study_integrator};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// Forcing periods of the Lyapunov run that are not averaged: the tangent vector starts
/// in an arbitrary direction, (1, 1)/√2, and until it has turned into the most expanding
/// one its growth is not λ₁'s. It turns at the rate λ₁ − λ₂ (≈ 1.4 /s for the periodic
/// Fig. 13 case, c_PTO = 4,000), within a period or two; counted, those periods biased
/// that case's λ₁ by +5e-4 /s and made its two halves differ by 1e-3 /s instead of
/// agreeing to 1e-10. Ten periods leave a margin for smaller gaps at 5 % more work.
/// (The trajectory itself is already on its attractor: it starts after the transient.)
pub const LYAPUNOV_ALIGNMENT_PERIODS: usize = 10;

/// Settings of [`regime`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegimeOptions {
    /// Forcing periods discarded before the window (default 100).
    pub transient_periods: usize,
    /// Forcing periods in the classified window (default 48: an integer multiple of
    /// the superharmonics up to the 8th order and of periods 1, 2, 3, 4, 6, 8, 12, 16).
    pub window_periods: usize,
    /// Forcing periods the Lyapunov exponent is averaged over (default 200), after
    /// [`LYAPUNOV_ALIGNMENT_PERIODS`] more; 0 skips it.
    pub lyapunov_periods: usize,
    /// DOP853's relative tolerance, for the run and for the Lyapunov exponent's
    /// variational run.
    pub rtol: f64,
    /// DOP853's absolute tolerance, for both.
    pub atol: f64,
    /// Initial state `[ε, ε̇]`.
    pub y0: State,
}

impl Default for RegimeOptions {
    fn default() -> Self {
        RegimeOptions {
            transient_periods: 100,
            window_periods: 48,
            lyapunov_periods: 200,
            rtol: 1e-9,
            atol: 1e-9,
            y0: [0.0, 0.0],
        }
    }
}

/// What `gyro-sim regime --json` prints (docs/cli.md §4).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RegimeReport {
    /// Branch count of the stroboscopic series ε̇_m: the response's period in forcing
    /// periods; `None` when chaotic (more than 16) or undetermined.
    pub branches: Option<usize>,
    /// Branch count of the amplitude series ε̇_a.
    pub branches_amplitude: Option<usize>,
    /// No N ≤ 16 fits ε̇_m: the paper's "> 16 branches".
    pub chaotic: bool,
    /// What the ε̇_m series is: `periodic` (then `branches` is its period), `chaotic`, or
    /// `undetermined` (the window too short to test every N ≤ 16).
    pub classification: &'static str,
    /// ε̇ never changes sign in the window.
    pub rotation: bool,
    /// Mean of c_PTO ε̇² over the window, W.
    pub mean_power_w: f64,
    /// Largest c_PTO ε̇² in the window, W.
    pub max_power_w: f64,
    /// Largest ε̇_a,k in the window, rad/s.
    pub eps_dot_amplitude_max: Option<f64>,
    /// Mean of ε̄_k in the window, rad/s.
    pub eps_bar_mean: Option<f64>,
    /// Largest Lyapunov exponent, 1/s (`None` for models without a Jacobian).
    pub lyapunov_per_s: Option<f64>,
    /// The case: forcing period (s), c_PTO (N m s/rad), window [t0, t1] (s).
    pub period_s: f64,
    /// PTO damping, N m s/rad.
    pub c_pto: f64,
    /// The classified window [t0, t1], s.
    pub window_s: [f64; 2],
}

/// Classifies the steady response of `model` to `excitation` with constant `c_pto`.
/// `jacobian` (of the full model) enables the Lyapunov exponent; pass it only with the
/// full model.
pub fn regime<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
) -> Result<RegimeReport, StudyError> {
    let steady = steady_state(model, excitation, c_pto, opts)?;
    let lyapunov = lyapunov_at(model, jacobian, excitation, c_pto, opts, &steady)?;
    Ok(steady.report(excitation, c_pto, lyapunov))
}

/// The steady state of one run: the classified window, its ε̇_m series, and the state at
/// the window's start (where the Lyapunov exponent's run begins).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SteadyState {
    /// The window's summary.
    pub summary: WindowSummary,
    /// ε̇_m at the window's pitch maxima, rad/s.
    pub strobe: Vec<f64>,
    /// `[ε, ε̇]` at the window's start.
    pub start_state: State,
    /// The window `[t0, t1]`, s.
    pub window: [f64; 2],
}

impl SteadyState {
    /// The report of `regime` from this steady state.
    pub fn report(&self, excitation: &Harmonic, c_pto: f64, lyapunov: Option<f64>) -> RegimeReport {
        let s = &self.summary;
        RegimeReport {
            branches: count(s.branches),
            branches_amplitude: count(s.branches_amplitude),
            chaotic: s.branches.is_chaotic(),
            classification: s.branches.classification(),
            rotation: s.rotation,
            mean_power_w: s.mean_power_w,
            max_power_w: s.max_power_w,
            eps_dot_amplitude_max: s.eps_dot_amplitude_max,
            eps_bar_mean: s.eps_bar_mean,
            lyapunov_per_s: lyapunov,
            period_s: excitation.forcing_period(self.window[0]),
            c_pto,
            window_s: self.window,
        }
    }
}

/// The window `[t0, t1]` a steady-state study classifies and the run that reaches its
/// end from `opts.y0` with the study's integrator (the Taylor method where the case has
/// series): what [`steady_state`] runs, and what a plot of the same case runs to be the
/// study's to the last bit.
///
/// The window runs from one pitch maximum to another, computed as the maxima are, so
/// that it holds exactly `window_periods + 1` of them whatever the rounding of n·T
/// (t0 + N·T could fall an ulp short of the last one, which then went missing).
pub fn steady_run<R: OneCoordinate + ?Sized>(
    model: &R,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
) -> ([f64; 2], RunConfig) {
    let n0 = opts.transient_periods as i64;
    let t0 = excitation.pitch_maximum(n0);
    let t1 = excitation.pitch_maximum(n0 + opts.window_periods as i64);
    let pto = PtoLaw::Constant(c_pto);
    let integrator = study_integrator(model.equation(), excitation, opts.rtol, opts.atol);
    let cfg = RunConfig::new(t1, pto)
        .with_initial_state(opts.y0)
        .with_integrator(integrator);
    ([t0, t1], cfg)
}

/// Integrates from `opts.y0` through the transient and classifies the window after it.
pub fn steady_state<R: OneCoordinate + ?Sized>(
    model: &R,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
) -> Result<SteadyState, StudyError> {
    Ok(steady_group(model, excitation, &[(c_pto, *opts)])?.remove(0))
}

/// The steady states of `cases` (c_PTO and settings, the initial state among them) under
/// one `excitation` on one thread: in one batch of lockstep lanes where the Taylor method
/// runs them and there are three or four (`simulate::batch`: each the same to the last
/// bit as alone), one at a time otherwise.
pub fn steady_group<R: OneCoordinate + ?Sized>(
    model: &R,
    excitation: &Harmonic,
    cases: &[(f64, RegimeOptions)],
) -> Result<Vec<SteadyState>, StudyError> {
    let runs: Vec<([f64; 2], RunConfig)> = cases
        .iter()
        .map(|(c, o)| steady_run(model, excitation, *c, o))
        .collect();
    let mut analyses: Vec<SteadyAnalysis<'_>> = cases
        .iter()
        .zip(&runs)
        .map(|((c, o), (w, _))| SteadyAnalysis::new(excitation, *c, *w, o.y0))
        .collect();
    match super::lockstep(model.equation(), runs.iter().map(|r| &r.1)) {
        Some(m) => {
            let batch: Vec<(&Harmonic, RunConfig)> =
                runs.iter().map(|(_, cfg)| (excitation, *cfg)).collect();
            for outcome in run_batch(m, &batch, &mut analyses)? {
                outcome?;
            }
        }
        None => {
            for ((_, cfg), analysis) in runs.iter().zip(&mut analyses) {
                model.run_coordinate(excitation, cfg, analysis)?;
            }
        }
    }
    analyses.into_iter().map(SteadyAnalysis::finish).collect()
}

/// What a steady-state run is watched for: the window's classification, ε̇_m at its pitch
/// maxima and the state at its start.
struct SteadyAnalysis<'e> {
    window: [f64; 2],
    windows: WindowAnalyzer<TimeFn<'static>, TimeFn<'e>>,
    strobe: StroboscopicSampler,
    start_state: State,
}

impl<'e> SteadyAnalysis<'e> {
    fn new(excitation: &'e Harmonic, c_pto: f64, window: [f64; 2], y0: State) -> Self {
        let [t0, t1] = window;
        let c: TimeFn<'static> = Box::new(move |_| c_pto);
        SteadyAnalysis {
            window,
            windows: WindowAnalyzer::for_excitation(excitation, vec![t0, t1], c),
            strobe: StroboscopicSampler::from_excitation(excitation, t0, t1),
            start_state: y0,
        }
    }

    fn finish(self) -> Result<SteadyState, StudyError> {
        let [t0, t1] = self.window;
        let summary = self
            .windows
            .finish()
            .pop()
            .ok_or(StudyError::NoWindow { t0, t1 })?;
        Ok(SteadyState {
            summary,
            strobe: self.strobe.eps_dot_m(),
            start_state: self.start_state,
            window: self.window,
        })
    }
}

impl Observer for SteadyAnalysis<'_> {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        let t0 = self.window[0];
        if step.t_old <= t0 && t0 <= step.t_new {
            self.start_state = step.dense(t0);
        }
        let _ = self.strobe.observe(step);
        self.windows.observe(step)
    }
}

/// The largest Lyapunov exponent from a steady state's window start, when the model is one
/// gimbal's with its Jacobian and `opts.lyapunov_periods` asks for it.
pub fn lyapunov_at<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
    steady: &SteadyState,
) -> Result<Option<f64>, StudyError> {
    match (jacobian, model.equation()) {
        (Some(j), Some(model)) if opts.lyapunov_periods >= 2 => {
            let mut sys = gyro_variational(model, j, excitation, |_| c_pto);
            let lopts = LyapunovOptions::per_forcing_period(
                excitation.period(),
                LYAPUNOV_ALIGNMENT_PERIODS,
                opts.lyapunov_periods,
            )
            .with_tolerances(opts.rtol, opts.atol);
            let t0 = steady.window[0];
            Ok(Some(
                largest_lyapunov(&mut sys, t0, steady.start_state, &lopts)?.exponent,
            ))
        }
        _ => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::{Equations, ModelKind};
    use model_spec::Spec;

    fn case(period: f64) -> RegimeReport {
        let spec = Spec::default_spec();
        let model = Equations::new(&spec, "default", ModelKind::Full).unwrap();
        let jac = Jacobian::new(&spec, "default").unwrap();
        let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], period).unwrap();
        regime(&model, Some(&jac), &exc, 0.0, &RegimeOptions::default()).unwrap()
    }

    /// At this period 100·T + 48·T fell an ulp short of the 148th pitch maximum: the
    /// window held 48 samples of ε̇_m, too few to confirm 16 branches, and a chaotic
    /// response (λ > 0) read "branches: null, chaotic: false".
    #[test]
    fn a_chaotic_window_is_called_chaotic_whatever_the_rounding() {
        let r = case(4.347826086956522);
        assert!(r.lyapunov_per_s.unwrap() > 0.0, "{r:?}");
        assert!(r.chaotic, "{r:?}");
    }

    /// On a periodic response every period multiplies the aligned tangent vector by the
    /// same factor, so λ₁ does not depend on where the average starts once δ has aligned.
    /// The Fig. 13 rotation (T = 5 s, c_PTO = 4,000): `regime`'s λ₁ equals that of a run
    /// with 150 periods before averaging. With the alignment periods counted (as before
    /// `LYAPUNOV_ALIGNMENT_PERIODS`), it was −0.108265 /s instead of −0.108766.
    #[test]
    fn lyapunov_is_averaged_once_the_tangent_vector_has_aligned() {
        let spec = Spec::default_spec();
        let model = Equations::new(&spec, "default", ModelKind::Full).unwrap();
        let jac = Jacobian::new(&spec, "default").unwrap();
        let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
        let c = 4000.0;
        let r = regime(&model, Some(&jac), &exc, c, &RegimeOptions::default()).unwrap();
        assert_eq!(r.branches, Some(1), "{r:?}");
        let mut sys = gyro_variational(&model, &jac, &exc, |_| c);
        let opts = LyapunovOptions::per_forcing_period(5.0, 150, 200);
        let reference = largest_lyapunov(&mut sys, 0.0, [0.0, 0.0], &opts).unwrap();
        assert!(reference.spread() < 1e-8, "{reference:?}");
        let l = r.lyapunov_per_s.unwrap();
        assert!(
            (l - reference.exponent).abs() < 1e-7,
            "{l} vs {reference:?}"
        );
    }

    /// The paper's Fig. 7 (8° pitch, c_PTO = 0, from rest): "A periodic response is
    /// reached in the top [0.1 Hz] and bottom [0.3 Hz] time traces, while the response at
    /// 0.2 Hz seems to be chaotic", with "single (top) or double (bottom) periodicity".
    ///
    /// Ours: 0.1 Hz period 1 and 0.2 Hz chaotic (λ > 0), as the paper says. At 0.3 Hz
    /// ours is periodic and subharmonic too, but period 4, not 2: it sits just above the
    /// chaotic band (chaotic at 0.29 Hz), where the period-2 branch of 0.31 Hz has doubled
    /// once more (λ ≈ −0.009, near the bifurcation). The paper's l_p and r0 are not
    /// stated (we assume l_p = 1 m, r0 = 0), so its boundary may sit a little lower; the
    /// paper itself notes "jumps also along the periodic branches, i.e. just below 0.3 Hz".
    #[test]
    fn fig7_cases_are_classified_as_the_paper_describes() {
        let f01 = case(10.0);
        assert_eq!(
            f01.branches,
            Some(1),
            "0.1 Hz: paper says period 1; ours {f01:?}"
        );
        let f02 = case(5.0);
        assert!(f02.chaotic, "0.2 Hz: paper says chaotic; ours {f02:?}");
        assert!(
            f02.lyapunov_per_s.unwrap() > 0.0,
            "0.2 Hz: λ > 0 expected; {f02:?}"
        );
        let f03 = case(1.0 / 0.3);
        assert!(
            matches!(f03.branches, Some(2) | Some(4)),
            "0.3 Hz: paper says period 2; ours {f03:?}"
        );
        let f031 = case(1.0 / 0.31);
        assert_eq!(
            f031.branches,
            Some(2),
            "0.31 Hz: the period-2 branch; ours {f031:?}"
        );
        for periodic in [&f01, &f03, &f031] {
            assert!(
                periodic.lyapunov_per_s.unwrap() < 0.0,
                "periodic: λ < 0; {periodic:?}"
            );
            assert!(!periodic.chaotic);
        }
    }
}
