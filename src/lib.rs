//! A path tracer for libconfig scene files: a WGSL megakernel on wgpu, and a CPU reference twin.
//!
//! The stages, each a plain function over plain data (see `ARCHITECTURE.md`):
//! `config` (libconfig text to a value tree with spans) → `scene` (a checked, typed scene) →
//! `layout` (structure-of-arrays `bytemuck` buffers and an `obvhs` BVH) → `cpu` | `gpu`
//! (renderers over the same buffers, behind the facade `render`) → `film` (fixed-point
//! accumulation, tone mapping, image files); `denoise` cleans a finished image with Intel Open
//! Image Denoise (feature `denoise`); `shard` splits a render into partial renders (sample
//! ranges, regions, frames) written as exact sums and merges them bit for bit. The `gpu` feature (on by default) brings the GPU renderer
//! and wgpu; without it the crate renders on the CPU and links no GPU code.

pub mod cli;
pub mod config;
pub mod cpu;
pub mod denoise;
pub mod film;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod layout;
#[cfg(feature = "gpu")]
pub mod live;
pub mod render;
pub mod scene;
#[cfg(feature = "gpu")]
pub mod serve;
pub mod shard;
#[cfg(feature = "gpu")]
pub mod view;
