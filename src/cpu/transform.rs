//! Applying a `TransformRecord` (the top three rows of 4×4 matrices) to rays, points and
//! normals, with the error each map adds (the error model is in `ray`). Knows nothing of
//! shapes.

use super::ray::{gamma, Ray};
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

/// The affine map of `rows` with every entry replaced by its absolute value, applied to the
/// non-negative `v`: |M|·v + |t|, the scale of each output coordinate's terms.
pub fn abs_point(rows: &[[f32; 4]; 3], v: Vec3) -> Vec3 {
    let h = v.extend(1.0);
    Vec3::new(
        Vec4::from(rows[0]).abs().dot(h),
        Vec4::from(rows[1]).abs().dot(h),
        Vec4::from(rows[2]).abs().dot(h),
    )
}

/// The linear part of `rows`, every entry made absolute, applied to the non-negative `v`.
pub fn abs_vector(rows: &[[f32; 4]; 3], v: Vec3) -> Vec3 {
    Vec3::new(
        Vec4::from(rows[0]).truncate().abs().dot(v),
        Vec4::from(rows[1]).truncate().abs().dot(v),
        Vec4::from(rows[2]).truncate().abs().dot(v),
    )
}

/// The world ray in object space, and the error bound of its origin. The direction is not
/// renormalised, so a hit's `t` is the same in both spaces.
///
/// Error: the object-space ray is by definition `object_from_world` applied exactly to the
/// world ray, so the surface the intersection sees is the exact inverse image of the object's
/// surface under that matrix. Each origin coordinate is a dot product of four terms (the last
/// the translation, times 1): within γ₄ of its terms' absolute sum, γ₅ with the spare unit. The
/// direction's error only moves roots in proportion to t, and never changes which side of a
/// surface the origin lies on, so it is not carried.
pub fn ray_to_object(transform: &TransformRecord, ray: &Ray) -> (Ray, Vec3) {
    let m = &transform.object_from_world;
    let object = Ray {
        origin: transform_point(m, ray.origin),
        direction: transform_vector(m, ray.direction),
    };
    (object, gamma(5.0) * abs_point(m, ray.origin.abs()))
}

/// An object-space point with error bound `err` in world space, with its world error bound.
///
/// Error, per world coordinate, the sum of:
/// - the object error carried through the linear part: |W|·err (W = `world_from_object`);
/// - the rounding of the map, a dot product of four terms: γ₄·(|W|·(|p| + err) + |t_W|), γ₅
///   with the spare unit;
/// - the two matrices not being exact inverses of each other. `layout` rounds
///   `object_from_world` (O) from the exact inverse of W, so O = W⁻¹ + Δ with |Δ| ≤ u·|W⁻¹|
///   entrywise; the surface the intersection sees is O⁻¹ of the object's, and to first order
///   O⁻¹ = W - W·Δ·W. A point mapped by W is off that surface by |W·Δ·W·p| ≤
///   u·|W|·|O|·|W|·(|p|, 1) (homogeneous, |O| standing for |W⁻¹| with a unit to spare): γ₃ of
///   that product with the spare units.
pub fn point_to_world(transform: &TransformRecord, p: Vec3, err: Vec3) -> (Vec3, Vec3) {
    let w = &transform.world_from_object;
    let o = &transform.object_from_world;
    let world = transform_point(w, p);
    let scale = abs_point(w, p.abs() + err);
    let mismatch = abs_point(w, abs_point(o, scale));
    let bound = abs_vector(w, err) + gamma(5.0) * scale + gamma(3.0) * mismatch;
    (world, bound)
}

/// An object-space normal in world space: the transpose of `object_from_world`'s 3×3 part
/// (the inverse transpose of `world_from_object`), not normalised.
pub fn normal_to_world(transform: &TransformRecord, n: Vec3) -> Vec3 {
    let m = &transform.object_from_world;
    Vec4::from(m[0]).truncate() * n.x
        + Vec4::from(m[1]).truncate() * n.y
        + Vec4::from(m[2]).truncate() * n.z
}
