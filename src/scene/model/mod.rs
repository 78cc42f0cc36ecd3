//! Model files: Wavefront OBJ with its MTL materials (through `tobj`) and glTF 2.0 (`.gltf` with
//! its buffers, `.glb`, through `gltf`) read into meshes, their placements and their materials,
//! mapped onto this renderer's materials by the rules of `mtl` and `gltf_material`.
//!
//! A model knows nothing of scene files: it is given its bytes and a way to read the files it
//! names (an MTL library, glTF buffers), and returns a `Model` or a `ModelError` that names the
//! model file (and its line, where the format has lines). The scene loader places the model and
//! turns errors and notes into diagnostics at the scene line that names the file.

mod base64;
mod clean;
mod gltf;
mod gltf_material;
mod mtl;
mod obj;
mod obj_scan;
mod texture;

use super::{Material, Mesh};
use glam::Affine3A;

pub use clean::is_degenerate;

/// The most bytes a model file (or one of its buffers) may hold.
pub const MAX_MODEL_BYTES: usize = 1 << 31;

/// Reads a file that a model names, relative to the model file: its display name and bytes.
pub type ReadFile<'a> = &'a dyn Fn(&str) -> Result<(String, Vec<u8>), String>;

/// Told how far the reading of a model file has got: the file's name, the bytes read and its
/// size, now and then while a large file is parsed (a user must see a long load move).
pub type ReadProgress<'a> = &'a dyn Fn(&str, u64, u64);

/// A `ReadProgress` that tells no one.
pub fn quiet(_: &str, _: u64, _: u64) {}

/// A model file's contents.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Model {
    /// The meshes, each stored once; a mesh's `material` indexes `materials`.
    pub meshes: Vec<Mesh>,
    /// Where the file places its meshes: (index into `meshes`, transform within the file). An
    /// OBJ places each mesh once, untransformed; a glTF file once per node that uses it.
    pub placements: Vec<(usize, Affine3A)>,
    /// The file's materials, already mapped; an image texture's `ImageId` indexes `images`.
    pub materials: Vec<Material>,
    /// The base-colour images the materials use, decoded.
    pub images: Vec<crate::scene::Image>,
    /// Things about the geometry worth a warning that do not stop the load (a primitive that
    /// draws lines), each a sentence.
    pub notes: Vec<String>,
    /// The same about the materials (an image texture not rendered, a material name no
    /// library defines): worth a warning only where the file's materials are used.
    pub material_notes: Vec<String>,
    /// Why the file's materials could not be read (an OBJ's MTL library missing or broken):
    /// an error only where they are used, not under a `material` of the scene's own.
    pub material_error: Option<ModelError>,
    /// Triangles of the file, before the degenerate ones were left out.
    pub triangles: u64,
    /// Triangles left out because they have no area.
    pub degenerate: u64,
}

/// Why a model file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The file, or a file it names, could not be read; the message names it.
    #[error("{0}")]
    Read(String),
    /// The file's name ends in neither `.obj`, `.gltf` nor `.glb`.
    #[error("`{file}` is not a model file this renderer reads: its name must end in .obj, .gltf or .glb")]
    UnknownFormat { file: String },
    /// The file breaks its format's rules.
    #[error("{}: {message}", place(file, *line))]
    Malformed {
        file: String,
        /// The 1-based line, for the text formats when known.
        line: Option<u32>,
        message: String,
    },
    /// A triangle refers to a vertex the file does not have.
    #[error("{}: {message}", place(file, *line))]
    BadIndex {
        file: String,
        line: Option<u32>,
        message: String,
    },
    /// A vertex position, normal or texture coordinate is NaN or infinite.
    #[error("{}: {within}{what} {index} is not finite: {value}", place(file, *line))]
    NotFinite {
        file: String,
        line: Option<u32>,
        /// The part of the file, for formats with parts ("mesh 0 primitive 1: "), or empty.
        within: String,
        /// "vertex", "normal", "texture coordinate".
        what: &'static str,
        /// Its 0-based index in the file (or the accessor).
        index: usize,
        value: String,
    },
    /// The file uses a feature this renderer does not read.
    #[error("`{file}`: {message}")]
    Unsupported { file: String, message: String },
    /// The file holds no triangle with area.
    #[error("`{file}` holds no triangles{why}")]
    Empty { file: String, why: String },
}

/// `file:line` or `file` for messages.
fn place(file: &str, line: Option<u32>) -> String {
    match line {
        Some(line) => format!("`{file}` line {line}"),
        None => format!("`{file}`"),
    }
}

/// Reads the model `name` from `bytes`, by its extension. `read` reads the files it names,
/// relative to it; `progress` hears how far the parse has got.
pub fn load(
    name: &str,
    bytes: &[u8],
    read: ReadFile,
    progress: ReadProgress,
) -> Result<Model, ModelError> {
    let lower = name.to_ascii_lowercase();
    let total = bytes.len() as u64;
    progress(name, 0, total);
    let mut model = if lower.ends_with(".obj") {
        obj::load(name, bytes, read, &|done| progress(name, done, total))?
    } else if lower.ends_with(".gltf") || lower.ends_with(".glb") {
        gltf::load(name, bytes, read)?
    } else {
        return Err(ModelError::UnknownFormat {
            file: name.to_string(),
        });
    };
    if model.meshes.iter().all(|m| m.triangles.is_empty()) {
        let why = if model.degenerate > 0 {
            format!(" with area (all {} have none)", model.degenerate)
        } else {
            String::new()
        };
        return Err(ModelError::Empty {
            file: name.to_string(),
            why,
        });
    }
    clean::drop_undrawn_meshes(&mut model);
    progress(name, total, total);
    Ok(model)
}
