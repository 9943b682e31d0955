//! `gyro-sim power-map` (in progress).

use super::CliError;
use clap::Args;

/// The arguments of `gyro-sim power-map`.
#[derive(Debug, Args)]
pub struct PowerMapArgs {}

/// Runs the command.
pub fn main(_args: &PowerMapArgs) -> Result<(), CliError> {
    Err(CliError::Usage("not implemented yet".to_owned()))
}
