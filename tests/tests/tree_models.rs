//! The generated Jacobian, linear and Mathieu models of every shipped tree against the
//! symbolic derivation evaluated numerically, in both flavours; and the reduced models
//! run by the engine, reached through the registry.

use std::ops::ControlFlow;

use codegen::check::{Rng, TreeEvaluation, TreePoint};
use codegen::mechanics::Flavour;
use codegen::models::tree::derive_tree_flavour;
use gyro_engine::equations::ModelKind;
use gyro_engine::excitation::Harmonic;
use gyro_engine::generated::{gyro_2dof, hull_pitch, twin_gyro, visit_tree_kind};
use gyro_engine::integrate::{GridSampler, Options};
use gyro_engine::model::{Dynamics, Loads, PlatformMotion, TreeJacobian, TreeVisitor};
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::Integrator;
use gyro_engine::simulate::tree::{TreeRunConfig, WaveMoments, run_tree};
use model_spec::Spec;

fn shipped(name: &str) -> Spec {
    let path = format!(
        "{}/../model-spec/specs/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Spec::from_path(std::path::Path::new(&path)).unwrap()
}

/// The same structure with other numbers: the generated models run parametric.
fn changed(mut spec: Spec) -> Spec {
    for j in &mut spec.joint {
        j.friction *= 1.3;
        j.offset[2] += 0.2;
    }
    for b in &mut spec.body {
        b.mass *= 1.1;
        b.offset[1] += 0.05;
    }
    if let Some(h) = spec.platform.hull.as_mut() {
        h.stiffness = h.stiffness.map(|k| k * 0.9);
        h.cog[2] -= 0.3;
    }
    spec
}

/// Pairs (generated, symbolic) collected per output, compared at the end.
#[derive(Default)]
struct Agreement {
    pairs: Vec<Vec<(f64, f64)>>,
}

impl Agreement {
    fn add(&mut self, k: usize, generated: f64, symbolic: f64) {
        if self.pairs.len() <= k {
            self.pairs.resize(k + 1, Vec::new());
        }
        self.pairs[k].push((generated, symbolic));
    }

    /// The worst difference, each output's measured against the larger of the two
    /// values and a thousandth of its range over the points (where an output crosses
    /// zero its value is a small difference of large terms).
    fn worst(&self) -> f64 {
        let mut worst = 0.0f64;
        for output in &self.pairs {
            let range = output.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
            for &(a, b) in output {
                let scale = a.abs().max(b.abs()).max(1e-3 * range).max(1e-300);
                let d = (a - b).abs() / scale;
                worst = if d.is_nan() {
                    f64::INFINITY
                } else {
                    worst.max(d)
                };
            }
        }
        worst
    }
}

/// What a generated module offers, as plain numbers, at one point.
struct Generated {
    flavour: &'static str,
    full: Vec<f64>,
    jacobian: [Vec<Vec<f64>>; 2],
    linear: Vec<f64>,
    mathieu: Vec<f64>,
    /// c, A and B of `LinearModel::state_space`, all rows.
    state_space: (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>),
    /// `LinearModel`'s Jacobian.
    linear_jacobian: [Vec<Vec<f64>>; 2],
}

fn rows<const N: usize, const M: usize>(m: &[[f64; M]; N]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

/// Evaluates module `$m`'s models for `$spec` at the point `$p`.
macro_rules! generated {
    ($m:ident, $spec:expr, $p:expr) => {{
        let params = $m::Params::from_spec($spec);
        let (full, linear, mathieu) = (
            $m::Model::new(&params),
            $m::LinearModel::new(&params),
            $m::MathieuModel::new(&params),
        );
        let p: &TreePoint = $p;
        let q: [f64; $m::N] = std::array::from_fn(|i| p.q[i]);
        let q_dot: [f64; $m::N] = std::array::from_fn(|i| p.q_dot[i]);
        let motion = PlatformMotion {
            angle: p.motion[0],
            rate: p.motion[1],
            accel: p.motion[2],
        };
        let loads = Loads {
            c_pto: &p.c_pto,
            wave: &p.wave,
            locked: &p.locked,
        };
        let (jq, jqd) = full.jacobian(&q, &q_dot, &motion, &loads);
        let (lq, lqd) = linear.jacobian(&q, &q_dot, &motion, &loads);
        let s = linear.state_space(&loads);
        Generated {
            flavour: full.flavour_name(),
            full: full.accelerations(&q, &q_dot, &motion, &loads).to_vec(),
            jacobian: [rows(&jq), rows(&jqd)],
            linear: linear.accelerations(&q, &q_dot, &motion, &loads).to_vec(),
            mathieu: mathieu.accelerations(&q, &q_dot, &motion, &loads).to_vec(),
            state_space: (s.c.to_vec(), rows(&s.a), rows(&s.b)),
            linear_jacobian: [rows(&lq), rows(&lqd)],
        }
    }};
}

/// Compares a module's generated models with the symbolic derivation of `spec` at 200
/// random points; returns the worst difference.
fn compare(spec: &Spec, at: &dyn Fn(&TreePoint) -> Generated, flavour: &str) -> f64 {
    let d = derive_tree_flavour(spec, Flavour::Specialised).unwrap();
    let eval = TreeEvaluation::new(&d);
    let n = d.n();
    let mut rng = Rng::new(0x9e7);
    let mut agree = Agreement::default();
    for _ in 0..200 {
        let p = TreePoint::random(&d.system, &mut rng);
        let g = at(&p);
        assert_eq!(g.flavour, flavour);
        let v = p.values(&d.system);
        let (_, blocks) = eval.jacobian(&d, &v);
        let (c, a, b) = eval.matrices(&v);
        let mut k = 0;
        let mut add = |x: f64, y: f64| {
            agree.add(k, x, y);
            k += 1;
        };
        let reference = [eval.accelerations(&v), eval.linear(&v), eval.mathieu(&v)];
        for (got, want) in [&g.full, &g.linear, &g.mathieu].into_iter().zip(&reference) {
            for i in 0..n {
                add(got[i], want[i]);
            }
        }
        for blk in 0..2 {
            for i in 0..n {
                for j in 0..n {
                    add(g.jacobian[blk][i][j], blocks[blk][i][j]);
                    add(g.linear_jacobian[blk][i][j], a[i][blk * n + j]);
                }
            }
        }
        let (gc, ga, gb) = &g.state_space;
        for i in 0..n {
            assert_eq!(gc[i], 0.0, "the q rows of c");
            add(gc[n + i], c[i]);
            for j in 0..2 * n {
                assert_eq!(ga[i][j], if j == n + i { 1.0 } else { 0.0 }, "[0 I]");
                add(ga[n + i][j], a[i][j]);
            }
            for m in 0..b[i].len() {
                assert_eq!(gb[i][m], 0.0, "the q rows of B");
                add(gb[n + i][m], b[i][m]);
            }
        }
    }
    agree.worst()
}

#[test]
fn the_generated_tree_models_equal_the_symbolic_evaluation() {
    let mut report = Vec::new();
    for name in ["twin-gyro", "hull-pitch", "gyro-2dof"] {
        for (spec, flavour) in [
            (shipped(name), "specialised"),
            (changed(shipped(name)), "parametric"),
        ] {
            assert_eq!(
                spec.structure_fingerprint(),
                shipped(name).structure_fingerprint()
            );
            let at = |p: &TreePoint| match name {
                "twin-gyro" => generated!(twin_gyro, &spec, p),
                "hull-pitch" => generated!(hull_pitch, &spec, p),
                _ => generated!(gyro_2dof, &spec, p),
            };
            let worst = compare(&spec, &at, flavour);
            report.push(format!("{name} {flavour} {worst:.1e}"));
            assert!(worst < 1e-10, "{name} ({flavour}): {worst:e}");
        }
    }
    eprintln!("generated against symbolic: {}", report.join(", "));
}

/// A short run from rest under a small harmonic platform motion and wave moment: the
/// sampled states.
struct SmallRun<'a> {
    excitation: &'a Harmonic,
    wave: f64,
}

impl TreeVisitor for SmallRun<'_> {
    type Output = (&'static str, Vec<Vec<f64>>);

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Sync>(
        self,
        model: &D,
        ptos: usize,
        waves: usize,
        locked: usize,
    ) -> Self::Output {
        let cfg = TreeRunConfig::<S> {
            t0: 0.0,
            t_end: 20.0,
            y0: [0.0; S],
            pto: vec![PtoLaw::Constant(4000.0); ptos],
            control: Vec::new(),
            wave: WaveMoments {
                amplitude: vec![self.wave; waves],
                period: 6.0,
            },
            locked: vec![0.0; locked],
            integrator: Integrator::Dop853(Options::with_tolerances(1e-11, 1e-11)),
        };
        let mut states = Vec::new();
        let mut grid = GridSampler::new(0.1, |_t, y: [f64; S]| {
            states.push(y.to_vec());
            ControlFlow::Continue(())
        });
        run_tree(model, self.excitation, &cfg, &mut grid).unwrap();
        (model.name(), states)
    }
}

/// The registry hands out the linear and Mathieu models of every shipped tree, the
/// engine runs them, and under a small excitation (roll and pitch 0.005°, a wave moment
/// of 10³ N m on a free hull, 20 s from rest) they follow the full model. The linear
/// model's error is first order in the response: the gyroscopic precession turns the
/// motion into a gimbal angle ε forty times larger, and roll rate times ε, a parametric
/// term, is what it lacks (measured 4.6e-3 and 6.7e-3 of the swing for twin-gyro and
/// hull-pitch, 10× less for 10× less amplitude); the Mathieu model has it (1.6e-5,
/// 1.1e-4: hull-pitch's pendulum gives the free hull a constant acceleration at q = 0,
/// and with the pendulum hanging below the pivot instead it is 2.4e-5).
#[test]
fn the_reduced_tree_models_run_and_follow_the_full_model_at_small_amplitude() {
    let excitation = Harmonic::from_degrees([0.005, 0.005, 0.0], 6.0).unwrap();
    for name in ["twin-gyro", "hull-pitch", "gyro-2dof"] {
        let spec = shipped(name);
        let run = |kind: ModelKind| {
            let v = SmallRun {
                excitation: &excitation,
                wave: 1e3,
            };
            visit_tree_kind(&spec, kind, v)
                .ok()
                .expect("a generated tree")
        };
        let (full_name, full) = run(ModelKind::Full);
        assert_eq!(full_name, "full");
        let swing = full.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(swing > 1e-4, "{name}: the excitation moves it ({swing})");
        for kind in [ModelKind::Linear, ModelKind::Mathieu] {
            let (got, states) = run(kind);
            assert_eq!(got, kind.name());
            let d = states
                .iter()
                .zip(&full)
                .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
                .fold(0.0f64, f64::max);
            eprintln!("{name} {got}: {:.2e} of the swing {swing:.2e}", d / swing);
            let bound = if kind == ModelKind::Linear {
                2e-2
            } else {
                1e-3
            };
            assert!(d < bound * swing, "{name} {got}: {d:e} of {swing:e}");
        }
        let v = SmallRun {
            excitation: &excitation,
            wave: 0.0,
        };
        assert!(visit_tree_kind(&spec, ModelKind::Handwritten, v).is_err());
    }
}
