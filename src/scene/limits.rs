//! The largest values a scene may ask for, shared by the scene loader (which reports a value
//! beyond them with its location) and by the command line's overrides (`--spp`, `--width`,
//! `--height`), which must obey the same bounds. Each is chosen so that no later stage can
//! overflow, run without bound or fail to allocate for a reason the scene file does not show.

/// The largest image side, in pixels. A 16384 × 16384 image is 2^28 pixels: its film of
/// fixed-point sums (three 64-bit channels and the counts per pixel) is already several GB,
/// and GPUs cap a texture side or a dispatch grid near this size. A larger number is far more
/// likely a typing mistake than a render that could be held in memory.
pub const MAX_RESOLUTION: u32 = 16384;

/// The most samples per pixel: 2^20 = 1,048,576. The film sums each sample in 64-bit fixed
/// point with 24 fraction bits, so a pixel holds 2^40 in radiance before its sum saturates:
/// with 2^20 samples, a mean radiance up to 2^20 (far brighter than any emitter seen
/// directly in a normal scene) stays exact. It also keeps the rays of one pixel countable in
/// 32 bits with the longest paths (`MAX_DEPTH`): 2^20 samples × (2 · 1024 + 1) rays < 2^32.
pub const MAX_SAMPLES: u32 = 1 << 20;

/// The longest path, in bounces: 1024. Russian roulette ends almost every path long before
/// (a survival probability of at most 0.95 leaves 0.95^1024 ≈ 10^-23 of them by then), so
/// this bounds the worst case of one GPU invocation, not the image; with `MAX_SAMPLES` it keeps
/// a pixel's ray count within 32 bits, and it keeps every bounce's random-number counters
/// (32 dimensions per bounce) far from wrapping.
pub const MAX_DEPTH: u32 = 1024;

/// The farthest from the origin, in scene units, that any point of a shape, light or camera
/// may lie. Beyond it, the squares and sums later stages compute (bounding boxes, their
/// surface areas, ray distances) would overflow 32-bit floats; no real scene comes near it.
pub const MAX_COORDINATE: f32 = 1e18;

/// The most frames an animation may have: 2^20 = 1,048,576, twelve hours at 24 frames a
/// second. The loader checks the camera of every frame, so this bounds its work; a larger
/// number is more likely a typing mistake than an animation.
pub const MAX_FRAMES: u32 = 1 << 20;

/// The largest side of an image texture, in texels: 8192, WebGPU's default
/// `maxTextureDimension2D`, so that any adapter the browser page may run on holds it.
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// The most bytes of decoded texels all image textures of a scene may take together, in the
/// renderers' form (four f32 a texel, each image padded to the largest width and height): 1 GiB.
/// It bounds what decoding may allocate, before the device's own limits are asked.
pub const MAX_TEXEL_BYTES: u64 = 1 << 30;

/// The most rows the texture atlas may have, every image's band together (each band as tall as
/// the tallest image): 8192, WebGPU's default `maxTextureDimension2D`.
pub const MAX_ATLAS_ROWS: u64 = 8192;

/// The largest image file read, in bytes (256 MiB).
pub const MAX_IMAGE_FILE_BYTES: usize = 1 << 28;

/// The farthest a shutter time may lie from 0. With `MAX_SPEED` an object moves at most
/// `MAX_COORDINATE` while the shutter is open, so that no moving point's coordinates overflow
/// where a still one's would not.
pub const MAX_TIME: f32 = 1e6;

/// The largest component of an object's `velocity`, in scene units per unit of time (see
/// `MAX_TIME`).
pub const MAX_SPEED: f32 = 1e12;
