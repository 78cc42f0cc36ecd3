//! How a request is cut into bounded work on the device: the region into bands of rows (what
//! one accumulation buffer holds), the sample range into passes (a pass adds the same samples to
//! every pixel: a render is cancelled only between passes), and each band's share of a pass into
//! dispatches of at most a budget of paths (a few samples over a strip of rows). It knows
//! nothing of the device beyond the budget it is given.

use super::frame::{FrameParams, LOOP_CHECK, RECORD_BYTES};
use super::GpuError;
use crate::layout::variant::Variant;
use crate::layout::SceneBuffers;
use crate::render::Region;
use std::ops::Range;
use std::time::Duration;

/// At most this many samples per pixel in one dispatch, so that small images still progress
/// in several passes.
pub const MAX_SAMPLES_PER_DISPATCH: u32 = 16;

/// The most loop iterations gallivm (lavapipe, llvmpipe) lets one 8-lane chunk of an invocation
/// run, all loops together, before it ends every loop after one iteration, silently. The kernel
/// detects a cut (`GpuError::LoopsCut`); software adapters trace as many samples per dispatch
/// as `loops::per_sample` proves fit under it (one at least), so that only a single sample of
/// over this many loop iterations (hundreds of bounces, or rays through thousands of
/// overlapping primitives) trips it.
pub const SOFTWARE_LOOP_CAP: u32 = 65535;

/// The accumulation buffer's size by default (further bounded by the device): 5.6 Mpixels of
/// 48-byte records, so images up to 2560×1440 are one band. Larger gains little but memory.
pub const DEFAULT_ACCUMULATION_BYTES: u64 = 256 << 20;

/// How much work one dispatch and one pass may hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// The most rays one dispatch may cast at worst: every path `max_depth` bounces long, each
    /// bounce with a shadow ray. So no scene can make a dispatch unbounded.
    pub rays_per_dispatch: u64,
    /// The paths a pass aims at on a region of several bands, where each pass reads every band
    /// back (on one band, a pass is one dispatch's samples, and the band stays on the device).
    pub pass_paths: u64,
    /// The most bytes of the accumulation buffer (further bounded by the device's limits);
    /// regions that need more are rendered in bands of rows.
    pub accumulation_bytes: u64,
    /// The most samples per pixel in one dispatch (at most `MAX_SAMPLES_PER_DISPATCH`).
    pub samples_per_dispatch: u32,
    /// The loop iterations one 8-lane chunk of an invocation may run, all loops together, on
    /// an adapter that caps them (`SOFTWARE_LOOP_CAP`: software adapters); `None` without a
    /// cap. Under a cap a dispatch traces the samples per pixel that provably fit under it
    /// (`samples_under_cap`), each invocation several when it can, loading and storing its
    /// record once for all of them (BENCHMARKS.md, "Where lavapipe's time goes").
    pub loop_cap: Option<u32>,
    /// What a dispatch aims at once the device's time per path is measured (`pace::Pace`):
    /// within `rays_per_dispatch` still, and far below any watchdog.
    pub dispatch_target: Duration,
}

impl Budget {
    /// A hardware GPU (integrated, or of unknown kind): at hundreds of millions of rays per
    /// second, 2^25 rays (2^18 paths of the default depth 50 at worst) take tens of
    /// milliseconds, far below the ~2 s watchdog of desktop systems; typical paths are a few
    /// rays, so a dispatch is milliseconds.
    pub const HARDWARE: Budget = Budget {
        rays_per_dispatch: 1 << 25,
        pass_paths: 1 << 26,
        accumulation_bytes: DEFAULT_ACCUMULATION_BYTES,
        samples_per_dispatch: MAX_SAMPLES_PER_DISPATCH,
        loop_cap: None,
        dispatch_target: Duration::from_millis(20),
    };

    /// A discrete GPU: at a billion rays per second and more, 2^27 rays at worst (2^20 paths
    /// of depth 50: half a 1080p image) still stay far below a watchdog, and typical
    /// dispatches, aimed at 40 ms, are many waves long, so their tails cost little.
    pub const DISCRETE: Budget = Budget {
        rays_per_dispatch: 1 << 27,
        dispatch_target: Duration::from_millis(40),
        ..Budget::HARDWARE
    };

    /// A software adapter (lavapipe: about 0.5 M rays/s on two cores, see
    /// `adapter::SOFTWARE_GPU_BEATS_CPU`): a dispatch of typical paths takes a fraction of a
    /// second, so a cancellation is answered at once.
    pub const SOFTWARE: Budget = Budget {
        rays_per_dispatch: 1 << 21,
        pass_paths: 1 << 16,
        accumulation_bytes: DEFAULT_ACCUMULATION_BYTES,
        samples_per_dispatch: MAX_SAMPLES_PER_DISPATCH,
        loop_cap: Some(SOFTWARE_LOOP_CAP),
        dispatch_target: Duration::from_millis(50),
    };

    /// The budget for an adapter.
    pub fn for_adapter(info: &wgpu::AdapterInfo) -> Budget {
        if super::adapter::is_software(info) {
            Budget::SOFTWARE
        } else if info.device_type == wgpu::DeviceType::DiscreteGpu {
            Budget::DISCRETE
        } else {
            Budget::HARDWARE
        }
    }

    /// The paths one dispatch may trace for paths of at most `max_depth` bounces.
    pub fn paths_per_dispatch(&self, max_depth: u32) -> u64 {
        (self.rays_per_dispatch / (2 * u64::from(max_depth.max(1)))).max(1)
    }

    /// The paths one dispatch may trace of the scene of `header`: at most `max_depth`
    /// bounces, each with a shadow ray that, with media in the scene, may be followed through
    /// `MEDIUM_CROSSINGS` boundaries (one ray each).
    pub fn paths_for(&self, header: &crate::layout::SceneHeader) -> u64 {
        let shadow = if header.media == 0 {
            1
        } else {
            u64::from(crate::cpu::medium::MEDIUM_CROSSINGS)
        };
        (self.rays_per_dispatch / ((1 + shadow) * u64::from(header.max_depth.max(1)))).max(1)
    }

    /// The samples per pixel one dispatch of `buffers` by `kernel` traces: `samples_per_dispatch`
    /// at most, and under a loop cap as many as `loops::per_sample` proves fit beside the
    /// detector's own loop (one at least: a longer sample is the detector's to catch).
    pub fn samples_under_cap(&self, buffers: &SceneBuffers, kernel: &Variant) -> u32 {
        let Some(cap) = self.loop_cap else {
            return self.samples_per_dispatch;
        };
        let room = u64::from(cap.saturating_sub(LOOP_CHECK));
        let fit = room / super::loops::per_sample(buffers, kernel);
        fit.clamp(1, u64::from(self.samples_per_dispatch.max(1))) as u32
    }
}

/// The work of one request: bands of `band_rows` rows, passes of `samples_per_pass` samples,
/// dispatches of `samples_per_dispatch` samples over strips of `strip_rows` rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plan {
    pub region: Region,
    pub samples: Range<u32>,
    pub band_rows: u32,
    pub strip_rows: u32,
    pub samples_per_dispatch: u32,
    pub samples_per_pass: u32,
}

impl Plan {
    /// Plans `samples` of `region` with at most `paths_per_dispatch` paths per dispatch, bands
    /// of at most `band_capacity` pixels, and passes of about `pass_paths` paths on a region of
    /// several bands. A row wider than a band is a `TooLarge` error.
    pub fn new(
        region: Region,
        samples: Range<u32>,
        paths_per_dispatch: u64,
        band_capacity: u64,
        pass_paths: u64,
    ) -> Result<Plan, GpuError> {
        assert!(!region.is_empty(), "a region has at least one pixel");
        let width = u64::from(region.width);
        if width > band_capacity {
            return Err(GpuError::TooLarge {
                buffer: "accumulation",
                size: width * RECORD_BYTES,
                limit: band_capacity * RECORD_BYTES,
                // The smallest of max_storage_buffer_binding_size, max_buffer_size and
                // `Budget::accumulation_bytes`.
                limit_name: "accumulation size limit",
            });
        }
        let paths_per_dispatch = paths_per_dispatch.max(1);
        let band_rows = (band_capacity / width).min(u64::from(region.height)) as u32;
        let band_pixels = width * u64::from(band_rows);
        let (strip_rows, samples_per_dispatch) = if band_pixels <= paths_per_dispatch {
            let per = (paths_per_dispatch / band_pixels).min(u64::from(MAX_SAMPLES_PER_DISPATCH));
            (band_rows, per as u32)
        } else {
            // An image wider than the budget still gets one row per dispatch: rows are the unit.
            ((paths_per_dispatch / width).max(1) as u32, 1)
        };
        let samples_per_pass = if band_rows == region.height {
            samples_per_dispatch
        } else {
            (pass_paths / region.pixels()).clamp(1, u64::from(u32::MAX)) as u32
        };
        Ok(Plan {
            region,
            samples,
            band_rows,
            strip_rows,
            samples_per_dispatch,
            samples_per_pass,
        })
    }

    /// The plan with at most `max` samples per dispatch (and so per pass on one band).
    pub fn with_samples_per_dispatch(mut self, max: u32) -> Plan {
        self.samples_per_dispatch = self.samples_per_dispatch.min(max.max(1));
        if self.is_resident() {
            self.samples_per_pass = self.samples_per_dispatch;
        }
        self
    }

    /// The plan with `k` samples per dispatch (at most `MAX_SAMPLES_PER_DISPATCH`) where it had
    /// fewer, over strips `k` times shorter: as many paths per dispatch, `k` per invocation.
    pub fn with_samples_per_invocation(mut self, k: u32) -> Plan {
        let k = k.clamp(1, MAX_SAMPLES_PER_DISPATCH);
        if self.samples_per_dispatch < k {
            let width = u64::from(self.region.width);
            let paths = u64::from(self.strip_rows) * width * u64::from(self.samples_per_dispatch);
            let rows = (paths / (width * u64::from(k))).clamp(1, u64::from(self.band_rows));
            self.strip_rows = rows as u32;
            self.samples_per_dispatch = k;
            if self.is_resident() {
                self.samples_per_pass = k;
            }
        }
        self
    }

    /// Whether the region is one band, which then stays on the device from the first pass to
    /// the last and is read back once.
    pub fn is_resident(&self) -> bool {
        self.band_rows == self.region.height
    }

    /// Pixels of the largest band.
    pub fn band_pixels(&self) -> u64 {
        u64::from(self.region.width) * u64::from(self.band_rows)
    }

    /// The bands, top to bottom, as (first image row, rows).
    pub fn bands(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        let (top, bottom) = (self.region.y, self.region.y + self.region.height);
        (top..bottom)
            .step_by(self.band_rows as usize)
            .map(move |y| (y, self.band_rows.min(bottom - y)))
    }

    /// The passes, in order, as ranges of sample indices.
    pub fn passes(&self) -> impl Iterator<Item = Range<u32>> + '_ {
        let end = self.samples.end;
        self.samples
            .clone()
            .step_by(self.samples_per_pass as usize)
            .map(move |s| s..end.min(s.saturating_add(self.samples_per_pass)))
    }

    /// The dispatches of one pass over one band, in order: every strip of the band for the
    /// first samples, then every strip for the next ones.
    pub fn dispatches(
        &self,
        band: (u32, u32),
        pass: Range<u32>,
    ) -> impl Iterator<Item = FrameParams> + '_ {
        let (band_y, band_rows) = band;
        let end = pass.end;
        pass.step_by(self.samples_per_dispatch as usize)
            .flat_map(move |first_sample| {
                let sample_count = self.samples_per_dispatch.min(end - first_sample);
                (band_y..band_y + band_rows)
                    .step_by(self.strip_rows as usize)
                    .map(move |rect_y| FrameParams {
                        first_sample,
                        sample_count,
                        rect_x: self.region.x,
                        rect_y,
                        rect_width: self.region.width,
                        rect_height: self.strip_rows.min(band_y + band_rows - rect_y),
                        band_x: self.region.x,
                        band_y,
                        band_width: self.region.width,
                        ..Default::default()
                    })
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_with_media_counts_every_crossing_of_its_shadow_rays() {
        let b = Budget::HARDWARE;
        let mut header = crate::layout::SceneHeader {
            max_depth: 50,
            ..Default::default()
        };
        assert_eq!(b.paths_for(&header), b.paths_per_dispatch(50));
        header.media = 1;
        let crossings = u64::from(crate::cpu::medium::MEDIUM_CROSSINGS);
        assert_eq!(b.paths_for(&header), (1 << 25) / (50 * (1 + crossings)));
    }

    #[test]
    fn samples_per_invocation_shorten_the_strips_and_keep_the_rows_in_order() {
        // 100 x 50 pixels, 1000 paths per dispatch: strips of 10 rows, one sample each.
        let plan = Plan::new(Region::full(100, 50), 0..20, 1000, 1 << 20, 1 << 20).unwrap();
        assert_eq!((plan.strip_rows, plan.samples_per_dispatch), (10, 1));
        let four = plan.clone().with_samples_per_invocation(4);
        assert_eq!((four.strip_rows, four.samples_per_dispatch), (2, 4));
        assert_eq!(
            four.samples_per_pass, 4,
            "one band: a pass is a dispatch's samples"
        );
        // Never shorter than a row, never more than the cap, never fewer than planned.
        let wide = plan.clone().with_samples_per_invocation(64);
        assert_eq!((wide.strip_rows, wide.samples_per_dispatch), (1, 16));
        let band = Plan::new(Region::full(16, 16), 0..100, 1 << 18, 1 << 30, 1 << 20).unwrap();
        assert_eq!(band.clone().with_samples_per_invocation(2), band);
        // Every row gets samples 0..20 in order, each sample once.
        let mut next = [0u32; 50];
        for pass in four.passes() {
            for d in four.dispatches((0, 50), pass) {
                for row in d.rect_y..d.rect_y + d.rect_height {
                    assert_eq!(next[row as usize], d.first_sample);
                    next[row as usize] += d.sample_count;
                }
            }
        }
        assert_eq!(next, [20; 50]);
    }

    #[test]
    fn a_dispatch_is_bounded_by_the_worst_path_whatever_the_depth() {
        let b = Budget::HARDWARE;
        assert_eq!(b.paths_per_dispatch(50), (1 << 25) / 100);
        assert_eq!(b.paths_per_dispatch(0), 1 << 24);
        assert_eq!(b.paths_per_dispatch(u32::MAX), 1);
    }

    #[test]
    fn a_region_of_several_bands_has_passes_of_about_the_pass_budget() {
        let region = Region {
            x: 5,
            y: 7,
            width: 100,
            height: 50,
        };
        // Bands of 20 rows (2000 pixels), passes of 20,000 paths: 4 samples over 5000 pixels.
        let plan = Plan::new(region, 3..20, 500, 2000, 20_000).unwrap();
        assert!(!plan.is_resident());
        assert_eq!(
            plan.bands().collect::<Vec<_>>(),
            [(7, 20), (27, 20), (47, 10)]
        );
        assert_eq!(
            plan.passes().collect::<Vec<_>>(),
            [3..7, 7..11, 11..15, 15..19, 19..20]
        );
        let d: Vec<_> = plan.dispatches((47, 10), 19..20).collect();
        assert_eq!(d.len(), 2, "strips of 5 rows: 500 paths");
        assert_eq!((d[1].rect_x, d[1].rect_y, d[1].rect_height), (5, 52, 5));
        assert_eq!((d[1].band_x, d[1].band_y, d[1].band_width), (5, 47, 100));
        // One band: a pass is one dispatch's samples.
        let one = Plan::new(region, 0..100, 1 << 20, 1 << 20, 20_000).unwrap();
        assert!(one.is_resident());
        assert_eq!(one.samples_per_pass, one.samples_per_dispatch);
        assert_eq!(one.samples_per_dispatch, MAX_SAMPLES_PER_DISPATCH);
        let capped = one.with_samples_per_dispatch(1);
        assert_eq!(
            (capped.samples_per_dispatch, capped.samples_per_pass),
            (1, 1)
        );
    }
}
