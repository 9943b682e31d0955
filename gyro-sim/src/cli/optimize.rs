//! `gyro-sim optimize`: the largest mean power of one harmonic case over chosen design
//! variables within bounds (docs/cli.md §12, docs/pto.md §3). The search is the engine's
//! ([`gyro_engine::studies::optimize`]); here the flags are checked into its case and
//! bounds, and the optimum, the robustness and every evaluation are reported. A hull
//! with BEM data is [`optimize_hull`](super::optimize_hull)'s.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use gyro_engine::equations::ModelKind;
use gyro_engine::output::TempFile;
use gyro_engine::pto::{Control, Pto, PtoLaw};
use gyro_engine::simulate::Integrator;
use gyro_engine::studies::{
    Bound, Objective, OptimizeCase, OptimizeOptions, OptimizeReport, Variable, optimize,
};
use serde::Serialize;

use super::CliError;
use super::args::{HarmonicArgs, Num, SpecArgs, damping, first_given, num};
use super::budget;
use super::pto_law::PtoLawArgs;
use super::sea::SeaCase;
use super::study::{
    PlotFile, ReportArgs, ToleranceArgs, check_output_path, check_plot, emit, power, sig,
};
use gyro_plot::studies::{self, Labels};

/// `--objective` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// The mean absorbed power of the window after the transient, from rest.
    MeanPower,
    /// The mean power, the orbit at least --margin-delta from the nearest bifurcation
    /// (continuation in c_PTO; the full model, the damper law).
    Margin,
    /// Σ basin fraction × mean power over the attractors of the `attractors` census at
    /// each point (--basin-samples initial states; the damper law).
    BasinWeighted,
    /// mean − κ·std of the mean power over --seeds irregular pitch records of the JONSWAP
    /// spectrum of --hs-deg and --tp (the transient and window in peak periods).
    Seeds,
}

/// The flags of `gyro-sim optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    pub spec: SpecArgs,

    #[command(flatten)]
    pub waves: HarmonicArgs,

    /// A variable and its bounds, `NAME:LO:HI` or `NAME:LO:HI:START`, repeatable; NAME is
    /// c_pto (N m s/rad), k_pto (N m/rad), spin_rate (rad/s, the flywheel's),
    /// inertia_scale (a factor on the flywheel's inertias), latch_hold (s, with --pto-law
    /// latching) or declutch_time (s, with --pto-law declutching) [START default: the
    /// middle].
    #[arg(long, value_name = "NAME:LO:HI[:START]", required = true)]
    pub vary: Vec<String>,

    /// A sea of weighted cases of pitch instead of the one harmonic case: a scatter
    /// diagram FILE.csv (columns amplitude_deg,period_s,probability) or a case list
    /// FILE.json; the objective is then Σ p_i P_i / Σ p_i (`mean-power` only).
    #[arg(long, value_name = "FILE")]
    pub sea: Option<PathBuf>,

    /// What to maximise.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::MeanPower)]
    pub objective: ObjectiveArg,

    /// The least distance δ in c_PTO from the nearest bifurcation, N m s/rad, > 0
    /// (`--objective margin`, where it is required).
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub margin_delta: Option<Num>,

    /// The census's initial states per evaluation (`--objective basin-weighted`; ≥ 1)
    /// [default: 64, as `attractors --samples`].
    #[arg(long, value_name = "N")]
    pub basin_samples: Option<usize>,

    /// The seed of the census's quasi-random initial states (`--objective basin-weighted`)
    /// [default: 0, as `attractors --seed`].
    #[arg(long, value_name = "N")]
    pub basin_seed: Option<u64>,

    /// The pitch spectrum's significant amplitude H_s = 4√m0, degrees, > 0 (`--objective
    /// seeds`, where it is required).
    #[arg(long, value_name = "DEG", value_parser = num, allow_hyphen_values = true)]
    pub hs_deg: Option<Num>,

    /// The spectrum's peak period T_p, s (`--objective seeds`, where it is required; for a
    /// hull with BEM data, JONSWAP's) [hull default: 8].
    #[arg(long, value_name = "T", value_parser = num, allow_hyphen_values = true)]
    pub tp: Option<Num>,

    /// The spectrum's peak enhancement γ ≥ 1 (`--objective seeds`, or a hull's JONSWAP:
    /// 1–20) [default: 3.3].
    #[arg(long, value_name = "G", value_parser = num, allow_hyphen_values = true)]
    pub gamma: Option<Num>,

    /// For a hull with BEM data: the sea, `regular` (--wave-height, --period, --heading)
    /// or `jonswap` (--hs, --tp, --gamma, --heading, --spreading, --seed, --components)
    /// [default: regular].
    #[arg(long = "waves", value_name = "KIND", value_parser = ["regular", "jonswap"])]
    pub hull_waves: Option<String>,

    /// A hull's regular waves: the height H, crest to trough, m [default: 1].
    #[arg(long, value_name = "H", value_parser = num, allow_hyphen_values = true)]
    pub wave_height: Option<Num>,

    /// A hull's waves: the heading β, degrees (the direction they travel in, from the
    /// hull's x axis towards y) [default: 0].
    #[arg(long, value_name = "DEG", value_parser = num, allow_hyphen_values = true)]
    pub heading: Option<Num>,

    /// A hull's JONSWAP: the significant height H_s, m [default: 2].
    #[arg(long, value_name = "H", value_parser = num, allow_hyphen_values = true)]
    pub hs: Option<Num>,

    /// A hull's JONSWAP: the cos-2s spreading exponent s > 0 [default: long-crested].
    #[arg(long, value_name = "S", value_parser = num, allow_hyphen_values = true)]
    pub spreading: Option<Num>,

    /// A hull's JONSWAP: the seed of phases, bin jitter and directions [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,

    /// A hull's JONSWAP: the number of components, 1–10,000 [default: 200].
    #[arg(long, value_name = "K")]
    pub components: Option<usize>,

    /// Irregular records per evaluation, from 2 to 1000 (`--objective seeds`) [default: 8].
    #[arg(long, value_name = "N")]
    pub seeds: Option<usize>,

    /// The first record's seed; the others follow it (`--objective seeds`) [default: 1].
    #[arg(long, value_name = "S")]
    pub first_seed: Option<u64>,

    /// κ ≥ 0: the objective is mean − κ·std over the records (`--objective seeds`)
    /// [default: 1].
    #[arg(long, value_name = "K", value_parser = num, allow_hyphen_values = true)]
    pub kappa: Option<Num>,

    /// c_PTO where it is not varied, N m s/rad, ≥ 0 [default: the spec's pto.damping].
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub c_pto: Option<Num>,

    #[command(flatten)]
    pub pto_law: PtoLawArgs,

    /// Forcing periods integrated from rest and discarded before each window.
    #[arg(long, value_name = "N", default_value_t = 60)]
    pub transient_periods: usize,

    /// Forcing periods whose mean power is the objective (24: the paper's average).
    #[arg(long, value_name = "N", default_value_t = 24)]
    pub window_periods: usize,

    /// Before the simplex, evaluate the middle of the bounds and N Halton points of them,
    /// and start from the best (0–1000; not with a START in --vary): Nelder–Mead from the
    /// middle can stall on a plateau where the gyro hardly moves.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub scan: usize,

    /// Most Nelder–Mead iterations (≥ 1).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub max_iters: u64,

    /// Stop when the simplex's mean powers spread (standard deviation) less than this
    /// fraction of the starting point's (> 0).
    #[arg(long, value_name = "F", default_value = "1e-10", value_parser = num, allow_hyphen_values = true)]
    pub tolerance: Num,

    #[command(flatten)]
    pub tolerances: ToleranceArgs,

    /// Write every evaluation as JSON lines (index, x, mean_power_w, clamped, error),
    /// under a temporary name renamed when complete.
    #[arg(long, value_name = "FILE.jsonl")]
    pub evaluations: Option<PathBuf>,

    /// Draw the search's convergence into a PNG: every evaluation's power and the best so
    /// far, each variable's path within its bounds.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,

    #[command(flatten)]
    pub report: ReportArgs,
}

/// Checks one `--vary`.
pub(super) fn parse_vary(text: &str) -> Result<(Bound, Option<f64>), CliError> {
    let bad = |why: &str| {
        CliError::flag(
            "--vary",
            &format!("NAME:LO:HI[:START] {why}"),
            &format!("`{text}`"),
        )
    };
    let parts: Vec<&str> = text.split(':').collect();
    if !(3..=4).contains(&parts.len()) {
        return Err(bad("(three or four fields)"));
    }
    let Some(variable) = Variable::from_name(parts[0]) else {
        return Err(bad(&format!(
            "with NAME one of {}",
            Variable::NAMES.join(", ")
        )));
    };
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let (Some(lo), Some(hi)) = (number(parts[1]), number(parts[2])) else {
        return Err(bad("with finite numbers LO and HI"));
    };
    if lo >= hi {
        return Err(bad("with LO < HI"));
    }
    let positive_only = !matches!(variable, Variable::KPto);
    if positive_only && (lo < 0.0 || (variable != Variable::CPto && lo <= 0.0)) {
        return Err(bad(&format!(
            "with LO {} for {}",
            if variable == Variable::CPto {
                "≥ 0"
            } else {
                "> 0"
            },
            variable.name()
        )));
    }
    let start = match parts.get(3) {
        None => None,
        Some(s) => match number(s) {
            Some(x) if (lo..=hi).contains(&x) => Some(x),
            _ => return Err(bad("with START a number within [LO, HI]")),
        },
    };
    Ok((Bound { variable, lo, hi }, start))
}

/// The objective of the flags: `margin` needs its δ, the full model and no k_pto;
/// `basin-weighted` no k_pto; each one's flags only with it.
fn objective(args: &OptimizeArgs, bounds: &[Bound]) -> Result<Objective, CliError> {
    if args.objective != ObjectiveArg::BasinWeighted
        && let Some(flag) = first_given([
            ("--basin-samples", args.basin_samples.is_some()),
            ("--basin-seed", args.basin_seed.is_some()),
        ])
    {
        return Err(CliError::flag(
            flag,
            "--objective basin-weighted",
            &format!("--objective {}", objective_name(args.objective)),
        ));
    }
    if args.objective != ObjectiveArg::Seeds
        && let Some(flag) = first_given(seeds_flags(args))
    {
        return Err(CliError::flag(
            flag,
            "--objective seeds",
            &format!("--objective {}", objective_name(args.objective)),
        ));
    }
    match args.objective {
        ObjectiveArg::Seeds => {
            if args.margin_delta.is_some() {
                return Err(CliError::flag(
                    "--margin-delta",
                    "--objective margin",
                    "--objective seeds",
                ));
            }
            seeds_objective(args)
        }
        ObjectiveArg::MeanPower => match &args.margin_delta {
            Some(_) => Err(CliError::flag(
                "--margin-delta",
                "--objective margin",
                "--objective mean-power",
            )),
            None => Ok(Objective::MeanPower),
        },
        ObjectiveArg::Margin => {
            let Some(n) = &args.margin_delta else {
                return Err(CliError::Usage(
                    "--margin-delta: expected a distance with --objective margin, found none"
                        .to_owned(),
                ));
            };
            if !(n.value.is_finite() && n.value > 0.0) {
                return Err(CliError::flag(
                    "--margin-delta",
                    "a distance > 0 (N m s/rad)",
                    &n.text,
                ));
            }
            if args.spec.model != ModelKind::Full {
                return Err(CliError::Usage(format!(
                    "--objective margin: expected --model full (the continuation needs its \
                     Jacobian), found --model {}",
                    args.spec.model.name()
                )));
            }
            if bounds.iter().any(|b| b.variable == Variable::KPto) {
                return Err(CliError::Usage(
                    "--vary: expected no k_pto with --objective margin (the continuation knows \
                     c_PTO only), found k_pto"
                        .to_owned(),
                ));
            }
            Ok(Objective::Margin { delta: n.value })
        }
        ObjectiveArg::BasinWeighted => {
            if args.margin_delta.is_some() {
                return Err(CliError::flag(
                    "--margin-delta",
                    "--objective margin",
                    "--objective basin-weighted",
                ));
            }
            if bounds.iter().any(|b| b.variable == Variable::KPto) {
                return Err(CliError::Usage(
                    "--vary: expected no k_pto with --objective basin-weighted (the census \
                     runs the damper), found k_pto"
                        .to_owned(),
                ));
            }
            let samples = args.basin_samples.unwrap_or(64);
            if samples == 0 {
                return Err(CliError::flag(
                    "--basin-samples",
                    "at least 1 initial state",
                    "0",
                ));
            }
            Ok(Objective::BasinWeighted {
                samples,
                seed: args.basin_seed.unwrap_or(0),
            })
        }
    }
}

fn objective_name(o: ObjectiveArg) -> &'static str {
    match o {
        ObjectiveArg::MeanPower => "mean-power",
        ObjectiveArg::Margin => "margin",
        ObjectiveArg::BasinWeighted => "basin-weighted",
        ObjectiveArg::Seeds => "seeds",
    }
}

/// The flags of `--objective seeds` (each refused without it).
fn seeds_flags(args: &OptimizeArgs) -> [(&'static str, bool); 6] {
    [
        ("--hs-deg", args.hs_deg.is_some()),
        ("--tp", args.tp.is_some()),
        ("--gamma", args.gamma.is_some()),
        ("--seeds", args.seeds.is_some()),
        ("--first-seed", args.first_seed.is_some()),
        ("--kappa", args.kappa.is_some()),
    ]
}

/// The `seeds` objective of the flags: the spectrum of --hs-deg, --tp and --gamma
/// (checked by the engine's spectrum, whose message names the field), the records and κ;
/// the harmonic flags refused.
fn seeds_objective(args: &OptimizeArgs) -> Result<Objective, CliError> {
    use gyro_engine::excitation::{Irregular, Jonswap};
    refuse_harmonic_flags(
        "--objective seeds (the spectrum of --hs-deg and --tp gives the motion)",
    )?;
    let required = |flag: &str, n: &Option<Num>| {
        n.clone().ok_or_else(|| {
            CliError::Usage(format!(
                "{flag}: expected a value with --objective seeds, found none"
            ))
        })
    };
    let hs = required("--hs-deg", &args.hs_deg)?;
    if !(hs.value.is_finite() && hs.value > 0.0 && hs.value <= 90.0) {
        return Err(CliError::flag(
            "--hs-deg",
            "an amplitude in degrees in (0, 90]",
            &hs.text,
        ));
    }
    let tp = required("--tp", &args.tp)?;
    let tp_value = super::budget::period("--tp", tp.value, &tp.text)?;
    let gamma = match &args.gamma {
        Some(g) if !(g.value.is_finite() && g.value >= 1.0) => {
            return Err(CliError::flag("--gamma", "a peak enhancement ≥ 1", &g.text));
        }
        Some(g) => g.value,
        None => 3.3,
    };
    let (seeds, kappa) = seed_records(args)?;
    let spectrum = Jonswap {
        hs: hs.value.to_radians(),
        tp: tp_value,
        gamma,
        seed: args.first_seed.unwrap_or(1),
        ..Jonswap::default()
    };
    Irregular::jonswap(spectrum).map_err(|e| CliError::Usage(format!("--hs-deg/--tp: {e}")))?;
    Ok(Objective::Seeds {
        spectrum,
        seeds,
        kappa,
    })
}

/// Everything checked, ready to run.
pub struct Prepared {
    case: OptimizeCase,
    bounds: Vec<Bound>,
    start: Option<Vec<f64>>,
    options: OptimizeOptions,
    amplitude_deg: [f64; 3],
    /// The sea's cases as read (`--sea`), empty for one harmonic case.
    sea: Vec<SeaCase>,
    provenance: gyro_engine::provenance::Provenance,
}

/// A usage error naming the first harmonic flag given explicitly, which `with` replaces.
/// `--seeds` (how many irregular records, 8 by default) and `--kappa` (the weight of
/// their spread, 1 by default) of the `seeds` objective, checked.
pub(super) fn seed_records(args: &OptimizeArgs) -> Result<(usize, f64), CliError> {
    let seeds = args.seeds.unwrap_or(8);
    if !(2..=1000).contains(&seeds) {
        return Err(CliError::flag(
            "--seeds",
            "from 2 to 1000 records",
            &seeds.to_string(),
        ));
    }
    let kappa = match &args.kappa {
        Some(k) if !(k.value.is_finite() && k.value >= 0.0) => {
            return Err(CliError::flag("--kappa", "a weight ≥ 0", &k.text));
        }
        Some(k) => k.value,
        None => 1.0,
    };
    Ok((seeds, kappa))
}

fn refuse_harmonic_flags(with: &str) -> Result<(), CliError> {
    match ["roll_deg", "pitch_deg", "yaw_deg", "period"]
        .into_iter()
        .find(|id| super::explicit(id))
    {
        Some(id) => Err(CliError::Usage(format!(
            "--{}: expected nothing with {with}, found a value",
            id.replace('_', "-")
        ))),
        None => Ok(()),
    }
}

/// The sea of `--sea` (none without it): only with `mean-power`, and instead of the
/// harmonic flags. The excitation is then the sea's first case.
fn sea(args: &OptimizeArgs) -> Result<Vec<SeaCase>, CliError> {
    let Some(path) = &args.sea else {
        return Ok(Vec::new());
    };
    if args.objective != ObjectiveArg::MeanPower {
        return Err(CliError::flag(
            "--sea",
            "--objective mean-power (a sea's cases are not followed by continuation or \
             a census)",
            &format!("--objective {}", objective_name(args.objective)),
        ));
    }
    refuse_harmonic_flags("--sea (its cases give the amplitudes and periods)")?;
    super::sea::read(path)
}

/// The law's flags with a placeholder for each parameter a `--vary` sets (k_pto,
/// latch_hold, declutch_time): its value is the variable's at every evaluation, so the law
/// does not also ask for it.
pub(super) fn law_with_varied(law: &PtoLawArgs, bounds: &[Bound]) -> PtoLawArgs {
    let mut law = law.clone();
    let placeholder = |b: &Bound| {
        Some(Num {
            value: 0.5 * (b.lo + b.hi),
            text: "(varied)".to_owned(),
        })
    };
    use super::pto_law::LawArg;
    let named = law.pto_law;
    for b in bounds {
        let slot = match (b.variable, named) {
            (Variable::KPto, Some(LawArg::SpringDamper | LawArg::Saturated | LawArg::Rated)) => {
                &mut law.k_pto
            }
            (Variable::LatchHold, Some(LawArg::Latching)) => &mut law.latch_hold,
            (Variable::DeclutchTime, Some(LawArg::Declutching)) => &mut law.declutch_time,
            _ => continue,
        };
        if slot.is_none() {
            *slot = placeholder(b);
        }
    }
    law
}

/// Every `--vary`, checked: the bounds and each one's START.
pub(super) fn vary_bounds(args: &OptimizeArgs) -> Result<(Vec<Bound>, Vec<Option<f64>>), CliError> {
    let mut bounds = Vec::new();
    let mut starts = Vec::new();
    for text in &args.vary {
        let (b, s) = parse_vary(text)?;
        if bounds.iter().any(|o: &Bound| o.variable == b.variable) {
            return Err(CliError::flag(
                "--vary",
                "each variable at most once",
                &format!("{} twice", b.variable.name()),
            ));
        }
        bounds.push(b);
        starts.push(s);
    }
    Ok((bounds, starts))
}

/// The search's flags, checked: the window, the iterations, the tolerance and the output
/// paths; returns the tolerance.
pub(super) fn search_flags(args: &OptimizeArgs) -> Result<f64, CliError> {
    if args.window_periods == 0 {
        return Err(CliError::flag("--window-periods", "at least 1", "0"));
    }
    if args.max_iters == 0 {
        return Err(CliError::flag("--max-iters", "at least 1", "0"));
    }
    let tolerance = args.tolerance.value;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(CliError::flag(
            "--tolerance",
            "a fraction > 0",
            &args.tolerance.text,
        ));
    }
    if let Some(p) = &args.evaluations {
        check_output_path("--evaluations", p)?;
    }
    check_plot(
        args.plot.as_deref(),
        &[("--evaluations", args.evaluations.as_deref())],
    )?;
    Ok(tolerance)
}

/// The search's start: `--scan` checked (at most 1000, not with a START), the START of
/// each `--vary` (the middle of the others' bounds), `None` when no START is given.
pub(super) fn search_start(
    args: &OptimizeArgs,
    bounds: &[Bound],
    starts: &[Option<f64>],
) -> Result<Option<Vec<f64>>, CliError> {
    if args.scan > 1000 {
        return Err(CliError::flag(
            "--scan",
            "from 0 to 1000 points",
            &args.scan.to_string(),
        ));
    }
    if args.scan > 0
        && let Some(text) = args.vary.iter().zip(starts).find_map(|(t, s)| s.map(|_| t))
    {
        return Err(CliError::flag(
            "--scan",
            "no START in --vary (the scan chooses the start)",
            &format!("--vary {text}"),
        ));
    }
    Ok(if starts.iter().any(Option::is_some) {
        Some(
            bounds
                .iter()
                .zip(starts)
                .map(|(b, s)| s.unwrap_or(0.5 * (b.lo + b.hi)))
                .collect(),
        )
    } else {
        None
    })
}

/// The hull-only wave flags (`--waves` … `--components`) given on a spec without BEM
/// data: exit 2 naming the first.
fn refuse_hull_flags(args: &OptimizeArgs, origin: &str) -> Result<(), CliError> {
    let given = first_given([
        ("--waves", args.hull_waves.is_some()),
        ("--wave-height", args.wave_height.is_some()),
        ("--heading", args.heading.is_some()),
        ("--hs", args.hs.is_some()),
        ("--spreading", args.spreading.is_some()),
        ("--seed", args.seed.is_some()),
        ("--components", args.components.is_some()),
    ]);
    match given {
        Some(flag) => Err(CliError::Usage(format!(
            "{flag}: expected a hull with BEM data ([platform.hull.hydro]), found {origin}, \
             whose platform motion is prescribed (--roll-deg, --pitch-deg, --yaw-deg, --period)"
        ))),
        None => Ok(()),
    }
}

/// Checks the flags, reads the spec and loads the model.
pub fn prepare(args: &OptimizeArgs) -> Result<Prepared, CliError> {
    let (bounds, starts) = vary_bounds(args)?;
    let c_pto = args
        .c_pto
        .as_ref()
        .map(|n| damping("--c-pto", n))
        .transpose()?;
    let control = law_with_varied(&args.pto_law, &bounds).validate()?;
    let (rtol, atol) = args.tolerances.values()?;
    let tolerance = search_flags(args)?;
    let objective = objective(args, &bounds)?;
    let sea = sea(args)?;
    let (excitation, amplitude_deg) = match sea.first() {
        Some(first) => (first.state().excitation, [0.0, first.amplitude_deg, 0.0]),
        None => args.waves.build()?,
    };
    let periods: Vec<f64> = match (&objective, sea.is_empty()) {
        // The transient and window in peak periods, steps at the shortest component's.
        (Objective::Seeds { spectrum, .. }, _) => vec![spectrum.tp],
        (_, true) => vec![excitation.period()],
        (_, false) => sea.iter().map(|c| c.period_s).collect(),
    };
    let max = gyro_engine::integrate::Options::default().max_steps;
    for period in periods {
        let span = (args.transient_periods as f64 + args.window_periods as f64) * period;
        let shortest = match objective {
            Objective::Seeds { spectrum, .. } => period / spectrum.omega_max_factor,
            _ => period,
        };
        budget::run_span(
            "--period (or a --sea case, or --tp) with --transient-periods and --window-periods",
            span,
            shortest,
            max,
        )?;
    }
    let read = args.spec.read()?;
    refuse_hull_flags(args, &read.origin)?;
    let loaded = read.clone().one_coordinate(args.spec.model)?;
    let control = control.or(Control::from_spec(loaded.gimbal.control.as_ref()));
    let pto = Pto::new(
        PtoLaw::Constant(c_pto.unwrap_or(loaded.gimbal.damping)),
        control,
    );
    let case = OptimizeCase {
        spec: read.spec,
        origin: read.origin,
        kind: args.spec.model,
        excitation,
        pto,
        transient_periods: args.transient_periods,
        window_periods: args.window_periods,
        integrator: Integrator::dop853(rtol, atol),
        objective,
        sea: sea.iter().map(SeaCase::state).collect(),
    };
    if matches!(case.pto.control, Control::Coulomb { .. })
        && bounds.iter().any(|b| b.variable == Variable::KPto)
    {
        return Err(CliError::Usage(
            "--vary: expected no k_pto with --pto-law coulomb (the law has no spring), found k_pto"
                .to_owned(),
        ));
    }
    for (variable, law) in [
        (Variable::LatchHold, "latching"),
        (Variable::DeclutchTime, "declutching"),
    ] {
        if bounds.iter().any(|b| b.variable == variable) && case.pto.control.name() != law {
            return Err(CliError::Usage(format!(
                "--vary: expected {} only with --pto-law {law} (its hold time), found --pto-law {}",
                variable.name(),
                case.pto.control.name()
            )));
        }
    }
    if matches!(objective, Objective::Margin { .. }) && !case.pto.is_damper() {
        return Err(CliError::Usage(format!(
            "--objective margin: expected the damper law (the continuation knows c_PTO only), \
             found --pto-law {}",
            case.pto.control.name()
        )));
    }
    if matches!(objective, Objective::BasinWeighted { .. }) && !case.pto.is_damper() {
        return Err(CliError::Usage(format!(
            "--objective basin-weighted: expected the damper law (the census runs the damper), \
             found --pto-law {}",
            case.pto.control.name()
        )));
    }
    if !case.has_flywheel()
        && let Some(b) = bounds
            .iter()
            .find(|b| matches!(b.variable, Variable::SpinRate | Variable::InertiaScale))
    {
        return Err(CliError::Usage(format!(
            "--vary: expected a spec with a spinning body for {}, found {}, with none",
            b.variable.name(),
            case.origin
        )));
    }
    let start = search_start(args, &bounds, &starts)?;
    Ok(Prepared {
        provenance: loaded.provenance(),
        case,
        bounds,
        start,
        options: OptimizeOptions {
            max_iters: args.max_iters,
            tolerance,
            scan: args.scan,
            ..OptimizeOptions::default()
        },
        amplitude_deg,
        sea,
    })
}

impl Prepared {
    /// Runs the search.
    pub fn run(&self) -> Result<OptimizeReport, CliError> {
        optimize(
            &self.case,
            &self.bounds,
            self.start.as_deref(),
            &self.options,
        )
        .map_err(|e| CliError::Run(format!("optimize: {e}")))
    }
}

/// `gyro-sim optimize --json`: the case and the report, the evaluations counted (they go
/// to `--evaluations`).
#[derive(Serialize)]
struct OptimizeJson<'a> {
    model: &'static str,
    spec: &'a str,
    /// The harmonic case (absent with a sea).
    #[serde(skip_serializing_if = "Option::is_none")]
    amplitude_deg: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    period_s: Option<f64>,
    /// The sea's weighted cases (with `--sea`).
    #[serde(skip_serializing_if = "<[SeaCase]>::is_empty")]
    sea: &'a [SeaCase],
    /// The sea state of `seeds`.
    #[serde(skip_serializing_if = "Option::is_none")]
    spectrum: Option<SpectrumJson>,
    objective: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    margin_delta: Option<f64>,
    /// The census's initial states per evaluation (with `basin-weighted`).
    #[serde(skip_serializing_if = "Option::is_none")]
    basin_samples: Option<usize>,
    /// The optimum's nearest bifurcation's distance in c_PTO (with `margin`).
    #[serde(skip_serializing_if = "Option::is_none")]
    margin: Option<f64>,
    law: &'static str,
    transient_periods: usize,
    window_periods: usize,
    variables: &'a [&'static str],
    bounds: &'a [[f64; 2]],
    start: &'a [f64],
    optimum: &'a [f64],
    mean_power_w: f64,
    iterations: u64,
    evaluations: usize,
    termination: &'a str,
    robustness: &'a [gyro_engine::studies::Robustness],
    provenance: &'a gyro_engine::provenance::Provenance,
}

/// The sea state of `--objective seeds`.
#[derive(Serialize)]
struct SpectrumJson {
    hs_deg: f64,
    tp_s: f64,
    gamma: f64,
    components: usize,
    first_seed: u64,
    seeds: usize,
    kappa: f64,
}

/// The law the search ran: a varied k_PTO makes the damper a spring–damper.
fn law_name(p: &Prepared) -> &'static str {
    let control = p.case.pto.control;
    if p.bounds.iter().any(|b| b.variable == Variable::KPto) {
        control.with_stiffness(1.0).name()
    } else {
        control.name()
    }
}

fn report_json<'a>(p: &'a Prepared, r: &'a OptimizeReport) -> OptimizeJson<'a> {
    let harmonic = p.sea.is_empty() && !matches!(p.case.objective, Objective::Seeds { .. });
    OptimizeJson {
        model: p.case.kind.name(),
        spec: &p.case.origin,
        amplitude_deg: harmonic.then_some(p.amplitude_deg),
        period_s: harmonic.then(|| p.case.excitation.period()),
        sea: &p.sea,
        spectrum: match p.case.objective {
            Objective::Seeds {
                spectrum,
                seeds,
                kappa,
            } => Some(SpectrumJson {
                hs_deg: spectrum.hs.to_degrees(),
                tp_s: spectrum.tp,
                gamma: spectrum.gamma,
                components: spectrum.components,
                first_seed: spectrum.seed,
                seeds,
                kappa,
            }),
            _ => None,
        },
        objective: p.case.objective.name(),
        margin_delta: match p.case.objective {
            Objective::Margin { delta } => Some(delta),
            _ => None,
        },
        basin_samples: match p.case.objective {
            Objective::BasinWeighted { samples, .. } => Some(samples),
            _ => None,
        },
        margin: r.margin,
        law: law_name(p),
        transient_periods: p.case.transient_periods,
        window_periods: p.case.window_periods,
        variables: &r.variables,
        bounds: &r.bounds,
        start: &r.start,
        optimum: &r.optimum,
        mean_power_w: r.mean_power_w,
        iterations: r.iterations,
        evaluations: r.evaluations.len(),
        termination: &r.termination,
        robustness: &r.robustness,
        provenance: &p.provenance,
    }
}

/// What `gyro-sim optimize --json` prints for `args` (no `--evaluations` written).
pub fn json(args: &OptimizeArgs) -> Result<String, CliError> {
    if let Some(read) = super::optimize_hull::hull_spec(args)? {
        return super::optimize_hull::json(args, read);
    }
    let p = prepare(args)?;
    let r = p.run()?;
    if let Some(why) = &r.failed {
        return Err(CliError::Run(format!(
            "optimize: the search stopped: {why}"
        )));
    }
    super::study::to_json("optimize", &report_json(&p, &r))
}

/// Runs the command.
pub fn main(args: &OptimizeArgs) -> Result<(), CliError> {
    if let Some(read) = super::optimize_hull::hull_spec(args)? {
        return super::optimize_hull::main(args, read);
    }
    let p = prepare(args)?;
    report(
        args,
        || p.run(),
        |r| {
            Ok((
                super::study::to_json("optimize", &report_json(&p, r))?,
                human(&p, r),
                plot_labels(&p, r),
            ))
        },
    )
}

/// Runs a prepared search (`run`) and writes its outputs: the convergence plot,
/// `--evaluations`, then `--json` or the human text of `outputs` (the JSON text, the
/// human text, the plot's labels).
pub(super) fn report(
    args: &OptimizeArgs,
    run: impl FnOnce() -> Result<OptimizeReport, CliError>,
    outputs: impl Fn(&OptimizeReport) -> Result<(String, String, Labels), CliError>,
) -> Result<(), CliError> {
    // Claimed before the search, so that an unwritable directory is reported now.
    let evaluations = match &args.evaluations {
        Some(path) => Some(TempFile::new(path, "").map_err(|e| {
            CliError::Usage(format!(
                "--evaluations: cannot write {}: {e}",
                path.display()
            ))
        })?),
        None => None,
    };
    let plot = PlotFile::claim(args.plot.as_deref())?;
    let r = run()?;
    let (json, text, labels) = outputs(&r)?;
    if let Some(plot) = plot {
        let data = studies::optimize::compute(&r);
        plot.write(args.report.notes(), |path| {
            studies::optimize::render(path, &data, &labels)
        })?;
    }
    let written = args.evaluations.as_deref().map(|p| p.display().to_string());
    if let Some(temp) = evaluations {
        write_evaluations(temp, &r)?;
        if args.report.notes() {
            eprintln!(
                "wrote {} evaluations to {}",
                r.evaluations.len(),
                written.as_deref().unwrap_or("")
            );
        }
    }
    if let Some(why) = &r.failed {
        let kept = written.map_or(String::new(), |w| {
            format!(" (its {} evaluations are in {w})", r.evaluations.len())
        });
        return Err(CliError::Run(format!(
            "optimize: the search stopped: {why}{kept}"
        )));
    }
    if args.report.json {
        emit(&json)
    } else {
        emit(&text)
    }
}

/// Every evaluation, one JSON object per line, renamed into place when complete.
pub(super) fn write_evaluations(temp: TempFile, r: &OptimizeReport) -> Result<(), CliError> {
    let path: PathBuf = temp.final_path().to_path_buf();
    let failed = |e: std::io::Error| {
        CliError::Run(format!(
            "--evaluations: writing {} failed: {e}",
            path.display()
        ))
    };
    let mut f = temp.create().map_err(failed)?;
    for e in &r.evaluations {
        let line = serde_json::to_string(e)
            .map_err(|e| CliError::Run(format!("--evaluations: JSON failed: {e}")))?;
        writeln!(f, "{line}").map_err(failed)?;
    }
    temp.sync(&f).map_err(failed)?;
    drop(f);
    temp.commit().map_err(failed)
}

/// The convergence plot's title (the case) and subtitle (the search and its outcome).
fn plot_labels(p: &Prepared, r: &OptimizeReport) -> Labels {
    let [roll, pitch, yaw] = p.amplitude_deg;
    let case = match (p.sea.len(), p.case.objective) {
        (
            _,
            Objective::Seeds {
                spectrum, seeds, ..
            },
        ) => format!(
            "{seeds} JONSWAP records of H_s = {}°, T_p = {} s",
            sig(spectrum.hs.to_degrees(), 6),
            sig(spectrum.tp, 6)
        ),
        (0, _) => format!(
            "roll {roll}°, pitch {pitch}°, yaw {yaw}°, T = {} s",
            sig(p.case.excitation.period(), 6)
        ),
        (n, _) => format!("a sea of {n} weighted cases"),
    };
    let optimum = r
        .variables
        .iter()
        .zip(&r.optimum)
        .map(|(n, v)| format!("{n} = {}", sig(*v, 6)))
        .collect::<Vec<_>>()
        .join(", ");
    Labels {
        title: format!(
            "gyro-sim optimize: {} model, {case}, objective {}, PTO law {}",
            p.case.kind.name(),
            p.case.objective.name(),
            law_name(p)
        ),
        subtitle: format!(
            "Nelder–Mead over {}: {} evaluations, {} iterations ({}); optimum {optimum}, \
             mean power {}",
            r.variables.join(", "),
            r.evaluations.len(),
            r.iterations,
            r.failed.as_deref().unwrap_or(&r.termination),
            power(r.mean_power_w)
        ),
    }
}

/// The human summary's robustness lines: the change of the objective at ±5 % of each
/// variable.
pub(super) fn robustness_lines(r: &OptimizeReport) -> impl Iterator<Item = String> + '_ {
    let pct = |c: Option<f64>| c.map_or("failed".to_owned(), |c| format!("{:+.3} %", 100.0 * c));
    r.robustness.iter().map(move |rb| {
        format!(
            "  robustness  {} × 0.95: {}, × 1.05: {}",
            rb.variable,
            pct(rb.change[0]),
            pct(rb.change[1])
        )
    })
}

fn human(p: &Prepared, r: &OptimizeReport) -> String {
    let [roll, pitch, yaw] = p.amplitude_deg;
    let point = |x: &[f64]| {
        r.variables
            .iter()
            .zip(x)
            .map(|(n, v)| format!("{n} = {}", sig(*v, 6)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let margin = match (p.case.objective, r.margin) {
        (Objective::Margin { delta }, Some(m)) => format!(
            ", nearest bifurcation {} N m s/rad away (δ = {})",
            sig(m, 4),
            sig(delta, 4)
        ),
        (Objective::Margin { delta }, None) => {
            format!(", no bifurcation within 2δ = {}", sig(2.0 * delta, 4))
        }
        (Objective::BasinWeighted { samples, .. }, _) => {
            format!(" (Σ basin fraction × power over the census of {samples} initial states)")
        }
        (Objective::Seeds { seeds, kappa, .. }, _) => {
            format!(
                " (mean − {} std over {seeds} irregular records)",
                sig(kappa, 4)
            )
        }
        (Objective::MeanPower, _) => String::new(),
    };
    let mut lines = vec![
        format!(
            "optimum {}: mean power {}{margin}",
            point(&r.optimum),
            power(r.mean_power_w)
        ),
        match (p.sea.len(), p.case.objective) {
            (_, Objective::Seeds { spectrum, .. }) => format!(
                "  sea state   {} model, JONSWAP pitch H_s = {}°, T_p = {} s, γ = {}, PTO law {}",
                p.case.kind.name(),
                sig(spectrum.hs.to_degrees(), 6),
                sig(spectrum.tp, 6),
                sig(spectrum.gamma, 4),
                law_name(p)
            ),
            (0, _) => format!(
                "  case        {} model, roll {roll}°, pitch {pitch}°, yaw {yaw}°, T = {} s, PTO law {}",
                p.case.kind.name(),
                sig(p.case.excitation.period(), 6),
                law_name(p)
            ),
            (n, _) => format!(
                "  sea         {} model, {n} weighted cases of pitch (Σ p_i P_i / Σ p_i), PTO law {}",
                p.case.kind.name(),
                law_name(p)
            ),
        },
        format!(
            "  search      Nelder–Mead from {}: {} iterations, {} evaluations ({})",
            point(&r.start),
            r.iterations,
            r.evaluations.len(),
            r.termination
        ),
    ];
    lines.extend(robustness_lines(r));
    lines.join("\n")
}
