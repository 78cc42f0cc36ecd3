//! The feature values (albedo, normal, depth) against what the scene says they must be: a
//! Lambertian's albedo is its colour, through a mirror it is the mirrored surface's (times the
//! mirror's colour), normals and depths of known shapes. On the CPU twin, sample by sample;
//! `tests/gpu.rs` proves the GPU twin gives the same buffers.

use glam::Vec3;
use raytracer::config::MemoryResolver;
use raytracer::cpu::camera::camera_ray;
use raytracer::cpu::rng::path_key;
use raytracer::cpu::{trace_sample, Features};
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::scene;

/// The scene `text` (a camera of `size`² pixels looking from `from` at `at`, then `rest`),
/// flattened.
fn buffers(size: u32, from: Vec3, at: Vec3, rest: &str) -> SceneBuffers {
    let text = format!(
        "camera : {{ resolution = {{ width = {size}; height = {size}; }}; samples = 4; maxDepth = 8;
           look_from = {{ x = {}; y = {}; z = {}; }}; look_at = {{ x = {}; y = {}; z = {}; }};
           up = {{ x = 0.0; y = 1.0; z = 0.0; }}; fieldOfView = 40.0; }};\n{rest}",
        from.x, from.y, from.z, at.x, at.y, at.z
    );
    let loaded = scene::load_str("features.cfg", &text, &MemoryResolver::default())
        .unwrap_or_else(|e| panic!("{e}"));
    flatten(&loaded.scene).unwrap()
}

/// Every sample's features of every pixel, row-major.
fn samples(b: &SceneBuffers, spp: u32) -> Vec<Vec<Features>> {
    let (w, h) = (b.header.width, b.header.height);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            (0..spp)
                .map(|s| trace_sample(b, x, y, s).features)
                .collect()
        })
        .collect()
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol
}

const LAMBERTIAN_WALL: &str = r#"
primitives : { planes = ( { axis = "Z"; position = 0.0;
  material = { name = "Lambertian"; color = { r = 0.8; g = 0.3; b = 0.2; }; }; } ); };
lights : { ambient = 0.5; };
"#;

#[test]
fn a_lambertians_albedo_is_its_colour_its_normal_faces_the_camera() {
    // A wall filling the view, seen from 5 units in front of it (z = 5, looking down -z).
    let b = buffers(12, Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, LAMBERTIAN_WALL);
    for pixel in samples(&b, 3) {
        for f in pixel {
            assert_eq!(f.albedo, Vec3::new(0.8, 0.3, 0.2));
            assert_eq!(f.normal, Vec3::Z);
            assert_eq!(f.emission, Vec3::ZERO, "a Lambertian emits nothing");
            assert!(f.hit && (f.depth - 5.0).abs() < 1e-4, "depth {}", f.depth);
        }
    }
    // Seen from behind, the normal still faces the camera.
    let b = buffers(6, Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, LAMBERTIAN_WALL);
    assert!(samples(&b, 2)
        .iter()
        .flatten()
        .all(|f| f.normal == Vec3::NEG_Z));
}

/// A mirror floor (metal of colour `tint`, fuzz `fuzz`) under a Lambertian ceiling, seen from
/// between them looking down at 45°.
fn mirror_room(tint: Vec3, fuzz: f32) -> SceneBuffers {
    let rest = format!(
        r#"primitives : {{ planes = (
  {{ axis = "Y"; position = 0.0; material = {{ name = "Metal";
     color = {{ r = {:?}; g = {:?}; b = {:?}; }}; fuzz = {fuzz:?}; }}; }},
  {{ axis = "Y"; position = 10.0; material = {{ name = "Lambertian";
     color = {{ r = 0.2; g = 0.6; b = 0.9; }}; }}; }} ); }};
lights : {{ ambient = 0.5; }};"#,
        tint.x, tint.y, tint.z
    );
    buffers(
        8,
        Vec3::new(0.0, 5.0, 0.0),
        Vec3::new(0.0, 0.0, -5.0),
        &rest,
    )
}

#[test]
fn through_a_mirror_the_albedo_is_the_mirrored_surfaces() {
    let b = mirror_room(Vec3::ONE, 0.0);
    for f in samples(&b, 2).into_iter().flatten() {
        assert_eq!(f.albedo, Vec3::new(0.2, 0.6, 0.9));
        assert_eq!(f.normal, Vec3::NEG_Y, "the ceiling's normal, facing down");
        assert!(f.hit && f.depth > 0.0);
    }
    // A tinted mirror tints what it shows.
    let b = mirror_room(Vec3::new(0.5, 1.0, 0.25), 0.0);
    for f in samples(&b, 2).into_iter().flatten() {
        assert!(
            close(f.albedo, Vec3::new(0.1, 0.6, 0.225), 1e-6),
            "{:?}",
            f.albedo
        );
    }
    // A fuzzed metal is glossy, not a mirror: its own colour and normal.
    let b = mirror_room(Vec3::new(0.5, 1.0, 0.25), 0.2);
    for f in samples(&b, 2).into_iter().flatten() {
        assert_eq!((f.albedo, f.normal), (Vec3::new(0.5, 1.0, 0.25), Vec3::Y));
    }
}

#[test]
fn glass_shows_what_lies_behind_and_in_it() {
    // A glass slab (a thick box) in front of the Lambertian wall: seen through it, or in its
    // reflection of the empty space behind the camera (the background, 0.5).
    let rest = r#"primitives : {
  planes = ( { axis = "Z"; position = 0.0;
    material = { name = "Lambertian"; color = { r = 0.8; g = 0.3; b = 0.2; }; }; } );
  cubes = ( { p0 = { x = -20.0; y = -20.0; z = 1.0; }; p1 = { x = 20.0; y = 20.0; z = 2.0; };
    material = { name = "Dielectric"; refIdx = 1.5; }; } ); };
lights : { ambient = 0.5; };"#;
    let b = buffers(6, Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, rest);
    let all: Vec<Features> = samples(&b, 16).into_iter().flatten().collect();
    let (wall, sky): (Vec<&Features>, Vec<&Features>) = all
        .iter()
        .partition(|f| f.albedo == Vec3::new(0.8, 0.3, 0.2));
    assert!(sky
        .iter()
        .all(|f| f.albedo == Vec3::splat(0.5) && f.normal == Vec3::ZERO));
    // Normal incidence on glass of index 1.5 reflects 4% at each face: most samples see the
    // wall, with its normal, and the depth is the slab's front face (3 units away).
    assert!(
        wall.len() > all.len() * 8 / 10,
        "{} of {}",
        wall.len(),
        all.len()
    );
    assert!(!sky.is_empty(), "some samples see the reflection");
    assert!(wall.iter().all(|f| f.normal == Vec3::Z));
    assert!(all.iter().all(|f| f.hit && (f.depth - 3.0).abs() < 1e-4));
}

#[test]
fn a_spheres_normals_point_from_its_centre() {
    // A unit sphere at the origin seen from z = 4: each sample's normal is the normal where
    // that sample's own camera ray meets the sphere, found here in closed form.
    let rest = r#"primitives : { spheres = ( { x = 0.0; y = 0.0; z = 0.0; r = 1.0;
  material = { name = "Lambertian"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } ); };
lights : { ambient = 0.5; };"#;
    let size = 24;
    let b = buffers(size, Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, rest);
    let (mut on, mut off) = (0, 0);
    for (i, pixel) in samples(&b, 4).iter().enumerate() {
        let (x, y) = (i as u32 % size, i as u32 / size);
        for (s, f) in pixel.iter().enumerate() {
            let key = path_key(b.header.seed, x, y, s as u32);
            let ray = camera_ray(&b.camera, &b.header, x, y, key);
            // |o + t d| = 1 for the unit direction d.
            let (o, d) = (ray.origin, ray.direction);
            let (half_b, c) = (o.dot(d), o.length_squared() - 1.0);
            let disc = half_b * half_b - c;
            if disc.abs() < 1e-3 {
                continue; // grazing: either answer is right
            }
            assert_eq!(f.hit, disc > 0.0, "pixel ({x}, {y}) sample {s}");
            if disc < 0.0 {
                assert_eq!(f.normal, Vec3::ZERO);
                off += 1;
                continue;
            }
            let expected = o + d * (-half_b - disc.sqrt());
            assert!(
                close(f.normal, expected, 2e-4),
                "pixel ({x}, {y}) sample {s}: {} vs {expected}",
                f.normal
            );
            assert!(
                (f.depth - (4.0 - expected.z)).abs() < 1e-4,
                "depth {}",
                f.depth
            );
            on += 1;
        }
    }
    assert!(
        on > 500 && off > 500,
        "{on} samples on the sphere, {off} off"
    );
}

#[test]
fn a_cubes_faces_have_their_axis_normals_and_the_sky_none() {
    let rest = r#"primitives : { cubes = ( { p0 = { x = -0.5; y = -0.5; z = -0.5; };
  p1 = { x = 0.5; y = 0.5; z = 0.5; };
  material = { name = "Lambertian"; color = { r = 0.6; g = 0.6; b = 0.6; }; }; } ); };
lights : { ambient = 0.25; };"#;
    let b = buffers(16, Vec3::new(2.0, 1.5, 3.0), Vec3::ZERO, rest);
    let mut faces = [0; 3];
    for f in samples(&b, 2).into_iter().flatten() {
        if !f.hit {
            assert_eq!((f.albedo, f.normal), (Vec3::splat(0.25), Vec3::ZERO));
            assert_eq!(f.emission, Vec3::splat(0.25), "the sky seen directly");
            continue;
        }
        assert_eq!((f.albedo, f.emission), (Vec3::splat(0.6), Vec3::ZERO));
        // Only the faces towards the camera (+x, +y, +z) are seen.
        let face = [Vec3::X, Vec3::Y, Vec3::Z]
            .iter()
            .position(|&n| n == f.normal)
            .unwrap_or_else(|| panic!("normal {}", f.normal));
        faces[face] += 1;
    }
    assert!(faces.iter().all(|&n| n > 10), "{faces:?}");
}

#[test]
fn an_emitter_seen_directly_is_its_own_albedo_and_emission_but_not_from_behind() {
    // A light facing the camera (+z) fills the view; seen from behind it is black.
    let light = r#"primitives : { XYrectangle = ( { x0 = -50.0; x1 = 50.0; y0 = -50.0; y1 = 50.0;
  k = 0.0; material = { name = "diffuseLight"; color = { r = 4.0; g = 0.5; b = 2.0; }; }; } ); };
lights : { ambient = 0.0; };"#;
    let b = buffers(6, Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, light);
    for f in samples(&b, 2).into_iter().flatten() {
        assert_eq!(f.emission, Vec3::new(4.0, 0.5, 2.0));
        assert_eq!((f.albedo, f.normal), (Vec3::new(1.0, 0.5, 1.0), Vec3::Z));
    }
    let b = buffers(6, Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, light);
    for f in samples(&b, 2).into_iter().flatten() {
        assert_eq!((f.emission, f.albedo), (Vec3::ZERO, Vec3::ZERO));
        assert_eq!(f.normal, Vec3::NEG_Z);
    }
    // Through a mirror, an emitter's light is no longer the camera ray's own.
    let b = mirror_room(Vec3::ONE, 0.0);
    assert!(samples(&b, 1)
        .iter()
        .flatten()
        .all(|f| f.emission == Vec3::ZERO));
}
