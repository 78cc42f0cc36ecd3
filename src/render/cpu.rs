//! `CpuRenderer`: the CPU backend of the facade, the scene's buffers and a pool of worker
//! threads made once, so that each call (a full render, a preview frame, a shard) only traces.
//! The work itself is `crate::cpu::render`.

use super::{Progress, RenderError, Rendered, Request};
use crate::layout::{CameraRecord, SceneBuffers, SceneHeader};
use std::sync::Arc;

/// The most worker threads a CPU renderer runs. More than any machine has cores; the bound
/// keeps a typo (`--threads 4000000000`) from asking the system for billions of threads.
pub const MAX_THREADS: usize = 1024;

/// Renders requests of one scene on the CPU.
pub struct CpuRenderer {
    buffers: Arc<SceneBuffers>,
    pool: rayon::ThreadPool,
}

impl CpuRenderer {
    /// A renderer of `buffers` on `threads` worker threads (None: one per core), 1 to
    /// `MAX_THREADS`; failing to start them is an error, not a panic.
    pub fn new(
        buffers: impl Into<Arc<SceneBuffers>>,
        threads: Option<usize>,
    ) -> Result<CpuRenderer, RenderError> {
        let mut builder = rayon::ThreadPoolBuilder::new().thread_name(|i| format!("render-{i}"));
        if let Some(n) = threads {
            if n == 0 || n > MAX_THREADS {
                return Err(RenderError::Threads {
                    requested: n,
                    max: MAX_THREADS,
                });
            }
            builder = builder.num_threads(n);
        }
        let pool = builder.build().map_err(|err| RenderError::ThreadPool {
            threads: threads.unwrap_or_else(rayon::current_num_threads),
            message: err.to_string(),
        })?;
        Ok(CpuRenderer {
            buffers: buffers.into(),
            pool,
        })
    }

    /// The worker threads.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Renders the same scene from another camera or at another image size from now on (an
    /// interactive preview). The buffers are copied only if someone else shares them.
    pub fn set_view(&mut self, header: &SceneHeader, camera: &CameraRecord) {
        let buffers = Arc::make_mut(&mut self.buffers);
        buffers.header = *header;
        buffers.camera = *camera;
    }

    /// Renders `request` with the path tracer, reporting to `progress`.
    pub fn render(&self, request: &Request, progress: &Progress) -> Result<Rendered, RenderError> {
        self.render_with(request, progress, &crate::cpu::trace_sample)
    }

    /// `render` with another per-sample function in place of the path tracer (tests).
    pub fn render_with(
        &self,
        request: &Request,
        progress: &Progress,
        trace: &crate::cpu::render::TraceFn<'_>,
    ) -> Result<Rendered, RenderError> {
        let header = &self.buffers.header;
        request.check(header.width, header.height)?;
        Ok(crate::cpu::render::render(
            &self.buffers,
            &self.pool,
            request,
            progress,
            trace,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thread_count_out_of_range_is_an_error() {
        for n in [0, MAX_THREADS + 1, 4_000_000_000] {
            let err = CpuRenderer::new(SceneBuffers::default(), Some(n))
                .err()
                .expect("refused");
            assert_eq!(
                err.to_string(),
                format!("render: {n} worker threads asked for; give 1 to {MAX_THREADS}")
            );
        }
        assert_eq!(
            CpuRenderer::new(SceneBuffers::default(), Some(3))
                .unwrap()
                .threads(),
            3
        );
    }
}
