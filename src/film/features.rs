//! The feature film: per-pixel sums of the samples' feature values (first-surface albedo,
//! shading normal, depth, directly seen emission), the auxiliary images a denoiser is guided by and that compositing
//! tools read as layers. It knows nothing of how the values were made.
//!
//! The sums are plain f32, added in sample order (as the colour's are on both twins), not the
//! colour's fixed point: feature buffers guide a denoiser and fill AOV layers, and are not
//! merged bit for bit across shards. Means divide by the pixel's sample count; depth by the
//! number of samples whose camera ray hit anything.

use super::FilmError;
use crate::render::Region;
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

/// The feature sums of a region of the image, row-major from the region's top-left: the
/// companion of a `Film` of the same region and samples.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureFilm {
    region: Region,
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
    /// A film of `region` with no samples.
    pub fn new(region: Region) -> FeatureFilm {
        FeatureFilm {
            region,
            pixels: vec![FeaturePixel::default(); region.pixels() as usize],
        }
    }

    /// The part of the image the film covers.
    pub fn region(&self) -> Region {
        self.region
    }

    /// The index in `pixels` of pixel (x, y) of the film, counted from the region's top-left.
    pub fn index(&self, x: u32, y: u32) -> usize {
        debug_assert!(x < self.region.width && y < self.region.height);
        y as usize * self.region.width as usize + x as usize
    }

    /// Adds `other`'s sums to the pixels it covers; `other`'s region must lie within this
    /// film's (as `Film::merge`, but in f32: the result depends on the order of merging).
    pub fn merge(&mut self, other: &FeatureFilm) -> Result<(), FilmError> {
        for (from, to) in super::covered(self.region, other.region)? {
            self.pixels[to].merge(&other.pixels[from]);
        }
        Ok(())
    }

    /// The means, for pixels that hold `counts[i]` samples each (the colour film's counts).
    pub fn means(&self, counts: &[u32]) -> FeatureImages {
        assert_eq!(counts.len(), self.pixels.len(), "one count per pixel");
        let mut out = FeatureImages {
            width: self.region.width,
            height: self.region.height,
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
        let mut film = FeatureFilm::new(Region::full(2, 1));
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

    #[test]
    fn a_region_merges_into_the_pixels_it_covers() {
        let mut whole = FeatureFilm::new(Region::full(3, 2));
        let part_region = Region {
            x: 1,
            y: 1,
            width: 2,
            height: 1,
        };
        let mut part = FeatureFilm::new(part_region);
        part.pixels[1].add([0.5; 3], [0.0, 1.0, 0.0], Some(2.0), [0.0; 3]);
        whole.merge(&part).unwrap();
        assert_eq!(whole.pixels[whole.index(2, 1)], part.pixels[1]);
        assert_eq!(whole.pixels.iter().filter(|p| p.hits == 1).count(), 1);
        let err = part.merge(&whole).unwrap_err();
        assert!(err.to_string().contains("does not lie within"), "{err}");
    }
}
