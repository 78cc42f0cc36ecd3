//! Sample ranges and regions as a user writes them (`--samples 0..256`, `--region 0,0,640,360`),
//! and the split of a render's samples into equal shards. It knows nothing of files or
//! schedulers.

use super::ShardError;
use crate::render::Region;
use std::ops::Range;

/// `A..B`: the sample indices `A` to `B - 1`, `A < B`.
pub fn parse_samples(text: &str) -> Result<Range<u32>, ShardError> {
    let bad = |why: &str| ShardError::Syntax {
        what: "sample range",
        text: text.to_string(),
        expected: format!("A..B, two sample indices with A < B ({why})"),
    };
    let (a, b) = text.split_once("..").ok_or_else(|| bad("no `..`"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| bad("not whole numbers"))
    };
    let (a, b) = (number(a)?, number(b)?);
    if a >= b {
        return Err(bad("empty or reversed"));
    }
    Ok(a..b)
}

/// `X,Y,W,H`: columns `X..X + W` and rows `Y..Y + H`, row 0 at the top.
pub fn parse_region(text: &str) -> Result<Region, ShardError> {
    let bad = || ShardError::Syntax {
        what: "region",
        text: text.to_string(),
        expected: "X,Y,W,H: four whole numbers, the width and height above 0".to_string(),
    };
    let numbers: Vec<u32> = text
        .split(',')
        .map(|s| s.trim().parse::<u32>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let [x, y, width, height] = numbers[..] else {
        return Err(bad());
    };
    if width == 0 || height == 0 {
        return Err(bad());
    }
    Ok(Region {
        x,
        y,
        width,
        height,
    })
}

/// Shard `index` of `count` equal shares of `0..total`: `[⌊index·total/count⌋,
/// ⌊(index + 1)·total/count⌋)`. The shares of every index cover `0..total` once, and differ in
/// length by at most one sample.
pub fn split(total: u32, index: u32, count: u32) -> Result<Range<u32>, ShardError> {
    if count == 0 || index >= count {
        return Err(ShardError::Index { index, count });
    }
    if total < count {
        return Err(ShardError::TooFewSamples {
            samples: total,
            shards: count,
        });
    }
    let at = |i: u32| (u64::from(i) * u64::from(total) / u64::from(count)) as u32;
    Ok(at(index)..at(index + 1))
}

/// `A..B` as written and read back.
pub fn format_samples(samples: &Range<u32>) -> String {
    format!("{}..{}", samples.start, samples.end)
}

/// Whether two sample ranges share an index.
pub fn ranges_overlap(a: &Range<u32>, b: &Range<u32>) -> bool {
    a.start < b.end && b.start < a.end
}

/// The pixels two regions share, if any.
pub fn intersection(a: &Region, b: &Region) -> Option<Region> {
    let x = a.x.max(b.x);
    let y = a.y.max(b.y);
    let right = a.right().min(b.right());
    let bottom = a.bottom().min(b.bottom());
    (u64::from(x) < right && u64::from(y) < bottom).then(|| Region {
        x,
        y,
        width: (right - u64::from(x)) as u32,
        height: (bottom - u64::from(y)) as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_and_bad_ones_say_what_is_expected() {
        assert_eq!(parse_samples("0..256").unwrap(), 0..256);
        assert_eq!(parse_samples(" 7 .. 9").unwrap(), 7..9);
        for bad in ["5..5", "9..3", "0-4", "a..4", "..4", "1..4294967296"] {
            let err = parse_samples(bad).unwrap_err().to_string();
            assert!(
                err.starts_with(&format!("shard: the sample range `{bad}`")),
                "{err}"
            );
        }
        assert_eq!(
            parse_samples("9..3").unwrap_err().to_string(),
            "shard: the sample range `9..3` is not A..B, two sample indices with A < B (empty \
             or reversed)"
        );
    }

    #[test]
    fn regions_parse_as_x_y_width_height() {
        let r = parse_region("8,4,32,16").unwrap();
        assert_eq!((r.x, r.y, r.width, r.height), (8, 4, 32, 16));
        for bad in ["1,2,3", "1,2,3,4,5", "0,0,0,4", "0,0,-1,2", "a,b,c,d"] {
            assert!(parse_region(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn shards_cover_the_range_once_in_near_equal_parts() {
        for (total, count) in [(10, 3), (1024, 64), (7, 7), (1 << 20, 1000)] {
            let shards: Vec<_> = (0..count)
                .map(|i| split(total, i, count).unwrap())
                .collect();
            assert_eq!(shards[0].start, 0);
            assert_eq!(shards.last().unwrap().end, total);
            for pair in shards.windows(2) {
                assert_eq!(pair[0].end, pair[1].start);
            }
            let lengths: Vec<_> = shards.iter().map(|s| s.len()).collect();
            let (lo, hi) = (lengths.iter().min().unwrap(), lengths.iter().max().unwrap());
            assert!(hi - lo <= 1, "{total} over {count}: {lengths:?}");
        }
        assert_eq!(split(10, 2, 3).unwrap(), 6..10);
        assert_eq!(
            split(3, 0, 4).unwrap_err().to_string(),
            "shard: 4 shards of 3 samples per pixel: give at least one sample per shard"
        );
        assert!(split(10, 3, 3).is_err() && split(10, 0, 0).is_err());
    }

    #[test]
    fn overlaps_and_intersections() {
        assert!(ranges_overlap(&(0..4), &(3..5)) && !ranges_overlap(&(0..4), &(4..8)));
        let a = parse_region("0,0,10,10").unwrap();
        let b = parse_region("5,8,10,10").unwrap();
        assert_eq!(intersection(&a, &b), Some(parse_region("5,8,5,2").unwrap()));
        assert_eq!(intersection(&a, &parse_region("10,0,3,3").unwrap()), None);
    }
}
