//! The equation of motion `M ε̈ = F` as both derivation routes produce it.

use super::system::System;
use crate::expr::ExprId;

/// `residual = 0` is the equation of motion; it is linear in ε̈ with `M = ∂residual/∂ε̈`
/// and `F = −residual|ε̈=0`.
#[derive(Clone, Copy, Debug)]
pub struct EquationOfMotion {
    pub residual: ExprId,
    /// The generalized mass M (for the gimbal: its inertia about the joint axis).
    pub mass: ExprId,
    /// The generalized force F, with the PTO and friction torque −(c_PTO + c_f) ε̇.
    pub force: ExprId,
    /// `ε̈ = F / M`.
    pub eps_ddot: ExprId,
}

impl EquationOfMotion {
    /// Splits a residual that is linear in ε̈.
    pub fn from_residual(sys: &mut System, residual: ExprId) -> EquationOfMotion {
        let accel = sys.inputs.eps.accel;
        let s = sys.pool.as_symbol(accel).expect("ε̈ is a symbol");
        let mass = sys.pool.diff(residual, s);
        let zero = sys.pool.zero();
        let at_rest = sys.pool.substitute(residual, &[(s, zero)]);
        let force = sys.pool.neg(at_rest);
        let eps_ddot = sys.pool.div(force, mass);
        EquationOfMotion {
            residual,
            mass,
            force,
            eps_ddot,
        }
    }
}

/// The generalized damping torque `(c_PTO + c_f) ε̇`, moved to the left-hand side.
pub fn damping(sys: &mut System) -> ExprId {
    let c = sys.pool.add(&[sys.inputs.c_pto, sys.friction]);
    sys.pool.mul(&[c, sys.inputs.eps.rate])
}
