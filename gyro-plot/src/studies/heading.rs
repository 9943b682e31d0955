//! `gyro-sim heading-sweep --plot`: the mean power against the waves' heading as a polar
//! plot, the radius the power (kW) at the angle β from the hull's x axis: the total of
//! all PTOs, and each unit's when there are several; rings of equal power and a spoke at
//! each heading swept, labelled.

use std::path::Path;

use gyro_engine::studies::HeadingPoint;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Labels, STYLE};
use crate::draw::{self, Axes, Chart, DrawResult, PALETTE, RenderError};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1300, 1300);

/// One curve: its name and (β in degrees, power in kW) at each heading, in sweep order.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// `total`, or the unit's name.
    pub name: String,
    /// (β, P) per heading.
    pub points: Vec<(f64, f64)>,
}

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingPlot {
    /// The total first, then each unit's curve when there are several.
    pub curves: Vec<Curve>,
    /// The headings, degrees, ascending.
    pub headings: Vec<f64>,
    /// The radii of the rings, kW (the outermost bounds every curve).
    pub rings: Vec<f64>,
}

/// The plot's data from the command's `points`; `units` names each PTO (their order in
/// [`HeadingPoint::units_w`]).
pub fn compute(points: &[HeadingPoint], units: &[String]) -> HeadingPlot {
    let curve = |name: &str, f: &dyn Fn(&HeadingPoint) -> f64| Curve {
        name: name.to_owned(),
        points: points.iter().map(|p| (p.heading_deg, f(p) / 1e3)).collect(),
    };
    let mut curves = vec![curve("total", &|p| p.mean_power_w)];
    if units.len() > 1 {
        for (k, name) in units.iter().enumerate() {
            curves.push(curve(name, &|p| {
                p.units_w.get(k).copied().unwrap_or(f64::NAN)
            }));
        }
    }
    let peak = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .filter(|p| p.is_finite())
        .fold(0.0f64, f64::max);
    let mut headings: Vec<f64> = points.iter().map(|p| p.heading_deg).collect();
    headings.sort_by(f64::total_cmp);
    headings.dedup();
    HeadingPlot {
        curves,
        headings,
        rings: rings(peak),
    }
}

/// Four or five rings at a round spacing (1, 2 or 5 times a power of ten) up to at least
/// `peak` (kW); `[1]` for no power.
pub fn rings(peak: f64) -> Vec<f64> {
    if peak <= 0.0 || peak.is_nan() {
        return vec![1.0];
    }
    let raw = peak / 4.0;
    let p10 = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p10)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p10);
    let n = (peak / step).ceil().max(1.0) as usize;
    (1..=n).map(|k| k as f64 * step).collect()
}

/// (x, y) of power `r` (kW) at heading `beta` (degrees).
fn polar(beta: f64, r: f64) -> (f64, f64) {
    let (s, c) = beta.to_radians().sin_cos();
    (r * c, r * s)
}

impl HeadingPlot {
    /// The chart's ranges: the quadrants the headings reach, to the outer ring, padded.
    fn ranges(&self) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
        let r = self.rings.last().copied().unwrap_or(1.0) * 1.12;
        let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        // The spokes' ends and the arcs between them (sampled every degree).
        let (lo, hi) = (
            self.headings.first().copied().unwrap_or(0.0),
            self.headings.last().copied().unwrap_or(0.0),
        );
        let steps = ((hi - lo).ceil() as usize).max(1);
        for k in 0..=steps {
            let (x, y) = polar(lo + (hi - lo) * k as f64 / steps as f64, r);
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        let pad = 0.04 * r;
        ((x0 - pad)..(x1 + pad), (y0 - pad)..(y1 + pad))
    }
}

/// Draws the plot into the PNG file `path`.
pub fn render(path: &Path, data: &HeadingPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let (x, y) = data.ranges();
        let mut ch = draw::chart(
            body,
            &Axes {
                caption: "mean power P(β) (kW) at heading β",
                x,
                y,
                x_desc: "P cos β (kW), along the hull's x axis",
                y_desc: "P sin β (kW)",
            },
            &STYLE.label_areas(56, 80),
        )?;
        rings_and_spokes(&mut ch, data)?;
        for (k, c) in data.curves.iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = c
                .points
                .iter()
                .filter(|p| p.1.is_finite())
                .map(|&(b, r)| polar(b, r))
                .collect();
            let width = if k == 0 { 3 } else { 2 };
            ch.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(width)))?
                .label(c.name.clone())
                .legend(draw::line_swatch(colour, 24, width));
            draw::dots(&mut ch, pts, colour.to_rgba(), 5)?;
        }
        draw::series_legend(&mut ch, SeriesLabelPosition::UpperRight, 16, &STYLE)
    })
}

/// The rings of equal power over the headings' span, each labelled with its kW, and a
/// spoke at each heading labelled with its β.
fn rings_and_spokes(ch: &mut Chart<'_, '_>, data: &HeadingPlot) -> DrawResult {
    let (lo, hi) = (
        data.headings.first().copied().unwrap_or(0.0),
        data.headings.last().copied().unwrap_or(0.0),
    );
    let grid = draw::GREY.mix(0.6);
    let font = STYLE.label_font(14);
    let steps = ((hi - lo).ceil() as usize).max(1);
    for &r in &data.rings {
        let arc: Vec<(f64, f64)> = (0..=steps)
            .map(|k| polar(lo + (hi - lo) * k as f64 / steps as f64, r))
            .collect();
        ch.draw_series(LineSeries::new(arc, grid.stroke_width(1)))?;
        ch.draw_series(std::iter::once(Text::new(
            format!("{} kW", draw::num(r)),
            polar(lo, r),
            font.clone().pos(Pos::new(HPos::Center, VPos::Top)),
        )))?;
    }
    let outer = data.rings.last().copied().unwrap_or(1.0);
    for &b in &data.headings {
        ch.draw_series(LineSeries::new(
            [(0.0, 0.0), polar(b, outer)],
            grid.stroke_width(1),
        ))?;
        ch.draw_series(std::iter::once(Text::new(
            format!("{}°", draw::num(b)),
            polar(b, outer * 1.05),
            font.clone().pos(Pos::new(HPos::Center, VPos::Center)),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(b: f64, units: [f64; 2]) -> HeadingPoint {
        HeadingPoint {
            heading_deg: b,
            mean_power_w: units[0] + units[1],
            units_w: units.to_vec(),
        }
    }

    #[test]
    fn rings_are_round_and_reach_the_peak() {
        assert_eq!(rings(7.3), [2.0, 4.0, 6.0, 8.0]);
        assert_eq!(rings(20.0), [5.0, 10.0, 15.0, 20.0]);
        assert_eq!(rings(0.9), [0.5, 1.0]);
        assert_eq!(rings(0.0), [1.0]);
    }

    #[test]
    fn curves_in_kw_the_total_first_then_each_unit() {
        let pts = [point(0.0, [3000.0, 1000.0]), point(90.0, [500.0, 500.0])];
        let d = compute(&pts, &["a".into(), "b".into()]);
        assert_eq!(d.curves.len(), 3);
        assert_eq!(d.curves[0].points, [(0.0, 4.0), (90.0, 1.0)]);
        assert_eq!(d.curves[2].name, "b");
        assert_eq!(d.curves[2].points, [(0.0, 1.0), (90.0, 0.5)]);
        assert_eq!(d.headings, [0.0, 90.0]);
        assert_eq!(*d.rings.last().unwrap(), 4.0);
        // One unit: the total alone.
        assert_eq!(compute(&pts, &["a".into()]).curves.len(), 1);
        // A quarter plane for 0–90°.
        let (x, y) = d.ranges();
        assert!(x.start < 0.0 && x.start > -0.5 && x.end > 4.0);
        assert!(y.start < 0.0 && y.start > -0.5 && y.end > 4.0);
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let pts: Vec<HeadingPoint> = (0..7)
            .map(|k| {
                let b = 15.0 * k as f64;
                point(b, [4000.0 * b.to_radians().cos().abs() + 100.0, 2000.0])
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("polar.png");
        render(
            &path,
            &compute(&pts, &["a".into(), "b".into()]),
            &Labels::default(),
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
