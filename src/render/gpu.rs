//! `GpuRenderer`: the GPU backend of the facade (the `gpu` feature): a device, the compute
//! pipeline, the scene uploaded and bound, and the frame buffers, made once, so that each call
//! (a full render, a preview frame, a shard) only dispatches and reads back. Async at its core
//! and free of threads; `Renderer::render` blocks on it at the edge. The work is `crate::gpu`.

use super::{Progress, Rendered, Request};
use crate::gpu::dispatch::{self, Target};
use crate::gpu::frame::{Frame, RECORD_BYTES};
use crate::gpu::pace::Pace;
use crate::gpu::pipeline::{self, Kernels, RenderPipeline};
use crate::gpu::plan::{Budget, Plan};
use crate::gpu::upload::{self, SceneOnDevice};
use crate::gpu::{device, Gpu, GpuError};
use crate::layout::variant::Variant;
use crate::layout::{CameraRecord, SceneBuffers, SceneHeader};
use std::time::Instant;

/// Renders requests of one scene on one device.
pub struct GpuRenderer {
    gpu: Gpu,
    pipeline: RenderPipeline,
    header: SceneHeader,
    scene: SceneOnDevice,
    scene_group: wgpu::BindGroup,
    budget: Budget,
    /// The samples per pixel of one dispatch: the budget's, within its loop cap for this scene
    /// (`Budget::samples_under_cap`).
    samples_per_dispatch: u32,
    /// The device's time per path, measured over the renders so far: it sizes the dispatches.
    pace: Pace,
    /// The frame buffers of the largest band rendered so far.
    frame: Option<Frame>,
}

impl GpuRenderer {
    /// Uploads `buffers` to `gpu`'s device and binds them for the pipeline of their variant,
    /// taken from `kernels` or made there (a pipeline takes a second or so to build on a
    /// software adapter, so callers keep their cache).
    pub async fn new(
        gpu: &Gpu,
        kernels: &Kernels,
        buffers: &SceneBuffers,
        budget: Budget,
    ) -> Result<GpuRenderer, GpuError> {
        let pipeline = kernels.get(&gpu.device, &Variant::of(buffers)).await?;
        GpuRenderer::with_pipeline(gpu, &pipeline, buffers, budget).await
    }

    /// `new` with a pipeline of the caller's, whose variant must cover the scene's
    /// (`Variant::covers`; a benchmark's or test's universal kernel with the scene's stack).
    pub async fn with_pipeline(
        gpu: &Gpu,
        pipeline: &RenderPipeline,
        buffers: &SceneBuffers,
        budget: Budget,
    ) -> Result<GpuRenderer, GpuError> {
        let variant = Variant::of(buffers);
        if !pipeline.variant.covers(&variant) {
            return Err(GpuError::Validation(format!(
                "the pipeline of {:?} cannot render a scene of {variant:?}",
                pipeline.variant
            )));
        }
        let device = &gpu.device;
        let scene = device::scoped(device, || {
            upload::upload(device, &gpu.queue, buffers, pipeline.tables)
        })
        .await??;
        let scene_group = device::scoped(device, || {
            pipeline::scene_bind_group(device, pipeline, &scene)
        })
        .await?;
        Ok(GpuRenderer {
            gpu: gpu.clone(),
            pipeline: pipeline.clone(),
            header: buffers.header,
            scene,
            scene_group,
            budget,
            samples_per_dispatch: budget.samples_under_cap(buffers, &pipeline.variant),
            pace: Pace::new(budget.dispatch_target),
            frame: None,
        })
    }

    /// Opens a device on `adapter` able to hold `buffers`, builds the pipeline, and uploads the
    /// scene, with the adapter's default budget.
    pub async fn open(
        adapter: &wgpu::Adapter,
        buffers: &SceneBuffers,
    ) -> Result<GpuRenderer, GpuError> {
        let gpu = device::open(adapter).await?;
        let budget = Budget::for_adapter(&gpu.info);
        GpuRenderer::new(&gpu, &Kernels::new(), buffers, budget).await
    }

    /// The device and adapter rendered on.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Renders the same scene from another camera or at another image size from now on (an
    /// interactive preview): only the two uniforms are rewritten. `header` must be the
    /// scene's own but for its size, samples and seed.
    pub fn set_view(&mut self, header: &SceneHeader, camera: &CameraRecord) {
        debug_assert_eq!(
            (
                header.primitive_count,
                header.light_count,
                header.node_count
            ),
            (
                self.header.primitive_count,
                self.header.light_count,
                self.header.node_count
            ),
            "the view of the scene uploaded"
        );
        upload::write_view(&self.gpu.queue, &self.scene, header, camera);
        self.header = *header;
    }

    /// Renders `request`, reporting to `progress`.
    pub async fn render(
        &mut self,
        request: &Request,
        progress: &Progress,
    ) -> Result<Rendered, super::RenderError> {
        request.check(self.header.width, self.header.height)?;
        let start = Instant::now();
        let plan = self.plan(request)?;
        self.grow_frame(plan.band_pixels(), request.features)
            .await?;
        let target = Target {
            device: &self.gpu.device,
            queue: &self.gpu.queue,
            pipeline: &self.pipeline,
            scene: &self.scene_group,
            frame: self.frame.as_ref().expect("grown above"),
        };
        let pace = &mut self.pace;
        let out = dispatch::render(&target, &plan, request.features, progress, pace).await?;
        // Errors outside the render's error scopes reach the device's watchers.
        self.gpu.health.check()?;
        Ok(Rendered {
            film: out.film,
            rays: out.rays,
            invalid_samples: out.invalid_samples,
            overflows: out.overflows,
            cancelled: out.cancelled,
            elapsed: start.elapsed(),
            features: out.features,
        })
    }

    /// The plan of `request` within the budget and the device's limits.
    fn plan(&self, request: &Request) -> Result<Plan, GpuError> {
        let limits = self.gpu.device.limits();
        let bytes = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size)
            .min(self.budget.accumulation_bytes);
        Plan::new(
            request.region,
            request.samples.clone(),
            self.pace
                .paths_per_dispatch(self.budget.paths_for(&self.header)),
            bytes / RECORD_BYTES,
            self.budget.pass_paths,
        )
        .map(|plan| {
            let plan = plan.with_samples_per_dispatch(self.samples_per_dispatch);
            // Under a loop cap (software adapters) each invocation traces every sample the
            // cap allows, loading and storing its record once for them all.
            match self.budget.loop_cap {
                Some(_) => plan.with_samples_per_invocation(self.samples_per_dispatch),
                None => plan,
            }
        })
    }

    /// Makes the frame buffers hold bands of `pixels` (and their feature sums, when
    /// `features`) if they hold fewer (or do not exist).
    async fn grow_frame(&mut self, pixels: u64, features: bool) -> Result<(), GpuError> {
        let small = |f: &Frame| f.capacity < pixels || (features && f.feature_capacity < pixels);
        if self.frame.as_ref().is_none_or(small) {
            // The old buffers go first, so both never exist at once.
            let capacity = self.frame.as_ref().map_or(0, |f| f.capacity).max(pixels);
            let features = features || self.frame.as_ref().is_some_and(|f| f.feature_capacity > 1);
            self.frame = None;
            let gpu = &self.gpu;
            let frame = Frame::new(&gpu.device, &gpu.queue, &self.pipeline, capacity, features);
            let frame = frame.await?;
            self.frame = Some(frame);
        }
        Ok(())
    }
}
