//! Grouped inertial parameters: the part of each link that its own joint cannot move, carried
//! to the link before (Khalil and Gautier's grouping rules), so that the nested form reads
//! fewer parameters and computes the same τ, M, C and G.
//!
//! For a revolute joint, the body made of the link's mass m, its first moment h_z along the
//! joint axis and the inertia YY·(x xᵀ + y yᵀ) (all taken in a frame F whose z is the joint
//! axis and whose origin lies on it) is unchanged by a rotation about that axis and has no
//! inertia about it: its Lagrangian is the same whether it turns with the link or is welded to
//! the link before. It is moved there, leaving XX − YY, XY, XZ, YZ, ZZ, MX and MY. For a
//! prismatic joint the link turns with the link before, so its whole inertia moves there.
//! On the first link the moved part is fixed to the base and drops out, and so does all but
//! ZZ of the inertia (the link turns about one fixed axis) and, when gravity is along that
//! axis, its first moment.

use super::inertial::{a_poly, d_poly, gravity, inertial};
use super::{DeriveError, Mat3, Vec3, identity, mat_mul, mat_vec};
use crate::algebra::{AlgebraError, Poly, Rational};
use crate::derive::inertial::Barycentric;
use crate::mechanism::{Convention, JointKind, Mechanism, Slot};

/// A rotation and a translation: a point x of frame B is R x + p in frame A.
struct Pose {
    r: Mat3,
    p: Vec3,
}

fn rx(s: &Poly, c: &Poly) -> Result<Mat3, AlgebraError> {
    Ok([
        [Poly::one(), Poly::zero(), Poly::zero()],
        [Poly::zero(), c.clone(), s.neg()?],
        [Poly::zero(), s.clone(), c.clone()],
    ])
}

fn rz(s: &Poly, c: &Poly) -> Result<Mat3, AlgebraError> {
    Ok([
        [c.clone(), s.neg()?, Poly::zero()],
        [s.clone(), c.clone(), Poly::zero()],
        [Poly::zero(), Poly::zero(), Poly::one()],
    ])
}

fn transpose(a: &Mat3) -> Mat3 {
    std::array::from_fn(|r| std::array::from_fn(|c| a[c][r].clone()))
}

impl Pose {
    /// The pose of A in B.
    fn inverse(&self) -> Result<Pose, AlgebraError> {
        let rt = transpose(&self.r);
        let back = mat_vec(&rt, &self.p)?;
        Ok(Pose {
            p: [back[0].neg()?, back[1].neg()?, back[2].neg()?],
            r: rt,
        })
    }
}

/// A body's parameters, given in frame B, in frame A about A's origin:
/// h_A = R h + m p, J_A = R J Rᵀ + 2 (pᵀh′) E − h′pᵀ − p h′ᵀ + m (pᵀp E − p pᵀ), h′ = R h.
fn moved(body: &Barycentric, pose: &Pose) -> Result<Barycentric, DeriveError> {
    let (r, p, m) = (&pose.r, &pose.p, &body.mass);
    let h1 = mat_vec(r, &body.first_moment)?;
    let rj = mat_mul(&mat_mul(r, &body.about_origin)?, &transpose(r))?;
    let ph = Poly::sum_of_products(&[(&p[0], &h1[0]), (&p[1], &h1[1]), (&p[2], &h1[2])])?;
    let pp = Poly::sum_of_products(&[(&p[0], &p[0]), (&p[1], &p[1]), (&p[2], &p[2])])?;
    let mut j = Mat3::default();
    for a in 0..3 {
        for b in 0..3 {
            let mut x =
                rj[a][b].sub(&Poly::sum_of_products(&[(&h1[a], &p[b]), (&p[a], &h1[b])])?)?;
            x = x.sub(&m.mul(&p[a].mul(&p[b])?)?)?;
            if a == b {
                x = x.add(&ph.scale(Rational::int(2))?)?.add(&m.mul(&pp)?)?;
            }
            j[a][b] = x.normal_form()?;
        }
    }
    let mut h = Vec3::default();
    for k in 0..3 {
        h[k] = h1[k].add(&m.mul(&p[k])?)?.normal_form()?;
    }
    Ok(Barycentric {
        mass: m.clone(),
        first_moment: h,
        about_origin: j,
    })
}

/// `a + sign·b`, entry by entry.
fn combine(a: &Barycentric, b: &Barycentric, sign: i64) -> Result<Barycentric, AlgebraError> {
    let k = Rational::int(sign);
    let add = |x: &Poly, y: &Poly| x.add(&y.scale(k.clone())?);
    let mut out = a.clone();
    out.mass = add(&a.mass, &b.mass)?;
    for r in 0..3 {
        out.first_moment[r] = add(&a.first_moment[r], &b.first_moment[r])?;
        for c in 0..3 {
            out.about_origin[r][c] = add(&a.about_origin[r][c], &b.about_origin[r][c])?;
        }
    }
    Ok(out)
}

fn empty() -> Barycentric {
    Barycentric {
        mass: Poly::zero(),
        first_moment: Vec3::default(),
        about_origin: Mat3::default(),
    }
}

/// The part of `body` (in a frame whose z is a revolute joint's axis) that the joint cannot
/// move: m, h_z and YY (x xᵀ + y yᵀ).
fn symmetric_part(body: &Barycentric) -> Barycentric {
    let mut t = empty();
    t.mass = body.mass.clone();
    t.first_moment[2] = body.first_moment[2].clone();
    let yy = body.about_origin[1][1].clone();
    t.about_origin[0][0] = yy.clone();
    t.about_origin[1][1] = yy;
    t
}

/// The inertia alone.
fn inertia_part(body: &Barycentric) -> Barycentric {
    let mut t = empty();
    t.about_origin = body.about_origin.clone();
    t
}

/// Every link's barycentric parameters (about its frame origin, in its axes) after grouping:
/// the program computes the same τ from these as from the file's.
pub fn grouped(mech: &Mechanism) -> Result<Vec<Barycentric>, DeriveError> {
    let params = (1..=mech.len())
        .map(|row| Ok(inertial(mech, row)?.barycentric()))
        .collect::<Result<Vec<_>, DeriveError>>()?;
    grouped_from(mech, params)
}

/// [`grouped`] from the given parameters of every link (for instance
/// [`Barycentric::atoms`], to see which combinations the rules form).
pub fn grouped_from(
    mech: &Mechanism,
    mut params: Vec<Barycentric>,
) -> Result<Vec<Barycentric>, DeriveError> {
    let n = mech.len();
    let standard = mech.convention() == Convention::Standard;
    let g = gravity(mech)?;
    for row in (1..=n).rev() {
        let revolute = mech.link(row).joint == JointKind::Revolute;
        let al = mech.sin_cos(Slot::Alpha(row))?;
        let th = mech.sin_cos(Slot::Theta(row))?;
        let a = a_poly(mech, row)?;
        // F: a frame of link `row` with z along its joint's axis, origin on it; `to_f` takes
        // frame `row` to F, `to_before` takes F to frame row − 1 at a zero joint angle.
        let (to_f, to_before) = if standard {
            let d = if revolute {
                d_poly(mech, row)?
            } else {
                Poly::zero()
            };
            let to_f = Pose {
                r: rx(&al.sin, &al.cos)?,
                p: [a.clone(), Poly::zero(), d],
            };
            let before = Pose {
                r: if revolute {
                    identity()
                } else {
                    rz(&th.sin, &th.cos)?
                },
                p: Vec3::default(),
            };
            (to_f, before)
        } else {
            let d = if revolute {
                d_poly(mech, row)?
            } else {
                Poly::zero()
            };
            let r = rx(&al.sin, &al.cos)?;
            let p = [a.clone(), d.mul(&al.sin)?.neg()?, d.mul(&al.cos)?];
            let before = Pose {
                r: if revolute {
                    r
                } else {
                    mat_mul(&r, &rz(&th.sin, &th.cos)?)?
                },
                p: if revolute { p } else { Vec3::default() },
            };
            (
                Pose {
                    r: identity(),
                    p: Vec3::default(),
                },
                before,
            )
        };
        let in_f = moved(&params[row - 1], &to_f)?;
        let moving = if revolute {
            symmetric_part(&in_f)
        } else {
            inertia_part(&in_f)
        };
        let mut rest = combine(&in_f, &moving, -1)?;
        if row > 1 {
            let carried = moved(&moving, &to_before)?;
            params[row - 2] = combine(&params[row - 2], &carried, 1)?;
        } else if revolute {
            // The first link turns about one fixed axis: only ZZ moves it, and its first
            // moment only through gravity across that axis.
            let zz = rest.about_origin[2][2].clone();
            rest.about_origin = Mat3::default();
            rest.about_origin[2][2] = zz;
            let axis = mat_vec(&to_before.r, &[Poly::zero(), Poly::zero(), Poly::one()])?;
            let across = [
                g[1].mul(&axis[2])?.sub(&g[2].mul(&axis[1])?)?,
                g[2].mul(&axis[0])?.sub(&g[0].mul(&axis[2])?)?,
                g[0].mul(&axis[1])?.sub(&g[1].mul(&axis[0])?)?,
            ];
            if across
                .iter()
                .all(|x| x.normal_form().is_ok_and(|x| x.is_zero()))
            {
                rest.first_moment = Vec3::default();
            }
        } else {
            // A first link that only slides: its inertia and first moment never act.
            rest.first_moment = Vec3::default();
        }
        params[row - 1] = moved(&rest, &to_f.inverse()?)?;
    }
    Ok(params)
}
