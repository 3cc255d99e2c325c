//! Angles as written in mechanism files: TOML numbers and nom-parsed strings (`"pi/2"`, `"-90 deg"`, `"beta"`).

use std::f64::consts::FRAC_PI_2;
use std::fmt;

use nom::branch::alt;
use nom::bytes::complete::tag;
use nom::character::complete::{char, digit1, multispace0, one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::multi::many0;
use nom::sequence::{pair, preceded};
use nom::{IResult, Parser};

/// A radian value this close to a multiple of π/2 is that multiple exactly.
pub const SPECIAL_TOLERANCE: f64 = 1e-9;
/// Angles larger than this (in radians) are refused as absurd.
pub const MAX_ANGLE_RADIANS: f64 = 1e6;

/// The unit of bare numbers in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AngleUnit {
    Degree,
    Radian,
}

/// A constant angle of a DH table, classified once at load time.
#[derive(Clone, Debug, PartialEq)]
pub enum AngleValue {
    /// `k` quarter turns (k·90°): sine and cosine are exactly 0 or ±1.
    QuarterTurns(i64),
    /// Any other number, kept as an atom whose value is reported, never inlined.
    Numeric(f64),
    /// A user's symbol.
    Symbol(String),
}

impl AngleValue {
    /// The value in radians, for numeric angles.
    pub fn radians(&self) -> Option<f64> {
        match self {
            AngleValue::QuarterTurns(k) => Some(*k as f64 * FRAC_PI_2),
            AngleValue::Numeric(r) => Some(*r),
            AngleValue::Symbol(_) => None,
        }
    }

    pub fn is_zero(&self) -> bool {
        matches!(self, AngleValue::QuarterTurns(0))
    }
}

/// Why an angle string could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AngleError {
    /// Byte offset inside the string where reading stopped.
    pub offset: usize,
    pub kind: AngleErrorKind,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AngleErrorKind {
    /// Nothing readable as an angle at `offset`.
    Expected,
    /// A complete angle followed by something else.
    Trailing,
    /// `x/0` or a number too large to be an angle.
    OutOfRange,
    /// `pi`, `deg` and `rad` cannot name a symbol.
    ReservedWord(String),
    /// A symbol name longer than `MAX_SYMBOL_LEN` (64) characters.
    NameTooLong(usize),
    /// A symbol named like a number that is none (`nan`, `inf`) or like a multiple of π
    /// (`pi2`): almost surely a mistake, so refused with what was probably meant.
    NumberLike(String),
    /// `º` (the ordinal indicator) or `˚` (ring above) where the degree sign `°` belongs.
    WrongDegreeSign(char),
}

/// Why a symbol name reads like a number, if it does: `nan`, `inf` and `infinity` in any
/// case (the number parser would take them), and `pi` followed by digits (`pi2`, `pi_4`).
pub fn number_like(name: &str) -> Option<String> {
    let lower = name.to_ascii_lowercase();
    if matches!(lower.as_str(), "nan" | "inf" | "infinity") {
        return Some(format!(
            "`{name}` reads as a number that is none; a symbol cannot be named so"
        ));
    }
    let digits = lower.strip_prefix("pi")?;
    let digits = digits.strip_prefix('_').unwrap_or(digits);
    (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())).then(|| {
        format!("`{name}` reads like π but is a symbol name; did you mean \"pi/{digits}\"?")
    })
}

/// The longest symbol name accepted.
pub const MAX_SYMBOL_LEN: usize = 64;

impl fmt::Display for AngleErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AngleErrorKind::Expected => f.write_str("malformed angle"),
            AngleErrorKind::Trailing => f.write_str("unexpected text after the angle"),
            AngleErrorKind::OutOfRange => write!(
                f,
                "angle out of range, expected a finite magnitude of at most {MAX_ANGLE_RADIANS:e} rad"
            ),
            AngleErrorKind::ReservedWord(w) => {
                write!(f, "`{w}` is a reserved word and cannot name a symbol")
            }
            AngleErrorKind::NameTooLong(n) => write!(
                f,
                "a symbol name of {n} characters is too long, expected at most {MAX_SYMBOL_LEN}"
            ),
            AngleErrorKind::NumberLike(name) => {
                f.write_str(&number_like(name).unwrap_or_else(|| format!("`{name}`")))
            }
            AngleErrorKind::WrongDegreeSign(c) => write!(
                f,
                "`{c}` (U+{:04X}) is not the degree sign; write ° (U+00B0) or deg, as in \"90deg\"",
                u32::from(*c)
            ),
        }
    }
}

/// The help line that says what an angle may look like.
pub const ANGLE_FORMS: &str = "an angle is a number in the file's `angle_unit`, or a string such as \"90deg\", \"-90 deg\", \"pi/2\", \"3*pi/4\", \"π/2\", \"0.5rad\", or a symbol name such as \"beta\"";

/// Classifies a value in radians: multiples of π/2 within [`SPECIAL_TOLERANCE`] are exact.
pub fn classify_radians(r: f64) -> Result<AngleValue, AngleErrorKind> {
    if !r.is_finite() || r.abs() > MAX_ANGLE_RADIANS {
        return Err(AngleErrorKind::OutOfRange);
    }
    let k = (r / FRAC_PI_2).round();
    if (r - k * FRAC_PI_2).abs() <= SPECIAL_TOLERANCE {
        Ok(AngleValue::QuarterTurns(k as i64))
    } else {
        Ok(AngleValue::Numeric(r))
    }
}

/// Classifies a value in degrees; integers are checked exactly.
pub fn classify_degrees(d: f64, exact_integer: Option<i64>) -> Result<AngleValue, AngleErrorKind> {
    if let Some(n) = exact_integer
        && n % 90 == 0
        && (n as f64).to_radians().abs() <= MAX_ANGLE_RADIANS
    {
        return Ok(AngleValue::QuarterTurns(n / 90));
    }
    classify_radians(d.to_radians())
}

/// A number as written: its value and, if it was written as an integer, the integer.
#[derive(Clone, Copy, Debug)]
struct Number {
    value: f64,
    integer: Option<i64>,
}

type Res<'a, T> = IResult<&'a str, T>;

fn number(i: &str) -> Res<'_, Number> {
    let (rest, text) = recognize((
        alt((
            recognize(pair(digit1, opt(pair(char('.'), opt(digit1))))),
            recognize(pair(char('.'), digit1)),
        )),
        opt((one_of("eE"), opt(one_of("+-")), digit1)),
    ))
    .parse(i)?;
    let value: f64 = text
        .parse()
        .map_err(|_| nom::Err::Error(nom::error::Error::new(i, nom::error::ErrorKind::Float)))?;
    Ok((
        rest,
        Number {
            value,
            integer: text.parse::<i64>().ok(),
        },
    ))
}

fn identifier(i: &str) -> Res<'_, &str> {
    recognize(pair(
        satisfy(|c| c.is_ascii_alphabetic() || c == '_'),
        many0(satisfy(|c| c.is_ascii_alphanumeric() || c == '_')),
    ))
    .parse(i)
}

fn pi(i: &str) -> Res<'_, &str> {
    alt((tag("pi"), tag("π"), tag("PI"))).parse(i)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Unit {
    Degree,
    Radian,
}

fn unit(i: &str) -> Res<'_, Unit> {
    let (rest, word) = alt((
        tag("degrees"),
        tag("degree"),
        tag("deg"),
        tag("°"),
        tag("radians"),
        tag("radian"),
        tag("rad"),
    ))
    .parse(i)?;
    Ok((
        rest,
        if word.starts_with('r') {
            Unit::Radian
        } else {
            Unit::Degree
        },
    ))
}

fn ws(i: &str) -> &str {
    multispace0::<&str, nom::error::Error<&str>>(i)
        .map(|(rest, _)| rest)
        .unwrap_or(i)
}

/// Reads an angle string; bare numbers are in `default_unit`.
pub fn parse_angle(text: &str, default_unit: AngleUnit) -> Result<AngleValue, AngleError> {
    let at = |rest: &str, kind| AngleError {
        offset: text.len() - rest.len(),
        kind,
    };
    if let Some(at_sign) = text.find(['º', '˚']) {
        let c = text[at_sign..].chars().next().unwrap_or('º');
        return Err(AngleError {
            offset: at_sign,
            kind: AngleErrorKind::WrongDegreeSign(c),
        });
    }
    let i = ws(text);
    let (i, negative) = match one_of::<&str, &str, nom::error::Error<&str>>("+-−").parse(i) {
        Ok((rest, c)) => (ws(rest), c != '+'),
        Err(_) => (i, false),
    };
    let sign = if negative { -1.0 } else { 1.0 };
    let body_start = i;

    // A symbol: an identifier that is not the word `pi`.
    if let Ok((rest, name)) = identifier(i)
        && pi(i).map(|(r, _)| r.len() != rest.len()).unwrap_or(true)
    {
        if matches!(
            name,
            "deg" | "degree" | "degrees" | "rad" | "radian" | "radians" | "PI"
        ) {
            return Err(at(i, AngleErrorKind::ReservedWord(name.to_owned())));
        }
        if negative {
            return Err(at(body_start, AngleErrorKind::Expected));
        }
        if name.len() > MAX_SYMBOL_LEN {
            return Err(at(i, AngleErrorKind::NameTooLong(name.len())));
        }
        if number_like(name).is_some() {
            return Err(at(i, AngleErrorKind::NumberLike(name.to_owned())));
        }
        let rest = ws(rest);
        if !rest.is_empty() {
            return Err(at(rest, AngleErrorKind::Trailing));
        }
        return Ok(AngleValue::Symbol(name.to_owned()));
    }

    // A multiple of π: `[k[*]]pi[/m]`.
    let (after_coef, coef) = match number(i) {
        Ok((rest, n)) => (rest, Some(n)),
        Err(_) => (i, None),
    };
    let after_star = {
        let r = ws(after_coef);
        match char::<&str, nom::error::Error<&str>>('*').parse(r) {
            Ok((r, _)) => ws(r),
            Err(_) if coef.is_some() => r,
            Err(_) => after_coef,
        }
    };
    if let Ok((rest, _)) = pi(after_star) {
        let (rest, den) = match preceded(
            |r| Ok((ws(r), ())),
            preceded(char::<&str, nom::error::Error<&str>>('/'), |r| {
                number(ws(r))
            }),
        )
        .parse(rest)
        {
            Ok((r, n)) => (r, Some(n)),
            Err(_) => (rest, None),
        };
        let rest = ws(rest);
        // An explicit `rad` after a multiple of π is harmless.
        let rest = match unit(rest) {
            Ok((r, Unit::Radian)) => ws(r),
            _ => rest,
        };
        if !rest.is_empty() {
            return Err(at(rest, AngleErrorKind::Trailing));
        }
        let num = coef.map_or(1.0, |n| n.value) * sign;
        let den_value = den.map_or(1.0, |n| n.value);
        if den_value == 0.0 {
            return Err(at(body_start, AngleErrorKind::OutOfRange));
        }
        // Exact when both parts are integers: k·π/m is special iff m divides 2k.
        let num_int = coef
            .map_or(Some(1), |n| n.integer)
            .map(|k| if negative { -k } else { k });
        let den_int = den.map_or(Some(1), |n| n.integer);
        if let (Some(k), Some(m)) = (num_int, den_int)
            && let Some(two_k) = k.checked_mul(2)
            && m != 0
            && two_k % m == 0
        {
            let turns = two_k / m;
            if (turns as f64 * FRAC_PI_2).abs() <= MAX_ANGLE_RADIANS {
                return Ok(AngleValue::QuarterTurns(turns));
            }
        }
        return classify_radians(num / den_value * std::f64::consts::PI)
            .map_err(|k| at(body_start, k));
    }

    // A plain number with an optional unit.
    let Some(n) = coef else {
        return Err(at(body_start, AngleErrorKind::Expected));
    };
    let rest = ws(after_coef);
    let (rest, unit) = match unit(rest) {
        Ok((r, u)) => (ws(r), Some(u)),
        Err(_) => (rest, None),
    };
    if !rest.is_empty() {
        return Err(at(rest, AngleErrorKind::Trailing));
    }
    let unit = unit.unwrap_or(match default_unit {
        AngleUnit::Degree => Unit::Degree,
        AngleUnit::Radian => Unit::Radian,
    });
    let value = sign * n.value;
    let integer = n.integer.map(|k| if negative { -k } else { k });
    match unit {
        Unit::Degree => classify_degrees(value, integer),
        Unit::Radian => classify_radians(value),
    }
    .map_err(|k| at(body_start, k))
}

/// How an angle string is spelled, so that a printer can show it as the file wrote it in any
/// notation (`-pi/2` as `−π/2`, `-\pi /2` or `-pi/2`) without patching the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Spelling {
    /// A number as written, and the unit the string names, if it names one.
    Number {
        negative: bool,
        digits: String,
        unit: Option<AngleUnit>,
    },
    /// `[k[*]]pi[/m]`, with k and m as written.
    Pi {
        negative: bool,
        coef: Option<String>,
        den: Option<String>,
    },
    /// A symbol's name.
    Symbol(String),
}

/// The spelling of an angle string, read by the same grammar as [`parse_angle`]: `None` for
/// a string that is not an angle (the loader refuses those).
pub fn spell_angle(text: &str) -> Option<Spelling> {
    let digits_of = |i: &str| -> Option<(String, usize)> {
        let (rest, _) = number(i).ok()?;
        Some((i[..i.len() - rest.len()].to_owned(), i.len() - rest.len()))
    };
    let i = ws(text);
    let (i, negative) = match one_of::<&str, &str, nom::error::Error<&str>>("+-−").parse(i) {
        Ok((rest, c)) => (ws(rest), c != '+'),
        Err(_) => (i, false),
    };
    if let Ok((rest, name)) = identifier(i)
        && pi(i).map(|(r, _)| r.len() != rest.len()).unwrap_or(true)
    {
        return Some(Spelling::Symbol(name.to_owned()));
    }
    let (coef, after_coef) = match digits_of(i) {
        Some((digits, used)) => (Some(digits), &i[used..]),
        None => (None, i),
    };
    let after_star = {
        let r = ws(after_coef);
        r.strip_prefix('*').map(ws).unwrap_or(r)
    };
    if let Ok((rest, _)) = pi(after_star) {
        let rest = ws(rest);
        let den = rest
            .strip_prefix('/')
            .and_then(|r| digits_of(ws(r)))
            .map(|(d, _)| d);
        return Some(Spelling::Pi {
            negative,
            coef,
            den,
        });
    }
    let unit = match unit(ws(after_coef)) {
        Ok((_, Unit::Degree)) => Some(AngleUnit::Degree),
        Ok((_, Unit::Radian)) => Some(AngleUnit::Radian),
        Err(_) => None,
    };
    Some(Spelling::Number {
        negative,
        digits: coef?,
        unit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use AngleValue::*;

    #[test]
    fn every_angle_form_has_a_spelling() {
        let number = |negative, digits: &str, unit| Spelling::Number {
            negative,
            digits: digits.to_owned(),
            unit,
        };
        assert_eq!(
            spell_angle("90deg"),
            Some(number(false, "90", Some(AngleUnit::Degree)))
        );
        assert_eq!(
            spell_angle(" -90 deg"),
            Some(number(true, "90", Some(AngleUnit::Degree)))
        );
        assert_eq!(
            spell_angle("0.5rad"),
            Some(number(false, "0.5", Some(AngleUnit::Radian)))
        );
        assert_eq!(spell_angle("1.5"), Some(number(false, "1.5", None)));
        let pi = |negative, coef: Option<&str>, den: Option<&str>| Spelling::Pi {
            negative,
            coef: coef.map(str::to_owned),
            den: den.map(str::to_owned),
        };
        assert_eq!(spell_angle("-pi/2"), Some(pi(true, None, Some("2"))));
        assert_eq!(spell_angle("3*pi/4"), Some(pi(false, Some("3"), Some("4"))));
        assert_eq!(spell_angle("2 π"), Some(pi(false, Some("2"), None)));
        assert_eq!(spell_angle("beta"), Some(Spelling::Symbol("beta".into())));
    }

    fn deg(s: &str) -> Result<AngleValue, AngleError> {
        parse_angle(s, AngleUnit::Degree)
    }

    #[test]
    fn multiples_of_ninety_degrees_are_exact_in_every_spelling() {
        for (text, k) in [
            ("90deg", 1),
            ("-90 deg", -1),
            ("90°", 1),
            ("pi/2", 1),
            ("-pi/2", -1),
            ("π/2", 1),
            ("pi", 2),
            ("2*pi", 4),
            ("3 pi / 2", 3),
            ("-3*pi/2 rad", -3),
            ("0", 0),
            ("180", 2),
            ("1.5707963267948966rad", 1),
            ("-1.5707963267948966 rad", -1),
            ("90.0 degrees", 1),
            ("  270  ", 3),
        ] {
            assert_eq!(deg(text), Ok(QuarterTurns(k)), "{text}");
        }
        assert_eq!(
            parse_angle("3.141592653589793", AngleUnit::Radian),
            Ok(QuarterTurns(2))
        );
    }

    #[test]
    fn other_numbers_stay_numeric_constants() {
        assert_eq!(deg("30"), Ok(Numeric(30f64.to_radians())));
        assert_eq!(deg("0.5rad"), Ok(Numeric(0.5)));
        assert_eq!(deg("3*pi/4"), Ok(Numeric(0.75 * std::f64::consts::PI)));
        assert_eq!(deg("pi/3"), Ok(Numeric(std::f64::consts::PI / 3.0)));
        assert_eq!(parse_angle("1.25", AngleUnit::Radian), Ok(Numeric(1.25)));
    }

    #[test]
    fn identifiers_are_symbols() {
        assert_eq!(deg("beta"), Ok(Symbol("beta".into())));
        assert_eq!(deg("alpha2"), Ok(Symbol("alpha2".into())));
        assert_eq!(deg("pivot"), Ok(Symbol("pivot".into())));
        assert_eq!(deg(" phi_1 "), Ok(Symbol("phi_1".into())));
    }

    #[test]
    fn errors_point_inside_the_string() {
        let e = deg("90 dge").unwrap_err();
        assert_eq!((e.offset, e.kind), (3, AngleErrorKind::Trailing));
        let e = deg("pi/").unwrap_err();
        assert_eq!((e.offset, e.kind), (2, AngleErrorKind::Trailing));
        let e = deg("").unwrap_err();
        assert_eq!((e.offset, e.kind), (0, AngleErrorKind::Expected));
        let e = deg("-beta").unwrap_err();
        assert_eq!((e.offset, e.kind), (1, AngleErrorKind::Expected));
        let e = deg("pi/0").unwrap_err();
        assert_eq!(e.kind, AngleErrorKind::OutOfRange);
        let e = deg("1e308").unwrap_err();
        assert_eq!(e.kind, AngleErrorKind::OutOfRange);
        let e = deg("rad").unwrap_err();
        assert_eq!(e.kind, AngleErrorKind::ReservedWord("rad".into()));
        let e = deg("beta gamma").unwrap_err();
        assert_eq!((e.offset, e.kind), (5, AngleErrorKind::Trailing));
    }
}
