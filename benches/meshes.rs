//! Meshes at scale: the BVH build over a million triangles, the bytes a triangle takes on the
//! CPU and the GPU, render rates on a million-triangle mesh and on 10,000 instances of a
//! 10,000-triangle mesh, and the time from the scene file to the first sample (load, build,
//! upload, one sample per pixel).
//!
//! Run with `cargo bench --bench meshes`. The models are generated (`tools/models`) into a
//! temporary folder and written as scene files, so that loading is measured as a user meets it.
//! Every figure is also a ratio against a baseline of the same run: the build against sorting
//! as many random `u64` keys (`sort_unstable`, the baseline `benches/render.rs` uses), render
//! rates and times to the first sample against a fixed tiny reference scene (a sphere on a
//! plane under a light, as in `benches/render.rs`) on the same backend.

#[path = "../tools/models/generate.rs"]
mod generate;

use raytracer::layout::{flatten, mesh::pack_meshes, SceneBuffers};
use raytracer::render::{CpuRenderer, Progress, Renderer, Request};
use raytracer::scene::{self, Scene};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Image size of every timed render.
const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;
/// Wall-clock time each render measurement aims at.
const TARGET: Duration = Duration::from_millis(1500);
/// Builds per measurement; the best is kept, to keep other load out of the figure.
const BUILDS: usize = 3;
/// Squares per side of the million-triangle terrain: 2 · 708² = 1,002,528 triangles.
const MILLION_SIDE: u32 = 708;
/// Squares per side of the instanced mesh: 2 · 71² = 10,082 triangles.
const INSTANCE_SIDE: u32 = 71;
/// Instances per side of the instanced grid: 100² = 10,000.
const INSTANCE_GRID: u32 = 100;

/// The camera of every scene: a view from above and in front, at the benchmark's size.
fn camera(from: [f32; 3], at: [f32; 3]) -> String {
    format!(
        "camera : {{ resolution = {{ width = {WIDTH}; height = {HEIGHT}; }}; samples = 1; \
           maxDepth = 8; fieldOfView = 40.0; look_from = {{ x = {:?}; y = {:?}; z = {:?}; }}; \
           look_at = {{ x = {:?}; y = {:?}; z = {:?}; }}; up = {{ x = 0; y = 1; z = 0; }}; }};\n",
        from[0], from[1], from[2], at[0], at[1], at[2]
    )
}

const GREY: &str = "material = { name = \"Lambertian\"; color = { r = 0.6; g = 0.6; b = 0.6; }; };";
const SKY: &str = "lights : { ambient = 0.3; directional = ( { x = -1.0; y = 2.0; z = -1.0; intensity = 2.0; } ); };\n";

/// Writes the benchmark's models and scene files into `dir`: (name, scene file, stored and
/// placed mesh triangles).
fn write_scenes(dir: &Path) -> Vec<(String, PathBuf, u64, u64)> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        path
    };
    let million = generate::terrain(MILLION_SIDE);
    let m = million.triangles.len() as u64;
    write("million.obj", generate::to_obj(&million, None).as_bytes());
    write("million.glb", &generate::to_glb(&million, None));
    drop(million);
    let tile = generate::terrain(INSTANCE_SIDE);
    let t = tile.triangles.len() as u64;
    write("tile.obj", generate::to_obj(&tile, None).as_bytes());

    let reference = format!(
        "{}primitives : {{ planes = ( {{ axis = \"Y\"; position = 0.0; {GREY} }} ); \
           spheres = ( {{ x = 0; y = 1; z = 0; r = 1; {GREY} }} ); \
           XZrectangles = ( {{ x0 = -1; x1 = 1; z0 = -1; z1 = 1; k = 4; \
             material = {{ name = \"diffuseLight\"; color = {{ r = 4.0; g = 4.0; b = 4.0; }}; }}; \
             transform = {{ FlipFace = {{}}; }}; }} ); }};\nlights : {{ ambient = 0.0; }};\n",
        camera([0.0, 2.0, 6.0], [0.0, 1.0, 0.0])
    );
    let terrain = |file: &str| {
        format!(
            "{}primitives : {{ meshes = ( {{ file = \"{file}\"; {GREY} }} ); }};\n{SKY}",
            camera([0.0, 1.2, -2.2], [0.0, 0.0, 0.0])
        )
    };
    let copies: Vec<String> = (0..INSTANCE_GRID * INSTANCE_GRID)
        .map(|i| {
            let (x, z) = ((i % INSTANCE_GRID) as f32, (i / INSTANCE_GRID) as f32);
            format!(
                "( {{ scale = 0.45; }}, {{ rotate = {{ degree = {:?}; }}; }}, {{ translate = {{ x = {:?}; z = {:?}; }}; }} )",
                (i * 37 % 360) as f32,
                x - INSTANCE_GRID as f32 / 2.0,
                z - INSTANCE_GRID as f32 / 2.0
            )
        })
        .collect();
    let instances = format!(
        "{}primitives : {{ meshes = ( {{ file = \"tile.obj\"; {GREY} instances = ( {} ); }} ); }};\n{SKY}",
        camera([0.0, 12.0, -60.0], [0.0, 0.0, -20.0]),
        copies.join(",\n")
    );
    vec![
        (
            "reference (3 primitives)".into(),
            write("reference.cfg", reference.as_bytes()),
            0,
            0,
        ),
        (
            format!("{m} triangles from OBJ"),
            write("million_obj.cfg", terrain("million.obj").as_bytes()),
            m,
            m,
        ),
        (
            format!("{m} triangles from GLB"),
            write("million_glb.cfg", terrain("million.glb").as_bytes()),
            m,
            m,
        ),
        (
            format!(
                "{} instances of {t} triangles",
                INSTANCE_GRID * INSTANCE_GRID
            ),
            write("instances.cfg", instances.as_bytes()),
            t,
            t * u64::from(INSTANCE_GRID * INSTANCE_GRID),
        ),
    ]
}

/// A scene loaded from its file, and the time the load took.
fn load(path: &Path) -> (Scene, Duration) {
    let start = Instant::now();
    let loaded = scene::load_file(path).unwrap_or_else(|e| panic!("{e}"));
    (loaded.scene, start.elapsed())
}

/// The best of `BUILDS` times of `f`, and its last result.
fn best_of<T>(f: impl FnMut() -> T) -> (T, Duration) {
    let (out, wall, _) = best_of_timed(f);
    (out, wall)
}

/// The best of `BUILDS` wall-clock times of `f` and the best of its processor times (every
/// thread of the process, from `/proc/self/stat`; zero where that cannot be read), and its
/// last result. On a machine shared with other work the processor time is the steadier figure.
fn best_of_timed<T>(mut f: impl FnMut() -> T) -> (T, Duration, Duration) {
    let (mut wall, mut cpu) = (Duration::MAX, Duration::MAX);
    let mut out = None;
    for _ in 0..BUILDS {
        let (start, cpu_start) = (Instant::now(), process_cpu_time());
        out = Some(f());
        wall = wall.min(start.elapsed());
        cpu = cpu.min(process_cpu_time().saturating_sub(cpu_start));
    }
    (out.expect("BUILDS > 0"), wall, cpu)
}

/// The processor time the process has used (user and system, every thread), in clock ticks
/// of 10 ms as Linux counts them; zero where `/proc/self/stat` cannot be read.
fn process_cpu_time() -> Duration {
    let ticks = std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // The fields after the command name (which is in parentheses and may hold spaces);
            // utime and stime are the 14th and 15th of the whole line.
            let rest = s.rsplit_once(')')?.1.to_owned();
            let f: Vec<u64> = rest
                .split_whitespace()
                .skip(11)
                .take(2)
                .map(|v| v.parse().ok())
                .collect::<Option<_>>()?;
            Some(f.iter().sum::<u64>())
        })
        .unwrap_or(0);
    Duration::from_millis(ticks * 10)
}

/// The best of `BUILDS` times (wall clock, processor) to sort `n` pseudo-random `u64` keys:
/// the build's baseline.
fn sort_time(n: usize) -> (Duration, Duration) {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let keys: Vec<u64> = (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        })
        .collect();
    let (_, wall) = best_of(|| {
        let mut k = keys.clone();
        k.sort_unstable();
        std::hint::black_box(k.len())
    });
    // The processor time over several sorts, the clock's ticks being coarse beside one.
    let mut copies = vec![keys; SORT_REPEATS];
    let start = process_cpu_time();
    for k in &mut copies {
        k.sort_unstable();
    }
    let cpu = process_cpu_time().saturating_sub(start) / SORT_REPEATS as u32;
    std::hint::black_box(&copies);
    (wall, cpu)
}

/// Sorts whose processor time is measured together for the baseline.
const SORT_REPEATS: usize = 20;

/// Bytes of the scene model's meshes: vertices, normals, texture coordinates, indices.
fn model_bytes(s: &Scene) -> usize {
    s.meshes
        .iter()
        .map(|m| {
            m.positions.capacity() * 12
                + m.normals.capacity() * 12
                + m.uvs.capacity() * 8
                + m.triangles.capacity() * 12
        })
        .sum::<usize>()
        + s.instances.capacity() * std::mem::size_of::<raytracer::scene::MeshInstance>()
}

/// Bytes of every buffer both renderers read (the CPU holds exactly these; the GPU uploads them).
fn buffer_bytes(b: &SceneBuffers) -> usize {
    use std::mem::size_of_val;
    size_of_val(b.primitives.as_slice())
        + size_of_val(b.transforms.as_slice())
        + size_of_val(b.materials.as_slice())
        + size_of_val(b.lights.as_slice())
        + size_of_val(b.bvh_nodes.as_slice())
        + size_of_val(b.geometry.as_slice())
}

/// Renders samples `0..spp` of the whole image; the render's own time and its rays.
fn run(renderer: &mut Renderer, b: &SceneBuffers, spp: u32) -> (Duration, u64) {
    let request = Request {
        samples: 0..spp,
        ..Request::full(&b.header)
    };
    let rendered = renderer
        .render(&request, &Progress::new())
        .expect("the scenes render");
    (rendered.elapsed, rendered.rays)
}

/// Samples per second and rays per second over about `TARGET`.
fn rate(renderer: &mut Renderer, b: &SceneBuffers) -> (f64, f64) {
    let pixels = f64::from(b.header.width * b.header.height);
    let (probe, _) = run(renderer, b, 1);
    let spp = (TARGET.as_secs_f64() / probe.as_secs_f64().max(1e-6)).clamp(1.0, 4096.0) as u32;
    let (elapsed, rays) = run(renderer, b, spp);
    let secs = elapsed.as_secs_f64();
    (pixels * f64::from(spp) / secs, rays as f64 / secs)
}

/// What one scene measured.
struct Row {
    name: String,
    stored: u64,
    placed: u64,
    load: Duration,
    build: Duration,
    /// The meshes' BVH build (`pack_meshes`): wall clock and processor time.
    mesh_build: (Duration, Duration),
    model_bytes: usize,
    buffer_bytes: usize,
    /// CPU: (renderer made, first sample per pixel, samples/s, rays/s).
    cpu: (Duration, Duration, f64, f64),
    /// GPU: (upload, first sample per pixel, samples/s, rays/s), when there is an adapter.
    gpu: Option<(Duration, Duration, f64, f64)>,
}

#[cfg(feature = "gpu")]
mod gpu {
    //! The GPU column (the `gpu` feature): one device and pipeline for every scene.
    use super::*;
    use raytracer::gpu::{adapter, device, pipeline, Budget, Gpu};
    use raytracer::render::GpuRenderer;

    pub struct Context {
        pub gpu: Gpu,
        /// The pipelines of the scenes' variants.
        pub pipeline: pipeline::Kernels,
        /// The time to create the pipeline of every feature (the backend's shader
        /// compilation), once.
        pub pipeline_time: Duration,
    }

    /// The device on the adapter `auto` would choose; None (with a note) when there is none.
    pub fn context() -> Option<Context> {
        let opened = pollster::block_on(async {
            let instance = adapter::instance();
            let chosen = adapter::choose(&instance, None).await?;
            let gpu = device::open(&chosen).await?;
            let start = Instant::now();
            let pipeline = pipeline::Kernels::new();
            pipeline
                .get(&gpu.device, &raytracer::layout::variant::Variant::ALL)
                .await?;
            Ok::<_, raytracer::gpu::GpuError>(Context {
                gpu,
                pipeline,
                pipeline_time: start.elapsed(),
            })
        });
        opened
            .map_err(|err| eprintln!("note: no GPU column: {err}"))
            .ok()
    }

    /// Upload, first sample per pixel, and the rates, on `cx`.
    pub fn measure(cx: &Context, b: &SceneBuffers) -> (Duration, Duration, f64, f64) {
        // The scene's own pipeline first, so that the upload is timed alone.
        let variant = raytracer::layout::variant::Variant::of(b);
        pollster::block_on(cx.pipeline.get(&cx.gpu.device, &variant)).expect("the shader compiles");
        let start = Instant::now();
        let budget = Budget::for_adapter(&cx.gpu.info);
        let renderer = pollster::block_on(GpuRenderer::new(&cx.gpu, &cx.pipeline, b, budget))
            .expect("the benchmark scenes fit the GPU");
        device::wait(&cx.gpu.device).expect("the device stays alive");
        let upload = start.elapsed();
        let mut renderer = Renderer::Gpu(Box::new(renderer));
        let (first, _) = run(&mut renderer, b, 1);
        let (samples, rays) = rate(&mut renderer, b);
        (upload, first, samples, rays)
    }
}

fn main() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    println!(
        "mesh benchmark: {WIDTH}x{HEIGHT} images, {} rayon threads, {} build",
        rayon::current_num_threads(),
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    let scenes = write_scenes(dir.path());
    let mut loaded = Vec::new();
    for (name, path, stored, placed) in &scenes {
        let (scene, load_time) = load(path);
        let (buffers, build) = best_of(|| flatten(&scene).expect("the scenes flatten"));
        let (_, mesh_build, mesh_build_cpu) = best_of_timed(|| pack_meshes(&scene.meshes));
        loaded.push((
            name.clone(),
            *stored,
            *placed,
            scene,
            buffers,
            load_time,
            build,
            (mesh_build, mesh_build_cpu),
        ));
    }
    #[cfg(feature = "gpu")]
    let gpu = gpu::context();
    #[cfg(feature = "gpu")]
    if let Some(cx) = &gpu {
        println!(
            "GPU adapter: {}",
            raytracer::gpu::adapter::describe(&cx.gpu.info)
        );
    }
    let mut rows = Vec::new();
    for (name, stored, placed, scene, buffers, load, build, mesh_build) in loaded {
        let start = Instant::now();
        let mut cpu = Renderer::Cpu(CpuRenderer::new(buffers.clone(), None).expect("threads"));
        let made = start.elapsed();
        let (first, _) = run(&mut cpu, &buffers, 1);
        let (samples, rays) = rate(&mut cpu, &buffers);
        #[cfg(feature = "gpu")]
        let gpu_row = gpu.as_ref().map(|cx| gpu::measure(cx, &buffers));
        #[cfg(not(feature = "gpu"))]
        let gpu_row = None;
        rows.push(Row {
            name,
            stored,
            placed,
            load,
            build,
            mesh_build,
            model_bytes: model_bytes(&scene),
            buffer_bytes: buffer_bytes(&buffers),
            cpu: (made, first, samples, rays),
            gpu: gpu_row,
        });
    }
    print_tables(&rows, {
        #[cfg(feature = "gpu")]
        {
            gpu.as_ref().map(|cx| cx.pipeline_time)
        }
        #[cfg(not(feature = "gpu"))]
        {
            None
        }
    });
}

/// Prints the build, memory, render and first-sample tables.
fn print_tables(rows: &[Row], pipeline: Option<Duration>) {
    let ms = |d: Duration| format!("{:.1} ms", d.as_secs_f64() * 1e3);
    println!();
    println!(
        "{:<34} {:>10} {:>12} {:>11} {:>12} {:>11} {:>12} {:>11}",
        "BVH build",
        "triangles",
        "meshes' BVH",
        "× key sort",
        "(processor)",
        "× key sort",
        "flatten",
        "× key sort"
    );
    for r in rows.iter().filter(|r| r.stored > 0) {
        let (sort, sort_cpu) = sort_time(r.stored as usize);
        let sort = sort.as_secs_f64().max(1e-9);
        let (wall, cpu) = r.mesh_build;
        let cpu_ratio = if sort_cpu.is_zero() {
            "-".to_owned()
        } else {
            format!("{:.1}", cpu.as_secs_f64() / sort_cpu.as_secs_f64())
        };
        println!(
            "{:<34} {:>10} {:>12} {:>11.1} {:>12} {:>11} {:>12} {:>11.1}",
            r.name,
            r.stored,
            ms(wall),
            wall.as_secs_f64() / sort,
            ms(cpu),
            cpu_ratio,
            ms(r.build),
            r.build.as_secs_f64() / sort
        );
    }
    println!();
    println!(
        "{:<34} {:>12} {:>16} {:>16} {:>16}",
        "memory", "scene model", "buffers (CPU)", "upload (GPU)", "per placed tri."
    );
    for r in rows.iter().filter(|r| r.stored > 0) {
        let per = |bytes: usize| format!("{:.1} B/tri", bytes as f64 / r.stored as f64);
        println!(
            "{:<34} {:>12} {:>16} {:>16} {:>16}",
            r.name,
            per(r.model_bytes),
            per(r.model_bytes + r.buffer_bytes),
            per(r.buffer_bytes),
            format!("{:.2} B/tri", r.buffer_bytes as f64 / r.placed as f64)
        );
    }
    println!();
    println!(
        "{:<34} {:>8} {:>14} {:>14} {:>12}",
        "render", "backend", "samples/s", "rays/s", "× reference"
    );
    for r in rows {
        let reference = &rows[0];
        println!(
            "{:<34} {:>8} {:>14.0} {:>14.0} {:>12.3}",
            r.name,
            format!("cpu×{}", rayon::current_num_threads()),
            r.cpu.2,
            r.cpu.3,
            r.cpu.2 / reference.cpu.2
        );
        if let (Some(g), Some(g0)) = (r.gpu, reference.gpu) {
            println!(
                "{:<34} {:>8} {:>14.0} {:>14.0} {:>12.3}",
                r.name,
                "gpu",
                g.2,
                g.3,
                g.2 / g0.2
            );
        }
    }
    println!();
    println!(
        "{:<34} {:>10} {:>10} {:>16} {:>12} {:>12} {:>12}",
        "first sample", "load", "build", "renderer/upload", "1 spp", "total", "× reference"
    );
    let total = |r: &Row, gpu: bool| match (gpu, r.gpu) {
        (false, _) => Some(r.load + r.build + r.cpu.0 + r.cpu.1),
        (true, Some(g)) => Some(r.load + r.build + g.0 + g.1),
        (true, None) => None,
    };
    for gpu in [false, true] {
        for r in rows {
            let (Some(t), Some(t0)) = (total(r, gpu), total(&rows[0], gpu)) else {
                continue;
            };
            let (made, first) = if gpu {
                let g = r.gpu.expect("total is Some");
                (g.0, g.1)
            } else {
                (r.cpu.0, r.cpu.1)
            };
            println!(
                "{:<34} {:>10} {:>10} {:>16} {:>12} {:>12} {:>12.1}",
                format!("{} ({})", r.name, if gpu { "gpu" } else { "cpu" }),
                ms(r.load),
                ms(r.build),
                ms(made),
                ms(first),
                ms(t),
                t.as_secs_f64() / t0.as_secs_f64()
            );
        }
    }
    if let Some(p) = pipeline {
        println!(
            "(the GPU's pipeline, made once per process before its first scene: {})",
            ms(p)
        );
    }
}
