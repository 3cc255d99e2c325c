//! The mechanism file of an imported URDF chain: its DH table and inertials as TOML that
//! every command reads, with comments naming each row's URDF joint and links and what the
//! table does not hold (the base and tool transforms).

use super::{Chain, DhTable};
use crate::escape;
use crate::numeric::Mat4;

/// The gravity of the URDF's world, in the base link's frame (URDF leaves it to the user:
/// this is ROS's and Gazebo's).
pub const WORLD_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A number as the file writes it: the shortest decimal that reads back as the same double.
fn number(x: f64) -> String {
    format!("{}", x + 0.0)
}

/// An exact value as the file writes it: its decimal, or the string "p/q" of a fraction no
/// decimal writes (which the loader reads back exactly).
fn exact_number(r: &crate::algebra::Rational) -> String {
    r.decimal_text().unwrap_or_else(|| format!("\"{r}\""))
}

/// An angle: a multiple of 90° as degrees (exact in every output), otherwise radians.
fn angle(x: f64) -> String {
    let k = x / std::f64::consts::FRAC_PI_2;
    if k == k.round() && k.abs() <= 8.0 {
        format!("\"{}deg\"", (k as i64) * 90)
    } else {
        number(x)
    }
}

/// A fixed transform as a mechanism file holds it in `[base]` or `[tool]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrittenPlacement {
    /// Roll, pitch and yaw.
    pub rpy: [PlacementAngle; 3],
    /// The translation, float noise off.
    pub xyz: [f64; 3],
    /// How far the rotation was moved to write it (radians, about): the largest distance of
    /// a rotation entry from the 0 or ±1 it was taken for, or the angles snapped to quarter
    /// turns, added up.
    pub snapped: f64,
}

/// A roll, pitch or yaw as the file writes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlacementAngle {
    /// A quarter-turn count: exact.
    Quarter(i64),
    /// Any other angle, in radians.
    Radians(f64),
}

impl WrittenPlacement {
    fn is_identity(&self) -> bool {
        self.rpy == [PlacementAngle::Quarter(0); 3] && self.xyz == [0.0, 0.0, 0.0]
    }

    /// `true` when every angle is a quarter turn (the rotation is exact).
    pub fn is_quarter(&self) -> bool {
        self.rpy
            .iter()
            .all(|a| matches!(a, PlacementAngle::Quarter(_)))
    }
}

/// `t` as a [`WrittenPlacement`]: quarter turns, the fewest and smallest, when its rotation
/// is a signed permutation within the angles' snapping tolerance ([`super::dh::ANGLE_SNAP`]);
/// otherwise URDF's roll, pitch and yaw of the rotation (R = Rz(yaw) Ry(pitch) Rx(roll), roll
/// 0 where the pitch is ±90°), each within the tolerance of a quarter turn written as one.
pub fn placement(t: &Mat4) -> WrittenPlacement {
    let xyz = [0, 1, 2].map(|r| super::dh::snap_length(t[r][3]));
    if let Some((rpy, snapped)) = quarter_rotation(t) {
        return WrittenPlacement {
            rpy: rpy.map(PlacementAngle::Quarter),
            xyz,
            snapped,
        };
    }
    let pitch = (-t[2][0]).atan2(t[0][0].hypot(t[1][0]));
    let (roll, yaw) = if t[0][0].hypot(t[1][0]) <= 1e-12 {
        (0.0, (-t[0][1]).atan2(t[1][1]))
    } else {
        (t[2][1].atan2(t[2][2]), t[1][0].atan2(t[0][0]))
    };
    let mut snapped = 0.0;
    let rpy = [roll, pitch, yaw].map(|x| {
        let k = (x / std::f64::consts::FRAC_PI_2).round();
        let by = (x - k * std::f64::consts::FRAC_PI_2).abs();
        if by <= super::dh::ANGLE_SNAP {
            snapped += by;
            PlacementAngle::Quarter(k as i64)
        } else {
            // The shortest decimal within 1e-15 rad: a URDF's `-0.785398163397` stays so.
            let short = super::dh::shortest_within(x, 1e-15);
            snapped += (short - x).abs();
            PlacementAngle::Radians(short)
        }
    });
    WrittenPlacement { rpy, xyz, snapped }
}

/// The quarter turns of a rotation that is a signed permutation to within the snapping
/// tolerance, and the largest distance of an entry from its 0 or ±1.
fn quarter_rotation(t: &Mat4) -> Option<([i64; 3], f64)> {
    let mut target = [[0i8; 3]; 3];
    let mut snapped = 0.0f64;
    for (r, row) in target.iter_mut().enumerate() {
        for (c, e) in row.iter_mut().enumerate() {
            let x = t[r][c];
            *e = [0i8, 1, -1]
                .into_iter()
                .find(|k| (x - *k as f64).abs() <= super::dh::ANGLE_SNAP)?;
            snapped = snapped.max((x - *e as f64).abs());
        }
    }
    Some((crate::mechanism::quarter_rpy_of(target)?, snapped))
}

/// The file's `[base]` or `[tool]` of `t`: `None` for the identity (which the file says by
/// leaving the table out).
pub fn written_placement(t: &Mat4) -> Option<WrittenPlacement> {
    Some(placement(t)).filter(|p| !p.is_identity())
}

/// `[base]` or `[tool]` as TOML.
fn placement_table(
    key: &str,
    p: &WrittenPlacement,
    exact: Option<&[crate::algebra::Rational; 3]>,
) -> String {
    let rpy = |a: PlacementAngle| match a {
        PlacementAngle::Quarter(k) => format!("\"{}deg\"", k * 90),
        PlacementAngle::Radians(x) => number(x),
    };
    let mut out = format!("[{key}]\n");
    if p.snapped > 1e-15 {
        out += &format!(
            "# rotation snapped to quarter turns, by {:.1e} rad\n",
            p.snapped
        );
    }
    // The URDF's digits where the table is exact (a length snapped to 0 stays 0).
    let length = |k: usize| match exact {
        Some(e) if p.xyz[k] != 0.0 => exact_number(&e[k]),
        _ => number(p.xyz[k]),
    };
    out += &format!(
        "xyz = [{}, {}, {}]\nrpy = [{}, {}, {}]\n",
        length(0),
        length(1),
        length(2),
        rpy(p.rpy[0]),
        rpy(p.rpy[1]),
        rpy(p.rpy[2])
    );
    out
}

/// `name` for a `#` comment: on one line, every invisible character spelled out.
fn shown(name: &str) -> String {
    escape::visible(name).into_owned()
}

/// The mechanism file of `table`, from the URDF shown as `source`.
pub fn mechanism_file(chain: &Chain<'_>, table: &DhTable, source: &str) -> String {
    let robot = chain.robot;
    let base = placement(&table.base);
    let tool = placement(&table.tool);
    // Gravity in the base link's axes, which the file's [base] turns into frame 0.
    let g0: Vec<String> = WORLD_GRAVITY.iter().map(|x| number(*x)).collect();
    let mut out = format!(
        "# dhomega import of the URDF {} ({}), the chain from link {} to link {}, {} DH.\n",
        shown(source),
        shown(&robot.name),
        shown(chain.base),
        shown(chain.tip),
        table.convention.name()
    );
    let n = table.rows.len();
    let (base_link, tip_link) = (shown(chain.base), shown(chain.tip));
    out += &if base.is_identity() {
        format!("# DH frame 0 is the frame of link {base_link}")
    } else {
        format!("# [base] is DH frame 0 in the frame of link {base_link}")
    };
    out += &if tool.is_identity() {
        format!("; link {tip_link} is DH frame {n}.\n")
    } else {
        format!("; [tool] is link {tip_link} in DH frame {n}.\n")
    };
    out += &format!(
        "# Positions, base-frame quantities and gravity (the URDF world's [0, 0, -9.81]) are in\n# the frame of link {base_link}. Twists and offsets within 1e-6 rad of a quarter turn\n"
    );
    out += "# are that quarter turn; each link's inertial data is that of the URDF links it\n";
    out += "# carries, merged, in its DH frame.\n";
    for part in &table.off_chain {
        out += &format!(
            "# Not carried: link {}, moved by a joint beside the chain.\n",
            shown(part)
        );
    }
    // A mechanism's name is one line of visible text: invisible characters spelled out.
    let name: String = shown(&robot.name)
        .chars()
        .take(crate::mechanism::MAX_NAME_LEN)
        .collect();
    if !name.is_empty() {
        out += &format!("\nname = {}\n", escape::toml_string(&name));
    }
    if table.convention == crate::mechanism::Convention::Modified {
        out += "convention = \"modified\"\n";
    }
    out += "angle_unit = \"radian\"\n";
    out += &format!("gravity = [{}, {}, {}]\n", g0[0], g0[1], g0[2]);
    for (key, t, exact) in [
        ("base", &table.base, &table.exact_base),
        ("tool", &table.tool, &table.exact_tool),
    ] {
        if let Some(p) = written_placement(t) {
            out += "\n";
            out += &placement_table(key, &p, exact.as_ref());
        }
    }
    for (i, (((row, inertial), carried), joint)) in table
        .rows
        .iter()
        .zip(&table.inertials)
        .zip(&table.carried)
        .zip(chain.moving())
        .enumerate()
    {
        let links: Vec<String> = carried.iter().map(|l| shown(l)).collect();
        out += &format!(
            "\n# joint {}: URDF joint {}, carrying link {}\n[[link]]\n",
            i + 1,
            shown(&row.joint),
            links.join(", ")
        );
        for (key, by) in &row.snapped {
            match *key {
                "theta" | "alpha" => {
                    out += &format!("# {key} snapped to a quarter turn, by {by:.1e} rad\n")
                }
                other => out += &format!("# {other}, by {by:.1e} rad\n"),
            }
        }
        if row.prismatic {
            out += "joint = \"prismatic\"\n";
        }
        // Exact where the chain's rotations are quarter turns: the sums of the URDF's decimals.
        let length = |exact: &Option<crate::algebra::Rational>, x: f64| {
            exact
                .as_ref()
                .and_then(|r| r.decimal_text())
                .unwrap_or_else(|| number(x))
        };
        out += &format!(
            "theta = {}\nd = {}\na = {}\nalpha = {}\n",
            angle(row.theta),
            length(&row.exact_d, row.d),
            length(&row.exact_a, row.a),
            angle(row.alpha)
        );
        // The URDF's range of q (a continuous joint has none; a revolute one's is in radians,
        // a prismatic one's in metres, as the file's numbers are).
        if let Some(limit) = joint
            .limit
            .as_ref()
            .filter(|_| joint.kind != super::JointType::Continuous)
        {
            let (lower, upper) = (limit.lower.value, limit.upper.value);
            if lower < upper {
                let text = |x: f64| match joint.kind {
                    super::JointType::Prismatic => number(x),
                    _ => angle(x),
                };
                out += &format!("limits = [{}, {}]\n", text(lower), text(upper));
            } else {
                out += &format!(
                    "# the URDF's limit [{}, {}] is no range: left out\n",
                    number(lower),
                    number(upper)
                );
            }
        }
        // <dynamics damping friction>: the joint's viscous and Coulomb friction (the same
        // whichever way the DH row's z points along the URDF's axis).
        let f = &joint.friction;
        if f.damping.is_some() || f.friction.is_some() {
            out += "# the URDF's <dynamics damping friction>: viscous and Coulomb friction\n";
        }
        // The URDF's digits as written, all of them (a double would keep only 17).
        let written = |n: &super::Number| {
            super::exact::exact(n).map_or_else(|| number(n.value), |r| exact_number(&r))
        };
        if let Some(damping) = &f.damping {
            out += &format!("viscous = {}\n", written(damping));
        }
        if let Some(friction) = &f.friction {
            out += &format!("coulomb = {}\n", written(friction));
        }
        match inertial {
            Some(p) => {
                // Exact where the frames are (a decimal, or "p/q" where a merged centre of
                // mass Σ m c / Σ m is no decimal); else the doubles, their noise off.
                let (mass, com, inertia) = match &p.exact {
                    Some(e) => (
                        exact_number(&e.mass),
                        e.com.clone().map(|x| exact_number(&x)),
                        e.inertia.clone().map(|x| exact_number(&x)),
                    ),
                    None => (number(p.mass), p.com.map(number), p.inertia.map(number)),
                };
                out += &format!(
                    "mass = {}\ncom = [{}, {}, {}]\n",
                    mass, com[0], com[1], com[2]
                );
                let [xx, yy, zz, xy, xz, yz] = inertia;
                out += &format!(
                    "inertia = {{ ixx = {xx}, iyy = {yy}, izz = {zz}, ixy = {xy}, ixz = {xz}, iyz = {yz}, about = \"com\" }}\n"
                );
            }
            None => {
                out += "# no <inertial> on its links: no mass\nmass = 0\ncom = [0, 0, 0]\n";
                out += "inertia = { ixx = 0, iyy = 0, izz = 0, about = \"com\" }\n";
            }
        }
    }
    out
}
