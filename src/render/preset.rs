//! The printer's presets: how each syntax (Unicode text, ASCII, LaTeX) spells the symbols that
//! every document shares, so that a document says *what* it prints and never patches text.

use super::{Frame, Vector};
use crate::algebra::{MINUS, Notation, Syntax, subscript};

/// One notation's spelling of shared symbols; documents ask it instead of matching on syntax.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Preset {
    notation: Notation,
}

impl Preset {
    pub fn new(notation: Notation) -> Preset {
        Preset { notation }
    }

    pub fn notation(self) -> Notation {
        self.notation
    }

    pub fn syntax(self) -> Syntax {
        self.notation.syntax()
    }

    /// The minus sign of running text and formulas: `−` in Unicode, `-` elsewhere.
    pub fn minus(self) -> char {
        match self.syntax() {
            Syntax::Unicode => MINUS,
            Syntax::Ascii | Syntax::Latex => '-',
        }
    }

    /// Link i's vector: `ω₃₃`, `omega_3`, `\omega_{3,3}` (ε for accelerations; ω₃ and
    /// `omega0_3` in the base frame).
    pub fn vector(self, vector: Vector, i: usize, frame: Frame) -> String {
        let sub = subscript(i as u32);
        let (unicode, ascii, latex) = match vector {
            Vector::AngularVelocity => ("ω", "omega", "\\omega"),
            Vector::AngularAcceleration => ("ε", "epsilon", "\\varepsilon"),
        };
        match (frame, self.syntax()) {
            (Frame::Link, Syntax::Ascii) => format!("{ascii}_{i}"),
            (Frame::Link, Syntax::Unicode) if i < 10 => format!("{unicode}{sub}{sub}"),
            (Frame::Link, Syntax::Unicode) => format!("{unicode}{sub},{sub}"),
            (Frame::Link, Syntax::Latex) => format!("{latex}_{{{i},{i}}}"),
            (Frame::Base, Syntax::Ascii) => format!("{ascii}0_{i}"),
            (Frame::Base, Syntax::Unicode) => format!("{unicode}{sub}"),
            (Frame::Base, Syntax::Latex) => format!("{latex}_{{{i}}}"),
        }
    }

    /// Link i's angular Jacobian: `J₃`, `J_3`, `J_{3}`; in the base frame `J⁰₃`, `J0_3`,
    /// `J^{0}_{3}`.
    pub fn jacobian(self, i: usize, frame: Frame) -> String {
        let base = frame == Frame::Base;
        match self.syntax() {
            Syntax::Unicode => format!("J{}{}", if base { "⁰" } else { "" }, subscript(i as u32)),
            Syntax::Ascii => format!("J{}_{i}", if base { "0" } else { "" }),
            Syntax::Latex => format!("J{}_{{{i}}}", if base { "^{0}" } else { "" }),
        }
    }

    /// What a Jacobian is, for a document's first line: `ω_ii = J_i Θ̇ in link frame i`.
    pub fn jacobian_relation(self, frame: Frame) -> &'static str {
        match (self.syntax(), frame) {
            (Syntax::Ascii, Frame::Link) => "omega_i = J_i dtheta in link frame i",
            (Syntax::Ascii, Frame::Base) => "omega0_i = J0_i dtheta in the base frame",
            (_, Frame::Link) => "ω_ii = J_i Θ̇ in link frame i",
            (_, Frame::Base) => "ω_i = J⁰_i Θ̇ in the base frame",
        }
    }

    /// Entry (j, k) of the mass matrix: `M₂₃`, `M₁₂,₃`, `M2_3`, `M_{2,3}`.
    pub fn mass_entry(self, j: usize, k: usize) -> String {
        match self.syntax() {
            Syntax::Unicode if j < 10 && k < 10 => {
                format!("M{}{}", subscript(j as u32), subscript(k as u32))
            }
            Syntax::Unicode => format!("M{},{}", subscript(j as u32), subscript(k as u32)),
            Syntax::Ascii => format!("M{j}_{k}"),
            Syntax::Latex => format!("M_{{{j},{k}}}"),
        }
    }

    /// The rotational kinetic energy as a text document states it.
    pub fn energy_formula(self) -> &'static str {
        match self.syntax() {
            Syntax::Ascii => {
                "T_rot = 1/2 sum_i omega_ii^T I_i omega_ii = 1/2 sum_jk M_jk dtheta_j dtheta_k"
            }
            _ => "T_rot = ½ Σᵢ ω_iiᵀ I_i ω_ii = ½ Σⱼₖ Mⱼₖ Θ̇ⱼ Θ̇ₖ",
        }
    }
}

/// Writes the legend of a text document: `where ` before the first line, six spaces before
/// the others.
pub fn write_legend(out: &mut impl std::fmt::Write, lines: &[String]) -> std::fmt::Result {
    for (n, line) in lines.iter().enumerate() {
        let lead = if n == 0 { "where " } else { "      " };
        writeln!(out, "{lead}{line}")?;
    }
    Ok(())
}

/// Writes the legend of a Markdown document, one item per line.
pub fn write_markdown_legend(out: &mut impl std::fmt::Write, lines: &[String]) -> std::fmt::Result {
    for line in lines {
        writeln!(out, "- {line}")?;
    }
    Ok(())
}
