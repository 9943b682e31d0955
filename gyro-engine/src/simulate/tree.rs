//! One time-domain run of a multi-body structure: N generalized coordinates q (free
//! platform rotations, then joint angles), the state `y = [q, q̇]` of S = 2N numbers,
//!
//! ```text
//! y' = [ q̇,  model.accelerations(q, q̇, excitation.motion(t), loads(t)) ]
//! ```
//!
//! with a PTO law per joint and a harmonic wave moment per free rotation. The same
//! integrators, observers and analyses as one coordinate's runs, on `Step<S>`.

use std::f64::consts::TAU;

use super::Integrator;
use crate::excitation::Excitation;
use crate::integrate::{IntegrateError, Observer, Outcome, Solver, System};
use crate::model::{Dynamics, Loads};
use crate::pto::law::joint_dampings;
use crate::pto::{Control, PtoLaw};

/// A harmonic wave moment on each free platform rotation, `M_r(t) = A_r cos(2π t / T)`
/// (N m), in free-rotation order (the hydrodynamics of a hull replace this with BEM data).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaveMoments {
    /// A_r, N m.
    pub amplitude: Vec<f64>,
    /// T, s (ignored when every amplitude is 0).
    pub period: f64,
}

impl WaveMoments {
    /// The moments at time `t` into `out` (of the amplitudes' length).
    #[inline]
    pub fn at(&self, t: f64, out: &mut [f64]) {
        let c = if self.amplitude.iter().any(|&a| a != 0.0) {
            (TAU * t / self.period).cos()
        } else {
            0.0
        };
        for (o, a) in out.iter_mut().zip(&self.amplitude) {
            *o = a * c;
        }
    }
}

/// The settings of one multi-body run.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeRunConfig<const S: usize> {
    /// Start time, s.
    pub t0: f64,
    /// End time, s.
    pub t_end: f64,
    /// Initial state `[q, q̇]` (rad, rad/s).
    pub y0: [f64; S],
    /// The PTO damping law of each joint with a PTO, in coordinate order.
    pub pto: Vec<PtoLaw>,
    /// Each PTO's torque law (as `pto`; empty: every PTO the damper). No switching law
    /// ([`crate::pto::law::runs_on_joints`]).
    pub control: Vec<Control>,
    /// The wave moments on the free rotations.
    pub wave: WaveMoments,
    /// The angles of the locked joints, rad.
    pub locked: Vec<f64>,
    /// The integrator and its settings.
    pub integrator: Integrator,
}

impl<const S: usize> TreeRunConfig<S> {
    /// The run's loads, borrowed.
    pub fn loads(&self) -> TreeRunConfigLoads<'_> {
        TreeRunConfigLoads {
            pto: &self.pto,
            control: &self.control,
            wave: &self.wave,
            locked: &self.locked,
        }
    }
}

/// The torque laws of a multi-body run's PTOs checked: none, or one per PTO, none of them
/// switching.
pub fn check_controls(pto: &[PtoLaw], control: &[Control]) -> Result<(), TreeRunError> {
    if !control.is_empty() && control.len() != pto.len() {
        return Err(TreeRunError::Loads(format!(
            "expected a torque law per PTO ({}), found {}",
            pto.len(),
            control.len()
        )));
    }
    match control.iter().find(|c| !crate::pto::law::runs_on_joints(c)) {
        Some(c) => Err(TreeRunError::Loads(format!(
            "the {} PTO law switches at events, which only one-coordinate runs locate; a \
             multi-body run's joints take the damper, spring-damper, saturated, rated or \
             coulomb laws",
            c.name()
        ))),
        None => Ok(()),
    }
}

/// Loads hold at most this many PTOs and wave moments (the stack buffers of the
/// right-hand side): far more joints than any spec a user writes.
pub const MAX_LOADS: usize = 16;

/// The right-hand side `y' = [q̇, q̈]` of a multi-body model, as an integrator system.
pub struct TreeRhs<'a, D: ?Sized, E: ?Sized, const N: usize> {
    /// The equations of motion.
    pub model: &'a D,
    /// The prescribed platform motion (its free components are ignored).
    pub excitation: &'a E,
    /// The run's loads.
    pub cfg: &'a TreeRunConfigLoads<'a>,
}

/// The loads of a run, borrowed from its [`TreeRunConfig`].
#[derive(Clone, Copy, Debug)]
pub struct TreeRunConfigLoads<'a> {
    /// PTO laws, one per joint with a PTO.
    pub pto: &'a [PtoLaw],
    /// Their torque laws (empty: the damper).
    pub control: &'a [Control],
    /// Wave moments.
    pub wave: &'a WaveMoments,
    /// Locked angles.
    pub locked: &'a [f64],
}

impl<D: Dynamics<N> + ?Sized, E: Excitation + ?Sized, const N: usize> TreeRhs<'_, D, E, N> {
    /// q̈ at `(t, y)`.
    #[inline(always)]
    pub fn accelerations<const S: usize>(&self, t: f64, y: &[f64; S]) -> [f64; N] {
        let q: [f64; N] = std::array::from_fn(|i| y[i]);
        let mut q_dot: [f64; N] = std::array::from_fn(|i| y[N + i]);
        let motion = self.excitation.motion(t);
        let mut c = [0.0; MAX_LOADS];
        joint_dampings(self.cfg.pto, self.cfg.control, t, &q, &mut q_dot, &mut c);
        let mut w = [0.0; MAX_LOADS];
        let nw = self.cfg.wave.amplitude.len();
        self.cfg.wave.at(t, &mut w[..nw]);
        let loads = Loads {
            c_pto: &c[..self.cfg.pto.len()],
            wave: &w[..nw],
            locked: self.cfg.locked,
        };
        self.model.accelerations(&q, &q_dot, &motion, &loads)
    }
}

impl<D: Dynamics<N> + ?Sized, E: Excitation + ?Sized, const N: usize, const S: usize> System<S>
    for TreeRhs<'_, D, E, N>
{
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &[f64; S]) -> [f64; S] {
        let a = self.accelerations(t, y);
        std::array::from_fn(|i| if i < N { y[N + i] } else { a[i - N] })
    }
}

/// Why a multi-body run could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TreeRunError {
    /// The loads do not fit the model or the buffers.
    #[error("{0}")]
    Loads(String),
    /// The integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
}

/// Integrates one multi-body run, showing every accepted step to `observer`.
///
/// # Errors
/// More loads than [`MAX_LOADS`]; the integrator's errors.
pub fn run_tree<D, E, O, const N: usize, const S: usize>(
    model: &D,
    excitation: &E,
    cfg: &TreeRunConfig<S>,
    observer: &mut O,
) -> Result<Outcome<S>, TreeRunError>
where
    D: Dynamics<N> + ?Sized,
    E: Excitation + ?Sized,
    O: Observer<S>,
{
    const { assert!(S == 2 * N, "the state of N coordinates is [q, q̇]: S = 2N") };
    if cfg.pto.len() > MAX_LOADS || cfg.wave.amplitude.len() > MAX_LOADS {
        return Err(TreeRunError::Loads(format!(
            "at most {MAX_LOADS} PTOs and wave moments, found {} and {}",
            cfg.pto.len(),
            cfg.wave.amplitude.len()
        )));
    }
    check_controls(&cfg.pto, &cfg.control)?;
    let loads = cfg.loads();
    let mut rhs = TreeRhs {
        model,
        excitation,
        cfg: &loads,
    };
    let mut solver = cfg.integrator;
    Ok(solver.integrate(&mut rhs, cfg.t0, cfg.y0, cfg.t_end, observer)?)
}

/// The reaction moment on the platform at `(t, y)` of a run (N m, platform axes): the
/// accelerations first, then the model's reaction at them.
pub fn reaction_at<D, E, const N: usize, const S: usize>(
    model: &D,
    excitation: &E,
    cfg: &TreeRunConfig<S>,
    t: f64,
    y: &[f64; S],
) -> [f64; 3]
where
    D: Dynamics<N> + ?Sized,
    E: Excitation + ?Sized,
{
    let loads = cfg.loads();
    let rhs = TreeRhs {
        model,
        excitation,
        cfg: &loads,
    };
    let q_ddot = rhs.accelerations(t, y);
    let q: [f64; N] = std::array::from_fn(|i| y[i]);
    let mut q_dot: [f64; N] = std::array::from_fn(|i| y[N + i]);
    let mut c = vec![0.0; cfg.pto.len()];
    joint_dampings(&cfg.pto, &cfg.control, t, &q, &mut q_dot, &mut c);
    let mut w = vec![0.0; cfg.wave.amplitude.len()];
    cfg.wave.at(t, &mut w);
    let loads = Loads {
        c_pto: &c,
        wave: &w,
        locked: &cfg.locked,
    };
    model.reaction(&q, &q_dot, &q_ddot, &excitation.motion(t), &loads)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::{Equations, ModelKind};
    use crate::excitation::Harmonic;
    use crate::integrate::{GridSampler, Options};
    use crate::pto::Pto;
    use crate::simulate::{RunConfig, run};
    use model_spec::Spec;
    use std::ops::ControlFlow;

    /// A torque law on a joint of a multi-body run (its equivalent damping, the joint
    /// nudged off rest) is the law of the one-coordinate run: the default spec as a tree
    /// of one joint (the hand-written rigid-body model) against its generated
    /// one-coordinate equation, 20 s at 8° pitch from rest (the law acting at rest at
    /// t = 0) and from ε = 0.3 rad: ε and ε̇ every 0.1 s within 1e-8, for a spring–damper
    /// of each sign, a saturated and a rated law and Coulomb friction.
    #[test]
    fn a_law_on_a_joint_is_the_one_coordinate_law() {
        let spec = Spec::default_spec();
        let tree = crate::handwritten::TreeDynamics::<1>::new(&spec).unwrap();
        let one = Equations::new(&spec, "default", ModelKind::Full).unwrap();
        let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
        let options = Options::with_tolerances(1e-11, 1e-11);
        let damping = PtoLaw::Constant(1500.0);
        for control in [
            Control::SpringDamper { stiffness: 900.0 },
            Control::SpringDamper { stiffness: -150.0 },
            Control::Saturated {
                stiffness: 200.0,
                max_torque: 400.0,
            },
            Control::Rated {
                stiffness: 0.0,
                max_power: 300.0,
            },
            Control::Coulomb {
                torque: 150.0,
                rate_scale: 0.05,
            },
        ] {
            for y0 in [[0.0, 0.0], [0.3, 0.0]] {
                let mut by_tree = Vec::new();
                let cfg = TreeRunConfig::<2> {
                    t0: 0.0,
                    t_end: 20.0,
                    y0,
                    pto: vec![damping],
                    control: vec![control],
                    wave: WaveMoments::default(),
                    locked: Vec::new(),
                    integrator: Integrator::Dop853(options),
                };
                let mut grid = GridSampler::new(0.1, |_, y: [f64; 2]| {
                    by_tree.push(y);
                    ControlFlow::Continue(())
                });
                run_tree(&tree, &waves, &cfg, &mut grid).unwrap();
                let mut by_one = Vec::new();
                let cfg = RunConfig::new(20.0, Pto::new(damping, control))
                    .with_initial_state(y0)
                    .with_integrator(Integrator::Dop853(options));
                let mut grid = GridSampler::new(0.1, |_, y: [f64; 2]| {
                    by_one.push(y);
                    ControlFlow::Continue(())
                });
                run(&one, &waves, &cfg, &mut grid).unwrap();
                assert_eq!(by_tree.len(), by_one.len());
                let d = by_tree
                    .iter()
                    .zip(&by_one)
                    .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
                    .fold(0.0, f64::max);
                assert!(d < 1e-8, "{control:?} from {y0:?}: {d:e}");
                assert!(
                    by_one.iter().any(|y| y[1].abs() > 0.05),
                    "{control:?}: at rest"
                );
            }
        }
    }

    /// A switching law, or a law count that is not the PTOs', is refused.
    #[test]
    fn switching_laws_are_refused_on_joints() {
        let latching = Control::Latching {
            hold: 1.0,
            latched: false,
        };
        let e = check_controls(&[PtoLaw::Constant(1.0)], &[latching]).unwrap_err();
        assert!(e.to_string().contains("latching"), "{e}");
        let e = check_controls(&[PtoLaw::Constant(1.0)], &[Control::Damper; 2]).unwrap_err();
        assert!(e.to_string().contains("a torque law per PTO"), "{e}");
        assert!(check_controls(&[PtoLaw::Constant(1.0)], &[]).is_ok());
    }
}
