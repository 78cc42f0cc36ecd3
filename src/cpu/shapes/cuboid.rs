//! The axis-aligned box, in its object space; knows nothing of transforms, materials or the
//! BVH.

use super::{axis_vector, certain, in_range, ShapeHit, ShapeRoot};
use crate::cpu::ray::{Ray, T_FAR};
use glam::Vec3;

/// The box between `min` and `max`, by slabs: the entry face from outside, the exit face from
/// inside. Faces are numbered -X, +X, -Y, +Y, -Z, +Z (0..6) and face outward. A ray parallel
/// to a slab misses unless its origin lies within that slab (no 0·∞ is ever formed).
///
/// Each face's root (face - o)/d has the sign of face - o, certain when |face - o| > e on that
/// axis (see `intersect_plane`); a face the origin lies on within its error gets the root 0, so
/// that a ray spawned on a face neither hits it again nor loses the slab it starts in. The box
/// is one interval over three slabs, so its own edges leave no gap whatever the rounding. The
/// hit's face coordinate is set exactly: its error is zero.
pub fn intersect_cuboid(min: Vec3, max: Vec3, ray: &Ray, e: Vec3, t_max: f32) -> Option<ShapeHit> {
    let root = cuboid_root(min, max, ray, e, t_max)?;
    Some(cuboid_surface(min, max, ray, root))
}

/// The root of `intersect_cuboid`: its side, and the face met as its part.
pub fn cuboid_root(min: Vec3, max: Vec3, ray: &Ray, e: Vec3, t_max: f32) -> Option<ShapeRoot> {
    let (o, d) = (ray.origin, ray.direction);
    let mut slabs = Slabs {
        t_near: -T_FAR,
        t_far: T_FAR,
        face_near: 0,
        face_far: 0,
    };
    slabs.clip(o.x, d.x, min.x, max.x, e.x, 0);
    slabs.clip(o.y, d.y, min.y, max.y, e.y, 1);
    slabs.clip(o.z, d.z, min.z, max.z, e.z, 2);
    let Slabs {
        t_near,
        t_far,
        face_near,
        face_far,
    } = slabs;
    if t_near > t_far {
        return None;
    }
    // Entering (from outside, the front) or leaving (from inside).
    let (t, face, front) = if in_range(t_near, t_max) {
        (t_near, face_near, true)
    } else if in_range(t_far, t_max) {
        (t_far, face_far, false)
    } else {
        return None;
    };
    Some(ShapeRoot {
        t,
        front,
        part: face,
    })
}

/// The surface of `intersect_cuboid` at its root: the ray's point, put on its face exactly.
pub fn cuboid_surface(min: Vec3, max: Vec3, ray: &Ray, root: ShapeRoot) -> ShapeHit {
    let face = root.part;
    let axis = face / 2;
    let is_max = face % 2 == 1;
    let mut p = ray.at(root.t);
    p[axis as usize] = if is_max {
        max[axis as usize]
    } else {
        min[axis as usize]
    };
    ShapeHit {
        t: root.t,
        p,
        n: axis_vector(axis, if is_max { 1.0 } else { -1.0 }),
        err: Vec3::ZERO,
        front: root.front,
        face,
    }
}

/// The slabs of a box clipped so far (WGSL's `Slabs`): the interval where the ray is within
/// them all, and the faces through which it enters and leaves.
struct Slabs {
    t_near: f32,
    t_far: f32,
    face_near: u32,
    face_far: u32,
}

impl Slabs {
    /// Clips by the slab of one axis: the ray's origin `o` and direction `d` along it, the
    /// faces `lo` and `hi` (faces 2·axis and 2·axis + 1), the origin's error `e` there. The
    /// three axes are clipped one after another, as WGSL's `clip_slab`, with no loop: each
    /// axis's components are named, not indexed. A ray parallel to the slab and outside it
    /// empties the interval for good: later slabs only raise `t_near` and lower `t_far`.
    fn clip(&mut self, o: f32, d: f32, lo: f32, hi: f32, e: f32, axis: u32) {
        if d == 0.0 {
            if o < lo || o > hi {
                self.t_near = T_FAR;
                self.t_far = -T_FAR;
            }
            return;
        }
        let inv = 1.0 / d;
        let mut t0 = slab_gap(lo, o, e) * inv;
        let mut t1 = slab_gap(hi, o, e) * inv;
        let mut f0 = 2 * axis;
        let mut f1 = 2 * axis + 1;
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
            std::mem::swap(&mut f0, &mut f1);
        }
        if t0 > self.t_near {
            self.t_near = t0;
            self.face_near = f0;
        }
        if t1 < self.t_far {
            self.t_far = t1;
            self.face_far = f1;
        }
    }
}

/// One slab's root numerator: `face - o`, or 0 when the origin lies on that face within its
/// error `e` (WGSL's `slab_gap`).
fn slab_gap(face: f32, o: f32, e: f32) -> f32 {
    let g = face - o;
    if certain(g, e) {
        g
    } else {
        0.0
    }
}
