//! `gyro-sim sweep-pto --plot`: the mean power against c_PTO — the fixed values as dots
//! coloured by their steady state (periodic oscillation, periodic rotation, chaotic,
//! undetermined), with `--ramp` the slow ramp's 24-period moving mean as a line, each
//! optimum ringed — and under it the branch count of ε̇_m (the response's period, or
//! "> 16": chaotic) against c_PTO, the ramp's 24-period windows as squares.

use std::ops::Range;
use std::path::Path;

use plotters::prelude::*;

use super::Class;
use super::{Entry, Labels, ROWS_STYLE, STYLE, legend_band, row_labels, row_lines};
use crate::draw::{self, Area, Axes, Chart, DrawResult, PowerScale, RenderError, Swatch};
use gyro_engine::studies::{RampSweep, RegimeReport, SweepOptimum};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 1150);

/// The colour of an undetermined point: lighter than a chaotic one, visible on white.
const UNDETERMINED_DOT: RGBColor = RGBColor(185, 185, 185);

/// What a steady state is, for its colour: the branch count of ε̇_m first (chaotic,
/// undetermined), then, for a periodic one, rotation or oscillation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointClass {
    /// Periodic, ε̇ changes sign (oscillation).
    Periodic,
    /// Periodic, ε̇ never changes sign (rotation).
    Rotation,
    /// More than 16 branches of ε̇_m.
    Chaotic,
    /// The window too short to tell.
    Undetermined,
}

impl PointClass {
    /// The four, in the legend's order.
    pub const ALL: [PointClass; 4] = [
        PointClass::Periodic,
        PointClass::Rotation,
        PointClass::Chaotic,
        PointClass::Undetermined,
    ];

    /// The class of a branch count of ε̇_m (`None`: chaotic if `chaotic`, else
    /// undetermined) and a rotation flag.
    pub fn new(branches: Option<usize>, chaotic: bool, rotation: bool) -> PointClass {
        match (branches, chaotic, rotation) {
            (Some(_), _, true) => PointClass::Rotation,
            (Some(_), _, false) => PointClass::Periodic,
            (None, true, _) => PointClass::Chaotic,
            (None, false, _) => PointClass::Undetermined,
        }
    }

    /// Its colour: blue, orange (the figures' rotation), dark grey, light grey.
    pub fn colour(self) -> RGBColor {
        match self {
            PointClass::Periodic => draw::BLUE,
            PointClass::Rotation => draw::ORANGE,
            PointClass::Chaotic => draw::CHAOTIC,
            PointClass::Undetermined => UNDETERMINED_DOT,
        }
    }

    /// Its name in the legend.
    pub fn label(self) -> &'static str {
        match self {
            PointClass::Periodic => "periodic, oscillation",
            PointClass::Rotation => "periodic, rotation",
            PointClass::Chaotic => "chaotic (> 16 branches)",
            PointClass::Undetermined => "undetermined",
        }
    }
}

/// One fixed value of c_PTO.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedPoint {
    /// The damping, N m s/rad.
    pub c_pto: f64,
    /// The window's mean power, W.
    pub mean_power_w: f64,
    /// Its colour's class.
    pub class: PointClass,
    /// Its branch count of ε̇_m.
    pub count: Class,
}

/// One 24-period window along the ramp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RampWindow {
    /// c_PTO at its centre, N m s/rad.
    pub c_pto: f64,
    /// Its colour's class.
    pub class: PointClass,
    /// Its branch count of ε̇_m (at most 8 resolved in 24 periods).
    pub count: Class,
}

/// The slow ramp.
#[derive(Clone, Debug, PartialEq)]
pub struct RampLine {
    /// `(c_PTO, mean power)` of the 24-period moving mean, N m s/rad and W.
    pub points: Vec<(f64, f64)>,
    /// Its optimum (after the first 24 periods).
    pub optimum: Option<SweepOptimum>,
    /// Its windows.
    pub windows: Vec<RampWindow>,
}

/// The rows of the branch-count axis: the counts 1 … `top`, then a row for chaotic and
/// one for undetermined, each only when some point has that class.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchAxis {
    /// The largest periodic count shown (at least 1).
    pub top: usize,
    /// The row of "> 16" (chaotic).
    pub chaotic: Option<f64>,
    /// The row of "?" (undetermined).
    pub undetermined: Option<f64>,
}

impl BranchAxis {
    /// The rows for `classes`.
    pub fn of(classes: impl IntoIterator<Item = Class>) -> BranchAxis {
        let (mut top, mut chaotic, mut undetermined) = (1, false, false);
        for c in classes {
            match c {
                Class::Periodic(n) => top = top.max(n),
                Class::Chaotic => chaotic = true,
                Class::Undetermined => undetermined = true,
            }
        }
        let first = top as f64 + 1.5;
        let chaotic = chaotic.then_some(first);
        let undetermined = undetermined.then_some(first + f64::from(u8::from(chaotic.is_some())));
        BranchAxis {
            top,
            chaotic,
            undetermined,
        }
    }

    /// The height of class `c` on the axis.
    pub fn y(&self, c: Class) -> f64 {
        let extra = self.top as f64 + 1.5;
        match c {
            Class::Periodic(n) => n as f64,
            Class::Chaotic => self.chaotic.unwrap_or(extra),
            Class::Undetermined => self.undetermined.unwrap_or(extra),
        }
    }

    /// The axis range: every row with room around it.
    pub fn range(&self) -> Range<f64> {
        let last = [self.chaotic, self.undetermined]
            .into_iter()
            .flatten()
            .fold(self.top as f64, f64::max);
        0.4..(last + 0.6)
    }

    /// The labelled rows: every count up to 8, 1, 2, 4, 8, 12, 16 beyond, then "> 16"
    /// and "?".
    pub fn labels(&self) -> Vec<(f64, String)> {
        let counts: Vec<usize> = if self.top <= 8 {
            (1..=self.top).collect()
        } else {
            [1, 2, 4, 8, 12, 16]
                .into_iter()
                .filter(|&n| n <= self.top)
                .collect()
        };
        let mut out: Vec<(f64, String)> =
            counts.iter().map(|&n| (n as f64, n.to_string())).collect();
        out.extend(self.chaotic.map(|y| (y, "> 16".to_owned())));
        out.extend(self.undetermined.map(|y| (y, "?".to_owned())));
        out
    }
}

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPlot {
    /// The swept range `[A, B]`, N m s/rad.
    pub c_range: (f64, f64),
    /// The fixed values, in order.
    pub fixed: Vec<FixedPoint>,
    /// The fixed values' optimum.
    pub optimum: Option<SweepOptimum>,
    /// The ramp, with `--ramp`.
    pub ramp: Option<RampLine>,
    /// W or kW.
    pub scale: PowerScale,
    /// The rows of the branch panel.
    pub branches: BranchAxis,
}

/// The plot's data from the fixed values' steady states `points`, their `optimum`, the
/// ramp if any, and the swept range `c_range` (N m s/rad).
pub fn compute(
    points: &[RegimeReport],
    optimum: Option<SweepOptimum>,
    ramp: Option<&RampSweep>,
    c_range: (f64, f64),
) -> SweepPlot {
    let fixed: Vec<FixedPoint> = points
        .iter()
        .map(|r| FixedPoint {
            c_pto: r.c_pto,
            mean_power_w: r.mean_power_w,
            class: PointClass::new(r.branches, r.chaotic, r.rotation),
            count: Class::of(r.branches, r.chaotic),
        })
        .collect();
    let ramp = ramp.map(ramp_line);
    let peak = fixed
        .iter()
        .map(|p| p.mean_power_w)
        .chain(ramp.iter().flat_map(|r| r.points.iter().map(|p| p.1)))
        .fold(0.0f64, f64::max);
    let counts = fixed.iter().map(|p| p.count);
    let ramp_counts = ramp.iter().flat_map(|r| r.windows.iter().map(|w| w.count));
    SweepPlot {
        c_range,
        branches: BranchAxis::of(counts.chain(ramp_counts)),
        fixed,
        optimum,
        ramp,
        scale: PowerScale::for_peak(peak),
    }
}

fn ramp_line(r: &RampSweep) -> RampLine {
    RampLine {
        points: r.points.iter().map(|p| (p.c_pto, p.mean_power_w)).collect(),
        optimum: r.optimum,
        windows: r
            .windows
            .iter()
            .map(|w| {
                let (b, chaotic) = (w.branches.branches(), w.branches.is_chaotic());
                RampWindow {
                    c_pto: w.c_pto,
                    class: PointClass::new(b, chaotic, w.rotation),
                    count: Class::of(b, chaotic),
                }
            })
            .collect(),
    }
}

impl SweepPlot {
    /// The c_PTO axis, N m s/rad: the swept range with 2 % on each side.
    pub fn c_axis(&self) -> Range<f64> {
        draw::padded([self.c_range.0, self.c_range.1], false, 0.02)
    }

    /// The power axis, in [`SweepPlot::scale`]: from 0 to above the largest power.
    pub fn power_axis(&self) -> Range<f64> {
        let fixed = self.fixed.iter().map(|p| p.mean_power_w);
        let ramp = self.ramp.iter().flat_map(|r| r.points.iter().map(|p| p.1));
        STYLE.padded(fixed.chain(ramp).map(|w| self.scale.apply(w)), true)
    }

    /// The classes the fixed values and the ramp's windows have, in the legend's order.
    pub fn classes_present(&self) -> Vec<PointClass> {
        let ramp = self
            .ramp
            .iter()
            .flat_map(|r| r.windows.iter().map(|w| w.class));
        let present: Vec<PointClass> = self.fixed.iter().map(|p| p.class).chain(ramp).collect();
        PointClass::ALL
            .into_iter()
            .filter(|c| present.contains(c))
            .collect()
    }

    /// `c_PTO = 6000 N m s/rad, 9.1 kW`.
    fn optimum_text(&self, o: &SweepOptimum) -> String {
        let p = self.scale.apply(o.mean_power_w);
        format!(
            "c_PTO = {} N m s/rad, {} {}",
            draw::num(o.c_pto),
            draw::num(p),
            self.scale.unit
        )
    }

    /// The legend: the classes present, the ramp, the optima.
    fn legend(&self) -> Vec<Entry> {
        let mut v: Vec<Entry> = self
            .classes_present()
            .into_iter()
            .map(|c| (c.colour().to_rgba(), c.label().to_owned(), Swatch::Dot))
            .collect();
        if self.ramp.is_some() {
            let line = "slow ramp: 24-period moving mean (squares: its windows)".to_owned();
            v.push((BLACK.to_rgba(), line, Swatch::Line));
        }
        if let Some(o) = &self.optimum {
            let text = format!("○ best fixed value: {}", self.optimum_text(o));
            v.push((draw::RED.to_rgba(), text, Swatch::Dot));
        }
        if let Some(o) = self.ramp.as_ref().and_then(|r| r.optimum.as_ref()) {
            let text = format!("○ ramp optimum: {}", self.optimum_text(o));
            v.push((BLACK.to_rgba(), text, Swatch::Dot));
        }
        v
    }
}

/// Draws the plot into the PNG file `path`: the title band, the legend, the power panel
/// and the branch panel.
pub fn render(path: &Path, data: &SweepPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let panels = legend_band(body, &data.legend())?;
        let h = panels.dim_in_pixel().1;
        let (top, bottom) = panels.split_vertically(h * 58 / 100);
        draw_power(&top, data)?;
        draw_branches(&bottom, data)
    })
}

/// A ring of `radius` px in `colour` at `p` (a marked optimum).
fn ring(ch: &mut Chart<'_, '_>, p: (f64, f64), radius: u32, colour: RGBColor) -> DrawResult {
    ch.draw_series(std::iter::once(Circle::new(
        p,
        radius,
        colour.stroke_width(3),
    )))?;
    Ok(())
}

/// Mean power against c_PTO: the ramp's line, the fixed values' dots, the optima ringed.
fn draw_power(area: &Area<'_>, data: &SweepPlot) -> DrawResult {
    let s = data.scale;
    let y_desc = format!("mean power P ({})", s.unit);
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x: data.c_axis(),
            y: data.power_axis(),
            x_desc: "c_PTO (N m s/rad)",
            y_desc: &y_desc,
        },
        &STYLE.label_areas(56, 84),
    )?;
    if let Some(r) = &data.ramp {
        let pts = r.points.iter().map(|&(c, w)| (c, s.apply(w)));
        ch.draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))?;
        if let Some(o) = r.optimum {
            ring(&mut ch, (o.c_pto, s.apply(o.mean_power_w)), 9, BLACK)?;
        }
    }
    for class in PointClass::ALL {
        let pts = data.fixed.iter().filter(|p| p.class == class);
        let pts = pts.map(|p| (p.c_pto, s.apply(p.mean_power_w)));
        draw::dots(&mut ch, pts, class.colour().to_rgba(), 6)?;
    }
    if let Some(o) = data.optimum {
        ring(&mut ch, (o.c_pto, s.apply(o.mean_power_w)), 12, draw::RED)?;
    }
    Ok(())
}

/// The branch count of ε̇_m against c_PTO: the fixed values as dots, the ramp's windows
/// as squares, rows labelled by count, "> 16" and "?".
fn draw_branches(area: &Area<'_>, data: &SweepPlot) -> DrawResult {
    let axis = data.branches;
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x: data.c_axis(),
            y: axis.range(),
            x_desc: "c_PTO (N m s/rad)",
            y_desc: "branches of dε/dt_m",
        },
        &ROWS_STYLE,
    )?;
    let labels = axis.labels();
    row_lines(&mut ch, labels.iter().map(|l| l.0))?;
    if let Some(r) = &data.ramp {
        ch.draw_series(r.windows.iter().map(|w| {
            let style = w.class.colour().stroke_width(2);
            EmptyElement::at((w.c_pto, axis.y(w.count))) + Rectangle::new([(-5, -5), (5, 5)], style)
        }))?;
    }
    for class in PointClass::ALL {
        let pts = data.fixed.iter().filter(|p| p.class == class);
        let pts = pts.map(|p| (p.c_pto, axis.y(p.count)));
        draw::dots(&mut ch, pts, class.colour().to_rgba(), 6)?;
    }
    row_labels(area, &ch, &labels, 16)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::test_data::regime;
    use gyro_engine::analysis::{BranchCount, WindowSummary};
    use gyro_engine::studies::RampPoint;

    fn undetermined(c: f64) -> RegimeReport {
        RegimeReport {
            chaotic: false,
            classification: "undetermined",
            ..regime(c, None, false, 10.0, 0.0)
        }
    }

    #[test]
    fn points_are_coloured_by_their_steady_state() {
        let new = PointClass::new;
        assert_eq!(new(Some(2), false, false), PointClass::Periodic);
        assert_eq!(new(Some(1), false, true), PointClass::Rotation);
        assert_eq!(new(None, true, true), PointClass::Chaotic);
        assert_eq!(new(None, false, false), PointClass::Undetermined);
        let colours: Vec<RGBColor> = PointClass::ALL.iter().map(|c| c.colour()).collect();
        assert_eq!(colours[..3], [draw::BLUE, draw::ORANGE, draw::CHAOTIC]);
        for (i, a) in colours.iter().enumerate() {
            assert!(colours[i + 1..].iter().all(|b| b != a), "{colours:?}");
        }
        // Every class shows on white.
        assert!(colours.iter().all(|c| c.0 < 200 || c.1 < 200 || c.2 < 200));
    }

    #[test]
    fn the_branch_axis_has_a_row_per_class_present() {
        let a = BranchAxis::of([Class::Periodic(1), Class::Periodic(4)]);
        assert_eq!((a.top, a.chaotic, a.undetermined), (4, None, None));
        assert_eq!(a.range(), 0.4..4.6);
        let labels: Vec<String> = a.labels().into_iter().map(|l| l.1).collect();
        assert_eq!(labels, ["1", "2", "3", "4"]);
        let a = BranchAxis::of([Class::Periodic(12), Class::Chaotic, Class::Undetermined]);
        assert_eq!(
            (a.y(Class::Chaotic), a.y(Class::Undetermined)),
            (13.5, 14.5)
        );
        assert_eq!(a.range(), 0.4..15.1);
        let labels: Vec<String> = a.labels().into_iter().map(|l| l.1).collect();
        assert_eq!(labels, ["1", "2", "4", "8", "12", "> 16", "?"]);
        let a = BranchAxis::of([Class::Undetermined]);
        assert_eq!((a.top, a.y(Class::Undetermined)), (1, 2.5));
    }

    fn ramp() -> RampSweep {
        let window = |c: f64, branches: BranchCount, rotation: bool| WindowSummary {
            t_start: 0.0,
            t_end: 120.0,
            t_centre: 60.0,
            forcing_period: 5.0,
            frequency_hz: 0.2,
            c_pto: c,
            branches,
            branches_amplitude: branches,
            rotation,
            mean_power_w: 0.0,
            max_power_w: 0.0,
            eps_dot_amplitude_max: None,
            eps_bar_mean: None,
            eps_dot_min: 0.0,
            eps_dot_max: 0.0,
            extremes: 0,
            strobe_samples: 0,
        };
        RampSweep {
            points: (0..=20)
                .map(|k| RampPoint {
                    t_s: 100.0 * k as f64,
                    c_pto: 1000.0 * k as f64,
                    mean_power_w: 3000.0 - 20.0 * (k as f64 - 6.0).powi(2),
                })
                .collect(),
            windows: vec![
                window(1000.0, BranchCount::Undetermined, false),
                window(6000.0, BranchCount::Periodic(1), true),
            ],
            optimum: Some(SweepOptimum {
                c_pto: 6000.0,
                mean_power_w: 3000.0,
            }),
        }
    }

    #[test]
    fn the_axes_hold_the_fixed_values_and_the_ramp() {
        let points = [
            regime(0.0, None, false, 0.0, 0.1),
            regime(10_000.0, Some(2), false, 2500.0, -0.1),
            regime(20_000.0, Some(1), true, 900.0, -0.2),
        ];
        let best = gyro_engine::studies::optimum(&points);
        let d = compute(&points, best, None, (0.0, 20_000.0));
        assert_eq!(d.scale, PowerScale::KW);
        assert_eq!(d.c_axis(), -400.0..20_400.0);
        let y = d.power_axis();
        assert!(y.start < 0.0 && (2.5..2.7).contains(&y.end), "{y:?}");
        let present = d.classes_present();
        assert_eq!(
            present,
            [
                PointClass::Periodic,
                PointClass::Rotation,
                PointClass::Chaotic
            ]
        );
        assert_eq!(d.branches.chaotic, Some(3.5));
        let legend: Vec<String> = d.legend().into_iter().map(|e| e.1).collect();
        assert_eq!(
            legend.last().unwrap(),
            "○ best fixed value: c_PTO = 10000 N m s/rad, 2.5 kW"
        );
        // With the ramp: its larger power, its undetermined window, its optimum.
        let mut points = points.to_vec();
        points.push(undetermined(5000.0));
        let r = ramp();
        let d = compute(&points, best, Some(&r), (0.0, 20_000.0));
        assert!(d.power_axis().end > 3.0);
        assert_eq!(d.branches.undetermined, Some(4.5));
        let legend: Vec<String> = d.legend().into_iter().map(|e| e.1).collect();
        assert_eq!(legend.len(), 4 + 3);
        assert_eq!(
            legend.last().unwrap(),
            "○ ramp optimum: c_PTO = 6000 N m s/rad, 3 kW"
        );
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let points: Vec<RegimeReport> = (0..=10)
            .map(|k| {
                let c = 2000.0 * k as f64;
                match k {
                    0 | 1 => regime(c, None, false, 100.0 * k as f64, 0.1),
                    2..=4 => regime(c, Some(1), true, 2500.0 + 100.0 * k as f64, -0.2),
                    5 => undetermined(c),
                    _ => regime(c, Some(2), false, 1500.0, -0.1),
                }
            })
            .collect();
        let best = gyro_engine::studies::optimum(&points);
        let r = ramp();
        let d = compute(&points, best, Some(&r), (0.0, 20_000.0));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sweep.png");
        render(&path, &d, &Labels::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
