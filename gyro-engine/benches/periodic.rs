//! The coexisting attractors and periodic orbits of issue 15, full model of the default
//! spec (specialised flavour), 8° pitch:
//!
//! * `census_0_3hz_64_samples` — the census of `gyro-sim attractors` at 0.3 Hz, c_PTO = 0:
//!   64 quasi-random starts, each the steady state of `regime` (100 transient and 48
//!   window periods at rtol = atol = 1e-9) converged by shooting, grouped, with λ₁ of each
//!   attractor over 200 periods; in parallel on every core. Target: ≤ 2 s on 2 cores.
//! * `continuation_t5_c_pto_5000_7000` — `gyro-sim continuation --period 5 --from 5000
//!   --to 7000`: the starting simulation, shooting, pseudo-arclength continuation with
//!   Floquet multipliers at every point and the fold located (checked: 5,890.05 N m
//!   s/rad). Target: ≤ 2 s.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gyro_engine::equations::{Equations, Jacobian, ModelKind};
use gyro_engine::excitation::Harmonic;
use gyro_engine::studies::continuation::{Case, ContinuationSettings, Parameter, continuation};
use gyro_engine::studies::{AttractorOptions, attractors};
use model_spec::Spec;

fn models() -> (Equations, Jacobian) {
    let spec = Spec::default_spec();
    let model = Equations::new(&spec, "default", ModelKind::Full).expect("default spec fits");
    assert_eq!(model.flavour_name(), "specialised");
    (model, Jacobian::new(&spec, "default").expect("a Jacobian"))
}

fn periodic(c: &mut Criterion) {
    let (model, jac) = models();
    let mut g = c.benchmark_group("periodic");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(20))
        .warm_up_time(Duration::from_secs(1));
    let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 1.0 / 0.3).expect("a case");
    let opts = AttractorOptions::default();
    assert_eq!(opts.samples, 64);
    g.bench_function("census_0_3hz_64_samples", |b| {
        b.iter(|| {
            let census = attractors(&model, Some(&jac), &waves, 0.0, &opts, &()).expect("runs");
            black_box(census.attractors.len())
        })
    });
    let case = Case {
        amplitude_deg: [0.0, 8.0, 0.0],
        period: 5.0,
        c_pto: 5000.0,
    };
    let settings = ContinuationSettings::new(Parameter::CPto, 5000.0, 7000.0);
    g.bench_function("continuation_t5_c_pto_5000_7000", |b| {
        b.iter(|| {
            let r = continuation(&model, &jac, &case, &settings).expect("runs");
            let fold = r.branches[0]
                .bifurcations
                .iter()
                .find(|x| x.kind == "fold")
                .expect("the fold");
            assert!((fold.orbit.c_pto - 5890.05).abs() < 0.05);
            black_box(fold.orbit.c_pto)
        })
    });
    g.finish();
}

criterion_group!(benches, periodic);
criterion_main!(benches);
