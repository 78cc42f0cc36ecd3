//! Image files: the output format chosen by the file's extension, a check that a path can be
//! written before any work is spent on it, and an atomic write (a temporary file in the same
//! directory, renamed over the target), so that no half-written image ever exists under the
//! target's name. Pixels are converted one at a time as the encoder asks for them, so writing
//! needs no second copy of the film in f32. It knows nothing of rendering.
//!
//! - `.png`: 8-bit sRGB, tone mapped by `tonemap` (a clamp);
//! - `.ppm`: binary PPM (P6), 8-bit sRGB, the same bytes as the PNG (the books print the ASCII
//!   form, P3, which holds the same numbers as text);
//! - `.exr`: linear f32 RGB, the untouched mean radiance; `write_layers` adds further layers
//!   (feature buffers) as named channels (`layers`).

use super::layers::{encode_exr, Layer, Values};
use super::tonemap::to_srgb8;
use super::Film;
use crate::render::Region;
use image::codecs::{
    png::PngEncoder,
    pnm::{PnmEncoder, PnmSubtype, SampleEncoding},
};
use image::{ExtendedColorType, ImageEncoder};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// An image file format, named by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    Png,
    Ppm,
    Exr,
}

/// Why an image could not be written, or films not merged. Each message names the path once.
#[derive(Debug, Error)]
pub enum FilmError {
    /// The output's extension names no format this renderer writes.
    #[error("film: {path}: unknown image extension (expected .png, .ppm or .exr)")]
    UnknownExtension { path: PathBuf },
    /// The output cannot be written: no such directory, a directory in its place, no
    /// permission, or a failure while writing.
    #[error("film: cannot write {path}: {reason}")]
    NotWritable { path: PathBuf, reason: String },
    /// The encoder refused the image.
    #[error("film: cannot encode {path}: {reason}")]
    Encode { path: PathBuf, reason: String },
    /// A file appeared at the path while a write that must not replace one was under way.
    #[error("film: cannot write {path}: another file took its place while it was written")]
    Taken { path: PathBuf },
    /// A film merged into one whose region does not contain it.
    #[error("film: the region {inner} does not lie within {outer}")]
    NotInside { inner: Region, outer: Region },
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

/// An I/O error as a short reason: the operating system's words without the path a wrapper may
/// add (a temporary file's name means nothing to the user) or the error number.
pub(crate) fn reason(err: &std::io::Error) -> String {
    let inner = err
        .get_ref()
        .and_then(|e| e.source())
        .and_then(|e| e.downcast_ref::<std::io::Error>())
        .unwrap_or(err);
    let text = match inner.kind() {
        std::io::ErrorKind::NotFound => "no such file or directory".to_string(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        _ => inner.to_string(),
    };
    match text.find(" (os error") {
        Some(cut) => text[..cut].to_lowercase(),
        None => text,
    }
}

/// The directory an image at `path` is written in.
fn directory(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// A temporary file beside `path`, named after it, with the permissions of any file the user
/// creates (0666 less the umask; a temporary file is private by default).
fn temporary_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let prefix = format!(".{}.", name.as_deref().unwrap_or("image"));
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    builder.tempfile_in(directory(path))
}

/// Checks, before any rendering, that an image can be written to `path`: a known extension, an
/// existing directory that the user may create files in, and no directory (or unwritable file)
/// in the image's place. Returns the format.
pub fn check_output(path: &Path) -> Result<OutputFormat, FilmError> {
    let format = OutputFormat::from_path(path)?;
    let refuse = |reason: String| FilmError::NotWritable {
        path: path.to_path_buf(),
        reason,
    };
    let dir = directory(path);
    match std::fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => {}
        Ok(_) => return Err(refuse(format!("{} is not a directory", dir.display()))),
        Err(_) => {
            return Err(refuse(format!(
                "the directory {} does not exist",
                dir.display()
            )))
        }
    }
    if let Ok(meta) = std::fs::metadata(path) {
        if meta.is_dir() {
            return Err(refuse("it is a directory".to_string()));
        }
        // Opened for writing without truncation: nothing changes, but the permission shows.
        std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|err| refuse(reason(&err)))?;
    }
    // The write makes a temporary file in the directory: try it now (it is removed at once).
    temporary_beside(path).map_err(|err| refuse(reason(&err)))?;
    Ok(format)
}

/// Whether two paths name one existing file: the same device and inode on Unix (hard links
/// included), the same canonical path elsewhere. (An image must never replace a file a scene
/// was read from.)
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(a_meta), Ok(b_meta)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        a_meta.dev() == b_meta.dev() && a_meta.ino() == b_meta.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (a_meta, b_meta);
        matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
    }
}

/// Writes the mean radiance of `film` to `path`, in the format its extension names.
///
/// The image goes to a temporary file beside `path` that is renamed onto it only once complete;
/// on any error the temporary file is removed and `path` is left as it was.
pub fn write_image(film: &Film, path: &Path) -> Result<(), FilmError> {
    let format = OutputFormat::from_path(path)?;
    write_atomically(path, |writer| encode(film, format, writer))
}

/// Writes a `width × height` image of `layers` to `path` as `write_image` does: `layers[0]` is
/// the colour (linear radiance, three channels: a denoised image, say); an EXR holds the further
/// layers too, as named channels, which the 8-bit formats cannot hold.
pub fn write_layers(
    layers: &[Layer<'_>],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), FilmError> {
    let format = OutputFormat::from_path(path)?;
    let colour: &[[f32; 3]] = match layers.first().map(|l| l.values) {
        Some(Values::Three(_, pixels)) => pixels,
        _ => &[],
    };
    let srgb8 = || -> Vec<u8> { colour.iter().flat_map(|p| p.map(to_srgb8)).collect() };
    write_atomically(path, |writer| {
        let text = |err: image::ImageError| err.to_string();
        match format {
            OutputFormat::Png => PngEncoder::new(writer)
                .write_image(&srgb8(), width, height, ExtendedColorType::Rgb8)
                .map_err(text),
            OutputFormat::Ppm => PnmEncoder::new(writer)
                .with_subtype(PnmSubtype::Pixmap(SampleEncoding::Binary))
                .write_image(&srgb8(), width, height, ExtendedColorType::Rgb8)
                .map_err(text),
            OutputFormat::Exr => encode_exr(width, height, layers, writer),
        }
    })
}

/// Writes what `encode` writes to a temporary file beside `path`, renamed onto it only once
/// complete; on any error the temporary file is removed and `path` is left as it was.
fn write_atomically(
    path: &Path,
    encode: impl FnOnce(&mut BufWriter<&std::fs::File>) -> Result<(), String>,
) -> Result<(), FilmError> {
    write_atomically_with(path, true, encode)
}

/// `write_atomically`, or with `replace` false, a write that fails (`FilmError::Taken`, nothing
/// written) when a file exists at `path` by the time the write is complete.
pub(crate) fn write_atomically_with(
    path: &Path,
    replace: bool,
    encode: impl FnOnce(&mut BufWriter<&std::fs::File>) -> Result<(), String>,
) -> Result<(), FilmError> {
    let io = |err: std::io::Error| FilmError::NotWritable {
        path: path.to_path_buf(),
        reason: reason(&err),
    };
    let temp = temporary_beside(path).map_err(io)?;
    {
        let mut writer = BufWriter::new(temp.as_file());
        encode(&mut writer).map_err(|reason| FilmError::Encode {
            path: path.to_path_buf(),
            reason,
        })?;
        writer.flush().map_err(io)?;
    }
    temp.as_file().sync_all().map_err(io)?;
    if replace {
        temp.persist(path).map_err(|e| io(e.error))?;
    } else {
        temp.persist_noclobber(path)
            .map_err(|e| match e.error.kind() {
                std::io::ErrorKind::AlreadyExists => FilmError::Taken {
                    path: path.to_path_buf(),
                },
                _ => io(e.error),
            })?;
    }
    Ok(())
}

/// The film's mean radiance as 8-bit sRGB bytes (RGB, row-major), pixel by pixel.
pub fn srgb8_bytes(film: &Film) -> Vec<u8> {
    (0..film.counts().len())
        .flat_map(|i| film.pixel_mean(i).map(to_srgb8))
        .collect()
}

/// Encodes the film's mean radiance as `format` into `writer`.
fn encode<W: Write + Seek>(film: &Film, format: OutputFormat, writer: W) -> Result<(), String> {
    let (w, h) = (film.width(), film.height());
    let text = |err: image::ImageError| err.to_string();
    match format {
        OutputFormat::Png => PngEncoder::new(writer)
            .write_image(&srgb8_bytes(film), w, h, ExtendedColorType::Rgb8)
            .map_err(text),
        OutputFormat::Ppm => PnmEncoder::new(writer)
            .with_subtype(PnmSubtype::Pixmap(SampleEncoding::Binary))
            .write_image(&srgb8_bytes(film), w, h, ExtendedColorType::Rgb8)
            .map_err(text),
        OutputFormat::Exr => write_exr(film, writer),
    }
}

/// The film's mean radiance as a linear RGB f32 OpenEXR image, each pixel computed when the
/// encoder reaches it.
fn write_exr<W: Write + Seek>(film: &Film, writer: W) -> Result<(), String> {
    use exr::prelude::{Image, SpecificChannels, Vec2, WritableImage};
    if film.width() == 0 || film.height() == 0 {
        return Err("an image has at least one pixel".to_string());
    }
    let size = (film.width() as usize, film.height() as usize);
    let channels = SpecificChannels::rgb(|at: Vec2<usize>| {
        let [r, g, b] = film.pixel_mean(film.index(at.x() as u32, at.y() as u32));
        (r, g, b)
    });
    Image::from_channels(size, channels)
        .write()
        .non_parallel()
        .to_buffered(writer)
        .map_err(|err| err.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::fixed::FIXED_SCALE;

    fn film() -> Film {
        let mut f = Film::new(Region::full(3, 2));
        let sums: [[f32; 3]; 6] = [
            [0.0, 1.0, 2.0],
            [0.5, 0.25, 10.0],
            [0.36, 0.0, 0.002],
            [1.0, 1.0, 1.0],
            [0.0, 0.0, 0.0],
            [4.0, 0.2, 0.6],
        ];
        for (i, s) in sums.iter().enumerate() {
            f.add(i, s.map(|c| (c * FIXED_SCALE) as u64), 2);
        }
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
        let expected_srgb: Vec<u8> = f.mean().iter().flat_map(|p| p.map(to_srgb8)).collect();
        assert_eq!(srgb8_bytes(&f), expected_srgb);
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
    fn a_failed_write_names_the_path_once_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("o.png");
        let err = write_image(&film(), &path).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "film: cannot write {}: no such file or directory",
                path.display()
            )
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn an_output_is_checked_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let check = |p: &Path| check_output(p).map_err(|e| e.to_string());
        let ok = dir.path().join("o.exr");
        assert_eq!(check(&ok), Ok(OutputFormat::Exr));
        let missing = dir.path().join("no").join("o.png");
        assert_eq!(
            check(&missing).unwrap_err(),
            format!(
                "film: cannot write {}: the directory {} does not exist",
                missing.display(),
                dir.path().join("no").display()
            )
        );
        let folder = dir.path().join("d.png");
        std::fs::create_dir(&folder).unwrap();
        assert_eq!(
            check(&folder).unwrap_err(),
            format!("film: cannot write {}: it is a directory", folder.display())
        );
        let file = dir.path().join("f");
        std::fs::write(&file, b"").unwrap();
        let under_file = file.join("o.png");
        assert_eq!(
            check(&under_file).unwrap_err(),
            format!(
                "film: cannot write {}: {} is not a directory",
                under_file.display(),
                file.display()
            )
        );
        // The check leaves nothing behind (only the file and folder made above).
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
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
        // A zero-sized image is refused by each encoder after the temporary file exists.
        let dir = tempfile::tempdir().unwrap();
        for name in ["o.png", "o.exr"] {
            let path = dir.path().join(name);
            let empty = Film::new(Region::full(0, 0));
            let result = write_image(&empty, &path);
            assert!(result.is_err(), "a 0×0 {name} should be refused");
            assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        }
    }
}
