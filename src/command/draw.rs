//! `draw`: the mechanism's DH frames at a configuration, as SVG or TikZ.

use super::Error;
use super::eval::{SymbolKind, apply_sets, file_symbols, values};
use crate::draw::{self, Axes, DrawError, MAX_DRAW_LINKS, View};
use crate::mechanism::{AngleUnit, JointKind, Length, Mechanism};
use crate::numeric::Point;

/// What `draw` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrawFormat {
    /// A standalone SVG file with a title and a legend.
    Svg,
    /// A `tikzpicture` to `\input` into a LaTeX document.
    Tikz,
}

/// The options of `draw`.
#[derive(Clone, Debug)]
pub struct DrawOptions {
    /// Joint variables in the file's angle unit (a prismatic joint's is its displacement);
    /// `None` draws every joint variable at 0.
    pub q: Option<String>,
    /// `NAME=VALUE` for the file's symbols; an unset length is drawn as 1, an unset angle as 0.
    pub set: Vec<String>,
    pub view: View,
    pub axes: Axes,
    pub format: DrawFormat,
}

/// The value an unset symbol is drawn with: a length 1 (in the file's unit), an angle 0.
fn default_value(kind: SymbolKind) -> (f64, &'static str) {
    match kind {
        SymbolKind::Angle => (0.0, "0"),
        SymbolKind::Other => (1.0, "1"),
    }
}

/// The figure of `mech` as text in `options.format`.
pub fn draw(mech: &Mechanism, options: &DrawOptions) -> Result<String, Error> {
    let layout = layout(mech, options)?;
    Ok(match options.format {
        DrawFormat::Svg => draw::svg(&layout),
        DrawFormat::Tikz => draw::tikz(&layout),
    })
}

/// The laid-out figure of `mech` (what [`draw`] prints; `derive --figure` uses it too).
pub fn layout(mech: &Mechanism, options: &DrawOptions) -> Result<draw::Layout, Error> {
    if mech.len() > MAX_DRAW_LINKS {
        return Err(Error::Draw(DrawError::TooManyLinks(mech.len())));
    }
    let q = match &options.q {
        Some(list) => values("--q", list, mech, true).map_err(Error::Eval)?,
        None => vec![0.0; mech.len()],
    };
    let mut point = Point {
        q: q.clone(),
        rates: vec![0.0; mech.len()],
        ..Default::default()
    };
    let symbols = file_symbols(mech, false);
    apply_sets(mech, &mut point, &options.set, &symbols)?;
    // Only the symbols that place a frame: angles and the table's lengths.
    let lengths: Vec<&str> = mech
        .links()
        .iter()
        .flat_map(|l| [&l.a.value, &l.d.value])
        .filter_map(|v| match v {
            Length::Symbol(s) => Some(s.as_str()),
            Length::Number(_) => None,
        })
        .collect();
    let mut defaults = Vec::new();
    for (name, kind) in &symbols {
        let placing = *kind == SymbolKind::Angle || lengths.contains(&name.as_str());
        if placing && !point.symbols.contains_key(name) {
            let (value, text) = default_value(*kind);
            point.symbols.insert(name.clone(), value);
            defaults.push((name.clone(), text.to_owned()));
        }
    }
    let configuration = match &options.q {
        None => "joint variables q = 0 (the table's offsets)".to_owned(),
        Some(list) => {
            let entries: Vec<&str> = list.split(',').map(str::trim).collect();
            let unit = match mech.angle_unit() {
                AngleUnit::Degree => "degrees",
                AngleUnit::Radian => "radians",
            };
            let prismatic = mech.links().iter().any(|l| l.joint == JointKind::Prismatic);
            format!(
                "joint variables q = ({}), angles in {unit}{}",
                entries.join(", "),
                if prismatic {
                    ", a prismatic joint's in the file's length unit"
                } else {
                    ""
                }
            )
        }
    };
    draw::layout(&draw::Scene {
        mech,
        point: &point,
        view: options.view,
        axes: options.axes,
        configuration,
        defaults,
    })
    .map_err(Error::Draw)
}
