//! Motion blur on the CPU reference: a moving sphere's blurred coverage of a pixel row against
//! its closed form (the time each film point is covered, integrated over each pixel) at several
//! scales and distances from the origin; a zero velocity and the shutter's times leaving a
//! still scene's samples bit for bit; the BVH's swept boxes against a brute-force search of
//! every moving primitive kind at random times; next-event estimation of moving emitters
//! against BSDF sampling alone; the scene keys.

#[path = "support/moving.rs"]
mod moving;

use glam::{DVec3, Vec3};
use raytracer::cpu::intersect::{closest_hit, intersect_primitive};
use raytracer::cpu::ray::{Ray, T_FAR};
use raytracer::cpu::trace_sample;
use raytracer::layout::{flatten, SceneBuffers, NONE};
use raytracer::scene::{
    Camera, CameraPath, Lights, Material, MaterialId, Object, Scene, Shape, Texture,
};

/// A camera of `width` × 1 pixels (square), looking along -Z at `at` from `distance`, whose
/// pixels are `pixel` wide at `at`.
fn row_camera(
    at: Vec3,
    distance: f32,
    pixel: f32,
    width: u32,
    spp: u32,
    shutter: [f32; 2],
) -> Camera {
    Camera {
        width,
        height: 1,
        samples: spp,
        look_from: at + Vec3::Z * distance,
        look_at: at,
        up: Vec3::Y,
        vfov_degrees: 2.0 * (0.5 * pixel / distance).atan().to_degrees(),
        aspect_ratio: width as f32,
        aperture: 0.0,
        focus_distance: distance,
        max_depth: 1,
        seed: 3,
        shutter,
        path: CameraPath::STILL,
    }
}

/// An emitter of radiance 1 moving across the row: a path of one bounce sees 1 where it meets
/// it and 0 elsewhere, so a pixel's mean is the fraction of its (film point, time) samples
/// that meet it.
fn row_scene(camera: Camera, sphere: Object) -> Scene {
    Scene {
        camera,
        objects: vec![sphere],
        materials: vec![Material::DiffuseLight {
            emit: Texture::Solid(Vec3::ONE),
        }],
        lights: Lights::default(),
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

/// The fraction of the shutter during which the ray from `eye` along the unit `d` meets the
/// sphere of radius `r` whose centre moves as `c0 + t·v`: the squared distance of the centre
/// from the line is a quadratic in t, at most r² between its roots.
fn covered_fraction(eye: DVec3, d: DVec3, c0: DVec3, v: DVec3, r: f64, shutter: [f64; 2]) -> f64 {
    let perp = |x: DVec3| x - d * x.dot(d);
    let (w0, w1) = (perp(c0 - eye), perp(v));
    let (a, b, c) = (w1.dot(w1), w0.dot(w1), w0.dot(w0) - r * r);
    let (lo, hi) = if a == 0.0 {
        if c > 0.0 {
            return 0.0;
        }
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        let disc = b * b - a * c;
        if disc < 0.0 {
            return 0.0;
        }
        ((-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a)
    };
    let overlap = hi.min(shutter[1]) - lo.max(shutter[0]);
    overlap.max(0.0) / (shutter[1] - shutter[0])
}

/// The expected mean of pixel `px` of the row: `covered_fraction` of each film point,
/// averaged over the pixel by the midpoint rule on an n × n grid (the fraction is a continuous
/// function of the point, so the rule converges as 1/n²), through the camera record's own
/// frame in f64.
fn expected_coverage(buffers: &SceneBuffers, px: u32, sphere: (DVec3, DVec3, f64), n: u32) -> f64 {
    let c = &buffers.camera;
    let h = &buffers.header;
    let [eye, to_ll, hor, ver] =
        [c.origin, c.to_lower_left, c.horizontal, c.vertical].map(|v| Vec3::from(v).as_dvec3());
    let shutter = [f64::from(c.shutter_open), f64::from(c.shutter_close)];
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let s = (f64::from(px) + (f64::from(i) + 0.5) / f64::from(n)) / f64::from(h.width);
            let t = 1.0 - ((f64::from(j) + 0.5) / f64::from(n)) / f64::from(h.height);
            let d = (to_ll + hor * s + ver * t).normalize();
            sum += covered_fraction(eye, d, sphere.0, sphere.1, sphere.2, shutter);
        }
    }
    sum / f64::from(n * n)
}

#[test]
fn a_moving_sphere_covers_each_pixel_of_a_row_for_the_time_its_points_are_covered() {
    // An emitter of radius 0.3 (in units of the scale) crosses a row of 16 pixels 0.15 units
    // wide, from 0.8 left of its centre to 0.7 right while the shutter is open: the pixels it
    // passes over are blurred, each by the time its film points are covered, which
    // `expected_coverage` integrates in f64. At scales 1e-3 to 1e5, near the origin and 1e4
    // scales away from it, under two shutters. Each pixel mean of N samples of a 0/1 variable
    // lies within 4 standard errors sqrt(p(1-p)/N) of its expectation (plus 2e-3 for the f32
    // geometry 1e4 scales from the origin, whose coordinates round by 1e-3 of the scale).
    let (width, spp) = (16u32, 4096u32);
    let mut failures = Vec::new();
    let mut blurred = 0;
    for scale in [1e-3f32, 1.0, 1e5] {
        for far in [false, true] {
            for shutter in [[0.0f32, 1.0], [-0.5, 0.25]] {
                let at = if far {
                    Vec3::new(0.6, -0.3, 0.75) * (1e4 * scale)
                } else {
                    Vec3::ZERO
                };
                let camera = row_camera(at, 20.0 * scale, 0.15 * scale, width, spp, shutter);
                let (span0, span1) = (shutter[0], shutter[1]);
                // Centre at -0.8 when the shutter opens, +0.7 when it closes.
                let velocity = Vec3::X * (1.5 * scale / (span1 - span0));
                let c0 = at + Vec3::X * (-0.8 * scale) - velocity * span0;
                let r = 0.3 * scale;
                let sphere = Object::new(
                    Shape::Sphere {
                        center: c0,
                        radius: r,
                    },
                    MaterialId(0),
                    &[],
                )
                .moving(velocity);
                let buffers = flatten(&row_scene(camera, sphere)).unwrap();
                let exact = (c0.as_dvec3(), velocity.as_dvec3(), f64::from(r));
                for px in 0..width {
                    let hits: f64 = (0..spp)
                        .map(|i| f64::from(trace_sample(&buffers, px, 0, i).radiance.x))
                        .sum();
                    let mean = hits / f64::from(spp);
                    let p = expected_coverage(&buffers, px, exact, 64);
                    let se = (p * (1.0 - p) / f64::from(spp)).sqrt();
                    let slack = if far { 2e-3 } else { 1e-4 };
                    blurred += u32::from(p > 0.05 && p < 0.95);
                    if (mean - p).abs() > 4.0 * se + slack {
                        failures.push(format!(
                            "scale {scale:e}, far {far}, shutter {shutter:?}, pixel {px}: \
                             {mean:.4} against {p:.4} ± {se:.4}"
                        ));
                    }
                }
            }
        }
    }
    // The blur is real: most of the row is partly covered.
    assert!(blurred > 12 * 10, "{blurred} blurred pixels");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every sample's radiance and ray count, as bits.
fn samples(buffers: &SceneBuffers) -> Vec<([u32; 3], u32)> {
    let h = &buffers.header;
    let mut out = Vec::new();
    for py in 0..h.height {
        for px in 0..h.width {
            for i in 0..h.samples {
                let s = trace_sample(buffers, px, py, i);
                out.push((s.radiance.to_array().map(f32::to_bits), s.rays));
            }
        }
    }
    out
}

#[test]
fn any_shutter_leaves_a_still_scene_sample_for_sample() {
    // A still scene's samples do not depend on the shutter (its time is drawn in a dimension
    // of its own, and nothing still reads it), bit for bit. (A zero `velocity` is a still
    // object: see `the_scene_format_reads_shutter_and_velocity`.)
    let camera = |shutter| moving::camera(Vec3::ZERO, 8.0, 12, 3, shutter);
    let still = |mut scene: Scene| {
        for o in &mut scene.objects {
            *o = Object::placed(
                o.shape.clone(),
                o.material,
                o.world_from_object(),
                o.flip_face,
            );
        }
        for i in &mut scene.instances {
            i.velocity = Vec3::ZERO;
        }
        scene
    };
    let base = still(moving::scene(camera([0.0, 1.0]), 1.0, Vec3::ZERO));
    let a = flatten(&base).unwrap();
    assert!(a.transforms.iter().all(|t| t.moving == 0));
    let reference = samples(&a);
    let mut other = base.clone();
    other.camera.shutter = [3.0, 7.5];
    assert_eq!(reference, samples(&flatten(&other).unwrap()));
    // While the moving scene is another image.
    let blurred = flatten(&moving::scene(camera([0.0, 1.0]), 1.0, Vec3::ZERO)).unwrap();
    assert_ne!(reference, samples(&blurred));
}

/// A uniform number in [0, 1) from a 64-bit LCG.
fn lcg(state: &mut u64) -> f32 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 40) as f32 / (1u64 << 24) as f32
}

#[test]
fn the_bvh_bounds_every_moving_primitive_where_it_is_at_any_time() {
    // Every moving primitive kind (a shape without a transform, with one, a world-space
    // triangle, a mesh instance, emitters), at scales 1e-3 to 1e5 near the origin and 1e4
    // scales away: random rays at random times within the shutter find through the BVH
    // exactly the nearest hit a brute-force test of every primitive finds; many of them hit a
    // moving primitive where its box at time 0 would not have it.
    for (scale, far) in [(1e-3f32, false), (1.0, false), (1.0, true), (1e5, true)] {
        let at = if far {
            Vec3::new(0.6, -0.3, 0.75) * (1e4 * scale)
        } else {
            Vec3::ZERO
        };
        let shutter = [-0.5f32, 1.5];
        let camera = moving::camera(at, 8.0 * scale, 4, 1, shutter);
        let buffers = flatten(&moving::scene(camera, scale, at)).unwrap();
        let moving_count = buffers.transforms.iter().filter(|t| t.moving != 0).count();
        assert_eq!(moving_count, 10, "every primitive but the floor moves");
        let mut state = 7u64;
        let (mut hits, mut moved_hits) = (0, 0);
        for _ in 0..4000 {
            let mut next = || lcg(&mut state);
            let origin = at + Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * (8.0 * scale);
            let d = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize();
            let time = shutter[0] + (shutter[1] - shutter[0]) * next();
            let ray = Ray {
                origin,
                direction: d,
                time,
            };
            let mut brute: Option<(u32, f32)> = None;
            for i in 0..buffers.header.primitive_count {
                let t_max = brute.map_or(T_FAR, |b| b.1);
                if let Some(h) = intersect_primitive(&buffers, i, &ray, t_max) {
                    brute = Some((i, h.t));
                }
            }
            let walked = closest_hit(&buffers, &ray, T_FAR).map(|h| (h.primitive, h.t));
            assert_eq!(walked, brute, "scale {scale:e} far {far}: ray {ray:?}");
            if let Some((i, _)) = walked {
                hits += 1;
                let still = Ray { time: 0.0, ..ray };
                let prim = &buffers.primitives[i as usize];
                let moves = prim.transform != NONE;
                moved_hits +=
                    u32::from(moves && intersect_primitive(&buffers, i, &still, T_FAR).is_none());
            }
        }
        eprintln!("scale {scale:e}, far {far}: {hits} hits, {moved_hits} only when moved");
        assert!(hits > 1500, "scale {scale:e}: {hits} hits");
        assert!(
            moved_hits > 30,
            "scale {scale:e}: {moved_hits} hits only when moved"
        );
    }
}

/// The mean and standard error of the mean of every pixel sample's red radiance.
fn red_mean(buffers: &SceneBuffers) -> (f64, f64) {
    let h = &buffers.header;
    let (mut n, mut sum, mut sum2) = (0.0, 0.0, 0.0);
    for py in 0..h.height {
        for px in 0..h.width {
            for i in 0..h.samples {
                let r = f64::from(trace_sample(buffers, px, py, i).radiance.x);
                n += 1.0;
                sum += r;
                sum2 += r * r;
            }
        }
    }
    let mean = sum / n;
    (mean, ((sum2 / n - mean * mean) / n).max(0.0).sqrt())
}

#[test]
fn moving_emitters_are_sampled_where_their_intersection_sees_them() {
    // The moving scene lit by its moving emitters (a sphere, a rectangle, a mesh) rendered
    // with next-event estimation and MIS, and with BSDF sampling alone (the light table
    // emptied: a path then finds the emitters by itself, at its time, in full): both are
    // unbiased, so their means agree within noise. A light sampled at its still position, or
    // a shadow ray meeting the light's own moving surface, would darken the first by several
    // standard errors. At scales 1 and 1e4 far from the origin.
    for (scale, far) in [(1.0f32, false), (1e4, true)] {
        let at = if far {
            Vec3::new(0.6, -0.3, 0.75) * (1e4 * scale)
        } else {
            Vec3::ZERO
        };
        let camera = moving::camera(at, 8.0 * scale, 16, 64, [0.0, 1.0]);
        let mut scene = moving::scene(camera, scale, at);
        scene.lights.ambient = Vec3::ZERO;
        let nee = flatten(&scene).unwrap();
        assert!(
            nee.header.light_count >= 4,
            "sphere, rectangle faces and mesh"
        );
        let mut bsdf = nee.clone();
        bsdf.header.light_count = 0;
        for p in &mut bsdf.primitives {
            p.light = NONE;
        }
        let (a, sa) = red_mean(&nee);
        let (b, sb) = red_mean(&bsdf);
        let se = (sa * sa + sb * sb).sqrt();
        assert!(a > 0.01, "scale {scale}: lit ({a})");
        assert!(
            (a - b).abs() < 4.0 * se,
            "scale {scale}: NEE {a:.5} ± {sa:.5}, BSDF alone {b:.5} ± {sb:.5}"
        );
        // NEE is the better estimator here: its error is smaller.
        assert!(sa < sb, "NEE ± {sa}, BSDF ± {sb}");
    }
}

#[test]
fn the_scene_format_reads_shutter_and_velocity() {
    let text =
        "camera : { look_from = { x = 0; y = 0; z = 5; }; look_at = { x = 0; y = 0; z = 0; };
        up = { x = 0; y = 1; z = 0; }; shutter = [0.25, 0.75]; };
      primitives : {
        spheres = ( { x = 0.5; y = 0.5; z = 1; r = 0.5; velocity = { y = 0.5; };
          material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } );
        triangles = ( { pa = { x = 0; y = 0; z = 0; }; pb = { x = 1; y = 0; z = 0; };
          pc = { x = 0; y = 1; z = 0; }; velocity = { x = -1; y = 0; z = 2; };
          material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } );
      };
      lights : { ambient = 0.5; };";
    let loaded = raytracer::scene::load_str("motion.cfg", text, &raytracer::config::FsResolver)
        .unwrap_or_else(|e| panic!("{e}"));
    let s = &loaded.scene;
    assert_eq!(s.camera.shutter, [0.25, 0.75]);
    assert_eq!(s.objects[0].velocity(), Vec3::new(0.0, 0.5, 0.0));
    assert_eq!(s.objects[1].velocity(), Vec3::new(-1.0, 0.0, 2.0));
    // Without the keys: the books' shutter, still objects.
    let plain = text
        .replace("shutter = [0.25, 0.75];", "")
        .replace("velocity = { y = 0.5; };", "");
    let s = raytracer::scene::load_str("plain.cfg", &plain, &raytracer::config::FsResolver)
        .unwrap()
        .scene;
    assert_eq!(s.camera.shutter, raytracer::scene::DEFAULT_SHUTTER);
    assert_eq!(s.objects[0].velocity(), Vec3::ZERO);
    // Each moving shape gains a transform that carries its motion (the identity for the
    // triangle, world-space as before).
    let b = flatten(&loaded.scene).unwrap();
    let moving: Vec<_> = b.transforms.iter().filter(|t| t.moving == 1).collect();
    assert_eq!(moving.len(), 2);
    assert!(moving.iter().any(|t| t.velocity == [-1.0, 0.0, 2.0]
        && t.world_from_object
            == [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0]
            ]));
    assert_eq!(
        (b.camera.shutter_open, b.camera.shutter_close),
        (0.25, 0.75)
    );
    // A zero velocity is a still object: the same buffers and samples as without the key.
    let zero = plain.replace(
        "z = 1; r = 0.5;",
        "z = 1; r = 0.5; velocity = { x = 0; y = 0; z = 0; };",
    );
    assert_ne!(zero, plain);
    let [p, z] = [plain, zero].map(|t| {
        let mut b = flatten(
            &raytracer::scene::load_str("z.cfg", &t, &raytracer::config::FsResolver)
                .unwrap()
                .scene,
        )
        .unwrap();
        b.header.width = 8;
        b.header.height = 8;
        b.header.samples = 2;
        b
    });
    assert_eq!(p.transforms, z.transforms);
    assert_eq!(p.primitives, z.primitives);
    let seen = samples(&p);
    assert!(seen.iter().any(|s| s != &seen[0]), "the sphere is in view");
    assert_eq!(seen, samples(&z));
}
