//! The energy balance of a hull run (issue 14: "the energy balance of a 1,000 s run
//! closes to 1 %"). `iswec-like` in regular waves with both PTOs: the work of the
//! excitation on the free rotations goes into radiation, the PTOs, the joints' friction
//! and the change of the Jacobi integral h = Σ q̇ ∂L/∂q̇ − L (the energy the hull and the
//! units hold, with the flywheels' constant spin: for a spin held by a motor, h and not
//! the kinetic energy is what the generalized forces change,
//! dh/dt = Σ_r (M_exc,r − C_r x_r) q̇_r − Σ_j (c_PTO + c_f) q̇_j², the yaw held at 0 doing
//! no work).

use std::ops::ControlFlow;
use std::path::Path;

use codegen::expr::{Evaluator, ExprId};
use codegen::mechanics::Flavour;
use codegen::mechanics::tree::{TreeKinematics, TreeSystem, kinetic_energy, potential_energy};
use gyro_engine::generated::iswec_like;
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::run::{HullRhs, HullRunConfig, run_hull};
use gyro_engine::hull::waves::{Sea, WaveField};
use gyro_engine::integrate::GridSampler;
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

/// The powers at one instant: excitation, radiation, PTO, friction (W).
fn powers(
    rhs: &HullRhs<'_, iswec_like::Model, N>,
    waves: &WaveField,
    c: f64,
    c_f: f64,
    t: f64,
    y: &[f64; P],
) -> [f64; 4] {
    let mut dx = [0.0; P];
    let (_, net, _) = rhs.evaluate(t, y, &mut dx);
    let mut exc = [0.0; 2];
    waves.at(t, &mut exc);
    let (mut p_exc, mut p_rad) = (0.0, 0.0);
    for r in 0..2 {
        p_exc += exc[r] * y[N + r];
        p_rad += (exc[r] - net[r]) * y[N + r];
    }
    let joints = y[N + 2].powi(2) + y[N + 3].powi(2);
    [p_exc, p_rad, c * joints, c_f * joints]
}

#[test]
fn the_energy_of_a_1000_s_run_balances() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs/iswec-like.toml");
    let spec = Spec::from_path(&path).unwrap();
    let hydro = HullHydro::load(&spec, &path).unwrap();
    let model = iswec_like::Model::new(&iswec_like::Params::from_spec(&spec));
    let sea = Sea::regular(0.8, 5.0, 0.0);
    let waves = WaveField::new(&sea, &hydro).unwrap();
    let (c, c_f) = (4750.0, spec.joint[0].friction);
    let duration = 1000.0;
    let cfg = HullRunConfig {
        t0: 0.0,
        t_end: duration,
        y0: vec![0.0; 2 * N],
        pto: vec![PtoLaw::Constant(c); 2],
        locked: vec![],
        integrator: Integrator::dop853(1e-10, 1e-10),
    };
    let rhs = HullRhs::<iswec_like::Model, N> {
        model: &model,
        hydro: &hydro,
        waves: &waves,
        pto: &cfg.pto,
        locked: &cfg.locked,
    };
    // Simpson's rule on a 0.005 s grid (the powers oscillate at 5 s and its harmonics).
    let dt = 0.005;
    let mut samples: Vec<[f64; 4]> = Vec::new();
    let mut last = [0.0; P];
    let mut grid = GridSampler::new(dt, |t, y: [f64; P]| {
        samples.push(powers(&rhs, &waves, c, c_f, t, &y));
        last = y;
        ControlFlow::Continue(())
    });
    run_hull::<_, _, N, P>(&model, &hydro, &waves, &cfg, &mut grid).unwrap();
    assert_eq!(
        samples.len() % 2,
        1,
        "Simpson needs an even number of intervals"
    );
    let mut w = [0.0; 4];
    for (k, s) in samples.iter().enumerate() {
        let weight = if k == 0 || k == samples.len() - 1 {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        for (wi, si) in w.iter_mut().zip(s) {
            *wi += weight * si * dt / 3.0;
        }
    }
    let mut h = Jacobi::new(&spec);
    let dh = h.at(&last[..2 * N]) - h.at(&[0.0; 2 * N]);
    let [exc, rad, pto, fric] = w;
    let residual = exc - rad - pto - fric - dh;
    println!(
        "1,000 s: excitation {exc:.6e} J, radiated {rad:.6e} J, PTO {pto:.6e} J, friction {fric:.6e} J, Δh {dh:.6e} J, residual {residual:.3e} J ({:.2e} of the excitation's work); mean PTO power {:.1} W",
        residual / exc,
        pto / duration
    );
    assert!(exc > 0.0 && rad > 0.0 && pto > 0.0);
    assert!((residual / exc).abs() < 0.01, "{residual} of {exc}");
}
