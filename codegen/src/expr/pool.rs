//! The arena: hash-consed nodes, symbols, and canonical construction.
//!
//! Every constructor returns the canonical form of what it is asked to build, so two
//! expressions built in different orders intern to the same [`ExprId`]:
//!
//! ```
//! use codegen::expr::Pool;
//! let mut p = Pool::new();
//! let (x, y) = (p.symbol("x"), p.symbol("y"));
//! let xy = p.mul(&[x, y]);
//! let a = p.add(&[xy, x, xy]);          // 2xy + x
//! let two = p.int(2);
//! let yx = p.mul(&[y, x]);
//! let two_yx = p.mul(&[yx, two]);
//! let b = p.add(&[x, two_yx]);
//! assert_eq!(a, b);
//! let xx = p.mul(&[x, x]);
//! assert_eq!(xx, p.pow(x, 2));
//! ```

use super::number::{NonFinite, Number};
use rustc_hash::FxHashMap;
use std::fmt;

/// A node of the arena. Equal ids mean structurally equal expressions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(u32);

impl ExprId {
    /// Position in the arena; ids are dense and grow in creation order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A symbol of the pool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SymbolId(u32);

impl SymbolId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// How a symbol depends on time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeDependence {
    /// A constant parameter: d/dt gives 0.
    Constant,
    /// The explicit time t: d/dt gives 1.
    Time,
    /// A function of time whose derivative is another symbol (ε → ε̇ → ε̈ …),
    /// created on demand.
    Varying,
}

/// The namespace of a symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// Made by name ([`Pool::symbol`], [`Pool::coordinate`], [`Pool::time`]): one symbol
    /// per name, found again by [`Pool::symbol_named`].
    Named,
    /// The placeholder [`Pool::hoist_invariants`] puts in place of the parameter-only
    /// value of node `definition`. One per definition, and never found by name, so no
    /// named symbol can stand for it whatever its name.
    Hoisted { definition: ExprId },
}

#[derive(Clone, Debug)]
pub(crate) struct SymbolInfo {
    pub name: String,
    pub kind: SymbolKind,
    pub time: TimeDependence,
    pub derivative: Option<SymbolId>,
}

/// The node kinds. `Add` and `Mul` hold at least two sorted operands; the numeric
/// operand, if any, comes first.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    Num(Number),
    Sym(SymbolId),
    Add(Box<[ExprId]>),
    Mul(Box<[ExprId]>),
    /// Integer power, exponent ∉ {0, 1}; the base is not a number, product or power.
    Pow(ExprId, i32),
    Sin(ExprId),
    Cos(ExprId),
}

/// The expression arena with its interner and symbol table.
///
/// The pool refuses non-finite constants. A fold whose result would be NaN or infinite
/// (an f64 overflow, a division by an exact zero) is not carried out: the pool records
/// the first such [`NonFinite`] in [`Pool::refusal`] and interns the operation as it was
/// asked, unfolded. Every node therefore still holds only finite numbers and still
/// means what was asked, but after a refusal the pool's expressions are no longer
/// canonical (a product may hold two numbers, a power a numeric base), so whoever
/// builds with a pool must check [`Pool::check_finite`] before trusting or emitting a
/// result; [`crate::derive`] does after every stage.
#[derive(Default)]
pub struct Pool {
    nodes: Vec<Node>,
    interner: FxHashMap<Node, ExprId>,
    symbols: Vec<SymbolInfo>,
    symbol_names: FxHashMap<String, SymbolId>,
    hoisted: FxHashMap<ExprId, SymbolId>,
    refusal: Option<NonFinite>,
    pub(crate) caches: super::Caches,
}

impl Pool {
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of distinct nodes built so far.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: ExprId) -> &Node {
        &self.nodes[id.index()]
    }

    fn intern(&mut self, node: Node) -> ExprId {
        if let Some(&id) = self.interner.get(&node) {
            return id;
        }
        let id = ExprId(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.interner.insert(node, id);
        id
    }

    // ----- symbols -------------------------------------------------------------------

    fn new_symbol(&mut self, name: &str, time: TimeDependence) -> SymbolId {
        if let Some(&s) = self.symbol_names.get(name) {
            return s;
        }
        let s = SymbolId(self.symbols.len() as u32);
        self.symbols.push(SymbolInfo {
            name: name.to_owned(),
            kind: SymbolKind::Named,
            time,
            derivative: None,
        });
        self.symbol_names.insert(name.to_owned(), s);
        s
    }

    /// The hoisting placeholder for `definition` (see [`SymbolKind::Hoisted`]). Its
    /// name, `$k` and the definition's index, is for display only: `$` is in no Rust
    /// identifier, so emitting it by name instead of binding it would not compile.
    pub(crate) fn hoisted_symbol(&mut self, definition: ExprId) -> ExprId {
        let s = match self.hoisted.get(&definition) {
            Some(&s) => s,
            None => {
                let s = SymbolId(self.symbols.len() as u32);
                self.symbols.push(SymbolInfo {
                    name: format!("$k{}", definition.index()),
                    kind: SymbolKind::Hoisted { definition },
                    time: TimeDependence::Constant,
                    derivative: None,
                });
                self.hoisted.insert(definition, s);
                s
            }
        };
        self.sym(s)
    }

    /// Which namespace `s` lives in.
    pub fn symbol_kind(&self, s: SymbolId) -> SymbolKind {
        self.symbols[s.index()].kind
    }

    /// A constant symbol (a parameter); the same name gives the same symbol.
    pub fn symbol(&mut self, name: &str) -> ExprId {
        let s = self.new_symbol(name, TimeDependence::Constant);
        self.sym(s)
    }

    /// The explicit time t.
    pub fn time(&mut self) -> ExprId {
        let s = self.new_symbol("t", TimeDependence::Time);
        self.sym(s)
    }

    /// A function of time with its named derivative chain, e.g.
    /// `["eps", "eps_dot", "eps_ddot"]`: returns the symbols in order. Derivatives
    /// beyond the chain are created on demand with a `_dot` suffix.
    pub fn coordinate(&mut self, chain: &[&str]) -> Vec<ExprId> {
        let ids: Vec<SymbolId> = chain
            .iter()
            .map(|n| self.new_symbol(n, TimeDependence::Varying))
            .collect();
        for w in ids.windows(2) {
            self.symbols[w[0].index()].derivative = Some(w[1]);
        }
        ids.into_iter().map(|s| self.sym(s)).collect()
    }

    /// The expression of a symbol.
    pub fn sym(&mut self, s: SymbolId) -> ExprId {
        self.intern(Node::Sym(s))
    }

    /// The expression of a symbol, if it was ever built (without building it).
    pub fn symbol_expr(&self, s: SymbolId) -> Option<ExprId> {
        self.interner.get(&Node::Sym(s)).copied()
    }

    /// Looks a named symbol up by name (hoisting placeholders have no name to find).
    pub fn symbol_named(&self, name: &str) -> Option<SymbolId> {
        self.symbol_names.get(name).copied()
    }

    /// The symbol behind a symbol expression.
    pub fn as_symbol(&self, e: ExprId) -> Option<SymbolId> {
        match self.node(e) {
            Node::Sym(s) => Some(*s),
            _ => None,
        }
    }

    pub fn symbol_name(&self, s: SymbolId) -> &str {
        &self.symbols[s.index()].name
    }

    pub fn symbol_count(&self) -> usize {
        self.symbols.len()
    }

    pub(crate) fn time_dependence(&self, s: SymbolId) -> TimeDependence {
        self.symbols[s.index()].time
    }

    /// The time derivative of a varying symbol, created on demand.
    pub fn derivative_symbol(&mut self, s: SymbolId) -> SymbolId {
        if let Some(d) = self.symbols[s.index()].derivative {
            return d;
        }
        let name = format!("{}_dot", self.symbols[s.index()].name);
        let d = self.new_symbol(&name, TimeDependence::Varying);
        self.symbols[s.index()].derivative = Some(d);
        d
    }

    // ----- numbers -------------------------------------------------------------------

    pub fn num(&mut self, n: Number) -> ExprId {
        self.intern(Node::Num(n))
    }

    pub fn int(&mut self, n: i64) -> ExprId {
        self.num(Number::int(n))
    }

    /// The exact `num / den`; a zero denominator is an error.
    pub fn rational(&mut self, num: i64, den: i64) -> Result<ExprId, NonFinite> {
        Ok(self.num(Number::ratio(num, den)?))
    }

    /// An f64 literal (a spec number); exact integers become rationals. NaN and the
    /// infinities are an error.
    pub fn float(&mut self, x: f64) -> Result<ExprId, NonFinite> {
        Ok(self.num(Number::float(x)?))
    }

    /// The product of two numbers as one constant, or, when it is not finite, the
    /// unfolded product with the refusal recorded (see [`Pool`]).
    pub fn num_product(&mut self, a: Number, b: Number) -> ExprId {
        match a.checked_mul(b) {
            Ok(n) => self.num(n),
            Err(e) => {
                let (a, b) = (self.num(a), self.num(b));
                self.refused(e, Node::Mul(Box::new([a, b])))
            }
        }
    }

    /// The first non-finite constant this pool refused to fold, if any.
    pub fn refusal(&self) -> Option<&NonFinite> {
        self.refusal.as_ref()
    }

    /// `Err` with the first refusal: the pool's expressions are then not to be used.
    pub fn check_finite(&self) -> Result<(), NonFinite> {
        match self.refusal {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Records a refusal (the first one is the one reported, being the cause of any
    /// that follow from its unfolded node) and interns the unfolded node.
    pub(crate) fn refused(&mut self, error: NonFinite, unfolded: Node) -> ExprId {
        self.refusal.get_or_insert(error);
        self.intern(unfolded)
    }

    /// Records a refusal that has no node of its own.
    pub(crate) fn refuse(&mut self, error: NonFinite) {
        self.refusal.get_or_insert(error);
    }

    pub fn zero(&mut self) -> ExprId {
        self.num(Number::ZERO)
    }

    pub fn one(&mut self) -> ExprId {
        self.num(Number::ONE)
    }

    /// The number behind a numeric expression.
    pub fn as_number(&self, e: ExprId) -> Option<Number> {
        match self.node(e) {
            Node::Num(n) => Some(*n),
            _ => None,
        }
    }

    pub fn is_zero(&self, e: ExprId) -> bool {
        self.as_number(e).is_some_and(Number::is_zero)
    }

    // ----- canonical construction ----------------------------------------------------

    /// Splits a term into numeric coefficient and the rest (`3xy → (3, xy)`).
    pub(crate) fn split_coeff(&mut self, e: ExprId) -> (Number, Option<ExprId>) {
        match self.node(e) {
            Node::Num(n) => (*n, None),
            Node::Mul(fs) => {
                if let Node::Num(c) = self.node(fs[0]) {
                    let c = *c;
                    let rest: Vec<ExprId> = fs[1..].to_vec();
                    let rest = if rest.len() == 1 {
                        rest[0]
                    } else {
                        self.intern(Node::Mul(rest.into()))
                    };
                    (c, Some(rest))
                } else {
                    (Number::ONE, Some(e))
                }
            }
            _ => (Number::ONE, Some(e)),
        }
    }

    /// `c · rest` for a rest that is already canonical and free of a coefficient.
    fn scale(&mut self, c: Number, rest: ExprId) -> ExprId {
        if c.is_zero() {
            return self.zero();
        }
        if c.is_one() {
            return rest;
        }
        let coeff = self.num(c);
        let mut fs = vec![coeff];
        match self.node(rest) {
            Node::Mul(inner) => fs.extend_from_slice(inner),
            _ => fs.push(rest),
        }
        self.intern(Node::Mul(fs.into()))
    }

    /// The canonical sum: flattened, like terms collected, zeros dropped, sorted.
    pub fn add(&mut self, terms: &[ExprId]) -> ExprId {
        let mut flat: Vec<ExprId> = Vec::with_capacity(terms.len());
        for &t in terms {
            match self.node(t) {
                Node::Add(inner) => flat.extend_from_slice(inner),
                _ => flat.push(t),
            }
        }
        let mut constants = Vec::new();
        let mut parts: Vec<(ExprId, Number)> = Vec::with_capacity(flat.len());
        for t in flat.clone() {
            match self.split_coeff(t) {
                (c, None) => constants.push(c),
                (c, Some(rest)) => parts.push((rest, c)),
            }
        }
        let constant = match fold(constants, Number::ZERO, Number::checked_add) {
            Ok(c) => c,
            Err(e) => return self.refused(e, Node::Add(flat.into())),
        };
        parts.sort_by_key(|p| p.0);
        let mut out: Vec<ExprId> = Vec::with_capacity(parts.len() + 1);
        if !constant.is_zero() {
            out.push(self.num(constant));
        }
        let mut i = 0;
        while i < parts.len() {
            let rest = parts[i].0;
            let mut c = parts[i].1;
            let mut j = i + 1;
            while j < parts.len() && parts[j].0 == rest {
                c = match c.checked_add(parts[j].1) {
                    Ok(c) => c,
                    Err(e) => return self.refused(e, Node::Add(flat.into())),
                };
                j += 1;
            }
            if !c.is_zero() {
                out.push(self.scale(c, rest));
            }
            i = j;
        }
        match out.len() {
            0 => self.zero(),
            1 => out[0],
            _ => self.intern(Node::Add(out.into())),
        }
    }

    /// The canonical product: flattened, powers of equal bases merged, ones dropped,
    /// a zero factor gives zero, sorted with the coefficient first.
    pub fn mul(&mut self, factors: &[ExprId]) -> ExprId {
        let mut numbers = Vec::new();
        let mut parts: Vec<(ExprId, i32)> = Vec::with_capacity(factors.len());
        let mut flat: Vec<ExprId> = Vec::with_capacity(factors.len());
        let mut stack: Vec<ExprId> = factors.iter().rev().copied().collect();
        while let Some(f) = stack.pop() {
            match self.node(f) {
                Node::Num(n) => numbers.push(*n),
                Node::Mul(inner) => {
                    stack.extend(inner.iter().rev());
                    continue;
                }
                Node::Pow(b, k) => parts.push((*b, *k)),
                _ => parts.push((f, 1)),
            }
            flat.push(f);
        }
        let coeff = match fold(numbers, Number::ONE, Number::checked_mul) {
            Ok(c) => c,
            Err(e) => return self.refused(e, Node::Mul(flat.into())),
        };
        if coeff.is_zero() {
            return self.zero();
        }
        parts.sort_by_key(|p| p.0);
        let mut out: Vec<ExprId> = Vec::with_capacity(parts.len() + 1);
        let mut i = 0;
        while i < parts.len() {
            let base = parts[i].0;
            let mut k = parts[i].1;
            let mut j = i + 1;
            while j < parts.len() && parts[j].0 == base {
                k += parts[j].1;
                j += 1;
            }
            if k != 0 {
                out.push(self.pow_atom(base, k));
            }
            i = j;
        }
        if out.is_empty() {
            return self.num(coeff);
        }
        if coeff.is_one() && out.len() == 1 {
            return out[0];
        }
        // Factors are sorted by base; a power sorts at its base's place.
        let mut keyed: Vec<(ExprId, ExprId)> =
            out.into_iter().map(|f| (self.base_of(f), f)).collect();
        keyed.sort();
        let mut fs: Vec<ExprId> = Vec::with_capacity(keyed.len() + 1);
        if !coeff.is_one() {
            fs.push(self.num(coeff));
        }
        fs.extend(keyed.into_iter().map(|(_, f)| f));
        self.intern(Node::Mul(fs.into()))
    }

    fn base_of(&self, f: ExprId) -> ExprId {
        match self.node(f) {
            Node::Pow(b, _) => *b,
            _ => f,
        }
    }

    /// `base^k` for a base that is an atom (not a number, product or power).
    fn pow_atom(&mut self, base: ExprId, k: i32) -> ExprId {
        if k == 1 {
            base
        } else {
            self.intern(Node::Pow(base, k))
        }
    }

    /// The canonical integer power.
    pub fn pow(&mut self, base: ExprId, k: i32) -> ExprId {
        if k == 0 {
            return self.one();
        }
        if k == 1 {
            return base;
        }
        match self.node(base).clone() {
            Node::Num(n) => match n.powi(k) {
                Ok(v) => self.num(v),
                Err(e) => self.refused(e, Node::Pow(base, k)),
            },
            Node::Pow(b, j) => match j.checked_mul(k) {
                Some(jk) => self.pow(b, jk),
                None => self.intern(Node::Pow(base, k)),
            },
            Node::Mul(fs) => {
                let powered: Vec<ExprId> = fs.iter().map(|&f| self.pow(f, k)).collect();
                self.mul(&powered)
            }
            _ => self.intern(Node::Pow(base, k)),
        }
    }

    /// `−e`; a sum is negated term by term, so that negating a canonical sum gives
    /// the canonical sum of the negated terms (what `sin(−x) = −sin x` relies on).
    pub fn neg(&mut self, e: ExprId) -> ExprId {
        let m1 = self.int(-1);
        if let Node::Add(ts) = self.node(e).clone() {
            let negated: Vec<ExprId> = ts.iter().map(|&t| self.mul(&[m1, t])).collect();
            return self.add(&negated);
        }
        self.mul(&[m1, e])
    }

    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.add(&[a, nb])
    }

    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let inv = self.pow(b, -1);
        self.mul(&[a, inv])
    }

    /// Whether the canonical form reads as a negation: a negative number, a product
    /// with a negative coefficient, or a sum whose first term is one of these.
    pub fn is_negative_form(&self, e: ExprId) -> bool {
        match self.node(e) {
            Node::Num(n) => n.is_negative(),
            Node::Mul(fs) => matches!(self.node(fs[0]), Node::Num(n) if n.is_negative()),
            Node::Add(ts) => self.is_negative_form(ts[0]),
            _ => false,
        }
    }

    /// `sin x`, with `sin(−x) = −sin x` and exact values at zero.
    pub fn sin(&mut self, x: ExprId) -> ExprId {
        if let Some(n) = self.as_number(x) {
            return if n.is_zero() {
                self.zero()
            } else {
                self.num(n.sin())
            };
        }
        if self.is_negative_form(x) {
            let nx = self.neg(x);
            let s = self.intern(Node::Sin(nx));
            return self.neg(s);
        }
        self.intern(Node::Sin(x))
    }

    /// `cos x`, with `cos(−x) = cos x` and exact values at zero.
    pub fn cos(&mut self, x: ExprId) -> ExprId {
        if let Some(n) = self.as_number(x) {
            return if n.is_zero() {
                self.one()
            } else {
                self.num(n.cos())
            };
        }
        if self.is_negative_form(x) {
            let nx = self.neg(x);
            return self.intern(Node::Cos(nx));
        }
        self.intern(Node::Cos(x))
    }

    /// A display adapter.
    pub fn display(&self, e: ExprId) -> Display<'_> {
        Display { pool: self, e }
    }
}

/// Folds numeric operands in an order that does not depend on how they were given:
/// exact rationals first, then floats by value, so that f64 rounding is the same for
/// every permutation of one flat operand list.
fn fold(
    mut xs: Vec<Number>,
    unit: Number,
    op: fn(Number, Number) -> Result<Number, NonFinite>,
) -> Result<Number, NonFinite> {
    xs.sort_by(|a, b| a.is_float().cmp(&b.is_float()).then(a.total_cmp(*b)));
    xs.into_iter().try_fold(unit, op)
}

/// Prints an expression in a plain infix syntax.
pub struct Display<'a> {
    pool: &'a Pool,
    e: ExprId,
}

impl Display<'_> {
    fn write(&self, f: &mut fmt::Formatter<'_>, e: ExprId, prec: u8) -> fmt::Result {
        let p = self.pool;
        match p.node(e) {
            Node::Num(n) => {
                if prec > 0 && (n.is_negative() || n.as_ratio().is_some_and(|(_, den)| den != 1)) {
                    write!(f, "({n})")
                } else {
                    write!(f, "{n}")
                }
            }
            Node::Sym(s) => write!(f, "{}", p.symbol_name(*s)),
            Node::Add(ts) => self.write_operands(f, ts, " + ", (prec, 1)),
            Node::Mul(fs) => self.write_operands(f, fs, "*", (prec, 2)),
            Node::Pow(b, k) => {
                self.write(f, *b, 3)?;
                if *k < 0 {
                    write!(f, "^({k})")
                } else {
                    write!(f, "^{k}")
                }
            }
            Node::Sin(x) => {
                write!(f, "sin(")?;
                self.write(f, *x, 0)?;
                write!(f, ")")
            }
            Node::Cos(x) => {
                write!(f, "cos(")?;
                self.write(f, *x, 0)?;
                write!(f, ")")
            }
        }
    }

    /// The operands `xs` of a sum or product joined by `sep`, each at the operation's
    /// precedence `own`; in parentheses inside an operation that binds tighter
    /// (`outer ≥ own`).
    fn write_operands(
        &self,
        f: &mut fmt::Formatter<'_>,
        xs: &[ExprId],
        sep: &str,
        (outer, own): (u8, u8),
    ) -> fmt::Result {
        if outer >= own {
            write!(f, "(")?;
        }
        for (i, &x) in xs.iter().enumerate() {
            if i > 0 {
                write!(f, "{sep}")?;
            }
            self.write(f, x, own)?;
        }
        if outer >= own {
            write!(f, ")")?;
        }
        Ok(())
    }
}

impl fmt::Display for Display<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write(f, self.e, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn like_terms_and_powers_collect() {
        let mut p = Pool::new();
        let x = p.symbol("x");
        let two = p.int(2);
        let three = p.int(3);
        let a = p.mul(&[two, x]);
        let b = p.mul(&[three, x]);
        let s = p.add(&[a, b]);
        let five = p.int(5);
        assert_eq!(s, p.mul(&[five, x]));
        let zero = p.sub(s, s);
        assert!(p.is_zero(zero));
        let x3 = p.pow(x, 3);
        let xinv = p.pow(x, -1);
        let x2 = p.mul(&[x3, xinv]);
        assert_eq!(x2, p.pow(x, 2));
        let one = p.mul(&[x, xinv]);
        assert_eq!(one, p.one());
    }

    #[test]
    fn trig_parity() {
        let mut p = Pool::new();
        let x = p.symbol("x");
        let nx = p.neg(x);
        let s = p.sin(nx);
        let sx = p.sin(x);
        assert_eq!(s, p.neg(sx));
        assert_eq!(p.cos(nx), p.cos(x));
        let z = p.zero();
        let sz = p.sin(z);
        assert!(p.is_zero(sz));
        let cz = p.cos(z);
        assert_eq!(cz, p.one());
    }
}
