//! The teaching page: one self-contained HTML file (no network, no server) with the DH table,
//! a drawing that follows one slider per joint, every ω_ii and the steps of dependence (20) as
//! MathML, and a live numeric panel fed by the generated JavaScript `omega` and `frames`.

use std::fmt::Write;

use super::latex::{bmatrix, dh_cells, row_bmatrix, title};
use super::mathml::{self, MathMlError};
use super::preset::omega_label;
use super::{Frame, Shown};
use crate::algebra::{Notation, Poly};
use crate::derive::Step;
use crate::escape::xml;
use crate::mechanism::{AngleUnit, Convention, JointKind, Mechanism};

/// The largest page written by default, in bytes: a browser opens it at once, and a closed
/// form past it is unreadable anyway.
pub const MAX_PAGE_BYTES: u64 = 8 << 20;

/// What the page shows besides the mechanism.
pub struct Page<'a> {
    pub mechanism: &'a Mechanism,
    /// The steps of the links shown as formulas; each holds its ω_ii.
    pub steps: &'a [Step],
    /// The generated `omega(q, qd, …)` of every link and the symbols of its parameters.
    pub omega_js: &'a str,
    pub omega_params: Vec<String>,
    /// The generated `frames(q, …)` and the symbols of its parameters.
    pub frames_js: &'a str,
    pub frames_params: Vec<String>,
    /// Every symbol that places a frame or enters ω, with its starting value and whether it
    /// is an angle (in the file's unit).
    pub symbols: Vec<(String, f64, bool)>,
    /// The drawing's scale: the chain's reach, and its frames' axis length (file units).
    pub reach: f64,
    pub axis_length: f64,
    /// A prismatic slider's range, ± this.
    pub slide_range: f64,
    /// The most bytes the page may take.
    pub max_bytes: u64,
    /// The equations of motion, when the file gives inertial data.
    pub dynamics: Option<PageDynamics<'a>>,
}

/// The most links whose mass matrix the page shows as a table of numbers.
pub const MASS_TABLE_LINKS: usize = 12;

/// The dynamics part of the page: G(q) as formulas, τ and G (and M) as numbers.
pub struct PageDynamics<'a> {
    /// The generated `inverse_dynamics(q, qd, qdd, …)` and `gravity(q, …)`.
    pub js: &'a str,
    /// The symbols of their parameters, in order.
    pub params: Vec<String>,
    /// The code has `parameters(…)`, which turns `params` into the array `par` that
    /// the functions take.
    pub setup: bool,
    /// The code has `mass_matrix(q, …)` too, and the page shows M(q) as a table.
    pub mass: bool,
    /// The mechanism has a drive train: the code has `friction(qd, …)`, the τ table a
    /// column F_j, and τ and M include the drive train.
    pub friction: bool,
    /// G(q) = ∂V/∂q, one polynomial per joint; `None` when its closed form passes the budget
    /// (the numbers are shown all the same).
    pub gravity: Option<&'a [Poly]>,
}

/// Why the page could not be written.
#[derive(Debug)]
pub enum PageError {
    MathMl(MathMlError),
    /// The page would pass its `max_bytes`.
    TooLarge(u64),
}

impl std::fmt::Display for PageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PageError::MathMl(e) => e.fmt(f),
            PageError::TooLarge(bytes) => write!(f, "the page would take {bytes} bytes"),
        }
    }
}

impl std::error::Error for PageError {}

impl From<MathMlError> for PageError {
    fn from(e: MathMlError) -> PageError {
        PageError::MathMl(e)
    }
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:72rem;margin:1rem auto;padding:0 1rem;color:#222;line-height:1.45}
h1{font-size:1.6rem}h2{font-size:1.2rem;margin-top:2rem;border-bottom:1px solid #ccc}
table{border-collapse:collapse}td,th{padding:.2rem .6rem;text-align:center}
#dh th,#dh td{border-bottom:1px solid #ddd}
#live{display:flex;flex-wrap:wrap;gap:1.5rem;align-items:flex-start}
#drawing{border:1px solid #ccc;background:#fff}
#controls label{display:block;white-space:nowrap;margin:.15rem 0}
#controls input[type=range]{width:14rem;vertical-align:middle}
#controls input[type=number]{width:6rem}
#numbers td{font-family:ui-monospace,monospace;text-align:right}
.formula{overflow-x:auto;margin:.5rem 0}
details{margin:.4rem 0}summary{cursor:pointer}
math{font-size:1.1em}";

/// The whole page.
pub fn page(p: &Page<'_>) -> Result<String, PageError> {
    let mech = p.mechanism;
    // Each ω is written three times (its formula, its step, the next step's input) at about
    // twice LaTeX's bytes: refused here before a huge page is built only to be refused.
    let gravity = p
        .dynamics
        .iter()
        .flat_map(|d| d.gravity.into_iter().flatten());
    let estimate =
        super::estimated_bytes(super::Format::Latex, p.steps.iter().flat_map(|s| &s.omega))
            .saturating_mul(6)
            .saturating_add(
                super::estimated_bytes(super::Format::Latex, gravity).saturating_mul(2),
            );
    if estimate > p.max_bytes {
        return Err(PageError::TooLarge(estimate));
    }
    let symbols = mech.symbols();
    let n = mech.len();
    let name = xml(&title(mech));
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{name}: angular velocities (dhomega)</title>\n<style>\n{STYLE}\n</style>\n</head>\n<body>\n<h1>{name}</h1>\n"
    );
    let _ = writeln!(
        out,
        "<p>The angular velocity ω<sub>ii</sub> of every link in its own frame, {} Denavit–Hartenberg convention, {}, derived exactly by dhomega {} with dependence (20) of Stepniewski (2001). This page works offline: everything it needs is in this file.</p>",
        mech.convention().name(),
        super::links_phrase(n),
        env!("CARGO_PKG_VERSION")
    );
    out += "<noscript><p><strong>The drawing and the numbers need JavaScript; the formulas below do not.</strong></p></noscript>\n";

    // The DH table, its cells as MathML.
    out += "<h2>Denavit–Hartenberg table</h2>\n<table id=\"dh\">\n<tr>";
    let (head, rows) = dh_cells(mech, Notation::Latex);
    for (k, h) in head.iter().enumerate() {
        let cell = if k == 1 { xml(h) } else { mathml::inline(h)? };
        let _ = write!(out, "<th>{cell}</th>");
    }
    out += "</tr>\n";
    for row in &rows {
        out += "<tr>";
        for (k, c) in row.iter().enumerate() {
            let cell = if k == 1 { xml(c) } else { mathml::inline(c)? };
            let _ = write!(out, "<td>{cell}</td>");
        }
        out += "</tr>\n";
    }
    out += "</table>\n";
    let _ = writeln!(out, "<p>{}</p>", legend_line(super::latex::TABLE_NOTE)?);
    if let Some(note) = super::latex::placement_note(mech) {
        let _ = writeln!(out, "<p>{}</p>", legend_line(&note)?);
    }

    // The live part: drawing, controls, numbers.
    out += "<h2>The mechanism at a configuration</h2>\n<div id=\"live\">\n";
    out += "<svg id=\"drawing\" xmlns=\"http://www.w3.org/2000/svg\" width=\"520\" height=\"520\" viewBox=\"0 0 520 520\" font-family=\"sans-serif\" role=\"img\" aria-label=\"the mechanism's frames\"></svg>\n";
    out += "<div id=\"controls\">\n<p>Joint variables";
    out += match mech.angle_unit() {
        AngleUnit::Degree => " (degrees",
        AngleUnit::Radian => " (radians",
    };
    if mech.links().iter().any(|l| l.joint == JointKind::Prismatic) {
        out += "; a prismatic joint's in the file's length unit";
    }
    out += "):</p>\n";
    let turn = match mech.angle_unit() {
        AngleUnit::Degree => 180.0,
        AngleUnit::Radian => std::f64::consts::PI,
    };
    for (j, link) in mech.links().iter().enumerate() {
        let i = j + 1;
        // The file's limits where it gives them (a revolute joint's in its angle unit).
        let (lo, hi) = match (link.joint, &link.limits) {
            (JointKind::Revolute, Some(l)) => {
                let unit = turn / std::f64::consts::PI;
                (l.lower * unit, l.upper * unit)
            }
            (JointKind::Prismatic, Some(l)) => (l.lower, l.upper),
            (JointKind::Revolute, None) => (-turn, turn),
            (JointKind::Prismatic, None) => (-p.slide_range, p.slide_range),
        };
        // A range is a control's, not a formula's: a degree's float noise (119.99999999999999
        // for "120deg") rounded away.
        let tidy = |x: f64| (x * 1e9).round() / 1e9;
        let (lo, hi) = match link.limits {
            Some(_) => (tidy(lo), tidy(hi)),
            None => (lo, hi),
        };
        let start = 0.0f64.clamp(lo, hi);
        let letter = match link.joint {
            JointKind::Revolute => "q",
            JointKind::Prismatic => "d",
        };
        let _ = writeln!(
            out,
            "<label>{letter}<sub>{i}</sub> <input type=\"range\" id=\"q{i}\" min=\"{lo:?}\" max=\"{hi:?}\" step=\"any\" value=\"{start}\"> <output id=\"q{i}-value\">{start}</output></label>"
        );
    }
    out += "<p>Joint rates:</p>\n";
    for (j, link) in mech.links().iter().enumerate() {
        let i = j + 1;
        let letter = match link.joint {
            JointKind::Revolute => "q̇",
            JointKind::Prismatic => "ḋ",
        };
        let _ = writeln!(
            out,
            "<label>{letter}<sub>{i}</sub> <input type=\"number\" id=\"qd{i}\" step=\"any\" value=\"1\"></label>"
        );
    }
    if !p.symbols.is_empty() {
        out += "<p>Symbols of the file:</p>\n";
        for (k, (symbol, value, angle)) in p.symbols.iter().enumerate() {
            let _ = writeln!(
                out,
                "<label>{} <input type=\"number\" id=\"symbol-{k}\" step=\"any\" value=\"{value:?}\">{}</label>",
                xml(symbol),
                if *angle { " (an angle)" } else { "" }
            );
        }
    }
    out += "</div>\n<div>\n<table id=\"numbers\">\n<caption>ω<sub>ii</sub> at this configuration</caption>\n<tr><th>link i</th><th>x</th><th>y</th><th>z</th></tr>\n";
    for i in 1..=n {
        let _ = writeln!(
            out,
            "<tr><th>{i}</th><td id=\"w{i}x\"></td><td id=\"w{i}y\"></td><td id=\"w{i}z\"></td></tr>"
        );
    }
    out += "</table>\n";
    if let Some(d) = &p.dynamics {
        if d.friction {
            out += "<table id=\"dynamics\">\n<caption>τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇) at this configuration, the drive train included (rotor inertias in M, friction F)</caption>\n<tr><th>joint j</th><th>q̈<sub>j</sub></th><th>τ<sub>j</sub></th><th>G<sub>j</sub></th><th>F<sub>j</sub></th></tr>\n";
        } else {
            out += "<table id=\"dynamics\">\n<caption>τ = M(q) q̈ + C(q, q̇) q̇ + G(q) at this configuration</caption>\n<tr><th>joint j</th><th>q̈<sub>j</sub></th><th>τ<sub>j</sub></th><th>G<sub>j</sub></th></tr>\n";
        }
        for j in 1..=n {
            let friction = if d.friction {
                format!("<td id=\"F{j}\"></td>")
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "<tr><th>{j}</th><td><input type=\"number\" id=\"qdd{j}\" step=\"any\" value=\"0\"></td><td id=\"tau{j}\"></td><td id=\"G{j}\"></td>{friction}</tr>"
            );
        }
        out += "</table>\n";
    }
    if p.dynamics.as_ref().is_some_and(|d| d.mass) {
        out += "<table id=\"mass\">\n<caption>M(q), the mass matrix at this configuration</caption>\n<tr><th></th>";
        for j in 1..=n {
            let _ = write!(out, "<th>{j}</th>");
        }
        out += "</tr>\n";
        for i in 1..=n {
            let _ = write!(out, "<tr><th>{i}</th>");
            for j in 1..=n {
                let _ = write!(out, "<td id=\"M{i}_{j}\"></td>");
            }
            out += "</tr>\n";
        }
        out += "</table>\n";
    }
    out += "</div>\n</div>\n";

    // The formulas.
    out += "<h2>Angular velocities</h2>\n";
    for step in p.steps {
        let (i, omega) = (step.link, &step.omega);
        let components: Vec<String> = omega
            .iter()
            .map(|c| {
                Shown::of(c, true)
                    .collected()
                    .text(Notation::Latex, symbols)
            })
            .collect();
        let tex = format!(
            "{} = \\begin{{bmatrix}} {} \\end{{bmatrix}}",
            omega_label(i, Frame::Link, Notation::Latex),
            components.join(" \\\\ ")
        );
        let _ = writeln!(
            out,
            "<div class=\"formula\" id=\"omega-{i}\">{}</div>",
            mathml::block(&tex)?
        );
    }
    if let Some(d) = &p.dynamics {
        out += "<h2>Gravity</h2>\n<p>G(q) = ∂V/∂q, the joint torques and forces that hold the arm against gravity (τ = G at rest).</p>\n";
        if d.gravity.is_none() {
            out +=
                "<p>Its closed form is too long to show here; the panel above computes it.</p>\n";
        }
        for (k, g) in d.gravity.into_iter().flatten().enumerate() {
            let tex = format!(
                "G_{{{}}} = {}",
                k + 1,
                Shown::of(g, true).text(Notation::Latex, symbols)
            );
            let _ = writeln!(
                out,
                "<div class=\"formula\" id=\"gravity-{}\">{}</div>",
                k + 1,
                mathml::block(&tex)?
            );
        }
    }
    let standard = mech.convention() == Convention::Standard;
    let _ = writeln!(
        out,
        "<h2>Step by step</h2>\n<p>{}</p>",
        if standard {
            "Dependence (20): ω<sub>ii</sub><sup>T</sup> = (ω<sub>i−1,i−1</sub> + [0 0 Θ̇<sub>i</sub>]<sup>T</sup>)<sup>T</sup> B<sub>i</sub>, with B<sub>i</sub> the rotation block of A<sub>i</sub>."
        } else {
            "The modified form: ω<sub>ii</sub><sup>T</sup> = ω<sub>i−1,i−1</sub><sup>T</sup> R<sub>i</sub> + [0 0 Θ̇<sub>i</sub>], with R<sub>i</sub> = R<sub>x</sub>(α<sub>i−1</sub>) R<sub>z</sub>(θ<sub>i</sub>)."
        }
    );
    let block = if standard { "B" } else { "R" };
    for step in p.steps {
        let i = step.link;
        let row_label = if i == 1 {
            "\\omega_{0,0}".to_owned()
        } else {
            omega_label(i - 1, Frame::Link, Notation::Latex)
        };
        let input = if standard {
            format!("({row_label} + \\omega_{{{i},{}}})^{{T}}", i - 1)
        } else {
            format!("{row_label}^{{T}}")
        };
        let lines = [
            format!(
                "{block}_{{{i}}} = {}",
                bmatrix(&step.block, Notation::Latex, symbols)
            ),
            format!(
                "{input} = {}",
                row_bmatrix(&step.row, Notation::Latex, symbols)
            ),
            format!(
                "{}^{{T}} = {}",
                omega_label(i, Frame::Link, Notation::Latex),
                row_bmatrix(&step.omega, Notation::Latex, symbols)
            ),
        ];
        let _ = writeln!(out, "<details id=\"step-{i}\"><summary>link {i}</summary>");
        for line in &lines {
            let _ = writeln!(out, "<div class=\"formula\">{}</div>", mathml::block(line)?);
        }
        out += "</details>\n";
    }
    out += "<h2>Legend</h2>\n<ul>\n";
    for line in &super::legend::legend(mech, Notation::Latex) {
        let _ = writeln!(out, "<li>{}</li>", legend_line(line)?);
    }
    out += "</ul>\n<p id=\"status\" data-ready=\"0\"></p>\n";

    // The data the glue reads, then the generated functions, then the glue.
    let config = serde_json::json!({
        "unit": match mech.angle_unit() {
            AngleUnit::Degree => "degree",
            AngleUnit::Radian => "radian",
        },
        "convention": match mech.convention() {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        },
        "joints": mech.links().iter().map(|l| serde_json::json!({
            "kind": match l.joint {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            },
        })).collect::<Vec<_>>(),
        "symbols": p.symbols.iter().enumerate().map(|(k, (name, _, angle))| serde_json::json!({
            "index": k,
            "name": name,
            "angle": angle,
        })).collect::<Vec<_>>(),
        "omegaParams": p.omega_params,
        "dynamicsParams": p.dynamics.as_ref().map(|d| d.params.clone()),
        "dynamicsSetup": p.dynamics.as_ref().is_some_and(|d| d.setup),
        "dynamicsMass": p.dynamics.as_ref().is_some_and(|d| d.mass),
        "dynamicsFriction": p.dynamics.as_ref().is_some_and(|d| d.friction),
        "framesParams": p.frames_params,
        "drawing": {
            "size": 520,
            "view": crate::draw::View::Isometric.basis(),
            "axes": [0, 2],
            "axisLength": p.axis_length,
            "reach": p.reach,
            // The last frame of frames() is the tool frame of the file's [tool], named t.
            "tool": mech.tool().is_some(),
        },
    });
    let _ = writeln!(
        out,
        "<script type=\"application/json\" id=\"dhomega-config\">{}</script>",
        config.to_string().replace('<', "\\u003c")
    );
    let _ = writeln!(
        out,
        "<script>\n{}\n{}\n{}</script>",
        script_safe(p.omega_js),
        script_safe(p.frames_js),
        p.dynamics
            .as_ref()
            .map(|d| script_safe(d.js) + "\n")
            .unwrap_or_default()
    );
    let _ = writeln!(
        out,
        "<script>\n{}</script>\n</body>\n</html>",
        include_str!("page.js")
    );
    if out.len() as u64 > p.max_bytes {
        return Err(PageError::TooLarge(out.len() as u64));
    }
    Ok(out)
}

/// Generated code that cannot end its `<script>` element: `<` appears in it only inside
/// the header comment's mechanism name.
fn script_safe(js: &str) -> String {
    js.replace('<', "< ")
}

/// A legend line of LaTeX text with `$…$` math as HTML with MathML (an escaped `\\$` is text).
fn legend_line(line: &str) -> Result<String, MathMlError> {
    let mut out = String::new();
    let mut part = String::new();
    let mut math = false;
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                part.push(c);
                if let Some(next) = chars.next() {
                    part.push(next);
                }
            }
            '$' => {
                out += &if math {
                    mathml::inline(&part)?
                } else {
                    mathml::text_to_html(&part)?
                };
                part.clear();
                math = !math;
            }
            c => part.push(c),
        }
    }
    if math {
        return Err(MathMlError::Unbalanced);
    }
    out += &mathml::text_to_html(&part)?;
    Ok(out)
}
