//! Typed loader errors and their rendering as `file:line:col` diagnostics with a caret.

use std::fmt::{self, Write};
use std::ops::Range;

use super::angle::{ANGLE_FORMS, AngleErrorKind};

/// Where in the file a key belongs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    Top,
    /// The n-th `[[link]]` table (1-based).
    Link(usize),
    /// Row n (1-based) of the top-level parameter arrays.
    Row(usize),
    /// The `[base]` or `[tool]` table.
    Fixed(super::model::Fixed),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Top => f.write_str("at the top level"),
            Place::Link(n) => write!(f, "in [[link]] {n}"),
            Place::Row(n) => write!(f, "in row {n}"),
            Place::Fixed(which) => write!(f, "in [{}]", which.key()),
        }
    }
}

/// What went wrong while reading a mechanism file.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadErrorKind {
    NotUtf8,
    Empty,
    /// The TOML parser's own message.
    Toml(String),
    UnknownKey {
        key: String,
        place: Place,
        suggestion: Option<&'static str>,
        valid: &'static [&'static str],
    },
    WrongType {
        key: String,
        place: Place,
        expected: &'static str,
        found: &'static str,
    },
    UnknownWord {
        key: &'static str,
        word: String,
        valid: &'static [&'static str],
        suggestion: Option<&'static str>,
    },
    Missing {
        key: &'static str,
        place: Place,
    },
    NoLinks,
    TooManyLinks {
        count: usize,
    },
    MixedLayouts,
    UnequalArrays {
        key: &'static str,
        len: usize,
        expected: usize,
        longest: &'static str,
    },
    SameParameterTwice {
        key: &'static str,
        alias: &'static str,
        place: Place,
    },
    BadAngle {
        key: &'static str,
        place: Place,
        kind: AngleErrorKind,
    },
    BadLength {
        key: &'static str,
        place: Place,
        text: String,
    },
    NotFinite {
        key: &'static str,
        place: Place,
    },
    /// A decimal with more digits (or a larger exponent) than an exact i64 rational holds.
    TooPrecise {
        key: &'static str,
        place: Place,
        text: String,
    },
    /// A numeric inertia tensor that no body can have.
    ImpossibleInertia {
        place: Place,
        why: String,
    },
    /// A length or inertia symbol named like a number (`NaN`, `inf`, `pi2`).
    NumberLikeSymbol {
        key: &'static str,
        place: Place,
        name: String,
    },
    BadInertia {
        key: &'static str,
        place: Place,
    },
    /// A string with a `/` that is no fraction of two decimals (or divides by zero).
    BadFraction {
        key: &'static str,
        place: Place,
        text: String,
    },
    ReservedName {
        name: String,
        owner: String,
    },
    /// A negative mass.
    NotPositive {
        key: &'static str,
        place: Place,
    },
    /// `limits = [lower, upper]` with lower not below upper.
    LimitsOrder {
        place: Place,
    },
    /// A joint's drive train given on the joint side and as `[link.motor]` too.
    DriveTwice {
        place: Place,
    },
    /// A symbol among `[link.motor]`'s values.
    MotorSymbol {
        key: &'static str,
        place: Place,
        name: String,
    },
    /// `[link.motor]` with a gear ratio of 0.
    ZeroGear {
        place: Place,
    },
    /// A directed Coulomb friction whose value does not oppose its motion.
    CoulombSign {
        key: &'static str,
        place: Place,
        /// `true` for the value while q̇ > 0.
        positive: bool,
    },
    /// A symbol as a `[base]` or `[tool]` angle.
    PlacementSymbol {
        place: Place,
        name: String,
    },
    /// An inertia tensor in a file with masses that does not say which point it is about.
    AboutMissing {
        place: Place,
    },
    /// Inertia tensors about different points in one file.
    AboutMixed {
        place: Place,
        about: &'static str,
        first: Place,
        first_about: &'static str,
    },
    /// A quantity's symbol spelled like a name dhomega generates.
    GeneratedName {
        name: String,
        meaning: String,
    },
    AmbiguousSymbol {
        name: String,
        other: String,
    },
    /// The mechanism's `name` holds a control, zero-width or bidirectional character.
    InvisibleInName {
        ch: char,
    },
    /// The mechanism's `name` is longer than [`MAX_NAME_LEN`](super::MAX_NAME_LEN) characters.
    NameTooLong {
        len: usize,
    },
}

/// An error with the byte range of the file it concerns.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadError {
    pub kind: LoadErrorKind,
    pub span: Option<Range<usize>>,
}

impl LoadError {
    pub(crate) fn new(kind: LoadErrorKind, span: impl Into<Option<Range<usize>>>) -> LoadError {
        LoadError {
            kind,
            span: span.into(),
        }
    }

    /// The hint printed under the caret, if any.
    pub fn help(&self) -> Option<String> {
        use LoadErrorKind::*;
        match &self.kind {
            NotUtf8 => Some("save the file as UTF-8".into()),
            Empty | NoLinks => Some(
                "a mechanism has one [[link]] table per joint (keys joint, alpha, a, d, theta), or arrays such as alpha = [-90, 90, 0]".into(),
            ),
            UnknownKey {
                suggestion: Some(s),
                ..
            } => Some(format!("did you mean `{s}`?")),
            UnknownKey { valid, .. } => Some(format!("valid keys: {}", list(valid))),
            UnknownWord {
                suggestion: Some(s),
                ..
            } => Some(format!("did you mean \"{s}\"?")),
            WrongType { key, .. } if is_angle_key(key) => Some(ANGLE_FORMS.into()),
            NotFinite { key, .. } if is_angle_key(key) => Some(ANGLE_FORMS.into()),
            BadAngle {
                kind: AngleErrorKind::WrongDegreeSign(_) | AngleErrorKind::NumberLike(_),
                ..
            } => None,
            BadAngle { .. } => Some(ANGLE_FORMS.into()),
            TooPrecise { .. } => Some(format!(
                "a number keeps every digit it is written with, up to {} significant digits and an exponent of ±{}",
                super::load::MAX_DECIMAL_DIGITS,
                super::load::MAX_DECIMAL_DIGITS
            )),
            ImpossibleInertia { .. } => Some(
                "give the whole tensor [[Ixx Ixy Ixz] [Ixy Iyy Iyz] [Ixz Iyz Izz]] in the link frame's axes, in consistent units".into(),
            ),
            NumberLikeSymbol { .. } => Some("a symbol name is a name, such as \"L2\" or \"I3\"".into()),
            BadLength { .. } | NotFinite { .. } => {
                Some("a length is a finite number or a symbol name such as \"L2\"".into())
            }
            Missing { key: "alpha", .. } => {
                Some("every link needs its twist α, e.g. alpha = 90".into())
            }
            Missing { key: "theta", .. } => {
                Some("a prismatic joint's angle θ is fixed: give it, e.g. theta = 0".into())
            }
            BadInertia { key: "mass", .. } => Some(
                "a mass is a number of zero or more such as 2.5 (kept exact), or a symbol name such as \"m_2\"".into(),
            ),
            WrongType { key, .. } if key == "gravity" => Some(
                "gravity is a vector in the base frame, e.g. gravity = [0, 0, -9.81] or [0, 0, \"-g0\"]".into(),
            ),
            WrongType { key, .. } if key == "com" => Some(
                "the centre of mass is a point in the link's own frame, e.g. com = [0, 0, 0.1]".into(),
            ),
            BadInertia { key, .. } if key.starts_with("inertia.") => Some(
                "an inertia component is a number such as 0.35 or 1e-3 (kept exact), or a symbol name such as \"I3\"".into(),
            ),
            BadInertia { .. } => Some(
                "a number such as 0.35 or 1e-3 (kept exact), or a symbol name such as \"m_2\" (\"-name\" for its negative)".into(),
            ),
            BadFraction { .. } => Some(
                "write a fraction as \"p/q\" with decimal numbers, such as \"1/3\" or \"0.25/3.7\"".into(),
            ),
            NotPositive { key, .. } if *key == "mass" => {
                Some("a mass is a number of zero or more, or a symbol".into())
            }
            NotPositive { .. } => Some("write a number of zero or more, or a symbol".into()),
            DriveTwice { .. } => Some(
                "give the joint-side values (rotor_inertia, viscous, coulomb) or the motor-side ones ([link.motor]: inertia, gear, viscous, coulomb), not both".into(),
            ),
            MotorSymbol { .. } => Some(
                "motor-side values are numbers, as Robotics Toolbox gives them; give a symbolic one on the joint side (rotor_inertia, viscous, coulomb)".into(),
            ),
            ZeroGear { .. } => Some(
                "write the ratio of the motor's rate to the joint's, such as 62.6111 (negative for a motor turning the other way)".into(),
            ),
            CoulombSign { .. } => Some(
                "write [positive, negative] as Robotics Toolbox's Tc: the friction while the rate is above 0 (0 or more), then while it is below 0 (0 or less)".into(),
            ),
            PlacementSymbol { .. } => Some(
                "write the angle as a number, such as \"-45deg\" or 0.7853981633974483".into(),
            ),
            LimitsOrder { .. } => Some(
                "write [lower, upper], lower first; a joint without limits needs no `limits`".into(),
            ),
            AboutMissing { .. } => Some(
                "add about = \"com\" (the centre of mass, as URDF and Robotics Toolbox give it) or about = \"origin\" (the link frame's origin)".into(),
            ),
            AboutMixed { .. } => Some("give every link's inertia tensor about the same point".into()),
            GeneratedName { .. } => Some("rename the symbol".into()),
            MixedLayouts => Some("use either [[link]] tables or top-level arrays".into()),
            SameParameterTwice { alias, .. } => Some(format!("remove `{alias}`")),
            ReservedName { .. } | AmbiguousSymbol { .. } => Some("rename the symbol".into()),
            InvisibleInName { .. } => Some(
                "a name is one line of visible text: it is printed in titles, documents and code comments"
                    .into(),
            ),
            NameTooLong { .. } => Some("a name is a title: shorten it".into()),
            TooManyLinks { .. } => Some(format!(
                "dhomega reads at most {} links",
                super::model::MAX_LINKS
            )),
            _ => None,
        }
    }

    /// The full diagnostic: message, `path:line:col`, the source line, a caret and a hint.
    ///
    /// Whatever of the file it shows is shown as text, never obeyed: invisible characters are
    /// written as `\u{1b}`, a tab as four spaces (the caret stays under its column), and a long
    /// line is cut to a window around the error, so a 2 MB line prints a few hundred bytes.
    pub fn render(&self, path: &str, source: &[u8]) -> String {
        render_diagnostic(
            &self.to_string(),
            self.help(),
            self.span.clone(),
            path,
            source,
        )
    }
}

/// A located diagnostic as [`LoadError::render`] prints it, for any input file (the URDF
/// reader's too): message, `path:line:col`, the source line, a caret under `span`, a hint.
pub(crate) fn render_diagnostic(
    message: &str,
    help: Option<String>,
    span: Option<Range<usize>>,
    path: &str,
    source: &[u8],
) -> String {
    {
        let message = clip(&crate::escape::visible(message), MAX_MESSAGE);
        let mut out = format!("error: {message}\n");
        let excerpt = span.is_some() && !source.is_empty();
        let span = span.unwrap_or(0..0);
        // A span that cuts a character in two is widened to whole characters.
        let continuation = |i: usize| source.get(i).is_some_and(|b| b & 0xc0 == 0x80);
        let mut start = span.start.min(source.len());
        while start > 0 && continuation(start) {
            start -= 1;
        }
        let line_start = source[..start]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        let line_end = source[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(source.len(), |p| start + p);
        let mut span_end = span.end.clamp(start, line_end);
        while span_end < line_end && continuation(span_end) {
            span_end += 1;
        }
        let line_no = source[..start].iter().filter(|&&b| b == b'\n').count() + 1;
        let col = String::from_utf8_lossy(&source[line_start..start])
            .chars()
            .count()
            + 1;
        let gutter = " ".repeat(line_no.to_string().len());
        let _ = writeln!(out, "{gutter}--> {path}:{line_no}:{col}");
        if excerpt {
            let before = shown(&source[line_start..start]);
            let before = match before.chars().count() {
                n if n > CONTEXT => {
                    let tail: String = before.chars().skip(n - CONTEXT).collect();
                    format!("…{tail}")
                }
                _ => before,
            };
            let spanned = clip(&shown(&source[start..span_end]), CONTEXT);
            let rest = String::from_utf8_lossy(&source[span_end..line_end]);
            let after = clip(&shown(rest.trim_end_matches('\r').as_bytes()), CONTEXT);
            let _ = writeln!(out, "{gutter} |");
            let _ = writeln!(out, "{line_no} | {before}{spanned}{after}");
            let _ = writeln!(
                out,
                "{gutter} | {}{}",
                " ".repeat(before.chars().count()),
                "^".repeat(spanned.chars().count().max(1))
            );
        }
        if excerpt {
            let line = String::from_utf8_lossy(&source[line_start..line_end]);
            let hidden = line
                .chars()
                .find(|c| crate::escape::is_invisible(*c) && !matches!(c, '\t' | '\r'));
            if let Some(c) = hidden {
                let _ = writeln!(
                    out,
                    "{gutter} = note: the line holds {}, shown as \\u{{{:x}}}",
                    invisible_name(c),
                    u32::from(c)
                );
            }
        }
        if let Some(help) = help {
            let _ = writeln!(out, "{gutter} = help: {}", crate::escape::visible(&help));
        }
        out
    }
}

/// The most characters of the message, and of the source on each side of the error, shown.
const MAX_MESSAGE: usize = 300;
const CONTEXT: usize = 80;

/// What an invisible character is, for a reader who cannot see it.
fn invisible_name(c: char) -> String {
    let name = match c {
        '\u{feff}' => "a byte-order mark",
        '\u{200b}' => "a zero-width space",
        '\u{200c}' => "a zero-width non-joiner",
        '\u{200d}' => "a zero-width joiner",
        '\u{2060}' => "a word joiner",
        '\u{00ad}' => "a soft hyphen",
        '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' => "a bidirectional control",
        '\u{2028}' | '\u{2029}' => "a line separator",
        _ => "a control character",
    };
    format!("{name} (U+{:04X})", u32::from(c))
}

/// Source bytes as they are shown in an excerpt (see [`LoadError::render`]).
fn shown(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    crate::escape::visible(&text.replace('\t', "    ")).into_owned()
}

/// `text` cut to `max` characters, with `…` where it was cut.
fn clip(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((at, _)) => format!("{}…", &text[..at]),
        None => text.to_owned(),
    }
}

fn is_angle_key(key: &str) -> bool {
    matches!(key, "alpha" | "theta")
}

fn list(items: &[&str]) -> String {
    items
        .iter()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn quoted(items: &[&str]) -> String {
    items
        .iter()
        .map(|k| format!("\"{k}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use LoadErrorKind::*;
        match &self.kind {
            NotUtf8 => f.write_str("the file is not valid UTF-8"),
            Empty => f.write_str("the file is empty: expected a mechanism"),
            Toml(msg) => write!(f, "invalid TOML: {msg}"),
            UnknownKey { key, place, .. } => write!(f, "unknown key `{key}` {place}"),
            WrongType {
                key,
                place,
                expected,
                found,
            } => write!(f, "`{key}` {place} must be {expected}, found {found}"),
            UnknownWord {
                key, word, valid, ..
            } => write!(
                f,
                "unknown {key} \"{word}\": expected one of {}",
                quoted(valid)
            ),
            Missing { key, place } => write!(f, "missing `{key}` {place}"),
            NoLinks => f.write_str("the mechanism has no links"),
            TooManyLinks { count } if *count > super::model::MAX_LINKS + 1 => write!(
                f,
                "the mechanism has {count} links, more than {} allowed",
                super::model::MAX_LINKS
            ),
            TooManyLinks { .. } => write!(
                f,
                "the mechanism has more than {} links",
                super::model::MAX_LINKS
            ),
            MixedLayouts => {
                f.write_str("the file mixes [[link]] tables with top-level parameter arrays")
            }
            UnequalArrays {
                key,
                len,
                expected,
                longest,
            } => write!(
                f,
                "`{key}` has {len} entries but `{longest}` has {expected}: every parameter array needs one entry per link"
            ),
            SameParameterTwice { key, alias, place } => {
                write!(f, "`{key}` and `{alias}` {place} name the same parameter")
            }
            BadAngle { key, place, kind } => write!(f, "`{key}` {place}: {kind}"),
            BadLength { key, place, text } => {
                write!(f, "`{key}` {place} is not a length: \"{text}\"")
            }
            NotFinite { key, place } => write!(f, "`{key}` {place} must be finite"),
            TooPrecise { key, place, text } => write!(
                f,
                "`{key}` {place} is {}, more digits than dhomega keeps exact",
                clip_number(text)
            ),
            ImpossibleInertia { place, why } => {
                write!(
                    f,
                    "the inertia tensor {place} cannot belong to a body: {why}"
                )
            }
            NumberLikeSymbol { key, place, name } => write!(
                f,
                "`{key}` {place}: {}",
                super::angle::number_like(name).unwrap_or_default()
            ),
            BadFraction { key, place, text } => write!(
                f,
                "`{key}` {place} is \"{}\", which is no fraction of two decimal numbers with a denominator other than 0",
                text.escape_debug()
            ),
            BadInertia { key, place } => write!(
                f,
                "`{key}` {place} must be a finite decimal number or a symbol name"
            ),
            NotPositive { key, place } => write!(f, "`{key}` {place} cannot be negative"),
            DriveTwice { place } => write!(
                f,
                "the drive train {place} is given twice: on the joint side and as [link.motor]"
            ),
            MotorSymbol { key, place, name } => write!(
                f,
                "`{key}` {place} is the symbol `{name}`: [link.motor] takes numbers"
            ),
            ZeroGear { place } => write!(f, "`motor.gear` {place} is 0, which no gear ratio is"),
            CoulombSign {
                key,
                place,
                positive,
            } => write!(
                f,
                "`{key}` {place} does not oppose the motion: the friction while the rate is {} must be {}",
                if *positive { "above 0" } else { "below 0" },
                if *positive { "0 or more" } else { "0 or less" }
            ),
            PlacementSymbol { place, name } => write!(
                f,
                "`rpy` {place} holds the symbol `{name}`: a base or tool is turned by numbers"
            ),
            LimitsOrder { place } => write!(
                f,
                "`limits` {place} is no range: the lower limit must be below the upper"
            ),
            AboutMissing { place } => write!(
                f,
                "the inertia tensor {place} does not say which point it is about, and the file gives masses"
            ),
            AboutMixed {
                place,
                about,
                first,
                first_about,
            } => write!(
                f,
                "the inertia tensor {place} is about the {}, but the one {first} about the {}",
                about_name(about),
                about_name(first_about)
            ),
            GeneratedName { name, meaning } => write!(
                f,
                "the symbol `{name}` is spelled like the name dhomega gives {meaning}"
            ),
            ReservedName { name, owner } => {
                write!(f, "the name `{name}` is reserved for {owner}")
            }
            AmbiguousSymbol { name, other } => {
                write!(f, "the symbols `{name}` and `{other}` would print alike")
            }
            InvisibleInName { ch } => write!(
                f,
                "the name holds the invisible character U+{:04X}",
                u32::from(*ch)
            ),
            NameTooLong { len } => write!(
                f,
                "the name has {len} characters, expected at most {}",
                super::MAX_NAME_LEN
            ),
        }
    }
}

impl std::error::Error for LoadError {}

/// The valid key closest to `key` by edit distance (a transposition counts as one edit), if
/// close enough to be a typo.
pub(crate) fn suggest(key: &str, valid: &'static [&'static str]) -> Option<&'static str> {
    let key = key.to_ascii_lowercase();
    valid
        .iter()
        .map(|v| (strsim::osa_distance(&key, v), *v))
        .filter(|(d, v)| *d <= 2.max(v.len() / 3) && *d < v.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

fn about_name(word: &str) -> &'static str {
    match word {
        "com" => "centre of mass",
        _ => "frame origin",
    }
}

/// A number's text for a message: a long one shown by its ends and its length.
fn clip_number(text: &str) -> String {
    if text.len() <= 40 {
        return text.to_owned();
    }
    format!(
        "{}…{} ({} characters)",
        &text[..16],
        &text[text.len() - 8..],
        text.len()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_catch_typos_but_not_strangers() {
        const KEYS: &[&str] = &["joint", "alpha", "a", "l", "d", "lambda", "theta"];
        assert_eq!(suggest("alpah", KEYS), Some("alpha"));
        assert_eq!(suggest("Theta", KEYS), Some("theta"));
        assert_eq!(suggest("joints", KEYS), Some("joint"));
        assert_eq!(suggest("lamda", KEYS), Some("lambda"));
        assert_eq!(suggest("inertia", KEYS), None);
    }

    #[test]
    fn render_points_at_line_and_column_with_a_caret() {
        let src = b"[[link]]\nalpah = 90\n";
        let e = LoadError::new(
            LoadErrorKind::UnknownKey {
                key: "alpah".into(),
                place: Place::Link(1),
                suggestion: Some("alpha"),
                valid: &[],
            },
            9..14,
        );
        assert_eq!(
            e.render("arm.toml", src),
            "error: unknown key `alpah` in [[link]] 1\n --> arm.toml:2:1\n  |\n2 | alpah = 90\n  | ^^^^^\n  = help: did you mean `alpha`?\n"
        );
    }
}
