//! `derive --jacobian`: the 3×n angular Jacobian J_i of each link, with ω = J_i Θ̇.

use std::fmt::Write;

use super::latex::broken_terms;
use super::steps::matrix_rows;
use super::text::{derivation, report_legend};
use super::{Format, Frame, Report, Shown};
use crate::algebra::{Notation, Poly, Syntax, subscript};

/// The Jacobians of the selected links: `(link, rows)`, rows of n entries.
pub type Jacobians = Vec<(usize, [Vec<Poly>; 3])>;

fn label(i: usize, frame: Frame, syntax: Syntax) -> String {
    let base = frame == Frame::Base;
    match syntax {
        Syntax::Unicode => format!("J{}{}", if base { "⁰" } else { "" }, subscript(i as u32)),
        Syntax::Ascii => format!("J{}_{i}", if base { "0" } else { "" }),
        Syntax::Latex => format!("J{}_{{{i}}}", if base { "^{0}" } else { "" }),
    }
}

pub fn render(format: Format, report: &Report<'_>, jacobians: &Jacobians) -> Option<String> {
    let mech = report.mechanism;
    let notation = report.style.notation(format);
    let syntax = notation.syntax();
    let symbols = mech.symbols();
    let compact = report.style.compact;
    let text = |p: &Poly| Shown::of(p, compact).text(notation, symbols);
    let what = match report.frame {
        Frame::Link => "ω_ii = J_i Θ̇ in link frame i",
        Frame::Base => "ω_i = J⁰_i Θ̇ in the base frame",
    };
    let mut out = String::new();
    match format {
        Format::Text | Format::Ascii => {
            let what = if syntax == Syntax::Ascii {
                what.replace("ω_ii", "omega_i")
                    .replace("ω_i", "omega0_i")
                    .replace("Θ̇", "dtheta")
                    .replace('⁰', "0")
            } else {
                what.to_owned()
            };
            let _ = writeln!(
                out,
                "{}: angular Jacobians, {what} ({} DH, {} links, {})\n",
                mech.name().unwrap_or("mechanism"),
                mech.convention().name(),
                mech.len(),
                derivation(report, syntax)
            );
            for (i, rows) in jacobians {
                let cells: Vec<Vec<String>> =
                    rows.iter().map(|r| r.iter().map(text).collect()).collect();
                let lines = matrix_rows(&cells);
                let lead = format!("{} = ", label(*i, report.frame, syntax));
                for (r, line) in lines.iter().enumerate() {
                    let prefix = if r == 1 {
                        lead.clone()
                    } else {
                        " ".repeat(lead.chars().count())
                    };
                    let _ = writeln!(out, "{prefix}{line}");
                }
                out.push('\n');
            }
            for (n, line) in report_legend(report, notation).iter().enumerate() {
                let lead = if n == 0 { "where " } else { "      " };
                let _ = writeln!(out, "{lead}{line}");
            }
        }
        Format::Latex | Format::Markdown => {
            let mut lines = Vec::new();
            for (i, rows) in jacobians {
                let j = label(*i, report.frame, Syntax::Latex);
                for (r, row) in rows.iter().enumerate() {
                    for (c, entry) in row.iter().enumerate() {
                        if !entry.is_zero() {
                            // Three terms a line, as the other LaTeX outputs break them.
                            lines.extend(broken_terms(
                                &format!("({j})_{{{},{}}}", r + 1, c + 1),
                                &Shown::of(entry, compact),
                                notation,
                                symbols,
                            ));
                        }
                    }
                }
            }
            let body = lines.join(" \\\\\n");
            if format == Format::Markdown {
                let _ = writeln!(
                    out,
                    "# {}\n\nAngular Jacobians, non-zero entries ({}):\n\n$$\n\\begin{{aligned}}\n{body}\n\\end{{aligned}}\n$$\n\nwhere\n",
                    crate::escape::markdown(mech.name().unwrap_or("mechanism")),
                    if report.frame == Frame::Link {
                        "$\\omega_{i,i} = J_i \\dot{\\Theta}$"
                    } else {
                        "$\\omega_i = J^{0}_i \\dot{\\Theta}$"
                    }
                );
                for line in report_legend(report, notation) {
                    let _ = writeln!(out, "- {line}");
                }
            } else {
                let what = match report.frame {
                    Frame::Link => {
                        "The non-zero entries of the angular Jacobians $J_i$, $\\omega_{i,i} = J_i \\dot{\\Theta}$"
                    }
                    Frame::Base => {
                        "The non-zero entries of the angular Jacobians $J^{0}_i$, $\\omega_i = J^{0}_i \\dot{\\Theta}$"
                    }
                };
                out +=
                    &super::latex::align(report, &body, what, || report_legend(report, notation));
            }
        }
        Format::Json => return None,
    }
    let _ = notation == Notation::Unicode;
    Some(out)
}
