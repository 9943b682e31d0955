//! The flow of a forced system over one period with its monodromy matrix: the state, the
//! variational equations `Φ' = J Φ, Φ(t0) = I`, and an integral along the way (the
//! absorbed energy), integrated together by DOP853 under error control.

use crate::integrate::{Dop853, IntegrateError, NoObserver, Options, Solver};

/// A forced system `y' = f(t, y)` of N states with its Jacobian `J = ∂f/∂y`.
pub trait Variational<const N: usize>: Sync {
    /// f(t, y).
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N];

    /// J(t, y), row-major: `J[i][j] = ∂f_i/∂y_j`.
    fn jacobian(&self, t: f64, y: &[f64; N]) -> [[f64; N]; N];

    /// A quantity integrated along the orbit (the absorbed power `c_PTO ε̇²` for the gyro;
    /// 0 by default).
    fn integrand(&self, _t: f64, _y: &[f64; N]) -> f64 {
        0.0
    }
}

/// Where the flow took a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flow<const N: usize> {
    /// φ(t0 + duration; t0, y0).
    pub y: [f64; N],
    /// ∂φ/∂y0, row-major.
    pub monodromy: [[f64; N]; N],
    /// ∫ integrand dt over the span.
    pub integral: f64,
}

/// Integrates `v` from `(t0, y0)` over `duration` with its variational equations, at the
/// tolerances of `opts`. `S` is the augmented state's size, `N + N² + 1`.
///
/// # Errors
/// The integrator's (a step budget, a non-finite state).
pub fn flow<V, const N: usize, const S: usize>(
    v: &V,
    t0: f64,
    y0: &[f64; N],
    duration: f64,
    opts: &Options,
) -> Result<Flow<N>, IntegrateError>
where
    V: Variational<N> + ?Sized,
{
    const {
        assert!(
            S == N + N * N + 1,
            "the augmented state is [y, Φ row-major, ∫]"
        )
    };
    let mut z0 = [0.0; S];
    z0[..N].copy_from_slice(y0);
    for i in 0..N {
        z0[N + i * N + i] = 1.0;
    }
    let mut rhs = |t: f64, z: &[f64; S]| augmented::<V, N, S>(v, t, z);
    let end = Dop853::new(*opts).integrate(&mut rhs, t0, z0, t0 + duration, &mut NoObserver)?;
    let z = end.y;
    Ok(Flow {
        y: std::array::from_fn(|i| z[i]),
        monodromy: std::array::from_fn(|i| std::array::from_fn(|j| z[N + i * N + j])),
        integral: z[S - 1],
    })
}

/// `[f, J Φ, integrand]` at `(t, [y, Φ, ∫])`.
#[inline]
fn augmented<V, const N: usize, const S: usize>(v: &V, t: f64, z: &[f64; S]) -> [f64; S]
where
    V: Variational<N> + ?Sized,
{
    let y: [f64; N] = std::array::from_fn(|i| z[i]);
    let f = v.rhs(t, &y);
    let j = v.jacobian(t, &y);
    let mut out = [0.0; S];
    out[..N].copy_from_slice(&f);
    for i in 0..N {
        for k in 0..N {
            let mut s = 0.0;
            for (m, jm) in j[i].iter().enumerate() {
                s += jm * z[N + m * N + k];
            }
            out[N + i * N + k] = s;
        }
    }
    out[S - 1] = v.integrand(t, &y);
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// `x'' + 2ζω x' + ω² x = F cos(Ω t)`, `[x, x']`.
    pub struct Oscillator {
        pub zeta: f64,
        pub omega: f64,
        pub force: f64,
        pub drive: f64,
    }

    impl Variational<2> for Oscillator {
        fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
            let (z, w) = (self.zeta, self.omega);
            [
                y[1],
                -2.0 * z * w * y[1] - w * w * y[0] + self.force * (self.drive * t).cos(),
            ]
        }
        fn jacobian(&self, _t: f64, _y: &[f64; 2]) -> [[f64; 2]; 2] {
            let (z, w) = (self.zeta, self.omega);
            [[0.0, 1.0], [-w * w, -2.0 * z * w]]
        }
        fn integrand(&self, _t: f64, y: &[f64; 2]) -> f64 {
            y[1] * y[1]
        }
    }

    /// The monodromy of a linear system is e^{A T}: for the free oscillator its
    /// determinant is e^{tr A · T} and its trace 2 e^{−ζωT} cos(ω_d T).
    #[test]
    fn the_monodromy_of_a_linear_oscillator_is_its_matrix_exponential() {
        let o = Oscillator {
            zeta: 0.1,
            omega: 2.0,
            force: 0.0,
            drive: 1.0,
        };
        let t = 1.7;
        let f = flow::<_, 2, 7>(
            &o,
            0.0,
            &[1.0, 0.0],
            t,
            &Options::with_tolerances(1e-12, 1e-12),
        )
        .unwrap();
        let m = f.monodromy;
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let wd = 2.0 * (1.0f64 - 0.01).sqrt();
        assert!((det - (-0.4 * t).exp()).abs() < 1e-10, "{det}");
        let trace = m[0][0] + m[1][1];
        assert!((trace - 2.0 * (-0.2 * t).exp() * (wd * t).cos()).abs() < 1e-10);
        // The state is the monodromy applied to the initial one (the system is linear).
        assert!((f.y[0] - m[0][0]).abs() < 1e-12 && (f.y[1] - m[1][0]).abs() < 1e-12);
    }
}
