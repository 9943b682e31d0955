//! The four models of docs/equations.md §4, each an engine expression plus the runtime inputs it
//! reads, in two flavours (specialised and parametric).

pub mod ldlt;
pub mod tree;
pub mod tree_energy;
pub mod tree_jacobian;
pub mod tree_reduced;

use crate::expr::{ExprId, Hoisted, NonFinite, OpCount, SymbolId, TaylorError, Truncation};
use crate::mechanics::{
    EquationOfMotion, Flavour, Kinematics, NonFiniteSpecNumber, System, SystemError,
    UnsupportedStructure, energy, plain_lagrange, quasi_coordinates, spec_numbers,
};
use model_spec::Spec;
use std::time::{Duration, Instant};

/// Which model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// The exact `ε̈ = F/M`, all three platform rotations kept.
    Full,
    /// First-order Taylor truncation in ε, ε̇ and all platform angles, rates and
    /// accelerations.
    Linear,
    /// First order in the state and first order in the platform motion, products kept.
    Mathieu,
    /// `[∂ε̈/∂ε, ∂ε̈/∂ε̇]` of the full model.
    Jacobian,
}

impl ModelKind {
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Full,
        ModelKind::Linear,
        ModelKind::Mathieu,
        ModelKind::Jacobian,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Full => "full",
            ModelKind::Linear => "linear",
            ModelKind::Mathieu => "mathieu",
            ModelKind::Jacobian => "jacobian",
        }
    }
}

/// One model of one flavour.
#[derive(Clone, Debug)]
pub struct Model {
    pub kind: ModelKind,
    pub flavour: Flavour,
    /// ε̈ for the three models; `[∂ε̈/∂ε, ∂ε̈/∂ε̇]` for the Jacobian.
    pub outputs: Vec<ExprId>,
    /// The runtime inputs the outputs read, in the order of `Inputs::all`.
    pub inputs: Vec<ExprId>,
    /// Operations per evaluation, parameter-only subexpressions precomputed.
    pub ops: OpCount,
    /// Operations of that precomputation (zero for the specialised flavour).
    pub ops_once: OpCount,
    /// The outputs with the parameter-only work moved out, as emitted.
    pub hoisted: Hoisted,
}

/// Everything derived for one flavour.
pub struct Derivation {
    pub system: System,
    pub kinematics: Kinematics,
    /// Route 1's equation of motion.
    pub equation: EquationOfMotion,
    pub full: Model,
    pub linear: Model,
    pub mathieu: Model,
    pub jacobian: Model,
    /// T and U as expressions of the inputs (for energy checks).
    pub kinetic_energy: ExprId,
    pub potential_energy: ExprId,
    /// Wall time of route 1, and of the four models on top of it.
    pub route1_time: Duration,
    pub models_time: Duration,
}

impl Derivation {
    pub fn model(&self, kind: ModelKind) -> &Model {
        match kind {
            ModelKind::Full => &self.full,
            ModelKind::Linear => &self.linear,
            ModelKind::Mathieu => &self.mathieu,
            ModelKind::Jacobian => &self.jacobian,
        }
    }

    /// Route 2 on the same system, for cross-checks (tests only: it is slower).
    pub fn plain_lagrange(&mut self) -> EquationOfMotion {
        plain_lagrange(&mut self.system)
    }
}

/// Both flavours of every model of one spec.
pub struct Models {
    pub specialised: Derivation,
    pub parametric: Derivation,
    pub total_time: Duration,
}

impl Models {
    pub fn flavour(&self, f: Flavour) -> &Derivation {
        match f {
            Flavour::Specialised => &self.specialised,
            Flavour::Parametric => &self.parametric,
        }
    }
}

/// A spec whose equations cannot be derived.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DeriveError {
    #[error("the generalized mass M about the gimbal axis is not a positive constant ({0})")]
    BadMass(String),
    #[error("Taylor truncation of the {model} model failed: {source}")]
    Taylor {
        model: &'static str,
        source: TaylorError,
    },
    #[error(transparent)]
    SpecNumber(#[from] NonFiniteSpecNumber),
    /// A structure other than the one-joint case.
    #[error(transparent)]
    Unsupported(#[from] UnsupportedStructure),
    /// Folding the spec's numbers together left the finite range of f64.
    #[error("{}", non_finite_message(.flavour, .stage, .source, .fields))]
    NonFinite {
        flavour: Flavour,
        stage: Stage,
        source: NonFinite,
        /// The spec numbers that produce the constant, as far as they can be traced.
        fields: Vec<SpecField>,
    },
}

impl From<SystemError> for DeriveError {
    fn from(e: SystemError) -> DeriveError {
        match e {
            SystemError::NonFinite(e) => DeriveError::SpecNumber(e),
            SystemError::Unsupported(e) => DeriveError::Unsupported(e),
        }
    }
}

/// A spec number behind a derivation error.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecField {
    /// Its path in the spec (`joint[0].offset[0]`).
    pub path: String,
    pub value: f64,
    /// Its name as a parameter of the parametric flavour, if it is one.
    pub parameter: Option<String>,
}

impl std::fmt::Display for SpecField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {:?}", self.path, self.value)?;
        match &self.parameter {
            Some(p) => write!(f, " (parameter {p})"),
            None => Ok(()),
        }
    }
}

/// Where in a derivation a refusal happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Route 1, the equation of motion every model is built from.
    EquationOfMotion,
    /// The kinetic and potential energy (kept for energy checks).
    Energies,
    /// One model on top of the equation of motion.
    Model(ModelKind),
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stage::EquationOfMotion => {
                f.write_str("the equation of motion (route 1, which every model starts from)")
            }
            Stage::Energies => f.write_str("the kinetic and potential energy"),
            Stage::Model(kind) => write!(f, "the {} model", kind.name()),
        }
    }
}

fn non_finite_message(
    flavour: &Flavour,
    stage: &Stage,
    source: &NonFinite,
    fields: &[SpecField],
) -> String {
    let traced = if fields.is_empty() {
        "it could not be traced to particular spec fields".to_owned()
    } else {
        let list: Vec<String> = fields.iter().map(SpecField::to_string).collect();
        format!(
            "expected spec numbers whose products stay within f64, found {}",
            list.join(", ")
        )
    };
    format!(
        "the {} equations have a constant that is not a finite f64, in {stage}: {source}; {traced}",
        flavour.name()
    )
}

/// The pool's refusal, if any, as the error of `stage` (the one-gimbal and the tree
/// derivations').
pub(super) fn check_finite(
    pool: &crate::expr::Pool,
    flavour: Flavour,
    stage: Stage,
) -> Result<(), DeriveError> {
    pool.check_finite()
        .map_err(|source| DeriveError::NonFinite {
            flavour,
            stage,
            source,
            fields: Vec::new(),
        })
}

/// Names the spec fields behind a refused constant.
///
/// The specialised flavour folds spec numbers together and so forgets where a
/// constant came from; the parametric flavour keeps each as a named parameter. So the
/// parametric expressions of the failed stage are evaluated at the spec's values, and
/// the nodes where a non-finite value first appears (every operand finite) are the
/// overflowing products; of their parameters, those whose replacement by 1 makes the
/// node finite are the culprits. Where that finds nothing (the parametric flavour fails
/// too, or evaluates in an order that stays finite), the spec numbers equal to the
/// refused operation's operands are named instead.
fn trace_fields(spec: &Spec, flavour: Flavour, stage: Stage, source: &NonFinite) -> Vec<SpecField> {
    let mut fields = Vec::new();
    if flavour == Flavour::Specialised
        && let Ok(e) = equations(spec, Flavour::Parametric, false)
    {
        fields = trace_parametric(&e.system, &e.roots(stage));
    }
    if fields.is_empty() {
        let operands = source.operands();
        fields = spec_numbers(spec)
            .into_iter()
            .filter(|(_, v)| *v != 0.0 && operands.iter().any(|o| o.abs() == v.abs()))
            .map(|(path, value)| SpecField {
                path,
                value,
                parameter: None,
            })
            .collect();
    }
    fields
}

fn trace_parametric(sys: &System, roots: &[ExprId]) -> Vec<SpecField> {
    // Runtime inputs at 1 rather than 0, so that no product is zeroed by a state.
    let mut values = vec![1.0; sys.pool.symbol_count()];
    for q in &sys.parameters {
        values[q.symbol.index()] = q.value;
    }
    let mut culprits = vec![false; sys.parameters.len()];
    // Bounded: a handful of overflow sites names the fields as well as all of them.
    for site in sys
        .pool
        .non_finite_sources(roots, &values)
        .into_iter()
        .take(32)
    {
        let used = sys.pool.free_symbols(&[site]);
        let involved: Vec<usize> = (0..sys.parameters.len())
            .filter(|&i| {
                let q = &sys.parameters[i];
                q.value != 0.0
                    && sys
                        .pool
                        .symbol_expr(q.symbol)
                        .is_some_and(|e| used.contains(&e))
            })
            .collect();
        let responsible: Vec<usize> = involved
            .iter()
            .copied()
            .filter(|&i| {
                let mut v = values.clone();
                v[sys.parameters[i].symbol.index()] = 1.0;
                sys.pool.eval(site, &v).is_finite()
            })
            .collect();
        let named = if responsible.is_empty() {
            involved
        } else {
            responsible
        };
        for i in named {
            culprits[i] = true;
        }
    }
    sys.parameters
        .iter()
        .zip(culprits)
        .filter(|(_, c)| *c)
        .map(|(q, _)| SpecField {
            path: q.source.field_path(),
            value: q.value,
            parameter: Some(q.name.clone()),
        })
        .collect()
}

/// Derives every model in both flavours (route 1).
pub fn derive(spec: &Spec) -> Result<Models, DeriveError> {
    let start = Instant::now();
    let specialised = derive_flavour(spec, Flavour::Specialised)?;
    let parametric = derive_flavour(spec, Flavour::Parametric)?;
    Ok(Models {
        specialised,
        parametric,
        total_time: start.elapsed(),
    })
}

/// Derives every model of one flavour (route 1). A constant that is not finite is an
/// error naming the spec fields it comes from, as far as they can be traced.
pub fn derive_flavour(spec: &Spec, flavour: Flavour) -> Result<Derivation, DeriveError> {
    derive_untraced(spec, flavour).map_err(|e| match e {
        DeriveError::NonFinite {
            flavour,
            stage,
            source,
            fields: _,
        } => DeriveError::NonFinite {
            fields: trace_fields(spec, flavour, stage, &source),
            flavour,
            stage,
            source,
        },
        e => e,
    })
}

fn derive_untraced(spec: &Spec, flavour: Flavour) -> Result<Derivation, DeriveError> {
    let start = Instant::now();
    let mut e = equations(spec, flavour, true)?;
    let route1_time = e.route1_time;
    let sys = &mut e.system;
    let make = |sys: &mut System, kind, outputs: Vec<ExprId>| {
        let m = model(sys, kind, flavour, outputs);
        check_finite(&sys.pool, sys.flavour, Stage::Model(kind)).map(|()| m)
    };
    let full = make(sys, ModelKind::Full, vec![e.equation.eps_ddot])?;
    let linear = make(sys, ModelKind::Linear, vec![e.linear])?;
    let mathieu = make(sys, ModelKind::Mathieu, vec![e.mathieu])?;
    let jacobian = make(sys, ModelKind::Jacobian, e.jacobian.to_vec())?;
    let models_time = start.elapsed() - route1_time;
    Ok(Derivation {
        system: e.system,
        kinematics: e.kinematics,
        equation: e.equation,
        full,
        linear,
        mathieu,
        jacobian,
        kinetic_energy: e.kinetic_energy,
        potential_energy: e.potential_energy,
        route1_time,
        models_time,
    })
}

/// Every expression of a derivation before the models are packaged for emission.
struct Equations {
    system: System,
    kinematics: Kinematics,
    equation: EquationOfMotion,
    linear: ExprId,
    mathieu: ExprId,
    jacobian: [ExprId; 2],
    kinetic_energy: ExprId,
    potential_energy: ExprId,
    route1_time: Duration,
}

impl Equations {
    /// The outputs of one stage.
    fn roots(&self, stage: Stage) -> Vec<ExprId> {
        let eq = &self.equation;
        match stage {
            Stage::EquationOfMotion => vec![eq.residual, eq.mass, eq.force, eq.eps_ddot],
            Stage::Energies => vec![self.kinetic_energy, self.potential_energy],
            Stage::Model(ModelKind::Full) => vec![eq.eps_ddot],
            Stage::Model(ModelKind::Linear) => vec![self.linear],
            Stage::Model(ModelKind::Mathieu) => vec![self.mathieu],
            Stage::Model(ModelKind::Jacobian) => self.jacobian.to_vec(),
        }
    }
}

/// Route 1 and the expressions of every model; `mass_check` off lets the tracing of a
/// refused constant look at a spec whose mass is not finite either.
fn equations(spec: &Spec, flavour: Flavour, mass_check: bool) -> Result<Equations, DeriveError> {
    let start = Instant::now();
    let mut sys = System::new(spec, flavour)?;
    let (equation, kinematics) = quasi_coordinates(&mut sys);
    check_finite(&sys.pool, sys.flavour, Stage::EquationOfMotion)?;
    if mass_check {
        check_mass(&sys, equation.mass)?;
    }
    let route1_time = start.elapsed();

    let inputs = sys.inputs;
    let state = [inputs.eps.angle, inputs.eps.rate];
    let motion: Vec<ExprId> = inputs
        .platform
        .iter()
        .flat_map(|c| [c.angle, c.rate, c.accel])
        .collect();
    let all_small: Vec<ExprId> = state.iter().chain(motion.iter()).copied().collect();
    let linear_trunc = Truncation::new().group(&sys.pool, &all_small, 1);
    let mathieu_trunc = Truncation::new()
        .group(&sys.pool, &state, 1)
        .group(&sys.pool, &motion, 1);
    let f = equation.eps_ddot;
    let linear = sys
        .pool
        .taylor(f, &linear_trunc)
        .map_err(|source| DeriveError::Taylor {
            model: "linear",
            source,
        })?;
    check_finite(&sys.pool, sys.flavour, Stage::Model(ModelKind::Linear))?;
    let mathieu = sys
        .pool
        .taylor(f, &mathieu_trunc)
        .map_err(|source| DeriveError::Taylor {
            model: "mathieu",
            source,
        })?;
    check_finite(&sys.pool, sys.flavour, Stage::Model(ModelKind::Mathieu))?;
    let [s_eps, s_rate] = state.map(|e| sys.pool.as_symbol(e).expect("symbol"));
    let d_eps = sys.pool.diff(f, s_eps);
    let d_rate = sys.pool.diff(f, s_rate);
    check_finite(&sys.pool, sys.flavour, Stage::Model(ModelKind::Jacobian))?;

    let kinetic_energy =
        energy::kinetic_energy(&mut sys, &kinematics.angular_velocity, &kinematics.velocity);
    let potential_energy = energy::potential_energy(
        &mut sys,
        &kinematics.platform_rotation,
        &kinematics.gimbal_rotation,
    );
    check_finite(&sys.pool, sys.flavour, Stage::Energies)?;
    Ok(Equations {
        system: sys,
        kinematics,
        equation,
        linear,
        mathieu,
        jacobian: [d_eps, d_rate],
        kinetic_energy,
        potential_energy,
        route1_time,
    })
}

fn model(sys: &mut System, kind: ModelKind, flavour: Flavour, outputs: Vec<ExprId>) -> Model {
    let runtime: Vec<SymbolId> = sys
        .inputs
        .all()
        .iter()
        .map(|&e| sys.pool.as_symbol(e).expect("symbol"))
        .collect();
    let used = sys.pool.free_symbols(&outputs);
    let inputs = sys
        .inputs
        .all()
        .into_iter()
        .filter(|e| used.contains(e))
        .collect();
    let hoisted = sys.pool.hoist_invariants(&outputs, &runtime);
    Model {
        kind,
        flavour,
        outputs,
        inputs,
        ops: hoisted.per_eval,
        ops_once: hoisted.once,
        hoisted,
    }
}

/// M must not depend on the state or the motion (the inertia about a fixed joint axis
/// of bodies fixed to the gimbal is constant), and must be positive at the spec values.
fn check_mass(sys: &System, mass: ExprId) -> Result<(), DeriveError> {
    let used = sys.pool.free_symbols(&[mass]);
    if sys.inputs.all().iter().any(|e| used.contains(e)) {
        return Err(DeriveError::BadMass(format!("{}", sys.pool.display(mass))));
    }
    let value = sys.pool.eval(mass, &sys.values());
    if !(value > 0.0 && value.is_finite()) {
        return Err(DeriveError::BadMass(format!("{value}")));
    }
    Ok(())
}
