//! The transform operations of a scene entry, applied in the order they are written.

use glam::{Affine3A, Vec3};

/// One operation of a `transform` group.
#[derive(Debug, Clone, PartialEq)]
pub enum Transform {
    /// Move by a vector.
    Translate(Vec3),
    /// Rotate by degrees about X, then Y, then Z (`rotate = { x; y; z; }`; `rotate = { degree; }`
    /// is a rotation about Y alone).
    Rotate(Vec3),
    /// Scale per axis; no component is zero.
    Scale(Vec3),
    /// Reverse the front side of the surface.
    FlipFace,
}

impl Transform {
    /// The matrix of this operation alone (identity for `FlipFace`).
    pub fn matrix(&self) -> Affine3A {
        match *self {
            Transform::Translate(t) => Affine3A::from_translation(t),
            Transform::Rotate(deg) => {
                let r = deg * (std::f32::consts::PI / 180.0);
                Affine3A::from_rotation_z(r.z)
                    * Affine3A::from_rotation_y(r.y)
                    * Affine3A::from_rotation_x(r.x)
            }
            Transform::Scale(s) => Affine3A::from_scale(s),
            Transform::FlipFace => Affine3A::IDENTITY,
        }
    }

    /// Composes operations applied in order: the first written is applied first.
    pub fn compose(ops: &[Transform]) -> (Affine3A, bool) {
        ops.iter()
            .fold((Affine3A::IDENTITY, false), |(m, flip), op| {
                (op.matrix() * m, flip ^ matches!(op, Transform::FlipFace))
            })
    }
}
