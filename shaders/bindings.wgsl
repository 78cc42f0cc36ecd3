// Every binding of the render pipeline, in one place. Group 0 is the scene (the `layout`
// buffers, read-only); group 1 is the frame (per-dispatch parameters and the accumulation).
// The record tables are textures read by records.wgsl's `load_*` through the `*_texel`
// functions below (src/gpu/records.rs). They are read-only storage textures, which a software
// adapter reads faster than sampled ones; on an adapter that binds fewer than six storage
// textures a stage, `gpu::shader::source` rewrites these lines to sampled textures read at
// mip level 0 (`TableAccess::Sampled`), line for line.

@group(0) @binding(0) var<uniform> header: SceneHeader;
@group(0) @binding(1) var<uniform> camera: CameraRecord;
@group(0) @binding(2) var primitives: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(3) var transforms: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(4) var materials: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(5) var lights: texture_storage_2d_array<rgba32uint, read>;
// The top-level BVH from node 0, then every mesh's bottom-level BVH.
@group(0) @binding(6) var bvh_nodes: texture_storage_2d_array<rgba32uint, read>;
// Variable-length data: the triangles and vertices of every mesh (src/layout/mesh.rs).
@group(0) @binding(7) var geometry: texture_storage_2d_array<rgba32uint, read>;
// The environment map and its sampling tables, RGBA32F read with textureLoad
// (src/layout/environment.rs); 1x1 zeros when the scene has none.
@group(0) @binding(8) var environment_map: texture_2d<f32>;
// The image textures' atlas: the images in bands of rows, rgba32float (src/layout/texels.rs).
@group(0) @binding(9) var texels: texture_2d<f32>;

// Texel `c` of layer `l` of each record table.
fn primitives_texel(c: vec2<u32>, l: u32) -> vec4<u32> { return textureLoad(primitives, c, l); }
fn transforms_texel(c: vec2<u32>, l: u32) -> vec4<u32> { return textureLoad(transforms, c, l); }
fn materials_texel(c: vec2<u32>, l: u32) -> vec4<u32> { return textureLoad(materials, c, l); }
fn lights_texel(c: vec2<u32>, l: u32) -> vec4<u32> { return textureLoad(lights, c, l); }
fn bvh_nodes_texel(c: vec2<u32>, l: u32) -> vec4<u32> { return textureLoad(bvh_nodes, c, l); }
fn geometry_texel(c: vec2<u32>, l: u32) -> vec4<u32> { return textureLoad(geometry, c, l); }
