//! The models of a tree of joints in both flavours, ready for emission: the full model
//! `M(q) q̈ = F(q, q̇, t)` with the reaction moment on the platform, its Jacobian
//! ([`super::tree_jacobian`]), and the linear and Mathieu models
//! ([`super::tree_reduced`]), and its energies ([`super::tree_energy`]).

use super::DeriveError;
use super::ldlt::{self, Program, Value};
use super::tree_energy::{TreeEnergy, energies};
use super::tree_jacobian::{TreeJacobian, jacobian};
use super::tree_reduced::{ReducedModels, reduced_models};
use crate::expr::{ExprId, Hoisted, OpCount, Pool, SymbolId};
use crate::mechanics::Flavour;
use crate::mechanics::tree::{
    TreeEquations, TreeKinematics, TreeSystem, reaction_moment, subtree_momenta,
    tree_quasi_coordinates,
};
use model_spec::Spec;
use rustc_hash::FxHashSet;
use std::ops::Range;
use std::time::{Duration, Instant};

/// One flavour of a tree's full model.
pub struct TreeDerivation {
    pub system: TreeSystem,
    pub kinematics: TreeKinematics,
    /// Route 1's equations.
    pub equations: TreeEquations,
    /// The reaction moment on the platform about O', platform axes (holds q̈).
    pub reaction: [ExprId; 3],
    /// The outputs in emission order: M's upper triangle row by row, F, the reaction.
    pub outputs: Vec<ExprId>,
    /// The runtime inputs, in [`TreeSystem::inputs`] order, and the accelerations q̈.
    pub runtime: Vec<ExprId>,
    /// With the parameter-only work moved out (the parametric flavour's constants).
    pub hoisted: Hoisted,
    /// Operations of one evaluation of M and F, parameter-only work precomputed.
    pub ops_accelerations: OpCount,
    /// Operations of one evaluation of the reaction moment.
    pub ops_reaction: OpCount,
    /// Operations of the precomputation (zero for the specialised flavour).
    pub ops_once: OpCount,
    /// `∂q̈/∂q` and `∂q̈/∂q̇`.
    pub jacobian: TreeJacobian,
    /// The linear model (with its state matrices) and the Mathieu model.
    pub reduced: ReducedModels,
    /// T, V and the Jacobi integral h, for energy accounting.
    pub energy: TreeEnergy,
    /// Wall time of the full model, and of the Jacobian and reduced models after it.
    pub time: Duration,
    pub models_time: Duration,
}

impl TreeDerivation {
    /// The number of generalized coordinates.
    pub fn n(&self) -> usize {
        self.equations.force.len()
    }

    /// The index in `outputs` of M's entry (i, j), i ≤ j.
    pub fn mass_index(&self, i: usize, j: usize) -> usize {
        let (i, j) = (i.min(j), i.max(j));
        let n = self.n();
        i * n - i * (i + 1) / 2 + j
    }

    /// The index in `outputs` of F's entry i.
    pub fn force_index(&self, i: usize) -> usize {
        let n = self.n();
        n * (n + 1) / 2 + i
    }

    /// The index in `outputs` of the reaction's component k.
    pub fn reaction_index(&self, k: usize) -> usize {
        let n = self.n();
        n * (n + 1) / 2 + n + k
    }

    /// The solve of `M q̈ = F` after the schedule of M and F, with the values of q̈;
    /// `zero(i)` says whether output i is identically zero.
    pub fn solve_program(&self, zero: &dyn Fn(usize) -> bool) -> (Program, Vec<Value>) {
        let value = |i: usize| if zero(i) { Value::Zero } else { Value::Root(i) };
        let mut p = Program::default();
        let n = self.n();
        let fac = ldlt::factor(&mut p, n, &|i, j| value(self.mass_index(i, j)));
        let f: Vec<Value> = (0..n).map(|i| value(self.force_index(i))).collect();
        let x = fac.solve(&mut p, &f, "");
        (p, x)
    }
}

/// The operations of the hoisted roots in `range`, the precomputed constants given.
pub(crate) fn ops_of(pool: &Pool, h: &Hoisted, range: Range<usize>) -> OpCount {
    ops_given(pool, h, &h.roots[range])
}

/// The operations of some of `h`'s roots, its precomputed constants given.
pub(crate) fn ops_given(pool: &Pool, h: &Hoisted, roots: &[ExprId]) -> OpCount {
    let given: FxHashSet<ExprId> = h.constants.iter().map(|&(c, _)| c).collect();
    pool.op_count_with(roots, &given)
}

/// The operations of computing the constants that some of `h`'s roots read.
pub(crate) fn once_of(pool: &Pool, h: &Hoisted, roots: &[ExprId]) -> OpCount {
    let reachable: FxHashSet<ExprId> = crate::expr::eval::topological(pool, roots)
        .into_iter()
        .collect();
    let defs: Vec<ExprId> = h
        .constants
        .iter()
        .filter(|(c, _)| reachable.contains(c))
        .map(|&(_, d)| d)
        .collect();
    pool.op_count(&defs)
}

/// Both flavours of a tree's full model.
pub struct TreeModels {
    pub specialised: TreeDerivation,
    pub parametric: TreeDerivation,
    pub total_time: Duration,
}

impl TreeModels {
    pub fn flavour(&self, f: Flavour) -> &TreeDerivation {
        match f {
            Flavour::Specialised => &self.specialised,
            Flavour::Parametric => &self.parametric,
        }
    }
}

/// Derives a tree's full model in both flavours (route 1).
pub fn derive_tree(spec: &Spec) -> Result<TreeModels, DeriveError> {
    let start = Instant::now();
    let specialised = derive_tree_flavour(spec, Flavour::Specialised)?;
    let parametric = derive_tree_flavour(spec, Flavour::Parametric)?;
    Ok(TreeModels {
        specialised,
        parametric,
        total_time: start.elapsed(),
    })
}

/// Derives one flavour. A constant that is not finite is an error (the 1-DoF path names
/// the fields behind it; here the refusal says what overflowed).
pub fn derive_tree_flavour(spec: &Spec, flavour: Flavour) -> Result<TreeDerivation, DeriveError> {
    let start = Instant::now();
    let mut sys = TreeSystem::new(spec, flavour)?;
    let (equations, kinematics) = tree_quasi_coordinates(&mut sys);
    let momenta = subtree_momenta(&mut sys, &kinematics);
    let reaction = reaction_moment(&mut sys, &kinematics, &momenta);
    refused(&sys, flavour)?;
    let n = equations.force.len();
    let mut outputs = Vec::with_capacity(n * (n + 1) / 2 + n + 3);
    for i in 0..n {
        outputs.extend((i..n).map(|j| equations.mass[i][j]));
    }
    outputs.extend(equations.force.iter().copied());
    outputs.extend(reaction);
    let mut runtime = sys.inputs();
    runtime.extend(sys.coordinates.iter().map(|c| c.symbols.accel));
    let varying: Vec<SymbolId> = runtime.iter().map(|&e| sys.symbol(e)).collect();
    let hoisted = sys.pool.hoist_invariants(&outputs, &varying);
    refused(&sys, flavour)?;
    let split = n * (n + 1) / 2 + n;
    // The precomputed constants are given: counting through them would charge the
    // parametric flavour for work it does once per parameter set.
    let ops_accelerations = ops_of(&sys.pool, &hoisted, 0..split);
    let ops_reaction = ops_of(&sys.pool, &hoisted, split..outputs.len());
    let ops_once = hoisted.once;
    let time = start.elapsed();
    let jacobian = jacobian(&mut sys, &equations)?;
    let reduced = reduced_models(&mut sys, &equations)?;
    let energy = energies(&mut sys, &kinematics)?;
    Ok(TreeDerivation {
        system: sys,
        kinematics,
        equations,
        reaction,
        outputs,
        runtime,
        hoisted,
        ops_accelerations,
        ops_reaction,
        ops_once,
        jacobian,
        reduced,
        energy,
        time,
        models_time: start.elapsed() - time,
    })
}

fn refused(sys: &TreeSystem, flavour: Flavour) -> Result<(), DeriveError> {
    super::check_finite(&sys.pool, flavour, super::Stage::EquationOfMotion)
}
