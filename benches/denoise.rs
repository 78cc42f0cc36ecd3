//! Denoising cost (feature `denoise`): for the format's example scene at 640×360 and 1920×1080,
//! the CPU render at 16 samples per pixel without and with the feature buffers, and Open Image
//! Denoise on the result (prefiltering albedo and normal, then the RT filter) at its high quality
//! (a final image) and its fast one (an interactive preview), each as a ratio against the plain
//! 16-sample render of the same image measured in the same run.
//!
//! Run with `cargo bench --features denoise --bench denoise` (about a minute on two cores).

use raytracer::denoise::{Denoiser, Input, Quality};
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::render::{CpuRenderer, Progress, Request};
use raytracer::scene;
use std::path::Path;
use std::time::{Duration, Instant};

const SPP: u32 = 16;

/// The example scene at `width × height`.
fn example(width: u32, height: u32) -> SceneBuffers {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/example.cfg");
    let mut scene = scene::load_file(&path)
        .expect("scenes/example.cfg loads")
        .scene;
    (scene.camera.width, scene.camera.height) = (width, height);
    flatten(&scene).expect("the example scene flattens")
}

fn main() {
    let denoiser = Denoiser::new().unwrap_or_else(|err| panic!("{err}"));
    // Loading the library and its networks once, outside the figures.
    let tiny = vec![[0.5f32; 3]; 16 * 16];
    let warm = Input {
        width: 16,
        height: 16,
        color: &tiny,
        albedo: &tiny,
        normal: &tiny,
        emission: None,
        quality: Default::default(),
    };
    denoiser
        .denoise(&warm)
        .unwrap_or_else(|err| panic!("{err}"));
    println!(
        "denoise benchmark: example.cfg, {SPP} spp, {} rayon threads, release build",
        rayon::current_num_threads()
    );
    println!();
    println!(
        "{:<12} {:>14} {:>22} {:>10} {:>10} {:>10} {:>14} {:>10}",
        "image",
        "render 16 spp",
        "with feature buffers",
        "× render",
        "denoise",
        "× render",
        "denoise fast",
        "× render"
    );
    for (width, height) in [(640, 360), (1920, 1080)] {
        let b = example(width, height);
        let renderer = CpuRenderer::new(b.clone(), None).expect("the threads start");
        let time = |features: bool| {
            let request = Request {
                samples: 0..SPP,
                features,
                ..Request::full(&b.header)
            };
            renderer
                .render(&request, &Progress::new())
                .expect("the example scene renders")
        };
        let plain = time(false).elapsed;
        let rendered = time(true);
        let film = &rendered.film;
        let features = rendered
            .features
            .as_ref()
            .expect("asked for")
            .means(film.counts());
        let color = film.mean();
        let denoise = |quality: Quality| {
            let start = Instant::now();
            let input = Input {
                quality,
                ..Input::new(&color, &features)
            };
            denoiser
                .denoise(&input)
                .unwrap_or_else(|err| panic!("{err}"));
            start.elapsed()
        };
        let (high, fast) = (denoise(Quality::High), denoise(Quality::Fast));
        let ratio = |d: Duration| d.as_secs_f64() / plain.as_secs_f64();
        println!(
            "{:<12} {:>12.2} s {:>20.2} s {:>10.3} {:>8.2} s {:>10.3} {:>12.2} s {:>10.3}",
            format!("{width}×{height}"),
            plain.as_secs_f64(),
            rendered.elapsed.as_secs_f64(),
            ratio(rendered.elapsed),
            high.as_secs_f64(),
            ratio(high),
            fast.as_secs_f64(),
            ratio(fast)
        );
    }
}
