//! `view`: a window that renders the scene progressively and reloads it on every save. The
//! window is drawn with the renderer's own wgpu device; the image accumulates through the
//! render facade a band at a time within a small time budget (`worker`), on the GPU or, where
//! the only adapter is a software one, on the CPU (the title says which). The camera moves with
//! the mouse and keys (`camera`); any change restarts the accumulation. A broken scene keeps
//! the last image and shows its diagnostic over it (`overlay`) and on stderr.
//!
//! - `app`: the window's events; `display`: the surface and its frames; `worker`: the render
//!   thread; `save`: images and the camera snippet; `keys`: the bindings `--help` lists.

mod app;
mod camera;
mod display;
pub mod keys;
mod overlay;
mod save;
mod worker;

pub use camera::{dolly, fly, look, orbit, zoom};

use crate::live::Overrides;
use std::path::PathBuf;

/// What to show and how.
#[derive(Debug, Clone)]
pub struct Options {
    pub scene: PathBuf,
    pub overrides: Overrides,
    /// Some(true): render on the GPU; Some(false): on the CPU; None: the GPU when it is a
    /// hardware one, as `render --backend auto`.
    pub gpu: Option<bool>,
    /// A part of the adapter's name (`--adapter`).
    pub adapter: Option<String>,
    /// CPU worker threads (None: every core).
    pub threads: Option<usize>,
    /// Saved images and snippets are this path with their extensions.
    pub base: PathBuf,
    /// Write every frame presented when the accumulation pauses or a diagnostic shows (the
    /// tests' and benchmark's way to see the window) to this directory.
    pub snapshots: Option<PathBuf>,
}

/// Why the window could not run.
#[derive(Debug, thiserror::Error)]
#[error("view: {0}")]
pub struct ViewError(pub String);

/// Opens the window and runs until it is closed.
pub fn run(options: Options) -> Result<(), ViewError> {
    app::run(options)
}
