//! The `config` stage: libconfig text to a value tree with source spans.
//!
//! A faithful reading of libconfig 1.8 (1.8.2's `lib/scanner.l`, `lib/grammar.y` and
//! `lib/util.c`; see `grammar` for the grammar, `lexer` and `number` for the tokens, `include`
//! for `@include`), written with `nom`, into a compact tree (`tree`, read through the views of
//! `value`), with errors that name the file, line and column and show the line
//! (`Sources::render`, via `codespan-reporting`). Deliberate differences from libconfig: a
//! relative `@include` path resolves against the including file's directory, nesting is limited
//! to `MAX_DEPTH` levels, a document to `MAX_INPUT_BYTES`, and a string must be valid UTF-8
//! (after its `\xHH` escapes).
//!
//! This module knows nothing of scenes: what a setting means is the `scene` stage's business.

mod consumed;
mod decode;
mod diagnostic;
mod error;
mod grammar;
mod include;
mod json;
mod lexer;
mod number;
mod resolver;
mod sources;
mod span;
mod token;
mod tree;
mod value;

pub use diagnostic::{Diagnostic, Severity};
pub use error::ParseError;
pub use grammar::MAX_DEPTH;
pub use include::MAX_INCLUDE_DEPTH;
pub use json::to_json;
pub use resolver::{FsResolver, MemoryResolver, Resolver};
pub use sources::{
    Location, Sources, EXCERPT_LEAD_CHARS, MAX_EXCERPT_CHARS, MAX_SHOWN_DIAGNOSTICS, MAX_TEXT_CHARS,
};
pub use span::Span;
pub use value::{Setting, Settings, SettingsIter, Value, ValueKind, Values, ValuesIter};

/// A parsed file: its values, and the files its spans point into.
#[derive(Debug, Clone)]
pub struct Document {
    /// Every value, compactly (`root` and the views of `value` read it).
    tree: tree::Tree,
    pub sources: Sources,
}

impl Document {
    /// The settings of the top-level group, in file order.
    pub fn root(&self) -> Settings<'_> {
        Settings::root(self)
    }
}

/// How strictly to read.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct ParseOptions {
    /// `false` (the default) reads libconfig exactly: an unquoted word where a value is
    /// expected is an error. `true` reads it as `ValueKind::BareWord` (`true` and `false`
    /// stay booleans), for scene files that write `name = Lambertian;`.
    pub bare_words: bool,
}

/// The most text a document may hold, every file it includes counted (a run of bytes that are
/// not UTF-8 counts as the three bytes of the U+FFFD that stands for it): a larger input is
/// refused, and a file is never read further than this (`/dev/zero` is refused, not read
/// without end).
pub const MAX_INPUT_BYTES: usize = 1 << 30;

/// Parses `text`, the content of the file called `name`; `@include`s are loaded through
/// `resolver`, relative to `name`'s directory.
pub fn parse(
    name: &str,
    text: &str,
    resolver: &dyn Resolver,
    opts: ParseOptions,
) -> Result<Document, ParseError> {
    parse_text(name, text.to_owned(), Vec::new(), resolver, opts)
}

/// Parses `bytes`, the content of the file called `name`, as `parse` does: a sequence that is
/// not UTF-8 is accepted inside a comment (as libconfig accepts any bytes there) and reported
/// with its place anywhere else.
pub fn parse_bytes(
    name: &str,
    bytes: Vec<u8>,
    resolver: &dyn Resolver,
    opts: ParseOptions,
) -> Result<Document, ParseError> {
    let (text, invalid) = decode::decode(bytes);
    parse_text(name, text, invalid, resolver, opts)
}

fn parse_text(
    name: &str,
    text: String,
    invalid: Vec<decode::Invalid>,
    resolver: &dyn Resolver,
    opts: ParseOptions,
) -> Result<Document, ParseError> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(too_large(name));
    }
    let spliced = include::splice(name, text, invalid, resolver, MAX_INPUT_BYTES).map_err(
        |(diagnostic, sources)| ParseError {
            diagnostic,
            sources,
        },
    )?;
    match grammar::parse_document(&spliced, opts) {
        Ok(tree) => Ok(Document {
            tree,
            sources: spliced.sources,
        }),
        Err(diagnostic) => Err(ParseError {
            diagnostic,
            sources: spliced.sources,
        }),
    }
}

/// The error for an input larger than `MAX_INPUT_BYTES`.
fn too_large(name: &str) -> ParseError {
    ParseError {
        diagnostic: Diagnostic::error_without_span(format!(
            "`{name}` is larger than the input limit of {}",
            decode::size_in_words(MAX_INPUT_BYTES)
        )),
        sources: Sources::default(),
    }
}

/// Reads and parses the file at `path`, with includes read by `FsResolver`. A file larger than
/// `MAX_INPUT_BYTES` is refused without being read past the limit.
pub fn parse_file(path: &std::path::Path, opts: ParseOptions) -> Result<Document, ParseError> {
    let name = path.to_string_lossy().into_owned();
    let bytes = decode::read_limited(path, MAX_INPUT_BYTES).map_err(|err| match err {
        decode::ReadError::TooLarge { .. } => too_large(&name),
        decode::ReadError::Io(err) => ParseError {
            diagnostic: Diagnostic::error_without_span(format!("cannot read `{name}`: {err}")),
            sources: Sources::default(),
        },
    })?;
    parse_bytes(&name, bytes, &FsResolver, opts)
}
