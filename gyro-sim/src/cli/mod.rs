//! Command-line parsing (clap derive), validation and dispatch.
//!
//! * [`args`] — the argument groups shared by the commands (spec and model, excitation,
//!   PTO, integrator) and their validation into library types;
//! * [`simulate`] — `gyro-sim simulate`;
//! * [`regime`], [`sweep_pto`], [`chirp_map`], [`power_map`] — the studies of the paper's
//!   Section 4 (`gyro-sim regime`, `sweep-pto`, `chirp-map`, `power-map`), over the
//!   library's `studies`; [`study`] — what they share (harmonic-case, steady-state and
//!   tolerance flags, value lists like `4:16:1`, the progress bar over cases);
//! * [`cases`] — case lists: `gyro-sim cases`, `run-cases`, `merge` (a study's cases as
//!   JSON lines, run in shards with resume, merged back into the study's output);
//! * [`attractors`], [`basins`] — the coexisting attractors of a harmonic case and their
//!   basins (`gyro-sim attractors`, `basins`); [`continuation`] — periodic orbits followed
//!   in a parameter with their Floquet multipliers and bifurcations; [`csv_out`] — a
//!   study's `--out FILE.csv`;
//! * [`heading_sweep`] — the mean power against the waves' heading, for hulls with BEM
//!   data and prescribed platforms (`gyro-sim heading-sweep`);
//! * [`progress`] — the progress bar on stderr.
//!
//! [`parse`] and [`Invocation`] let another front end (the Python package) run the same
//! commands from an argument vector it builds, with the same checks.
//!
//! Every error is a [`CliError`]: [`CliError::Usage`] (exit 2: a flag's value, a spec
//! file, an output path) or [`CliError::Run`] (exit 1: the run itself failed). Clap's own
//! errors (unknown flags, missing values, unknown `--model` names, conflicts) exit 2
//! as clap prints them; `--help` and `--version` exit 0.

pub mod args;
pub mod attractors;
pub mod basins;
pub mod budget;
pub mod cases;
pub mod chirp_map;
pub mod continuation;
pub mod csv_out;
pub mod figures;
pub mod heading_sweep;
pub mod hydro;
pub mod optimize;
pub mod optimize_hull;
pub mod outputs;
pub mod power_map;
pub mod progress;
pub mod pto_law;
pub mod regime;
pub mod sea;
pub mod simulate;
pub mod simulate_hull;
pub mod simulate_tree;
pub mod study;
pub mod study_model;
pub mod sweep_pto;

use std::process::ExitCode;

use clap::parser::ValueSource;
use clap::{ArgMatches, CommandFactory, FromArgMatches, Parser, Subcommand};

/// Simulates the gyroscopic wave-energy harvester: a flywheel on a gimbal whose precession
/// angle ε drives a power take-off, on a platform in prescribed roll, pitch and yaw.
#[derive(Debug, Parser)]
#[command(name = "gyro-sim", version, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// One time-domain run: CSV of the trajectory, PNG plot, JSON summary.
    ///
    /// Integrates the precession equation (DOP853 by default) under harmonic or chirped
    /// platform motion and writes, as asked: the trajectory sampled every --dt-out
    /// (CSV, columns t,eps,eps_dot,power_w,roll,pitch,yaw,c_pto; angles in radians), a
    /// three-panel PNG (dε/dt, power, phase portrait), a one-object JSON summary on
    /// stdout. Without --out, --plot or --json it prints a short summary.
    Simulate(Box<simulate::SimulateArgs>),
    /// The steady state of one harmonic case: branches, rotation, power, Lyapunov exponent.
    ///
    /// From rest, --transient-periods forcing periods are discarded, the next
    /// --window-periods classified: the branch count of ε̇ at the pitch maxima (the
    /// response's period), that of the amplitudes ε̇_a, rotation (ε̇ never changes sign) or
    /// oscillation, the mean and largest absorbed power; the largest Lyapunov exponent
    /// with --model full. --json prints one object.
    Regime(Box<regime::RegimeArgs>),
    /// Sweeps the PTO damping over one harmonic case (fixed values, and a slow ramp).
    ///
    /// --steps values over --c-range, each the steady regime of `regime`, in parallel;
    /// with --ramp also one run with c_PTO rising linearly over --ramp-periods (the
    /// paper's Figs. 12–13) and its optimum beside the fixed values'.
    SweepPto(Box<sweep_pto::SweepPtoArgs>),
    /// Responses to up and down chirps for a list of amplitudes.
    ///
    /// One run of --duration s per amplitude and direction, the period swept over
    /// --period-range; per window of --window-cycles forcing cycles, the largest ε̇_a,
    /// the mean ε̄, the branch counts and rotation against the instantaneous frequency
    /// (the paper's Figs. 8–11).
    ChirpMap(Box<chirp_map::ChirpMapArgs>),
    /// The best mean power and optimal c_PTO over a grid of periods and amplitudes.
    ///
    /// One slow c_PTO ramp (0 → --c-max over --ramp-periods forcing periods) per case,
    /// its largest 24-period moving mean power (the paper's Fig. 14); --out writes CSV.
    PowerMap(Box<power_map::PowerMapArgs>),
    /// The coexisting attractors of one harmonic case and their basin fractions.
    ///
    /// From --samples quasi-random initial states (ε0, dε/dt0) over --eps0-range ×
    /// --eps-dot0-range, the steady state of `regime` (with the full model its periodic
    /// orbit converged by shooting), grouped into attractors: same period and ε̇_m cycle up
    /// to a cyclic shift at the 0.5 % rule, or chaotic ones whose ε̇_m ranges overlap. Each
    /// with its basin fraction, ε̇_m cycle, mean power, Floquet multipliers and Lyapunov
    /// exponent.
    Attractors(Box<attractors::AttractorsArgs>),
    /// The basins of attraction over a grid of initial states (PNG, CSV).
    ///
    /// The census of `attractors` from the centres of an --nx × --ny grid over
    /// --eps0-range × --eps-dot0-range: each cell labelled by the attractor it reaches.
    Basins(Box<basins::BasinsArgs>),
    /// Periodic orbits followed in c_PTO, the period or the pitch amplitude.
    ///
    /// The orbit a simulation at --from reaches (from rest, --from-state or the largest
    /// periodic basin), converged by shooting, continued to --to by pseudo-arclength
    /// steps: Floquet multipliers at every point; folds, period doublings, branch points
    /// and Neimark–Sacker points located; the period-doubled branches followed.
    Continuation(Box<continuation::ContinuationArgs>),
    /// Maximises the mean power of one harmonic case over design variables.
    ///
    /// Nelder–Mead over each --vary NAME:LO:HI (c_pto, k_pto, spin_rate, inertia_scale)
    /// within its bounds; each evaluation a run from rest, --transient-periods discarded
    /// and the mean power of --window-periods. Prints the optimum and the power at ± 5 %
    /// of each variable; --evaluations writes every evaluation as JSON lines.
    Optimize(Box<optimize::OptimizeArgs>),
    /// Regenerates the paper's figures (what `cargo xtask figures` runs).
    Figures(Box<figures::FiguresArgs>),
    /// Writes a study's cases as JSON lines, one independent case per line.
    ///
    /// `gyro-sim cases power-map [power-map's flags] > cases.jsonl`: each line carries a
    /// stable id (a hash of its parameters) and everything needed to run it alone with
    /// `run-cases`; `merge` puts the results back together (docs/cli.md §11).
    Cases(Box<cases::CasesArgs>),
    /// Runs the cases of a case list (or a shard of them), one result line per case.
    ///
    /// Appends one JSON line per finished case to --out, flushed at once; --shard K/N runs
    /// the cases whose id falls in shard K (default from SLURM_ARRAY_TASK_ID and
    /// SLURM_ARRAY_TASK_COUNT); --resume skips the ids already in --out.
    RunCases(Box<cases::RunCasesArgs>),
    /// Merges result files into the output of the unsharded study.
    ///
    /// Checks that every case of the study is there (naming the missing ids) and prints
    /// what the study's own command prints, provenance and timing aside.
    Merge(Box<cases::MergeArgs>),
    /// A hull's BEM data as the runs use it: radiation fit, natural periods, RAO.
    ///
    /// For a spec with [platform.hull.hydro]: per free rotation the rigid inertia, A∞ and
    /// C, the order, R² and poles of the radiation state-space fit, the natural period and
    /// the free-decay period of the linear Cummins model with the gyros locked, and the
    /// response amplitude operator at the data's periods of 3–20 s.
    Hydro(Box<hydro::HydroArgs>),
    /// Mean PTO power against the waves' heading (table, JSON, polar PNG).
    ///
    /// For a hull with BEM data, the sea of --waves turned to each of --headings; for a
    /// prescribed platform, the wave slope --pitch-deg split into pitch A cos β and roll
    /// −A sin β. One run from rest of --duration s per heading, in parallel, the mean over
    /// [--transient, --duration]; each unit's power beside the total.
    HeadingSweep(Box<heading_sweep::HeadingSweepArgs>),
}

/// Why a command failed.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: exit status 2.
    Usage(String),
    /// The run failed: exit status 1.
    Run(String),
}

impl CliError {
    /// A bad flag value: `FLAG: expected WHAT, found VALUE`.
    pub fn flag(flag: &str, expected: &str, found: &str) -> CliError {
        CliError::Usage(format!("{flag}: expected {expected}, found {found}"))
    }
}

/// Parses the command line, runs the command, reports errors; returns the exit status.
pub fn main() -> ExitCode {
    let parsed = Cli::command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m).map(|cli| (cli, m)));
    let cli = match parsed {
        Ok((cli, matches)) => {
            Invocation::set(Invocation {
                explicit: explicit_ids(&matches),
                command_line: None,
            });
            cli
        }
        Err(e) => {
            // Clap formats usage errors (exit 2) and --help/--version (exit 0) itself.
            let _ = e.print();
            return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
        }
    };
    // Temporary output files are removed on SIGINT, SIGTERM and SIGHUP (exit 130, 143,
    // 129); docs/cli.md, "Outputs are written safely".
    if let Err(e) = gyro_engine::output::install_cleanup_on_signals() {
        eprintln!("warning: temporary files would be left behind by a signal: {e}");
    }
    let result = match cli.command {
        Command::Simulate(a) => simulate::main(&a),
        Command::Regime(a) => regime::main(&a),
        Command::SweepPto(a) => sweep_pto::main(&a),
        Command::ChirpMap(a) => chirp_map::main(&a),
        Command::PowerMap(a) => power_map::main(&a),
        Command::Attractors(a) => attractors::main(&a),
        Command::Basins(a) => basins::main(&a),
        Command::Continuation(a) => continuation::main(&a),
        Command::Optimize(a) => optimize::main(&a),
        Command::Figures(a) => figures::main(&a),
        Command::Cases(a) => cases::cases_main(&a),
        Command::RunCases(a) => cases::run_cases_main(&a),
        Command::Merge(a) => cases::merge_main(&a),
        Command::Hydro(a) => hydro::main(&a),
        Command::HeadingSweep(a) => heading_sweep::main(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Usage(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(CliError::Run(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

/// What one command's checks need to know of how it was invoked, beyond its parsed
/// flags: which flags were given rather than defaulted (a prescribed amplitude on a free
/// platform rotation is an error only when asked for), and the command line to record
/// in the provenance.
///
/// Kept per thread, set before a command runs and read by its checks on the same
/// thread: the binary sets it once for its main thread; the Python package sets it on
/// the thread that runs each call, so that concurrent calls do not see each other's.
#[derive(Clone, Debug, Default)]
pub struct Invocation {
    /// The argument ids (`pitch_deg`) given on the command line.
    pub explicit: Vec<String>,
    /// The command line the provenance records; `None`: this process's own.
    pub command_line: Option<Vec<String>>,
}

thread_local! {
    static INVOCATION: std::cell::RefCell<Invocation> = std::cell::RefCell::default();
}

impl Invocation {
    /// Makes `inv` the current thread's invocation.
    pub fn set(inv: Invocation) {
        INVOCATION.with(|c| *c.borrow_mut() = inv);
    }

    /// Runs `f` with `inv` as the current thread's invocation, then restores the one
    /// before.
    pub fn scoped<R>(inv: Invocation, f: impl FnOnce() -> R) -> R {
        let before = INVOCATION.with(|c| std::mem::replace(&mut *c.borrow_mut(), inv));
        let r = f();
        INVOCATION.with(|c| *c.borrow_mut() = before);
        r
    }
}

/// The argument ids of the subcommand in `matches` that were given on the command line.
pub fn explicit_ids(matches: &ArgMatches) -> Vec<String> {
    let Some((_, mut sub)) = matches.subcommand() else {
        return Vec::new();
    };
    // `gyro-sim cases power-map …`: the flags are the innermost command's.
    while let Some((_, inner)) = sub.subcommand() {
        sub = inner;
    }
    sub.ids()
        .filter(|id| sub.value_source(id.as_str()) == Some(ValueSource::CommandLine))
        .map(|id| id.as_str().to_owned())
        .collect()
}

/// Whether the flag with argument id `id` (`pitch_deg`) was given on the command line
/// of the current [`Invocation`].
pub fn explicit(id: &str) -> bool {
    INVOCATION.with(|c| c.borrow().explicit.iter().any(|g| g == id))
}

/// The provenance of a result of the current [`Invocation`].
pub fn provenance(
    spec: gyro_engine::provenance::SpecSource,
    model: &'static str,
    flavour: &'static str,
) -> gyro_engine::provenance::Provenance {
    let mut p = gyro_engine::provenance::Provenance::of_this_process(spec, model, flavour);
    if let Some(line) = INVOCATION.with(|c| c.borrow().command_line.clone()) {
        p.command_line = line;
    }
    p
}

/// Parses `argv` (program name first) as the command line: the command, and the
/// [`Invocation`] to run it under (`command_line` is `argv`). Clap's errors as clap
/// reports them.
pub fn parse(argv: &[String]) -> Result<(Cli, Invocation), clap::Error> {
    let matches = match argv.get(1).and_then(|name| one_command(name)) {
        Some((name, augment)) => PARSERS.with(|parsers| {
            let mut parsers = parsers.borrow_mut();
            parsers
                .entry(name)
                .or_insert_with(|| {
                    clap::Command::new("gyro-sim").subcommand(augment(clap::Command::new(name)))
                })
                .try_get_matches_from_mut(argv)
        })?,
        None => Cli::command().try_get_matches_from(argv)?,
    };
    let cli = Cli::from_arg_matches(&matches)?;
    let inv = Invocation {
        explicit: explicit_ids(&matches),
        command_line: Some(argv.to_vec()),
    };
    Ok((cli, inv))
}

thread_local! {
    /// The parser of each run or study, built on its first use in the thread: building a
    /// command's flags costs more than a short run, and the Python package parses once
    /// per call. Only the command asked for is built.
    static PARSERS: std::cell::RefCell<std::collections::HashMap<&'static str, clap::Command>> =
        std::cell::RefCell::default();
}

/// Adds a command's flags to a clap command (`Args::augment_args`).
type AddFlags = fn(clap::Command) -> clap::Command;

/// The name and flags of the run or study `name` alone, as [`Cli`] has them.
fn one_command(name: &str) -> Option<(&'static str, AddFlags)> {
    use clap::Args;
    // Matched to a `'static` name: clap takes owned names only with its `string` feature.
    Some(match name {
        "simulate" => ("simulate", simulate::SimulateArgs::augment_args),
        "regime" => ("regime", regime::RegimeArgs::augment_args),
        "sweep-pto" => ("sweep-pto", sweep_pto::SweepPtoArgs::augment_args),
        "chirp-map" => ("chirp-map", chirp_map::ChirpMapArgs::augment_args),
        "power-map" => ("power-map", power_map::PowerMapArgs::augment_args),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argv(args: &[&str]) -> Vec<String> {
        std::iter::once("gyro-sim")
            .chain(args.iter().copied())
            .map(str::to_owned)
            .collect()
    }

    /// The thread's parser is reused: a call sees its own flags only, not a previous
    /// call's values or given flags, and its errors are its own.
    #[test]
    fn a_reused_parser_keeps_nothing_of_the_call_before() {
        let (cli, inv) = parse(&argv(&["simulate", "--pitch-deg=12", "--duration=3"])).unwrap();
        let Command::Simulate(a) = cli.command else {
            panic!("not simulate")
        };
        assert_eq!(a.duration.text, "3");
        assert!(inv.explicit.iter().any(|id| id == "pitch_deg"));

        let (cli, inv) = parse(&argv(&["simulate", "--roll-deg=2"])).unwrap();
        let Command::Simulate(b) = cli.command else {
            panic!("not simulate")
        };
        assert_eq!(b.duration.text, "140");
        assert!(inv.explicit.iter().any(|id| id == "roll_deg"));
        assert!(!inv.explicit.iter().any(|id| id == "pitch_deg"));
        // The same as a parser built afresh for this call.
        let fresh = Cli::command()
            .try_get_matches_from(argv(&["simulate", "--roll-deg=2"]))
            .unwrap();
        assert_eq!(inv.explicit, explicit_ids(&fresh));
        assert_eq!(
            inv.command_line.as_deref(),
            Some(&argv(&["simulate", "--roll-deg=2"])[..])
        );

        let e = parse(&argv(&["simulate", "--no-such-flag"])).unwrap_err();
        assert_eq!(e.kind(), clap::error::ErrorKind::UnknownArgument);
        let (cli, _) = parse(&argv(&["simulate"])).unwrap();
        assert!(matches!(cli.command, Command::Simulate(_)));
    }
}
