//! The grammar: tokens to the value tree, as libconfig's bison grammar reads them.
//!
//! ```text
//! document  = setting*                              (the top level is a group)
//! setting   = NAME ("=" | ":") value (";" | ",")?
//! value     = scalar | "{" setting* "}" | "[" scalars? "]" | "(" values? ")"
//! values    = value ("," value?)*                   (so trailing and repeated commas pass)
//! scalar    = BOOL | INT | INT64 | FLOAT | STRING+  (adjacent strings are joined)
//! ```
//! Beyond the grammar, as libconfig checks while building: names are unique within a group and
//! all elements of an array have one type. Nesting is limited to `MAX_DEPTH` levels, so that no
//! input can exhaust the stack. It knows nothing of files; spans are resolved by `Sources`.
//!
//! Values go into a `Tree`: each parsed value waits on a stack until its aggregate closes, when
//! the aggregate's children move into the tree as one block.

use super::diagnostic::Diagnostic;
use super::include::Spliced;
use super::lexer::{shortened, Lexer};
use super::sources::Sources;
use super::span::Span;
use super::token::{Token, TokenKind};
use super::tree::{Kind, Node, Tree};
use super::ParseOptions;
use std::collections::HashMap;

/// Up to this many settings, a group checks for duplicate names by scanning.
const SCAN_LIMIT: usize = 16;

/// How deep groups, arrays and lists may nest inside the top level.
pub const MAX_DEPTH: usize = 256;

/// Parses a spliced document into its value tree.
pub(crate) fn parse_document(spliced: &Spliced, opts: ParseOptions) -> Result<Tree, Diagnostic> {
    let mut parser = Parser {
        lexer: Lexer::new(spliced),
        peeked: None,
        last_end: 0,
        opts,
        sources: &spliced.sources,
        tree: Tree::default(),
        open: Vec::new(),
    };
    let root = parser.settings(None, 0)?;
    parser.tree.finish(root);
    Ok(parser.tree)
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    peeked: Option<Token>,
    /// Where the last token taken ends.
    last_end: u32,
    opts: ParseOptions,
    sources: &'a Sources,
    tree: Tree,
    /// The values parsed in the aggregates still open, innermost last, waiting to be placed.
    open: Vec<Node>,
}

/// What closes the list being parsed, for messages.
#[derive(Clone, Copy)]
enum Closer {
    Array,
    List,
}

impl Closer {
    fn token(self) -> TokenKind {
        match self {
            Closer::Array => TokenKind::ArrayEnd,
            Closer::List => TokenKind::ListEnd,
        }
    }

    fn text(self) -> &'static str {
        match self {
            Closer::Array => "`]`",
            Closer::List => "`)`",
        }
    }
}

impl<'a> Parser<'a> {
    fn peek(&mut self) -> Result<&Token, Diagnostic> {
        if self.peeked.is_none() {
            self.peeked = Some(self.lexer.next_token()?);
        }
        Ok(self.peeked.as_ref().expect("just filled"))
    }

    fn bump(&mut self) -> Result<Token, Diagnostic> {
        self.peek()?;
        let token = self.peeked.take().expect("peek filled it");
        self.last_end = token.span.end;
        Ok(token)
    }

    /// How a token is named in "found ..." messages.
    fn describe(&self, token: &Token) -> String {
        match token.kind {
            TokenKind::Eof => "end of file".to_owned(),
            TokenKind::Str(_) => "a string".to_owned(),
            _ => format!("`{}`", shortened(self.lexer.slice(token.span))),
        }
    }

    fn unexpected(&self, token: &Token, expected: &str) -> Diagnostic {
        Diagnostic::error(
            token.span,
            format!("expected {expected}, found {}", self.describe(token)),
        )
        .with_label(format!("expected {expected}"))
    }

    fn at(&self, span: Span) -> String {
        self.sources.location(span).to_string()
    }

    /// The settings of a group opened at `open` (`None` for the top level), up to and including
    /// its closing `}` (or the end of the input at the top level); returns the group's payload.
    fn settings(&mut self, open: Option<Span>, depth: usize) -> Result<u64, Diagnostic> {
        let mark = self.open.len();
        // Names seen so far, hashed only once a group grows large: most groups hold a handful
        // of settings, where a scan is cheaper than hashing.
        let mut seen: HashMap<&str, Span> = HashMap::new();
        loop {
            let previous_end = self.last_end;
            let token = self.bump()?;
            let count = self.open.len() - mark;
            match (&token.kind, open) {
                (TokenKind::Eof, None) | (TokenKind::GroupEnd, Some(_)) => {
                    return Ok(self.place(mark));
                }
                (TokenKind::Name, _) => {
                    let word = self.lexer.slice(token.span);
                    if count == SCAN_LIMIT {
                        let lexer = &self.lexer;
                        seen.extend(self.open[mark..].iter().map(|s| lexer.name_at(s.name)));
                    }
                    let first = if count < SCAN_LIMIT {
                        self.open[mark..]
                            .iter()
                            .map(|s| self.lexer.name_at(s.name))
                            .find(|&(name, _)| name == word)
                            .map(|(_, span)| span)
                    } else {
                        seen.get(word).copied()
                    };
                    let name = shortened(word);
                    if let Some(first) = first {
                        return Err(Diagnostic::error(
                            token.span,
                            format!("duplicate setting name `{name}`"),
                        )
                        .with_label("set a second time here")
                        .with_note(format!("`{name}` was first set at {}", self.at(first))));
                    }
                    if count >= SCAN_LIMIT {
                        seen.insert(word, token.span);
                    }
                    let equals = self.bump()?;
                    if equals.kind != TokenKind::Equals {
                        let mut error = self
                            .unexpected(&equals, &format!("`=` or `:` after `{name}`"))
                            .with_label("expected `=` or `:`");
                        if count > 0 && token.span.start == previous_end {
                            // `5l` or `-0x10` lex as a value followed by a name: say so.
                            error = error.with_note(format!(
                                "`{name}` is glued to the value before it, so it reads as the \
                                 name of a new setting"
                            ));
                            if name.eq_ignore_ascii_case("l") || name.eq_ignore_ascii_case("ll") {
                                error = error.with_note(
                                    "a 64-bit integer is marked with an upper-case `L` or `LL`; \
                                     floats take no suffix",
                                );
                            }
                        }
                        return Err(error);
                    }
                    let mut value = self.value(depth)?;
                    if matches!(self.peek()?.kind, TokenKind::Semicolon | TokenKind::Comma) {
                        self.bump()?;
                    }
                    value.name = token.span.start;
                    self.open.push(value);
                }
                (_, None) => {
                    let error = self.unexpected(&token, "a setting name");
                    return Err(match token.kind {
                        TokenKind::GroupEnd => error.with_note("this `}` closes no group"),
                        _ if token.kind.starts_value() => {
                            error.with_note("each value needs a name: `name = value;`")
                        }
                        _ => error,
                    });
                }
                (_, Some(open)) => {
                    let error = self.unexpected(&token, "a setting name or `}`");
                    return Err(if token.kind == TokenKind::Eof {
                        error.with_note(format!(
                            "the group opened at {} is never closed",
                            self.at(open)
                        ))
                    } else {
                        error
                    });
                }
            }
        }
    }

    /// Places the values parsed since `mark` in the tree, as the children of the aggregate
    /// that just closed, and returns its payload.
    fn place(&mut self, mark: usize) -> u64 {
        let (done, total) = (self.last_end as usize, self.lexer.len());
        self.tree.reserve(self.open.len() - mark, done, total);
        let payload = self.tree.push_block(&self.open[mark..]);
        self.open.truncate(mark);
        payload
    }

    /// Checks that opening one more aggregate at `open` stays within `MAX_DEPTH`.
    fn deeper(&self, open: Span, depth: usize) -> Result<usize, Diagnostic> {
        if depth >= MAX_DEPTH {
            return Err(Diagnostic::error(open, "nesting too deep")
                .with_label(format!("this opens level {}", depth + 1))
                .with_note(format!(
                    "groups, arrays and lists nest at most {MAX_DEPTH} levels deep"
                )));
        }
        Ok(depth + 1)
    }

    /// One value (the next token must start one), not yet named.
    fn value(&mut self, depth: usize) -> Result<Node, Diagnostic> {
        let token = self.bump()?;
        let span = token.span;
        let (kind, payload) = match token.kind {
            TokenKind::GroupStart => {
                let payload = self.settings(Some(span), self.deeper(span, depth)?)?;
                return Ok(self.close(Kind::Group, payload, span));
            }
            TokenKind::ArrayStart => {
                let payload = self.elements(Closer::Array, span, self.deeper(span, depth)?)?;
                return Ok(self.close(Kind::Array, payload, span));
            }
            TokenKind::ListStart => {
                let payload = self.elements(Closer::List, span, self.deeper(span, depth)?)?;
                return Ok(self.close(Kind::List, payload, span));
            }
            TokenKind::Bool(b) => (Kind::Bool, u64::from(b)),
            TokenKind::Int(i) => (Kind::Int, u64::from(i as u32)),
            TokenKind::Int64(i) => (Kind::Int64, i as u64),
            TokenKind::Float(f) => (Kind::Float, f.to_bits()),
            TokenKind::Str(bytes) => return self.string(bytes, span),
            TokenKind::Name if self.opts.bare_words => {
                let word = self.lexer.slice(span);
                (Kind::BareWord, self.tree.push_string(word))
            }
            TokenKind::Name => {
                let word = shortened(self.lexer.slice(span));
                return Err(self
                    .unexpected(&token, "a value")
                    .with_note(format!("strings must be quoted: \"{word}\"")));
            }
            _ => return Err(self.unexpected(&token, "a value")),
        };
        Ok(Node::new(kind, span, payload))
    }

    /// An aggregate value that opened at `open` and just closed with the previous token.
    fn close(&self, kind: Kind, payload: u64, open: Span) -> Node {
        Node::new(kind, Span::new(open.start, self.last_end), payload)
    }

    /// A string value: this literal and every literal right after it, joined.
    fn string(&mut self, mut bytes: Vec<u8>, first: Span) -> Result<Node, Diagnostic> {
        let mut span = first;
        while let TokenKind::Str(_) = self.peek()?.kind {
            let token = self.bump()?;
            let TokenKind::Str(more) = token.kind else {
                unreachable!("peeked a string")
            };
            bytes.extend_from_slice(&more);
            span = span.to(token.span);
        }
        match std::str::from_utf8(&bytes) {
            Ok(text) => Ok(Node::new(Kind::String, span, self.tree.push_string(text))),
            Err(_) => Err(Diagnostic::error(span, "string is not valid UTF-8")
                .with_label("its `\\x` escapes do not form UTF-8 characters")),
        }
    }

    /// The elements of an array or list opened at `open`, through the closing bracket; returns
    /// its payload.
    fn elements(&mut self, closer: Closer, open: Span, depth: usize) -> Result<u64, Diagnostic> {
        let close = closer.token();
        let mark = self.open.len();
        // After `[` or `,` a value may come; right after a value only `,` or the closer.
        let mut after_value = false;
        loop {
            let bare_words = self.opts.bare_words;
            let empty = self.open.len() == mark;
            let token = self.peek()?;
            if token.kind == close {
                self.bump()?;
                return Ok(self.place(mark));
            }
            if token.kind == TokenKind::Comma && !empty {
                self.bump()?;
                after_value = false;
                continue;
            }
            let starts_value =
                token.kind.starts_value() || (token.kind == TokenKind::Name && bare_words);
            if after_value || !starts_value {
                let token = token.clone();
                let expected = if after_value {
                    format!("`,` or {}", closer.text())
                } else {
                    format!("a value or {}", closer.text())
                };
                let mut error = self.unexpected(&token, &expected);
                if token.kind == TokenKind::Eof {
                    error = error.with_note(format!(
                        "the {} opened at {} is never closed",
                        match closer {
                            Closer::Array => "array",
                            Closer::List => "list",
                        },
                        self.at(open)
                    ));
                } else if after_value && starts_value {
                    error = error.with_note("elements are separated by commas");
                } else if token.kind == TokenKind::Name {
                    let word = shortened(self.lexer.slice(token.span));
                    error = error.with_note(format!("strings must be quoted: \"{word}\""));
                }
                return Err(error);
            }
            let value = self.value(depth)?;
            if let Closer::Array = closer {
                self.check_array_element(self.open.get(mark).filter(|_| !empty), &value)?;
            }
            self.open.push(value);
            after_value = true;
        }
    }

    /// An array holds scalars of one type, as libconfig's `config_setting_set_*_elem` insists.
    fn check_array_element(&self, first: Option<&Node>, value: &Node) -> Result<(), Diagnostic> {
        let type_name = value.kind.type_name();
        if !value.kind.is_scalar() {
            return Err(Diagnostic::error(
                value.span,
                format!("an array cannot hold {}", with_article(type_name)),
            )
            .with_label("not a scalar")
            .with_note("arrays hold scalars of one type; use a list `( ... )` for groups, arrays and lists"));
        }
        if let Some(first) = first {
            if first.kind != value.kind {
                let first_name = first.kind.type_name();
                return Err(Diagnostic::error(
                    value.span,
                    format!("mismatched element type in array: {type_name} after {first_name}"),
                )
                .with_label(format!("this is {}", with_article(type_name)))
                .with_note(format!(
                    "the first element, at {}, is {}; all elements of an array have its type \
                     (use a list `( ... )` to mix types)",
                    self.at(first.span),
                    with_article(first_name)
                )));
            }
        }
        Ok(())
    }
}

/// "an int", "a float": a type name with its indefinite article.
fn with_article(type_name: &str) -> String {
    let article = if type_name.starts_with(['a', 'i']) {
        "an"
    } else {
        "a"
    };
    format!("{article} {type_name}")
}
