//! The light table for next-event estimation: one `LightRecord` per emitter that can be sampled
//! directly, chosen in proportion to its power through an alias table. It reads the already
//! flattened primitives, transforms and materials, so every entry is in world space and points
//! at its primitive's final index. It knows nothing of how the table is sampled at run time
//! beyond the alias convention of `records`.
//!
//! What is in the table:
//! - emissive rectangles (a PARALLELOGRAM), triangles (a TRIANGLE) and cuboids (six
//!   PARALLELOGRAMs in the order -X, +X, -Y, +Y, -Z, +Z), under any transform: corners go
//!   through `world_from_object`, and the edges are ordered so that `e1 × e2` points to the
//!   front side the renderers see (the object-space front normal taken to world space by the
//!   inverse transpose, reversed by `FlipFace`);
//! - emissive spheres (a SPHERE) whose transform is a similarity, so that the world-space shape
//!   is still a sphere, and whose front side is the outside (a flipped sphere emits inward,
//!   where sampling by subtended solid angle does not apply);
//! - point lights of radius 0 (a POINT) and directional lights (a DIRECTIONAL), their emission
//!   scaled by `lights.diffuse`. Point lights of radius > 0 are sphere primitives by now.
//!
//! What is not: emitters on planes, infinite cylinders and cones, closed cylinders and cones,
//! spheres under a non-uniform scale, flipped spheres. They still emit when a path hits them;
//! they are reached by BSDF sampling alone. Emitters of zero power are left out.
//!
//! Power, the weight of each entry, is the luminance (Rec. 709) of the emitted radiance times
//! π times the area for area lights (the flux of a one-sided Lambertian emitter); 4π times the
//! luminance of the intensity for a point light; and for a directional light the luminance of
//! its irradiance times π R², R the radius of the scene's bounding sphere (the flux through the
//! scene's cross-section). A checkered emitter counts with the mean of its two colours.

use super::material::mean_emission;
use super::transform::{apply_point, apply_vector, linear_part, similarity_scale};
use super::*;
use crate::scene::Lights;
use glam::Vec3;
use std::f32::consts::PI;

/// Rec. 709 luminance of a linear RGB colour.
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// An entry before normalisation: the record and its unnormalised power.
struct Candidate {
    record: LightRecord,
    power: f64,
}

/// Builds the light table and points each emitting primitive's `light` at its first entry.
///
/// `scene_radius` is the radius of the bounding sphere of the scene, for the power of
/// directional lights.
pub fn build_light_table(
    primitives: &mut [PrimitiveRecord],
    transforms: &[TransformRecord],
    materials: &[MaterialRecord],
    textures: &[TextureRecord],
    lights: &Lights,
    scene_radius: f32,
) -> Vec<LightRecord> {
    let mut candidates = Vec::new();
    let mut first_entry = vec![NONE; primitives.len()];
    for (index, prim) in primitives.iter().enumerate() {
        let radiance = mean_emission(&materials[prim.material as usize], textures);
        let lum = luminance(radiance);
        if lum <= 0.0 {
            continue;
        }
        let entries = area_lights(prim, index as u32, transforms);
        if !entries.is_empty() {
            first_entry[index] = candidates.len() as u32;
        }
        for record in entries {
            let area = match record.kind {
                LIGHT_SPHERE => 4.0 * PI * record.radius_or_area * record.radius_or_area,
                _ => record.radius_or_area,
            };
            candidates.push(Candidate {
                record,
                power: (lum * area * PI) as f64,
            });
        }
    }
    for point in lights.points.iter().filter(|p| p.radius == 0.0) {
        let intensity = point.intensity * lights.diffuse;
        candidates.push(Candidate {
            record: LightRecord {
                kind: LIGHT_POINT,
                primitive: NONE,
                p: point.position.to_array(),
                emission: intensity.to_array(),
                ..Default::default()
            },
            power: (4.0 * PI * luminance(intensity)) as f64,
        });
    }
    for dir in &lights.directionals {
        let irradiance = dir.irradiance * lights.diffuse;
        candidates.push(Candidate {
            record: LightRecord {
                kind: LIGHT_DIRECTIONAL,
                primitive: NONE,
                e1: dir.direction.normalize_or_zero().to_array(),
                emission: irradiance.to_array(),
                ..Default::default()
            },
            power: (luminance(irradiance) * PI * scene_radius * scene_radius) as f64,
        });
    }

    // Drop what carries no power, and renumber the primitives' first entries to match.
    let mut new_index = vec![NONE; candidates.len()];
    let mut kept = Vec::new();
    for (i, c) in candidates.into_iter().enumerate() {
        if c.power > 0.0 && c.power.is_finite() {
            new_index[i] = kept.len() as u32;
            kept.push(c);
        }
    }
    for (prim, first) in primitives.iter_mut().zip(first_entry) {
        prim.light = if first == NONE {
            NONE
        } else {
            new_index[first as usize]
        };
    }
    if kept.is_empty() {
        return Vec::new();
    }

    let powers: Vec<f64> = kept.iter().map(|c| c.power).collect();
    let total: f64 = powers.iter().sum();
    let table = alias::alias_table(&powers);
    kept.into_iter()
        .zip(table)
        .map(|(c, entry)| LightRecord {
            pmf: (c.power / total) as f32,
            alias: entry.alias,
            alias_prob: entry.prob,
            ..c.record
        })
        .collect()
}

/// The area-light entries of one emissive primitive (no pmf yet), or none when its shape is
/// not sampled directly.
fn area_lights(
    prim: &PrimitiveRecord,
    index: u32,
    transforms: &[TransformRecord],
) -> Vec<LightRecord> {
    let identity = TransformRecord {
        object_from_world: IDENTITY_ROWS,
        world_from_object: IDENTITY_ROWS,
    };
    let t = if prim.transform == NONE {
        &identity
    } else {
        &transforms[prim.transform as usize]
    };
    let m = &t.world_from_object;
    let flip = prim.kind & FLAG_FLIP_FACE != 0;
    // A mirroring transform turns e1 × e2 against the inverse-transpose normal.
    let mirrored = linear_part(m).determinant() < 0.0;
    let d = prim.data;
    let v = |i: usize| Vec3::new(d[i][0], d[i][1], d[i][2]);
    let parallelogram = |p: Vec3, e1: Vec3, e2: Vec3| {
        let (p, mut e1, mut e2) = (apply_point(m, p), apply_vector(m, e1), apply_vector(m, e2));
        if mirrored ^ flip {
            std::mem::swap(&mut e1, &mut e2);
        }
        LightRecord {
            kind: LIGHT_PARALLELOGRAM,
            primitive: index,
            p: p.to_array(),
            radius_or_area: e1.cross(e2).length(),
            e1: e1.to_array(),
            e2: e2.to_array(),
            ..Default::default()
        }
    };
    match prim.kind & SHAPE_KIND_MASK {
        SHAPE_RECT => {
            let [u0, u1, v0, v1] = d[0];
            let k = d[1][0];
            // Edges ordered so that e1 × e2 is +normal: x̂ × ŷ = ẑ, ẑ × x̂ = ŷ, ŷ × ẑ = x̂.
            let (p, e1, e2) = match d[1][1] as u32 {
                2 => (
                    Vec3::new(u0, v0, k),
                    Vec3::X * (u1 - u0),
                    Vec3::Y * (v1 - v0),
                ),
                1 => (
                    Vec3::new(u0, k, v0),
                    Vec3::Z * (v1 - v0),
                    Vec3::X * (u1 - u0),
                ),
                0 => (
                    Vec3::new(k, u0, v0),
                    Vec3::Y * (u1 - u0),
                    Vec3::Z * (v1 - v0),
                ),
                axis => unreachable!("pack_shape writes axis indices 0..3, not {axis}"),
            };
            vec![parallelogram(p, e1, e2)]
        }
        SHAPE_CUBOID => {
            let (lo, hi) = (v(0), v(1));
            let s = hi - lo;
            let (dx, dy, dz) = (Vec3::X * s.x, Vec3::Y * s.y, Vec3::Z * s.z);
            // Outward normals: ẑ × ŷ = -x̂, ŷ × ẑ = x̂, x̂ × ẑ = -ŷ, ẑ × x̂ = ŷ, ŷ × x̂ = -ẑ,
            // x̂ × ŷ = ẑ.
            vec![
                parallelogram(lo, dz, dy),
                parallelogram(Vec3::new(hi.x, lo.y, lo.z), dy, dz),
                parallelogram(lo, dx, dz),
                parallelogram(Vec3::new(lo.x, hi.y, lo.z), dz, dx),
                parallelogram(lo, dy, dx),
                parallelogram(Vec3::new(lo.x, lo.y, hi.z), dx, dy),
            ]
        }
        SHAPE_TRIANGLE => {
            // Triangles are in world space already, with any mirroring folded into the flag.
            let (a, mut e1, mut e2) = (v(0), v(1) - v(0), v(2) - v(0));
            if flip {
                std::mem::swap(&mut e1, &mut e2);
            }
            vec![LightRecord {
                kind: LIGHT_TRIANGLE,
                primitive: index,
                p: a.to_array(),
                radius_or_area: 0.5 * e1.cross(e2).length(),
                e1: e1.to_array(),
                e2: e2.to_array(),
                ..Default::default()
            }]
        }
        SHAPE_SPHERE if !flip => match similarity_scale(&linear_part(m)) {
            Some(scale) => vec![LightRecord {
                kind: LIGHT_SPHERE,
                primitive: index,
                p: apply_point(m, Vec3::new(d[0][0], d[0][1], d[0][2])).to_array(),
                radius_or_area: d[0][3] * scale,
                ..Default::default()
            }],
            None => Vec::new(),
        },
        _ => Vec::new(),
    }
}

/// The rows of the identity transform.
const IDENTITY_ROWS: [[f32; 4]; 3] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];
