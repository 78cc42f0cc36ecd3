//! The specialised kernel against the universal one, in one process on one device: for each
//! scene named (default `scenes/example.cfg scenes/cornell.cfg`) at 160×90, the pipeline
//! creation time and the samples per processor-second (user + system time of the whole
//! process, which on a software adapter is the renderer's threads) of `Variant::ALL` with
//! the largest stack (the kernel before specialisation), of `ALL` with the scene's stack, and
//! of the scene's own variant, and whether their films are bit-identical. The figures of
//! BENCHMARKS.md's kernel section.
//!
//! `cargo run --release --example kernels -- [SPP] [scene.cfg...]` (SPP defaults to 64).

use raytracer::gpu::{adapter, device, pipeline, Budget};
use raytracer::layout::variant::Variant;
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::render::{GpuRenderer, Progress, Request};
use std::path::Path;
use std::time::{Duration, Instant};

/// Processor time of this process so far (user + system), from /proc/self/stat in clock
/// ticks of 1/100 s.
fn cpu_time() -> Duration {
    let stat = std::fs::read_to_string("/proc/self/stat").expect("Linux /proc");
    // Fields after the command's closing parenthesis; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')').expect("stat has a command") + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap();
    Duration::from_millis(ticks * 10)
}

fn load(path: &str) -> SceneBuffers {
    let mut s = raytracer::scene::load_file(Path::new(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .scene;
    s.camera.width = 160;
    s.camera.height = 90;
    flatten(&s).expect("the scene flattens")
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let spp: u32 = match args.first().and_then(|a| a.parse().ok()) {
        Some(n) => {
            args.remove(0);
            n
        }
        None => 64,
    };
    if args.is_empty() {
        args = vec!["scenes/example.cfg".into(), "scenes/cornell.cfg".into()];
    }
    let gpu = pollster::block_on(async {
        let instance = adapter::instance();
        let chosen = adapter::choose(&instance, None).await?;
        device::open(&chosen).await
    })
    .unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}; {spp} spp at 160×90", gpu.info.name);
    println!(
        "{:<22} {:<22} {:>12} {:>14} {:>10} {:>9}",
        "scene", "kernel", "pipeline s", "samples/cpu-s", "wall s", "× ALL/32"
    );
    for path in &args {
        let b = load(path);
        let own = Variant::of(&b);
        let kernels = [
            ("ALL, stack 32", Variant::ALL),
            ("ALL, scene's stack", Variant::ALL.with_stack(own.stack)),
            ("scene's own", own),
        ];
        let mut films = Vec::new();
        let mut base = 0.0;
        for (name, variant) in kernels {
            let start = Instant::now();
            let p = pollster::block_on(pipeline::create(&gpu.device, &variant))
                .unwrap_or_else(|e| panic!("{e}"));
            let made = start.elapsed();
            // The universal kernel with the largest stack renders any scene; the test of
            // `covers` is for scenes, so this one is bound as the scene's own would be.
            let p = pipeline::RenderPipeline { variant: own, ..p };
            let budget = Budget::for_adapter(&gpu.info);
            let mut r = pollster::block_on(GpuRenderer::with_pipeline(&gpu, &p, &b, budget))
                .unwrap_or_else(|e| panic!("{e}"));
            let request = Request {
                samples: 0..spp,
                ..Request::full(&b.header)
            };
            let (cpu0, wall0) = (cpu_time(), Instant::now());
            let out = pollster::block_on(r.render(&request, &Progress::new()))
                .unwrap_or_else(|e| panic!("{e}"));
            let (cpu, wall) = (cpu_time() - cpu0, wall0.elapsed());
            let samples = u64::from(b.header.width * b.header.height) * u64::from(spp);
            let rate = samples as f64 / cpu.as_secs_f64();
            if base == 0.0 {
                base = rate;
            }
            println!(
                "{:<22} {:<22} {:>12.3} {:>14.0} {:>10.2} {:>9.2}",
                Path::new(path).file_name().unwrap().to_string_lossy(),
                name,
                made.as_secs_f64(),
                rate,
                wall.as_secs_f64(),
                rate / base
            );
            films.push((out.film.sums().to_vec(), out.overflows));
        }
        let same = films.windows(2).all(|w| w[0] == w[1]);
        println!("  films bit-identical across the kernels: {same}; {own:?}");
    }
}
