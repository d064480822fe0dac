//! `roadaudit simulate` (being written).

/// Arguments of `roadaudit simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `roadaudit simulate`.
pub fn run(_args: Args) -> Result<(), super::CliError> {
    Err(super::CliError::Failed("roadaudit simulate: not built yet".into()))
}
