//! Finding a GPU: the wgpu instance (its backends from `WGPU_BACKEND`), the adapters it sees,
//! and the choice among them (a name from `--adapter` or `WGPU_ADAPTER_NAME`, else the best
//! kind of device). It knows nothing of scenes or of what will run on the device.

use super::GpuError;

/// A wgpu instance without a display, its backends and flags taken from the usual environment
/// variables (`WGPU_BACKEND`, `WGPU_DEBUG`, ...). On a headless machine the Vulkan loader's
/// device-selection layer is switched off first (`quiet_headless_probe`).
pub fn instance() -> wgpu::Instance {
    quiet_headless_probe();
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

/// Mesa's implicit Vulkan layer `VK_LAYER_MESA_device_select` orders the GPUs by the display
/// they drive; to find it, it connects to Wayland, whose client library prints "error:
/// XDG_RUNTIME_DIR is invalid or not set in the environment." twice where there is no session,
/// as on a server or in CI. With no display to find (neither `WAYLAND_DISPLAY` nor `DISPLAY`
/// set) the layer has nothing to do, and the renderer orders adapters itself (`choose_index`),
/// so it is disabled through its own switch, `NODEVICE_SELECT`, unless the user set it. Done
/// once, before any instance exists.
fn quiet_headless_probe() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let unset = |name: &str| std::env::var_os(name).is_none_or(|v| v.is_empty());
        if cfg!(target_os = "linux")
            && unset("WAYLAND_DISPLAY")
            && unset("DISPLAY")
            && std::env::var_os("NODEVICE_SELECT").is_none()
        {
            std::env::set_var("NODEVICE_SELECT", "1");
        }
    });
}

/// Every adapter the instance can see, in the instance's order.
pub async fn adapters(instance: &wgpu::Instance) -> Vec<wgpu::Adapter> {
    instance.enumerate_adapters(wgpu::Backends::all()).await
}

/// True for a software rasteriser (lavapipe, llvmpipe, WARP, SwiftShader).
pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

/// How much `auto` wants an adapter: any hardware device over a software one, a discrete GPU
/// over an integrated one, and Vulkan, Metal or DX12 over GL (whose compute is weakest, and
/// which sees llvmpipe a second time beside lavapipe). Higher is better.
pub fn preference(info: &wgpu::AdapterInfo) -> (u8, u8) {
    let device = match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 4,
        wgpu::DeviceType::IntegratedGpu => 3,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 1,
        wgpu::DeviceType::Cpu => 0,
    };
    let backend = match info.backend {
        wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 2,
        wgpu::Backend::BrowserWebGpu => 1,
        wgpu::Backend::Gl | wgpu::Backend::Noop => 0,
    };
    (device, backend)
}

/// The name asked for: `--adapter NAME` first, else `WGPU_ADAPTER_NAME`. (wgpu's own
/// `initialize_adapter_from_env` panics when no adapter matches, so the variable is read here
/// with the same meaning: a case-insensitive part of the adapter's name.)
pub fn requested_name(flag: Option<&str>) -> Option<String> {
    flag.map(str::to_string)
        .or_else(|| std::env::var("WGPU_ADAPTER_NAME").ok())
        .filter(|name| !name.is_empty())
}

/// Index into `infos` of the adapter to use: among those whose name contains `name` (all of
/// them when `name` is None), the most preferred, the first on ties. None when none qualifies.
pub fn choose_index(infos: &[wgpu::AdapterInfo], name: Option<&str>) -> Option<usize> {
    let name = name.map(str::to_lowercase);
    infos
        .iter()
        .enumerate()
        .filter(|(_, info)| {
            name.as_deref()
                .is_none_or(|name| info.name.to_lowercase().contains(name))
        })
        // `max_by_key` keeps the last maximum; reversing keeps the first.
        .rev()
        .max_by_key(|(_, info)| preference(info))
        .map(|(index, _)| index)
}

/// The adapter to render on: see `requested_name` and `choose_index`.
pub async fn choose(
    instance: &wgpu::Instance,
    flag: Option<&str>,
) -> Result<wgpu::Adapter, GpuError> {
    let mut adapters = adapters(instance).await;
    let infos: Vec<wgpu::AdapterInfo> = adapters.iter().map(wgpu::Adapter::get_info).collect();
    let requested = requested_name(flag);
    match choose_index(&infos, requested.as_deref()) {
        Some(index) => Ok(adapters.swap_remove(index)),
        None => Err(GpuError::NoAdapter {
            requested,
            found: infos.iter().map(describe).collect(),
        }),
    }
}

/// One line naming an adapter: `name (backend, device type, driver)`.
pub fn describe(info: &wgpu::AdapterInfo) -> String {
    let driver = [info.driver.as_str(), info.driver_info.as_str()]
        .into_iter()
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    format!(
        "{} ({:?}, {:?}, driver {})",
        info.name,
        info.backend,
        info.device_type,
        if driver.is_empty() {
            "unknown"
        } else {
            &driver
        }
    )
}

/// Whether `--backend auto` renders on the GPU given the adapter it would use: always on a
/// hardware adapter; on a software one only if it beat the CPU renderer in the benchmark.
pub fn auto_uses_gpu(info: &wgpu::AdapterInfo) -> bool {
    !is_software(info) || SOFTWARE_GPU_BEATS_CPU
}

/// Whether the GPU path on a software adapter (lavapipe) out-ran the CPU renderer in
/// `cargo bench --bench render`. It did not: on a 2-core machine (release build, 160x90; see
/// BENCHMARKS.md), the CPU renderer on both cores traced 2,021,681 / 1,434,925 / 471,251
/// samples/s on the reference, example and 100k-primitive grid scenes, lavapipe (LLVM 15,
/// 256-bit) 158,907 / 93,725 / 32,883: 13 to 15 times fewer (10 to 17 over three runs), before
/// 2 to 5 s of pipeline compilation. A software rasteriser runs the megakernel's divergent
/// paths in 8-wide SIMD lanes, while the CPU renderer runs them scalar. Measured again with
/// several dispatches per submission and submissions in flight (BENCHMARKS.md, "GPU host
/// side"): lavapipe rendered 0.10 (example) and 0.10 (Cornell box) of the CPU renderer's
/// samples per CPU-second; with the kernel specialised per scene (BENCHMARKS.md, "Kernel
/// variants") 0.25 (example) and 0.23 (Cornell box); with several samples per invocation
/// under the loop cap (BENCHMARKS.md, "Where lavapipe's time goes") 0.23 and 0.24; with the
/// walks testing primitives group by group (BENCHMARKS.md, "A walk's primitives tested group
/// by group") 0.31 and 0.32; with the record tables as storage textures (BENCHMARKS.md,
/// "Record tables as storage textures") 0.31 / 0.27 and 0.41 / 0.42 in two runs; with the
/// walks' tests computing roots and no turn of a walk wasted (BENCHMARKS.md, "No turn of a walk
/// runs only to learn it is over") 0.51 / 0.42 and 0.70 / 0.58. On a quieter machine, where
/// that build made 0.56 to 0.60 and 0.63 to 0.88 in three runs, with paths regenerated in the
/// kernel (BENCHMARKS.md, "Paths regenerated in the kernel") 0.68 to 0.99 and 0.80 to 0.91, and
/// 0.25 on the second book's final scene: close to the CPU renderer on the small scenes, not
/// faster, so this stays false until the benchmark says otherwise.
pub const SOFTWARE_GPU_BEATS_CPU: bool = false;
