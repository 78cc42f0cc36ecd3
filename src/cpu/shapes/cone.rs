//! Cones about a vertical (Y) axis: the infinite double cone, and the limited cone closed by
//! its base disc.
//! In object space; knows nothing of transforms, materials or the BVH.

use super::cylinder::{intersect_cap, nearer};
use super::{in_range, solve_quadratic, ShapeHit};
use crate::cpu::ray::{Ray, T_FAR};
use glam::Vec3;

/// The side of the double cone whose circle of `radius` at `center` has its apex `height`
/// above, each root kept only when its y lies in [y_min, y_max]. The front side is outward
/// (away from the axis); the apex itself, where the surface has no normal, is never a hit.
fn intersect_side(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    t_max: f32,
    y_min: f32,
    y_max: f32,
) -> Option<ShapeHit> {
    // In coordinates centred on the apex, the surface is x² + z² = k²·y² with k = r / h.
    let k = radius / height;
    let k2 = k * k;
    let apex_y = center.y + height;
    let ox = ray.origin.x - center.x;
    let oy = ray.origin.y - apex_y;
    let oz = ray.origin.z - center.z;
    let d = ray.direction;
    let a = d.x * d.x + d.z * d.z - k2 * d.y * d.y;
    let half_b = ox * d.x + oz * d.z - k2 * oy * d.y;
    let c = ox * ox + oz * oz - k2 * oy * oy;
    let (t0, t1) = if a == 0.0 {
        // A ray parallel to a generating line crosses the surface once, where the equation is
        // linear (or never, when it is parallel and on the surface's own line).
        if half_b == 0.0 {
            return None;
        }
        let t = -c / (2.0 * half_b);
        (t, t)
    } else {
        solve_quadratic(a, half_b, c)?
    };
    for t in [t0, t1] {
        if !in_range(t, t_max) {
            continue;
        }
        let p = ray.at(t);
        if p.y < y_min || p.y > y_max {
            continue;
        }
        let rx = p.x - center.x;
        let rz = p.z - center.z;
        if rx * rx + rz * rz == 0.0 {
            continue;
        }
        // The gradient of x² + z² - k²y²: outward on both nappes.
        let n = Vec3::new(rx, -k2 * (p.y - apex_y), rz);
        return Some(ShapeHit {
            t,
            p,
            n: n / n.length(),
            face: 0,
        });
    }
    None
}

/// The infinite double cone: the cone of base `radius` at `center` and apex `height` above,
/// continued without end on both sides of the apex. Front side outward.
pub fn intersect_cone(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    t_max: f32,
) -> Option<ShapeHit> {
    intersect_side(center, radius, height, ray, t_max, -T_FAR, T_FAR)
}

/// The closed cone: base disc of `radius` at `center`, apex `height` above. Front side outward.
pub fn intersect_limited_cone(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    t_max: f32,
) -> Option<ShapeHit> {
    let side = intersect_side(
        center,
        radius,
        height,
        ray,
        t_max,
        center.y,
        center.y + height,
    );
    let t_side = side.map_or(t_max, |h| h.t);
    let base = intersect_cap(center, radius, -1.0, ray, t_side);
    nearer(side, base)
}
