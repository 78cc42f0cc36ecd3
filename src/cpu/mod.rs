//! The CPU reference renderer over `layout`'s buffers, parallel over tiles. It never links
//! wgpu: everything here is plain Rust over the same records the shaders read.

pub mod render;
