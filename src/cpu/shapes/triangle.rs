//! The triangle, in world space (`layout` bakes its transform into the vertices); knows
//! nothing of materials or the BVH.

use super::{in_range, ShapeHit};
use crate::cpu::ray::Ray;
use glam::Vec3;

/// The triangle `a`, `b`, `c` by Möller and Trumbore; the front side is the one
/// `(b - a) × (c - a)` points to. A degenerate triangle (zero area) and a ray parallel to the
/// triangle's plane never hit; its edges are inside.
pub fn intersect_triangle(a: Vec3, b: Vec3, c: Vec3, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    let e1 = b - a;
    let e2 = c - a;
    let n = e1.cross(e2);
    if n.dot(n) == 0.0 {
        return None;
    }
    let pv = ray.direction.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 {
        return None;
    }
    let inv_det = 1.0 / det;
    let tv = ray.origin - a;
    let u = tv.dot(pv) * inv_det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = ray.direction.dot(qv) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv_det;
    if !in_range(t, t_max) {
        return None;
    }
    Some(ShapeHit {
        t,
        p: a + e1 * u + e2 * v,
        n: n / n.length(),
        face: 0,
    })
}
