//! Cylinders about a vertical (Y) axis: infinite, and limited (closed by two caps).
//! In object space; knows nothing of transforms, materials or the BVH.

use super::{certain, in_range, quadratic_roots, quadric_front, ShapeHit, ShapeRoot, Signs};
use super::{PART_BASE, PART_SIDE, PART_TOP};
use crate::cpu::ray::{gamma, Ray, T_FAR};
use glam::Vec3;

/// The root on the side of the infinite cylinder of `radius` about the vertical line through
/// `center`, nearest first, each root kept only when its y lies in [y_min, y_max]. The front side is
/// outward.
///
/// The sphere's equation in x and z alone (see `intersect_sphere`): a = dx² + dz²,
/// b = ox·dx + oz·dz, c₀ = ox² + oz² - r², the discriminant a·(r² - |l|²) from the closest
/// approach l of the ray's projection to the axis. Signs, as for the sphere with two terms
/// fewer: c₀ within γ₇·(ox² + oz² + r²) + 2·(|ox|·ex + |oz|·ez), b within γ₅·(|ox·dx| +
/// |oz·dz|) + |dx|·ex + |dz|·ez.
///
/// The hit is moved radially onto the side (`side_surface`).
fn side_root(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
    (y_min, y_max): (f32, f32),
) -> Option<ShapeRoot> {
    let ox = ray.origin.x - center.x;
    let oz = ray.origin.z - center.z;
    let (dx, dz) = (ray.direction.x, ray.direction.z);
    let a = dx * dx + dz * dz;
    let half_b = ox * dx + oz * dz;
    let c = ox * ox + oz * oz - radius * radius;
    // A ray parallel to the axis (a = 0) has no root.
    if a == 0.0 {
        return None;
    }
    let lx = ox - dx * (half_b / a);
    let lz = oz - dz * (half_b / a);
    let disc = a * (radius * radius - (lx * lx + lz * lz));
    let c_err = gamma(7.0) * (ox * ox + oz * oz + radius * radius)
        + 2.0 * (ox.abs() * e.x + oz.abs() * e.z);
    let b_err = gamma(5.0) * ((ox * dx).abs() + (oz * dz).abs()) + dx.abs() * e.x + dz.abs() * e.z;
    let signs = Signs {
        c: certain(c, c_err),
        half_b: certain(half_b, b_err),
    };
    let (t0, t1) = quadratic_roots(a, half_b, c, disc, signs)?;
    // The two roots, nearer first, written out as the kernel's (no loop for a software
    // adapter to count).
    let root = |i, t| ShapeRoot {
        t,
        front: quadric_front(signs, c, half_b, i, t0),
        part: PART_SIDE,
    };
    if side_keeps(ray, t0, t_max, (y_min, y_max)) {
        return Some(root(0, t0));
    }
    side_keeps(ray, t1, t_max, (y_min, y_max)).then(|| root(1, t1))
}

/// Whether a quadric side keeps its root `t`: within the ray's range, its point's y in
/// [y_min, y_max].
pub(super) fn side_keeps(ray: &Ray, t: f32, t_max: f32, (y_min, y_max): (f32, f32)) -> bool {
    if !in_range(t, t_max) {
        return false;
    }
    let y = ray.at(t).y;
    !(y < y_min || y > y_max)
}

/// The surface of the side at its root (`side_root`): the ray's point moved radially onto it,
/// (c + r·n) in x and z, its own y kept (every y is on the infinite side, so y has no error).
/// Error, as `sphere_point` in two dimensions (two units fewer in the length, which the bound
/// keeps as spare): γ₂·|c| + γ₂₀·r·|n| in x and z, 0 in y.
fn side_surface(center: Vec3, radius: f32, ray: &Ray, root: ShapeRoot) -> ShapeHit {
    let p = ray.at(root.t);
    let rx = p.x - center.x;
    let rz = p.z - center.z;
    let len = (rx * rx + rz * rz).sqrt();
    let n = Vec3::new(rx / len, 0.0, rz / len);
    let err = Vec3::new(
        gamma(2.0) * center.x.abs() + gamma(20.0) * radius * n.x.abs(),
        0.0,
        gamma(2.0) * center.z.abs() + gamma(20.0) * radius * n.z.abs(),
    );
    ShapeHit {
        t: root.t,
        p: Vec3::new(center.x + n.x * radius, p.y, center.z + n.z * radius),
        n,
        err,
        front: root.front,
        face: 0,
    }
}

/// The root on the disc of `radius` centred on `center` in the horizontal plane y =
/// `center.y`, facing `sign`·Y (its part `PART_BASE` facing down, else `PART_TOP`). A ray parallel to it never hits it; its rim is inside.
///
/// As for a plane (see `intersect_plane`): the root is kept only when the origin is certainly
/// off the disc's plane, |cy - oy| > ey, on whose side the ray meets it, and the hit lies on
/// the plane exactly (no error).
pub fn cap_root(
    center: Vec3,
    radius: f32,
    sign: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let gap = center.y - ray.origin.y;
    if ray.direction.y == 0.0 || !certain(gap, e.y) {
        return None;
    }
    let t = gap / ray.direction.y;
    if !in_range(t, t_max) {
        return None;
    }
    let p = ray.at(t);
    let dx = p.x - center.x;
    let dz = p.z - center.z;
    if dx * dx + dz * dz > radius * radius {
        return None;
    }
    let part = if sign < 0.0 { PART_BASE } else { PART_TOP };
    Some(ShapeRoot {
        t,
        front: gap * sign < 0.0,
        part,
    })
}

/// The surface of a disc at its root (`cap_root`), the disc's plane at height `y`, facing
/// `sign`·Y: the ray's point put on the plane exactly.
pub fn cap_surface(y: f32, sign: f32, ray: &Ray, root: ShapeRoot) -> ShapeHit {
    let p = ray.at(root.t);
    ShapeHit {
        t: root.t,
        p: Vec3::new(p.x, y, p.z),
        n: Vec3::new(0.0, sign, 0.0),
        err: Vec3::ZERO,
        front: root.front,
        face: 0,
    }
}

/// The nearer of two optional roots.
pub fn nearer(a: Option<ShapeRoot>, b: Option<ShapeRoot>) -> Option<ShapeRoot> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.t < x.t { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

/// The infinite cylinder of `radius` about the vertical line through `center` (its y is
/// irrelevant); the front side is outward.
pub fn intersect_cylinder(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = cylinder_root(center, radius, ray, e, t_max)?;
    Some(cylinder_surface(center, radius, ray, root))
}

/// The root of `intersect_cylinder`.
pub fn cylinder_root(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    side_root(center, radius, ray, e, t_max, (-T_FAR, T_FAR))
}

/// The surface of `intersect_cylinder` at its root.
pub fn cylinder_surface(center: Vec3, radius: f32, ray: &Ray, root: ShapeRoot) -> ShapeHit {
    side_surface(center, radius, ray, root)
}

/// The closed cylinder: base disc at `center`, top disc `height` above; front side outward.
pub fn intersect_limited_cylinder(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = limited_cylinder_root(center, radius, height, ray, e, t_max)?;
    Some(limited_cylinder_surface(center, radius, height, ray, root))
}

/// The root of `intersect_limited_cylinder`: the nearest of its side's and caps', the part
/// met its `part`.
pub fn limited_cylinder_root(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let top = center.y + height;
    let side = side_root(center, radius, ray, e, t_max, (center.y, top));
    let t_side = side.map_or(t_max, |h| h.t);
    let base = cap_root(center, radius, -1.0, ray, e, t_side);
    let t_base = base.map_or(t_side, |h| h.t);
    let top_cap = cap_root(
        Vec3::new(center.x, top, center.z),
        radius,
        1.0,
        ray,
        e,
        t_base,
    );
    nearer(nearer(side, base), top_cap)
}

/// The surface of `intersect_limited_cylinder` at its root, on the part it met.
pub fn limited_cylinder_surface(
    center: Vec3,
    radius: f32,
    height: f32,
    ray: &Ray,
    root: ShapeRoot,
) -> ShapeHit {
    match root.part {
        PART_BASE => cap_surface(center.y, -1.0, ray, root),
        PART_TOP => cap_surface(center.y + height, 1.0, ray, root),
        _ => side_surface(center, radius, ray, root),
    }
}
