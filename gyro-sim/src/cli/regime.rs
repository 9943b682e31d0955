//! `gyro-sim regime`: the steady state of one harmonic case (docs/cli.md §4).
//!
//! From rest, `--transient-periods` forcing periods are integrated and discarded; the next
//! `--window-periods` are classified: the branch counts of ε̇_m (ε̇ at the pitch maxima,
//! the response's period in forcing periods) and of ε̇_a, rotation or oscillation, the mean
//! and largest absorbed power. With `--model full` the largest Lyapunov exponent is
//! averaged over `--lyapunov-periods` from the window's start, with the generated
//! Jacobian (null for the other models). `--plot` draws the classified window (its run
//! again, beside the classification: `gyro_plot::studies::regime`).

use std::path::PathBuf;

use clap::Args;
use gyro_engine::equations::Jacobian;
use gyro_engine::simulate::StudyModel;
use gyro_engine::studies::{RegimeOptions, RegimeReport, regime};
use serde::Serialize;

use super::CliError;
use super::args::{HarmonicArgs, Num, SpecArgs, TreeArgs, WaveArgs, damping, num};
use super::budget;
use super::study::{
    PlotFile, ReportArgs, SteadyArgs, check_plot, emit, emit_json, power, regime_words, sig,
    study_failed, to_json,
};
use super::study_model::{HullSea, load_study_in};
use gyro_plot::studies::{self, Labels};

/// The flags of `gyro-sim regime` (which has no progress bar: `--quiet` silences the
/// notes only).
#[derive(Debug, Args)]
#[command(mut_arg("quiet", |a| a.help("No notes on stderr")))]
pub struct RegimeArgs {
    #[command(flatten)]
    pub case: CaseArgs,

    /// A hull with BEM data: regular waves (`--waves regular --wave-height H --heading
    /// DEG`) at --period.
    #[command(flatten)]
    pub sea: WaveArgs,

    /// PTO damping c_PTO, N m s/rad, ≥ 0 [default: the spec's pto.damping].
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub c_pto: Option<Num>,

    #[command(flatten)]
    pub steady: SteadyArgs,

    /// Write a PNG (1600×900) of the steady state: dε/dt over the classified window with
    /// the dε/dt_m marked, and the window's phase portrait; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// The flags of one harmonic case (`regime`, `sweep-pto`, `attractors`, `basins`): the
/// spec and model, the amplitudes and period, a tree's flags; checked into a [`Case`].
#[derive(Debug, Args)]
pub struct CaseArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub waves: HarmonicArgs,

    #[command(flatten)]
    pub tree: TreeArgs,
}

/// A checked harmonic case, ready to run: what `regime`, `sweep-pto` and the censuses
/// share.
pub struct Case {
    pub equations: StudyModel,
    pub jacobian: Option<Jacobian>,
    pub spec_origin: String,
    pub provenance: gyro_engine::provenance::Provenance,
    pub spec_c_pto: f64,
    pub excitation: gyro_engine::excitation::Harmonic,
    pub amplitude_deg: [f64; 3],
    pub options: RegimeOptions,
    /// The chosen coordinate of a tree.
    pub coordinate: Option<String>,
    /// A hull's regular waves (their period is the case's).
    pub sea: Option<gyro_engine::output::WavesSummary>,
}

impl Case {
    /// Checks the flags (before the spec is read), reads the spec, picks the equations
    /// and, for the full model of one gimbal, the Jacobian. `sea`: the wave flags, for a
    /// `command` that puts a hull with BEM data in regular waves (`None`: it refuses
    /// hulls).
    pub fn new(
        flags: &CaseArgs,
        steady: &SteadyArgs,
        (command, sea): (&str, Option<&WaveArgs>),
    ) -> Result<Case, CliError> {
        let CaseArgs { spec, waves, tree } = flags;
        let (excitation, _) = waves.build()?;
        let options = steady.options()?;
        check_steady_work(&options, excitation.period())?;
        let sea = sea.map(|waves| HullSea {
            waves,
            period: excitation.period(),
        });
        let loaded = load_study_in(spec, tree, true, command, sea)?;
        // A free rotation is not prescribed: its amplitude is 0.
        let (excitation, amplitude_deg) = waves.build_with_free(&loaded.free)?;
        if loaded.sea.is_some() {
            refuse_held_motion(amplitude_deg, &loaded.origin)?;
        }
        Ok(Case {
            provenance: loaded.provenance(),
            equations: loaded.model,
            jacobian: loaded.jacobian,
            spec_origin: loaded.origin,
            spec_c_pto: loaded.default_c_pto,
            excitation,
            amplitude_deg,
            options,
            coordinate: loaded.coordinate,
            sea: loaded.sea,
        })
    }

    /// `full model, roll 0°, pitch 8°, yaw 0°, T = 5 s` (and the coordinate of a tree).
    pub fn describe(&self) -> String {
        let [r, p, y] = self.amplitude_deg;
        let coordinate = self
            .coordinate
            .as_ref()
            .map_or(String::new(), |c| format!(" (coordinate {c})"));
        if let Some(w) = &self.sea {
            return format!(
                "{} model{coordinate}, hull in regular waves H = {} m, heading {}°, T = {} s",
                self.equations.name(),
                sig(w.height_m, 6),
                sig(w.heading_deg, 6),
                sig(self.excitation.period(), 6)
            );
        }
        format!(
            "{} model{coordinate}, roll {r}°, pitch {p}°, yaw {y}°, T = {} s",
            self.equations.name(),
            sig(self.excitation.period(), 6)
        )
    }
}

/// A hull's rotations are free (refused by name already) or held at 0: a prescribed
/// amplitude on a held one is exit 2 naming its flag.
fn refuse_held_motion(amplitude_deg: [f64; 3], origin: &str) -> Result<(), CliError> {
    let flags = ["--roll-deg", "--pitch-deg", "--yaw-deg"];
    match amplitude_deg.iter().position(|&a| a != 0.0) {
        Some(i) => Err(CliError::Usage(format!(
            "{}: expected 0 or nothing: {} is held at 0 on {origin}, a hull with BEM data (driven by --waves), found {}",
            flags[i],
            ["roll", "pitch", "yaw"][i],
            amplitude_deg[i]
        ))),
        None => Ok(()),
    }
}

/// A steady state's runs must be finishable within DOP853's step budget: the transient
/// and the window, then the Lyapunov run.
fn check_steady_work(o: &RegimeOptions, period: f64) -> Result<(), CliError> {
    let max = gyro_engine::integrate::Options::default().max_steps;
    let window = (o.transient_periods + o.window_periods) as f64 * period;
    let flags = "--period with --transient-periods and --window-periods";
    budget::run_span(flags, window, period, max)?;
    let lyapunov = o.lyapunov_periods as f64 * period;
    budget::run_span("--period with --lyapunov-periods", lyapunov, period, max)?;
    Ok(())
}

/// The case at the head of a `--json` output (`regime`, `sweep-pto`, the censuses).
#[derive(Serialize)]
pub struct CaseJson<'a> {
    model: &'static str,
    spec: &'a str,
    /// The chosen coordinate of a spec of several (docs/cli.md §2.2).
    #[serde(skip_serializing_if = "Option::is_none")]
    coordinate: Option<&'a str>,
    /// A hull's regular waves.
    #[serde(skip_serializing_if = "Option::is_none")]
    waves: Option<&'a gyro_engine::output::WavesSummary>,
    amplitude_deg: [f64; 3],
}

/// A steady state's periods in a `--json` output.
#[derive(Serialize)]
pub struct SteadyJson {
    transient_periods: usize,
    window_periods: usize,
    lyapunov_periods: usize,
}

impl Case {
    /// The case's fields at the head of a `--json` output.
    pub fn json(&self) -> CaseJson<'_> {
        CaseJson {
            model: self.equations.name(),
            spec: &self.spec_origin,
            coordinate: self.coordinate.as_deref(),
            waves: self.sea.as_ref(),
            amplitude_deg: self.amplitude_deg,
        }
    }

    /// The steady state's periods, for a `--json` output.
    pub fn steady_json(&self) -> SteadyJson {
        let o = &self.options;
        SteadyJson {
            transient_periods: o.transient_periods,
            window_periods: o.window_periods,
            lyapunov_periods: o.lyapunov_periods,
        }
    }
}

/// `gyro-sim regime --json`: the report (the fields of docs/cli.md §4) and the case.
#[derive(Serialize)]
struct RegimeJson<'a> {
    #[serde(flatten)]
    case: CaseJson<'a>,
    #[serde(flatten)]
    steady: SteadyJson,
    #[serde(flatten)]
    report: &'a RegimeReport,
    provenance: &'a gyro_engine::provenance::Provenance,
}

/// Checks the flags, reads the spec and loads the model: the case and its c_PTO.
fn prepare(args: &RegimeArgs) -> Result<(Case, f64), CliError> {
    let c_pto = args
        .c_pto
        .as_ref()
        .map(|n| damping("--c-pto", n))
        .transpose()?;
    check_plot(args.plot.as_deref(), &[])?;
    let case = Case::new(&args.case, &args.steady, ("regime", Some(&args.sea)))?;
    let c_pto = c_pto.unwrap_or(case.spec_c_pto);
    Ok((case, c_pto))
}

fn report_json<'a>(case: &'a Case, report: &'a RegimeReport) -> RegimeJson<'a> {
    RegimeJson {
        case: case.json(),
        steady: case.steady_json(),
        report,
        provenance: &case.provenance,
    }
}

/// What `gyro-sim regime --json` prints for `args`, without writing anything.
pub fn json(args: &RegimeArgs) -> Result<String, CliError> {
    let (case, c_pto) = prepare(args)?;
    let report = regime(
        &case.equations,
        case.jacobian.as_ref(),
        &case.excitation,
        c_pto,
        &case.options,
    )
    .map_err(|e| study_failed("regime", e))?;
    to_json("regime", &report_json(&case, &report))
}

/// Runs the command.
pub fn main(args: &RegimeArgs) -> Result<(), CliError> {
    let (case, c_pto) = prepare(args)?;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    // The plot's run of the window beside the classification (which adds λ₁'s run).
    let (report, trace) = rayon::join(
        || {
            regime(
                &case.equations,
                case.jacobian.as_ref(),
                &case.excitation,
                c_pto,
                &case.options,
            )
        },
        || {
            plot.as_ref().map(|_| {
                studies::regime::compute(&case.equations, &case.excitation, c_pto, &case.options)
            })
        },
    );
    let report = report.map_err(|e| study_failed("regime", e))?;
    if let (Some(plot), Some(trace)) = (plot, trace) {
        let trace = trace.map_err(|e| study_failed("regime --plot", e))?;
        let labels = plot_labels(&case, &report);
        plot.write(args.report.notes(), |p| {
            studies::regime::render(p, &trace, &labels)
        })?;
    }
    if args.report.json {
        emit_json("regime", &report_json(&case, &report))
    } else {
        emit(&human(&case, &report))
    }
}

/// The plot's title (the case) and subtitle (the classification and the window).
fn plot_labels(case: &Case, r: &RegimeReport) -> Labels {
    let o = &case.options;
    Labels {
        title: format!(
            "gyro-sim regime: {}, c_PTO = {} N m s/rad",
            case.describe(),
            sig(r.c_pto, 6)
        ),
        // The bundled font sets ε̇'s combining dot poorly: dε/dt, as the figures write it.
        subtitle: format!(
            "{}; window {}–{} s: {} forcing periods after {} of transient from rest",
            one_line(r).replace("ε̇", "dε/dt"),
            sig(r.window_s[0], 6),
            sig(r.window_s[1], 6),
            o.window_periods,
            o.transient_periods
        ),
    }
}

/// `period 2 (2 branches of ε̇_a), oscillation, mean power 1.23 kW, λ = −0.24 /s`.
pub fn one_line(r: &RegimeReport) -> String {
    let lambda = match r.lyapunov_per_s {
        Some(l) => format!("λ = {} /s", sig(l, 2)),
        None => "λ not computed".to_owned(),
    };
    format!(
        "{}, {}, mean power {}, {lambda}",
        regime_words(r.branches, r.branches_amplitude, r.chaotic),
        if r.rotation {
            "rotation"
        } else {
            "oscillation"
        },
        power(r.mean_power_w)
    )
}

fn human(case: &Case, r: &RegimeReport) -> String {
    let mut lines = vec![one_line(r)];
    lines.push(format!(
        "  case      {}, c_PTO = {} N m s/rad",
        case.describe(),
        r.c_pto
    ));
    lines.push(format!(
        "  window    {} → {} s ({} forcing periods after {} of transient from rest)",
        sig(r.window_s[0], 6),
        sig(r.window_s[1], 6),
        case.options.window_periods,
        case.options.transient_periods
    ));
    let opt = |x: Option<f64>| x.map_or("–".to_owned(), |v| format!("{} rad/s", sig(v, 4)));
    lines.push(format!(
        "  ε̇         largest amplitude ε̇_a {}, mean ε̄ {}",
        opt(r.eps_dot_amplitude_max),
        opt(r.eps_bar_mean)
    ));
    lines.push(format!(
        "  power     mean {}, max {} (absorbed, c_PTO ε̇²)",
        power(r.mean_power_w),
        power(r.max_power_w)
    ));
    match r.lyapunov_per_s {
        Some(l) => lines.push(format!(
            "  Lyapunov  λ = {} /s over {} forcing periods",
            sig(l, 4),
            case.options.lyapunov_periods
        )),
        None if case.jacobian.is_none() => {
            lines.push("  Lyapunov  not computed (the Jacobian is the full model's)".to_owned())
        }
        None => lines.push("  Lyapunov  skipped (--lyapunov-periods 0)".to_owned()),
    }
    lines.join("\n")
}
