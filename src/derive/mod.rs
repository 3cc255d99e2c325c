//! The recursions: every link's ω_ii from the previous one, by the paper's dependence (20) (or Craig's form).

pub mod drive;
pub mod dynamics;
pub mod inertial;
pub mod kinematics;
mod nested;
pub mod regroup;
pub mod rnea;
mod routes;

use std::fmt;

pub use nested::{Operand, Product, Program, Role, Signed, Statement, Value, counts, nested};
pub use routes::{
    Method, adjugate, determinant, identity, mat_mul, mat_vec, omegas_13, omegas_base,
    omegas_classic,
};

use crate::algebra::{AlgebraError, Poly};
use crate::mechanism::{Convention, Mechanism, Slot};

/// A 3-vector of polynomials (x, y, z components).
pub type Vec3 = [Poly; 3];
/// A 3×3 matrix of polynomials, row-major.
pub type Mat3 = [[Poly; 3]; 3];

/// The default bound on the total number of terms of a closed form.
pub const DEFAULT_MAX_TERMS: usize = 5_000_000;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DeriveError {
    Algebra(AlgebraError),
    /// The closed form would exceed `limit` terms in all: `so_far` by the links before
    /// `link`, and up to `needed` more for `link` itself.
    TooManyTerms {
        link: usize,
        so_far: usize,
        needed: usize,
        limit: usize,
    },
    /// A nested Newton–Euler program (`function`, e.g. `coriolis`) would hold more than
    /// `limit` products: `estimate` is how many it holds or is expected to.
    ProgramTooLarge {
        function: &'static str,
        estimate: usize,
        limit: usize,
    },
    /// `verify`'s numeric check would make `work` products (its closed forms' factors and
    /// its reference's share) at each of `samples` configurations, past `limit` in all.
    TooManySamples {
        samples: usize,
        work: usize,
        limit: usize,
    },
    /// Generated code would hold a coefficient (`value`, exact) whose nearest double is ±∞,
    /// or 0 though it is not zero, in `function`.
    NotADouble {
        function: String,
        value: String,
    },
    /// The classic route met a T_{1,i} whose determinant is not a non-zero constant.
    NotInvertible {
        link: usize,
    },
    /// A component is not linear in the joint rates, so it has no Jacobian.
    NotLinearInRates,
    /// A term of τ holds no barycentric parameter, or two (it cannot: τ is linear in them).
    NotLinearInParameters,
    /// The base parameters are found by exact linear algebra over polynomials in the
    /// symbolic lengths, which needs every twist a multiple of 90° and every angle a number:
    /// `what` names the first atom that is not.
    BaseParametersNeedNumbers {
        what: String,
    },
    /// With symbolic lengths, the regrouping of the parameter `what` would take a coefficient
    /// that is a fraction of polynomials in them, not a polynomial.
    BaseParametersNotPolynomial {
        what: String,
    },
    /// Dependence (13) and the classic route multiply whole blocks (and the classic route
    /// inverts their product), whose size grows much faster than (20)'s: they are bounded.
    RouteTooLong {
        links: usize,
        max: usize,
    },
    /// What would be printed is estimated at `estimate` bytes, past `limit`.
    OutputTooLarge {
        estimate: u64,
        limit: u64,
    },
    /// A length whose decimal cannot be held as an exact 64-bit fraction.
    Inexact {
        row: usize,
        key: &'static str,
        text: String,
    },
}

/// The longest chain dependence (13) and the classic route (1)+(2) are run on.
pub const MAX_ROUTE_LINKS: usize = 12;

impl fmt::Display for DeriveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeriveError::Algebra(e) => e.fmt(f),
            DeriveError::TooManySamples {
                samples,
                work,
                limit,
            } => {
                let most = (limit / work.max(&1)).max(1);
                write!(
                    f,
                    "-k {samples} would make {work} products at each of {samples} random configurations, {:.1e} in all (about {} s), past verify's budget of {:.1e} (about {} s): use -k {most} or fewer",
                    (*samples as f64) * (*work as f64),
                    crate::verify::seconds_for(samples.saturating_mul(*work)),
                    *limit as f64,
                    crate::verify::seconds_for(*limit),
                )
            }
            DeriveError::NotADouble { function, value } => write!(
                f,
                "{function}: a coefficient of the generated code, {value}, has no double (doubles reach about 1.8e308 and, above zero, 4.9e-324): the code would compute with infinity or lose the term; give the file's values in other units"
            ),
            DeriveError::RouteTooLong { links, max } => write!(
                f,
                "dependence (13) and the classic route run on chains of at most {max} links, this one has {links}; dependence (20) has no such bound"
            ),
            DeriveError::OutputTooLarge { estimate, limit } => write!(
                f,
                "the output would be about {estimate} bytes, past --max-bytes {limit}"
            ),
            DeriveError::Inexact { row, key, text } => write!(
                f,
                "`{key}` of row {row} is {text}, which dhomega cannot keep exact: a number keeps every digit it is written with, up to 1000 significant digits and an exponent of ±1000"
            ),
            DeriveError::BaseParametersNeedNumbers { what } => write!(
                f,
                "the base parameters need every twist a multiple of 90° and every angle a number (lengths may be symbols): {what} is not, and a regrouping could depend on it"
            ),
            DeriveError::BaseParametersNotPolynomial { what } => write!(
                f,
                "the base parameters would regroup {what} with a coefficient that is a fraction of the symbolic lengths, not a polynomial: give those lengths numbers"
            ),
            DeriveError::NotLinearInParameters => f.write_str(
                "a term of τ is not linear in the inertial parameters, so it has no regressor",
            ),
            DeriveError::NotLinearInRates => {
                f.write_str("a component is not linear in the joint rates, so it has no Jacobian")
            }
            DeriveError::NotInvertible { link } => write!(
                f,
                "T_1,{link} has no constant non-zero determinant, so the classic route cannot invert it"
            ),
            DeriveError::ProgramTooLarge {
                function,
                estimate,
                limit,
            } => write!(
                f,
                "the nested {function} program would hold about {estimate} products, past --max-terms {limit}"
            ),
            DeriveError::TooManyTerms {
                link,
                so_far,
                needed,
                limit,
            } => write!(
                f,
                "the closed form would grow past --max-terms {limit}: links before {link} hold {so_far} terms and link {link} needs up to {needed} more"
            ),
        }
    }
}

impl std::error::Error for DeriveError {}

impl From<crate::algebra::Overflow> for DeriveError {
    fn from(e: crate::algebra::Overflow) -> Self {
        DeriveError::Algebra(e.into())
    }
}

impl From<AlgebraError> for DeriveError {
    fn from(e: AlgebraError) -> Self {
        DeriveError::Algebra(e)
    }
}

fn neg(p: &Poly) -> Result<Poly, AlgebraError> {
    p.neg()
}

/// The rotation block of row `row`.
///
/// Standard convention: the paper's B_i of (22), the 3×3 minor of A_i,
/// `[cθ −sθcα sθsα; sθ cθcα −cθsα; 0 sα cα]`.
/// Modified convention: R_i = Rx(α_{i-1}) Rz(θ_i),
/// `[cθ −sθ 0; cα·sθ cα·cθ −sα; sα·sθ sα·cθ cα]`.
pub fn rotation_block(mech: &Mechanism, row: usize) -> Result<Mat3, AlgebraError> {
    let t = mech.sin_cos(Slot::Theta(row))?;
    let a = mech.sin_cos(Slot::Alpha(row))?;
    let zero = Poly::zero;
    Ok(match mech.convention() {
        Convention::Standard => [
            [t.cos.clone(), neg(&t.sin.mul(&a.cos)?)?, t.sin.mul(&a.sin)?],
            [t.sin.clone(), t.cos.mul(&a.cos)?, neg(&t.cos.mul(&a.sin)?)?],
            [zero(), a.sin.clone(), a.cos.clone()],
        ],
        Convention::Modified => [
            [t.cos.clone(), neg(&t.sin)?, zero()],
            [a.cos.mul(&t.sin)?, a.cos.mul(&t.cos)?, neg(&a.sin)?],
            [a.sin.mul(&t.sin)?, a.sin.mul(&t.cos)?, a.cos.clone()],
        ],
    })
}

/// The row vector `v^T · M`; structural zeros of `v` and `M` cost nothing.
pub fn row_times(v: &Vec3, m: &Mat3) -> Result<Vec3, AlgebraError> {
    row_times_refs([&v[0], &v[1], &v[2]], m)
}

/// [`row_times`] on borrowed components, so a caller can swap one in without copying the others.
pub fn row_times_refs(v: [&Poly; 3], m: &Mat3) -> Result<Vec3, AlgebraError> {
    let mut out: Vec3 = Default::default();
    for (c, slot) in out.iter_mut().enumerate() {
        let pairs: Vec<(&Poly, &Poly)> = (0..3).map(|r| (v[r], &m[r][c])).collect();
        *slot = Poly::sum_of_products(&pairs)?;
    }
    Ok(out)
}

/// ω_ii for links 1..=`upto`, in link frames, index `i - 1`.
///
/// Standard: ω_ii^T = (ω_{i-1,i-1} + [0 0 Θ̇_i]^T)^T · B_i, ω_00 = 0 (dependence (20)).
/// Modified: ω_ii^T = ω_{i-1,i-1}^T · R_i + [0 0 Θ̇_i].
/// A prismatic joint adds no rate. Stops with [`DeriveError::TooManyTerms`]
/// before computing a link whose terms could push the total past `max_terms`,
/// so memory stays bounded by the limit.
pub fn omegas(mech: &Mechanism, upto: usize, max_terms: usize) -> Result<Vec<Vec3>, DeriveError> {
    let upto = upto.min(mech.len());
    let mut out: Vec<Vec3> = Vec::with_capacity(upto);
    let origin: Vec3 = Default::default();
    let mut total = 0usize;
    for row in 1..=upto {
        let prev = out.last().unwrap_or(&origin);
        let (_, _, next) = step(mech, row, prev, &mut total, max_terms, false)?;
        out.push(next);
    }
    Ok(out)
}

/// One step of the recursion, kept for teaching: the block, the row vector it
/// multiplies (standard: (ω_{i−1,i−1} + ω_{i,i−1})ᵀ; modified: ω_{i−1,i−1}ᵀ), the result.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Step {
    pub link: usize,
    pub block: Mat3,
    pub row: Vec3,
    pub omega: Vec3,
}

/// Every step of the recursion for links 1..=`upto`.
pub fn steps(mech: &Mechanism, upto: usize, max_terms: usize) -> Result<Vec<Step>, DeriveError> {
    let upto = upto.min(mech.len());
    let mut out: Vec<Step> = Vec::with_capacity(upto);
    let origin: Vec3 = Default::default();
    let mut total = 0usize;
    for link in 1..=upto {
        let prev = out.last().map_or(&origin, |s| &s.omega);
        let (block, row, omega) = step(mech, link, prev, &mut total, max_terms, true)?;
        out.push(Step {
            link,
            block,
            row: row.unwrap_or_default(),
            omega,
        });
    }
    Ok(out)
}

/// Link `row` of the recursion from `prev` = ω_{i−1,i−1}: (B_i, the row vector if `keep_row`, ω_ii).
/// `total` counts the terms so far against `max_terms`.
fn step(
    mech: &Mechanism,
    row: usize,
    prev: &Vec3,
    total: &mut usize,
    max_terms: usize,
    keep_row: bool,
) -> Result<(Mat3, Option<Vec3>, Vec3), DeriveError> {
    let block = rotation_block(mech, row)?;
    let rate = match mech.rate(row) {
        Some(atom) => Poly::atom(atom)?,
        None => Poly::zero(),
    };
    let one = Poly::one();
    let standard = mech.convention() == Convention::Standard;
    // Column c of the product: Σ_r prev_r · M_rc, plus the joint's rate. Standard adds Θ̇_i
    // to the row vector's z, so it meets row 2 of B_i; Craig's form adds it to the result's z.
    // The rate rides along as one more stream of the merge, so no copy of prev is built.
    let pairs = |c: usize| -> Vec<(&Poly, &Poly)> {
        let mut pairs: Vec<(&Poly, &Poly)> = (0..3).map(|r| (&prev[r], &block[r][c])).collect();
        if standard {
            pairs.push((&rate, &block[2][c]));
        } else if c == 2 {
            pairs.push((&rate, &one));
        }
        pairs
    };
    let needed: usize = (0..3)
        .map(|c| {
            pairs(c)
                .iter()
                .map(|(p, m)| p.len() * m.len())
                .sum::<usize>()
        })
        .sum();
    if total.saturating_add(needed) > max_terms {
        return Err(DeriveError::TooManyTerms {
            link: row,
            so_far: *total,
            needed,
            limit: max_terms,
        });
    }
    let next: Vec3 = [
        Poly::sum_of_products(&pairs(0))?,
        Poly::sum_of_products(&pairs(1))?,
        Poly::sum_of_products(&pairs(2))?,
    ];
    *total += next.iter().map(Poly::len).sum::<usize>();
    let kept = if keep_row {
        let z = if standard {
            prev[2].add(&rate)?
        } else {
            prev[2].clone()
        };
        Some([prev[0].clone(), prev[1].clone(), z])
    } else {
        None
    };
    Ok((block, kept, next))
}

/// ω_ii of links 1..=`upto` by the chosen dependence; (13) and classic results are in normal form.
pub fn omegas_by(
    method: Method,
    mech: &Mechanism,
    upto: usize,
    max_terms: usize,
) -> Result<Vec<Vec3>, DeriveError> {
    let upto = upto.min(mech.len());
    if method != Method::Dependence20 && upto > MAX_ROUTE_LINKS {
        return Err(DeriveError::RouteTooLong {
            links: upto,
            max: MAX_ROUTE_LINKS,
        });
    }
    // The other routes' products are at least as large as the closed form: bound them by it.
    if method != Method::Dependence20 {
        omegas(mech, upto, max_terms)?;
    }
    match method {
        Method::Dependence20 => omegas(mech, upto, max_terms),
        Method::Dependence13 => omegas_13(mech, upto),
        Method::Classic => omegas_classic(mech, upto),
    }
}

/// `Ok` while the terms bounded so far (`bound`, of which links before `link` hold `before`)
/// fit in `max_terms`.
/// The terms a derivation has produced, checked against `--max-terms` before each product.
pub(crate) struct Budget {
    spent: usize,
    max: usize,
}

impl Budget {
    pub(crate) fn new(max: usize) -> Budget {
        Budget { spent: 0, max }
    }

    /// Refuses, before the products of `link` are formed, when they could hold more than
    /// the terms left.
    pub(crate) fn charge(&self, link: usize, needed: usize) -> Result<(), DeriveError> {
        if self.spent.saturating_add(needed) > self.max {
            return Err(DeriveError::TooManyTerms {
                link,
                so_far: self.spent,
                needed,
                limit: self.max,
            });
        }
        Ok(())
    }

    /// Counts terms produced.
    pub(crate) fn spend(&mut self, terms: usize) {
        self.spent = self.spent.saturating_add(terms);
    }
}

fn within_budget(
    link: usize,
    before: usize,
    bound: usize,
    max_terms: usize,
) -> Result<(), DeriveError> {
    if bound > max_terms {
        return Err(DeriveError::TooManyTerms {
            link,
            so_far: before,
            needed: bound - before,
            limit: max_terms,
        });
    }
    Ok(())
}

/// ε = dω/dt of every vector by symbolic time differentiation: joint accelerations Θ̈_j
/// appear as atoms, and only the angles of revolute joints change with time.
///
/// A term with f factors differentiates into at most f + 1 terms (one per factor, and Θ̇_j
/// becomes Θ̈_j), so that bound is checked against `max_terms` before anything is derived.
pub fn accelerations(
    mech: &Mechanism,
    omegas: &[Vec3],
    max_terms: usize,
) -> Result<Vec<Vec3>, DeriveError> {
    use crate::algebra::Angle;
    let mut bound = 0usize;
    for (i, w) in omegas.iter().enumerate() {
        let before = bound;
        for p in w {
            for t in p.terms() {
                bound = bound.saturating_add(t.factors().len() + 1);
            }
        }
        within_budget(i + 1, before, bound, max_terms)?;
    }
    let rate_of = |angle: Angle| match angle {
        Angle::Theta(j) => mech.rate(j as usize),
        _ => None,
    };
    omegas
        .iter()
        .map(|w| {
            Ok([
                w[0].time_derivative(rate_of)?,
                w[1].time_derivative(rate_of)?,
                w[2].time_derivative(rate_of)?,
            ])
        })
        .collect::<Result<_, AlgebraError>>()
        .map_err(DeriveError::from)
}

/// ε_ii by its own recursion, for cross-checking the differentiation. Standard:
/// ε_iiᵀ = (ε_{i−1,i−1} + Θ̈_i z + ω_{i−1,i−1} × Θ̇_i z)ᵀ B_i. Modified:
/// ε_iiᵀ = ε_{i−1,i−1}ᵀ R_i + (ω_{i−1,i−1}ᵀ R_i) × Θ̇_i z + [0 0 Θ̈_i].
pub fn accelerations_recursive(mech: &Mechanism, upto: usize) -> Result<Vec<Vec3>, DeriveError> {
    use crate::algebra::Atom;
    let omegas = omegas(mech, upto, usize::MAX)?;
    let origin: Vec3 = Default::default();
    let mut out: Vec<Vec3> = Vec::with_capacity(omegas.len());
    for row in 1..=omegas.len() {
        let block = rotation_block(mech, row)?;
        let prev_w = if row == 1 { &origin } else { &omegas[row - 2] };
        let prev_e = out.last().unwrap_or(&origin).clone();
        let (rate, accel) = match mech.rate(row) {
            Some(Atom::Rate(j)) => (Poly::atom(Atom::Rate(j))?, Poly::atom(Atom::Accel(j))?),
            _ => (Poly::zero(), Poly::zero()),
        };
        // (a) × (Θ̇ z) = [a_y Θ̇, −a_x Θ̇, 0].
        let cross = |a: &Vec3| -> Result<Vec3, AlgebraError> {
            Ok([a[1].mul(&rate)?, a[0].mul(&rate)?.neg()?, Poly::zero()])
        };
        let next = match mech.convention() {
            Convention::Standard => {
                let c = cross(prev_w)?;
                let v = [
                    prev_e[0].add(&c[0])?,
                    prev_e[1].add(&c[1])?,
                    prev_e[2].add(&accel)?,
                ];
                row_times(&v, &block)?
            }
            Convention::Modified => {
                let turned_w = row_times(prev_w, &block)?;
                let c = cross(&turned_w)?;
                let e = row_times(&prev_e, &block)?;
                [e[0].add(&c[0])?, e[1].add(&c[1])?, e[2].add(&accel)?]
            }
        };
        out.push(next);
    }
    Ok(out)
}

/// The angular Jacobian of one link: `J[c][j − 1]` is the coefficient of Θ̇_j in component
/// c of ω, so that ω = J Θ̇. Columns run over all `joints` joints (zero past the link).
pub fn jacobian(omega: &Vec3, joints: usize) -> Result<[Vec<Poly>; 3], DeriveError> {
    use crate::algebra::{Atom, Rational};
    let mut out: [Vec<Poly>; 3] = Default::default();
    for (c, component) in omega.iter().enumerate() {
        // Column j − 1 collects the terms of Θ̇_j with Θ̇_j taken out.
        type Terms = Vec<(Rational, Vec<(Atom, u32)>)>;
        let mut columns: Vec<Terms> = vec![Vec::new(); joints];
        for term in component.terms() {
            let mut rate = None;
            let mut rest = Vec::new();
            for (atom, pow) in term.factors() {
                match atom {
                    Atom::Rate(j) if pow == 1 && rate.is_none() => rate = Some(j as usize),
                    Atom::Rate(_) | Atom::Accel(_) => return Err(DeriveError::NotLinearInRates),
                    _ => rest.push((atom, pow)),
                }
            }
            let j = rate.ok_or(DeriveError::NotLinearInRates)?;
            columns[j - 1].push((term.coef(), rest));
        }
        out[c] = columns
            .iter()
            .map(|terms| Poly::from_terms(terms.iter().map(|(k, f)| (k.clone(), f.as_slice()))))
            .collect::<Result<_, _>>()?;
    }
    Ok(out)
}

/// Link `row`'s inertia tensor about its own frame: the file's numbers, and an atom
/// (`Ixx₃`, …) for every symbolic or missing component.
pub fn inertia_tensor(mech: &Mechanism, row: usize) -> Result<Mat3, DeriveError> {
    use crate::algebra::{Atom, InertiaComponent};
    let mut tensor: Mat3 = Default::default();
    for (k, comp) in InertiaComponent::ALL.iter().enumerate() {
        let value = match mech.link(row).inertia.as_ref().map(|i| &i.entries[k].value) {
            // A component the file names is that symbol, printed and generated as written.
            Some(named) => inertial::value_poly(mech, named)?,
            None => Poly::atom(Atom::Inertia(row as u32, *comp))?,
        };
        let (r, c) = comp.position();
        tensor[r][c] = value.clone();
        tensor[c][r] = value;
    }
    Ok(tensor)
}

/// The rotational part of the mass matrix, M = Σ_i J_iᵀ I_i J_i over links 1..=`upto`,
/// so that T_rot = ½ Σ_jk M_jk Θ̇_j Θ̇_k. `omegas` are ω_ii in link frames.
///
/// Before any product, the terms every entry j ≤ k could hold are bounded from the sizes of
/// J_i and I_i alone (in O(n²) for n links, by prefix sums over j), and a bound past
/// `max_terms` stops with [`DeriveError::TooManyTerms`]: the expansion of a long chain's M
/// grows as n³ terms, and is refused at once instead of after minutes.
pub fn mass_matrix(
    mech: &Mechanism,
    omegas: &[Vec3],
    max_terms: usize,
) -> Result<Vec<Vec<Poly>>, DeriveError> {
    let n = mech.len();
    let jacobians = omegas
        .iter()
        .map(|omega| jacobian(omega, n))
        .collect::<Result<Vec<_>, _>>()?;
    let tensors = (1..=omegas.len())
        .map(|i| inertia_tensor(mech, i))
        .collect::<Result<Vec<_>, _>>()?;
    let mut bound = 0usize;
    for (i, (jac, tensor)) in jacobians.iter().zip(&tensors).enumerate() {
        let before = bound;
        for (r, tensor_row) in tensor.iter().enumerate() {
            let mut prefix = 0usize;
            for (k, entry) in jac[r].iter().enumerate() {
                prefix = prefix.saturating_add(entry.len());
                let ij: usize = (0..3)
                    .map(|c| tensor_row[c].len().saturating_mul(jac[c][k].len()))
                    .fold(0, usize::saturating_add);
                bound = bound.saturating_add(prefix.saturating_mul(ij));
            }
        }
        within_budget(i + 1, before, bound, max_terms)?;
    }
    let mut m = vec![vec![Poly::zero(); n]; n];
    for (jac, tensor) in jacobians.iter().zip(&tensors) {
        // I·J, column by column.
        let mut ij: [Vec<Poly>; 3] = Default::default();
        for (r, row) in ij.iter_mut().enumerate() {
            for k in 0..n {
                let mut acc = Poly::zero();
                for (c, column) in jac.iter().enumerate() {
                    if !tensor[r][c].is_zero() && !column[k].is_zero() {
                        acc = acc.add(&tensor[r][c].mul(&column[k])?)?;
                    }
                }
                row.push(acc);
            }
        }
        for j in 0..n {
            for k in j..n {
                let mut acc = Poly::zero();
                for r in 0..3 {
                    if !jac[r][j].is_zero() && !ij[r][k].is_zero() {
                        acc = acc.add(&jac[r][j].mul(&ij[r][k])?)?;
                    }
                }
                m[j][k] = m[j][k].add(&acc)?;
            }
        }
    }
    for j in 1..n {
        let (upper, lower) = m.split_at_mut(j);
        for (k, above) in upper.iter().enumerate() {
            lower[0][k] = above[j].clone();
        }
    }
    for row in &mut m {
        for entry in row.iter_mut() {
            *entry = entry.normal_form()?;
        }
    }
    Ok(m)
}

/// T_rot = ½ Σ_i ω_iiᵀ I_i ω_ii, directly (the cross-check of [`mass_matrix`]). The terms
/// each link's products could hold are checked against `max_terms` before they are formed.
pub fn rotational_energy(
    mech: &Mechanism,
    omegas: &[Vec3],
    max_terms: usize,
) -> Result<Poly, DeriveError> {
    use crate::algebra::Rational;
    let mut total = Poly::zero();
    let mut bound = 0usize;
    for (i, omega) in omegas.iter().enumerate() {
        let tensor = inertia_tensor(mech, i + 1)?;
        let before = bound;
        for (row, w) in tensor.iter().zip(omega) {
            let iw: usize = row
                .iter()
                .zip(omega)
                .map(|(t, v)| t.len().saturating_mul(v.len()))
                .fold(0, usize::saturating_add);
            bound = bound.saturating_add(w.len().saturating_mul(iw));
        }
        within_budget(i + 1, before, bound, max_terms)?;
        let iw = mat_vec(&tensor, omega)?;
        for c in 0..3 {
            total = total.add(&omega[c].mul(&iw[c])?)?;
        }
    }
    let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
    Ok(total.scale(half)?)
}
