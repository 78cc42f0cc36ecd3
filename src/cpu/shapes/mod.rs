//! Ray-shape intersection, one analytic routine per shape kind, each in the shape's own object
//! space (`PrimitiveRecord::data` as `records.rs` packs it). A routine returns the nearest hit
//! with `t` in the open interval (0, `t_max`), or None; it knows nothing of transforms,
//! materials or the BVH.
//!
//! Each routine takes the error bound of the ray's origin (zero unless a transform brought it)
//! and accepts a root only when its sign is certain under that error and its own rounding; it
//! returns, with the hit point, the error bound of that point (see `ray` for the error model).
//! Each file derives its bounds.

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
pub use rect::{intersect_rect, rect_axes};
pub use sphere::{intersect_sphere, sphere_point};
pub use triangle::intersect_triangle;

use super::ray::Ray;
use crate::layout::*;
use glam::{Vec3, Vec4};

/// A hit in object space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeHit {
    /// Ray parameter, in (0, t_max).
    pub t: f32,
    /// The hit point, moved back onto the surface (exactly for flat shapes, within `err` for
    /// curved ones).
    pub p: Vec3,
    /// The geometric normal toward the shape's front (outward) side; not necessarily unit.
    pub n: Vec3,
    /// Per-coordinate bound of the distance from `p` to the surface: the box `p ± err` holds
    /// a point of it.
    pub err: Vec3,
    /// The ray meets the surface from the side `n` points to. Decided from the ray's origin
    /// and the order of the roots, not from the sign of d·n, which rounding gets wrong for a
    /// grazing ray (a ray that grazes a sphere from outside could then scatter into it).
    pub front: bool,
    /// Which face of a cuboid was hit (-X, +X, -Y, +Y, -Z, +Z as 0..6); 0 for other shapes.
    pub face: u32,
}

/// Intersects an object-space ray, whose origin has the error bound `origin_err`, with the
/// primitive's shape.
pub fn intersect_shape(
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let d0 = Vec4::from(prim.data[0]);
    let d1 = Vec4::from(prim.data[1]);
    let d2 = Vec4::from(prim.data[2]);
    let (c, r, h) = (d0.truncate(), d0.w, d1.x);
    let e = origin_err;
    match prim.kind & SHAPE_KIND_MASK {
        SHAPE_SPHERE => intersect_sphere(c, r, ray, e, t_max),
        SHAPE_PLANE => intersect_plane(d0.x as u32, d0.y, ray, e, t_max),
        SHAPE_CYLINDER => intersect_cylinder(c, r, ray, e, t_max),
        SHAPE_LIMITED_CYLINDER => intersect_limited_cylinder(c, r, h, ray, e, t_max),
        SHAPE_CONE => intersect_cone(c, r, h, ray, e, t_max),
        SHAPE_LIMITED_CONE => intersect_limited_cone(c, r, h, ray, e, t_max),
        SHAPE_CUBOID => intersect_cuboid(c, d1.truncate(), ray, e, t_max),
        SHAPE_RECT => intersect_rect(d0, d1.x, d1.y as u32, ray, e, t_max),
        SHAPE_TRIANGLE => intersect_triangle(c, d1.truncate(), d2.truncate(), ray, e, t_max),
        _ => unreachable!("layout writes only the SHAPE_* kinds"),
    }
}

/// Whether `x`, computed within `bound` of its exact value, is certainly not zero, so that
/// its sign is the exact value's.
pub fn certain(x: f32, bound: f32) -> bool {
    x.abs() > bound
}

/// What a quadric routine knows of its coefficients' signs: whether c (the implicit function
/// at the ray's origin) and half_b (its slope along the ray) are certainly not zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Signs {
    pub c: bool,
    pub half_b: bool,
}

/// Whether a quadric's root `i` of the sorted pair (`t0` the smaller) is met from the front
/// (outer) side, where the implicit function c₀ + 2·half_b·t + a·t² is positive. Just after the
/// origin the ray is on the side of c₀'s sign, or, when the origin lies on the surface within
/// its error (that root dropped), of half_b's; each crossing in between swaps the side.
pub fn quadric_front(signs: Signs, c: f32, half_b: f32, i: usize, t0: f32) -> bool {
    let outside = if signs.c { c > 0.0 } else { half_b > 0.0 };
    outside != (i == 1 && t0 > 0.0)
}

/// The usable roots of `a·t² + 2·half_b·t + c = 0` given its quarter discriminant
/// `disc = half_b² - a·c` (which the caller computes without cancellation), smaller first,
/// each without cancellation: q = -(half_b + sign(half_b)·√disc), then q/a and c/q. None when
/// there is no real root or a = 0. A root that cannot be told from a crossing at the origin
/// itself is replaced by -1, never in range:
/// - c/q, the root nearest 0, when c's sign is uncertain: the origin then lies on the surface
///   within its error (a ray just spawned there), and that root is the surface it leaves;
/// - q/a as well when half_b's sign is uncertain too: the ray then grazes the surface at its
///   origin, and q/a ≈ -2·half_b/a is that graze. When c's sign is certain the roots' signs
///   are: their product is c/a, and for c > 0 their sign is -sign(half_b), which a grazing ray
///   cannot leave in doubt with a real root (the discriminant half_b² - a·c < 0 unless |half_b|
///   is far above its error).
pub fn quadratic_roots(a: f32, half_b: f32, c: f32, disc: f32, signs: Signs) -> Option<(f32, f32)> {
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
    let t0 = if signs.c || signs.half_b { q / a } else { -1.0 };
    let t1 = if signs.c { c / q } else { -1.0 };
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
