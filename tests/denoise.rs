//! The denoiser's proof on rendered scenes (feature `denoise`): a 16-sample render denoised
//! with its own feature buffers comes much closer to a converged render of the same scene by the
//! same CPU renderer than the raw 16-sample image does, and keeps its energy; and a binary built
//! with the feature runs without the library, failing `--denoise` alone with a clear message.

use raytracer::config::MemoryResolver;
use raytracer::denoise::{Denoiser, Input};
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::render::{CpuRenderer, Progress, Request};
use raytracer::scene;
use std::path::Path;
use std::process::Command;

/// Mean radiance and feature means of samples `0..spp`.
fn render(b: &SceneBuffers, spp: u32) -> (Vec<[f32; 3]>, raytracer::film::features::FeatureImages) {
    let request = Request {
        samples: 0..spp,
        features: true,
        ..Request::full(&b.header)
    };
    let renderer = CpuRenderer::new(b.clone(), None).unwrap();
    let r = renderer.render(&request, &Progress::new()).unwrap();
    let features = r.features.unwrap().means(r.film.counts());
    (r.film.mean(), features)
}

fn mse(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    let sum: f64 = a
        .iter()
        .zip(b)
        .flat_map(|(p, q)| (0..3).map(move |c| (f64::from(p[c]) - f64::from(q[c])).powi(2)))
        .sum();
    sum / (3 * a.len()) as f64
}

fn mean(a: &[[f32; 3]]) -> f64 {
    a.iter().flatten().map(|&c| f64::from(c)).sum::<f64>() / (3 * a.len()) as f64
}

/// A room of diffuse walls lit by a ceiling light out of view, with two diffuse spheres: the
/// noise of a low sample count is the noise of indirect light, what denoising is for. (A light
/// in view would add to both images the same coverage noise along its outline, which
/// denoising leaves alone, and glass adds fireflies whose energy any denoiser removes.)
const ROOM: &str = r#"
camera : { resolution = { width = 96; height = 96; }; samples = 16; maxDepth = 16;
  look_from = { x = 278.0; y = 230.0; z = -600.0; }; look_at = { x = 278.0; y = 200.0; z = 555.0; };
  up = { x = 0.0; y = 1.0; z = 0.0; }; fieldOfView = 34.0; };
primitives : {
  YZrectangle = (
    { y0 = 0.0; y1 = 555.0; z0 = 0.0; z1 = 555.0; k = 555.0;
      material = { name = "Lambertian"; color = { r = 0.12; g = 0.45; b = 0.15; }; }; },
    { y0 = 0.0; y1 = 555.0; z0 = 0.0; z1 = 555.0; k = 0.0;
      material = { name = "Lambertian"; color = { r = 0.65; g = 0.05; b = 0.05; }; }; } );
  XZrectangle = (
    { x0 = 213.0; x1 = 343.0; z0 = 227.0; z1 = 332.0; k = 554.0;
      material = { name = "diffuseLight"; color = { r = 15.0; g = 15.0; b = 15.0; }; };
      transform = { FlipFace = {}; }; },
    { x0 = 0.0; x1 = 555.0; z0 = 0.0; z1 = 555.0; k = 0.0;
      material = { name = "Lambertian"; color = { r = 0.73; g = 0.73; b = 0.73; }; }; },
    { x0 = 0.0; x1 = 555.0; z0 = 0.0; z1 = 555.0; k = 555.0;
      material = { name = "Lambertian"; color = { r = 0.73; g = 0.73; b = 0.73; }; }; } );
  XYrectangle = (
    { x0 = 0.0; x1 = 555.0; y0 = 0.0; y1 = 555.0; k = 555.0;
      material = { name = "Lambertian"; color = { r = 0.73; g = 0.73; b = 0.73; }; }; } );
  spheres = (
    { x = 190.0; y = 90.0; z = 370.0; r = 90.0;
      material = { name = "Lambertian"; color = { r = 0.8; g = 0.8; b = 0.8; }; }; },
    { x = 390.0; y = 70.0; z = 260.0; r = 70.0;
      material = { name = "Lambertian"; color = { r = 0.2; g = 0.4; b = 0.8; }; }; } );
};
lights : { ambient = 0.0; };
"#;

/// The room, `size`² pixels.
fn room(size: u32) -> SceneBuffers {
    let loaded = scene::load_str("room.cfg", ROOM, &MemoryResolver::default()).unwrap();
    let mut scene = loaded.scene;
    (scene.camera.width, scene.camera.height) = (size, size);
    flatten(&scene).unwrap()
}

#[test]
fn a_denoised_16_sample_render_is_much_closer_to_the_converged_one_and_keeps_its_energy() {
    let b = room(64);
    let (noisy, features) = render(&b, 16);
    // The reference's own noise (1/32 of the raw image's variance) counts against the
    // denoised image's error, so the ratio measured is, if anything, too low.
    let (converged, _) = render(&b, 512);
    let denoised = Denoiser::new()
        .expect("the denoise feature's library is installed (tools/install-oidn)")
        .denoise(&Input::new(&noisy, &features))
        .unwrap();
    let (raw, clean) = (mse(&noisy, &converged), mse(&denoised, &converged));
    let drift = mean(&denoised) / mean(&converged) - 1.0;
    // Printed on success too (--nocapture): the figures are the report.
    eprintln!(
        "room 64x64: MSE against 512 spp: 16 spp {raw:.3e}, denoised {clean:.3e} ({:.1}x lower); \
         mean 16 spp {:.5}, denoised {:.5}, converged {:.5} ({:+.2}%)",
        raw / clean,
        mean(&noisy),
        mean(&denoised),
        mean(&converged),
        100.0 * drift
    );
    assert!(
        clean * 5.0 <= raw,
        "MSE {raw:.3e} -> {clean:.3e}: not 5x lower"
    );
    assert!(drift.abs() < 0.01, "mean off by {:.2}%", 100.0 * drift);
}

/// `raytracer ARGS` in `dir`, with `env` set.
fn raytracer(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .args(args)
        .current_dir(dir)
        .envs(env.iter().copied())
        .output()
        .unwrap()
}

#[test]
fn the_binary_starts_without_the_library_and_denoise_then_fails_before_rendering() {
    // The program does not need the library to start: it is loaded on first use.
    let elf = Command::new("readelf")
        .args(["--dynamic", env!("CARGO_BIN_EXE_raytracer")])
        .output()
        .expect("readelf (binutils) lists the binary's libraries");
    let dynamic = String::from_utf8_lossy(&elf.stdout);
    assert!(dynamic.contains("(NEEDED)"), "{dynamic}");
    assert!(!dynamic.contains("OpenImageDenoise"), "{dynamic}");

    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("room.cfg"), ROOM).unwrap();
    let missing = [(
        "RAYTRACER_OIDN_LIBRARY",
        "/nonexistent/libOpenImageDenoise.so.2",
    )];
    let out = raytracer(dir.path(), &["check", "room.cfg"], &missing);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let start = std::time::Instant::now();
    let args = [
        "render",
        "room.cfg",
        "--denoise",
        "--spp",
        "4000",
        "-o",
        "o.png",
    ];
    let out = raytracer(dir.path(), &args, &missing);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot load /nonexistent/libOpenImageDenoise.so.2")
            && stderr.contains("tools/install-oidn"),
        "{stderr}"
    );
    assert_eq!(stderr.matches("error").count(), 1, "one error: {stderr}");
    // 4000 samples of 96x96 would take a minute: the refusal comes first.
    assert!(start.elapsed().as_secs() < 20, "{:?}", start.elapsed());
    assert!(!dir.path().join("o.png").exists());
}

#[test]
fn the_cli_denoises_and_writes_the_feature_layers() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("room.cfg"), ROOM).unwrap();
    let args = [
        "render",
        "room.cfg",
        "--spp",
        "4",
        "--width",
        "24",
        "--denoise",
        "--aov",
        "albedo,normal,depth",
        "-o",
        "o.exr",
    ];
    let out = raytracer(dir.path(), &args, &[]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("denoised with Open Image Denoise in"),
        "{stdout}"
    );
    let image = exr::prelude::read_all_flat_layers_from_file(dir.path().join("o.exr")).unwrap();
    let mut names: Vec<String> = image.layer_data[0]
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    names.sort();
    let expected = [
        "B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "depth.Z", "noisy.B", "noisy.G",
        "noisy.R", "normal.X", "normal.Y", "normal.Z",
    ];
    assert_eq!(names, expected);
}
