//! Entry points shared by the fuzz targets (`fuzz/`) and the fuzz smoke test: each takes
//! arbitrary input and must return without panicking, whatever it is given.

use crate::command::{self, DeriveOptions, Form};
use crate::mechanism;
use crate::render::{Format, Style};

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

/// Loading, deriving and printing in every format, on arbitrary bytes, within a term budget.
pub fn derive_bytes(data: &[u8]) {
    let Ok(mech) = mechanism::load(data) else {
        return;
    };
    if mech.len() > 12 {
        return;
    }
    for format in Format::ALL {
        for compact in [true, false] {
            let options = DeriveOptions {
                format,
                max_terms: 20_000,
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
