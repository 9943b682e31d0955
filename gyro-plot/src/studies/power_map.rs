//! `gyro-sim power-map --plot`: heat maps over forcing period × pitch amplitude (a hull's:
//! × wave height) of the best mean power (kW) and of the optimal c_PTO (N m s/rad), with
//! colour bars — drawn as Fig. 14 is ([`draw::heat_map`]).

use std::path::Path;

use super::{Labels, STYLE};
use crate::draw::{self, Cell, HeatMap, PowerScale, RenderError};
use gyro_engine::studies::PowerPoint;

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 1200);

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerMapPlot {
    /// The grid's periods, ascending, s.
    pub periods: Vec<f64>,
    /// The grid's amplitudes, ascending, degrees (a hull's wave heights, m).
    pub amplitudes: Vec<f64>,
    /// What the second axis is: the pitch amplitude, or a hull's wave height.
    pub y_desc: &'static str,
    /// The best mean power of each case, kW.
    pub power_kw: Vec<Cell>,
    /// The optimal c_PTO of each case, N m s/rad (no value where the ramp found no power).
    pub c_pto: Vec<Cell>,
}

/// `v` sorted, duplicates dropped.
fn axis(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The second axis of prescribed motion.
pub const AMPLITUDE_AXIS: &str = "pitch amplitude θ_a (°)";

/// The second axis of a hull in regular waves.
pub const WAVE_HEIGHT_AXIS: &str = "wave height H (m)";

/// The plot's data from the command's `points`: a cell per case at (period, amplitude),
/// or at (period, wave height) when every point is a hull's. A case whose ramp found no
/// power (best mean power 0, where the engine reports c_PTO 0) has no optimal c_PTO.
pub fn compute(points: &[PowerPoint]) -> PowerMapPlot {
    let hull = !points.is_empty() && points.iter().all(|p| p.wave_height_m.is_some());
    let y = |p: &PowerPoint| match p.wave_height_m {
        Some(h) if hull => h,
        _ => p.amplitude_deg,
    };
    let cell = |p: &PowerPoint, value: f64| Cell {
        x: p.period_s,
        y: y(p),
        value,
    };
    PowerMapPlot {
        periods: axis(points.iter().map(|p| p.period_s)),
        amplitudes: axis(points.iter().map(y)),
        y_desc: if hull {
            WAVE_HEIGHT_AXIS
        } else {
            AMPLITUDE_AXIS
        },
        power_kw: points
            .iter()
            .map(|p| cell(p, PowerScale::KW.apply(p.best_mean_power_w)))
            .collect(),
        c_pto: points
            .iter()
            .map(|p| {
                let c = if p.best_mean_power_w > 0.0 {
                    p.optimal_c_pto
                } else {
                    f64::NAN
                };
                cell(p, c)
            })
            .collect(),
    }
}

/// The smallest and largest finite value of `cells` (`(0, 1)` if none).
pub fn value_range(cells: &[Cell]) -> (f64, f64) {
    let (lo, hi) = cells
        .iter()
        .filter(|c| c.value.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c.value), b.max(c.value))
        });
    if lo <= hi { (lo, hi) } else { (0.0, 1.0) }
}

impl PowerMapPlot {
    /// A map of `cells` over the grid, from `range.0` to `range.1`.
    fn heat<'a>(
        &'a self,
        (caption, unit): (&'a str, &'a str),
        cells: &'a [Cell],
        range: (f64, f64),
    ) -> HeatMap<'a> {
        HeatMap {
            caption,
            unit,
            xs: &self.periods,
            ys: &self.amplitudes,
            x_desc: "forcing period T (s)",
            y_desc: self.y_desc,
            cells,
            range,
        }
    }

    /// The two maps: the power from 0 kW to its largest, the c_PTO over its range.
    fn maps(&self) -> [HeatMap<'_>; 2] {
        let peak = value_range(&self.power_kw).1.max(0.0);
        [
            self.heat(("best mean power (kW)", "kW"), &self.power_kw, (0.0, peak)),
            self.heat(
                ("optimal c_PTO (N m s/rad)", "N m s/rad"),
                &self.c_pto,
                value_range(&self.c_pto),
            ),
        ]
    }
}

/// Draws the plot into the PNG file `path`: the title band, the map of the best power
/// over the map of the optimal c_PTO.
pub fn render(path: &Path, data: &PowerMapPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        if data.periods.is_empty() || data.amplitudes.is_empty() {
            return Ok(());
        }
        draw::grid(body, (2, 1), &data.maps(), |area, map| {
            draw::heat_map(area, map, &STYLE.label_areas(56, 80))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(t: f64, a: f64, w: f64, c: f64) -> PowerPoint {
        PowerPoint {
            period_s: t,
            amplitude_deg: a,
            wave_height_m: None,
            best_mean_power_w: w,
            optimal_c_pto: c,
        }
    }

    #[test]
    fn cells_on_sorted_axes_in_kw_without_an_optimum_where_no_power() {
        let pts = [
            point(10.0, 8.0, 2500.0, 3000.0),
            point(10.0, 6.0, 0.0, 0.0),
            point(5.0, 8.0, 9000.0, 6000.0),
            point(5.0, 6.0, 4000.0, 5000.0),
        ];
        let d = compute(&pts);
        assert_eq!(d.periods, [5.0, 10.0]);
        assert_eq!(d.amplitudes, [6.0, 8.0]);
        let kw: Vec<f64> = d.power_kw.iter().map(|c| c.value).collect();
        assert_eq!(kw, [2.5, 0.0, 9.0, 4.0]);
        assert!(d.c_pto[1].value.is_nan());
        assert_eq!((d.c_pto[0].x, d.c_pto[0].y), (10.0, 8.0));
        assert_eq!(value_range(&d.c_pto), (3000.0, 6000.0));
        let [power, c] = d.maps();
        assert_eq!((power.range, c.range), ((0.0, 9.0), (3000.0, 6000.0)));
        assert_eq!(power.unit, "kW");
        assert_eq!(power.y_desc, AMPLITUDE_AXIS);
    }

    /// A hull's points are placed and labelled by their wave height, not their
    /// (unprescribed, 0) pitch amplitude.
    #[test]
    fn a_hulls_map_is_over_wave_heights() {
        let hull = |t: f64, h: f64, w: f64| PowerPoint {
            amplitude_deg: 0.0,
            wave_height_m: Some(h),
            ..point(t, 0.0, w, 4000.0)
        };
        let d = compute(&[hull(5.0, 0.5, 800.0), hull(5.0, 1.0, 3200.0)]);
        assert_eq!(d.amplitudes, [0.5, 1.0]);
        assert_eq!((d.power_kw[1].x, d.power_kw[1].y), (5.0, 1.0));
        assert_eq!(d.maps()[0].y_desc, WAVE_HEIGHT_AXIS);
    }

    #[test]
    fn a_map_without_values_still_has_a_range() {
        let d = compute(&[point(5.0, 8.0, 0.0, 0.0)]);
        assert_eq!(value_range(&d.c_pto), (0.0, 1.0));
        assert_eq!(d.maps()[0].range, (0.0, 0.0));
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let pts: Vec<PowerPoint> = [3.0, 6.0, 9.0]
            .iter()
            .flat_map(|&t| {
                [4.0, 8.0, 12.0, 16.0].map(|a| point(t, a, 1000.0 * a / t, 500.0 * a / t + 1000.0))
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("map.png");
        render(&path, &compute(&pts), &Labels::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
