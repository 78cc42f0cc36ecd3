//! `flatten`: the typed scene to `SceneBuffers`. It places every object's record, bakes
//! triangles to world space, turns spherical point lights into emissive spheres, orders the
//! bounded primitives by the BVH and builds the light table. It knows nothing of scene-file
//! syntax, nor of the renderers that read the buffers.

use super::bvh::build_bvh;
use super::camera::camera_record;
use super::light_table::build_light_table;
use super::material::push_material;
use super::primitive::{pack_shape, world_bounds};
use super::transform::transform_record;
use super::*;
use crate::scene::{Material, Scene, Shape, Texture};
use glam::{Affine3A, Vec3, Vec3A};
use obvhs::aabb::Aabb;
use std::f32::consts::PI;

/// The most records an index buffer may address: `NONE` is reserved.
const MAX_INDEX: u32 = NONE - 1;

/// Flattens `scene` into the buffers both renderers read.
///
/// - Each object becomes one primitive; its transform one `TransformRecord`, or `NONE` when it
///   is the identity. Triangles are baked to world space (`transform` NONE); a mirroring
///   transform reverses their winding, so two of their vertices are swapped to keep the front
///   side where the transformed object-space normal points (`FLAG_FLIP_FACE` stays the scene's
///   `FlipFace` alone).
/// - Each point light of radius r > 0 and non-zero intensity I becomes a sphere primitive with
///   a `diffuseLight` of radiance `lights.diffuse · I / (π r²)`, which radiates the same power
///   as the point light it stands for (4π·I = π·L·4πr²).
/// - Materials keep the scene's order; emissive spheres' materials follow them.
pub fn flatten(scene: &Scene) -> Result<SceneBuffers, LayoutError> {
    let camera = camera_record(&scene.camera)?;
    let mut materials = Vec::new();
    let mut textures = Vec::new();
    for material in &scene.materials {
        push_material(&mut materials, &mut textures, material);
    }

    let mut transforms = Vec::new();
    // Every primitive with its world-space box, None for the unbounded ones.
    let mut placed: Vec<(PrimitiveRecord, Option<Aabb>)> = Vec::new();
    for (index, object) in scene.objects.iter().enumerate() {
        if object.material.0 as usize >= scene.materials.len() {
            return Err(LayoutError::MissingMaterial {
                object: index,
                material: object.material.0,
                count: scene.materials.len(),
            });
        }
        let m = &object.world_from_object;
        let flip = object.flip_face;
        let (shape, transform) = match object.shape {
            Shape::Triangle { a, b, c } => {
                if transform_record(m).is_none() {
                    return Err(LayoutError::SingularTransform { object: index });
                }
                let world = |p| m.transform_point3(p);
                let (b, c) = if m.matrix3.determinant() < 0.0 {
                    (c, b)
                } else {
                    (b, c)
                };
                let shape = Shape::Triangle {
                    a: world(a),
                    b: world(b),
                    c: world(c),
                };
                (shape, NONE)
            }
            ref shape if *m == Affine3A::IDENTITY => (shape.clone(), NONE),
            ref shape => {
                let record =
                    transform_record(m).ok_or(LayoutError::SingularTransform { object: index })?;
                transforms.push(record);
                (shape.clone(), (transforms.len() - 1) as u32)
            }
        };
        let (kind, data) = pack_shape(&shape);
        // A baked triangle is bounded by its world-space vertices, tighter than its
        // transformed object-space box.
        let aabb = match shape {
            Shape::Triangle { .. } => shape
                .object_bounds()
                .map(|b| world_bounds(b, &Affine3A::IDENTITY)),
            _ => object.shape.object_bounds().map(|b| world_bounds(b, m)),
        };
        let record = PrimitiveRecord {
            kind: kind | if flip { FLAG_FLIP_FACE } else { 0 },
            material: object.material.0,
            transform,
            light: NONE,
            data,
        };
        placed.push((record, aabb));
    }

    for point in &scene.lights.points {
        if point.radius <= 0.0 || point.intensity == Vec3::ZERO {
            continue;
        }
        let radiance = scene.lights.diffuse * point.intensity / (PI * point.radius * point.radius);
        let material = push_material(
            &mut materials,
            &mut textures,
            &Material::DiffuseLight {
                emit: Texture::Solid(radiance),
            },
        );
        let shape = Shape::Sphere {
            center: point.position,
            radius: point.radius,
        };
        let (kind, data) = pack_shape(&shape);
        let aabb = shape
            .object_bounds()
            .map(|b| world_bounds(b, &Affine3A::IDENTITY));
        let record = PrimitiveRecord {
            kind,
            material,
            transform: NONE,
            light: NONE,
            data,
        };
        placed.push((record, aabb));
    }

    check_count("primitives", placed.len())?;
    check_count("materials", materials.len())?;
    check_count("textures", textures.len())?;
    check_count("transforms", transforms.len())?;

    let (bounded, unbounded): (Vec<_>, Vec<_>) = placed.into_iter().partition(|(_, b)| b.is_some());
    let boxes: Vec<Aabb> = bounded
        .iter()
        .map(|(_, b)| b.expect("partitioned"))
        .collect();
    let bvh = build_bvh(&boxes);
    let mut primitives: Vec<PrimitiveRecord> = bvh
        .order
        .iter()
        .map(|&i| bounded[i as usize].0)
        .chain(unbounded.iter().map(|(r, _)| *r))
        .collect();

    let lights = build_light_table(
        &mut primitives,
        &transforms,
        &materials,
        &textures,
        &scene.lights,
        scene_radius(&boxes, scene.camera.look_from),
    );
    check_count("lights", lights.len())?;

    let header = SceneHeader {
        ambient: scene.lights.ambient.to_array(),
        primitive_count: primitives.len() as u32,
        bounded_count: boxes.len() as u32,
        light_count: lights.len() as u32,
        node_count: bvh.nodes.len() as u32,
        width: scene.camera.width,
        height: scene.camera.height,
        samples: scene.camera.samples,
        max_depth: scene.camera.max_depth,
        seed: scene.camera.seed,
    };
    Ok(SceneBuffers {
        header,
        camera,
        primitives,
        transforms,
        materials,
        textures,
        lights,
        bvh_nodes: bvh.nodes,
        bvh_build_time: bvh.build_time,
    })
}

/// An error when `count` records cannot all be addressed by a `u32` index.
fn check_count(what: &'static str, count: usize) -> Result<(), LayoutError> {
    if count > MAX_INDEX as usize {
        return Err(LayoutError::TooLarge {
            what,
            count,
            max: MAX_INDEX,
        });
    }
    Ok(())
}

/// The radius of a sphere around the bounded primitives and the camera (half the diagonal of
/// their common box), at least one scene unit so that a scene of only planes still gives its
/// directional lights some power.
fn scene_radius(boxes: &[Aabb], eye: Vec3) -> f32 {
    let mut all = Aabb::from_point(Vec3A::from(eye));
    for b in boxes {
        all = all.union(b);
    }
    (0.5 * all.diagonal().length()).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::bvh::leaf_primitives;
    use crate::layout::transform::apply_point;
    use crate::scene::{
        Axis, Camera, DirectionalLight, Lights, MaterialId, Object, PointLight, Transform,
    };

    pub(crate) fn camera() -> Camera {
        Camera {
            width: 16,
            height: 16,
            samples: 4,
            look_from: Vec3::new(0.0, 1.0, 10.0),
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            vfov_degrees: 40.0,
            aspect_ratio: 1.0,
            aperture: 0.0,
            focus_distance: 10.0,
            max_depth: 8,
            seed: 3,
        }
    }

    fn object(shape: Shape, material: u32, ops: &[Transform]) -> Object {
        Object::new(shape, MaterialId(material), ops)
    }

    fn scene(objects: Vec<Object>) -> Scene {
        Scene {
            camera: camera(),
            objects,
            materials: vec![
                Material::Lambertian {
                    albedo: Texture::Solid(Vec3::splat(0.5)),
                },
                Material::DiffuseLight {
                    emit: Texture::Solid(Vec3::new(4.0, 4.0, 4.0)),
                },
            ],
            lights: Lights::default(),
        }
    }

    #[test]
    fn bounded_primitives_come_first_and_each_is_reachable_once() {
        let mut objects = vec![object(
            Shape::Plane {
                axis: Axis::Y,
                position: 0.0,
            },
            0,
            &[],
        )];
        for i in 0..30 {
            let x = i as f32;
            objects.push(object(
                Shape::Sphere {
                    center: Vec3::new(x, 0.0, 0.0),
                    radius: 0.4,
                },
                0,
                &[],
            ));
            objects.push(object(
                Shape::Triangle {
                    a: Vec3::new(x, 1.0, 0.0),
                    b: Vec3::new(x + 1.0, 1.0, 0.0),
                    c: Vec3::new(x, 2.0, 0.0),
                },
                0,
                &[],
            ));
        }
        objects.push(object(
            Shape::Cylinder {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            0,
            &[],
        ));
        let b = flatten(&scene(objects)).unwrap();
        assert_eq!(b.header.primitive_count, 62);
        assert_eq!(b.header.bounded_count, 60);
        assert_eq!(b.header.node_count as usize, b.bvh_nodes.len());
        let kinds: Vec<u32> = b
            .primitives
            .iter()
            .map(|p| p.kind & SHAPE_KIND_MASK)
            .collect();
        assert!(kinds[..60]
            .iter()
            .all(|&k| k == SHAPE_SPHERE || k == SHAPE_TRIANGLE));
        assert_eq!(&kinds[60..], &[SHAPE_PLANE, SHAPE_CYLINDER]);
        let mut leaves = leaf_primitives(&b.bvh_nodes);
        leaves.sort_unstable();
        assert_eq!(leaves, (0..60).collect::<Vec<u32>>());
        // Each sphere sits where its x says: the reordering moved whole records.
        let mut xs: Vec<i32> = b.primitives[..60]
            .iter()
            .filter(|p| p.kind == SHAPE_SPHERE)
            .map(|p| p.data[0][0] as i32)
            .collect();
        xs.sort_unstable();
        assert_eq!(xs, (0..30).collect::<Vec<i32>>());
    }

    #[test]
    fn only_unbounded_primitives_give_no_nodes() {
        let b = flatten(&scene(vec![object(
            Shape::Plane {
                axis: Axis::Y,
                position: 0.0,
            },
            0,
            &[],
        )]))
        .unwrap();
        assert_eq!((b.header.bounded_count, b.header.node_count), (0, 0));
        assert!(b.bvh_nodes.is_empty());
        assert_eq!(b.primitives.len(), 1);
    }

    #[test]
    fn identity_objects_have_no_transform_and_others_have_theirs() {
        let ops = [
            Transform::Scale(Vec3::splat(2.0)),
            Transform::Translate(Vec3::new(1.0, 0.0, 0.0)),
        ];
        let b = flatten(&scene(vec![
            object(
                Shape::Sphere {
                    center: Vec3::ZERO,
                    radius: 1.0,
                },
                0,
                &[],
            ),
            object(
                Shape::Cuboid {
                    min: Vec3::ZERO,
                    max: Vec3::ONE,
                },
                0,
                &ops,
            ),
        ]))
        .unwrap();
        let sphere = b
            .primitives
            .iter()
            .find(|p| p.kind == SHAPE_SPHERE)
            .unwrap();
        let cube = b
            .primitives
            .iter()
            .find(|p| p.kind == SHAPE_CUBOID)
            .unwrap();
        assert_eq!(sphere.transform, NONE);
        let t = &b.transforms[cube.transform as usize];
        assert_eq!(
            apply_point(&t.world_from_object, Vec3::ONE),
            Vec3::new(3.0, 2.0, 2.0)
        );
    }

    #[test]
    fn triangles_are_baked_and_a_mirror_reverses_their_winding() {
        let tri = Shape::Triangle {
            a: Vec3::ZERO,
            b: Vec3::X,
            c: Vec3::Y,
        };
        let b = flatten(&scene(vec![
            object(
                tri.clone(),
                0,
                &[Transform::Translate(Vec3::new(0.0, 0.0, 5.0))],
            ),
            object(
                tri.clone(),
                0,
                &[Transform::Scale(Vec3::new(-1.0, 1.0, 1.0))],
            ),
            object(
                tri,
                0,
                &[
                    Transform::Scale(Vec3::new(-1.0, 1.0, 1.0)),
                    Transform::FlipFace,
                ],
            ),
        ]))
        .unwrap();
        assert!(b.primitives.iter().all(|p| p.transform == NONE));
        let moved = b.primitives.iter().find(|p| p.data[0][2] == 5.0).unwrap();
        assert_eq!(moved.kind, SHAPE_TRIANGLE);
        assert_eq!(moved.data[1], [1.0, 0.0, 5.0, 0.0]);
        // Mirrored in x, (0,0,0), (1,0,0), (0,1,0) becomes (0,0,0), (-1,0,0), (0,1,0), wound
        // the other way round; swapping the last two keeps the front at +z, where the mirrored
        // object-space normal points. The flag stays the scene's FlipFace.
        let mirrored: Vec<&PrimitiveRecord> = b
            .primitives
            .iter()
            .filter(|p| p.data[2][0] == -1.0)
            .collect();
        assert_eq!(mirrored.len(), 2);
        for p in &mirrored {
            let v = |i: usize| Vec3::new(p.data[i][0], p.data[i][1], p.data[i][2]);
            assert_eq!((v(1) - v(0)).cross(v(2) - v(0)), Vec3::Z);
        }
        let mut kinds: Vec<u32> = mirrored.iter().map(|p| p.kind).collect();
        kinds.sort_unstable();
        assert_eq!(kinds, [SHAPE_TRIANGLE, SHAPE_TRIANGLE | FLAG_FLIP_FACE]);
    }

    #[test]
    fn a_spherical_point_light_becomes_an_emissive_sphere_of_equal_power() {
        let mut s = scene(vec![]);
        s.lights = Lights {
            diffuse: 0.5,
            points: vec![PointLight {
                position: Vec3::new(0.0, 5.0, 0.0),
                radius: 2.0,
                intensity: Vec3::splat(8.0),
            }],
            ..Lights::default()
        };
        let b = flatten(&s).unwrap();
        assert_eq!(b.primitives.len(), 1);
        let p = b.primitives[0];
        assert_eq!((p.kind, p.data[0]), (SHAPE_SPHERE, [0.0, 5.0, 0.0, 2.0]));
        let m = b.materials[p.material as usize];
        assert_eq!(m.kind, MATERIAL_DIFFUSE_LIGHT);
        // L = diffuse · I / (π r²) = 0.5 · 8 / 4π.
        let l = b.textures[m.texture as usize].even[0];
        assert!((l - 1.0 / PI).abs() < 1e-6, "{l}");
        assert_eq!(b.lights.len(), 1);
        assert_eq!(
            (b.lights[0].kind, b.lights[0].primitive, p.light),
            (LIGHT_SPHERE, 0, 0)
        );
    }

    #[test]
    fn the_header_carries_the_camera_settings_and_ambient() {
        let mut s = scene(vec![]);
        s.lights.ambient = Vec3::new(0.1, 0.2, 0.3);
        s.lights.directionals.push(DirectionalLight {
            direction: -Vec3::Y,
            irradiance: Vec3::ONE,
        });
        let b = flatten(&s).unwrap();
        let h = b.header;
        assert_eq!(h.ambient, [0.1, 0.2, 0.3]);
        assert_eq!(
            (h.width, h.height, h.samples, h.max_depth, h.seed),
            (16, 16, 4, 8, 3)
        );
        assert_eq!((h.primitive_count, h.light_count), (0, 1));
    }

    #[test]
    fn a_missing_material_and_a_singular_transform_are_errors() {
        let err = flatten(&scene(vec![object(
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            7,
            &[],
        )]));
        assert_eq!(
            err.unwrap_err(),
            LayoutError::MissingMaterial {
                object: 0,
                material: 7,
                count: 2
            }
        );
        let mut o = object(
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            0,
            &[],
        );
        o.world_from_object = Affine3A::from_scale(Vec3::new(1.0, 0.0, 1.0));
        assert_eq!(
            flatten(&scene(vec![o])).unwrap_err(),
            LayoutError::SingularTransform { object: 0 }
        );
    }
}
