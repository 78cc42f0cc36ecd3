//! The megakernel's WGSL, as `build.rs` assembled and validated it from `shaders/*.wgsl`, and
//! the map from its lines back to those files, so that an error the device reports at run time
//! names the original file. It knows nothing of pipelines or devices.

pub use super::source_map::FileStart;

/// Every `shaders/*.wgsl`, sorted by name and concatenated.
pub const SOURCE: &str = include_str!(concat!(env!("OUT_DIR"), "/render.wgsl"));

/// Where each file starts in `SOURCE`, in assembly order.
pub const FILES: &[FileStart<'static>] = include!(concat!(env!("OUT_DIR"), "/shader_files.rs"));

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
