//! Emission of a tree's Jacobian, linear and Mathieu models and energies (`jacobian.rs`,
//! `linear.rs`, `mathieu.rs`, `energy.rs`), and of the model types of its `mod.rs`.

use super::expr::emit_body;
use super::program::{bound_roots, statements, value};
use super::tree::{
    Reading, arguments, both_flavours, constants_type, flavour_words, flavours_file, lit,
};
use crate::ModelKind;
use crate::expr::eval::topological;
use crate::expr::{ExprId, Pool};
use crate::mechanics::Flavour;
use crate::mechanics::tree::TreeSystem;
use crate::models::tree::{TreeDerivation, TreeModels};
use crate::models::tree_jacobian::TreeJacobian;
use crate::models::tree_reduced::{EXCITATION_SLOTS, TreeReduced};
use proc_macro2::TokenStream;
use quote::quote;
use rustc_hash::FxHashSet;

/// The constants of `constants` that `roots` read.
fn read_constants(
    pool: &Pool,
    roots: &[ExprId],
    constants: &[(ExprId, ExprId)],
) -> Vec<(ExprId, ExprId)> {
    let reachable: FxHashSet<ExprId> = topological(pool, roots).into_iter().collect();
    constants
        .iter()
        .filter(|(c, _)| reachable.contains(c))
        .copied()
        .collect()
}

/// The Jacobian's coefficients that its linear algebra reads, and their constants.
fn jacobian_live(d: &TreeDerivation) -> (Vec<ExprId>, Vec<(ExprId, ExprId)>) {
    let j = &d.jacobian;
    let live: Vec<ExprId> = j.live.iter().map(|&i| j.hoisted.roots[i]).collect();
    let constants = read_constants(&d.system.pool, &live, &j.hoisted.constants);
    (live, constants)
}

pub(super) fn jacobian_file(models: &TreeModels) -> TokenStream {
    let p = &models.parametric;
    let (_, constants) = jacobian_live(p);
    let ty = constants_type(&p.system, &constants, p.jacobian.ops_once);
    let doc = quote! {
        //! The Jacobian of the full model's accelerations with respect to the state,
        //! `∂q̈/∂q` and `∂q̈/∂q̇` (docs/equations.md §8.6): from the residual
        //! `r = M(q) q̈ − F`, `∂q̈/∂x = M⁻¹ (∂F/∂x − (∂M/∂x) q̈)`, with M, F and their
        //! derivatives in one schedule and one LDLᵀ factorisation for q̈ and every column.
    };
    flavours_file(doc, ty, both_flavours(models, jacobian_fn))
}

fn jacobian_fn(d: &TreeDerivation, flavour: Flavour) -> TokenStream {
    let sys = &d.system;
    let j: &TreeJacobian = &d.jacobian;
    let (live, constants) = jacobian_live(d);
    let r = Reading::new(sys, &j.hoisted.roots, &constants, flavour, false);
    let program = j.program(&|i| sys.pool.is_zero(j.hoisted.roots[i]));
    let stmts = bound_roots(&sys.pool, r.roots, &program.live, &r.read);
    let solve = statements(&program.program);
    let [dq, dqd] = program.blocks.map(|b| {
        let rows = b.iter().map(|row| {
            let xs = row.iter().map(value);
            quote! { [#(#xs),*] }
        });
        quote! { [#(#rows),*] }
    });
    let used = sys.pool.free_symbols(&live);
    let args = arguments(sys, &used, false);
    let k = r.constants_argument(&sys.pool, &live);
    let name = r.name("jacobian");
    let doc = format!(
        " `(∂q̈/∂q, ∂q̈/∂q̇)`, each `[i][k] = ∂q̈_i/∂x_k`, {}. Cost per call: {} for the\n \
         coefficients, then {} for the factorisation, q̈ and the columns.",
        flavour_words(flavour),
        j.ops,
        j.ops_solve
    );
    quote! {
        #[doc = #doc]
        #[inline]
        #[allow(clippy::too_many_arguments, clippy::type_complexity)]
        pub fn #name(#k #args) -> ([[f64; super::N]; super::N], [[f64; super::N]; super::N]) {
            #(#stmts)*
            #(#solve)*
            (#dq, #dqd)
        }
    }
}

pub(super) fn energy_file(models: &TreeModels) -> TokenStream {
    let e = &models.parametric.energy;
    let ty = constants_type(&models.parametric.system, &e.hoisted.constants, e.ops_once);
    let doc = quote! {
        //! The energies of the full model, for energy accounting: the kinetic energy T
        //! (the hull's infinite-frequency added inertia included), the potential energy
        //! V (gravity, the hull's hydrostatic restoring) and the Jacobi integral
        //! `h = Σ q̇ ∂L/∂q̇ − L`, which the non-conservative generalized forces alone
        //! change when the spin is held by a motor; `T + V − h` changes by the spin
        //! motors' work.
    };
    flavours_file(doc, ty, both_flavours(models, energy_fn))
}

/// `energies` of one flavour: `[T, V, h]`.
fn energy_fn(d: &TreeDerivation, flavour: Flavour) -> TokenStream {
    let sys = &d.system;
    let e = &d.energy;
    let r = Reading::new(sys, &e.hoisted.roots, &e.hoisted.constants, flavour, false);
    let body = emit_body(&sys.pool, r.roots, &r.read);
    let (stmts, outs) = (body.statements, body.roots);
    let used = sys.pool.free_symbols(r.roots);
    let args = arguments(sys, &used, false);
    let k = r.constants_argument(&sys.pool, r.roots);
    let name = r.name("energies");
    let doc = format!(
        " `[T, V, h]` (J): the kinetic and potential energy and the Jacobi integral at\n \
         (q, q̇), {}. Cost per call: {}.",
        flavour_words(flavour),
        e.ops
    );
    quote! {
        #[doc = #doc]
        #[allow(clippy::too_many_arguments)]
        pub fn #name(#k #args) -> [f64; 3] {
            #(#stmts)*
            [#(#outs),*]
        }
    }
}

/// `accelerations` of a reduced model: the first n hoisted roots.
fn reduced_fn(sys: &TreeSystem, m: &TreeReduced, flavour: Flavour) -> TokenStream {
    let n = m.accelerations.len();
    let r = Reading::new(
        sys,
        &m.hoisted.roots[..n],
        &m.hoisted.constants,
        flavour,
        false,
    );
    let body = emit_body(&sys.pool, r.roots, &r.read);
    let (stmts, outs) = (body.statements, body.roots);
    let used = sys.pool.free_symbols(r.roots);
    let args = arguments(sys, &used, false);
    let k = r.constants_argument(&sys.pool, r.roots);
    let name = r.name("accelerations");
    let title = match m.kind {
        ModelKind::Mathieu => "Mathieu",
        _ => "linear",
    };
    let doc = format!(
        " The accelerations q̈ (rad/s²) of the {title} model, {}. Cost per call: {}.",
        flavour_words(flavour),
        m.ops
    );
    quote! {
        #[doc = #doc]
        #[inline]
        #[allow(clippy::too_many_arguments)]
        pub fn #name(#k #args) -> [f64; super::N] {
            #(#stmts)*
            [#(#outs),*]
        }
    }
}

pub(super) fn linear_file(models: &TreeModels) -> TokenStream {
    let p = &models.parametric;
    let waves = p.system.free_rotations().count();
    let inputs = lit(EXCITATION_SLOTS + waves);
    let ty = constants_type(
        &p.system,
        &p.reduced.linear.hoisted.constants,
        p.reduced.linear.ops_once,
    );
    let fns = both_flavours(models, |d, flavour| {
        let (reduced, state_space) = (
            reduced_fn(&d.system, &d.reduced.linear, flavour),
            state_space_fn(d, flavour),
        );
        quote! { #reduced #state_space }
    });
    let doc = quote! {
        //! The linear model (docs/equations.md §8.6): the first-order Taylor polynomial of
        //! the full model's q̈ about q = 0, q̇ = 0, the platform at rest and no wave moment,
        //! with c_PTO and the locked joints' angles exact. As a state-space system,
        //! `y' = c + A y + B u`, y = [q, q̇], u = [the platform's angles, rates and
        //! accelerations (roll, pitch, yaw each), the wave moments].
    };
    let items = quote! {
        /// The size of the excitation u: 9 platform slots (those of free rotations,
        /// which are coordinates, have zero columns), then one wave moment per free
        /// rotation.
        pub const INPUTS: usize = #inputs;

        /// `y' = c + A y + B u`.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct StateSpace {
            /// c: the accelerations at the expansion point (zero when it is an
            /// equilibrium), under the zero velocities.
            pub c: [f64; super::STATES],
            /// A = ∂y'/∂y.
            pub a: [[f64; super::STATES]; super::STATES],
            /// B = ∂y'/∂u.
            pub b: [[f64; INPUTS]; super::STATES],
        }

        #ty
    };
    flavours_file(doc, items, fns)
}

/// `state_space`: c, A and B for the loads (c_PTO and the locked angles).
fn state_space_fn(d: &TreeDerivation, flavour: Flavour) -> TokenStream {
    let sys = &d.system;
    let m = &d.reduced.linear;
    let n = d.n();
    let r = Reading::new(
        sys,
        &m.hoisted.roots[n..],
        &m.hoisted.constants,
        flavour,
        false,
    );
    let body = emit_body(&sys.pool, r.roots, &r.read);
    let (stmts, outs) = (body.statements, body.roots);
    let inputs = outs.len() / n - 1 - 2 * n;
    let zero = quote! { 0.0 };
    let c = (0..n)
        .map(|_| zero.clone())
        .chain(outs[..n].iter().cloned());
    let a_rows = (0..2 * n).map(|i| {
        let row: Vec<TokenStream> = if i < n {
            (0..2 * n)
                .map(|k| {
                    if k == n + i {
                        quote! { 1.0 }
                    } else {
                        zero.clone()
                    }
                })
                .collect()
        } else {
            outs[n + (i - n) * 2 * n..n + (i - n + 1) * 2 * n].to_vec()
        };
        quote! { [#(#row),*] }
    });
    let b_start = n + 2 * n * n;
    let b_rows = (0..2 * n).map(|i| {
        let row: Vec<TokenStream> = if i < n {
            vec![zero.clone(); inputs]
        } else {
            outs[b_start + (i - n) * inputs..b_start + (i - n + 1) * inputs].to_vec()
        };
        quote! { [#(#row),*] }
    });
    let used = sys.pool.free_symbols(r.roots);
    let any = |xs: Vec<ExprId>| xs.iter().any(|x| used.contains(x));
    let c_pto_used = any(sys
        .joint_coordinates()
        .map(|f| sys.frames[f].c_pto)
        .collect());
    let locked_used = any(sys
        .locked_joints()
        .map(|f| sys.frames[f].angle.angle)
        .collect());
    let name_of = |n: &str, used: bool| {
        super::expr::ident(&if used { n.to_owned() } else { format!("_{n}") })
    };
    let (cp, lk) = (name_of("c_pto", c_pto_used), name_of("locked", locked_used));
    let k = r.constants_argument(&sys.pool, r.roots);
    let name = r.name("state_space");
    let doc = format!(
        " The linear model as `y' = c + A y + B u` for the PTO dampings `c_pto` and the\n \
         locked joints' angles `locked`, {}. Cost per call: {}.",
        flavour_words(flavour),
        d.reduced.matrices.ops
    );
    quote! {
        #[doc = #doc]
        pub fn #name(#k #cp: &[f64], #lk: &[f64]) -> StateSpace {
            #(#stmts)*
            StateSpace {
                c: [#(#c),*],
                a: [#(#a_rows),*],
                b: [#(#b_rows),*],
            }
        }
    }
}

pub(super) fn mathieu_file(models: &TreeModels) -> TokenStream {
    let m = &models.parametric.reduced.mathieu;
    let ty = constants_type(&models.parametric.system, &m.hoisted.constants, m.ops_once);
    let doc = quote! {
        //! The Mathieu model (docs/equations.md §8.6): the Taylor polynomial of the full
        //! model's q̈ of degree ≤ 1 in the state y = [q, q̇] and ≤ 1 in the excitation u
        //! (the prescribed platform motion and the wave moments), their products kept:
        //! `q̈ = c + B u + (A + Σ_m u_m C_m) y`, the parametric terms `u_m C_m y` being
        //! what the linear model loses.
    };
    let fns = both_flavours(models, |d, flavour| {
        reduced_fn(&d.system, &d.reduced.mathieu, flavour)
    });
    flavours_file(doc, ty, fns)
}

/// The model types of a tree's `mod.rs`: `Model` (the full model and its Jacobian),
/// `LinearModel` and `MathieuModel`, each specialised for the baked numbers and
/// parametric otherwise; the reduced models report the full model's reaction at their
/// accelerations.
pub(super) fn module_models() -> TokenStream {
    let full = full_model();
    let reduced = [
        reduced_model("LinearModel", "linear", "linear"),
        reduced_model("MathieuModel", "mathieu", "Mathieu"),
    ];
    quote! {
        #full
        #(#reduced)*

        impl LinearModel {
            /// The linear model as `y' = c + A y + B u` at `loads` (c_PTO and the locked
            /// angles; the wave moments are inputs, in u).
            pub fn state_space(&self, loads: &crate::model::Loads<'_>) -> linear::StateSpace {
                match &self.constants {
                    None => linear::state_space(loads.c_pto, loads.locked),
                    Some(k) => linear::state_space_parametric(k, loads.c_pto, loads.locked),
                }
            }
        }

        impl crate::model::TreeJacobian<N> for LinearModel {
            fn jacobian(
                &self,
                _q: &[f64; N],
                _q_dot: &[f64; N],
                _motion: &crate::model::PlatformMotion,
                loads: &crate::model::Loads<'_>,
            ) -> ([[f64; N]; N], [[f64; N]; N]) {
                let s = self.state_space(loads);
                let block = |offset: usize| std::array::from_fn(|i| std::array::from_fn(|k| s.a[N + i][offset + k]));
                (block(0), block(N))
            }
        }
    }
}

fn full_model() -> TokenStream {
    let full_head = dynamics_head("full", &super::expr::ident("full"));
    quote! {
        /// The full model for one parameter set: the specialised flavour for the baked
        /// numbers, the parametric one otherwise.
        #[derive(Clone, Debug, PartialEq)]
        pub struct Model {
            constants: Option<Box<full::Constants>>,
            jacobian: Option<Box<jacobian::Constants>>,
            energy: Option<Box<energy::Constants>>,
        }

        impl Model {
            /// The equations for `params`.
            pub fn new(params: &Params) -> Model {
                let parametric = *params != Params::BAKED;
                Model {
                    constants: parametric.then(|| Box::new(full::Constants::new(params))),
                    jacobian: parametric.then(|| Box::new(jacobian::Constants::new(params))),
                    energy: parametric.then(|| Box::new(energy::Constants::new(params))),
                }
            }
        }

        impl crate::model::Dynamics<N> for Model {
            #full_head

            fn reaction(
                &self,
                q: &[f64; N],
                q_dot: &[f64; N],
                q_ddot: &[f64; N],
                motion: &crate::model::PlatformMotion,
                loads: &crate::model::Loads<'_>,
            ) -> [f64; 3] {
                match &self.constants {
                    None => full::reaction(q, q_dot, q_ddot, motion, loads.c_pto, loads.wave, loads.locked),
                    Some(k) => full::reaction_parametric(k, q, q_dot, q_ddot, motion, loads.c_pto, loads.wave, loads.locked),
                }
            }

            fn energies(
                &self,
                q: &[f64; N],
                q_dot: &[f64; N],
                motion: &crate::model::PlatformMotion,
                loads: &crate::model::Loads<'_>,
            ) -> Option<[f64; 3]> {
                Some(match &self.energy {
                    None => energy::energies(q, q_dot, motion, loads.c_pto, loads.wave, loads.locked),
                    Some(k) => energy::energies_parametric(k, q, q_dot, motion, loads.c_pto, loads.wave, loads.locked),
                })
            }
        }

        impl crate::model::TreeJacobian<N> for Model {
            #[inline]
            fn jacobian(
                &self,
                q: &[f64; N],
                q_dot: &[f64; N],
                motion: &crate::model::PlatformMotion,
                loads: &crate::model::Loads<'_>,
            ) -> ([[f64; N]; N], [[f64; N]; N]) {
                match &self.jacobian {
                    None => jacobian::jacobian(q, q_dot, motion, loads.c_pto, loads.wave, loads.locked),
                    Some(k) => jacobian::jacobian_parametric(k, q, q_dot, motion, loads.c_pto, loads.wave, loads.locked),
                }
            }
        }
    }
}

/// The methods of `Dynamics` every tree model's type shares: its name, its flavour (by
/// whether it holds constants), its coordinates and its accelerations, which `module`
/// computes in both flavours.
fn dynamics_head(name: &str, module: &proc_macro2::Ident) -> TokenStream {
    quote! {
        fn name(&self) -> &'static str {
            #name
        }

        fn flavour_name(&self) -> &'static str {
            if self.constants.is_some() { "parametric" } else { "specialised" }
        }

        fn coordinates(&self) -> [&'static str; N] {
            COORDINATES
        }

        #[inline]
        fn accelerations(
            &self,
            q: &[f64; N],
            q_dot: &[f64; N],
            motion: &crate::model::PlatformMotion,
            loads: &crate::model::Loads<'_>,
        ) -> [f64; N] {
            match &self.constants {
                None => #module::accelerations(q, q_dot, motion, loads.c_pto, loads.wave, loads.locked),
                Some(k) => #module::accelerations_parametric(k, q, q_dot, motion, loads.c_pto, loads.wave, loads.locked),
            }
        }
    }
}

/// A reduced model's type `ty`, whose functions live in `module`.
fn reduced_model(ty: &str, module: &str, title: &str) -> TokenStream {
    let ty = super::expr::ident(ty);
    let m = super::expr::ident(module);
    let head = dynamics_head(module, &m);
    let doc = format!(
        " The {title} model (docs/equations.md §8.6) for one parameter set, specialised for\n \
         the baked numbers and parametric otherwise; its reaction moment is the full\n \
         model's at the {title} model's accelerations."
    );
    quote! {
        #[doc = #doc]
        #[derive(Clone, Debug, PartialEq)]
        pub struct #ty {
            full: Model,
            constants: Option<Box<#m::Constants>>,
        }

        impl #ty {
            /// The equations for `params`.
            pub fn new(params: &Params) -> #ty {
                let parametric = *params != Params::BAKED;
                #ty {
                    full: Model::new(params),
                    constants: parametric.then(|| Box::new(#m::Constants::new(params))),
                }
            }
        }

        impl crate::model::Dynamics<N> for #ty {
            #head

            fn reaction(
                &self,
                q: &[f64; N],
                q_dot: &[f64; N],
                q_ddot: &[f64; N],
                motion: &crate::model::PlatformMotion,
                loads: &crate::model::Loads<'_>,
            ) -> [f64; 3] {
                crate::model::Dynamics::reaction(&self.full, q, q_dot, q_ddot, motion, loads)
            }
        }
    }
}
