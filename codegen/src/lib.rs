//! codegen: our symbolic engine and the mechanics of the harvester built on it.

pub mod expr;
