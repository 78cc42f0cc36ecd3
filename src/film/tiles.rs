//! `TileMut`: a film cut into disjoint rectangles of pixels that worker threads fill in place,
//! each tile a set of row slices of the film's own vectors, so no thread copies the film and no
//! two threads share a pixel; with a feature film of the same region, each tile also holds the
//! same pixels' feature sums. It knows nothing of how the samples are made.

use super::features::FeaturePixel;
use crate::render::Region;

/// One row of a tile: the sums, counts and (when gathered) feature sums of its pixels, left to
/// right.
struct TileRow<'a> {
    sums: &'a mut [[u64; 3]],
    counts: &'a mut [u32],
    features: Option<&'a mut [FeaturePixel]>,
}

/// A rectangle of a film's pixels, borrowed mutably.
pub struct TileMut<'a> {
    /// Image coordinates of the tile's top-left pixel.
    pub x: u32,
    pub y: u32,
    rows: Vec<TileRow<'a>>,
}

impl TileMut<'_> {
    /// The tile's pixels.
    pub fn pixels(&self) -> u64 {
        self.rows.iter().map(|r| r.counts.len() as u64).sum()
    }

    /// Calls `f(x, y, sums, count)` for each pixel, row by row, with image coordinates.
    pub fn for_each(&mut self, mut f: impl FnMut(u32, u32, &mut [u64; 3], &mut u32)) {
        self.for_each_with_features(|x, y, sum, count, _| f(x, y, sum, count));
    }

    /// `for_each`, with the pixel's feature sums when the tile holds them.
    pub fn for_each_with_features(
        &mut self,
        mut f: impl FnMut(u32, u32, &mut [u64; 3], &mut u32, Option<&mut FeaturePixel>),
    ) {
        let (x0, y0) = (self.x, self.y);
        for (dy, row) in self.rows.iter_mut().enumerate() {
            let mut features = row.features.as_deref_mut().map(|f| f.iter_mut());
            let pixels = row.sums.iter_mut().zip(row.counts.iter_mut());
            for (dx, (sum, count)) in pixels.enumerate() {
                let feature = features.as_mut().and_then(|f| f.next());
                f(x0 + dx as u32, y0 + dy as u32, sum, count, feature);
            }
        }
    }
}

/// `region`'s film (`sums` and `counts`, row-major, and the feature sums of the same pixels
/// when given) cut into tiles of at most `size × size`.
pub(super) fn tiles_mut<'a>(
    region: Region,
    sums: &'a mut [[u64; 3]],
    counts: &'a mut [u32],
    features: Option<&'a mut [FeaturePixel]>,
    size: u32,
) -> Vec<TileMut<'a>> {
    assert!(size > 0, "a tile holds at least one pixel");
    if region.is_empty() {
        return Vec::new();
    }
    let (width, size) = (region.width as usize, size as usize);
    let across = width.div_ceil(size);
    let mut tiles: Vec<TileMut<'a>> = Vec::new();
    let mut feature_rows = features.map(|f| f.chunks_mut(width));
    let rows = sums.chunks_mut(width).zip(counts.chunks_mut(width));
    for (row, (sum_row, count_row)) in rows.enumerate() {
        let mut feature_pieces = feature_rows
            .as_mut()
            .and_then(|rows| rows.next())
            .map(|r| r.chunks_mut(size));
        if row % size == 0 {
            tiles.extend((0..across).map(|column| TileMut {
                x: region.x + (column * size) as u32,
                y: region.y + row as u32,
                rows: Vec::with_capacity(size),
            }));
        }
        let band = tiles.len() - across;
        let pieces = sum_row.chunks_mut(size).zip(count_row.chunks_mut(size));
        for (column, (sums, counts)) in pieces.enumerate() {
            let features = feature_pieces.as_mut().and_then(|p| p.next());
            tiles[band + column].rows.push(TileRow {
                sums,
                counts,
                features,
            });
        }
    }
    tiles
}

#[cfg(test)]
mod tests {
    use crate::film::Film;
    use crate::render::Region;

    #[test]
    fn tiles_cover_every_pixel_once_with_image_coordinates() {
        let region = Region {
            x: 3,
            y: 5,
            width: 37,
            height: 21,
        };
        let mut film = Film::new(region);
        let mut tiles = film.tiles_mut(16);
        assert_eq!(tiles.len(), 3 * 2);
        assert_eq!((tiles[4].x, tiles[4].y), (3 + 16, 5 + 16));
        assert_eq!(tiles.iter().map(|t| t.pixels()).sum::<u64>(), 37 * 21);
        for tile in &mut tiles {
            tile.for_each(|x, y, sum, count| {
                *sum = [u64::from(x), u64::from(y), 0];
                *count += 1;
            });
        }
        for y in 0..21 {
            for x in 0..37 {
                let i = film.index(x, y);
                assert_eq!(film.sums()[i], [u64::from(x + 3), u64::from(y + 5), 0]);
            }
        }
        assert!(film.counts().iter().all(|&c| c == 1));
    }
}
