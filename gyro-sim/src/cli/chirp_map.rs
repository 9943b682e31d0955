//! `gyro-sim chirp-map` (in progress).

use super::CliError;
use clap::Args;

/// The arguments of `gyro-sim chirp-map`.
#[derive(Debug, Args)]
pub struct ChirpMapArgs {}

/// Runs the command.
pub fn main(_args: &ChirpMapArgs) -> Result<(), CliError> {
    Err(CliError::Usage("not implemented yet".to_owned()))
}
