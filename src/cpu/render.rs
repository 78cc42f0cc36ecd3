//! The CPU tile driver: renders a range of sample indices over the whole image, in passes of a
//! few samples per pixel, each pass parallel over 16×16 tiles. It knows nothing of how one
//! sample is traced (that is `crate::cpu::trace_sample`), only that a sample is a pure function
//! of the buffers, the pixel and the absolute sample index.
//!
//! Determinism: every pixel's sum is built in sample order, one addition per sample, whatever
//! the thread count or the order in which tiles finish; the pass size depends on the image size
//! alone. So one seed gives one film, bit for bit.

use super::Sample;
use crate::film::features::{FeatureFilm, FeaturePixel};
use crate::film::Film;
use crate::layout::SceneBuffers;
use glam::Vec3;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Side of a square tile in pixels.
const TILE: u32 = 16;
/// Pixel-samples a pass aims at, so that small images do not pay a pass per sample.
const PASS_WORK: u64 = 1 << 16;
/// Renders shorter than this never show a progress bar.
const PROGRESS_DELAY: Duration = Duration::from_millis(500);

/// How to run a CPU render.
#[derive(Debug, Clone, Default)]
pub struct RenderOptions {
    /// Worker threads; None uses every core.
    pub threads: Option<usize>,
    /// Show a progress bar on stderr (only when stderr is a terminal, and only once the render
    /// has lasted `PROGRESS_DELAY`).
    pub progress: bool,
    /// Set from elsewhere (a Ctrl-C handler) to stop after the current pass; the film then holds
    /// the samples of the passes completed.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Gather the feature buffers (albedo, normal, depth) too, into `Rendered::features`.
    pub features: bool,
}

/// A finished (or cancelled) render and what it cost.
#[derive(Debug, Clone)]
pub struct Rendered {
    pub film: Film,
    /// Rays traced, over all samples.
    pub rays: u64,
    /// Wall-clock time of the render.
    pub elapsed: Duration,
    /// The render stopped early on the cancel flag.
    pub cancelled: bool,
    /// The feature sums of the same samples, when `RenderOptions::features` asked for them.
    pub features: Option<FeatureFilm>,
}

/// Renders the samples `samples` (absolute sample indices) of every pixel with the path tracer.
pub fn render(buffers: &SceneBuffers, samples: Range<u32>, opts: &RenderOptions) -> Film {
    render_counted(buffers, samples, opts).film
}

/// `render`, with the ray count, the time taken and whether it was cancelled.
pub fn render_counted(
    buffers: &SceneBuffers,
    samples: Range<u32>,
    opts: &RenderOptions,
) -> Rendered {
    render_with(buffers, samples, opts, &crate::cpu::trace_sample)
}

/// The driver over any per-sample function `trace(buffers, x, y, sample)`, (x, y) counted from
/// the top-left pixel.
pub fn render_with(
    buffers: &SceneBuffers,
    samples: Range<u32>,
    opts: &RenderOptions,
    trace: &TraceFn,
) -> Rendered {
    let start = Instant::now();
    let (width, height) = (buffers.header.width, buffers.header.height);
    let mut film = Film::new(width, height);
    let mut features = opts.features.then(|| FeatureFilm::new(width, height));
    let pixels = width as u64 * height as u64;
    let total = samples.len() as u64;
    let per_pass = (PASS_WORK / pixels.max(1)).clamp(1, u32::MAX as u64) as u32;
    let tiles = tiles(width, height);
    let rays = AtomicU64::new(0);
    let progress = progress_bar(pixels * total);
    let mut cancelled = false;

    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        pool = pool.num_threads(n.max(1));
    }
    let pool = pool.build().expect("a rayon thread pool can be built");

    let mut next = samples.start;
    while next < samples.end {
        if opts
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            cancelled = true;
            break;
        }
        let pass = next..samples.end.min(next.saturating_add(per_pass));
        let sums: Vec<TileSums> = pool.install(|| {
            tiles
                .par_iter()
                .map(|tile| {
                    let sums = render_tile(buffers, &film, features.as_ref(), tile, &pass, trace);
                    rays.fetch_add(sums.rays, Ordering::Relaxed);
                    progress.inc(tile.pixels() * pass.len() as u64);
                    sums
                })
                .collect()
        });
        for (tile, sums) in tiles.iter().zip(sums) {
            tile.scatter(&mut film, &sums.radiance);
            if let Some(features) = &mut features {
                tile.scatter_features(features, &sums.features);
            }
        }
        film.samples += pass.len() as u32;
        next = pass.end;
        if opts.progress
            && progress.is_hidden()
            && start.elapsed() > PROGRESS_DELAY
            && std::io::stderr().is_terminal()
        {
            progress.set_draw_target(ProgressDrawTarget::stderr());
        }
    }
    progress.finish_and_clear();
    Rendered {
        film,
        rays: rays.into_inner(),
        elapsed: start.elapsed(),
        cancelled,
        features,
    }
}

/// One sample: `trace(buffers, x, y, sample)`, (x, y) from the top-left pixel.
pub type TraceFn = dyn Fn(&SceneBuffers, u32, u32, u32) -> Sample + Sync;

/// A rectangle of pixels: columns `x0..x1`, rows `y0..y1`.
#[derive(Debug, Clone, Copy)]
struct Tile {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl Tile {
    fn pixels(&self) -> u64 {
        (self.x1 - self.x0) as u64 * (self.y1 - self.y0) as u64
    }

    /// The tile's pixels, row by row.
    fn each(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (self.y0..self.y1).flat_map(move |y| (self.x0..self.x1).map(move |x| (x, y)))
    }

    /// Writes the tile's sums (in `each` order) into `film`.
    fn scatter(&self, film: &mut Film, sums: &[[f32; 3]]) {
        for ((x, y), s) in self.each().zip(sums) {
            let i = film.index(x, y);
            film.sum[i] = *s;
        }
    }

    /// Writes the tile's feature sums (in `each` order) into `features`.
    fn scatter_features(&self, features: &mut FeatureFilm, sums: &[FeaturePixel]) {
        for ((x, y), s) in self.each().zip(sums) {
            let i = features.index(x, y);
            features.pixels[i] = *s;
        }
    }
}

/// A tile's sums after a pass, in `Tile::each` order: radiance, feature sums (empty when not
/// gathered), and the rays traced.
struct TileSums {
    radiance: Vec<[f32; 3]>,
    features: Vec<FeaturePixel>,
    rays: u64,
}

/// The tiles covering a `width × height` image, row by row.
fn tiles(width: u32, height: u32) -> Vec<Tile> {
    let mut out = Vec::new();
    for y0 in (0..height).step_by(TILE as usize) {
        for x0 in (0..width).step_by(TILE as usize) {
            out.push(Tile {
                x0,
                y0,
                x1: (x0 + TILE).min(width),
                y1: (y0 + TILE).min(height),
            });
        }
    }
    out
}

/// The tile's sums after adding the samples `pass` to the film's (and the feature film's, when
/// gathered) sums so far, in sample order.
fn render_tile(
    buffers: &SceneBuffers,
    film: &Film,
    features: Option<&FeatureFilm>,
    tile: &Tile,
    pass: &Range<u32>,
    trace: &TraceFn,
) -> TileSums {
    let mut out = TileSums {
        radiance: Vec::with_capacity(tile.pixels() as usize),
        features: Vec::new(),
        rays: 0,
    };
    for (x, y) in tile.each() {
        let mut sum = Vec3::from(film.sum[film.index(x, y)]);
        let mut feature = features.map(|f| f.pixels[f.index(x, y)]);
        for s in pass.clone() {
            let sample = trace(buffers, x, y, s);
            sum += sample.radiance;
            out.rays += u64::from(sample.rays);
            if let Some(pixel) = &mut feature {
                let f = &sample.features;
                pixel.add(
                    f.albedo.into(),
                    f.normal.into(),
                    f.hit.then_some(f.depth),
                    f.emission.into(),
                );
            }
        }
        out.radiance.push(sum.to_array());
        out.features.extend(feature);
    }
    out
}

/// A progress bar over `len` pixel-samples, hidden until `render_with` decides to show it.
fn progress_bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    let style = ProgressStyle::with_template(
        "{percent:>3}% [{bar:40}] {elapsed_precise} elapsed, ETA {eta}, {rate}",
    )
    .expect("the progress template is valid")
    .with_key(
        "rate",
        |state: &ProgressState, w: &mut dyn std::fmt::Write| {
            // The bar counts pixel-samples; shown in millions, as the closing summary does.
            let _ = write!(w, "{:.3} M samples/s", state.per_sec() / 1e6);
        },
    )
    .progress_chars("=> ");
    bar.set_style(style);
    bar
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::SceneHeader;

    fn buffers(width: u32, height: u32) -> SceneBuffers {
        SceneBuffers {
            header: SceneHeader {
                width,
                height,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    /// A stand-in tracer whose value depends on pixel and sample in a way that makes float
    /// sums order-sensitive (values of very different magnitudes).
    fn fake(_: &SceneBuffers, x: u32, y: u32, s: u32) -> Sample {
        let h =
            (x.wrapping_mul(73856093) ^ y.wrapping_mul(19349663) ^ s.wrapping_mul(83492791)) % 1000;
        let v = (h as f32 * 0.37).exp2() * 1e-30;
        Sample {
            radiance: Vec3::new(v, s as f32 * 0.1, 1.0 / (1.0 + h as f32)),
            rays: 1 + (h % 3),
            features: crate::cpu::Features {
                albedo: Vec3::splat(h as f32 / 1000.0),
                normal: Vec3::new(0.0, v, 1.0),
                depth: s as f32 * 1e-3 + h as f32,
                hit: !h.is_multiple_of(4),
                emission: Vec3::new(v, 0.0, 2.0),
            },
        }
    }

    #[test]
    fn the_film_does_not_depend_on_the_thread_count() {
        let b = buffers(37, 21);
        let run = |threads| {
            render_with(
                &b,
                3..40,
                &RenderOptions {
                    threads: Some(threads),
                    features: true,
                    ..Default::default()
                },
                &fake,
            )
        };
        let (one, many) = (run(1), run(4));
        assert_eq!(one.film.samples, 37);
        assert_eq!(one.rays, many.rays);
        assert!(one.features.is_some());
        assert_eq!(one.features, many.features);
        let bits = |f: &Film| {
            f.sum
                .iter()
                .flatten()
                .map(|c| c.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&one.film), bits(&many.film));
    }

    #[test]
    fn each_pixel_sums_its_samples_in_order() {
        let b = &buffers(20, 3);
        let opts = RenderOptions {
            features: true,
            ..Default::default()
        };
        let r = render_with(b, 5..9, &opts, &fake);
        let features = r.features.as_ref().unwrap();
        for (x, y) in [(0, 0), (19, 2), (7, 1)] {
            let mut sum = Vec3::ZERO;
            let mut pixel = FeaturePixel::default();
            for s in 5..9 {
                let sample = fake(b, x, y, s);
                sum += sample.radiance;
                let f = sample.features;
                pixel.add(
                    f.albedo.into(),
                    f.normal.into(),
                    f.hit.then_some(f.depth),
                    f.emission.into(),
                );
            }
            assert_eq!(r.film.sum[r.film.index(x, y)], sum.to_array());
            assert_eq!(features.pixels[features.index(x, y)], pixel);
        }
        let plain = render_with(b, 5..9, &RenderOptions::default(), &fake);
        assert!(plain.features.is_none());
        assert_eq!(plain.film, r.film, "gathering features changes no radiance");
        let rays: u64 = (0..20)
            .flat_map(|x| (0..3).map(move |y| (x, y)))
            .flat_map(|(x, y)| (5..9).map(move |s| fake(b, x, y, s).rays as u64))
            .sum();
        assert_eq!(r.rays, rays);
    }

    #[test]
    fn a_cancelled_render_keeps_whole_passes() {
        // A 256×256 image makes each pass one sample per pixel; the tracer raises the flag
        // while sample 2 is traced, so passes 0, 1 and 2 complete and the film holds 3 samples.
        let b = buffers(256, 256);
        let cancel = Arc::new(AtomicBool::new(false));
        let flag = cancel.clone();
        let trace = move |_: &SceneBuffers, _: u32, _: u32, s: u32| {
            if s == 2 {
                flag.store(true, Ordering::Relaxed);
            }
            Sample {
                radiance: Vec3::ONE,
                rays: 1,
                features: Default::default(),
            }
        };
        let opts = RenderOptions {
            cancel: Some(cancel.clone()),
            ..Default::default()
        };
        let r = render_with(&b, 0..100, &opts, &trace);
        assert!(r.cancelled);
        assert_eq!(r.film.samples, 3);
        assert!(r.film.mean().iter().all(|p| *p == [1.0; 3]));
    }

    #[test]
    fn an_already_cancelled_render_has_no_samples() {
        let opts = RenderOptions {
            cancel: Some(Arc::new(AtomicBool::new(true))),
            ..Default::default()
        };
        let r = render_with(&buffers(4, 4), 0..10, &opts, &fake);
        assert!(r.cancelled && r.film.samples == 0 && r.rays == 0);
    }
}
