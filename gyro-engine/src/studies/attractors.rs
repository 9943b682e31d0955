//! Coexisting attractors and their basins (`gyro-sim attractors`, `gyro-sim basins`).
//!
//! A run from rest finds one attractor, and which one can depend on the tolerance. A
//! census runs the steady state of [`regime`](super::regime) from many initial states
//! `[ε0, ε̇0]` and groups the outcomes into attractors: two steady states are the same
//! attractor when they are both periodic with the same number of branches N and their
//! stroboscopic cycles ε̇_m agree up to a cyclic shift within the branch test's 0.5 %
//! rule, and rotate (or not) the same way; or when they are both not periodic (chaotic or
//! undetermined), rotate alike, and the ranges of their ε̇_m overlap. An attractor's basin
//! fraction is the share of the initial states that reach it.
//!
//! A periodic steady state may still be converging when its window is classified: near
//! a period doubling (the 0.3 Hz period-4 orbit at 8° has λ ≈ −0.009 /s) the distance to
//! the orbit shrinks by only e^{−3} over 100 periods, and two starts on the same orbit
//! then differ by more than 0.5 %. With the full model of one gimbal and its Jacobian,
//! each periodic steady state is therefore first converged onto its periodic orbit by
//! shooting (Newton on the map of K forcing periods from the window's start, the
//! monodromy matrix from the variational equations; `periodic::shoot`), and its ε̇_m cycle
//! taken from that orbit. The orbit is kept only when Newton converges to a stable orbit
//! whose cycle matches the simulated one within 5 % and has no shorter period (a period-4
//! state near its doubling could otherwise converge onto the unstable period-2 orbit it
//! doubled from, a fixed point of the same map); otherwise the state is simulated 100
//! periods further and shot again, up to three times, before the simulated cycle stands.
//! The orbit's Floquet multipliers are reported with the attractor.
//!
//! The census's initial states are a Halton sequence (bases 2 and 3) shifted by a random
//! offset from the seed (a Cranley–Patterson rotation): evenly spread, so that fractions
//! converge like 1/N rather than 1/√N, and reproducible. The basins are a regular grid.
//! Every state is run independently and the results are grouped in input order, so the
//! census does not depend on the thread count.

use super::continuation::GyroAt;
use super::regime::{RegimeOptions, SteadyState, lyapunov_at, steady_group, steady_state};
use super::{Progress, StudyError};
use crate::analysis::{BranchCount, BranchCriterion};
use crate::equations::Jacobian;
use crate::excitation::Harmonic;
use crate::integrate::Options;
use crate::model::EquationOfMotion;
use crate::periodic::{Complex, Shooting, flow, shoot};
use crate::pto::PtoLaw;
use crate::simulate::{OneCoordinate, RunConfig, study_integrator};
use serde::Serialize;

/// Settings of a census.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttractorOptions {
    /// How many initial states (default 64).
    pub samples: usize,
    /// The range of ε0, rad (default −π to π).
    pub eps0_range: (f64, f64),
    /// The range of ε̇0, rad/s (default −3 to 3).
    pub eps_dot0_range: (f64, f64),
    /// The seed of the sequence's offset.
    pub seed: u64,
    /// The steady state of each run (its `y0` is ignored).
    pub regime: RegimeOptions,
}

impl Default for AttractorOptions {
    fn default() -> Self {
        AttractorOptions {
            samples: 64,
            eps0_range: (-std::f64::consts::PI, std::f64::consts::PI),
            eps_dot0_range: (-3.0, 3.0),
            seed: 0,
            regime: RegimeOptions::default(),
        }
    }
}

/// One attractor of a census.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Attractor {
    /// The number of branches of ε̇_m (its period in forcing periods), `None` if not
    /// periodic.
    pub branches: Option<usize>,
    /// No N ≤ 16 fits.
    pub chaotic: bool,
    /// `periodic`, `chaotic` or `undetermined`.
    pub classification: &'static str,
    /// ε̇ never changes sign.
    pub rotation: bool,
    /// `positive`, `negative` (the sign of ε̇ of a rotation) or `none`.
    pub rotation_direction: &'static str,
    /// The share of the initial states that reach it.
    pub basin_fraction: f64,
    /// How many initial states reach it.
    pub samples: usize,
    /// Mean absorbed power over the window, W.
    pub mean_power_w: f64,
    /// One period of ε̇_m (N values, from the largest), or for a non-periodic attractor its
    /// range [min, max], rad/s.
    pub eps_dot_strobe: Vec<f64>,
    /// The largest Lyapunov exponent, 1/s (the full model of one gimbal only).
    pub lyapunov_per_s: Option<f64>,
    /// The Floquet multipliers `[re, im]` of its periodic orbit (of `branches` forcing
    /// periods), by decreasing modulus, when it was converged by shooting (the full model
    /// of one gimbal; `None` otherwise).
    pub floquet_multipliers: Option<Vec<Complex>>,
    /// An initial state that reaches it, `[ε0, ε̇0]`.
    pub initial_state: [f64; 2],
}

/// The attractors found from a set of initial states.
#[derive(Clone, Debug, PartialEq)]
pub struct Census {
    /// The initial states, in input order.
    pub initial_states: Vec<[f64; 2]>,
    /// The attractor each initial state reached (an index into `attractors`).
    pub labels: Vec<usize>,
    /// The attractors, by decreasing basin fraction (the first found first among equals).
    pub attractors: Vec<Attractor>,
}

/// `samples` initial states spread over the ranges: the Halton sequence in bases 2 and 3,
/// rotated by an offset drawn from `seed`.
pub fn quasi_random_states(opts: &AttractorOptions) -> Vec<[f64; 2]> {
    let mut rng = SplitMix(opts.seed);
    let shift = [rng.unit(), rng.unit()];
    let (a, b) = (opts.eps0_range, opts.eps_dot0_range);
    (1..=opts.samples as u64)
        .map(|i| {
            let u = (halton(i, 2) + shift[0]).fract();
            let v = (halton(i, 3) + shift[1]).fract();
            [a.0 + (a.1 - a.0) * u, b.0 + (b.1 - b.0) * v]
        })
        .collect()
}

/// A regular grid of `nx × ny` initial states, cell centres, ε̇0-major (row by row from
/// the lowest ε̇0).
pub fn grid_states(nx: usize, ny: usize, eps0: (f64, f64), eps_dot0: (f64, f64)) -> Vec<[f64; 2]> {
    let at = |r: (f64, f64), i: usize, n: usize| r.0 + (r.1 - r.0) * (i as f64 + 0.5) / n as f64;
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| [at(eps0, i, nx), at(eps_dot0, j, ny)]))
        .collect()
}

/// The radical inverse of `i` in `base`: the Halton sequence's coordinate.
pub(crate) fn halton(mut i: u64, base: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= base as f64;
        r += f * (i % base) as f64;
        i /= base;
    }
    r
}

/// SplitMix64 (Steele, Lea & Flood 2014): two offsets from a seed need no generator crate.
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The census of `model` under `excitation` with constant `c_pto` from quasi-random
/// initial states.
pub fn attractors<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &AttractorOptions,
    progress: &dyn Progress,
) -> Result<Census, StudyError> {
    let states = quasi_random_states(opts);
    census(
        model,
        jacobian,
        excitation,
        c_pto,
        &states,
        &opts.regime,
        progress,
    )
}

/// The census from the given initial states (a grid for the basins).
pub fn census<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    states: &[[f64; 2]],
    regime: &RegimeOptions,
    progress: &dyn Progress,
) -> Result<Census, StudyError> {
    progress.begin(states.len() as u64);
    // The steady states in batches of lockstep lanes where the Taylor method runs them
    // (each the same to the last bit as alone), then each one's orbit.
    let batched = super::taylor(&super::regime::steady_run(model, excitation, c_pto, regime).1);
    let outcomes = super::par_batched(
        states,
        progress,
        batched,
        |&y0| {
            let opts = RegimeOptions { y0, ..*regime };
            converged_steady_state(model, jacobian, excitation, c_pto, &opts)
        },
        |group| {
            let cases: Vec<(f64, RegimeOptions)> = group
                .iter()
                .map(|&y0| (c_pto, RegimeOptions { y0, ..*regime }))
                .collect();
            steady_group(model, excitation, &cases)?
                .into_iter()
                .map(|s| converged_from(model, jacobian, excitation, c_pto, s))
                .collect()
        },
    )?;
    census_from(model, jacobian, excitation, c_pto, states, regime, outcomes)
}

/// The census from each initial state's outcome of [`converged_steady_state`], in the
/// order of `states`: the grouping, and each attractor's Lyapunov exponent from its first
/// member. The outcomes may have been computed elsewhere (a case list's shards).
pub fn census_from<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    states: &[[f64; 2]],
    regime: &RegimeOptions,
    outcomes: Vec<(SteadyState, Option<Vec<Complex>>)>,
) -> Result<Census, StudyError> {
    assert_eq!(states.len(), outcomes.len(), "an outcome per initial state");
    let (steady, multipliers): (Vec<SteadyState>, Vec<Option<Vec<Complex>>>) =
        outcomes.into_iter().unzip();
    let (labels, members) = group(&steady);
    let mut attractors = Vec::with_capacity(members.len());
    for m in &members {
        let first = m[0];
        let s = &steady[first];
        let opts = RegimeOptions {
            y0: states[first],
            ..*regime
        };
        let lyapunov = lyapunov_at(model, jacobian, excitation, c_pto, &opts, s)?;
        let mut a = describe(s, m.len(), states.len(), lyapunov, states[first]);
        a.floquet_multipliers = m.iter().find_map(|&i| multipliers[i].clone());
        attractors.push(a);
    }
    Ok(Census {
        initial_states: states.to_vec(),
        labels,
        attractors,
    })
}

/// The steady state from `opts.y0` as the census sees it: a periodic one with the ε̇_m
/// cycle of its orbit converged by shooting (when `model` is one gimbal's and `jacobian`
/// is given, and the orbit is kept: see the module's documentation), and that orbit's
/// Floquet multipliers.
pub fn converged_steady_state<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
) -> Result<(SteadyState, Option<Vec<Complex>>), StudyError> {
    let s = steady_state(model, excitation, c_pto, opts)?;
    converged_from(model, jacobian, excitation, c_pto, s)
}

/// [`converged_steady_state`] from the steady state `s` already run.
fn converged_from<R: OneCoordinate + ?Sized>(
    model: &R,
    jacobian: Option<&Jacobian>,
    excitation: &Harmonic,
    c_pto: f64,
    mut s: SteadyState,
) -> Result<(SteadyState, Option<Vec<Complex>>), StudyError> {
    let orbit = match (model.equation(), jacobian) {
        (Some(eq), Some(j)) => converge(eq, j, excitation, c_pto, &s)?,
        _ => None,
    };
    if let Some(o) = &orbit {
        s.strobe.clone_from(&o.strobe);
    }
    Ok((s, orbit.map(|o| o.multipliers)))
}

impl Census {
    /// The attractor that the steady state `s` is on (the census's grouping rule against
    /// the attractor's cycle or range), if any.
    pub fn find(&self, s: &SteadyState) -> Option<usize> {
        self.attractors.iter().position(|a| a.is_reached_by(s))
    }
}

impl Attractor {
    /// The attractor in words: `period 2, oscillation`, `period 1, rotation (negative)`,
    /// `chaotic, oscillation`, `undetermined, rotation (positive)`.
    pub fn words(&self) -> String {
        let kind = match self.branches {
            Some(n) => format!("period {n}"),
            None => self.classification.to_owned(),
        };
        let motion = if self.rotation {
            format!("rotation ({})", self.rotation_direction)
        } else {
            "oscillation".to_owned()
        };
        format!("{kind}, {motion}")
    }

    /// Whether the steady state `s` is this attractor, by the rule that groups a census.
    pub fn is_reached_by(&self, s: &SteadyState) -> bool {
        if self.rotation_direction != direction(s) {
            return false;
        }
        match (self.branches, s.summary.branches) {
            (Some(n), BranchCount::Periodic(m)) => {
                n == m && n <= s.strobe.len() && cyclic_match(&self.eps_dot_strobe, &s.strobe[..n])
            }
            (Some(_), _) | (None, BranchCount::Periodic(_)) => false,
            (None, _) => {
                let (lo, hi) = range(&s.strobe);
                self.eps_dot_strobe[0] <= hi && lo <= self.eps_dot_strobe[1]
            }
        }
    }
}

/// A periodic steady state's orbit, converged by shooting.
struct ConvergedOrbit {
    /// ε̇ at its K forcing periods from the window's start, rad/s.
    strobe: Vec<f64>,
    /// Its Floquet multipliers.
    multipliers: Vec<Complex>,
}

/// Rounds of [`EXTRA_PERIODS`] more forcing periods of simulation after which shooting
/// is tried again when its orbit is not kept (a state still far from a slowly attracting
/// orbit, from which Newton finds the unstable orbit it bifurcated from).
pub const EXTRA_ROUNDS: usize = 3;
/// Forcing periods simulated in each of those rounds.
pub const EXTRA_PERIODS: usize = 100;

/// The periodic orbit a periodic steady state `s` converges to (see the module's
/// documentation): shooting from the window's start, and if its orbit is not kept, from
/// up to [`EXTRA_ROUNDS`] states [`EXTRA_PERIODS`] periods further on; `None` when `s` is
/// not periodic or no orbit is kept.
fn converge<M: EquationOfMotion + Sync + ?Sized>(
    model: &M,
    jacobian: &Jacobian,
    excitation: &Harmonic,
    c_pto: f64,
    s: &SteadyState,
) -> Result<Option<ConvergedOrbit>, StudyError> {
    let BranchCount::Periodic(k) = s.summary.branches else {
        return Ok(None);
    };
    if k > s.strobe.len() {
        return Ok(None);
    }
    let sys = GyroAt {
        model,
        jacobian,
        waves: excitation.clone(),
        c_pto,
    };
    let (mut t, mut y) = (s.window[0], s.start_state);
    for round in 0..=EXTRA_ROUNDS {
        if round > 0 {
            let extra = EXTRA_PERIODS as f64 * excitation.period();
            let cfg = RunConfig {
                t0: t,
                t_end: t + extra,
                y0: y,
                pto: PtoLaw::Constant(c_pto).into(),
                integrator: study_integrator(Some(model), excitation, 1e-10, 1e-10),
            };
            y = crate::simulate::run(model, excitation, &cfg, &mut ())?.y;
            t += extra;
        }
        if let Some(o) = shoot_from(&sys, t, y, k)? {
            return Ok(Some(o));
        }
    }
    Ok(None)
}

/// The orbit of K forcing periods shot from the state `y` at the pitch maximum `t`, if
/// kept: stable, of no shorter period, its ε̇_m cycle within 5 % of the simulated one
/// from `y`.
fn shoot_from<M: EquationOfMotion + Sync + ?Sized>(
    sys: &GyroAt<'_, M>,
    t: f64,
    y: [f64; 2],
    k: usize,
) -> Result<Option<ConvergedOrbit>, StudyError> {
    let period = sys.waves.period();
    let opts = Options::with_tolerances(1e-11, 1e-11);
    // ε̇ at each forcing period from `y`, one period's flow at a time.
    let cycle = |mut y: [f64; 2]| -> Result<(Vec<f64>, [f64; 2]), StudyError> {
        let mut strobe = Vec::with_capacity(k);
        for j in 0..k {
            strobe.push(y[1]);
            y = flow::<_, 2, 7>(sys, t + j as f64 * period, &y, period, &opts)?.y;
        }
        Ok((strobe, y))
    };
    let (simulated, end) = cycle(y)?;
    // The winding: turns of ε over the K periods.
    let winding = ((end[0] - y[0]) / std::f64::consts::TAU).round();
    let mut shooting = Shooting::new(t, k as f64 * period);
    shooting.shift = [std::f64::consts::TAU * winding, 0.0];
    shooting.options = opts;
    // Newton failing is an answer (keep the simulated cycle), not an error.
    let Ok(orbit) = shoot::<_, 2, 7>(sys, &shooting, y) else {
        return Ok(None);
    };
    let (strobe, _) = cycle(orbit.y0)?;
    let loose = BranchCriterion {
        rel_tol: 0.05,
        ..BranchCriterion::default()
    };
    let kept = orbit.is_stable()
        && !has_shorter_period(&strobe)
        && cyclic_match_with(&strobe, &simulated, &loose);
    Ok(kept.then_some(ConvergedOrbit {
        strobe,
        multipliers: orbit.multipliers,
    }))
}

/// Groups steady states into attractors: the label of each (by decreasing group size, the
/// first found first among equals) and the members of each group, in input order.
fn group(steady: &[SteadyState]) -> (Vec<usize>, Vec<Vec<usize>>) {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, s) in steady.iter().enumerate() {
        match groups.iter_mut().find(|g| same_attractor(&steady[g[0]], s)) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    // Stable: equal sizes keep the order in which they were found.
    groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
    let mut labels = vec![0; steady.len()];
    for (k, g) in groups.iter().enumerate() {
        for &i in g {
            labels[i] = k;
        }
    }
    (labels, groups)
}

/// `positive`, `negative` or `none`.
fn direction(s: &SteadyState) -> &'static str {
    match (s.summary.rotation, s.summary.eps_dot_max < 0.0) {
        (false, _) => "none",
        (true, true) => "negative",
        (true, false) => "positive",
    }
}

/// Whether two steady states are the same attractor (see the module's documentation).
pub fn same_attractor(a: &SteadyState, b: &SteadyState) -> bool {
    if direction(a) != direction(b) {
        return false;
    }
    match (a.summary.branches, b.summary.branches) {
        (BranchCount::Periodic(n), BranchCount::Periodic(m)) => {
            n == m
                && n <= a.strobe.len()
                && n <= b.strobe.len()
                && cyclic_match(&a.strobe[..n], &b.strobe[..n])
        }
        (BranchCount::Periodic(_), _) | (_, BranchCount::Periodic(_)) => false,
        _ => {
            let (lo_a, hi_a) = range(&a.strobe);
            let (lo_b, hi_b) = range(&b.strobe);
            lo_a <= hi_b && lo_b <= hi_a
        }
    }
}

fn range(x: &[f64]) -> (f64, f64) {
    x.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// Whether `b` is `a` shifted cyclically, point by point within the branch test's rule
/// `|x − y| ≤ r · max(|x|, f · max|p|)`.
fn cyclic_match(a: &[f64], b: &[f64]) -> bool {
    cyclic_match_with(a, b, &BranchCriterion::default())
}

/// [`cyclic_match`] with the rule's `r` and `f` of `c`.
fn cyclic_match_with(a: &[f64], b: &[f64], c: &BranchCriterion) -> bool {
    let n = a.len();
    let scale = max_abs(a).max(max_abs(b));
    n == b.len() && (0..n).any(|s| (0..n).all(|i| close(a[i], b[(i + s) % n], scale, c)))
}

/// Whether the cycle `a` repeats after fewer than its length of points (within the rule).
fn has_shorter_period(a: &[f64]) -> bool {
    let (n, c, scale) = (a.len(), BranchCriterion::default(), max_abs(a));
    (1..n).any(|d| n.is_multiple_of(d) && (0..n).all(|i| close(a[i], a[(i + d) % n], scale, &c)))
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// `|x − y| ≤ r · max(|x|, f · scale)`.
fn close(x: f64, y: f64, scale: f64, c: &BranchCriterion) -> bool {
    (x - y).abs() <= c.rel_tol * x.abs().max(c.floor * scale)
}

fn describe(
    s: &SteadyState,
    members: usize,
    total: usize,
    lyapunov: Option<f64>,
    y0: [f64; 2],
) -> Attractor {
    let w = &s.summary;
    let eps_dot_strobe = match w.branches {
        BranchCount::Periodic(n) if n <= s.strobe.len() => {
            // From the largest value, so that equal cycles print alike.
            let cycle = &s.strobe[..n];
            let start = (0..n).fold(0, |k, i| if cycle[i] > cycle[k] { i } else { k });
            (0..n).map(|i| cycle[(start + i) % n]).collect()
        }
        _ => {
            let (lo, hi) = range(&s.strobe);
            vec![lo, hi]
        }
    };
    Attractor {
        branches: w.branches.branches(),
        chaotic: w.branches.is_chaotic(),
        classification: w.branches.classification(),
        rotation: w.rotation,
        rotation_direction: direction(s),
        basin_fraction: members as f64 / total as f64,
        samples: members,
        mean_power_w: w.mean_power_w,
        eps_dot_strobe,
        lyapunov_per_s: lyapunov,
        floquet_multipliers: None,
        initial_state: y0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{Dop853, IntegrateError, Observer, Outcome, Solver};
    use crate::simulate::{Integrator, RunConfig};

    /// `ε̈ = −δ (ε̇² − 1) ε̇`: every state with ε̇0 > 0 rotates at +1 rad/s, every one with
    /// ε̇0 < 0 at −1 rad/s; two attractors whose basins split the ε̇0 range in half.
    struct TwoWays;

    impl OneCoordinate for TwoWays {
        fn run_coordinate<E, O>(
            &self,
            _e: &E,
            cfg: &RunConfig,
            observer: &mut O,
        ) -> Result<Outcome, IntegrateError>
        where
            E: crate::excitation::Excitation + ?Sized,
            O: Observer,
        {
            let mut rhs = |_t: f64, y: &[f64; 2]| [y[1], -0.5 * (y[1] * y[1] - 1.0) * y[1]];
            let Integrator::Dop853(o) = cfg.integrator else {
                unreachable!()
            };
            Dop853::new(o).integrate(&mut rhs, cfg.t0, cfg.y0, cfg.t_end, observer)
        }
    }

    fn options(samples: usize) -> AttractorOptions {
        AttractorOptions {
            samples,
            regime: RegimeOptions {
                transient_periods: 20,
                window_periods: 48,
                lyapunov_periods: 0,
                ..RegimeOptions::default()
            },
            ..AttractorOptions::default()
        }
    }

    /// A symmetric bistable system: two attractors, each with half the basin up to the
    /// sampling error of the quasi-random states (for N points, of order 1/N).
    #[test]
    fn a_symmetric_bistable_system_splits_its_basin_in_half() {
        let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 2.0).unwrap();
        for n in [32, 64] {
            let c = attractors(&TwoWays, None, &waves, 0.0, &options(n), &()).unwrap();
            assert_eq!(c.attractors.len(), 2, "{:?}", c.attractors);
            let dirs: Vec<&str> = c.attractors.iter().map(|a| a.rotation_direction).collect();
            assert!(
                dirs.contains(&"positive") && dirs.contains(&"negative"),
                "{dirs:?}"
            );
            for a in &c.attractors {
                assert_eq!(a.branches, Some(1));
                assert!((a.eps_dot_strobe[0].abs() - 1.0).abs() < 1e-6, "{a:?}");
                assert!(
                    (a.basin_fraction - 0.5).abs() <= 2.0 / n as f64,
                    "{n}: {}",
                    a.basin_fraction
                );
            }
            let total: f64 = c.attractors.iter().map(|a| a.basin_fraction).sum();
            assert!((total - 1.0).abs() < 1e-12);
            // Each state went where its sign sends it.
            for (y0, &l) in c.initial_states.iter().zip(&c.labels) {
                let want = if y0[1] > 0.0 { "positive" } else { "negative" };
                assert_eq!(c.attractors[l].rotation_direction, want, "{y0:?}");
            }
        }
    }

    /// At 0.3 Hz, 8°, c_PTO = 0, two starts on the period-4 orbit near its period
    /// doubling (λ ≈ −0.009 /s) are still converging after 100 periods: their simulated
    /// ε̇_m cycles differ by 0.8 %, more than the 0.5 % rule, and a census of the windows
    /// alone calls them two attractors. Converged by shooting, they are one: its cycle
    /// within 1e-6, its multipliers inside the unit circle, the largest near
    /// e^{λ·4T} = 0.89 (λ₁ over 200 periods agrees with it to 1e-3 /s). The two starts
    /// were found with DOP853 and are run with it: under the Taylor method the second
    /// one, near a basin boundary, ends on another period-4 orbit with the same
    /// multipliers to 7 digits (a mirror image), a second attractor.
    #[test]
    fn a_slowly_converging_orbit_is_one_attractor_once_shot() {
        use crate::equations::{Equations, ModelKind};
        use crate::studies::taylor_tests::WithoutSeries;
        let spec = model_spec::Spec::default_spec();
        let model = Equations::new(&spec, "default", ModelKind::Full).unwrap();
        let model = WithoutSeries(&model);
        let jac = Jacobian::new(&spec, "default").unwrap();
        let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 1.0 / 0.3).unwrap();
        let states = [
            [-1.5185779787361506, 0.9225013156243929],
            [-0.340480733639978, -0.18860979548671786],
        ];
        let opts = RegimeOptions::default();
        let windows_only = census(&model, None, &waves, 0.0, &states, &opts, &()).unwrap();
        assert_eq!(
            windows_only.attractors.len(),
            2,
            "{:?}",
            windows_only.attractors
        );
        assert!(
            windows_only
                .attractors
                .iter()
                .all(|a| a.branches == Some(4))
        );
        let shot = census(&model, Some(&jac), &waves, 0.0, &states, &opts, &()).unwrap();
        assert_eq!(shot.attractors.len(), 1, "{:?}", shot.attractors);
        let a = &shot.attractors[0];
        assert_eq!((a.branches, a.samples, a.basin_fraction), (Some(4), 2, 1.0));
        let mu = a.floquet_multipliers.as_ref().expect("converged");
        let largest = mu[0][0].hypot(mu[0][1]);
        assert!(largest < 1.0, "{mu:?}");
        let lambda = largest.ln() / (4.0 * waves.period());
        let benettin = a.lyapunov_per_s.unwrap();
        assert!((lambda - benettin).abs() < 1e-3, "{lambda} vs {benettin}");
        // Each start's converged steady state is found in the census, and the two
        // converged cycles are one up to a shift, to 1e-6.
        let cycles: Vec<Vec<f64>> = states
            .iter()
            .map(|&y0| {
                let o = RegimeOptions { y0, ..opts };
                let (s, _) = converged_steady_state(&model, Some(&jac), &waves, 0.0, &o).unwrap();
                assert_eq!(shot.find(&s), Some(0));
                s.strobe
            })
            .collect();
        let tight = BranchCriterion {
            rel_tol: 1e-6,
            ..BranchCriterion::default()
        };
        assert!(
            cyclic_match_with(&cycles[0], &cycles[1], &tight),
            "{cycles:?}"
        );
    }

    #[test]
    fn the_states_are_reproducible_and_fill_the_ranges() {
        let o = options(100);
        let a = quasi_random_states(&o);
        assert_eq!(a, quasi_random_states(&o));
        let other = quasi_random_states(&AttractorOptions { seed: 7, ..o });
        assert_ne!(a, other);
        for s in &a {
            assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&s[0]));
            assert!((-3.0..3.0).contains(&s[1]));
        }
        // Evenly spread: a quarter of them in each quadrant, within a few.
        let q = a.iter().filter(|s| s[0] > 0.0 && s[1] > 0.0).count();
        assert!((20..=30).contains(&q), "{q}");
        let g = grid_states(4, 2, (0.0, 4.0), (0.0, 2.0));
        assert_eq!(g[0], [0.5, 0.5]);
        assert_eq!(g[5], [1.5, 1.5]);
    }

    #[test]
    fn cycles_match_up_to_a_shift() {
        assert!(cyclic_match(&[1.0, 2.0, 3.0], &[3.0, 1.0, 2.0]));
        assert!(cyclic_match(&[1.0, 2.0], &[2.001, 1.0]));
        assert!(!cyclic_match(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0]));
        assert!(!cyclic_match(&[1.0, -1.0], &[1.0, 1.0]));
    }
}
