//! `roadaudit check` (being written).

/// Arguments of `roadaudit check`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `roadaudit check`.
pub fn run(_args: Args) -> Result<(), super::CliError> {
    Err(super::CliError::Failed("roadaudit check: not built yet".into()))
}
