//! The lit-floor scenes and their closed forms, shared by the CPU and GPU tests
//! (`tests/trace.rs`, `tests/gpu.rs`): a Lambertian floor of albedo 0.5 seen at one point
//! through a narrow camera, under a light whose irradiance there is known exactly, so that the
//! floor's radiance there is a/π·E. The floor is a plane, or the ground sphere of "Ray Tracing in
//! One Weekend"'s final scene, whose hit points carry rounding errors of about 1e-4.

#![allow(dead_code)]

use glam::Vec3;
use raytracer::scene::{
    Axis, Camera, DirectionalLight, Lights, Material, MaterialId, Object, PointLight, Scene, Shape,
    Texture, Transform,
};
use std::f64::consts::PI;

/// The floors the closed forms are checked on: the plane y = 0, and a sphere of radius 1000
/// centred 1000 below the origin (whose top, the seen point, is the same point with the same
/// normal).
#[derive(Debug, Clone, Copy)]
pub enum Ground {
    Plane,
    Sphere,
}

pub const GROUNDS: [Ground; 2] = [Ground::Plane, Ground::Sphere];

fn grey(x: f32) -> Texture {
    Texture::Solid(Vec3::splat(x))
}

fn emitter(le: f32) -> Material {
    Material::DiffuseLight { emit: grey(le) }
}

fn object(shape: Shape, material: u32, ops: &[Transform]) -> Object {
    Object::new(shape, MaterialId(material), ops)
}

/// The floor (`ground`, its top at the origin) of albedo 0.5 seen at its origin through a
/// narrow camera from the side (so nothing above the floor hides it), 4×4 pixels and `spp`
/// samples, with `emitters` (material 1 onward: `materials_after`) and `lights` added.
pub fn lit_floor(
    ground: Ground,
    emitters: Vec<Object>,
    materials_after: Vec<Material>,
    lights: Lights,
    spp: u32,
) -> Scene {
    let camera = Camera {
        width: 4,
        height: 4,
        samples: spp,
        look_from: Vec3::new(4.0, 1.0, 0.3),
        look_at: Vec3::ZERO,
        up: Vec3::Y,
        vfov_degrees: 0.2,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 10.0,
        max_depth: 64,
        seed: 1,
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    };
    let floor = match ground {
        Ground::Plane => Shape::Plane {
            axis: Axis::Y,
            position: 0.0,
        },
        Ground::Sphere => Shape::Sphere {
            center: Vec3::new(0.0, -1000.0, 0.0),
            radius: 1000.0,
        },
    };
    let mut objects = vec![object(floor, 0, &[])];
    objects.extend(emitters);
    let mut materials = vec![Material::Lambertian { albedo: grey(0.5) }];
    materials.extend(materials_after);
    Scene {
        camera,
        objects,
        materials,
        lights,
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

/// Irradiance at a point on the axis of a parallel square emitter of half side s at height h,
/// radiance Le: four times the corner form factor of a rectangle (Howell's catalogue, C-11):
/// E = 4·Le·(A / √(1 + A²))·atan(A / √(1 + A²)) with A = s / h; as A → ∞ it tends to π·Le.
pub fn square_irradiance(le: f64, s: f64, h: f64) -> f64 {
    let a = s / h;
    let k = a / (1.0 + a * a).sqrt();
    4.0 * le * k * k.atan()
}

/// A square emitter of half side 1 facing down at height 2 (material 1), as a flipped XZ
/// rectangle, as two triangles wound to face down, or as the bottom face of a cuboid.
pub fn square_emitters(form: usize) -> Vec<Object> {
    match form {
        0 => vec![object(
            Shape::Rect {
                normal: Axis::Y,
                u0: -1.0,
                u1: 1.0,
                v0: -1.0,
                v1: 1.0,
                k: 2.0,
            },
            1,
            &[Transform::FlipFace],
        )],
        1 => {
            let p = |x: f32, z: f32| Vec3::new(x, 2.0, z);
            // (b - a) × (c - a) = (+X) × (+Z) = -Y: facing down.
            vec![
                object(
                    Shape::Triangle {
                        a: p(-1.0, -1.0),
                        b: p(1.0, -1.0),
                        c: p(1.0, 1.0),
                    },
                    1,
                    &[],
                ),
                object(
                    Shape::Triangle {
                        a: p(-1.0, -1.0),
                        b: p(1.0, 1.0),
                        c: p(-1.0, 1.0),
                    },
                    1,
                    &[],
                ),
            ]
        }
        _ => vec![object(
            Shape::Cuboid {
                min: Vec3::new(-1.0, 2.0, -1.0),
                max: Vec3::new(1.0, 3.0, 1.0),
            },
            1,
            &[],
        )],
    }
}

/// A lit floor with the radiance it must show, and the relative slack for what the closed form
/// idealises (the pixel's footprint, a cut path length).
pub struct ClosedForm {
    pub name: String,
    pub scene: Scene,
    pub expected: f64,
    pub slack: f64,
}

/// Every lit floor of the suite over `ground`:
/// - a point light of intensity I at height h above the seen point: E = I / h², sampled
///   exactly (a delta), so only the pixel's footprint (a 0.2° view, cos³ of a milliradian)
///   departs from the point formula;
/// - a directional light of irradiance E arriving at 60° from the normal: E·cos 60°;
/// - radiance Le = 2 from a 2×2 square at height 2 (A = 1/2), E from `square_irradiance`,
///   through light sampling with MIS, in each area-light form;
/// - a sphere of radius r and radiance Le centred at height h over the seen point:
///   E = π·Le·(r/h)² (the projected solid angle of the cap sin²α = r²/h²), so L = a·Le·(r/h)²;
///   and the same shrunk and raised (r = 0.05 at h = 200), where a sampled point left a little
///   inside the sphere by rounding would block its own shadow ray.
pub fn closed_forms(ground: Ground, spp: u32) -> Vec<ClosedForm> {
    let a_over_pi = 0.5 / PI;
    let (i, h) = (3.0f32, 2.0f32);
    let point = Lights {
        points: vec![PointLight {
            position: Vec3::new(0.0, h, 0.0),
            radius: 0.0,
            intensity: Vec3::splat(i),
        }],
        ..Lights::default()
    };
    let e = 1.5f32;
    let directional = Lights {
        directionals: vec![DirectionalLight {
            direction: Vec3::new(3f32.sqrt() / 2.0, -0.5, 0.0),
            irradiance: Vec3::splat(e),
        }],
        ..Lights::default()
    };
    let mut cases = vec![
        ClosedForm {
            name: format!("point light over {ground:?}"),
            scene: lit_floor(ground, vec![], vec![], point, spp.min(4)),
            expected: a_over_pi * f64::from(i / (h * h)),
            slack: 1e-3,
        },
        ClosedForm {
            name: format!("directional light over {ground:?}"),
            scene: lit_floor(ground, vec![], vec![], directional, spp.min(4)),
            expected: a_over_pi * f64::from(e * 0.5),
            slack: 1e-4,
        },
    ];
    for form in 0..3 {
        cases.push(ClosedForm {
            name: format!("square emitter form {form} over {ground:?}"),
            scene: lit_floor(
                ground,
                square_emitters(form),
                vec![emitter(2.0)],
                Lights::default(),
                spp,
            ),
            expected: a_over_pi * square_irradiance(2.0, 1.0, 2.0),
            slack: 2e-3,
        });
    }
    for (le, r, h) in [
        (4.0f32, 0.5f32, 2.0f32),
        (1.0 / (0.05f32 / 200.0).powi(2), 0.05, 200.0),
    ] {
        let sphere = object(
            Shape::Sphere {
                center: Vec3::new(0.0, h, 0.0),
                radius: r,
            },
            1,
            &[],
        );
        cases.push(ClosedForm {
            name: format!("sphere emitter of radius {r} at {h} over {ground:?}"),
            scene: lit_floor(
                ground,
                vec![sphere],
                vec![emitter(le)],
                Lights::default(),
                spp,
            ),
            expected: f64::from(0.5 * le * (r / h) * (r / h)),
            slack: 2e-3,
        });
    }
    cases
}
