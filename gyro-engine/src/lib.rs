//! gyro-engine: simulation and analysis of the gyroscopic wave-energy harvester.
//!
//! It runs the equations of motion that `cargo xtask gen` writes into
//! `src/generated/`, and never derives anything at run time. Drawing lives in
//! `gyro-plot`, the command line in `gyro-sim`.
//!
//! A run is a model, an excitation, a [`simulate::RunConfig`] and any number of
//! [`integrate::Observer`]s (the README's example, checked here):
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use gyro_engine::{Spec, equations::{Equations, ModelKind}, excitation::Harmonic};
//! use gyro_engine::{pto::PtoLaw, simulate::{self, PowerMeter, RunConfig}};
//!
//! let model = Equations::new(&Spec::default_spec(), "embedded default", ModelKind::Full)?;
//! let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0)?;       // 8° pitch, T = 5 s
//! let cfg = RunConfig::new(300.0, PtoLaw::Constant(4000.0));       // 300 s from rest
//! let mut meter = PowerMeter::new(cfg.pto);
//! simulate::run(&model, &waves, &cfg, &mut meter)?;
//! println!("mean power {:.0} W", meter.mean_w());
//! # assert!((meter.mean_w() - 9054.3).abs() < 1.0);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

pub mod analysis;
pub mod equations;
pub mod excitation;
#[rustfmt::skip]
pub mod generated;
pub mod handwritten;
pub mod hull;
pub mod integrate;
pub mod model;
pub mod output;
pub mod periodic;
pub mod provenance;
pub mod pto;
pub mod series;
pub mod simulate;
pub mod studies;
pub mod text;

/// The spec a run is built from (re-exported from `model-spec`, so that a library user
/// needs one dependency).
pub use model_spec::{Spec, SpecError};
