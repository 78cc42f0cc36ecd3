//! Saving what the window shows, by `render`'s naming rules: the image as `BASE.png` (8-bit
//! sRGB) and `BASE.exr` (linear radiance), where BASE is `-o`'s path without its extension or
//! the scene file's name in the current directory; the camera as `BASE.camera.cfg`. No file
//! the scene was read from is ever replaced, and each file is written atomically.

use crate::film::layers::{Layer, Values};
use crate::film::output::same_file;
use crate::film::{write_image, write_layers, Film};
use crate::scene::Camera;
use std::path::{Path, PathBuf};

/// `base` with extension `ext`, refused when it is one of `inputs`.
fn target(base: &Path, ext: &str, inputs: &[PathBuf]) -> Result<PathBuf, String> {
    let path = base.with_extension(ext);
    match inputs.iter().position(|input| same_file(&path, input)) {
        Some(0) => Err(format!(
            "cannot write {}: it is the scene file",
            path.display()
        )),
        Some(_) => Err(format!(
            "cannot write {}: the scene reads it",
            path.display()
        )),
        None => Ok(path),
    }
}

/// Writes the image: `film`'s mean, or `denoised` (the mean radiance shown instead) when
/// given. Returns the paths written.
pub fn save_image(
    base: &Path,
    inputs: &[PathBuf],
    film: &Film,
    denoised: Option<&[[f32; 3]]>,
) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for ext in ["png", "exr"] {
        let path = target(base, ext, inputs)?;
        let result = match denoised {
            None => write_image(film, &path),
            Some(color) => {
                let layer = Layer {
                    name: "",
                    values: Values::Three(["R", "G", "B"], color),
                };
                write_layers(&[layer], film.width(), film.height(), &path)
            }
        };
        result.map_err(|err| err.to_string())?;
        written.push(path);
    }
    Ok(written)
}

/// Writes the camera as a scene snippet; returns its path and text.
pub fn save_camera(
    base: &Path,
    inputs: &[PathBuf],
    camera: &Camera,
) -> Result<(PathBuf, String), String> {
    let path = target(base, "camera.cfg", inputs)?;
    let text = crate::live::camera_snippet(camera);
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let write = || -> std::io::Result<()> {
        let mut temp = tempfile::NamedTempFile::new_in(dir)?;
        std::io::Write::write_all(&mut temp, text.as_bytes())?;
        temp.persist(&path).map_err(|e| e.error)?;
        Ok(())
    };
    write().map_err(|err| format!("cannot write {}: {err}", path.display()))?;
    Ok((path, text))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Region;

    #[test]
    fn saving_writes_both_formats_and_never_a_scene_file() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("s.png");
        std::fs::write(&scene, "not an image").unwrap();
        let mut film = Film::new(Region::full(2, 1));
        film.add(0, [1 << 24; 3], 1);
        let refused = save_image(
            &dir.path().join("s"),
            std::slice::from_ref(&scene),
            &film,
            None,
        );
        assert_eq!(
            refused.unwrap_err(),
            format!("cannot write {}: it is the scene file", scene.display())
        );
        assert_eq!(std::fs::read(&scene).unwrap(), b"not an image");
        let written = save_image(&dir.path().join("out"), &[scene], &film, None).unwrap();
        assert_eq!(written.len(), 2);
        let png = image::open(&written[0]).unwrap().to_rgb8();
        assert_eq!(png.get_pixel(0, 0).0, [255; 3]);
        assert!(written[1].extension().is_some_and(|e| e == "exr"));
    }
}
