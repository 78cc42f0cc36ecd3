//! The texels of every image texture, as both renderers read them: one atlas of `width` columns
//! (the widest image's), the images stacked from the top, each in its own band of `height` rows
//! (the tallest image's), in the top-left corner of its band; linear (r, g, b, 1) in f32, row 0
//! at the top. The GPU holds it as a `texture_2d<f32>` of `rgba32float` (group 0, binding 9),
//! the CPU as this vector. A material's `image` is the first row of its image's band.

use crate::scene::Image;

/// The atlas. Without images it has no bands (the GPU binds one zeroed texel).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Texels {
    pub width: u32,
    /// The rows of one band.
    pub height: u32,
    /// The bands, one per image.
    pub layers: u32,
    /// Row by row, `width` texels each.
    pub data: Vec<[f32; 4]>,
}

impl Texels {
    /// The atlas of `images`, one band each in their order.
    pub fn of(images: &[Image]) -> Texels {
        let width = images.iter().map(|i| i.width).max().unwrap_or(0);
        let height = images.iter().map(|i| i.height).max().unwrap_or(0);
        let band = width as usize * height as usize;
        let mut data = vec![[0.0; 4]; band * images.len()];
        for (l, image) in images.iter().enumerate() {
            for (y, row) in image.texels.chunks(image.width as usize).enumerate() {
                let start = l * band + y * width as usize;
                data[start..start + row.len()].copy_from_slice(row);
            }
        }
        Texels {
            width,
            height,
            layers: images.len() as u32,
            data,
        }
    }

    /// The first row of band `layer`.
    pub fn first_row(&self, layer: u32) -> u32 {
        layer * self.height
    }

    /// The texel at column x, row y of the atlas (within bounds).
    pub fn texel(&self, x: u32, y: u32) -> [f32; 4] {
        self.data[y as usize * self.width as usize + x as usize]
    }

    /// The mean colour of an image `width × height` from row `first`.
    pub fn mean(&self, first: u32, width: u32, height: u32) -> [f32; 3] {
        let mut sum = [0.0f64; 3];
        for y in 0..height {
            for x in 0..width {
                let t = self.texel(x, first + y);
                for k in 0..3 {
                    sum[k] += f64::from(t[k]);
                }
            }
        }
        let n = f64::from(width) * f64::from(height);
        sum.map(|s| (s / n.max(1.0)) as f32)
    }
}
