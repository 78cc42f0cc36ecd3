//! The axis-aligned rectangle, in its object space; knows nothing of transforms, materials or
//! the BVH.

use super::{axis_vector, in_range, ShapeHit};
use crate::cpu::ray::Ray;
use glam::Vec4;

/// The two in-plane axes (u, v) of a rectangle whose normal is `axis`: YZ for X, XZ for Y, XY
/// for Z, as the scene format names them.
pub fn rect_axes(axis: u32) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// The rectangle `bounds` = (u0, u1, v0, v1) in the plane where coordinate `axis` is `k`; the
/// front side faces +axis. A ray parallel to it never hits it; its edges are inside.
pub fn intersect_rect(bounds: Vec4, k: f32, axis: u32, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    let a = axis as usize;
    if ray.direction[a] == 0.0 {
        return None;
    }
    let t = (k - ray.origin[a]) / ray.direction[a];
    if !in_range(t, t_max) {
        return None;
    }
    let mut p = ray.at(t);
    let (ua, va) = rect_axes(axis);
    if p[ua] < bounds.x || p[ua] > bounds.y || p[va] < bounds.z || p[va] > bounds.w {
        return None;
    }
    p[a] = k;
    Some(ShapeHit {
        t,
        p,
        n: axis_vector(axis, 1.0),
        face: 0,
    })
}
