//! `gyro-sim figures` (in progress).

use super::CliError;
use clap::Args;

/// The arguments of `gyro-sim figures`.
#[derive(Debug, Args)]
pub struct FiguresArgs {}

/// Runs the command.
pub fn main(_args: &FiguresArgs) -> Result<(), CliError> {
    Err(CliError::Usage("not implemented yet".to_owned()))
}
