//! The energies of a tree, for energy accounting at run time (`gyro-sim simulate --json`
//! on a hull, docs/hydro.md §6): the kinetic energy T (the hull's infinite-frequency
//! added inertia included), the potential energy V (gravity and the hull's hydrostatic
//! restoring ½ C_r q_r²), and the Jacobi integral
//!
//! ```text
//! h = Σ_i q̇_i ∂L/∂q̇_i − L,    L = T − V
//! ```
//!
//! With the flywheels' spin held by a motor (a rheonomic constraint), h and not T + V is
//! what the generalized forces alone change: `dh/dt = Σ_i Q_i q̇_i` with Q the
//! non-conservative generalized forces (PTO, friction, hull damping, wave and radiation
//! moments), for a platform that is not moved by prescription. The difference
//! `(T + V) − h = T₁ + 2T₀` (the parts of T linear in and free of q̇) changes by the
//! spin motors' work.

use super::{DeriveError, Stage};
use crate::expr::{ExprId, Hoisted, OpCount};
use crate::mechanics::tree::{TreeKinematics, TreeSystem, kinetic_energy, potential_energy};

/// The energies in emission order: `[T, V, h]`.
#[derive(Clone, Debug)]
pub struct TreeEnergy {
    /// T, V and h.
    pub outputs: Vec<ExprId>,
    /// With the parameter-only work moved out.
    pub hoisted: Hoisted,
    /// Operations of one evaluation.
    pub ops: OpCount,
    /// Operations of the precomputation (zero for the specialised flavour).
    pub ops_once: OpCount,
}

/// T, V and h of the tree whose kinematics are `k`.
pub fn energies(sys: &mut TreeSystem, k: &TreeKinematics) -> Result<TreeEnergy, DeriveError> {
    let t = kinetic_energy(sys, k);
    let v = potential_energy(sys, k);
    let l = sys.pool.sub(t, v);
    let mut terms = vec![sys.pool.neg(l)];
    for c in sys.coordinates.clone() {
        let s = sys.symbol(c.symbols.rate);
        let p = sys.pool.diff(l, s);
        terms.push(sys.pool.mul(&[c.symbols.rate, p]));
    }
    let h = sys.pool.add(&terms);
    let outputs = vec![t, v, h];
    let hoisted = super::tree_reduced::hoist_checked(sys, &outputs, Stage::Energies)?;
    let ops = super::tree::ops_given(&sys.pool, &hoisted, &hoisted.roots);
    let ops_once = super::tree::once_of(&sys.pool, &hoisted, &hoisted.roots);
    Ok(TreeEnergy {
        outputs,
        hoisted,
        ops,
        ops_once,
    })
}
