//! Rays, and the robust spawning of a ray from a surface point. Knows nothing of shapes.

use glam::Vec3;

/// A ray `origin + t·direction`. World-space directions are unit; object-space ones are not
/// (they are transformed without renormalising, so that `t` is shared between the spaces).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
}

impl Ray {
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }
}

/// The ray parameter that stands for "no bound": the largest f32, because WGSL constants
/// cannot be infinite and the twins must compare against the same number.
pub const T_FAR: f32 = f32::MAX;

/// Moves a surface point off its surface toward the side `n` (unit) points to, so a ray
/// spawned there cannot hit the surface it leaves. After Wächter and Binder, "A Fast and Robust
/// Method for Avoiding Self-Intersection" (Ray Tracing Gems, ch. 6): each coordinate moves by a
/// fixed number of ulps (so the offset scales with the point's magnitude, as its rounding error
/// does), except near the origin where ulps are tiny and a small absolute offset is used.
pub fn offset_point(p: Vec3, n: Vec3) -> Vec3 {
    Vec3::new(
        offset_coordinate(p.x, n.x),
        offset_coordinate(p.y, n.y),
        offset_coordinate(p.z, n.z),
    )
}

/// Below this magnitude a coordinate is offset by `FLOAT_SCALE·n` instead of by ulps.
pub const OFFSET_ORIGIN: f32 = 1.0 / 32.0;
/// The offset, in scene units along the normal, of a coordinate near the origin.
pub const OFFSET_FLOAT_SCALE: f32 = 1.0 / 65536.0;
/// The offset, in ulps of the coordinate per unit of normal, of a coordinate away from the
/// origin.
pub const OFFSET_INT_SCALE: f32 = 256.0;

fn offset_coordinate(p: f32, n: f32) -> f32 {
    let of_i = (OFFSET_INT_SCALE * n) as i32;
    let step = if p < 0.0 { -of_i } else { of_i };
    let p_i = f32::from_bits((p.to_bits() as i32).wrapping_add(step) as u32);
    if p.abs() < OFFSET_ORIGIN {
        p + OFFSET_FLOAT_SCALE * n
    } else {
        p_i
    }
}

/// The reciprocal of a direction component, finite even for a zero component (as `obvhs`
/// does it): slab tests then never multiply zero by infinity.
pub fn safe_inverse(x: f32) -> f32 {
    if x.abs() <= f32::EPSILON {
        if x < 0.0 {
            -1.0 / f32::EPSILON
        } else {
            1.0 / f32::EPSILON
        }
    } else {
        1.0 / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_moves_every_coordinate_to_the_side_of_the_normal() {
        for p in [Vec3::new(1000.0, -2.0, 0.5), Vec3::new(0.001, -0.001, 0.0)] {
            let n = Vec3::new(1.0, 1.0, -1.0).normalize();
            let q = offset_point(p, n);
            assert!(q.x > p.x && q.y > p.y && q.z < p.z, "{p} -> {q}");
            // The move is small relative to the point: a few hundred ulps at most.
            assert!((q - p).length() <= 1e-4 * p.length().max(1.0), "{p} -> {q}");
        }
    }
}
