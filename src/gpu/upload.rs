//! The scene's `layout` buffers on the device: two uniforms (header, camera) and six read-only
//! storage buffers, uploaded as their bytes through `bytemuck`. An empty buffer is padded with one
//! zeroed record (WGSL arrays cannot be empty; counts come from the header), and every buffer is
//! checked against the adapter's limits first; and the image textures' atlas, a sampled
//! `rgba32float` texture. It knows nothing of what the records mean.

use super::GpuError;
use crate::layout::{SceneBuffers, Texels};
use bytemuck::Pod;
use wgpu::util::DeviceExt;

/// The storage buffers of group 0, in binding order (bindings 2 to 7).
pub const STORAGE_NAMES: [&str; 6] = [
    "primitives",
    "transforms",
    "materials",
    "lights",
    "bvh_nodes",
    "geometry",
];

/// The scene on the device, ready to bind as group 0.
#[derive(Debug)]
pub struct SceneOnDevice {
    pub header: wgpu::Buffer,
    pub camera: wgpu::Buffer,
    /// In `STORAGE_NAMES` order.
    pub storage: Vec<wgpu::Buffer>,
    /// The image textures' atlas (binding 9), and its view.
    pub texels: wgpu::Texture,
    pub texels_view: wgpu::TextureView,
}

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
fn upload_texels(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texels: &Texels,
) -> (wgpu::Texture, wgpu::TextureView) {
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
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    (texture, view)
}

/// The bytes of `records`, or one zeroed record's bytes when there are none.
fn padded<T: Pod>(records: &[T]) -> Vec<u8> {
    if records.is_empty() {
        vec![0; std::mem::size_of::<T>()]
    } else {
        bytemuck::cast_slice(records).to_vec()
    }
}

/// The bytes of every storage buffer, in `STORAGE_NAMES` order, padded.
pub fn storage_bytes(scene: &SceneBuffers) -> [Vec<u8>; 6] {
    [
        padded(&scene.primitives),
        padded(&scene.transforms),
        padded(&scene.materials),
        padded(&scene.lights),
        padded(&scene.bvh_nodes),
        padded(&scene.geometry),
    ]
}

/// The largest storage buffer of the scene, by name and padded size in bytes.
pub fn largest_storage(scene: &SceneBuffers) -> (&'static str, u64) {
    let sizes = [
        padded_size(&scene.primitives),
        padded_size(&scene.transforms),
        padded_size(&scene.materials),
        padded_size(&scene.lights),
        padded_size(&scene.bvh_nodes),
        padded_size(&scene.geometry),
    ];
    let (index, size) = sizes
        .into_iter()
        .enumerate()
        .max_by_key(|&(_, size)| size)
        .expect("there are six storage buffers");
    (STORAGE_NAMES[index], size)
}

fn padded_size<T>(records: &[T]) -> u64 {
    (records.len().max(1) * std::mem::size_of::<T>()) as u64
}

/// Checks that a storage buffer of `size` bytes fits the limits, naming it in the error.
pub fn check_storage(
    buffer: &'static str,
    size: u64,
    limits: &wgpu::Limits,
) -> Result<(), GpuError> {
    let bounds = [
        (
            limits.max_storage_buffer_binding_size,
            "max_storage_buffer_binding_size",
        ),
        (limits.max_buffer_size, "max_buffer_size"),
    ];
    for (limit, limit_name) in bounds {
        if size > limit {
            return Err(GpuError::TooLarge {
                buffer,
                size,
                limit,
                limit_name,
            });
        }
    }
    Ok(())
}

/// Uploads `scene` to `device`, after checking every buffer and the texture atlas against the
/// device's limits.
pub fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scene: &SceneBuffers,
) -> Result<SceneOnDevice, GpuError> {
    let limits = device.limits();
    let bytes = storage_bytes(scene);
    for (name, data) in STORAGE_NAMES.iter().zip(&bytes) {
        check_storage(name, data.len() as u64, &limits)?;
    }
    check_texels(&scene.texels, &limits)?;
    let (texels, texels_view) = upload_texels(device, queue, &scene.texels);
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
    let storage = STORAGE_NAMES
        .iter()
        .zip(&bytes)
        .map(|(name, contents)| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(name),
                contents,
                usage: wgpu::BufferUsages::STORAGE,
            })
        })
        .collect();
    Ok(SceneOnDevice {
        header,
        camera,
        storage,
        texels,
        texels_view,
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
