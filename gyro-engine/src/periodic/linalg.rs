//! The dense linear algebra of shooting and Floquet analysis, over faer: small systems
//! (the state's size, plus one for the parameter) solved by LU with partial pivoting, and
//! the eigenvalues and eigenvectors of a monodromy matrix. Matrices are row-major slices.

use faer::Mat;
use faer::linalg::solvers::Solve;

/// A complex number as `[re, im]` (what the JSON outputs print).
pub type Complex = [f64; 2];

fn mat(a: &[f64], n: usize) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| a[i * n + j])
}

/// The solution x of `A x = b` for the n×n row-major `a`, or `None` when A is singular
/// to working precision (the solution is not finite).
pub fn solve(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    debug_assert_eq!(a.len(), n * n);
    let lu = mat(a, n).partial_piv_lu();
    let rhs = Mat::from_fn(n, 1, |i, _| b[i]);
    let x = lu.solve(&rhs);
    let x: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The determinant of the n×n row-major `a`.
pub fn determinant(a: &[f64], n: usize) -> f64 {
    mat(a, n).determinant()
}

/// The eigenvalues of the n×n row-major `a`, sorted by decreasing modulus (then by
/// decreasing real part, then imaginary part), with a right eigenvector of each.
///
/// # Errors
/// faer's eigensolver did not converge (not seen on matrices this small).
pub fn eigen(a: &[f64], n: usize) -> Result<Vec<(Complex, Vec<Complex>)>, String> {
    let e = faer::linalg::solvers::Eigen::new_from_real(mat(a, n).as_ref())
        .map_err(|e| format!("the eigenvalues did not converge: {e:?}"))?;
    let (s, u) = (e.S(), e.U());
    let mut pairs: Vec<(Complex, Vec<Complex>)> = (0..n)
        .map(|k| {
            let l = s[k];
            let v = (0..n).map(|i| [u[(i, k)].re, u[(i, k)].im]).collect();
            ([l.re, l.im], v)
        })
        .collect();
    pairs.sort_by(|(a, _), (b, _)| {
        let m = |z: &Complex| z[0].hypot(z[1]);
        m(b).total_cmp(&m(a))
            .then(b[0].total_cmp(&a[0]))
            .then(b[1].total_cmp(&a[1]))
    });
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_finds_eigenvalues() {
        let a = [4.0, 1.0, 2.0, 3.0];
        let x = solve(&a, &[1.0, 2.0]).unwrap();
        assert!((4.0 * x[0] + x[1] - 1.0).abs() < 1e-14);
        assert!((2.0 * x[0] + 3.0 * x[1] - 2.0).abs() < 1e-14);
        assert!(solve(&[1.0, 2.0, 2.0, 4.0], &[1.0, 1.0]).is_none());
        assert!((determinant(&a, 2) - 10.0).abs() < 1e-13);
        let e = eigen(&a, 2).unwrap();
        assert!((e[0].0[0] - 5.0).abs() < 1e-13 && (e[1].0[0] - 2.0).abs() < 1e-13);
        // A rotation by θ: e^{±iθ}.
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let e = eigen(&[c, -s, s, c], 2).unwrap();
        assert!((e[0].0[0] - c).abs() < 1e-14 && (e[0].0[1].abs() - s).abs() < 1e-14);
        assert!(e[0].0[1] > 0.0, "the positive imaginary part first");
    }
}
