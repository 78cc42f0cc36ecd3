//! Image files: the output format chosen by the file's extension, and an atomic write (a
//! temporary file in the same directory, renamed over the target), so that no half-written image
//! ever exists under the target's name. It knows nothing of rendering.
//!
//! - `.png`: 8-bit sRGB, tone mapped by `tonemap` (a clamp);
//! - `.ppm`: binary P6, 8-bit sRGB, the same bytes as the PNG (the books' format);
//! - `.exr`: linear f32 RGB, the untouched mean radiance, and any further layers (feature
//!   buffers) as named channels (`layers`).

use super::layers::{encode_exr, Layer, Values};
use super::tonemap::to_srgb8_image;
use super::Film;
use image::codecs::{
    png::PngEncoder,
    pnm::{PnmEncoder, PnmSubtype, SampleEncoding},
};
use image::{ExtendedColorType, ImageEncoder};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// An image file format, named by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    Png,
    Ppm,
    Exr,
}

/// Why an image could not be written.
#[derive(Debug, Error)]
pub enum FilmError {
    /// The output's extension names no format this renderer writes.
    #[error("film: {path}: unknown image extension (expected .png, .ppm or .exr)")]
    UnknownExtension { path: PathBuf },
    /// The temporary file could not be created, written or renamed onto the output.
    #[error("film: {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The encoder refused the image.
    #[error("film: {path}: {source}")]
    Encode {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },
}

impl OutputFormat {
    /// The format named by `path`'s extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<OutputFormat, FilmError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(OutputFormat::Png),
            Some("ppm") => Ok(OutputFormat::Ppm),
            Some("exr") => Ok(OutputFormat::Exr),
            _ => Err(FilmError::UnknownExtension {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// Writes the mean radiance of `film` to `path`, in the format its extension names.
///
/// The image goes to a temporary file beside `path` that is renamed onto it only once complete;
/// on any error the temporary file is removed and `path` is left as it was.
pub fn write_image(film: &Film, path: &Path) -> Result<(), FilmError> {
    let mean = film.mean();
    let colour = [Layer {
        name: "",
        values: Values::Three(["R", "G", "B"], &mean),
    }];
    write_layers(&colour, film.width, film.height, path)
}

/// Writes a `width × height` image to `path` as `write_image` does: `layers[0]` is the colour
/// (linear radiance, three channels); an EXR holds the further layers too, as named channels,
/// which the 8-bit formats cannot.
pub fn write_layers(
    layers: &[Layer<'_>],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), FilmError> {
    let format = OutputFormat::from_path(path)?;
    let io = |source| FilmError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let prefix = format!(".{}.", name.as_deref().unwrap_or("image"));
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // A temporary file is private (0600) by default; the image should get the permissions of
    // any file the user creates (0666 less the umask).
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let temp = builder.tempfile_in(dir).map_err(io)?;
    {
        let mut writer = BufWriter::new(temp.as_file());
        encode(layers, width, height, format, &mut writer).map_err(|source| FilmError::Encode {
            path: path.to_path_buf(),
            source,
        })?;
        writer.flush().map_err(io)?;
    }
    temp.as_file().sync_all().map_err(io)?;
    temp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// Encodes `layers` (the first one the colour) as `format` into `writer`.
fn encode<W: Write + std::io::Seek>(
    layers: &[Layer<'_>],
    w: u32,
    h: u32,
    format: OutputFormat,
    writer: W,
) -> image::ImageResult<()> {
    let colour: &[[f32; 3]] = match layers.first().map(|l| l.values) {
        Some(Values::Three(_, pixels)) => pixels,
        _ => &[],
    };
    match format {
        OutputFormat::Png => PngEncoder::new(writer).write_image(
            &to_srgb8_image(colour),
            w,
            h,
            ExtendedColorType::Rgb8,
        ),
        OutputFormat::Ppm => PnmEncoder::new(writer)
            .with_subtype(PnmSubtype::Pixmap(SampleEncoding::Binary))
            .write_image(&to_srgb8_image(colour), w, h, ExtendedColorType::Rgb8),
        OutputFormat::Exr => encode_exr(w, h, layers, writer).map_err(|reason| {
            image::ImageError::Encoding(image::error::EncodingError::new(
                image::error::ImageFormatHint::Exact(image::ImageFormat::OpenExr),
                reason,
            ))
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film() -> Film {
        let mut f = Film::new(3, 2);
        f.sum = vec![
            [0.0, 1.0, 2.0],
            [0.5, 0.25, 10.0],
            [0.36, 0.0, 0.002],
            [1.0, 1.0, 1.0],
            [0.0, 0.0, 0.0],
            [4.0, 0.2, 0.6],
        ];
        f.samples = 2;
        f
    }

    #[test]
    fn extensions_choose_formats() {
        assert_eq!(
            OutputFormat::from_path(Path::new("a/b.PNG")).unwrap(),
            OutputFormat::Png
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("x.ppm")).unwrap(),
            OutputFormat::Ppm
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("x.exr")).unwrap(),
            OutputFormat::Exr
        );
        let err = OutputFormat::from_path(Path::new("out.jpg")).unwrap_err();
        assert_eq!(
            err.to_string(),
            "film: out.jpg: unknown image extension (expected .png, .ppm or .exr)"
        );
        assert!(OutputFormat::from_path(Path::new("noext")).is_err());
    }

    #[test]
    fn png_and_ppm_hold_the_tone_mapped_bytes_and_exr_the_radiance() {
        let dir = tempfile::tempdir().unwrap();
        let f = film();
        let expected_srgb = to_srgb8_image(&f.mean());
        for name in ["o.png", "o.ppm"] {
            let path = dir.path().join(name);
            write_image(&f, &path).unwrap();
            let back = image::open(&path).unwrap().to_rgb8();
            assert_eq!(back.dimensions(), (3, 2));
            assert_eq!(back.into_raw(), expected_srgb, "{name}");
        }
        let ppm = std::fs::read(dir.path().join("o.ppm")).unwrap();
        assert!(ppm.starts_with(b"P6"), "binary pixmap");
        let path = dir.path().join("o.exr");
        write_image(&f, &path).unwrap();
        let back = image::open(&path).unwrap().to_rgb32f();
        let mean: Vec<f32> = f.mean().into_iter().flatten().collect();
        assert_eq!(back.into_raw(), mean);
    }

    #[test]
    fn a_failed_write_names_the_path_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("o.png");
        let err = write_image(&film(), &path).unwrap_err();
        assert!(
            err.to_string()
                .starts_with(&format!("film: {}: ", path.display())),
            "{err}"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn an_existing_file_is_replaced_whole_and_no_temporary_is_left() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("o.png");
        std::fs::write(&path, b"old").unwrap();
        write_image(&film(), &path).unwrap();
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("o.png")]);
        assert!(image::open(&path).is_ok());
    }

    #[test]
    fn an_encoder_error_removes_the_temporary_file() {
        // A zero-sized image is refused by the PNG encoder after the temporary file exists.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("o.png");
        let empty = Film::new(0, 0);
        let result = write_image(&empty, &path);
        assert!(result.is_err(), "a 0×0 PNG should be refused");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
