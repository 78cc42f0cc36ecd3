//! Transform records: an object's `world_from_object` affine map and its inverse as the top
//! three rows of 4×4 matrices, and the few questions `layout` asks of them. It knows nothing of
//! shapes.

use super::TransformRecord;
use crate::scene::Transform;
use glam::{Affine3A, Mat3, Vec3, Vec3A};
use obvhs::aabb::Aabb;

/// The record of `world_from_object`, or None when the renderers cannot invert it
/// (`Transform::invert`, which the scene loader checks every transform with). The inverse is
/// computed in f64 and rounded once, so each entry of `object_from_world` is within one rounding
/// of the exact inverse of the f32 `world_from_object`: the renderers' error bounds for a
/// transformed hit point count on that (`cpu::transform::point_to_world`). A non-zero
/// `velocity` makes it a moving record (`TransformRecord::moving`).
pub fn transform_record(world_from_object: &Affine3A, velocity: Vec3) -> Option<TransformRecord> {
    let object_from_world = Transform::invert(world_from_object).ok()?;
    Some(TransformRecord {
        object_from_world: rows_of(&object_from_world),
        world_from_object: rows_of(world_from_object),
        velocity: velocity.to_array(),
        moving: u32::from(velocity != Vec3::ZERO),
    })
}

/// The relative rounding a moved point's coordinates may carry beyond the box of the still
/// shape: `cpu::transform::move_point` bounds it by γ₃ of the point's and the move's
/// magnitudes; 8 units leave room for the box's own sums.
const MOVE_ROUNDING: f32 = 4.0 * f32::EPSILON;

/// The box swept by `b` moving at `velocity` over the times of `shutter`: the union of its
/// boxes at the two ends (a translation moves every point along a line, so the box at any
/// time between lies within that union), each widened by the rounding of the move.
pub fn swept_box(b: Aabb, velocity: Vec3, shutter: [f32; 2]) -> Aabb {
    let mut swept = Aabb::empty();
    for t in shutter {
        let shift = Vec3A::from(velocity * t);
        let slack = MOVE_ROUNDING * (b.min.abs().max(b.max.abs()) + shift.abs());
        swept = swept.union(&Aabb::new(b.min + shift - slack, b.max + shift + slack));
    }
    swept
}

/// The top three rows of `m` as a 4×4 matrix, row-major.
fn rows_of(m: &Affine3A) -> [[f32; 4]; 3] {
    let l = m.matrix3;
    let t = m.translation;
    std::array::from_fn(|i| [l.x_axis[i], l.y_axis[i], l.z_axis[i], t[i]])
}

/// Applies the affine map of `rows` to the point `p` (tests read records back with it).
#[cfg(test)]
pub fn apply_point(rows: &[[f32; 4]; 3], p: Vec3) -> Vec3 {
    Vec3::from_array(std::array::from_fn(|i| {
        rows[i][0] * p.x + rows[i][1] * p.y + rows[i][2] * p.z + rows[i][3]
    }))
}

/// The linear (3×3) part of `rows` (tests read records back with it).
#[cfg(test)]
pub fn linear_part(rows: &[[f32; 4]; 3]) -> Mat3 {
    Mat3::from_cols(
        Vec3::new(rows[0][0], rows[1][0], rows[2][0]),
        Vec3::new(rows[0][1], rows[1][1], rows[2][1]),
        Vec3::new(rows[0][2], rows[1][2], rows[2][2]),
    )
}

/// The uniform scale factor of `m` when it is a similarity (a rotation or reflection times one
/// scale factor), within a relative tolerance of 1e-4; None otherwise.
pub fn similarity_scale(m: &Mat3) -> Option<f32> {
    let cols = [m.x_axis, m.y_axis, m.z_axis];
    let lengths = cols.map(Vec3::length);
    let s = lengths[0];
    let tol = 1e-4 * s;
    let same_length = lengths.iter().all(|l| (l - s).abs() <= tol);
    let orthogonal = (0..3).all(|i| cols[i].dot(cols[(i + 1) % 3]).abs() <= tol * s);
    (s > 0.0 && same_length && orthogonal).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_matrices_are_inverses() {
        let (m, _) = Transform::compose(&[
            Transform::Scale(Vec3::new(2.0, 0.5, -3.0)),
            Transform::Rotate(Vec3::new(30.0, 45.0, -60.0)),
            Transform::Translate(Vec3::new(1.0, -2.0, 7.0)),
        ]);
        let r = transform_record(&m, Vec3::ZERO).unwrap();
        for p in [
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(-5.0, 0.25, 9.0),
        ] {
            let world = apply_point(&r.world_from_object, p);
            assert!((world - m.transform_point3(p)).length() < 1e-5);
            let back = apply_point(&r.object_from_world, world);
            assert!((back - p).length() < 1e-4, "{p} -> {world} -> {back}");
        }
        // The product of the two linear parts is the identity.
        let product = linear_part(&r.object_from_world) * linear_part(&r.world_from_object);
        assert!(product.abs_diff_eq(Mat3::IDENTITY, 1e-5), "{product}");
    }

    #[test]
    fn a_zero_scale_has_no_record() {
        assert_eq!(
            transform_record(&Affine3A::from_scale(Vec3::new(1.0, 0.0, 1.0)), Vec3::ZERO),
            None
        );
    }

    #[test]
    fn similarity_scale_accepts_rotation_times_uniform_scale_only() {
        let (m, _) = Transform::compose(&[
            Transform::Rotate(Vec3::new(10.0, 20.0, 30.0)),
            Transform::Scale(Vec3::splat(2.5)),
        ]);
        let s = similarity_scale(&Mat3::from(m.matrix3)).unwrap();
        assert!((s - 2.5).abs() < 1e-5);
        let stretched = Mat3::from_diagonal(Vec3::new(1.0, 2.0, 1.0));
        assert_eq!(similarity_scale(&stretched), None);
        let mirrored = Mat3::from_diagonal(Vec3::new(-2.0, 2.0, 2.0));
        assert_eq!(similarity_scale(&mirrored), Some(2.0));
    }
}
