//! The scene's record tables on the device (group 0, bindings 2 to 7: primitives, transforms,
//! materials, lights, BVH nodes, geometry) as `rgba32uint` array textures read with
//! `textureLoad` (`shaders/records.wgsl`), not storage buffers: software adapters load a storage
//! buffer lane by lane, a texel for all lanes at once (BENCHMARKS.md, "Record tables as
//! textures"). They are bound as read-only storage textures where the device binds six of
//! them a stage, and as sampled textures elsewhere (`TableAccess`; BENCHMARKS.md, "Record
//! tables as storage textures").
//!
//! A table of records of L × 16 bytes is cut into pages of `RECORDS_PER_PAGE` records, each
//! page L layers of the texture: record i is texel (i % 4096, (i / 4096) % 256) of layers
//! (i / 2^20) × L + k, k = 0..L holding its k-th 16 bytes. A table within one page has just the
//! rows it needs. The bytes are the `layout` records', regrouped; the CPU renderer reads the
//! same records.

use super::GpuError;
use crate::layout::SceneBuffers;
use bytemuck::Pod;

/// log2 of the records in one row of a page: `RECORD_ROW_BITS` in `shaders/records.wgsl`.
pub const RECORD_ROW_BITS: u32 = 12;

/// log2 of the records in one page: `RECORD_PAGE_BITS` in `shaders/records.wgsl`.
pub const RECORD_PAGE_BITS: u32 = 20;

/// Records in one row of a page.
pub const RECORDS_PER_ROW: u32 = 1 << RECORD_ROW_BITS;

/// Records in one page (4096 × 256).
pub const RECORDS_PER_PAGE: u32 = 1 << RECORD_PAGE_BITS;

/// The tables in binding order (bindings 2 to 7), as `shaders/bindings.wgsl` names them.
pub const TABLE_NAMES: [&str; 6] = [
    "primitives",
    "transforms",
    "materials",
    "lights",
    "bvh_nodes",
    "geometry",
];

/// How the kernel binds and reads the record tables: the same texels either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TableAccess {
    /// `texture_storage_2d_array<rgba32uint, read>`: no mip level to look up; lavapipe renders
    /// 1.3-1.45× as fast with it. Needs six storage textures a stage, above WebGPU's default
    /// of four.
    Storage,
    /// `texture_2d_array<u32>` read at level 0: within every adapter's limits.
    Sampled,
}

impl TableAccess {
    /// Storage textures the kernel binds when the tables are storage textures.
    pub const STORAGE_TEXTURES: u32 = TABLE_NAMES.len() as u32;

    /// The access of a device with `limits` (`wgpu::Device::limits`, which `gpu::device`
    /// raises to `STORAGE_TEXTURES` where the adapter allows).
    pub fn of(limits: &wgpu::Limits) -> TableAccess {
        if limits.max_storage_textures_per_shader_stage >= Self::STORAGE_TEXTURES {
            TableAccess::Storage
        } else {
            TableAccess::Sampled
        }
    }

    /// The bind group layout entry's type of a table.
    pub fn binding_type(self) -> wgpu::BindingType {
        let view_dimension = wgpu::TextureViewDimension::D2Array;
        match self {
            TableAccess::Storage => wgpu::BindingType::StorageTexture {
                access: wgpu::StorageTextureAccess::ReadOnly,
                format: wgpu::TextureFormat::Rgba32Uint,
                view_dimension,
            },
            TableAccess::Sampled => wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Uint,
                view_dimension,
                multisampled: false,
            },
        }
    }

    /// The usage a table's texture needs.
    pub fn usage(self) -> wgpu::TextureUsages {
        let bound = match self {
            TableAccess::Storage => wgpu::TextureUsages::STORAGE_BINDING,
            TableAccess::Sampled => wgpu::TextureUsages::TEXTURE_BINDING,
        };
        bound | wgpu::TextureUsages::COPY_DST
    }
}

/// One record table as its texture holds it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordTable {
    pub name: &'static str,
    /// Texels a row, rows, layers.
    pub width: u32,
    pub rows: u32,
    pub layers: u32,
    /// The texels layer by layer, row by row (zeros past the last record).
    pub texels: Vec<[u32; 4]>,
}

impl RecordTable {
    /// The table of `records`, named `name`.
    pub fn of<T: Pod>(name: &'static str, records: &[T]) -> RecordTable {
        let words = std::mem::size_of::<T>() / 16;
        assert_eq!(
            words * 16,
            std::mem::size_of::<T>(),
            "{name}: records of whole texels"
        );
        let (width, rows, pages) = extent(records.len() as u64);
        let layer = width as usize * rows as usize;
        let page = RECORDS_PER_PAGE as usize;
        let source: &[[u32; 4]] = bytemuck::cast_slice(records);
        let mut data = vec![[0u32; 4]; words * layer * pages as usize];
        for (i, record) in source.chunks(words).enumerate() {
            let first_layer = i / page * words;
            for (k, texel) in record.iter().enumerate() {
                data[(first_layer + k) * layer + i % page] = *texel;
            }
        }
        RecordTable {
            name,
            width,
            rows,
            layers: pages * words as u32,
            texels: data,
        }
    }

    /// The texels' bytes, as the texture holds them.
    pub fn bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.texels)
    }
}

/// Texels a row, rows and pages of a table of `records` (one record when there are none).
pub fn extent(records: u64) -> (u32, u32, u32) {
    let records = records.max(1);
    let width = records.min(u64::from(RECORDS_PER_ROW)) as u32;
    let pages = records.div_ceil(u64::from(RECORDS_PER_PAGE));
    let rows = records
        .div_ceil(u64::from(RECORDS_PER_ROW))
        .min(u64::from(RECORDS_PER_PAGE / RECORDS_PER_ROW)) as u32;
    (width, rows, u32::try_from(pages).unwrap_or(u32::MAX))
}

/// Checks a table of `records` of `words` texels each, named `name`, against the adapter's
/// limits: its texture's layers.
pub fn check_table(
    name: &'static str,
    records: u64,
    words: u32,
    limits: &wgpu::Limits,
) -> Result<(), GpuError> {
    let (_, _, pages) = extent(records);
    let layers = u64::from(pages) * u64::from(words);
    let limit = limits.max_texture_array_layers;
    if layers > u64::from(limit) {
        return Err(GpuError::TableTooLarge {
            table: name,
            records,
            most: u64::from(limit) / u64::from(words) * u64::from(RECORDS_PER_PAGE),
            limit: u64::from(limit),
            limit_name: "max_texture_array_layers",
        });
    }
    Ok(())
}

/// Checks every table of `scene` (before any is built): see `check_table`.
pub fn check_tables(scene: &SceneBuffers, limits: &wgpu::Limits) -> Result<(), GpuError> {
    fn words<T>(_: &[T]) -> u32 {
        (std::mem::size_of::<T>() / 16) as u32
    }
    let tables = [
        (scene.primitives.len(), words(&scene.primitives)),
        (scene.transforms.len(), words(&scene.transforms)),
        (scene.materials.len(), words(&scene.materials)),
        (scene.lights.len(), words(&scene.lights)),
        (scene.bvh_nodes.len(), words(&scene.bvh_nodes)),
        (scene.geometry.len(), words(&scene.geometry)),
    ];
    for (name, (count, words)) in TABLE_NAMES.into_iter().zip(tables) {
        check_table(name, count as u64, words, limits)?;
    }
    Ok(())
}

/// Table `index` of `scene` (in `TABLE_NAMES` order).
pub fn table(scene: &SceneBuffers, index: usize) -> RecordTable {
    let name = TABLE_NAMES[index];
    match index {
        0 => RecordTable::of(name, &scene.primitives),
        1 => RecordTable::of(name, &scene.transforms),
        2 => RecordTable::of(name, &scene.materials),
        3 => RecordTable::of(name, &scene.lights),
        4 => RecordTable::of(name, &scene.bvh_nodes),
        _ => RecordTable::of(name, &scene.geometry),
    }
}

/// The scene's tables in binding order.
pub fn tables(scene: &SceneBuffers) -> Vec<RecordTable> {
    (0..TABLE_NAMES.len()).map(|i| table(scene, i)).collect()
}

/// Creates and fills the texture of `table` (checked first with `check_table`), for a kernel
/// that reads it as `access` says.
pub fn upload_table(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    table: &RecordTable,
    access: TableAccess,
) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: table.width,
        height: table.rows,
        depth_or_array_layers: table.layers,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(table.name),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Uint,
        usage: access.usage(),
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        table.bytes(),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(16 * table.width),
            rows_per_image: Some(table.rows),
        },
        size,
    );
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy, bytemuck::Zeroable, bytemuck::Pod)]
    #[repr(C)]
    struct Two([u32; 8]);

    fn two(count: u32) -> Vec<Two> {
        (0..count)
            .map(|i| Two(std::array::from_fn(|w| i * 8 + w as u32)))
            .collect()
    }

    /// The four words of texel (x, y) of `layer` of `table`.
    fn texel(table: &RecordTable, layer: u32, x: u32, y: u32) -> &[u32] {
        let words: &[u32] = bytemuck::cast_slice(table.bytes());
        let at = 4 * (((layer * table.rows + y) * table.width + x) as usize);
        &words[at..at + 4]
    }

    #[test]
    fn a_record_s_texels_lie_in_its_page_s_layers_at_its_column_and_row() {
        let records = two(RECORDS_PER_PAGE + RECORDS_PER_ROW + 3);
        let table = RecordTable::of("two", &records);
        assert_eq!(
            (table.width, table.rows, table.layers),
            (RECORDS_PER_ROW, 256, 4)
        );
        assert_eq!(table.bytes().len(), 4 * 4096 * 256 * 16);
        for i in [
            0,
            1,
            RECORDS_PER_ROW - 1,
            RECORDS_PER_ROW,
            RECORDS_PER_PAGE - 1,
            RECORDS_PER_PAGE,
            RECORDS_PER_PAGE + RECORDS_PER_ROW + 2,
        ] {
            let (x, y) = (i % RECORDS_PER_ROW, i / RECORDS_PER_ROW % 256);
            let page = i / RECORDS_PER_PAGE;
            assert_eq!(texel(&table, 2 * page, x, y), &records[i as usize].0[..4]);
            assert_eq!(
                texel(&table, 2 * page + 1, x, y),
                &records[i as usize].0[4..]
            );
        }
        // Past the last record: zeros.
        assert_eq!(texel(&table, 3, 3, 1), &[0; 4]);
    }

    #[test]
    fn a_table_within_a_page_has_the_rows_it_needs() {
        let records = two(RECORDS_PER_ROW + 1);
        let table = RecordTable::of("two", &records);
        assert_eq!(
            (table.width, table.rows, table.layers),
            (RECORDS_PER_ROW, 2, 2)
        );
        assert_eq!(
            texel(&table, 1, 0, 1),
            &records[RECORDS_PER_ROW as usize].0[4..]
        );
        assert_eq!(extent(0), (1, 1, 1));
        assert_eq!(extent(5), (5, 1, 1));
        assert_eq!(extent(u64::from(RECORDS_PER_PAGE)), (4096, 256, 1));
        assert_eq!(extent(u64::from(RECORDS_PER_PAGE) * 3 + 1), (4096, 256, 4));
    }

    #[test]
    fn a_table_over_the_adapter_s_layers_names_itself_and_its_records() {
        let limits = wgpu::Limits {
            max_texture_array_layers: 11,
            ..wgpu::Limits::default()
        };
        // Two pages of five-texel nodes are 10 layers; a third page would be 15.
        let most = 2 * u64::from(RECORDS_PER_PAGE);
        let err = check_table("bvh_nodes", most + 1, 5, &limits).unwrap_err();
        assert_eq!(
            err.to_string(),
            "gpu: the bvh_nodes table holds 2097153 records, over the 2097152 that this \
             adapter's max_texture_array_layers of 11 allows; simplify the scene, or pass \
             --backend cpu"
        );
        assert!(check_table("bvh_nodes", most, 5, &limits).is_ok());
    }
}
