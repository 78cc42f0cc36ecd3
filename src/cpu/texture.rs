//! The one texture lookup: the colour of a material's texture at a world-space point with its
//! texture coordinates. The twin of `texture_value` in `shaders/textures.wgsl`.

use super::filter::image_value;
use super::noise::noise_value;
use crate::layout::{
    MaterialRecord, SceneBuffers, TEXTURE_CHECKER, TEXTURE_CHECKER_UV, TEXTURE_IMAGE, TEXTURE_NOISE,
};
use glam::{Vec2, Vec3};

/// Whether the texture reads texture coordinates (an image, a checker in texture space): only
/// then are they computed for a hit or a light sample.
pub fn reads_uv(texture: &MaterialRecord) -> bool {
    texture.texture == TEXTURE_IMAGE || texture.texture == TEXTURE_CHECKER_UV
}

/// `even` or `odd` by the parity of a sum of cell indices, taken in f32 (exact below 2²⁴).
fn parity(texture: &MaterialRecord, cells: f32) -> Vec3 {
    let half = cells * 0.5;
    if half == half.floor() {
        Vec3::from(texture.even)
    } else {
        Vec3::from(texture.odd)
    }
}

/// The texture's colour at the world-space point `p` with texture coordinates `uv`. A checker
/// is `even` where the sum of the cell indices `floor(x/scale) + floor(y/scale) +
/// floor(z/scale)` (in texture space `floor(u/scale) + floor(v/scale)`) is even.
pub fn texture_value(buffers: &SceneBuffers, texture: &MaterialRecord, p: Vec3, uv: Vec2) -> Vec3 {
    let s = texture.scale;
    match texture.texture {
        TEXTURE_CHECKER => parity(
            texture,
            (p.x / s).floor() + (p.y / s).floor() + (p.z / s).floor(),
        ),
        TEXTURE_CHECKER_UV => parity(texture, (uv.x / s).floor() + (uv.y / s).floor()),
        TEXTURE_IMAGE => Vec3::from(texture.even) * image_value(&buffers.texels, texture, uv),
        TEXTURE_NOISE => Vec3::from(texture.even) * noise_value(&buffers.geometry, texture, p),
        _ => Vec3::from(texture.even),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_alternates_by_cell_parity_on_both_sides_of_zero() {
        let t = MaterialRecord {
            even: [1.0, 1.0, 1.0],
            texture: TEXTURE_CHECKER,
            odd: [0.0, 0.0, 0.0],
            scale: 2.0,
            ..MaterialRecord::default()
        };
        let b = SceneBuffers::default();
        let at = |p: Vec3| texture_value(&b, &t, p, Vec2::ZERO);
        // Cells (0,0,0) sum 0 (even); (-1,0,0) sum -1 (odd); (-1,-1,0) sum -2 (even).
        assert_eq!(at(Vec3::new(0.5, 0.5, 0.5)), Vec3::ONE);
        assert_eq!(at(Vec3::new(-0.5, 0.5, 0.5)), Vec3::ZERO);
        assert_eq!(at(Vec3::new(-0.5, -0.5, 0.5)), Vec3::ONE);
        assert_eq!(at(Vec3::new(2.5, 0.5, 0.5)), Vec3::ZERO);
    }

    #[test]
    fn a_uv_checker_alternates_in_texture_space_whatever_the_point() {
        let t = MaterialRecord {
            even: [1.0; 3],
            texture: TEXTURE_CHECKER_UV,
            scale: 0.25,
            ..MaterialRecord::default()
        };
        let b = SceneBuffers::default();
        let at = |u: f32, v: f32| texture_value(&b, &t, Vec3::splat(1e5), Vec2::new(u, v));
        assert_eq!(at(0.1, 0.1), Vec3::ONE);
        assert_eq!(at(0.3, 0.1), Vec3::ZERO);
        assert_eq!(at(0.3, 0.3), Vec3::ONE);
        assert_eq!(at(0.9, 0.1), Vec3::ZERO);
    }
}
