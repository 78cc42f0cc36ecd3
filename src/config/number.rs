//! Numeric literals: which of libconfig's number patterns matches longest, and its value.
//!
//! libconfig's scanner (flex) takes the longest match among its rules, so `0x1F` is one hex
//! literal, `1e5` a float, and `1e` the integer `1` followed by the name `e`. The patterns here
//! are those of libconfig 1.8's `lib/scanner.l`, written with `nom`, and the conversions follow
//! the C functions it calls (`atof`, and `strtoll` in `libconfig_parse_integer` of
//! `lib/util.c`):
//!
//! - a decimal integer is an int when it fits in 32 bits, an int64 when it fits in 64 (or has
//!   `L`/`LL`), and an error beyond;
//! - a hex, binary or octal literal has at most 16, 64 or 21 digits (longer ones stop there, so
//!   the digits after them are a second token, which no grammar rule accepts) and is read as a
//!   signed 64-bit integer: beyond `0x7FFFFFFFFFFFFFFF` it is an error; a value from
//!   `0x80000000` to `0xFFFFFFFF` wraps to a negative 32-bit int, with or without `L`; the
//!   result is an int64 when it lies outside 32 bits or has `L`/`LL`;
//! - a float beyond the range of f64 is an infinity, as `atof` returns.

use super::consumed::consumed;
use super::token::TokenKind;
use nom::bytes::complete::take_while_m_n;
use nom::character::complete::{char, digit0, digit1, one_of};
use nom::combinator::opt;
use nom::{IResult, Parser};

/// The literal kinds, in libconfig's rule order (which breaks ties between equal lengths).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pattern {
    Float,
    Integer,
    Integer64,
    Radix(Radix),
}

/// A hex, binary or octal literal: `0`, a prefix letter, at most `max_digits` digits, then an
/// optional `L` or `LL`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Radix {
    pub radix: u32,
    pub prefixes: &'static str,
    pub max_digits: usize,
    /// How the notation is called in messages.
    pub name: &'static str,
}

/// libconfig 1.8's `bin`, `oct` and `hex` rules.
pub(crate) const RADIXES: [Radix; 3] = [
    Radix {
        radix: 2,
        prefixes: "bB",
        max_digits: 64,
        name: "binary",
    },
    Radix {
        radix: 8,
        prefixes: "oOqQ",
        max_digits: 21,
        name: "octal",
    },
    Radix {
        radix: 16,
        prefixes: "xX",
        max_digits: 16,
        name: "hexadecimal",
    },
];

/// Why a number could not be converted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum NumberError {
    /// A decimal integer needs more than 64 bits.
    TooLarge,
    /// A hex, binary or octal literal exceeds `i64::MAX`.
    RadixTooLarge(Radix),
    /// A hex, binary or octal literal of the most digits its rule takes is followed by a
    /// further digit: libconfig reads that digit as a second number, which is always an error.
    TooManyDigits(Radix),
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

/// `0[prefixes][digits]{1,max_digits}(L(L)?)?`.
fn radix(i: &str, r: Radix) -> Res<'_> {
    let digits = take_while_m_n(1, r.max_digits, move |c: char| c.is_digit(r.radix));
    consumed((
        char('0'),
        one_of(r.prefixes),
        digits,
        opt((char('L'), opt(char('L')))),
    ))
    .parse(i)
}

/// The longest numeric literal at the start of `i`: its length and value; `None` when no
/// number pattern matches there.
pub(crate) fn lex_number(i: &str) -> Option<(usize, Result<TokenKind, NumberError>)> {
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
        for r in RADIXES {
            consider(&mut best, radix(i, r), Pattern::Radix(r));
        }
    }
    if best.is_none() {
        consider(&mut best, float(i), Pattern::Float);
        consider(&mut best, integer(i), Pattern::Integer);
        consider(&mut best, integer64(i), Pattern::Integer64);
    }
    let (len, pattern) = best?;
    let text = &i[..len];
    if let Pattern::Radix(r) = pattern {
        if text.len() == 2 + r.max_digits && i[len..].starts_with(|c: char| c.is_ascii_digit()) {
            // The run of digits goes on past what the rule takes: say so about all of it.
            let more = i[len..].bytes().take_while(u8::is_ascii_digit).count();
            return Some((len + more, Err(NumberError::TooManyDigits(r))));
        }
    }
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
        Pattern::Radix(r) => {
            let digits = text[2..].trim_end_matches('L');
            let long = digits.len() < text.len() - 2;
            // `strtoll`: a signed 64-bit result, out of range beyond it.
            let value =
                i64::from_str_radix(digits, r.radix).map_err(|_| NumberError::RadixTooLarge(r))?;
            // libconfig then takes 0x80000000..=0xFFFFFFFF as the 32-bit int of those bits,
            // before looking at the suffix: so 0xFFFFFFFF and 0xFFFFFFFFL are both -1.
            let value = match u32::try_from(value) {
                Ok(bits) => i64::from(bits as i32),
                Err(_) => value,
            };
            Ok(match i32::try_from(value) {
                Ok(small) if !long => TokenKind::Int(small),
                _ => TokenKind::Int64(value),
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

    fn error(i: &str) -> (usize, NumberError) {
        let (len, value) = lex_number(i).expect("a number");
        (len, value.expect_err("out of range"))
    }

    #[test]
    fn radix_literals_are_signed_64_bit_and_wrap_from_32_bits_as_libconfig_18() {
        let [bin, _, hex] = RADIXES;
        // The wrap to a negative int happens before the suffix is looked at.
        assert_eq!(lex("0xFFFFFFFFL"), (11, TokenKind::Int64(-1)));
        assert_eq!(lex("0x80000000LL"), (12, TokenKind::Int64(-(1 << 31))));
        assert_eq!(
            lex("0x7FFFFFFFL"),
            (11, TokenKind::Int64(i64::from(i32::MAX)))
        );
        assert_eq!(lex("0o37777777777"), (13, TokenKind::Int(-1)));
        assert_eq!(lex("0x7FFFFFFFFFFFFFFF"), (18, TokenKind::Int64(i64::MAX)));
        assert_eq!(
            error("0x8000000000000000"),
            (18, NumberError::RadixTooLarge(hex))
        );
        assert_eq!(
            error("0xFFFFFFFFFFFFFFFFL"),
            (19, NumberError::RadixTooLarge(hex))
        );
        let ones = format!("0b{}", "1".repeat(64));
        assert_eq!(error(&ones), (66, NumberError::RadixTooLarge(bin)));
        let ones = format!("0b{}", "1".repeat(63));
        assert_eq!(lex(&ones), (65, TokenKind::Int64(i64::MAX)));
        // 21 octal digits cannot exceed i64::MAX.
        let sevens = format!("0o{}", "7".repeat(21));
        assert_eq!(lex(&sevens), (23, TokenKind::Int64(i64::MAX)));
    }

    #[test]
    fn radix_literals_stop_at_their_most_digits() {
        let [bin, oct, hex] = RADIXES;
        // A digit after the most digits is an error over the whole run.
        assert_eq!(
            error("0x00000000000000001;"),
            (19, NumberError::TooManyDigits(hex))
        );
        let long = format!("0b{}23", "0".repeat(64));
        assert_eq!(error(&long), (68, NumberError::TooManyDigits(bin)));
        let long = format!("0q{}8", "0".repeat(21));
        assert_eq!(error(&long), (24, NumberError::TooManyDigits(oct)));
        // A letter after them starts a name, as in libconfig: the literal ends there.
        assert_eq!(
            lex("0x1234567890ABCDEFA"),
            (18, TokenKind::Int64(0x1234567890ABCDEF))
        );
        // With a suffix the literal has ended, and what follows is the grammar's business.
        assert_eq!(lex("0x0000000000000001L2"), (19, TokenKind::Int64(1)));
    }

    #[test]
    fn floats_beyond_f64_are_infinite_as_atof_gives() {
        assert_eq!(lex("1e400"), (5, TokenKind::Float(f64::INFINITY)));
        assert_eq!(lex("-1.5e999"), (8, TokenKind::Float(f64::NEG_INFINITY)));
        assert_eq!(lex("1e-400"), (6, TokenKind::Float(0.0)));
    }
}
