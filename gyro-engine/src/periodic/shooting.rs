//! Periodic orbits by single shooting: the fixed point of the period map
//! `P(y) = φ(t0 + T; t0, y) − s`, where T is the orbit's period (K forcing periods) and s
//! the state's shift over it (2π m on a rotation angle that turns m times), found by
//! Newton's method with the monodromy matrix `∂φ/∂y`; and the orbit's Floquet multipliers,
//! the eigenvalues of that matrix.

use super::flow::{Flow, Variational, flow};
use super::linalg::{self, Complex};
use crate::integrate::{IntegrateError, Options};

/// What shooting looks for: the orbit's period, its start time and its shift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shooting<const N: usize> {
    /// The start time t0 of the period map (a strobe instant), s.
    pub t0: f64,
    /// The orbit's period T, s.
    pub period: f64,
    /// The shift s over one period: `y(t0 + T) = y(t0) + s`.
    pub shift: [f64; N],
    /// The integrator's tolerances.
    pub options: Options,
    /// Newton stops when `|P(y) − y|∞ ≤ tol` (in the state's units).
    pub tol: f64,
    /// Newton's iteration limit.
    pub max_iterations: usize,
}

impl<const N: usize> Shooting<N> {
    /// An orbit of period `period` from `t0`, no shift, tolerances 1e-11, Newton to 1e-9.
    pub fn new(t0: f64, period: f64) -> Self {
        Shooting {
            t0,
            period,
            shift: [0.0; N],
            options: Options::with_tolerances(1e-11, 1e-11),
            tol: 1e-9,
            max_iterations: 25,
        }
    }

    /// The residual `φ(t0 + T; t0, y) − y − s` and the flow behind it.
    ///
    /// # Errors
    /// The integrator's.
    pub fn residual<V, const S: usize>(
        &self,
        v: &V,
        y: &[f64; N],
    ) -> Result<([f64; N], Flow<N>), IntegrateError>
    where
        V: Variational<N> + ?Sized,
    {
        let f = flow::<V, N, S>(v, self.t0, y, self.period, &self.options)?;
        Ok((std::array::from_fn(|i| f.y[i] - y[i] - self.shift[i]), f))
    }
}

/// A periodic orbit: its state at t0, its monodromy matrix and what comes of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Orbit<const N: usize> {
    /// The state at the strobe instant t0.
    pub y0: [f64; N],
    /// The monodromy matrix, row-major.
    pub monodromy: [[f64; N]; N],
    /// The Floquet multipliers, by decreasing modulus.
    pub multipliers: Vec<Complex>,
    /// ∫ integrand dt over one period divided by the period (the mean absorbed power).
    pub mean_integrand: f64,
    /// `|P(y0) − y0|∞` at convergence.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

impl<const N: usize> Orbit<N> {
    /// Builds the orbit's record from its converged flow.
    pub fn from_flow(
        y0: [f64; N],
        f: &Flow<N>,
        period: f64,
        residual: f64,
        iterations: usize,
    ) -> Result<Self, ShootingError> {
        let flat: Vec<f64> = f.monodromy.iter().flatten().copied().collect();
        let multipliers = linalg::eigen(&flat, N)
            .map_err(ShootingError::Eigen)?
            .into_iter()
            .map(|(m, _)| m)
            .collect();
        Ok(Orbit {
            y0,
            monodromy: f.monodromy,
            multipliers,
            mean_integrand: f.integral / period,
            residual,
            iterations,
        })
    }

    /// Whether every multiplier is inside the unit circle (asymptotically stable).
    pub fn is_stable(&self) -> bool {
        self.multipliers.iter().all(|m| m[0].hypot(m[1]) < 1.0)
    }
}

/// Why shooting failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShootingError {
    /// An integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Newton did not converge.
    #[error("Newton's method did not converge in {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// Iterations taken.
        iterations: usize,
        /// The last residual.
        residual: f64,
    },
    /// The Newton system was singular (a multiplier at +1: a fold).
    #[error("the shooting system is singular (a Floquet multiplier at +1)")]
    Singular,
    /// The eigenvalues did not converge.
    #[error("{0}")]
    Eigen(String),
}

/// `|x|∞`.
pub fn max_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Newton's method on the period map from the guess `y`: `(Φ − I) Δ = −(P(y) − y)`.
///
/// # Errors
/// No convergence within the iteration limit, a singular system, the integrator's.
pub fn shoot<V, const N: usize, const S: usize>(
    v: &V,
    shooting: &Shooting<N>,
    mut y: [f64; N],
) -> Result<Orbit<N>, ShootingError>
where
    V: Variational<N> + ?Sized,
{
    let mut last = f64::INFINITY;
    for it in 0..=shooting.max_iterations {
        let (r, f) = shooting.residual::<V, S>(v, &y)?;
        let norm = max_norm(&r);
        if norm <= shooting.tol {
            return Orbit::from_flow(y, &f, shooting.period, norm, it);
        }
        last = norm;
        let mut a = vec![0.0; N * N];
        for i in 0..N {
            for j in 0..N {
                a[i * N + j] = f.monodromy[i][j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        let minus_r: Vec<f64> = r.iter().map(|x| -x).collect();
        let d = linalg::solve(&a, &minus_r).ok_or(ShootingError::Singular)?;
        for i in 0..N {
            y[i] += d[i];
        }
    }
    Err(ShootingError::NoConvergence {
        iterations: shooting.max_iterations,
        residual: last,
    })
}

#[cfg(test)]
mod tests {
    use super::super::flow::tests::Oscillator;
    use super::*;

    /// A forced linear oscillator has one periodic orbit, x = X cos(Ωt − φ), and its
    /// multipliers are e^{λT} for the eigenvalues λ = −ζω ± iω√(1−ζ²) of the free system.
    #[test]
    fn the_orbit_of_a_forced_linear_oscillator_and_its_multipliers() {
        let (zeta, omega, force, drive) = (0.05, 1.3, 0.7, 1.0);
        let o = Oscillator {
            zeta,
            omega,
            force,
            drive,
        };
        let period = std::f64::consts::TAU / drive;
        let orbit = shoot::<_, 2, 7>(&o, &Shooting::new(0.0, period), [0.0, 0.0]).unwrap();
        // The steady amplitude and phase, in closed form.
        let (re, im) = (omega * omega - drive * drive, 2.0 * zeta * omega * drive);
        let x = force / (re * re + im * im).sqrt();
        let phi = im.atan2(re);
        assert!((orbit.y0[0] - x * phi.cos()).abs() < 1e-9, "{:?}", orbit.y0);
        assert!((orbit.y0[1] - x * drive * phi.sin()).abs() < 1e-9);
        let decay = (-zeta * omega * period).exp();
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        for m in &orbit.multipliers {
            assert!((m[0].hypot(m[1]) - decay).abs() < 1e-9, "{m:?}");
            let angle = m[1].atan2(m[0]).abs();
            let expected = (wd * period).rem_euclid(std::f64::consts::TAU);
            let expected = expected.min(std::f64::consts::TAU - expected);
            assert!((angle - expected).abs() < 1e-8, "{angle} vs {expected}");
        }
        assert!(orbit.is_stable());
        // Mean of x'² over the orbit: (X Ω)²/2.
        let mean = (x * drive).powi(2) / 2.0;
        assert!((orbit.mean_integrand - mean).abs() < 1e-9 * mean);
        assert!(
            orbit.iterations <= 2,
            "linear: Newton in one step ({})",
            orbit.iterations
        );
    }
}
