//! Scene queries over the flattened buffers: the closest hit of a ray, and whether anything
//! blocks a shadow ray. Bounded primitives are found through the BVH, the unbounded ones after
//! `header.bounded_count` are tested on every ray.

use super::bvh::traverse;
use super::ray::Ray;
use super::shapes::{intersect_shape, ShapeHit};
use super::transform::{normal_to_world, point_to_world, ray_to_object};
use crate::layout::{SceneBuffers, NONE};
use glam::Vec3;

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
    /// The cuboid face hit (0..6), 0 for other shapes.
    pub face: u32,
}

/// Tests one primitive in its object space.
pub fn intersect_primitive(
    buffers: &SceneBuffers,
    index: u32,
    ray: &Ray,
    t_max: f32,
) -> Option<ShapeHit> {
    let prim = &buffers.primitives[index as usize];
    if prim.transform == NONE {
        intersect_shape(prim, ray, Vec3::ZERO, t_max)
    } else {
        let (object_ray, origin_err) =
            ray_to_object(&buffers.transforms[prim.transform as usize], ray);
        intersect_shape(prim, &object_ray, origin_err, t_max)
    }
}

/// The nearest primitive the ray meets within (0, t_max), with its world-space point, error
/// bound and normal.
pub fn closest_hit(buffers: &SceneBuffers, ray: &Ray, t_max: f32) -> Option<Hit> {
    let mut best: Option<(u32, ShapeHit)> = None;
    let mut t_best = t_max;
    traverse(&buffers.bvh_nodes, ray, t_best, |index, t| {
        if let Some(h) = intersect_primitive(buffers, index, ray, t) {
            best = Some((index, h));
            return Some(h.t);
        }
        Some(t)
    });
    if let Some((_, h)) = best {
        t_best = h.t;
    }
    for index in buffers.header.bounded_count..buffers.header.primitive_count {
        if let Some(h) = intersect_primitive(buffers, index, ray, t_best) {
            best = Some((index, h));
            t_best = h.t;
        }
    }
    let (index, h) = best?;
    let prim = &buffers.primitives[index as usize];
    let (p, err, n) = if prim.transform == NONE {
        (h.p, h.err, h.n)
    } else {
        let transform = &buffers.transforms[prim.transform as usize];
        let (p, err) = point_to_world(transform, h.p, h.err);
        (p, err, normal_to_world(transform, h.n))
    };
    Some(Hit {
        primitive: index,
        t: h.t,
        p,
        err,
        normal: n / n.length(),
        front: h.front,
        face: h.face,
    })
}

/// Whether any primitive meets the ray within (0, t_max): an any-hit search that stops at the
/// first.
pub fn occluded(buffers: &SceneBuffers, ray: &Ray, t_max: f32) -> bool {
    let mut blocked = false;
    traverse(&buffers.bvh_nodes, ray, t_max, |index, t| {
        if intersect_primitive(buffers, index, ray, t).is_some() {
            blocked = true;
            return None;
        }
        Some(t)
    });
    if blocked {
        return true;
    }
    (buffers.header.bounded_count..buffers.header.primitive_count)
        .any(|index| intersect_primitive(buffers, index, ray, t_max).is_some())
}
