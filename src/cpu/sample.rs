//! One pixel sample's result. What becomes of an invalid radiance (NaN, infinite, negative) is
//! the film's rule (`crate::film::fixed`): the sample is dropped and counted there.

use super::features::Features;
use glam::Vec3;

/// The radiance a path carried to the camera, how many rays it cast (camera, bounce and
/// shadow rays), and its feature values (first-surface albedo, normal, depth, emission).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub radiance: Vec3,
    pub rays: u32,
    pub features: Features,
}
