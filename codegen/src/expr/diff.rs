//! Partial and total time derivatives, memoised per node.
//!
//! ```
//! use codegen::expr::Pool;
//! let mut p = Pool::new();
//! let eps = p.coordinate(&["eps", "eps_dot", "eps_ddot"]);
//! let s = p.sin(eps[0]);
//! // d/dt sin ε = ε̇ cos ε
//! let d = p.time_derivative(s);
//! let c = p.cos(eps[0]);
//! assert_eq!(d, p.mul(&[eps[1], c]));
//! // ∂/∂ε̇ of it is cos ε
//! let e_dot = p.as_symbol(eps[1]).unwrap();
//! assert_eq!(p.diff(d, e_dot), c);
//! ```

use super::pool::{ExprId, Node, Pool, SymbolId, TimeDependence};

/// Which derivative a rule application computes.
#[derive(Clone, Copy)]
enum Wrt {
    Symbol(SymbolId),
    Time,
}

impl Pool {
    /// The partial derivative `∂e/∂s`.
    pub fn diff(&mut self, e: ExprId, s: SymbolId) -> ExprId {
        self.derive(e, Wrt::Symbol(s))
    }

    /// The total time derivative `d e/dt`: the chain rule over every time-varying symbol
    /// (each maps to its derivative symbol), plus 1 for the explicit time.
    pub fn time_derivative(&mut self, e: ExprId) -> ExprId {
        self.derive(e, Wrt::Time)
    }

    fn cached(&self, e: ExprId, w: Wrt) -> Option<ExprId> {
        match w {
            Wrt::Symbol(s) => self.caches.diff.get(&(e, s)).copied(),
            Wrt::Time => self.caches.time_derivative.get(&e).copied(),
        }
    }

    fn derive(&mut self, e: ExprId, w: Wrt) -> ExprId {
        if let Some(d) = self.cached(e, w) {
            return d;
        }
        let d = match self.node(e).clone() {
            Node::Num(_) => self.zero(),
            Node::Sym(s) => self.derive_symbol(s, w),
            Node::Add(ts) => {
                let ds: Vec<ExprId> = ts.iter().map(|&t| self.derive(t, w)).collect();
                self.add(&ds)
            }
            Node::Mul(fs) => {
                let mut terms = Vec::with_capacity(fs.len());
                for i in 0..fs.len() {
                    let di = self.derive(fs[i], w);
                    if self.is_zero(di) {
                        continue;
                    }
                    let mut prod: Vec<ExprId> = Vec::with_capacity(fs.len());
                    prod.extend(
                        fs.iter()
                            .enumerate()
                            .filter(|&(j, _)| j != i)
                            .map(|(_, &f)| f),
                    );
                    prod.push(di);
                    terms.push(self.mul(&prod));
                }
                self.add(&terms)
            }
            Node::Pow(b, k) => {
                let db = self.derive(b, w);
                let kk = self.int(k as i64);
                let bk = self.pow(b, k - 1);
                self.mul(&[kk, bk, db])
            }
            Node::Sin(x) => {
                let dx = self.derive(x, w);
                let c = self.cos(x);
                self.mul(&[c, dx])
            }
            Node::Cos(x) => {
                let dx = self.derive(x, w);
                let s = self.sin(x);
                let m1 = self.int(-1);
                self.mul(&[m1, s, dx])
            }
        };
        match w {
            Wrt::Symbol(s) => self.caches.diff.insert((e, s), d),
            Wrt::Time => self.caches.time_derivative.insert(e, d),
        };
        d
    }

    fn derive_symbol(&mut self, s: SymbolId, w: Wrt) -> ExprId {
        match w {
            Wrt::Symbol(v) => {
                if v == s {
                    self.one()
                } else {
                    self.zero()
                }
            }
            Wrt::Time => match self.time_dependence(s) {
                TimeDependence::Constant => self.zero(),
                TimeDependence::Time => self.one(),
                TimeDependence::Varying => {
                    let d = self.derivative_symbol(s);
                    self.sym(d)
                }
            },
        }
    }
}
