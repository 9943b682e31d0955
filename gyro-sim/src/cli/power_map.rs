//! `gyro-sim power-map`: the best mean power and the optimal c_PTO over a grid of
//! periods × pitch amplitudes (the paper's Fig. 14), or for a hull with BEM data periods ×
//! regular wave heights (`--waves regular --wave-heights LIST --heading DEG`; docs/cli.md
//! §7): one model per height, each case's period its clock (`study_model`).
//!
//! Every case is one run of `--ramp-periods` forcing periods from rest with c_PTO rising
//! linearly from 0 to `--c-max`; its best mean power is the largest 24-period moving mean
//! among the windows centred after the first 24 periods, and the optimal c_PTO the damping there. The cases run in
//! parallel; the output is period-major in input order whatever the number of threads.
//! `--out` writes the grid as CSV (`period_s,amplitude_deg,best_mean_power_w,optimal_c_pto`,
//! a hull's with `wave_height_m` for `amplitude_deg`)
//! through a temporary file renamed on success (special files directly, `-` to stdout:
//! see `gyro_engine::output`). `--plot` draws the two maps as Fig. 14 does
//! (`gyro_plot::studies::power_map`).

use std::io::{BufWriter, Write};
use std::path::PathBuf;

use clap::Args;
use gyro_engine::output::{TempFile, WriteMode, write_f64, write_sidecar};
use gyro_engine::simulate::StudyModel;
use gyro_engine::studies::{PowerMapOptions, PowerPoint, hull_power_map, power_map};
use serde::Serialize;

use super::CliError;
use super::args::{MAX_AMPLITUDE_DEG, Num, SpecArgs, TreeArgs, WaveArgs, num, positive};
use super::budget;
use super::progress::CaseBar;
use super::simulate_hull::is_hull;
use super::study::{
    List, PlotFile, ReportArgs, ToleranceArgs, check_output_path, check_plot,
    check_stdout_conflict, emit, emit_json, is_stdout, list, power, sig, study_failed, to_json,
};
use super::study_model::{StudyLoaded, load_hull_heights, load_study};
use super::sweep_pto::MIN_RAMP_PERIODS;
use gyro_engine::studies::Progress;
use gyro_plot::studies::{self, Labels};

/// The CSV header of `--out`.
pub const CSV_HEADER: &str = "period_s,amplitude_deg,best_mean_power_w,optimal_c_pto";

/// The CSV header of `--out` for a hull with BEM data.
pub const HULL_CSV_HEADER: &str = "period_s,wave_height_m,best_mean_power_w,optimal_c_pto";

/// A hull's wave heights without `--wave-heights`, m.
pub const DEFAULT_WAVE_HEIGHTS: &str = "0.5:3:0.5";

/// The flags of `gyro-sim power-map`.
#[derive(Debug, Args)]
pub struct PowerMapArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub tree: TreeArgs,

    /// Wave periods T, s, > 0: a comma list or ranges A:B:STEP [default: 3:15:0.5, 25
    /// periods].
    #[arg(long, value_name = "LIST", default_value = "3:15:0.5", value_parser = list, allow_hyphen_values = true)]
    pub periods: List,

    /// Pitch amplitudes θ_a, degrees, 0 < A ≤ 90: a comma list or ranges A:B:STEP (not on
    /// a hull with BEM data: it takes --wave-heights).
    #[arg(long, value_name = "LIST", default_value = "4:16:1", value_parser = list, allow_hyphen_values = true)]
    pub amplitudes_deg: List,

    /// A hull with BEM data: the sea, `regular` (`jonswap` is refused: each case is one
    /// harmonic case) [default: regular].
    #[arg(long, value_name = "KIND", value_parser = ["regular", "jonswap"])]
    pub waves: Option<String>,

    /// A hull with BEM data: regular wave heights H, crest to trough, m, each > 0: a comma
    /// list or ranges A:B:STEP [default: 0.5:3:0.5]; instead of --amplitudes-deg.
    #[arg(long, value_name = "LIST", value_parser = list, allow_hyphen_values = true)]
    pub wave_heights: Option<List>,

    /// A hull with BEM data: the waves' heading β, degrees (as simulate's) [default: 0].
    #[arg(long, value_name = "DEG", value_parser = num, allow_hyphen_values = true)]
    pub heading: Option<Num>,

    /// The end of each c_PTO ramp (from 0), N m s/rad, > 0.
    #[arg(long, value_name = "C", default_value = "20000", value_parser = num, allow_hyphen_values = true)]
    pub c_max: Num,

    /// Length of each ramp in forcing periods (≥ 48).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 2000,
        allow_hyphen_values = true
    )]
    pub ramp_periods: usize,

    #[command(flatten)]
    pub tolerances: ToleranceArgs,

    /// Write the grid as CSV: period_s,amplitude_deg,best_mean_power_w,optimal_c_pto (a
    /// hull's: period_s,wave_height_m,best_mean_power_w,optimal_c_pto).
    /// Written under a temporary name and renamed when complete; a device, FIFO or
    /// /proc/self/fd path is written directly, a symlink through to its target. `-` writes
    /// the CSV to stdout (not with --json: a usage error, stdout carries one thing).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,

    /// Write a PNG (1600×1200): heat maps over period × amplitude (a hull's: × wave
    /// height) of the best mean power
    /// (kW) and of the optimal c_PTO, as the paper's Fig. 14; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// `gyro-sim power-map --json` (docs/cli.md §7), over points of any serialized form (the
/// engine's, or result lines' spliced verbatim by `merge`).
#[derive(Serialize)]
pub struct PowerMapJson<'a, P> {
    model: &'static str,
    spec: &'a str,
    /// The chosen coordinate of a spec of several (docs/cli.md §2.2).
    #[serde(skip_serializing_if = "Option::is_none")]
    coordinate: Option<&'a str>,
    c_max: f64,
    ramp_periods: usize,
    periods_s: &'a [f64],
    /// Prescribed motion's second axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    amplitudes_deg: Option<&'a [f64]>,
    /// A hull's second axis, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    wave_heights_m: Option<&'a [f64]>,
    /// A hull's wave heading β, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    heading_deg: Option<f64>,
    points: &'a [P],
    provenance: gyro_engine::provenance::Provenance,
}

/// A power map's flags checked and its model loaded: what the command, the Python
/// package and the case lists (`gyro-sim cases power-map`) share.
pub struct Prepared {
    /// The periods, s, in input order.
    pub periods: Vec<f64>,
    /// The second axis in input order: the pitch amplitudes, degrees, or a hull's wave
    /// heights, m.
    pub amplitudes: Vec<f64>,
    /// The ramps.
    pub opts: PowerMapOptions,
    /// The model: prescribed motion's, or the hull in waves of the first height.
    pub loaded: StudyLoaded,
    /// A hull's models in waves of the other heights (`amplitudes[1..]`); none for
    /// prescribed motion.
    pub other_heights: Vec<StudyModel>,
}

/// The first of `--waves`, `--wave-heights` and `--heading` given, if any.
fn wave_flag_given(args: &PowerMapArgs) -> Option<&'static str> {
    [
        ("--waves", args.waves.is_some()),
        ("--wave-heights", args.wave_heights.is_some()),
        ("--heading", args.heading.is_some()),
    ]
    .into_iter()
    .find_map(|(flag, given)| given.then_some(flag))
}

/// The second axis, checked against the spec's kind: a hull's wave heights (the pitch
/// amplitudes refused), or the pitch amplitudes (the wave flags refused).
fn second_axis(args: &PowerMapArgs, hull: bool, origin: &str) -> Result<Vec<f64>, CliError> {
    if hull {
        if super::explicit("amplitudes_deg") {
            return Err(CliError::Usage(format!(
                "--amplitudes-deg: expected --wave-heights for {origin}, a hull with BEM data (its pitch is free: the waves drive it), found --amplitudes-deg"
            )));
        }
        let default;
        let heights = match &args.wave_heights {
            Some(h) => h,
            None => {
                default = list(DEFAULT_WAVE_HEIGHTS).map_err(CliError::Usage)?;
                &default
            }
        };
        return heights.checked("--wave-heights", "wave heights in m, each > 0", |h| {
            h.is_finite() && h > 0.0
        });
    }
    if let Some(flag) = wave_flag_given(args) {
        return Err(CliError::Usage(format!(
            "{flag}: expected a hull with BEM data ([platform.hull.hydro]), found {origin}, whose platform motion is prescribed (power-map sweeps its --amplitudes-deg)"
        )));
    }
    args.amplitudes_deg.checked(
        "--amplitudes-deg",
        "pitch amplitudes in degrees with 0 < A ≤ 90",
        |a| a.is_finite() && a > 0.0 && a <= MAX_AMPLITUDE_DEG,
    )
}

/// Checks every flag and the work, checks the output paths, loads the model (exit 2 on
/// any failure, before anything runs).
pub fn prepare(args: &PowerMapArgs) -> Result<Prepared, CliError> {
    let periods =
        args.periods
            .checked("--periods", "periods in seconds from 0.01 to 86400", |t| {
                let (lo, hi) = budget::PERIOD_RANGE;
                t.is_finite() && (lo..=hi).contains(&t)
            })?;
    // The spec is read once: the second axis depends on its kind.
    let read = args.spec.read()?;
    let hull = is_hull(&read.spec);
    let amplitudes = second_axis(args, hull, &read.origin)?;
    let spec = SpecArgs {
        spec: args.spec.spec.clone(),
        model: args.spec.model,
        preloaded: Some(read),
    };
    let c_max = positive("--c-max", &args.c_max, "a positive damping (N m s/rad)")?;
    budget::count(
        "--ramp-periods",
        args.ramp_periods as u64,
        MIN_RAMP_PERIODS as u64,
        "forcing periods (24 of transient, then 24-period moving means)",
    )?;
    let (rtol, atol) = args.tolerances.values()?;
    let cases = (periods.len() * amplitudes.len()) as u64;
    let longest = periods.iter().fold(0.0f64, |m, &t| m.max(t));
    let shortest = periods.iter().fold(f64::INFINITY, |m, &t| m.min(t));
    // Every case runs `ramp_periods` of its own period: the longest run, at the shortest
    // period's steps, bounds the work.
    let ramp_s = args.ramp_periods as f64 * longest;
    budget::study("--ramp-periods with --periods", cases, ramp_s, shortest)?;
    check_stdout_conflict(args.out.as_deref(), args.report.json)?;
    if let Some(p) = &args.out
        && !is_stdout(p)
    {
        check_output_path("--out", p)?;
    }
    check_plot(args.plot.as_deref(), &[("--out", args.out.as_deref())])?;
    let (loaded, other_heights) = if hull {
        let waves = WaveArgs {
            waves: args.waves.clone(),
            heading: args.heading.clone(),
            ..WaveArgs::default()
        };
        let periods = ("--periods", periods.as_slice());
        let mut hulls =
            load_hull_heights(&spec, &args.tree, "power-map", &waves, &amplitudes, periods)?
                .into_iter();
        let first = hulls.next().expect("at least one wave height");
        (first, hulls.map(|l| l.model).collect())
    } else {
        let loaded = load_study(&spec, &args.tree, true, "power-map")?;
        loaded.require_prescribed_pitch("power-map")?;
        (loaded, Vec::new())
    };
    Ok(Prepared {
        other_heights,
        periods,
        amplitudes,
        opts: PowerMapOptions {
            c_max,
            ramp_periods: args.ramp_periods,
            rtol,
            atol,
        },
        loaded,
    })
}

impl Prepared {
    /// Whether the model is a hull with BEM data (the second axis its wave heights).
    pub fn is_hull(&self) -> bool {
        self.loaded.sea.is_some()
    }

    /// The cases `(period, amplitude)` (a hull's: `(period, wave height)`), period-major
    /// in input order.
    pub fn cases(&self) -> Vec<(f64, f64)> {
        self.periods
            .iter()
            .flat_map(|&t| self.amplitudes.iter().map(move |&a| (t, a)))
            .collect()
    }

    /// Runs every case in parallel (input order kept), ticking `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Vec<PowerPoint>, CliError> {
        let points = if self.is_hull() {
            let hulls: Vec<&StudyModel> = std::iter::once(&self.loaded.model)
                .chain(&self.other_heights)
                .collect();
            hull_power_map(
                &hulls,
                &self.amplitudes,
                &self.periods,
                &self.opts,
                progress,
            )
        } else {
            power_map(
                &self.loaded.model,
                &self.periods,
                &self.amplitudes,
                &self.opts,
                progress,
            )
        };
        points.map_err(|e| study_failed("power-map", e))
    }

    /// The second axis's words: its symbol and its unit after a value (`θ_a`, `°`).
    fn axis_words(&self) -> (&'static str, &'static str) {
        if self.is_hull() {
            ("H", " m")
        } else {
            ("θ_a", "°")
        }
    }

    /// The JSON output over `points`, in the order of [`cases`](Self::cases).
    pub fn json<'a, P>(&'a self, points: &'a [P]) -> PowerMapJson<'a, P> {
        PowerMapJson {
            model: self.loaded.model.name(),
            spec: &self.loaded.origin,
            coordinate: self.loaded.coordinate.as_deref(),
            provenance: self.loaded.provenance(),
            c_max: self.opts.c_max,
            ramp_periods: self.opts.ramp_periods,
            periods_s: &self.periods,
            amplitudes_deg: (!self.is_hull()).then_some(self.amplitudes.as_slice()),
            wave_heights_m: self.is_hull().then_some(self.amplitudes.as_slice()),
            heading_deg: self.loaded.sea.as_ref().map(|w| w.heading_deg),
            points,
        }
    }

    /// The human output (without `--json` or `--out`): two tables and the largest case.
    pub fn tables(&self, points: &[PowerPoint]) -> String {
        tables(self, points)
    }
}

/// What `gyro-sim power-map --json` prints for `args`, without writing anything (the
/// Python package: `--out` and `--plot` are not given).
pub fn json(args: &PowerMapArgs, progress: &dyn Progress) -> Result<String, CliError> {
    let prepared = prepare(args)?;
    let points = prepared.run(progress)?;
    to_json("power-map", &prepared.json(&points))
}

/// Runs the command.
pub fn main(args: &PowerMapArgs) -> Result<(), CliError> {
    let prepared = prepare(args)?;
    // Claim the output's temporary file before the long run, so that an unwritable
    // directory is reported now.
    let temp =
        match &args.out {
            Some(p) if is_stdout(p) => Some(TempFile::stdout()),
            Some(p) => Some(TempFile::new(p, "").map_err(|e| {
                CliError::Usage(format!("--out: cannot write {}: {e}", p.display()))
            })?),
            None => None,
        };
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let cases = prepared.cases().len() as u64;
    let bar = CaseBar::new(args.report.quiet, cases, "power-map");
    let points = prepared.run(&bar);
    bar.finish();
    let points = points?;
    let opts = &prepared.opts;
    if let Some(plot) = plot {
        let labels = plot_labels(&prepared, opts, &points);
        let data = studies::power_map::compute(&points);
        let note = args.report.notes();
        plot.write(note, |p| studies::power_map::render(p, &data, &labels))?;
    }

    let json = prepared.json(&points);
    if let Some(temp) = temp {
        let p = temp.final_path().to_path_buf();
        let failed = |e: std::io::Error| {
            CliError::Run(format!("--out: writing {} failed: {e}", p.display()))
        };
        let mode = temp.mode();
        let header = if prepared.is_hull() {
            HULL_CSV_HEADER
        } else {
            CSV_HEADER
        };
        match write_csv(&temp, header, &points) {
            // `--out - | head`: not an error.
            Err(e) if mode == WriteMode::Stdout && e.kind() == std::io::ErrorKind::BrokenPipe => {
                return Ok(());
            }
            r => r.map_err(failed)?,
        }
        temp.commit().map_err(failed)?;
        if mode == WriteMode::Rename {
            let text = serde_json::to_string(&json).map_err(std::io::Error::from);
            text.and_then(|t| write_sidecar(&p, &t)).map_err(failed)?;
        }
        if args.report.notes() {
            let to = if mode == WriteMode::Stdout {
                "to stdout".to_owned()
            } else {
                p.display().to_string()
            };
            eprintln!("wrote CSV {to} ({} rows)", points.len());
        }
    }
    if args.report.json {
        emit_json("power-map", &json)
    } else if args.out.is_none() {
        emit(&prepared.tables(&points))
    } else {
        Ok(())
    }
}

/// The plot's title and subtitle (the ramps, and the largest case).
fn plot_labels(prepared: &Prepared, opts: &PowerMapOptions, points: &[PowerPoint]) -> Labels {
    let model = prepared.loaded.model.name();
    let (symbol, unit) = prepared.axis_words();
    let best = points
        .iter()
        .max_by(|a, b| a.best_mean_power_w.total_cmp(&b.best_mean_power_w))
        .map_or(String::new(), |b| {
            format!(
                "; largest {} at T = {} s, {symbol} = {}{unit}",
                power(b.best_mean_power_w),
                sig(b.period_s, 6),
                sig(second(b), 6)
            )
        });
    Labels {
        title: format!(
            "gyro-sim power-map: {model} model{}, best mean power and its optimal c_PTO per case",
            sea_words(prepared)
        ),
        subtitle: format!(
            "One run per cell with c_PTO rising linearly 0 → {} N m s/rad over {} forcing \
             periods; the largest 24-period moving mean of P = c_PTO (dε/dt)² and the c_PTO \
             where it occurs{best}",
            sig(opts.c_max, 6),
            opts.ramp_periods
        ),
    }
}

/// A point's value on the second axis: its pitch amplitude, or a hull's wave height.
fn second(p: &PowerPoint) -> f64 {
    p.wave_height_m.unwrap_or(p.amplitude_deg)
}

/// `, hull in regular waves, heading 0°` for a hull; nothing for prescribed motion.
fn sea_words(prepared: &Prepared) -> String {
    prepared.loaded.sea.as_ref().map_or(String::new(), |w| {
        format!(
            ", hull in regular waves, heading {}°",
            sig(w.heading_deg, 6)
        )
    })
}

/// The CSV under `header` into the temporary file, flushed and synced.
fn write_csv(temp: &TempFile, header: &str, points: &[PowerPoint]) -> std::io::Result<()> {
    let file = temp.create()?;
    let mut w = BufWriter::new(file);
    writeln!(w, "{header}")?;
    for p in points {
        for (i, v) in [p.period_s, second(p), p.best_mean_power_w, p.optimal_c_pto]
            .into_iter()
            .enumerate()
        {
            if i > 0 {
                w.write_all(b",")?;
            }
            write_f64(&mut w, v)?;
        }
        w.write_all(b"\n")?;
    }
    let file = w.into_inner().map_err(|e| e.into_error())?;
    temp.sync(&file)
}

/// Two tables, periods down and amplitudes (a hull's wave heights) across: the best mean
/// power (kW) and the optimal c_PTO (N m s/rad).
fn tables(prepared: &Prepared, points: &[PowerPoint]) -> String {
    let (periods, amplitudes, opts) = (&prepared.periods, &prepared.amplitudes, &prepared.opts);
    let (symbol, unit) = prepared.axis_words();
    let mut lines = vec![format!(
        "gyro-sim power-map: {} model{}, c_PTO ramps 0 → {} N m s/rad over {} forcing periods",
        prepared.loaded.model.name(),
        sea_words(prepared),
        opts.c_max,
        opts.ramp_periods
    )];
    let header = || {
        let mut h = format!("{:>8}", "T (s)");
        for a in amplitudes.iter() {
            h.push_str(&format!(" {:>8}", format!("{a}{unit}")));
        }
        h
    };
    let mut table = |title: &str, cell: &dyn Fn(&PowerPoint) -> String| {
        lines.push(title.to_owned());
        lines.push(header());
        for (i, t) in periods.iter().enumerate() {
            let mut row = format!("{:>8}", sig(*t, 4));
            for p in &points[i * amplitudes.len()..(i + 1) * amplitudes.len()] {
                row.push_str(&format!(" {:>8}", cell(p)));
            }
            lines.push(row);
        }
    };
    table("best mean power (kW)", &|p| {
        sig(p.best_mean_power_w / 1e3, 3)
    });
    table("optimal c_PTO (N m s/rad)", &|p| sig(p.optimal_c_pto, 3));
    if let Some(best) = points
        .iter()
        .max_by(|a, b| a.best_mean_power_w.total_cmp(&b.best_mean_power_w))
    {
        lines.push(format!(
            "largest: {} at T = {} s, {symbol} = {}{unit}, c_PTO = {} N m s/rad",
            power(best.best_mean_power_w),
            best.period_s,
            second(best),
            sig(best.optimal_c_pto, 4)
        ));
    }
    lines.join("\n")
}
