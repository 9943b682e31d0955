//! The laws on the generated equations: the complex-conjugate bound of reactive control,
//! the torque limit, every law with both integrators, the two power quadratures agreeing.

use std::f64::consts::TAU;
use std::ops::ControlFlow;

use super::*;
use crate::equations::{Equations, ModelKind};
use crate::excitation::{Excitation, Harmonic};
use crate::integrate::{GridSampler, NoObserver, Observer};
use crate::model::{EquationOfMotion, PlatformMotion};
use crate::simulate::{self, Integrator, PowerMeter, RunConfig};
use model_spec::Spec;

/// The default spec's linear model as the single-DoF oscillator it is,
/// `I ε̈ + (R + c) ε̇ + s ε = g I θ̇(t)` under pitch alone, its coefficients read off the
/// generated equation (it is affine in each input): `(I, R, s, g)`.
pub(crate) struct Oscillator {
    pub inertia: f64,
    pub resistance: f64,
    pub stiffness: f64,
    pub pitch_rate_gain: f64,
}

pub(crate) fn linear_model() -> Equations {
    Equations::new(&Spec::default_spec(), "default", ModelKind::Linear).unwrap()
}

impl Oscillator {
    pub fn of(model: &Equations) -> Oscillator {
        let rest = PlatformMotion::default();
        let a = |eps, eps_dot, m: &PlatformMotion, c| model.eps_ddot(eps, eps_dot, m, c);
        let inverse = a(0.0, 1.0, &rest, 0.0) - a(0.0, 1.0, &rest, 1.0);
        let inertia = 1.0 / inverse;
        let pitching = PlatformMotion {
            rate: [0.0, 1.0, 0.0],
            ..rest
        };
        Oscillator {
            inertia,
            resistance: -a(0.0, 1.0, &rest, 0.0) * inertia,
            stiffness: -a(1.0, 0.0, &rest, 0.0) * inertia,
            pitch_rate_gain: a(0.0, 0.0, &pitching, 0.0),
        }
    }

    /// The amplitude |F| of the wave torque `g I θ̇` under pitch `θ0 cos ωt`, N m.
    pub fn torque_amplitude(&self, pitch: f64, omega: f64) -> f64 {
        self.pitch_rate_gain * self.inertia * pitch * omega
    }

    /// The intrinsic reactance `X = ω I − s/ω`, N m s/rad.
    pub fn reactance(&self, omega: f64) -> f64 {
        omega * self.inertia - self.stiffness / omega
    }
}

/// The mean power and metrics over `periods` forcing periods after `settle` s from rest.
fn steady<M: EquationOfMotion + ?Sized>(
    model: &M,
    waves: &Harmonic,
    pto: Pto,
    integrator: Integrator,
    settle: f64,
    periods: f64,
) -> (f64, PtoMetrics) {
    let cfg = RunConfig::new(settle, pto).with_integrator(integrator);
    let end = simulate::run(model, waves, &cfg, &mut NoObserver).unwrap();
    let cfg = RunConfig {
        t0: settle,
        t_end: settle + periods * waves.period(),
        y0: end.y,
        ..cfg
    };
    let mut meter = PowerMeter::new(pto);
    let mut metrics = PtoMeter::new(pto);
    simulate::run(model, waves, &cfg, &mut (&mut meter, &mut metrics)).unwrap();
    (meter.mean_w(), metrics.metrics())
}

#[test]
fn reactive_control_of_the_linear_model_reaches_the_conjugate_bound() {
    // Claim (Falnes, Ocean Waves and Oscillating Systems, §3.5): a linear oscillator of
    // intrinsic impedance Z = R + iX driven by a torque of amplitude |F| delivers at most
    // |F|²/(8R) to a PTO, reached by the conjugate PTO impedance Z* — here c = R and a
    // spring k = ω² I − s cancelling the reactance (τ = −c ε̇ − k ε).
    let model = linear_model();
    let osc = Oscillator::of(&model);
    assert!(osc.inertia > 0.0 && osc.resistance > 0.0);
    let (pitch, period) = (8f64.to_radians(), 5.0);
    let omega = TAU / period;
    let waves = Harmonic::new([0.0, pitch, 0.0], period).unwrap();
    let f = osc.torque_amplitude(pitch, omega);
    let bound = f * f / (8.0 * osc.resistance);
    let k = omega * osc.reactance(omega);
    let pto = Pto::new(
        PtoLaw::Constant(osc.resistance),
        Control::SpringDamper { stiffness: k },
    );
    let (mean, m) = steady(&model, &waves, pto, Integrator::default(), 150.0, 20.0);
    eprintln!(
        "I {} R {} s {} |F| {f}: bound {bound} W, reactive {mean} W ({:+e}), metrics {m:?}",
        osc.inertia,
        osc.resistance,
        osc.stiffness,
        mean / bound - 1.0
    );
    assert!((mean / bound - 1.0).abs() < 0.01, "{mean} W vs {bound} W");
    assert!((m.mean_power_w / bound - 1.0).abs() < 0.01);
    // The spring exchanges energy both ways: some power flows back into the gyro.
    assert!(m.reactive_fraction > 0.05, "{}", m.reactive_fraction);
    // The best constant damper, c = |Z| (no spring), gets |F|²/(4(R + |Z|)) < the bound.
    let z = osc.resistance.hypot(osc.reactance(omega));
    let damper = Pto::from(PtoLaw::Constant(z));
    let (passive, pm) = steady(&model, &waves, damper, Integrator::default(), 150.0, 20.0);
    let passive_claim = f * f / (4.0 * (osc.resistance + z));
    assert!(
        (passive / passive_claim - 1.0).abs() < 0.01,
        "{passive} vs {passive_claim}"
    );
    assert!(passive < 0.99 * mean);
    assert_eq!(pm.reactive_fraction, 0.0);
}

#[test]
fn a_torque_limit_is_never_exceeded() {
    let model = linear_model();
    let osc = Oscillator::of(&model);
    let (pitch, period) = (8f64.to_radians(), 5.0);
    let omega = TAU / period;
    let waves = Harmonic::new([0.0, pitch, 0.0], period).unwrap();
    let k = omega * osc.reactance(omega);
    let free = Pto::new(
        PtoLaw::Constant(osc.resistance),
        Control::SpringDamper { stiffness: k },
    );
    let (mean_free, m_free) = steady(&model, &waves, free, Integrator::default(), 150.0, 10.0);
    let limit = 0.4 * m_free.peak_torque_nm;
    let limited = Pto::new(
        PtoLaw::Constant(osc.resistance),
        Control::Saturated {
            stiffness: k,
            max_torque: limit,
        },
    );
    for integrator in [Integrator::default(), Integrator::Rk4 { step: 2e-3 }] {
        let (mean, m) = steady(&model, &waves, limited, integrator, 150.0, 10.0);
        assert!(m.peak_torque_nm <= limit, "{} > {limit}", m.peak_torque_nm);
        // It bites: the torque sits at the limit, and the power falls.
        assert!(m.peak_torque_nm > 0.999 * limit);
        assert!(mean > 0.0 && mean < mean_free, "{mean} vs {mean_free}");
        // On a fine grid of the dense output too.
        let cfg = RunConfig::new(40.0, limited).with_integrator(integrator);
        let mut worst = 0.0f64;
        let mut grid = GridSampler::new(1e-3, |t, y: [f64; 2]| {
            worst = worst.max(limited.torque(t, y[0], y[1]).abs());
            ControlFlow::Continue(())
        });
        simulate::run(&model, &waves, &cfg, &mut grid).unwrap();
        assert!(worst <= limit);
    }
}

fn laws() -> Vec<Pto> {
    let c = PtoLaw::Constant(4000.0);
    vec![
        Pto::from(c),
        Pto::new(c, Control::SpringDamper { stiffness: 3.0e4 }),
        Pto::new(
            c,
            Control::Saturated {
                stiffness: 2.0e4,
                max_torque: 4.0e3,
            },
        ),
        Pto::new(
            c,
            Control::Rated {
                stiffness: 0.0,
                max_power: 5.0e3,
            },
        ),
        Pto::new(
            c,
            Control::Coulomb {
                torque: 1.5e3,
                rate_scale: 1e-2,
            },
        ),
        Pto::new(
            c,
            Control::Latching {
                hold: 0.3,
                latched: false,
            },
        ),
        Pto::new(
            c,
            Control::Declutching {
                duration: 0.5,
                declutched: false,
            },
        ),
        Pto::new(
            c,
            Control::Mppt {
                window: 10.0,
                step: 200.0,
                shrink: 1.0,
            },
        ),
    ]
}

#[test]
fn every_law_runs_with_both_integrators_and_agrees() {
    let model = Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap();
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
    for pto in laws() {
        let mean = |integrator| {
            let cfg = RunConfig::new(40.0, pto).with_integrator(integrator);
            let mut meter = PowerMeter::new(pto);
            let mut metrics = PtoMeter::new(pto);
            // A law that does not switch runs as `simulate::run` would (one segment).
            simulate::run_switched(&model, &waves, &cfg, &mut (&mut meter, &mut metrics)).unwrap();
            (meter.mean_w(), metrics.metrics())
        };
        let (dop, m_dop) = mean(Integrator::dop853(1e-10, 1e-10));
        let (rk4, m_rk4) = mean(Integrator::Rk4 { step: 1e-3 });
        let name = pto.control.name();
        eprintln!("{name}: DOP853 {dop} W, RK4 {rk4} W; {m_dop:?}");
        assert!(dop > 0.0, "{name}");
        // The clipped laws' right-hand sides have kinks, across which RK4's fixed steps
        // lose their order (measured: rated 1.6e-4 at 1 ms; the smooth laws < 3e-5).
        let tol = match pto.control {
            Control::Saturated { .. } | Control::Rated { .. } => 1e-3,
            _ => 1e-4,
        };
        assert!((rk4 / dop - 1.0).abs() < tol, "{name}: {rk4} vs {dop}");
        // The power meter's and the metrics' quadratures agree.
        assert!((m_dop.mean_power_w / dop - 1.0).abs() < 1e-6, "{name}");
        assert!((m_rk4.mean_power_w / rk4 - 1.0).abs() < tol, "{name}");
        assert!(m_dop.peak_power_w >= m_dop.mean_power_w && m_dop.max_eps_dot > 0.0);
        match pto.control {
            Control::Saturated { max_torque, .. } => assert!(m_dop.peak_torque_nm <= max_torque),
            Control::Rated { max_power, .. } => {
                assert!(m_dop.peak_power_w <= max_power * (1.0 + 1e-12))
            }
            Control::Damper
            | Control::Coulomb { .. }
            | Control::Latching { .. }
            | Control::Declutching { .. }
            | Control::Mppt { .. } => {
                assert_eq!(m_dop.reactive_fraction, 0.0, "{name}")
            }
            Control::SpringDamper { .. } => assert!(m_dop.reactive_fraction > 0.0),
        }
    }
}

#[test]
fn the_damper_law_runs_bit_for_bit_as_before() {
    // The damper goes straight into the equations: the same ε̈ as the model at c_PTO(t).
    let model = Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap();
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
    let pto = Pto::from(PtoLaw::Constant(4000.0));
    let m = waves.motion(1.3);
    assert_eq!(
        law::eps_ddot(&model, &pto, 1.3, 0.2, 0.7, &m),
        model.eps_ddot(0.2, 0.7, &m, 4000.0)
    );
    // And a spring–damper at k = 0 is the damper to rounding.
    let sd = Pto::new(pto.damping, Control::SpringDamper { stiffness: 0.0 });
    let (a, b) = (
        law::eps_ddot(&model, &pto, 1.3, 0.2, 0.7, &m),
        law::eps_ddot(&model, &sd, 1.3, 0.2, 0.7, &m),
    );
    assert!((a - b).abs() <= 1e-14 * a.abs());
    let _: &dyn Observer = &PtoMeter::new(pto);
}
