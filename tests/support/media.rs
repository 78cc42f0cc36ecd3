//! Scenes with participating media and their closed forms, shared by the CPU and GPU tests
//! (`tests/media.rs`, `tests/gpu.rs`). Every case is tried at several sizes (1e-3 to 1e5) and
//! near the origin or far from it (ten thousand sizes away):
//!
//! - a slab (a cube, thin along Z, wide across) of an absorbing medium seen through along its
//!   normal in front of a uniform background: each camera path gets through without an
//!   interaction with probability exp(-σ·d), else is absorbed, so the mean is L·exp(-σ·d);
//! - a Lambertian floor under a directional light straight down, with slabs of media above it
//!   (absorbing or scattering, one or two with a gap between, the second a ray leaves and
//!   re-enters), seen from below the slabs with `maxDepth` 2: the only light is the direct
//!   light through the slabs, exp(-Σσ·d) of it, the unscattered part (a scattered path needs a
//!   third segment), so every pixel is a/π·E·exp(-Σσ·d) exactly;
//! - a furnace: an index-matched sphere of a lossless medium (albedo 1) under a uniform
//!   background and no light: whatever its optical thickness, the mean is the background.

#![allow(dead_code)]

use glam::Vec3;
use raytracer::scene::{
    Camera, DirectionalLight, Lights, Material, MaterialId, Medium, Object, Scene, Shape, Texture,
};

/// The sizes each case is tried at.
pub const SIZES: [f32; 4] = [1e-3, 1.0, 1e3, 1e5];

/// The background radiance of the slab and furnace scenes.
pub const BACKGROUND: f32 = 0.7;

/// The floor's albedo and the light's irradiance in the lit-floor scenes.
pub const FLOOR_ALBEDO: f32 = 0.5;
pub const IRRADIANCE: f32 = 2.0;

/// Where a case of `size` is centred: near the origin, or ten thousand sizes from it.
pub fn centre(size: f32, far: bool) -> Vec3 {
    if far {
        Vec3::new(0.6, -0.3, 0.75) * (1e4 * size)
    } else {
        Vec3::new(0.3, -0.2, 0.1) * size
    }
}

/// A medium of `density` and grey `albedo`, isotropic.
pub fn medium(density: f32, albedo: f32) -> Medium {
    Medium {
        density,
        albedo: Texture::Solid(Vec3::splat(albedo)),
        g: 0.0,
    }
}

fn boundary(medium: Medium) -> Material {
    Material::MediumBoundary {
        ref_idx: None,
        medium,
    }
}

/// A pinhole camera of `pixels`² pixels and `spp` samples at `from` looking at `at`, with
/// `vfov` degrees.
pub fn camera(from: Vec3, at: Vec3, up: Vec3, vfov: f32, pixels: u32, spp: u32) -> Camera {
    Camera {
        width: pixels,
        height: pixels,
        samples: spp,
        look_from: from,
        look_at: at,
        up,
        vfov_degrees: vfov,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 1.0,
        max_depth: 256,
        seed: 11,
        path: raytracer::scene::CameraPath::STILL,
        shutter: [0.0, 1.0],
    }
}

fn scene(camera: Camera, objects: Vec<Object>, materials: Vec<Material>, lights: Lights) -> Scene {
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

/// A slab of thickness `d` (along Z) and half width 1000·d (across), centred on `c`.
fn slab(c: Vec3, d: f32, material: u32) -> Object {
    let half = Vec3::new(1000.0 * d, 1000.0 * d, 0.5 * d);
    Object::new(
        Shape::Cuboid {
            min: c - half,
            max: c + half,
        },
        MaterialId(material),
        &[],
    )
}

/// The absorbing slab of `size` (its thickness) and density `tau / size` centred near or far,
/// seen through along Z from 4 sizes away by a camera of 0.02°, before a background
/// `BACKGROUND`; returns the scene and its closed form L·exp(-τ).
pub fn absorbing_slab(size: f32, far: bool, tau: f32, pixels: u32, spp: u32) -> (Scene, f64) {
    let c = centre(size, far);
    let camera = camera(c - Vec3::Z * (4.0 * size), c, Vec3::Y, 0.02, pixels, spp);
    let lights = Lights {
        ambient: Vec3::splat(BACKGROUND),
        ..Lights::default()
    };
    let materials = vec![boundary(medium(tau / size, 0.0))];
    let expected = f64::from(BACKGROUND) * (-f64::from(tau)).exp();
    (
        scene(camera, vec![slab(c, size, 0)], materials, lights),
        expected,
    )
}

/// The lit floor of `size` near or far: a floor (a wide, thin cube of albedo `FLOOR_ALBEDO`)
/// whose top is at `c`, a directional light of `IRRADIANCE` straight down, and above the
/// floor one slab per entry of `slabs` (height of its centre over the floor and optical
/// thickness, in sizes; each one size thick) of albedo `albedo`; seen from half a size above
/// the floor, straight down, with `maxDepth` 2. Returns the scene and its closed form
/// a/π·E·exp(-Σ τ).
pub fn lit_floor(
    size: f32,
    far: bool,
    slabs: &[(f32, f32)],
    albedo: f32,
    pixels: u32,
) -> (Scene, f64) {
    let c = centre(size, far);
    let mut cam = camera(c + Vec3::Y * (0.5 * size), c, Vec3::Z, 10.0, pixels, 2);
    cam.max_depth = 2;
    let lights = Lights {
        directionals: vec![DirectionalLight {
            direction: -Vec3::Y,
            irradiance: Vec3::splat(IRRADIANCE),
        }],
        ..Lights::default()
    };
    let floor_half = Vec3::new(1000.0 * size, 0.5 * size, 1000.0 * size);
    let floor_centre = c - Vec3::Y * (0.5 * size);
    let mut objects = vec![Object::new(
        Shape::Cuboid {
            min: floor_centre - floor_half,
            max: floor_centre + floor_half,
        },
        MaterialId(0),
        &[],
    )];
    let mut materials = vec![Material::Lambertian {
        albedo: Texture::Solid(Vec3::splat(FLOOR_ALBEDO)),
    }];
    let mut tau_sum = 0.0f64;
    for &(height, tau) in slabs {
        let half = Vec3::new(1000.0 * size, 0.5 * size, 1000.0 * size);
        let centre = c + Vec3::Y * (height * size);
        let (min, max) = (centre - half, centre + half);
        objects.push(Object::new(
            Shape::Cuboid { min, max },
            MaterialId(materials.len() as u32),
            &[],
        ));
        let density = tau / size;
        materials.push(boundary(medium(density, albedo)));
        // The thickness of the slab as written in f32 (far from the origin its faces are a few
        // thousand rounding units apart).
        tau_sum += f64::from(density) * (f64::from(max.y) - f64::from(min.y));
    }
    let expected = f64::from(FLOOR_ALBEDO * IRRADIANCE) / std::f64::consts::PI * (-tau_sum).exp();
    (scene(cam, objects, materials, lights), expected)
}

/// The furnace of `size` near or far: an index-matched sphere of radius `size` holding a
/// lossless medium (albedo 1) of optical radius `tau` (density τ / size) and asymmetry `g`,
/// under the background `BACKGROUND`, seen from 4 radii away so that it fills the view.
pub fn furnace(size: f32, far: bool, tau: f32, g: f32, pixels: u32, spp: u32) -> Scene {
    let c = centre(size, far);
    let from = c + Vec3::new(0.3, 0.5, -1.0).normalize() * (4.0 * size);
    let camera = camera(from, c, Vec3::Y, 20.0, pixels, spp);
    let lights = Lights {
        ambient: Vec3::splat(BACKGROUND),
        ..Lights::default()
    };
    let sphere = Object::new(
        Shape::Sphere {
            center: c,
            radius: size,
        },
        MaterialId(0),
        &[],
    );
    let material = boundary(Medium {
        density: tau / size,
        albedo: Texture::Solid(Vec3::ONE),
        g,
    });
    scene(camera, vec![sphere], vec![material], lights)
}
