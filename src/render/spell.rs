//! How notations spell atoms and angles: vector labels, angles as the file wrote them, the
//! names of user symbols. Every document spells them through here.

use super::{Frame, Vector};
use crate::algebra::{MINUS, Notation, Syntax, greek_name, latex_name};
use crate::mechanism::{AngleUnit, AngleValue, Written};

/// The symbol for ω_ii: `ω₃₃`, `ω₁₂,₁₂`; ASCII `omega_3`; LaTeX `\omega_{3,3}`.
/// In the base frame ω_i: `ω₃`, `omega0_3`, `\omega_{3}`.
pub fn omega_label(i: usize, frame: Frame, notation: Notation) -> String {
    vector_label(Vector::AngularVelocity, i, frame, notation)
}

/// [`omega_label`] of either vector: `ε₃₃`, `epsilon_3`, `\varepsilon_{3,3}` for accelerations.
pub fn vector_label(vector: Vector, i: usize, frame: Frame, notation: Notation) -> String {
    super::Preset::new(notation).vector(vector, i, frame)
}

/// An angle as the file wrote it, in `notation`, with its unit made explicit: `−90°`, `π/2`,
/// `-90 deg`, `3*pi/4`, `-90^{\circ}`, `3\pi /4`, `0.5\,\mathrm{rad}`, `\beta`. It is spelled
/// from the angle's [`Spelling`](crate::mechanism::Spelling), read by the loader's own grammar.
pub fn written_angle(angle: &Written<AngleValue>, unit: AngleUnit, notation: Notation) -> String {
    use crate::mechanism::Spelling;
    if let AngleValue::Symbol(s) = &angle.value {
        return symbol_name(s, notation);
    }
    let bare_number = angle.text.parse::<f64>().is_ok();
    if bare_number && angle.value.is_zero() {
        return "0".to_owned();
    }
    let syntax = notation.syntax();
    let Some(spelling) = crate::mechanism::spell_angle(&angle.text) else {
        // The loader read this text as an angle, so the grammar spells it.
        return angle.text.clone();
    };
    let minus = |negative: bool| match (negative, syntax) {
        (false, _) => String::new(),
        (true, Syntax::Unicode) => MINUS.to_string(),
        (true, _) => "-".to_owned(),
    };
    match spelling {
        Spelling::Symbol(name) => symbol_name(&name, notation),
        Spelling::Number {
            negative,
            digits,
            unit: written,
        } => {
            let unit_text = match (written.unwrap_or(unit), syntax) {
                (AngleUnit::Degree, Syntax::Unicode) => "°",
                (AngleUnit::Degree, Syntax::Ascii) => " deg",
                (AngleUnit::Degree, Syntax::Latex) => "^{\\circ}",
                (AngleUnit::Radian, Syntax::Latex) => "\\,\\mathrm{rad}",
                (AngleUnit::Radian, _) => " rad",
            };
            format!("{}{digits}{unit_text}", minus(negative))
        }
        Spelling::Pi {
            negative,
            coef,
            den,
        } => {
            let coef = coef.unwrap_or_default();
            let pi = match (syntax, coef.is_empty(), den.is_some()) {
                (Syntax::Unicode, ..) => "π",
                (Syntax::Ascii, true, _) => "pi",
                (Syntax::Ascii, false, _) => "*pi",
                (Syntax::Latex, _, true) => "\\pi ",
                (Syntax::Latex, _, false) => "\\pi",
            };
            let den = den.map(|d| format!("/{d}")).unwrap_or_default();
            format!("{}{coef}{pi}{den}", minus(negative))
        }
    }
}

/// A user symbol's name: `β`, `beta`, `\beta`.
pub fn symbol_name(name: &str, notation: Notation) -> String {
    match notation.syntax() {
        Syntax::Unicode => greek_name(name).unwrap_or_else(|| name.to_owned()),
        Syntax::Ascii => name.to_owned(),
        Syntax::Latex => latex_name(name),
    }
}
