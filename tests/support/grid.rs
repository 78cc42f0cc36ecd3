//! A scene whose record tables run past one page of their textures (`gpu::records`, 2^20
//! records a page): `side` × `side` distinct Lambertian spheres in a square grid facing the
//! camera, filling a 16 × 16 image, under a grey sky. At a side of 1449 the primitives table
//! holds 2,099,601 records, so about half the spheres the image shows lie past its first page.

use crate::stacked::grey_sky;
use glam::Vec3;
use raytracer::layout::SceneBuffers;
use raytracer::scene::{Camera, CameraPath, MaterialId, Object, Shape};

/// The grid of `side` × `side` spheres, one sample per pixel.
pub fn sphere_grid(side: u32) -> SceneBuffers {
    let half = side as f32 / 2.0;
    let objects = (0..side * side)
        .map(|i| {
            let (x, y) = ((i % side) as f32 - half, (i / side) as f32 - half);
            let radius = 0.3 + 0.15 * (u64::from(i) * 7919 % 13) as f32 / 13.0;
            Object::new(
                Shape::Sphere {
                    center: Vec3::new(x, y, -1.2 * side as f32),
                    radius,
                },
                MaterialId(0),
                &[],
            )
        })
        .collect();
    let camera = Camera {
        width: 16,
        height: 16,
        samples: 1,
        look_from: Vec3::ZERO,
        look_at: Vec3::new(0.0, 0.0, -1.0),
        up: Vec3::Y,
        vfov_degrees: 45.0,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 1.0,
        max_depth: 4,
        seed: 9,
        path: CameraPath::STILL,
        shutter: [0.0, 1.0],
    };
    grey_sky(camera, objects, "the sphere grid")
}
