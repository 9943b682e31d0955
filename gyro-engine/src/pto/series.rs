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
//! sees. The saturated and rated laws are smooth on each side of their limit — the
//! spring–damper below it; `τ = ±τ_max`, or `τ = ±P_max/ε̇`, beyond it — and a Taylor step
//! ends where the limit is reached or left ([`TorqueSeries::exit_within`], the root of
//! the limit function on the step's polynomial), so no step straddles the kink.

use crate::integrate::step::taylor_polynomial;
use crate::series::{Coefficients, MAX_ORDER, at_order_0, cauchy, reciprocal};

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
    /// The spring–damper below its limit, and beyond it the limit (`Limit`).
    Limited {
        /// k_PTO, N m/rad.
        stiffness: f64,
        /// The limit: a torque or a power.
        limit: Limit,
        /// Beyond the limit, the sign σ of the torque there (`τ = σ τ_max`, or
        /// `τ = σ P_max/|ε̇|`); below it, none.
        beyond: Option<f64>,
    },
}

/// The limit of a saturated or rated law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// `|τ| ≤ τ_max`, N m.
    Torque(f64),
    /// `|τ ε̇| ≤ P_max`, W.
    Power(f64),
}

/// How close to its limit (relative to it) a state counts as on it: the instants a step
/// ends on are roots to a few ulps, the limit function there a rounding error.
const ON_THE_LIMIT: f64 = 1e-9;

impl LawSeries {
    /// The series form of `pto`'s law in the mode it is in (every law has one).
    pub fn of(pto: &Pto) -> LawSeries {
        match pto.control {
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
            Control::Saturated {
                stiffness,
                max_torque,
            } => LawSeries::Limited {
                stiffness,
                limit: Limit::Torque(max_torque),
                beyond: None,
            },
            Control::Rated {
                stiffness,
                max_power,
            } => LawSeries::Limited {
                stiffness,
                limit: Limit::Power(max_power),
                beyond: None,
            },
        }
    }

    /// Whether a batch's lockstep lanes can run the law: the damper, engaged or not (the
    /// lanes build no other law's torque).
    pub fn runs_in_lanes(&self) -> bool {
        matches!(self, LawSeries::Damper | LawSeries::Disengaged)
    }

    /// Whether the law adds a torque beyond the damper's (`τ_x ≠ 0`).
    pub fn adds_torque(&self) -> bool {
        matches!(
            self,
            LawSeries::Spring { .. } | LawSeries::Coulomb { .. } | LawSeries::Limited { .. }
        )
    }
}

/// By how much the spring–damper `τ_sd = −c ε̇ − k ε` passes `limit` at `(ε, ε̇)`:
/// `|τ_sd| − τ_max` or `|τ_sd ε̇| − P_max` (negative below the limit), and the sign of τ_sd.
fn overshoot(stiffness: f64, limit: Limit, eps: f64, eps_dot: f64, c: f64) -> (f64, f64) {
    let tau = -c * eps_dot - stiffness * eps;
    let over = match limit {
        Limit::Torque(max) => tau.abs() - max,
        Limit::Power(max) => (tau * eps_dot).abs() - max,
    };
    (over, tau.signum())
}

/// The series of τ_x being built order by order along one Taylor step, with what the
/// Coulomb law's recurrence keeps: `t = tanh u` and `s = 1 − t²`, `u = ε̇/ω_C`.
#[derive(Clone, Debug)]
pub struct TorqueSeries {
    law: LawSeries,
    /// tanh u (Coulomb), or 1/ε̇ (a rated law beyond its limit).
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

    /// A limited law's stiffness and limit, and the side of the limit it is on, to set.
    fn limited(&mut self) -> Option<(f64, Limit, &mut Option<f64>)> {
        match &mut self.law {
            LawSeries::Limited {
                stiffness,
                limit,
                beyond,
            } => Some((*stiffness, *limit, beyond)),
            _ => None,
        }
    }

    /// For a limited law, the side of its limit the state `y` (c_PTO `c`) is on, set in
    /// the law; true when `y` is on the limit itself, where the side is the one the
    /// motion heads to ([`TorqueSeries::heads_beyond`] on the series below it decides).
    pub fn choose_side(&mut self, y: &[f64; 2], c: f64) -> bool {
        let Some((stiffness, limit, beyond)) = self.limited() else {
            return false;
        };
        let (over, sign) = overshoot(stiffness, limit, y[0], y[1], c);
        let scale = match limit {
            Limit::Torque(m) | Limit::Power(m) => m,
        };
        *beyond = (over > ON_THE_LIMIT * scale).then_some(sign);
        over.abs() <= ON_THE_LIMIT * scale
    }

    /// On the limit, with the series `s` (`[ε_k, ε̇_k]`) computed below it and c_PTO's
    /// `c`: whether the overshoot grows (`d/dt` of it at τ = 0 positive), so that the
    /// motion goes beyond; then the law is set beyond, with the torque's sign.
    pub fn heads_beyond(&mut self, s: &[[f64; 2]], c: &Coefficients) -> bool {
        let Some((stiffness, limit, beyond)) = self.limited() else {
            return false;
        };
        let [eps, rate] = [0, 1].map(|i| [s[0][i], s.get(1).map_or(0.0, |r| r[i])]);
        let tau = -c[0] * rate[0] - stiffness * eps[0];
        let tau_1 = -(c[0] * rate[1] + c[1] * rate[0]) - stiffness * eps[1];
        let growth = match limit {
            Limit::Torque(_) => tau.signum() * tau_1,
            Limit::Power(_) => (tau * rate[0]).signum() * (tau_1 * rate[0] + tau * rate[1]),
        };
        if growth > 0.0 {
            *beyond = Some(tau.signum());
        }
        growth > 0.0
    }

    /// For a limited law, the first instant in `(t, t + h]` where the step's polynomial
    /// `coeffs` (c_PTO's series `c`) reaches the limit from below it, or leaves it from
    /// beyond: the overshoot's sign change, bracketed on eight points of the step and
    /// found by Brent's method; `h()`, the step the integrator would take, is asked only
    /// for a limited law. Two crossings between neighbouring points are not seen (a step
    /// is a small part of a forcing period).
    pub fn exit_within(
        &self,
        t: f64,
        coeffs: &[[f64; 2]],
        c: &Coefficients,
        h: impl FnOnce() -> f64,
    ) -> Option<f64> {
        let LawSeries::Limited {
            stiffness,
            limit,
            beyond,
        } = self.law
        else {
            return None;
        };
        let side = if beyond.is_some() { -1.0 } else { 1.0 };
        let poly = |a: &[f64], tau: f64| a.iter().rev().fold(0.0, |acc, v| acc * tau + v);
        let g = |tau: f64| {
            let y = taylor_polynomial(coeffs, tau).0;
            side * overshoot(stiffness, limit, y[0], y[1], poly(&c[..coeffs.len()], tau)).0
        };
        let h = h();
        // Inside the side the step starts on, whatever rounding says at τ = 0.
        let (mut a, mut ga) = (0.0, -f64::MIN_POSITIVE);
        for j in 1..=8 {
            let b = h * j as f64 / 8.0;
            let gb = g(b);
            if gb > 0.0 {
                let root = crate::analysis::extremes::brent(g, a, b, ga, gb);
                return (root > 0.0).then_some(t + root);
            }
            (a, ga) = (b, gb);
        }
        None
    }

    /// Order k of τ_x from ε, ε̇ and c_PTO at orders 0…k (and this builder's orders below
    /// k). The tanh recurrence is `k t_k = Σ_{j=1..k} j u_j s_{k−j}`, `s_k = −(t²)_k`
    /// (from `t′ = s u′`, Jorba & Zou 2005, §2). Beyond a limit, τ_x undoes the damper's
    /// part, `τ_x = τ + c ε̇`.
    pub fn order(
        &mut self,
        eps: &Coefficients,
        eps_dot: &Coefficients,
        c: &Coefficients,
        k: usize,
    ) -> f64 {
        match self.law {
            LawSeries::Spring { stiffness }
            | LawSeries::Limited {
                stiffness,
                beyond: None,
                ..
            } => -stiffness * eps[k],
            LawSeries::Limited {
                limit,
                beyond: Some(sign),
                ..
            } => {
                let tau = match limit {
                    Limit::Torque(max) => at_order_0(k, sign * max),
                    Limit::Power(max) => {
                        // τ = σ P_max/|ε̇| = σ P_max sgn(ε̇₀)/ε̇: ε̇ keeps its sign beyond
                        // the limit (|τ_sd ε̇| > P_max > 0 there).
                        self.tanh[k] = reciprocal(eps_dot, &self.tanh, k);
                        sign * max * eps_dot[0].signum() * self.tanh[k]
                    }
                };
                tau + cauchy(c, eps_dot, k)
            }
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
        let s: Vec<f64> = (0..=20).map(|k| b.order(&eps, &rate, &eps, k)).collect();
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
        assert_eq!(spring.order(&e, &rate, &e, 4), -12.0);
    }

    #[test]
    fn which_laws_have_series() {
        let pto = |control| Pto::new(crate::pto::PtoLaw::Constant(1.0), control);
        assert_eq!(
            LawSeries::of(&pto(Control::Latching {
                hold: 1.0,
                latched: true
            })),
            LawSeries::Held
        );
        assert!(
            LawSeries::of(&pto(Control::Saturated {
                stiffness: 0.0,
                max_torque: 1.0,
            }))
            .adds_torque()
        );
    }
}
