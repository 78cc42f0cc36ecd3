//! Numeric literals: which of libconfig's number patterns matches longest, and its value.
//!
//! libconfig's scanner (flex) takes the longest match among its rules, so `0x1F` is one hex
//! literal, `1e5` a float, and `1e` the integer `1` followed by the name `e`. The patterns here
//! are those rules, written with `nom`; the conversions follow the C functions libconfig calls
//! (`atof`, `strtoll`, `strtoul`), with errors instead of silent wrap-around beyond 64 bits.

use super::consumed::consumed;
use super::token::TokenKind;
use nom::bytes::complete::take_while1;
use nom::character::complete::{char, digit0, digit1, one_of};
use nom::combinator::opt;
use nom::{IResult, Parser};

/// The literal kinds, in libconfig's rule order (which breaks ties between equal lengths).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pattern {
    Float,
    Integer,
    Integer64,
    Radix { radix: u32, long: bool },
}

/// Why a number could not be converted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum NumberError {
    /// The literal needs more than 64 bits.
    TooLarge,
}

type Res<'a> = IResult<&'a str, &'a str>;

fn sign(i: &str) -> Res<'_> {
    consumed(opt(one_of("+-"))).parse(i)
}

fn exponent(i: &str) -> Res<'_> {
    consumed((one_of("eE"), opt(one_of("+-")), digit1)).parse(i)
}

/// `[-+]?[0-9]*\.[0-9]*([eE][-+]?[0-9]+)?` or `[-+]?[0-9]+(\.[0-9]*)?[eE][-+]?[0-9]+`.
fn float(i: &str) -> Res<'_> {
    let with_point = consumed((sign, digit0, char('.'), digit0, opt(exponent))).parse(i);
    let with_exponent = consumed((sign, digit1, opt((char('.'), digit0)), exponent)).parse(i);
    match (with_point, with_exponent) {
        (Ok(a), Ok(b)) => Ok(if a.1.len() >= b.1.len() { a } else { b }),
        (Ok(a), Err(_)) => Ok(a),
        (Err(_), b) => b,
    }
}

/// `[-+]?[0-9]+`.
fn integer(i: &str) -> Res<'_> {
    consumed((sign, digit1)).parse(i)
}

/// `[-+]?[0-9]+L(L)?`.
fn integer64(i: &str) -> Res<'_> {
    consumed((sign, digit1, char('L'), opt(char('L')))).parse(i)
}

/// `0` + one of `prefixes` + digits of `radix`, optionally followed by `L` or `LL` when `long`.
fn radix<'a>(i: &'a str, prefixes: &'static str, radix: u32, long: bool) -> Res<'a> {
    let digits = take_while1(move |c: char| c.is_digit(radix));
    if long {
        consumed((
            char('0'),
            one_of(prefixes),
            digits,
            char('L'),
            opt(char('L')),
        ))
        .parse(i)
    } else {
        consumed((char('0'), one_of(prefixes), digits)).parse(i)
    }
}

/// The longest numeric literal at the start of `i`: its length and value; `None` when no
/// number pattern matches there.
pub(crate) fn lex_number(i: &str) -> Option<(usize, Result<TokenKind, NumberError>)> {
    let radixes = [("xX", 16), ("bB", 2), ("oOqQ", 8)];
    let mut best: Option<(usize, Pattern)> = None;
    fn consider(best: &mut Option<(usize, Pattern)>, result: Res<'_>, pattern: Pattern) {
        if let Ok((_, matched)) = result {
            // Strictly longer wins; on a tie the earlier rule stays, as in flex.
            if best.is_none_or(|(len, _)| matched.len() > len) {
                *best = Some((matched.len(), pattern));
            }
        }
    }
    // A radix literal is at least three characters, and where one matches, the other patterns
    // match only its leading `0`: so the others are tried only when no radix literal matches.
    if i.starts_with('0') {
        for (prefixes, r) in radixes {
            for long in [false, true] {
                consider(
                    &mut best,
                    radix(i, prefixes, r, long),
                    Pattern::Radix { radix: r, long },
                );
            }
        }
    }
    if best.is_none() {
        consider(&mut best, float(i), Pattern::Float);
        consider(&mut best, integer(i), Pattern::Integer);
        consider(&mut best, integer64(i), Pattern::Integer64);
    }
    let (len, pattern) = best?;
    let text = &i[..len];
    Some((len, convert(text, pattern)))
}

fn convert(text: &str, pattern: Pattern) -> Result<TokenKind, NumberError> {
    match pattern {
        Pattern::Float => Ok(TokenKind::Float(float_value(text))),
        Pattern::Integer => {
            let value: i64 = text.parse().map_err(|_| NumberError::TooLarge)?;
            Ok(match i32::try_from(value) {
                Ok(small) => TokenKind::Int(small),
                Err(_) => TokenKind::Int64(value),
            })
        }
        Pattern::Integer64 => {
            let digits = text.trim_end_matches('L');
            let value: i64 = digits.parse().map_err(|_| NumberError::TooLarge)?;
            Ok(TokenKind::Int64(value))
        }
        Pattern::Radix { radix, long } => {
            let digits = text[2..].trim_end_matches('L');
            let value = u64::from_str_radix(digits, radix).map_err(|_| NumberError::TooLarge)?;
            // libconfig stores these bit patterns: up to 32 bits they are an int (so 0xFFFFFFFF
            // is -1), beyond that, or with `L`, an int64 (so 0xFFFFFFFFFFFFFFFF is -1 too).
            Ok(match u32::try_from(value) {
                Ok(bits) if !long => TokenKind::Int(bits as i32),
                _ => TokenKind::Int64(value as i64),
            })
        }
    }
}

/// The value C's `atof` gives a text matched by `float`: with no digit before or after the
/// point (`.`, `-.`, `.e5`) nothing converts and the result is 0.0. Otherwise Rust's parser
/// accepts every form the pattern matches (`1.`, `.5`, `1.e5`, a leading `+`) and rounds
/// correctly, as glibc's does.
fn float_value(text: &str) -> f64 {
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    if !mantissa.bytes().any(|b| b.is_ascii_digit()) {
        return 0.0;
    }
    text.parse()
        .unwrap_or_else(|err| unreachable!("`{text}` is a well-formed float: {err}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lex(i: &str) -> (usize, TokenKind) {
        let (len, value) = lex_number(i).expect("a number");
        (len, value.expect("in range"))
    }

    #[test]
    fn longest_match_decides_the_kind() {
        assert_eq!(lex("0x1F;"), (4, TokenKind::Int(31)));
        assert_eq!(lex("1e5,"), (3, TokenKind::Float(1e5)));
        assert_eq!(lex("1e;"), (1, TokenKind::Int(1)));
        assert_eq!(lex("1.5L"), (3, TokenKind::Float(1.5)));
        assert_eq!(lex("5LL"), (3, TokenKind::Int64(5)));
        assert_eq!(lex("0b101"), (5, TokenKind::Int(5)));
        assert_eq!(lex("0q17"), (4, TokenKind::Int(15)));
        assert_eq!(lex("-0x10"), (2, TokenKind::Int(0)));
        // A prefix without digits is no radix literal: the `0` stands alone.
        assert_eq!(lex("0x;"), (1, TokenKind::Int(0)));
        assert_eq!(lex("0b2"), (1, TokenKind::Int(0)));
        assert_eq!(lex("0.5"), (3, TokenKind::Float(0.5)));
        assert_eq!(lex("0e1"), (3, TokenKind::Float(0.0)));
    }

    #[test]
    fn regression_literals_that_end_the_input_are_read_whole() {
        // nom 8.0.0's `recognize` cut these short when nothing followed them.
        assert_eq!(lex("0.5"), (3, TokenKind::Float(0.5)));
        assert_eq!(lex("12"), (2, TokenKind::Int(12)));
        assert_eq!(lex("-1.25"), (5, TokenKind::Float(-1.25)));
        assert_eq!(lex("0x1f"), (4, TokenKind::Int(31)));
    }

    #[test]
    fn odd_floats_read_as_atof_does() {
        assert_eq!(lex("."), (1, TokenKind::Float(0.0)));
        assert_eq!(lex("-."), (2, TokenKind::Float(0.0)));
        assert_eq!(lex(".e5"), (3, TokenKind::Float(0.0)));
        assert_eq!(lex("1."), (2, TokenKind::Float(1.0)));
        assert_eq!(lex("-.5e-1"), (6, TokenKind::Float(-0.05)));
    }

    #[test]
    fn integers_promote_and_overflow() {
        assert_eq!(lex("2147483647"), (10, TokenKind::Int(i32::MAX)));
        assert_eq!(lex("2147483648"), (10, TokenKind::Int64(1 << 31)));
        assert_eq!(lex("0xFFFFFFFF"), (10, TokenKind::Int(-1)));
        assert_eq!(lex("0x100000000"), (11, TokenKind::Int64(1 << 32)));
        assert_eq!(
            lex_number("9223372036854775808").map(|(_, v)| v),
            Some(Err(NumberError::TooLarge))
        );
    }
}
