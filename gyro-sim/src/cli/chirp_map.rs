//! `gyro-sim chirp-map`: responses to slow pitch chirps for a list of amplitudes (the
//! paper's Figs. 8–11).
//!
//! Each amplitude and direction is one run of `--duration` s from rest, the period swept
//! over `--period-range`; along it, per window of `--window-cycles` forcing cycles (between
//! pitch maxima), the largest ε̇_a, the mean ε̄, the branch counts of ε̇_m and ε̇_a and
//! rotation, against the instantaneous frequency at the window's centre. The runs are
//! independent and run in parallel; the output is in input order (amplitude-major, up
//! before down) whatever the number of threads. `--plot` draws every chirp's windows
//! against the instantaneous frequency (`gyro_plot::studies::chirp_map`).

use std::path::PathBuf;

use clap::Args;
use gyro_engine::excitation::{Chirp, Direction, Sweep};
use gyro_engine::studies::{ChirpMapOptions, ChirpResponse, SeriesPoint, chirp_map};
use serde::Serialize;

use super::CliError;
use super::args::{
    Num, Pair, SpecArgs, TreeArgs, damping, num, pair, period_range, positive, sweeps,
};
use super::budget;
use super::progress::CaseBar;
use super::study::{
    List, PlotFile, ReportArgs, ToleranceArgs, check_plot, emit, emit_json, list, sig,
    study_failed, to_json,
};
use super::study_model::{StudyLoaded, load_study};
use gyro_engine::studies::Progress;
use gyro_plot::studies::{self, Labels};

/// `--direction` choices.
/// `--direction`: up, down or both (up first).
fn direction_lists() -> impl clap::builder::TypedValueParser<Value = Directions> {
    let mut values: Vec<(&'static str, &'static str)> = Direction::ALL
        .iter()
        .map(|d| (d.name(), d.about()))
        .collect();
    values.push(("both", "Both, up first"));
    super::args::choices(values)
}

/// The chirps of one `chirp-map`, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Directions(Vec<Direction>);

impl std::str::FromStr for Directions {
    type Err = gyro_engine::excitation::ExcitationError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "both" => Ok(Directions(Direction::ALL.to_vec())),
            one => Ok(Directions(vec![one.parse()?])),
        }
    }
}

/// The flags of `gyro-sim chirp-map`.
#[derive(Debug, Args)]
pub struct ChirpMapArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub tree: TreeArgs,

    /// Pitch amplitudes θ_a, degrees, 0 < A ≤ 90: a comma list (`4,8,12`) or ranges
    /// A:B:STEP (`4:16:1`), or both (`4,6:10:2`).
    #[arg(long, value_name = "LIST", default_value = "4:16:1", value_parser = list, allow_hyphen_values = true)]
    pub amplitudes_deg: List,

    /// Which chirps: frequency upward (period B → A), downward (A → B), or both.
    #[arg(long, value_parser = direction_lists(), default_value = "both")]
    pub direction: Directions,

    /// The periods swept, A:B, s, with 0 < A < B.
    #[arg(long, value_name = "A:B", default_value = "3:15", value_parser = pair, allow_hyphen_values = true)]
    pub period_range: Pair,

    /// Which quantity the chirp makes linear in time.
    #[arg(long, value_parser = sweeps(), default_value = "frequency")]
    pub sweep: Sweep,

    /// Length of each chirp, s (the paper: 30,000).
    #[arg(long, value_name = "S", default_value = "30000", value_parser = num, allow_hyphen_values = true)]
    pub duration: Num,

    /// Forcing cycles per analysis window (48 admits branch counts up to 16).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 48,
        allow_hyphen_values = true
    )]
    pub window_cycles: usize,

    /// Constant PTO damping, N m s/rad, ≥ 0 (the paper's free response: 0).
    #[arg(long, value_name = "C", default_value = "0", value_parser = num, allow_hyphen_values = true)]
    pub c_pto: Num,

    /// Also print, per chirp, the raw series ε̇_a, ε̄ and ε̇_m against the instantaneous
    /// frequency (with --json; large: one point per extreme or forcing cycle).
    #[arg(long, requires = "json")]
    pub series: bool,

    #[command(flatten)]
    pub tolerances: ToleranceArgs,

    /// Write a PNG (1600×1350): per chirp the largest dε/dt_a and the mean ε̄ of each
    /// window against the instantaneous frequency, and a strip of the windows'
    /// classification; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// One chirp in the JSON output.
#[derive(Serialize)]
pub struct ResponseJson<'a> {
    #[serde(flatten)]
    response: &'a ChirpResponse,
    #[serde(skip_serializing_if = "Option::is_none")]
    series: Option<SeriesJson<'a>>,
}

#[derive(Serialize)]
struct SeriesJson<'a> {
    /// ε̇_a against frequency.
    amplitude: &'a [SeriesPoint],
    /// ε̄ against frequency.
    mean: &'a [SeriesPoint],
    /// ε̇_m against frequency.
    strobe: &'a [SeriesPoint],
}

/// `gyro-sim chirp-map --json` (docs/cli.md §6), over responses of any serialized form.
#[derive(Serialize)]
pub struct ChirpMapJson<'a, P> {
    model: &'static str,
    spec: &'a str,
    /// The chosen coordinate of a spec of several (docs/cli.md §2.2).
    #[serde(skip_serializing_if = "Option::is_none")]
    coordinate: Option<&'a str>,
    period_range_s: [f64; 2],
    sweep: String,
    duration_s: f64,
    window_cycles: usize,
    c_pto: f64,
    responses: &'a [P],
    provenance: gyro_engine::provenance::Provenance,
}

/// A chirp map's flags checked and its model loaded: what the command, the Python
/// package and the case lists share.
pub struct Prepared {
    /// The pitch amplitudes, degrees, in input order.
    pub amplitudes: Vec<f64>,
    /// The chirps' directions, in order.
    pub directions: Vec<Direction>,
    /// The chirps and their analysis.
    pub opts: ChirpMapOptions,
    /// The model.
    pub loaded: StudyLoaded,
}

/// Checks every flag and the work, loads the model (exit 2 on any failure, before
/// anything runs).
pub fn prepare(args: &ChirpMapArgs) -> Result<Prepared, CliError> {
    let amplitudes = args.amplitudes_deg.checked(
        "--amplitudes-deg",
        "pitch amplitudes in degrees with 0 < A ≤ 90",
        |a| a.is_finite() && a > 0.0 && a <= super::args::MAX_AMPLITUDE_DEG,
    )?;
    let range = period_range("--period-range", &args.period_range)?;
    let duration = positive("--duration", &args.duration, "a positive number of seconds")?;
    let max_steps = gyro_engine::integrate::Options::default().max_steps;
    budget::run_span("--duration", duration, range.0, max_steps)?;
    // A window longer than the chirp has cycles would never close: no windows at all.
    let chirp = Chirp::new([0.0, 0.0, 0.0], range, duration, Direction::Up, args.sweep)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let most = (chirp.cycles(duration).floor() as u64).min(budget::MAX_COUNT);
    if !(1..=most).contains(&(args.window_cycles as u64)) {
        return Err(CliError::flag(
            "--window-cycles",
            &format!(
                "from 1 to {most} forcing cycles (the cycles of one chirp of {} s)",
                gyro_engine::text::compact(duration)
            ),
            &args.window_cycles.to_string(),
        ));
    }
    let c_pto = damping("--c-pto", &args.c_pto)?;
    let (rtol, atol) = args.tolerances.values()?;
    let sweep = args.sweep;
    check_plot(args.plot.as_deref(), &[])?;
    let loaded = load_study(&args.spec, &args.tree, false, "chirp-map")?;
    loaded.require_prescribed_pitch("chirp-map")?;
    let opts = ChirpMapOptions {
        duration,
        period_range: range,
        sweep,
        window_cycles: args.window_cycles,
        c_pto,
        rtol,
        atol,
        keep_series: args.series,
    };
    let directions = args.direction.0.clone();
    let cases = (amplitudes.len() * directions.len()) as u64;
    budget::study("--amplitudes-deg with --duration", cases, duration, range.0)?;
    Ok(Prepared {
        amplitudes,
        directions,
        opts,
        loaded,
    })
}

impl Prepared {
    /// The cases `(amplitude, direction)`, amplitude-major, up before down.
    pub fn cases(&self) -> Vec<(f64, Direction)> {
        self.amplitudes
            .iter()
            .flat_map(|&a| self.directions.iter().map(move |&d| (a, d)))
            .collect()
    }

    /// Runs every chirp in parallel (input order kept), ticking `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Vec<ChirpResponse>, CliError> {
        chirp_map(
            &self.loaded.model,
            &self.amplitudes,
            &self.directions,
            &self.opts,
            progress,
        )
        .map_err(|e| study_failed("chirp-map", e))
    }

    /// One chirp as the JSON output shows it (with its series under `--series`).
    pub fn response<'a>(&self, r: &'a ChirpResponse) -> ResponseJson<'a> {
        ResponseJson {
            response: r,
            series: self.opts.keep_series.then_some(SeriesJson {
                amplitude: &r.amplitude,
                mean: &r.mean,
                strobe: &r.strobe,
            }),
        }
    }

    /// The JSON output over `responses`, in the order of [`cases`](Self::cases).
    pub fn json<'a, P>(&'a self, responses: &'a [P]) -> ChirpMapJson<'a, P> {
        let o = &self.opts;
        ChirpMapJson {
            model: self.loaded.model.name(),
            spec: &self.loaded.origin,
            coordinate: self.loaded.coordinate.as_deref(),
            provenance: self.loaded.provenance(),
            period_range_s: [o.period_range.0, o.period_range.1],
            sweep: o.sweep.to_string(),
            duration_s: o.duration,
            window_cycles: o.window_cycles,
            c_pto: o.c_pto,
            responses,
        }
    }
}

/// What `gyro-sim chirp-map --json` prints for `args`, without writing anything.
pub fn json(args: &ChirpMapArgs, progress: &dyn Progress) -> Result<String, CliError> {
    let prepared = prepare(args)?;
    let responses = prepared.run(progress)?;
    let shown: Vec<ResponseJson<'_>> = responses.iter().map(|r| prepared.response(r)).collect();
    to_json("chirp-map", &prepared.json(&shown))
}

/// Runs the command.
pub fn main(args: &ChirpMapArgs) -> Result<(), CliError> {
    let prepared = prepare(args)?;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let cases = prepared.cases().len() as u64;
    let bar = CaseBar::new(args.report.quiet, cases, "chirp-map");
    let responses = prepared.run(&bar);
    bar.finish();
    let responses = responses?;
    let opts = &prepared.opts;
    let model = prepared.loaded.model.name();
    if let Some(plot) = plot {
        write_plot(plot, args, model, opts, &responses)?;
    }

    if args.report.json {
        let shown: Vec<ResponseJson<'_>> = responses.iter().map(|r| prepared.response(r)).collect();
        return emit_json("chirp-map", &prepared.json(&shown));
    }

    let (range, sweep, c_pto) = (opts.period_range, opts.sweep, opts.c_pto);
    let mut lines = vec![format!(
        "gyro-sim chirp-map: {model} model, periods {}–{} s ({sweep} linear), {} s per chirp, \
         windows of {} cycles, c_PTO = {c_pto} N m s/rad",
        range.0,
        range.1,
        sig(opts.duration, 6),
        args.window_cycles
    )];
    for r in &responses {
        lines.push(format!("  {}", summary_line(r)));
    }
    lines.push("(--json for every window)".to_owned());
    emit(&lines.join("\n"))
}

/// Draws `--plot` from the chirps' responses.
fn write_plot(
    plot: PlotFile,
    args: &ChirpMapArgs,
    model: &str,
    opts: &ChirpMapOptions,
    responses: &[ChirpResponse],
) -> Result<(), CliError> {
    let data = studies::chirp_map::compute(responses, opts.period_range);
    let labels = plot_labels(args, model, opts);
    plot.write(args.report.notes(), |p| {
        studies::chirp_map::render(p, &data, &labels)
    })
}

/// The plot's title (the chirps) and subtitle (their settings).
fn plot_labels(args: &ChirpMapArgs, model: &str, o: &ChirpMapOptions) -> Labels {
    let directions: Vec<String> = args.direction.0.iter().map(|d| d.to_string()).collect();
    Labels {
        title: format!(
            "gyro-sim chirp-map: {model} model, pitch chirps {} over periods {}–{} s",
            directions.join(" and "),
            sig(o.period_range.0, 6),
            sig(o.period_range.1, 6)
        ),
        subtitle: format!(
            "θ_a = {}°; {} s per chirp from rest, {} linear in time; windows of {} forcing \
             cycles; c_PTO = {} N m s/rad",
            args.amplitudes_deg.text,
            sig(o.duration, 6),
            o.sweep,
            o.window_cycles,
            sig(o.c_pto, 6)
        ),
    }
}

/// `8° up: 62 windows 0.067–0.33 Hz; chaotic 12 (0.19–0.25 Hz); rotation 0; …`.
fn summary_line(r: &ChirpResponse) -> String {
    let w = &r.windows;
    let band = |sel: &dyn Fn(&gyro_engine::studies::ChirpWindow) -> bool| {
        let f: Vec<f64> = w
            .iter()
            .filter(|x| sel(x))
            .map(|x| x.frequency_hz)
            .collect();
        match (
            f.iter().copied().reduce(f64::min),
            f.iter().copied().reduce(f64::max),
        ) {
            (Some(lo), Some(hi)) => format!("{} ({}–{} Hz)", f.len(), sig(lo, 3), sig(hi, 3)),
            _ => "0".to_owned(),
        }
    };
    let peak = w
        .iter()
        .filter_map(|x| x.eps_dot_amplitude_max.map(|a| (a, x.frequency_hz)))
        .fold(None::<(f64, f64)>, |b, p| match b {
            Some(b) if b.0 >= p.0 => Some(b),
            _ => Some(p),
        });
    let peak = match peak {
        Some((a, f)) => format!("largest ε̇_a {} rad/s at {} Hz", sig(a, 3), sig(f, 3)),
        None => "no extremes".to_owned(),
    };
    let single = band(&|x| x.branches == Some(1));
    format!(
        "{}° {}: {} windows; chaotic {}; period 1 {}; rotation {}; {peak}",
        r.amplitude_deg,
        r.direction,
        w.len(),
        band(&|x| x.chaotic),
        single,
        band(&|x| x.rotation),
    )
}
