//! Positions and linear velocities, link by link in the manner of dependence (20): every
//! vector is carried in the link's own frame and moved one frame on by the 3×3 block B_i
//! (a row vector times B_i), with no 4×4 products and no inverses.
//!
//! Standard DH: O_i = O_{i−1} + d_i z_{i−1} + a_i x_i, and in frame i that step is the
//! constant r_i = [a_i, d_i sα_i, d_i cα_i], so
//! v_iiᵀ = v_{i−1,i−1}ᵀ B_i + (ω_ii × r_i)ᵀ + ḋ_i [0, sα_i, cα_i].
//! Modified DH (Craig): the step p_i = [a_{i−1}, −sα d_i, cα d_i] sits in frame i − 1, so
//! v_iiᵀ = (v_{i−1,i−1} + ω_{i−1,i−1} × p_i)ᵀ R_i + [0, 0, ḋ_i].

use super::inertial::{a_poly, d_poly, inertial, joint_rate};
use super::{Budget, DeriveError, Mat3, Vec3, rotation_block, row_times};
use crate::algebra::{AlgebraError, Poly};
use crate::mechanism::{Convention, Fixed, JointKind, Mechanism, Slot};

/// a × b.
pub fn cross(a: &Vec3, b: &Vec3) -> Result<Vec3, AlgebraError> {
    let part = |i: usize, j: usize| -> Result<Poly, AlgebraError> {
        let (x, y) = (&a[i], &b[j]);
        let (u, v) = (&a[j], &b[i]);
        let first = if x.is_zero() || y.is_zero() {
            Poly::zero()
        } else {
            x.mul(y)?
        };
        if u.is_zero() || v.is_zero() {
            Ok(first)
        } else {
            first.sub(&u.mul(v)?)
        }
    };
    Ok([part(1, 2)?, part(2, 0)?, part(0, 1)?])
}

/// a · b.
pub fn dot(a: &Vec3, b: &Vec3) -> Result<Poly, AlgebraError> {
    Poly::sum_of_products(&[(&a[0], &b[0]), (&a[1], &b[1]), (&a[2], &b[2])])
}

/// a + b.
pub fn add(a: &Vec3, b: &Vec3) -> Result<Vec3, AlgebraError> {
    Ok([a[0].add(&b[0])?, a[1].add(&b[1])?, a[2].add(&b[2])?])
}

/// k · a.
pub fn scale(k: &Poly, a: &Vec3) -> Result<Vec3, AlgebraError> {
    Ok([k.mul(&a[0])?, k.mul(&a[1])?, k.mul(&a[2])?])
}

/// M · v (M's columns weighted by v): a vector of the next frame brought back.
pub fn mat_vec(m: &Mat3, v: &Vec3) -> Result<Vec3, AlgebraError> {
    super::mat_vec(m, v)
}

fn terms(v: &Vec3) -> usize {
    v.iter().map(Poly::len).sum()
}

/// The translation of A_i: O_i in frame i − 1. Standard [a cθ, a sθ, d]; modified
/// [a, −sα d, cα d].
pub fn translation(mech: &Mechanism, row: usize) -> Result<Vec3, DeriveError> {
    let a = a_poly(mech, row)?;
    let d = d_poly(mech, row)?;
    Ok(match mech.convention() {
        Convention::Standard => {
            let t = mech.sin_cos(Slot::Theta(row))?;
            [a.mul(&t.cos)?, a.mul(&t.sin)?, d]
        }
        Convention::Modified => {
            let al = mech.sin_cos(Slot::Alpha(row))?;
            [a, al.sin.mul(&d)?.neg()?, al.cos.mul(&d)?]
        }
    })
}

/// Standard DH: the step O_{i−1} → O_i in frame i, [a, d sα, d cα].
fn step_in_own_frame(mech: &Mechanism, row: usize) -> Result<Vec3, DeriveError> {
    let a = a_poly(mech, row)?;
    let d = d_poly(mech, row)?;
    let al = mech.sin_cos(Slot::Alpha(row))?;
    Ok([a, d.mul(&al.sin)?, d.mul(&al.cos)?])
}

/// Joint i's axis in frame i: standard z_{i−1} = [0, sα, cα]; modified z_i = [0, 0, 1].
pub fn joint_axis(mech: &Mechanism, row: usize) -> Result<Vec3, DeriveError> {
    Ok(match mech.convention() {
        Convention::Standard => {
            let al = mech.sin_cos(Slot::Alpha(row))?;
            [Poly::zero(), al.sin, al.cos]
        }
        Convention::Modified => [Poly::zero(), Poly::zero(), Poly::one()],
    })
}

/// What the recursion knows of one link, every vector in the link's own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkMotion {
    pub link: usize,
    /// ω_ii.
    pub omega: Vec3,
    /// v_ii, the velocity of the frame origin O_i.
    pub velocity: Vec3,
    /// c_i, the centre of mass.
    pub com: Vec3,
    /// v_ci = v_ii + ω_ii × c_i, the velocity of the centre of mass.
    pub com_velocity: Vec3,
}

/// ω_ii, v_ii and v_ci of links 1..=`upto`, within `max_terms` terms in all.
pub fn velocities(
    mech: &Mechanism,
    upto: usize,
    max_terms: usize,
) -> Result<Vec<LinkMotion>, DeriveError> {
    let upto = upto.min(mech.len());
    let omegas = super::omegas(mech, upto, max_terms)?;
    let mut budget = Budget::new(max_terms);
    let mut out: Vec<LinkMotion> = Vec::with_capacity(upto);
    let zero: Vec3 = Default::default();
    for row in 1..=upto {
        let block = rotation_block(mech, row)?;
        let (prev_v, prev_w) = match out.last() {
            Some(m) => (&m.velocity, &m.omega),
            None => (&zero, &zero),
        };
        let omega = omegas[row - 1].clone();
        let slide = match mech.link(row).joint {
            JointKind::Prismatic => Some(joint_rate(row)?),
            JointKind::Revolute => None,
        };
        let velocity = match mech.convention() {
            Convention::Standard => {
                let r = step_in_own_frame(mech, row)?;
                budget.charge(row, terms(prev_v) * 3 + terms(&omega) * terms(&r))?;
                let mut v = add(&row_times(prev_v, &block)?, &cross(&omega, &r)?)?;
                if let Some(rate) = slide {
                    v = add(&v, &scale(&rate, &joint_axis(mech, row)?)?)?;
                }
                v
            }
            Convention::Modified => {
                let p = translation(mech, row)?;
                budget.charge(row, (terms(prev_v) + terms(prev_w) * terms(&p)) * 9)?;
                let u = add(prev_v, &cross(prev_w, &p)?)?;
                let mut v = row_times(&u, &block)?;
                if let Some(rate) = slide {
                    v[2] = v[2].add(&rate)?;
                }
                v
            }
        };
        let com = inertial(mech, row)?.com;
        budget.charge(row, terms(&omega) * terms(&com))?;
        let com_velocity = add(&velocity, &cross(&omega, &com)?)?;
        budget.spend(terms(&velocity) + terms(&com_velocity));
        out.push(LinkMotion {
            link: row,
            omega,
            velocity,
            com,
            com_velocity,
        });
    }
    Ok(out)
}

/// Where one link is, in the base frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    pub link: usize,
    /// The rotation block of A_i.
    pub rotation: Mat3,
    /// The translation of A_i (O_i in frame i − 1).
    pub translation: Vec3,
    /// R_{0,i}, the rotation of T_{0,i}.
    pub base_rotation: Mat3,
    /// p_i, the origin O_i in the base frame (the translation of T_{0,i}).
    pub origin: Vec3,
    /// r_ci = p_i + R_{0,i} c_i, the centre of mass in the base frame.
    pub com: Vec3,
}

/// A_i and T_{0,i} of links 1..=`upto`, p_i and r_ci, within `max_terms` terms in all:
/// R_{0,i} = R_{0,i−1} B_i and p_i = p_{i−1} + R_{0,i−1} (O_i in frame i − 1), from R_{0,0}
/// and p_0 of `[base]` (the identity and 0 without one): the base frame is the file's.
pub fn placements(
    mech: &Mechanism,
    upto: usize,
    max_terms: usize,
) -> Result<Vec<Placement>, DeriveError> {
    let upto = upto.min(mech.len());
    let mut budget = Budget::new(max_terms);
    let mut out: Vec<Placement> = Vec::with_capacity(upto);
    let base_r = super::inertial::fixed_rotation(mech, Fixed::Base)?;
    let base_p = super::inertial::fixed_translation(mech, Fixed::Base)?;
    for row in 1..=upto {
        let rotation = rotation_block(mech, row)?;
        let translation = translation(mech, row)?;
        let (prev_r, prev_p) = match out.last() {
            Some(p) => (&p.base_rotation, &p.origin),
            None => (&base_r, &base_p),
        };
        let prev_terms: usize = prev_r.iter().flatten().map(Poly::len).sum();
        budget.charge(
            row,
            prev_terms * (rotation.iter().flatten().map(Poly::len).max().unwrap_or(1) * 3)
                + prev_terms * terms(&translation),
        )?;
        let base_rotation = super::mat_mul(prev_r, &rotation)?;
        let origin = add(prev_p, &mat_vec(prev_r, &translation)?)?;
        let c = inertial(mech, row)?.com;
        budget.charge(
            row,
            base_rotation.iter().flatten().map(Poly::len).sum::<usize>() * terms(&c),
        )?;
        let com = add(&origin, &mat_vec(&base_rotation, &c)?)?;
        let normal = |v: Vec3| -> Result<Vec3, AlgebraError> {
            Ok([
                v[0].normal_form()?,
                v[1].normal_form()?,
                v[2].normal_form()?,
            ])
        };
        let base_rotation = [
            normal(base_rotation[0].clone())?,
            normal(base_rotation[1].clone())?,
            normal(base_rotation[2].clone())?,
        ];
        let origin = normal(origin)?;
        let com = normal(com)?;
        budget.spend(
            base_rotation.iter().flatten().map(Poly::len).sum::<usize>()
                + terms(&origin)
                + terms(&com),
        );
        out.push(Placement {
            link: row,
            rotation,
            translation,
            base_rotation,
            origin,
            com,
        });
    }
    Ok(out)
}

/// The tool frame of `[tool]` in the base frame, from the last link's placement: its rotation
/// R_{0,n} R_t and its origin p_n + R_{0,n} t_t. `None` without a `[tool]`.
pub fn tool_placement(
    mech: &Mechanism,
    last: &Placement,
) -> Result<Option<(Mat3, Vec3)>, DeriveError> {
    if mech.tool().is_none() {
        return Ok(None);
    }
    let r = super::inertial::fixed_rotation(mech, Fixed::Tool)?;
    let t = super::inertial::fixed_translation(mech, Fixed::Tool)?;
    let normal = |v: Vec3| -> Result<Vec3, AlgebraError> {
        Ok([
            v[0].normal_form()?,
            v[1].normal_form()?,
            v[2].normal_form()?,
        ])
    };
    let rotation = super::mat_mul(&last.base_rotation, &r)?;
    let rotation = [
        normal(rotation[0].clone())?,
        normal(rotation[1].clone())?,
        normal(rotation[2].clone())?,
    ];
    let origin = normal(add(&last.origin, &mat_vec(&last.base_rotation, &t)?)?)?;
    Ok(Some((rotation, origin)))
}

/// The velocity of the tool frame's origin (`[tool]`'s t_t in frame n), from the last link's
/// motion: in the tool frame's own axes R_tᵀ (v_nn + ω_nn × t_t), or with `base_rotation`
/// (R_{0,n}) in the base frame, R_{0,n} (v_nn + ω_nn × t_t). `None` without a `[tool]`.
pub fn tool_velocity(
    mech: &Mechanism,
    last: &LinkMotion,
    base_rotation: Option<&Mat3>,
) -> Result<Option<Vec3>, DeriveError> {
    if mech.tool().is_none() {
        return Ok(None);
    }
    let t = super::inertial::fixed_translation(mech, Fixed::Tool)?;
    let in_n = add(&last.velocity, &cross(&last.omega, &t)?)?;
    let v = match base_rotation {
        Some(r) => mat_vec(r, &in_n)?,
        None => row_times(&in_n, &super::inertial::fixed_rotation(mech, Fixed::Tool)?)?,
    };
    Ok(Some([
        v[0].normal_form()?,
        v[1].normal_form()?,
        v[2].normal_form()?,
    ]))
}

/// v_i = R_{0,i} v_ii and v̄_i = R_{0,i} v̄_ii in the base frame, for each motion.
pub fn base_velocities(
    mech: &Mechanism,
    motions: &[LinkMotion],
    max_terms: usize,
) -> Result<Vec<(usize, Vec3, Vec3)>, DeriveError> {
    let placements = placements(mech, motions.len(), max_terms)?;
    base_velocities_in(motions, &placements, max_terms)
}

/// [`base_velocities`] with the links' placements already derived (one per motion).
pub fn base_velocities_in(
    motions: &[LinkMotion],
    placements: &[Placement],
    max_terms: usize,
) -> Result<Vec<(usize, Vec3, Vec3)>, DeriveError> {
    let upto = motions.len();
    let mut budget = Budget::new(max_terms);
    let mut out = Vec::with_capacity(upto);
    for (m, p) in motions.iter().zip(placements) {
        let r_terms: usize = p.base_rotation.iter().flatten().map(Poly::len).sum();
        budget.charge(
            m.link,
            r_terms * (terms(&m.velocity) + terms(&m.com_velocity)),
        )?;
        let v = mat_vec(&p.base_rotation, &m.velocity)?;
        let c = mat_vec(&p.base_rotation, &m.com_velocity)?;
        let normal = |v: Vec3| -> Result<Vec3, AlgebraError> {
            Ok([
                v[0].normal_form()?,
                v[1].normal_form()?,
                v[2].normal_form()?,
            ])
        };
        let (v, c) = (normal(v)?, normal(c)?);
        budget.spend(terms(&v) + terms(&c));
        out.push((m.link, v, c));
    }
    Ok(out)
}
