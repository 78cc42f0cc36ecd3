//! The angles texture coordinates need, written out in f32 arithmetic (sums, products, one
//! division) so that both twins compute them alike: the platform's `atan2` and `sin` differ
//! between a CPU's libm and a GPU's by a few units in the last place, which a texture's
//! gradient would magnify. The twin of `shaders/trig.wgsl`.

use std::f32::consts::{FRAC_PI_2, PI};

/// atan(x) for |x| ≤ 1: Abramowitz and Stegun 4.4.49, |error| ≤ 2e-8 before rounding.
fn atan_unit(x: f32) -> f32 {
    let x2 = x * x;
    let mut p = -0.004_054_058;
    p = p * x2 + 0.021_861_23;
    p = p * x2 - 0.055_909_886;
    p = p * x2 + 0.096_420_04;
    p = p * x2 - 0.139_085_33;
    p = p * x2 + 0.199_465_36;
    p = p * x2 - 0.333_298_56;
    p = p * x2 + 0.999_999_33;
    p * x
}

/// The angle of (x, y) in (-π, π], as `f32::atan2`; 0 at the origin.
pub fn atan2(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let a = if ay <= ax {
        atan_unit(ay / ax)
    } else {
        FRAC_PI_2 - atan_unit(ax / ay)
    };
    let a = if x < 0.0 { PI - a } else { a };
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// sin(x): x reduced to [-π, π] by whole turns (Cody and Waite: the turn as a head of 8 bits,
/// whose multiples are exact, and a tail, so that the reduction keeps its digits for |x| up to
/// about 1e5), then to [-π/2, π/2] by sin(π - r) = sin(r), then
/// Taylor's series to r¹³ (error below 1e-9 there), clamped to [-1, 1]: near ±π/2 the f32
/// rounding of the series can pass ±1 by an ulp, which made the marble 0.5·(1 + sin) negative.
pub fn sin(x: f32) -> f32 {
    const TURN_HI: f32 = 6.281_25;
    const TURN_LO: f32 = 0.001_935_307_2;
    const INV_TURN: f32 = 0.159_154_94;
    // Nearest whole turn, ties up (as the WGSL twin's floor(· + 0.5)).
    let k = (x * INV_TURN + 0.5).floor();
    let mut r = (x - k * TURN_HI) - k * TURN_LO;
    if r > FRAC_PI_2 {
        r = PI - r;
    } else if r < -FRAC_PI_2 {
        r = -PI - r;
    }
    let r2 = r * r;
    let mut p = 1.0 / 6_227_020_800.0;
    p = p * r2 - 1.0 / 39_916_800.0;
    p = p * r2 + 1.0 / 362_880.0;
    p = p * r2 - 1.0 / 5040.0;
    p = p * r2 + 1.0 / 120.0;
    p = p * r2 - 1.0 / 6.0;
    p = p * r2 + 1.0;
    (p * r).clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_is_within_1e_6_of_libm_all_around() {
        let mut worst = 0.0f32;
        for i in 0..=4000 {
            let a = -PI + 2.0 * PI * i as f32 / 4000.0;
            for r in [1e-3f32, 1.0, 1e5] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        // Measured 4.8e-7 (two units in the last place near π); held to about twice that.
        assert!(worst < 1e-6, "{worst}");
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert_eq!(atan2(0.0, -1.0), PI);
        assert_eq!(atan2(1.0, 0.0), FRAC_PI_2);
    }

    #[test]
    fn sin_is_within_1e_6_of_libm_up_to_a_thousand() {
        let mut worst = 0.0f32;
        for i in -100_000..=100_000 {
            let x = i as f32 * 0.01;
            worst = worst.max((sin(x) - x.sin()).abs());
        }
        assert!(worst < 1e-6, "{worst}");
    }

    #[test]
    fn sin_never_passes_one_in_magnitude() {
        // Every f32 within 1e-3 of ±π/2 and of the marble's 3π/2 turn, and a sweep of a
        // thousand turns: the unclamped series passed ±1 by an ulp at some of them.
        let centres = [FRAC_PI_2, -FRAC_PI_2, 3.0 * FRAC_PI_2, 101.0 * FRAC_PI_2];
        let mut worst = 0.0f32;
        for c in centres {
            let mut x = c - 1e-3;
            while x < c + 1e-3 {
                worst = worst.max(sin(x).abs());
                x = x.next_up();
            }
        }
        for i in 0..2_000_000 {
            worst = worst.max(sin(i as f32 * 0.003_141_6).abs());
        }
        assert!(worst <= 1.0, "{worst}");
    }
}
