//! The frame bindings (group 1 of `shaders/render.wgsl`): the per-dispatch parameters (slots
//! bound by dynamic offset), the
//! accumulation buffer of per-pixel records for one band of rows, and the feature sums of the
//! same pixels (`film::features::FeaturePixel`) when asked for, each with the staging buffer it
//! is read back through. Made once per renderer and grown when a request needs a larger band, so
//! repeated renders allocate nothing. It knows nothing of the scene.

use super::stream::PARAM_SLOTS;
use super::timer::PassTimer;
use super::{device::scoped, pipeline::RenderPipeline, GpuError};
use crate::film::features::FeaturePixel;
use bytemuck::{Pod, Zeroable};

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
    /// Image coordinates of the first pixel the accumulation buffer holds.
    pub band_x: u32,
    pub band_y: u32,
    /// Pixels per row of the accumulation buffer.
    pub band_width: u32,
    /// 1 when the kernel adds the samples' feature values to the feature buffer, else 0.
    pub features: u32,
    /// The trip count of the kernel's loop-cut detector (`LOOP_CHECK`; 0 turns it off): a loop
    /// the compiler cannot fold, which runs fewer times only when the adapter cut loops short.
    pub loop_check: u32,
    pub _pad2: u32,
}

/// The trip count of the loop-cut detector in `shaders/render.wgsl`: at least 2, so that a
/// loop cut to one iteration shows.
pub const LOOP_CHECK: u32 = 2;

impl FrameParams {
    /// The paths (pixel samples) the dispatch traces.
    pub fn paths(&self) -> u64 {
        u64::from(self.rect_width) * u64::from(self.rect_height) * u64::from(self.sample_count)
    }
}

/// One pixel's samples on the device, twin of `AccumulationRecord` in `shaders/render.wgsl`:
/// `u64` values are (low, high) pairs of `u32` words.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct AccumulationRecord {
    /// Per channel, the fixed-point sum (`film::fixed`).
    pub sum: [[u32; 2]; 3],
    pub rays: [u32; 2],
    /// Samples added, invalid ones included.
    pub samples: u32,
    /// Samples dropped for a NaN, infinite or negative channel.
    pub invalid: u32,
    /// BVH walks whose stack overflowed.
    pub overflows: u32,
    /// Dispatches in which the adapter cut this pixel's loops short (a software adapter's
    /// loop cap, `plan::SOFTWARE_LOOP_CAP`): its sums are wrong, and the render fails.
    pub loops_cut: u32,
}

/// A (low, high) pair of words as a `u64`.
pub fn wide(words: [u32; 2]) -> u64 {
    u64::from(words[0]) | (u64::from(words[1]) << 32)
}

impl AccumulationRecord {
    /// The fixed-point sums as `u64`.
    pub fn sums(&self) -> [u64; 3] {
        self.sum.map(wide)
    }
}

/// Bytes of one pixel's record.
pub const RECORD_BYTES: u64 = std::mem::size_of::<AccumulationRecord>() as u64;

/// Bytes of one pixel's feature sums. No more than an accumulation record, so a band that the
/// accumulation limit allows fits the feature buffer too.
pub const FEATURE_BYTES: u64 = std::mem::size_of::<FeaturePixel>() as u64;
const _: () = assert!(FEATURE_BYTES <= RECORD_BYTES);

/// The group 1 resources for bands of up to `capacity` pixels.
#[derive(Debug)]
pub struct Frame {
    /// Pixels the accumulation buffer holds.
    pub capacity: u64,
    /// `stream::PARAM_SLOTS` slots of `FrameParams`, `param_stride` bytes apart (the device's
    /// uniform offset alignment), bound one at a time by dynamic offset.
    pub params: wgpu::Buffer,
    pub param_stride: u32,
    pub accumulation: wgpu::Buffer,
    /// Mappable copy of the accumulation, for readback.
    pub staging: wgpu::Buffer,
    /// Pixels the feature buffer holds: `capacity` when made for feature buffers, else 1 (an
    /// unused record, as a binding cannot be empty).
    pub feature_capacity: u64,
    pub features: wgpu::Buffer,
    /// Mappable copy of the feature buffer.
    pub feature_staging: wgpu::Buffer,
    pub group: wgpu::BindGroup,
    /// The device time of each submission, where the device has timestamp queries.
    pub timer: Option<PassTimer>,
}

impl Frame {
    /// Buffers and bind group for bands of `capacity` pixels, with feature sums for all of
    /// them when `features`.
    pub async fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipeline: &RenderPipeline,
        capacity: u64,
        features: bool,
    ) -> Result<Frame, GpuError> {
        let bytes = capacity * RECORD_BYTES;
        let feature_capacity = if features { capacity } else { 1 };
        let feature_bytes = feature_capacity * FEATURE_BYTES;
        let align = device.limits().min_uniform_buffer_offset_alignment;
        let param_stride = (size_of::<FrameParams>() as u32).next_multiple_of(align);
        scoped(device, || {
            let buffer = |label, size, usage| super::device::buffer(device, label, size, usage);
            use wgpu::BufferUsages as U;
            let params = buffer(
                "frame parameters",
                u64::from(param_stride * PARAM_SLOTS),
                U::UNIFORM | U::COPY_DST,
            );
            let accumulation = buffer(
                "accumulation",
                bytes,
                U::STORAGE | U::COPY_SRC | U::COPY_DST,
            );
            let staging = buffer("readback", bytes, U::MAP_READ | U::COPY_DST);
            let feature_buffer = buffer(
                "features",
                feature_bytes,
                U::STORAGE | U::COPY_SRC | U::COPY_DST,
            );
            let feature_staging =
                buffer("feature readback", feature_bytes, U::MAP_READ | U::COPY_DST);
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("frame"),
                layout: &pipeline.frame_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &params,
                            offset: 0,
                            size: std::num::NonZeroU64::new(size_of::<FrameParams>() as u64),
                        }),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: accumulation.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: feature_buffer.as_entire_binding(),
                    },
                ],
            });
            Frame {
                capacity,
                params,
                param_stride,
                accumulation,
                staging,
                feature_capacity,
                features: feature_buffer,
                feature_staging,
                group,
                timer: PassTimer::new(device, queue),
            }
        })
        .await
    }
}
