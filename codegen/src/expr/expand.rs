//! Expansion (products distributed over sums) and the trigonometric normal form.
//!
//! [`Pool::normalize`] is the form used to *decide* things: fully expanded, with every
//! polynomial in (sin u, cos u) of one angle u reduced modulo `sin²u + cos²u = 1` by
//! rewriting `sin²u → 1 − cos²u`. Monomials then carry sin u to the power 0 or 1 only,
//! which is a unique representative of each class (a Gröbner basis of one generator),
//! so identities cancel exactly:
//!
//! ```
//! use codegen::expr::Pool;
//! let mut p = Pool::new();
//! let x = p.symbol("x");
//! let (s, c) = (p.sin(x), p.cos(x));
//! let (s2, c2) = (p.pow(s, 2), p.pow(c, 2));
//! let one = p.add(&[s2, c2]);
//! assert_eq!(p.normalize(one), p.one());
//! ```
//!
//! Distinct arguments are independent angles: `sin 2x` is not rewritten in terms of
//! `sin x`. The mechanics only ever take sin and cos of coordinate symbols.

use super::number::Number;
use super::pool::{ExprId, Node, Pool};

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Expand,
    Normalize,
}

impl Pool {
    /// Distributes every product over sums, recursively (also inside sin and cos and in
    /// denominators); the result is a sum of monomials.
    pub fn expand(&mut self, e: ExprId) -> ExprId {
        self.expand_in(e, Mode::Expand)
    }

    /// The expanded, trig-reduced normal form (see the module docs).
    pub fn normalize(&mut self, e: ExprId) -> ExprId {
        self.expand_in(e, Mode::Normalize)
    }

    /// The terms of a sum (a single term for anything else; none for zero).
    pub fn terms(&self, e: ExprId) -> Vec<ExprId> {
        match self.node(e) {
            Node::Add(ts) => ts.to_vec(),
            Node::Num(n) if n.is_zero() => Vec::new(),
            _ => vec![e],
        }
    }

    fn expand_in(&mut self, e: ExprId, mode: Mode) -> ExprId {
        let cache = match mode {
            Mode::Expand => &self.caches.expand,
            Mode::Normalize => &self.caches.normalize,
        };
        if let Some(&r) = cache.get(&e) {
            return r;
        }
        let r = match self.node(e).clone() {
            Node::Num(_) | Node::Sym(_) => e,
            Node::Add(ts) => {
                let new: Vec<ExprId> = ts.iter().map(|&t| self.expand_in(t, mode)).collect();
                self.add(&new)
            }
            Node::Mul(fs) => {
                let mut acc = self.one();
                for f in fs.iter() {
                    let ef = self.expand_in(*f, mode);
                    acc = self.multiply_out(acc, ef, mode);
                }
                acc
            }
            Node::Pow(b, k) if k > 0 => {
                let eb = self.expand_in(b, mode);
                let mut acc = self.one();
                for _ in 0..k {
                    acc = self.multiply_out(acc, eb, mode);
                }
                acc
            }
            Node::Pow(b, k) => {
                let eb = self.expand_in(b, mode);
                let r = self.pow(eb, k);
                // A monomial's reciprocal is itself a monomial (x^-1 y^-2 …).
                if mode == Mode::Normalize {
                    self.reduce_sum(r)
                } else {
                    r
                }
            }
            Node::Sin(x) => {
                let ex = self.expand_in(x, mode);
                self.sin(ex)
            }
            Node::Cos(x) => {
                let ex = self.expand_in(x, mode);
                self.cos(ex)
            }
        };
        let cache = match mode {
            Mode::Expand => &mut self.caches.expand,
            Mode::Normalize => &mut self.caches.normalize,
        };
        cache.insert(e, r);
        r
    }

    /// The expanded product of two expanded sums.
    fn multiply_out(&mut self, a: ExprId, b: ExprId, mode: Mode) -> ExprId {
        let (ta, tb) = (self.terms(a), self.terms(b));
        let mut out = Vec::with_capacity(ta.len() * tb.len());
        for &x in &ta {
            for &y in &tb {
                let m = self.mul(&[x, y]);
                out.push(m);
            }
        }
        let sum = self.add(&out);
        if mode == Mode::Normalize {
            self.reduce_sum(sum)
        } else {
            sum
        }
    }

    /// Rewrites `sin^k u` (k ≥ 2) in every monomial of an expanded sum.
    fn reduce_sum(&mut self, e: ExprId) -> ExprId {
        let terms = self.terms(e);
        let mut changed = false;
        let mut out = Vec::with_capacity(terms.len());
        for t in terms {
            match self.reduce_monomial(t) {
                Some(r) => {
                    changed = true;
                    out.push(r);
                }
                None => out.push(t),
            }
        }
        if changed { self.add(&out) } else { e }
    }

    fn reduce_monomial(&mut self, m: ExprId) -> Option<ExprId> {
        let factors: Vec<ExprId> = match self.node(m) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![m],
        };
        let mut keep = Vec::with_capacity(factors.len());
        let mut replacements = Vec::new();
        for f in factors {
            match *self.node(f) {
                Node::Pow(b, k) if k >= 2 && matches!(self.node(b), Node::Sin(_)) => {
                    let Node::Sin(u) = *self.node(b) else {
                        unreachable!()
                    };
                    if k % 2 == 1 {
                        keep.push(b);
                    }
                    // (1 − cos²u)^(k/2), expanded (cos powers only, so no new sin²).
                    let c = self.cos(u);
                    let c2 = self.pow(c, 2);
                    let one = self.one();
                    let m1 = self.num(Number::MINUS_ONE);
                    let mc2 = self.mul(&[m1, c2]);
                    let base = self.add(&[one, mc2]);
                    let mut acc = self.one();
                    for _ in 0..k / 2 {
                        acc = self.multiply_out(acc, base, Mode::Expand);
                    }
                    replacements.push(acc);
                }
                _ => keep.push(f),
            }
        }
        if replacements.is_empty() {
            return None;
        }
        let mut acc = self.mul(&keep);
        for r in replacements {
            acc = self.multiply_out(acc, r, Mode::Expand);
        }
        Some(acc)
    }

    /// Collects an expression by monomials in the chosen symbols: returns
    /// `(exponents, coefficient)` pairs, exponents in the order of `symbols`, sorted,
    /// with coefficients free of those symbols (when they occur only polynomially).
    ///
    /// ```
    /// use codegen::expr::Pool;
    /// let mut p = Pool::new();
    /// let (x, a, b) = (p.symbol("x"), p.symbol("a"), p.symbol("b"));
    /// let ax = p.mul(&[a, x]);
    /// let bx = p.mul(&[b, x]);
    /// let e = p.add(&[ax, bx, b]);
    /// let sx = p.as_symbol(x).unwrap();
    /// let parts = p.collect(e, &[sx]);
    /// assert_eq!(parts.len(), 2);
    /// assert_eq!(parts[0], (vec![0], b));
    /// assert_eq!(parts[1].0, vec![1]);
    /// assert_eq!(parts[1].1, p.add(&[a, b]));
    /// ```
    pub fn collect(&mut self, e: ExprId, symbols: &[super::SymbolId]) -> Vec<(Vec<i32>, ExprId)> {
        let expanded = self.expand(e);
        let sym_exprs: Vec<ExprId> = symbols.iter().map(|&s| self.sym(s)).collect();
        let mut groups: Vec<(Vec<i32>, Vec<ExprId>)> = Vec::new();
        for t in self.terms(expanded) {
            let factors: Vec<ExprId> = match self.node(t) {
                Node::Mul(fs) => fs.to_vec(),
                _ => vec![t],
            };
            let mut exps = vec![0i32; symbols.len()];
            let mut rest = Vec::with_capacity(factors.len());
            for f in factors {
                let (base, k) = match *self.node(f) {
                    Node::Pow(b, k) => (b, k),
                    _ => (f, 1),
                };
                match sym_exprs.iter().position(|&s| s == base) {
                    Some(i) => exps[i] += k,
                    None => rest.push(f),
                }
            }
            let coeff = self.mul(&rest);
            match groups.iter_mut().find(|g| g.0 == exps) {
                Some(g) => g.1.push(coeff),
                None => groups.push((exps, vec![coeff])),
            }
        }
        let mut out: Vec<(Vec<i32>, ExprId)> = groups
            .into_iter()
            .map(|(k, cs)| (k, self.add(&cs)))
            .collect();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }
}
