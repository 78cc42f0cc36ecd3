//! `Span`: a byte range in a parsed document's text.
//!
//! A span is an offset pair into the document as the parser saw it, with every `@include`
//! spliced in. It is deliberately opaque: only `Sources` knows which file and line it points at.

/// A half-open byte range `start..end` in a `Document`'s spliced text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    pub start: u32,
    pub end: u32,
}

impl Span {
    /// The span `start..end`; `start` must not exceed `end`.
    pub fn new(start: u32, end: u32) -> Self {
        debug_assert!(start <= end, "span {start}..{end} runs backwards");
        Span { start, end }
    }

    /// The smallest span that covers both `self` and `other`.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
}
