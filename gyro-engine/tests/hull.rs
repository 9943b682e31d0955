//! The hull with BEM data against the linear frequency-domain model built from the same
//! files (hydro-notes: "the linear checks"): the locked-gyro RAO, the free-decay period,
//! the single-mode power bound; and the JONSWAP record against its target.

use std::f64::consts::TAU;
use std::ops::ControlFlow;
use std::path::Path;

use gyro_engine::handwritten::TreeDynamics;
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::linear::rigid_inertia;
use gyro_engine::hull::run::{HULL_STATES, HullRunConfig, run_hull};
use gyro_engine::hull::waves::{JonswapSea, Sea, WaveField};
use gyro_engine::integrate::GridSampler;
use gyro_engine::model::Dynamics;
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::Integrator;
use model_spec::{Rotation, Spec};

const P: usize = HULL_STATES;

fn spec_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/iswec-like.toml")
}

fn iswec() -> (Spec, HullHydro) {
    let spec = Spec::from_path(&spec_path()).unwrap();
    let hydro = HullHydro::load(&spec, &spec_path()).unwrap();
    (spec, hydro)
}

/// The spec with every joint locked: the hull alone rolls and pitches.
fn locked(spec: &Spec) -> Spec {
    let mut s = spec.clone();
    for j in &mut s.joint {
        j.locked = true;
    }
    s.validate().unwrap();
    s
}

/// Runs the hull alone (`model` with both joints locked at 0) in `sea` for `duration` s
/// from `y0` and returns the samples of coordinate `k` every 0.05 s.
fn run<D: Dynamics<N>, const N: usize>(
    model: &D,
    hydro: &HullHydro,
    sea: &Sea,
    duration: f64,
    y0: Vec<f64>,
    k: usize,
) -> Vec<(f64, f64)> {
    let waves = WaveField::new(sea, hydro).unwrap();
    let cfg = HullRunConfig {
        t0: 0.0,
        t_end: duration,
        y0,
        pto: vec![],
        control: Vec::new(),
        locked: vec![0.0, 0.0],
        integrator: Integrator::dop853(1e-9, 1e-9),
    };
    let mut out = Vec::new();
    let mut grid = GridSampler::new(0.05, |t, y: [f64; P]| {
        out.push((t, y[k]));
        ControlFlow::Continue(())
    });
    run_hull::<D, _, N, P>(model, hydro, &waves, &cfg, &mut grid).unwrap();
    out
}

/// The amplitude of the component at ω of the samples after `from` s, by least squares
/// on cos and sin over whole periods.
fn amplitude_at(samples: &[(f64, f64)], omega: f64, from: f64) -> f64 {
    let period = TAU / omega;
    let t_end = samples.last().unwrap().0;
    let cycles = ((t_end - from) / period).floor();
    let start = t_end - cycles * period;
    let (mut cc, mut ss, mut cs, mut yc, mut ys) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(t, y) in samples.iter().filter(|(t, _)| *t >= start) {
        let (s, c) = (omega * t).sin_cos();
        cc += c * c;
        ss += s * s;
        cs += c * s;
        yc += y * c;
        ys += y * s;
    }
    let det = cc * ss - cs * cs;
    let a = (yc * ss - ys * cs) / det;
    let b = (ys * cc - yc * cs) / det;
    a.hypot(b)
}

/// With the gyros locked, the steady pitch in a following sea (β = 0) has the amplitude
/// |X(ω)| a / |C − ω²(I + A(ω)) + iωB(ω)| of the same files, at six of the data's periods
/// in 5–14 s, to 2 % (the bound; measured below).
#[test]
fn locked_gyro_pitch_rao_matches_the_frequency_domain() {
    let (spec, hydro) = iswec();
    let lspec = locked(&spec);
    let model = TreeDynamics::<2>::new(&lspec).unwrap();
    let pitch = hydro.rotation(Rotation::Pitch).unwrap();
    let inertia = rigid_inertia(&spec, Rotation::Pitch);
    let a = 0.05;
    let mut worst = 0.0f64;
    for &t in &[5.026548, 6.041524, 7.570103, 9.106066, 11.42397, 13.08997] {
        let omega = TAU / t;
        let sea = Sea::regular(2.0 * a, t, 0.0);
        let samples = run(&model, &hydro, &sea, 300.0, vec![0.0; 4], 1);
        let got = amplitude_at(&samples, omega, 150.0);
        let want = a * pitch.rao(omega, 0.0, &hydro.headings_deg, inertia).unwrap();
        let err = (got / want - 1.0).abs();
        println!(
            "T = {t:.3} s: pitch {got:.6e} rad, frequency domain {want:.6e} rad, {:.3} %",
            100.0 * err
        );
        worst = worst.max(err);
    }
    assert!(worst < 0.02, "worst {worst}");
}

/// A free decay from 5° of pitch, gyros locked, oscillates with the period of the linear
/// Cummins model's pole (the fitted memory), to 1 %.
#[test]
fn free_decay_has_the_linear_natural_period() {
    let (spec, hydro) = iswec();
    let lspec = locked(&spec);
    let model = TreeDynamics::<2>::new(&lspec).unwrap();
    let pitch = hydro.rotation(Rotation::Pitch).unwrap();
    let inertia = rigid_inertia(&spec, Rotation::Pitch);
    let pole = pitch.decay_pole(inertia).unwrap();
    let want = TAU / pole.im;
    let calm = Sea::regular(0.0, 8.0, 0.0);
    let samples = run(
        &model,
        &hydro,
        &calm,
        30.0,
        vec![0.0, 5f64.to_radians(), 0.0, 0.0],
        1,
    );
    // Downward zero crossings, interpolated.
    let crossings: Vec<f64> = samples
        .windows(2)
        .filter(|w| w[0].1 > 0.0 && w[1].1 <= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    assert!(crossings.len() >= 3, "{crossings:?}");
    let got = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    println!(
        "decay period {got:.4} s, linear pole {want:.4} s (ζ = {:.3}), undamped {:.4} s",
        -pole.re / pole.norm(),
        pitch.natural_period(inertia).unwrap()
    );
    assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
}

/// The JONSWAP record: Hs = 4 √var(η) over 20 min within 2 % of the target at several
/// seeds, and the same seed gives the same record.
#[test]
fn jonswap_record_matches_its_target() {
    let (_, hydro) = iswec();
    let band = (
        hydro.rotations[0].omega[0],
        *hydro.rotations[0].omega.last().unwrap(),
    );
    for seed in [1u64, 2, 3, 4] {
        let p = JonswapSea {
            hs: 2.0,
            tp: 8.0,
            gamma: 3.3,
            heading_deg: 0.0,
            spreading: Some(10.0),
            seed,
            components: 200,
        };
        let sea = Sea::jonswap(&p, band);
        let n = 24_000;
        let dt = 1200.0 / n as f64;
        let eta: Vec<f64> = (0..n).map(|k| sea.elevation(k as f64 * dt)).collect();
        let mean = eta.iter().sum::<f64>() / n as f64;
        let var = eta.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n as f64;
        let hs = 4.0 * var.sqrt();
        println!(
            "seed {seed}: Hs {hs:.4} m over 20 min (target 2 m; the components carry {:.4} m)",
            4.0 * sea.m0().sqrt()
        );
        assert!((hs / 2.0 - 1.0).abs() < 0.02, "seed {seed}: {hs}");
        let again = Sea::jonswap(&p, band);
        assert_eq!(sea, again);
        let other = Sea::jonswap(
            &JonswapSea {
                seed: seed + 100,
                ..p
            },
            band,
        );
        assert_ne!(sea.elevation(100.0), other.elevation(100.0));
    }
}

/// Mean PTO power of the two units of `iswec-like` (generated model) in a regular wave,
/// over the whole periods of the last half of the run.
struct MeanPower<'a> {
    hydro: &'a HullHydro,
    sea: Sea,
    c_pto: f64,
    duration: f64,
}

impl gyro_engine::model::TreeVisitor for MeanPower<'_> {
    type Output = f64;

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Clone + Send + Sync + 'static>(
        self,
        model: &D,
        ptos: usize,
        _waves: usize,
        _locked: usize,
    ) -> f64 {
        let waves = WaveField::new(&self.sea, self.hydro).unwrap();
        let cfg = HullRunConfig {
            t0: 0.0,
            t_end: self.duration,
            y0: vec![0.0; 2 * N],
            pto: vec![PtoLaw::Constant(self.c_pto); ptos],
            control: Vec::new(),
            locked: vec![],
            integrator: Integrator::dop853(1e-9, 1e-9),
        };
        let period = self.sea.period;
        let from = self.duration - (self.duration / 2.0 / period).floor() * period;
        let (mut energy, mut last) = (0.0, None::<f64>);
        let mut grid = GridSampler::new(0.01, |t, y: [f64; P]| {
            if t >= from - 1e-9 {
                let p: f64 = (N - ptos..N)
                    .map(|i| self.c_pto * y[N + i] * y[N + i])
                    .sum();
                if let Some(prev) = last {
                    energy += 0.5 * (prev + p) * 0.01;
                }
                last = Some(p);
            }
            ControlFlow::Continue(())
        });
        run_hull::<D, _, N, P>(model, self.hydro, &waves, &cfg, &mut grid).unwrap();
        energy / (self.duration - from)
    }
}

/// Budal and Falnes: a body absorbing through one mode takes at most |X a|²/(8 B(ω)) from
/// a regular wave. The two units absorb through the hull's pitch (their roll reactions
/// cancel in a following sea); no c_PTO of the sweep, at five periods, exceeds the bound.
#[test]
fn pto_power_never_exceeds_the_single_mode_bound() {
    let (spec, hydro) = iswec();
    let pitch = hydro.rotation(Rotation::Pitch).unwrap();
    let a = 0.25;
    for &t in &[5.026548, 6.041524, 7.570103, 9.106066, 11.42397] {
        let omega = TAU / t;
        let x = pitch
            .excitation_at(omega, 0.0, &hydro.headings_deg)
            .unwrap();
        let (_, b) = pitch.radiation_at(omega).unwrap();
        let bound = (x.norm() * a).powi(2) / (8.0 * b);
        // The wave field's own bound (what `simulate --json` reports) is this one.
        let field = WaveField::new(&Sea::regular(2.0 * a, t, 0.0), &hydro).unwrap();
        let pitch_index = hydro
            .rotations
            .iter()
            .position(|r| r.rotation == Rotation::Pitch)
            .unwrap();
        let reported = field.single_mode_bounds(&hydro)[pitch_index].unwrap();
        assert!(
            (reported - bound).abs() <= 1e-12 * bound,
            "{reported} vs {bound}"
        );
        let mut best = 0.0f64;
        for c in [1e3, 4750.0, 2e4, 5e4, 1e5] {
            let v = MeanPower {
                hydro: &hydro,
                sea: Sea::regular(2.0 * a, t, 0.0),
                c_pto: c,
                duration: 300.0,
            };
            let p = gyro_engine::generated::visit_tree(&spec, v).ok().unwrap();
            best = best.max(p);
            assert!(
                p <= bound,
                "T = {t} s, c_PTO = {c}: {p} W > bound {bound} W"
            );
        }
        println!(
            "T = {t:.3} s: best mean PTO power {best:.1} W, bound |X a|²/(8B) = {bound:.1} W ({:.1} %)",
            100.0 * best / bound
        );
    }
}
