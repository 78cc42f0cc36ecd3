//! Loading a scene: a libconfig document (parsed with bare words allowed) becomes a checked
//! `Scene`, or every error found, each with its file, line and column.
//!
//! The submodules read one part each: `camera`, `primitives` (with `material` and `transform`),
//! `lights`, over the value readers in `values`, `color` and `group`. The libconfig syntax
//! itself is the `config` stage's; nothing here renders or lays out buffers.

mod camera;
mod color;
mod diags;
mod environment;
mod group;
mod images;
mod lights;
mod material;
mod medium;
mod meshes;
mod motion;
mod path;
mod primitives;
mod suggest;
mod transform;
mod values;

pub use meshes::ModelFiles;

use super::{Lights, Material, Scene};
use crate::config::{self, Diagnostic, Document, FsResolver, ParseOptions, Resolver, Sources};
use diags::Diags;
use std::fmt;
use std::path::Path;

/// A scene that loaded, with the warnings found on the way and the sources that locate them.
pub struct LoadedScene {
    pub scene: Scene,
    pub warnings: Vec<Diagnostic>,
    pub sources: Sources,
}

impl LoadedScene {
    /// The warnings rendered with their locations and source lines, one after another (at
    /// most `config::MAX_SHOWN_DIAGNOSTICS`, then a line counting the rest).
    pub fn rendered_warnings(&self) -> String {
        self.sources.render_all(&self.warnings)
    }
}

/// A scene that did not load: every error found (at least one), then the warnings.
#[derive(thiserror::Error)]
pub struct SceneError {
    pub diagnostics: Vec<Diagnostic>,
    pub sources: Sources,
}

impl fmt::Display for SceneError {
    /// The diagnostics rendered (at most `config::MAX_SHOWN_DIAGNOSTICS`, then a line counting
    /// the rest).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.sources.render_all(&self.diagnostics))
    }
}

impl SceneError {
    /// The errors among the diagnostics.
    pub fn error_count(&self) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == config::Severity::Error)
            .count()
    }

    /// What `raytracer check` prints for the scene file `file` that did not load: every
    /// diagnostic, then the line `FILE: invalid scene (N errors)`.
    pub fn report(&self, file: &str) -> String {
        let errors = self.error_count();
        let plural = if errors == 1 { "" } else { "s" };
        format!("{self}{file}: invalid scene ({errors} error{plural})\n")
    }
}

impl fmt::Debug for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// The options scene files are parsed with: bare words allowed where strings are wanted, as
/// the format's own examples write `name = Lambertian;`.
pub const SCENE_PARSE: ParseOptions = ParseOptions { bare_words: true };

/// Parses and loads the scene file at `path`; `@include` and model paths resolve against the
/// directory of the file that names them.
pub fn load_file(path: &Path) -> Result<LoadedScene, SceneError> {
    load_file_reporting(path, &crate::scene::model::quiet)
}

/// `load_file`, telling `progress` how far the parse of each model file has got.
pub fn load_file_reporting(
    path: &Path,
    progress: crate::scene::model::ReadProgress,
) -> Result<LoadedScene, SceneError> {
    let files = ModelFiles {
        resolver: &FsResolver,
        progress,
    };
    match config::parse_file(path, SCENE_PARSE) {
        Ok(doc) => load_with(&doc, files),
        Err(err) => Err(SceneError {
            diagnostics: vec![err.diagnostic],
            sources: err.sources,
        }),
    }
}

/// Parses and loads scene text named `name`, resolving `@include` and model files through
/// `resolver`.
pub fn load_str(
    name: &str,
    text: &str,
    resolver: &dyn Resolver,
) -> Result<LoadedScene, SceneError> {
    let files = ModelFiles {
        resolver,
        progress: &crate::scene::model::quiet,
    };
    match config::parse(name, text, resolver, SCENE_PARSE) {
        Ok(doc) => load_with(&doc, files),
        Err(err) => Err(SceneError {
            diagnostics: vec![err.diagnostic],
            sources: err.sources,
        }),
    }
}

/// The sections of a scene file, for suggestions.
const SECTIONS: [&str; 3] = ["camera", "primitives", "lights"];

/// Loads a parsed document, reading model files from the filesystem.
pub fn load(doc: &Document) -> Result<LoadedScene, SceneError> {
    let files = ModelFiles {
        resolver: &FsResolver,
        progress: &crate::scene::model::quiet,
    };
    load_with(doc, files)
}

/// Loads a parsed document: `camera` (required), `primitives` and `lights` (optional); model
/// files are read as `files` says.
pub fn load_with(doc: &Document, files: ModelFiles) -> Result<LoadedScene, SceneError> {
    let mut d = Diags::new(&doc.sources);
    let mut camera = None;
    let mut camera_seen = false;
    let mut primitives = primitives::Primitives::default();
    let mut lights = Lights::default();
    for setting in doc.root() {
        match setting.name {
            "camera" => {
                camera_seen = true;
                camera = camera::camera(&setting.value, &mut d);
            }
            "primitives" => primitives = primitives::primitives(&setting.value, &mut d, files),
            "lights" => lights = lights::lights(&setting.value, &mut d, files),
            _ => group::unknown_key(&setting, "the scene", &SECTIONS, &mut d),
        }
    }
    if !camera_seen {
        let at = doc
            .root()
            .first()
            .map_or(config::Span { start: 0, end: 0 }, |s| s.name_span);
        d.push_error(
            Diagnostic::error(at, "the scene has no `camera` section".to_string())
                .with_label("expected `camera : { ... };` in this file".to_string())
                .with_note("`look_from`, `look_at` and `up` have no defaults".to_string()),
        );
    }
    let images = images::read_images(&mut d, files.resolver);
    // Diagnostics are found part by part; the reader wants them in file order.
    let position = |diagnostic: &Diagnostic| diagnostic.span.map_or(0, |s| s.start);
    d.errors.sort_by_key(position);
    let scene = camera.map(|camera| Scene {
        camera,
        objects: primitives.objects,
        materials: primitives.materials,
        lights,
        meshes: primitives.meshes,
        instances: primitives.instances,
        images,
    });
    match scene {
        Some(scene) if d.errors.is_empty() => {
            warn_if_dark(&scene, doc, &mut d);
            d.warnings.sort_by_key(position);
            Ok(LoadedScene {
                scene,
                warnings: d.warnings,
                sources: doc.sources.clone(),
            })
        }
        _ => {
            d.warnings.sort_by_key(position);
            let mut diagnostics = d.errors;
            diagnostics.append(&mut d.warnings);
            Err(SceneError {
                diagnostics,
                sources: doc.sources.clone(),
            })
        }
    }
}

/// Warns when nothing in the scene gives light, as its image can only be black.
fn warn_if_dark(scene: &Scene, doc: &Document, d: &mut Diags) {
    let emits = |m: &Material| matches!(m, Material::DiffuseLight { .. });
    let lit = scene.lights.ambient.max_element() > 0.0
        || scene.lights.environment.is_some()
        || scene.materials.iter().any(emits)
        || (scene.lights.diffuse > 0.0
            && (scene
                .lights
                .points
                .iter()
                .any(|p| p.intensity.max_element() > 0.0)
                || scene
                    .lights
                    .directionals
                    .iter()
                    .any(|l| l.irradiance.max_element() > 0.0)));
    if !lit {
        let at = doc
            .root()
            .iter()
            .find(|s| s.name == "lights")
            .or(doc.root().first())
            .map_or(config::Span { start: 0, end: 0 }, |s| s.name_span);
        d.warn(
            at,
            "nothing in the scene gives light: the image will be black",
            "no light",
            "give `ambient`, a light with an `intensity`, or a primitive with a diffuseLight material",
        );
    }
}
