//! Design optimisation: the largest mean absorbed power of one harmonic case over chosen
//! variables within bounds (docs/pto.md §3, `gyro-sim optimize`).
//!
//! The variables are the PTO's damping c_PTO and stiffness k_PTO, the flywheel's spin
//! rate and a scale of its inertia; the last two change the spec's numbers, which the
//! generated equations' parametric flavour reads at run time (no regeneration). Each
//! evaluation is a run from rest: `transient_periods` forcing periods discarded, the mean
//! power of the next `window_periods` (the objective `mean-power`). The objective
//! `margin` is the same power subject to a distance of at least δ (in c_PTO) from the
//! nearest bifurcation of the orbit that run reaches, found by continuation in c_PTO
//! ([`bounding_bifurcations`]): the robust optimum of the T = 5 s, 8° case, whose
//! plain optimum sits 29 N m s/rad below a fold.
//!
//! The search is argmin's Nelder–Mead simplex. Why it: the objective is a time-domain
//! run, with no gradient short of a variational run per variable, and it is only
//! piecewise smooth (a fold or a period doubling makes it jump), which derivative-free
//! direct search tolerates; there are two to four variables, where a simplex needs tens of
//! evaluations, not the thousands of a particle swarm or CMA-ES population; and it is
//! deterministic (no random seed), so a result repeats bit for bit. argmin is the
//! maintained Rust optimisation framework (its `vec` backend: no matrix crate added).
//! The bounds enter through the simplex's coordinates, each variable scaled to [0, 1] of
//! its bounds: a vertex outside is evaluated at the nearest point inside plus a quadratic
//! penalty, so the search never runs a model outside the bounds.

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use serde::Serialize;

use super::StudyError;
use super::attractors::{AttractorOptions, attractors};
use super::continuation::{
    Case as ContinuationCase, ContinuationSettings, Parameter, bounding_bifurcations,
};
use super::regime::RegimeOptions;
use crate::equations::{Equations, Jacobian, ModelKind};
use crate::excitation::{Excitation, Harmonic, Irregular, Jonswap};
use crate::integrate::NoObserver;
use crate::pto::{Control, Pto, PtoLaw};
use crate::simulate::{self, Integrator, OneCoordinate, PowerMeter, RunConfig};
use model_spec::Spec;

/// A design variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// c_PTO, N m s/rad.
    CPto,
    /// k_PTO, N m/rad (makes the law a spring–damper, or sets a clipped law's spring).
    KPto,
    /// The spin rate of the spinning body (the flywheel), rad/s.
    SpinRate,
    /// A factor on the flywheel's three principal inertias (1 = the spec's).
    InertiaScale,
    /// The latching law's hold time T_L, s.
    LatchHold,
    /// The declutching law's time T_D, s.
    DeclutchTime,
}

impl Variable {
    /// Every variable, in the order of [`NAMES`](Self::NAMES).
    pub const ALL: [Variable; 6] = [
        Variable::CPto,
        Variable::KPto,
        Variable::SpinRate,
        Variable::InertiaScale,
        Variable::LatchHold,
        Variable::DeclutchTime,
    ];
    /// The names `--vary` takes.
    pub const NAMES: [&'static str; 6] = [
        "c_pto",
        "k_pto",
        "spin_rate",
        "inertia_scale",
        "latch_hold",
        "declutch_time",
    ];

    /// The variable's name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The variable of a name.
    pub fn from_name(name: &str) -> Option<Variable> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }
}

/// A variable and its bounds `[lo, hi]` (lo < hi).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bound {
    /// The variable.
    pub variable: Variable,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Bound {
    fn value_at(&self, u: f64) -> f64 {
        self.lo + u * (self.hi - self.lo)
    }

    fn unit_of(&self, x: f64) -> f64 {
        (x - self.lo) / (self.hi - self.lo)
    }
}

/// What the search maximises.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "objective")]
pub enum Objective {
    /// The window's mean power.
    MeanPower,
    /// The window's mean power, its orbit at least `delta` (N m s/rad, in c_PTO) from the
    /// nearest bifurcation (a quadratic penalty `MARGIN_PENALTY (1 − d/δ)²` in units of
    /// the start's power where the distance d falls short; the full model, the damper law).
    Margin {
        /// δ, N m s/rad.
        delta: f64,
    },
    /// Σ fraction × mean power over the attractors of the attractor census
    /// ([`attractors`](super::attractors::attractors)) at the point: the power to expect
    /// when the gyro starts anywhere in the census's box of initial states, rather than
    /// from rest (the damper law).
    BasinWeighted {
        /// The census's initial states.
        samples: usize,
        /// The seed of their quasi-random sequence.
        seed: u64,
    },
    /// `mean − κ·std` of the window's mean power over irregular pitch records of one
    /// JONSWAP spectrum, one per seed (`spectrum.seed`, `spectrum.seed + 1`, …): the power
    /// to count on in a sea state rather than in one record of it. The transient and the
    /// window are counted in peak periods T_p; the case's harmonic excitation is unused.
    Seeds {
        /// The pitch spectrum (its `seed` the first seed).
        #[serde(skip)]
        spectrum: Jonswap,
        /// How many records (≥ 1; the standard deviation needs ≥ 2).
        seeds: usize,
        /// κ ≥ 0, the weight of the standard deviation.
        kappa: f64,
    },
}

impl Objective {
    /// `mean-power` or `margin`.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::MeanPower => "mean-power",
            Objective::Margin { .. } => "margin",
            Objective::BasinWeighted { .. } => "basin-weighted",
            Objective::Seeds { .. } => "seeds",
        }
    }
}

/// One harmonic case to optimise: the spec (its numbers the baseline of spin rate and
/// inertia), the model, the forcing, the PTO whose law is kept, and the windows.
#[derive(Clone, Debug)]
pub struct OptimizeCase {
    /// The spec (a single gimbal).
    pub spec: Spec,
    /// Its name in errors.
    pub origin: String,
    /// Which model.
    pub kind: ModelKind,
    /// The platform motion (with a `sea`, its first case: what `margin` and
    /// `basin-weighted` would follow, which refuse a sea).
    pub excitation: Harmonic,
    /// A sea of weighted harmonic cases (a case list or a scatter diagram); empty for the
    /// one case `excitation`. The objective is then `Σ p_i P_i / Σ p_i`.
    pub sea: Vec<SeaState>,
    /// The PTO at the start: its law, and c_PTO and k_PTO where they are not varied.
    pub pto: Pto,
    /// Forcing periods from rest discarded.
    pub transient_periods: usize,
    /// Forcing periods of the measured window.
    pub window_periods: usize,
    /// The integrator.
    pub integrator: Integrator,
    /// What is maximised.
    pub objective: Objective,
}

/// One harmonic case of a sea and its probability (its weight).
#[derive(Clone, Debug, PartialEq)]
pub struct SeaState {
    /// The platform motion.
    pub excitation: Harmonic,
    /// p_i ≥ 0 (the sea's weights need not sum to 1: they are normalised).
    pub probability: f64,
}

/// The search's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptimizeOptions {
    /// Most Nelder–Mead iterations.
    pub max_iters: u64,
    /// Stop when the standard deviation of the simplex's mean powers falls below this
    /// fraction of the starting point's mean power.
    pub tolerance: f64,
    /// The relative perturbation of the robustness check (0.05: ± 5 %).
    pub robustness_step: f64,
    /// Points of the bounds evaluated before the simplex when no start is given (0: none,
    /// the start is the middle): the middle and `scan` Halton points, the best of them
    /// the start. Nelder–Mead from the middle can stall on a plateau, where the gyro
    /// hardly moves and every nearby point absorbs the same few watts.
    pub scan: usize,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            max_iters: 200,
            tolerance: 1e-10,
            robustness_step: 0.05,
            scan: 0,
        }
    }
}

/// The bases of the scan's Halton points, one per variable (as many as [`Variable::ALL`]).
const HALTON_BASES: [u64; 6] = [2, 3, 5, 7, 11, 13];

/// One evaluation of the objective.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// Its index, from 0, in the order made.
    pub index: usize,
    /// The variables' values (in the order of the bounds), after clamping to the bounds.
    pub x: Vec<f64>,
    /// The window's mean absorbed power, W (null when the run failed).
    pub mean_power_w: Option<f64>,
    /// With `margin`: the nearest bifurcation's c_PTO less the point's, N m s/rad (null
    /// when none lies within 2δ).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
    /// With `margin`: that bifurcation's kind.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bifurcation: Option<&'static str>,
    /// With `basin-weighted`: each attractor's `[basin fraction, mean power (W)]`, by
    /// decreasing fraction (`mean_power_w` is then Σ fraction × power).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attractors: Option<Vec<[f64; 2]>>,
    /// With `seeds`: each record's mean power, W, by seed (`mean_power_w` is then
    /// mean − κ·std of them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seeds: Option<Vec<f64>>,
    /// With a sea of weighted cases on a hull: each case's mean power, W, in the sea's
    /// order (`mean_power_w` is then Σ p_i P_i / Σ p_i).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cases: Option<Vec<f64>>,
    /// Whether the search asked for a point outside the bounds (then penalised).
    pub clamped: bool,
    /// Why the run failed, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// What the search minimised: the negated mean power over the start's, plus the
    /// penalties.
    #[serde(skip)]
    pub cost: f64,
}

/// The mean power at a variable's value ± the robustness step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robustness {
    /// The variable.
    pub variable: &'static str,
    /// Its value at the optimum × (1 − step) and × (1 + step).
    pub x: [f64; 2],
    /// The mean power there, W (null for a failed run).
    pub mean_power_w: [Option<f64>; 2],
    /// The mean power relative to the optimum's, − 1 (null for a failed run).
    pub change: [Option<f64>; 2],
}

/// The optimum found and how it was found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OptimizeReport {
    /// The variables, in order.
    pub variables: Vec<&'static str>,
    /// Their bounds.
    pub bounds: Vec<[f64; 2]>,
    /// The starting point.
    pub start: Vec<f64>,
    /// The best point found.
    pub optimum: Vec<f64>,
    /// Its mean power, W.
    pub mean_power_w: f64,
    /// With `margin`: its nearest bifurcation's distance in c_PTO, N m s/rad (null when
    /// none lies within 2δ, or with `mean-power`).
    pub margin: Option<f64>,
    /// Nelder–Mead iterations made.
    pub iterations: u64,
    /// Why the search stopped (argmin's words).
    pub termination: String,
    /// When the search itself failed midway (argmin's error): the optimum and the
    /// evaluations are what was done before it, kept so that nothing is lost.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failed: Option<String>,
    /// Every evaluation, in order.
    pub evaluations: Vec<Evaluation>,
    /// The power at ± the robustness step of each variable, the others at the optimum.
    pub robustness: Vec<Robustness>,
}

/// The margin objective's penalty weight, in units of the starting point's power.
const MARGIN_PENALTY: f64 = 1e3;
/// Cost, in units of the starting point's power, of a run that failed.
const FAILED_COST: f64 = 1e6;
/// The penalty per unit² of the normalised distance outside the bounds, in units of the
/// starting point's power.
const OUTSIDE_PENALTY: f64 = 1e3;

impl OptimizeCase {
    /// The mean power of the window at the variables `x` (in the order of `bounds`).
    ///
    /// # Errors
    /// The model's (a spec the equations cannot take) or the integration's.
    pub fn mean_power(&self, bounds: &[Bound], x: &[f64]) -> Result<f64, StudyError> {
        let (model, pto) = self.model_at(bounds, x)?;
        if self.sea.is_empty() {
            return self.window_power(&model, pto, &self.excitation, self.excitation.period());
        }
        self.sea_power(&model, pto)
    }

    /// The probability-weighted mean power over the sea, `Σ p_i P_i / Σ p_i`, the cases
    /// run in parallel.
    fn sea_power(&self, model: &Equations, pto: Pto) -> Result<f64, StudyError> {
        use rayon::prelude::*;
        let powers: Vec<f64> = self
            .sea
            .par_iter()
            .map(|c| self.window_power(model, pto, &c.excitation, c.excitation.period()))
            .collect::<Result<_, _>>()?;
        let total: f64 = self.sea.iter().map(|c| c.probability).sum();
        let weighted: f64 = self
            .sea
            .iter()
            .zip(&powers)
            .map(|(c, p)| c.probability * p)
            .sum();
        Ok(weighted / total)
    }

    /// The objective's power at `x`: the window's mean power, or with `basin-weighted`
    /// Σ fraction × power over the census's attractors (what the report's powers are).
    ///
    /// # Errors
    /// As [`mean_power`](Self::mean_power) and [`basin_weighted`](Self::basin_weighted).
    pub fn objective_power(&self, bounds: &[Bound], x: &[f64]) -> Result<f64, StudyError> {
        match self.objective {
            Objective::BasinWeighted { .. } => Ok(self.basin_weighted(bounds, x)?.0),
            Objective::Seeds { .. } => Ok(self.seeds_power(bounds, x)?.0),
            _ => self.mean_power(bounds, x),
        }
    }

    /// The census at `x` (the damper at the point's c_PTO, the case's transient and
    /// window, no Lyapunov exponent; with the full model each periodic orbit converged by
    /// shooting, as `gyro-sim attractors`): Σ fraction × mean power, and each attractor's
    /// `[fraction, power]`.
    ///
    /// # Errors
    /// The model's, or a run of the census.
    pub fn basin_weighted(
        &self,
        bounds: &[Bound],
        x: &[f64],
    ) -> Result<(f64, Vec<[f64; 2]>), StudyError> {
        let (spec, pto) = self.at(bounds, x);
        let spec = spec.as_ref().unwrap_or(&self.spec);
        let model = Equations::new(spec, &self.origin, self.kind)
            .map_err(|e| StudyError::Optimize(e.to_string()))?;
        let jacobian = match self.kind {
            ModelKind::Full => Some(
                Jacobian::new(spec, &self.origin)
                    .map_err(|e| StudyError::Optimize(e.to_string()))?,
            ),
            _ => None,
        };
        let opts = self.census_options();
        basin_weighted_power(
            &model,
            jacobian.as_ref(),
            &self.excitation,
            pto.c_pto(0.0),
            &opts,
        )
    }

    /// The `seeds` objective at `x`: `mean − κ·std` (the sample standard deviation) of
    /// the window's mean power over the records, and each record's power (the records
    /// run in parallel). With another objective, the mean power.
    ///
    /// # Errors
    /// The model's, a record's spectrum, or a run.
    pub fn seeds_power(&self, bounds: &[Bound], x: &[f64]) -> Result<(f64, Vec<f64>), StudyError> {
        use rayon::prelude::*;
        let Objective::Seeds {
            spectrum,
            seeds,
            kappa,
        } = self.objective
        else {
            return Ok((self.mean_power(bounds, x)?, Vec::new()));
        };
        let (model, pto) = self.model_at(bounds, x)?;
        let powers: Vec<f64> = (0..seeds as u64)
            .into_par_iter()
            .map(|i| {
                let record = Irregular::jonswap(Jonswap {
                    seed: spectrum.seed.wrapping_add(i),
                    ..spectrum
                })?;
                self.window_power(&model, pto, &record, spectrum.tp)
            })
            .collect::<Result<_, _>>()?;
        Ok((mean_less_spread(&powers, kappa), powers))
    }

    /// The census's settings of the `basin-weighted` objective (the defaults of
    /// [`AttractorOptions`] otherwise).
    pub fn census_options(&self) -> AttractorOptions {
        let (samples, seed) = match self.objective {
            Objective::BasinWeighted { samples, seed } => (samples, seed),
            _ => (AttractorOptions::default().samples, 0),
        };
        let (rtol, atol) = match self.integrator {
            Integrator::Dop853(o) => (o.rtol, o.atol),
            Integrator::Taylor(o) => (o.rtol, o.atol),
            Integrator::Rk4 { .. } => (1e-9, 1e-9),
        };
        AttractorOptions {
            samples,
            seed,
            regime: RegimeOptions {
                transient_periods: self.transient_periods,
                window_periods: self.window_periods,
                lyapunov_periods: 0,
                rtol,
                atol,
                y0: [0.0, 0.0],
            },
            ..AttractorOptions::default()
        }
    }

    /// The nearest bifurcation within `2δ` of the orbit a run from rest reaches at `x`
    /// (the damper at the point's c_PTO): its signed distance in c_PTO and its kind.
    ///
    /// # Errors
    /// Not the full model of a spec with a Jacobian; the run or the shooting fails.
    pub fn margin(
        &self,
        bounds: &[Bound],
        x: &[f64],
        delta: f64,
    ) -> Result<Option<(f64, &'static str)>, StudyError> {
        let (spec, pto) = self.at(bounds, x);
        let spec = spec.as_ref().unwrap_or(&self.spec);
        let model = Equations::new(spec, &self.origin, ModelKind::Full)
            .map_err(|e| StudyError::Optimize(e.to_string()))?;
        let jacobian =
            Jacobian::new(spec, &self.origin).map_err(|e| StudyError::Optimize(e.to_string()))?;
        let c = pto.c_pto(0.0);
        let case = ContinuationCase {
            amplitude_deg: self.excitation.amplitude().map(f64::to_degrees),
            period: self.excitation.period(),
            c_pto: c,
        };
        let settings = ContinuationSettings {
            transient_periods: self.transient_periods,
            max_branches: 1,
            ..ContinuationSettings::new(Parameter::CPto, c, c)
        };
        let range = ((c - 2.0 * delta).max(0.0), c + 2.0 * delta);
        let bounds = bounding_bifurcations(&model, &jacobian, &case, &settings, range)?;
        Ok(bounds.nearest().map(|b| (b.margin, b.kind)))
    }

    /// The case's model and PTO at `x` (the spec's numbers changed where a variable
    /// changes them).
    fn model_at(&self, bounds: &[Bound], x: &[f64]) -> Result<(Equations, Pto), StudyError> {
        let (spec, pto) = self.at(bounds, x);
        let model = Equations::new(spec.as_ref().unwrap_or(&self.spec), &self.origin, self.kind)
            .map_err(|e| StudyError::Optimize(e.to_string()))?;
        Ok((model, pto))
    }

    /// The spec (when a variable changes it) and the PTO at `x`.
    fn at(&self, bounds: &[Bound], x: &[f64]) -> (Option<Spec>, Pto) {
        let mut pto = self.pto;
        let mut spec: Option<Spec> = None;
        for (b, &v) in bounds.iter().zip(x) {
            match b.variable {
                Variable::CPto => pto.damping = PtoLaw::Constant(v),
                Variable::KPto => pto.control = pto.control.with_stiffness(v),
                Variable::LatchHold | Variable::DeclutchTime => {
                    pto.control = with_hold(pto.control, b.variable, v);
                }
                Variable::SpinRate | Variable::InertiaScale => {
                    let s = spec.get_or_insert_with(|| self.spec.clone());
                    apply(s, b.variable, v);
                }
            }
        }
        (spec, pto)
    }

    /// The window's mean power of `model` with `pto` under `excitation`, from rest, the
    /// transient and the window counted in `period`s.
    fn window_power<E: Excitation + Sync>(
        &self,
        model: &Equations,
        pto: Pto,
        excitation: &E,
        period: f64,
    ) -> Result<f64, StudyError> {
        let settle = self.transient_periods as f64 * period;
        let cfg = RunConfig::new(settle, pto).with_integrator(self.integrator);
        // Every law through the switched driver (one segment unless the law switches; a
        // switching law's window starts in its free mode).
        let y = if settle > 0.0 {
            simulate::run_switched(model, excitation, &cfg, &mut NoObserver)?
                .outcome
                .y
        } else {
            cfg.y0
        };
        let window = RunConfig {
            t0: settle,
            t_end: settle + self.window_periods as f64 * period,
            y0: y,
            ..cfg
        };
        let mut meter = PowerMeter::new(pto);
        simulate::run_switched(model, excitation, &window, &mut meter)?;
        Ok(meter.mean_w())
    }

    /// Whether a bound's variable can be changed on this spec (a spinning body for the
    /// spin rate and the inertia scale).
    pub fn has_flywheel(&self) -> bool {
        flywheel(&self.spec).is_some()
    }
}

/// `mean − κ·std` of `powers` (the sample standard deviation, 0 for one value).
fn mean_less_spread(powers: &[f64], kappa: f64) -> f64 {
    let n = powers.len() as f64;
    let mean = powers.iter().sum::<f64>() / n;
    if powers.len() < 2 {
        return mean;
    }
    let var = powers.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / (n - 1.0);
    mean - kappa * var.sqrt()
}

/// The census of `model` at `c_pto` ([`attractors`]) and its basin-weighted power
/// `Σ_a f_a P_a` over its attractors a (basin fraction f_a, mean power P_a of the
/// attractor's window), with each attractor's `[f_a, P_a]`.
///
/// # Errors
/// A run of the census.
pub fn basin_weighted_power<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &AttractorOptions,
) -> Result<(f64, Vec<[f64; 2]>), StudyError> {
    let census = attractors(model, jacobian, excitation, c_pto, opts, &())?;
    let each: Vec<[f64; 2]> = census
        .attractors
        .iter()
        .map(|a| [a.basin_fraction, a.mean_power_w])
        .collect();
    Ok((each.iter().map(|[f, p]| f * p).sum(), each))
}

/// The spinning body's index (the flywheel).
fn flywheel(spec: &Spec) -> Option<usize> {
    spec.body.iter().position(|b| b.spin.is_some())
}

/// Sets a spec number variable: the flywheel's spin rate, or its inertias × the scale
/// (relative to the spec's own).
fn apply(spec: &mut Spec, variable: Variable, value: f64) {
    let Some(i) = flywheel(spec) else {
        return;
    };
    let body = &mut spec.body[i];
    match variable {
        Variable::SpinRate => {
            if let Some(s) = body.spin.as_mut() {
                s.rate = value;
            }
        }
        Variable::InertiaScale => body.inertia = body.inertia.map(|x| x * value),
        Variable::CPto | Variable::KPto | Variable::LatchHold | Variable::DeclutchTime => {}
    }
}

/// The law with another hold time: T_L of latching, T_D of declutching (other laws as
/// they are: the CLI refuses the variable for them).
fn with_hold(control: Control, variable: Variable, value: f64) -> Control {
    match (control, variable) {
        (Control::Latching { latched, .. }, Variable::LatchHold) => Control::Latching {
            hold: value,
            latched,
        },
        (Control::Declutching { declutched, .. }, Variable::DeclutchTime) => Control::Declutching {
            duration: value,
            declutched,
        },
        (c, _) => c,
    }
}

/// One evaluation's outcome, before the search's bookkeeping: the objective's power and
/// what the objective measured on the way.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Point {
    /// The objective's power, W.
    pub power: f64,
    /// With `margin`: the nearest bifurcation within 2δ (its signed distance in c_PTO and
    /// its kind), `None` when none lies there.
    pub margin: Option<(f64, &'static str)>,
    /// With `basin-weighted`: each attractor's `[fraction, power]`.
    pub attractors: Option<Vec<[f64; 2]>>,
    /// With `seeds`: each record's power, W.
    pub seeds: Option<Vec<f64>>,
    /// With a sea of weighted cases: each case's power, W, in the sea's order.
    pub cases: Option<Vec<f64>>,
}

/// What the search maximises, whatever the model: the one-coordinate
/// [`OptimizeCase`] on prescribed motion, or a hull with BEM data
/// ([`hull::HullCase`]). The generated models' traits have generic methods and are not
/// object safe; the search sees the case through this.
pub trait Evaluate: Sync {
    /// The objective's power at `x` (in the order of `bounds`) and its details.
    ///
    /// # Errors
    /// The model's or a run's.
    fn evaluate(&self, bounds: &[Bound], x: &[f64]) -> Result<Point, StudyError>;

    /// The objective's power at `x` alone (the start, the robustness).
    ///
    /// # Errors
    /// As [`evaluate`](Self::evaluate).
    fn power(&self, bounds: &[Bound], x: &[f64]) -> Result<f64, StudyError> {
        Ok(self.evaluate(bounds, x)?.power)
    }

    /// δ of a `margin` objective (the cost then penalises a nearer bifurcation).
    fn margin_delta(&self) -> Option<f64> {
        None
    }
}

impl Evaluate for OptimizeCase {
    fn evaluate(&self, bounds: &[Bound], x: &[f64]) -> Result<Point, StudyError> {
        match self.objective {
            Objective::MeanPower => Ok(Point {
                power: self.mean_power(bounds, x)?,
                ..Point::default()
            }),
            // The window's power and the margin's continuation are independent: in
            // parallel.
            Objective::Margin { delta } => {
                let (p, m) = rayon::join(
                    || self.mean_power(bounds, x),
                    || self.margin(bounds, x, delta),
                );
                Ok(Point {
                    power: p?,
                    margin: m?,
                    ..Point::default()
                })
            }
            Objective::BasinWeighted { .. } => {
                let (power, each) = self.basin_weighted(bounds, x)?;
                Ok(Point {
                    power,
                    attractors: Some(each),
                    ..Point::default()
                })
            }
            Objective::Seeds { .. } => {
                let (power, each) = self.seeds_power(bounds, x)?;
                Ok(Point {
                    power,
                    seeds: Some(each),
                    ..Point::default()
                })
            }
        }
    }

    fn power(&self, bounds: &[Bound], x: &[f64]) -> Result<f64, StudyError> {
        self.objective_power(bounds, x)
    }

    fn margin_delta(&self) -> Option<f64> {
        match self.objective {
            Objective::Margin { delta } => Some(delta),
            _ => None,
        }
    }
}

/// The objective as argmin sees it: the negated mean power, relative to the starting
/// point's, of the point of the unit cube nearest to the vertex, plus the penalty.
struct Problem<'a, C: ?Sized> {
    case: &'a C,
    bounds: &'a [Bound],
    scale: f64,
    log: &'a std::sync::Mutex<Vec<Evaluation>>,
}

impl<C: Evaluate + ?Sized> Problem<'_, C> {
    /// What the search minimises for a power (`None`: the run failed), the squared
    /// distance outside the unit box and the nearest bifurcation's signed distance.
    fn cost_of(&self, power: Option<f64>, outside: f64, margin: Option<f64>) -> f64 {
        let shortfall = match (self.case.margin_delta(), margin) {
            (Some(delta), Some(d)) => (1.0 - d.abs() / delta).max(0.0),
            _ => 0.0,
        };
        power.map_or(FAILED_COST, |p| -p / self.scale)
            + OUTSIDE_PENALTY * outside
            + MARGIN_PENALTY * shortfall * shortfall
    }

    fn evaluate(&self, u: &[f64]) -> (Option<f64>, f64) {
        let clamped: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
        let outside: f64 = u.iter().zip(&clamped).map(|(a, b)| (a - b) * (a - b)).sum();
        let x: Vec<f64> = self
            .bounds
            .iter()
            .zip(&clamped)
            .map(|(b, &v)| b.value_at(v))
            .collect();
        let result = self.case.evaluate(self.bounds, &x);
        let mut log = self.log.lock().unwrap_or_else(|e| e.into_inner());
        let index = log.len();
        let (power, point, error) = match result {
            // A power that is not a number would make every comparison of the simplex
            // false (argmin then stops with "unreachable point"): a failed run instead.
            Ok(p) if !p.power.is_finite() => (
                None,
                Point::default(),
                Some(format!("mean power {}", p.power)),
            ),
            Ok(p) => (Some(p.power), p, None),
            Err(e) => (None, Point::default(), Some(e.to_string())),
        };
        let nearest = point.margin;
        log.push(Evaluation {
            index,
            x,
            mean_power_w: power,
            margin: nearest.map(|m| m.0),
            bifurcation: nearest.map(|m| m.1),
            attractors: point.attractors,
            seeds: point.seeds,
            cases: point.cases,
            clamped: outside > 0.0,
            error,
            cost: f64::NAN,
        });
        let cost = self.cost_of(power, outside, nearest.map(|m| m.0));
        if let Some(e) = log.last_mut() {
            e.cost = cost;
        }
        (power, cost)
    }
}

impl<C: Evaluate + ?Sized> CostFunction for Problem<'_, C> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.evaluate(u).1)
    }
}

/// Maximises the case's mean power over `bounds`' variables from `start` (each inside its
/// bounds; the middle of the bounds when `None`).
///
/// # Errors
/// A run at the starting point fails, or argmin reports an error.
pub fn optimize<C: Evaluate + ?Sized>(
    case: &C,
    bounds: &[Bound],
    start: Option<&[f64]>,
    options: &OptimizeOptions,
) -> Result<OptimizeReport, StudyError> {
    let n = bounds.len();
    let log = std::sync::Mutex::new(Vec::new());
    // The start and its power (the scan's own evaluation of its best point).
    let (start, p0) = match (start, options.scan) {
        (Some(s), _) => (s.to_vec(), case.power(bounds, s)?),
        (None, 0) => {
            let middle: Vec<f64> = bounds.iter().map(|b| 0.5 * (b.lo + b.hi)).collect();
            let p0 = case.power(bounds, &middle)?;
            (middle, p0)
        }
        (None, k) => scan_start(case, bounds, k, &log)?,
    };
    if !p0.is_finite() {
        return Err(StudyError::Optimize(format!(
            "the starting point's mean power is {p0} (its run grows without bound): expected \
             a finite power to scale the search by; choose another START"
        )));
    }
    let problem = Problem {
        case,
        bounds,
        scale: if p0.abs() > 0.0 { p0.abs() } else { 1.0 },
        log: &log,
    };
    let u0: Vec<f64> = bounds
        .iter()
        .zip(&start)
        .map(|(b, &x)| b.unit_of(x))
        .collect();
    // The initial simplex: the start and a step of a quarter of each range towards the
    // middle (inside the bounds from any start).
    let mut simplex = vec![u0.clone()];
    for i in 0..n {
        let mut v = u0.clone();
        v[i] += if v[i] <= 0.5 { 0.25 } else { -0.25 };
        simplex.push(v);
    }
    // The scan's evaluations were costed before the scale was known.
    for e in log.lock().unwrap_or_else(|e| e.into_inner()).iter_mut() {
        e.cost = problem.cost_of(e.mean_power_w, 0.0, e.margin);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(options.tolerance)
        .map_err(|e| StudyError::Optimize(format!("Nelder–Mead: {e}")))?;
    let run = Executor::new(problem, solver)
        .configure(|s| s.max_iters(options.max_iters))
        .run();
    let (iterations, termination, failed) = match run {
        Ok(result) => {
            let state = result.state();
            (
                state.get_iter(),
                state.get_termination_status().to_string(),
                None,
            )
        }
        // The iterations made are argmin's to know, and gone with its error.
        Err(e) => (0, "failed".to_owned(), Some(format!("Nelder–Mead: {e}"))),
    };
    let evaluations = log.into_inner().unwrap_or_else(|e| e.into_inner());
    // The evaluation of least cost (the simplex's best vertex is one of them).
    let best = evaluations
        .iter()
        .filter(|e| !e.clamped)
        .filter_map(|e| e.mean_power_w.map(|p| (p, e)))
        .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost));
    let (mean_power_w, optimum, margin) = match best {
        Some((p, e)) => (p, e.x.clone(), e.margin),
        None => (p0, start.clone(), None),
    };
    let robustness = robustness(
        case,
        bounds,
        &optimum,
        mean_power_w,
        options.robustness_step,
    );
    Ok(OptimizeReport {
        variables: bounds.iter().map(|b| b.variable.name()).collect(),
        bounds: bounds.iter().map(|b| [b.lo, b.hi]).collect(),
        start,
        optimum,
        mean_power_w,
        margin,
        iterations,
        termination,
        failed,
        evaluations,
        robustness,
    })
}

/// The start of a scanned search: the middle of the bounds and `points` Halton points of
/// the unit box (bases 2, 3, 5, …, one per variable; the middle not repeated), evaluated in
/// order and logged; the
/// one of largest power, and that power. Their costs are made again once the scale (that
/// power) is known.
fn scan_start<C: Evaluate + ?Sized>(
    case: &C,
    bounds: &[Bound],
    points: usize,
    log: &std::sync::Mutex<Vec<Evaluation>>,
) -> Result<(Vec<f64>, f64), StudyError> {
    let problem = Problem {
        case,
        bounds,
        scale: 1.0,
        log,
    };
    let middle = vec![0.5; bounds.len()];
    // (In one variable the first Halton point is the middle itself: not twice.)
    let halton: Vec<Vec<f64>> = (1u64..)
        .map(|i| {
            HALTON_BASES[..bounds.len()]
                .iter()
                .map(|&b| super::attractors::halton(i, b))
                .collect::<Vec<f64>>()
        })
        .filter(|u| *u != middle)
        .take(points)
        .collect();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for u in std::iter::once(middle).chain(halton) {
        if let (Some(p), _) = problem.evaluate(&u)
            && best.as_ref().is_none_or(|b| p > b.0)
        {
            best = Some((p, u));
        }
    }
    let Some((p, u)) = best else {
        return Err(StudyError::Optimize(format!(
            "no point of the scan ({} evaluations) had a finite mean power",
            points + 1
        )));
    };
    Ok((
        bounds.iter().zip(&u).map(|(b, &v)| b.value_at(v)).collect(),
        p,
    ))
}

/// The power at `optimum` with each variable in turn × (1 ± step) (the variables in
/// parallel, collected in order).
fn robustness<C: Evaluate + ?Sized>(
    case: &C,
    bounds: &[Bound],
    optimum: &[f64],
    best: f64,
    step: f64,
) -> Vec<Robustness> {
    use rayon::prelude::*;
    bounds
        .par_iter()
        .enumerate()
        .map(|(i, b)| {
            let at = |factor: f64| {
                let mut x = optimum.to_vec();
                x[i] *= factor;
                (x[i], case.power(bounds, &x).ok())
            };
            let (lo, plo) = at(1.0 - step);
            let (hi, phi) = at(1.0 + step);
            let change = |p: Option<f64>| p.map(|p| p / best - 1.0);
            Robustness {
                variable: b.variable.name(),
                x: [lo, hi],
                mean_power_w: [plo, phi],
                change: [change(plo), change(phi)],
            }
        })
        .collect()
}

pub mod hull;

#[cfg(test)]
mod tests;
