//! `raytracer info`.

use std::process::ExitCode;

/// Arguments of `raytracer info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {}

/// Runs `raytracer info`.
pub fn run(_args: &InfoArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("info: not implemented yet")
}
