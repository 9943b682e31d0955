//! The physics of the generated multi-body models, run by the engine: what must hold
//! whatever the derivation — an energy-like integral without damping or forcing,
//! symmetry, and the limit of an immovable hull.

use std::ops::ControlFlow;

use codegen::expr::{Evaluator, ExprId};
use codegen::mechanics::Flavour;
use codegen::mechanics::tree::{TreeKinematics, TreeSystem, kinetic_energy, potential_energy};
use gyro_engine::equations::{Equations, ModelKind};
use gyro_engine::excitation::{Excitation, Harmonic};
use gyro_engine::generated::visit_tree;
use gyro_engine::integrate::{GridSampler, Options};
use gyro_engine::model::{Dynamics, EquationOfMotion, PlatformMotion, TreeVisitor};
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::tree::{TreeRunConfig, WaveMoments, reaction_at, run_tree};
use gyro_engine::simulate::{self, Integrator, RunConfig};
use model_spec::Spec;

fn shipped(name: &str) -> Spec {
    let path = format!(
        "{}/../model-spec/specs/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Spec::from_path(std::path::Path::new(&path)).unwrap()
}

/// A run's states and reaction moments on a grid.
#[derive(Default)]
struct Trajectory {
    t: Vec<f64>,
    y: Vec<Vec<f64>>,
    reaction: Vec<[f64; 3]>,
}

/// A run of a multi-body spec: every joint's PTO at `c_pto`, the given initial state and
/// wave moments, the platform's prescribed rotations `excitation`.
struct Run<'a> {
    y0: &'a [f64],
    c_pto: f64,
    wave: WaveMoments,
    excitation: &'a Harmonic,
    t_end: f64,
    dt_out: f64,
    rtol: f64,
}

impl TreeVisitor for Run<'_> {
    type Output = Trajectory;

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Sync>(
        self,
        model: &D,
        ptos: usize,
        _waves: usize,
        locked: usize,
    ) -> Trajectory {
        let cfg = TreeRunConfig::<S> {
            t0: 0.0,
            t_end: self.t_end,
            y0: std::array::from_fn(|i| self.y0[i]),
            pto: vec![PtoLaw::Constant(self.c_pto); ptos],
            control: Vec::new(),
            wave: self.wave.clone(),
            locked: vec![0.0; locked],
            integrator: Integrator::Dop853(Options::with_tolerances(self.rtol, self.rtol)),
        };
        let mut out = Trajectory::default();
        let mut grid = GridSampler::new(self.dt_out, |t, y: [f64; S]| {
            out.t.push(t);
            out.y.push(y.to_vec());
            out.reaction
                .push(reaction_at(model, self.excitation, &cfg, t, &y));
            ControlFlow::Continue(())
        });
        run_tree(model, self.excitation, &cfg, &mut grid).unwrap();
        out
    }
}

fn run_tree_spec(spec: &Spec, run: Run<'_>) -> Trajectory {
    visit_tree(spec, run)
        .ok()
        .expect("a generated module for the spec's structure")
}

/// A one-coordinate run of `spec` (the default spec's structure) from `[ε, ε̇]`.
fn run_one(
    spec: &Spec,
    y0: [f64; 2],
    c_pto: f64,
    ex: &Harmonic,
    t_end: f64,
    dt: f64,
) -> Trajectory {
    let eq = Equations::new(spec, "test", ModelKind::Full).unwrap();
    let cfg = RunConfig {
        t0: 0.0,
        t_end,
        y0,
        pto: PtoLaw::Constant(c_pto).into(),
        integrator: Integrator::Dop853(Options::with_tolerances(1e-12, 1e-12)),
    };
    let mut out = Trajectory::default();
    let mut grid = GridSampler::new(dt, |t, y: [f64; 2]| {
        out.t.push(t);
        out.y.push(y.to_vec());
        ControlFlow::Continue(())
    });
    simulate::run(&eq, ex, &cfg, &mut grid).unwrap();
    out
}

/// The Jacobi integral `h = Σ q̇ ∂L/∂q̇ − L` of a spec, `L = T − V` (T with the hull's
/// added inertia, V with its hydrostatic restoring), on a platform at rest.
struct JacobiIntegral {
    eval: Evaluator,
    values: Vec<f64>,
    /// The symbol indices of q and q̇.
    q: Vec<usize>,
    q_dot: Vec<usize>,
}

impl JacobiIntegral {
    fn new(spec: &Spec) -> JacobiIntegral {
        let mut sys = TreeSystem::new(spec, Flavour::Parametric).unwrap();
        let k = TreeKinematics::new(&mut sys);
        let t = kinetic_energy(&mut sys, &k);
        let v = potential_energy(&mut sys, &k);
        let minus_v = sys.pool.neg(v);
        let l = sys.pool.add(&[t, minus_v]);
        let mut terms = vec![sys.pool.neg(l)];
        for c in sys.coordinates.clone() {
            let s = sys.symbol(c.symbols.rate);
            let p = sys.pool.diff(l, s);
            terms.push(sys.pool.mul(&[c.symbols.rate, p]));
        }
        let h: ExprId = sys.pool.add(&terms);
        let index = |e: ExprId| sys.symbol(e).index();
        JacobiIntegral {
            q: sys
                .coordinates
                .iter()
                .map(|c| index(c.symbols.angle))
                .collect(),
            q_dot: sys
                .coordinates
                .iter()
                .map(|c| index(c.symbols.rate))
                .collect(),
            values: sys.values(),
            eval: Evaluator::new(&sys.pool, &[h]),
        }
    }

    fn at(&mut self, y: &[f64]) -> f64 {
        let n = self.q.len();
        for i in 0..n {
            self.values[self.q[i]] = y[i];
            self.values[self.q_dot[i]] = y[n + i];
        }
        self.eval.eval(&self.values)[0]
    }
}

/// No friction, no hull damping, no PTO.
fn undamped(mut spec: Spec) -> Spec {
    for j in &mut spec.joint {
        j.friction = 0.0;
        j.damping = 0.0;
    }
    if let Some(h) = spec.platform.hull.as_mut() {
        h.damping = [0.0; 3];
    }
    spec
}

fn at_rest() -> Harmonic {
    Harmonic::from_degrees([0.0; 3], std::f64::consts::TAU).unwrap()
}

/// Issue 18: "without damping or forcing, the Jacobi integral of every shipped multi-DoF
/// spec is conserved to 1e-9 relative over 100 s". Ours: h(t) − h(0) over 100 s, relative
/// to the energy in motion (the initial kinetic part of h, or the largest change of the
/// potential energy if larger), at DOP853 rtol 1e-13 from a state with every
/// coordinate moving.
#[test]
fn the_jacobi_integral_of_every_multi_dof_spec_is_conserved() {
    for name in ["twin-gyro", "hull-pitch", "gyro-2dof"] {
        let spec = undamped(shipped(name));
        let n = spec.coordinates().len();
        let mut y0 = vec![0.0; 2 * n];
        for i in 0..n {
            y0[i] = 0.2 + 0.1 * i as f64;
            y0[n + i] = if i == 0 { 0.01 } else { 0.8 };
        }
        let run = Run {
            y0: &y0,
            c_pto: 0.0,
            wave: WaveMoments {
                amplitude: vec![0.0; spec.platform.free.len()],
                period: 5.0,
            },
            excitation: &at_rest(),
            t_end: 100.0,
            dt_out: 0.5,
            rtol: 1e-13,
        };
        let traj = run_tree_spec(&spec, run);
        let mut h = JacobiIntegral::new(&spec);
        let values: Vec<f64> = traj.y.iter().map(|y| h.at(y)).collect();
        let h0 = values[0];
        // The scale: how much energy moves between kinetic and potential (V's range).
        let mut still = |y: &[f64]| {
            let mut y = y.to_vec();
            y[n..].fill(0.0);
            h.at(&y)
        };
        let v0 = still(&y0);
        let kinetic0 = (h0 - v0).abs();
        let scale = traj
            .y
            .iter()
            .map(|y| (still(y) - v0).abs())
            .fold(kinetic0, f64::max);
        let drift = values.iter().map(|v| (v - h0).abs()).fold(0.0, f64::max);
        eprintln!("{name}: h0 = {h0:.6e} J, scale {scale:.3e} J, drift {drift:.3e} J");
        let moved = traj
            .y
            .iter()
            .map(|y| (y[n - 1] - y0[n - 1]).abs())
            .fold(0.0, f64::max);
        assert!(moved > 0.05, "{name}: the last coordinate moves ({moved})");
        assert!(
            drift <= 1e-9 * scale,
            "{name}: drift {drift:e} of {scale:e}"
        );
    }
}

/// One unit's reaction moment on the platform about its pivot: the default spec's unit
/// (pivot at O'), from the tree derivation of its spec, evaluated at the states and
/// accelerations of its 1-DoF run.
struct UnitReaction {
    eval: Evaluator,
    values: Vec<f64>,
    /// The symbol indices of ε, ε̇, the platform's angles, rates and accelerations,
    /// c_PTO and ε̈ (the derivation's runtime inputs).
    inputs: Vec<usize>,
}

impl UnitReaction {
    fn new() -> UnitReaction {
        let d =
            codegen::models::tree::derive_tree_flavour(&Spec::default_spec(), Flavour::Specialised)
                .unwrap();
        UnitReaction {
            inputs: d
                .runtime
                .iter()
                .map(|&e| d.system.symbol(e).index())
                .collect(),
            values: d.system.values(),
            eval: Evaluator::new(&d.system.pool, &d.reaction),
        }
    }

    fn at(&mut self, y: [f64; 2], m: &PlatformMotion, c_pto: f64, eps_ddot: f64) -> [f64; 3] {
        let mut given = vec![y[0], y[1]];
        given.extend(m.angle.iter().chain(&m.rate).chain(&m.accel));
        given.extend([c_pto, eps_ddot]);
        assert_eq!(given.len(), self.inputs.len());
        for (&i, v) in self.inputs.iter().zip(given) {
            self.values[i] = v;
        }
        let r = self.eval.eval(&self.values);
        [r[0], r[1], r[2]]
    }
}

/// Issue 18: "`twin-gyro` under pitch-only excitation from ε = 0: the precession angles
/// stay opposite and the net yaw and roll reaction moments on the platform are zero to
/// 1e-9 of one unit's, while the pitch moments add". The twin's pivots lie on the pitch
/// axis, so under pitch alone each unit moves as the default spec's unit (pivot at O'):
/// its angle follows the 1-DoF run, and the twin's pitch moment is twice one unit's
/// (the pivots' offsets along y add nothing about the pitch axis). Ours, each to 1e-9
/// (measured: 0, 2e-14, 2e-16, 9e-13): q_b = −q_a and q_a = ε of the 1-DoF run, relative
/// to the swing; roll and yaw relative to one unit's largest; the pitch moment twice one
/// unit's, relative to its largest.
#[test]
fn twin_gyros_mirror_each_other_and_their_roll_and_yaw_moments_cancel() {
    let spec = shipped("twin-gyro");
    let ex = Harmonic::from_degrees([0.0, 8.0, 0.0], 8.0).unwrap();
    let c_pto = 4750.0;
    let twin = run_tree_spec(
        &spec,
        Run {
            y0: &[0.0; 4],
            c_pto,
            wave: WaveMoments::default(),
            excitation: &ex,
            t_end: 60.0,
            dt_out: 0.1,
            rtol: 1e-12,
        },
    );
    let one = run_one(&Spec::default_spec(), [0.0; 2], c_pto, &ex, 60.0, 0.1);
    let swing = twin.y.iter().map(|y| y[0].abs()).fold(0.0, f64::max);
    assert!(swing > 1.0, "the units precess ({swing} rad)");
    let eq = Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap();
    let mut unit = UnitReaction::new();
    let unit_moments: Vec<[f64; 3]> = one
        .t
        .iter()
        .zip(&one.y)
        .map(|(&t, y)| {
            let m = ex.motion(t);
            let a = eq.eps_ddot(y[0], y[1], &m, c_pto);
            unit.at([y[0], y[1]], &m, c_pto, a)
        })
        .collect();
    let max = |i: usize| unit_moments.iter().map(|m| m[i].abs()).fold(0.0, f64::max);
    let (roll_1, pitch_1, yaw_1) = (max(0), max(1), max(2));
    eprintln!(
        "one unit's largest moments: roll {roll_1:.4e}, pitch {pitch_1:.4e}, yaw {yaw_1:.4e} N m"
    );
    assert!(
        roll_1 > 1e3 && yaw_1 > 1e3,
        "one unit's roll {roll_1}, yaw {yaw_1} N m"
    );
    let mut worst = [0.0f64; 4];
    for (k, y) in twin.y.iter().enumerate() {
        assert_eq!(twin.t[k], one.t[k]);
        let m = twin.reaction[k];
        worst[0] = worst[0].max((y[0] + y[1]).abs() / swing);
        worst[1] = worst[1].max((y[0] - one.y[k][0]).abs() / swing);
        worst[2] = worst[2]
            .max((m[0] / roll_1).abs())
            .max((m[2] / yaw_1).abs());
        worst[3] = worst[3].max((m[1] - 2.0 * unit_moments[k][1]).abs() / pitch_1);
    }
    eprintln!(
        "q_a + q_b {:.2e}, q_a − ε {:.2e}, roll/yaw {:.2e}, pitch − 2×one {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(worst[0] <= 1e-9, "q_b = −q_a: {:e}", worst[0]);
    assert!(worst[1] <= 1e-9, "q_a = ε: {:e}", worst[1]);
    assert!(worst[2] <= 1e-9, "roll and yaw cancel: {:e}", worst[2]);
    assert!(worst[3] <= 1e-9, "pitch moments add: {:e}", worst[3]);
}

/// Issue 18: "a free hull whose inertia is scaled to 1e12 kg m² reproduces the
/// prescribed-platform model (platform at rest) to 1e-9". The gyro's moment on the hull,
/// ~H ε̇ ≈ 1.3e5 N m here, pitches a hull of pitch inertia I by about M t²/(2I), which
/// turns back on the gimbal through H: the difference is ∝ H² t⁴ / (I I_gimbal), 1/I.
/// Ours, over 2 s from ε̇ = 1 rad/s against the default spec at rest: the difference
/// follows 1/I over six decades (d·I constant to 1 %, 1e10 to 1e16 kg m²); at 1e12 it is
/// 2.2e-6 of the swing — the 1e-9 is not physics at that inertia — and 1e-9 is
/// reached at 1e16 kg m² (2.2e-10).
#[test]
fn an_immovable_hull_reproduces_the_platform_at_rest() {
    let ex = at_rest();
    let one = run_one(&Spec::default_spec(), [0.0, 1.0], 4750.0, &ex, 2.0, 0.05);
    let swing = one.y.iter().map(|y| y[0].abs()).fold(0.0, f64::max);
    assert!(swing > 0.5, "{swing}");
    let difference = |inertia: f64| {
        let mut spec = shipped("hull-pitch");
        let hull = spec.platform.hull.as_mut().unwrap();
        hull.inertia[1] = inertia;
        hull.added_inertia = [0.0; 3];
        let traj = run_tree_spec(
            &spec,
            Run {
                y0: &[0.0, 0.0, 0.0, 1.0],
                c_pto: 4750.0,
                wave: WaveMoments {
                    amplitude: vec![0.0],
                    period: 5.0,
                },
                excitation: &ex,
                t_end: 2.0,
                dt_out: 0.05,
                rtol: 1e-12,
            },
        );
        traj.y
            .iter()
            .zip(&one.y)
            .map(|(y, o)| (y[1] - o[0]).abs())
            .fold(0.0, f64::max)
    };
    let law: Vec<(f64, f64)> = [1e10, 1e12, 1e14, 1e16]
        .iter()
        .map(|&i| (i, difference(i)))
        .collect();
    for (i, d) in &law {
        eprintln!("swing {swing:.4} rad; at I = {i:e} kg m² the difference is {d:.3e} rad");
    }
    let d_times_i = law[0].0 * law[0].1;
    for &(i, d) in &law {
        assert!((d * i / d_times_i - 1.0).abs() < 0.01, "1/I law: {law:?}");
    }
    assert!(law[3].1 <= 1e-9 * swing, "{law:?}");
}
