//! The linear and Mathieu models of a tree of joints (docs/equations.md §8.6).
//!
//! Both are truncations of the exact accelerations `q̈ = M(q, u)⁻¹ F(q, q̇, u)` about
//! the expansion point y = [q, q̇] = 0, u = 0, where u, the excitation, holds the
//! prescribed platform rotations' angles, rates and accelerations and the wave moments
//! on the free rotations; c_PTO and the locked joints' angles are not small and stay
//! exact coefficients. The Mathieu model keeps the monomials of degree ≤ 1 in y and ≤ 1
//! in u (their products are the parametric terms), the linear model those of total
//! degree ≤ 1.
//!
//! M depends on q and on the prescribed angles, so `M⁻¹F` is not truncated as a
//! quotient: M and F are truncated (one memo for all their entries), split into their
//! parts of degree (0,0), (1,0), (0,1), (1,1) in (y, u), and the truncated q̈ = a + b +
//! c + d of the same degrees is found order by order from `M q̈ = F`:
//!
//! ```text
//! M₀₀ a = F₀₀
//! M₀₀ b = F₁₀ − M₁₀ a
//! M₀₀ c = F₀₁ − M₀₁ a
//! M₀₀ d = F₁₁ − M₁₀ c − M₀₁ b − M₁₁ a
//! ```
//!
//! which is exactly the Taylor polynomial of q̈ in that truncation, with one
//! factorisation of M₀₀ (done symbolically: numbers for the specialised flavour, a
//! parameter-only expression, hoisted, for the parametric one). The constant a is the
//! acceleration at the expansion point, zero only when q = 0 is an equilibrium.

use super::{DeriveError, ModelKind, Stage};
use crate::expr::{ExprId, Hoisted, OpCount, Pool, SymbolId, Truncation};
use crate::mechanics::Flavour;
use crate::mechanics::tree::{TreeEquations, TreeSystem};

/// One reduced model of a tree: q̈ as expressions of the runtime inputs.
#[derive(Clone, Debug)]
pub struct TreeReduced {
    /// [`ModelKind::Linear`] or [`ModelKind::Mathieu`].
    pub kind: ModelKind,
    /// q̈, one expression per coordinate.
    pub accelerations: Vec<ExprId>,
    /// Every emitted root (the accelerations, then for the linear model the state
    /// matrices' entries) with the parameter-only work moved out.
    pub hoisted: Hoisted,
    /// Operations of one evaluation of q̈, parameter-only work precomputed.
    pub ops: OpCount,
    /// Operations of the precomputation (zero for the specialised flavour).
    pub ops_once: OpCount,
}

/// The Taylor coefficients of q̈ at the expansion point: `q̈ ≈ c + A y + B u + Σ_m u_m
/// C_m y`. The linear model is `y' = [q̇, c + A y + B u]`, the state-space system of the
/// lower halves (the q̈ rows) of its matrices, whose upper halves are 0, [0 I] and 0.
#[derive(Clone, Debug)]
pub struct StateMatrices {
    /// `c`: q̈ at the expansion point (zero when it is an equilibrium).
    pub constant: Vec<ExprId>,
    /// `A = ∂q̈/∂y`, n rows of 2n: the Jacobian at the expansion point.
    pub a: Vec<Vec<ExprId>>,
    /// `B = ∂q̈/∂u`, n rows of [`EXCITATION_SLOTS`] + waves (zero in a free rotation's
    /// platform slots).
    pub b: Vec<Vec<ExprId>>,
    /// `C_m = ∂²q̈/∂y ∂u_m`, `c[i][k][m]`: the Mathieu model's parametric terms.
    pub parametric: Vec<Vec<Vec<ExprId>>>,
    /// Operations of one evaluation of c, A and B.
    pub ops: OpCount,
}

/// The excitation u's platform slots: the angles, rates and accelerations of roll, pitch
/// and yaw, in `PlatformMotion` order; the wave moments follow.
pub const EXCITATION_SLOTS: usize = 9;

/// The linear and the Mathieu model of one flavour.
#[derive(Clone, Debug)]
pub struct ReducedModels {
    pub linear: TreeReduced,
    pub matrices: StateMatrices,
    pub mathieu: TreeReduced,
}

/// The excitation u: the 9 platform slots (`None` for a free rotation's, which are
/// coordinates) then the wave moments.
pub fn excitation(sys: &TreeSystem) -> Vec<Option<ExprId>> {
    let coordinates: Vec<ExprId> = sys
        .coordinates
        .iter()
        .flat_map(|c| [c.symbols.angle, c.symbols.rate, c.symbols.accel])
        .collect();
    let mut u: Vec<Option<ExprId>> = (0..3)
        .flat_map(|part| {
            sys.platform
                .iter()
                .map(move |c| [c.angle, c.rate, c.accel][part])
        })
        .map(|e| (!coordinates.contains(&e)).then_some(e))
        .collect();
    u.extend(sys.free_rotations().map(|r| Some(sys.wave[r.index()])));
    u
}

/// The state y = [q, q̇].
pub fn state(sys: &TreeSystem) -> Vec<ExprId> {
    let q = sys.coordinates.iter().map(|c| c.symbols.angle);
    q.chain(sys.coordinates.iter().map(|c| c.symbols.rate))
        .collect()
}

/// Derives both models from the equations of motion.
pub fn reduced_models(
    sys: &mut TreeSystem,
    eq: &TreeEquations,
) -> Result<ReducedModels, DeriveError> {
    let n = eq.force.len();
    let y = state(sys);
    let u = excitation(sys);
    let small: Vec<ExprId> = u.iter().flatten().copied().collect();
    let parts = graded_parts(sys, eq, &y, &small)?;
    let hierarchy = Hierarchy::solve(&mut sys.pool, n, &parts);
    check(sys, ModelKind::Mathieu)?;
    let matrices = coefficients(sys, &hierarchy, &y, &u);
    check(sys, ModelKind::Mathieu)?;
    let p = &mut sys.pool;
    let linear: Vec<ExprId> = (0..n)
        .map(|i| assemble(p, &matrices, i, &y, &u, false))
        .collect();
    let mathieu: Vec<ExprId> = (0..n)
        .map(|i| assemble(p, &matrices, i, &y, &u, true))
        .collect();
    let runtime = runtime_symbols(sys);
    let mut roots = linear.clone();
    roots.extend(matrices.roots());
    let (linear, ops_matrices) = package(sys, ModelKind::Linear, linear, &roots, &runtime);
    let mathieu_roots = mathieu.clone();
    let (mathieu, _) = package(sys, ModelKind::Mathieu, mathieu, &mathieu_roots, &runtime);
    check(sys, ModelKind::Mathieu)?;
    Ok(ReducedModels {
        linear,
        matrices: StateMatrices {
            ops: ops_matrices,
            ..matrices
        },
        mathieu,
    })
}

/// Row i of `c + A y + B u`, and with `parametric` the Mathieu model's
/// `c + B u + (A + Σ_m u_m C_m) y` (grouped by state variable: each y_k is multiplied
/// once by its coefficient, modulated by the excitation).
fn assemble(
    p: &mut Pool,
    m: &StateMatrices,
    i: usize,
    y: &[ExprId],
    u: &[Option<ExprId>],
    parametric: bool,
) -> ExprId {
    let mut terms = vec![m.constant[i]];
    for (k, &yk) in y.iter().enumerate() {
        let mut coefficient = vec![m.a[i][k]];
        if parametric {
            for (slot, um) in u.iter().enumerate() {
                if let Some(um) = *um {
                    coefficient.push(p.mul(&[m.parametric[i][k][slot], um]));
                }
            }
        }
        let c = p.add(&coefficient);
        terms.push(p.mul(&[c, yk]));
    }
    for (slot, um) in u.iter().enumerate() {
        if let Some(um) = *um {
            terms.push(p.mul(&[m.b[i][slot], um]));
        }
    }
    p.add(&terms)
}

fn check(sys: &TreeSystem, kind: ModelKind) -> Result<(), DeriveError> {
    super::check_finite(&sys.pool, sys.flavour, Stage::Model(kind))
}

/// `outputs` with their parameter-only work hoisted out (the run-time symbols of
/// [`runtime_symbols`] varying), once every number of the pool is checked finite: a
/// non-finite one is refused as a [`DeriveError::NonFinite`] of `stage`.
pub(super) fn hoist_checked(
    sys: &mut TreeSystem,
    outputs: &[ExprId],
    stage: Stage,
) -> Result<Hoisted, DeriveError> {
    let runtime = runtime_symbols(sys);
    let hoisted = sys.pool.hoist_invariants(outputs, &runtime);
    super::check_finite(&sys.pool, sys.flavour, stage)?;
    Ok(hoisted)
}

/// The symbols the emitted code reads at run time.
pub(super) fn runtime_symbols(sys: &TreeSystem) -> Vec<SymbolId> {
    sys.inputs().iter().map(|&e| sys.symbol(e)).collect()
}

/// Hoists `roots` (the first `accelerations.len()` being q̈) and counts the operations
/// of q̈ and of the rest.
fn package(
    sys: &mut TreeSystem,
    kind: ModelKind,
    accelerations: Vec<ExprId>,
    roots: &[ExprId],
    runtime: &[SymbolId],
) -> (TreeReduced, OpCount) {
    let hoisted = sys.pool.hoist_invariants(roots, runtime);
    let n = accelerations.len();
    let ops = super::tree::ops_of(&sys.pool, &hoisted, 0..n);
    let ops_rest = super::tree::ops_of(&sys.pool, &hoisted, n..roots.len());
    let ops_once = hoisted.once;
    let model = TreeReduced {
        kind,
        accelerations,
        hoisted,
        ops,
        ops_once,
    };
    (model, ops_rest)
}

impl StateMatrices {
    /// c, then A and B row by row: the emitted order.
    pub fn roots(&self) -> Vec<ExprId> {
        let mut v = self.constant.clone();
        v.extend(self.a.iter().flatten());
        v.extend(self.b.iter().flatten());
        v
    }
}

/// The entries of M's upper triangle and of F, each split by degree in (y, u).
struct Parts {
    /// `mass[g][upper(i, j)]` for the degrees g = (0,0), (1,0), (0,1), (1,1).
    mass: [Vec<ExprId>; 4],
    force: [Vec<ExprId>; 4],
}

/// Truncates M and F (one memo) and splits them by degree: with the state or the
/// excitation set to zero, what is left is the part of degree 0 in it; the truncated
/// polynomials are flat sums of monomials, so the differences cancel exactly.
fn graded_parts(
    sys: &mut TreeSystem,
    eq: &TreeEquations,
    y: &[ExprId],
    u: &[ExprId],
) -> Result<Parts, DeriveError> {
    let n = eq.force.len();
    let mut roots: Vec<ExprId> = Vec::with_capacity(n * (n + 1) / 2 + n);
    for i in 0..n {
        roots.extend((i..n).map(|j| eq.mass[i][j]));
    }
    roots.extend(eq.force.iter().copied());
    let p = &mut sys.pool;
    let trunc = Truncation::new().group(p, y, 1).group(p, u, 1);
    let full = p
        .taylor_all(&roots, &trunc)
        .map_err(|source| DeriveError::Taylor {
            model: "mathieu",
            source,
        })?;
    let zero = p.zero();
    let zeros = |p: &Pool, xs: &[ExprId]| -> Vec<(SymbolId, ExprId)> {
        xs.iter()
            .map(|&x| (p.as_symbol(x).expect("a symbol"), zero))
            .collect()
    };
    let (no_y, no_u) = (zeros(p, y), zeros(p, u));
    let both: Vec<(SymbolId, ExprId)> = no_y.iter().chain(&no_u).copied().collect();
    let p00 = p.substitute_all(&full, &both);
    let p_y = p.substitute_all(&full, &no_u);
    let p_u = p.substitute_all(&full, &no_y);
    let mut graded: [Vec<ExprId>; 4] = Default::default();
    for k in 0..full.len() {
        let (a, y_only, u_only) = (p00[k], p_y[k], p_u[k]);
        graded[0].push(a);
        graded[1].push(p.sub(y_only, a));
        graded[2].push(p.sub(u_only, a));
        let mixed = p.sub(full[k], y_only);
        let mixed = p.sub(mixed, u_only);
        graded[3].push(p.add(&[mixed, a]));
    }
    let split = n * (n + 1) / 2;
    let force = graded.clone().map(|g| g[split..].to_vec());
    let mass = graded.map(|mut g| {
        g.truncate(split);
        g
    });
    Ok(Parts { mass, force })
}

/// The index of (i, j) in an upper triangle stored row by row.
pub fn upper(n: usize, i: usize, j: usize) -> usize {
    let (i, j) = (i.min(j), i.max(j));
    i * n - i * (i + 1) / 2 + j
}

/// The order-by-order solution a, b, c, d (see the module doc).
struct Hierarchy {
    a: Vec<ExprId>,
    b: Vec<ExprId>,
    c: Vec<ExprId>,
    d: Vec<ExprId>,
}

impl Hierarchy {
    fn solve(p: &mut Pool, n: usize, parts: &Parts) -> Hierarchy {
        let m = |g: usize| {
            let v = &parts.mass[g];
            move |i: usize, j: usize| v[upper(n, i, j)]
        };
        let ldlt = SymbolicLdlt::factor(p, n, &m(0));
        let a = ldlt.solve(p, &parts.force[0]);
        let rhs = minus_products(p, &parts.force[1], &[(&m(1), &a)]);
        let b = ldlt.solve(p, &rhs);
        let rhs = minus_products(p, &parts.force[2], &[(&m(2), &a)]);
        let c = ldlt.solve(p, &rhs);
        let rhs = minus_products(p, &parts.force[3], &[(&m(1), &c), (&m(2), &b), (&m(3), &a)]);
        let d = ldlt.solve(p, &rhs);
        Hierarchy { a, b, c, d }
    }
}

type Entry<'a> = &'a dyn Fn(usize, usize) -> ExprId;

/// `f − Σ M v` for the (matrix, vector) pairs.
fn minus_products(
    p: &mut Pool,
    f: &[ExprId],
    products: &[(Entry<'_>, &Vec<ExprId>)],
) -> Vec<ExprId> {
    let n = f.len();
    (0..n)
        .map(|i| {
            let mut terms = vec![f[i]];
            for (m, v) in products {
                for (j, &vj) in v.iter().enumerate() {
                    let t = p.mul(&[m(i, j), vj]);
                    terms.push(p.neg(t));
                }
            }
            p.add(&terms)
        })
        .collect()
}

/// `M = L D Lᵀ` of a symmetric positive definite matrix, in the pool.
pub struct SymbolicLdlt {
    d: Vec<ExprId>,
    /// `l[j][i]`, i < j.
    l: Vec<Vec<ExprId>>,
}

impl SymbolicLdlt {
    /// Factors the matrix of entries `m(i, j)`, i ≤ j.
    pub fn factor(p: &mut Pool, n: usize, m: &dyn Fn(usize, usize) -> ExprId) -> SymbolicLdlt {
        let zero = p.zero();
        let mut d = Vec::with_capacity(n);
        let mut l = vec![vec![zero; n]; n];
        for i in 0..n {
            let mut terms = vec![m(i, i)];
            for k in 0..i {
                let t = p.mul(&[l[i][k], l[i][k], d[k]]);
                terms.push(p.neg(t));
            }
            d.push(p.add(&terms));
            for j in i + 1..n {
                let mut terms = vec![m(i, j)];
                for k in 0..i {
                    let t = p.mul(&[l[j][k], l[i][k], d[k]]);
                    terms.push(p.neg(t));
                }
                let num = p.add(&terms);
                l[j][i] = p.div(num, d[i]);
            }
        }
        SymbolicLdlt { d, l }
    }

    /// `M⁻¹ f`.
    pub fn solve(&self, p: &mut Pool, f: &[ExprId]) -> Vec<ExprId> {
        let n = f.len();
        let mut z: Vec<ExprId> = Vec::with_capacity(n);
        for (i, &fi) in f.iter().enumerate() {
            let mut terms = vec![fi];
            for (k, &zk) in z.iter().enumerate() {
                let t = p.mul(&[self.l[i][k], zk]);
                terms.push(p.neg(t));
            }
            z.push(p.add(&terms));
        }
        let mut x = vec![p.zero(); n];
        for i in (0..n).rev() {
            let mut terms = vec![p.div(z[i], self.d[i])];
            for (k, &xk) in x.iter().enumerate().skip(i + 1) {
                let t = p.mul(&[self.l[k][i], xk]);
                terms.push(p.neg(t));
            }
            x[i] = p.add(&terms);
        }
        x
    }
}

/// c, A, B and C from the hierarchy: a, and the derivatives of b, c and d, exact since
/// b is linear in y, c in u and d bilinear. For the specialised flavour each that is a
/// polynomial in c_PTO is expanded (numbers, and monomials of the loads).
fn coefficients(
    sys: &mut TreeSystem,
    h: &Hierarchy,
    y: &[ExprId],
    u: &[Option<ExprId>],
) -> StateMatrices {
    let flat = sys.flavour == Flavour::Specialised;
    let c_pto: Vec<ExprId> = sys
        .joint_coordinates()
        .map(|f| sys.frames[f].c_pto)
        .collect();
    let p = &mut sys.pool;
    let n = h.a.len();
    let ys: Vec<SymbolId> = y
        .iter()
        .map(|&e| p.as_symbol(e).expect("a symbol"))
        .collect();
    let us: Vec<Option<SymbolId>> = u.iter().map(|e| e.and_then(|e| p.as_symbol(e))).collect();
    let by_u = |p: &mut Pool, e: ExprId| -> Vec<ExprId> {
        us.iter()
            .map(|s| match s {
                Some(s) => p.diff(e, *s),
                None => p.zero(),
            })
            .collect()
    };
    let mut a = Vec::with_capacity(n);
    let mut b = Vec::with_capacity(n);
    let mut parametric = Vec::with_capacity(n);
    for i in 0..n {
        a.push(ys.iter().map(|&s| p.diff(h.b[i], s)).collect::<Vec<_>>());
        b.push(by_u(p, h.c[i]));
        let rows: Vec<Vec<ExprId>> = ys
            .iter()
            .map(|&s| {
                let dy = p.diff(h.d[i], s);
                by_u(p, dy)
            })
            .collect();
        parametric.push(rows);
    }
    let mut constant = h.a.clone();
    if flat {
        // Only polynomials in c_PTO: with a locked angle the coefficient holds the
        // reciprocal of a trigonometric sum, whose expansion multiplies out.
        let mut expand = |e: &mut ExprId| {
            if p.free_symbols(&[*e]).iter().all(|s| c_pto.contains(s)) {
                *e = p.expand(*e);
            }
        };
        constant.iter_mut().for_each(&mut expand);
        a.iter_mut().flatten().for_each(&mut expand);
        b.iter_mut().flatten().for_each(&mut expand);
        parametric
            .iter_mut()
            .flatten()
            .flatten()
            .for_each(&mut expand);
    }
    StateMatrices {
        constant,
        a,
        b,
        parametric,
        ops: OpCount::default(),
    }
}
