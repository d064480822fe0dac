//! `roadaudit vehicles` (being written).

/// Arguments of `roadaudit vehicles`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `roadaudit vehicles`.
pub fn run(_args: Args) -> Result<(), super::CliError> {
    Err(super::CliError::Failed("roadaudit vehicles: not built yet".into()))
}
