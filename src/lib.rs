//! A path tracer for libconfig scene files: a WGSL megakernel on wgpu, and a CPU reference twin.
//!
//! The stages, each a plain function over plain data (see `ARCHITECTURE.md`):
//! `config` (libconfig text to a value tree with spans) → `scene` (a checked, typed scene) →
//! `layout` (structure-of-arrays `bytemuck` buffers and an `obvhs` BVH) → `cpu` | `gpu`
//! (renderers over the same buffers) → `film` (accumulation, tone mapping, image files); `denoise` cleans a finished image with Intel Open
//! Image Denoise (cargo feature `denoise`).

pub mod cli;
pub mod config;
pub mod cpu;
pub mod denoise;
pub mod film;
pub mod gpu;
pub mod layout;
pub mod scene;
