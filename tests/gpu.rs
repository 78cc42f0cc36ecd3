//! The GPU renderer against its CPU twin, on whatever adapter wgpu finds (lavapipe in CI): the
//! same buffers and seed give near-identical images; different seeds give statistically equal
//! ones; dispatches stay bounded; and failures carry clear messages. A test that finds no
//! adapter fails with a message saying how to install lavapipe; none is skipped.

#[path = "support/closed.rs"]
mod closed;
#[path = "support/flip_glass.rs"]
mod flip_glass;
#[path = "support/furnace.rs"]
mod furnace;
#[path = "support/grid.rs"]
mod grid;
#[path = "support/lit_floor.rs"]
mod lit_floor;
#[path = "support/media.rs"]
mod media;
#[path = "support/moving.rs"]
mod moving;
#[path = "support/stacked.rs"]
mod stacked;
#[path = "support/tilted_light.rs"]
mod tilted_light;

use raytracer::film::features::{FeatureFilm, FeaturePixel};
use raytracer::film::{fixed, Film};
use raytracer::gpu::pace::SUBMISSIONS_IN_FLIGHT;
use raytracer::gpu::pipeline::{FRAME_BINDINGS, SCENE_BINDINGS};
use raytracer::gpu::plan::{Budget, Plan, MAX_SAMPLES_PER_DISPATCH};
use raytracer::gpu::timer::PassTimer;
use raytracer::gpu::{adapter, device, pipeline, records, Gpu, GpuError};
use raytracer::layout::variant::Variant;
use raytracer::layout::*;
use raytracer::render::{CpuRenderer, GpuRenderer, Progress, Region, Rendered, Request};
use std::ops::Range;
use std::sync::OnceLock;

#[path = "support/chain.rs"]
mod chain;
#[path = "support/twins.rs"]
mod twins;

/// One device and pipeline shared by every test: the megakernel takes seconds to compile on
/// lavapipe, and wgpu devices may be used from several threads.
struct Context {
    gpu: Gpu,
    /// The pipelines of the scenes' variants, made on first use.
    pipeline: pipeline::Kernels,
}

fn context() -> &'static Context {
    static CONTEXT: OnceLock<Context> = OnceLock::new();
    CONTEXT.get_or_init(|| {
        pollster::block_on(async {
            let adapter = test_adapter().await;
            let gpu = device::open(&adapter)
                .await
                .unwrap_or_else(|err| panic!("{err}"));
            let pipeline = pipeline::Kernels::new();
            Context { gpu, pipeline }
        })
    })
}

/// The adapter the tests run on; a missing one is a failure whose message says how to install
/// lavapipe.
async fn test_adapter() -> wgpu::Adapter {
    adapter::choose(&adapter::instance(), None)
        .await
        .unwrap_or_else(|err| panic!("{err}"))
}

fn adapter_name() -> &'static str {
    &context().gpu.info.name
}

/// The budget of the adapter the tests run on.
fn budget() -> Budget {
    Budget::for_adapter(&context().gpu.info)
}

/// The whole image of `buffers`, samples `samples`.
fn full(buffers: &SceneBuffers, samples: Range<u32>) -> Request {
    Request {
        samples,
        region: Region::full(buffers.header.width, buffers.header.height),
        features: false,
    }
}

/// A GPU render of `request` within `budget`, reporting to `progress`; errors name the adapter.
fn gpu_render_with(
    buffers: &SceneBuffers,
    request: &Request,
    budget: Budget,
    progress: &Progress,
) -> Result<Rendered, String> {
    let cx = context();
    let name = adapter_name();
    let mut renderer = pollster::block_on(GpuRenderer::new(&cx.gpu, &cx.pipeline, buffers, budget))
        .map_err(|err| format!("{err} (adapter {name})"))?;
    pollster::block_on(renderer.render(request, progress))
        .map_err(|err| format!("{err} (adapter {name})"))
}

/// A complete GPU render of `request` within `budget`.
fn gpu_render(buffers: &SceneBuffers, request: &Request, budget: Budget) -> Rendered {
    let rendered = gpu_render_with(buffers, request, budget, &Progress::new())
        .unwrap_or_else(|err| panic!("{err}"));
    assert!(!rendered.cancelled);
    rendered
}

/// The GPU film of `samples` of the whole image of `buffers`, in the adapter's budget.
fn gpu_film(buffers: &SceneBuffers, samples: Range<u32>) -> Film {
    gpu_render(buffers, &full(buffers, samples), budget()).film
}

/// The CPU render of the same request.
fn cpu_render(buffers: &SceneBuffers, request: &Request) -> Rendered {
    let renderer = CpuRenderer::new(buffers.clone(), Some(2)).unwrap();
    renderer.render(request, &Progress::new()).unwrap()
}

/// The CPU film of `samples` of the whole image.
fn cpu_film(buffers: &SceneBuffers, samples: Range<u32>) -> Film {
    cpu_render(buffers, &full(buffers, samples)).film
}

/// A small scene built by hand: an infinite Lambertian floor of albedo 0.5 (the plane y = 0)
/// under a uniform sky of radiance 0.8, seen from one unit above it looking along -z, so the
/// lower half of the image is floor and the upper half sky; with `wall`, also a wall of albedo
/// 0.7 (the plane z = -3) across the view and a point light of intensity 2 at (0.5, 2, -2),
/// sampled through the light table. No BVH: planes are unbounded.
fn plane_scene(width: u32, height: u32, samples: u32, seed: u32, wall: bool) -> SceneBuffers {
    let plane = |axis: f32, position: f32, material: u32| PrimitiveRecord {
        kind: SHAPE_PLANE,
        material,
        transform: NONE,
        light: NONE,
        data: [[axis, position, 0.0, 0.0], [0.0; 4], [0.0; 4]],
    };
    let lambertian = |albedo: f32| MaterialRecord {
        even: [albedo; 3],
        kind: MATERIAL_LAMBERTIAN,
        odd: [albedo; 3],
        texture: TEXTURE_SOLID,
        scale: 1.0,
        ..MaterialRecord::default()
    };
    let mut primitives = vec![plane(1.0, 0.0, 0)];
    let mut lights = Vec::new();
    if wall {
        primitives.push(plane(2.0, -3.0, 1));
        lights.push(LightRecord {
            kind: LIGHT_POINT,
            primitive: NONE,
            alias_index: 0,
            alias_prob: 1.0,
            p: [0.5, 2.0, -2.0],
            pmf: 1.0,
            emission: [2.0; 3],
            ..Default::default()
        });
    }
    SceneBuffers {
        header: SceneHeader {
            ambient: [0.8; 3],
            primitive_count: primitives.len() as u32,
            bounded_count: 0,
            light_count: lights.len() as u32,
            node_count: 0,
            width,
            height,
            samples,
            max_depth: 8,
            seed,
            ..Default::default()
        },
        camera: CameraRecord {
            origin: [0.0, 1.0, 0.0],
            lens_radius: 0.0,
            to_lower_left: [-1.0, -1.0, -1.0],
            horizontal: [2.0, 0.0, 0.0],
            vertical: [0.0, 2.0, 0.0],
            u: [1.0, 0.0, 0.0],
            v: [0.0, 1.0, 0.0],
            ..Default::default()
        },
        primitives,
        lights,
        materials: vec![lambertian(0.5), lambertian(0.7)],
        ..Default::default()
    }
}

#[test]
fn a_lambertian_floor_under_a_uniform_sky_is_albedo_times_sky() {
    // Every path from the floor bounces up into the sky, so the floor's radiance is exactly
    // albedo x sky = 0.5 x 0.8 = 0.4 whatever the sample, and the sky's is 0.8. The camera's
    // horizon is the middle row: rows 0..8 see sky, rows 8..16 floor.
    let film = gpu_film(&plane_scene(8, 16, 4, 1, false), 0..4);
    assert_rows("floor under sky", &film, Some(0.8), Some(0.4));
}

/// Asserts near-identity of the two films of `name`, stating the measures and the adapter.
fn assert_twins(name: &str, cpu: &Film, gpu: &Film) {
    if let Err(message) = twins(name, cpu, gpu) {
        panic!("{message}");
    }
}

/// Near-identity of the two films of `name` (`twins::agree`), on the adapter of the tests.
fn twins(name: &str, cpu: &Film, gpu: &Film) -> Result<(), String> {
    twins::agree(
        name,
        cpu,
        gpu,
        &format!("GPU on {}", adapter_name()),
        exact_adapter(),
    )
}

/// Whether the adapter is a software one (lavapipe, SwiftShader, WARP), which caps its loops
/// (`Budget::SOFTWARE`).
fn software_adapter() -> bool {
    raytracer::gpu::adapter::is_software(&context().gpu.info)
}

/// Whether the adapter computes as the CPU does: lavapipe (llvmpipe), whose f32 rounding the
/// twins' tight tolerances were measured on (`twins::agree`). Any other adapter is held to a
/// GPU's tolerances (`twins::agree_on_a_gpu`), a software one too: SwiftShader's square root,
/// division and transcendental functions round otherwise. The whole suite passes on it, run
/// with `VK_DRIVER_FILES` naming its driver manifest (Chromium's `vk_swiftshader_icd.json`):
/// at least 99.31% of the pixels of every image within 1e-3 but on the noise scenes (see
/// `cpu_and_gpu_agree_on_every_scene_with_the_same_seed`), a mean absolute difference of at
/// most 0.28% of the image's mean (the final scene), and ray counts within 0.15%.
fn exact_adapter() -> bool {
    let info = &context().gpu.info;
    software_adapter() && (info.driver == "llvmpipe" || info.name.starts_with("llvmpipe"))
}

#[test]
fn cpu_and_gpu_agree_on_the_plane_scene_with_the_same_seed() {
    let buffers = plane_scene(16, 16, 8, 7, true);
    let cpu = cpu_film(&buffers, 0..8);
    let gpu = gpu_film(&buffers, 0..8);
    assert_twins("planes", &cpu, &gpu);
}

#[test]
fn paths_cut_at_max_depth_zero_one_and_two_render_on_the_gpu_as_on_the_cpu() {
    // Each segment's end is where the kernel's lanes start their next paths: paths of one and
    // two segments at most, and of none (maxDepth 0, which no scene file makes), 8 samples an
    // invocation. With the wall, its point light lights the first hit (depth 1 on); without
    // it, the sky is seen: 0.8 at a camera ray's miss, and albedo x sky = 0.4 on the floor, for
    // whose bounce into the sky a path needs a second segment.
    for wall in [true, false] {
        for depth in [0, 1, 2] {
            let mut buffers = plane_scene(16, 16, 8, 7, wall);
            buffers.header.max_depth = depth;
            let request = full(&buffers, 0..8);
            let cpu = cpu_render(&buffers, &request);
            let gpu = gpu_render(&buffers, &request, budget());
            let name = format!("maxDepth {depth}, wall {wall}");
            assert_eq!(cpu.rays, gpu.rays, "{name}, adapter {}", adapter_name());
            assert_eq!(cpu.rays == 0, depth == 0, "{name}: {} rays", cpu.rays);
            assert_twins(&name, &cpu.film, &gpu.film);
            let (sky, floor) = match (depth, wall) {
                (0, _) => (Some(0.0), Some(0.0)),
                (_, true) => (None, None),
                (1, false) => (Some(0.8), Some(0.0)),
                (_, false) => (Some(0.8), Some(0.4)),
            };
            assert_rows(&name, &gpu.film, sky, floor);
        }
    }
}

/// Asserts that every pixel of `film` (of `plane_scene`: the horizon in the middle) has the
/// radiance given for its half, where one is given: the top half `sky`, the bottom `floor`, to
/// 1e-5.
fn assert_rows(name: &str, film: &Film, sky: Option<f32>, floor: Option<f32>) {
    let mean = film.mean();
    for y in 0..film.height() {
        let Some(expected) = (if y < film.height() / 2 { sky } else { floor }) else {
            continue;
        };
        for x in 0..film.width() {
            let p = mean[film.index(x, y)];
            assert!(
                p.iter().all(|&c| (c - expected).abs() <= 1e-5),
                "{name}: pixel ({x}, {y}) is {p:?}, want {expected} (adapter {})",
                adapter_name()
            );
        }
    }
}

/// Every scene of `scenes/`, by file name, flattened at 16 pixels wide (the scene's own aspect,
/// 4 to 32 rows) and 4 samples.
fn canonical_scenes() -> Vec<(String, SceneBuffers)> {
    let mut paths: Vec<_> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes"))
        .expect("scenes/ is part of the package")
        .map(|entry| entry.expect("scenes/ is readable").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "cfg"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "scenes/ holds the canonical scenes");
    paths
        .iter()
        .map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let loaded = raytracer::scene::load_file(path).unwrap_or_else(|err| panic!("{err}"));
            let mut buffers = raytracer::layout::flatten(&loaded.scene)
                .unwrap_or_else(|err| panic!("{name}: {err}"));
            // A small image of the scene's own aspect; the camera record is resolution-free.
            let (w, h) = (buffers.header.width, buffers.header.height);
            buffers.header.width = 16;
            buffers.header.height = (16 * h / w).clamp(4, 32);
            buffers.header.samples = 4;
            (name, buffers)
        })
        .collect()
}

#[test]
fn cpu_and_gpu_agree_on_every_scene_with_the_same_seed() {
    let mut failures = Vec::new();
    for (name, buffers) in canonical_scenes() {
        let request = full(&buffers, 0..4);
        let (cpu, gpu) = (
            cpu_render(&buffers, &request),
            gpu_render(&buffers, &request, budget()),
        );
        let noise = buffers.materials.iter().any(|m| m.texture == TEXTURE_NOISE);
        let other = format!("GPU on {}", adapter_name());
        let agreement = match (noise, exact_adapter()) {
            // Perlin marble magnifies the last-bit differences of a hit point (which every
            // other scene shows as ≤ 1.8e-7 in a pixel) by its gradient: 10·turb over 7 octaves,
            // the finest 64 times the base frequency. Measured on llvmpipe: 8.6e-7 in a pixel of
            // perlin_spheres.cfg, 1.5e-8 in simple_light.cfg, mean 9.6e-9; held to 2e-6. The
            // second book's final scene has its marble sphere 300 to 400 units from the origin,
            // where a coordinate's last bit is 16 to 32 times larger than in the book's Perlin
            // scenes (radius 2 around the origin): measured 5.6e-6 in a pixel, mean 3.9e-8;
            // held to 1e-5.
            (true, true) => {
                let pixel = if name == "next_week_final.cfg" {
                    1e-5
                } else {
                    2e-6
                };
                let mean = twins::SOFTWARE_MEAN_TOLERANCE;
                twins::agree_within(&name, &cpu.film, &gpu.film, &other, pixel, mean)
            }
            // Elsewhere the hit points differ by more than a last bit, and WGSL's sin, which
            // the marble's stripes are, need only be within 2^-11 on [-π, π]: on SwiftShader
            // 3 pixels of perlin_spheres.cfg's 144 (1.3e-2 at most) and 6 of
            // next_week_final.cfg's 256 (with its grazing paths) are over 1e-3, 1 and 3 over
            // 1e-2. So 98% of the pixels within 1e-2, the mean as for a GPU's colour otherwise.
            (true, false) => twins::agree_on_a_gpu(&name, &cpu.film, &gpu.film, &other, 1e-2),
            (false, _) => twins(&name, &cpu.film, &gpu.film),
        };
        failures.extend(agreement.err());
        // Neither twin may drop a sample as invalid or miss geometry on a stack overflow.
        for (side, r) in [("CPU", &cpu), ("GPU", &gpu)] {
            if r.invalid_samples != 0 || r.overflows != 0 {
                failures.push(format!(
                    "{name}: {side} has {} invalid samples and {} BVH overflows",
                    r.invalid_samples, r.overflows
                ));
            }
        }
        let (cpu_rays, gpu_rays) = (cpu.rays, gpu.rays);
        // The twins trace the same paths, so they cast the same rays: exactly on lavapipe (as
        // observed on every scene); elsewhere, where a path that f32 rounding sends another
        // way may change the count by a few rays, within 0.5% (SwiftShader: 0.15% at most).
        eprintln!("{name}: rays CPU {cpu_rays}, GPU {gpu_rays}");
        let slack = if exact_adapter() { 0.0 } else { 0.005 };
        if cpu_rays.abs_diff(gpu_rays) as f64 > slack * cpu_rays as f64 {
            failures.push(format!("{name}: rays CPU {cpu_rays}, GPU {gpu_rays}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Near-identity of the feature sums of `name` on both twins (albedo, normal, depth, hit count,
/// emission): at least 98% of the pixels with every value within `1e-6 + 1e-6·|cpu|` (a few
/// ulps) on lavapipe (`exact_adapter`), within `1e-3 + 1e-3·|cpu|` (the colour's tolerance on a
/// GPU, `twins::agree`) elsewhere; the other 2% are for a sample that f32 rounding sends another
/// way, which changes its pixel's sums by a whole sample's worth. Measured on lavapipe: every
/// pixel within 1e-6 but on the first book's cover (99.38%: one pixel of 160, 1.02e-6) and the
/// second book's final scene (99.22%: two pixels of 256, 6.6e-4 at worst), every pixel within
/// 1e-3. On SwiftShader, whose square root and division round otherwise, the depth of a hit on
/// the covers' ground (a sphere of radius 1000, whose roots cancel) moves by up to 3.7e-4
/// relative: 52.5% of the cover's pixels within 1e-6, all within 1e-3.
fn feature_twins(name: &str, cpu: &FeatureFilm, gpu: &FeatureFilm) -> Result<(), String> {
    let values = |p: &FeaturePixel| {
        let mut v = p.albedo.to_vec();
        v.extend(p.normal);
        v.extend(p.emission);
        v.extend([p.depth, p.hits as f32]);
        v
    };
    let (mut ulps, mut loose, mut worst) = (0usize, 0usize, 0f32);
    for (c, g) in cpu.pixels.iter().zip(&gpu.pixels) {
        let (mut near, mut close) = (true, true);
        for (a, b) in values(c).into_iter().zip(values(g)) {
            let d = (a - b).abs();
            worst = worst.max(d / (1.0 + a.abs()));
            near &= d <= 1e-6 + 1e-6 * a.abs();
            close &= d <= 1e-3 + 1e-3 * a.abs();
        }
        ulps += usize::from(near);
        loose += usize::from(close);
    }
    let share = |n: usize| n as f64 / cpu.pixels.len() as f64;
    // Printed on success too (--nocapture): the measures are the report.
    eprintln!(
        "{name} features: {:.2}% of pixels within 1e-6, {:.2}% within 1e-3, worst relative \
         difference {worst:.3e}, adapter {}",
        100.0 * share(ulps),
        100.0 * share(loose),
        adapter_name()
    );
    let (within, tolerance) = if exact_adapter() {
        (share(ulps), "1e-6 + 1e-6·|cpu|")
    } else {
        (share(loose), "1e-3 + 1e-3·|cpu|")
    };
    if within >= 0.98 {
        return Ok(());
    }
    Err(format!(
        "{name}: GPU features on {} vs CPU: {:.2}% of pixels within {tolerance} (want ≥ 98%)",
        adapter_name(),
        100.0 * within
    ))
}

#[test]
fn cpu_and_gpu_gather_the_same_feature_buffers_on_every_scene() {
    let mut failures = Vec::new();
    for (name, buffers) in canonical_scenes() {
        let request = Request {
            features: true,
            ..full(&buffers, 0..4)
        };
        let (cpu, gpu) = (
            cpu_render(&buffers, &request),
            gpu_render(&buffers, &request, budget()),
        );
        // Gathering features changes no path: the colour is the plain render's, bit for bit.
        assert_eq!(gpu.film, gpu_film(&buffers, 0..4), "{name}");
        let (cpu, gpu) = (cpu.features.unwrap(), gpu.features.unwrap());
        failures.extend(feature_twins(&name, &cpu, &gpu).err());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn feature_buffers_of_bands_and_regions_are_those_of_one_render() {
    // Bands of 4 rows read back pass by pass, and a region of the image: the same sums as the
    // one-band render of the same samples (f32 sums of the same values, within rounding).
    let buffers = plane_scene(13, 11, 5, 21, true);
    let request = Request {
        features: true,
        ..full(&buffers, 0..5)
    };
    let whole = gpu_render(&buffers, &request, budget()).features.unwrap();
    let banded = gpu_render(&buffers, &request, small_budget(1 << 22, 4 * 13 * 48));
    feature_twins("bands", &whole, &banded.features.unwrap()).unwrap();
    let region = Region {
        x: 3,
        y: 2,
        width: 7,
        height: 5,
    };
    let part = Request { region, ..request };
    let part = gpu_render(&buffers, &part, budget()).features.unwrap();
    assert_eq!(part.region(), region);
    let mut merged = FeatureFilm::new(Region::full(13, 11));
    merged.merge(&part).unwrap();
    for y in 0..5 {
        for x in 0..7 {
            let (a, b) = (
                part.pixels[part.index(x, y)],
                whole.pixels[whole.index(x + 3, y + 2)],
            );
            assert_eq!(a, b, "pixel ({}, {})", x + 3, y + 2);
            assert_eq!(merged.pixels[merged.index(x + 3, y + 2)], a);
        }
    }
}

/// The CPU and GPU films of every sample of `scene`, and a failure if they are not twins.
fn both_films(name: &str, scene: &raytracer::scene::Scene) -> (Film, Film, Option<String>) {
    let buffers = raytracer::layout::flatten(scene).unwrap_or_else(|e| panic!("{name}: {e}"));
    let samples = 0..buffers.header.samples;
    let cpu = cpu_film(&buffers, samples.clone());
    let gpu = gpu_film(&buffers, samples);
    let failure = twins(name, &cpu, &gpu).err();
    (cpu, gpu, failure)
}

/// The failures of GPU furnace renders of `cases` (name, scene, whether its paths leave after
/// one bounce): every film must be the CPU's twin, whose samples tests/trace.rs checks one by
/// one at every size, and every GPU pixel of a case whose paths leave after one bounce must be
/// the background exactly (each of its samples is: they are not negative and their mean is
/// their common value).
fn gpu_furnace_failures(
    cases: impl IntoIterator<Item = (String, raytracer::scene::Scene, bool)>,
) -> Vec<String> {
    let l = furnace::AMBIENT;
    let mut failures = Vec::new();
    for (name, scene, single_bounce) in cases {
        let (_, gpu, failure) = both_films(&name, &scene);
        failures.extend(failure);
        if single_bounce {
            let mean = gpu.mean();
            if let Some(p) = mean
                .iter()
                .find(|p| p.iter().any(|&c| (c - l).abs() > 1e-6 * l))
            {
                failures.push(format!("{name}: a GPU pixel is {p:?}, the background {l}"));
            }
        }
    }
    failures
}

/// The furnace cases of every primitive kind of `size` centred near the origin or far from it,
/// in white Lambertian, seen from each of `distances` sizes away (the closed cones from 500
/// too), at 4×4 pixels and 2 samples.
fn furnace_cases(
    size: f32,
    far: bool,
    distances: &[f32],
) -> Vec<(String, raytracer::scene::Scene, bool)> {
    let at = furnace::centre(size, far);
    let mut cases = Vec::new();
    for shape in furnace::shapes(size, at) {
        let closed_cone = shape.name.contains("limited cone");
        let extra = if closed_cone { &[500.0][..] } else { &[] };
        for &distance in distances.iter().chain(extra) {
            let camera = furnace::camera(at, size, distance * size, 4, 2);
            let material = furnace::materials()[0].clone();
            let scene = furnace::furnace(camera, shape.objects.clone(), material);
            let name = format!("{} of size {size:e} at {at} from {distance}", shape.name);
            cases.push((name, scene, shape.single_bounce));
        }
    }
    cases
}

#[test]
fn every_primitive_kind_vanishes_in_a_furnace_on_the_gpu() {
    // The furnace of tests/trace.rs (see `furnace`) on the GPU, in white Lambertian: every kind
    // at size 1e3 ten million units from the origin, seen from 50 sizes (the closed cones from
    // 500 too), and the book's ground sphere in the three materials (see
    // `gpu_furnace_failures`). (Few cases per test: lavapipe compiles a shader variant for
    // each new scene, about half a second each on two cores.)
    let mut cases = furnace_cases(1e3, true, &[50.0]);
    for (mi, material) in furnace::materials().into_iter().enumerate() {
        let scene = furnace::book_ground(1000.0, 8, 2, material);
        cases.push((
            format!("book's ground sphere, material {mi}"),
            scene,
            mi < 2,
        ));
    }
    let failures = gpu_furnace_failures(cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_primitive_kind_vanishes_in_a_furnace_on_the_gpu_small_and_large_near_and_far() {
    // The same furnace at the extremes of tests/trace.rs's sizes: 1e-3 and 1e5, each centred
    // near the origin (a fraction of its size away) and 1e4 sizes from it, seen from 50 sizes
    // (the closed cones from 500 too), and the book's ground sphere at radii 1e4 and 1e5.
    let mut cases = Vec::new();
    for size in [1e-3, 1e5] {
        for far in [false, true] {
            cases.extend(furnace_cases(size, far, &[50.0]));
        }
    }
    for r in [1e4, 1e5] {
        let scene = furnace::book_ground(r, 8, 2, furnace::materials()[0].clone());
        cases.push((format!("book's ground sphere of radius {r:e}"), scene, true));
    }
    let failures = gpu_furnace_failures(cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn cpu_and_gpu_agree_on_a_moving_scene_with_the_same_seed() {
    // Every primitive kind moving (with and without a transform of its own, a world-space
    // triangle, a mesh instance), moving emitters sampled by next-event estimation, under two
    // shutters, at scales 1e-3, 1 and 1e4: the twins draw the same time for each path
    // (DIM_TIME), move each primitive and light alike, and their films are twins within the
    // tolerance of every scene (`twins::agree`; observed on llvmpipe: at most 1.6e-7 relative,
    // 1.2e-9 mean). (The same scene 1e4 scales from the origin differs on llvmpipe by up to
    // 1.7e-2 in a pixel still as well as moving: the twins' rounding of far shapes other than
    // the furnace's and the Cornell box's, not motion's.)
    let mut failures = Vec::new();
    for scale in [1e-3f32, 1.0, 1e4] {
        for shutter in [[0.0f32, 1.0], [-0.5, 0.75]] {
            let camera = moving::camera(glam::Vec3::ZERO, 8.0 * scale, 16, 4, shutter);
            let scene = moving::scene(camera, scale, glam::Vec3::ZERO);
            let name = format!("moving scene of scale {scale:e}, shutter {shutter:?}");
            let (_, _, failure) = both_films(&name, &scene);
            failures.extend(failure);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_primitive_kind_vanishes_in_a_furnace_while_it_moves_on_the_gpu() {
    // tests/trace.rs's moving furnace on the GPU: every kind of size 1e3 1e4 sizes from the
    // origin moving by 0.8 of its size, seen from 50 sizes, in white Lambertian.
    let velocity = glam::Vec3::new(0.5, -0.3, 0.55) * 1e3;
    let cases = furnace_cases(1e3, true, &[50.0])
        .into_iter()
        .map(|(name, mut scene, single)| {
            for o in &mut scene.objects {
                *o = o.clone().moving(velocity);
            }
            (format!("moving {name}"), scene, single)
        });
    let failures = gpu_furnace_failures(cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn closed_surfaces_let_no_light_in_on_the_gpu() {
    // tests/trace.rs aims rays at the seams of a closed mesh and of a room of six rectangles;
    // here the GPU renders both from inside under a bright background (white Lambertian 0.9,
    // no light): every pixel must be black, and every film the CPU's twin. A ray slipping
    // between two triangles (not watertight) or through a seam, or a spawned ray starting
    // outside, would show as a pixel that sees the background.
    let mut cases = Vec::new();
    for (rotation, scale) in closed::ROOMS {
        let (scene, _) = closed::inside_room(rotation, scale, 8, 4);
        cases.push((format!("room turned by {rotation} at scale {scale}"), scene));
    }
    for (r, c) in [
        (1.0f32, glam::Vec3::new(0.3, -0.1, 0.2)),
        (100.0, glam::Vec3::new(3000.0, -1000.0, 2000.0)),
    ] {
        let scene = closed::inside_icosphere(4, r, c, 8, 4);
        cases.push((format!("icosphere of radius {r} at {c}"), scene));
    }
    let mut failures = Vec::new();
    for (name, scene) in cases {
        let (_, gpu, failure) = both_films(&name, &scene);
        failures.extend(failure);
        let lit = gpu
            .mean()
            .iter()
            .filter(|p| p.iter().any(|&c| c != 0.0))
            .count();
        if lit > 0 {
            failures.push(format!("{name}: {lit} GPU pixels see the outside"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn flip_face_leaves_glass_glass_on_the_gpu() {
    // As tests/trace.rs shows on the CPU: a flipped glass sphere renders bit for bit as one
    // without FlipFace, and both films are the CPU's twins.
    let (_, flipped, failure) = both_films("flipped glass", &flip_glass::scene(true, 8, 4));
    let (_, plain, plain_failure) = both_films("glass", &flip_glass::scene(false, 8, 4));
    let failures: Vec<String> = failure.into_iter().chain(plain_failure).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        flipped == plain,
        "FlipFace changes a glass sphere on the GPU"
    );
}

#[test]
fn a_scene_renders_on_the_gpu_as_on_the_cpu_moved_and_scaled() {
    // tests/trace.rs shows that the Cornell box with its two turned boxes renders the same as
    // written, moved by 1e5 and scaled by 1e-3 and 1e4; here the GPU renders each placement as
    // the CPU does.
    let base = furnace::cornell_boxes(16, 4);
    let failures: Vec<String> = furnace::placements()
        .into_iter()
        .filter_map(|(name, scale, shift)| {
            both_films(name, &furnace::moved(base.clone(), scale, shift)).2
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_lit_floor_meets_its_closed_form_on_the_gpu() {
    // The lit floors of tests/trace.rs (point, directional, square and sphere emitters) over
    // the ground sphere of radius 1000 on the GPU (the plane's are the other tests' scenes): the
    // film is the CPU's twin, and its mean meets the closed form within four standard errors
    // (those of the CPU's samples, which are the same samples) plus the closed form's slack.
    let mut failures = Vec::new();
    {
        let ground = lit_floor::Ground::Sphere;
        for case in lit_floor::closed_forms(ground, 64) {
            let (cpu, gpu, failure) = both_films(&case.name, &case.scene);
            failures.extend(failure);
            let mean = |film: &Film| {
                let m = film.mean();
                m.iter().map(|p| f64::from(p[0])).sum::<f64>() / m.len() as f64
            };
            let buffers = raytracer::layout::flatten(&case.scene).unwrap();
            let (w, h) = (buffers.header.width, buffers.header.height);
            let (mut sum2, mut n) = (0.0f64, 0.0f64);
            for py in 0..h {
                for px in 0..w {
                    for i in 0..buffers.header.samples {
                        let r =
                            f64::from(raytracer::cpu::trace_sample(&buffers, px, py, i).radiance.x);
                        sum2 += r * r;
                        n += 1.0;
                    }
                }
            }
            let m = mean(&gpu);
            let var = (sum2 / n - mean(&cpu).powi(2)).max(0.0) * n / (n - 1.0);
            let bound = 4.0 * (var / n).sqrt() + case.slack * case.expected;
            if (m - case.expected).abs() > bound {
                failures.push(format!(
                    "{}: GPU mean {m}, expected {} within {bound}",
                    case.name, case.expected
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The mean of a film's pixel means (channel 0).
fn film_mean(film: &Film) -> f64 {
    let m = film.mean();
    m.iter().map(|p| f64::from(p[0])).sum::<f64>() / m.len() as f64
}

#[test]
fn media_meet_their_closed_forms_on_the_gpu_as_on_the_cpu() {
    // The scenes of tests/media.rs, smaller, at every size near and far: each GPU film is the
    // CPU's twin (same seed), and on the GPU the lit floors under slabs are their closed forms
    // (every pixel within 4e-7 relative, as on the CPU), the absorbing slab's mean is L·e^{-τ} within
    // 4 binomial standard errors, and the furnace's mean is the background within 4 standard
    // errors of its pixel means.
    let mut failures = Vec::new();
    for size in media::SIZES {
        for far in [false, true] {
            let slabs = [(1.5f32, 0.4f32), (3.5, 1.1)];
            for albedo in [0.0f32, 0.9] {
                let (scene, expected) = media::lit_floor(size, far, &slabs, albedo, 4);
                let name =
                    format!("lit floor under two slabs of albedo {albedo}, {size:e} far {far}");
                let (_, gpu, failure) = both_films(&name, &scene);
                failures.extend(failure);
                if let Some(p) = gpu
                    .mean()
                    .iter()
                    .find(|p| (f64::from(p[0]) - expected).abs() > 4e-7 * expected)
                {
                    failures.push(format!(
                        "{name}: a GPU pixel is {p:?}, the closed form {expected}"
                    ));
                }
            }
            let (scene, expected) = media::absorbing_slab(size, far, 1.0, 8, 16);
            let name = format!("absorbing slab, {size:e} far {far}");
            let (_, gpu, failure) = both_films(&name, &scene);
            failures.extend(failure);
            let p = expected / f64::from(media::BACKGROUND);
            let se = f64::from(media::BACKGROUND) * (p * (1.0 - p) / 1024.0).sqrt();
            if (film_mean(&gpu) - expected).abs() > 4.0 * se {
                failures.push(format!(
                    "{name}: GPU mean {}, expected {expected} ± {se}",
                    film_mean(&gpu)
                ));
            }
            let scene = media::furnace(size, far, 1.0, 0.3, 8, 16);
            let name = format!("furnace, {size:e} far {far}");
            let (_, gpu, failure) = both_films(&name, &scene);
            failures.extend(failure);
            let means: Vec<f64> = gpu.mean().iter().map(|p| f64::from(p[0])).collect();
            let m = means.iter().sum::<f64>() / means.len() as f64;
            let var = means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (means.len() - 1) as f64;
            let se = (var / means.len() as f64).sqrt();
            let l = f64::from(media::BACKGROUND);
            if (m - l).abs() > 4.0 * se {
                failures.push(format!("{name}: GPU mean {m} ± {se}, background {l}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Means and standard errors of the image split in `blocks` x `blocks` blocks, over films of
/// independent seeds: each film gives one estimate of each block's mean, and their spread gives
/// its standard error.
fn block_stats(films: &[Film], blocks: u32) -> Vec<(f64, f64)> {
    let (w, h) = (films[0].width(), films[0].height());
    let mut out = Vec::new();
    for by in 0..blocks {
        for bx in 0..blocks {
            let estimates: Vec<f64> = films
                .iter()
                .map(|film| {
                    let mean = film.mean();
                    let mut sum = 0.0;
                    let mut n = 0.0;
                    for y in by * h / blocks..(by + 1) * h / blocks {
                        for x in bx * w / blocks..(bx + 1) * w / blocks {
                            let p = mean[film.index(x, y)];
                            sum += f64::from(p[0] + p[1] + p[2]) / 3.0;
                            n += 1.0;
                        }
                    }
                    sum / n
                })
                .collect();
            let k = estimates.len() as f64;
            let m = estimates.iter().sum::<f64>() / k;
            let var = estimates.iter().map(|e| (e - m).powi(2)).sum::<f64>() / (k - 1.0);
            out.push((m, (var / k).sqrt()));
        }
    }
    out
}

/// The largest |z| over blocks of the difference of two renderers' block means, the second
/// scaled by `scale`.
fn max_z(a: &[(f64, f64)], b: &[(f64, f64)], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&(ma, sa), &(mb, sb))| {
            (ma - scale * mb).abs() / (sa * sa + scale * scale * sb * sb).sqrt()
        })
        .fold(0.0, f64::max)
}

/// Renders `SEEDS` films per renderer with disjoint seeds (`scene(seed)` builds the buffers),
/// compares their means in 2 x 2 blocks, and asserts that the renderers agree (every block at
/// |z| < 4) and that the same data would reject a 1% bias in either (|z| > 4), so that the test
/// has the power it claims. Each seed's block mean is one estimate, and their spread its standard
/// error. Four blocks compared at |z| < 4: a false alarm has probability about 3e-4 (and none can
/// come and go: the seeds are fixed, so the outcome is too).
fn assert_unbiased(name: &str, spp: u32, scene: impl Fn(u32) -> SceneBuffers) {
    const SEEDS: u32 = 8;
    let cpu: Vec<Film> = (0..SEEDS)
        .map(|s| cpu_film(&scene(1000 + s), 0..spp))
        .collect();
    let gpu: Vec<Film> = (0..SEEDS)
        .map(|s| gpu_film(&scene(2000 + s), 0..spp))
        .collect();
    let (c, g) = (block_stats(&cpu, 2), block_stats(&gpu, 2));
    let adapter = adapter_name();
    let z = max_z(&c, &g, 1.0);
    let biased = [1.01, 0.99].map(|scale| max_z(&c, &g, scale));
    eprintln!(
        "{name}, seeds: block |z| up to {z:.2}; with a 1% bias {biased:.2?}; adapter {adapter}"
    );
    assert!(
        z < 4.0,
        "{name}: GPU on {adapter} vs CPU: block |z| up to {z:.2}; blocks (mean, se) CPU {c:?} GPU {g:?}"
    );
    for (scale, biased) in [1.01, 0.99].into_iter().zip(biased) {
        assert!(
            biased > 4.0,
            "{name}: a bias of {scale} gives only |z| = {biased:.2}: CPU {c:?} GPU {g:?}"
        );
    }
}

#[test]
fn cpu_and_gpu_are_statistically_equal_with_different_seeds_and_a_1_percent_bias_shows() {
    // The floor, wall and point light: BSDF sampling and next-event estimation of a delta light.
    assert_unbiased("planes", 64, |seed| plane_scene(32, 32, 64, seed, true));
}

#[test]
fn cpu_and_gpu_are_statistically_equal_with_an_area_light_and_mis() {
    // scenes/transforms.cfg: a rectangle light over transformed shapes, so light sampling of an
    // area light and its MIS weights against BSDF sampling are on both sides of the comparison.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/transforms.cfg");
    let loaded = raytracer::scene::load_file(std::path::Path::new(path))
        .unwrap_or_else(|err| panic!("{err}"));
    let base = raytracer::layout::flatten(&loaded.scene).unwrap_or_else(|err| panic!("{err}"));
    assert!(
        base.lights
            .iter()
            .any(|l| l.kind == raytracer::layout::LIGHT_PARALLELOGRAM),
        "transforms.cfg is meant to hold a rectangle light"
    );
    assert_unbiased("transforms.cfg", 64, |seed| {
        let mut buffers = base.clone();
        buffers.header.width = 32;
        buffers.header.height = 32;
        buffers.header.samples = 64;
        buffers.header.seed = seed;
        buffers
    });
}

/// A scene of nothing under a sky of radiance `ambient` (any value, even invalid ones), so that
/// every sample of every pixel is exactly `ambient`.
fn sky_scene(ambient: [f32; 3], samples: u32) -> SceneBuffers {
    let mut buffers = plane_scene(4, 3, samples, 0, false);
    buffers.primitives.clear();
    buffers.header.primitive_count = 0;
    buffers.header.ambient = ambient;
    buffers
}

#[test]
fn the_kernel_converts_to_fixed_point_exactly_as_the_cpu_with_carry_and_saturation() {
    // Per channel: 2^32 - 256 units (the largest f32 below 256), whose second sample carries
    // into the high word; a tie that rounds to even (1.5 units: 2); 0.3 (5,033,164.8 units:
    // 5,033,165); then the largest kept value and one above it (clamped), whose sums saturate,
    // and 300 (over 2^32 units in one sample).
    let tie = 3.0 * 2f32.powi(-25);
    let below_256 = f32::from_bits(256f32.to_bits() - 1);
    let cases = [
        ([below_256, tie, 0.3], 5),
        ([fixed::MAX_SAMPLE_RADIANCE, 1e30, 300.0], 3),
    ];
    for (ambient, samples) in cases {
        let buffers = sky_scene(ambient, samples);
        let gpu = gpu_render(&buffers, &full(&buffers, 0..samples), budget());
        let cpu = cpu_render(&buffers, &full(&buffers, 0..samples));
        let expected = ambient.map(|c| {
            (0..samples).fold(0u64, |sum, _| {
                sum.saturating_add(fixed::fixed_from_radiance(c))
            })
        });
        assert!(
            gpu.film.sums().iter().all(|s| *s == expected),
            "GPU on {}: {:?}, want {expected:?}",
            adapter_name(),
            gpu.film.sums()[0]
        );
        assert_eq!(gpu.film, cpu.film);
    }
    assert_eq!(fixed::fixed_from_radiance(tie), 2);
    let saturated = sky_scene([fixed::MAX_SAMPLE_RADIANCE; 3], 3);
    let film = gpu_film(&saturated, 0..3);
    assert_eq!(film.sums()[0], [u64::MAX; 3]);
}

#[test]
fn invalid_samples_are_dropped_and_counted_alike_on_both_twins() {
    // A negative or NaN sky makes every escaping path invalid; the floor and wall scene mixes
    // paths that escape (invalid) with paths that do not (the point light's direct light).
    for ambient in [[-0.5, 0.2, 0.2], [f32::NAN, 0.0, 0.0]] {
        let buffers = sky_scene(ambient, 4);
        let request = full(&buffers, 0..4);
        let (cpu, gpu) = (
            cpu_render(&buffers, &request),
            gpu_render(&buffers, &request, budget()),
        );
        assert_eq!(cpu.invalid_samples, 4 * 12, "{ambient:?}");
        assert_eq!(
            gpu.invalid_samples,
            4 * 12,
            "{ambient:?} on {}",
            adapter_name()
        );
        assert!(
            gpu.film.sums().iter().all(|s| *s == [0; 3]),
            "dropped, not added"
        );
        assert_eq!(
            gpu.film.uniform_samples(),
            Some(4),
            "counted in the pixel's samples"
        );
    }
    let mut mixed = plane_scene(16, 16, 8, 7, true);
    mixed.header.ambient = [-0.1; 3];
    let request = full(&mixed, 0..8);
    let (cpu, gpu) = (
        cpu_render(&mixed, &request),
        gpu_render(&mixed, &request, budget()),
    );
    assert!(
        cpu.invalid_samples > 0 && cpu.invalid_samples < 16 * 16 * 8,
        "{}",
        cpu.invalid_samples
    );
    assert_eq!(cpu.invalid_samples, gpu.invalid_samples);
    assert_twins("planes under a negative sky", &cpu.film, &gpu.film);
}

#[test]
fn a_bvh_stack_overflow_is_counted_on_both_twins_never_silent() {
    // Within the stack the sphere is found; its node one level deeper is dropped: both twins
    // count one overflow per camera ray, and see the black sky there instead.
    for (buffers, per_ray, lit) in chain::overflow_cases() {
        let request = full(&buffers, 0..2);
        let cpu = cpu_render(&buffers, &request);
        let gpu = gpu_render(&buffers, &request, budget());
        assert_eq!(cpu.overflows, per_ray * 16 * 2);
        assert_eq!(gpu.overflows, per_ray * 16 * 2, "GPU on {}", adapter_name());
        let want = if lit { [0.5; 3] } else { [0.0; 3] };
        assert!(
            gpu.film.mean().iter().all(|p| *p == want),
            "{:?}",
            gpu.film.mean()[0]
        );
        assert_eq!(cpu.film, gpu.film);
    }
}

/// A floor plane under a grey sky, beside a mesh that no instance places, which the buffers
/// still hold: its tree is their only one. The mesh is a quad in front of the camera, its two
/// triangles repeated 20,000 times, so that a walk of its tree from a camera ray tests 40,000
/// triangles.
fn plane_beside_an_unplaced_mesh(with_mesh: bool) -> SceneBuffers {
    use raytracer::scene::{Axis, Camera, CameraPath, MaterialId, Mesh, Object, Shape};
    let quad = Mesh {
        name: "unplaced".to_string(),
        positions: vec![
            glam::Vec3::new(-1.0, -1.0, -2.0),
            glam::Vec3::new(1.0, -1.0, -2.0),
            glam::Vec3::new(1.0, 1.0, -2.0),
            glam::Vec3::new(-1.0, 1.0, -2.0),
        ],
        triangles: [[0, 1, 2], [0, 2, 3]].repeat(20_000),
        ..Mesh::default()
    };
    let camera = Camera {
        width: 8,
        height: 8,
        samples: 4,
        look_from: glam::Vec3::new(0.0, 0.5, 0.0),
        look_at: glam::Vec3::new(0.0, 0.0, -1.0),
        up: glam::Vec3::Y,
        vfov_degrees: 60.0,
        aspect_ratio: 1.0,
        aperture: 0.0,
        focus_distance: 1.0,
        max_depth: 4,
        seed: 3,
        path: CameraPath::STILL,
        shutter: [0.0, 1.0],
    };
    let floor = Shape::Plane {
        axis: Axis::Y,
        position: -0.5,
    };
    let meshes = if with_mesh { vec![quad] } else { Vec::new() };
    let objects = vec![Object::new(floor, MaterialId(0), &[])];
    stacked::grey_sky_with_meshes(camera, objects, meshes, "a plane beside an unplaced mesh")
}

#[test]
fn a_scene_without_bounded_primitives_walks_no_tree_even_when_a_mesh_has_one() {
    // The buffers hold the unplaced mesh's tree at node 0 and no scene tree (no bounded
    // primitive). Walking node 0 as the scene's would take the triangles for primitives: the
    // CPU would index past the one primitive, and the kernel would walk 40,000 of them a ray,
    // past a software adapter's loop cap (a failed render), or read records out of range. Both
    // twins render the plane alone.
    let buffers = plane_beside_an_unplaced_mesh(true);
    assert_eq!(buffers.header.bounded_count, 0);
    assert!(buffers.header.node_count > 0);
    let alone = plane_beside_an_unplaced_mesh(false);
    let request = full(&buffers, 0..4);
    let cpu = cpu_render(&buffers, &request);
    let gpu = gpu_render(&buffers, &request, budget());
    assert_eq!(
        cpu.film,
        cpu_render(&alone, &request).film,
        "the mesh is not seen"
    );
    assert_twins("a plane beside an unplaced mesh", &cpu.film, &gpu.film);
    assert_eq!(cpu.rays, gpu.rays, "adapter {}", adapter_name());
}

#[test]
fn samples_of_long_loops_render_as_on_the_cpu_within_the_software_loop_cap() {
    // 2000 coincident spheres: a sample walks them twice (the camera ray and its bounce), each
    // walk a loop iteration per sphere tested and one per visit of its 145 nodes, so 16
    // samples in one dispatch run over 73,000 iterations per 8-lane chunk and overrun gallivm's
    // cap of 65,535 (the pixel then
    // holds fewer samples, or samples whose walks stopped early, with fewer rays); one sample
    // per dispatch, what the software budget's loop bound allows for this scene
    // (`Budget::samples_under_cap`), stays far below it. Hardware adapters have no cap.
    let buffers = stacked::stacked_spheres(2000, 16);
    let request = full(&buffers, 0..16);
    let cpu = cpu_render(&buffers, &request);
    let gpu = gpu_render(&buffers, &request, budget());
    assert_twins("2000 stacked spheres", &cpu.film, &gpu.film);
    assert_eq!(cpu.film.counts(), gpu.film.counts(), "samples per pixel");
    assert_eq!(
        (cpu.rays, cpu.overflows),
        (gpu.rays, gpu.overflows),
        "the twins cast the same rays (adapter {})",
        adapter_name()
    );
}

#[test]
fn a_dispatch_traces_the_samples_its_loop_bound_fits_under_the_cap_as_the_cpu_does() {
    // Under gallivm's cap a dispatch traces as many samples per invocation as
    // `loops::per_sample` proves fit for the kernel it runs: 16 for a small scene, fewer as a
    // scene's walks grow, one for a sample near the cap, and never more for the universal
    // kernel (which compiles every loop) than for the scene's own. No shape test has a loop of
    // its own (a quadric's two roots are written out), so coincident cylinders and cones fit
    // as many as spheres. Tracing them so renders the CPU's film with the CPU's rays (a cut
    // would fail the render or lose rays).
    let software = Budget::SOFTWARE;
    let k = |b: &SceneBuffers| software.samples_under_cap(b, &Variant::of(b));
    let quadrics = stacked::stacked_quadrics();
    let spheres_fit = k(&stacked::stacked_spheres(150, 16));
    for shape in std::iter::once(stacked::stacked_sphere()).chain(quadrics) {
        let small = stacked::stacked_shapes(shape.clone(), 1, 16);
        let some = stacked::stacked_shapes(shape.clone(), 150, 16);
        let many = stacked::stacked_shapes(shape.clone(), 2000, 16);
        assert_eq!(k(&small), MAX_SAMPLES_PER_DISPATCH, "{shape:?}");
        let fit = k(&some);
        assert!(
            (2..MAX_SAMPLES_PER_DISPATCH).contains(&fit),
            "{shape:?}: {fit}"
        );
        assert_eq!(fit, spheres_fit, "{shape:?}");
        assert_eq!(k(&many), 1, "{shape:?}");
        for b in [&small, &some, &many] {
            assert!(software.samples_under_cap(b, &Variant::ALL) <= k(b));
            let hardware = Budget::HARDWARE.samples_under_cap(b, &Variant::ALL);
            assert_eq!(hardware, MAX_SAMPLES_PER_DISPATCH);
        }
        let request = full(&some, 0..16);
        let cpu = cpu_render(&some, &request);
        let gpu = gpu_render(&some, &request, budget());
        let what = format!("150 stacked {shape:?}");
        assert_twins(&what, &cpu.film, &gpu.film);
        assert_eq!(
            cpu.film.counts(),
            gpu.film.counts(),
            "{what}: samples per pixel"
        );
        assert_eq!(cpu.rays, gpu.rays, "{what}: adapter {}", adapter_name());
    }
}

#[test]
fn a_sample_over_the_software_loop_cap_fails_naming_its_pixel_never_silently() {
    // 40,000 coincident spheres: one sample alone runs over 84,000 loop iterations, past
    // gallivm's cap, which ends the walks early without a word. The kernel's loop-cut detector
    // turns that into an error naming a pixel; an adapter without the cap (hardware) renders
    // the CPU's image with the CPU's rays.
    let buffers = stacked::stacked_spheres(40_000, 1);
    let request = full(&buffers, 0..1);
    let cpu = cpu_render(&buffers, &request);
    match gpu_render_with(&buffers, &request, budget(), &Progress::new()) {
        Err(message) => {
            assert!(software_adapter(), "{message}");
            assert!(
                message.contains("cut the kernel's loops short at pixel ("),
                "{message}"
            );
        }
        Ok(gpu) => {
            assert_eq!(
                cpu.rays,
                gpu.rays,
                "a silently cut render casts fewer rays (adapter {})",
                adapter_name()
            );
            assert_twins("40,000 stacked spheres", &cpu.film, &gpu.film);
        }
    }
}

/// The adapter's budget with `rays_per_dispatch` rays per dispatch and an accumulation buffer
/// of `accumulation_bytes`.
fn small_budget(rays_per_dispatch: u64, accumulation_bytes: u64) -> Budget {
    Budget {
        rays_per_dispatch,
        accumulation_bytes,
        ..budget()
    }
}

#[test]
fn splitting_work_into_small_dispatches_changes_no_pixel() {
    // 13 x 11 pixels of depth 8 with a budget of 320 rays (20 paths) per dispatch: strips of
    // one row, one sample at a time, versus one dispatch of many samples. The sums are integers,
    // so the films are bit-identical.
    let buffers = plane_scene(13, 11, 6, 3, true);
    let request = full(&buffers, 0..6);
    let small = gpu_render(&buffers, &request, small_budget(320, 1 << 20));
    let large = gpu_render(&buffers, &request, small_budget(1 << 24, 1 << 20));
    assert_eq!(small.film, large.film);
    assert_eq!(
        (small.rays, small.invalid_samples),
        (large.rays, large.invalid_samples)
    );
}

#[test]
fn sample_ranges_and_regions_merge_bit_for_bit_on_the_gpu() {
    // Disjoint sample ranges of four regions merge into the one-shot film exactly: the random
    // numbers are keyed by the absolute sample index, and the sums are integers.
    let buffers = plane_scene(13, 11, 6, 3, true);
    let whole = gpu_film(&buffers, 0..6);
    let mut merged = Film::new(Region::full(13, 11));
    let quadrants = [(0, 0, 5, 4), (5, 0, 8, 4), (0, 4, 5, 7), (5, 4, 8, 7)];
    for (x, y, width, height) in quadrants {
        let region = Region {
            x,
            y,
            width,
            height,
        };
        for samples in [0..1, 1..6] {
            let request = Request {
                samples,
                region,
                features: false,
            };
            let part = gpu_render(&buffers, &request, budget());
            assert_eq!(part.film.region(), region);
            merged.merge(&part.film).unwrap();
        }
    }
    assert_eq!(merged, whole);
}

#[test]
fn one_renderer_renders_many_requests_without_rebuilding() {
    // A renderer made once renders several ranges and regions; its frame buffers grow to the
    // largest band and the results are those of fresh renderers.
    let buffers = plane_scene(13, 11, 6, 5, true);
    let cx = context();
    let mut renderer =
        pollster::block_on(GpuRenderer::new(&cx.gpu, &cx.pipeline, &buffers, budget())).unwrap();
    let small = Request {
        samples: 2..4,
        region: Region {
            x: 3,
            y: 2,
            width: 4,
            height: 3,
        },
        features: false,
    };
    // The frame grows for feature buffers too, and keeps them for the requests after.
    let with_features = Request {
        features: true,
        ..full(&buffers, 0..6)
    };
    for request in [small.clone(), with_features, full(&buffers, 0..6), small] {
        let again = pollster::block_on(renderer.render(&request, &Progress::new())).unwrap();
        let fresh = gpu_render(&buffers, &request, budget());
        assert_eq!(again.film, fresh.film);
        assert_eq!(again.features, fresh.features);
        assert_eq!(again.features.is_some(), request.features);
    }
}

#[test]
fn bands_of_rows_give_the_film_of_one_band() {
    // An accumulation buffer of 4 rows of 13 pixels cuts 11 rows into bands of 4, 4 and 3,
    // rendered pass by pass and added to the host film band by band: the same film, exactly.
    let buffers = plane_scene(13, 11, 5, 21, true);
    let progress = Progress::new();
    let request = full(&buffers, 0..5);
    let four_rows = small_budget(1 << 22, 4 * 13 * 48);
    let banded = gpu_render_with(&buffers, &request, four_rows, &progress).unwrap();
    assert_eq!(banded.film, gpu_film(&buffers, 0..5));
    // Progress counts every path once: 13 x 11 pixels x 5 samples.
    assert_eq!(progress.paths(), 13 * 11 * 5);
    assert!(progress.passes() >= 1);
}

/// Renders `request` while a thread cancels it once `after` passes have finished; the result
/// must stop between passes with every pixel holding the same samples, exactly the film of a
/// complete render of those samples.
fn assert_cancels_between_passes(buffers: &SceneBuffers, request: &Request, budget: Budget) {
    let progress = Progress::new();
    let rendered = std::thread::scope(|scope| {
        scope.spawn(|| {
            while progress.passes() < 2 {
                std::thread::yield_now();
            }
            progress.cancel();
        });
        gpu_render_with(buffers, request, budget, &progress).unwrap()
    });
    assert!(rendered.cancelled, "the render outlived its cancellation");
    let done = rendered
        .film
        .uniform_samples()
        .expect("every pixel holds the same samples");
    assert!(
        done > 0 && done < request.samples.len() as u32,
        "{done} samples"
    );
    let samples = request.samples.start..request.samples.start + done;
    let complete = gpu_render(
        buffers,
        &Request {
            samples,
            ..request.clone()
        },
        budget,
    );
    assert_eq!(rendered.film, complete.film);
}

#[test]
fn a_cancelled_render_keeps_whole_passes_on_one_band_and_on_several() {
    // Passes of one sample (a budget of one sample over the image per dispatch), long enough
    // to be cancelled after the second.
    let buffers = plane_scene(8, 8, 4096, 2, true);
    let request = full(&buffers, 0..4096);
    assert_cancels_between_passes(&buffers, &request, small_budget(64 * 16, 1 << 20));
    // Bands of 2 rows: each pass goes over the four bands before a cancellation is seen.
    let bands = Budget {
        pass_paths: 64,
        ..small_budget(64 * 16, 2 * 8 * 48)
    };
    assert_cancels_between_passes(&buffers, &request, bands);
}

#[test]
fn a_render_cancelled_before_its_first_pass_has_no_samples() {
    let progress = Progress::new();
    progress.cancel();
    let buffers = plane_scene(8, 8, 4, 0, false);
    let rendered = gpu_render_with(&buffers, &full(&buffers, 0..4), budget(), &progress).unwrap();
    assert!(rendered.cancelled);
    assert_eq!(
        (rendered.film.uniform_samples(), rendered.rays),
        (Some(0), 0)
    );
}

#[test]
fn a_request_outside_the_image_is_refused() {
    let buffers = plane_scene(8, 8, 4, 0, false);
    let request = Request {
        samples: 0..1,
        region: Region {
            x: 4,
            y: 0,
            width: 5,
            height: 8,
        },
        features: false,
    };
    let err = gpu_render_with(&buffers, &request, budget(), &Progress::new()).unwrap_err();
    assert!(
        err.starts_with(
            "render: the region 5×8 at (4, 0) is not a non-empty part of the 8×8 image"
        ),
        "{err}"
    );
}

#[test]
fn every_dispatch_of_a_plan_stays_within_budget_and_covers_each_sample_once() {
    // 1000 x 700 pixels, 37 samples, 50 000 paths per dispatch, and bands of 300 rows (so
    // three): every pixel must see samples 0..37 exactly once, in order, pass by pass.
    let budget = 50_000;
    let region = Region::full(1000, 700);
    let plan = Plan::new(region, 0..37, budget, 300 * 1000, 4_000_000).unwrap();
    assert_eq!(
        plan.bands().collect::<Vec<_>>(),
        [(0, 300), (300, 300), (600, 100)]
    );
    assert_eq!(plan.samples_per_pass, 5, "4 M paths over 0.7 M pixels");
    let mut next_sample = vec![0u32; 700];
    for pass in plan.passes() {
        for band in plan.bands() {
            for d in plan.dispatches(band, pass.clone()) {
                assert!(d.paths() <= budget, "{d:?} traces {} paths", d.paths());
                assert_eq!((d.rect_x, d.rect_width), (0, 1000));
                assert!(d.rect_y >= band.0 && d.rect_y + d.rect_height <= band.0 + band.1);
                for row in d.rect_y..d.rect_y + d.rect_height {
                    assert_eq!(
                        next_sample[row as usize], d.first_sample,
                        "row {row} out of order"
                    );
                    next_sample[row as usize] += d.sample_count;
                }
            }
        }
        // A pass ends with every row at the same sample.
        assert!(next_sample.iter().all(|&n| n == pass.end));
    }
    assert!(next_sample.iter().all(|&n| n == 37));
    // A small image gets several samples per dispatch, up to the cap.
    let small = Plan::new(Region::full(16, 16), 0..100, 1 << 18, 1 << 30, 1 << 20).unwrap();
    assert_eq!(small.samples_per_dispatch, MAX_SAMPLES_PER_DISPATCH);
}

#[test]
fn a_row_too_wide_for_the_accumulation_limit_is_a_clear_error() {
    let err = Plan::new(Region::full(1 << 20, 4), 0..1, 1 << 18, 1 << 15, 1 << 20).unwrap_err();
    assert_eq!(
        err.to_string(),
        "gpu: the accumulation buffer needs 50331648 bytes, over this adapter's accumulation \
         size limit of 1572864 bytes; simplify the scene, lower the resolution, or pass \
         --backend cpu"
    );
}

#[test]
fn the_device_binds_the_storage_buffers_textures_and_texture_layers_the_kernel_needs() {
    // An adapter that binds one storage buffer per stage; the kernel needs two.
    let few = wgpu::Limits {
        max_storage_buffers_per_shader_stage: 1,
        ..wgpu::Limits::default()
    };
    let err = device::required_limits(&few).unwrap_err();
    assert_eq!(
        err.to_string(),
        "gpu: unsupported adapter: the adapter binds at most 1 storage buffers per shader stage, \
         the renderer needs 2; pass --backend cpu"
    );
    let bound = SCENE_BINDINGS
        .iter()
        .chain(&FRAME_BINDINGS)
        .filter(|b| b.kind.is_storage())
        .count();
    assert_eq!(device::STORAGE_BUFFERS as usize, bound);
    // The record tables may use every layer the adapter has.
    let many = wgpu::Limits {
        max_texture_array_layers: 2048,
        ..wgpu::Limits::default()
    };
    assert_eq!(
        device::required_limits(&many)
            .unwrap()
            .max_texture_array_layers,
        2048
    );
    // Six storage textures (the record tables) where the adapter binds them, else WebGPU's four.
    let tables = records::TableAccess::STORAGE_TEXTURES;
    for (adapter_has, asked) in [(4, 4), (5, 4), (6, 6), (64, 6)] {
        let limits = wgpu::Limits {
            max_storage_textures_per_shader_stage: adapter_has,
            ..wgpu::Limits::default()
        };
        let required = device::required_limits(&limits).unwrap();
        assert_eq!(required.max_storage_textures_per_shader_stage, asked);
        let access = records::TableAccess::of(&required);
        assert_eq!(access == records::TableAccess::Storage, asked == tables);
    }
    let cx = context();
    let adapter = cx.gpu.info.name.clone();
    let layers = cx.gpu.device.limits().max_texture_array_layers;
    assert!(layers >= 256, "{adapter}: {layers} layers");
}

#[test]
fn a_device_with_webgpu_s_four_storage_textures_reads_the_tables_sampled_to_the_same_film() {
    // The kernel binds its six record tables as read-only storage textures where the device
    // binds six a stage (lavapipe does), and as sampled textures on a device held to WebGPU's
    // default of four. The texels are the same, so the films must be bit-identical, on a scene
    // that reads every table: meshes (nodes, geometry), transforms, emissive triangles (lights).
    let cx = context();
    let limits = cx.gpu.device.limits();
    assert_eq!(
        records::TableAccess::of(&limits),
        records::TableAccess::Storage,
        "{}: {} storage textures a stage",
        adapter_name(),
        limits.max_storage_textures_per_shader_stage
    );
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/mesh_instances.cfg");
    let loaded = raytracer::scene::load_file(std::path::Path::new(path))
        .unwrap_or_else(|err| panic!("{err}"));
    let mut buffers =
        raytracer::layout::flatten(&loaded.scene).unwrap_or_else(|err| panic!("{err}"));
    assert!(
        !buffers.transforms.is_empty() && !buffers.geometry.is_empty() && buffers.lights.len() > 1,
        "mesh_instances.cfg is meant to fill every table"
    );
    buffers.header.width = 24;
    buffers.header.height = 16;
    let request = full(&buffers, 0..4);
    let sampled = pollster::block_on(async {
        let adapter = test_adapter().await;
        let mut four = device::required_limits(&adapter.limits()).unwrap();
        four.max_storage_textures_per_shader_stage = 4;
        let gpu = device::open_with_limits(&adapter, four)
            .await
            .unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(
            records::TableAccess::of(&gpu.device.limits()),
            records::TableAccess::Sampled
        );
        let kernels = pipeline::Kernels::new();
        let mut renderer = GpuRenderer::new(&gpu, &kernels, &buffers, budget())
            .await
            .unwrap_or_else(|err| panic!("{err}"));
        renderer.render(&request, &Progress::new()).await.unwrap()
    });
    let storage = gpu_render(&buffers, &request, budget());
    assert_eq!(sampled.film.counts(), storage.film.counts());
    assert!(sampled.film.sums().iter().any(|s| s[0] > 0), "a lit film");
    assert_eq!(sampled.film, storage.film);
}

#[test]
fn records_past_a_table_s_first_page_render_as_the_cpu_s() {
    // 1449 × 1449 spheres: the primitives table spans three pages of its texture (three sets of
    // four layers), and the image shows spheres of the first two (a kernel that read every
    // record from the first page fails here: 23% of the pixels differ).
    let buffers = grid::sphere_grid(1449);
    let page = records::RECORDS_PER_PAGE as usize;
    assert!(
        buffers.primitives.len() > page,
        "{}",
        buffers.primitives.len()
    );
    let tables = records::tables(&buffers);
    assert_eq!((tables[0].name, tables[0].layers), ("primitives", 12));
    let request = full(&buffers, 0..1);
    let cpu = cpu_render(&buffers, &request);
    let gpu = gpu_render(&buffers, &request, budget());
    assert_twins("1449 x 1449 spheres", &cpu.film, &gpu.film);
    assert_eq!(cpu.rays, gpu.rays, "adapter {}", adapter_name());
}

#[test]
fn a_record_table_over_the_device_s_layers_names_itself_and_its_records() {
    // One geometry record more than the device's layers hold (a page of 2^20 records each),
    // checked from the count before any texel is made.
    let cx = context();
    let limits = cx.gpu.device.limits();
    let most = u64::from(limits.max_texture_array_layers) * u64::from(records::RECORDS_PER_PAGE);
    let err = records::check_table("geometry", most + 1, 1, &limits).unwrap_err();
    assert!(
        matches!(err, GpuError::TableTooLarge { table: "geometry", records, most: m, .. }
            if records == most + 1 && m == most),
        "{err}"
    );
    assert!(records::check_table("geometry", most, 1, &limits).is_ok());
    // Every table of a scene is checked with its own record size: transforms (7 texels) fill
    // the layers in fewer records than geometry (1).
    let transforms =
        u64::from(limits.max_texture_array_layers) / 7 * u64::from(records::RECORDS_PER_PAGE);
    assert!(records::check_table("transforms", transforms + 1, 7, &limits).is_err());
    assert!(records::check_table("transforms", transforms, 7, &limits).is_ok());
}

#[test]
fn no_adapter_says_how_to_install_lavapipe() {
    let message = raytracer::gpu::no_adapter_message(None, &[]);
    assert_eq!(
        message,
        "gpu: no GPU adapter found (none found); for software Vulkan install lavapipe with \
         `apt-get install mesa-vulkan-drivers`, or pass --backend cpu"
    );
    let err = GpuError::NoAdapter {
        requested: Some("radeon".into()),
        found: vec!["llvmpipe (Vulkan)".into()],
    };
    assert_eq!(
        err.to_string(),
        "gpu: no adapter whose name contains \"radeon\" (found: llvmpipe (Vulkan)); for \
         software Vulkan install lavapipe with `apt-get install mesa-vulkan-drivers`, or pass \
         --backend cpu"
    );
}

#[test]
fn auto_prefers_hardware_then_vulkan_and_a_name_selects() {
    let base = context().gpu.info.clone();
    let with = |name: &str, device_type, backend| wgpu::AdapterInfo {
        name: name.into(),
        device_type,
        backend,
        ..base.clone()
    };
    let gl = with("llvmpipe", wgpu::DeviceType::Cpu, wgpu::Backend::Gl);
    let lavapipe = with("llvmpipe", wgpu::DeviceType::Cpu, wgpu::Backend::Vulkan);
    let igpu = with(
        "Intel UHD",
        wgpu::DeviceType::IntegratedGpu,
        wgpu::Backend::Vulkan,
    );
    let dgpu = with(
        "NVIDIA H100",
        wgpu::DeviceType::DiscreteGpu,
        wgpu::Backend::Vulkan,
    );
    let infos = [gl.clone(), lavapipe.clone(), igpu.clone(), dgpu.clone()];
    assert_eq!(adapter::choose_index(&infos, None), Some(3));
    assert_eq!(adapter::choose_index(&infos[..3], None), Some(2));
    assert_eq!(adapter::choose_index(&[gl, lavapipe], None), Some(1));
    assert_eq!(adapter::choose_index(&infos, Some("intel")), Some(2));
    assert_eq!(adapter::choose_index(&infos, Some("LLVMPIPE")), Some(1));
    assert_eq!(adapter::choose_index(&infos, Some("radeon")), None);
    assert!(!adapter::auto_uses_gpu(&infos[1]) || adapter::SOFTWARE_GPU_BEATS_CPU);
    assert!(adapter::auto_uses_gpu(&infos[3]));
}

/// Runs the `raytracer` binary in `dir`.
fn raytracer(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the raytracer binary runs")
}

#[test]
fn the_cli_renders_on_the_gpu_and_a_gpu_error_exits_1_without_an_image() {
    // Make the device exist first, so a missing adapter fails here with the lavapipe message.
    let adapter = adapter_name();
    let dir = tempfile::tempdir().unwrap();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/sphere.cfg");
    let tiny = ["--width", "8", "--height", "8", "--spp", "2"];
    let mut args = vec!["render", scene, "--backend", "gpu", "-v", "-o", "gpu.png"];
    args.extend(tiny);
    let out = raytracer(dir.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains(&format!("gpu: {adapter}")),
        "-v names the adapter: {stderr}"
    );
    assert!(dir.path().join("gpu.png").is_file());

    let mut args = vec![
        "render",
        scene,
        "--backend",
        "gpu",
        "--adapter",
        "no-such-gpu",
    ];
    args.extend(["-o", "none.png"]);
    args.extend(tiny);
    let out = raytracer(dir.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no adapter whose name contains \"no-such-gpu\"")
            && stderr.contains("apt-get install mesa-vulkan-drivers"),
        "{stderr}"
    );
    assert!(!dir.path().join("none.png").exists());
}

#[test]
fn info_lists_the_adapters_marks_the_one_in_use_and_gives_its_limits() {
    let adapter = adapter_name();
    let dir = tempfile::tempdir().unwrap();
    let out = raytracer(dir.path(), &["info"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains(&format!("  * {adapter} (")), "{stdout}");
    assert!(stdout.contains(&format!("in use: {adapter}\n")), "{stdout}");
    let limits = context().gpu.device.limits();
    assert!(
        stdout.contains("max_storage_buffer_binding_size: "),
        "{stdout}"
    );
    // The device is opened with all the adapter's layers, so the two agree.
    let layers = format!(
        "  max_texture_array_layers: {}\n",
        limits.max_texture_array_layers
    );
    assert!(stdout.contains(&layers), "{stdout}");
}

#[test]
fn wgpu_adapter_name_selects_the_adapter_and_an_unknown_one_is_an_error() {
    let adapter = adapter_name();
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_raytracer"))
            .current_dir(dir.path())
            .env("WGPU_ADAPTER_NAME", name)
            .arg("info")
            .output()
            .expect("the raytracer binary runs")
    };
    // The variable is a case-insensitive part of the name, as in wgpu's own helper.
    let out = run(&adapter.to_uppercase());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains(&format!("in use: {adapter}\n")), "{stdout}");
    let out = run("no-such-gpu");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("apt-get install mesa-vulkan-drivers"),
        "{stderr}"
    );
}

#[test]
fn a_headless_machine_prints_nothing_on_stderr_but_our_own_lines() {
    // Without a desktop session (no XDG_RUNTIME_DIR, no display), Mesa's device-selection
    // layer would print "error: XDG_RUNTIME_DIR is invalid or not set" twice per process.
    let adapter = adapter_name();
    let dir = tempfile::tempdir().unwrap();
    let headless = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_raytracer"))
            .current_dir(dir.path())
            .env_remove("XDG_RUNTIME_DIR")
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("NODEVICE_SELECT")
            .args(args)
            .output()
            .expect("the raytracer binary runs")
    };
    let out = headless(&["info"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "",
        "info on {adapter}"
    );
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/sphere.cfg");
    let tiny = ["--width", "8", "--height", "8", "--spp", "1", "-o", "o.png"];
    let out = headless(&[&["render", scene][..], &tiny].concat());
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    // The default backend: the CPU with a note where the only adapter is a software one.
    let expected = if adapter::auto_uses_gpu(&context().gpu.info) {
        String::new()
    } else {
        format!(
            "note: {adapter} is a software adapter, slower than the CPU renderer here; rendering \
             on the CPU (--backend gpu renders on it anyway)\n"
        )
    };
    assert_eq!(stderr, expected);
}

// ---------------------------------------------------------------------------------------------
// Meshes on the GPU twin

#[path = "../tools/models/generate.rs"]
mod generate;

/// The buffers of scene text `text` whose model files are `files` (names relative to it).
fn with_models(text: &str, files: &[(&str, Vec<u8>)]) -> SceneBuffers {
    let mut resolver = raytracer::config::MemoryResolver::new();
    for (name, bytes) in files {
        resolver = resolver.with_bytes(format!("dir/{name}"), bytes.clone());
    }
    let loaded = raytracer::scene::load_str("dir/scene.cfg", text, &resolver)
        .unwrap_or_else(|err| panic!("{err}"));
    flatten(&loaded.scene).unwrap_or_else(|err| panic!("{err}"))
}

#[test]
fn a_closed_icosphere_from_obj_and_gltf_vanishes_in_a_furnace_on_the_gpu() {
    // The GPU twin of tests/mesh.rs's furnace: white Lambertian, mirror and glass icospheres,
    // flat-shaded, near the origin, far from it and tiny, under a sky of 0.7. Every path
    // escapes with throughput 1: the white and mirror meshes, left after one bounce, give the
    // sky in every pixel; the glass, whose paths meet Russian roulette inside, gives the CPU's
    // film, whose samples tests/mesh.rs checks one by one.
    let g = generate::icosphere(2);
    let files = [
        ("ico.obj", generate::to_obj(&g, None).into_bytes()),
        ("ico.gltf", generate::to_gltf(&g, None).into_bytes()),
    ];
    let materials = [
        "{ name = \"Lambertian\"; color = { r = 1.0; g = 1.0; b = 1.0; }; }",
        "{ name = \"Metal\"; color = { r = 1.0; g = 1.0; b = 1.0; }; fuzz = 0.0; }",
        "{ name = \"Dielectric\"; refIdx = 1.5; }",
    ];
    let places = [
        ((0.3f32, -0.2f32, 0.1f32), 1.0f32),
        ((1e4, -3e3, 5e3), 1000.0),
        ((0.5, 0.5, 0.5), 1e-3),
    ];
    // Each file with each material and each place once between them (a Latin square): the CPU
    // furnace covers every combination, this one what the GPU twin could get wrong alone.
    for (f, file) in ["ico.obj", "ico.gltf"].into_iter().enumerate() {
        for (m, material) in materials.into_iter().enumerate() {
            let ((x, y, z), size) = places[(m + f) % 3];
            {
                let text = format!(
                    "camera : {{ resolution = {{ width = 12; height = 12; }}; samples = 4; maxDepth = 64; \
                       fieldOfView = 40.0; look_from = {{ x = {:?}; y = {:?}; z = {:?}; }}; \
                       look_at = {{ x = {x:?}; y = {y:?}; z = {z:?}; }}; up = {{ x = 0; y = 1; z = 0; }}; }};\n\
                     primitives : {{ meshes = ( {{ file = \"{file}\"; shading = \"flat\"; material = {material}; \
                       transform = ( {{ scale = {size:?}; }}, {{ translate = {{ x = {x:?}; y = {y:?}; z = {z:?}; }}; }} ); }} ); }};\n\
                     lights : {{ ambient = 0.7; }};\n",
                    x,
                    y + 0.5 * size,
                    z - 4.0 * size
                );
                let buffers = with_models(&text, &files);
                let rendered = gpu_render(&buffers, &full(&buffers, 0..4), budget());
                let name = format!("{file} {material} at ({x}, {y}, {z}) size {size}");
                assert_eq!((rendered.invalid_samples, rendered.overflows), (0, 0));
                // The sphere fills much of the view: a path that meets it casts a second ray,
                // so a sphere missed everywhere (which a furnace cannot tell) shows here.
                let paths = 12 * 12 * 4;
                assert!(
                    rendered.rays > paths + paths / 4,
                    "{file}: the mesh is not seen"
                );
                if m == 2 {
                    twins(&name, &cpu_film(&buffers, 0..4), &rendered.film)
                        .unwrap_or_else(|e| panic!("{e}"));
                    continue;
                }
                for (i, p) in rendered.film.mean().iter().enumerate() {
                    assert!(
                        p.iter().all(|c| (c - 0.7).abs() < 1e-4),
                        "{name}, pixel {i}: {p:?} on {}",
                        adapter_name()
                    );
                }
            }
        }
    }
}

/// The mean of an image's red channel over its pixels, and its standard error (the pixels
/// see the same point, each the mean of the same number of samples).
fn red_mean(film: &Film) -> (f64, f64) {
    let reds: Vec<f64> = film.mean().iter().map(|p| f64::from(p[0])).collect();
    let n = reds.len() as f64;
    let mean = reds.iter().sum::<f64>() / n;
    let var = reds.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

#[test]
fn an_emissive_mesh_far_from_its_files_origin_lights_as_one_near_it_on_the_gpu() {
    // tests/mesh.rs's check on the GPU twin: a shadow ray toward a point sampled on the light
    // entries of a mesh written 1e5 from its file's origin (placement rounding about 1e-2,
    // `point_err`) must not meet the light's own surface. The far scene's paths differ from
    // the CPU's bit for bit (object-space coordinates of 1e5, where WGSL's divisions round
    // otherwise, move its hits by whole floats), so the GPU's image is compared with the near
    // scene's by their means.
    let floor = "material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; };";
    let render = |offset: f32| {
        let (text, files) = tilted_light::scene(offset, floor);
        let buffers = with_models(&text, &files);
        assert!(
            offset == 0.0 || buffers.lights.iter().all(|l| l.point_err > 1e-3),
            "the far square's entries carry its placement's rounding"
        );
        let rendered = gpu_render(&buffers, &full(&buffers, 0..256), budget());
        red_mean(&rendered.film)
    };
    let (near, far) = (render(0.0), render(1e5));
    let se = (near.1 * near.1 + far.1 * far.1).sqrt();
    assert!(near.0 > 0.05, "the floor is lit: {near:?}");
    assert!(
        (near.0 - far.0).abs() <= 4.0 * se,
        "written near its origin {near:?}, far from it {far:?}, on {}",
        adapter_name()
    );
}

#[test]
fn cpu_and_gpu_agree_on_every_mesh_feature_with_the_same_seed() {
    // Smooth and flat shading, texture coordinates, flipped winding, a mirroring instance, an
    // emissive mesh instanced twice (its triangles in the light table), glass and metal meshes,
    // and analytic shapes among them, in one scene.
    let g = generate::icosphere(1);
    let quad = "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 4/4 3/3 2/2\n";
    let files = [
        ("ico.obj", generate::to_obj(&g, None).into_bytes()),
        ("ico.glb", generate::to_glb(&generate::terrain(6), None)),
        ("quad.obj", quad.as_bytes().to_vec()),
    ];
    let text = "camera : { resolution = { width = 24; height = 24; }; samples = 4; maxDepth = 8; \
          look_from = { x = 0.5; y = 2.5; z = -6.0; }; look_at = { x = 0; y = 0.3; z = 0; }; \
          up = { x = 0; y = 1; z = 0; }; fieldOfView = 45.0; };\n\
        primitives : {\n\
          planes = ( { axis = \"Y\"; position = -1.0; material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } );\n\
          spheres = ( { x = 1.8; y = 0.0; z = 1.0; r = 0.5; material = { name = \"Lambertian\"; color = { r = 0.2; g = 0.6; b = 0.3; }; }; } );\n\
          meshes = (\n\
            { file = \"ico.obj\"; material = { name = \"Lambertian\"; color = { r = 0.8; g = 0.3; b = 0.2; }; }; \
              instances = ( { translate = { x = -1.5; }; }, ( { scale = { x = -1.0; y = 1.0; z = 1.0; }; }, { translate = { x = 0.2; z = 1.5; }; } ) ); },\n\
            { file = \"ico.obj\"; shading = \"flat\"; flipWinding = true; material = { name = \"Dielectric\"; refIdx = 1.5; }; \
              transform = { scale = 0.6; translate = { x = 0.8; y = -0.3; z = -1.2; }; }; },\n\
            { file = \"ico.glb\"; material = { name = \"Metal\"; color = { r = 0.9; g = 0.9; b = 0.8; }; fuzz = 0.2; }; \
              transform = { scale = 0.8; translate = { y = -0.8; z = 2.5; }; }; },\n\
            { file = \"quad.obj\"; flipWinding = true; material = { name = \"diffuseLight\"; color = { r = 4.0; g = 4.0; b = 4.0; }; }; \
              instances = ( { translate = { x = -1.0; y = 3.0; }; }, ( { scale = 0.5; }, { rotate = { z = 30.0; }; }, { translate = { x = 1.5; y = 2.5; }; } ) ); }\n\
          );\n\
        };\n\
        lights : { ambient = 0.1; };\n";
    let buffers = with_models(text, &files);
    assert!(buffers.lights.len() >= 4, "the emissive quads are lights");
    let request = full(&buffers, 0..4);
    let (cpu, gpu) = (
        cpu_render(&buffers, &request),
        gpu_render(&buffers, &request, budget()),
    );
    assert_twins("mesh features", &cpu.film, &gpu.film);
    assert_eq!(cpu.rays, gpu.rays, "both twins cast the same rays");
    for r in [&cpu, &gpu] {
        assert_eq!((r.invalid_samples, r.overflows), (0, 0));
    }
}

/// The pixels of an EXR image as the bits of their 32-bit floats.
fn exr_bits(path: &std::path::Path) -> Vec<u32> {
    let img = image::open(path).unwrap().to_rgb32f();
    img.as_raw().iter().map(|c| c.to_bits()).collect()
}

#[test]
fn gpu_shards_merge_into_the_gpu_one_shot_render_and_mixed_backends_are_noted() {
    let _ = adapter_name();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/example.cfg");
    let base = [
        "render", scene, "--width", "16", "--height", "12", "--spp", "6",
    ];
    let run = |more: &[&str]| {
        let out = raytracer(d, &[&base[..], more].concat());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    run(&["--backend", "gpu", "-o", "one.exr"]);
    run(&["--backend", "gpu", "--shard", "0/2", "-o", "s0.exr"]);
    run(&["--backend", "gpu", "--shard", "1/2", "-o", "s1.exr"]);
    let merge = raytracer(d, &["merge", "s0.exr", "s1.exr", "-o", "m.exr"]);
    assert!(
        merge.status.success(),
        "{}",
        String::from_utf8_lossy(&merge.stderr)
    );
    assert_eq!(exr_bits(&d.join("m.exr")), exr_bits(&d.join("one.exr")));
    // A CPU shard in a GPU render merges (the image is correct), with a note that it is then
    // the one-shot render of neither backend bit for bit.
    run(&["--backend", "cpu", "--shard", "0/2", "-o", "c0.exr"]);
    let mixed = raytracer(d, &["merge", "c0.exr", "s1.exr", "-o", "x.exr"]);
    let stderr = String::from_utf8_lossy(&mixed.stderr);
    assert!(mixed.status.success(), "{stderr}");
    let note = format!(
        "note: the parts were rendered on CPU and GPU {}: ",
        adapter_name()
    );
    assert!(stderr.contains(&note), "{stderr}");
}

#[test]
fn each_scene_s_own_kernel_renders_the_universal_kernel_s_film_bit_for_bit() {
    // The flags leave out only code the scene cannot reach, and the stack is the one both
    // twins walk with: every canonical scene gives the same integers through its own variant
    // as through every flag on. And the cache makes one pipeline per variant: the scenes are
    // fewer variants than files, and a second renderer of a scene makes none.
    use raytracer::layout::variant::Variant;
    let cx = context();
    let kernels = pipeline::Kernels::new();
    let mut variants = std::collections::HashSet::new();
    let mut failures = Vec::new();
    for (name, buffers) in canonical_scenes() {
        let own = Variant::of(&buffers);
        variants.insert(own);
        let request = full(&buffers, 0..2);
        let render = |p: &pipeline::RenderPipeline| {
            let mut r =
                pollster::block_on(GpuRenderer::with_pipeline(&cx.gpu, p, &buffers, budget()))
                    .unwrap_or_else(|err| panic!("{name}: {err}"));
            pollster::block_on(r.render(&request, &Progress::new())).unwrap()
        };
        let all = Variant::ALL.with_stack(own.stack);
        let universal = pollster::block_on(kernels.get(&cx.gpu.device, &all)).unwrap();
        let specialised = pollster::block_on(kernels.get(&cx.gpu.device, &own)).unwrap();
        let (u, s) = (render(&universal), render(&specialised));
        if (u.film != s.film) || (u.rays, u.overflows) != (s.rays, s.overflows) {
            failures.push(name.clone());
        }
        let made = kernels.len();
        let again = pollster::block_on(GpuRenderer::new(&cx.gpu, &kernels, &buffers, budget()));
        assert!(again.is_ok(), "{name}");
        assert_eq!(
            kernels.len(),
            made,
            "{name}: a second renderer reuses the kernel"
        );
        // A kernel that leaves out what the scene uses is refused, never run.
        if own.flags != 0 {
            let lacking = Variant { flags: 0, ..own };
            let p = pollster::block_on(kernels.get(&cx.gpu.device, &lacking)).unwrap();
            assert!(pollster::block_on(GpuRenderer::with_pipeline(
                &cx.gpu,
                &p,
                &buffers,
                budget()
            ))
            .is_err());
        }
    }
    assert!(
        failures.is_empty(),
        "specialised films differ: {failures:?}"
    );
    assert!(
        variants.len() > 3,
        "the scenes span several variants: {}",
        variants.len()
    );
}

/// `scenes/sky.cfg` (the generated sky with its sun, turned 30°, over a floor with a
/// Lambertian, a mirror and a glass sphere) at `size` pixels square and `samples` samples.
fn sky_cfg(size: u32, samples: u32, seed: u32) -> SceneBuffers {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/sky.cfg");
    let loaded = raytracer::scene::load_file(std::path::Path::new(path))
        .unwrap_or_else(|err| panic!("{err}"));
    let mut buffers = raytracer::layout::flatten(&loaded.scene).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(buffers.header.env_width, 128);
    assert_eq!(
        buffers.lights[buffers.header.env_light as usize].kind,
        LIGHT_ENVIRONMENT
    );
    buffers.header.width = size;
    buffers.header.height = size;
    buffers.header.samples = samples;
    buffers.header.seed = seed;
    buffers
}

#[test]
fn cpu_and_gpu_agree_on_an_environment_light_with_the_same_seed() {
    // The texel lookups are binary searches over stored edges on both twins (no atan2 or acos,
    // whose rounding differs between devices), so the environment keeps the twins' tolerance:
    // the sky seen directly, in the mirror and through the glass, and sampled with MIS.
    let buffers = sky_cfg(32, 16, 3);
    let request = full(&buffers, 0..16);
    let (cpu, gpu) = (
        cpu_render(&buffers, &request),
        gpu_render(&buffers, &request, budget()),
    );
    assert_twins("sky.cfg", &cpu.film, &gpu.film);
    assert_eq!((cpu.invalid_samples, gpu.invalid_samples), (0, 0));
    // The same paths, the same rays: exactly on lavapipe, within 0.5% elsewhere.
    let slack = if exact_adapter() { 0.0 } else { 0.005 };
    assert!(
        cpu.rays.abs_diff(gpu.rays) as f64 <= slack * cpu.rays as f64,
        "rays CPU {}, GPU {}",
        cpu.rays,
        gpu.rays
    );
}

#[test]
fn cpu_and_gpu_are_statistically_equal_under_an_environment_light() {
    assert_unbiased("sky.cfg", 64, |seed| sky_cfg(32, 64, seed));
}

#[test]
fn a_submission_s_device_time_comes_from_its_timestamps_within_its_wall_time() {
    // `device::open` asks for timestamp queries whenever the adapter has them; the tests'
    // adapter (lavapipe, or a hardware GPU) has them, so the timer exists. A pass that spins for
    // a while is then timed by its own two timestamps: more than nothing, no more than the host
    // waited for it.
    let gpu = &context().gpu;
    let timer = PassTimer::new(&gpu.device, &gpu.queue).unwrap_or_else(|| {
        panic!(
            "no timestamp queries on the device of {}: device::open did not ask for them, or \
             the adapter lacks them",
            adapter_name()
        )
    });
    let module = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("spin"),
            source: wgpu::ShaderSource::Wgsl(
                "@group(0) @binding(0) var<storage, read_write> out: array<u32>;
             @compute @workgroup_size(64) fn spin(@builtin(global_invocation_id) id: vec3<u32>) {
                 var x = id.x;
                 for (var i = 0u; i < 20000u; i++) { x = x * 1664525u + 1013904223u; }
                 out[id.x] = x;
             }"
                .into(),
            ),
        });
    let pipeline = gpu
        .device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("spin"),
            layout: None,
            module: &module,
            entry_point: Some("spin"),
            compilation_options: Default::default(),
            cache: None,
        });
    let out = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("spin"),
        size: 4 * 64 * 64,
        usage: wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("spin"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: out.as_entire_binding(),
        }],
    });
    for slot in 0..SUBMISSIONS_IN_FLIGHT {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("spin"),
                timestamp_writes: Some(timer.writes(slot)),
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups(64, 1, 1);
        }
        timer.resolve(&mut encoder, slot);
        let start = std::time::Instant::now();
        let index = gpu.queue.submit([encoder.finish()]);
        let timed = timer
            .read(&gpu.device, index, slot)
            .expect("timestamps read back");
        let wall = start.elapsed();
        assert!(
            timed > std::time::Duration::ZERO && timed <= wall,
            "slot {slot}: device {timed:?}, wall {wall:?}"
        );
    }
}
