//! Motion blur's keys: the camera's `shutter = [open, close]` and a primitive's or mesh entry's
//! `velocity = { x; y; z; }` (scene units per unit of time; missing components are 0).

use super::diags::Diags;
use super::values;
use crate::config::{Value, ValueKind};
use crate::scene::limits::{MAX_SPEED, MAX_TIME};
use glam::Vec3;

/// `shutter = [open, close]`: two numbers within ±`MAX_TIME`, open ≤ close.
pub fn shutter(v: &Value, d: &mut Diags) -> Option<[f32; 2]> {
    let items: Vec<Value> = match &v.kind {
        ValueKind::Array(items) | ValueKind::List(items) => items.iter().collect(),
        _ => Vec::new(),
    };
    if items.len() != 2 {
        d.error(
            v.span,
            format!(
                "`shutter` must be an array of two times [open, close], found {}",
                describe(v, items.len())
            ),
            "expected [open, close]",
        );
        return None;
    }
    let open = time(&items[0], d);
    let close = time(&items[1], d);
    let (open, close) = (open?, close?);
    if close < open {
        d.error(
            items[1].span,
            format!("the shutter closes before it opens: close {close} < open {open}"),
            "must be at least the opening time",
        );
        return None;
    }
    Some([open, close])
}

/// What a `shutter` value that is not two items is, for the message.
fn describe(v: &Value, len: usize) -> String {
    match v.kind {
        ValueKind::Array(_) | ValueKind::List(_) => format!("{len} items"),
        _ => values::a(v),
    }
}

/// One shutter time.
fn time(v: &Value, d: &mut Diags) -> Option<f32> {
    let t = values::float(v, d)?;
    if t.abs() > MAX_TIME {
        d.error(
            v.span,
            format!("a shutter time must lie within ±{MAX_TIME:e}, found {t}"),
            "out of range",
        );
        return None;
    }
    Some(t)
}

/// `velocity = { x; y; z; }`, each component within ±`MAX_SPEED`.
pub fn velocity(v: &Value, d: &mut Diags) -> Option<Vec3> {
    let velocity = values::vec3(v, d, "`velocity`", Some(0.0))?;
    if velocity.abs().max_element() > MAX_SPEED {
        d.error(
            v.span,
            format!("`velocity` must stay within ±{MAX_SPEED:e} per component, found {velocity}"),
            "too fast",
        );
        return None;
    }
    Some(velocity)
}
