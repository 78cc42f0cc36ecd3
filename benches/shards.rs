//! The costs of splitting a render: (1) the CPU time of N shards of a still, each a
//! `raytracer render --shard I/N` process (load, flatten, render its samples, write its
//! partial), summed over the shards, against one process rendering every sample (`× one run`);
//! (2) the time `raytracer merge` takes for a 4K image of 64 parts, as 8 × 8 regions of every
//! sample (one image's data), and as 64 sample shards of the whole frame (64 images' data, at a
//! sixteenth of 4K so that the parts are written in seconds), each against the merge of one
//! part of the same size (`× one part`), in the same run.
//!
//! Run with `cargo bench --bench shards` (`-- --spp N` for the still's samples per pixel).
//! The parts of (2) are made by the library with sums of the size and spread a render's have,
//! not rendered, and lie in a temporary directory.

use raytracer::film::Film;
use raytracer::render::Region;
use raytracer::shard::meta::{PartialMeta, RENDERER};
use raytracer::shard::{Partial, SceneHash};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn main() {
    let spp = std::env::args()
        .skip_while(|a| a != "--spp")
        .nth(1)
        .map_or(64, |s| s.parse().expect("--spp N"));
    let dir = tempfile::tempdir().unwrap();
    println!("shard benchmark: release build, every process on one thread (--threads 1)\n");
    split_overhead(dir.path(), spp);
    println!();
    merge_times(dir.path());
}

/// The CPU time (user and system) of the children waited for so far, in seconds.
fn children_cpu() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    // Fields after the command's closing parenthesis; cutime and cstime are the 16th and 17th.
    let rest = &stat[stat.rfind(')').unwrap() + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    let ticks: f64 = fields[13].parse::<f64>().unwrap() + fields[14].parse::<f64>().unwrap();
    ticks / clock_ticks()
}

fn clock_ticks() -> f64 {
    let out = Command::new("getconf").arg("CLK_TCK").output().unwrap();
    String::from_utf8_lossy(&out.stdout).trim().parse().unwrap()
}

/// Runs the raytracer with `args`, which must succeed; returns its CPU time and wall time.
fn run(dir: &Path, args: &[&str]) -> (f64, f64) {
    let (cpu, start) = (children_cpu(), Instant::now());
    let out = Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (children_cpu() - cpu, start.elapsed().as_secs_f64())
}

fn split_overhead(dir: &Path, spp: u32) {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/example.cfg");
    let spp_text = spp.to_string();
    let base = [
        "render",
        scene,
        "--backend",
        "cpu",
        "--threads",
        "1",
        "--width",
        "320",
        "--height",
        "180",
        "--spp",
        &spp_text,
    ];
    println!("split: example.cfg, 320x180, {spp} samples per pixel, shards run one after another");
    println!(
        "{:<12} {:>12} {:>14} {:>12}",
        "shards", "CPU s", "CPU s/shard", "× one run"
    );
    let (one, _) = run(dir, &[&base[..], &["-o", "one.exr"]].concat());
    println!("{:<12} {one:>12.2} {one:>14.3} {:>12.3}", "one run", 1.0);
    for shards in [4u32, 16, 64].into_iter().filter(|&n| n <= spp) {
        let mut total = 0.0;
        for i in 0..shards {
            let shard = format!("{i}/{shards}");
            let out = format!("p-{shards}-{i}.exr");
            total += run(dir, &[&base[..], &["--shard", &shard, "-o", &out]].concat()).0;
        }
        println!(
            "{shards:<12} {total:>12.2} {:>14.3} {:>12.3}",
            total / f64::from(shards),
            total / one
        );
    }
}

/// A part of a `width`×`height` render of `spp` samples: `samples` of `region`, each pixel's
/// sums those of radiance near 0.5 with noise in every bit a render's sums have.
fn part(
    width: u32,
    height: u32,
    spp: u32,
    region: Region,
    samples: std::ops::Range<u32>,
) -> Partial {
    let n = samples.len() as u32;
    let mut film = Film::new(region);
    // Any state but 0, which xorshift keeps.
    let mut state = 0x9e37_79b9_7f4a_7c15
        ^ (u64::from(samples.start) << 32 | u64::from(region.x) << 16 | u64::from(region.y));
    for i in 0..film.counts().len() {
        let mut sum = [0u64; 3];
        for s in &mut sum {
            // xorshift noise of about ±50% around 0.5 per sample, in 2^24 units.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let per_sample = (1u64 << 23) + (state % (1 << 23));
            *s = per_sample * u64::from(n);
        }
        film.add(i, sum, n);
    }
    let meta = PartialMeta {
        renderer: RENDERER.to_string(),
        scene_hash: SceneHash([1; 32]),
        seed: 0,
        frame: 0,
        width,
        height,
        spp,
        region,
        requested: samples.clone(),
        samples,
        render_id: "benchmark".to_string(),
        rendered_on: "CPU".to_string(),
        scene: "benchmark".to_string(),
    };
    Partial { meta, film }
}

/// Writes the parts into `dir` and returns their paths.
fn write_parts(dir: &Path, name: &str, parts: Vec<Partial>) -> Vec<PathBuf> {
    parts
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            let path = dir.join(format!("{name}-{i:02}.exr"));
            p.write(&path, true).unwrap();
            path
        })
        .collect()
}

/// The wall time of `raytracer merge PARTS -o OUT.exr`, best of two.
fn merge(dir: &Path, parts: &[PathBuf]) -> f64 {
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    args.extend(["-o", "merged.exr"]);
    (0..2).map(|_| run(dir, &args).1).fold(f64::MAX, f64::min)
}

fn merge_times(dir: &Path) {
    println!("merge: 64 parts into an .exr (2 cores: the merge reads parts on every core)");
    println!(
        "{:<46} {:>10} {:>10} {:>12}",
        "parts", "MB", "merge s", "× one part"
    );
    let (w, h, spp) = (3840, 2160, 1024);
    let whole = write_parts(
        dir,
        "whole",
        vec![part(w, h, spp, Region::full(w, h), 0..spp)],
    );
    let tiles: Vec<Partial> = (0..64)
        .map(|i| {
            let (tw, th) = (w / 8, h / 8);
            let region = Region {
                x: i % 8 * tw,
                y: i / 8 * th,
                width: tw,
                height: th,
            };
            part(w, h, spp, region, 0..spp)
        })
        .collect();
    let tiles = write_parts(dir, "tile", tiles);
    let one = merge(dir, &whole);
    print_merge("4K, 1 part of every pixel and sample", &whole, one, one);
    print_merge(
        "4K, 64 regions of 480x270, every sample",
        &tiles,
        merge(dir, &tiles),
        one,
    );
    let (w, h) = (960, 540);
    let whole = write_parts(
        dir,
        "small",
        vec![part(w, h, spp, Region::full(w, h), 0..spp)],
    );
    let shards: Vec<Partial> = (0..64)
        .map(|i| part(w, h, spp, Region::full(w, h), i * 16..(i + 1) * 16))
        .collect();
    let shards = write_parts(dir, "shard", shards);
    let one = merge(dir, &whole);
    print_merge("960x540, 1 part of every sample", &whole, one, one);
    print_merge(
        "960x540, 64 sample shards of the whole frame",
        &shards,
        merge(dir, &shards),
        one,
    );
}

fn print_merge(label: &str, parts: &[PathBuf], secs: f64, one: f64) {
    let bytes: u64 = parts.iter().map(|p| p.metadata().unwrap().len()).sum();
    println!(
        "{label:<46} {:>10.1} {secs:>10.2} {:>12.2}",
        bytes as f64 / 1e6,
        secs / one
    );
}
