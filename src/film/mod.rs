//! The film: per-pixel fixed-point sums of linear radiance samples and per-pixel sample
//! counts over a region of the image, tone mapping and image files. It knows nothing of how the
//! samples were made.
//!
//! `Film` holds a region's sums and counts; `fixed` turns a sample into integers (exact and
//! order-independent, so films of any split merge bit for bit); `tiles` cuts a film into
//! disjoint mutable tiles for worker threads; `tonemap` turns mean radiance into 8-bit sRGB;
//! `output` writes image files atomically by their extension; `features` holds the feature
//! buffers' sums and `layers` writes multi-layer OpenEXR.

pub mod features;
pub mod fixed;
pub mod layers;
pub mod output;
pub mod tiles;
pub mod tonemap;

pub use output::{check_output, write_image, write_layers, FilmError, OutputFormat};
pub use tiles::TileMut;

use crate::render::Region;

/// The samples of a region of the image: for each pixel, row-major from the region's top-left,
/// the fixed-point sum of its radiance samples per channel (`fixed`) and their count.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Film {
    region: Region,
    sums: Vec<[u64; 3]>,
    counts: Vec<u32>,
}

impl Film {
    /// A film of `region` with no samples.
    pub fn new(region: Region) -> Film {
        let pixels = region.pixels() as usize;
        Film {
            region,
            sums: vec![[0; 3]; pixels],
            counts: vec![0; pixels],
        }
    }

    /// A film of `region` holding `sums` and `counts` (one per pixel, row-major, as `sums()`
    /// and `counts()` give them: a film read back from a file); None when their lengths are not
    /// the region's pixels.
    pub fn from_parts(region: Region, sums: Vec<[u64; 3]>, counts: Vec<u32>) -> Option<Film> {
        let pixels = region.pixels();
        (sums.len() as u64 == pixels && counts.len() as u64 == pixels).then_some(Film {
            region,
            sums,
            counts,
        })
    }

    /// The part of the image the film covers.
    pub fn region(&self) -> Region {
        self.region
    }

    pub fn width(&self) -> u32 {
        self.region.width
    }

    pub fn height(&self) -> u32 {
        self.region.height
    }

    /// The index of pixel (x, y) of the film (counted from the region's top-left) in `sums`
    /// and `counts`.
    pub fn index(&self, x: u32, y: u32) -> usize {
        debug_assert!(x < self.region.width && y < self.region.height);
        y as usize * self.region.width as usize + x as usize
    }

    /// Each pixel's fixed-point sums (`fixed::FIXED_SCALE` units per unit of radiance).
    pub fn sums(&self) -> &[[u64; 3]] {
        &self.sums
    }

    /// Each pixel's sample count.
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// Adds `count` samples summing to `sum` to pixel `index` (saturating, so exact below
    /// 2^64 units).
    pub fn add(&mut self, index: usize, sum: [u64; 3], count: u32) {
        let pixel = &mut self.sums[index];
        for (a, b) in pixel.iter_mut().zip(sum) {
            *a = a.saturating_add(b);
        }
        self.counts[index] = self.counts[index].saturating_add(count);
    }

    /// Adds `other`'s samples to the pixels it covers: `other`'s region must lie within this
    /// film's. Integer sums make the result independent of how the samples were split.
    pub fn merge(&mut self, other: &Film) -> Result<(), FilmError> {
        for (from, to) in covered(self.region, other.region)? {
            self.add(to, other.sums[from], other.counts[from]);
        }
        Ok(())
    }

    /// The mean radiance of pixel `index`; black when it holds no samples.
    pub fn pixel_mean(&self, index: usize) -> [f32; 3] {
        let count = self.counts[index];
        self.sums[index].map(|s| fixed::mean_radiance(s, count))
    }

    /// The mean radiance of each pixel, row-major; black where a pixel holds no samples.
    pub fn mean(&self) -> Vec<[f32; 3]> {
        (0..self.sums.len()).map(|i| self.pixel_mean(i)).collect()
    }

    /// The samples per pixel when every pixel holds the same number; None otherwise, or for a
    /// film of no pixels.
    pub fn uniform_samples(&self) -> Option<u32> {
        let first = *self.counts.first()?;
        self.counts.iter().all(|&c| c == first).then_some(first)
    }

    /// The film cut into tiles of at most `size × size` pixels, row by row, each a disjoint
    /// mutable view (for worker threads adding to the film in place).
    pub fn tiles_mut(&mut self, size: u32) -> Vec<TileMut<'_>> {
        tiles::tiles_mut(self.region, &mut self.sums, &mut self.counts, None, size)
    }

    /// `tiles_mut`, each tile also holding its pixels' sums in `features`, a feature film of
    /// the same region (`TileMut::for_each_with_features`).
    pub fn tiles_mut_with<'a>(
        &'a mut self,
        features: &'a mut features::FeatureFilm,
        size: u32,
    ) -> Vec<TileMut<'a>> {
        assert_eq!(self.region, features.region(), "one region for both films");
        let pixels = Some(features.pixels.as_mut_slice());
        tiles::tiles_mut(self.region, &mut self.sums, &mut self.counts, pixels, size)
    }
}

/// The index in `inner`'s pixels and the index in `outer`'s of every pixel of `inner`, row by
/// row (two films of those regions, merged); an error unless `inner` lies within `outer`.
pub(crate) fn covered(
    outer: Region,
    inner: Region,
) -> Result<impl Iterator<Item = (usize, usize)>, FilmError> {
    if !outer.contains(&inner) {
        return Err(FilmError::NotInside { inner, outer });
    }
    let (dx, dy) = ((inner.x - outer.x) as usize, (inner.y - outer.y) as usize);
    let (iw, ow) = (inner.width as usize, outer.width as usize);
    Ok((0..inner.height as usize)
        .flat_map(move |y| (0..iw).map(move |x| (y * iw + x, (y + dy) * ow + x + dx))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region(x: u32, y: u32, width: u32, height: u32) -> Region {
        Region {
            x,
            y,
            width,
            height,
        }
    }

    #[test]
    fn adding_and_the_mean_divide_by_each_pixels_count() {
        let mut a = Film::new(Region::full(2, 1));
        a.add(0, [1 << 24, 2 << 24, 3 << 24], 2);
        a.add(1, [0, 0, 4 << 24], 2);
        assert_eq!(a.mean(), vec![[0.5, 1.0, 1.5], [0.0, 0.0, 2.0]]);
        a.add(1, [6 << 24, 0, 2 << 24], 1);
        assert_eq!(a.counts(), [2, 3]);
        assert_eq!(a.pixel_mean(1), [2.0, 0.0, 2.0]);
        assert_eq!(a.uniform_samples(), None);
        assert_eq!(a.index(1, 0), 1);
    }

    #[test]
    fn a_region_merges_into_the_film_that_contains_it_and_nowhere_else() {
        let mut whole = Film::new(region(10, 20, 4, 3));
        let mut part = Film::new(region(12, 21, 2, 2));
        for i in 0..4 {
            part.add(i, [i as u64 + 1, 0, 7], 1);
        }
        whole.merge(&part).unwrap();
        assert_eq!(whole.sums()[whole.index(2, 1)], [1, 0, 7]);
        assert_eq!(whole.sums()[whole.index(3, 2)], [4, 0, 7]);
        assert_eq!(whole.counts().iter().sum::<u32>(), 4);
        assert_eq!(whole.counts()[whole.index(0, 0)], 0);
        let err = part.merge(&whole).unwrap_err();
        assert_eq!(
            err.to_string(),
            "film: the region 4×3 at (10, 20) does not lie within 2×2 at (12, 21)"
        );
    }

    #[test]
    fn an_empty_film_is_black() {
        let f = Film::new(Region::full(3, 2));
        assert_eq!(f.mean(), vec![[0.0; 3]; 6]);
        assert_eq!(f.uniform_samples(), Some(0));
        assert_eq!(Film::new(Region::full(0, 0)).uniform_samples(), None);
    }
}
