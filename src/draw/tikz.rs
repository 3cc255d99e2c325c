//! A [`Layout`] as a `tikzpicture` for `\input` into a paper: needs the tikz package only.

use std::fmt::Write;

use super::{Layout, coordinate};
use crate::escape::latex_comment;
use crate::mechanism::JointKind;

/// The drawing's larger side, in centimetres: it fits a two-column paper's column.
const SIZE: f64 = 7.5;
/// Room around the drawing's points, in centimetres.
const MARGIN: f64 = 0.3;
const COLORS: [&str; 3] = ["red!75!black", "green!50!black", "blue!75!black"];
const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// The figure as a `tikzpicture` environment, its bounding box fixed by `\useasboundingbox`.
pub fn tikz(layout: &Layout) -> String {
    let scale = SIZE / layout.extent();
    let c = |x: f64| coordinate(x * scale, 4);
    let at = |p: [f64; 2]| format!("({},{})", c(p[0]), c(p[1]));
    let [x0, y0, x1, y1] = bounding_box(layout, scale);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "% dhomega draw: {}DH frames; {}; {}",
        layout
            .name
            .as_deref()
            .map(|n| format!("{}: ", latex_comment(n)))
            .unwrap_or_default(),
        latex_comment(&layout.configuration),
        layout.view.describe()
    );
    let _ = writeln!(
        out,
        "% 1 unit = {} cm, base origin at (0,0); z_i is {}.",
        scale,
        layout.z_meaning()
    );
    if !layout.defaults.is_empty() {
        let values: Vec<String> = layout
            .defaults
            .iter()
            .map(|(name, value)| format!("{name} = {value}"))
            .collect();
        let _ = writeln!(
            out,
            "% drawn with unset symbols {}",
            latex_comment(&values.join(", "))
        );
    }
    out += "% Needs \\usepackage{tikz} only.\n";
    out += "\\begin{tikzpicture}[line cap=round, >=stealth]\n";
    let _ = writeln!(
        out,
        "\\useasboundingbox ({},{}) rectangle ({},{});",
        coordinate(x0, 4),
        coordinate(y0, 4),
        coordinate(x1, 4),
        coordinate(y1, 4)
    );
    for (i, o) in layout.origins.iter().enumerate() {
        let _ = writeln!(out, "\\coordinate (O{i}) at {};", at(*o));
    }
    for i in 1..layout.origins.len() {
        let _ = writeln!(
            out,
            "\\draw[line width=2.4pt, black!60] (O{}) -- (O{i});",
            i - 1
        );
    }
    for arrow in &layout.arrows {
        let _ = writeln!(
            out,
            "\\draw[->, semithick, {}] (O{}) -- {}; % {}{}",
            COLORS[arrow.axis],
            arrow.frame,
            at(arrow.to),
            AXIS_NAMES[arrow.axis],
            layout.frame_name(arrow.frame)
        );
    }
    for mark in &layout.joints {
        let _ = match mark.kind {
            JointKind::Revolute => writeln!(
                out,
                "\\draw[black!85, thin] {} circle (3.2pt);",
                at(mark.at)
            ),
            JointKind::Prismatic => writeln!(
                out,
                "\\draw[black!85, thin] {} ++(-3.2pt,-3.2pt) rectangle ++(6.4pt,6.4pt);",
                at(mark.at)
            ),
        };
        let numbers: Vec<String> = mark.numbers.iter().map(usize::to_string).collect();
        let _ = writeln!(
            out,
            "\\node[black!85, font=\\tiny, anchor=south west, inner sep=1pt] at {} {{{}}};",
            at(mark.at),
            numbers.join(", ")
        );
    }
    for label in &layout.labels {
        let names: Vec<String> = label
            .names
            .iter()
            .map(|&(axis, frame)| {
                format!(
                    "\\textcolor{{{}}}{{$\\mathit{{{}}}_{{{}}}$}}",
                    COLORS[axis],
                    AXIS_NAMES[axis],
                    layout.frame_name(frame)
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "\\node[font=\\scriptsize, inner sep=0pt] at {} {{{}}};",
            at(label.at),
            names.join(", ")
        );
    }
    for i in 0..layout.origins.len() {
        let _ = writeln!(out, "\\fill[black] (O{i}) circle (1.3pt);");
    }
    out += "\\end{tikzpicture}\n";
    out
}

/// The picture's box in centimetres: every point with a margin, and every label with its
/// estimated width (a `\scriptsize` x₁ is about 0.3 cm wide, ", " 0.15 cm).
fn bounding_box(layout: &Layout, scale: f64) -> [f64; 4] {
    let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    let mut cover = |p: [f64; 2], dx: f64, dy: f64| {
        b = [
            b[0].min(p[0] * scale - dx),
            b[1].min(p[1] * scale - dy),
            b[2].max(p[0] * scale + dx),
            b[3].max(p[1] * scale + dy),
        ];
    };
    for p in layout
        .origins
        .iter()
        .chain(layout.arrows.iter().map(|a| &a.to))
    {
        cover(*p, MARGIN, MARGIN);
    }
    for label in &layout.labels {
        let n = label.names.len() as f64;
        cover(label.at, (0.3 * n + 0.15 * (n - 1.0)) / 2.0 + 0.1, 0.25);
    }
    b
}
