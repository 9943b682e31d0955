//! The one interface every equation of motion implements.

/// Prescribed platform motion at one instant: roll δ, pitch θ, yaw ψ (rad), their
/// rates (rad/s) and accelerations (rad/s²). Index 0 is roll, 1 pitch, 2 yaw.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlatformMotion {
    /// Φ = [δ, θ, ψ], rad.
    pub angle: [f64; 3],
    /// Φ̇, rad/s.
    pub rate: [f64; 3],
    /// Φ̈, rad/s².
    pub accel: [f64; 3],
}

/// An equation of motion of the precession angle ε: `M ε̈ = F(ε, ε̇, Φ, Φ̇, Φ̈, c_PTO)`.
pub trait EquationOfMotion {
    /// A short name for reports (`full`, `linear`, `mathieu`, `handwritten`).
    fn name(&self) -> &'static str;

    /// The precession acceleration ε̈ (rad/s²) for state (ε, ε̇), platform motion and the
    /// PTO damping `c_pto` (N m s/rad). Friction c_f comes from the model's own parameters.
    fn eps_ddot(&self, eps: f64, eps_dot: f64, motion: &PlatformMotion, c_pto: f64) -> f64;

    /// The model's generated series program for the Taylor integrator
    /// (generated/<spec>/taylor.rs), if it has one (the default: none).
    fn series(&self) -> Option<crate::series::SeriesModel> {
        None
    }
}

/// A one-coordinate equation of motion given as a function `(ε, ε̇, motion, c_PTO) → ε̈`,
/// its name and its generated series program if it has one (the specialised full model:
/// for the Taylor integrator): how the registry hands out the generated models of
/// structures other than the default one.
pub struct FnModel<F>(
    pub F,
    pub &'static str,
    pub Option<crate::series::SeriesModel>,
);

impl<F: Fn(f64, f64, &PlatformMotion, f64) -> f64> EquationOfMotion for FnModel<F> {
    fn name(&self) -> &'static str {
        self.1
    }

    #[inline]
    fn eps_ddot(&self, eps: f64, eps_dot: f64, motion: &PlatformMotion, c_pto: f64) -> f64 {
        (self.0)(eps, eps_dot, motion, c_pto)
    }

    fn series(&self) -> Option<crate::series::SeriesModel> {
        self.2
    }
}

/// The Jacobian `[[0, 1], [∂ε̈/∂ε, ∂ε̈/∂ε̇]]` of a one-coordinate model, as a function.
pub type JacobianFn = Box<dyn Fn(f64, f64, &PlatformMotion, f64) -> [[f64; 2]; 2] + Send + Sync>;

/// Sees a multi-body structure's model with its sizes known at compile time: the
/// registry's [`visit_tree`](crate::generated::visit_tree) calls [`visit`](Self::visit)
/// with the model of the structure a spec has, monomorphised for its N coordinates and
/// S = 2N states.
pub trait TreeVisitor {
    /// What the visit returns.
    type Output;

    /// Called with the model; `ptos`, `waves` and `locked` are the lengths of its
    /// [`Loads`].
    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Clone + Send + Sync + 'static>(
        self,
        model: &D,
        ptos: usize,
        waves: usize,
        locked: usize,
    ) -> Self::Output;
}

/// What drives a multi-body system besides its state and the platform motion: the PTO
/// damping of each unlocked joint (coordinate order, N m s/rad), the wave moment on each
/// free platform rotation (N m), and the angle of each locked joint (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads<'a> {
    /// c_PTO per joint with a PTO.
    pub c_pto: &'a [f64],
    /// Wave moment per free platform rotation.
    pub wave: &'a [f64],
    /// Angle per locked joint.
    pub locked: &'a [f64],
}

/// Equations of motion of N generalized coordinates q (free platform rotations, then
/// joint angles): `M(q) q̈ = F(q, q̇, t)` (docs/equations.md §8), or one of its reduced
/// models (§8.6).
pub trait Dynamics<const N: usize> {
    /// A short name for reports (`full`, `linear`, `mathieu`).
    fn name(&self) -> &'static str;

    /// `specialised` (the spec's numbers baked in) or `parametric` (read at run time).
    fn flavour_name(&self) -> &'static str;

    /// The coordinates' names, in state order.
    fn coordinates(&self) -> [&'static str; N];

    /// The accelerations q̈ (rad/s²) at state (q, q̇) and platform motion, with `loads`.
    fn accelerations(
        &self,
        q: &[f64; N],
        q_dot: &[f64; N],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> [f64; N];

    /// The moment the joints put on the platform about O', platform axes (N m), at the
    /// accelerations `q_ddot` (those of [`accelerations`](Dynamics::accelerations)).
    fn reaction(
        &self,
        q: &[f64; N],
        q_dot: &[f64; N],
        q_ddot: &[f64; N],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> [f64; 3];

    /// `[T, V, h]` (J) at (q, q̇): the kinetic and potential energy and the Jacobi
    /// integral `h = Σ q̇ ∂L/∂q̇ − L`, for energy accounting (docs/hydro.md §6). `None`
    /// for a model without them: the reduced models (whose motion conserves other
    /// quantities) and the hand-written twin.
    fn energies(
        &self,
        _q: &[f64; N],
        _q_dot: &[f64; N],
        _motion: &PlatformMotion,
        _loads: &Loads<'_>,
    ) -> Option<[f64; 3]> {
        None
    }
}

/// The Jacobian of a multi-body model's accelerations with respect to its state: with
/// y = [q, q̇] and y' = [q̇, q̈(y, t)], `∂y'/∂y = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`. Separate
/// from [`Dynamics`], so that a model without one (a hand-written twin) still runs.
pub trait TreeJacobian<const N: usize> {
    /// `(∂q̈/∂q, ∂q̈/∂q̇)` at state (q, q̇), platform motion and `loads`, each indexed
    /// `[i][k] = ∂q̈_i/∂x_k` (1/s², 1/s).
    fn jacobian(
        &self,
        q: &[f64; N],
        q_dot: &[f64; N],
        motion: &PlatformMotion,
        loads: &Loads<'_>,
    ) -> ([[f64; N]; N], [[f64; N]; N]);
}

/// Like [`TreeVisitor`], for what needs the Jacobian too: the registry's
/// [`visit_tree_jacobian`](crate::generated::visit_tree_jacobian) shows it the full model.
pub trait TreeJacobianVisitor {
    /// What the visit returns.
    type Output;

    /// Called with the model; `ptos`, `waves` and `locked` are the lengths of its
    /// [`Loads`].
    fn visit<const N: usize, const S: usize, D: Dynamics<N> + TreeJacobian<N> + Sync>(
        self,
        model: &D,
        ptos: usize,
        waves: usize,
        locked: usize,
    ) -> Self::Output;
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Damped;
    impl EquationOfMotion for Damped {
        fn name(&self) -> &'static str {
            "damped"
        }
        fn eps_ddot(&self, _eps: f64, eps_dot: f64, _m: &PlatformMotion, c_pto: f64) -> f64 {
            -c_pto * eps_dot
        }
    }

    #[test]
    fn trait_objects_dispatch() {
        let m: &dyn EquationOfMotion = &Damped;
        assert_eq!(m.eps_ddot(0.0, 2.0, &PlatformMotion::default(), 3.0), -6.0);
        assert_eq!(m.name(), "damped");
    }
}
