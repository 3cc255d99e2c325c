//! The DH lengths of a chain whose rotations are all quarter turns, exactly. When every
//! `<origin rpy>` is a quarter turn in each angle (within [`ANGLE_SNAP`]) and every moving
//! axis lies along one of its frame's axes, every frame is a signed permutation and a
//! translation, and each d_i and a_i is a sum of the URDF's own decimals. They are computed
//! here in exact rationals from the numbers' text, by the same rules as the floating-point
//! table, so a CAD value's 17 digits come through as written.

use super::dh::{ANGLE_SNAP, LENGTH_SNAP};
use super::{Chain, JointType, Number, Origin};
use crate::algebra::Rational;
use crate::mechanism::exact_decimal;

/// A signed permutation matrix.
type Turn = [[i64; 3]; 3];
/// An exact point or vector.
type Point = [Rational; 3];

fn times(a: &Turn, b: &Turn) -> Turn {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `k` quarter turns about axis `axis` (0: x, 1: y, 2: z).
fn quarter(axis: usize, k: i64) -> Turn {
    let (s, c) = match k.rem_euclid(4) {
        0 => (0, 1),
        1 => (1, 0),
        2 => (0, -1),
        _ => (-1, 0),
    };
    match axis {
        0 => [[1, 0, 0], [0, c, -s], [0, s, c]],
        1 => [[c, 0, s], [0, 1, 0], [-s, 0, c]],
        _ => [[c, -s, 0], [s, c, 0], [0, 0, 1]],
    }
}

/// The number of quarter turns `x` is, within [`ANGLE_SNAP`].
fn quarters(x: f64) -> Option<i64> {
    let k = (x / std::f64::consts::FRAC_PI_2).round();
    ((x - k * std::f64::consts::FRAC_PI_2).abs() <= ANGLE_SNAP && k.abs() <= 1e6)
        .then_some(k as i64)
}

/// A URDF number as the exact decimal its text writes, not the nearest double.
pub(super) fn exact(n: &Number) -> Option<Rational> {
    exact_decimal(n.text.trim())
}

fn add(a: &Point, b: &Point) -> Option<Point> {
    let [x, y, z] = [0, 1, 2].map(|k| a[k].checked_add(&b[k]).ok());
    Some([x?, y?, z?])
}

fn sub(a: &Point, b: &Point) -> Option<Point> {
    let [x, y, z] = [0, 1, 2].map(|k| a[k].checked_sub(&b[k]).ok());
    Some([x?, y?, z?])
}

/// `t` turned by the permutation `r`.
fn turn(r: &Turn, t: &Point) -> Option<Point> {
    let row = |i: usize| -> Option<Rational> {
        let mut sum = Rational::ZERO;
        for (k, &e) in r[i].iter().enumerate() {
            sum = match e {
                0 => sum,
                1 => sum.checked_add(&t[k]).ok()?,
                _ => sum.checked_sub(&t[k]).ok()?,
            };
        }
        Some(sum)
    };
    Some([row(0)?, row(1)?, row(2)?])
}

/// The component of `p` along the unit axis `u` (a signed basis vector).
fn along(p: &Point, u: [i64; 3]) -> Option<Rational> {
    let k = u.iter().position(|&e| e != 0)?;
    Some(if u[k] > 0 {
        p[k].clone()
    } else {
        Rational::ZERO.checked_sub(&p[k]).ok()?
    })
}

/// `s · u` for a signed basis vector `u`.
fn scaled(s: &Rational, u: [i64; 3]) -> Option<Point> {
    let neg = Rational::ZERO.checked_sub(s).ok()?;
    Some(std::array::from_fn(|k| match u[k] {
        0 => Rational::ZERO,
        1 => s.clone(),
        _ => neg.clone(),
    }))
}

fn cross(a: [i64; 3], b: [i64; 3]) -> [i64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [i64; 3], b: [i64; 3]) -> i64 {
    (0..3).map(|k| a[k] * b[k]).sum()
}

fn tiny(x: &Rational) -> bool {
    x.to_f64().abs() <= LENGTH_SNAP
}

/// A vector whose components are 0 but for one (within [`LENGTH_SNAP`]): that one's axis,
/// signed; `None` when two are not (the direction is no frame axis).
fn direction(v: &Point) -> Option<[i64; 3]> {
    let big: Vec<usize> = (0..3).filter(|&k| !tiny(&v[k])).collect();
    match big.as_slice() {
        [k] => {
            let mut u = [0; 3];
            u[*k] = if v[*k].is_negative() { -1 } else { 1 };
            Some(u)
        }
        _ => None,
    }
}

/// The rotation of an `<origin>`, when its roll, pitch and yaw are quarter turns.
fn origin_turn(o: &Origin) -> Option<Turn> {
    let [r, p, y] = [0, 1, 2].map(|k| quarters(o.rpy[k].value));
    Some(times(
        &quarter(2, y?),
        &times(&quarter(1, p?), &quarter(0, r?)),
    ))
}

/// One row's exact d and a, with its θ and α in quarter turns, and the frames its link's
/// inertial data is given in.
pub struct ExactRow {
    pub d: Rational,
    pub a: Rational,
    pub theta: i64,
    pub alpha: i64,
    /// Standard DH frame i in the chain base's frame: its axes (columns) and origin.
    standard: (Turn, Point),
    /// The modified (Craig) link frame i: on joint i's axis, x along x_i, at the foot.
    modified: (Turn, Point),
}

/// The frame of axes x and z (and y = z × x) as a matrix of columns.
fn axes_of(x: [i64; 3], z: [i64; 3]) -> Turn {
    let y = cross(z, x);
    std::array::from_fn(|r| [x[r], y[r], z[r]])
}

/// The signed angle about `axis` from `from` to `to`, all frame axes, in quarter turns.
fn turn_about(from: [i64; 3], to: [i64; 3], axis: [i64; 3]) -> i64 {
    match (dot(from, to), dot(cross(from, to), axis)) {
        (1, _) => 0,
        (-1, _) => 2,
        (_, s) if s > 0 => 1,
        _ => -1,
    }
}

/// The chain's standard rows, exactly, by the floating-point table's rules (frame 0 at the
/// foot of the base origin on axis 1, x along the base's x; normals; the direction of x_i
/// that makes θ_i fall in (−90°, 90°]), or `None` when a rotation is not a quarter turn, an
/// axis is not along a frame axis, or a number's text is not an exact decimal.
pub fn exact_rows(chain: &Chain<'_>) -> Option<ExactChain> {
    let identity: Turn = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    let zero = || [Rational::ZERO, Rational::ZERO, Rational::ZERO];
    let (mut r, mut t) = (identity, zero());
    let mut axes: Vec<(Point, [i64; 3])> = Vec::new();
    for j in &chain.joints {
        let xyz = [
            exact(&j.origin.xyz[0])?,
            exact(&j.origin.xyz[1])?,
            exact(&j.origin.xyz[2])?,
        ];
        t = add(&t, &turn(&r, &xyz)?)?;
        r = times(&r, &origin_turn(&j.origin)?);
        if j.kind != JointType::Fixed {
            let raw = j.axis.clone().map(|n| n.value);
            let k = (0..3).find(|&k| raw[k] != 0.0)?;
            if (0..3).any(|m| m != k && raw[m] != 0.0) {
                return None;
            }
            let mut local = [0; 3];
            local[k] = if raw[k] < 0.0 { -1 } else { 1 };
            let u = std::array::from_fn(|i| (0..3).map(|c| r[i][c] * local[c]).sum());
            axes.push((t.clone(), u));
        }
    }
    let tip = t;
    let (p0, z0) = axes.first()?.clone();
    let mut o = sub(&p0, &scaled(&along(&p0, z0)?, z0)?)?;
    let base = o.clone();
    let mut x = if z0[0] != 0 { [0, 1, 0] } else { [1, 0, 0] };
    let mut z = z0;
    let mut rows = Vec::with_capacity(axes.len());
    for i in 0..axes.len() {
        let (next_x, next_z, next_o, foot) = if let Some((p, u)) = axes.get(i + 1) {
            let c = cross(z, *u);
            if c == [0, 0, 0] {
                // Parallel: the normal through O_{i−1}.
                let w = sub(p, &o)?;
                let w_perp = sub(&w, &scaled(&along(&w, z)?, z)?)?;
                if w_perp.iter().all(tiny) {
                    (x, *u, o.clone(), o.clone())
                } else {
                    (direction(&w_perp)?, *u, add(&o, &w_perp)?, o.clone())
                }
            } else {
                // Perpendicular: the closest points o + s z and p + t u.
                let s = along(&sub(p, &o)?, z)?;
                let tt = along(&sub(&o, p)?, *u)?;
                let p1 = add(&o, &scaled(&s, z)?)?;
                let p2 = add(p, &scaled(&tt, *u)?)?;
                let normal = sub(&p2, &p1)?;
                if normal.iter().all(tiny) {
                    (c, *u, p1.clone(), p1)
                } else {
                    (direction(&normal)?, *u, p2, p1)
                }
            }
        } else {
            let foot = add(&o, &scaled(&along(&sub(&tip, &o)?, z)?, z)?)?;
            (x, z, foot.clone(), foot)
        };
        // x_i's direction, as the floating-point table chooses it.
        let next_x = match turn_about(x, next_x, z) {
            2 | -1 => next_x.map(|e| -e),
            _ => next_x,
        };
        let snap = |v: Rational| if tiny(&v) { Rational::ZERO } else { v };
        rows.push(ExactRow {
            d: snap(along(&sub(&foot, &o)?, z)?),
            a: snap(along(&sub(&next_o, &foot)?, next_x)?),
            theta: turn_about(x, next_x, z),
            alpha: turn_about(z, next_z, next_x),
            standard: (axes_of(next_x, next_z), next_o.clone()),
            modified: (axes_of(next_x, z), foot.clone()),
        });
        (o, x, z) = (next_o, next_x, next_z);
    }
    // The tip's origin in frame n: R_nᵀ (tip − O_n).
    let tool = turn(&transpose(&axes_of(x, z)), &sub(&tip, &o)?)?;
    Some(ExactChain { rows, base, tool })
}

/// The exact table, and the translations of its base and tool transforms: frame 0's origin
/// in the chain base's frame, and the tip's origin in standard frame n.
pub struct ExactChain {
    pub rows: Vec<ExactRow>,
    pub base: Point,
    pub tool: Point,
}

impl ExactChain {
    /// The tip's origin in the modified table's last frame, which the standard last row's
    /// Tx(a_n) Rx(α_n) separates from standard frame n: [a_n, 0, 0] + Rx(α_n) t.
    pub fn modified_tool(&self) -> Option<Point> {
        let last = self.rows.last()?;
        let shifted = turn(&quarter(0, last.alpha), &self.tool)?;
        add(&[last.a.clone(), Rational::ZERO, Rational::ZERO], &shifted)
    }
}

/// A DH link's inertial data, exactly: mass, centre of mass in its frame, and the tensor
/// about the centre of mass in its axes (ixx, iyy, izz, ixy, ixz, iyz).
#[derive(Clone, Debug, PartialEq)]
pub struct ExactInertial {
    pub mass: Rational,
    pub com: [Rational; 3],
    pub inertia: [Rational; 6],
}

fn transpose(r: &Turn) -> Turn {
    std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]))
}

/// R I Rᵀ for a signed permutation R: each entry one of I's, signed.
fn rotate_tensor(r: &Turn, t: &[[Rational; 3]; 3]) -> Option<[[Rational; 3]; 3]> {
    let mut out: [[Rational; 3]; 3] = Default::default();
    for (a, row) in out.iter_mut().enumerate() {
        for (b, e) in row.iter_mut().enumerate() {
            let mut sum = Rational::ZERO;
            for k in 0..3 {
                for l in 0..3 {
                    let w = r[a][k] * r[b][l];
                    if w != 0 {
                        sum = sum
                            .checked_add(&t[k][l].checked_mul(Rational::int(w)).ok()?)
                            .ok()?;
                    }
                }
            }
            *e = sum;
        }
    }
    Some(out)
}

fn exact_origin(o: &Origin) -> Option<(Turn, Point)> {
    Some((
        origin_turn(o)?,
        [exact(&o.xyz[0])?, exact(&o.xyz[1])?, exact(&o.xyz[2])?],
    ))
}

/// Each DH link's inertial data from the URDF links it `carries`, exactly: every link's frame
/// at q = 0 from the chain base by its joints' origins (quarter turns, decimals), each
/// `<inertial>` turned and moved into the DH link frame (standard frame i, or the modified
/// link frame on joint i's axis), and the parts merged by the parallel-axis theorem. `None`
/// when some origin on the way is not a quarter turn or a number not an exact decimal.
pub fn exact_inertials(
    chain: &Chain<'_>,
    rows: &[ExactRow],
    carried: &[Vec<String>],
    convention: crate::mechanism::Convention,
) -> Option<Vec<Option<ExactInertial>>> {
    let robot = chain.robot;
    let identity: Turn = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    let zero = || [Rational::ZERO, Rational::ZERO, Rational::ZERO];
    // Every link's frame below the chain's base, in its frame; BTreeMap for a lookup that
    // no output depends on the order of.
    let mut frames: std::collections::BTreeMap<String, (Turn, Point)> =
        std::collections::BTreeMap::new();
    let mut order: Vec<String> = vec![chain.base.to_owned()];
    frames.insert(chain.base.to_owned(), (identity, zero()));
    let mut k = 0;
    while k < order.len() {
        let name = order[k].clone();
        let (r, t) = frames.get(&name)?.clone();
        for j in robot.child_joints(&name) {
            if carried.iter().flatten().any(|c| *c == j.child)
                || chain.joints.iter().any(|c| c.child == j.child)
            {
                let (jr, jt) = exact_origin(&j.origin)?;
                frames.insert(j.child.clone(), (times(&r, &jr), add(&t, &turn(&r, &jt)?)?));
                order.push(j.child.clone());
            }
        }
        k += 1;
    }
    let mut out = Vec::with_capacity(rows.len());
    for (row, group) in rows.iter().zip(carried) {
        let (dr, dt) = match convention {
            crate::mechanism::Convention::Standard => &row.standard,
            crate::mechanism::Convention::Modified => &row.modified,
        };
        let back = transpose(dr);
        let mut parts: Vec<(Rational, Point, [[Rational; 3]; 3])> = Vec::new();
        for name in group {
            let Some(inertial) = robot.link(name).and_then(|l| l.inertial.as_ref()) else {
                continue;
            };
            let (lr, lt) = frames.get(name)?;
            let (ir, it) = exact_origin(&inertial.origin)?;
            let mass = exact(&inertial.mass)?;
            let centre = sub(&add(lt, &turn(lr, &it)?)?, dt)?;
            let c = turn(&back, &centre)?;
            let [xx, yy, zz, xy, xz, yz] = [0, 1, 2, 3, 4, 5].map(|k| exact(&inertial.inertia[k]));
            let tensor = [
                [xx.clone()?, xy.clone()?, xz.clone()?],
                [xy?, yy.clone()?, yz.clone()?],
                [xz?, yz?, zz?],
            ];
            let to_dh = times(&back, &times(lr, &ir));
            parts.push((mass, c, rotate_tensor(&to_dh, &tensor)?));
        }
        if parts.is_empty() {
            out.push(None);
            continue;
        }
        let mut mass = Rational::ZERO;
        let mut moment = zero();
        for (m, c, _) in &parts {
            mass = mass.checked_add(m).ok()?;
            for k in 0..3 {
                moment[k] = moment[k].checked_add(&m.checked_mul(&c[k]).ok()?).ok()?;
            }
        }
        // A massless inertia (a rotor's share) has its tensor alone: no centre to move to.
        let com: Point = if mass.is_zero() {
            zero()
        } else {
            let [x, y, z] = [0, 1, 2].map(|k| moment[k].checked_div(&mass).ok());
            [x?, y?, z?]
        };
        let mut inertia: [[Rational; 3]; 3] = Default::default();
        for (m, c, i) in &parts {
            let d = sub(c, &com)?;
            let mut dd = Rational::ZERO;
            for x in &d {
                dd = dd.checked_add(&x.checked_mul(x).ok()?).ok()?;
            }
            for a in 0..3 {
                for b in 0..3 {
                    let shift = if a == b {
                        dd.checked_sub(&d[a].checked_mul(&d[b]).ok()?).ok()?
                    } else {
                        Rational::ZERO
                            .checked_sub(&d[a].checked_mul(&d[b]).ok()?)
                            .ok()?
                    };
                    inertia[a][b] = inertia[a][b]
                        .checked_add(&i[a][b])
                        .ok()?
                        .checked_add(&m.checked_mul(&shift).ok()?)
                        .ok()?;
                }
            }
        }
        out.push(Some(ExactInertial {
            mass,
            com,
            inertia: [
                inertia[0][0].clone(),
                inertia[1][1].clone(),
                inertia[2][2].clone(),
                inertia[0][1].clone(),
                inertia[0][2].clone(),
                inertia[1][2].clone(),
            ],
        }));
    }
    Some(out)
}
