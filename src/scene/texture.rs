//! Textures: a colour as a function of the surface point.

use glam::Vec3;

/// A colour source, looked up once per shading point. Colours are linear RGB.
#[derive(Debug, Clone, PartialEq)]
pub enum Texture {
    /// One colour everywhere (`solidColor`, or a bare `color` / `albedo`).
    Solid(Vec3),
    /// A 3D checkerboard (`checker`): `even` where `floor(x/scale) + floor(y/scale) +
    /// floor(z/scale)` of the world-space hit point is even, `odd` elsewhere; `scale` > 0.
    Checker { even: Vec3, odd: Vec3, scale: f32 },
}
