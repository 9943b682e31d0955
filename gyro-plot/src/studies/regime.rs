//! `gyro-sim regime --plot`: the steady state the command classified — ε̇ over the
//! classified window against time with the stroboscopic samples ε̇_m (ε̇ at the pitch
//! maxima) marked, and the window's phase portrait (ε mod 2π, ε̇) coloured by time.
//!
//! The engine's `regime` returns a report, not a trajectory, so [`compute`] integrates
//! again exactly as it does: from `opts.y0` at t = 0 to the window's end, with the same
//! model, excitation, constant c_PTO and DOP853 tolerances — the same steps, so the same
//! trajectory (the observers only read it). Of the window it keeps, in bounded memory,
//! ε̇ every T/[`SAMPLES_PER_PERIOD`] min/max-decimated ([`MinMaxSeries`]: every peak
//! survives), the last [`PHASE_POINTS`] of those samples for the portrait (the last 100
//! periods: a subsample of a periodic orbit at a fixed stride would alias onto a few
//! phases), the last [`MAX_STROBE`] samples of ε̇_m, and the window classified again by
//! regime's analyser (equal to the report's: a check).

use std::collections::VecDeque;
use std::ops::ControlFlow;
use std::path::Path;

use plotters::prelude::*;

use super::{Labels, STYLE};
use crate::draw::{self, Area, Axes, BarLabels, DrawResult, Phase, RenderError, Style, TimeBar};
use crate::plot::{MinMaxSeries, TIME_BUCKETS};
use gyro_engine::analysis::{StrobeSample, StroboscopicSampler, WindowAnalyzer, WindowSummary};
use gyro_engine::excitation::Harmonic;
use gyro_engine::integrate::{GridSampler, Step};
use gyro_engine::simulate::OneCoordinate;
use gyro_engine::studies::regime::steady_run;
use gyro_engine::studies::{RegimeOptions, StudyError};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 900);
/// Samples of the window per forcing period.
pub const SAMPLES_PER_PERIOD: f64 = 200.0;
/// The most samples in the phase portrait: the last 100 periods' (and one).
pub const PHASE_POINTS: usize = 100 * SAMPLES_PER_PERIOD as usize + 1;
/// The most samples of ε̇_m kept and marked: the last ones of the window.
pub const MAX_STROBE: usize = 5000;

/// The look of the phase portrait (narrower label areas, as in the figures).
const PHASE_STYLE: Style = STYLE.label_areas(52, 76);

/// What the plot shows: the classified window of one run.
pub struct RegimeTrace {
    /// The window `[t0, t1]`, s (regime's `window_s`).
    pub window_s: (f64, f64),
    /// The forcing period, s.
    pub period_s: f64,
    /// ε̇ over the window (rad/s against s), min/max-decimated.
    pub eps_dot: MinMaxSeries,
    /// The last [`PHASE_POINTS`] samples of the window, `[t (s), ε (rad), ε̇ (rad/s)]`.
    pub phase: Vec<[f64; 3]>,
    /// The number of samples of the window.
    pub samples: usize,
    /// The last [`MAX_STROBE`] samples of ε̇_m in the window, in time order.
    pub strobe: Vec<StrobeSample>,
    /// The number of samples of ε̇_m in the window.
    pub strobe_total: usize,
    /// The window as regime's analyser classifies it in this run (`None`: the run did not
    /// reach the window's end).
    pub summary: Option<WindowSummary>,
}

/// The last `cap` items pushed, in order, and how many were pushed.
struct Last<T> {
    cap: usize,
    items: VecDeque<T>,
    total: usize,
}

impl<T> Last<T> {
    fn new(cap: usize) -> Self {
        Last {
            cap: cap.max(1),
            items: VecDeque::new(),
            total: 0,
        }
    }

    fn push(&mut self, x: T) {
        if self.items.len() == self.cap {
            self.items.pop_front();
        }
        self.items.push_back(x);
        self.total += 1;
    }
}

/// Runs `regime`'s integration of `model` under `excitation` with constant `c_pto` and
/// keeps its window (see the module's documentation).
pub fn compute<M: OneCoordinate + ?Sized>(
    model: &M,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
) -> Result<RegimeTrace, StudyError> {
    // regime's run, so that the window is regime's to the last bit.
    let ([t0, t1], cfg) = steady_run(model, excitation, c_pto, opts);
    let mut eps_dot = MinMaxSeries::new(t0, t1, TIME_BUCKETS);
    let mut phase = Last::new(PHASE_POINTS);
    let mut strobe = Last::new(MAX_STROBE);
    let mut windows = WindowAnalyzer::for_excitation(excitation, vec![t0, t1], |_| c_pto);
    {
        let dt = excitation.period() / SAMPLES_PER_PERIOD;
        let mut grid = GridSampler::over(t0, dt, t1, |t, y: [f64; 2]| {
            eps_dot.push(t, y[1]);
            phase.push([t, y[0], y[1]]);
            ControlFlow::Continue(())
        });
        let mut sampler = StroboscopicSampler::from_excitation(excitation, t0, t1);
        let mut marks = |step: &Step<'_>| {
            sampler.observe_with(step, |s| strobe.push(s));
            ControlFlow::Continue(())
        };
        model.run_coordinate(excitation, &cfg, &mut (&mut grid, &mut marks, &mut windows))?;
    }
    Ok(RegimeTrace {
        window_s: (t0, t1),
        period_s: excitation.period(),
        eps_dot,
        samples: phase.total,
        phase: phase.items.into(),
        strobe_total: strobe.total,
        strobe: strobe.items.into(),
        summary: windows.finish().pop(),
    })
}

impl RegimeTrace {
    /// The ε̇ axis, rad/s: the window's ε̇ and ε̇_m, padded.
    pub fn eps_dot_range(&self) -> std::ops::Range<f64> {
        let ends = self.eps_dot.range().map(|(a, b)| [a, b]);
        let strobe = self.strobe.iter().map(|s| s.eps_dot);
        STYLE.padded(ends.into_iter().flatten().chain(strobe), false)
    }

    /// The times of the portrait's first and last sample, s (the window's if none).
    pub fn phase_span(&self) -> (f64, f64) {
        match (self.phase.first(), self.phase.last()) {
            (Some(a), Some(b)) if b[0] > a[0] => (a[0], b[0]),
            _ => self.window_s,
        }
    }

    /// The caption of the time series: which ε̇_m are marked.
    fn series_caption(&self) -> String {
        if self.strobe.len() < self.strobe_total {
            format!(
                "dε/dt over the classified window; red: the last {} of {} dε/dt_m",
                self.strobe.len(),
                self.strobe_total
            )
        } else {
            "dε/dt over the classified window; red: dε/dt_m at the pitch maxima".to_owned()
        }
    }

    /// The caption of the portrait: the window, or its last periods.
    fn phase_caption(&self) -> String {
        if self.phase.len() < self.samples {
            let (a, b) = self.phase_span();
            let periods = ((b - a) / self.period_s).round();
            format!("Phase portrait of the window's last {periods} periods")
        } else {
            "Phase portrait of the window".to_owned()
        }
    }
}

/// Draws the plot into the PNG file `path`: the title band, ε̇ against time on the left,
/// the phase portrait and its time colour bar on the right.
pub fn render(path: &Path, data: &RegimeTrace, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let (left, right) = body.split_horizontally(930);
        draw_series(&left, data)?;
        draw_phase(&right, data)
    })
}

/// Marker radius of `n` stroboscopic samples, px: small (and in the portrait without
/// their black outline) when they crowd.
fn marker(n: usize, portrait: bool) -> u32 {
    match (n > 400, portrait) {
        (true, _) => 2,
        (false, false) => 4,
        (false, true) => 5,
    }
}

/// ε̇ against time over the window, its zero line, and the ε̇_m as red dots.
fn draw_series(area: &Area<'_>, data: &RegimeTrace) -> DrawResult {
    let (t0, t1) = data.window_s;
    let y = data.eps_dot_range();
    let caption = data.series_caption();
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: &caption,
            x: t0..t1,
            y: y.clone(),
            x_desc: "time t (s)",
            y_desc: "dε/dt (rad/s)",
        },
        &STYLE,
    )?;
    if y.start < 0.0 && y.end > 0.0 {
        ch.draw_series(LineSeries::new([(t0, 0.0), (t1, 0.0)], draw::ZERO_LINE))?;
    }
    ch.draw_series(LineSeries::new(
        data.eps_dot.points(),
        draw::BLUE.stroke_width(1),
    ))?;
    let pts = data.strobe.iter().map(|s| (s.t, s.eps_dot));
    draw::dots(
        &mut ch,
        pts,
        draw::RED.mix(0.9),
        marker(data.strobe.len(), false),
    )
}

/// The phase portrait of the window (of its last periods if long), the ε̇_m as red
/// markers, and a colour bar of time under it.
fn draw_phase(area: &Area<'_>, data: &RegimeTrace) -> DrawResult {
    let (a, b) = data.phase_span();
    let strobe: Vec<[f64; 3]> = data
        .strobe
        .iter()
        .map(|s| [s.t, s.eps, s.eps_dot])
        .collect();
    let caption = data.phase_caption();
    let portrait = Phase {
        marker: marker(strobe.len(), true),
        ..Phase::line(&caption, &data.phase, &strobe, (a, b))
    };
    let bar = TimeBar {
        height: 60,
        labels: BarLabels {
            left: &format!("t = {} s", draw::num(a)),
            right: &format!("{} s", draw::num(b)),
            title: "line colour: time",
        },
        inset: (90, 30),
    };
    draw::phase_grid(area, (1, 1), &[portrait], &PHASE_STYLE, &bar, &STYLE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyro_engine::equations::{Equations, Jacobian, ModelKind};
    use gyro_engine::studies::regime;
    use model_spec::Spec;

    /// The rerun is regime's run: the same window, and the same classification, mean
    /// and largest power to the last bit (the mean is an integral over every step).
    #[test]
    fn the_window_is_regimes_to_the_last_bit() {
        let spec = Spec::default_spec();
        let model = Equations::new(&spec, "default", ModelKind::Full).unwrap();
        let jac = Jacobian::new(&spec, "default").unwrap();
        let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
        let opts = RegimeOptions {
            transient_periods: 10,
            window_periods: 16,
            lyapunov_periods: 0,
            ..RegimeOptions::default()
        };
        let report = regime(&model, Some(&jac), &exc, 4000.0, &opts).unwrap();
        let trace = compute(&model, &exc, 4000.0, &opts).unwrap();
        assert_eq!([trace.window_s.0, trace.window_s.1], report.window_s);
        let s = trace.summary.as_ref().unwrap();
        assert_eq!(s.mean_power_w, report.mean_power_w);
        assert_eq!(s.max_power_w, report.max_power_w);
        assert_eq!(s.branches.branches(), report.branches);
        assert_eq!(s.eps_dot_amplitude_max, report.eps_dot_amplitude_max);
        // 16 periods: 17 pitch maxima, a sample every T/200, all in the portrait.
        assert_eq!((trace.strobe.len(), trace.strobe_total), (17, 17));
        assert_eq!((trace.phase.len(), trace.samples), (3201, 3201));
        assert_eq!(trace.phase_span(), trace.window_s);
        let y = trace.eps_dot_range();
        assert!(trace.strobe.iter().all(|p| y.contains(&p.eps_dot)));
    }

    #[test]
    fn only_the_last_items_are_kept() {
        let mut l = Last::new(3);
        for k in 0..10 {
            l.push(k);
        }
        assert_eq!((Vec::from(l.items), l.total), (vec![7, 8, 9], 10));
    }

    /// A window of `periods` periods of 5 s from 50 s sampled as `compute` samples it,
    /// with its last `strobe_n` of `periods + 1` ε̇_m.
    fn synthetic(periods: usize, strobe_n: usize) -> RegimeTrace {
        let (t0, t1) = (50.0, 50.0 + 5.0 * periods as f64);
        let mut eps_dot = MinMaxSeries::new(t0, t1, TIME_BUCKETS);
        let mut phase = Last::new(PHASE_POINTS);
        for k in 0..=200 * periods {
            let t = t0 + 0.025 * k as f64;
            let y = [0.4 * t, 0.4 + 0.3 * (1.2566 * t).sin()];
            eps_dot.push(t, y[1]);
            phase.push([t, y[0], y[1]]);
        }
        let strobe = (0..strobe_n)
            .map(|k| {
                let t = t1 - 5.0 * (strobe_n - 1 - k) as f64;
                StrobeSample {
                    t,
                    eps: 0.4 * t,
                    eps_dot: 0.7,
                }
            })
            .collect();
        RegimeTrace {
            window_s: (t0, t1),
            period_s: 5.0,
            eps_dot,
            samples: phase.total,
            phase: phase.items.into(),
            strobe,
            strobe_total: periods + 1,
            summary: None,
        }
    }

    #[test]
    fn the_captions_say_what_part_of_a_long_window_is_shown() {
        let short = synthetic(16, 17);
        assert!(short.series_caption().ends_with("at the pitch maxima"));
        assert_eq!(short.phase_caption(), "Phase portrait of the window");
        let r = short.eps_dot_range();
        assert!(r.start < 0.1 && r.end > 0.7, "{r:?}");
        let long = synthetic(300, 250);
        assert!(
            long.series_caption()
                .ends_with("red: the last 250 of 301 dε/dt_m")
        );
        assert_eq!(long.phase.len(), PHASE_POINTS);
        assert_eq!(long.phase_span(), (1050.0, 1550.0));
        assert_eq!(
            long.phase_caption(),
            "Phase portrait of the window's last 100 periods"
        );
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("regime.png");
        let labels = Labels {
            title: "regime".into(),
            subtitle: "period 1".into(),
        };
        render(&path, &synthetic(16, 17), &labels).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
