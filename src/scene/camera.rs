//! The camera: a thin lens looking from `look_from` to `look_at`, as in "Ray Tracing in One
//! Weekend" (vertical field of view, aperture is the lens diameter, focus distance).

use glam::Vec3;

/// The camera and the render settings that travel with it in a scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// Image width in pixels (`resolution.width`, default 1920).
    pub width: u32,
    /// Image height in pixels (`resolution.height`, default 1080).
    pub height: u32,
    /// Samples per pixel (`samples`, default 10).
    pub samples: u32,
    /// Eye position (`look_from`).
    pub look_from: Vec3,
    /// Point looked at (`look_at`).
    pub look_at: Vec3,
    /// Up direction, need not be unit or orthogonal to the view direction (`up`).
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180) (`fieldOfView`, default 72).
    pub vfov_degrees: f32,
    /// Viewport width / height (`aspectRatio`, default 16/9).
    pub aspect_ratio: f32,
    /// Lens diameter in scene units; 0 is a pinhole (`aperture`, default 0).
    pub aperture: f32,
    /// Distance from `look_from` to the plane in perfect focus (`diskToFocus`, default 10).
    pub focus_distance: f32,
    /// Longest path, in bounces, before it is cut (`maxDepth`, default 50).
    pub max_depth: u32,
    /// Seed of the counter-based random numbers (`seed`, default 0).
    pub seed: u32,
}
