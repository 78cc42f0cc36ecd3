//! The axis-aligned box, in its object space; knows nothing of transforms, materials or the
//! BVH.

use super::{axis_vector, certain, in_range, ShapeHit};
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
    let mut t_near = -T_FAR;
    let mut t_far = T_FAR;
    let mut face_near = 0u32;
    let mut face_far = 0u32;
    for axis in 0..3usize {
        let o = ray.origin[axis];
        let d = ray.direction[axis];
        if d == 0.0 {
            if o < min[axis] || o > max[axis] {
                return None;
            }
            continue;
        }
        let inv = 1.0 / d;
        let gap = |face: f32| {
            let g = face - o;
            if certain(g, e[axis]) {
                g
            } else {
                0.0
            }
        };
        let mut t0 = gap(min[axis]) * inv;
        let mut t1 = gap(max[axis]) * inv;
        let mut f0 = 2 * axis as u32;
        let mut f1 = 2 * axis as u32 + 1;
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
            std::mem::swap(&mut f0, &mut f1);
        }
        if t0 > t_near {
            t_near = t0;
            face_near = f0;
        }
        if t1 < t_far {
            t_far = t1;
            face_far = f1;
        }
    }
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
    let axis = face / 2;
    let is_max = face % 2 == 1;
    let mut p = ray.at(t);
    p[axis as usize] = if is_max {
        max[axis as usize]
    } else {
        min[axis as usize]
    };
    Some(ShapeHit {
        t,
        p,
        n: axis_vector(axis, if is_max { 1.0 } else { -1.0 }),
        err: Vec3::ZERO,
        front,
        face,
    })
}
