//! The legend every document prints: what each atom means, offsets, prismatic joints, twists,
//! user symbols, angle sums; and the sentence that says how the vectors were derived.

use super::spell::{symbol_name, written_angle};
use super::{Frame, Report, Shown, Vector};
use crate::algebra::{MINUS, Notation, Syntax, greek_name, subscript};
use crate::derive::Method;
use crate::mechanism::{AngleValue, Convention, JointKind, Mechanism};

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
