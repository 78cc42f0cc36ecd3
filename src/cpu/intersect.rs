//! Scene queries over the flattened buffers: the closest hit of a ray, and whether anything
//! blocks a shadow ray. Bounded primitives are found through the BVH, the unbounded ones after
//! `header.bounded_count` are tested on every ray.

use super::bvh::traverse;
use super::ray::Ray;
use super::shapes::{intersect_shape, ShapeHit};
use super::transform::{normal_to_world, ray_to_object, transform_point};
use crate::layout::{SceneBuffers, FLAG_FLIP_FACE, NONE};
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
    /// Unit world-space geometric normal on the primitive's front side (`FLAG_FLIP_FACE`
    /// already applied).
    pub normal: Vec3,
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
        intersect_shape(prim, ray, t_max)
    } else {
        let object_ray = ray_to_object(&buffers.transforms[prim.transform as usize], ray);
        intersect_shape(prim, &object_ray, t_max)
    }
}

/// The nearest primitive the ray meets within (0, t_max), with its world-space point and
/// front normal.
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
    let (p, n) = if prim.transform == NONE {
        (h.p, h.n)
    } else {
        let transform = &buffers.transforms[prim.transform as usize];
        (
            transform_point(&transform.world_from_object, h.p),
            normal_to_world(transform, h.n),
        )
    };
    let n = n / n.length();
    let normal = if prim.kind & FLAG_FLIP_FACE != 0 {
        -n
    } else {
        n
    };
    Some(Hit {
        primitive: index,
        t: h.t,
        p,
        normal,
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
