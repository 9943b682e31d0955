//! The energy balance of a hull run (issue 14: "the energy balance of a 1,000 s run
//! closes to 1 %"). `iswec-like` in regular waves with both PTOs: the work of the
//! excitation on the free rotations goes into radiation, the PTOs, the joints' friction
//! and the change of the Jacobi integral h = Σ q̇ ∂L/∂q̇ − L (the energy the hull and the
//! units hold, with the flywheels' constant spin: for a spin held by a motor, h and not
//! the kinetic energy is what the generalized forces change,
//! dh/dt = Σ_r (M_exc,r − C_r x_r) q̇_r − Σ_j (c_PTO + c_f) q̇_j², the yaw held at 0 doing
//! no work).
//!
//! The balance is the engine's (`gyro_engine::hull::energy`, what `gyro-sim simulate
//! --json` reports); this test checks that it closes, and that the generated h agrees
//! with the one derived here from the symbolic T and V.

use std::ops::ControlFlow;
use std::path::Path;

use codegen::expr::{Evaluator, ExprId};
use codegen::mechanics::Flavour;
use codegen::mechanics::tree::{TreeKinematics, TreeSystem, kinetic_energy, potential_energy};
use gyro_engine::generated::iswec_like;
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::energy::{BalanceMeter, Losses};
use gyro_engine::hull::run::{HullRunConfig, run_hull};
use gyro_engine::hull::waves::{Sea, WaveField};
use gyro_engine::integrate::Step;
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::Integrator;
use model_spec::Spec;

const P: usize = 16;
const N: usize = 4;

/// h of the spec as a compiled expression of [q, q̇].
struct Jacobi {
    eval: Evaluator,
    values: Vec<f64>,
    q: Vec<usize>,
    q_dot: Vec<usize>,
}

impl Jacobi {
    fn new(spec: &Spec) -> Jacobi {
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
        Jacobi {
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
        for i in 0..N {
            self.values[self.q[i]] = y[i];
            self.values[self.q_dot[i]] = y[N + i];
        }
        self.eval.eval(&self.values)[0]
    }
}

#[test]
fn the_energy_of_a_1000_s_run_balances() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/iswec-like.toml");
    let spec = Spec::from_path(&path).unwrap();
    let hydro = HullHydro::load(&spec, &path).unwrap();
    let model = iswec_like::Model::new(&iswec_like::Params::from_spec(&spec));
    let sea = Sea::regular(0.8, 5.0, 0.0);
    let waves = WaveField::new(&sea, &hydro).unwrap();
    let duration = 1000.0;
    let cfg = HullRunConfig {
        t0: 0.0,
        t_end: duration,
        y0: vec![0.0; 2 * N],
        pto: vec![PtoLaw::Constant(4750.0); 2],
        control: Vec::new(),
        locked: vec![],
        integrator: Integrator::dop853(1e-10, 1e-10),
    };
    let mut meter = BalanceMeter::<_, N, P>::new(&model, &hydro, &waves, &cfg, Losses::of(&spec));
    let mut last = [0.0; P];
    let mut end = |step: &Step<'_, P>| {
        last = step.y_new;
        ControlFlow::Continue(())
    };
    run_hull::<_, _, N, P>(&model, &hydro, &waves, &cfg, &mut (&mut meter, &mut end)).unwrap();
    let a = meter.account().unwrap();
    let (pto, fric) = (
        a.pto_j.iter().sum::<f64>(),
        a.friction_j.iter().sum::<f64>(),
    );
    println!(
        "1,000 s: excitation {:.6e} J, radiated {:.6e} J, PTO {pto:.6e} J ({:.6e} + {:.6e}), friction {fric:.6e} J, Δh {:.6e} J, spin motors {:.6e} J, ΔE {:.6e} J, residual {:.3e} J ({:.2e} of the excitation's work); mean PTO power {:.1} W",
        a.excitation_j,
        a.radiated_j,
        a.pto_j[0],
        a.pto_j[1],
        a.jacobi_change_j,
        a.spin_motor_j,
        a.mechanical_change_j,
        a.residual_j,
        a.relative_residual(),
        pto / duration
    );
    assert!(a.excitation_j > 0.0 && a.radiated_j > 0.0 && pto > 0.0 && fric > 0.0);
    assert_eq!(
        a.hull_damping_j, 0.0,
        "iswec-like has no viscous hull damping"
    );
    assert!(a.relative_residual().abs() < 0.01, "{a:?}");
    // The generated h against the derivation's own, evaluated symbolically at the end.
    let mut h = Jacobi::new(&spec);
    let dh = h.at(&last[..2 * N]) - h.at(&[0.0; 2 * N]);
    assert!(
        (dh - a.jacobi_change_j).abs() <= 1e-9 * a.excitation_j,
        "generated Δh {} against the derivation's {dh}",
        a.jacobi_change_j
    );
}
