//! The axis-aligned rectangle, in its object space; knows nothing of transforms, materials or
//! the BVH.

use super::{certain, in_range, plane_surface, ShapeHit, ShapeRoot};
use crate::cpu::ray::Ray;
use glam::{Vec3, Vec4};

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
///
/// The root, the side and the hit point are the plane's (see `intersect_plane`: a certain
/// sign, an exact point). The bounds are tested watertight, in the manner of Woop, Benthin and Wald's
/// triangle test: whether the ray passes on the inner side of an edge is the sign of an edge
/// function that any other rectangle sharing that edge computes bit for bit the same, so that
/// no ray slips between two rectangles that meet (the walls of a room), rounding or not. For
/// the edge where in-plane axis `u` has the value `e`, the ray crosses the plane at
/// u = o_u + t·d_u with t = (k - o_a)/d_a, so u - e = F/d_a with
/// F = (k - o_a)·d_u - (e - o_u)·d_a: a 2-D cross product in the plane of the axes a and u.
/// It is evaluated as `edge_function` writes it, the lower axis index first, which depends only
/// on the two axes and their two values, not on which rectangle asks.
pub fn intersect_rect(
    bounds: Vec4,
    k: f32,
    axis: u32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = rect_root(bounds, k, axis, ray, e, t_max)?;
    Some(plane_surface(axis, k, ray, root))
}

/// The root of `intersect_rect` and its side.
pub fn rect_root(
    bounds: Vec4,
    k: f32,
    axis: u32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let a = axis as usize;
    let gap = k - ray.origin[a];
    if ray.direction[a] == 0.0 || !certain(gap, e[a]) {
        return None;
    }
    let t = gap / ray.direction[a];
    if !in_range(t, t_max) {
        return None;
    }
    let (ua, va) = rect_axes(axis);
    let s = ray.direction[a].signum();
    // (u - e)·sign(d_a) as a sign: the edge function of the edge, oriented for this plane.
    let side = |other: usize, edge: f32| {
        let f = edge_function(ray, (a, k), (other, edge));
        if a < other {
            f * s
        } else {
            -f * s
        }
    };
    if side(ua, bounds.x) < 0.0
        || side(ua, bounds.y) > 0.0
        || side(va, bounds.z) < 0.0
        || side(va, bounds.w) > 0.0
    {
        return None;
    }
    Some(ShapeRoot {
        t,
        front: gap < 0.0,
        part: 0,
    })
}

/// For the line where axis `i` has the value `ki` and axis `j` the value `kj` (i ≠ j), the 2-D
/// cross product (K - o) × d in the plane of the two axes, the lower axis first:
/// (K_lo - o_lo)·d_hi - (K_hi - o_hi)·d_lo. Its sign says on which side of that line the ray
/// passes, and it is the same float whichever of the two axes is the caller's plane.
pub fn edge_function(ray: &Ray, (i, ki): (usize, f32), (j, kj): (usize, f32)) -> f32 {
    let ((lo, k_lo), (hi, k_hi)) = if i < j {
        ((i, ki), (j, kj))
    } else {
        ((j, kj), (i, ki))
    };
    (k_lo - ray.origin[lo]) * ray.direction[hi] - (k_hi - ray.origin[hi]) * ray.direction[lo]
}
