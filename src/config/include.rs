//! `@include` splicing: the top-level file and every file it includes, joined into one text.
//!
//! libconfig's scanner switches input buffers when it meets `@include "file"` at the start of a
//! line, so the included text is spliced in place of the directive, and the scanner's state (in
//! a string, in a comment) carries from one file into the next. This module reproduces that by
//! scanning each file with the same states (normal, string, line comment, block comment), only
//! to find the directives; tokens are the lexer's business. Each directive stays in the text,
//! marked to be skipped, so that errors about it can point at it. A relative path resolves
//! against the directory of the including file.

use super::decode::{decode, size_in_words, Invalid};
use super::diagnostic::Diagnostic;
use super::resolver::Resolver;
use super::sources::Sources;
use super::span::Span;

/// How many files deep `@include` may nest below the top-level file (libconfig's limit).
pub const MAX_INCLUDE_DEPTH: usize = 10;

/// The spliced text of a document.
#[derive(Debug)]
pub(crate) struct Spliced {
    /// The document's text; `None` when it is the top-level file's own text (nothing was
    /// included), which is then not copied.
    text: Option<String>,
    pub sources: Sources,
    /// The `@include` directives, in order: the lexer skips them.
    pub directives: Vec<Span>,
    /// Where each segment starts, ascending: no token other than a string or a comment runs
    /// across one, as libconfig's scanner never matches across two input buffers.
    pub boundaries: Vec<u32>,
    /// Where bytes that were not UTF-8 stand (as U+FFFD) in the document text, ascending.
    pub invalid: Vec<Invalid>,
}

impl Spliced {
    /// The document's text: every file, with each include's text in place of its directive.
    pub fn text(&self) -> &str {
        match &self.text {
            Some(text) => text,
            None => self.sources.file_text(0),
        }
    }
}

/// The scanner state that carries across a file boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ScanState {
    Normal,
    InString,
    InLineComment,
    InBlockComment,
}

/// Splices `text` (named `name`, with the bytes that were not UTF-8 at `invalid`) and
/// everything it includes, which may come to at most `limit` bytes of text in all. On error,
/// the sources read so far come back with the diagnostic, so that it can be rendered.
pub(crate) fn splice(
    name: &str,
    text: String,
    invalid: Vec<Invalid>,
    resolver: &dyn Resolver,
    limit: usize,
) -> Result<Spliced, (Diagnostic, Sources)> {
    let mut splicer = Splicer {
        resolver,
        limit,
        sources: Sources::default(),
        directives: Vec::new(),
        boundaries: Vec::new(),
        doc_len: 0,
        read: text.len(),
        file_invalid: vec![invalid],
        stack: vec![name.to_owned()],
    };
    let file = splicer.sources.add_file(name.to_owned(), text);
    let text = splicer.sources.file_text(file).clone();
    match splicer.splice_file(file, &text) {
        Ok(_) => Ok(splicer.finish()),
        Err(diagnostic) => Err((diagnostic, splicer.sources)),
    }
}

struct Splicer<'r> {
    resolver: &'r dyn Resolver,
    /// The most text the document may hold.
    limit: usize,
    sources: Sources,
    directives: Vec<Span>,
    boundaries: Vec<u32>,
    /// The length of the document so far.
    doc_len: usize,
    /// The bytes of text of every file read so far, counted against `limit`.
    read: usize,
    /// Per file, where its bytes were not UTF-8.
    file_invalid: Vec<Vec<Invalid>>,
    /// The names of the files being spliced, outermost first.
    stack: Vec<String>,
}

impl Splicer<'_> {
    /// Copies `file`'s text into the output, splicing its includes; returns the scanner state at
    /// its end. Every file starts in the normal state, as libconfig resets it after a directive.
    fn splice_file(&mut self, file: u32, text: &str) -> Result<ScanState, Diagnostic> {
        let bytes = text.as_bytes();
        let mut state = ScanState::Normal;
        let mut pos = 0;
        let mut copied = 0;
        while pos < bytes.len() {
            let at_line_start = pos == 0 || bytes[pos - 1] == b'\n';
            match state {
                ScanState::Normal => {
                    if at_line_start {
                        if let Some(directive) = match_directive(text, pos) {
                            self.copy(file, copied, pos);
                            let directive = directive.map_err(|end| {
                                let span = self.copy(file, pos, end);
                                self.directives.push(span);
                                // Point at the directive's own line, not everything after it.
                                let line = line_end(bytes, pos) - pos;
                                let first_line = Span::new(span.start, span.start + line as u32);
                                Diagnostic::error(
                                    first_line,
                                    "unterminated file name in `@include`",
                                )
                                .with_label("the closing `\"` is missing")
                                .with_note(
                                    "libconfig would silently ignore the rest of the file; \
                                         close the name with `\"`",
                                )
                            })?;
                            let span = self.copy(file, pos, directive.end);
                            self.directives.push(span);
                            // The state at the end of the included file carries on into the
                            // rest of this one, as in libconfig: an unterminated comment or
                            // string continues after the directive.
                            state = self.include(span, &directive.path)?;
                            pos = directive.end;
                            copied = pos;
                            continue;
                        }
                    }
                    match bytes[pos] {
                        b'"' => {
                            state = ScanState::InString;
                            pos += 1;
                        }
                        b'/' if bytes.get(pos + 1) == Some(&b'*') => {
                            state = ScanState::InBlockComment;
                            pos += 2;
                        }
                        b'#' => {
                            state = ScanState::InLineComment;
                            pos += 1;
                        }
                        b'/' if bytes.get(pos + 1) == Some(&b'/') => {
                            state = ScanState::InLineComment;
                            pos += 2;
                        }
                        _ => pos += 1,
                    }
                }
                ScanState::InLineComment => {
                    pos = line_end(bytes, pos);
                    if pos < bytes.len() {
                        state = ScanState::Normal;
                    }
                }
                ScanState::InString => match bytes[pos] {
                    // An escape is two bytes, so an escaped quote does not end the string.
                    b'\\' => pos += 2,
                    b'"' => {
                        state = ScanState::Normal;
                        pos += 1;
                    }
                    _ => pos += 1,
                },
                ScanState::InBlockComment => {
                    if bytes[pos] == b'*' && bytes.get(pos + 1) == Some(&b'/') {
                        state = ScanState::Normal;
                        pos += 2;
                    } else {
                        pos += 1;
                    }
                }
            }
        }
        self.copy(file, copied, bytes.len());
        Ok(state)
    }

    /// Appends `file`'s bytes `from..to` to the document as a segment, and returns their span
    /// in the document. Only the segment is recorded; `finish` copies the text.
    fn copy(&mut self, file: u32, from: usize, to: usize) -> Span {
        let start = self.doc_len as u32;
        let len = (to - from) as u32;
        self.boundaries.push(start);
        self.sources.add_segment(start, file, from as u32, len);
        self.doc_len += to - from;
        Span::new(start, start + len)
    }

    /// The spliced document: its text (copied only when something was included) and where its
    /// bytes that were not UTF-8 stand in it.
    fn finish(self) -> Spliced {
        let sources = self.sources;
        let text = (sources.file_count() > 1).then(|| {
            let mut text = String::with_capacity(self.doc_len);
            for (_, len, file, from) in sources.segments() {
                let from = from as usize;
                text.push_str(&sources.file_text(file)[from..from + len as usize]);
            }
            text
        });
        let mut invalid = Vec::new();
        for (doc_start, len, file, from) in sources.segments() {
            let in_file = &self.file_invalid[file as usize];
            let first = in_file.partition_point(|i| i.at < from);
            for i in in_file[first..].iter().take_while(|i| i.at < from + len) {
                invalid.push(Invalid {
                    at: doc_start + (i.at - from),
                    ..*i
                });
            }
        }
        Spliced {
            text,
            sources,
            directives: self.directives,
            boundaries: self.boundaries,
            invalid,
        }
    }

    /// Splices the file `path`, included by the directive at `span`; returns the scanner state
    /// at its end.
    fn include(&mut self, span: Span, path: &str) -> Result<ScanState, Diagnostic> {
        let including = self.stack.last().cloned();
        if self.stack.len() > MAX_INCLUDE_DEPTH {
            return Err(Diagnostic::error(span, "`@include` nested too deep")
                .with_label(format!("this would be include number {}", self.stack.len()))
                .with_note(format!(
                    "includes nest at most {MAX_INCLUDE_DEPTH} files deep: {}",
                    self.stack.join(" → ")
                )));
        }
        let (name, bytes) = self
            .resolver
            .load(path, including.as_deref())
            .map_err(|reason| {
                Diagnostic::error(span, format!("cannot include `{path}`"))
                    .with_label("included here")
                    .with_note(reason)
            })?;
        if let Some(first) = self.stack.iter().position(|open| *open == name) {
            let mut chain: Vec<&str> = self.stack[first..].iter().map(String::as_str).collect();
            chain.push(&name);
            return Err(Diagnostic::error(span, "`@include` cycle")
                .with_label(format!("`{name}` is already being included"))
                .with_note(format!("the cycle: {}", chain.join(" → "))));
        }
        let (child, invalid) = decode(bytes);
        if self.read + child.len() > self.limit {
            return Err(Diagnostic::error(span, "document too large")
                .with_label("this include takes the document past the input limit")
                .with_note(format!(
                    "a document, with every file it includes, holds at most {} of text",
                    size_in_words(self.limit)
                )));
        }
        self.read += child.len();
        let file = self.sources.add_file(name.clone(), child);
        self.file_invalid.push(invalid);
        let text = self.sources.file_text(file).clone();
        self.stack.push(name);
        let state = self.splice_file(file, &text)?;
        self.stack.pop();
        Ok(state)
    }
}

/// A recognised `@include "path"` directive: its end (just past the closing quote) and path.
struct Directive {
    end: usize,
    path: String,
}

/// Matches libconfig's `^[ \t]*@include[ \t]+"` and the quoted path after it at `pos`, a line
/// start. `None` when there is no directive; `Err(end)` when the path is never closed.
fn match_directive(text: &str, pos: usize) -> Option<Result<Directive, usize>> {
    use nom::bytes::complete::{tag, take_while, take_while1};
    use nom::Parser;
    let blank = |c: char| c == ' ' || c == '\t';
    let rest = &text[pos..];
    let opening: nom::IResult<&str, _> = (
        take_while(blank),
        tag("@include"),
        take_while1(blank),
        tag("\""),
    )
        .parse(rest);
    let (after, _) = opening.ok()?;
    let mut path = String::new();
    let mut chars = after.char_indices();
    while let Some((i, c)) = chars.next() {
        match c {
            '"' => {
                return Some(Ok(Directive {
                    end: pos + (rest.len() - after.len()) + i + 1,
                    path,
                }))
            }
            '\\' if after[i + 1..].starts_with(['\\', '"']) => {
                let (_, escaped) = chars.next().expect("checked by starts_with");
                path.push(escaped);
            }
            _ => path.push(c),
        }
    }
    Some(Err(text.len()))
}

/// The index of the newline that ends the line containing `pos` (or the end of the text).
fn line_end(bytes: &[u8], pos: usize) -> usize {
    bytes[pos..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| pos + i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::MemoryResolver;

    #[test]
    fn includes_count_against_the_limit_of_the_whole_document() {
        let resolver = MemoryResolver::new().with_file("b.cfg", "b = 2222222222;\n");
        let text = "a = 1;\n@include \"b.cfg\"\n@include \"b.cfg\"\n";
        let spliced = splice("a.cfg", text.into(), Vec::new(), &resolver, 41 + 2 * 16);
        assert_eq!(spliced.map(|s| s.sources.file_count()).ok(), Some(3));
        let (diagnostic, sources) =
            splice("a.cfg", text.into(), Vec::new(), &resolver, 72).expect_err("one byte too many");
        assert_eq!(diagnostic.message, "document too large");
        assert_eq!(
            diagnostic.notes,
            ["a document, with every file it includes, holds at most 72 bytes of text"]
        );
        let at = sources.location(diagnostic.span.expect("at the directive"));
        assert_eq!((at.line, at.column), (3, 1));
    }
}
