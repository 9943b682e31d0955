//! Hydrodynamic data of a floating hull, for the Cummins equation of its free rotations
//! (docs/hydro.md):
//!
//! * [`wamit`]: the `.1`, `.3` and `.hst` files a BEM code (Capytaine, WAMIT, BEMIO
//!   conversions of NEMOH and AQWA) writes, read with located errors and their
//!   normalisation undone;
//! * [`fit`]: the radiation memory as a stable state-space system, fitted to
//!   B(ω) + iω (A(ω) − A∞) by vector fitting;
//!
//! A crate of its own, not a module of `gyro-engine`, because `cargo xtask gen` needs it
//! too (to bake a hull's C and A∞ from its files into the generated equations) and
//! xtask cannot depend on the engine, which holds the very files it generates.

pub mod error;
pub mod fit;
pub mod wamit;

pub use error::{HydroError, HydroErrorKind};
