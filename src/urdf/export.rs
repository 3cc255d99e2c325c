//! A mechanism as a URDF: one link and one joint per DH row, the rows' constant parts as the
//! joints' origins and the file's inertial data as each link's `<inertial>`, so that the
//! URDF's own rule (origin, then motion about the axis) gives the table's frames.

use std::fmt::{self, Write};

use crate::algebra::Rational;
use crate::escape;
use crate::mechanism::exact_decimal;
use crate::mechanism::{
    About, AngleValue, Convention, Fixed, InertiaValue, JointKind, Length, Mechanism, Written,
};
use crate::numeric::geometry::M3;

/// Why a mechanism has no URDF.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExportError {
    /// A URDF holds numbers: `key` of row `row` (1-based; 0 for the file's top level) is the
    /// symbol `name`.
    Symbol {
        row: usize,
        key: &'static str,
        name: String,
    },
    /// Row `row`'s tensor, about its centre of mass, belongs to no body (`why`).
    Inertia { row: usize, why: &'static str },
    /// More joints than an export checks.
    TooLong { joints: usize },
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::Symbol { row, key, name } => {
                let at = if *row == 0 {
                    "the file's".to_owned()
                } else {
                    format!("link {row}'s")
                };
                write!(
                    f,
                    "{at} {key} is the symbol `{}`, and a URDF holds numbers only",
                    escape::visible(name)
                )
            }
            ExportError::Inertia { row, why } => write!(
                f,
                "link {row}'s inertia about its centre of mass belongs to no body: {why}"
            ),
            ExportError::TooLong { joints } => write!(
                f,
                "the mechanism has {joints} joints, past the {} an export checks",
                super::MAX_CHAIN_JOINTS
            ),
        }
    }
}

impl std::error::Error for ExportError {}

/// A mechanism file's length unit in metres (a URDF's unit; a file without one is in metres).
pub fn metres(unit: Option<&str>) -> f64 {
    match unit {
        Some("cm") => 0.01,
        Some("mm") => 0.001,
        Some("in") => 0.0254,
        Some("ft") => 0.3048,
        _ => 1.0,
    }
}

/// sin and cos of an angle, exact for quarter turns (the DH table's own rule).
fn sin_cos(angle: &AngleValue) -> Option<(f64, f64)> {
    angle.radians().map(super::dh::quarter_sin_cos)
}

/// A number as a URDF writes it: the shortest decimal that reads back as the same double, and
/// no negative zero.
fn number(x: f64) -> String {
    format!("{}", x + 0.0)
}

/// A sum the export computed (a centre of mass moved into the URDF link's frame): the
/// shortest decimal within 1e-15 of it, so that 0.4318 + 0.019 is 0.4508.
fn computed(x: f64) -> f64 {
    super::dh::shortest_within(x, 1e-15 * x.abs())
}

/// A number the export writes: its double, and its exact value where the file's decimals
/// give one (a length or an inertial value, or a signed sum of them), written to its last digit.
#[derive(Clone, Debug)]
struct Num {
    f: f64,
    exact: Option<Rational>,
}

impl Num {
    fn float(f: f64) -> Num {
        Num { f, exact: None }
    }

    fn of(r: Rational) -> Num {
        Num {
            f: r.to_f64(),
            exact: Some(r),
        }
    }

    /// Its text: the exact decimal, else the double (a sum's float noise rounded off).
    fn text(&self) -> String {
        match self.exact.as_ref().and_then(Rational::decimal_text) {
            Some(t) => t,
            None => number(computed(self.f)),
        }
    }
}

/// Σ k·x: exact when every k is 0 or ±1 (a quarter turn's entries) and every x is.
fn combine(terms: &[(f64, &Num)]) -> Num {
    let f = terms.iter().map(|(k, x)| k * x.f).sum::<f64>() + 0.0;
    let exact = terms.iter().try_fold(Rational::ZERO, |sum, (k, x)| {
        let x = x.exact.as_ref()?;
        match *k {
            0.0 => Some(sum),
            1.0 => sum.checked_add(x).ok(),
            -1.0 => sum.checked_sub(x).ok(),
            _ => None,
        }
    });
    Num { f, exact }
}

/// One row's numbers.
struct Row {
    revolute: bool,
    theta: AngleValue,
    alpha: AngleValue,
    a: Num,
    d: Num,
}

fn mul3(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn rot_x((s, c): (f64, f64)) -> M3 {
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

fn rot_z((s, c): (f64, f64)) -> M3 {
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// URDF's roll, pitch and yaw of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll)); at pitch ±90°
/// the yaw is 0.
fn rpy(r: &M3) -> [f64; 3] {
    let cos_pitch = r[0][0].hypot(r[1][0]);
    let pitch = (-r[2][0]).atan2(cos_pitch);
    if cos_pitch <= 1e-12 {
        return [(-r[1][2]).atan2(r[1][1]), pitch, 0.0];
    }
    [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
}

/// A placement: a translation, then a rotation, as `<origin>` writes it.
#[derive(Clone, Debug)]
struct Placement {
    xyz: [Num; 3],
    rpy: [f64; 3],
}

impl Placement {
    fn origin(&self) -> String {
        let [x, y, z] = self.xyz.clone().map(|n| n.text());
        let [r, p, w] = self.rpy.map(number);
        format!("<origin xyz=\"{x} {y} {z}\" rpy=\"{r} {p} {w}\"/>")
    }
}

/// The constant part of a standard row, Rz(θ₀) Tz(d) Tx(a) Rx(α): the rpy of Rz(θ₀) Rx(α) is
/// (α, 0, θ₀) exactly.
fn standard_constant(row: &Row) -> Option<(Placement, M3)> {
    let (st, ct) = sin_cos(&row.theta)?;
    let sa_ca = sin_cos(&row.alpha)?;
    let rotation = mul3(&rot_z((st, ct)), &rot_x(sa_ca));
    Some((
        Placement {
            xyz: [
                combine(&[(ct, &row.a)]),
                combine(&[(st, &row.a)]),
                row.d.clone(),
            ],
            rpy: [row.alpha.radians()?, 0.0, row.theta.radians()?],
        },
        rotation,
    ))
}

/// The constant part of a modified row, Rx(α) Tx(a) Rz(θ₀) Tz(d).
fn modified_constant(row: &Row) -> Option<(Placement, M3)> {
    let (sa, ca) = sin_cos(&row.alpha)?;
    let st_ct = sin_cos(&row.theta)?;
    let rotation = mul3(&rot_x((sa, ca)), &rot_z(st_ct));
    Some((
        Placement {
            xyz: [
                row.a.clone(),
                combine(&[(-sa, &row.d)]),
                combine(&[(ca, &row.d)]),
            ],
            rpy: rpy(&rotation),
        },
        rotation,
    ))
}

fn value(
    v: &Written<InertiaValue>,
    row: usize,
    key: &'static str,
) -> Result<Rational, ExportError> {
    match &v.value {
        InertiaValue::Exact(r) => Ok(r.clone()),
        InertiaValue::Symbol(name) | InertiaValue::Negated(name) => Err(ExportError::Symbol {
            row,
            key,
            name: name.clone(),
        }),
    }
}

/// A link's inertial data in its DH frame, in SI units: mass, centre of mass, and the tensor
/// about the centre of mass (ixx, iyy, izz, ixy, ixz, iyz).
type Inertial = (Num, [Num; 3], [Num; 6]);

/// A file value in SI units: exact in a file in metres (`scale` 1), else its double scaled.
fn si(r: Rational, scale: f64, power: i32) -> Num {
    if scale == 1.0 {
        Num::of(r)
    } else {
        Num::float(r.to_f64() * scale.powi(power))
    }
}

/// A link's [`Inertial`]; none without a mass, or with a mass of 0 and no tensor.
fn inertial(mech: &Mechanism, row: usize, scale: f64) -> Result<Option<Inertial>, ExportError> {
    let link = mech.link(row);
    let Some(mass) = &link.mass else {
        return Ok(None);
    };
    let mass = si(value(mass, row, "mass")?, 1.0, 0);
    let com: [Num; 3] = match &link.com {
        Some(c) => [
            si(value(&c[0], row, "com")?, scale, 1),
            si(value(&c[1], row, "com")?, scale, 1),
            si(value(&c[2], row, "com")?, scale, 1),
        ],
        None => std::array::from_fn(|_| Num::of(Rational::ZERO)),
    };
    let mut tensor: [Num; 6] = std::array::from_fn(|_| Num::of(Rational::ZERO));
    if let Some(inertia) = &link.inertia {
        for (k, entry) in inertia.entries.iter().enumerate() {
            tensor[k] = si(value(entry, row, "inertia")?, scale, 2);
        }
        if inertia.about == About::Origin {
            // About the centre of mass: I_c = I_O − m (cᵀc E − c cᵀ), exactly where the
            // values are.
            let pairs = [(1, 2), (0, 2), (0, 1), (0, 1), (0, 2), (1, 2)];
            for (k, &(i, j)) in pairs.iter().enumerate() {
                // Diagonal k: m (c_i² + c_j²) for the other two axes; product (i, j): −m c_i c_j.
                let shift = |a: &Num, b: &Num, square: bool| -> Num {
                    let f = if square {
                        a.f * a.f + b.f * b.f
                    } else {
                        -a.f * b.f
                    };
                    let exact = (|| {
                        let (a, b) = (a.exact.as_ref()?, b.exact.as_ref()?);
                        if square {
                            a.checked_mul(a)
                                .ok()?
                                .checked_add(b.checked_mul(b).ok()?)
                                .ok()
                        } else {
                            Rational::ZERO.checked_sub(a.checked_mul(b).ok()?).ok()
                        }
                    })();
                    Num { f, exact }
                };
                let s = shift(&com[i], &com[j], k < 3);
                let m_s = Num {
                    f: mass.f * s.f,
                    exact: (|| mass.exact.as_ref()?.checked_mul(s.exact.as_ref()?).ok())(),
                };
                tensor[k] = combine(&[(1.0, &tensor[k]), (-1.0, &m_s)]);
            }
        }
    }
    let floats: [f64; 6] = std::array::from_fn(|k| tensor[k].f);
    if let Some(why) = super::impossible(&floats) {
        return Err(ExportError::Inertia { row, why });
    }
    // A URDF link without mass has no <inertial>; a massless inertia (a rotor's share, as
    // Robotics Toolbox's PUMA 560 link 1 gives) keeps its tensor.
    if mass.f < 0.0 || (mass.f == 0.0 && floats.iter().all(|t| *t == 0.0)) {
        return Ok(None);
    }
    Ok(Some((mass, com, tensor)))
}

fn angle(
    v: &Written<AngleValue>,
    row: usize,
    key: &'static str,
) -> Result<AngleValue, ExportError> {
    match &v.value {
        AngleValue::Symbol(name) => Err(ExportError::Symbol {
            row,
            key,
            name: name.clone(),
        }),
        other => Ok(other.clone()),
    }
}

/// A length in metres: exact from the file's decimal in a file in metres.
fn length(
    v: &Written<Length>,
    row: usize,
    key: &'static str,
    scale: f64,
) -> Result<Num, ExportError> {
    match &v.value {
        Length::Number(x) if scale == 1.0 => Ok(match exact_decimal(&v.text) {
            Some(r) => Num::of(r),
            None => Num::float(*x),
        }),
        Length::Number(x) => Ok(Num::float(x * scale)),
        Length::Symbol(name) => Err(ExportError::Symbol {
            row,
            key,
            name: name.clone(),
        }),
    }
}

/// `text` for an XML comment: visible, on one line, with no `--` (which would end it).
fn comment(text: &str) -> String {
    let mut out = escape::visible(text).replace("--", "- -");
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

/// What a URDF holds of joint j's drive train: `<dynamics damping friction>` for a numeric
/// viscous coefficient and a numeric Coulomb friction with one value for both directions,
/// in SI units; and the names of the parts it cannot hold.
struct JointDynamics {
    element: Option<String>,
    left_out: Vec<&'static str>,
}

fn joint_dynamics(mech: &Mechanism, j: usize, revolute: bool, scale: f64) -> JointDynamics {
    use crate::mechanism::{Coulomb, InertiaValue, Written};
    let mut out = JointDynamics {
        element: None,
        left_out: Vec::new(),
    };
    let Some(d) = &mech.link(j).drive else {
        return out;
    };
    let exact = |w: &Written<InertiaValue>| match &w.value {
        InertiaValue::Exact(r) => Some(r.clone()),
        _ => None,
    };
    // A torque is kg m² s⁻², a force kg m s⁻²: their coefficients scale as the length does.
    let (viscous_power, coulomb_power) = if revolute { (2, 2) } else { (0, 1) };
    if d.rotor_inertia.is_some() {
        out.left_out.push("rotor inertia");
    }
    let damping = match &d.viscous {
        None => None,
        Some(w) => match exact(w) {
            Some(r) => Some(si(r, scale, viscous_power)),
            None => {
                out.left_out.push("symbolic viscous friction");
                None
            }
        },
    };
    let friction = match &d.coulomb {
        None => None,
        Some(Coulomb::Symmetric(w)) => match exact(w) {
            Some(r) => Some(si(r, scale, coulomb_power)),
            None => {
                out.left_out.push("symbolic Coulomb friction");
                None
            }
        },
        // One value for both directions when they are opposite.
        Some(Coulomb::Directed { positive, negative }) => {
            match (exact(positive), exact(negative)) {
                (Some(p), Some(m)) if p.checked_add(&m).is_ok_and(|s| s == Rational::ZERO) => {
                    Some(si(p, scale, coulomb_power))
                }
                _ => {
                    out.left_out
                        .push("Coulomb friction of a different value each way");
                    None
                }
            }
        }
    };
    let attribute = |key: &str, v: &Option<Num>| {
        v.as_ref()
            .filter(|v| v.f != 0.0)
            .map(|v| format!(" {key}=\"{}\"", v.text()))
            .unwrap_or_default()
    };
    let attributes = attribute("damping", &damping) + &attribute("friction", &friction);
    if !attributes.is_empty() {
        out.element = Some(format!("<dynamics{attributes}/>"));
    }
    out
}

/// `mech` with what its URDF holds of each drive train (a numeric viscous coefficient and a
/// numeric Coulomb friction of one value both ways), the rest left out: the model the
/// exported URDF is checked against.
pub fn held_by_urdf(mech: &Mechanism) -> Mechanism {
    use crate::mechanism::{Coulomb, DriveTrain, InertiaValue, Written};
    let numeric = |w: &Written<InertiaValue>| matches!(w.value, InertiaValue::Exact(_));
    mech.with_drive_trains(|d| {
        let viscous = d.viscous.clone().filter(numeric);
        let coulomb = match &d.coulomb {
            Some(Coulomb::Symmetric(w)) if numeric(w) => d.coulomb.clone(),
            Some(Coulomb::Directed { positive, negative }) => {
                match (&positive.value, &negative.value) {
                    (InertiaValue::Exact(p), InertiaValue::Exact(m))
                        if p.checked_add(m).is_ok_and(|s| s == Rational::ZERO) =>
                    {
                        d.coulomb.clone()
                    }
                    _ => None,
                }
            }
            _ => None,
        };
        (viscous.is_some() || coulomb.is_some()).then_some(DriveTrain {
            rotor_inertia: None,
            viscous,
            coulomb,
            motor: None,
        })
    })
}

/// The URDF of `mech`, read from the file shown as `source`.
///
/// Standard rows: link i's frame is DH frame i − 1 moved by joint i (Rz(q_i) or Tz(q_i)), joint
/// i + 1's origin is row i's constant part Rz(θ₀) Tz(d) Tx(a) Rx(α), and a fixed joint places
/// DH frame n, the link `frame<n>`. Modified rows: link i's frame is DH frame i, and joint i's
/// origin is Rx(α) Tx(a) Rz(θ₀) Tz(d). A joint's `limits` become its `<limit>`; without them a
/// revolute joint is `continuous` and a prismatic one has a zero range. Lengths are turned
/// into metres.
pub fn urdf(mech: &Mechanism, source: &str) -> Result<String, ExportError> {
    let n = mech.len();
    let scale = metres(mech.length_unit());
    let rows: Vec<Row> = (1..=n)
        .map(|j| {
            let link = mech.link(j);
            Ok(Row {
                revolute: link.joint == JointKind::Revolute,
                theta: angle(&link.theta, j, "theta")?,
                alpha: angle(&link.alpha, j, "alpha")?,
                a: length(&link.a, j, "a", scale)?,
                d: length(&link.d, j, "d", scale)?,
            })
        })
        .collect::<Result<_, ExportError>>()?;
    // `[base]` and `[tool]` as fixed joints: from the root link `base` to link0, and from DH
    // frame n to the link `tool`.
    let fixed = |which: Fixed| -> Result<Option<Placement>, ExportError> {
        let Some(t) = mech.placement(which) else {
            return Ok(None);
        };
        let key = match which {
            Fixed::Base => "[base] xyz",
            Fixed::Tool => "[tool] xyz",
        };
        let [x, y, z] = t.xyz();
        Ok(Some(Placement {
            xyz: [
                length(x, 0, key, scale)?,
                length(y, 0, key, scale)?,
                length(z, 0, key, scale)?,
            ],
            rpy: t.rpy_radians(),
        }))
    };
    let (base, tool) = (fixed(Fixed::Base)?, fixed(Fixed::Tool)?);
    let inertials: Vec<_> = (1..=n)
        .map(|j| inertial(mech, j, scale))
        .collect::<Result<_, _>>()?;
    let gravity: Option<[f64; 3]> = match mech.gravity() {
        Some(g) => Some([
            value(&g[0], 0, "gravity")?.to_f64(),
            value(&g[1], 0, "gravity")?.to_f64(),
            value(&g[2], 0, "gravity")?.to_f64(),
        ]),
        None => None,
    };
    let constant = |row: &Row| match mech.convention() {
        Convention::Standard => standard_constant(row),
        Convention::Modified => modified_constant(row),
    };
    let name = mech.name().unwrap_or("mechanism");
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    let _ = writeln!(
        out,
        "<!-- dhomega export of {} ({}), {} DH, {n} joint{}: link i moves with joint i;",
        comment(source),
        comment(name),
        mech.convention().name(),
        if n == 1 { "" } else { "s" }
    );
    let _ = match mech.convention() {
        Convention::Standard => writeln!(
            out,
            "     link0 is DH frame 0, link i is DH frame i - 1 turned (or slid) by joint i, and frame{n} is DH frame {n}."
        ),
        Convention::Modified => writeln!(out, "     link i is DH frame i."),
    };
    let unit = match mech.length_unit() {
        Some(u) if scale != 1.0 => format!("the file's {u} turned into metres"),
        _ => "in metres".to_owned(),
    };
    let _ = writeln!(
        out,
        "     Lengths {unit}. A joint the file gives no limits is continuous (revolute) or has a zero range (prismatic); effort and velocity are 0, unknown to a mechanism file."
    );
    if base.is_some() || tool.is_some() {
        let _ = writeln!(
            out,
            "     {}",
            match (&base, &tool) {
                (Some(_), Some(_)) =>
                    "The file's [base] places link0 in the root link base, and its [tool] the link tool.",
                (Some(_), None) => "The file's [base] places link0 in the root link base.",
                _ => "The file's [tool] places the link tool.",
            }
        );
    }
    let frictions: Vec<JointDynamics> = (1..=n)
        .map(|j| joint_dynamics(mech, j, rows[j - 1].revolute, scale))
        .collect();
    if frictions.iter().any(|f| f.element.is_some()) {
        let _ = writeln!(
            out,
            "     A joint's viscous and one-valued Coulomb friction are its <dynamics damping friction>."
        );
    }
    // Each part left out, with the joints it is left out of.
    let mut left: Vec<(&str, Vec<String>)> = Vec::new();
    for (k, f) in frictions.iter().enumerate() {
        for part in &f.left_out {
            match left.iter_mut().find(|(p, _)| p == part) {
                Some((_, joints)) => joints.push((k + 1).to_string()),
                None => left.push((part, vec![(k + 1).to_string()])),
            }
        }
    }
    if !left.is_empty() {
        let parts: Vec<String> = left
            .iter()
            .map(|(part, joints)| {
                format!(
                    "the {part} (joint{} {})",
                    if joints.len() == 1 { "" } else { "s" },
                    joints.join(", ")
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "     Left out, as a URDF holds no rotor inertia, one Coulomb friction per joint and numbers only: {}.",
            parts.join(", ")
        );
    }
    let root = if base.is_some() { "base" } else { "link0" };
    let _ = match gravity {
        Some([0.0, 0.0, -9.81]) => writeln!(
            out,
            "     Gravity [0, 0, -9.81] in {root}'s frame, as the file gives it (what URDF tools assume). -->"
        ),
        Some(g) => writeln!(
            out,
            "     The file's gravity, [{}, {}, {}] in {root}'s frame, is not in the URDF (tools assume [0, 0, -9.81]). -->",
            number(g[0]),
            number(g[1]),
            number(g[2])
        ),
        None => writeln!(
            out,
            "     The file gives no gravity (g along -z of {root}, symbolic); tools assume [0, 0, -9.81] in {root}'s frame. -->"
        ),
    };
    let _ = writeln!(out, "<robot name=\"{}\">", escape::xml(name));
    if let Some(b) = &base {
        let _ = writeln!(
            out,
            "  <link name=\"base\"/>\n  <link name=\"link0\"/>\n  <joint name=\"base_fixed\" type=\"fixed\"><parent link=\"base\"/><child link=\"link0\"/>{}</joint>",
            b.origin()
        );
    } else {
        out += "  <link name=\"link0\"/>\n";
    }
    const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut previous: Option<Placement> = None;
    for (i, (row, inertial)) in rows.iter().zip(&inertials).enumerate() {
        let j = i + 1;
        // Numbers only (symbols were refused above), so the constant part exists.
        let (placement, rotation) = constant(row).expect("a numeric row");
        // Standard: joint j sits where row j − 1's constant part ends, and the link's DH frame
        // is this row's constant part on from it. Modified: joint j's origin is this row's
        // constant part, and the link's frame is its DH frame.
        let (joint_origin, frame) = match mech.convention() {
            Convention::Standard => (previous.replace(placement.clone()), (placement, rotation)),
            Convention::Modified => (
                Some(placement),
                (
                    Placement {
                        xyz: std::array::from_fn(|_| Num::of(Rational::ZERO)),
                        rpy: [0.0; 3],
                    },
                    IDENTITY,
                ),
            ),
        };
        let _ = write!(out, "  <link name=\"link{j}\">");
        if let Some((mass, com, tensor)) = inertial {
            // The centre in the URDF link's frame: the DH frame's origin there plus the
            // centre turned into its axes (exact where the turn is a quarter turn).
            let (at, axes) = frame;
            let xyz: [Num; 3] = std::array::from_fn(|r| {
                combine(&[
                    (1.0, &at.xyz[r]),
                    (axes[r][0], &com[0]),
                    (axes[r][1], &com[1]),
                    (axes[r][2], &com[2]),
                ])
            });
            let [xx, yy, zz, xy, xz, yz] = tensor.clone().map(|t| t.text());
            let _ = write!(
                out,
                "\n    <inertial>{}<mass value=\"{}\"/>\
                 <inertia ixx=\"{xx}\" iyy=\"{yy}\" izz=\"{zz}\" ixy=\"{xy}\" ixz=\"{xz}\" iyz=\"{yz}\"/></inertial>\n  ",
                Placement { xyz, rpy: at.rpy }.origin(),
                mass.text()
            );
        }
        out += "</link>\n";
        let limits = &mech.link(j).limits;
        let kind = match (row.revolute, limits) {
            (true, None) => "continuous",
            (true, Some(_)) => "revolute",
            (false, _) => "prismatic",
        };
        let _ = write!(
            out,
            "  <joint name=\"joint{j}\" type=\"{kind}\"><parent link=\"link{i}\"/><child link=\"link{j}\"/>"
        );
        if let Some(o) = &joint_origin {
            out += &o.origin();
        }
        out += "<axis xyz=\"0 0 1\"/>";
        // A revolute joint's limits are the file's radians as they are (a quarter turn stays
        // one); a prismatic joint's are turned into metres, the product's noise rounded off.
        let limit = |x: f64| match (row.revolute, scale == 1.0) {
            (true, _) | (false, true) => number(x),
            (false, false) => number(computed(x * scale)),
        };
        match limits {
            Some(l) => {
                let _ = write!(
                    out,
                    "<limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                    limit(l.lower),
                    limit(l.upper)
                );
            }
            None if !row.revolute => {
                out += "<limit lower=\"0\" upper=\"0\" effort=\"0\" velocity=\"0\"/>";
            }
            None => {}
        }
        if let Some(element) = &frictions[i].element {
            out += element;
        }
        out += "</joint>\n";
    }
    if let Some(last) = previous {
        let _ = writeln!(
            out,
            "  <link name=\"frame{n}\"/>\n  <joint name=\"frame{n}_fixed\" type=\"fixed\"><parent link=\"link{n}\"/><child link=\"frame{n}\"/>{}</joint>",
            last.origin()
        );
    }
    if let Some(t) = &tool {
        let parent = match mech.convention() {
            Convention::Standard => format!("frame{n}"),
            Convention::Modified => format!("link{n}"),
        };
        let _ = writeln!(
            out,
            "  <link name=\"tool\"/>\n  <joint name=\"tool_fixed\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"tool\"/>{}</joint>",
            t.origin()
        );
    }
    out += "</robot>\n";
    Ok(out)
}
