//! Scenes shared by the CPU and GPU robustness tests (`tests/trace.rs`, `tests/gpu.rs`): the
//! furnace cases (every primitive kind, plain and transformed, at several sizes, near the
//! world's origin and far from it, seen from near and far), the book's ground sphere, and one
//! scene moved and scaled as a whole.
//!
//! In a furnace the background is a uniform radiance and every surface scatters without loss
//! (white Lambertian, white mirror, clear glass), so every path that leaves the scene carries
//! exactly the background back: an image that is not uniform shows a path that met its own
//! surface again and was trapped, or that leaked through a gap.

#![allow(dead_code)]

use glam::{Affine3A, Vec3};
use raytracer::scene::{
    Axis, Camera, Lights, Material, MaterialId, Object, Scene, Shape, Texture, Transform,
};

/// The furnace's background radiance.
pub const AMBIENT: f32 = 0.7;

/// The sizes (radius, half side) every shape is tried at.
pub const SIZES: [f32; 4] = [1e-3, 1.0, 1e3, 1e5];

/// The camera's distance from the shape, in units of its size.
pub const VIEWS: [f32; 3] = [4.0, 50.0, 500.0];

/// The lossless materials: white Lambertian, white mirror, clear glass.
pub fn materials() -> [Material; 3] {
    let white = Texture::Solid(Vec3::ONE);
    [
        Material::Lambertian {
            albedo: white.clone(),
        },
        Material::Metal {
            albedo: white,
            fuzz: 0.0,
        },
        Material::Dielectric { ref_idx: 1.5 },
    ]
}

/// Where a shape of `size` is centred: near the origin (a fraction of its size away), or far
/// from it (ten thousand sizes away, in no axis's direction).
pub fn centre(size: f32, far: bool) -> Vec3 {
    if far {
        Vec3::new(0.6, -0.3, 0.75) * (1e4 * size)
    } else {
        Vec3::new(0.3, -0.2, 0.1) * size
    }
}

/// One shape of the furnace: its name, its objects (material 0), and whether a path that
/// scatters off it without loss leaves after one bounce (true of everything that cannot see
/// itself: convex solids, flat shapes; not of the double cone, nor of glass, whose inside
/// reflects).
pub struct FurnaceShape {
    pub name: &'static str,
    pub objects: Vec<Object>,
    pub single_bounce: bool,
}

fn one(name: &'static str, shape: Shape, ops: &[Transform], single_bounce: bool) -> FurnaceShape {
    FurnaceShape {
        name,
        objects: vec![Object::new(shape, MaterialId(0), ops)],
        single_bounce,
    }
}

/// Every primitive kind, plain and under transforms, of size `s` centred on `c`.
pub fn shapes(s: f32, c: Vec3) -> Vec<FurnaceShape> {
    let up = |h: f32| c - Vec3::Y * h;
    let turn = |ops: &[Transform]| {
        let mut all = ops.to_vec();
        all.push(Transform::Rotate(Vec3::new(30.0, 20.0, 40.0)));
        all.push(Transform::Translate(c));
        all
    };
    let tilt = [
        Transform::Rotate(Vec3::new(1.0, 0.0, 0.0)),
        Transform::Translate(c),
    ];
    let p = |x: f32, z: f32| Vec3::new(x, 0.0, z) * (1000.0 * s);
    let big_triangle =
        |a, b, cc| Object::new(Shape::Triangle { a, b, c: cc }, MaterialId(0), &tilt);
    vec![
        one(
            "sphere",
            Shape::Sphere {
                center: c,
                radius: s,
            },
            &[],
            true,
        ),
        one(
            "ground sphere (radius 1e4 sizes, its top at the centre)",
            Shape::Sphere {
                center: up(1e4 * s),
                radius: 1e4 * s,
            },
            &[],
            true,
        ),
        one(
            "ellipsoid (scaled, turned sphere)",
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            &turn(&[Transform::Scale(Vec3::new(1.5, 1.0, 0.7) * s)]),
            true,
        ),
        one(
            "plane",
            Shape::Plane {
                axis: Axis::Y,
                position: c.y,
            },
            &[],
            true,
        ),
        one(
            "cylinder",
            Shape::Cylinder {
                center: c,
                radius: s,
            },
            &[],
            true,
        ),
        one(
            "limited cylinder",
            Shape::LimitedCylinder {
                center: up(0.5 * s),
                radius: 0.8 * s,
                height: s,
            },
            &[],
            true,
        ),
        one(
            "turned limited cylinder",
            Shape::LimitedCylinder {
                center: -Vec3::Y * (0.5 * s),
                radius: 0.8 * s,
                height: s,
            },
            &turn(&[]),
            true,
        ),
        one(
            "double cone",
            Shape::Cone {
                center: up(s),
                radius: s,
                height: s,
            },
            &[],
            false,
        ),
        one(
            "limited cone",
            Shape::LimitedCone {
                center: up(0.5 * s),
                radius: s,
                height: s,
            },
            &[],
            true,
        ),
        one(
            "turned limited cone",
            Shape::LimitedCone {
                center: -Vec3::Y * (0.5 * s),
                radius: s,
                height: s,
            },
            &turn(&[]),
            true,
        ),
        one(
            "turned cuboid",
            Shape::Cuboid {
                min: Vec3::splat(-0.5 * s),
                max: Vec3::splat(0.5 * s),
            },
            &turn(&[]),
            true,
        ),
        one(
            "rectangle",
            Shape::Rect {
                normal: Axis::Y,
                u0: c.x - s,
                u1: c.x + s,
                v0: c.z - s,
                v1: c.z + s,
                k: c.y,
            },
            &[],
            true,
        ),
        one(
            "turned rectangle",
            Shape::Rect {
                normal: Axis::Z,
                u0: -s,
                u1: s,
                v0: -s,
                v1: s,
                k: 0.0,
            },
            &turn(&[]),
            true,
        ),
        one(
            "triangle",
            Shape::Triangle {
                a: c + Vec3::new(-s, 0.0, -s),
                b: c + Vec3::new(s, 0.2 * s, -s),
                c: c + Vec3::new(0.0, -0.3 * s, s),
            },
            &[],
            true,
        ),
        FurnaceShape {
            name: "two triangles ±1000 sizes, tilted 1°",
            objects: vec![
                big_triangle(p(-1.0, -1.0), p(-1.0, 1.0), p(1.0, 1.0)),
                big_triangle(p(-1.0, -1.0), p(1.0, 1.0), p(1.0, -1.0)),
            ],
            single_bounce: true,
        },
    ]
}

/// A square camera of `pixels` and `spp` at `distance` from `at`, above it and to its side,
/// whose view holds a shape of `size` there.
pub fn camera(at: Vec3, size: f32, distance: f32, pixels: u32, spp: u32) -> Camera {
    let dir = Vec3::new(0.3, 0.5, -1.0).normalize();
    Camera {
        width: pixels,
        height: pixels,
        samples: spp,
        look_from: at + dir * distance,
        look_at: at,
        up: Vec3::Y,
        vfov_degrees: 2.0 * (1.6 * size / distance).atan().to_degrees(),
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: distance,
        max_depth: 64,
        seed: 5,
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    }
}

/// The furnace scene of `objects` (material 0 is `material`) seen by `camera`.
pub fn furnace(camera: Camera, objects: Vec<Object>, material: Material) -> Scene {
    Scene {
        camera,
        objects,
        materials: vec![material],
        lights: Lights {
            ambient: Vec3::splat(AMBIENT),
            ..Lights::default()
        },
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

/// The ground of "Ray Tracing in One Weekend"'s final scene, a sphere of radius `r` centred
/// `r` below the origin, seen from the book's camera, (13, 2, 3) looking at the origin with a
/// 20° field of view, as a white furnace.
pub fn book_ground(r: f32, pixels: u32, spp: u32, material: Material) -> Scene {
    let camera = Camera {
        width: pixels,
        height: pixels,
        samples: spp,
        look_from: Vec3::new(13.0, 2.0, 3.0),
        look_at: Vec3::ZERO,
        up: Vec3::Y,
        vfov_degrees: 20.0,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 10.0,
        max_depth: 64,
        seed: 5,
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    };
    let ground = Shape::Sphere {
        center: Vec3::new(0.0, -r, 0.0),
        radius: r,
    };
    furnace(
        camera,
        vec![Object::new(ground, MaterialId(0), &[])],
        material,
    )
}

/// `scene` scaled by `scale` about the origin, then moved by `shift`, camera and lights
/// included; radiances are unchanged, and point lights keep their irradiance at scaled
/// distances (intensity × scale²). A lens's aperture and focus distance scale with the scene;
/// a pinhole's focus distance stays as written, as it would in a scene file scaled by hand
/// (the default 10): its image must not depend on it.
pub fn moved(mut scene: Scene, scale: f32, shift: Vec3) -> Scene {
    let m = Affine3A::from_translation(shift) * Affine3A::from_scale(Vec3::splat(scale));
    for o in &mut scene.objects {
        *o = Object::placed(
            o.shape.clone(),
            o.material,
            m * o.world_from_object(),
            o.flip_face,
        );
    }
    let c = &mut scene.camera;
    c.look_from = m.transform_point3(c.look_from);
    c.look_at = m.transform_point3(c.look_at);
    if c.aperture > 0.0 {
        c.focus_distance *= scale;
        c.aperture *= scale;
    }
    for p in &mut scene.lights.points {
        p.position = m.transform_point3(p.position);
        p.radius *= scale;
        p.intensity *= scale * scale;
    }
    scene
}

/// `scenes/cornell_boxes.cfg` (the second book's Cornell box with its two turned boxes) at
/// `pixels`×`pixels` and `spp` samples: the scene the scale-invariance tests move and scale.
pub fn cornell_boxes(pixels: u32, spp: u32) -> Scene {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cornell_boxes.cfg");
    let mut scene = raytracer::scene::load_file(std::path::Path::new(path))
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    (
        scene.camera.width,
        scene.camera.height,
        scene.camera.samples,
    ) = (pixels, pixels, spp);
    scene
}

/// The placements the scale-invariance test renders one scene at: as written, moved by 10⁵,
/// and scaled by 10⁻³ and by 10⁴ (camera included).
pub fn placements() -> [(&'static str, f32, Vec3); 4] {
    [
        ("as written", 1.0, Vec3::ZERO),
        ("translated by 1e5", 1.0, Vec3::splat(1e5)),
        ("scaled by 1e-3", 1e-3, Vec3::ZERO),
        ("scaled by 1e4", 1e4, Vec3::ZERO),
    ]
}
