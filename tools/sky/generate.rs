//! The generated sky of `scenes/sky.cfg`: an equirectangular map (Mitsuba's mapping, as the
//! environment light reads it) of a blue sky brightening toward the horizon, a darker ground,
//! and a small bright sun, written as Radiance HDR. Shared by `cargo run --example sky` and the
//! tests through `#[path]`.
#![allow(dead_code)]

use std::f64::consts::PI;

/// The sun's direction (unit, world space, +Y up) and its angular radius in radians.
pub const SUN: ([f64; 3], f64) = ([0.55, 0.57, -0.61], 0.06);

/// The sun's radiance, per channel.
pub const SUN_RADIANCE: [f32; 3] = [60.0, 55.0, 45.0];

/// The unit direction of texel (x, y)'s centre in a `w × h` map.
pub fn texel_direction(x: u32, y: u32, w: u32, h: u32) -> [f64; 3] {
    let theta = PI * (f64::from(y) + 0.5) / f64::from(h);
    let phi = 2.0 * PI * (f64::from(x) + 0.5) / f64::from(w);
    [
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    ]
}

/// The sky's radiance toward the unit direction `d`.
pub fn radiance(d: [f64; 3]) -> [f32; 3] {
    let (sun, radius) = SUN;
    let cos_sun = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
    let norm = (sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]).sqrt();
    if cos_sun / norm > radius.cos() {
        return SUN_RADIANCE;
    }
    let up = d[1];
    if up < 0.0 {
        // The ground: a dim brown, a little lighter near the horizon.
        let k = 0.25 + 0.15 * (1.0 + up);
        return [(0.5 * k) as f32, (0.4 * k) as f32, (0.3 * k) as f32];
    }
    // The sky: from a pale horizon to a deep blue zenith.
    let t = up.powf(0.6);
    let mix = |a: f64, b: f64| (a + (b - a) * t) as f32;
    [mix(1.1, 0.25), mix(1.15, 0.45), mix(1.3, 1.1)]
}

/// The sky as `w × h` texels, row-major, row 0 at the top.
pub fn sky(w: u32, h: u32) -> Vec<[f32; 3]> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| radiance(texel_direction(x, y, w, h))))
        .collect()
}

/// The sky as a Radiance HDR file.
pub fn sky_hdr(w: u32, h: u32) -> Vec<u8> {
    let pixels: Vec<image::Rgb<f32>> = sky(w, h).into_iter().map(image::Rgb).collect();
    let mut bytes = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut bytes)
        .encode(&pixels, w as usize, h as usize)
        .expect("encoding into memory does not fail");
    bytes
}

/// The size of `scenes/sky.hdr`.
pub const SKY_SIZE: (u32, u32) = (128, 64);
