//! The camera's path in the `camera` section: `frames` (how many), and at most one motion,
//! `orbit = { degrees; center; }` (a turntable) or `keyframes = ( { frame; ... }, ... )`; then
//! a check that the camera of every frame has an image frame and stays within the world.

use super::diags::Diags;
use super::group::Group;
use super::values::{self, Bound};
use crate::config::{Diagnostic, Span, Value, ValueKind};
use crate::scene::limits::MAX_FRAMES;
use crate::scene::{BasisError, Camera, CameraPath, Motion, Track, Tracks};
use glam::Vec3;

const FRAMES_WHY: &str = "the loader checks the camera of every frame; more frames than this \
                          (twelve hours at 24 frames a second) is more likely a typing mistake";

/// The path read from the camera group, and the name of its motion's key (where an error in
/// one of its frames is reported).
pub struct Read {
    pub path: CameraPath,
    pub at: Option<Span>,
}

/// Reads `frames`, `orbit` and `keyframes` from the camera group; `look_at` is the orbit's
/// default centre. None when any of them has an error (recorded).
pub fn path(g: &mut Group, look_at: Option<Vec3>, d: &mut Diags) -> Option<Read> {
    let errors_before = d.error_count();
    let frames_value = g.get("frames");
    let frames =
        frames_value.and_then(|v| values::int_up_to(&v, d, "frames", 1, MAX_FRAMES, FRAMES_WHY));
    let orbit_setting = g.setting("orbit");
    let orbit_value = orbit_setting.map(|s| s.value);
    let orbit = orbit_value.and_then(|v| orbit(&v, look_at.unwrap_or(Vec3::ZERO), d));
    let keys_setting = g.setting("keyframes");
    let keys_value = keys_setting.map(|s| s.value);
    let keys = keys_value.and_then(|v| keyframes(&v, d));
    if let (Some(_), Some(k)) = (orbit_value, keys_setting) {
        d.error(
            k.name_span,
            "`keyframes` and `orbit` both move the camera",
            "give one of them",
        );
    }
    if d.error_count() > errors_before {
        return None;
    }
    let at = orbit_setting.or(keys_setting).map(|s| s.name_span);
    let path = match (orbit, keys) {
        (Some(motion), _) => {
            let Some(frames) = frames else {
                let v = orbit_value.expect("read above");
                d.push_error(
                    Diagnostic::error(v.span, "an `orbit` needs `frames`".to_string())
                        .with_label("over how many frames?".to_string())
                        .with_note(
                            "give `frames` in `camera`: the orbit turns by `degrees` over them"
                                .to_string(),
                        ),
                );
                return None;
            };
            CameraPath { frames, motion }
        }
        (None, Some((tracks, last, last_span))) => {
            let frames = frames.unwrap_or(last + 1);
            if last >= frames {
                d.error(
                    last_span,
                    format!(
                        "a keyframe at frame {last} is past the animation's {frames} frames \
                         (0 to {})",
                        frames - 1
                    ),
                    "past the last frame",
                );
                return None;
            }
            CameraPath {
                frames,
                motion: Motion::Keyframes(tracks),
            }
        }
        (None, None) => {
            let frames = frames.unwrap_or(1);
            if let (true, Some(v)) = (frames > 1, frames_value) {
                d.warn(
                    v.span,
                    format!("{frames} frames but no `orbit` or `keyframes`"),
                    "every frame is the same image",
                    "give the camera an `orbit` or `keyframes` to move it",
                );
            }
            CameraPath {
                frames,
                motion: Motion::Still,
            }
        }
    };
    Some(Read { path, at })
}

/// `orbit = { degrees = 360.0; center = { x; y; z; }; }`, both optional: a full turn about the
/// vertical through `look_at` by default.
fn orbit(v: &Value, look_at: Vec3, d: &mut Diags) -> Option<Motion> {
    let mut g = Group::of(v, "`orbit`", d)?;
    let degrees = g.get("degrees").map(|v| values::float(&v, d));
    let center = g
        .get("center")
        .map(|v| values::vec3(&v, d, "`center`", None));
    g.finish(d);
    Some(Motion::Orbit {
        degrees: degrees.unwrap_or(Some(360.0))?,
        center: center.unwrap_or(Some(look_at))?,
    })
}

/// `keyframes = ( { frame = 0; look_from = ...; }, ... )`: the tracks, the last keyframe's
/// frame and where it is written.
fn keyframes(v: &Value, d: &mut Diags) -> Option<(Tracks, u32, Span)> {
    let items: Vec<Value> = match &v.kind {
        ValueKind::List(items) if !items.is_empty() => items.iter().collect(),
        ValueKind::Group(_) => vec![*v],
        _ => {
            d.push_error(
                Diagnostic::error(
                    v.span,
                    format!(
                        "`keyframes` must be a list of keyframes ( {{ frame = 0; ... }}, ... ), \
                         found {}",
                        describe(v)
                    ),
                )
                .with_label("expected a list of groups".to_string())
                .with_note(
                    "each keyframe is a group with its `frame` and the camera keys it sets"
                        .to_string(),
                ),
            );
            return None;
        }
    };
    let mut tracks = Tracks::default();
    let mut last: Option<(u32, Span)> = None;
    let mut ok = true;
    for item in items {
        match keyframe(&item, &mut tracks, d) {
            Some((frame, span)) => {
                if let Some((before, _)) = last.filter(|&(before, _)| frame <= before) {
                    d.push_error(
                        Diagnostic::error(
                            span,
                            format!("keyframe frames must increase: frame {frame} follows frame {before}"),
                        )
                        .with_label("not after the keyframe before it".to_string())
                        .with_note("list the keyframes in frame order, one per frame".to_string()),
                    );
                    ok = false;
                }
                last = Some((frame, span));
            }
            None => ok = false,
        }
    }
    let (frame, span) = last?;
    ok.then_some((tracks, frame, span))
}

/// `a list`, `an empty list`, `an int`, for the message on a `keyframes` of the wrong shape.
fn describe(v: &Value) -> String {
    match &v.kind {
        ValueKind::List(items) | ValueKind::Array(items) if items.is_empty() => {
            format!("an empty {}", v.type_name())
        }
        _ => values::a(v),
    }
}

/// One keyframe: its `frame` and the properties it sets, pushed onto `tracks`; its frame and
/// the frame value's span.
fn keyframe(v: &Value, tracks: &mut Tracks, d: &mut Diags) -> Option<(u32, Span)> {
    let errors_before = d.error_count();
    let mut g = Group::of(v, "a keyframe", d)?;
    let frame_value = g.require("frame", d);
    let frame = frame_value.and_then(|v| values::int_in(&v, d, "frame", 0, MAX_FRAMES - 1));
    let vector = |g: &mut Group, key: &'static str, d: &mut Diags| {
        g.get(key)
            .map(|v| values::vec3(&v, d, &format!("`{key}`"), None))
    };
    let number = |g: &mut Group, key: &'static str, bound: Bound, d: &mut Diags| {
        g.get(key).map(|v| values::bounded(&v, d, key, bound))
    };
    let look_from = vector(&mut g, "look_from", d);
    let look_at = vector(&mut g, "look_at", d);
    let up = vector(&mut g, "up", d);
    let fov = number(&mut g, "fieldOfView", Bound::Open(0.0, 180.0), d);
    let aperture = number(&mut g, "aperture", Bound::NonNegative, d);
    let focus = number(&mut g, "diskToFocus", Bound::Positive, d);
    let brace = g.brace();
    g.finish(d);
    let set = [look_from, look_at, up]
        .iter()
        .filter(|x| x.is_some())
        .count()
        + [fov, aperture, focus]
            .iter()
            .filter(|x| x.is_some())
            .count();
    if set == 0 {
        d.push_error(
            Diagnostic::error(brace, "a keyframe that sets nothing".to_string())
                .with_label("no camera key here".to_string())
                .with_note(
                    "a keyframe sets any of `look_from`, `look_at`, `up`, `fieldOfView`, \
                     `aperture`, `diskToFocus`"
                        .to_string(),
                ),
        );
    }
    let (frame, frame_value) = (frame?, frame_value?);
    if d.error_count() > errors_before {
        return None;
    }
    push(&mut tracks.look_from, frame, look_from);
    push(&mut tracks.look_at, frame, look_at);
    push(&mut tracks.up, frame, up);
    push(&mut tracks.vfov_degrees, frame, fov);
    push(&mut tracks.aperture, frame, aperture);
    push(&mut tracks.focus_distance, frame, focus);
    Some((frame, frame_value.span))
}

/// Adds a keyframe's value (read without error) to its track.
fn push<T>(track: &mut Track<T>, frame: u32, value: Option<Option<T>>) {
    if let Some(Some(value)) = value {
        track.keys.push((frame, value));
    }
}

/// Records an error at `at` (the `orbit` or `keyframes` key) for the first frame whose camera
/// has no image frame or leaves the world; true when every frame is fine.
pub fn check_frames(camera: &Camera, at: Span, d: &mut Diags) -> bool {
    let motion = match camera.path.motion {
        Motion::Orbit { .. } => "the orbit",
        _ => "the keyframes",
    };
    for frame in 0..camera.path.frames {
        let c = camera.at_frame(frame);
        let half_height = (c.vfov_degrees.to_radians() / 2.0).tan() * c.focus_distance;
        let reach = [half_height, half_height * c.aspect_ratio, c.aperture];
        let problem = if ![c.look_from, c.look_at, c.up]
            .into_iter()
            .all(values::within_world)
            || !reach.iter().all(|x| x.abs() <= values::MAX_COORDINATE)
        {
            Some(format!(
                "the camera reaches too far: its positions, lens and viewport must stay within \
                 {:e} scene units",
                values::MAX_COORDINATE
            ))
        } else {
            match c.basis() {
                Ok(_) => None,
                Err(BasisError::NoView) => {
                    Some("`look_from` equals `look_at`: the camera has no view".to_string())
                }
                Err(BasisError::NoUp) => Some("`up` is the zero vector".to_string()),
                Err(BasisError::UpParallel) => {
                    Some("`up` is parallel to the viewing direction".to_string())
                }
            }
        };
        if let Some(problem) = problem {
            d.push_error(
                Diagnostic::error(at, format!("at frame {frame} of {motion}, {problem}"))
                    .with_label(format!("frame {frame} of this path"))
                    .with_note(
                        "every frame's camera must be one a still scene could have".to_string(),
                    ),
            );
            return false;
        }
    }
    true
}
