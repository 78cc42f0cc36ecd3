//! The `config` stage: libconfig text to a value tree with source spans.
//!
//! A faithful reading of libconfig 1.7/1.8 (see `grammar` for the grammar, `lexer` and
//! `number` for the tokens, `include` for `@include`), written with `nom`, with errors that
//! name the file, line and column and show the line (`Sources::render`, via
//! `codespan-reporting`). Deliberate differences from libconfig: a relative `@include` path
//! resolves against the including file's directory, nesting is limited to `MAX_DEPTH` levels,
//! and a string must be valid UTF-8 (after its `\xHH` escapes).
//!
//! This module knows nothing of scenes: what a setting means is the `scene` stage's business.

mod consumed;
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
mod value;

pub use diagnostic::{Diagnostic, Severity};
pub use error::ParseError;
pub use grammar::MAX_DEPTH;
pub use include::MAX_INCLUDE_DEPTH;
pub use json::to_json;
pub use resolver::{FsResolver, MemoryResolver, Resolver};
pub use sources::{Location, Sources};
pub use span::Span;
pub use value::{Setting, Value, ValueKind};

/// A parsed file: its top-level settings, and the files its spans point into.
#[derive(Debug, Clone)]
pub struct Document {
    /// The settings of the top-level group, in file order.
    pub root: Vec<Setting>,
    pub sources: Sources,
}

/// How strictly to read.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct ParseOptions {
    /// `false` (the default) reads libconfig exactly: an unquoted word where a value is
    /// expected is an error. `true` reads it as `ValueKind::BareWord` (`true` and `false`
    /// stay booleans), for scene files that write `name = Lambertian;`.
    pub bare_words: bool,
}

/// Parses `text`, the content of the file called `name`; `@include`s are loaded through
/// `resolver`, relative to `name`'s directory.
pub fn parse(
    name: &str,
    text: &str,
    resolver: &dyn Resolver,
    opts: ParseOptions,
) -> Result<Document, ParseError> {
    if text.len() > u32::MAX as usize {
        return Err(ParseError {
            diagnostic: Diagnostic::error_without_span(format!("`{name}` is larger than 4 GiB")),
            sources: Sources::default(),
        });
    }
    let spliced =
        include::splice(name, text, resolver).map_err(|(diagnostic, sources)| ParseError {
            diagnostic,
            sources,
        })?;
    match grammar::parse_document(&spliced, opts) {
        Ok(root) => Ok(Document {
            root,
            sources: spliced.sources,
        }),
        Err(diagnostic) => Err(ParseError {
            diagnostic,
            sources: spliced.sources,
        }),
    }
}

/// Reads and parses the file at `path`, with includes read by `FsResolver`.
pub fn parse_file(path: &std::path::Path, opts: ParseOptions) -> Result<Document, ParseError> {
    let name = path.to_string_lossy().into_owned();
    let text = std::fs::read(path)
        .map_err(|err| format!("cannot read `{name}`: {err}"))
        .and_then(|bytes| {
            String::from_utf8(bytes).map_err(|err| {
                format!(
                    "`{name}` is not valid UTF-8 (at byte {})",
                    err.utf8_error().valid_up_to()
                )
            })
        })
        .map_err(|message| ParseError {
            diagnostic: Diagnostic::error_without_span(message),
            sources: Sources::default(),
        })?;
    parse(&name, &text, &FsResolver, opts)
}
