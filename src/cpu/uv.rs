//! Texture coordinates of a hit, from its object-space point (and normal and face), after the
//! closest hit is known: never inside the intersection routines. One mapping per shape kind,
//! each documented in docs/scene-format.md ("Texture coordinates"). The twin of
//! `shaders/uv.wgsl`.

use super::mesh::mesh_surface;
use super::shapes::{rect_axes, ShapeHit};
use super::trig::atan2;
use crate::layout::*;
use glam::{Vec2, Vec3, Vec4};

/// 1/(2π) and 1/π as the f32 literals both twins write.
const INV_TWO_PI: f32 = 0.159_154_94;
const INV_PI: f32 = 0.318_309_87;
const PI: f32 = std::f32::consts::PI;

/// The texture coordinates of primitive `prim` at the object-space hit `hit` (for a mesh, its
/// interpolated vertex coordinates, or the barycentrics without them).
pub fn surface_uv(buffers: &SceneBuffers, prim: &PrimitiveRecord, hit: &ShapeHit) -> Vec2 {
    let d0 = Vec4::from(prim.data[0]);
    let d1 = Vec4::from(prim.data[1]);
    let (c, r, h) = (d0.truncate(), d0.w, d1.x);
    let p = hit.p;
    match prim.kind & SHAPE_KIND_MASK {
        SHAPE_SPHERE => sphere_uv(p - c),
        SHAPE_PLANE => plane_uv(d0.x as u32, p),
        SHAPE_CYLINDER => Vec2::new(around_y(p - c), (p.y - c.y) * INV_TWO_PI / r),
        SHAPE_LIMITED_CYLINDER | SHAPE_CONE | SHAPE_LIMITED_CONE => {
            if hit.n.x == 0.0 && hit.n.z == 0.0 {
                cap_uv(p - c, r)
            } else {
                Vec2::new(around_y(p - c), (p.y - c.y) / h)
            }
        }
        SHAPE_CUBOID => {
            let axis = hit.face / 2;
            let (lo, hi) = (c, d1.truncate());
            box_uv(
                axis,
                p,
                Vec4::new(lo.x, hi.x, lo.y, hi.y),
                Vec4::new(lo.z, hi.z, 0.0, 0.0),
            )
        }
        SHAPE_RECT => rect_uv(d1.y as u32, p, d0),
        SHAPE_TRIANGLE => {
            let w = barycentrics(c, d1.truncate(), Vec4::from(prim.data[2]).truncate(), p);
            Vec2::new(w.y, w.z)
        }
        SHAPE_MESH => mesh_surface(buffers, prim, hit).1,
        _ => unreachable!("layout writes only the SHAPE_* kinds"),
    }
}

/// The book's `get_sphere_uv` of the direction `d` from the centre: u = φ/2π with
/// φ = atan2(-z, x) + π, v = θ/π with θ the angle from -Y (as atan2(√(x² + z²), -y)).
pub fn sphere_uv(d: Vec3) -> Vec2 {
    let u = (atan2(-d.z, d.x) + PI) * INV_TWO_PI;
    let v = atan2((d.x * d.x + d.z * d.z).sqrt(), -d.y) * INV_PI;
    Vec2::new(u, v)
}

/// The angle about +Y of the offset `d` from the axis, as the sphere's u.
fn around_y(d: Vec3) -> f32 {
    (atan2(-d.z, d.x) + PI) * INV_TWO_PI
}

/// A disc cap of radius `r` seen from above: (0.5 + x/2r, 0.5 + z/2r) of the offset from its
/// centre.
fn cap_uv(d: Vec3, r: f32) -> Vec2 {
    Vec2::new(0.5 + 0.5 * d.x / r, 0.5 + 0.5 * d.z / r)
}

/// A plane's tiles: its two in-plane coordinates (`rect_axes`) over `PLANE_TILE`, less their
/// floor.
fn plane_uv(axis: u32, p: Vec3) -> Vec2 {
    let (i, j) = rect_axes(axis);
    let s = p[i] / PLANE_TILE;
    let t = p[j] / PLANE_TILE;
    Vec2::new(s - s.floor(), t - t.floor())
}

/// A rectangle (u0, u1, v0, v1) normal to `axis`: its in-plane coordinates from 0 to 1.
fn rect_uv(axis: u32, p: Vec3, b: Vec4) -> Vec2 {
    let (i, j) = rect_axes(axis);
    Vec2::new((p[i] - b.x) / (b.y - b.x), (p[j] - b.z) / (b.w - b.z))
}

/// A cuboid face normal to `axis`, as the rectangle of the box's extent in the two other axes
/// (`xy` = (x0, x1, y0, y1), `z` = (z0, z1, _, _)).
fn box_uv(axis: u32, p: Vec3, xy: Vec4, z: Vec4) -> Vec2 {
    let bounds = [
        Vec2::new(xy.x, xy.y),
        Vec2::new(xy.z, xy.w),
        Vec2::new(z.x, z.y),
    ];
    let (i, j) = rect_axes(axis);
    let b = Vec4::new(bounds[i].x, bounds[i].y, bounds[j].x, bounds[j].y);
    rect_uv(axis, p, b)
}

/// The barycentric weights of `p` in the triangle (a, b, c): the areas of the triangles it
/// makes with each edge, over their sum (as `mesh_surface`).
pub fn barycentrics(a: Vec3, b: Vec3, c: Vec3, p: Vec3) -> Vec3 {
    let n = (b - a).cross(c - a);
    let w = Vec3::new(
        (c - b).cross(p - b).dot(n),
        (a - c).cross(p - c).dot(n),
        (b - a).cross(p - a).dot(n),
    );
    w / (w.x + w.y + w.z)
}
