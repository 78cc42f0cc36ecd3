//! `LayoutError`: the ways a checked scene can still fail to become buffers. It knows nothing of
//! scene-file syntax: a scene that reaches `flatten` has been validated, so these are limits of
//! the buffer format, or scenes built by hand that break the scene model's promises.

use thiserror::Error;

/// Why a scene could not be flattened.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LayoutError {
    /// More records of one kind than a `u32` index can address (`NONE`, `u32::MAX`, is
    /// reserved for "no index").
    #[error(
        "layout: the scene has {count} {what}, more than the {max} a 32-bit index can address"
    )]
    TooLarge {
        /// Which buffer overflowed ("primitives", "lights", ...).
        what: &'static str,
        count: usize,
        max: u32,
    },
    /// An object names a material the scene does not have.
    #[error(
        "layout: object {object} uses material {material}, but the scene has {count} materials"
    )]
    MissingMaterial {
        object: usize,
        material: u32,
        count: usize,
    },
    /// An object's transform has no inverse (a zero or non-finite scale), so its rays cannot be
    /// taken to object space.
    #[error("layout: the transform of object {object} is not invertible")]
    SingularTransform { object: usize },
    /// A mesh instance has no material: neither its own nor its mesh's (the loader never makes
    /// such a scene).
    #[error("layout: mesh instance {instance} has no material")]
    MeshWithoutMaterial { instance: usize },
    /// A mesh instance's transform has no inverse.
    #[error("layout: the transform of mesh instance {instance} is not invertible")]
    SingularInstanceTransform { instance: usize },
    /// The camera has no view direction (`look_from` equals `look_at`), or `up` is parallel to
    /// it, so no image plane can be set up.
    #[error("layout: the camera is degenerate (look_from = look_at, or up parallel to the view direction)")]
    DegenerateCamera,
    /// The BVH is deeper than the renderers' traversal stack holds, even rebuilt within the
    /// limit (which only a scene of more than 2^32 primitives can need).
    #[error(
        "layout: the BVH over {primitives} primitives is {depth} levels deep, more than the \
         {max} the traversal stack holds (a balanced tree needs {balanced} binary levels)"
    )]
    BvhTooDeep {
        depth: u32,
        max: u32,
        primitives: usize,
        balanced: u32,
    },
}

impl LayoutError {
    /// What `raytracer check` prints for the scene file `file` that loaded but could not be
    /// laid out.
    pub fn report(&self, file: &str) -> String {
        format!("error: {self}\n{file}: invalid scene (1 error)\n")
    }
}
