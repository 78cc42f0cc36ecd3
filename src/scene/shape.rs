//! Shapes, in their own object space, and the objects that place them in the world.

use super::{MaterialId, Transform};
use glam::{Affine3A, Vec3};

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// The index of the axis in a vector: 0, 1, 2 for X, Y, Z.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// A surface in object space. Cylinders and cones have their axis parallel to Y.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A sphere (`spheres`): centre and radius > 0.
    Sphere { center: Vec3, radius: f32 },
    /// An infinite plane (`planes`): the points whose `axis` coordinate is `position`. Its front
    /// side faces +axis.
    Plane { axis: Axis, position: f32 },
    /// An infinite cylinder (`cylinders`) of radius > 0 around the vertical line through
    /// `center` (its y is irrelevant).
    Cylinder { center: Vec3, radius: f32 },
    /// A closed cylinder (`limitedCylinders`): base disc centred on `center`, radius > 0,
    /// extending `height` > 0 upward (+Y), with both caps.
    LimitedCylinder {
        center: Vec3,
        radius: f32,
        height: f32,
    },
    /// An infinite double cone (`cones`): the cone whose circle of radius `radius` > 0 is
    /// centred on `center` and whose apex lies `height` > 0 above it (+Y), continued without end
    /// on both sides of the apex.
    Cone {
        center: Vec3,
        radius: f32,
        height: f32,
    },
    /// A closed cone (`limitedCones`): base disc at `center` of radius `radius` > 0, apex
    /// `height` > 0 above it (+Y), with the base cap.
    LimitedCone {
        center: Vec3,
        radius: f32,
        height: f32,
    },
    /// An axis-aligned box (`cubes`) between corners `min` < `max` (componentwise), six faces
    /// whose front sides face outward.
    Cuboid { min: Vec3, max: Vec3 },
    /// An axis-aligned rectangle (`XYrectangles`, `XZrectangles`, `YZrectangles`): the points
    /// whose `normal` coordinate is `k` and whose other two coordinates lie in `[u0, u1]` and
    /// `[v0, v1]` (for XY: u = x, v = y; XZ: u = x, v = z; YZ: u = y, v = z). Front faces +normal.
    Rect {
        normal: Axis,
        u0: f32,
        u1: f32,
        v0: f32,
        v1: f32,
        k: f32,
    },
    /// A triangle (`triangles`) with vertices `a`, `b`, `c`; its front side is the one
    /// `(b - a) × (c - a)` points to.
    Triangle { a: Vec3, b: Vec3, c: Vec3 },
}

impl Shape {
    /// The plural list names of the `primitives` section, in the order the format lists them.
    pub const LIST_NAMES: [&'static str; 11] = [
        "spheres",
        "planes",
        "cylinders",
        "cones",
        "cubes",
        "limitedCylinders",
        "limitedCones",
        "XYrectangles",
        "XZrectangles",
        "YZrectangles",
        "triangles",
    ];

    /// The object-space bounding box of `shape` as (min, max), or None for the unbounded shapes
    /// (planes, infinite cylinders and cones).
    pub fn object_bounds(&self) -> Option<(Vec3, Vec3)> {
        match *self {
            Shape::Plane { .. } | Shape::Cylinder { .. } | Shape::Cone { .. } => None,
            Shape::Sphere { center, radius } => {
                Some((center - Vec3::splat(radius), center + Vec3::splat(radius)))
            }
            // Both closed shapes stand on their base disc and rise `height` along +Y.
            Shape::LimitedCylinder {
                center,
                radius,
                height,
            }
            | Shape::LimitedCone {
                center,
                radius,
                height,
            } => Some((
                center - Vec3::new(radius, 0.0, radius),
                center + Vec3::new(radius, height, radius),
            )),
            Shape::Cuboid { min, max } => Some((min, max)),
            Shape::Rect {
                normal,
                u0,
                u1,
                v0,
                v1,
                k,
            } => {
                let (a, b) = (rect_point(normal, u0, v0, k), rect_point(normal, u1, v1, k));
                Some((a.min(b), a.max(b)))
            }
            Shape::Triangle { a, b, c } => Some((a.min(b).min(c), a.max(b).max(c))),
        }
    }

    /// The (plural) list of the `primitives` section that this shape is written in.
    pub fn list_name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "spheres",
            Shape::Plane { .. } => "planes",
            Shape::Cylinder { .. } => "cylinders",
            Shape::Cone { .. } => "cones",
            Shape::Cuboid { .. } => "cubes",
            Shape::LimitedCylinder { .. } => "limitedCylinders",
            Shape::LimitedCone { .. } => "limitedCones",
            Shape::Rect {
                normal: Axis::Z, ..
            } => "XYrectangles",
            Shape::Rect {
                normal: Axis::Y, ..
            } => "XZrectangles",
            Shape::Rect {
                normal: Axis::X, ..
            } => "YZrectangles",
            Shape::Triangle { .. } => "triangles",
        }
    }
}

/// A shape placed in the world with a material.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    pub shape: Shape,
    pub material: MaterialId,
    /// The composed transform of the entry's `transform` group and its `velocity`; None for
    /// the identity, still. Boxed: most objects of a large scene (its triangles) have none,
    /// and an inline matrix would double an object's size.
    pub placing: Option<Box<Placing>>,
    /// `FlipFace` was given: the front side (that a `diffuseLight` emits from) is reversed.
    pub flip_face: bool,
}

/// Where an object is at each time: `world_from_object`, mapping object-space points to world
/// space at time 0 (always invertible in 32-bit floats, `Transform::invert`), followed at time
/// t by the translation `t·velocity` (the entry's `velocity`, scene units per unit of time).
#[derive(Debug, Clone, PartialEq)]
pub struct Placing {
    pub world_from_object: Affine3A,
    pub velocity: Vec3,
}

impl Object {
    /// Places `shape` with `material` under the transform operations `ops`, applied in order.
    pub fn new(shape: Shape, material: MaterialId, ops: &[Transform]) -> Object {
        let (world_from_object, flip_face) = Transform::compose(ops);
        Object::placed(shape, material, world_from_object, flip_face)
    }

    /// Places `shape` with `material` under the matrix `world_from_object`.
    pub fn placed(
        shape: Shape,
        material: MaterialId,
        world_from_object: Affine3A,
        flip_face: bool,
    ) -> Object {
        Object {
            shape,
            material,
            placing: (world_from_object != Affine3A::IDENTITY).then(|| {
                Box::new(Placing {
                    world_from_object,
                    velocity: Vec3::ZERO,
                })
            }),
            flip_face,
        }
    }

    /// The object moving at `velocity` (scene units per unit of time); a zero velocity leaves
    /// it still.
    pub fn moving(mut self, velocity: Vec3) -> Object {
        if velocity != Vec3::ZERO {
            let world_from_object = self.world_from_object();
            self.placing = Some(Box::new(Placing {
                world_from_object,
                velocity,
            }));
        }
        self
    }

    /// The map from object space to world space at time 0 (the identity when there is no
    /// transform).
    pub fn world_from_object(&self) -> Affine3A {
        self.placing
            .as_deref()
            .map_or(Affine3A::IDENTITY, |p| p.world_from_object)
    }

    /// The velocity of its linear motion (zero when still).
    pub fn velocity(&self) -> Vec3 {
        self.placing.as_deref().map_or(Vec3::ZERO, |p| p.velocity)
    }
}

/// The point of a rectangle with normal axis `normal` at plane coordinate `k` and in-plane
/// coordinates (u, v) (XY: u = x, v = y; XZ: u = x, v = z; YZ: u = y, v = z).
pub fn rect_point(normal: Axis, u: f32, v: f32, k: f32) -> Vec3 {
    match normal {
        Axis::Z => Vec3::new(u, v, k),
        Axis::Y => Vec3::new(u, k, v),
        Axis::X => Vec3::new(k, u, v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_object_without_a_transform_is_small_and_maps_by_the_identity() {
        let o = Object::new(
            Shape::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            MaterialId(0),
            &[Transform::Translate(Vec3::ZERO)],
        );
        assert!(o.placing.is_none());
        assert_eq!(o.world_from_object(), Affine3A::IDENTITY);
        // The scene of a million triangles holds a million of these.
        assert!(std::mem::size_of::<Object>() <= 56);
    }

    #[test]
    fn bounds_of_closed_shapes_rise_along_y_and_unbounded_shapes_have_none() {
        let s = Shape::LimitedCone {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 0.5,
            height: 2.0,
        };
        assert_eq!(
            s.object_bounds(),
            Some((Vec3::new(0.5, 2.0, 2.5), Vec3::new(1.5, 4.0, 3.5)))
        );
        let r = Shape::Rect {
            normal: Axis::Y,
            u0: 0.0,
            u1: 1.0,
            v0: 2.0,
            v1: 3.0,
            k: 7.0,
        };
        assert_eq!(
            r.object_bounds(),
            Some((Vec3::new(0.0, 7.0, 2.0), Vec3::new(1.0, 7.0, 3.0)))
        );
        assert_eq!(
            Shape::Plane {
                axis: Axis::Z,
                position: 0.0
            }
            .object_bounds(),
            None
        );
        assert_eq!(
            Shape::Cylinder {
                center: Vec3::ZERO,
                radius: 1.0
            }
            .object_bounds(),
            None
        );
    }
}
