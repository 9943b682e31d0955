//! `gyro-sim continuation`: periodic orbits of one harmonic case followed in c_PTO, the
//! forcing period or the pitch amplitude, with their Floquet multipliers and bifurcations
//! (docs/cli.md §14).
//!
//! The starting orbit is the steady state of a simulation at `--from` (from rest,
//! `--from-state`, or the largest periodic basin of an `attractors` census at `--from`),
//! its period K forcing periods (its branch count, or `--subharmonic`), converged by
//! shooting; the branch is then continued to `--to` by pseudo-arclength steps
//! (`gyro_engine::studies::continuation`), its folds, period doublings, branch points and
//! Neimark–Sacker points located, and the period-doubled branches followed (up to
//! `--max-branches`). The generated Jacobian gives the monodromy matrices: the full model
//! of one gimbal only. `--plot` draws the branches over a brute-force sweep of steady
//! states (`gyro_plot::studies::continuation`).

use std::path::PathBuf;

use clap::Args;
use gyro_engine::equations::{Equations, Jacobian, ModelKind};
use gyro_engine::excitation::Harmonic;
use gyro_engine::model::EquationOfMotion;
use gyro_engine::studies::continuation::{
    Case, ContinuationReport, ContinuationSettings, Parameter, continuation,
};
use gyro_engine::studies::{AttractorOptions, RegimeOptions, StudyError, attractors};
use serde::Serialize;

use super::CliError;
use super::args::{
    HarmonicArgs, MAX_AMPLITUDE_DEG, Num, Pair, SpecArgs, choices, damping, num, two_numbers,
};
use super::budget;
use super::progress::CaseBar;
use super::study::{PlotFile, ReportArgs, check_plot, emit, emit_json, sig, study_failed, to_json};
use super::sweep_pto::linspace;
use gyro_plot::studies::{self, Labels};

/// `--param`: every [`Parameter`].
fn parameters() -> impl clap::builder::TypedValueParser<Value = Parameter> {
    choices(Parameter::ALL.map(|p| (p.name(), p.about())))
}

/// Two numbers `A,B` as typed (`--from-state 0.5,-1`).
fn state(s: &str) -> Result<Pair, String> {
    two_numbers(s, ',', "expected two numbers ε0,ε̇0")
}

/// The flags of `gyro-sim continuation`.
#[derive(Debug, Args)]
pub struct ContinuationArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub waves: HarmonicArgs,

    /// PTO damping c_PTO, N m s/rad, ≥ 0, when it is not the parameter [default: the
    /// spec's pto.damping].
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub c_pto: Option<Num>,

    /// The parameter continued.
    #[arg(long, value_name = "P", value_parser = parameters(), default_value = "c-pto")]
    pub param: Parameter,

    /// The start of the range: where the starting orbit is simulated (c_PTO ≥ 0; a
    /// period within 0.01–86400 s; a pitch amplitude 0 < A ≤ 90°).
    #[arg(long, value_name = "X", value_parser = num, allow_hyphen_values = true)]
    pub from: Num,

    /// The end of the range (as --from, and not equal to it).
    #[arg(long, value_name = "Y", value_parser = num, allow_hyphen_values = true)]
    pub to: Num,

    /// The starting simulation's initial state ε0,ε̇0 (rad, rad/s) [default: rest].
    #[arg(long, value_name = "ε0,ε̇0", value_parser = state, allow_hyphen_values = true, conflicts_with = "from_largest_basin")]
    pub from_state: Option<Pair>,

    /// Start instead from the periodic attractor with the largest basin at --from: a
    /// census of 64 quasi-random starts as `gyro-sim attractors` makes it (seed 0).
    #[arg(long)]
    pub from_largest_basin: bool,

    /// The orbit's period in forcing periods, when the starting simulation's is not (a
    /// response near the orbit but not periodic within its window) [default: the starting
    /// steady state's branch count].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub subharmonic: Option<usize>,

    /// Forcing periods of the starting simulation before its steady state is taken.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 100,
        allow_hyphen_values = true
    )]
    pub transient_periods: usize,

    /// Branches followed in all: the first, and those born at its period doublings (≥ 1).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 3,
        allow_hyphen_values = true
    )]
    pub max_branches: usize,

    /// Values of the parameter in the brute-force sweep that --plot draws under the
    /// branches (each the steady state from the starting simulation's initial state, ≥ 2).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 41,
        allow_hyphen_values = true
    )]
    pub sweep_steps: usize,

    /// Write a PNG (1600×1150): the mean power and ε̇_m of each branch against the
    /// parameter, stable solid and unstable dashed, its bifurcations marked, over the
    /// brute-force sweep's steady states; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// A parameter's value, checked for its kind; `flag` names it.
fn param_value(flag: &str, p: Parameter, n: &Num) -> Result<f64, CliError> {
    match p {
        Parameter::CPto => damping(flag, n),
        Parameter::Period => budget::period(flag, n.value, &n.text),
        Parameter::PitchDeg => {
            if n.value.is_finite() && n.value > 0.0 && n.value <= MAX_AMPLITUDE_DEG {
                Ok(n.value)
            } else {
                Err(CliError::flag(
                    flag,
                    "a pitch amplitude in degrees with 0 < A ≤ 90",
                    &n.text,
                ))
            }
        }
    }
}

/// The flag that sets the parameter's value in the harmonic case, which --from and --to
/// replace (`--c-pto`, `--period`, `--pitch-deg`), and its argument id.
fn replaced_flag(p: Parameter) -> (&'static str, &'static str) {
    match p {
        Parameter::CPto => ("--c-pto", "c_pto"),
        Parameter::Period => ("--period", "period"),
        Parameter::PitchDeg => ("--pitch-deg", "pitch_deg"),
    }
}

/// The checked flags.
struct Checked {
    from: f64,
    to: f64,
    from_state: Option<[f64; 2]>,
}

fn check(args: &ContinuationArgs) -> Result<Checked, CliError> {
    let p = args.param;
    let from = param_value("--from", p, &args.from)?;
    let to = param_value("--to", p, &args.to)?;
    if from == to {
        return Err(CliError::flag(
            "--to",
            "a value other than --from's",
            &args.to.text,
        ));
    }
    let (flag, id) = replaced_flag(p);
    if super::explicit(id) {
        return Err(CliError::Usage(format!(
            "{flag}: expected nothing with --param {p} (--from and --to give its range), \
             found {flag}"
        )));
    }
    let from_state = args
        .from_state
        .as_ref()
        .map(|s| {
            if s.a.is_finite() && s.b.is_finite() {
                Ok([s.a, s.b])
            } else {
                Err(CliError::flag(
                    "--from-state",
                    "two finite numbers ε0,ε̇0",
                    &s.text,
                ))
            }
        })
        .transpose()?;
    if let Some(k) = args.subharmonic {
        budget::count("--subharmonic", k as u64, 1, "forcing periods")?;
    }
    budget::count(
        "--transient-periods",
        args.transient_periods as u64,
        0,
        "forcing periods",
    )?;
    budget::count("--max-branches", args.max_branches as u64, 1, "branches")?;
    budget::count("--sweep-steps", args.sweep_steps as u64, 2, "values")?;
    Ok(Checked {
        from,
        to,
        from_state,
    })
}

/// The model: the generated full equations of one gimbal, with their Jacobian.
struct Loaded {
    model: Equations,
    jacobian: Jacobian,
    origin: String,
    provenance: gyro_engine::provenance::Provenance,
    default_c_pto: f64,
}

fn load(spec: &super::args::SpecArgs) -> Result<Loaded, CliError> {
    if spec.model != ModelKind::Full {
        return Err(CliError::flag(
            "--model",
            "full (the monodromy matrices come from the generated Jacobian of the full model)",
            spec.model.name(),
        ));
    }
    let read = spec.read()?;
    if !read.spec.is_single_gimbal() {
        return Err(CliError::Usage(format!(
            "--spec: expected a spec of one gimbal on a prescribed platform (continuation \
             shoots with the generated Jacobian of one coordinate), found {}, with several \
             coordinates",
            read.origin
        )));
    }
    let jacobian =
        Jacobian::new(&read.spec, &read.origin).map_err(|e| CliError::Usage(e.to_string()))?;
    let loaded = read.one_coordinate(ModelKind::Full)?;
    Ok(Loaded {
        provenance: loaded.provenance(),
        model: loaded.equations,
        jacobian,
        origin: loaded.origin,
        default_c_pto: loaded.gimbal.damping,
    })
}

#[derive(Serialize)]
struct ContinuationJson<'a> {
    model: &'static str,
    spec: &'a str,
    amplitude_deg: [f64; 3],
    period_s: f64,
    c_pto: f64,
    from: f64,
    to: f64,
    from_state: [f64; 2],
    subharmonic: Option<usize>,
    transient_periods: usize,
    #[serde(flatten)]
    report: &'a ContinuationReport,
    provenance: &'a gyro_engine::provenance::Provenance,
}

/// A continuation's flags checked, its model loaded and its starting state found: what
/// the command and the Python package share.
pub struct Prepared {
    checked: Checked,
    loaded: Loaded,
    case: Case,
    from_state: [f64; 2],
}

/// Checks every flag and the work, loads the model and finds the starting state (with
/// `--from-largest-basin`, by a census).
pub fn prepare(args: &ContinuationArgs) -> Result<Prepared, CliError> {
    let checked = check(args)?;
    check_plot(args.plot.as_deref(), &[])?;
    let (waves, amplitude_deg) = args.waves.build()?;
    let c_pto = args
        .c_pto
        .as_ref()
        .map(|n| damping("--c-pto", n))
        .transpose()?;
    let loaded = load(&args.spec)?;
    let case = Case {
        amplitude_deg,
        period: waves.period(),
        c_pto: c_pto.unwrap_or(loaded.default_c_pto),
    };
    let start = case.at(args.param, checked.from);
    let max = gyro_engine::integrate::Options::default().max_steps;
    let span = (args.transient_periods + args.subharmonic.unwrap_or(16)) as f64 * start.period;
    budget::run_span("--transient-periods", span, start.period, max)?;
    let from_state = match (checked.from_state, args.from_largest_basin) {
        (Some(s), _) => s,
        (None, true) => largest_basin(&loaded, &start, args)?,
        (None, false) => [0.0, 0.0],
    };
    Ok(Prepared {
        checked,
        loaded,
        case,
        from_state,
    })
}

impl Prepared {
    /// The continuation from the starting state.
    pub fn run(&self, args: &ContinuationArgs) -> Result<ContinuationReport, CliError> {
        let settings = ContinuationSettings {
            from_state: self.from_state,
            subharmonic: args.subharmonic,
            transient_periods: args.transient_periods,
            max_branches: args.max_branches,
            ..ContinuationSettings::new(args.param, self.checked.from, self.checked.to)
        };
        let l = &self.loaded;
        continuation(&l.model, &l.jacobian, &self.case, &settings).map_err(|e| match e {
            StudyError::Continuation(m) => CliError::Run(format!("continuation: {m}")),
            e => study_failed("continuation", e),
        })
    }

    fn json<'a>(
        &'a self,
        args: &ContinuationArgs,
        report: &'a ContinuationReport,
    ) -> ContinuationJson<'a> {
        ContinuationJson {
            model: self.loaded.model.name(),
            spec: &self.loaded.origin,
            amplitude_deg: self.case.amplitude_deg,
            period_s: self.case.period,
            c_pto: self.case.c_pto,
            from: self.checked.from,
            to: self.checked.to,
            from_state: self.from_state,
            subharmonic: args.subharmonic,
            transient_periods: args.transient_periods,
            report,
            provenance: &self.loaded.provenance,
        }
    }

    /// The --plot: the branches over a brute-force sweep of steady states.
    fn plot(
        &self,
        plot: PlotFile,
        args: &ContinuationArgs,
        report: &ContinuationReport,
    ) -> Result<(), CliError> {
        let (from, to) = (self.checked.from, self.checked.to);
        let values = linspace(from, to, args.sweep_steps);
        let opts = RegimeOptions {
            transient_periods: args.transient_periods,
            lyapunov_periods: 0,
            y0: self.from_state,
            ..RegimeOptions::default()
        };
        let bar = CaseBar::new(args.report.quiet, 1, "continuation --plot sweep");
        let model = &self.loaded.model;
        let sweep = studies::continuation::sweep(model, &self.case, args.param, &values, &opts);
        bar.finish();
        let sweep = sweep.map_err(|e| study_failed("continuation --plot", e))?;
        let data = studies::continuation::compute(args.param, report, sweep, (from, to));
        let labels = plot_labels(args, &self.case, &self.checked, report);
        plot.write(args.report.notes(), |p| {
            studies::continuation::render(p, &data, &labels)
        })
    }
}

/// What `gyro-sim continuation --json` prints for `args`, without writing anything.
pub fn json(args: &ContinuationArgs) -> Result<String, CliError> {
    let prepared = prepare(args)?;
    let report = prepared.run(args)?;
    to_json("continuation", &prepared.json(args, &report))
}

/// Runs the command.
pub fn main(args: &ContinuationArgs) -> Result<(), CliError> {
    let prepared = prepare(args)?;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let report = prepared.run(args)?;
    if let Some(plot) = plot {
        prepared.plot(plot, args, &report)?;
    }
    if args.report.json {
        return emit_json("continuation", &prepared.json(args, &report));
    }
    emit(&human(args, &prepared.case, &prepared.checked, &report).join("\n"))
}

/// The initial state of the periodic attractor with the largest basin at the start.
fn largest_basin(
    loaded: &Loaded,
    start: &Case,
    args: &ContinuationArgs,
) -> Result<[f64; 2], CliError> {
    let waves = Harmonic::from_degrees(start.amplitude_deg, start.period)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let opts = AttractorOptions {
        regime: RegimeOptions {
            transient_periods: args.transient_periods,
            lyapunov_periods: 0,
            ..RegimeOptions::default()
        },
        ..AttractorOptions::default()
    };
    let bar = CaseBar::new(
        args.report.quiet,
        opts.samples as u64,
        "continuation: census",
    );
    let census = attractors(
        &loaded.model,
        Some(&loaded.jacobian),
        &waves,
        start.c_pto,
        &opts,
        &bar,
    );
    bar.finish();
    let census = census.map_err(|e| study_failed("continuation --from-largest-basin", e))?;
    census
        .attractors
        .iter()
        .find(|a| a.branches.is_some())
        .map(|a| a.initial_state)
        .ok_or_else(|| {
            CliError::Run(
                "continuation --from-largest-basin: no periodic attractor among 64 starts at \
                 --from"
                    .to_owned(),
            )
        })
}

/// `c_PTO 5000 → 7000 N m s/rad` and the rest of the case.
fn case_text(args: &ContinuationArgs, case: &Case, checked: &Checked) -> String {
    let [r, p, y] = case.amplitude_deg;
    let (from, to) = (sig(checked.from, 6), sig(checked.to, 6));
    match args.param {
        Parameter::CPto => format!(
            "roll {r}°, pitch {p}°, yaw {y}°, T = {} s, c_PTO {from} → {to} N m s/rad",
            sig(case.period, 6)
        ),
        Parameter::Period => format!(
            "roll {r}°, pitch {p}°, yaw {y}°, c_PTO = {} N m s/rad, T {from} → {to} s",
            sig(case.c_pto, 6)
        ),
        Parameter::PitchDeg => format!(
            "roll {r}°, yaw {y}°, T = {} s, c_PTO = {} N m s/rad, pitch {from}° → {to}°",
            sig(case.period, 6),
            sig(case.c_pto, 6)
        ),
    }
}

/// The plot's title and subtitle.
fn plot_labels(
    args: &ContinuationArgs,
    case: &Case,
    checked: &Checked,
    report: &ContinuationReport,
) -> Labels {
    let found: Vec<String> = report
        .branches
        .iter()
        .flat_map(|b| &b.bifurcations)
        .map(|x| format!("{} at {}", x.kind, sig(x.orbit.param, 6)))
        .collect();
    Labels {
        title: format!("gyro-sim continuation: {}", case_text(args, case, checked)),
        subtitle: format!(
            "{} branch{} of periodic orbits by shooting and pseudo-arclength steps{}; dots: \
             the steady state at {} values, each after {} forcing periods",
            report.branches.len(),
            if report.branches.len() == 1 { "" } else { "es" },
            if found.is_empty() {
                String::new()
            } else {
                format!(" ({})", found.join(", "))
            },
            args.sweep_steps,
            args.transient_periods
        ),
    }
}

/// The text report: the case, then per branch its orbits' range and stability and its
/// bifurcations with their multipliers.
fn human(
    args: &ContinuationArgs,
    case: &Case,
    checked: &Checked,
    report: &ContinuationReport,
) -> Vec<String> {
    let mut lines = vec![format!(
        "gyro-sim continuation: full model, {}",
        case_text(args, case, checked)
    )];
    for (i, b) in report.branches.iter().enumerate() {
        let (first, last) = (&b.points[0], b.points.last().expect("a point"));
        let stable = b.points.iter().filter(|p| p.stable).count();
        lines.push(format!(
            "branch {}: period {}, winding {}, {} points from {} to {} ({}), {stable} stable",
            i + 1,
            b.forcing_periods,
            b.winding,
            b.points.len(),
            sig(first.param, 6),
            sig(last.param, 6),
            b.end
        ));
        for x in &b.bifurcations {
            let mu: Vec<String> = x
                .orbit
                .multipliers
                .iter()
                .map(|m| {
                    if m[1] == 0.0 {
                        sig(m[0], 6)
                    } else {
                        let sign = if m[1] < 0.0 { "−" } else { "+" };
                        format!("{}{sign}{}i", sig(m[0], 4), sig(m[1].abs(), 4))
                    }
                })
                .collect();
            let c_pto = if args.param == Parameter::CPto {
                String::new()
            } else {
                format!(" (c_PTO {})", sig(x.orbit.c_pto, 9))
            };
            lines.push(format!(
                "  {} at {} = {}{c_pto}: multipliers {}; mean power {}",
                x.kind,
                args.param,
                sig(x.orbit.param, 9),
                mu.join(", "),
                super::study::power(x.orbit.mean_power_w)
            ));
        }
    }
    lines
}
