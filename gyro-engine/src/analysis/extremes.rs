//! The extremes p_k of the precession rate ε̇ (peaks and troughs, paper §4.2), located on
//! the integrator's dense output.
//!
//! An extremum of ε̇ is a sign change of ε̈. Within every step, ε̈ of the interpolant
//! (`dense_derivative(t)[1]`, continuous across steps because the interpolant's derivative
//! equals the right-hand side at both ends of a step) is sampled at `subdivisions + 1`
//! equally spaced points, so a step holding two extremes (whose ε̈ has the same sign at
//! both ends) is not missed as long as the two are in different sub-intervals. Every
//! bracketed sign change is refined by Brent's method on the interpolant's ε̈ to a few ulps
//! of t, and `p_k = dense(t*)[1]`. The values are therefore the interpolant's true
//! extremes, not the maxima of an output grid. Accuracy: t* carries the error of the
//! interpolant's *derivative* (one order lower than the state; ≈ 5e-8 s on ε̈ = −ε at
//! DOP853's default tolerance 1e-9, below 1e-9 s at 1e-12), while p_k, ε̇ being stationary
//! there, is insensitive to it (error ∝ δt²) and carries only the integration error.
//!
//! On a step of the Taylor method, whose interpolant is a polynomial, the samples are
//! instead the step's ends and the points that isolate the real roots of its ε̈
//! polynomial ([`super::isolate`], Descartes' rule with bisection): each root of odd
//! multiplicity alone between two samples, so no pair of extremes is missed however close
//! (down to 2⁻²⁰ of the step), and a step without one costs two samples.
//!
//! On other steps, two extremes closer together than one sub-interval (`h / subdivisions`)
//! can still be missed in pairs; they then bound a wiggle of ε̇ of height O((h/subdivisions)² |ε⃛|),
//! which would contribute a near-zero ε̇_a. The default of 8 sub-intervals keeps this far
//! below anything the branch counts resolve for DOP853 steps at the default tolerances.
//!
//! A zero of ε̈ at which ε̈ does not change sign (a stationary inflection of ε̇) is not an
//! extremum and is not reported.

use std::ops::ControlFlow;

use super::DenseStep;
use super::isolate::isolating_points;

/// One extremum of ε̇: a peak (`is_max`) or a trough.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremum {
    /// Time t* of the extremum (root of ε̈), s.
    pub t: f64,
    /// p_k = ε̇(t*), rad/s.
    pub value: f64,
    /// Whether it is a local maximum of ε̇ (ε̈ goes from + to −); otherwise a minimum.
    pub is_max: bool,
}

/// Streaming finder of the extremes of ε̇, fed one [`DenseStep`] (e.g. an integrator
/// [`Step`](crate::integrate::Step)) at a time, in order.
///
/// ```
/// use gyro_engine::analysis::ExtremaTracker;
/// use gyro_engine::integrate::{Dop853, Options, Solver};
///
/// // ε̈ = −ε: ε̇ = −sin t has a trough at π/2 and a peak at 3π/2.
/// let mut tracker = ExtremaTracker::new();
/// let mut rhs = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
/// Dop853::new(Options::default())
///     .integrate(&mut rhs, 0.0, [1.0, 0.0], 6.0, &mut tracker)
///     .unwrap();
/// let e = tracker.extremes();
/// assert_eq!(e.len(), 2);
/// // At the default tolerance 1e-9 the time is good to ~1e-7 (from the interpolant's
/// // derivative), the value — stationary there — to the tolerance.
/// assert!((e[0].t - std::f64::consts::FRAC_PI_2).abs() < 1e-6 && !e[0].is_max);
/// assert!((e[0].value + 1.0).abs() < 1e-8);
/// assert!((e[1].value - 1.0).abs() < 1e-8 && e[1].is_max);
/// ```
#[derive(Clone, Debug)]
pub struct ExtremaTracker {
    subdivisions: usize,
    /// The last sampled (t, ε̈) with ε̈ ≠ 0.
    prev: Option<(f64, f64)>,
    /// End of the last step seen (its ε̈ sample is the next step's start sample).
    t_seen: Option<f64>,
    found: Vec<Extremum>,
    /// The sample times of the step being looked at (kept to reuse its allocation).
    times: Vec<f64>,
}

impl Default for ExtremaTracker {
    fn default() -> Self {
        Self::new()
    }
}

impl ExtremaTracker {
    /// The default number of sub-intervals per step in which ε̈ is sampled.
    pub const DEFAULT_SUBDIVISIONS: usize = 8;

    /// A tracker sampling ε̈ at [`DEFAULT_SUBDIVISIONS`](Self::DEFAULT_SUBDIVISIONS) + 1
    /// points per step.
    pub fn new() -> Self {
        Self::with_subdivisions(Self::DEFAULT_SUBDIVISIONS)
    }

    /// A tracker sampling ε̈ at `subdivisions + 1` points per step (at least 1 sub-interval).
    pub fn with_subdivisions(subdivisions: usize) -> Self {
        Self {
            subdivisions: subdivisions.max(1),
            prev: None,
            t_seen: None,
            found: Vec::new(),
            times: Vec::new(),
        }
    }

    /// Feeds one step and stores the extremes found in it; always continues (usable
    /// directly as an integrator observer).
    pub fn observe<S: DenseStep + ?Sized>(&mut self, step: &S) -> ControlFlow<()> {
        let mut found = std::mem::take(&mut self.found);
        self.observe_with(step, |e| found.push(e));
        self.found = found;
        ControlFlow::Continue(())
    }

    /// Feeds one step and hands the extremes found in it, in time order, to `sink` without
    /// storing them.
    pub fn observe_with<S: DenseStep + ?Sized>(
        &mut self,
        step: &S,
        mut sink: impl FnMut(Extremum),
    ) {
        let (a, b) = (step.t_old(), step.t_new());
        let h = b - a;
        if !(h > 0.0 && h.is_finite()) {
            return;
        }
        let mut times = std::mem::take(&mut self.times);
        self.sample_times(step, a, b, &mut times);
        let n = times.len() - 1;
        // The start sample is the previous step's end sample, unless this is the first step
        // (or the steps are not contiguous).
        let j0 = if self.t_seen == Some(a) { 1 } else { 0 };
        if j0 == 0 {
            self.prev = None;
        }
        for &t in &times[j0..=n] {
            let g = step.eps_ddot(t);
            if g == 0.0 || !g.is_finite() {
                continue;
            }
            let Some((tp, gp)) = self.prev else {
                self.prev = Some((t, g));
                continue;
            };
            if (g > 0.0) != (gp > 0.0) {
                // The bracket inside this step: the previous nonzero sample may lie in an
                // earlier step when ε̈ was exactly 0 at the samples in between.
                let (lo, g_lo) = if tp >= a {
                    (tp, gp)
                } else {
                    (a, step.eps_ddot(a))
                };
                let root = if g_lo == 0.0 || (g_lo > 0.0) == (g > 0.0) {
                    lo
                } else {
                    root_of_eps_ddot(step, lo, t, g_lo, g)
                };
                sink(Extremum {
                    t: root,
                    value: step.dense(root)[1],
                    is_max: gp > 0.0,
                });
            }
            self.prev = Some((t, g));
        }
        self.t_seen = Some(b);
        self.times = times;
    }

    /// Where ε̈ is sampled in the step `[a, b]`: a Taylor step's ends and the points
    /// that isolate the roots of its ε̈ polynomial (so no pair of extremes is missed), any
    /// other step's ends and `subdivisions − 1` equally spaced points between.
    fn sample_times<S: DenseStep + ?Sized>(&self, step: &S, a: f64, b: f64, times: &mut Vec<f64>) {
        let h = b - a;
        times.clear();
        times.push(a);
        match step.taylor_coefficients() {
            Some(c) => {
                // ε̈(τ) = Σ (k + 1) ε̇_{k+1} τ^k.
                let mut d = [0.0; crate::series::MAX_ORDER + 1];
                for k in 1..c.len().min(d.len() + 1) {
                    d[k - 1] = k as f64 * c[k][1];
                }
                isolating_points(&d[..c.len().saturating_sub(1)], h, times);
                for t in &mut times[1..] {
                    *t += a;
                }
            }
            None => {
                let n = self.subdivisions;
                times.extend((1..n).map(|j| a + h * (j as f64 / n as f64)));
            }
        }
        times.push(b);
    }

    /// The extremes stored by [`observe`](Self::observe) so far, in time order.
    pub fn extremes(&self) -> &[Extremum] {
        &self.found
    }

    /// Takes the stored extremes out (the tracker keeps tracking, with an empty store).
    pub fn take(&mut self) -> Vec<Extremum> {
        std::mem::take(&mut self.found)
    }

    /// The stored extremes.
    pub fn into_extremes(self) -> Vec<Extremum> {
        self.found
    }
}

/// The root of ε̈ inside `[lo, hi]` of a step whose ε̈ values `g_lo`, `g_hi` at the ends
/// have opposite signs — where ε̇ has its extremum — by [`brent`] on the interpolant.
pub fn root_of_eps_ddot<S: DenseStep + ?Sized>(
    step: &S,
    lo: f64,
    hi: f64,
    g_lo: f64,
    g_hi: f64,
) -> f64 {
    brent(|x| step.eps_ddot(x), lo, hi, g_lo, g_hi)
}

/// Brent's root finder (Brent 1973, `zeroin`) on `[a, b]` with `f(a) = fa`, `f(b) = fb` of
/// opposite signs: inverse quadratic interpolation and secant steps safeguarded by
/// bisection, so it never leaves the bracket and converges at least as fast as bisection.
/// Returns the root to within a few ulps of its magnitude (or of the bracket's width).
pub(crate) fn brent(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let scale = a.abs().max(b.abs());
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs().max(1e-3 * scale) + f64::MIN_POSITIVE;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolation: secant (two points) or inverse quadratic (three).
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::super::testing::{exact_steps, run_signal};
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

    #[test]
    fn brent_finds_roots_to_machine_precision() {
        // (f, a, b, root)
        type Case<'a> = (&'a dyn Fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 4] = [
            (&|x: f64| x.cos(), 0.0, 3.0, FRAC_PI_2),
            (&|x: f64| x * x * x - 2.0, 0.0, 5.0, 2f64.cbrt()),
            (&|x: f64| (x - 1e4 - 0.3).tanh(), 1e4, 1e4 + 1.0, 1e4 + 0.3),
            // A root where f is flat: (x − 0.7)³, bisection-like convergence.
            (&|x: f64| (x - 0.7).powi(3), 0.0, 1.0, 0.7),
        ];
        for (f, a, b, root) in cases {
            let mut evals = 0;
            let r = brent(
                |x| {
                    evals += 1;
                    f(x)
                },
                a,
                b,
                f(a),
                f(b),
            );
            let tol = if root == 0.7 {
                1e-5
            } else {
                8.0 * f64::EPSILON * root
            };
            assert!((r - root).abs() <= tol, "{r} vs {root}");
            assert!(evals < 200, "{evals} evaluations");
        }
    }

    /// ε̇ = A sin(ωt) + c: extremes at (π/2 + kπ)/ω, values c ± A, alternating max/min.
    fn check_harmonic(extremes: &[Extremum], a: f64, w: f64, c: f64, t0: f64, t1: f64, tol: f64) {
        let k0 = ((t0 * w - FRAC_PI_2) / PI).ceil() as i64;
        let k1 = ((t1 * w - FRAC_PI_2) / PI).floor() as i64;
        assert_eq!(extremes.len() as i64, k1 - k0 + 1, "{extremes:?}");
        for (e, k) in extremes.iter().zip(k0..) {
            let t = (FRAC_PI_2 + k as f64 * PI) / w;
            let is_max = k.rem_euclid(2) == 0;
            assert!((e.t - t).abs() < tol, "k = {k}: t {} vs {t}", e.t);
            let v = if is_max { c + a } else { c - a };
            assert!((e.value - v).abs() < tol, "k = {k}: {} vs {v}", e.value);
            assert_eq!(e.is_max, is_max);
        }
    }

    #[test]
    fn exact_harmonic_extremes_including_two_per_step() {
        let (a, w, c) = (1.7, 1.3, 0.4);
        let eps = |t: f64| c * t - a / w * (w * t).cos();
        let s = |t: f64| a * (w * t).sin() + c;
        let ds = |t: f64| a * w * (w * t).cos();
        // Steps from a tenth of a period up to 0.9 period (two extremes in most steps, with
        // ε̈ of the same sign at both ends).
        for h_frac in [0.1, 0.37, 0.55, 0.9] {
            let h = h_frac * TAU / w;
            let mut tr = ExtremaTracker::new();
            exact_steps(0.3, 60.0, h, &eps, &s, &ds, |st| tr.observe(st));
            check_harmonic(tr.extremes(), a, w, c, 0.3, 60.0, 1e-12);
        }
        // With a single sub-interval, the two extremes inside one 0.9-period step are lost
        // whenever ε̈ has the same sign at the step's ends: sampling matters.
        let mut tr = ExtremaTracker::with_subdivisions(1);
        exact_steps(0.3, 60.0, 0.9 * TAU / w, &eps, &s, &ds, |st| tr.observe(st));
        assert!(tr.extremes().len() < 20, "{}", tr.extremes().len());
    }

    #[test]
    fn dop853_harmonic_extremes_to_1e_9() {
        let (a, w, c) = (0.8, 2.1, -0.25);
        let s = |t: f64| a * (w * t).sin() + c;
        let ds = |t: f64| a * w * (w * t).cos();
        for h_max in [f64::INFINITY, 0.05] {
            let mut tr = ExtremaTracker::new();
            let mut steps = 0;
            run_signal(s, ds, 0.0, 200.0, 1e-12, h_max, |st| {
                steps += 1;
                tr.observe(st)
            });
            check_harmonic(tr.extremes(), a, w, c, 0.0, 200.0, 1e-9);
            assert!(steps > 10);
        }
    }

    #[test]
    fn streaming_sink_equals_stored_and_take_drains() {
        let s = |t: f64| t.sin() + 0.3 * (3.0 * t).cos();
        let ds = |t: f64| t.cos() - 0.9 * (3.0 * t).sin();
        let mut stored = ExtremaTracker::new();
        let mut streamed = ExtremaTracker::new();
        let mut sunk = Vec::new();
        let mut taken = Vec::new();
        run_signal(s, ds, 0.0, 50.0, 1e-10, f64::INFINITY, |st| {
            stored.observe(st)?;
            streamed.observe_with(st, |e| sunk.push(e));
            taken.extend(stored.take());
            ControlFlow::Continue(())
        });
        assert!(stored.extremes().is_empty());
        assert!(streamed.extremes().is_empty());
        assert_eq!(taken, sunk);
        // Alternating maxima and minima, each a root of ε̈ = s'.
        assert!(sunk.len() > 20);
        for w in sunk.windows(2) {
            assert_ne!(w[0].is_max, w[1].is_max);
            assert!(w[1].t > w[0].t);
        }
        for e in &sunk {
            assert!(ds(e.t).abs() < 1e-8, "{e:?}");
            assert!((s(e.t) - e.value).abs() < 1e-9);
        }
    }

    #[test]
    fn stationary_inflection_is_not_an_extremum() {
        // ε̇ = (t − 1)³ + t: ε̈ = 3(t − 1)² + 1 > 0, never zero — no extremum; and
        // ε̇ = (t − 1)³: ε̈ = 3(t − 1)² touches zero at t = 1 without changing sign.
        for (s, ds) in [
            (
                &(|t: f64| (t - 1.0).powi(3)) as &dyn Fn(f64) -> f64,
                &(|t: f64| 3.0 * (t - 1.0).powi(2)) as &dyn Fn(f64) -> f64,
            ),
            (&|t: f64| (t - 1.0).powi(3) + t, &|t: f64| {
                3.0 * (t - 1.0).powi(2) + 1.0
            }),
        ] {
            let mut tr = ExtremaTracker::new();
            // Step of 0.25 from 0: t = 1 is exactly a sample point.
            exact_steps(0.0, 2.0, 0.25, &|_| 0.0, s, ds, |st| tr.observe(st));
            assert!(tr.extremes().is_empty(), "{:?}", tr.extremes());
        }
        // ε̇ = −(t − 1)²: ε̈ = −2(t − 1) is exactly 0 at the sample t = 1 and changes sign:
        // a maximum at exactly t = 1.
        let mut tr = ExtremaTracker::new();
        exact_steps(
            0.0,
            2.0,
            0.25,
            &|_| 0.0,
            &|t| -(t - 1.0).powi(2),
            &|t| -2.0 * (t - 1.0),
            |st| tr.observe(st),
        );
        assert_eq!(
            tr.extremes(),
            [Extremum {
                t: 1.0,
                value: 0.0,
                is_max: true
            }]
        );
    }

    /// A Taylor step's extremes come from isolating the roots of its ε̈ polynomial: two
    /// extremes 0.01 s apart inside one eighth of a 1 s step (ε̈ = (τ − 0.3)(τ − 0.31)
    /// (τ − 0.8)) are both found, at the roots; the same interpolant seen as any other
    /// step (eight equal sub-intervals) shows only the third.
    #[test]
    fn a_taylor_steps_close_extremes_are_isolated() {
        use crate::integrate::step::Interp;
        use crate::integrate::{State, Step};
        // ε̈ = τ³ − 1.41 τ² + 0.581 τ − 0.0744; ε̇ its integral, ε̇(0) = 1.
        let d = [-0.0744, 0.581, -1.41, 1.0];
        let mut coeffs = [[0.0; 2]; 5];
        coeffs[0][1] = 1.0;
        for (k, &dk) in d.iter().enumerate() {
            coeffs[k + 1][1] = dk / (k + 1) as f64;
        }
        let poly = |t: f64| coeffs.iter().rev().fold(0.0, |acc, c| acc * t + c[1]);
        let step = Step {
            t_old: 0.0,
            t_new: 1.0,
            y_old: [0.0, 1.0],
            y_new: [0.0, poly(1.0)],
            f_old: [1.0, d[0]],
            f_new: [poly(1.0), d.iter().sum()],
            last: true,
            h: 1.0,
            interp: Interp::Taylor { coeffs: &coeffs },
        };
        let mut taylor = ExtremaTracker::new();
        let _ = taylor.observe(&step);
        let t: Vec<f64> = taylor.extremes().iter().map(|e| e.t).collect();
        assert_eq!(t.len(), 3, "{t:?}");
        for (got, want) in t.iter().zip([0.3, 0.31, 0.8]) {
            assert!((got - want).abs() < 1e-12, "{t:?}");
        }
        struct Plain<'a>(&'a Step<'a>);
        impl DenseStep for Plain<'_> {
            fn t_old(&self) -> f64 {
                self.0.t_old
            }
            fn t_new(&self) -> f64 {
                self.0.t_new
            }
            fn dense_both(&self, t: f64) -> (State, State) {
                self.0.dense_both(t)
            }
        }
        let mut sampled = ExtremaTracker::new();
        let _ = sampled.observe(&Plain(&step));
        assert_eq!(sampled.extremes().len(), 1);
        assert!((sampled.extremes()[0].t - 0.8).abs() < 1e-12);
    }
}
