//! Regular (harmonic) platform motion: each axis `A cos(ω_r t)`.

use std::f64::consts::TAU;

use super::{Excitation, ExcitationError, PITCH, finite_amplitudes, positive};
use crate::model::PlatformMotion;

/// Harmonic platform motion with one period T for all three axes:
///
/// ```text
/// Φ_i(t) = A_i cos(ω_r t),   Φ̇_i = −A_i ω_r sin(ω_r t),   Φ̈_i = −A_i ω_r² cos(ω_r t),
/// ω_r = 2π / T,
/// ```
///
/// with amplitudes `[δ_a, θ_a, ψ_a]` (rad). The paper's case is pitch only, θ_a = 8°,
/// T = 2π s (ω_r = 1 rad/s).
#[derive(Clone, Debug, PartialEq)]
pub struct Harmonic {
    amplitude: [f64; 3],
    period: f64,
    omega: f64,
}

impl Harmonic {
    /// Amplitudes `[δ_a, θ_a, ψ_a]` in rad (any sign; 0 switches an axis off) and the period
    /// T > 0 in s.
    pub fn new(amplitude: [f64; 3], period: f64) -> Result<Self, ExcitationError> {
        let amplitude = finite_amplitudes(amplitude)?;
        let period = positive("period", period)?;
        let omega = TAU / period;
        Ok(Self {
            amplitude,
            period,
            omega,
        })
    }

    /// As [`Harmonic::new`] with the amplitudes in degrees (the CLI's `--roll-deg`,
    /// `--pitch-deg`, `--yaw-deg`).
    pub fn from_degrees(amplitude_deg: [f64; 3], period: f64) -> Result<Self, ExcitationError> {
        Self::new(amplitude_deg.map(f64::to_radians), period)
    }

    /// Amplitudes `[δ_a, θ_a, ψ_a]`, rad.
    pub fn amplitude(&self) -> [f64; 3] {
        self.amplitude
    }

    /// The period T, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The circular frequency ω_r = 2π/T, rad/s.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The time of the n-th maximum of the pitch θ(t): `t = nT` for θ_a ≥ 0, `(n + ½)T` for
    /// θ_a < 0 (where the cosine is at its minimum). With θ_a = 0 it is the forcing phase's
    /// zero, `nT`.
    pub fn pitch_maximum(&self, n: i64) -> f64 {
        (n as f64 + self.pitch_offset()) * self.period
    }

    /// ½ when the pitch maxima sit at cos = −1 (θ_a < 0), else 0.
    fn pitch_offset(&self) -> f64 {
        super::pitch_maximum_offset(self.amplitude[PITCH])
    }
}

impl Excitation for Harmonic {
    fn motion(&self, t: f64) -> PlatformMotion {
        super::cosine_motion(&self.amplitude, (self.omega * t).sin_cos(), self.omega, 0.0)
    }

    fn forcing_period(&self, _t: f64) -> f64 {
        self.period
    }

    /// `t = nT` (θ_a ≥ 0) or `(n + ½)T` (θ_a < 0) for every n with t in `[t0, t1]`.
    fn pitch_maxima(&self, t0: f64, t1: f64) -> Vec<f64> {
        super::closed_form_pitch_maxima(
            t0,
            t1,
            |t| t / self.period,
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
    use super::super::testing::assert_rates_match_differences;
    use super::*;

    /// Relative to the axis' own scale (A ω for rates, A ω² for accelerations), the exact
    /// derivatives equal central differences of the angle and the rate.
    #[test]
    fn rates_and_accelerations_match_central_differences() {
        let h = Harmonic::new([0.05, -0.14, 0.02], 5.7).unwrap();
        let w = h.omega();
        let dt = 1e-5 * h.period();
        for k in 0..400 {
            let t = -20.0 + 0.37 * k as f64;
            assert_rates_match_differences(&h, h.amplitude(), t, dt, w);
        }
    }

    #[test]
    fn closed_form_values() {
        let h = Harmonic::from_degrees([0.0, 8.0, 0.0], TAU).unwrap();
        assert!((h.omega() - 1.0).abs() < 1e-15);
        let m = h.motion(0.0);
        assert_eq!(m.angle, [0.0, 8f64.to_radians(), 0.0]);
        assert_eq!(m.rate, [0.0; 3]);
        let m = h.motion(TAU / 4.0);
        assert!((m.rate[1] + 8f64.to_radians()).abs() < 1e-15);
        assert!(m.angle[1].abs() < 1e-15);
        assert_eq!(h.forcing_period(123.0), TAU);
    }

    #[test]
    fn pitch_maxima_are_maxima() {
        for amp in [0.14, -0.14] {
            let h = Harmonic::new([0.0, amp, 0.0], 6.0).unwrap();
            let ts = h.pitch_maxima(1.0, 61.0);
            assert_eq!(ts.len(), 10, "amp {amp}: {ts:?}");
            for &t in &ts {
                let m = h.motion(t);
                assert!(
                    (m.angle[1] - amp.abs()).abs() < 1e-14,
                    "{t}: {}",
                    m.angle[1]
                );
                assert!(m.rate[1].abs() < 1e-12 * amp.abs() * h.omega());
                assert!(m.accel[1] < 0.0);
            }
            assert!(ts.windows(2).all(|w| (w[1] - w[0] - 6.0).abs() < 1e-12));
        }
        let h = Harmonic::new([0.0, 0.1, 0.0], 2.0).unwrap();
        assert_eq!(h.pitch_maxima(0.0, 4.0), vec![0.0, 2.0, 4.0]);
        assert_eq!(h.pitch_maxima(-4.5, -1.0), vec![-4.0, -2.0]);
        assert!(h.pitch_maxima(4.5, 4.0).is_empty());
        assert_eq!(h.pitch_maximum(3), 6.0);
    }

    /// A span from one maximum to another holds both: `n·T / T` can round below n, which
    /// used to drop the first or the last (`regime --period 4.347826086956522` lost one
    /// and could no longer call its chaotic window chaotic).
    #[test]
    fn a_span_between_two_maxima_holds_both() {
        for period in [4.347826086956522, 3.0303030303030303, 5.0, 0.7, 13.1] {
            for amp in [0.1, -0.1] {
                let h = Harmonic::new([0.0, amp, 0.0], period).unwrap();
                for (a, b) in [(100, 148), (0, 48), (7, 8), (1000, 1049)] {
                    let ts = h.pitch_maxima(h.pitch_maximum(a), h.pitch_maximum(b));
                    assert_eq!(
                        ts.len() as i64,
                        b - a + 1,
                        "T = {period}, θ_a = {amp}, [{a}, {b}]"
                    );
                }
            }
        }
    }

    #[test]
    fn zero_axes_stay_zero() {
        let h = Harmonic::new([0.0, 0.1, 0.0], 3.0).unwrap();
        let m = h.motion(0.77);
        for i in [0, 2] {
            assert_eq!((m.angle[i], m.rate[i], m.accel[i]), (0.0, 0.0, 0.0));
        }
    }
}
