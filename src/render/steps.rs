//! `derive --steps`: the recursion link by link as Section 4 of the paper shows it, for teaching.

use std::fmt::{self, Write};

use super::Frame;
use super::preset::{omega_label, written_angle};
use crate::algebra::{Notation, Poly, subscript};
use crate::derive::{Step, Vec3};
use crate::mechanism::{AngleValue, Convention, Mechanism};

/// Columns as a terminal shows them: combining marks (the dot of Θ̇) take no room.
fn width(s: &str) -> usize {
    s.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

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

fn show(p: &Poly, mech: &Mechanism, n: Notation) -> String {
    p.display(n, mech.symbols()).to_string()
}

fn row_vector(v: &Vec3, mech: &Mechanism, n: Notation) -> String {
    let cells: Vec<String> = v.iter().map(|p| show(p, mech, n)).collect();
    format!("[{}]", cells.join("  "))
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
            "note: the paper prints this result as [−Θ̇₂ s₂  Θ̇₂  Θ̇₁ c₂]; the product gives −Θ̇₁ s₂,",
            "      as does the paper's own i = 3 step, which starts from [−Θ̇₁ s₂  Θ̇₂  Θ̇₁ c₂ + Θ̇₃].",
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

pub fn render(mech: &Mechanism, steps: &[Step], n: Notation) -> String {
    let mut out = String::new();
    write(&mut out, mech, steps, n).expect("writing into a String does not fail");
    out
}

/// [`render`] into any writer.
pub fn write(out: &mut impl Write, mech: &Mechanism, steps: &[Step], n: Notation) -> fmt::Result {
    let standard = mech.convention() == Convention::Standard;
    writeln!(
        out,
        "{}: ω_ii step by step ({} DH, {})",
        mech.name().unwrap_or("mechanism"),
        mech.convention().name(),
        if standard {
            "dependence (20): ω_iiᵀ = (ω_{i−1,i−1} + ω_{i,i−1})ᵀ · B_i, ω_{i,i−1} = [0 0 Θ̇_i]ᵀ"
        } else {
            "ω_iiᵀ = ω_{i−1,i−1}ᵀ · R_i + [0 0 Θ̇_i], R_i = Rx(α_{i−1}) Rz(θ_i); αᵢ below is the twist in row i, Craig's α_{i−1}"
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
        writeln!(out, "i = {i}, α{sub} = {alpha}:")?;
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
                "  {this}ᵀ = {row} · {name}{sub} + [0  0  Θ̇{sub}] = {result}"
            )?;
        }
        for note in paper_notes(mech, i) {
            writeln!(out, "  {note}")?;
        }
    }
    Ok(())
}
