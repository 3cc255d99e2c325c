//! The printer's presets: how each syntax (Unicode text, ASCII, LaTeX) spells the symbols that
//! every document shares (signs, indices, Greek letters, rates, atoms, angles as the file wrote
//! them, math wrapping), so that a document says *what* it prints and never patches text.

use super::{Frame, Vector};
use crate::algebra::{MINUS, Notation, Syntax, greek_name, latex_name, subscript};
use crate::mechanism::{AngleUnit, AngleValue, Spelling, Written};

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

    /// The product of two names in a sum: `*` in ASCII, a space elsewhere.
    pub fn times(self) -> &'static str {
        match self.syntax() {
            Syntax::Ascii => "*",
            Syntax::Unicode | Syntax::Latex => " ",
        }
    }

    /// The equals sign of a displayed equation: aligned (`&=`) in LaTeX.
    pub fn equals(self) -> &'static str {
        match self.syntax() {
            Syntax::Latex => " &= ",
            Syntax::Unicode | Syntax::Ascii => " = ",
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

    /// What a Jacobian is, for a document's first line: `[v_ii; ω_ii] = J_i q̇ in link frame i`.
    pub fn jacobian_relation(self, frame: Frame) -> &'static str {
        match (self.syntax(), frame) {
            (Syntax::Ascii, Frame::Link) => {
                "[v_i; omega_i] = J_i dtheta in link frame i, rows 1-3 the velocity of the origin O_i and 4-6 omega"
            }
            (Syntax::Ascii, Frame::Base) => {
                "[v0_i; omega0_i] = J0_i dtheta in the base frame, rows 1-3 the velocity of the origin O_i and 4-6 omega"
            }
            (_, Frame::Link) => {
                "[v_ii; ω_ii] = J_i q̇ in link frame i, rows 1–3 the velocity of the origin O_i and 4–6 ω"
            }
            (_, Frame::Base) => {
                "[v_i; ω_i] = J⁰_i q̇ in the base frame, rows 1–3 the velocity of the origin O_i and 4–6 ω"
            }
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

    /// An index written after a letter: `₃`, `3`, `_{3}`.
    pub fn index(self, j: usize) -> String {
        match self.syntax() {
            Syntax::Unicode => subscript(j as u32),
            Syntax::Ascii => j.to_string(),
            Syntax::Latex => format!("_{{{j}}}"),
        }
    }

    /// The running index j after a letter: `ⱼ`, `j`, `_j`.
    pub fn index_j(self) -> &'static str {
        match self.syntax() {
            Syntax::Unicode => "ⱼ",
            Syntax::Ascii => "j",
            Syntax::Latex => "_j",
        }
    }

    /// The index j inside an atom's subscript (`s_j`): `ⱼ`, `j`, `j`.
    fn atom_j(self) -> &'static str {
        match self.syntax() {
            Syntax::Latex => "j",
            _ => self.index_j(),
        }
    }

    /// A Greek letter by its name (`theta`, `alpha`): `θ`, `theta`, `\theta`.
    pub fn greek(self, name: &str) -> String {
        match self.syntax() {
            Syntax::Unicode => greek_name(name).unwrap_or_else(|| name.to_owned()),
            Syntax::Ascii => name.to_owned(),
            Syntax::Latex => format!("\\{name}"),
        }
    }

    /// Joint j's angle: `θ₃`, `theta3`, `\theta_{3}`.
    pub fn theta(self, j: usize) -> String {
        format!("{}{}", self.greek("theta"), self.index(j))
    }

    /// Row j's twist: `α₃`, `alpha3`, `\alpha_{3}`.
    pub fn alpha(self, j: usize) -> String {
        format!("{}{}", self.greek("alpha"), self.index(j))
    }

    /// Joint j's variable: `q₃`, `q3`, `q_{3}`.
    pub fn q(self, j: usize) -> String {
        format!("q{}", self.index(j))
    }

    /// The rate letter: `Θ̇`/`q̇`, `dtheta`, `\dot{\Theta}`/`\dot{q}`.
    fn rate_letter(self) -> &'static str {
        match (self.syntax(), self.notation.is_q()) {
            (Syntax::Unicode, false) => "Θ̇",
            (Syntax::Unicode, true) => "q̇",
            (Syntax::Ascii, _) => "dtheta",
            (Syntax::Latex, false) => "\\dot{\\Theta}",
            (Syntax::Latex, true) => "\\dot{q}",
        }
    }

    /// Joint j's rate: `Θ̇₃`, `dtheta3`, `\dot{\Theta}_{3}`.
    pub fn rate(self, j: usize) -> String {
        format!("{}{}", self.rate_letter(), self.index(j))
    }

    /// What the rates are: `Θ̇ⱼ = dθⱼ/dt`, `dthetaj = d(thetaj)/dt`, …
    pub fn rate_definition(self) -> String {
        let j = self.index_j();
        match (self.syntax(), self.notation.is_q()) {
            (Syntax::Ascii, _) => format!("dtheta{j} = d(theta{j})/dt"),
            (_, false) => format!("{}{j} = d{}{j}/dt", self.rate_letter(), self.greek("theta")),
            (_, true) => format!("{}{j} = dq{j}/dt", self.rate_letter()),
        }
    }

    /// What the accelerations are: `Θ̈ⱼ = d²θⱼ/dt², the joint accelerations`.
    pub fn acceleration_definition(self) -> String {
        let what = "the joint accelerations";
        match (self.syntax(), self.notation.is_q()) {
            (Syntax::Unicode, false) => format!("Θ̈ⱼ = d²θⱼ/dt², {what}"),
            (Syntax::Unicode, true) => format!("q̈ⱼ = d²qⱼ/dt², {what}"),
            (Syntax::Ascii, _) => format!("ddthetaj = d2(thetaj)/dt2, {what}"),
            (Syntax::Latex, false) => {
                format!(
                    "{}, {what}",
                    self.math("\\ddot{\\Theta}_j = d^2\\theta_j/dt^2")
                )
            }
            (Syntax::Latex, true) => format!("{}, {what}", self.math("\\ddot{q}_j = d^2q_j/dt^2")),
        }
    }

    /// The sine or cosine atom of `arg`: `s₃`/`S₃`, `s3`, `s_{3}`.
    pub fn trig_atom(self, sin: bool, arg: &str) -> String {
        let letter = match (sin, self.notation.is_q()) {
            (true, false) => "s",
            (false, false) => "c",
            (true, true) => "S",
            (false, true) => "C",
        };
        match self.syntax() {
            Syntax::Latex => format!("{letter}_{{{arg}}}"),
            _ => format!("{letter}{arg}"),
        }
    }

    /// The function applied to `arg`: `sin θ₃`, `sin(theta3)`, `\sin \theta_{3}`.
    pub fn trig_of(self, sin: bool, arg: &str) -> String {
        let name = if sin { "sin" } else { "cos" };
        match self.syntax() {
            Syntax::Unicode => format!("{name} {arg}"),
            Syntax::Ascii => format!("{name}({arg})"),
            Syntax::Latex => format!("\\{name} {arg}"),
        }
    }

    /// The function applied to a parenthesised `arg`: `sin(θ₂ + θ₃)`, `\sin(…)`.
    pub fn trig_call(self, sin: bool, arg: &str) -> String {
        let name = if sin { "sin" } else { "cos" };
        match self.syntax() {
            Syntax::Latex => format!("\\{name}({arg})"),
            _ => format!("{name}({arg})"),
        }
    }

    /// `s₃ = sin θ₃, c₃ = cos θ₃` for an atom argument `arg` (as in the atom) and an angle.
    pub fn trig_pair(self, arg: &str, angle: &str) -> String {
        format!(
            "{}, {}",
            self.math(&format!(
                "{} = {}",
                self.trig_atom(true, arg),
                self.trig_of(true, angle)
            )),
            self.math(&format!(
                "{} = {}",
                self.trig_atom(false, arg),
                self.trig_of(false, angle)
            ))
        )
    }

    /// The legend's first line: the joint atoms and the rates (ASCII has no atoms: it
    /// writes `sin(theta2)` itself).
    pub fn joint_atoms(self) -> String {
        if self.syntax() == Syntax::Ascii {
            return format!("{}, the joint rates", self.rate_definition());
        }
        let theta_j = format!("{}{}", self.greek("theta"), self.index_j());
        format!(
            "{}, {}",
            self.trig_pair(self.atom_j(), &theta_j),
            self.math(&self.rate_definition())
        )
    }

    /// Modified tables' twist index, row j's against Craig's: (`αⱼ`, `αⱼ₋₁`).
    pub fn craig_twist(self) -> (String, String) {
        match self.syntax() {
            Syntax::Unicode => ("αⱼ".to_owned(), "αⱼ₋₁".to_owned()),
            Syntax::Ascii => ("alphaj".to_owned(), "alpha(j-1)".to_owned()),
            Syntax::Latex => ("\\alpha_j".to_owned(), "\\alpha_{j-1}".to_owned()),
        }
    }

    /// The argument of row j's twist atoms: `α₃`, `alpha3`, `\alpha_{3}`.
    pub fn twist_arg(self, j: usize) -> String {
        match self.syntax() {
            Syntax::Ascii => format!("alpha{j}"),
            _ => self.alpha(j),
        }
    }

    /// Inline math in running text: `$…$` in LaTeX, the text itself elsewhere.
    pub fn math(self, s: &str) -> String {
        match self.syntax() {
            Syntax::Latex => format!("${s}$"),
            _ => s.to_owned(),
        }
    }

    /// A user symbol's name: `β`, `beta`, `\beta`.
    pub fn symbol(self, name: &str) -> String {
        match self.syntax() {
            Syntax::Unicode => greek_name(name).unwrap_or_else(|| name.to_owned()),
            Syntax::Ascii => name.to_owned(),
            Syntax::Latex => latex_name(name),
        }
    }

    /// An angle as the file wrote it, with its unit made explicit: `−90°`, `π/2`, `-90 deg`,
    /// `3*pi/4`, `-90^{\circ}`, `3\pi /4`, `0.5\,\mathrm{rad}`, `\beta`. It is spelled from the
    /// angle's [`Spelling`], read by the loader's own grammar.
    pub fn angle(self, angle: &Written<AngleValue>, unit: AngleUnit) -> String {
        if let AngleValue::Symbol(s) = &angle.value {
            return self.symbol(s);
        }
        let bare_number = angle.text.parse::<f64>().is_ok();
        if bare_number && angle.value.is_zero() {
            return "0".to_owned();
        }
        let Some(spelling) = crate::mechanism::spell_angle(&angle.text) else {
            // The loader read this text as an angle, so the grammar spells it.
            return angle.text.clone();
        };
        let sign = |negative: bool| {
            if negative {
                self.minus().to_string()
            } else {
                String::new()
            }
        };
        let syntax = self.syntax();
        match spelling {
            Spelling::Symbol(name) => self.symbol(&name),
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
                format!("{}{digits}{unit_text}", sign(negative))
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
                format!("{}{coef}{pi}{den}", sign(negative))
            }
        }
    }

    /// How the modified recursion reads in a header: `by ω_ii^T = …`.
    pub fn modified_recursion(self) -> &'static str {
        match self.syntax() {
            Syntax::Unicode => "by ω_ii^T = ω_{i−1,i−1}^T R_i + [0 0 Θ̇_i]",
            Syntax::Ascii => "by omega_i^T = omega_(i-1)^T R_i + [0 0 dtheta_i]",
            Syntax::Latex => {
                "by $\\omega_{i,i}^{T} = \\omega_{i-1,i-1}^{T} R_i + [0\\ 0\\ \\dot{\\Theta}_i]$"
            }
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
    write_legend_wrapped(out, lines, super::Wrap::Off)
}

/// [`write_legend`] with each line broken to fit `wrap`, its continuation lines indented
/// under its first word.
pub fn write_legend_wrapped(
    out: &mut impl std::fmt::Write,
    lines: &[String],
    wrap: super::Wrap,
) -> std::fmt::Result {
    for (n, line) in lines.iter().enumerate() {
        let lead = if n == 0 { "where " } else { "      " };
        writeln!(
            out,
            "{}",
            super::wrap::hanging(lead, line, wrap, "        ")
        )?;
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

/// The symbol for ω_ii in `notation`: `ω₃₃`, `omega_3`, `\omega_{3,3}`.
pub fn omega_label(i: usize, frame: Frame, notation: Notation) -> String {
    Preset::new(notation).vector(Vector::AngularVelocity, i, frame)
}

/// A user symbol's name in `notation`: `β`, `beta`, `\beta`.
pub fn symbol_name(name: &str, notation: Notation) -> String {
    Preset::new(notation).symbol(name)
}

/// An angle as the file wrote it, in `notation` (see [`Preset::angle`]).
pub fn written_angle(angle: &Written<AngleValue>, unit: AngleUnit, notation: Notation) -> String {
    Preset::new(notation).angle(angle, unit)
}
