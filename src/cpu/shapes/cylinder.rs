//! Cylinders about a vertical (Y) axis: infinite, and limited (closed by two caps).
//! In object space; knows nothing of transforms, materials or the BVH.

use super::{in_range, quadratic_roots, ShapeHit};
use crate::cpu::ray::{Ray, T_FAR};
use glam::Vec3;

/// The side of the infinite cylinder of `radius` about the vertical line through `center`,
/// nearest root first, each root kept only when its y lies in [y_min, y_max]. The front side is
/// outward.
fn intersect_side(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    t_max: f32,
    y_min: f32,
    y_max: f32,
) -> Option<ShapeHit> {
    let ox = ray.origin.x - center.x;
    let oz = ray.origin.z - center.z;
    let a = ray.direction.x * ray.direction.x + ray.direction.z * ray.direction.z;
    let half_b = ox * ray.direction.x + oz * ray.direction.z;
    let c = ox * ox + oz * oz - radius * radius;
    // A ray parallel to the axis (a = 0) has no root. The discriminant comes from the closest
    // approach (lx, lz) of the ray's projection to the axis, as for the sphere.
    if a == 0.0 {
        return None;
    }
    let lx = ox - ray.direction.x * (half_b / a);
    let lz = oz - ray.direction.z * (half_b / a);
    let disc = a * (radius * radius - (lx * lx + lz * lz));
    let (t0, t1) = quadratic_roots(a, half_b, c, disc)?;
    for t in [t0, t1] {
        if !in_range(t, t_max) {
            continue;
        }
        let p = ray.at(t);
        if p.y < y_min || p.y > y_max {
            continue;
        }
        // Project radially back onto the side.
        let rx = p.x - center.x;
        let rz = p.z - center.z;
        let len = (rx * rx + rz * rz).sqrt();
        let n = Vec3::new(rx / len, 0.0, rz / len);
        return Some(ShapeHit {
            t,
            p: Vec3::new(center.x + n.x * radius, p.y, center.z + n.z * radius),
            n,
            face: 0,
        });
    }
    None
}

/// The disc of `radius` centred on `center` in the horizontal plane y = `center.y`, facing
/// `sign`·Y. A ray parallel to it never hits it; its rim is inside.
pub fn intersect_cap(
    center: Vec3,
    radius: f32,
    sign: f32,
    ray: &Ray,
    t_max: f32,
) -> Option<ShapeHit> {
    if ray.direction.y == 0.0 {
        return None;
    }
    let t = (center.y - ray.origin.y) / ray.direction.y;
    if !in_range(t, t_max) {
        return None;
    }
    let p = ray.at(t);
    let dx = p.x - center.x;
    let dz = p.z - center.z;
    if dx * dx + dz * dz > radius * radius {
        return None;
    }
    Some(ShapeHit {
        t,
        p: Vec3::new(p.x, center.y, p.z),
        n: Vec3::new(0.0, sign, 0.0),
        face: 0,
    })
}

/// The nearer of two optional hits.
pub fn nearer(a: Option<ShapeHit>, b: Option<ShapeHit>) -> Option<ShapeHit> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.t < x.t { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

/// The infinite cylinder of `radius` about the vertical line through `center` (its y is
/// irrelevant); the front side is outward.
pub fn intersect_cylinder(center: Vec3, radius: f32, ray: &Ray, t_max: f32) -> Option<ShapeHit> {
    intersect_side(center, radius, ray, t_max, -T_FAR, T_FAR)
}

/// The closed cylinder: base disc at `center`, top disc `height` above; front side outward.
pub fn intersect_limited_cylinder(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    t_max: f32,
) -> Option<ShapeHit> {
    let top = center.y + height;
    let side = intersect_side(center, radius, ray, t_max, center.y, top);
    let t_side = side.map_or(t_max, |h| h.t);
    let base = intersect_cap(center, radius, -1.0, ray, t_side);
    let t_base = base.map_or(t_side, |h| h.t);
    let top_cap = intersect_cap(Vec3::new(center.x, top, center.z), radius, 1.0, ray, t_base);
    nearer(nearer(side, base), top_cap)
}
