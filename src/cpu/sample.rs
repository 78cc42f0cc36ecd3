//! One pixel sample's result, and the rule that keeps invalid values off the film.

use super::features::Features;
use glam::Vec3;

/// The radiance a path carried to the camera, how many rays it cast (camera, bounce and
/// shadow rays), and its feature values (first-surface albedo, normal, depth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub radiance: Vec3,
    pub rays: u32,
    pub features: Features,
}

/// Whether an f32 is NaN or ±∞: its exponent bits are all set. Tested on the bits, as the
/// shader does, because a compiler may assume `x != x` is false.
pub fn is_not_finite(x: f32) -> bool {
    x.to_bits() & 0x7f80_0000 == 0x7f80_0000
}

/// The radiance itself when every channel is finite and not negative, otherwise zero: such a
/// sample's contribution is dropped whole.
pub fn valid_radiance(l: Vec3) -> Vec3 {
    let bad = |x: f32| is_not_finite(x) || x < 0.0;
    if bad(l.x) || bad(l.y) || bad(l.z) {
        Vec3::ZERO
    } else {
        l
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_with_any_invalid_channel_is_dropped_whole() {
        let ok = Vec3::new(0.0, 1.5, 1e30);
        assert_eq!(valid_radiance(ok), ok);
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -1e-30] {
            assert_eq!(
                valid_radiance(Vec3::new(1.0, bad, 2.0)),
                Vec3::ZERO,
                "{bad}"
            );
        }
        // The largest finite value is kept: only an all-ones exponent is not finite.
        assert!(!is_not_finite(f32::MAX) && is_not_finite(f32::NAN));
    }
}
