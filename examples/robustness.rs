//! The figures of BENCHMARKS.md's "Robustness" section, on the CPU renderer (the GPU is its
//! twin, `tests/gpu.rs`):
//!
//! - `cargo run --example robustness -- ground [WIDTH SPP]`: the mean radiance of the samples
//!   of `scenes/cover.cfg` whose camera ray first meets the ground sphere (the largest sphere),
//!   at WIDTH × 2/3 WIDTH pixels (default 240) and SPP samples (default 16).
//! - `cargo run --example robustness -- furnace [PIXELS SPP VIEW]`: a table of the white
//!   furnace (`tests/support/furnace.rs`: background 0.7, white Lambertian) for every primitive
//!   kind at every size, near the origin and far from it, seen from VIEW sizes away (default
//!   50): per case, the mean of its samples and the share of samples that are not the
//!   background, at PIXELS² pixels (default 32) and SPP samples (default 8); then the same for
//!   the first book's ground sphere at radii 1e3, 1e4 and 1e5.

#[path = "../tests/support/furnace.rs"]
mod furnace;

use raytracer::cpu::camera::camera_ray;
use raytracer::cpu::intersect::closest_hit;
use raytracer::cpu::ray::T_FAR;
use raytracer::cpu::rng::path_key;
use raytracer::cpu::trace_sample;
use raytracer::layout::{flatten, SceneBuffers, SHAPE_KIND_MASK, SHAPE_SPHERE};
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: f32| {
        args.get(i)
            .map_or(default, |a| a.parse().expect("a number"))
    };
    match args.first().map(String::as_str) {
        Some("ground") => ground(number(1, 240.0) as u32, number(2, 16.0) as u32),
        Some("furnace") => furnace_table(
            number(1, 32.0) as u32,
            number(2, 8.0) as u32,
            number(3, 50.0),
        ),
        _ => eprintln!("usage: robustness ground [WIDTH SPP] | furnace [PIXELS SPP VIEW]"),
    }
}

/// The index of the largest sphere of `buffers` (the cover's ground).
fn largest_sphere(buffers: &SceneBuffers) -> u32 {
    let spheres = buffers
        .primitives
        .iter()
        .enumerate()
        .filter(|(_, p)| p.kind & SHAPE_KIND_MASK == SHAPE_SPHERE);
    let (index, _) = spheres
        .max_by(|a, b| a.1.data[0][3].total_cmp(&b.1.data[0][3]))
        .expect("the cover scene has spheres");
    index as u32
}

/// Prints the mean of the cover's samples whose camera ray meets the ground first.
fn ground(width: u32, spp: u32) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cover.cfg");
    let scene = raytracer::scene::load_file(Path::new(path))
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    let mut buffers = flatten(&scene).unwrap_or_else(|e| panic!("{e}"));
    let h = &mut buffers.header;
    (h.width, h.height, h.samples) = (width, width * 2 / 3, spp);
    let h = buffers.header;
    let ground = largest_sphere(&buffers);
    let (mut n, mut sum) = (0u64, [0.0f64; 3]);
    for py in 0..h.height {
        for px in 0..h.width {
            for i in 0..h.samples {
                let key = path_key(h.seed, px, py, i);
                let ray = camera_ray(&buffers.camera, &h, px, py, key);
                if closest_hit(&buffers, &ray, T_FAR).is_none_or(|hit| hit.primitive != ground) {
                    continue;
                }
                let r = trace_sample(&buffers, px, py, i).radiance;
                for (s, c) in sum.iter_mut().zip(r.to_array()) {
                    *s += f64::from(c);
                }
                n += 1;
            }
        }
    }
    let share = n as f64 / f64::from(h.width * h.height * h.samples);
    println!(
        "cover {}x{} at {spp} spp: {n} ground samples ({:.1}% of all), mean RGB {:.4} {:.4} {:.4}",
        h.width,
        h.height,
        100.0 * share,
        sum[0] / n as f64,
        sum[1] / n as f64,
        sum[2] / n as f64
    );
}

/// The mean and the share of samples other than the background of one furnace scene.
fn furnace_case(scene: &raytracer::scene::Scene) -> (f64, f64) {
    let buffers = flatten(scene).unwrap_or_else(|e| panic!("{e}"));
    let h = buffers.header;
    let (mut n, mut sum, mut off) = (0u64, 0.0f64, 0u64);
    for py in 0..h.height {
        for px in 0..h.width {
            for i in 0..h.samples {
                let r = trace_sample(&buffers, px, py, i).radiance.x;
                sum += f64::from(r);
                off += u64::from((r - furnace::AMBIENT).abs() > 1e-6 * furnace::AMBIENT);
                n += 1;
            }
        }
    }
    (sum / n as f64, off as f64 / n as f64)
}

/// Prints the furnace table: a row per shape, a column per size and placement.
fn furnace_table(pixels: u32, spp: u32, view: f32) {
    let placements: Vec<(f32, bool)> = furnace::SIZES
        .iter()
        .flat_map(|&s| [(s, false), (s, true)])
        .collect();
    let header: Vec<String> = placements
        .iter()
        .map(|(s, far)| format!("{s:e} {}", if *far { "far" } else { "near" }))
        .collect();
    println!(
        "furnace, background {}, white Lambertian, {pixels}x{pixels} pixels, {spp} spp, seen from \
         {view} sizes: mean (share of samples not the background)\n",
        furnace::AMBIENT
    );
    println!("| shape | {} |", header.join(" | "));
    println!("|---|{}", "---|".repeat(placements.len()));
    let names: Vec<&str> = furnace::shapes(1.0, glam::Vec3::ZERO)
        .iter()
        .map(|s| s.name)
        .collect();
    for (k, name) in names.iter().enumerate() {
        let cells: Vec<String> = placements
            .iter()
            .map(|&(size, far)| {
                let at = furnace::centre(size, far);
                let shape = furnace::shapes(size, at).swap_remove(k);
                let camera = furnace::camera(at, size, view * size, pixels, spp);
                let material = furnace::materials()[0].clone();
                let (mean, off) = furnace_case(&furnace::furnace(camera, shape.objects, material));
                format!("{mean:.4} ({:.1}%)", 100.0 * off)
            })
            .collect();
        println!("| {name} | {} |", cells.join(" | "));
    }
    println!(
        "\nthe book's ground sphere (centre (0, -r, 0), camera at (13, 2, 3)), same measures:\n"
    );
    println!("| radius | mean (share not the background) |\n|---|---|");
    for r in [1e3, 1e4, 1e5] {
        let material = furnace::materials()[0].clone();
        let (mean, off) = furnace_case(&furnace::book_ground(r, pixels, spp, material));
        println!("| {r:e} | {mean:.4} ({:.1}%) |", 100.0 * off);
    }
}
