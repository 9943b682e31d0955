//! Absorbed power `P = c_PTO ε̇²` (W) and its means (paper §4.3, Figs. 12–14).
//!
//! The energy `∫ P dt` is integrated on the dense output, step by step, with 8-point
//! Gauss–Legendre quadrature: exact (to rounding) for the product of DOP853's degree-7
//! interpolant squared and a c_PTO linear in time (degree 15 = 2·8 − 1), so the mean
//! powers here carry only the integration's own error, whatever the output grid.
//!
//! * [`power_integral`]: ∫ₐᵇ c_PTO ε̇² dt within one step.
//! * [`EnergyMeter`]: the energy and mean power over a fixed window `[t_start, t_end]`.
//! * [`MovingMeanPower`]: the paper's moving average over 24 forcing periods — "24 times
//!   the forcing period T, in order to be an integer multiple of superharmonics up to the
//!   8th order" — taken over 24 consecutive forcing *cycles* (between pitch maxima), which
//!   is 24 T for a harmonic excitation and follows the instantaneous period along a chirp.

use std::collections::VecDeque;

use super::DenseStep;

/// Gauss–Legendre nodes on [−1, 1] (positive half; the rule is symmetric) …
const GL_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// … and weights (they sum to 1 on each half).
const GL_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_26,
];

/// 8-point Gauss–Legendre quadrature of `f` over `[a, b]`.
pub(crate) fn gauss_legendre_8(mut f: impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    gauss_legendre_8_nodes(a, b).map(|(t, w)| w * f(t)).sum()
}

/// The nodes of [`gauss_legendre_8`] on `[a, b]` with their weights (which sum to
/// b − a), for integrating several integrands at once.
pub(crate) fn gauss_legendre_8_nodes(a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> {
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    GL_X.iter()
        .zip(GL_W)
        .flat_map(move |(x, w)| [(m - r * x, r * w), (m + r * x, r * w)])
}

/// The energy `∫ₐᵇ c_PTO(t) ε̇(t)² dt` (J) for a precession rate given as a function of
/// time on `[a, b]` — the one quadrature of power in the crate: 8-point Gauss–Legendre,
/// exact for a polynomial ε̇ of degree ≤ 7 with a c_PTO linear in time. Zero when `b ≤ a`.
pub fn energy(rate: impl Fn(f64) -> f64, a: f64, b: f64, c_pto: impl Fn(f64) -> f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    gauss_legendre_8(
        |t| {
            let v = rate(t);
            c_pto(t) * v * v
        },
        a,
        b,
    )
}

/// The energy absorbed within one step, `[a, b]` inside `[t_old, t_new]`, from the dense
/// output ([`energy`] of the interpolant's ε̇).
pub fn power_integral<S: DenseStep + ?Sized>(
    step: &S,
    a: f64,
    b: f64,
    c_pto: impl Fn(f64) -> f64,
) -> f64 {
    energy(|t| step.dense(t)[1], a, b, c_pto)
}

/// Energy and mean power over one window `[t_start, t_end]`, fed steps in order.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyMeter {
    t_start: f64,
    t_end: f64,
    energy: f64,
    covered: f64,
}

impl EnergyMeter {
    /// A meter over `[t_start, t_end]`.
    pub fn new(t_start: f64, t_end: f64) -> Self {
        Self {
            t_start,
            t_end,
            energy: 0.0,
            covered: 0.0,
        }
    }

    /// Adds the part of the step inside the window.
    pub fn observe<S: DenseStep + ?Sized>(&mut self, step: &S, c_pto: impl Fn(f64) -> f64) {
        self.add(step, |a, b| power_integral(step, a, b, c_pto));
    }

    /// Adds the part of the step inside the window for the PTO `pto` (any torque law:
    /// its power `−τ ε̇` at the quadrature's nodes of the dense output).
    pub fn observe_pto<S: DenseStep + ?Sized>(&mut self, step: &S, pto: &crate::pto::Pto) {
        let power = |t: f64| {
            let y = step.dense(t);
            pto.power(t, y[0], y[1])
        };
        self.add(step, |a, b| gauss_legendre_8(power, a, b));
    }

    /// Adds `energy(a, b)` over `[a, b]`, the step's part inside the window, if any.
    fn add<S: DenseStep + ?Sized>(&mut self, step: &S, energy: impl FnOnce(f64, f64) -> f64) {
        let a = step.t_old().max(self.t_start);
        let b = step.t_new().min(self.t_end);
        if b > a {
            self.energy += energy(a, b);
            self.covered += b - a;
        }
    }

    /// Energy absorbed in the window so far, J.
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// Length of the window the steps have covered so far, s.
    pub fn covered(&self) -> f64 {
        self.covered
    }

    /// Mean power over the covered part of the window, W (NaN before any coverage).
    pub fn mean_power(&self) -> f64 {
        self.energy / self.covered
    }
}

/// One value of the moving mean power.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeanPowerPoint {
    /// Start of the averaging window (a cycle mark), s.
    pub t_start: f64,
    /// End of the averaging window (a cycle mark), s.
    pub t_end: f64,
    /// Mean of P over the window, W.
    pub mean_w: f64,
    /// c_PTO at the window's centre, N m s/rad.
    pub c_pto: f64,
}

impl MeanPowerPoint {
    /// The window's centre, s.
    pub fn t_centre(&self) -> f64 {
        0.5 * (self.t_start + self.t_end)
    }
}

/// Streaming moving mean of P over a fixed number of consecutive forcing cycles (the
/// paper's 24), the cycles delimited by given marks — the pitch maxima. A value is
/// emitted at every mark once that many complete cycles lie behind it; the partial cycle
/// before the first mark reached is not used. Memory: one energy per cycle of the window.
#[derive(Clone, Debug)]
pub struct MovingMeanPower {
    marks: Vec<f64>,
    /// Index of the next mark to reach.
    next: usize,
    /// Whether a mark has been reached, so that a cycle is in progress.
    in_cycle: bool,
    cycles: usize,
    /// Energies of the last complete cycles (at most `cycles`).
    ring: VecDeque<f64>,
    /// Energy of the cycle in progress (since `marks[next - 1]`).
    current: f64,
    found: Vec<MeanPowerPoint>,
}

impl MovingMeanPower {
    /// The paper's averaging length, in forcing periods.
    pub const PAPER_CYCLES: usize = 24;

    /// A moving mean over `cycles` (≥ 1) cycles between consecutive `marks` (sorted here,
    /// non-finite ones dropped).
    pub fn new(marks: Vec<f64>, cycles: usize) -> Self {
        Self {
            marks: super::sorted_times(marks),
            next: 0,
            in_cycle: false,
            cycles: cycles.max(1),
            ring: VecDeque::new(),
            current: 0.0,
            found: Vec::new(),
        }
    }

    /// Feeds one step (steps in order) and stores the points completed in it.
    pub fn observe<S: DenseStep + ?Sized>(&mut self, step: &S, c_pto: impl Fn(f64) -> f64) {
        let mut found = std::mem::take(&mut self.found);
        self.observe_with(step, c_pto, |p| found.push(p));
        self.found = found;
    }

    /// Feeds one step and hands the completed points to `sink` without storing them.
    pub fn observe_with<S: DenseStep + ?Sized>(
        &mut self,
        step: &S,
        c_pto: impl Fn(f64) -> f64,
        mut sink: impl FnMut(MeanPowerPoint),
    ) {
        let (t_old, t_new) = (step.t_old(), step.t_new());
        let tol = super::end_tolerance(step);
        if !self.in_cycle {
            // Marks before the run's start are of no use.
            while self.marks.get(self.next).is_some_and(|&m| m < t_old) {
                self.next += 1;
            }
        }
        let mut a = t_old;
        while let Some(&m) = self.marks.get(self.next) {
            if m > t_new + tol {
                break;
            }
            let m_in = m.min(t_new).max(a);
            if self.in_cycle {
                self.current += power_integral(step, a, m_in, &c_pto);
                self.ring.push_back(self.current);
                if self.ring.len() > self.cycles {
                    self.ring.pop_front();
                }
                if self.ring.len() == self.cycles {
                    let t_start = self.marks[self.next - self.cycles];
                    let energy: f64 = self.ring.iter().sum();
                    sink(MeanPowerPoint {
                        t_start,
                        t_end: m,
                        mean_w: energy / (m - t_start),
                        c_pto: c_pto(0.5 * (t_start + m)),
                    });
                }
            }
            self.in_cycle = true;
            self.current = 0.0;
            self.next += 1;
            a = m_in;
        }
        if self.in_cycle {
            self.current += power_integral(step, a, t_new, &c_pto);
        }
    }

    /// The points stored by [`observe`](Self::observe).
    pub fn points(&self) -> &[MeanPowerPoint] {
        &self.found
    }

    /// Takes the stored points out.
    pub fn take(&mut self) -> Vec<MeanPowerPoint> {
        std::mem::take(&mut self.found)
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{exact_steps, run_signal};
    use super::*;
    use crate::excitation::{Chirp, Direction, Excitation, Sweep};
    use std::f64::consts::TAU;
    use std::ops::ControlFlow;

    #[test]
    fn gauss_legendre_is_exact_to_degree_15() {
        let w: f64 = GL_W.iter().sum();
        assert!((w - 1.0).abs() < 1e-15);
        for n in 0..=15 {
            let q = gauss_legendre_8(|x| x.powi(n), 0.0, 2.0);
            let exact = 2f64.powi(n + 1) / (n + 1) as f64;
            assert!((q - exact).abs() < 1e-13 * exact, "x^{n}: {q} vs {exact}");
        }
        // Degree 16 is not exact.
        let q = gauss_legendre_8(|x| x.powi(16), 0.0, 2.0);
        assert!((q - 2f64.powi(17) / 17.0).abs() > 1e-6);
    }

    #[test]
    fn mean_power_of_a_sine_is_c_a2_over_2() {
        let (a, w, c) = (0.7, 1.9, 3.0e3);
        let s = |t: f64| a * (w * t).sin();
        let ds = |t: f64| a * w * (w * t).cos();
        let period = TAU / w;
        let (t0, t1) = (3.0 * period, 40.0 * period);
        let mut meter = EnergyMeter::new(t0, t1);
        let marks: Vec<f64> = (0..=50).map(|k| k as f64 * period).collect();
        let mut moving = MovingMeanPower::new(marks, MovingMeanPower::PAPER_CYCLES);
        run_signal(s, ds, 0.0, 50.0 * period, 1e-11, f64::INFINITY, |st| {
            meter.observe(st, |_| c);
            moving.observe(st, |_| c);
            ControlFlow::Continue(())
        });
        let want = c * a * a / 2.0;
        assert!((meter.covered() - (t1 - t0)).abs() < 1e-9);
        assert!(
            (meter.mean_power() - want).abs() < 1e-8 * want,
            "{}",
            meter.mean_power()
        );
        // Marks 0..=50 periods: windows ending at marks 24..=50.
        let pts = moving.points();
        assert_eq!(pts.len(), 27);
        for (k, p) in pts.iter().enumerate() {
            assert!((p.t_end - (24 + k) as f64 * period).abs() < 1e-12);
            assert!((p.t_end - p.t_start - 24.0 * period).abs() < 1e-9);
            assert!((p.mean_w - want).abs() < 1e-8 * want, "{p:?}");
            assert_eq!(p.c_pto, c);
        }
    }

    #[test]
    fn ramp_energy_is_exact_on_exact_steps() {
        // ε̇ = t² on [0, 2] with c(t) = 1 + 3t: ∫ (1 + 3t) t⁴ = 2⁵/5 + 3·2⁶/6 = 38.4.
        let mut meter = EnergyMeter::new(-1.0, 5.0);
        exact_steps(
            0.0,
            2.0,
            0.3,
            &|t| t * t * t / 3.0,
            &|t| t * t,
            &|t| 2.0 * t,
            |st| {
                meter.observe(st, |t| 1.0 + 3.0 * t);
                ControlFlow::Continue(())
            },
        );
        assert!((meter.energy() - 38.4).abs() < 1e-12, "{}", meter.energy());
        assert_eq!(meter.covered(), 2.0);
        // Only part of a step inside the window.
        let mut part = EnergyMeter::new(0.45, 0.5);
        exact_steps(0.0, 2.0, 0.3, &|_| 0.0, &|t| t * t, &|t| 2.0 * t, |st| {
            part.observe(st, |_| 1.0);
            ControlFlow::Continue(())
        });
        let want = (0.5f64.powi(5) - 0.45f64.powi(5)) / 5.0;
        assert!((part.energy() - want).abs() < 1e-15);
    }

    #[test]
    fn moving_mean_follows_a_chirp_and_the_partial_first_cycle_is_dropped() {
        // A chirp 3 → 6 s; ε̇ = a sin(φ(t)) locked to its phase: every cycle's mean of P is
        // c a²/2 · (1 + O(ḟ/f²)), the cycles of the window vary in length.
        let chirp = Chirp::new(
            [0.0, 0.1, 0.0],
            (3.0, 6.0),
            600.0,
            Direction::Up,
            Sweep::Frequency,
        )
        .unwrap();
        let a = 1.1;
        let s = |t: f64| a * chirp.phase(t).sin();
        let ds = |t: f64| a * chirp.phase(t).cos() * chirp.phase_rates(t).0;
        let marks = chirp.pitch_maxima(0.0, 600.0);
        let mut moving = MovingMeanPower::new(marks.clone(), 24);
        run_signal(s, ds, 1.0, 600.0, 1e-11, f64::INFINITY, |st| {
            moving.observe(st, |_| 2.0);
            ControlFlow::Continue(())
        });
        let pts = moving.points();
        // The first mark reached is marks[1] (marks[0] = 0 is before the start at t = 1).
        assert_eq!(pts[0].t_start, marks[1]);
        assert_eq!(pts[0].t_end, marks[25]);
        assert_eq!(pts.len(), marks.len() - 25);
        for p in pts {
            assert!((p.mean_w - a * a).abs() < 2e-3 * a * a, "{p:?}");
        }
        // The window is 24 cycles, not 24 periods of one fixed length.
        let first = pts[0].t_end - pts[0].t_start;
        let last = pts[pts.len() - 1].t_end - pts[pts.len() - 1].t_start;
        assert!(first > 1.2 * last || last > 1.2 * first, "{first} {last}");
    }
}
