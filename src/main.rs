//! The `raytracer` command line: only glue between `clap` and the library's `cli` module.

use clap::Parser;

fn main() -> std::process::ExitCode {
    raytracer::cli::main(raytracer::cli::Cli::parse())
}
