//! The `environment` light of the `lights` section: `file` (an equirectangular image read
//! through the scene's resolver, relative to the scene file that names it), `rotate` (degrees
//! about +Y, default 0) and `intensity` (a number or an RGB triple, default 1).
//!
//! The image is decoded here (`image`: Radiance HDR, OpenEXR, PNG, PNM), bounded in size before
//! it is decoded; integer images are sRGB-encoded and decoded to linear, float images are
//! linear radiance already. A texel that is negative or not finite is an error at `file`.

use super::color;
use super::diags::Diags;
use super::group::Group;
use super::values;
use super::ModelFiles;
use crate::config::{Diagnostic, Span, Value};
use crate::scene::{
    Environment, EnvironmentImage, MAX_ENVIRONMENT_BYTES, MAX_ENVIRONMENT_HEIGHT,
    MAX_ENVIRONMENT_WIDTH,
};
use glam::Vec3;
use image::{DynamicImage, ImageReader};
use std::io::Cursor;
use std::sync::Arc;

/// Reads the `environment` group, or records why not.
pub fn environment(v: &Value, d: &mut Diags, files: ModelFiles) -> Option<Environment> {
    let errors_before = d.error_count();
    let mut g = Group::of(v, "`environment` light", d)?;
    let file = g.req("file", d, |v, d| {
        values::name(v, d, "file").map(|f| (f, v.span))
    });
    let rotate = g.opt("rotate", d, values::float).unwrap_or(0.0);
    let intensity = g
        .opt("intensity", d, |v, d| color::quantity(v, d, "intensity"))
        .unwrap_or(Vec3::ONE);
    g.finish(d);
    let (file, span) = file?;
    if d.error_count() > errors_before {
        return None;
    }
    let scene_file = d.file_of(span);
    let read = files
        .resolver
        .load_bytes(&file, Some(&scene_file), MAX_ENVIRONMENT_BYTES);
    let result = read.and_then(|(name, bytes)| decode(&bytes).map(|image| (name, image)));
    match result {
        Ok((name, image)) => Some(Environment {
            file: name,
            image: Arc::new(image),
            rotate_degrees: rotate,
            intensity,
        }),
        Err(reason) => {
            cannot_load(&file, span, reason, d);
            None
        }
    }
}

fn cannot_load(file: &str, span: Span, reason: String, d: &mut Diags) {
    d.push_error(
        Diagnostic::error(span, format!("cannot load the environment image `{file}`"))
            .with_label("this image file".to_string())
            .with_note(reason),
    );
}

/// The image in `bytes` as linear radiance, or why it is not one: an unknown or broken file,
/// one larger than the limits, a texel negative or not finite.
pub fn decode(bytes: &[u8]) -> Result<EnvironmentImage, String> {
    let reader = || {
        ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| e.to_string())
    };
    let (width, height) = reader()?.into_dimensions().map_err(|e| e.to_string())?;
    if width == 0 || height == 0 || width > MAX_ENVIRONMENT_WIDTH || height > MAX_ENVIRONMENT_HEIGHT
    {
        return Err(format!(
            "the image is {width}x{height} texels; an environment image is at least 1x1 and at \
             most {MAX_ENVIRONMENT_WIDTH}x{MAX_ENVIRONMENT_HEIGHT}"
        ));
    }
    let mut reader = reader()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_ENVIRONMENT_WIDTH);
    limits.max_image_height = Some(MAX_ENVIRONMENT_HEIGHT);
    limits.max_alloc = Some(1 << 30);
    reader.limits(limits);
    let image = reader.decode().map_err(|e| e.to_string())?;
    let texels = linear_texels(&image);
    if let Some(i) = texels
        .iter()
        .position(|t| !t.is_finite() || t.min_element() < 0.0)
    {
        let (x, y) = (i as u32 % width, i as u32 / width);
        let t = texels[i];
        return Err(format!(
            "texel ({x}, {y}) (column, row from the top) is ({}, {}, {}): radiance must be \
             finite and not negative",
            t.x, t.y, t.z
        ));
    }
    Ok(EnvironmentImage {
        width,
        height,
        texels,
    })
}

/// The texels of `image` as linear RGB: float images as they are, integer ones (8 or 16 bits)
/// decoded from sRGB. Alpha is ignored; grey becomes three equal channels.
fn linear_texels(image: &DynamicImage) -> Vec<Vec3> {
    match image {
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => image
            .to_rgb32f()
            .pixels()
            .map(|p| Vec3::from_array(p.0))
            .collect(),
        _ => image
            .to_rgb16()
            .pixels()
            .map(|p| Vec3::from_array(p.0.map(|c| srgb_to_linear(f64::from(c) / 65535.0))))
            .collect(),
    }
}

/// The sRGB transfer function's inverse (IEC 61966-2-1).
pub fn srgb_to_linear(c: f64) -> f32 {
    let linear = if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    };
    linear as f32
}
