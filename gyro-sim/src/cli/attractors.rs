//! `gyro-sim attractors`: the coexisting attractors of one harmonic case and their basin
//! fractions (docs/cli.md §12).
//!
//! `--samples` initial states `[ε0, ε̇0]` spread quasi-randomly (a Halton sequence shifted
//! by `--seed`) over `--eps0-range` × `--eps-dot0-range`; from each, the steady state of
//! `regime` (the same transient, window and tolerances), its periodic orbit converged by
//! shooting with the full model; the states grouped into attractors
//! (`gyro_engine::studies::attractors`), each with its share of the starts, its ε̇_m
//! cycle, Floquet multipliers and Lyapunov exponent. The runs go in parallel and are
//! grouped in input order: the result does not depend on the thread count. `--plot` draws
//! the starts coloured by attractor and each attractor's phase portrait
//! (`gyro_plot::studies::attractors`).

use std::path::PathBuf;

use clap::Args;
use gyro_engine::periodic::Complex;
use gyro_engine::studies::{
    AttractorOptions, Census, Progress, RegimeOptions, SteadyState, attractors, census_from,
    converged_steady_state, quasi_random_states,
};
use serde::Serialize;

use super::CliError;
use super::args::{Num, Pair, damping, num, pair};
use super::budget;
use super::progress::CaseBar;
use super::regime::{Case, CaseArgs, CaseJson, SteadyJson};
use super::study::{
    PlotFile, ReportArgs, SteadyArgs, check_plot, emit, emit_json, power, sig, study_failed,
    to_json,
};
use gyro_plot::studies::attractors::{self as plot, Starts};
use gyro_plot::studies::{self, Labels};

/// The flags of `gyro-sim attractors`.
#[derive(Debug, Args)]
pub struct AttractorsArgs {
    #[command(flatten)]
    pub case: CensusArgs,

    /// Number of initial states (≥ 1).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 64,
        allow_hyphen_values = true
    )]
    pub samples: usize,

    /// The seed of the quasi-random sequence's offset (the same seed, the same states).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0,
        allow_hyphen_values = true
    )]
    pub seed: u64,

    /// Write a PNG (1600×1000): the initial states coloured by the attractor each reached,
    /// and each attractor's phase portrait; the name must end in .png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// The case and the starts of a census (shared by `attractors` and `basins`).
#[derive(Debug, Args)]
pub struct CensusArgs {
    #[command(flatten)]
    pub harmonic: CaseArgs,

    /// PTO damping c_PTO, N m s/rad, ≥ 0 [default: the spec's pto.damping].
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub c_pto: Option<Num>,

    /// The range of the initial angle ε0 (of the analysed coordinate), A:B rad with A < B
    /// [default: −π:π].
    #[arg(long, value_name = "A:B", value_parser = pair, allow_hyphen_values = true)]
    pub eps0_range: Option<Pair>,

    /// The range of the initial rate ε̇0, A:B rad/s with A < B [default: −3:3].
    #[arg(long, value_name = "A:B", value_parser = pair, allow_hyphen_values = true)]
    pub eps_dot0_range: Option<Pair>,

    #[command(flatten)]
    pub steady: SteadyArgs,
}

/// A checked census case: the harmonic case, its c_PTO and the ranges of the starts.
pub struct CensusCase {
    pub case: Case,
    pub c_pto: f64,
    pub eps0_range: (f64, f64),
    pub eps_dot0_range: (f64, f64),
}

/// `A:B` with A < B, both finite.
fn range(
    flag: &str,
    p: Option<&Pair>,
    default: (f64, f64),
    unit: &str,
) -> Result<(f64, f64), CliError> {
    let Some(p) = p else {
        return Ok(default);
    };
    if p.a.is_finite() && p.b.is_finite() && p.a < p.b {
        Ok((p.a, p.b))
    } else {
        Err(CliError::flag(
            flag,
            &format!("A:B with A < B ({unit})"),
            &p.text,
        ))
    }
}

impl CensusArgs {
    /// The flags' values checked (before the spec is read), then the case loaded.
    pub fn case(&self) -> Result<CensusCase, CliError> {
        let c_pto = self
            .c_pto
            .as_ref()
            .map(|n| damping("--c-pto", n))
            .transpose()?;
        let pi = std::f64::consts::PI;
        let eps0_range = range("--eps0-range", self.eps0_range.as_ref(), (-pi, pi), "rad")?;
        let eps_dot0_range = range(
            "--eps-dot0-range",
            self.eps_dot0_range.as_ref(),
            (-3.0, 3.0),
            "rad/s",
        )?;
        let case = Case::new(&self.harmonic, &self.steady, ("attractors", None))?;
        Ok(CensusCase {
            c_pto: c_pto.unwrap_or(case.spec_c_pto),
            case,
            eps0_range,
            eps_dot0_range,
        })
    }
}

impl CensusCase {
    /// Refuses a census of `runs` steady states (and as many Lyapunov runs, at most) that
    /// the study budget cannot do; `flag` names the count.
    pub fn check_work(&self, flag: &str, runs: u64) -> Result<(), CliError> {
        let o = &self.case.options;
        let period = self.case.excitation.period();
        let per_run = (o.transient_periods + o.window_periods + o.lyapunov_periods) as f64 * period;
        budget::study(flag, runs, per_run, period)
    }

    /// `full model, roll 0°, …, T = 3.33333 s, c_PTO = 0 N m s/rad`.
    pub fn describe(&self) -> String {
        format!(
            "{}, c_PTO = {} N m s/rad",
            self.case.describe(),
            sig(self.c_pto, 6)
        )
    }

    /// The starts' ranges in words.
    pub fn ranges_text(&self) -> String {
        let ((a, b), (c, d)) = (self.eps0_range, self.eps_dot0_range);
        format!(
            "ε0 in [{}, {}) rad, dε/dt0 in [{}, {}) rad/s",
            sig(a, 4),
            sig(b, 4),
            sig(c, 4),
            sig(d, 4)
        )
    }

    /// The plot's data from a census whose starts are `starts`.
    pub fn plot_data(
        &self,
        census: &Census,
        starts: Starts,
    ) -> Result<plot::AttractorsPlot, CliError> {
        plot::compute(
            &self.case.equations,
            &self.case.excitation,
            self.c_pto,
            &self.case.options,
            census,
            starts,
            (self.eps0_range, self.eps_dot0_range),
        )
        .map_err(|e| study_failed("--plot", e))
    }
}

/// What `attractors --json` and `basins --json` print before their own fields.
#[derive(Serialize)]
pub struct CensusJson<'a> {
    // A census refuses hulls: its `waves` is none.
    #[serde(flatten)]
    case: CaseJson<'a>,
    period_s: f64,
    c_pto: f64,
    eps0_range: [f64; 2],
    eps_dot0_range: [f64; 2],
    #[serde(flatten)]
    steady: SteadyJson,
}

impl<'a> CensusJson<'a> {
    /// The case's fields.
    pub fn of(c: &'a CensusCase) -> Self {
        CensusJson {
            case: c.case.json(),
            period_s: c.case.excitation.period(),
            c_pto: c.c_pto,
            eps0_range: [c.eps0_range.0, c.eps0_range.1],
            eps_dot0_range: [c.eps_dot0_range.0, c.eps_dot0_range.1],
            steady: c.case.steady_json(),
        }
    }
}

/// What `attractors --json` prints.
#[derive(Serialize)]
pub struct AttractorsJson<'a> {
    #[serde(flatten)]
    case: CensusJson<'a>,
    samples: usize,
    seed: u64,
    attractors: &'a [gyro_engine::studies::Attractor],
    provenance: &'a gyro_engine::provenance::Provenance,
}

/// One initial state's outcome: its steady state as the census sees it and its orbit's
/// Floquet multipliers (a case of `gyro-sim cases attractors`).
pub type Outcome = (SteadyState, Option<Vec<Complex>>);

/// A census's flags checked and its model loaded: what the command, the Python package
/// and the case lists share.
pub struct Prepared {
    /// The case and the ranges of the starts.
    pub census: CensusCase,
    /// `--samples`.
    pub samples: usize,
    /// `--seed`.
    pub seed: u64,
    /// The initial states, in order (one case each).
    pub states: Vec<[f64; 2]>,
}

/// Checks every flag and the work, loads the model (exit 2 on any failure, before
/// anything runs).
pub fn prepare(args: &AttractorsArgs) -> Result<Prepared, CliError> {
    budget::count("--samples", args.samples as u64, 1, "initial states")?;
    check_plot(args.plot.as_deref(), &[])?;
    let census = args.case.case()?;
    census.check_work("--samples", args.samples as u64)?;
    let mut p = Prepared {
        census,
        samples: args.samples,
        seed: args.seed,
        states: Vec::new(),
    };
    p.states = quasi_random_states(&p.options());
    Ok(p)
}

impl Prepared {
    fn options(&self) -> AttractorOptions {
        AttractorOptions {
            samples: self.samples,
            eps0_range: self.census.eps0_range,
            eps_dot0_range: self.census.eps_dot0_range,
            seed: self.seed,
            regime: self.census.case.options,
        }
    }

    /// The whole census, in parallel, ticking `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Census, CliError> {
        let c = &self.census;
        attractors(
            &c.case.equations,
            c.case.jacobian.as_ref(),
            &c.case.excitation,
            c.c_pto,
            &self.options(),
            progress,
        )
        .map_err(|e| study_failed("attractors", e))
    }

    /// The outcome from initial state `index` alone.
    pub fn outcome(&self, index: usize) -> Result<Outcome, CliError> {
        let c = &self.census;
        let opts = RegimeOptions {
            y0: self.states[index],
            ..c.case.options
        };
        converged_steady_state(
            &c.case.equations,
            c.case.jacobian.as_ref(),
            &c.case.excitation,
            c.c_pto,
            &opts,
        )
        .map_err(|e| study_failed("attractors", e))
    }

    /// The census from every initial state's outcome, in order: what [`run`](Self::run)
    /// finds.
    pub fn census_of(&self, outcomes: Vec<Outcome>) -> Result<Census, CliError> {
        let c = &self.census;
        census_from(
            &c.case.equations,
            c.case.jacobian.as_ref(),
            &c.case.excitation,
            c.c_pto,
            &self.states,
            &c.case.options,
            outcomes,
        )
        .map_err(|e| study_failed("attractors", e))
    }

    /// The JSON output of `census`.
    pub fn json<'a>(&'a self, census: &'a Census) -> AttractorsJson<'a> {
        AttractorsJson {
            case: CensusJson::of(&self.census),
            samples: self.samples,
            seed: self.seed,
            attractors: &census.attractors,
            provenance: &self.census.case.provenance,
        }
    }
}

/// What `gyro-sim attractors --json` prints for `args`, without writing anything.
pub fn json(args: &AttractorsArgs, progress: &dyn Progress) -> Result<String, CliError> {
    let prepared = prepare(args)?;
    let census = prepared.run(progress)?;
    to_json("attractors", &prepared.json(&census))
}

/// Runs the command.
pub fn main(args: &AttractorsArgs) -> Result<(), CliError> {
    let prepared = prepare(args)?;
    let c = &prepared.census;
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let bar = CaseBar::new(args.report.quiet, args.samples as u64, "attractors");
    let census = prepared.run(&bar);
    bar.finish();
    let census = census?;
    if let Some(plot) = plot {
        let starts = Starts::Samples {
            states: census.initial_states.clone(),
            labels: census.labels.clone(),
        };
        let data = c.plot_data(&census, starts)?;
        let labels = plot_labels(c, args, &census);
        plot.write(args.report.notes(), |p| {
            studies::attractors::render(p, &data, &labels)
        })?;
    }
    if args.report.json {
        return emit_json("attractors", &prepared.json(&census));
    }
    let head = format!(
        "gyro-sim attractors: {}; {} quasi-random starts (seed {}), {}",
        c.describe(),
        args.samples,
        args.seed,
        c.ranges_text()
    );
    emit(&census_lines(head, &census).join("\n"))
}

/// The plot's title and subtitle.
fn plot_labels(c: &CensusCase, args: &AttractorsArgs, census: &Census) -> Labels {
    Labels {
        title: format!("gyro-sim attractors: {}", c.describe()),
        subtitle: format!(
            "{} attractors from {} quasi-random initial states (seed {}), {}; each the steady \
             state after {} forcing periods, classified over {}",
            census.attractors.len(),
            args.samples,
            args.seed,
            c.ranges_text(),
            c.case.options.transient_periods,
            c.case.options.window_periods
        ),
    }
}

/// The text report: `head`, then a line per attractor.
pub fn census_lines(head: String, census: &Census) -> Vec<String> {
    let mut lines = vec![head];
    let total = census.initial_states.len();
    for (k, a) in census.attractors.iter().enumerate() {
        let lambda = a
            .lyapunov_per_s
            .map_or(String::new(), |l| format!(", λ = {} /s", sig(l, 3)));
        let mu = a.floquet_multipliers.as_ref().map_or(String::new(), |m| {
            format!(", |μ|max = {}", sig(m[0][0].hypot(m[0][1]), 3))
        });
        let strobe: Vec<String> = a.eps_dot_strobe.iter().map(|v| sig(*v, 4)).collect();
        let what = if a.branches.is_some() {
            "ε̇_m"
        } else {
            "ε̇_m range"
        };
        lines.push(format!(
            "  {} {:>6} ({} of {total})  {}, mean power {}{lambda}{mu}; {what} {} rad/s; from [{}, {}]",
            plot::name(k),
            plot::percent(a.basin_fraction),
            a.samples,
            a.words(),
            power(a.mean_power_w),
            strobe.join(", "),
            sig(a.initial_state[0], 4),
            sig(a.initial_state[1], 4),
        ));
    }
    lines
}
