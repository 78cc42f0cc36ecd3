//! Mesh instances, the twin of `shaders/mesh.wgsl`: the walk of a mesh's bottom-level BVH for
//! an object-space ray, and the surface at a hit (the shading normal interpolated from the
//! vertex normals, the texture coordinates), from the `geometry` records `layout::mesh`
//! writes. Knows nothing of materials or lights.

use super::bvh::{stack_of, traverse_from};
use super::ray::Ray;
use super::shapes::{intersect_triangle, triangle_root, ShapeHit, ShapeRoot};
use crate::layout::mesh::sign_not_zero;
use crate::layout::{PrimitiveRecord, SceneBuffers, FLAG_FLIP_WINDING, FLAG_SMOOTH, FLAG_UV};
use glam::{Vec2, Vec3, Vec4};

/// The four words of a mesh instance's `data[0]`: BVH root, first triangle record, first
/// vertex record, triangle count.
pub fn mesh_words(prim: &PrimitiveRecord) -> [u32; 4] {
    prim.data[0].map(f32::to_bits)
}

/// The object-space vertices of triangle `triangle` of the mesh whose triangles start at
/// record `base`, and their vertex indices.
fn triangle(buffers: &SceneBuffers, base: u32, triangle: u32) -> ([Vec3; 3], [u32; 3]) {
    let r = |k: u32| Vec4::from(buffers.geometry[(base + 3 * triangle + k) as usize]);
    let (a, b, c) = (r(0), r(1), r(2));
    (
        [a.truncate(), b.truncate(), c.truncate()],
        [a.w.to_bits(), b.w.to_bits(), c.w.to_bits()],
    )
}

/// The nearest triangle of a mesh instance that the object-space `ray` (whose origin has the
/// error bound `origin_err`) meets within (0, t_max), by the watertight test of the
/// `triangles` list: its root, the triangle's index (in BVH order) its `part`, its side
/// reversed under `FLAG_FLIP_WINDING`. Its surface is `mesh_triangle` of that triangle. With
/// `any` (a shadow ray's) it stops at the first triangle it meets.
pub fn mesh_root(
    buffers: &SceneBuffers,
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    t_max: f32,
    any: bool,
) -> Option<ShapeRoot> {
    let [root, _, _, _] = mesh_words(prim);
    let mut best: Option<ShapeRoot> = None;
    traverse_from(
        &buffers.bvh_nodes,
        root,
        stack_of(buffers),
        ray,
        t_max,
        |index, t| {
            if let Some(h) = mesh_triangle_root(buffers, prim, ray, origin_err, index, t) {
                best = Some(h);
                return if any { None } else { Some(h.t) };
            }
            Some(t)
        },
    );
    best
}

/// The root of triangle `index` of a mesh instance within (0, t_max), as `mesh_root` tests
/// each: its `part` the index, its side reversed under `FLAG_FLIP_WINDING`.
fn mesh_triangle_root(
    buffers: &SceneBuffers,
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    index: u32,
    t_max: f32,
) -> Option<ShapeRoot> {
    let [_, base, _, _] = mesh_words(prim);
    let ([a, b, c], _) = triangle(buffers, base, index);
    let mut root = triangle_root(a, b, c, ray, origin_err, t_max)?;
    root.part = index;
    if prim.kind & FLAG_FLIP_WINDING != 0 {
        root.front = !root.front;
    }
    Some(root)
}

/// Triangle `index` of a mesh instance against the object-space `ray` within (0, t_max), its
/// surface: its `face` the index, its normal and side reversed under `FLAG_FLIP_WINDING`. The
/// surface of a root `mesh_root` found is this test of its triangle with no bound on the
/// distance, which meets the same root.
pub fn mesh_triangle(
    buffers: &SceneBuffers,
    prim: &PrimitiveRecord,
    ray: &Ray,
    origin_err: Vec3,
    index: u32,
    t_max: f32,
) -> Option<ShapeHit> {
    let [_, base, _, _] = mesh_words(prim);
    let ([a, b, c], _) = triangle(buffers, base, index);
    let mut h = intersect_triangle(a, b, c, ray, origin_err, t_max)?;
    h.face = index;
    if prim.kind & FLAG_FLIP_WINDING != 0 {
        h.n = -h.n;
        h.front = !h.front;
    }
    Some(h)
}

/// The surface of a mesh instance at the object-space hit `hit`: the object-space shading
/// normal (interpolated from the vertex normals under `FLAG_SMOOTH`, else the geometric one;
/// not unit) and the texture coordinates (interpolated under `FLAG_UV`, else the
/// barycentrics of vertices b and c). The
/// barycentric weights of the point are the areas of the triangles it makes with each edge.
pub fn mesh_surface(
    buffers: &SceneBuffers,
    prim: &PrimitiveRecord,
    hit: &ShapeHit,
) -> (Vec3, Vec2) {
    let [_, base, vertices, _] = mesh_words(prim);
    let ([a, b, c], index) = triangle(buffers, base, hit.face);
    let n = (b - a).cross(c - a);
    let p = hit.p;
    let w = Vec3::new(
        (c - b).cross(p - b).dot(n),
        (a - c).cross(p - c).dot(n),
        (b - a).cross(p - a).dot(n),
    );
    let w = w / (w.x + w.y + w.z);
    if prim.kind & (FLAG_SMOOTH | FLAG_UV) == 0 {
        // The mesh has no vertex records: its texture coordinates are the barycentrics.
        return (hit.n, Vec2::new(w.y, w.z));
    }
    let vertex = |k: usize| Vec4::from(buffers.geometry[(vertices + index[k]) as usize]);
    let (va, vb, vc) = (vertex(0), vertex(1), vertex(2));
    let mut shading = hit.n;
    if prim.kind & FLAG_SMOOTH != 0 {
        let decode = |v: Vec4| oct_decode(Vec2::new(v.x, v.y));
        let s = decode(va) * w.x + decode(vb) * w.y + decode(vc) * w.z;
        let s = if prim.kind & FLAG_FLIP_WINDING != 0 {
            -s
        } else {
            s
        };
        // Interpolated normals can cancel (opposite normals at a crease): keep the geometric
        // one then.
        if s.dot(s) > 0.0 {
            shading = s;
        }
    }
    let uv = if prim.kind & FLAG_UV != 0 {
        Vec2::new(va.z, va.w) * w.x + Vec2::new(vb.z, vb.w) * w.y + Vec2::new(vc.z, vc.w) * w.z
    } else {
        Vec2::new(w.y, w.z)
    };
    (shading, uv)
}

/// The unit vector of an octahedral encoding (the inverse of `layout::mesh::oct_encode`).
pub fn oct_decode(e: Vec2) -> Vec3 {
    let z = 1.0 - e.x.abs() - e.y.abs();
    let (x, y) = if z >= 0.0 {
        (e.x, e.y)
    } else {
        (
            (1.0 - e.y.abs()) * sign_not_zero(e.x),
            (1.0 - e.x.abs()) * sign_not_zero(e.y),
        )
    };
    let v = Vec3::new(x, y, z);
    v / v.length()
}
