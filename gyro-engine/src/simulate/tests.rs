//! Accuracy of runs on the real model: convergence orders, DOP853 against RK4, and the
//! linear model against its closed-form steady state.

use std::f64::consts::TAU;
use std::ops::ControlFlow;

use super::*;
use crate::equations::Equations;
use crate::equations::ModelKind;
use crate::excitation::Harmonic;
use crate::integrate::{GridSampler, NoObserver};
use crate::pto::PtoLaw;
use model_spec::Spec;

fn full_model() -> Equations {
    Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap()
}

/// The damped test case: default spec, c_PTO = 4000, 8° pitch, T = 2π, from rest, 20 s.
fn damped_case() -> (Equations, Harmonic, RunConfig) {
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], TAU).unwrap();
    let cfg = RunConfig::new(20.0, PtoLaw::Constant(4000.0));
    (full_model(), waves, cfg)
}

fn end_state(integrator: Integrator) -> (State, Outcome) {
    let (m, e, cfg) = damped_case();
    let cfg = cfg.with_integrator(integrator);
    let s = run(&m, &e, &cfg, &mut NoObserver).unwrap();
    assert_eq!(s.t, 20.0);
    (s.y, s)
}

/// ε and ε̇ on the grid `k·0.5 s` of the damped case.
fn on_grid(integrator: Integrator) -> (Vec<State>, Outcome) {
    let (m, e, cfg) = damped_case();
    let cfg = cfg.with_integrator(integrator);
    let mut out = Vec::new();
    let mut grid = GridSampler::new(0.5, |_, y: State| {
        out.push(y);
        ControlFlow::Continue(())
    });
    let s = run(&m, &e, &cfg, &mut grid).unwrap();
    assert_eq!(out.len(), 41);
    (out, s)
}

/// The largest difference in ε or ε̇ between two gridded trajectories.
fn max_difference(a: &[State], b: &[State]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
        .fold(0.0, f64::max)
}

/// Observed orders `log2(D(h)/D(h/2))` of the successive differences
/// `D(h) = max |y_h − y_{h/2}|` over the steps `hs` (each half the previous).
fn observed_orders(trajectories: &[Vec<State>]) -> Vec<f64> {
    let d: Vec<f64> = trajectories
        .windows(2)
        .map(|w| max_difference(&w[0], &w[1]))
        .collect();
    d.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// DOP853 made fixed-step: the step capped at h and tolerances so loose that no step is
/// rejected.
fn dop853_fixed(h: f64) -> Integrator {
    let mut o = Options::with_tolerances(1.0, 1.0);
    o.h0 = Some(h);
    o.h_max = h;
    Integrator::Dop853(o)
}

#[test]
fn rk4_converges_at_order_four() {
    // Halving the step divides the change by about 2⁴ = 16. (h = 0.01 … 0.0025: below
    // that, the change reaches the round-off of the ~10⁴-step sums, ~1e-11.)
    let hs = [0.01, 0.005, 0.0025, 0.00125];
    let runs: Vec<Vec<State>> = hs
        .iter()
        .map(|&h| on_grid(Integrator::Rk4 { step: h }).0)
        .collect();
    let p = observed_orders(&runs);
    eprintln!("RK4 observed orders {p:?}");
    assert!(
        p.iter().all(|p| (3.4..4.4).contains(p)),
        "observed orders {p:?}"
    );
    // The trajectory is not trivial: ε travelled several radians.
    assert!(runs[3].iter().any(|y| y[0].abs() > 4.0));
}

#[test]
fn dop853_converges_at_order_eight() {
    // With a fixed step, halving it divides the change by about 2⁸ = 256 (here a little
    // more, ~2⁹: not yet asymptotic, and a few halvings further the change reaches the
    // round-off level, ~1e-11).
    let (runs, stats): (Vec<Vec<State>>, Vec<Outcome>) = [0.45, 0.225, 0.1125, 0.05625]
        .iter()
        .map(|&h| on_grid(dop853_fixed(h)))
        .unzip();
    assert!(stats.iter().all(|s| s.stats.rejected == 0));
    assert_eq!(stats[1].stats.accepted, 89);
    let p = observed_orders(&runs);
    eprintln!("DOP853 fixed-step observed orders {p:?}");
    assert!(
        p.iter().all(|p| (7.5..9.7).contains(p)),
        "observed orders {p:?}"
    );
}

#[test]
fn dop853_adaptive_follows_the_tolerance() {
    // An order-8 method under error-per-step control takes steps h ∝ tol^(1/8): halving
    // the tolerance multiplies the step count by 2^(1/8) ≈ 1.09, ten times smaller
    // tolerance by 10^(1/8) ≈ 1.33. Its global error is roughly proportional to the
    // tolerance — only roughly: one halving may even increase it at one instant (the
    // local errors of a few hundred steps partly cancel), so the error is checked as the
    // log–log slope over six decades.
    let (reference, _) = end_state(Integrator::dop853(1e-13, 1e-13));
    let tols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
    let (errs, steps): (Vec<f64>, Vec<f64>) = tols
        .iter()
        .map(|&tol| {
            let (y, s) = end_state(Integrator::dop853(tol, tol));
            let err = (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs());
            (err, s.stats.accepted as f64)
        })
        .unzip();
    let slope = |ys: &[f64]| {
        let xs: Vec<f64> = tols.iter().map(|t| t.log10()).collect();
        let ys: Vec<f64> = ys.iter().map(|e| e.log10()).collect();
        let n = xs.len() as f64;
        let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
        xs.iter()
            .zip(&ys)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
    };
    let (error_slope, step_slope) = (slope(&errs), slope(&steps));
    eprintln!("tolerances {tols:?}\nerrors {errs:?}\nsteps {steps:?}");
    eprintln!("error slope {error_slope}, step slope {step_slope}");
    assert!(
        (0.75..1.2).contains(&error_slope),
        "error slope {error_slope}: {errs:?}"
    );
    assert!(
        (-0.15..-0.09).contains(&step_slope),
        "step slope {step_slope}: {steps:?}"
    );
    // Each halving of the tolerance adds steps as predicted.
    for tol in [1e-7, 1e-9, 1e-11] {
        let (_, a) = end_state(Integrator::dop853(2.0 * tol, 2.0 * tol));
        let (_, b) = end_state(Integrator::dop853(tol, tol));
        let r = b.stats.accepted as f64 / a.stats.accepted as f64;
        assert!(
            (1.02..1.2).contains(&r),
            "tol {tol}: steps {} → {}",
            a.stats.accepted,
            b.stats.accepted
        );
    }
    // The error stays within a small multiple of the tolerance.
    for (tol, e) in tols.iter().zip(&errs) {
        assert!(*e < 50.0 * tol, "tol {tol}: error {e:e}");
    }
}

#[test]
fn dop853_and_rk4_agree_on_the_real_model() {
    let (a, _) = end_state(Integrator::dop853(1e-12, 1e-12));
    let (b, _) = end_state(Integrator::Rk4 { step: 1e-3 });
    let d = (a[0] - b[0]).abs();
    assert!(d < 1e-8, "ε(20): DOP853 {} vs RK4 {}: {d:e}", a[0], b[0]);
    assert!((a[1] - b[1]).abs() < 1e-8);
    // Also along the way, on the dense output: sample both every 0.5 s.
    let (m, e, cfg) = damped_case();
    let sample = |integrator| {
        let cfg = cfg.with_integrator(integrator);
        let mut out = Vec::new();
        let mut grid = GridSampler::new(0.5, |t, y: State| {
            out.push((t, y));
            ControlFlow::Continue(())
        });
        run(&m, &e, &cfg, &mut grid).unwrap();
        out
    };
    let p = sample(Integrator::dop853(1e-12, 1e-12));
    let q = sample(Integrator::Rk4 { step: 1e-3 });
    assert_eq!(p.len(), 41);
    assert_eq!(q.len(), 41);
    for ((tp, yp), (tq, yq)) in p.iter().zip(&q) {
        assert_eq!(tp, tq);
        // RK4's cubic Hermite interpolant is order 3 in h = 1e-3: ~1e-10 here.
        assert!((yp[0] - yq[0]).abs() < 1e-8, "t = {tp}: {yp:?} vs {yq:?}");
    }
}

/// The closed-form steady state of the linear model under harmonic pitch and roll.
///
/// Linear model, default spec (r0 = 0 so z0 = 0, no yaw), docs/equations.md §4.2:
/// `I ε̈ + c ε̇ = I_fx φ̇ θ̇ − m_p l_p g δ`. With `θ = θ_a cos ωt`, `δ = δ_a cos ωt`:
/// `θ̇ = −θ_a ω sin ωt`, so with `u = ε̇`:
/// `I u̇ + c u = F_s sin ωt + F_c cos ωt`, `F_s = −I_fx φ̇ θ_a ω`, `F_c = −m_p l_p g δ_a`.
/// The steady state is `u = a sin ωt + b cos ωt` with
/// `c a − I ω b = F_s`, `I ω a + c b = F_c`, i.e.
/// `a = (c F_s + I ω F_c)/(c² + I²ω²)`, `b = (c F_c − I ω F_s)/(c² + I²ω²)`.
#[test]
fn linear_model_reaches_the_closed_form_steady_state() {
    let spec = Spec::default_spec();
    let body = |name: &str| spec.body.iter().find(|b| b.name == name).unwrap();
    let (fly, gim, pen) = (body("flywheel"), body("gimbal"), body("pendulum"));
    let spin = fly.spin.as_ref().unwrap().rate;
    let l_p = pen.offset[0];
    let g = spec.model.gravity;
    assert_eq!(spec.joint[0].offset, [0.0, 0.0, 0.0]);
    // I_ζ = I_sz + I_fz + I_pz + m_p l_p².
    let inertia = gim.inertia[2] + fly.inertia[2] + pen.inertia[2] + pen.mass * l_p * l_p;
    assert!((inertia - 3758.875).abs() < 1e-9);

    for (c_pto, pitch_deg, roll_deg, period) in [
        (0.0, 8.0, 3.0, TAU),
        (4000.0, 8.0, 5.0, 8.0),
        (20000.0, 2.0, 10.0, 4.0),
    ] {
        let c = c_pto + spec.joint[0].friction;
        let omega = TAU / period;
        let (theta_a, delta_a) = (f64::to_radians(pitch_deg), f64::to_radians(roll_deg));
        let f_s = -fly.inertia[0] * spin * theta_a * omega;
        let f_c = -pen.mass * l_p * g * delta_a;
        let den = c * c + (inertia * omega).powi(2);
        let a = (c * f_s + inertia * omega * f_c) / den;
        let b = (c * f_c - inertia * omega * f_s) / den;
        let amplitude = a.hypot(b);

        let model = Equations::new(&spec, "default", ModelKind::Linear).unwrap();
        assert_eq!(model.flavour_name(), "specialised");
        let waves = Harmonic::from_degrees([roll_deg, pitch_deg, 0.0], period).unwrap();
        let cfg = RunConfig::new(80.0, PtoLaw::Constant(c_pto))
            .with_integrator(Integrator::dop853(1e-12, 1e-12));
        let mut worst: f64 = 0.0;
        let mut n = 0;
        let mut grid = GridSampler::new(0.05, |t, y: State| {
            if t >= 60.0 {
                let (s, co) = (omega * t).sin_cos();
                let exact = a * s + b * co;
                worst = worst.max((y[1] - exact).abs() / amplitude);
                n += 1;
            }
            ControlFlow::Continue(())
        });
        run(&model, &waves, &cfg, &mut grid).unwrap();
        assert_eq!(n, 401);
        eprintln!("c_PTO {c_pto}: amplitude {amplitude} rad/s, worst relative error {worst:e}");
        assert!(worst < 1e-8, "c_PTO {c_pto}: relative error {worst:e}");
    }
}

#[test]
fn grid_times_on_a_real_run_are_exact() {
    assert_eq!(GridSampler::<()>::count(0.0, 0.01, 140.0), 14_001);
    // On a real run, every grid time is exactly k·dt_out.
    let (m, e, cfg) = damped_case();
    let cfg = RunConfig { t_end: 2.0, ..cfg };
    let mut ts = Vec::new();
    let mut grid = GridSampler::new(0.01, |t, _: State| {
        ts.push(t);
        ControlFlow::Continue(())
    });
    run(&m, &e, &cfg, &mut grid).unwrap();
    assert_eq!(ts.len(), 201);
    for (k, t) in ts.iter().enumerate() {
        assert_eq!(*t, k as f64 * 0.01);
    }
}

#[test]
fn a_sink_can_stop_the_run() {
    let (m, e, cfg) = damped_case();
    let mut n = 0;
    let mut grid = GridSampler::new(0.1, |_, _: State| {
        n += 1;
        if n == 5 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    let s = run(&m, &e, &cfg, &mut grid).unwrap();
    assert!(s.stopped_early);
    assert_eq!(n, 5);
    assert!(s.t < 1.0);
}

#[test]
fn power_meter_matches_a_fine_grid() {
    let (m, e, cfg) = damped_case();
    let mut meter = PowerMeter::new(cfg.pto);
    let (mut sum, mut n, mut max) = (0.0, 0u64, 0.0f64);
    let mut prev: Option<f64> = None;
    let mut grid = GridSampler::new(1e-3, |t, y: State| {
        let p = cfg.pto.power(t, y[0], y[1]);
        // trapezoid rule on the 1 ms grid
        if let Some(q) = prev {
            sum += 0.5 * (p + q) * 1e-3;
        }
        prev = Some(p);
        max = max.max(p);
        n += 1;
        ControlFlow::Continue(())
    });
    run(&m, &e, &cfg, &mut (&mut meter, &mut grid)).unwrap();
    assert_eq!(n, 20_001);
    // The same energy by the quadrature on DOP853's order-7 dense output.
    let mut dense_energy = 0.0;
    run(&m, &e, &cfg, &mut |step: &Step<'_>| {
        dense_energy +=
            crate::analysis::power_integral(step, step.t_old, step.t_new, |t| cfg.pto.c_pto(t));
        ControlFlow::Continue(())
    })
    .unwrap();
    // Both carry the integration's own error at rtol = atol = 1e-9 (~1e-8 relative).
    let rel = (meter.energy_j() - dense_energy).abs() / dense_energy;
    assert!(
        rel < 2e-7,
        "quartic {} vs dense {dense_energy}: {rel:e}",
        meter.energy_j()
    );
    // At tighter tolerances they converge to the same value.
    let tight = cfg.with_integrator(Integrator::dop853(1e-12, 1e-12));
    let mut fine = PowerMeter::new(tight.pto);
    let mut fine_dense = 0.0;
    let mut dense = |step: &Step<'_>| {
        fine_dense +=
            crate::analysis::power_integral(step, step.t_old, step.t_new, |t| tight.pto.c_pto(t));
        ControlFlow::Continue(())
    };
    run(&m, &e, &tight, &mut (&mut fine, &mut dense)).unwrap();
    let rel = (fine.energy_j() - fine_dense).abs() / fine_dense;
    assert!(
        rel < 2e-9,
        "1e-12: quartic {} vs dense {fine_dense}: {rel:e}",
        fine.energy_j()
    );
    let mean = sum / 20.0;
    assert!(
        (meter.mean_w() - mean).abs() < 1e-5 * mean,
        "{} vs {mean}",
        meter.mean_w()
    );
    assert!((meter.energy_j() - sum).abs() < 1e-5 * sum);
    // The extreme search finds the maximum at least as high as the grid's, and close.
    assert!(
        meter.max_w() >= max * (1.0 - 1e-12),
        "{} vs {max}",
        meter.max_w()
    );
    assert!(
        meter.max_w() - max < 1e-6 * max,
        "{} vs {max}",
        meter.max_w()
    );
    assert!(meter.t_max() > 0.0 && meter.t_max() <= 20.0);
}

#[test]
fn errors_carry_time_and_state() {
    let (m, e, cfg) = damped_case();
    let mut opts = Options::with_tolerances(1e-9, 1e-9);
    opts.max_steps = 50;
    let err = run(
        &m,
        &e,
        &cfg.with_integrator(Integrator::Dop853(opts)),
        &mut NoObserver,
    )
    .unwrap_err();
    assert!(matches!(err, IntegrateError::StepBudgetExceeded { .. }));
    let t = err.time().unwrap();
    assert!(t > 0.0 && t < 20.0);
    assert!(err.state().unwrap().iter().all(|x| x.is_finite()));
}
