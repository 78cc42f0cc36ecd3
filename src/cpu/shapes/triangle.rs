//! The triangle, in world space (`layout` bakes its transform into the vertices); knows
//! nothing of materials or the BVH.

use super::{in_range, ShapeHit, ShapeRoot};
use crate::cpu::ray::{gamma, Ray};
use glam::Vec3;

/// The triangle `a`, `b`, `c` by the watertight test of Woop, Benthin and Wald ("Watertight
/// Ray/Triangle Intersection", JCGT 2013); the front side is the one `(b - a) × (c - a)` points
/// to. A degenerate triangle (zero area) and a ray in the triangle's plane never hit; its edges
/// are inside.
///
/// The vertices are taken relative to the origin into ray space: the axis kz of the
/// direction's largest component becomes z, the other two follow cyclically (swapped when
/// d_kz < 0, which keeps the winding), and a shear by (-dx/dz, -dy/dz) makes the ray the +z
/// axis. The ray passes inside when the three 2-D edge functions x_P·y_Q - y_P·x_Q share a
/// sign. Watertight: a triangle sharing an edge shears the same vertices to the same floats and
/// evaluates that edge's function from them in the same order (`edge`, which orders the two
/// vertices by their coordinates, so that even a compiler that fuses products into sums
/// computes the same float on both sides), so exactly one of the two, or both at once, sees
/// the ray inside.
///
/// Root, t = (e₀·z_a + e₁·z_b + e₂·z_c)/(dz·det) with det = e₀ + e₁ + e₂, accepted only when
/// certainly positive, t > δt. With Mx, My, Mz the largest |x|, |y|, |z| of the sheared vertices
/// and E the largest coordinate of the origin's error, to first order:
/// - z = v - o along kz: one unit, δz = γ₁·Mz + E;
/// - x = (v - o)_x + sx·z: one unit in the difference, five in sx, one each in the product and
///   the sum, and |sx| ≤ 1: δx = γ₁₀·(Mx + Mz) + 2E, with the spare unit (δy alike);
/// - an edge function, a difference of two products: δe = 2·(γ₂·Mx·My + My·δx + Mx·δy);
/// - the numerator, three products summed: δT = 3·(γ₃·Me·Mz + δe·Mz + Me·δz), Me the largest
///   |e|;
/// - det, whose terms share a sign: relative γ₂ and 3·δe; the reciprocal of dz 5 units, the
///   product one, the division 5: δt = |δT / (dz·det)| + |t|·(γ₁₃ + 3·δe/|det|).
///
/// Side: det is twice the signed area of the triangle projected along the ray, positive when
/// the ray sees it wound counter-clockwise, which is from behind (the ray then travels along
/// (b - a) × (c - a)); its terms share their sign, so det's sign is as certain as the edge
/// tests. The ray meets the front when det < 0.
///
/// Hit point p = b₀·a + b₁·b + b₂·c with bᵢ = eᵢ/det: the point Σbᵢvᵢ/Σbᵢ is on the plane, and
/// Σbᵢ = 1 ± γ₇ (det two units, the division five); forming the sum is three units more:
/// error γ₁₀·Σ|bᵢ·vᵢ|, γ₁₁ with the spare unit.
pub fn intersect_triangle(
    a: Vec3,
    b: Vec3,
    c: Vec3,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeHit> {
    let TriangleTest {
        t,
        det,
        e0,
        e1,
        e2,
        n,
    } = triangle_test(a, b, c, ray, e, t_max)?;
    let (b0, b1, b2) = (e0 / det, e1 / det, e2 / det);
    let p = a * b0 + b * b1 + c * b2;
    let err = gamma(11.0) * ((a * b0).abs() + (b * b1).abs() + (c * b2).abs());
    Some(ShapeHit {
        t,
        p,
        n: n / n.length(),
        err,
        front: det < 0.0,
        face: 0,
    })
}

/// The root of `intersect_triangle` and its side; its surface is the whole test once more
/// (the barycentrics are not kept).
pub fn triangle_root(
    a: Vec3,
    b: Vec3,
    c: Vec3,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<ShapeRoot> {
    let test = triangle_test(a, b, c, ray, e, t_max)?;
    Some(ShapeRoot {
        t: test.t,
        front: test.det < 0.0,
        part: 0,
    })
}

/// The test of `intersect_triangle`, up to its root.
fn triangle_test(
    a: Vec3,
    b: Vec3,
    c: Vec3,
    ray: &Ray,
    e: Vec3,
    t_max: f32,
) -> Option<TriangleTest> {
    let n = (b - a).cross(c - a);
    if n.dot(n) == 0.0 {
        return None;
    }
    let d = ray.direction;
    let (kx, ky, kz) = ray_axes(d);
    let dz = d[kz];
    let sx = -d[kx] / dz;
    let sy = -d[ky] / dz;
    let sz = 1.0 / dz;
    let shear = |v: Vec3| {
        let r = v - ray.origin;
        Vec3::new(r[kx] + sx * r[kz], r[ky] + sy * r[kz], r[kz])
    };
    let (pa, pb, pc) = (shear(a), shear(b), shear(c));
    let e0 = edge((b, pb), (c, pc));
    let e1 = edge((c, pc), (a, pa));
    let e2 = edge((a, pa), (b, pb));
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    let t = sz * (e0 * pa.z + e1 * pb.z + e2 * pc.z) / det;
    let max_x = pa.x.abs().max(pb.x.abs()).max(pc.x.abs());
    let max_y = pa.y.abs().max(pb.y.abs()).max(pc.y.abs());
    let max_z = pa.z.abs().max(pb.z.abs()).max(pc.z.abs());
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    let origin_err = e.max_element();
    let dz_err = gamma(1.0) * max_z + origin_err;
    let dx_err = gamma(10.0) * (max_x + max_z) + 2.0 * origin_err;
    let dy_err = gamma(10.0) * (max_y + max_z) + 2.0 * origin_err;
    let de = 2.0 * (gamma(2.0) * max_x * max_y + max_y * dx_err + max_x * dy_err);
    let dt_num = 3.0 * (gamma(3.0) * max_e * max_z + de * max_z + max_e * dz_err);
    let dt = (dt_num * sz / det).abs() + t.abs() * (gamma(13.0) + 3.0 * de / det.abs());
    if !(t > dt && in_range(t, t_max)) {
        return None;
    }
    Some(TriangleTest {
        t,
        det,
        e0,
        e1,
        e2,
        n,
    })
}

/// What the watertight test (`triangle_test`) found: the root, the edge functions and their
/// sum, and the unnormalised normal (b - a) × (c - a).
struct TriangleTest {
    t: f32,
    det: f32,
    e0: f32,
    e1: f32,
    e2: f32,
    n: Vec3,
}

/// The ray-space axes of a direction: kz that of its largest |component|, kx and ky the next
/// two in cyclic order, swapped when d_kz < 0.
fn ray_axes(d: Vec3) -> (usize, usize, usize) {
    let m = d.abs();
    let kz = if m.x > m.y {
        if m.x > m.z {
            0
        } else {
            2
        }
    } else if m.y > m.z {
        1
    } else {
        2
    };
    let kx = (kz + 1) % 3;
    let ky = (kx + 1) % 3;
    if d[kz] < 0.0 {
        (ky, kx, kz)
    } else {
        (kx, ky, kz)
    }
}

/// The 2-D edge function of the sheared vertices of the edge P → Q, x_P·y_Q - y_P·x_Q,
/// always evaluated with the vertex of the smaller (x, y, z) first (and negated when that is
/// Q), so that two triangles sharing the edge get the same float, negated.
fn edge((p, sp): (Vec3, Vec3), (q, sq): (Vec3, Vec3)) -> f32 {
    if before(p, q) {
        sp.x * sq.y - sp.y * sq.x
    } else {
        -(sq.x * sp.y - sq.y * sp.x)
    }
}

/// Whether `p` comes before `q` in lexicographic (x, y, z) order.
fn before(p: Vec3, q: Vec3) -> bool {
    p.x < q.x || (p.x == q.x && (p.y < q.y || (p.y == q.y && p.z < q.z)))
}
