//! `raytracer render SCENE -o OUT`: loads a scene, applies the command-line overrides, flattens
//! it, renders it on the chosen backend and writes the image atomically. Ctrl-C stops after the
//! current pass and saves the samples so far. It is glue: each step is a library call.

use crate::cpu::render::{render_counted, RenderOptions, Rendered};
use crate::film::{write_image, OutputFormat};
use crate::layout::{flatten, SceneBuffers};
use crate::scene::{self, Camera, MAX_RESOLUTION};
use anyhow::Context;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Exit code of a render stopped by Ctrl-C (its image holds the samples completed), as a shell
/// reports a process ended by SIGINT.
const EXIT_INTERRUPTED: u8 = 130;

/// Arguments of `raytracer render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// The scene file to render.
    pub scene: PathBuf,
    /// The image to write: .png (8-bit sRGB), .ppm (P6) or .exr (linear radiance). Default:
    /// the scene file's name with .png, in the current directory.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Where to render: `cpu`, `gpu`, or `auto` (the GPU when one is usable).
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Samples per pixel, instead of the scene's `samples`.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub spp: Option<u32>,
    /// Image width in pixels; given alone, the height follows the scene's width/height ratio.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    pub width: Option<u32>,
    /// Image height in pixels; given alone, the width follows the scene's width/height ratio.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    pub height: Option<u32>,
    /// Seed of the random numbers, instead of the scene's `seed`.
    #[arg(long)]
    pub seed: Option<u32>,
    /// CPU worker threads (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub threads: Option<u32>,
    /// Print what was flattened (primitives, lights, BVH) before rendering.
    #[arg(short, long)]
    pub verbose: bool,
}

/// The renderer asked for on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    Auto,
    Cpu,
    Gpu,
}

/// Runs `raytracer render`.
pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    // The output is checked before any work, so a typo costs nothing.
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.scene));
    OutputFormat::from_path(&output)?;

    // Installed before any work, so that an early Ctrl-C ends the run cleanly too.
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    // A second handler cannot be installed in one process; the render then simply cannot be
    // interrupted gracefully, which is no reason to refuse it.
    if let Err(err) = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)) {
        eprintln!("note: Ctrl-C will not save a partial image: {err}");
    }

    let loaded = match scene::load_file(&args.scene) {
        Ok(loaded) => loaded,
        Err(err) => {
            eprint!("{err}");
            anyhow::bail!("{}: invalid scene, nothing rendered", args.scene.display());
        }
    };
    eprint!("{}", loaded.rendered_warnings());
    let mut scene = loaded.scene;
    if let Some(note) = apply_overrides(&mut scene.camera, args) {
        eprintln!("note: {note}");
    }
    let buffers = flatten(&scene).with_context(|| format!("{}", args.scene.display()))?;
    if args.verbose {
        eprintln!("{}", describe(&buffers));
    }

    let (backend, note) = choose_backend(args.backend);
    if let Some(note) = note {
        eprintln!("note: {note}");
    }
    let samples = scene.camera.samples;
    let rendered = match backend {
        Backend::Cpu => render_counted(
            &buffers,
            0..samples,
            &RenderOptions {
                threads: args.threads.map(|t| t as usize),
                progress: true,
                cancel: Some(cancel),
            },
        ),
        Backend::Auto | Backend::Gpu => {
            unreachable!("choose_backend resolves to a concrete backend")
        }
    };

    if rendered.film.samples == 0 {
        anyhow::bail!("interrupted before the first pass finished; nothing written");
    }
    write_image(&rendered.film, &output)?;
    println!("{}", summary(&output, &rendered, samples, backend));
    Ok(if rendered.cancelled {
        ExitCode::from(EXIT_INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    })
}

/// The scene file's name with `.png`, in the current directory.
fn default_output(scene: &Path) -> PathBuf {
    let stem = scene.file_stem().unwrap_or(scene.as_os_str());
    PathBuf::from(stem).with_extension("png")
}

/// The backend that will run, and a note when it is not the one asked for.
///
/// Only the CPU renderer is wired here so far: `gpu` and `auto` fall back to it with a note.
fn choose_backend(requested: Backend) -> (Backend, Option<String>) {
    match requested {
        Backend::Cpu => (Backend::Cpu, None),
        Backend::Auto | Backend::Gpu => (
            Backend::Cpu,
            Some("the GPU backend is not available in this build; rendering on the CPU".into()),
        ),
    }
}

/// Applies `--spp`, `--width`, `--height` and `--seed` to the camera; returns a note when the
/// resulting image shape disagrees with the viewport's `aspectRatio` (the image is then
/// stretched, as when the file itself disagrees).
fn apply_overrides(camera: &mut Camera, args: &RenderArgs) -> Option<String> {
    if let Some(spp) = args.spp {
        camera.samples = spp;
    }
    if let Some(seed) = args.seed {
        camera.seed = seed;
    }
    let (w, h) = (camera.width as f64, camera.height as f64);
    let keep = |x: f64| (x.round() as u32).clamp(1, MAX_RESOLUTION);
    match (args.width, args.height) {
        (None, None) => return None,
        (Some(width), Some(height)) => (camera.width, camera.height) = (width, height),
        (Some(width), None) => (camera.width, camera.height) = (width, keep(width as f64 * h / w)),
        (None, Some(height)) => {
            (camera.width, camera.height) = (keep(height as f64 * w / h), height)
        }
    }
    let shape = camera.width as f32 / camera.height as f32;
    ((shape / camera.aspect_ratio - 1.0).abs() > 0.01).then(|| {
        format!(
            "the image is {}x{} (ratio {shape:.3}) but the scene's aspectRatio is {:.3}: the picture is stretched",
            camera.width, camera.height, camera.aspect_ratio
        )
    })
}

/// A line on what was flattened.
fn describe(b: &SceneBuffers) -> String {
    let h = &b.header;
    format!(
        "flattened: {} primitives ({} bounded), {} lights, {} BVH nodes built in {:.3} ms",
        h.primitive_count,
        h.bounded_count,
        h.light_count,
        h.node_count,
        b.bvh_build_time.as_secs_f64() * 1e3
    )
}

/// The closing line: what was written, and how fast.
fn summary(output: &Path, r: &Rendered, requested: u32, backend: Backend) -> String {
    let f = &r.film;
    let secs = r.elapsed.as_secs_f64().max(1e-9);
    let pixel_samples = f.width as f64 * f.height as f64 * f.samples as f64;
    let interrupted = if r.cancelled {
        format!(" (interrupted: {} of {requested} samples)", f.samples)
    } else {
        String::new()
    };
    format!(
        "wrote {}: {}x{}, {} spp{interrupted} on the {} in {secs:.2} s: {:.3} M samples/s, {:.3} M rays/s",
        output.display(),
        f.width,
        f.height,
        f.samples,
        match backend {
            Backend::Gpu => "GPU",
            _ => "CPU",
        },
        pixel_samples / secs / 1e6,
        r.rays as f64 / secs / 1e6,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        args: RenderArgs,
    }

    fn args(line: &[&str]) -> RenderArgs {
        Wrapper::parse_from(std::iter::once("render").chain(line.iter().copied())).args
    }

    fn camera() -> Camera {
        Camera {
            width: 1280,
            height: 720,
            samples: 100,
            look_from: glam::Vec3::Z,
            look_at: glam::Vec3::ZERO,
            up: glam::Vec3::Y,
            vfov_degrees: 40.0,
            aspect_ratio: 16.0 / 9.0,
            aperture: 0.0,
            focus_distance: 1.0,
            max_depth: 50,
            seed: 0,
        }
    }

    #[test]
    fn width_alone_keeps_the_ratio_and_overrides_win() {
        let mut c = camera();
        let note = apply_overrides(
            &mut c,
            &args(&["s.cfg", "--width", "100", "--spp", "3", "--seed", "9"]),
        );
        // 100 · 720 / 1280 = 56.25 → 56.
        assert_eq!((c.width, c.height, c.samples, c.seed), (100, 56, 3, 9));
        assert_eq!(note, None);
        let mut c = camera();
        apply_overrides(&mut c, &args(&["s.cfg", "--height", "90"]));
        assert_eq!((c.width, c.height), (160, 90));
    }

    #[test]
    fn both_sizes_win_and_a_stretch_is_noted() {
        let mut c = camera();
        let note =
            apply_overrides(&mut c, &args(&["s.cfg", "--width", "64", "--height", "64"])).unwrap();
        assert_eq!((c.width, c.height), (64, 64));
        assert!(note.contains("stretched"), "{note}");
    }

    #[test]
    fn the_default_output_is_the_scene_stem_as_png_here() {
        assert_eq!(
            default_output(Path::new("scenes/cornell.cfg")),
            PathBuf::from("cornell.png")
        );
    }

    #[test]
    fn zero_sizes_and_samples_are_refused_by_the_parser() {
        for bad in [["--spp", "0"], ["--width", "0"], ["--height", "20000"]] {
            let line = std::iter::once("render").chain(["s.cfg"]).chain(bad);
            assert!(Wrapper::try_parse_from(line).is_err(), "{bad:?}");
        }
    }
}
