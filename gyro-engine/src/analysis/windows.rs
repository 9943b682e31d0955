//! Windowed summaries of a run: split it into consecutive windows `[b_k, b_{k+1}]` (e.g.
//! every n forcing cycles along a chirp or a c_PTO ramp, or the one steady-state window of
//! `gyro-sim regime`) and report, per window, what the paper reads off its Figs. 8–13:
//! the branch counts of ε̇_m and ε̇_a, rotation or oscillation, mean and maximum absorbed
//! power, the largest ε̇_a and the mean ε̄, at the window's centre time, forcing frequency
//! and c_PTO.
//!
//! [`WindowAnalyzer`] is one integrator observer doing all of it, streaming: it keeps the
//! extremes and stroboscopic samples of the current window only.
//!
//! Definitions per window `[t_s, t_e]`:
//!
//! * extremes p_k: those with `t_s ≤ t_k < t_e` (a window owns its start); the ε̇_a/ε̄
//!   series pairs consecutive extremes of the window ([`series`](super::series));
//! * ε̇_m: the pitch maxima in `[t_s, t_e]` (both ends: with boundaries on pitch maxima a
//!   window of n cycles has n + 1 samples, the shared one counted in both windows);
//! * branch counts: [`branch_count_with`] over the window's ε̇_m and ε̇_a series (the
//!   every-point rule of [`branches`](super::branches));
//! * rotation: ε̇ never changes sign in the window, i.e. its extremes *and* its values at
//!   `t_s` and `t_e` are all of one strict sign ([`never_changes_sign`]);
//! * mean power: `∫ c_PTO ε̇² dt / (t_e − t_s)` on the dense output (exact quadrature,
//!   [`power_integral`]); max power: the largest `c_PTO ε̇²` at the extremes and the two
//!   ends — exact for a constant c_PTO (|ε̇| peaks there), and off by O(ċ_PTO) for a ramp;
//! * ε̇_a max and ε̄ mean: the largest ε̇_a,k and the mean of ε̄_k (`None` with fewer than
//!   two extremes in the window).

use super::branches::{BranchCount, BranchCriterion, branch_count_with};
use super::extremes::{ExtremaTracker, Extremum};
use super::power::power_integral;
use super::series::{amplitude_mean_series, never_changes_sign};
use super::strobe::{StrobeSample, StroboscopicSampler};
use super::{DenseStep, end_tolerance};
use crate::excitation::Excitation;
use serde::{Deserialize, Serialize};

/// What one window of a run shows (serializable: a case list's worker sends it to the
/// merge that groups a census).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WindowSummary {
    /// Window start t_s, s.
    pub t_start: f64,
    /// Window end t_e, s.
    pub t_end: f64,
    /// (t_s + t_e)/2, s.
    pub t_centre: f64,
    /// The forcing period at the centre, s.
    pub forcing_period: f64,
    /// 1 / forcing period at the centre, Hz.
    pub frequency_hz: f64,
    /// c_PTO at the centre, N m s/rad.
    pub c_pto: f64,
    /// Branch count of ε̇_m (the response's period in forcing periods); `regime`'s
    /// `branches`.
    pub branches: BranchCount,
    /// Branch count of ε̇_a; `regime`'s `branches_amplitude`.
    pub branches_amplitude: BranchCount,
    /// ε̇ never changes sign in the window.
    pub rotation: bool,
    /// Mean of P = c_PTO ε̇² over the window, W.
    pub mean_power_w: f64,
    /// Maximum of P in the window, W.
    pub max_power_w: f64,
    /// The largest ε̇_a,k in the window, rad/s.
    pub eps_dot_amplitude_max: Option<f64>,
    /// The mean of ε̄_k over the window, rad/s.
    pub eps_bar_mean: Option<f64>,
    /// Smallest ε̇ in the window, rad/s.
    pub eps_dot_min: f64,
    /// Largest ε̇ in the window, rad/s.
    pub eps_dot_max: f64,
    /// Number of extremes of ε̇ in the window.
    pub extremes: usize,
    /// Number of ε̇_m samples in the window.
    pub strobe_samples: usize,
}

/// Window boundaries every `cycles` forcing cycles: `marks[0], marks[n], marks[2n], …`
/// (marks: the pitch maxima). Empty if `cycles` is 0.
pub fn boundaries_by_cycles(marks: &[f64], cycles: usize) -> Vec<f64> {
    if cycles == 0 {
        return Vec::new();
    }
    marks.iter().step_by(cycles).copied().collect()
}

/// Window boundaries `t0 + k·width` for k = 0, 1, … up to `t1` (inclusive up to rounding).
/// Empty if `width` is not positive or the range is empty.
pub fn boundaries_by_duration(t0: f64, t1: f64, width: f64) -> Vec<f64> {
    if !(width > 0.0 && width.is_finite() && t0.is_finite() && t1 >= t0) {
        return Vec::new();
    }
    let tol = 8.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(width);
    (0..)
        .map(|k| t0 + k as f64 * width)
        .take_while(|t| *t <= t1 + tol)
        .collect()
}

/// The current window's running totals.
#[derive(Clone, Debug, Default)]
struct Accum {
    open: bool,
    extremes: Vec<Extremum>,
    strobe: Vec<f64>,
    energy: f64,
    min: f64,
    max: f64,
    max_power: f64,
    edge_values: [f64; 2],
}

impl Accum {
    fn see(&mut self, t: f64, eps_dot: f64, c: &impl Fn(f64) -> f64) {
        self.min = self.min.min(eps_dot);
        self.max = self.max.max(eps_dot);
        self.max_power = self.max_power.max(c(t) * eps_dot * eps_dot);
    }
}

/// Streaming per-window analysis: one observer for the extremes, ε̇_m, power and
/// classification of every window `[b_k, b_{k+1}]` of a run (see the module docs).
///
/// `c_pto(t)` gives the PTO damping (e.g. `|t| law.c_pto(t)` for a
/// [`PtoLaw`](crate::pto::PtoLaw)), `forcing_period(t)` the instantaneous forcing period
/// (e.g. `|t| excitation.forcing_period(t)`). A window is reported once the steps have
/// covered it entirely; a window that begins before the first step, or is still open when
/// the run ends, is not.
pub struct WindowAnalyzer<C, P> {
    boundaries: Vec<f64>,
    idx: usize,
    extrema: ExtremaTracker,
    strobe: StroboscopicSampler,
    c_pto: C,
    forcing_period: P,
    criterion: BranchCriterion,
    acc: Accum,
    done: Vec<WindowSummary>,
    /// Per-step buffers, reused.
    scratch_extremes: Vec<Extremum>,
    scratch_strobe: Vec<StrobeSample>,
}

impl<C: Fn(f64) -> f64, P: Fn(f64) -> f64> WindowAnalyzer<C, P> {
    /// Windows between consecutive `boundaries` (sorted here), ε̇_m sampled at
    /// `strobe_times` (the pitch maxima).
    pub fn new(boundaries: Vec<f64>, strobe_times: Vec<f64>, c_pto: C, forcing_period: P) -> Self {
        Self {
            boundaries: super::sorted_times(boundaries),
            idx: 0,
            extrema: ExtremaTracker::new(),
            strobe: StroboscopicSampler::new(strobe_times),
            c_pto,
            forcing_period,
            criterion: BranchCriterion::default(),
            acc: Accum::default(),
            done: Vec::new(),
            scratch_extremes: Vec::new(),
            scratch_strobe: Vec::new(),
        }
    }

    /// Uses another branch criterion (default: the paper's).
    pub fn with_criterion(mut self, criterion: BranchCriterion) -> Self {
        self.criterion = criterion;
        self
    }

    /// Uses an extrema tracker with `subdivisions` ε̈ samples per step.
    pub fn with_subdivisions(mut self, subdivisions: usize) -> Self {
        self.extrema = ExtremaTracker::with_subdivisions(subdivisions);
        self
    }

    /// Feeds one step (steps in order, contiguous).
    pub fn observe<S: DenseStep + ?Sized>(&mut self, step: &S) -> std::ops::ControlFlow<()> {
        let (t_old, t_new) = (step.t_old(), step.t_new());
        let tol = end_tolerance(step);
        // Nothing to do before the next window starts (e.g. during a transient) or after
        // the last one: the trackers resume cleanly at the next step's start.
        match self.boundaries.get(self.idx) {
            Some(&ws) if self.idx + 1 < self.boundaries.len() => {
                if !self.acc.open && ws > t_new + tol {
                    return std::ops::ControlFlow::Continue(());
                }
            }
            _ => return std::ops::ControlFlow::Continue(()),
        }
        let mut ext = std::mem::take(&mut self.scratch_extremes);
        let mut stb = std::mem::take(&mut self.scratch_strobe);
        ext.clear();
        stb.clear();
        self.extrema.observe_with(step, |e| ext.push(e));
        self.strobe.observe_with(step, |s| stb.push(s));
        while self.idx + 1 < self.boundaries.len() {
            let (ws, we) = (self.boundaries[self.idx], self.boundaries[self.idx + 1]);
            if ws > t_new + tol {
                break;
            }
            if !self.acc.open {
                if ws < t_old {
                    // Began before the run: cannot be complete.
                    self.idx += 1;
                    continue;
                }
                let v = step.dense(ws.min(t_new))[1];
                self.acc = Accum {
                    open: true,
                    min: v,
                    max: v,
                    edge_values: [v, v],
                    ..Accum::default()
                };
                self.acc.see(ws, v, &self.c_pto);
            }
            let (lo, hi) = (t_old.max(ws), t_new.min(we));
            self.acc.energy += power_integral(step, lo, hi, &self.c_pto);
            for e in ext.iter().filter(|e| e.t >= ws && e.t < we) {
                self.acc.extremes.push(*e);
                self.acc.see(e.t, e.value, &self.c_pto);
            }
            self.acc.strobe.extend(
                stb.iter()
                    .filter(|s| s.t >= ws && s.t <= we)
                    .map(|s| s.eps_dot),
            );
            if we > t_new + tol {
                break;
            }
            let v = step.dense(we.min(t_new))[1];
            self.acc.see(we, v, &self.c_pto);
            self.acc.edge_values[1] = v;
            let acc = std::mem::take(&mut self.acc);
            self.done.push(self.summarise(ws, we, acc));
            self.idx += 1;
        }
        self.scratch_extremes = ext;
        self.scratch_strobe = stb;
        std::ops::ControlFlow::Continue(())
    }

    fn summarise(&self, ws: f64, we: f64, acc: Accum) -> WindowSummary {
        let pts = amplitude_mean_series(&acc.extremes);
        let amps: Vec<f64> = pts.iter().map(|p| p.amplitude).collect();
        let (amp_max, mean) = if pts.is_empty() {
            (None, None)
        } else {
            (
                Some(amps.iter().fold(f64::NEG_INFINITY, |m, a| m.max(*a))),
                Some(pts.iter().map(|p| p.mean).sum::<f64>() / pts.len() as f64),
            )
        };
        let tc = 0.5 * (ws + we);
        let period = (self.forcing_period)(tc);
        let rotation =
            never_changes_sign(acc.extremes.iter().map(|e| e.value).chain(acc.edge_values));
        WindowSummary {
            t_start: ws,
            t_end: we,
            t_centre: tc,
            forcing_period: period,
            frequency_hz: 1.0 / period,
            c_pto: (self.c_pto)(tc),
            branches: branch_count_with(&acc.strobe, &self.criterion),
            branches_amplitude: branch_count_with(&amps, &self.criterion),
            rotation,
            mean_power_w: acc.energy / (we - ws),
            max_power_w: acc.max_power,
            eps_dot_amplitude_max: amp_max,
            eps_bar_mean: mean,
            eps_dot_min: acc.min,
            eps_dot_max: acc.max,
            extremes: acc.extremes.len(),
            strobe_samples: acc.strobe.len(),
        }
    }

    /// The windows completed so far.
    pub fn summaries(&self) -> &[WindowSummary] {
        &self.done
    }

    /// Takes the completed windows out (analysis continues).
    pub fn take(&mut self) -> Vec<WindowSummary> {
        std::mem::take(&mut self.done)
    }

    /// The completed windows (a window still open is dropped).
    pub fn finish(self) -> Vec<WindowSummary> {
        self.done
    }
}

impl<'e, C: Fn(f64) -> f64> WindowAnalyzer<C, Box<dyn Fn(f64) -> f64 + 'e>> {
    /// Windows between `boundaries` for a run under `excitation`: ε̇_m at its pitch maxima,
    /// its forcing period at the windows' centres.
    pub fn for_excitation<E: Excitation + ?Sized>(
        excitation: &'e E,
        boundaries: Vec<f64>,
        c_pto: C,
    ) -> Self {
        let (lo, hi) = boundaries
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), t| {
                (l.min(*t), h.max(*t))
            });
        let strobe = if lo <= hi {
            excitation.pitch_maxima(lo, hi)
        } else {
            Vec::new()
        };
        Self::new(
            boundaries,
            strobe,
            c_pto,
            Box::new(move |t| excitation.forcing_period(t)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{exact_steps, run_signal};
    use super::*;
    use crate::excitation::{Chirp, Direction, Harmonic, Sweep};
    use crate::pto::PtoLaw;
    use std::f64::consts::TAU;

    #[test]
    fn boundary_helpers() {
        let marks: Vec<f64> = (0..10).map(|k| k as f64 * 2.0).collect();
        assert_eq!(boundaries_by_cycles(&marks, 4), [0.0, 8.0, 16.0]);
        assert!(boundaries_by_cycles(&marks, 0).is_empty());
        assert_eq!(
            boundaries_by_duration(1.0, 2.0, 0.25),
            [1.0, 1.25, 1.5, 1.75, 2.0]
        );
        assert_eq!(boundaries_by_duration(0.0, 0.3, 0.1).len(), 4);
        assert!(boundaries_by_duration(0.0, 1.0, 0.0).is_empty());
    }

    /// A run that changes regime half way: an oscillation keeping the forcing period
    /// (ε̇_m: 1 branch), then — blended in over a few seconds — a rotation with a period
    /// doubling (ε̇_m: 2 branches).
    #[test]
    fn windows_see_the_regime_change() {
        let period = 4.0;
        let w = TAU / period;
        let tc = 48.0 * period;
        let g = move |t: f64| 0.5 * (1.0 + ((t - tc) / 0.5).tanh());
        let dg = move |t: f64| 0.5 / 0.5 / ((t - tc) / 0.5).cosh().powi(2);
        let osc = move |t: f64| (w * t).sin() + 0.3 * (3.0 * w * t).cos();
        let dosc = move |t: f64| w * (w * t).cos() - 0.9 * w * (3.0 * w * t).sin();
        let rot = move |t: f64| 3.0 + (w * t).sin() + 0.5 * (0.5 * w * t).cos();
        let drot = move |t: f64| w * (w * t).cos() - 0.25 * w * (0.5 * w * t).sin();
        let s = move |t: f64| (1.0 - g(t)) * osc(t) + g(t) * rot(t);
        let ds = move |t: f64| (1.0 - g(t)) * dosc(t) + g(t) * drot(t) + dg(t) * (rot(t) - osc(t));

        let exc = Harmonic::new([0.0, 0.1, 0.0], period).unwrap();
        let c = 250.0;
        let law = PtoLaw::Constant(c);
        let bounds = boundaries_by_cycles(&exc.pitch_maxima(0.0, 96.0 * period), 8);
        assert_eq!(bounds.len(), 13);
        let mut wa = WindowAnalyzer::for_excitation(&exc, bounds, |t| law.c_pto(t));
        run_signal(s, ds, 0.0, 96.0 * period, 1e-11, f64::INFINITY, |st| {
            wa.observe(st)
        });
        let ws = wa.finish();
        assert_eq!(ws.len(), 12);
        for (k, x) in ws.iter().enumerate() {
            assert!((x.t_start - 32.0 * k as f64).abs() < 1e-9);
            assert!((x.frequency_hz - 0.25).abs() < 1e-15);
            assert_eq!(x.c_pto, c);
            assert_eq!(x.strobe_samples, 9);
            // Brute-force extremes of ε̇ and of P on a fine grid.
            let grid = (0..=32_000).map(|i| x.t_start + i as f64 * 1e-3);
            let (lo, hi) = grid.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), t| {
                (l.min(s(t)), h.max(s(t)))
            });
            assert!(
                (x.eps_dot_min - lo).abs() < 1e-6,
                "{k}: {} vs {lo}",
                x.eps_dot_min
            );
            assert!(
                (x.eps_dot_max - hi).abs() < 1e-6,
                "{k}: {} vs {hi}",
                x.eps_dot_max
            );
            let pmax = c * lo.abs().max(hi.abs()).powi(2);
            assert!((x.max_power_w - pmax).abs() < 1e-5 * pmax);
            let (amax, mean) = (x.eps_dot_amplitude_max.unwrap(), x.eps_bar_mean.unwrap());
            assert!(amax <= 0.5 * (hi - lo) + 1e-6);
            if k <= 4 {
                assert_eq!(x.branches, BranchCount::Periodic(1), "window {k}");
                assert!(x.branches_amplitude.branches().is_some(), "window {k}");
                assert!(!x.rotation);
                // mean of c (sin² + 0.09 cos²) = c · 0.545.
                assert!((x.mean_power_w - c * 0.545).abs() < 1e-8 * c, "{x:?}");
                assert!(mean < amax);
            }
            if k >= 7 {
                assert_eq!(x.branches, BranchCount::Periodic(2), "window {k}");
                assert!(x.branches_amplitude.branches().is_some(), "window {k}");
                assert!(x.rotation);
                // c (9 + ½ + ⅛) over whole periods of every harmonic.
                assert!((x.mean_power_w - c * 9.625).abs() < 1e-8 * c, "{x:?}");
                assert!((mean - 3.0).abs() < 0.5, "{mean}");
            }
        }
        // The windows straddling the change are not 1- or 2-periodic.
        assert!(ws[5].branches.branches().is_none() || ws[6].branches.branches().is_none());
    }

    #[test]
    fn windows_along_a_chirp_report_centre_frequency_and_ramp() {
        let chirp = Chirp::new(
            [0.0, 0.1, 0.0],
            (3.0, 6.0),
            900.0,
            Direction::Up,
            Sweep::Frequency,
        )
        .unwrap();
        let law = PtoLaw::Ramp {
            c0: 0.0,
            c1: 900.0,
            duration: 900.0,
        };
        // ε̇ locked to the chirp's phase: one branch of ε̇_m throughout.
        let s = |t: f64| 0.5 + chirp.phase(t).sin();
        let ds = |t: f64| chirp.phase(t).cos() * chirp.phase_rates(t).0;
        let bounds = boundaries_by_cycles(&chirp.pitch_maxima(0.0, 900.0), 20);
        let n = bounds.len() - 1;
        let mut wa = WindowAnalyzer::for_excitation(&chirp, bounds, |t| law.c_pto(t));
        exact_steps(0.0, 900.0, 0.7, &|_| 0.0, &s, &ds, |st| wa.observe(st));
        let ws = wa.finish();
        assert_eq!(ws.len(), n);
        for x in &ws {
            assert_eq!(x.branches, BranchCount::Periodic(1));
            assert_eq!(x.branches_amplitude, BranchCount::Periodic(1));
            assert!(!x.rotation);
            assert!((x.frequency_hz - chirp.frequency(x.t_centre)).abs() < 1e-12);
            assert!((x.c_pto - x.t_centre).abs() < 1e-9);
            assert!((x.eps_dot_amplitude_max.unwrap() - 1.0).abs() < 1e-9);
            assert!((x.eps_bar_mean.unwrap() - 0.5).abs() < 1e-9);
            // ⟨c ε̇²⟩ against composite Simpson on 20,000 intervals.
            let n = 20_000;
            let h = (x.t_end - x.t_start) / n as f64;
            let p = |t: f64| law.c_pto(t) * s(t) * s(t);
            let simpson = (0..=n)
                .map(|i| {
                    let wgt = if i == 0 || i == n {
                        1.0
                    } else {
                        2.0 + 2.0 * (i % 2) as f64
                    };
                    wgt * p(x.t_start + i as f64 * h)
                })
                .sum::<f64>()
                * h
                / 3.0
                / (x.t_end - x.t_start);
            assert!(
                (x.mean_power_w - simpson).abs() < 1e-9 * simpson,
                "{x:?} vs {simpson}"
            );
            // ≈ 0.75 c(t_c) − (dc/dt) T/2π: the ramp does not average out against sin φ.
            let approx = 0.75 * x.c_pto - x.forcing_period / TAU;
            assert!(
                (x.mean_power_w - approx).abs() < 0.02 * x.c_pto,
                "{x:?} vs {approx}"
            );
        }
        assert!(ws[0].frequency_hz < ws[n - 1].frequency_hz);
    }

    #[test]
    fn windows_outside_the_run_are_not_reported() {
        let mut wa = WindowAnalyzer::new(vec![0.0, 1.0, 2.0, 3.0, 4.0], vec![], |_| 1.0, |_| 1.0);
        // The run covers [0.5, 3.5]: only [1, 2] and [2, 3] are complete.
        exact_steps(0.5, 3.5, 0.3, &|_| 0.0, &|t| t.sin(), &|t| t.cos(), |st| {
            wa.observe(st)
        });
        let ws = wa.finish();
        assert_eq!(ws.len(), 2);
        assert_eq!((ws[0].t_start, ws[1].t_end), (1.0, 3.0));
        // ε̇ = sin t has its maximum at π/2 ∈ [1, 2]: one extremum, rotation (sin > 0).
        assert_eq!(ws[0].extremes, 1);
        assert!(ws[0].rotation);
        assert_eq!(ws[0].eps_dot_amplitude_max, None);
        assert!((ws[0].eps_dot_max - 1.0).abs() < 1e-12);
        assert_eq!(ws[0].branches, BranchCount::Undetermined);
        // [2, 3]: sin > 0 throughout, monotonic: no extremum, still rotation.
        assert_eq!(ws[1].extremes, 0);
        assert!(ws[1].rotation);
        assert!((ws[1].eps_dot_min - 3f64.sin()).abs() < 1e-12);
    }
}

#[cfg(test)]
mod gyro_tests {
    use super::*;
    use crate::analysis::{LyapunovOptions, gyro_variational, largest_lyapunov};
    use crate::equations::{Equations, Jacobian, ModelKind};
    use crate::excitation::Harmonic;
    use crate::integrate::{Dop853, Options, Solver, State, Step};
    use crate::model::EquationOfMotion;
    use model_spec::Spec;

    /// The paper's Fig. 13 case (θ_a = 8°, T = 5 s) on the default spec, at three c_PTO:
    /// chaotic unloaded, a single-branch rotation at 4,000 N m s/rad, chaotic again at
    /// 7,000 — and the largest Lyapunov exponent agrees with each classification. (The
    /// regime window of `gyro-sim regime`: 100 periods of transient, 48 analysed.)
    #[test]
    fn paper_fig13_regimes_and_their_lyapunov_exponents() {
        let spec = Spec::default_spec();
        let model = Equations::new(&spec, "default", ModelKind::Full).unwrap();
        let jac = Jacobian::new(&spec, "default").unwrap();
        let period = 5.0;
        let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], period).unwrap();
        for (c, periodic) in [(0.0, false), (4000.0, true), (7000.0, false)] {
            let mut rhs = |t: f64, y: &State| [y[1], model.eps_ddot(y[0], y[1], &exc.motion(t), c)];
            let bounds = vec![100.0 * period, 148.0 * period];
            let mut wa = WindowAnalyzer::for_excitation(&exc, bounds, |_| c);
            Dop853::new(Options::default())
                .integrate(
                    &mut rhs,
                    0.0,
                    [0.0, 0.0],
                    148.0 * period,
                    &mut |s: &Step<'_>| wa.observe(s),
                )
                .unwrap();
            let w = wa.finish();
            assert_eq!(w.len(), 1);
            let w = &w[0];
            assert_eq!(w.strobe_samples, 49);
            let mut var = gyro_variational(&model, &jac, &exc, |_| c);
            let opts = LyapunovOptions::per_forcing_period(period, 100, 200);
            let l = largest_lyapunov(&mut var, 0.0, [0.0, 0.0], &opts).unwrap();
            if periodic {
                assert_eq!(w.branches, BranchCount::Periodic(1), "c = {c}: {w:?}");
                assert_eq!(w.branches_amplitude, BranchCount::Periodic(1));
                assert!(w.rotation, "c = {c}: {w:?}");
                assert!(w.eps_dot_amplitude_max.unwrap() < w.eps_bar_mean.unwrap());
                assert!(l.exponent < -0.05, "c = {c}: {l:?}");
                assert!(w.mean_power_w > 0.0 && w.max_power_w > w.mean_power_w);
            } else {
                assert_eq!(w.branches, BranchCount::Chaotic, "c = {c}: {w:?}");
                assert!(!w.rotation);
                assert!(l.exponent > 0.05, "c = {c}: {l:?}");
            }
        }
    }
}
