//! The optimiser against the linear model's analytical optima.

use std::f64::consts::TAU;

use super::*;
use crate::pto::Control;
use crate::pto::law_tests::{Oscillator, linear_model};

fn linear_case(control: Control) -> OptimizeCase {
    OptimizeCase {
        spec: Spec::default_spec(),
        origin: "default".to_owned(),
        kind: ModelKind::Linear,
        excitation: Harmonic::new([0.0, 8f64.to_radians(), 0.0], 5.0).unwrap(),
        pto: Pto::new(PtoLaw::Constant(0.0), control),
        transient_periods: 30,
        window_periods: 4,
        integrator: Integrator::dop853(1e-10, 1e-10),
        objective: Objective::MeanPower,
    }
}

#[test]
fn finds_the_linear_models_optimal_damping() {
    // Claim: the linear model under pitch alone is I ε̈ + (R + c) ε̇ + s ε = F cos ωt
    // (its coefficients read off the generated equation), whose steady power
    // P(c) = ½ c |F|² / ((R + c)² + X²), X = ω I − s/ω, is largest at c* = √(R² + X²).
    let osc = Oscillator::of(&linear_model());
    let omega = TAU / 5.0;
    let c_star = osc.resistance.hypot(osc.reactance(omega));
    let case = linear_case(Control::Damper);
    let bounds = [Bound {
        variable: Variable::CPto,
        lo: 500.0,
        hi: 20000.0,
    }];
    let r = optimize(&case, &bounds, None, &OptimizeOptions::default()).unwrap();
    let c = r.optimum[0];
    eprintln!(
        "c* = {c_star}, found {c} ({:+e}) after {} evaluations, {} iterations: {}",
        c / c_star - 1.0,
        r.evaluations.len(),
        r.iterations,
        r.termination
    );
    assert!((c / c_star - 1.0).abs() < 0.01, "{c} vs {c_star}");
    // Robustness: the optimum is a maximum, ± 5 % lowers the power.
    let rb = &r.robustness[0];
    for change in rb.change {
        assert!(change.unwrap() < 0.0, "{rb:?}");
    }
    assert!(
        r.evaluations
            .iter()
            .all(|e| e.x[0] >= 500.0 && e.x[0] <= 20000.0)
    );
    assert!(r.evaluations.len() > 5);
}

#[test]
fn finds_the_resonance_tuned_pair_with_a_spring() {
    // Claim: with τ = −c ε̇ − k ε the best pair is the conjugate one, c = R, k = ω X
    // (docs/pto.md §1), reaching |F|²/(8R).
    let osc = Oscillator::of(&linear_model());
    let omega = TAU / 5.0;
    let (c_star, k_star) = (osc.resistance, omega * osc.reactance(omega));
    let case = linear_case(Control::SpringDamper { stiffness: 0.0 });
    let bounds = [
        Bound {
            variable: Variable::CPto,
            lo: 500.0,
            hi: 10000.0,
        },
        Bound {
            variable: Variable::KPto,
            lo: 0.0,
            hi: 15000.0,
        },
    ];
    let r = optimize(&case, &bounds, None, &OptimizeOptions::default()).unwrap();
    let (c, k) = (r.optimum[0], r.optimum[1]);
    let f = osc.torque_amplitude(8f64.to_radians(), omega);
    let bound = f * f / (8.0 * osc.resistance);
    eprintln!(
        "(c, k)* = ({c_star}, {k_star}), found ({c}, {k}) after {} evaluations: {} W of {bound} W",
        r.evaluations.len(),
        r.mean_power_w
    );
    assert!((c / c_star - 1.0).abs() < 0.01, "{c} vs {c_star}");
    assert!((k / k_star - 1.0).abs() < 0.01, "{k} vs {k_star}");
    assert!((r.mean_power_w / bound - 1.0).abs() < 1e-3);
}

#[test]
fn spin_rate_goes_through_the_parametric_flavour() {
    // The linear model's wave torque is I_fx Ω θ̇: its power at fixed c grows as Ω².
    let case = linear_case(Control::Damper);
    let bounds = [
        Bound {
            variable: Variable::CPto,
            lo: 0.0,
            hi: 1e4,
        },
        Bound {
            variable: Variable::SpinRate,
            lo: 10.0,
            hi: 200.0,
        },
    ];
    let p = |omega: f64| case.mean_power(&bounds, &[4000.0, omega]).unwrap();
    let (p100, p200) = (p(100.0), p(200.0));
    assert!((p200 / p100 - 4.0).abs() < 1e-6, "{p100} {p200}");
    let scaled = [
        bounds[0],
        Bound {
            variable: Variable::InertiaScale,
            lo: 0.5,
            hi: 2.0,
        },
    ];
    // Doubling I_fx doubles the torque too (I_ζ holds the gimbal and pendulum as well).
    let q = |s: f64| case.mean_power(&scaled, &[4000.0, s]).unwrap();
    assert_ne!(q(1.0), q(2.0));
    assert_eq!(q(1.0), p100);
}

#[test]
fn the_margin_objective_keeps_the_optimum_delta_below_the_fold() {
    // At T = 5 s, 8° the full model's best constant damping (5,861 N m s/rad) lies 29 N m
    // s/rad below a fold at 5,890.05 (README, Fig. 13's bounding fold). With δ = 100 the
    // constraint is active: the robust optimum sits δ below the fold, the fold still the
    // nearest bifurcation, and the plain optimum's power is not reached.
    let case = OptimizeCase {
        kind: ModelKind::Full,
        excitation: Harmonic::new([0.0, 8f64.to_radians(), 0.0], 5.0).unwrap(),
        transient_periods: 60,
        window_periods: 24,
        integrator: Integrator::default(),
        objective: Objective::Margin { delta: 100.0 },
        ..linear_case(Control::Damper)
    };
    let bounds = [Bound {
        variable: Variable::CPto,
        lo: 5600.0,
        hi: 6000.0,
    }];
    let options = OptimizeOptions {
        tolerance: 1e-7,
        ..OptimizeOptions::default()
    };
    let r = optimize(&case, &bounds, Some(&[5700.0]), &options).unwrap();
    let (c, margin) = (r.optimum[0], r.margin.unwrap());
    eprintln!(
        "margin optimum c = {c}, margin {margin}, {} W, {} evaluations",
        r.mean_power_w,
        r.evaluations.len()
    );
    assert!(
        margin > 0.0 && (margin / 100.0 - 1.0).abs() < 1e-3,
        "{margin}"
    );
    assert!(
        ((c + margin) / 5890.05 - 1.0).abs() < 1e-4,
        "fold at {}",
        c + margin
    );
    let best = r.evaluations.iter().find(|e| e.x == r.optimum).unwrap();
    assert_eq!(best.bifurcation, Some("fold"));
    let plain = case.mean_power(&bounds, &[5861.0]).unwrap();
    assert!(r.mean_power_w < plain, "{} vs {plain}", r.mean_power_w);
}
