//! `raytracer view SCENE`: a window that renders the scene progressively, moves its camera
//! with the mouse and keys, and reloads it on every save. Glue over `crate::view`.

use super::backend::Backend;
use super::live_args::LiveArgs;
use super::output::default_output;
use crate::render::MAX_THREADS;
use crate::view::{self, Options};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `raytracer view`.
#[derive(Debug, clap::Args)]
#[command(after_help = view::keys::HELP)]
pub struct ViewArgs {
    /// The scene file to show; it and every file it includes are watched.
    pub scene: PathBuf,
    /// Where the P and C keys save: this path's .png, .exr and .camera.cfg. Default: the
    /// scene file's name in the current directory. Never a file the scene reads.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Where to render: `cpu`, `gpu`, or `auto` (a hardware GPU when there is one; with only a
    /// software adapter such as lavapipe, the CPU). The window is drawn on the GPU adapter.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Use the GPU adapter whose name contains NAME (case-insensitive; overrides
    /// WGPU_ADAPTER_NAME).
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
    /// CPU worker threads, 1 to 1024 (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u32>,
    #[command(flatten)]
    pub live: LiveArgs,
    /// Write each frame shown when the accumulation pauses or a diagnostic appears to DIR
    /// (for tests and benchmarks).
    #[arg(long, value_name = "DIR", hide = true)]
    pub snapshots: Option<PathBuf>,
}

/// Runs `raytracer view` until the window closes.
pub fn run(args: &ViewArgs) -> anyhow::Result<ExitCode> {
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.scene));
    let options = Options {
        scene: args.scene.clone(),
        overrides: args.live.overrides(),
        gpu: match args.backend {
            Backend::Auto => None,
            Backend::Cpu => Some(false),
            Backend::Gpu => Some(true),
        },
        adapter: args.adapter.clone(),
        threads: args.threads.map(|t| t as usize),
        base: output.with_extension(""),
        snapshots: args.snapshots.clone(),
    };
    view::run(options)?;
    Ok(ExitCode::SUCCESS)
}
