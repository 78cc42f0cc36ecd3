//! The GPU renderer's parts: the megakernel of `shaders/*.wgsl` over the `layout` buffers, on
//! wgpu (the `gpu` feature). Async at its core and free of threads (a browser build is to
//! follow); callers block with `pollster::block_on` at the edge. Work functions take
//! `&Device, &Queue` so tests can bring their own. The facade over these parts is
//! `crate::render::GpuRenderer`. It knows nothing of scene-file syntax.
//!
//! - `adapter`: the instance, the adapters, and which one to use.
//! - `device`: limits, the device, error scopes and health watchers.
//! - `upload`: the scene's buffers on the device; `records`: its record tables as textures.
//! - `shader` / `source_map`: the assembled WGSL and the map back to its files.
//! - `pipeline`: bind group layouts and the compute pipeline.
//! - `frame`: the frame bindings (parameters, accumulation records, readback buffer).
//! - `plan`: the cut of a request into bands, passes and bounded dispatches; `loops`: the
//!   kernel's loop iterations per sample, bounded for adapters that cap them.
//! - `dispatch`: the loop that runs a plan; `stream`: its submissions in flight; `pace`: the
//!   measured time per path that sizes dispatches; `timer`: the device's time of a submission
//!   from timestamp queries; `readback`: records back into a `Film`.
//! - `error`: `GpuError`.

pub mod adapter;
pub mod device;
pub mod dispatch;
pub mod error;
pub mod frame;
pub mod loops;
pub mod pace;
pub mod pipeline;
pub mod plan;
pub mod readback;
pub mod records;
pub mod shader;
pub mod source_map;
pub mod specialise;
pub mod stream;
pub mod texels;
pub mod timer;
pub mod upload;

pub use device::Gpu;
pub use error::{no_adapter_message, GpuError};
pub use plan::{Budget, DEFAULT_ACCUMULATION_BYTES};
