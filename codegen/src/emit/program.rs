//! Rendering of the straight-line linear algebra of [`crate::models::ldlt`]: after an
//! expression schedule whose outputs are bound as `o{i}`, one `let` per statement.

use super::expr::{emit_body, ident};
use crate::expr::{ExprId, Pool};
use crate::models::ldlt::{Program, Term, Value};
use proc_macro2::TokenStream;
use quote::quote;
use rustc_hash::FxHashMap;

/// A value as an expression.
pub fn value(v: &Value) -> TokenStream {
    match v {
        Value::Zero => quote! { 0.0 },
        Value::Root(i) => {
            let o = ident(&format!("o{i}"));
            quote! { #o }
        }
        Value::Var(name) => {
            let n = ident(name);
            quote! { #n }
        }
    }
}

fn product(t: &Term) -> TokenStream {
    let mut factors = t.factors.iter().map(value);
    let mut p = match factors.next() {
        Some(first) => first,
        None => quote! { 1.0 },
    };
    for f in factors {
        p = quote! { #p * #f };
    }
    if let Some(d) = &t.divisor {
        let d = value(d);
        p = quote! { #p / #d };
    }
    p
}

/// The program's statements.
pub fn statements(p: &Program) -> Vec<TokenStream> {
    p.statements
        .iter()
        .map(|s| {
            let mut sum = match s.terms.split_first() {
                None => quote! { 0.0 },
                Some((first, rest)) => {
                    let f = product(first);
                    let mut acc = if first.negative {
                        quote! { -#f }
                    } else {
                        f
                    };
                    for t in rest {
                        let x = product(t);
                        acc = if t.negative {
                            quote! { #acc - #x }
                        } else {
                            quote! { #acc + #x }
                        };
                    }
                    acc
                }
            };
            if let Some(d) = &s.divisor {
                let d = value(d);
                sum = if s.terms.len() > 1 {
                    quote! { (#sum) / #d }
                } else {
                    quote! { #sum / #d }
                };
            }
            let name = ident(&s.name);
            quote! { let #name = #sum; }
        })
        .collect()
}

/// The schedule of `roots[live]`, bound as `o{i}`: the shared subexpressions' `let`s,
/// then one `let o{i}` per live root.
pub fn bound_roots(
    pool: &Pool,
    roots: &[ExprId],
    live: &[usize],
    read: &FxHashMap<ExprId, TokenStream>,
) -> Vec<TokenStream> {
    let picked: Vec<ExprId> = live.iter().map(|&i| roots[i]).collect();
    let body = emit_body(pool, &picked, read);
    let mut stmts = body.statements;
    for (&i, r) in live.iter().zip(body.roots) {
        let o = ident(&format!("o{i}"));
        stmts.push(quote! { let #o = #r; });
    }
    stmts
}
