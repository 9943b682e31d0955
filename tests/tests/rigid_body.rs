//! The runtime rigid-body algorithm (`gyro_engine::handwritten::TreeModel`: CRBA and RNEA
//! written from Featherstone's book) against the symbolic derivation's two routes on
//! random trees and the shipped specs, against the one-gimbal hand-written model, and
//! against the generated tree models. The derivation and the runtime algorithm share no
//! code, so their agreement checks both.

use codegen::check::Rng;
use codegen::expr::{Evaluator, ExprId};
use codegen::mechanics::Flavour;
use codegen::mechanics::tree::{
    TreeEquations, TreeSystem, reaction_moment, subtree_momenta, tree_plain_lagrange,
    tree_quasi_coordinates,
};
use gyro_engine::generated::{gyro_2dof, hull_pitch, twin_gyro};
use gyro_engine::handwritten::{Handwritten, TreeDynamics, TreeModel};
use gyro_engine::model::{Dynamics, EquationOfMotion, Loads, PlatformMotion};
use model_spec::{Body, Hull, Joint, Rotation, Spec, Spin};
use tests::read;

/// What the comparison demands: 1e-10 of each output's largest magnitude over the points.
const TOLERANCE: f64 = 1e-10;

// ---------------------------------------------------------------- random trees

fn unit(rng: &mut Rng) -> [f64; 3] {
    loop {
        let v = [0, 1, 2].map(|_| rng.uniform(-1.0, 1.0));
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.2 {
            return v.map(|x| x / n);
        }
    }
}

fn vec3(rng: &mut Rng, r: f64) -> [f64; 3] {
    [0, 1, 2].map(|_| rng.uniform(-r, r))
}

/// A random valid body on `frame` (as codegen/tests/tree.rs draws them): inertias
/// satisfying the triangle inequality, spinning ones axisymmetric about their spin axis
/// (a coordinate axis or, for a spherical body, any axis).
fn body(rng: &mut Rng, frame: &str, i: usize) -> Body {
    let (a, b) = (rng.uniform(1.0, 100.0), rng.uniform(1.0, 100.0));
    let t = rng.uniform(0.0, 1.0);
    let mut inertia = [a, b, (a - b).abs() + t * (a + b - (a - b).abs())];
    let spin = match rng.next_u64() % 4 {
        0 => {
            let k = (rng.next_u64() % 3) as usize;
            inertia = [a; 3];
            inertia[k] = (2.0 * a * t).max(1e-2);
            let mut axis = [0.0; 3];
            axis[k] = 1.0;
            Some(Spin {
                axis,
                rate: rng.uniform(-200.0, 200.0),
            })
        }
        1 => {
            inertia = [a; 3];
            Some(Spin {
                axis: unit(rng),
                rate: rng.uniform(-200.0, 200.0),
            })
        }
        _ => None,
    };
    Body {
        name: format!("b{i}"),
        frame: frame.to_owned(),
        mass: rng.uniform(1.0, 5000.0),
        inertia,
        offset: vec3(rng, 1.5),
        spin,
    }
}

/// Whether joint `j`'s subtree holds a body.
fn carries_a_body(spec: &Spec, j: usize) -> bool {
    let name = &spec.joint[j].name;
    spec.body.iter().any(|b| &b.frame == name)
        || spec
            .joint
            .iter()
            .enumerate()
            .any(|(c, child)| &child.parent == name && carries_a_body(spec, c))
}

/// A random tree, codegen/tests/tree.rs's draw with more: 1 to 4 joints, each on the
/// platform or an earlier one (sometimes locked), tilted axes, offsets, 1 to 5 bodies on
/// random joints, sometimes free platform rotations with a hull and then sometimes a
/// (possibly spinning) body on the platform too; half of the trees have their joints
/// shuffled in the file, so that parents may come after their children (the coordinates
/// follow the file, the locked angles the parents-first order).
fn random_tree(rng: &mut Rng) -> Spec {
    let mut spec = Spec::default_spec();
    let n_joints = 1 + (rng.next_u64() % 4) as usize;
    spec.joint = (0..n_joints)
        .map(|j| {
            let parent = if j == 0 {
                0
            } else {
                (rng.next_u64() % (j as u64 + 1)) as usize
            };
            Joint {
                name: format!("j{j}"),
                parent: if parent == 0 {
                    "platform".to_owned()
                } else {
                    format!("j{}", parent - 1)
                },
                axis: unit(rng),
                offset: vec3(rng, 2.0),
                friction: rng.uniform(0.0, 3000.0),
                damping: 0.0,
                locked: j > 0 && rng.next_u64().is_multiple_of(5),
                control: None,
            }
        })
        .collect();
    let frames: Vec<String> = std::iter::once("platform".to_owned())
        .chain(spec.joint.iter().map(|j| j.name.clone()))
        .collect();
    let n_bodies = 1 + (rng.next_u64() % 5) as usize;
    spec.body = (0..n_bodies)
        .map(|i| {
            let f = 1 + (rng.next_u64() % n_joints as u64) as usize;
            body(rng, &frames[f], i)
        })
        .collect();
    // Every unlocked joint carries something, or its angle would have no inertia.
    for j in 0..n_joints {
        if !spec.joint[j].locked && !carries_a_body(&spec, j) {
            let b = body(rng, &frames[j + 1], spec.body.len());
            spec.body.push(b);
        }
    }
    if rng.next_u64().is_multiple_of(3) {
        let mut free: Vec<Rotation> = Rotation::ALL
            .into_iter()
            .filter(|_| rng.next_u64().is_multiple_of(2))
            .collect();
        if free.is_empty() {
            free.push(Rotation::Pitch);
        }
        spec.platform.free = free;
        let (a, b) = (rng.uniform(1e3, 1e5), rng.uniform(1e3, 1e5));
        let c = (a - b).abs() + 0.5 * (a + b - (a - b).abs());
        spec.platform.hull = Some(Hull {
            mass: rng.uniform(1e3, 1e5),
            inertia: [a, b, c],
            cog: vec3(rng, 1.0),
            stiffness: [0, 1, 2].map(|_| rng.uniform(0.0, 1e6)),
            damping: [0, 1, 2].map(|_| rng.uniform(0.0, 1e4)),
            added_inertia: [0, 1, 2].map(|_| rng.uniform(0.0, 1e4)),
            hydro: None,
        });
        // A body on a free platform moves with it.
        if rng.next_u64().is_multiple_of(2) {
            let b = body(rng, "platform", spec.body.len());
            spec.body.push(b);
        }
    }
    if rng.next_u64().is_multiple_of(2) {
        // Fisher–Yates on the file order; the parents are names, so the tree is the same.
        for i in (1..spec.joint.len()).rev() {
            let k = (rng.next_u64() % (i as u64 + 1)) as usize;
            spec.joint.swap(i, k);
        }
    }
    spec.validate().unwrap_or_else(|e| panic!("{e}: {spec:?}"));
    spec
}

// ---------------------------------------------------------------- one point

/// The runtime inputs at one point, as the engine takes them.
struct Point {
    q: Vec<f64>,
    q_dot: Vec<f64>,
    motion: PlatformMotion,
    c_pto: Vec<f64>,
    wave: Vec<f64>,
    locked: Vec<f64>,
}

impl Point {
    fn loads(&self) -> Loads<'_> {
        Loads {
            c_pto: &self.c_pto,
            wave: &self.wave,
            locked: &self.locked,
        }
    }
}

/// Joint angles over a whole turn, platform angles within ±0.6 rad, rates and prescribed
/// accelerations of order one, c_PTO ∈ [0, 10⁴], wave moments of order 10⁵ N m.
fn random_point(sys: &TreeSystem, rng: &mut Rng) -> Point {
    let free = sys.free_rotations().count();
    let n = sys.coordinates.len();
    let mut motion = PlatformMotion::default();
    for k in 0..3 {
        motion.angle[k] = rng.uniform(-0.6, 0.6);
        motion.rate[k] = rng.uniform(-1.5, 1.5);
        motion.accel[k] = rng.uniform(-1.5, 1.5);
    }
    Point {
        q: (0..n)
            .map(|c| {
                let r = if c < free { 0.6 } else { std::f64::consts::PI };
                rng.uniform(-r, r)
            })
            .collect(),
        q_dot: (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect(),
        motion,
        c_pto: (free..n).map(|_| rng.uniform(0.0, 1e4)).collect(),
        wave: (0..free).map(|_| rng.uniform(-1e5, 1e5)).collect(),
        locked: sys
            .locked_joints()
            .map(|_| rng.uniform(-3.0, 3.0))
            .collect(),
    }
}

/// The derivation's symbol values at a point: parameters at their spec values; the
/// coordinates `q_<joint>` / `roll`… with `_dot` and (for the reaction) `_ddot`; the
/// prescribed platform's angles, rates and accelerations; `c_pto_<joint>` in coordinate
/// order, `wave_<rotation>`, `locked_<joint>` in frame (parents-first) order.
fn symbol_values(sys: &TreeSystem, p: &Point, q_ddot: Option<&[f64]>) -> Vec<f64> {
    let mut v = sys.values();
    let mut set = |e: ExprId, x: f64| {
        if let Some(s) = sys.pool.as_symbol(e) {
            v[s.index()] = x;
        }
    };
    for (k, c) in sys.platform.iter().enumerate() {
        set(c.angle, p.motion.angle[k]);
        set(c.rate, p.motion.rate[k]);
        set(c.accel, p.motion.accel[k]);
    }
    // After the motion: a free rotation's symbols are the coordinate's.
    for (c, g) in sys.coordinates.iter().enumerate() {
        set(g.symbols.angle, p.q[c]);
        set(g.symbols.rate, p.q_dot[c]);
        set(g.symbols.accel, q_ddot.map_or(0.0, |a| a[c]));
    }
    for (i, f) in sys.joint_coordinates().enumerate() {
        set(sys.frames[f].c_pto, p.c_pto[i]);
    }
    for (i, r) in sys.free_rotations().enumerate() {
        set(sys.wave[r.index()], p.wave[i]);
    }
    for (i, f) in sys.locked_joints().enumerate() {
        set(sys.frames[f].angle.angle, p.locked[i]);
    }
    v
}

/// x solving `m x = b` (row-major n×n) by Gaussian elimination with partial pivoting: the
/// routes' accelerations, independently of the model's Cholesky.
fn solve(m: &[f64], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row = m[i * n..(i + 1) * n].to_vec();
            row.push(b[i]);
            row
        })
        .collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .expect("a row");
        a.swap(k, p);
        let (pivot, below) = a.split_at_mut(k + 1);
        let pivot = &pivot[k];
        for row in below {
            let f = row[k] / pivot[k];
            for (x, p) in row.iter_mut().zip(pivot).skip(k) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (a[i][n] - s) / a[i][i];
    }
    x
}

// ---------------------------------------------------------------- comparison

/// Sample rows of outputs from several sources, compared output by output, each relative
/// to its largest magnitude over the points and the sources (M and F cross zero).
#[derive(Default)]
struct Samples {
    /// Per source, per point, the outputs.
    rows: Vec<Vec<Vec<f64>>>,
}

impl Samples {
    fn push(&mut self, source: usize, row: Vec<f64>) {
        if self.rows.len() <= source {
            self.rows.resize(source + 1, Vec::new());
        }
        self.rows[source].push(row);
    }

    /// The largest difference between sources `a` and `b`. Each output is measured
    /// against its largest magnitude over the points and all sources (M and F cross
    /// zero), but not less than a thousandth of the largest magnitude of any of the
    /// outputs (all of one kind: kg m², N m or rad/s²), so that the rounding of an entry
    /// that is identically zero (orthogonal axes, decoupled branches) is not divided by
    /// nothing.
    fn worst(&self, a: usize, b: usize) -> f64 {
        let outputs = self.rows[a].first().map_or(0, Vec::len);
        let largest: Vec<f64> = (0..outputs)
            .map(|i| {
                self.rows
                    .iter()
                    .flatten()
                    .fold(0.0f64, |m, r| m.max(r[i].abs()))
            })
            .collect();
        let floor = 1e-3 * largest.iter().fold(1e-9f64, |m, &x| m.max(x));
        let mut worst = 0.0f64;
        for (ra, rb) in self.rows[a].iter().zip(&self.rows[b]) {
            for i in 0..outputs {
                worst = worst.max((ra[i] - rb[i]).abs() / largest[i].max(floor));
            }
        }
        worst
    }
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

/// The worst relative differences of the model from the routes at `points` random points:
/// M, F, q̈ (the model against route 1 and route 2, the larger), and the reaction on the
/// platform against route 1's at route 1's accelerations.
#[derive(Clone, Copy, Debug, Default)]
struct Worst {
    mass: f64,
    force: f64,
    accel: f64,
    reaction: f64,
}

impl Worst {
    fn max(self, o: Worst) -> Worst {
        Worst {
            mass: self.mass.max(o.mass),
            force: self.force.max(o.force),
            accel: self.accel.max(o.accel),
            reaction: self.reaction.max(o.reaction),
        }
    }

    fn all(&self) -> f64 {
        self.mass.max(self.force).max(self.accel).max(self.reaction)
    }
}

/// `model` (built from a spec whose structure and numbers may differ from `spec`'s, to
/// see that a difference shows) against the routes of `spec`.
fn against_routes(
    spec: &Spec,
    model: &TreeModel,
    flavour: Flavour,
    points: usize,
    rng: &mut Rng,
) -> Worst {
    let mut sys = TreeSystem::new(spec, flavour).unwrap();
    let (r1, k) = tree_quasi_coordinates(&mut sys);
    let r2 = tree_plain_lagrange(&mut sys);
    let sub = subtree_momenta(&mut sys, &k);
    let reaction = reaction_moment(&mut sys, &k, &sub);
    let n = sys.coordinates.len();
    assert_eq!(model.len(), n);
    let all: Vec<ExprId> = outputs(&r1).into_iter().chain(outputs(&r2)).collect();
    let ev = Evaluator::new(&sys.pool, &all);
    let ev_reaction = Evaluator::new(&sys.pool, &reaction);
    let (mut mass, mut force, mut accel, mut react) = (
        Samples::default(),
        Samples::default(),
        Samples::default(),
        Samples::default(),
    );
    for _ in 0..points {
        let p = random_point(&sys, rng);
        let loads = p.loads();
        let v = ev.eval(&symbol_values(&sys, &p, None));
        let (v1, v2) = v.split_at(n * n + n);
        for (source, r) in [v1, v2].into_iter().enumerate() {
            let (m, f) = r.split_at(n * n);
            mass.push(source, m.to_vec());
            force.push(source, f.to_vec());
            accel.push(source, solve(m, f));
        }
        mass.push(2, model.mass_matrix(&p.q, &p.motion, &loads));
        force.push(
            2,
            model.generalized_force(&p.q, &p.q_dot, &p.motion, &loads),
        );
        accel.push(2, model.accelerations(&p.q, &p.q_dot, &p.motion, &loads));
        let q_ddot = solve(&v1[..n * n], &v1[n * n..]);
        react.push(0, ev_reaction.eval(&symbol_values(&sys, &p, Some(&q_ddot))));
        react.push(
            1,
            model
                .reaction(&p.q, &p.q_dot, &q_ddot, &p.motion, &loads)
                .to_vec(),
        );
    }
    // Sources: route 1, route 2, the model; the model against both routes.
    let against = |s: &Samples| s.worst(2, 0).max(s.worst(2, 1));
    Worst {
        mass: against(&mass),
        force: against(&force),
        accel: against(&accel),
        reaction: react.worst(1, 0),
    }
}

#[test]
fn the_rigid_body_algorithm_agrees_with_both_routes_on_random_trees() {
    let mut rng = Rng::new(0x5b1d);
    let mut worst = Worst::default();
    let (mut sizes, mut free, mut spins, mut locked, mut on_platform, mut shuffled) =
        ([0usize; 8], 0, 0, 0, 0, 0);
    for case in 0..60u32 {
        let spec = random_tree(&mut rng);
        let flavour = if case.is_multiple_of(3) {
            Flavour::Parametric
        } else {
            Flavour::Specialised
        };
        let model = TreeModel::new(&spec).unwrap();
        let w = against_routes(&spec, &model, flavour, 1000, &mut rng);
        assert!(
            w.all() < TOLERANCE,
            "case {case} ({flavour:?}): {w:?}\n{spec:#?}"
        );
        worst = worst.max(w);
        sizes[spec.coordinates().len()] += 1;
        free += usize::from(!spec.platform.free.is_empty());
        spins += usize::from(spec.body.iter().any(|b| b.spin.is_some()));
        locked += usize::from(spec.joint.iter().any(|j| j.locked));
        on_platform += usize::from(spec.body.iter().any(|b| b.frame == "platform"));
        shuffled += usize::from(
            spec.joints_parents_first().unwrap() != (0..spec.joint.len()).collect::<Vec<_>>(),
        );
    }
    println!(
        "worst relative differences over 60 trees × 1000 points: {worst:?}; \
         coordinates {sizes:?}, {free} free, {spins} spinning, {locked} locked, \
         {on_platform} with platform bodies, {shuffled} not parents first"
    );
    // The draw covers what it claims.
    assert!(
        sizes[4..].iter().sum::<usize>() > 3
            && free > 10
            && spins > 30
            && locked > 5
            && on_platform > 3
            && shuffled > 5,
        "{sizes:?}, {free} free, {spins} spinning, {locked} locked, {on_platform} on the \
         platform, {shuffled} shuffled"
    );
}

/// The shipped specs (the default's one gimbal, the vertical flywheel, the twin gyro, the
/// hull free in pitch, the two-axis gyro) against both routes.
#[test]
fn the_shipped_specs_agree_with_both_routes() {
    let mut rng = Rng::new(17);
    for name in [
        "horizontal-flywheel",
        "vertical-flywheel",
        "twin-gyro",
        "hull-pitch",
        "gyro-2dof",
    ] {
        let spec = shipped(name);
        let model = TreeModel::new(&spec).unwrap();
        let w = against_routes(&spec, &model, Flavour::Specialised, 1000, &mut rng);
        println!("{name}: {w:?}");
        assert!(w.all() < TOLERANCE, "{name}: {w:?}");
    }
}

/// The comparison is not blind: a model without the spins, with half the gravity (a spec's
/// gravity must be positive), or without the hull's added inertia is told apart from the
/// routes of the spec that has them.
#[test]
fn the_comparison_sees_spins_gravity_and_added_inertia() {
    let mut rng = Rng::new(3);
    let spec = shipped("hull-pitch");
    let mut no_spin = spec.clone();
    no_spin.body.iter_mut().for_each(|b| b.spin = None);
    let mut half_gravity = spec.clone();
    half_gravity.model.gravity *= 0.5;
    let mut no_added = spec.clone();
    no_added.platform.hull.as_mut().unwrap().added_inertia = [0.0; 3];
    for (what, wrong) in [
        ("spin", no_spin),
        ("full gravity", half_gravity),
        ("added inertia", no_added),
    ] {
        let model = TreeModel::new(&wrong).unwrap();
        let w = against_routes(&spec, &model, Flavour::Specialised, 50, &mut rng);
        println!("without the {what}: {w:?}");
        assert!(w.all() > 1e-4, "without the {what}: {w:?}");
    }
}

fn shipped(name: &str) -> Spec {
    let path = format!("model-spec/specs/{name}.toml");
    let text = String::from_utf8(read(&path)).unwrap();
    Spec::from_toml_str(&text, &path).unwrap()
}

// ---------------------------------------------------------------- other twins

/// The default spec's one gimbal: the tree algorithm is the hand-written vector form.
#[test]
fn the_default_spec_is_the_hand_written_model() {
    let spec = Spec::default_spec();
    let model = TreeModel::new(&spec).unwrap();
    let hand = Handwritten::new(&spec).unwrap();
    let mut rng = Rng::new(11);
    let mut s = Samples::default();
    for _ in 0..1000 {
        let mut motion = PlatformMotion::default();
        for k in 0..3 {
            motion.angle[k] = rng.uniform(-0.6, 0.6);
            motion.rate[k] = rng.uniform(-1.5, 1.5);
            motion.accel[k] = rng.uniform(-1.5, 1.5);
        }
        let (eps, eps_dot, c) = (
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(0.0, 1e4),
        );
        let loads = Loads {
            c_pto: &[c],
            ..Loads::default()
        };
        s.push(
            0,
            vec![
                hand.mass_matrix(),
                hand.generalized_force(eps, eps_dot, &motion, c),
                hand.eps_ddot(eps, eps_dot, &motion, c),
            ],
        );
        s.push(
            1,
            vec![
                model.mass_matrix(&[eps], &motion, &loads)[0],
                model.generalized_force(&[eps], &[eps_dot], &motion, &loads)[0],
                model.accelerations(&[eps], &[eps_dot], &motion, &loads)[0],
            ],
        );
    }
    let worst = s.worst(1, 0);
    println!("default spec against the hand-written model: {worst:e}");
    assert!(worst < TOLERANCE, "{worst:e}");
}

/// The generated models of the shipped two-coordinate trees (specialised, route 1, an
/// unrolled LDLᵀ) against [`TreeDynamics`] through the engine's `Dynamics<2>`: the
/// accelerations and the reaction at them.
#[test]
fn the_generated_tree_models_agree_with_the_rigid_body_algorithm() {
    fn compare<G: Dynamics<2>>(name: &str, generated: &G, rng: &mut Rng) {
        let spec = shipped(name);
        let model = TreeDynamics::<2>::new(&spec).unwrap();
        assert_eq!(model.coordinates(), generated.coordinates());
        let free = spec.platform.free.len();
        let mut s = Samples::default();
        for _ in 0..1000 {
            let mut motion = PlatformMotion::default();
            for k in 0..3 {
                motion.angle[k] = rng.uniform(-0.6, 0.6);
                motion.rate[k] = rng.uniform(-1.5, 1.5);
                motion.accel[k] = rng.uniform(-1.5, 1.5);
            }
            let q = [0, 1].map(|c| rng.uniform(-3.0, 3.0) * if c < free { 0.2 } else { 1.0 });
            let q_dot = [0, 1].map(|_| rng.uniform(-2.0, 2.0));
            let c_pto: Vec<f64> = (free..2).map(|_| rng.uniform(0.0, 1e4)).collect();
            let wave: Vec<f64> = (0..free).map(|_| rng.uniform(-1e6, 1e6)).collect();
            let loads = Loads {
                c_pto: &c_pto,
                wave: &wave,
                locked: &[],
            };
            for (source, d) in [generated as &dyn Dyn, &model as &dyn Dyn]
                .into_iter()
                .enumerate()
            {
                let a = d.accelerations(&q, &q_dot, &motion, &loads);
                let r = d.reaction(&q, &q_dot, &a, &motion, &loads);
                s.push(source, a.into_iter().chain(r).collect());
            }
        }
        let worst = s.worst(1, 0);
        println!("{name}: generated against the rigid-body algorithm: {worst:e}");
        assert!(worst < TOLERANCE, "{name}: {worst:e}");
    }
    /// `Dynamics<2>` as a trait object, to loop over the two models.
    trait Dyn {
        fn accelerations(
            &self,
            q: &[f64; 2],
            v: &[f64; 2],
            m: &PlatformMotion,
            l: &Loads<'_>,
        ) -> [f64; 2];
        fn reaction(
            &self,
            q: &[f64; 2],
            v: &[f64; 2],
            a: &[f64; 2],
            m: &PlatformMotion,
            l: &Loads<'_>,
        ) -> [f64; 3];
    }
    impl<D: Dynamics<2>> Dyn for D {
        fn accelerations(
            &self,
            q: &[f64; 2],
            v: &[f64; 2],
            m: &PlatformMotion,
            l: &Loads<'_>,
        ) -> [f64; 2] {
            Dynamics::accelerations(self, q, v, m, l)
        }
        fn reaction(
            &self,
            q: &[f64; 2],
            v: &[f64; 2],
            a: &[f64; 2],
            m: &PlatformMotion,
            l: &Loads<'_>,
        ) -> [f64; 3] {
            Dynamics::reaction(self, q, v, a, m, l)
        }
    }
    let mut rng = Rng::new(23);
    let p = |name: &str| shipped(name);
    compare(
        "twin-gyro",
        &twin_gyro::Model::new(&twin_gyro::Params::from_spec(&p("twin-gyro"))),
        &mut rng,
    );
    compare(
        "hull-pitch",
        &hull_pitch::Model::new(&hull_pitch::Params::from_spec(&p("hull-pitch"))),
        &mut rng,
    );
    compare(
        "gyro-2dof",
        &gyro_2dof::Model::new(&gyro_2dof::Params::from_spec(&p("gyro-2dof"))),
        &mut rng,
    );
}
