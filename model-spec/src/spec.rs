//! The validated spec types. Field names follow the TOML schema exactly.
//!
//! A spec is a tree of frames: the platform (O', platform axes) is the root, each
//! [`Joint`] is a revolute joint whose frame turns about its axis relative to its parent
//! frame (the platform or another joint), and each [`Body`] rides on one frame. The
//! platform's rotations are prescribed, or some of them are free coordinates of a
//! [`Hull`] that floats.

use serde::{Deserialize, Serialize};

/// A whole machine description: one file of `model-spec/specs/`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub model: ModelSection,
    pub platform: Platform,
    /// The revolute joints, in file order (`[[joint]]`; the legacy `[gimbal]` + `[pto]`
    /// is one joint named `gimbal` on the platform). A joint's parent may come later in
    /// the file; the parents form a tree rooted at the platform.
    #[serde(default)]
    pub joint: Vec<Joint>,
    /// The bodies, in file order (`[[body]]`), each on one frame.
    pub body: Vec<Body>,
}

/// `[model]`: name and gravity g (m/s², along −Z).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    pub name: String,
    pub gravity: f64,
}

/// `[platform]`: the Euler sequence of the platform rotation, which of its rotations are
/// free coordinates rather than prescribed, and the hull that the free ones belong to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Platform {
    pub euler: EulerSequence,
    /// The free rotations, sorted (roll < pitch < yaw), each at most once; empty when the
    /// platform's motion is prescribed entirely (the default).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub free: Vec<Rotation>,
    /// `[platform.hull]`: required when `free` is not empty, refused otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull: Option<Hull>,
}

/// `C = Rz(ψ) Ry(θ) Rx(δ)`: the only sequence for now.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum EulerSequence {
    #[serde(rename = "zyx")]
    Zyx,
}

/// One of the platform's three rotations of the Euler sequence: roll δ (about x),
/// pitch θ (about y), yaw ψ (about z). Ordered roll < pitch < yaw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rotation {
    Roll,
    Pitch,
    Yaw,
}

impl Rotation {
    /// The three, in order.
    pub const ALL: [Rotation; 3] = [Rotation::Roll, Rotation::Pitch, Rotation::Yaw];

    /// 0, 1, 2 for roll, pitch, yaw: the index in `[roll, pitch, yaw]` arrays
    /// (`Hull::stiffness`, a platform motion's angles).
    pub fn index(self) -> usize {
        self as usize
    }

    /// `"roll"`, `"pitch"`, `"yaw"`: the name in `platform.free` and of the coordinate.
    pub fn name(self) -> &'static str {
        match self {
            Rotation::Roll => "roll",
            Rotation::Pitch => "pitch",
            Rotation::Yaw => "yaw",
        }
    }

    /// The rotation of a name, if it is one.
    pub fn from_name(name: &str) -> Option<Rotation> {
        Rotation::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// `[platform.hull]`: the floating hull alone (without the joints' bodies), with
/// constant hydrodynamic coefficients per rotation, indexed `[roll, pitch, yaw]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hull {
    /// The hull's mass, kg (the carried bodies' masses are their own).
    pub mass: f64,
    /// Principal inertia about the hull's CoG, platform axes, kg m².
    pub inertia: [f64; 3],
    /// The hull's CoG from O', platform axes, m.
    pub cog: [f64; 3],
    /// Hydrostatic (buoyancy) restoring stiffness per rotation, N m/rad. The weights of
    /// the hull and the bodies are not in it: they enter through gravity.
    pub stiffness: [f64; 3],
    /// Linear (radiation and viscous) damping per rotation, N m s/rad.
    pub damping: [f64; 3],
    /// Added inertia per rotation, kg m².
    pub added_inertia: [f64; 3],
    /// `[platform.hull.hydro]`: BEM data of the hull (WAMIT files). With it, `stiffness`
    /// must be the files' buoyancy restoring and `added_inertia` their A∞ (the loader in
    /// `gyro-engine` checks both), `damping` is viscous damping added to the radiation
    /// damping, and the wave moments and radiation memory come from the files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydro: Option<HullHydro>,
}

/// `[platform.hull.hydro]`: where a hull's BEM data is and how it is normalised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullHydro {
    /// The common stem of the `.1`, `.3` and `.hst` files, relative to the spec file's
    /// directory (or absolute).
    pub wamit: String,
    /// WAMIT's length scale ULEN, m.
    pub ulen: f64,
    /// The water density ρ the files are normalised with, kg/m³.
    pub rho: f64,
    /// The gravity g the files are normalised with, m/s².
    pub g: f64,
    /// The mass whose weight the BEM code put into the `.hst`'s roll and pitch
    /// restoring (WAMIT and Capytaine add −m g z_G), kg.
    pub hst_weight_mass: f64,
    /// Its centre of gravity's height above the reference point O', m (0: the `.hst`
    /// holds the buoyancy restoring alone).
    pub hst_weight_cog_z: f64,
}

/// One `[[joint]]`: a revolute joint and the frame that turns on it.
///
/// The joint's frame has its origin at the joint point and, at angle 0, the parent
/// frame's axes; it turns about `axis` by the joint angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// The joint's name, and its frame's (what `parent` and `body.frame` refer to); also
    /// the name of its coordinate. Not `"platform"`.
    pub name: String,
    /// `"platform"`, or the name of another joint.
    pub parent: String,
    /// The unit rotation axis, parent axes (the same in the joint's own axes).
    pub axis: [f64; 3],
    /// The joint point from the parent frame's origin, parent axes, m (the legacy
    /// `gimbal.r0`).
    pub offset: [f64; 3],
    /// c_f, viscous friction on the joint, N m s/rad.
    pub friction: f64,
    /// The default damping c_PTO of the joint's PTO, N m s/rad (a runtime input of the
    /// equations, not part of them).
    pub damping: f64,
    /// Held at its initial angle: then not a coordinate.
    #[serde(default, skip_serializing_if = "is_false")]
    pub locked: bool,
    /// The PTO's torque law beyond the damper (`[joint.pto]`; in the legacy form, the
    /// `law` and its parameters in `[pto]`); none is the linear damper. A runtime input,
    /// like `damping` (docs/pto.md).
    #[serde(default, rename = "pto", skip_serializing_if = "Option::is_none")]
    pub control: Option<PtoControl>,
}

/// The PTO torque laws (docs/pto.md §1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PtoLawKind {
    /// τ = −c ε̇.
    Damper,
    /// τ = −c ε̇ − k ε.
    SpringDamper,
    /// The spring–damper clipped to |τ| ≤ τ_max.
    Saturated,
    /// The spring–damper scaled to |τ ε̇| ≤ P_max.
    Rated,
    /// τ = −c ε̇ − τ_C tanh(ε̇/ω_C).
    Coulomb,
    /// The damper, latched for `latch_hold` s at every stop of the precession.
    Latching,
    /// The damper, disengaged for `declutch_time` s after every stop of the precession.
    Declutching,
    /// Perturb-and-observe MPPT: c_PTO moved by `mppt_step` after every `mppt_window` s.
    Mppt,
}

impl PtoLawKind {
    /// Every law, as the spec spells it.
    pub const NAMES: &'static [&'static str] = &[
        "damper",
        "spring-damper",
        "saturated",
        "rated",
        "coulomb",
        "latching",
        "declutching",
        "mppt",
    ];
    /// Every law, in the order of [`NAMES`](Self::NAMES).
    pub const ALL: [PtoLawKind; 8] = [
        PtoLawKind::Damper,
        PtoLawKind::SpringDamper,
        PtoLawKind::Saturated,
        PtoLawKind::Rated,
        PtoLawKind::Coulomb,
        PtoLawKind::Latching,
        PtoLawKind::Declutching,
        PtoLawKind::Mppt,
    ];

    /// The law's name in a spec.
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|&k| k == self).unwrap_or(0)]
    }

    /// The fields the law needs, and those it may have.
    pub fn fields(self) -> (&'static [&'static str], &'static [&'static str]) {
        match self {
            PtoLawKind::Damper => (&[], &[]),
            PtoLawKind::SpringDamper => (&["stiffness"], &["stiffness"]),
            PtoLawKind::Saturated => (&["max_torque"], &["stiffness", "max_torque"]),
            PtoLawKind::Rated => (&["max_power"], &["stiffness", "max_power"]),
            PtoLawKind::Coulomb => (&["coulomb_torque"], &["coulomb_torque", "coulomb_rate"]),
            PtoLawKind::Latching => (&["latch_hold"], &["latch_hold"]),
            PtoLawKind::Declutching => (&["declutch_time"], &["declutch_time"]),
            PtoLawKind::Mppt => (
                &["mppt_window", "mppt_step"],
                &["mppt_window", "mppt_step", "mppt_shrink"],
            ),
        }
    }
}

impl std::str::FromStr for PtoLawKind {
    type Err = String;

    /// The law named as a spec names it ([`PtoLawKind::NAMES`]).
    fn from_str(s: &str) -> Result<PtoLawKind, String> {
        PtoLawKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!(
                    "expected a PTO law ({}), found {s}",
                    PtoLawKind::NAMES.join(", ")
                )
            })
    }
}

/// A joint's PTO torque law and its parameters (those the law does not take are refused
/// by validation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PtoControl {
    /// The law.
    pub law: PtoLawKind,
    /// k_PTO, N m/rad, any sign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// τ_max, N m, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque: Option<f64>,
    /// P_max, W, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_power: Option<f64>,
    /// τ_C, N m, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coulomb_torque: Option<f64>,
    /// ω_C, rad/s, > 0 (the engine's default when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coulomb_rate: Option<f64>,
    /// T_L, the latching hold time, s, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub latch_hold: Option<f64>,
    /// T_D, the declutching time, s, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub declutch_time: Option<f64>,
    /// T_w, the MPPT window, s, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mppt_window: Option<f64>,
    /// Δc, the MPPT step of c_PTO, N m s/rad, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mppt_step: Option<f64>,
    /// F, the factor the MPPT step is multiplied by at each reversal, 0 < F ≤ 1 (1, a
    /// fixed step, when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mppt_shrink: Option<f64>,
}

impl PtoControl {
    /// Each parameter field's name and value.
    pub fn parameters(&self) -> [(&'static str, Option<f64>); 10] {
        [
            ("stiffness", self.stiffness),
            ("max_torque", self.max_torque),
            ("max_power", self.max_power),
            ("coulomb_torque", self.coulomb_torque),
            ("coulomb_rate", self.coulomb_rate),
            ("latch_hold", self.latch_hold),
            ("declutch_time", self.declutch_time),
            ("mppt_window", self.mppt_window),
            ("mppt_step", self.mppt_step),
            ("mppt_shrink", self.mppt_shrink),
        ]
    }
}

fn is_false(b: &bool) -> bool {
    !*b
}

/// One `[[body]]`, riding on one frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    pub name: String,
    /// The frame it rides on: a joint's name, or `"platform"`.
    pub frame: String,
    /// kg.
    pub mass: f64,
    /// Principal inertia about the body's own CoG, its frame's axes, kg m².
    pub inertia: [f64; 3],
    /// CoG offset ρ from the frame's origin (the joint point), the frame's axes, m.
    pub offset: [f64; 3],
    /// Optional constant spin about a unit axis (the frame's axes).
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
