//! `gyro-sim regime` (in progress).

use super::CliError;
use clap::Args;

/// The arguments of `gyro-sim regime`.
#[derive(Debug, Args)]
pub struct RegimeArgs {}

/// Runs the command.
pub fn main(_args: &RegimeArgs) -> Result<(), CliError> {
    Err(CliError::Usage("not implemented yet".to_owned()))
}
