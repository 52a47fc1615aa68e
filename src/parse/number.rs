//! The number grammar of LIGGGHTS output.

use nom::branch::alt;
use nom::bytes::complete::tag_no_case;
use nom::character::complete::one_of;
use nom::combinator::{all_consuming, opt, recognize};
use nom::number::complete::recognize_float;
use nom::{IResult, Parser};

/// One floating-point number as LIGGGHTS prints it (`%g`, `%.15g`, `%.20g`):
/// optional sign, then decimal/exponent form, or `nan`, `inf`, `infinity`
/// (any case; glibc prints `-nan` for a NaN with the sign bit set).
pub fn number(input: &str) -> IResult<&str, f64> {
    let (rest, sign) = opt(one_of("+-")).parse(input)?;
    let negative = sign == Some('-');
    if rest.starts_with(['+', '-']) {
        // `recognize_float` takes its own sign; one sign only.
        return Err(nom::Err::Error(nom::error::Error::new(
            input,
            nom::error::ErrorKind::Float,
        )));
    }
    let (rest, body) = alt((
        tag_no_case("nan"),
        tag_no_case("infinity"),
        tag_no_case("inf"),
        recognize(recognize_float),
    ))
    .parse(rest)?;
    let value = if body.eq_ignore_ascii_case("nan") {
        f64::NAN
    } else if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        f64::INFINITY
    } else {
        match body.parse::<f64>() {
            Ok(v) => v,
            Err(_) => {
                return Err(nom::Err::Error(nom::error::Error::new(
                    input,
                    nom::error::ErrorKind::Float,
                )));
            }
        }
    };
    Ok((rest, if negative { -value } else { value }))
}

/// A whole field that must be exactly one number.
pub fn parse_field(field: &str) -> Option<f64> {
    all_consuming(number).parse(field).ok().map(|(_, v)| v)
}

/// A whole field that must be a non-negative integer (`u64`).
pub fn parse_unsigned(field: &str) -> Option<u64> {
    all_consuming(nom::character::complete::u64::<&str, nom::error::Error<&str>>)
        .parse(field)
        .ok()
        .map(|(_, v)| v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_liggghts_number_forms() {
        for (s, v) in [
            ("0", 0.0),
            ("-1e+20", -1e20),
            ("6.3537501e-08", 6.3537501e-08),
            ("0.0010000000000000000208", 0.001),
            ("+2.5", 2.5),
            ("3.", 3.0),
            ("inf", f64::INFINITY),
            ("-inf", f64::NEG_INFINITY),
        ] {
            assert_eq!(parse_field(s), Some(v), "{s}");
        }
        assert!(parse_field("nan").unwrap().is_nan());
        assert!(parse_field("-nan").unwrap().is_nan());
        assert!(parse_field("NaN").unwrap().is_nan());
    }

    #[test]
    fn rejects_words_and_trailing_garbage() {
        for s in ["Step", "1.0x", "", "-", "e5", "1,5", "nanx", "--1"] {
            assert_eq!(parse_field(s).map(|_| ()), None, "{s}");
        }
    }
}
