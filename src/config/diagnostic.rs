//! `Diagnostic`: a message about a place in a document, before it is rendered.
//!
//! A diagnostic holds a span, not a file position; `Sources::render` turns it into text. It
//! knows nothing of how it will be displayed.

use super::span::Span;

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The input is rejected.
    Error,
    /// The input is accepted, but probably not as the author meant.
    Warning,
}

/// One message about the input: what is wrong, where, and what would fix it.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    /// The headline, lowercase, e.g. "expected a value, found `;`".
    pub message: String,
    /// Where it happened; `None` when there is no text to point at (e.g. a file that could not
    /// be read).
    pub span: Option<Span>,
    /// The short text written under the caret.
    pub label: String,
    /// Further lines, each printed as `= note`.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// An error at `span`.
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, Some(span), message)
    }

    /// A warning at `span`.
    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, Some(span), message)
    }

    /// An error with no place in the text (e.g. a file that could not be read).
    pub fn error_without_span(message: impl Into<String>) -> Self {
        Self::new(Severity::Error, None, message)
    }

    fn new(severity: Severity, span: Option<Span>, message: impl Into<String>) -> Self {
        Diagnostic {
            severity,
            message: message.into(),
            span,
            label: String::new(),
            notes: Vec::new(),
        }
    }

    /// Sets the text under the caret.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Adds a note line.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }
}
