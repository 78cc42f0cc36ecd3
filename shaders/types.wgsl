// The WGSL twins of `src/layout/records.rs`: the same records, field for field, and the same
// constants. A test compares sizes, offsets and constant values through naga.

const NONE: u32 = 0xffffffffu;

const SHAPE_SPHERE: u32 = 0u;
const SHAPE_PLANE: u32 = 1u;
const SHAPE_CYLINDER: u32 = 2u;
const SHAPE_LIMITED_CYLINDER: u32 = 3u;
const SHAPE_CONE: u32 = 4u;
const SHAPE_LIMITED_CONE: u32 = 5u;
const SHAPE_CUBOID: u32 = 6u;
const SHAPE_RECT: u32 = 7u;
const SHAPE_TRIANGLE: u32 = 8u;
const SHAPE_MESH: u32 = 9u;
const SHAPE_KIND_MASK: u32 = 0xffu;
const FLAG_FLIP_FACE: u32 = 0x100u;
const FLAG_SMOOTH: u32 = 0x200u;
const FLAG_UV: u32 = 0x400u;
const FLAG_FLIP_WINDING: u32 = 0x800u;

const MATERIAL_LAMBERTIAN: u32 = 0u;
const MATERIAL_METAL: u32 = 1u;
const MATERIAL_DIELECTRIC: u32 = 2u;
const MATERIAL_DIFFUSE_LIGHT: u32 = 3u;
const MATERIAL_INTERFACE: u32 = 4u;  // an index-matched boundary of a medium
const MATERIAL_MEDIUM: u32 = 5u;     // a medium: even = albedo, param = density, scale = g

const TEXTURE_SOLID: u32 = 0u;
const TEXTURE_CHECKER: u32 = 1u;
const TEXTURE_CHECKER_UV: u32 = 2u;
const TEXTURE_IMAGE: u32 = 3u;
const TEXTURE_NOISE: u32 = 4u;
const WRAP_REPEAT: u32 = 0u;
const WRAP_CLAMP: u32 = 1u;
const NOISE_MARBLE: u32 = 0u;
const NOISE_SMOOTH: u32 = 1u;
const NOISE_TURBULENCE: u32 = 2u;
const NOISE_POINTS: u32 = 256u;
const PLANE_TILE: f32 = 1.0;

const LIGHT_PARALLELOGRAM: u32 = 0u;
const LIGHT_TRIANGLE: u32 = 1u;
const LIGHT_SPHERE: u32 = 2u;
const LIGHT_POINT: u32 = 3u;
const LIGHT_DIRECTIONAL: u32 = 4u;
const LIGHT_ENVIRONMENT: u32 = 5u;

struct SceneHeader {
    ambient: vec3<f32>,
    primitive_count: u32,
    bounded_count: u32,
    light_count: u32,
    node_count: u32,
    width: u32,
    height: u32,
    samples: u32,
    max_depth: u32,
    seed: u32,
    env_width: u32,     // the environment map's size in texels; 0 x 0: none
    env_height: u32,
    env_light: u32,     // its entry in `lights`
    _pad_env: u32,
    fog: u32,           // the MATERIAL_MEDIUM record outside every boundary, or NONE
    media: u32,         // number of MATERIAL_MEDIUM records
    _pad_media: vec2<u32>,
}

struct CameraRecord {
    origin: vec3<f32>,
    lens_radius: f32,
    to_lower_left: vec3<f32>,   // from `origin` to the viewport's lower-left corner
    _pad0: f32,
    horizontal: vec3<f32>,
    _pad1: f32,
    vertical: vec3<f32>,
    _pad2: f32,
    u: vec3<f32>,
    _pad3: f32,
    v: vec3<f32>,
    _pad4: f32,
    shutter_open: f32,      // a path's time is shutter_open + (shutter_close - shutter_open) u
    shutter_close: f32,
    _pad5: vec2<f32>,
}

struct PrimitiveRecord {
    kind: u32,          // SHAPE_* in bits 0..8, FLAG_* in bits 8..12
    material: u32,
    transform: u32,     // NONE: object space is world space
    light: u32,         // NONE: not in the light table
    data: array<vec4<f32>, 3>,
}

struct TransformRecord {
    object_from_world: array<vec4<f32>, 3>,   // rows of a 3x4 matrix
    world_from_object: array<vec4<f32>, 3>,
    velocity: vec3<f32>,    // at time t, world_from_object then a move by t * velocity
    moving: u32,            // 1 when velocity is not zero
}

// A material with its texture folded in (the albedo, or the emitted radiance).
struct MaterialRecord {
    even: vec3<f32>,
    kind: u32,
    odd: vec3<f32>,
    param: f32,         // METAL: fuzz; DIELECTRIC: refractive index
    texture: u32,       // TEXTURE_*; NONE for DIELECTRIC
    scale: f32,         // CHECKER: cell side; NOISE: frequency
    _pad: vec2<u32>,
    uv_scale: vec2<f32>,  // IMAGE: texture coordinates' scale and offset
    uv_offset: vec2<f32>,
    image: u32,         // IMAGE: first row of its atlas band; NOISE: first geometry record of its tables
    width: u32,         // IMAGE: size in texels
    height: u32,
    wrap: u32,          // IMAGE: WRAP_*; NOISE: NOISE_*, the pattern
    medium: u32,        // DIELECTRIC, INTERFACE: the medium inside, or NONE
    g: f32,             // MEDIUM: Henyey-Greenstein g (its albedo is the texture's colour)
    _pad_medium: vec2<u32>,
}

struct LightRecord {
    kind: u32,
    primitive: u32,
    alias_index: u32,   // `alias` in records.rs: WGSL reserves the word `alias`
    alias_prob: f32,
    p: vec3<f32>,
    radius_or_area: f32,
    e1: vec3<f32>,
    pmf: f32,
    e2: vec3<f32>,
    point_err: f32,
    emission: vec3<f32>,
    _pad1: f32,
}

// obvhs's CwBvhNode (80 bytes). Byte fields are packed little-endian into u32 lanes:
// e_imask: e[0] | e[1] << 8 | e[2] << 16 | imask << 24;
// child_meta, child_min_x, ... : bytes 0..4 in .x, bytes 4..8 in .y (child i in byte i).
struct CwBvhNode {
    p: vec3<f32>,
    e_imask: u32,
    child_base_idx: u32,
    primitive_base_idx: u32,
    child_meta: vec2<u32>,
    child_min_x: vec2<u32>,
    child_max_x: vec2<u32>,
    child_min_y: vec2<u32>,
    child_max_y: vec2<u32>,
    child_min_z: vec2<u32>,
    child_max_z: vec2<u32>,
}
