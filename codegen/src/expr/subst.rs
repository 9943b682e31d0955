//! Substitution of symbols by expressions, rebuilt through the canonical constructors.
//!
//! ```
//! use codegen::expr::Pool;
//! let mut p = Pool::new();
//! let (x, y) = (p.symbol("x"), p.symbol("y"));
//! let e = p.add(&[x, y]);
//! let sx = p.as_symbol(x).unwrap();
//! let minus_y = p.neg(y);
//! let zero = p.substitute(e, &[(sx, minus_y)]);
//! assert!(p.is_zero(zero));
//! ```

use super::pool::{ExprId, Node, Pool, SymbolId};
use rustc_hash::FxHashMap;

impl Pool {
    /// Replaces each symbol of `map` by its expression, everywhere in `e`.
    pub fn substitute(&mut self, e: ExprId, map: &[(SymbolId, ExprId)]) -> ExprId {
        let map: FxHashMap<SymbolId, ExprId> = map.iter().copied().collect();
        let mut memo = FxHashMap::default();
        self.substitute_with(e, &map, &mut memo)
    }

    /// Substitutes into several roots sharing one memo, so shared subexpressions are
    /// rebuilt once.
    pub fn substitute_all(&mut self, roots: &[ExprId], map: &[(SymbolId, ExprId)]) -> Vec<ExprId> {
        let map: FxHashMap<SymbolId, ExprId> = map.iter().copied().collect();
        let mut memo = FxHashMap::default();
        roots
            .iter()
            .map(|&r| self.substitute_with(r, &map, &mut memo))
            .collect()
    }

    fn substitute_with(
        &mut self,
        e: ExprId,
        map: &FxHashMap<SymbolId, ExprId>,
        memo: &mut FxHashMap<ExprId, ExprId>,
    ) -> ExprId {
        if let Some(&r) = memo.get(&e) {
            return r;
        }
        let r = match self.node(e).clone() {
            Node::Num(_) => e,
            Node::Sym(s) => map.get(&s).copied().unwrap_or(e),
            other => {
                let mapped = self.map_children(&other, |p, c| p.substitute_with(c, map, memo));
                mapped.unwrap_or(e)
            }
        };
        memo.insert(e, r);
        r
    }

    /// Rebuilds a compound node with each child mapped by `f`; `None` when nothing
    /// changed (so the caller can keep the original id).
    pub(crate) fn map_children(
        &mut self,
        node: &Node,
        mut f: impl FnMut(&mut Pool, ExprId) -> ExprId,
    ) -> Option<ExprId> {
        match node {
            Node::Num(_) | Node::Sym(_) => None,
            Node::Add(ts) => {
                let new: Vec<ExprId> = ts.iter().map(|&t| f(self, t)).collect();
                (new[..] != ts[..]).then(|| self.add(&new))
            }
            Node::Mul(fs) => {
                let new: Vec<ExprId> = fs.iter().map(|&t| f(self, t)).collect();
                (new[..] != fs[..]).then(|| self.mul(&new))
            }
            Node::Pow(b, k) => {
                let nb = f(self, *b);
                (nb != *b).then(|| self.pow(nb, *k))
            }
            Node::Sin(x) => {
                let nx = f(self, *x);
                (nx != *x).then(|| self.sin(nx))
            }
            Node::Cos(x) => {
                let nx = f(self, *x);
                (nx != *x).then(|| self.cos(nx))
            }
        }
    }
}
