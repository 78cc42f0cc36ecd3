//! One load of a live scene: parse, check and flatten, as `render` does, keeping what the front
//! ends need either way: the buffers and the typed scene (its camera to move), or the report
//! `raytracer check` prints; and every file read, to watch.

use crate::layout::{self, SceneBuffers};
use crate::scene::{self, Camera, Scene, MAX_RESOLUTION};
use std::path::{Path, PathBuf};

/// The command line's changes to the file's camera, as `render` applies them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Overrides {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub spp: Option<u32>,
    pub seed: Option<u32>,
}

impl Overrides {
    /// Applies the overrides to `camera` (a size keeps the file's pixel shape).
    pub fn apply(&self, camera: &mut Camera) {
        if let Some(spp) = self.spp {
            camera.samples = spp;
        }
        if let Some(seed) = self.seed {
            camera.seed = seed;
        }
        camera.resize(self.width, self.height, MAX_RESOLUTION);
    }
}

/// A scene that loaded and laid out.
#[derive(Debug, Clone)]
pub struct Ready {
    /// The scene as loaded, the overrides applied.
    pub scene: Scene,
    pub buffers: SceneBuffers,
    /// The warnings, rendered as `check` prints them (empty when none).
    pub warnings: String,
}

/// A scene that did not load or lay out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Broken {
    /// What `raytracer check` prints on stderr for the file.
    pub report: String,
}

/// The result of one load, and the files it read (the scene file first).
#[derive(Debug, Clone)]
pub struct Loaded {
    pub outcome: Result<Ready, Broken>,
    pub files: Vec<PathBuf>,
}

/// Loads, checks and flattens the scene file `path` with `overrides`.
pub fn load(path: &Path, overrides: &Overrides) -> Loaded {
    let name = path.display().to_string();
    let (outcome, sources) = match scene::load_file(path) {
        Ok(loaded) => {
            let warnings = loaded.rendered_warnings();
            let mut scene = loaded.scene;
            overrides.apply(&mut scene.camera);
            let outcome = match layout::flatten(&scene) {
                Ok(buffers) => Ok(Ready {
                    scene,
                    buffers,
                    warnings,
                }),
                Err(err) => Err(Broken {
                    report: format!("{warnings}{}", err.report(&name)),
                }),
            };
            (outcome, loaded.sources)
        }
        Err(err) => {
            let report = err.report(&name);
            (Err(Broken { report }), err.sources)
        }
    };
    let mut files = vec![path.to_path_buf()];
    for file in sources.file_names().map(PathBuf::from) {
        if !files.contains(&file) {
            files.push(file);
        }
    }
    Loaded { outcome, files }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_and_its_includes_are_the_files_read_and_a_broken_one_reports_as_check() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("s.cfg");
        let include = dir.path().join("camera.cfg");
        std::fs::write(
            &include,
            "camera = { resolution = { width = 8; height = 4; }; look_from = { x = 0.0; \
             y = 0.0; z = 1.0; }; look_at = { x = 0.0; y = 0.0; z = 0.0; }; up = { x = 0.0; \
             y = 1.0; z = 0.0; }; };\n",
        )
        .unwrap();
        std::fs::write(
            &scene,
            "@include \"camera.cfg\"\nlights = { ambient = 0.5; };\n",
        )
        .unwrap();
        let overrides = Overrides {
            width: Some(16),
            ..Default::default()
        };
        let loaded = load(&scene, &overrides);
        assert_eq!(loaded.files.len(), 2, "{:?}", loaded.files);
        assert_eq!(loaded.files[0], scene);
        assert!(loaded.files[1].ends_with("camera.cfg"));
        let ready = loaded.outcome.expect("loads");
        assert_eq!(
            (ready.buffers.header.width, ready.buffers.header.height),
            (16, 8)
        );

        std::fs::write(
            &scene,
            "@include \"camera.cfg\"\nlights = { ambient = ; };\n",
        )
        .unwrap();
        let loaded = load(&scene, &overrides);
        let name = scene.display().to_string();
        let report = loaded.outcome.expect_err("broken").report;
        assert!(report.contains(&format!("{name}:2:")), "{report}");
        assert!(
            report.ends_with(&format!("{name}: invalid scene (1 error)\n")),
            "{report}"
        );
        assert_eq!(loaded.files.len(), 2);
    }
}
