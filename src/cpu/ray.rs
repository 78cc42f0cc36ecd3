//! Rays, the floating-point error model every intersection's error bound is derived in, and the
//! spawning of a ray off a surface point with such a bound (after Physically Based Rendering,
//! 4th ed., §6.8). Knows nothing of shapes.
//!
//! # The error model
//!
//! Every bound in `shapes/`, `transform.rs` and `lights.rs` is derived in this model, the same
//! for both twins (f32 throughout; WGSL has no f64):
//!
//! - `+`, `-` and `×` are correctly rounded: each is one rounding unit, a factor (1 + ε) with
//!   |ε| ≤ u = 2⁻²⁴. A sum or dot product of positive terms counts one unit per operation each
//!   term goes through.
//! - `÷` counts 5 units and `sqrt` 10: WGSL (and Vulkan) allow 2.5 ulp for a division, and
//!   derive `sqrt` from `inverseSqrt` (2 ulp) and a division; an ulp is at most 2u relative. The
//!   CPU rounds both correctly, so its errors are smaller still.
//! - n units together stay within a factor 1 ± γₙ, γₙ = n·u / (1 - n·u) (Higham's bound).
//! - A compiler may fuse `a·b + c` into one rounding (WGSL does not forbid it): that only
//!   removes a unit, so the bounds hold for fused code too.
//! - Bounds are first order in u, as the book's are: products of two γ terms are dropped.
//!   Each bound is itself evaluated in f32 and carries one spare unit for that.
//!
//! A hit point comes with a per-coordinate absolute bound `err`: the box `p ± err` holds a point
//! of the surface the intersection routine sees. `offset_ray_origin` moves a new ray's origin
//! out of that box along the normal, to the side it leaves from; each routine then accepts a
//! root only when its sign is certain (its own rounding and the error of the ray's origin, which
//! a transform brings, included), so a spawned ray never meets its own surface again at t ≈ 0.

use glam::Vec3;

/// A ray `origin + t·direction`. World-space directions are unit (shadow rays excepted: they
/// run from their origin at t = 0 to their target at t = 1); object-space ones are not (they are
/// transformed without renormalising, so that `t` is shared between the spaces). `time` is the
/// instant within the camera's shutter at which the ray travels (every ray of a camera path
/// shares its path's): a moving object is met where it is at that time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
    pub time: f32,
}

impl Ray {
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }
}

/// The ray parameter that stands for "no bound": the largest f32, because WGSL constants
/// cannot be infinite and the twins must compare against the same number.
pub const T_FAR: f32 = f32::MAX;

/// The unit roundoff of f32, 2⁻²⁴.
pub const UNIT_ROUNDOFF: f32 = 5.960_464_5e-8;

/// γₙ = n·u / (1 - n·u): the relative bound of n rounding units (see the module's error
/// model).
pub const fn gamma(n: f32) -> f32 {
    n * UNIT_ROUNDOFF / (1.0 - n * UNIT_ROUNDOFF)
}

/// A shadow ray toward a light's point stops this fraction of its length short of it (as
/// pbrt does): an occluder that close to the light does not count, and the light's own surface,
/// which the ray reaches at t ≈ 1, never does.
pub const SHADOW_EPSILON: f32 = 1.0e-4;

/// The smallest f32 above `x` (`x` itself for infinities and NaN; +0 and -0 both step to the
/// smallest denormal), by the bit pattern as the shader does it.
pub fn next_float_up(x: f32) -> f32 {
    let bits = x.to_bits();
    if bits & 0x7f80_0000 == 0x7f80_0000 {
        return x;
    }
    if x == 0.0 {
        return f32::from_bits(1);
    }
    if x > 0.0 {
        f32::from_bits(bits + 1)
    } else {
        f32::from_bits(bits - 1)
    }
}

/// The largest f32 below `x`.
pub fn next_float_down(x: f32) -> f32 {
    -next_float_up(-x)
}

/// The origin of a ray leaving the surface point `p` (error bound `err`, unit geometric normal
/// `n`) in the direction `w`: `p` moved along `n`, to the side `w` goes to, by the extent of the
/// error box in that direction, |n|·err, so that the origin lies beyond the surface's tangent
/// plane whatever point of the box the true hit is. Each moved coordinate is then rounded one
/// more float away from `p`, so that the rounding of the sum cannot undo the move. A point with
/// no error (a plane's hit, which lies on it exactly) is not moved: its ray starts on the surface
/// and the intersection routines reject its root t = 0.
pub fn offset_ray_origin(p: Vec3, err: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(err);
    let mut offset = n * d;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let moved = p + offset;
    Vec3::new(
        away(moved.x, offset.x),
        away(moved.y, offset.y),
        away(moved.z, offset.z),
    )
}

/// `x` one float further in the direction of `offset`'s sign (unchanged for a zero offset).
fn away(x: f32, offset: f32) -> f32 {
    if offset > 0.0 {
        next_float_up(x)
    } else if offset < 0.0 {
        next_float_down(x)
    } else {
        x
    }
}

/// The ray from the surface point `start` (error `start_err`, normal `start_n`) to the point
/// `end` (error `end_err`, normal `end_n`; zero for a point in space such as a point light),
/// both ends moved off their surfaces toward each other: the ray runs from t = 0 to t = 1, and
/// a shadow ray is traced to 1 - `SHADOW_EPSILON`. It travels at `time`.
pub fn spawn_ray_to(
    start: Vec3,
    start_err: Vec3,
    start_n: Vec3,
    end: Vec3,
    end_err: Vec3,
    end_n: Vec3,
    time: f32,
) -> Ray {
    let origin = offset_ray_origin(start, start_err, start_n, end - start);
    let target = offset_ray_origin(end, end_err, end_n, origin - end);
    Ray {
        origin,
        direction: target - origin,
        time,
    }
}

/// The reciprocal of a direction component, finite even for a zero component (as `obvhs`
/// does it): slab tests then never multiply zero by infinity.
pub fn safe_inverse(x: f32) -> f32 {
    if x.abs() <= f32::EPSILON {
        if x < 0.0 {
            -1.0 / f32::EPSILON
        } else {
            1.0 / f32::EPSILON
        }
    } else {
        1.0 / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_n_units_over_one_minus_n_units() {
        assert_eq!(UNIT_ROUNDOFF, 2f32.powi(-24));
        let g = f64::from(gamma(5.0));
        let u = 2f64.powi(-24);
        assert!((g - 5.0 * u / (1.0 - 5.0 * u)).abs() < 1e-6 * g);
    }

    #[test]
    fn next_float_steps_one_ulp_either_way() {
        for x in [1.0f32, -1.0, 1e30, -3e-20, 0.1] {
            assert_eq!(next_float_up(x).to_bits().abs_diff(x.to_bits()), 1, "{x}");
            assert!(next_float_up(x) > x && next_float_down(x) < x, "{x}");
        }
        assert_eq!(next_float_up(0.0), f32::from_bits(1));
        assert_eq!(next_float_up(-0.0), f32::from_bits(1));
        assert_eq!(next_float_down(0.0), -f32::from_bits(1));
        assert_eq!(next_float_up(f32::INFINITY), f32::INFINITY);
    }

    #[test]
    fn the_origin_leaves_the_error_box_on_the_side_of_the_direction() {
        // Whatever corner of the box p ± err the true point is, the origin lies beyond the
        // plane through it perpendicular to n, on the side the new ray goes to.
        let n = Vec3::new(1.0, 2.0, -2.0) / 3.0;
        let err = Vec3::new(1e-3, 5e-4, 2e-3);
        for p in [Vec3::new(1000.0, -2.0, 0.5), Vec3::new(1e-3, -1e-3, 0.0)] {
            for (w, side) in [(n, 1.0f32), (-n + Vec3::X * 0.1, -1.0)] {
                let o = offset_ray_origin(p, err, n, w);
                for corner in 0..8 {
                    let pick = |bit: u32, e: f32| if corner & bit == 0 { -e } else { e };
                    let q = p + Vec3::new(pick(1, err.x), pick(2, err.y), pick(4, err.z));
                    assert!(side * (o - q).dot(n) >= 0.0, "{p} {w} corner {corner}: {o}");
                }
            }
        }
        // No error, no move.
        let p = Vec3::new(3.0, 0.0, -1.0);
        assert_eq!(offset_ray_origin(p, Vec3::ZERO, Vec3::Y, Vec3::Y), p);
    }

    #[test]
    fn a_tiny_offset_still_moves_the_origin_by_a_float() {
        // An offset below half an ulp of the coordinate would vanish in the sum; the rounding
        // away from the point keeps the move.
        let p = Vec3::new(1000.0, 1000.0, 1000.0);
        let o = offset_ray_origin(p, Vec3::splat(1e-9), Vec3::Y, Vec3::Y);
        assert_eq!(o.y, next_float_up(1000.0));
        assert_eq!((o.x, o.z), (1000.0, 1000.0));
    }
}
