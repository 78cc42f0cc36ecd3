//! `ParseError`: why a document could not be parsed, with the sources needed to show where.

use super::diagnostic::Diagnostic;
use super::sources::Sources;

/// A rejected document: one diagnostic (parsing stops at the first error) and every file read
/// up to that point, so that the diagnostic can be rendered with its source line.
#[derive(Debug, Clone)]
pub struct ParseError {
    pub diagnostic: Diagnostic,
    pub sources: Sources,
}

impl ParseError {
    /// The diagnostic rendered against its sources (see `Sources::render`).
    pub fn render(&self) -> String {
        self.sources.render(&self.diagnostic)
    }
}

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.render().trim_end())
    }
}

impl std::error::Error for ParseError {}
