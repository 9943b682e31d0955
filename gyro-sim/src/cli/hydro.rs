//! `gyro-sim hydro`: a hull's BEM data as the runs use it (docs/cli.md §15): the
//! radiation fit of each free rotation, its natural periods with the gyros locked and its
//! response amplitude operator.

use std::path::PathBuf;

use clap::Args;
use gyro_engine::hull::report::HydroReport;

use super::CliError;
use super::args::SpecArgs;
use super::simulate::short;
use super::simulate_hull::{is_hull, load_hydro};
use super::study::{PlotFile, check_plot, emit, emit_json};

/// The flags of `gyro-sim hydro`.
#[derive(Debug, Args)]
pub struct HydroArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,

    /// Draw each free rotation's B(ω) and A(ω) − A∞, data against the fit, into a PNG
    /// (1600×1100); the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

/// Runs the command.
pub fn main(a: &HydroArgs) -> Result<(), CliError> {
    check_plot(a.plot.as_deref(), &[])?;
    let read = a.spec.read()?;
    if !is_hull(&read.spec) {
        return Err(CliError::Usage(format!(
            "--spec: expected a hull with BEM data ([platform.hull.hydro]), found {}, which has none",
            read.origin
        )));
    }
    let hydro = load_hydro(&read)?;
    let report = HydroReport::of(&read.spec, &hydro);
    if let Some(plot) = PlotFile::claim(a.plot.as_deref())? {
        let data = gyro_plot::studies::hydro::compute(&hydro);
        let labels = gyro_plot::studies::Labels {
            title: format!("gyro-sim hydro: {}", read.origin),
            subtitle: format!(
                "radiation memory of each free rotation: BEM data ({}, dots) against the fitted state space (line)",
                report.radiation_file
            ),
        };
        plot.write(!a.json, |p| {
            gyro_plot::studies::hydro::render(p, &data, &labels)
        })?;
    }
    if a.json {
        return emit_json("hydro", &report);
    }
    emit(&human(&read.origin, &report))
}

fn human(origin: &str, r: &HydroReport) -> String {
    let mut lines = vec![
        format!("gyro-sim hydro: {origin}"),
        format!(
            "  data        {} ({} frequencies {:.3}–{:.3} rad/s, {} headings {}–{}°)",
            r.radiation_file,
            r.omega[2],
            r.omega[0],
            r.omega[1],
            r.headings_deg.len(),
            r.headings_deg.first().copied().unwrap_or(0.0),
            r.headings_deg.last().copied().unwrap_or(0.0)
        ),
        format!("  radiation   {} states in all", r.states),
    ];
    for x in &r.rotations {
        lines.push(format!(
            "  {:<6} (DoF {}): I = {} kg m² (rigid, joints at 0), A∞ = {} kg m², C = {} N m/rad",
            x.rotation,
            x.dof,
            short(x.rigid_inertia),
            short(x.added_mass_inf),
            short(x.stiffness)
        ));
        let poles: Vec<String> = x
            .poles
            .iter()
            .map(|p| {
                if p[1] == 0.0 {
                    format!("{:.4}", p[0])
                } else {
                    format!("{:.4} ± {:.4}i", p[0], p[1])
                }
            })
            .collect();
        lines.push(format!(
            "    fit       order {}, R² {:.5} on B(ω), {:.5} on A(ω) − A∞; poles {}",
            x.fit_order,
            x.r2_damping,
            x.r2_added_mass,
            poles.join(", ")
        ));
        lines.push(format!(
            "    periods   natural (C = ω²(I + A(ω))) {} s; free decay of the linear model {} s, ζ = {} (gyros locked)",
            x.natural_period_s.map_or("–".into(), |t| format!("{t:.3}")),
            x.decay_period_s.map_or("–".into(), |t| format!("{t:.3}")),
            x.decay_damping_ratio.map_or("–".into(), |z| format!("{z:.3}"))
        ));
        let rao: Vec<String> = x
            .rao
            .iter()
            .map(|[t, v]| format!("{t:.2} s {v:.3}"))
            .collect();
        lines.push(format!(
            "    RAO       at {}° (deg/m): {}",
            x.rao_heading_deg,
            rao.join(", ")
        ));
    }
    lines.join("\n")
}
