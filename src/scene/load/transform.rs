//! The `transform` of a primitive: `translate`, `rotate`, `scale` and `FlipFace`, in the order
//! they are written, as a group or as a list of groups (so an operation can repeat).

use super::diags::Diags;
use super::group::{self, Group};
use super::values::{self, Bound};
use crate::config::{Value, ValueKind};
use crate::scene::Transform;
use glam::Vec3;

/// The operations a `transform` group may hold, for suggestions.
const OPERATIONS: [&str; 4] = ["translate", "rotate", "scale", "FlipFace"];

/// Reads `transform`: a group of operations, or a list of such groups read one after another.
pub fn transform(v: &Value, d: &mut Diags) -> Option<Vec<Transform>> {
    let errors_before = d.error_count();
    let mut ops = Vec::new();
    match &v.kind {
        ValueKind::Group(_) => operations(v, d, &mut ops),
        ValueKind::List(items) => {
            for item in items {
                operations(&item, d, &mut ops);
            }
        }
        _ => d.error(
            v.span,
            format!(
                "`transform` must be a group or a list of groups, found {}",
                values::a(v)
            ),
            "expected a group",
        ),
    }
    (d.error_count() == errors_before).then_some(ops)
}

/// Appends the operations of one group, in the order written.
fn operations(v: &Value, d: &mut Diags, ops: &mut Vec<Transform>) {
    let ValueKind::Group(settings) = &v.kind else {
        d.error(
            v.span,
            format!(
                "a `transform` entry must be a group, found {}",
                values::a(v)
            ),
            "expected a group",
        );
        return;
    };
    for setting in settings {
        let value = &setting.value;
        let op = match setting.name {
            "translate" => {
                values::vec3(value, d, "`translate`", Some(0.0)).map(Transform::Translate)
            }
            "rotate" => rotate(value, d).map(Transform::Rotate),
            "scale" => scale(value, d).map(Transform::Scale),
            "FlipFace" => flip_face(value, d).map(|()| Transform::FlipFace),
            _ => {
                group::unknown_key(&setting, "`transform`", &OPERATIONS, d);
                None
            }
        };
        ops.extend(op);
    }
}

/// `rotate = { degree; }` (about Y) or `rotate = { x; y; z; }` (degrees about X, then Y, then
/// Z; a missing one is 0). Mixing the two forms is an error.
fn rotate(v: &Value, d: &mut Diags) -> Option<Vec3> {
    let mut g = Group::of(v, "`rotate`", d)?;
    let degree = g.opt("degree", d, values::float);
    let degree_given = g.get("degree").is_some();
    let x = g.opt("x", d, values::float);
    let y = g.opt("y", d, values::float);
    let z = g.opt("z", d, values::float);
    let axes_given = ["x", "y", "z"].iter().any(|k| g.get(k).is_some());
    g.finish(d);
    if degree_given && axes_given {
        d.push_error(
            crate::config::Diagnostic::error(
                v.span,
                "`rotate` mixes `degree` with `x`, `y` or `z`".to_string(),
            )
            .with_label("two forms of rotation".to_string())
            .with_note(
                "`degree` alone rotates about Y; use either it or x/y/z degrees".to_string(),
            ),
        );
        return None;
    }
    if degree_given {
        return degree.map(|deg| Vec3::new(0.0, deg, 0.0));
    }
    Some(Vec3::new(
        x.unwrap_or(0.0),
        y.unwrap_or(0.0),
        z.unwrap_or(0.0),
    ))
}

/// `scale = { x; y; z; }` (a missing one is 1) or a single number for all three; no
/// component may be 0 (the transform must stay invertible). A negative one mirrors.
fn scale(v: &Value, d: &mut Diags) -> Option<Vec3> {
    let s = if matches!(v.kind, ValueKind::Group(_)) {
        values::vec3(v, d, "`scale`", Some(1.0))?
    } else {
        Vec3::splat(values::bounded(v, d, "scale", Bound::Any)?)
    };
    if s.x == 0.0 || s.y == 0.0 || s.z == 0.0 {
        d.error(
            v.span,
            format!("`scale` has a zero component ({}, {}, {})", s.x, s.y, s.z),
            "flattens the shape: the transform would not be invertible",
        );
        return None;
    }
    Some(s)
}

/// `FlipFace = {}`: an empty group.
fn flip_face(v: &Value, d: &mut Diags) -> Option<()> {
    let g = Group::of(v, "`FlipFace`", d)?;
    g.finish(d);
    Some(())
}
