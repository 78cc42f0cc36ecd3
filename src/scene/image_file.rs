//! Image files decoded for image textures: PNG, JPEG, OpenEXR, Radiance HDR (and the PNM
//! family) through the `image` crate, within `limits`' bounds. Integer images (8 or 16 bits a
//! channel) are taken as sRGB-encoded and decoded to linear; float images (EXR, HDR) are linear
//! already. Alpha is dropped: a texel is (r, g, b, 1).

use super::limits::{MAX_IMAGE_SIDE, MAX_TEXEL_BYTES};
use super::Image;
use image::{DynamicImage, ImageReader, Limits};
use std::io::Cursor;

/// The sRGB transfer function's inverse (IEC 61966-2-1), in f64 then rounded once.
pub fn srgb_to_linear(c: f64) -> f32 {
    let linear = if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    };
    linear as f32
}

/// Decodes `bytes`, the file `name`, to linear texels, or says why it cannot.
pub fn decode_image(name: &str, bytes: &[u8]) -> Result<Image, String> {
    let mut reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    if reader.format().is_none() {
        return Err("not an image format this build reads (PNG, JPEG, EXR, HDR, PNM)".into());
    }
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(MAX_TEXEL_BYTES);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|e| e.to_string())?;
    let (width, height) = (decoded.width(), decoded.height());
    if width == 0 || height == 0 {
        return Err("the image has no texels".into());
    }
    let texels = linear_texels(decoded);
    Ok(Image {
        name: name.to_string(),
        width,
        height,
        texels,
    })
}

/// The texels of `image` as linear (r, g, b, 1), row 0 at the top.
fn linear_texels(image: DynamicImage) -> Vec<[f32; 4]> {
    let float = matches!(
        image,
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_)
    );
    if float {
        return image
            .into_rgb32f()
            .pixels()
            .map(|p| [p[0], p[1], p[2], 1.0])
            .collect();
    }
    let wide = matches!(
        image,
        DynamicImage::ImageLuma16(_)
            | DynamicImage::ImageLumaA16(_)
            | DynamicImage::ImageRgb16(_)
            | DynamicImage::ImageRgba16(_)
    );
    if wide {
        let table: Vec<f32> = (0..=u16::MAX)
            .map(|v| srgb_to_linear(f64::from(v) / 65535.0))
            .collect();
        return image
            .into_rgb16()
            .pixels()
            .map(|p| {
                [
                    table[p[0] as usize],
                    table[p[1] as usize],
                    table[p[2] as usize],
                    1.0,
                ]
            })
            .collect();
    }
    let table: Vec<f32> = (0..=255u8)
        .map(|v| srgb_to_linear(f64::from(v) / 255.0))
        .collect();
    image
        .into_rgb8()
        .pixels()
        .map(|p| {
            [
                table[p[0] as usize],
                table[p[1] as usize],
                table[p[2] as usize],
                1.0,
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageFormat, Rgb, RgbImage};

    fn png(img: &RgbImage) -> Vec<u8> {
        let mut out = Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Png).unwrap();
        out.into_inner()
    }

    #[test]
    fn an_8_bit_png_is_decoded_from_srgb_to_linear() {
        let img = RgbImage::from_fn(2, 1, |x, _| {
            if x == 0 {
                Rgb([0, 128, 255])
            } else {
                Rgb([10, 0, 0])
            }
        });
        let decoded = decode_image("t.png", &png(&img)).unwrap();
        assert_eq!((decoded.width, decoded.height), (2, 1));
        let t = decoded.texels[0];
        assert_eq!((t[0], t[2], t[3]), (0.0, 1.0, 1.0));
        // sRGB 128/255 is 0.2158605 linear (IEC 61966-2-1).
        assert!((t[1] - 0.215_860_5).abs() < 1e-6, "{}", t[1]);
        // Below the linear segment's end: 10/255 / 12.92.
        assert!((decoded.texels[1][0] - 10.0 / 255.0 / 12.92).abs() < 1e-8);
    }

    #[test]
    fn float_images_stay_linear_and_jpeg_and_hdr_decode() {
        let hdr = image::Rgb32FImage::from_fn(3, 2, |x, y| Rgb([x as f32 * 2.0, y as f32, 0.5]));
        let mut out = Cursor::new(Vec::new());
        DynamicImage::ImageRgb32F(hdr.clone())
            .write_to(&mut out, ImageFormat::OpenExr)
            .unwrap();
        let decoded = decode_image("t.exr", out.get_ref()).unwrap();
        assert_eq!(decoded.texels[5], [4.0, 1.0, 0.5, 1.0]);
        let mut out = Cursor::new(Vec::new());
        DynamicImage::ImageRgb32F(hdr)
            .write_to(&mut out, ImageFormat::Hdr)
            .unwrap();
        let decoded = decode_image("t.hdr", out.get_ref()).unwrap();
        // RGBE keeps 8 bits of mantissa: 4.0 and 0.5 are exact.
        assert_eq!(decoded.texels[5], [4.0, 1.0, 0.5, 1.0]);
        let img = RgbImage::from_pixel(8, 8, Rgb([255, 255, 255]));
        let mut out = Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Jpeg).unwrap();
        let decoded = decode_image("t.jpg", out.get_ref()).unwrap();
        assert!(
            decoded.texels.iter().all(|t| t[0] > 0.98),
            "white stays white"
        );
    }

    #[test]
    fn broken_and_unknown_files_are_errors_not_panics() {
        let mut bytes = png(&RgbImage::new(4, 4));
        bytes.truncate(bytes.len() / 2);
        assert!(decode_image("t.png", &bytes).is_err());
        let err = decode_image("t.txt", b"hello, not an image").unwrap_err();
        assert!(err.contains("not an image format"), "{err}");
    }
}
