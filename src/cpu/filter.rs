//! Image textures: the bilinear filter over the texture atlas's texels, written out (not the
//! GPU's sampler) so that both twins compute the same sums. The image's band of the atlas
//! starts at row `image`. The twin of `shaders/filter.wgsl`.
//!
//! Coordinates (u, v) = uv·uv_scale + uv_offset have v upward and row 0 at the top: the
//! continuous texel position is (u·width - ½, (1 - v)·height - ½), texel centres at whole
//! numbers, and the four texels around it are mixed by their distances. A texel index outside
//! the image wraps (WRAP_REPEAT: modulo the side) or is clamped to the edge (WRAP_CLAMP).

use crate::layout::{MaterialRecord, Texels, WRAP_CLAMP};
use glam::{Vec2, Vec3, Vec4};

/// The index of texel `i` (a whole f32) in a side of `n` texels.
pub fn texel_index(i: f32, n: u32, wrap: u32) -> u32 {
    let last = n as f32 - 1.0;
    let mut r = if wrap == WRAP_CLAMP {
        i.min(last)
    } else {
        i - n as f32 * (i / n as f32).floor()
    };
    // NaN and the rounding of the modulo land inside the image.
    if r.is_nan() || r < 0.0 {
        r = 0.0;
    }
    r.min(last) as u32
}

/// The bilinearly filtered colour of the material's image at `uv`.
pub fn image_value(texels: &Texels, m: &MaterialRecord, uv: Vec2) -> Vec3 {
    let st = uv * Vec2::from(m.uv_scale) + Vec2::from(m.uv_offset);
    let x = st.x * m.width as f32 - 0.5;
    let y = (1.0 - st.y) * m.height as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let i0 = texel_index(x0, m.width, m.wrap);
    let i1 = texel_index(x0 + 1.0, m.width, m.wrap);
    let j0 = texel_index(y0, m.height, m.wrap);
    let j1 = texel_index(y0 + 1.0, m.height, m.wrap);
    let t = |i, j| Vec4::from(texels.texel(i, m.image + j)).truncate();
    let top = t(i0, j0) * (1.0 - fx) + t(i1, j0) * fx;
    let bottom = t(i0, j1) * (1.0 - fx) + t(i1, j1) * fx;
    top * (1.0 - fy) + bottom * fy
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::WRAP_REPEAT;
    use crate::scene::Image;

    /// A 2 × 2 image: red, green on top; blue, white below.
    fn image() -> (Texels, MaterialRecord) {
        let texels = vec![
            [1.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
            [1.0, 1.0, 1.0, 1.0],
        ];
        let t = Texels::of(&[Image {
            name: "t".into(),
            width: 2,
            height: 2,
            texels,
        }]);
        let m = MaterialRecord {
            width: 2,
            height: 2,
            uv_scale: [1.0; 2],
            ..MaterialRecord::default()
        };
        (t, m)
    }

    #[test]
    fn texel_centres_give_their_texels_and_midpoints_mix_them() {
        let (t, m) = image();
        let at = |u, v| image_value(&t, &m, Vec2::new(u, v));
        assert_eq!(at(0.25, 0.75), Vec3::new(1.0, 0.0, 0.0), "top left");
        assert_eq!(at(0.75, 0.75), Vec3::new(0.0, 1.0, 0.0), "top right");
        assert_eq!(at(0.25, 0.25), Vec3::new(0.0, 0.0, 1.0), "bottom left");
        assert_eq!(
            at(0.5, 0.75),
            Vec3::new(0.5, 0.5, 0.0),
            "between the top two"
        );
        assert_eq!(at(0.5, 0.5), Vec3::new(0.5, 0.5, 0.5), "the middle");
    }

    #[test]
    fn repeat_wraps_across_the_edge_and_clamp_holds_it() {
        let (t, mut m) = image();
        m.wrap = WRAP_REPEAT;
        // u = 0 is halfway between the last column and the first.
        let repeat = image_value(&t, &m, Vec2::new(0.0, 0.75));
        assert_eq!(repeat, Vec3::new(0.5, 0.5, 0.0));
        assert_eq!(
            image_value(&t, &m, Vec2::new(3.25, -1.25)),
            Vec3::new(1.0, 0.0, 0.0)
        );
        m.wrap = WRAP_CLAMP;
        assert_eq!(
            image_value(&t, &m, Vec2::new(0.0, 0.75)),
            Vec3::new(1.0, 0.0, 0.0)
        );
        assert_eq!(
            image_value(&t, &m, Vec2::new(-5.0, 9.0)),
            Vec3::new(1.0, 0.0, 0.0)
        );
        assert_eq!(texel_index(f32::NAN, 2, WRAP_REPEAT), 0);
    }

    #[test]
    fn scale_and_offset_move_the_coordinates() {
        let (t, mut m) = image();
        m.uv_scale = [2.0, 1.0];
        m.uv_offset = [0.5, 0.0];
        // u = 0.125 → 0.75: the right column.
        assert_eq!(
            image_value(&t, &m, Vec2::new(0.125, 0.75)),
            Vec3::new(0.0, 1.0, 0.0)
        );
    }
}
