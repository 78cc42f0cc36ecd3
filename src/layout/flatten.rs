//! `flatten`: the typed scene to `SceneBuffers`. It lays out the meshes (`mesh`: their
//! triangles and their own BVHs), gathers the primitives of every source (`sources`), builds the
//! top-level BVH over their world-space boxes, then writes each primitive's record in the BVH's
//! order (baking triangles to world space, adding its transform and its light entries), links
//! the instances to their meshes' BVHs (`instance`) and finishes the light table. Each step is a function of its own. It knows nothing
//! of scene-file syntax, nor of the renderers that read the buffers.

use super::bvh::build_bvh;
use super::camera::camera_record;
use super::environment::environment_map;
use super::instance::{instance_box, instance_record, link_meshes, mesh_lights};
use super::light_table::{LightTable, MAX_MESH_LIGHTS};
use super::material::{link_noise, mean_emission, push_material, push_media};
use super::mesh::{pack_meshes, MeshBuffers};
use super::primitive::{pack_shape, Baked};
use super::sources::Sources;
use super::transform::transform_record;
use super::*;
use crate::scene::{Scene, Transform};
use glam::{Affine3A, Vec3, Vec3A};
use obvhs::aabb::Aabb;

/// The most records an index buffer may address: `NONE` is reserved.
const MAX_INDEX: u32 = NONE - 1;

/// Flattens `scene` into the buffers both renderers read.
///
/// - Each primitive (`sources`: the scene's objects, then one emissive sphere per spherical
///   point light, then the mesh instances) becomes one record; its transform one
///   `TransformRecord`, or `NONE` when it is the identity. Triangles are baked to world space
///   (`transform` NONE); a mesh is stored once, in its own space, however many instances
///   place it.
/// - Bounded primitives come first, in the BVH's leaf order; the unbounded ones follow in
///   source order. Transforms and area lights are numbered in that same order.
/// - Materials keep the scene's order; the media of boundaries and the fog follow them
///   (`push_media`), then emissive spheres' materials.
///
/// The scene has been validated by the loader; the errors here are limits of the buffer
/// format, or scenes built by hand that break the scene model's promises.
pub fn flatten(scene: &Scene) -> Result<SceneBuffers, LayoutError> {
    let camera = camera_record(&scene.camera)?;
    let mut materials = Vec::with_capacity(scene.materials.len());
    let texels = Texels::of(&scene.images);
    for material in &scene.materials {
        push_material(&mut materials, material, &scene.images, &texels);
    }
    let (fog, media) = push_media(
        &mut materials,
        &scene.materials,
        scene.lights.fog.as_ref(),
        (&scene.images, &texels),
    );
    let sources = Sources::new(scene, &mut materials)?;
    check_count("primitives", sources.len())?;
    check_count("materials", materials.len())?;
    let mut meshes = pack_meshes(&scene.meshes)?;
    check_count("geometry records", meshes.geometry.len())?;

    let (boxes, bounded, unbounded) = world_boxes(&sources, &meshes, scene.camera.shutter);
    let radius = scene_radius(&boxes, scene.camera.look_from);
    let bvh = build_bvh(boxes)?;
    let order = bvh.order.iter().map(|&i| bounded[i as usize]);
    let radiances: Vec<Vec3> = materials
        .iter()
        .map(|m| mean_emission(m, &texels))
        .collect();
    let mut placed = place(scene, &sources, order.chain(unbounded), &radiances, &meshes)?;
    drop(bounded);
    check_count("transforms", placed.transforms.len())?;
    let env = scene.lights.environment.as_ref();
    let env = env.and_then(|e| environment_map(e, radius).map(|m| (e, m)));
    let env_entry = env
        .as_ref()
        .map(|(_, (_, record, power))| (*record, *power));
    let lights = placed.lights.finish(&scene.lights, radius, env_entry);
    check_count("lights", lights.len())?;
    let env_light = lights.iter().position(|l| l.kind == LIGHT_ENVIRONMENT);
    let mut geometry = std::mem::take(&mut meshes.geometry);
    let bvh_depth = bvh.depth.max(meshes.depth);
    link_noise(&mut materials, &mut geometry);
    check_count("geometry records", geometry.len())?;
    let mut bvh_nodes = bvh.nodes;
    link_meshes(&mut placed.primitives, meshes, &mut bvh_nodes);
    check_count("BVH nodes", bvh_nodes.len())?;

    let header = SceneHeader {
        ambient: scene.lights.ambient.to_array(),
        primitive_count: placed.primitives.len() as u32,
        bounded_count: bvh.order.len() as u32,
        light_count: lights.len() as u32,
        node_count: bvh_nodes.len() as u32,
        width: scene.camera.width,
        height: scene.camera.height,
        samples: scene.camera.samples,
        max_depth: scene.camera.max_depth,
        seed: scene.camera.seed,
        env_width: env.as_ref().map_or(0, |(e, _)| e.image.width),
        env_height: env.as_ref().map_or(0, |(e, _)| e.image.height),
        env_light: env_light.map_or(NONE, |i| i as u32),
        _pad_env: 0,
        fog,
        media,
        _pad_media: [0; 2],
    };
    Ok(SceneBuffers {
        header,
        camera,
        primitives: placed.primitives,
        transforms: placed.transforms,
        materials,
        lights,
        bvh_nodes,
        geometry,
        environment: env.map(|(_, (texture, _, _))| texture).unwrap_or_default(),
        texels,
        bvh_depth,
    })
}

/// The world-space boxes of the bounded primitives (a moving one's swept while `shutter` is
/// open), their source indices (box i bounds primitive `bounded[i]`), and the source indices
/// of the unbounded ones.
fn world_boxes(
    sources: &Sources,
    meshes: &MeshBuffers,
    shutter: [f32; 2],
) -> (Vec<Aabb>, Vec<u32>, Vec<u32>) {
    let mut boxes = Vec::with_capacity(sources.len());
    let mut bounded = Vec::with_capacity(sources.len());
    let mut unbounded = Vec::new();
    for index in 0..sources.len() {
        let world_box = match sources.instance(index) {
            Some((_, instance)) => Some(instance_box(instance, meshes, shutter)),
            None => Baked::of(&sources.get(index)).world_box(shutter),
        };
        match world_box {
            Some(b) => {
                boxes.push(b);
                bounded.push(index as u32);
            }
            None => unbounded.push(index as u32),
        }
    }
    (boxes, bounded, unbounded)
}

/// The records written in their final order, with what they refer to.
struct Placed {
    primitives: Vec<PrimitiveRecord>,
    transforms: Vec<TransformRecord>,
    lights: LightTable,
    /// Light-table entries taken by mesh triangles so far (at most `MAX_MESH_LIGHTS`).
    mesh_lights: usize,
}

/// Writes the record of each source primitive in `order` (source indices), its transform
/// record, and its area-light entries.
fn place(
    scene: &Scene,
    sources: &Sources,
    order: impl Iterator<Item = u32>,
    radiances: &[Vec3],
    meshes: &MeshBuffers,
) -> Result<Placed, LayoutError> {
    let mut out = Placed {
        primitives: Vec::with_capacity(sources.len()),
        transforms: Vec::new(),
        lights: LightTable::default(),
        mesh_lights: 0,
    };
    for index in order {
        if let Some((n, instance)) = sources.instance(index as usize) {
            place_instance(scene, n, instance, radiances, meshes, &mut out)?;
            continue;
        }
        let placement = sources.get(index as usize);
        let singular = LayoutError::SingularTransform {
            object: index as usize,
        };
        // Triangles are baked and need no inverse, but the scene model promises one for every
        // transform, so every shape is held to it.
        let m = &placement.world_from_object;
        if *m != Affine3A::IDENTITY && Transform::invert(m).is_err() {
            return Err(singular);
        }
        let baked = Baked::of(&placement);
        let transform = match &baked.world_from_object {
            None => NONE,
            Some(m) => {
                let record = transform_record(m, baked.velocity).ok_or(singular)?;
                out.transforms.push(record);
                (out.transforms.len() - 1) as u32
            }
        };
        let position = out.primitives.len() as u32;
        let radiance = radiances[baked.material as usize];
        let (kind, data) = pack_shape(&baked.shape);
        out.primitives.push(PrimitiveRecord {
            kind: kind | if baked.flip_face { FLAG_FLIP_FACE } else { 0 },
            material: baked.material,
            transform,
            light: out.lights.add_area_light(&baked, position, radiance),
            data,
        });
    }
    Ok(out)
}

/// Writes the record of mesh instance `n`, its transform and, when it emits, its triangles'
/// light entries (while `MAX_MESH_LIGHTS` allows).
fn place_instance(
    scene: &Scene,
    n: usize,
    instance: &crate::scene::MeshInstance,
    radiances: &[Vec3],
    meshes: &MeshBuffers,
    out: &mut Placed,
) -> Result<(), LayoutError> {
    let mut record = instance_record(scene, n, instance, meshes, &mut out.transforms)?;
    let radiance = radiances[record.material as usize];
    let count = meshes.meshes[instance.mesh.0 as usize].triangle_count as usize;
    if radiance.max_element() > 0.0 && out.mesh_lights + count <= MAX_MESH_LIGHTS {
        let position = out.primitives.len() as u32;
        let entries = mesh_lights(&record, position, &instance.world_from_object, meshes);
        record.light = out.lights.add_entries(entries, radiance);
        if record.light != NONE {
            out.mesh_lights += count;
        }
    }
    out.primitives.push(record);
    Ok(())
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
        Axis, Camera, DirectionalLight, Lights, Material, MaterialId, Object, PointLight, Shape,
        Texture,
    };
    use std::f32::consts::PI;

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
            shutter: [0.0, 1.0],
            path: crate::scene::CameraPath::STILL,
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
            meshes: Vec::new(),
            instances: Vec::new(),
            images: Vec::new(),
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
        let l = m.even[0];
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
        o.placing = Some(Box::new(crate::scene::Placing {
            world_from_object: Affine3A::from_scale(Vec3::new(1.0, 0.0, 1.0)),
            velocity: Vec3::ZERO,
        }));
        assert_eq!(
            flatten(&scene(vec![o])).unwrap_err(),
            LayoutError::SingularTransform { object: 0 }
        );
    }
}
