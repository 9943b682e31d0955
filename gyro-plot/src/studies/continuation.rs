//! `gyro-sim continuation --plot`: the continued branches of periodic orbits over the
//! brute-force sweep. Top, the mean power against the parameter; bottom, ε̇_m, the K
//! values of an orbit of K forcing periods (a bifurcation diagram). Each branch is a line
//! in its colour, solid where its orbits are stable and dashed where not, its
//! bifurcations marked (fold ○, period doubling □, branch point △, Neimark–Sacker ◇) and
//! named; under them, the sweep: the steady state from the same start at evenly spaced
//! values of the parameter, as dots coloured by their class (periodic oscillation or
//! rotation, chaotic, undetermined), every ε̇_m of its window in the bottom panel.
//!
//! [`sweep`] runs the steady states (in parallel); [`compute`] turns the continuation's
//! report and the sweep into lines, markers and dots.

use std::path::Path;

use plotters::prelude::*;
use rayon::prelude::*;

use super::sweep::PointClass;
use super::{Entry, Labels, STYLE, legend_band};
use crate::draw::{self, Area, Axes, Chart, DrawResult, PALETTE, PowerScale, RenderError, Swatch};
use gyro_engine::equations::Equations;
use gyro_engine::excitation::Harmonic;
use gyro_engine::studies::continuation::{Case, ContinuationReport, Parameter};
use gyro_engine::studies::regime::steady_state;
use gyro_engine::studies::{RegimeOptions, StudyError};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 1150);

/// One steady state of the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepCase {
    /// The parameter's value.
    pub param: f64,
    /// Its class, for its colour.
    pub class: PointClass,
    /// Mean absorbed power over the window, W.
    pub mean_power_w: f64,
    /// Every ε̇_m of the window, rad/s.
    pub strobe: Vec<f64>,
}

/// The steady state from `opts.y0` at each of `values` of `parameter` in `case`, in
/// parallel, in input order.
pub fn sweep(
    model: &Equations,
    case: &Case,
    parameter: Parameter,
    values: &[f64],
    opts: &RegimeOptions,
) -> Result<Vec<SweepCase>, StudyError> {
    values
        .par_iter()
        .map(|&p| {
            let c = case.at(parameter, p);
            let waves = Harmonic::from_degrees(c.amplitude_deg, c.period)?;
            let s = steady_state(model, &waves, c.c_pto, opts)?;
            let w = &s.summary;
            Ok(SweepCase {
                param: p,
                class: PointClass::new(w.branches.branches(), w.branches.is_chaotic(), w.rotation),
                mean_power_w: w.mean_power_w,
                strobe: s.strobe,
            })
        })
        .collect()
}

/// A run of a branch's orbits of one stability: the power and the K strobe curves.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Whether its orbits are stable (solid) or not (dashed).
    pub stable: bool,
    /// `(param, mean power W)` along it.
    pub power: Vec<(f64, f64)>,
    /// For each of the orbit's K strobe values, `(param, ε̇_m)` along it.
    pub strobe: Vec<Vec<(f64, f64)>>,
}

/// A continued branch as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchLine {
    /// The legend's text.
    pub label: String,
    /// Its colour.
    pub colour: RGBColor,
    /// Its runs of one stability, in order.
    pub segments: Vec<Segment>,
}

/// A bifurcation as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// `fold`, `period-doubling`, `neimark-sacker`, `branch-point`.
    pub kind: &'static str,
    /// Where.
    pub param: f64,
    /// The orbit's mean power there, W.
    pub mean_power_w: f64,
    /// Its ε̇_m there.
    pub strobe: Vec<f64>,
}

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuationPlot {
    /// The x axis's description (the parameter with its unit).
    pub x_desc: String,
    /// The x range.
    pub x: (f64, f64),
    /// The branches.
    pub branches: Vec<BranchLine>,
    /// The bifurcations of every branch.
    pub markers: Vec<Marker>,
    /// The brute-force sweep.
    pub sweep: Vec<SweepCase>,
    /// W or kW.
    pub scale: PowerScale,
}

/// The x axis's description of `parameter`.
pub fn axis_name(parameter: Parameter) -> &'static str {
    match parameter {
        Parameter::CPto => "c_PTO (N m s/rad)",
        Parameter::Period => "forcing period T (s)",
        Parameter::PitchDeg => "pitch amplitude θ_a (°)",
    }
}

/// The plot's data from the continuation's `report` over `range` and the `sweep`.
pub fn compute(
    parameter: Parameter,
    report: &ContinuationReport,
    sweep: Vec<SweepCase>,
    range: (f64, f64),
) -> ContinuationPlot {
    let branches: Vec<BranchLine> = report
        .branches
        .iter()
        .enumerate()
        .map(|(i, b)| BranchLine {
            label: format!(
                "branch {}: period {}{}",
                i + 1,
                b.forcing_periods,
                if b.winding != 0 {
                    format!(", rotation ({} turns)", b.winding)
                } else {
                    ", oscillation".to_owned()
                }
            ),
            colour: PALETTE[i % PALETTE.len()],
            segments: segments(b),
        })
        .collect();
    let markers: Vec<Marker> = report
        .branches
        .iter()
        .flat_map(|b| &b.bifurcations)
        .map(|x| Marker {
            kind: x.kind,
            param: x.orbit.param,
            mean_power_w: x.orbit.mean_power_w,
            strobe: x.orbit.eps_dot_strobe.clone(),
        })
        .collect();
    let params = report
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.param));
    let (lo, hi) = params
        .chain([range.0, range.1])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let peak = report
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.mean_power_w))
        .chain(sweep.iter().map(|s| s.mean_power_w))
        .fold(0.0, f64::max);
    ContinuationPlot {
        x_desc: axis_name(parameter).to_owned(),
        x: (lo, hi),
        branches,
        markers,
        sweep,
        scale: PowerScale::for_peak(peak),
    }
}

/// One entry of a branch drawn as a line: a point (with its stability) or a bifurcation
/// (which joins the runs on either side).
struct Vertex<'a> {
    stable: Option<bool>,
    param: f64,
    power: f64,
    strobe: &'a [f64],
}

/// A branch's points with its bifurcations in their places, cut into runs of one
/// stability (a bifurcation ends one run and starts the next).
fn segments(b: &gyro_engine::studies::continuation::BranchReport) -> Vec<Segment> {
    let mut vertices: Vec<Vertex<'_>> = Vec::new();
    for (i, p) in b.points.iter().enumerate() {
        vertices.push(Vertex {
            stable: Some(p.stable),
            param: p.param,
            power: p.mean_power_w,
            strobe: &p.eps_dot_strobe,
        });
        for x in b.bifurcations.iter().filter(|x| x.after_point == i) {
            vertices.push(Vertex {
                stable: None,
                param: x.orbit.param,
                power: x.orbit.mean_power_w,
                strobe: &x.orbit.eps_dot_strobe,
            });
        }
    }
    let k = b.forcing_periods;
    let mut out: Vec<Segment> = Vec::new();
    for w in vertices.windows(2) {
        let stable = match (w[0].stable, w[1].stable) {
            (Some(a), Some(b)) => a && b,
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => false,
        };
        let seg = match out.last_mut() {
            Some(s) if s.stable == stable && !s.power.is_empty() => s,
            _ => {
                out.push(Segment {
                    stable,
                    power: vec![(w[0].param, w[0].power)],
                    strobe: (0..k)
                        .map(|j| {
                            vec![(w[0].param, w[0].strobe.get(j).copied().unwrap_or(f64::NAN))]
                        })
                        .collect(),
                });
                out.last_mut().expect("just pushed")
            }
        };
        seg.power.push((w[1].param, w[1].power));
        for (j, curve) in seg.strobe.iter_mut().enumerate() {
            curve.push((w[1].param, w[1].strobe.get(j).copied().unwrap_or(f64::NAN)));
        }
    }
    out
}

/// Draws the plot into the PNG file `path`: the title band, the legend, the power and the
/// ε̇_m panels.
pub fn render(path: &Path, data: &ContinuationPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let rest = legend_band(body, &legend(data))?;
        let h = rest.dim_in_pixel().1;
        let (top, bottom) = rest.split_vertically(h / 2);
        let s = data.scale;
        panel(
            &top,
            data,
            &format!("mean power P ({})", s.unit),
            |x| vec![s.apply(x.mean_power_w)],
            |seg| vec![seg.power.iter().map(|&(p, w)| (p, s.apply(w))).collect()],
            |m| vec![s.apply(m.mean_power_w)],
        )?;
        panel(
            &bottom,
            data,
            "dε/dt_m (rad/s)",
            |x| x.strobe.clone(),
            |seg| seg.strobe.clone(),
            |m| m.strobe.clone(),
        )
    })
}

/// The legend: the branches (a line each), the sweep's classes present, the kinds of
/// bifurcation present.
fn legend(data: &ContinuationPlot) -> Vec<Entry> {
    let mut e: Vec<Entry> = data
        .branches
        .iter()
        .map(|b| (b.colour.to_rgba(), b.label.clone(), Swatch::Line))
        .collect();
    e.push((
        draw::GREY.to_rgba(),
        "stable solid, unstable dashed".to_owned(),
        Swatch::Line,
    ));
    for class in PointClass::ALL {
        if data.sweep.iter().any(|s| s.class == class) {
            let text = format!("sweep: {}", class.label());
            e.push((class.colour().to_rgba(), text, Swatch::Dot));
        }
    }
    e
}

/// A marker's symbol and the legend's word for it.
fn symbol(kind: &str) -> &'static str {
    match kind {
        "fold" => "fold",
        "period-doubling" => "PD",
        "branch-point" => "BP",
        _ => "NS",
    }
}

/// Lines of `(param, value)` points.
type Lines = Vec<Vec<(f64, f64)>>;

/// One panel against the parameter: the sweep's values `of_case`, each branch's curves
/// `of_segment`, each bifurcation's values `of_marker`, with `y_desc`.
fn panel(
    area: &Area<'_>,
    data: &ContinuationPlot,
    y_desc: &str,
    of_case: impl Fn(&SweepCase) -> Vec<f64>,
    of_segment: impl Fn(&Segment) -> Lines,
    of_marker: impl Fn(&Marker) -> Vec<f64>,
) -> DrawResult {
    let curves: Vec<(RGBColor, bool, Lines)> = data
        .branches
        .iter()
        .flat_map(|b| {
            b.segments
                .iter()
                .map(|s| (b.colour, s.stable, of_segment(s)))
        })
        .collect();
    let ys = data.sweep.iter().flat_map(&of_case).chain(
        curves
            .iter()
            .flat_map(|c| c.2.iter().flatten().map(|p| p.1)),
    );
    let y = STYLE.padded(ys, false);
    let x = STYLE.padded([data.x.0, data.x.1], false);
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x,
            y,
            x_desc: &data.x_desc,
            y_desc,
        },
        &STYLE.label_areas(56, 84),
    )?;
    for class in PointClass::ALL {
        let pts = data
            .sweep
            .iter()
            .filter(|s| s.class == class)
            .flat_map(|s| of_case(s).into_iter().map(move |v| (s.param, v)));
        draw::dots(&mut ch, pts, class.colour().mix(0.6), 3)?;
    }
    for (colour, stable, lines) in &curves {
        for line in lines {
            let pts = line.iter().copied().filter(|p| p.1.is_finite());
            let style = colour.stroke_width(3);
            if *stable {
                ch.draw_series(LineSeries::new(pts, style))?;
            } else {
                ch.draw_series(DashedLineSeries::new(pts, 10, 7, style))?;
            }
        }
    }
    for m in &data.markers {
        for v in of_marker(m) {
            mark(&mut ch, m.kind, (m.param, v))?;
        }
    }
    Ok(())
}

/// A bifurcation's symbol at `at`, and its name beside it.
fn mark(ch: &mut Chart<'_, '_>, kind: &str, at: (f64, f64)) -> DrawResult {
    let ink = BLACK.stroke_width(2);
    match kind {
        "fold" => {
            ch.draw_series(std::iter::once(Circle::new(at, 8, ink)))?;
        }
        "period-doubling" => {
            ch.draw_series(std::iter::once(
                EmptyElement::at(at) + Rectangle::new([(-7, -7), (7, 7)], ink),
            ))?;
        }
        "branch-point" => {
            ch.draw_series(std::iter::once(TriangleMarker::new(at, 9, ink)))?;
        }
        _ => {
            ch.draw_series(std::iter::once(
                EmptyElement::at(at)
                    + PathElement::new(vec![(0, -9), (9, 0), (0, 9), (-9, 0), (0, -9)], ink),
            ))?;
        }
    }
    ch.draw_series(std::iter::once(
        EmptyElement::at(at)
            + Text::new(
                format!("{} {}", symbol(kind), draw::num(at.0)),
                (10, -24),
                STYLE.font(16),
            ),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyro_engine::studies::continuation::{BifurcationPoint, BranchReport, OrbitPoint};

    fn orbit(param: f64, stable: bool) -> OrbitPoint {
        OrbitPoint {
            param,
            c_pto: param,
            eps_dot_strobe: vec![-1.0 - param / 1e4, -2.0],
            multipliers: vec![[0.5, 0.0], [0.1, 0.0]],
            stable,
            mean_power_w: 2.0 * param,
        }
    }

    /// A branch that folds: stable up to the fold between its second and third points,
    /// unstable back from it.
    fn report() -> ContinuationReport {
        let points = vec![
            orbit(5000.0, true),
            orbit(5500.0, true),
            orbit(5800.0, false),
            orbit(5200.0, false),
        ];
        let fold = BifurcationPoint {
            kind: "fold",
            orbit: orbit(5890.0, false),
            after_point: 1,
        };
        ContinuationReport {
            parameter: "c-pto",
            branches: vec![BranchReport {
                forcing_periods: 2,
                winding: -2,
                end: "out-of-bounds",
                points,
                bifurcations: vec![fold],
            }],
        }
    }

    #[test]
    fn a_branch_is_cut_at_its_bifurcations_into_stable_and_unstable_runs() {
        let data = compute(Parameter::CPto, &report(), Vec::new(), (5000.0, 7000.0));
        let b = &data.branches[0];
        assert_eq!(b.label, "branch 1: period 2, rotation (-2 turns)");
        assert_eq!(b.segments.len(), 2);
        let (s, u) = (&b.segments[0], &b.segments[1]);
        assert!(s.stable && !u.stable);
        let xs = |v: &[(f64, f64)]| v.iter().map(|p| p.0).collect::<Vec<_>>();
        assert_eq!(xs(&s.power), [5000.0, 5500.0, 5890.0]);
        assert_eq!(xs(&u.power), [5890.0, 5800.0, 5200.0]);
        assert_eq!(s.strobe.len(), 2, "K curves");
        assert_eq!(
            s.strobe[1],
            [(5000.0, -2.0), (5500.0, -2.0), (5890.0, -2.0)]
        );
        assert_eq!(data.markers.len(), 1);
        assert_eq!((data.x.0, data.x.1), (5000.0, 7000.0));
        assert_eq!(data.scale.unit, "kW");
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.png");
        let sweep = (0..5)
            .map(|k| SweepCase {
                param: 5000.0 + 500.0 * k as f64,
                class: if k < 3 {
                    PointClass::Rotation
                } else {
                    PointClass::Chaotic
                },
                mean_power_w: 9000.0,
                strobe: vec![-1.5, -2.0],
            })
            .collect();
        let data = compute(Parameter::CPto, &report(), sweep, (5000.0, 7000.0));
        let labels = Labels {
            title: "continuation".into(),
            subtitle: "T = 5 s".into(),
        };
        render(&path, &data, &labels).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
