//! Fig. 12: 8° pitch — along a slow c_PTO ramp at each forcing period, the regions of
//! rotation and oscillation and the c_PTO of the largest 24-period moving mean power; and
//! phase portraits of an oscillation and a rotation at close values of c_PTO (T = 5 s).

use std::path::Path;

use plotters::prelude::*;

use super::classes::{self, Span};
use super::runs::{self, Trace, TraceOptions};
use super::shared::RampCase;
use super::{
    FigureError, FigureReport, Portrait, STYLE, Settings, SharedData, Verdict, bounds, study_failed,
};
use crate::draw::{self, Area, Axes, BarLabels, DrawResult, Swatch, TimeBar};
use gyro_engine::excitation::Harmonic;
use gyro_engine::pto::PtoLaw;
use gyro_engine::studies::continuation::{BoundingBifurcation, OrbitBounds};
use gyro_engine::studies::{RampOptimum, RegimeReport};
use rayon::prelude::*;

/// Forcing period of the phase-portrait examples, s.
const EXAMPLE_T: f64 = 5.0;
/// Length of the examples' runs from rest, forcing periods.
const EXAMPLE_PERIODS: f64 = 60.0;
/// The examples' red once-per-period markers start here, forcing periods.
const MARK_AFTER: f64 = 30.0;

const TITLE: &str = "8°: optimal c_PTO vs period, rotation and oscillation";
const PAPER: &str = "\"The resulting optimal c_PTO decreases with larger forcing periods … \
    the optimal power extraction is always found in the region of pure rotation … the \
    rotation region gradually shrinks as the forcing period increases\".";

/// One window of 24 forcing periods along a ramp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct RampWindow {
    /// The c_PTO at its start and end, N m s/rad.
    pub c: Span,
    /// Whether ε̇ keeps its sign throughout.
    pub rotation: bool,
}

/// The ramp at one forcing period (8° pitch).
pub(super) struct Fig12Column {
    /// The forcing period, s.
    pub period_s: f64,
    /// Its windows, in ramp order.
    pub windows: Vec<RampWindow>,
    /// The largest moving mean power and its c_PTO (`None`: no candidate).
    pub optimum: Option<RampOptimum>,
    /// The bifurcations bounding the orbit at the optimum (by continuation from the steady
    /// state at its c_PTO), or why there are none; `None` without an optimum.
    pub bounds: Option<Result<OrbitBounds, String>>,
}

impl Fig12Column {
    /// The column of the shared ramp `r` (c_PTO from 0 to `s.c_max` over
    /// `s.ramp_cycles` periods).
    fn of(r: &RampCase, s: &Settings) -> Fig12Column {
        let dur = s.ramp_cycles as f64 * r.period;
        let c = |t: f64| s.c_max * (t / dur).clamp(0.0, 1.0);
        Fig12Column {
            period_s: r.period,
            windows: r
                .sweep
                .windows
                .iter()
                .map(|w| RampWindow {
                    c: Span {
                        lo: c(w.t_start),
                        hi: c(w.t_end),
                    },
                    rotation: w.rotation,
                })
                .collect(),
            optimum: r.sweep.optimum,
            bounds: None,
        }
    }

    /// The first bifurcation above the optimum's orbit, if found.
    fn above(&self) -> Option<&BoundingBifurcation> {
        match &self.bounds {
            Some(Ok(b)) => b.above.as_ref(),
            _ => None,
        }
    }

    /// Whether the optimum lies in a rotation window.
    fn optimum_in_rotation(&self) -> bool {
        self.optimum.is_some_and(|o| {
            self.windows
                .iter()
                .any(|w| w.rotation && w.c.contains(o.c_pto))
        })
    }

    /// The total c_PTO width of the rotation windows, N m s/rad.
    fn rotation_width(&self) -> f64 {
        self.windows
            .iter()
            .filter(|w| w.rotation)
            .fold(0.0, |s, w| s + w.c.width())
    }
}

/// A phase-portrait example at T = [`EXAMPLE_T`] s and fixed c_PTO.
pub(super) struct Fig12Example {
    /// Its steady state (from the shared T = 5 s sweep).
    pub regime: RegimeReport,
    /// Its run from rest, [`EXAMPLE_PERIODS`] periods every T/200.
    pub trace: Trace,
}

/// What Fig. 12 shows.
pub(super) struct Fig12Data {
    /// The ramps at 8°, one per forcing period, in period order.
    pub columns: Vec<Fig12Column>,
    /// An oscillation and a rotation at close c_PTO (none if the sweep has no such pair).
    pub examples: Vec<Fig12Example>,
    /// The ramps' end value, N m s/rad.
    pub c_max: f64,
    /// The ramps' length, forcing periods.
    pub ramp_cycles: usize,
}

/// An oscillation and a rotation at close values of c_PTO (both periodic): among the
/// pairs at most two sweep steps apart, the most robust one (the smaller of the two
/// Lyapunov exponents' maximum); failing that, the closest pair.
pub(super) fn example_pair(
    sweep: &[RegimeReport],
    step: f64,
) -> Option<(&RegimeReport, &RegimeReport)> {
    let osc = |r: &&RegimeReport| !r.rotation && r.branches.is_some();
    let rot = |r: &&RegimeReport| r.rotation && r.branches.is_some();
    let lam = |r: &RegimeReport| r.lyapunov_per_s.unwrap_or(0.0);
    let pairs: Vec<(&RegimeReport, &RegimeReport)> = sweep
        .iter()
        .filter(osc)
        .flat_map(|a| sweep.iter().filter(rot).map(move |b| (a, b)))
        .collect();
    let close = pairs
        .iter()
        .filter(|(a, b)| (a.c_pto - b.c_pto).abs() <= 2.0 * step + 1e-9)
        .min_by(|x, y| lam(x.0).max(lam(x.1)).total_cmp(&lam(y.0).max(lam(y.1))));
    close.copied().or_else(|| {
        pairs
            .iter()
            .min_by(|x, y| {
                (x.0.c_pto - x.1.c_pto)
                    .abs()
                    .total_cmp(&(y.0.c_pto - y.1.c_pto).abs())
            })
            .copied()
    })
}

/// The columns from the shared 8° ramps; the example pair from the shared T = 5 s sweep,
/// each run from rest.
pub(super) fn compute(shared: &SharedData) -> Result<Fig12Data, FigureError> {
    let s = &shared.settings;
    let columns = shared
        .ramps_at(8.0)
        .into_par_iter()
        .map(|r| {
            let mut col = Fig12Column::of(r, s);
            col.bounds = col
                .optimum
                .map(|o| bounds::optimum_bounds(shared, col.period_s, o.c_pto));
            col
        })
        .collect();
    let exc = Harmonic::from_degrees([0.0, 8.0, 0.0], EXAMPLE_T)
        .map_err(|e| study_failed(12)(e.into()))?;
    let mut examples = Vec::new();
    if let Some((a, b)) = example_pair(&shared.fixed_t5, s.c_step) {
        for r in [a, b] {
            let o = TraceOptions::new(EXAMPLE_PERIODS * EXAMPLE_T, EXAMPLE_T / 200.0);
            let trace = runs::trace(&shared.full, &exc, PtoLaw::Constant(r.c_pto), &o)
                .map_err(study_failed(12))?;
            examples.push(Fig12Example {
                regime: r.clone(),
                trace,
            });
        }
    }
    Ok(Fig12Data {
        columns,
        examples,
        c_max: s.c_max,
        ramp_cycles: s.ramp_cycles,
    })
}

/// Draws the figure into `path`: the ramps' regimes and optima, then the examples.
pub(super) fn draw(data: &Fig12Data, path: &Path) -> Result<(), FigureError> {
    super::write_png(
        path,
        (1600, 1300),
        "Fig. 12 — 8° harmonic pitch: optimal c_PTO against the forcing period, rotation and oscillation",
        &format!(
            "Top: one run per period with c_PTO rising linearly 0 → {} N m s/rad over {} periods; \
             windows of 24 periods shaded by regime (oscillation only above the range shown); \
             red: c_PTO of the largest 24-period moving mean power; black dashed: the first \
             bifurcation above the optimum's orbit, by continuation. Bottom: T = {} s at fixed c_PTO.",
            draw::num(data.c_max),
            data.ramp_cycles,
            draw::num(EXAMPLE_T)
        ),
        |body| {
            let (top, bottom) = body.split_vertically(640);
            let (legend, top) = top.split_vertically(34);
            draw_columns(&top, data)?;
            draw_legend(&legend)?;
            draw_examples(&bottom, &data.examples)
        },
    )
}

fn draw_columns(area: &Area<'_>, data: &Fig12Data) -> DrawResult {
    let cols = &data.columns;
    let periods: Vec<f64> = cols.iter().map(|c| c.period_s).collect();
    let half = 0.5
        * periods
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
            .min(3.0);
    let half = if half.is_finite() { half } else { 0.5 };
    // Up to well above the optimum and the rotation region: oscillation only beyond.
    let interesting = cols
        .iter()
        .flat_map(|c| {
            c.optimum
                .map(|o| o.c_pto)
                .into_iter()
                .chain(c.windows.iter().filter(|w| w.rotation).map(|w| w.c.hi))
        })
        .fold(0.0f64, f64::max);
    let y_top = ((1.6 * interesting / 1000.0).ceil() * 1000.0).clamp(1000.0, data.c_max);
    let p0 = periods.first().copied().unwrap_or(3.0) - half;
    let p1 = periods.last().copied().unwrap_or(15.0) + half;
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x: p0..p1,
            y: 0.0..y_top,
            x_desc: "forcing period T (s)",
            y_desc: "c_PTO (N m s/rad)",
        },
        &STYLE,
    )?;
    for col in cols {
        ch.draw_series(col.windows.iter().map(|w| {
            let colour = if w.rotation {
                draw::ROTATION
            } else {
                draw::OSCILLATION
            };
            Rectangle::new(
                [
                    (col.period_s - half, w.c.lo.min(y_top)),
                    (col.period_s + half, w.c.hi.min(y_top)),
                ],
                colour.filled(),
            )
        }))?;
    }
    let opt: Vec<(f64, f64)> = cols
        .iter()
        .filter_map(|c| c.optimum.map(|o| (c.period_s, o.c_pto)))
        .collect();
    ch.draw_series(LineSeries::new(
        opt.iter().copied(),
        draw::RED.stroke_width(3),
    ))?;
    draw::dots(&mut ch, opt.iter().copied(), draw::RED.to_rgba(), 5)?;
    let folds: Vec<(f64, f64)> = cols
        .iter()
        .filter_map(|c| c.above().map(|b| (c.period_s, b.param.min(y_top))))
        .collect();
    ch.draw_series(DashedLineSeries::new(
        folds.iter().copied(),
        8,
        6,
        BLACK.stroke_width(2),
    ))?;
    ch.draw_series(
        folds
            .iter()
            .map(|&p| Circle::new(p, 4, BLACK.stroke_width(2))),
    )?;
    Ok(())
}

fn draw_legend(legend: &Area<'_>) -> DrawResult {
    draw::legend_entry(
        legend,
        (110, 6),
        draw::ROTATION.to_rgba(),
        "rotation (dε/dt never changes sign)",
        Swatch::Box,
        &STYLE,
    )?;
    draw::legend_entry(
        legend,
        (560, 6),
        draw::OSCILLATION.to_rgba(),
        "oscillation",
        Swatch::Box,
        &STYLE,
    )?;
    draw::legend_entry(
        legend,
        (800, 6),
        draw::RED.to_rgba(),
        "optimal c_PTO (largest mean power)",
        Swatch::Line,
        &STYLE,
    )?;
    draw::legend_entry(
        legend,
        (1230, 6),
        BLACK.to_rgba(),
        "its orbit's bifurcation above (○)",
        Swatch::Line,
        &STYLE,
    )
}

fn draw_examples(area: &Area<'_>, examples: &[Fig12Example]) -> DrawResult {
    let portraits: Vec<Portrait> = examples
        .iter()
        .map(|ex| {
            let r = &ex.regime;
            Portrait {
                caption: format!(
                    "{}: c_PTO = {} N m s/rad, period {}",
                    if r.rotation {
                        "rotation"
                    } else {
                        "oscillation"
                    },
                    draw::num(r.c_pto),
                    r.branches.map_or("?".to_owned(), |n| n.to_string())
                ),
                points: ex.trace.phase_from(0.0),
                strobe: ex.trace.strobe_from(MARK_AFTER * EXAMPLE_T),
                t_span: (0.0, EXAMPLE_PERIODS * EXAMPLE_T),
                marker: 6,
                alpha: 1.0,
            }
        })
        .collect();
    let bar = TimeBar {
        height: 46,
        labels: BarLabels {
            left: "t = 0",
            right: &format!("{} s", draw::num(EXAMPLE_PERIODS * EXAMPLE_T)),
            title: &format!(
                "line colour: time from rest; red: once per period after {} periods",
                MARK_AFTER
            ),
        },
        inset: (90, 30),
    };
    super::draw_portraits(area, (1, 2), &portraits, &bar)
}

/// `3 s: 6000, 3.5 s: 5750, …`: values by forcing period (s).
fn by_period(values: impl Iterator<Item = (f64, f64)>) -> String {
    values
        .map(|(period, v)| format!("{} s: {}", draw::num(period), draw::num(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The bifurcation above each optimum's orbit by period, with its margin; how many are
/// folds and how close; the periods without one, and why.
fn bounds_sentence(cols: &[Fig12Column]) -> String {
    let found: Vec<(f64, &BoundingBifurcation)> = cols
        .iter()
        .filter_map(|c| c.above().map(|b| (c.period_s, b)))
        .collect();
    let listing: Vec<String> = found
        .iter()
        .map(|(t, b)| {
            format!(
                "{} s: {} {:.2} ({:+.2} %)",
                draw::num(*t),
                b.kind,
                b.param,
                100.0 * b.margin_relative
            )
        })
        .collect();
    let folds: Vec<f64> = found
        .iter()
        .filter(|(_, b)| b.kind == "fold")
        .map(|(_, b)| 100.0 * b.margin_relative)
        .collect();
    let (lo, hi) = folds
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| {
            (a.min(m), b.max(m))
        });
    let spread = if folds.is_empty() {
        String::new()
    } else {
        format!(", {:.2} % to {:.2} % above the optimum", lo, hi)
    };
    let missing: Vec<String> = cols
        .iter()
        .filter(|c| c.optimum.is_some() && c.above().is_none())
        .map(|c| match &c.bounds {
            Some(Err(e)) => format!("{} s ({e})", draw::num(c.period_s)),
            _ => format!("{} s (none above it)", draw::num(c.period_s)),
        })
        .collect();
    let missing = if missing.is_empty() {
        String::new()
    } else {
        format!("; none found at {}", missing.join(", "))
    };
    format!(
        "The bifurcation bounding each optimum's orbit from above, by continuation from the \
         steady state at the optimal c_PTO (c_PTO there, margin): {}; {} of {} are folds{spread}{missing}.",
        if listing.is_empty() {
            "none".to_owned()
        } else {
            listing.join(", ")
        },
        folds.len(),
        found.len(),
    )
}

/// The report: the optima by period, how they fall and lie in rotation, the rotation
/// region's width, the examples. Verdict: the optimum falls with the period (first above
/// last, and in at least half the steps), it lies in rotation at every period, and the
/// rotation region is narrower over the longest third of the periods than the shortest.
pub(super) fn report(data: &Fig12Data) -> FigureReport {
    let cols = &data.columns;
    let n_rot_opt = cols.iter().filter(|c| c.optimum_in_rotation()).count();
    let with_opt: Vec<&Fig12Column> = cols.iter().filter(|c| c.optimum.is_some()).collect();
    let opts: Vec<f64> = cols
        .iter()
        .filter_map(|c| c.optimum.map(|o| o.c_pto))
        .collect();
    let falling = opts.windows(2).filter(|w| w[1] <= w[0]).count();
    let widths: Vec<f64> = cols.iter().map(Fig12Column::rotation_width).collect();
    let third = (widths.len() / 3).max(1);
    let early = widths[..third.min(widths.len())].iter().sum::<f64>() / third as f64;
    let late = widths[widths.len().saturating_sub(third)..]
        .iter()
        .sum::<f64>()
        / third as f64;
    let mut ours = vec![
        format!(
            "Optimal c_PTO (N m s/rad) by period: {}.",
            by_period(
                cols.iter()
                    .filter_map(|c| c.optimum.map(|o| (c.period_s, o.c_pto)))
            )
        ),
        format!(
            "The optimum falls from one period to the next in {falling} of {} steps; it lies \
             in a rotation window at {n_rot_opt} of {} periods.",
            opts.len().saturating_sub(1),
            with_opt.len()
        ),
        format!(
            "Width of the rotation region in c_PTO: {} N m s/rad on average over the shortest \
             third of the periods, {} over the longest third (per period: {}).",
            draw::num(early),
            draw::num(late),
            by_period(cols.iter().map(|c| c.period_s).zip(widths.iter().copied()))
        ),
    ];
    ours.push(bounds_sentence(cols));
    if let [a, b] = &data.examples[..] {
        let (a, b) = (&a.regime, &b.regime);
        ours.push(format!(
            "Phase examples at T = {} s: c_PTO = {} ({}) and {} ({}).",
            draw::num(EXAMPLE_T),
            draw::num(a.c_pto),
            classes::regime_text(a),
            draw::num(b.c_pto),
            classes::regime_text(b)
        ));
    }
    let verdict = Verdict::from_checks(&[
        opts.len() >= 2 && opts.first() > opts.last() && 2 * falling >= opts.len() - 1,
        !with_opt.is_empty() && n_rot_opt == with_opt.len(),
        late < early,
    ]);
    FigureReport::new(12, TITLE, PAPER, ours, verdict)
}

#[cfg(test)]
mod tests {
    use super::super::test_data::regime;
    use super::*;

    /// A column at `period` s whose optimum is at `opt` N m s/rad and whose rotation
    /// windows cover `rot` (N m s/rad), oscillation elsewhere up to 20,000.
    fn column(period: f64, opt: f64, rot: (f64, f64)) -> Fig12Column {
        let w = |lo: f64, hi: f64, rotation: bool| RampWindow {
            c: Span { lo, hi },
            rotation,
        };
        Fig12Column {
            period_s: period,
            windows: vec![
                w(0.0, rot.0, false),
                w(rot.0, rot.1, true),
                w(rot.1, 20_000.0, false),
            ],
            optimum: Some(RampOptimum {
                c_pto: opt,
                mean_power_w: 5000.0,
            }),
            bounds: None,
        }
    }

    fn data(columns: Vec<Fig12Column>) -> Fig12Data {
        Fig12Data {
            columns,
            examples: Vec::new(),
            c_max: 20_000.0,
            ramp_cycles: 300,
        }
    }

    /// Periods 3, 6, 9, 12, 15 s; the optimum at `opt(T)`, rotation over 2000 ± `w(T)`
    /// around 6000 − 300 T.
    fn sweep(opt: impl Fn(f64) -> f64, w: impl Fn(f64) -> f64) -> Fig12Data {
        data(
            [3.0, 6.0, 9.0, 12.0, 15.0]
                .iter()
                .map(|&t| {
                    let c = 6000.0 - 300.0 * t;
                    column(t, opt(t), (c - w(t), c + w(t)))
                })
                .collect(),
        )
    }

    #[test]
    fn a_falling_optimum_in_a_shrinking_rotation_region_agrees() {
        let r = report(&sweep(|t| 6000.0 - 300.0 * t, |t| 3000.0 - 100.0 * t));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert_eq!(
            r.ours[0],
            "Optimal c_PTO (N m s/rad) by period: 3 s: 5100, 6 s: 4200, 9 s: 3300, 12 s: 2400, \
             15 s: 1500."
        );
        assert_eq!(
            r.ours[1],
            "The optimum falls from one period to the next in 4 of 4 steps; it lies in a \
             rotation window at 5 of 5 periods."
        );
        assert!(
            r.ours[2].starts_with(
                "Width of the rotation region in c_PTO: 5400 N m s/rad on average over the \
                 shortest third of the periods, 3000 over the longest third (per period: 3 s: \
                 5400, 6 s: 4800"
            ),
            "{}",
            r.ours[2]
        );
        assert_eq!(r.ours.len(), 4, "no examples");
        assert_eq!(
            r.ours[3],
            "The bifurcation bounding each optimum's orbit from above, by continuation from \
             the steady state at the optimal c_PTO (c_PTO there, margin): none; 0 of 0 are \
             folds; none found at 3 s (none above it), 6 s (none above it), 9 s (none above \
             it), 12 s (none above it), 15 s (none above it)."
        );
    }

    /// Each optimum's bifurcation above with its margin; the periods without one, and why.
    #[test]
    fn the_folds_above_the_optima_and_their_margins() {
        let mut d = sweep(|t| 6000.0 - 300.0 * t, |t| 3000.0 - 100.0 * t);
        for (k, col) in d.columns.iter_mut().enumerate() {
            let c = col.optimum.unwrap().c_pto;
            let above = |kind: &'static str, m: f64| BoundingBifurcation {
                kind,
                param: c * (1.0 + m),
                c_pto: c * (1.0 + m),
                margin: c * m,
                margin_relative: m,
                multipliers: vec![[1.0, 0.0], [1e-4, 0.0]],
            };
            col.bounds = Some(match k {
                0 => Err("the steady state at the start of the range is chaotic".to_owned()),
                1 => Ok(OrbitBounds {
                    param: c,
                    forcing_periods: 1,
                    winding: -1,
                    stable: true,
                    multipliers: Vec::new(),
                    below: None,
                    above: Some(above("branch-point", 0.2)),
                }),
                _ => Ok(OrbitBounds {
                    param: c,
                    forcing_periods: 1,
                    winding: -1,
                    stable: true,
                    multipliers: Vec::new(),
                    below: None,
                    above: Some(above("fold", 0.01 * k as f64)),
                }),
            });
        }
        let r = report(&d);
        assert_eq!(
            r.ours[3],
            "The bifurcation bounding each optimum's orbit from above, by continuation from \
             the steady state at the optimal c_PTO (c_PTO there, margin): 6 s: branch-point \
             5040.00 (+20.00 %), 9 s: fold 3366.00 (+2.00 %), 12 s: fold 2472.00 (+3.00 %), \
             15 s: fold 1560.00 (+4.00 %); 3 of 4 are folds, 2.00 % to 4.00 % above the \
             optimum; none found at 3 s (the steady state at the start of the range is \
             chaotic)."
        );
    }

    #[test]
    fn an_optimum_outside_rotation_or_a_growing_region_is_partly() {
        let outside = sweep(|t| 6000.0 - 300.0 * t + 3000.0, |t| 2000.0 - 100.0 * t);
        assert_eq!(report(&outside).verdict, Verdict::Partly);
        let growing = sweep(|t| 6000.0 - 300.0 * t, |t| 100.0 * t);
        assert_eq!(report(&growing).verdict, Verdict::Partly);
    }

    #[test]
    fn a_rising_optimum_outside_a_growing_region_differs() {
        let r = report(&sweep(|t| 1000.0 * t, |t| 100.0 * t));
        assert_eq!(r.verdict, Verdict::Differs);
        assert!(r.ours[1].starts_with("The optimum falls from one period to the next in 0 of 4"));
    }

    #[test]
    fn the_examples_are_named() {
        let mut d = sweep(|t| 6000.0 - 300.0 * t, |t| 3000.0 - 100.0 * t);
        d.examples = [(2000.0, false), (3000.0, true)]
            .iter()
            .map(|&(c, rot)| Fig12Example {
                regime: regime(c, Some(1), rot, 100.0, -0.25),
                trace: Trace::default(),
            })
            .collect();
        let r = report(&d);
        assert_eq!(
            r.ours[4],
            "Phase examples at T = 5 s: c_PTO = 2000 (period 1 (1 branch of ε̇_a), \
             oscillation, λ = -0.250/s) and 3000 (period 1 (1 branch of ε̇_a), rotation, λ = \
             -0.250/s)."
        );
    }

    #[test]
    fn the_example_pair_is_close_and_robust() {
        let sweep = [
            regime(0.0, None, false, 0.0, 0.2),
            regime(1000.0, Some(1), false, 100.0, -0.05),
            regime(2000.0, Some(1), false, 200.0, -0.3),
            regime(3000.0, Some(1), true, 300.0, -0.2),
            regime(9000.0, Some(1), true, 300.0, -0.9),
        ];
        let (a, b) = example_pair(&sweep, 1000.0).expect("a pair");
        assert_eq!((a.c_pto, b.c_pto), (2000.0, 3000.0));
        let far = [sweep[1].clone(), sweep[4].clone()];
        let (a, b) = example_pair(&far, 1000.0).expect("the closest pair");
        assert_eq!((a.c_pto, b.c_pto), (1000.0, 9000.0));
        assert!(example_pair(&sweep[..3], 1000.0).is_none(), "no rotation");
    }
}
