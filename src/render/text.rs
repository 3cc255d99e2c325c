//! The `text` (Unicode, the paper's notation) and `ascii` documents of ω_ii and ε_ii.

use std::fmt::{self, Write};

use super::legend::{derivation, report_legend};
use super::{Frame, Report, Vector};
use crate::algebra::{Notation, Syntax};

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
        derivation(report, notation)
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
    super::preset::write_legend(out, &report_legend(report, notation))
}
