//! The texels of every image texture, as both renderers read them: one array of layers, each
//! `width × height` (the largest image's sides), an image in the top-left corner of its own
//! layer, linear (r, g, b, 1) in f32, row 0 at the top. The GPU holds it as a
//! `texture_2d_array<f32>` of `rgba32float` (group 0, binding 9), the CPU as this vector.

use crate::scene::Image;

/// The texture array. Without images it has no layers (the GPU binds one zeroed texel).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Texels {
    pub width: u32,
    pub height: u32,
    pub layers: u32,
    /// Layer by layer, row by row.
    pub data: Vec<[f32; 4]>,
}

impl Texels {
    /// The array of `images`, one layer each in their order.
    pub fn of(images: &[Image]) -> Texels {
        let width = images.iter().map(|i| i.width).max().unwrap_or(0);
        let height = images.iter().map(|i| i.height).max().unwrap_or(0);
        let layer = width as usize * height as usize;
        let mut data = vec![[0.0; 4]; layer * images.len()];
        for (l, image) in images.iter().enumerate() {
            for (y, row) in image.texels.chunks(image.width as usize).enumerate() {
                let start = l * layer + y * width as usize;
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

    /// The texel at column x, row y of `layer` (all within bounds).
    pub fn texel(&self, layer: u32, x: u32, y: u32) -> [f32; 4] {
        let index =
            (layer as usize * self.height as usize + y as usize) * self.width as usize + x as usize;
        self.data[index]
    }

    /// The mean colour of an image `width × height` in `layer`.
    pub fn mean(&self, layer: u32, width: u32, height: u32) -> [f32; 3] {
        let mut sum = [0.0f64; 3];
        for y in 0..height {
            for x in 0..width {
                let t = self.texel(layer, x, y);
                for k in 0..3 {
                    sum[k] += f64::from(t[k]);
                }
            }
        }
        let n = f64::from(width) * f64::from(height);
        sum.map(|s| (s / n.max(1.0)) as f32)
    }
}
