//! The base-colour image textures of a model's materials (MTL `map_Kd`, glTF
//! `baseColorTexture`): each file read through the model's reader (relative to the model),
//! decoded by `image_file`, once however many materials name it. The material keeps its colour
//! factor, which multiplies the image (as glTF says; the MTL `Kd` likewise).

use super::ReadFile;
use crate::scene::image_file::decode_image;
use crate::scene::{Image, ImageId, Texture, Wrap};
use glam::{Vec2, Vec3};

/// The image `path` among `images`, read and decoded the first time; or why it cannot be.
pub fn read_image(path: &str, read: ReadFile, images: &mut Vec<Image>) -> Result<ImageId, String> {
    let (name, bytes) = read(path)?;
    image_from_bytes(&name, &bytes, images)
}

/// The image `name` of `bytes` among `images` (decoded the first time it is named).
pub fn image_from_bytes(
    name: &str,
    bytes: &[u8],
    images: &mut Vec<Image>,
) -> Result<ImageId, String> {
    if let Some(i) = images.iter().position(|i| i.name == name) {
        return Ok(ImageId(i as u32));
    }
    let image = decode_image(name, bytes).map_err(|why| format!("{name}: {why}"))?;
    images.push(image);
    Ok(ImageId(images.len() as u32 - 1))
}

/// The texture of `factor` times image `image`; `flip_v` for texture coordinates whose v runs
/// down the image (glTF's), which the renderers' v, up from the bottom row, reverses.
pub fn image_texture(image: ImageId, factor: Vec3, wrap: Wrap, flip_v: bool) -> Texture {
    let (scale, offset) = if flip_v {
        (Vec2::new(1.0, -1.0), Vec2::new(0.0, 1.0))
    } else {
        (Vec2::ONE, Vec2::ZERO)
    };
    Texture::Image {
        image,
        factor,
        wrap,
        scale,
        offset,
    }
}
