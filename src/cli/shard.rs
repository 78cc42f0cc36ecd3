//! `render`'s options for renders beyond one run: a range of samples (`--samples`), a crop
//! (`--region`), a frame of an animation (`--frame`), a scheduler's shard (`--shard-from-env`,
//! `--shard`), a partial render (`--partial`), resuming one (`--resume`) and periodic
//! checkpoints (`--checkpoint-every`). `run` turns them into jobs (`Job`: a frame, samples, a
//! region, an output) and renders each through `checkpoint`; the shard logic is the library's
//! (`crate::shard`).

use super::backend;
use super::checkpoint::{self, Owner, Totals};
use super::output::{default_output, refuse_inputs};
use super::progress::with_progress;
use super::render::{
    apply_overrides, describe, handle_interrupts, load, report_counts, summary, write, RenderArgs,
    EXIT_INTERRUPTED,
};
use crate::film::{check_output, OutputFormat};
use crate::layout::flatten;
use crate::render::{Progress, Region, Rendered};
use crate::scene::Scene;
use crate::shard::meta::{PartialMeta, RENDERER};
use crate::shard::range::{format_samples, parse_region, parse_samples};
use crate::shard::work::{self, Split, Unit};
use crate::shard::{env, Partial, SceneHash, ShardIndex};
use anyhow::Context;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The options.
#[derive(Debug, Clone, Default, clap::Args)]
#[command(next_help_heading = "Partial renders, shards and animation")]
pub struct ShardArgs {
    /// Render only the samples A..B of each pixel (absolute indices, B at most the samples per
    /// pixel) and write a partial render: an .exr of the exact sums, for `raytracer merge`.
    #[arg(long, value_name = "A..B", value_parser = parse_samples)]
    pub samples: Option<Range<u32>>,
    /// Render only the pixels X,Y,W,H (columns X to X+W-1, rows Y to Y+H-1 from the top) and
    /// write a partial render.
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_region)]
    pub region: Option<Region>,
    /// Render frame N of the scene's animation (`frames`, `orbit`, `keyframes`; default 0).
    /// `{frame}` in the output's name becomes the frame number.
    #[arg(long, value_name = "N")]
    pub frame: Option<u32>,
    /// Write a partial render even of every sample of the whole image.
    #[arg(long)]
    pub partial: bool,
    /// Continue the partial render PARTIAL (a checkpoint, an interrupted or killed render):
    /// render the samples it lacks, with its settings (frame, samples, region, size, seed) unless
    /// given. Without -o, it is written back in place.
    #[arg(long, value_name = "PARTIAL")]
    pub resume: Option<PathBuf>,
    /// Write the samples so far as a partial render every DURATION (90s, 5m, 1h, 500ms): the
    /// output itself when it is a partial render, else OUT.partial.exr beside it (removed once
    /// the image is written). A render whose checkpoint exists continues from it.
    #[arg(long, value_name = "DURATION", value_parser = parse_duration)]
    pub checkpoint_every: Option<Duration>,
    /// Render this task's shard of the work, from the scheduler's variables: a Slurm job array
    /// (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT) or a Kubernetes Indexed Job
    /// (JOB_COMPLETION_INDEX, with --shard-count).
    #[arg(long, conflicts_with = "shard")]
    pub shard_from_env: bool,
    /// Render shard I of N (I from 0), as a scheduler's task would.
    #[arg(long, value_name = "I/N", value_parser = ShardIndex::parse)]
    pub shard: Option<ShardIndex>,
    /// The number of shards, for a scheduler that does not say (a Kubernetes Indexed Job's
    /// .spec.completions).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub shard_count: Option<u32>,
    /// What shards split: `samples` (ranges of one frame's samples) or `frames` (the frames of
    /// the animation, dealt out in turn; `{frame}` in the output names each).
    #[arg(long, value_enum, default_value_t = SplitBy::Samples)]
    pub split: SplitBy,
    /// With `--split frames`: the sample shards of each frame (each a partial render, `{shard}`
    /// in the output names them).
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub shards_per_frame: u32,
}

/// `--split`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum SplitBy {
    #[default]
    Samples,
    Frames,
}

impl ShardArgs {
    /// Whether any of the options is given (or the output's name is a template), so that the
    /// render is `run` here.
    pub fn is_asked_for(&self, output: Option<&Path>) -> bool {
        self.samples.is_some()
            || self.region.is_some()
            || self.frame.is_some()
            || self.partial
            || self.resume.is_some()
            || self.checkpoint_every.is_some()
            || self.shard_from_env
            || self.shard.is_some()
            || output.is_some_and(work::is_template)
    }

    /// This task's shard, if it is one.
    fn task(&self) -> anyhow::Result<Option<ShardIndex>> {
        if self.shard_from_env {
            let var = |name: &str| std::env::var(name).ok();
            return Ok(Some(env::from_env(&var, self.shard_count)?));
        }
        if let (Some(task), Some(count)) = (self.shard, self.shard_count) {
            if task.count != count {
                anyhow::bail!(
                    "--shard {}/{} disagrees with --shard-count {count}",
                    task.index,
                    task.count
                );
            }
        }
        Ok(self.shard)
    }

    fn split(&self) -> Split {
        match self.split {
            SplitBy::Samples => Split::Samples,
            SplitBy::Frames => Split::Frames {
                shards_per_frame: self.shards_per_frame,
            },
        }
    }
}

/// `90s`, `5m`, `1h`, `500ms`, `1.5s` (a bare number is seconds): above zero.
pub fn parse_duration(text: &str) -> Result<Duration, String> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale = match unit {
        "" | "s" => 1.0,
        "ms" => 1e-3,
        "m" | "min" => 60.0,
        "h" => 3600.0,
        _ => return Err(format!("`{text}`: the unit is ms, s, m or h")),
    };
    let n: f64 = number
        .parse()
        .map_err(|_| format!("`{text}` is not a duration such as 90s, 5m, 1h or 500ms"))?;
    let secs = n * scale;
    if !(secs.is_finite() && secs > 0.0 && secs < 1e9) {
        return Err(format!("`{text}`: give a duration above zero"));
    }
    Ok(Duration::from_secs_f64(secs))
}

/// One image or partial render of the task.
struct Job {
    unit: Unit,
    region: Region,
    requested: Range<u32>,
    output: PathBuf,
    /// A partial render (its own checkpoint), or an image.
    partial: bool,
    /// Where its samples are checkpointed, and continued from when it exists.
    checkpoint: Option<PathBuf>,
    /// What it continues from, read before any work: the partial, its file, and whether the
    /// user named it (`--resume`) rather than it being found at the checkpoint's path.
    resumed: Option<(Partial, PathBuf, bool)>,
}

impl Job {
    /// The paths it will trace.
    fn paths(&self) -> u64 {
        let held = self
            .resumed
            .as_ref()
            .map_or(self.requested.start, |(p, _, _)| p.meta.samples.end);
        self.region.pixels() * u64::from(self.requested.end.saturating_sub(held))
    }
}

/// Runs `raytracer render` with the options of this module.
pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    let s = &args.shard;
    let resume = match &s.resume {
        Some(path) => Some(Partial::read(path).context("cannot resume")?),
        None => None,
    };
    let args = &adopt(args, resume.as_ref().map(|p| &p.meta));
    let progress = Arc::new(Progress::new());
    let saving = Arc::new(AtomicBool::new(false));
    handle_interrupts(&progress, &saving);

    let loaded = load(&args.scene)?;
    let mut scene = loaded.scene;
    apply_overrides(&mut scene.camera, args);
    let task = s.task()?;
    let jobs = plan(args, &scene, task, resume)?;
    for job in &jobs {
        refuse_inputs(&job.output, &loaded.sources)?;
    }
    let total: u64 = jobs.iter().map(Job::paths).sum();
    let options = backend::Options {
        backend: args.backend,
        adapter: args.adapter.as_deref(),
        threads: args.threads.map(|t| t as usize),
        verbose: args.verbose,
    };
    let mut frames = FrameRenderer::new(&options, &scene, args.verbose);
    let first = jobs.first().expect("a task has a job");
    frames.open(&mut scene, first.unit.frame)?;
    let name = frames.backend();
    let render_id = render_id();
    let mut interrupted = false;
    with_progress(&progress, total, name, || -> anyhow::Result<()> {
        for job in jobs {
            frames.open(&mut scene, job.unit.frame)?;
            let done = render_job(args, job, &mut frames, &progress, &saving, &render_id)?;
            if done.cancelled {
                interrupted = true;
                break;
            }
        }
        Ok(())
    })?;
    Ok(if interrupted {
        ExitCode::from(EXIT_INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    })
}

/// The arguments with the settings of the partial being resumed where they give none.
fn adopt(args: &RenderArgs, resumed: Option<&PartialMeta>) -> RenderArgs {
    let mut args = args.clone();
    let Some(m) = resumed else { return args };
    args.spp.get_or_insert(m.spp);
    args.seed.get_or_insert(m.seed);
    if args.width.is_none() && args.height.is_none() {
        (args.width, args.height) = (Some(m.width), Some(m.height));
    }
    let s = &mut args.shard;
    s.frame.get_or_insert(m.frame);
    if args.output.is_none() {
        args.output = s.resume.clone();
    }
    args
}

/// The jobs of this task, every output checked before any work.
fn plan(
    args: &RenderArgs,
    scene: &Scene,
    task: Option<ShardIndex>,
    mut resume: Option<Partial>,
) -> anyhow::Result<Vec<Job>> {
    let s = &args.shard;
    let camera = &scene.camera;
    let (frames, spp) = (camera.path.frames, camera.samples);
    if s.split == SplitBy::Frames && task.is_some() && s.frame.is_some() {
        anyhow::bail!("--split frames renders the frames of this task's shard; leave out --frame");
    }
    let frame = s.frame.unwrap_or(0);
    if frame >= frames {
        anyhow::bail!(
            "--frame {frame} is past the scene's {frames} frame{} (0 to {})",
            if frames == 1 { "" } else { "s" },
            frames - 1
        );
    }
    if task.is_some() && s.samples.is_some() && s.split == SplitBy::Samples {
        anyhow::bail!("--samples and a shard both choose the samples: give one");
    }
    let units = work::units(task, s.split(), frames, frame, spp)?;
    let image = Region::full(camera.width, camera.height);
    let template = args
        .output
        .clone()
        .unwrap_or_else(|| default_template(&args.scene, s, &units));
    if units.len() > 1 && !work::is_template(&template) {
        anyhow::bail!(
            "{}: this task renders {} images; put {{frame}} (and {{shard}}) in the output's name",
            template.display(),
            units.len()
        );
    }
    let resumed_meta = resume.as_ref().map(|p| p.meta.clone());
    let resumed = resumed_meta.as_ref();
    let mut jobs: Vec<Job> = Vec::with_capacity(units.len());
    for unit in units {
        let requested = (s.samples.clone())
            .or_else(|| resumed.map(|m| m.requested.clone()))
            .unwrap_or_else(|| unit.samples.clone());
        if requested.end > spp {
            anyhow::bail!(
                "--samples {} reaches past the render's {spp} samples per pixel (--spp sets them)",
                format_samples(&requested)
            );
        }
        let region = s.region.or(resumed.map(|m| m.region)).unwrap_or(image);
        if !image.contains(&region) {
            anyhow::bail!(
                "--region {region} is not part of the {}x{} image",
                image.width,
                image.height
            );
        }
        let output = work::expand(&template, unit.frame, unit.shard);
        let format = check_output(&output)?;
        let whole = requested == (0..spp) && region == image;
        // Asked for, or implied: a range, a crop, a shard, or a partial resumed in place.
        let partial = s.partial
            || s.samples.is_some()
            || s.region.is_some()
            || !whole
            || unit.sharded
            || s.resume.as_deref() == Some(output.as_path());
        if partial && format != OutputFormat::Exr {
            anyhow::bail!(
                "{}: a partial render ({}) is written as OpenEXR; name an .exr output, and merge \
                 the parts into an image with `raytracer merge`",
                output.display(),
                describe_part(&requested, &region, spp)
            );
        }
        if (partial || s.checkpoint_every.is_some() || s.resume.is_some())
            && (args.features.denoise || !args.features.aov.is_empty())
        {
            anyhow::bail!(
                "--aov and --denoise need the feature buffers of every sample, which partial \
                 renders and checkpoints do not keep: render the image in one run"
            );
        }
        if jobs.iter().any(|j| j.output == output) {
            anyhow::bail!(
                "{}: two of this task's images would have this name",
                output.display()
            );
        }
        let checkpoint = match (partial, s.checkpoint_every) {
            (true, _) => Some(output.clone()),
            (false, Some(_)) => Some(output.with_extension("partial.exr")),
            (false, None) => None,
        };
        jobs.push(Job {
            unit,
            region,
            requested,
            output,
            partial,
            checkpoint,
            resumed: resume
                .take()
                .zip(s.resume.clone())
                .map(|(p, path)| (p, path, true)),
        });
    }
    for job in &mut jobs {
        if let (None, Some(path)) = (&job.resumed, &job.checkpoint) {
            let found = checkpoint::existing(Some(path))?;
            job.resumed = found.map(|p| (p, path.clone(), false));
        }
    }
    Ok(jobs)
}

/// `scene.png`, or `scene.partial.exr` for a part, with `-{frame}` and `-{shard}` as the units
/// need.
fn default_template(scene: &Path, s: &ShardArgs, units: &[Unit]) -> PathBuf {
    let base = default_output(scene);
    let stem = base
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let frames = s.frame.is_some() || units.len() > 1 || s.split == SplitBy::Frames;
    let shards = units.iter().any(|u| u.sharded);
    let partial = shards || s.partial || s.samples.is_some() || s.region.is_some();
    let mut name = stem;
    if frames {
        name += "-{frame}";
    }
    if shards {
        name += "-{shard}";
    }
    name += if partial { ".partial.exr" } else { ".png" };
    PathBuf::from(name)
}

/// `samples 0..256 of 1024 over the whole image`, for messages.
fn describe_part(samples: &Range<u32>, region: &Region, spp: u32) -> String {
    format!(
        "samples {} of {spp} over the pixels {region}",
        format_samples(samples)
    )
}

/// A fresh id for this render: 16 hexadecimal digits from the time, the process and the host.
fn render_id() -> String {
    use sha2::{Digest, Sha256};
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
    let mut h = Sha256::new();
    h.update(now.to_le_bytes());
    h.update(std::process::id().to_le_bytes());
    h.update(host.as_bytes());
    h.finalize()[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The renderer of the frame being rendered, made anew when the frame changes.
struct FrameRenderer<'a> {
    options: &'a backend::Options<'a>,
    verbose: bool,
    /// The scene's camera (its settings: size, samples, seed).
    camera: crate::scene::Camera,
    current: Option<(u32, SceneHash, crate::render::Renderer)>,
}

impl<'a> FrameRenderer<'a> {
    fn new(options: &'a backend::Options<'a>, scene: &Scene, verbose: bool) -> FrameRenderer<'a> {
        FrameRenderer {
            options,
            verbose,
            camera: scene.camera.at_frame(0),
            current: None,
        }
    }

    /// Makes the renderer of `frame` of `scene` (its camera moved there, then put back).
    fn open(&mut self, scene: &mut Scene, frame: u32) -> anyhow::Result<()> {
        if self.current.as_ref().is_some_and(|c| c.0 == frame) {
            return Ok(());
        }
        self.current = None;
        let still = scene.camera.at_frame(frame);
        let moving = std::mem::replace(&mut scene.camera, still);
        let start = Instant::now();
        let flattened = flatten(scene);
        scene.camera = moving;
        let buffers = flattened.with_context(|| format!("frame {frame}"))?;
        if self.verbose {
            eprintln!("{}", describe(&buffers, start.elapsed().as_secs_f64()));
        }
        let hash = SceneHash::of(&buffers, frame);
        let renderer = backend::open(self.options, buffers)?;
        self.current = Some((frame, hash, renderer));
        Ok(())
    }

    fn backend(&self) -> &'static str {
        self.current.as_ref().map_or("CPU", |c| c.2.backend())
    }
}

/// Renders one job to its output: continues what it resumes, checkpoints, writes the partial
/// or the image.
fn render_job(
    args: &RenderArgs,
    job: Job,
    frames: &mut FrameRenderer<'_>,
    progress: &Progress,
    saving: &AtomicBool,
    render_id: &str,
) -> anyhow::Result<Totals> {
    let camera = &frames.camera;
    let (width, height, spp, seed) = (camera.width, camera.height, camera.samples, camera.seed);
    let (_, hash, renderer) = frames.current.as_mut().expect("opened for the job");
    let meta = PartialMeta {
        renderer: RENDERER.to_string(),
        scene_hash: *hash,
        seed,
        frame: job.unit.frame,
        width,
        height,
        spp,
        region: job.region,
        requested: job.requested.clone(),
        samples: job.requested.start..job.requested.start,
        render_id: render_id.to_string(),
        rendered_on: backend_name(renderer),
        scene: args.scene.display().to_string(),
    };
    let mut owner = Owner::new(render_id);
    let partial = match job.resumed {
        Some((resumed, source, explicit)) => {
            checkpoint::continue_from(resumed, &meta, &source, explicit, &mut owner)?
        }
        None => Partial {
            film: crate::film::Film::new(job.region),
            meta,
        },
    };
    let every = args.shard.checkpoint_every;
    let features = !job.partial && (!args.features.aov.is_empty() || args.features.denoise);
    let (partial, totals) = checkpoint::render_rest(
        renderer,
        partial,
        progress,
        checkpoint::Schedule {
            every,
            path: job.checkpoint.as_deref().filter(|_| every.is_some()),
            owner: &owner,
            saving,
            features,
        },
    )?;
    let rendered = Rendered {
        film: partial.film.clone(),
        rays: totals.rays,
        invalid_samples: totals.invalid,
        overflows: totals.overflows,
        cancelled: totals.cancelled,
        elapsed: totals.elapsed,
        features: totals.features.clone(),
    };
    report_counts(&rendered);
    saving.store(true, Ordering::Relaxed);
    let out = Output {
        path: &job.output,
        partial: job.partial,
        checkpoint: job.checkpoint.as_deref(),
    };
    let result = finish(args, &out, &partial, &rendered, &owner);
    saving.store(false, Ordering::Relaxed);
    result?;
    Ok(totals)
}

/// Where a job writes.
struct Output<'a> {
    path: &'a Path,
    /// Whether the output is a partial render.
    partial: bool,
    checkpoint: Option<&'a Path>,
}

/// The backend's name for the metadata: "CPU", or "GPU " and the adapter's name.
fn backend_name(renderer: &crate::render::Renderer) -> String {
    match renderer {
        crate::render::Renderer::Cpu(_) => "CPU".to_string(),
        #[cfg(feature = "gpu")]
        crate::render::Renderer::Gpu(gpu) => format!("GPU {}", gpu.gpu().info.name),
    }
}

/// Writes the job's output: the partial (through its owner), or the image, then removes the
/// checkpoint of a finished image (an interrupted one keeps it, to be continued).
fn finish(
    args: &RenderArgs,
    out: &Output<'_>,
    partial: &Partial,
    rendered: &Rendered,
    owner: &Owner,
) -> anyhow::Result<()> {
    let m = &partial.meta;
    let backend = if m.rendered_on.starts_with("GPU") {
        "GPU"
    } else {
        "CPU"
    };
    if out.partial {
        checkpoint::write(partial, out.path, owner)?;
        let unfinished = if m.is_finished() {
            String::new()
        } else {
            format!(
                " (unfinished: samples {} of its {}; run the same command to continue)",
                format_samples(&m.samples),
                format_samples(&m.requested)
            )
        };
        println!(
            "wrote {}: partial render of {} (frame {}, {}x{}) on the {backend} in {:.2} s{unfinished}",
            out.path.display(),
            describe_part(&m.samples, &m.region, m.spp),
            m.frame,
            m.width,
            m.height,
            rendered.elapsed.as_secs_f64(),
        );
        return Ok(());
    }
    if m.samples.is_empty() {
        anyhow::bail!("interrupted before the first pass finished; nothing written");
    }
    let format = check_output(out.path)?;
    let plan = args.features.prepare(out.path, format)?;
    if let (Some(path), false) = (out.checkpoint, m.is_finished()) {
        checkpoint::write(partial, path, owner)?;
        eprintln!(
            "checkpoint: {} (run the same command to continue)",
            path.display()
        );
    }
    write(&plan, rendered, out.path)?;
    if let (Some(path), true) = (out.checkpoint, m.is_finished()) {
        checkpoint::remove(path, owner)?;
    }
    println!(
        "{}",
        summary(out.path, rendered, m.requested.len() as u32, backend)
    );
    Ok(())
}
