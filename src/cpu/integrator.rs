//! The path tracer: one pixel sample's path from the camera, with next-event estimation at
//! every Lambertian vertex and multiple importance sampling (power heuristic) against BSDF
//! sampling for area lights, Russian roulette after three bounces, and a cut at
//! `header.max_depth` bounces. The twin of `shaders/integrator.wgsl`.

use super::camera::camera_ray;
use super::features::{is_specular, FeatureTrack};
use super::intersect::{closest_hit, occluded};
use super::lights::{light_pdf, pick_light, sample_light};
use super::material::{lambertian_f, scatter};
use super::ray::{offset_point, Ray, T_FAR};
use super::rng::*;
use super::sample::Sample;
use super::sampling::power_heuristic;
use super::texture::texture_value;
use crate::layout::*;
use glam::Vec3;

/// Bounces after which Russian roulette may end a path.
pub const ROULETTE_DEPTH: u32 = 3;

/// Traces one sample of pixel (px, py) (row 0 at the top) with the absolute sample index
/// `sample`. Deterministic in its arguments and `header.seed`. The radiance is returned as
/// traced: a NaN, infinite or negative one is dropped and counted by the caller (`film::fixed`).
/// The sample's feature values (`features`) are gathered on the way.
pub fn trace_sample(buffers: &SceneBuffers, px: u32, py: u32, sample: u32) -> Sample {
    let header = &buffers.header;
    let key = path_key(header.seed, px, py, sample);
    let mut ray = camera_ray(&buffers.camera, header, px, py, key);
    let mut rays = 0u32;
    let mut radiance = Vec3::ZERO;
    let mut throughput = Vec3::ONE;
    // The previous vertex: whether it was specular (or the camera), its point and the
    // solid-angle density of the direction it sampled, for MIS on an emitter hit.
    let mut specular = true;
    let mut prev_point = ray.origin;
    let mut prev_pdf = 0.0f32;
    let mut features = FeatureTrack::new();
    for depth in 0..header.max_depth {
        // Counted here, when traced: the ray spawned at the last bounce never is.
        rays += 1;
        let Some(hit) = closest_hit(buffers, &ray, T_FAR) else {
            radiance += throughput * Vec3::from(header.ambient);
            features.miss(Vec3::from(header.ambient));
            if depth == 0 {
                features.emitted(Vec3::from(header.ambient));
            }
            break;
        };
        if depth == 0 {
            features.first_hit(&buffers.camera, ray.direction, hit.t);
        }
        let prim = &buffers.primitives[hit.primitive as usize];
        let material = &buffers.materials[prim.material as usize];
        if material.kind == MATERIAL_DIFFUSE_LIGHT {
            // Emitters emit from the front side only, and do not scatter.
            if ray.direction.dot(hit.normal) < 0.0 {
                let emitted = texture_value(&buffers.textures[material.texture as usize], hit.p);
                let weight = if specular || prim.light == NONE {
                    1.0
                } else {
                    let pdf = light_pdf(buffers, prim.light + hit.face, prev_point, hit.p);
                    power_heuristic(prev_pdf, pdf)
                };
                radiance += throughput * emitted * weight;
                features.surface(emitted, hit.normal, ray.direction);
                if depth == 0 {
                    features.emitted(emitted);
                }
            }
            // Seen from behind, an emitter is black.
            features.surface(Vec3::ZERO, hit.normal, ray.direction);
            break;
        }
        let albedo = if material.texture == NONE {
            Vec3::ONE
        } else {
            texture_value(&buffers.textures[material.texture as usize], hit.p)
        };
        let specular_surface = is_specular(material);
        if !specular_surface {
            features.surface(albedo, hit.normal, ray.direction);
        }
        let bounce = depth + 1;
        // Light sampling, only where the path may still continue, so that both strategies
        // cover the same path lengths.
        if material.kind == MATERIAL_LAMBERTIAN
            && header.light_count > 0
            && bounce < header.max_depth
        {
            let facing = if ray.direction.dot(hit.normal) < 0.0 {
                hit.normal
            } else {
                -hit.normal
            };
            let index = pick_light(
                &buffers.lights,
                header.light_count,
                random_f32(key, bounce, DIM_LIGHT_PICK),
                random_f32(key, bounce, DIM_LIGHT_ALIAS),
            );
            let sampled = sample_light(
                buffers,
                index,
                hit.p,
                random_f32(key, bounce, DIM_LIGHT_U),
                random_f32(key, bounce, DIM_LIGHT_V),
            );
            if let Some(ls) = sampled {
                let cos = ls.wi.dot(facing);
                let energetic = ls.radiance.max_element() > 0.0;
                if cos > 0.0 && ls.pdf > 0.0 && energetic {
                    let origin = offset_point(hit.p, facing);
                    rays += 1;
                    let blocked = if ls.infinite {
                        occluded(
                            buffers,
                            &Ray {
                                origin,
                                direction: ls.wi,
                            },
                            T_FAR,
                        )
                    } else {
                        occluded(
                            buffers,
                            &Ray {
                                origin,
                                direction: ls.target - origin,
                            },
                            1.0,
                        )
                    };
                    if !blocked {
                        let weight = if ls.delta {
                            1.0
                        } else {
                            power_heuristic(ls.pdf, cos * std::f32::consts::FRAC_1_PI)
                        };
                        radiance += throughput
                            * lambertian_f(albedo)
                            * ls.radiance
                            * (cos * weight / ls.pdf);
                    }
                }
            }
        }
        let Some(s) = scatter(material, albedo, ray.direction, hit.normal, key, bounce) else {
            break;
        };
        throughput *= s.attenuation;
        if specular_surface {
            features.through(s.attenuation);
        }
        specular = s.specular;
        prev_point = hit.p;
        prev_pdf = s.pdf;
        if depth >= ROULETTE_DEPTH {
            let survival = throughput.max_element().min(1.0);
            if random_f32(key, bounce, DIM_ROULETTE) >= survival {
                break;
            }
            throughput /= survival;
        }
        // Leave on the side the new direction goes to.
        let side = if s.direction.dot(hit.normal) > 0.0 {
            hit.normal
        } else {
            -hit.normal
        };
        ray = Ray {
            origin: offset_point(hit.p, side),
            direction: s.direction,
        };
    }
    Sample {
        radiance,
        rays,
        features: features.features,
    }
}
