//! The plot of `gyro-sim hydro --plot`: each free rotation's radiation data against its
//! fitted state space, B(ω) and A(ω) − A∞, the data as dots and the fit as a line on a
//! fine grid (docs/hydro.md §4).

use std::path::Path;

use gyro_engine::hull::HullHydro;
use plotters::prelude::*;

use super::{Labels, STYLE};
use crate::draw::{self, Area, Axes, DrawResult, RenderError};

/// The picture's size, px.
pub const SIZE: (u32, u32) = (1600, 1100);

/// One rotation's curves.
#[derive(Clone, Debug, PartialEq)]
pub struct RotationCurves {
    /// `roll`, `pitch`, `yaw`.
    pub name: &'static str,
    /// The fit's order and R² on B and on A − A∞.
    pub fit: (usize, f64, f64),
    /// The data: (ω, B, A − A∞).
    pub data: Vec<(f64, f64, f64)>,
    /// The fit on a fine grid: (ω, B, A − A∞).
    pub fitted: Vec<(f64, f64, f64)>,
}

/// The plot's data.
#[derive(Clone, Debug, PartialEq)]
pub struct HydroPlot {
    /// Per free rotation.
    pub rotations: Vec<RotationCurves>,
}

/// The data and the fits of `hydro`, the fits at 400 frequencies over the data's band.
pub fn compute(hydro: &HullHydro) -> HydroPlot {
    let rotations = hydro
        .rotations
        .iter()
        .map(|r| {
            let data = (0..r.omega.len())
                .map(|k| (r.omega[k], r.damping[k], r.added_mass[k] - r.added_mass_inf))
                .collect();
            let (lo, hi) = (r.omega[0], r.omega[r.omega.len() - 1]);
            let fitted = (0..=400)
                .map(|k| {
                    let w = lo + (hi - lo) * k as f64 / 400.0;
                    let (b, a) = r.fitted_at(w);
                    (w, b, a)
                })
                .collect();
            RotationCurves {
                name: r.rotation.name(),
                fit: (r.fit.order(), r.fit.r2_damping, r.fit.r2_added_mass),
                data,
                fitted,
            }
        })
        .collect();
    HydroPlot { rotations }
}

/// Draws the plot into `path`: a row per rotation, B(ω) left, A(ω) − A∞ right.
pub fn render(path: &Path, plot: &HydroPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let rows = plot.rotations.len().max(1);
        let cells = body.split_evenly((rows, 2));
        for (r, c) in plot.rotations.iter().zip(cells.chunks(2)) {
            panel(&c[0], r, Quantity::Damping)?;
            panel(&c[1], r, Quantity::AddedMass)?;
        }
        Ok(())
    })
}

#[derive(Clone, Copy)]
enum Quantity {
    Damping,
    AddedMass,
}

fn panel(area: &Area<'_>, r: &RotationCurves, q: Quantity) -> DrawResult {
    let pick = |p: &(f64, f64, f64)| match q {
        Quantity::Damping => p.1,
        Quantity::AddedMass => p.2,
    };
    let values = r.data.iter().chain(&r.fitted).map(pick);
    let (order, r2b, r2a) = r.fit;
    let (caption, y_desc, r2) = match q {
        Quantity::Damping => (
            format!("{}: radiation damping B(ω)", r.name),
            "B (N m s/rad)",
            r2b,
        ),
        Quantity::AddedMass => (
            format!("{}: added inertia A(ω) − A∞", r.name),
            "A − A∞ (kg m²)",
            r2a,
        ),
    };
    let caption = format!("{caption}, fit of order {order}, R² = {r2:.5}");
    let x0 = r.data.first().map_or(0.0, |p| p.0);
    let x1 = r.data.last().map_or(1.0, |p| p.0);
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: &caption,
            x: x0..x1,
            y: STYLE.padded(values, true),
            x_desc: "frequency ω (rad/s)",
            y_desc,
        },
        &STYLE.label_areas(56, 110),
    )?;
    ch.draw_series(LineSeries::new(
        r.fitted.iter().map(|p| (p.0, pick(p))),
        draw::BLUE.stroke_width(2),
    ))?;
    draw::dots(
        &mut ch,
        r.data.iter().map(|p| (p.0, pick(p))),
        BLACK.to_rgba(),
        4,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_hull_plots_its_data_and_fits() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/iswec-like.toml");
        let spec = model_spec::Spec::from_path(&path).unwrap();
        let hydro = HullHydro::load(&spec, &path).unwrap();
        let plot = compute(&hydro);
        assert_eq!(plot.rotations.len(), 2);
        for r in &plot.rotations {
            assert_eq!(r.data.len(), 41);
            assert_eq!(r.fitted.len(), 401);
            // The fit's end points are the data's band.
            assert_eq!(r.fitted[0].0, r.data[0].0);
            assert_eq!(r.fitted[400].0, r.data[40].0);
        }
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("fit.png");
        render(&png, &plot, &Labels::default()).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
    }
}
