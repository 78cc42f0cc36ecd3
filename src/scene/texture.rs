//! Textures: a colour as a function of the surface point or of its texture coordinates.

use glam::{Vec2, Vec3};

/// A colour source, looked up once per shading point. Colours are linear RGB.
#[derive(Debug, Clone, PartialEq)]
pub enum Texture {
    /// One colour everywhere (`solidColor`, or a bare `color` / `albedo`).
    Solid(Vec3),
    /// A checkerboard (`checker`), `even` on the cells whose index sum is even, `odd` elsewhere;
    /// `scale` > 0 is the side of a cell. In world space (`space = "world"`, the book's):
    /// the cells of `floor(x/scale) + floor(y/scale) + floor(z/scale)` of the hit point; in
    /// texture space (`space = "uv"`): those of `floor(u/scale) + floor(v/scale)`.
    Checker {
        even: Vec3,
        odd: Vec3,
        scale: f32,
        space: CheckerSpace,
    },
    /// An image file (`image`), `factor` times the image's bilinearly filtered linear colour at
    /// the texture coordinates `uv·scale + offset`, wrapped as `wrap` says.
    Image {
        image: ImageId,
        factor: Vec3,
        wrap: Wrap,
        scale: Vec2,
        offset: Vec2,
    },
    /// The book's Perlin noise (`noise`) at the world-space point p, in one of its three
    /// patterns: `color` times 0.5·(1 + noise(scale·p)), turb(scale·p) (7 octaves), or the
    /// marble 0.5·(1 + sin(scale·z + 10·turb(p))).
    Noise {
        color: Vec3,
        scale: f32,
        pattern: NoisePattern,
    },
}

/// The pattern of a `noise` texture, as the book's three steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoisePattern {
    /// Smoothed Perlin noise, 0.5·(1 + noise(scale·p)).
    Smooth,
    /// Turbulence, turb(scale·p): the sum of 7 octaves, absolute.
    Turbulence,
    /// Marble, 0.5·(1 + sin(scale·z + 10·turb(p))) (the default, the book's last).
    Marble,
}

/// Where a checker's cells are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckerSpace {
    World,
    Uv,
}

/// What an image texture shows outside [0, 1]² of its coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wrap {
    /// The image tiles the plane.
    Repeat,
    /// The edge texels extend outward.
    Clamp,
}

/// Index into `Scene::images`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ImageId(pub u32);

/// A decoded image: linear RGB texels, row 0 at the top, `width × height` of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// The file it was read from, as the resolver names it.
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
}
