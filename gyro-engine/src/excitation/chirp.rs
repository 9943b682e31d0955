//! Linear chirp: a sweep between two periods over `[0, duration]` with the exact phase.

use std::f64::consts::TAU;
use std::fmt;
use std::str::FromStr;

use super::{Excitation, ExcitationError, PITCH, finite_amplitudes, positive};
use crate::model::PlatformMotion;

/// Which way the chirp sweeps (CLI `--chirp up|down`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Frequency increases: from the long period B to the short period A.
    #[default]
    Up,
    /// Frequency decreases: from the short period A to the long period B.
    Down,
}

/// Which quantity is linear in time (CLI `--sweep frequency|period`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Sweep {
    /// Instantaneous frequency f(t) = f₀ + (f₁ − f₀) t/D (the default).
    #[default]
    Frequency,
    /// Instantaneous period P(t) = P₀ + (P₁ − P₀) t/D.
    Period,
}

impl Direction {
    /// Both directions, up first.
    pub const ALL: [Direction; 2] = [Direction::Up, Direction::Down];

    /// The name in flags and reports (`up`, `down`).
    pub fn name(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }

    /// One line on what it is, for `--help`.
    pub fn about(self) -> &'static str {
        match self {
            Direction::Up => "Frequency upward: from period B to period A",
            Direction::Down => "Frequency downward: from period A to period B",
        }
    }
}

impl Sweep {
    /// Both kinds, the default first.
    pub const ALL: [Sweep; 2] = [Sweep::Frequency, Sweep::Period];

    /// The name in flags and reports (`frequency`, `period`).
    pub fn name(self) -> &'static str {
        match self {
            Sweep::Frequency => "frequency",
            Sweep::Period => "period",
        }
    }

    /// One line on what it is, for `--help`.
    pub fn about(self) -> &'static str {
        match self {
            Sweep::Frequency => "The instantaneous frequency is linear in time",
            Sweep::Period => "The instantaneous period is linear in time",
        }
    }
}

impl FromStr for Direction {
    type Err = ExcitationError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let choices = [("up", Self::Up), ("down", Self::Down)];
        super::keyword("chirp", "`up` or `down`", s, &choices)
    }
}

impl FromStr for Sweep {
    type Err = ExcitationError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let choices = [("frequency", Self::Frequency), ("period", Self::Period)];
        super::keyword("sweep", "`frequency` or `period`", s, &choices)
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Sweep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A linear chirp over `[0, D]` between periods A < B (s), each axis `A_i cos φ(t)`:
///
/// ```text
/// Φ_i = A_i cos φ,   Φ̇_i = −A_i φ̇ sin φ,   Φ̈_i = −A_i (φ̈ sin φ + φ̇² cos φ),
/// φ(t) = 2π ∫₀ᵗ f(s) ds   (exact; φ(0) = 0).
/// ```
///
/// [`Direction::Up`] starts at period P₀ = B and ends at P₁ = A; [`Direction::Down`] the
/// reverse. With [`Sweep::Frequency`] f(t) = f₀ + k t, k = (f₁ − f₀)/D, and
/// φ = 2π (f₀ t + ½ k t²); with [`Sweep::Period`] P(t) = P₀ + κ t, κ = (P₁ − P₀)/D, and
/// φ = 2π ln(P(t)/P₀)/κ.
///
/// Outside `[0, D]` the chirp holds its end frequency (f₀ before 0, f₁ after D) with a
/// continuous phase, so an integrator stepping slightly past either end sees a plain
/// harmonic continuation (φ and φ̇ are continuous there, φ̈ jumps to 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Chirp {
    amplitude: [f64; 3],
    period_range: (f64, f64),
    duration: f64,
    direction: Direction,
    sweep: Sweep,
    /// P₀, P₁ and f₀ = 1/P₀, f₁ = 1/P₁.
    p0: f64,
    p1: f64,
    f0: f64,
    f1: f64,
    /// k = df/dt (frequency sweep) or κ = dP/dt (period sweep).
    slope: f64,
    /// φ(D)/2π, cycles completed over the sweep.
    cycles_end: f64,
}

impl Chirp {
    /// Amplitudes `[δ_a, θ_a, ψ_a]` (rad), the period range `(A, B)` with 0 < A < B (s), the
    /// sweep duration D > 0 (s), the direction and which quantity is linear in time.
    pub fn new(
        amplitude: [f64; 3],
        period_range: (f64, f64),
        duration: f64,
        direction: Direction,
        sweep: Sweep,
    ) -> Result<Self, ExcitationError> {
        let amplitude = finite_amplitudes(amplitude)?;
        let (a, b) = period_range;
        positive("period-range", a)?;
        positive("period-range", b)?;
        if a >= b {
            return Err(ExcitationError::new(
                "period-range",
                "A:B with A < B",
                format!("{a}:{b}"),
            ));
        }
        let duration = positive("duration", duration)?;
        let (p0, p1) = match direction {
            Direction::Up => (b, a),
            Direction::Down => (a, b),
        };
        let (f0, f1) = (1.0 / p0, 1.0 / p1);
        let slope = match sweep {
            Sweep::Frequency => (f1 - f0) / duration,
            Sweep::Period => (p1 - p0) / duration,
        };
        let mut chirp = Self {
            amplitude,
            period_range,
            duration,
            direction,
            sweep,
            p0,
            p1,
            f0,
            f1,
            slope,
            cycles_end: 0.0,
        };
        chirp.cycles_end = chirp.sweep_cycles(duration);
        Ok(chirp)
    }

    /// Amplitudes `[δ_a, θ_a, ψ_a]`, rad.
    pub fn amplitude(&self) -> [f64; 3] {
        self.amplitude
    }

    /// The period range `(A, B)`, A < B, s.
    pub fn period_range(&self) -> (f64, f64) {
        self.period_range
    }

    /// The sweep duration D, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The sweep direction.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// Which quantity is linear in time.
    pub fn sweep(&self) -> Sweep {
        self.sweep
    }

    /// The period at t = 0 (B for up, A for down), s.
    pub fn start_period(&self) -> f64 {
        self.p0
    }

    /// The period at t = D (A for up, B for down), s.
    pub fn end_period(&self) -> f64 {
        self.p1
    }

    /// Cycles φ/2π inside the sweep, `0 ≤ t ≤ D`.
    fn sweep_cycles(&self, t: f64) -> f64 {
        match self.sweep {
            Sweep::Frequency => t * (self.f0 + 0.5 * self.slope * t),
            // ln(P/P₀)/κ with P/P₀ = 1 + κt/P₀; κ ≠ 0 because A < B.
            Sweep::Period => (self.slope * t / self.p0).ln_1p() / self.slope,
        }
    }

    /// The phase φ(t)/2π in cycles (continuous, strictly increasing, 0 at t = 0).
    pub fn cycles(&self, t: f64) -> f64 {
        if t <= 0.0 {
            self.f0 * t
        } else if t >= self.duration {
            self.cycles_end + self.f1 * (t - self.duration)
        } else {
            self.sweep_cycles(t)
        }
    }

    /// The phase φ(t) = 2π ∫₀ᵗ f(s) ds, rad.
    pub fn phase(&self, t: f64) -> f64 {
        TAU * self.cycles(t)
    }

    /// The instantaneous frequency f(t) = φ̇/2π, Hz.
    pub fn frequency(&self, t: f64) -> f64 {
        if t <= 0.0 {
            self.f0
        } else if t >= self.duration {
            self.f1
        } else {
            match self.sweep {
                Sweep::Frequency => self.f0 + self.slope * t,
                Sweep::Period => 1.0 / (self.p0 + self.slope * t),
            }
        }
    }

    /// The instantaneous period P(t) = 1/f(t), s.
    pub fn period(&self, t: f64) -> f64 {
        if t <= 0.0 {
            self.p0
        } else if t >= self.duration {
            self.p1
        } else {
            match self.sweep {
                Sweep::Frequency => 1.0 / (self.f0 + self.slope * t),
                Sweep::Period => self.p0 + self.slope * t,
            }
        }
    }

    /// φ̇ = 2π f(t), rad/s, and φ̈ = 2π ḟ(t), rad/s² (0 outside `(0, D)`).
    pub fn phase_rates(&self, t: f64) -> (f64, f64) {
        if t <= 0.0 {
            (TAU * self.f0, 0.0)
        } else if t >= self.duration {
            (TAU * self.f1, 0.0)
        } else {
            match self.sweep {
                Sweep::Frequency => (TAU * (self.f0 + self.slope * t), TAU * self.slope),
                Sweep::Period => {
                    let p = self.p0 + self.slope * t;
                    (TAU / p, -TAU * self.slope / (p * p))
                }
            }
        }
    }

    /// The time at which φ(t)/2π = `c` cycles: the closed-form inverse of [`Chirp::cycles`].
    ///
    /// Frequency sweep: t = 2c / (f₀ + √(f₀² + 2kc)) (the cancellation-free root of
    /// ½kt² + f₀t − c = 0). Period sweep: t = P₀ (e^{κc} − 1)/κ.
    pub fn time_at_cycles(&self, c: f64) -> f64 {
        if c <= 0.0 {
            c / self.f0
        } else if c >= self.cycles_end {
            self.duration + (c - self.cycles_end) / self.f1
        } else {
            let t = match self.sweep {
                Sweep::Frequency => {
                    let disc = (self.f0 * self.f0 + 2.0 * self.slope * c).max(0.0);
                    2.0 * c / (self.f0 + disc.sqrt())
                }
                Sweep::Period => self.p0 * (self.slope * c).exp_m1() / self.slope,
            };
            t.clamp(0.0, self.duration)
        }
    }

    /// The time of the n-th maximum of the pitch θ(t) = θ_a cos φ(t): φ = 2πn for θ_a ≥ 0,
    /// φ = 2π(n + ½) for θ_a < 0. n = 0 is the first maximum at or after t = 0.
    pub fn pitch_maximum(&self, n: i64) -> f64 {
        self.time_at_cycles(n as f64 + self.pitch_offset())
    }

    fn pitch_offset(&self) -> f64 {
        super::pitch_maximum_offset(self.amplitude[PITCH])
    }
}

impl Excitation for Chirp {
    fn motion(&self, t: f64) -> PlatformMotion {
        let (w, dw) = self.phase_rates(t);
        super::cosine_motion(&self.amplitude, self.phase(t).sin_cos(), w, dw)
    }

    fn forcing_period(&self, t: f64) -> f64 {
        self.period(t)
    }

    /// The times where φ(t) = 2πn (θ_a ≥ 0) or 2π(n + ½) (θ_a < 0), by the closed-form
    /// inverse of the phase.
    fn pitch_maxima(&self, t0: f64, t1: f64) -> Vec<f64> {
        super::closed_form_pitch_maxima(
            t0,
            t1,
            |t| self.cycles(t),
            self.pitch_offset(),
            |n| self.pitch_maximum(n),
        )
    }

    fn series(&self, t: f64, order: usize, out: &mut crate::series::MotionSeries) -> Option<f64> {
        Some(self.motion_series(t, order, out))
    }
}

#[cfg(test)]
mod tests {
    use super::super::SplitMix64;
    use super::super::testing::assert_rates_match_differences;
    use super::*;

    const AMP: f64 = 0.139_626_340_159_546_36; // 8°
    const D: f64 = 30_000.0;

    fn variants() -> Vec<Chirp> {
        let mut v = Vec::new();
        for direction in [Direction::Up, Direction::Down] {
            for sweep in [Sweep::Frequency, Sweep::Period] {
                v.push(Chirp::new([0.02, AMP, -0.01], (3.0, 15.0), D, direction, sweep).unwrap());
            }
        }
        v
    }

    /// At many random times in and around [0, D], φ̇ and φ̈ equal central differences of φ
    /// and φ̇, and the axis rates/accelerations equal central differences of the angle/rate,
    /// relative to the local scale (A φ̇ for rates, A φ̇² for accelerations).
    #[test]
    fn derivatives_match_central_differences() {
        let mut rng = SplitMix64::new(0x5eed);
        for ch in variants() {
            for _ in 0..2000 {
                let t = -50.0 + (D + 100.0) * rng.next_f64();
                // Keep the stencil clear of the hold boundaries, where φ̈ jumps.
                if t.abs() < 1.0 || (t - D).abs() < 1.0 {
                    continue;
                }
                // h balances truncation (φ̇h)²/6 against the phase's rounding at φ ≈ 4·10⁴ rad:
                // the worst error over the record is then about 5e-8 of the scale.
                let h = 4e-5 * ch.period(t);
                let (w, dw) = ch.phase_rates(t);
                let fd_w = (ch.phase(t + h) - ch.phase(t - h)) / (2.0 * h);
                let fd_dw = (ch.phase_rates(t + h).0 - ch.phase_rates(t - h).0) / (2.0 * h);
                assert!(
                    (fd_w - w).abs() <= 1e-7 * w,
                    "{ch:?} t={t}: φ̇ {fd_w} vs {w}"
                );
                assert!(
                    (fd_dw - dw).abs() <= 1e-6 * dw.abs() + 1e-11 * w * w,
                    "{ch:?} t={t}: φ̈ {fd_dw} vs {dw}"
                );
                assert_rates_match_differences(&ch, ch.amplitude(), t, h, w);
            }
        }
    }

    #[test]
    fn end_periods_and_linearity() {
        for ch in variants() {
            let (start, end) = match ch.direction() {
                Direction::Up => (15.0, 3.0),
                Direction::Down => (3.0, 15.0),
            };
            assert_eq!(ch.start_period(), start);
            assert_eq!(ch.end_period(), end);
            assert!((ch.period(0.0) - start).abs() < 1e-12);
            assert!((ch.period(D) - end).abs() < 1e-12);
            assert!((ch.forcing_period(1e-9) - start).abs() < 1e-9);
            assert!((ch.forcing_period(D - 1e-9) - end).abs() < 1e-9);
            assert!((ch.frequency(D * 0.3) * ch.period(D * 0.3) - 1.0).abs() < 1e-15);
            // The chosen quantity is linear: its midpoint value is the mean of the ends.
            match ch.sweep() {
                Sweep::Frequency => {
                    let mid = 0.5 * (1.0 / start + 1.0 / end);
                    assert!((ch.frequency(D / 2.0) - mid).abs() < 1e-15);
                }
                Sweep::Period => {
                    assert!((ch.period(D / 2.0) - 0.5 * (start + end)).abs() < 1e-12);
                }
            }
            // Before 0 and after D the ends are held.
            assert_eq!(ch.period(-10.0), start);
            assert_eq!(ch.period(D + 10.0), end);
        }
        let up = Chirp::new(
            [0.0, AMP, 0.0],
            (3.0, 15.0),
            D,
            Direction::Up,
            Sweep::Frequency,
        );
        assert!(up.unwrap().frequency(D) > 0.3);
    }

    /// φ(0) = 0, φ is continuous (also across 0 and D) and strictly increasing, and the
    /// total cycle count has the closed form.
    #[test]
    fn phase_is_continuous_and_monotone() {
        for ch in variants() {
            assert_eq!(ch.phase(0.0), 0.0);
            let n = 300_000;
            let mut prev = ch.phase(-20.0);
            for k in 1..=n {
                let t = -20.0 + (D + 40.0) * k as f64 / n as f64;
                let p = ch.phase(t);
                let max_jump = ch.phase_rates(t).0.max(TAU / 3.0) * (D + 40.0) / n as f64;
                assert!(p > prev, "{ch:?}: not increasing at t={t}");
                assert!(p - prev <= 1.000_001 * max_jump, "{ch:?}: jump at t={t}");
                prev = p;
            }
            for edge in [0.0, D] {
                let (l, r) = (ch.phase(edge - 1e-9), ch.phase(edge + 1e-9));
                assert!((r - l).abs() < 1e-8, "{ch:?}: phase jump at {edge}");
                let (wl, wr) = (ch.phase_rates(edge - 1e-9).0, ch.phase_rates(edge + 1e-9).0);
                assert!((wr - wl).abs() < 1e-9, "{ch:?}: φ̇ jump at {edge}");
            }
            let (p0, p1) = (ch.start_period(), ch.end_period());
            let cycles = match ch.sweep() {
                Sweep::Frequency => D * 0.5 * (1.0 / p0 + 1.0 / p1),
                Sweep::Period => D * (p1 / p0).ln() / (p1 - p0),
            };
            assert!((ch.cycles(D) - cycles).abs() < 1e-9 * cycles);
        }
    }

    /// A span from one maximum to another holds both, although `cycles(time_at_cycles(n))`
    /// rounds below n for a good part of the n (which dropped the last window's end).
    #[test]
    fn a_span_between_two_maxima_holds_both() {
        for ch in variants() {
            for a in (0..200).step_by(7) {
                let b = a + 48;
                let ts = ch.pitch_maxima(ch.pitch_maximum(a), ch.pitch_maximum(b));
                assert_eq!(ts.len() as i64, b - a + 1, "{ch:?}: [{a}, {b}]");
            }
        }
    }

    /// The inverse phase inverts the phase, and the pitch-maximum times are maxima:
    /// θ = θ_a, θ̇ ≈ 0, θ̈ < 0, one per cycle, none missed.
    #[test]
    fn pitch_maxima_are_maxima() {
        let mut rng = SplitMix64::new(7);
        for base in variants() {
            for amp in [AMP, -AMP] {
                let ch = Chirp::new(
                    [0.0, amp, 0.0],
                    base.period_range(),
                    D,
                    base.direction(),
                    base.sweep(),
                )
                .unwrap();
                for _ in 0..1000 {
                    let c = -5.0 + (ch.cycles(D) + 10.0) * rng.next_f64();
                    let t = ch.time_at_cycles(c);
                    assert!((ch.cycles(t) - c).abs() < 1e-12 * c.abs().max(1.0), "{c}");
                }
                let ts = ch.pitch_maxima(-10.0, D + 30.0);
                let expected = (ch.cycles(D + 30.0) - ch.pitch_offset()).floor()
                    - (ch.cycles(-10.0) - ch.pitch_offset()).ceil()
                    + 1.0;
                assert_eq!(ts.len() as f64, expected);
                assert!(ts.windows(2).all(|w| w[1] > w[0]));
                for &t in &ts {
                    let m = ch.motion(t);
                    let w = ch.phase_rates(t).0;
                    assert!((m.angle[1] - AMP).abs() < 1e-12, "{t}: {}", m.angle[1]);
                    assert!(m.rate[1].abs() < 1e-9 * AMP * w, "{t}: {}", m.rate[1]);
                    assert!(m.accel[1] < 0.0);
                }
                // Between consecutive maxima lies exactly one cycle.
                for w in ts.windows(2) {
                    assert!((ch.cycles(w[1]) - ch.cycles(w[0]) - 1.0).abs() < 1e-9);
                }
                // The generic scan finds the same instants on a stretch of the sweep.
                let scanned =
                    super::super::scan_pitch_maxima(&ch, 1000.0, 1300.0, |t| ch.period(t) / 64.0);
                let exact = ch.pitch_maxima(1000.0, 1300.0);
                assert_eq!(scanned.len(), exact.len());
                for (s, x) in scanned.iter().zip(&exact) {
                    assert!((s - x).abs() < 1e-8, "{s} vs {x}");
                }
            }
        }
    }

    #[test]
    fn parse_and_validate() {
        assert_eq!("up".parse::<Direction>().unwrap(), Direction::Up);
        assert_eq!("down".parse::<Direction>().unwrap(), Direction::Down);
        assert_eq!("period".parse::<Sweep>().unwrap(), Sweep::Period);
        assert_eq!("frequency".parse::<Sweep>().unwrap(), Sweep::Frequency);
        assert_eq!(Direction::Down.to_string(), "down");
        assert_eq!(Sweep::Period.to_string(), "period");
        let e = "sideways".parse::<Direction>().unwrap_err();
        assert_eq!(e.field, "chirp");
        let e = Chirp::new([0.0; 3], (15.0, 3.0), D, Direction::Up, Sweep::Frequency);
        assert_eq!(
            e.unwrap_err().to_string(),
            "period-range: expected A:B with A < B, found 15:3"
        );
        let e = Chirp::new([0.0; 3], (3.0, 15.0), 0.0, Direction::Up, Sweep::Frequency);
        assert_eq!(e.unwrap_err().field, "duration");
    }
}
