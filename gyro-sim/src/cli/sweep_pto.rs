//! `gyro-sim sweep-pto` (in progress).

use super::CliError;
use clap::Args;

/// The arguments of `gyro-sim sweep-pto`.
#[derive(Debug, Args)]
pub struct SweepPtoArgs {}

/// Runs the command.
pub fn main(_args: &SweepPtoArgs) -> Result<(), CliError> {
    Err(CliError::Usage("not implemented yet".to_owned()))
}
