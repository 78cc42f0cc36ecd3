//! Render speed: BVH build time, samples per second and rays per second of the CPU renderer on
//! the seed's example scene and on a generated scene of over 100,000 primitives.
//!
//! Run with `cargo bench --bench render`. Every figure is also printed as a ratio against a
//! baseline measured in the same invocation, so that the load and the speed of the machine
//! cancel out: render rates against a fixed tiny reference scene (one sphere on a plane under
//! a light) on the same backend and threads, all-core rates against one thread, and each BVH
//! build against sorting as many random `u64` keys (`sort_unstable`), the core of a PLOC build. Each render is sized to last about a second, and
//! each build is the best of a few, so the whole run takes a minute or two.
//!
//! Backends are columns: `cpu_backend` is one function; a GPU column is a second function of
//! the same shape added to `backends()`.

use glam::{Affine3A, Vec3};
use raytracer::cpu::render::{render_counted, RenderOptions};
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::scene::{
    self, Axis, Camera, Lights, Material, MaterialId, Object, Scene, Shape, Texture,
};
use std::path::Path;
use std::time::{Duration, Instant};

/// Image size of every timed render (the scenes' own sizes would take minutes).
const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;
/// Wall-clock time each render measurement aims at.
const TARGET: Duration = Duration::from_millis(1500);
/// Builds per scene; the best is kept, to keep other load out of the figure.
const BUILDS: usize = 3;

/// What one render measured.
#[derive(Debug, Clone, Copy)]
struct Rate {
    samples_per_s: f64,
    rays_per_s: f64,
}

/// A renderer under test: name, and a function that renders `spp` samples per pixel and says
/// how long it took and how many rays it traced, or None when the backend is not available.
struct Backend {
    name: String,
    run: Box<RunFn>,
}

/// `run(buffers, spp) -> Some((elapsed, rays))`, None when the backend is unavailable.
type RunFn = dyn Fn(&SceneBuffers, u32) -> Option<(Duration, u64)>;

/// The CPU renderer on `threads` threads (None: every core).
fn cpu_backend(threads: Option<usize>) -> Backend {
    let name = match threads {
        Some(n) => format!("cpu×{n}"),
        None => format!("cpu×{}", rayon::current_num_threads()),
    };
    Backend {
        name,
        run: Box::new(move |b, spp| {
            let opts = RenderOptions {
                threads,
                ..Default::default()
            };
            let r = render_counted(b, 0..spp, &opts);
            Some((r.elapsed, r.rays))
        }),
    }
}

/// The columns of the table: one thread first (the baseline of the all-core column).
fn backends() -> Vec<Backend> {
    vec![cpu_backend(Some(1)), cpu_backend(None)]
}

/// Renders with `backend`, first one sample per pixel to size the run, then enough samples to
/// last about `TARGET`.
fn measure(backend: &Backend, b: &SceneBuffers) -> Option<Rate> {
    let pixels = (b.header.width * b.header.height) as f64;
    let (probe, _) = (backend.run)(b, 1)?;
    let spp = (TARGET.as_secs_f64() / probe.as_secs_f64().max(1e-6)).clamp(1.0, 4096.0) as u32;
    let (elapsed, rays) = (backend.run)(b, spp)?;
    let secs = elapsed.as_secs_f64();
    Some(Rate {
        samples_per_s: pixels * spp as f64 / secs,
        rays_per_s: rays as f64 / secs,
    })
}

/// `scene`, flattened `BUILDS` times; the buffers and the best BVH build time.
fn build(scene: &Scene) -> (SceneBuffers, Duration) {
    let mut best = Duration::MAX;
    let mut buffers = None;
    for _ in 0..BUILDS {
        let b = flatten(scene).expect("the benchmark scenes flatten");
        best = best.min(b.bvh_build_time);
        buffers = Some(b);
    }
    (buffers.expect("BUILDS > 0"), best)
}

fn camera(look_from: Vec3, look_at: Vec3, vfov: f32) -> Camera {
    Camera {
        width: WIDTH,
        height: HEIGHT,
        samples: 1,
        look_from,
        look_at,
        up: Vec3::Y,
        vfov_degrees: vfov,
        aspect_ratio: WIDTH as f32 / HEIGHT as f32,
        aperture: 0.0,
        focus_distance: (look_from - look_at).length(),
        max_depth: 50,
        seed: 0,
    }
}

fn object(shape: Shape, material: u32) -> Object {
    Object {
        shape,
        material: MaterialId(material),
        world_from_object: Affine3A::IDENTITY,
        flip_face: false,
    }
}

/// The materials of the generated scenes: grey diffuse, a light, a coloured diffuse, metal.
fn materials() -> Vec<Material> {
    vec![
        Material::Lambertian {
            albedo: Texture::Solid(Vec3::splat(0.7)),
        },
        Material::DiffuseLight {
            emit: Texture::Solid(Vec3::splat(8.0)),
        },
        Material::Lambertian {
            albedo: Texture::Solid(Vec3::new(0.8, 0.3, 0.2)),
        },
        Material::Metal {
            albedo: Texture::Solid(Vec3::splat(0.9)),
            fuzz: 0.1,
        },
    ]
}

/// A ceiling rectangle light facing down over the square [-s, s]² at height `y`.
fn ceiling_light(s: f32, y: f32) -> Object {
    let mut light = object(
        Shape::Rect {
            normal: Axis::Y,
            u0: -s,
            u1: s,
            v0: -s,
            v1: s,
            k: y,
        },
        1,
    );
    light.flip_face = true;
    light
}

/// The fixed tiny reference: one sphere on a plane under a rectangle light.
fn reference_scene() -> Scene {
    Scene {
        camera: camera(Vec3::new(0.0, 2.0, 6.0), Vec3::new(0.0, 1.0, 0.0), 40.0),
        objects: vec![
            object(
                Shape::Plane {
                    axis: Axis::Y,
                    position: 0.0,
                },
                0,
            ),
            object(
                Shape::Sphere {
                    center: Vec3::Y,
                    radius: 1.0,
                },
                2,
            ),
            ceiling_light(1.0, 4.0),
        ],
        materials: materials(),
        lights: Lights::default(),
    }
}

/// A grid of `n × n` cells, each with a small sphere and a small triangle beside it: 2·n²
/// bounded primitives, on a floor plane under a large light.
fn grid_scene(n: u32) -> Scene {
    let mut objects = vec![
        object(
            Shape::Plane {
                axis: Axis::Y,
                position: 0.0,
            },
            0,
        ),
        ceiling_light(n as f32 * 0.3, 40.0),
    ];
    let half = n as f32 / 2.0;
    for i in 0..n {
        for j in 0..n {
            let (x, z) = (i as f32 - half, j as f32 - half);
            let material = if (i + j) % 5 == 0 { 3 } else { 2 };
            objects.push(object(
                Shape::Sphere {
                    center: Vec3::new(x, 0.3, z),
                    radius: 0.3,
                },
                material,
            ));
            objects.push(object(
                Shape::Triangle {
                    a: Vec3::new(x + 0.4, 0.0, z),
                    b: Vec3::new(x + 0.9, 0.0, z + 0.2),
                    c: Vec3::new(x + 0.6, 0.7, z + 0.4),
                },
                0,
            ));
        }
    }
    Scene {
        camera: camera(Vec3::new(0.0, 25.0, half * 1.2), Vec3::ZERO, 60.0),
        objects,
        materials: materials(),
        lights: Lights::default(),
    }
}

/// The seed's example scene, resized to the benchmark's image size.
fn example_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/example.cfg");
    let mut s = scene::load_file(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .scene;
    s.camera.width = WIDTH;
    s.camera.height = HEIGHT;
    s
}

/// The best of `BUILDS` times to sort `n` pseudo-random `u64` keys: the build's baseline.
fn sort_time(n: usize) -> Duration {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let keys: Vec<u64> = (0..n)
        .map(|_| {
            // xorshift64: any cheap, well-spread sequence does.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        })
        .collect();
    (0..BUILDS)
        .map(|_| {
            let mut k = keys.clone();
            let start = Instant::now();
            k.sort_unstable();
            std::hint::black_box(&k);
            start.elapsed()
        })
        .min()
        .expect("BUILDS > 0")
}

fn main() {
    let scenes = [
        ("reference (3 primitives)".to_string(), reference_scene()),
        ("example.cfg".to_string(), example_scene()),
        (
            "grid (2×224² + 2 = 100,354 primitives)".to_string(),
            grid_scene(224),
        ),
    ];
    let backends = backends();
    println!(
        "render benchmark: {WIDTH}x{HEIGHT} images, {} rayon threads, {} build",
        rayon::current_num_threads(),
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    println!();

    // Builds first: absolute, and against the example scene's build.
    let built: Vec<(String, SceneBuffers, Duration)> = scenes
        .iter()
        .map(|(name, s)| {
            let (b, t) = build(s);
            (name.clone(), b, t)
        })
        .collect();
    println!(
        "{:<42} {:>10} {:>12} {:>14}",
        "BVH build", "bounded", "best of 3", "× key sort"
    );
    for (name, b, t) in &built {
        let sort = sort_time(b.header.bounded_count as usize)
            .as_secs_f64()
            .max(1e-9);
        println!(
            "{:<42} {:>10} {:>9.3} ms {:>14.1}",
            name,
            b.header.bounded_count,
            t.as_secs_f64() * 1e3,
            t.as_secs_f64() / sort
        );
    }
    println!();

    // Renders: one row per scene and backend.
    println!(
        "{:<42} {:>8} {:>14} {:>14} {:>12} {:>12}",
        "render", "backend", "samples/s", "rays/s", "× reference", "× 1 thread"
    );
    let mut rates: Vec<Vec<Option<Rate>>> = Vec::new();
    for (_, b, _) in &built {
        rates.push(backends.iter().map(|be| measure(be, b)).collect());
    }
    for (si, (name, _, _)) in built.iter().enumerate() {
        for (bi, be) in backends.iter().enumerate() {
            let Some(r) = rates[si][bi] else {
                println!("{name:<42} {:>8} {:>14}", be.name, "unavailable");
                continue;
            };
            let vs_ref = rates[0][bi].map(|x| r.samples_per_s / x.samples_per_s);
            let vs_one = rates[si][0].map(|x| r.samples_per_s / x.samples_per_s);
            println!(
                "{:<42} {:>8} {:>14.0} {:>14.0} {:>12} {:>12}",
                name,
                be.name,
                r.samples_per_s,
                r.rays_per_s,
                vs_ref.map_or("-".into(), |v| format!("{v:.3}")),
                vs_one.map_or("-".into(), |v| format!("{v:.2}")),
            );
        }
    }
}
