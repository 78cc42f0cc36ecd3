//! `GpuError`, every way the GPU renderer can fail, each variant a message for the user. It
//! knows nothing of how the failures are detected.

/// A failure of the GPU renderer. Messages are lowercase and start with `gpu:`.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter was found, or none whose name contains the one asked for.
    #[error("{}", no_adapter_message(.requested.as_deref(), .found))]
    NoAdapter {
        /// The name asked for (`--adapter` or `WGPU_ADAPTER_NAME`), if any.
        requested: Option<String>,
        /// The names of the adapters that were found.
        found: Vec<String>,
    },
    /// The adapter would not open a device with the features and limits asked for.
    #[error("gpu: cannot open a device on {adapter}: {message}")]
    RequestDevice { adapter: String, message: String },
    /// The adapter lacks a capability the renderer needs (for example, enough storage
    /// buffers per shader stage, as on WebGL2-class devices).
    #[error("gpu: unsupported adapter: {0}; pass --backend cpu")]
    Unsupported(String),
    /// The device was lost (driver reset, watchdog, or destroyed) while rendering.
    #[error("gpu: device lost: {0}")]
    DeviceLost(String),
    /// The device ran out of memory.
    #[error("gpu: out of memory: {0}")]
    OutOfMemory(String),
    /// wgpu rejected a call: a bug in the renderer or a shader the device cannot compile.
    #[error("gpu: validation error: {0}")]
    Validation(String),
    /// wgpu failed internally (for example, the backend's shader compiler crashed).
    #[error("gpu: internal error: {0}")]
    Internal(String),
    /// The accumulation buffer exceeds an adapter limit (the record tables are
    /// `TableTooLarge`, the environment map `EnvironmentTooLarge`, the image textures
    /// `TextureTooLarge`).
    #[error(
        "gpu: the {buffer} buffer needs {size} bytes, over this adapter's {limit_name} of {limit} \
         bytes; simplify the scene, lower the resolution, or pass --backend cpu"
    )]
    TooLarge {
        /// Which: `accumulation`.
        buffer: &'static str,
        size: u64,
        limit: u64,
        /// The `wgpu::Limits` field that bounds it.
        limit_name: &'static str,
    },
    /// A record table's texture (`gpu::records`) needs more layers than the adapter allows.
    #[error(
        "gpu: the {table} table holds {records} records, over the {most} that this adapter's \
         {limit_name} of {limit} allows; simplify the scene, or pass --backend cpu"
    )]
    TableTooLarge {
        /// Which table: `primitives`, `bvh_nodes`, `geometry`, ...
        table: &'static str,
        records: u64,
        /// The most records of its size the limit allows.
        most: u64,
        limit: u64,
        limit_name: &'static str,
    },
    /// The environment map's texture (the map and its sampling tables, `layout::environment`)
    /// is wider or taller than the adapter's 2-D textures (`max_texture_dimension_2d`). The
    /// loader's bound on the image (8192 × 4096) fits WebGPU's default of 8192, so only a
    /// smaller adapter meets it.
    #[error(
        "gpu: the environment map's texture (the map and its sampling tables) is {side} texels \
         a side, over this adapter's max_texture_dimension_2d of {limit}; use a smaller map, or \
         pass --backend cpu"
    )]
    EnvironmentTooLarge { side: u64, limit: u64 },
    /// The image textures' array exceeds an adapter limit.
    #[error(
        "gpu: the image textures need {size} {what}, over this adapter's {limit_name} of \
         {limit}; use smaller or fewer images, or pass --backend cpu"
    )]
    TextureTooLarge {
        /// What is counted: texels a side, layers, bytes.
        what: &'static str,
        size: u64,
        limit: u64,
        limit_name: &'static str,
    },
    /// The adapter stopped the kernel's loops short (gallivm's cap on the loop iterations of
    /// one SIMD chunk, on lavapipe and llvmpipe): the image would be silently wrong.
    #[error(
        "gpu: the adapter cut the kernel's loops short at pixel ({x}, {y}), so the image would \
         be wrong; simplify the scene or pass --backend cpu"
    )]
    LoopsCut { x: u32, y: u32 },
    /// Reading the result back failed, or it does not hold the samples traced.
    #[error("gpu: cannot read the image back: {0}")]
    Readback(String),
}

impl From<wgpu::Error> for GpuError {
    fn from(err: wgpu::Error) -> Self {
        match err {
            wgpu::Error::OutOfMemory { .. } => GpuError::OutOfMemory(err.to_string()),
            wgpu::Error::Validation { .. } => GpuError::Validation(err.to_string()),
            wgpu::Error::Internal { .. } => GpuError::Internal(err.to_string()),
        }
    }
}

/// The message of `GpuError::NoAdapter`: what was looked for, what was found, and how to get a
/// software adapter where there is no GPU.
pub fn no_adapter_message(requested: Option<&str>, found: &[String]) -> String {
    let what = match requested {
        Some(name) => format!("gpu: no adapter whose name contains {name:?}"),
        None => "gpu: no GPU adapter found".to_string(),
    };
    let found = if found.is_empty() {
        "none found".to_string()
    } else {
        format!("found: {}", found.join(", "))
    };
    format!(
        "{what} ({found}); for software Vulkan install lavapipe with \
         `apt-get install mesa-vulkan-drivers`, or pass --backend cpu"
    )
}
