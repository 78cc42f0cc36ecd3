//! Where `render` writes, decided and checked before any work: the default name, and the rule
//! that the image never replaces the scene file or any file the scene reads (`render scene.png`
//! with no `-o` would otherwise overwrite a scene file named `scene.png`). Writability itself
//! is the film's check (`film::output::check_output`).

use crate::config::Sources;
use std::path::{Path, PathBuf};

/// The scene file's name with `.png`, in the current directory.
pub fn default_output(scene: &Path) -> PathBuf {
    let stem = scene.file_stem().unwrap_or(scene.as_os_str());
    PathBuf::from(stem).with_extension("png")
}

/// Refuses an output that is one of the files the scene was read from (`sources`, the scene
/// file first, then every `@include`d file). Only an existing output can be one of them.
pub fn refuse_inputs(output: &Path, sources: &Sources) -> anyhow::Result<()> {
    let Ok(written) = std::fs::metadata(output) else {
        return Ok(());
    };
    for (index, name) in sources.file_names().enumerate() {
        let read = Path::new(name);
        let same =
            std::fs::metadata(read).is_ok_and(|meta| same_file(output, &written, read, &meta));
        if same {
            let what = if index == 0 {
                "it is the scene file".to_string()
            } else {
                format!("the scene reads it (@include of {name})")
            };
            anyhow::bail!(
                "cannot write {}: {what}; name another output with -o",
                output.display()
            );
        }
    }
    Ok(())
}

/// Whether two existing paths name one file: the same device and inode on Unix (hard links
/// included), the same canonical path elsewhere.
fn same_file(a: &Path, a_meta: &std::fs::Metadata, b: &Path, b_meta: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let _ = (a, b);
        a_meta.dev() == b_meta.dev() && a_meta.ino() == b_meta.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (a_meta, b_meta);
        matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_output_is_the_scene_stem_as_png_here() {
        assert_eq!(
            default_output(Path::new("scenes/cornell.cfg")),
            PathBuf::from("cornell.png")
        );
    }
}
