//! The environment light against closed forms, on the CPU twin (tests/gpu.rs holds it to the
//! GPU's): a constant map is `ambient`; a horizontal floor under a map of one bright region
//! receives the region's exact irradiance at every scale and distance from the origin, with
//! MIS and with BSDF sampling alone; a white sphere under a two-level sky shows the
//! irradiance of each normal; the sampling tables' density integrates to one, matches the
//! drawn directions' histogram and Mitsuba's direction ↔ texel mapping; and a bad image file
//! is an error at its `file` key.

#[path = "../tools/sky/generate.rs"]
mod sky;

use glam::Vec3;
use image::{DynamicImage, ImageBuffer, ImageFormat};
use raytracer::config::MemoryResolver;
use raytracer::cpu::environment::{environment_lookup, sample_environment};
use raytracer::cpu::integrator::trace_sample;
use raytracer::layout::{flatten, SceneBuffers, LIGHT_ENVIRONMENT};
use raytracer::scene::{self, EnvironmentImage, Scene};
use std::f64::consts::PI;
use std::io::Cursor;
use std::sync::Arc;

/// A Radiance HDR file of `w × h` texels of `value` (values exact in RGBE: powers of two
/// times 8-bit mantissas).
fn hdr(w: u32, h: u32, value: f32) -> Vec<u8> {
    let pixels = vec![image::Rgb([value; 3]); (w * h) as usize];
    let mut bytes = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut bytes)
        .encode(&pixels, w as usize, h as usize)
        .unwrap();
    bytes
}

/// The scene `text` (named `test.cfg`) with the files `files` beside it.
fn load(text: &str, files: &[(&str, Vec<u8>)]) -> Result<Scene, String> {
    let resolver = files
        .iter()
        .fold(MemoryResolver::new(), |r, (name, bytes)| {
            r.with_bytes(*name, bytes.clone())
        });
    scene::load_str("test.cfg", text, &resolver)
        .map(|l| l.scene)
        .map_err(|e| e.to_string())
}

/// A camera at `from` looking at `at`, `size` pixels square, `spp` samples.
fn camera(from: Vec3, at: Vec3, up: Vec3, fov: f32, size: u32, spp: u32) -> String {
    format!(
        "camera : {{ resolution = {{ width = {size}; height = {size}; }}; samples = {spp}; \
         maxDepth = 8; look_from = {{ x = {}; y = {}; z = {}; }}; \
         look_at = {{ x = {}; y = {}; z = {}; }}; up = {{ x = {}; y = {}; z = {}; }}; \
         fieldOfView = {fov}; }};\n",
        from.x, from.y, from.z, at.x, at.y, at.z, up.x, up.y, up.z
    )
}

/// A scene of `primitives` under an environment `env.hdr` (replaced by `image`) turned by
/// `rotate` degrees.
fn with_environment(cam: &str, primitives: &str, image: EnvironmentImage, rotate: f32) -> Scene {
    let text = format!(
        "{cam}primitives : {{ {primitives} }};\n\
         lights : {{ environment = {{ file = \"env.hdr\"; rotate = {rotate}; }}; }};\n"
    );
    let mut scene = load(&text, &[("env.hdr", hdr(2, 1, 1.0))]).unwrap();
    scene.lights.environment.as_mut().unwrap().image = Arc::new(image);
    scene
}

/// A `w × h` map of the radiance `f(column, row)`.
fn map(w: u32, h: u32, f: impl Fn(u32, u32) -> Vec3) -> EnvironmentImage {
    let texels = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| f(x, y));
    EnvironmentImage {
        width: w,
        height: h,
        texels: texels.collect(),
    }
}

/// Mean and standard error of the mean of each channel over every sample of the pixels that
/// `keep` keeps (all when None).
fn stats(buffers: &SceneBuffers, keep: Option<&dyn Fn(u32, u32) -> bool>) -> [(f64, f64); 3] {
    let h = &buffers.header;
    let mut values: [Vec<f64>; 3] = Default::default();
    for py in 0..h.height {
        for px in 0..h.width {
            if keep.is_some_and(|k| !k(px, py)) {
                continue;
            }
            for s in 0..h.samples {
                let r = trace_sample(buffers, px, py, s).radiance;
                assert!(r.is_finite() && r.min_element() >= 0.0, "radiance {r}");
                for c in 0..3 {
                    values[c].push(f64::from(r[c]));
                }
            }
        }
    }
    values.map(|v| {
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        (mean, (var / n).sqrt())
    })
}

/// Asserts `mean` agrees with `expected` within `k` standard errors plus a relative `slack`.
fn assert_close(what: &str, (mean, se): (f64, f64), expected: f64, k: f64, slack: f64) {
    let bound = k * se + slack * expected.abs();
    // Printed on success too (shown with --nocapture): the measures behind the tolerances.
    eprintln!(
        "{what}: mean {mean:.6} ± {se:.2e}, expected {expected:.6}, off by {:+.2e} relative",
        (mean - expected) / expected
    );
    assert!(
        (mean - expected).abs() <= bound,
        "{what}: mean {mean} ± {se} (standard error), expected {expected}, allowed {bound}"
    );
}

const GREY_FLOOR: &str = "planes = ( { axis = \"Y\"; position = 0.0; material = { \
     name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } );";

#[test]
fn a_constant_environment_renders_as_ambient_of_the_same_value() {
    // A Lambertian sphere (albedo 0.8) in a uniform 0.6: the sky is 0.6 exactly, the sphere,
    // which sees only the sky, 0.8 × 0.6 in mean, whether the sky is `ambient` (reached by
    // BSDF sampling alone) or a constant map (sampled by its table, with MIS).
    let cam = camera(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 30.0, 24, 64);
    let sphere = "spheres = ( { x = 0.0; y = 0.0; z = 0.0; r = 1.0; material = { \
                  name = \"Lambertian\"; color = { r = 0.8; g = 0.8; b = 0.8; }; }; } );";
    let env = flatten(&with_environment(
        &cam,
        sphere,
        map(16, 8, |_, _| Vec3::splat(0.6)),
        20.0,
    ))
    .unwrap();
    let text = format!("{cam}primitives : {{ {sphere} }};\nlights : {{ ambient = 0.6; }};\n");
    let ambient = flatten(&load(&text, &[]).unwrap()).unwrap();
    assert_eq!(env.header.light_count, 1);
    assert_eq!(env.lights[0].kind, LIGHT_ENVIRONMENT);
    let on_sphere = |px: u32, py: u32| {
        // The sphere's disc spans a radius of 24 / (2 tan 15°) / √24 ≈ 9.16 pixels.
        let (x, y) = (px as f32 + 0.5 - 12.0, py as f32 + 0.5 - 12.0);
        (x * x + y * y).sqrt() < 8.0
    };
    let in_sky = |px: u32, py: u32| {
        let (x, y) = (px as f32 + 0.5 - 12.0, py as f32 + 0.5 - 12.0);
        (x * x + y * y).sqrt() > 10.5
    };
    for (name, buffers) in [("environment", &env), ("ambient", &ambient)] {
        let sphere_stats = stats(buffers, Some(&on_sphere));
        let sky_stats = stats(buffers, Some(&in_sky));
        for c in 0..3 {
            assert_close(name, sphere_stats[c], 0.48, 4.0, 1e-6);
            assert_eq!(sky_stats[c].1, 0.0, "{name}: the sky is exact");
            assert!(
                (sky_stats[c].0 - 0.6).abs() < 1e-6,
                "{name}: {:?}",
                sky_stats[c]
            );
        }
    }
    // The same mean, sample for sample of the same pixels.
    let (a, b) = (stats(&env, None), stats(&ambient, None));
    for c in 0..3 {
        let joint = (a[c].1 * a[c].1 + b[c].1 * b[c].1).sqrt();
        assert!((a[c].0 - b[c].0).abs() <= 4.0 * joint, "{a:?} vs {b:?}");
    }
}

/// The map of the irradiance test: a dim 0.1 everywhere but a bright block of radiance
/// (4, 2, 1) over rows 3..5 and columns 8..12 of 32 × 16 texels (above the horizon).
fn bright_block() -> EnvironmentImage {
    map(32, 16, |x, y| {
        if (3..5).contains(&y) && (8..12).contains(&x) {
            Vec3::new(4.0, 2.0, 1.0)
        } else {
            Vec3::splat(0.1)
        }
    })
}

/// The irradiance of `bright_block` on an upward-facing surface, per channel: π × 0.1 from
/// the dim upper hemisphere, plus (B - 0.1) Δφ (sin²θ₁ - sin²θ₀) / 2 from the block.
fn bright_block_irradiance() -> [f64; 3] {
    let (t0, t1) = (3.0 * PI / 16.0, 5.0 * PI / 16.0);
    let dphi = 4.0 * 2.0 * PI / 32.0;
    let block = dphi * (t1.sin().powi(2) - t0.sin().powi(2)) / 2.0;
    [4.0, 2.0, 1.0].map(|b| PI * 0.1 + (b - 0.1) * block)
}

/// A floor (albedo 0.5) at height `c.y` seen from `height` above `c`, under `bright_block`.
fn floor_scene(c: Vec3, height: f32, rotate: f32, spp: u32) -> Scene {
    let cam = camera(c + Vec3::Y * height, c, Vec3::Z, 60.0, 8, spp);
    let floor = GREY_FLOOR.replace("position = 0.0", &format!("position = {}", c.y));
    with_environment(&cam, &floor, bright_block(), rotate)
}

/// The buffers with the environment out of the light choice: no next-event estimation, and
/// escaping rays weighted 1 (its pmf 0).
fn bsdf_only(mut buffers: SceneBuffers) -> SceneBuffers {
    buffers.header.light_count = 0;
    for l in &mut buffers.lights {
        l.pmf = 0.0;
    }
    buffers
}

#[test]
fn a_floor_under_one_bright_region_receives_its_exact_irradiance_at_every_scale() {
    // Every floor pixel is 0.5 / π × E: the floor sees only the upper hemisphere, whatever the
    // map's rotation about the vertical. Near and far from the origin, from 1e-3 to 1e5 above.
    let e = bright_block_irradiance();
    for (c, height, rotate) in [
        (Vec3::ZERO, 1.0, 0.0),
        (Vec3::new(0.3, -0.2, 0.1), 1e-3, 77.0),
        (Vec3::new(3e4, 0.0, -2e4), 1e3, -30.0),
        (Vec3::new(-2e4, 5e3, 1e4), 1e5, 200.0),
    ] {
        let buffers = flatten(&floor_scene(c, height, rotate, 256)).unwrap();
        let s = stats(&buffers, None);
        for ch in 0..3 {
            let what = format!("floor at {c} seen from {height}, rotate {rotate}, channel {ch}");
            // Observed within 0.8 standard errors (0.4%) at every scale, with nearly the same
            // means at each; the relative slack 1e-4 is for the tables' f32 rounding.
            assert_close(&what, s[ch], 0.5 / PI * e[ch], 4.0, 1e-4);
        }
    }
}

#[test]
fn mis_and_bsdf_sampling_alone_agree_on_the_floor() {
    // Both estimators are unbiased for the same integral: MIS weights that did not sum to one
    // over light and BSDF sampling would shift the first. Light sampling finds the small
    // bright block far more often, so MIS is the less noisy.
    let e = bright_block_irradiance();
    let with_mis = flatten(&floor_scene(Vec3::ZERO, 1.0, 45.0, 512)).unwrap();
    let alone = bsdf_only(with_mis.clone());
    let (a, b) = (stats(&with_mis, None), stats(&alone, None));
    for ch in 0..3 {
        let expected = 0.5 / PI * e[ch];
        assert_close("NEE + MIS", a[ch], expected, 4.0, 1e-4);
        assert_close("BSDF alone", b[ch], expected, 4.0, 1e-4);
        let joint = (a[ch].1 * a[ch].1 + b[ch].1 * b[ch].1).sqrt();
        assert!((a[ch].0 - b[ch].0).abs() <= 4.0 * joint, "{a:?} vs {b:?}");
        assert!(a[ch].1 < b[ch].1, "MIS {:?} vs BSDF {:?}", a[ch], b[ch]);
    }
}

#[test]
fn a_white_sphere_under_a_two_level_sky_shows_each_normals_irradiance() {
    // A white Lambertian sphere under a sky of 1 above the horizon and 0.25 below reflects,
    // at a normal of up component n_y, (1 + n_y) / 2 + 0.25 (1 - n_y) / 2 (the irradiance of
    // two hemispheres on a tilted surface, over π). Seen from far above (nearly orthographic),
    // a pixel at (x, y) of the disc has n_y = √(1 - x² - y²): the expected value of each
    // interior pixel is that averaged over the pixel's footprint.
    let size = 24u32;
    let (r, d) = (1.0f32, 1000.0f32);
    // The disc fills 0.9 of the image's half-height.
    let fov = 2.0 * (r / 0.9 / d).atan().to_degrees();
    let cam = camera(Vec3::Y * d, Vec3::ZERO, Vec3::Z, fov, size, 64);
    let sphere = "spheres = ( { x = 0.0; y = 0.0; z = 0.0; r = 1.0; material = { \
                  name = \"Lambertian\"; color = { r = 1.0; g = 1.0; b = 1.0; }; }; } );";
    let sky = map(16, 8, |_, y| Vec3::splat(if y < 4 { 1.0 } else { 0.25 }));
    let buffers = flatten(&with_environment(&cam, sphere, sky, 0.0)).unwrap();
    // Image coordinates in units of the sphere's radius.
    let half = size as f64 / 2.0;
    let scale = 1.0 / 0.9 / half;
    let ny = |x: f64, y: f64| (1.0 - x * x - y * y).max(0.0).sqrt();
    let interior = |px: u32, py: u32| {
        let (x, y) = (
            (px as f64 + 0.5 - half) * scale,
            (py as f64 + 0.5 - half) * scale,
        );
        (x * x + y * y).sqrt() < 0.75
    };
    let expected_pixel = |px: u32, py: u32| {
        let mut sum = 0.0;
        for i in 0..16 {
            for j in 0..16 {
                let x = (px as f64 + (i as f64 + 0.5) / 16.0 - half) * scale;
                let y = (py as f64 + (j as f64 + 0.5) / 16.0 - half) * scale;
                let n = ny(x, y);
                sum += (1.0 + n) / 2.0 + 0.25 * (1.0 - n) / 2.0;
            }
        }
        sum / 256.0
    };
    let (mut expected, mut count) = (0.0, 0);
    for py in 0..size {
        for px in 0..size {
            if interior(px, py) {
                expected += expected_pixel(px, py);
                count += 1;
            }
        }
    }
    expected /= count as f64;
    let s = stats(&buffers, Some(&interior));
    // The camera's perspective tilts the normals by about r / d = 1e-3.
    assert_close("white sphere", s[0], expected, 4.0, 2e-3);
    // And the sky, seen beside it from above, is the lower hemisphere's 0.25 exactly.
    let corner = stats(&buffers, Some(&|px, py| px == 0 && py == 0));
    assert!(
        (corner[0].0 - 0.25).abs() < 1e-6 && corner[0].1 == 0.0,
        "{corner:?}"
    );
}

/// The generated sky at 32 × 16 turned by 40°: a map with a sun, for the table's tests.
fn sky_buffers() -> SceneBuffers {
    let image = map(32, 16, |x, y| {
        Vec3::from(sky::radiance(sky::texel_direction(x, y, 32, 16)))
    });
    let cam = camera(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 30.0, 4, 1);
    flatten(&with_environment(&cam, "", image, 40.0)).unwrap()
}

/// The map texel (column, row) of a world direction by Mitsuba's formulas in f64: the
/// direction turned by -40° about +Y, u = atan2(x, -z) / 2π, v = acos(y) / π.
fn mitsuba_texel(d: Vec3, rotate_degrees: f64, w: u32, h: u32) -> (u32, u32) {
    let (s, c) = rotate_degrees.to_radians().sin_cos();
    let d = d.as_dvec3().normalize();
    let (x, y, z) = (c * d.x - s * d.z, d.y, s * d.x + c * d.z);
    let u = x.atan2(-z).rem_euclid(2.0 * PI) / (2.0 * PI);
    let v = y.clamp(-1.0, 1.0).acos() / PI;
    (
        ((u * w as f64) as u32).min(w - 1),
        ((v * h as f64) as u32).min(h - 1),
    )
}

#[test]
fn the_tables_density_integrates_to_one_and_matches_the_drawn_directions() {
    let buffers = sky_buffers();
    let (w, h) = (32u32, 16u32);
    let light = buffers.lights[buffers.header.env_light as usize];
    assert_eq!(light.pmf, 1.0);
    // ∫ pdf dω over the sphere, by the midpoint rule on a grid much finer than the texels.
    let (gt, gp) = (1024, 2048);
    let mut integral = 0.0;
    for i in 0..gt {
        let theta = PI * (i as f64 + 0.5) / gt as f64;
        for j in 0..gp {
            let phi = 2.0 * PI * (j as f64 + 0.5) / gp as f64;
            let d = Vec3::new(
                (theta.sin() * phi.cos()) as f32,
                theta.cos() as f32,
                (theta.sin() * phi.sin()) as f32,
            );
            let pdf = environment_lookup(&buffers, d).pdf as f64;
            integral += pdf * theta.sin() * (PI / gt as f64) * (2.0 * PI / gp as f64);
        }
    }
    // The grid's cells straddling texel edges give the rule an error of about 1e-4.
    assert!((integral - 1.0).abs() < 5e-4, "∫ pdf dω = {integral}");

    // Directions drawn on a stratified grid of (u, v): per texel, the count against N × the
    // texel's probability (luminance × solid angle / total, in f64 from the image); the texel
    // each falls in by Mitsuba's formulas; the density it carries is the lookup's.
    let n = 512u32;
    let mut counts = vec![0u32; (w * h) as usize];
    let mut pdf_mismatch = 0;
    let tex = &buffers.environment;
    for i in 0..n {
        for j in 0..n {
            let (u, v) = ((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
            let (wi, radiance, pdf) = sample_environment(&buffers, &light, u, v).unwrap();
            let (x, y) = mitsuba_texel(wi, 40.0, w, h);
            counts[(y * w + x) as usize] += 1;
            let texel = tex.load(x, y);
            let looked = environment_lookup(&buffers, wi);
            if looked.pdf != pdf || Vec3::new(texel[0], texel[1], texel[2]) != radiance {
                pdf_mismatch += 1;
            }
        }
    }
    let total_samples = f64::from(n * n);
    // Only directions within rounding of a texel edge may land beside their texel.
    assert!(
        pdf_mismatch <= 8,
        "{pdf_mismatch} samples outside their texel"
    );
    let lum = |c: Vec3| 0.2126 * c.x as f64 + 0.7152 * c.y as f64 + 0.0722 * c.z as f64;
    let image = map(32, 16, |x, y| {
        Vec3::from(sky::radiance(sky::texel_direction(x, y, 32, 16)))
    });
    let solid = |y: u32| {
        2.0 * PI / w as f64
            * ((PI * y as f64 / h as f64).cos() - (PI * (y + 1) as f64 / h as f64).cos())
    };
    let weights: Vec<f64> = (0..w * h)
        .map(|i| lum(image.texels[i as usize]) * solid(i / w))
        .collect();
    let sum: f64 = weights.iter().sum();
    let row_sum = |y: u32| {
        weights[(y * w) as usize..((y + 1) * w) as usize]
            .iter()
            .sum::<f64>()
    };
    for (i, (&count, weight)) in counts.iter().zip(&weights).enumerate() {
        let expected = total_samples * weight / sum;
        // A stratified draw is exact but for the strata cut by the texel's edges: in u, those
        // of the row's CDF step (n × its row probability), in v those of its column's step
        // (n × its conditional probability), and one at each corner.
        let row = row_sum(i as u32 / w);
        let bound = n as f64 * (row / sum + weight / row) + 4.0;
        assert!(
            (f64::from(count) - expected).abs() <= bound,
            "texel {i}: {count} draws, expected {expected} ± {bound}"
        );
    }
}

#[test]
fn directions_find_their_texels_by_mitsubas_mapping_under_rotation() {
    // Each texel's centre direction, by Mitsuba's formulas (turned by the map's rotation),
    // looks up that texel's radiance; here every texel is distinct.
    let (w, h) = (24u32, 12u32);
    let image = map(w, h, |x, y| Vec3::new(1.0 + x as f32, 1.0 + y as f32, 0.5));
    for rotate in [0.0f32, 90.0, -135.0] {
        let cam = camera(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 30.0, 4, 1);
        let buffers = flatten(&with_environment(&cam, "", image.clone(), rotate)).unwrap();
        for y in 0..h {
            for x in 0..w {
                let [dx, dy, dz] = sky::texel_direction(x, y, w, h);
                let (s, c) = f64::from(rotate).to_radians().sin_cos();
                let world = Vec3::new(
                    (c * dx + s * dz) as f32,
                    dy as f32,
                    (-s * dx + c * dz) as f32,
                );
                let got = environment_lookup(&buffers, world).radiance;
                assert_eq!(got, image.texel(x, y), "texel ({x}, {y}), rotate {rotate}");
            }
        }
    }
}

#[test]
fn scenes_sky_hdr_is_what_the_generator_writes() {
    let (w, h) = sky::SKY_SIZE;
    let committed = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/sky.hdr"))
        .expect("scenes/sky.hdr: run `cargo run --example sky`");
    assert!(
        committed == sky::sky_hdr(w, h),
        "scenes/sky.hdr differs: run `cargo run --example sky`"
    );
    assert!(committed.len() <= 100_000, "{} bytes", committed.len());
}

/// An image file of `image` in `format`.
fn encoded(image: DynamicImage, format: ImageFormat) -> Vec<u8> {
    let mut bytes = Cursor::new(Vec::new());
    image.write_to(&mut bytes, format).unwrap();
    bytes.into_inner()
}

const ENV_SCENE: &str = "camera : { look_from = { x = 0; y = 0; z = -5; }; \
    look_at = { x = 0; y = 0; z = 0; }; up = { x = 0; y = 1; z = 0; }; };\n\
    lights : {\n  environment = { file = \"sky.img\"; intensity = 2.0; };\n};\n";

#[test]
fn png_texels_are_decoded_from_srgb_and_scaled_by_intensity() {
    let png = encoded(
        DynamicImage::ImageRgb8(
            ImageBuffer::from_raw(2, 1, vec![128, 0, 255, 188, 188, 188]).unwrap(),
        ),
        ImageFormat::Png,
    );
    let scene = load(ENV_SCENE, &[("sky.img", png)]).unwrap();
    let env = scene.lights.environment.unwrap();
    let t = env.image.texel(0, 0);
    assert!(
        (t.x - 0.215_860_5).abs() < 1e-6 && t.y == 0.0 && t.z == 1.0,
        "{t}"
    );
    assert!((env.image.texel(1, 0).x - 0.502_886).abs() < 1e-5);
    assert_eq!(env.intensity, Vec3::splat(2.0));
}

#[test]
fn a_bad_environment_file_is_an_error_at_its_file_key() {
    let exr = |value: f32| {
        encoded(
            DynamicImage::ImageRgb32F(
                ImageBuffer::from_raw(
                    2,
                    2,
                    vec![0.5, 0.5, 0.5, 1.0, value, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
                )
                .unwrap(),
            ),
            ImageFormat::OpenExr,
        )
    };
    let huge = encoded(
        DynamicImage::ImageLuma8(ImageBuffer::new(8193, 1)),
        ImageFormat::Png,
    );
    let mut truncated = hdr(64, 32, 1.0);
    truncated.truncate(truncated.len() / 2);
    let cases: [(&str, Option<Vec<u8>>, &str); 6] = [
        ("missing", None, "no such file"),
        (
            "broken",
            Some(b"not an image at all".to_vec()),
            "format could not be determined",
        ),
        ("truncated", Some(truncated), ""),
        (
            "huge",
            Some(huge),
            "8193x1 texels; an environment image is at least 1x1 and at most 8192x4096",
        ),
        (
            "non-finite",
            Some(exr(f32::INFINITY)),
            "texel (1, 0) (column, row from the top) is (1, inf, 1)",
        ),
        (
            "negative",
            Some(exr(-0.25)),
            "texel (1, 0) (column, row from the top) is (1, -0.25, 1)",
        ),
    ];
    for (what, file, note) in cases {
        let files: Vec<(&str, Vec<u8>)> = file.into_iter().map(|f| ("sky.img", f)).collect();
        let err = load(ENV_SCENE, &files).expect_err(what);
        assert!(
            err.contains("error: cannot load the environment image `sky.img`"),
            "{what}: {err}"
        );
        // The `file` value: line 3, column 26.
        assert!(err.contains("test.cfg:3:26"), "{what}: {err}");
        assert!(err.contains(note), "{what}: {err}");
    }
}

#[test]
fn environment_keys_are_checked() {
    let bad = ENV_SCENE.replace("intensity = 2.0;", "intensity = -1.0; rotation = 3.0;");
    let err = load(&bad, &[("sky.img", hdr(2, 1, 1.0))]).unwrap_err();
    assert!(err.contains("`intensity` must"), "{err}");
    assert!(err.contains("rotation"), "{err}");
    assert!(err.contains("test.cfg:3:"), "{err}");
    let no_file = ENV_SCENE.replace("file = \"sky.img\";", "");
    let err = load(&no_file, &[]).unwrap_err();
    assert!(
        err.contains("`environment` light is missing `file`"),
        "{err}"
    );
}
