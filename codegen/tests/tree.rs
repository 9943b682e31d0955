//! The derivation for any tree of joints: route 1 (subtree momenta about the joint points,
//! Kane's form for free platform rotations) against route 2 (plain Lagrange) on random
//! trees, and against the 1-DoF derivation on one gimbal.

mod common;

use codegen::check::Rng;
use codegen::expr::{Evaluator, ExprId};
use codegen::mechanics::tree::{
    TreeEquations, TreeSystem, tree_plain_lagrange, tree_quasi_coordinates,
};
use codegen::mechanics::{Flavour, System, quasi_coordinates};
use common::random_tree;
use model_spec::Spec;

/// Values for every symbol: parameters at their spec values, the rest random.
fn random_values(sys: &TreeSystem, rng: &mut Rng) -> Vec<f64> {
    let mut v: Vec<f64> = (0..sys.pool.symbol_count())
        .map(|_| rng.uniform(-1.0, 1.0))
        .collect();
    for p in &sys.parameters {
        v[p.symbol.index()] = p.value;
    }
    for f in &sys.frames {
        if let Some(s) = sys.pool.as_symbol(f.c_pto) {
            v[s.index()] = rng.uniform(0.0, 1e4);
        }
    }
    v
}

/// M and F flattened, for evaluation.
fn outputs(e: &TreeEquations) -> Vec<ExprId> {
    e.mass
        .iter()
        .flatten()
        .chain(e.force.iter())
        .copied()
        .collect()
}

/// The largest difference between the routes over `points` random points, relative to
/// the largest magnitude of each output over the points (M and F cross zero).
fn worst_difference(spec: &Spec, flavour: Flavour, points: usize, rng: &mut Rng) -> f64 {
    let mut sys = TreeSystem::new(spec, flavour).unwrap();
    let (r1, _) = tree_quasi_coordinates(&mut sys);
    let r2 = tree_plain_lagrange(&mut sys);
    let (a, b) = (outputs(&r1), outputs(&r2));
    let all: Vec<ExprId> = a.iter().chain(b.iter()).copied().collect();
    let ev = Evaluator::new(&sys.pool, &all);
    let n = a.len();
    let rows: Vec<Vec<f64>> = (0..points)
        .map(|_| ev.eval(&random_values(&sys, rng)))
        .collect();
    let mut worst = 0.0f64;
    for i in 0..n {
        let scale = rows
            .iter()
            .fold(1e-9f64, |m, r| m.max(r[i].abs()).max(r[n + i].abs()));
        for r in &rows {
            worst = worst.max((r[i] - r[n + i]).abs() / scale);
        }
    }
    worst
}

#[test]
fn routes_agree_on_random_trees() {
    let mut rng = Rng::new(0x7e3e);
    let (mut sizes, mut free) = ([0usize; 8], 0);
    for case in 0..60u32 {
        let spec = random_tree(&mut rng);
        let flavour = if case.is_multiple_of(3) {
            Flavour::Parametric
        } else {
            Flavour::Specialised
        };
        let worst = worst_difference(&spec, flavour, 1000, &mut rng);
        assert!(
            worst < 1e-10,
            "case {case} ({flavour:?}): routes differ by {worst:e}\n{spec:#?}"
        );
        sizes[spec.coordinates().len()] += 1;
        free += usize::from(!spec.platform.free.is_empty());
    }
    // The draw covers what it claims: up to 4 joints, and free hulls.
    assert!(
        sizes[4..].iter().sum::<usize>() > 0 && free > 5,
        "{sizes:?}, {free} free"
    );
}

#[test]
fn the_mass_matrix_is_symmetric_and_positive() {
    let mut rng = Rng::new(5);
    for _ in 0..20 {
        let spec = random_tree(&mut rng);
        let mut sys = TreeSystem::new(&spec, Flavour::Specialised).unwrap();
        let (eq, _) = tree_quasi_coordinates(&mut sys);
        let n = eq.force.len();
        let flat: Vec<ExprId> = eq.mass.iter().flatten().copied().collect();
        let ev = Evaluator::new(&sys.pool, &flat);
        let m = ev.eval(&random_values(&sys, &mut rng));
        for i in 0..n {
            assert!(m[i * n + i] > 0.0, "M[{i}][{i}] = {}", m[i * n + i]);
            for j in 0..n {
                let (a, b) = (m[i * n + j], m[j * n + i]);
                assert!(
                    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0),
                    "M[{i}][{j}]"
                );
            }
        }
    }
}

/// One gimbal: the tree derivation is the 1-DoF derivation, to rounding.
#[test]
fn one_gimbal_is_the_one_degree_of_freedom_case() {
    let spec = Spec::default_spec();
    let mut one = System::new(&spec, Flavour::Specialised).unwrap();
    let (eq1, _) = quasi_coordinates(&mut one);
    let mut tree = TreeSystem::new(&spec, Flavour::Specialised).unwrap();
    let (eq, _) = tree_quasi_coordinates(&mut tree);
    assert_eq!(eq.force.len(), 1);
    let mut rng = Rng::new(9);
    let ev1 = Evaluator::new(&one.pool, &[eq1.mass, eq1.force]);
    let ev = Evaluator::new(&tree.pool, &[eq.mass[0][0], eq.force[0]]);
    let names = ["roll", "pitch", "yaw"];
    for _ in 0..500 {
        let q = [0, 1, 2].map(|_| rng.uniform(-1.0, 1.0));
        let mut v1 = one.values();
        let mut v = tree.values();
        let set = |pool: &codegen::expr::Pool, v: &mut Vec<f64>, name: &str, x: f64| {
            if let Some(s) = pool.symbol_named(name) {
                v[s.index()] = x;
            }
        };
        let (eps, eps_dot, c) = (
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(0.0, 1e4),
        );
        for (k, n) in names.iter().enumerate() {
            for (suffix, x) in [("", q[k]), ("_dot", q[k] * 0.7), ("_ddot", q[k] * 0.3)] {
                set(&one.pool, &mut v1, &format!("{n}{suffix}"), x);
                set(&tree.pool, &mut v, &format!("{n}{suffix}"), x);
            }
        }
        set(&one.pool, &mut v1, "eps", eps);
        set(&one.pool, &mut v1, "eps_dot", eps_dot);
        set(&one.pool, &mut v1, "c_pto", c);
        set(&tree.pool, &mut v, "q_gimbal", eps);
        set(&tree.pool, &mut v, "q_gimbal_dot", eps_dot);
        set(&tree.pool, &mut v, "c_pto_gimbal", c);
        let (a, b) = (ev1.eval(&v1), ev.eval(&v));
        for i in 0..2 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * a[i].abs().max(1.0),
                "{i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }
}
