//! `consumed`: the text a `nom` parser matched, measured by length.
//!
//! This stands in for `nom::combinator::recognize`, which finds the match by pointer offset:
//! nom 8.0.0's complete `&str` scanners (`digit0`, `take_while`, ...) return an empty remainder
//! that points at the start of their input when they consume all of it, so `recognize` cuts a
//! match short at the end of the input (`0.5` read as `0.`). Lengths are always right.

use nom::error::Error;
use nom::{IResult, Parser};

/// A parser that runs `parser` and returns the slice of input it consumed.
pub(crate) fn consumed<'a, P>(
    mut parser: P,
) -> impl Parser<&'a str, Output = &'a str, Error = Error<&'a str>>
where
    P: Parser<&'a str, Error = Error<&'a str>>,
{
    move |i: &'a str| -> IResult<&'a str, &'a str> {
        let (rest, _) = parser.parse(i)?;
        Ok((rest, &i[..i.len() - rest.len()]))
    }
}
