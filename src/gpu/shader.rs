//! The megakernel's WGSL, as `build.rs` assembled and validated it from `shaders/*.wgsl`, and
//! the map from its lines back to those files, so that an error the device reports at run time
//! names the original file. It knows nothing of pipelines or devices.

use super::records::TableAccess;
pub use super::source_map::FileStart;

/// Every `shaders/*.wgsl`, sorted by name and concatenated.
pub const SOURCE: &str = include_str!(concat!(env!("OUT_DIR"), "/render.wgsl"));

/// Where each file starts in `SOURCE`, in assembly order.
pub const FILES: &[FileStart<'static>] = include!(concat!(env!("OUT_DIR"), "/shader_files.rs"));

/// The line of `shaders/bvh.wgsl` that sizes the traversal stack in `SOURCE` (the largest).
pub const STACK_LINE: &str = "const BVH_STACK_SIZE: u32 = 32u;";

/// `SOURCE` with a traversal stack of `stack` entries (`layout::bvh::stack_entries`), its
/// record tables read as `tables` says: the stack's length must be a constant in WGSL, not an
/// `override`, and a binding's type cannot be overridden at all. Line for line `SOURCE`, so
/// `locate` still holds.
pub fn source(stack: u32, tables: TableAccess) -> String {
    assert!(
        SOURCE.contains(STACK_LINE),
        "bvh.wgsl sizes its stack by {STACK_LINE:?}"
    );
    let mut source = SOURCE.replacen(STACK_LINE, &stack_line(stack), 1);
    if tables == TableAccess::Sampled {
        for (storage, sampled) in SAMPLED_TABLES {
            assert_eq!(
                source.matches(storage).count(),
                TableAccess::STORAGE_TEXTURES as usize,
                "bindings.wgsl holds {storage:?} once a table"
            );
            source = source.replace(storage, sampled);
        }
    }
    source
}

/// What `source` replaces in `SOURCE` (`shaders/bindings.wgsl`) to read the record tables as
/// sampled textures: each table's type, and its texel function's `textureLoad` (a sampled
/// texture's takes a mip level). Each occurs once a table.
pub const SAMPLED_TABLES: [(&str, &str); 2] = [
    (
        "texture_storage_2d_array<rgba32uint, read>;",
        "texture_2d_array<u32>;",
    ),
    (", c, l); }", ", c, l, 0u); }"),
];

/// The line of `source` that stands for `STACK_LINE`.
fn stack_line(stack: u32) -> String {
    format!("const BVH_STACK_SIZE: u32 = {stack}u;")
}

/// The name of the compute entry point in `shaders/render.wgsl`.
pub const ENTRY_POINT: &str = "render";

/// The file and file-local line of line `line` (1-based) of `SOURCE`.
pub fn locate(line: u32) -> Option<(&'static str, u32)> {
    super::source_map::locate(FILES, line)
}

/// A diagnostic rendered by naga inside wgpu (which names the source `wgsl`), rewritten to name
/// the original files and lines.
pub fn rewrite_diagnostic(rendered: &str) -> String {
    super::source_map::rewrite(FILES, "wgsl", rendered)
}
