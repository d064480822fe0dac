//! `roadaudit serve` (being written).

/// Arguments of `roadaudit serve`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `roadaudit serve`.
pub fn run(_args: Args) -> Result<(), super::CliError> {
    Err(super::CliError::Failed("roadaudit serve: not built yet".into()))
}
