//! Scene queries over the flattened buffers: the closest hit of a ray, and whether anything
//! blocks a shadow ray. Bounded primitives are found through the BVH, the unbounded ones after
//! `header.bounded_count` are tested on every ray. A mesh instance is a primitive of the top
//! level whose test walks its mesh's own BVH (`mesh`): two levels.

use super::bvh::{stack_of, traverse};
use super::mesh::{intersect_mesh, mesh_blocks, mesh_surface};
use super::ray::{Ray, T_FAR};
use super::shapes::{intersect_shape, ShapeHit};
use super::texture::reads_uv;
use super::transform::{normal_to_world, point_to_world_at, ray_to_object};
use super::uv::surface_uv;
use crate::layout::{
    CwBvhNode, PrimitiveRecord, SceneBuffers, TransformRecord, NONE, SHAPE_KIND_MASK, SHAPE_MESH,
};
use glam::{Vec2, Vec3};

/// The closest hit of a world ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Index into `primitives`.
    pub primitive: u32,
    /// Distance along the (unit) world ray.
    pub t: f32,
    /// World-space point.
    pub p: Vec3,
    /// Per-coordinate error bound of `p`: the box `p ± err` holds a point of the surface.
    pub err: Vec3,
    /// Unit world-space geometric normal on the shape's outer side: the side its own geometry
    /// calls outward, whatever `FLAG_FLIP_FACE` says (the flag matters to emitters only).
    pub normal: Vec3,
    /// The ray arrived on the side `normal` points to (decided by the intersection routine
    /// from the ray's origin, not from the sign of d·normal: see `ShapeHit::front`).
    pub front: bool,
    /// Unit world-space shading normal, on the side of `normal`: interpolated from a smooth
    /// mesh's vertex normals, else `normal` itself.
    pub shading_normal: Vec3,
    /// Texture coordinates (`uv::surface_uv`, from the object-space point): a mesh's always,
    /// another shape's when its material's texture reads them (`texture::reads_uv`), else zero.
    pub uv: Vec2,
    /// Index into `materials`.
    pub material: u32,
    /// The cuboid face or mesh triangle hit (its light is the primitive's `light` plus this),
    /// 0 for other shapes.
    pub face: u32,
}

/// The transform of `prim`, `None` when its object space is world space.
fn transform_of<'a>(
    buffers: &'a SceneBuffers,
    prim: &PrimitiveRecord,
) -> Option<&'a TransformRecord> {
    (prim.transform != NONE).then(|| &buffers.transforms[prim.transform as usize])
}

/// A world ray in the object space of `transform` (the world itself without one), and the
/// error bound of its origin there: the twin of `object_ray_of` / `object_ray_in`.
fn object_ray(transform: Option<&TransformRecord>, ray: &Ray) -> (Ray, Vec3) {
    transform.map_or((*ray, Vec3::ZERO), |t| ray_to_object(t, ray))
}

/// Tests one primitive in its object space; a mesh instance walks its mesh's own tree, or tests
/// only its triangle `face` unless that is `NONE`.
pub fn intersect_primitive(
    buffers: &SceneBuffers,
    index: u32,
    ray: &Ray,
    t_max: f32,
    face: u32,
) -> Option<ShapeHit> {
    let prim = &buffers.primitives[index as usize];
    let (object_ray, origin_err) = object_ray(transform_of(buffers, prim), ray);
    if prim.kind & SHAPE_KIND_MASK == SHAPE_MESH {
        intersect_mesh(buffers, prim, &object_ray, origin_err, t_max, face)
    } else {
        intersect_shape(prim, &object_ray, origin_err, t_max)
    }
}

/// What a walk keeps of the nearest primitive met: its index, distance, and `face` (a mesh
/// instance's triangle). The surface is computed once, after the walk (`query_scene`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneQuery {
    pub primitive: u32,
    pub t: f32,
    pub face: u32,
}

/// The result of a closest-hit query: the nearest primitive met and its object-space surface
/// there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneHit {
    pub primitive: u32,
    pub surface: ShapeHit,
}

/// The nodes the scene's walk reads: none without bounded primitives, where node 0 is a mesh's
/// root (the meshes' trees follow the scene's), as WGSL's `header.bounded_count > 0`.
fn scene_nodes(buffers: &SceneBuffers) -> &[CwBvhNode] {
    if buffers.header.bounded_count == 0 {
        &[]
    } else {
        &buffers.bvh_nodes
    }
}

/// The nearest primitive the ray meets within (0, t_max): the BVH's, then the unbounded
/// ones'. Of each test only the distance and face are kept; that primitive's surface is its
/// test once more, last, with no bound on the distance, which meets the same root (the first a
/// test finds within (0, t) is its first within (0, ∞) when it lies below t), a mesh instance's
/// one triangle `face` (the twin makes it the last turn of the walk's loop, so that it compiles
/// one copy of the tests).
pub fn query_scene(buffers: &SceneBuffers, ray: &Ray, t_max: f32) -> Option<SceneHit> {
    let kept = |primitive: u32, h: ShapeHit| SceneQuery {
        primitive,
        t: h.t,
        face: h.face,
    };
    let mut best: Option<SceneQuery> = None;
    traverse(
        scene_nodes(buffers),
        stack_of(buffers),
        ray,
        t_max,
        |index, t| {
            if let Some(h) = intersect_primitive(buffers, index, ray, t, NONE) {
                best = Some(kept(index, h));
                return Some(h.t);
            }
            Some(t)
        },
    );
    let mut t_best = best.map_or(t_max, |q| q.t);
    for index in buffers.header.bounded_count..buffers.header.primitive_count {
        if let Some(h) = intersect_primitive(buffers, index, ray, t_best, NONE) {
            best = Some(kept(index, h));
            t_best = h.t;
        }
    }
    let q = best?;
    let surface = intersect_primitive(buffers, q.primitive, ray, T_FAR, q.face)?;
    Some(SceneHit {
        primitive: q.primitive,
        surface,
    })
}

/// The nearest primitive the ray meets within (0, t_max), with its world-space point, error
/// bound and normal; a moving primitive where it is at the ray's time.
pub fn closest_hit(buffers: &SceneBuffers, ray: &Ray, t_max: f32) -> Option<Hit> {
    let SceneHit {
        primitive: index,
        surface: h,
    } = query_scene(buffers, ray, t_max)?;
    let prim = &buffers.primitives[index as usize];
    let transform = transform_of(buffers, prim);
    let (shading, uv) = if prim.kind & SHAPE_KIND_MASK == SHAPE_MESH {
        mesh_surface(buffers, prim, &h)
    } else if reads_uv(&buffers.materials[prim.material as usize]) {
        (h.n, surface_uv(buffers, prim, &h))
    } else {
        (h.n, Vec2::ZERO)
    };
    let (p, err, n, s) = match transform {
        None => (h.p, h.err, h.n, shading),
        Some(transform) => {
            let (p, err) = point_to_world_at(transform, h.p, h.err, ray.time);
            (
                p,
                err,
                normal_to_world(transform, h.n),
                normal_to_world(transform, shading),
            )
        }
    };
    let n = n / n.length();
    // The shading normal on the geometric normal's side (a file's vertex normals may disagree
    // with its winding).
    let s = s / s.length();
    Some(Hit {
        primitive: index,
        t: h.t,
        p,
        err,
        normal: n,
        front: h.front,
        shading_normal: if s.dot(n) < 0.0 { -s } else { s },
        uv,
        material: prim.material,
        face: h.face,
    })
}

/// Whether primitive `index` meets the world ray within (0, t_max): `intersect_primitive`'s
/// test, but a mesh instance stops at the first triangle it meets (`mesh_blocks`).
pub fn blocks(buffers: &SceneBuffers, index: u32, ray: &Ray, t_max: f32) -> bool {
    let prim = &buffers.primitives[index as usize];
    let (object_ray, origin_err) = object_ray(transform_of(buffers, prim), ray);
    if prim.kind & SHAPE_KIND_MASK == SHAPE_MESH {
        mesh_blocks(buffers, prim, &object_ray, origin_err, t_max)
    } else {
        intersect_shape(prim, &object_ray, origin_err, t_max).is_some()
    }
}

/// Whether any primitive meets the ray within (0, t_max): an any-hit search that stops at the
/// first occluder, keeping no hit (the shadow rays' query).
pub fn occluded(buffers: &SceneBuffers, ray: &Ray, t_max: f32) -> bool {
    let mut blocked = false;
    traverse(
        scene_nodes(buffers),
        stack_of(buffers),
        ray,
        t_max,
        |index, t| {
            if blocks(buffers, index, ray, t) {
                blocked = true;
                return None;
            }
            Some(t)
        },
    );
    if blocked {
        return true;
    }
    (buffers.header.bounded_count..buffers.header.primitive_count)
        .any(|index| blocks(buffers, index, ray, t_max))
}
