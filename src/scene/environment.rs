//! The environment light (`lights.environment`): an equirectangular image of the radiance
//! arriving from every direction, rotated about the up axis and scaled.
//!
//! The mapping is Mitsuba 3's `envmap`: a unit direction `d` in the map's own frame (world
//! space turned by `-rotate` about +Y) has `u = atan2(d.x, -d.z) / 2π` (wrapped into [0, 1))
//! and `v = acos(d.y) / π`; texel column `⌊u·width⌋`, row `⌊v·height⌋` (row 0 at the top, +Y).
//! So the image's left edge looks along -Z, a quarter across along +X, its centre column along
//! +Z, three quarters across along -X; the radiance is constant over each texel.

use glam::Vec3;
use std::fmt;
use std::sync::Arc;

/// The widest environment image accepted, in texels (WebGPU's default texture limit).
pub const MAX_ENVIRONMENT_WIDTH: u32 = 8192;
/// The tallest environment image accepted, in texels (the map and its sampling tables take
/// `height + 2` rows of the texture at most).
pub const MAX_ENVIRONMENT_HEIGHT: u32 = 4096;
/// The largest environment image file read, in bytes.
pub const MAX_ENVIRONMENT_BYTES: usize = 1 << 30;

/// A decoded environment image: linear RGB radiance, row-major, row 0 at the top.
#[derive(Clone, PartialEq)]
pub struct EnvironmentImage {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec3>,
}

impl EnvironmentImage {
    /// The texel of column `x`, row `y`.
    pub fn texel(&self, x: u32, y: u32) -> Vec3 {
        self.texels[(y * self.width + x) as usize]
    }
}

impl fmt::Debug for EnvironmentImage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "EnvironmentImage({}x{})", self.width, self.height)
    }
}

/// The `environment` light.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// The image file's display name, as the resolver named it.
    pub file: String,
    pub image: Arc<EnvironmentImage>,
    /// Rotation about +Y in degrees (right-handed: counter-clockwise seen from above), applied
    /// to the map as Mitsuba's `to_world = rotate(+Y, r)`: the image's left edge, seen along -Z
    /// with `rotate = 0`, is seen along `(-sin r, 0, -cos r)`.
    pub rotate_degrees: f32,
    /// Factor on every texel (a number or an RGB triple, ≥ 0; default 1).
    pub intensity: Vec3,
}
