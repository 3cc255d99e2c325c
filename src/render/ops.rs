//! The text report of `dhomega ops`: Tables 1 and 2, measured counts, the nested form's counts.

use std::fmt::{self, Write};

use crate::ops::{Count, RouteCounts};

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
