//! The diagnostics a load collects: every error and warning found, in the order found.
//!
//! Loading goes on after an error so that one run reports as many mistakes as it can; the load
//! fails at the end if any error was collected.

use crate::config::{Diagnostic, Location, Sources, Span};

/// The errors and warnings of one load, and the sources that locate them.
pub struct Diags<'s> {
    pub errors: Vec<Diagnostic>,
    pub warnings: Vec<Diagnostic>,
    sources: &'s Sources,
}

impl<'s> Diags<'s> {
    pub fn new(sources: &'s Sources) -> Self {
        Diags {
            errors: Vec::new(),
            warnings: Vec::new(),
            sources,
        }
    }

    /// Records an error at `span` with a short `label` under the caret.
    pub fn error(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
        self.push_error(Diagnostic::error(span, message.into()).with_label(label.into()));
    }

    /// Records an error built by the caller (with notes).
    pub fn push_error(&mut self, diagnostic: Diagnostic) {
        self.errors.push(diagnostic);
    }

    /// Records a warning at `span` with a short `label` and one explaining `note`.
    pub fn warn(
        &mut self,
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
        note: impl Into<String>,
    ) {
        self.warnings.push(
            Diagnostic::warning(span, message.into())
                .with_label(label.into())
                .with_note(note.into()),
        );
    }

    /// Where a span starts, as "file:line:column", for notes that point to a second place.
    pub fn place(&self, span: Span) -> String {
        let Location { file, line, column } = self.sources.location(span);
        format!("{file}:{line}:{column}")
    }

    /// The name of the file a span was written in, as its resolver named it.
    pub fn file_of(&self, span: Span) -> String {
        self.sources.location(span).file
    }

    /// The number of errors recorded so far, to tell whether a part read cleanly.
    pub fn error_count(&self) -> usize {
        self.errors.len()
    }
}
