//! `gyro-sim simulate`: one time-domain run (docs/cli.md §3).
//!
//! Order of work: every flag is checked; the spec is read and the equations picked; the
//! temporary output files are created (so an unwritable directory is reported before the
//! run); the run streams CSV rows and collects plot data; on success the files are
//! renamed onto the requested paths, on failure they are removed — a failed run leaves
//! the requested paths as they were.

use std::cell::Cell;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use gyro_engine::equations::Equations;
use gyro_engine::excitation::Excitation;
use gyro_engine::integrate::{GridSampler, IntegrateError, Outcome, Solver, Step};
use gyro_engine::model::EquationOfMotion;
use gyro_engine::output::{ExcitationSummary, FinalState, Summary, write_sidecar};
use gyro_engine::pto::{Control, Pto, PtoLaw, PtoMeter, PtoMetrics};
use gyro_engine::simulate::{self, Ignoring, Integrator, PowerMeter, PtoCell, RunConfig, Sample};
use gyro_plot::plot::PlotLabels;

use super::CliError;
use super::args::{
    ExcitationArgs, IntegratorArgs, Num, PlatformMotionChoice, PtoArgs, PtoChoice, ReadSpec,
    SpecArgs, TreeArgs, WaveArgs, finite, num, positive,
};
use super::budget;
use super::outputs::{Columns, RunOutputs, Written};
use super::progress::RunProgress;
use super::pto_law::{ControlChoice, PtoLawArgs};
use super::study::{check_output_path, check_stdout_conflict, is_stdout};

/// The most CSV rows (or plot samples) one run may ask for.
const MAX_ROWS: f64 = 1e9;

/// The flags of `gyro-sim simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub excitation: ExcitationArgs,

    #[command(flatten)]
    pub pto: PtoArgs,

    #[command(flatten)]
    pub pto_law: PtoLawArgs,

    /// Length of the run, s.
    #[arg(long, value_name = "S", default_value = "140", value_parser = num, allow_hyphen_values = true)]
    pub duration: Num,

    /// Output interval of the CSV and the plot, s: rows at t = k·S exactly, k = 0, 1, …
    /// while t ≤ duration.
    #[arg(long, value_name = "S", default_value = "0.01", value_parser = num, allow_hyphen_values = true)]
    pub dt_out: Num,

    /// Initial precession angle ε(0), rad.
    #[arg(long, value_name = "R", default_value = "0", value_parser = num, allow_hyphen_values = true)]
    pub eps0: Num,

    /// Initial precession rate dε/dt(0), rad/s.
    #[arg(long, value_name = "R", default_value = "0", value_parser = num, allow_hyphen_values = true)]
    pub eps_dot0: Num,

    #[command(flatten)]
    pub tree: TreeArgs,

    #[command(flatten)]
    pub waves: WaveArgs,

    #[command(flatten)]
    pub integrator: IntegratorArgs,

    /// Write the trajectory as CSV: t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto (s, rad,
    /// rad/s, W, rad, rad, rad, N m s/rad). Written under a temporary name and renamed
    /// when complete; a device, FIFO or /proc/self/fd path is written directly, a symlink
    /// through to its target. `-` streams the CSV to stdout (not with --json: a usage
    /// error, stdout carries one thing).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,

    /// Write a PNG figure (1800×1050): dε/dt(t), power(t) and the phase portrait; the name
    /// must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    /// Print a JSON summary (one object) on stdout.
    #[arg(long)]
    pub json: bool,

    /// No progress bar and no notes on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Everything checked, ready to run.
struct Plan {
    equations: Equations,
    spec_origin: String,
    provenance: gyro_engine::provenance::Provenance,
    c_f: f64,
    waves: PlatformMotionChoice,
    excitation: ExcitationSummary,
    run: RunConfig,
    dt_out: f64,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    quiet: bool,
}

/// Runs the command.
pub fn main(args: &SimulateArgs) -> Result<(), CliError> {
    let done = simulate(args, false)?;
    if done.stdout_closed {
        // `--out - | head`: the reader has what it wanted.
        return Ok(());
    }
    let delivery = Delivery {
        out: args.out.as_deref(),
        plot: args.plot.as_deref(),
        json: args.json,
        quiet: args.quiet,
        rows: done.rows,
        csv_renamed: done.csv_renamed,
    };
    deliver(&delivery, &done.summary, || done.human)
}

/// A finished run: its summary (what `--json` prints), its samples when they were asked
/// for, and what it wrote.
pub struct Simulated {
    /// The JSON summary (docs/cli.md §3.3, §3.5).
    pub summary: Summary,
    /// The samples every `--dt-out`, as the CSV's columns (with `keep`).
    pub columns: Option<Columns>,
    /// The human summary (printed without `--json`, `--out`, `--plot`); empty with
    /// `keep`, whose caller takes the summary and the samples instead.
    pub human: String,
    /// CSV rows written.
    pub rows: u64,
    /// Whether the CSV went to a regular file (renamed into place).
    pub csv_renamed: bool,
    /// `--out -` and stdout was closed (`| head`): the run stopped there.
    pub stdout_closed: bool,
}

/// Checks the flags, reads the spec, runs, writes `--out` and `--plot`; with `keep`,
/// also keeps every sample in memory (the Python package's arrays). The summary is
/// returned, not printed.
pub fn simulate(args: &SimulateArgs, keep: bool) -> Result<Simulated, CliError> {
    let checked = check_flags(args)?;
    let read = args.spec.read()?;
    refuse_taylor_on_trees(&checked.integrator, &read)?;
    if super::simulate_hull::is_hull(&read.spec) {
        return super::simulate_hull::run(args, checked, read, keep);
    }
    super::simulate_hull::refuse_wave_flags(&args.waves, &read)?;
    if !read.spec.is_single_gimbal() {
        return super::simulate_tree::run(args, checked, read, keep);
    }
    super::simulate_tree::refuse_tree_flags(args, &read)?;
    let plan = plan(args, checked, read)?;
    let report = match &plan.waves {
        PlatformMotionChoice::Harmonic(h) => execute(&plan, h, keep)?,
        PlatformMotionChoice::Chirp(c) => execute(&plan, c, keep)?,
    };
    let summary = summary(&plan, &report);
    Ok(Simulated::new(summary, report.written, keep, |s| {
        human(&plan, s)
    }))
}

impl Simulated {
    /// A finished run: its `summary`, what it wrote (`written`), its human summary by `human`
    /// unless `keep` (see [`Simulated::human`]).
    pub(super) fn new(
        summary: Summary,
        written: Written,
        keep: bool,
        human: impl FnOnce(&Summary) -> String,
    ) -> Simulated {
        Simulated {
            human: if keep { String::new() } else { human(&summary) },
            summary,
            columns: written.columns,
            rows: written.rows,
            csv_renamed: written.csv_renamed,
            stdout_closed: written.stdout_closed,
        }
    }
}

/// The Taylor method's series are generated for the one-coordinate full model only, so
/// far: a tree or a hull is refused before anything is run or written.
fn refuse_taylor_on_trees(integrator: &Integrator, read: &ReadSpec) -> Result<(), CliError> {
    if !matches!(integrator, Integrator::Taylor(_)) || read.spec.is_single_gimbal() {
        return Ok(());
    }
    let what = if super::simulate_hull::is_hull(&read.spec) {
        "a spec with a hull"
    } else {
        "a spec of several coordinates"
    };
    Err(CliError::Usage(format!(
        "--integrator taylor: expected a single-gimbal spec on a prescribed platform (the \
         series are generated for the one-coordinate full model only, so far; use dop853), \
         found {}, {what}",
        read.origin
    )))
}

/// The Taylor method needs the model's series (the full model with the spec's own numbers)
/// and the damper (whose c_PTO series is known).
fn refuse_taylor_without_series(
    integrator: &Integrator,
    equations: &Equations,
) -> Result<(), CliError> {
    if !matches!(integrator, Integrator::Taylor(_)) {
        return Ok(());
    }
    if equations.series().is_none() {
        return Err(CliError::Usage(format!(
            "--integrator taylor: expected --model full with the spec's own numbers (the \
             specialised flavour, whose series are generated; use dop853 otherwise), found \
             model {} ({})",
            equations.name(),
            equations.flavour_name()
        )));
    }
    Ok(())
}

/// Where a run's results go, and what the run wrote.
pub(super) struct Delivery<'a> {
    pub out: Option<&'a Path>,
    pub plot: Option<&'a Path>,
    pub json: bool,
    pub quiet: bool,
    pub rows: u64,
    pub csv_renamed: bool,
}

/// The end of every run: the provenance beside a renamed CSV, the JSON summary (or the
/// human one when nothing else was asked for), and the notes on stderr.
pub(super) fn deliver(
    d: &Delivery<'_>,
    summary: &Summary,
    human: impl FnOnce() -> String,
) -> Result<(), CliError> {
    if let Some(p) = d.out.filter(|_| d.csv_renamed) {
        write_sidecar(p, &summary.to_json()).map_err(|e| {
            CliError::Run(format!(
                "--out: writing the provenance of {}: {e}",
                p.display()
            ))
        })?;
    }
    if d.json {
        super::study::emit(&summary.to_json())?;
    } else if d.out.is_none() && d.plot.is_none() {
        super::study::emit(&human())?;
    }
    if !d.quiet && !d.json {
        if let Some(p) = d.out {
            let to = if is_stdout(p) {
                "to stdout".to_owned()
            } else {
                p.display().to_string()
            };
            eprintln!("wrote CSV {to} ({} rows)", d.rows);
        }
        if let Some(p) = d.plot {
            eprintln!("wrote plot {}", p.display());
        }
    }
    Ok(())
}

/// The run must be finishable: DOP853's steps at the coarsest plausible step, or RK4's
/// fixed steps, within the step budget.
pub(super) fn check_work(
    duration: f64,
    waves: &PlatformMotionChoice,
    integrator: &Integrator,
) -> Result<(), CliError> {
    let shortest = match waves {
        PlatformMotionChoice::Harmonic(h) => h.period(),
        PlatformMotionChoice::Chirp(c) => c.period_range().0,
    };
    match integrator {
        Integrator::Dop853(o) => {
            budget::run_span("--duration", duration, shortest, o.max_steps).map(|_| ())
        }
        Integrator::Rk4 { step } => budget::rk4_steps(
            duration,
            *step,
            gyro_engine::integrate::Options::default().max_steps,
        ),
        Integrator::Taylor(t) => {
            budget::run_span("--duration", duration, shortest, t.max_steps).map(|_| ())
        }
    }
}

/// The flags of a run, checked before any file is read or created.
pub struct CheckedFlags {
    pub duration: f64,
    pub dt_out: f64,
    pub eps0: f64,
    pub eps_dot0: f64,
    pub integrator: Integrator,
    pub pto: PtoChoice,
    pub control: ControlChoice,
    pub waves: PlatformMotionChoice,
    pub excitation: ExcitationSummary,
}

/// `--heading` alone (no other wave flag): on a prescribed platform it splits the wave
/// slope into roll and pitch ([`ExcitationArgs::build_with_heading`]).
pub(super) fn prescribed_heading(a: &SimulateArgs) -> Result<Option<f64>, CliError> {
    let Some(h) = &a.waves.heading else {
        return Ok(None);
    };
    if a.waves.waves.is_some() {
        return Ok(None);
    }
    Ok(Some(finite("--heading", h, "a finite heading in degrees")?))
}

/// Checks every flag (before any file is read or created).
fn check_flags(a: &SimulateArgs) -> Result<CheckedFlags, CliError> {
    let duration = positive("--duration", &a.duration, "a positive number of seconds")?;
    let dt_out = positive("--dt-out", &a.dt_out, "a positive number of seconds")?;
    let eps0 = finite("--eps0", &a.eps0, "a finite angle in rad")?;
    let eps_dot0 = finite("--eps-dot0", &a.eps_dot0, "a finite rate in rad/s")?;
    let integrator = a.integrator.build()?;
    let pto = a.pto.validate()?;
    let control = a.pto_law.validate()?;
    let (waves, excitation) = match prescribed_heading(a)? {
        Some(beta) => a.excitation.build_with_heading(duration, beta)?,
        None => a.excitation.build(duration)?,
    };
    check_work(duration, &waves, &integrator)?;
    if (a.out.is_some() || a.plot.is_some()) && duration / dt_out > MAX_ROWS {
        return Err(CliError::flag(
            "--dt-out",
            "at most 1e9 output rows over --duration",
            &format!("{} ({:.3e} rows)", a.dt_out.text, duration / dt_out),
        ));
    }
    check_stdout_conflict(a.out.as_deref(), a.json)?;
    for (flag, path) in [("--out", &a.out), ("--plot", &a.plot)] {
        if let Some(p) = path
            && !(flag == "--out" && is_stdout(p))
        {
            check_output_path(flag, p)?;
        }
    }
    if let Some(p) = &a.plot {
        let png = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if !png {
            return Err(CliError::flag(
                "--plot",
                "a file name ending in .png",
                &p.display().to_string(),
            ));
        }
    }
    if let (Some(o), Some(p)) = (&a.out, &a.plot)
        && o == p
    {
        return Err(CliError::flag(
            "--plot",
            "a path other than --out's",
            &p.display().to_string(),
        ));
    }
    Ok(CheckedFlags {
        duration,
        dt_out,
        eps0,
        eps_dot0,
        integrator,
        pto,
        control,
        waves,
        excitation,
    })
}

/// The one-coordinate run of the checked flags on a spec read.
fn plan(a: &SimulateArgs, c: CheckedFlags, read: ReadSpec) -> Result<Plan, CliError> {
    let CheckedFlags {
        duration,
        dt_out,
        eps0,
        eps_dot0,
        integrator,
        pto,
        control,
        waves,
        excitation,
    } = c;
    let loaded = read.one_coordinate(a.spec.model)?;
    let pto = Pto::new(
        pto.law(&loaded.gimbal, duration),
        control.or(Control::from_spec(loaded.gimbal.control.as_ref())),
    );
    refuse_taylor_without_series(&integrator, &loaded.equations)?;
    let run = RunConfig {
        t0: 0.0,
        t_end: duration,
        y0: [eps0, eps_dot0],
        pto,
        integrator,
    };
    Ok(Plan {
        provenance: loaded.provenance(),
        c_f: loaded.gimbal.friction,
        equations: loaded.equations,
        spec_origin: loaded.origin,
        waves,
        excitation,
        run,
        dt_out,
        out: a.out.clone(),
        plot: a.plot.clone(),
        quiet: a.quiet,
    })
}

/// What a run produced.
struct Report {
    end: Outcome,
    mean_w: f64,
    max_w: f64,
    energy_j: f64,
    metrics: PtoMetrics,
    /// The MPPT law's c_PTO of its last window.
    final_c_pto: Option<f64>,
    wall_time_s: f64,
    written: Written,
}

/// The run itself, monomorphised over the excitation.
fn execute<E: Excitation>(plan: &Plan, waves: &E, keep: bool) -> Result<Report, CliError> {
    let started = Instant::now();
    let run = plan.run;
    let pto: Pto = run.pto;
    let mut outputs = RunOutputs::open(
        plan.out.as_deref(),
        plan.plot.as_deref(),
        &[],
        (run.t0, run.t_end),
        keep.then_some(plan.dt_out),
    )?;
    let mut meter = PowerMeter::new(pto);
    let mut metrics = PtoMeter::new(pto);
    let mut progress = RunProgress::new(plan.quiet, run.t0, run.t_end);
    let mut ticks = Ignoring(|step: &Step<'_>| {
        progress.tick(step.t_new);
        ControlFlow::Continue(())
    });
    // The PTO of the mode in force (a switching law's: zero power while declutched).
    let current = Cell::new(pto);
    // Only sampled when something needs the rows: the dense output costs evaluations.
    let mut grid = outputs.wants_samples().then(|| {
        GridSampler::new(plan.dt_out, |t, y| {
            outputs.push(&Sample::new(t, y, waves, &current.get()), &[])
        })
    });
    let mut follow = PtoCell(&current);
    // Every law through the switched driver: one segment unless the law switches.
    let result = simulate::run_switched(
        &plan.equations,
        waves,
        &run,
        &mut (
            &mut meter,
            &mut metrics,
            &mut ticks,
            &mut (&mut follow, &mut grid),
        ),
    );
    progress.finish();
    let switched = result.map_err(run_failed)?;
    let switches = switched.switches.len() as u64;
    let final_c_pto = switched.windows.last().map(|w| w.c_pto);
    let end = switched.outcome;
    let mut metrics = metrics.metrics();
    if matches!(
        pto.control,
        Control::Latching { .. } | Control::Declutching { .. }
    ) {
        metrics.switches = Some(switches);
    }
    let written = outputs.close(|| labels(plan, &meter))?.into();
    Ok(Report {
        end,
        mean_w: meter.mean_w(),
        max_w: meter.max_w(),
        energy_j: meter.energy_j(),
        metrics,
        final_c_pto,
        wall_time_s: started.elapsed().as_secs_f64(),
        written,
    })
}

/// A failure during the integration: exit 1, with the time and the state.
pub(super) fn run_failed(e: IntegrateError) -> CliError {
    match e {
        IntegrateError::InvalidArgument(msg) => CliError::Usage(msg),
        e => CliError::Run(format!("the run failed: {e}; no output written")),
    }
}

pub(super) fn integrator_text(i: &Integrator) -> String {
    match i {
        Integrator::Dop853(o) => format!("DOP853, rtol {:e}, atol {:e}", o.rtol, o.atol),
        Integrator::Rk4 { step } => format!("RK4, step {step} s"),
        Integrator::Taylor(t) => format!(
            "Taylor, order {}, rtol {:e}, atol {:e}",
            t.order(),
            t.rtol,
            t.atol
        ),
    }
}

pub(super) fn excitation_text(e: &ExcitationSummary) -> String {
    let [r, p, y] = e.amplitude_deg;
    let amps = format!("roll {r}°, pitch {p}°, yaw {y}°");
    match (e.period_s, &e.period_range_s) {
        (Some(t), _) => format!("harmonic, {amps}, T = {} s", short(t)),
        (None, Some([a, b])) => format!(
            "chirp {} ({} sweep), periods {a}–{b} s, {amps}",
            e.direction.as_deref().unwrap_or(""),
            e.sweep.as_deref().unwrap_or("")
        ),
        _ => amps,
    }
}

fn pto_text(pto: &Pto, c_f: f64) -> String {
    let damping = match pto.damping {
        PtoLaw::Constant(c) => format!("c_PTO = {c} N m s/rad, c_f = {c_f}"),
        PtoLaw::Ramp { c0, c1, .. } => {
            format!("c_PTO ramp {c0} → {c1} N m s/rad, c_f = {c_f}")
        }
    };
    match pto.control {
        Control::Damper => damping,
        Control::SpringDamper { stiffness } => {
            format!("spring-damper, {damping}, k_PTO = {stiffness} N m/rad")
        }
        Control::Saturated {
            stiffness,
            max_torque,
        } => format!("saturated, {damping}, k_PTO = {stiffness} N m/rad, τ_max = {max_torque} N m"),
        Control::Rated {
            stiffness,
            max_power,
        } => format!("rated, {damping}, k_PTO = {stiffness} N m/rad, P_max = {max_power} W"),
        Control::Coulomb { torque, rate_scale } => {
            format!("coulomb, {damping}, τ_C = {torque} N m, ω_C = {rate_scale} rad/s")
        }
        Control::Latching { hold, .. } => format!("latching, {damping}, T_L = {hold} s"),
        Control::Declutching { duration, .. } => {
            format!("declutching, {damping}, T_D = {duration} s")
        }
        Control::Mppt {
            window,
            step,
            shrink,
        } => format!(
            "mppt (perturb and observe) from {damping}, window {window} s, step {step} N m s/rad{}",
            if shrink < 1.0 {
                format!(", × {shrink} at each reversal")
            } else {
                String::new()
            }
        ),
    }
}

fn labels(plan: &Plan, meter: &PowerMeter) -> PlotLabels {
    PlotLabels {
        title: format!(
            "gyro-sim: {} model ({}), {}",
            plan.equations.name(),
            plan.equations.flavour_name(),
            integrator_text(&plan.run.integrator)
        ),
        subtitle: format!(
            "{}  ·  {}  ·  mean power {} W, max {} W",
            excitation_text(&plan.excitation),
            pto_text(&plan.run.pto, plan.c_f),
            short(meter.mean_w()),
            short(meter.max_w())
        ),
        mean_power_w: Some(meter.mean_w()),
    }
}

/// Four significant digits.
pub(super) fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if !(1e-3..1e7).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

fn summary(plan: &Plan, r: &Report) -> Summary {
    let pto = plan.run.pto;
    Summary {
        model: plan.equations.name(),
        flavour: plan.equations.flavour_name(),
        spec: plan.spec_origin.clone(),
        integrator: plan.run.integrator.name(),
        excitation: plan.excitation.clone(),
        c_pto: [
            pto.c_pto(plan.run.t0),
            r.final_c_pto.unwrap_or(pto.c_pto(plan.run.t_end)),
        ],
        duration_s: plan.run.duration(),
        dt_out_s: plan.dt_out,
        mean_power_w: r.mean_w,
        max_power_w: r.max_w,
        energy_j: r.energy_j,
        final_state: FinalState {
            t: r.end.t,
            eps: r.end.y[0],
            eps_dot: r.end.y[1],
        },
        steps_accepted: r.end.stats.accepted,
        steps_rejected: r.end.stats.rejected,
        rhs_evaluations: r.end.stats.rhs_evals,
        wall_time_s: r.wall_time_s,
        rows_written: r.written.rows,
        out: plan.out.as_ref().map(|p| p.display().to_string()),
        plot: plan.plot.as_ref().map(|p| p.display().to_string()),
        provenance: plan.provenance.clone(),
        coordinates: None,
        max_reaction_nm: None,
        energy: None,
        mode_bounds: None,
        pto_metrics: Some(r.metrics),
    }
}

fn human(plan: &Plan, s: &Summary) -> String {
    [
        format!(
            "gyro-sim simulate: {} model ({}), {}",
            s.model,
            s.flavour,
            integrator_text(&plan.run.integrator)
        ),
        format!("  spec        {}", s.spec),
        format!("  excitation  {}", excitation_text(&s.excitation)),
        format!("  PTO         {}", pto_text(&plan.run.pto, plan.c_f)),
        run_line(s),
        format!(
            "  final       t = {} s, ε = {} rad, dε/dt = {} rad/s",
            short(s.final_state.t),
            short(s.final_state.eps),
            short(s.final_state.eps_dot)
        ),
        format!(
            "  power       mean {} W, max {} W (absorbed, −τ_PTO ε̇)",
            short(s.mean_power_w),
            short(s.max_power_w)
        ),
        metrics_text(s.pto_metrics.as_ref()),
    ]
    .join("\n")
}

/// The human summary's line of the run's span, step counts and wall time.
pub(super) fn run_line(s: &Summary) -> String {
    format!(
        "  run         0 → {} s: {} steps accepted, {} rejected, {} RHS evaluations, {} s wall time",
        short(s.duration_s),
        s.steps_accepted,
        s.steps_rejected,
        s.rhs_evaluations,
        short(s.wall_time_s)
    )
}

fn metrics_text(m: Option<&PtoMetrics>) -> String {
    let Some(m) = m else {
        return String::new();
    };
    let switches = m
        .switches
        .map_or(String::new(), |n| format!(", {n} switches"));
    format!(
        "  PTO law     {}: peak/mean {}, torque RMS {} N m, peak {} N m, reactive fraction {}, max dε/dt {} rad/s{switches}",
        m.law,
        short(m.peak_to_mean),
        short(m.rms_torque_nm),
        short(m.peak_torque_nm),
        short(m.reactive_fraction),
        short(m.max_eps_dot)
    )
}
