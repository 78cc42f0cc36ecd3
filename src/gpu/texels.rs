//! The image textures' atlas on the device (group 0, binding 9): a sampled `rgba32float`
//! texture of `layout::Texels`, checked against the adapter's limits, filled through a staging
//! buffer whose rows are padded to the copy alignment. A scene without images gets one zeroed
//! texel.

use super::GpuError;
use crate::layout::Texels;
use wgpu::util::DeviceExt;

/// The size of the texture atlas as uploaded, (width, rows): one zeroed texel when the scene
/// has no images.
pub fn texel_extent(texels: &Texels) -> (u32, u32) {
    if texels.layers == 0 {
        (1, 1)
    } else {
        (texels.width, texels.height * texels.layers)
    }
}

/// The bytes of the texture atlas as uploaded (rgba32float, row by row).
pub fn texel_bytes(texels: &Texels) -> Vec<u8> {
    if texels.layers == 0 {
        vec![0; 16]
    } else {
        bytemuck::cast_slice(&texels.data).to_vec()
    }
}

/// Checks the texture atlas against the adapter's limits.
pub fn check_texels(texels: &Texels, limits: &wgpu::Limits) -> Result<(), GpuError> {
    let (width, rows) = texel_extent(texels);
    let bytes = u64::from(width) * u64::from(rows) * 16;
    let bounds = [
        (
            "texels a row",
            u64::from(width),
            u64::from(limits.max_texture_dimension_2d),
            "max_texture_dimension_2d",
        ),
        (
            "rows of texels (every image's band together)",
            u64::from(rows),
            u64::from(limits.max_texture_dimension_2d),
            "max_texture_dimension_2d",
        ),
        ("bytes", bytes, limits.max_buffer_size, "max_buffer_size"),
    ];
    for (what, size, limit, limit_name) in bounds {
        if size > limit {
            return Err(GpuError::TextureTooLarge {
                what,
                size,
                limit,
                limit_name,
            });
        }
    }
    Ok(())
}

/// Creates and fills the texture atlas of `texels`, through a buffer whose rows are padded to
/// the copy alignment (256 bytes), copied at once.
pub fn upload_texels(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texels: &Texels,
) -> wgpu::TextureView {
    let (width, rows) = texel_extent(texels);
    let size = wgpu::Extent3d {
        width,
        height: rows,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("texels"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let row = width as usize * 16;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize;
    let padded_row = row.div_ceil(align) * align;
    let bytes = texel_bytes(texels);
    let mut staging = vec![0u8; padded_row * rows as usize];
    for (dst, src) in staging.chunks_mut(padded_row).zip(bytes.chunks(row)) {
        dst[..row].copy_from_slice(src);
    }
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("texels staging"),
        contents: &staging,
        usage: wgpu::BufferUsages::COPY_SRC,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("texels upload"),
    });
    encoder.copy_buffer_to_texture(
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row as u32),
                rows_per_image: Some(rows),
            },
        },
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        size,
    );
    queue.submit([encoder.finish()]);
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}
