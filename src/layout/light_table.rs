//! The light table for next-event estimation: one `LightRecord` per emitter that can be sampled
//! directly, chosen in proportion to its power through an alias table. Area lights are added
//! as `flatten` places each primitive, from its baked shape (the scene's own shape and
//! transform, not the packed record), so every entry is in world space and points at its
//! primitive's final index. It knows nothing of how the table is sampled at run time beyond the
//! alias convention of `records`.
//!
//! What is in the table:
//! - emissive rectangles (a PARALLELOGRAM), triangles (a TRIANGLE) and cuboids (six
//!   PARALLELOGRAMs in the order -X, +X, -Y, +Y, -Z, +Z), under any transform: corners go
//!   through `world_from_object`, and the edges are ordered so that `e1 × e2` points to the
//!   front side the renderers see (the object-space front normal taken to world space by the
//!   inverse transpose, reversed by `FlipFace`);
//! - every triangle of an emissive mesh instance (a TRIANGLE each, in the order of the mesh's
//!   BVH leaves, so that a hit's triangle index is its entry's offset from the instance's
//!   first), its vertices taken to world space (`instance::mesh_lights`), up to
//!   `MAX_MESH_LIGHTS` entries for all meshes together (an instance beyond them is reached by
//!   BSDF sampling alone);
//! - emissive spheres (a SPHERE) whose transform is a similarity, so that the world-space shape
//!   is still a sphere, and whose front side is the outside (a flipped sphere emits inward,
//!   where sampling by subtended solid angle does not apply);
//! - point lights of radius 0 (a POINT) and directional lights (a DIRECTIONAL), their emission
//!   scaled by `lights.diffuse`. Point lights of radius > 0 are sphere primitives by now.
//!
//! What is not: emitters on planes, infinite cylinders and cones, closed cylinders and cones,
//! spheres under a non-uniform scale, flipped spheres. They still emit when a path hits them;
//! they are reached by BSDF sampling alone. Emitters of zero power are left out (a primitive's
//! entries all together, as the renderers find a cuboid's faces after its first).
//!
//! Power, the weight of each entry, is the luminance (Rec. 709) of the emitted radiance times
//! π times the area for area lights (the flux of a one-sided Lambertian emitter); 4π times the
//! luminance of the intensity for a point light; and for a directional light the luminance of
//! its irradiance times π R², R the radius of the scene's bounding sphere (the flux through the
//! scene's cross-section). A checkered emitter counts with the mean of its two colours.

use super::primitive::Baked;
use super::transform::similarity_scale;
use super::*;
use crate::scene::{rect_point, Axis, Lights, Shape};
use glam::{Affine3A, Mat3, Vec3};
use std::f32::consts::PI;

/// The most light-table entries that mesh triangles may take, all instances together: an
/// emissive model instanced thousands of times would otherwise fill memory with lights.
pub const MAX_MESH_LIGHTS: usize = 1 << 22;

/// Rec. 709 luminance of a linear RGB colour.
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// An entry before normalisation: the record and its unnormalised power.
struct Candidate {
    record: LightRecord,
    power: f64,
}

/// The light table being built: the area lights added so far.
#[derive(Default)]
pub struct LightTable {
    candidates: Vec<Candidate>,
}

impl LightTable {
    /// Adds the entries of the primitive at `index` (`baked`, emitting `radiance` on average)
    /// and returns the index of its first entry, or NONE when it has none: it does not emit,
    /// its shape is not sampled directly, or its power is zero or not finite.
    pub fn add_area_light(&mut self, baked: &Baked, index: u32, radiance: Vec3) -> u32 {
        if luminance(radiance) <= 0.0 {
            return NONE;
        }
        self.add_entries(area_lights(baked, index), radiance)
    }

    /// Adds the area-light `entries` of one primitive (emitting `radiance` on average) and
    /// returns the index of the first, or NONE when there are none or their power is zero or
    /// not finite.
    pub fn add_entries(&mut self, entries: Vec<LightRecord>, radiance: Vec3) -> u32 {
        let lum = luminance(radiance);
        if lum <= 0.0 {
            return NONE;
        }
        let entries: Vec<Candidate> = entries
            .into_iter()
            .map(|record| {
                let area = match record.kind {
                    LIGHT_SPHERE => 4.0 * PI * record.radius_or_area * record.radius_or_area,
                    _ => record.radius_or_area,
                };
                Candidate {
                    record,
                    power: f64::from(lum * area * PI),
                }
            })
            .collect();
        if entries.is_empty() || !entries.iter().all(|c| usable(c.power)) {
            return NONE;
        }
        let first = self.candidates.len() as u32;
        self.candidates.extend(entries);
        first
    }

    /// The table: the area lights, then the point lights of radius 0 and the directional ones
    /// of `lights` with power, then the environment's entry with its power (`environment`),
    /// each with its probability and alias. `scene_radius` is the radius of the scene's
    /// bounding sphere, for the power of directional lights.
    pub fn finish(
        self,
        lights: &Lights,
        scene_radius: f32,
        environment: Option<(LightRecord, f64)>,
    ) -> Vec<LightRecord> {
        let mut candidates = self.candidates;
        let points = lights.points.iter().filter(|p| p.radius == 0.0);
        candidates.extend(points.map(|point| {
            let intensity = point.intensity * lights.diffuse;
            Candidate {
                record: LightRecord {
                    kind: LIGHT_POINT,
                    primitive: NONE,
                    p: point.position.to_array(),
                    emission: intensity.to_array(),
                    ..Default::default()
                },
                power: f64::from(4.0 * PI * luminance(intensity)),
            }
        }));
        candidates.extend(lights.directionals.iter().map(|dir| {
            let irradiance = dir.irradiance * lights.diffuse;
            Candidate {
                record: LightRecord {
                    kind: LIGHT_DIRECTIONAL,
                    primitive: NONE,
                    e1: dir.direction.normalize_or_zero().to_array(),
                    emission: irradiance.to_array(),
                    ..Default::default()
                },
                power: f64::from(luminance(irradiance) * PI * scene_radius * scene_radius),
            }
        }));
        candidates.extend(environment.map(|(record, power)| Candidate { record, power }));
        // Area lights were checked as they came; delta lights have no primitive to renumber.
        candidates.retain(|c| usable(c.power));
        if candidates.is_empty() {
            return Vec::new();
        }
        let powers: Vec<f64> = candidates.iter().map(|c| c.power).collect();
        let total: f64 = powers.iter().sum();
        let table = alias::alias_table(&powers);
        candidates
            .into_iter()
            .zip(table)
            .map(|(c, entry)| LightRecord {
                pmf: (c.power / total) as f32,
                alias_index: entry.alias,
                alias_prob: entry.prob,
                ..c.record
            })
            .collect()
    }
}

/// Whether a light of this power can be chosen by power.
fn usable(power: f64) -> bool {
    power > 0.0 && power.is_finite()
}

/// The area-light entries of one emissive primitive (no pmf yet), or none when its shape is
/// not sampled directly.
fn area_lights(baked: &Baked, index: u32) -> Vec<LightRecord> {
    let m = baked.matrix();
    let flip = baked.flip_face;
    match baked.shape {
        Shape::Rect {
            normal,
            u0,
            u1,
            v0,
            v1,
            k,
        } => {
            let p = rect_point(normal, u0, v0, k);
            let (du, dv) = (
                rect_point(normal, u1, v0, k) - p,
                rect_point(normal, u0, v1, k) - p,
            );
            // Edges ordered so that e1 × e2 is +normal: for XY (u = x, v = y) x̂ × ŷ = ẑ, for
            // YZ (u = y, v = z) ŷ × ẑ = x̂, but for XZ (u = x, v = z) ẑ × x̂ = ŷ.
            let (e1, e2) = if normal == Axis::Y {
                (dv, du)
            } else {
                (du, dv)
            };
            vec![parallelogram(&m, flip, index, p, e1, e2)]
        }
        Shape::Cuboid { min: lo, max: hi } => {
            let s = hi - lo;
            let (dx, dy, dz) = (Vec3::X * s.x, Vec3::Y * s.y, Vec3::Z * s.z);
            // Outward normals: ẑ × ŷ = -x̂, ŷ × ẑ = x̂, x̂ × ẑ = -ŷ, ẑ × x̂ = ŷ, ŷ × x̂ = -ẑ,
            // x̂ × ŷ = ẑ.
            let face = |p, e1, e2| parallelogram(&m, flip, index, p, e1, e2);
            vec![
                face(lo, dz, dy),
                face(Vec3::new(hi.x, lo.y, lo.z), dy, dz),
                face(lo, dx, dz),
                face(Vec3::new(lo.x, hi.y, lo.z), dz, dx),
                face(lo, dy, dx),
                face(Vec3::new(lo.x, lo.y, hi.z), dx, dy),
            ]
        }
        Shape::Triangle { a, b, c } => {
            // Triangles are in world space already, with any mirroring folded into their winding.
            vec![triangle_light(index, a, b, c, flip)]
        }
        Shape::Sphere { center, radius } if !flip => {
            match similarity_scale(&Mat3::from(m.matrix3)) {
                Some(scale) => vec![LightRecord {
                    kind: LIGHT_SPHERE,
                    primitive: index,
                    p: m.transform_point3(center).to_array(),
                    radius_or_area: radius * scale,
                    ..Default::default()
                }],
                None => Vec::new(),
            }
        }
        _ => Vec::new(),
    }
}

/// The world-space parallelogram of the object-space one `p + s·e1 + t·e2` under `m`, its
/// edges swapped when the front side turns: by a mirroring transform (which turns e1 × e2
/// against the inverse-transpose normal) or by `FlipFace`.
/// The light entry of the world-space triangle `a`, `b`, `c` of primitive `index`, emitting
/// toward (b - a) × (c - a), or away from it when `reversed` (its edges swapped).
pub fn triangle_light(index: u32, a: Vec3, b: Vec3, c: Vec3, reversed: bool) -> LightRecord {
    let (mut e1, mut e2) = (b - a, c - a);
    if reversed {
        std::mem::swap(&mut e1, &mut e2);
    }
    LightRecord {
        kind: LIGHT_TRIANGLE,
        primitive: index,
        p: a.to_array(),
        radius_or_area: 0.5 * e1.cross(e2).length(),
        e1: e1.to_array(),
        e2: e2.to_array(),
        ..Default::default()
    }
}

fn parallelogram(m: &Affine3A, flip: bool, index: u32, p: Vec3, e1: Vec3, e2: Vec3) -> LightRecord {
    let mirrored = m.matrix3.determinant() < 0.0;
    let (p, mut e1, mut e2) = (
        m.transform_point3(p),
        m.transform_vector3(e1),
        m.transform_vector3(e2),
    );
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::flatten;
    use crate::scene::{
        Axis, Camera, DirectionalLight, Material, MaterialId, Object, PointLight, Scene, Shape,
        Texture, Transform,
    };

    fn object(shape: Shape, material: u32, ops: &[Transform]) -> Object {
        Object::new(shape, MaterialId(material), ops)
    }

    /// A scene whose material 0 is grey, 1 emits radiance (1, 2, 3), 2 emits black.
    fn scene(objects: Vec<Object>, lights: Lights) -> Scene {
        Scene {
            camera: Camera {
                width: 8,
                height: 8,
                samples: 1,
                look_from: Vec3::new(0.0, 0.0, 10.0),
                look_at: Vec3::ZERO,
                up: Vec3::Y,
                vfov_degrees: 40.0,
                aspect_ratio: 1.0,
                aperture: 0.0,
                focus_distance: 10.0,
                max_depth: 4,
                seed: 0,
                shutter: [0.0, 1.0],
                path: crate::scene::CameraPath::STILL,
            },
            objects,
            materials: vec![
                Material::Lambertian {
                    albedo: Texture::Solid(Vec3::splat(0.5)),
                },
                Material::DiffuseLight {
                    emit: Texture::Solid(Vec3::new(1.0, 2.0, 3.0)),
                },
                Material::DiffuseLight {
                    emit: Texture::Solid(Vec3::ZERO),
                },
            ],
            lights,
            meshes: Vec::new(),
            instances: Vec::new(),
            images: Vec::new(),
        }
    }

    fn v(a: [f32; 3]) -> Vec3 {
        Vec3::from(a)
    }

    fn front(l: &LightRecord) -> Vec3 {
        v(l.e1).cross(v(l.e2)).normalize()
    }

    const CEILING: Shape = Shape::Rect {
        normal: Axis::Y,
        u0: -1.0,
        u1: 2.0,
        v0: 0.0,
        v1: 0.5,
        k: 5.0,
    };

    #[test]
    fn a_flipped_ceiling_rectangle_shines_down() {
        let b = flatten(&scene(
            vec![
                object(
                    Shape::Sphere {
                        center: Vec3::ZERO,
                        radius: 1.0,
                    },
                    0,
                    &[],
                ),
                object(CEILING, 1, &[Transform::FlipFace]),
            ],
            Lights::default(),
        ))
        .unwrap();
        assert_eq!(b.lights.len(), 1);
        let l = b.lights[0];
        assert_eq!(l.kind, LIGHT_PARALLELOGRAM);
        assert!((front(&l) - Vec3::NEG_Y).length() < 1e-6, "{:?}", front(&l));
        assert_eq!(l.radius_or_area, 1.5);
        assert_eq!(l.pmf, 1.0);
        let rect = b.primitives[l.primitive as usize];
        assert_eq!(rect.kind & SHAPE_KIND_MASK, SHAPE_RECT);
        assert_eq!(rect.light, 0);
        // The parallelogram covers the rectangle: its corners are the rectangle's.
        let far = v(l.p) + v(l.e1) + v(l.e2);
        let (lo, hi) = (v(l.p).min(far), v(l.p).max(far));
        assert_eq!(
            (lo, hi),
            (Vec3::new(-1.0, 5.0, 0.0), Vec3::new(2.0, 5.0, 0.5))
        );
        let sphere = b
            .primitives
            .iter()
            .find(|p| p.kind == SHAPE_SPHERE)
            .unwrap();
        assert_eq!(sphere.light, NONE);
    }

    #[test]
    fn a_mirrored_rectangle_faces_where_its_normal_goes() {
        // Scaling y by -1 maps the XZ rectangle's +Y front normal to -Y (the inverse transpose
        // of diag(1, -1, 1) is itself).
        let b = flatten(&scene(
            vec![object(
                CEILING,
                1,
                &[Transform::Scale(Vec3::new(1.0, -1.0, 1.0))],
            )],
            Lights::default(),
        ))
        .unwrap();
        let l = b.lights[0];
        assert!((front(&l) - Vec3::NEG_Y).length() < 1e-6);
        assert_eq!(l.p[1], -5.0);
    }

    #[test]
    fn cuboid_faces_come_in_order_and_face_outward_under_a_transform() {
        let ops = [
            Transform::Scale(Vec3::new(1.0, 2.0, 0.5)),
            Transform::Rotate(Vec3::new(10.0, 30.0, 50.0)),
            Transform::Translate(Vec3::new(1.0, 2.0, 3.0)),
        ];
        let (m, _) = Transform::compose(&ops);
        let cube = Shape::Cuboid {
            min: Vec3::splat(-1.0),
            max: Vec3::new(1.0, 2.0, 3.0),
        };
        let b = flatten(&scene(vec![object(cube, 1, &ops)], Lights::default())).unwrap();
        assert_eq!(b.lights.len(), 6);
        assert_eq!(b.primitives[0].light, 0);
        let centre = m.transform_point3(Vec3::new(0.0, 0.5, 1.0));
        let object_normals = [
            Vec3::NEG_X,
            Vec3::X,
            Vec3::NEG_Y,
            Vec3::Y,
            Vec3::NEG_Z,
            Vec3::Z,
        ];
        let normal_matrix = m.matrix3.inverse().transpose();
        let mut total_pmf = 0.0;
        for (l, n) in b.lights.iter().zip(object_normals) {
            assert_eq!((l.kind, l.primitive), (LIGHT_PARALLELOGRAM, 0));
            let face_centre = v(l.p) + 0.5 * v(l.e1) + 0.5 * v(l.e2);
            assert!(
                (face_centre - centre).dot(front(l)) > 0.0,
                "face {n} faces inward"
            );
            let world_n = (normal_matrix * n).normalize();
            assert!(
                (front(l) - world_n).length() < 1e-5,
                "face {n}: {} vs {world_n}",
                front(l)
            );
            total_pmf += l.pmf;
        }
        assert!((total_pmf - 1.0).abs() < 1e-6);
    }

    #[test]
    fn spheres_enter_under_similarities_only() {
        let sphere = Shape::Sphere {
            center: Vec3::new(1.0, 0.0, 0.0),
            radius: 0.5,
        };
        let b = flatten(&scene(
            vec![
                object(
                    sphere.clone(),
                    1,
                    &[
                        Transform::Scale(Vec3::splat(2.0)),
                        Transform::Rotate(Vec3::new(0.0, 90.0, 0.0)),
                    ],
                ),
                object(
                    sphere.clone(),
                    1,
                    &[Transform::Scale(Vec3::new(1.0, 3.0, 1.0))],
                ),
                object(sphere, 1, &[Transform::FlipFace]),
            ],
            Lights::default(),
        ))
        .unwrap();
        assert_eq!(b.lights.len(), 1);
        let l = b.lights[0];
        assert_eq!(l.kind, LIGHT_SPHERE);
        // (1, 0, 0) scaled to (2, 0, 0), then rotated 90° about Y to (0, 0, -2).
        assert!(
            (v(l.p) - Vec3::new(0.0, 0.0, -2.0)).length() < 1e-5,
            "{:?}",
            l.p
        );
        assert!((l.radius_or_area - 1.0).abs() < 1e-6);
        let in_table = b.primitives.iter().filter(|p| p.light != NONE).count();
        assert_eq!(in_table, 1);
    }

    #[test]
    fn pmfs_sum_to_one_and_follow_power() {
        let tri = Shape::Triangle {
            a: Vec3::ZERO,
            b: Vec3::new(2.0, 0.0, 0.0),
            c: Vec3::new(0.0, 3.0, 0.0),
        };
        let lights = Lights {
            ambient: Vec3::ZERO,
            environment: None,
            diffuse: 0.5,
            points: vec![
                PointLight {
                    position: Vec3::new(0.0, 3.0, 0.0),
                    radius: 0.0,
                    intensity: Vec3::splat(10.0),
                },
                // No energy: a sampling target only in the format's example scenes, left out here.
                PointLight {
                    position: Vec3::ZERO,
                    radius: 0.0,
                    intensity: Vec3::ZERO,
                },
            ],
            directionals: vec![DirectionalLight {
                direction: Vec3::new(0.0, -2.0, 0.0),
                irradiance: Vec3::splat(2.0),
            }],
            fog: None,
        };
        let b = flatten(&scene(
            vec![
                object(CEILING, 1, &[]),
                object(tri, 1, &[]),
                object(CEILING, 2, &[]),
                object(
                    Shape::Plane {
                        axis: Axis::Y,
                        position: -1.0,
                    },
                    1,
                    &[],
                ),
            ],
            lights,
        ))
        .unwrap();
        let kinds: Vec<u32> = b.lights.iter().map(|l| l.kind).collect();
        assert_eq!(kinds.len(), 4, "{kinds:?}");
        for k in [
            LIGHT_PARALLELOGRAM,
            LIGHT_TRIANGLE,
            LIGHT_POINT,
            LIGHT_DIRECTIONAL,
        ] {
            assert!(kinds.contains(&k));
        }
        let sum: f32 = b.lights.iter().map(|l| l.pmf).sum();
        assert!((sum - 1.0).abs() < 1e-6);

        // Powers by hand: luminance of (1, 2, 3) is 0.2126 + 1.4304 + 0.2166 = 1.8596.
        let lum = 1.8596f32;
        let by_kind = |k| *b.lights.iter().find(|l| l.kind == k).unwrap();
        let rect = by_kind(LIGHT_PARALLELOGRAM);
        let tri = by_kind(LIGHT_TRIANGLE);
        let point = by_kind(LIGHT_POINT);
        let dir = by_kind(LIGHT_DIRECTIONAL);
        assert_eq!(tri.radius_or_area, 3.0);
        // rect: L·A·π = 1.8596·1.5·π; point: 4π·(0.5·10); their ratio has π cancelled.
        let expected = (lum * 1.5 * PI) / (4.0 * PI * 5.0);
        assert!(
            (rect.pmf / point.pmf - expected).abs() < 1e-4,
            "{}",
            rect.pmf / point.pmf
        );
        assert!((rect.pmf / tri.pmf - 1.5 / 3.0).abs() < 1e-5);
        // The point light's intensity and the directional's irradiance carry lights.diffuse.
        assert_eq!(point.emission, [5.0; 3]);
        assert_eq!((dir.emission, dir.e1), ([1.0; 3], [0.0, -1.0, 0.0]));
        assert_eq!(point.primitive, NONE);
    }

    #[test]
    fn the_records_alias_table_implies_the_pmf() {
        let objects = (0..7)
            .map(|i| {
                let s = 0.5 + i as f32;
                object(
                    Shape::Rect {
                        normal: Axis::Z,
                        u0: 0.0,
                        u1: s,
                        v0: 0.0,
                        v1: 1.0,
                        k: i as f32,
                    },
                    1,
                    &[],
                )
            })
            .collect();
        let b = flatten(&scene(objects, Lights::default())).unwrap();
        let n = b.lights.len() as f32;
        let mut implied = vec![0.0f32; b.lights.len()];
        for (i, l) in b.lights.iter().enumerate() {
            implied[i] += l.alias_prob / n;
            implied[l.alias_index as usize] += (1.0 - l.alias_prob) / n;
        }
        for (l, p) in b.lights.iter().zip(implied) {
            assert!((l.pmf - p).abs() < 1e-6, "{} vs {p}", l.pmf);
            // The rectangles differ only in width, so each pmf is its area over the total.
            assert!((l.pmf - l.radius_or_area / 24.5).abs() < 1e-6);
        }
    }

    #[test]
    fn a_scene_without_emitters_has_an_empty_table() {
        let b = flatten(&scene(
            vec![object(CEILING, 2, &[]), object(CEILING, 0, &[])],
            Lights::default(),
        ))
        .unwrap();
        assert!(b.lights.is_empty());
        assert_eq!(b.header.light_count, 0);
        assert!(b.primitives.iter().all(|p| p.light == NONE));
    }
}
