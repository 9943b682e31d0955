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

mod common;

use common::{motion, uniform};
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
    let mut u = uniform();
    (0..POINTS)
        .map(|_| {
            let m = motion(&mut u);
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

/// One spec's benchmarks from its generated module: the model and its parametric
/// accelerations. Each module has types of its own, so a macro and not a generic function.
macro_rules! bench_module {
    ($c:expr, $name:literal, $module:ident) => {{
        let text = include_str!(concat!("../../model-spec/specs/", $name, ".toml"));
        let params = $module::Params::from_spec(&Spec::from_toml_str(text, $name).unwrap());
        let k = $module::full::Constants::new(&params);
        let model = specialised($module::Model::new(&params), |m| m.flavour_name());
        bench_spec($c, $name, text, &model, |p| {
            $module::full::accelerations_parametric(
                &k,
                &p.q,
                &p.q_dot,
                &p.motion,
                &p.c_pto,
                &p.wave,
                &[],
            )
        });
    }};
}

fn tree_models(c: &mut Criterion) {
    bench_module!(c, "twin-gyro", twin_gyro);
    bench_module!(c, "hull-pitch", hull_pitch);
    bench_module!(c, "gyro-2dof", gyro_2dof);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(2));
    targets = tree_models
}
criterion_main!(benches);
