//! TOML text to a validated [`Mechanism`], with a precise span for every error.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use std::collections::BTreeMap;

use crate::algebra::{Rational, greek_name};

use super::angle::{AngleErrorKind, classify_degrees, classify_radians, parse_angle};
use super::error::{LoadError, LoadErrorKind, Place, suggest};
use super::model::{
    About, AngleUnit, AngleValue, Convention, Coulomb, DriveTrain, Fixed, Inertia, InertiaValue,
    JointKind, Length, Limits, Link, MAX_LINKS, Mechanism, Motor, NameError, Slot, Transform,
    Written,
};

const TOP_KEYS: &[&str] = &[
    "name",
    "convention",
    "angle_unit",
    "length_unit",
    "link",
    "joint",
    "alpha",
    "a",
    "l",
    "d",
    "lambda",
    "theta",
    "inertia",
    "mass",
    "com",
    "gravity",
    "base",
    "tool",
];
const FIXED_KEYS: &[&str] = &["xyz", "rpy"];
const LINK_KEYS: &[&str] = &[
    "joint",
    "alpha",
    "a",
    "l",
    "d",
    "lambda",
    "theta",
    "inertia",
    "mass",
    "com",
    "limits",
    "rotor_inertia",
    "viscous",
    "coulomb",
    "motor",
];
const MOTOR_KEYS: &[&str] = &["inertia", "gear", "viscous", "coulomb"];
const INERTIA_KEYS: &[&str] = &["ixx", "iyy", "izz", "ixy", "ixz", "iyz", "about"];
const INERTIA_PATHS: [&str; 6] = [
    "inertia.ixx",
    "inertia.iyy",
    "inertia.izz",
    "inertia.ixy",
    "inertia.ixz",
    "inertia.iyz",
];
const COM_PATHS: [&str; 3] = ["com[x]", "com[y]", "com[z]"];
const GRAVITY_PATHS: [&str; 3] = ["gravity[x]", "gravity[y]", "gravity[z]"];
const ABOUT: &[&str] = &["com", "origin"];
const CONVENTIONS: &[&str] = &["standard", "modified"];
const UNITS: &[&str] = &["degree", "radian"];
/// The length units a table may name (`length_unit = "m"`), shown in its documents' headers.
pub const LENGTH_UNITS: &[&str] = &["m", "cm", "mm", "in", "ft"];
const JOINTS: &[&str] = &["revolute", "prismatic"];

type Value<'i> = Spanned<DeValue<'i>>;

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// The entries of a table in source order (the parser's map is sorted by key).
fn entries_of<'a, 'i>(
    table: &'a DeTable<'i>,
) -> Vec<(&'a Spanned<std::borrow::Cow<'i, str>>, &'a Value<'i>)> {
    let mut out: Vec<_> = table.iter().collect();
    out.sort_by_key(|(k, _)| k.span().start);
    out
}

struct Loader<'s> {
    source: &'s str,
    unit: AngleUnit,
    /// Every symbol that stands for a quantity, with its span, for the checks of the whole file.
    quantities: std::cell::RefCell<Vec<(String, Range<usize>)>>,
    /// Every `[link.inertia]`: where, the `about` it gave, and its span.
    abouts: std::cell::RefCell<Vec<InertiaPlace>>,
}

/// Where an inertia tensor stands, the `about` it gave, and its span.
type InertiaPlace = (Place, Option<About>, Range<usize>);

/// Whether a parameter may be negative.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Sign {
    Any,
    /// A mass: a number above zero, or a symbol.
    Positive,
}

/// The parameters of one row before conversion: which key spelled each, and its value.
#[derive(Default)]
struct RawRow<'a, 'i> {
    joint: Option<&'a Value<'i>>,
    alpha: Option<&'a Value<'i>>,
    a: Option<(&'static str, &'a Value<'i>)>,
    d: Option<(&'static str, &'a Value<'i>)>,
    theta: Option<&'a Value<'i>>,
    inertia: Option<&'a Value<'i>>,
    mass: Option<&'a Value<'i>>,
    com: Option<&'a Value<'i>>,
    limits: Option<&'a Value<'i>>,
    rotor_inertia: Option<&'a Value<'i>>,
    viscous: Option<&'a Value<'i>>,
    coulomb: Option<&'a Value<'i>>,
    /// `[link.motor]`, and the span of its key.
    motor: Option<(&'a Value<'i>, Range<usize>)>,
}

impl<'a, 'i> RawRow<'a, 'i> {
    /// Records `key = value`; `Err` names a parameter given under both of its names.
    fn set(
        &mut self,
        key: &'static str,
        value: &'a Value<'i>,
        place: Place,
        key_span: Range<usize>,
    ) -> Result<(), LoadError> {
        let twice = |first: &'static str| {
            LoadError::new(
                LoadErrorKind::SameParameterTwice {
                    key: first,
                    alias: key,
                    place,
                },
                key_span.clone(),
            )
        };
        match key {
            "joint" => self.joint = Some(value),
            "alpha" => self.alpha = Some(value),
            "theta" => self.theta = Some(value),
            "inertia" => self.inertia = Some(value),
            "mass" => self.mass = Some(value),
            "com" => self.com = Some(value),
            "limits" => self.limits = Some(value),
            "rotor_inertia" => self.rotor_inertia = Some(value),
            "viscous" => self.viscous = Some(value),
            "coulomb" => self.coulomb = Some(value),
            "motor" => self.motor = Some((value, key_span)),
            "a" | "l" => match self.a {
                Some((first, _)) => return Err(twice(first)),
                None => self.a = Some((key, value)),
            },
            "d" | "lambda" => match self.d {
                Some((first, _)) => return Err(twice(first)),
                None => self.d = Some((key, value)),
            },
            _ => unreachable!("keys are checked against LINK_KEYS first"),
        }
        Ok(())
    }
}

fn canonical_key(key: &str) -> Option<&'static str> {
    LINK_KEYS
        .iter()
        .chain(TOP_KEYS)
        .find(|k| **k == key)
        .copied()
}

impl<'s> Loader<'s> {
    fn new(source: &'s str, unit: AngleUnit) -> Loader<'s> {
        Loader {
            source,
            unit,
            quantities: Default::default(),
            abouts: Default::default(),
        }
    }

    /// The byte range of the `offset`-th byte of a string value's content, if it can be mapped.
    fn string_offset(&self, span: &Range<usize>, content: &str, offset: usize) -> Range<usize> {
        let raw = &self.source[span.clone()];
        for quote in ["\"", "'"] {
            if raw.len() >= 2
                && raw.starts_with(quote)
                && raw.ends_with(quote)
                && &raw[1..raw.len() - 1] == content
            {
                let start = span.start + 1 + offset;
                let end = (start + 1).min(span.end - 1).max(start);
                return start..end;
            }
        }
        span.clone()
    }

    fn word(
        &self,
        key: &'static str,
        place: Place,
        value: &Value<'_>,
        valid: &'static [&'static str],
    ) -> Result<usize, LoadError> {
        let DeValue::String(s) = value.get_ref() else {
            return Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: key.into(),
                    place,
                    expected: "a string",
                    found: type_name(value.get_ref()),
                },
                value.span(),
            ));
        };
        let lower = s.to_ascii_lowercase();
        let aliases: &[(&str, &str)] = &[
            ("degrees", "degree"),
            ("deg", "degree"),
            ("radians", "radian"),
            ("rad", "radian"),
            ("craig", "modified"),
            ("dh", "standard"),
            ("centre", "com"),
            ("center", "com"),
            ("centre of mass", "com"),
            ("center of mass", "com"),
            ("cm", "com"),
            ("cog", "com"),
            ("barycentre", "com"),
            ("barycenter", "com"),
            ("frame", "origin"),
        ];
        let word = aliases
            .iter()
            .find(|(a, _)| *a == lower)
            .map_or(lower.as_str(), |(_, w)| w);
        valid.iter().position(|v| *v == word).ok_or_else(|| {
            LoadError::new(
                LoadErrorKind::UnknownWord {
                    key: match key {
                        "angle_unit" => "angle unit",
                        "joint" => "joint type",
                        k => k,
                    },
                    word: s.to_string(),
                    valid,
                    suggestion: suggest(s, valid),
                },
                value.span(),
            )
        })
    }

    fn angle(
        &self,
        key: &'static str,
        place: Place,
        value: &Value<'_>,
    ) -> Result<Written<AngleValue>, LoadError> {
        let bad = |kind, span| LoadError::new(LoadErrorKind::BadAngle { key, place, kind }, span);
        match value.get_ref() {
            DeValue::Integer(n) => {
                let int = i64::from_str_radix(n.as_str(), n.radix())
                    .map_err(|_| bad(AngleErrorKind::OutOfRange, value.span()))?;
                let classified = match self.unit {
                    AngleUnit::Degree => classify_degrees(int as f64, Some(int)),
                    AngleUnit::Radian => classify_radians(int as f64),
                };
                Ok(Written {
                    value: classified.map_err(|k| bad(k, value.span()))?,
                    text: int.to_string(),
                })
            }
            DeValue::Float(x) => {
                let f: f64 = x.as_str().parse().unwrap_or(f64::NAN);
                if !f.is_finite() {
                    return Err(LoadError::new(
                        LoadErrorKind::NotFinite { key, place },
                        value.span(),
                    ));
                }
                let classified = match self.unit {
                    AngleUnit::Degree => classify_degrees(f, None),
                    AngleUnit::Radian => classify_radians(f),
                };
                Ok(Written {
                    value: classified.map_err(|k| bad(k, value.span()))?,
                    text: x.as_str().to_owned(),
                })
            }
            DeValue::String(s) => match parse_angle(s, self.unit) {
                Ok(v) => Ok(Written {
                    value: v,
                    text: s.trim().to_owned(),
                }),
                Err(e) => Err(bad(e.kind, self.string_offset(&value.span(), s, e.offset))),
            },
            other => Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: key.into(),
                    place,
                    expected: "an angle (a number or a string)",
                    found: type_name(other),
                },
                value.span(),
            )),
        }
    }

    fn length(
        &self,
        key: &'static str,
        place: Place,
        value: Option<&Value<'_>>,
    ) -> Result<Written<Length>, LoadError> {
        let Some(value) = value else {
            return Ok(Written {
                value: Length::Number(0.0),
                text: "0".into(),
            });
        };
        let number = |text: &str, f: f64| {
            if f.is_finite() {
                Ok(Written {
                    value: Length::Number(f),
                    text: text.to_owned(),
                })
            } else {
                Err(LoadError::new(
                    LoadErrorKind::NotFinite { key, place },
                    value.span(),
                ))
            }
        };
        // A length is kept as written and read exactly where a formula needs it: one that
        // cannot be read exactly is refused here, where the file says it.
        let too_precise = |text: &str| {
            LoadError::new(
                LoadErrorKind::TooPrecise {
                    key,
                    place,
                    text: text.to_owned(),
                },
                value.span(),
            )
        };
        match value.get_ref() {
            DeValue::Integer(n) => {
                let exact =
                    exact_integer(n.as_str(), n.radix()).ok_or_else(|| too_precise(n.as_str()))?;
                number(n.as_str(), exact.to_f64())
            }
            DeValue::Float(x) => {
                let f: f64 = x.as_str().replace('_', "").parse().unwrap_or(f64::NAN);
                if f.is_finite() && exact_decimal(x.as_str()).is_none() {
                    return Err(too_precise(x.as_str()));
                }
                number(x.as_str(), f)
            }
            DeValue::String(s) => {
                if super::angle::number_like(s).is_some() {
                    return Err(LoadError::new(
                        LoadErrorKind::NumberLikeSymbol {
                            key,
                            place,
                            name: s.to_string(),
                        },
                        value.span(),
                    ));
                }
                if is_identifier(s) {
                    self.quantities
                        .borrow_mut()
                        .push((s.to_string(), value.span()));
                    Ok(Written {
                        value: Length::Symbol(s.to_string()),
                        text: s.to_string(),
                    })
                } else {
                    Err(LoadError::new(
                        LoadErrorKind::BadLength {
                            key,
                            place,
                            text: s.to_string(),
                        },
                        value.span(),
                    ))
                }
            }
            other => Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: key.into(),
                    place,
                    expected: "a length (a number or a symbol name)",
                    found: type_name(other),
                },
                value.span(),
            )),
        }
    }

    /// `[link.inertia]`, or one entry of the array layout's `inertia`: ixx, iyy, izz
    /// required, products of inertia 0 by default.
    fn inertia(&self, place: Place, value: &Value<'_>) -> Result<Inertia, LoadError> {
        let DeValue::Table(table) = value.get_ref() else {
            return Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: "inertia".into(),
                    place,
                    expected: match place {
                        Place::Row(_) => {
                            "a table per link, such as { ixx = 1, iyy = 1, izz = 1 } (ixy, ixz, iyz are 0 unless given)"
                        }
                        _ => "a table ([link.inertia] with ixx, iyy, izz, ixy, ixz, iyz)",
                    },
                    found: type_name(value.get_ref()),
                },
                value.span(),
            ));
        };
        let mut entries: [Option<Written<InertiaValue>>; 6] = Default::default();
        let mut about = None;
        for (key, v) in entries_of(table) {
            let Some(slot) = INERTIA_KEYS
                .iter()
                .position(|k| *k == key.get_ref().as_ref())
            else {
                return Err(unknown_key(key, place, INERTIA_KEYS));
            };
            if slot == 6 {
                about = Some(match self.word("inertia.about", place, v, ABOUT)? {
                    0 => About::CentreOfMass,
                    _ => About::Origin,
                });
                continue;
            }
            entries[slot] = Some(self.quantity(INERTIA_PATHS[slot], place, v, Sign::Any)?);
        }
        for (slot, key) in INERTIA_KEYS.iter().enumerate().take(3) {
            if entries[slot].is_none() {
                return Err(LoadError::new(
                    LoadErrorKind::Missing { key, place },
                    value.span(),
                ));
            }
        }
        let inertia = Inertia {
            entries: entries.map(|e| {
                e.unwrap_or(Written {
                    value: InertiaValue::Exact(Rational::ZERO),
                    text: "0".into(),
                })
            }),
            about: about.unwrap_or(About::Origin),
        };
        self.abouts.borrow_mut().push((place, about, value.span()));
        if let Some(why) = impossible_inertia(&inertia) {
            return Err(LoadError::new(
                LoadErrorKind::ImpossibleInertia { place, why },
                value.span(),
            ));
        }
        Ok(inertia)
    }

    /// One inertial parameter: an integer or decimal (kept exact), a symbol name, or
    /// `"-name"`; `key` is its path in the file (`inertia.ixx`, `mass`, `com[x]`).
    fn quantity(
        &self,
        key: &'static str,
        place: Place,
        v: &Value<'_>,
        sign: Sign,
    ) -> Result<Written<InertiaValue>, LoadError> {
        let bad = || LoadError::new(LoadErrorKind::BadInertia { key, place }, v.span());
        let written = match v.get_ref() {
            DeValue::Integer(n) => {
                let value = exact_integer(n.as_str(), n.radix()).ok_or_else(|| {
                    LoadError::new(
                        LoadErrorKind::TooPrecise {
                            key,
                            place,
                            text: n.as_str().to_owned(),
                        },
                        v.span(),
                    )
                })?;
                Written {
                    value: InertiaValue::Exact(value),
                    text: n.as_str().to_owned(),
                }
            }
            DeValue::Float(x) => {
                let exact = exact_decimal(x.as_str()).ok_or_else(|| {
                    match x.as_str().replace('_', "").parse::<f64>() {
                        // A number, but not one 64-bit integers hold exactly.
                        Ok(f) if f.is_finite() => LoadError::new(
                            LoadErrorKind::TooPrecise {
                                key,
                                place,
                                text: x.as_str().to_owned(),
                            },
                            v.span(),
                        ),
                        _ => bad(),
                    }
                })?;
                Written {
                    value: InertiaValue::Exact(exact),
                    text: x.as_str().to_owned(),
                }
            }
            // An exact fraction of two decimals, "p/q": what a merged centre of mass Σ m c / Σ m
            // or its tensor can need (`import` writes them), and as exact as a decimal.
            DeValue::String(s) if s.contains('/') => {
                let (p, q) = s.split_once('/').unwrap_or((s, ""));
                let (p, q) = (exact_decimal(p.trim()), exact_decimal(q.trim()));
                let value = match (p, q) {
                    (Some(p), Some(q)) if !q.is_zero() => p.checked_div(&q).ok(),
                    _ => None,
                }
                .ok_or_else(|| {
                    LoadError::new(
                        LoadErrorKind::BadFraction {
                            key,
                            place,
                            text: s.to_string(),
                        },
                        v.span(),
                    )
                })?;
                Written {
                    value: InertiaValue::Exact(value),
                    text: s.to_string(),
                }
            }
            DeValue::String(s) => {
                let (negated, name) = match s.strip_prefix('-') {
                    Some(rest) if sign == Sign::Any => (true, rest.trim_start()),
                    _ => (false, s.as_ref()),
                };
                if super::angle::number_like(name).is_some() {
                    return Err(LoadError::new(
                        LoadErrorKind::NumberLikeSymbol {
                            key,
                            place,
                            name: name.to_string(),
                        },
                        v.span(),
                    ));
                }
                if !is_identifier(name) {
                    return Err(bad());
                }
                self.quantities
                    .borrow_mut()
                    .push((name.to_string(), v.span()));
                Written {
                    value: if negated {
                        InertiaValue::Negated(name.to_string())
                    } else {
                        InertiaValue::Symbol(name.to_string())
                    },
                    text: s.to_string(),
                }
            }
            _ => return Err(bad()),
        };
        if sign == Sign::Positive
            && let InertiaValue::Exact(r) = &written.value
            && r.is_negative()
        {
            return Err(LoadError::new(
                LoadErrorKind::NotPositive { key, place },
                v.span(),
            ));
        }
        Ok(written)
    }

    /// `[x, y, z]` of three parameters: a centre of mass or gravity.
    fn vector(
        &self,
        keys: [&'static str; 3],
        place: Place,
        value: &Value<'_>,
    ) -> Result<[Written<InertiaValue>; 3], LoadError> {
        let name = keys[0].split('[').next().unwrap_or(keys[0]);
        match value.get_ref() {
            DeValue::Array(items) if items.len() == 3 => {
                let [x, y, z] = [&items[0], &items[1], &items[2]];
                Ok([
                    self.quantity(keys[0], place, x, Sign::Any)?,
                    self.quantity(keys[1], place, y, Sign::Any)?,
                    self.quantity(keys[2], place, z, Sign::Any)?,
                ])
            }
            other => Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: name.into(),
                    place,
                    expected: "an array of three numbers or symbols, [x, y, z]",
                    found: match other {
                        DeValue::Array(items) if items.len() < 3 => "fewer than three entries",
                        DeValue::Array(_) => "more than three entries",
                        other => type_name(other),
                    },
                },
                value.span(),
            )),
        }
    }

    /// `[base]` or `[tool]`: `xyz` (three lengths, 0 by default) and `rpy` (three quarter
    /// turns, 0 by default).
    fn transform(&self, which: Fixed, value: &Value<'_>) -> Result<Transform, LoadError> {
        let place = Place::Fixed(which);
        let DeValue::Table(table) = value.get_ref() else {
            return Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: which.key().into(),
                    place: Place::Top,
                    expected: "a table with xyz = [x, y, z] and rpy = [roll, pitch, yaw]",
                    found: type_name(value.get_ref()),
                },
                value.span(),
            ));
        };
        let zero_length = || Written {
            value: Length::Number(0.0),
            text: "0".to_owned(),
        };
        let zero_angle = || Written {
            value: AngleValue::QuarterTurns(0),
            text: "0".to_owned(),
        };
        let mut xyz = [zero_length(), zero_length(), zero_length()];
        let mut rpy = [zero_angle(), zero_angle(), zero_angle()];
        for (key, item) in entries_of(table) {
            let Some(k) = FIXED_KEYS.iter().find(|k| **k == key.get_ref().as_ref()) else {
                return Err(unknown_key(key, place, FIXED_KEYS));
            };
            let expected = match *k {
                "xyz" => "an array of three lengths, [x, y, z]",
                _ => "an array of three angles, [roll, pitch, yaw]",
            };
            let items = match item.get_ref() {
                DeValue::Array(items) if items.len() == 3 => items,
                other => {
                    return Err(LoadError::new(
                        LoadErrorKind::WrongType {
                            key: (*k).into(),
                            place,
                            expected,
                            found: match other {
                                DeValue::Array(items) if items.len() < 3 => {
                                    "fewer than three entries"
                                }
                                DeValue::Array(_) => "more than three entries",
                                other => type_name(other),
                            },
                        },
                        item.span(),
                    ));
                }
            };
            for (n, entry) in items.iter().enumerate() {
                if *k == "xyz" {
                    xyz[n] = self.length("xyz", place, Some(entry))?;
                } else {
                    let angle = self.angle("rpy", place, entry)?;
                    if let AngleValue::Symbol(name) = &angle.value {
                        return Err(LoadError::new(
                            LoadErrorKind::PlacementSymbol {
                                place,
                                name: name.clone(),
                            },
                            entry.span(),
                        ));
                    }
                    rpy[n] = angle;
                }
            }
        }
        Ok(Transform::new(xyz, rpy).expect("no symbol stands in rpy"))
    }

    /// A joint's drive train: the joint side's `rotor_inertia`, `viscous` and `coulomb`, or
    /// `[link.motor]` converted exactly (Ia = G² Jm, Fv = G² B, Fs = |G| Tc); not both.
    fn drive(&self, row: &RawRow<'_, '_>, place: Place) -> Result<Option<DriveTrain>, LoadError> {
        let joint_side =
            row.rotor_inertia.is_some() || row.viscous.is_some() || row.coulomb.is_some();
        if let Some((motor, key_span)) = &row.motor {
            if joint_side {
                return Err(LoadError::new(
                    LoadErrorKind::DriveTwice { place },
                    key_span.clone(),
                ));
            }
            return self.motor(place, motor).map(Some);
        }
        if !joint_side {
            return Ok(None);
        }
        let one = |key, v: Option<&Value<'_>>| {
            v.map(|v| self.quantity(key, place, v, Sign::Positive))
                .transpose()
        };
        Ok(Some(DriveTrain {
            rotor_inertia: one("rotor_inertia", row.rotor_inertia)?,
            viscous: one("viscous", row.viscous)?,
            coulomb: row
                .coulomb
                .map(|v| self.coulomb("coulomb", place, v, false))
                .transpose()?,
            motor: None,
        }))
    }

    /// `coulomb`: Fs (0 or more), or `[positive, negative]`, the friction while the rate is
    /// above 0 (0 or more) and below 0 (0 or less); numbers only on the motor side.
    fn coulomb(
        &self,
        key: &'static str,
        place: Place,
        v: &Value<'_>,
        numbers: bool,
    ) -> Result<Coulomb, LoadError> {
        let checked = |w: Written<InertiaValue>, span: Range<usize>| match &w.value {
            InertiaValue::Exact(_) => Ok(w),
            _ if !numbers => Ok(w),
            other => Err(LoadError::new(
                LoadErrorKind::MotorSymbol {
                    key,
                    place,
                    name: other.symbol().unwrap_or("").to_owned(),
                },
                span,
            )),
        };
        let DeValue::Array(items) = v.get_ref() else {
            let w = self.quantity(key, place, v, Sign::Positive)?;
            return Ok(Coulomb::Symmetric(checked(w, v.span())?));
        };
        if items.len() != 2 {
            return Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: key.into(),
                    place,
                    expected: "a number, a symbol, or [positive, negative]",
                    found: if items.len() < 2 {
                        "fewer than two entries"
                    } else {
                        "more than two entries"
                    },
                },
                v.span(),
            ));
        }
        let positive = checked(
            self.quantity(key, place, &items[0], Sign::Any)?,
            items[0].span(),
        )?;
        let negative = checked(
            self.quantity(key, place, &items[1], Sign::Any)?,
            items[1].span(),
        )?;
        for (w, item, is_positive) in [(&positive, &items[0], true), (&negative, &items[1], false)]
        {
            let wrong = match &w.value {
                InertiaValue::Exact(r) => {
                    if is_positive {
                        r.is_negative()
                    } else {
                        !r.is_negative() && !r.is_zero()
                    }
                }
                InertiaValue::Symbol(_) | InertiaValue::Negated(_) => false,
            };
            if wrong {
                return Err(LoadError::new(
                    LoadErrorKind::CoulombSign {
                        key,
                        place,
                        positive: is_positive,
                    },
                    item.span(),
                ));
            }
        }
        Ok(Coulomb::Directed { positive, negative })
    }

    /// `[link.motor]`: Robotics Toolbox's Jm, G, B and Tc (motor side, numbers), converted
    /// to the joint side exactly.
    fn motor(&self, place: Place, value: &Value<'_>) -> Result<DriveTrain, LoadError> {
        let DeValue::Table(table) = value.get_ref() else {
            return Err(LoadError::new(
                LoadErrorKind::WrongType {
                    key: "motor".into(),
                    place,
                    expected: "a table ([link.motor] with inertia, gear, viscous, coulomb)",
                    found: type_name(value.get_ref()),
                },
                value.span(),
            ));
        };
        let number = |key: &'static str, v: &Value<'_>, sign: Sign| {
            let w = self.quantity(key, place, v, sign)?;
            match &w.value {
                InertiaValue::Exact(_) => Ok(w),
                other => Err(LoadError::new(
                    LoadErrorKind::MotorSymbol {
                        key,
                        place,
                        name: other.symbol().unwrap_or("").to_owned(),
                    },
                    v.span(),
                )),
            }
        };
        let (mut inertia, mut gear, mut viscous, mut coulomb) = (None, None, None, None);
        for (key, v) in entries_of(table) {
            match key.get_ref().as_ref() {
                "inertia" => inertia = Some(number("motor.inertia", v, Sign::Positive)?),
                "gear" => {
                    let g = number("motor.gear", v, Sign::Any)?;
                    if matches!(&g.value, InertiaValue::Exact(r) if r.is_zero()) {
                        return Err(LoadError::new(LoadErrorKind::ZeroGear { place }, v.span()));
                    }
                    gear = Some(g);
                }
                "viscous" => viscous = Some(number("motor.viscous", v, Sign::Positive)?),
                "coulomb" => coulomb = Some(self.coulomb("motor.coulomb", place, v, true)?),
                _ => return Err(unknown_key(key, place, MOTOR_KEYS)),
            }
        }
        let gear = gear.unwrap_or(Written {
            value: InertiaValue::Exact(Rational::ONE),
            text: "1".into(),
        });
        let exact = |w: &Written<InertiaValue>| match &w.value {
            InertiaValue::Exact(r) => r.clone(),
            _ => Rational::ZERO,
        };
        let overflow = |_| {
            LoadError::new(
                LoadErrorKind::BadInertia {
                    key: "motor",
                    place,
                },
                value.span(),
            )
        };
        let g = exact(&gear);
        let g2 = g.checked_mul(&g).map_err(overflow)?;
        let abs_g = g.abs().map_err(overflow)?;
        let joint = |r: Rational| Written {
            text: r.decimal_text().unwrap_or_else(|| format!("{r}")),
            value: InertiaValue::Exact(r),
        };
        let scaled = |w: &Written<InertiaValue>,
                      by: &Rational|
         -> Result<Written<InertiaValue>, LoadError> {
            Ok(joint(exact(w).checked_mul(by).map_err(overflow)?))
        };
        let coulomb_joint = match &coulomb {
            None => None,
            Some(Coulomb::Symmetric(t)) => Some(Coulomb::Symmetric(scaled(t, &abs_g)?)),
            Some(Coulomb::Directed { positive, negative }) => Some(Coulomb::Directed {
                positive: scaled(positive, &abs_g)?,
                negative: scaled(negative, &abs_g)?,
            }),
        };
        Ok(DriveTrain {
            rotor_inertia: inertia.as_ref().map(|j| scaled(j, &g2)).transpose()?,
            viscous: viscous.as_ref().map(|b| scaled(b, &g2)).transpose()?,
            coulomb: coulomb_joint,
            motor: Some(Motor {
                inertia,
                gear,
                viscous,
                coulomb,
            }),
        })
    }

    /// `limits = [lower, upper]`: a revolute joint's angles (numbers in the file's unit, or
    /// angle strings), a prismatic joint's lengths; numbers, not symbols, lower below upper.
    fn limits(
        &self,
        joint: JointKind,
        place: Place,
        value: &Value<'_>,
    ) -> Result<Limits, LoadError> {
        let wrong = |found, span| {
            LoadError::new(
                LoadErrorKind::WrongType {
                    key: "limits".into(),
                    place,
                    expected: "an array of two numbers, [lower, upper]",
                    found,
                },
                span,
            )
        };
        let items = match value.get_ref() {
            DeValue::Array(items) if items.len() == 2 => items,
            DeValue::Array(items) if items.len() < 2 => {
                return Err(wrong("fewer than two entries", value.span()));
            }
            DeValue::Array(_) => return Err(wrong("more than two entries", value.span())),
            other => return Err(wrong(type_name(other), value.span())),
        };
        let one = |item: &Value<'_>| -> Result<(f64, String), LoadError> {
            let (number, text) = match joint {
                JointKind::Revolute => {
                    let w = self.angle("limits", place, item)?;
                    (w.value.radians(), w.text)
                }
                JointKind::Prismatic => {
                    let w = self.length("limits", place, Some(item))?;
                    match w.value {
                        Length::Number(x) => (Some(x), w.text),
                        Length::Symbol(_) => (None, w.text),
                    }
                }
            };
            Ok((number.ok_or_else(|| wrong("a symbol", item.span()))?, text))
        };
        let ((lower, low_text), (upper, up_text)) = (one(&items[0])?, one(&items[1])?);
        if lower >= upper {
            return Err(LoadError::new(
                LoadErrorKind::LimitsOrder { place },
                value.span(),
            ));
        }
        Ok(Limits {
            lower,
            upper,
            text: [low_text, up_text],
        })
    }

    /// Converts one row; `whole` is the span to blame for a missing parameter.
    fn link(
        &self,
        row: &RawRow<'_, '_>,
        place: Place,
        whole: Range<usize>,
    ) -> Result<(Link, [Range<usize>; 2]), LoadError> {
        let joint = match row.joint {
            Some(v) => match self.word("joint", place, v, JOINTS)? {
                0 => JointKind::Revolute,
                _ => JointKind::Prismatic,
            },
            None => JointKind::Revolute,
        };
        let alpha_value = row.alpha.ok_or_else(|| {
            LoadError::new(
                LoadErrorKind::Missing {
                    key: "alpha",
                    place,
                },
                whole.clone(),
            )
        })?;
        let alpha = self.angle("alpha", place, alpha_value)?;
        let theta = match row.theta {
            Some(v) => self.angle("theta", place, v)?,
            None if joint == JointKind::Prismatic => {
                return Err(LoadError::new(
                    LoadErrorKind::Missing {
                        key: "theta",
                        place,
                    },
                    row.joint.map_or(whole, |v| v.span()),
                ));
            }
            None => Written {
                value: AngleValue::QuarterTurns(0),
                text: "0".into(),
            },
        };
        let a = self.length(row.a.map_or("a", |(k, _)| k), place, row.a.map(|(_, v)| v))?;
        let d = self.length(row.d.map_or("d", |(k, _)| k), place, row.d.map(|(_, v)| v))?;
        let theta_span = row.theta.map_or(whole.clone(), |v| v.span());
        let inertia = row.inertia.map(|v| self.inertia(place, v)).transpose()?;
        let mass = row
            .mass
            .map(|v| self.quantity("mass", place, v, Sign::Positive))
            .transpose()?;
        let com = row
            .com
            .map(|v| self.vector(COM_PATHS, place, v))
            .transpose()?;
        let limits = row
            .limits
            .map(|v| self.limits(joint, place, v))
            .transpose()?;
        let drive = self.drive(row, place)?;
        Ok((
            Link {
                joint,
                alpha,
                a,
                d,
                theta,
                inertia,
                mass,
                com,
                limits,
                drive,
            },
            [alpha_value.span(), theta_span],
        ))
    }
}

fn unknown_key(
    key: &Spanned<std::borrow::Cow<'_, str>>,
    place: Place,
    valid: &'static [&'static str],
) -> LoadError {
    LoadError::new(
        LoadErrorKind::UnknownKey {
            key: key.get_ref().to_string(),
            place,
            suggestion: suggest(key.get_ref(), valid),
            valid,
        },
        key.span(),
    )
}

/// A symbol name: `[A-Za-z_][A-Za-z0-9_]*`, at most MAX_SYMBOL_LEN characters.
fn is_identifier(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= super::angle::MAX_SYMBOL_LEN
        && s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The most significant digits a number in a mechanism file may have, and the largest
/// magnitude of its decimal exponent: far past a double's 17 digits and ±308, and a bound on
/// what one number can cost (a million-digit numerator is refused where it is written).
pub const MAX_DECIMAL_DIGITS: usize = 1000;

/// A decimal literal (`0.35`, `-1.5e-3`, `3.7871393278897186e-2`, `1E-7`, `-0.0`) as the
/// exact rational it denotes, of any size: the decimal written, not the nearest double.
/// `None` for inf, nan, something else, or more than [`MAX_DECIMAL_DIGITS`] digits or
/// exponent.
pub(crate) fn exact_decimal(text: &str) -> Option<Rational> {
    use num_bigint::BigInt;
    let text = text.replace('_', "");
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(at) => (&text[..at], text[at + 1..].parse::<i64>().ok()?),
        None => (text.as_str(), 0),
    };
    let (negative, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mantissa.strip_prefix('+').unwrap_or(mantissa)),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if !(whole
        .bytes()
        .chain(fraction.bytes())
        .all(|b| b.is_ascii_digit()))
        || (whole.is_empty() && fraction.is_empty())
    {
        return None;
    }
    let all = format!("{whole}{fraction}");
    let significant = all.trim_start_matches('0');
    if significant.len() > MAX_DECIMAL_DIGITS || exponent.unsigned_abs() > MAX_DECIMAL_DIGITS as u64
    {
        return None;
    }
    let scale = exponent - fraction.len() as i64;
    // The common case on 128 bits, without big integers.
    if significant.len() <= 36 && scale.unsigned_abs() <= 36 {
        let digits: i128 = if significant.is_empty() {
            0
        } else {
            significant.parse().ok()?
        };
        let ten = 10i128.pow(scale.unsigned_abs() as u32);
        let value = if scale >= 0 {
            digits
                .checked_mul(ten)
                .and_then(|n| Rational::from_i128(n, 1).ok())
        } else {
            Rational::from_i128(digits, ten).ok()
        };
        // A product past i128 takes the big path below.
        if let Some(value) = value {
            return if negative {
                value.checked_neg().ok()
            } else {
                Some(value)
            };
        }
    }
    let digits: BigInt = if significant.is_empty() {
        BigInt::from(0)
    } else {
        significant.parse().ok()?
    };
    let ten = BigInt::from(10).pow(scale.unsigned_abs() as u32);
    let digits = if negative { -digits } else { digits };
    if scale >= 0 {
        Rational::from_bigint(digits * ten, BigInt::from(1)).ok()
    } else {
        Rational::from_bigint(digits, ten).ok()
    }
}

/// A TOML integer of any size (decimal, hexadecimal, octal or binary) as an exact rational.
fn exact_integer(digits: &str, radix: u32) -> Option<Rational> {
    let digits = digits.replace('_', "");
    if digits.len() > MAX_DECIMAL_DIGITS {
        return None;
    }
    let (negative, digits) = match digits.strip_prefix('-') {
        Some(d) => (true, d),
        None => (false, digits.strip_prefix('+').unwrap_or(&digits)),
    };
    if let Ok(n) = i64::from_str_radix(digits, radix) {
        return Some(Rational::int(if negative { -n } else { n }));
    }
    let n = num_bigint::BigInt::parse_bytes(digits.as_bytes(), radix)?;
    Rational::from_bigint(if negative { -n } else { n }, 1.into()).ok()
}

/// Reads a mechanism from the bytes of a TOML file.
pub fn load(bytes: &[u8]) -> Result<Mechanism, LoadError> {
    let source = std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        LoadError::new(LoadErrorKind::NotUtf8, at..at + 1)
    })?;
    if source.trim().is_empty() {
        return Err(LoadError::new(LoadErrorKind::Empty, None));
    }
    // Refuse an oversized table before the TOML parser builds it (it costs ~1.6 KB a link):
    // count the `[[link]]` headers that start a line.
    let mut headers = 0usize;
    let mut offset = 0usize;
    for line in source.split_inclusive('\n') {
        if line.trim_start().starts_with("[[link]]") {
            headers += 1;
            if headers > MAX_LINKS {
                let at = offset + (line.len() - line.trim_start().len());
                return Err(LoadError::new(
                    LoadErrorKind::TooManyLinks { count: headers },
                    at..at + 8,
                ));
            }
        }
        offset += line.len();
    }
    let root = DeTable::parse(source).map_err(|e| {
        let message = e.message().trim().trim_end_matches('.').to_owned();
        let message = match message.chars().next() {
            Some(c) if c.is_uppercase() && !message.starts_with("TOML") => {
                c.to_lowercase().collect::<String>() + &message[c.len_utf8()..]
            }
            _ => message,
        };
        LoadError::new(LoadErrorKind::Toml(message), e.span())
    })?;
    let root = root.get_ref();
    if root.is_empty() {
        return Err(LoadError::new(LoadErrorKind::Empty, None));
    }

    let mut name = None;
    let mut convention = Convention::Standard;
    let mut unit = AngleUnit::Degree;
    let mut length_unit = None;
    let mut link_tables = None;
    let mut gravity = None;
    let mut fixed: Vec<(Fixed, &Value<'_>)> = Vec::new();
    let mut arrays: Vec<(&'static str, Range<usize>, &Value<'_>)> = Vec::new();
    for (key, value) in entries_of(root) {
        let Some(k) = canonical_key(key.get_ref()).filter(|k| TOP_KEYS.contains(k)) else {
            return Err(unknown_key(key, Place::Top, TOP_KEYS));
        };
        let loader = Loader::new(source, unit);
        match k {
            "name" => match value.get_ref() {
                DeValue::String(s) => {
                    if let Some(ch) = s.chars().find(|c| crate::escape::is_invisible(*c)) {
                        return Err(LoadError::new(
                            LoadErrorKind::InvisibleInName { ch },
                            value.span(),
                        ));
                    }
                    let len = s.chars().count();
                    if len > super::MAX_NAME_LEN {
                        return Err(LoadError::new(
                            LoadErrorKind::NameTooLong { len },
                            value.span(),
                        ));
                    }
                    name = Some(s.to_string());
                }
                other => {
                    return Err(LoadError::new(
                        LoadErrorKind::WrongType {
                            key: "name".into(),
                            place: Place::Top,
                            expected: "a string",
                            found: type_name(other),
                        },
                        value.span(),
                    ));
                }
            },
            "convention" => {
                convention = match loader.word("convention", Place::Top, value, CONVENTIONS)? {
                    0 => Convention::Standard,
                    _ => Convention::Modified,
                }
            }
            "angle_unit" => {
                unit = match loader.word("angle_unit", Place::Top, value, UNITS)? {
                    0 => AngleUnit::Degree,
                    _ => AngleUnit::Radian,
                }
            }
            "length_unit" => {
                length_unit = Some(
                    LENGTH_UNITS[loader.word("length_unit", Place::Top, value, LENGTH_UNITS)?],
                )
            }
            "link" => link_tables = Some((key.span(), value)),
            "gravity" => gravity = Some(value),
            "base" => fixed.push((Fixed::Base, value)),
            "tool" => fixed.push((Fixed::Tool, value)),
            _ => arrays.push((k, key.span(), value)),
        }
    }
    let loader = Loader::new(source, unit);

    let mut links = Vec::new();
    let mut spans = Vec::new();
    match (link_tables.clone(), arrays.first()) {
        (Some(_), Some((_, key_span, _))) => {
            return Err(LoadError::new(
                LoadErrorKind::MixedLayouts,
                key_span.clone(),
            ));
        }
        (Some((key_span, value)), None) => {
            let tables = match value.get_ref() {
                DeValue::Array(items) => items,
                other => {
                    return Err(LoadError::new(
                        LoadErrorKind::WrongType {
                            key: "link".into(),
                            place: Place::Top,
                            expected: "an array of tables ([[link]])",
                            found: type_name(other),
                        },
                        value.span(),
                    ));
                }
            };
            if tables.len() > MAX_LINKS {
                return Err(LoadError::new(
                    LoadErrorKind::TooManyLinks {
                        count: tables.len(),
                    },
                    key_span,
                ));
            }
            for (n, item) in tables.iter().enumerate() {
                let place = Place::Link(n + 1);
                let DeValue::Table(table) = item.get_ref() else {
                    return Err(LoadError::new(
                        LoadErrorKind::WrongType {
                            key: "link".into(),
                            place: Place::Top,
                            expected: "an array of tables ([[link]])",
                            found: "an array holding other values",
                        },
                        item.span(),
                    ));
                };
                let mut row = RawRow::default();
                for (key, value) in entries_of(table) {
                    let Some(k) = canonical_key(key.get_ref()).filter(|k| LINK_KEYS.contains(k))
                    else {
                        return Err(unknown_key(key, place, LINK_KEYS));
                    };
                    row.set(k, value, place, key.span())?;
                }
                let whole = item.span();
                let (link, slot_spans) = loader.link(&row, place, whole)?;
                links.push(link);
                spans.push(slot_spans);
            }
        }
        (None, Some(_)) => {
            let mut columns: Vec<(&'static str, Range<usize>, &[Value<'_>])> = Vec::new();
            for (k, key_span, value) in &arrays {
                let DeValue::Array(items) = value.get_ref() else {
                    return Err(LoadError::new(
                        LoadErrorKind::WrongType {
                            key: (*k).into(),
                            place: Place::Top,
                            expected: "an array with one entry per link",
                            found: type_name(value.get_ref()),
                        },
                        value.span(),
                    ));
                };
                if let Some((first, _, _)) = columns.iter().find(|(c, _, _)| {
                    matches!(
                        (*c, *k),
                        ("a", "l") | ("l", "a") | ("d", "lambda") | ("lambda", "d")
                    )
                }) {
                    return Err(LoadError::new(
                        LoadErrorKind::SameParameterTwice {
                            key: first,
                            alias: k,
                            place: Place::Top,
                        },
                        key_span.clone(),
                    ));
                }
                columns.push((k, value.span(), items));
            }
            let (longest, _, longest_items) = columns
                .iter()
                .max_by_key(|(_, span, items)| (items.len(), std::cmp::Reverse(span.start)))
                .expect("arrays is not empty");
            let count = longest_items.len();
            if count > MAX_LINKS {
                return Err(LoadError::new(LoadErrorKind::TooManyLinks { count }, None));
            }
            if let Some((short, span, items)) =
                columns.iter().find(|(_, _, items)| items.len() < count)
            {
                return Err(LoadError::new(
                    LoadErrorKind::UnequalArrays {
                        key: short,
                        len: items.len(),
                        expected: count,
                        longest,
                    },
                    span.clone(),
                ));
            }
            if !columns.iter().any(|(k, _, _)| *k == "alpha") {
                return Err(LoadError::new(
                    LoadErrorKind::Missing {
                        key: "alpha",
                        place: Place::Top,
                    },
                    arrays[0].1.clone(),
                ));
            }
            for n in 0..count {
                let mut row = RawRow::default();
                for (k, span, items) in &columns {
                    row.set(k, &items[n], Place::Row(n + 1), span.clone())?;
                }
                let (link, slot_spans) = loader.link(&row, Place::Row(n + 1), 0..0)?;
                links.push(link);
                spans.push(slot_spans);
            }
        }
        (None, None) => return Err(LoadError::new(LoadErrorKind::NoLinks, None)),
    }
    if links.is_empty() {
        let span = link_tables
            .map(|(s, _)| s)
            .or_else(|| arrays.first().map(|a| a.1.clone()));
        return Err(LoadError::new(LoadErrorKind::NoLinks, span));
    }
    let gravity = gravity
        .map(|v| loader.vector(GRAVITY_PATHS, Place::Top, v))
        .transpose()?;
    let (mut base, mut tool) = (None, None);
    for (which, value) in fixed {
        let t = loader.transform(which, value)?;
        match which {
            Fixed::Base => base = Some(t),
            Fixed::Tool => tool = Some(t),
        }
    }
    check_inertial(&loader, &links, gravity.is_some())?;
    let mech = Mechanism::new(name, convention, unit, links).map_err(|(row, slot, err)| {
        let span = match slot {
            Slot::Alpha(_) => spans[row - 1][0].clone(),
            Slot::Theta(_) => spans[row - 1][1].clone(),
        };
        let kind = match err {
            NameError::Reserved { name, owner } => LoadErrorKind::ReservedName { name, owner },
            NameError::Ambiguous { name, other } => LoadErrorKind::AmbiguousSymbol { name, other },
        };
        LoadError::new(kind, span)
    })?;
    // Where each symbol is first written, for errors found after loading (`export`): the
    // angles' slots and every quantity, in file order.
    let mut written: Vec<(String, Range<usize>)> = Vec::new();
    for (link, slot) in mech.links().iter().zip(&spans) {
        for (value, span) in [(&link.alpha.value, &slot[0]), (&link.theta.value, &slot[1])] {
            if let AngleValue::Symbol(name) = value {
                written.push((name.clone(), span.clone()));
            }
        }
    }
    written.extend(loader.quantities.borrow().iter().cloned());
    written.sort_by_key(|(_, span)| span.start);
    Ok(mech
        .with_gravity(gravity)
        .with_length_unit(length_unit)
        .with_placements(base, tool)
        .with_symbol_spans(written))
}

/// The checks that need the whole file: every inertia tensor of a file with masses or
/// centres of mass says which point it is about, all about the same one; and no symbol that
/// stands for a quantity is spelled like a name dhomega generates (`m3`, `xc2`, `Ixx1`, `g`).
fn check_inertial(
    loader: &Loader<'_>,
    links: &[Link],
    gravity_given: bool,
) -> Result<(), LoadError> {
    let inertial = links.iter().any(|l| l.mass.is_some() || l.com.is_some());
    let abouts = loader.abouts.borrow();
    if inertial {
        if let Some((place, _, span)) = abouts.iter().find(|(_, about, _)| about.is_none()) {
            return Err(LoadError::new(
                LoadErrorKind::AboutMissing { place: *place },
                span.clone(),
            ));
        }
    }
    let mut first: Option<(Place, About)> = None;
    for (place, about, span) in abouts.iter() {
        let about = about.unwrap_or(About::Origin);
        match first {
            None => first = Some((*place, about)),
            Some((first_place, first_about)) if first_about != about => {
                return Err(LoadError::new(
                    LoadErrorKind::AboutMixed {
                        place: *place,
                        about: about.word(),
                        first: first_place,
                        first_about: first_about.word(),
                    },
                    span.clone(),
                ));
            }
            Some(_) => {}
        }
    }
    // Printed Greek form → the name that prints so (`phi1` and `phi_1` both print φ₁):
    // the angles' first, which the model checks among themselves.
    let mut printed: BTreeMap<String, &str> = BTreeMap::new();
    for link in links {
        for value in [&link.alpha.value, &link.theta.value] {
            if let AngleValue::Symbol(name) = value
                && let Some(greek) = greek_name(name)
            {
                printed.entry(greek).or_insert(name);
            }
        }
    }
    for (name, span) in loader.quantities.borrow().iter() {
        if let Some(meaning) = generated_meaning(name, links, gravity_given) {
            return Err(LoadError::new(
                LoadErrorKind::GeneratedName {
                    name: name.clone(),
                    meaning,
                },
                span.clone(),
            ));
        }
        if let Some(greek) = greek_name(name) {
            match printed.get(&greek) {
                Some(other) if other != name => {
                    return Err(LoadError::new(
                        LoadErrorKind::AmbiguousSymbol {
                            name: name.clone(),
                            other: (*other).to_owned(),
                        },
                        span.clone(),
                    ));
                }
                Some(_) => {}
                None => {
                    printed.insert(greek, name);
                }
            }
        }
    }
    Ok(())
}

/// What a name means when dhomega prints it for something of its own, if it does: a name
/// that a symbol standing for a quantity (printed bare, as a factor) may not take, since
/// some output would print both alike (`theta2` is the joint angle in ASCII, θ₂ in text,
/// `\theta_{2}` in LaTeX; `tau1` and `G1` are the labels of τ₁ and G₁; `M12` prints M₁₂).
/// One rule for every output: the spelling is refused, whatever the document.
fn generated_meaning(name: &str, links: &[Link], gravity_given: bool) -> Option<String> {
    match name {
        "g" if !gravity_given => {
            return Some("the magnitude of gravity (the file gives no `gravity`)".into());
        }
        "pi" => return Some("the constant π".into()),
        "T" => return Some("the kinetic energy T".into()),
        "V" => return Some("the potential energy V".into()),
        "p_tool" | "R0_tool" | "v_tool" | "v0_tool" => {
            return Some("a label of the tool frame's position or velocity".into());
        }
        _ => {}
    }
    if let Some(owner) = super::model::placement_angle_owner(name) {
        return Some(owner);
    }
    let split = name.find(|c: char| !c.is_ascii_alphabetic())?;
    let (head, index) = name.split_at(split);
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    // A Greek head prints as its letter with the index subscripted however the index is
    // written (`theta2`, `theta_2`: θ₂), and so do G and M (G₁, M₁₂); a two-index label
    // (`M1_2`, `C1_2`, `omega0_3`) is spelled so in ASCII. A Latin atom's name keeps its `_` when
    // printed (`m_1` is not m₁), so only its plain spelling is dhomega's.
    let loose = matches!(
        head,
        "theta" | "alpha" | "tau" | "omega" | "epsilon" | "beta" | "G" | "M" | "C" | "F"
    );
    let (first, second) = if loose {
        let index = index.strip_prefix('_').unwrap_or(index);
        match index.split_once('_') {
            Some((a, b)) => (a, Some(b)),
            None => (index, None),
        }
    } else {
        (index, None)
    };
    if !digits(first) || second.is_some_and(|s| !digits(s)) {
        return None;
    }
    let j: usize = first.parse().unwrap_or(usize::MAX);
    // The link of a two-index label (`omega0_3`: ω of link 3 in frame 0).
    let last: usize = second.map_or(j, |s| s.parse().unwrap_or(usize::MAX));
    let prismatic = j >= 1
        && links
            .get(j - 1)
            .is_some_and(|l| l.joint == JointKind::Prismatic);
    Some(match head {
        "C" if second.is_some() => "an entry of the Coriolis matrix C".into(),
        "m" => format!("the mass of link {j}"),
        "xc" | "yc" | "zc" => format!("a coordinate of link {j}'s centre of mass"),
        "Ixx" | "Iyy" | "Izz" | "Ixy" | "Ixz" | "Iyz" => {
            format!("a component of link {j}'s inertia tensor")
        }
        "MX" | "MY" | "MZ" => format!("a component of link {j}'s first moment of mass"),
        "XX" | "YY" | "ZZ" | "XY" | "XZ" | "YZ" => {
            format!("a component of link {j}'s inertia about its frame origin")
        }
        "s" | "c" | "S" | "C" | "salpha" | "calpha" => format!("a sine or cosine of row {j}"),
        "dtheta" | "ddtheta" => format!("the rate or acceleration of joint {j}"),
        "dd" | "ddd" => format!("the rate or acceleration of joint {j}"),
        "d" if prismatic => format!("the variable of prismatic joint {j}"),
        "theta" => format!("joint angle {j}"),
        "alpha" => format!("the twist of row {j}"),
        "tau" => format!("the force or torque of joint {j}"),
        "G" => format!("the gravity term of joint {j}"),
        "F" => format!("the friction of joint {j}'s drive train"),
        "Ia" | "Fv" | "Fs" | "Fsp" | "Fsn" => {
            format!("a drive-train parameter of joint {j} (a regressor column)")
        }
        "M" => "an entry of the mass matrix M (or a grouped mass)".into(),
        "omega" => format!("link {last}'s angular velocity"),
        "epsilon" => format!("link {last}'s angular acceleration"),
        "beta" => format!("base parameter {j}"),
        _ => return None,
    })
}

/// Why a numeric inertia tensor cannot belong to any mass distribution, if it cannot: its
/// principal moments are never negative. A tensor with a symbolic entry is not checked.
fn impossible_inertia(inertia: &Inertia) -> Option<String> {
    let mut v = [0.0f64; 6];
    for (x, e) in v.iter_mut().zip(&inertia.entries) {
        match &e.value {
            InertiaValue::Exact(r) => *x = r.to_f64(),
            InertiaValue::Symbol(_) | InertiaValue::Negated(_) => return None,
        }
    }
    let [xx, yy, zz, xy, xz, yz] = v;
    let moments = symmetric_eigenvalues([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]);
    let scale = moments.iter().map(|m| m.abs()).fold(0.0, f64::max);
    let slack = 1e-9 * scale;
    let show = |m: &[f64; 3]| format!("{:.6}, {:.6}, {:.6}", m[0], m[1], m[2]);
    if moments.iter().any(|m| *m < -slack) {
        return Some(format!(
            "its principal moments {} include a negative one",
            show(&moments)
        ));
    }
    // A rigid body's moments also obey the triangle inequality, but published identified
    // models break it (Robotics Toolbox's PUMA 560 link 3: 0.086 > 0.066 + 0.0125), and a
    // user comparing with them needs their numbers as given: only a negative moment, which
    // no tensor of any mass distribution has, is refused.
    None
}

/// The eigenvalues of a symmetric 3×3 matrix, ascending (the trigonometric closed form).
fn symmetric_eigenvalues(m: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
    let mut out = if p1 == 0.0 {
        [m[0][0], m[1][1], m[2][2]]
    } else {
        let q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
        let p2 = (m[0][0] - q).powi(2) + (m[1][1] - q).powi(2) + (m[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (m[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let largest = q + 2.0 * p * phi.cos();
        let smallest = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [smallest, 3.0 * q - largest - smallest, largest]
    };
    out.sort_by(f64::total_cmp);
    out
}

#[cfg(test)]
mod inertia_tests {
    use super::symmetric_eigenvalues;

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_tensor_are_its_diagonal() {
        // R diag(1, 2, 4) Rᵀ for a rotation by 30° about z.
        let (s, c) = (0.5f64, 3f64.sqrt() / 2.0);
        let m = [
            [c * c + 2.0 * s * s, (1.0 - 2.0) * c * s, 0.0],
            [(1.0 - 2.0) * c * s, s * s + 2.0 * c * c, 0.0],
            [0.0, 0.0, 4.0],
        ];
        let e = symmetric_eigenvalues(m);
        for (got, want) in e.iter().zip([1.0, 2.0, 4.0]) {
            assert!((got - want).abs() < 1e-12, "{e:?}");
        }
    }
}

#[cfg(test)]
mod decimal_tests {
    use super::exact_decimal;
    use crate::algebra::Rational;

    #[test]
    fn decimals_are_exact_at_any_precision_and_bounded() {
        let parts = |t: &str| exact_decimal(t).unwrap().to_bigint_parts();
        let big = |t: &str| t.parse::<num_bigint::BigInt>().unwrap();
        assert_eq!(
            parts("0.037871393278897186"),
            (big("18935696639448593"), big("500000000000000000"))
        );
        assert_eq!(
            exact_decimal("3.7871393278897186e-2"),
            exact_decimal("0.037871393278897186")
        );
        assert_eq!(exact_decimal("1E-7"), exact_decimal("0.0000001"));
        assert_eq!(exact_decimal("-0.0"), Some(Rational::ZERO));
        // 35 digits times 10^36: past i128, exact.
        let n = format!("{}e36", "9".repeat(35));
        assert_eq!(
            parts(&n),
            (
                big(&format!("{}{}", "9".repeat(35), "0".repeat(36))),
                big("1")
            )
        );
        assert!(exact_decimal(&format!("1.{}", "3".repeat(999))).is_some());
        assert!(exact_decimal(&format!("1.{}", "3".repeat(1000))).is_none());
        assert!(exact_decimal("1e1001").is_none());
        assert!(exact_decimal("1e1000").unwrap().is_big());
    }
}
