//! `raytracer render SCENE -o OUT`: checks the output, loads a scene, applies the command-line
//! overrides, flattens it, renders it through the facade on the chosen backend while the
//! progress is drawn, and writes the image atomically. Ctrl-C stops after the current pass and
//! saves the samples so far. It is glue: each step is a library call.

use super::backend::{self, Backend};
use super::features::{FeatureArgs, Finished, Plan};
use super::output::{default_output, refuse_inputs};
use super::progress::with_progress;
use super::shard::ShardArgs;
use super::stages::{building, ModelProgress};
use crate::film::{check_output, write_image, write_layers};
use crate::layout::{flatten, SceneBuffers};
use crate::render::{Progress, Rendered, Request, MAX_THREADS};
use crate::scene::{self, Camera, LoadedScene, MAX_RESOLUTION, MAX_SAMPLES};
use anyhow::Context;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Exit code of a render stopped by Ctrl-C (its image holds the samples completed), as a shell
/// reports a process ended by SIGINT.
pub(super) const EXIT_INTERRUPTED: u8 = 130;

/// Arguments of `raytracer render`.
#[derive(Debug, Clone, clap::Args)]
pub struct RenderArgs {
    /// The scene file to render.
    pub scene: PathBuf,
    /// The image to write: .png (8-bit sRGB), .ppm (binary P6) or .exr (linear radiance).
    /// Default: the scene file's name with .png, in the current directory. Checked before any
    /// work; never the scene file or a file it includes.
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
    /// Samples per pixel, instead of the scene's `samples` (at most `scene::MAX_SAMPLES`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SAMPLES as i64))]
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
    /// CPU worker threads, 1 to 1024 (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u32>,
    /// Print what was flattened (primitives, lights, BVH) and, on the GPU, the adapter, its
    /// backend and limits, before rendering.
    #[arg(short, long)]
    pub verbose: bool,
    #[command(flatten)]
    pub features: FeatureArgs,
    #[command(flatten)]
    pub shard: ShardArgs,
}

/// Runs `raytracer render`.
pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    // Sample ranges, regions, frames, resuming and checkpoints: partial renders and their files.
    if args.shard.is_asked_for(args.output.as_deref()) {
        return super::shard::run(args);
    }
    // The output is checked before any work, so a typo costs nothing.
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.scene));
    let format = check_output(&output)?;
    // Before any rendering too: AOVs need an EXR, a denoiser its library.
    let plan = args.features.prepare(&output, format)?;
    // Installed before any work, so that an early Ctrl-C ends the run cleanly too.
    let progress = Arc::new(Progress::new());
    let saving = Arc::new(AtomicBool::new(false));
    handle_interrupts(&progress, &saving);

    let loaded = load(&args.scene)?;
    refuse_inputs(&output, &loaded.sources)?;
    let mut scene = loaded.scene;
    apply_overrides(&mut scene.camera, args);
    let start = Instant::now();
    let triangles = scene.meshes.iter().map(|m| m.triangles.len() as u64).sum();
    let primitives = (scene.objects.len() + scene.instances.len()) as u64;
    let buffers = building(triangles, primitives, || flatten(&scene))
        .with_context(|| format!("{}", args.scene.display()))?;
    if args.verbose {
        eprintln!("{}", describe(&buffers, start.elapsed().as_secs_f64()));
    }
    let request = Request {
        features: plan.needs_features(),
        ..Request::full(&buffers.header)
    };
    let options = backend::Options {
        backend: args.backend,
        adapter: args.adapter.as_deref(),
        threads: args.threads.map(|t| t as usize),
        verbose: args.verbose,
    };
    let mut renderer = backend::open(&options, buffers)?;
    let name = renderer.backend();
    let rendered = with_progress(&progress, request.paths(), name, || {
        renderer.render(&request, &progress)
    })?;
    report_counts(&rendered);
    if rendered.samples() == 0 {
        anyhow::bail!("interrupted before the first pass finished; nothing written");
    }
    saving.store(true, Ordering::Relaxed);
    let finished = write(&plan, &rendered, &output)?;
    let mut report = summary(&output, &rendered, request.samples.end, name) + "\n";
    if let Some(time) = finished.and_then(|f| f.denoise_time) {
        report += &format!(
            "denoised with Open Image Denoise in {:.2} s\n",
            time.as_secs_f64()
        );
    }
    super::print::print(&report)?;
    Ok(if rendered.cancelled {
        ExitCode::from(EXIT_INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    })
}

/// Writes the image: the film as it is, or, when the plan asks for feature buffers, the image
/// the plan makes of the film and its features (denoised, with AOV layers).
pub(super) fn write(
    plan: &Plan,
    rendered: &Rendered,
    output: &Path,
) -> anyhow::Result<Option<Finished>> {
    let film = &rendered.film;
    let Some(features) = rendered.features.as_ref().filter(|_| plan.needs_features()) else {
        write_image(film, output)?;
        return Ok(None);
    };
    let features = features.means(film.counts());
    let finished = plan.finish(film.mean(), Some(&features))?;
    let layers = plan.layers(&finished, Some(&features));
    write_layers(&layers, film.width(), film.height(), output)?;
    Ok(Some(finished))
}

/// Loads the scene file, printing its warnings; its errors are printed and end the run.
pub(super) fn load(path: &Path) -> anyhow::Result<LoadedScene> {
    let models = ModelProgress::new();
    match scene::load_file_reporting(path, &|name, done, total| models.report(name, done, total)) {
        Ok(loaded) => {
            eprint!("{}", loaded.rendered_warnings());
            Ok(loaded)
        }
        Err(err) => {
            eprint!("{err}");
            anyhow::bail!("{}: invalid scene, nothing rendered", path.display());
        }
    }
}

/// Ctrl-C: the first cancels the render at the end of the current pass (the samples so far
/// are saved); a second, while still rendering, ends the process without writing anything.
pub(super) fn handle_interrupts(progress: &Arc<Progress>, saving: &Arc<AtomicBool>) {
    let (progress, saving) = (progress.clone(), saving.clone());
    let handler = move || {
        if saving.load(Ordering::Relaxed) {
            return;
        }
        if progress.is_cancelled() {
            eprintln!("\ninterrupted again: stopping without writing an image");
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
        progress.cancel();
        eprintln!(
            "\ninterrupted: saving the samples of the passes finished (Ctrl-C again to quit \
             without saving)"
        );
    };
    // A second handler cannot be installed in one process; the render then simply cannot be
    // interrupted gracefully, which is no reason to refuse it.
    if let Err(err) = ctrlc::set_handler(handler) {
        eprintln!("note: Ctrl-C will not save a partial image: {err}");
    }
}

/// Warnings for samples dropped as invalid and for BVH traversals that overflowed: neither
/// happens in a correct render, and neither may go unnoticed.
pub(super) fn report_counts(r: &Rendered) {
    for warning in count_warnings(r) {
        eprintln!("warning: {warning}");
    }
}

/// The lines of `report_counts`.
fn count_warnings(r: &Rendered) -> Vec<String> {
    let mut lines = Vec::new();
    if r.invalid_samples > 0 {
        lines.push(format!(
            "{} samples had a NaN, infinite or negative radiance and were dropped (added as \
             black)",
            r.invalid_samples
        ));
    }
    if r.overflows > 0 {
        lines.push(format!(
            "{} ray traversals overflowed the BVH stack (sized for the scene's deepest tree) \
             and skipped part of the tree; geometry may be missing from the image",
            r.overflows,
        ));
    }
    lines
}

/// Applies `--spp`, `--width`, `--height` and `--seed` to the camera.
///
/// A new size keeps the shape of the file's pixels: the viewport's `aspect_ratio` is scaled by
/// the change of the image's width/height, so square pixels stay square (and a file whose
/// `aspectRatio` stretches its image stretches the new one alike). Given alone, `--width` or
/// `--height` keeps the file's width/height ratio, rounded to whole pixels.
pub(super) fn apply_overrides(camera: &mut Camera, args: &RenderArgs) {
    if let Some(spp) = args.spp {
        camera.samples = spp;
    }
    if let Some(seed) = args.seed {
        camera.seed = seed;
    }
    camera.resize(args.width, args.height, MAX_RESOLUTION);
}

/// A line on what was flattened, and how long it took.
pub(super) fn describe(b: &SceneBuffers, secs: f64) -> String {
    let h = &b.header;
    format!(
        "flattened in {:.3} ms: {} primitives ({} bounded), {} lights, {} BVH nodes, {} levels deep",
        secs * 1e3,
        h.primitive_count,
        h.bounded_count,
        h.light_count,
        h.node_count,
        b.bvh_depth,
    )
}

/// The closing line: what was written, and how fast.
pub(super) fn summary(output: &Path, r: &Rendered, requested: u32, backend: &str) -> String {
    let f = &r.film;
    let secs = r.elapsed.as_secs_f64().max(1e-9);
    let pixel_samples = f.width() as f64 * f.height() as f64 * r.samples() as f64;
    let interrupted = if r.cancelled {
        format!(" (interrupted: {} of {requested} samples)", r.samples())
    } else {
        String::new()
    };
    format!(
        "wrote {}: {}x{}, {} spp{interrupted} on the {backend} in {secs:.2} s: {:.3} M samples/s, \
         {:.3} M rays/s",
        output.display(),
        f.width(),
        f.height(),
        r.samples(),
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
            shutter: [0.0, 1.0],
            path: crate::scene::CameraPath::STILL,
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
    fn invalid_samples_and_overflows_are_reported_only_when_there_are_any() {
        let mut r = Rendered {
            film: crate::film::Film::new(crate::render::Region::full(1, 1)),
            rays: 0,
            invalid_samples: 0,
            overflows: 0,
            cancelled: false,
            elapsed: std::time::Duration::ZERO,
            features: None,
        };
        assert!(count_warnings(&r).is_empty());
        (r.invalid_samples, r.overflows) = (3, 7);
        assert_eq!(
            count_warnings(&r),
            [
                "3 samples had a NaN, infinite or negative radiance and were dropped (added as \
                 black)",
                "7 ray traversals overflowed the BVH stack (sized for the scene's deepest tree) \
                 and skipped part of the tree; geometry may be missing from the image"
            ]
        );
    }

    #[test]
    fn zero_sizes_and_samples_are_refused_by_the_parser() {
        for bad in [
            ["--spp", "0"],
            ["--spp", "1048577"],
            ["--width", "0"],
            ["--height", "20000"],
            ["--threads", "0"],
            ["--threads", "4000000000"],
        ] {
            let line = std::iter::once("render").chain(["s.cfg"]).chain(bad);
            assert!(Wrapper::try_parse_from(line).is_err(), "{bad:?}");
        }
    }
}
