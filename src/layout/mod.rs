//! The flattened scene: structure-of-arrays buffers of `bytemuck::Pod` records (`records`), the
//! `obvhs` CWBVH over the world-space bounds of every bounded primitive, and the light table for
//! next-event estimation. Both renderers read exactly these buffers; `layout` knows nothing of
//! where they will run, nor of scene-file syntax.
//!
//! `flatten` is the entry point; the other modules each hold one step of it.

pub mod alias;
pub mod bvh;
pub mod camera;
pub mod environment;
mod error;
mod flatten;
pub mod instance;
pub mod light_table;
pub mod material;
pub mod mesh;
pub mod noise;
pub mod primitive;
pub mod records;
mod sah;
pub mod sources;
pub mod texels;
pub mod transform;
pub mod variant;

pub use environment::EnvironmentTexture;
pub use error::LayoutError;
pub use flatten::flatten;
pub use records::*;
pub use texels::Texels;

/// The whole flattened scene. Buffers are never empty when uploaded: the GPU side pads an empty
/// one with a single zeroed record, and counts come from `header`.
#[derive(Debug, Clone, Default)]
pub struct SceneBuffers {
    pub header: SceneHeader,
    pub camera: CameraRecord,
    /// Bounded primitives first, in the BVH's `primitive_indices` order (so a leaf's index is an
    /// index here), then the unbounded ones (planes, infinite cylinders and cones).
    pub primitives: Vec<PrimitiveRecord>,
    pub transforms: Vec<TransformRecord>,
    /// One per material, its texture folded in.
    pub materials: Vec<MaterialRecord>,
    pub lights: Vec<LightRecord>,
    /// The top-level BVH (over the bounded primitives) from index 0, then every mesh's
    /// bottom-level BVH.
    pub bvh_nodes: Vec<CwBvhNode>,
    /// Variable-length data: the triangles and vertices of every mesh (`mesh`).
    pub geometry: Vec<[f32; 4]>,
    /// The environment map and its sampling tables (`environment`); empty without one.
    pub environment: EnvironmentTexture,
    /// The image textures' texels (group 0 binding 9 on the GPU).
    pub texels: Texels,
    /// Levels of the deepest tree in `bvh_nodes` (the top level's or a mesh's) from its root to
    /// its deepest node (the root alone is 1; 0 without nodes). A traversal holds at most
    /// `bvh_depth - 1` stack entries; both renderers walk with `bvh::stack_entries(bvh_depth)`
    /// of them. `flatten` never makes a tree deeper than `bvh::MAX_BVH_DEPTH`, so
    /// `bvh::BVH_STACK_SIZE` entries always suffice.
    pub bvh_depth: u32,
}
