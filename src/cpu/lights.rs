//! Next-event estimation: choosing a light by the alias table, sampling a point or direction on
//! it, and the solid-angle density of that sampling for multiple importance sampling. Area
//! lights emit their primitive's material texture from their front side only.
//!
//! A point sampled on an area light's record is moved onto the surface its primitive's
//! intersection sees, with an error bound, as a hit point is: the shadow ray can then leave
//! that surface as robustly as a bounce ray leaves a hit (the record's corners and edges went
//! through other roundings than the primitive's transform).
//!
//! The entries of a moving primitive hold it where it is at time 0; at a path's time t it is
//! moved by t·velocity, the translation its intersection applies (`transform::motion_shift`).
//! A light is sampled from the shading point moved back by that translation, and the point
//! sampled is moved forward by it (`move_point`, with its rounding in the error bound): the
//! density and the direction do not change under a translation, and the point lies on the
//! surface the intersection sees at that time.

use super::environment::sample_environment;
use super::ray::gamma;
use super::sampling::to_world;
use super::shapes::ShapeHit;
use super::shapes::{axis_vector, sphere_point};
use super::texture::{reads_uv, texture_value};
use super::transform::{
    motion_shift, move_point, normal_to_world, point_to_world, transform_point,
};
use super::uv::surface_uv;
use crate::layout::*;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// A sampled light contribution toward a shading point `x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightSample {
    /// Unit direction from `x` toward the light.
    pub wi: Vec3,
    /// Incident radiance (area lights), or intensity / distance² (point), or irradiance
    /// (directional), arriving at `x` along `wi` when unoccluded.
    pub radiance: Vec3,
    /// Density of the sample including the light's choice: solid angle for area lights, the
    /// choice probability alone for delta lights.
    pub pdf: f32,
    /// Whether the light is a point or directional light (no MIS; the environment has MIS).
    pub delta: bool,
    /// The end of the shadow ray, unless `infinite`: the sampled point on the light's surface,
    /// or the point light's position.
    pub point: Vec3,
    /// The error bound of `point` (zero for a point light).
    pub point_err: Vec3,
    /// The unit normal of the light's surface at `point` (zero for a point light), to move the
    /// shadow ray's end off that surface.
    pub normal: Vec3,
    /// The shadow ray is unbounded (a directional light, the environment).
    pub infinite: bool,
}

/// The index of the light chosen by the alias method with the uniform numbers `u` and `v`.
pub fn pick_light(lights: &[LightRecord], count: u32, u: f32, v: f32) -> u32 {
    let i = ((u * count as f32) as u32).min(count - 1);
    let light = &lights[i as usize];
    if v < light.alias_prob {
        i
    } else {
        light.alias_index
    }
}

/// The emitted radiance of area light `index`'s primitive at the world-space point `p`; the
/// texture coordinates, when its texture reads them, from `still` (the point where the light is
/// at time 0: `p` itself for a still light) taken to object space (the face is the light's
/// place among its primitive's entries: a cuboid face, a mesh triangle).
fn area_emission(
    buffers: &SceneBuffers,
    index: u32,
    light: &LightRecord,
    p: Vec3,
    still: Vec3,
) -> Vec3 {
    let prim = &buffers.primitives[light.primitive as usize];
    let material = &buffers.materials[prim.material as usize];
    let mut uv = Vec2::ZERO;
    if reads_uv(material) {
        let object_p = if prim.transform == NONE {
            still
        } else {
            transform_point(
                &buffers.transforms[prim.transform as usize].object_from_world,
                still,
            )
        };
        let hit = ShapeHit {
            t: 0.0,
            p: object_p,
            n: Vec3::ZERO,
            err: Vec3::ZERO,
            front: true,
            face: index - prim.light,
        };
        uv = surface_uv(buffers, prim, &hit);
    }
    texture_value(buffers, material, p, uv)
}

/// Solid-angle density, at `x`, of choosing the point `y` on a parallelogram or triangle light
/// uniformly by area: distance² / (cos θ_light · area). Zero on the back side.
fn planar_pdf(light: &LightRecord, x: Vec3, y: Vec3) -> f32 {
    let n = Vec3::from(light.e1).cross(Vec3::from(light.e2));
    let n = n / n.length();
    let to = y - x;
    let dist2 = to.dot(to);
    let cos_light = -(to / dist2.sqrt()).dot(n);
    // Written so that a NaN cosine (x on the light) also gives zero.
    if cos_light > 0.0 {
        dist2 / (cos_light * light.radius_or_area)
    } else {
        0.0
    }
}

/// The cone a sphere light subtends at `x`: its unit axis, the distance to the centre, and
/// 1 - cos θ_max (as sin²θ_max / (1 + cos θ_max), which does not cancel for small spheres).
/// None when `x` is inside the sphere, whose front (outer) side it cannot see.
fn sphere_cone(light: &LightRecord, x: Vec3) -> Option<(Vec3, f32, f32)> {
    let to = Vec3::from(light.p) - x;
    let dist = to.length();
    let r = light.radius_or_area;
    if dist <= r {
        return None;
    }
    let sin2_max = (r * r) / (dist * dist);
    let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
    Some((to / dist, dist, sin2_max / (1.0 + cos_max)))
}

/// Samples light `index` toward the shading point `x` at time `time` with the uniform numbers
/// `u`, `v`. None when the light cannot contribute (its back side faces `x`, or `x` is inside a
/// sphere light). An area light's emission is looked up here, once, where the point is at
/// `time` (the twin has one call of `area_emission`, so that it is compiled once).
pub fn sample_light(
    buffers: &SceneBuffers,
    index: u32,
    x: Vec3,
    time: f32,
    u: f32,
    v: f32,
) -> Option<LightSample> {
    let light = &buffers.lights[index as usize];
    let shift = light_shift(buffers, light, time);
    // One call either way, as the twin makes it (x - 0 is x exactly).
    let ls = sample_still(buffers, index, x - shift.unwrap_or(Vec3::ZERO), u, v)?;
    if light.primitive == NONE {
        return Some(ls);
    }
    let (point, point_err) = match shift {
        Some(shift) => move_point(ls.point, ls.point_err, shift),
        None => (ls.point, ls.point_err),
    };
    Some(LightSample {
        radiance: area_emission(buffers, index, light, point, ls.point),
        point,
        point_err,
        ..ls
    })
}

/// The translation at `time` of the moving primitive behind the area light `light`; None for
/// a still one and for delta lights.
fn light_shift(buffers: &SceneBuffers, light: &LightRecord, time: f32) -> Option<Vec3> {
    if light.primitive == NONE {
        return None;
    }
    let prim = &buffers.primitives[light.primitive as usize];
    if prim.transform == NONE {
        return None;
    }
    motion_shift(&buffers.transforms[prim.transform as usize], time)
}

/// `sample_light` of a light where it is at time 0 (a still light at any time), an area
/// light's radiance left zero (`sample_light` looks it up).
fn sample_still(
    buffers: &SceneBuffers,
    index: u32,
    x: Vec3,
    u: f32,
    v: f32,
) -> Option<LightSample> {
    let light = &buffers.lights[index as usize];
    let p = Vec3::from(light.p);
    match light.kind {
        LIGHT_PARALLELOGRAM | LIGHT_TRIANGLE => {
            let (s, t) = if light.kind == LIGHT_TRIANGLE {
                // Uniform by area: (1 - √u, √u(1 - v), √u·v) as barycentrics.
                let su = u.sqrt();
                (su * (1.0 - v), su * v)
            } else {
                (u, v)
            };
            let y = p + Vec3::from(light.e1) * s + Vec3::from(light.e2) * t;
            let pdf = planar_pdf(light, x, y);
            if pdf <= 0.0 {
                return None;
            }
            let (point, point_err, normal) = if light.kind == LIGHT_TRIANGLE {
                // World-space vertices: y is a point of the triangle's plane within γ₃ of its
                // terms (two sums and a product), and the record's edges were rounded once;
                // a mesh triangle's vertices were placed by a transform, within `point_err`.
                let (e1, e2) = (Vec3::from(light.e1), Vec3::from(light.e2));
                let err = gamma(5.0) * (p.abs() + e1.abs() * s + e2.abs() * t)
                    + Vec3::splat(light.point_err);
                let n = e1.cross(e2);
                (y, err, n / n.length())
            } else {
                on_face(buffers, index, y)
            };
            let to = point - x;
            Some(LightSample {
                wi: to / to.length(),
                radiance: Vec3::ZERO,
                pdf: light.pmf * pdf,
                delta: false,
                point,
                point_err,
                normal,
                infinite: false,
            })
        }
        LIGHT_SPHERE => {
            if buffers.primitives[light.primitive as usize].kind & FLAG_FLIP_FACE != 0 {
                // Its front side is the inside: nothing outside sees it emit.
                return None;
            }
            let (axis, dist, one_minus_cos_max) = sphere_cone(light, x)?;
            let one_minus_cos = u * one_minus_cos_max;
            let cos = 1.0 - one_minus_cos;
            let sin = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
            let phi = 2.0 * PI * v;
            let wi = to_world(axis, Vec3::new(sin * phi.cos(), sin * phi.sin(), cos));
            let wi = wi / wi.length();
            // The nearer intersection of the sampled direction with the sphere.
            let r = light.radius_or_area;
            let t = dist * cos - (r * r - dist * dist * sin * sin).max(0.0).sqrt();
            // Projected onto the sphere, as its intersection's hits are: for a small, far sphere
            // the distance above cancels.
            let (point, point_err, normal) = on_sphere(buffers, light, x + wi * t);
            Some(LightSample {
                wi,
                radiance: Vec3::ZERO,
                pdf: light.pmf / (2.0 * PI * one_minus_cos_max),
                delta: false,
                point,
                point_err,
                normal,
                infinite: false,
            })
        }
        LIGHT_POINT => {
            let to = p - x;
            let dist2 = to.dot(to);
            Some(LightSample {
                wi: to / dist2.sqrt(),
                radiance: Vec3::from(light.emission) / dist2,
                pdf: light.pmf,
                delta: true,
                point: p,
                point_err: Vec3::ZERO,
                normal: Vec3::ZERO,
                infinite: false,
            })
        }
        LIGHT_DIRECTIONAL => Some(LightSample {
            wi: -Vec3::from(light.e1),
            radiance: Vec3::from(light.emission),
            pdf: light.pmf,
            delta: true,
            point: Vec3::ZERO,
            point_err: Vec3::ZERO,
            normal: Vec3::ZERO,
            infinite: true,
        }),
        LIGHT_ENVIRONMENT => {
            let (wi, radiance, pdf) = sample_environment(buffers, light, u, v)?;
            Some(LightSample {
                wi,
                radiance,
                pdf,
                delta: false,
                point: Vec3::ZERO,
                point_err: Vec3::ZERO,
                normal: Vec3::ZERO,
                infinite: true,
            })
        }
        _ => unreachable!("layout writes only the LIGHT_* kinds"),
    }
}

/// The point of the rectangle or cuboid face behind entry `index` (a PARALLELOGRAM) at the
/// record's point `y`, its error bound and unit normal: in object space the face is a plane
/// of one axis, so the point is set onto it exactly there (no error), and the transform adds
/// its own error on the way back (`point_to_world`).
fn on_face(buffers: &SceneBuffers, index: u32, y: Vec3) -> (Vec3, Vec3, Vec3) {
    let light = &buffers.lights[index as usize];
    let prim = &buffers.primitives[light.primitive as usize];
    let transform = (prim.transform != NONE).then(|| &buffers.transforms[prim.transform as usize]);
    let mut q = transform.map_or(y, |t| transform_point(&t.object_from_world, y));
    let d = prim.data;
    let (axis, position, sign) = if prim.kind & SHAPE_KIND_MASK == SHAPE_RECT {
        (d[1][1] as u32, d[1][0], 1.0)
    } else {
        // A cuboid: entries follow the faces -X, +X, -Y, +Y, -Z, +Z from `prim.light`.
        let face = index - prim.light;
        let axis = face / 2;
        let corner = if face % 2 == 1 { d[1] } else { d[0] };
        (
            axis,
            corner[axis as usize],
            if face % 2 == 1 { 1.0 } else { -1.0 },
        )
    };
    q[axis as usize] = position;
    let n = axis_vector(axis, sign);
    match transform {
        None => (q, Vec3::ZERO, n),
        Some(t) => {
            let (p, err) = point_to_world(t, q, Vec3::ZERO);
            let n = normal_to_world(t, n);
            (p, err, n / n.length())
        }
    }
}

/// The point of the sphere light `light`'s primitive in the direction of `q` from its centre,
/// its error bound and unit normal (`sphere_point`, in object space).
fn on_sphere(buffers: &SceneBuffers, light: &LightRecord, q: Vec3) -> (Vec3, Vec3, Vec3) {
    let prim = &buffers.primitives[light.primitive as usize];
    let (center, radius) = (Vec3::from_slice(&prim.data[0][..3]), prim.data[0][3]);
    if prim.transform == NONE {
        let (p, n, err) = sphere_point(center, radius, q);
        return (p, err, n);
    }
    let t = &buffers.transforms[prim.transform as usize];
    let (p, n, err) = sphere_point(center, radius, transform_point(&t.object_from_world, q));
    let (p, err) = point_to_world(t, p, err);
    let n = normal_to_world(t, n);
    (p, err, n / n.length())
}

/// The density with which `sample_light` (light choice included) would have produced the point
/// `y` of light `index`'s surface from `x`, in solid angle: the light strategy's density for a
/// BSDF-sampled ray that hit the emitter at time `time` (both points moved back by the light's
/// translation then, as `sample_light` samples it).
pub fn light_pdf(buffers: &SceneBuffers, index: u32, x: Vec3, y: Vec3, time: f32) -> f32 {
    let light = &buffers.lights[index as usize];
    let shift = light_shift(buffers, light, time).unwrap_or(Vec3::ZERO);
    let (x, y) = (x - shift, y - shift);
    match light.kind {
        LIGHT_PARALLELOGRAM | LIGHT_TRIANGLE => light.pmf * planar_pdf(light, x, y),
        LIGHT_SPHERE => match sphere_cone(light, x) {
            Some((_, _, one_minus_cos_max)) => light.pmf / (2.0 * PI * one_minus_cos_max),
            None => 0.0,
        },
        // Delta lights are never hit by a ray.
        _ => 0.0,
    }
}
