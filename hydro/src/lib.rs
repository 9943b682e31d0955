//! Hydrodynamic data of a floating hull, for the Cummins equation of its free rotations
//! (docs/hydro.md):
//!
//! * [`wamit`]: the `.1`, `.3` and `.hst` files a BEM code (Capytaine, WAMIT, BEMIO
//!   conversions of NEMOH and AQWA) writes, read with located errors and their
//!   normalisation undone;
//! * [`fit`]: the radiation memory as a stable state-space system, fitted to
//!   B(ω) + iω (A(ω) − A∞) by vector fitting;
//!
//! A crate of its own, not a module of `gyro-engine`: the formats and the fit know no
//! spec and no equations of motion, so they build and test in seconds without the
//! generated code, and another tool can use them (the engine's `hull` module joins them
//! to a spec). It depends on faer and thiserror only.

pub mod error;
pub mod fit;
pub mod wamit;

pub use error::{HydroError, HydroErrorKind};
