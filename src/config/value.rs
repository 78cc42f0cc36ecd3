//! The libconfig value tree, as read: `Setting`, `Value`, `ValueKind`, and the `Settings` of a
//! group and the `Values` of an array or list.
//!
//! These are small copyable views of a `Document` (whose values lie compactly in `tree`): each
//! is made when asked for, with public fields to match on. They know nothing of the text they
//! came from beyond their spans (that is `Sources`), nor of what a scene means by them.

use super::span::Span;
use super::tree::{unblock, Kind};
use super::Document;
use std::fmt;

/// A named entry of a group: `name = value;`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting<'d> {
    pub name: &'d str,
    /// Where the name is written.
    pub name_span: Span,
    pub value: Value<'d>,
}

/// A value with the span of its text (for aggregates, from the opening to the closing bracket).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value<'d> {
    pub kind: ValueKind<'d>,
    pub span: Span,
}

/// The kinds of libconfig values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValueKind<'d> {
    /// `{ name = value; ... }`: named settings in file order, names unique.
    Group(Settings<'d>),
    /// `[a, b, ...]`: scalars that all have the same kind.
    Array(Values<'d>),
    /// `(a, b, ...)`: values of any kind.
    List(Values<'d>),
    /// An integer that fits in 32 bits (hex, binary and octal literals up to 32 bits wrap to
    /// negative values, as in libconfig).
    Int(i32),
    /// An integer written with `L`/`LL`, or too large for 32 bits.
    Int64(i64),
    Float(f64),
    Bool(bool),
    /// A string, with escapes resolved and adjacent literals joined.
    String(&'d str),
    /// An unquoted word where a value was expected; only produced when
    /// `ParseOptions::bare_words` is set, never by strict libconfig parsing.
    BareWord(&'d str),
}

impl Value<'_> {
    /// The libconfig name of this value's type, as used in messages and in `parse --json`.
    pub fn type_name(&self) -> &'static str {
        self.kind.type_name()
    }
}

impl ValueKind<'_> {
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

/// The value of node `node` of `doc`.
fn value(doc: &Document, node: u32) -> Value<'_> {
    let tree = &doc.tree;
    let payload = tree.payload(node);
    let (first, len) = unblock(payload);
    let kind = match tree.kind(node) {
        Kind::Group => ValueKind::Group(Settings { doc, first, len }),
        Kind::Array => ValueKind::Array(Values { doc, first, len }),
        Kind::List => ValueKind::List(Values { doc, first, len }),
        Kind::Int => ValueKind::Int(payload as u32 as i32),
        Kind::Int64 => ValueKind::Int64(payload as i64),
        Kind::Float => ValueKind::Float(f64::from_bits(payload)),
        Kind::Bool => ValueKind::Bool(payload != 0),
        Kind::String => ValueKind::String(tree.string(payload)),
        Kind::BareWord => ValueKind::BareWord(tree.string(payload)),
    };
    Value {
        kind,
        span: tree.span(node),
    }
}

/// The setting whose value is node `node` of `doc`: its name is read back from the source.
fn setting(doc: &Document, node: u32) -> Setting<'_> {
    let start = doc.tree.name_start(node);
    let rest = doc.sources.segment_text_from(start);
    let len = rest
        .bytes()
        .take_while(|&b| b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'*'))
        .count();
    Setting {
        name: &rest[..len],
        name_span: Span::new(start, start + len as u32),
        value: value(doc, node),
    }
}

/// Defines a view of consecutive nodes (`Settings`, `Values`) and its iterator.
macro_rules! children {
    ($(#[$doc:meta])* $name:ident, $iter:ident, $item:ident, $make:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy)]
        pub struct $name<'d> {
            doc: &'d Document,
            first: u32,
            len: u32,
        }

        impl<'d> $name<'d> {
            pub fn len(&self) -> usize {
                self.len as usize
            }

            pub fn is_empty(&self) -> bool {
                self.len == 0
            }

            /// The child at `index`, if there is one.
            pub fn get(&self, index: usize) -> Option<$item<'d>> {
                (index < self.len()).then(|| $make(self.doc, self.first + index as u32))
            }

            pub fn first(&self) -> Option<$item<'d>> {
                self.get(0)
            }

            pub fn last(&self) -> Option<$item<'d>> {
                self.len().checked_sub(1).and_then(|i| self.get(i))
            }

            pub fn iter(&self) -> $iter<'d> {
                $iter {
                    doc: self.doc,
                    next: self.first,
                    end: self.first + self.len,
                }
            }
        }

        impl fmt::Debug for $name<'_> {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.debug_list().entries(self.iter()).finish()
            }
        }

        impl PartialEq for $name<'_> {
            fn eq(&self, other: &Self) -> bool {
                self.len == other.len && self.iter().eq(other.iter())
            }
        }

        impl<'d> IntoIterator for $name<'d> {
            type Item = $item<'d>;
            type IntoIter = $iter<'d>;
            fn into_iter(self) -> $iter<'d> {
                self.iter()
            }
        }

        impl<'d> IntoIterator for &$name<'d> {
            type Item = $item<'d>;
            type IntoIter = $iter<'d>;
            fn into_iter(self) -> $iter<'d> {
                self.iter()
            }
        }

        /// The iterator over the children, in file order.
        #[derive(Clone)]
        pub struct $iter<'d> {
            doc: &'d Document,
            next: u32,
            end: u32,
        }

        impl<'d> Iterator for $iter<'d> {
            type Item = $item<'d>;
            fn next(&mut self) -> Option<$item<'d>> {
                (self.next < self.end).then(|| {
                    self.next += 1;
                    $make(self.doc, self.next - 1)
                })
            }

            fn size_hint(&self) -> (usize, Option<usize>) {
                let n = (self.end - self.next) as usize;
                (n, Some(n))
            }
        }

        impl DoubleEndedIterator for $iter<'_> {
            fn next_back(&mut self) -> Option<Self::Item> {
                (self.next < self.end).then(|| {
                    self.end -= 1;
                    $make(self.doc, self.end)
                })
            }
        }

        impl ExactSizeIterator for $iter<'_> {}
    };
}

children!(
    /// The settings of a group (or of the document's top level), in file order.
    Settings,
    SettingsIter,
    Setting,
    setting
);
children!(
    /// The elements of an array or a list, in file order.
    Values,
    ValuesIter,
    Value,
    value
);

impl<'d> Settings<'d> {
    /// The settings of the document's top level.
    pub(crate) fn root(doc: &'d Document) -> Self {
        let (first, len) = doc.tree.root();
        Settings { doc, first, len }
    }
}
