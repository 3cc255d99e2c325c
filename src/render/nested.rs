//! `--form nested`: the straight-line program of dependence (20), one named quantity a line.

use std::fmt::{self, Write};

use super::legend::{derivation, legend};
use super::preset::omega_label;
use super::preset::{write_legend, write_markdown_legend};
use super::{Frame, Markup, Preset, Report};
use crate::algebra::{Atom, FactorView, Notation, Symbols, Syntax, write_factor};
use crate::derive::{Operand, Program, Role, Value};
use crate::mechanism::{Convention, Mechanism};

/// The name of statement `k`: `x₃`, `u₃`, `v₃` (`p₃` in Craig's form); `x3`; `x_{3}`.
pub fn statement_name(
    program: &Program,
    k: usize,
    convention: Convention,
    notation: Notation,
) -> String {
    let s = &program.statements()[k];
    let letter = match s.role {
        Role::Input if convention == Convention::Modified => "p",
        Role::Input => "v",
        Role::Shared => "u",
        Role::Component(0) => "x",
        Role::Component(1) => "y",
        Role::Component(_) => "z",
    };
    format!("{letter}{}", Preset::new(notation).index(s.link))
}

fn operand(
    op: Operand,
    program: &Program,
    mech: &Mechanism,
    notation: Notation,
    symbols: &Symbols,
) -> String {
    let mut out = String::new();
    match op {
        Operand::Var(k) => out = statement_name(program, k, mech.convention(), notation),
        Operand::Rate(j) => {
            let _ = write_factor(&mut out, FactorView::Atom(Atom::Rate(j)), notation, symbols);
        }
        Operand::Trig(t, a) => {
            let _ = write_factor(
                &mut out,
                FactorView::Atom(Atom::Trig(t, a)),
                notation,
                symbols,
            );
        }
    }
    out
}

/// A value of ω: `0`, a name, or a negated name.
pub fn value(v: &Value, program: &Program, mech: &Mechanism, notation: Notation) -> String {
    match v {
        None => "0".to_owned(),
        Some(s) => {
            let body = operand(s.operand, program, mech, notation, mech.symbols());
            if s.negative {
                format!("{}{body}", Preset::new(notation).minus())
            } else {
                body
            }
        }
    }
}

/// The right-hand side of statement `k`.
pub fn sum(k: usize, program: &Program, mech: &Mechanism, notation: Notation) -> String {
    let preset = Preset::new(notation);
    let times = preset.times();
    let mut out = String::new();
    for (n, p) in program.statements()[k].sum.iter().enumerate() {
        let m = preset.minus();
        match (n, p.negative) {
            (0, true) => out.push(m),
            (0, false) => {}
            (_, true) => out += &format!(" {m} "),
            (_, false) => out += " + ",
        }
        out += &operand(p.a, program, mech, notation, mech.symbols());
        if let Some(b) = p.b {
            out += times;
            out += &operand(b, program, mech, notation, mech.symbols());
        }
    }
    out
}

/// Text, ASCII, LaTeX or Markdown of the nested form.
pub fn render(
    report: &Report<'_>,
    program: &Program,
    notation: Notation,
    markup: Markup,
) -> String {
    let mut out = String::new();
    write(&mut out, report, program, notation, markup)
        .expect("writing into a String does not fail");
    out
}

/// [`render`] into any writer.
pub fn write(
    out: &mut impl Write,
    report: &Report<'_>,
    program: &Program,
    notation: Notation,
    markup: Markup,
) -> fmt::Result {
    let mech = report.mechanism;
    let syntax = notation.syntax();
    let (mut muls, mut adds) = (0u64, 0u64);
    for s in program.statements() {
        muls += s.sum.iter().filter(|p| p.b.is_some()).count() as u64;
        adds += s.sum.len().saturating_sub(1) as u64;
    }
    let mut lines: Vec<String> = Vec::new();
    let mut next = 0;
    for (i, omega) in program.omegas().iter().enumerate() {
        let link = i + 1;
        while next < program.statements().len() && program.statements()[next].link == link {
            let name = statement_name(program, next, mech.convention(), notation);
            let rhs = sum(next, program, mech, notation);
            lines.push(format!("{name}{}{rhs}", Preset::new(notation).equals()));
            next += 1;
        }
        if report.links.contains(&link) {
            let comps: Vec<String> = omega
                .iter()
                .map(|v| value(v, program, mech, notation))
                .collect();
            let label = omega_label(link, Frame::Link, notation);
            lines.push(match syntax {
                Syntax::Latex => format!(
                    "{label}^{{T}} &= \\begin{{bmatrix}} {} \\end{{bmatrix}}",
                    comps.join(" & ")
                ),
                _ => format!("{label} = [{}]", comps.join(", ")),
            });
        }
    }
    let name = mech.name().unwrap_or("mechanism");
    let what = match syntax {
        Syntax::Ascii => "omega_i = omega_ii",
        _ => "ω_ii",
    };
    let header = format!(
        "{name}: {what} of link i in its own frame, nested form ({} DH, {}, {}; {muls} multiplications, {adds} additions)",
        mech.convention().name(),
        super::links_phrase(mech.len()),
        derivation(
            report,
            match syntax {
                Syntax::Ascii => Notation::Ascii,
                _ => Notation::Unicode,
            }
        ),
    );
    match syntax {
        Syntax::Latex => {
            let body = lines.join(" \\\\\n");
            if markup == Markup::Markdown {
                writeln!(
                    out,
                    "# {}\n\nNested form of $\\omega_{{i,i}}$: {muls} multiplications, {adds} additions.\n",
                    crate::escape::markdown(name)
                )?;
                writeln!(
                    out,
                    "$$\n\\begin{{aligned}}\n{body}\n\\end{{aligned}}\n$$\n\nwhere\n"
                )?;
                write_markdown_legend(out, &legend(mech, notation))
            } else {
                let what = format!(
                    "The nested form of $\\omega_{{i,i}}$, the angular velocity of link $i$ in its own frame: {muls} multiplications, {adds} additions"
                );
                out.write_str(&super::latex::align(
                    report,
                    &body,
                    &what,
                    super::latex::Numbering::Off,
                    || legend(mech, notation),
                ))
            }
        }
        _ => {
            writeln!(out, "{header}\n")?;
            for line in lines {
                writeln!(out, "{line}")?;
            }
            out.write_char('\n')?;
            write_legend(out, &legend(mech, notation))
        }
    }
}
