//! Command-line parsing (clap derive), validation and dispatch.
//!
//! * [`args`] — the argument groups shared by the commands (spec and model, excitation,
//!   PTO, integrator) and their validation into library types;
//! * [`simulate`] — `gyro-sim simulate`;
//! * [`regime`], [`sweep_pto`], [`chirp_map`], [`power_map`] — the studies of the paper's
//!   Section 4 (`gyro-sim regime`, `sweep-pto`, `chirp-map`, `power-map`), over the
//!   library's `studies`; [`study`] — what they share (harmonic-case, steady-state and
//!   tolerance flags, value lists like `4:16:1`, the progress bar over cases);
//! * [`progress`] — the progress bar on stderr.
//!
//! Every error is a [`CliError`]: [`CliError::Usage`] (exit 2: a flag's value, a spec
//! file, an output path) or [`CliError::Run`] (exit 1: the run itself failed). Clap's own
//! errors (unknown flags, missing values, unknown `--model` names, conflicts) exit 2
//! as clap prints them; `--help` and `--version` exit 0.

pub mod args;
pub mod budget;
pub mod chirp_map;
pub mod figures;
pub mod hydro;
pub mod outputs;
pub mod power_map;
pub mod progress;
pub mod regime;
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
    /// Regenerates the paper's figures (what `cargo xtask figures` runs).
    Figures(Box<figures::FiguresArgs>),
    /// A hull's BEM data as the runs use it: radiation fit, natural periods, RAO.
    ///
    /// For a spec with [platform.hull.hydro]: per free rotation the rigid inertia, A∞ and
    /// C, the order, R² and poles of the radiation state-space fit, the natural period and
    /// the free-decay period of the linear Cummins model with the gyros locked, and the
    /// response amplitude operator at the data's periods of 3–20 s.
    Hydro(Box<hydro::HydroArgs>),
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
            record_explicit(&matches);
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
        Command::Figures(a) => figures::main(&a),
        Command::Hydro(a) => hydro::main(&a),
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

/// The flags (argument ids) the user gave on the command line, as opposed to defaults:
/// some checks depend on it (a prescribed amplitude on a free platform rotation is an
/// error only when asked for).
static EXPLICIT: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();

fn record_explicit(matches: &ArgMatches) {
    let Some((_, sub)) = matches.subcommand() else {
        return;
    };
    let given = sub
        .ids()
        .filter(|id| sub.value_source(id.as_str()) == Some(ValueSource::CommandLine))
        .map(|id| id.as_str().to_owned())
        .collect();
    let _ = EXPLICIT.set(given);
}

/// Whether the flag with argument id `id` (`pitch_deg`) was given on the command line.
pub fn explicit(id: &str) -> bool {
    EXPLICIT.get().is_some_and(|v| v.iter().any(|g| g == id))
}
