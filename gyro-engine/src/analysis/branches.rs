//! The number of branches of a series p_i (ε̇_m or ε̇_a), paper §4.2 and Fig. 11.
//!
//! # The test at one point
//!
//! Two points of a series are *on the same branch* when
//!
//! ```text
//! close(i, j)  ⇔  |p_j − p_i| ≤ r · max(|p_i|, f · max|p|)      r = 0.005, f = 10⁻³,
//! ```
//!
//! the paper's "relative difference lower than 0.5 %", with a floor on the scale (a
//! thousandth of the series' largest magnitude) so that points near 0 are not held to a
//! vanishing tolerance. At point i the count is the smallest N in 1..=16 with
//! `close(i, i+N)`, confirmed by `close(i, i+2N)` and `close(i, i+3N)`
//! ([`branch_count_at`], [`branch_counts`]: the paper's per-point count of Fig. 11).
//!
//! # The count of a window
//!
//! A window (e.g. the steady-state window of `gyro-sim regime`, or one window along a
//! chirp) gets **the smallest N in 1..=16 for which the per-point test at N holds at every
//! i of the window with i + 3N inside it** ([`branch_count`]), with max|p| the largest
//! magnitude in the window. That is: the series is N-periodic over the whole window within
//! the 0.5 % tolerance, checked three periods ahead. If no N ≤ 16 passes, the window is
//! **chaotic** (the paper's "> 16"). A window too short to test some N (fewer than
//! 3N + 1 points) without a smaller N having passed is [`BranchCount::Undetermined`] — it
//! takes 49 points to call a window chaotic. `gyro-sim regime`'s default window of 48
//! forcing periods, bounded by pitch maxima, holds exactly 49 samples of ε̇_m: every
//! N ≤ 16 is testable, N = 16 at one i only (a longer window confirms large N better).
//!
//! Why every i rather than a majority: for an exactly N-periodic series the test at N
//! holds at every point, so "every" loses nothing there; a smaller M ≠ N passes only if
//! the whole window is M-periodic within tolerance, so an accidental near-coincidence of
//! two branches at a few points cannot lower the count (with a per-point count it does,
//! locally). A window that straddles a jump between regimes, or contains intermittent
//! bursts, fails every N and is reported as not periodic, which is the honest answer for
//! that window; the per-point counts ([`branch_counts`]) remain available to locate the
//! jump, and [`BranchCriterion::min_fraction`] relaxes "every" to a fraction if needed.
//!
//! Caveats (the paper's own): many branches do not by themselves mean chaos — a
//! quasi-periodic response (two incommensurate frequencies) also has more than 16 branches
//! — and 16 is an arbitrary threshold. The largest Lyapunov exponent
//! ([`lyapunov`](super::lyapunov)) is the rigorous test.

/// The number of branches of a series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BranchCount {
    /// N branches, 1 ≤ N ≤ 16 (the series repeats every N points).
    Periodic(usize),
    /// No N ≤ 16 fits: "seemingly chaotic" (the paper's "> 16").
    Chaotic,
    /// The series is too short to test every N ≤ 16, and no smaller N fitted.
    Undetermined,
}

impl BranchCount {
    /// N for a periodic series, else `None`.
    pub fn branches(self) -> Option<usize> {
        match self {
            BranchCount::Periodic(n) => Some(n),
            _ => None,
        }
    }

    /// Whether the series was found chaotic (more than 16 branches).
    pub fn is_chaotic(self) -> bool {
        self == BranchCount::Chaotic
    }

    /// `periodic`, `chaotic` or `undetermined` (too short a series to tell), as the JSON
    /// outputs say it: `branches: null` alone cannot tell the last two apart.
    pub fn classification(self) -> &'static str {
        match self {
            BranchCount::Periodic(_) => "periodic",
            BranchCount::Chaotic => "chaotic",
            BranchCount::Undetermined => "undetermined",
        }
    }
}

/// The parameters of the branch test. [`Default`] is the paper's (and docs/analyses.md §6's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchCriterion {
    /// Relative tolerance r (default 0.005, the paper's 0.5 %).
    pub rel_tol: f64,
    /// Scale floor f as a fraction of max|p| (default 10⁻³).
    pub floor: f64,
    /// Largest count tested (default 16; more ⇒ chaotic).
    pub max_branches: usize,
    /// Fraction of the testable points of a window at which the test must hold for the
    /// window's count (default 1: every point). Only [`branch_count_with`] uses it.
    pub min_fraction: f64,
}

impl Default for BranchCriterion {
    fn default() -> Self {
        Self {
            rel_tol: 0.005,
            floor: 1e-3,
            max_branches: 16,
            min_fraction: 1.0,
        }
    }
}

impl BranchCriterion {
    /// `close(i, j)` with `scale = max|p|`.
    fn close(&self, series: &[f64], i: usize, j: usize, scale: f64) -> bool {
        let (pi, pj) = (series[i], series[j]);
        (pj - pi).abs() <= self.rel_tol * pi.abs().max(self.floor * scale)
    }

    /// The test at point i for count n (needs i + 3n < len).
    fn holds(&self, series: &[f64], i: usize, n: usize, scale: f64) -> bool {
        (1..=3).all(|m| self.close(series, i, i + m * n, scale))
    }
}

/// max|p| over the finite values (0 if none).
fn max_abs(series: &[f64]) -> f64 {
    series
        .iter()
        .filter(|p| p.is_finite())
        .fold(0.0, |m, p| m.max(p.abs()))
}

/// The branch count of a window's series with the paper's criterion (see the module docs).
pub fn branch_count(series: &[f64]) -> BranchCount {
    branch_count_with(series, &BranchCriterion::default())
}

/// The branch count of a window's series: the smallest N ≤ `max_branches` whose test holds
/// at (a fraction `min_fraction` of) every i with i + 3N in the window.
pub fn branch_count_with(series: &[f64], criterion: &BranchCriterion) -> BranchCount {
    let scale = max_abs(series);
    let len = series.len();
    for n in 1..=criterion.max_branches {
        if len < 3 * n + 1 {
            return BranchCount::Undetermined;
        }
        let testable = len - 3 * n;
        let need = (criterion.min_fraction.clamp(0.0, 1.0) * testable as f64).ceil() as usize;
        let need = need.max(1);
        let mut passed = 0;
        let mut failed = 0;
        for i in 0..testable {
            if criterion.holds(series, i, n, scale) {
                passed += 1;
                if passed >= need {
                    break;
                }
            } else {
                failed += 1;
                if failed > testable - need {
                    break;
                }
            }
        }
        if passed >= need {
            return BranchCount::Periodic(n);
        }
    }
    BranchCount::Chaotic
}

/// The paper's per-point count at index `i`, with `scale = max|p|` (of the series, or of a
/// local window): the smallest N with the test holding at i; [`BranchCount::Chaotic`] when
/// no N ≤ `max_branches` does and all were testable, [`BranchCount::Undetermined`] when
/// the series ends before i + 3N for an untested N.
pub fn branch_count_at(
    series: &[f64],
    i: usize,
    scale: f64,
    criterion: &BranchCriterion,
) -> BranchCount {
    for n in 1..=criterion.max_branches {
        if i + 3 * n >= series.len() {
            return BranchCount::Undetermined;
        }
        if criterion.holds(series, i, n, scale) {
            return BranchCount::Periodic(n);
        }
    }
    BranchCount::Chaotic
}

/// The per-point counts of a whole series (scale: its max|p|), as in the paper's Fig. 11
/// along a chirp. The last points are [`BranchCount::Undetermined`] unless a small N fits.
pub fn branch_counts(series: &[f64], criterion: &BranchCriterion) -> Vec<BranchCount> {
    let scale = max_abs(series);
    (0..series.len())
        .map(|i| branch_count_at(series, i, scale, criterion))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::testing::run_signal;
    use super::super::{ExtremaTracker, StroboscopicSampler, amplitude_mean_series};
    use super::*;
    use crate::excitation::{Harmonic, SplitMix64};
    use std::f64::consts::TAU;

    fn periodic(values: &[f64], len: usize) -> Vec<f64> {
        (0..len).map(|i| values[i % values.len()]).collect()
    }

    #[test]
    fn exact_periodic_series() {
        assert_eq!(
            branch_count(&periodic(&[2.0], 10)),
            BranchCount::Periodic(1)
        );
        assert_eq!(
            branch_count(&periodic(&[1.0, 2.0], 60)),
            BranchCount::Periodic(2)
        );
        let four = [1.0, 0.3, -0.7, 0.31];
        assert_eq!(branch_count(&periodic(&four, 60)), BranchCount::Periodic(4));
        let sixteen: Vec<f64> = (0..16).map(|k| 1.0 + 0.1 * k as f64).collect();
        assert_eq!(
            branch_count(&periodic(&sixteen, 49)),
            BranchCount::Periodic(16)
        );
        // 17 distinct values repeating: more than 16 branches.
        let seventeen: Vec<f64> = (0..17).map(|k| 1.0 + 0.1 * k as f64).collect();
        assert_eq!(
            branch_count(&periodic(&seventeen, 100)),
            BranchCount::Chaotic
        );
        // Too short to decide.
        assert_eq!(
            branch_count(&periodic(&seventeen, 40)),
            BranchCount::Undetermined
        );
        assert_eq!(branch_count(&[1.0, 2.0]), BranchCount::Undetermined);
        assert_eq!(branch_count(&[]), BranchCount::Undetermined);
    }

    #[test]
    fn tolerance_and_floor() {
        // 0.4 % jitter around one value: one branch; 0.6 %: not.
        let jit = |d: f64| {
            (0..40)
                .map(|i| 1.0 + d * (i % 2) as f64)
                .collect::<Vec<_>>()
        };
        assert_eq!(branch_count(&jit(0.004)), BranchCount::Periodic(1));
        assert_eq!(branch_count(&jit(0.006)), BranchCount::Periodic(2));
        // Near zero the floor 1e-3·max|p| applies: 1e-6 steps around 0 next to a branch at
        // 1 are "the same" (tolerance 0.005·1e-3 = 5e-6), …
        let near0 = periodic(&[1.0, 0.0, 1.0, 1e-6], 40);
        assert_eq!(branch_count(&near0), BranchCount::Periodic(2));
        // … while without a floor they would not be.
        let strict = BranchCriterion {
            floor: 0.0,
            ..BranchCriterion::default()
        };
        assert_eq!(branch_count_with(&near0, &strict), BranchCount::Periodic(4));
    }

    #[test]
    fn a_near_coincidence_does_not_lower_the_window_count() {
        // Period 8 in which the even points drift by 0.1 % per step: at i = 0 the per-point
        // count finds p_2, p_4, p_6 within 0.5 % of p_0 and says 2, but the window is
        // 8-periodic and not 2-periodic (the odd points differ).
        let s = periodic(&[1.0, 5.0, 1.001, 6.0, 1.002, 7.0, 1.003, 8.0], 80);
        let per = branch_counts(&s, &BranchCriterion::default());
        assert_eq!(per[0], BranchCount::Periodic(2));
        assert_eq!(per[1], BranchCount::Periodic(8));
        assert_eq!(branch_count(&s), BranchCount::Periodic(8));
    }

    #[test]
    fn a_glitch_fails_every_point_but_not_a_fraction() {
        // 2-periodic except for one point: every-point fails for all N …
        let mut g = periodic(&[1.0, 2.0], 100);
        g[30] = 1.5;
        assert_eq!(branch_count(&g), BranchCount::Chaotic);
        // … a 90 % fraction accepts it, and the per-point counts locate the glitch.
        let relaxed = BranchCriterion {
            min_fraction: 0.9,
            ..BranchCriterion::default()
        };
        assert_eq!(branch_count_with(&g, &relaxed), BranchCount::Periodic(2));
        let per = branch_counts(&g, &BranchCriterion::default());
        assert_eq!(per[0], BranchCount::Periodic(2));
        assert_eq!(per[30], BranchCount::Chaotic);
        // 28 + 2 lands on the glitch; 28 + 4, + 8, + 12 do not.
        assert_eq!(per[28], BranchCount::Periodic(4));
        assert_eq!(per[99], BranchCount::Undetermined);
    }

    #[test]
    fn white_noise_is_chaotic() {
        let mut rng = SplitMix64::new(0x5EED);
        for _ in 0..20 {
            let s: Vec<f64> = (0..200).map(|_| rng.next_f64() * 2.0 - 1.0).collect();
            assert_eq!(branch_count(&s), BranchCount::Chaotic);
            let per = branch_counts(&s, &BranchCriterion::default());
            let chaotic = per.iter().filter(|c| c.is_chaotic()).count();
            assert!(chaotic > 140, "{chaotic} of 200 per-point counts chaotic");
        }
    }

    #[test]
    fn quasi_periodic_counts_as_more_than_16() {
        // p_i = cos(2π i φ), φ the golden ratio: never repeats (a quasi-periodic response
        // sampled stroboscopically). The branch test calls it chaotic; a Lyapunov exponent
        // would be 0.
        let phi = 0.5 * (1.0 + 5f64.sqrt());
        let s: Vec<f64> = (0..200).map(|i| (TAU * phi * i as f64).cos()).collect();
        assert_eq!(branch_count(&s), BranchCount::Chaotic);
    }

    /// ε̇ built from harmonics of the forcing frequency ω and of ω/2, ω/4: the stroboscopic
    /// series at the pitch maxima has 1, 2 and 4 branches; a DOP853 run gives ε̇.
    #[test]
    fn stroboscopic_branch_counts_of_period_1_2_4_signals() {
        let period = 4.0;
        let w = TAU / period;
        let exc = Harmonic::new([0.0, 0.14, 0.0], period).unwrap();
        type Sig = (Box<dyn Fn(f64) -> f64>, Box<dyn Fn(f64) -> f64>, usize);
        let signals: Vec<Sig> = vec![
            (
                Box::new(move |t| (w * t).sin() + 0.3 * (3.0 * w * t).cos()),
                Box::new(move |t| w * (w * t).cos() - 0.9 * w * (3.0 * w * t).sin()),
                1,
            ),
            (
                Box::new(move |t| (w * t).cos() + 0.5 * (0.5 * w * t).cos()),
                Box::new(move |t| -w * (w * t).sin() - 0.25 * w * (0.5 * w * t).sin()),
                2,
            ),
            (
                Box::new(move |t| {
                    (w * t).cos() + 0.5 * (0.5 * w * t).cos() + 0.25 * (0.25 * w * t + 0.3).cos()
                }),
                Box::new(move |t| {
                    -w * (w * t).sin()
                        - 0.25 * w * (0.5 * w * t).sin()
                        - 0.0625 * w * (0.25 * w * t + 0.3).sin()
                }),
                4,
            ),
        ];
        for (s, ds, n) in &signals {
            let (t0, t1) = (0.0, 64.0 * period);
            let mut strobe = StroboscopicSampler::from_excitation(&exc, t0, t1);
            let mut ext = ExtremaTracker::new();
            run_signal(s, ds, t0, t1, 1e-11, f64::INFINITY, |st| {
                strobe.observe(st)?;
                ext.observe(st)
            });
            let m = strobe.eps_dot_m();
            assert_eq!(m.len(), 65);
            assert_eq!(branch_count(&m), BranchCount::Periodic(*n), "{m:?}");
            // ε̇_a repeats once per response period (n forcing periods): its count is the
            // number of half-cycles per response period, or a divisor of it.
            let e = ext.into_extremes();
            let amps: Vec<f64> = amplitude_mean_series(&e)
                .iter()
                .map(|p| p.amplitude)
                .collect();
            let per_response = e
                .iter()
                .filter(|x| {
                    // Offset from the pitch maxima, where the period-2 signal has extremes.
                    let (a, b) = (16.1 * period, (16.1 + *n as f64) * period);
                    x.t >= a && x.t < b
                })
                .count();
            let na = branch_count(&amps).branches().expect("ε̇_a periodic");
            assert_eq!(
                per_response % na,
                0,
                "n = {n}: {na} vs {per_response} half-cycles"
            );
        }
    }
}
