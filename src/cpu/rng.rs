//! Counter-based random numbers: every number is a pure function of (seed, pixel, sample,
//! bounce, dimension), so no state is carried between samples and the WGSL twin in
//! `shaders/rng.wgsl` produces the same bits. Nothing here knows what the numbers are used for
//! beyond the dimension names.

/// How many dimensions one bounce may use; bounce `b`, dimension `d` is counter `b·32 + d`.
pub const DIMS_PER_BOUNCE: u32 = 32;

// The dimensions of the camera ray (bounce 0).
pub const DIM_PIXEL_X: u32 = 0;
pub const DIM_PIXEL_Y: u32 = 1;
pub const DIM_LENS_U: u32 = 2;
pub const DIM_LENS_V: u32 = 3;
/// The time of the path within the camera's shutter (drawn once per camera path).
pub const DIM_TIME: u32 = 4;

// The dimensions of a path vertex (bounce `depth + 1`).
pub const DIM_LIGHT_PICK: u32 = 0;
pub const DIM_LIGHT_ALIAS: u32 = 1;
pub const DIM_LIGHT_U: u32 = 2;
pub const DIM_LIGHT_V: u32 = 3;
pub const DIM_BSDF_U: u32 = 4;
pub const DIM_BSDF_V: u32 = 5;
/// The third number of a metal's fuzz, or a dielectric's choice between reflection and
/// refraction.
pub const DIM_BSDF_W: u32 = 6;
pub const DIM_ROULETTE: u32 = 7;
/// In a medium: the free-flight distance of the segment that ends this bounce.
pub const DIM_MEDIUM_DISTANCE: u32 = 8;
/// At an interaction in a medium: the phase function's cos θ and azimuth.
pub const DIM_MEDIUM_PHASE_U: u32 = 9;
pub const DIM_MEDIUM_PHASE_V: u32 = 10;

/// The PCG hash (Jarzynski and Olano, "Hash Functions for GPU Rendering", 2020): one LCG step
/// followed by PCG's RXS-M-XS output permutation. A bijection on u32.
pub fn pcg(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// The key of one pixel sample's path, hashed from the seed, the pixel and the absolute sample
/// index (so samples rendered anywhere, in any order, are the same samples).
pub fn path_key(seed: u32, px: u32, py: u32, sample: u32) -> u32 {
    pcg(seed.wrapping_add(pcg(px.wrapping_add(pcg(py.wrapping_add(pcg(sample)))))))
}

/// The random u32 of one dimension of one bounce of a path.
pub fn random_u32(key: u32, bounce: u32, dim: u32) -> u32 {
    pcg(key.wrapping_add(pcg(bounce.wrapping_mul(DIMS_PER_BOUNCE).wrapping_add(dim))))
}

/// A float uniform in [0, 1) from the top 23 bits of `x`: they become the mantissa of a float
/// in [1, 2), from which 1 is subtracted exactly.
pub fn unit_float(x: u32) -> f32 {
    f32::from_bits(0x3f80_0000 | (x >> 9)) - 1.0
}

/// The uniform number in [0, 1) of one dimension of one bounce of a path.
pub fn random_f32(key: u32, bounce: u32, dim: u32) -> f32 {
    unit_float(random_u32(key, bounce, dim))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_a_pure_function_of_their_counters() {
        let a = random_f32(path_key(7, 3, 4, 5), 2, DIM_BSDF_U);
        let b = random_f32(path_key(7, 3, 4, 5), 2, DIM_BSDF_U);
        assert_eq!(a.to_bits(), b.to_bits());
        // Changing any one counter changes the number (these particular ones, checked here).
        assert_ne!(a, random_f32(path_key(8, 3, 4, 5), 2, DIM_BSDF_U));
        assert_ne!(a, random_f32(path_key(7, 4, 4, 5), 2, DIM_BSDF_U));
        assert_ne!(a, random_f32(path_key(7, 3, 5, 5), 2, DIM_BSDF_U));
        assert_ne!(a, random_f32(path_key(7, 3, 4, 6), 2, DIM_BSDF_U));
        assert_ne!(a, random_f32(path_key(7, 3, 4, 5), 3, DIM_BSDF_U));
        assert_ne!(a, random_f32(path_key(7, 3, 4, 5), 2, DIM_BSDF_V));
    }

    #[test]
    fn unit_float_spans_zero_to_just_below_one() {
        assert_eq!(unit_float(0), 0.0);
        assert_eq!(unit_float(u32::MAX), 1.0 - f32::EPSILON);
    }

    #[test]
    fn uniform_numbers_have_the_moments_of_a_uniform_distribution() {
        // Mean 1/2 and variance 1/12; over n = 100000 numbers the mean's standard error is
        // sqrt(1/12/n) ≈ 0.0009, so 0.005 is more than five standard errors.
        let n = 100_000u32;
        let key = path_key(1, 2, 3, 4);
        let xs: Vec<f64> = (0..n)
            .map(|i| random_f32(key, i / 8, i % 8) as f64)
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 0.003, "variance {var}");
    }
}
