//! model-spec: the body/frame description of a gyroscopic harvester (TOML), parsed and
//! validated. The schema is `docs/spec.md`; its field names are an interface.
//!
//! Entry points: [`Spec::from_toml_str`], [`Spec::from_path`], [`Spec::default_spec`],
//! [`Spec::validate`] and [`Spec::to_toml_string`]. Every failure is a [`SpecError`]
//! naming the file, line and column, the field path (`body[2].inertia`: 0-based body
//! indices, like TOML arrays) and what was expected and found.
//!
//! A spec is a tree: revolute [`Joint`]s on the platform or on each other, [`Body`]s on
//! the platform or a joint, and optionally free platform rotations with a [`Hull`]. The
//! one-joint case (the legacy `[gimbal]` + `[pto]` form, and what the generated equations
//! handle today) is [`Spec::single_gimbal`]; the generalized coordinates are
//! [`Spec::coordinates`].

mod error;
mod load;
mod location;
mod read;
mod spec;
mod structure;
mod tree;
mod validate;

pub use error::{QUOTE_CHARS, SpecError, SpecErrorKind};
pub use location::Position;
pub use spec::{
    Body, EulerSequence, Hull, HullHydro, Joint, ModelSection, Platform, PtoControl, PtoLawKind,
    Rotation, Spec, Spin,
};
pub use tree::{Coordinate, CoordinateKind, Frame, NotSingleGimbal, PLATFORM_FRAME};

/// Where the default spec lives, relative to the workspace root.
pub const DEFAULT_SPEC_PATH: &str = "model-spec/specs/horizontal-flywheel.toml";

/// The default spec's text, embedded so tools work without the source tree.
pub const DEFAULT_SPEC_TOML: &str = include_str!("../specs/horizontal-flywheel.toml");
