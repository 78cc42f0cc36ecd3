//! `RenderError`: every way a render request can fail, for either backend. Messages are
//! lowercase and name what was asked for.

use super::Region;

/// A render that could not run.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The region is empty or reaches outside the image.
    #[error("render: the region {region} is not a non-empty part of the {width}×{height} image")]
    Region {
        region: Region,
        width: u32,
        height: u32,
    },
    /// The sample range runs backwards.
    #[error("render: the sample range {start}..{end} is reversed")]
    Samples { start: u32, end: u32 },
    /// More CPU worker threads were asked for than the renderer allows (or none).
    #[error("render: {requested} worker threads asked for; give 1 to {max}")]
    Threads { requested: usize, max: usize },
    /// The worker threads could not be started.
    #[error("render: cannot start {threads} worker threads: {message}")]
    ThreadPool { threads: usize, message: String },
    /// The GPU renderer failed.
    #[cfg(feature = "gpu")]
    #[error(transparent)]
    Gpu(#[from] crate::gpu::GpuError),
}
