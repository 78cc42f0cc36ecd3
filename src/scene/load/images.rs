//! The image files the textures name, read once every section has been: each through the
//! resolver that read the scene (relative to the file that names it, as `@include` resolves
//! paths), decoded by `image_file`, within the limits of `limits`. A file that cannot be read
//! or decoded is an error at the `file` that names it, with the path it resolved to.

use super::diags::{Diags, ImageRequest};
use crate::config::{Diagnostic, Resolver};
use crate::scene::image_file::decode_image;
use crate::scene::limits::{MAX_ATLAS_ROWS, MAX_IMAGE_FILE_BYTES, MAX_TEXEL_BYTES};
use crate::scene::Image;

/// The images of `d.images`, in their ids' order; errors are recorded in `d` (an image that
/// failed stands in as an empty one: the load fails anyway).
pub fn read_images(d: &mut Diags, resolver: &dyn Resolver) -> Vec<Image> {
    let requests = std::mem::take(&mut d.images);
    let mut images = Vec::with_capacity(requests.len());
    let (mut width, mut height) = (0u64, 0u64);
    for (index, request) in requests.iter().enumerate() {
        let read = match &request.loaded {
            Some(image) => Ok(image.clone()),
            None => read_one(request, resolver),
        };
        let image = read.unwrap_or_else(|note| {
            image_error(d, request, "cannot load the image", note);
            empty(request)
        });
        width = width.max(u64::from(image.width));
        height = height.max(u64::from(image.height));
        let rows = height * (index as u64 + 1);
        let bytes = width * rows * 16;
        if rows > MAX_ATLAS_ROWS {
            let note = format!(
                "the images so far need {rows} rows of the texture atlas ({} images, each in a \
                 band as tall as the tallest, {height}); at most {MAX_ATLAS_ROWS}",
                index + 1
            );
            image_error(d, request, "the image textures are too tall together", note);
        } else if bytes > MAX_TEXEL_BYTES {
            let note = format!(
                "the images so far take {bytes} bytes as the renderers hold them (16 bytes a \
                 texel, each padded to the largest width and height, {width} × {height}); at \
                 most {MAX_TEXEL_BYTES}"
            );
            image_error(d, request, "the image textures are too large", note);
        }
        images.push(image);
    }
    images
}

/// Reads and decodes one file, or says why not, naming the path it resolved to.
fn read_one(request: &ImageRequest, resolver: &dyn Resolver) -> Result<Image, String> {
    let path = resolver.name(&request.file, Some(&request.from));
    let (name, bytes) = resolver
        .load_bytes(&request.file, Some(&request.from), MAX_IMAGE_FILE_BYTES)
        .map_err(|why| format!("{path}: {why}"))?;
    decode_image(&name, &bytes).map_err(|why| format!("{name}: {why}"))
}

fn empty(request: &ImageRequest) -> Image {
    Image {
        name: request.file.clone(),
        width: 1,
        height: 1,
        texels: vec![[0.0; 4]],
    }
}

fn image_error(d: &mut Diags, request: &ImageRequest, message: &str, note: String) {
    d.push_error(
        Diagnostic::error(request.span, format!("{message} `{}`", request.file))
            .with_label("this image file".to_string())
            .with_note(note),
    );
}
