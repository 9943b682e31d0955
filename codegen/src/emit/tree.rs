//! Emission of a tree's module: `generated/<structure>/mod.rs` (the structure, the
//! coordinates, `Params`, and the models behind the engine's traits: `Model`, the full
//! one, implementing `Dynamics<N>` and `TreeJacobian<N>`, `LinearModel` and
//! `MathieuModel`), `full.rs` (M and F sharing one CSE, an unrolled LDLᵀ solve, the
//! reaction moment), `jacobian.rs`, `linear.rs`, `mathieu.rs` and `energy.rs`
//! ([`super::tree_models`]); each specialised and parametric.

use super::expr::{emit_body, ident};
use super::program::{bound_roots, statements, value};
use super::tree_models::{energy_file, jacobian_file, linear_file, mathieu_file, module_models};
use super::{GeneratedFile, SpecSource, finish_file, params_type};
use crate::expr::{ExprId, OpCount};
use crate::mechanics::Flavour;
use crate::mechanics::tree::TreeSystem;
use crate::models::DeriveError;
use crate::models::tree::{TreeDerivation, TreeModels, derive_tree};
use model_spec::{CoordinateKind, Spec};
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use rustc_hash::FxHashMap;

/// Derives a tree's full model and emits its module `dir` (files named `dir/…`).
pub fn generate_tree(
    spec: &Spec,
    source: &SpecSource,
    dir: &str,
) -> Result<(Vec<GeneratedFile>, TreeModels), DeriveError> {
    let models = derive_tree(spec)?;
    let file = |name: &str, tokens| finish_file(source, &format!("{dir}/{name}"), tokens);
    let files = vec![
        file("mod.rs", module_file(spec, &models)),
        file("full.rs", full_file(&models)),
        file("jacobian.rs", jacobian_file(&models)),
        file("linear.rs", linear_file(&models)),
        file("mathieu.rs", mathieu_file(&models)),
        file("energy.rs", energy_file(&models)),
    ];
    Ok((files, models))
}

pub(super) fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

fn module_file(spec: &Spec, models: &TreeModels) -> TokenStream {
    let structure = spec.structure_fingerprint();
    let d = &models.parametric;
    let sys = &d.system;
    let n = lit(d.n());
    let names: Vec<String> = spec.coordinates().into_iter().map(|c| c.name).collect();
    let ptos = lit(sys.joint_coordinates().count());
    let waves = lit(sys.free_rotations().count());
    let locked = lit(sys.locked_joints().count());
    let params = params_type(
        &sys.parameters,
        " The numbers of a spec whose structure is [`STRUCTURE`].",
        quote! {
            let body = |i: usize| spec.body.get(i);
            let hull = || spec.platform.hull.as_ref();
            let _ = (&body, &hull);
        },
    );
    let doc = module_doc(spec, models);
    let model_name = &spec.model.name;
    let models = module_models();
    quote! {
        #![doc = #doc]
        pub mod energy;
        pub mod full;
        pub mod jacobian;
        pub mod linear;
        pub mod mathieu;

        /// The structure these equations were generated for
        /// (`model_spec::Spec::structure_fingerprint`).
        pub const STRUCTURE: &str = #structure;
        /// The spec's model name.
        pub const NAME: &str = #model_name;
        /// The number of generalized coordinates.
        pub const N: usize = #n;
        /// The size of the state `[q, q̇]`.
        pub const STATES: usize = 2 * N;
        /// The generalized coordinates, in state order.
        pub const COORDINATES: [&str; N] = [#(#names),*];
        /// The joints with a PTO (the unlocked ones), in coordinate order: c_PTO inputs.
        pub const PTOS: usize = #ptos;
        /// The free platform rotations: wave-moment inputs.
        pub const WAVES: usize = #waves;
        /// The locked joints: angle inputs.
        pub const LOCKED: usize = #locked;

        #params

        #models
    }
}

fn module_doc(spec: &Spec, models: &TreeModels) -> String {
    let names: Vec<String> = spec.coordinates().into_iter().map(|c| c.name).collect();
    let s = &models.specialised;
    let p = &models.parametric;
    format!(
        " Equations of motion of `{}`, generated from its spec: a tree of {} joint(s) with\n \
         {} generalized coordinate(s) q = [{}] (rad).\n\n \
         `full` holds `M(q) q̈ = F(q, q̇, t)` (route 1 of docs/equations.md §8: each\n \
         joint's subtree balanced about its joint point, Kane's form for free platform\n \
         rotations), solved by an unrolled LDLᵀ, and the reaction moment the joints put on\n \
         the platform. Cost per evaluation of q̈: {} specialised, {} parametric (+ {} once\n \
         per parameter set). `jacobian` holds `∂q̈/∂q` and `∂q̈/∂q̇` ({} + {} specialised),\n \
         `linear` and `mathieu` the truncations of q̈ about rest (§8.6; {} and {}\n \
         specialised), `linear` also as a state-space system, `energy` T, V and the Jacobi\n \
         integral ({}). [`Model`], [`LinearModel`] and [`MathieuModel`] run them.",
        spec.model.name,
        spec.joint.len(),
        names.len(),
        names.join(", "),
        s.ops_accelerations,
        p.ops_accelerations,
        p.ops_once,
        s.jacobian.ops,
        s.jacobian.ops_solve,
        s.reduced.linear.ops,
        s.reduced.mathieu.ops,
        s.energy.ops,
    )
}

/// How each runtime input is read in the emitted functions.
pub(super) fn leaves(sys: &TreeSystem, q_ddot: bool) -> FxHashMap<ExprId, TokenStream> {
    let mut m = FxHashMap::default();
    for (i, c) in sys.coordinates.iter().enumerate() {
        let i = lit(i);
        m.insert(c.symbols.angle, quote! { q[#i] });
        m.insert(c.symbols.rate, quote! { q_dot[#i] });
        if q_ddot {
            m.insert(c.symbols.accel, quote! { q_ddot[#i] });
        }
    }
    let fields = [quote! { angle }, quote! { rate }, quote! { accel }];
    for (a, c) in sys.platform.iter().enumerate() {
        for (s, f) in [c.angle, c.rate, c.accel].into_iter().zip(&fields) {
            m.entry(s).or_insert_with(|| {
                let a = lit(a);
                quote! { motion.#f[#a] }
            });
        }
    }
    for (j, f) in sys.joint_coordinates().enumerate() {
        let j = lit(j);
        m.insert(sys.frames[f].c_pto, quote! { c_pto[#j] });
    }
    for (w, r) in sys.free_rotations().enumerate() {
        let w = lit(w);
        m.insert(sys.wave[r.index()], quote! { wave[#w] });
    }
    for (l, f) in sys.locked_joints().enumerate() {
        let l = lit(l);
        m.insert(sys.frames[f].angle.angle, quote! { locked[#l] });
    }
    m
}

/// The argument list; an argument the body does not read (none of whose symbols is in
/// `used`) gets a `_`.
pub(super) fn arguments(sys: &TreeSystem, used: &[ExprId], q_ddot: bool) -> TokenStream {
    let any = |xs: &[ExprId]| xs.iter().any(|x| used.contains(x));
    let name = |n: &str, xs: &[ExprId]| {
        if any(xs) {
            ident(n)
        } else {
            ident(&format!("_{n}"))
        }
    };
    let coords = &sys.coordinates;
    let q: Vec<ExprId> = coords.iter().map(|c| c.symbols.angle).collect();
    let qd: Vec<ExprId> = coords.iter().map(|c| c.symbols.rate).collect();
    let qdd: Vec<ExprId> = coords.iter().map(|c| c.symbols.accel).collect();
    let motion: Vec<ExprId> = sys
        .platform
        .iter()
        .flat_map(|c| [c.angle, c.rate, c.accel])
        .filter(|e| !q.contains(e) && !qd.contains(e) && !qdd.contains(e))
        .collect();
    let c_pto: Vec<ExprId> = sys
        .joint_coordinates()
        .map(|f| sys.frames[f].c_pto)
        .collect();
    let wave: Vec<ExprId> = sys.free_rotations().map(|r| sys.wave[r.index()]).collect();
    let locked: Vec<ExprId> = sys
        .locked_joints()
        .map(|f| sys.frames[f].angle.angle)
        .collect();
    let (q, qd, m, c, w, l) = (
        name("q", &q),
        name("q_dot", &qd),
        name("motion", &motion),
        name("c_pto", &c_pto),
        name("wave", &wave),
        name("locked", &locked),
    );
    let acc = if q_ddot {
        let a = name("q_ddot", &qdd);
        quote! { #a: &[f64; super::N], }
    } else {
        quote! {}
    };
    quote! {
        #q: &[f64; super::N], #qd: &[f64; super::N], #acc #m: &PlatformMotion,
        #c: &[f64], #w: &[f64], #l: &[f64]
    }
}

/// The `k: &Constants` argument, `_k` when `roots` read no precomputed constant (a
/// placeholder or an invariant node read as it is).
fn constants_argument(
    pool: &crate::expr::Pool,
    constants: &[(ExprId, ExprId)],
    roots: &[ExprId],
) -> TokenStream {
    let reachable: rustc_hash::FxHashSet<ExprId> = crate::expr::eval::topological(pool, roots)
        .into_iter()
        .collect();
    let reads = constants.iter().any(|(e, _)| reachable.contains(e));
    let k = if reads { ident("k") } else { ident("_k") };
    quote! { #k: &Constants, }
}

fn full_file(models: &TreeModels) -> TokenStream {
    let p = &models.parametric;
    let constants = constants_type(&p.system, &p.hoisted.constants, p.ops_once);
    let doc = quote! {
        //! The full model: q̈ from `M(q) q̈ = F(q, q̇, t)` and the reaction moment on the
        //! platform, specialised and parametric.
    };
    flavours_file(doc, constants, both_flavours(models, functions))
}

/// The functions `f` emits for each flavour, the specialised first.
pub(super) fn both_flavours(
    models: &TreeModels,
    f: impl Fn(&TreeDerivation, Flavour) -> TokenStream,
) -> TokenStream {
    let specialised = f(&models.specialised, Flavour::Specialised);
    let parametric = f(&models.parametric, Flavour::Parametric);
    quote! { #specialised #parametric }
}

/// A file of a tree's model in both flavours: its module documentation `doc`, what its
/// functions read (`Params`, `PlatformMotion`), the `items` before them (the parametric
/// flavour's `Constants` type) and the `functions`.
pub(super) fn flavours_file(
    doc: TokenStream,
    items: TokenStream,
    functions: TokenStream,
) -> TokenStream {
    quote! {
        #doc
        use super::Params;
        use crate::model::PlatformMotion;
        #items
        #functions
    }
}

/// The `Constants` type of one file: the parameter-only values `constants` (placeholder
/// or node, definition), computed once per parameter set at a cost of `once`.
pub(super) fn constants_type(
    sys: &TreeSystem,
    constants: &[(ExprId, ExprId)],
    once: OpCount,
) -> TokenStream {
    let pool = &sys.pool;
    let defs: Vec<ExprId> = constants.iter().map(|&(_, def)| def).collect();
    let mut params = FxHashMap::default();
    for p in &sys.parameters {
        let name = ident(&p.name);
        if let Some(e) = pool.symbol_expr(p.symbol) {
            params.insert(e, quote! { p.#name });
        }
    }
    let body = emit_body(pool, &defs, &params);
    let (stmts, roots) = (body.statements, body.roots);
    let count = lit(defs.len());
    let doc = format!(
        " The parameter-only subexpressions of the parametric flavour, computed once per\n \
         parameter set ({once})."
    );
    let p = if defs.is_empty() {
        ident("_p")
    } else {
        ident("p")
    };
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Constants {
            /// The precomputed values, in the order the evaluation reads them.
            pub k: [f64; #count],
        }

        impl Constants {
            /// Computes the parameter-only subexpressions for one parameter set.
            pub fn new(#p: &Params) -> Constants {
                #(#stmts)*
                Constants { k: [#(#roots),*] }
            }
        }
    }
}

/// How one flavour's functions read their inputs: the roots to emit, the names of the
/// runtime inputs (with or without q̈) and of the precomputed constants, and the flavour.
pub(super) struct Reading<'a> {
    pub roots: &'a [ExprId],
    pub read: FxHashMap<ExprId, TokenStream>,
    pub constants: &'a [(ExprId, ExprId)],
    pub flavour: Flavour,
}

impl<'a> Reading<'a> {
    /// Hoisted roots read with `constants` as `k.k[i]` (none for the specialised
    /// flavour, whose hoisting moves nothing: its invariants are numbers).
    pub fn new(
        sys: &TreeSystem,
        roots: &'a [ExprId],
        constants: &'a [(ExprId, ExprId)],
        flavour: Flavour,
        q_ddot: bool,
    ) -> Reading<'a> {
        // The specialised flavour's constants are numbers, folded: none are hoisted, so
        // its functions take no `k` (the emitters pass both flavours' constants as they
        // are).
        assert!(
            matches!(flavour, Flavour::Parametric) || constants.is_empty(),
            "the specialised flavour hoisted constants"
        );
        let mut read = leaves(sys, q_ddot);
        for (i, &(e, _)) in constants.iter().enumerate() {
            let i = lit(i);
            read.insert(e, quote! { k.k[#i] });
        }
        Reading {
            roots,
            read,
            constants,
            flavour,
        }
    }

    /// `name` with the flavour's suffix.
    pub fn name(&self, name: &str) -> proc_macro2::Ident {
        match self.flavour {
            Flavour::Specialised => ident(name),
            Flavour::Parametric => ident(&format!("{name}_parametric")),
        }
    }

    /// The `k: &Constants,` argument of the parametric flavour.
    pub fn constants_argument(&self, pool: &crate::expr::Pool, roots: &[ExprId]) -> TokenStream {
        match self.flavour {
            Flavour::Specialised => quote! {},
            Flavour::Parametric => constants_argument(pool, self.constants, roots),
        }
    }
}

/// `accelerations` and `reaction` of one flavour.
fn functions(d: &TreeDerivation, flavour: Flavour) -> TokenStream {
    let sys = &d.system;
    let pool = &sys.pool;
    let n = d.n();
    let h = &d.hoisted;
    let r = Reading::new(sys, &h.roots, &h.constants, flavour, false);
    let split = n * (n + 1) / 2 + n;
    let acc = accelerations_fn(d, &r, split);
    let r_roots = &r.roots[split..];
    let read_acc = Reading::new(sys, &h.roots, &h.constants, flavour, true).read;
    let used = pool.free_symbols(r_roots);
    let body = emit_body(pool, r_roots, &read_acc);
    let (stmts, outs) = (body.statements, body.roots);
    let args = arguments(sys, &used, true);
    let k = r.constants_argument(pool, r_roots);
    let name = r.name("reaction");
    let doc = format!(
        " The moment the joints' subtrees put on the platform about O', platform axes (N m),\n \
         at the accelerations `q_ddot`, {}. Cost per call: {}.",
        flavour_words(flavour),
        d.ops_reaction
    );
    quote! {
        #acc

        #[doc = #doc]
        #[allow(clippy::too_many_arguments)]
        pub fn #name(#k #args) -> [f64; 3] {
            #(#stmts)*
            [#(#outs),*]
        }
    }
}

/// q̈ from M and F: the shared body, then the unrolled solve.
fn accelerations_fn(d: &TreeDerivation, r: &Reading<'_>, split: usize) -> TokenStream {
    let sys = &d.system;
    let roots = &r.roots[..split];
    let (mut program, x) = d.solve_program(&|i| sys.pool.is_zero(roots[i]));
    let live = program.retain_live(&x);
    let stmts = bound_roots(&sys.pool, roots, &live, &r.read);
    let solve = statements(&program);
    let xs = x.iter().map(value);
    let used = sys.pool.free_symbols(roots);
    let args = arguments(sys, &used, false);
    let k = r.constants_argument(&sys.pool, roots);
    let name = r.name("accelerations");
    let doc = format!(
        " The accelerations q̈ (rad/s²) from `M(q) q̈ = F`, {}. Cost per call: {} for M and\n \
         F, then the LDLᵀ solve ({}).",
        flavour_words(r.flavour),
        d.ops_accelerations,
        program.ops()
    );
    quote! {
        #[doc = #doc]
        #[inline]
        #[allow(clippy::too_many_arguments)]
        pub fn #name(#k #args) -> [f64; super::N] {
            #(#stmts)*
            #(#solve)*
            [#(#xs),*]
        }
    }
}

pub(super) fn flavour_words(f: Flavour) -> &'static str {
    match f {
        Flavour::Specialised => "with the spec's numbers folded in",
        Flavour::Parametric => "with the spec's numbers read from precomputed [`Constants`]",
    }
}

/// Whether a spec's structure is handled by the tree path (anything but one gimbal).
pub fn is_tree(spec: &Spec) -> bool {
    !spec.is_single_gimbal()
}

/// The coordinates' names, for reports.
pub fn coordinate_names(spec: &Spec) -> Vec<String> {
    spec.coordinates()
        .into_iter()
        .map(|c| match c.kind {
            CoordinateKind::Rotation(_) | CoordinateKind::Joint(_) => c.name,
        })
        .collect()
}
