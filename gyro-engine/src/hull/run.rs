//! One run of a hull with BEM data: the tree's equations of motion with the radiation
//! memory's states appended,
//!
//! ```text
//! y = [q (N), q̇ (N), x (R), 0 …]      (P = HULL_STATES numbers)
//! q̈ = model.accelerations(q, q̇, loads: wave_r = M_exc,r(t) − C_r x_r)
//! ẋ_r = A_r x_r + B_r q̇_r
//! ```
//!
//! The state has a fixed size P ≥ 2N + R known at compile time (the radiation order R is
//! known only once the data is fitted, and const generics cannot add): the unused tail
//! stays zero. The integrator's error norm is a root mean square over P components, so
//! the tolerances are scaled by √((2N + R)/P): the zeros then change nothing, and the step
//! control is that of the 2N + R numbers that move.

use super::HullHydro;
use super::waves::WaveField;
use crate::integrate::{Observer, Options, Outcome, Solver, System};
use crate::model::{Dynamics, Loads, PlatformMotion};
use crate::pto::law::joint_dampings;
use crate::pto::{Control, PtoLaw};
use crate::simulate::Integrator;
use crate::simulate::tree::check_controls;
use crate::simulate::tree::{MAX_LOADS, TreeRunError};

/// The size of a hull run's state: 2N coordinates and rates plus up to P − 2N radiation
/// states.
pub const HULL_STATES: usize = 32;

/// The settings of one hull run.
#[derive(Clone, Debug)]
pub struct HullRunConfig {
    /// Start and end time, s.
    pub t0: f64,
    /// End time, s.
    pub t_end: f64,
    /// Initial angles and rates `[q, q̇]` (2N numbers); radiation states start at 0.
    pub y0: Vec<f64>,
    /// The PTO law of each joint with a PTO.
    pub pto: Vec<PtoLaw>,
    /// Each PTO's torque law (as `pto`; empty: every PTO the damper). No switching law.
    pub control: Vec<Control>,
    /// The angles of the locked joints, rad.
    pub locked: Vec<f64>,
    /// The integrator.
    pub integrator: Integrator,
}

/// The right-hand side of a hull run.
pub struct HullRhs<'a, D: ?Sized, const N: usize> {
    /// The tree's equations of motion.
    pub model: &'a D,
    /// The hull's BEM data and fits.
    pub hydro: &'a HullHydro,
    /// The wave excitation.
    pub waves: &'a WaveField,
    /// PTO laws.
    pub pto: &'a [PtoLaw],
    /// Their torque laws (empty: the damper).
    pub control: &'a [Control],
    /// Locked angles.
    pub locked: &'a [f64],
}

impl<D: Dynamics<N> + ?Sized, const N: usize> HullRhs<'_, D, N> {
    /// q̈, the radiation states' derivatives into `dx`, and the moments on the free
    /// rotations (excitation less radiation) at (t, y); returns η(t) too.
    #[inline]
    pub fn evaluate<const P: usize>(
        &self,
        t: f64,
        y: &[f64; P],
        dx: &mut [f64],
    ) -> ([f64; N], [f64; MAX_LOADS], f64) {
        let q: [f64; N] = std::array::from_fn(|i| y[i]);
        let mut q_dot: [f64; N] = std::array::from_fn(|i| y[N + i]);
        let mut wave = [0.0; MAX_LOADS];
        let nr = self.hydro.rotations.len();
        let eta = self.waves.at(t, &mut wave[..nr]);
        let mut off = 2 * N;
        for (j, r) in self.hydro.rotations.iter().enumerate() {
            let n = r.memory.states();
            let m_rad = r.memory.derivative(
                &y[off..off + n],
                q_dot[j],
                &mut dx[off - 2 * N..off - 2 * N + n],
            );
            wave[j] -= m_rad;
            off += n;
        }
        let mut c = [0.0; MAX_LOADS];
        // After the radiation, which takes the hull's own rates (a joint's nudge at rest
        // touches no free rotation).
        joint_dampings(self.pto, self.control, t, &q, &mut q_dot, &mut c);
        let loads = Loads {
            c_pto: &c[..self.pto.len()],
            wave: &wave[..nr],
            locked: self.locked,
        };
        let a = self
            .model
            .accelerations(&q, &q_dot, &PlatformMotion::default(), &loads);
        (a, wave, eta)
    }
}

impl<D: Dynamics<N> + ?Sized, const N: usize, const P: usize> System<P> for HullRhs<'_, D, N> {
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64; P]) -> [f64; P] {
        let mut dx = [0.0; P];
        let (a, _, _) = self.evaluate(t, y, &mut dx[2 * N..]);
        let mut out = [0.0; P];
        out[..N].copy_from_slice(&y[N..2 * N]);
        out[N..2 * N].copy_from_slice(&a);
        out[2 * N..].copy_from_slice(&dx[2 * N..]);
        out
    }
}

/// Integrates one hull run, showing every accepted step (state of P numbers) to
/// `observer`.
///
/// # Errors
/// A state that does not fit P; more loads than the buffers; the integrator's errors.
pub fn run_hull<D, O, const N: usize, const P: usize>(
    model: &D,
    hydro: &HullHydro,
    waves: &WaveField,
    cfg: &HullRunConfig,
    observer: &mut O,
) -> Result<Outcome<P>, TreeRunError>
where
    D: Dynamics<N> + ?Sized,
    O: Observer<P>,
{
    let used = 2 * N + hydro.states();
    if used > P
        || cfg.y0.len() != 2 * N
        || cfg.pto.len() > MAX_LOADS
        || hydro.rotations.len() > MAX_LOADS
    {
        return Err(TreeRunError::Loads(format!(
            "expected 2N = {} initial values and at most {P} states in all, found {} initial values and {used} states ({} radiation)",
            2 * N,
            cfg.y0.len(),
            hydro.states()
        )));
    }
    if waves.rotations() != hydro.rotations.len() {
        return Err(TreeRunError::Loads(format!(
            "expected wave moments on {} free rotations, found {}",
            hydro.rotations.len(),
            waves.rotations()
        )));
    }
    check_controls(&cfg.pto, &cfg.control)?;
    let mut y0 = [0.0; P];
    y0[..2 * N].copy_from_slice(&cfg.y0);
    let mut rhs = HullRhs::<D, N> {
        model,
        hydro,
        waves,
        pto: &cfg.pto,
        control: &cfg.control,
        locked: &cfg.locked,
    };
    let mut solver = scaled(cfg.integrator, used, P);
    Ok(solver.integrate(&mut rhs, cfg.t0, y0, cfg.t_end, observer)?)
}

/// The integrator with its tolerances scaled by √(used/P) (see the module's note).
fn scaled(integrator: Integrator, used: usize, p: usize) -> Integrator {
    match integrator {
        Integrator::Dop853(o) => {
            let f = (used as f64 / p as f64).sqrt();
            Integrator::Dop853(Options {
                rtol: o.rtol * f,
                atol: o.atol * f,
                ..o
            })
        }
        other => other,
    }
}
