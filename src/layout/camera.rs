//! The camera record: the scene's thin-lens camera precomputed as in "Ray Tracing in One
//! Weekend" (v3). It knows nothing of pixels beyond the viewport's aspect ratio.

use super::{CameraRecord, LayoutError};
use crate::scene::Camera;

/// Precomputes the primary-ray frame of `camera`.
///
/// The viewport's shape comes from `aspect_ratio` (the scene format's `aspectRatio`, viewport
/// width / height), not from `width / height`: the scene warns when the two disagree, and the
/// image is then stretched, as in the books. With vertical field of view θ, `h = tan(θ/2)`, the
/// viewport is `2h` high and `aspect_ratio · 2h` wide at distance 1; the image plane sits at the
/// focus distance, so that the lens (radius `aperture / 2`) keeps that plane sharp. The corner is
/// stored relative to the eye (`CameraRecord::to_lower_left`).
pub fn camera_record(camera: &Camera) -> Result<CameraRecord, LayoutError> {
    let theta = camera.vfov_degrees.to_radians();
    let h = (theta / 2.0).tan();
    let viewport_height = 2.0 * h;
    let viewport_width = camera.aspect_ratio * viewport_height;

    let (u, v, w) = camera.basis().map_err(|_| LayoutError::DegenerateCamera)?;

    let origin = camera.look_from;
    let focus = camera.focus_distance;
    let horizontal = focus * viewport_width * u;
    let vertical = focus * viewport_height * v;
    // Relative to the origin: adding the origin here and subtracting it again for every ray,
    // as the books do, loses the direction's low bits to the origin's magnitude.
    let to_lower_left = -horizontal / 2.0 - vertical / 2.0 - focus * w;

    Ok(CameraRecord {
        origin: origin.to_array(),
        lens_radius: camera.aperture / 2.0,
        to_lower_left: to_lower_left.to_array(),
        horizontal: horizontal.to_array(),
        vertical: vertical.to_array(),
        u: u.to_array(),
        v: v.to_array(),
        shutter_open: camera.shutter[0],
        shutter_close: camera.shutter[1],
        ..Default::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn camera() -> Camera {
        Camera {
            width: 200,
            height: 100,
            samples: 1,
            look_from: Vec3::new(0.0, 0.0, 5.0),
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            vfov_degrees: 90.0,
            aspect_ratio: 2.0,
            aperture: 0.5,
            focus_distance: 5.0,
            max_depth: 10,
            seed: 0,
            shutter: [0.0, 1.0],
            path: crate::scene::CameraPath::STILL,
        }
    }

    #[test]
    fn looking_down_minus_z_with_a_90_degree_fov() {
        // tan(45°) = 1: the viewport is 2 high and 4 wide at distance 1, scaled by the focus
        // distance 5 to 10 × 20, centred on the look-at point 5 units ahead.
        let c = camera_record(&camera()).unwrap();
        let close = |a: [f32; 3], b: [f32; 3]| (Vec3::from(a) - Vec3::from(b)).length() < 1e-5;
        assert!(close(c.origin, [0.0, 0.0, 5.0]));
        assert!(close(c.horizontal, [20.0, 0.0, 0.0]), "{:?}", c.horizontal);
        assert!(close(c.vertical, [0.0, 10.0, 0.0]), "{:?}", c.vertical);
        assert!(
            close(c.to_lower_left, [-10.0, -5.0, -5.0]),
            "{:?}",
            c.to_lower_left
        );
        assert!(close(c.u, [1.0, 0.0, 0.0]));
        assert!(close(c.v, [0.0, 1.0, 0.0]));
        assert_eq!(c.lens_radius, 0.25);
    }

    #[test]
    fn the_centre_of_the_film_looks_at_look_at() {
        let mut cam = camera();
        cam.look_from = Vec3::new(3.0, 4.0, -2.0);
        cam.look_at = Vec3::new(-1.0, 0.5, 2.0);
        cam.up = Vec3::new(0.1, 1.0, 0.0);
        cam.focus_distance = (cam.look_from - cam.look_at).length();
        let c = camera_record(&cam).unwrap();
        let centre = Vec3::from(c.origin)
            + Vec3::from(c.to_lower_left)
            + 0.5 * Vec3::from(c.horizontal)
            + 0.5 * Vec3::from(c.vertical);
        assert!((centre - cam.look_at).length() < 1e-4, "{centre}");
    }

    #[test]
    fn a_camera_without_a_view_direction_is_an_error() {
        let mut cam = camera();
        cam.look_at = cam.look_from;
        assert_eq!(camera_record(&cam), Err(LayoutError::DegenerateCamera));
        let mut cam = camera();
        cam.up = Vec3::Z;
        assert_eq!(camera_record(&cam), Err(LayoutError::DegenerateCamera));
    }
}
