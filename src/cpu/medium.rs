//! Homogeneous participating media (records of kind `MATERIAL_MEDIUM`): free-flight distance
//! sampling, the Henyey–Greenstein phase function and its sampling, and the transmittance of a
//! shadow ray, followed through the index-matched boundaries it crosses. The twin of
//! `shaders/medium.wgsl`.
//!
//! The path's medium is one record index (NONE: vacuum). A ray that crosses a medium's
//! boundary (an index-matched `MATERIAL_INTERFACE`, or a refraction through a dielectric)
//! from its front (outer) side enters the boundary's `medium`; from its back side it leaves
//! into the fog (`SceneHeader::fog`), the medium outside every boundary. So a boundary may be
//! any closed shape, convex or not (a ray leaves and re-enters it as often as it crosses it),
//! and a medium may fill glass; media inside other media's boundaries do not nest (inside a
//! boundary the medium is that boundary's alone).

use super::intersect::{boundary_hit, query_scene};
use super::lights::LightSample;
use super::ray::{offset_ray_origin, spawn_ray_to, Ray, SHADOW_EPSILON, T_FAR};
use super::sampling::to_world;
use crate::layout::{MaterialRecord, SceneBuffers, MATERIAL_INTERFACE, NONE};
use glam::Vec3;
use std::f32::consts::PI;

/// The most surfaces a shadow ray is followed through (index-matched boundaries); a shadow ray
/// that would cross more counts as blocked. Each crossing is one more ray traced.
pub const MEDIUM_CROSSINGS: u32 = 8;

/// The medium a path starts in (at the camera): the fog, or NONE for vacuum. A scene laid out
/// without media (`header.media` 0) has none, whatever its header's `fog` holds.
pub fn start_medium(buffers: &SceneBuffers) -> u32 {
    if buffers.header.media == 0 {
        NONE
    } else {
        buffers.header.fog
    }
}

/// The medium on the far side of a surface of `material` that a ray crosses, arriving on its
/// front side when `front`: the material's own medium (NONE for clear glass) going in, the fog
/// going out.
pub fn crossed_medium(buffers: &SceneBuffers, material: &MaterialRecord, front: bool) -> u32 {
    if front {
        material.medium
    } else {
        buffers.header.fog
    }
}

/// The distance to the next interaction in a medium of density `density` with the uniform
/// number `u`: -ln(1 - u) / σ_t, distributed as σ_t·exp(-σ_t·s). Some when it falls before
/// `t_end` (the distance to the surface ahead, or T_FAR), so that the path interacts there;
/// a density of 0 (vacuum) never interacts.
pub fn free_flight(density: f32, t_end: f32, u: f32) -> Option<f32> {
    if density <= 0.0 {
        return None;
    }
    let s = -ln(1.0 - u) / density;
    (s < t_end).then_some(s)
}

/// The natural logarithm of a normal, positive `x`, in f32 arithmetic alone (no library call,
/// so that the twin computes the same bits whatever its GPU's `log`): x = m·2^e with m in
/// [√½, √2), and ln m = 2·atanh(f / (2 + f)) for f = m - 1 by its series to the ninth power
/// (|f / (2 + f)| ≤ 0.172: the next term is below 2^-26 of the sum).
pub fn ln(x: f32) -> f32 {
    let bits = x.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > std::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let s2 = s * s;
    let series = 1.0 + s2 * (1.0 / 3.0 + s2 * (0.2 + s2 * (1.0 / 7.0 + s2 * (1.0 / 9.0))));
    e as f32 * std::f32::consts::LN_2 + 2.0 * s * series
}

/// The Henyey–Greenstein phase function of asymmetry `g` for the cosine `cos` between the
/// direction of travel and the scattered direction (per steradian; 1 / 4π for g = 0).
pub fn phase_hg(g: f32, cos: f32) -> f32 {
    let denom = 1.0 + g * g - 2.0 * g * cos;
    (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
}

/// A direction scattered from the direction of travel `d` (unit) with density
/// `phase_hg(g, cos)`, by the inverse of its distribution in cos θ: cos θ = (1 + g² -
/// ((1 - g²) / (1 - g + 2g·u))²) / 2g (uniform, 1 - 2u, for |g| < 1e-3). Returns the direction
/// and its density (the phase function's value: its sampling weight is 1).
pub fn sample_hg(g: f32, d: Vec3, u: f32, v: f32) -> (Vec3, f32) {
    let cos = if g.abs() < 1e-3 {
        1.0 - 2.0 * u
    } else {
        let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
        (1.0 + g * g - s * s) / (2.0 * g)
    };
    let cos = cos.clamp(-1.0, 1.0);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * v;
    let wi = to_world(d, Vec3::new(sin * phi.cos(), sin * phi.sin(), cos));
    (wi / wi.length(), phase_hg(g, cos))
}

/// The fraction of the light of `ls` that reaches the start of the shadow ray `shadow`, which
/// starts in `medium`: 0 when an opaque surface (or glass) is in the way, else the product of
/// exp(-σ_t·length) over the segments it travels in each medium, crossing index-matched
/// boundaries (each crossing traced as one more ray from the boundary's far side). One query a
/// crossing, the same call either way, as the twin has it (so that the kernel inlines one): an
/// any-hit query without media in the scene, which stops at the first occluder; else a closest
/// hit, each boundary in turn. Returns it and the rays traced.
pub fn shadow_transmittance(
    buffers: &SceneBuffers,
    shadow: Ray,
    ls: &LightSample,
    medium: u32,
) -> (f32, u32) {
    let (t_max, t_miss) = if ls.infinite {
        (T_FAR, T_FAR)
    } else {
        (1.0 - SHADOW_EPSILON, 1.0)
    };
    let (mut ray, mut medium, mut tr) = (shadow, medium, 1.0f32);
    for crossing in 0..MEDIUM_CROSSINGS {
        let rays = crossing + 1;
        let any = buffers.header.media == 0;
        let q = query_scene(buffers, &ray, t_max, any);
        if any {
            return (if q.is_some() { 0.0 } else { 1.0 }, rays);
        }
        let hit = boundary_hit(buffers, q, &ray);
        if medium != NONE {
            // Without a hit the segment runs to the light's point (t = 1) or to infinity.
            let t = hit.map_or(t_miss, |h| h.t);
            let density = buffers.materials[medium as usize].param;
            tr *= (-(density * (t * ray.direction.length()))).exp();
        }
        let Some(h) = hit else {
            return (tr, rays);
        };
        let material = &buffers.materials[h.material as usize];
        if material.kind != MATERIAL_INTERFACE || tr <= 0.0 {
            return (0.0, rays);
        }
        medium = crossed_medium(buffers, material, h.front);
        ray = if ls.infinite {
            Ray {
                origin: offset_ray_origin(h.p, h.err, h.normal, ls.wi),
                direction: ls.wi,
                time: ray.time,
            }
        } else {
            let time = ray.time;
            spawn_ray_to(
                h.p,
                h.err,
                h.normal,
                ls.point,
                ls.point_err,
                ls.normal,
                time,
            )
        };
    }
    (0.0, MEDIUM_CROSSINGS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn henyey_greenstein_integrates_to_one_and_its_samples_follow_it() {
        // ∫ p dω = 2π ∫ p(cos) dcos over [-1, 1], by the midpoint rule on 20000 cells.
        for g in [-0.7f32, -0.2, 0.0, 0.3, 0.9] {
            let n = 20_000;
            let total: f64 = (0..n)
                .map(|i| {
                    let cos = -1.0 + (i as f64 + 0.5) * 2.0 / n as f64;
                    2.0 * std::f64::consts::PI * phase_hg(g, cos as f32) as f64 * 2.0 / n as f64
                })
                .sum();
            assert!((total - 1.0).abs() < 2e-3, "g {g}: {total}");
            // The mean cosine of the samples is g (a property of Henyey–Greenstein); over
            // 4096 stratified numbers it is within 1e-2.
            let d = Vec3::new(0.3, -0.4, 0.866).normalize();
            let k = 4096;
            let mean: f32 = (0..k)
                .map(|i| {
                    let (wi, pdf) = sample_hg(g, d, (i as f32 + 0.5) / k as f32, 0.37);
                    assert!((pdf - phase_hg(g, wi.dot(d))).abs() <= 1e-3 * pdf);
                    wi.dot(d)
                })
                .sum::<f32>()
                / k as f32;
            assert!((mean - g).abs() < 1e-2, "g {g}: mean cosine {mean}");
        }
    }

    #[test]
    fn the_logarithm_is_accurate_to_a_few_rounding_units() {
        let mut worst = 0.0f64;
        for i in 1..=100_000u32 {
            // From 2^-23 to 1, as 1 - u takes them, and beyond.
            let x = (i as f32 / 100_000.0).powi(7) * 3.0 + f32::EPSILON;
            let exact = f64::from(x).ln();
            let err = (f64::from(ln(x)) - exact).abs() / exact.abs().max(1.0);
            worst = worst.max(err);
        }
        // Observed 1.1e-7 (about two rounding units); 4e-7 is asked.
        assert!(worst < 4e-7, "{worst:e}");
        assert_eq!(ln(1.0), 0.0);
    }

    #[test]
    fn free_flight_distances_are_exponential() {
        // P(s < t) = 1 - exp(-σ t): u = 1 - exp(-σ t) lands exactly on t.
        let (sigma, t) = (0.25f32, 3.0f32);
        let u = 1.0 - (-sigma * t).exp();
        let s = free_flight(sigma, T_FAR, u).unwrap();
        assert!((s - t).abs() < 1e-5 * t, "{s}");
        assert_eq!(free_flight(sigma, 2.9, u), None);
        assert_eq!(free_flight(0.0, T_FAR, 0.5), None);
    }
}
