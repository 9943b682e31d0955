//! The equations a run uses: a generated model in the flavour the spec allows, or the
//! hand-written twin, behind one [`Model`] implementation.
//!
//! A runtime spec may differ from the one the code was generated from. When only its
//! numbers differ, the parametric flavour runs with them; when they are the baked ones,
//! the specialised flavour runs; when its structure differs (axes, bodies, spins), no
//! generated code fits and the error names the command that regenerates it. A spec that
//! is not the one-joint case ([`Spec::single_gimbal`]: several joints, free platform
//! rotations, bodies off the gimbal) has no equations here at all, generated or
//! hand-written, and is refused saying so.

use crate::generated::{self, Params, full, jacobian, linear, mathieu};
use crate::handwritten::Handwritten;
use crate::model::{EquationOfMotion, PlatformMotion};
use model_spec::Spec;

/// Which equation of motion (the `--model` flag).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// The exact equation of motion (generated).
    Full,
    /// First order in ε, ε̇ and the platform motion (generated).
    Linear,
    /// First order in the state and in the platform motion, with their products
    /// (generated).
    Mathieu,
    /// The hand-written full model (the generated one's cross-check).
    Handwritten,
}

impl ModelKind {
    /// Every kind, in the order the CLI lists them.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Full,
        ModelKind::Linear,
        ModelKind::Mathieu,
        ModelKind::Handwritten,
    ];

    /// The name in flags and reports (`full`, `linear`, `mathieu`, `handwritten`).
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Full => "full",
            ModelKind::Linear => "linear",
            ModelKind::Mathieu => "mathieu",
            ModelKind::Handwritten => "handwritten",
        }
    }

    /// One line on what it is, for `--help`.
    pub fn about(self) -> &'static str {
        match self {
            ModelKind::Full => "The exact equation of motion (generated)",
            ModelKind::Linear => "First order in ε, ε̇ and the platform motion (generated)",
            ModelKind::Mathieu => {
                "First order in the state and in the platform motion, with their products (generated)"
            }
            ModelKind::Handwritten => {
                "The hand-written full model (the generated one's cross-check)"
            }
        }
    }

    /// The kind of a name, if it is one.
    pub fn from_name(name: &str) -> Option<ModelKind> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
            format!("expected one of {}, found `{s}`", names.join(", "))
        })
    }
}

/// Which flavour of generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flavour {
    /// The spec's numbers folded in at generation time.
    Specialised,
    /// The spec's numbers read at run time.
    Parametric,
}

/// A runtime spec whose structure the equations do not fit.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum StructureMismatch {
    /// A one-joint spec of another structure than the generated code's: regenerating
    /// fixes it.
    #[error(
        "{origin}: the spec's structure ({found}) differs from the one the equations were \
         generated for ({expected}); run `cargo xtask gen --spec {origin}` and rebuild"
    )]
    Regenerate {
        /// The spec as the user named it (its path).
        origin: String,
        /// The structure the equations were generated for.
        expected: String,
        /// The spec's structure.
        found: String,
    },
    /// Not the one-joint case, the only one with equations (generated or hand-written).
    #[error(
        "{origin}: expected a single gimbal on a prescribed platform (the equations of \
         one coordinate, which this model and the studies need; `gyro-sim simulate` runs \
         specs of several coordinates with --model full), found {found}"
    )]
    NotSingleGimbal {
        /// The spec as the user named it (its path).
        origin: String,
        /// What the spec has instead ([`model_spec::NotSingleGimbal::found`]).
        found: String,
    },
}

impl StructureMismatch {
    fn not_single_gimbal(origin: &str, e: &model_spec::NotSingleGimbal) -> StructureMismatch {
        StructureMismatch::NotSingleGimbal {
            origin: origin.to_owned(),
            found: e.found().to_owned(),
        }
    }
}

/// The equation of motion of one run.
#[derive(Clone, Debug)]
pub enum Equations {
    /// The full model with the baked numbers.
    FullSpecialised,
    /// The full model with the spec's numbers.
    FullParametric(full::Constants),
    /// The linear model with the baked numbers.
    LinearSpecialised,
    /// The linear model with the spec's numbers.
    LinearParametric(linear::Constants),
    /// The Mathieu model with the baked numbers.
    MathieuSpecialised,
    /// The Mathieu model with the spec's numbers.
    MathieuParametric(mathieu::Constants),
    /// The hand-written twin of the full model.
    Handwritten(Box<Handwritten>),
    /// A generated model of another one-coordinate structure of the registry.
    Registered(Registered),
}

/// A generated model of a one-coordinate structure other than the default one, from the
/// registry (`generated::one_dof`): called through a pointer, a few nanoseconds a call.
#[derive(Clone)]
pub struct Registered {
    model: std::sync::Arc<dyn EquationOfMotion + Send + Sync>,
    flavour: &'static str,
}

impl std::fmt::Debug for Registered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Registered({}, {})", self.model.name(), self.flavour)
    }
}

/// Whether a spec fits the generated code, and in which flavour.
pub fn flavour_for(spec: &Spec, origin: &str) -> Result<Flavour, StructureMismatch> {
    spec.single_gimbal()
        .map_err(|e| StructureMismatch::not_single_gimbal(origin, &e))?;
    let found = spec.structure_fingerprint();
    if found != generated::STRUCTURE {
        return Err(StructureMismatch::Regenerate {
            origin: origin.to_owned(),
            expected: generated::STRUCTURE.to_owned(),
            found,
        });
    }
    Ok(if Params::from_spec(spec) == Params::BAKED {
        Flavour::Specialised
    } else {
        Flavour::Parametric
    })
}

impl Equations {
    /// The equations for a spec; `origin` names the spec in errors.
    pub fn new(
        spec: &Spec,
        origin: &str,
        choice: ModelKind,
    ) -> Result<Equations, StructureMismatch> {
        let handwritten = || {
            Handwritten::new(spec)
                .map(|h| Equations::Handwritten(Box::new(h)))
                .map_err(|e| StructureMismatch::not_single_gimbal(origin, &e))
        };
        if choice == ModelKind::Handwritten {
            return handwritten();
        }
        if spec.is_single_gimbal()
            && spec.structure_fingerprint() != generated::STRUCTURE
            && let Some(Some((model, flavour))) = generated::one_dof(spec, choice)
        {
            return Ok(Equations::Registered(Registered {
                model: model.into(),
                flavour,
            }));
        }
        let flavour = flavour_for(spec, origin)?;
        let params = Params::from_spec(spec);
        match Self::generated(choice, flavour, &params) {
            Some(equations) => Ok(equations),
            None => handwritten(),
        }
    }

    /// A generated model in a chosen flavour (the specialised one ignores `params`);
    /// `None` for the hand-written model, which is built from a spec.
    pub fn generated(choice: ModelKind, flavour: Flavour, params: &Params) -> Option<Equations> {
        use Flavour::{Parametric as P, Specialised as S};
        Some(match (choice, flavour) {
            (ModelKind::Full, S) => Equations::FullSpecialised,
            (ModelKind::Full, P) => Equations::FullParametric(full::Constants::new(params)),
            (ModelKind::Linear, S) => Equations::LinearSpecialised,
            (ModelKind::Linear, P) => Equations::LinearParametric(linear::Constants::new(params)),
            (ModelKind::Mathieu, S) => Equations::MathieuSpecialised,
            (ModelKind::Mathieu, P) => {
                Equations::MathieuParametric(mathieu::Constants::new(params))
            }
            (ModelKind::Handwritten, _) => return None,
        })
    }
}

impl Equations {
    /// The name of the code it runs: `specialised`, `parametric` (generated code with the
    /// spec's numbers folded in, or read at run time) or `handwritten`.
    pub fn flavour_name(&self) -> &'static str {
        match self {
            Equations::FullSpecialised
            | Equations::LinearSpecialised
            | Equations::MathieuSpecialised => "specialised",
            Equations::FullParametric(_)
            | Equations::LinearParametric(_)
            | Equations::MathieuParametric(_) => "parametric",
            Equations::Handwritten(_) => "handwritten",
            Equations::Registered(r) => r.flavour,
        }
    }
}

impl EquationOfMotion for Equations {
    fn name(&self) -> &'static str {
        match self {
            Equations::FullSpecialised | Equations::FullParametric(_) => "full",
            Equations::LinearSpecialised | Equations::LinearParametric(_) => "linear",
            Equations::MathieuSpecialised | Equations::MathieuParametric(_) => "mathieu",
            Equations::Handwritten(_) => "handwritten",
            Equations::Registered(r) => r.model.name(),
        }
    }

    #[inline]
    fn eps_ddot(&self, eps: f64, eps_dot: f64, m: &PlatformMotion, c_pto: f64) -> f64 {
        match self {
            Equations::FullSpecialised => full::eps_ddot(eps, eps_dot, m, c_pto),
            Equations::FullParametric(k) => full::eps_ddot_parametric(k, eps, eps_dot, m, c_pto),
            Equations::LinearSpecialised => linear::eps_ddot(eps, eps_dot, m, c_pto),
            Equations::LinearParametric(k) => {
                linear::eps_ddot_parametric(k, eps, eps_dot, m, c_pto)
            }
            Equations::MathieuSpecialised => mathieu::eps_ddot(eps, eps_dot, m, c_pto),
            Equations::MathieuParametric(k) => {
                mathieu::eps_ddot_parametric(k, eps, eps_dot, m, c_pto)
            }
            Equations::Handwritten(h) => h.eps_ddot(eps, eps_dot, m, c_pto),
            Equations::Registered(r) => r.model.eps_ddot(eps, eps_dot, m, c_pto),
        }
    }

    /// The full model with the baked numbers has its generated series; the rest none
    /// yet (the parametric flavour's series is not generated).
    fn series(&self) -> Option<crate::series::SeriesModel> {
        match self {
            Equations::FullSpecialised => Some(generated::taylor::SERIES),
            Equations::Registered(r) => r.model.series(),
            _ => None,
        }
    }
}

/// The Jacobian of the full model, `[[0, 1], [∂ε̈/∂ε, ∂ε̈/∂ε̇]]`, in a spec's flavour.
#[derive(Clone)]
pub enum Jacobian {
    /// With the baked numbers.
    Specialised,
    /// With the spec's numbers.
    Parametric(Box<jacobian::Constants>),
    /// Of another one-coordinate structure of the registry.
    Registered(std::sync::Arc<crate::model::JacobianFn>),
}

impl std::fmt::Debug for Jacobian {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Jacobian::Specialised => "Jacobian::Specialised",
            Jacobian::Parametric(_) => "Jacobian::Parametric",
            Jacobian::Registered(_) => "Jacobian::Registered",
        })
    }
}

impl Jacobian {
    /// The Jacobian for a spec in the flavour it fits; `origin` names it in errors.
    pub fn new(spec: &Spec, origin: &str) -> Result<Jacobian, StructureMismatch> {
        if spec.is_single_gimbal()
            && spec.structure_fingerprint() != generated::STRUCTURE
            && let Some(j) = generated::one_dof_jacobian(spec)
        {
            return Ok(Jacobian::Registered(std::sync::Arc::new(j)));
        }
        Ok(match flavour_for(spec, origin)? {
            Flavour::Specialised => Jacobian::Specialised,
            Flavour::Parametric => {
                Jacobian::Parametric(Box::new(jacobian::Constants::new(&Params::from_spec(spec))))
            }
        })
    }

    /// `[[0, 1], [∂ε̈/∂ε, ∂ε̈/∂ε̇]]` at the state, platform motion and PTO damping.
    #[inline]
    pub fn eval(&self, eps: f64, eps_dot: f64, m: &PlatformMotion, c_pto: f64) -> [[f64; 2]; 2] {
        match self {
            Jacobian::Specialised => jacobian::jacobian(eps, eps_dot, m, c_pto),
            Jacobian::Parametric(k) => jacobian::jacobian_parametric(k, eps, eps_dot, m, c_pto),
            Jacobian::Registered(j) => j(eps, eps_dot, m, c_pto),
        }
    }
}
