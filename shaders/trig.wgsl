// The angles texture coordinates need, in f32 sums and products: the twin of src/cpu/trig.rs
// (the platform's atan2 and sin differ between the twins by a few units in the last place).

const FRAC_PI_2: f32 = 1.57079632679489661923;

// atan(x) for |x| <= 1: Abramowitz and Stegun 4.4.49.
fn atan_unit(x: f32) -> f32 {
    let x2 = x * x;
    var p = -0.004054058;
    p = p * x2 + 0.02186123;
    p = p * x2 - 0.055909886;
    p = p * x2 + 0.09642004;
    p = p * x2 - 0.13908533;
    p = p * x2 + 0.19946536;
    p = p * x2 - 0.33329856;
    p = p * x2 + 0.99999933;
    return p * x;
}

// The angle of (x, y) in (-pi, pi]; 0 at the origin.
fn atan2_poly(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    var a: f32;
    if ay <= ax {
        a = atan_unit(ay / ax);
    } else {
        a = FRAC_PI_2 - atan_unit(ax / ay);
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 {
        return -a;
    }
    return a;
}

// sin(x): whole turns removed (Cody and Waite), folded into [-pi/2, pi/2], Taylor to x^13,
// clamped to [-1, 1] (the rounding of the series passes +-1 by an ulp near +-pi/2).
fn sin_poly(x: f32) -> f32 {
    let turn_hi = 6.28125;
    let turn_lo = 0.0019353072;
    let k = floor(x * 0.15915494 + 0.5);
    var r = (x - k * turn_hi) - k * turn_lo;
    if r > FRAC_PI_2 {
        r = PI - r;
    } else if r < -FRAC_PI_2 {
        r = -PI - r;
    }
    let r2 = r * r;
    var p = 1.0 / 6227020800.0;
    p = p * r2 - 1.0 / 39916800.0;
    p = p * r2 + 1.0 / 362880.0;
    p = p * r2 - 1.0 / 5040.0;
    p = p * r2 + 1.0 / 120.0;
    p = p * r2 - 1.0 / 6.0;
    p = p * r2 + 1.0;
    return clamp(p * r, -1.0, 1.0);
}
