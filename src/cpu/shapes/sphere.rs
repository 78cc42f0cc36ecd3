//! The sphere, intersected in its object space. Like every shape file it knows nothing of
//! transforms, materials or the BVH (see `shapes`).

use super::{in_range, quadratic_roots, ShapeHit};
use crate::cpu::ray::Ray;
use glam::Vec3;

/// A sphere of `center` and `radius`; the front side is outward.
pub fn intersect_sphere(center: Vec3, radius: f32, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    let oc = ray.origin - center;
    let a = ray.direction.dot(ray.direction);
    let half_b = oc.dot(ray.direction);
    let c = oc.dot(oc) - radius * radius;
    // The discriminant from the line's closest approach l to the centre, a·(r² - |l|²), as in
    // Ray Tracing Gems ch. 7: half_b² - a·c cancels catastrophically for a small sphere far
    // from the ray's origin.
    let l = oc - ray.direction * (half_b / a);
    let (t0, t1) = quadratic_roots(a, half_b, c, a * (radius * radius - l.dot(l)))?;
    let t = if in_range(t0, t_max) {
        t0
    } else if in_range(t1, t_max) {
        t1
    } else {
        return None;
    };
    // Project the point back onto the sphere: its error is then that of one normalisation,
    // whatever the ray's length.
    let r = ray.at(t) - center;
    let n = r / r.length();
    Some(ShapeHit {
        t,
        p: center + n * radius,
        n,
        face: 0,
    })
}
