//! `to_json`: the value tree as the JSON of `raytracer parse --json`.
//!
//! Each setting is `{"name", "type", "line", "value"}`, aggregates carry `"children"` instead
//! of `"value"`, elements of arrays and lists have `"name": null`, and the root is the top-level
//! group with `"name": null` and `"line": 0` (it has no line, as in libconfig). A setting's line
//! is that of its name, an element's that of its first character. A float that JSON cannot
//! represent is the string `"inf"` or `"-inf"` (a literal beyond the range of f64, which
//! libconfig reads as an infinity, as C's `atof` does).

use super::sources::Sources;
use super::value::{Setting, Value, ValueKind};
use super::Document;
use serde_json::{json, Map, Value as Json};

/// The JSON form of `doc` (see the module documentation).
pub fn to_json(doc: &Document) -> Json {
    let children = doc
        .root()
        .iter()
        .map(|s| setting(&s, &doc.sources))
        .collect();
    json!({"name": null, "type": "group", "line": 0, "children": Json::Array(children)})
}

fn setting(s: &Setting, sources: &Sources) -> Json {
    node(
        Json::String(s.name.to_owned()),
        sources.line(s.name_span),
        &s.value,
        sources,
    )
}

fn node(name: Json, line: u32, value: &Value, sources: &Sources) -> Json {
    let mut object = Map::new();
    object.insert("name".into(), name);
    object.insert("type".into(), value.type_name().into());
    object.insert("line".into(), line.into());
    let element = |v: &Value| node(Json::Null, sources.line(v.span), v, sources);
    let (key, content) = match &value.kind {
        ValueKind::Group(settings) => (
            "children",
            settings.iter().map(|s| setting(&s, sources)).collect(),
        ),
        ValueKind::Array(values) | ValueKind::List(values) => {
            ("children", values.iter().map(|v| element(&v)).collect())
        }
        ValueKind::Int(i) => ("value", (*i).into()),
        ValueKind::Int64(i) => ("value", (*i).into()),
        ValueKind::Float(f) => ("value", float(*f)),
        ValueKind::Bool(b) => ("value", (*b).into()),
        ValueKind::String(s) | ValueKind::BareWord(s) => ("value", (*s).into()),
    };
    object.insert(key.into(), content);
    Json::Object(object)
}

/// A float as JSON: a number when finite, else `"inf"`, `"-inf"` (or `"nan"`, which no literal
/// gives).
fn float(f: f64) -> Json {
    match serde_json::Number::from_f64(f) {
        Some(n) => Json::Number(n),
        None if f.is_nan() => "nan".into(),
        None if f > 0.0 => "inf".into(),
        None => "-inf".into(),
    }
}
