//! A scene whose samples run long loops in the kernel: `n` coincident Lambertian spheres of
//! radius 1 at (0, 0, -3) (or cylinders or cones there) under a grey sky, filling the middle
//! of an 8 × 8 image. Their boxes are one box, so every ray that meets them (the camera ray,
//! and the bounce that leaves them) walks the whole BVH and tests every shape: a sample costs
//! about `n` loop iterations, the work a software adapter's loop cap
//! (`plan::SOFTWARE_LOOP_CAP`) counts.

use glam::Vec3;
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::scene::Texture;
use raytracer::scene::{
    Camera, CameraPath, Lights, Material, MaterialId, Mesh, Object, Scene, Shape,
};

/// The scene of `n` coincident spheres, `samples` samples per pixel.
pub fn stacked_spheres(n: u32, samples: u32) -> SceneBuffers {
    stacked_shapes(stacked_sphere(), n, samples)
}

/// The sphere of radius 1 at (0, 0, -3).
pub fn stacked_sphere() -> Shape {
    Shape::Sphere {
        center: Vec3::new(0.0, 0.0, -3.0),
        radius: 1.0,
    }
}

/// The quadrics of the same size and place as the sphere: a limited cylinder and a limited
/// cone of radius 1 and height 2 about the sphere's vertical axis.
pub fn stacked_quadrics() -> [Shape; 2] {
    let center = Vec3::new(0.0, -1.0, -3.0);
    [
        Shape::LimitedCylinder {
            center,
            radius: 1.0,
            height: 2.0,
        },
        Shape::LimitedCone {
            center,
            radius: 1.0,
            height: 2.0,
        },
    ]
}

/// The scene of `n` coincident copies of `shape`, `samples` samples per pixel.
pub fn stacked_shapes(shape: Shape, n: u32, samples: u32) -> SceneBuffers {
    let object = Object::new(shape, MaterialId(0), &[]);
    let camera = Camera {
        width: 8,
        height: 8,
        samples,
        look_from: Vec3::ZERO,
        look_at: Vec3::new(0.0, 0.0, -1.0),
        up: Vec3::Y,
        vfov_degrees: 50.0,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 3.0,
        max_depth: 8,
        seed: 5,
        path: CameraPath::STILL,
        shutter: [0.0, 1.0],
    };
    grey_sky(camera, vec![object; n as usize], "the stacked shapes")
}

/// `objects`, all of one grey Lambertian material, seen by `camera` under a uniform grey sky:
/// the flattened scene (`what` names it in the panic if it does not flatten).
pub fn grey_sky(camera: Camera, objects: Vec<Object>, what: &str) -> SceneBuffers {
    grey_sky_with_meshes(camera, objects, Vec::new(), what)
}

/// `grey_sky` with `meshes` in the scene (placed by no instance unless an object does).
pub fn grey_sky_with_meshes(
    camera: Camera,
    objects: Vec<Object>,
    meshes: Vec<Mesh>,
    what: &str,
) -> SceneBuffers {
    let scene = Scene {
        camera,
        objects,
        materials: vec![Material::Lambertian {
            albedo: Texture::Solid(Vec3::splat(0.6)),
        }],
        lights: Lights {
            ambient: Vec3::splat(0.5),
            ..Lights::default()
        },
        meshes,
        instances: Vec::new(),
        images: Vec::new(),
    };
    flatten(&scene).unwrap_or_else(|err| panic!("{what} flatten: {err}"))
}
