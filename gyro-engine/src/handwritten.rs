//! The hand-written full equation of motion: the benchmark baseline and the independent
//! cross-check of the generated models. [`TreeModel`] is its twin for any tree of joints:
//! the textbook rigid-body algorithms at run time (`handwritten/tree.rs`).
//!
//! [`Handwritten`] evaluates the vector form of the quasi-coordinate Lagrange equation (`docs/equations.md` §3.1)
//! numerically, with the spec's numbers folded into a handful of aggregate constants:
//!
//! ```text
//! a · [ d/dt(∂T/∂Ω) + Ω × ∂T/∂Ω + V × ∂T/∂V ] + ∂U/∂ε = −(c_PTO + c_f) ε̇
//! ```
//!
//! with, for the carried bodies i (mass m_i, principal inertia I_i about the own CoG in
//! gimbal axes, CoG offset ρ_i from G, constant spin s_i),
//!
//! ```text
//! T(V, Ω) = Σ ½ m_i |V + Ω × ρ_i|² + ½ (Ω + s_i)ᵀ I_i (Ω + s_i)
//!         = ½ m |V|² + V · (Ω × S) + ½ Ωᵀ J Ω + Ω · h_s + ½ Σ s_iᵀ I_i s_i
//! U       = g Σ m_i e_Zᵀ C (r0 + R(ε, a) ρ_i) = g k · (m r0 + R S)
//! ```
//!
//! where m = Σ m_i, S = Σ m_i ρ_i (first moment), J = Σ I_i + m_i(|ρ_i|² 1 − ρ_i ρ_iᵀ)
//! (inertia about G, gimbal axes), h_s = Σ I_i s_i (spin angular momentum) and
//! k = Cᵀ e_Z (the upward vertical in platform axes). The generalized momenta are
//!
//! ```text
//! ∂T/∂V = P = m V + Ω × S                    (linear momentum)
//! ∂T/∂Ω = H = J Ω + h_s + S × V              (angular momentum about G)
//! ```
//!
//! and the time derivatives of the quasi-velocities are taken analytically in gimbal
//! components, using d/dt(Rᵀ w) = Rᵀ ẇ − (a ε̇) × (Rᵀ w):
//!
//! ```text
//! Ω̇ = Rᵀ ω̇_P − ε̇ a × (Rᵀ ω_P) + a ε̈
//! V̇ = Rᵀ (ω̇_P × r0) − ε̇ a × V
//! ```
//!
//! Only `a · J Ω̇` carries ε̈, so the equation is `M ε̈ = F` with the constant
//! `M = aᵀ J a` (for the paper's geometry, I_ζ of Eq. 13). Gravity gives
//! `∂U/∂ε = g k · (a × R S) = g (a × S) · (Rᵀ k)`.
//!
//! The spin of a body is held constant relative to the gimbal (by its motor), so a
//! spinning body must be axisymmetric about its spin axis: its inertia in gimbal axes is
//! then constant, which the formulas above assume. The motor torque is internal to the
//! carried assembly and does not enter the projected moment equation; it does, however,
//! do work whenever the spin axis has a component along a, so with the platform at rest
//! the conserved quantity is the Jacobi integral `T + U − (a · h_s) ε̇`, which equals
//! `T + U` up to a constant only when `a · h_s = 0` (the paper's geometry).

use model_spec::{NotSingleGimbal, Spec};
use nalgebra::{Matrix3, Vector3};

use crate::model::{EquationOfMotion, PlatformMotion};

mod tree;

pub use tree::{
    MAX_VISITED_COORDINATES, TreeDynamics, TreeModel, TreeModelError, visit as visit_tree,
};

/// The full nonlinear model, hand-written (see the module docs for the equations).
///
/// Construction folds the spec into aggregate constants; each evaluation is a few
/// hundred floating-point operations on stack values (no allocation).
#[derive(Clone, Debug, PartialEq)]
pub struct Handwritten {
    /// a: unit precession (PTO) axis, platform = gimbal axes (R(ε, a) a = a).
    axis: Vector3<f64>,
    /// r0: O' → G, platform axes, m.
    r0: Vector3<f64>,
    /// g, m/s².
    gravity: f64,
    /// c_f, N m s/rad.
    friction: f64,
    /// m = Σ m_i, kg.
    total_mass: f64,
    /// S = Σ m_i ρ_i, gimbal axes, kg m.
    first_moment: Vector3<f64>,
    /// J = Σ I_i + m_i (|ρ_i|² 1 − ρ_i ρ_iᵀ): inertia of the assembly about G, gimbal axes.
    inertia: Matrix3<f64>,
    /// h_s = Σ I_i s_i: the spin angular momentum, gimbal axes.
    spin_momentum: Vector3<f64>,
    /// ½ Σ s_iᵀ I_i s_i: the kinetic energy of the spins alone.
    spin_energy: f64,
    /// J a.
    axial_inertia: Vector3<f64>,
    /// a × S: the lever of gravity and of the acceleration of G about the axis.
    axis_cross_moment: Vector3<f64>,
    /// a · S.
    axial_moment: f64,
    /// M = aᵀ J a (I_ζ for the paper's geometry).
    mass_matrix: f64,
}

/// The platform's angular kinematics in platform axes for C = Rz(ψ) Ry(θ) Rx(δ).
struct PlatformKinematics {
    /// ω_P = D Φ̇.
    angular_velocity: Vector3<f64>,
    /// ω̇_P = d/dt (D Φ̇) = D Φ̈ + Ḋ Φ̇.
    angular_acceleration: Vector3<f64>,
    /// k = Cᵀ e_Z: the upward vertical in platform axes.
    vertical: Vector3<f64>,
}

impl PlatformKinematics {
    fn new(motion: &PlatformMotion) -> Self {
        let [roll, pitch, _yaw] = motion.angle;
        let [roll_rate, pitch_rate, yaw_rate] = motion.rate;
        let [roll_accel, pitch_accel, yaw_accel] = motion.accel;
        let (sin_roll, cos_roll) = roll.sin_cos();
        let (sin_pitch, cos_pitch) = pitch.sin_cos();

        // ω_P = [δ̇ − ψ̇ sθ, θ̇ cδ + ψ̇ sδ cθ, ψ̇ cδ cθ − θ̇ sδ]
        //     = δ̇ e_x + θ̇ [0, cδ, −sδ] + ψ̇ k.
        let vertical = Vector3::new(-sin_pitch, sin_roll * cos_pitch, cos_roll * cos_pitch);
        let pitch_axis = Vector3::new(0.0, cos_roll, -sin_roll);
        let angular_velocity =
            Vector3::new(roll_rate, 0.0, 0.0) + pitch_axis * pitch_rate + vertical * yaw_rate;

        // d/dt [0, cδ, −sδ] = −δ̇ [0, sδ, cδ];
        // d/dt k = [−θ̇ cθ, δ̇ cδ cθ − θ̇ sδ sθ, −δ̇ sδ cθ − θ̇ cδ sθ].
        let pitch_axis_rate = Vector3::new(0.0, -sin_roll, -cos_roll) * roll_rate;
        let vertical_rate = Vector3::new(
            -pitch_rate * cos_pitch,
            roll_rate * cos_roll * cos_pitch - pitch_rate * sin_roll * sin_pitch,
            -roll_rate * sin_roll * cos_pitch - pitch_rate * cos_roll * sin_pitch,
        );
        let angular_acceleration = Vector3::new(roll_accel, 0.0, 0.0)
            + pitch_axis * pitch_accel
            + pitch_axis_rate * pitch_rate
            + vertical * yaw_accel
            + vertical_rate * yaw_rate;

        Self {
            angular_velocity,
            angular_acceleration,
            vertical,
        }
    }
}

/// The precession rotation R(ε, a) (Rodrigues), applied transposed: platform → gimbal
/// components.
struct Precession {
    axis: Vector3<f64>,
    cos: f64,
    sin: f64,
}

impl Precession {
    fn new(eps: f64, axis: Vector3<f64>) -> Self {
        let (sin, cos) = eps.sin_cos();
        Self { axis, cos, sin }
    }

    /// Rᵀ w = cos ε w − sin ε (a × w) + (1 − cos ε)(a · w) a.
    fn to_gimbal(&self, w: &Vector3<f64>) -> Vector3<f64> {
        w * self.cos - self.axis.cross(w) * self.sin
            + self.axis * ((1.0 - self.cos) * self.axis.dot(w))
    }
}

/// Quasi-velocities of the gimbal frame, gimbal axes.
struct GimbalVelocities {
    /// Rᵀ ω_P: the platform's angular velocity seen in the gimbal frame.
    carried_rate: Vector3<f64>,
    /// Ω = Rᵀ ω_P + a ε̇.
    angular_velocity: Vector3<f64>,
    /// V = Rᵀ (ω_P × r0): velocity of G.
    velocity: Vector3<f64>,
}

impl Handwritten {
    /// Folds a spec into the aggregate constants. The spec is taken as validated; the
    /// gimbal axis and the spin axes are normalized (they should already be unit). Only
    /// the one-joint case has these equations: another spec is refused
    /// ([`Spec::single_gimbal`]); the gimbal is its joint, `r0` its offset and `c_f` its
    /// friction.
    pub fn new(spec: &Spec) -> Result<Self, NotSingleGimbal> {
        let gimbal = spec.single_gimbal()?;
        let axis = unit(Vector3::from(gimbal.axis));
        let r0 = Vector3::from(gimbal.offset);

        let mut total_mass = 0.0;
        let mut first_moment = Vector3::zeros();
        let mut inertia = Matrix3::zeros();
        let mut spin_momentum = Vector3::zeros();
        let mut spin_energy = 0.0;
        for body in &spec.body {
            let m = body.mass;
            let rho = Vector3::from(body.offset);
            let own = Matrix3::from_diagonal(&Vector3::from(body.inertia));
            total_mass += m;
            first_moment += rho * m;
            // Parallel axes: I_i + m_i (|ρ|² 1 − ρ ρᵀ).
            inertia += own + (Matrix3::identity() * rho.norm_squared() - rho * rho.transpose()) * m;
            if let Some(spin) = &body.spin {
                let s = unit(Vector3::from(spin.axis)) * spin.rate;
                let h = own * s;
                spin_momentum += h;
                spin_energy += 0.5 * s.dot(&h);
            }
        }

        let axial_inertia = inertia * axis;
        Ok(Self {
            axis,
            r0,
            gravity: spec.model.gravity,
            friction: gimbal.friction,
            total_mass,
            first_moment,
            inertia,
            spin_momentum,
            spin_energy,
            axial_inertia,
            axis_cross_moment: axis.cross(&first_moment),
            axial_moment: axis.dot(&first_moment),
            mass_matrix: axis.dot(&axial_inertia),
        })
    }

    /// M = aᵀ J a, the (constant) coefficient of ε̈: the assembly's moment of inertia about
    /// the precession axis through G (I_ζ = I_sz + I_fz + I_pz + m_p l_p² for the paper).
    pub fn mass_matrix(&self) -> f64 {
        self.mass_matrix
    }

    /// F of `M ε̈ = F`: everything but the ε̈ term, moved to the right-hand side.
    pub fn generalized_force(
        &self,
        eps: f64,
        eps_dot: f64,
        motion: &PlatformMotion,
        c_pto: f64,
    ) -> f64 {
        let (platform, precession, gimbal) = self.kinematics(eps, eps_dot, motion);
        let a = &self.axis;
        let s = &self.first_moment;
        let omega = &gimbal.angular_velocity;
        let v = &gimbal.velocity;

        // Ω̇ without its a ε̈ part, and V̇, gimbal components.
        let precession_rate = a * eps_dot;
        let angular_acceleration = precession.to_gimbal(&platform.angular_acceleration)
            - precession_rate.cross(&gimbal.carried_rate);
        let acceleration = precession.to_gimbal(&platform.angular_acceleration.cross(&self.r0))
            - precession_rate.cross(v);

        // H = ∂T/∂Ω.
        let angular_momentum = self.inertia * omega + self.spin_momentum + s.cross(v);

        // a · d/dt(∂T/∂Ω) − M ε̈ = a·J Ω̇' + a·(S × V̇).
        let inertial = self.axial_inertia.dot(&angular_acceleration)
            + self.axis_cross_moment.dot(&acceleration);
        // a · (Ω × H) + a · (V × P), P = m V + Ω × S, V × V = 0.
        let gyroscopic = angular_momentum.dot(&a.cross(omega)) + a.dot(omega) * v.dot(s)
            - self.axial_moment * v.dot(omega);
        // ∂U/∂ε = g (a × S) · (Rᵀ k).
        let gravity = self.gravity
            * self
                .axis_cross_moment
                .dot(&precession.to_gimbal(&platform.vertical));

        -(c_pto + self.friction) * eps_dot - gravity - inertial - gyroscopic
    }

    /// Kinetic and potential energy (T, U), J, at one instant. T includes the spins'
    /// energy; U is zero with all CoGs at the height of O'.
    pub fn energy(&self, eps: f64, eps_dot: f64, motion: &PlatformMotion) -> (f64, f64) {
        let (platform, precession, gimbal) = self.kinematics(eps, eps_dot, motion);
        let omega = &gimbal.angular_velocity;
        let v = &gimbal.velocity;
        let s = &self.first_moment;

        let kinetic = 0.5 * self.total_mass * v.norm_squared()
            + v.dot(&omega.cross(s))
            + 0.5 * omega.dot(&(self.inertia * omega))
            + omega.dot(&self.spin_momentum)
            + self.spin_energy;
        let potential = self.gravity
            * (self.total_mass * platform.vertical.dot(&self.r0)
                + precession.to_gimbal(&platform.vertical).dot(s));
        (kinetic, potential)
    }

    /// The platform's kinematics, the precession by `eps` and the gimbal's velocities at
    /// the rate `eps_dot`.
    fn kinematics(
        &self,
        eps: f64,
        eps_dot: f64,
        motion: &PlatformMotion,
    ) -> (PlatformKinematics, Precession, GimbalVelocities) {
        let platform = PlatformKinematics::new(motion);
        let precession = Precession::new(eps, self.axis);
        let carried_rate = precession.to_gimbal(&platform.angular_velocity);
        let gimbal = GimbalVelocities {
            carried_rate,
            angular_velocity: carried_rate + self.axis * eps_dot,
            velocity: precession.to_gimbal(&platform.angular_velocity.cross(&self.r0)),
        };
        (platform, precession, gimbal)
    }
}

impl EquationOfMotion for Handwritten {
    fn name(&self) -> &'static str {
        "handwritten"
    }

    fn eps_ddot(&self, eps: f64, eps_dot: f64, motion: &PlatformMotion, c_pto: f64) -> f64 {
        self.generalized_force(eps, eps_dot, motion, c_pto) / self.mass_matrix
    }
}

/// w / |w|, or w itself when it is zero.
fn unit(w: Vector3<f64>) -> Vector3<f64> {
    let n = w.norm();
    if n > 0.0 { w / n } else { w }
}

#[cfg(test)]
mod tests;
