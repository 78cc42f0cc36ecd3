//! The CPU tile driver: renders a request (a range of sample indices over a region) in passes
//! of a few samples per pixel, each pass parallel over 16×16 tiles that add to the film in
//! place. It knows nothing of how one sample is traced (that is `crate::cpu::trace_sample`),
//! only that a sample is a pure function of the buffers, the pixel and the absolute sample
//! index. The twin of the kernel's entry point in `shaders/render.wgsl`: per sample, the rays
//! and BVH overflows are counted, and the radiance is added in fixed point or, if invalid,
//! dropped and counted (`film::fixed`). When the request asks for them, each sample's feature
//! values are added to the feature film in sample order, as the kernel adds them.
//!
//! Determinism: the film's sums are integers, so the film is the same bit for bit whatever the
//! thread count, the pass size, the order in which tiles finish, or how the request is split.

use super::bvh::take_overflows;
use super::Sample;
use crate::film::features::{FeatureFilm, FeaturePixel};
use crate::film::{fixed, Film, TileMut};
use crate::layout::SceneBuffers;
use crate::render::{Progress, Rendered, Request};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Side of a square tile in pixels.
const TILE: u32 = 16;

/// Pixel-samples a pass aims at, so that small images do not pay a pass per sample: about 25 ms
/// on two cores, so a cancellation is answered at once. A pass is at least one sample per
/// pixel, so on a region whose single sample takes longer, a cancellation waits for that.
pub const PASS_WORK: u64 = 1 << 16;

/// One sample: `trace(buffers, x, y, sample)`, (x, y) in image coordinates from the top-left.
pub type TraceFn<'a> = dyn Fn(&SceneBuffers, u32, u32, u32) -> Sample + Sync + 'a;

/// Samples per pixel in one pass over a region of `pixels`.
pub fn samples_per_pass(pixels: u64) -> u32 {
    (PASS_WORK / pixels.max(1)).clamp(1, u64::from(u32::MAX)) as u32
}

/// What the samples of some pixels cast and found, besides their radiance.
#[derive(Debug, Default, Clone, Copy)]
struct Counts {
    rays: u64,
    invalid: u64,
    overflows: u64,
}

/// `Counts` added to from every worker thread.
#[derive(Debug, Default)]
struct Tally {
    rays: AtomicU64,
    invalid: AtomicU64,
    overflows: AtomicU64,
}

impl Tally {
    fn add(&self, c: Counts) {
        self.rays.fetch_add(c.rays, Ordering::Relaxed);
        self.invalid.fetch_add(c.invalid, Ordering::Relaxed);
        self.overflows.fetch_add(c.overflows, Ordering::Relaxed);
    }
}

/// Renders `request` (already checked against the image) on `pool` with `trace`: pass after
/// pass until the range is done or `progress` is cancelled between two passes.
pub fn render(
    buffers: &SceneBuffers,
    pool: &rayon::ThreadPool,
    request: &Request,
    progress: &Progress,
    trace: &TraceFn<'_>,
) -> Rendered {
    let start = Instant::now();
    let mut film = Film::new(request.region);
    let mut features = request.features.then(|| FeatureFilm::new(request.region));
    let per_pass = samples_per_pass(request.region.pixels());
    let tally = Tally::default();
    let mut cancelled = false;
    let mut next = request.samples.start;
    while next < request.samples.end {
        if progress.is_cancelled() {
            cancelled = true;
            break;
        }
        let pass = next..request.samples.end.min(next.saturating_add(per_pass));
        let tiles = match &mut features {
            Some(features) => film.tiles_mut_with(features, TILE),
            None => film.tiles_mut(TILE),
        };
        pool.install(|| {
            tiles.into_par_iter().for_each(|mut tile| {
                tally.add(render_tile(buffers, &mut tile, pass.clone(), trace));
                progress.add_paths(tile.pixels() * pass.len() as u64);
            })
        });
        progress.finish_pass();
        next = pass.end;
    }
    Rendered {
        film,
        rays: tally.rays.into_inner(),
        invalid_samples: tally.invalid.into_inner(),
        overflows: tally.overflows.into_inner(),
        cancelled,
        elapsed: start.elapsed(),
        features,
    }
}

/// Adds the samples `pass` of each pixel of `tile` to it.
fn render_tile(
    buffers: &SceneBuffers,
    tile: &mut TileMut<'_>,
    pass: Range<u32>,
    trace: &TraceFn<'_>,
) -> Counts {
    let mut counts = Counts::default();
    // Overflows this thread counted outside any sample of this render are not its own.
    take_overflows();
    tile.for_each_with_features(|x, y, sum, count, mut features| {
        for s in pass.clone() {
            let sample = trace(buffers, x, y, s);
            counts.rays += u64::from(sample.rays);
            counts.overflows += u64::from(take_overflows());
            if !fixed::add_sample(sum, sample.radiance.to_array()) {
                counts.invalid += 1;
            }
            if let Some(pixel) = features.as_deref_mut() {
                add_features(pixel, &sample.features);
            }
        }
        *count += pass.len() as u32;
    });
    counts
}

/// Adds one sample's feature values to a pixel's sums, as `add_features` in
/// `shaders/render.wgsl` does.
pub fn add_features(pixel: &mut FeaturePixel, f: &crate::cpu::Features) {
    let depth = f.hit.then_some(f.depth);
    pixel.add(f.albedo.into(), f.normal.into(), depth, f.emission.into());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::SceneHeader;
    use crate::render::Region;
    use glam::Vec3;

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

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    }

    fn request(samples: Range<u32>, region: Region) -> Request {
        Request {
            samples,
            region,
            features: true,
        }
    }

    /// A stand-in tracer whose value depends on pixel and sample, with values of very different
    /// magnitudes (which would make float sums order-sensitive), and a NaN now and then.
    fn fake(_: &SceneBuffers, x: u32, y: u32, s: u32) -> Sample {
        let h =
            (x.wrapping_mul(73856093) ^ y.wrapping_mul(19349663) ^ s.wrapping_mul(83492791)) % 1000;
        let v = (h as f32 * 0.05).exp2() * 1e-6;
        let radiance = if h % 50 == 7 {
            Vec3::new(1.0, f32::NAN, 0.0)
        } else {
            Vec3::new(v, s as f32 * 0.1, 1.0 / (1.0 + h as f32))
        };
        Sample {
            radiance,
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

    fn run(b: &SceneBuffers, threads: usize, req: &Request) -> Rendered {
        render(b, &pool(threads), req, &Progress::new(), &fake)
    }

    #[test]
    fn the_film_does_not_depend_on_the_thread_count() {
        let b = buffers(37, 21);
        let req = request(3..40, Region::full(37, 21));
        let (one, many) = (run(&b, 1, &req), run(&b, 4, &req));
        assert_eq!(one.film.uniform_samples(), Some(37));
        assert_eq!(one.rays, many.rays);
        assert_eq!(one.invalid_samples, many.invalid_samples);
        assert_eq!(one.film, many.film);
        assert!(one.features.is_some());
        assert_eq!(one.features, many.features);
    }

    #[test]
    fn each_pixel_sums_its_samples_in_fixed_point_and_counts_the_invalid_ones() {
        let b = &buffers(20, 3);
        let r = run(b, 2, &request(5..9, Region::full(20, 3)));
        let (mut rays, mut invalid) = (0, 0);
        for y in 0..3 {
            for x in 0..20 {
                let mut sum = [0u64; 3];
                let mut pixel = FeaturePixel::default();
                for s in 5..9 {
                    let sample = fake(b, x, y, s);
                    rays += u64::from(sample.rays);
                    invalid += u64::from(!fixed::add_sample(&mut sum, sample.radiance.into()));
                    add_features(&mut pixel, &sample.features);
                }
                assert_eq!(r.film.sums()[r.film.index(x, y)], sum);
                let features = r.features.as_ref().unwrap();
                assert_eq!(
                    features.pixels[features.index(x, y)],
                    pixel,
                    "in sample order"
                );
            }
        }
        assert_eq!((r.rays, r.invalid_samples), (rays, invalid));
        assert!(invalid > 0, "the fake tracer makes some NaN samples");
        assert!(r.film.counts().iter().all(|&c| c == 4));
        let plain = Request {
            features: false,
            ..request(5..9, Region::full(20, 3))
        };
        let plain = run(b, 2, &plain);
        assert!(plain.features.is_none());
        assert_eq!(plain.film, r.film, "gathering features changes no radiance");
    }

    #[test]
    fn ranges_and_regions_merge_bit_for_bit_into_the_one_shot_film() {
        let b = buffers(37, 21);
        let whole = run(&b, 2, &request(0..13, Region::full(37, 21)));
        let mut merged = Film::new(Region::full(37, 21));
        let halves = [
            Region::full(37, 10),
            Region {
                x: 0,
                y: 10,
                width: 37,
                height: 11,
            },
        ];
        for (region, samples) in halves.iter().flat_map(|r| [(r, 0..5), (r, 5..13)]) {
            let part = run(&b, 3, &request(samples, *region));
            assert_eq!(part.film.region(), *region);
            merged.merge(&part.film).unwrap();
        }
        assert_eq!(merged, whole.film);
    }

    #[test]
    fn a_cancelled_render_keeps_whole_passes() {
        // A 256×256 image makes each pass one sample per pixel; the tracer raises the flag
        // while sample 2 is traced, so passes 0, 1 and 2 complete and the film holds 3 samples.
        let b = buffers(256, 256);
        let progress = Progress::new();
        let trace = |_: &SceneBuffers, _: u32, _: u32, s: u32| {
            if s == 2 {
                progress.cancel();
            }
            Sample {
                radiance: Vec3::ONE,
                rays: 1,
                features: Default::default(),
            }
        };
        let req = request(0..100, Region::full(256, 256));
        let r = render(&b, &pool(2), &req, &progress, &trace);
        assert!(r.cancelled);
        assert_eq!(r.film.uniform_samples(), Some(3));
        assert_eq!((progress.passes(), progress.paths()), (3, 3 * 256 * 256));
        assert!(r.film.mean().iter().all(|p| *p == [1.0; 3]));
    }

    #[test]
    fn an_already_cancelled_render_has_no_samples() {
        let progress = Progress::new();
        progress.cancel();
        let req = request(0..10, Region::full(4, 4));
        let r = render(&buffers(4, 4), &pool(1), &req, &progress, &fake);
        assert!(r.cancelled && r.film.uniform_samples() == Some(0) && r.rays == 0);
    }
}
