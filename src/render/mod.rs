//! The render facade: every caller renders through it, on either backend. A `Request` is a
//! range of absolute sample indices over a `Region` of the image; the result is a `Rendered`
//! (the region's `Film` of fixed-point sums and per-pixel counts, rays, invalid samples, BVH
//! overflows, whether it was cancelled, the time taken); one `Progress` (paths and passes done,
//! a cancel flag) serves both backends, and the caller draws it.
//!
//! A renderer is made once per scene (`CpuRenderer`: buffers and a thread pool; `GpuRenderer`:
//! device, pipeline, uploaded scene and frame buffers) and called many times cheaply: a full
//! render is one call; a preview frame, a shard or a resumed render is another range or region.
//! Films of any split merge bit for bit (`Film::merge`).

mod cpu;
mod error;
#[cfg(feature = "gpu")]
mod gpu;
mod progress;
mod region;
mod rendered;
mod request;

pub use cpu::{CpuRenderer, MAX_THREADS};
pub use error::RenderError;
#[cfg(feature = "gpu")]
pub use gpu::GpuRenderer;
pub use progress::Progress;
pub use region::Region;
pub use rendered::Rendered;
pub use request::Request;

/// Either backend behind one call. (The GPU renderer, a few hundred bytes of handles, is
/// boxed so that the enum stays small.)
pub enum Renderer {
    Cpu(CpuRenderer),
    #[cfg(feature = "gpu")]
    Gpu(Box<GpuRenderer>),
}

impl Renderer {
    /// Renders `request`, reporting to `progress`; blocks until done or cancelled.
    pub fn render(
        &mut self,
        request: &Request,
        progress: &Progress,
    ) -> Result<Rendered, RenderError> {
        match self {
            Renderer::Cpu(cpu) => cpu.render(request, progress),
            #[cfg(feature = "gpu")]
            Renderer::Gpu(gpu) => pollster::block_on(gpu.render(request, progress)),
        }
    }

    /// Renders another camera or image size of the same scene from now on.
    pub fn set_view(
        &mut self,
        header: &crate::layout::SceneHeader,
        camera: &crate::layout::CameraRecord,
    ) {
        match self {
            Renderer::Cpu(cpu) => cpu.set_view(header, camera),
            #[cfg(feature = "gpu")]
            Renderer::Gpu(gpu) => gpu.set_view(header, camera),
        }
    }

    /// "CPU" or "GPU", for messages.
    pub fn backend(&self) -> &'static str {
        match self {
            Renderer::Cpu(_) => "CPU",
            #[cfg(feature = "gpu")]
            Renderer::Gpu(_) => "GPU",
        }
    }
}
