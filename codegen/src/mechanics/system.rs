//! The symbols of one derivation: runtime inputs, and the spec's numbers either folded in
//! as constants (specialised) or named as runtime parameters (parametric).

use crate::expr::{ExprId, Number, Pool, SymbolId};
use model_spec::Spec;

/// How the spec's numbers enter the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Flavour {
    /// Numbers folded in as constants, so zero terms vanish.
    Specialised,
    /// Every spec number a named runtime parameter.
    Parametric,
}

impl Flavour {
    pub fn name(self) -> &'static str {
        match self {
            Flavour::Specialised => "specialised",
            Flavour::Parametric => "parametric",
        }
    }
}

/// A named spec number of the parametric flavour, with its value in the spec.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// A Rust identifier (`m_pendulum`, `rho_pendulum_x`, `g`…).
    pub name: String,
    /// The paper's reading of it, for doc comments.
    pub meaning: String,
    pub value: f64,
    pub symbol: SymbolId,
    /// Where in a spec the number lives.
    pub source: Source,
}

/// The spec field a parameter comes from (body index, component index). `Friction` and
/// `R0` are those of the single gimbal, `joint[0]` (`pto.friction` and `gimbal.r0` in
/// the legacy form).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    Gravity,
    Friction,
    R0(usize),
    Mass(usize),
    Inertia(usize, usize),
    Offset(usize, usize),
    SpinRate(usize),
    /// `joint[j].friction` of a tree.
    JointFriction(usize),
    /// `joint[j].offset[k]` of a tree.
    JointOffset(usize, usize),
    /// `platform.hull.mass`.
    HullMass,
    /// `platform.hull.inertia[k]`.
    HullInertia(usize),
    /// `platform.hull.cog[k]`.
    HullCog(usize),
    /// `platform.hull.stiffness[r]`.
    HullStiffness(usize),
    /// `platform.hull.damping[r]`.
    HullDamping(usize),
    /// `platform.hull.added_inertia[r]`.
    HullAddedInertia(usize),
}

impl Source {
    /// The field's path in a spec, as `model-spec` names the fields of a [`Spec`] (the
    /// paths of its in-memory validation).
    pub fn field_path(self) -> String {
        match self {
            Source::Gravity => "model.gravity".to_owned(),
            Source::Friction => "joint[0].friction".to_owned(),
            Source::R0(k) => format!("joint[0].offset[{k}]"),
            Source::Mass(i) => format!("body[{i}].mass"),
            Source::Inertia(i, k) => format!("body[{i}].inertia[{k}]"),
            Source::Offset(i, k) => format!("body[{i}].offset[{k}]"),
            Source::SpinRate(i) => format!("body[{i}].spin.rate"),
            Source::JointFriction(j) => format!("joint[{j}].friction"),
            Source::JointOffset(j, k) => format!("joint[{j}].offset[{k}]"),
            Source::HullMass => "platform.hull.mass".to_owned(),
            Source::HullInertia(k) => format!("platform.hull.inertia[{k}]"),
            Source::HullCog(k) => format!("platform.hull.cog[{k}]"),
            Source::HullStiffness(r) => format!("platform.hull.stiffness[{r}]"),
            Source::HullDamping(r) => format!("platform.hull.damping[{r}]"),
            Source::HullAddedInertia(r) => format!("platform.hull.added_inertia[{r}]"),
        }
    }
}

/// A spec number the derivation cannot use: NaN or infinite. `model-spec` refuses
/// these when it reads a file; a [`Spec`] built in code reaches the engine unchecked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("spec field {field} is {value}, expected a finite number")]
pub struct NonFiniteSpecNumber {
    /// The field's path (`joint[0].offset[0]`).
    pub field: String,
    pub value: f64,
}

/// A spec of a structure the derivation does not handle: it derives the one-joint case
/// only ([`Spec::single_gimbal`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "expected a single gimbal on a prescribed platform (multi-DoF derivation is not \
     implemented yet), found {found}"
)]
pub struct UnsupportedStructure {
    /// What the spec has instead (`2 joints ("gimbal_a", "gimbal_b")`, …).
    pub found: String,
}

/// Why [`System::new`] refused a spec.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SystemError {
    #[error(transparent)]
    NonFinite(#[from] NonFiniteSpecNumber),
    #[error(transparent)]
    Unsupported(#[from] UnsupportedStructure),
}

/// A spec number as an engine constant.
pub(crate) fn finite(
    field: impl FnOnce() -> String,
    value: f64,
) -> Result<Number, NonFiniteSpecNumber> {
    Number::float(value).map_err(|_| NonFiniteSpecNumber {
        field: field(),
        value,
    })
}

/// Every number of `spec` the derivation reads, with its field path: the parameters of
/// the parametric flavour and the structural axes (of every joint, though the derivation
/// handles one).
pub fn spec_numbers(spec: &Spec) -> Vec<(String, f64)> {
    let mut out = vec![("model.gravity".to_owned(), spec.model.gravity)];
    for (j, joint) in spec.joint.iter().enumerate() {
        out.push((format!("joint[{j}].friction"), joint.friction));
        for k in 0..3 {
            out.push((format!("joint[{j}].axis[{k}]"), joint.axis[k]));
            out.push((format!("joint[{j}].offset[{k}]"), joint.offset[k]));
        }
    }
    for (i, b) in spec.body.iter().enumerate() {
        out.push((format!("body[{i}].mass"), b.mass));
        for k in 0..3 {
            out.push((format!("body[{i}].inertia[{k}]"), b.inertia[k]));
            out.push((format!("body[{i}].offset[{k}]"), b.offset[k]));
        }
        if let Some(s) = &b.spin {
            out.push((format!("body[{i}].spin.rate"), s.rate));
            for k in 0..3 {
                out.push((format!("body[{i}].spin.axis[{k}]"), s.axis[k]));
            }
        }
    }
    out
}

/// A time-varying coordinate with its first two derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Coordinate {
    pub angle: ExprId,
    pub rate: ExprId,
    pub accel: ExprId,
}

/// The runtime inputs every model may read.
#[derive(Clone, Copy, Debug)]
pub struct Inputs {
    /// The precession angle ε and its rates.
    pub eps: Coordinate,
    /// Platform roll δ, pitch θ, yaw ψ with rates and accelerations.
    pub platform: [Coordinate; 3],
    /// The PTO damping c_PTO.
    pub c_pto: ExprId,
}

impl Inputs {
    /// The runtime-input symbols in the order emitted code takes them:
    /// ε, ε̇, δ, θ, ψ, δ̇, θ̇, ψ̇, δ̈, θ̈, ψ̈, c_PTO (ε̈ is never an input).
    pub fn all(&self) -> Vec<ExprId> {
        let mut v = vec![self.eps.angle, self.eps.rate];
        v.extend(self.platform.iter().map(|c| c.angle));
        v.extend(self.platform.iter().map(|c| c.rate));
        v.extend(self.platform.iter().map(|c| c.accel));
        v.push(self.c_pto);
        v
    }
}

/// One body's numbers as expressions.
#[derive(Clone, Debug)]
pub struct BodyTerms {
    pub name: String,
    pub mass: ExprId,
    /// Principal inertias about the CoG, gimbal axes.
    pub inertia: [ExprId; 3],
    /// CoG offset ρ from G, gimbal axes.
    pub offset: [ExprId; 3],
    /// Spin s = rate · axis, gimbal axes; zero when the body does not spin.
    pub spin: [ExprId; 3],
}

/// Everything a derivation starts from.
pub struct System {
    pub pool: Pool,
    pub flavour: Flavour,
    pub inputs: Inputs,
    pub parameters: Vec<Parameter>,
    pub bodies: Vec<BodyTerms>,
    pub gravity: ExprId,
    pub friction: ExprId,
    pub r0: [ExprId; 3],
    /// The gimbal (precession) axis a, platform axes: structure, always numbers.
    pub axis: [Number; 3],
}

/// `name` in lower-case identifier characters: ASCII letters and digits lowered, every
/// other character `_`.
pub(crate) fn identifier_chars(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// Lower-case identifier characters of a body name, never empty.
pub(crate) fn ident(name: &str, index: usize) -> String {
    let s = identifier_chars(name).trim_matches('_').to_owned();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        format!("body{index}")
    } else {
        s
    }
}

/// Names spec numbers while the system is put together.
pub(crate) struct Numbers {
    pub(crate) pool: Pool,
    pub(crate) flavour: Flavour,
    pub(crate) parameters: Vec<Parameter>,
}

impl Numbers {
    /// A spec number: a constant, or a named parameter.
    pub(crate) fn number(
        &mut self,
        name: &str,
        meaning: &str,
        value: f64,
        source: Source,
    ) -> Result<ExprId, NonFiniteSpecNumber> {
        // Checked in both flavours: a parametric model would carry the value as a default.
        let constant = finite(|| source.field_path(), value)?;
        Ok(match self.flavour {
            Flavour::Specialised => self.pool.num(constant),
            Flavour::Parametric => {
                let e = self.pool.symbol(name);
                let symbol = self.pool.as_symbol(e).expect("a symbol");
                self.parameters.push(Parameter {
                    name: name.to_owned(),
                    meaning: meaning.to_owned(),
                    value,
                    symbol,
                    source,
                });
                e
            }
        })
    }

    pub(crate) fn vector(
        &mut self,
        prefix: &str,
        meaning: &str,
        v: [f64; 3],
        source: impl Fn(usize) -> Source,
    ) -> Result<[ExprId; 3], NonFiniteSpecNumber> {
        let mut out = Vec::with_capacity(3);
        for (k, ax) in ["x", "y", "z"].into_iter().enumerate() {
            let name = format!("{prefix}_{ax}");
            out.push(self.number(&name, &format!("{meaning} ({ax})"), v[k], source(k))?);
        }
        Ok([out[0], out[1], out[2]])
    }

    /// Body `i`'s numbers, named after `id`; its CoG offset is measured from `origin`
    /// (`G` for the gimbal's bodies, `its frame's origin` in a tree).
    pub(crate) fn body(
        &mut self,
        b: &model_spec::Body,
        i: usize,
        id: &str,
        origin: &str,
    ) -> Result<BodyTerms, NonFiniteSpecNumber> {
        let mass = self.number(
            &format!("m_{id}"),
            &format!("mass of {}, kg", b.name),
            b.mass,
            Source::Mass(i),
        )?;
        let inertia = self.vector(
            &format!("i_{id}"),
            &format!("principal inertia of {} about its CoG, kg m²", b.name),
            b.inertia,
            |k| Source::Inertia(i, k),
        )?;
        let offset = self.vector(
            &format!("rho_{id}"),
            &format!("CoG of {} from {origin}, m", b.name),
            b.offset,
            |k| Source::Offset(i, k),
        )?;
        let spin = match &b.spin {
            Some(s) => {
                let meaning = format!("spin rate of {}, rad/s", b.name);
                let rate =
                    self.number(&format!("spin_{id}"), &meaning, s.rate, Source::SpinRate(i))?;
                axis(&format!("body[{i}].spin.axis"), s.axis)?.map(|a| {
                    let a = self.pool.num(a);
                    self.pool.mul(&[a, rate])
                })
            }
            None => [self.pool.zero(); 3],
        };
        Ok(BodyTerms {
            name: b.name.clone(),
            mass,
            inertia,
            offset,
            spin,
        })
    }
}

/// A structural unit axis as constants.
pub(crate) fn axis(field: &str, a: [f64; 3]) -> Result<[Number; 3], NonFiniteSpecNumber> {
    Ok([
        finite(|| format!("{field}[0]"), a[0])?,
        finite(|| format!("{field}[1]"), a[1])?,
        finite(|| format!("{field}[2]"), a[2])?,
    ])
}

impl System {
    /// The symbols and constants of `spec`; a spec number that is NaN or infinite is
    /// an error naming its field, and a spec that is not the one-joint case
    /// ([`Spec::single_gimbal`]) is refused.
    pub fn new(spec: &Spec, flavour: Flavour) -> Result<System, SystemError> {
        let gimbal = spec.single_gimbal().map_err(|e| UnsupportedStructure {
            found: e.found().to_owned(),
        })?;
        let mut pool = Pool::new();
        let coord = |p: &mut Pool, n: &str| {
            let c = p.coordinate(&[n, &format!("{n}_dot"), &format!("{n}_ddot")]);
            Coordinate {
                angle: c[0],
                rate: c[1],
                accel: c[2],
            }
        };
        let eps = coord(&mut pool, "eps");
        let platform = ["roll", "pitch", "yaw"].map(|n| coord(&mut pool, n));
        let c_pto = pool.symbol("c_pto");
        let mut n = Numbers {
            pool,
            flavour,
            parameters: Vec::new(),
        };
        let gravity = n.number("g", "gravity g, m/s²", spec.model.gravity, Source::Gravity)?;
        let friction = n.number(
            "c_f",
            "friction c_f, N m s/rad",
            gimbal.friction,
            Source::Friction,
        )?;
        let r0 = n.vector(
            "r0",
            "r0 = O' to G, platform axes, m",
            gimbal.offset,
            Source::R0,
        )?;
        let mut used: Vec<String> = Vec::new();
        let mut bodies = Vec::new();
        for (i, b) in spec.body.iter().enumerate() {
            let mut id = ident(&b.name, i);
            if used.contains(&id) {
                id = format!("{id}_{i}");
            }
            used.push(id.clone());
            bodies.push(n.body(b, i, &id, "G")?);
        }
        let gimbal_axis = axis("joint[0].axis", gimbal.axis)?;
        Ok(System {
            pool: n.pool,
            flavour,
            inputs: Inputs {
                eps,
                platform,
                c_pto,
            },
            parameters: n.parameters,
            bodies,
            gravity,
            friction,
            r0,
            axis: gimbal_axis,
        })
    }

    /// Symbol values for numeric evaluation: parameters at their spec values, the rest 0.
    pub fn values(&self) -> Vec<f64> {
        let mut v = vec![0.0; self.pool.symbol_count()];
        for p in &self.parameters {
            v[p.symbol.index()] = p.value;
        }
        v
    }
}
