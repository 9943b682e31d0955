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
        sea: Vec::new(),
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

/// A synthetic bistable gyro: `I ε̈ = g(ε) f(t) − (c_f + c) ε̇` with the gain
/// `g = 1 + ½ tanh(ε / w)` (1.5 on the side ε > 0, 0.5 on the other, switching over
/// w = 0.002 rad) and f the pitch acceleration of the forcing. Started with a small rate,
/// the gyro stays on the side of its ε0 (its steady swing is a few hundredths of a
/// radian), so the two attractors' basins are the halves ε0 > 0 and ε0 < 0 of the
/// census's box, and the fractions are the shares of its initial states on each side.
struct Bistable {
    inertia: f64,
    friction: f64,
}

const SIDE_WIDTH: f64 = 0.002;

impl crate::model::EquationOfMotion for Bistable {
    fn name(&self) -> &'static str {
        "bistable"
    }
    fn eps_ddot(&self, eps: f64, eps_dot: f64, m: &crate::model::PlatformMotion, c: f64) -> f64 {
        let gain = 1.0 + 0.5 * (eps / SIDE_WIDTH).tanh();
        (gain * m.accel[1] - (self.friction + c) * eps_dot) / self.inertia
    }
}

impl OneCoordinate for Bistable {
    fn run_coordinate<E, O>(
        &self,
        excitation: &E,
        cfg: &RunConfig,
        observer: &mut O,
    ) -> Result<crate::integrate::Outcome, crate::integrate::IntegrateError>
    where
        E: crate::excitation::Excitation + ?Sized,
        O: crate::integrate::Observer,
    {
        simulate::run(self, excitation, cfg, observer)
    }
}

/// `basin-weighted` at 0.3 Hz is Σ fraction × power with the census's fractions: on the
/// synthetic bistable case the census finds the two attractors with the fractions of the
/// initial states on each side (known from the states alone), each with the power of
/// the linear steady state, `P = ½ c g² F² / ((c_f + c)² + (ωI)²)`, F = θ_a ω² the
/// forcing's amplitude.
#[test]
fn basin_weighted_uses_the_census_fractions_on_a_bistable_case() {
    let model = Bistable {
        inertia: 1.0,
        friction: 0.5,
    };
    let period = 1.0 / 0.3;
    let pitch = 0.5f64.to_radians();
    let excitation = Harmonic::new([0.0, pitch, 0.0], period).unwrap();
    let opts = AttractorOptions {
        samples: 40,
        seed: 3,
        eps0_range: (-3.0, 2.0),
        eps_dot0_range: (-0.01, 0.01),
        regime: RegimeOptions {
            transient_periods: 40,
            window_periods: 16,
            lyapunov_periods: 0,
            ..RegimeOptions::default()
        },
    };
    let states = crate::studies::attractors::quasi_random_states(&opts);
    // No start near the boundary: each side is its basin. (The steady swing of ε is
    // g F/(ω |Z|) ≤ 0.010 rad, the drift of the transient ≤ (|ε̇0| + g F/|Z|)/(c_f + c)
    // ≤ 0.020 rad: a start 0.06 rad from the boundary stays 0.03 rad = 15 w away.)
    assert!(states.iter().all(|s| s[0].abs() > 0.06), "{states:?}");
    let upper = states.iter().filter(|s| s[0] > 0.0).count() as f64 / states.len() as f64;
    let c = 1.0;
    let (weighted, each) = basin_weighted_power(&model, None, &excitation, c, &opts).unwrap();
    let omega = TAU / period;
    let force = pitch * omega * omega;
    let power = |g: f64| {
        0.5 * c * (g * force).powi(2)
            / ((model.friction + c).powi(2) + (omega * model.inertia).powi(2))
    };
    eprintln!("upper fraction {upper}, census {each:?}, weighted {weighted} W");
    assert_eq!(each.len(), 2, "{each:?}");
    // By decreasing fraction; which side is larger follows from the states.
    let (big, small) = if upper >= 0.5 { (1.5, 0.5) } else { (0.5, 1.5) };
    let f_big = upper.max(1.0 - upper);
    assert_eq!(each[0][0], f_big);
    assert_eq!(each[1][0], 1.0 - f_big);
    for (got, g) in [(each[0][1], big), (each[1][1], small)] {
        assert!((got / power(g) - 1.0).abs() < 1e-6, "{got} vs {}", power(g));
    }
    let want = f_big * power(big) + (1.0 - f_big) * power(small);
    assert!((weighted / want - 1.0).abs() < 1e-6, "{weighted} vs {want}");
}

/// On the linear model (one attractor: its basin is the whole box) `basin-weighted`
/// is the mean power and finds the same analytical optimum c* = √(R² + X²) to 1 %, and
/// the optimum's objective equals a census's Σ fraction × power at that point.
#[test]
fn basin_weighted_on_the_linear_model_finds_the_optimal_damping() {
    let osc = Oscillator::of(&linear_model());
    let omega = TAU / 5.0;
    let c_star = osc.resistance.hypot(osc.reactance(omega));
    let mut case = linear_case(Control::Damper);
    case.objective = Objective::BasinWeighted {
        samples: 6,
        seed: 0,
    };
    let bounds = [Bound {
        variable: Variable::CPto,
        lo: 500.0,
        hi: 20000.0,
    }];
    let options = OptimizeOptions {
        tolerance: 1e-8,
        ..OptimizeOptions::default()
    };
    let r = optimize(&case, &bounds, None, &options).unwrap();
    let c = r.optimum[0];
    eprintln!(
        "basin-weighted: c* = {c_star}, found {c} ({:+e}), {} W, {} evaluations",
        c / c_star - 1.0,
        r.mean_power_w,
        r.evaluations.len()
    );
    assert!((c / c_star - 1.0).abs() < 0.01, "{c} vs {c_star}");
    let best = r
        .evaluations
        .iter()
        .find(|e| e.x == r.optimum)
        .expect("the optimum is an evaluation");
    let basins = best.attractors.as_ref().unwrap();
    assert_eq!(basins.len(), 1, "{basins:?}");
    assert_eq!(basins[0][0], 1.0);
    let census = crate::studies::attractors::attractors(
        &linear_model(),
        None,
        &case.excitation,
        c,
        &case.census_options(),
        &(),
    )
    .unwrap();
    let direct: f64 = census
        .attractors
        .iter()
        .map(|a| a.basin_fraction * a.mean_power_w)
        .sum();
    assert_eq!(r.mean_power_w, direct);
}

/// A sea of two cases on the linear model. Claim: its weighted power is
/// `P(c) = Σ p_i ½ c |F_i|² / ((R + c)² + X_i²)` (each case's steady power, §1.1), whose
/// maximum we locate on the formula by golden section; `optimize` over the sea finds it
/// to 1 %, and the sea's objective is the weighted mean of the cases' own objectives.
#[test]
fn a_weighted_sea_finds_the_probability_weighted_optimum() {
    let osc = Oscillator::of(&linear_model());
    let cases = [(5.0, 8.0, 0.7), (8.0, 5.0, 0.3)];
    let sea: Vec<SeaState> = cases
        .iter()
        .map(|&(period, deg, p)| SeaState {
            excitation: Harmonic::from_degrees([0.0, deg, 0.0], period).unwrap(),
            probability: p,
        })
        .collect();
    let analytic = |c: f64| {
        cases
            .iter()
            .map(|&(period, deg, p)| {
                let omega = TAU / period;
                let f = osc.torque_amplitude(f64::to_radians(deg), omega);
                let x = osc.reactance(omega);
                p * 0.5 * c * f * f / ((osc.resistance + c).powi(2) + x * x)
            })
            .sum::<f64>()
    };
    // Golden section on the formula (unimodal in c > 0).
    let (mut a, mut b) = (500.0f64, 20000.0f64);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if analytic(x1) < analytic(x2) {
            a = x1;
        } else {
            b = x2;
        }
    }
    let c_opt = 0.5 * (a + b);
    let case = OptimizeCase {
        sea: sea.clone(),
        transient_periods: 20,
        window_periods: 4,
        ..linear_case(Control::Damper)
    };
    let bounds = [Bound {
        variable: Variable::CPto,
        lo: 500.0,
        hi: 20000.0,
    }];
    let r = optimize(&case, &bounds, None, &OptimizeOptions::default()).unwrap();
    let c = r.optimum[0];
    eprintln!(
        "sea: analytical optimum {c_opt:.2} ({:.2} W), found {c:.2} ({:+.2e}), {:.2} W, {} evaluations",
        analytic(c_opt),
        c / c_opt - 1.0,
        r.mean_power_w,
        r.evaluations.len()
    );
    assert!((c / c_opt - 1.0).abs() < 0.01, "{c} vs {c_opt}");
    assert!((r.mean_power_w / analytic(c_opt) - 1.0).abs() < 1e-3);
    // The sea's objective is Σ p_i P_i over the cases' own.
    let each: f64 = sea
        .iter()
        .map(|s| {
            let one = OptimizeCase {
                excitation: s.excitation.clone(),
                sea: Vec::new(),
                ..case.clone()
            };
            s.probability * one.mean_power(&bounds, &[c]).unwrap()
        })
        .sum();
    let whole = case.mean_power(&bounds, &[c]).unwrap();
    assert!((whole / each - 1.0).abs() < 1e-14, "{whole} vs {each}");
}

/// `latch_hold` reaches the latching law: an evaluation is the run of that hold time.
#[test]
fn the_latch_hold_variable_sets_the_laws_hold_time() {
    let case = OptimizeCase {
        kind: ModelKind::Full,
        pto: Pto::new(
            PtoLaw::Constant(20000.0),
            Control::Latching {
                hold: 1.0,
                latched: false,
            },
        ),
        transient_periods: 4,
        window_periods: 4,
        ..linear_case(Control::Damper)
    };
    let bounds = [Bound {
        variable: Variable::LatchHold,
        lo: 0.05,
        hi: 2.0,
    }];
    let direct = |hold: f64| {
        let fixed = OptimizeCase {
            pto: Pto::new(
                PtoLaw::Constant(20000.0),
                Control::Latching {
                    hold,
                    latched: false,
                },
            ),
            ..case.clone()
        };
        fixed.mean_power(&[], &[]).unwrap()
    };
    let (p1, p2) = (
        case.mean_power(&bounds, &[0.1]).unwrap(),
        case.mean_power(&bounds, &[0.8]).unwrap(),
    );
    eprintln!("latch hold 0.1 s: {p1} W, 0.8 s: {p2} W");
    assert_eq!(p1, direct(0.1));
    assert_eq!(p2, direct(0.8));
    assert!((p1 / p2 - 1.0).abs() > 1e-3);
}

/// A point whose run grows without bound (a negative spring stronger than the damping,
/// here k = −1500 N m/rad with c = 0) has no finite mean power: the state reaches 1e200
/// and the reactive power −k ε ε̇ overflows. Claim: such an evaluation is a failed run,
/// not a cost the simplex compares (a non-finite cost once stopped argmin's Nelder–Mead
/// with "unreachable point", and the evaluations were lost), and the search ends normally;
/// a start without a finite power is refused.
#[test]
fn an_evaluation_without_a_finite_power_is_a_failed_run() {
    let case = OptimizeCase {
        transient_periods: 200,
        window_periods: 4,
        ..linear_case(Control::Damper.with_stiffness(0.0))
    };
    let bounds = [
        Bound {
            variable: Variable::CPto,
            lo: 0.0,
            hi: 20000.0,
        },
        Bound {
            variable: Variable::KPto,
            lo: -6000.0,
            hi: 0.0,
        },
    ];
    let diverging = [0.0, -1500.0];
    let p = case.mean_power(&bounds, &diverging).unwrap();
    assert!(!p.is_finite(), "{p}");
    // The initial simplex's k vertex is a quarter of the range from the start's k = 0.
    let r = optimize(
        &case,
        &bounds,
        Some(&[0.0, 0.0]),
        &OptimizeOptions::default(),
    )
    .unwrap();
    assert_eq!(r.failed, None);
    let e = r.evaluations.iter().find(|e| e.x == diverging).unwrap();
    assert_eq!(e.mean_power_w, None);
    assert!(
        e.error.as_deref().unwrap().starts_with("mean power"),
        "{e:?}"
    );
    assert!(r.mean_power_w.is_finite() && r.mean_power_w > 0.0, "{r:?}");
    let err = optimize(
        &case,
        &bounds,
        Some(&diverging),
        &OptimizeOptions::default(),
    );
    assert!(
        matches!(&err, Err(StudyError::Optimize(m)) if m.contains("starting point")),
        "{err:?}"
    );
}

/// The `seeds` objective on the linear model. Claim: the linear model's response to a sum
/// of harmonics is the sum of the responses, so a record's mean power over a window long
/// against 1/Δω is the sum of the components' steady powers
/// `Σ_k ½ c F_k² / ((R + c)² + X_k²)` (F_k, X_k at ω_k; the cross terms average out, to
/// a few per cent over 100 peak periods); the objective is mean − κ·std of the records'
/// powers, each record the run of its own seed.
#[test]
fn the_seeds_objective_is_the_records_mean_less_kappa_spreads() {
    use crate::excitation::{Irregular, Jonswap};
    let osc = Oscillator::of(&linear_model());
    let spectrum = Jonswap {
        hs: 8f64.to_radians(),
        tp: 5.0,
        components: 50,
        seed: 7,
        ..Jonswap::default()
    };
    let objective = |seeds, kappa| Objective::Seeds {
        spectrum,
        seeds,
        kappa,
    };
    let case = OptimizeCase {
        transient_periods: 20,
        window_periods: 100,
        objective: objective(3, 1.5),
        ..linear_case(Control::Damper)
    };
    let bounds = [Bound {
        variable: Variable::CPto,
        lo: 500.0,
        hi: 20000.0,
    }];
    let c = 5000.0;
    let (value, powers) = case.seeds_power(&bounds, &[c]).unwrap();
    assert_eq!(powers.len(), 3);
    for (i, &p) in powers.iter().enumerate() {
        let record = Irregular::jonswap(Jonswap {
            seed: 7 + i as u64,
            ..spectrum
        })
        .unwrap();
        let sum: f64 = record
            .components()
            .map(|(w, a, _)| {
                let f = osc.torque_amplitude(a, w);
                let x = osc.reactance(w);
                0.5 * c * f * f / ((osc.resistance + c).powi(2) + x * x)
            })
            .sum();
        eprintln!("seed {}: {p:.2} W, components' sum {sum:.2} W", 7 + i);
        assert!((p / sum - 1.0).abs() < 0.03, "{p} vs {sum}");
        // Each record is its own seed's run.
        let alone = OptimizeCase {
            objective: Objective::Seeds {
                spectrum: Jonswap {
                    seed: 7 + i as u64,
                    ..spectrum
                },
                seeds: 1,
                kappa: 1.5,
            },
            ..case.clone()
        };
        assert_eq!(alone.seeds_power(&bounds, &[c]).unwrap().1, [p]);
    }
    let mean = powers.iter().sum::<f64>() / 3.0;
    let std = (powers.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    assert!(std > 0.0);
    assert!((value - (mean - 1.5 * std)).abs() <= 1e-9 * mean);
    assert_eq!(case.objective_power(&bounds, &[c]).unwrap(), value);
}

/// A plateau: the full model at 4°, T = 5 s absorbs a few watts from rest for every
/// c_PTO near the middle of [0, 20,000] (the gyro hardly moves), so Nelder–Mead from the
/// middle stalls there. Claim (docs/design-study.md: the best constant damping at 4°,
/// T = 5 s is 4.02 kW at c_PTO = 2,331, from the slow ramp's start): a scan of the middle
/// and 8 Halton points starts the search in the optimum's region and finds > 3.5 kW; the
/// scan's points are the first evaluations, the middle first.
#[test]
fn a_scan_starts_the_search_off_a_plateau() {
    let case = OptimizeCase {
        kind: ModelKind::Full,
        excitation: Harmonic::from_degrees([0.0, 4.0, 0.0], 5.0).unwrap(),
        transient_periods: 30,
        window_periods: 12,
        integrator: Integrator::dop853(1e-9, 1e-9),
        ..linear_case(Control::Damper)
    };
    let bounds = [Bound {
        variable: Variable::CPto,
        lo: 0.0,
        hi: 20000.0,
    }];
    let opts = |scan| OptimizeOptions {
        max_iters: 30,
        scan,
        ..OptimizeOptions::default()
    };
    let plain = optimize(&case, &bounds, None, &opts(0)).unwrap();
    let scanned = optimize(&case, &bounds, None, &opts(8)).unwrap();
    eprintln!(
        "from the middle: {:.1} W at {:.0}; scanned: {:.1} W at {:.0} from {:.0}",
        plain.mean_power_w,
        plain.optimum[0],
        scanned.mean_power_w,
        scanned.optimum[0],
        scanned.start[0]
    );
    assert!(plain.mean_power_w < 100.0, "{}", plain.mean_power_w);
    assert!(scanned.mean_power_w > 3500.0, "{}", scanned.mean_power_w);
    let xs: Vec<f64> = scanned.evaluations[..9].iter().map(|e| e.x[0]).collect();
    assert_eq!(xs[..4], [10000.0, 5000.0, 15000.0, 2500.0]);
    // The start is the scan's best point, whose cost is −1 in units of its own power.
    let best = scanned.evaluations[..9]
        .iter()
        .max_by(|a, b| a.mean_power_w.unwrap().total_cmp(&b.mean_power_w.unwrap()))
        .unwrap();
    assert_eq!(scanned.start, best.x);
    assert_eq!(best.cost, -1.0);
}
