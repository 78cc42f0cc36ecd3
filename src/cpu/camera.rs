//! Primary rays of the thin-lens camera (`CameraRecord`): a jittered point within the pixel, a
//! uniform point on the lens. Knows nothing of the scene beyond the camera and image size.
//!
//! The direction is built relative to the eye (the record's corner is relative to it), never as
//! the difference of two world positions: for a camera far from the world's origin that
//! difference keeps only the high bits of the direction, and the image falls into blocks of
//! pixels that share one direction. For a pinhole the direction is then a function of the
//! viewport's shape alone, whatever the focus distance that scales it.

use super::ray::Ray;
use super::rng::{random_f32, DIM_LENS_U, DIM_LENS_V, DIM_PIXEL_X, DIM_PIXEL_Y, DIM_TIME};
use super::sampling::disc;
use crate::layout::{CameraRecord, SceneHeader};
use glam::Vec3;

/// The camera ray of pixel (px, py), row py = 0 at the top, for the path of `key`, at a time
/// drawn uniformly within the shutter (exactly `shutter_open` for a shutter of no length).
pub fn camera_ray(camera: &CameraRecord, header: &SceneHeader, px: u32, py: u32, key: u32) -> Ray {
    let jx = random_f32(key, 0, DIM_PIXEL_X);
    let jy = random_f32(key, 0, DIM_PIXEL_Y);
    let s = (px as f32 + jx) / header.width as f32;
    // Film t runs upward, rows run downward.
    let t = 1.0 - (py as f32 + jy) / header.height as f32;
    let (dx, dy) = disc(
        random_f32(key, 0, DIM_LENS_U),
        random_f32(key, 0, DIM_LENS_V),
    );
    let offset = Vec3::from(camera.u) * (camera.lens_radius * dx)
        + Vec3::from(camera.v) * (camera.lens_radius * dy);
    let origin = Vec3::from(camera.origin) + offset;
    let d = Vec3::from(camera.to_lower_left)
        + Vec3::from(camera.horizontal) * s
        + Vec3::from(camera.vertical) * t
        - offset;
    let open = camera.shutter_open;
    let time = open + (camera.shutter_close - open) * random_f32(key, 0, DIM_TIME);
    Ray {
        origin,
        direction: d / d.length(),
        time,
    }
}
