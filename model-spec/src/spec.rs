//! The validated spec types. Field names follow the TOML schema exactly.

use serde::{Deserialize, Serialize};

/// A whole machine description: one file of `model-spec/specs/`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub model: ModelSection,
    pub platform: Platform,
    pub gimbal: Gimbal,
    pub pto: Pto,
    /// The carried bodies, in file order (`[[body]]`).
    pub body: Vec<Body>,
}

/// `[model]`: name and gravity g (m/s², along −Z).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    pub name: String,
    pub gravity: f64,
}

/// `[platform]`: the Euler sequence of the prescribed platform rotation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Platform {
    pub euler: EulerSequence,
}

/// `C = Rz(ψ) Ry(θ) Rx(δ)`: the only sequence for now.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum EulerSequence {
    #[serde(rename = "zyx")]
    Zyx,
}

/// `[gimbal]`: the precession (PTO) axis a and the offset r0 = O'→G, platform axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gimbal {
    pub axis: [f64; 3],
    pub r0: [f64; 3],
}

/// `[pto]`: friction c_f and default PTO damping c_PTO, N m s/rad.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pto {
    pub friction: f64,
    pub damping: f64,
}

/// One `[[body]]` carried by the gimbal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    pub name: String,
    /// kg.
    pub mass: f64,
    /// Principal inertia about the body's own CoG, gimbal axes, kg m².
    pub inertia: [f64; 3],
    /// CoG offset ρ from G, gimbal axes, m.
    pub offset: [f64; 3],
    /// Optional constant spin about a unit axis (gimbal axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<Spin>,
}

/// `spin = { axis = [...], rate = ... }`: constant spin, rad/s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spin {
    pub axis: [f64; 3],
    pub rate: f64,
}
