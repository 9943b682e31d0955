//! Real-root isolation of a polynomial on an interval: Descartes' rule of signs with
//! bisection (the Collins–Akritas method; Rouillier & Zimmermann 2004, §2), so that each
//! root of odd multiplicity lies alone in its own piece of the interval.
//!
//! Descartes' rule bounds the number of roots of `r(x)` in (0, 1) by the sign variations
//! of the coefficients of `(1 + y)ⁿ r(1/(1 + y))`, with the same parity; a bound of 0 or 1
//! is exact. Where it is larger, the interval is halved and each half looked at again.
//! Written here rather than taken from a crate: the extremes of ε̇ on a Taylor step need
//! only this (no complex roots, no arbitrary precision), on polynomials of degree ≤ 32,
//! and the result only chooses where ε̈ is sampled — a rounding-sized error in the
//! coefficients moves or adds a sample point, never a root (every root is then found by
//! sign change and Brent's method on the polynomial itself).

/// Halvings at most: pieces of 2⁻²⁰ of the interval (a pair of roots closer than that
/// stays in one piece; they bound a wiggle of ε̇ far below anything the analyses resolve).
const MAX_DEPTH: u32 = 20;

/// The interior points of `(0, h)` that split it into pieces holding at most one root
/// each (of odd multiplicity) of `p(τ) = Σ c_k τ^k`, in increasing order, pushed onto
/// `out`. No point when `p` has no root in (0, h) by Descartes' bound.
///
/// ```
/// # use gyro_engine::analysis::isolate::isolating_points;
/// // (τ − 0.2)(τ − 0.27)(τ − 0.7) on (0, 1): three roots, split apart.
/// let c = [-0.0378, 0.383, -1.17, 1.0];
/// let mut points = Vec::new();
/// isolating_points(&c, 1.0, &mut points);
/// let pieces: Vec<f64> = [0.0].into_iter().chain(points).chain([1.0]).collect();
/// for root in [0.2, 0.27, 0.7] {
///     assert_eq!(pieces.windows(2).filter(|w| w[0] < root && root < w[1]).count(), 1);
/// }
/// for w in pieces.windows(2) {
///     assert!([0.2, 0.27, 0.7].iter().filter(|&&r| w[0] < r && r < w[1]).count() <= 1);
/// }
/// ```
pub fn isolating_points(c: &[f64], h: f64, out: &mut Vec<f64>) {
    let n = c.iter().rposition(|&v| v != 0.0).map_or(0, |d| d + 1);
    if n < 2 || h.is_nan() || h <= 0.0 {
        return;
    }
    if n > MAX_LEN {
        // Beyond any Taylor step's degree: equally spaced points instead.
        out.extend((1..MAX_LEN).map(|j| h * j as f64 / MAX_LEN as f64));
        return;
    }
    // r(x) = p(h x) on x ∈ (0, 1), in a fixed array (no allocation per step).
    let mut r = [0.0; MAX_LEN];
    let mut scale = 1.0;
    for (r, &v) in r.iter_mut().zip(&c[..n]) {
        *r = v * scale;
        scale *= h;
    }
    split(&r[..n], (0.0, h), 0, out);
}

/// Coefficients a polynomial here may have: a Taylor step's ε̈ at `series::MAX_ORDER`.
const MAX_LEN: usize = crate::series::MAX_ORDER + 1;

/// The points of `(lo, hi)`, on which `r(x)` over x ∈ (0, 1) is the polynomial.
fn split(r: &[f64], (lo, hi): (f64, f64), depth: u32, out: &mut Vec<f64>) {
    if descartes_bound(r) <= 1 || depth == MAX_DEPTH {
        return;
    }
    // r(x/2) on the left half, r((1 + x)/2) = that shifted by 1 on the right.
    let n = r.len();
    let mut left = [0.0; MAX_LEN];
    let mut scale = 1.0;
    for (l, &v) in left.iter_mut().zip(r) {
        *l = v * scale;
        scale *= 0.5;
    }
    let mut right = left;
    shift_by_one(&mut right[..n]);
    let mid = 0.5 * (lo + hi);
    split(&left[..n], (lo, mid), depth + 1, out);
    out.push(mid);
    split(&right[..n], (mid, hi), depth + 1, out);
}

/// The sign variations of `(1 + y)ⁿ r(1/(1 + y))`: the coefficients reversed, then shifted
/// by one.
fn descartes_bound(r: &[f64]) -> usize {
    let n = r.len();
    let mut t = [0.0; MAX_LEN];
    for (t, &v) in t.iter_mut().zip(r.iter().rev()) {
        *t = v;
    }
    shift_by_one(&mut t[..n]);
    let mut last = 0.0f64;
    let mut changes = 0;
    for &v in t[..n].iter().filter(|v| **v != 0.0) {
        if last != 0.0 && (v > 0.0) != (last > 0.0) {
            changes += 1;
        }
        last = v;
    }
    changes
}

/// `a(x) ← a(x + 1)`, in place (the Taylor shift by Horner's scheme, O(n²)).
fn shift_by_one(a: &mut [f64]) {
    let n = a.len();
    for i in 0..n {
        for j in (i..n - 1).rev() {
            a[j] += a[j + 1];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficients of Π (τ − r_i), lowest first.
    fn from_roots(roots: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in roots {
            let mut next = vec![0.0; c.len() + 1];
            for (k, &v) in c.iter().enumerate() {
                next[k + 1] += v;
                next[k] -= r * v;
            }
            c = next;
        }
        c
    }

    fn pieces(c: &[f64], h: f64) -> Vec<f64> {
        let mut points = Vec::new();
        isolating_points(c, h, &mut points);
        [0.0].into_iter().chain(points).chain([h]).collect()
    }

    #[test]
    fn shift_and_bound() {
        // (x + 1)² = 1 + 2x + x² from x².
        let mut a = [0.0, 0.0, 1.0];
        shift_by_one(&mut a);
        assert_eq!(a, [1.0, 2.0, 1.0]);
        // One root in (0, 1), none, two.
        assert_eq!(descartes_bound(&from_roots(&[0.5])), 1);
        assert_eq!(descartes_bound(&from_roots(&[1.5, -0.5])), 0);
        assert_eq!(descartes_bound(&from_roots(&[0.3, 0.6])), 2);
    }

    /// Every root in (0, h) alone in a piece, on random sets of close and far roots of
    /// degree ≤ 12 (as a Taylor step's ε̈), with roots outside the interval too.
    #[test]
    fn each_root_alone_in_its_piece() {
        let mut rng = crate::integrate::test_problems::Lcg(11);
        for case in 0..300 {
            let h = 0.1 + rng.next();
            let k = 1 + case % 6;
            let mut roots: Vec<f64> = (0..k).map(|_| h * (1.4 * rng.next() - 0.2)).collect();
            if case % 3 == 0 {
                // A close pair: 1e-4 of the interval apart.
                roots.push(roots[0] + 1e-4 * h);
            }
            let c = from_roots(&roots);
            let p = pieces(&c, h);
            for w in p.windows(2) {
                let inside = roots.iter().filter(|&&r| w[0] < r && r < w[1]).count();
                assert!(inside <= 1, "case {case}: {roots:?} in {p:?}");
            }
            assert!(p.windows(2).all(|w| w[0] < w[1]), "{p:?}");
        }
        // No root: no point.
        assert_eq!(pieces(&from_roots(&[2.0, -1.0]), 1.0), [0.0, 1.0]);
        assert_eq!(pieces(&[3.0], 1.0), [0.0, 1.0]);
    }
}
