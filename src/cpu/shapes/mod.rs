//! Ray-shape intersection, one analytic routine per shape kind, each in the shape's own object
//! space (`PrimitiveRecord::data` as `records.rs` packs it). A routine returns the nearest hit
//! with `t` in the open interval (0, `t_max`), or None; it knows nothing of transforms,
//! materials or the BVH.

mod cone;
mod cuboid;
mod cylinder;
mod plane;
mod rect;
mod sphere;
mod triangle;

pub use cone::{intersect_cone, intersect_limited_cone};
pub use cuboid::intersect_cuboid;
pub use cylinder::{intersect_cylinder, intersect_limited_cylinder};
pub use plane::intersect_plane;
pub use rect::intersect_rect;
pub use sphere::intersect_sphere;
pub use triangle::intersect_triangle;

use super::ray::Ray;
use crate::layout::*;
use glam::{Vec3, Vec4};

/// A hit in object space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeHit {
    /// Ray parameter, in (0, t_max).
    pub t: f32,
    /// The hit point, projected back onto the surface where the shape allows it exactly.
    pub p: Vec3,
    /// The geometric normal toward the shape's front (outward) side; not necessarily unit.
    pub n: Vec3,
    /// Which face of a cuboid was hit (-X, +X, -Y, +Y, -Z, +Z as 0..6); 0 for other shapes.
    pub face: u32,
}

/// Intersects an object-space ray with the primitive's shape.
pub fn intersect_shape(prim: &PrimitiveRecord, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    let d0 = Vec4::from(prim.data[0]);
    let d1 = Vec4::from(prim.data[1]);
    let d2 = Vec4::from(prim.data[2]);
    match prim.kind & SHAPE_KIND_MASK {
        SHAPE_SPHERE => intersect_sphere(d0.truncate(), d0.w, ray, t_max),
        SHAPE_PLANE => intersect_plane(d0.x as u32, d0.y, ray, t_max),
        SHAPE_CYLINDER => intersect_cylinder(d0.truncate(), d0.w, ray, t_max),
        SHAPE_LIMITED_CYLINDER => intersect_limited_cylinder(d0.truncate(), d0.w, d1.x, ray, t_max),
        SHAPE_CONE => intersect_cone(d0.truncate(), d0.w, d1.x, ray, t_max),
        SHAPE_LIMITED_CONE => intersect_limited_cone(d0.truncate(), d0.w, d1.x, ray, t_max),
        SHAPE_CUBOID => intersect_cuboid(d0.truncate(), d1.truncate(), ray, t_max),
        SHAPE_RECT => intersect_rect(d0, d1.x, d1.y as u32, ray, t_max),
        SHAPE_TRIANGLE => {
            intersect_triangle(d0.truncate(), d1.truncate(), d2.truncate(), ray, t_max)
        }
        _ => unreachable!("layout writes only the SHAPE_* kinds"),
    }
}

/// The roots of `a·t² + 2·half_b·t + c = 0`, smaller first. None when there is no real root
/// or the equation is degenerate.
pub fn solve_quadratic(a: f32, half_b: f32, c: f32) -> Option<(f32, f32)> {
    quadratic_roots(a, half_b, c, half_b * half_b - a * c)
}

/// The roots of `a·t² + 2·half_b·t + c = 0` given its quarter discriminant
/// `disc = half_b² - a·c` (which the caller may compute more accurately), smaller first,
/// without cancellation: the larger-magnitude root first, the other from the product of the
/// roots.
pub fn quadratic_roots(a: f32, half_b: f32, c: f32, disc: f32) -> Option<(f32, f32)> {
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let q = if half_b < 0.0 {
        root - half_b
    } else {
        -half_b - root
    };
    if q == 0.0 {
        // Both half_b and the discriminant are zero: a double root at t = 0, never a hit.
        return Some((0.0, 0.0));
    }
    let t0 = q / a;
    let t1 = c / q;
    if t0 < t1 {
        Some((t0, t1))
    } else {
        Some((t1, t0))
    }
}

/// A unit vector along axis 0, 1 or 2, times `sign`.
pub fn axis_vector(axis: u32, sign: f32) -> Vec3 {
    let mut v = Vec3::ZERO;
    v[axis as usize] = sign;
    v
}

/// Whether `t` lies in the open interval (0, t_max) (false for NaN).
pub fn in_range(t: f32, t_max: f32) -> bool {
    t > 0.0 && t < t_max
}
