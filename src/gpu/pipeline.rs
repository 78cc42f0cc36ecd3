//! The compute pipeline of the megakernel: the bind group layouts of `shaders/bindings.wgsl`
//! (group 0, the scene) and `shaders/render.wgsl` (group 1, the frame), the shader module and the
//! pipeline, created inside error scopes so a shader the device rejects is a `GpuError` that
//! names the original file. It knows nothing of the scene's contents.

use super::{
    device::scoped, records::TableAccess, shader, specialise, upload::SceneOnDevice, GpuError,
};
use crate::layout::variant::Variant;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// The pipeline and the layouts its bind groups are made against. Cloning shares them.
#[derive(Debug, Clone)]
pub struct RenderPipeline {
    pub pipeline: wgpu::ComputePipeline,
    pub scene_layout: wgpu::BindGroupLayout,
    pub frame_layout: wgpu::BindGroupLayout,
    /// The scenes it renders: those of this variant.
    pub variant: Variant,
    /// How it reads the record tables: the scene's textures are made for it.
    pub tables: TableAccess,
}

/// The pipelines made so far, by variant: a scene reloaded with the same features (`view`,
/// tests, benchmarks) reuses its kernel. Cloning shares the cache.
#[derive(Debug, Clone, Default)]
pub struct Kernels {
    made: Arc<Mutex<HashMap<Variant, RenderPipeline>>>,
}

impl Kernels {
    pub fn new() -> Kernels {
        Kernels::default()
    }

    /// The pipeline of `variant` on `device`, made on first use. One cache serves one device.
    pub async fn get(
        &self,
        device: &wgpu::Device,
        variant: &Variant,
    ) -> Result<RenderPipeline, GpuError> {
        if let Some(p) = self.lock().get(variant) {
            return Ok(p.clone());
        }
        let made = create(device, variant).await?;
        Ok(self.lock().entry(*variant).or_insert(made).clone())
    }

    /// The variants made so far.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<Variant, RenderPipeline>> {
        // A panic while holding the lock leaves the map whole: take it anyway.
        self.made
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// How a buffer is bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BindingKind {
    Uniform,
    /// `var<storage, read>`.
    Storage,
    /// `var<storage, read_write>`.
    StorageReadWrite,
    /// A `texture_2d<f32>` of unfilterable floats (RGBA32F), read with `textureLoad`.
    Texture2d,
    /// A record table (`gpu::records`): an RGBA32Uint array texture read with `textureLoad`,
    /// a storage or a sampled one by the device's `TableAccess`.
    Records,
}

impl BindingKind {
    /// The name a browser page reads (`serve`'s layout description).
    pub fn name(self) -> &'static str {
        match self {
            BindingKind::Uniform => "uniform",
            BindingKind::Storage => "read-only-storage",
            BindingKind::StorageReadWrite => "storage",
            BindingKind::Texture2d => "texture-2d",
            BindingKind::Records => "records",
        }
    }

    /// Whether the binding is a storage buffer (of which WebGPU guarantees 8 a stage).
    pub fn is_storage(self) -> bool {
        matches!(self, BindingKind::Storage | BindingKind::StorageReadWrite)
    }

    /// The binding's type; a buffer `dynamic_offset` is bound at an offset given with each bind,
    /// a record table as `tables` says.
    fn ty(self, dynamic_offset: bool, tables: TableAccess) -> wgpu::BindingType {
        let buffer = |ty| wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: dynamic_offset,
            min_binding_size: None,
        };
        match self {
            BindingKind::Uniform => buffer(wgpu::BufferBindingType::Uniform),
            BindingKind::Storage => buffer(wgpu::BufferBindingType::Storage { read_only: true }),
            BindingKind::StorageReadWrite => {
                buffer(wgpu::BufferBindingType::Storage { read_only: false })
            }
            BindingKind::Texture2d => wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            BindingKind::Records => tables.binding_type(),
        }
    }
}

/// One buffer binding of the kernel: its group, number, WGSL name and kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    pub name: &'static str,
    pub kind: BindingKind,
    /// Bound at a dynamic offset (a slot of a larger buffer), given with each bind.
    pub dynamic_offset: bool,
}

const fn binding(group: u32, binding: u32, name: &'static str, kind: BindingKind) -> Binding {
    Binding {
        group,
        binding,
        name,
        kind,
        dynamic_offset: false,
    }
}

/// Group 0 (`shaders/bindings.wgsl`): header and camera, then the record tables in
/// `records::TABLE_NAMES` order, the environment texture and the image textures' atlas.
/// The pipeline's layout is made from this table, and `serve` describes it to the page, so both
/// follow the kernel alike.
pub const SCENE_BINDINGS: [Binding; 10] = [
    binding(0, 0, "header", BindingKind::Uniform),
    binding(0, 1, "camera", BindingKind::Uniform),
    binding(0, 2, "primitives", BindingKind::Records),
    binding(0, 3, "transforms", BindingKind::Records),
    binding(0, 4, "materials", BindingKind::Records),
    binding(0, 5, "lights", BindingKind::Records),
    binding(0, 6, "bvh_nodes", BindingKind::Records),
    binding(0, 7, "geometry", BindingKind::Records),
    binding(0, 8, "environment_map", BindingKind::Texture2d),
    binding(0, 9, "texels", BindingKind::Texture2d),
];

/// Group 1 (`shaders/render.wgsl`): the frame parameters (a slot per dispatch, bound by
/// dynamic offset, so that one submission holds several dispatches), the accumulation records
/// and the feature sums.
pub const FRAME_BINDINGS: [Binding; 3] = [
    Binding {
        dynamic_offset: true,
        ..binding(1, 0, "frame", BindingKind::Uniform)
    },
    binding(1, 1, "accumulation", BindingKind::StorageReadWrite),
    binding(1, 2, "feature_sums", BindingKind::StorageReadWrite),
];

fn entry(b: &Binding, tables: TableAccess) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding: b.binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: b.kind.ty(b.dynamic_offset, tables),
        count: None,
    }
}

/// Builds the pipeline of `variant`: the source with its stack size and the device's table
/// access, its flags set and the branches they close removed before the backend sees the
/// module (`specialise`). The backend's shader compilation happens here (0.2-0.5 s on
/// lavapipe with its shader cache warm).
pub async fn create(device: &wgpu::Device, variant: &Variant) -> Result<RenderPipeline, GpuError> {
    let tables = TableAccess::of(&device.limits());
    let source = shader::source(variant.stack, tables);
    let module = specialise::module(&source, shader::ENTRY_POINT, &variant.constants())
        .map_err(|report| GpuError::Validation(shader::rewrite_diagnostic(&report)))?;
    let created = scoped(device, || {
        let scene_entries: Vec<_> = SCENE_BINDINGS.iter().map(|b| entry(b, tables)).collect();
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &scene_entries,
        });
        let frame_entries: Vec<_> = FRAME_BINDINGS.iter().map(|b| entry(b, tables)).collect();
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &frame_entries,
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&scene_layout), Some(&frame_layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("render"),
            layout: Some(&layout),
            module: &module,
            entry_point: Some(shader::ENTRY_POINT),
            // The flags are set already (`specialise`): no constants are left to override.
            compilation_options: Default::default(),
            cache: None,
        });
        RenderPipeline {
            pipeline,
            scene_layout,
            frame_layout,
            variant: *variant,
            tables,
        }
    })
    .await;
    created.map_err(|err| match err {
        GpuError::Validation(message) => GpuError::Validation(shader::rewrite_diagnostic(&message)),
        other => other,
    })
}

fn buffer_entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

fn texture_entry(binding: u32, view: &wgpu::TextureView) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::TextureView(view),
    }
}

/// The group 0 bind group of an uploaded scene.
pub fn scene_bind_group(
    device: &wgpu::Device,
    pipeline: &RenderPipeline,
    scene: &SceneOnDevice,
) -> wgpu::BindGroup {
    let mut entries = vec![
        buffer_entry(0, &scene.header),
        buffer_entry(1, &scene.camera),
    ];
    entries.extend(
        (2..)
            .zip(&scene.tables)
            .map(|(binding, view)| texture_entry(binding, view)),
    );
    entries.push(texture_entry(8, &scene.environment));
    entries.push(texture_entry(9, &scene.texels));
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene"),
        layout: &pipeline.scene_layout,
        entries: &entries,
    })
}
