//! Every way a command can fail, with its message and its exit code, in one place.

use std::fmt;

use crate::derive::DeriveError;
use crate::mechanism::LoadError;

/// Everything a command can fail with; [`Error::exit_code`] maps it to the process status.
#[derive(Debug)]
pub enum Error {
    /// The mechanism file is malformed; rendered with its source line.
    Load(Box<LoadFailure>),
    /// The URDF is malformed or holds what a DH table cannot; rendered with its source line.
    Urdf(Box<UrdfFailure>),
    /// The mechanism has no URDF (a symbol where a URDF needs a number).
    Export {
        path: String,
        error: crate::urdf::ExportError,
        /// Where the file writes the value refused, and the file's text, when known.
        at: Option<Box<(std::ops::Range<usize>, Vec<u8>)>>,
    },
    /// Reading the input failed.
    Read {
        path: String,
        error: std::io::Error,
    },
    /// Writing the output failed.
    Write {
        path: String,
        error: std::io::Error,
    },
    /// `--links` does not name links of the mechanism.
    Links(LinksError),
    Derive(DeriveError),
    /// The closed form would pass `--max-terms`; `help` says what this command offers instead.
    Budget {
        error: DeriveError,
        help: &'static str,
    },
    /// `eval` got values it cannot use.
    Eval(EvalError),
    /// `draw` cannot draw the mechanism (too long a chain, coordinates that overflow).
    Draw(crate::draw::DrawError),
    /// Options that do not go together.
    Conflict(Conflict),
    /// `convert` has no exact file for the table in the other convention.
    Convert(crate::convert::ConvertError),
    /// An argument of `chain` out of its range.
    Chain(&'static str),
    /// Neither a file nor a shipped mechanism's name.
    UnknownName(String),
    /// A closed form would print more than `--max-bytes`.
    TooMuchOutput {
        estimate: u64,
        limit: u64,
        help: &'static str,
    },
    /// The input is larger than any mechanism file (`/dev/zero`, an endless pipe).
    TooLarge {
        path: String,
    },
    /// `-o` names no file, or the input itself.
    Output {
        path: String,
        why: &'static str,
    },
    /// A check that should never fail did (a bug to report).
    Internal(&'static str),
    /// A formula of the teaching page has no MathML (a bug to report).
    Page(crate::render::page::PageError),
    /// `DHOMEGA_THREADS` is not a number of threads.
    Threads(String),
}

/// Two options of `derive` or `codegen` that do not go together, named as the user typed them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Conflict {
    /// The option that asks for something.
    pub option: &'static str,
    /// The option it cannot be combined with.
    pub with: &'static str,
    /// Why, or what works instead.
    pub why: &'static str,
}

impl fmt::Display for Conflict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} cannot be used with {}: {}",
            self.option, self.with, self.why
        )
    }
}

/// Why `eval`'s values were refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// `--theta` or `--rate` has the wrong number of entries.
    Count {
        option: &'static str,
        given: usize,
        links: usize,
    },
    /// An entry is not a number (or, for angles, not a numeric angle).
    Value {
        option: &'static str,
        index: usize,
        text: String,
    },
    /// A symbol of the file has no `--set NAME=VALUE`.
    MissingSymbol(String),
    /// A parameter dhomega generates for what the file leaves out (`m3`, `g`) has no `--set`.
    MissingParameter(String),
    /// A `--set` that is not `NAME=VALUE`.
    BadSet(String),
    /// `--set` names a symbol the file does not use.
    UnknownSymbol {
        name: String,
        suggestion: Option<String>,
        known: Vec<String>,
    },
    /// The same symbol in two `--set`s.
    DuplicateSet(String),
    /// A `--set` value that is not a number (or, for an angle, not a numeric angle).
    BadValue {
        name: String,
        text: String,
        angle: bool,
    },
    /// An entry came out infinite or NaN: which quantity (`ω₂₂`, `τ`, `M`) and which entry
    /// of it (`y`, `3`, `(2, 3)`).
    Overflow { quantity: String, entry: String },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::Count {
                option,
                given,
                links,
            } => write!(
                f,
                "{option} has {given} values but the mechanism has {links} joints: give one per joint, comma-separated"
            ),
            EvalError::Value {
                option,
                index,
                text,
            } => write!(
                f,
                "{option} value {index} \"{text}\" is not {}",
                if matches!(*option, "--theta" | "--q") {
                    "a number or a numeric angle such as 90, \"pi/2\" or \"0.5rad\""
                } else {
                    "a finite number of magnitude at most 1e100"
                }
            ),
            EvalError::MissingSymbol(name) => write!(
                f,
                "the file's symbol `{name}` has no value: add --set {name}=VALUE"
            ),
            EvalError::MissingParameter(name) => write!(
                f,
                "`{name}`, a parameter the file does not give, has no value: add --set {name}=VALUE"
            ),
            EvalError::BadSet(text) => write!(
                f,
                "invalid --set \"{text}\": expected NAME=VALUE for a symbol of the file"
            ),
            EvalError::UnknownSymbol {
                name,
                suggestion,
                known,
            } => {
                write!(f, "--set {name}: the file has no symbol `{name}`")?;
                match (suggestion, known.is_empty()) {
                    (Some(s), _) => write!(f, "; did you mean `{s}`?"),
                    (None, true) => f.write_str("; it has no symbols at all"),
                    (None, false) => write!(f, "; its symbols are {}", known.join(", ")),
                }
            }
            EvalError::DuplicateSet(name) => {
                write!(f, "--set {name} is given twice: give each symbol one value")
            }
            EvalError::BadValue { name, text, angle } => write!(
                f,
                "--set {name}=\"{text}\": expected {}",
                if *angle {
                    "a numeric angle in the file's unit, such as 90, \"pi/2\" or \"0.5rad\""
                } else {
                    "a finite number"
                }
            ),
            EvalError::Overflow { quantity, entry } => write!(
                f,
                "{quantity} overflows at entry {entry}: the values given are too large for floating point"
            ),
        }
    }
}

/// A malformed file, with what it takes to show the error in place.
#[derive(Debug)]
pub struct LoadFailure {
    pub path: String,
    pub source: Vec<u8>,
    pub error: LoadError,
}

/// A URDF that `import` refused, with its bytes for the excerpt.
#[derive(Debug)]
pub struct UrdfFailure {
    pub path: String,
    pub source: Vec<u8>,
    pub error: crate::urdf::UrdfError,
}

/// Why a `--links` argument was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinksError {
    Syntax(String),
    Empty {
        first: usize,
        last: usize,
    },
    OutOfRange {
        requested: usize,
        links: usize,
    },
    /// `ops --links N` outside 1..=MAX_OPS_LINKS.
    OpsRows {
        requested: usize,
        max: usize,
    },
}

impl fmt::Display for LinksError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinksError::Syntax(s) => write!(
                f,
                "invalid --links \"{s}\": expected a link number or a range such as 2..3, 2.. or ..3"
            ),
            LinksError::Empty { first, last } => {
                write!(f, "invalid --links {first}..{last}: the range is empty")
            }
            LinksError::OpsRows { requested, max } => write!(
                f,
                "invalid --links: row {requested} does not exist, ops prints tables for links 1..{max}"
            ),
            LinksError::OutOfRange { requested, links } => write!(
                f,
                "invalid --links: link {requested} does not exist, the mechanism has links 1..{links}"
            ),
        }
    }
}

impl Error {
    /// 2 for bad input (file or arguments), 1 for I/O and derivation failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Load(_)
            | Error::Urdf(_)
            | Error::Export { .. }
            | Error::Links(_)
            | Error::Eval(_)
            | Error::Draw(_)
            | Error::Conflict(_)
            | Error::Convert(_)
            | Error::Chain(_)
            | Error::Threads(_)
            | Error::Output { .. }
            | Error::TooLarge { .. } => 2,
            Error::Read { .. }
            | Error::Write { .. }
            | Error::Derive(_)
            | Error::Budget { .. }
            | Error::TooMuchOutput { .. }
            | Error::UnknownName(_)
            | Error::Page(_)
            | Error::Internal(_) => 1,
        }
    }

    /// The message for stderr, ending with a newline.
    pub fn render(&self) -> String {
        match self {
            Error::Load(f) => f.error.render(&f.path, &f.source),
            Error::Urdf(f) => f.error.render(&f.path, &f.source),
            Error::Budget { error, help } => format!("error: {error}\n  = help: {help}\n"),
            Error::Export {
                path,
                error: error @ crate::urdf::ExportError::Symbol { .. },
                at,
            } => {
                let help = "give it a number in the file (or in a copy of it for the export)";
                match at.as_deref() {
                    Some((span, source)) => crate::mechanism::render_diagnostic(
                        &error.to_string(),
                        Some(help.to_owned()),
                        Some(span.clone()),
                        path,
                        source,
                    ),
                    None => format!("error: {self}\n  = help: {help}\n"),
                }
            }
            Error::Export {
                error: crate::urdf::ExportError::TooLong { .. },
                ..
            } => format!(
                "error: {self}\n  = help: the check grows as the square of the joints; export a shorter chain\n"
            ),
            Error::TooMuchOutput { help, .. } => format!("error: {self}\n  = help: {help}\n"),
            Error::Convert(_) => format!(
                "error: {self}\n  = help: convert a copy without that [base] or [tool]: the converted file names in a comment the fixed transform to compose it with\n"
            ),
            Error::UnknownName(name) => {
                let names: Vec<&str> = crate::library::SHIPPED.iter().map(|s| s.name).collect();
                let close = names
                    .iter()
                    .map(|n| (strsim::osa_distance(name, n), *n))
                    .filter(|(d, n)| *d <= 2.max(n.len() / 3))
                    .min_by_key(|(d, _)| *d)
                    .map(|(_, n)| n)
                    .or_else(|| {
                        names
                            .iter()
                            .find(|n| n.starts_with(name.as_str()) || name.starts_with(*n))
                            .copied()
                    })
                    .map(|n| format!("did you mean `{n}`? "))
                    .unwrap_or_default();
                format!(
                    "error: {self}\n  = help: {close}shipped mechanisms: {}\n",
                    names.join(", ")
                )
            }
            other => format!("error: {other}\n"),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Load(failure) => write!(f, "{}: {}", failure.path, failure.error),
            Error::Urdf(failure) => write!(f, "{}: {}", failure.path, failure.error),
            Error::Export { path, error, .. } => write!(f, "{path}: {error}"),
            Error::Read { path, error } => write!(f, "cannot read {path}: {}", lower(error)),
            Error::Write { path, error } => write!(f, "cannot write {path}: {}", lower(error)),
            Error::Links(e) => e.fmt(f),
            Error::Derive(e) | Error::Budget { error: e, .. } => e.fmt(f),
            Error::Eval(e) => e.fmt(f),
            Error::Draw(e) => e.fmt(f),
            Error::Page(e) => write!(f, "cannot write the page: {e} (please report this)"),
            Error::Conflict(c) => c.fmt(f),
            Error::Convert(e) => e.fmt(f),
            Error::Chain(why) => write!(f, "chain: {why}"),
            Error::Threads(value) => write!(
                f,
                "DHOMEGA_THREADS is `{}`: expected a number of threads from 1 to {}",
                crate::escape::visible(value),
                crate::par::MAX_THREADS
            ),
            Error::UnknownName(name) => write!(
                f,
                "cannot read {name}: no such file, and no shipped mechanism has that name"
            ),
            Error::TooMuchOutput {
                estimate, limit, ..
            } => write!(
                f,
                "the output would be about {}, past --max-bytes {limit} ({})",
                human(*estimate),
                human(*limit)
            ),
            Error::TooLarge { path } => write!(
                f,
                "cannot read {path}: it is larger than {} MiB, far more than any mechanism file",
                super::MAX_INPUT_BYTES >> 20
            ),
            Error::Output { path, why } if path.is_empty() => f.write_str(why),
            Error::Output { path, why } => write!(f, "cannot write {path}: {why}"),
            Error::Internal(why) => write!(f, "{why} (please report this)"),
        }
    }
}

impl std::error::Error for Error {}

/// A byte count for reading: `977 KiB`, `3.8 GiB`.
fn human(bytes: u64) -> String {
    let units = ["bytes", "KiB", "MiB", "GiB", "TiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < units.len() {
        value /= 1024.0;
        unit += 1;
    }
    match unit {
        0 => format!("{bytes} bytes"),
        _ if value >= 100.0 => format!("{value:.0} {}", units[unit]),
        _ => format!("{value:.1} {}", units[unit]),
    }
}

/// The OS message, without its `(os error N)` tail, starting lowercase.
fn lower(e: &std::io::Error) -> String {
    let text = e.to_string();
    let text = text.split(" (os error").next().unwrap_or(&text).to_owned();
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => text,
    }
}
