//! The excitations' own Taylor series at a time point, for the Taylor integrator
//! ([`Excitation::series`](super::Excitation::series)).
//!
//! Every shipped excitation is a cosine of a phase or a sum of them, so the angle's
//! series to order p + 2 gives the rate's and acceleration's
//! ([`MotionSeries::set_axis`]):
//!
//! - harmonic and chirp: `Φ_i = A_i cos φ(t)`, with φ linear (harmonic), quadratic
//!   (frequency sweep: `φ(t+τ) = φ + φ̇ τ + ½ φ̈ τ²`) or logarithmic (period sweep:
//!   `φ̇(t+τ) = 2π/(P + κτ) = (2π/P) Σ (−κτ/P)^n`); `cos φ` by the sin/cos recurrence;
//! - irregular: `θ = Σ a_i cos(ω_i t + φ_i)`, each term in closed form,
//!   `cos(α + ωτ) = Σ (ω^k/k!) cos(α + kπ/2) τ^k`.
//!
//! The chirp's phase is piecewise (a harmonic continuation outside `[0, D]`), so its
//! series hold up to the next end point, which they return.

use super::chirp::Sweep;
use super::{Chirp, Harmonic, Irregular, PITCH};
use crate::series::{MAX_ORDER, MotionSeries, cos_sin_of};
use std::f64::consts::TAU;

/// Orders of the angle's series: two more than the motion's (rate, acceleration).
const ANGLE_ORDERS: usize = MAX_ORDER + 3;

/// `A_i cos φ` on every axis, from φ's series `phase` (orders 0…order+2, none above
/// `degree`).
fn cosine_series(
    amplitude: &[f64; 3],
    phase: &[f64],
    degree: usize,
    order: usize,
    out: &mut MotionSeries,
) {
    let (mut cos, mut sin) = ([0.0; ANGLE_ORDERS], [0.0; ANGLE_ORDERS]);
    cos_sin_of(phase, degree, order + 2, &mut cos, &mut sin);
    for (axis, &a) in amplitude.iter().enumerate() {
        if a == 0.0 {
            // A still axis (roll and yaw of a pitch chirp): its series are zeros.
            for series in [&mut out.angle, &mut out.rate, &mut out.accel] {
                series[axis][..=order].fill(0.0);
            }
            continue;
        }
        let angle: [f64; ANGLE_ORDERS] = std::array::from_fn(|k| a * cos[k]);
        out.set_axis(axis, &angle, order);
    }
}

impl Harmonic {
    /// The motion's series at `t` to `order`; analytic everywhere.
    pub(crate) fn motion_series(&self, t: f64, order: usize, out: &mut MotionSeries) -> f64 {
        let mut phase = [0.0; ANGLE_ORDERS];
        phase[0] = self.omega() * t;
        phase[1] = self.omega();
        cosine_series(&self.amplitude(), &phase, 1, order, out);
        f64::INFINITY
    }
}

impl Chirp {
    /// The motion's series at `t` to `order`, and the time up to which it holds (the
    /// next end of the sweep, or ∞).
    pub(crate) fn motion_series(&self, t: f64, order: usize, out: &mut MotionSeries) -> f64 {
        let mut phase = [0.0; ANGLE_ORDERS];
        phase[0] = self.phase(t);
        let d = self.duration();
        let mut degree = 1;
        let horizon = if t < 0.0 {
            phase[1] = TAU / self.start_period();
            0.0
        } else if t >= d {
            phase[1] = TAU / self.end_period();
            f64::INFINITY
        } else {
            let (p0, p1) = (self.start_period(), self.end_period());
            match self.sweep() {
                Sweep::Frequency => {
                    let k = (1.0 / p1 - 1.0 / p0) / d;
                    phase[1] = TAU * (1.0 / p0 + k * t);
                    phase[2] = 0.5 * TAU * k;
                    degree = 2;
                }
                Sweep::Period => {
                    let kappa = (p1 - p0) / d;
                    let p = p0 + kappa * t;
                    // φ̇(t+τ) = (2π/P) Σ_n (−κ/P)^n τ^n; φ_{n+1} = φ̇_n/(n+1).
                    let mut term = TAU / p;
                    for n in 0..order + 2 {
                        phase[n + 1] = term / (n as f64 + 1.0);
                        term *= -kappa / p;
                    }
                    degree = order + 2;
                }
            }
            d
        };
        cosine_series(&self.amplitude(), &phase, degree, order, out);
        horizon
    }
}

impl Irregular {
    /// The pitch's series at `t` to `order`, summed over the components; analytic
    /// everywhere.
    pub(crate) fn motion_series(&self, t: f64, order: usize, out: &mut MotionSeries) -> f64 {
        let mut angle = [0.0; ANGLE_ORDERS];
        for (omega, amp, phase) in self.components() {
            let (s, c) = omega.mul_add(t, phase).sin_cos();
            // cos(α + kπ/2) cycles through c, −s, −c, s.
            let mut scale = amp;
            for (k, a) in angle.iter_mut().enumerate().take(order + 3) {
                let trig = [c, -s, -c, s][k % 4];
                *a += scale * trig;
                scale *= omega / (k as f64 + 1.0);
            }
        }
        *out = MotionSeries::default();
        out.set_axis(PITCH, &angle, order);
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Direction, Excitation, Jonswap};
    use super::*;

    /// The series of every excitation, summed at τ, against `motion(t + τ)`: to 1e-12
    /// at small τ (order 20), for harmonic, both chirp sweeps inside the sweep and
    /// after it, and an irregular sea.
    #[test]
    fn series_sum_to_the_motion() {
        let chirp = |sweep| {
            Chirp::new([0.02, 0.14, 0.0], (3.0, 15.0), 300.0, Direction::Up, sweep).unwrap()
        };
        let sea = Irregular::jonswap(Jonswap {
            hs: 0.1,
            ..Jonswap::default()
        })
        .unwrap();
        let cases: Vec<(Box<dyn Excitation>, Vec<f64>)> = vec![
            (
                Box::new(Harmonic::new([0.1, 0.14, -0.05], 7.0).unwrap()),
                vec![0.0, 13.7, 2.0e4],
            ),
            (
                Box::new(chirp(Sweep::Frequency)),
                vec![0.0, 123.4, 299.0, 300.0, 400.0],
            ),
            (Box::new(chirp(Sweep::Period)), vec![0.0, 77.7, 250.0]),
            (Box::new(sea), vec![0.0, 55.5]),
        ];
        let order = 20;
        for (exc, times) in &cases {
            for &t in times {
                let mut s = MotionSeries::default();
                let horizon = exc.series(t, order, &mut s).expect("has series");
                assert!(horizon > t);
                for tau in [0.0, 0.05, 0.2] {
                    let m = exc.motion(t + tau);
                    let sum = |c: &[f64]| c[..=order].iter().rev().fold(0.0, |a, c| a * tau + c);
                    for axis in 0..3 {
                        for (what, got, want) in [
                            ("angle", sum(&s.angle[axis]), m.angle[axis]),
                            ("rate", sum(&s.rate[axis]), m.rate[axis]),
                            ("accel", sum(&s.accel[axis]), m.accel[axis]),
                        ] {
                            assert!(
                                (got - want).abs() <= 1e-12,
                                "t={t} τ={tau} axis {axis} {what}: series {got}, motion {want}"
                            );
                        }
                    }
                }
            }
        }
    }
}
