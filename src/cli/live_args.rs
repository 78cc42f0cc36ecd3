//! The arguments `view` and `serve` share: the command line's changes to the scene's camera,
//! as `render` takes them.

use crate::live::Overrides;
use crate::scene::{MAX_RESOLUTION, MAX_SAMPLES};

/// `--width`, `--height`, `--spp`, `--seed`.
#[derive(Debug, Clone, clap::Args)]
pub struct LiveArgs {
    /// Samples per pixel to accumulate before pausing, instead of the scene's `samples`.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SAMPLES as i64))]
    pub spp: Option<u32>,
    /// Image width in pixels; given alone, the height follows the scene's width/height ratio.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    pub width: Option<u32>,
    /// Image height in pixels; given alone, the width follows the scene's width/height ratio.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    pub height: Option<u32>,
    /// Seed of the random numbers, instead of the scene's `seed`.
    #[arg(long)]
    pub seed: Option<u32>,
}

impl LiveArgs {
    pub fn overrides(&self) -> Overrides {
        Overrides {
            width: self.width,
            height: self.height,
            spp: self.spp,
            seed: self.seed,
        }
    }
}
