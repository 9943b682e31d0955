//! The Taylor method on the real model: against DOP853 and RK4 on the same runs, and
//! the refusals of what has no series.

use std::f64::consts::TAU;
use std::ops::ControlFlow;

use crate::equations::{Equations, ModelKind};
use crate::excitation::{Chirp, Direction, Harmonic, Sweep};
use crate::integrate::{GridSampler, IntegrateError, NoObserver, State, Taylor};
use crate::pto::{Control, Pto, PtoLaw};
use crate::simulate::{Integrator, PowerMeter, RunConfig, run};
use model_spec::Spec;

fn model(kind: ModelKind) -> Equations {
    Equations::new(&Spec::default_spec(), "default", kind).unwrap()
}

/// The paper's chirp: pitch 8°, up from 15 s to 3 s over 30,000 s, frequency linear.
fn paper_chirp() -> Chirp {
    Chirp::new(
        [0.0, 8f64.to_radians(), 0.0],
        (3.0, 15.0),
        30_000.0,
        Direction::Up,
        Sweep::Frequency,
    )
    .unwrap()
}

/// ε, ε̇ every `dt` s of a run, with the run's outcome.
fn gridded<E: crate::excitation::Excitation>(
    exc: &E,
    cfg: &RunConfig,
    dt: f64,
) -> (Vec<State>, crate::integrate::Outcome) {
    let mut out = Vec::new();
    let mut grid = GridSampler::new(dt, |_, y: State| {
        out.push(y);
        ControlFlow::Continue(())
    });
    let o = run(&model(ModelKind::Full), exc, cfg, &mut grid).unwrap();
    (out, o)
}

fn max_difference(a: &[State], b: &[State], i: usize) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x[i] - y[i]).abs())
        .fold(0.0, f64::max)
}

/// DOP853, RK4 and Taylor agree on the damped harmonic case (20 s, c_PTO 4000, 8°
/// pitch, T = 2π; and with 3° roll and 2° yaw added, which takes the general series
/// program instead of the pitch-only one): every 0.1 s of dense output, ε and ε̇ within
/// 1e-8 of DOP853 at 1e-12.
#[test]
fn three_integrators_agree() {
    for amplitude in [[0.0, 8.0, 0.0], [3.0, 8.0, 2.0]] {
        let waves = Harmonic::from_degrees(amplitude, TAU).unwrap();
        let cfg = RunConfig::new(20.0, PtoLaw::Constant(4000.0));
        let dop = Integrator::dop853(1e-12, 1e-12);
        let reference = gridded(&waves, &cfg.with_integrator(dop), 0.1).0;
        let rk4 = gridded(
            &waves,
            &cfg.with_integrator(Integrator::Rk4 { step: 1e-3 }),
            0.1,
        )
        .0;
        let taylor = Integrator::Taylor(Taylor::new(1e-12, 1e-12));
        let (taylor, o) = gridded(&waves, &cfg.with_integrator(taylor), 0.1);
        for i in 0..2 {
            let dr = max_difference(&reference, &rk4, i);
            let dt = max_difference(&reference, &taylor, i);
            assert!(
                dr < 1e-8,
                "{amplitude:?} component {i}: RK4 off DOP853 by {dr:e}"
            );
            assert!(
                dt < 1e-8,
                "{amplitude:?} component {i}: Taylor off DOP853 by {dt:e}"
            );
        }
        // It moved, and the Taylor run took steps far longer than RK4's.
        assert!(reference.iter().any(|y| y[1].abs() > 0.1));
        assert!(o.stats.accepted < 2_000, "{} steps", o.stats.accepted);
    }
}

/// The accuracy target: over the first 200 s of the paper's chirp (c_PTO 0 and
/// 4000), the Taylor method at tolerance 1e-9 gives ε̇ within 1e-7 of DOP853 at rtol =
/// atol = 1e-12, every 0.05 s (dense output) and at the end.
#[test]
fn taylor_matches_dop853_over_the_paper_chirp() {
    let chirp = paper_chirp();
    for c in [0.0, 4000.0] {
        let cfg = RunConfig::new(200.0, PtoLaw::Constant(c));
        let (reference, _) = gridded(
            &chirp,
            &cfg.with_integrator(Integrator::dop853(1e-12, 1e-12)),
            0.05,
        );
        let (taylor, o) = gridded(
            &chirp,
            &cfg.with_integrator(Integrator::Taylor(Taylor::new(1e-9, 1e-9))),
            0.05,
        );
        let d = max_difference(&reference, &taylor, 1);
        assert!(d < 1e-7, "c_PTO {c}: ε̇ off by {d:e}");
        assert!(
            reference.iter().any(|y| y[1].abs() > 0.05),
            "c_PTO {c}: at rest?"
        );
        assert_eq!(o.t, 200.0);
        assert_eq!(o.stats.rejected, 0);
    }
}

/// A ramped c_PTO (its series is linear) and a chirp end inside the run (the series
/// stop there): the Taylor run still follows DOP853, and its absorbed energy too.
#[test]
fn ramp_and_chirp_end_are_followed() {
    let chirp = Chirp::new(
        [0.0, 8f64.to_radians(), 0.0],
        (3.0, 15.0),
        60.0,
        Direction::Up,
        Sweep::Period,
    )
    .unwrap();
    let law = PtoLaw::Ramp {
        c0: 0.0,
        c1: 6000.0,
        duration: 50.0,
    };
    let cfg = RunConfig::new(80.0, law);
    let energy = |integrator| {
        let mut meter = PowerMeter::new(law);
        let o = run(
            &model(ModelKind::Full),
            &chirp,
            &cfg.with_integrator(integrator),
            &mut meter,
        )
        .unwrap();
        (o.y, meter.energy_j())
    };
    let (y_ref, e_ref) = energy(Integrator::dop853(1e-12, 1e-12));
    let (y_t, e_t) = energy(Integrator::Taylor(Taylor::new(1e-10, 1e-10)));
    assert!((y_ref[1] - y_t[1]).abs() < 1e-7, "{y_ref:?} vs {y_t:?}");
    assert!(
        (e_ref - e_t).abs() < 1e-6 * e_ref.abs(),
        "{e_ref} J vs {e_t} J"
    );
    assert!(e_ref > 0.0);
}

/// What has no series is refused with the reason: the linear model.
#[test]
fn runs_without_series_are_refused() {
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], TAU).unwrap();
    let taylor = Integrator::Taylor(Taylor::new(1e-9, 1e-9));
    let cfg = RunConfig::new(1.0, PtoLaw::Constant(0.0)).with_integrator(taylor);
    let e = run(&model(ModelKind::Linear), &waves, &cfg, &mut NoObserver).unwrap_err();
    assert!(
        matches!(&e, IntegrateError::InvalidArgument(m) if m.contains("model")),
        "{e}"
    );
}

/// The torque laws under the Taylor method (their torque's series added as τ/M,
/// pto::series) follow DOP853: spring–dampers of negative and positive stiffness,
/// Coulomb friction, and the saturated and rated laws (their steps ending where the
/// limit is reached or left); 20 s of the 8° harmonic case with 3° roll (the general
/// program), every 0.1 s of dense output within 1e-8 of DOP853 at 1e-12, the mean power
/// within 1e-7 relative, no step rejected, and the limits kept to 1e-9 relative.
#[test]
fn torque_laws_follow_dop853() {
    let waves = Harmonic::from_degrees([3.0, 8.0, 0.0], TAU).unwrap();
    for control in [
        Control::SpringDamper { stiffness: -200.0 },
        Control::SpringDamper { stiffness: 8000.0 },
        Control::Coulomb {
            torque: 300.0,
            rate_scale: 0.05,
        },
        Control::Saturated {
            stiffness: 500.0,
            max_torque: 600.0,
        },
        Control::Rated {
            stiffness: 0.0,
            max_power: 400.0,
        },
    ] {
        let pto = Pto::new(PtoLaw::Constant(2000.0), control);
        let cfg = RunConfig::new(20.0, pto);
        let energy_and_grid = |integrator| {
            let mut meter = crate::pto::PtoMeter::new(pto);
            let mut out = Vec::new();
            let o = {
                let mut grid = GridSampler::new(0.1, |_, y: State| {
                    out.push(y);
                    ControlFlow::Continue(())
                });
                let cfg = cfg.with_integrator(integrator);
                let observers = &mut (&mut grid, &mut meter);
                run(&model(ModelKind::Full), &waves, &cfg, observers).unwrap()
            };
            (out, meter.metrics(), o)
        };
        let (reference, m_ref, _) = energy_and_grid(Integrator::dop853(1e-12, 1e-12));
        let (taylor, m_t, o) = energy_and_grid(Integrator::Taylor(Taylor::new(1e-12, 1e-12)));
        let (e_ref, e_t) = (m_ref.mean_power_w, m_t.mean_power_w);
        match control {
            Control::Saturated { max_torque, .. } => {
                assert!(m_t.peak_torque_nm <= max_torque * (1.0 + 1e-9), "{m_t:?}");
                assert!(
                    m_t.peak_torque_nm > 0.99 * max_torque,
                    "never saturated: {m_t:?}"
                );
            }
            Control::Rated { max_power, .. } => {
                assert!(m_t.peak_power_w <= max_power * (1.0 + 1e-9), "{m_t:?}");
                assert!(
                    m_t.peak_power_w > 0.99 * max_power,
                    "never limited: {m_t:?}"
                );
            }
            _ => {}
        }
        for i in 0..2 {
            let d = max_difference(&reference, &taylor, i);
            assert!(d < 1e-8, "{control:?} component {i}: off DOP853 by {d:e}");
        }
        assert!(
            (e_ref - e_t).abs() < 1e-7 * e_ref.abs(),
            "{control:?}: {e_ref} J vs {e_t} J"
        );
        assert!(
            reference.iter().any(|y| y[1].abs() > 0.1),
            "{control:?}: at rest?"
        );
        assert_eq!(o.stats.rejected, 0);
    }
}

/// Latching and declutching under the Taylor method (each mode's series: the damper, the
/// damper at zero, the held precession) switch where DOP853 does: the same switches,
/// each instant within 1e-9 s of DOP853's at 1e-12, and the same end state to 1e-8.
#[test]
fn switching_laws_follow_dop853() {
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
    for control in [
        Control::Latching {
            hold: 0.4,
            latched: false,
        },
        Control::Declutching {
            duration: 0.3,
            declutched: false,
        },
    ] {
        let cfg = RunConfig::new(30.0, Pto::new(PtoLaw::Constant(3000.0), control));
        let switched = |integrator| {
            crate::simulate::run_switched(
                &model(ModelKind::Full),
                &waves,
                &cfg.with_integrator(integrator),
                &mut NoObserver,
            )
            .unwrap()
        };
        let reference = switched(Integrator::dop853(1e-12, 1e-12));
        let taylor = switched(Integrator::Taylor(Taylor::new(1e-12, 1e-12)));
        assert!(reference.switches.len() > 10, "{control:?}: few switches");
        assert_eq!(
            reference.switches.len(),
            taylor.switches.len(),
            "{control:?}"
        );
        for (a, b) in reference.switches.iter().zip(&taylor.switches) {
            assert_eq!(a.kind, b.kind);
            assert!((a.t - b.t).abs() < 1e-9, "{control:?}: {a:?} vs {b:?}");
        }
        let (ya, yb) = (reference.outcome.y, taylor.outcome.y);
        assert!(
            (ya[0] - yb[0]).abs() < 1e-8 && (ya[1] - yb[1]).abs() < 1e-8,
            "{control:?}: {ya:?} vs {yb:?}"
        );
        assert_eq!(taylor.outcome.stats.rejected, 0);
    }
}
