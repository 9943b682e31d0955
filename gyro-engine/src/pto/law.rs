//! The PTO torque laws beyond the linear damper (docs/pto.md §1): the torque
//! `τ_PTO(t, ε, ε̇)` on the precession axis and the power `P = −τ_PTO ε̇` it absorbs
//! (negative while a reactive PTO drives the gyro).
//!
//! The generated equations take the PTO as a damping c_PTO: their precession equation is
//! `M ε̈ = F(ε, ε̇, Φ, …) − (c_f + c_PTO) ε̇`, affine in c_PTO. A law of torque τ enters them
//! through the equivalent damping `c_eq = −τ / ε̇`, which is exact (to rounding, whatever
//! the size of ε̇) wherever ε̇ ≠ 0; at ε̇ = 0 exactly [`eps_ddot_with_torque`] uses the
//! equation's affinity instead (see there). No equation is regenerated for a law.

use crate::model::{EquationOfMotion, PlatformMotion};

use super::PtoLaw;

/// What the PTO does besides the damping schedule c_PTO(t) of its [`PtoLaw`]: the law of
/// its torque (CLI `--pto-law`, spec `law`). Every law keeps the damper's `−c_PTO(t) ε̇`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Control {
    /// The linear damper, `τ = −c ε̇` (today's PTO; `P = c ε̇² ≥ 0`).
    #[default]
    Damper,
    /// Spring–damper (reactive) control, `τ = −c ε̇ − k ε`; `k` (N m/rad) may be negative.
    /// The spring part exchanges power both ways, `P = c ε̇² + k ε ε̇`.
    SpringDamper {
        /// k_PTO, N m/rad.
        stiffness: f64,
    },
    /// The spring–damper's torque clipped to `|τ| ≤ τ_max`.
    Saturated {
        /// k_PTO, N m/rad (0 for a saturated damper).
        stiffness: f64,
        /// τ_max, N m (> 0).
        max_torque: f64,
    },
    /// The spring–damper's torque scaled down wherever `|τ ε̇|` would pass the rating:
    /// `τ = τ_sd · min(1, P_max / |τ_sd ε̇|)`, so `|P| ≤ P_max`.
    Rated {
        /// k_PTO, N m/rad.
        stiffness: f64,
        /// P_max, W (> 0).
        max_power: f64,
    },
    /// Coulomb friction on top of the damper, `τ = −c ε̇ − τ_C tanh(ε̇ / ω_C)`: a
    /// hydraulic-like constant torque opposing the motion, absorbed like the damper's.
    /// The sign function is smoothed over the rate scale ω_C so that an adaptive
    /// integrator sees a continuous right-hand side (locating stick–slip switches as
    /// events is the latching work, not done); |τ_C tanh| is within 1 % of τ_C for
    /// |ε̇| > 2.65 ω_C.
    Coulomb {
        /// τ_C, N m (> 0).
        torque: f64,
        /// ω_C, rad/s (> 0).
        rate_scale: f64,
    },
    /// Latching: the damper, and at every stop of the precession (ε̇ crossing zero) a brake
    /// holds ε for `hold` seconds (ε̇ = 0, ε̈ = 0, the generator's torque and power zero:
    /// the brake's reaction torque does no work). The stops are events located on the
    /// dense output ([`crate::simulate::run_switched`]); `latched` is the mode the run is
    /// in (false at the start of a run).
    Latching {
        /// T_L, the hold time, s (> 0).
        hold: f64,
        /// Whether the brake holds now.
        latched: bool,
    },
    /// Declutching: the damper, disengaged for `duration` seconds after every stop of the
    /// precession (ε̇ crossing zero): τ = 0 and P = 0 while declutched, the gyro free.
    /// `declutched` is the mode the run is in (false at the start of a run).
    Declutching {
        /// T_D, the time the PTO stays disengaged, s (> 0).
        duration: f64,
        /// Whether the PTO is disengaged now.
        declutched: bool,
    },
    /// Perturb-and-observe maximum power point tracking: the damper, its c_PTO held over
    /// windows of `window` seconds and moved by `step` after each, in the direction that
    /// raised the window's mean power (reversed when it fell). The run's c_PTO starts at
    /// the damping schedule's value at the start ([`crate::simulate::run_switched`]).
    Mppt {
        /// T_w, the window, s (> 0).
        window: f64,
        /// Δc, the first step of c_PTO, N m s/rad (> 0).
        step: f64,
        /// F, the factor of the step at each reversal of direction (0 < F ≤ 1; 1 keeps
        /// the step fixed, F < 1 shrinks it geometrically onto the maximum).
        shrink: f64,
    },
}

/// The smoothing rate ω_C of the Coulomb law when none is given, rad/s: a thousandth of
/// the paper's precession rates (about 1 rad/s).
pub const DEFAULT_COULOMB_RATE: f64 = 1e-3;

impl Control {
    /// The law a spec's joint names (`[joint.pto]`, legacy `[pto]`): the damper when it
    /// names none. A validated spec has each parameter its law needs.
    pub fn from_spec(control: Option<&model_spec::PtoControl>) -> Control {
        use model_spec::PtoLawKind as K;
        let Some(c) = control else {
            return Control::Damper;
        };
        let stiffness = c.stiffness.unwrap_or(0.0);
        match c.law {
            K::Damper => Control::Damper,
            K::SpringDamper => Control::SpringDamper { stiffness },
            K::Saturated => Control::Saturated {
                stiffness,
                max_torque: c.max_torque.unwrap_or(f64::INFINITY),
            },
            K::Rated => Control::Rated {
                stiffness,
                max_power: c.max_power.unwrap_or(f64::INFINITY),
            },
            K::Coulomb => Control::Coulomb {
                torque: c.coulomb_torque.unwrap_or(0.0),
                rate_scale: c.coulomb_rate.unwrap_or(DEFAULT_COULOMB_RATE),
            },
            K::Latching => Control::Latching {
                hold: c.latch_hold.unwrap_or(f64::INFINITY),
                latched: false,
            },
            K::Declutching => Control::Declutching {
                duration: c.declutch_time.unwrap_or(f64::INFINITY),
                declutched: false,
            },
            K::Mppt => Control::Mppt {
                window: c.mppt_window.unwrap_or(f64::INFINITY),
                step: c.mppt_step.unwrap_or(0.0),
                shrink: c.mppt_shrink.unwrap_or(1.0),
            },
        }
    }

    /// The law's name, as `--pto-law` and the spec's `law` spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Control::Damper => "damper",
            Control::SpringDamper { .. } => "spring-damper",
            Control::Saturated { .. } => "saturated",
            Control::Rated { .. } => "rated",
            Control::Coulomb { .. } => "coulomb",
            Control::Latching { .. } => "latching",
            Control::Declutching { .. } => "declutching",
            Control::Mppt { .. } => "mppt",
        }
    }

    /// Whether the law switches between modes at events (latching, declutching): such a
    /// run goes through [`crate::simulate::run_switched`].
    pub fn is_switching(&self) -> bool {
        matches!(self, Control::Latching { .. } | Control::Declutching { .. })
    }

    /// k_PTO, N m/rad (0 for the laws without a spring).
    pub fn stiffness(&self) -> f64 {
        match *self {
            Control::SpringDamper { stiffness }
            | Control::Saturated { stiffness, .. }
            | Control::Rated { stiffness, .. } => stiffness,
            Control::Damper
            | Control::Coulomb { .. }
            | Control::Latching { .. }
            | Control::Declutching { .. }
            | Control::Mppt { .. } => 0.0,
        }
    }

    /// The same law with another k_PTO (laws without a spring become a spring–damper
    /// when `k ≠ 0`; the optimiser's variable).
    pub fn with_stiffness(self, k: f64) -> Control {
        match self {
            Control::Saturated { max_torque, .. } => Control::Saturated {
                stiffness: k,
                max_torque,
            },
            Control::Rated { max_power, .. } => Control::Rated {
                stiffness: k,
                max_power,
            },
            Control::Damper | Control::SpringDamper { .. } if k == 0.0 => Control::Damper,
            Control::Damper | Control::SpringDamper { .. } => {
                Control::SpringDamper { stiffness: k }
            }
            c @ (Control::Coulomb { .. }
            | Control::Latching { .. }
            | Control::Declutching { .. }
            | Control::Mppt { .. }) => c,
        }
    }
}

/// A PTO: its damping schedule c_PTO(t) and its torque law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pto {
    /// c_PTO(t), N m s/rad.
    pub damping: PtoLaw,
    /// The torque law.
    pub control: Control,
}

impl From<PtoLaw> for Pto {
    fn from(damping: PtoLaw) -> Self {
        Pto {
            damping,
            control: Control::Damper,
        }
    }
}

impl Pto {
    /// A PTO with damping `damping` and law `control`.
    pub fn new(damping: PtoLaw, control: Control) -> Self {
        Pto { damping, control }
    }

    /// c_PTO(t), N m s/rad: the damper part of the law.
    #[inline]
    pub fn c_pto(&self, t: f64) -> f64 {
        self.damping.c_pto(t)
    }

    /// Whether the law is the linear damper alone (the torque is `−c_PTO ε̇`).
    #[inline]
    pub fn is_damper(&self) -> bool {
        self.control == Control::Damper
    }

    /// The PTO torque τ_PTO on the precession axis at `(t, ε, ε̇)`, N m.
    #[inline]
    pub fn torque(&self, t: f64, eps: f64, eps_dot: f64) -> f64 {
        let c = self.damping.c_pto(t);
        match self.control {
            Control::Damper => -c * eps_dot,
            Control::SpringDamper { stiffness } => -c * eps_dot - stiffness * eps,
            Control::Saturated {
                stiffness,
                max_torque,
            } => (-c * eps_dot - stiffness * eps).clamp(-max_torque, max_torque),
            Control::Rated {
                stiffness,
                max_power,
            } => {
                let tau = -c * eps_dot - stiffness * eps;
                let p = (tau * eps_dot).abs();
                if p > max_power {
                    tau * (max_power / p)
                } else {
                    tau
                }
            }
            Control::Coulomb { torque, rate_scale } => {
                -c * eps_dot - torque * (eps_dot / rate_scale).tanh()
            }
            // Latched, ε̇ = 0: the generator's torque is zero (the brake holds). MPPT: the
            // damper at the window's c_PTO.
            Control::Latching { .. } | Control::Mppt { .. } => -c * eps_dot,
            Control::Declutching { declutched, .. } => {
                if declutched {
                    0.0
                } else {
                    -c * eps_dot
                }
            }
        }
    }

    /// The power the PTO absorbs at `(t, ε, ε̇)`, `P = −τ_PTO ε̇`, W (negative while it
    /// drives the gyro).
    #[inline]
    pub fn power(&self, t: f64, eps: f64, eps_dot: f64) -> f64 {
        match self.control {
            // Bit for bit the damper's `c ε̇²` of before the laws.
            Control::Damper => super::power(self.damping.c_pto(t), eps_dot),
            _ => -self.torque(t, eps, eps_dot) * eps_dot,
        }
    }
}

/// The damping inputs of a multi-body run's PTOs at `(t, q, q̇)` into `c` (one per law):
/// each joint's c_PTO(t), or for a joint with a torque law (`controls[k]`, the damper when
/// `controls` is empty) its equivalent damping `c_eq = −τ/q̇` — exact as for one
/// coordinate, the equations taking each PTO as `c q̇` (docs/pto.md §1.6). The joints
/// are the last `laws.len()` coordinates. At rest (q̇ = 0) with a torque, q̇ is set to
/// 1e-150 so that `c q̇` still carries τ; what else q̇ enters changes by 1e-150 relative
/// to it, far below rounding.
pub fn joint_dampings<const N: usize>(
    laws: &[super::PtoLaw],
    controls: &[Control],
    t: f64,
    q: &[f64; N],
    q_dot: &mut [f64; N],
    c: &mut [f64],
) {
    let first = N - laws.len();
    for (k, (c, law)) in c.iter_mut().zip(laws).enumerate() {
        let control = controls.get(k).copied().unwrap_or_default();
        if control == Control::Damper {
            *c = law.c_pto(t);
            continue;
        }
        let i = first + k;
        let tau = Pto::new(*law, control).torque(t, q[i], q_dot[i]);
        if tau == 0.0 {
            *c = 0.0;
            continue;
        }
        if q_dot[i] == 0.0 {
            q_dot[i] = AT_REST;
        }
        *c = -tau / q_dot[i];
    }
}

/// The rate a joint at rest is given so that a torque law's equivalent damping carries
/// its torque ([`joint_dampings`]).
const AT_REST: f64 = 1e-150;

/// Whether a multi-body run can take `control` on a joint: every law but the switching
/// ones (latching, declutching, MPPT), whose events [`crate::simulate::run_switched`]
/// locates for one coordinate only.
pub fn runs_on_joints(control: &Control) -> bool {
    !control.is_switching() && !matches!(control, Control::Mppt { .. })
}

/// ε̈ of `model` with the PTO torque `tau` (N m) in place of its damping input: the model
/// at the equivalent damping `c_eq = −τ / ε̇`, exact because the equations are affine in
/// c_PTO and take it as `c_PTO ε̇` (the product `ε̇ · c_eq` rounds to `−τ` within an ulp,
/// however small ε̇ is). Where ε̇ = 0, or `τ / ε̇` overflows, the model's affinity in
/// c_PTO gives the inverse inertia `1/M = ε̈(ε, 1, Φ, 0) − ε̈(ε, 1, Φ, 1)` and the result
/// is `ε̈(ε, ε̇, Φ, 0) + τ / M` (three evaluations, at isolated instants only).
#[inline]
pub fn eps_ddot_with_torque<M: EquationOfMotion + ?Sized>(
    model: &M,
    eps: f64,
    eps_dot: f64,
    motion: &PlatformMotion,
    tau: f64,
) -> f64 {
    if tau == 0.0 {
        return model.eps_ddot(eps, eps_dot, motion, 0.0);
    }
    let c_eq = -tau / eps_dot;
    if c_eq.is_finite() {
        return model.eps_ddot(eps, eps_dot, motion, c_eq);
    }
    let inverse_inertia =
        model.eps_ddot(eps, 1.0, motion, 0.0) - model.eps_ddot(eps, 1.0, motion, 1.0);
    model.eps_ddot(eps, eps_dot, motion, 0.0) + tau * inverse_inertia
}

/// ε̈ of `model` driven by the PTO `pto` at `(t, ε, ε̇)`: the damper as before (c_PTO(t)
/// straight into the equations), any other law through its torque.
#[inline(always)]
pub fn eps_ddot<M: EquationOfMotion + ?Sized>(
    model: &M,
    pto: &Pto,
    t: f64,
    eps: f64,
    eps_dot: f64,
    motion: &PlatformMotion,
) -> f64 {
    if pto.is_damper() {
        model.eps_ddot(eps, eps_dot, motion, pto.damping.c_pto(t))
    } else if let Control::Latching { latched: true, .. } = pto.control {
        // The brake holds ε: whatever the forcing, ε̈ = 0 (its reaction torque balances it).
        0.0
    } else {
        eps_ddot_with_torque(model, eps, eps_dot, motion, pto.torque(t, eps, eps_dot))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `I ε̈ = −(c_f + c) ε̇ − s ε + f(t)`: the shape of the generated equations.
    struct Oscillator {
        inertia: f64,
        friction: f64,
        spring: f64,
    }

    impl EquationOfMotion for Oscillator {
        fn name(&self) -> &'static str {
            "oscillator"
        }
        fn eps_ddot(&self, eps: f64, eps_dot: f64, m: &PlatformMotion, c: f64) -> f64 {
            (m.accel[1] - eps_dot * (self.friction + c) - self.spring * eps) / self.inertia
        }
    }

    const OSC: Oscillator = Oscillator {
        inertia: 2.5,
        friction: 0.3,
        spring: 4.0,
    };

    fn motion(f: f64) -> PlatformMotion {
        PlatformMotion {
            accel: [0.0, f, 0.0],
            ..PlatformMotion::default()
        }
    }

    #[test]
    fn torque_enters_exactly_through_the_equivalent_damping() {
        let m = motion(1.7);
        for (eps, eps_dot, tau) in [
            (0.3, 0.8, -2.0),
            (-0.1, 1e-200, 5.0),
            (0.2, -3.0, 0.7),
            (0.4, 0.0, 1.5),
            (0.4, 1e-310, 1.5),
        ] {
            let got = eps_ddot_with_torque(&OSC, eps, eps_dot, &m, tau);
            let want = (1.7 - eps_dot * OSC.friction - OSC.spring * eps + tau) / OSC.inertia;
            assert!(
                (got - want).abs() <= 1e-15 * want.abs().max(1.0),
                "ε {eps}, ε̇ {eps_dot}, τ {tau}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn the_damper_law_is_the_damping_input() {
        let pto = Pto::from(PtoLaw::Constant(3.0));
        let m = motion(0.4);
        assert_eq!(
            eps_ddot(&OSC, &pto, 1.0, 0.2, -0.5, &m),
            OSC.eps_ddot(0.2, -0.5, &m, 3.0)
        );
        assert_eq!(pto.power(0.0, 0.1, 2.0), 12.0);
        assert_eq!(pto.torque(0.0, 0.1, 2.0), -6.0);
    }

    #[test]
    fn spring_damper_torque_and_reactive_power() {
        let pto = Pto::new(
            PtoLaw::Constant(2.0),
            Control::SpringDamper { stiffness: -5.0 },
        );
        // τ = −2·1 − (−5)(0.5) = 0.5 N m: the PTO pushes, P = −0.5 W.
        assert_eq!(pto.torque(0.0, 0.5, 1.0), 0.5);
        assert_eq!(pto.power(0.0, 0.5, 1.0), -0.5);
        assert_eq!(pto.control.stiffness(), -5.0);
    }

    #[test]
    fn saturation_and_rating_bound_torque_and_power() {
        let sat = Pto::new(
            PtoLaw::Constant(100.0),
            Control::Saturated {
                stiffness: 10.0,
                max_torque: 25.0,
            },
        );
        let rated = Pto::new(
            PtoLaw::Constant(100.0),
            Control::Rated {
                stiffness: 0.0,
                max_power: 50.0,
            },
        );
        for i in -200..=200 {
            let (eps, eps_dot) = (0.013 * f64::from(i), 0.021 * f64::from(i) - 0.3);
            assert!(sat.torque(0.0, eps, eps_dot).abs() <= 25.0);
            assert!(rated.power(0.0, eps, eps_dot).abs() <= 50.0 * (1.0 + 1e-15));
        }
        // Below the limits the laws are the spring–damper.
        assert_eq!(sat.torque(0.0, 0.01, 0.1), -10.0 - 0.1);
        assert_eq!(rated.torque(0.0, 0.0, 0.5), -50.0);
        // At ε̇ = 1 the damper's 100 W is rated down to 50 W: τ = −50 N m.
        assert!((rated.torque(0.0, 0.0, 1.0) + 50.0).abs() < 1e-12);
    }

    #[test]
    fn coulomb_opposes_the_motion_and_saturates_at_its_torque() {
        let pto = Pto::new(
            PtoLaw::Constant(0.0),
            Control::Coulomb {
                torque: 40.0,
                rate_scale: 1e-3,
            },
        );
        assert_eq!(pto.torque(0.0, 1.0, 0.0), 0.0);
        assert!((pto.torque(0.0, 0.0, 0.1) + 40.0).abs() < 1e-9);
        assert!((pto.torque(0.0, 0.0, -0.1) - 40.0).abs() < 1e-9);
        assert!(pto.power(0.0, 0.0, -0.3) > 0.0 && pto.power(0.0, 0.0, 0.3) > 0.0);
    }

    #[test]
    fn the_spec_names_the_law() {
        let spec = model_spec::PtoControl {
            law: model_spec::PtoLawKind::Rated,
            stiffness: Some(-3.0),
            max_torque: None,
            max_power: Some(7.0),
            coulomb_torque: None,
            coulomb_rate: None,
            latch_hold: None,
            declutch_time: None,
            mppt_window: None,
            mppt_step: None,
            mppt_shrink: None,
        };
        assert_eq!(
            Control::from_spec(Some(&spec)),
            Control::Rated {
                stiffness: -3.0,
                max_power: 7.0
            }
        );
        assert_eq!(Control::from_spec(None), Control::Damper);
        assert_eq!(Control::from_spec(Some(&spec)).name(), spec.law.name());
    }

    #[test]
    fn with_stiffness_keeps_the_limits() {
        let sat = Control::Saturated {
            stiffness: 1.0,
            max_torque: 9.0,
        };
        assert_eq!(
            sat.with_stiffness(-4.0),
            Control::Saturated {
                stiffness: -4.0,
                max_torque: 9.0
            }
        );
        assert_eq!(
            Control::Damper.with_stiffness(2.0),
            Control::SpringDamper { stiffness: 2.0 }
        );
        assert_eq!(
            Control::SpringDamper { stiffness: 2.0 }.with_stiffness(0.0),
            Control::Damper
        );
    }
}
