//! Taylor-series code from the CSE schedule: `generated/<spec>/taylor.rs`.
//!
//! The full model's DAG is lowered once to a straight-line program of Taylor-arithmetic
//! operations on coefficient slots (heyoka's "decomposition"): linear combinations, binary
//! products (Cauchy), squares, quotients and reciprocals, and sin/cos pairs. Each slot holds
//! the normalised Taylor coefficients `x_0 … x_MAX_ORDER` of one temporary along the
//! solution (`x(t₀ + τ) = Σ x_k τ^k`). The emitted function computes *order k of every
//! slot* from the orders below k, so one schedule serves every order:
//!
//! ```text
//! (a·b)_k  = Σ_{j=0..k} a_j b_{k−j}
//! (a/b)_k  = (a_k − Σ_{j<k} q_j b_{k−j}) / b_0
//! (sin a)_k =  (1/k) Σ_{j=1..k} j a_j (cos a)_{k−j}
//! (cos a)_k = −(1/k) Σ_{j=1..k} j a_j (sin a)_{k−j}
//! ```
//!
//! Integer powers are repeated squarings and products, negative ones a reciprocal of
//! those; numbers fold into the linear combinations (a scaled slot is never a slot of its
//! own). The first twelve slots are the inputs in the order of `Inputs::all` (ε, ε̇, the
//! platform angles, rates and accelerations per axis, c_PTO); the integrator fills their
//! order k before asking for order k of the rest (gyro-engine's `series` module holds the
//! arithmetic and the driver).

use crate::expr::{ExprId, Node, Pool};
use crate::models::{Derivation, ModelKind};
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use rustc_hash::FxHashMap;

/// How many input slots lead the program (ε, ε̇, 3 angles, 3 rates, 3 accelerations,
/// c_PTO): gyro-engine's `series::INPUTS`.
pub const INPUTS: usize = 12;

/// A lowered value: a number, or a scale times a slot.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Val {
    Num(f64),
    Slot(f64, usize),
}

/// One Taylor-arithmetic operation writing slot `out`.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// `out = Σ s_i x_i + constant` (the constant at order 0 only).
    Lin {
        out: usize,
        terms: Vec<(f64, usize)>,
        constant: f64,
    },
    /// `out = a · b`.
    Mul { out: usize, a: usize, b: usize },
    /// `out = a²`.
    Square { out: usize, a: usize },
    /// `out = num / den`.
    Div { out: usize, num: usize, den: usize },
    /// `out = 1 / den`.
    Recip { out: usize, den: usize },
    /// `(sin, cos) = (sin arg, cos arg)`.
    SinCos { sin: usize, cos: usize, arg: usize },
}

/// The lowered program of one model output.
#[derive(Clone, Debug)]
pub struct Program {
    /// Slots in all, inputs included.
    pub slots: usize,
    pub ops: Vec<Op>,
    /// The output, `scale · slot` (or a number when the output is constant).
    root: Val,
}

/// Floating-point operations of one order k ≥ 1 of a program, `fixed + per_k · k`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OrderCost {
    pub fixed: usize,
    pub per_k: usize,
    /// sin/cos pairs (each `2k` multiply–adds per order; one `sin_cos` at order 0).
    pub sin_cos: usize,
}

impl std::fmt::Display for OrderCost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} + {}·k ops per order k ({} sin/cos pairs)",
            self.fixed, self.per_k, self.sin_cos
        )
    }
}

impl Program {
    /// Whether every number the program would write is finite.
    fn literals_are_finite(&self) -> bool {
        let root = match self.root {
            Val::Num(x) | Val::Slot(x, _) => x.is_finite(),
        };
        root && self.ops.iter().all(|op| match op {
            Op::Lin {
                terms, constant, ..
            } => constant.is_finite() && terms.iter().all(|(s, _)| s.is_finite()),
            _ => true,
        })
    }

    /// The operation count of order k ≥ 1 (adds, multiplications and divisions).
    pub fn cost(&self) -> OrderCost {
        let mut c = OrderCost::default();
        for op in &self.ops {
            match op {
                Op::Lin { terms, .. } => {
                    let scaled = terms.iter().filter(|(s, _)| s.abs() != 1.0).count();
                    c.fixed += terms.len().saturating_sub(1) + scaled;
                }
                // k + 1 products, k additions.
                Op::Mul { .. } => {
                    c.fixed += 1;
                    c.per_k += 2;
                }
                // ⌈(k+1)/2⌉ products and as many additions, one doubling.
                Op::Square { .. } => {
                    c.fixed += 2;
                    c.per_k += 1;
                }
                // k products and subtractions, one division.
                Op::Div { .. } | Op::Recip { .. } => {
                    c.fixed += 1;
                    c.per_k += 2;
                }
                // Per function: k products j·a_j (shared), k multiply–adds, one division.
                Op::SinCos { .. } => {
                    c.fixed += 2;
                    c.per_k += 5;
                    c.sin_cos += 1;
                }
            }
        }
        c
    }
}

/// The input slots that are zero in the pitch-only program: roll and yaw with their
/// rates and accelerations (gyro-engine's `series::PITCH_ONLY_ZEROS`).
pub const PITCH_ONLY_ZEROS: [usize; 6] = [2, 4, 5, 7, 8, 10];

/// Lowers the full model's ε̈ of one flavour (the specialised one: its numbers are
/// folded, so every leaf is an input), the inputs `zero` being identically zero.
pub fn lower_full(d: &Derivation, zero: &[usize]) -> Program {
    let folded = lower_full_with(d, zero, true);
    if folded.literals_are_finite() {
        return folded;
    }
    // Folding multiplies the spec's numbers at generation time, which can overflow where
    // the model's own evaluation would not (a spec number near f64::MAX): then every
    // number gets a slot of its own and only the DAG's literals are written.
    lower_full_with(d, zero, false)
}

fn lower_full_with(d: &Derivation, zero: &[usize], fold: bool) -> Program {
    let pool = &d.system.pool;
    let model = d.model(ModelKind::Full);
    let inputs: FxHashMap<ExprId, usize> = d
        .system
        .inputs
        .all()
        .into_iter()
        .enumerate()
        .map(|(i, e)| (e, i))
        .collect();
    let mut l = Lowering {
        pool,
        inputs,
        zero: zero.to_vec(),
        fold,
        memo: FxHashMap::default(),
        products: FxHashMap::default(),
        powers: FxHashMap::default(),
        angles: FxHashMap::default(),
        ops: Vec::new(),
        next: INPUTS,
    };
    let root = l.lower(model.outputs[0]);
    eliminate_dead(Program {
        slots: l.next,
        ops: l.ops,
        root,
    })
}

/// The slots an operation reads.
fn reads(op: &Op) -> Vec<usize> {
    match op {
        Op::Lin { terms, .. } => terms.iter().map(|&(_, i)| i).collect(),
        Op::Mul { a, b, .. } => vec![*a, *b],
        Op::Square { a, .. } => vec![*a],
        // A quotient reads its own lower orders too, which it writes itself.
        Op::Div { num, den, .. } => vec![*num, *den],
        Op::Recip { den, .. } => vec![*den],
        Op::SinCos { arg, .. } => vec![*arg],
    }
}

/// The slots an operation writes.
fn writes(op: &Op) -> Vec<usize> {
    match op {
        Op::Lin { out, .. }
        | Op::Mul { out, .. }
        | Op::Square { out, .. }
        | Op::Div { out, .. }
        | Op::Recip { out, .. } => vec![*out],
        Op::SinCos { sin, cos, .. } => vec![*sin, *cos],
    }
}

/// Drops the operations the output does not depend on (those under a factor that
/// turned out zero) and numbers the remaining slots densely after the inputs.
fn eliminate_dead(p: Program) -> Program {
    let mut live = vec![false; p.slots];
    live[..INPUTS].iter_mut().for_each(|l| *l = true);
    if let Val::Slot(_, i) = p.root {
        live[i] = true;
    }
    let mut keep = vec![false; p.ops.len()];
    for (n, op) in p.ops.iter().enumerate().rev() {
        if writes(op).iter().any(|&w| live[w] && w >= INPUTS) {
            keep[n] = true;
            for r in reads(op) {
                live[r] = true;
            }
            // A sin/cos pair is computed together: both halves stay.
            for w in writes(op) {
                live[w] = true;
            }
        }
    }
    let mut renumber: Vec<usize> = (0..p.slots).collect();
    let mut next = INPUTS;
    for (slot, r) in renumber.iter_mut().enumerate().skip(INPUTS) {
        if live[slot] {
            *r = next;
            next += 1;
        }
    }
    let m = |i: usize| renumber[i];
    let ops = p
        .ops
        .into_iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(op, _)| match op {
            Op::Lin {
                out,
                terms,
                constant,
            } => Op::Lin {
                out: m(out),
                terms: terms.into_iter().map(|(s, i)| (s, m(i))).collect(),
                constant,
            },
            Op::Mul { out, a, b } => Op::Mul {
                out: m(out),
                a: m(a),
                b: m(b),
            },
            Op::Square { out, a } => Op::Square {
                out: m(out),
                a: m(a),
            },
            Op::Div { out, num, den } => Op::Div {
                out: m(out),
                num: m(num),
                den: m(den),
            },
            Op::Recip { out, den } => Op::Recip {
                out: m(out),
                den: m(den),
            },
            Op::SinCos { sin, cos, arg } => Op::SinCos {
                sin: m(sin),
                cos: m(cos),
                arg: m(arg),
            },
        })
        .collect();
    let root = match p.root {
        Val::Slot(s, i) => Val::Slot(s, m(i)),
        v => v,
    };
    Program {
        slots: next,
        ops,
        root,
    }
}

struct Lowering<'a> {
    pool: &'a Pool,
    inputs: FxHashMap<ExprId, usize>,
    /// Input slots that are identically zero.
    zero: Vec<usize>,
    /// Numbers folded into scales and constants (else each number is a slot).
    fold: bool,
    memo: FxHashMap<ExprId, Val>,
    products: FxHashMap<(usize, usize), usize>,
    powers: FxHashMap<(usize, u32), usize>,
    angles: FxHashMap<usize, (usize, usize)>,
    ops: Vec<Op>,
    next: usize,
}

impl Lowering<'_> {
    fn fresh(&mut self) -> usize {
        self.next += 1;
        self.next - 1
    }

    fn lower(&mut self, e: ExprId) -> Val {
        if let Some(&v) = self.memo.get(&e) {
            return v;
        }
        let v = match self.pool.node(e).clone() {
            Node::Num(n) if self.fold => Val::Num(n.to_f64()),
            Node::Num(n) => {
                let out = self.fresh();
                self.ops.push(Op::Lin {
                    out,
                    terms: Vec::new(),
                    constant: n.to_f64(),
                });
                Val::Slot(1.0, out)
            }
            Node::Sym(_) => {
                let slot = *self
                    .inputs
                    .get(&e)
                    .expect("the specialised full model reads only the runtime inputs");
                if self.zero.contains(&slot) {
                    Val::Num(0.0)
                } else {
                    Val::Slot(1.0, slot)
                }
            }
            Node::Add(ts) => self.sum(&ts),
            Node::Mul(fs) => self.product(&fs),
            Node::Pow(b, k) => match self.lower(b) {
                Val::Num(x) => Val::Num(x.powi(k)),
                Val::Slot(s, i) => {
                    let p = self.power(i, k.unsigned_abs());
                    let p = if k < 0 { self.recip(p) } else { p };
                    Val::Slot(s.powi(k), p)
                }
            },
            Node::Sin(x) => self.trig(x, true),
            Node::Cos(x) => self.trig(x, false),
        };
        self.memo.insert(e, v);
        v
    }

    fn sum(&mut self, ts: &[ExprId]) -> Val {
        let mut constant = 0.0;
        let mut terms: Vec<(f64, usize)> = Vec::new();
        for &t in ts {
            match self.lower(t) {
                Val::Num(x) => constant += x,
                Val::Slot(s, i) => match terms.iter_mut().find(|(_, j)| *j == i) {
                    Some(term) => term.0 += s,
                    None => terms.push((s, i)),
                },
            }
        }
        terms.retain(|(s, _)| *s != 0.0);
        match terms.as_slice() {
            [] => Val::Num(constant),
            &[(s, i)] if constant == 0.0 => Val::Slot(s, i),
            _ => {
                let out = self.fresh();
                self.ops.push(Op::Lin {
                    out,
                    terms,
                    constant,
                });
                Val::Slot(1.0, out)
            }
        }
    }

    fn product(&mut self, fs: &[ExprId]) -> Val {
        let mut scale = 1.0;
        let (mut num, mut den) = (Vec::new(), Vec::new());
        for &f in fs {
            if let Node::Pow(b, k) = *self.pool.node(f)
                && k < 0
            {
                match self.lower(b) {
                    Val::Num(x) => scale *= x.powi(k),
                    Val::Slot(s, i) => {
                        scale *= s.powi(k);
                        den.push(self.power(i, k.unsigned_abs()));
                    }
                }
                continue;
            }
            match self.lower(f) {
                Val::Num(x) => scale *= x,
                Val::Slot(s, i) => {
                    scale *= s;
                    num.push(i);
                }
            }
        }
        if scale == 0.0 {
            return Val::Num(0.0);
        }
        let num = self.chain(&num);
        let den = self.chain(&den);
        let slot = match (num, den) {
            (None, None) => return Val::Num(scale),
            (Some(n), None) => n,
            (None, Some(d)) => self.recip(d),
            (Some(n), Some(d)) => {
                let out = self.fresh();
                self.ops.push(Op::Div {
                    out,
                    num: n,
                    den: d,
                });
                out
            }
        };
        Val::Slot(scale, slot)
    }

    /// The product of `slots`, left to right, each binary product once.
    fn chain(&mut self, slots: &[usize]) -> Option<usize> {
        let (&first, rest) = slots.split_first()?;
        Some(rest.iter().fold(first, |acc, &b| self.mul(acc, b)))
    }

    fn mul(&mut self, a: usize, b: usize) -> usize {
        if a == b {
            return self.power(a, 2);
        }
        let key = (a.min(b), a.max(b));
        if let Some(&s) = self.products.get(&key) {
            return s;
        }
        let out = self.fresh();
        self.ops.push(Op::Mul { out, a, b });
        self.products.insert(key, out);
        out
    }

    /// `a^n`, n ≥ 1, by squaring.
    fn power(&mut self, a: usize, n: u32) -> usize {
        if n == 1 {
            return a;
        }
        if let Some(&s) = self.powers.get(&(a, n)) {
            return s;
        }
        let out = if n.is_multiple_of(2) {
            let half = self.power(a, n / 2);
            let out = self.fresh();
            self.ops.push(Op::Square { out, a: half });
            out
        } else {
            let below = self.power(a, n - 1);
            let out = self.fresh();
            self.ops.push(Op::Mul {
                out,
                a: below,
                b: a,
            });
            out
        };
        self.powers.insert((a, n), out);
        out
    }

    fn recip(&mut self, den: usize) -> usize {
        let out = self.fresh();
        self.ops.push(Op::Recip { out, den });
        out
    }

    fn trig(&mut self, x: ExprId, sin: bool) -> Val {
        let (s, i) = match self.lower(x) {
            Val::Num(v) => return Val::Num(if sin { v.sin() } else { v.cos() }),
            Val::Slot(s, i) => (s, i),
        };
        let arg = if s == 1.0 {
            i
        } else {
            let out = self.fresh();
            self.ops.push(Op::Lin {
                out,
                terms: vec![(s, i)],
                constant: 0.0,
            });
            out
        };
        let (sn, cn) = match self.angles.get(&arg) {
            Some(&p) => p,
            None => {
                let (sn, cn) = (self.fresh(), self.fresh());
                self.ops.push(Op::SinCos {
                    sin: sn,
                    cos: cn,
                    arg,
                });
                self.angles.insert(arg, (sn, cn));
                (sn, cn)
            }
        };
        Val::Slot(1.0, if sin { sn } else { cn })
    }
}

fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

fn scaled(s: f64, slot: TokenStream) -> TokenStream {
    if s == 1.0 {
        slot
    } else if s == -1.0 {
        quote! { -#slot }
    } else {
        // slot · s (a lane type times a number), the product one case computes as s · slot.
        let v = super::expr::float_literal(s);
        quote! { #slot * #v }
    }
}

fn emit_op(op: &Op) -> TokenStream {
    match op {
        Op::Lin {
            out,
            terms,
            constant,
        } => {
            let mut parts: Vec<TokenStream> = terms
                .iter()
                .map(|&(s, i)| {
                    let i = lit(i);
                    scaled(s, quote! { c[#i][k] })
                })
                .collect();
            if *constant != 0.0 {
                let v = super::expr::float_literal(*constant);
                parts.push(quote! { at_order_0(k, #v) });
            }
            let out = lit(*out);
            quote! { c[#out][k] = #(#parts)+*; }
        }
        Op::Mul { out, a, b } => {
            let (out, a, b) = (lit(*out), lit(*a), lit(*b));
            quote! { c[#out][k] = cauchy(&c[#a], &c[#b], k); }
        }
        Op::Square { out, a } => {
            let (out, a) = (lit(*out), lit(*a));
            quote! { c[#out][k] = square(&c[#a], k); }
        }
        Op::Div { out, num, den } => {
            let (o, n, d) = (lit(*out), lit(*num), lit(*den));
            quote! { c[#o][k] = quotient(&c[#n], &c[#d], &c[#o], k); }
        }
        Op::Recip { out, den } => {
            let (o, d) = (lit(*out), lit(*den));
            quote! { c[#o][k] = reciprocal(&c[#d], &c[#o], k); }
        }
        Op::SinCos { sin, cos, arg } => {
            let (s, co, a) = (lit(*sin), lit(*cos), lit(*arg));
            quote! { sin_cos(c, #a, #s, #co, k); }
        }
    }
}

/// The helpers of `crate::series` that `programs` call.
fn helpers(programs: &[&Program]) -> Vec<TokenStream> {
    let uses = |f: fn(&Op) -> bool| programs.iter().any(|p| p.ops.iter().any(f));
    let needs_constant = uses(|op| matches!(op, Op::Lin { constant, .. } if *constant != 0.0))
        || programs.iter().any(|p| matches!(p.root, Val::Num(_)));
    let mut helpers = vec![
        quote! { Lane },
        quote! { Lanes },
        quote! { MAX_ORDER },
        quote! { Series },
        quote! { SeriesModel },
    ];
    for (used, name) in [
        (needs_constant, quote! { at_order_0 }),
        (uses(|op| matches!(op, Op::Mul { .. })), quote! { cauchy }),
        (uses(|op| matches!(op, Op::Div { .. })), quote! { quotient }),
        (
            uses(|op| matches!(op, Op::Recip { .. })),
            quote! { reciprocal },
        ),
        (
            uses(|op| matches!(op, Op::SinCos { .. })),
            quote! { sin_cos },
        ),
        (
            uses(|op| matches!(op, Op::Square { .. })),
            quote! { square },
        ),
    ] {
        if used {
            helpers.push(name);
        }
    }
    helpers
}

/// One program as `pub fn NAME<L: Lane>(c, k) -> L` over `SLOTS` slots: for one case
/// (`f64`) or a batch in lockstep (`Lanes`).
fn program_function(program: &Program, name: &str, slots: &str, doc: &str) -> TokenStream {
    let stmts = program.ops.iter().map(emit_op);
    let result = match program.root {
        Val::Num(x) => {
            let v = super::expr::float_literal(x);
            quote! { at_order_0(k, #v) }
        }
        Val::Slot(s, i) => {
            let i = lit(i);
            scaled(s, quote! { c[#i][k] })
        }
    };
    let (name, slots) = (super::expr::ident(name), super::expr::ident(slots));
    quote! {
        #[doc = #doc]
        pub fn #name<L: Lane>(c: &mut [Series<L>], k: usize) -> L {
            assert!(k <= MAX_ORDER, "order {k} above MAX_ORDER");
            let c: &mut [Series<L>; #slots] = (&mut c[..#slots]).try_into().expect("enough slots");
            #(#stmts)*
            #result
        }
    }
}

/// The file `taylor.rs` of a one-coordinate structure: the full model's series,
/// specialised, for any platform motion and for pitch alone (roll and yaw identically
/// zero, the paper's case: the zeros folded, what they multiply dropped).
pub fn taylor_file(d: &Derivation) -> TokenStream {
    let general = lower_full(d, &[]);
    let pitch = lower_full(d, &PITCH_ONLY_ZEROS);
    let helpers = helpers(&[&general, &pitch]);
    let module_doc = format!(
        " The full model's ε̈ as Taylor series, specialised: order k of every temporary from \
         the orders below (codegen/src/emit/series.rs says how). Any motion: {} operations, \
         {}; pitch only: {} operations, {}.",
        general.ops.len(),
        general.cost(),
        pitch.ops.len(),
        pitch.cost()
    );
    let doc = " Order k of every temporary of the full model, and so the k-th Taylor \
               coefficient of ε̈; the input slots (`series::INPUTS`) must hold orders \
               0…k, the other slots orders 0…k−1.";
    let pitch_doc = " As [`eps_ddot_order`] with roll and yaw (angles, rates, \
                     accelerations) identically zero; their slots are not read.";
    let f_general = program_function(&general, "eps_ddot_order", "SLOTS", doc);
    let f_pitch = program_function(&pitch, "eps_ddot_order_pitch", "PITCH_SLOTS", pitch_doc);
    let (slots, pitch_slots) = (lit(general.slots), lit(pitch.slots));
    let inverse_mass = super::expr::float_literal(inverse_mass(d));
    quote! {
        #![doc = #module_doc]
        use crate::series::{#(#helpers),*};

        /// Coefficient slots of [`eps_ddot_order`], the twelve inputs first.
        pub const SLOTS: usize = #slots;

        /// Coefficient slots of [`eps_ddot_order_pitch`], the twelve inputs first.
        pub const PITCH_SLOTS: usize = #pitch_slots;

        #f_general

        #f_pitch

        /// The series of the full model for the Taylor integrator.
        pub const SERIES: SeriesModel = SeriesModel {
            slots: SLOTS,
            eps_ddot_order: eps_ddot_order::<f64>,
            eps_ddot_order_lanes: eps_ddot_order::<Lanes>,
            pitch_slots: PITCH_SLOTS,
            eps_ddot_order_pitch: eps_ddot_order_pitch::<f64>,
            eps_ddot_order_pitch_lanes: eps_ddot_order_pitch::<Lanes>,
            inverse_mass: #inverse_mass,
        };
    }
}

/// `1/M`, the inverse of the generalized mass about the gimbal axis: a number, since M
/// of a one-coordinate structure is a positive constant (`models::check_mass`). A PTO
/// torque τ other than the damper's enters ε̈ as `τ/M` (gyro-engine's `pto::series`).
fn inverse_mass(d: &Derivation) -> f64 {
    1.0 / d.system.pool.eval(d.equation.mass, &d.system.values())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_share_their_squares() {
        let mut p = Pool::new();
        let x = p.symbol("x");
        let x4 = p.pow(x, 4);
        let x3 = p.pow(x, -3);
        let e = p.add(&[x4, x3]);
        let mut l = Lowering {
            pool: &p,
            inputs: [(x, 0)].into_iter().collect(),
            zero: Vec::new(),
            fold: true,
            memo: FxHashMap::default(),
            products: FxHashMap::default(),
            powers: FxHashMap::default(),
            angles: FxHashMap::default(),
            ops: Vec::new(),
            next: 1,
        };
        l.lower(e);
        // x², x⁴ = (x²)², x³ = x²·x, 1/x³, the sum.
        assert_eq!(l.ops.len(), 5, "{:?}", l.ops);
        assert!(matches!(l.ops[0], Op::Square { out: 1, a: 0 }));
    }
}
