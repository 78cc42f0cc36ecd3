//! The CPU reference renderer over `layout`'s buffers: the path tracer, one pixel sample at a
//! time (`trace_sample`), written as the twin of the WGSL shaders (`shaders/{rng,camera,bvh,
//! shapes,materials,lights,integrator}.wgsl`): the same buffers, random numbers and formulas in
//! the same order, in f32. `render` drives it over tiles on every core (the twin of the
//! kernel's entry point, `shaders/render.wgsl`). Nothing here uses wgpu; a build without the
//! `gpu` feature links none.

pub mod bvh;
pub mod camera;
pub mod environment;
pub mod features;
pub mod filter;
pub mod integrator;
pub mod intersect;
pub mod lights;
pub mod material;
pub mod medium;
pub mod mesh;
pub mod noise;
pub mod ray;
pub mod render;
pub mod rng;
pub mod sample;
pub mod sampling;
pub mod shapes;
pub mod texture;
pub mod transform;
pub mod trig;
pub mod uv;

pub use features::Features;
pub use integrator::trace_sample;
pub use sample::Sample;
