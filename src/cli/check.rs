//! `raytracer check`.

use std::process::ExitCode;

/// Arguments of `raytracer check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {}

/// Runs `raytracer check`.
pub fn run(_args: &CheckArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("check: not implemented yet")
}
