//! Warping uniform numbers onto discs, hemispheres, balls and cones, and the orthonormal basis
//! they are placed in. Pure functions of their inputs; they know nothing of the scene.

use glam::Vec3;
use std::f32::consts::PI;

/// A point on the unit disc, uniform by area (polar map).
pub fn disc(u: f32, v: f32) -> (f32, f32) {
    let r = u.sqrt();
    let phi = 2.0 * PI * v;
    (r * phi.cos(), r * phi.sin())
}

/// Two unit vectors that make a right-handed orthonormal basis with the unit `n` (Duff et al.,
/// "Building an Orthonormal Basis, Revisited", 2017).
pub fn basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// `local` = (x, y, z) in the basis whose third axis is `n`.
pub fn to_world(n: Vec3, local: Vec3) -> Vec3 {
    let (t, b) = basis(n);
    t * local.x + b * local.y + n * local.z
}

/// A direction about `n` with density cos θ / π (Malley's method: a disc point lifted onto the
/// hemisphere).
pub fn cosine_hemisphere(n: Vec3, u: f32, v: f32) -> Vec3 {
    let (x, y) = disc(u, v);
    let z = (1.0 - u).max(0.0).sqrt();
    to_world(n, Vec3::new(x, y, z))
}

/// A point uniform in the unit ball: a uniform direction, at radius ∛w (as a power, which WGSL has).
pub fn unit_ball(u: f32, v: f32, w: f32) -> Vec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * v;
    Vec3::new(r * phi.cos(), r * phi.sin(), z) * w.powf(1.0 / 3.0)
}

/// The power heuristic (β = 2) weight of a strategy of density `a` against one of density `b`.
pub fn power_heuristic(a: f32, b: f32) -> f32 {
    let a2 = a * a;
    let b2 = b * b;
    if a2 + b2 > 0.0 {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}
