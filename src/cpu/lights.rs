//! Next-event estimation: choosing a light by the alias table, sampling a point or direction on
//! it, and the solid-angle density of that sampling for multiple importance sampling. Area
//! lights emit their primitive's material texture from their front side only.

use super::ray::offset_point;
use super::sampling::to_world;
use super::texture::texture_value;
use crate::layout::*;
use glam::Vec3;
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
    /// Whether the light is a point or directional light (no MIS).
    pub delta: bool,
    /// The end of the shadow ray (already moved off an area light's surface), unless
    /// `infinite`.
    pub target: Vec3,
    /// The shadow ray is unbounded (a directional light).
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

/// The emitted radiance of an area light's primitive at `p`.
fn area_emission(buffers: &SceneBuffers, light: &LightRecord, p: Vec3) -> Vec3 {
    let prim = &buffers.primitives[light.primitive as usize];
    let material = &buffers.materials[prim.material as usize];
    texture_value(material, p)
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

/// Samples light `index` toward the shading point `x` with the uniform numbers `u`, `v`. None
/// when the light cannot contribute (its back side faces `x`, or `x` is inside a sphere light).
pub fn sample_light(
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
            let n = Vec3::from(light.e1).cross(Vec3::from(light.e2));
            let to = y - x;
            Some(LightSample {
                wi: to / to.length(),
                radiance: area_emission(buffers, light, y),
                pdf: light.pmf * pdf,
                delta: false,
                target: offset_point(y, n / n.length()),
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
            // Projected back onto the sphere, as its intersection is: for a small, far sphere
            // the distance above cancels, and a point left inside would shadow itself.
            let toward = x + wi * t - p;
            let n = toward / toward.length();
            let y = p + n * r;
            Some(LightSample {
                wi,
                radiance: area_emission(buffers, light, y),
                pdf: light.pmf / (2.0 * PI * one_minus_cos_max),
                delta: false,
                target: offset_point(y, n),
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
                target: p,
                infinite: false,
            })
        }
        LIGHT_DIRECTIONAL => Some(LightSample {
            wi: -Vec3::from(light.e1),
            radiance: Vec3::from(light.emission),
            pdf: light.pmf,
            delta: true,
            target: Vec3::ZERO,
            infinite: true,
        }),
        _ => unreachable!("layout writes only the LIGHT_* kinds"),
    }
}

/// The density with which `sample_light` (light choice included) would have produced the point
/// `y` of light `index`'s surface from `x`, in solid angle: the light strategy's density for a
/// BSDF-sampled ray that hit the emitter.
pub fn light_pdf(buffers: &SceneBuffers, index: u32, x: Vec3, y: Vec3) -> f32 {
    let light = &buffers.lights[index as usize];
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
