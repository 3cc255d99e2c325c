//! The mechanism's numbers as polynomials: lengths, the variable of a prismatic joint, each
//! link's inertial parameters (m, m·c, the inertia about the frame origin) and gravity.

use super::{DeriveError, Mat3, Vec3};
use crate::algebra::{Atom, Axis, InertiaComponent, Poly, Rational};
use crate::mechanism::{About, Fixed, InertiaValue, JointKind, Length, Mechanism, Written};

/// A parameter of the file as a polynomial: a number, a symbol, or a negated symbol.
pub fn value_poly(mech: &Mechanism, value: &InertiaValue) -> Result<Poly, DeriveError> {
    Ok(match value {
        InertiaValue::Exact(r) => Poly::constant(r.clone()),
        InertiaValue::Symbol(name) => symbol(mech, name)?,
        InertiaValue::Negated(name) => symbol(mech, name)?.neg()?,
    })
}

fn symbol(mech: &Mechanism, name: &str) -> Result<Poly, DeriveError> {
    let k = mech
        .symbols()
        .index(name)
        .expect("the loader interns every quantity symbol");
    Ok(Poly::atom(Atom::Symbol(k))?)
}

/// A length of the table, exactly: decimal literals are exact rationals.
pub fn length_poly(
    mech: &Mechanism,
    length: &Written<Length>,
    row: usize,
    key: &'static str,
) -> Result<Poly, DeriveError> {
    match &length.value {
        Length::Symbol(name) => symbol(mech, name),
        Length::Number(x) => {
            let exact = if x.fract() == 0.0 && x.abs() < 1e15 {
                Some(Rational::int(*x as i64))
            } else {
                crate::mechanism::exact_decimal(&length.text)
            };
            exact
                .map(Poly::constant)
                .ok_or_else(|| DeriveError::Inexact {
                    row,
                    key,
                    text: length.text.clone(),
                })
        }
    }
}

/// a of row `row`.
pub fn a_poly(mech: &Mechanism, row: usize) -> Result<Poly, DeriveError> {
    length_poly(mech, &mech.link(row).a, row, "a")
}

/// d of row `row`: the slide atom d_j of a prismatic joint (its variable, the file's d its
/// offset), else the file's length.
pub fn d_poly(mech: &Mechanism, row: usize) -> Result<Poly, DeriveError> {
    match mech.link(row).joint {
        JointKind::Prismatic => Ok(Poly::atom(Atom::Slide(row as u32))?),
        JointKind::Revolute => length_poly(mech, &mech.link(row).d, row, "d"),
    }
}

/// The rate of joint `row` as a polynomial: Θ̇_j or ḋ_j.
pub fn joint_rate(row: usize) -> Result<Poly, DeriveError> {
    Ok(Poly::atom(Atom::Rate(row as u32))?)
}

/// One link's inertial parameters, all in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// m.
    pub mass: Poly,
    /// c, the centre of mass.
    pub com: Vec3,
    /// h = m·c, the first moment of mass.
    pub first_moment: Vec3,
    /// The inertia tensor about the centre of mass.
    pub about_com: Mat3,
    /// The inertia tensor about the frame origin: I_c + m (cᵀc E − c cᵀ).
    pub about_origin: Mat3,
}

/// The ten barycentric parameters of one link, the ones τ is linear in: m, the first moment
/// m·c and the inertia about the frame origin (all in the link's own frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Barycentric {
    pub mass: Poly,
    pub first_moment: Vec3,
    pub about_origin: Mat3,
}

impl Barycentric {
    /// The parameters as atoms, Khalil's XX_j … ZZ_j, MX_j, MY_j, MZ_j and m_j: the
    /// regressor's unknowns.
    pub fn atoms(j: u32) -> Result<Barycentric, DeriveError> {
        let mut about_origin: Mat3 = Default::default();
        for comp in InertiaComponent::ALL {
            let value = Poly::atom(Atom::OriginInertia(j, comp))?;
            let (r, c) = comp.position();
            about_origin[r][c] = value.clone();
            about_origin[c][r] = value;
        }
        Ok(Barycentric {
            mass: Poly::atom(Atom::Mass(j))?,
            first_moment: [
                Poly::atom(Atom::FirstMoment(j, Axis::X))?,
                Poly::atom(Atom::FirstMoment(j, Axis::Y))?,
                Poly::atom(Atom::FirstMoment(j, Axis::Z))?,
            ],
            about_origin,
        })
    }

    /// The regressor's columns for link j, in Khalil's order: XX, XY, XZ, YY, YZ, ZZ, MX,
    /// MY, MZ, M.
    pub fn columns(j: u32) -> [Atom; 10] {
        use InertiaComponent::*;
        [
            Atom::OriginInertia(j, Ixx),
            Atom::OriginInertia(j, Ixy),
            Atom::OriginInertia(j, Ixz),
            Atom::OriginInertia(j, Iyy),
            Atom::OriginInertia(j, Iyz),
            Atom::OriginInertia(j, Izz),
            Atom::FirstMoment(j, Axis::X),
            Atom::FirstMoment(j, Axis::Y),
            Atom::FirstMoment(j, Axis::Z),
            Atom::Mass(j),
        ]
    }

    /// The values of [`Barycentric::columns`] in this parameter set.
    pub fn values(&self) -> [Poly; 10] {
        let i = &self.about_origin;
        let h = &self.first_moment;
        [
            i[0][0].clone(),
            i[0][1].clone(),
            i[0][2].clone(),
            i[1][1].clone(),
            i[1][2].clone(),
            i[2][2].clone(),
            h[0].clone(),
            h[1].clone(),
            h[2].clone(),
            self.mass.clone(),
        ]
    }
}

impl Inertial {
    /// The barycentric parameters these are.
    pub fn barycentric(&self) -> Barycentric {
        Barycentric {
            mass: self.mass.clone(),
            first_moment: self.first_moment.clone(),
            about_origin: self.about_origin.clone(),
        }
    }
}

/// Link `row`'s parameters: the file's, and atoms (m₃, x̄₃, Ixx₃, …) for what it leaves out.
/// A generated tensor is about the centre of mass unless the file's tensors are about the
/// frame origin.
pub fn inertial(mech: &Mechanism, row: usize) -> Result<Inertial, DeriveError> {
    let link = mech.link(row);
    let j = row as u32;
    let mass = match &link.mass {
        Some(m) => value_poly(mech, &m.value)?,
        None => Poly::atom(Atom::Mass(j))?,
    };
    let com: Vec3 = match &link.com {
        Some(c) => [
            value_poly(mech, &c[0].value)?,
            value_poly(mech, &c[1].value)?,
            value_poly(mech, &c[2].value)?,
        ],
        None => [
            Poly::atom(Atom::Com(j, Axis::X))?,
            Poly::atom(Atom::Com(j, Axis::Y))?,
            Poly::atom(Atom::Com(j, Axis::Z))?,
        ],
    };
    let mut tensor: Mat3 = Default::default();
    for (k, comp) in InertiaComponent::ALL.iter().enumerate() {
        let value = match link.inertia.as_ref().map(|i| &i.entries[k].value) {
            // A component the file names is that symbol, printed and generated as written.
            Some(named) => value_poly(mech, named)?,
            None => Poly::atom(Atom::Inertia(j, *comp))?,
        };
        let (r, c) = comp.position();
        tensor[r][c] = value.clone();
        tensor[c][r] = value;
    }
    let first_moment = [mass.mul(&com[0])?, mass.mul(&com[1])?, mass.mul(&com[2])?];
    // m (cᵀc E − c cᵀ): the parallel-axis term.
    let mut shift: Mat3 = Default::default();
    for (r, shift_row) in shift.iter_mut().enumerate() {
        for (c, entry) in shift_row.iter_mut().enumerate() {
            let mut acc = Poly::zero();
            if r == c {
                for (k, ck) in com.iter().enumerate() {
                    if k != r {
                        acc = acc.add(&ck.mul(ck)?)?;
                    }
                }
            } else {
                acc = com[r].mul(&com[c])?.neg()?;
            }
            *entry = mass.mul(&acc)?;
        }
    }
    let combine = |a: &Mat3, sign: i64| -> Result<Mat3, DeriveError> {
        let mut out: Mat3 = Default::default();
        for r in 0..3 {
            for c in 0..3 {
                out[r][c] = a[r][c].add(&shift[r][c].scale(Rational::int(sign))?)?;
            }
        }
        Ok(out)
    };
    let (about_com, about_origin) = match mech.inertia_about() {
        About::CentreOfMass => (tensor.clone(), combine(&tensor, 1)?),
        About::Origin => (combine(&tensor, -1)?, tensor),
    };
    Ok(Inertial {
        mass,
        com,
        first_moment,
        about_com,
        about_origin,
    })
}

/// Gravity in DH frame 0: the file's vector, else [0, 0, −g], given in the base frame's
/// axes and turned into frame 0 by `[base]`'s rotation, g₀ = R_bᵀ g (exact: R_b is a signed
/// permutation).
pub fn gravity(mech: &Mechanism) -> Result<Vec3, DeriveError> {
    let g = match mech.gravity() {
        Some(g) => [
            value_poly(mech, &g[0].value)?,
            value_poly(mech, &g[1].value)?,
            value_poly(mech, &g[2].value)?,
        ],
        None => [
            Poly::zero(),
            Poly::zero(),
            Poly::atom(Atom::Gravity)?.neg()?,
        ],
    };
    let r = fixed_rotation(mech, Fixed::Base)?;
    Ok(super::row_times(&g, &r)?)
}

/// The rotation of `[base]` (frame 0 in the base frame) or `[tool]` (the tool frame in
/// frame n), Rz(yaw) Ry(pitch) Rx(roll): entries 0 and ±1 for quarter turns, polynomials in
/// the placement angles' sines and cosines otherwise; the identity when the file gives none.
pub fn fixed_rotation(mech: &Mechanism, which: Fixed) -> Result<Mat3, DeriveError> {
    let one = || Poly::constant(Rational::ONE);
    let [roll, pitch, yaw] = [0, 1, 2].map(|n| mech.placement_sin_cos(which, n));
    let (roll, pitch, yaw) = (roll?, pitch?, yaw?);
    let rz = [
        [yaw.cos.clone(), yaw.sin.neg()?, Poly::zero()],
        [yaw.sin.clone(), yaw.cos.clone(), Poly::zero()],
        [Poly::zero(), Poly::zero(), one()],
    ];
    let ry = [
        [pitch.cos.clone(), Poly::zero(), pitch.sin.clone()],
        [Poly::zero(), one(), Poly::zero()],
        [pitch.sin.neg()?, Poly::zero(), pitch.cos.clone()],
    ];
    let rx = [
        [one(), Poly::zero(), Poly::zero()],
        [Poly::zero(), roll.cos.clone(), roll.sin.neg()?],
        [Poly::zero(), roll.sin.clone(), roll.cos.clone()],
    ];
    let product = |a: &Mat3, b: &Mat3| -> Result<Mat3, DeriveError> {
        let mut out: Mat3 = Default::default();
        for (i, row) in out.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                for k in 0..3 {
                    if !a[i][k].is_zero() && !b[k][j].is_zero() {
                        *entry = entry.add(&a[i][k].mul(&b[k][j])?)?;
                    }
                }
            }
        }
        Ok(out)
    };
    product(&product(&rz, &ry)?, &rx)
}

/// The translation of `[base]` (frame 0's origin in the base frame) or `[tool]` (the tool
/// frame's origin in frame n), exactly: zero when the file gives none.
pub fn fixed_translation(mech: &Mechanism, which: Fixed) -> Result<Vec3, DeriveError> {
    let Some(t) = mech.placement(which) else {
        return Ok(Default::default());
    };
    let key = match which {
        Fixed::Base => "base.xyz",
        Fixed::Tool => "tool.xyz",
    };
    let xyz = t.xyz();
    Ok([
        length_poly(mech, &xyz[0], 0, key)?,
        length_poly(mech, &xyz[1], 0, key)?,
        length_poly(mech, &xyz[2], 0, key)?,
    ])
}
