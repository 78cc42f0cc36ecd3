//! Denoising of a finished image with Intel Open Image Denoise (OIDN), behind the cargo feature
//! `denoise` (off by default): OIDN's `RT` filter on HDR colour, guided by the albedo and normal
//! feature buffers, which OIDN's own filters clean first (its recommended `cleanAux`
//! prefiltering), on the CPU device. The radiance the camera rays bring straight from lights
//! and the background is noise-free but for coverage: given, it is taken out before filtering
//! and added back after, so that lights and sky keep their exact values and their energy
//! (the network, trained on ordinary surfaces, shifts very bright small areas by several
//! percent).
//!
//! It works on plain f32 images (mean radiance, mean albedo, mean normal), never on a film's
//! sums: a preview denoises the image it displays, while shards merge the untouched sums.
//! Without the feature `Denoiser::new` is an error saying how to get one, so that callers have
//! one code path and can ask for the denoiser before any rendering.

#[cfg(feature = "denoise")]
mod device;
#[cfg(feature = "denoise")]
pub mod library;

use crate::film::features::FeatureImages;
use thiserror::Error;

/// How to get a build that denoises, for the messages below.
pub const HOW_TO_GET: &str = "install Open Image Denoise with `eval \"$(tools/install-oidn)\"` \
     and build with `cargo build --release --features denoise` (README, \"Denoising\")";

/// Why an image could not be denoised.
#[derive(Debug, Error, PartialEq)]
pub enum DenoiseError {
    /// This binary was built without the `denoise` feature.
    #[error("denoise: this build has no denoiser (the `denoise` feature is off): {HOW_TO_GET}")]
    NotBuilt,
    /// Open Image Denoise is linked but its CPU device could not be created: a library or
    /// device module missing at run time, or a processor it does not support.
    #[error(
        "denoise: Open Image Denoise could not start its CPU device ({message}): {HOW_TO_GET}"
    )]
    Unavailable { message: String },
    /// The images handed over do not all hold `width × height` pixels.
    #[error("denoise: {name} has {found} pixels where a {width}x{height} image has {expected}")]
    Size {
        name: &'static str,
        width: u32,
        height: u32,
        expected: usize,
        found: usize,
    },
    /// OIDN refused or failed a filter.
    #[error("denoise: Open Image Denoise failed: {message}")]
    Failed { message: String },
}

/// OIDN's trade of quality for speed: `High` for a final image, `Balanced` or `Fast` for an
/// interactive preview (OIDN: at most about 2× faster on a CPU, with some loss of detail).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Quality {
    #[default]
    High,
    Balanced,
    Fast,
}

/// What the denoiser reads: mean radiance per pixel and the feature buffers of the same pixels,
/// row-major from the top-left.
#[derive(Debug, Clone, Copy)]
pub struct Input<'a> {
    pub width: u32,
    pub height: u32,
    /// Linear HDR radiance (any non-negative value).
    pub color: &'a [[f32; 3]],
    /// Albedo of the first non-specular surface, each channel in [0, 1].
    pub albedo: &'a [[f32; 3]],
    /// Shading normal (world space), each component in [-1, 1], of any length up to 1.
    pub normal: &'a [[f32; 3]],
    /// The part of `color` emitted straight towards the camera (no bounce), left as it is.
    pub emission: Option<&'a [[f32; 3]]>,
    /// How hard the filters work.
    pub quality: Quality,
}

impl<'a> Input<'a> {
    /// The input for the mean radiance `color` of an image whose feature buffers' means are
    /// `features` (what a finished render, or a preview's displayed image, holds).
    pub fn new(color: &'a [[f32; 3]], features: &'a FeatureImages) -> Input<'a> {
        Input {
            width: features.width,
            height: features.height,
            color,
            albedo: &features.albedo,
            normal: &features.normal,
            emission: Some(&features.emission),
            quality: Quality::High,
        }
    }

    /// The pixel count, once every image is checked to hold it.
    fn pixels(&self) -> Result<usize, DenoiseError> {
        let expected = self.width as usize * self.height as usize;
        for (name, image) in [
            ("the colour image", self.color),
            ("the albedo image", self.albedo),
            ("the normal image", self.normal),
            ("the emission image", self.emission.unwrap_or(self.color)),
        ] {
            if image.len() != expected {
                return Err(DenoiseError::Size {
                    name,
                    width: self.width,
                    height: self.height,
                    expected,
                    found: image.len(),
                });
            }
        }
        Ok(expected)
    }
}

/// The images as OIDN requires them: colour (less the emission) finite and not negative, albedo
/// in [0, 1], normal in [-1, 1]. A value outside (NaN included) is brought to the nearest
/// allowed one (NaN to 0).
fn sanitised(input: &Input<'_>) -> [Vec<[f32; 3]>; 3] {
    let finite = |c: f32| if c.is_nan() { 0.0 } else { c };
    let clamp = |lo: f32, hi: f32| move |p: &[f32; 3]| p.map(|c| finite(c).clamp(lo, hi));
    let scattered = |(i, p): (usize, &[f32; 3])| {
        let e = input.emission.map_or([0.0; 3], |e| e[i]);
        [0, 1, 2].map(|c| (finite(p[c]) - finite(e[c])).clamp(0.0, f32::MAX))
    };
    [
        input.color.iter().enumerate().map(scattered).collect(),
        input.albedo.iter().map(clamp(0.0, 1.0)).collect(),
        input.normal.iter().map(clamp(-1.0, 1.0)).collect(),
    ]
}

/// A denoiser on OIDN's CPU device. Creating one loads the library's CPU device, so a missing
/// library or device module is found before any rendering starts. Without the `denoise` feature
/// none can be made.
pub struct Denoiser {
    #[cfg(feature = "denoise")]
    device: device::Cpu,
    #[cfg(not(feature = "denoise"))]
    never: std::convert::Infallible,
}

impl Denoiser {
    /// Opens OIDN's CPU device; `NotBuilt` without the `denoise` feature.
    pub fn new() -> Result<Denoiser, DenoiseError> {
        #[cfg(feature = "denoise")]
        return Ok(Denoiser {
            device: device::Cpu::open()?,
        });
        #[cfg(not(feature = "denoise"))]
        Err(DenoiseError::NotBuilt)
    }

    /// The denoised colour of `input`, row-major from the top-left: the albedo and normal
    /// images are prefiltered by OIDN, then the colour is filtered with both as clean guides.
    pub fn denoise(&self, input: &Input<'_>) -> Result<Vec<[f32; 3]>, DenoiseError> {
        input.pixels()?;
        let images = sanitised(input);
        if images[0].is_empty() {
            return Ok(Vec::new());
        }
        let size = (input.width as usize, input.height as usize);
        let mut out = self.run(images, size, input.quality)?;
        if let Some(emission) = input.emission {
            for (p, e) in out.iter_mut().zip(emission) {
                for c in 0..3 {
                    p[c] += if e[c].is_nan() { 0.0 } else { e[c].max(0.0) };
                }
            }
        }
        Ok(out)
    }

    /// Prefilters albedo and normal, then filters the colour: `images` are colour, albedo,
    /// normal, each of `size` pixels.
    #[cfg(feature = "denoise")]
    fn run(
        &self,
        images: [Vec<[f32; 3]>; 3],
        size: (usize, usize),
        quality: Quality,
    ) -> Result<Vec<[f32; 3]>, DenoiseError> {
        let [color, mut albedo, mut normal] = images;
        let cpu = &self.device;
        cpu.prefilter(device::Aux::Albedo, &mut albedo, size, quality)?;
        cpu.prefilter(device::Aux::Normal, &mut normal, size, quality)?;
        let mut out = vec![[0.0f32; 3]; color.len()];
        cpu.filter(&color, &albedo, &normal, &mut out, size, quality)?;
        // OIDN's HDR output may dip a hair below zero next to black.
        for p in &mut out {
            *p = p.map(|c| if c.is_nan() { 0.0 } else { c.max(0.0) });
        }
        Ok(out)
    }

    #[cfg(not(feature = "denoise"))]
    fn run(
        &self,
        _: [Vec<[f32; 3]>; 3],
        _: (usize, usize),
        _: Quality,
    ) -> Result<Vec<[f32; 3]>, DenoiseError> {
        match self.never {}
    }
}

#[cfg(test)]
mod tests;
