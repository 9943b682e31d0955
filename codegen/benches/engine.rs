//! The engine on the rotation products of docs/equations.md §1.
//!
//! `C = Rz(ψ) Ry(θ) Rx(δ)` and `R(ε, z)` are built in a fresh [`Pool`], then
//! `Q = C R(ε, z)`, its time derivative `Q̇` (all nine entries), the angular velocity
//! `ω = vee(Qᵀ Q̇)` and, separately, ω in the trig normal form. This is the kinematic
//! core of route 2 (`plain_lagrange`).
//!
//! Every iteration starts from a fresh pool: hash-consing and the memo tables of
//! `time_derivative` and `normalize` would otherwise make every repeat a lookup. The
//! `stage/*` benches time one step each (the steps before it are the untimed setup);
//! `pipeline/*` time everything from an empty pool.

use codegen::expr::{ExprId, Number, Pool};
use codegen::mechanics::vector::{self, Mat3, Vec3};
use criterion::measurement::WallTime;
use criterion::{BatchSize, BenchmarkGroup, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// The gimbal axis a = z of the paper.
const AXIS: [Number; 3] = [Number::ZERO, Number::ZERO, Number::ONE];

/// A fresh pool with the three platform angles and ε as functions of time.
fn fresh() -> (Pool, [ExprId; 4]) {
    let mut p = Pool::new();
    let mut angle = |n: &str| p.coordinate(&[n, &format!("{n}_dot"), &format!("{n}_ddot")])[0];
    let angles = [angle("roll"), angle("pitch"), angle("yaw"), angle("eps")];
    (p, angles)
}

/// `C = Rz(ψ) Ry(θ) Rx(δ)` and `R(ε, z)`.
fn rotations(p: &mut Pool, [roll, pitch, yaw, eps]: [ExprId; 4]) -> (Mat3, Mat3) {
    let rz = vector::axis_rotation(p, 2, yaw);
    let ry = vector::axis_rotation(p, 1, pitch);
    let rx = vector::axis_rotation(p, 0, roll);
    let zy = vector::mat_mul(p, &rz, &ry);
    let c = vector::mat_mul(p, &zy, &rx);
    let r = vector::rodrigues(p, AXIS, eps);
    (c, r)
}

fn product(p: &mut Pool, c: &Mat3, r: &Mat3) -> Mat3 {
    vector::mat_mul(p, c, r)
}

fn time_derivative(p: &mut Pool, q: &Mat3) -> Mat3 {
    q.map(|row| row.map(|e| p.time_derivative(e)))
}

/// `ω = vee(Qᵀ Q̇)`, gimbal axes.
fn omega(p: &mut Pool, q: &Mat3, q_dot: &Mat3) -> Vec3 {
    let w = vector::mat_mul(p, &vector::transpose(q), q_dot);
    [w[2][1], w[0][2], w[1][0]]
}

fn normalize(p: &mut Pool, w: &Vec3) -> Vec3 {
    w.map(|e| p.normalize(e))
}

/// Everything up to Q, from an empty pool.
fn up_to_q() -> (Pool, Mat3) {
    let (mut p, angles) = fresh();
    let (c, r) = rotations(&mut p, angles);
    let q = product(&mut p, &c, &r);
    (p, q)
}

/// Everything up to ω, from an empty pool.
fn up_to_omega() -> (Pool, Vec3) {
    let (mut p, q) = up_to_q();
    let q_dot = time_derivative(&mut p, &q);
    let w = omega(&mut p, &q, &q_dot);
    (p, w)
}

/// Benches `step` alone on what `setup` builds (untimed, a fresh pool every iteration);
/// the pool and the result are dropped untimed.
fn stage<S, R>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    setup: impl Fn() -> (Pool, S),
    step: impl Fn(&mut Pool, S) -> R,
) {
    g.bench_function(name, |b| {
        b.iter_batched(
            &setup,
            |(mut p, s)| {
                let r = step(&mut p, s);
                (p, r)
            },
            BatchSize::SmallInput,
        )
    });
}

fn stages(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine/stage");
    stage(&mut g, "rotations", fresh, |p, angles| {
        rotations(p, black_box(angles))
    });
    let up_to_rotations = || {
        let (mut p, angles) = fresh();
        let m = rotations(&mut p, angles);
        (p, m)
    };
    stage(&mut g, "product", up_to_rotations, |p, (c, r)| {
        product(p, black_box(&c), black_box(&r))
    });
    stage(&mut g, "time_derivative", up_to_q, |p, q| {
        time_derivative(p, black_box(&q))
    });
    let up_to_q_dot = || {
        let (mut p, q) = up_to_q();
        let q_dot = time_derivative(&mut p, &q);
        (p, (q, q_dot))
    };
    stage(&mut g, "omega", up_to_q_dot, |p, (q, q_dot)| {
        omega(p, black_box(&q), black_box(&q_dot))
    });
    stage(&mut g, "normalize_omega", up_to_omega, |p, w| {
        normalize(p, black_box(&w))
    });
    g.finish();
}

fn pipelines(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine/pipeline");
    // C, R, Q, Q̇ and ω from an empty pool.
    g.bench_function("omega", |b| b.iter_with_large_drop(up_to_omega));
    // The same, then ω in the trig normal form.
    g.bench_function("omega_normalized", |b| {
        b.iter_with_large_drop(|| {
            let (mut p, w) = up_to_omega();
            let n = normalize(&mut p, &w);
            (p, n)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(50)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = stages, pipelines
}
criterion_main!(benches);
