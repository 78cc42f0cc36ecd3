//! The film's fixed-point samples: each sample's radiance per channel becomes the integer
//! `round_ties_even(L · 2^24)`, with `L` clamped below 2^39, and sums are `u64` (saturating). An
//! integer sum is exact and the same in any order, so any split of the samples into ranges,
//! regions, threads, bands or machines merges bit for bit into the one-shot film. A sample with a
//! NaN, infinite or negative channel is dropped whole (and counted by the caller).
//!
//! The twin of `fixed_from_radiance`, `add_saturating` and `is_invalid_radiance` in
//! `shaders/render.wgsl`, which holds a `u64` as two `u32` words.

/// Fixed-point units per unit of radiance: 2^24, so a sample is resolved to 6e-8.
pub const FIXED_SCALE: f32 = 16_777_216.0;

/// The largest radiance a sample's channel keeps: the largest f32 below 2^39, so that a
/// sample is below 2^63 units and two of them never overflow a `u64`.
pub const MAX_SAMPLE_RADIANCE: f32 = 549_755_781_120.0;

/// Whether an f32 is NaN or ±∞: its exponent bits are all set. Tested on the bits, as the
/// shader does, because a compiler may assume `x != x` is false.
pub fn is_not_finite(x: f32) -> bool {
    x.to_bits() & 0x7f80_0000 == 0x7f80_0000
}

/// Whether a sample's radiance is unusable: any channel NaN, infinite or negative.
pub fn is_invalid_radiance(l: [f32; 3]) -> bool {
    l.iter().any(|&c| is_not_finite(c) || c < 0.0)
}

/// One valid channel of a sample in fixed point: `round_ties_even(min(c, MAX) · 2^24)`, in f32
/// as the shader computes it (the product by a power of two and the rounding are exact).
pub fn fixed_from_radiance(c: f32) -> u64 {
    (c.min(MAX_SAMPLE_RADIANCE) * FIXED_SCALE).round_ties_even() as u64
}

/// Adds one sample's radiance to a pixel's sums; false (and nothing added) for an invalid one.
pub fn add_sample(sum: &mut [u64; 3], radiance: [f32; 3]) -> bool {
    if is_invalid_radiance(radiance) {
        return false;
    }
    for (s, c) in sum.iter_mut().zip(radiance) {
        *s = s.saturating_add(fixed_from_radiance(c));
    }
    true
}

/// The mean radiance of a channel whose `count` samples sum to `sum` units; 0 for no samples.
pub fn mean_radiance(sum: u64, count: u32) -> f32 {
    if count == 0 {
        return 0.0;
    }
    (sum as f64 / (f64::from(FIXED_SCALE) * f64::from(count))) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversion_rounds_ties_to_even_and_clamps() {
        assert_eq!(fixed_from_radiance(0.0), 0);
        assert_eq!(fixed_from_radiance(-0.0), 0);
        assert_eq!(fixed_from_radiance(1.0), 1 << 24);
        // 2^-25 is half a unit: ties go to even (0), 3 · 2^-25 is 1.5 units: to 2.
        assert_eq!(fixed_from_radiance(2f32.powi(-25)), 0);
        assert_eq!(fixed_from_radiance(3.0 * 2f32.powi(-25)), 2);
        assert_eq!(fixed_from_radiance(0.3), 5_033_165);
        assert_eq!(MAX_SAMPLE_RADIANCE, 2f32.powi(39) - 2f32.powi(15));
        let max = fixed_from_radiance(MAX_SAMPLE_RADIANCE);
        assert_eq!(max, (1 << 63) - (1 << 39));
        assert_eq!(fixed_from_radiance(f32::MAX), max);
    }

    #[test]
    fn invalid_samples_are_dropped_whole_and_sums_saturate() {
        let mut sum = [0u64; 3];
        assert!(add_sample(&mut sum, [0.5, 1.5, 1e30]));
        assert_eq!(sum[..2], [1 << 23, 3 << 23]);
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -1e-30] {
            let before = sum;
            assert!(!add_sample(&mut sum, [1.0, bad, 2.0]), "{bad}");
            assert_eq!(sum, before);
        }
        assert!(add_sample(&mut sum, [f32::MAX; 3]));
        assert!(add_sample(&mut sum, [f32::MAX; 3]));
        assert!(add_sample(&mut sum, [f32::MAX; 3]));
        assert_eq!(sum, [u64::MAX; 3], "sums saturate instead of wrapping");
        assert!(!is_not_finite(f32::MAX) && is_not_finite(f32::NAN));
    }

    #[test]
    fn the_mean_divides_by_the_scale_and_the_count() {
        assert_eq!(mean_radiance(3 << 24, 2), 1.5);
        assert_eq!(mean_radiance(12345, 0), 0.0);
    }
}
