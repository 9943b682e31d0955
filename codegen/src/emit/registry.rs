//! The registry of generated structures: `generated/mod.rs`, which declares one module per
//! structure, re-exports the default one, and picks a spec's module at run time by its
//! structure fingerprint.

use super::GeneratedFile;
use super::expr::ident;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// One structure of the registry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Its module name under `generated/` (`twin_gyro`).
    pub module: String,
    /// The spec it was generated from, as shown to people.
    pub spec_path: String,
    /// Its structure fingerprint.
    pub fingerprint: String,
    /// How many generalized coordinates it has.
    pub coordinates: usize,
    /// For a tree (anything but one gimbal): the lengths of its loads (PTOs, wave
    /// moments, locked joints); `None` for a one-coordinate structure.
    pub tree: Option<[usize; 3]>,
}

/// The module name of a spec file's stem: `gyro-2dof` → `gyro_2dof`.
pub fn module_name(stem: &str) -> String {
    let s = crate::mechanics::system::identifier_chars(stem);
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        format!("s_{s}")
    } else {
        s
    }
}

/// `generated/mod.rs` for `entries`, `default` being the module of the embedded default
/// spec (whose items are re-exported at the top).
pub fn registry_file(entries: &[Entry], default: &str) -> GeneratedFile {
    let mods = entries.iter().map(|e| ident(&e.module));
    let def = ident(default);
    let count = Literal::usize_unsuffixed(entries.len());
    let table = entries.iter().map(|e| {
        let (m, spec, f) = (&e.module, &e.spec_path, &e.fingerprint);
        let n = Literal::usize_unsuffixed(e.coordinates);
        quote! { Structure { module: #m, spec: #spec, fingerprint: #f, coordinates: #n }, }
    });
    let one_dof = entries.iter().filter(|e| e.tree.is_none()).map(|e| {
        let m = ident(&e.module);
        quote! { if f == #m::STRUCTURE { return Some(#m::boxed(spec, kind)); } }
    });
    let jacobians = entries.iter().filter(|e| e.tree.is_none()).map(|e| {
        let m = ident(&e.module);
        quote! { if f == #m::STRUCTURE { return Some(#m::boxed_jacobian(spec)); } }
    });
    let kinds = entries.iter().filter_map(|e| {
        let [p, w, l] = e.tree?;
        let m = ident(&e.module);
        let n = Literal::usize_unsuffixed(e.coordinates);
        let s = Literal::usize_unsuffixed(2 * e.coordinates);
        let (p, w, l) = (lit(p), lit(w), lit(l));
        Some(quote! {
            if f == #m::STRUCTURE {
                let params = #m::Params::from_spec(spec);
                return match kind {
                    K::Full => Ok(v.visit::<#n, #s, _>(&#m::Model::new(&params), #p, #w, #l)),
                    K::Linear => Ok(v.visit::<#n, #s, _>(&#m::LinearModel::new(&params), #p, #w, #l)),
                    K::Mathieu => Ok(v.visit::<#n, #s, _>(&#m::MathieuModel::new(&params), #p, #w, #l)),
                    K::Handwritten => Err(v),
                };
            }
        })
    });
    let trees: Vec<TokenStream> = entries
        .iter()
        .filter_map(|e| {
            let [p, w, l] = e.tree?;
            let m = ident(&e.module);
            let n = Literal::usize_unsuffixed(e.coordinates);
            let s = Literal::usize_unsuffixed(2 * e.coordinates);
            let (p, w, l) = (lit(p), lit(w), lit(l));
            Some(quote! {
                if f == #m::STRUCTURE {
                    let model = #m::Model::new(&#m::Params::from_spec(spec));
                    return Ok(v.visit::<#n, #s, _>(&model, #p, #w, #l));
                }
            })
        })
        .collect();
    let jacobian_trees = trees.clone();
    let tokens = quote! {
        //! The generated equations of every structure `cargo xtask gen` knows (the shipped
        //! specs of `model-spec/specs/` and those added with `--spec`), one module each, and
        //! the lookup of a spec's module by its structure fingerprint. The embedded default
        //! spec's module is re-exported at the top.
        #(pub mod #mods;)*

        pub use #def::{Params, STRUCTURE, full, jacobian, linear, mathieu, taylor};

        /// One generated structure.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct Structure {
            /// Its module under `generated/`.
            pub module: &'static str,
            /// The spec it was generated from.
            pub spec: &'static str,
            /// Its structure fingerprint.
            pub fingerprint: &'static str,
            /// How many generalized coordinates it has.
            pub coordinates: usize,
        }

        /// Every generated structure.
        pub const STRUCTURES: [Structure; #count] = [#(#table)*];

        /// The generated structure a spec has, if any.
        pub fn structure_of(spec: &model_spec::Spec) -> Option<&'static Structure> {
            let f = spec.structure_fingerprint();
            STRUCTURES.iter().find(|s| s.fingerprint == f)
        }

        /// The model `kind` of a spec of a one-coordinate structure, with its flavour's
        /// name: `None` when the structure is not a generated one-coordinate one,
        /// `Some(None)` for the hand-written kind (not generated).
        #[allow(clippy::type_complexity)]
        pub fn one_dof(
            spec: &model_spec::Spec,
            kind: crate::equations::ModelKind,
        ) -> Option<Option<(Box<dyn crate::model::EquationOfMotion + Send + Sync>, &'static str)>> {
            let f = spec.structure_fingerprint();
            #(#one_dof)*
            let _ = kind;
            None
        }

        /// The full model's Jacobian of a spec of a one-coordinate structure.
        pub fn one_dof_jacobian(spec: &model_spec::Spec) -> Option<crate::model::JacobianFn> {
            let f = spec.structure_fingerprint();
            #(#jacobians)*
            None
        }

        /// Shows `v` the model of a spec of a multi-body structure, monomorphised for its
        /// size; `Err(v)` when the spec's structure is not a generated multi-body one.
        pub fn visit_tree<V: crate::model::TreeVisitor>(
            spec: &model_spec::Spec,
            v: V,
        ) -> Result<V::Output, V> {
            let f = spec.structure_fingerprint();
            #(#trees)*
            let _ = (&f, spec);
            Err(v)
        }

        /// Shows `v` the model `kind` (full, linear or Mathieu) of a spec of a
        /// multi-body structure, monomorphised for its size; `Err(v)` when the spec's
        /// structure is not a generated multi-body one, or for the hand-written kind.
        pub fn visit_tree_kind<V: crate::model::TreeVisitor>(
            spec: &model_spec::Spec,
            kind: crate::equations::ModelKind,
            v: V,
        ) -> Result<V::Output, V> {
            use crate::equations::ModelKind as K;
            let f = spec.structure_fingerprint();
            #(#kinds)*
            let _ = (&f, spec, kind);
            Err(v)
        }

        /// Shows `v` the full model of a spec of a multi-body structure with its
        /// Jacobian; `Err(v)` when the spec's structure is not a generated multi-body one.
        pub fn visit_tree_jacobian<V: crate::model::TreeJacobianVisitor>(
            spec: &model_spec::Spec,
            v: V,
        ) -> Result<V::Output, V> {
            let f = spec.structure_fingerprint();
            #(#jacobian_trees)*
            let _ = (&f, spec);
            Err(v)
        }
    };
    let file: syn::File = syn::parse2(tokens).expect("emitted code parses");
    let sources: Vec<&str> = entries.iter().map(|e| e.spec_path.as_str()).collect();
    GeneratedFile {
        name: "mod.rs".to_owned(),
        contents: format!(
            "// Generated by `cargo xtask gen` from {}, do not edit by hand.\n{}",
            sources.join(", "),
            prettyplease::unparse(&file)
        ),
    }
}

fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}
