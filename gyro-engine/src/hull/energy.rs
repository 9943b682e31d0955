//! The energy accounting of a hull run (docs/hydro.md §6): where the waves' work went.
//!
//! Over a run, the work of the wave excitation on the free rotations goes into the
//! radiated waves, the hull's viscous damping, the PTOs, the joints' friction and the
//! change of the Jacobi integral h = Σ q̇ ∂L/∂q̇ − L (generated with the equations,
//! [`Dynamics::energies`]):
//!
//! ```text
//! W_exc = W_rad + W_hull + Σ_j W_PTO,j + Σ_j W_f,j + Δh + residual
//! W_exc  = ∫ Σ_r M_exc,r q̇_r dt        W_rad = ∫ Σ_r M_rad,r q̇_r dt   (M_rad,r = C_r x_r)
//! W_hull = ∫ Σ_r b_r q̇_r² dt           W_PTO,j = ∫ c_PTO,j q̇_j² dt    W_f,j = ∫ c_f,j q̇_j² dt
//! ```
//!
//! The flywheels' spin is held constant by motors, so the mechanical energy E = T + V is
//! not what these forces change: E − h = T₁ + 2T₀ = Σ Ω p_φ (each spin rate times its
//! momentum), whose change is the spin motors' work W_motor = ΔE − Δh exactly (the
//! Lagrangian does not depend on the spin angle). The residual is the one check: it is
//! the integration's and the quadrature's error, computed from the state alone (h at
//! the ends) against the powers along the run.
//!
//! The powers are integrated on each accepted step by the crate's 8-point
//! Gauss–Legendre quadrature on the integrator's dense output; the dense output costs
//! three right-hand-side evaluations per step, the powers none (no accelerations are
//! needed).

use std::ops::ControlFlow;

use model_spec::{CoordinateKind, Spec};

use super::HullHydro;
use super::run::HullRunConfig;
use super::waves::WaveField;
use crate::analysis::power::gauss_legendre_8_nodes;
use crate::integrate::{Observer, Step};
use crate::model::{Dynamics, Loads, PlatformMotion};
use crate::pto::{Control, Pto, PtoLaw};
use crate::simulate::tree::MAX_LOADS;

/// Where a run's energy went, J (module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyAccount {
    /// The span integrated, s.
    pub duration_s: f64,
    /// W_exc: the wave excitation's work on the free rotations.
    pub excitation_j: f64,
    /// W_rad: the energy radiated away by the hull's motion.
    pub radiated_j: f64,
    /// W_hull: the hull's viscous damping beyond radiation.
    pub hull_damping_j: f64,
    /// W_PTO,j per joint with a PTO, in coordinate order.
    pub pto_j: Vec<f64>,
    /// W_f,j per joint with a PTO: the joint's friction.
    pub friction_j: Vec<f64>,
    /// W_motor: the spin motors' work, ΔE − Δh.
    pub spin_motor_j: f64,
    /// ΔE = Δ(T + V), the mechanical energy's change.
    pub mechanical_change_j: f64,
    /// Δh, the Jacobi integral's change.
    pub jacobi_change_j: f64,
    /// W_exc − W_rad − W_hull − Σ W_PTO − Σ W_f − Δh, which the equations make zero.
    pub residual_j: f64,
}

impl EnergyAccount {
    /// The residual relative to the excitation's work (NaN with no excitation work).
    pub fn relative_residual(&self) -> f64 {
        if self.excitation_j == 0.0 {
            f64::NAN
        } else {
            self.residual_j / self.excitation_j.abs()
        }
    }
}

/// The dissipation coefficients the balance needs that the loads do not carry: each PTO
/// joint's friction c_f and each free rotation's viscous damping b_r.
#[derive(Clone, Debug, PartialEq)]
pub struct Losses {
    /// c_f per joint coordinate (the joints with a PTO), N m s/rad.
    pub friction: Vec<f64>,
    /// b_r per free rotation, N m s/rad.
    pub hull_damping: Vec<f64>,
}

impl Losses {
    /// The spec's: its joint coordinates' friction, its hull's damping of each free
    /// rotation.
    pub fn of(spec: &Spec) -> Losses {
        let friction = spec
            .coordinates()
            .iter()
            .filter_map(|c| match c.kind {
                CoordinateKind::Joint(j) => Some(spec.joint[j].friction),
                CoordinateKind::Rotation(_) => None,
            })
            .collect();
        let damping = spec.platform.hull.as_ref().map(|h| h.damping);
        let hull_damping = spec
            .platform
            .free
            .iter()
            .map(|r| damping.map_or(0.0, |d| d[r.index()]))
            .collect();
        Losses {
            friction,
            hull_damping,
        }
    }
}

/// An [`Observer`] of a hull run (state of P numbers, N coordinates: the free rotations,
/// then the joints) that accumulates the works of the balance; it never stops the run.
pub struct BalanceMeter<'a, D: ?Sized, const N: usize, const P: usize> {
    model: &'a D,
    hydro: &'a HullHydro,
    waves: &'a WaveField,
    pto: &'a [PtoLaw],
    control: &'a [Control],
    locked: &'a [f64],
    losses: Losses,
    start: Option<(f64, [f64; P])>,
    end: Option<(f64, [f64; P])>,
    works: Works,
}

/// The running integrals.
#[derive(Clone, Debug, Default)]
struct Works {
    excitation: f64,
    radiated: f64,
    hull_damping: f64,
    pto: Vec<f64>,
    friction: Vec<f64>,
}

impl<'a, D: Dynamics<N> + ?Sized, const N: usize, const P: usize> BalanceMeter<'a, D, N, P> {
    /// A meter for the run `cfg` of `model` on `hydro` in `waves`, with `losses`.
    ///
    /// # Panics
    /// If the coordinates are not the free rotations followed by one joint per PTO law,
    /// or `losses` does not match them (the spec's [`Losses::of`] does).
    pub fn new(
        model: &'a D,
        hydro: &'a HullHydro,
        waves: &'a WaveField,
        cfg: &'a HullRunConfig,
        losses: Losses,
    ) -> Self {
        let nr = hydro.rotations.len();
        assert!(
            nr + cfg.pto.len() == N
                && losses.friction.len() == cfg.pto.len()
                && losses.hull_damping.len() == nr
                && nr <= MAX_LOADS,
            "the energy meter expects N = {N} coordinates: {nr} free rotations and one joint per PTO law ({}), with their losses",
            cfg.pto.len()
        );
        let joints = cfg.pto.len();
        Self {
            model,
            hydro,
            waves,
            pto: &cfg.pto,
            control: &cfg.control,
            locked: &cfg.locked,
            losses,
            start: None,
            end: None,
            works: Works {
                pto: vec![0.0; joints],
                friction: vec![0.0; joints],
                ..Works::default()
            },
        }
    }

    /// Adds the powers at (t, y), times `weight` (s), to the integrals.
    fn add_powers(&mut self, t: f64, y: &[f64; P], weight: f64) {
        let nr = self.hydro.rotations.len();
        let mut exc = [0.0; MAX_LOADS];
        self.waves.at(t, &mut exc[..nr]);
        let mut off = 2 * N;
        for (r, rot) in self.hydro.rotations.iter().enumerate() {
            let rate = y[N + r];
            let n = rot.memory.states();
            let m_rad = rot.memory.output(&y[off..off + n]);
            off += n;
            self.works.excitation += weight * exc[r] * rate;
            self.works.radiated += weight * m_rad * rate;
            self.works.hull_damping += weight * self.losses.hull_damping[r] * rate * rate;
        }
        for (k, law) in self.pto.iter().enumerate() {
            let rate = y[N + nr + k];
            let rate2 = rate.powi(2);
            let power = match self.control.get(k) {
                Some(&control) if control != Control::Damper => {
                    Pto::new(*law, control).power(t, y[nr + k], rate)
                }
                _ => law.c_pto(t) * rate2,
            };
            self.works.pto[k] += weight * power;
            self.works.friction[k] += weight * self.losses.friction[k] * rate2;
        }
    }

    /// `[T, V, h]` at the state y.
    fn energies(&self, y: &[f64; P]) -> Option<[f64; 3]> {
        let q: [f64; N] = std::array::from_fn(|i| y[i]);
        let q_dot: [f64; N] = std::array::from_fn(|i| y[N + i]);
        let c = [0.0; MAX_LOADS];
        let wave = [0.0; MAX_LOADS];
        let loads = Loads {
            c_pto: &c[..self.pto.len()],
            wave: &wave[..self.hydro.rotations.len()],
            locked: self.locked,
        };
        self.model
            .energies(&q, &q_dot, &PlatformMotion::default(), &loads)
    }

    /// The balance from the start of the run to the last step seen; `None` before the
    /// run, or for a model without energies (the reduced models).
    pub fn account(&self) -> Option<EnergyAccount> {
        let start = self.start.as_ref()?;
        let (t0, y0) = start;
        let (t1, y1) = self.end.as_ref().unwrap_or(start);
        let [t_a, v_a, h_a] = self.energies(y0)?;
        let [t_b, v_b, h_b] = self.energies(y1)?;
        let w = &self.works;
        let jacobi_change_j = h_b - h_a;
        let mechanical_change_j = (t_b + v_b) - (t_a + v_a);
        let residual_j = w.excitation
            - w.radiated
            - w.hull_damping
            - w.pto.iter().sum::<f64>()
            - w.friction.iter().sum::<f64>()
            - jacobi_change_j;
        Some(EnergyAccount {
            duration_s: t1 - t0,
            excitation_j: w.excitation,
            radiated_j: w.radiated,
            hull_damping_j: w.hull_damping,
            pto_j: w.pto.clone(),
            friction_j: w.friction.clone(),
            spin_motor_j: mechanical_change_j - jacobi_change_j,
            mechanical_change_j,
            jacobi_change_j,
            residual_j,
        })
    }
}

impl<D: Dynamics<N> + ?Sized, const N: usize, const P: usize> Observer<P>
    for BalanceMeter<'_, D, N, P>
{
    fn begin(&mut self, t0: f64, y0: &[f64; P], _t_end: f64) {
        self.start = Some((t0, *y0));
    }

    fn observe(&mut self, step: &Step<'_, P>) -> ControlFlow<()> {
        for (t, w) in gauss_legendre_8_nodes(step.t_old, step.t_new) {
            let y = step.dense(t);
            self.add_powers(t, &y, w);
        }
        self.end = Some((step.t_new, step.y_new));
        ControlFlow::Continue(())
    }
}
