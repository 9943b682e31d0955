//! `gyro-sim basins`: the basins of attraction of one harmonic case over a grid of initial
//! states (docs/cli.md §13).
//!
//! The census of `attractors` from the centres of an `--nx` × `--ny` grid of cells over
//! `--eps0-range` × `--eps-dot0-range` instead of quasi-random states: each cell labelled
//! by the attractor its centre reaches. `--out` writes the grid as CSV
//! (`eps0,eps_dot0,attractor`, the attractor an index into the JSON's `attractors`),
//! `--plot` draws it coloured by attractor beside the attractors' phase portraits.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use gyro_engine::output::write_f64;
use gyro_engine::studies::{Census, census, grid_states};
use serde::Serialize;

use super::CliError;
use super::attractors::{CensusArgs, CensusCase, CensusJson, census_lines};
use super::budget;
use super::csv_out::{self, CsvOut};
use super::progress::CaseBar;
use super::study::{PlotFile, ReportArgs, check_plot, emit, emit_json, study_failed};
use gyro_plot::studies::attractors::Starts;
use gyro_plot::studies::{self, Labels};

/// The CSV header of `--out`.
pub const CSV_HEADER: &str = "eps0,eps_dot0,attractor";

/// The flags of `gyro-sim basins`.
#[derive(Debug, Args)]
pub struct BasinsArgs {
    #[command(flatten)]
    pub case: CensusArgs,

    /// Cells of the grid along ε0 (≥ 1).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 40,
        allow_hyphen_values = true
    )]
    pub nx: usize,

    /// Cells of the grid along ε̇0 (≥ 1).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 40,
        allow_hyphen_values = true
    )]
    pub ny: usize,

    /// Write the grid as CSV: eps0,eps_dot0,attractor (a cell's centre, rad and rad/s, and
    /// the index of its attractor in the JSON's attractors, 0 the largest basin), row by
    /// row from the lowest ε̇0. Written under a temporary name and renamed when complete
    /// (the JSON beside it as FILE.csv.json); a device, FIFO or /proc/self/fd path is
    /// written directly. `-` writes the CSV to stdout (not with --json).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,

    /// Write a PNG (1600×1000): the grid coloured by attractor, and each attractor's phase
    /// portrait; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

#[derive(Serialize)]
struct BasinsJson<'a> {
    #[serde(flatten)]
    case: CensusJson<'a>,
    nx: usize,
    ny: usize,
    attractors: &'a [gyro_engine::studies::Attractor],
    /// The attractor of each cell, as the CSV's rows.
    labels: &'a [usize],
    provenance: &'a gyro_engine::provenance::Provenance,
}

/// The most cells of a grid.
pub const MAX_CELLS: u64 = 1_000_000;

/// Runs the command.
pub fn main(args: &BasinsArgs) -> Result<(), CliError> {
    budget::count("--nx", args.nx as u64, 1, "cells")?;
    budget::count("--ny", args.ny as u64, 1, "cells")?;
    let cells = (args.nx * args.ny) as u64;
    if cells > MAX_CELLS {
        return Err(CliError::flag(
            "--nx with --ny",
            &format!("at most {MAX_CELLS} cells"),
            &format!("{} × {} = {cells}", args.nx, args.ny),
        ));
    }
    csv_out::check(args.out.as_deref(), args.report.json)?;
    check_plot(args.plot.as_deref(), &[("--out", args.out.as_deref())])?;
    let c = args.case.case()?;
    c.check_work("--nx with --ny", cells)?;
    let csv = CsvOut::claim(args.out.as_deref())?;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let states = grid_states(args.nx, args.ny, c.eps0_range, c.eps_dot0_range);
    let bar = CaseBar::new(args.report.quiet, cells, "basins");
    let result = census(
        &c.case.equations,
        c.case.jacobian.as_ref(),
        &c.case.excitation,
        c.c_pto,
        &states,
        &c.case.options,
        &bar,
    );
    bar.finish();
    let result = result.map_err(|e| study_failed("basins", e))?;
    if let Some(plot) = plot {
        let starts = Starts::Grid {
            nx: args.nx,
            ny: args.ny,
            labels: result.labels.clone(),
        };
        let data = c.plot_data(&result, starts)?;
        let labels = plot_labels(&c, args, &result);
        plot.write(args.report.notes(), |p| {
            studies::attractors::render(p, &data, &labels)
        })?;
    }
    let json = BasinsJson {
        case: CensusJson::of(&c),
        nx: args.nx,
        ny: args.ny,
        attractors: &result.attractors,
        labels: &result.labels,
        provenance: &c.case.provenance,
    };
    if let Some(csv) = csv {
        let sidecar = || serde_json::to_string(&json).unwrap_or_default();
        let rows = (args.report.notes(), states.len());
        csv.write(CSV_HEADER, |w| write_rows(w, &result), sidecar, rows)?;
    }
    if args.report.json {
        emit_json("basins", &json)
    } else if args.out.is_none() {
        let head = format!(
            "gyro-sim basins: {}; {} × {} cells, {}",
            c.describe(),
            args.nx,
            args.ny,
            c.ranges_text()
        );
        emit(&census_lines(head, &result).join("\n"))
    } else {
        Ok(())
    }
}

/// The CSV's rows: each cell's centre and attractor.
fn write_rows(w: &mut dyn Write, c: &Census) -> std::io::Result<()> {
    for (s, l) in c.initial_states.iter().zip(&c.labels) {
        write_f64(w, s[0])?;
        w.write_all(b",")?;
        write_f64(w, s[1])?;
        writeln!(w, ",{l}")?;
    }
    Ok(())
}

/// The plot's title and subtitle.
fn plot_labels(c: &CensusCase, args: &BasinsArgs, result: &Census) -> Labels {
    Labels {
        title: format!("gyro-sim basins: {}", c.describe()),
        subtitle: format!(
            "{} attractors over {} × {} initial states, {}; each cell the steady state from \
             its centre after {} forcing periods, classified over {}",
            result.attractors.len(),
            args.nx,
            args.ny,
            c.ranges_text(),
            c.case.options.transient_periods,
            c.case.options.window_periods
        ),
    }
}
