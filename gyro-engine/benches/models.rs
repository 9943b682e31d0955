//! ns per evaluation of every model and flavour, and of the hand-written model.
//!
//! Each sample evaluates 1,024 fixed random points (state, platform motion, c_PTO), so
//! the time per evaluation is the reported time / 1024. Targets: the specialised full
//! model no slower than the hand-written one; the parametric one within 1.3× of it.
//!
//! `rhs/*`: q̈ of each shipped multi-body structure (the accelerations with their LDLᵀ
//! solve), specialised, at the same points (the other coordinates at the point's ε and
//! ε̇ scaled), beside the 1-DoF ε̈. Target (issue 18): `hull-pitch` ≤ 2× the 1-DoF.

mod common;

use common::{motion, uniform};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gyro_engine::equations::{Equations, Flavour, Jacobian, ModelKind};
use gyro_engine::generated::{Params, jacobian};
use gyro_engine::handwritten::Handwritten;
use gyro_engine::model::{Dynamics, EquationOfMotion, Loads, PlatformMotion};
use model_spec::Spec;
use std::hint::black_box;

const POINTS: usize = 1024;

fn points() -> Vec<(f64, f64, PlatformMotion, f64)> {
    let mut u = uniform();
    (0..POINTS)
        .map(|_| {
            let m = motion(&mut u);
            (u(-3.0, 3.0), u(-2.0, 2.0), m, u(0.0, 8000.0))
        })
        .collect()
}

fn run<M: EquationOfMotion>(model: &M, pts: &[(f64, f64, PlatformMotion, f64)]) -> f64 {
    let mut acc = 0.0;
    for (e, r, m, c) in pts {
        acc += model.eps_ddot(black_box(*e), black_box(*r), black_box(m), black_box(*c));
    }
    acc
}

fn models(c: &mut Criterion) {
    let pts = points();
    let spec = Spec::default_spec();
    let mut g = c.benchmark_group("models");
    g.throughput(Throughput::Elements(POINTS as u64));
    let hand = Handwritten::new(&spec).unwrap();
    g.bench_function("handwritten", |b| b.iter(|| run(&hand, &pts)));
    for choice in [ModelKind::Full, ModelKind::Linear, ModelKind::Mathieu] {
        for (flavour, fname) in [
            (Flavour::Specialised, "specialised"),
            (Flavour::Parametric, "parametric"),
        ] {
            let eq = Equations::generated(choice, flavour, &Params::BAKED).expect("generated");
            g.bench_with_input(BenchmarkId::new(eq.name(), fname), &eq, |b, eq| {
                b.iter(|| run(eq, &pts))
            });
        }
    }
    for (jac, fname) in [
        (Jacobian::Specialised, "specialised"),
        (
            Jacobian::Parametric(Box::new(jacobian::Constants::new(&Params::BAKED))),
            "parametric",
        ),
    ] {
        g.bench_function(BenchmarkId::new("jacobian", fname), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for (e, r, m, c) in &pts {
                    acc +=
                        jac.eval(black_box(*e), black_box(*r), black_box(m), black_box(*c))[1][0];
                }
                acc
            })
        });
    }
    g.finish();
}

fn tree_point<const N: usize>(p: &(f64, f64, PlatformMotion, f64)) -> ([f64; N], [f64; N]) {
    let (e, r, _, _) = *p;
    (
        std::array::from_fn(|i| e * (0.1 + 0.4 * i as f64)),
        std::array::from_fn(|i| r * (0.2 + 0.3 * i as f64)),
    )
}

fn run_tree<const N: usize, D: Dynamics<N>>(
    model: &D,
    pts: &[(f64, f64, PlatformMotion, f64)],
    ptos: usize,
    waves: usize,
) -> f64 {
    let mut acc = 0.0;
    for p in pts {
        let (q, q_dot) = tree_point::<N>(p);
        let c = [p.3; 4];
        let w = [1e5; 2];
        let loads = Loads {
            c_pto: &c[..ptos],
            wave: &w[..waves],
            locked: &[],
        };
        acc += model.accelerations(black_box(&q), black_box(&q_dot), black_box(&p.2), &loads)[0];
    }
    acc
}

fn rhs(c: &mut Criterion) {
    use gyro_engine::generated::{gyro_2dof, hull_pitch, twin_gyro};
    let pts = points();
    let mut g = c.benchmark_group("rhs");
    g.throughput(Throughput::Elements(POINTS as u64));
    let one = Equations::generated(ModelKind::Full, Flavour::Specialised, &Params::BAKED)
        .expect("generated");
    g.bench_function("one_dof", |b| b.iter(|| run(&one, &pts)));
    let hull = hull_pitch::Model::new(&hull_pitch::Params::BAKED);
    g.bench_function("hull_pitch", |b| b.iter(|| run_tree(&hull, &pts, 1, 1)));
    let twin = twin_gyro::Model::new(&twin_gyro::Params::BAKED);
    g.bench_function("twin_gyro", |b| b.iter(|| run_tree(&twin, &pts, 2, 0)));
    let two = gyro_2dof::Model::new(&gyro_2dof::Params::BAKED);
    g.bench_function("gyro_2dof", |b| b.iter(|| run_tree(&two, &pts, 2, 0)));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(2));
    targets = models, rhs
}
criterion_main!(benches);
