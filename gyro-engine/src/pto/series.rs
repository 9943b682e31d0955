//! What a PTO law adds to a Taylor step (docs/pto.md §1): the series of its torque
//! beyond the damper's.
//!
//! The generated series programs take the damper's c_PTO as an input, as the generated
//! equations do. Any other smooth law `τ = −c ε̇ + τ_x(ε, ε̇)` keeps its damper part in
//! that input and adds `τ_x/M` to ε̈ order by order (M, the generalized mass about the
//! gimbal axis, is a constant of a one-coordinate structure): order k of ε̈ needs order
//! k of τ_x, which needs ε and ε̇ to order k only, so the loop of the series closes as
//! for the damper. The switching laws are smooth within each mode (latching: free or
//! held; declutching: engaged or free), which is all a step of [`crate::simulate::run_switched`]
//! sees. The saturated and rated laws switch between a spring–damper and a limit
//! inside a mode, at instants no step locates: they have no series.

use crate::integrate::NoSeries;
use crate::series::{Coefficients, MAX_ORDER, cauchy};

use super::{Control, Pto};

/// A PTO law as the Taylor method sees it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LawSeries {
    /// The damper `−c_PTO ε̇` alone (also latching's free mode, declutching's engaged one
    /// and each window of MPPT): c_PTO's series into the program, nothing added.
    #[default]
    Damper,
    /// No torque at all: declutched (c_PTO's series is zero).
    Disengaged,
    /// Latched: the brake holds ε, ε̈ ≡ 0 whatever the forcing.
    Held,
    /// The damper plus a spring, `τ_x = −k ε`.
    Spring {
        /// k_PTO, N m/rad.
        stiffness: f64,
    },
    /// The damper plus smoothed Coulomb friction, `τ_x = −τ_C tanh(ε̇/ω_C)`.
    Coulomb {
        /// τ_C, N m.
        torque: f64,
        /// ω_C, rad/s.
        rate_scale: f64,
    },
}

impl LawSeries {
    /// The series form of `pto`'s law in the mode it is in, or why it has none.
    pub fn of(pto: &Pto) -> Result<LawSeries, NoSeries> {
        Ok(match pto.control {
            Control::Damper
            | Control::Mppt { .. }
            | Control::Latching { latched: false, .. }
            | Control::Declutching {
                declutched: false, ..
            } => LawSeries::Damper,
            Control::Latching { latched: true, .. } => LawSeries::Held,
            Control::Declutching {
                declutched: true, ..
            } => LawSeries::Disengaged,
            Control::SpringDamper { stiffness } => LawSeries::Spring { stiffness },
            Control::Coulomb { torque, rate_scale } => LawSeries::Coulomb { torque, rate_scale },
            Control::Saturated { .. } | Control::Rated { .. } => {
                return Err(NoSeries(
                    "the saturated and rated PTO laws have no Taylor series (they switch \
                     where the torque or power reaches its limit, which a Taylor step does \
                     not locate): use DOP853 or RK4",
                ));
            }
        })
    }

    /// Whether the law adds a torque beyond the damper's (`τ_x ≠ 0`).
    pub fn adds_torque(&self) -> bool {
        matches!(self, LawSeries::Spring { .. } | LawSeries::Coulomb { .. })
    }
}

/// Whether the Taylor method can run `pto`'s law.
pub fn has_series(pto: &Pto) -> bool {
    LawSeries::of(pto).is_ok()
}

/// The series of τ_x being built order by order along one Taylor step, with what the
/// Coulomb law's recurrence keeps: `t = tanh u` and `s = 1 − t²`, `u = ε̇/ω_C`.
#[derive(Clone, Debug)]
pub struct TorqueSeries {
    law: LawSeries,
    tanh: Coefficients,
    sech2: Coefficients,
}

impl TorqueSeries {
    /// The builder for `law`.
    pub fn new(law: LawSeries) -> Self {
        TorqueSeries {
            law,
            tanh: [0.0; MAX_ORDER + 1],
            sech2: [0.0; MAX_ORDER + 1],
        }
    }

    /// The law whose torque the builder builds.
    pub fn law(&self) -> LawSeries {
        self.law
    }

    /// Builds `law`'s torque from the next step on.
    pub fn set_law(&mut self, law: LawSeries) {
        self.law = law;
    }

    /// Order k of τ_x from ε and ε̇ at orders 0…k (and this builder's orders below k).
    /// The tanh recurrence is `k t_k = Σ_{j=1..k} j u_j s_{k−j}`, `s_k = −(t²)_k`
    /// (from `t′ = s u′`, Jorba & Zou 2005, §2).
    pub fn order(&mut self, eps: &Coefficients, eps_dot: &Coefficients, k: usize) -> f64 {
        match self.law {
            LawSeries::Spring { stiffness } => -stiffness * eps[k],
            LawSeries::Coulomb { torque, rate_scale } => {
                let t = if k == 0 {
                    (eps_dot[0] / rate_scale).tanh()
                } else {
                    let sum: f64 = (1..=k)
                        .map(|j| j as f64 * eps_dot[j] * self.sech2[k - j])
                        .sum();
                    sum / (k as f64 * rate_scale)
                };
                self.tanh[k] = t;
                let t2 = cauchy(&self.tanh, &self.tanh, k);
                self.sech2[k] = if k == 0 { 1.0 - t2 } else { -t2 };
                -torque * t
            }
            LawSeries::Damper | LawSeries::Disengaged | LawSeries::Held => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// τ_x's series against its closed form along a known ε̇(τ): for Coulomb,
    /// `−τ_C tanh(a + bτ)/ω_C` summed at τ = 0.05 and against central differences.
    #[test]
    fn coulomb_series_sums_to_the_law() {
        let (tc, w) = (50.0, 0.2);
        let mut rate = [0.0; MAX_ORDER + 1];
        (rate[0], rate[1], rate[2]) = (0.03, -0.4, 0.7);
        let eps = [0.0; MAX_ORDER + 1];
        let law = |tau: f64| -tc * ((rate[0] + tau * (rate[1] + tau * rate[2])) / w).tanh();
        let mut b = TorqueSeries::new(LawSeries::Coulomb {
            torque: tc,
            rate_scale: w,
        });
        let s: Vec<f64> = (0..=20).map(|k| b.order(&eps, &rate, k)).collect();
        assert_eq!(s[0], law(0.0));
        let h = 1e-4;
        let d1 = (law(h) - law(-h)) / (2.0 * h);
        assert!((s[1] - d1).abs() < 1e-5 * d1.abs(), "{} vs {d1}", s[1]);
        let tau = 0.05;
        let sum = s.iter().rev().fold(0.0, |acc, c| acc * tau + c);
        assert!((sum - law(tau)).abs() < 1e-12 * tc, "{sum} vs {}", law(tau));
        // The spring is −k ε order by order.
        let mut spring = TorqueSeries::new(LawSeries::Spring { stiffness: 3.0 });
        let e = std::array::from_fn(|k| k as f64);
        assert_eq!(spring.order(&e, &rate, 4), -12.0);
    }

    #[test]
    fn which_laws_have_series() {
        let pto = |control| Pto::new(crate::pto::PtoLaw::Constant(1.0), control);
        assert_eq!(
            LawSeries::of(&pto(Control::Latching {
                hold: 1.0,
                latched: true
            })),
            Ok(LawSeries::Held)
        );
        let e = LawSeries::of(&pto(Control::Saturated {
            stiffness: 0.0,
            max_torque: 1.0,
        }))
        .unwrap_err();
        assert!(e.0.contains("saturated"), "{}", e.0);
    }
}
