//! Scattering at a surface: Lambertian (cosine-weighted), metal with fuzz, dielectric (Snell's
//! law, Schlick's Fresnel approximation, total internal reflection). Emitters do not scatter.
//! Every material here is two-sided; knows nothing of lights or the BVH.

use super::rng::{random_f32, DIM_BSDF_U, DIM_BSDF_V, DIM_BSDF_W};
use super::sampling::{cosine_hemisphere, unit_ball};
use crate::layout::{MaterialRecord, MATERIAL_DIELECTRIC, MATERIAL_LAMBERTIAN, MATERIAL_METAL};
use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

/// A sampled continuation of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scatter {
    /// Unit direction of the new ray.
    pub direction: Vec3,
    /// Factor on the path throughput: f·cos/pdf for the sampled direction.
    pub attenuation: Vec3,
    /// Solid-angle density of the direction for Lambertian; 0 for the specular ones.
    pub pdf: f32,
    /// Whether the sample is specular (metal, dielectric): no light sampling at this vertex, and
    /// emission seen by the new ray counts with weight 1.
    pub specular: bool,
}

/// Lambertian BSDF value (albedo / π); the density of a direction is cos θ / π.
pub fn lambertian_f(albedo: Vec3) -> Vec3 {
    albedo * FRAC_1_PI
}

/// Mirror reflection of `d` about `n`.
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - n * (2.0 * d.dot(n))
}

/// Schlick's approximation of the Fresnel reflectance for `cosine` of the incident angle and
/// relative index `ratio`.
pub fn schlick(cosine: f32, ratio: f32) -> f32 {
    let r0 = (1.0 - ratio) / (1.0 + ratio);
    let r0 = r0 * r0;
    let m = 1.0 - cosine;
    r0 + (1.0 - r0) * (m * m * m * m * m)
}

/// Samples the material at a point whose front normal is `normal`, hit by the unit direction
/// `d`, with the numbers of `bounce`. None when the path is absorbed (a fuzzed metal ray below
/// the surface).
pub fn scatter(
    material: &MaterialRecord,
    albedo: Vec3,
    d: Vec3,
    normal: Vec3,
    key: u32,
    bounce: u32,
) -> Option<Scatter> {
    // Two-sided: the normal on the side the ray came from.
    let front = d.dot(normal) < 0.0;
    let n = if front { normal } else { -normal };
    let u = random_f32(key, bounce, DIM_BSDF_U);
    let v = random_f32(key, bounce, DIM_BSDF_V);
    let w = random_f32(key, bounce, DIM_BSDF_W);
    match material.kind {
        MATERIAL_LAMBERTIAN => {
            let wi = cosine_hemisphere(n, u, v);
            let cos = wi.dot(n);
            if cos <= 0.0 {
                return None;
            }
            Some(Scatter {
                direction: wi,
                attenuation: albedo,
                pdf: cos * FRAC_1_PI,
                specular: false,
            })
        }
        MATERIAL_METAL => {
            let r = reflect(d, n);
            let s = r / r.length() + unit_ball(u, v, w) * material.param;
            if s.dot(n) <= 0.0 {
                return None;
            }
            Some(Scatter {
                direction: s / s.length(),
                attenuation: albedo,
                pdf: 0.0,
                specular: true,
            })
        }
        MATERIAL_DIELECTRIC => {
            // Entering through the front side goes from air (1) into the medium.
            let ratio = if front {
                1.0 / material.param
            } else {
                material.param
            };
            let cos = (-d).dot(n).min(1.0);
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let direction = if ratio * sin > 1.0 || schlick(cos, ratio) > w {
                reflect(d, n)
            } else {
                let perp = (d + n * cos) * ratio;
                let parallel = n * -(1.0 - perp.dot(perp)).abs().sqrt();
                perp + parallel
            };
            Some(Scatter {
                direction: direction / direction.length(),
                attenuation: Vec3::ONE,
                pdf: 0.0,
                specular: true,
            })
        }
        _ => unreachable!("emitters end the path before scattering"),
    }
}
