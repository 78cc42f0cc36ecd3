//! Readers of single values: numbers (an integer is accepted where a float is wanted, never the
//! reverse), bounded numbers, names (quoted, or bare with a warning) and x/y/z vectors.
//!
//! Each reader records what is wrong with a value at the value's own span and returns `None`;
//! it knows which scene key it reads only through the `key` it is given for messages.

use super::diags::Diags;
use super::group::Group;
use crate::config::{Value, ValueKind};
use glam::Vec3;

pub use crate::scene::limits::MAX_COORDINATE;

/// Whether every component of `v` is finite and within `MAX_COORDINATE` of 0.
pub fn within_world(v: Vec3) -> bool {
    v.is_finite() && v.abs().max_element() <= MAX_COORDINATE
}

/// A condition a number must meet, with the words that explain it.
#[derive(Debug, Clone, Copy)]
pub enum Bound {
    /// Any finite number.
    Any,
    /// Greater than 0.
    Positive,
    /// 0 or more.
    NonNegative,
    /// In the closed interval [0, 1].
    Unit,
    /// In the open interval (lo, hi).
    Open(f32, f32),
}

impl Bound {
    fn holds(self, x: f32) -> bool {
        match self {
            Bound::Any => true,
            Bound::Positive => x > 0.0,
            Bound::NonNegative => x >= 0.0,
            Bound::Unit => (0.0..=1.0).contains(&x),
            Bound::Open(lo, hi) => lo < x && x < hi,
        }
    }

    fn words(self) -> String {
        match self {
            Bound::Any => "be finite".to_string(),
            Bound::Positive => "be greater than 0".to_string(),
            Bound::NonNegative => "not be negative".to_string(),
            Bound::Unit => "be between 0 and 1".to_string(),
            Bound::Open(lo, hi) => format!("be greater than {lo} and less than {hi}"),
        }
    }
}

/// The type of a value with its article, for messages: "an int", "a string".
pub fn a(v: &Value) -> String {
    let name = v.type_name();
    let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{article} {name}")
}

/// A number where a float is wanted: an int, a 64-bit int or a float, finite in f32.
pub fn float(v: &Value, d: &mut Diags) -> Option<f32> {
    let x = match v.kind {
        ValueKind::Int(i) => i as f32,
        ValueKind::Int64(i) => i as f32,
        ValueKind::Float(f) => f as f32,
        _ => {
            d.error(
                v.span,
                format!("expected a number, found {}", a(v)),
                "expected a number",
            );
            return None;
        }
    };
    if !x.is_finite() {
        d.error(
            v.span,
            "number out of range: it does not fit in a 32-bit float",
            "not a finite 32-bit float",
        );
        return None;
    }
    Some(x)
}

/// A number that must meet `bound`; `key` names it in the message.
pub fn bounded(v: &Value, d: &mut Diags, key: &str, bound: Bound) -> Option<f32> {
    let x = float(v, d)?;
    if !bound.holds(x) {
        d.error(
            v.span,
            format!("`{key}` must {}, found {x}", bound.words()),
            format!("must {}", bound.words()),
        );
        return None;
    }
    Some(x)
}

/// An integer in `[min, max]`; a float is an error even when it has no fraction, as libconfig
/// types them apart.
pub fn int_in(v: &Value, d: &mut Diags, key: &str, min: u32, max: u32) -> Option<u32> {
    int_checked(v, d, key, min, max, None)
}

/// `int_in` for a key with a documented maximum: beyond it, the error says why (`why`).
pub fn int_up_to(
    v: &Value,
    d: &mut Diags,
    key: &str,
    min: u32,
    max: u32,
    why: &str,
) -> Option<u32> {
    int_checked(v, d, key, min, max, Some(why))
}

fn int_checked(
    v: &Value,
    d: &mut Diags,
    key: &str,
    min: u32,
    max: u32,
    why: Option<&str>,
) -> Option<u32> {
    let n: i64 = match v.kind {
        ValueKind::Int(i) => i64::from(i),
        ValueKind::Int64(i) => i,
        ValueKind::Float(_) => {
            d.push_error(
                crate::config::Diagnostic::error(
                    v.span,
                    format!("`{key}` must be an integer, found a float"),
                )
                .with_label("expected an integer".to_string())
                .with_note("write the number without a decimal point or exponent".to_string()),
            );
            return None;
        }
        _ => {
            d.error(
                v.span,
                format!("`{key}` must be an integer, found {}", a(v)),
                "expected an integer",
            );
            return None;
        }
    };
    if n < i64::from(min) || n > i64::from(max) {
        let words = if max == u32::MAX {
            format!("be at least {min}")
        } else {
            format!("be between {min} and {max}")
        };
        let mut diagnostic =
            crate::config::Diagnostic::error(v.span, format!("`{key}` must {words}, found {n}"))
                .with_label(format!("must {words}"));
        if let Some(why) = why.filter(|_| n > i64::from(max)) {
            diagnostic = diagnostic.with_note(why.to_string());
        }
        d.push_error(diagnostic);
        return None;
    }
    // The range check above keeps `n` within `u32`.
    Some(n as u32)
}

/// A name: a string, or a bare word (accepted with a warning, as the format's own examples
/// write `name = Lambertian;` where libconfig wants `"Lambertian"`).
pub fn name(v: &Value, d: &mut Diags, key: &str) -> Option<String> {
    match &v.kind {
        ValueKind::String(s) => Some(s.to_string()),
        ValueKind::BareWord(w) => {
            d.warn(
                v.span,
                format!("unquoted string `{w}` for `{key}`"),
                "a bare word, not a string",
                format!("libconfig wants a string here: write \"{w}\""),
            );
            Some(w.to_string())
        }
        _ => {
            d.error(
                v.span,
                format!("`{key}` must be a string, found {}", a(v)),
                "expected a string",
            );
            None
        }
    }
}

/// A vector `{ x = ...; y = ...; z = ...; }`. With `default`, a missing component takes it;
/// without, every component is required.
pub fn vec3(v: &Value, d: &mut Diags, what: &str, default: Option<f32>) -> Option<Vec3> {
    let mut g = Group::of(v, what, d)?;
    let component = |g: &mut Group, key: &'static str, d: &mut Diags| match default {
        Some(x) => g.get(key).map_or(Some(x), |v| float(&v, d)),
        None => g.req(key, d, float),
    };
    let x = component(&mut g, "x", d);
    let y = component(&mut g, "y", d);
    let z = component(&mut g, "z", d);
    g.finish(d);
    Some(Vec3::new(x?, y?, z?))
}
