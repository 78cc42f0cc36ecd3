//! The sphere, intersected in its object space. Like every shape file it knows nothing of
//! transforms, materials or the BVH (see `shapes`).

use super::{certain, in_range, quadratic_roots, quadric_front, ShapeHit, ShapeRoot, Signs};
use crate::cpu::ray::{gamma, Ray};
use glam::Vec3;

/// A sphere of `center` and `radius`, for a ray whose origin has the error bound `origin_err`;
/// the front side is outward.
///
/// With oc = o - c, the roots of |oc + t·d|² = r² are those of a·t² + 2·b·t + c₀ with a = d·d,
/// b = oc·d, c₀ = oc·oc - r². The discriminant comes from the line's closest approach l to the
/// centre, a·(r² - |l|²), as in Ray Tracing Gems ch. 7: b² - a·c₀ cancels catastrophically for a
/// small sphere far from the ray's origin.
///
/// Signs (see `quadratic_roots`), first order:
/// - c₀: each oc coordinate is one unit, oc·oc three more, r² one, the difference one: within
///   γ₆·(oc·oc + r²) of its value for the computed origin, and the origin's error e moves it by
///   at most 2·|oc|·e; γ₇ with the spare unit.
/// - b: one unit in oc, three in the dot product: γ₄·|oc|·|d|, and |d|·e from the origin; γ₅.
///
/// The hit is then moved onto the sphere along its direction from the centre (`sphere_point`),
/// whose error bound does not depend on how far the ray came.
pub fn intersect_sphere(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    origin_err: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = sphere_root(center, radius, ray, origin_err, t_max)?;
    Some(sphere_surface(center, radius, ray, root))
}

/// The root of `intersect_sphere`: the nearest in range and its side.
pub fn sphere_root(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    origin_err: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let oc = ray.origin - center;
    let d = ray.direction;
    let a = d.dot(d);
    let half_b = oc.dot(d);
    let c = oc.dot(oc) - radius * radius;
    let l = oc - d * (half_b / a);
    let disc = a * (radius * radius - l.dot(l));
    let c_err = gamma(7.0) * (oc.dot(oc) + radius * radius) + 2.0 * oc.abs().dot(origin_err);
    let b_err = gamma(5.0) * oc.abs().dot(d.abs()) + d.abs().dot(origin_err);
    let signs = Signs {
        c: certain(c, c_err),
        half_b: certain(half_b, b_err),
    };
    let (t0, t1) = quadratic_roots(a, half_b, c, disc, signs)?;
    let (t, i) = if in_range(t0, t_max) {
        (t0, 0)
    } else if in_range(t1, t_max) {
        (t1, 1)
    } else {
        return None;
    };
    Some(ShapeRoot {
        t,
        front: quadric_front(signs, c, half_b, i, t0),
        part: 0,
    })
}

/// The surface of `intersect_sphere` at its root: the ray's point moved onto the sphere.
pub fn sphere_surface(center: Vec3, radius: f32, ray: &Ray, root: ShapeRoot) -> ShapeHit {
    let (p, n, err) = sphere_point(center, radius, ray.at(root.t));
    ShapeHit {
        t: root.t,
        p,
        n,
        err,
        front: root.front,
        face: 0,
    }
}

/// The point of the sphere (`center`, `radius`) in the direction of `q` from its centre, the
/// unit outward normal there, and the point's error bound. Used for hits and for points sampled
/// on sphere lights.
///
/// Error: n = v/|v| for v = q - c (whatever v's own rounding, any direction gives a point of
/// the sphere). |v| costs three units for v·v, halved by the root, and ten for the root; each
/// coordinate's division five more: |n| = 1 ± γ₁₇. The point c + r·n/|n| is on the sphere, and
/// c + r·n, rounded once in the product and once in the sum, is within γ₁·|c| + γ₁₉·r·|n| of it
/// per coordinate: γ₂·|c| + γ₂₀·r·|n| with the spare unit. The bound grows with |c| + r, not
/// with the distance the ray travelled.
pub fn sphere_point(center: Vec3, radius: f32, q: Vec3) -> (Vec3, Vec3, Vec3) {
    let v = q - center;
    let n = v / v.length();
    let p = center + n * radius;
    let err = gamma(2.0) * center.abs() + gamma(20.0) * radius * n.abs();
    (p, n, err)
}
