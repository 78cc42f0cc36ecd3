//! The one texture lookup: the colour of a material's texture at a world-space point.

use crate::layout::{MaterialRecord, TEXTURE_CHECKER};
use glam::Vec3;

/// The texture's colour at `p`. A checker is `even` where the sum of the cell indices
/// `floor(x/scale) + floor(y/scale) + floor(z/scale)` is even; the parity is taken in f32,
/// exact for cell indices below 2²⁴.
pub fn texture_value(texture: &MaterialRecord, p: Vec3) -> Vec3 {
    if texture.texture == TEXTURE_CHECKER {
        let cells = (p.x / texture.scale).floor()
            + (p.y / texture.scale).floor()
            + (p.z / texture.scale).floor();
        let half = cells * 0.5;
        if half == half.floor() {
            Vec3::from(texture.even)
        } else {
            Vec3::from(texture.odd)
        }
    } else {
        Vec3::from(texture.even)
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
        // Cells (0,0,0) sum 0 (even); (-1,0,0) sum -1 (odd); (-1,-1,0) sum -2 (even).
        assert_eq!(texture_value(&t, Vec3::new(0.5, 0.5, 0.5)), Vec3::ONE);
        assert_eq!(texture_value(&t, Vec3::new(-0.5, 0.5, 0.5)), Vec3::ZERO);
        assert_eq!(texture_value(&t, Vec3::new(-0.5, -0.5, 0.5)), Vec3::ONE);
        assert_eq!(texture_value(&t, Vec3::new(2.5, 0.5, 0.5)), Vec3::ZERO);
    }
}
