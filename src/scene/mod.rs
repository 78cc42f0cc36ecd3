//! The typed scene: camera, objects (shape + material + transform), materials, textures, lights.
//!
//! This is the checked description a scene file becomes, with every default applied and every
//! alias resolved. It knows nothing of libconfig syntax (that is `config`) nor of GPUs or buffers
//! (that is `layout`). Positions and lengths are in scene units, angles are stated per field.

mod camera;
mod environment;
pub mod image_file;
mod light;
pub mod limits;
mod load;
mod material;
mod medium;
mod mesh;
pub mod model;
mod path;
mod shape;
mod texture;
mod transform;

pub use camera::{BasisError, Camera, DEFAULT_SHUTTER};
pub use environment::{
    Environment, EnvironmentImage, MAX_ENVIRONMENT_BYTES, MAX_ENVIRONMENT_HEIGHT,
    MAX_ENVIRONMENT_WIDTH,
};
pub use light::{DirectionalLight, Lights, PointLight};
pub use limits::{MAX_DEPTH, MAX_FRAMES, MAX_RESOLUTION, MAX_SAMPLES};
pub use load::{
    load, load_file, load_file_reporting, load_str, load_with, LoadedScene, ModelFiles, SceneError,
    SCENE_PARSE,
};
pub use material::{Material, MaterialId};
pub use medium::Medium;
pub use mesh::{Mesh, MeshId, MeshInstance, Shading};
pub use path::{CameraPath, Lerp, Motion, Track, Tracks};
pub use shape::{rect_point, Axis, Object, Placing, Shape};
pub use texture::{CheckerSpace, Image, ImageId, NoisePattern, Texture, Wrap};
pub use transform::{Singular, Transform, MAX_CONDITION};

/// A complete, validated scene, ready to be flattened by `layout`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub camera: Camera,
    /// Every primitive of the scene, in file order (section by section, entry by entry).
    pub objects: Vec<Object>,
    /// Materials referenced by `Object::material`. Identical materials may or may not be shared.
    pub materials: Vec<Material>,
    pub lights: Lights,
    /// The triangle meshes of the `meshes` list, each stored once.
    pub meshes: Vec<Mesh>,
    /// The placements of the meshes, in file order.
    pub instances: Vec<MeshInstance>,
    /// The decoded images of the image textures (`Texture::Image`), each file once.
    pub images: Vec<Image>,
}
