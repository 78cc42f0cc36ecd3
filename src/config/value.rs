//! The libconfig value tree: `Setting`, `Value`, `ValueKind`.
//!
//! These are plain data with spans; they know nothing of the text they came from (that is
//! `Sources`) nor of what a scene means by them.

use super::span::Span;

/// A named entry of a group: `name = value;`.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub name: String,
    /// Where the name is written.
    pub name_span: Span,
    pub value: Value,
}

/// A value with the span of its text (for aggregates, from the opening to the closing bracket).
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    pub kind: ValueKind,
    pub span: Span,
}

/// The kinds of libconfig values.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueKind {
    /// `{ name = value; ... }`: named settings in file order, names unique.
    Group(Vec<Setting>),
    /// `[a, b, ...]`: scalars that all have the same kind.
    Array(Vec<Value>),
    /// `(a, b, ...)`: values of any kind.
    List(Vec<Value>),
    /// An integer that fits in 32 bits (hex, binary and octal literals up to 32 bits wrap to
    /// negative values, as in libconfig).
    Int(i32),
    /// An integer written with `L`/`LL`, or too large for 32 bits.
    Int64(i64),
    Float(f64),
    Bool(bool),
    /// A string, with escapes resolved and adjacent literals joined.
    String(String),
    /// An unquoted word where a value was expected; only produced when
    /// `ParseOptions::bare_words` is set, never by strict libconfig parsing.
    BareWord(String),
}

impl Value {
    /// The libconfig name of this value's type, as used in messages and in `parse --json`.
    pub fn type_name(&self) -> &'static str {
        self.kind.type_name()
    }
}

impl ValueKind {
    /// The libconfig name of this kind: "group", "list", "array", "int", "int64", "float",
    /// "bool", "string" or "bare word".
    pub fn type_name(&self) -> &'static str {
        match self {
            ValueKind::Group(_) => "group",
            ValueKind::Array(_) => "array",
            ValueKind::List(_) => "list",
            ValueKind::Int(_) => "int",
            ValueKind::Int64(_) => "int64",
            ValueKind::Float(_) => "float",
            ValueKind::Bool(_) => "bool",
            ValueKind::String(_) => "string",
            ValueKind::BareWord(_) => "bare word",
        }
    }

    /// Whether this is a scalar (anything an array may hold).
    pub fn is_scalar(&self) -> bool {
        !matches!(
            self,
            ValueKind::Group(_) | ValueKind::Array(_) | ValueKind::List(_)
        )
    }
}
