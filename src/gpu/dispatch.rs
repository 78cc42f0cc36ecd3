//! Bounded, progressive rendering on the device: the loop over a plan's passes, bands and
//! dispatches, handed to a `Stream` (several dispatches a submission, a few submissions in
//! flight), a cancellation check between passes, and the readback of each band into the host
//! film (`readback`). It knows nothing of the scene beyond its bind group.

use super::device::scoped;
use super::frame::{Frame, FrameParams, LOOP_CHECK};
use super::pace::Pace;
use super::pipeline::RenderPipeline;
use super::plan::Plan;
use super::readback::{add_band, Accumulated};
use super::stream::Stream;
use super::GpuError;
use crate::render::Progress;

/// Invocations per workgroup along x and y (`@workgroup_size` in `shaders/render.wgsl`).
pub const WORKGROUP_SIZE: (u32, u32) = (8, 8);

/// What a render runs on: the device, the pipeline, the scene's bind group and the frame.
pub struct Target<'a> {
    pub device: &'a wgpu::Device,
    pub queue: &'a wgpu::Queue,
    pub pipeline: &'a RenderPipeline,
    pub scene: &'a wgpu::BindGroup,
    pub frame: &'a Frame,
}

/// Renders `plan` on `target` (whose frame holds at least a band, and its feature sums when
/// `features`), reporting to `progress`, and adding what it measures to `pace`.
///
/// A region of one band stays on the device across passes and is read back once. A region of
/// several bands is rendered pass by pass over every band, each band read back and added to the
/// host film after its share of the pass (the sums are integers, so adding is exact): a
/// cancellation between passes then leaves every pixel with the same samples too.
pub async fn render(
    target: &Target<'_>,
    plan: &Plan,
    features: bool,
    progress: &Progress,
    pace: &mut Pace,
) -> Result<Accumulated, GpuError> {
    assert!(
        !features || target.frame.feature_capacity >= plan.band_pixels(),
        "the frame holds the band's feature sums"
    );
    let mut out = Accumulated::new(plan.region, features);
    let resident = plan.is_resident();
    let mut done = 0u32;
    if resident {
        clear(target).await?;
    }
    let mut stream = Stream::new(target, pace, progress);
    for pass in plan.passes() {
        // Only passes begun are in flight: a cancellation leaves every pixel the same samples.
        if progress.is_cancelled() {
            out.cancelled = true;
            break;
        }
        for band in plan.bands() {
            if !resident {
                clear(target).await?;
            }
            for params in plan.dispatches(band, pass.clone()) {
                let params = FrameParams {
                    features: u32::from(features),
                    loop_check: LOOP_CHECK,
                    ..params
                };
                stream.push(params).await?;
            }
            if !resident {
                stream.finish().await?;
                let samples = pass.len() as u32;
                add_band(
                    target.device,
                    target.queue,
                    target.frame,
                    band,
                    samples,
                    &mut out,
                )
                .await?;
            }
        }
        done += pass.len() as u32;
        stream.end_pass();
    }
    stream.finish().await?;
    if resident && done > 0 {
        let band = (plan.region.y, plan.region.height);
        add_band(
            target.device,
            target.queue,
            target.frame,
            band,
            done,
            &mut out,
        )
        .await?;
    }
    Ok(out)
}

/// Zeroes the accumulation buffer.
async fn clear(target: &Target<'_>) -> Result<(), GpuError> {
    scoped(target.device, || {
        let mut encoder = target.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(&target.frame.accumulation, 0, None);
        encoder.clear_buffer(&target.frame.features, 0, None);
        target.queue.submit([encoder.finish()]);
    })
    .await
}
