//! `Rendered`: what one render call returns, the same for both backends: the film of the
//! request's region and what making it cost and found. It knows nothing of how it was made.

use crate::film::features::FeatureFilm;
use crate::film::Film;
use std::time::Duration;

/// A finished or cancelled render of one request.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The region's per-pixel sums and sample counts: every sample of the request, or on
    /// cancellation those of the passes completed (every pixel holds the same samples).
    pub film: Film,
    /// Rays the film's samples cast (camera, bounce and shadow rays).
    pub rays: u64,
    /// Samples whose radiance was NaN, infinite or negative: each was dropped (added as black,
    /// and counted in its pixel's samples). Zero in a correct renderer.
    pub invalid_samples: u64,
    /// BVH traversals whose stack overflowed: each skipped the part of the tree it could not
    /// hold, so geometry may be missing from the image. Zero for a tree within the stack.
    pub overflows: u64,
    /// The render stopped early on `Progress::cancel`.
    pub cancelled: bool,
    /// Wall-clock time of the render call (not the setup: upload, pipeline, thread pool).
    pub elapsed: Duration,
    /// The feature sums of the film's samples, when the request asked for them.
    pub features: Option<FeatureFilm>,
}

impl Rendered {
    /// The samples every pixel holds (the film is uniform: a render stops between passes).
    pub fn samples(&self) -> u32 {
        self.film.uniform_samples().unwrap_or(0)
    }
}
