//! The transform operations of a scene entry, applied in the order they are written.

use glam::{Affine3A, DMat3, DVec3, Vec3};

/// The largest condition number `‖L‖·‖L⁻¹‖` (Frobenius norms) of a transform's linear part L
/// that the renderers accept: 1/ε of a 32-bit float, 2^23. Beyond it the matrix is singular to
/// f32 precision: rounding its entries alone could make it singular, so the inverse the
/// renderers map rays to object space with no longer inverts it.
pub const MAX_CONDITION: f64 = 1.0 / f32::EPSILON as f64;

/// Why the renderers cannot use a transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Singular {
    /// The linear part is singular, or singular to f32 precision: its condition number (infinite
    /// for a zero determinant) is above `MAX_CONDITION`.
    IllConditioned(f64),
    /// The matrix or its inverse has an entry beyond the range of a 32-bit float.
    OutOfRange,
}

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

    /// The inverse of `world_from_object` as the renderers use it, in 32-bit floats: computed in
    /// f64 from the f32 entries (so that a well-conditioned but tiny scale, whose determinant
    /// underflows f32, still inverts), and refused when it is singular to f32 precision or out
    /// of f32 range. The scene loader and `layout` both decide with this one function.
    pub fn invert(world_from_object: &Affine3A) -> Result<Affine3A, Singular> {
        let m = world_from_object;
        let finite = m.matrix3.is_finite() && m.translation.is_finite();
        if !finite {
            return Err(Singular::OutOfRange);
        }
        let linear = DMat3::from_cols(
            m.matrix3.x_axis.as_dvec3(),
            m.matrix3.y_axis.as_dvec3(),
            m.matrix3.z_axis.as_dvec3(),
        );
        let det = linear.determinant();
        if det == 0.0 {
            return Err(Singular::IllConditioned(f64::INFINITY));
        }
        let inverse = linear.inverse();
        let condition = frobenius(&linear) * frobenius(&inverse);
        // A NaN condition (from an infinite inverse entry) is refused too.
        if condition.is_nan() || condition > MAX_CONDITION {
            return Err(Singular::IllConditioned(condition));
        }
        let translation: DVec3 = -(inverse * m.translation.as_dvec3());
        let object_from_world =
            Affine3A::from_mat3_translation(inverse.as_mat3(), translation.as_vec3());
        if !(object_from_world.matrix3.is_finite() && object_from_world.translation.is_finite()) {
            return Err(Singular::OutOfRange);
        }
        Ok(object_from_world)
    }

    /// Composes operations applied in order: the first written is applied first.
    pub fn compose(ops: &[Transform]) -> (Affine3A, bool) {
        ops.iter()
            .fold((Affine3A::IDENTITY, false), |(m, flip), op| {
                (op.matrix() * m, flip ^ matches!(op, Transform::FlipFace))
            })
    }
}

/// The Frobenius norm of `m`: the square root of the sum of its squared entries.
fn frobenius(m: &DMat3) -> f64 {
    (m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_uniform_scale_inverts_and_a_flattening_one_does_not() {
        // A determinant of 1e-39 underflows f32's normal range, but the map is a plain scale.
        let (tiny, _) = Transform::compose(&[Transform::Scale(Vec3::splat(1e-13))]);
        let inverse = Transform::invert(&tiny).unwrap();
        let back = inverse.transform_point3(tiny.transform_point3(Vec3::new(1.0, -2.0, 3.0)));
        assert!(
            (back - Vec3::new(1.0, -2.0, 3.0)).abs().max_element() < 1e-5,
            "{back}"
        );
        // Stretched 10^7 times more along y than along x and z: singular to f32 precision.
        let flat = Affine3A::from_scale(Vec3::new(1.0, 1e-7, 1.0));
        assert!(matches!(
            Transform::invert(&flat),
            Err(Singular::IllConditioned(c)) if c > MAX_CONDITION
        ));
        // 10^6 is still well within it.
        assert!(Transform::invert(&Affine3A::from_scale(Vec3::new(1.0, 1e-6, 1.0))).is_ok());
        assert_eq!(
            Transform::invert(&Affine3A::from_scale(Vec3::new(1.0, 0.0, 1.0))),
            Err(Singular::IllConditioned(f64::INFINITY))
        );
    }

    #[test]
    fn an_inverse_beyond_f32_range_is_refused() {
        // Scaled by 1e-30 and moved by 1e18: the inverse's translation is 1e48.
        let m = Affine3A::from_scale_rotation_translation(
            Vec3::splat(1e-30),
            glam::Quat::IDENTITY,
            Vec3::splat(1e18),
        );
        assert_eq!(Transform::invert(&m), Err(Singular::OutOfRange));
        let infinite = Affine3A::from_translation(Vec3::new(f32::INFINITY, 0.0, 0.0));
        assert_eq!(Transform::invert(&infinite), Err(Singular::OutOfRange));
    }
}
