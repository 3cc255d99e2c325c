//! The `text` (Unicode, the paper's notation) and `ascii` renderers, and the legend all formats share.

use std::fmt::{self, Write};

use super::{Frame, Report, Shown, Vector};
use crate::algebra::{MINUS, Notation, Syntax, greek_name, latex_name, subscript};
use crate::derive::Method;
use crate::mechanism::{AngleUnit, AngleValue, Convention, JointKind, Mechanism, Written};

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

/// Spells the pieces of the legend in one notation.
struct Words {
    notation: Notation,
}

impl Words {
    fn idx(&self, j: usize) -> String {
        match self.notation.syntax() {
            Syntax::Unicode => subscript(j as u32),
            Syntax::Ascii => j.to_string(),
            Syntax::Latex => format!("_{{{j}}}"),
        }
    }

    fn greek(&self, unicode: &str, ascii: &str, latex: &str, j: usize) -> String {
        let name = match self.notation.syntax() {
            Syntax::Unicode => unicode,
            Syntax::Ascii => ascii,
            Syntax::Latex => latex,
        };
        format!("{name}{}", self.idx(j))
    }

    fn theta(&self, j: usize) -> String {
        self.greek("θ", "theta", "\\theta", j)
    }

    fn alpha(&self, j: usize) -> String {
        self.greek("α", "alpha", "\\alpha", j)
    }

    fn q(&self, j: usize) -> String {
        format!("q{}", self.idx(j))
    }

    fn rate(&self, j: usize) -> String {
        let q = self.notation.is_q();
        self.greek(
            if q { "q̇" } else { "Θ̇" },
            "dtheta",
            if q { "\\dot{q}" } else { "\\dot{\\Theta}" },
            j,
        )
    }

    fn trig(&self, sin: bool, arg: &str) -> String {
        let (s, c) = if self.notation.is_q() {
            ("S", "C")
        } else {
            ("s", "c")
        };
        let letter = if sin { s } else { c };
        match self.notation.syntax() {
            Syntax::Latex => format!("{letter}_{{{arg}}}"),
            _ => format!("{letter}{arg}"),
        }
    }

    fn sin_of(&self, sin: bool, arg: &str) -> String {
        match self.notation.syntax() {
            Syntax::Unicode => format!("{} {arg}", if sin { "sin" } else { "cos" }),
            Syntax::Ascii => format!("{}({arg})", if sin { "sin" } else { "cos" }),
            Syntax::Latex => format!("\\{} {arg}", if sin { "sin" } else { "cos" }),
        }
    }

    fn minus(&self) -> char {
        if self.notation.syntax() == Syntax::Unicode {
            MINUS
        } else {
            '-'
        }
    }
}

/// One line per fact a reader needs to read the formulas. In LaTeX each line is
/// text with inline math.
pub fn legend(mech: &Mechanism, notation: Notation) -> Vec<String> {
    let w = Words { notation };
    let latex = notation.syntax() == Syntax::Latex;
    let math = |s: String| if latex { format!("${s}$") } else { s };
    let unit = mech.angle_unit();
    let j = match notation.syntax() {
        Syntax::Latex => "_j".to_owned(),
        Syntax::Unicode => "ⱼ".to_owned(),
        Syntax::Ascii => "j".to_owned(),
    };
    let theta_j = match notation.syntax() {
        Syntax::Unicode => format!("θ{j}"),
        Syntax::Ascii => format!("theta{j}"),
        Syntax::Latex => format!("\\theta{j}"),
    };
    let rate_j = match (notation.syntax(), notation.is_q()) {
        (Syntax::Unicode, false) => format!("Θ̇{j} = dθ{j}/dt"),
        (Syntax::Unicode, true) => format!("q̇{j} = dq{j}/dt"),
        (Syntax::Ascii, _) => format!("dtheta{j} = d(theta{j})/dt"),
        (Syntax::Latex, false) => format!("\\dot{{\\Theta}}{j} = d\\theta{j}/dt"),
        (Syntax::Latex, true) => format!("\\dot{{q}}{j} = dq{j}/dt"),
    };
    let sj = match notation.syntax() {
        Syntax::Latex => j.trim_start_matches('_').to_owned(),
        _ => j.clone(),
    };
    let mut lines = vec![format!(
        "{}, {}, {}",
        math(format!(
            "{} = {}",
            w.trig(true, &sj),
            w.sin_of(true, &theta_j)
        )),
        math(format!(
            "{} = {}",
            w.trig(false, &sj),
            w.sin_of(false, &theta_j)
        )),
        math(rate_j)
    )];
    if mech.convention() == Convention::Modified {
        let (aj, craig) = match notation.syntax() {
            Syntax::Unicode => ("αⱼ".to_owned(), "αⱼ₋₁".to_owned()),
            Syntax::Ascii => ("alphaj".to_owned(), "alpha(j-1)".to_owned()),
            Syntax::Latex => ("\\alpha_j".to_owned(), "\\alpha_{j-1}".to_owned()),
        };
        lines.push(format!(
            "modified DH (Craig): {} is the twist written in row j, Craig's {}",
            math(aj),
            math(craig)
        ));
    }
    for (n, link) in mech.links().iter().enumerate() {
        let row = n + 1;
        let theta = w.theta(row);
        match link.joint {
            JointKind::Revolute if !link.theta.value.is_zero() => {
                let offset = written_angle(&link.theta, unit, notation);
                let (sign, magnitude) = match offset.strip_prefix(['-', MINUS]) {
                    Some(rest) => (w.minus(), rest.to_owned()),
                    None => ('+', offset),
                };
                let q = w.q(row);
                lines.push(format!(
                    "{} (joint variable {} plus the file's offset)",
                    math(format!("{theta} = {q} {sign} {magnitude}")),
                    math(q.clone())
                ));
            }
            JointKind::Revolute => {}
            JointKind::Prismatic => {
                let value = written_angle(&link.theta, unit, notation);
                lines.push(format!(
                    "joint {row} is prismatic: {}, {} fixed",
                    math(format!("{} = 0", w.rate(row))),
                    math(format!("{theta} = {value}"))
                ));
            }
        }
        let alpha = w.alpha(row);
        let arg = match notation.syntax() {
            Syntax::Latex => format!("\\alpha_{{{row}}}"),
            _ => format!("α{}", w.idx(row)),
        };
        let arg = if notation.syntax() == Syntax::Ascii {
            format!("alpha{row}")
        } else {
            arg
        };
        let pair = format!(
            "{}, {}",
            math(format!(
                "{} = {}",
                w.trig(true, &arg),
                w.sin_of(true, &alpha)
            )),
            math(format!(
                "{} = {}",
                w.trig(false, &arg),
                w.sin_of(false, &alpha)
            ))
        );
        match &link.alpha.value {
            AngleValue::Numeric(_) => {
                let value = written_angle(&link.alpha, unit, notation);
                lines.push(format!("{pair}, {}", math(format!("{alpha} = {value}"))));
            }
            AngleValue::Symbol(name) if *name == format!("alpha{row}") => {
                lines.push(format!("{pair}, {} symbolic", math(alpha)));
            }
            _ => {}
        }
    }
    for name in mech.symbols().iter() {
        let shown = symbol_name(name, notation);
        lines.push(match (notation.syntax(), greek_name(name)) {
            (Syntax::Ascii, _) | (_, None) => {
                let show = |sin: bool| match notation.syntax() {
                    Syntax::Latex => format!("${}({shown})$", if sin { "\\sin" } else { "\\cos" }),
                    _ => format!("{}({name})", if sin { "sin" } else { "cos" }),
                };
                format!(
                    "{}, {}: {} symbolic",
                    show(true),
                    show(false),
                    math(shown.clone())
                )
            }
            (_, Some(_)) => format!(
                "{}, {}, {} symbolic",
                math(format!(
                    "{} = {}",
                    w.trig(true, &shown),
                    w.sin_of(true, &shown)
                )),
                math(format!(
                    "{} = {}",
                    w.trig(false, &shown),
                    w.sin_of(false, &shown)
                )),
                math(shown.clone())
            ),
        });
    }
    lines
}

/// The legend of a closed-form report: [`legend`], plus how angle sums read when the
/// compact notation printed any (with the first one as the example).
pub fn report_legend(report: &Report<'_>, notation: Notation) -> Vec<String> {
    let mut lines = legend(report.mechanism, notation);
    if report.vector == Vector::AngularAcceleration {
        lines.insert(
            1,
            match (notation.syntax(), notation.is_q()) {
                (Syntax::Unicode, false) => "Θ̈ⱼ = d²θⱼ/dt², the joint accelerations".to_owned(),
                (Syntax::Unicode, true) => "q̈ⱼ = d²qⱼ/dt², the joint accelerations".to_owned(),
                (Syntax::Ascii, _) => {
                    "ddthetaj = d2(thetaj)/dt2, the joint accelerations".to_owned()
                }
                (Syntax::Latex, false) => {
                    "$\\ddot{\\Theta}_j = d^2\\theta_j/dt^2$, the joint accelerations".to_owned()
                }
                (Syntax::Latex, true) => {
                    "$\\ddot{q}_j = d^2q_j/dt^2$, the joint accelerations".to_owned()
                }
            },
        );
    }
    let shown = report.shown();
    let example = shown
        .iter()
        .flat_map(|(_, w)| w.iter())
        .find_map(Shown::first_angle_sum);
    if let Some(parts) = example.filter(|_| notation.syntax() != Syntax::Ascii) {
        let symbols = report.mechanism.symbols();
        let show = |t: crate::algebra::Trig| {
            let mut s = String::new();
            let _ = crate::algebra::write_factor(
                &mut s,
                crate::algebra::FactorView::ThetaSum(t, &parts),
                notation,
                symbols,
            );
            s
        };
        let w = Words { notation };
        let mut sum = String::new();
        for (n, (j, sign)) in parts.iter().enumerate() {
            if *sign < 0 {
                sum += &format!(" {} ", w.minus());
            } else if n > 0 {
                sum += " + ";
            }
            sum += &w.theta(*j as usize);
        }
        let (sin, cos) = (
            show(crate::algebra::Trig::Sin),
            show(crate::algebra::Trig::Cos),
        );
        let line = match notation.syntax() {
            Syntax::Latex => format!(
                "${sin} = \\sin({sum})$, ${cos} = \\cos({sum})$: sines and cosines of angle sums"
            ),
            _ => format!("{sin} = sin({sum}), {cos} = cos({sum}): sines and cosines of angle sums"),
        };
        lines.insert(1, line);
    }
    lines
}

/// What the header says about how the vectors were derived.
pub fn derivation(report: &Report<'_>, syntax: Syntax) -> &'static str {
    match (
        report.frame,
        report.method,
        report.mechanism.convention(),
        syntax,
    ) {
        (Frame::Base, ..) => "by dependence (6)",
        (_, Method::Dependence20, Convention::Standard, _) => "by dependence (20)",
        (_, Method::Dependence20, Convention::Modified, Syntax::Unicode) => {
            "by ω_ii^T = ω_{i−1,i−1}^T R_i + [0 0 Θ̇_i]"
        }
        (_, Method::Dependence20, Convention::Modified, Syntax::Ascii) => {
            "by omega_i^T = omega_(i-1)^T R_i + [0 0 dtheta_i]"
        }
        (_, Method::Dependence20, Convention::Modified, Syntax::Latex) => {
            "by $\\omega_{i,i}^{T} = \\omega_{i-1,i-1}^{T} R_i + [0\\ 0\\ \\dot{\\Theta}_i]$"
        }
        (_, Method::Dependence13, ..) => "by dependence (13), in normal form",
        (_, Method::Classic, ..) => "by dependences (1) and (2), in normal form",
    }
}

pub fn render(report: &Report<'_>, notation: Notation) -> String {
    let mut out = String::new();
    let _ = render_into(report, notation, &mut out);
    out
}

/// [`render`] into any writer; it fails only when the writer does.
pub fn render_into(report: &Report<'_>, notation: Notation, out: &mut impl Write) -> fmt::Result {
    let mech = report.mechanism;
    let name = mech.name().unwrap_or("mechanism");
    let links = mech.len();
    let plural = if links == 1 { "link" } else { "links" };
    let ascii = notation.syntax() == Syntax::Ascii;
    let what = match (
        report.frame,
        ascii,
        report.vector == Vector::AngularAcceleration,
    ) {
        (Frame::Link, false, false) => "ω_ii of link i in its own frame",
        (Frame::Link, true, false) => "omega_i = omega_ii of link i in its own frame",
        (Frame::Base, false, false) => "ω_i of link i in the base frame",
        (Frame::Base, true, false) => "omega0_i = omega_i of link i in the base frame",
        (Frame::Link, false, true) => {
            "angular accelerations ε_ii = dω_ii/dt of link i in its own frame"
        }
        (Frame::Link, true, true) => {
            "angular accelerations epsilon_i = d(omega_ii)/dt of link i in its own frame"
        }
        (Frame::Base, false, true) => "angular accelerations ε_i = dω_i/dt in the base frame",
        (Frame::Base, true, true) => {
            "angular accelerations epsilon0_i = d(omega_i)/dt in the base frame"
        }
    };
    writeln!(
        out,
        "{name}: {what} ({} DH, {links} {plural}, {})",
        mech.convention().name(),
        derivation(report, notation.syntax())
    )?;
    out.write_char('\n')?;
    // Each component is written straight into the output: no string per component.
    let symbols = mech.symbols();
    for (i, components) in report.shown() {
        write!(out, "{} = [", report.label(i, notation))?;
        for (n, c) in components.iter().enumerate() {
            if n > 0 {
                out.write_str(", ")?;
            }
            c.write(out, notation, symbols)?;
        }
        out.write_str("]\n")?;
    }
    out.write_char('\n')?;
    for (n, line) in report_legend(report, notation).iter().enumerate() {
        let lead = if n == 0 { "where " } else { "      " };
        writeln!(out, "{lead}{line}")?;
    }
    Ok(())
}
