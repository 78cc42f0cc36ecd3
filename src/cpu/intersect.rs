//! Scene queries over the flattened buffers: the closest hit of a ray, and whether anything
//! blocks a shadow ray. Bounded primitives are found through the BVH, the unbounded ones after
//! `header.bounded_count` are tested on every ray. A mesh instance is a primitive of the top
//! level whose test walks its mesh's own BVH (`mesh`): two levels.

use super::bvh::{stack_of, traverse};
use super::mesh::{mesh_root, mesh_surface, mesh_triangle};
use super::ray::{Ray, T_FAR};
use super::shapes::{shape_root, shape_surface, ShapeHit, ShapeRoot};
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

/// The root of one primitive in its object space, nearest within (0, t_max): a mesh instance
/// walks its mesh's own tree, and with `any` stops at the first triangle it meets.
pub fn primitive_root(
    buffers: &SceneBuffers,
    index: u32,
    ray: &Ray,
    t_max: f32,
    any: bool,
) -> Option<ShapeRoot> {
    let prim = &buffers.primitives[index as usize];
    let (object_ray, origin_err) = object_ray(transform_of(buffers, prim), ray);
    if prim.kind & SHAPE_KIND_MASK == SHAPE_MESH {
        mesh_root(buffers, prim, &object_ray, origin_err, t_max, any)
    } else {
        shape_root(prim, &object_ray, origin_err, t_max)
    }
}

/// The object-space surface of primitive `prim` at the root `primitive_root` found for the
/// same ray: a mesh instance's the test of its triangle once more, with no bound on the
/// distance (which meets the same root: None is not reached).
pub fn primitive_surface(
    buffers: &SceneBuffers,
    prim: &PrimitiveRecord,
    ray: &Ray,
    root: ShapeRoot,
) -> Option<ShapeHit> {
    let (object_ray, origin_err) = object_ray(transform_of(buffers, prim), ray);
    if prim.kind & SHAPE_KIND_MASK == SHAPE_MESH {
        mesh_triangle(buffers, prim, &object_ray, origin_err, root.part, T_FAR)
    } else {
        shape_surface(prim, &object_ray, origin_err, root)
    }
}

/// Tests one primitive in its object space: its nearest root within (0, t_max), and the
/// surface there.
pub fn intersect_primitive(
    buffers: &SceneBuffers,
    index: u32,
    ray: &Ray,
    t_max: f32,
) -> Option<ShapeHit> {
    let root = primitive_root(buffers, index, ray, t_max, false)?;
    primitive_surface(buffers, &buffers.primitives[index as usize], ray, root)
}

/// What a query keeps of the nearest primitive met (of an any-hit query, the first): its index
/// and its root. The surface is computed from it once, after the walk (`primitive_surface`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneQuery {
    pub primitive: u32,
    pub root: ShapeRoot,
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
/// ones'. Of each test only the root is kept, and of the walk only the nearest; its surface is
/// the caller's (`closest_hit`, `boundary_hit`), computed once. With `any`, an any-hit query
/// (a shadow ray's), it stops at the first primitive met, a mesh instance at its first
/// triangle.
pub fn query_scene(buffers: &SceneBuffers, ray: &Ray, t_max: f32, any: bool) -> Option<SceneQuery> {
    let mut best: Option<SceneQuery> = None;
    traverse(
        scene_nodes(buffers),
        stack_of(buffers),
        ray,
        t_max,
        |index, t| {
            let Some(root) = primitive_root(buffers, index, ray, t, any) else {
                return Some(t);
            };
            best = Some(SceneQuery {
                primitive: index,
                root,
            });
            if any {
                None
            } else {
                Some(root.t)
            }
        },
    );
    if any && best.is_some() {
        return best;
    }
    let mut t_best = best.map_or(t_max, |q| q.root.t);
    for index in buffers.header.bounded_count..buffers.header.primitive_count {
        if let Some(root) = primitive_root(buffers, index, ray, t_best, any) {
            best = Some(SceneQuery {
                primitive: index,
                root,
            });
            if any {
                return best;
            }
            t_best = root.t;
        }
    }
    best
}

/// An object-space surface `h` of `prim` in world space at `time`: its point, the point's
/// error bound and the unit geometric normal. `transform` is the primitive's.
fn world_surface(
    transform: Option<&TransformRecord>,
    h: &ShapeHit,
    time: f32,
) -> (Vec3, Vec3, Vec3) {
    let (p, err, n) = match transform {
        None => (h.p, h.err, h.n),
        Some(transform) => {
            let (p, err) = point_to_world_at(transform, h.p, h.err, time);
            (p, err, normal_to_world(transform, h.n))
        }
    };
    (p, err, n / n.length())
}

/// The nearest primitive the ray meets within (0, t_max), with its world-space point, error
/// bound and normal, shading normal and texture coordinates; a moving primitive where it is at
/// the ray's time.
pub fn closest_hit(buffers: &SceneBuffers, ray: &Ray, t_max: f32) -> Option<Hit> {
    let SceneQuery {
        primitive: index,
        root,
    } = query_scene(buffers, ray, t_max, false)?;
    let prim = &buffers.primitives[index as usize];
    let h = primitive_surface(buffers, prim, ray, root)?;
    let transform = transform_of(buffers, prim);
    let (shading, uv) = if prim.kind & SHAPE_KIND_MASK == SHAPE_MESH {
        mesh_surface(buffers, prim, &h)
    } else if reads_uv(&buffers.materials[prim.material as usize]) {
        (h.n, surface_uv(buffers, prim, &h))
    } else {
        (h.n, Vec2::ZERO)
    };
    let (p, err, n) = world_surface(transform, &h, ray.time);
    let s = transform.map_or(shading, |t| normal_to_world(t, shading));
    // The shading normal on the geometric normal's side (a file's vertex normals may disagree
    // with its winding).
    let s = s / s.length();
    let shading_normal = if s.dot(n) < 0.0 { -s } else { s };
    Some(world_hit(index, prim, &h, (p, err, n), shading_normal, uv))
}

/// The `Hit` of primitive `index` (`prim`) at its object-space surface `h`, whose point, error
/// bound and normal in world space are `world` (`world_surface`).
fn world_hit(
    index: u32,
    prim: &PrimitiveRecord,
    h: &ShapeHit,
    (p, err, normal): (Vec3, Vec3, Vec3),
    shading_normal: Vec3,
    uv: Vec2,
) -> Hit {
    Hit {
        primitive: index,
        t: h.t,
        p,
        err,
        normal,
        front: h.front,
        shading_normal,
        uv,
        material: prim.material,
        face: h.face,
    }
}

/// The hit of query `q` of a shadow ray as far as the ray needs it to cross a boundary (its
/// distance, material, side, and point, error bound and normal in world space): the geometric
/// normal for the shading one, no texture coordinates.
pub fn boundary_hit(buffers: &SceneBuffers, q: Option<SceneQuery>, ray: &Ray) -> Option<Hit> {
    let SceneQuery {
        primitive: index,
        root,
    } = q?;
    let prim = &buffers.primitives[index as usize];
    let h = primitive_surface(buffers, prim, ray, root)?;
    let (p, err, n) = world_surface(transform_of(buffers, prim), &h, ray.time);
    Some(world_hit(index, prim, &h, (p, err, n), n, Vec2::ZERO))
}
