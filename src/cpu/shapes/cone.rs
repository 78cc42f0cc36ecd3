//! Cones about a vertical (Y) axis: the infinite double cone, and the limited cone closed by
//! its base disc.
//! In object space; knows nothing of transforms, materials or the BVH.

use super::cylinder::{cap_root, cap_surface, nearer, side_keeps};
use super::{certain, quadratic_roots, quadric_front, ShapeHit, ShapeRoot, Signs};
use super::{PART_BASE, PART_SIDE};
use crate::cpu::ray::{gamma, Ray, T_FAR};
use glam::Vec3;

/// The root on the side of the double cone whose circle of `radius` at `center` has its apex `height`
/// above, each root kept only when its y lies in [y_min, y_max]. The front side is outward
/// (away from the axis); the apex itself, where the surface has no normal, is never a hit.
///
/// The surface is Q(v) = vx² + vz² - k²·vy² = 0 in coordinates v centred on the apex, with
/// k = r/h and k² and the apex's height as computed here: they define the surface every step
/// below (roots, projection, normal) uses. With o the origin in those coordinates the roots are
/// those of a·t² + 2·b·t + c₀, a = Q(d), b = ox·dx + oz·dz - k²·oy·dy, c₀ = Q(o).
///
/// Discriminant without cancellation: b² - a·c₀ loses every digit when the origin is far from
/// the apex (its terms grow as |o|²·|d|², the difference as the square of the line's distance
/// to the apex). For a diagonal quadratic form with weights w = (1, -k², 1), Lagrange's
/// identity becomes b² - Q(o)·Q(d) = -Σᵢ<ⱼ wᵢ·wⱼ·(oᵢdⱼ - oⱼdᵢ)², here
/// k²·((ox·dy - oy·dx)² + (oy·dz - oz·dy)²) - (ox·dz - oz·dx)²: terms of the size of the
/// components of o × d, which stay small for a line passing near the apex however far its
/// origin.
///
/// Signs, as for the sphere with the weights: c₀ within γ₇·(ox² + oz² + k²·oy²) +
/// 2·(|ox|·ex + |oz|·ez + k²·|oy|·ey), b within γ₅·(|ox·dx| + |oz·dz| + k²·|oy·dy|) +
/// |dx|·ex + |dz|·ez + k²·|dy|·ey (one unit more for the product by k², inside the spare).
///
/// The hit is moved onto the surface radially at its own height: its distance from the axis
/// set to k·|oy| (`project`).
fn side_root(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
    (y_min, y_max): (f32, f32),
) -> Option<ShapeRoot> {
    let k = radius / height;
    let k2 = k * k;
    let apex_y = center.y + height;
    let o = Vec3::new(
        ray.origin.x - center.x,
        ray.origin.y - apex_y,
        ray.origin.z - center.z,
    );
    let d = ray.direction;
    let a = d.x * d.x + d.z * d.z - k2 * d.y * d.y;
    let half_b = o.x * d.x + o.z * d.z - k2 * o.y * d.y;
    let c = o.x * o.x + o.z * o.z - k2 * o.y * o.y;
    let c_err = gamma(7.0) * (o.x * o.x + o.z * o.z + k2 * o.y * o.y)
        + 2.0 * (o.x.abs() * e.x + o.z.abs() * e.z + k2 * o.y.abs() * e.y);
    let b_err = gamma(5.0) * ((o.x * d.x).abs() + (o.z * d.z).abs() + k2 * (o.y * d.y).abs())
        + (d.x.abs() * e.x + d.z.abs() * e.z + k2 * d.y.abs() * e.y);
    let signs = Signs {
        c: certain(c, c_err),
        half_b: certain(half_b, b_err),
    };
    let (t0, t1) = if a == 0.0 {
        // A ray parallel to a generating line crosses the surface once, where the equation is
        // linear (or never, when it is parallel and on the surface's own line); that root is
        // the one nearest the origin, kept only when c₀'s sign is certain.
        if half_b == 0.0 || !signs.c {
            return None;
        }
        let t = -c / (2.0 * half_b);
        (t, t)
    } else {
        let xy = o.x * d.y - o.y * d.x;
        let yz = o.y * d.z - o.z * d.y;
        let xz = o.x * d.z - o.z * d.x;
        let disc = k2 * (xy * xy + yz * yz) - xz * xz;
        quadratic_roots(a, half_b, c, disc, signs)?
    };
    // The two roots, nearer first, written out (as the cylinder's).
    let root = |i, t| ShapeRoot {
        t,
        front: quadric_front(signs, c, half_b, i, t0),
        part: PART_SIDE,
    };
    // As a cylinder's side, and the point off the axis, where the projection has a normal.
    let keeps = |t| {
        side_keeps(ray, t, t_max, (y_min, y_max)) && project(center, k, apex_y, ray.at(t)).is_some()
    };
    if keeps(t0) {
        return Some(root(0, t0));
    }
    keeps(t1).then(|| root(1, t1))
}

/// The surface of the side at its root (`side_root`): the ray's point projected onto it
/// (`project`), with the normal there. None is not reached: the root's point was off the axis.
fn side_surface(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    root: ShapeRoot,
) -> Option<ShapeHit> {
    let k = radius / height;
    let k2 = k * k;
    let apex_y = center.y + height;
    let (p, err) = project(center, k, apex_y, ray.at(root.t))?;
    // The gradient of x² + z² - k²y²: outward on both nappes.
    let n = Vec3::new(p.x - center.x, -k2 * (p.y - apex_y), p.z - center.z);
    Some(ShapeHit {
        t: root.t,
        p,
        n: n / n.length(),
        err,
        front: root.front,
        face: 0,
    })
}

/// The point of the cone (axis through `center`, slope `k`, apex at `apex_y`) at the height of
/// `p` and in its direction from the axis, with its error bound; None on the axis, where the
/// direction is undefined.
///
/// Error: with (rx, rz) = p - c in x and z (any direction gives a point of the surface) and
/// s = k·|p.y - apex_y| / |(rx, rz)|: the height difference and its product by k are two units,
/// k against the √k² of the equation half a unit, the length 1 + 10 units, the division 5:
/// s is within γ₁₉ of the scale that puts (c + s·r) on the surface at that height. Rounding
/// s·r and adding c is two units more: γ₁·|c| + γ₂₁·|s·r| per coordinate, γ₂·|c| + γ₂₂·|s·r|
/// with the spare unit; y is kept, so its error is 0.
fn project(center: Vec3, k: f32, apex_y: f32, p: Vec3) -> Option<(Vec3, Vec3)> {
    let rx = p.x - center.x;
    let rz = p.z - center.z;
    let len = (rx * rx + rz * rz).sqrt();
    if len == 0.0 {
        return None;
    }
    let s = k * (p.y - apex_y).abs() / len;
    let (sx, sz) = (rx * s, rz * s);
    let err = Vec3::new(
        gamma(2.0) * center.x.abs() + gamma(22.0) * sx.abs(),
        0.0,
        gamma(2.0) * center.z.abs() + gamma(22.0) * sz.abs(),
    );
    Some((Vec3::new(center.x + sx, p.y, center.z + sz), err))
}

/// The infinite double cone: the cone of base `radius` at `center` and apex `height` above,
/// continued without end on both sides of the apex. Front side outward.
pub fn intersect_cone(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = cone_root(center, radius, height, ray, e, t_max)?;
    cone_surface(center, radius, height, ray, root)
}

/// The root of `intersect_cone`.
pub fn cone_root(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    side_root(center, radius, height, ray, e, t_max, (-T_FAR, T_FAR))
}

/// The surface of `intersect_cone` at its root.
pub fn cone_surface(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    root: ShapeRoot,
) -> Option<ShapeHit> {
    side_surface(center, radius, height, ray, root)
}

/// The closed cone: base disc of `radius` at `center`, apex `height` above. Front side outward.
pub fn intersect_limited_cone(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = limited_cone_root(center, radius, height, ray, e, t_max)?;
    limited_cone_surface(center, radius, height, ray, root)
}

/// The root of `intersect_limited_cone`: the nearer of its side's and base's, the part met its
/// `part`.
pub fn limited_cone_root(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let side = side_root(
        center,
        radius,
        height,
        ray,
        e,
        t_max,
        (center.y, center.y + height),
    );
    let t_side = side.map_or(t_max, |h| h.t);
    let base = cap_root(center, radius, -1.0, ray, e, t_side);
    nearer(side, base)
}

/// The surface of `intersect_limited_cone` at its root, on the part it met.
pub fn limited_cone_surface(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    root: ShapeRoot,
) -> Option<ShapeHit> {
    if root.part == PART_BASE {
        return Some(cap_surface(center.y, -1.0, ray, root));
    }
    side_surface(center, radius, height, ray, root)
}
