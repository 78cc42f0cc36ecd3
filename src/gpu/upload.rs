//! The scene's `layout` buffers on the device: two uniforms (header, camera), the record
//! tables as textures (`gpu::records`, bindings 2 to 7), uploaded as their bytes through
//! `bytemuck`, and the environment texture (RGBA32F, binding 8). An empty table holds one
//! zeroed record (counts come from the header), a scene without an environment gets a 1 × 1
//! texture of zeros, and every table and texture is checked against the adapter's limits
//! first; the image textures' atlas (`texels`, binding 9) likewise. It knows nothing of what
//! the records mean.

use super::records::{check_tables, table, upload_table, TableAccess, TABLE_NAMES};
use super::texels::{check_texels, upload_texels};
pub use super::texels::{texel_bytes, texel_extent};
use super::GpuError;
use crate::layout::SceneBuffers;
use wgpu::util::DeviceExt;

/// The scene on the device, ready to bind as group 0.
#[derive(Debug)]
pub struct SceneOnDevice {
    pub header: wgpu::Buffer,
    pub camera: wgpu::Buffer,
    /// The record tables, in `records::TABLE_NAMES` order (bindings 2 to 7).
    pub tables: Vec<wgpu::TextureView>,
    /// The environment map and its tables (binding 8).
    pub environment: wgpu::TextureView,
    /// The image textures' atlas (binding 9).
    pub texels: wgpu::TextureView,
}

/// The environment texture as uploaded: its width, height and RGBA32F bytes, row by row; one
/// texel of zeros when the scene has none.
pub fn environment_bytes(scene: &SceneBuffers) -> (u32, u32, Vec<u8>) {
    let env = &scene.environment;
    if env.texels.is_empty() {
        return (1, 1, vec![0; 16]);
    }
    (
        env.width,
        env.height,
        bytemuck::cast_slice(&env.texels).to_vec(),
    )
}

/// Checks the environment texture's size against the device's limits.
fn check_environment(width: u32, height: u32, limits: &wgpu::Limits) -> Result<(), GpuError> {
    let limit = limits.max_texture_dimension_2d;
    let largest = width.max(height);
    if largest > limit {
        return Err(GpuError::EnvironmentTooLarge {
            side: u64::from(largest),
            limit: u64::from(limit),
        });
    }
    Ok(())
}

/// The environment texture on `device`, written through `queue`.
fn environment_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    (width, height, bytes): (u32, u32, Vec<u8>),
) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("environment"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(16 * width),
            rows_per_image: Some(height),
        },
        size,
    );
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}

/// Uploads `scene` to `device` (the texture through `queue`), its record tables for a kernel
/// that reads them as `access` says, after checking every buffer and the texture against the
/// device's limits.
pub fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scene: &SceneBuffers,
    access: TableAccess,
) -> Result<SceneOnDevice, GpuError> {
    let limits = device.limits();
    check_tables(scene, &limits)?;
    let env = environment_bytes(scene);
    check_environment(env.0, env.1, &limits)?;
    let environment = environment_texture(device, queue, env);
    check_texels(&scene.texels, &limits)?;
    let texels = upload_texels(device, queue, &scene.texels);
    let uniform = |label: &str, contents: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            // COPY_DST: a preview rewrites them when its camera moves (`write_view`).
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        })
    };
    let header = uniform("header", bytemuck::bytes_of(&scene.header));
    let camera = uniform("camera", bytemuck::bytes_of(&scene.camera));
    // One table's texels at a time: the host holds one regrouped copy at most.
    let tables = (0..TABLE_NAMES.len())
        .map(|i| upload_table(device, queue, &table(scene, i), access))
        .collect();
    Ok(SceneOnDevice {
        header,
        camera,
        tables,
        environment,
        texels,
    })
}

/// Rewrites the header and camera uniforms of an uploaded scene: a preview's new camera or
/// image size over the same scene (the header's counts must be those uploaded).
pub fn write_view(
    queue: &wgpu::Queue,
    scene: &SceneOnDevice,
    header: &crate::layout::SceneHeader,
    camera: &crate::layout::CameraRecord,
) {
    queue.write_buffer(&scene.header, 0, bytemuck::bytes_of(header));
    queue.write_buffer(&scene.camera, 0, bytemuck::bytes_of(camera));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_environment_over_the_adapter_s_texture_side_says_so_in_texels() {
        let limits = wgpu::Limits {
            max_texture_dimension_2d: 4096,
            ..wgpu::Limits::default()
        };
        // The map's rows and its tables' rows below them.
        let err = check_environment(1024, 4097, &limits).unwrap_err();
        assert_eq!(
            err.to_string(),
            "gpu: the environment map's texture (the map and its sampling tables) is 4097 \
             texels a side, over this adapter's max_texture_dimension_2d of 4096; use a \
             smaller map, or pass --backend cpu"
        );
        assert!(check_environment(4096, 4096, &limits).is_ok());
        assert!(check_environment(4097, 2, &limits).is_err());
    }
}
