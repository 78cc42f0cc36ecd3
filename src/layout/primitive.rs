//! One primitive as the renderers store it: a placed shape baked (triangles into world space),
//! its world-space box, and its `PrimitiveRecord` kind and `data` lanes (the packing `records`
//! documents). It knows nothing of BVHs or lights.

use super::sources::Placement;
use super::transform::swept_box;
use super::*;
use crate::scene::Shape;
use glam::{Affine3A, Vec3};
use obvhs::aabb::Aabb;

/// A placed shape in the form the renderers read it: a triangle baked into world space (no
/// transform; a mirroring transform reverses its winding, so two of its vertices are swapped to
/// keep the front side, and the inside a dielectric fills, where the transformed object-space
/// normal points), any other shape in object space with its map to world space (None for the
/// identity). A moving shape always has a map (the identity for a triangle), which carries its
/// motion. `flip_face` is the scene's `FlipFace` alone.
#[derive(Debug, Clone, PartialEq)]
pub struct Baked {
    pub shape: Shape,
    pub world_from_object: Option<Affine3A>,
    pub flip_face: bool,
    pub material: u32,
    /// Zero when still.
    pub velocity: Vec3,
}

impl Baked {
    /// `placement` baked.
    pub fn of(placement: &Placement) -> Baked {
        let m = &placement.world_from_object;
        let moving = placement.velocity != Vec3::ZERO;
        let (shape, world_from_object) = match placement.shape {
            Shape::Triangle { a, b, c } => {
                let world = |p| m.transform_point3(p);
                let (b, c) = if m.matrix3.determinant() < 0.0 {
                    (c, b)
                } else {
                    (b, c)
                };
                let triangle = Shape::Triangle {
                    a: world(a),
                    b: world(b),
                    c: world(c),
                };
                (triangle, moving.then_some(Affine3A::IDENTITY))
            }
            ref shape => (
                shape.clone(),
                (moving || *m != Affine3A::IDENTITY).then_some(*m),
            ),
        };
        Baked {
            shape,
            world_from_object,
            flip_face: placement.flip_face,
            material: placement.material,
            velocity: placement.velocity,
        }
    }

    /// The map from the stored shape's space to world space.
    pub fn matrix(&self) -> Affine3A {
        self.world_from_object.unwrap_or(Affine3A::IDENTITY)
    }

    /// The world-space box, None for the unbounded shapes. A baked triangle is bounded by its
    /// world-space vertices, tighter than its transformed object-space box. A moving shape's
    /// box is the one it sweeps while the shutter is open (`swept_box`).
    pub fn world_box(&self, shutter: [f32; 2]) -> Option<Aabb> {
        let bounds = self.shape.object_bounds()?;
        let still = match &self.world_from_object {
            None => Aabb::new(bounds.0.into(), bounds.1.into()),
            Some(m) if *m == Affine3A::IDENTITY => Aabb::new(bounds.0.into(), bounds.1.into()),
            Some(m) => world_bounds(bounds, m),
        };
        Some(if self.velocity == Vec3::ZERO {
            still
        } else {
            swept_box(still, self.velocity, shutter)
        })
    }
}

/// The `SHAPE_*` kind and the packed `data` lanes of `shape`, in its own space (a triangle's
/// vertices are packed as given: the caller passes them already in world space).
pub fn pack_shape(shape: &Shape) -> (u32, [[f32; 4]; 3]) {
    let mut d = [[0.0f32; 4]; 3];
    let kind = match *shape {
        Shape::Sphere { center, radius } => {
            d[0] = center.extend(radius).to_array();
            SHAPE_SPHERE
        }
        Shape::Plane { axis, position } => {
            d[0] = [axis.index() as f32, position, 0.0, 0.0];
            SHAPE_PLANE
        }
        Shape::Cylinder { center, radius } => {
            d[0] = center.extend(radius).to_array();
            SHAPE_CYLINDER
        }
        Shape::LimitedCylinder {
            center,
            radius,
            height,
        } => {
            d[0] = center.extend(radius).to_array();
            d[1][0] = height;
            SHAPE_LIMITED_CYLINDER
        }
        Shape::Cone {
            center,
            radius,
            height,
        } => {
            d[0] = center.extend(radius).to_array();
            d[1][0] = height;
            SHAPE_CONE
        }
        Shape::LimitedCone {
            center,
            radius,
            height,
        } => {
            d[0] = center.extend(radius).to_array();
            d[1][0] = height;
            SHAPE_LIMITED_CONE
        }
        Shape::Cuboid { min, max } => {
            d[0] = min.extend(0.0).to_array();
            d[1] = max.extend(0.0).to_array();
            SHAPE_CUBOID
        }
        Shape::Rect {
            normal,
            u0,
            u1,
            v0,
            v1,
            k,
        } => {
            d[0] = [u0, u1, v0, v1];
            d[1] = [k, normal.index() as f32, 0.0, 0.0];
            SHAPE_RECT
        }
        Shape::Triangle { a, b, c } => {
            d[0] = a.extend(0.0).to_array();
            d[1] = b.extend(0.0).to_array();
            d[2] = c.extend(0.0).to_array();
            SHAPE_TRIANGLE
        }
    };
    (kind, d)
}

/// The world-space box around an object-space box under `world_from_object`: the bounds of
/// its eight transformed corners.
pub fn world_bounds(bounds: (Vec3, Vec3), world_from_object: &Affine3A) -> Aabb {
    let (lo, hi) = bounds;
    let mut aabb = Aabb::empty();
    for i in 0..8 {
        let corner = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
        aabb.extend(world_from_object.transform_point3(corner).into());
    }
    aabb
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Axis;

    #[test]
    fn every_shape_kind_packs_as_records_documents() {
        let c = Vec3::new(1.0, 2.0, 3.0);
        let cases: Vec<(Shape, u32, [[f32; 4]; 3])> = vec![
            (
                Shape::Sphere {
                    center: c,
                    radius: 0.5,
                },
                SHAPE_SPHERE,
                [[1.0, 2.0, 3.0, 0.5], [0.0; 4], [0.0; 4]],
            ),
            (
                Shape::Plane {
                    axis: Axis::Y,
                    position: -1.5,
                },
                SHAPE_PLANE,
                [[1.0, -1.5, 0.0, 0.0], [0.0; 4], [0.0; 4]],
            ),
            (
                Shape::Cylinder {
                    center: c,
                    radius: 2.0,
                },
                SHAPE_CYLINDER,
                [[1.0, 2.0, 3.0, 2.0], [0.0; 4], [0.0; 4]],
            ),
            (
                Shape::LimitedCylinder {
                    center: c,
                    radius: 2.0,
                    height: 4.0,
                },
                SHAPE_LIMITED_CYLINDER,
                [[1.0, 2.0, 3.0, 2.0], [4.0, 0.0, 0.0, 0.0], [0.0; 4]],
            ),
            (
                Shape::Cone {
                    center: c,
                    radius: 2.0,
                    height: 5.0,
                },
                SHAPE_CONE,
                [[1.0, 2.0, 3.0, 2.0], [5.0, 0.0, 0.0, 0.0], [0.0; 4]],
            ),
            (
                Shape::LimitedCone {
                    center: c,
                    radius: 2.0,
                    height: 6.0,
                },
                SHAPE_LIMITED_CONE,
                [[1.0, 2.0, 3.0, 2.0], [6.0, 0.0, 0.0, 0.0], [0.0; 4]],
            ),
            (
                Shape::Cuboid { min: -c, max: c },
                SHAPE_CUBOID,
                [[-1.0, -2.0, -3.0, 0.0], [1.0, 2.0, 3.0, 0.0], [0.0; 4]],
            ),
            (
                Shape::Rect {
                    normal: Axis::X,
                    u0: 1.0,
                    u1: 2.0,
                    v0: 3.0,
                    v1: 4.0,
                    k: 5.0,
                },
                SHAPE_RECT,
                [[1.0, 2.0, 3.0, 4.0], [5.0, 0.0, 0.0, 0.0], [0.0; 4]],
            ),
            (
                Shape::Triangle {
                    a: Vec3::X,
                    b: Vec3::Y,
                    c: Vec3::Z,
                },
                SHAPE_TRIANGLE,
                [
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                ],
            ),
        ];
        for (shape, kind, data) in cases {
            assert_eq!(pack_shape(&shape), (kind, data), "{shape:?}");
        }
    }

    #[test]
    fn world_bounds_enclose_a_rotated_box() {
        // A unit cube rotated 45° about Y spans ±√2/2·... in x and z: its corner (1, ·, 1)
        // lands at x = √2.
        let m = Affine3A::from_rotation_y(std::f32::consts::FRAC_PI_4);
        let b = world_bounds((Vec3::splat(-1.0), Vec3::splat(1.0)), &m);
        let r2 = std::f32::consts::SQRT_2;
        assert!(
            (b.max.x - r2).abs() < 1e-5 && (b.min.z + r2).abs() < 1e-5,
            "{b:?}"
        );
        assert!((b.max.y - 1.0).abs() < 1e-6);
    }
}
