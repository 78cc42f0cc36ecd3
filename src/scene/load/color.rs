//! Readers of colours `{ r; g; b; }` under the colour rule, and of light quantities that are a
//! number or an RGB triple.
//!
//! The colour rule: when every component is written as an integer the colour is on the 0-255
//! scale; otherwise the components are linear values used as given (an emitter may exceed 1).

use super::diags::Diags;
use super::group::Group;
use super::values::{self, Bound};
use crate::config::{Value, ValueKind};
use glam::Vec3;

/// A colour by the colour rule, every component ≥ 0; `key` names it in messages.
pub fn color(v: &Value, d: &mut Diags, key: &str) -> Option<Vec3> {
    let mut g = Group::of(v, format!("colour `{key}`"), d)?;
    let r = g.require("r", d);
    let gr = g.require("g", d);
    let b = g.require("b", d);
    g.finish(d);
    let (r, gr, b) = (r?, gr?, b?);
    let all_integers = [r, gr, b]
        .iter()
        .all(|c| matches!(c.kind, ValueKind::Int(_) | ValueKind::Int64(_)));
    if all_integers {
        let r8 = values::int_in(&r, d, "r", 0, 255);
        let g8 = values::int_in(&gr, d, "g", 0, 255);
        let b8 = values::int_in(&b, d, "b", 0, 255);
        let (r8, g8, b8) = (r8?, g8?, b8?);
        if r8 <= 1 && g8 <= 1 && b8 <= 1 && r8 + g8 + b8 > 0 {
            d.warn(
                v.span,
                format!(
                    "colour `{key}` is almost black: integer components are on the 0-255 scale"
                ),
                "read as 0-255",
                "write 1.0 rather than 1 for a full linear component",
            );
        }
        return Some(Vec3::new(r8 as f32, g8 as f32, b8 as f32) / 255.0);
    }
    let r = values::bounded(&r, d, "r", Bound::NonNegative);
    let gr = values::bounded(&gr, d, "g", Bound::NonNegative);
    let b = values::bounded(&b, d, "b", Bound::NonNegative);
    Some(Vec3::new(r?, gr?, b?))
}

/// An albedo: a colour whose components above 1 are allowed with a warning, since such a
/// surface reflects more light than it receives.
pub fn albedo(v: &Value, d: &mut Diags, key: &str) -> Option<Vec3> {
    let c = color(v, d, key)?;
    if c.max_element() > 1.0 {
        d.warn(
            v.span,
            format!("colour `{key}` has a component above 1"),
            "reflects more light than it receives",
            "an albedo above 1 adds energy at every bounce; only emitters should exceed 1",
        );
    }
    Some(c)
}

/// A light quantity (intensity, irradiance): a number for grey, or `{ r; g; b; }` read as
/// given, without the 0-255 rule (it is an amount of light, not a colour). Components ≥ 0.
pub fn quantity(v: &Value, d: &mut Diags, key: &str) -> Option<Vec3> {
    if let ValueKind::Group(_) = v.kind {
        let mut g = Group::of(v, format!("`{key}`"), d)?;
        let r = g.req("r", d, |v, d| {
            values::bounded(v, d, "r", Bound::NonNegative)
        });
        let gr = g.req("g", d, |v, d| {
            values::bounded(v, d, "g", Bound::NonNegative)
        });
        let b = g.req("b", d, |v, d| {
            values::bounded(v, d, "b", Bound::NonNegative)
        });
        g.finish(d);
        return Some(Vec3::new(r?, gr?, b?));
    }
    values::bounded(v, d, key, Bound::NonNegative).map(Vec3::splat)
}

/// The background radiance `ambient`: a number for grey (used as given), or a colour under
/// the colour rule.
pub fn ambient(v: &Value, d: &mut Diags) -> Option<Vec3> {
    if let ValueKind::Group(_) = v.kind {
        return color(v, d, "ambient");
    }
    values::bounded(v, d, "ambient", Bound::NonNegative).map(Vec3::splat)
}
