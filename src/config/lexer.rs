//! The lexer: spliced document text to tokens, following libconfig's flex scanner rule by rule.
//!
//! Whitespace is ` \t\n\r\f` and, as in libconfig 1.8, the control characters `\a \b \v`;
//! comments are `#` and `//` to the end of the line (or of the input) and `/* */` (an
//! unterminated block comment runs to the end of the input, which libconfig accepts). Tokens
//! never run across a segment boundary (an `@include` seam), except strings and comments, whose
//! scanner states carry across files in libconfig too. Names, numbers and punctuation are
//! matched with `nom`; numbers live in `number`. Bytes that were not UTF-8 (`decode`) are
//! skipped inside comments and reported anywhere else.

use super::consumed::consumed;
use super::decode::{Invalid, REPLACEMENT_LEN};
use super::diagnostic::Diagnostic;
use super::include::Spliced;
use super::number::{lex_number, NumberError};
use super::span::Span;
use super::token::{Token, TokenKind};
use nom::bytes::complete::take_while;
use nom::character::complete::satisfy;
use nom::{IResult, Parser};

/// Produces tokens one at a time, on demand.
pub(crate) struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    directives: &'a [Span],
    next_directive: usize,
    boundaries: &'a [u32],
    invalid: &'a [Invalid],
}

fn is_name_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '*'
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '*')
}

/// `[A-Za-z*][-A-Za-z0-9_*]*`.
fn name(i: &str) -> IResult<&str, &str> {
    consumed((satisfy(is_name_start), take_while(is_name_char))).parse(i)
}

impl<'a> Lexer<'a> {
    pub fn new(spliced: &'a Spliced) -> Self {
        Lexer {
            text: spliced.text(),
            pos: 0,
            directives: &spliced.directives,
            next_directive: 0,
            boundaries: &spliced.boundaries,
            invalid: &spliced.invalid,
        }
    }

    /// The text of `span`.
    pub fn slice(&self, span: Span) -> &'a str {
        &self.text[span.start as usize..span.end as usize]
    }

    /// The length of the document text.
    pub fn len(&self) -> usize {
        self.text.len()
    }

    /// The name that starts at `start`, and its span.
    pub fn name_at(&self, start: u32) -> (&'a str, Span) {
        let rest = &self.text[start as usize..];
        let len = rest.find(|c: char| !is_name_char(c)).unwrap_or(rest.len());
        (&rest[..len], Span::new(start, start + len as u32))
    }

    /// The end of the segment that contains `pos`: where the current input buffer ends.
    fn segment_end(&self, pos: usize) -> usize {
        let next = self.boundaries.partition_point(|&b| b as usize <= pos);
        self.boundaries
            .get(next)
            .map_or(self.text.len(), |&b| b as usize)
    }

    fn span(start: usize, end: usize) -> Span {
        Span::new(start as u32, end as u32)
    }

    /// The first run of bytes that were not UTF-8 within `start..end`, if any.
    fn invalid_in(&self, start: usize, end: usize) -> Option<&'a Invalid> {
        let first = self.invalid.partition_point(|i| (i.at as usize) < start);
        self.invalid.get(first).filter(|i| (i.at as usize) < end)
    }

    /// The error for bytes that are not UTF-8, found at `invalid` in a string or a token.
    fn not_utf8(invalid: &Invalid, in_string: bool) -> Diagnostic {
        let at = invalid.at as usize;
        let what = if in_string { " in a string" } else { "" };
        Diagnostic::error(
            Self::span(at, at + REPLACEMENT_LEN as usize),
            format!("bytes that are not UTF-8{what}: `{}`", invalid.escaped()),
        )
        .with_label("not UTF-8")
        .with_note(if in_string {
            "strings must be UTF-8 text (write a character as itself, or as UTF-8 `\\x` escapes)"
        } else {
            "outside comments, the text must be UTF-8 (a comment may hold any bytes)"
        })
    }

    /// Skips whitespace, comments and `@include` directives.
    fn skip_trivia(&mut self) {
        let bytes = self.text.as_bytes();
        loop {
            if let Some(directive) = self.directives.get(self.next_directive) {
                if directive.start as usize <= self.pos {
                    debug_assert_eq!(
                        directive.start as usize, self.pos,
                        "a token ran into a directive"
                    );
                    self.pos = directive.end as usize;
                    self.next_directive += 1;
                    continue;
                }
            }
            match bytes.get(self.pos) {
                Some(b' ' | b'\t' | b'\n' | b'\r' | b'\x0c' | b'\x07' | b'\x08' | b'\x0b') => {
                    self.pos += 1
                }
                Some(b'#') => self.skip_line_comment(),
                // `//` and `/*` open comments only when both characters lie in one segment.
                Some(b'/') if self.segment_end(self.pos) > self.pos + 1 => {
                    match bytes[self.pos + 1] {
                        b'/' => self.skip_line_comment(),
                        b'*' => self.skip_block_comment(),
                        _ => return,
                    }
                }
                _ => return,
            }
        }
    }

    /// Skips a `#` or `//` comment up to its newline. Since libconfig 1.7 such a comment is a
    /// scanner state, not one match: it may end its file without a newline, and when that file
    /// was included, it goes on in the including file after the directive, up to a newline.
    fn skip_line_comment(&mut self) {
        let rest = &self.text.as_bytes()[self.pos..];
        self.pos += rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
    }

    /// Skips `/* ... */`. The closing `*/` must lie within one segment, as a flex rule cannot
    /// match across two input buffers.
    fn skip_block_comment(&mut self) {
        let mut from = self.pos + 2;
        loop {
            match self.text[from..].find("*/") {
                None => {
                    self.pos = self.text.len();
                    return;
                }
                Some(i) => {
                    let at = from + i;
                    if self.segment_end(at) > at + 1 {
                        self.pos = at + 2;
                        return;
                    }
                    from = at + 1;
                }
            }
        }
    }

    /// The next token; `Eof` at the end, again and again.
    pub fn next_token(&mut self) -> Result<Token, Diagnostic> {
        self.skip_trivia();
        let start = self.pos;
        let end = self.segment_end(start);
        let rest = &self.text[start..end];
        let Some(first) = rest.chars().next() else {
            debug_assert_eq!(start, self.text.len(), "an empty segment is only ever last");
            return Ok(Token {
                kind: TokenKind::Eof,
                span: Self::span(start, start),
            });
        };
        let punct = match first {
            '=' | ':' => Some(TokenKind::Equals),
            ',' => Some(TokenKind::Comma),
            ';' => Some(TokenKind::Semicolon),
            '{' => Some(TokenKind::GroupStart),
            '}' => Some(TokenKind::GroupEnd),
            '[' => Some(TokenKind::ArrayStart),
            ']' => Some(TokenKind::ArrayEnd),
            '(' => Some(TokenKind::ListStart),
            ')' => Some(TokenKind::ListEnd),
            _ => None,
        };
        if let Some(kind) = punct {
            self.pos += 1;
            return Ok(Token {
                kind,
                span: Self::span(start, start + 1),
            });
        }
        if first == '"' {
            return self.string(start);
        }
        if let Ok((_, word)) = name(rest) {
            self.pos += word.len();
            let kind = if word.eq_ignore_ascii_case("true") {
                TokenKind::Bool(true)
            } else if word.eq_ignore_ascii_case("false") {
                TokenKind::Bool(false)
            } else {
                TokenKind::Name
            };
            return Ok(Token {
                kind,
                span: Self::span(start, self.pos),
            });
        }
        if let Some((len, value)) = lex_number(rest) {
            let span = Self::span(start, start + len);
            self.pos += len;
            return match value {
                Ok(kind) => Ok(Token { kind, span }),
                Err(err) => Err(number_error(span, &rest[..len], err)),
            };
        }
        if let Some(invalid) = self.invalid_in(start, start + 1) {
            return Err(Self::not_utf8(invalid, false));
        }
        let span = Self::span(start, start + first.len_utf8());
        let mut error = Diagnostic::error(
            span,
            format!("unexpected character `{}`", first.escape_debug()),
        )
        .with_label("not part of any libconfig token");
        if rest.starts_with("@include") {
            error = error.with_note("`@include \"file\"` must start its own line");
        }
        Err(error)
    }

    /// A string literal starting with the quote at `start`. Escapes: `\\ \" \a \b \f \n \r \t
    /// \v \xHH`; a backslash before anything else stays a backslash, as in libconfig.
    fn string(&mut self, start: usize) -> Result<Token, Diagnostic> {
        let bytes = self.text.as_bytes();
        let mut value = Vec::new();
        let mut pos = start + 1;
        loop {
            let run = bytes[pos..]
                .iter()
                .position(|&b| b == b'"' || b == b'\\')
                .unwrap_or(bytes.len() - pos);
            value.extend_from_slice(&bytes[pos..pos + run]);
            pos += run;
            match bytes.get(pos) {
                None => {
                    return Err(Diagnostic::error(
                        Self::span(start, start + 1),
                        "unterminated string",
                    )
                    .with_label("this string is never closed"))
                }
                Some(b'"') => {
                    if let Some(invalid) = self.invalid_in(start, pos) {
                        return Err(Self::not_utf8(invalid, true));
                    }
                    self.pos = pos + 1;
                    return Ok(Token {
                        kind: TokenKind::Str(value),
                        span: Self::span(start, pos + 1),
                    });
                }
                Some(_) => {
                    // An escape must lie within one segment, like any flex match.
                    let escape = &bytes[pos + 1..self.segment_end(pos)];
                    let simple = match escape.first() {
                        Some(b'\\') => Some(b'\\'),
                        Some(b'"') => Some(b'"'),
                        Some(b'a') => Some(0x07),
                        Some(b'b') => Some(0x08),
                        Some(b'f') => Some(0x0c),
                        Some(b'n') => Some(b'\n'),
                        Some(b'r') => Some(b'\r'),
                        Some(b't') => Some(b'\t'),
                        Some(b'v') => Some(0x0b),
                        _ => None,
                    };
                    if let Some(byte) = simple {
                        value.push(byte);
                        pos += 2;
                    } else if let Some(byte) = hex_escape(escape) {
                        value.push(byte);
                        pos += 4;
                    } else {
                        value.push(b'\\');
                        pos += 1;
                    }
                }
            }
        }
    }
}

/// The first characters of `text`, with `…` when it is longer, for quoting it in a message.
pub(crate) fn shortened(text: &str) -> String {
    const SHOWN: usize = 24;
    match text.char_indices().nth(SHOWN) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_owned(),
    }
}

/// The error for a numeric literal at `span` (with text `text`) that has no value.
fn number_error(span: Span, text: &str, err: NumberError) -> Diagnostic {
    let quoted = shortened(text);
    match err {
        NumberError::TooLarge => {
            Diagnostic::error(span, format!("integer `{quoted}` does not fit in 64 bits"))
                .with_label("out of range")
                .with_note("integers range from -9223372036854775808 to 9223372036854775807")
        }
        NumberError::RadixTooLarge(r) => Diagnostic::error(
            span,
            format!("{} literal `{quoted}` does not fit in 64 bits", r.name),
        )
        .with_label("out of range")
        .with_note(
            "libconfig reads hexadecimal, binary and octal literals as signed 64-bit integers: at \
             most 0x7FFFFFFFFFFFFFFF (only 0x80000000 to 0xFFFFFFFF wrap, to negative 32-bit ints)",
        ),
        NumberError::TooManyDigits(r) => Diagnostic::error(
            span,
            format!(
                "{} literal `{quoted}` has more than {} digits",
                r.name, r.max_digits
            ),
        )
        .with_label("too many digits")
        .with_note(format!(
            "libconfig reads at most {} {} digits, leading zeros included, and the digits after \
             them as a second number",
            r.max_digits, r.name
        )),
    }
}

/// The byte of `xHH` at the start of `escape` (after the backslash).
fn hex_escape(escape: &[u8]) -> Option<u8> {
    match escape {
        [b'x' | b'X', high, low, ..] if high.is_ascii_hexdigit() && low.is_ascii_hexdigit() => {
            let digits = std::str::from_utf8(&escape[1..3]).ok()?;
            u8::from_str_radix(digits, 16).ok()
        }
        _ => None,
    }
}
