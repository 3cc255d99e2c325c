//! `derive --energy`: the rotational kinetic energy T_rot = ½ Σ_jk M_jk Θ̇_j Θ̇_k as the
//! entries of the rotational mass matrix M.

use std::fmt::Write;

use super::latex::broken_terms;
use super::text::legend;
use super::{Format, Report, Shown};
use crate::algebra::{Notation, Poly, Syntax, subscript};
use crate::mechanism::{InertiaValue, Mechanism};

fn entry_label(j: usize, k: usize, syntax: Syntax) -> String {
    match syntax {
        Syntax::Unicode if j < 10 && k < 10 => {
            format!("M{}{}", subscript(j as u32), subscript(k as u32))
        }
        Syntax::Unicode => format!("M{},{}", subscript(j as u32), subscript(k as u32)),
        Syntax::Ascii => format!("M{j}_{k}"),
        Syntax::Latex => format!("M_{{{j},{k}}}"),
    }
}

/// What the inertia atoms mean, and which components the file gave.
fn inertia_legend(mech: &Mechanism, notation: Notation) -> Vec<String> {
    let latex = notation.syntax() == Syntax::Latex;
    let mut lines = vec![if latex {
        "$I_{ab,i}$: link $i$'s inertia tensor about its own frame, $[[I_{xx}\\ I_{xy}\\ I_{xz}]\\ [I_{xy}\\ I_{yy}\\ I_{yz}]\\ [I_{xz}\\ I_{yz}\\ I_{zz}]]$; numbers from the file are inlined exactly".to_owned()
    } else {
        "Iabᵢ: link i's inertia tensor about its own frame, [[Ixx Ixy Ixz] [Ixy Iyy Iyz] [Ixz Iyz Izz]]; numbers from the file are inlined exactly".to_owned()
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
                    .filter_map(|(e, c)| match &e.value {
                        InertiaValue::Symbol(s) => Some(format!(
                            "I{}{} = {s}",
                            c.axes(),
                            if latex {
                                format!("_{{{}}}", n + 1)
                            } else {
                                subscript(n as u32 + 1)
                            }
                        )),
                        InertiaValue::Exact(_) => None,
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
    let mech = report.mechanism;
    let notation = report.style.notation(format);
    let syntax = notation.syntax();
    let symbols = mech.symbols();
    let compact = report.style.compact;
    fn shown(p: &Poly, compact: bool) -> Shown<'_> {
        Shown::of(p, compact)
    }
    let mut out = String::new();
    let name = mech.name().unwrap_or("mechanism");
    let mut legend_lines = legend(mech, notation);
    legend_lines.extend(inertia_legend(mech, notation));
    match format {
        Format::Text | Format::Ascii => {
            let formula = if syntax == Syntax::Ascii {
                "T_rot = 1/2 sum_i omega_ii^T I_i omega_ii = 1/2 sum_jk M_jk dtheta_j dtheta_k"
            } else {
                "T_rot = ½ Σᵢ ω_iiᵀ I_i ω_ii = ½ Σⱼₖ Mⱼₖ Θ̇ⱼ Θ̇ₖ"
            };
            let _ = writeln!(
                out,
                "{name}: rotational kinetic energy {formula} ({} DH, {} links; M is symmetric, entries j ≤ k shown)\n",
                mech.convention().name(),
                mech.len()
            );
            for (j, k, entry) in entries(report, m) {
                let _ = writeln!(
                    out,
                    "{} = {}",
                    entry_label(j, k, syntax),
                    shown(entry, compact).text(notation, symbols)
                );
            }
            out.push('\n');
            for (n, line) in legend_lines.iter().enumerate() {
                let lead = if n == 0 { "where " } else { "      " };
                let _ = writeln!(out, "{lead}{line}");
            }
        }
        Format::Latex | Format::Markdown => {
            let mut lines = vec!["T_{\\mathrm{rot}} &= \\tfrac{1}{2} \\sum_{j,k} M_{j,k} \\dot{\\Theta}_j \\dot{\\Theta}_k".to_owned()];
            for (j, k, entry) in entries(report, m) {
                lines.extend(broken_terms(
                    &entry_label(j, k, Syntax::Latex),
                    &shown(entry, compact),
                    notation,
                    symbols,
                ));
            }
            let body = lines.join(" \\\\\n");
            if format == Format::Markdown {
                let _ = writeln!(
                    out,
                    "# {}: rotational kinetic energy\n\n$$\n\\begin{{aligned}}\n{body}\n\\end{{aligned}}\n$$\n\nwhere\n",
                    crate::escape::markdown(name)
                );
                for line in legend_lines {
                    let _ = writeln!(out, "- {line}");
                }
            } else {
                out += &super::latex::align(
                    report,
                    &body,
                    "The rotational kinetic energy $T_{\\mathrm{rot}} = \\tfrac{1}{2} \\sum_i \\omega_{i,i}^{T} I_i \\omega_{i,i}$ as the rotational mass matrix $M$ (entries $j \\le k$ of the symmetric $M$)",
                    || legend_lines,
                );
            }
        }
        Format::Json => return super::json::energy(report, m),
    }
    out
}
