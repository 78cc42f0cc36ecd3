//! Whether parts cover an image exactly once: the first two that overlap (a pixel's sample in
//! both), and what a set of non-overlapping parts leaves out of `0..spp` of every pixel, with
//! an example of a gap. It knows nothing of files.

use super::range::{intersection, ranges_overlap};
use crate::render::Region;
use std::ops::Range;

/// A part's pixels and samples.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Piece {
    pub region: Region,
    pub samples: Range<u32>,
}

/// The indices of the first two pieces that share a sample of a pixel, with what they share.
pub fn first_overlap(pieces: &[Piece]) -> Option<(usize, usize, Region, Range<u32>)> {
    for (i, a) in pieces.iter().enumerate() {
        for (j, b) in pieces.iter().enumerate().skip(i + 1) {
            if !ranges_overlap(&a.samples, &b.samples) {
                continue;
            }
            if let Some(region) = intersection(&a.region, &b.region) {
                let shared = a.samples.start.max(b.samples.start)..a.samples.end.min(b.samples.end);
                return Some((i, j, region, shared));
            }
        }
    }
    None
}

/// What non-overlapping pieces leave out of samples `0..spp` of a `width × height` image.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Missing {
    /// Pixel samples in no piece.
    pub samples: u64,
    /// Pixel samples of the whole render.
    pub total: u64,
    /// Some pixels and samples that no piece holds, when there are any and the pieces are few
    /// enough to search.
    pub example: Option<(Region, Range<u32>)>,
}

impl Missing {
    /// The share missing, in percent.
    pub fn percent(&self) -> f64 {
        100.0 * self.samples as f64 / self.total.max(1) as f64
    }
}

/// The cells searched for an example gap at most (cells × pieces).
const SEARCH_LIMIT: u64 = 1 << 24;

/// What `pieces` (which must not overlap, and lie within the image and `0..spp`) leave out.
pub fn missing(width: u32, height: u32, spp: u32, pieces: &[Piece]) -> Missing {
    let total = u64::from(width) * u64::from(height) * u64::from(spp);
    let covered: u64 = pieces
        .iter()
        .map(|p| p.region.pixels() * p.samples.len() as u64)
        .sum();
    let samples = total.saturating_sub(covered);
    let example = (samples > 0)
        .then(|| example_gap(width, height, spp, pieces))
        .flatten();
    Missing {
        samples,
        total,
        example,
    }
}

/// A cell of the grid the pieces' edges make, and a range of samples of it in no piece.
fn example_gap(
    width: u32,
    height: u32,
    spp: u32,
    pieces: &[Piece],
) -> Option<(Region, Range<u32>)> {
    let edges = |lo: fn(&Region) -> u64, hi: fn(&Region) -> u64, size: u32| {
        let mut e: Vec<u64> = pieces
            .iter()
            .flat_map(|p| [lo(&p.region), hi(&p.region)])
            .chain([0, u64::from(size)])
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    };
    let xs = edges(|r| u64::from(r.x), Region::right, width);
    let ys = edges(|r| u64::from(r.y), Region::bottom, height);
    let cells = (xs.len() as u64 - 1) * (ys.len() as u64 - 1);
    if cells.saturating_mul(pieces.len().max(1) as u64) > SEARCH_LIMIT {
        return None;
    }
    for y in ys.windows(2) {
        for x in xs.windows(2) {
            let cell = Region {
                x: x[0] as u32,
                y: y[0] as u32,
                width: (x[1] - x[0]) as u32,
                height: (y[1] - y[0]) as u32,
            };
            let mut ranges: Vec<&Range<u32>> = pieces
                .iter()
                .filter(|p| p.region.contains(&cell))
                .map(|p| &p.samples)
                .collect();
            ranges.sort_by_key(|r| r.start);
            let mut next = 0;
            for r in ranges {
                if r.start > next {
                    return Some((cell, next..r.start));
                }
                next = next.max(r.end);
            }
            if next < spp {
                return Some((cell, next..spp));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shard::range::parse_region;

    fn piece(region: &str, samples: Range<u32>) -> Piece {
        Piece {
            region: parse_region(region).unwrap(),
            samples,
        }
    }

    #[test]
    fn overlaps_need_shared_pixels_and_shared_samples() {
        let pieces = [
            piece("0,0,8,8", 0..4),
            piece("0,0,8,8", 4..8),
            piece("8,0,8,8", 0..8),
            piece("4,4,8,8", 6..7),
        ];
        let (i, j, region, samples) = first_overlap(&pieces).unwrap();
        assert_eq!((i, j, samples), (1, 3, 6..7));
        assert_eq!(region, parse_region("4,4,4,4").unwrap());
        assert_eq!(first_overlap(&pieces[..3]), None);
    }

    #[test]
    fn a_missing_range_or_region_is_measured_and_an_example_found() {
        let full = [
            piece("0,0,16,8", 0..3),
            piece("0,0,10,8", 3..8),
            piece("10,0,6,8", 3..8),
        ];
        let m = missing(16, 8, 8, &full);
        assert_eq!((m.samples, m.total, m.example), (0, 1024, None));
        // The last shard of the right part is gone: 6 × 8 pixels × 5 samples.
        let m = missing(16, 8, 8, &full[..2]);
        assert_eq!(m.samples, 240);
        assert_eq!(m.example, Some((parse_region("10,0,6,8").unwrap(), 3..8)));
        assert!((m.percent() - 23.4375).abs() < 1e-9);
        // A gap in the middle of the samples.
        let m = missing(
            16,
            8,
            8,
            &[piece("0,0,16,8", 0..2), piece("0,0,16,8", 5..8)],
        );
        assert_eq!(m.example, Some((parse_region("0,0,16,8").unwrap(), 2..5)));
    }
}
