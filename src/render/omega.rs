//! The ω_ii and ε_ii document in every syntax: Unicode text and ASCII lines, LaTeX equations
//! (alone or as a standalone page), and the Markdown page.

use std::fmt::{self, Write};

use super::latex::{
    AXES, ROW_FORM_TERMS, broken_terms, title, whole_document, write_markdown_table,
};
use super::legend::{derivation, report_legend};
use super::{Document, Frame, Report, Shown, Vector};
use crate::algebra::{Notation, Syntax};

pub fn text(report: &Report<'_>, notation: Notation) -> String {
    let mut out = String::new();
    let _ = render_into(report, notation, &mut out);
    out
}

/// [`text`] into any writer; it fails only when the writer does.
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
    let wrap = report.style.wrap;
    let title = format!(
        "{name}: {what} ({} DH, {links} {plural}, {})",
        mech.convention().name(),
        derivation(report, notation)
    );
    // The first line fits the width as every other does (ASCII never wraps).
    let title = if ascii {
        title
    } else {
        super::wrap::prose(&title, wrap)
    };
    writeln!(out, "{title}")?;
    out.write_char('\n')?;
    let symbols = mech.symbols();
    for (i, components) in report.printed() {
        if ascii || wrap == super::Wrap::Off {
            // Each component straight into the output: no string per component.
            write!(out, "{} = [", report.label(i, notation))?;
            for (n, c) in components.iter().enumerate() {
                if n > 0 {
                    out.write_str(", ")?;
                }
                c.write(out, notation, symbols)?;
            }
            out.write_str("]\n")?;
        } else {
            let texts: Vec<_> = components
                .iter()
                .map(|c| c.text_spans(notation, symbols))
                .collect();
            let label = report.label(i, notation);
            super::wrap::write_vector_spans(out, &label, &texts, wrap)?;
            out.write_char('\n')?;
        }
    }
    out.write_char('\n')?;
    let wrap = if ascii { super::Wrap::Off } else { wrap };
    super::preset::write_legend_wrapped(out, &report_legend(report, notation), wrap)
}

fn intro(report: &Report<'_>) -> String {
    let mech = report.mechanism;
    let what = match report.frame {
        Frame::Link => "$\\omega_{i,i}$, the angular velocity of link $i$ in its own frame",
        Frame::Base => "$\\omega_{i}$, the angular velocity of link $i$ in the base frame",
    };
    format!(
        "{what}, {} Denavit--Hartenberg convention, {}, {} (Stepniewski 2001), derived exactly by dhomega {}.",
        mech.convention().name(),
        super::links_phrase(mech.len()),
        derivation(report, Notation::Latex),
        env!("CARGO_PKG_VERSION")
    )
}

/// Whether every shown link is short and fits the line as a row vector: one layout for the
/// whole document.
fn row_form(report: &Report<'_>, notation: Notation) -> bool {
    let symbols = report.mechanism.symbols();
    report.printed().iter().all(|(i, omega)| {
        omega.iter().map(Shown::len).sum::<usize>() <= ROW_FORM_TERMS && {
            let cells: Vec<String> = omega.iter().map(|p| p.text(notation, symbols)).collect();
            let label = format!("{}^{{T}}", report.label(*i, notation));
            super::latex::fitting_matrix(&label, &[cells], report.style.ruler()).is_some()
        }
    })
}

/// The aligned lines of one link: a row vector when every link's is short (`rows`), else one
/// component per line. LaTeX sets them in one numbered `align`, Markdown in `aligned` blocks.
fn link_lines(
    report: &Report<'_>,
    i: usize,
    omega: &[Shown<'_>; 3],
    notation: Notation,
    rows: bool,
) -> String {
    let symbols = report.mechanism.symbols();
    let label = report.label(i, notation);
    if rows {
        let comps: Vec<String> = omega.iter().map(|p| p.text(notation, symbols)).collect();
        return format!(
            "{label}^{{T}} &= \\begin{{bmatrix}} {} \\end{{bmatrix}}",
            comps.join(" & ")
        );
    }
    let mut lines = Vec::new();
    for (c, p) in omega.iter().enumerate() {
        let comp_label = format!("({label})_{{{}}}", AXES[c]);
        lines.extend(broken_terms(
            &comp_label,
            p,
            notation,
            symbols,
            report.style.ruler(),
        ));
    }
    lines.join(" \\\\\n")
}

/// The equations of every selected link in one numbered `align`, ready to paste into a
/// paper (amsmath): one number per link, on its last line, with a label to `\eqref`
/// (`eq:omega-3`, `eq:epsilon-3`; `eq:omega0-3` in the base frame).
pub fn equations(report: &Report<'_>, notation: Notation) -> String {
    let rows = row_form(report, notation);
    let stem = match (report.vector, report.frame) {
        (Vector::AngularVelocity, Frame::Link) => "omega",
        (Vector::AngularVelocity, Frame::Base) => "omega0",
        (Vector::AngularAcceleration, Frame::Link) => "epsilon",
        (Vector::AngularAcceleration, Frame::Base) => "epsilon0",
    };
    let mut lines: Vec<String> = Vec::new();
    for (i, omega) in report.printed() {
        let group = link_lines(report, i, &omega, notation, rows);
        let parts: Vec<&str> = group.split(" \\\\\n").collect();
        for (k, part) in parts.iter().enumerate() {
            if k + 1 == parts.len() {
                lines.push(format!(
                    "{part} \\label{{{}}}",
                    report.style.label(&format!("{stem}-{i}"))
                ));
            } else {
                lines.push(format!("{part} \\nonumber"));
            }
        }
    }
    super::latex::align_blocks(&lines)
}

/// `--format latex`: the equations, or with `standalone` a whole document.
pub fn latex(report: &Report<'_>, notation: Notation, document: Document) -> String {
    let body = equations(report, notation);
    if document.standalone() {
        whole_document(
            report.mechanism,
            (document, report.style.columns),
            report_legend(report, notation),
            &intro(report),
            &body,
        )
    } else {
        report.style.fragment_header() + &body
    }
}

/// `--format markdown`: the DH table and every ω_ii with `$…$` math, for GitHub and Jupyter.
pub fn markdown(report: &Report<'_>, notation: Notation) -> String {
    let mut out = String::new();
    write_markdown(&mut out, report, notation).expect("writing into a String does not fail");
    out
}

/// [`markdown`] into any writer.
pub fn write_markdown(
    out: &mut impl Write,
    report: &Report<'_>,
    notation: Notation,
) -> fmt::Result {
    let mech = report.mechanism;
    write!(
        out,
        "# {}\n\n{}\n\n",
        crate::escape::markdown(&title(mech)),
        intro(report)
    )?;
    write_markdown_table(out, mech)?;
    out.write_char('\n')?;
    let rows = row_form(report, notation);
    for (i, omega) in report.printed() {
        let inner = link_lines(report, i, &omega, notation, rows);
        writeln!(
            out,
            "$$\n\\begin{{aligned}}\n{inner}\n\\end{{aligned}}\n$$\n"
        )?;
    }
    out.write_str("where\n\n")?;
    super::preset::write_markdown_legend(out, &report_legend(report, notation))
}
