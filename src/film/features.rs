//! The feature film: per-pixel sums of the samples' feature values (first-surface albedo,
//! shading normal, depth, directly seen emission), the auxiliary images a denoiser is guided by and that compositing
//! tools read as layers. It knows nothing of how the values were made.
//!
//! The sums are plain f32, added in sample order (as the colour's are on both twins), not the
//! colour's fixed point: feature buffers guide a denoiser and fill AOV layers, and are not
//! merged bit for bit across shards. Means divide by the pixel's sample count; depth by the
//! number of samples whose camera ray hit anything.

use bytemuck::{Pod, Zeroable};

/// The sums of one pixel. A GPU record: the twin of `FeaturePixel` in `shaders/render.wgsl`
/// (`tests/layout_twins.rs` checks).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct FeaturePixel {
    pub albedo: [f32; 3],
    /// Sum of the depths of the samples that hit anything.
    pub depth: f32,
    pub normal: [f32; 3],
    /// Samples whose camera ray hit anything.
    pub hits: u32,
    /// Radiance emitted towards the camera by what the camera rays met.
    pub emission: [f32; 3],
    pub _pad: u32,
}

impl FeaturePixel {
    /// Adds one sample's values; `depth` is None for a camera ray that hit nothing.
    pub fn add(
        &mut self,
        albedo: [f32; 3],
        normal: [f32; 3],
        depth: Option<f32>,
        emission: [f32; 3],
    ) {
        for c in 0..3 {
            self.albedo[c] += albedo[c];
            self.normal[c] += normal[c];
            self.emission[c] += emission[c];
        }
        if let Some(d) = depth {
            self.depth += d;
            self.hits += 1;
        }
    }

    /// Adds another pixel's sums.
    pub fn merge(&mut self, other: &FeaturePixel) {
        for c in 0..3 {
            self.albedo[c] += other.albedo[c];
            self.normal[c] += other.normal[c];
            self.emission[c] += other.emission[c];
        }
        self.depth += other.depth;
        self.hits = self.hits.saturating_add(other.hits);
    }
}

/// The feature sums of a `width × height` image, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureFilm {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<FeaturePixel>,
}

/// Mean feature values per pixel, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureImages {
    pub width: u32,
    pub height: u32,
    /// Albedo, each channel in [0, 1].
    pub albedo: Vec<[f32; 3]>,
    /// The mean of the unit normals (shorter than 1 where they differ within the pixel).
    pub normal: Vec<[f32; 3]>,
    /// Mean depth over the samples that hit anything; +∞ where none did.
    pub depth: Vec<f32>,
    /// Mean radiance emitted towards the camera by what the camera rays met.
    pub emission: Vec<[f32; 3]>,
}

impl FeatureFilm {
    /// A film of `width × height` pixels with no samples.
    pub fn new(width: u32, height: u32) -> FeatureFilm {
        FeatureFilm {
            width,
            height,
            pixels: vec![FeaturePixel::default(); width as usize * height as usize],
        }
    }

    /// The index in `pixels` of pixel (x, y), y counted from the top row.
    pub fn index(&self, x: u32, y: u32) -> usize {
        debug_assert!(x < self.width && y < self.height);
        y as usize * self.width as usize + x as usize
    }

    /// The means, for pixels that hold `counts[i]` samples each (the colour film's counts).
    pub fn means(&self, counts: &[u32]) -> FeatureImages {
        assert_eq!(counts.len(), self.pixels.len(), "one count per pixel");
        let mut out = FeatureImages {
            width: self.width,
            height: self.height,
            albedo: Vec::with_capacity(counts.len()),
            normal: Vec::with_capacity(counts.len()),
            depth: Vec::with_capacity(counts.len()),
            emission: Vec::with_capacity(counts.len()),
        };
        for (p, &n) in self.pixels.iter().zip(counts) {
            let inv = if n == 0 { 0.0 } else { 1.0 / n as f32 };
            out.albedo.push(p.albedo.map(|c| (c * inv).clamp(0.0, 1.0)));
            out.normal
                .push(p.normal.map(|c| (c * inv).clamp(-1.0, 1.0)));
            out.depth.push(if p.hits == 0 {
                f32::INFINITY
            } else {
                p.depth / p.hits as f32
            });
            out.emission.push(p.emission.map(|c| c * inv));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_divide_by_the_samples_and_depth_by_the_hits() {
        let mut film = FeatureFilm::new(2, 1);
        film.pixels[0].add(
            [0.5, 0.25, 1.0],
            [0.0, 0.0, 1.0],
            Some(2.0),
            [4.0, 0.0, 0.0],
        );
        film.pixels[0].add([0.5, 0.75, 0.0], [0.0, 1.0, 0.0], None, [0.0; 3]);
        let mut other = FeaturePixel::default();
        other.add([1.0, 1.0, 1.0], [1.0, 0.0, 0.0], Some(4.0), [0.0, 8.0, 0.0]);
        film.pixels[0].merge(&other);
        let m = film.means(&[4, 0]);
        assert_eq!(m.albedo, vec![[0.5, 0.5, 0.5], [0.0; 3]]);
        assert_eq!(m.normal, vec![[0.25, 0.25, 0.25], [0.0; 3]]);
        assert_eq!(m.depth, vec![3.0, f32::INFINITY]);
        assert_eq!(m.emission, vec![[1.0, 2.0, 0.0], [0.0; 3]]);
        assert_eq!(film.index(1, 0), 1);
    }
}
