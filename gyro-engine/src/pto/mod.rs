//! The power take-off (PTO): its damping law c_PTO(t) on the precession axis and the power it
//! absorbs, `P = c_PTO ε̇²` (docs/analyses.md §7); the torque laws beyond the damper
//! (spring–damper, saturated, rated, Coulomb: [`law`], docs/pto.md) and the metrics of a
//! run's PTO ([`metrics`]). The damper's torque is `−c_PTO ε̇`; friction c_f belongs to the
//! model, not here.

pub mod law;
pub mod metrics;
pub mod series;

pub use law::{Control, DEFAULT_COULOMB_RATE, Pto};
pub use metrics::{PtoMeter, PtoMetrics};

/// The PTO damping c_PTO (N m s/rad) as a function of time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PtoLaw {
    /// c_PTO constant (CLI `--c-pto C`).
    Constant(f64),
    /// c_PTO linear from `c0` at t = 0 to `c1` at t = `duration` (s), held at `c0` before and
    /// at `c1` after (CLI `--c-pto-ramp C0:C1`, over the run).
    Ramp {
        /// c_PTO at t ≤ 0, N m s/rad.
        c0: f64,
        /// c_PTO at t ≥ duration, N m s/rad.
        c1: f64,
        /// Ramp length, s.
        duration: f64,
    },
}

impl PtoLaw {
    /// c_PTO(t), N m s/rad.
    pub fn c_pto(&self, t: f64) -> f64 {
        match *self {
            Self::Constant(c) => c,
            Self::Ramp { c0, c1, duration } => {
                if t <= 0.0 {
                    c0
                } else if t >= duration {
                    c1
                } else {
                    c0 + (c1 - c0) * (t / duration)
                }
            }
        }
    }

    /// The absorbed power at time `t` for precession rate `eps_dot`: `c_PTO(t) ε̇²`, W.
    pub fn power(&self, t: f64, eps_dot: f64) -> f64 {
        power(self.c_pto(t), eps_dot)
    }
}

/// The absorbed power `P = c ε̇²` (W, ≥ 0 for c ≥ 0) for damping `c` (N m s/rad) and
/// precession rate `eps_dot` (rad/s).
pub fn power(c: f64, eps_dot: f64) -> f64 {
    c * eps_dot * eps_dot
}

#[cfg(test)]
pub(crate) mod law_tests;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_is_constant() {
        let law = PtoLaw::Constant(5.0e4);
        for t in [-1.0, 0.0, 3.0, 1e9] {
            assert_eq!(law.c_pto(t), 5.0e4);
        }
    }

    #[test]
    fn ramp_endpoints_midpoint_and_clamping() {
        let law = PtoLaw::Ramp {
            c0: 1.0e4,
            c1: 9.0e4,
            duration: 140.0,
        };
        assert_eq!(law.c_pto(0.0), 1.0e4);
        assert_eq!(law.c_pto(140.0), 9.0e4);
        assert_eq!(law.c_pto(70.0), 5.0e4);
        assert!((law.c_pto(35.0) - 3.0e4).abs() < 1e-9);
        assert_eq!(law.c_pto(-5.0), 1.0e4);
        assert_eq!(law.c_pto(1e6), 9.0e4);
        // Downward ramps and a zero-length ramp (a step at t = 0) also behave.
        let down = PtoLaw::Ramp {
            c0: 2.0,
            c1: 0.0,
            duration: 4.0,
        };
        assert_eq!(down.c_pto(1.0), 1.5);
        let step = PtoLaw::Ramp {
            c0: 2.0,
            c1: 7.0,
            duration: 0.0,
        };
        assert_eq!(
            (step.c_pto(-1.0), step.c_pto(0.0), step.c_pto(1e-12)),
            (2.0, 2.0, 7.0)
        );
    }

    #[test]
    fn power_is_c_eps_dot_squared() {
        assert_eq!(power(2000.0, -0.5), 500.0);
        assert_eq!(power(2000.0, 0.5), 500.0);
        let law = PtoLaw::Ramp {
            c0: 0.0,
            c1: 100.0,
            duration: 10.0,
        };
        assert_eq!(law.power(5.0, 2.0), 200.0);
    }
}
