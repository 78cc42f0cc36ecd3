//! The `camera` section: resolution, samples, the view, the lens, and the render extensions
//! `maxDepth` and `seed`, with the defaults of the format.

use super::diags::Diags;
use super::group::Group;
use super::values::{self, Bound};
use crate::config::{Span, Value, ValueKind};
use crate::scene::{BasisError, Camera, CameraPath};
use glam::Vec3;

use crate::scene::limits::{MAX_DEPTH, MAX_RESOLUTION, MAX_SAMPLES};

/// Why each maximum is what it is, for the note of an error beyond it.
const SAMPLES_WHY: &str =
    "more samples than this could saturate a pixel's 64-bit fixed-point sum of radiance";
const DEPTH_WHY: &str = "Russian roulette ends paths long before this many bounces";
const RESOLUTION_WHY: &str = "a larger image would not fit in memory or in a GPU's limits";

/// The relative difference between `aspectRatio` and `width / height` above which they are
/// said to disagree (pixels then are not square).
const ASPECT_TOLERANCE: f32 = 1e-3;

/// Reads the `camera` section.
pub fn camera(v: &Value, d: &mut Diags) -> Option<Camera> {
    let errors_before = d.error_count();
    let mut g = Group::of(v, "`camera`", d)?;

    let (width, height) = g.opt("resolution", d, resolution).unwrap_or((1920, 1080));
    let samples = g
        .opt("samples", d, |v, d| {
            values::int_up_to(v, d, "samples", 1, MAX_SAMPLES, SAMPLES_WHY)
        })
        .unwrap_or(10);
    let look_from = g.req("look_from", d, |v, d| {
        values::vec3(v, d, "`look_from`", None)
    });
    let look_at_value = g.require("look_at", d);
    let look_at = look_at_value.and_then(|v| values::vec3(&v, d, "`look_at`", None));
    let up_value = g.require("up", d);
    let up = up_value.and_then(|v| values::vec3(&v, d, "`up`", None));
    let vfov_degrees = g
        .opt("fieldOfView", d, |v, d| {
            values::bounded(v, d, "fieldOfView", Bound::Open(0.0, 180.0))
        })
        .unwrap_or(72.0);
    let aspect_value = g.get("aspectRatio");
    let aspect_ratio = aspect_value.and_then(|v| aspect(&v, d));
    let aperture = g
        .opt("aperture", d, |v, d| {
            values::bounded(v, d, "aperture", Bound::NonNegative)
        })
        .unwrap_or(0.0);
    let focus_distance = g
        .opt("diskToFocus", d, |v, d| {
            values::bounded(v, d, "diskToFocus", Bound::Positive)
        })
        .unwrap_or(10.0);
    let max_depth = g
        .opt("maxDepth", d, |v, d| {
            values::int_up_to(v, d, "maxDepth", 1, MAX_DEPTH, DEPTH_WHY)
        })
        .unwrap_or(50);
    let seed = g
        .opt("seed", d, |v, d| values::int_in(v, d, "seed", 0, u32::MAX))
        .unwrap_or(0);
    let shutter = g
        .opt("shutter", d, super::motion::shutter)
        .unwrap_or(crate::scene::DEFAULT_SHUTTER);
    let path = super::path::path(&mut g, look_at, d);
    let brace = g.brace();
    g.finish(d);

    // When `aspectRatio` is absent the viewport takes the image's shape, so pixels are square;
    // with the default resolution that is the format's stated default of 16/9.
    let image_aspect = width as f32 / height as f32;
    if let (Some(ratio), Some(value)) = (aspect_ratio, aspect_value) {
        if ((ratio - image_aspect) / image_aspect).abs() > ASPECT_TOLERANCE {
            d.warn(
                value.span,
                format!(
                    "aspectRatio {ratio} disagrees with the resolution {width}x{height} \
                     ({image_aspect})"
                ),
                "not width / height of the resolution",
                "the image will be stretched: its pixels will not be square",
            );
        }
    }

    let (look_from, look_at, up) = (look_from?, look_at?, up?);
    // The viewport's half-height at the focus distance, as the renderers will compute it.
    let half_height = (vfov_degrees.to_radians() / 2.0).tan() * focus_distance;
    let half_width = half_height * aspect_ratio.unwrap_or(image_aspect);
    let reach = [half_height, half_width, aperture, focus_distance];
    if ![look_from, look_at, up]
        .into_iter()
        .all(values::within_world)
        || !reach.iter().all(|x| x.abs() <= values::MAX_COORDINATE)
    {
        d.error(
            brace,
            format!(
                "the camera reaches too far: its positions, lens and viewport must stay within \
                 {:e} scene units",
                values::MAX_COORDINATE
            ),
            "out of range",
        );
    } else {
        basis_errors(look_from, look_at, up, [look_at_value, up_value], brace, d);
    }
    if d.error_count() > errors_before {
        return None;
    }
    let path = path?;
    let camera = Camera {
        width,
        height,
        samples,
        look_from,
        look_at,
        up,
        vfov_degrees,
        aspect_ratio: aspect_ratio.unwrap_or(image_aspect),
        aperture,
        focus_distance,
        max_depth,
        seed,
        shutter,
        path: path.path,
    };
    match path.at {
        Some(at) if !super::path::check_frames(&camera, at, d) => None,
        _ => Some(camera),
    }
}

/// Records an error when `look_from`, `look_at` and `up` give no image frame (the test
/// `layout` makes, `Camera::basis`), at `look_at` or `up` (`values`) or else at `brace`.
fn basis_errors(
    look_from: Vec3,
    look_at: Vec3,
    up: Vec3,
    values: [Option<Value>; 2],
    brace: Span,
    d: &mut Diags,
) {
    let probe = Camera {
        look_from,
        look_at,
        up,
        ..PROBE
    };
    let at = |v: Option<Value>| v.map_or(brace, |v| v.span);
    match probe.basis() {
        Ok(_) => {}
        Err(BasisError::NoView) => d.error(
            at(values[0]),
            "the camera looks at its own position: `look_from` equals `look_at`",
            "no viewing direction",
        ),
        Err(BasisError::NoUp) => d.error(
            at(values[1]),
            "`up` is the zero vector",
            "no up direction: any non-zero length will do",
        ),
        Err(BasisError::UpParallel) => d.error(
            at(values[1]),
            "`up` is parallel to the viewing direction (from `look_from` to `look_at`)",
            "cannot orient the image",
        ),
    }
}

/// A camera whose view is all that `basis_errors` reads.
const PROBE: Camera = Camera {
    width: 1,
    height: 1,
    samples: 1,
    look_from: Vec3::ZERO,
    look_at: Vec3::ZERO,
    up: Vec3::ZERO,
    vfov_degrees: 90.0,
    aspect_ratio: 1.0,
    aperture: 0.0,
    focus_distance: 1.0,
    max_depth: 1,
    seed: 0,
    shutter: [0.0, 1.0],
    path: CameraPath::STILL,
};

/// `resolution = { width; height; }`, both integers in [1, MAX_RESOLUTION].
fn resolution(v: &Value, d: &mut Diags) -> Option<(u32, u32)> {
    let mut g = Group::of(v, "`resolution`", d)?;
    let width = g.req("width", d, |v, d| {
        values::int_up_to(v, d, "width", 1, MAX_RESOLUTION, RESOLUTION_WHY)
    });
    let height = g.req("height", d, |v, d| {
        values::int_up_to(v, d, "height", 1, MAX_RESOLUTION, RESOLUTION_WHY)
    });
    g.finish(d);
    Some((width?, height?))
}

/// `aspectRatio = { width; height; }` (numbers > 0), or a single number > 0.
fn aspect(v: &Value, d: &mut Diags) -> Option<f32> {
    if !matches!(v.kind, ValueKind::Group(_)) {
        return values::bounded(v, d, "aspectRatio", Bound::Positive);
    }
    let mut g = Group::of(v, "`aspectRatio`", d)?;
    let width = g.req("width", d, |v, d| {
        values::bounded(v, d, "width", Bound::Positive)
    });
    let height = g.req("height", d, |v, d| {
        values::bounded(v, d, "height", Bound::Positive)
    });
    g.finish(d);
    let ratio = width? / height?;
    // Two finite positive numbers can still divide to infinity or zero in f32.
    if !(ratio.is_finite() && ratio > 0.0) {
        d.error(
            v.span,
            "`aspectRatio` is out of range",
            "width / height is not finite",
        );
        return None;
    }
    Some(ratio)
}
