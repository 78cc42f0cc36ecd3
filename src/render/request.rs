//! `Request`: what a render is asked for, a range of absolute sample indices over a region of
//! the image. A full render is one request; a preview frame, a shard or a resumed render is
//! another range or region of the same image. It knows nothing of the backends.

use super::{Region, RenderError};
use crate::layout::SceneHeader;
use std::ops::Range;

/// Samples `samples` (absolute indices: sample `s` of a pixel is the same wherever and whenever
/// it is traced) of every pixel of `region`; with `features`, the feature buffers of the same
/// samples too (`Rendered::features`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    pub samples: Range<u32>,
    pub region: Region,
    pub features: bool,
}

impl Request {
    /// The whole render the scene asks for: samples `0..header.samples` of the full image.
    pub fn full(header: &SceneHeader) -> Request {
        Request {
            samples: 0..header.samples,
            region: Region::full(header.width, header.height),
            features: false,
        }
    }

    /// The paths (pixel samples) the request traces.
    pub fn paths(&self) -> u64 {
        self.region.pixels() * self.samples.len() as u64
    }

    /// Checks that the region is a non-empty part of a `width × height` image and the range is
    /// not reversed.
    pub fn check(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let image = Region::full(width, height);
        if self.region.is_empty() || !image.contains(&self.region) {
            return Err(RenderError::Region {
                region: self.region,
                width,
                height,
            });
        }
        if self.samples.start > self.samples.end {
            return Err(RenderError::Samples {
                start: self.samples.start,
                end: self.samples.end,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_region_outside_the_image_or_a_reversed_range_is_refused() {
        let header = SceneHeader {
            width: 16,
            height: 9,
            samples: 4,
            ..Default::default()
        };
        let full = Request::full(&header);
        assert_eq!(full.paths(), 16 * 9 * 4);
        assert!(full.check(16, 9).is_ok());
        let outside = Request {
            region: Region {
                x: 8,
                y: 0,
                width: 9,
                height: 9,
            },
            ..full.clone()
        };
        assert_eq!(
            outside.check(16, 9).unwrap_err().to_string(),
            "render: the region 9×9 at (8, 0) is not a non-empty part of the 16×9 image"
        );
        let empty = Request {
            region: Region::full(0, 9),
            ..full.clone()
        };
        assert!(empty.check(16, 9).is_err());
        #[allow(clippy::reversed_empty_ranges)]
        let reversed = Request {
            samples: 5..2,
            ..full
        };
        assert_eq!(
            reversed.check(16, 9).unwrap_err().to_string(),
            "render: the sample range 5..2 is reversed"
        );
    }
}
