//! The sphere, intersected in its object space. Like every shape file it knows nothing of
//! transforms, materials or the BVH (see `shapes`).

use super::{in_range, solve_quadratic, ShapeHit};
use crate::cpu::ray::Ray;
use glam::Vec3;

/// A sphere of `center` and `radius`; the front side is outward.
pub fn intersect_sphere(center: Vec3, radius: f32, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    let oc = ray.origin - center;
    let a = ray.direction.dot(ray.direction);
    let half_b = oc.dot(ray.direction);
    let c = oc.dot(oc) - radius * radius;
    let (t0, t1) = solve_quadratic(a, half_b, c)?;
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
