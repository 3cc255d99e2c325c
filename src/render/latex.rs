//! The LaTeX building blocks every LaTeX and Markdown document shares: terms broken over
//! `align` lines, matrices, the DH table, escaping, and the standalone page around a body.

use std::fmt::{self, Write};

use super::measure;
use super::preset::written_angle;
use super::{Columns, Document, Report, Shown};
use crate::algebra::{Notation, Poly, Symbols};
use crate::mechanism::{AngleValue, Convention, JointKind, Length, Mechanism, Written};

/// A link whose three components hold at most this many terms in all prints as one row vector.
pub(super) const ROW_FORM_TERMS: usize = 6;

fn inline(poly: &Poly, notation: Notation, symbols: &Symbols) -> String {
    poly.display(notation, symbols).to_string()
}

/// How wide a LaTeX line may be, in ems of the body font, and how wide at least the label
/// column of its `align` is (the widest left-hand side that shares it).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ruler {
    line: f64,
    column: f64,
}

impl Ruler {
    pub(crate) fn new(line: f64) -> Ruler {
        Ruler { line, column: 0.0 }
    }

    /// The same line in an `align` that also holds the left-hand side `label`.
    pub(crate) fn beside(self, label: &str) -> Ruler {
        Ruler {
            column: self.column.max(measure::width(label)),
            ..self
        }
    }
}

/// What a line keeps free of its width: TeX's own rounding and the ruler's own error
/// (it measures 0.5 % to 2.5 % wide), in ems.
const MARGIN: f64 = 0.25;

/// The room an equation's number takes on its last line: `(9999)` and amsmath's least gap.
const TAG: f64 = 3.3;

/// Lines of an `aligned` body for one component: `label &= t1 + t2 + t3 \\ &\quad + t4`, as
/// many terms a line as fit `line` ems (measured by [`measure::width`], the label's column
/// and the number on the last line taken off), and never with a lone term on the last line
/// when the line before can give it one. `terms` are (negative, LaTeX of the magnitude).
fn broken(label: &str, terms: &[(bool, &str)], ruler: Ruler) -> Vec<String> {
    if terms.is_empty() {
        return vec![format!("{label} &= 0")];
    }
    // The label's column (a little wider, for its neighbours' labels in the same `align`),
    // then `{}= ` on the first line and `{}\quad` on the others.
    let column = measure::width(label).max(ruler.column) + 0.3;
    let line = ruler.line;
    let first = line - MARGIN - column - measure::width("{}={}");
    let other = line - MARGIN - column - 1.0;
    let sign = measure::sign();
    let widths: Vec<f64> = terms.iter().map(|t| measure::width(t.1)).collect();
    // A term's cost on a line: its sign (unary at the very start, else binary, also after
    // `{}\quad`) and itself.
    let cost = |k: usize| {
        let s = match (k, terms[k].0) {
            (0, true) => measure::width("-"),
            (0, false) => 0.0,
            _ => sign,
        };
        s + widths[k]
    };
    let mut runs: Vec<std::ops::Range<usize>> = std::iter::once(0..0).collect();
    let mut used = 0.0;
    for k in 0..terms.len() {
        let room = if runs.len() == 1 { first } else { other };
        let run = runs.last_mut().expect("one run at least");
        let w = cost(k);
        if run.start < run.end && used + w > room {
            runs.push(k..k + 1);
            used = w;
        } else {
            run.end = k + 1;
            used += w;
        }
    }
    let width_of = |r: &std::ops::Range<usize>| r.clone().map(cost).sum::<f64>();
    let room_of = |n: usize| if n == 0 { first } else { other };
    // The last line holds the equation's number: where it has no room for it, its last
    // term starts a line of its own (the line it leaves is full).
    let k = runs.len() - 1;
    if width_of(&runs[k]) > room_of(k) - TAG && runs[k].len() > 1 {
        let end = runs[k].end;
        runs[k].end -= 1;
        runs.push(end - 1..end);
    }
    // A lone last term takes a companion from the line before, where both still fit and
    // that line still fills four fifths of its room.
    let k = runs.len();
    if k >= 2 && runs[k - 1].len() == 1 && runs[k - 2].len() >= 3 {
        let moved = (runs[k - 2].end - 1)..runs[k - 1].end;
        let left = runs[k - 2].start..runs[k - 2].end - 1;
        if width_of(&moved) <= room_of(k - 1) - TAG && width_of(&left) >= 0.8 * room_of(k - 2) {
            runs[k - 2].end -= 1;
            runs[k - 1] = moved;
        }
    }
    let mut lines = Vec::with_capacity(runs.len());
    for (n, run) in runs.iter().enumerate() {
        let chunk = &terms[run.clone()];
        let lead = if n == 0 { label } else { "&\\quad " };
        let body: usize = chunk.iter().map(|t| t.1.len() + 3).sum();
        let mut line = String::with_capacity(lead.len() + 4 + body);
        line.push_str(lead);
        if n == 0 {
            line.push_str(" &= ");
        }
        for (k, &(negative, body)) in chunk.iter().enumerate() {
            // The first term of a line has no space before its sign.
            let sign = match (n == 0 && k == 0, negative) {
                (true, true) => "-",
                (true, false) => "",
                (false, true) => " - ",
                (false, false) => " + ",
            };
            line.push_str(if k == 0 { sign.trim_start() } else { sign });
            line.push_str(body);
        }
        lines.push(line);
    }
    lines
}

pub(super) const AXES: [&str; 3] = ["x", "y", "z"];

/// `label &= \begin{bmatrix} … \end{bmatrix}` when the matrix fits the ruler's line
/// with its number: every column as wide as its widest entry (measured as [`broken`] does),
/// amsmath's column gaps (10 pt) and brackets between them, and at most its 10 columns;
/// `None` when it does not, for the caller to list the entries instead.
pub(super) fn fitting_matrix(label: &str, cells: &[Vec<String>], ruler: Ruler) -> Option<String> {
    let cols = cells.first()?.len();
    if cols == 0 || cols > 10 {
        return None;
    }
    let mut widths = vec![0.0f64; cols];
    for row in cells {
        for (c, entry) in row.iter().enumerate() {
            widths[c] = widths[c].max(measure::width(entry));
        }
    }
    // The gaps at 10 pt in a 10 pt body (an em each); each bracket, grown, half an em.
    let total = widths.iter().sum::<f64>()
        + (cols - 1) as f64
        + 1.0
        + measure::width(label).max(ruler.column)
        + measure::width("{}={}");
    if total > ruler.line - MARGIN - TAG {
        return None;
    }
    let rows: Vec<String> = cells.iter().map(|r| r.join(" & ")).collect();
    Some(format!(
        "{label} &= \\begin{{bmatrix}} {} \\end{{bmatrix}}",
        rows.join(" \\\\ ")
    ))
}

/// What the DH table's $q_i$ is and how it meets the formulas' $\theta_j$ (LaTeX text with math).
pub(super) const TABLE_NOTE: &str = "In the table, $q_i$ is joint $i$'s variable: the angle $\\theta_i$ of a revolute joint (with the offset shown), the length $d_i$ of a prismatic one. In the formulas, $s_j = \\sin\\theta_j$ and $c_j = \\cos\\theta_j$ of the whole angle $\\theta_j$ of the table's $\\theta$ column.";

/// A sentence on the file's `[base]` and `[tool]` for under the DH table (LaTeX text with
/// `$…$` math, as [`TABLE_NOTE`]), or `None` when it has neither.
pub(super) fn placement_note(mech: &Mechanism) -> Option<String> {
    use crate::mechanism::Fixed;
    let n = mech.len();
    let parts: Vec<String> = [Fixed::Base, Fixed::Tool]
        .into_iter()
        .filter_map(|which| {
            let t = mech.placement(which)?;
            let xyz: Vec<String> = t
                .xyz()
                .iter()
                .map(|l| length_cell(l, mech.symbols()))
                .collect();
            let rpy: Vec<String> = t
                .rpy()
                .iter()
                .map(|a| match a.value {
                    AngleValue::QuarterTurns(k) => format!("{}^\\circ", k * 90),
                    _ => written_angle(a, mech.angle_unit(), Notation::Latex),
                })
                .collect();
            let place = format!(
                "at $({})$ turned by roll, pitch, yaw $({})$",
                xyz.join(", "),
                rpy.join(", ")
            );
            Some(match which {
                Fixed::Base => format!("frame $0$ sits in the base frame {place}"),
                Fixed::Tool => format!("the tool frame sits in frame ${n}$ {place}"),
            })
        })
        .collect();
    if parts.is_empty() {
        return None;
    }
    Some(format!(
        "Fixed placements (URDF's origin: the translation, then $R_z(\\text{{yaw}})\\,R_y(\\text{{pitch}})\\,R_x(\\text{{roll}})$): {}.",
        parts.join("; ")
    ))
}

/// `label &= …` for one expression, broken over lines by measured width ([`broken`]).
pub fn broken_terms(
    label: &str,
    shown: &Shown<'_>,
    notation: Notation,
    symbols: &Symbols,
    ruler: Ruler,
) -> Vec<String> {
    if shown.is_empty() {
        return broken(label, &[], ruler);
    }
    // The whole sum through one printer (its caches serve every term), then cut at the
    // terms: the first is `-body` or `body`, each other `- body` or `+ body`.
    let (text, spans) = shown.text_spans(notation, symbols);
    let terms: Vec<(bool, &str)> = spans
        .terms(&text)
        .enumerate()
        .map(|(n, (term, _))| match (n, term.strip_prefix('-')) {
            (0, Some(body)) => (true, body),
            (0, None) => (false, term),
            (_, Some(body)) => (true, body.strip_prefix(' ').unwrap_or(body)),
            (_, None) => (false, term.strip_prefix("+ ").unwrap_or(term)),
        })
        .collect();
    broken(label, &terms, ruler)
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

fn length_cell(length: &Written<Length>, symbols: &Symbols) -> String {
    match &length.value {
        Length::Number(_) => length.text.clone(),
        Length::Symbol(s) => symbols.quantity_name(s, crate::algebra::Syntax::Latex),
    }
}

/// The DH table as (header, rows) of LaTeX math cells, in the file's convention and units.
pub(super) fn dh_cells(mech: &Mechanism, notation: Notation) -> (Vec<String>, Vec<Vec<String>>) {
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
            let a = length_cell(&link.a, mech.symbols());
            let mut d = length_cell(&link.d, mech.symbols());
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
    // The length columns carry the file's unit, when it names one.
    head.extend(header.iter().map(|h| match mech.length_unit() {
        Some(u) if h.starts_with("a_") || h.starts_with("d_") => format!("{h}\\,[\\mathrm{{{u}}}]"),
        _ => h.to_string(),
    }));
    (head, rows)
}

pub(super) fn title(mech: &Mechanism) -> String {
    mech.name().unwrap_or("mechanism").to_owned()
}

/// The standalone page: an 11 point article with 2 cm margins, in two columns for
/// `--columns 2`, with the text width asked for by `--line-width`.
fn preamble(columns: Columns) -> String {
    let (class, geometry) = match columns {
        Columns::One => ("[11pt]", "margin=2cm".to_owned()),
        Columns::Two => ("[11pt,twocolumn]", "margin=2cm".to_owned()),
        Columns::Width(w) => {
            // The width in points at the page's body font; the paper as wide as it needs.
            let points = w.get() * Columns::STANDALONE_POINTS;
            let paper = (points + 2.0 * 72.27 * 2.0 / 2.54).max(614.295);
            (
                "[11pt]",
                format!("paperwidth={paper:.2}pt,textwidth={points:.2}pt,vmargin=2cm"),
            )
        }
    };
    format!(
        "\\documentclass{class}{{article}}\n\\usepackage[{geometry}]{{geometry}}\n\\usepackage{{amsmath}}\n\\allowdisplaybreaks\n"
    )
}

/// A complete LaTeX document around `body`: title, intro, the DH table, body, legend.
pub(super) fn whole_document(
    mech: &Mechanism,
    page: (Document, Columns),
    legend: Vec<String>,
    intro: &str,
    body: &str,
) -> String {
    let mut out = String::new();
    write_document(&mut out, mech, page, &legend, intro, body)
        .expect("writing into a String does not fail");
    out
}

/// [`whole_document`] into any writer.
fn write_document(
    out: &mut impl Write,
    mech: &Mechanism,
    (document, columns): (Document, Columns),
    legend: &[String],
    intro: &str,
    body: &str,
) -> fmt::Result {
    out.write_str(&preamble(columns))?;
    if document == Document::StandaloneWithFigure {
        out.write_str("\\usepackage{tikz}\n")?;
    }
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
    writeln!(out, "\\noindent {TABLE_NOTE}\n")?;
    if let Some(note) = placement_note(mech) {
        writeln!(out, "\\noindent {note}\n")?;
    }
    if document == Document::StandaloneWithFigure {
        write_figure(out, mech)?;
    }
    out.write_str(body)?;
    // \sloppy: a legend line of long unbreakable numbers (a drive train's values) breaks
    // loosely rather than overfull; it ends with the list.
    out.write_str("\n\\noindent where\n\\begin{itemize}\\sloppy\n")?;
    for line in legend {
        writeln!(out, "\\item {line}")?;
    }
    out.write_str("\\end{itemize}\n\\end{document}\n")
}

/// Whether a document's equations are numbered.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Numbering {
    /// One number and `\label` per equation: what a paper cites.
    Equations,
    /// None: the nested form's hundreds of intermediate lines.
    Off,
}

/// `lines` of an `align` (an equation starts `lhs &= …`, continues `&\quad …`) with one number
/// per equation on its last line, labelled from its left-hand side (`(J_{3})_{4,1}` is
/// `eq:J-3-4-1`, `M_{1,2}` is `eq:M-1-2`), unique within `used`.
pub(super) fn numbered(
    lines: &[String],
    used: &mut std::collections::BTreeSet<String>,
    style: &super::Style,
) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(lines.len());
    for (k, line) in lines.iter().enumerate() {
        let ends = lines
            .get(k + 1)
            .is_none_or(|next| !next.starts_with("&\\quad"));
        if !ends {
            out.push(format!("{line} \\nonumber"));
            continue;
        }
        // The equation's first line holds its left-hand side.
        let start = (0..=k)
            .rev()
            .find(|&s| !lines[s].starts_with("&\\quad"))
            .unwrap_or(k);
        let lhs = lines[start].split("&=").next().unwrap_or("");
        let mut key = String::new();
        for c in lhs
            .replace("\\mathrm", "")
            .replace("\\mathit", "")
            .replace("\\bar", "")
            .chars()
        {
            if c.is_ascii_alphanumeric() {
                key.push(c);
            } else if !key.is_empty() && !key.ends_with('-') {
                key.push('-');
            }
        }
        let key = key.trim_end_matches('-').to_owned();
        let mut label = style.label(&key);
        let mut n = 2;
        while !used.insert(label.clone()) {
            label = style.label(&format!("{key}-{n}"));
            n += 1;
        }
        out.push(format!("{line} \\label{{{label}}}"));
    }
    out
}

/// The most lines one `align` holds: TeX measures an `align` whole, and its main memory gives
/// out on a few thousand long lines (the Panda's Coriolis matrix); the numbering runs on.
const ALIGN_LINES: usize = 120;

/// Numbered `lines` as `align` environments of at most [`ALIGN_LINES`] lines each; a long
/// equation goes on in the next one with its `&\\quad` lines (only its last is numbered).
pub(super) fn align_blocks(lines: &[String]) -> String {
    let mut out = String::new();
    let mut block: Vec<&str> = Vec::new();
    for line in lines {
        block.push(line);
        if block.len() >= ALIGN_LINES {
            out += &format!(
                "\\begin{{align}}\n{}\n\\end{{align}}\n",
                block.join(" \\\\\n")
            );
            block.clear();
        }
    }
    if !block.is_empty() {
        out += &format!(
            "\\begin{{align}}\n{}\n\\end{{align}}\n",
            block.join(" \\\\\n")
        );
    }
    out
}

/// The LaTeX of the Jacobian, energy and nested forms: `lines` (already joined) in an
/// `align` (numbered as `numbering` says); with `--standalone`, in a whole document introduced
/// by `what`, with the legend after.
pub(super) fn align(
    report: &Report<'_>,
    lines: &str,
    what: &str,
    numbering: Numbering,
    legend: impl FnOnce() -> Vec<String>,
) -> String {
    let block = match numbering {
        Numbering::Off => format!("\\begin{{align*}}\n{lines}\n\\end{{align*}}\n"),
        Numbering::Equations => {
            let split: Vec<String> = lines.split(" \\\\\n").map(str::to_owned).collect();
            align_blocks(&numbered(
                &split,
                &mut std::collections::BTreeSet::new(),
                &report.style,
            ))
        }
    };
    if !report.style.standalone() {
        return report.style.fragment_header() + &block;
    }
    let mech = report.mechanism;
    let intro = format!(
        "{what}, {} Denavit--Hartenberg convention, {}, derived exactly by dhomega {}.",
        mech.convention().name(),
        super::links_phrase(mech.len()),
        env!("CARGO_PKG_VERSION")
    );
    whole_document(
        mech,
        (report.style.document, report.style.columns),
        legend(),
        &intro,
        &block,
    )
}

pub(super) fn bmatrix(m: &[[Poly; 3]; 3], notation: Notation, symbols: &Symbols) -> String {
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

/// `label^T = [a b c]` when short and it fits `line` ems, else one broken line group per
/// component.
pub(super) fn vector_lines(
    label: &str,
    v: &[Poly; 3],
    notation: Notation,
    symbols: &Symbols,
    ruler: Ruler,
) -> Vec<String> {
    shown_vector_lines(
        label,
        &v.each_ref().map(Shown::Plain),
        notation,
        symbols,
        ruler,
    )
}

/// [`vector_lines`] of components as printed (expanded or compact).
pub(super) fn shown_vector_lines(
    label: &str,
    v: &[Shown<'_>; 3],
    notation: Notation,
    symbols: &Symbols,
    ruler: Ruler,
) -> Vec<String> {
    if v.iter().map(Shown::len).sum::<usize>() <= ROW_FORM_TERMS {
        let cells: Vec<String> = v.iter().map(|s| s.text(notation, symbols)).collect();
        if let Some(row) = fitting_matrix(&format!("{label}^{{T}}"), &[cells], ruler) {
            return vec![row];
        }
    }
    let mut lines = Vec::new();
    for (c, s) in v.iter().enumerate() {
        let comp = if label.starts_with('(') {
            format!("{label}_{{{}}}", AXES[c])
        } else {
            format!("({label})_{{{}}}", AXES[c])
        };
        lines.extend(broken_terms(&comp, s, notation, symbols, ruler));
    }
    lines
}

pub(super) fn row_bmatrix(v: &[Poly; 3], notation: Notation, symbols: &Symbols) -> String {
    let cells: Vec<String> = v.iter().map(|p| inline(p, notation, symbols)).collect();
    format!("\\begin{{bmatrix}} {} \\end{{bmatrix}}", cells.join(" & "))
}

/// The DH table as a Markdown table with `$…$` cells.
pub(super) fn write_markdown_table(out: &mut impl Write, mech: &Mechanism) -> fmt::Result {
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
    writeln!(out, "\n{TABLE_NOTE}")?;
    if let Some(note) = placement_note(mech) {
        writeln!(out, "\n{note}")?;
    }
    Ok(())
}

/// The frames at q = 0 as a centred figure with a caption; a mechanism `draw` refuses (the
/// command refuses `--figure` for it first) gets a comment saying why instead.
fn write_figure(out: &mut impl Write, mech: &Mechanism) -> fmt::Result {
    match crate::draw::figure_at_rest(mech) {
        Ok(tikz) => {
            out.write_str("\\begin{figure}[ht]\n\\centering\n")?;
            out.write_str(&tikz)?;
            writeln!(
                out,
                "\\caption{{{}: the Denavit--Hartenberg frames at $q = 0$ (the table's offsets), isometric view; $z_i$ is {}.}}\n\\end{{figure}}\n",
                escape(&title(mech)),
                match mech.convention() {
                    Convention::Standard => "the axis of joint $i + 1$",
                    Convention::Modified => "the axis of joint $i$",
                }
            )
        }
        Err(e) => writeln!(
            out,
            "% no figure: {}\n",
            crate::escape::latex_comment(&e.to_string())
        ),
    }
}
