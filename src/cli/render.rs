//! `raytracer render SCENE -o OUT`: loads a scene, applies the command-line overrides, flattens
//! it, renders it on the chosen backend and writes the image atomically. Ctrl-C stops after the
//! current pass and saves the samples so far. It is glue: each step is a library call.

use crate::cpu::render::{render_counted, RenderOptions, Rendered};
use crate::film::{write_image, OutputFormat};
use crate::gpu::{self, adapter, device, upload, GpuError};
use crate::layout::{flatten, SceneBuffers};
use crate::scene::{self, Camera, MAX_RESOLUTION};
use anyhow::Context;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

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
    /// Where to render: `cpu`, `gpu`, or `auto` (a hardware GPU when there is one; with only a
    /// software adapter such as lavapipe, whichever renderer the benchmark found faster there).
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Render on the GPU adapter whose name contains NAME (case-insensitive; overrides
    /// WGPU_ADAPTER_NAME). With `--backend auto`, asking for an adapter means the GPU.
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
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
    /// Print what was flattened (primitives, lights, BVH) and, on the GPU, the adapter, its
    /// backend and limits, before rendering.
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
    apply_overrides(&mut scene.camera, args);
    let layout_start = std::time::Instant::now();
    let buffers = flatten(&scene).with_context(|| format!("{}", args.scene.display()))?;
    if args.verbose {
        eprintln!("{}", describe(&buffers, layout_start.elapsed()));
    }

    let (choice, note) = choose_backend(args.backend, args.adapter.as_deref())?;
    if let Some(note) = note {
        eprintln!("note: {note}");
    }
    let samples = scene.camera.samples;
    let backend = match choice {
        Choice::Cpu => Backend::Cpu,
        Choice::Gpu(_) => Backend::Gpu,
    };
    let rendered = match choice {
        Choice::Gpu(adapter) => {
            match render_gpu(&adapter, &buffers, samples, &cancel, args.verbose) {
                Ok(rendered) => rendered,
                Err(GpuError::Cancelled) => {
                    anyhow::bail!("interrupted before the first pass finished; nothing written")
                }
                Err(err) => return Err(err.into()),
            }
        }
        Choice::Cpu => render_counted(
            &buffers,
            0..samples,
            &RenderOptions {
                threads: args.threads.map(|t| t as usize),
                progress: true,
                cancel: Some(cancel),
            },
        ),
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

/// A concrete renderer: the CPU, or the GPU on a chosen adapter.
enum Choice {
    Cpu,
    Gpu(wgpu::Adapter),
}

/// The renderer that will run, and a note when `auto` settled on the CPU. `gpu` (or `auto` with
/// `--adapter`) without a usable adapter is an error whose message says how to get lavapipe.
fn choose_backend(
    requested: Backend,
    adapter_name: Option<&str>,
) -> anyhow::Result<(Choice, Option<String>)> {
    if requested == Backend::Cpu {
        return Ok((Choice::Cpu, None));
    }
    let instance = adapter::instance();
    let found = pollster::block_on(adapter::choose(&instance, adapter_name));
    if requested == Backend::Gpu || adapter_name.is_some() {
        return Ok((Choice::Gpu(found?), None));
    }
    Ok(match found {
        Ok(chosen) if adapter::auto_uses_gpu(&chosen.get_info()) => (Choice::Gpu(chosen), None),
        Ok(chosen) => (
            Choice::Cpu,
            Some(format!(
                "{} is a software adapter, slower than the CPU renderer here; rendering on the \
                 CPU (--backend gpu renders on it anyway)",
                chosen.get_info().name
            )),
        ),
        Err(err) => (Choice::Cpu, Some(format!("rendering on the CPU: {err}"))),
    })
}

/// Renders `0..samples` on `adapter`; the film is complete, or holds the passes finished when
/// `cancel` was set.
fn render_gpu(
    adapter: &wgpu::Adapter,
    buffers: &SceneBuffers,
    samples: u32,
    cancel: &AtomicBool,
    verbose: bool,
) -> Result<Rendered, GpuError> {
    let gpu = pollster::block_on(device::open(adapter, upload::largest_storage(buffers)))?;
    if verbose {
        let limits = gpu.device.limits();
        eprintln!(
            "gpu: {}; limits: max_storage_buffer_binding_size {}, max_buffer_size {}, \
             max_compute_workgroups_per_dimension {}",
            adapter::describe(&gpu.info),
            limits.max_storage_buffer_binding_size,
            limits.max_buffer_size,
            limits.max_compute_workgroups_per_dimension
        );
    }
    let start = Instant::now();
    let done = AtomicU64::new(0);
    let options = gpu::RenderOptions {
        samples: 0..samples,
        paths_per_dispatch: gpu::dispatch::paths_per_dispatch(&gpu.info),
        accumulation_bytes: gpu::DEFAULT_ACCUMULATION_BYTES,
        cancel: Some(cancel),
        progress: Some(&done),
    };
    let pixels = u64::from(buffers.header.width) * u64::from(buffers.header.height);
    // The GPU stage has no threads of its own (it must also run in a browser): the bar is drawn
    // from a thread of the CLI's, while this one waits on the device.
    let finished = AtomicBool::new(false);
    let rendered = std::thread::scope(|scope| {
        scope.spawn(|| show_progress(&done, pixels * u64::from(samples), &finished));
        let rendered = pollster::block_on(gpu::render(&gpu.device, &gpu.queue, buffers, &options));
        finished.store(true, Ordering::Relaxed);
        rendered
    })?;
    gpu.health.check()?;
    Ok(Rendered {
        film: rendered.film,
        rays: rendered.rays,
        elapsed: start.elapsed(),
        cancelled: rendered.cancelled,
    })
}

/// Draws a progress bar of `done` out of `total` paths on stderr until `finished`, once the
/// render has lasted half a second and only when stderr is a terminal.
fn show_progress(done: &AtomicU64, total: u64, finished: &AtomicBool) {
    let start = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    while !finished.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if bar.is_none()
            && start.elapsed() > std::time::Duration::from_millis(500)
            && std::io::stderr().is_terminal()
        {
            let style = indicatif::ProgressStyle::with_template(
                "{percent:>3}% [{bar:40}] {elapsed_precise} elapsed, ETA {eta} (GPU)",
            )
            .expect("the progress template is valid");
            bar = Some(indicatif::ProgressBar::new(total).with_style(style));
        }
        if let Some(bar) = &bar {
            bar.set_position(done.load(Ordering::Relaxed));
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
}

/// Applies `--spp`, `--width`, `--height` and `--seed` to the camera.
///
/// A new size keeps the shape of the file's pixels: the viewport's `aspect_ratio` is scaled by
/// the change of the image's width/height, so square pixels stay square (and a file whose
/// `aspectRatio` stretches its image stretches the new one alike). Given alone, `--width` or
/// `--height` keeps the file's width/height ratio, rounded to whole pixels.
fn apply_overrides(camera: &mut Camera, args: &RenderArgs) {
    if let Some(spp) = args.spp {
        camera.samples = spp;
    }
    if let Some(seed) = args.seed {
        camera.seed = seed;
    }
    let (w, h) = (camera.width as f64, camera.height as f64);
    let keep = |x: f64| (x.round() as u32).clamp(1, MAX_RESOLUTION);
    let (width, height) = match (args.width, args.height) {
        (None, None) => return,
        (Some(width), Some(height)) => (width, height),
        (Some(width), None) => (width, keep(width as f64 * h / w)),
        (None, Some(height)) => (keep(height as f64 * w / h), height),
    };
    let pixel_aspect = camera.aspect_ratio as f64 / (w / h);
    camera.aspect_ratio = (pixel_aspect * width as f64 / height as f64) as f32;
    (camera.width, camera.height) = (width, height);
}

/// A line on what was flattened, and how long flattening (mostly the BVH build) took.
fn describe(b: &SceneBuffers, took: std::time::Duration) -> String {
    let h = &b.header;
    format!(
        "flattened: {} primitives ({} bounded), {} lights, {} BVH nodes {} levels deep, in {:.3} ms",
        h.primitive_count,
        h.bounded_count,
        h.light_count,
        h.node_count,
        b.bvh_depth,
        took.as_secs_f64() * 1e3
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
    // On the GPU the time includes compiling the pipeline (seconds on a software adapter).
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
        let line = ["s.cfg", "--width", "100", "--spp", "3", "--seed", "9"];
        apply_overrides(&mut c, &args(&line));
        // 100 · 720 / 1280 = 56.25 → 56; the viewport follows, so pixels stay square.
        assert_eq!((c.width, c.height, c.samples, c.seed), (100, 56, 3, 9));
        assert!(
            (c.aspect_ratio - 100.0 / 56.0).abs() < 1e-6,
            "{}",
            c.aspect_ratio
        );
        let mut c = camera();
        apply_overrides(&mut c, &args(&["s.cfg", "--height", "90"]));
        assert_eq!((c.width, c.height), (160, 90));
        assert!((c.aspect_ratio - 16.0 / 9.0).abs() < 1e-6);
    }

    #[test]
    fn both_sizes_win_and_keep_the_pixel_shape() {
        let mut c = camera();
        apply_overrides(&mut c, &args(&["s.cfg", "--width", "64", "--height", "64"]));
        assert_eq!((c.width, c.height), (64, 64));
        assert!(
            (c.aspect_ratio - 1.0).abs() < 1e-6,
            "square pixels stay square"
        );
        // A file whose aspectRatio is twice its image's ratio keeps pixels twice as wide.
        let mut c = camera();
        c.aspect_ratio = 2.0 * 1280.0 / 720.0;
        apply_overrides(&mut c, &args(&["s.cfg", "--width", "30", "--height", "10"]));
        assert!((c.aspect_ratio - 6.0).abs() < 1e-5, "{}", c.aspect_ratio);
    }

    #[test]
    fn no_size_override_leaves_the_viewport_alone() {
        let mut c = camera();
        c.aspect_ratio = 1.5;
        apply_overrides(&mut c, &args(&["s.cfg", "--spp", "2"]));
        assert_eq!(
            (c.width, c.height, c.aspect_ratio, c.samples),
            (1280, 720, 1.5, 2)
        );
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
