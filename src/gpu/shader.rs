//! The megakernel's WGSL, as `build.rs` assembled and validated it from `shaders/*.wgsl`, and
//! the map from its lines back to those files, so that an error the device reports at run time
//! names the original file. It knows nothing of pipelines or devices.

pub use super::source_map::FileStart;

/// Every `shaders/*.wgsl`, sorted by name and concatenated.
pub const SOURCE: &str = include_str!(concat!(env!("OUT_DIR"), "/render.wgsl"));

/// Where each file starts in `SOURCE`, in assembly order.
pub const FILES: &[FileStart<'static>] = include!(concat!(env!("OUT_DIR"), "/shader_files.rs"));

/// The line of `shaders/bvh.wgsl` that sizes the traversal stack in `SOURCE` (the largest).
pub const STACK_LINE: &str = "const BVH_STACK_SIZE: u32 = 32u;";

/// `SOURCE` with a traversal stack of `stack` entries (`layout::bvh::stack_entries`): the
/// stack's length must be a constant in WGSL, not an `override`. Line for line `SOURCE`, so
/// `locate` still holds.
pub fn source(stack: u32) -> String {
    assert!(
        SOURCE.contains(STACK_LINE),
        "bvh.wgsl sizes its stack by {STACK_LINE:?}"
    );
    SOURCE.replacen(STACK_LINE, &stack_line(stack), 1)
}

/// The line of `source(stack)` that stands for `STACK_LINE`.
pub fn stack_line(stack: u32) -> String {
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
