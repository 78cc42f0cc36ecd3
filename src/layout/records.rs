//! The `#[repr(C)]` records of the flattened scene: exactly the bytes the GPU renderer uploads and
//! the CPU renderer reads. Every record has a WGSL twin of the same name in `shaders/types.wgsl`,
//! with the same size and field offsets (checked by a test through naga's layouter), and every
//! constant here has a WGSL twin of the same name and value.
//!
//! WGSL layout rules drive the shapes: a `vec3<f32>` has alignment 16 and size 12, so each
//! `[f32; 3]` here is followed by one 4-byte field, which mirrors WGSL's `vec3<f32>, f32` pair.
//! Records hold no `bool` (not host-shareable) and no `u64`.

use bytemuck::{Pod, Zeroable};

/// An index field that points nowhere (no transform, no light, no texture).
pub const NONE: u32 = 0xffff_ffff;

// Shape kinds, in `PrimitiveRecord::kind` bits 0..8.
pub const SHAPE_SPHERE: u32 = 0;
pub const SHAPE_PLANE: u32 = 1;
pub const SHAPE_CYLINDER: u32 = 2;
pub const SHAPE_LIMITED_CYLINDER: u32 = 3;
pub const SHAPE_CONE: u32 = 4;
pub const SHAPE_LIMITED_CONE: u32 = 5;
pub const SHAPE_CUBOID: u32 = 6;
pub const SHAPE_RECT: u32 = 7;
pub const SHAPE_TRIANGLE: u32 = 8;
/// An instance of a mesh: its triangles are in `geometry`, its bottom-level BVH in `bvh_nodes`.
pub const SHAPE_MESH: u32 = 9;
/// Mask of the shape kind in `PrimitiveRecord::kind`.
pub const SHAPE_KIND_MASK: u32 = 0xff;
/// `PrimitiveRecord::kind` flag: the front side is reversed (`FlipFace`).
pub const FLAG_FLIP_FACE: u32 = 0x100;
/// `PrimitiveRecord::kind` flag of a mesh instance: normals interpolated from the vertices'.
pub const FLAG_SMOOTH: u32 = 0x200;
/// `PrimitiveRecord::kind` flag of a mesh instance: texture coordinates from the vertices'.
pub const FLAG_UV: u32 = 0x400;
/// `PrimitiveRecord::kind` flag of a mesh instance: every triangle's vertex order is read
/// reversed (`flipWinding`), so its geometric and vertex normals are negated.
pub const FLAG_FLIP_WINDING: u32 = 0x800;

// Material kinds, in `MaterialRecord::kind`.
pub const MATERIAL_LAMBERTIAN: u32 = 0;
pub const MATERIAL_METAL: u32 = 1;
pub const MATERIAL_DIELECTRIC: u32 = 2;
pub const MATERIAL_DIFFUSE_LIGHT: u32 = 3;
/// An index-matched boundary of a medium: a ray passes straight through it, into the medium
/// `MaterialRecord::medium` when it arrives on the front (outer) side, out to the fog when on
/// the back side. It neither reflects nor blocks shadow rays.
pub const MATERIAL_INTERFACE: u32 = 4;
/// Not a surface's material: a homogeneous medium, referred to by another record's `medium`
/// or by `SceneHeader::fog`. `even` is its scattering albedo (`texture` TEXTURE_SOLID),
/// `param` its density σ_t per scene unit, `scale` its Henyey–Greenstein asymmetry g.
pub const MATERIAL_MEDIUM: u32 = 5;

// Texture kinds, in `MaterialRecord::texture`.
pub const TEXTURE_SOLID: u32 = 0;
/// The book's checker, in world space.
pub const TEXTURE_CHECKER: u32 = 1;
/// A checker in texture space: `floor(u/scale) + floor(v/scale)`.
pub const TEXTURE_CHECKER_UV: u32 = 2;
/// An image: the band of the texture atlas from row `image`, bilinearly filtered.
pub const TEXTURE_IMAGE: u32 = 3;
/// The book's Perlin marble, its tables at `geometry[image..]` (`layout::noise`).
pub const TEXTURE_NOISE: u32 = 4;

// Wrap modes of an image texture, in `MaterialRecord::wrap`.
pub const WRAP_REPEAT: u32 = 0;
pub const WRAP_CLAMP: u32 = 1;
/// NOISE: the pattern, in `MaterialRecord::wrap`.
pub const NOISE_MARBLE: u32 = 0;
pub const NOISE_SMOOTH: u32 = 1;
pub const NOISE_TURBULENCE: u32 = 2;

/// The entries of each Perlin table (`layout::noise`).
pub const NOISE_POINTS: u32 = 256;

/// The side of a plane's texture tile, in scene units: a plane's (u, v) is its two in-plane
/// coordinates over this, less their floor.
pub const PLANE_TILE: f32 = 1.0;

// Light kinds, in `LightRecord::kind`.
/// A parallelogram `p + s·e1 + t·e2`, s, t in [0, 1]: a rectangle or a cuboid face.
pub const LIGHT_PARALLELOGRAM: u32 = 0;
/// A triangle `p + s·e1 + t·e2`, s, t ≥ 0, s + t ≤ 1.
pub const LIGHT_TRIANGLE: u32 = 1;
/// A sphere of centre `p` and radius `radius`, sampled by the solid angle it subtends.
pub const LIGHT_SPHERE: u32 = 2;
/// A point light at `p` of radiant intensity `emission` (W/sr).
pub const LIGHT_POINT: u32 = 3;
/// A directional light travelling along `e1` (unit) with irradiance `emission`.
pub const LIGHT_DIRECTIONAL: u32 = 4;
/// The environment map (`layout::environment`): `p`, `e1`, `e2` are the rows of the rotation
/// from world space into the map's frame, `radius_or_area` is 1 / Σ luminance × solid angle.
pub const LIGHT_ENVIRONMENT: u32 = 5;

/// Scene-wide values: image size, sample settings, counts, background. A WGSL uniform.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct SceneHeader {
    /// Radiance of a ray that escapes the scene (`lights.ambient`), linear RGB.
    pub ambient: [f32; 3],
    /// Number of `primitives`; the first `bounded_count` are the BVH's leaves, in BVH order.
    pub primitive_count: u32,
    pub bounded_count: u32,
    /// Number of `lights`; 0 means no next-event estimation.
    pub light_count: u32,
    /// Number of `bvh_nodes`; 0 when no primitive is bounded.
    pub node_count: u32,
    /// Image size in pixels.
    pub width: u32,
    pub height: u32,
    /// Samples per pixel requested for the whole render.
    pub samples: u32,
    /// Longest path in bounces.
    pub max_depth: u32,
    /// Seed of the random numbers.
    pub seed: u32,
    /// The environment map's size in texels (`layout::environment`; its texture is taller, for
    /// the sampling tables); 0 × 0 when the scene has none.
    pub env_width: u32,
    pub env_height: u32,
    /// The environment's entry in `lights` (`LIGHT_ENVIRONMENT`), when `env_width` > 0.
    pub env_light: u32,
    pub _pad_env: u32,
    /// The medium outside every boundary, where the camera is (`lights.fog`): an index into
    /// `materials` of a MATERIAL_MEDIUM record, or NONE for vacuum.
    pub fog: u32,
    /// Number of MATERIAL_MEDIUM records: 0 when the scene has no medium, and shadow rays are
    /// plain any-hit queries; otherwise they are followed through index-matched boundaries and
    /// attenuated by each medium they cross.
    pub media: u32,
    pub _pad_media: [u32; 2],
}

/// The thin-lens camera, precomputed as in "Ray Tracing in One Weekend" but relative to its
/// origin: a primary ray for film coordinates (s, t) in [0, 1]² (s rightward, t upward) starts
/// at `origin + lens` with `lens = lens_radius·(u·dx + v·dy)` for a point (dx, dy) on the unit
/// disc, and its direction is `to_lower_left + s·horizontal + t·vertical - lens`. No camera-ray
/// direction is ever the difference of two world positions, so it keeps its precision however
/// far the camera is from the origin. A WGSL uniform.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct CameraRecord {
    pub origin: [f32; 3],
    /// Half the aperture.
    pub lens_radius: f32,
    /// From `origin` to the lower-left corner of the viewport on the focus plane.
    pub to_lower_left: [f32; 3],
    pub _pad0: f32,
    pub horizontal: [f32; 3],
    pub _pad1: f32,
    pub vertical: [f32; 3],
    pub _pad2: f32,
    /// Unit camera right.
    pub u: [f32; 3],
    pub _pad3: f32,
    /// Unit camera up.
    pub v: [f32; 3],
    pub _pad4: f32,
    /// The shutter interval `[shutter_open, shutter_close]` (`camera.shutter`): each camera
    /// path's time is `shutter_open + (shutter_close - shutter_open)·u`, u uniform in [0, 1)
    /// (`DIM_TIME`), and every ray of the path carries it.
    pub shutter_open: f32,
    pub shutter_close: f32,
    pub _pad5: [f32; 2],
}

/// One primitive. Its shape parameters, in object space unless said otherwise, are packed in
/// `data` by kind:
/// - SPHERE: `data[0]` = (centre.xyz, radius)
/// - PLANE: `data[0]` = (axis index 0/1/2 for X/Y/Z, position, 0, 0)
/// - CYLINDER: `data[0]` = (centre.xyz, radius)
/// - LIMITED_CYLINDER, CONE, LIMITED_CONE: `data[0]` = (centre.xyz, radius), `data[1].x` = height
/// - CUBOID: `data[0].xyz` = min corner, `data[1].xyz` = max corner
/// - RECT: `data[0]` = (u0, u1, v0, v1), `data[1]` = (k, normal axis index 0/1/2, 0, 0)
/// - TRIANGLE: `data[0..3].xyz` = vertices a, b, c in world space (`transform` is NONE)
/// - MESH: `data[0]` holds four `u32` as their bits (`f32::from_bits`, WGSL `bitcast`): the
///   index in `bvh_nodes` of the mesh's BVH root, the index in `geometry` of its first
///   triangle record and of its first vertex record, and its triangle count (see
///   `layout::mesh`); `material` applies to every triangle
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct PrimitiveRecord {
    /// Shape kind in bits 0..8 (`SHAPE_*`), `FLAG_FLIP_FACE` in bit 8, and for a mesh
    /// `FLAG_SMOOTH`, `FLAG_UV` and `FLAG_FLIP_WINDING` in bits 9..12.
    pub kind: u32,
    /// Index into `materials`.
    pub material: u32,
    /// Index into `transforms`, or NONE when object space is world space.
    pub transform: u32,
    /// Index into `lights` of this primitive's emitter (a cuboid's first face; faces follow in
    /// the order -X, +X, -Y, +Y, -Z, +Z), or NONE when it is not in the light table.
    pub light: u32,
    pub data: [[f32; 4]; 3],
}

/// An affine transform and its inverse, as the top three rows of 4×4 matrices (row-major):
/// `p' = (row0·(p, 1), row1·(p, 1), row2·(p, 1))`, and a linear motion appended to it. Normals
/// go to world space by the transpose of `object_from_world`'s 3×3 part (a translation leaves
/// them as they are).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct TransformRecord {
    pub object_from_world: [[f32; 4]; 3],
    pub world_from_object: [[f32; 4]; 3],
    /// Linear motion: at time `t` the object is `world_from_object` followed by the
    /// translation `t·velocity` (world units per unit of time). Zero when still.
    pub velocity: [f32; 3],
    /// 1 when the object moves (`velocity` is not zero), else 0: a still object's rays take
    /// the path they took before motion existed, bit for bit.
    pub moving: u32,
}

/// One material, with its texture (the albedo, or the emitted radiance for DIFFUSE_LIGHT)
/// folded in: SOLID is `even` everywhere; CHECKER is `even` where `floor(x/scale) +
/// floor(y/scale) + floor(z/scale)` of the world-space point is even, `odd` elsewhere;
/// CHECKER_UV the same of `floor(u/scale) + floor(v/scale)`; IMAGE is `even` times the
/// filtered texel of the atlas band from row `image` at `uv·uv_scale + uv_offset`; NOISE is `even` times the
/// marble of frequency `scale`, its tables in `geometry` from record `image`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialRecord {
    pub even: [f32; 3],
    /// `MATERIAL_*`.
    pub kind: u32,
    pub odd: [f32; 3],
    /// METAL: fuzz; DIELECTRIC: refractive index; otherwise 0.
    pub param: f32,
    /// `TEXTURE_*`; NONE for DIELECTRIC, which has no colour.
    pub texture: u32,
    /// CHECKER: the side of a cell, in scene units (CHECKER_UV: in texture units); NOISE: the
    /// marble's frequency; otherwise 1.
    pub scale: f32,
    pub _pad: [u32; 2],
    /// IMAGE: the texture coordinates' scale and offset; (1, 1) and (0, 0) otherwise.
    pub uv_scale: [f32; 2],
    pub uv_offset: [f32; 2],
    /// IMAGE: the first row of its band of the texture atlas (`Texels`); NOISE: the first record
    /// of its tables in `geometry`.
    pub image: u32,
    /// IMAGE: the image's size in texels (the band's top-left corner); 0 otherwise.
    pub width: u32,
    pub height: u32,
    /// IMAGE: `WRAP_*`; NOISE: `NOISE_*`, the pattern.
    pub wrap: u32,
    /// DIELECTRIC, INTERFACE: the MATERIAL_MEDIUM record that fills the primitive's inside
    /// (the side its normals point away from), or NONE (clear glass); NONE for the others.
    pub medium: u32,
    /// MEDIUM: the Henyey–Greenstein asymmetry g (its albedo is the texture's colour).
    pub g: f32,
    pub _pad_medium: [u32; 2],
}

/// One entry of the light table, chosen for next-event estimation with probability `pmf`
/// through the alias method: draw i uniformly, keep it when a second uniform number is below
/// `alias_prob`, else take `alias_index`. World space throughout.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct LightRecord {
    /// `LIGHT_*`.
    pub kind: u32,
    /// The emitting primitive (index into `primitives`) for area lights, NONE for delta lights.
    /// Its material gives the emitted radiance.
    pub primitive: u32,
    pub alias_index: u32,
    pub alias_prob: f32,
    /// Corner, triangle vertex a, sphere centre or point position.
    pub p: [f32; 3],
    /// SPHERE: radius; PARALLELOGRAM, TRIANGLE: area; ENVIRONMENT: 1 / Σ luminance × solid
    /// angle of the map's texels; otherwise 0.
    pub radius_or_area: f32,
    /// First edge, or the unit travel direction of a DIRECTIONAL light. For area lights
    /// `e1 × e2` points to the emitting (front) side.
    pub e1: [f32; 3],
    /// Probability of choosing this light.
    pub pmf: f32,
    /// Second edge.
    pub e2: [f32; 3],
    /// TRIANGLE: a bound, per coordinate, of how far the record's points may lie from the
    /// surface the renderers intersect, beyond the rounding of sampling them: for a mesh
    /// triangle, the rounding of the instance's transform that placed its vertices in world
    /// space (the intersection sees the object-space triangle); 0 otherwise.
    pub point_err: f32,
    /// POINT: intensity (W/sr); DIRECTIONAL: irradiance (W/m²); both already scaled by
    /// `lights.diffuse`. Zero for area lights.
    pub emission: [f32; 3],
    pub _pad1: f32,
}

/// A node of `obvhs`'s compressed wide BVH (CWBVH, Ylitie et al. 2017): 80 bytes, uploaded as is.
/// Its WGSL twin reads the byte fields as packed `u32`s.
pub use obvhs::cwbvh::node::CwBvhNode;
