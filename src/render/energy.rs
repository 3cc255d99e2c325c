//! `derive --energy`: the rotational kinetic energy T_rot = ½ Σ_jk M_jk Θ̇_j Θ̇_k as the
//! entries of the rotational mass matrix M.

use std::fmt::{self, Write};

use super::latex::broken_terms;
use super::legend::legend;
use super::preset::{Preset, write_legend, write_markdown_legend};
use super::{Format, Report, Shown};
use crate::algebra::{Notation, Poly, Syntax, subscript};
use crate::mechanism::{InertiaValue, Mechanism};

/// What the inertia atoms mean, and which components the file gave.
fn inertia_legend(mech: &Mechanism, notation: Notation) -> Vec<String> {
    let latex = notation.syntax() == Syntax::Latex;
    let ascii = notation.syntax() == Syntax::Ascii;
    let mut lines = vec![if latex {
        "$I_{ab,i}$: link $i$'s inertia tensor about its own frame, $[[I_{xx}\\ I_{xy}\\ I_{xz}]\\ [I_{xy}\\ I_{yy}\\ I_{yz}]\\ [I_{xz}\\ I_{yz}\\ I_{zz}]]$; numbers from the file are inlined exactly".to_owned()
    } else {
        format!(
            "Iab{}: link i's inertia tensor about its own frame, [[Ixx Ixy Ixz] [Ixy Iyy Iyz] [Ixz Iyz Izz]]; numbers from the file are inlined exactly",
            if ascii { "i" } else { "ᵢ" }
        )
    }];
    for (n, link) in mech.links().iter().enumerate() {
        match &link.inertia {
            None => lines.push(format!(
                "link {}: no inertia in the file, all six components symbolic",
                n + 1
            )),
            Some(inertia) => {
                let named: Vec<String> = inertia
                    .entries
                    .iter()
                    .zip(crate::algebra::InertiaComponent::ALL)
                    .filter_map(|(e, c)| {
                        let (sign, name) = match &e.value {
                            InertiaValue::Symbol(s) => ("", s),
                            InertiaValue::Negated(s) => (if latex || ascii { "-" } else { "−" }, s),
                            InertiaValue::Exact(_) => return None,
                        };
                        // The entry and the user's name, spelled (and escaped) by the preset.
                        let p = Preset::new(notation);
                        let entry = if latex {
                            format!("I_{{{},{}}}", c.axes(), n + 1)
                        } else if ascii {
                            format!("I{}{}", c.axes(), n + 1)
                        } else {
                            format!("I{}{}", c.axes(), subscript(n as u32 + 1))
                        };
                        let shown = mech.symbols().quantity_name(name, notation.syntax());
                        Some(p.math(&format!("{entry} = {sign}{shown}")))
                    })
                    .collect();
                if !named.is_empty() {
                    lines.push(format!("link {}: {}", n + 1, named.join(", ")));
                }
            }
        }
    }
    lines
}

/// The entries M_jk with j ≤ k that are printed, 1-based: the nonzero ones whose joints j and k
/// are both among the report's links (`--links` picks rows and columns).
pub(super) fn entries<'m>(
    report: &Report<'_>,
    m: &'m [Vec<Poly>],
) -> impl Iterator<Item = (usize, usize, &'m Poly)> {
    let links = report.links.clone();
    m.iter().enumerate().flat_map(move |(j, row)| {
        let links = links.clone();
        row.iter()
            .enumerate()
            .skip(j)
            .filter(move |(k, entry)| {
                links.contains(&(j + 1)) && links.contains(&(k + 1)) && !entry.is_zero()
            })
            .map(move |(k, entry)| (j + 1, k + 1, entry))
    })
}

pub fn render(format: Format, report: &Report<'_>, m: &[Vec<Poly>]) -> String {
    if format == Format::Json {
        return super::json::energy(report, m);
    }
    let mut out = String::new();
    write(&mut out, format, report, m).expect("writing into a String does not fail");
    out
}

/// [`render`] of the text, LaTeX and Markdown documents into any writer.
pub fn write(
    out: &mut impl Write,
    format: Format,
    report: &Report<'_>,
    m: &[Vec<Poly>],
) -> fmt::Result {
    let mech = report.mechanism;
    let notation = report.style.notation(format);
    let preset = Preset::new(notation);
    let symbols = mech.symbols();
    let compact = report.style.compact();
    let name = mech.name().unwrap_or("mechanism");
    let mut legend_lines = legend(mech, notation);
    legend_lines.extend(inertia_legend(mech, notation));
    match format {
        Format::Text | Format::Ascii => {
            writeln!(
                out,
                "{name}: rotational kinetic energy {} ({} DH, {}; M is symmetric, entries j {} k shown)\n",
                preset.energy_formula(),
                mech.convention().name(),
                super::links_phrase(mech.len()),
                if format == Format::Ascii { "<=" } else { "≤" }
            )?;
            let wrap = match format {
                Format::Text => report.style.wrap,
                _ => super::Wrap::Off,
            };
            for (j, k, entry) in entries(report, m) {
                let label = preset.mass_entry(j, k);
                if wrap == super::Wrap::Off {
                    write!(out, "{label} = ")?;
                    Shown::of(entry, compact).write(out, notation, symbols)?;
                } else {
                    let (text, spans) = Shown::of(entry, compact).text_spans(notation, symbols);
                    super::wrap::write_scalar_spans(out, &label, &text, &spans, wrap)?;
                }
                out.write_char('\n')?;
            }
            out.write_char('\n')?;
            write_legend(out, &legend_lines)
        }
        Format::Latex | Format::Markdown | Format::Json => {
            let latex = Preset::new(Notation::Latex);
            let mut lines = vec!["T_{\\mathrm{rot}} &= \\tfrac{1}{2} \\sum_{j,k} M_{j,k} \\dot{\\Theta}_j \\dot{\\Theta}_k".to_owned()];
            // The whole matrix of the selected joints where it fits the page, else its entries.
            let joints: Vec<usize> = report.links.clone().filter(|j| *j <= m.len()).collect();
            let cells: Vec<Vec<String>> = joints
                .iter()
                .map(|&j| {
                    joints
                        .iter()
                        .map(|&k| {
                            let entry = &m[j.min(k) - 1][j.max(k) - 1];
                            Shown::of(entry, compact).text(notation, symbols)
                        })
                        .collect()
                })
                .collect();
            let matrix = super::latex::fitting_matrix("M", &cells, report.style.ruler());
            if let Some(line) = &matrix {
                lines.push(line.clone());
            }
            for (j, k, entry) in entries(report, m).filter(|_| matrix.is_none()) {
                lines.extend(broken_terms(
                    &latex.mass_entry(j, k),
                    &Shown::of(entry, compact),
                    notation,
                    symbols,
                    report.style.ruler(),
                ));
            }
            let body = lines.join(" \\\\\n");
            if format == Format::Markdown {
                writeln!(
                    out,
                    "# {}: rotational kinetic energy\n\n$$\n\\begin{{aligned}}\n{body}\n\\end{{aligned}}\n$$\n\nwhere\n",
                    crate::escape::markdown(name)
                )?;
                write_markdown_legend(out, &legend_lines)
            } else {
                out.write_str(&super::latex::align(
                    report,
                    &body,
                    "The rotational kinetic energy $T_{\\mathrm{rot}} = \\tfrac{1}{2} \\sum_i \\omega_{i,i}^{T} I_i \\omega_{i,i}$ as the rotational mass matrix $M$ (entries $j \\le k$ of the symmetric $M$)",
                    super::latex::Numbering::Equations,
                    || legend_lines,
                ))
            }
        }
    }
}
