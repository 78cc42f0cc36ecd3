//! Where `render` writes, decided and checked before any work: the default name, and the rule
//! that the image never replaces the scene file or any file the scene reads (`render scene.png`
//! with no `-o` would otherwise overwrite a scene file named `scene.png`). Writability itself
//! is the film's check (`film::output::check_output`).

use crate::config::Sources;
use crate::film::output::same_file;
use std::path::{Path, PathBuf};

/// The scene file's name with `.png`, in the current directory.
pub fn default_output(scene: &Path) -> PathBuf {
    let stem = scene.file_stem().unwrap_or(scene.as_os_str());
    PathBuf::from(stem).with_extension("png")
}

/// Refuses an output that is one of the files the scene was read from (`sources`, the scene
/// file first, then every `@include`d file). Only an existing output can be one of them.
pub fn refuse_inputs(output: &Path, sources: &Sources) -> anyhow::Result<()> {
    for (index, name) in sources.file_names().enumerate() {
        if same_file(output, Path::new(name)) {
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
