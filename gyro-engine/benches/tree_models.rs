//! ns per evaluation of the accelerations of the shipped multi-coordinate trees
//! (twin-gyro, hull-pitch, gyro-2dof): the runtime rigid-body algorithm
//! (`handwritten::TreeModel`, CRBA + RNEA + Cholesky) against the generated models.
//!
//! Each sample evaluates 1,024 fixed random points (state, platform motion, c_PTO, wave
//! moment), so the time per evaluation is the reported time / 1024. Per spec:
//!
//! * `generated/specialised` — the generated `Model` for the spec's own numbers, through
//!   `Dynamics<2>`;
//! * `generated/parametric` — the generated parametric flavour (`full::Constants` built
//!   once), which like the runtime algorithm reads every number at run time;
//! * `rigid_body/fixed` — `TreeDynamics<2>` through `Dynamics<2>` (fixed-size solve, no
//!   allocation);
//! * `rigid_body/vec` — `TreeModel::accelerations` (slices in, a `Vec` out, a dynamic
//!   Cholesky).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gyro_engine::generated::{gyro_2dof, hull_pitch, twin_gyro};
use gyro_engine::handwritten::{TreeDynamics, TreeModel};
use gyro_engine::model::{Dynamics, Loads, PlatformMotion};
use model_spec::Spec;
use std::hint::black_box;

const POINTS: usize = 1024;

/// One evaluation's inputs for a two-coordinate model with `free` free rotations first.
struct Point {
    q: [f64; 2],
    q_dot: [f64; 2],
    motion: PlatformMotion,
    c_pto: Vec<f64>,
    wave: Vec<f64>,
}

impl Point {
    fn loads(&self) -> Loads<'_> {
        Loads {
            c_pto: &self.c_pto,
            wave: &self.wave,
            locked: &[],
        }
    }
}

fn points(free: usize) -> Vec<Point> {
    let mut s = 0x1234_5678u64;
    let mut u = |lo: f64, hi: f64| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..POINTS)
        .map(|_| {
            let mut m = PlatformMotion::default();
            for k in 0..3 {
                m.angle[k] = u(-0.3, 0.3);
                m.rate[k] = u(-0.5, 0.5);
                m.accel[k] = u(-0.5, 0.5);
            }
            // A free rotation's angle is a hull's: small.
            let q = [0, 1].map(|c| if c < free { u(-0.3, 0.3) } else { u(-3.0, 3.0) });
            Point {
                q,
                q_dot: [u(-2.0, 2.0), u(-2.0, 2.0)],
                motion: m,
                c_pto: (free..2).map(|_| u(0.0, 8000.0)).collect(),
                wave: (0..free).map(|_| u(-1e6, 1e6)).collect(),
            }
        })
        .collect()
}

fn run(pts: &[Point], f: impl Fn(&Point) -> [f64; 2]) -> f64 {
    let mut acc = 0.0;
    for p in pts {
        let a = f(black_box(p));
        acc += a[0] + a[1];
    }
    acc
}

/// The benchmarks of one spec, given its generated specialised model and parametric
/// accelerations.
fn bench_spec<G: Dynamics<2>>(
    c: &mut Criterion,
    name: &str,
    toml: &str,
    generated: &G,
    parametric: impl Fn(&Point) -> [f64; 2],
) {
    let spec = Spec::from_toml_str(toml, name).expect("a shipped spec");
    let pts = points(spec.platform.free.len());
    let fixed = TreeDynamics::<2>::new(&spec).expect("two coordinates");
    let model = TreeModel::new(&spec).expect("a valid spec");
    let mut g = c.benchmark_group(format!("tree_models/{name}"));
    g.throughput(Throughput::Elements(POINTS as u64));
    g.bench_function(BenchmarkId::new("generated", "specialised"), |b| {
        b.iter(|| {
            run(&pts, |p| {
                generated.accelerations(&p.q, &p.q_dot, &p.motion, &p.loads())
            })
        })
    });
    g.bench_function(BenchmarkId::new("generated", "parametric"), |b| {
        b.iter(|| run(&pts, &parametric))
    });
    g.bench_function(BenchmarkId::new("rigid_body", "fixed"), |b| {
        b.iter(|| {
            run(&pts, |p| {
                fixed.accelerations(&p.q, &p.q_dot, &p.motion, &p.loads())
            })
        })
    });
    g.bench_function(BenchmarkId::new("rigid_body", "vec"), |b| {
        b.iter(|| {
            run(&pts, |p| {
                let a = model.accelerations(&p.q, &p.q_dot, &p.motion, &p.loads());
                [a[0], a[1]]
            })
        })
    });
    g.finish();
}

/// `model`, checked to be the specialised flavour (the spec's own numbers are the baked
/// ones).
fn specialised<M>(model: M, flavour: impl Fn(&M) -> &'static str) -> M {
    assert_eq!(flavour(&model), "specialised");
    model
}

fn tree_models(c: &mut Criterion) {
    let twin = include_str!("../../model-spec/specs/twin-gyro.toml");
    let params = twin_gyro::Params::from_spec(&Spec::from_toml_str(twin, "twin").unwrap());
    let k = twin_gyro::full::Constants::new(&params);
    bench_spec(
        c,
        "twin-gyro",
        twin,
        &specialised(twin_gyro::Model::new(&params), |m| m.flavour_name()),
        |p| {
            twin_gyro::full::accelerations_parametric(
                &k,
                &p.q,
                &p.q_dot,
                &p.motion,
                &p.c_pto,
                &p.wave,
                &[],
            )
        },
    );

    let hull = include_str!("../../model-spec/specs/hull-pitch.toml");
    let params = hull_pitch::Params::from_spec(&Spec::from_toml_str(hull, "hull").unwrap());
    let k = hull_pitch::full::Constants::new(&params);
    bench_spec(
        c,
        "hull-pitch",
        hull,
        &specialised(hull_pitch::Model::new(&params), |m| m.flavour_name()),
        |p| {
            hull_pitch::full::accelerations_parametric(
                &k,
                &p.q,
                &p.q_dot,
                &p.motion,
                &p.c_pto,
                &p.wave,
                &[],
            )
        },
    );

    let two = include_str!("../../model-spec/specs/gyro-2dof.toml");
    let params = gyro_2dof::Params::from_spec(&Spec::from_toml_str(two, "2dof").unwrap());
    let k = gyro_2dof::full::Constants::new(&params);
    bench_spec(
        c,
        "gyro-2dof",
        two,
        &specialised(gyro_2dof::Model::new(&params), |m| m.flavour_name()),
        |p| {
            gyro_2dof::full::accelerations_parametric(
                &k,
                &p.q,
                &p.q_dot,
                &p.motion,
                &p.c_pto,
                &p.wave,
                &[],
            )
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(2));
    targets = tree_models
}
criterion_main!(benches);
