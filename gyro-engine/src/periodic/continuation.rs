//! Pseudo-arclength continuation of periodic orbits in a parameter p, with the detection
//! and location of their bifurcations and the switch onto a period-doubled branch.
//!
//! The unknowns are `x = [y0, p / p_scale]` (the scaling keeps a damping of thousands and
//! a state of order one on one footing); the equations are the shooting residual
//! `G(y0, p) = φ(t0 + T; t0, y0; p) − y0 − s` and, at each step of length ds along the
//! branch's unit tangent τ, the arclength condition `τ · (x − x_k) = ds`. Newton's
//! Jacobian is `[[Φ − I, ∂G/∂p̃], [τᵀ]]`, with ∂G/∂p by central differences (one-sided
//! at an edge of the family's domain, such as c_PTO = 0). The step grows after easy
//! corrections and shrinks after hard or failed ones, and is halved when the tangent
//! turns by more than about 26° in one step (a step across a fold).
//!
//! Test functions along the branch, whose sign changes mark bifurcations:
//!
//! * **fold** (a multiplier through +1, the branch turns back): the tangent's p
//!   component τ_p;
//! * **period doubling** (a multiplier through −1): `det(Φ + I) = Π (μ_i + 1)`;
//! * **Neimark–Sacker** (a complex pair through the unit circle): `|μ| − 1` of the
//!   complex pair, where one exists on both sides;
//! * **branch point** (a multiplier through +1 while the branch goes on in the same
//!   direction: a pitchfork or transcritical bifurcation, where another branch of orbits
//!   crosses this one): `det(Φ − I) = Π (μ_i − 1)`, when it changes sign and τ_p does
//!   not (at a fold both change).
//!
//! Each is located by the Illinois variant of regula falsi on the arclength between the
//! two points, re-solving the orbit at every trial, until the parameter is known to the
//! relative tolerance of [`ContinuationOptions::locate_tol`].

use super::flow::Variational;
use super::linalg::{self, Complex};
use super::shooting::{Orbit, Shooting, ShootingError, max_norm, shoot};

/// A one-parameter family of forced systems and the orbits sought in them.
pub trait Family<const N: usize>: Sync {
    /// The system at parameter p.
    type System: Variational<N>;

    /// The system at `p`.
    ///
    /// # Errors
    /// `p` outside the family's domain (e.g. a non-positive period), with why.
    fn at(&self, p: f64) -> Result<Self::System, String>;

    /// The orbits sought at `p`, `multiple` times the family's base period (2 on a
    /// period-doubled branch).
    fn shooting(&self, p: f64, multiple: usize) -> Shooting<N>;
}

/// The settings of a continuation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuationOptions {
    /// The end of the parameter range (the start is the starting orbit's p).
    pub to: f64,
    /// The parameter's scale: p enters the unknowns as p / p_scale.
    pub p_scale: f64,
    /// The first step, in scaled units.
    pub ds: f64,
    /// The smallest step before giving up.
    pub ds_min: f64,
    /// The largest step.
    pub ds_max: f64,
    /// The most points on one branch.
    pub max_points: usize,
    /// Bifurcations are located to `|Δp| ≤ locate_tol · max(|p|, p_scale)`.
    pub locate_tol: f64,
    /// The relative step of the central differences in p.
    pub fd_step: f64,
    /// The limits of p beyond which the branch is not followed (the range it may wander
    /// in after a fold turns it back), `[low, high]`.
    pub bounds: [f64; 2],
    /// The branch stops once this many bifurcations are located on it (the first one
    /// bounds the orbit it started from: where it loses stability or ceases to exist).
    pub max_bifurcations: usize,
}

impl ContinuationOptions {
    /// Continuation from `from` to `to`: first steps of 1/50 of the range, up to a
    /// tenth of it, or 0.05 (the state's changes along the branch count in its length
    /// as much as the parameter's, and a narrow range can hold a long branch).
    pub fn new(from: f64, to: f64) -> Self {
        let p_scale = from.abs().max(to.abs()).max(1e-12);
        let span = (to - from).abs() / p_scale;
        let (lo, hi) = (from.min(to), from.max(to));
        let margin = 0.5 * (hi - lo);
        ContinuationOptions {
            to,
            p_scale,
            ds: span / 50.0,
            ds_min: span * 1e-7,
            ds_max: (span / 10.0).max(0.05),
            max_points: 2000,
            locate_tol: 1e-7,
            fd_step: 1e-6,
            bounds: [lo - margin, hi + margin],
            max_bifurcations: usize::MAX,
        }
    }
}

/// One point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint<const N: usize> {
    /// The parameter.
    pub p: f64,
    /// The orbit.
    pub orbit: Orbit<N>,
    /// The unit tangent `[dy0/ds, dp̃/ds]` (scaled units).
    pub tangent: Vec<f64>,
}

/// What kind of bifurcation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BifurcationKind {
    /// A multiplier through +1: a saddle-node (the branch turns back).
    Fold,
    /// A multiplier through −1: a period doubling.
    PeriodDoubling,
    /// A complex pair through the unit circle: a torus is born.
    NeimarkSacker,
    /// A multiplier through +1 without the branch turning: another branch crosses it
    /// (pitchfork or transcritical).
    BranchPoint,
}

impl BifurcationKind {
    /// `fold`, `period-doubling`, `neimark-sacker`, `branch-point`.
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period-doubling",
            BifurcationKind::NeimarkSacker => "neimark-sacker",
            BifurcationKind::BranchPoint => "branch-point",
        }
    }
}

/// A located bifurcation.
#[derive(Clone, Debug, PartialEq)]
pub struct Bifurcation<const N: usize> {
    /// Its kind.
    pub kind: BifurcationKind,
    /// The orbit there.
    pub point: BranchPoint<N>,
    /// The index of the branch's point after which it lies (before the next one).
    pub after: usize,
}

/// Why a branch ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BranchEnd {
    /// It reached the end of the range.
    Reached,
    /// It left the bounds (after turning back at a fold).
    OutOfBounds,
    /// The step fell below its minimum (Newton failed repeatedly).
    StepTooSmall,
    /// The point limit.
    MaxPoints,
    /// The limit on bifurcations ([`ContinuationOptions::max_bifurcations`]).
    BifurcationLimit,
}

impl BranchEnd {
    /// `reached`, `out-of-bounds`, `step-too-small`, `max-points`, `bifurcation-limit`.
    pub fn name(self) -> &'static str {
        match self {
            BranchEnd::Reached => "reached",
            BranchEnd::OutOfBounds => "out-of-bounds",
            BranchEnd::StepTooSmall => "step-too-small",
            BranchEnd::MaxPoints => "max-points",
            BranchEnd::BifurcationLimit => "bifurcation-limit",
        }
    }
}

/// A continued branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch<const N: usize> {
    /// The orbits' multiple of the family's base period.
    pub multiple: usize,
    /// Its points, in order along the branch.
    pub points: Vec<BranchPoint<N>>,
    /// Its bifurcations, in order along the branch.
    pub bifurcations: Vec<Bifurcation<N>>,
    /// Why it ended.
    pub end: BranchEnd,
}

/// The shooting residual G at a point, with `A = Φ − I`, `g = ∂G/∂p̃` and the flow.
struct Linearised<const N: usize> {
    g: [f64; N],
    a: Vec<f64>,
    gp: [f64; N],
    flow: super::flow::Flow<N>,
}

/// The continuation machinery bound to one family, multiple and settings.
struct Continuer<'a, F, const N: usize, const S: usize> {
    family: &'a F,
    multiple: usize,
    opts: &'a ContinuationOptions,
}

impl<F: Family<N>, const N: usize, const S: usize> Continuer<'_, F, N, S> {
    fn p_of(&self, x: &[f64]) -> f64 {
        x[N] * self.opts.p_scale
    }

    fn residual(
        &self,
        y: &[f64; N],
        p: f64,
    ) -> Result<([f64; N], super::flow::Flow<N>), ShootingError> {
        let sys = self.family.at(p).map_err(ShootingError::Eigen)?;
        Ok(self
            .family
            .shooting(p, self.multiple)
            .residual::<_, S>(&sys, y)?)
    }

    /// `[G, A = Φ − I, g = ∂G/∂p̃]` at x.
    fn linearise(&self, x: &[f64]) -> Result<Linearised<N>, ShootingError> {
        let y: [f64; N] = std::array::from_fn(|i| x[i]);
        let p = self.p_of(x);
        let (g, f) = self.residual(&y, p)?;
        let h = self.opts.fd_step * p.abs().max(self.opts.p_scale);
        // Central differences; one-sided at an edge of the family's domain (c_PTO = 0).
        let (gp, gm, width) = match (self.residual(&y, p + h), self.residual(&y, p - h)) {
            (Ok((gp, _)), Ok((gm, _))) => (gp, gm, 2.0 * h),
            (Ok((gp, _)), Err(_)) => (gp, g, h),
            (Err(_), Ok((gm, _))) => (g, gm, h),
            (Err(e), Err(_)) => return Err(e),
        };
        let dp: [f64; N] = std::array::from_fn(|i| (gp[i] - gm[i]) / width * self.opts.p_scale);
        let mut a = vec![0.0; N * N];
        for i in 0..N {
            for j in 0..N {
                a[i * N + j] = f.monodromy[i][j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        Ok(Linearised {
            g,
            a,
            gp: dp,
            flow: f,
        })
    }

    /// The bordered matrix `[[A, g], [τᵀ]]`, row-major (N + 1)².
    fn bordered(a: &[f64], g: &[f64; N], tau: &[f64]) -> Vec<f64> {
        let m = N + 1;
        let mut b = vec![0.0; m * m];
        for i in 0..N {
            b[i * m..i * m + N].copy_from_slice(&a[i * N..i * N + N]);
            b[i * m + N] = g[i];
        }
        b[N * m..].copy_from_slice(tau);
        b
    }

    /// The unit tangent at a point, oriented along `previous`.
    fn tangent(a: &[f64], g: &[f64; N], previous: &[f64]) -> Option<Vec<f64>> {
        let mut rhs = vec![0.0; N + 1];
        rhs[N] = 1.0;
        let t = linalg::solve(&Self::bordered(a, g, previous), &rhs)?;
        let n = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        Some(t.iter().map(|v| v / n).collect())
    }

    /// Newton onto the branch from the predictor `x_k + ds τ`, keeping `τ · (x − x_k) =
    /// ds`; the new point with its tangent, and the iterations taken.
    fn correct(
        &self,
        xk: &[f64],
        tau: &[f64],
        ds: f64,
    ) -> Result<(BranchPoint<N>, usize), ShootingError> {
        let mut x: Vec<f64> = xk.iter().zip(tau).map(|(a, t)| a + ds * t).collect();
        let tol = self.family.shooting(self.p_of(&x), self.multiple).tol;
        for it in 0..10 {
            let Linearised { g, a, gp, flow: f } = self.linearise(&x)?;
            let arc: f64 = tau
                .iter()
                .zip(x.iter().zip(xk))
                .map(|(t, (a, b))| t * (a - b))
                .sum::<f64>()
                - ds;
            if max_norm(&g) <= tol && arc.abs() <= 1e-12 {
                let y: [f64; N] = std::array::from_fn(|i| x[i]);
                let p = self.p_of(&x);
                let period = self.family.shooting(p, self.multiple).period;
                let orbit = Orbit::from_flow(y, &f, period, max_norm(&g), it)?;
                let tangent = Self::tangent(&a, &gp, tau).ok_or(ShootingError::Singular)?;
                return Ok((BranchPoint { p, orbit, tangent }, it));
            }
            let mut rhs: Vec<f64> = g.iter().map(|v| -v).collect();
            rhs.push(-arc);
            let d = linalg::solve(&Self::bordered(&a, &gp, tau), &rhs)
                .ok_or(ShootingError::Singular)?;
            for (xi, di) in x.iter_mut().zip(&d) {
                *xi += di;
            }
        }
        Err(ShootingError::NoConvergence {
            iterations: 10,
            residual: f64::NAN,
        })
    }

    /// Whether the step from `last` to `next` (of arclength `ds` along `last`'s tangent)
    /// followed the branch: the tangent turned by less than [`MIN_TURN_COS`]'s angle,
    /// and the secant is within that angle of the tangent (a corrector that converged
    /// onto another branch, or back across a fold, moves far across the tangent).
    fn smooth(&self, last: &BranchPoint<N>, next: &BranchPoint<N>, ds: f64) -> bool {
        let secant: Vec<f64> = self
            .x_of(next)
            .iter()
            .zip(self.x_of(last))
            .map(|(a, b)| a - b)
            .collect();
        let length = dot(&secant, &secant).sqrt();
        dot(&next.tangent, &last.tangent) >= MIN_TURN_COS && ds >= MIN_TURN_COS * length
    }

    fn x_of(&self, point: &BranchPoint<N>) -> Vec<f64> {
        let mut x = point.orbit.y0.to_vec();
        x.push(point.p / self.opts.p_scale);
        x
    }
}

/// `det(Φ + s I)` of the monodromy matrix Φ.
fn shifted_determinant<const N: usize>(m: &[[f64; N]; N], s: f64) -> f64 {
    let mut a = vec![0.0; N * N];
    for i in 0..N {
        for j in 0..N {
            a[i * N + j] = m[i][j] + if i == j { s } else { 0.0 };
        }
    }
    linalg::determinant(&a, N)
}

/// The test functions at a point: fold, period doubling, Neimark–Sacker (None where no
/// complex pair), branch point.
fn tests<const N: usize>(point: &BranchPoint<N>) -> [Option<f64>; 4] {
    let m = &point.orbit.monodromy;
    let pd = shifted_determinant(m, 1.0);
    let bp = shifted_determinant(m, -1.0);
    let ns = point
        .orbit
        .multipliers
        .iter()
        .filter(|z| z[1].abs() > 1e-9)
        .map(|z| z[0].hypot(z[1]) - 1.0)
        .fold(None, |acc: Option<f64>, v| {
            Some(acc.map_or(v, |a| a.max(v)))
        });
    [Some(point.tangent[N]), Some(pd), ns, Some(bp)]
}

const KINDS: [BifurcationKind; 4] = [
    BifurcationKind::Fold,
    BifurcationKind::PeriodDoubling,
    BifurcationKind::NeimarkSacker,
    BifurcationKind::BranchPoint,
];

/// Which test functions changed sign between two consecutive points: a change of
/// `det(Φ − I)` is a branch point only where the branch did not turn (at a fold both
/// change), and a Neimark–Sacker point only where both sides have a complex pair clear
/// of the real axis.
fn crossings(before: &[Option<f64>; 4], after: &[Option<f64>; 4]) -> Vec<BifurcationKind> {
    let changed = |k: usize| match (before[k], after[k]) {
        (Some(b), Some(a)) => {
            b.signum() != a.signum() && (k != 2 || (a.abs() > 1e-9 && b.abs() > 1e-9))
        }
        _ => false,
    };
    (0..KINDS.len())
        .filter(|&k| changed(k) && !(k == 3 && changed(0)))
        .map(|k| KINDS[k])
        .collect()
}

/// Continues the branch of `multiple`-fold orbits through `start` (an orbit of the family
/// at `p0`) toward `opts.to`.
///
/// # Errors
/// The start's tangent cannot be computed (the start is itself a bifurcation).
pub fn continue_branch<F, const N: usize, const S: usize>(
    family: &F,
    multiple: usize,
    start: Orbit<N>,
    p0: f64,
    opts: &ContinuationOptions,
) -> Result<Branch<N>, ShootingError>
where
    F: Family<N>,
{
    let c = Continuer::<F, N, S> {
        family,
        multiple,
        opts,
    };
    let mut x0 = start.y0.to_vec();
    x0.push(p0 / opts.p_scale);
    let Linearised { a, gp, .. } = c.linearise(&x0)?;
    let mut toward = vec![0.0; N + 1];
    toward[N] = (opts.to - p0).signum();
    let tangent = Continuer::<F, N, S>::tangent(&a, &gp, &toward).ok_or(ShootingError::Singular)?;
    let first = BranchPoint {
        p: p0,
        orbit: start,
        tangent,
    };
    follow(&c, first)
}

/// Continues the period-doubled branch born at a located period doubling `at` of a
/// branch of `multiple`-fold orbits: the new orbits have twice the period, and start off
/// along the eigenvector of the multiplier −1.
///
/// # Errors
/// No real eigenvector for −1, or the first correction fails.
pub fn switch_at_period_doubling<F, const N: usize, const S: usize>(
    family: &F,
    multiple: usize,
    at: &BranchPoint<N>,
    opts: &ContinuationOptions,
) -> Result<Branch<N>, ShootingError>
where
    F: Family<N>,
{
    let flat: Vec<f64> = at.orbit.monodromy.iter().flatten().copied().collect();
    let pairs = linalg::eigen(&flat, N).map_err(ShootingError::Eigen)?;
    let (_, v) = pairs
        .iter()
        .filter(|(m, _)| m[1].abs() < 1e-6)
        .min_by(|(a, _), (b, _)| (a[0] + 1.0).abs().total_cmp(&(b[0] + 1.0).abs()))
        .ok_or(ShootingError::Singular)?;
    let norm = v.iter().map(|z| z[0] * z[0]).sum::<f64>().sqrt();
    let mut tau: Vec<f64> = v.iter().map(|z| z[0] / norm).collect();
    tau.push(0.0);
    let c = Continuer::<F, N, S> {
        family,
        multiple: 2 * multiple,
        opts,
    };
    let x = c.x_of(at);
    // A step off the old branch, across it: the new branch leaves it there.
    let mut ds = opts.ds.max(10.0 * opts.ds_min);
    loop {
        match c.correct(&x, &tau, ds) {
            Ok((point, _)) if max_norm(&diff(&point.orbit.y0, &at.orbit.y0)) > 1e-6 => {
                return follow(&c, point);
            }
            _ if ds > opts.ds_min => ds *= 0.5,
            Ok(_) | Err(_) => return Err(ShootingError::Singular),
        }
    }
}

/// The cosine of the largest angle between the tangents at two consecutive points (about
/// 26°): a sharper turn means a step too long for the branch's curvature, which near a
/// fold can jump from one side of it to the other and back onto the branch it came along.
const MIN_TURN_COS: f64 = 0.9;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| a[i] - b[i])
}

/// Follows a branch from its first point.
fn follow<F, const N: usize, const S: usize>(
    c: &Continuer<'_, F, N, S>,
    first: BranchPoint<N>,
) -> Result<Branch<N>, ShootingError>
where
    F: Family<N>,
{
    let opts = c.opts;
    let mut points = vec![first];
    let mut bifurcations = Vec::new();
    let mut ds = opts.ds;
    let end = loop {
        if points.len() >= opts.max_points {
            break BranchEnd::MaxPoints;
        }
        let last = points.last().expect("a point");
        let x = c.x_of(last);
        let ds_taken = ds;
        let next = match c.correct(&x, &last.tangent, ds) {
            // Too sharp a turn, or a point far off the tangent: the step cut across a
            // fold, or jumped onto another branch; halve it.
            Ok((next, _)) if !c.smooth(last, &next, ds) => {
                ds *= 0.5;
                if ds < opts.ds_min {
                    break BranchEnd::StepTooSmall;
                }
                continue;
            }
            Ok((next, its)) => {
                if its <= 3 {
                    ds = (ds * 1.5).min(opts.ds_max);
                } else if its > 5 {
                    ds *= 0.7;
                }
                next
            }
            Err(_) => {
                ds *= 0.5;
                if ds < opts.ds_min {
                    break BranchEnd::StepTooSmall;
                }
                continue;
            }
        };
        for kind in crossings(&tests(last), &tests(&next)) {
            if let Ok(point) = locate(c, last, (&next, ds_taken), kind) {
                bifurcations.push(Bifurcation {
                    kind,
                    point,
                    after: points.len() - 1,
                });
            }
        }
        if bifurcations.len() >= opts.max_bifurcations {
            points.push(next);
            break BranchEnd::BifurcationLimit;
        }
        let crossed = (next.p - opts.to) * (last.p - opts.to) <= 0.0;
        let out = next.p < opts.bounds[0] || next.p > opts.bounds[1];
        let next = if crossed {
            end_point(c, last, next)
        } else {
            next
        };
        points.push(next);
        if crossed {
            break BranchEnd::Reached;
        }
        if out {
            break BranchEnd::OutOfBounds;
        }
    };
    Ok(Branch {
        multiple: c.multiple,
        points,
        bifurcations,
        end,
    })
}

/// The orbit at exactly `p = to`, between `last` and `next` (which passed it): shooting
/// at the fixed parameter from the linear interpolation; `next` itself if that fails.
fn end_point<F, const N: usize, const S: usize>(
    c: &Continuer<'_, F, N, S>,
    last: &BranchPoint<N>,
    next: BranchPoint<N>,
) -> BranchPoint<N>
where
    F: Family<N>,
{
    let to = c.opts.to;
    let w = (to - last.p) / (next.p - last.p);
    let guess: [f64; N] =
        std::array::from_fn(|i| last.orbit.y0[i] + w * (next.orbit.y0[i] - last.orbit.y0[i]));
    let Ok(sys) = c.family.at(to) else {
        return next;
    };
    match shoot::<_, N, S>(&sys, &c.family.shooting(to, c.multiple), guess) {
        Ok(orbit) => BranchPoint {
            p: to,
            orbit,
            tangent: next.tangent,
        },
        Err(_) => next,
    }
}

/// Locates a bifurcation of `kind` between `from` and the next point, found at the
/// arclength `ds` along `from`'s tangent: regula falsi (Illinois) on the arclength σ, the
/// orbit re-solved at each trial.
fn locate<F, const N: usize, const S: usize>(
    c: &Continuer<'_, F, N, S>,
    from: &BranchPoint<N>,
    (next, ds): (&BranchPoint<N>, f64),
    kind: BifurcationKind,
) -> Result<BranchPoint<N>, ShootingError>
where
    F: Family<N>,
{
    let k = KINDS.iter().position(|&x| x == kind).expect("a kind");
    let x = c.x_of(from);
    let test = |p: &BranchPoint<N>| tests(p)[k].unwrap_or(0.0);
    // The bracket: σ in (0, ds] with the far end where the sign has changed.
    let (mut lo, mut f_lo) = (0.0, test(from));
    let mut hi = ds;
    let mut far = next.clone();
    // Halve until the far end is the first sign change past `from`.
    while test(&far).signum() == f_lo.signum() && hi > c.opts.ds_min {
        hi *= 0.5;
        far = c.correct(&x, &from.tangent, hi)?.0;
    }
    let mut f_hi = test(&far);
    let (mut p_lo, mut p_hi) = (from.p, far.p);
    let width = hi;
    let tol = c.opts.locate_tol * from.p.abs().max(c.opts.p_scale);
    let (mut side, mut best) = (0, far);
    for _ in 0..80 {
        let sigma = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        let sigma = if sigma.is_finite() && sigma > lo && sigma < hi {
            sigma
        } else {
            0.5 * (lo + hi)
        };
        let trial = c.correct(&x, &from.tangent, sigma)?.0;
        let f = test(&trial);
        if f.signum() == f_lo.signum() {
            (lo, f_lo, p_lo) = (sigma, f, trial.p);
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            (hi, f_hi, p_hi) = (sigma, f, trial.p);
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
        best = trial;
        // Both the parameter and the arclength bracket: at a fold p is stationary in σ,
        // so close parameters alone do not bound the error.
        if f == 0.0 || ((p_hi - p_lo).abs() <= tol && hi - lo <= 1e-6 * width) {
            break;
        }
    }
    Ok(best)
}

/// A bifurcation's multipliers, `[re, im]`.
pub fn multipliers_of<const N: usize>(b: &Bifurcation<N>) -> &[Complex] {
    &b.point.orbit.multipliers
}

#[cfg(test)]
mod tests_mathieu {
    use super::*;
    use crate::integrate::Options;

    /// Mathieu's equation `y'' + (a − 2q cos 2t) y = 0` (period π), parameter a.
    struct Mathieu {
        q: f64,
    }

    struct MathieuAt {
        a: f64,
        q: f64,
    }

    impl Variational<2> for MathieuAt {
        fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
            [y[1], -(self.a - 2.0 * self.q * (2.0 * t).cos()) * y[0]]
        }
        fn jacobian(&self, t: f64, _y: &[f64; 2]) -> [[f64; 2]; 2] {
            [
                [0.0, 1.0],
                [-(self.a - 2.0 * self.q * (2.0 * t).cos()), 0.0],
            ]
        }
    }

    impl Family<2> for Mathieu {
        type System = MathieuAt;
        fn at(&self, a: f64) -> Result<MathieuAt, String> {
            Ok(MathieuAt { a, q: self.q })
        }
        fn shooting(&self, _a: f64, multiple: usize) -> Shooting<2> {
            let mut s = Shooting::new(0.0, std::f64::consts::PI * multiple as f64);
            s.options = Options::with_tolerances(1e-12, 1e-12);
            s
        }
    }

    /// The trivial solution of Mathieu's equation loses and regains its stability where a
    /// Floquet multiplier passes −1: at the characteristic values b₁(q) and a₁(q) of the
    /// period-2π Mathieu functions. Abramowitz & Stegun, Table 20.1, q = 1:
    /// b₁ = −0.11024882, a₁ = 1.85910807. Ours: both period doublings, located to 1e-7.
    #[test]
    fn period_doublings_of_mathieus_equation_at_the_tabulated_characteristic_values() {
        let family = Mathieu { q: 1.0 };
        let (from, to) = (-0.3, 2.2);
        let start = shoot::<_, 2, 7>(
            &family.at(from).unwrap(),
            &family.shooting(from, 1),
            [0.0; 2],
        )
        .unwrap();
        let mut opts = ContinuationOptions::new(from, to);
        opts.p_scale = 1.0;
        let branch = continue_branch::<_, 2, 7>(&family, 1, start, from, &opts).unwrap();
        assert_eq!(branch.end, BranchEnd::Reached);
        let pds: Vec<f64> = branch
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
            .map(|b| b.point.p)
            .collect();
        assert_eq!(
            pds.len(),
            2,
            "{:?}",
            branch
                .bifurcations
                .iter()
                .map(|b| (b.kind, b.point.p))
                .collect::<Vec<_>>()
        );
        assert!((pds[0] - -0.11024882).abs() < 1e-7, "{}", pds[0]);
        assert!((pds[1] - 1.85910807).abs() < 1e-7, "{}", pds[1]);
        // No fold or torus on the trivial branch, whose multipliers stay on the unit
        // circle or on the real axis.
        assert!(
            branch
                .bifurcations
                .iter()
                .all(|b| b.kind == BifurcationKind::PeriodDoubling)
        );
    }
}

#[cfg(test)]
mod tests_duffing {
    use super::*;
    use crate::integrate::Options;

    /// `x'' + 2εμ x' + x + εα x³ = εk cos(Ω t)`, parameter Ω.
    struct Duffing {
        eps: f64,
    }

    const MU: f64 = 1.0;
    const ALPHA: f64 = 4.0;
    const K: f64 = 4.0;

    struct DuffingAt {
        eps: f64,
        omega: f64,
    }

    impl Variational<2> for DuffingAt {
        fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
            let e = self.eps;
            let f = e * K * (self.omega * t).cos();
            [
                y[1],
                f - 2.0 * e * MU * y[1] - y[0] - e * ALPHA * y[0].powi(3),
            ]
        }
        fn jacobian(&self, _t: f64, y: &[f64; 2]) -> [[f64; 2]; 2] {
            let e = self.eps;
            [
                [0.0, 1.0],
                [-1.0 - 3.0 * e * ALPHA * y[0] * y[0], -2.0 * e * MU],
            ]
        }
    }

    impl Family<2> for Duffing {
        type System = DuffingAt;
        fn at(&self, omega: f64) -> Result<DuffingAt, String> {
            Ok(DuffingAt {
                eps: self.eps,
                omega,
            })
        }
        fn shooting(&self, omega: f64, multiple: usize) -> Shooting<2> {
            let mut s = Shooting::new(0.0, std::f64::consts::TAU / omega * multiple as f64);
            s.options = Options::with_tolerances(1e-11, 1e-11);
            s
        }
    }

    /// The detuning σ on the large-amplitude side of the frequency-response curve of
    /// Nayfeh & Mook (Nonlinear Oscillations, 1979, §4.1.4), first order in ε:
    /// `[μ² + (σ − 3αa²/8)²] a² = k²/4`.
    fn sigma_upper(a: f64) -> f64 {
        3.0 * ALPHA * a * a / 8.0 + (K * K / (4.0 * a * a) - MU * MU).sqrt()
    }

    /// The folds of that curve: the stationary points of σ₊(a) on (0, k/2μ).
    fn folds_of_the_formula() -> Vec<f64> {
        let top = K / (2.0 * MU);
        let d = |a: f64| (sigma_upper(a * (1.0 + 1e-7)) - sigma_upper(a)) / (a * 1e-7);
        let n = 4000;
        let grid: Vec<f64> = (1..n).map(|i| top * i as f64 / n as f64).collect();
        let mut out = Vec::new();
        for w in grid.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            if d(lo).signum() == d(hi).signum() {
                continue;
            }
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if d(mid).signum() == d(lo).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            out.push(sigma_upper(0.5 * (lo + hi)));
        }
        out.sort_by(f64::total_cmp);
        out
    }

    fn folds_of_the_continuation(eps: f64) -> Vec<f64> {
        let family = Duffing { eps };
        let (from, to) = (1.0 - 2.0 * eps, 1.0 + 9.0 * eps);
        let start = shoot::<_, 2, 7>(
            &family.at(from).unwrap(),
            &family.shooting(from, 1),
            [0.0; 2],
        )
        .unwrap();
        let mut opts = ContinuationOptions::new(from, to);
        opts.ds /= 4.0;
        let branch = continue_branch::<_, 2, 7>(&family, 1, start, from, &opts).unwrap();
        assert_eq!(branch.end, BranchEnd::Reached, "ε = {eps}");
        let mut folds: Vec<f64> = branch
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::Fold)
            .map(|b| (b.point.p - 1.0) / eps)
            .collect();
        folds.sort_by(f64::total_cmp);
        folds
    }

    /// The folds of the forced Duffing oscillator's resonance curve (the jump-up and
    /// jump-down frequencies) tend to the first-order multiple-scales prediction as
    /// ε → 0, with an error that halves when ε halves (the formula's O(ε)); here
    /// μ = 1, α = 4, k = 4, ε = 0.004 and 0.002.
    #[test]
    fn the_folds_of_a_duffing_resonance_tend_to_the_textbook_frequency_response() {
        let expected = folds_of_the_formula();
        assert_eq!(expected.len(), 2, "{expected:?}");
        let errors: Vec<f64> = [0.004, 0.002]
            .iter()
            .map(|&eps| {
                let got = folds_of_the_continuation(eps);
                assert_eq!(got.len(), 2, "ε = {eps}: {got:?}");
                eprintln!("ε = {eps}: folds at σ = {got:?}, formula {expected:?}");
                got.iter()
                    .zip(&expected)
                    .map(|(g, e)| (g - e).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        // Measured: 0.32 and 0.17 in σ (the jump-down fold, at the larger amplitude, is
        // the slower to converge; the jump-up one is within 0.03).
        assert!(
            errors[0] < 100.0 * 0.004 && errors[1] < 100.0 * 0.002,
            "{errors:?}"
        );
        let ratio = errors[0] / errors[1];
        assert!(
            (1.5..2.6).contains(&ratio),
            "first order in ε: ratio {ratio} ({errors:?})"
        );
    }
}

#[cfg(test)]
mod tests_pitchfork {
    use super::*;
    use crate::integrate::Options;

    /// `x' = p x − x³`, `y' = −y + cos t`: the orbit x = 0, y = (cos t + sin t)/2 exists
    /// for every p, and its multiplier along x is e^{2πp}, which passes +1 at p = 0 while
    /// the branch goes straight on: a pitchfork, where the branches x = ±√p (for p > 0)
    /// cross it.
    struct Pitchfork;

    struct PitchforkAt {
        p: f64,
    }

    impl Variational<2> for PitchforkAt {
        fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
            [self.p * y[0] - y[0].powi(3), -y[1] + t.cos()]
        }
        fn jacobian(&self, _t: f64, y: &[f64; 2]) -> [[f64; 2]; 2] {
            [[self.p - 3.0 * y[0] * y[0], 0.0], [0.0, -1.0]]
        }
    }

    impl Family<2> for Pitchfork {
        type System = PitchforkAt;
        fn at(&self, p: f64) -> Result<PitchforkAt, String> {
            Ok(PitchforkAt { p })
        }
        fn shooting(&self, _p: f64, multiple: usize) -> Shooting<2> {
            let mut s = Shooting::new(0.0, std::f64::consts::TAU * multiple as f64);
            s.options = Options::with_tolerances(1e-12, 1e-12);
            s
        }
    }

    /// The branch point is found at p = 0 to 1e-7 and called a branch point, not a fold
    /// (the branch does not turn), with its multiplier at +1; the orbit is stable before
    /// and unstable after it.
    #[test]
    fn a_pitchfork_is_a_branch_point_at_its_exact_parameter() {
        let (from, to) = (-0.4, 0.3);
        let start = shoot::<_, 2, 7>(
            &Pitchfork.at(from).unwrap(),
            &Pitchfork.shooting(from, 1),
            [0.0, 0.3],
        )
        .unwrap();
        let opts = ContinuationOptions::new(from, to);
        let branch = continue_branch::<_, 2, 7>(&Pitchfork, 1, start, from, &opts).unwrap();
        assert_eq!(branch.end, BranchEnd::Reached);
        let kinds: Vec<(BifurcationKind, f64)> = branch
            .bifurcations
            .iter()
            .map(|b| (b.kind, b.point.p))
            .collect();
        assert_eq!(kinds.len(), 1, "{kinds:?}");
        let b = &branch.bifurcations[0];
        assert_eq!(b.kind, BifurcationKind::BranchPoint);
        assert!(b.point.p.abs() < 1e-7, "{}", b.point.p);
        let mu = multipliers_of(b);
        assert!(
            mu.iter().any(|m| (m[0] - 1.0).abs() < 1e-6 && m[1] == 0.0),
            "{mu:?}"
        );
        assert!(branch.points[0].orbit.is_stable());
        assert!(!branch.points.last().unwrap().orbit.is_stable());
    }

    #[test]
    fn a_determinant_change_at_a_fold_is_the_fold_alone() {
        let (s, t) = (Some(1.0), Some(-1.0));
        let none = [s, s, None, s];
        assert_eq!(crossings(&none, &none), vec![]);
        assert_eq!(
            crossings(&[s, s, None, s], &[t, s, None, t]),
            vec![BifurcationKind::Fold]
        );
        assert_eq!(
            crossings(&[s, s, None, s], &[s, s, None, t]),
            vec![BifurcationKind::BranchPoint]
        );
        assert_eq!(
            crossings(&[s, s, Some(-0.5), s], &[s, t, Some(0.5), s]),
            vec![
                BifurcationKind::PeriodDoubling,
                BifurcationKind::NeimarkSacker
            ]
        );
    }
}
