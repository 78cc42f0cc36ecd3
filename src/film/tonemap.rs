//! Display encoding: linear radiance to 8-bit sRGB. It knows nothing of files.
//!
//! The operator is a clamp, as in the books: each channel is clamped to [0, 1] (NaN counts as
//! 0), encoded with the sRGB transfer curve (IEC 61966-2-1) and rounded to the nearest of 256
//! levels. Radiance above 1 saturates; `.exr` output keeps it.

/// The sRGB encoding of a linear value in [0, 1].
pub fn srgb_encode(linear: f32) -> f32 {
    if linear <= 0.003_130_8 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// One linear radiance channel as an 8-bit sRGB level.
pub fn to_srgb8(linear: f32) -> u8 {
    // `f32::clamp` keeps NaN: a NaN becomes 0 first.
    let clamped = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    (srgb_encode(clamped) * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_fixes_its_ends_and_lifts_the_middle() {
        assert_eq!(to_srgb8(0.0), 0);
        assert_eq!(to_srgb8(1.0), 255);
        // 0.5 linear is 0.7354 in sRGB: 187.5 rounds to 188.
        assert_eq!(to_srgb8(0.5), 188);
        // 0.18 (middle grey) encodes to 0.4614: 117.7 → 118.
        assert_eq!(to_srgb8(0.18), 118);
        // Below the knee the curve is linear: 0.001 · 12.92 · 255 = 3.29 → 3.
        assert_eq!(to_srgb8(0.001), 3);
    }

    #[test]
    fn out_of_range_values_saturate_and_nan_is_black() {
        assert_eq!(to_srgb8(7.5), 255);
        assert_eq!(to_srgb8(-1.0), 0);
        assert_eq!(to_srgb8(f32::NAN), 0);
        assert_eq!([2.0, 0.5, 0.0].map(to_srgb8), [255, 188, 0]);
    }
}
