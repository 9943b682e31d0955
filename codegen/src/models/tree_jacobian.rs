//! The Jacobian of a tree's accelerations with respect to the state (docs/equations.md
//! §8.6): for the residual `r(q, q̇, q̈) = M(q) q̈ − F(q, q̇, t)`, zero along the motion,
//!
//! ```text
//! ∂q̈/∂x_k = −M⁻¹ ∂r/∂x_k = M⁻¹ (∂F/∂x_k − (∂M/∂x_k) q̈)      for x_k in q, q̇
//! ```
//!
//! at the accelerations of the point. The emitted code computes M, F and the
//! coefficients ∂F/∂x_k, ∂M/∂x_k in one common-subexpression schedule (none reads q̈),
//! factors M once, solves for q̈, then contracts ∂M/∂x_k with q̈ and solves for each
//! column with the same factorisation.

use super::ldlt::{self, Program, Value};
use super::tree_reduced::upper;
use super::{DeriveError, ModelKind, Stage};
use crate::expr::{ExprId, Hoisted, OpCount, SymbolId};
use crate::mechanics::tree::{TreeEquations, TreeSystem};

/// The Jacobian's coefficients in emission order, with their costs.
#[derive(Clone, Debug)]
pub struct TreeJacobian {
    /// n, the number of coordinates.
    pub n: usize,
    /// M's upper triangle, F, then for each state variable x_k (q, then q̇) `∂F/∂x_k`
    /// and the upper triangle of `∂M/∂x_k`.
    pub outputs: Vec<ExprId>,
    /// With the parameter-only work moved out.
    pub hoisted: Hoisted,
    /// The outputs the linear algebra reads (those it does not need are not emitted:
    /// with M constant, F and q̈ are not).
    pub live: Vec<usize>,
    /// Operations of one evaluation of the coefficients that are read.
    pub ops: OpCount,
    /// Operations of the precomputation (zero for the specialised flavour).
    pub ops_once: OpCount,
    /// Operations of the factorisation, the contractions and the solves.
    pub ops_solve: OpCount,
}

impl TreeJacobian {
    fn triangle(&self) -> usize {
        self.n * (self.n + 1) / 2
    }

    /// The index of M's entry (i, j).
    pub fn mass_index(&self, i: usize, j: usize) -> usize {
        upper(self.n, i, j)
    }

    /// The index of F's entry i.
    pub fn force_index(&self, i: usize) -> usize {
        self.triangle() + i
    }

    fn block(&self, k: usize) -> usize {
        self.triangle() + self.n + k * (self.n + self.triangle())
    }

    /// The index of `∂F_i/∂x_k`, x = [q, q̇].
    pub fn force_derivative_index(&self, i: usize, k: usize) -> usize {
        self.block(k) + i
    }

    /// The index of `∂M_ij/∂x_k`.
    pub fn mass_derivative_index(&self, i: usize, j: usize, k: usize) -> usize {
        self.block(k) + self.n + upper(self.n, i, j)
    }
}

/// Differentiates M and F by every state variable and packages the coefficients.
pub fn jacobian(sys: &mut TreeSystem, eq: &TreeEquations) -> Result<TreeJacobian, DeriveError> {
    let n = eq.force.len();
    let mut outputs = upper_triangle(&eq.mass);
    outputs.extend(eq.force.iter().copied());
    let state: Vec<SymbolId> = super::tree_reduced::state(sys)
        .into_iter()
        .map(|e| sys.symbol(e))
        .collect();
    for &s in &state {
        let p = &mut sys.pool;
        outputs.extend(eq.force.iter().map(|&f| p.diff(f, s)));
        let dm: Vec<Vec<ExprId>> = eq
            .mass
            .iter()
            .map(|row| row.iter().map(|&m| p.diff(m, s)).collect())
            .collect();
        outputs.extend(upper_triangle(&dm));
    }
    let hoisted =
        super::tree_reduced::hoist_checked(sys, &outputs, Stage::Model(ModelKind::Jacobian))?;
    let mut jac = TreeJacobian {
        n,
        live: Vec::new(),
        ops: OpCount::default(),
        ops_once: OpCount::default(),
        outputs,
        hoisted,
        ops_solve: OpCount::default(),
    };
    let program = jac.program(&|i| sys.pool.is_zero(jac.hoisted.roots[i]));
    let live: Vec<ExprId> = program.live.iter().map(|&i| jac.hoisted.roots[i]).collect();
    jac.ops = super::tree::ops_given(&sys.pool, &jac.hoisted, &live);
    jac.ops_once = super::tree::once_of(&sys.pool, &jac.hoisted, &live);
    jac.ops_solve = program.program.ops();
    jac.live = program.live;
    Ok(jac)
}

fn upper_triangle(m: &[Vec<ExprId>]) -> Vec<ExprId> {
    let n = m.len();
    (0..n).flat_map(|i| (i..n).map(move |j| m[i][j])).collect()
}

/// The Jacobian's linear algebra, with the values it computes.
#[derive(Clone, Debug)]
pub struct JacobianProgram {
    pub program: Program,
    /// The outputs the program reads.
    pub live: Vec<usize>,
    /// `[∂q̈/∂q, ∂q̈/∂q̇]`, each `[i][k] = ∂q̈_i/∂x_k`.
    pub blocks: [Vec<Vec<Value>>; 2],
}

impl TreeJacobian {
    /// The program after the coefficient schedule: one factorisation of M, the solve for
    /// q̈, then per state variable the right-hand side `∂F/∂x_k − (∂M/∂x_k) q̈` and its
    /// solve (skipped where it is identically zero). `zero(i)` says whether output i is.
    pub fn program(&self, zero: &dyn Fn(usize) -> bool) -> JacobianProgram {
        let n = self.n;
        let value = |i: usize| if zero(i) { Value::Zero } else { Value::Root(i) };
        let mut p = Program::default();
        let fac = ldlt::factor(&mut p, n, &|i, j| value(self.mass_index(i, j)));
        let fac = fac.with_reciprocals(&mut p);
        let f: Vec<Value> = (0..n).map(|i| value(self.force_index(i))).collect();
        let x = fac.solve(&mut p, &f, "");
        let mut columns = Vec::with_capacity(2 * n);
        for k in 0..2 * n {
            let df: Vec<Value> = (0..n)
                .map(|i| value(self.force_derivative_index(i, k)))
                .collect();
            let dm = |i: usize, j: usize| value(self.mass_derivative_index(i, j, k));
            let rhs = ldlt::contraction(&mut p, &df, &dm, &x, &format!("c{k}_"));
            columns.push(fac.solve(&mut p, &rhs, &format!("c{k}_")));
        }
        let block = |b: usize| -> Vec<Vec<Value>> {
            (0..n)
                .map(|i| (0..n).map(|k| columns[b * n + k][i].clone()).collect())
                .collect()
        };
        let blocks = [block(0), block(1)];
        let outputs: Vec<Value> = blocks.iter().flatten().flatten().cloned().collect();
        let live = p.retain_live(&outputs);
        JacobianProgram {
            program: p,
            live,
            blocks,
        }
    }
}
