//! Figures of a mechanism: its DH frames at a configuration, placed by the exact per-link
//! matrices, projected by a fixed view, and written as SVG or TikZ through one [`Layout`].
//!
//! Each frame is placed by the recursion in the manner of dependence (20): R₀,ᵢ = R₀,ᵢ₋₁ Bᵢ and
//! Oᵢ = Oᵢ₋₁ + R₀,ᵢ₋₁ tᵢ, with Bᵢ and tᵢ the rotation block and translation of Aᵢ that every
//! formula is derived from, evaluated at the configuration. No 4×4 product is formed; the tests
//! compare the result with the 4×4 products of `numeric`.

mod svg;
mod tikz;

pub use svg::svg;
pub use tikz::tikz;

use crate::derive::{self, DeriveError, kinematics};
use crate::mechanism::{Convention, JointKind, Mechanism};
use crate::numeric::Point;

/// The most links `draw` shows: a longer chain is a tangle of labels, and its file can be huge.
pub const MAX_DRAW_LINKS: usize = 200;

/// The direction the mechanism is seen from; every view is orthographic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// From (1, 1, 1): z₀ up, x₀ to the lower left, y₀ to the lower right.
    Isometric,
    /// From −y₀: x₀ to the right, z₀ up.
    Front,
    /// From +x₀: y₀ to the right, z₀ up.
    Side,
    /// From +z₀: x₀ to the right, y₀ up.
    Top,
}

impl View {
    /// The screen's right and up directions, in the base frame.
    pub fn basis(self) -> [[f64; 3]; 2] {
        let r2 = std::f64::consts::FRAC_1_SQRT_2;
        let r6 = 1.0 / 6f64.sqrt();
        match self {
            View::Isometric => [[-r2, r2, 0.0], [-r6, -r6, 2.0 * r6]],
            View::Front => [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            View::Side => [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            View::Top => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        }
    }

    /// A base-frame point on the screen: (right, up), in the file's length unit.
    pub fn project(self, p: [f64; 3]) -> [f64; 2] {
        let [right, up] = self.basis();
        [dot(right, p), dot(up, p)]
    }

    /// The view in words, for a legend.
    pub fn describe(self) -> &'static str {
        match self {
            View::Isometric => "isometric view from (1, 1, 1)",
            View::Front => "front view from −y₀",
            View::Side => "side view from +x₀",
            View::Top => "top view from +z₀",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            View::Isometric => "isometric",
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
        }
    }
}

/// Which axes of each frame are drawn (z is each joint's axis, x the common normal).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axes {
    XZ,
    XYZ,
}

/// One frame at the configuration: its origin and its unit axes, in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    pub origin: [f64; 3],
    /// x, y, z.
    pub axes: [[f64; 3]; 3],
}

/// Every frame 0..=n of `mech` at `point`, by the per-link recursion, and the tool frame of
/// its `[tool]` last, if it has one.
pub fn frames(mech: &Mechanism, point: &Point) -> Result<Vec<Placed>, DeriveError> {
    let value = |p: &crate::algebra::Poly| p.eval(|atom| point.atom(mech, atom));
    // Frame 0 where the file's `[base]` puts it in the base frame (else the identity).
    let base_r = derive::inertial::fixed_rotation(mech, crate::mechanism::Fixed::Base)?;
    let base_o = derive::inertial::fixed_translation(mech, crate::mechanism::Fixed::Base)?;
    let mut r: [[f64; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| value(&base_r[i][j])));
    let mut origin: [f64; 3] = std::array::from_fn(|k| value(&base_o[k]));
    let mut out = Vec::with_capacity(mech.len() + 1);
    let placed = |r: &[[f64; 3]; 3], origin| Placed {
        origin,
        axes: std::array::from_fn(|c| std::array::from_fn(|k| r[k][c])),
    };
    out.push(placed(&r, origin));
    for row in 1..=mech.len() {
        let b = derive::rotation_block(mech, row)?;
        let b: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| value(&b[i][j])));
        let t = kinematics::translation(mech, row)?;
        let t: [f64; 3] = std::array::from_fn(|k| value(&t[k]));
        for (k, o) in origin.iter_mut().enumerate() {
            *o += dot(r[k], t);
        }
        r = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| r[i][k] * b[k][j]).sum())
        });
        out.push(placed(&r, origin));
    }
    // The tool frame of `[tool]`, after frame n: R_n R_t, O_n + R_n t_t.
    if mech.tool().is_some() {
        let tr = derive::inertial::fixed_rotation(mech, crate::mechanism::Fixed::Tool)?;
        let tt = derive::inertial::fixed_translation(mech, crate::mechanism::Fixed::Tool)?;
        let tr: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| value(&tr[i][j])));
        let tt: [f64; 3] = std::array::from_fn(|k| value(&tt[k]));
        for (k, o) in origin.iter_mut().enumerate() {
            *o += dot(r[k], tt);
        }
        r = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| r[i][k] * tr[k][j]).sum())
        });
        out.push(placed(&r, origin));
    }
    Ok(out)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A joint's mark: where it sits (on its axis, at a frame's origin) and its kind.
#[derive(Clone, Debug, PartialEq)]
pub struct JointMark {
    pub at: [f64; 2],
    pub kind: JointKind,
    /// The joints drawn at this place, e.g. `4, 5, 6` for a spherical wrist.
    pub numbers: Vec<usize>,
}

/// An axis arrow of one frame, on the screen.
#[derive(Clone, Debug, PartialEq)]
pub struct Arrow {
    pub from: [f64; 2],
    pub to: [f64; 2],
    /// 0 for x, 1 for y, 2 for z.
    pub axis: usize,
    /// The frame it belongs to.
    pub frame: usize,
}

/// A label at an arrow's tip: every axis that ends there, e.g. `z₃, x₄`.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub at: [f64; 2],
    /// (axis, frame) pairs, in drawing order.
    pub names: Vec<(usize, usize)>,
}

/// What a figure shows, projected: the same for SVG and TikZ, in the file's length unit
/// on the screen plane (x to the right, y up; the base origin at (0, 0)).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub name: Option<String>,
    pub convention: Convention,
    pub view: View,
    /// Frame origins O₀ … Oₙ on the screen, and the tool frame's last when `tool`.
    pub origins: Vec<[f64; 2]>,
    /// Whether the last frame is the tool frame of the file's `[tool]` (labelled t).
    pub tool: bool,
    pub arrows: Vec<Arrow>,
    pub labels: Vec<Label>,
    pub joints: Vec<JointMark>,
    /// The screen box every element lies in: [min x, min y, max x, max y].
    pub bounds: [f64; 4],
    /// The configuration in words, e.g. `q = (0, 90, 0), angles in degrees`.
    pub configuration: String,
    /// Symbols the user did not set and the values they were drawn with.
    pub defaults: Vec<(String, String)>,
}

/// What the figure is drawn at, besides the mechanism.
pub struct Scene<'a> {
    pub mech: &'a Mechanism,
    pub point: &'a Point,
    pub view: View,
    pub axes: Axes,
    pub configuration: String,
    pub defaults: Vec<(String, String)>,
}

/// Gives every symbol that places a frame (an angle, a length of the table) and has no value
/// in `point` the value it is drawn with, 0 for an angle and 1 for a length, and returns them
/// as (name, value) for the legend.
pub fn fill_defaults(mech: &Mechanism, point: &mut Point) -> Vec<(String, String)> {
    let angles = crate::numeric::angle_symbol_names(mech);
    let mut out = Vec::new();
    for name in crate::numeric::symbol_names(mech) {
        if !point.symbols.contains_key(&name) {
            let (value, text) = if angles.contains(&name) {
                (0.0, "0")
            } else {
                (1.0, "1")
            };
            point.symbols.insert(name.clone(), value);
            out.push((name, text.to_owned()));
        }
    }
    out
}

/// The TikZ figure a standalone LaTeX document shows: every joint variable 0 (the table's
/// offsets), isometric, x and z axes, symbols drawn as [`fill_defaults`] says.
pub fn figure_at_rest(mech: &Mechanism) -> Result<String, DrawError> {
    if mech.len() > MAX_DRAW_LINKS {
        return Err(DrawError::TooManyLinks(mech.len()));
    }
    let mut point = Point {
        q: vec![0.0; mech.len()],
        rates: vec![0.0; mech.len()],
        ..Default::default()
    };
    let defaults = fill_defaults(mech, &mut point);
    let layout = layout(&Scene {
        mech,
        point: &point,
        view: View::Isometric,
        axes: Axes::XZ,
        configuration: AT_REST.to_owned(),
        defaults,
    })?;
    Ok(tikz(&layout))
}

/// The configuration of a figure drawn without `--q`, in words.
pub const AT_REST: &str = "joint variables q = 0 (the table's offsets)";

/// A frame's axis length: a quarter of the span of the origins, or 1 when they coincide.
fn axis_length(frames: &[Placed]) -> f64 {
    let mut span: f64 = 0.0;
    for k in 0..3 {
        let (lo, hi) = frames.iter().fold((f64::MAX, f64::MIN), |(lo, hi), f| {
            (lo.min(f.origin[k]), hi.max(f.origin[k]))
        });
        span = span.max(hi - lo);
    }
    if span > 0.0 { span / 4.0 } else { 1.0 }
}

/// Lays out `scene`; fails when a coordinate is not finite.
pub fn layout(scene: &Scene<'_>) -> Result<Layout, DrawError> {
    let mech = scene.mech;
    let frames = frames(mech, scene.point).map_err(DrawError::Derive)?;
    if frames.iter().any(|f| {
        f.origin
            .iter()
            .chain(f.axes.iter().flatten())
            .any(|x| !x.is_finite())
    }) {
        return Err(DrawError::Overflow);
    }
    let length = axis_length(&frames);
    let view = scene.view;
    let origins: Vec<[f64; 2]> = frames.iter().map(|f| view.project(f.origin)).collect();
    let shown: &[usize] = match scene.axes {
        Axes::XZ => &[0, 2],
        Axes::XYZ => &[0, 1, 2],
    };
    let mut arrows = Vec::new();
    let mut labels: Vec<Label> = Vec::new();
    // Coinciding tips share one label; "coinciding" is relative to the figure's size.
    let close = length * 1e-6;
    for (i, f) in frames.iter().enumerate() {
        for &axis in shown {
            let tip = |scale: f64| {
                let d = f.axes[axis];
                view.project(std::array::from_fn(|k| f.origin[k] + scale * length * d[k]))
            };
            arrows.push(Arrow {
                from: origins[i],
                to: tip(1.0),
                axis,
                frame: i,
            });
            let at = tip(1.18);
            match labels.iter_mut().find(|l| near(l.at, at, close)) {
                Some(label) => label.names.push((axis, i)),
                None => labels.push(Label {
                    at,
                    names: vec![(axis, i)],
                }),
            }
        }
    }
    let mut joints: Vec<JointMark> = Vec::new();
    for (j, link) in mech.links().iter().enumerate() {
        let at = origins[match mech.convention() {
            Convention::Standard => j,
            Convention::Modified => j + 1,
        }];
        match joints
            .iter_mut()
            .find(|m| near(m.at, at, close) && m.kind == link.joint)
        {
            Some(mark) => mark.numbers.push(j + 1),
            None => joints.push(JointMark {
                at,
                kind: link.joint,
                numbers: vec![j + 1],
            }),
        }
    }
    let mut bounds = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    let points = origins
        .iter()
        .chain(arrows.iter().map(|a| &a.to))
        .chain(labels.iter().map(|l| &l.at));
    for p in points {
        bounds = [
            bounds[0].min(p[0]),
            bounds[1].min(p[1]),
            bounds[2].max(p[0]),
            bounds[3].max(p[1]),
        ];
    }
    Ok(Layout {
        name: mech.name().map(str::to_owned),
        convention: mech.convention(),
        view,
        tool: mech.tool().is_some(),
        origins,
        arrows,
        labels,
        joints,
        bounds,
        configuration: scene.configuration.clone(),
        defaults: scene.defaults.clone(),
    })
}

fn near(a: [f64; 2], b: [f64; 2], eps: f64) -> bool {
    (a[0] - b[0]).abs() <= eps && (a[1] - b[1]).abs() <= eps
}

impl Layout {
    /// The larger side of [`Layout::bounds`] (never 0: every figure has arrows of length > 0).
    pub fn extent(&self) -> f64 {
        let [x0, y0, x1, y1] = self.bounds;
        (x1 - x0).max(y1 - y0).max(f64::MIN_POSITIVE)
    }

    /// A frame's name in labels and ids: its number, or `t` for the tool frame.
    pub fn frame_name(&self, frame: usize) -> String {
        if self.tool && frame + 1 == self.origins.len() {
            "t".to_owned()
        } else {
            frame.to_string()
        }
    }

    /// What z_i is the axis of, for a legend.
    pub fn z_meaning(&self) -> &'static str {
        match self.convention {
            Convention::Standard => "the axis of joint i + 1 (standard DH)",
            Convention::Modified => "the axis of joint i (modified DH)",
        }
    }
}

/// A number for a figure file: `digits` decimals, no `-0`.
pub(crate) fn coordinate(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    if s.trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        return s.trim_start_matches('-').to_owned();
    }
    s
}

/// Why a figure was refused.
#[derive(Debug)]
pub enum DrawError {
    /// The chain has more links than [`MAX_DRAW_LINKS`].
    TooManyLinks(usize),
    /// A frame's position or axis is not a finite number.
    Overflow,
    Derive(DeriveError),
}

impl std::fmt::Display for DrawError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DrawError::TooManyLinks(n) => write!(
                f,
                "draw shows at most {MAX_DRAW_LINKS} links and this mechanism has {n}: a figure of a longer chain is unreadable"
            ),
            DrawError::Overflow => f.write_str(
                "the frames' positions overflow: the values given are too large for floating point",
            ),
            DrawError::Derive(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for DrawError {}
