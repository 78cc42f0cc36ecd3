//! The GPU renderer: the megakernel of `shaders/*.wgsl` over the `layout` buffers, on wgpu. Async
//! at its core and free of threads (a browser build is to follow); callers block with
//! `pollster::block_on` at the edge. Work functions take `&Device, &Queue` so tests can bring
//! their own. It knows nothing of scene-file syntax.
//!
//! - `adapter`: the instance, the adapters, and which one to use.
//! - `device`: limits, the device, error scopes and health watchers.
//! - `upload`: the scene's buffers on the device.
//! - `shader` / `source_map`: the assembled WGSL and the map back to its files.
//! - `pipeline`: bind group layouts and the compute pipeline.
//! - `dispatch`: bounded progressive dispatches and readback into a `Film`.
//! - `error`: `GpuError`.

pub mod adapter;
pub mod device;
pub mod dispatch;
pub mod error;
pub mod pipeline;
pub mod shader;
pub mod source_map;
pub mod upload;

pub use dispatch::{
    RenderOptions, Rendered, DEFAULT_ACCUMULATION_BYTES, DEFAULT_PATHS_PER_DISPATCH,
};
pub use error::{no_adapter_message, GpuError};

use crate::layout::SceneBuffers;

/// Uploads `scene`, builds the pipeline and renders `options.samples` of it on `device`. (The
/// steps are public for callers that time them: `std::time` is not available in a browser.)
pub async fn render(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scene: &SceneBuffers,
    options: &RenderOptions<'_>,
) -> Result<Rendered, GpuError> {
    let uploaded = upload::upload(device, scene)?;
    let pipeline = pipeline::create(device).await?;
    let scene_group = pipeline::scene_bind_group(device, &pipeline, &uploaded);
    dispatch::render(
        device,
        queue,
        &pipeline,
        &scene_group,
        &scene.header,
        options,
    )
    .await
}
