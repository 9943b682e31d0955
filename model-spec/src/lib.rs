//! model-spec: the body/frame description of a gyroscopic harvester (TOML), parsed and
//! validated. The schema is `shared/design.md` §6; its field names are an interface.

mod spec;

pub use spec::{Body, EulerSequence, Gimbal, ModelSection, Platform, Pto, Spec, Spin};
