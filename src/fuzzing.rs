//! Entry points shared by the fuzz targets (`fuzz/`) and the fuzz smoke test: each takes
//! arbitrary input and must return without panicking, whatever it is given; some also check
//! what the output must satisfy.
//!
//! Every entry point bounds its own work (at most [`MAX_LINKS`] links, [`MAX_TERMS`] terms,
//! [`MAX_BYTES`] of output), so that libFuzzer's per-input time and memory limits
//! (`-timeout`, `-rss_limit_mb`, see fuzz/README.md) catch a real hang or blow-up, not a
//! large but legitimate input.

use crate::codegen::{self, Lang};
use crate::command::{self, DeriveOptions, Form, Quantity};
use crate::derive::Method;
use crate::mechanism::{self, Convention, Mechanism};
use crate::render::{Format, Frame, Style};

/// The most links a fuzzed mechanism may have before the entry points skip it.
pub const MAX_LINKS: usize = 12;
/// The term budget of every fuzzed derivation.
pub const MAX_TERMS: usize = 20_000;
/// The output budget of every fuzzed derivation.
pub const MAX_BYTES: u64 = 4 << 20;

/// The mechanism loader on arbitrary bytes.
pub fn load_bytes(data: &[u8]) {
    if let Err(e) = mechanism::load(data) {
        // Rendering the error must not panic either (spans into arbitrary bytes).
        let _ = e.render("fuzz.toml", data);
    }
}

/// The angle parser on arbitrary text, in both units.
pub fn angle_text(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = mechanism::parse_angle(text, mechanism::AngleUnit::Degree);
        let _ = mechanism::parse_angle(text, mechanism::AngleUnit::Radian);
    }
}

fn small_mechanism(data: &[u8]) -> Option<Mechanism> {
    mechanism::load(data).ok().filter(|m| m.len() <= MAX_LINKS)
}

/// Loading, deriving and printing in every format, on arbitrary bytes, within a term budget.
pub fn derive_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    for format in Format::ALL {
        for compact in [true, false] {
            let options = DeriveOptions {
                format,
                max_terms: MAX_TERMS,
                max_bytes: MAX_BYTES,
                style: Style {
                    compact,
                    ..Style::default()
                },
                ..DeriveOptions::default()
            };
            let _ = command::derive(&mech, &options);
        }
    }
    let nested = DeriveOptions {
        form: Form::Nested,
        ..DeriveOptions::default()
    };
    let _ = command::derive(&mech, &nested);
}

/// Every quantity, form, frame and method that `DeriveOptions::check` accepts, in every
/// format: none may panic, and a refused combination must be refused by the check alone.
pub fn every_quantity(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    // The first byte picks the links, so `--links` is fuzzed too.
    let links = data.first().map(|b| {
        let last = 1 + usize::from(*b) % mech.len();
        format!("{}..{last}", 1 + usize::from(*b / 16) % last)
    });
    for quantity in Quantity::ALL {
        for form in Form::ALL {
            for frame in [Frame::Link, Frame::Base] {
                for method in Method::ALL {
                    for format in Format::ALL {
                        let options = DeriveOptions {
                            quantity,
                            form,
                            format,
                            frame,
                            method,
                            links: links.clone(),
                            max_terms: MAX_TERMS,
                            max_bytes: MAX_BYTES,
                            style: Style::default(),
                        };
                        if options.check().is_err() {
                            continue;
                        }
                        if let Err(e) = command::derive(&mech, &options) {
                            assert!(
                                !matches!(e, command::Error::Conflict(_)),
                                "a combination the check accepts was refused later: {e}"
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Generated code in all four languages, closed and nested, and the energy: none may panic,
/// and the code must be well formed: brackets balance, C has exactly one block comment, and
/// no identifier is declared twice in one function.
pub fn codegen_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    let n = mech.len();
    for lang in Lang::ALL {
        for form in [codegen::Form::Closed, codegen::Form::Nested] {
            if let Ok(code) = codegen::generate(&mech, lang, form, 1..=n, MAX_TERMS) {
                well_formed(&code, lang);
            }
        }
        if let Ok(code) = codegen::generate_energy(&mech, lang, MAX_TERMS) {
            well_formed(&code, lang);
        }
    }
}

/// The checks of [`codegen_bytes`]; panics on a malformed function.
fn well_formed(code: &str, lang: Lang) {
    let comment = match lang {
        Lang::C => "*",
        Lang::Python => "#",
        Lang::Rust => "//",
        Lang::Matlab => "%",
    };
    let mut declared = std::collections::BTreeSet::new();
    let mut depth = 0i64;
    for line in code.lines() {
        let body = line.trim_start();
        // Comment lines hold the mechanism's name, whose brackets need not balance.
        if body.starts_with(comment) || body.starts_with("/*") {
            continue;
        }
        for c in body.chars() {
            match c {
                '(' | '[' | '{' => depth += 1,
                ')' | ']' | '}' => depth -= 1,
                _ => {}
            }
            assert!(
                depth >= 0,
                "{lang:?}: a bracket closes too early in {line:?}"
            );
        }
        let declaration = match lang {
            Lang::C => body.strip_prefix("const double "),
            Lang::Rust => body.strip_prefix("let "),
            _ => None,
        };
        if let Some(rest) = declaration {
            let name = rest.trim_start_matches("mut ");
            let name = name.split([' ', '=']).next().unwrap_or("");
            assert!(
                declared.insert(name.to_owned()),
                "{lang:?}: `{name}` is declared twice"
            );
        }
    }
    assert_eq!(depth, 0, "{lang:?}: brackets do not balance");
    if lang == Lang::C {
        assert_eq!(code.matches("/*").count(), 1, "C: a comment opens twice");
        assert_eq!(code.matches("*/").count(), 1, "C: a comment closes twice");
    }
}

/// `convert` both ways: none may panic, and what it returns must load and be checked.
pub fn convert_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    for to in [Convention::Standard, Convention::Modified] {
        if let Ok(converted) = command::convert(&mech, to, MAX_TERMS) {
            let reloaded = mechanism::load(converted.toml.as_bytes())
                .expect("a converted table loads again (convert checked it)");
            assert_eq!(reloaded.convention(), to);
            assert_eq!(reloaded.len(), mech.len());
        }
    }
}

/// `eval` on a mechanism (the bytes before the first NUL) with arguments taken from the
/// bytes after it: `--theta`, `--rate` and `--set` lines. None may panic, and every number
/// it prints must be finite.
pub fn eval_bytes(data: &[u8]) {
    let (file, args) = match data.iter().position(|b| *b == 0) {
        Some(at) => (&data[..at], &data[at + 1..]),
        None => (data, &[][..]),
    };
    let Ok(mech) = mechanism::load(file) else {
        return;
    };
    let args = String::from_utf8_lossy(args);
    let mut lines = args.lines();
    let zeros = vec!["0"; mech.len()].join(",");
    let options = command::EvalOptions {
        theta: lines.next().map_or(zeros.clone(), str::to_owned),
        rate: lines.next().map_or(zeros, str::to_owned),
        set: lines.map(str::to_owned).collect(),
    };
    if let Ok(text) = command::eval(&mech, &options) {
        assert!(
            !text.contains("inf") && !text.contains("NaN"),
            "eval printed a non-finite value:\n{text}"
        );
    }
}

/// The `-o` writer: arbitrary bytes written to a file whose name comes from the input, in a
/// fresh folder. Afterwards the folder holds exactly that file with exactly those bytes, or
/// nothing (a name the file system refuses), never a temporary file.
#[cfg(feature = "cli")]
pub fn output_bytes(data: &[u8]) {
    let (name, contents) = match data.iter().position(|b| *b == b'\n') {
        Some(at) => (&data[..at], &data[at + 1..]),
        None => (&b"out"[..], data),
    };
    let name: String = String::from_utf8_lossy(name)
        .chars()
        .filter(|c| *c != '/' && *c != '\0')
        .take(100)
        .collect();
    if name.is_empty() || name == "." || name == ".." {
        return;
    }
    let Ok(dir) = tempfile::tempdir() else {
        return;
    };
    let path = dir.path().join(&name);
    let Some(path_text) = path.to_str() else {
        return;
    };
    let written = command::output::write_atomically_with(path_text, |w| {
        std::io::Write::write_all(w, contents)
    });
    let entries: Vec<_> = std::fs::read_dir(dir.path())
        .map(|d| d.filter_map(Result::ok).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    match written {
        Ok(()) => {
            assert_eq!(entries.len(), 1, "{entries:?}");
            assert_eq!(std::fs::read(&path).ok().as_deref(), Some(contents));
        }
        Err(_) => assert!(entries.is_empty(), "a failed write left {entries:?}"),
    }
}
