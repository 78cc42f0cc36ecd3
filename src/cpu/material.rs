//! Scattering at a surface: Lambertian (cosine-weighted), metal with fuzz, dielectric (Snell's
//! law, the exact Fresnel reflectance of unpolarised light, total internal reflection). Emitters do not scatter.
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

/// Mirror reflection of `d`, arriving on the side `n` points to, about `n`: d + 2·|d·n|·n,
/// which leaves on n's side even when rounding gave a grazing d·n the wrong sign.
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d + n * (2.0 * d.dot(n).abs())
}

/// The Fresnel reflectance of unpolarised light at a smooth dielectric boundary, for the cosine
/// `cos_i` of the incident angle and the relative index `ratio` = η_incident / η_transmitted;
/// 1 beyond the critical angle. The exact equations rather than Schlick's approximation: with
/// the incident cosine, as the books write it, Schlick's formula reflects far too little light
/// leaving the dense side near the critical angle (about 0.04 where the truth tends to 1).
pub fn fresnel_dielectric(cos_i: f32, ratio: f32) -> f32 {
    let sin_t2 = ratio * ratio * (1.0 - cos_i * cos_i);
    if sin_t2 >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin_t2).sqrt();
    let rs = (ratio * cos_i - cos_t) / (ratio * cos_i + cos_t);
    let rp = (cos_i - ratio * cos_t) / (cos_i + ratio * cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// Samples the material at a point whose geometric and shading normals are `normals` (on the
/// shape's outer side; the same for every shape but a smooth mesh), hit by the unit direction
/// `d` on the outer side when `front`, with the numbers of `bounce`. The BSDF is the shading
/// normal's; a reflection that would leave below the surface itself is absorbed. None when the
/// path is absorbed (a fuzzed metal ray below the surface). A dielectric's medium is the
/// shape's inside, the side the normals point away from: `FlipFace`, which only turns an
/// emitter's front, does not turn glass into an air bubble.
///
/// `front` comes from the intersection, robustly; for a grazing ray d·n may have the other
/// sign, so the formulas below use |d·n| for the incident cosine.
pub fn scatter(
    material: &MaterialRecord,
    albedo: Vec3,
    d: Vec3,
    normals: (Vec3, Vec3),
    front: bool,
    key: u32,
    bounce: u32,
) -> Option<Scatter> {
    // Two-sided: the normals on the side the ray came from.
    let (geometric, n) = if front {
        normals
    } else {
        (-normals.0, -normals.1)
    };
    let u = random_f32(key, bounce, DIM_BSDF_U);
    let v = random_f32(key, bounce, DIM_BSDF_V);
    let w = random_f32(key, bounce, DIM_BSDF_W);
    match material.kind {
        MATERIAL_LAMBERTIAN => {
            let wi = cosine_hemisphere(n, u, v);
            let cos = wi.dot(n);
            if cos <= 0.0 || wi.dot(geometric) <= 0.0 {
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
            if s.dot(n) <= 0.0 || s.dot(geometric) <= 0.0 {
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
            let cos = d.dot(n).abs().min(1.0);
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let direction = if ratio * sin > 1.0 || fresnel_dielectric(cos, ratio) > w {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::rng::path_key;
    use crate::layout::NONE;

    fn glass(ior: f32) -> MaterialRecord {
        MaterialRecord {
            kind: MATERIAL_DIELECTRIC,
            texture: NONE,
            param: ior,
            ..MaterialRecord::default()
        }
    }

    /// Scatters with the numbers of many paths, returning every outcome.
    fn outcomes(m: &MaterialRecord, d: Vec3, n: Vec3) -> Vec<Option<Scatter>> {
        (0..256)
            .map(|i| {
                scatter(
                    m,
                    Vec3::ONE,
                    d,
                    (n, n),
                    d.dot(n) < 0.0,
                    path_key(3, i, 0, 0),
                    1,
                )
            })
            .collect()
    }

    #[test]
    fn glass_refracts_by_snells_law_and_reflects_with_the_fresnel_share() {
        // Entering glass of index 1.5 at 30° from the normal: sin θt = sin 30° / 1.5 = 1/3,
        // cos θt = 0.9428; rs = (cos 30°/1.5 - cos θt)/(cos 30°/1.5 + cos θt) = -0.2404,
        // rp = (cos 30° - cos θt/1.5)/(cos 30° + cos θt/1.5) = 0.1589, R = (rs² + rp²)/2 = 0.0415.
        let n = Vec3::Y;
        let d = Vec3::new(0.5, -(0.75f32).sqrt(), 0.0);
        let all = outcomes(&glass(1.5), d, n);
        let mut reflected = 0;
        for s in all.into_iter().map(|s| s.expect("glass never absorbs")) {
            assert!(s.specular && s.attenuation == Vec3::ONE);
            if s.direction.y > 0.0 {
                reflected += 1;
                assert!((s.direction - reflect(d, n)).length() < 1e-6);
            } else {
                assert!((s.direction.x - 1.0 / 3.0).abs() < 1e-6, "{}", s.direction);
            }
        }
        // About 4% of 256 (10); 0 or 40 would mean a wrong Fresnel term.
        assert!((2..=25).contains(&reflected), "{reflected} reflections");
    }

    #[test]
    fn fresnel_reflectance_matches_the_closed_forms() {
        // Normal incidence: ((1 - 1.5)/(1 + 1.5))² = 0.04 from either side.
        assert!((fresnel_dielectric(1.0, 1.0 / 1.5) - 0.04).abs() < 1e-6);
        assert!((fresnel_dielectric(1.0, 1.5) - 0.04).abs() < 1e-6);
        // Leaving glass at 40°, just inside the critical angle (41.8°): sin θt = 1.5 sin 40° =
        // 0.9642, cos θt = 0.2651; rs = 0.6251, rp = 0.3165, R = (rs² + rp²)/2 = 0.2455.
        let r = fresnel_dielectric(40f32.to_radians().cos(), 1.5);
        assert!((r - 0.2455).abs() < 1e-3, "{r}");
        // Reciprocity: the reflectance is the same for the reversed path through the boundary.
        let cos_t = (1.0 - 1.5f32.powi(2) * 40f32.to_radians().sin().powi(2)).sqrt();
        assert!((fresnel_dielectric(cos_t, 1.0 / 1.5) - r).abs() < 1e-4);
        // Beyond the critical angle everything reflects.
        assert_eq!(fresnel_dielectric(45f32.to_radians().cos(), 1.5), 1.0);
    }

    #[test]
    fn glass_reflects_the_fresnel_share_when_leaving_near_the_critical_angle() {
        // Schlick's approximation with the incident cosine (as the books write it) reflects
        // 4.1% here; the exact reflectance is 24.6% (see above). Of 256 paths about 63 reflect;
        // 10 would mean the approximation is back.
        let n = Vec3::Y;
        let a = 40f32.to_radians();
        let d = Vec3::new(a.sin(), a.cos(), 0.0);
        let reflected = outcomes(&glass(1.5), d, n)
            .into_iter()
            .map(|s| s.expect("glass never absorbs"))
            .filter(|s| s.direction.y < 0.0)
            .count();
        assert!((40..=90).contains(&reflected), "{reflected} reflections");
    }

    #[test]
    fn glass_reflects_totally_beyond_the_critical_angle() {
        // Leaving glass of index 1.5 (hitting the front side from behind) at 60° from the
        // normal: 1.5 · sin 60° = 1.3 > 1, so every sample reflects.
        let n = Vec3::Y;
        let d = Vec3::new((0.75f32).sqrt(), 0.5, 0.0);
        for s in outcomes(&glass(1.5), d, n) {
            let s = s.expect("glass never absorbs");
            assert!(
                (s.direction - reflect(d, -n)).length() < 1e-6,
                "{}",
                s.direction
            );
        }
    }

    #[test]
    fn lambertian_directions_follow_the_cosine_on_the_side_of_the_ray() {
        // Two-sided: a ray from below scatters below. For density cos θ / π the mean of cos θ
        // is 2/3; over 256 samples its standard error is about 0.015.
        let m = MaterialRecord {
            kind: MATERIAL_LAMBERTIAN,
            param: 0.0,
            ..MaterialRecord::default()
        };
        let cosines: Vec<f32> = outcomes(&m, Vec3::new(0.3, 1.0, 0.0).normalize(), Vec3::Y)
            .into_iter()
            .map(|s| {
                let s = s.expect("Lambertian scattering is not absorbed here");
                assert!((s.pdf - -s.direction.y / std::f32::consts::PI).abs() < 1e-6);
                -s.direction.y
            })
            .collect();
        assert!(cosines.iter().all(|&c| c > 0.0));
        let mean = cosines.iter().sum::<f32>() / cosines.len() as f32;
        assert!((mean - 2.0 / 3.0).abs() < 0.06, "mean cosine {mean}");
    }

    #[test]
    fn fuzzed_metal_scatters_near_the_mirror_direction_or_is_absorbed() {
        let m = MaterialRecord {
            kind: MATERIAL_METAL,
            param: 0.3,
            ..MaterialRecord::default()
        };
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        let mirror = reflect(d, Vec3::Y);
        for s in outcomes(&m, d, Vec3::Y).into_iter().flatten() {
            // |mirror + fuzz·b| with |b| ≤ 1 deviates by at most asin(fuzz).
            assert!(s.direction.dot(mirror) >= (1.0f32 - 0.09).sqrt() - 1e-5);
            assert!(s.direction.y > 0.0);
        }
        // A grazing ray loses the samples pushed below the surface.
        let grazing = Vec3::new(1.0, -0.01, 0.0).normalize();
        let absorbed = outcomes(&m, grazing, Vec3::Y)
            .iter()
            .filter(|s| s.is_none())
            .count();
        assert!(absorbed > 50, "{absorbed} absorbed");
    }
}
