//! The compute pipeline of the megakernel: the bind group layouts of `shaders/bindings.wgsl`
//! (group 0, the scene) and `shaders/render.wgsl` (group 1, the frame), the shader module and the
//! pipeline, created inside error scopes so a shader the device rejects is a `GpuError` that
//! names the original file. It knows nothing of the scene's contents.

use super::{device::scoped, shader, upload::SceneOnDevice, GpuError};

/// The pipeline and the layouts its bind groups are made against. Cloning shares them.
#[derive(Debug, Clone)]
pub struct RenderPipeline {
    pub pipeline: wgpu::ComputePipeline,
    pub scene_layout: wgpu::BindGroupLayout,
    pub frame_layout: wgpu::BindGroupLayout,
}

fn entry(binding: u32, ty: wgpu::BufferBindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// Builds the pipeline; the backend's shader compilation happens here (seconds on lavapipe).
pub async fn create(device: &wgpu::Device) -> Result<RenderPipeline, GpuError> {
    let created = scoped(device, || {
        let uniform = wgpu::BufferBindingType::Uniform;
        let read = wgpu::BufferBindingType::Storage { read_only: true };
        let read_write = wgpu::BufferBindingType::Storage { read_only: false };
        // Group 0 follows shaders/bindings.wgsl: header, camera, then the six storage buffers.
        let scene_entries: Vec<_> = [uniform, uniform]
            .into_iter()
            .chain([read; 6])
            .enumerate()
            .map(|(binding, ty)| entry(binding as u32, ty))
            .collect();
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &scene_entries,
        });
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                entry(0, uniform),
                entry(1, read_write),
                entry(2, read_write),
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&scene_layout), Some(&frame_layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shader::SOURCE.into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("render"),
            layout: Some(&layout),
            module: &module,
            entry_point: Some(shader::ENTRY_POINT),
            compilation_options: Default::default(),
            cache: None,
        });
        RenderPipeline {
            pipeline,
            scene_layout,
            frame_layout,
        }
    })
    .await;
    created.map_err(|err| match err {
        GpuError::Validation(message) => GpuError::Validation(shader::rewrite_diagnostic(&message)),
        other => other,
    })
}

/// The group 0 bind group of an uploaded scene.
pub fn scene_bind_group(
    device: &wgpu::Device,
    pipeline: &RenderPipeline,
    scene: &SceneOnDevice,
) -> wgpu::BindGroup {
    let entries: Vec<_> = [&scene.header, &scene.camera]
        .into_iter()
        .chain(&scene.storage)
        .enumerate()
        .map(|(binding, buffer)| wgpu::BindGroupEntry {
            binding: binding as u32,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene"),
        layout: &pipeline.scene_layout,
        entries: &entries,
    })
}
