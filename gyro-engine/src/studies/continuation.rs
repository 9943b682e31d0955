//! Periodic orbits of the gyro followed in a parameter (`gyro-sim continuation`): the
//! PTO damping, the forcing period or the pitch amplitude of a harmonic case.
//!
//! The starting orbit comes from a simulation: the steady state of `regime` at the start
//! of the range (from rest or a given state) gives its period in forcing periods K (its
//! branch count, or `subharmonic` when given) and its winding m (a rotation turns ε by
//! 2π m per K periods); shooting then converges it. The branch is continued with
//! [`periodic::continue_branch`](crate::periodic::continue_branch), its folds, period
//! doublings and Neimark–Sacker points located, and at each period doubling the doubled
//! branch followed too (up to a number of branches).

use super::StudyError;
use super::regime::{RegimeOptions, steady_state};
use crate::analysis::BranchCount;
use crate::equations::{Equations, Jacobian};
use crate::excitation::{Excitation, Harmonic};
use crate::integrate::Options;
use crate::model::EquationOfMotion;
use crate::periodic::{
    Branch, BranchPoint, Complex, ContinuationOptions, Family, Orbit, Shooting, ShootingError,
    Variational, continue_branch, flow, shoot, switch_at_period_doubling,
};
use serde::Serialize;

/// The parameter continued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    /// c_PTO, N m s/rad.
    CPto,
    /// The forcing period T, s.
    Period,
    /// The pitch amplitude θ_a, degrees.
    PitchDeg,
}

impl Parameter {
    /// Every parameter.
    pub const ALL: [Parameter; 3] = [Parameter::CPto, Parameter::Period, Parameter::PitchDeg];

    /// `c-pto`, `period`, `pitch-deg` (the CLI's names).
    pub fn name(self) -> &'static str {
        match self {
            Parameter::CPto => "c-pto",
            Parameter::Period => "period",
            Parameter::PitchDeg => "pitch-deg",
        }
    }

    /// One line on what it is, with its unit.
    pub fn about(self) -> &'static str {
        match self {
            Parameter::CPto => "the PTO damping c_PTO, N m s/rad",
            Parameter::Period => "the forcing period T, s",
            Parameter::PitchDeg => "the pitch amplitude θ_a, degrees",
        }
    }
}

impl std::str::FromStr for Parameter {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Parameter::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("expected c-pto, period or pitch-deg, found {s}"))
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The harmonic case whose one number the parameter replaces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// [roll, pitch, yaw] amplitudes, degrees.
    pub amplitude_deg: [f64; 3],
    /// Forcing period, s.
    pub period: f64,
    /// PTO damping, N m s/rad.
    pub c_pto: f64,
}

impl Case {
    /// The case with the parameter at `p`.
    pub fn at(&self, param: Parameter, p: f64) -> Case {
        let mut c = *self;
        match param {
            Parameter::CPto => c.c_pto = p,
            Parameter::Period => c.period = p,
            Parameter::PitchDeg => c.amplitude_deg[1] = p,
        }
        c
    }
}

/// Settings of a continuation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuationSettings {
    /// The parameter.
    pub parameter: Parameter,
    /// Start and end of its range.
    pub from: f64,
    /// End of the range.
    pub to: f64,
    /// The starting simulation's initial state `[ε0, ε̇0]` (rest by default).
    pub from_state: [f64; 2],
    /// The orbit's period in forcing periods, if not the starting simulation's.
    pub subharmonic: Option<usize>,
    /// Forcing periods of the starting simulation's transient.
    pub transient_periods: usize,
    /// Branches followed in all (the first, and the doubled ones from its period
    /// doublings, breadth first).
    pub max_branches: usize,
    /// The integrator's tolerance for shooting.
    pub tol: f64,
}

impl ContinuationSettings {
    /// `parameter` from `from` to `to`, from rest, at most 3 branches, tolerance 1e-11.
    pub fn new(parameter: Parameter, from: f64, to: f64) -> Self {
        ContinuationSettings {
            parameter,
            from,
            to,
            from_state: [0.0, 0.0],
            subharmonic: None,
            transient_periods: 100,
            max_branches: 3,
            tol: 1e-11,
        }
    }
}

/// The gyro in one harmonic case, with its Jacobian: a [`Variational`] system (also what
/// the attractor census shoots its periodic steady states with).
pub(crate) struct GyroAt<'a, M: ?Sized> {
    pub model: &'a M,
    pub jacobian: &'a Jacobian,
    pub waves: Harmonic,
    pub c_pto: f64,
}

impl<M: EquationOfMotion + Sync + ?Sized> Variational<2> for GyroAt<'_, M> {
    fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
        let m = self.waves.motion(t);
        [y[1], self.model.eps_ddot(y[0], y[1], &m, self.c_pto)]
    }
    fn jacobian(&self, t: f64, y: &[f64; 2]) -> [[f64; 2]; 2] {
        self.jacobian
            .eval(y[0], y[1], &self.waves.motion(t), self.c_pto)
    }
    fn integrand(&self, _t: f64, y: &[f64; 2]) -> f64 {
        self.c_pto * y[1] * y[1]
    }
}

/// The family of orbits of K forcing periods, winding m, in the parameter.
struct GyroFamily<'a> {
    model: &'a Equations,
    jacobian: &'a Jacobian,
    case: Case,
    parameter: Parameter,
    forcing_periods: usize,
    winding: i64,
    options: Options,
}

impl GyroFamily<'_> {
    fn waves(&self, p: f64) -> Result<Harmonic, String> {
        let c = self.case.at(self.parameter, p);
        Harmonic::from_degrees(c.amplitude_deg, c.period).map_err(|e| e.to_string())
    }
}

impl<'a> Family<2> for GyroFamily<'a> {
    type System = GyroAt<'a, Equations>;

    fn at(&self, p: f64) -> Result<GyroAt<'a, Equations>, String> {
        let c = self.case.at(self.parameter, p);
        if !(c.c_pto.is_finite() && c.c_pto >= 0.0) {
            return Err(format!("c_PTO = {} is not a damping", c.c_pto));
        }
        Ok(GyroAt {
            model: self.model,
            jacobian: self.jacobian,
            waves: self.waves(p)?,
            c_pto: c.c_pto,
        })
    }

    fn shooting(&self, p: f64, multiple: usize) -> Shooting<2> {
        let period = self.case.at(self.parameter, p).period;
        let t0 = self.waves(p).map_or(0.0, |w| w.pitch_maximum(0));
        let k = (self.forcing_periods * multiple) as f64;
        let mut s = Shooting::new(t0, k * period);
        s.shift = [
            std::f64::consts::TAU * (self.winding * multiple as i64) as f64,
            0.0,
        ];
        s.options = self.options;
        s
    }
}

/// One orbit of a branch, as `--json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrbitPoint {
    /// The parameter's value.
    pub param: f64,
    /// c_PTO there, N m s/rad.
    pub c_pto: f64,
    /// ε̇_m at the orbit's forcing periods (its K strobe values), rad/s.
    pub eps_dot_strobe: Vec<f64>,
    /// The Floquet multipliers `[re, im]`, by decreasing modulus.
    pub multipliers: Vec<Complex>,
    /// All multipliers inside the unit circle.
    pub stable: bool,
    /// Mean absorbed power over the orbit, W.
    pub mean_power_w: f64,
}

/// A located bifurcation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BifurcationPoint {
    /// `fold`, `period-doubling`, `neimark-sacker` or `branch-point`.
    pub kind: &'static str,
    /// The orbit there.
    #[serde(flatten)]
    pub orbit: OrbitPoint,
    /// The index in the branch's `points` of the point after which it lies.
    pub after_point: usize,
}

/// One continued branch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BranchReport {
    /// The orbits' period in forcing periods.
    pub forcing_periods: usize,
    /// Turns of ε per orbit period (0 for an oscillation).
    pub winding: i64,
    /// Why it ended: `reached`, `out-of-bounds`, `step-too-small`, `max-points`,
    /// `bifurcation-limit`, or `period-doubling` (it is a doubled branch, and met the
    /// period doubling it was born at).
    pub end: &'static str,
    /// Its orbits, along the branch.
    pub points: Vec<OrbitPoint>,
    /// Its bifurcations, along the branch.
    pub bifurcations: Vec<BifurcationPoint>,
}

/// What `gyro-sim continuation --json` prints besides the case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContinuationReport {
    /// The parameter's CLI name.
    pub parameter: &'static str,
    /// The branches: the first, then the doubled ones.
    pub branches: Vec<BranchReport>,
}

impl From<ShootingError> for StudyError {
    fn from(e: ShootingError) -> Self {
        StudyError::Continuation(e.to_string())
    }
}

/// Continues the orbit found at `settings.from` across the range.
///
/// # Errors
/// The starting simulation fails or is not periodic (without `subharmonic`), shooting
/// does not converge at the start, an integration fails.
pub fn continuation(
    model: &Equations,
    jacobian: &Jacobian,
    case: &Case,
    settings: &ContinuationSettings,
) -> Result<ContinuationReport, StudyError> {
    let (family, start) = start(model, jacobian, case, settings)?;
    let opts = options(settings.from, settings.to);
    let first = continue_branch::<_, 2, 7>(&family, 1, start, settings.from, &opts)?;
    let mut queue = vec![first];
    let mut done: Vec<Branch<2>> = Vec::new();
    while let Some(b) = queue.pop() {
        for pd in b
            .bifurcations
            .iter()
            .filter(|x| x.kind.name() == "period-doubling")
        {
            if done.len() + queue.len() + 1 >= settings.max_branches {
                break;
            }
            if let Ok(d) =
                switch_at_period_doubling::<_, 2, 7>(&family, b.multiple, &pd.point, &opts)
            {
                queue.insert(0, d);
            }
        }
        done.push(b);
    }
    let branches = done
        .iter()
        .map(|b| report(&family, b))
        .collect::<Result<_, StudyError>>()?;
    Ok(ContinuationReport {
        parameter: settings.parameter.name(),
        branches,
    })
}

/// The continuation's settings from `from` to `to`: [`ContinuationOptions::new`] with the
/// parameter scaled by the larger end (at least 1).
fn options(from: f64, to: f64) -> ContinuationOptions {
    let mut opts = ContinuationOptions::new(from, to);
    opts.p_scale = from.abs().max(to.abs()).max(1.0);
    opts
}

/// The family of the starting simulation's orbit and that orbit, converged by shooting at
/// `settings.from`.
fn start<'a>(
    model: &'a Equations,
    jacobian: &'a Jacobian,
    case: &Case,
    settings: &ContinuationSettings,
) -> Result<(GyroFamily<'a>, Orbit<2>), StudyError> {
    let (k, m, y0) = starting_orbit(model, case, settings)?;
    let family = GyroFamily {
        model,
        jacobian,
        case: *case,
        parameter: settings.parameter,
        forcing_periods: k,
        winding: m,
        options: Options::with_tolerances(settings.tol, settings.tol),
    };
    let p0 = settings.from;
    let sys = family.at(p0).map_err(StudyError::Continuation)?;
    let orbit = shoot::<_, 2, 7>(&sys, &family.shooting(p0, 1), y0)?;
    Ok((family, orbit))
}

/// A bifurcation met along an orbit's branch, and how far it is from the orbit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BoundingBifurcation {
    /// `fold`, `period-doubling`, `neimark-sacker` or `branch-point`.
    pub kind: &'static str,
    /// The parameter there.
    pub param: f64,
    /// c_PTO there, N m s/rad.
    pub c_pto: f64,
    /// Its parameter less the orbit's (negative below it), in the parameter's unit.
    pub margin: f64,
    /// The margin over the orbit's parameter (`margin / |p|`; the margin itself at p = 0).
    pub margin_relative: f64,
    /// The Floquet multipliers there, `[re, im]`.
    pub multipliers: Vec<Complex>,
}

/// The first bifurcation on each side of an orbit along its branch: where the orbit, as
/// the parameter moves away, loses its stability or ceases to exist. (Each side's is the
/// nearer of the first bifurcations met following the branch each way that lie on it.)
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrbitBounds {
    /// The orbit's parameter.
    pub param: f64,
    /// The orbit's period in forcing periods.
    pub forcing_periods: usize,
    /// Its winding (turns of ε per orbit period).
    pub winding: i64,
    /// Whether the orbit is stable.
    pub stable: bool,
    /// Its Floquet multipliers, `[re, im]`.
    pub multipliers: Vec<Complex>,
    /// The nearest bifurcation below the orbit's parameter, within the range.
    pub below: Option<BoundingBifurcation>,
    /// The nearest above it.
    pub above: Option<BoundingBifurcation>,
}

impl OrbitBounds {
    /// The nearer of the two (below on a tie).
    pub fn nearest(&self) -> Option<&BoundingBifurcation> {
        match (&self.below, &self.above) {
            (Some(b), Some(a)) if a.margin.abs() < b.margin.abs() => Some(a),
            (Some(b), _) => Some(b),
            (None, a) => a.as_ref(),
        }
    }
}

/// The bifurcations bounding the orbit that the starting simulation of `settings` (at
/// `settings.from`; `settings.to` is not used) reaches, searched for by continuation
/// toward both ends of `range`:
/// each way the branch is followed to its first bifurcation (past a fold it would go on
/// along the unstable orbits, which the orbit at `from` does not meet).
///
/// # Errors
/// As [`continuation`]'s: the starting simulation is not periodic, shooting fails.
pub fn bounding_bifurcations(
    model: &Equations,
    jacobian: &Jacobian,
    case: &Case,
    settings: &ContinuationSettings,
    range: (f64, f64),
) -> Result<OrbitBounds, StudyError> {
    let (family, orbit) = start(model, jacobian, case, settings)?;
    let p0 = settings.from;
    let first = |to: f64| -> Result<Option<BoundingBifurcation>, StudyError> {
        if to == p0 {
            return Ok(None);
        }
        let mut opts = options(p0, to);
        opts.max_bifurcations = 1;
        let b = continue_branch::<_, 2, 7>(&family, 1, orbit.clone(), p0, &opts)?;
        let b = report(&family, &b)?;
        Ok(b.bifurcations.into_iter().next().map(|x| {
            let margin = x.orbit.param - p0;
            BoundingBifurcation {
                kind: x.kind,
                param: x.orbit.param,
                c_pto: x.orbit.c_pto,
                margin,
                margin_relative: if p0 == 0.0 { margin } else { margin / p0.abs() },
                multipliers: x.orbit.multipliers,
            }
        }))
    };
    let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
    // Each way's first bifurcation, sorted by the side it lies on: a branch that leaves
    // toward one end can turn (its orbit there nearly vertical in the parameter) and meet
    // its bifurcation on the other side.
    let found = [first(lo.min(p0))?, first(hi.max(p0))?];
    let nearest_on = |below: bool| {
        found
            .iter()
            .flatten()
            .filter(|b| (b.margin < 0.0) == below)
            .min_by(|a, b| a.margin.abs().total_cmp(&b.margin.abs()))
            .cloned()
    };
    Ok(OrbitBounds {
        param: p0,
        forcing_periods: family.forcing_periods,
        winding: family.winding,
        stable: orbit.is_stable(),
        multipliers: orbit.multipliers.clone(),
        below: nearest_on(true),
        above: nearest_on(false),
    })
}

/// K, m and the state at a pitch maximum, from the starting simulation.
fn starting_orbit(
    model: &Equations,
    case: &Case,
    settings: &ContinuationSettings,
) -> Result<(usize, i64, [f64; 2]), StudyError> {
    let c = case.at(settings.parameter, settings.from);
    let waves = Harmonic::from_degrees(c.amplitude_deg, c.period)?;
    let ropts = RegimeOptions {
        transient_periods: settings.transient_periods,
        lyapunov_periods: 0,
        rtol: 1e-10,
        atol: 1e-10,
        y0: settings.from_state,
        ..RegimeOptions::default()
    };
    let steady = steady_state(model, &waves, c.c_pto, &ropts)?;
    let k = match (settings.subharmonic, steady.summary.branches) {
        (Some(k), _) => k,
        (None, BranchCount::Periodic(k)) => k,
        (None, other) => {
            return Err(StudyError::Continuation(format!(
                "the steady state at the start of the range is {} (not periodic): give the \
                 orbit's period in forcing periods (--subharmonic) and a state near it",
                other.classification()
            )));
        }
    };
    // The winding: how far ε turns over K periods from the window's start.
    let y = steady.start_state;
    let t0 = steady.window[0];
    let end = crate::simulate::run(
        model,
        &waves,
        &crate::simulate::RunConfig {
            t0,
            t_end: t0 + k as f64 * c.period,
            y0: y,
            pto: crate::pto::PtoLaw::Constant(c.c_pto).into(),
            integrator: crate::simulate::Integrator::Dop853(Options::with_tolerances(1e-10, 1e-10)),
        },
        &mut (),
    )?;
    let m = ((end.y[0] - y[0]) / std::f64::consts::TAU).round() as i64;
    Ok((k, m, y))
}

/// A branch as the JSON prints it: each orbit's strobe values, multipliers and power.
///
/// A fold of a branch of K forcing periods (K even) where the orbit's ε̇_m cycle repeats
/// after K/2 periods is the period doubling of the orbit of K/2 periods at which this
/// branch is born, seen from the doubled branch (the orbit and its copy K/2 periods later
/// meet there, and the branch turns onto that copy): it is reported as a period doubling
/// and the branch ends there (`end: "period-doubling"`), since beyond it the points
/// retrace the same orbits.
fn report(family: &GyroFamily<'_>, b: &Branch<2>) -> Result<BranchReport, StudyError> {
    let point = |p: &BranchPoint<2>| orbit_point(family, b.multiple, p);
    let mut points: Vec<OrbitPoint> = b.points.iter().map(point).collect::<Result<_, _>>()?;
    let mut bifurcations = Vec::with_capacity(b.bifurcations.len());
    let mut end = b.end.name();
    for x in &b.bifurcations {
        let orbit = point(&x.point)?;
        let born_here = x.kind.name() == "fold" && repeats_at_half(&orbit.eps_dot_strobe);
        bifurcations.push(BifurcationPoint {
            kind: if born_here {
                "period-doubling"
            } else {
                x.kind.name()
            },
            orbit,
            after_point: x.after,
        });
        if born_here {
            points.truncate(x.after + 1);
            end = "period-doubling";
            break;
        }
    }
    Ok(BranchReport {
        forcing_periods: family.forcing_periods * b.multiple,
        winding: family.winding * b.multiple as i64,
        end,
        points,
        bifurcations,
    })
}

/// Whether an even cycle of ε̇_m repeats after half its length, to 0.1 % of its largest
/// value.
fn repeats_at_half(strobe: &[f64]) -> bool {
    let k = strobe.len();
    let scale = strobe.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    k >= 2
        && k.is_multiple_of(2)
        && (0..k / 2).all(|i| (strobe[i] - strobe[i + k / 2]).abs() <= 1e-3 * scale)
}

fn orbit_point(
    family: &GyroFamily<'_>,
    multiple: usize,
    p: &BranchPoint<2>,
) -> Result<OrbitPoint, StudyError> {
    let orbit: &Orbit<2> = &p.orbit;
    let sys = family.at(p.p).map_err(StudyError::Continuation)?;
    let s = family.shooting(p.p, multiple);
    let n = family.forcing_periods * multiple;
    let period = s.period / n as f64;
    // ε̇ at each forcing period of the orbit, one period's flow at a time.
    let mut y = orbit.y0;
    let mut strobe = Vec::with_capacity(n);
    for j in 0..n {
        strobe.push(y[1]);
        y = flow::<_, 2, 7>(&sys, s.t0 + j as f64 * period, &y, period, &s.options)?.y;
    }
    Ok(OrbitPoint {
        param: p.p,
        c_pto: family.case.at(family.parameter, p.p).c_pto,
        eps_dot_strobe: strobe,
        multipliers: orbit.multipliers.clone(),
        stable: orbit.is_stable(),
        mean_power_w: orbit.mean_integrand,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::ModelKind;
    use crate::studies::regime;
    use model_spec::Spec;

    fn gyro() -> (Equations, Jacobian) {
        let spec = Spec::default_spec();
        (
            Equations::new(&spec, "default", ModelKind::Full).unwrap(),
            Jacobian::new(&spec, "default").unwrap(),
        )
    }

    /// A continued orbit is the steady state `regime` finds at its parameter: the paper's
    /// rotating case at T = 5 s, 8°, c_PTO = 4,000; mean power within 0.1 %.
    #[test]
    fn a_continued_orbit_is_the_orbit_regime_finds() {
        let (model, jac) = gyro();
        let case = Case {
            amplitude_deg: [0.0, 8.0, 0.0],
            period: 5.0,
            c_pto: 4000.0,
        };
        let settings = ContinuationSettings::new(Parameter::CPto, 4000.0, 4600.0);
        let r = continuation(&model, &jac, &case, &settings).unwrap();
        let b = &r.branches[0];
        assert_eq!(b.forcing_periods, 1);
        assert!(b.winding != 0, "a rotation");
        let waves = Harmonic::from_degrees(case.amplitude_deg, case.period).unwrap();
        for p in [&b.points[0], b.points.last().unwrap()] {
            let steady = regime(&model, None, &waves, p.c_pto, &RegimeOptions::default()).unwrap();
            let rel = (p.mean_power_w - steady.mean_power_w).abs() / steady.mean_power_w;
            assert!(
                rel < 1e-3,
                "c = {}: {} vs {} W",
                p.c_pto,
                p.mean_power_w,
                steady.mean_power_w
            );
            assert!(p.stable, "{p:?}");
        }
        assert_eq!(b.end, "reached");
        assert_eq!(b.points.last().unwrap().param, 4600.0);
    }

    /// The paper's optimum at T = 5 s, 8° sits on a cliff: the rotating orbit folds. The
    /// issue that asked for this (from the Lyapunov exponent of brute-force runs: −0.265,
    /// −0.197, −0.113 /s at c = 5,825, 5,850, 5,875) put the fold near c ≈ 5,890; ours,
    /// located by continuation: 5,890.05, a multiplier at +1 to 1e-6, the orbit unstable
    /// past it (back toward smaller c).
    #[test]
    fn the_rotating_orbit_at_five_seconds_folds_near_5890() {
        let (model, jac) = gyro();
        let case = Case {
            amplitude_deg: [0.0, 8.0, 0.0],
            period: 5.0,
            c_pto: 5000.0,
        };
        let settings = ContinuationSettings::new(Parameter::CPto, 5000.0, 7000.0);
        let r = continuation(&model, &jac, &case, &settings).unwrap();
        let b = &r.branches[0];
        let folds: Vec<&BifurcationPoint> =
            b.bifurcations.iter().filter(|x| x.kind == "fold").collect();
        assert_eq!(folds.len(), 1, "{:?}", b.bifurcations);
        let f = &folds[0].orbit;
        assert!((f.param - 5890.0).abs() < 5.0, "{}", f.param);
        assert!(
            (f.multipliers[0][0] - 1.0).abs() < 1e-6,
            "{:?}",
            f.multipliers
        );
        let after = b.points.last().unwrap();
        assert!(!after.stable && after.param < f.param, "{after:?}");
    }

    /// At 0.3 Hz, 8°, the coexisting orbits of c_PTO = 0 do not last: the paper's period-2
    /// orbit (ε̇_m 1.744, −1.279 rad/s) folds at c_PTO ≈ 40.8 N m s/rad, and the period-4
    /// orbit of the largest basin is born at c_PTO ≈ 2.17 by a period doubling (its ε̇_m
    /// pairs meet there: the branch, followed from 0, turns onto its own copy two periods
    /// later, so it is reported as that period doubling and ends there).
    #[test]
    fn the_coexisting_orbits_at_0_3_hz_end_at_small_dampings() {
        let (model, jac) = gyro();
        let case = Case {
            amplitude_deg: [0.0, 8.0, 0.0],
            period: 1.0 / 0.3,
            c_pto: 0.0,
        };
        let run = |state: [f64; 2], to: f64| {
            let settings = ContinuationSettings {
                from_state: state,
                max_branches: 1,
                ..ContinuationSettings::new(Parameter::CPto, 0.0, to)
            };
            continuation(&model, &jac, &case, &settings)
                .unwrap()
                .branches
                .remove(0)
        };
        let p2 = run([-2.3039761421335987, -2.410832017708941], 60.0);
        assert_eq!(p2.forcing_periods, 2);
        let s = &p2.points[0].eps_dot_strobe;
        assert!(
            (s[0] + 1.2793).abs() < 1e-3 && (s[1] - 1.7439).abs() < 1e-3,
            "{s:?}"
        );
        let kinds: Vec<(&str, f64)> = p2
            .bifurcations
            .iter()
            .map(|b| (b.kind, b.orbit.param))
            .collect();
        assert_eq!(kinds.len(), 1, "{kinds:?}");
        assert_eq!(kinds[0].0, "fold");
        assert!((kinds[0].1 - 40.8).abs() < 0.1, "{kinds:?}");
        let p4 = run([-1.5185779787361506, 0.9225013156243929], 300.0);
        assert_eq!((p4.forcing_periods, p4.end), (4, "period-doubling"));
        let b = &p4.bifurcations[0];
        assert_eq!(b.kind, "period-doubling");
        assert!((2.1..2.2).contains(&b.orbit.param), "{}", b.orbit.param);
        assert!(
            repeats_at_half(&b.orbit.eps_dot_strobe),
            "{:?}",
            b.orbit.eps_dot_strobe
        );
        assert!(
            p4.points
                .iter()
                .all(|p| p.stable && p.param <= b.orbit.param)
        );
    }

    #[test]
    fn cycles_that_repeat_at_half_their_length() {
        assert!(repeats_at_half(&[3.0, -2.0, 3.001, -2.0]));
        assert!(!repeats_at_half(&[3.0, -2.0, 3.1, -2.0]));
        assert!(!repeats_at_half(&[3.0, -2.0, 3.0]));
    }

    /// The best fixed c_PTO of the paper's sweep at T = 5 s, 8° (5,750, where the rotating
    /// orbit gives 11.58 kW) is bounded above by that fold and below by a branch point:
    /// the multiplier that reaches +1 at the fold passes +1 there too (rising as c_PTO
    /// falls), but the branch goes straight on into unstable rotations. The paper's
    /// ramp finds rotation from c_PTO ≈ 3,360 (figures/README.md, Fig. 13).
    #[test]
    fn the_optimum_at_five_seconds_lies_between_a_branch_point_and_the_fold() {
        let (model, jac) = gyro();
        let case = Case {
            amplitude_deg: [0.0, 8.0, 0.0],
            period: 5.0,
            c_pto: 5750.0,
        };
        let settings = ContinuationSettings::new(Parameter::CPto, 5750.0, 5750.0);
        let b = bounding_bifurcations(&model, &jac, &case, &settings, (0.0, 20000.0)).unwrap();
        assert!(b.stable && b.winding != 0, "{b:?}");
        let above = b.above.as_ref().expect("a bifurcation above");
        assert_eq!(above.kind, "fold");
        assert!((above.param - 5890.05).abs() < 0.1, "{above:?}");
        assert!((above.margin - (above.param - 5750.0)).abs() < 1e-9);
        assert!((above.margin_relative - above.margin / 5750.0).abs() < 1e-12);
        let below = b.below.as_ref().expect("a bifurcation below");
        assert_eq!(below.kind, "branch-point", "{below:?}");
        assert!((2880.0..3285.0).contains(&below.param), "{below:?}");
        assert!((below.multipliers[0][0] - 1.0).abs() < 1e-6, "{below:?}");
        assert_eq!(b.nearest(), Some(above));
    }
}
