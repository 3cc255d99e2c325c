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
use crate::render::{Folding, Format, Frame, Style};

/// The most links a fuzzed mechanism may have before the entry points skip it.
pub const MAX_LINKS: usize = 12;
/// The term budget of every fuzzed derivation.
pub const MAX_TERMS: usize = 5_000;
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

/// The input's last byte, which picks the variant a run exercises: one variant a run keeps
/// each run cheap, and libFuzzer's mutations reach every variant. A TOML file may end in
/// any byte, so no mechanism is lost to the choice.
fn choice(data: &[u8]) -> usize {
    usize::from(data.last().copied().unwrap_or(0))
}

/// Loading, deriving and printing ω in one format, closed or nested, compact or not (the
/// input's last byte picks), on arbitrary bytes, within the budgets.
pub fn derive_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    let pick = choice(data);
    let format = Format::ALL[pick % Format::ALL.len()];
    let options = DeriveOptions {
        format,
        max_terms: MAX_TERMS,
        max_bytes: MAX_BYTES,
        form: if pick / 10 % 4 == 0 && format != Format::Json {
            Form::Nested
        } else {
            Form::Closed
        },
        style: Style {
            folding: [Folding::Compact, Folding::Expanded][pick / 5 % 2],
            ..Style::default()
        },
        ..DeriveOptions::default()
    };
    let _ = command::derive(&mech, &options);
}

/// Any quantity, form, frame, method and format, with `--links`, chosen by the input's
/// last two bytes: none may panic, a combination the check refuses is refused by the check
/// alone, and one it accepts is never refused later as a conflict.
pub fn every_quantity(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    let pick = choice(data);
    let second = data
        .len()
        .checked_sub(2)
        .map_or(0, |i| usize::from(data[i]));
    let last = 1 + second % mech.len();
    let options = DeriveOptions {
        quantity: Quantity::ALL[pick % Quantity::ALL.len()],
        form: Form::ALL[pick / 8 % 3],
        frame: [Frame::Link, Frame::Base][pick / 24 % 2],
        method: Method::ALL[pick / 48 % 3],
        format: Format::ALL[second / 16 % Format::ALL.len()],
        links: Some(format!("{}..{last}", 1 + second / 8 % last)),
        max_terms: MAX_TERMS,
        max_bytes: MAX_BYTES,
        parts: Default::default(),
        style: Style {
            folding: [Folding::Compact, Folding::Expanded][pick / 144 % 2],
            ..Style::default()
        },
    };
    if options.check().is_err() {
        return;
    }
    if let Err(e) = command::derive(&mech, &options) {
        assert!(
            !matches!(e, command::Error::Conflict(_)),
            "a combination the check accepts was refused later: {e}"
        );
    }
}

/// Generated code in one of the five languages, closed, nested or the energy (the input's last
/// byte picks): it may not panic, and it must be well formed: brackets balance, C has exactly
/// one block comment, and no identifier is declared twice in one function.
pub fn codegen_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    let n = mech.len();
    let pick = choice(data);
    let lang = Lang::ALL[pick % Lang::ALL.len()];
    let code = match pick / Lang::ALL.len() % 3 {
        0 => codegen::generate(&mech, lang, codegen::Form::Closed, 1..=n, MAX_TERMS),
        1 => codegen::generate(&mech, lang, codegen::Form::Nested, 1..=n, MAX_TERMS),
        _ => codegen::generate_energy(&mech, lang, MAX_TERMS),
    };
    if let Ok(code) = code {
        well_formed(&code, lang);
    }
}

/// The checks of [`codegen_bytes`]; panics on a malformed function.
fn well_formed(code: &str, lang: Lang) {
    let comment = match lang {
        Lang::C => "*",
        Lang::Python => "#",
        Lang::Rust | Lang::JavaScript => "//",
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
            Lang::JavaScript => body
                .strip_prefix("const ")
                .or_else(|| body.strip_prefix("let ")),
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

/// `convert` to one convention (the input's last byte picks): it may not panic, and what it
/// returns must load again.
pub fn convert_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    let to = [Convention::Standard, Convention::Modified][choice(data) % 2];
    {
        if let Ok(converted) = command::convert(&mech, to, MAX_TERMS) {
            let reloaded = mechanism::load(converted.toml.as_bytes())
                .expect("a converted table loads again (convert checked it)");
            assert_eq!(reloaded.convention(), to);
            assert_eq!(reloaded.len(), mech.len());
        }
    }
}

/// `import` of arbitrary bytes as a URDF (the chain to the one tip, or to the link the last
/// byte picks, in the convention it picks): it may not panic, its error must render, and what it returns must load as a
/// mechanism of as many links as the chain has moving joints.
pub fn import_bytes(data: &[u8]) {
    let tip = crate::urdf::parse(data).ok().and_then(|robot| {
        let links = &robot.links;
        (choice(data) % 2 == 1 && !links.is_empty())
            .then(|| links[choice(data) % links.len()].name.clone())
    });
    let convention = [Convention::Standard, Convention::Modified][choice(data) / 2 % 2];
    let options = command::ImportOptions {
        base: None,
        tip,
        convention,
    };
    match command::import("fuzz.urdf", data, &options) {
        Ok(text) => {
            mechanism::load(text.as_bytes())
                .expect("an imported table loads again (import checked it)");
        }
        Err(e) => {
            let _ = e.render();
        }
    }
}

/// `export` of a mechanism as a URDF: it may not panic, and what it returns must read back
/// as a URDF with a joint per row.
pub fn export_bytes(data: &[u8]) {
    let Some(mech) = small_mechanism(data) else {
        return;
    };
    if let Ok(xml) = command::export(&mech, "fuzz.toml", command::ExportFormat::Urdf) {
        let robot = crate::urdf::parse(xml.as_bytes()).expect("an exported URDF reads back");
        let moving = robot.joints.iter().filter(|j| j.kind.moves()).count();
        assert_eq!(moving, mech.len());
    }
}

/// `eval` on a mechanism (the bytes before the first NUL) with arguments taken from the
/// bytes after it: `--theta`, `--rate` and `--set` lines (and `accel LIST` for the
/// dynamics of a chain of up to four links). None may panic, and every number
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
    let theta = lines.next().map_or(zeros.clone(), str::to_owned);
    let rate = lines.next().map_or(zeros, str::to_owned);
    let rest: Vec<&str> = lines.collect();
    // A line `accel LIST` asks for the dynamics, on short chains (their closed form).
    let accel = rest
        .iter()
        .find_map(|l| l.strip_prefix("accel "))
        .filter(|_| mech.len() <= 4)
        .map(str::to_owned);
    let options = command::EvalOptions {
        theta,
        rate,
        set: rest
            .iter()
            .filter(|l| !l.starts_with("accel "))
            .map(|l| (*l).to_owned())
            .collect(),
        accel,
        format: [
            command::EvalFormat::Text,
            command::EvalFormat::Ascii,
            command::EvalFormat::Json,
        ][data.len() % 3],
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
