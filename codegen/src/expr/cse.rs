//! Operation counting and common-subexpression extraction for emission.
//!
//! Hash-consing already makes every repeated subexpression one node; what emission
//! needs is the order in which to compute them and which of them to bind with `let`:
//! the compound nodes used more than once. sin and cos of one angle are computed
//! together (`sin_cos`), so they count as one trigonometric call.
//!
//! ```
//! use codegen::expr::Pool;
//! let mut p = Pool::new();
//! let x = p.symbol("x");
//! let (s, c) = (p.sin(x), p.cos(x));
//! let sc = p.mul(&[s, c]);
//! let e = p.add(&[sc, s]);               // sin x cos x + sin x
//! let counts = p.op_count(&[e]);
//! assert_eq!((counts.adds, counts.muls, counts.trig), (1, 1, 1));
//! let cse = p.cse(&[e]);
//! assert_eq!(cse.bindings, vec![s]);     // sin x is used twice
//! ```

use super::eval::{children, topological};
use super::pool::{ExprId, Node, Pool, SymbolId};
use rustc_hash::{FxHashMap, FxHashSet};
use std::fmt;
use std::ops::Add;

/// Floating-point operations of the emitted code, after sharing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions (a negated term is a subtraction).
    pub adds: usize,
    /// Multiplications, integer powers done as multiplications included.
    pub muls: usize,
    pub divs: usize,
    /// Trigonometric calls; sin and cos of one argument are one `sin_cos`.
    pub trig: usize,
}

impl OpCount {
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.trig
    }
}

impl Add for OpCount {
    type Output = OpCount;
    fn add(self, o: OpCount) -> OpCount {
        OpCount {
            adds: self.adds + o.adds,
            muls: self.muls + o.muls,
            divs: self.divs + o.divs,
            trig: self.trig + o.trig,
        }
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ops ({} add, {} mul, {} div, {} trig)",
            self.total(),
            self.adds,
            self.muls,
            self.divs,
            self.trig
        )
    }
}

/// Multiplications to raise to a positive integer power by repeated squaring.
pub fn power_muls(k: u32) -> usize {
    if k <= 1 {
        0
    } else {
        (31 - k.leading_zeros() + k.count_ones() - 1) as usize
    }
}

/// The evaluation schedule of a set of roots.
#[derive(Clone, Debug)]
pub struct Cse {
    /// Every reachable node, children before parents.
    pub order: Vec<ExprId>,
    /// The compound nodes used more than once (or roots used inside others), in
    /// `order`'s order: each becomes one `let`.
    pub bindings: Vec<ExprId>,
    /// How often each reachable node is used by a parent (roots count once more).
    pub uses: FxHashMap<ExprId, u32>,
    pub roots: Vec<ExprId>,
}

impl Pool {
    /// Counts the operations of evaluating `roots` with every shared node computed once.
    pub fn op_count(&self, roots: &[ExprId]) -> OpCount {
        let mut count = OpCount::default();
        let mut angles = FxHashSet::default();
        let order = topological(self, roots);
        // Negative powers used outside products (or as roots) need a division of their own.
        let mut standalone: FxHashSet<ExprId> = roots.iter().copied().collect();
        for &p in &order {
            if !matches!(self.node(p), Node::Mul(_)) {
                standalone.extend(children(self.node(p)));
            }
        }
        for e in order {
            match self.node(e) {
                Node::Num(_) | Node::Sym(_) => {}
                Node::Add(ts) => count.adds += ts.len() - 1,
                Node::Mul(fs) => {
                    let (mut num, mut den) = (0usize, 0usize);
                    for &f in fs.iter() {
                        match *self.node(f) {
                            Node::Num(n) if n.to_f64() == -1.0 => {}
                            Node::Pow(_, k) if k < 0 => den += 1,
                            _ => num += 1,
                        }
                    }
                    count.muls += num.saturating_sub(1) + den.saturating_sub(1);
                    if den > 0 {
                        count.divs += 1;
                    }
                }
                Node::Pow(_, k) => {
                    // Inside a product a negative power is part of the denominator there.
                    count.muls += power_muls(k.unsigned_abs());
                    if *k < 0 && standalone.contains(&e) {
                        count.divs += 1;
                    }
                }
                Node::Sin(x) | Node::Cos(x) => {
                    if angles.insert(*x) {
                        count.trig += 1;
                    }
                }
            }
        }
        count
    }

    /// The nodes below `roots` that depend on none of the `varying` symbols: in a
    /// parametric model these are functions of the parameters alone, computed once per
    /// parameter set rather than once per evaluation.
    pub fn invariant_nodes(&self, roots: &[ExprId], varying: &[SymbolId]) -> FxHashSet<ExprId> {
        let mut invariant = FxHashSet::default();
        for e in topological(self, roots) {
            let inv = match self.node(e) {
                Node::Num(_) => true,
                Node::Sym(s) => !varying.contains(s),
                n => children(n).iter().all(|c| invariant.contains(c)),
            };
            if inv {
                invariant.insert(e);
            }
        }
        invariant
    }

    /// Operations per evaluation when the invariant nodes (see [`Pool::invariant_nodes`])
    /// are precomputed, and the operations of that precomputation.
    pub fn op_count_split(&self, roots: &[ExprId], varying: &[SymbolId]) -> (OpCount, OpCount) {
        let invariant = self.invariant_nodes(roots, varying);
        // The frontier: invariant nodes used by a varying parent, or roots themselves.
        let mut frontier: Vec<ExprId> = Vec::new();
        for e in topological(self, roots) {
            if invariant.contains(&e) {
                continue;
            }
            for c in children(self.node(e)) {
                if invariant.contains(&c) && !frontier.contains(&c) {
                    frontier.push(c);
                }
            }
        }
        let once = self.op_count(&frontier);
        let total = self.op_count(roots);
        let sub = |a: usize, b: usize| a.saturating_sub(b);
        let per_eval = OpCount {
            adds: sub(total.adds, once.adds),
            muls: sub(total.muls, once.muls),
            divs: sub(total.divs, once.divs),
            trig: sub(total.trig, once.trig),
        };
        (per_eval, once)
    }

    /// The schedule and `let` bindings for emitting `roots`.
    pub fn cse(&self, roots: &[ExprId]) -> Cse {
        let order = topological(self, roots);
        let mut uses: FxHashMap<ExprId, u32> = FxHashMap::default();
        for &e in &order {
            for c in children(self.node(e)) {
                *uses.entry(c).or_default() += 1;
            }
        }
        for &r in roots {
            *uses.entry(r).or_default() += 1;
        }
        let bindings = order
            .iter()
            .copied()
            .filter(|e| {
                !matches!(self.node(*e), Node::Num(_) | Node::Sym(_))
                    && uses.get(e).copied().unwrap_or(0) > 1
            })
            .collect();
        Cse {
            order,
            bindings,
            uses,
            roots: roots.to_vec(),
        }
    }
}
