//! Ray-shape intersection, one analytic routine per shape kind, each in the shape's own object
//! space (`PrimitiveRecord::data` as `records.rs` packs it). A routine returns the nearest hit
//! with `t` in the open interval (0, `t_max`), or None; it knows nothing of transforms,
//! materials or the BVH. Each is two steps: the root (`ShapeRoot`: the distance, the side, the
//! part of the shape met), all a walk keeps of a test, and the surface there (`ShapeHit`),
//! computed from the root alone once the walk has found the nearest (`shape_surface`).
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

pub use cone::{cone_root, cone_surface, intersect_cone, intersect_limited_cone};
pub use cone::{limited_cone_root, limited_cone_surface};
pub use cuboid::{cuboid_root, cuboid_surface, intersect_cuboid};
pub use cylinder::{cylinder_root, cylinder_surface, intersect_cylinder};
pub use cylinder::{intersect_limited_cylinder, limited_cylinder_root, limited_cylinder_surface};
pub use plane::{intersect_plane, plane_root, plane_surface};
pub use rect::{intersect_rect, rect_axes, rect_root};
pub use sphere::{intersect_sphere, sphere_point, sphere_root, sphere_surface};
pub use triangle::{intersect_triangle, triangle_root};

use super::ray::{Ray, T_FAR};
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

/// What a test keeps of the root it found: enough to compute the surface there
/// (`shape_surface`) without testing again. `t` is in (0, t_max).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeRoot {
    pub t: f32,
    /// The ray meets the surface from its front (outer) side, as `ShapeHit::front`.
    pub front: bool,
    /// The part of the shape met: a cuboid's face (as `ShapeHit::face`), a mesh's triangle, a
    /// closed cylinder's or cone's `PART_SIDE`, `PART_BASE` or `PART_TOP`; 0 otherwise.
    pub part: u32,
}

/// The parts of a closed cylinder or cone (`ShapeRoot::part`).
pub const PART_SIDE: u32 = 0;
pub const PART_BASE: u32 = 1;
pub const PART_TOP: u32 = 2;

/// The shape's three data words (`PrimitiveRecord::data`).
fn shape_data(prim: &PrimitiveRecord) -> (Vec4, Vec4, Vec4) {
    (
        Vec4::from(prim.data[0]),
        Vec4::from(prim.data[1]),
        Vec4::from(prim.data[2]),
    )
}

/// The root of an object-space ray, whose origin has the error bound `origin_err`, on the
/// primitive's shape, nearest within (0, t_max).
pub fn shape_root(
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let (d0, d1, d2) = shape_data(prim);
    let (c, r, h) = (d0.truncate(), d0.w, d1.x);
    let e = origin_err;
    match prim.kind & SHAPE_KIND_MASK {
        SHAPE_SPHERE => sphere_root(c, r, ray, e, t_max),
        SHAPE_PLANE => plane_root(d0.x as u32, d0.y, ray, e, t_max),
        SHAPE_CYLINDER => cylinder_root(c, r, ray, e, t_max),
        SHAPE_LIMITED_CYLINDER => limited_cylinder_root(c, r, h, ray, e, t_max),
        SHAPE_CONE => cone_root(c, r, h, ray, e, t_max),
        SHAPE_LIMITED_CONE => limited_cone_root(c, r, h, ray, e, t_max),
        SHAPE_CUBOID => cuboid_root(c, d1.truncate(), ray, e, t_max),
        SHAPE_RECT => rect_root(d0, d1.x, d1.y as u32, ray, e, t_max),
        SHAPE_TRIANGLE => triangle_root(c, d1.truncate(), d2.truncate(), ray, e, t_max),
        _ => unreachable!("layout writes only the SHAPE_* kinds"),
    }
}

/// The surface of the primitive's shape at `root`, which `shape_root` found for the same ray
/// and origin error. A triangle's is its test once more, with no bound on the distance, which
/// meets the same root (its barycentrics are not kept): None is not reached.
pub fn shape_surface(
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    root: ShapeRoot,
) -> Option<ShapeHit> {
    let (d0, d1, d2) = shape_data(prim);
    let (c, r, h) = (d0.truncate(), d0.w, d1.x);
    Some(match prim.kind & SHAPE_KIND_MASK {
        SHAPE_SPHERE => sphere_surface(c, r, ray, root),
        SHAPE_PLANE => plane_surface(d0.x as u32, d0.y, ray, root),
        SHAPE_CYLINDER => cylinder_surface(c, r, ray, root),
        SHAPE_LIMITED_CYLINDER => limited_cylinder_surface(c, r, h, ray, root),
        SHAPE_CONE => cone_surface(c, r, h, ray, root)?,
        SHAPE_LIMITED_CONE => limited_cone_surface(c, r, h, ray, root)?,
        SHAPE_CUBOID => cuboid_surface(c, d1.truncate(), ray, root),
        SHAPE_RECT => plane_surface(d1.y as u32, d1.x, ray, root),
        SHAPE_TRIANGLE => {
            intersect_triangle(c, d1.truncate(), d2.truncate(), ray, origin_err, T_FAR)?
        }
        _ => unreachable!("layout writes only the SHAPE_* kinds"),
    })
}

/// Intersects an object-space ray, whose origin has the error bound `origin_err`, with the
/// primitive's shape: its root, and the surface there.
pub fn intersect_shape(
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = shape_root(prim, ray, origin_err, t_max)?;
    shape_surface(prim, ray, origin_err, root)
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
