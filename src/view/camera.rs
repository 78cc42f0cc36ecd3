//! Moving the camera with the mouse and keys: orbit around the point looked at, look around
//! from the eye, move towards the point looked at, and fly. Each move changes a scene camera,
//! which `layout` lays out as for a render. The page of `serve` moves its camera the same way.

use crate::scene::Camera;
use glam::{Quat, Vec3};

/// Radians per pixel of mouse motion.
pub const TURN_PER_PIXEL: f32 = 0.005;
/// A fly step, as a fraction of the distance to the point looked at.
pub const FLY_STEP: f32 = 0.05;
/// A wheel step scales the distance to the point looked at by this.
pub const DOLLY_STEP: f32 = 0.9;
/// How close to the up axis a view may turn (radians).
const POLE: f32 = 0.02;

/// `offset` turned by `yaw` about `up` and by `pitch` about the offset's right, unless the
/// pitch would bring it within `POLE` of the up axis.
fn turn(offset: Vec3, up: Vec3, yaw: f32, pitch: f32) -> Vec3 {
    let up = up.normalize_or(Vec3::Y);
    let turned = Quat::from_axis_angle(up, yaw) * offset;
    let right = turned.cross(up).normalize_or_zero();
    if right == Vec3::ZERO {
        return turned;
    }
    let pitched = Quat::from_axis_angle(right, pitch) * turned;
    let angle = pitched.normalize_or_zero().dot(up).clamp(-1.0, 1.0).acos();
    if angle > POLE && angle < std::f32::consts::PI - POLE {
        pitched
    } else {
        turned
    }
}

/// Orbits the eye around the point looked at by a mouse motion of (dx, dy) pixels.
pub fn orbit(camera: &mut Camera, dx: f32, dy: f32) {
    let offset = camera.look_from - camera.look_at;
    let turned = turn(
        offset,
        camera.up,
        -dx * TURN_PER_PIXEL,
        -dy * TURN_PER_PIXEL,
    );
    camera.look_from = camera.look_at + turned;
}

/// Turns the view about the eye by a mouse motion of (dx, dy) pixels.
pub fn look(camera: &mut Camera, dx: f32, dy: f32) {
    let offset = camera.look_at - camera.look_from;
    let turned = turn(offset, camera.up, -dx * TURN_PER_PIXEL, dy * TURN_PER_PIXEL);
    camera.look_at = camera.look_from + turned;
}

/// Moves the eye towards the point looked at (`steps` > 0) or away from it.
pub fn dolly(camera: &mut Camera, steps: f32) {
    let offset = camera.look_from - camera.look_at;
    let scaled = offset * DOLLY_STEP.powf(steps);
    if scaled.length() > 1e-6 * offset.length().max(1e-6) {
        camera.look_from = camera.look_at + scaled;
    }
}

/// Flies eye and point looked at together: `forward`, `right` and `up` in steps (`fast`:
/// five times as far).
pub fn fly(camera: &mut Camera, forward: f32, right: f32, up: f32, fast: bool) {
    let view = camera.look_at - camera.look_from;
    let step = FLY_STEP * view.length() * if fast { 5.0 } else { 1.0 };
    let f = view.normalize_or_zero();
    let r = f.cross(camera.up).normalize_or_zero();
    let u = camera.up.normalize_or_zero();
    let motion = (f * forward + r * right + u * up) * step;
    camera.look_from += motion;
    camera.look_at += motion;
}

/// Narrows (`factor` < 1) or widens the vertical field of view, within (1°, 170°).
pub fn zoom(camera: &mut Camera, factor: f32) {
    camera.vfov_degrees = (camera.vfov_degrees * factor).clamp(1.0, 170.0);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera {
            width: 16,
            height: 9,
            samples: 1,
            look_from: Vec3::new(0.0, 0.0, 10.0),
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            vfov_degrees: 40.0,
            aspect_ratio: 16.0 / 9.0,
            aperture: 0.0,
            focus_distance: 10.0,
            max_depth: 5,
            seed: 0,
            shutter: [0.0, 1.0],
            path: crate::scene::CameraPath::STILL,
        }
    }

    #[test]
    fn orbiting_keeps_the_distance_and_never_crosses_the_pole() {
        let mut c = camera();
        orbit(&mut c, 100.0, 0.0);
        assert!((c.look_from.length() - 10.0).abs() < 1e-4);
        assert!(c.look_from.x < 0.0, "{:?}", c.look_from);
        for _ in 0..100 {
            orbit(&mut c, 0.0, 50.0);
        }
        assert!(c.basis().is_ok(), "never parallel to up: {:?}", c.look_from);
        assert!((c.look_from.length() - 10.0).abs() < 1e-3);
    }

    #[test]
    fn flying_moves_both_points_and_dolly_keeps_the_point_looked_at() {
        let mut c = camera();
        fly(&mut c, 1.0, 0.0, 0.0, false);
        assert!((c.look_from - Vec3::new(0.0, 0.0, 9.5)).length() < 1e-5);
        assert!((c.look_at - Vec3::new(0.0, 0.0, -0.5)).length() < 1e-5);
        let mut c = camera();
        dolly(&mut c, 1.0);
        assert!((c.look_from.z - 9.0).abs() < 1e-5 && c.look_at == Vec3::ZERO);
        look(&mut c, 10.0, 0.0);
        assert_eq!(c.look_from.z, 9.0);
        zoom(&mut c, 100.0);
        assert_eq!(c.vfov_degrees, 170.0);
    }
}
