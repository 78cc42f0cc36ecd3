//! The denoiser's checks on synthetic images; the proof on rendered scenes is in
//! `tests/denoise.rs`.

use super::*;

/// A 1×1 image of three distinct pixels' worth of lengths, for the size checks.
fn input<'a>(w: u32, h: u32, c: &'a [[f32; 3]], a: &'a [[f32; 3]], n: &'a [[f32; 3]]) -> Input<'a> {
    Input {
        width: w,
        height: h,
        color: c,
        albedo: a,
        normal: n,
        emission: None,
        quality: Quality::High,
    }
}

#[test]
fn every_image_must_hold_width_times_height_pixels() {
    let four = [[0.5f32; 3]; 4];
    let three = [[0.5f32; 3]; 3];
    assert_eq!(input(2, 2, &four, &four, &four).pixels(), Ok(4));
    let err = input(2, 2, &four, &four, &three).pixels().unwrap_err();
    assert_eq!(
        err.to_string(),
        "denoise: the normal image has 3 pixels where a 2x2 image has 4"
    );
    let err = input(2, 2, &three, &four, &four).pixels().unwrap_err();
    assert!(
        matches!(
            err,
            DenoiseError::Size {
                name: "the colour image",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn values_outside_oidns_ranges_are_brought_inside() {
    let c = [[f32::NAN, -1.0, 7.5]];
    let a = [[1.5, -0.25, f32::NAN]];
    let n = [[-2.0, 0.5, f32::INFINITY]];
    let [c, a, n] = sanitised(&input(1, 1, &c, &a, &n));
    assert_eq!(c, vec![[0.0, 0.0, 7.5]]);
    // The emission is taken out of the colour, never below zero.
    let (colour, emission) = ([[2.0, 1.0, 5.0]], [[0.5, 3.0, f32::NAN]]);
    let with = Input {
        emission: Some(&emission),
        ..input(1, 1, &colour, &colour, &colour)
    };
    assert_eq!(sanitised(&with)[0], vec![[1.5, 0.0, 5.0]]);
    assert_eq!(a, vec![[1.0, 0.0, 0.0]]);
    assert_eq!(n, vec![[-1.0, 0.5, 1.0]]);
}

#[test]
fn the_error_without_a_denoiser_says_how_to_get_one() {
    let message = DenoiseError::NotBuilt.to_string();
    assert!(message.contains("tools/install-oidn"), "{message}");
    assert!(message.contains("--features denoise"), "{message}");
    let message = DenoiseError::Unavailable {
        message: "unsupported hardware".into(),
    }
    .to_string();
    assert!(message.contains("unsupported hardware") && message.contains("tools/install-oidn"));
}

#[cfg(not(feature = "denoise"))]
#[test]
fn a_build_without_the_feature_has_no_denoiser() {
    assert_eq!(Denoiser::new().err(), Some(DenoiseError::NotBuilt));
}

#[cfg(feature = "denoise")]
mod with_oidn {
    use super::*;
    use crate::cpu::rng::{pcg, unit_float};

    const W: u32 = 64;
    const H: u32 = 64;

    /// A uniform number in [0, 1) for pixel `i`, stream `s`.
    fn noise(i: usize, s: u32) -> f32 {
        unit_float(pcg(pcg(i as u32).wrapping_add(s)))
    }

    /// A scene-like truth: a left half of albedo 0.8 and a right half of 0.2 (a sharp edge at
    /// x = 32) under light that falls off smoothly from top to bottom, facing +z.
    type Image = Vec<[f32; 3]>;

    fn truth() -> (Image, Image, Image) {
        let mut color = Vec::new();
        let mut albedo = Vec::new();
        for y in 0..H {
            for x in 0..W {
                let a = if x < W / 2 { 0.8 } else { 0.2 };
                let light = 2.0 - y as f32 / H as f32;
                albedo.push([a, a, a]);
                color.push([a * light, a * light * 0.9, a * light * 0.8]);
            }
        }
        let normal = vec![[0.0, 0.0, 1.0]; color.len()];
        (color, albedo, normal)
    }

    /// Monte Carlo-like noise: each pixel the mean of 4 exponentially distributed samples of
    /// its true value (a relative standard deviation of 1/2).
    fn noisy(truth: &[[f32; 3]]) -> Vec<[f32; 3]> {
        truth
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let k: f32 = (0..4).map(|s| -(1.0 - noise(i, s)).ln()).sum::<f32>() / 4.0;
                p.map(|c| c * k)
            })
            .collect()
    }

    fn mse(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
        let sum: f64 = a
            .iter()
            .zip(b)
            .flat_map(|(p, q)| (0..3).map(move |c| (p[c] as f64 - q[c] as f64).powi(2)))
            .sum();
        sum / (3 * a.len()) as f64
    }

    fn mean(a: &[[f32; 3]]) -> f64 {
        a.iter().flatten().map(|&c| c as f64).sum::<f64>() / (3 * a.len()) as f64
    }

    #[test]
    fn noise_goes_energy_and_edges_stay() {
        let (clean, albedo, normal) = truth();
        let color = noisy(&clean);
        let denoiser = Denoiser::new().expect("the denoise feature's library is installed");
        let out = denoiser
            .denoise(&input(W, H, &color, &albedo, &normal))
            .unwrap();
        let (before, after) = (mse(&color, &clean), mse(&out, &clean));
        assert!(after * 20.0 < before, "MSE {before} -> {after}");
        // No energy lost: the mean stays the noisy image's (itself within its own noise of the
        // truth's).
        let drift = (mean(&out) / mean(&color) - 1.0).abs();
        assert!(drift < 0.01, "mean off by {drift}");
        // The albedo edge survives: the columns either side of it keep their contrast of 4 (the
        // albedos' 0.8 / 0.2), where even a 3-pixel blur would leave (0.8 + 0.8 + 0.2) / (0.8 +
        // 0.2 + 0.2) = 1.5. Each column's mean is itself noisy (256 samples, 6%).
        let column = |img: &[[f32; 3]], x: u32| {
            (0..H)
                .map(|y| img[(y * W + x) as usize][0] as f64)
                .sum::<f64>()
                / H as f64
        };
        let contrast = column(&out, 31) / column(&out, 32);
        assert!((contrast / 4.0 - 1.0).abs() < 0.15, "contrast {contrast}");
    }

    #[test]
    fn the_fast_quality_denoises_too() {
        let (clean, albedo, normal) = truth();
        let color = noisy(&clean);
        let fast = Input {
            quality: Quality::Fast,
            ..input(W, H, &color, &albedo, &normal)
        };
        let out = Denoiser::new().unwrap().denoise(&fast).unwrap();
        let (before, after) = (mse(&color, &clean), mse(&out, &clean));
        assert!(after * 20.0 < before, "MSE {before} -> {after}");
    }

    #[test]
    fn prefiltering_cleans_a_noisy_albedo() {
        let (_, clean, _) = truth();
        // Albedo averaged over few samples of two surfaces is noisy too.
        let mut albedo: Vec<[f32; 3]> = clean
            .iter()
            .enumerate()
            .map(|(i, p)| p.map(|c| (c + 0.3 * (noise(i, 9) - 0.5)).clamp(0.0, 1.0)))
            .collect();
        let before = mse(&albedo, &clean);
        let cpu = device::Cpu::open().unwrap();
        let size = (W as usize, H as usize);
        cpu.prefilter(device::Aux::Albedo, &mut albedo, size, Quality::High)
            .unwrap();
        let after = mse(&albedo, &clean);
        assert!(after * 5.0 < before, "albedo MSE {before} -> {after}");
    }

    #[test]
    fn an_empty_image_is_returned_as_it_is() {
        let denoiser = Denoiser::new().unwrap();
        assert_eq!(denoiser.denoise(&input(0, 0, &[], &[], &[])), Ok(vec![]));
    }
}
