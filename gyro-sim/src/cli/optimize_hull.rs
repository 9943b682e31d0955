//! `gyro-sim optimize` on a hull with BEM data (docs/cli.md §17, docs/pto.md §3): the
//! total mean power of the hull's PTOs, all at one c_PTO (the only variable), in one sea
//! (`--waves regular|jonswap` and their flags, as `simulate`), in a scatter diagram of
//! JONSWAP sea states (`--sea FILE`, `hs,tp,probability`), or over irregular records of
//! one sea state (`--objective seeds`). The search is the engine's, over
//! [`HullCase`]; the outputs are [`optimize`](super::optimize)'s.

use gyro_engine::equations::ModelKind;
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::run::HULL_STATES;
use gyro_engine::hull::waves::WaveField;
use gyro_engine::model::{Dynamics, TreeVisitor};
use gyro_engine::output::WavesSummary;
use gyro_engine::pto::Control;
use gyro_engine::studies::optimize::hull::{HullCase, HullObjective, HullSea};
use gyro_engine::studies::{Bound, OptimizeOptions, OptimizeReport, Variable, optimize};
use gyro_plot::studies::Labels;
use serde::Serialize;

use super::CliError;
use super::args::{Num, ReadSpec, TreeArgs, WaveArgs, first_given};
use super::budget;
use super::optimize::{
    ObjectiveArg, OptimizeArgs, law_with_varied, robustness_lines, search_flags, search_start,
    seed_records, vary_bounds,
};
use super::pto_law::ControlChoice;
use super::sea::{HullSeaCase, read_hull};
use super::simulate::short;
use super::simulate_hull::{SMALL_STATES, is_hull, load_hydro, sea_text};
use super::simulate_tree::{TreeSetup, joint_law, joints_with_pto, require_full, visit_model};
use super::study::{power, sig, to_json};

/// The spec of `--spec` when it is a hull with BEM data (then this module's), else `None`.
pub fn hull_spec(args: &OptimizeArgs) -> Result<Option<ReadSpec>, CliError> {
    let read = args.spec.read()?;
    Ok(is_hull(&read.spec).then_some(read))
}

/// What the seas are.
enum Seas {
    /// One sea.
    One,
    /// A scatter diagram's sea states, as read.
    Scatter(Vec<HullSeaCase>),
    /// Irregular records of one sea state, seeds from the first's.
    Records {
        /// How many.
        seeds: usize,
        /// κ.
        kappa: f64,
    },
}

/// Everything checked, ready to run.
pub struct Prepared {
    read: ReadSpec,
    hydro: HullHydro,
    model: ModelKind,
    seas: Vec<HullSea>,
    /// The first sea's summary (a scatter diagram's first state, the first record).
    summary: WavesSummary,
    kind: Seas,
    y0: Vec<f64>,
    locked: Vec<f64>,
    /// The PTOs' names.
    units: Vec<String>,
    /// Every PTO's torque law (its k_PTO where varied).
    control: Control,
    bounds: Vec<Bound>,
    start: Option<Vec<f64>>,
    options: OptimizeOptions,
    transient_periods: usize,
    window_periods: usize,
    rtol: f64,
    atol: f64,
    objective: HullObjective,
}

/// A usage error: `flag` means nothing on the hull `origin` (`why`).
fn refused(flag: &str, origin: &str, why: &str) -> CliError {
    CliError::Usage(format!(
        "{flag}: expected nothing for {origin}, a hull with BEM data ({why}), found a value"
    ))
}

/// The flags that mean nothing on a hull (the prescribed motion, the other objectives,
/// the other PTO laws and variables): exit 2 naming the first.
fn refuse_prescribed(
    args: &OptimizeArgs,
    read: &ReadSpec,
    bounds: &[Bound],
) -> Result<(), CliError> {
    let origin = &read.origin;
    for id in ["roll_deg", "pitch_deg", "yaw_deg"] {
        if super::explicit(id) {
            return Err(refused(
                &format!("--{}", id.replace('_', "-")),
                origin,
                "its motion comes from --waves",
            ));
        }
    }
    if args.hs_deg.is_some() {
        return Err(refused(
            "--hs-deg",
            origin,
            "JONSWAP's significant height is --hs, in m",
        ));
    }
    match args.objective {
        ObjectiveArg::MeanPower | ObjectiveArg::Seeds => {}
        other => {
            return Err(CliError::Usage(format!(
                "--objective: expected mean-power or seeds for {origin}, a hull with BEM data, \
                 found {}",
                match other {
                    ObjectiveArg::Margin => "margin",
                    _ => "basin-weighted",
                }
            )));
        }
    }
    if let Some(flag) = first_given([
        ("--margin-delta", args.margin_delta.is_some()),
        ("--basin-samples", args.basin_samples.is_some()),
        ("--basin-seed", args.basin_seed.is_some()),
        ("--c-pto", args.c_pto.is_some()),
    ]) {
        return Err(refused(
            flag,
            origin,
            "the objective is mean-power or seeds, over --vary c_pto",
        ));
    }
    if let Some(b) = bounds
        .iter()
        .find(|b| !matches!(b.variable, Variable::CPto | Variable::KPto))
    {
        return Err(CliError::Usage(format!(
            "--vary: expected c_pto and k_pto only for {origin}, a hull with BEM data (every \
             PTO at one c_PTO, under one law), found {}",
            b.variable.name()
        )));
    }
    if !bounds.iter().any(|b| b.variable == Variable::CPto) {
        return Err(CliError::Usage(
            "--vary: expected c_pto:LO:HI, found none".to_owned(),
        ));
    }
    Ok(())
}

/// The one torque law of every PTO: `--pto-law` (with k_PTO where `--vary k_pto` sets
/// it), else the joints' own law from the spec, which must then be one law for all; no
/// switching law, and a varied k_PTO needs a law with a stiffness.
fn hull_law(args: &OptimizeArgs, read: &ReadSpec, bounds: &[Bound]) -> Result<Control, CliError> {
    let spec = &read.spec;
    let joints = joints_with_pto(spec);
    let own = |j: usize| Control::from_spec(spec.joint[j].control.as_ref());
    let choice = law_with_varied(&args.pto_law, bounds).validate()?;
    let (control, j) = match (choice, joints.split_first()) {
        (ControlChoice::Given(c), _) => (c, 0),
        (ControlChoice::FromSpec, Some((&first, rest))) => {
            if rest.iter().any(|&j| own(j) != own(first)) {
                return Err(CliError::Usage(format!(
                    "{}: expected one PTO law for every joint (optimize varies them together) \
                     or --pto-law, found joints of different laws",
                    read.origin
                )));
            }
            (own(first), first)
        }
        (ControlChoice::FromSpec, None) => (Control::Damper, 0),
    };
    let control = joint_law(control, read, choice, j)?;
    if matches!(control, Control::Coulomb { .. })
        && bounds.iter().any(|b| b.variable == Variable::KPto)
    {
        return Err(CliError::Usage(
            "--vary k_pto: expected a law with a stiffness (damper, spring-damper, saturated, \
             rated), found law coulomb"
                .to_owned(),
        ));
    }
    Ok(control)
}

/// The wave flags as `simulate`'s, with H_s, T_p and the seed of one sea where given.
fn wave_args(args: &OptimizeArgs, hs: Option<f64>, tp: Option<f64>, seed: Option<u64>) -> WaveArgs {
    let num = |v: f64| Num {
        value: v,
        text: v.to_string(),
    };
    WaveArgs {
        waves: args.hull_waves.clone(),
        wave_height: args.wave_height.clone(),
        heading: args.heading.clone(),
        hs: hs.map(num).or_else(|| args.hs.clone()),
        tp: tp.map(num).or_else(|| args.tp.clone()),
        gamma: args.gamma.clone(),
        spreading: args.spreading.clone(),
        seed: seed.or(args.seed),
        components: args.components,
    }
}

/// The seas of the flags: one, a scatter diagram's, or the records of `seeds`.
fn seas(
    args: &OptimizeArgs,
    band: (f64, f64),
) -> Result<(Vec<(HullSea, WavesSummary)>, Seas), CliError> {
    let jonswap = args.hull_waves.as_deref() == Some("jonswap");
    let period = |args: &OptimizeArgs| match &args.waves.period {
        None => Ok(std::f64::consts::TAU),
        Some(n) => budget::period("--period", n.value, &n.text),
    };
    let one = |w: WaveArgs| -> Result<(HullSea, WavesSummary), CliError> {
        let s = w.build(period(args)?, band)?;
        Ok((
            HullSea {
                sea: s.sea,
                probability: 1.0,
            },
            s.summary,
        ))
    };
    let no_period = |with: &str| match super::explicit("period") {
        true => Err(CliError::Usage(format!(
            "--period: expected nothing with {with}, found a value"
        ))),
        false => Ok(()),
    };
    if let Some(path) = &args.sea {
        if args.objective != ObjectiveArg::MeanPower {
            return Err(CliError::flag(
                "--sea",
                "--objective mean-power (the objective over a scatter diagram is Σ p_i P_i / Σ p_i)",
                "--objective seeds",
            ));
        }
        if let Some(kind) = args.hull_waves.as_deref().filter(|k| *k != "jonswap") {
            return Err(CliError::Usage(format!(
                "--waves: expected jonswap or nothing with --sea (its sea states are JONSWAP \
                 spectra of hs and tp), found {kind}"
            )));
        }
        if let Some(flag) = first_given([
            ("--hs", args.hs.is_some()),
            ("--tp", args.tp.is_some()),
            ("--wave-height", args.wave_height.is_some()),
        ]) {
            return Err(CliError::Usage(format!(
                "{flag}: expected nothing with --sea (its cases give H_s and T_p), found a value"
            )));
        }
        no_period("--sea (its cases give T_p)")?;
        let cases = read_hull(path, band)?;
        let seas = cases
            .iter()
            .map(|c| {
                let mut w = wave_args(args, Some(c.hs), Some(c.tp), None);
                w.waves = Some("jonswap".to_owned());
                let (mut sea, summary) = one(w)?;
                sea.probability = c.probability;
                Ok((sea, summary))
            })
            .collect::<Result<_, CliError>>()?;
        return Ok((seas, Seas::Scatter(cases)));
    }
    if args.objective == ObjectiveArg::Seeds {
        if !jonswap {
            return Err(CliError::Usage(
                "--objective seeds: expected --waves jonswap on a hull with BEM data (its \
                 records are JONSWAP seeds), found regular waves"
                    .to_owned(),
            ));
        }
        if args.seed.is_some() {
            return Err(CliError::Usage(
                "--seed: expected --first-seed with --objective seeds (the records' seeds \
                 follow it), found --seed"
                    .to_owned(),
            ));
        }
        let (seeds, kappa) = seed_records(args)?;
        no_period("--waves jonswap (its peak period is --tp)")?;
        let first = args.first_seed.unwrap_or(1);
        let seas = (0..seeds as u64)
            .map(|i| one(wave_args(args, None, None, Some(first.wrapping_add(i)))))
            .collect::<Result<_, _>>()?;
        return Ok((seas, Seas::Records { seeds, kappa }));
    }
    if let Some(flag) = first_given([
        ("--seeds", args.seeds.is_some()),
        ("--first-seed", args.first_seed.is_some()),
        ("--kappa", args.kappa.is_some()),
    ]) {
        return Err(CliError::flag(
            flag,
            "--objective seeds",
            "--objective mean-power",
        ));
    }
    if jonswap {
        no_period("--waves jonswap (its peak period is --tp)")?;
    }
    Ok((vec![one(wave_args(args, None, None, None))?], Seas::One))
}

/// Checks the flags for the hull `read`, loads its BEM data.
pub fn prepare(args: &OptimizeArgs, read: ReadSpec) -> Result<Prepared, CliError> {
    let (bounds, starts) = vary_bounds(args)?;
    let (rtol, atol) = args.tolerances.values()?;
    let tolerance = search_flags(args)?;
    require_full(args.spec.model, &read)?;
    refuse_prescribed(args, &read, &bounds)?;
    let control = hull_law(args, &read, &bounds)?;
    let start = search_start(args, &bounds, &starts)?;
    let hydro = load_hydro(&read)?;
    let band = {
        let w = &hydro.rotations[0].omega;
        (w[0], w[w.len() - 1])
    };
    let (seas, kind) = seas(args, band)?;
    let max = gyro_engine::integrate::Options::default().max_steps;
    for (s, _) in &seas {
        WaveField::new(&s.sea, &hydro).map_err(|e| CliError::Usage(format!("--heading: {e}")))?;
        let span = (args.transient_periods as f64 + args.window_periods as f64) * s.sea.period;
        let shortest = s
            .sea
            .components
            .iter()
            .map(|c| std::f64::consts::TAU / c.omega)
            .fold(f64::INFINITY, f64::min);
        budget::run_span(
            "--period (or --tp, or a --sea case) with --transient-periods and --window-periods",
            span,
            shortest,
            max,
        )?;
    }
    let tree = TreeArgs {
        coordinate: None,
        q0: Vec::new(),
        wave_moment: Vec::new(),
    };
    let setup = TreeSetup::new(&read.spec, &tree, [0.0, 0.0], false)?;
    let units = setup
        .coordinates
        .iter()
        .filter(|c| c.pto.is_some())
        .map(|c| c.name.clone())
        .collect();
    let objective = match kind {
        Seas::Records { kappa, .. } => HullObjective::Seeds { kappa },
        Seas::Scatter(_) => HullObjective::Scatter,
        Seas::One => HullObjective::MeanPower,
    };
    let summary = seas[0].1.clone();
    Ok(Prepared {
        control,
        y0: setup.q0.iter().chain(&setup.q_dot0).copied().collect(),
        locked: setup.locked,
        units,
        read,
        hydro,
        model: args.spec.model,
        seas: seas.into_iter().map(|s| s.0).collect(),
        summary,
        kind,
        bounds,
        start,
        options: OptimizeOptions {
            max_iters: args.max_iters,
            tolerance,
            scan: args.scan,
            ..OptimizeOptions::default()
        },
        transient_periods: args.transient_periods,
        window_periods: args.window_periods,
        rtol,
        atol,
        objective,
    })
}

/// Runs the search through the generated model of the hull's structure.
struct Visit<'a> {
    p: &'a Prepared,
    /// Only the model's flavour is wanted (no search).
    flavour_only: bool,
}

impl TreeVisitor for Visit<'_> {
    type Output = Result<(Option<OptimizeReport>, &'static str), CliError>;

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Sync>(
        self,
        model: &D,
        _ptos: usize,
        _waves: usize,
        _locked: usize,
    ) -> Self::Output {
        if self.flavour_only {
            return Ok((None, model.flavour_name()));
        }
        let r = if 2 * N + self.p.hydro.states() <= SMALL_STATES {
            search::<D, N, SMALL_STATES>(self.p, model)
        } else {
            search::<D, N, HULL_STATES>(self.p, model)
        }?;
        Ok((Some(r), model.flavour_name()))
    }
}

fn search<D: Dynamics<N> + Sync + ?Sized, const N: usize, const P: usize>(
    p: &Prepared,
    model: &D,
) -> Result<OptimizeReport, CliError> {
    let case = HullCase::<D, N, P> {
        model,
        hydro: &p.hydro,
        seas: p.seas.clone(),
        y0: p.y0.clone(),
        locked: p.locked.clone(),
        c_pto: 0.0,
        control: p.control,
        transient_periods: p.transient_periods,
        window_periods: p.window_periods,
        rtol: p.rtol,
        atol: p.atol,
        objective: p.objective,
    };
    optimize(&case, &p.bounds, p.start.as_deref(), &p.options)
        .map_err(|e| CliError::Run(format!("optimize: {e}")))
}

impl Prepared {
    /// The name of the law searched: a varied k_PTO makes the damper a spring–damper.
    fn law_name(&self) -> &'static str {
        if self.bounds.iter().any(|b| b.variable == Variable::KPto) {
            self.control.with_stiffness(1.0).name()
        } else {
            self.control.name()
        }
    }

    /// Runs the search.
    pub fn run(&self) -> Result<OptimizeReport, CliError> {
        let visit = Visit {
            p: self,
            flavour_only: false,
        };
        let (r, _) = visit_model(self.model, &self.read, visit)??;
        r.ok_or_else(|| CliError::Run("optimize: internal: no report".to_owned()))
    }

    /// The generated model's flavour (specialised or parametric).
    fn flavour(&self) -> Result<&'static str, CliError> {
        let visit = Visit {
            p: self,
            flavour_only: true,
        };
        Ok(visit_model(self.model, &self.read, visit)??.1)
    }

    /// The seas in words.
    fn sea_text(&self) -> String {
        match &self.kind {
            Seas::One => sea_text(&self.summary),
            Seas::Scatter(cases) => format!(
                "a scatter diagram of {} JONSWAP sea states (Σ p_i P_i / Σ p_i; the first {})",
                cases.len(),
                sea_text(&self.summary)
            ),
            Seas::Records { seeds, kappa } => format!(
                "mean − {} std over {seeds} records (the first {})",
                sig(*kappa, 4),
                sea_text(&self.summary)
            ),
        }
    }
}

/// `gyro-sim optimize --json` on a hull.
#[derive(Serialize)]
struct HullJson<'a> {
    model: &'static str,
    flavour: &'static str,
    spec: &'a str,
    platform: &'static str,
    /// The sea (a scatter diagram's first state; the first record of `seeds`).
    waves: &'a WavesSummary,
    /// A scatter diagram's sea states, as read.
    #[serde(skip_serializing_if = "<[HullSeaCase]>::is_empty")]
    sea: &'a [HullSeaCase],
    #[serde(skip_serializing_if = "Option::is_none")]
    seeds: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    kappa: Option<f64>,
    objective: &'static str,
    law: &'static str,
    units: &'a [String],
    transient_periods: usize,
    window_periods: usize,
    variables: &'a [&'static str],
    bounds: &'a [[f64; 2]],
    start: &'a [f64],
    optimum: &'a [f64],
    mean_power_w: f64,
    /// The optimum's power in each sea state of a scatter diagram, W.
    #[serde(skip_serializing_if = "Option::is_none")]
    cases_mean_power_w: Option<&'a [f64]>,
    /// The optimum's power in each record of `seeds`, W.
    #[serde(skip_serializing_if = "Option::is_none")]
    seeds_mean_power_w: Option<&'a [f64]>,
    iterations: u64,
    evaluations: usize,
    termination: &'a str,
    robustness: &'a [gyro_engine::studies::Robustness],
    provenance: gyro_engine::provenance::Provenance,
}

/// The evaluation at the optimum (its per-sea powers).
fn at_optimum(r: &OptimizeReport) -> Option<&gyro_engine::studies::Evaluation> {
    r.evaluations
        .iter()
        .find(|e| !e.clamped && e.x == r.optimum && e.mean_power_w.is_some())
}

fn report_json<'a>(p: &'a Prepared, r: &'a OptimizeReport, flavour: &'static str) -> HullJson<'a> {
    let best = at_optimum(r);
    let (seeds, kappa) = match p.kind {
        Seas::Records { seeds, kappa } => (Some(seeds), Some(kappa)),
        _ => (None, None),
    };
    HullJson {
        model: p.model.name(),
        flavour,
        spec: &p.read.origin,
        platform: "hull",
        waves: &p.summary,
        sea: match &p.kind {
            Seas::Scatter(c) => c,
            _ => &[],
        },
        seeds,
        kappa,
        objective: match p.objective {
            HullObjective::MeanPower | HullObjective::Scatter => "mean-power",
            HullObjective::Seeds { .. } => "seeds",
        },
        law: p.law_name(),
        units: &p.units,
        transient_periods: p.transient_periods,
        window_periods: p.window_periods,
        variables: &r.variables,
        bounds: &r.bounds,
        start: &r.start,
        optimum: &r.optimum,
        mean_power_w: r.mean_power_w,
        cases_mean_power_w: best.and_then(|e| e.cases.as_deref()),
        seeds_mean_power_w: best.and_then(|e| e.seeds.as_deref()),
        iterations: r.iterations,
        evaluations: r.evaluations.len(),
        termination: &r.termination,
        robustness: &r.robustness,
        provenance: super::provenance(p.read.source.clone(), p.model.name(), flavour),
    }
}

fn point(r: &OptimizeReport, x: &[f64]) -> String {
    r.variables
        .iter()
        .zip(x)
        .map(|(n, v)| format!("{n} = {}", sig(*v, 6)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn human(p: &Prepared, r: &OptimizeReport) -> String {
    let mut lines = vec![
        format!(
            "optimum {}: mean power {} ({} PTOs at one c_PTO, total)",
            point(r, &r.optimum),
            power(r.mean_power_w),
            p.units.len()
        ),
        format!(
            "  sea         {} model, hull with BEM data {}, {}",
            p.model.name(),
            p.read.origin,
            p.sea_text()
        ),
        format!(
            "  search      Nelder–Mead from {}: {} iterations, {} evaluations ({})",
            point(r, &r.start),
            r.iterations,
            r.evaluations.len(),
            r.termination
        ),
    ];
    if let (Seas::Scatter(cases), Some(each)) =
        (&p.kind, at_optimum(r).and_then(|e| e.cases.as_ref()))
    {
        for (c, w) in cases.iter().zip(each) {
            lines.push(format!(
                "  sea state   H_s = {} m, T_p = {} s, p = {}: {}",
                short(c.hs),
                short(c.tp),
                short(c.probability),
                power(*w)
            ));
        }
    }
    lines.extend(robustness_lines(r));
    lines.join("\n")
}

fn labels(p: &Prepared, r: &OptimizeReport, flavour: &str) -> Labels {
    Labels {
        title: format!(
            "gyro-sim optimize: {} ({} model, {flavour}), hull with BEM data, {}",
            p.read.origin,
            p.model.name(),
            p.sea_text()
        ),
        subtitle: format!(
            "Nelder–Mead over {} (every PTO): {} evaluations, {} iterations ({}); optimum {}, \
             total mean power {}",
            r.variables.join(", "),
            r.evaluations.len(),
            r.iterations,
            r.failed.as_deref().unwrap_or(&r.termination),
            point(r, &r.optimum),
            power(r.mean_power_w)
        ),
    }
}

/// What `gyro-sim optimize --json` prints for a hull (no `--evaluations` written).
pub fn json(args: &OptimizeArgs, read: ReadSpec) -> Result<String, CliError> {
    let p = prepare(args, read)?;
    let flavour = p.flavour()?;
    let r = p.run()?;
    if let Some(why) = &r.failed {
        return Err(CliError::Run(format!(
            "optimize: the search stopped: {why}"
        )));
    }
    to_json("optimize", &report_json(&p, &r, flavour))
}

/// Runs the command on a hull.
pub fn main(args: &OptimizeArgs, read: ReadSpec) -> Result<(), CliError> {
    let p = prepare(args, read)?;
    let flavour = p.flavour()?;
    super::optimize::report(
        args,
        || p.run(),
        |r| {
            Ok((
                to_json("optimize", &report_json(&p, r, flavour))?,
                human(&p, r),
                labels(&p, r, flavour),
            ))
        },
    )
}
