//! The scene of the FlipFace tests (`tests/trace.rs`, `tests/gpu.rs`): a glass sphere, with or
//! without FlipFace, over a checkered floor under a point light and a uniform background. A
//! Dielectric's medium is the shape's inside whatever FlipFace says, so both render alike.

#![allow(dead_code)]

use glam::Vec3;
use raytracer::scene::{
    Axis, Camera, Lights, Material, MaterialId, Object, PointLight, Scene, Shape, Texture,
};

/// The glass sphere over the floor, the sphere flipped when `flip`, at `pixels`² and `spp`.
pub fn scene(flip: bool, pixels: u32, spp: u32) -> Scene {
    let camera = Camera {
        width: pixels,
        height: pixels,
        samples: spp,
        look_from: Vec3::new(0.0, 1.0, -4.0),
        look_at: Vec3::ZERO,
        up: Vec3::Y,
        vfov_degrees: 40.0,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 10.0,
        max_depth: 64,
        seed: 1,
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    };
    let sphere = Shape::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    let mut glass = Object::new(sphere, MaterialId(0), &[]);
    glass.flip_face = flip;
    let floor = Shape::Plane {
        axis: Axis::Y,
        position: -1.0,
    };
    let materials = vec![
        Material::Dielectric { ref_idx: 1.5 },
        Material::Lambertian {
            albedo: Texture::Checker {
                even: Vec3::splat(0.8),
                odd: Vec3::splat(0.1),
                scale: 0.5,
                space: raytracer::scene::CheckerSpace::World,
            },
        },
    ];
    Scene {
        camera,
        objects: vec![glass, Object::new(floor, MaterialId(1), &[])],
        materials,
        lights: Lights {
            points: vec![PointLight {
                position: Vec3::new(2.0, 4.0, -2.0),
                radius: 0.0,
                intensity: Vec3::splat(20.0),
            }],
            ambient: Vec3::splat(0.3),
            ..Lights::default()
        },
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}
