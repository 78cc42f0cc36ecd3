//! The infinite axis-aligned plane, in its object space; knows nothing of transforms,
//! materials or the BVH.

use super::{axis_vector, certain, in_range, ShapeHit, ShapeRoot};
use crate::cpu::ray::Ray;
use glam::Vec3;

/// The plane whose `axis` coordinate (0, 1, 2 for X, Y, Z) is `position`; the front side faces
/// +axis. A ray parallel to it never hits it.
///
/// The root t = (k - o)/d along the axis has the sign of k - o, which rounding never changes
/// (a rounded difference is zero only when it is exactly zero); with the origin's error e it is
/// certain only when |k - o| > e, else the origin lies on the plane within its error and the
/// root is the plane it leaves. The ray meets the front when the origin is above (k - o < 0).
/// The hit's axis coordinate is set to k: the point lies on the plane exactly, so its error
/// is zero.
pub fn intersect_plane(
    axis: u32,
    position: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = plane_root(axis, position, ray, e, t_max)?;
    Some(plane_surface(axis, position, ray, root))
}

/// The root of `intersect_plane` and its side.
pub fn plane_root(axis: u32, position: f32, ray: &Ray, e: Vec3, t_max: f32) -> Option<ShapeRoot> {
    let a = axis as usize;
    let gap = position - ray.origin[a];
    if ray.direction[a] == 0.0 || !certain(gap, e[a]) {
        return None;
    }
    let t = gap / ray.direction[a];
    if !in_range(t, t_max) {
        return None;
    }
    Some(ShapeRoot {
        t,
        front: gap < 0.0,
        part: 0,
    })
}

/// The surface of `intersect_plane` (or `intersect_rect`, in its plane) at its root: the ray's
/// point, put on the plane exactly.
pub fn plane_surface(axis: u32, position: f32, ray: &Ray, root: ShapeRoot) -> ShapeHit {
    let mut p = ray.at(root.t);
    p[axis as usize] = position;
    ShapeHit {
        t: root.t,
        p,
        n: axis_vector(axis, 1.0),
        err: Vec3::ZERO,
        front: root.front,
        face: 0,
    }
}
