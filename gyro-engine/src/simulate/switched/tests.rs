//! Latching and declutching: the switches against instants known in closed form and
//! against a run at a much finer tolerance, the energy balance of a latched run, both
//! integrators, the observers' view of a chain of segments.

use std::f64::consts::PI;

use super::*;
use crate::analysis::power::gauss_legendre_8;
use crate::excitation::Harmonic;
use crate::integrate::GridSampler;
use crate::model::PlatformMotion;
use crate::pto::PtoLaw;

/// `I ε̈ = f(t) − (c_f + c) ε̇ − s ε`, with f the excitation's pitch acceleration: the shape
/// of the generated equations, with a closed-form free response.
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

const DOP853_TIGHT: f64 = 1e-12;

fn integrators() -> [Integrator; 2] {
    [
        Integrator::dop853(DOP853_TIGHT, DOP853_TIGHT),
        Integrator::Rk4 { step: 1e-3 },
    ]
}

/// The steps a run showed, and the PTO each was shown under.
#[derive(Default)]
struct Steps {
    spans: Vec<(f64, f64, bool)>,
    held_rates: Vec<f64>,
    current: Option<Pto>,
}

impl Observer for Steps {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        self.spans.push((step.t_old, step.t_new, step.last));
        if let Some(Pto {
            control: Control::Latching { latched: true, .. },
            ..
        }) = self.current
        {
            self.held_rates.extend([
                step.y_old[1],
                step.y_new[1],
                step.dense(step.t_old + 0.3 * step.h())[1],
            ]);
        }
        ControlFlow::Continue(())
    }
}

impl FollowsPto for Steps {
    fn set_pto(&mut self, pto: Pto) {
        self.current = Some(pto);
    }
}

/// Claim (closed form): the free response of `ε̈ + 2ζω ε̇ + ω² ε = 0` from rest at ε₀ is
/// `ε̇ = −ε₀ (ω²/ω_d) e^{−ζωτ} sin ω_d τ`, zero at `τ = kπ/ω_d`. A latched run from rest
/// therefore latches at `π/ω_d`, releases at rest `T_L` later, latches again `π/ω_d` after
/// that: latch k at `kπ/ω_d + (k−1) T_L`, release k at `kπ/ω_d + k T_L`.
#[test]
fn latching_switches_at_the_closed_form_instants() {
    let (omega, zeta, hold): (f64, f64, f64) = (2.0, 0.05, 0.7);
    let model = Oscillator {
        inertia: 1.0,
        friction: 0.0,
        spring: omega * omega,
    };
    let still = Harmonic::new([0.0; 3], 5.0).unwrap();
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    let pto = Pto::new(
        PtoLaw::Constant(2.0 * zeta * omega),
        Control::Latching {
            hold,
            latched: false,
        },
    );
    for integrator in integrators() {
        let cfg = RunConfig::new(12.0, pto)
            .with_initial_state([0.1, 0.0])
            .with_integrator(integrator);
        let mut steps = Steps::default();
        let out = run_switched(&model, &still, &cfg, &mut steps).unwrap();
        assert!(out.switches.len() >= 6, "{:?}", out.switches);
        let mut worst = 0.0f64;
        for (i, s) in out.switches.iter().enumerate() {
            let k = (i / 2 + 1) as f64;
            let (want, kind) = if i % 2 == 0 {
                (k * PI / omega_d + (k - 1.0) * hold, SwitchKind::Latch)
            } else {
                (k * (PI / omega_d + hold), SwitchKind::Release)
            };
            assert_eq!(s.kind, kind);
            worst = worst.max((s.t - want).abs());
            // Each switch is a step boundary: no step straddles it.
            assert!(steps.spans.iter().any(|&(_, b, _)| b == s.t));
            assert!(steps.spans.iter().all(|&(a, b, _)| !(a < s.t && s.t < b)));
        }
        // Ours: DOP853 at 1e-12 and RK4 at 1 ms both within 1e-9 s of the closed form.
        assert!(worst < 1e-9, "{}: worst {worst:e}", integrator.name());
        // While latched ε̇ is zero, at the step ends and inside.
        assert!(!steps.held_rates.is_empty());
        assert!(steps.held_rates.iter().all(|&r| r == 0.0));
        // Only the run's last step is `last`, and it ends the run.
        let lasts: Vec<_> = steps.spans.iter().filter(|s| s.2).collect();
        assert_eq!(lasts.len(), 1);
        assert_eq!(steps.spans.last().unwrap().1, 12.0);
        assert_eq!(out.outcome.t, 12.0);
        eprintln!(
            "{}: {} switches, worst {worst:.2e} s, {} steps",
            integrator.name(),
            out.switches.len(),
            out.outcome.stats.accepted
        );
    }
}

/// A forced oscillator, a latched or declutched run, a reference at 1e-14.
fn forced() -> (Oscillator, Harmonic) {
    (
        Oscillator {
            inertia: 2.0,
            friction: 0.3,
            spring: 3.0,
        },
        Harmonic::from_degrees([0.0, 20.0, 0.0], 4.0).unwrap(),
    )
}

fn switches_of(control: Control, integrator: Integrator) -> Vec<Switch> {
    let (model, waves) = forced();
    let cfg =
        RunConfig::new(40.0, Pto::new(PtoLaw::Constant(1.5), control)).with_integrator(integrator);
    run_switched(&model, &waves, &cfg, &mut ())
        .unwrap()
        .switches
}

/// Forced, latching and declutching: the switching instants of DOP853 at 1e-12 and of
/// RK4 at 1 ms agree with DOP853 at 1e-14 to 1e-9 s, switch for switch.
#[test]
fn forced_switches_agree_with_a_much_finer_run() {
    let laws = [
        Control::Latching {
            hold: 0.4,
            latched: false,
        },
        Control::Declutching {
            duration: 0.5,
            declutched: false,
        },
    ];
    for control in laws {
        let reference = switches_of(control, Integrator::dop853(1e-14, 1e-14));
        assert!(
            reference.len() > 30,
            "{}: {}",
            control.name(),
            reference.len()
        );
        for integrator in integrators() {
            let got = switches_of(control, integrator);
            assert_eq!(got.len(), reference.len(), "{}", control.name());
            let worst = got
                .iter()
                .zip(&reference)
                .map(|(a, b)| {
                    assert_eq!(a.kind, b.kind);
                    (a.t - b.t).abs()
                })
                .fold(0.0, f64::max);
            eprintln!(
                "{} {}: {} switches, worst {worst:.2e} s",
                control.name(),
                integrator.name(),
                got.len()
            );
            assert!(
                worst < 1e-9,
                "{} {}: {worst:e}",
                control.name(),
                integrator.name()
            );
        }
    }
}

/// The work of the forcing `∫ f ε̇ dt` and the friction's `∫ c_f ε̇² dt`, by 8-point
/// Gauss–Legendre on each step's dense output.
struct Work<'a> {
    waves: &'a Harmonic,
    friction: f64,
    forcing_j: f64,
    friction_j: f64,
}

impl Observer for Work<'_> {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        let (a, b) = (step.t_old, step.t_new);
        self.forcing_j +=
            gauss_legendre_8(|t| self.waves.motion(t).accel[1] * step.dense(t)[1], a, b);
        self.friction_j += gauss_legendre_8(|t| self.friction * step.dense(t)[1].powi(2), a, b);
        ControlFlow::Continue(())
    }
}

impl FollowsPto for Work<'_> {}

/// The energy balance `W_forcing = ΔE + D_friction + E_PTO`, `E = ½ I ε̇² + ½ s ε²`, of a
/// latched and of a declutched run, E_PTO the power meter's (which follows the mode: zero
/// while declutched; while latched ε̇ = 0 and nothing works). Claim: it closes to 1e-6
/// relative (issue 16); ours, with both integrators, to < 1e-9.
#[test]
fn energy_balance_of_latched_and_declutched_runs_closes() {
    let (model, waves) = forced();
    for control in [
        Control::Latching {
            hold: 0.4,
            latched: false,
        },
        Control::Declutching {
            duration: 0.5,
            declutched: false,
        },
    ] {
        for integrator in integrators() {
            let pto = Pto::new(PtoLaw::Constant(1.5), control);
            let cfg = RunConfig::new(40.0, pto)
                .with_initial_state([0.05, 0.0])
                .with_integrator(integrator);
            let mut meter = PowerMeter::new(pto);
            let mut work = Work {
                waves: &waves,
                friction: model.friction,
                forcing_j: 0.0,
                friction_j: 0.0,
            };
            let out = run_switched(&model, &waves, &cfg, &mut (&mut meter, &mut work)).unwrap();
            let energy =
                |y: State| 0.5 * model.inertia * y[1] * y[1] + 0.5 * model.spring * y[0] * y[0];
            let delta = energy(out.outcome.y) - energy(cfg.y0);
            let residual = work.forcing_j - delta - work.friction_j - meter.energy_j();
            let rel = residual.abs() / work.forcing_j.abs();
            eprintln!(
                "{} {}: W {:.6} J, ΔE {:.3e}, D_f {:.6}, E_PTO {:.6}, residual {rel:.2e}",
                control.name(),
                integrator.name(),
                work.forcing_j,
                delta,
                work.friction_j,
                meter.energy_j()
            );
            assert!(meter.energy_j() > 0.1 * work.forcing_j);
            assert!(
                rel < 1e-9,
                "{} {}: {rel:e}",
                control.name(),
                integrator.name()
            );
        }
    }
}

/// Declutched, the PTO takes nothing: the meter's energy equals the damper's `∫ c ε̇² dt`
/// over the engaged segments only, which the metrics also report.
#[test]
fn declutched_segments_absorb_nothing() {
    let (model, waves) = forced();
    let control = Control::Declutching {
        duration: 0.5,
        declutched: false,
    };
    let pto = Pto::new(PtoLaw::Constant(1.5), control);
    let cfg = RunConfig::new(20.0, pto).with_integrator(Integrator::dop853(1e-11, 1e-11));
    struct Engaged {
        current: Pto,
        energy: f64,
        declutched_span: f64,
    }
    impl Observer for Engaged {
        fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
            match self.current.control {
                Control::Declutching {
                    declutched: true, ..
                } => {
                    self.declutched_span += step.h();
                }
                _ => {
                    self.energy += gauss_legendre_8(
                        |t| 1.5 * step.dense(t)[1].powi(2),
                        step.t_old,
                        step.t_new,
                    );
                }
            }
            ControlFlow::Continue(())
        }
    }
    impl FollowsPto for Engaged {
        fn set_pto(&mut self, pto: Pto) {
            self.current = pto;
        }
    }
    let mut engaged = Engaged {
        current: pto,
        energy: 0.0,
        declutched_span: 0.0,
    };
    let mut meter = PowerMeter::new(pto);
    let mut metrics = PtoMeter::new(pto);
    let out = run_switched(
        &model,
        &waves,
        &cfg,
        &mut (&mut meter, &mut metrics, &mut engaged),
    )
    .unwrap();
    let n_declutch = out
        .switches
        .iter()
        .filter(|s| s.kind == SwitchKind::Declutch)
        .count();
    // Two stops per forcing period: 10 in 20 s at T = 4 s.
    assert!(n_declutch >= 9, "{n_declutch}");
    // Every declutch lasts T_D (the last may be cut by the run's end).
    assert!((engaged.declutched_span - 0.5 * n_declutch as f64).abs() < 0.5 + 1e-9);
    assert!(engaged.declutched_span > 0.5 * (n_declutch - 1) as f64 - 1e-9);
    let rel = (meter.energy_j() - engaged.energy).abs() / engaged.energy;
    assert!(rel < 1e-12, "{rel:e}");
    let m = metrics.metrics();
    assert_eq!(m.law, "declutching");
    assert!((m.mean_power_w - meter.mean_w()).abs() < 1e-9 * meter.mean_w());
}

/// A grid sampler across the segments gives every row once, in order; a law that does
/// not switch runs as one segment, equal to `simulate::run`; and `simulate::run` refuses
/// a switching law.
#[test]
fn the_chain_looks_like_one_run() {
    let (model, waves) = forced();
    let control = Control::Latching {
        hold: 0.4,
        latched: false,
    };
    let cfg = RunConfig::new(10.0, Pto::new(PtoLaw::Constant(1.5), control));
    let mut times = Vec::new();
    let mut grid = GridSampler::new(0.05, |t, _y: [f64; 2]| {
        times.push(t);
        ControlFlow::Continue(())
    });
    run_switched(&model, &waves, &cfg, &mut grid).unwrap();
    assert_eq!(times.len(), 201);
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(*times.last().unwrap(), 10.0);

    assert!(matches!(
        super::super::run(&model, &waves, &cfg, &mut ()),
        Err(IntegrateError::InvalidArgument(m)) if m.contains("latching")
    ));

    let damper = RunConfig::new(10.0, PtoLaw::Constant(1.5));
    let one = run_switched(&model, &waves, &damper, &mut ()).unwrap();
    let plain = super::super::run(&model, &waves, &damper, &mut ()).unwrap();
    assert!(one.switches.is_empty());
    assert_eq!(one.outcome.y, plain.y);
}

/// Claim: on the linear model under pitch, `I ε̈ + (R + c) ε̇ + s ε = F cos ωt`, the
/// steady power `½ c |F|² / ((R + c)² + X²)` is largest at c* = √(R² + X²) (the
/// optimiser's test); perturb-and-observe with a fixed step Δc climbs to it and then
/// cycles among the grid values next to it. Ours: from c = 3000 with Δc = 100 and windows
/// of two forcing periods, the last 30 windows' c_PTO all lie within 3 Δc of c* and their
/// mean within Δc, with DOP853 and RK4.
#[test]
fn mppt_on_the_linear_model_converges_near_the_optimal_damping() {
    use crate::pto::law_tests::{Oscillator, linear_model};
    use std::f64::consts::TAU;
    let model = linear_model();
    let osc = Oscillator::of(&model);
    let period = 5.0;
    let c_star = osc.resistance.hypot(osc.reactance(TAU / period));
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], period).unwrap();
    let step = 100.0;
    let window = 2.0 * period;
    let control = Control::Mppt {
        window,
        step,
        shrink: 1.0,
    };
    for integrator in [
        Integrator::dop853(1e-9, 1e-9),
        Integrator::Rk4 { step: 1e-3 },
    ] {
        let cfg = RunConfig::new(80.0 * window, Pto::new(PtoLaw::Constant(3000.0), control))
            .with_integrator(integrator);
        let mut meter = PowerMeter::new(cfg.pto);
        let mut steps = Steps::default();
        let out = run_switched(&model, &waves, &cfg, &mut (&mut meter, &mut steps)).unwrap();
        let w = &out.windows;
        assert_eq!(w.len(), 80);
        // Each window starts where the last ended, a step of c_PTO apart.
        for pair in w.windows(2) {
            assert!((pair[1].t - pair[0].t - window).abs() < 1e-9);
            assert!(((pair[1].c_pto - pair[0].c_pto).abs() - step).abs() < 1e-9);
        }
        let tail = &w[50..];
        let mean = tail.iter().map(|x| x.c_pto).sum::<f64>() / tail.len() as f64;
        let worst = tail
            .iter()
            .map(|x| (x.c_pto - c_star).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{}: c* = {c_star:.2}, last 30 windows' mean c {mean:.2} ({:+.2e}), worst |c − c*| {worst:.1}, last {:?}",
            integrator.name(),
            mean / c_star - 1.0,
            w.last().unwrap()
        );
        assert!(worst <= 3.0 * step, "{worst}");
        assert!((mean - c_star).abs() < step, "{mean} vs {c_star}");
        // The observers saw the run as one: the meter over all windows.
        assert!(meter.mean_w() > 0.0);
        assert_eq!(steps.spans.last().unwrap().1, cfg.t_end);
    }
}

/// The shrinking step (issue 16's "MPPT with a shrinking step"): the same climb with
/// Δc = 400 halved at each reversal stops cycling and settles on c*: after 60 windows
/// the c_PTO of the last 10 is within 0.5 % of c* = √(R² + X²), each step of c_PTO is
/// the previous one's or half of it, and the last is below 1 N m s/rad.
#[test]
fn mppt_with_a_shrinking_step_settles_on_the_optimal_damping() {
    use crate::pto::law_tests::{Oscillator, linear_model};
    use std::f64::consts::TAU;
    let model = linear_model();
    let osc = Oscillator::of(&model);
    let period = 5.0;
    let c_star = osc.resistance.hypot(osc.reactance(TAU / period));
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], period).unwrap();
    let window = 2.0 * period;
    let control = Control::Mppt {
        window,
        step: 400.0,
        shrink: 0.5,
    };
    let cfg = RunConfig::new(60.0 * window, Pto::new(PtoLaw::Constant(3000.0), control));
    let out = run_switched(&model, &waves, &cfg, &mut NoObserver).unwrap();
    let w = &out.windows;
    assert_eq!(w.len(), 60);
    let steps: Vec<f64> = w
        .windows(2)
        .map(|p| (p[1].c_pto - p[0].c_pto).abs())
        .collect();
    for pair in steps.windows(2) {
        let ratio = pair[1] / pair[0];
        assert!(
            (ratio - 1.0).abs() < 1e-9 || (ratio - 0.5).abs() < 1e-9,
            "{steps:?}"
        );
    }
    assert!(*steps.last().unwrap() < 1.0, "{steps:?}");
    for x in &w[50..] {
        assert!(
            (x.c_pto / c_star - 1.0).abs() < 5e-3,
            "{x:?} vs c* = {c_star}"
        );
    }
    eprintln!("c* = {c_star:.2}, last window {:?}", w.last().unwrap());
}
