//! `derive --steps`: the recursion link by link as Section 4 of the paper shows it, for teaching.

use std::fmt::{self, Write};

use super::latex::{
    ROW_FORM_TERMS, bmatrix, row_bmatrix, shown_vector_lines, title, vector_lines, whole_document,
};
use super::legend::legend;
use super::preset::{omega_label, written_angle};
use super::{Collect, Document, Folding, Frame, Markup, Shown, Style};
use crate::algebra::{FactorView, Notation, Poly, Trig, expand_trig, subscript, write_factor};
use crate::derive::{Step, Vec3};
use crate::mechanism::{AngleValue, Convention, Mechanism};

use super::wrap::columns as width;

fn pad_left(s: &str, w: usize) -> String {
    format!("{}{s}", " ".repeat(w.saturating_sub(width(s))))
}

/// A matrix as lines with tall brackets, columns right-aligned.
pub fn matrix_rows(cells: &[Vec<String>]) -> Vec<String> {
    let columns = cells.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|c| {
            cells
                .iter()
                .map(|r| r.get(c).map_or(0, |s| width(s)))
                .max()
                .unwrap_or(1)
        })
        .collect();
    let n = cells.len();
    cells
        .iter()
        .enumerate()
        .map(|(r, row)| {
            let (open, close) = match (r, n) {
                (_, 1) => ('[', ']'),
                (0, _) => ('⎡', '⎤'),
                (r, n) if r == n - 1 => ('⎣', '⎦'),
                _ => ('⎢', '⎥'),
            };
            let body: Vec<String> = (0..columns)
                .map(|c| pad_left(row.get(c).map_or("", String::as_str), widths[c]))
                .collect();
            format!("{open} {} {close}", body.join("  "))
        })
        .collect()
}

/// A 3×3 matrix as three lines with tall brackets, columns right-aligned.
pub fn matrix_lines(cells: &[[String; 3]; 3]) -> [String; 3] {
    let rows: Vec<Vec<String>> = cells.iter().map(|r| r.to_vec()).collect();
    let lines = matrix_rows(&rows);
    [lines[0].clone(), lines[1].clone(), lines[2].clone()]
}

/// ω_ii folded into the compact notation `derive` prints, with the identities that fold it:
/// every angle sum it uses (s₂₃ = s₂ c₃ + c₂ s₃) and whether sin² + cos² = 1 took part.
struct Folded<'a> {
    shown: [Shown<'a>; 3],
    sums: Vec<(Trig, Vec<(u32, i8)>)>,
    pythagoras: bool,
}

/// `None` when what `derive` prints is the expanded product itself.
fn folded(omega: &Vec3, folding: Folding, collect: Collect) -> Option<Folded<'_>> {
    let shown = omega
        .each_ref()
        .map(|p| Shown::of(p, folding == Folding::Compact));
    let mut sums: Vec<(Trig, Vec<(u32, i8)>)> = Vec::new();
    let mut pythagoras = false;
    for (s, p) in shown.iter().zip(omega) {
        if let Shown::Compact(c) = s {
            for term in c.terms() {
                for (f, _) in term.factors() {
                    if let FactorView::ThetaSum(t, parts) = f
                        && !sums.iter().any(|(u, q)| *u == t && q == parts)
                    {
                        sums.push((t, parts.to_vec()));
                    }
                }
            }
            if c.expand().ok().as_ref() != Some(p) {
                pythagoras = true;
            }
        }
    }
    // The formula `derive` prints: with its sums gathered when it gathers them.
    let shown = match collect {
        Collect::Rates => shown.map(Shown::collected),
        Collect::Off => shown,
    };
    let gathered = shown.iter().any(|s| matches!(s, Shown::Collected(_)));
    if sums.is_empty() && !pythagoras && !gathered {
        return None;
    }
    Some(Folded {
        shown,
        sums,
        pythagoras,
    })
}

impl Folded<'_> {
    /// The identities, each as `lhs = rhs` in `n`: `s₂₃ = s₂ c₃ + c₂ s₃`, `sⱼ² + cⱼ² = 1`.
    fn identities(&self, mech: &Mechanism, n: Notation) -> Vec<String> {
        let mut out: Vec<String> = self
            .sums
            .iter()
            .map(|(t, parts)| {
                let mut lhs = String::new();
                let _ = write_factor(&mut lhs, FactorView::ThetaSum(*t, parts), n, mech.symbols());
                let rhs = expand_trig(*t, parts)
                    .map(|p| show(&p, mech, n))
                    .unwrap_or_default();
                format!("{lhs} = {rhs}")
            })
            .collect();
        if self.pythagoras {
            out.push(match n.syntax() {
                crate::algebra::Syntax::Latex => "s_{j}^{2} + c_{j}^{2} = 1".to_owned(),
                _ => "sⱼ² + cⱼ² = 1".to_owned(),
            });
        }
        out
    }
}

fn show(p: &Poly, mech: &Mechanism, n: Notation) -> String {
    p.display(n, mech.symbols()).to_string()
}

fn row_vector(v: &Vec3, mech: &Mechanism, n: Notation) -> String {
    let cells: Vec<String> = v.iter().map(|p| show(p, mech, n)).collect();
    // Components apart by a comma: a sum inside one has spaces of its own.
    format!("[{}]", cells.join(", "))
}

/// Notes where the paper's printed Section 4 differs from what is computed here, for
/// the mechanisms of its Fig. 1 and Table 3 (standard DH, revolute, α₁ = −90°, α₂ = 90°).
pub fn paper_notes(mech: &Mechanism, link: usize) -> Vec<&'static str> {
    paper_note_kind(mech, link).map_or(Vec::new(), |k| NOTES[k].0.to_vec())
}

/// The same notes in LaTeX, one paragraph each.
pub fn paper_notes_latex(mech: &Mechanism, link: usize) -> Option<&'static str> {
    paper_note_kind(mech, link).map(|k| NOTES[k].1)
}

const NOTES: [(&[&str], &str); 3] = [
    (
        &[
            "note: the paper prints this result as [−Θ̇₂ s₂, Θ̇₂, Θ̇₁ c₂]; the product gives −Θ̇₁ s₂,",
            "      as does the paper's own i = 3 step, which starts from [−Θ̇₁ s₂, Θ̇₂, Θ̇₁ c₂ + Θ̇₃].",
        ],
        "Note: the paper prints this result as $[-\\dot{\\Theta}_2 s_2\\ \\dot{\\Theta}_2\\ \\dot{\\Theta}_1 c_2]$; the product gives $-\\dot{\\Theta}_1 s_2$, as does the paper's own $i = 3$ step, which starts from $[-\\dot{\\Theta}_1 s_2\\ \\dot{\\Theta}_2\\ \\dot{\\Theta}_1 c_2 + \\dot{\\Theta}_3]$.",
    ),
    (
        &["note: this B₃ (α₃ = 0) is the one Section 4 prints, although Table 3 prints α₃ = 90°."],
        "Note: this $B_3$ ($\\alpha_3 = 0$) is the one Section 4 prints, although Table 3 prints $\\alpha_3 = 90^\\circ$.",
    ),
    (
        &[
            "note: Table 3 prints α₃ = 90° as used here, but Section 4 computes with",
            "      B₃ = [c₃ −s₃ 0; s₃ c₃ 0; 0 0 1], the block of α₃ = 0 (see stepniewski-2001-fig1.toml).",
        ],
        "Note: Table 3 prints $\\alpha_3 = 90^\\circ$ as used here, but Section 4 computes with $B_3 = [c_3\\ {-s_3}\\ 0;\\ s_3\\ c_3\\ 0;\\ 0\\ 0\\ 1]$, the block of $\\alpha_3 = 0$ (see \\texttt{stepniewski-2001-fig1.toml}).",
    ),
];

fn paper_note_kind(mech: &Mechanism, link: usize) -> Option<usize> {
    let twist = |row: usize| match mech.link(row).alpha.value {
        AngleValue::QuarterTurns(k) => Some(k),
        _ => None,
    };
    let is_paper = mech.convention() == Convention::Standard
        && mech.len() == 3
        && (1..=3).all(|r| mech.rate(r).is_some() && mech.link(r).theta.value.is_zero())
        && twist(1) == Some(-1)
        && twist(2) == Some(1);
    if !is_paper {
        return None;
    }
    match (link, twist(3)) {
        (2, _) => Some(0),
        (3, Some(0)) => Some(1),
        (3, Some(1)) => Some(2),
        _ => None,
    }
}

pub fn text(mech: &Mechanism, steps: &[Step], n: Notation, style: Style) -> String {
    let mut out = String::new();
    write(&mut out, mech, steps, n, style).expect("writing into a String does not fail");
    out
}

/// [`text`] into any writer.
pub fn write(
    out: &mut impl Write,
    mech: &Mechanism,
    steps: &[Step],
    n: Notation,
    style: Style,
) -> fmt::Result {
    let standard = mech.convention() == Convention::Standard;
    writeln!(
        out,
        "{}: ω_ii step by step ({} DH, {})",
        mech.name().unwrap_or("mechanism"),
        mech.convention().name(),
        if standard {
            "dependence (20): ω_iiᵀ = (ω_{i−1,i−1} + ω_{i,i−1})ᵀ · B_i, ω_{i,i−1} = [0 0 Θ̇_i]ᵀ"
        } else {
            "ω_iiᵀ = ω_{i−1,i−1}ᵀ · R_i + [0 0 Θ̇_i], R_i = Rx(α_{i−1}) Rz(θ_i), α_{i−1} the twist in row i"
        }
    )?;
    for step in steps {
        let i = step.link;
        let sub = subscript(i as u32);
        let prev = if i == 1 {
            "ω₀₀".to_owned()
        } else {
            omega_label(i - 1, Frame::Link, n)
        };
        let this = omega_label(i, Frame::Link, n);
        let link = mech.link(i);
        let alpha = match &link.alpha.value {
            AngleValue::Symbol(s) => s.clone(),
            _ => written_angle(&link.alpha, mech.angle_unit(), n),
        };
        let name = if standard { "B" } else { "R" };
        out.write_char('\n')?;
        // Row i's twist: α_i, or Craig's α_{i−1} in a modified table.
        let twist = subscript(mech.symbols().twist_index(i as u32));
        writeln!(out, "i = {i}, α{twist} = {alpha}:")?;
        let cells: [[String; 3]; 3] =
            std::array::from_fn(|r| std::array::from_fn(|c| show(&step.block[r][c], mech, n)));
        let lines = matrix_lines(&cells);
        let lead = format!("  {name}{sub} = ");
        for (r, line) in lines.iter().enumerate() {
            let prefix = if r == 1 {
                lead.clone()
            } else {
                " ".repeat(width(&lead))
            };
            writeln!(out, "{prefix}{line}")?;
        }
        let row = row_vector(&step.row, mech, n);
        let result = row_vector(&step.omega, mech, n);
        if standard {
            let joint_rate = if i < 10 {
                format!("ω{sub}{}", subscript(i as u32 - 1))
            } else {
                format!("ω{sub},{}", subscript(i as u32 - 1))
            };
            writeln!(out, "  ({prev} + {joint_rate})ᵀ = {row}")?;
            writeln!(out, "  {this}ᵀ = {row} · {name}{sub} = {result}")?;
        } else {
            writeln!(out, "  {prev}ᵀ = {row}")?;
            writeln!(
                out,
                "  {this}ᵀ = {row} · {name}{sub} + [0, 0, Θ̇{sub}] = {result}"
            )?;
        }
        // The compacting identities, then the formula `derive` prints.
        if let Some(f) = folded(&step.omega, style.folding, style.collect) {
            let identities = f.identities(mech, n);
            if !identities.is_empty() {
                writeln!(out, "  with {}:", identities.join(", "))?;
            }
            let cells: Vec<String> = f.shown.iter().map(|s| s.text(n, mech.symbols())).collect();
            writeln!(out, "  {this}ᵀ = [{}]", cells.join(", "))?;
        }
        for note in paper_notes(mech, i) {
            writeln!(out, "  {note}")?;
        }
    }
    Ok(())
}

/// `--steps` in LaTeX or Markdown: for each link B_i, the row vector, the product and the result.
pub fn latex(
    mech: &Mechanism,
    steps: &[Step],
    notation: Notation,
    markup: Markup,
    document: Document,
    style: Style,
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
            // One `align*` holds them all: its label column is the widest of their labels.
            let ruler = style
                .ruler()
                .beside(&format!("({row_label})_{{x}}"))
                .beside(&format!("({this})_{{x}}"));
            let mut lines = vec![format!("{block}_{{{i}}} &= {b}")];
            lines.extend(vector_lines(
                &row_label, &step.row, notation, symbols, ruler,
            ));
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
                lines.extend(vector_lines(&this, &step.omega, notation, symbols, ruler));
            }
            if let Some(f) = folded(&step.omega, style.folding, style.collect) {
                let identities = f.identities(mech, notation);
                if !identities.is_empty() {
                    lines.push(format!("&\\text{{with }} {}", identities.join(",\\quad ")));
                }
                lines.extend(shown_vector_lines(
                    &this, &f.shown, notation, symbols, ruler,
                ));
            }
            let twist = mech.symbols().twist_index(i as u32);
            if markdown {
                writeln!(body, "### i = {i}, $\\alpha_{{{twist}}} = {alpha}$\n")?;
                writeln!(
                    body,
                    "$$\n\\begin{{aligned}}\n{}\n\\end{{aligned}}\n$$\n",
                    lines.join(" \\\\\n")
                )?;
            } else {
                writeln!(
                    body,
                    "\\paragraph{{$i = {i}$, $\\alpha_{{{twist}}} = {alpha}$.}}"
                )?;
                writeln!(
                    body,
                    "\\begin{{align*}}\n{}\n\\end{{align*}}",
                    lines.join(" \\\\\n")
                )?;
            }
            if let Some(note) = paper_notes_latex(mech, i) {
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
    if document.standalone() {
        whole_document(
            mech,
            (document, style.columns),
            legend(mech, notation),
            &intro,
            &body,
        )
    } else {
        body
    }
}
