//! The straight-line code of an unrolled LDLᵀ factorisation and its solves, as a small
//! program over named values: the emitter renders it, the models count its operations,
//! so the reported cost is the emitted one.
//!
//! Values known to be exactly zero (a zero entry of M, or of a right-hand side) are
//! dropped where they appear, and whatever they would have produced is zero too: the
//! fill-in of the factors follows from M's zero pattern.

use crate::expr::OpCount;

/// A value of the program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Value {
    /// Exactly zero: never computed, never read.
    Zero,
    /// The i-th output of the expression schedule the program follows (`o{i}`).
    Root(usize),
    /// A value the program computes.
    Var(String),
}

/// `±Π factors / divisor` (the empty product is 1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Term {
    pub negative: bool,
    pub factors: Vec<Value>,
    pub divisor: Option<Value>,
}

/// `name = (Σ terms) / divisor`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Assign {
    pub name: String,
    pub terms: Vec<Term>,
    pub divisor: Option<Value>,
}

/// A straight-line program.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Program {
    pub statements: Vec<Assign>,
}

impl Program {
    /// Appends `name = (Σ terms) / divisor` and returns the value, dropping the terms
    /// with a zero factor; nothing left is [`Value::Zero`] (unless `keep`, for values
    /// that are divided by and must exist).
    fn assign(
        &mut self,
        name: String,
        terms: Vec<Term>,
        divisor: Option<Value>,
        keep: bool,
    ) -> Value {
        let terms: Vec<Term> = terms
            .into_iter()
            .filter(|t| !t.factors.contains(&Value::Zero))
            .collect();
        if terms.is_empty() && !keep {
            return Value::Zero;
        }
        self.statements.push(Assign {
            name: name.clone(),
            terms,
            divisor,
        });
        Value::Var(name)
    }

    /// Drops the statements whose values `outputs` do not need (directly or through
    /// other statements), and returns the roots that are still read.
    pub fn retain_live(&mut self, outputs: &[Value]) -> Vec<usize> {
        let mut live: Vec<&Value> = outputs.iter().collect();
        let mut keep = vec![false; self.statements.len()];
        for (k, s) in self.statements.iter().enumerate().rev() {
            if !live.iter().any(|v| **v == Value::Var(s.name.clone())) {
                continue;
            }
            keep[k] = true;
            for t in &s.terms {
                live.extend(t.factors.iter().chain(&t.divisor));
            }
            live.extend(&s.divisor);
        }
        let mut roots: Vec<usize> = live
            .iter()
            .filter_map(|v| match v {
                Value::Root(i) => Some(*i),
                _ => None,
            })
            .collect();
        roots.sort_unstable();
        roots.dedup();
        let mut k = 0;
        self.statements.retain(|_| {
            k += 1;
            keep[k - 1]
        });
        roots
    }

    /// The operations of the program: a sum of k terms costs k − 1 additions, a product
    /// of k factors k − 1 multiplications, a divisor one division.
    pub fn ops(&self) -> OpCount {
        let mut ops = OpCount::default();
        for s in &self.statements {
            ops.adds += s.terms.len().saturating_sub(1);
            for t in &s.terms {
                ops.muls += t.factors.len().saturating_sub(1);
                ops.divs += usize::from(t.divisor.is_some());
            }
            ops.divs += usize::from(s.divisor.is_some());
        }
        ops
    }
}

fn term(negative: bool, factors: Vec<Value>) -> Term {
    Term {
        negative,
        factors,
        divisor: None,
    }
}

/// The factors L (unit lower triangular) and D of a symmetric positive definite M.
#[derive(Clone, Debug)]
pub struct Factors {
    n: usize,
    /// `l[j][i]`, i < j.
    l: Vec<Vec<Value>>,
    d: Vec<Value>,
    /// `1/d_i`, when computed for several solves.
    reciprocal: Option<Vec<Value>>,
}

/// Factors M, given the values of its upper triangle `m(i, j)`, i ≤ j.
pub fn factor(p: &mut Program, n: usize, m: &dyn Fn(usize, usize) -> Value) -> Factors {
    let mut l = vec![vec![Value::Zero; n]; n];
    let mut d: Vec<Value> = Vec::with_capacity(n);
    for i in 0..n {
        // d_i = m_ii − Σ_{k<i} l_ik² d_k
        let mut terms = vec![term(false, vec![m(i, i)])];
        for k in 0..i {
            terms.push(term(
                true,
                vec![l[i][k].clone(), l[i][k].clone(), d[k].clone()],
            ));
        }
        d.push(p.assign(format!("d{i}"), terms, None, true));
        for j in i + 1..n {
            // l_ji = (m_ij − Σ_{k<i} l_jk l_ik d_k) / d_i
            let mut terms = vec![term(false, vec![m(i, j)])];
            for k in 0..i {
                terms.push(term(
                    true,
                    vec![l[j][k].clone(), l[i][k].clone(), d[k].clone()],
                ));
            }
            l[j][i] = p.assign(format!("l{j}_{i}"), terms, Some(d[i].clone()), false);
        }
    }
    Factors {
        n,
        l,
        d,
        reciprocal: None,
    }
}

impl Factors {
    /// Computes `1/d_i` once, so that the solves after it multiply instead of divide.
    pub fn with_reciprocals(mut self, p: &mut Program) -> Factors {
        let r = (0..self.n)
            .map(|i| {
                let one = term(false, Vec::new());
                p.assign(format!("r{i}"), vec![one], Some(self.d[i].clone()), true)
            })
            .collect();
        self.reciprocal = Some(r);
        self
    }

    /// Solves `M x = f`, naming the intermediate values `{prefix}z{i}` and the solution
    /// `{prefix}x{i}`.
    pub fn solve(&self, p: &mut Program, f: &[Value], prefix: &str) -> Vec<Value> {
        let n = self.n;
        let mut z: Vec<Value> = Vec::with_capacity(n);
        for (i, fi) in f.iter().enumerate() {
            // z_i = f_i − Σ_{k<i} l_ik z_k
            let mut terms = vec![term(false, vec![fi.clone()])];
            for (k, zk) in z.iter().enumerate() {
                terms.push(term(true, vec![self.l[i][k].clone(), zk.clone()]));
            }
            z.push(p.assign(format!("{prefix}z{i}"), terms, None, false));
        }
        let mut x = vec![Value::Zero; n];
        for i in (0..n).rev() {
            // x_i = z_i / d_i − Σ_{k>i} l_ki x_k
            let first = match &self.reciprocal {
                Some(r) => term(false, vec![z[i].clone(), r[i].clone()]),
                None => Term {
                    divisor: Some(self.d[i].clone()),
                    ..term(false, vec![z[i].clone()])
                },
            };
            let mut terms = vec![first];
            for (k, xk) in x.iter().enumerate().skip(i + 1) {
                terms.push(term(true, vec![self.l[k][i].clone(), xk.clone()]));
            }
            x[i] = p.assign(format!("{prefix}x{i}"), terms, None, false);
        }
        x
    }
}

/// A right-hand side `f_i − Σ_j c_ij x_j` for a contraction of coefficients with a
/// solution: statements named `{prefix}f{i}`.
pub fn contraction(
    p: &mut Program,
    f: &[Value],
    c: &dyn Fn(usize, usize) -> Value,
    x: &[Value],
    prefix: &str,
) -> Vec<Value> {
    f.iter()
        .enumerate()
        .map(|(i, fi)| {
            let mut terms = vec![term(false, vec![fi.clone()])];
            for (j, xj) in x.iter().enumerate() {
                terms.push(term(true, vec![c(i, j), xj.clone()]));
            }
            p.assign(format!("{prefix}f{i}"), terms, None, false)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Evaluates a program with the roots given.
    fn run(p: &Program, roots: &[f64], v: &Value) -> f64 {
        let mut vars = std::collections::HashMap::new();
        let get = |vars: &std::collections::HashMap<String, f64>, v: &Value| match v {
            Value::Zero => 0.0,
            Value::Root(i) => roots[*i],
            Value::Var(s) => vars[s],
        };
        for s in &p.statements {
            let mut sum = 0.0;
            for t in &s.terms {
                let mut prod: f64 = t.factors.iter().map(|f| get(&vars, f)).product();
                if let Some(d) = &t.divisor {
                    prod /= get(&vars, d);
                }
                sum += if t.negative { -prod } else { prod };
            }
            if let Some(d) = &s.divisor {
                sum /= get(&vars, d);
            }
            vars.insert(s.name.clone(), sum);
        }
        get(&vars, v)
    }

    #[test]
    fn the_program_solves_and_skips_zeros() {
        // M = [[4, 0, 1], [0, 3, 0], [1, 0, 2]] (upper roots 0..6), f = roots 6..9.
        let m = [4.0, 0.0, 1.0, 3.0, 0.0, 2.0];
        let f = [1.0, -2.0, 0.5];
        let mut roots = m.to_vec();
        roots.extend(f);
        let zero = |k: usize| m[k] == 0.0;
        let value = |k: usize| if zero(k) { Value::Zero } else { Value::Root(k) };
        let mut p = Program::default();
        let up = |i: usize, j: usize| {
            let (i, j) = (i.min(j), i.max(j));
            value(i * 3 - i * (i + 1) / 2 + j)
        };
        let fac = factor(&mut p, 3, &up).with_reciprocals(&mut p);
        let rhs: Vec<Value> = (6..9).map(Value::Root).collect();
        let x = fac.solve(&mut p, &rhs, "");
        let xs: Vec<f64> = x.iter().map(|v| run(&p, &roots, v)).collect();
        let mx = [4.0 * xs[0] + xs[2], 3.0 * xs[1], xs[0] + 2.0 * xs[2]];
        for i in 0..3 {
            assert!((mx[i] - f[i]).abs() < 1e-14, "{mx:?}");
        }
        // l1_0 and l2_1 are structurally zero: never assigned.
        assert!(
            !p.statements
                .iter()
                .any(|s| s.name == "l1_0" || s.name == "l2_1")
        );
    }
}
