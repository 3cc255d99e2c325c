//! The commands behind the CLI, one file each; what they share: reading a mechanism and `--links`.
//!
//! Every command reads its whole input and does all of its work before anything is written, so
//! an error never leaves half an answer behind. [`output`] writes the result (`-o FILE`
//! atomically); it is the only part that needs the `cli` feature's crates.

mod chain;
mod codegen;
mod convert;
mod derive;
mod draw;
mod error;
mod eval;
mod export;
mod import;
mod mechanisms;
mod ops;
#[cfg(feature = "cli")]
pub mod output;
mod page;
mod verify;

use std::io::Read;
use std::ops::RangeInclusive;
use std::path::Path;

use crate::mechanism::{self, Mechanism};

pub use chain::{chain, chain_toml};
pub use codegen::{CodegenOptions, CodegenQuantity, codegen};
pub use convert::convert;
pub use derive::{
    DEFAULT_MAX_BYTES, DeriveOptions, Form, Output, Part, Parts, Quantity, Size, Stats,
    UnknownPart, derive, derive_output,
};
pub use draw::{DrawFormat, DrawOptions, draw};
pub use error::{Conflict, Error, EvalError, LinksError, LoadFailure, UrdfFailure};
pub use eval::{EvalFormat, EvalOptions, eval};
pub use export::{EXPORT_CHECKS, ExportFormat, export, export_from};
pub use import::{IMPORT_CHECKS, IMPORT_SEED, ImportOptions, import, verify_import};
pub use mechanisms::{list_mechanisms, show};
pub use ops::{MAX_OPS_LINKS, ops, ops_dynamics};
pub use page::page;
pub use verify::{verify, verify_dynamics};

/// The largest mechanism file read, in bytes: a 100 000-link table with every key fits in a
/// fraction of it, and `/dev/zero` or an endless pipe stops here instead of filling memory.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// The bytes of `path`, or of standard input for `-`, at most [`MAX_INPUT_BYTES`].
pub fn read_input(path: &str) -> Result<Vec<u8>, Error> {
    let read_error = |error| Error::Read {
        path: path.to_owned(),
        error,
    };
    let mut bytes = Vec::new();
    let limit = MAX_INPUT_BYTES + 1;
    if path == "-" {
        std::io::stdin()
            .lock()
            .take(limit)
            .read_to_end(&mut bytes)
            .map_err(read_error)?;
    } else {
        if Path::new(path).is_dir() {
            return Err(read_error(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "it is a directory, expected a mechanism file",
            )));
        }
        std::fs::File::open(path)
            .and_then(|f| f.take(limit).read_to_end(&mut bytes))
            .map_err(read_error)?;
    }
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::TooLarge {
            path: shown(path).to_owned(),
        });
    }
    Ok(bytes)
}

/// Loads `text` as the mechanism shown as `shown` in error messages.
fn load_shown(shown: String, bytes: Vec<u8>) -> Result<Mechanism, Error> {
    mechanism::load(&bytes).map_err(|error| {
        Error::Load(Box::new(LoadFailure {
            path: shown,
            source: bytes,
            error,
        }))
    })
}

/// Reads and validates a mechanism file (`-` for standard input), or a shipped mechanism
/// by name (`puma560`); a path that exists always wins over a name.
pub fn load_mechanism(path: &str) -> Result<Mechanism, Error> {
    load_mechanism_and_source(path).map(|(mech, _)| mech)
}

/// [`load_mechanism`], and the text it was read from (for errors found after loading).
pub fn load_mechanism_and_source(path: &str) -> Result<(Mechanism, Vec<u8>), Error> {
    if path != "-" && !Path::new(path).exists() {
        if let Some(shipped) = crate::library::find(path) {
            let bytes = shipped.text.as_bytes().to_vec();
            return Ok((
                load_shown(format!("{path} (shipped)"), bytes.clone())?,
                bytes,
            ));
        }
        if !path.contains(['/', '.']) {
            return Err(Error::UnknownName(path.to_owned()));
        }
    }
    let bytes = read_input(path)?;
    Ok((load_shown(shown(path).to_owned(), bytes.clone())?, bytes))
}

/// How messages name an input: its path, or `<stdin>` for `-`.
pub fn shown(path: &str) -> &str {
    if path == "-" { "<stdin>" } else { path }
}

/// Parses `--links`: `3`, `2..3`, `2..=3`, `2..`, `..3` (inclusive, 1-based).
pub fn parse_links(spec: &str, links: usize) -> Result<RangeInclusive<usize>, LinksError> {
    let syntax = || LinksError::Syntax(spec.to_owned());
    let number = |s: &str| s.trim().parse::<usize>().map_err(|_| syntax());
    let spec_t = spec.trim();
    let (first, last) = match spec_t.split_once("..") {
        None => {
            let n = number(spec_t)?;
            (n, n)
        }
        Some((a, b)) => {
            let b = b.strip_prefix('=').unwrap_or(b);
            let first = if a.trim().is_empty() { 1 } else { number(a)? };
            let last = if b.trim().is_empty() {
                links
            } else {
                number(b)?
            };
            (first, last)
        }
    };
    for requested in [first, last] {
        if requested == 0 || requested > links {
            return Err(LinksError::OutOfRange { requested, links });
        }
    }
    if first > last {
        return Err(LinksError::Empty { first, last });
    }
    Ok(first..=last)
}

/// A derivation's error; when it is the term budget, with `help`: what this command offers.
fn budget(help: &'static str) -> impl Fn(crate::derive::DeriveError) -> Error {
    move |error| match error {
        e @ (crate::derive::DeriveError::TooManyTerms { .. }
        | crate::derive::DeriveError::ProgramTooLarge { .. }) => Error::Budget { error: e, help },
        other => Error::Derive(other),
    }
}

/// What to do about a closed form of ω_ii past the budget.
const NESTED_OR_MORE: &str =
    "use --form nested, whose size grows only linearly with the links, or raise --max-terms";

/// The links `--links` selects, or all of them.
fn selected_links(spec: Option<&str>, mech: &Mechanism) -> Result<RangeInclusive<usize>, Error> {
    match spec {
        Some(spec) => parse_links(spec, mech.len()).map_err(Error::Links),
        None => Ok(1..=mech.len()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_accepts_numbers_and_inclusive_ranges() {
        assert_eq!(parse_links("2..3", 6), Ok(2..=3));
        assert_eq!(parse_links("2..=3", 6), Ok(2..=3));
        assert_eq!(parse_links("4", 6), Ok(4..=4));
        assert_eq!(parse_links("5..", 6), Ok(5..=6));
        assert_eq!(parse_links("..2", 6), Ok(1..=2));
        assert_eq!(
            parse_links("0..2", 6),
            Err(LinksError::OutOfRange {
                requested: 0,
                links: 6
            })
        );
        assert_eq!(
            parse_links("3..9", 6),
            Err(LinksError::OutOfRange {
                requested: 9,
                links: 6
            })
        );
        assert_eq!(
            parse_links("3..2", 6),
            Err(LinksError::Empty { first: 3, last: 2 })
        );
        assert_eq!(
            parse_links("a..b", 6),
            Err(LinksError::Syntax("a..b".into()))
        );
        assert_eq!(parse_links("", 6), Err(LinksError::Syntax("".into())));
    }
}
