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
/// renormalised, so a hit's `t` is the same in both spaces. A moving transform is taken at the
/// ray's time: the world origin is first moved back by `t·velocity` (`motion_shift`).
///
/// Error: the object-space ray is by definition `object_from_world` applied exactly to the
/// world ray, so the surface the intersection sees is the exact inverse image of the object's
/// surface under that matrix. Each origin coordinate is a dot product of four terms (the last
/// the translation, times 1): within γ₄ of its terms' absolute sum, γ₅ with the spare unit. The
/// direction's error only moves roots in proportion to t, and never changes which side of a
/// surface the origin lies on, so it is not carried.
///
/// Motion: the surface a moving object's intersection sees at time t is that inverse image
/// moved by the exact t·velocity. The computed o - fl(t·velocity) is off o - t·velocity by one
/// unit of the product and one of the difference, γ₂·(|o| + |fl(t·velocity)|), γ₃ with the
/// spare unit; carried through the linear part, |O|·that, it joins the origin's bound.
pub fn ray_to_object(transform: &TransformRecord, ray: &Ray) -> (Ray, Vec3) {
    let m = &transform.object_from_world;
    let Some(shift) = motion_shift(transform, ray.time) else {
        let object = Ray {
            origin: transform_point(m, ray.origin),
            direction: transform_vector(m, ray.direction),
            time: ray.time,
        };
        return (object, gamma(5.0) * abs_point(m, ray.origin.abs()));
    };
    let origin = ray.origin - shift;
    let shift_err = gamma(3.0) * (ray.origin.abs() + shift.abs());
    let object = Ray {
        origin: transform_point(m, origin),
        direction: transform_vector(m, ray.direction),
        time: ray.time,
    };
    let err = gamma(5.0) * abs_point(m, origin.abs()) + abs_vector(m, shift_err);
    (object, err)
}

/// The translation of a moving transform at `time`, `time·velocity`; None when it is still.
pub fn motion_shift(transform: &TransformRecord, time: f32) -> Option<Vec3> {
    (transform.moving != 0).then(|| Vec3::from(transform.velocity) * time)
}

/// The world point `p` (error bound `err`) of a still object moved by `shift`, the
/// translation of its motion at some time, and its error bound: the moved surface is the
/// still one moved by the exact product, from which fl(p + fl(shift)) is within one unit of
/// the product and one of the sum, γ₂·(|p| + |shift|), γ₃ with the spare unit.
pub fn move_point(p: Vec3, err: Vec3, shift: Vec3) -> (Vec3, Vec3) {
    (p + shift, err + gamma(3.0) * (p.abs() + shift.abs()))
}

/// `point_to_world`, for a moving transform followed by its translation at `time`.
pub fn point_to_world_at(
    transform: &TransformRecord,
    p: Vec3,
    err: Vec3,
    time: f32,
) -> (Vec3, Vec3) {
    let (world, bound) = point_to_world(transform, p, err);
    match motion_shift(transform, time) {
        Some(shift) => move_point(world, bound, shift),
        None => (world, bound),
    }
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
