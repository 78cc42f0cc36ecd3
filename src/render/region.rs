//! `Region`: a rectangle of pixels of the full image, the part of it a render covers. It knows
//! nothing of samples or films.

use std::fmt;

/// Columns `x..x + width` and rows `y..y + height` of the full image, row 0 at the top.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Region {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Region {
    /// The whole of a `width × height` image.
    pub fn full(width: u32, height: u32) -> Region {
        Region {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// The number of pixels.
    pub fn pixels(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// One past the last column, as a `u64` so that no region overflows it.
    pub fn right(&self) -> u64 {
        u64::from(self.x) + u64::from(self.width)
    }

    /// One past the last row.
    pub fn bottom(&self) -> u64 {
        u64::from(self.y) + u64::from(self.height)
    }

    /// Whether every pixel of `inner` is a pixel of this region.
    pub fn contains(&self, inner: &Region) -> bool {
        inner.x >= self.x
            && inner.y >= self.y
            && inner.right() <= self.right()
            && inner.bottom() <= self.bottom()
    }

    /// Whether the region holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.width == 0 || self.height == 0
    }
}

impl fmt::Display for Region {
    /// `W×H at (X, Y)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}×{} at ({}, {})",
            self.width, self.height, self.x, self.y
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn containment_is_by_pixels_and_never_overflows() {
        let image = Region::full(16, 9);
        assert!(image.contains(&image));
        let inner = Region {
            x: 4,
            y: 2,
            width: 12,
            height: 7,
        };
        assert!(image.contains(&inner) && !inner.contains(&image));
        let past = Region { width: 13, ..inner };
        assert!(!image.contains(&past));
        let huge = Region {
            x: u32::MAX,
            y: 0,
            width: u32::MAX,
            height: 1,
        };
        assert!(!image.contains(&huge));
        assert_eq!(huge.right(), 2 * u64::from(u32::MAX));
        assert_eq!(inner.pixels(), 84);
        assert_eq!(inner.to_string(), "12×7 at (4, 2)");
        assert!(Region::full(0, 3).is_empty() && !inner.is_empty());
    }
}
