//! How busy lockstep lanes would be on a scene's paths, from the CPU renderer's own paths: for
//! groups of `W` neighbouring pixels of a row (the lanes of an 8-wide software chunk, or of a
//! 32-wide warp), the work of a group is that of its longest path when every lane traces one
//! sample at a time (`lockstep`), and that of its busiest lane when a lane whose path ends
//! starts its next sample at once (`regenerated`, over `SPP` samples). Work is counted in rays
//! (`Sample::rays`: camera, bounce and shadow rays). Prints each ratio to the mean lane's work:
//! 1 is every lane busy. The figures behind BENCHMARKS.md's path-regeneration paragraph.
//!
//! `cargo run --release --example lanes -- [SPP] [scene.cfg...]` (SPP defaults to 16).

use raytracer::cpu::integrator::trace_sample;
use raytracer::layout::SceneBuffers;
use std::path::Path;

/// Lockstep and regenerated work over the mean for groups of `width` lanes, 160×90 pixels.
fn ratios(buffers: &SceneBuffers, width: u32, spp: u32) -> (f64, f64) {
    let (mut total, mut lockstep, mut regenerated) = (0u64, 0u64, 0u64);
    for py in 0..90 {
        for px0 in (0..160).step_by(width as usize) {
            let mut lanes = vec![0u64; width as usize];
            for sample in 0..spp {
                let mut longest = 0;
                for (lane, work) in lanes.iter_mut().enumerate() {
                    let rays = u64::from(trace_sample(buffers, px0 + lane as u32, py, sample).rays);
                    *work += rays;
                    total += rays;
                    longest = longest.max(rays);
                }
                lockstep += longest;
            }
            regenerated += lanes.iter().max().copied().unwrap_or(0);
        }
    }
    let mean = total as f64 / f64::from(width);
    (lockstep as f64 / mean, regenerated as f64 / mean)
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let spp = match args.first().and_then(|a| a.parse().ok()) {
        Some(n) => {
            args.remove(0);
            n
        }
        None => 16,
    };
    if args.is_empty() {
        args = vec!["scenes/example.cfg".into(), "scenes/cornell.cfg".into()];
    }
    println!(
        "{:<28} {:>6} {:>9} {:>12}",
        "scene", "lanes", "lockstep", "regenerated"
    );
    for path in &args {
        let mut scene = raytracer::scene::load_file(Path::new(path))
            .unwrap_or_else(|e| panic!("{path}: {e}"))
            .scene;
        scene.camera.width = 160;
        scene.camera.height = 90;
        let buffers = raytracer::layout::flatten(&scene).expect("the scene flattens");
        for width in [8, 32] {
            let (lockstep, regenerated) = ratios(&buffers, width, spp);
            println!("{path:<28} {width:>6} {lockstep:>9.2} {regenerated:>12.2}");
        }
    }
}
