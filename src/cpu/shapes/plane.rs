//! The infinite axis-aligned plane, in its object space; knows nothing of transforms,
//! materials or the BVH.

use super::{axis_vector, in_range, ShapeHit};
use crate::cpu::ray::Ray;

/// The plane whose `axis` coordinate (0, 1, 2 for X, Y, Z) is `position`; the front side faces
/// +axis. A ray parallel to it never hits it.
pub fn intersect_plane(axis: u32, position: f32, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    let a = axis as usize;
    if ray.direction[a] == 0.0 {
        return None;
    }
    let t = (position - ray.origin[a]) / ray.direction[a];
    if !in_range(t, t_max) {
        return None;
    }
    let mut p = ray.at(t);
    p[a] = position;
    Some(ShapeHit {
        t,
        p,
        n: axis_vector(axis, 1.0),
        face: 0,
    })
}
