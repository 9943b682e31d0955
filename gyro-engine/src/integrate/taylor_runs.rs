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

/// What has no series is refused with the reason: the linear model, a spring–damper PTO.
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
    let spring = Pto {
        damping: PtoLaw::Constant(1000.0),
        control: Control::SpringDamper { stiffness: 10.0 },
    };
    let cfg = RunConfig::new(1.0, spring).with_integrator(taylor);
    let e = run(&model(ModelKind::Full), &waves, &cfg, &mut NoObserver).unwrap_err();
    assert!(
        matches!(&e, IntegrateError::InvalidArgument(m) if m.contains("PTO")),
        "{e}"
    );
}
