//! Render speed: flatten (BVH build) time, samples per second and rays per second of each
//! renderer on the format's example scene, the Cornell box of `scenes/cornell.cfg`, the second book's final scene and a
//! generated scene of over 100,000 primitives, all through the render facade
//! (`raytracer::render`); the GPU's rate against the CPU renderer on every core, and samples per
//! second of the process's processor time (`getrusage`: on a software adapter the GPU is these
//! same cores, so that is its efficiency against the CPU renderer's).
//!
//! Run with `cargo bench --bench render`, or `cargo bench --bench render -- cornell example`
//! for the scenes whose names contain one of the words (the reference scene always runs). Every figure is also printed as a ratio against a
//! baseline measured in the same invocation, so that the load and the speed of the machine
//! cancel out: render rates against a fixed tiny reference scene (one sphere on a plane under
//! a light) on the same backend and threads, all-core rates against one thread, and each
//! flatten against sorting as many random `u64` keys (`sort_unstable`). Two build-only scenes
//! have boxes that tie everywhere (100,000 coincident spheres, and 100,000 spheres evenly spaced
//! on a line), where a build that merges pairs of equal cost goes quadratic. Each render is
//! sized to last about a second, and each build is the best of a few, so the whole run takes a
//! minute or two.
//!
//! Backends are columns: `cpu_backend` and `gpu::backend` make renderers of the same shape,
//! once per scene, and only the render calls are timed (`Rendered::elapsed`). The GPU kernel
//! counts its rays as the CPU renderer does (the twins cast the same rays for the same
//! samples; `tests/gpu.rs` checks the counts agree). With the `gpu` feature, a second table
//! gives the GPU's setup costs: the upload of the scene's buffers, the pipeline creation (the
//! backend's shader compilation), and the first-frame latency (pipeline, upload and one sample
//! per pixel read back), each also against the reference scene's.

use glam::Vec3;
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::render::{CpuRenderer, Progress, Renderer, Request};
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
    /// Samples per second of the process's processor time (user and system, every thread).
    samples_per_cpu_s: f64,
}

/// The processor time the process has used so far, every thread's (`getrusage`).
fn cpu_time() -> Duration {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage writes the whole struct it is given; RUSAGE_SELF is always valid.
    let usage = unsafe {
        libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr());
        usage.assume_init()
    };
    let time = |t: libc::timeval| {
        Duration::from_secs(t.tv_sec as u64) + Duration::from_micros(t.tv_usec as u64)
    };
    time(usage.ru_utime) + time(usage.ru_stime)
}

/// A renderer under test: a name, and a function that makes its renderer for a scene (outside
/// the timed part), or None when the backend is not available.
struct Backend {
    name: String,
    open: Box<OpenFn>,
}

type OpenFn = dyn Fn(&SceneBuffers) -> Option<Renderer>;

/// The CPU renderer on `threads` threads (None: every core).
fn cpu_backend(threads: Option<usize>) -> Backend {
    let name = match threads {
        Some(n) => format!("cpu×{n}"),
        None => format!("cpu×{}", rayon::current_num_threads()),
    };
    Backend {
        name,
        open: Box::new(move |b| {
            let renderer = CpuRenderer::new(b.clone(), threads).expect("the threads start");
            Some(Renderer::Cpu(renderer))
        }),
    }
}

/// Renders samples `0..spp` of the whole image: the render's own time (the facade's
/// `elapsed`, which excludes the setup), the rays it cast, and the processor time it took.
fn run(renderer: &mut Renderer, b: &SceneBuffers, spp: u32) -> (Duration, u64, Duration) {
    let request = Request {
        samples: 0..spp,
        ..Request::full(&b.header)
    };
    let cpu = cpu_time();
    let rendered = renderer
        .render(&request, &Progress::new())
        .expect("the benchmark scenes render");
    let cpu = cpu_time() - cpu;
    std::hint::black_box(&rendered.film);
    (rendered.elapsed, rendered.rays, cpu)
}

/// Renders with `backend`, first one sample per pixel to size the run, then enough samples to
/// last about `TARGET`, on one renderer made beforehand.
fn measure(backend: &Backend, b: &SceneBuffers) -> Option<Rate> {
    let mut renderer = (backend.open)(b)?;
    let pixels = (b.header.width * b.header.height) as f64;
    let (probe, _, _) = run(&mut renderer, b, 1);
    let spp = (TARGET.as_secs_f64() / probe.as_secs_f64().max(1e-6)).clamp(1.0, 4096.0) as u32;
    let (elapsed, rays, cpu) = run(&mut renderer, b, spp);
    let secs = elapsed.as_secs_f64();
    Some(Rate {
        samples_per_s: pixels * spp as f64 / secs,
        rays_per_s: rays as f64 / secs,
        samples_per_cpu_s: pixels * spp as f64 / cpu.as_secs_f64().max(1e-9),
    })
}

/// `scene`, flattened `BUILDS` times; the buffers and the best time of `flatten` (the BVH
/// build is most of it for a large scene).
fn build(scene: &Scene) -> (SceneBuffers, Duration) {
    let mut best = Duration::MAX;
    let mut buffers = None;
    for _ in 0..BUILDS {
        let start = Instant::now();
        let b = flatten(scene).expect("the benchmark scenes flatten");
        best = best.min(start.elapsed());
        buffers = Some(b);
    }
    (buffers.expect("BUILDS > 0"), best)
}

/// Each named scene with its buffers and its best flatten time (`build`).
fn build_all(scenes: &[(String, Scene)]) -> Vec<(String, SceneBuffers, Duration)> {
    scenes
        .iter()
        .map(|(name, s)| {
            let (b, t) = build(s);
            (name.clone(), b, t)
        })
        .collect()
}

#[cfg(feature = "gpu")]
mod gpu {
    //! The GPU column and the GPU's setup costs (the `gpu` feature).
    use super::{Backend, SceneBuffers};
    use raytracer::gpu::{adapter, device, pipeline, Budget, Gpu, GpuError};
    use raytracer::render::{GpuRenderer, Progress, Renderer, Request};
    use std::rc::Rc;
    use std::time::{Duration, Instant};

    /// A device and the render pipeline, on the adapter `auto` would choose.
    pub struct Context {
        pub gpu: Gpu,
        /// The pipelines of the scenes' variants, made on first use.
        pipeline: pipeline::Kernels,
    }

    /// Opens the GPU the benchmark runs on, or None (with a note on stderr) when there is none.
    pub fn context() -> Option<Rc<Context>> {
        let opened = pollster::block_on(async {
            let instance = adapter::instance();
            let chosen = adapter::choose(&instance, None).await?;
            // Large enough for the grid scene's buffers.
            let gpu = device::open(&chosen).await?;
            let pipeline = pipeline::Kernels::new();
            Ok::<_, GpuError>(Context { gpu, pipeline })
        });
        match opened {
            Ok(cx) => Some(Rc::new(cx)),
            Err(err) => {
                eprintln!("note: no GPU column: {err}");
                None
            }
        }
    }

    fn renderer(cx: &Context, pipeline: &pipeline::Kernels, b: &SceneBuffers) -> GpuRenderer {
        let budget = Budget::for_adapter(&cx.gpu.info);
        pollster::block_on(GpuRenderer::new(&cx.gpu, pipeline, b, budget))
            .expect("the benchmark scenes fit the GPU")
    }

    /// The GPU renderer on `cx`'s adapter; unavailable without one.
    pub fn backend(cx: Option<Rc<Context>>) -> Backend {
        let name = match &cx {
            Some(cx) if adapter::is_software(&cx.gpu.info) => "gpu(sw)".to_string(),
            _ => "gpu".to_string(),
        };
        Backend {
            name,
            open: Box::new(move |b| {
                let cx = cx.as_ref()?;
                Some(Renderer::Gpu(Box::new(renderer(cx, &cx.pipeline, b))))
            }),
        }
    }

    /// The GPU's setup costs for one scene.
    pub struct Setup {
        pub upload: Duration,
        pub pipeline: Duration,
        pub first_frame: Duration,
    }

    /// Upload, pipeline creation and first-frame latency (a fresh pipeline of the scene's
    /// variant, one sample per pixel, read back) of `b` on `cx`'s device.
    pub fn setup(cx: &Context, b: &SceneBuffers) -> Setup {
        let variant = raytracer::layout::variant::Variant::of(b);
        // The upload alone: the cached pipeline made first.
        pollster::block_on(cx.pipeline.get(&cx.gpu.device, &variant)).expect("the shader compiles");
        let start = Instant::now();
        let uploaded = renderer(cx, &cx.pipeline, b);
        // Uploads are queued: wait for them to land, so that the time is the transfer's.
        device::wait(&cx.gpu.device).expect("the device stays alive");
        let upload = start.elapsed();
        drop(uploaded);
        let first = Instant::now();
        let fresh = pipeline::Kernels::new();
        pollster::block_on(fresh.get(&cx.gpu.device, &variant)).expect("the shader compiles");
        let pipeline = first.elapsed();
        let mut renderer = renderer(cx, &fresh, b);
        let request = Request {
            samples: 0..1,
            ..Request::full(&b.header)
        };
        let rendered = pollster::block_on(renderer.render(&request, &Progress::new()))
            .expect("the GPU renders the benchmark scenes");
        std::hint::black_box(&rendered.film);
        Setup {
            upload,
            pipeline,
            first_frame: first.elapsed(),
        }
    }
}

/// The columns of the table: one thread first (the baseline of the others), all cores, then
/// the GPU.
fn backends(#[cfg(feature = "gpu")] gpu: Option<std::rc::Rc<gpu::Context>>) -> Vec<Backend> {
    let cpu = [cpu_backend(Some(1)), cpu_backend(None)];
    #[cfg(feature = "gpu")]
    let all = cpu.into_iter().chain([gpu::backend(gpu)]).collect();
    #[cfg(not(feature = "gpu"))]
    let all = cpu.into_iter().collect();
    all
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
        shutter: [0.0, 1.0],
        path: raytracer::scene::CameraPath::STILL,
    }
}

fn object(shape: Shape, material: u32) -> Object {
    Object::new(shape, MaterialId(material), &[])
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
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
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
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

/// `n` spheres of radius 0.5 centred at `centre(i)`, under a light: the scenes only built,
/// never rendered, whose boxes tie (coincident, or evenly spaced on a line).
fn spheres_scene(n: u32, centre: impl Fn(u32) -> Vec3) -> Scene {
    let mut objects = vec![ceiling_light(10.0, 40.0)];
    objects.extend((0..n).map(|i| {
        object(
            Shape::Sphere {
                center: centre(i),
                radius: 0.5,
            },
            2,
        )
    }));
    Scene {
        camera: camera(Vec3::new(0.0, 5.0, 20.0), Vec3::ZERO, 60.0),
        objects,
        materials: materials(),
        lights: Lights::default(),
        meshes: Vec::new(),
        instances: Vec::new(),
        images: Vec::new(),
    }
}

/// A scene of `scenes/`, resized to `width × height` (its own depth and camera kept).
fn file_scene(name: &str, width: u32, height: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    let mut s = scene::load_file(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .scene;
    s.camera.width = width;
    s.camera.height = height;
    s
}

/// The scenes to render: the reference, then those whose names contain a word given on the
/// command line (every one when none is given).
fn chosen_scenes() -> Vec<(String, Scene)> {
    let words: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let scenes = [
        ("example.cfg", file_scene("example.cfg", WIDTH, HEIGHT)),
        // Square, so 120 × 120: as many pixels as the others.
        ("cornell.cfg", file_scene("cornell.cfg", 120, 120)),
        // The second book's final scene: 1,407 primitives, motion, media, an image and noise.
        (
            "next_week_final.cfg",
            file_scene("next_week_final.cfg", 120, 120),
        ),
        ("grid (2×224² + 2 = 100,354 primitives)", grid_scene(224)),
    ];
    let reference = ("reference (3 primitives)".to_string(), reference_scene());
    std::iter::once(reference)
        .chain(
            scenes
                .into_iter()
                .filter(|(name, _)| words.is_empty() || words.iter().any(|w| name.contains(w)))
                .map(|(name, s)| (name.to_string(), s)),
        )
        .collect()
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
    let scenes = chosen_scenes();
    #[cfg(feature = "gpu")]
    let gpu = gpu::context();
    let backends = backends(
        #[cfg(feature = "gpu")]
        gpu.clone(),
    );
    println!(
        "render benchmark: {WIDTH}x{HEIGHT} images, {} rayon threads, {} build",
        rayon::current_num_threads(),
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    #[cfg(feature = "gpu")]
    match &gpu {
        Some(cx) => println!(
            "GPU adapter: {}",
            raytracer::gpu::adapter::describe(&cx.gpu.info)
        ),
        None => println!("GPU adapter: none"),
    }
    println!();

    // Builds first: absolute, and against the example scene's build.
    let built = build_all(&scenes);
    println!(
        "{:<42} {:>10} {:>12} {:>14}",
        "flatten (BVH build)", "bounded", "best of 3", "× key sort"
    );
    // Scenes whose boxes tie everywhere: built only (a ray through 100,000 coincident spheres
    // tests every one of them); skipped when scenes are chosen by name.
    let all = std::env::args().skip(1).all(|a| a.starts_with("--"));
    let tied = build_all(
        &[
            (
                "coincident (100,000 identical spheres)".to_string(),
                spheres_scene(100_000, |_| Vec3::new(1.0, 2.0, 3.0)),
            ),
            (
                "line (100,000 spheres 1 apart)".to_string(),
                spheres_scene(100_000, |i| Vec3::new(i as f32, 0.0, 0.0)),
            ),
        ][..if all { 2 } else { 0 }],
    );
    for (name, b, t) in built.iter().chain(&tied) {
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

    // Renders: one row per scene and backend; `× all cores` is against the CPU renderer on
    // every core (the second column), `/cpu-s` samples per second of processor time.
    println!(
        "{:<42} {:>8} {:>12} {:>12} {:>12} {:>11} {:>10} {:>11}",
        "render",
        "backend",
        "samples/s",
        "rays/s",
        "samples/cpu-s",
        "× reference",
        "× 1 thread",
        "× all cores"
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
            let vs_all = rates[si][1].map(|x| r.samples_per_s / x.samples_per_s);
            let ratio =
                |v: Option<f64>, digits: usize| v.map_or("-".into(), |v| format!("{v:.digits$}"));
            println!(
                "{:<42} {:>8} {:>12.0} {:>12.0} {:>12.0} {:>11} {:>10} {:>11}",
                name,
                be.name,
                r.samples_per_s,
                r.rays_per_s,
                r.samples_per_cpu_s,
                ratio(vs_ref, 3),
                ratio(vs_one, 2),
                ratio(vs_all, 2),
            );
        }
    }

    // GPU setup costs, against the reference scene's.
    #[cfg(feature = "gpu")]
    if let Some(cx) = &gpu {
        println!();
        println!(
            "{:<42} {:>12} {:>12} {:>12} {:>14}",
            "GPU setup", "upload", "pipeline", "first frame", "× reference"
        );
        let setups: Vec<gpu::Setup> = built.iter().map(|(_, b, _)| gpu::setup(cx, b)).collect();
        let ms = |d: Duration| format!("{:.1} ms", d.as_secs_f64() * 1e3);
        for ((name, _, _), s) in built.iter().zip(&setups) {
            println!(
                "{:<42} {:>12} {:>12} {:>12} {:>14.2}",
                name,
                ms(s.upload),
                ms(s.pipeline),
                ms(s.first_frame),
                s.first_frame.as_secs_f64() / setups[0].first_frame.as_secs_f64()
            );
        }
    }
}
