//! `raytracer parse`.

use std::process::ExitCode;

/// Arguments of `raytracer parse`.
#[derive(Debug, clap::Args)]
pub struct ParseArgs {}

/// Runs `raytracer parse`.
pub fn run(_args: &ParseArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("parse: not implemented yet")
}
