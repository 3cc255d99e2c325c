//! The text report of `dhomega ops`: Tables 1 and 2, measured counts, the nested form's counts.

use std::fmt::{self, Write};

use crate::ops::{Count, DynamicsCounts, RouteCounts};

/// Everything `ops` reports.
pub struct OpsReport<'a> {
    pub paper: Vec<RouteCounts>,
    pub table2: Vec<RouteCounts>,
    pub measured: Vec<RouteCounts>,
    /// The mechanism's name, its nested form's per-link counts, and its sin/cos evaluations.
    pub nested: Option<(&'a str, Vec<Count>, u64)>,
}

fn cell(c: &Count) -> String {
    if c.div > 0 {
        format!("{}/{} +{} div", c.add, c.mul, c.div)
    } else {
        format!("{}/{}", c.add, c.mul)
    }
}

fn table(out: &mut impl Write, rows: &[RouteCounts]) -> fmt::Result {
    writeln!(
        out,
        "{:>5}  {:>16}  {:>12}  {:>10}",
        "i", "(1)+(2)", "(13)", "(20)"
    )?;
    for r in rows {
        writeln!(
            out,
            "{:>5}  {:>16}  {:>12}  {:>10}",
            r.i,
            cell(&r.classic),
            cell(&r.dep13),
            cell(&r.dep20)
        )?;
    }
    Ok(())
}

pub fn render_text(report: &OpsReport<'_>) -> String {
    let mut out = String::new();
    write_text(&mut out, report).expect("writing into a String does not fail");
    out
}

/// [`render_text`] into any writer.
pub fn write_text(out: &mut impl Write, report: &OpsReport<'_>) -> fmt::Result {
    out.write_str("Operations to obtain ω_ii of link i, as additions/multiplications\n\n")?;
    out.write_str("The paper's Table 1 (its formulas):\n")?;
    table(out, &report.paper)?;
    out.write_str("\nThe paper's Table 2:\n")?;
    table(out, &report.table2)?;
    out.write_str(
        "\nMeasured in dhomega's own implementation of each route, on general dense 3×3 blocks\n",
    )?;
    out.write_str("(structural zeros of ω_{i,i−1} = [0 0 Θ̇_i] and ω_00 skipped; (1)+(2) inverts by adjugate over determinant):\n")?;
    table(out, &report.measured)?;
    if let Some((name, links, trig)) = &report.nested {
        writeln!(
            out,
            "\nThe nested form of {name} (zeros and ±1 entries of B_i exploited, the shared difference factored):"
        )?;
        let mut total = Count::default();
        for (i, c) in links.iter().enumerate() {
            writeln!(
                out,
                "link {}: {} additions, {} multiplications",
                i + 1,
                c.add,
                c.mul
            )?;
            total.add += c.add;
            total.mul += c.mul;
        }
        writeln!(
            out,
            "total: {} additions, {} multiplications, {} sin/cos evaluations",
            total.add, total.mul, trig
        )?;
    }
    Ok(())
}

fn total(counts: &[Count]) -> Count {
    counts.iter().fold(Count::default(), |t, c| Count {
        add: t.add + c.add,
        mul: t.mul + c.mul,
        div: t.div + c.div,
    })
}

/// `part` as a share of `whole`, to a tenth of a percent (so that 248 of 495 reads 50.1%,
/// not a rounded 50% that would pass for half).
fn percent(part: u64, whole: u64) -> String {
    if whole == 0 {
        "-".to_owned()
    } else {
        format!("{:.1}%", 100.0 * part as f64 / whole as f64)
    }
}

/// `ops FILE --dynamics`: the nested Newton–Euler program's cost per link beside the general
/// algorithm's on dense data, and the totals of the other three generated functions.
pub fn dynamics_text(name: &str, c: &DynamicsCounts) -> String {
    let mut out = String::new();
    write_dynamics(&mut out, name, c).expect("writing into a String does not fail");
    out
}

fn write_dynamics(out: &mut impl Write, name: &str, c: &DynamicsCounts) -> fmt::Result {
    writeln!(
        out,
        "Operations of the equations of motion of {name}, as additions/multiplications\n"
    )?;
    out.write_str("inverse_dynamics, link by link: the nested form (the recursive Newton–Euler\n")?;
    out.write_str(
        "program dhomega generates: zeros, ±1 and constants folded, repeated lines shared)\n",
    )?;
    out.write_str("beside the general algorithm on dense 3×3 rotations, 3-vectors and inertias\n")?;
    out.write_str("(Craig's equations 6.45–6.53; only the joint axis [0 0 1] is structural):\n")?;
    writeln!(out, "{:>5}  {:>12}  {:>12}", "link", "nested", "dense")?;
    for (i, (a, b)) in c.inverse_dynamics.iter().zip(&c.dense).enumerate() {
        writeln!(out, "{:>5}  {:>12}  {:>12}", i + 1, cell(a), cell(b))?;
    }
    let (a, b) = (total(&c.inverse_dynamics), total(&c.dense));
    writeln!(out, "{:>5}  {:>12}  {:>12}", "total", cell(&a), cell(&b))?;
    writeln!(
        out,
        "The nested form takes {} of the additions and {} of the multiplications, and {} sin/cos evaluations.",
        percent(a.add, b.add),
        percent(a.mul, b.mul),
        c.sin_cos
    )?;
    if c.setup.add + c.setup.mul > 0 {
        writeln!(
            out,
            "Not counted above: {} for the values fixed for a robot (the grouped inertial\nparameters and the like), which the generated parameters() computes once.",
            cell(&c.setup)
        )?;
    }
    out.write_str("\nThe other generated functions, in all:\n")?;
    for (what, k) in [
        ("gravity(q)", &c.gravity),
        ("mass_matrix(q)", &c.mass_matrix),
        ("coriolis(q, qd)", &c.coriolis),
    ] {
        writeln!(out, "{what:>16}  {:>12}", cell(k))?;
    }
    Ok(())
}
