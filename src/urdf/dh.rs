//! A URDF chain's standard DH table, from its joint axes as lines in space at q = 0 (common
//! normals, with stated rules for parallel, intersecting and coincident axes), and the fixed
//! transforms before frame 0 (base) and after frame n (tool) that the table does not hold.

use super::{Chain, JointType};
use crate::algebra::Rational;
use crate::mechanism::Convention;
use crate::numeric::geometry::{
    M3, V3, add, cross, dot, identity, norm, origin_of, rigid_inverse, rotate, rotation, scale,
    sub, unit,
};
use crate::numeric::{Mat4, mul, urdf::origin};

/// A twist or offset within this many radians (0.2″) of a multiple of π/2 is that multiple:
/// descriptions write a quarter turn as `1.5707963267948966`, `1.570796325` or `1.570796`.
pub const ANGLE_SNAP: f64 = 1e-6;
/// A length within this much of 0 (in the file's unit) is 0.
pub const LENGTH_SNAP: f64 = 1e-9;
/// A length is the shortest decimal within this much (relative) of its computed value, so
/// that a sum of the file's decimals reads as their sum (0.0823, not 0.08230000000000001).
pub const LENGTH_DIGITS_TOLERANCE: f64 = 1e-12;

/// One row of the table and the URDF joint it comes from.
#[derive(Clone, Debug, PartialEq)]
pub struct DhRow {
    pub joint: String,
    pub prismatic: bool,
    /// θ at q = 0 (the joint variable is added for a revolute joint).
    pub theta: f64,
    /// d at q = 0 (the joint variable is added for a prismatic joint).
    pub d: f64,
    pub a: f64,
    pub alpha: f64,
    /// What was snapped to a quarter turn (`"theta"`, `"alpha"`), or the next joint's axis
    /// made parallel to this one's, and by how many radians.
    pub snapped: Vec<(&'static str, f64)>,
    /// d and a exactly, sums of the URDF's decimals, when every rotation of the chain is a
    /// quarter turn (`super::exact`); `d` and `a` are then their doubles.
    pub exact_d: Option<Rational>,
    pub exact_a: Option<Rational>,
}

/// The table, and where it sits: `base` is DH frame 0 in the URDF base link's frame, `tool`
/// the chain's tip link in DH frame n, so that the tip's frame is base · T_{0,n}(q) · tool.
#[derive(Clone, Debug, PartialEq)]
pub struct DhTable {
    /// The rows' convention (standard: A_i = Rz Tz Tx Rx; modified: Rx Tx Rz Tz).
    pub convention: Convention,
    pub rows: Vec<DhRow>,
    pub base: Mat4,
    pub tool: Mat4,
    /// `base`'s and `tool`'s translations exactly from the URDF's digits, where the table is
    /// exact (every rotation a quarter turn).
    pub exact_base: Option<[Rational; 3]>,
    pub exact_tool: Option<[Rational; 3]>,
    /// Each DH link's inertial data in its own frame (`None` when none of its URDF links has
    /// any): the URDF links it carries merged by the parallel-axis theorem.
    pub inertials: Vec<Option<LinkInertial>>,
    /// For each DH link, the URDF links it carries (the child of its joint, and every link
    /// fixed to it, on the chain or beside it).
    pub carried: Vec<Vec<String>>,
    /// URDF links that move with a joint off the chain (a gripper's fingers): not carried.
    pub off_chain: Vec<String>,
}

/// A DH link's mass, centre of mass and inertia about the centre of mass, in its frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkInertial {
    pub mass: f64,
    pub com: [f64; 3],
    /// ixx, iyy, izz, ixy, ixz, iyz.
    pub inertia: [f64; 6],
    /// The same, exactly from the URDF's decimals, where every rotation on the way is a
    /// quarter turn (and the doubles agree with it).
    pub exact: Option<super::exact::ExactInertial>,
}

/// The frame with axes x, z (y = z × x) and origin o.
fn frame(x: V3, z: V3, o: V3) -> Mat4 {
    let y = cross(z, x);
    [
        [x[0], y[0], z[0], o[0]],
        [x[1], y[1], z[1], o[1]],
        [x[2], y[2], z[2], o[2]],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// The angle from `from` to `to` about `axis` (all unit, `from` and `to` ⟂ `axis`).
fn angle_about(from: V3, to: V3, axis: V3) -> f64 {
    dot(cross(from, to), axis).atan2(dot(from, to))
}

/// A multiple of π/2 when within [`ANGLE_SNAP`] of one, 0 for −0.
fn snap_angle(x: f64) -> f64 {
    let k = (x / std::f64::consts::FRAC_PI_2).round();
    let snapped = if (x - k * std::f64::consts::FRAC_PI_2).abs() <= ANGLE_SNAP {
        // π, not −π, for a half turn.
        let k = if k == -2.0 { 2.0 } else { k };
        k * std::f64::consts::FRAC_PI_2
    } else {
        x
    };
    snapped + 0.0
}

/// An angle difference brought into (−π, π] (a half turn written as −π and as π differ by 2π).
fn remainder(x: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    x - tau * (x / tau).round()
}

pub(super) fn snap_length(x: f64) -> f64 {
    if x.abs() <= LENGTH_SNAP {
        return 0.0;
    }
    shortest(x)
}

/// The shortest decimal within [`LENGTH_DIGITS_TOLERANCE`] (relative) of `x`.
fn shortest(x: f64) -> f64 {
    shortest_within(x, LENGTH_DIGITS_TOLERANCE * x.abs())
}

/// The shortest decimal within `tolerance` of `x`.
pub(super) fn shortest_within(x: f64, tolerance: f64) -> f64 {
    (1..=17)
        .map(|digits| format!("{x:.*e}", digits - 1).parse::<f64>().unwrap_or(x))
        .find(|y| (y - x).abs() <= tolerance)
        .unwrap_or(x)
}

/// The standard DH table of a chain (its moving joints, in order), from the joint axes at
/// q = 0, each z_{i−1} along joint i's axis in the URDF's direction (so θ_i or d_i is q_i plus
/// the row's value):
/// - frame 0's origin is the foot of the base origin on joint 1's axis, its x the base's x
///   (or y, when x is along the axis) made perpendicular to z_0;
/// - x_i's direction (a normal's sign) makes θ_i at q = 0 fall in (−90°, 90°];
/// - skew axes: x_i along their common normal, O_i its foot on axis i + 1;
/// - parallel axes: the normal through O_{i−1} (d_i = 0);
/// - intersecting axes: x_i = z_{i−1} × z_i at the intersection (a_i = 0);
/// - coincident axes: x_i = x_{i−1}, O_i = O_{i−1};
/// - frame n: x_n = x_{n−1}, its origin the foot of the tip's origin on axis n.
///
/// Fixed joints only move the axes; what stands before frame 0 and after frame n is `base`
/// and `tool`.
pub fn dh_table(chain: &Chain<'_>) -> DhTable {
    dh_table_in(chain, Convention::Standard)
}

/// The chain's table in `convention`. The modified table is the standard one read with α
/// and a one row later (Tx and Rx commute): row i holds α_{i−1}, a_{i−1}, θ_i, d_i, with
/// α_0 = a_0 = 0, the standard row n's Tx(a_n) Rx(α_n) goes into the tool, and each link's
/// frame is DH frame i on joint i's axis, where its inertial data are written.
pub fn dh_table_in(chain: &Chain<'_>, convention: Convention) -> DhTable {
    // Each moving joint's axis line, and the tip's frame, at q = 0.
    let mut at = identity();
    let mut axes: Vec<(V3, V3, &super::Joint)> = Vec::new();
    for j in &chain.joints {
        at = mul(&at, &origin(&j.origin));
        if j.kind != JointType::Fixed {
            let local = j.axis.clone().map(|n| n.value);
            let direction = unit(std::array::from_fn(|r| {
                (0..3).map(|c| at[r][c] * local[c]).sum::<f64>()
            }));
            axes.push((origin_of(&at), direction, j));
        }
    }
    let tip = at;
    let n = axes.len();
    let z0 = axes[0].1;
    let o0 = {
        let (p, u, _) = axes[0];
        sub(p, scale(dot(p, u), u))
    };
    let x0 = {
        let along = |v: V3| sub(v, scale(dot(v, z0), z0));
        let x = along([1.0, 0.0, 0.0]);
        unit(if norm(x) > 1e-6 {
            x
        } else {
            along([0.0, 1.0, 0.0])
        })
    };
    let base = frame(x0, z0, o0);
    let (mut o, mut x, mut z) = (o0, x0, z0);
    let mut rows = Vec::with_capacity(n);
    for i in 0..n {
        let mut made_parallel = 0.0;
        let (next_x, next_z, next_o, foot) = if i + 1 < n {
            let (p, u, _) = axes[i + 1];
            let c = cross(z, u);
            // Axes within ANGLE_SNAP of parallel are made parallel (z_i = ±z_{i−1}, along
            // the URDF's axis): the common normal of nearly parallel lines is far off and
            // ill-conditioned, and 0/0 when they are exactly so.
            if norm(c) <= ANGLE_SNAP {
                made_parallel = norm(c).asin();
                let u = if dot(z, u) < 0.0 { scale(-1.0, z) } else { z };
                let w = sub(p, o);
                let w_perp = sub(w, scale(dot(w, z), z));
                if norm(w_perp) <= LENGTH_SNAP {
                    (x, u, o, o)
                } else {
                    (unit(w_perp), u, add(o, w_perp), o)
                }
            } else {
                // The closest points of the two lines: o + s z and p + t u.
                let r = sub(o, p);
                let (b, dd, e) = (dot(z, u), dot(z, r), dot(u, r));
                let denom = 1.0 - b * b;
                let s = (b * e - dd) / denom;
                let t = (e - b * dd) / denom;
                let (p1, p2) = (add(o, scale(s, z)), add(p, scale(t, u)));
                let normal = sub(p2, p1);
                if norm(normal) <= LENGTH_SNAP {
                    (unit(c), u, p1, p1)
                } else {
                    (unit(normal), u, p2, p1)
                }
            }
        } else {
            let t = origin_of(&tip);
            let foot = add(o, scale(dot(sub(t, o), z), z));
            (x, z, foot, foot)
        };
        // x_i's direction is free (a normal's sign, or ±z_{i−1} × z_i): it is the one that
        // makes θ_i at q = 0 fall in (−90°, 90°], the zero offsets makers' and textbooks'
        // tables print (a_i and α_i take the signs that follow).
        let next_x = {
            let turn = angle_about(x, next_x, z);
            let quarter = std::f64::consts::FRAC_PI_2;
            if turn > quarter + ANGLE_SNAP || turn <= -quarter + ANGLE_SNAP {
                scale(-1.0, next_x)
            } else {
                next_x
            }
        };
        let (_, _, joint) = axes[i];
        let (theta, alpha) = (angle_about(x, next_x, z), angle_about(z, next_z, next_x));
        let (snapped_theta, snapped_alpha) = (snap_angle(theta), snap_angle(alpha));
        let snapped = [
            ("theta", theta, snapped_theta),
            ("alpha", alpha, snapped_alpha),
        ]
        .into_iter()
        .filter(|(_, x, y)| x != y && (x - y).abs() > 0.0)
        .map(|(key, x, y)| (key, remainder(x - y)))
        .filter(|(_, by)| by.abs() > 1e-12)
        .chain((made_parallel > 1e-12).then_some(("the next axis, made parallel", made_parallel)))
        .collect();
        rows.push(DhRow {
            joint: joint.name.clone(),
            prismatic: joint.kind == JointType::Prismatic,
            theta: snapped_theta,
            d: snap_length(dot(sub(foot, o), z)),
            a: snap_length(dot(sub(next_o, foot), next_x)),
            alpha: snapped_alpha,
            snapped,
            exact_d: None,
            exact_a: None,
        });
        (o, x, z) = (next_o, next_x, next_z);
    }
    let last = frame(x, z, o);
    // The exact lengths, where the rows agree with them (the same quarter turns, lengths
    // within 1e-9 of the chain's size): the doubles only locate the table.
    let mut exact_rows = None;
    if let Some(exact) = super::exact::exact_rows(chain) {
        let size = chain.size();
        let quarter = std::f64::consts::FRAC_PI_2;
        let agree = exact.rows.len() == rows.len()
            && exact.rows.iter().zip(&rows).all(|(e, r)| {
                e.theta as f64 * quarter == r.theta
                    && e.alpha as f64 * quarter == r.alpha
                    && (e.d.to_f64() - r.d).abs() <= 1e-9 * size
                    && (e.a.to_f64() - r.a).abs() <= 1e-9 * size
            });
        if agree {
            for (row, e) in rows.iter_mut().zip(&exact.rows) {
                row.d = e.d.to_f64();
                row.a = e.a.to_f64();
                row.exact_d = Some(e.d.clone());
                row.exact_a = Some(e.a.clone());
            }
            exact_rows = Some(exact);
        }
    }
    let (mut inertials, carried, off_chain) = inertials(chain, &base, &rows, convention);
    // The exact inertial data where the frames are exact, and the doubles agree with it
    // (to 1e-9 of the chain's size for a centre, of the largest moment for a tensor).
    if let Some(exact) = exact_rows
        .as_ref()
        .and_then(|e| super::exact::exact_inertials(chain, &e.rows, &carried, convention))
    {
        let size = chain.size();
        for (float, e) in inertials.iter_mut().zip(exact) {
            let (Some(f), Some(e)) = (float.as_mut(), e) else {
                continue;
            };
            let scale = f.inertia[..3].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let near = |x: &Rational, y: f64, s: f64| {
                (x.to_f64() - y).abs() <= 1e-9 * s.max(y.abs()).max(1e-300)
            };
            let agree = near(&e.mass, f.mass, f.mass)
                && e.com.iter().zip(&f.com).all(|(x, y)| near(x, *y, size))
                && e.inertia
                    .iter()
                    .zip(&f.inertia)
                    .all(|(x, y)| near(x, *y, scale));
            if agree {
                f.mass = e.mass.to_f64();
                f.com = e.com.clone().map(|x| x.to_f64());
                f.inertia = e.inertia.clone().map(|x| x.to_f64());
                f.exact = Some(e);
            }
        }
    }
    let mut tool = mul(&rigid_inverse(&last), &tip);
    if convention == Convention::Modified {
        if let Some(row) = rows.last() {
            tool = mul(&normal_transform(row), &tool);
        }
        rows = shifted(rows);
    }
    // The base and tool translations exactly, where the table is and the doubles agree.
    let size = chain.size();
    let agrees = |e: &[Rational; 3], t: &Mat4| {
        (0..3).all(|r| (e[r].to_f64() - t[r][3]).abs() <= 1e-9 * size)
    };
    let exact_base = exact_rows
        .as_ref()
        .map(|e| e.base.clone())
        .filter(|e| agrees(e, &base));
    let exact_tool = exact_rows
        .as_ref()
        .and_then(|e| match convention {
            Convention::Standard => Some(e.tool.clone()),
            Convention::Modified => e.modified_tool(),
        })
        .filter(|e| agrees(e, &tool));
    DhTable {
        convention,
        rows,
        base,
        tool,
        exact_base,
        exact_tool,
        inertials,
        carried,
        off_chain,
    }
}

/// The standard rows read as modified ones: α and a (and what was snapped of them, with the
/// next axis made parallel) one row later.
fn shifted(rows: Vec<DhRow>) -> Vec<DhRow> {
    let moves = |key: &str| key != "theta";
    let mut before: Option<DhRow> = None;
    rows.into_iter()
        .map(|row| {
            let (a, alpha, mut snapped) = match &before {
                Some(b) => (
                    b.a,
                    b.alpha,
                    b.snapped
                        .iter()
                        .filter(|(k, _)| moves(k))
                        .cloned()
                        .collect(),
                ),
                None => (0.0, 0.0, Vec::new()),
            };
            let exact_a = match &before {
                Some(b) => b.exact_a.clone(),
                None => row.exact_a.as_ref().map(|_| Rational::ZERO),
            };
            snapped.extend(row.snapped.iter().filter(|(k, _)| !moves(k)).cloned());
            let out = DhRow {
                a,
                alpha,
                snapped,
                exact_a,
                ..row.clone()
            };
            before = Some(row);
            out
        })
        .collect()
}

/// Tx(a) Rx(α) of a standard row: from DH frame i − 1 turned by θ_i, d_i to DH frame i.
fn normal_transform(row: &DhRow) -> Mat4 {
    let (sa, ca) = quarter_sin_cos(row.alpha);
    [
        [1.0, 0.0, 0.0, row.a],
        [0.0, ca, -sa, 0.0],
        [0.0, sa, ca, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// sin and cos, exactly 0 and ±1 at a quarter turn (a snapped angle is one exactly).
pub(super) fn quarter_sin_cos(x: f64) -> (f64, f64) {
    let k = x / std::f64::consts::FRAC_PI_2;
    if k == k.round() && k.abs() <= 1e9 {
        match (k as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        x.sin_cos()
    }
}

/// The standard A_i at q = 0.
fn dh_transform(row: &DhRow) -> Mat4 {
    let (st, ct) = row.theta.sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    [
        [ct, -st * ca, st * sa, row.a * ct],
        [st, ct * ca, -ct * sa, row.a * st],
        [0.0, sa, ca, row.d],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Each DH link's URDF links (the child of its moving joint and all fixed to it), their
/// inertials in base coordinates at q = 0 merged and moved into the DH frame.
fn inertials(
    chain: &Chain<'_>,
    base: &Mat4,
    rows: &[DhRow],
    convention: Convention,
) -> (Vec<Option<LinkInertial>>, Vec<Vec<String>>, Vec<String>) {
    let robot = chain.robot;
    // Every link's frame at q = 0 in the chain base's frame, below the base.
    let mut order: Vec<(String, Mat4)> = vec![(chain.base.to_owned(), identity())];
    let mut k = 0;
    while k < order.len() {
        let (name, at) = order[k].clone();
        for j in robot.child_joints(&name) {
            order.push((j.child.clone(), mul(&at, &origin(&j.origin))));
        }
        k += 1;
    }
    let frames: std::collections::HashMap<String, Mat4> = order.into_iter().collect();
    let frame_of = |name: &str| frames.get(name).copied();
    // The links that move with each moving joint of the chain: its child, and what is fixed
    // to that, transitively.
    let moving: Vec<&super::Joint> = chain.moving().collect();
    let mut carried: Vec<Vec<String>> = Vec::with_capacity(moving.len());
    for j in &moving {
        let mut group = vec![j.child.clone()];
        let mut at = 0;
        while at < group.len() {
            let name = group[at].clone();
            for f in robot
                .child_joints(&name)
                .filter(|f| f.kind == JointType::Fixed)
            {
                group.push(f.child.clone());
            }
            at += 1;
        }
        carried.push(group);
    }
    let in_chain: std::collections::HashSet<&str> =
        chain.joints.iter().map(|j| j.name.as_str()).collect();
    let beside: std::collections::HashSet<&str> = std::iter::once(chain.base)
        .chain(chain.joints.iter().map(|j| j.child.as_str()))
        .chain(carried.iter().flatten().map(String::as_str))
        .collect();
    let off_chain: Vec<String> = robot
        .joints
        .iter()
        .filter(|j| j.kind.moves() && !in_chain.contains(j.name.as_str()))
        .filter(|j| beside.contains(j.parent.as_str()))
        .map(|j| j.child.clone())
        .collect();
    let mut dh_frame = *base;
    let mut out = Vec::with_capacity(rows.len());
    for (row, group) in rows.iter().zip(&carried) {
        dh_frame = mul(&dh_frame, &dh_transform(row));
        // A modified table's link frame is on its own joint's axis: the standard frame
        // before Tx(a_i) Rx(α_i).
        let link_frame = match convention {
            Convention::Standard => dh_frame,
            Convention::Modified => mul(&dh_frame, &rigid_inverse(&normal_transform(row))),
        };
        let to_dh = rigid_inverse(&link_frame);
        // Each carried inertial as (m, c, I about c) in the DH frame.
        let parts: Vec<(f64, V3, M3)> = group
            .iter()
            .filter_map(|name| {
                let link = robot.link(name)?;
                let inertial = link.inertial.as_ref()?;
                let at = mul(&to_dh, &mul(&frame_of(name)?, &origin(&inertial.origin)));
                let [xx, yy, zz, xy, xz, yz] = inertial.inertia.clone().map(|n| n.value);
                let tensor = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
                Some((
                    inertial.mass.value,
                    origin_of(&at),
                    rotate(&rotation(&at), &tensor),
                ))
            })
            .collect();
        if parts.is_empty() {
            out.push(None);
            continue;
        }
        let mass: f64 = parts.iter().map(|p| p.0).sum();
        // A massless inertia (a rotor's share) has its tensor alone: no centre to move to.
        let com: V3 = if mass == 0.0 {
            [0.0; 3]
        } else {
            std::array::from_fn(|k| parts.iter().map(|p| p.0 * p.1[k]).sum::<f64>() / mass)
        };
        let mut inertia = [[0.0; 3]; 3];
        for (m, c, i) in &parts {
            let r = sub(*c, com);
            let rr = dot(r, r);
            for a in 0..3 {
                for b in 0..3 {
                    let e = if a == b { 1.0 } else { 0.0 };
                    inertia[a][b] += i[a][b] + m * (rr * e - r[a] * r[b]);
                }
            }
        }
        let scale = inertia[0][0]
            .abs()
            .max(inertia[1][1].abs())
            .max(inertia[2][2].abs());
        // Rounding noise off: a part 1e-12 of its kind's largest is 0, the rest the
        // shortest decimals within 1e-12 of that scale (the centre of mass carries the
        // rounding of the chain's lengths, the inertia that of its largest moment).
        let clean = |x: f64, scale: f64| {
            if x.abs() <= 1e-12 * scale {
                0.0
            } else {
                shortest_within(x, LENGTH_DIGITS_TOLERANCE * scale.max(x.abs())) + 0.0
            }
        };
        // The centre of mass against the chain's own lengths, whose rounding it carries.
        let size = chain.size();
        out.push(Some(LinkInertial {
            mass: shortest(mass),
            com: com.map(|x| clean(x, size)),
            inertia: [
                inertia[0][0],
                inertia[1][1],
                inertia[2][2],
                inertia[0][1],
                inertia[0][2],
                inertia[1][2],
            ]
            .map(|x| clean(x, scale)),
            exact: None,
        }));
    }
    (out, carried, off_chain)
}
