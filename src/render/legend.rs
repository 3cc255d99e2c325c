//! The legend every document prints: what each atom means, offsets, prismatic joints, twists,
//! user symbols, angle sums; and the sentence that says how the vectors were derived.

use super::{Frame, Preset, Report, Shown, Vector};
use crate::algebra::{MINUS, Notation, Syntax, greek_name};
use crate::derive::Method;
use crate::mechanism::{AngleValue, Convention, JointKind, Mechanism};

/// One line per fact a reader needs to read the formulas. In LaTeX each line is
/// text with inline math.
pub fn legend(mech: &Mechanism, notation: Notation) -> Vec<String> {
    legend_for(mech, notation, Motion::Rotation)
}

/// What a document's formulas move with: the rotation alone (ω, ε, their Jacobians), where a
/// prismatic joint contributes no rate, or the whole motion, where its variable d_j and rate
/// ḋ_j appear.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    Rotation,
    Whole,
}

/// [`legend`] for a document of `motion`.
pub fn legend_for(mech: &Mechanism, notation: Notation, motion: Motion) -> Vec<String> {
    let p = Preset::new(notation);
    let unit = mech.angle_unit();
    let mut lines = vec![p.joint_atoms()];
    let modified = mech.convention() == Convention::Modified;
    if modified {
        let (aj, craig) = p.craig_twist();
        lines.push(match notation.syntax() {
            Syntax::Ascii => format!(
                "modified DH (Craig): {aj} is the twist written in row j, Craig's {craig}"
            ),
            syntax => format!(
                "modified DH (Craig): the twist written in row j is Craig's {} and prints so ({} in ASCII, JSON and code)",
                p.math(&craig),
                if syntax == Syntax::Latex {
                    "\\texttt{alphaj}"
                } else {
                    "alphaj"
                }
            ),
        });
    }
    for (n, link) in mech.links().iter().enumerate() {
        let row = n + 1;
        let theta = p.theta(row);
        match link.joint {
            JointKind::Revolute if !link.theta.value.is_zero() => {
                let offset = p.angle(&link.theta, unit);
                let (sign, magnitude) = match offset.strip_prefix(['-', MINUS]) {
                    Some(rest) => (p.minus(), rest.to_owned()),
                    None => ('+', offset),
                };
                let q = p.q(row);
                lines.push(format!(
                    "{} (joint variable {} plus the file's offset)",
                    p.math(&format!("{theta} = {q} {sign} {magnitude}")),
                    p.math(&q)
                ));
            }
            JointKind::Revolute => {}
            JointKind::Prismatic if motion == Motion::Whole => {
                let value = p.angle(&link.theta, unit);
                let (d, rate) = match notation.syntax() {
                    Syntax::Unicode => (format!("d{}", p.index(row)), format!("ḋ{}", p.index(row))),
                    Syntax::Ascii => (format!("d{row}"), format!("dd{row}")),
                    Syntax::Latex => (format!("d_{{{row}}}"), format!("\\dot{{d}}_{{{row}}}")),
                };
                lines.push(format!(
                    "joint {row} is prismatic: {} fixed; its variable is {}, the whole length d of its row (the file's d is the offset), its rate {}",
                    p.math(&format!("{theta} = {value}")),
                    p.math(&d),
                    p.math(&rate)
                ));
            }
            JointKind::Prismatic => {
                let value = p.angle(&link.theta, unit);
                lines.push(format!(
                    "joint {row} is prismatic: {}, {} fixed",
                    p.math(&format!("{} = 0", p.rate(row))),
                    p.math(&format!("{theta} = {value}"))
                ));
            }
        }
        // A modified table's row j twist is Craig's α_{j−1} (ASCII keeps the row's alphaj).
        let shown_row = if modified && notation.syntax() != Syntax::Ascii {
            row - 1
        } else {
            row
        };
        let alpha = p.alpha(shown_row);
        // ASCII writes sin(alpha2) itself; the other syntaxes name the atoms first.
        let pair = match notation.syntax() {
            Syntax::Ascii => String::new(),
            _ => format!("{}, ", p.trig_pair(&p.twist_arg(shown_row), &alpha)),
        };
        match &link.alpha.value {
            AngleValue::Numeric(_) => {
                let value = p.angle(&link.alpha, unit);
                lines.push(format!("{pair}{}", p.math(&format!("{alpha} = {value}"))));
            }
            AngleValue::Symbol(name) if mech.is_own_twist(row, name) => {
                lines.push(format!("{pair}{} symbolic", p.math(&alpha)));
            }
            _ => {}
        }
    }
    // A base or tool turned by other than quarter turns: its angles are atoms of their own.
    for (k, name) in crate::algebra::PLACEMENT_ANGLES.iter().enumerate() {
        let Some(angle) = mech.placement_angle(k as u32) else {
            continue;
        };
        if !matches!(angle.value, AngleValue::Numeric(_)) {
            continue;
        }
        let shown = p.symbol(name);
        let owner = crate::mechanism::placement_angle_owner(name).unwrap_or_default();
        lines.push(format!(
            "{}, {}: {}, {owner}",
            p.math(&p.trig_call(true, &shown)),
            p.math(&p.trig_call(false, &shown)),
            p.math(&format!("{shown} = {}", p.angle(angle, unit)))
        ));
    }
    for name in mech.angle_symbols() {
        let shown = p.symbol(name);
        lines.push(match (notation.syntax(), greek_name(name)) {
            // A name with no letter of its own reads as a function call.
            (Syntax::Ascii, _) | (_, None) => format!(
                "{}, {}: {} symbolic",
                p.math(&p.trig_call(true, &shown)),
                p.math(&p.trig_call(false, &shown)),
                p.math(&shown)
            ),
            (_, Some(_)) => format!(
                "{}, {} symbolic",
                p.trig_pair(&shown, &shown),
                p.math(&shown)
            ),
        });
    }
    lines
}

/// The legend of a closed-form report: [`legend`], plus how angle sums read when the
/// compact notation printed any (with the first one as the example).
pub fn report_legend(report: &Report<'_>, notation: Notation) -> Vec<String> {
    let mut lines = legend(report.mechanism, notation);
    let p = Preset::new(notation);
    if report.vector == Vector::AngularAcceleration {
        lines.insert(1, p.acceleration_definition());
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
        let mut sum = String::new();
        for (n, (j, sign)) in parts.iter().enumerate() {
            if *sign < 0 {
                sum += &format!(" {} ", p.minus());
            } else if n > 0 {
                sum += " + ";
            }
            sum += &p.theta(*j as usize);
        }
        let line = format!(
            "{}, {}: sines and cosines of angle sums",
            p.math(&format!(
                "{} = {}",
                show(crate::algebra::Trig::Sin),
                p.trig_call(true, &sum)
            )),
            p.math(&format!(
                "{} = {}",
                show(crate::algebra::Trig::Cos),
                p.trig_call(false, &sum)
            ))
        );
        lines.insert(1, line);
    }
    lines
}

/// What the header says about how the vectors were derived.
pub fn derivation(report: &Report<'_>, notation: Notation) -> &'static str {
    match (report.frame, report.method, report.mechanism.convention()) {
        (Frame::Base, ..) => "by dependence (6)",
        (_, Method::Dependence20, Convention::Standard) => "by dependence (20)",
        (_, Method::Dependence20, Convention::Modified) => {
            Preset::new(notation).modified_recursion()
        }
        (_, Method::Dependence13, ..) => "by dependence (13), in normal form",
        (_, Method::Classic, ..) => "by dependences (1) and (2), in normal form",
    }
}
