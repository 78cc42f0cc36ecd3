//! The film: linear HDR accumulation of samples, tone mapping and image files. It knows nothing
//! of how the samples were made.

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
