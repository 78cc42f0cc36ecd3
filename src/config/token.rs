//! `Token`: the lexical units of libconfig, as its scanner returns them.

use super::span::Span;

/// One token and where it is.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Token {
    pub kind: TokenKind,
    pub span: Span,
}

/// The kinds of tokens. Literals carry their value, already converted.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum TokenKind {
    /// `[A-Za-z*][-A-Za-z0-9_*]*` that is not `true` or `false`.
    Name,
    Bool(bool),
    Int(i32),
    Int64(i64),
    Float(f64),
    /// One string literal's bytes, escapes resolved (a `\xHH` escape may make them invalid
    /// UTF-8 until joined with the next literal, so they stay bytes here).
    Str(Vec<u8>),
    /// `=` or `:`.
    Equals,
    Comma,
    Semicolon,
    GroupStart,
    GroupEnd,
    ArrayStart,
    ArrayEnd,
    ListStart,
    ListEnd,
    Eof,
}

impl TokenKind {
    /// Whether a value can start with this token (in a strict parse; bare words aside).
    pub fn starts_value(&self) -> bool {
        matches!(
            self,
            TokenKind::Bool(_)
                | TokenKind::Int(_)
                | TokenKind::Int64(_)
                | TokenKind::Float(_)
                | TokenKind::Str(_)
                | TokenKind::GroupStart
                | TokenKind::ArrayStart
                | TokenKind::ListStart
        )
    }
}
