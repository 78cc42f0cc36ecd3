//! `Sources`: every file a document was read from, and the map from document offsets back to
//! files, lines and columns; and the rendering of diagnostics against them.
//!
//! A document's text is its files spliced together at their `@include` directives; a `Span`
//! points into that text. `Sources` keeps the pieces (segments) so that any span resolves to the
//! file it was written in. It knows nothing of the grammar.

use super::diagnostic::{Diagnostic, Severity};
use super::span::Span;
use codespan_reporting::diagnostic as cs;
use codespan_reporting::term;
use std::sync::{Arc, OnceLock};

/// A source line longer than this many characters is shown as a window of this many characters
/// around the place a diagnostic points at, marked `…` where it is cut.
pub const MAX_EXCERPT_CHARS: usize = 240;

/// How many characters of the line before the place pointed at a cut window shows.
pub const EXCERPT_LEAD_CHARS: usize = 80;

/// A message, label or note longer than this many characters is cut, with `…`.
pub const MAX_TEXT_CHARS: usize = 1000;

/// At most this many diagnostics of a list are rendered (`Sources::render_all`); a last line
/// counts the others.
pub const MAX_SHOWN_DIAGNOSTICS: usize = 20;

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
    text: Arc<String>,
    /// Byte offset of the start of each line, computed when first needed: a document that
    /// loads without a diagnostic never needs them.
    line_starts: OnceLock<Vec<u32>>,
}

impl SourceFile {
    fn line_starts(&self) -> &[u32] {
        self.line_starts.get_or_init(|| {
            std::iter::once(0)
                .chain(
                    self.text
                        .bytes()
                        .enumerate()
                        .filter(|&(_, b)| b == b'\n')
                        .map(|(i, _)| i as u32 + 1),
                )
                .collect()
        })
    }

    /// The 0-based index of the line holding byte `at`, and that line's byte range (without
    /// its newline).
    fn line_of(&self, at: usize) -> (usize, std::ops::Range<usize>) {
        let starts = self.line_starts();
        let index = starts.partition_point(|&s| s as usize <= at) - 1;
        let start = starts[index] as usize;
        let end = starts
            .get(index + 1)
            .map_or(self.text.len(), |&next| next as usize - 1);
        (index, start..end)
    }
}

/// How many characters `text` holds: its bytes that do not continue a UTF-8 sequence (fast on
/// long lines).
fn char_count(text: &str) -> usize {
    text.bytes().filter(|&b| (b as i8) >= -0x40).count()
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
        let files = Arc::make_mut(&mut self.files);
        files.push(SourceFile {
            name,
            text: Arc::new(text),
            line_starts: OnceLock::new(),
        });
        (files.len() - 1) as u32
    }

    /// The text of file `file`.
    pub(crate) fn file_text(&self, file: u32) -> &Arc<String> {
        &self.files[file as usize].text
    }

    /// How many files were read.
    pub(crate) fn file_count(&self) -> usize {
        self.files.len()
    }

    /// The text of the document from `at` to the end of the segment holding it (a name read
    /// back: no token but a string or comment runs across segments).
    pub(crate) fn segment_text_from(&self, at: u32) -> &str {
        let index = self.segments.partition_point(|s| s.doc_start <= at) - 1;
        let seg = self.segments[index];
        let from = (seg.file_start + (at - seg.doc_start)) as usize;
        let to = (seg.file_start + seg.len) as usize;
        &self.files[seg.file as usize].text[from..to]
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

    /// Each segment as (document start, length, file, start in the file), in document order.
    pub(crate) fn segments(&self) -> impl Iterator<Item = (u32, u32, u32, u32)> + '_ {
        self.segments
            .iter()
            .map(|s| (s.doc_start, s.len, s.file, s.file_start))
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
        self.files[file as usize].line_of(range.start).0 as u32 + 1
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
        let (line_index, line) = source.line_of(range.start);
        Location {
            file: source.name.clone(),
            line: line_index as u32 + 1,
            column: char_count(&source.text[line.start..range.start]) as u32 + 1,
        }
    }

    /// `d` as text, without colour: the headline, the `┌─ file:line:col` pointer, the source line
    /// with a caret under the span and the label, then the notes. Only the first line of a span
    /// is shown, cut to `MAX_EXCERPT_CHARS` characters around the span when longer, and each
    /// text is cut to `MAX_TEXT_CHARS`: so a diagnostic's size is bounded whatever the input.
    pub fn render(&self, d: &Diagnostic) -> String {
        let mut out = match d.severity {
            Severity::Error => cs::Diagnostic::error(),
            Severity::Warning => cs::Diagnostic::warning(),
        }
        .with_message(clip(&d.message))
        .with_notes(d.notes.iter().map(|n| clip(n)).collect());
        let excerpt = d.span.and_then(|span| self.excerpt(span));
        if let Some(excerpt) = &excerpt {
            out = out.with_label(
                cs::Label::primary((), excerpt.label.clone()).with_message(clip(&d.label)),
            );
        }
        let files = Excerpts(excerpt.as_ref());
        let config = term::Config::default();
        term::emit_into_string(&config, &files, &out).unwrap_or_else(|err| {
            // Rendering fails only when a range lies outside its file, which `excerpt` rules
            // out; fall back to the bare message rather than lose the diagnostic.
            debug_assert!(false, "rendering a diagnostic failed: {err}");
            format!("error: {}\n", clip(&d.message))
        })
    }

    /// The first `MAX_SHOWN_DIAGNOSTICS` of `diagnostics` rendered one after another, then, when
    /// there are more, a line that counts the errors and warnings left out.
    pub fn render_all(&self, diagnostics: &[Diagnostic]) -> String {
        let shown = diagnostics.len().min(MAX_SHOWN_DIAGNOSTICS);
        let mut out: String = diagnostics[..shown]
            .iter()
            .map(|d| self.render(d))
            .collect();
        let rest = &diagnostics[shown..];
        if !rest.is_empty() {
            let count = |severity| rest.iter().filter(|d| d.severity == severity).count();
            let counted = |n: usize, what: &str| match n {
                0 => None,
                1 => Some(format!("1 more {what}")),
                n => Some(format!("{n} more {what}s")),
            };
            let parts: Vec<String> = [
                counted(count(Severity::Error), "error"),
                counted(count(Severity::Warning), "warning"),
            ]
            .into_iter()
            .flatten()
            .collect();
            out.push_str(&format!(
                "note: {} not shown (at most {MAX_SHOWN_DIAGNOSTICS} are printed)\n\n",
                parts.join(" and ")
            ));
        }
        out
    }

    /// The line `span` starts on, as shown under a diagnostic: cut to a window around the span
    /// when long, with the span's range within it (clipped to that line and window).
    fn excerpt(&self, span: Span) -> Option<Excerpt<'_>> {
        let (file, range) = self.resolve(span)?;
        let source = &self.files[file as usize];
        let (line_index, line) = source.line_of(range.start);
        let text = &source.text[line.clone()];
        let (from, to) = (
            range.start - line.start,
            range.end.min(line.end) - line.start,
        );
        let before = char_count(&text[..from]);
        let (mut start, mut end) = (0, text.len());
        if text.len() > MAX_EXCERPT_CHARS {
            let total = char_count(text);
            if total > MAX_EXCERPT_CHARS {
                let first = before
                    .saturating_sub(EXCERPT_LEAD_CHARS)
                    .min(total - MAX_EXCERPT_CHARS);
                start = byte_of_chars(text, first);
                end = start + byte_of_chars(&text[start..], MAX_EXCERPT_CHARS);
            }
        }
        let lead = if start > 0 { "…" } else { "" };
        let tail = if end < text.len() { "…" } else { "" };
        let shown = format!("{lead}{}{tail}\n", &text[start..end]);
        let clamp = |at: usize| at.clamp(start, end) - start + lead.len();
        Some(Excerpt {
            name: &source.name,
            text: shown,
            line_number: line_index + 1,
            first_column: before + 1 - char_count(&text[start..from]),
            lead: lead.len(),
            label: clamp(from)..clamp(to.max(from)),
        })
    }
}

/// The byte length of the first `chars` characters of `text` (all of it when shorter).
fn byte_of_chars(text: &str, chars: usize) -> usize {
    text.char_indices()
        .nth(chars)
        .map_or(text.len(), |(i, _)| i)
}

/// `text` cut to `MAX_TEXT_CHARS` characters, with `…` when cut.
fn clip(text: &str) -> String {
    match text.char_indices().nth(MAX_TEXT_CHARS) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_owned(),
    }
}

/// The one line a diagnostic shows, as cut for display.
struct Excerpt<'s> {
    name: &'s str,
    /// The line (or its window, with `…` where cut), ending in a newline.
    text: String,
    line_number: usize,
    /// The file column of the first character after `lead`.
    first_column: usize,
    /// The byte length of the leading `…` (0 when the line is shown from its start).
    lead: usize,
    /// The span's bytes within `text`.
    label: std::ops::Range<usize>,
}

/// The files `codespan-reporting` renders from: at most one excerpt, which reports the line
/// and column numbers of the real file.
struct Excerpts<'e, 's>(Option<&'e Excerpt<'s>>);

impl Excerpts<'_, '_> {
    fn get(&self) -> Result<&Excerpt<'_>, codespan_reporting::files::Error> {
        self.0.ok_or(codespan_reporting::files::Error::FileMissing)
    }
}

impl<'a> codespan_reporting::files::Files<'a> for Excerpts<'_, '_> {
    type FileId = ();
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, (): ()) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(self.get()?.name)
    }

    fn source(&'a self, (): ()) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(&self.get()?.text)
    }

    fn line_index(&'a self, (): (), _: usize) -> Result<usize, codespan_reporting::files::Error> {
        Ok(0)
    }

    fn line_number(&'a self, (): (), _: usize) -> Result<usize, codespan_reporting::files::Error> {
        Ok(self.get()?.line_number)
    }

    fn column_number(
        &'a self,
        (): (),
        _: usize,
        byte_index: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let e = self.get()?;
        let at = byte_index.clamp(e.lead, e.text.len());
        Ok(e.first_column + char_count(&e.text[e.lead..at]))
    }

    fn line_range(
        &'a self,
        (): (),
        _: usize,
    ) -> Result<std::ops::Range<usize>, codespan_reporting::files::Error> {
        Ok(0..self.get()?.text.len())
    }
}
