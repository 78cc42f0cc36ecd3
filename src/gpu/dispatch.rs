//! Bounded, progressive rendering on the device: the plan that splits an image into bands of
//! rows (what one accumulation buffer holds) and each band's work into dispatches of at most a
//! budget of paths (a few samples over a strip of rows), the loop that submits them one at a time
//! with a poll and a cancellation check between them, and the readback into a `Film`. It knows
//! nothing of the scene beyond its image size.

use super::{device::scoped, pipeline::RenderPipeline, GpuError};
use crate::film::Film;
use bytemuck::{Pod, Zeroable};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::task::{Poll, Waker};

/// The per-dispatch parameters, twin of `FrameParams` in `shaders/render.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct FrameParams {
    /// Absolute index of the dispatch's first sample.
    pub first_sample: u32,
    /// Samples per pixel in the dispatch.
    pub sample_count: u32,
    /// Image coordinates of the rectangle's top-left pixel.
    pub rect_x: u32,
    pub rect_y: u32,
    /// Size of the rectangle in pixels.
    pub rect_width: u32,
    pub rect_height: u32,
    /// First image row held by the accumulation buffer.
    pub band_y: u32,
    pub _pad: u32,
}

/// Invocations per workgroup along x and y (`@workgroup_size` in `shaders/render.wgsl`).
pub const WORKGROUP_SIZE: (u32, u32) = (8, 8);

/// Paths (pixel samples) per dispatch on a hardware GPU. A path costs a few rays (up to
/// `max_depth` bounces, each with a shadow ray); at the hundreds of millions of rays per second
/// of a current desktop GPU, 2^18 paths take a few milliseconds, far below the ~2 s watchdog,
/// and even a slow integrated GPU stays under 100 ms.
pub const DEFAULT_PATHS_PER_DISPATCH: u64 = 1 << 18;

/// Paths per dispatch on a software adapter: lavapipe traces about 50,000-80,000 paths/s on
/// two cores (see `adapter::SOFTWARE_GPU_BEATS_CPU`), so 2^14 paths keep a dispatch, and thus
/// the wait for Ctrl-C, to a fraction of a second.
pub const SOFTWARE_PATHS_PER_DISPATCH: u64 = 1 << 14;

/// The paths per dispatch for an adapter.
pub fn paths_per_dispatch(info: &wgpu::AdapterInfo) -> u64 {
    if super::adapter::is_software(info) {
        SOFTWARE_PATHS_PER_DISPATCH
    } else {
        DEFAULT_PATHS_PER_DISPATCH
    }
}

/// At most this many samples per pixel in one dispatch, so that small images still progress
/// in several passes.
pub const MAX_SAMPLES_PER_DISPATCH: u32 = 16;

/// The accumulation buffer's size by default: larger gains nothing but memory pressure, as big
/// images are cut into bands of rows instead. 64 MiB hold 4 Mpixels.
pub const DEFAULT_ACCUMULATION_BYTES: u64 = 64 << 20;

/// Bytes of accumulation per pixel: a `vec4<f32>`.
pub const ACCUMULATION_BYTES_PER_PIXEL: u64 = 16;

/// Bytes of ray count per pixel: a `u32` (enough for 40 million samples of 100 rays).
pub const RAY_COUNT_BYTES_PER_PIXEL: u64 = 4;

/// How an image is cut into work: bands of `band_rows` rows (one accumulation buffer each),
/// each rendered as strips of `strip_rows` rows, `samples_per_dispatch` samples at a time.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plan {
    pub width: u32,
    pub height: u32,
    pub samples: Range<u32>,
    pub band_rows: u32,
    pub strip_rows: u32,
    pub samples_per_dispatch: u32,
}

impl Plan {
    /// Plans `samples` of a `width` x `height` image with at most `paths_per_dispatch` paths per
    /// dispatch and an accumulation buffer of at most `max_accumulation_bytes`.
    pub fn new(
        width: u32,
        height: u32,
        samples: Range<u32>,
        paths_per_dispatch: u64,
        max_accumulation_bytes: u64,
    ) -> Result<Plan, GpuError> {
        assert!(width > 0 && height > 0, "an image has at least one pixel");
        assert!(
            paths_per_dispatch > 0,
            "a dispatch traces at least one path"
        );
        let row_bytes = u64::from(width) * ACCUMULATION_BYTES_PER_PIXEL;
        if row_bytes > max_accumulation_bytes {
            return Err(GpuError::TooLarge {
                buffer: "accumulation",
                size: row_bytes,
                limit: max_accumulation_bytes,
                // The smallest of max_storage_buffer_binding_size, max_buffer_size and
                // `RenderOptions::accumulation_bytes`.
                limit_name: "accumulation size limit",
            });
        }
        let band_rows = (max_accumulation_bytes / row_bytes).min(u64::from(height)) as u32;
        let band_pixels = u64::from(width) * u64::from(band_rows);
        let (strip_rows, samples_per_dispatch) = if band_pixels <= paths_per_dispatch {
            let per_dispatch =
                (paths_per_dispatch / band_pixels).min(MAX_SAMPLES_PER_DISPATCH as u64);
            (band_rows, per_dispatch as u32)
        } else {
            // An image wider than the budget still gets one row per dispatch: rows are the unit.
            let rows = (paths_per_dispatch / u64::from(width)).max(1);
            (rows as u32, 1)
        };
        Ok(Plan {
            width,
            height,
            samples,
            band_rows,
            strip_rows,
            samples_per_dispatch: samples_per_dispatch.max(1),
        })
    }

    /// The bands, top to bottom, as (first row, rows).
    pub fn bands(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.height)
            .step_by(self.band_rows as usize)
            .map(|y| (y, self.band_rows.min(self.height - y)))
    }

    /// The dispatches of one band, in order: every strip of the band for the first samples,
    /// then every strip for the next ones, so each pixel receives its samples in order.
    pub fn dispatches(&self, band: (u32, u32)) -> impl Iterator<Item = FrameParams> + '_ {
        let (band_y, band_rows) = band;
        let samples = self.samples.clone();
        let per = self.samples_per_dispatch as usize;
        samples.step_by(per).flat_map(move |first_sample| {
            let sample_count = self
                .samples_per_dispatch
                .min(self.samples.end - first_sample);
            (band_y..band_y + band_rows)
                .step_by(self.strip_rows as usize)
                .map(move |rect_y| FrameParams {
                    first_sample,
                    sample_count,
                    rect_x: 0,
                    rect_y,
                    rect_width: self.width,
                    rect_height: self.strip_rows.min(band_y + band_rows - rect_y),
                    band_y,
                    _pad: 0,
                })
        })
    }
}

/// What to render and how to bound it.
#[derive(Debug, Clone)]
pub struct RenderOptions<'a> {
    /// The absolute sample indices to trace (`0..samples` for a whole render).
    pub samples: Range<u32>,
    /// The most paths one dispatch may trace.
    pub paths_per_dispatch: u64,
    /// The most bytes of the accumulation buffer (further bounded by the device's limits);
    /// images that need more are rendered in bands of rows.
    pub accumulation_bytes: u64,
    /// Checked before each pass (one group of samples over a band); when set, the render stops
    /// there. See `Rendered::cancelled`.
    pub cancel: Option<&'a AtomicBool>,
    /// Raised after each dispatch by the paths (pixel samples) it traced, for a caller that shows
    /// progress; the total is width x height x the number of samples.
    pub progress: Option<&'a AtomicU64>,
}

/// A finished or cancelled GPU render.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The samples traced: all of them, or on cancellation those of the passes completed.
    pub film: Film,
    /// Rays the film's samples cast (camera, bounce and shadow rays), counted by the kernel.
    pub rays: u64,
    /// The render stopped on the cancel flag. Only an image of one band (up to 4 Mpixels) can
    /// stop with a partial film; a larger one, or one cancelled before its first pass ended,
    /// fails with `GpuError::Cancelled` instead, since its bands would hold unequal samples.
    pub cancelled: bool,
}

/// Renders the image of `header` (already bound as `scene` through group 0) into a film.
pub async fn render(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipeline: &RenderPipeline,
    scene: &wgpu::BindGroup,
    header: &crate::layout::SceneHeader,
    options: &RenderOptions<'_>,
) -> Result<Rendered, GpuError> {
    let limits = device.limits();
    let max_accumulation = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
        .min(options.accumulation_bytes);
    let plan = Plan::new(
        header.width,
        header.height,
        options.samples.clone(),
        options.paths_per_dispatch,
        max_accumulation,
    )?;
    let band_pixels = u64::from(plan.width) * u64::from(plan.band_rows);
    let band_bytes = band_pixels * ACCUMULATION_BYTES_PER_PIXEL;
    let (accumulation, ray_counts, staging, params, frame) = scoped(device, || {
        let accumulation = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("accumulation"),
            size: band_bytes,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let ray_counts = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ray counts"),
            size: band_pixels * RAY_COUNT_BYTES_PER_PIXEL,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // The accumulation, then the ray counts.
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: band_pixels * (ACCUMULATION_BYTES_PER_PIXEL + RAY_COUNT_BYTES_PER_PIXEL),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame parameters"),
            size: std::mem::size_of::<FrameParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &pipeline.frame_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: accumulation.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: ray_counts.as_entire_binding(),
                },
            ],
        });
        (accumulation, ray_counts, staging, params, frame)
    })
    .await?;

    let mut film = Film {
        width: plan.width,
        height: plan.height,
        sum: vec![[0.0; 3]; plan.width as usize * plan.height as usize],
        samples: plan.samples.len() as u32,
    };
    let single_band = plan.band_rows == plan.height;
    let mut cancelled = false;
    let mut rays = 0u64;
    for band in plan.bands() {
        scoped(device, || {
            let mut encoder = device.create_command_encoder(&Default::default());
            encoder.clear_buffer(&accumulation, 0, None);
            encoder.clear_buffer(&ray_counts, 0, None);
            queue.submit([encoder.finish()]);
        })
        .await?;
        for dispatch in plan.dispatches(band) {
            // A pass begins where a group of samples starts over the band's first strip: only
            // there do all the band's pixels hold the same samples.
            let pass_start = dispatch.rect_y == band.0;
            if pass_start
                && options
                    .cancel
                    .is_some_and(|cancel| cancel.load(Ordering::Relaxed))
            {
                let done = dispatch.first_sample - plan.samples.start;
                if !single_band || done == 0 {
                    return Err(GpuError::Cancelled);
                }
                film.samples = done;
                cancelled = true;
                break;
            }
            scoped(device, || {
                queue.write_buffer(&params, 0, bytemuck::bytes_of(&dispatch));
                let mut encoder = device.create_command_encoder(&Default::default());
                {
                    let mut pass = encoder.begin_compute_pass(&Default::default());
                    pass.set_pipeline(&pipeline.pipeline);
                    pass.set_bind_group(0, scene, &[]);
                    pass.set_bind_group(1, &frame, &[]);
                    pass.dispatch_workgroups(
                        dispatch.rect_width.div_ceil(WORKGROUP_SIZE.0),
                        dispatch.rect_height.div_ceil(WORKGROUP_SIZE.1),
                        1,
                    );
                }
                queue.submit([encoder.finish()]);
            })
            .await?;
            // Waiting here keeps one dispatch in flight: the cancellation check above is then
            // at most one dispatch late, and the queue never holds a long backlog of work.
            wait(device)?;
            if let Some(progress) = options.progress {
                let paths = u64::from(dispatch.rect_width)
                    * u64::from(dispatch.rect_height)
                    * u64::from(dispatch.sample_count);
                progress.fetch_add(paths, Ordering::Relaxed);
            }
        }
        let pixels = u64::from(plan.width) * u64::from(band.1);
        let bytes = pixels * ACCUMULATION_BYTES_PER_PIXEL;
        let count_bytes = pixels * RAY_COUNT_BYTES_PER_PIXEL;
        scoped(device, || {
            let mut encoder = device.create_command_encoder(&Default::default());
            encoder.copy_buffer_to_buffer(&accumulation, 0, &staging, 0, bytes);
            // The counts follow the whole band's accumulation (a multiple of 16 bytes, so the
            // copy is aligned).
            encoder.copy_buffer_to_buffer(&ray_counts, 0, &staging, band_bytes, count_bytes);
            queue.submit([encoder.finish()]);
        })
        .await?;
        map_read(device, &staging, band_bytes + count_bytes).await?;
        {
            let view = staging
                .slice(..band_bytes + count_bytes)
                .get_mapped_range()
                .map_err(|err| GpuError::Readback(err.to_string()))?;
            let counts: &[u32] = bytemuck::cast_slice(&view[band_bytes as usize..]);
            rays += counts.iter().map(|&c| u64::from(c)).sum::<u64>();
            let texels: &[[f32; 4]] = bytemuck::cast_slice(&view[..bytes as usize]);
            let start = band.0 as usize * plan.width as usize;
            for (pixel, texel) in film.sum[start..].iter_mut().zip(texels) {
                assert_eq!(
                    texel[3], film.samples as f32,
                    "every pixel of a band receives every sample once"
                );
                *pixel = [texel[0], texel[1], texel[2]];
            }
        }
        staging.unmap();
    }
    Ok(Rendered {
        film,
        rays,
        cancelled,
    })
}

/// Blocks (on native backends) until the submitted work is done; a failure is a lost device.
fn wait(device: &wgpu::Device) -> Result<(), GpuError> {
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|err| GpuError::DeviceLost(err.to_string()))
}

/// The result of `map_async`, delivered to whoever awaits it.
#[derive(Default)]
struct MapSlot {
    result: Option<Result<(), wgpu::BufferAsyncError>>,
    waker: Option<Waker>,
}

/// Maps the first `bytes` of `buffer` for reading. On native backends the poll inside runs the
/// callback at once; in a browser the future completes when the page's event loop does.
async fn map_read(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Result<(), GpuError> {
    let slot = Arc::new(Mutex::new(MapSlot::default()));
    let callback_slot = slot.clone();
    buffer.map_async(wgpu::MapMode::Read, ..bytes, move |result| {
        let mut slot = callback_slot.lock().unwrap_or_else(|p| p.into_inner());
        slot.result = Some(result);
        if let Some(waker) = slot.waker.take() {
            waker.wake();
        }
    });
    wait(device)?;
    std::future::poll_fn(|cx| {
        let mut slot = slot.lock().unwrap_or_else(|p| p.into_inner());
        match slot.result.take() {
            Some(result) => Poll::Ready(result.map_err(|err| GpuError::Readback(err.to_string()))),
            None => {
                slot.waker = Some(cx.waker().clone());
                Poll::Pending
            }
        }
    })
    .await
}
