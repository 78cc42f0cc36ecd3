//! The path tracer: one pixel sample's path from the camera, with next-event estimation at
//! every Lambertian vertex and multiple importance sampling (power heuristic) against BSDF
//! sampling for area lights and the environment, Russian roulette after three bounces, and a cut at
//! `header.max_depth` bounces. The twin of `shaders/integrator.wgsl`, function for function:
//! `trace_sample` walks the path, `emitted` weighs the light a path finds by itself,
//! `direct_light` samples a light, `roulette` decides whether the path goes on, and
//! `spawn_ray` starts the next segment off the surface.

use super::camera::camera_ray;
use super::environment::escaped;
use super::features::{is_specular, FeatureTrack};
use super::intersect::{closest_hit, occluded, Hit};
use super::lights::{light_pdf, pick_light, sample_light};
use super::material::{lambertian_f, scatter};
use super::ray::{offset_ray_origin, spawn_ray_to, Ray, SHADOW_EPSILON, T_FAR};
use super::rng::*;
use super::sample::Sample;
use super::sampling::power_heuristic;
use super::texture::texture_value;
use crate::layout::*;
use glam::Vec3;

/// Bounces after which Russian roulette may end a path.
pub const ROULETTE_DEPTH: u32 = 3;

/// The highest probability with which Russian roulette lets a path go on (as Mitsuba's
/// integrators do): a path of throughput 1, as in a closed white room, still ends after about
/// 1 / (1 - 0.95) = 20 more bounces instead of running to `maxDepth`.
pub const ROULETTE_MAX_SURVIVAL: f32 = 0.95;

/// What the path has gathered so far, and what MIS needs of its previous vertex.
struct Path {
    radiance: Vec3,
    throughput: Vec3,
    /// The previous vertex was specular (or the camera): emission found now counts in full.
    specular: bool,
    /// The previous vertex's point and the solid-angle density of the direction it sampled.
    prev_point: Vec3,
    prev_pdf: f32,
    rays: u32,
}

/// Traces one sample of pixel (px, py) (row 0 at the top) with the absolute sample index
/// `sample`. Deterministic in its arguments and `header.seed`. The radiance is returned as
/// traced: a NaN, infinite or negative one is dropped and counted by the caller (`film::fixed`).
/// The sample's feature values (`features`) are gathered on the way.
pub fn trace_sample(buffers: &SceneBuffers, px: u32, py: u32, sample: u32) -> Sample {
    let header = &buffers.header;
    let key = path_key(header.seed, px, py, sample);
    let mut ray = camera_ray(&buffers.camera, header, px, py, key);
    let mut path = Path {
        radiance: Vec3::ZERO,
        throughput: Vec3::ONE,
        specular: true,
        prev_point: ray.origin,
        prev_pdf: 0.0,
        rays: 0,
    };
    let mut features = FeatureTrack::new();
    for depth in 0..header.max_depth {
        // Counted here, when traced: the ray spawned at the last bounce never is.
        path.rays += 1;
        let Some(hit) = closest_hit(buffers, &ray, T_FAR) else {
            let (seen, weighted) = escaped(buffers, ray.direction, path.specular, path.prev_pdf);
            path.radiance += path.throughput * weighted;
            features.miss(seen);
            if depth == 0 {
                features.emitted(seen);
            }
            break;
        };
        if depth == 0 {
            features.first_hit(&buffers.camera, ray.direction, hit.t);
        }
        let material = &buffers.materials[hit.material as usize];
        if material.kind == MATERIAL_DIFFUSE_LIGHT {
            // Emitters do not scatter; seen from behind, one is black.
            let (emission, weight) = emitted(buffers, &path, &hit, ray.time);
            path.radiance += path.throughput * emission * weight;
            features.surface(emission, (hit.normal, hit.shading_normal), ray.direction);
            if depth == 0 {
                features.emitted(emission);
            }
            break;
        }
        let albedo = if material.texture == NONE {
            Vec3::ONE
        } else {
            texture_value(buffers, material, hit.p, hit.uv)
        };
        let specular_surface = is_specular(material);
        if !specular_surface {
            features.surface(albedo, (hit.normal, hit.shading_normal), ray.direction);
        }
        let bounce = depth + 1;
        // Light sampling, only where the path may still continue, so that both strategies
        // cover the same path lengths.
        if material.kind == MATERIAL_LAMBERTIAN
            && header.light_count > 0
            && bounce < header.max_depth
        {
            let (light, rays) = direct_light(buffers, &hit, albedo, ray.time, key, bounce);
            path.radiance += path.throughput * light;
            path.rays += rays;
        }
        let Some(s) = scatter(
            material,
            albedo,
            ray.direction,
            (hit.normal, hit.shading_normal),
            hit.front,
            key,
            bounce,
        ) else {
            break;
        };
        path.throughput *= s.attenuation;
        if specular_surface {
            features.through(s.attenuation);
        }
        path.specular = s.specular;
        path.prev_point = hit.p;
        path.prev_pdf = s.pdf;
        if depth >= ROULETTE_DEPTH {
            let survival = roulette(path.throughput, key, bounce);
            if survival == 0.0 {
                break;
            }
            path.throughput /= survival;
        }
        ray = spawn_ray(&hit, s.direction, ray.time);
    }
    Sample {
        radiance: path.radiance,
        rays: path.rays,
        features: features.features,
    }
}

/// The radiance a path finds when it hits an emitter by itself, and its weight against light
/// sampling: an emitter emits from its front side only (its shape's outer side, or the inner
/// one with `FLAG_FLIP_FACE`), in full after a specular vertex or when it is not in the light
/// table, else with the power heuristic weight of the BSDF's density against the light's (the
/// light taken where it is at the path's `time`).
fn emitted(buffers: &SceneBuffers, path: &Path, hit: &Hit, time: f32) -> (Vec3, f32) {
    let prim = &buffers.primitives[hit.primitive as usize];
    let material = &buffers.materials[hit.material as usize];
    if hit.front == (prim.kind & FLAG_FLIP_FACE != 0) {
        return (Vec3::ZERO, 0.0);
    }
    let emission = texture_value(buffers, material, hit.p, hit.uv);
    if path.specular || prim.light == NONE {
        return (emission, 1.0);
    }
    let pdf = light_pdf(buffers, prim.light + hit.face, path.prev_point, hit.p, time);
    (emission, power_heuristic(path.prev_pdf, pdf))
}

/// Next-event estimation at a Lambertian vertex: one light chosen by the alias table and
/// sampled, its shadow ray traced from the side of the surface the path arrived on to a point
/// moved off the light's surface (for a directional light, out to infinity). The BSDF's cosine
/// is the shading normal's; the light must also be above the surface itself, where the shadow
/// ray starts. One scene query either way, as the twin makes it (so that the kernel inlines the
/// query once). A moving light is sampled where it is at the path's `time`, and the shadow ray
/// travels at that time. Returns the contribution (before the path's throughput) and the rays
/// cast (0 or 1).
fn direct_light(
    buffers: &SceneBuffers,
    hit: &Hit,
    albedo: Vec3,
    time: f32,
    key: u32,
    bounce: u32,
) -> (Vec3, u32) {
    let (facing, facing_shading) = if hit.front {
        (hit.normal, hit.shading_normal)
    } else {
        (-hit.normal, -hit.shading_normal)
    };
    let index = pick_light(
        &buffers.lights,
        buffers.header.light_count,
        random_f32(key, bounce, DIM_LIGHT_PICK),
        random_f32(key, bounce, DIM_LIGHT_ALIAS),
    );
    let sampled = sample_light(
        buffers,
        index,
        hit.p,
        time,
        random_f32(key, bounce, DIM_LIGHT_U),
        random_f32(key, bounce, DIM_LIGHT_V),
    );
    let Some(ls) = sampled else {
        return (Vec3::ZERO, 0);
    };
    let cos = ls.wi.dot(facing_shading);
    let above = ls.wi.dot(facing) > 0.0;
    if cos <= 0.0 || !above || ls.pdf <= 0.0 || ls.radiance.max_element() <= 0.0 {
        return (Vec3::ZERO, 0);
    }
    let (shadow, shadow_t) = if ls.infinite {
        let origin = offset_ray_origin(hit.p, hit.err, hit.normal, ls.wi);
        let shadow = Ray {
            origin,
            direction: ls.wi,
            time,
        };
        (shadow, T_FAR)
    } else {
        let shadow = spawn_ray_to(
            hit.p,
            hit.err,
            hit.normal,
            ls.point,
            ls.point_err,
            ls.normal,
            time,
        );
        (shadow, 1.0 - SHADOW_EPSILON)
    };
    if occluded(buffers, &shadow, shadow_t) {
        return (Vec3::ZERO, 1);
    }
    let weight = if ls.delta {
        1.0
    } else {
        power_heuristic(ls.pdf, cos * std::f32::consts::FRAC_1_PI)
    };
    (
        lambertian_f(albedo) * ls.radiance * (cos * weight / ls.pdf),
        1,
    )
}

/// Russian roulette with the numbers of `bounce`: the path goes on with probability
/// min(max throughput, `ROULETTE_MAX_SURVIVAL`). Returns that probability, by which the caller
/// divides the throughput so the estimate stays unbiased, or 0 when the path ends.
fn roulette(throughput: Vec3, key: u32, bounce: u32) -> f32 {
    let survival = throughput.max_element().min(ROULETTE_MAX_SURVIVAL);
    if random_f32(key, bounce, DIM_ROULETTE) >= survival {
        return 0.0;
    }
    survival
}

/// The ray that leaves the hit in `direction`: its origin moved off the surface, by the hit's
/// error bound, to the side the direction goes to, at the path's `time`.
fn spawn_ray(hit: &Hit, direction: Vec3, time: f32) -> Ray {
    Ray {
        origin: offset_ray_origin(hit.p, hit.err, hit.normal, direction),
        direction,
        time,
    }
}
