//! The drive train's terms of the equations of motion: each joint's rotor inertia Ia on M's
//! diagonal, and the friction vector F(q̇) = Fv q̇ + Fs(q̇) beside G, so that
//! τ = M q̈ + C q̇ + G + F.
//!
//! Coulomb friction is polynomial in sgn(q̇_j) (an atom, 0 at rest): a symmetric Fs gives
//! Fs sgn(q̇); one of Fs⁺ while q̇ > 0 and Fs⁻ while q̇ < 0 gives
//! ½ (Fs⁺ − Fs⁻) sgn(q̇) + ½ (Fs⁺ + Fs⁻) sgn(q̇)², which is Fs⁺, Fs⁻ and 0 as it should be,
//! since sgn² is 1 in motion and 0 at rest (and is never reduced).

use super::DeriveError;
use super::dynamics::Dynamics;
use super::inertial::value_poly;
use crate::algebra::{AlgebraError, Atom, Poly, Rational};
use crate::mechanism::{Coulomb, Mechanism};

/// Joint j's rotor inertia Ia_j (the file's joint-side value, or G² Jm), if it has one.
pub fn rotor_inertia(mech: &Mechanism, j: usize) -> Result<Option<Poly>, DeriveError> {
    mech.link(j)
        .drive
        .as_ref()
        .and_then(|d| d.rotor_inertia.as_ref())
        .map(|ia| value_poly(mech, &ia.value))
        .transpose()
}

/// F_j(q̇) = Fv_j q̇_j + Fs_j(q̇_j): zero for a joint without friction.
pub fn friction(mech: &Mechanism, j: usize) -> Result<Poly, DeriveError> {
    let Some(drive) = &mech.link(j).drive else {
        return Ok(Poly::zero());
    };
    let rate = Poly::atom(Atom::Rate(j as u32))?;
    let sign = Poly::atom(Atom::Sign(j as u32))?;
    let mut f = Poly::zero();
    if let Some(fv) = &drive.viscous {
        f = f.add(&value_poly(mech, &fv.value)?.mul(&rate)?)?;
    }
    match &drive.coulomb {
        None => {}
        Some(Coulomb::Symmetric(fs)) => {
            f = f.add(&value_poly(mech, &fs.value)?.mul(&sign)?)?;
        }
        Some(Coulomb::Directed { positive, negative }) => {
            let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
            let (p, m) = (
                value_poly(mech, &positive.value)?,
                value_poly(mech, &negative.value)?,
            );
            let odd = p.sub(&m)?.scale(half.clone())?;
            let even = p.add(&m)?.scale(half)?;
            f = f.add(&odd.mul(&sign)?)?;
            f = f.add(&even.mul(&sign.mul(&sign)?)?)?;
        }
    }
    Ok(f)
}

/// Joint j's drive-train columns of the regressor, for a joint with a drive train: Ia_j,
/// Fv_j, and Fs_j, or Fs⁺_j and Fs⁻_j for a Coulomb friction of each direction; whatever the
/// file gives of them (identification estimates them all).
pub fn parameter_columns(mech: &Mechanism, j: usize) -> Vec<Atom> {
    use crate::algebra::DriveParameter as D;
    let Some(drive) = &mech.link(j).drive else {
        return Vec::new();
    };
    let j = j as u32;
    let mut out = vec![Atom::Drive(j, D::RotorInertia), Atom::Drive(j, D::Viscous)];
    match drive.coulomb {
        Some(Coulomb::Directed { .. }) => {
            out.push(Atom::Drive(j, D::CoulombPositive));
            out.push(Atom::Drive(j, D::CoulombNegative));
        }
        _ => out.push(Atom::Drive(j, D::Coulomb)),
    }
    out
}

/// Joint j's τ_j terms of the drive train with the parameters of `columns` as atoms:
/// Ia q̈ + Fv q̇ + Fs sgn, or ½ (Fs⁺ − Fs⁻) sgn + ½ (Fs⁺ + Fs⁻) sgn² for the directed pair.
pub fn as_atoms(j: usize, columns: &[Atom]) -> Result<Poly, DeriveError> {
    use crate::algebra::DriveParameter as D;
    let j32 = j as u32;
    let rate = Poly::atom(Atom::Rate(j32))?;
    let accel = Poly::atom(Atom::Accel(j32))?;
    let sign = Poly::atom(Atom::Sign(j32))?;
    let square = sign.mul(&sign)?;
    let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
    let mut out = Poly::zero();
    for &c in columns {
        let Atom::Drive(_, p) = c else { continue };
        let x = Poly::atom(c)?;
        let times = match p {
            D::RotorInertia => accel.clone(),
            D::Viscous => rate.clone(),
            D::Coulomb => sign.clone(),
            D::CoulombPositive => sign.add(&square)?.scale(half.clone())?,
            D::CoulombNegative => square.sub(&sign)?.scale(half.clone())?,
        };
        out = out.add(&x.mul(&times)?)?;
    }
    Ok(out)
}

/// The rigid bodies' equations of motion with the drive train added: Ia_j on M_jj (and so
/// ½ Ia_j q̇_j² in T and Ia_j q̈_j in τ_j), F_j(q̇) in τ_j and as `friction`. C and G are
/// unchanged; a mechanism without a drive train comes back as it was.
pub fn with_drive_train(mech: &Mechanism, mut d: Dynamics) -> Result<Dynamics, DeriveError> {
    let n = mech.len();
    let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
    // The small terms are summed first and each large polynomial (T, τ_j) merged once.
    let mut rotors_kinetic = Poly::zero();
    for j in 1..=n {
        let f = friction(mech, j)?;
        let mut extra = f.clone();
        if let Some(ia) = rotor_inertia(mech, j)? {
            let rate = Poly::atom(Atom::Rate(j as u32))?;
            let accel = Poly::atom(Atom::Accel(j as u32))?;
            d.mass[j - 1][j - 1] = d.mass[j - 1][j - 1].add(&ia)?;
            rotors_kinetic =
                rotors_kinetic.add(&ia.mul(&rate.mul(&rate)?)?.scale(half.clone())?)?;
            extra = extra.add(&ia.mul(&accel)?)?;
        }
        if !extra.is_zero() {
            d.torque[j - 1] = d.torque[j - 1].add(&extra)?;
        }
        d.friction[j - 1] = f;
    }
    if !rotors_kinetic.is_zero() {
        d.kinetic = d.kinetic.add(&rotors_kinetic)?;
    }
    Ok(d)
}
