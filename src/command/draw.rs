//! `draw`: the mechanism's DH frames at a configuration, as SVG or TikZ.

use super::Error;
use super::eval::{apply_sets, file_symbols, values};
use crate::draw::{self, Axes, DrawError, MAX_DRAW_LINKS, View};
use crate::mechanism::{AngleUnit, JointKind, Mechanism};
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

/// The figure of `mech` as text in `options.format`.
pub fn draw(mech: &Mechanism, options: &DrawOptions) -> Result<String, Error> {
    let layout = layout(mech, options)?;
    Ok(match options.format {
        DrawFormat::Svg => draw::svg(&layout),
        DrawFormat::Tikz => draw::tikz(&layout),
    })
}

/// The laid-out figure of `mech`: the point from `--q` and `--set`, defaults for the rest.
fn layout(mech: &Mechanism, options: &DrawOptions) -> Result<draw::Layout, Error> {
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
    apply_sets(mech, &mut point, &options.set, &file_symbols(mech, false))?;
    let defaults = draw::fill_defaults(mech, &mut point);
    let configuration = match &options.q {
        None => draw::AT_REST.to_owned(),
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
