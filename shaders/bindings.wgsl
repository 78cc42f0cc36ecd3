// Every binding of the render pipeline, in one place. Group 0 is the scene (the `layout`
// buffers, read-only); group 1 is the frame (per-dispatch parameters and the accumulation).
// The record tables are textures read by records.wgsl's `load_*` (src/gpu/records.rs).

@group(0) @binding(0) var<uniform> header: SceneHeader;
@group(0) @binding(1) var<uniform> camera: CameraRecord;
@group(0) @binding(2) var primitives: texture_2d_array<u32>;
@group(0) @binding(3) var transforms: texture_2d_array<u32>;
@group(0) @binding(4) var materials: texture_2d_array<u32>;
@group(0) @binding(5) var lights: texture_2d_array<u32>;
// The top-level BVH from node 0, then every mesh's bottom-level BVH.
@group(0) @binding(6) var bvh_nodes: texture_2d_array<u32>;
// Variable-length data: the triangles and vertices of every mesh (src/layout/mesh.rs).
@group(0) @binding(7) var geometry: texture_2d_array<u32>;
// The environment map and its sampling tables, RGBA32F read with textureLoad
// (src/layout/environment.rs); 1x1 zeros when the scene has none.
@group(0) @binding(8) var environment_map: texture_2d<f32>;
// The image textures' atlas: the images in bands of rows, rgba32float (src/layout/texels.rs).
@group(0) @binding(9) var texels: texture_2d<f32>;
