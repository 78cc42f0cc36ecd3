//! Moving scenes shared by the motion tests (`tests/motion.rs`) and the CPU-vs-GPU diffs
//! (`tests/gpu.rs`): every primitive kind moving (a shape without a transform, one with, a
//! world-space triangle, a mesh instance), moving emitters in the light table over a floor, at
//! a scale `s` and centred on `at`.

#![allow(dead_code)]

use glam::Vec3;
use raytracer::scene::{
    Axis, Camera, Lights, Material, MaterialId, Mesh, MeshId, MeshInstance, Object, Scene, Shading,
    Shape, Texture, Transform,
};

/// Materials: 0 grey Lambertian, 1 white emitter, 2 mirror, 3 glass.
pub fn materials() -> Vec<Material> {
    vec![
        Material::Lambertian {
            albedo: Texture::Solid(Vec3::splat(0.6)),
        },
        Material::DiffuseLight {
            emit: Texture::Solid(Vec3::splat(4.0)),
        },
        Material::Metal {
            albedo: Texture::Solid(Vec3::splat(0.9)),
            fuzz: 0.1,
        },
        Material::Dielectric { ref_idx: 1.5 },
    ]
}

/// A camera of `pixels` square and `spp` samples looking at `at` from `distance` away, with
/// the shutter `shutter`.
pub fn camera(at: Vec3, distance: f32, pixels: u32, spp: u32, shutter: [f32; 2]) -> Camera {
    let dir = Vec3::new(0.2, 0.45, 1.0).normalize();
    Camera {
        width: pixels,
        height: pixels,
        samples: spp,
        look_from: at + dir * distance,
        look_at: at,
        up: Vec3::Y,
        vfov_degrees: 50.0,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: distance,
        max_depth: 8,
        seed: 11,
        shutter,
        path: raytracer::scene::CameraPath::STILL,
    }
}

/// Object `shape` of `material` under `ops`, moving at `velocity`.
fn moving(shape: Shape, material: u32, ops: &[Transform], velocity: Vec3) -> Object {
    Object::new(shape, MaterialId(material), ops).moving(velocity)
}

/// The unit square z = 0, x and y in [0, 1], as two triangles facing +Z.
pub fn quad() -> Mesh {
    Mesh {
        name: "quad".into(),
        positions: vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ],
        normals: Vec::new(),
        uvs: Vec::new(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        material: Some(MaterialId(0)),
    }
}

/// Every primitive kind, scale `s`, around `at`, each moving by about its size while a shutter
/// of [0, 1] is open, in several directions; a still floor; a moving emissive sphere and
/// rectangle (in the light table), and an emissive mesh instance moving too.
pub fn objects(s: f32, at: Vec3) -> (Vec<Object>, Vec<MeshInstance>) {
    let p = |x: f32, y: f32, z: f32| at + Vec3::new(x, y, z) * s;
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z) * s;
    let turn = |scale: Vec3, to: Vec3| {
        [
            Transform::Scale(scale),
            Transform::Rotate(Vec3::new(20.0, 30.0, 10.0)),
            Transform::Translate(to),
        ]
    };
    let objects = vec![
        // The floor, still.
        Object::new(
            Shape::Plane {
                axis: Axis::Y,
                position: at.y - s,
            },
            MaterialId(0),
            &[],
        ),
        moving(
            Shape::Sphere {
                center: p(-2.0, 0.0, 0.0),
                radius: 0.5 * s,
            },
            0,
            &[],
            v(0.0, 0.8, 0.0),
        ),
        moving(
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            2,
            &turn(Vec3::new(0.6, 0.4, 0.3) * s, p(-0.5, 0.2, 0.5)),
            v(0.7, 0.0, -0.3),
        ),
        moving(
            Shape::Cuboid {
                min: p(0.5, -1.0, -0.5),
                max: p(1.2, -0.2, 0.2),
            },
            0,
            &[],
            v(0.0, 0.0, 0.9),
        ),
        moving(
            Shape::Cuboid {
                min: Vec3::splat(-0.5),
                max: Vec3::splat(0.5),
            },
            3,
            &turn(Vec3::splat(0.6 * s), p(2.0, -0.4, -0.5)),
            v(-0.6, 0.3, 0.0),
        ),
        moving(
            Shape::Triangle {
                a: p(-2.5, -1.0, -2.0),
                b: p(-1.0, -1.0, -2.0),
                c: p(-1.8, 0.5, -2.0),
            },
            0,
            &[],
            v(0.8, 0.0, 0.2),
        ),
        moving(
            Shape::LimitedCylinder {
                center: p(1.0, -1.0, 1.5),
                radius: 0.3 * s,
                height: 0.8 * s,
            },
            0,
            &[],
            v(-0.5, 0.0, 0.0),
        ),
        moving(
            Shape::LimitedCone {
                center: p(-1.0, -1.0, 1.5),
                radius: 0.4 * s,
                height: 0.9 * s,
            },
            2,
            &[],
            v(0.0, 0.5, -0.5),
        ),
        // Emitters in the light table, moving.
        moving(
            Shape::Sphere {
                center: p(0.5, 1.5, 0.5),
                radius: 0.25 * s,
            },
            1,
            &[],
            v(-1.0, 0.0, 0.4),
        ),
        moving(
            Shape::Rect {
                normal: Axis::Y,
                u0: at.x - 0.4 * s,
                u1: at.x + 0.4 * s,
                v0: at.z - 0.4 * s,
                v1: at.z + 0.4 * s,
                k: at.y + 2.5 * s,
            },
            1,
            &[],
            v(0.8, 0.0, 0.0),
        ),
    ];
    let (m, _) = Transform::compose(&[
        Transform::Scale(Vec3::splat(0.8 * s)),
        Transform::Rotate(Vec3::new(-60.0, 10.0, 0.0)),
        Transform::Translate(p(1.5, 0.8, -1.5)),
    ]);
    let instance = MeshInstance {
        mesh: MeshId(0),
        material: Some(MaterialId(1)),
        world_from_object: m,
        flip_face: false,
        flip_winding: false,
        shading: Shading::Flat,
        velocity: v(0.0, -0.6, 0.6),
    };
    (objects, vec![instance])
}

/// The moving scene of `objects` at scale `s` around `at`, seen by `camera`.
pub fn scene(camera: Camera, s: f32, at: Vec3) -> Scene {
    let (objects, instances) = objects(s, at);
    Scene {
        camera,
        objects,
        materials: materials(),
        lights: Lights {
            ambient: Vec3::splat(0.1),
            ..Lights::default()
        },
        meshes: vec![quad()],
        instances,
        images: Vec::new(),
    }
}
