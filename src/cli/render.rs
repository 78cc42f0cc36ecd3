//! `raytracer render`.

use std::process::ExitCode;

/// Arguments of `raytracer render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {}

/// Runs `raytracer render`.
pub fn run(_args: &RenderArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("render: not implemented yet")
}
