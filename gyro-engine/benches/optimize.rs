//! `gyro-sim optimize` of issue 16, full model of the default spec, 8° pitch, T = 5 s:
//!
//! * `margin_t5_c_pto_spin_rate` — the `margin` objective (δ = 100 N m s/rad) over two
//!   variables, c_PTO in [5000, 6500] from 5800 and the flywheel's spin rate in [90, 110]
//!   rad/s from 100 (the parametric flavour away from 100): each evaluation a run from
//!   rest (60 + 24 periods) and the continuation in c_PTO over [c − 2δ, c + 2δ] in
//!   parallel, Nelder–Mead to a spread of 1e-7 of the start's power. Target (issue 16):
//!   ≤ 30 s on 2 cores.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gyro_engine::equations::ModelKind;
use gyro_engine::excitation::Harmonic;
use gyro_engine::pto::{Pto, PtoLaw};
use gyro_engine::simulate::Integrator;
use gyro_engine::studies::{Bound, Objective, OptimizeCase, OptimizeOptions, Variable, optimize};
use model_spec::Spec;

fn margin(c: &mut Criterion) {
    let case = OptimizeCase {
        spec: Spec::default_spec(),
        origin: "default".to_owned(),
        kind: ModelKind::Full,
        excitation: Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).expect("a case"),
        pto: Pto::from(PtoLaw::Constant(0.0)),
        transient_periods: 60,
        window_periods: 24,
        integrator: Integrator::default(),
        objective: Objective::Margin { delta: 100.0 },
        sea: Vec::new(),
    };
    let bounds = [
        Bound {
            variable: Variable::CPto,
            lo: 5000.0,
            hi: 6500.0,
        },
        Bound {
            variable: Variable::SpinRate,
            lo: 90.0,
            hi: 110.0,
        },
    ];
    let options = OptimizeOptions {
        tolerance: 1e-7,
        ..OptimizeOptions::default()
    };
    let mut g = c.benchmark_group("optimize");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(60))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("margin_t5_c_pto_spin_rate", |b| {
        b.iter(|| {
            let r = optimize(&case, &bounds, Some(&[5800.0, 100.0]), &options).expect("runs");
            assert!(r.margin.is_none_or(|m| m.abs() > 99.0), "{:?}", r.margin);
            black_box(r.mean_power_w)
        })
    });
    g.finish();
}

criterion_group!(benches, margin);
criterion_main!(benches);
