//! Opening a device on an adapter: the limits the scene needs (within the adapter's), and the
//! watchers that turn a lost device or an uncaptured error into a `GpuError` instead of a panic.
//! It knows nothing of the scene's contents, only of its buffer sizes.

use super::GpuError;
use std::sync::{Arc, Mutex};

/// Storage buffers the kernel binds: the accumulation and the feature sums (group 1; the
/// scene's record tables are textures), within WebGPU's default of 8.
pub const STORAGE_BUFFERS: u32 = 2;

/// The limits to ask for: WebGPU's defaults (or the downlevel ones on an adapter below them),
/// raised to what the kernel needs, to as much of `plan::DEFAULT_ACCUMULATION_BYTES` as the
/// adapter allows (so large images need few bands), to the adapter's texture array layers
/// (so large scenes fit their record tables, `gpu::records`), and to the storage textures the
/// tables need as storage textures where the adapter has them (`TableAccess`). Fails with
/// `Unsupported` when the adapter cannot bind `STORAGE_BUFFERS` storage buffers.
pub fn required_limits(adapter: &wgpu::Limits) -> Result<wgpu::Limits, GpuError> {
    let accumulation = super::plan::DEFAULT_ACCUMULATION_BYTES
        .min(adapter.max_storage_buffer_binding_size)
        .min(adapter.max_buffer_size);
    if adapter.max_storage_buffers_per_shader_stage < STORAGE_BUFFERS {
        return Err(GpuError::Unsupported(format!(
            "the adapter binds at most {} storage buffers per shader stage, the renderer needs \
             {STORAGE_BUFFERS}",
            adapter.max_storage_buffers_per_shader_stage
        )));
    }
    let mut limits = wgpu::Limits::default();
    if !limits.check_limits(adapter) {
        limits = wgpu::Limits::downlevel_defaults();
    }
    limits.max_storage_buffer_binding_size =
        limits.max_storage_buffer_binding_size.max(accumulation);
    limits.max_buffer_size = limits.max_buffer_size.max(accumulation);
    limits.max_storage_buffers_per_shader_stage = limits
        .max_storage_buffers_per_shader_stage
        .max(STORAGE_BUFFERS);
    let tables = super::records::TableAccess::STORAGE_TEXTURES;
    if adapter.max_storage_textures_per_shader_stage >= tables {
        limits.max_storage_textures_per_shader_stage =
            limits.max_storage_textures_per_shader_stage.max(tables);
    }
    limits.max_texture_array_layers = limits
        .max_texture_array_layers
        .max(adapter.max_texture_array_layers);
    Ok(limits)
}

/// What has gone wrong on a device outside any error scope: its loss, or an uncaptured error.
/// Cloned into wgpu's callbacks; read between dispatches.
#[derive(Debug, Clone, Default)]
pub struct Health {
    failure: Arc<Mutex<Option<String>>>,
    lost: Arc<Mutex<Option<String>>>,
}

impl Health {
    /// Installs the device-lost callback and the uncaptured-error handler on `device`.
    pub fn watch(device: &wgpu::Device) -> Health {
        let health = Health::default();
        let lost = health.lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            let mut lost = lost.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            lost.get_or_insert(format!("{reason:?}: {message}"));
        });
        let failure = health.failure.clone();
        device.on_uncaptured_error(Arc::new(move |err: wgpu::Error| {
            let mut failure = failure
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            failure.get_or_insert(err.to_string());
        }));
        health
    }

    /// The first failure seen so far, as a `GpuError`.
    pub fn check(&self) -> Result<(), GpuError> {
        let lost = self.lost.lock().unwrap_or_else(|p| p.into_inner()).clone();
        if let Some(message) = lost {
            return Err(GpuError::DeviceLost(message));
        }
        let failure = self
            .failure
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone();
        match failure {
            Some(message) => Err(GpuError::Validation(message)),
            None => Ok(()),
        }
    }
}

/// A device and its queue on a chosen adapter, with its health watchers. Cloning shares them.
#[derive(Debug, Clone)]
pub struct Gpu {
    pub info: wgpu::AdapterInfo,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub health: Health,
}

/// Opens a device on `adapter` with `required_limits`.
pub async fn open(adapter: &wgpu::Adapter) -> Result<Gpu, GpuError> {
    open_with_limits(adapter, required_limits(&adapter.limits())?).await
}

/// Opens a device on `adapter` with `required_limits` (within the adapter's), which decide
/// how the kernel binds the record tables (`TableAccess::of`).
pub async fn open_with_limits(
    adapter: &wgpu::Adapter,
    required_limits: wgpu::Limits,
) -> Result<Gpu, GpuError> {
    let info = adapter.get_info();
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("raytracer"),
            // Timestamp queries, where the adapter has them, time each submission (`timer`).
            required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
            required_limits,
            ..Default::default()
        })
        .await
        .map_err(|err| GpuError::RequestDevice {
            adapter: info.name.clone(),
            message: err.to_string(),
        })?;
    let health = Health::watch(&device);
    Ok(Gpu {
        info,
        device,
        queue,
        health,
    })
}

/// Blocks (on native backends) until the submitted work is done; a failure is a lost device.
pub fn wait(device: &wgpu::Device) -> Result<(), GpuError> {
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|err| GpuError::DeviceLost(err.to_string()))
}

/// A buffer of `size` bytes for `usage`, not mapped.
pub fn buffer(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage,
        mapped_at_creation: false,
    })
}

/// Runs `work` inside out-of-memory and validation error scopes and turns what they caught
/// into a `GpuError`. The scopes are thread-local in wgpu, so `work` must not await.
pub async fn scoped<T>(device: &wgpu::Device, work: impl FnOnce() -> T) -> Result<T, GpuError> {
    let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let value = work();
    let internal = internal.pop();
    let validation = validation.pop();
    let out_of_memory = out_of_memory.pop();
    match [internal.await, validation.await, out_of_memory.await]
        .into_iter()
        .flatten()
        .next()
    {
        Some(err) => Err(err.into()),
        None => Ok(value),
    }
}
