//! `raytracer info`: every GPU adapter wgpu finds, the one a render would use, and the limits of
//! that one that bound a scene. Only glue over `gpu::adapter`; a build without the `gpu`
//! feature says it has no GPU renderer.

#[cfg(feature = "gpu")]
use super::print::print;
#[cfg(feature = "gpu")]
use crate::gpu::adapter;
#[cfg(feature = "gpu")]
use std::fmt::Write as _;
use std::process::ExitCode;

/// Arguments of `raytracer info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    /// Show the adapter whose name contains NAME (case-insensitive) as the one in use.
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
}

/// Runs `raytracer info`.
#[cfg(not(feature = "gpu"))]
pub fn run(_: &InfoArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("this build has no GPU renderer (it was built without the `gpu` feature)")
}

/// Runs `raytracer info`.
#[cfg(feature = "gpu")]
pub fn run(args: &InfoArgs) -> anyhow::Result<ExitCode> {
    let instance = adapter::instance();
    let adapters = pollster::block_on(adapter::adapters(&instance));
    let infos: Vec<wgpu::AdapterInfo> = adapters.iter().map(wgpu::Adapter::get_info).collect();
    let requested = adapter::requested_name(args.adapter.as_deref());
    let chosen = adapter::choose_index(&infos, requested.as_deref());
    // Writing to a String cannot fail, so the results of `writeln!` are discarded.
    let mut out = String::new();
    let _ = writeln!(out, "adapters:");
    for (index, info) in infos.iter().enumerate() {
        let mark = if Some(index) == chosen { "*" } else { " " };
        let kind = if adapter::is_software(info) {
            "software"
        } else {
            "hardware"
        };
        let _ = writeln!(out, "  {mark} {} [{kind}]", adapter::describe(info));
    }
    let Some(index) = chosen else {
        print(&out)?;
        let found: Vec<String> = infos.iter().map(adapter::describe).collect();
        anyhow::bail!(crate::gpu::no_adapter_message(requested.as_deref(), &found));
    };
    let info = &infos[index];
    let _ = writeln!(out, "in use: {}", info.name);
    let _ = writeln!(
        out,
        "--backend auto renders on: {}",
        if adapter::auto_uses_gpu(info) {
            "gpu"
        } else {
            "cpu (only a software adapter, and the CPU renderer is faster on it)"
        }
    );
    let limits = adapters[index].limits();
    let _ = writeln!(out, "limits:");
    let _ = writeln!(
        out,
        "  max_storage_buffer_binding_size: {}",
        limits.max_storage_buffer_binding_size
    );
    let _ = writeln!(out, "  max_buffer_size: {}", limits.max_buffer_size);
    let _ = writeln!(
        out,
        "  max_texture_array_layers: {}",
        limits.max_texture_array_layers
    );
    let _ = writeln!(
        out,
        "  max_storage_buffers_per_shader_stage: {}",
        limits.max_storage_buffers_per_shader_stage
    );
    let _ = writeln!(
        out,
        "  max_compute_workgroups_per_dimension: {}",
        limits.max_compute_workgroups_per_dimension
    );
    let _ = writeln!(
        out,
        "  max_compute_invocations_per_workgroup: {}",
        limits.max_compute_invocations_per_workgroup
    );
    print(&out)?;
    Ok(ExitCode::SUCCESS)
}
