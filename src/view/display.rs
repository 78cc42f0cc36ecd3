//! The window's surface on the renderer's own device: the image (8-bit sRGB RGBA, as the PNG
//! writer makes it) uploaded to a texture and drawn pixel for pixel by a full-window triangle
//! onto a surface of a plain (not sRGB) format, so that the bytes shown are the bytes saved.
//! With `capture`, each presented frame can be read back (the tests compare it with the CPU).

use crate::gpu::Gpu;

const BLIT: &str = r#"
@group(0) @binding(0) var image: texture_2d<f32>;
@vertex fn vertex(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fragment(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(image));
    let at = min(vec2<i32>(p.xy), size - vec2<i32>(1, 1));
    return textureLoad(image, at, 0);
}
"#;

/// The surface, its configuration, the image texture and the blit.
pub struct Display {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    pipeline: wgpu::RenderPipeline,
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
    /// Whether the surface's format stores blue first.
    bgra: bool,
}

/// A presented frame read back: RGB, row-major from the top-left.
pub struct Captured {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Display {
    /// The display of an image of `width × height` on `surface`; with `capture`, the surface
    /// must allow reading its frames back.
    pub fn new(
        gpu: &Gpu,
        adapter: &wgpu::Adapter,
        surface: wgpu::Surface<'static>,
        (width, height): (u32, u32),
        capture: bool,
    ) -> Result<Display, String> {
        let caps = surface.get_capabilities(adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
                )
            })
            .ok_or_else(|| {
                format!(
                    "the surface offers no 8-bit plain format: {:?}",
                    caps.formats
                )
            })?;
        let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        if capture {
            if !caps.usages.contains(wgpu::TextureUsages::COPY_SRC) {
                return Err("the surface's frames cannot be read back (no COPY_SRC)".into());
            }
            usage |= wgpu::TextureUsages::COPY_SRC;
        }
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width,
            height,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let pipeline = blit_pipeline(&gpu.device, format);
        let (texture, group) = image_texture(&gpu.device, &pipeline, width, height);
        Ok(Display {
            surface,
            config,
            pipeline,
            texture,
            group,
            bgra: format == wgpu::TextureFormat::Bgra8Unorm,
        })
    }

    /// Follows a new window and image size.
    pub fn resize(&mut self, gpu: &Gpu, width: u32, height: u32) {
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&gpu.device, &self.config);
        (self.texture, self.group) = image_texture(&gpu.device, &self.pipeline, width, height);
    }

    /// Shows `rgba` (the image's size); with `capture`, returns the frame as presented.
    pub fn show(
        &mut self,
        gpu: &Gpu,
        rgba: &[u8],
        capture: bool,
    ) -> Result<Option<Captured>, String> {
        let (width, height) = (self.config.width, self.config.height);
        gpu.queue.write_texture(
            self.texture.as_image_copy(),
            rgba,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * width),
                rows_per_image: Some(height),
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            other => {
                // Lost or outdated (a resize on the way): configure again and skip the frame.
                self.surface.configure(&gpu.device, &self.config);
                return Err(format!("no frame to draw: {other:?}"));
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("blit"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.group, &[]);
            pass.draw(0..3, 0..1);
        }
        let readback = capture.then(|| copy_out(gpu, &mut encoder, &frame.texture));
        gpu.queue.submit([encoder.finish()]);
        let captured = match readback {
            Some((buffer, row_bytes)) => Some(self.read(gpu, &buffer, row_bytes)?),
            None => None,
        };
        gpu.queue.present(frame);
        Ok(captured)
    }

    /// The RGB pixels of a frame copied into `buffer` (rows of `row_bytes`).
    fn read(&self, gpu: &Gpu, buffer: &wgpu::Buffer, row_bytes: u32) -> Result<Captured, String> {
        let (width, height) = (self.config.width, self.config.height);
        let slice = buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        crate::gpu::device::wait(&gpu.device).map_err(|err| err.to_string())?;
        let view = slice.get_mapped_range().map_err(|err| err.to_string())?;
        let mut rgb = Vec::with_capacity((3 * width * height) as usize);
        for row in view.chunks(row_bytes as usize).take(height as usize) {
            for p in row[..(4 * width) as usize].chunks(4) {
                if self.bgra {
                    rgb.extend_from_slice(&[p[2], p[1], p[0]]);
                } else {
                    rgb.extend_from_slice(&p[..3]);
                }
            }
        }
        Ok(Captured { width, height, rgb })
    }
}

/// Copies `texture` into a new mappable buffer; the buffer and its row pitch.
fn copy_out(
    gpu: &Gpu,
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
) -> (wgpu::Buffer, u32) {
    let size = texture.size();
    let row_bytes = (4 * size.width).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("frame readback"),
        size: u64::from(row_bytes) * u64::from(size.height),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row_bytes),
                rows_per_image: Some(size.height),
            },
        },
        size,
    );
    (buffer, row_bytes)
}

fn blit_pipeline(device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("blit"),
        source: wgpu::ShaderSource::Wgsl(BLIT.into()),
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("blit"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vertex"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fragment"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}

fn image_texture(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    width: u32,
    height: u32,
) -> (wgpu::Texture, wgpu::BindGroup) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("image"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("image"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&view),
        }],
    });
    (texture, group)
}
