//! The camera's path through an animation: the number of frames and how the camera moves over
//! them, still, on a turntable orbit, or between keyframes. Frame `n` of a scene is the scene
//! with `Camera::at_frame(n)`; nothing but the camera changes from frame to frame.

use super::Camera;
use glam::{DVec3, Vec3};

/// How many frames a scene has and how its camera moves across them.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraPath {
    /// Frames `0..frames` (`camera.frames`, default 1; with keyframes, the last keyframe's
    /// frame + 1).
    pub frames: u32,
    pub motion: Motion,
}

impl Default for CameraPath {
    fn default() -> CameraPath {
        CameraPath::STILL
    }
}

impl CameraPath {
    /// One frame, the camera as written.
    pub const STILL: CameraPath = CameraPath {
        frames: 1,
        motion: Motion::Still,
    };
}

/// The camera's motion.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Every frame is the camera as written.
    Still,
    /// A turntable: frame `n` is the camera turned by `degrees · n / frames` about the vertical
    /// line (parallel to Y) through `center`, counter-clockwise seen from above (`camera.orbit`).
    Orbit { degrees: f32, center: Vec3 },
    /// Keyframes (`camera.keyframes`), kept as one track per property.
    Keyframes(Tracks),
}

/// The keyframed values of each camera property: each moves linearly from one keyframe that
/// sets it to the next, and holds before the first and after the last; a property no keyframe
/// sets (an empty track) is the camera's own.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tracks {
    pub look_from: Track<Vec3>,
    pub look_at: Track<Vec3>,
    pub up: Track<Vec3>,
    pub vfov_degrees: Track<f32>,
    pub aperture: Track<f32>,
    pub focus_distance: Track<f32>,
}

impl Tracks {
    /// The number of keyframes: the distinct frames of every track's keys.
    pub fn keyframes(&self) -> usize {
        fn frames<T>(t: &Track<T>) -> impl Iterator<Item = u32> + '_ {
            t.keys.iter().map(|k| k.0)
        }
        let mut all: Vec<u32> = frames(&self.look_from)
            .chain(frames(&self.look_at))
            .chain(frames(&self.up))
            .chain(frames(&self.vfov_degrees))
            .chain(frames(&self.aperture))
            .chain(frames(&self.focus_distance))
            .collect();
        all.sort_unstable();
        all.dedup();
        all.len()
    }
}

/// One property's keyframes: (frame, value) in increasing frame order.
#[derive(Debug, Clone, PartialEq)]
pub struct Track<T> {
    pub keys: Vec<(u32, T)>,
}

impl<T> Default for Track<T> {
    fn default() -> Track<T> {
        Track { keys: Vec::new() }
    }
}

/// A value that moves linearly between keyframes.
pub trait Lerp: Copy {
    fn lerp_to(self, to: Self, t: f32) -> Self;
}

impl Lerp for f32 {
    fn lerp_to(self, to: f32, t: f32) -> f32 {
        self + (to - self) * t
    }
}

impl Lerp for Vec3 {
    fn lerp_to(self, to: Vec3, t: f32) -> Vec3 {
        self.lerp(to, t)
    }
}

impl<T: Lerp> Track<T> {
    /// The value at `frame`: `own` for an empty track, the first or last key's value outside
    /// the keys, linear between the two keys around it.
    pub fn at(&self, frame: u32, own: T) -> T {
        let after = self.keys.partition_point(|&(f, _)| f <= frame);
        match (
            after.checked_sub(1).map(|i| self.keys[i]),
            self.keys.get(after),
        ) {
            (None, None) => own,
            (Some((_, v)), None) => v,
            (None, Some(&(_, v))) => v,
            (Some((f0, v0)), Some(&(f1, v1))) => {
                v0.lerp_to(v1, (frame - f0) as f32 / (f1 - f0) as f32)
            }
        }
    }
}

impl Camera {
    /// The camera of frame `frame` of its path, itself still (`CameraPath::STILL`). The loader
    /// checks every frame's camera; a frame past the last continues the motion (an orbit) or
    /// holds the last keyframes.
    pub fn at_frame(&self, frame: u32) -> Camera {
        let mut camera = self.still();
        match &self.path.motion {
            Motion::Still => {}
            Motion::Orbit { degrees, center } => {
                let turn = f64::from(*degrees) * f64::from(frame) / f64::from(self.path.frames);
                let (sin, cos) = turn.to_radians().sin_cos();
                let about = |p: Vec3, c: DVec3| {
                    let d = p.as_dvec3() - c;
                    let turned = DVec3::new(cos * d.x + sin * d.z, d.y, -sin * d.x + cos * d.z);
                    (turned + c).as_vec3()
                };
                let c = center.as_dvec3();
                camera.look_from = about(self.look_from, c);
                camera.look_at = about(self.look_at, c);
                camera.up = about(self.up, DVec3::ZERO);
            }
            Motion::Keyframes(t) => {
                camera.look_from = t.look_from.at(frame, self.look_from);
                camera.look_at = t.look_at.at(frame, self.look_at);
                camera.up = t.up.at(frame, self.up);
                camera.vfov_degrees = t.vfov_degrees.at(frame, self.vfov_degrees);
                camera.aperture = t.aperture.at(frame, self.aperture);
                camera.focus_distance = t.focus_distance.at(frame, self.focus_distance);
            }
        }
        camera
    }

    /// The camera as written, without its path (a copy that leaves the keyframes behind).
    fn still(&self) -> Camera {
        Camera {
            width: self.width,
            height: self.height,
            samples: self.samples,
            look_from: self.look_from,
            look_at: self.look_at,
            up: self.up,
            vfov_degrees: self.vfov_degrees,
            aspect_ratio: self.aspect_ratio,
            aperture: self.aperture,
            focus_distance: self.focus_distance,
            max_depth: self.max_depth,
            seed: self.seed,
            shutter: self.shutter,
            path: CameraPath::STILL,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(path: CameraPath) -> Camera {
        Camera {
            width: 8,
            height: 8,
            samples: 1,
            look_from: Vec3::new(0.0, 1.0, -4.0),
            look_at: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            vfov_degrees: 40.0,
            aspect_ratio: 1.0,
            aperture: 0.0,
            focus_distance: 10.0,
            max_depth: 5,
            seed: 0,
            shutter: [0.0, 1.0],
            path,
        }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).abs().max_element() < 1e-5
    }

    #[test]
    fn an_orbit_turns_the_eye_about_the_vertical_through_its_centre() {
        let c = camera(CameraPath {
            frames: 4,
            motion: Motion::Orbit {
                degrees: 360.0,
                center: Vec3::new(0.0, 1.0, 0.0),
            },
        });
        let first = c.at_frame(0);
        assert_eq!(
            first,
            camera(CameraPath::STILL),
            "frame 0 is the camera as written"
        );
        // A quarter turn counter-clockwise seen from above (+Y): -z goes to -x.
        let quarter = c.at_frame(1);
        let at = quarter.look_from;
        assert!(close(at, Vec3::new(-4.0, 1.0, 0.0)), "{at}");
        assert!(close(quarter.look_at, c.look_at) && close(quarter.up, Vec3::Y));
        assert!(close(c.at_frame(2).look_from, Vec3::new(0.0, 1.0, 4.0)));
        assert!(close(c.at_frame(4).look_from, c.look_from), "a full turn");
        assert_eq!(quarter.path, CameraPath::STILL);
    }

    #[test]
    fn keyframes_move_each_property_between_the_keyframes_that_set_it() {
        let tracks = Tracks {
            look_from: Track {
                keys: vec![
                    (0, Vec3::new(0.0, 0.0, -4.0)),
                    (4, Vec3::new(4.0, 0.0, -4.0)),
                ],
            },
            vfov_degrees: Track {
                keys: vec![(2, 60.0), (4, 20.0)],
            },
            ..Default::default()
        };
        let c = camera(CameraPath {
            frames: 6,
            motion: Motion::Keyframes(tracks),
        });
        let f = |n| c.at_frame(n);
        assert_eq!(f(1).look_from, Vec3::new(1.0, 0.0, -4.0));
        assert_eq!(f(3).look_from, Vec3::new(3.0, 0.0, -4.0));
        assert_eq!(f(4).look_from, Vec3::new(4.0, 0.0, -4.0), "at a key");
        assert_eq!(
            f(5).look_from,
            Vec3::new(4.0, 0.0, -4.0),
            "held after the last"
        );
        // The field of view holds its first keyframe's value before it, then moves.
        assert_eq!((f(0).vfov_degrees, f(2).vfov_degrees), (60.0, 60.0));
        assert_eq!(f(3).vfov_degrees, 40.0);
        // Properties no keyframe sets are the camera's own.
        assert_eq!((f(3).look_at, f(3).aperture), (c.look_at, c.aperture));
    }

    #[test]
    fn a_still_camera_is_the_same_at_every_frame() {
        let path = CameraPath {
            frames: 3,
            motion: Motion::Still,
        };
        assert_eq!(camera(path).at_frame(2), camera(CameraPath::STILL));
    }
}
