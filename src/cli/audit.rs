//! `roadaudit audit` (being written).

/// Arguments of `roadaudit audit`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `roadaudit audit`.
pub fn run(_args: Args) -> Result<(), super::CliError> {
    Err(super::CliError::Failed("roadaudit audit: not built yet".into()))
}
