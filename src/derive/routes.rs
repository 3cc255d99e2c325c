//! The older routes the paper compares (20) with: dependence (13), the classic (1)+(2), and base-frame ω by (6).

use crate::algebra::{AlgebraError, Poly};
use crate::mechanism::{Convention, Mechanism};

use super::{DeriveError, Mat3, Vec3, rotation_block};

/// Which dependence derives ω_ii.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Method {
    /// Dependence (20): ω_ii^T = (ω_{i−1,i−1} + ω_{i,i−1})^T B_i, the paper's recursion
    #[cfg_attr(feature = "cli", value(name = "20"))]
    Dependence20,
    /// Dependence (13): ω_ii^T = Σ_k ω_{k,k−1}^T T_{k,i}, products of blocks, no inverses
    #[cfg_attr(feature = "cli", value(name = "13"))]
    Dependence13,
    /// Dependences (1) and (2): base-frame ω_i, then T_{1,i}^{-1} ω_i (adjugate over determinant)
    Classic,
}

impl Method {
    pub const ALL: [Method; 3] = [Method::Dependence20, Method::Dependence13, Method::Classic];

    pub fn name(self) -> &'static str {
        match self {
            Method::Dependence20 => "20",
            Method::Dependence13 => "13",
            Method::Classic => "classic",
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Method::Dependence20 => "dependence (20)",
            Method::Dependence13 => "dependence (13)",
            Method::Classic => "dependences (1) and (2)",
        }
    }
}

pub fn mat_mul(a: &Mat3, b: &Mat3) -> Result<Mat3, AlgebraError> {
    let mut out: Mat3 = Default::default();
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let mut acc = Poly::zero();
            for k in 0..3 {
                if a[i][k].is_zero() || b[k][j].is_zero() {
                    continue;
                }
                acc = acc.add(&a[i][k].mul(&b[k][j])?)?;
            }
            *entry = acc;
        }
    }
    Ok(out)
}

pub fn mat_vec(a: &Mat3, v: &Vec3) -> Result<Vec3, AlgebraError> {
    let mut out: Vec3 = Default::default();
    for (i, entry) in out.iter_mut().enumerate() {
        let mut acc = Poly::zero();
        for k in 0..3 {
            if a[i][k].is_zero() || v[k].is_zero() {
                continue;
            }
            acc = acc.add(&a[i][k].mul(&v[k])?)?;
        }
        *entry = acc;
    }
    Ok(out)
}

pub fn identity() -> Mat3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| if i == j { Poly::one() } else { Poly::zero() })
    })
}

/// The adjugate (transposed cofactor matrix), so that `A · adj(A) = det(A) · I`.
pub fn adjugate(a: &Mat3) -> Result<Mat3, AlgebraError> {
    let mut out: Mat3 = Default::default();
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            // Cofactor C_ji: the minor without row j and column i, cyclic indices give the sign.
            let (r1, r2) = ((j + 1) % 3, (j + 2) % 3);
            let (c1, c2) = ((i + 1) % 3, (i + 2) % 3);
            *entry = a[r1][c1]
                .mul(&a[r2][c2])?
                .sub(&a[r1][c2].mul(&a[r2][c1])?)?;
        }
    }
    Ok(out)
}

pub fn determinant(a: &Mat3, adj: &Mat3) -> Result<Poly, AlgebraError> {
    // det A = Σ_k a_0k · C_0k, and C_0k = adj_k0.
    let mut det = Poly::zero();
    for k in 0..3 {
        det = det.add(&a[0][k].mul(&adj[k][0])?)?;
    }
    Ok(det)
}

fn z_rate(mech: &Mechanism, row: usize) -> Result<Vec3, AlgebraError> {
    let mut v: Vec3 = Default::default();
    if let Some(atom) = mech.rate(row) {
        v[2] = Poly::atom(atom)?;
    }
    Ok(v)
}

fn normal(v: Vec3) -> Result<Vec3, AlgebraError> {
    let [x, y, z] = v;
    Ok([x.normal_form()?, y.normal_form()?, z.normal_form()?])
}

/// T_{a..=b}: the product of rotation blocks of rows a to b (identity when a > b).
fn product(blocks: &[Mat3], a: usize, b: usize) -> Result<Mat3, AlgebraError> {
    let mut t = identity();
    for block in blocks.iter().take(b).skip(a - 1) {
        t = mat_mul(&t, block)?;
    }
    Ok(t)
}

/// The first row in the product that carries joint k's axis into frame i:
/// standard DH turns joint k about z_{k-1} (from B_k on), modified about z_k (from R_{k+1} on).
fn axis_row(mech: &Mechanism, k: usize) -> usize {
    match mech.convention() {
        Convention::Standard => k,
        Convention::Modified => k + 1,
    }
}

/// ω_ii by dependence (13): ω_ii^T = Σ_{k≤i} ω_{k,k-1}^T T_{k,i}, in normal form.
/// Each T_{k,i} is formed from its own blocks, as the paper counts it.
pub fn omegas_13(mech: &Mechanism, upto: usize) -> Result<Vec<Vec3>, DeriveError> {
    let blocks = (1..=upto)
        .map(|row| rotation_block(mech, row))
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = Vec::with_capacity(upto);
    for i in 1..=upto {
        let mut omega: Vec3 = Default::default();
        for k in 1..=i {
            let Some(rate) = mech.rate(k) else { continue };
            let t = product(&blocks, axis_row(mech, k), i)?;
            // [0 0 Θ̇_k] · T is Θ̇_k times the last row of T.
            let rate = Poly::atom(rate)?;
            for (c, entry) in omega.iter_mut().enumerate() {
                *entry = entry.add(&rate.mul(&t[2][c])?)?;
            }
        }
        out.push(normal(omega)?);
    }
    Ok(out)
}

/// The most terms the product `a · b` can hold before like terms merge.
fn product_bound(a: &Mat3, b: &Mat3) -> usize {
    let mut bound = 0usize;
    for row in a {
        for (entry, b_row) in row.iter().zip(b) {
            for b_entry in b_row {
                bound = bound.saturating_add(entry.len().saturating_mul(b_entry.len()));
            }
        }
    }
    bound
}

fn terms<'p>(polys: impl IntoIterator<Item = &'p Poly>) -> usize {
    polys.into_iter().map(Poly::len).sum()
}

/// ω_i in the base frame by dependence (6): ω_i = Σ_{k≤i} T_{1,k-1} ω_{k,k-1}
/// (T_{1,k} in the modified convention, whose joint k turns about z_k).
///
/// The products T_{1,k} are expanded in full (a planar chain's entries are cos and sin of
/// angle sums, 2^(k−1) terms each), so before each product the terms it could hold, with
/// those already held, are checked against `max_terms`.
///
/// The base frame is the file's: `[base]`'s rotation R_b turns frame 0 in it, and T_{1,0} is
/// R_b (the identity without a `[base]`).
pub fn omegas_base(
    mech: &Mechanism,
    upto: usize,
    max_terms: usize,
) -> Result<Vec<Vec3>, DeriveError> {
    let start = super::inertial::fixed_rotation(mech, crate::mechanism::Fixed::Base)?;
    omegas_from(mech, upto, max_terms, start)
}

/// Dependence (6) from T_{1,0} = `start`.
fn omegas_from(
    mech: &Mechanism,
    upto: usize,
    max_terms: usize,
    start: Mat3,
) -> Result<Vec<Vec3>, DeriveError> {
    let mut out: Vec<Vec3> = Vec::with_capacity(upto);
    let mut t = start;
    let mut omega: Vec3 = Default::default();
    let mut held = 0usize;
    for k in 1..=upto {
        let block = rotation_block(mech, k)?;
        let in_t = terms(t.iter().flatten());
        let needed = product_bound(&t, &block);
        if held.saturating_add(in_t).saturating_add(needed) > max_terms {
            return Err(DeriveError::TooManyTerms {
                link: k,
                so_far: held.saturating_add(in_t),
                needed,
                limit: max_terms,
            });
        }
        let before = t.clone();
        t = mat_mul(&t, &block)?;
        let frame = match mech.convention() {
            Convention::Standard => &before,
            Convention::Modified => &t,
        };
        let added = mat_vec(frame, &z_rate(mech, k)?)?;
        for (entry, a) in omega.iter_mut().zip(added.iter()) {
            *entry = entry.add(a)?;
        }
        let reduced = normal(omega.clone())?;
        held = held.saturating_add(terms(reduced.iter()));
        out.push(reduced);
    }
    Ok(out)
}

/// Why the classic route could not invert T_{1,i}.
fn singular(link: usize) -> DeriveError {
    DeriveError::NotInvertible { link }
}

/// The inverse of one block, computed as an inverse: adj(B)/det(B), with det(B) reduced
/// to its normal form (the constant 1 for a rotation block), never assumed to be Bᵀ.
fn inverse_block(block: &Mat3, link: usize) -> Result<Mat3, DeriveError> {
    let adj = adjugate(block)?;
    let det = determinant(block, &adj)?.normal_form()?;
    let det = match det.as_constant() {
        Some(d) if !d.is_zero() => d,
        _ => return Err(singular(link)),
    };
    let inverse_det = crate::algebra::Rational::ONE
        .checked_div(det)
        .map_err(AlgebraError::from)?;
    let mut out: Mat3 = Default::default();
    for (r, row) in out.iter_mut().enumerate() {
        for (c, entry) in row.iter_mut().enumerate() {
            *entry = adj[r][c].scale(inverse_det.clone())?;
        }
    }
    Ok(out)
}

/// ω_ii by dependences (1) and (2): the base-frame ω_i of (1), then ω_ii = T_{1,i}^{-1} ω_i
/// with T_{1,i}^{-1} = A_i^{-1} ⋯ A_1^{-1}, the paper's (8), each block inverted as
/// adjugate over determinant. Inverting the whole product instead squares the size of its
/// entries and is out of reach beyond a few symbolic links.
pub fn omegas_classic(mech: &Mechanism, upto: usize) -> Result<Vec<Vec3>, DeriveError> {
    // ω_i in frame 0, the paper's base frame (a file's `[base]` does not enter ω_ii).
    let base = omegas_from(mech, upto, usize::MAX, identity())?;
    let inverses = (1..=base.len())
        .map(|row| inverse_block(&rotation_block(mech, row)?, row))
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = Vec::with_capacity(upto);
    for (i, omega) in base.iter().enumerate() {
        // A_i^{-1} ⋯ A_1^{-1} ω_i, applied to the vector from the right.
        let mut v = omega.clone();
        // Reducing after each block keeps sin² + cos² from piling up between them.
        for inverse in &inverses[..=i] {
            v = normal(mat_vec(inverse, &v)?)?;
        }
        out.push(v);
    }
    Ok(out)
}
