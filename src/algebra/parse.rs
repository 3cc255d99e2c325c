//! A nom parser that reads polynomials back from the Unicode and ASCII notations.
//!
//! Both notations are accepted in one grammar, mixed freely:
//! `-Θ̇₁ s₂ c₃ + Θ̇₂ s₃`, `-dtheta1*sin(theta2)*cos(theta3)`, `2 Θ̇₁ sα₂ c₂²`,
//! `1/2*dtheta1^2*sin(foo)`, `−Θ̇₁ sβ`.

use std::fmt;

use nom::branch::alt;
use nom::bytes::complete::{tag, take_while1};
use nom::character::complete::{char, digit1, multispace0, satisfy};
use nom::combinator::{map, opt, recognize};
use nom::multi::many0;
use nom::sequence::{pair, preceded};
use nom::{IResult, Parser};

use super::atom::{Angle, Atom, Trig};
use super::display::{GREEK, greek_name};
use super::poly::Poly;
use super::rational::Rational;
use super::{AlgebraError, Symbols};

/// Why a polynomial could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ParseError {
    /// The text is not a polynomial in dhomega's notation; `offset` is the byte where reading stopped.
    Syntax { offset: usize },
    /// A number or power does not fit.
    Algebra(AlgebraError),
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParseError::Syntax { offset } => write!(
                f,
                "expected a polynomial such as `-Θ̇₁ s₂ c₃ + Θ̇₂ s₃` (byte {offset})"
            ),
            ParseError::Algebra(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ParseError {}

type Res<'a, T> = IResult<&'a str, T>;

fn subscript_digits(i: &str) -> Res<'_, u32> {
    let (rest, s) = take_while1(|c: char| ('₀'..='₉').contains(&c)).parse(i)?;
    let mut n: u32 = 0;
    for c in s.chars() {
        let d = c as u32 - '₀' as u32;
        n = n
            .checked_mul(10)
            .and_then(|n| n.checked_add(d))
            .ok_or_else(|| {
                nom::Err::Error(nom::error::Error::new(i, nom::error::ErrorKind::TooLarge))
            })?;
    }
    Ok((rest, n))
}

fn superscript_digits(i: &str) -> Res<'_, u32> {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let (rest, s) = take_while1(|c: char| SUP.contains(&c)).parse(i)?;
    let mut n: u32 = 0;
    for c in s.chars() {
        let d = SUP.iter().position(|&x| x == c).unwrap_or(0) as u32;
        n = n.saturating_mul(10).saturating_add(d);
    }
    Ok((rest, n))
}

fn ascii_u32(i: &str) -> Res<'_, u32> {
    let (rest, s) = digit1(i)?;
    let n = s
        .parse::<u32>()
        .map_err(|_| nom::Err::Error(nom::error::Error::new(i, nom::error::ErrorKind::TooLarge)))?;
    Ok((rest, n))
}

fn index(i: &str) -> Res<'_, u32> {
    alt((subscript_digits, ascii_u32)).parse(i)
}

fn trig_letter(i: &str) -> Res<'_, Trig> {
    alt((
        map(alt((char('s'), char('S'))), |_| Trig::Sin),
        map(alt((char('c'), char('C'))), |_| Trig::Cos),
    ))
    .parse(i)
}

fn identifier(i: &str) -> Res<'_, &str> {
    recognize(pair(
        satisfy(|c| c.is_ascii_alphabetic() || c == '_'),
        many0(satisfy(|c| c.is_ascii_alphanumeric() || c == '_')),
    ))
    .parse(i)
}

struct Grammar<'s> {
    symbols: &'s Symbols,
}

impl<'s> Grammar<'s> {
    fn atom<'a>(&self, i: &'a str) -> Res<'a, Atom> {
        if let Ok((rest, j)) =
            preceded(alt((tag("Θ̈"), tag("θ̈"), tag("q̈"), tag("ddtheta"))), index).parse(i)
        {
            return Ok((rest, Atom::Accel(j)));
        }
        if let Ok((rest, j)) =
            preceded(alt((tag("Θ̇"), tag("θ̇"), tag("q̇"), tag("dtheta"))), index).parse(i)
        {
            return Ok((rest, Atom::Rate(j)));
        }
        // sgn(Θ̇₁), sign(dtheta1), sgn(ḋ₂), sign(dd2).
        if let Ok((rest, (_, inner, _))) = (
            alt((tag("sgn("), tag("sign("))),
            |s| self.atom(s),
            char(')'),
        )
            .parse(i)
            && let Atom::Rate(j) = inner
        {
            return Ok((rest, Atom::Sign(j)));
        }
        if let Ok((rest, (t, _, name, _))) = (
            alt((
                map(tag("sin"), |_| Trig::Sin),
                map(tag("cos"), |_| Trig::Cos),
            )),
            char('('),
            identifier,
            char(')'),
        )
            .parse(i)
        {
            // `sin(theta2)`, `cos(alpha3)`: the ASCII spelling of the joint and twist atoms
            // (names the loader reserves for them).
            for (prefix, angle) in [
                ("theta", Angle::Theta as fn(u32) -> Angle),
                ("alpha", Angle::Alpha as fn(u32) -> Angle),
            ] {
                if let Some(digits) = name.strip_prefix(prefix)
                    && !digits.is_empty()
                    && digits.bytes().all(|b| b.is_ascii_digit())
                    && (digits == "0" || !digits.starts_with('0'))
                    && let Ok(j) = digits.parse::<u32>()
                {
                    return Ok((rest, Atom::Trig(t, angle(j))));
                }
            }
            if let Some(k) = super::atom::PLACEMENT_ANGLES
                .iter()
                .position(|p| *p == name)
            {
                return Ok((rest, Atom::Trig(t, Angle::Placement(k as u32))));
            }
            return match self.symbols.index(name) {
                Some(k) => Ok((rest, Atom::Trig(t, Angle::Symbol(k)))),
                None => Err(nom::Err::Error(nom::error::Error::new(
                    i,
                    nom::error::ErrorKind::Verify,
                ))),
            };
        }
        if let Ok((rest, (t, j))) =
            (trig_letter, preceded(alt((tag("α"), tag("alpha"))), index)).parse(i)
        {
            return Ok((rest, Atom::Trig(t, Angle::Alpha(j))));
        }
        if let Ok((rest, (t, j))) = (trig_letter, index).parse(i) {
            return Ok((rest, Atom::Trig(t, Angle::Theta(j))));
        }
        // `sβ`, `cφ₁`: a user symbol printed as a Greek letter.
        let (after_letter, t) = trig_letter(i)?;
        let (rest, greek) = recognize(pair(
            satisfy(|c| GREEK.iter().any(|(_, g)| *g == c)),
            opt(subscript_digits),
        ))
        .parse(after_letter)?;
        let found = (0..self.symbols.len() as u32).find(|&k| {
            self.symbols
                .name(k)
                .and_then(greek_name)
                .is_some_and(|g| g == greek)
        });
        match found {
            Some(k) => Ok((rest, Atom::Trig(t, Angle::Symbol(k)))),
            None => Err(nom::Err::Error(nom::error::Error::new(
                i,
                nom::error::ErrorKind::Verify,
            ))),
        }
    }

    fn factor<'a>(&self, i: &'a str) -> Res<'a, (Atom, u32)> {
        let (i, atom) = self.atom(i)?;
        let (i, pow) = opt(alt((preceded(char('^'), ascii_u32), superscript_digits))).parse(i)?;
        Ok((i, (atom, pow.unwrap_or(1))))
    }

    fn separator(i: &str) -> Res<'_, ()> {
        let (i, _) = multispace0(i)?;
        let (i, _) = opt(alt((char('*'), char('·')))).parse(i)?;
        let (i, _) = multispace0(i)?;
        Ok((i, ()))
    }

    /// Factors after the first, each behind an optional separator.
    fn more_factors<'a>(&self, mut i: &'a str, out: &mut Vec<(Atom, u32)>) -> &'a str {
        loop {
            let Ok((after_sep, ())) = Self::separator(i) else {
                return i;
            };
            match self.factor(after_sep) {
                Ok((rest, f)) => {
                    out.push(f);
                    i = rest;
                }
                Err(_) => return i,
            }
        }
    }
}

fn coefficient(i: &str) -> Res<'_, (&str, Option<&str>)> {
    alt((
        // A decimal, `0.0203`: written `num/den` as the second part, with the point.
        map(
            pair(digit1, preceded(char('.'), digit1)),
            |(whole, fraction): (&str, &str)| (whole, Some(fraction)),
        ),
        pair(digit1, opt(preceded(char('/'), digit1))),
    ))
    .parse(i)
}

fn sign(i: &str) -> Res<'_, bool> {
    alt((
        map(char('+'), |_| false),
        map(char('-'), |_| true),
        map(char('−'), |_| true),
    ))
    .parse(i)
}

/// Reads a polynomial; user symbols are resolved against `symbols`.
pub fn parse_poly(text: &str, symbols: &Symbols) -> Result<Poly, ParseError> {
    let g = Grammar { symbols };
    let syntax = |rest: &str| ParseError::Syntax {
        offset: text.len() - rest.len(),
    };
    let mut terms: Vec<(Rational, Vec<(Atom, u32)>)> = Vec::new();
    let (mut i, _) =
        multispace0::<&str, nom::error::Error<&str>>(text).map_err(|_| syntax(text))?;
    let mut first = true;
    loop {
        let (after_sign, negative) = match sign(i) {
            Ok((rest, neg)) => {
                let (rest, _) =
                    multispace0::<&str, nom::error::Error<&str>>(rest).map_err(|_| syntax(rest))?;
                (rest, neg)
            }
            Err(_) if first => (i, false),
            Err(_) => return Err(syntax(i)),
        };
        first = false;
        let mut factors = Vec::new();
        let (rest, coef) = match coefficient(after_sign) {
            Ok((rest, (whole, Some(fraction)))) if after_sign[whole.len()..].starts_with('.') => {
                let digits: num_bigint::BigInt = format!("{whole}{fraction}")
                    .parse()
                    .map_err(|_| syntax(after_sign))?;
                let den = num_bigint::BigInt::from(10).pow(fraction.len() as u32);
                let c = Rational::from_bigint(digits, den)
                    .map_err(|e| ParseError::Algebra(e.into()))?;
                (g.more_factors(rest, &mut factors), c)
            }
            Ok((rest, (num, den))) => {
                let num: num_bigint::BigInt = num.parse().map_err(|_| syntax(after_sign))?;
                let den: num_bigint::BigInt = match den {
                    Some(d) => d.parse().map_err(|_| syntax(after_sign))?,
                    None => 1.into(),
                };
                if den == 0.into() {
                    return Err(syntax(after_sign));
                }
                let c =
                    Rational::from_bigint(num, den).map_err(|e| ParseError::Algebra(e.into()))?;
                (g.more_factors(rest, &mut factors), c)
            }
            Err(_) => {
                let (rest, f) = g.factor(after_sign).map_err(|_| syntax(after_sign))?;
                factors.push(f);
                (g.more_factors(rest, &mut factors), Rational::ONE)
            }
        };
        let coef = if negative {
            coef.checked_neg()
                .map_err(|e| ParseError::Algebra(e.into()))?
        } else {
            coef
        };
        terms.push((coef, factors));
        let (rest, _) =
            multispace0::<&str, nom::error::Error<&str>>(rest).map_err(|_| syntax(rest))?;
        if rest.is_empty() {
            break;
        }
        i = rest;
    }
    Poly::from_terms(terms.iter().map(|(c, f)| (c.clone(), f.as_slice())))
        .map_err(ParseError::Algebra)
}

impl std::str::FromStr for Poly {
    type Err = ParseError;

    /// Parses a polynomial without user symbols (see [`parse_poly`] for those).
    fn from_str(s: &str) -> Result<Poly, ParseError> {
        parse_poly(s, &Symbols::default())
    }
}
