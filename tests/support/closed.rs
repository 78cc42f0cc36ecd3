//! Closed surfaces shared by the CPU and GPU watertightness tests (`tests/trace.rs`,
//! `tests/gpu.rs`): a sphere of triangles that share every edge and vertex, and a room of six
//! rectangles that share their edges. Seen from inside under a bright background, neither may
//! let any light in.

#![allow(dead_code)]

use glam::{Affine3A, Vec3};
use raytracer::scene::{
    Axis, Camera, Lights, Material, MaterialId, Object, Scene, Shape, Texture, Transform,
};

/// A sphere of `level` subdivisions of the icosahedron (20·4^level triangles) of radius `r`
/// about `c`: a closed surface whose triangles share every edge and vertex exactly.
pub fn icosphere(level: u32, r: f32, c: Vec3) -> Vec<[Vec3; 3]> {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut vertices: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut midpoints = std::collections::HashMap::new();
        let mut mid = |a: usize, b: usize, vs: &mut Vec<Vec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                vs.push(((vs[a] + vs[b]) / 2.0).normalize());
                vs.len() - 1
            })
        };
        let mut next = Vec::new();
        for f in &faces {
            let ab = mid(f[0], f[1], &mut vertices);
            let bc = mid(f[1], f[2], &mut vertices);
            let ca = mid(f[2], f[0], &mut vertices);
            next.extend([[f[0], ab, ca], [f[1], bc, ab], [f[2], ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    faces
        .iter()
        .map(|f| f.map(|i| c + vertices[i] * r))
        .collect()
}

/// A closed room of six rectangles (a cube of half side `s` about the origin), turned and
/// moved as a whole by `ops`, each rectangle with its own copy of the transform.
pub fn room(s: f32, ops: &[Transform]) -> Vec<Object> {
    let rect = |normal, k| Shape::Rect {
        normal,
        u0: -s,
        u1: s,
        v0: -s,
        v1: s,
        k,
    };
    [Axis::X, Axis::Y, Axis::Z]
        .into_iter()
        .flat_map(|axis| [rect(axis, -s), rect(axis, s)])
        .map(|shape| Object::new(shape, MaterialId(0), ops))
        .collect()
}

/// The turns and scales the room is tried at: as is, turned, and turned, moved and large.
pub const ROOMS: [(Vec3, f32); 3] = [
    (Vec3::ZERO, 1.0),
    (Vec3::new(20.0, 30.0, 10.0), 1.0),
    (Vec3::new(45.0, 45.0, 0.0), 277.5),
];

/// A square pinhole camera of `pixels` and `spp`, 16 bounces at most.
fn camera(look_from: Vec3, look_at: Vec3, up: Vec3, vfov: f32, pixels: u32, spp: u32) -> Camera {
    Camera {
        width: pixels,
        height: pixels,
        samples: spp,
        look_from,
        look_at,
        up,
        vfov_degrees: vfov,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 10.0,
        max_depth: 16,
        seed: 1,
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    }
}

/// `objects` of white Lambertian 0.9 under a background of 1 and no lights, seen by `camera`.
fn closed_scene(camera: Camera, objects: Vec<Object>) -> Scene {
    Scene {
        camera,
        objects,
        materials: vec![Material::Lambertian {
            albedo: Texture::Solid(Vec3::splat(0.9)),
        }],
        lights: Lights {
            ambient: Vec3::ONE,
            ..Lights::default()
        },
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

/// The room of half side `scale` turned by `rotation` and moved by (3, 2, 1)·`scale`, seen from
/// inside with a wide view, and its world-from-room transform.
pub fn inside_room(rotation: Vec3, scale: f32, pixels: u32, spp: u32) -> (Scene, Affine3A) {
    let ops = [
        Transform::Rotate(rotation),
        Transform::Translate(Vec3::new(3.0, 2.0, 1.0) * scale),
    ];
    let m = Transform::compose(&ops).0;
    let cam = camera(
        m.transform_point3(Vec3::new(0.2, 0.1, -0.5) * scale),
        m.transform_point3(Vec3::new(0.0, 0.0, 1.0) * scale),
        m.transform_vector3(Vec3::Y),
        100.0,
        pixels,
        spp,
    );
    (closed_scene(cam, room(scale, &ops)), m)
}

/// The icosphere of `level` about `c` of radius `r`, seen from inside with a wide view.
pub fn inside_icosphere(level: u32, r: f32, c: Vec3, pixels: u32, spp: u32) -> Scene {
    let objects = icosphere(level, r, c)
        .into_iter()
        .map(|[a, b, cc]| Object::new(Shape::Triangle { a, b, c: cc }, MaterialId(0), &[]))
        .collect();
    let eye = c + Vec3::new(0.1, -0.2, 0.05) * r;
    let cam = camera(
        eye,
        c + Vec3::new(0.3, 0.2, 1.0) * r,
        Vec3::Y,
        120.0,
        pixels,
        spp,
    );
    closed_scene(cam, objects)
}
