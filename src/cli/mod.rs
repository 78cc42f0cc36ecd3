//! The subcommands of the `raytracer` binary. Each lives in its own file and returns an exit code;
//! errors reach the user through `report`, never as a panic.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod backend;
pub mod check;
pub mod checkpoint;
pub mod features;
pub mod info;
#[cfg(feature = "gpu")]
pub mod live_args;
pub mod merge;
pub mod output;
pub mod parse;
pub mod print;
pub mod progress;
pub mod render;
#[cfg(feature = "gpu")]
pub mod serve;
pub mod shard;
pub mod stages;
#[cfg(feature = "gpu")]
pub mod view;

/// A GPU path tracer for libconfig scene files.
#[derive(Debug, Parser)]
#[command(name = "raytracer", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene file to an image (.png, .ppm or .exr by the output's extension).
    Render(Box<render::RenderArgs>),
    /// Load and validate a scene file, print a summary and its warnings.
    Check(check::CheckArgs),
    /// Parse a libconfig file and print its value tree.
    Parse(parse::ParseArgs),
    /// Name the GPU adapters found, the one that would be used, and its limits.
    Info(info::InfoArgs),
    /// Merge partial renders (render --samples, --region, --shard-from-env) into one image,
    /// exactly: the image one render of all their samples makes.
    Merge(merge::MergeArgs),
    /// Show the scene in a window, rendering progressively and reloading on every save.
    #[cfg(feature = "gpu")]
    View(view::ViewArgs),
    /// Serve a page that renders the scene in the browser's WebGPU, reloading on every save.
    #[cfg(feature = "gpu")]
    Serve(serve::ServeArgs),
}

/// Runs one subcommand; any error is printed to stderr and turns into exit code 1, except a
/// stdout closed by its reader, which ends the command quietly with 0 (see `print`).
pub fn main(cli: Cli) -> ExitCode {
    let result = match &cli.command {
        Command::Render(args) => render::run(args),
        Command::Check(args) => check::run(args),
        Command::Parse(args) => parse::run(args),
        Command::Info(args) => info::run(args),
        Command::Merge(args) => merge::run(args),
        #[cfg(feature = "gpu")]
        Command::View(args) => view::run(args),
        #[cfg(feature = "gpu")]
        Command::Serve(args) => serve::run(args),
    };
    match result {
        Ok(code) => code,
        Err(err) if err.is::<print::StdoutClosed>() => ExitCode::SUCCESS,
        Err(err) => {
            print::eprint(&format!("error: {err:#}\n"));
            ExitCode::from(1)
        }
    }
}
