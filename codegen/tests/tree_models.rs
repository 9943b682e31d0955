//! The Jacobian, linear and Mathieu models of trees of joints, against the full model
//! evaluated numerically: the symbolic Jacobian against finite differences of q̈, the
//! linear model's matrices against the Jacobian at the expansion point, the truncations'
//! errors against their order, and one joint against the 1-DoF derivation.

mod common;

use codegen::check::{Rng, TreeEvaluation, TreePoint};
use codegen::mechanics::{Flavour, System};
use codegen::models::derive_flavour;
use codegen::models::tree::{TreeDerivation, derive_tree_flavour};
use common::random_tree;
use model_spec::Spec;

fn shipped(name: &str) -> Spec {
    let path = format!(
        "{}/../model-spec/specs/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Spec::from_path(std::path::Path::new(&path)).unwrap()
}

const TREES: [&str; 3] = ["twin-gyro", "hull-pitch", "gyro-2dof"];

/// One derivation with its numeric evaluation.
struct Case {
    d: TreeDerivation,
    eval: TreeEvaluation,
}

impl Case {
    fn new(spec: &Spec, flavour: Flavour) -> Case {
        let d = derive_tree_flavour(spec, flavour).unwrap();
        let eval = TreeEvaluation::new(&d);
        Case { d, eval }
    }

    fn accelerations(&self, p: &TreePoint) -> Vec<f64> {
        self.eval.accelerations(&p.values(&self.d.system))
    }

    /// `∂q̈/∂x_k` by the fourth-order central difference with step h, x = [q, q̇].
    fn difference(&self, p: &TreePoint, k: usize, h: f64) -> Vec<f64> {
        let n = p.q.len();
        let at = |dx: f64| {
            let mut p = p.clone();
            if k < n {
                p.q[k] += dx;
            } else {
                p.q_dot[k - n] += dx;
            }
            self.accelerations(&p)
        };
        let (a, b, c, d) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
        (0..n)
            .map(|i| (8.0 * (a[i] - b[i]) - (c[i] - d[i])) / (12.0 * h))
            .collect()
    }
}

/// The worst difference between the symbolic Jacobian and finite differences of q̈ over
/// `points` random points, each row relative to the largest entry of that row of
/// `[∂q̈/∂q, ∂q̈/∂q̇]` at the point.
fn jacobian_error(case: &Case, points: usize, rng: &mut Rng) -> f64 {
    let n = case.d.n();
    let mut worst = 0.0f64;
    for _ in 0..points {
        let p = TreePoint::random(&case.d.system, rng);
        let (_, blocks) = case.eval.jacobian(&case.d, &p.values(&case.d.system));
        let columns: Vec<Vec<f64>> = (0..2 * n).map(|k| case.difference(&p, k, 1e-3)).collect();
        for i in 0..n {
            let row: Vec<f64> = (0..2 * n).map(|k| blocks[k / n][i][k % n]).collect();
            let scale = row.iter().fold(1e-9f64, |m, x| m.max(x.abs()));
            for (k, column) in columns.iter().enumerate() {
                worst = worst.max((row[k] - column[i]).abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn the_jacobian_is_the_derivative_of_the_accelerations_on_the_shipped_trees() {
    let mut rng = Rng::new(0x1ac0b);
    for name in TREES {
        for flavour in [Flavour::Specialised, Flavour::Parametric] {
            let case = Case::new(&shipped(name), flavour);
            let worst = jacobian_error(&case, 200, &mut rng);
            eprintln!("{name} ({}): worst {worst:.2e}", flavour.name());
            assert!(worst < 1e-8, "{name} ({flavour:?}): {worst:e}");
        }
    }
}

#[test]
fn the_jacobian_is_the_derivative_of_the_accelerations_on_random_trees() {
    let mut rng = Rng::new(0xd1ff);
    let mut worst = 0.0f64;
    let mut largest = 0;
    for case_no in 0..24u32 {
        let spec = random_tree(&mut rng);
        let flavour = if case_no.is_multiple_of(4) {
            Flavour::Parametric
        } else {
            Flavour::Specialised
        };
        let case = Case::new(&spec, flavour);
        largest = largest.max(case.d.n());
        let e = jacobian_error(&case, 200, &mut rng);
        assert!(e < 1e-7, "case {case_no} ({flavour:?}): {e:e}\n{spec:#?}");
        worst = worst.max(e);
    }
    eprintln!("random trees: worst {worst:.2e}, up to {largest} coordinates");
    assert!(largest >= 4, "the draw reaches 4 coordinates ({largest})");
}

/// c, A and B of the linear model are q̈, its Jacobian and its excitation derivatives
/// at the expansion point (same loads, state, motion and waves zero).
fn check_matrices(case: &Case, rng: &mut Rng) -> f64 {
    let sys = &case.d.system;
    let n = case.d.n();
    let p = TreePoint::random(sys, rng).at_rest();
    let values = p.values(sys);
    let (c, a, b) = case.eval.matrices(&values);
    let (q_ddot, blocks) = case.eval.jacobian(&case.d, &values);
    let mut worst = 0.0f64;
    let mut compare = |x: f64, y: f64, scale: f64| {
        worst = worst.max((x - y).abs() / scale.max(1e-9));
    };
    let scale = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for i in 0..n {
        compare(c[i], q_ddot[i], scale(&q_ddot));
        let jac_row: Vec<f64> = (0..2 * n).map(|k| blocks[k / n][i][k % n]).collect();
        for k in 0..2 * n {
            compare(a[i][k], jac_row[k], scale(&jac_row));
        }
    }
    // B against differences of the full model in each excitation slot.
    let u = case.eval.inputs;
    let slot = |p: &mut TreePoint, m: usize, dx: f64| {
        if m < 9 {
            p.motion[m / 3][m % 3] += dx;
        } else {
            p.wave[m - 9] += dx;
        }
    };
    for m in 0..u {
        let h = if m < 9 { 1e-3 } else { 10.0 };
        let at = |dx: f64| {
            let mut p = p.clone();
            slot(&mut p, m, dx);
            case.accelerations(&p)
        };
        let (f1, f2, f3, f4) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
        let column: Vec<f64> = (0..n)
            .map(|i| (8.0 * (f1[i] - f2[i]) - (f3[i] - f4[i])) / (12.0 * h))
            .collect();
        let free_slot = m < 9 && {
            let r = model_spec::Rotation::ALL[m % 3];
            sys.free_rotations().any(|f| f == r)
        };
        for i in 0..n {
            if free_slot {
                assert_eq!(b[i][m], 0.0, "a free rotation's slot {m} has a zero column");
            } else {
                compare(b[i][m], column[i], scale(&b[i]).max(scale(&column)));
            }
        }
    }
    worst
}

#[test]
fn the_linear_model_is_the_jacobian_at_the_expansion_point() {
    let mut rng = Rng::new(0x11ea);
    let mut worst = 0.0f64;
    for name in TREES {
        for flavour in [Flavour::Specialised, Flavour::Parametric] {
            let case = Case::new(&shipped(name), flavour);
            for _ in 0..20 {
                worst = worst.max(check_matrices(&case, &mut rng));
            }
        }
    }
    for case_no in 0..12u32 {
        let spec = random_tree(&mut rng);
        let flavour = if case_no.is_multiple_of(3) {
            Flavour::Parametric
        } else {
            Flavour::Specialised
        };
        let case = Case::new(&spec, flavour);
        for _ in 0..5 {
            worst = worst.max(check_matrices(&case, &mut rng));
        }
    }
    eprintln!("c, A, B against q̈, the Jacobian and differences at rest: worst {worst:.2e}");
    assert!(worst < 1e-8, "{worst:e}");
}

/// `p` with its state, motion and waves scaled by s (the loads kept).
fn scaled(p: &TreePoint, s: f64) -> TreePoint {
    let scale = |v: &[f64]| v.iter().map(|x| x * s).collect();
    TreePoint {
        q: scale(&p.q),
        q_dot: scale(&p.q_dot),
        motion: p.motion.map(|row| row.map(|x| x * s)),
        wave: scale(&p.wave),
        ..p.clone()
    }
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The errors of the linear and Mathieu models, and of the Mathieu model's mixed part,
/// at the point scaled by s: `(full − linear, full − Mathieu, Δfull − ΔMathieu)`, where
/// `Δf(s) = f(s y, s u) − f(s y, 0) − f(0, s u) + f(0, 0)` is the part of degree ≥ 1 in
/// both y and u.
fn truncation_errors(case: &Case, p: &TreePoint, s: f64) -> [f64; 3] {
    let sys = &case.d.system;
    let both = scaled(p, s);
    let only_y = TreePoint {
        motion: [[0.0; 3]; 3],
        wave: vec![0.0; p.wave.len()],
        ..both.clone()
    };
    let rest = p.at_rest();
    let only_u = TreePoint {
        q: rest.q.clone(),
        q_dot: rest.q_dot.clone(),
        ..both.clone()
    };
    let full = |p: &TreePoint| case.accelerations(p);
    let mathieu = |p: &TreePoint| case.eval.mathieu(&p.values(sys));
    let linear = case.eval.linear(&both.values(sys));
    let mixed = |f: &dyn Fn(&TreePoint) -> Vec<f64>| -> Vec<f64> {
        let (a, b, c, d) = (f(&both), f(&only_y), f(&only_u), f(&rest));
        (0..a.len()).map(|i| a[i] - b[i] - c[i] + d[i]).collect()
    };
    [
        max_difference(&full(&both), &linear),
        max_difference(&full(&both), &mathieu(&both)),
        max_difference(&mixed(&full), &mixed(&mathieu)),
    ]
}

/// Issue: "the Mathieu model agrees with the full one to second order". Shrinking the
/// state, motion and waves by 10 shrinks the linear and Mathieu models' errors by 100
/// (second order), and the error of the Mathieu model's state × excitation part by 1000
/// (it holds those terms exactly; the linear model has none). Measured from s = 1e-4:
/// the Mathieu model's error of second order (the y² and u² terms) can be thousands of
/// times smaller than its third (spin × rate × angle² terms), so from 1e-2 the ratio
/// starts near 1000 and passes through the crossover before it settles at 100.
#[test]
fn the_reduced_models_agree_with_the_full_model_to_second_order() {
    let mut rng = Rng::new(0x2a7e);
    let mut cases = Vec::new();
    for name in TREES {
        for flavour in [Flavour::Specialised, Flavour::Parametric] {
            cases.push((name.to_owned(), Case::new(&shipped(name), flavour), 10));
        }
    }
    for k in 0..6u32 {
        let flavour = if k.is_multiple_of(3) {
            Flavour::Parametric
        } else {
            Flavour::Specialised
        };
        let spec = random_tree(&mut rng);
        cases.push((format!("random tree {k}"), Case::new(&spec, flavour), 5));
    }
    // [min, max] of the ratios e(s)/e(s/10): the second-order errors from s = 1e-4,
    // the third-order one from 1e-2 (further down it would be below the rounding of q̈
    // where q = 0 is no equilibrium and q̈ there is of order 1).
    let mut ratios = [[f64::INFINITY, 0.0f64]; 3];
    for (name, case, points) in &cases {
        for _ in 0..*points {
            let p = TreePoint::random(&case.d.system, &mut rng);
            let e = [1e-2, 1e-3, 1e-4, 1e-5].map(|s| truncation_errors(case, &p, s));
            for (k, (a, b)) in [(2, 3), (2, 3), (0, 1)].into_iter().enumerate() {
                let r = e[a][k] / e[b][k];
                assert!(r.is_finite(), "{name}: {e:?}");
                ratios[k] = [ratios[k][0].min(r), ratios[k][1].max(r)];
            }
        }
    }
    let [lin, mat, mixed] = ratios;
    eprintln!(
        "error ratios for s 1e-4 → 1e-5: linear {:.1}–{:.1}, Mathieu {:.1}–{:.1}; \
         Mathieu's mixed part for s 1e-2 → 1e-3: {:.0}–{:.0}",
        lin[0], lin[1], mat[0], mat[1], mixed[0], mixed[1]
    );
    for r in [lin, mat] {
        assert!(r[0] > 80.0 && r[1] < 125.0, "second order: {ratios:?}");
    }
    assert!(mixed[0] > 800.0, "third order: {ratios:?}");
}

/// The symbol values of a 1-DoF system and of the tree system of the same spec at one
/// point (ε is the tree's only coordinate).
fn one_dof_values(one: &System, p: &TreePoint) -> Vec<f64> {
    let mut v = one.values();
    let mut set = |e, x: f64| {
        if let Some(s) = one.pool.as_symbol(e) {
            v[s.index()] = x;
        }
    };
    set(one.inputs.eps.angle, p.q[0]);
    set(one.inputs.eps.rate, p.q_dot[0]);
    for (a, c) in one.inputs.platform.iter().enumerate() {
        set(c.angle, p.motion[0][a]);
        set(c.rate, p.motion[1][a]);
        set(c.accel, p.motion[2][a]);
    }
    set(one.inputs.c_pto, p.c_pto[0]);
    v
}

/// One joint through the tree path is the 1-DoF derivation: its linear, Mathieu and
/// Jacobian models agree to rounding.
#[test]
fn one_joint_through_the_tree_path_reproduces_the_one_dof_models() {
    use codegen::ModelKind;
    let mut rng = Rng::new(0x1d0f);
    for name in ["horizontal-flywheel", "vertical-flywheel"] {
        let spec = shipped(name);
        for flavour in [Flavour::Specialised, Flavour::Parametric] {
            let one = derive_flavour(&spec, flavour).unwrap();
            let case = Case::new(&spec, flavour);
            assert_eq!(case.d.n(), 1);
            let eval = |kind: ModelKind, v: &[f64]| {
                let m = one.model(kind);
                codegen::expr::Evaluator::new(&one.system.pool, &m.outputs).eval(v)
            };
            let mut worst = 0.0f64;
            for _ in 0..300 {
                let p = TreePoint::random(&case.d.system, &mut rng);
                let (v1, v) = (one_dof_values(&one.system, &p), p.values(&case.d.system));
                let (_, blocks) = case.eval.jacobian(&case.d, &v);
                let pairs = [
                    (eval(ModelKind::Linear, &v1)[0], case.eval.linear(&v)[0]),
                    (eval(ModelKind::Mathieu, &v1)[0], case.eval.mathieu(&v)[0]),
                    (eval(ModelKind::Jacobian, &v1)[0], blocks[0][0][0]),
                    (eval(ModelKind::Jacobian, &v1)[1], blocks[1][0][0]),
                ];
                for (a, b) in pairs {
                    worst = worst.max((a - b).abs() / a.abs().max(b.abs()).max(1.0));
                }
            }
            eprintln!("{name} ({}): worst {worst:.2e}", flavour.name());
            assert!(worst < 1e-12, "{name} ({flavour:?}): {worst:e}");
        }
    }
}
