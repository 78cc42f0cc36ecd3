//! `Sources`: every file a document was read from, and the map from document offsets back to
//! files, lines and columns; and the rendering of diagnostics against them.
//!
//! A document's text is its files spliced together at their `@include` directives; a `Span`
//! points into that text. `Sources` keeps the pieces (segments) so that any span resolves to the
//! file it was written in. It knows nothing of the grammar.

use super::diagnostic::{Diagnostic, Severity};
use super::span::Span;
use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;
use std::sync::Arc;

/// A 1-based position in the file a piece of text came from. Columns count characters.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: u32,
    pub column: u32,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// One file as read.
#[derive(Debug, Clone)]
struct SourceFile {
    name: String,
    text: String,
    /// Byte offset of the start of each line.
    line_starts: Vec<usize>,
}

/// A run of document text copied from one place of one file.
#[derive(Debug, Clone, Copy)]
struct Segment {
    doc_start: u32,
    len: u32,
    file: u32,
    file_start: u32,
}

/// Every file read for a document, and where each piece of the document came from.
#[derive(Debug, Clone, Default)]
pub struct Sources {
    files: Arc<Vec<SourceFile>>,
    /// Sorted by `doc_start`; consecutive and gap-free over the document text.
    segments: Vec<Segment>,
}

impl Sources {
    /// Adds a file and returns its index.
    pub(crate) fn add_file(&mut self, name: String, text: String) -> u32 {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let files = Arc::make_mut(&mut self.files);
        files.push(SourceFile {
            name,
            text,
            line_starts,
        });
        (files.len() - 1) as u32
    }

    /// Records that the document text from `doc_start` on, `len` bytes, is `file`'s text from
    /// `file_start` on.
    pub(crate) fn add_segment(&mut self, doc_start: u32, file: u32, file_start: u32, len: u32) {
        if let Some(last) = self.segments.last() {
            debug_assert_eq!(
                last.doc_start + last.len,
                doc_start,
                "segments must be contiguous"
            );
        }
        self.segments.push(Segment {
            doc_start,
            len,
            file,
            file_start,
        });
    }

    /// The names of every file read, the first one first.
    pub fn file_names(&self) -> impl Iterator<Item = &str> {
        self.files.iter().map(|f| f.name.as_str())
    }

    /// The file and the byte range within it where `span` starts. A span that runs past the end
    /// of its first segment is cut there, since one label can only point into one file.
    fn resolve(&self, span: Span) -> Option<(u32, std::ops::Range<usize>)> {
        let index = self
            .segments
            .partition_point(|s| s.doc_start <= span.start)
            .checked_sub(1)?;
        let seg = self.segments[index];
        let seg_end = seg.doc_start + seg.len;
        let start = span.start.min(seg_end);
        let end = span.end.clamp(start, seg_end);
        let file_start = (seg.file_start + (start - seg.doc_start)) as usize;
        let file_end = (seg.file_start + (end - seg.doc_start)) as usize;
        Some((seg.file, file_start..file_end))
    }

    /// The 1-based line where `span` starts, in its file. Unlike `location`, this never
    /// counts characters, so it stays cheap on very long lines.
    pub fn line(&self, span: Span) -> u32 {
        let Some((file, range)) = self.resolve(span) else {
            return 1;
        };
        let source = &self.files[file as usize];
        source.line_starts.partition_point(|&s| s <= range.start) as u32
    }

    /// The file, line and column where `span` starts.
    pub fn location(&self, span: Span) -> Location {
        let Some((file, range)) = self.resolve(span) else {
            let file = self
                .files
                .first()
                .map(|f| f.name.clone())
                .unwrap_or_default();
            return Location {
                file,
                line: 1,
                column: 1,
            };
        };
        let source = &self.files[file as usize];
        let line_index = source.line_starts.partition_point(|&s| s <= range.start) - 1;
        let line_start = source.line_starts[line_index];
        let column = source.text[line_start..range.start].chars().count() + 1;
        Location {
            file: source.name.clone(),
            line: line_index as u32 + 1,
            column: column as u32,
        }
    }

    /// `d` as text, without colour: the headline, the `┌─ file:line:col` pointer, the source line
    /// with a caret under the span and the label, then the notes.
    pub fn render(&self, d: &Diagnostic) -> String {
        let mut files = SimpleFiles::new();
        for f in self.files.iter() {
            files.add(f.name.as_str(), f.text.as_str());
        }
        let mut out = match d.severity {
            Severity::Error => cs::Diagnostic::error(),
            Severity::Warning => cs::Diagnostic::warning(),
        }
        .with_message(&d.message)
        .with_notes(d.notes.clone());
        if let Some((file, range)) = d.span.and_then(|span| self.resolve(span)) {
            out = out.with_label(cs::Label::primary(file as usize, range).with_message(&d.label));
        }
        let config = term::Config::default();
        term::emit_into_string(&config, &files, &out).unwrap_or_else(|err| {
            // Rendering fails only when a range lies outside its file, which `resolve` rules
            // out; fall back to the bare message rather than lose the diagnostic.
            debug_assert!(false, "rendering a diagnostic failed: {err}");
            format!("error: {}\n", d.message)
        })
    }
}
