//! LaTeX (amsmath) and Markdown renderers: equations in the paper's notation, the DH table, standalone documents.

use std::fmt::{self, Write};

use super::legend::{derivation, legend, report_legend};
use super::preset::{omega_label, symbol_name, written_angle};
use super::{Document, Frame, Markup, Report, Shown};
use crate::algebra::{Notation, Poly, Symbols, write_terms};
use crate::derive::Step;
use crate::mechanism::{Convention, JointKind, Length, Mechanism, Written};

/// Terms per line when a component is broken over lines.
const TERMS_PER_LINE: usize = 3;
/// A link whose three components hold at most this many terms in all prints as one row vector.
const ROW_FORM_TERMS: usize = 6;

/// Each term of a component as (negative, LaTeX of its magnitude).
fn term_strings(shown: &Shown<'_>, notation: Notation, symbols: &Symbols) -> Vec<(bool, String)> {
    shown
        .iter_terms()
        .map(|(coef, factors)| {
            let mut s = String::new();
            let magnitude = coef.abs().unwrap_or(coef);
            let _ = write_terms(
                &mut s,
                std::iter::once((magnitude, factors)),
                notation,
                symbols,
            );
            (coef.is_negative(), s)
        })
        .collect()
}

fn inline(poly: &Poly, notation: Notation, symbols: &Symbols) -> String {
    poly.display(notation, symbols).to_string()
}

/// Lines of an `aligned` body for one component: `label &= t1 + t2 + t3 \\ &\quad + t4`.
fn broken(label: &str, terms: &[(bool, String)]) -> Vec<String> {
    if terms.is_empty() {
        return vec![format!("{label} &= 0")];
    }
    let mut lines = Vec::new();
    for (n, chunk) in terms.chunks(TERMS_PER_LINE).enumerate() {
        let mut line = String::new();
        for (k, (negative, body)) in chunk.iter().enumerate() {
            let first = n == 0 && k == 0;
            match (first, negative) {
                (true, true) => line += &format!("-{body}"),
                (true, false) => line += body,
                (false, true) => line += &format!(" - {body}"),
                (false, false) => line += &format!(" + {body}"),
            }
        }
        let lead = if n == 0 {
            format!("{label} &= ")
        } else {
            "&\\quad ".to_owned()
        };
        lines.push(format!("{lead}{}", line.trim_start()));
    }
    lines
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// `label &= …` for one expression, broken over lines three terms at a time.
pub fn broken_terms(
    label: &str,
    shown: &Shown<'_>,
    notation: Notation,
    symbols: &Symbols,
) -> Vec<String> {
    broken(label, &term_strings(shown, notation, symbols))
}

/// The aligned lines of one link: a row vector when short, else one component per line.
/// LaTeX sets them in an `align*`, Markdown in an `aligned` block.
fn link_lines(report: &Report<'_>, i: usize, omega: &[Shown<'_>; 3], notation: Notation) -> String {
    let symbols = report.mechanism.symbols();
    let label = report.label(i, notation);
    let total: usize = omega.iter().map(Shown::len).sum();
    if total <= ROW_FORM_TERMS {
        let comps: Vec<String> = omega.iter().map(|p| p.text(notation, symbols)).collect();
        return format!(
            "{label}^{{T}} &= \\begin{{bmatrix}} {} \\end{{bmatrix}}",
            comps.join(" & ")
        );
    }
    let mut lines = Vec::new();
    for (c, p) in omega.iter().enumerate() {
        let comp_label = format!("({label})_{{{}}}", AXES[c]);
        lines.extend(broken(&comp_label, &term_strings(p, notation, symbols)));
    }
    lines.join(" \\\\\n")
}

/// The equations of one link in an `align*`.
fn link_equations(
    report: &Report<'_>,
    i: usize,
    omega: &[Shown<'_>; 3],
    notation: Notation,
) -> String {
    format!(
        "\\begin{{align*}}\n{}\n\\end{{align*}}\n",
        link_lines(report, i, omega, notation)
    )
}

/// The equations of every selected link, ready to paste into a paper (amsmath).
pub fn equations(report: &Report<'_>, notation: Notation) -> String {
    let mut out = String::new();
    for (i, omega) in report.shown() {
        out += &link_equations(report, i, &omega, notation);
    }
    out
}

/// Escapes text for LaTeX, keeping Latin letters and mapping Greek ones to math.
pub fn escape(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        match c {
            '\\' => out += "\\textbackslash{}",
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out += "\\textasciitilde{}",
            '^' => out += "\\textasciicircum{}",
            '–' => out += "--",
            '—' => out += "---",
            c if c.is_ascii() => out.push(c),
            c if ('\u{c0}'..='\u{17f}').contains(&c) => out.push(c),
            c => match crate::algebra::greek_name_of_char(c) {
                Some(name) => out += &format!("$\\{name}$"),
                None => out.push('?'),
            },
        }
    }
    out
}

fn length_cell(length: &Written<Length>) -> String {
    match &length.value {
        Length::Number(_) => length.text.clone(),
        Length::Symbol(s) => symbol_name(s, Notation::Latex),
    }
}

/// The DH table as (header, rows) of LaTeX math cells, in the file's convention and units.
fn dh_cells(mech: &Mechanism, notation: Notation) -> (Vec<String>, Vec<Vec<String>>) {
    let header = match mech.convention() {
        Convention::Standard => ["\\alpha_i", "a_i", "d_i", "\\theta_i"],
        Convention::Modified => ["\\alpha_{i-1}", "a_{i-1}", "\\theta_i", "d_i"],
    };
    let unit = mech.angle_unit();
    let rows = mech
        .links()
        .iter()
        .enumerate()
        .map(|(n, link)| {
            let j = n + 1;
            let alpha = written_angle(&link.alpha, unit, notation);
            let a = length_cell(&link.a);
            let mut d = length_cell(&link.d);
            let theta = match link.joint {
                JointKind::Revolute if link.theta.value.is_zero() => format!("q_{{{j}}}"),
                JointKind::Revolute => {
                    let offset = written_angle(&link.theta, unit, notation);
                    match offset.strip_prefix('-') {
                        Some(rest) => format!("q_{{{j}}} - {rest}"),
                        None => format!("q_{{{j}}} + {offset}"),
                    }
                }
                JointKind::Prismatic => {
                    d = if d == "0" {
                        format!("q_{{{j}}}")
                    } else {
                        format!("{d} + q_{{{j}}}")
                    };
                    written_angle(&link.theta, unit, notation)
                }
            };
            let cells = match mech.convention() {
                Convention::Standard => [alpha, a, d, theta],
                Convention::Modified => [alpha, a, theta, d],
            };
            let mut row = vec![j.to_string(), link.joint.name().to_owned()];
            row.extend(cells);
            row
        })
        .collect();
    let mut head = vec!["i".to_owned(), "joint".to_owned()];
    head.extend(header.iter().map(|h| h.to_string()));
    (head, rows)
}

fn title(mech: &Mechanism) -> String {
    mech.name().unwrap_or("mechanism").to_owned()
}

fn intro(report: &Report<'_>) -> String {
    let mech = report.mechanism;
    let what = match report.frame {
        Frame::Link => "$\\omega_{i,i}$, the angular velocity of link $i$ in its own frame",
        Frame::Base => "$\\omega_{i}$, the angular velocity of link $i$ in the base frame",
    };
    format!(
        "{what}, {} Denavit--Hartenberg convention, {} links, {} (Stepniewski 2001), derived exactly by dhomega {}.",
        mech.convention().name(),
        mech.len(),
        derivation(report, Notation::Latex),
        env!("CARGO_PKG_VERSION")
    )
}

const PREAMBLE: &str = "\\documentclass[11pt]{article}\n\\usepackage[margin=2cm]{geometry}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n";

/// A complete LaTeX document around `body`: title, intro, the DH table, body, legend.
fn whole_document(mech: &Mechanism, legend: Vec<String>, intro: &str, body: &str) -> String {
    let mut out = String::new();
    write_document(&mut out, mech, &legend, intro, body)
        .expect("writing into a String does not fail");
    out
}

/// [`whole_document`] into any writer.
fn write_document(
    out: &mut impl Write,
    mech: &Mechanism,
    legend: &[String],
    intro: &str,
    body: &str,
) -> fmt::Result {
    out.write_str(PREAMBLE)?;
    writeln!(
        out,
        "\\begin{{document}}\n\\section*{{{}}}\n",
        escape(&title(mech))
    )?;
    writeln!(out, "{intro}\n")?;
    let (head, rows) = dh_cells(mech, Notation::Latex);
    out.write_str("\\begin{center}\n\\begin{tabular}{cl")?;
    out.write_str(&"c".repeat(head.len() - 2))?;
    out.write_str("}\n")?;
    let math_head: Vec<String> = head
        .iter()
        .enumerate()
        .map(|(k, h)| if k == 1 { h.clone() } else { format!("${h}$") })
        .collect();
    writeln!(out, "{} \\\\ \\hline", math_head.join(" & "))?;
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(k, c)| if k == 1 { c.clone() } else { format!("${c}$") })
            .collect();
        writeln!(out, "{} \\\\", cells.join(" & "))?;
    }
    out.write_str("\\end{tabular}\n\\end{center}\n\n")?;
    out.write_str(body)?;
    out.write_str("\n\\noindent where\n\\begin{itemize}\n")?;
    for line in legend {
        writeln!(out, "\\item {line}")?;
    }
    out.write_str("\\end{itemize}\n\\end{document}\n")
}

/// The LaTeX of the Jacobian, energy and nested forms: `lines` (already joined) in an
/// `align*`; with `--standalone`, in a whole document introduced by `what`, with the legend after.
pub(super) fn align(
    report: &Report<'_>,
    lines: &str,
    what: &str,
    legend: impl FnOnce() -> Vec<String>,
) -> String {
    let block = format!("\\begin{{align*}}\n{lines}\n\\end{{align*}}\n");
    if !report.style.standalone() {
        return block;
    }
    let mech = report.mechanism;
    let intro = format!(
        "{what}, {} Denavit--Hartenberg convention, {} links, derived exactly by dhomega {}.",
        mech.convention().name(),
        mech.len(),
        env!("CARGO_PKG_VERSION")
    );
    whole_document(mech, legend(), &intro, &block)
}

/// `--format latex`: the equations, or with `standalone` a whole document.
pub fn render(report: &Report<'_>, notation: Notation, document: Document) -> String {
    let body = equations(report, notation);
    if document == Document::Standalone {
        whole_document(
            report.mechanism,
            report_legend(report, notation),
            &intro(report),
            &body,
        )
    } else {
        body
    }
}

fn bmatrix(m: &[[Poly; 3]; 3], notation: Notation, symbols: &Symbols) -> String {
    let rows: Vec<String> = m
        .iter()
        .map(|r| {
            r.iter()
                .map(|p| inline(p, notation, symbols))
                .collect::<Vec<_>>()
                .join(" & ")
        })
        .collect();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// `label^T = [a b c]` when short, else one broken line group per component.
fn vector_lines(label: &str, v: &[Poly; 3], notation: Notation, symbols: &Symbols) -> Vec<String> {
    if v.iter().map(Poly::len).sum::<usize>() <= ROW_FORM_TERMS {
        return vec![format!(
            "{label}^{{T}} &= {}",
            row_bmatrix(v, notation, symbols)
        )];
    }
    let mut lines = Vec::new();
    for (c, p) in v.iter().enumerate() {
        let comp = if label.starts_with('(') {
            format!("{label}_{{{}}}", AXES[c])
        } else {
            format!("({label})_{{{}}}", AXES[c])
        };
        lines.extend(broken(
            &comp,
            &term_strings(&Shown::Plain(p), notation, symbols),
        ));
    }
    lines
}

fn row_bmatrix(v: &[Poly; 3], notation: Notation, symbols: &Symbols) -> String {
    let cells: Vec<String> = v.iter().map(|p| inline(p, notation, symbols)).collect();
    format!("\\begin{{bmatrix}} {} \\end{{bmatrix}}", cells.join(" & "))
}

/// `--steps` in LaTeX: for each link B_i, the row vector, the product and the result.
pub fn steps(
    mech: &Mechanism,
    steps: &[Step],
    notation: Notation,
    markup: Markup,
    document: Document,
) -> String {
    let markdown = markup == Markup::Markdown;
    let symbols = mech.symbols();
    let standard = mech.convention() == Convention::Standard;
    let block = if standard { "B" } else { "R" };
    let mut body = String::new();
    let write_steps = |body: &mut String| -> fmt::Result {
        for step in steps {
            let i = step.link;
            let alpha = written_angle(&mech.link(i).alpha, mech.angle_unit(), Notation::Latex);
            let prev = if i == 1 {
                "\\omega_{0,0}".to_owned()
            } else {
                omega_label(i - 1, Frame::Link, Notation::Latex)
            };
            let this = omega_label(i, Frame::Link, Notation::Latex);
            let b = bmatrix(&step.block, notation, symbols);
            let rate = if notation.is_q() {
                format!("\\dot{{q}}_{{{i}}}")
            } else {
                format!("\\dot{{\\Theta}}_{{{i}}}")
            };
            let row_label = if standard {
                format!("({prev} + \\omega_{{{i},{}}})", i - 1)
            } else {
                prev.clone()
            };
            let short = |v: &[Poly; 3]| v.iter().map(Poly::len).sum::<usize>() <= ROW_FORM_TERMS;
            let mut lines = vec![format!("{block}_{{{i}}} &= {b}")];
            lines.extend(vector_lines(&row_label, &step.row, notation, symbols));
            let product = if standard {
                format!("{row_label}^{{T}} {block}_{{{i}}}")
            } else {
                format!(
                    "{row_label}^{{T}} {block}_{{{i}}} + \\begin{{bmatrix}} 0 & 0 & {rate} \\end{{bmatrix}}"
                )
            };
            if short(&step.omega) {
                let result = row_bmatrix(&step.omega, notation, symbols);
                lines.push(format!("{this}^{{T}} &= {product} = {result}"));
            } else {
                lines.push(format!("{this}^{{T}} &= {product}"));
                lines.extend(vector_lines(&this, &step.omega, notation, symbols));
            }
            if markdown {
                writeln!(body, "### i = {i}, $\\alpha_{{{i}}} = {alpha}$\n")?;
                writeln!(
                    body,
                    "$$\n\\begin{{aligned}}\n{}\n\\end{{aligned}}\n$$\n",
                    lines.join(" \\\\\n")
                )?;
            } else {
                writeln!(
                    body,
                    "\\paragraph{{$i = {i}$, $\\alpha_{{{i}}} = {alpha}$.}}"
                )?;
                writeln!(
                    body,
                    "\\begin{{align*}}\n{}\n\\end{{align*}}",
                    lines.join(" \\\\\n")
                )?;
            }
            if let Some(note) = super::steps::paper_notes_latex(mech, i) {
                if markdown {
                    writeln!(body, "> {note}\n")?;
                } else {
                    writeln!(body, "\\noindent\\emph{{{note}}}\n")?;
                }
            }
        }
        Ok(())
    };
    write_steps(&mut body).expect("writing into a String does not fail");
    let intro = format!(
        "The recursion of {} link by link, as Section 4 of Stepniewski (2001) shows it.",
        if standard {
            "dependence (20), $\\omega_{i,i}^{T} = (\\omega_{i-1,i-1} + \\omega_{i,i-1})^{T} B_i$"
        } else {
            "$\\omega_{i,i}^{T} = \\omega_{i-1,i-1}^{T} R_i + [0\\ 0\\ \\dot{\\Theta}_i]$, $R_i = R_x(\\alpha_{i-1}) R_z(\\theta_i)$"
        }
    );
    if markdown {
        let mut out = format!(
            "# {}: step by step\n\n{intro}\n\n",
            crate::escape::markdown(&title(mech))
        );
        out += &body;
        return out;
    }
    if document == Document::Standalone {
        whole_document(mech, legend(mech, notation), &intro, &body)
    } else {
        body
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
    let (head, rows) = dh_cells(mech, Notation::Latex);
    let cell = |k: usize, c: &str| {
        if k == 1 {
            c.to_owned()
        } else {
            format!("${c}$")
        }
    };
    writeln!(
        out,
        "| {} |",
        head.iter()
            .enumerate()
            .map(|(k, h)| cell(k, h))
            .collect::<Vec<_>>()
            .join(" | ")
    )?;
    writeln!(out, "|{}|", vec!["---"; head.len()].join("|"))?;
    for row in rows {
        writeln!(
            out,
            "| {} |",
            row.iter()
                .enumerate()
                .map(|(k, c)| cell(k, c))
                .collect::<Vec<_>>()
                .join(" | ")
        )?;
    }
    out.write_char('\n')?;
    for (i, omega) in report.shown() {
        let inner = link_lines(report, i, &omega, notation);
        writeln!(
            out,
            "$$\n\\begin{{aligned}}\n{inner}\n\\end{{aligned}}\n$$\n"
        )?;
    }
    out.write_str("where\n\n")?;
    super::preset::write_markdown_legend(out, &report_legend(report, notation))
}
