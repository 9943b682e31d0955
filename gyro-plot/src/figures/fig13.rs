//! Fig. 13: 8° pitch, T = 5 s, c_PTO rising slowly and linearly — ε̇_a, ε̄ and the power
//! (per-period maxima and minima, 24-period moving mean) against c_PTO, rotation shaded;
//! above them, the steady regime at fixed values of c_PTO (`regime`), for comparison.

use std::ops::ControlFlow;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::classes::{self, Class, Span};
use super::{
    FigureError, FigureReport, Progress, STYLE, SharedData, Verdict, bounds, study_failed,
};
use crate::draw::{self, Area, Axes, Chart, DrawResult, PowerScale, Swatch};
use gyro_engine::analysis::{
    ExtremaTracker, MovingMeanPower, WindowAnalyzer, amplitude_mean_series, boundaries_by_cycles,
};
use gyro_engine::excitation::{Excitation, Harmonic};
use gyro_engine::integrate::GridSampler;
use gyro_engine::integrate::{Options, Step};
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::{Integrator, RunConfig, run};
use gyro_engine::studies::continuation::{BoundingBifurcation, OrbitBounds};
use gyro_engine::studies::{RegimeReport, StudyError};

/// The forcing period, s.
const PERIOD: f64 = 5.0;

const TITLE: &str = "8°, T = 5 s, slowly rising c_PTO: ε̇_a, ε̄, power";
const PAPER: &str = "\"The unloaded response with no external damping (c_PTO = 0) is chaotic, \
    and remains so until about 2,000 Nms/rad, apart from a narrow window of periodicity. \
    Beyond 2,000 Nms/rad, a large periodic region is found, firstly with 4 branches, then \
    with a single branch … a regime of rotation can be identified at the single branch … \
    further increasing the damping … leads the system back to chaos, specifically between \
    6,000 and 8,000 Nms/rad … beyond 8,000 Nms/rad the system becomes periodic once again … \
    the optimal c_PTO overall is just below 6,000 Nms/rad, within the rotation region but \
    close to the boundary with the chaotic region\".";

/// One half-cycle of ε̇ along the ramp: its amplitude and mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct HalfCycle {
    /// c_PTO at the half-cycle's end, N m s/rad.
    pub c_pto: f64,
    /// ε̇_a, half the distance between the two extremes, rad/s.
    pub amplitude: f64,
    /// ε̄, the mean of the two extremes, rad/s.
    pub mean: f64,
}

/// The absorbed power over one forcing period along the ramp (from pitch maximum to
/// pitch maximum).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PeriodPower {
    /// c_PTO at the period's middle, N m s/rad.
    pub c_pto: f64,
    /// The smallest sampled power (0 if ε̇ changed sign), W.
    pub min_w: f64,
    /// The largest sampled power, W.
    pub max_w: f64,
}

/// A point of the 24-period moving mean power along the ramp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct MeanPower {
    /// c_PTO at the window's centre, N m s/rad.
    pub c_pto: f64,
    /// The mean power over the window, W.
    pub mean_w: f64,
}

/// What the ramp run keeps.
pub(super) struct Fig13Ramp {
    /// ε̇_a and ε̄ per half-cycle of ε̇.
    pub half_cycles: Vec<HalfCycle>,
    /// The power per forcing period.
    pub periods: Vec<PeriodPower>,
    /// The 24-period moving mean power.
    pub mean: Vec<MeanPower>,
    /// The c_PTO spans of the 24-period windows in rotation, N m s/rad.
    pub rotation: Vec<Span>,
}

/// What Fig. 13 shows.
pub(super) struct Fig13Data<'a> {
    /// The run with c_PTO rising from 0 to `c_max`.
    pub ramp: Fig13Ramp,
    /// The steady states at fixed c_PTO = 0, `c_step`, …, `c_max` (the shared sweep).
    pub fixed: &'a [RegimeReport],
    /// The ramp's end value and the sweep's last value, N m s/rad.
    pub c_max: f64,
    /// The step of the fixed-c_PTO sweep, N m s/rad.
    pub c_step: f64,
    /// The ramp's length, forcing periods.
    pub ramp_cycles: usize,
    /// The bifurcations bounding the orbit at the ramp's optimum (`None`: no optimum), or
    /// why there are none.
    pub ramp_bounds: Option<Result<OrbitBounds, String>>,
    /// Those of the best fixed value's orbit: its c_PTO and its bounds.
    pub fixed_bounds: Option<(f64, Result<OrbitBounds, String>)>,
}

/// Makes Fig. 13 into `png` (compute, a tick for the ramp, draw, report).
pub(super) fn make(
    shared: &SharedData,
    png: &Path,
    progress: &dyn Progress,
) -> Result<FigureReport, FigureError> {
    let data = compute(shared)?;
    progress.tick();
    super::drawn(data, png, draw, report)
}

/// Runs the ramp; the fixed-c_PTO steady states are the shared T = 5 s sweep.
pub(super) fn compute(shared: &SharedData) -> Result<Fig13Data<'_>, FigureError> {
    let s = &shared.settings;
    let exc =
        Harmonic::from_degrees([0.0, 8.0, 0.0], PERIOD).map_err(|e| study_failed(13)(e.into()))?;
    let ramp = ramp(shared, &exc).map_err(study_failed(13))?;
    let mut data = Fig13Data {
        ramp,
        fixed: &shared.fixed_t5,
        c_max: s.c_max,
        c_step: s.c_step,
        ramp_cycles: s.fig13_ramp_cycles,
        ramp_bounds: None,
        fixed_bounds: None,
    };
    let best_fixed = data.best_fixed().map(|r| r.c_pto);
    let (ramp_bounds, fixed_bounds) = rayon::join(
        || {
            data.optimum()
                .map(|o| bounds::optimum_bounds(shared, PERIOD, o.c_pto))
        },
        || best_fixed.map(|c| (c, bounds::optimum_bounds(shared, PERIOD, c))),
    );
    data.ramp_bounds = ramp_bounds;
    data.fixed_bounds = fixed_bounds;
    Ok(data)
}

/// The smallest and largest power of each forcing period, from samples on a grid.
struct PeriodPowerTracker<'a> {
    /// The pitch maxima: the periods' edges, s.
    marks: &'a [f64],
    law: PtoLaw,
    /// The period being filled: `marks[idx]..marks[idx + 1]`.
    idx: usize,
    min_w: f64,
    max_w: f64,
    /// The last non-zero ε̇, rad/s.
    sign: f64,
    /// Whether ε̇ changed sign in the period.
    crossed: bool,
    periods: Vec<PeriodPower>,
}

impl<'a> PeriodPowerTracker<'a> {
    fn new(marks: &'a [f64], law: PtoLaw) -> Self {
        PeriodPowerTracker {
            marks,
            law,
            idx: 0,
            min_w: f64::INFINITY,
            max_w: 0.0,
            sign: 0.0,
            crossed: false,
            periods: Vec::new(),
        }
    }

    /// One grid sample: ε̇ (rad/s) at `t` (s).
    fn sample(&mut self, t: f64, eps_dot: f64) {
        let marks = self.marks;
        while self.idx + 1 < marks.len() && t >= marks[self.idx + 1] {
            if t > marks[0] && self.min_w.is_finite() {
                let c = self
                    .law
                    .c_pto(0.5 * (marks[self.idx] + marks[self.idx + 1]));
                self.periods.push(PeriodPower {
                    c_pto: c,
                    min_w: if self.crossed { 0.0 } else { self.min_w },
                    max_w: self.max_w,
                });
            }
            self.idx += 1;
            (self.min_w, self.max_w, self.crossed) = (f64::INFINITY, 0.0, false);
        }
        if t >= marks[0] {
            let p = self.law.power(t, eps_dot);
            self.min_w = self.min_w.min(p);
            self.max_w = self.max_w.max(p);
            if eps_dot * self.sign < 0.0 {
                self.crossed = true;
            }
            if eps_dot != 0.0 {
                self.sign = eps_dot;
            }
        }
    }
}

/// The ramp run: c_PTO from 0 to `c_max` over `fig13_ramp_cycles` periods, from rest.
fn ramp(shared: &SharedData, exc: &Harmonic) -> Result<Fig13Ramp, StudyError> {
    let s = &shared.settings;
    let duration = s.fig13_ramp_cycles as f64 * PERIOD;
    let law = PtoLaw::Ramp {
        c0: 0.0,
        c1: s.c_max,
        duration,
    };
    let cfg = RunConfig::new(duration, law).with_integrator(Integrator::Dop853(
        Options::with_tolerances(s.regime.rtol, s.regime.atol),
    ));
    let marks = exc.pitch_maxima(0.0, duration);
    let mut meter = MovingMeanPower::new(marks.clone(), MovingMeanPower::PAPER_CYCLES);
    let bounds = boundaries_by_cycles(&marks, MovingMeanPower::PAPER_CYCLES);
    let mut windows = WindowAnalyzer::for_excitation(exc, bounds, |t| law.c_pto(t));
    let mut extrema = ExtremaTracker::new();
    let mut power = PeriodPowerTracker::new(&marks, law);
    let mut grid = GridSampler::new(PERIOD / 200.0, |t, y: [f64; 2]| {
        power.sample(t, y[1]);
        ControlFlow::Continue(())
    });
    let mut mean_power = |step: &Step<'_>| {
        meter.observe(step, |t| law.c_pto(t));
        ControlFlow::Continue(())
    };
    run(
        &shared.full,
        exc,
        &cfg,
        &mut (&mut mean_power, &mut extrema, &mut windows, &mut grid),
    )?;
    let half_cycles = amplitude_mean_series(extrema.extremes())
        .into_iter()
        .map(|p| HalfCycle {
            c_pto: law.c_pto(p.t),
            amplitude: p.amplitude,
            mean: p.mean,
        })
        .collect();
    let mean = meter
        .take()
        .into_iter()
        .map(|p| MeanPower {
            c_pto: p.c_pto,
            mean_w: p.mean_w,
        })
        .collect();
    let rotation = windows
        .finish()
        .into_iter()
        .filter(|w| w.rotation)
        .map(|w| Span {
            lo: law.c_pto(w.t_start),
            hi: law.c_pto(w.t_end),
        })
        .collect();
    Ok(Fig13Ramp {
        half_cycles,
        periods: power.periods,
        mean,
        rotation,
    })
}

impl Fig13Data<'_> {
    /// The fixed value of largest mean power.
    fn best_fixed(&self) -> Option<&RegimeReport> {
        self.fixed
            .iter()
            .max_by(|a, b| a.mean_power_w.total_cmp(&b.mean_power_w))
    }

    /// The bifurcations bounding the ramp optimum's orbit, found.
    fn bifurcations(&self) -> Vec<&BoundingBifurcation> {
        match &self.ramp_bounds {
            Some(Ok(b)) => [&b.below, &b.above].into_iter().flatten().collect(),
            _ => Vec::new(),
        }
    }

    /// The largest moving mean power after the first window (the transient from rest),
    /// the first of equals.
    fn optimum(&self) -> Option<MeanPower> {
        let warm = MovingMeanPower::PAPER_CYCLES as f64 * self.c_max / self.ramp_cycles as f64;
        self.ramp
            .mean
            .iter()
            .filter(|p| p.c_pto > warm)
            .fold(None::<MeanPower>, |b, p| match b {
                Some(b) if b.mean_w >= p.mean_w => Some(b),
                _ => Some(*p),
            })
    }

    /// The right end of the c_PTO axis: 1.25 × the last c_PTO whose per-period peak power
    /// is at least 1 % of the largest, rounded up to 1000 (1000 to `c_max`), N m s/rad.
    fn x_top(&self) -> f64 {
        let periods = &self.ramp.periods;
        let peak_p = periods.iter().fold(0.0f64, |m, p| m.max(p.max_w));
        let c_drop = periods
            .iter()
            .filter(|p| p.max_w >= 0.01 * peak_p)
            .fold(0.0f64, |m, p| m.max(p.c_pto));
        ((1.25 * c_drop / 1000.0).ceil() * 1000.0).clamp(1000.0, self.c_max)
    }

    /// Whether the optimum lies in a rotation window of the ramp.
    fn optimum_in_rotation(&self) -> bool {
        self.optimum()
            .is_some_and(|o| self.ramp.rotation.iter().any(|s| s.contains(o.c_pto)))
    }
}

/// Draws the figure into `path`: the strip of fixed-c_PTO steady states, a legend, and
/// ε̇_a, ε̄ and the power along the ramp.
pub(super) fn draw(data: &Fig13Data<'_>, path: &Path) -> Result<(), FigureError> {
    let x_top = data.x_top();
    super::write_png(
        path,
        (1600, 1450),
        "Fig. 13 — 8° harmonic pitch, T = 5 s, c_PTO rising slowly: amplitude, mean and power",
        &format!(
            "One run of {} periods with c_PTO linear in time 0 → {} N m s/rad (shown to {}: P ≈ 0 \
             beyond). Shaded: 24-period windows in rotation (dε/dt never changes sign). Top: steady \
             state at fixed c_PTO (every {}). Dashed: the bifurcations bounding the optimum's \
             orbit, by continuation.",
            data.ramp_cycles,
            draw::num(data.c_max),
            draw::num(x_top),
            draw::num(data.c_step)
        ),
        |body| {
            let (strip, rest) = body.split_vertically(120);
            draw_strip(&strip, data.fixed, x_top, data.c_step)?;
            let (legend, rest) = rest.split_vertically(34);
            let panels = rest.split_evenly((3, 1));
            let amplitude = (
                "dε/dt_a (rad/s)",
                (|p| p.amplitude) as fn(&HalfCycle) -> f64,
            );
            draw_half_cycles(&panels[0], data, x_top, amplitude, draw::BLUE.mix(0.35))?;
            let mean = (
                "mean of extremes (rad/s)",
                (|p| p.mean) as fn(&HalfCycle) -> f64,
            );
            draw_half_cycles(&panels[1], data, x_top, mean, draw::GREEN.mix(0.35))?;
            draw_power(&panels[2], data, x_top)?;
            draw_legend(&legend)
        },
    )
}

/// The rotation windows shaded on `ch`.
fn shade_rotation(ch: &mut Chart<'_, '_>, ramp: &Fig13Ramp) -> DrawResult {
    for s in &ramp.rotation {
        draw::shade_x(ch, s.lo, s.hi, draw::ROTATION.mix(0.8))?;
    }
    Ok(())
}

/// One value per half-cycle (ε̇_a or ε̄, rad/s) against c_PTO, in `colour`.
fn draw_half_cycles(
    area: &Area<'_>,
    data: &Fig13Data<'_>,
    x_top: f64,
    (y_desc, value): (&str, fn(&HalfCycle) -> f64),
    colour: RGBAColor,
) -> DrawResult {
    let hc = &data.ramp.half_cycles;
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x: 0.0..x_top,
            y: STYLE.padded(hc.iter().map(value), true),
            x_desc: "",
            y_desc,
        },
        &STYLE.label_areas(30, 84),
    )?;
    shade_rotation(&mut ch, &data.ramp)?;
    draw::dots(&mut ch, hc.iter().map(|p| (p.c_pto, value(p))), colour, 1)?;
    mark_bifurcations(&mut ch, data, false)
}

/// The bifurcations bounding the ramp optimum's orbit as dashed vertical lines, named
/// when `named`.
fn mark_bifurcations(ch: &mut Chart<'_, '_>, data: &Fig13Data<'_>, named: bool) -> DrawResult {
    let (x, y) = (ch.x_range(), ch.y_range());
    for b in data.bifurcations() {
        if !x.contains(&b.param) {
            continue;
        }
        let line = [(b.param, y.start), (b.param, y.end)];
        ch.draw_series(DashedLineSeries::new(line, 8, 6, BLACK.stroke_width(2)))?;
        if named {
            let label = format!("{} {:.2}", b.kind, b.param);
            let at = (b.param, y.end - 0.06 * (y.end - y.start));
            ch.draw_series(std::iter::once(
                EmptyElement::at(at) + Text::new(label, (6, 0), STYLE.font(16)),
            ))?;
        }
    }
    Ok(())
}

/// The per-period maxima and minima of the power, its moving mean and the optimum.
fn draw_power(area: &Area<'_>, data: &Fig13Data<'_>, x_top: f64) -> DrawResult {
    let periods = &data.ramp.periods;
    let pmax = periods.iter().fold(0.0f64, |m, p| m.max(p.max_w));
    let scale = PowerScale::for_peak(pmax);
    let y_desc = format!("power P ({})", scale.unit);
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x: 0.0..x_top,
            y: STYLE.padded(periods.iter().map(|p| scale.apply(p.max_w)), true),
            x_desc: "c_PTO (N m s/rad)",
            y_desc: &y_desc,
        },
        &STYLE.label_areas(56, 84),
    )?;
    shade_rotation(&mut ch, &data.ramp)?;
    draw::dots(
        &mut ch,
        periods.iter().map(|p| (p.c_pto, scale.apply(p.max_w))),
        draw::RED.mix(0.45),
        1,
    )?;
    draw::dots(
        &mut ch,
        periods.iter().map(|p| (p.c_pto, scale.apply(p.min_w))),
        draw::BLUE.mix(0.6),
        1,
    )?;
    ch.draw_series(LineSeries::new(
        data.ramp
            .mean
            .iter()
            .filter(|p| p.c_pto <= x_top)
            .map(|p| (p.c_pto, scale.apply(p.mean_w))),
        BLACK.stroke_width(2),
    ))?;
    if let Some(o) = data.optimum() {
        ch.draw_series(std::iter::once(Circle::new(
            (o.c_pto, scale.apply(o.mean_w)),
            7,
            BLACK.stroke_width(2),
        )))?;
    }
    mark_bifurcations(&mut ch, data, true)
}

fn draw_legend(legend: &Area<'_>) -> DrawResult {
    let items: [(RGBAColor, &str, Swatch); 6] = [
        (draw::BLUE.to_rgba(), "dε/dt_a", Swatch::Dot),
        (
            draw::GREEN.to_rgba(),
            "mean of consecutive extremes",
            Swatch::Dot,
        ),
        (draw::RED.to_rgba(), "max P per period", Swatch::Dot),
        (draw::BLUE.mix(0.6), "min P per period", Swatch::Dot),
        (
            BLACK.to_rgba(),
            "24-period moving mean P (○ largest)",
            Swatch::Line,
        ),
        (draw::ROTATION.to_rgba(), "rotation", Swatch::Box),
    ];
    let mut xpos = 100;
    for (col, label, sw) in items {
        draw::legend_entry(legend, (xpos, 6), col, label, sw, &STYLE)?;
        xpos += 50 + 10 * label.chars().count() as i32;
    }
    Ok(())
}

/// The label of a run of one class in the strip: the branch count, `>16` or `?`.
fn strip_label(c: Class) -> String {
    match c {
        Class::Periodic(n) => n.to_string(),
        Class::Chaotic => ">16".to_owned(),
        Class::Undetermined => "?".to_owned(),
    }
}

/// The strip of fixed-c_PTO steady states up to `c_max` (N m s/rad): a cell per value
/// coloured by the ε̇_m branch count, with an orange foot where the response rotates.
fn draw_strip(area: &Area<'_>, fixed: &[RegimeReport], c_max: f64, step: f64) -> DrawResult {
    let mut ch = ChartBuilder::on(area)
        .caption(
            "steady state at fixed c_PTO: branches of dε/dt_m (numbers), rotation (orange foot)",
            STYLE.font(19),
        )
        .margin(STYLE.margin)
        .margin_right(STYLE.margin_right)
        .margin_bottom(4)
        .x_label_area_size(0)
        .y_label_area_size(STYLE.y_label_area)
        .build_cartesian_2d(0.0..c_max, 0.0..1.0)?;
    ch.configure_mesh().disable_mesh().disable_y_axis().draw()?;
    let half = 0.5 * step;
    let cell = |c: f64, y0: f64, y1: f64| [((c - half).max(0.0), y0), ((c + half).min(c_max), y1)];
    ch.draw_series(fixed.iter().filter(|r| r.c_pto <= c_max).map(|r| {
        let c = Class::of(r.branches, r.chaotic);
        Rectangle::new(cell(r.c_pto, 0.28, 1.0), c.colour().filled())
    }))?;
    ch.draw_series(
        fixed
            .iter()
            .filter(|r| r.rotation && r.c_pto <= c_max)
            .map(|r| Rectangle::new(cell(r.c_pto, 0.0, 0.24), draw::ORANGE.filled())),
    )?;
    // A label at the start of every run of one class, where the run is wide enough.
    let classes: Vec<(f64, Class)> = fixed
        .iter()
        .filter(|r| r.c_pto <= c_max)
        .map(|r| (r.c_pto, Class::of(r.branches, r.chaotic)))
        .collect();
    let mut k = 0;
    while k < classes.len() {
        let mut end = k;
        while end + 1 < classes.len() && classes[end + 1].1 == classes[k].1 {
            end += 1;
        }
        let (c, label) = (classes[k].1, strip_label(classes[k].1));
        let x0 = (classes[k].0 - half).max(0.0);
        let x1 = (classes[end].0 + half).min(c_max);
        let px = ch.backend_coord(&(x1, 0.5)).0 - ch.backend_coord(&(x0, 0.5)).0;
        if px >= 9 * label.len() as i32 + 6 {
            let colour = if c == Class::Chaotic { WHITE } else { BLACK };
            ch.draw_series(std::iter::once(Text::new(
                label,
                (0.5 * (x0 + x1), 0.64),
                STYLE
                    .font(15)
                    .color(&colour)
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            )))?;
        }
        k = end + 1;
    }
    Ok(())
}

/// The fixed-c_PTO steady states as runs of equal class: `0–1000: > 16 (chaotic);
/// 2000–5000: 1 branch (1 of ε̇_a), rotation; …` (c_PTO in N m s/rad).
fn fixed_listing(fixed: &[RegimeReport], c_step: f64) -> String {
    let items: Vec<(f64, (Class, Class, bool))> = fixed
        .iter()
        .map(|r| {
            let classes = (
                Class::of(r.branches, r.chaotic),
                Class::of(r.branches_amplitude, true),
                r.rotation,
            );
            (r.c_pto, classes)
        })
        .collect();
    classes::intervals(&items)
        .iter()
        .map(|x| {
            let (c, ca, rot) = x.class;
            let (lo, hi) = ((x.lo + 0.5 * c_step).max(0.0), x.hi - 0.5 * c_step);
            let span = if hi - lo < 0.5 * c_step {
                draw::num(lo)
            } else {
                format!("{}–{}", draw::num(lo), draw::num(hi))
            };
            let amp = match (c, ca) {
                (Class::Periodic(_), Class::Periodic(n)) => format!(" ({n} of ε̇_a)"),
                (Class::Periodic(_), _) => " (> 16 of ε̇_a)".to_owned(),
                _ => String::new(),
            };
            let rotation = if rot { ", rotation" } else { "" };
            format!("{span}: {}{amp}{rotation}", c.text())
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The paper's statements about the fixed-c_PTO states and the ramp's optimum, checked.
struct PaperChecks {
    /// Chaotic at c_PTO = 0.
    chaotic_at_0: bool,
    /// A periodic rotation of 1 branch between 2,000 and 6,000 N m s/rad.
    rotation_between: bool,
    /// Chaos again between 6,000 and 8,000 N m s/rad.
    chaos_again: bool,
    /// The c_PTO values above 8,000 N m s/rad.
    above: usize,
    /// Those with a period ≤ 16.
    above_periodic: usize,
    /// Those without, N m s/rad.
    exceptions: Vec<f64>,
    /// The ramp's optimum lies in rotation.
    optimum_in_rotation: bool,
    /// The margin from the ramp's optimum up to the fold bounding its orbit, relative to
    /// the optimum (`None`: no fold above it found).
    fold_margin: Option<f64>,
}

/// "Close to the boundary": the fold bounding the optimum's orbit within this fraction of
/// the optimal c_PTO.
const CLOSE: f64 = 0.05;

impl PaperChecks {
    fn of(data: &Fig13Data<'_>) -> PaperChecks {
        let fixed = data.fixed;
        let at = |c: f64| fixed.iter().find(|r| (r.c_pto - c).abs() < 1e-6);
        let in_range =
            |lo: f64, hi: f64| fixed.iter().filter(move |r| r.c_pto >= lo && r.c_pto <= hi);
        let above: Vec<&RegimeReport> = fixed.iter().filter(|r| r.c_pto > 8000.0).collect();
        PaperChecks {
            chaotic_at_0: at(0.0).is_some_and(|r| r.chaotic),
            rotation_between: in_range(2000.0, 6000.0).any(|r| r.rotation && r.branches == Some(1)),
            chaos_again: in_range(6000.0, 8000.0).any(|r| r.chaotic),
            above: above.len(),
            above_periodic: above.iter().filter(|r| r.branches.is_some()).count(),
            exceptions: above
                .iter()
                .filter(|r| r.branches.is_none())
                .map(|r| r.c_pto)
                .collect(),
            optimum_in_rotation: data.optimum_in_rotation(),
            fold_margin: match &data.ramp_bounds {
                Some(Ok(b)) => b
                    .above
                    .as_ref()
                    .filter(|a| a.kind == "fold")
                    .map(|a| a.margin_relative),
                _ => None,
            },
        }
    }

    /// The optimum close to the boundary: its orbit folds within [`CLOSE`] above it.
    fn near_fold(&self) -> bool {
        self.fold_margin.is_some_and(|m| (0.0..CLOSE).contains(&m))
    }

    /// Periodic beyond 8,000 N m s/rad: at least 90 % of the values there.
    fn periodic_beyond(&self) -> bool {
        self.above > 0 && 10 * self.above_periodic >= 9 * self.above
    }

    /// The six checks of the verdict.
    fn all(&self) -> [bool; 6] {
        [
            self.chaotic_at_0,
            self.rotation_between,
            self.chaos_again,
            self.periodic_beyond(),
            self.optimum_in_rotation,
            self.near_fold(),
        ]
    }

    fn sentence(&self) -> String {
        let yes = |b: bool| if b { "yes" } else { "no" };
        let exceptions = if self.exceptions.is_empty() {
            String::new()
        } else {
            let list: Vec<String> = self.exceptions.iter().map(|c| draw::num(*c)).collect();
            format!("; not periodic at {}", list.join(", "))
        };
        format!(
            "Paper vs ours: chaotic at c_PTO = 0 — {}; periodic rotation with 1 branch between \
             2,000 and 6,000 — {}; chaos again between 6,000 and 8,000 — {}; periodic beyond \
             8,000 — {} ({} of {} values{exceptions}); optimum within rotation — {}; close \
             to the boundary — {}.",
            yes(self.chaotic_at_0),
            yes(self.rotation_between),
            yes(self.chaos_again),
            yes(self.periodic_beyond()),
            self.above_periodic,
            self.above,
            yes(self.optimum_in_rotation),
            match self.fold_margin {
                Some(m) if self.near_fold() =>
                    format!("yes (a fold of its orbit {:.2} % above it)", 100.0 * m),
                Some(m) => format!("no (its orbit folds {:.2} % above it)", 100.0 * m),
                None => "no (no fold of its orbit above it found)".to_owned(),
            }
        )
    }
}

/// `Ramp: rotation windows cover c_PTO …; the moving mean power peaks at …`.
fn ramp_sentence(data: &Fig13Data<'_>) -> String {
    let optimum = data.optimum();
    let peak = data
        .ramp
        .periods
        .iter()
        .fold((0.0, 0.0), |b: (f64, f64), p| {
            if p.max_w > b.1 { (p.c_pto, p.max_w) } else { b }
        });
    format!(
        "Ramp: rotation windows cover c_PTO {} N m s/rad; the moving mean power peaks at {} W \
         at c_PTO = {} N m s/rad{}; the per-period maximum power peaks at {} W at c_PTO = {} \
         N m s/rad.",
        classes::ranges_text(&merge(&data.ramp.rotation), 0),
        draw::num(optimum.map_or(0.0, |o| o.mean_w)),
        draw::num(optimum.map_or(0.0, |o| o.c_pto)),
        if data.optimum_in_rotation() {
            " (in rotation)"
        } else {
            " (not in rotation)"
        },
        draw::num(peak.1),
        draw::num(peak.0),
    )
}

/// The report: the fixed-c_PTO states as runs, the ramp's rotation and optimum, the best
/// fixed c_PTO, ours against the paper. Verdict: the five [`PaperChecks`].
pub(super) fn report(data: &Fig13Data<'_>) -> FigureReport {
    let mut ours = vec![
        format!(
            "Steady states at fixed c_PTO (N m s/rad): {}.",
            fixed_listing(data.fixed, data.c_step)
        ),
        ramp_sentence(data),
    ];
    if let Some(b) = data.best_fixed() {
        ours.push(format!(
            "Best fixed c_PTO of the sweep: {} N m s/rad, mean power {} W ({}).",
            draw::num(b.c_pto),
            draw::num(b.mean_power_w),
            classes::regime_text(b)
        ));
    }
    ours.extend(bounds_sentence(data));
    let checks = PaperChecks::of(data);
    ours.push(checks.sentence());
    FigureReport::new(13, TITLE, PAPER, ours, Verdict::from_checks(&checks.all()))
}

/// What continuation finds around the optima: the bifurcations bounding the ramp
/// optimum's orbit with their margins and multipliers, and the best fixed value's margin.
fn bounds_sentence(data: &Fig13Data<'_>) -> Option<String> {
    let opt = data.optimum()?;
    let b = match data.ramp_bounds.as_ref()? {
        Ok(b) => b,
        Err(e) => {
            return Some(format!(
                "No continuation from the ramp's optimum (c_PTO = {}): {e}.",
                draw::num(opt.c_pto)
            ));
        }
    };
    let side = |x: &Option<BoundingBifurcation>, dir: &str| match x {
        Some(x) => format!(
            "{dir} by a {} (multipliers {})",
            bounds::margin_text(x),
            bounds::multipliers_text(x)
        ),
        None => format!(
            "{dir} by nothing within 0–{} N m s/rad",
            draw::num(data.c_max)
        ),
    };
    let motion = if b.winding != 0 {
        "rotating"
    } else {
        "oscillating"
    };
    let mut text = format!(
        "Continuation (shooting, Floquet multipliers) from the steady state at the ramp's \
         optimum, c_PTO = {}: its {motion} orbit of period {} is bounded below {}, and above {}.",
        draw::num(opt.c_pto),
        b.forcing_periods,
        side(&b.below, "").trim_start(),
        side(&b.above, "").trim_start(),
    );
    if let (Some((c, Ok(f))), Some(above)) = (&data.fixed_bounds, &b.above)
        && let Some(fa) = &f.above
        && (fa.param - above.param).abs() <= 1e-6 * above.param.abs().max(1.0)
    {
        text.push_str(&format!(
            " The best fixed value, {}, lies {} N m s/rad ({:.2} %) below the same {}.",
            draw::num(*c),
            draw::num(fa.margin),
            100.0 * fa.margin_relative,
            fa.kind
        ));
    }
    Some(text)
}

/// Touching spans merged.
fn merge(v: &[Span]) -> Vec<Span> {
    let mut out: Vec<Span> = Vec::new();
    for s in v {
        match out.last_mut() {
            Some(last) if s.lo <= last.hi + 1e-9 * s.hi.abs().max(1.0) => {
                last.hi = last.hi.max(s.hi)
            }
            _ => out.push(*s),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::test_data::regime;
    use super::*;

    /// The paper's fixed-c_PTO picture every 1000 N m s/rad: chaotic to 1000, rotation of
    /// period 1 over 2000–5000, chaotic at 6000–7000, period 2 from 8000 on.
    fn fixed() -> Vec<RegimeReport> {
        (0..=20)
            .map(|k| {
                let c = 1000.0 * k as f64;
                match k {
                    0 | 1 | 6 | 7 => regime(c, None, false, 1000.0, 0.1),
                    2..=5 => regime(c, Some(1), true, 5000.0, -0.2),
                    _ => regime(c, Some(2), false, 2000.0, -0.1),
                }
            })
            .collect()
    }

    /// A ramp in rotation over 2500–6500 (two touching windows) whose moving mean power
    /// peaks at `peak_c`, with a spurious larger mean during the first window.
    fn ramp(peak_c: f64) -> Fig13Ramp {
        let cs = (0..=200).map(|k| 100.0 * k as f64);
        Fig13Ramp {
            half_cycles: Vec::new(),
            periods: cs
                .clone()
                .map(|c| PeriodPower {
                    c_pto: c,
                    min_w: 0.0,
                    max_w: if c < 10_000.0 { 8000.0 } else { 0.0 },
                })
                .collect(),
            mean: cs
                .map(|c| MeanPower {
                    c_pto: c,
                    mean_w: if c == 100.0 {
                        9000.0
                    } else {
                        5000.0 - 0.25 * (c - peak_c).abs()
                    },
                })
                .collect(),
            rotation: vec![
                Span {
                    lo: 2500.0,
                    hi: 4000.0,
                },
                Span {
                    lo: 4000.0,
                    hi: 6500.0,
                },
            ],
        }
    }

    fn bifurcation(kind: &'static str, param: f64, from: f64) -> BoundingBifurcation {
        BoundingBifurcation {
            kind,
            param,
            c_pto: param,
            margin: param - from,
            margin_relative: (param - from) / from,
            multipliers: vec![[1.0, 0.0], [2.5e-5, 0.0]],
        }
    }

    /// The orbit at `c` between a branch point at 2,500 and a fold `fold` above it.
    fn orbit_bounds(c: f64, fold: f64) -> OrbitBounds {
        OrbitBounds {
            param: c,
            forcing_periods: 1,
            winding: -1,
            stable: true,
            multipliers: vec![[0.1, 0.0], [1e-4, 0.0]],
            below: Some(bifurcation("branch-point", 2500.0, c)),
            above: Some(bifurcation("fold", c + fold, c)),
        }
    }

    /// The ramp peaking at `peak_c`, its orbit folding 30 N m s/rad above it.
    fn data(fixed: &[RegimeReport], peak_c: f64) -> Fig13Data<'_> {
        Fig13Data {
            ramp: ramp(peak_c),
            fixed,
            c_max: 20_000.0,
            c_step: 1000.0,
            ramp_cycles: 1000,
            ramp_bounds: Some(Ok(orbit_bounds(peak_c, 30.0))),
            fixed_bounds: None,
        }
    }

    #[test]
    fn the_best_mean_power_at_6000_in_rotation_agrees() {
        let f = fixed();
        let r = report(&data(&f, 6000.0));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert_eq!(
            r.ours[0],
            "Steady states at fixed c_PTO (N m s/rad): 0–1000: > 16 (chaotic); 2000–5000: 1 \
             branch (1 of ε̇_a), rotation; 6000–7000: > 16 (chaotic); 8000–20000: 2 branches \
             (2 of ε̇_a)."
        );
        assert_eq!(
            r.ours[1],
            "Ramp: rotation windows cover c_PTO 2500–6500 N m s/rad; the moving mean power \
             peaks at 5000 W at c_PTO = 6000 N m s/rad (in rotation); the per-period maximum \
             power peaks at 8000 W at c_PTO = 0 N m s/rad."
        );
        assert!(
            r.ours[2]
                .starts_with("Best fixed c_PTO of the sweep: 5000 N m s/rad, mean power 5000 W")
        );
        assert_eq!(
            r.ours[3],
            "Continuation (shooting, Floquet multipliers) from the steady state at the ramp's \
             optimum, c_PTO = 6000: its rotating orbit of period 1 is bounded below by a \
             branch-point at c_PTO = 2500.00 (-3500 N m s/rad, -58.33 %) (multipliers \
             1.000000, 2.5e-5), and above by a fold at c_PTO = 6030.00 (+30 N m s/rad, +0.50 %) \
             (multipliers 1.000000, 2.5e-5)."
        );
        assert_eq!(
            r.ours[4],
            "Paper vs ours: chaotic at c_PTO = 0 — yes; periodic rotation with 1 branch \
             between 2,000 and 6,000 — yes; chaos again between 6,000 and 8,000 — yes; \
             periodic beyond 8,000 — yes (12 of 12 values); optimum within rotation — yes; \
             close to the boundary — yes (a fold of its orbit 0.50 % above it)."
        );
    }

    /// The best fixed value's margin to the same fold; a fold far above, or none, is not
    /// "close to the boundary"; a failed continuation is said.
    #[test]
    fn the_margin_to_the_fold_bounding_the_optimum() {
        let f = fixed();
        let mut d = data(&f, 6000.0);
        d.fixed_bounds = Some((5000.0, Ok(orbit_bounds(5000.0, 1030.0))));
        let r = report(&d);
        assert!(
            r.ours[3].ends_with(
                " The best fixed value, 5000, lies 1030 N m s/rad (20.60 %) below the same fold."
            ),
            "{}",
            r.ours[3]
        );
        d.ramp_bounds = Some(Ok(orbit_bounds(6000.0, 600.0)));
        let r = report(&d);
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(
            r.ours[4].ends_with("close to the boundary — no (its orbit folds 10.00 % above it).")
        );
        d.ramp_bounds = Some(Err("not periodic".to_owned()));
        let r = report(&d);
        assert_eq!(
            r.ours[3],
            "No continuation from the ramp's optimum (c_PTO = 6000): not periodic."
        );
        assert!(r.ours[4].ends_with("— no (no fold of its orbit above it found)."));
    }

    #[test]
    fn the_best_mean_power_at_12000_outside_rotation_is_partly() {
        let f = fixed();
        let r = report(&data(&f, 12_000.0));
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(r.ours[1].contains("peaks at 5000 W at c_PTO = 12000 N m s/rad (not in rotation)"));
        assert!(r.ours[4].contains("optimum within rotation — no;"));
    }

    #[test]
    fn no_chaos_between_6000_and_8000_is_partly() {
        let mut f = fixed();
        for k in [6, 7] {
            f[k] = regime(1000.0 * k as f64, Some(4), false, 3000.0, -0.1);
        }
        let r = report(&data(&f, 6000.0));
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(r.ours[4].contains("chaos again between 6,000 and 8,000 — no;"));
        assert!(r.ours[0].contains("; 6000–7000: 4 branches (4 of ε̇_a); 8000–20000"));
    }

    #[test]
    fn periodic_beyond_8000_allows_one_exception_in_ten() {
        let mut f = fixed();
        f[15] = regime(15_000.0, None, false, 1000.0, 0.1);
        let r = report(&data(&f, 6000.0));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert!(
            r.ours[4]
                .contains("periodic beyond 8,000 — yes (11 of 12 values; not periodic at 15000)")
        );
        f[16] = regime(16_000.0, None, false, 1000.0, 0.1);
        let r = report(&data(&f, 6000.0));
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(r.ours[4].contains("— no (10 of 12 values; not periodic at 15000, 16000)"));
    }

    #[test]
    fn all_periodic_or_all_chaotic_is_partly_and_nothing_at_all_differs() {
        let periodic: Vec<RegimeReport> = (0..=20)
            .map(|k| regime(1000.0 * k as f64, Some(1), false, 100.0, -0.1))
            .collect();
        let r = report(&data(&periodic, 12_000.0));
        assert_eq!(
            r.verdict,
            Verdict::Partly,
            "only periodic beyond 8000 holds"
        );
        let chaotic: Vec<RegimeReport> = (0..=20)
            .map(|k| regime(1000.0 * k as f64, None, false, 100.0, 0.1))
            .collect();
        let r = report(&data(&chaotic, 12_000.0));
        assert_eq!(
            r.verdict,
            Verdict::Partly,
            "chaotic at 0 and at 6000–8000 hold"
        );
        let mut d = data(&[], 12_000.0);
        d.ramp_bounds = None;
        let r = report(&d);
        assert_eq!(r.verdict, Verdict::Differs);
        assert_eq!(r.ours.len(), 3, "no best fixed c_PTO, no bounds");
    }

    #[test]
    fn the_optimum_skips_the_first_window_and_the_axis_ends_past_the_power() {
        let f = fixed();
        let d = data(&f, 6000.0);
        let o = d.optimum().unwrap();
        assert_eq!((o.c_pto, o.mean_w), (6000.0, 5000.0));
        // Power ≥ 1 % of the peak up to 9900: 1.25 × 9900 rounded up to 1000.
        assert_eq!(d.x_top(), 13_000.0);
    }

    #[test]
    fn per_period_power_notes_sign_changes() {
        let marks = [0.0, 1.0, 2.0, 3.0];
        let mut t = PeriodPowerTracker::new(&marks, PtoLaw::Constant(2.0));
        for k in 0..=12 {
            let s = 0.25 * k as f64;
            let v = if s < 1.5 {
                1.0
            } else if s < 2.0 {
                -1.0
            } else {
                2.0
            };
            t.sample(s, v);
        }
        let got: Vec<(f64, f64)> = t.periods.iter().map(|p| (p.min_w, p.max_w)).collect();
        // The sign change at 2 s is seen by the first sample of the third period.
        assert_eq!(got, [(2.0, 2.0), (0.0, 2.0), (0.0, 8.0)]);
        assert!(t.periods.iter().all(|p| p.c_pto == 2.0));
    }
}
