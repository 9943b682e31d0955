//! The studies under the Taylor method, which [`study_integrator`] picks for the
//! specialised full model with the damper, against the same studies under DOP853 (the
//! model seen through a view without series, [`WithoutSeries`]), at the studies' tolerance 1e-9. Stated
//! tolerances: the same branch counts and rotation; mean powers within 1e-6 relative;
//! ε̇ amplitudes within 1e-6 rad/s.

use std::f64::consts::TAU;

use super::{ChirpMapOptions, ChirpResponse, RegimeOptions, chirp_response, ramp_sweep, regime};
use crate::equations::{Equations, ModelKind};
use crate::excitation::{Direction, Excitation, Harmonic};
use crate::integrate::{IntegrateError, Observer, Outcome};
use crate::model::{EquationOfMotion, PlatformMotion};
use crate::simulate::{Integrator, OneCoordinate, RunConfig, run, study_integrator};
use model_spec::Spec;

fn full() -> Equations {
    Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap()
}

/// The same equations without their series: every study takes DOP853 with them (the
/// shooting and the Lyapunov exponent see the same equations as ever). Also for the
/// tests elsewhere whose reference trajectories are DOP853's.
pub(crate) struct WithoutSeries<'a>(pub &'a Equations);

impl EquationOfMotion for WithoutSeries<'_> {
    fn name(&self) -> &'static str {
        self.0.name()
    }

    fn eps_ddot(&self, eps: f64, eps_dot: f64, motion: &PlatformMotion, c_pto: f64) -> f64 {
        self.0.eps_ddot(eps, eps_dot, motion, c_pto)
    }
}

impl OneCoordinate for WithoutSeries<'_> {
    fn run_coordinate<E, O>(
        &self,
        excitation: &E,
        cfg: &RunConfig,
        observer: &mut O,
    ) -> Result<Outcome, IntegrateError>
    where
        E: Excitation + ?Sized,
        O: Observer,
    {
        assert!(matches!(cfg.integrator, Integrator::Dop853(_)));
        run(self, excitation, cfg, observer)
    }

    fn equation(&self) -> Option<&(dyn EquationOfMotion + Sync)> {
        Some(self)
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

#[test]
fn the_taylor_method_is_picked_only_where_there_are_series() {
    let model = full();
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
    let pick = |m: Option<&Equations>, tol: f64| study_integrator(m, &waves, tol, tol);
    assert!(matches!(pick(Some(&model), 1e-9), Integrator::Taylor(t) if t.rtol == 1e-9));
    assert!(matches!(pick(None, 1e-9), Integrator::Dop853(_)));
    let linear = Equations::new(&Spec::default_spec(), "default", ModelKind::Linear).unwrap();
    assert!(matches!(pick(Some(&linear), 1e-9), Integrator::Dop853(_)));
    // A tolerance the Taylor method refuses (≥ 1) stays with DOP853, which reports it.
    assert!(matches!(pick(Some(&model), 2.0), Integrator::Dop853(_)));
}

/// Steady regimes, 8° pitch: a rotating orbit (T = 5 s, c_PTO 4000: mean power 4e-10
/// relative and ε̇_a 1e-8 apart) and a four-branch oscillation (T = 8 s, c_PTO 2000);
/// a chaotic case (T = 2π, c_PTO 0) is chaotic under both, its numbers not comparable.
#[test]
fn regime_agrees_with_dop853() {
    let model = full();
    let opts = RegimeOptions {
        lyapunov_periods: 0,
        ..RegimeOptions::default()
    };
    let both = |period: f64, c: f64| {
        let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], period).unwrap();
        let t = regime(&model, None, &waves, c, &opts).unwrap();
        let d = regime(&WithoutSeries(&model), None, &waves, c, &opts).unwrap();
        (t, d)
    };
    for (period, c, branches) in [(5.0, 4000.0, 1), (8.0, 2000.0, 4)] {
        let (t, d) = both(period, c);
        assert_eq!(t.branches, Some(branches), "T {period}: {t:?}");
        assert_eq!(t.branches, d.branches, "T {period}");
        assert_eq!(t.branches_amplitude, d.branches_amplitude, "T {period}");
        assert_eq!(t.rotation, d.rotation, "T {period}");
        assert!(
            close(t.mean_power_w, d.mean_power_w, 1e-6),
            "T {period}: {t:?} vs {d:?}"
        );
        let (a, b) = (
            t.eps_dot_amplitude_max.unwrap(),
            d.eps_dot_amplitude_max.unwrap(),
        );
        assert!((a - b).abs() < 1e-6, "T {period}: ε̇_a {a} vs {b}");
    }
    let (t, d) = both(TAU, 0.0);
    assert!(t.chaotic && d.chaotic, "{t:?} vs {d:?}");
}

/// A slow ramp of c_PTO (the sweep-pto --ramp and power-map workload), T = 5 s, 8°,
/// 3000 → 6000 over 120 periods: every moving mean power within 1e-6 relative (it was
/// 9.8e-10), and the optimum.
#[test]
fn ramp_sweep_agrees_with_dop853() {
    let model = full();
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
    let opts = RegimeOptions::default();
    let t = ramp_sweep(&model, &waves, 3000.0, 6000.0, 120, &opts).unwrap();
    let d = ramp_sweep(&WithoutSeries(&model), &waves, 3000.0, 6000.0, 120, &opts).unwrap();
    assert_eq!(t.points.len(), d.points.len());
    let worst = t
        .points
        .iter()
        .zip(&d.points)
        .map(|(a, b)| (a.mean_power_w - b.mean_power_w).abs() / b.mean_power_w)
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst:e}");
    let (a, b) = (t.optimum.unwrap(), d.optimum.unwrap());
    assert!(close(a.mean_power_w, b.mean_power_w, 1e-6));
}

/// A chirp with the damper (the chirp-map workload, shortened to 2000 s): the same
/// windows, branch counts and rotation; the Taylor method's ε̇_a within 1e-7 of DOP853
/// at 1e-12 (it was 9.2e-9 off; DOP853 at 1e-9 was 2.0e-6 off), and within 1e-5 of
/// DOP853 at the same 1e-9.
#[test]
fn chirp_response_agrees_with_dop853() {
    let model = full();
    let opts = ChirpMapOptions {
        duration: 2000.0,
        c_pto: 4000.0,
        ..ChirpMapOptions::default()
    };
    let tight = ChirpMapOptions {
        rtol: 1e-12,
        atol: 1e-12,
        ..opts
    };
    let t = chirp_response(&model, 8.0, Direction::Up, &opts).unwrap();
    let d = chirp_response(&WithoutSeries(&model), 8.0, Direction::Up, &opts).unwrap();
    let r = chirp_response(&WithoutSeries(&model), 8.0, Direction::Up, &tight).unwrap();
    let worst = |x: &ChirpResponse, y: &ChirpResponse| {
        assert_eq!(x.windows.len(), y.windows.len());
        let mut worst = 0.0f64;
        for (a, b) in x.windows.iter().zip(&y.windows) {
            assert_eq!(a.branches, b.branches);
            assert_eq!(a.rotation, b.rotation);
            let (p, q) = (
                a.eps_dot_amplitude_max.unwrap(),
                b.eps_dot_amplitude_max.unwrap(),
            );
            worst = worst.max((p - q).abs());
        }
        worst
    };
    assert!(t.windows.len() >= 8);
    let (to_tight, to_same) = (worst(&t, &r), worst(&t, &d));
    assert!(to_tight < 1e-7, "Taylor vs DOP853 1e-12: {to_tight:e}");
    assert!(to_same < 1e-5, "Taylor vs DOP853 1e-9: {to_same:e}");
}

/// chirp-map runs its Taylor cases in batches of four lanes (the last few one at a time):
/// six chirps (4°–12°, up and down, with the raw series kept: one batch of four, then two
/// alone) equal each chirp's response alone, to the last bit.
#[test]
fn chirp_map_in_batches_equals_one_chirp_at_a_time() {
    let model = full();
    let opts = ChirpMapOptions {
        duration: 600.0,
        c_pto: 2000.0,
        window_cycles: 12,
        keep_series: true,
        ..ChirpMapOptions::default()
    };
    let amplitudes = [4.0, 8.0, 12.0];
    let directions = [Direction::Up, Direction::Down];
    let map = super::chirp_map(&model, &amplitudes, &directions, &opts, &()).unwrap();
    assert_eq!(map.len(), 6);
    let mut k = 0;
    for &a in &amplitudes {
        for &d in &directions {
            let alone = chirp_response(&model, a, d, &opts).unwrap();
            assert!(alone.windows.len() >= 4 && !alone.strobe.is_empty());
            assert!(map[k] == alone, "{a}° {d}: the batched response differs");
            k += 1;
        }
    }
}

/// power-map runs its Taylor ramps in batches too: a 2 × 3 map (one batch of four, two
/// alone) equals each case's `power_point`, and each batched ramp's whole sweep (points,
/// windows, optimum) equals its `ramp_sweep` alone, to the last bit.
#[test]
fn power_map_in_batches_equals_one_case_at_a_time() {
    use super::{PowerMapOptions, power_map, power_point};
    let model = full();
    let opts = PowerMapOptions {
        ramp_periods: 80,
        ..PowerMapOptions::default()
    };
    let (periods, amplitudes) = ([4.0, 5.0], [6.0, 8.0, 10.0]);
    let map = power_map(&model, &periods, &amplitudes, &opts, &()).unwrap();
    let mut k = 0;
    for &p in &periods {
        for &a in &amplitudes {
            let alone = power_point(&model, p, a, &opts).unwrap();
            assert!(alone.best_mean_power_w > 0.0);
            assert!(
                map[k] == alone,
                "T = {p} s, {a}°: {:?} vs {alone:?}",
                map[k]
            );
            k += 1;
        }
    }
    let ropts = RegimeOptions::default();
    let waves: Vec<Harmonic> = amplitudes
        .iter()
        .chain(&[12.0])
        .map(|&a| Harmonic::from_degrees([0.0, a, 0.0], 5.0).unwrap())
        .collect();
    let batched = super::ramp_group(&model, &waves, 0.0, 2e4, 80, &ropts).unwrap();
    for (w, b) in waves.iter().zip(&batched) {
        let alone = ramp_sweep(&model, w, 0.0, 2e4, 80, &ropts).unwrap();
        assert!(alone.points.len() > 10);
        assert!(*b == alone, "the batched ramp differs");
    }
}

/// `sweep-pto`'s fixed values and the attractor census run their steady states in
/// batches too: five dampings (one batch of four, one alone) equal `regime` at each, and
/// a census of five initial states equals each state's `converged_steady_state`, to the
/// last bit (the Lyapunov exponents and orbits are each case's own DOP853 runs).
#[test]
fn sweep_and_census_in_batches_equal_one_case_at_a_time() {
    use super::attractors::{census, census_from, converged_steady_state};
    use super::sweep::sweep_fixed;
    use crate::equations::Jacobian;
    let model = full();
    let jac = Jacobian::new(&Spec::default_spec(), "default").unwrap();
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
    let opts = RegimeOptions {
        transient_periods: 20,
        lyapunov_periods: 12,
        ..RegimeOptions::default()
    };
    let cs = [0.0, 2000.0, 4000.0, 6000.0, 8000.0];
    let swept = sweep_fixed(&model, Some(&jac), &waves, &cs, &opts, &()).unwrap();
    for (r, &c) in swept.iter().zip(&cs) {
        let alone = regime(&model, Some(&jac), &waves, c, &opts).unwrap();
        assert!(*r == alone, "c_PTO {c}: {r:?} vs {alone:?}");
    }
    let states = [
        [0.0, 0.0],
        [1.0, -0.5],
        [-2.0, 1.5],
        [3.0, 2.0],
        [0.5, -2.5],
    ];
    let c = census(&model, Some(&jac), &waves, 4000.0, &states, &opts, &()).unwrap();
    let members: usize = c.attractors.iter().map(|a| a.samples).sum();
    assert_eq!(members, states.len());
    let alone: Vec<_> = states
        .iter()
        .map(|&y0| {
            let o = RegimeOptions { y0, ..opts };
            converged_steady_state(&model, Some(&jac), &waves, 4000.0, &o).unwrap()
        })
        .collect();
    let from_alone =
        census_from(&model, Some(&jac), &waves, 4000.0, &states, &opts, alone).unwrap();
    assert!(
        c == from_alone,
        "the batched census differs: {c:?} vs {from_alone:?}"
    );
}
