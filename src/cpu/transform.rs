//! Applying a `TransformRecord` (the top three rows of 4×4 matrices) to rays, points and
//! normals. Knows nothing of shapes.

use super::ray::Ray;
use crate::layout::TransformRecord;
use glam::{Vec3, Vec4};

/// Applies the affine map of `rows` to a point.
pub fn transform_point(rows: &[[f32; 4]; 3], p: Vec3) -> Vec3 {
    let h = p.extend(1.0);
    Vec3::new(
        Vec4::from(rows[0]).dot(h),
        Vec4::from(rows[1]).dot(h),
        Vec4::from(rows[2]).dot(h),
    )
}

/// Applies the linear part of `rows` to a vector.
pub fn transform_vector(rows: &[[f32; 4]; 3], v: Vec3) -> Vec3 {
    Vec3::new(
        Vec4::from(rows[0]).truncate().dot(v),
        Vec4::from(rows[1]).truncate().dot(v),
        Vec4::from(rows[2]).truncate().dot(v),
    )
}

/// The world ray in object space. The direction is not renormalised, so a hit's `t` is the same
/// in both spaces.
pub fn ray_to_object(transform: &TransformRecord, ray: &Ray) -> Ray {
    Ray {
        origin: transform_point(&transform.object_from_world, ray.origin),
        direction: transform_vector(&transform.object_from_world, ray.direction),
    }
}

/// An object-space normal in world space: the transpose of `object_from_world`'s 3×3 part
/// (the inverse transpose of `world_from_object`), not normalised.
pub fn normal_to_world(transform: &TransformRecord, n: Vec3) -> Vec3 {
    let m = &transform.object_from_world;
    Vec4::from(m[0]).truncate() * n.x
        + Vec4::from(m[1]).truncate() * n.y
        + Vec4::from(m[2]).truncate() * n.z
}
