//! The camera: a thin lens looking from `look_from` to `look_at`, as in "Ray Tracing in One
//! Weekend" (vertical field of view, aperture is the lens diameter, focus distance).

use super::CameraPath;
use glam::{DVec3, Vec3};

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
    /// Up direction, need not be unit or orthogonal to the view direction (`up`); any length
    /// above 0 gives the same image.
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
    /// The times the shutter opens and closes, open ≤ close (`shutter`, default
    /// `DEFAULT_SHUTTER`): each camera path's time is uniform between them, and a moving
    /// object is where it is at that time. The same for every frame of an animation.
    pub shutter: [f32; 2],
    /// The frames of an animation and the camera's motion across them (`frames`, `orbit`,
    /// `keyframes`); `CameraPath::STILL` for a still image. The fields above are the camera
    /// as written; `at_frame` gives the camera of one frame.
    pub path: CameraPath,
}

/// Why a camera has no image frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BasisError {
    /// `look_from` equals `look_at`: no viewing direction.
    NoView,
    /// `up` is the zero vector.
    NoUp,
    /// `up` is parallel to the viewing direction (within 10^-6 radians).
    UpParallel,
}

/// The shutter of a camera without `shutter`: open over [0, 1], the books' moving spheres'
/// interval (an object with `velocity` v moves by v while it is open).
pub const DEFAULT_SHUTTER: [f32; 2] = [0.0, 1.0];

impl Camera {
    /// Resizes the image to `width × height` keeping the shape of the file's pixels: the
    /// viewport's `aspect_ratio` is scaled by the change of the image's width/height, so square
    /// pixels stay square (and a file whose `aspectRatio` stretches its image stretches the new
    /// one alike). Either given alone keeps the width/height ratio, rounded to whole pixels
    /// within 1 and `max`.
    pub fn resize(&mut self, width: Option<u32>, height: Option<u32>, max: u32) {
        let (w, h) = (self.width as f64, self.height as f64);
        let keep = |x: f64| (x.round() as u32).clamp(1, max);
        let (width, height) = match (width, height) {
            (None, None) => return,
            (Some(width), Some(height)) => (width, height),
            (Some(width), None) => (width, keep(width as f64 * h / w)),
            (None, Some(height)) => (keep(height as f64 * w / h), height),
        };
        let pixel_aspect = self.aspect_ratio as f64 / (w / h);
        self.aspect_ratio = (pixel_aspect * width as f64 / height as f64) as f32;
        (self.width, self.height) = (width, height);
    }

    /// The camera's orthonormal frame (u rightward, v upward, w backward: from `look_at` toward
    /// `look_from`), as in "Ray Tracing in One Weekend". Computed in f64 from the f32 inputs,
    /// so that any `up` and view vector of non-zero length works, however short; the loader
    /// and `layout` both decide with it.
    pub fn basis(&self) -> Result<(Vec3, Vec3, Vec3), BasisError> {
        let view = self.look_from.as_dvec3() - self.look_at.as_dvec3();
        let up = self.up.as_dvec3();
        if view == DVec3::ZERO {
            return Err(BasisError::NoView);
        }
        if up == DVec3::ZERO {
            return Err(BasisError::NoUp);
        }
        // Unit vectors first (every f32 vector's length is a normal f64), then the angle.
        let w = view.normalize();
        let right = up.normalize().cross(w);
        if right.length() <= 1e-6 {
            return Err(BasisError::UpParallel);
        }
        let u = right.normalize();
        Ok((u.as_vec3(), w.cross(u).as_vec3(), w.as_vec3()))
    }
}
