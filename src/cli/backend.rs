//! Which renderer `render` uses: `--backend cpu`, `gpu`, or `auto` (a hardware GPU when there
//! is one, else the CPU), and opening it over the flattened scene. A build without the `gpu`
//! feature renders on the CPU, and says so when the GPU is asked for.

use crate::layout::SceneBuffers;
use crate::render::{CpuRenderer, Renderer};

/// The renderer asked for on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    Auto,
    Cpu,
    Gpu,
}

/// How to open the renderer.
pub struct Options<'a> {
    pub backend: Backend,
    pub adapter: Option<&'a str>,
    pub threads: Option<usize>,
    pub verbose: bool,
}

/// Opens the renderer `options` ask for over `buffers`, printing a note on stderr when `auto`
/// settles on the CPU.
pub fn open(options: &Options<'_>, buffers: SceneBuffers) -> anyhow::Result<Renderer> {
    #[cfg(feature = "gpu")]
    if let Some(adapter) = gpu::choose(options.backend, options.adapter)? {
        return gpu::open(&adapter, &buffers, options.verbose);
    }
    #[cfg(not(feature = "gpu"))]
    if options.backend == Backend::Gpu || options.adapter.is_some() {
        anyhow::bail!(
            "this build has no GPU renderer (it was built without the `gpu` feature); pass \
             --backend cpu"
        );
    }
    let renderer = CpuRenderer::new(buffers, options.threads)?;
    if options.verbose {
        eprintln!("cpu: {} worker threads", renderer.threads());
    }
    Ok(Renderer::Cpu(renderer))
}

#[cfg(feature = "gpu")]
mod gpu {
    use super::Backend;
    use crate::gpu::adapter;
    use crate::layout::SceneBuffers;
    use crate::render::{GpuRenderer, Renderer};

    /// The adapter to render on, or None for the CPU (with a note when `auto` chose it). `gpu`
    /// (or `auto` with an adapter name) without a usable adapter is an error whose message says
    /// how to get lavapipe.
    pub fn choose(requested: Backend, name: Option<&str>) -> anyhow::Result<Option<wgpu::Adapter>> {
        if requested == Backend::Cpu {
            return Ok(None);
        }
        let instance = adapter::instance();
        let found = pollster::block_on(adapter::choose(&instance, name));
        if requested == Backend::Gpu || name.is_some() {
            return Ok(Some(found?));
        }
        match found {
            Ok(chosen) if adapter::auto_uses_gpu(&chosen.get_info()) => Ok(Some(chosen)),
            Ok(chosen) => {
                eprintln!(
                    "note: {} is a software adapter, slower than the CPU renderer here; rendering \
                     on the CPU (--backend gpu renders on it anyway)",
                    chosen.get_info().name
                );
                Ok(None)
            }
            Err(err) => {
                eprintln!("note: rendering on the CPU: {err}");
                Ok(None)
            }
        }
    }

    /// The GPU renderer on `adapter`; with `verbose`, a line on the adapter and its limits.
    pub fn open(
        adapter: &wgpu::Adapter,
        buffers: &SceneBuffers,
        verbose: bool,
    ) -> anyhow::Result<Renderer> {
        let renderer = pollster::block_on(GpuRenderer::open(adapter, buffers))?;
        if verbose {
            let gpu = renderer.gpu();
            let limits = gpu.device.limits();
            eprintln!(
                "gpu: {}; limits: max_storage_buffer_binding_size {}, max_buffer_size {}, \
                 max_texture_array_layers {}, max_compute_workgroups_per_dimension {}, \
                 max_storage_textures_per_shader_stage {} (record tables as {:?} textures)",
                adapter::describe(&gpu.info),
                limits.max_storage_buffer_binding_size,
                limits.max_buffer_size,
                limits.max_texture_array_layers,
                limits.max_compute_workgroups_per_dimension,
                limits.max_storage_textures_per_shader_stage,
                crate::gpu::records::TableAccess::of(&limits)
            );
        }
        Ok(Renderer::Gpu(Box::new(renderer)))
    }
}
