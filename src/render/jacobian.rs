//! `derive --jacobian`: the 6×n geometric Jacobian J_i of each link, [v_ii; ω_ii] = J_i q̇:
//! three linear rows (the velocity of the frame origin), then three angular ones.

use std::fmt::{self, Write};

use super::latex::broken_terms;
use super::legend::{derivation, report_legend};
use super::preset::{Preset, write_legend, write_markdown_legend};
use super::steps::matrix_rows;
use super::{Format, Frame, Report, Shown};
use crate::algebra::{Notation, Poly};

/// The Jacobians of the selected links: `(link, rows)`, six rows of n entries, the linear
/// ones first.
pub type Jacobians = Vec<(usize, [Vec<Poly>; 6])>;

/// `--jacobian` in `format` (JSON has its own document, [`super::json::jacobian`]).
pub fn render(format: Format, report: &Report<'_>, jacobians: &Jacobians) -> Option<String> {
    let mut out = String::new();
    write(&mut out, format, report, jacobians)
        .ok()?
        .then_some(out)
}

/// [`render`] into any writer; `Ok(false)` for a format this document is not printed in.
pub fn write(
    out: &mut impl Write,
    format: Format,
    report: &Report<'_>,
    jacobians: &Jacobians,
) -> Result<bool, fmt::Error> {
    let mech = report.mechanism;
    let notation = report.style.notation(format);
    let preset = Preset::new(notation);
    let symbols = mech.symbols();
    let compact = report.style.compact();
    let text = |p: &Poly| Shown::of(p, compact).text(notation, symbols);
    match format {
        Format::Text | Format::Ascii => {
            writeln!(
                out,
                "{}: geometric Jacobians, {} ({} DH, {}, {} {})\n",
                mech.name().unwrap_or("mechanism"),
                preset.jacobian_relation(report.frame),
                mech.convention().name(),
                super::links_phrase(mech.len()),
                if format == Format::Ascii {
                    "omega"
                } else {
                    "ω"
                },
                derivation(report, preset.notation())
            )?;
            for (i, rows) in jacobians {
                let cells: Vec<Vec<String>> =
                    rows.iter().map(|r| r.iter().map(text).collect()).collect();
                if format == Format::Ascii {
                    // A list of rows, which SymPy, Python and Maxima read as written.
                    writeln!(
                        out,
                        "{} = {}\n",
                        preset.jacobian(*i, report.frame),
                        super::sheet::nested_list(&cells)
                    )?;
                    continue;
                }
                let lead = format!("{} = ", preset.jacobian(*i, report.frame));
                let blank = " ".repeat(lead.chars().count());
                let middle = cells.len() / 2;
                for (r, line) in matrix_rows(&cells).iter().enumerate() {
                    let prefix = if r == middle { &lead } else { &blank };
                    writeln!(out, "{prefix}{line}")?;
                }
                out.write_char('\n')?;
            }
            write_legend(out, &report_legend(report, notation))?;
        }
        Format::Latex | Format::Markdown => {
            let latex = Preset::new(Notation::Latex);
            let mut lines = Vec::new();
            for (i, rows) in jacobians {
                let j = latex.jacobian(*i, report.frame);
                // The whole matrix where it fits the page, else its non-zero entries.
                let cells = super::cell_texts(rows, compact, notation, symbols);
                if let Some(line) = super::latex::fitting_matrix(&j, &cells, report.style.ruler()) {
                    lines.push(line);
                    continue;
                }
                for (r, row) in rows.iter().enumerate() {
                    for (c, entry) in row.iter().enumerate() {
                        if !entry.is_zero() {
                            // Three terms a line, as the other LaTeX outputs break them.
                            lines.extend(broken_terms(
                                &format!("({j})_{{{},{}}}", r + 1, c + 1),
                                &Shown::of(entry, compact),
                                notation,
                                symbols,
                                report.style.ruler(),
                            ));
                        }
                    }
                }
            }
            let body = lines.join(" \\\\\n");
            if format == Format::Markdown {
                writeln!(
                    out,
                    "# {}\n\nGeometric Jacobians, non-zero entries ({}; rows 1 to 3 linear, 4 to 6 angular):\n\n$$\n\\begin{{aligned}}\n{body}\n\\end{{aligned}}\n$$\n\nwhere\n",
                    crate::escape::markdown(mech.name().unwrap_or("mechanism")),
                    if report.frame == Frame::Link {
                        "$[v_{i,i};\\ \\omega_{i,i}] = J_i \\dot{q}$"
                    } else {
                        "$[v_i;\\ \\omega_i] = J^{0}_i \\dot{q}$"
                    }
                )?;
                write_markdown_legend(out, &report_legend(report, notation))?;
            } else {
                let what = match report.frame {
                    Frame::Link => {
                        "The non-zero entries of the geometric Jacobians $J_i$, $[v_{i,i};\\ \\omega_{i,i}] = J_i \\dot{q}$ (rows 1 to 3 linear, 4 to 6 angular)"
                    }
                    Frame::Base => {
                        "The non-zero entries of the geometric Jacobians $J^{0}_i$, $[v_i;\\ \\omega_i] = J^{0}_i \\dot{q}$ (rows 1 to 3 linear, 4 to 6 angular)"
                    }
                };
                out.write_str(&super::latex::align(
                    report,
                    &body,
                    what,
                    super::latex::Numbering::Equations,
                    || report_legend(report, notation),
                ))?;
            }
        }
        Format::Json => return Ok(false),
    }
    Ok(true)
}
