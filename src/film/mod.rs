//! The film: linear HDR accumulation of samples, tone mapping and image files. It knows nothing
//! of how the samples were made.
//!
//! `Film` holds per-pixel sums and one sample count; `tonemap` turns mean radiance into 8-bit
//! sRGB; `output` writes image files atomically by their extension.

pub mod features;
pub mod layers;
pub mod output;
pub mod tonemap;

pub use output::{write_image, write_layers, FilmError, OutputFormat};

/// Sums of linear radiance samples, one RGB triple per pixel, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    /// Sum of the radiance samples of each pixel.
    pub sum: Vec<[f32; 3]>,
    /// Samples accumulated in every pixel (the same for all pixels).
    pub samples: u32,
}

impl Film {
    /// A film of `width × height` pixels with no samples.
    pub fn new(width: u32, height: u32) -> Film {
        Film {
            width,
            height,
            sum: vec![[0.0; 3]; width as usize * height as usize],
            samples: 0,
        }
    }

    /// The index in `sum` of pixel (x, y), y counted from the top row.
    pub fn index(&self, x: u32, y: u32) -> usize {
        debug_assert!(x < self.width && y < self.height);
        y as usize * self.width as usize + x as usize
    }

    /// Adds `other`'s samples to this film's: sums add, counts add. Merging the films of two
    /// disjoint sample ranges gives the film of their union (up to the order of float sums).
    pub fn merge(&mut self, other: &Film) {
        assert_eq!(
            (self.width, self.height),
            (other.width, other.height),
            "only films of one size can be merged"
        );
        for (a, b) in self.sum.iter_mut().zip(&other.sum) {
            for c in 0..3 {
                a[c] += b[c];
            }
        }
        self.samples += other.samples;
    }

    /// The mean radiance of each pixel, row-major from the top-left; black when the film holds
    /// no samples.
    pub fn mean(&self) -> Vec<[f32; 3]> {
        if self.samples == 0 {
            return vec![[0.0; 3]; self.sum.len()];
        }
        let inv = 1.0 / self.samples as f32;
        self.sum.iter().map(|s| s.map(|c| c * inv)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merging_adds_sums_and_counts_and_mean_divides() {
        let mut a = Film::new(2, 1);
        a.sum = vec![[1.0, 2.0, 3.0], [0.0, 0.0, 4.0]];
        a.samples = 2;
        let mut b = Film::new(2, 1);
        b.sum = vec![[2.0, 1.0, 0.0], [6.0, 0.0, 2.0]];
        b.samples = 1;
        a.merge(&b);
        assert_eq!(a.samples, 3);
        assert_eq!(a.sum, vec![[3.0, 3.0, 3.0], [6.0, 0.0, 6.0]]);
        assert_eq!(a.mean(), vec![[1.0, 1.0, 1.0], [2.0, 0.0, 2.0]]);
        assert_eq!(a.index(1, 0), 1);
    }

    #[test]
    fn an_empty_film_is_black() {
        assert_eq!(Film::new(3, 2).mean(), vec![[0.0; 3]; 6]);
    }
}
