//! Lagrange's equations of the 2nd kind in closed form, from the link-frame recursions:
//! T from ω_ii and v_ii, V from gravity and the origins carried frame by frame, M, the
//! Christoffel-symbol Coriolis matrix C, G = ∂V/∂q, and τ = M q̈ + C q̇ + G; and the same τ by
//! the recursive Newton–Euler algorithm expanded into polynomials, the cross-check.

// The loops run over the formulas' own subscripts (M_jk, Γ_kji), as the equations read.
#![allow(clippy::needless_range_loop)]

use super::inertial::{Barycentric, Inertial, a_poly, d_poly, gravity, inertial, joint_rate};
use super::kinematics::{LinkMotion, add, cross, dot, joint_axis, scale, translation, velocities};
use super::{Budget, DeriveError, Mat3, Vec3, jacobian, mat_vec, rotation_block, row_times};
use std::collections::BTreeMap;

use crate::algebra::{AlgebraError, Atom, Poly, Rational};
use crate::mechanism::{Convention, Fixed, JointKind, Mechanism, Slot};
use crate::par;

/// The equations of motion of a whole mechanism, every entry in normal form
/// (sin² + cos² = 1 applied), so that `==` is equality of functions.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamics {
    /// T = ½ Σ_i (m_i v_ciᵀ v_ci + ω_iiᵀ I_ci ω_ii) = ½ q̇ᵀ M q̇.
    pub kinetic: Poly,
    /// V = −Σ_i m_i gᵀ r_ci.
    pub potential: Poly,
    /// M(q), symmetric.
    pub mass: Vec<Vec<Poly>>,
    /// C(q, q̇) from the Christoffel symbols, C_kj = Σ_i Γ_kji q̇_i.
    pub coriolis: Vec<Vec<Poly>>,
    /// G(q) = ∂V/∂q.
    pub gravity: Vec<Poly>,
    /// F(q̇) = Fv q̇ + Fs(q̇), the drive train's friction (zero without one).
    pub friction: Vec<Poly>,
    /// τ = M q̈ + C q̇ + G + F.
    pub torque: Vec<Poly>,
}

fn terms(v: &Vec3) -> usize {
    v.iter().map(Poly::len).sum()
}

fn normal(v: Vec3) -> Result<Vec3, AlgebraError> {
    let [x, y, z] = v;
    Ok([x.normal_form()?, y.normal_form()?, z.normal_form()?])
}

/// ∂p/∂q_j: θ_j for a revolute joint, d_j for a prismatic one.
pub fn partial(mech: &Mechanism, p: &Poly, j: usize) -> Result<Poly, AlgebraError> {
    match mech.link(j).joint {
        JointKind::Revolute => p.partial_theta(j as u32),
        JointKind::Prismatic => p.partial_atom(Atom::Slide(j as u32)),
    }
}

/// ∂p/∂q_j of a polynomial in normal form, in normal form.
fn partial_normal(mech: &Mechanism, p: &Poly, j: usize) -> Result<Poly, AlgebraError> {
    match mech.link(j).joint {
        JointKind::Revolute => p.partial_theta_normal(j as u32),
        // d_j is no angle: its derivative forms no cos².
        JointKind::Prismatic => p.partial_atom(Atom::Slide(j as u32)),
    }
}

/// Column `k` of a 3×n Jacobian as a vector.
fn column(j: &[Vec<Poly>; 3], k: usize) -> Vec3 {
    [j[0][k].clone(), j[1][k].clone(), j[2][k].clone()]
}

/// aᵀ I b.
fn quadratic(a: &Vec3, i: &Mat3, b: &Vec3) -> Result<Poly, AlgebraError> {
    dot(a, &mat_vec(i, b)?)
}

/// The potential energy V = −Σ_i g_i · (m_i P_i + h_i), with gravity g_i and the origin P_i
/// (as seen from the base frame's origin, `[base]` included) carried into frame i by the same row-times-block step as ω:
/// g_iᵀ = g_{i−1}ᵀ B_i; standard P_iᵀ = P_{i−1}ᵀ B_i + r_iᵀ, modified P_iᵀ = (P_{i−1} + p_i)ᵀ R_i.
pub(crate) fn potential_energy(
    mech: &Mechanism,
    params: &[Barycentric],
    budget: &mut Budget,
) -> Result<Poly, DeriveError> {
    let mut g = gravity(mech)?;
    // Frame 0's origin as seen from the base origin, in frame 0's axes: R_bᵀ t_b.
    let mut origin: Vec3 = row_times(
        &super::inertial::fixed_translation(mech, Fixed::Base)?,
        &super::inertial::fixed_rotation(mech, Fixed::Base)?,
    )?;
    let mut v = Poly::zero();
    for (n, p) in params.iter().enumerate() {
        let row = n + 1;
        let block = rotation_block(mech, row)?;
        budget.charge(row, (terms(&g) + terms(&origin) * 3) * 9)?;
        g = row_times(&g, &block)?;
        origin = match mech.convention() {
            Convention::Standard => {
                let a = a_poly(mech, row)?;
                let d = d_poly(mech, row)?;
                let al = mech.sin_cos(Slot::Alpha(row))?;
                add(
                    &row_times(&origin, &block)?,
                    &[a, d.mul(&al.sin)?, d.mul(&al.cos)?],
                )?
            }
            Convention::Modified => row_times(&add(&origin, &translation(mech, row)?)?, &block)?,
        };
        g = normal(g)?;
        origin = normal(origin)?;
        let weighted = add(&scale(&p.mass, &origin)?, &p.first_moment)?;
        v = v.sub(&dot(&g, &weighted)?)?;
        budget.spend(v.len());
    }
    Ok(v.normal_form()?)
}

/// M(q): M_jk = Σ_i m J_o,j·J_o,k + h·(J_o,j × J_ω,k) + h·(J_o,k × J_ω,j) + J_ω,jᵀ I_o J_ω,k,
/// with J_o and J_ω the link-frame Jacobians of v_ii and ω_ii and I_o the inertia about the
/// frame origin: 2T = m v_ᵀv + 2 v·(ω × h) + ωᵀ I_o ω.
pub(crate) fn mass_matrix(
    mech: &Mechanism,
    motions: &[LinkMotion],
    params: &[Barycentric],
    budget: &mut Budget,
) -> Result<Vec<Vec<Poly>>, DeriveError> {
    let n = mech.len();
    let mut m = vec![vec![Poly::zero(); n]; n];
    // The products every link could form are bounded from the sizes of its Jacobians before
    // any of them is formed, so that a chain past --max-terms is refused at once.
    let columns: Vec<(Vec<Vec3>, Vec<Vec3>)> = motions
        .iter()
        .map(|motion| -> Result<_, DeriveError> {
            let i = motion.link;
            let jw = jacobian(&motion.omega, n)?;
            let jo = jacobian(&motion.velocity, n)?;
            Ok((
                (0..i).map(|k| column(&jw, k)).collect(),
                (0..i).map(|k| column(&jo, k)).collect(),
            ))
        })
        .collect::<Result<_, _>>()?;
    let size = |v: &Vec3| terms(v).max(1);
    let mut needed = 0usize;
    let mut first_over = None;
    for ((cols_w, cols_o), p) in columns.iter().zip(params) {
        let i = cols_w.len();
        for j in 0..i {
            for k in j..i {
                needed = needed.saturating_add(
                    size(&cols_o[j]) * size(&cols_o[k]) * p.mass.len().max(1)
                        + 2 * size(&cols_o[j]) * size(&cols_w[k]) * terms(&p.first_moment).max(1)
                        + size(&cols_w[j]) * size(&cols_w[k]) * 9,
                );
            }
        }
        if first_over.is_none() && budget.charge(i, needed).is_err() {
            first_over = Some(i);
        }
    }
    if let Some(link) = first_over {
        budget.charge(link, needed)?;
    }
    let inertia_times: Vec<Vec<Vec3>> = columns
        .iter()
        .zip(params)
        .map(|((cols_w, _), p)| cols_w.iter().map(|w| mat_vec(&p.about_origin, w)).collect())
        .collect::<Result<_, _>>()?;
    // Each entry M_jk (j ≤ k) sums the links i ≥ k on its own, so the entries are spread over
    // the cores (in order: the sums are exact, whichever order their links are added in).
    let upper: Vec<(usize, usize)> = (0..n).flat_map(|j| (j..n).map(move |k| (j, k))).collect();
    let cost = |&(j, k): &(usize, usize)| -> usize {
        columns[k..]
            .iter()
            .map(|(w, o)| size(&o[j]) * size(&o[k]) + size(&w[j]) * size(&w[k]))
            .fold(0, usize::saturating_add)
    };
    let sums = par::map(&upper, cost, |&(j, k)| -> Result<Poly, AlgebraError> {
        let mut sum = Poly::zero();
        for (((cols_w, cols_o), p), iw) in columns.iter().zip(params).zip(&inertia_times).skip(k) {
            let mut acc = p.mass.mul(&dot(&cols_o[j], &cols_o[k])?)?;
            acc = acc.add(&dot(&p.first_moment, &cross(&cols_o[j], &cols_w[k])?)?)?;
            acc = acc.add(&dot(&p.first_moment, &cross(&cols_o[k], &cols_w[j])?)?)?;
            acc = acc.add(&dot(&cols_w[j], &iw[k])?)?;
            sum = sum.add(&acc)?;
        }
        Ok(sum)
    });
    let mut spent = 0usize;
    for (&(j, k), sum) in upper.iter().zip(sums) {
        m[j][k] = sum?;
        spent = spent.saturating_add(m[j][k].len());
    }
    budget.spend(spent);
    let normal = par::map(
        &upper,
        |&(j, k)| m[j][k].len(),
        |&(j, k)| m[j][k].normal_form(),
    );
    for (&(j, k), p) in upper.iter().zip(normal) {
        m[j][k] = p?;
    }
    for j in 1..n {
        for k in 0..j {
            m[j][k] = m[k][j].clone();
        }
    }
    Ok(m)
}

/// The whole model by Lagrange's equations, within `max_terms` terms, the drive train
/// included (see [`super::drive`]).
pub fn lagrange(mech: &Mechanism, max_terms: usize) -> Result<Dynamics, DeriveError> {
    let params: Vec<Barycentric> = (1..=mech.len())
        .map(|row| inertial(mech, row).map(|p| p.barycentric()))
        .collect::<Result<_, _>>()?;
    super::drive::with_drive_train(mech, lagrange_with(mech, &params, max_terms)?)
}

/// The regressor Y(q, q̇, q̈) of τ = Y π, with π the barycentric parameters of every link in
/// [`Barycentric::columns`] order: `y[k][c]` is ∂τ_k/∂π_c.
#[derive(Clone, Debug, PartialEq)]
pub struct Regressor {
    pub columns: Vec<Atom>,
    pub y: Vec<Vec<Poly>>,
}

/// τ derived with every barycentric parameter an atom, then split by parameter: τ is linear
/// in them, so each term holds exactly one. A joint with a drive train adds its columns after
/// the links' (see [`super::drive::parameter_columns`]).
pub fn regressor(mech: &Mechanism, max_terms: usize) -> Result<Regressor, DeriveError> {
    let n = mech.len();
    let params: Vec<Barycentric> = (1..=n as u32)
        .map(Barycentric::atoms)
        .collect::<Result<_, _>>()?;
    let mut tau = lagrange_with(mech, &params, max_terms)?.torque;
    let mut columns: Vec<Atom> = (1..=n as u32).flat_map(Barycentric::columns).collect();
    for j in 1..=n {
        let drive = super::drive::parameter_columns(mech, j);
        tau[j - 1] = tau[j - 1].add(&super::drive::as_atoms(j, &drive)?)?;
        columns.extend(drive);
    }
    let column_of = |atom: Atom| columns.iter().position(|c| *c == atom);
    let mut y = Vec::with_capacity(n);
    for t in &tau {
        type Terms = Vec<(Rational, Vec<(Atom, u32)>)>;
        let mut split: Vec<Terms> = vec![Vec::new(); columns.len()];
        for term in t.terms() {
            let mut column = None;
            let mut rest = Vec::new();
            for (atom, pow) in term.factors() {
                match column_of(atom) {
                    Some(c) if pow == 1 && column.is_none() => column = Some(c),
                    Some(_) => return Err(DeriveError::NotLinearInParameters),
                    None => rest.push((atom, pow)),
                }
            }
            let c = column.ok_or(DeriveError::NotLinearInParameters)?;
            split[c].push((term.coef(), rest));
        }
        y.push(
            split
                .iter()
                .map(|terms| Poly::from_terms(terms.iter().map(|(k, f)| (k.clone(), f.as_slice()))))
                .collect::<Result<Vec<_>, _>>()?,
        );
    }
    Ok(Regressor { columns, y })
}

/// The base parameters: the fewest combinations β of the barycentric parameters that τ
/// depends on, with τ = Y_b β (Y_b the columns of Y kept).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// The barycentric parameter each base parameter is built on (its column of Y).
    pub columns: Vec<Atom>,
    /// Each base parameter as a combination of barycentric parameters: its own column's
    /// parameter plus the regrouped ones, with exact coefficients.
    pub parameters: Vec<Poly>,
    /// The barycentric parameters absent from τ altogether.
    pub absent: Vec<Atom>,
    /// The symbolic lengths, taken in general position: a value that makes one of them 0
    /// (or equal to another) may regroup more.
    pub lengths: Vec<Atom>,
    /// Y_b: `y[k][b]` = ∂τ_k/∂β_b.
    pub y: Vec<Vec<Poly>>,
}

/// The order in which columns are offered to the elimination: first each link's XX, XY,
/// XZ, YZ, ZZ, MX, MY, then its YY, MZ and m, link by link. A later column that depends on
/// earlier ones is regrouped into them, as Khalil and Gautier regroup YY_j into XX_j and
/// MZ_j, m_j into link j and the link before. The drive trains' columns come last, so that a
/// rotor inertia that enters τ only as a link's ZZ does (Ia₁ beside ZZ₁) is regrouped into it.
fn base_order(n: usize, columns: usize) -> Vec<usize> {
    let first = [0usize, 1, 2, 4, 5, 6, 7];
    let second = [3usize, 8, 9];
    let mut order: Vec<usize> = (0..n).flat_map(|j| first.map(|c| 10 * j + c)).collect();
    order.extend((0..n).flat_map(|j| second.map(|c| 10 * j + c)));
    order.extend(10 * n..columns);
    order
}

/// A column of Y as a sparse vector over (joint, monomial in the free atoms), each entry a
/// polynomial in the symbolic lengths (a number when there are none).
type Sparse = BTreeMap<(usize, Vec<(Atom, u32)>), Poly>;

fn sparse(
    y: &[Vec<Poly>],
    c: usize,
    length: &impl Fn(Atom) -> bool,
) -> Result<Sparse, AlgebraError> {
    let mut v = Sparse::new();
    for (k, row) in y.iter().enumerate() {
        for t in row[c].terms() {
            type Factors = Vec<(Atom, u32)>;
            let (lengths, key): (Factors, Factors) =
                t.factors().partition(|&(atom, _)| length(atom));
            let value = Poly::monomial(t.coef(), &lengths)?;
            let entry = v.entry((k, key)).or_insert_with(Poly::zero);
            *entry = entry.add(&value)?;
        }
    }
    v.retain(|_, x| !x.is_zero());
    Ok(v)
}

/// `p·v − x·w`, dropping zeros (`p` one is skipped).
fn eliminate(v: &mut Sparse, p: &Poly, x: &Poly, w: &Sparse) -> Result<(), AlgebraError> {
    if p.as_constant() != Some(Rational::ONE) {
        for value in v.values_mut() {
            *value = value.mul(p)?;
        }
    }
    for (key, y) in w {
        let d = y.mul(x)?;
        let entry = v.entry(key.clone()).or_insert_with(Poly::zero);
        *entry = entry.sub(&d)?;
        if entry.is_zero() {
            v.remove(key);
        }
    }
    Ok(())
}

/// A linear combination of the regressor's columns, with coefficients polynomial in the
/// symbolic lengths.
type Combination = Vec<(usize, Poly)>;

/// `p·a − x·b`, dropping zeros.
fn combine(a: &mut Combination, p: &Poly, x: &Poly, b: &Combination) -> Result<(), AlgebraError> {
    if p.as_constant() != Some(Rational::ONE) {
        for (_, k) in a.iter_mut() {
            *k = k.mul(p)?;
        }
    }
    for (col, k) in b {
        let d = k.mul(x)?;
        match a.iter_mut().find(|(c, _)| c == col) {
            Some(e) => e.1 = e.1.sub(&d)?,
            None => a.push((*col, d.neg()?)),
        }
    }
    a.retain(|(_, k)| !k.is_zero());
    Ok(())
}

/// The base parameters of `mech`, by exact Gaussian elimination over the columns of the
/// regressor (each a vector of polynomials, compared term by term). With symbolic lengths the
/// elimination runs over the fractions of polynomials in them (fraction-free: a pivot that is
/// not a number multiplies the vector it reduces), so the base parameters are those of
/// lengths in general position; each regrouping coefficient must come out a polynomial.
pub fn base_parameters(mech: &Mechanism, max_terms: usize) -> Result<BaseParameters, DeriveError> {
    let n = mech.len();
    let r = regressor(mech, max_terms)?;
    // Rates, accelerations, the joints' own sines and cosines, d_j and gravity are free; a
    // symbolic length is a coefficient; any other atom (a twist's sine) could carry a
    // regrouping of its own.
    let gravity_symbols: Vec<&str> = mech
        .gravity()
        .map(|g| g.iter().filter_map(|c| c.value.symbol()).collect())
        .unwrap_or_default();
    let mut lengths: Vec<Atom> = Vec::new();
    for row in 1..=n {
        for p in [a_poly(mech, row)?, d_poly(mech, row)?] {
            lengths.extend(
                p.atoms()
                    .into_iter()
                    .filter(|a| matches!(a, Atom::Symbol(_))),
            );
        }
    }
    lengths.sort_by_key(|a| a.key());
    lengths.dedup();
    let length = |atom: Atom| lengths.contains(&atom);
    for row in &r.y {
        for p in row {
            for atom in p.atoms() {
                let free = match atom {
                    Atom::Rate(_)
                    | Atom::Accel(_)
                    | Atom::Slide(_)
                    | Atom::Sign(_)
                    | Atom::Gravity => true,
                    Atom::Trig(_, crate::algebra::Angle::Theta(j)) => {
                        mech.link(j as usize).joint == JointKind::Revolute
                    }
                    Atom::Symbol(k) => mech.symbols().name(k).is_some_and(|name| {
                        gravity_symbols.contains(&name.trim_start_matches('-'))
                    }),
                    _ => false,
                };
                if !free && !length(atom) {
                    return Err(DeriveError::BaseParametersNeedNumbers {
                        what: crate::algebra::ascii_name(atom, mech.symbols()),
                    });
                }
            }
        }
    }
    struct Pivot {
        key: (usize, Vec<(Atom, u32)>),
        vector: Sparse,
        /// The vector as a combination of original columns.
        combination: Combination,
    }
    let mut basis: Vec<Pivot> = Vec::new();
    let mut kept: Vec<usize> = Vec::new();
    // For each regrouped column d: col_d = Σ_b coef · col_b over kept columns b.
    let mut regrouped: Vec<(usize, Combination)> = Vec::new();
    let mut absent: Vec<usize> = Vec::new();
    for c in base_order(n, r.columns.len()) {
        let mut v = sparse(&r.y, c, &length)?;
        if v.is_empty() {
            absent.push(c);
            continue;
        }
        let mut combination: Combination = vec![(c, Poly::one())];
        for b in &basis {
            let Some(x) = v.get(&b.key).cloned() else {
                continue;
            };
            let p = &b.vector[&b.key];
            eliminate(&mut v, p, &x, &b.vector)?;
            combine(&mut combination, p, &x, &b.combination)?;
        }
        match v.keys().next().cloned() {
            Some(key) => {
                // A number as pivot is made one (so that numbers need no fraction-free
                // steps); a polynomial keeps its value and leading coefficient one.
                let pivot = &v[&key];
                let lead = pivot.as_constant().unwrap_or_else(|| pivot.first_coef());
                let inverse = Rational::ONE.checked_div(lead)?;
                if inverse != Rational::ONE {
                    for value in v.values_mut() {
                        *value = value.scale(inverse.clone())?;
                    }
                    for (_, k) in combination.iter_mut() {
                        *k = k.scale(inverse.clone())?;
                    }
                }
                kept.push(c);
                basis.push(Pivot {
                    key,
                    vector: v,
                    combination,
                });
            }
            None => {
                // 0 = e_c col_c + Σ e_b col_b, so col_c = −Σ (e_b / e_c) col_b.
                let not_polynomial = || DeriveError::BaseParametersNotPolynomial {
                    what: crate::algebra::ascii_name(r.columns[c], mech.symbols()),
                };
                let own = combination
                    .iter()
                    .find(|(col, _)| *col == c)
                    .map(|(_, k)| k.clone())
                    .ok_or_else(not_polynomial)?;
                let coefs = combination
                    .iter()
                    .filter(|(col, _)| *col != c)
                    .map(|(col, k)| {
                        let q = k.div_exact(&own)?.ok_or_else(not_polynomial)?;
                        Ok((*col, q.neg()?))
                    })
                    .collect::<Result<Combination, DeriveError>>()?;
                regrouped.push((c, coefs));
            }
        }
    }
    kept.sort_unstable();
    absent.sort_unstable();
    // β_b = π_b + Σ_d coef(d, b) π_d.
    let parameters = kept
        .iter()
        .map(|&b| {
            let mut beta = Poly::atom(r.columns[b])?;
            for (d, coefs) in &regrouped {
                if let Some((_, k)) = coefs.iter().find(|(col, _)| *col == b) {
                    beta = beta.add(&Poly::atom(r.columns[*d])?.mul(k)?)?;
                }
            }
            Ok(beta)
        })
        .collect::<Result<Vec<_>, DeriveError>>()?;
    let y =
        r.y.iter()
            .map(|row| kept.iter().map(|&b| row[b].clone()).collect())
            .collect();
    Ok(BaseParameters {
        columns: kept.iter().map(|&b| r.columns[b]).collect(),
        parameters,
        absent: absent.iter().map(|&a| r.columns[a]).collect(),
        lengths,
        y,
    })
}

/// [`lagrange`] of the rigid bodies alone, with the given barycentric parameters.
pub fn lagrange_with(
    mech: &Mechanism,
    params: &[Barycentric],
    max_terms: usize,
) -> Result<Dynamics, DeriveError> {
    let n = mech.len();
    // From about four links the maps below spread their work: the helpers start now.
    if n >= 4 {
        par::warm();
    }
    let motions = velocities(mech, n, max_terms)?;
    let mut budget = Budget::new(max_terms);
    let mass = mass_matrix(mech, &motions, params, &mut budget)?;
    let potential = potential_energy(mech, params, &mut budget)?;
    let rates: Vec<Poly> = (1..=n).map(joint_rate).collect::<Result<_, _>>()?;
    let accels: Vec<Poly> = (1..=n)
        .map(|j| Poly::atom(Atom::Accel(j as u32)))
        .collect::<Result<_, _>>()?;
    // Every entry below is a sum of products of normal forms with rates, which leaves a
    // normal form a normal form (it has no cos² to rewrite): only derivatives need it again.
    // T = ½ q̇ᵀ M q̇ = Σ_j ½ M_jj q̇_j² + Σ_{j<k} M_jk q̇_j q̇_k.
    let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
    // The weights w_jk = q̇_j q̇_k (j ≤ k, halved on the diagonal) serve C q̇ in τ below too.
    let rate_pairs: Vec<(usize, usize)> =
        (0..n).flat_map(|j| (j..n).map(move |k| (j, k))).collect();
    let weights: Vec<Poly> = rate_pairs
        .iter()
        .map(|&(j, k)| {
            let w = rates[j].mul(&rates[k])?;
            if j == k { w.scale(half.clone()) } else { Ok(w) }
        })
        .collect::<Result<_, _>>()?;
    let pairs: Vec<(&Poly, &Poly)> = rate_pairs
        .iter()
        .map(|&(j, k)| &mass[j][k])
        .zip(&weights)
        .collect();
    let kinetic = Poly::sum_of_products(&pairs)?;
    let normal_potential = potential.normal_form()?;
    let gravity = (1..=n)
        .map(|j| partial_normal(mech, &normal_potential, j))
        .collect::<Result<Vec<_>, _>>()?;
    // The Christoffel symbols of the first kind, Γ_kji = ½ (∂_i M_kj + ∂_j M_ki − ∂_k M_ij),
    // from the n · n(n+1)/2 derivatives d[i][j][k] = ∂M_jk/∂q_i (each in normal form), and
    // C_kj = Σ_i Γ_kji q̇_i.
    let entries: usize = mass.iter().flatten().map(Poly::len).sum();
    budget.charge(n, entries.saturating_mul(n).saturating_mul(4))?;
    // Each entry below is independent of the others of its kind: they are spread over the
    // cores (in order, so the result is the same), each costed by the terms it reads.
    let upper: Vec<(usize, usize, usize)> = (0..n)
        .flat_map(|i| (0..n).flat_map(move |j| (j..n).map(move |k| (i, j, k))))
        .collect();
    let partials = par::map(
        &upper,
        |&(_, j, k)| mass[j][k].len(),
        |&(i, j, k)| partial_normal(mech, &mass[j][k], i + 1),
    );
    let mut d = vec![vec![vec![Poly::zero(); n]; n]; n];
    for (&(i, j, k), p) in upper.iter().zip(partials) {
        let p = p?;
        d[i][k][j] = p.clone();
        d[i][j][k] = p;
    }
    // E_kij = ∂_i M_kj + ∂_j M_ki − ∂_k M_ij, twice the Christoffel symbol Γ_kij: symmetric
    // in i and j (M is), so each is formed once, for i ≤ j.
    let triples: Vec<(usize, usize, usize)> = (0..n)
        .flat_map(|k| (0..n).flat_map(move |i| (i..n).map(move |j| (k, i, j))))
        .collect();
    let christoffel = par::map(
        &triples,
        |&(k, i, j)| d[i][k][j].len() + d[j][k][i].len() + d[k][i][j].len(),
        |&(k, i, j)| d[i][k][j].add(&d[j][k][i])?.sub(&d[k][i][j]),
    )
    .into_iter()
    .collect::<Result<Vec<Poly>, _>>()?;
    // E_kij's place in `christoffel`, for any order of i and j.
    let e = |k: usize, i: usize, j: usize| -> &Poly {
        let (i, j) = (i.min(j), i.max(j));
        // Row i of a k's block starts after the rows t < i, of n − t entries each.
        let row = i * n - i * i.saturating_sub(1) / 2;
        &christoffel[k * n * (n + 1) / 2 + row + j - i]
    };
    // C_kj = Σ_i E_kji (½ q̇_i): one stream per rate (each carrying its own q̇_i, and the ½),
    // concatenated rather than merged.
    let half_rates: Vec<Poly> = rates
        .iter()
        .map(|r| r.scale(half.clone()))
        .collect::<Result<_, _>>()?;
    let square: Vec<(usize, usize)> = (0..n).flat_map(|k| (0..n).map(move |j| (k, j))).collect();
    let entries = par::map(
        &square,
        |&(k, j)| (0..n).map(|i| e(k, j, i).len()).sum(),
        |&(k, j)| -> Result<Poly, AlgebraError> {
            let pairs: Vec<(&Poly, &Poly)> = (0..n).map(|i| (e(k, j, i), &half_rates[i])).collect();
            Poly::sum_of_products(&pairs)
        },
    );
    let mut coriolis = vec![vec![Poly::zero(); n]; n];
    for (&(k, j), c) in square.iter().zip(entries) {
        coriolis[k][j] = c?;
    }
    // τ_k = G_k + Σ_j M_kj q̈_j + Σ_{i<j} E_kij q̇_i q̇_j + Σ_i ½ E_kii q̇_i² (= C q̇): every
    // stream carries its own rates, so none meets another and τ is their concatenation.
    let rows: Vec<usize> = (0..n).collect();
    let torque = par::map(
        &rows,
        |&k| {
            gravity[k].len()
                + (0..n).map(|j| mass[k][j].len()).sum::<usize>()
                + rate_pairs
                    .iter()
                    .map(|&(i, j)| e(k, i, j).len())
                    .sum::<usize>()
        },
        |&k| {
            let one = Poly::one();
            let mut pairs: Vec<(&Poly, &Poly)> = vec![(&gravity[k], &one)];
            for j in 0..n {
                pairs.push((&mass[k][j], &accels[j]));
            }
            for (&(i, j), w) in rate_pairs.iter().zip(&weights) {
                pairs.push((e(k, i, j), w));
            }
            Poly::sum_of_products(&pairs)
        },
    )
    .into_iter()
    .collect::<Result<Vec<_>, _>>()?;
    Ok(Dynamics {
        kinetic,
        potential,
        mass,
        coriolis,
        gravity,
        friction: vec![Poly::zero(); n],
        torque,
    })
}

/// T = ½ Σ_i (m_i v_ciᵀ v_ci + ω_iiᵀ I_ci ω_ii) + ½ Σ_j Ia_j q̇_j², straight from the
/// velocities and the rotors' rates: the cross-check of ½ q̇ᵀ M q̇.
pub fn kinetic_energy(mech: &Mechanism, max_terms: usize) -> Result<Poly, DeriveError> {
    let motions = velocities(mech, mech.len(), max_terms)?;
    let mut total = Poly::zero();
    for m in &motions {
        let p = inertial(mech, m.link)?;
        total = total.add(&p.mass.mul(&dot(&m.com_velocity, &m.com_velocity)?)?)?;
        total = total.add(&quadratic(&m.omega, &p.about_com, &m.omega)?)?;
    }
    for j in 1..=mech.len() {
        if let Some(ia) = super::drive::rotor_inertia(mech, j)? {
            let rate = joint_rate(j)?;
            total = total.add(&ia.mul(&rate.mul(&rate)?)?)?;
        }
    }
    let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
    Ok(total.scale(half)?.normal_form()?)
}

/// τ by the recursive Newton–Euler algorithm, every quantity in its link's frame, expanded
/// into polynomials (gravity enters as the base's acceleration −g), the drive train added.
pub fn newton_euler(mech: &Mechanism, max_terms: usize) -> Result<Vec<Poly>, DeriveError> {
    let n = mech.len();
    let standard = mech.convention() == Convention::Standard;
    let mut budget = Budget::new(max_terms);
    let zero: Vec3 = Default::default();
    let z: Vec3 = [Poly::zero(), Poly::zero(), Poly::one()];
    let g = gravity(mech)?;
    let mut w = zero.clone();
    let mut wd = zero.clone();
    let mut a = [g[0].neg()?, g[1].neg()?, g[2].neg()?];
    let mut forces: Vec<(Vec3, Vec3)> = Vec::with_capacity(n);
    let mut blocks: Vec<Mat3> = Vec::with_capacity(n);
    let mut steps: Vec<Vec3> = Vec::with_capacity(n);
    let mut params: Vec<Inertial> = Vec::with_capacity(n);
    for row in 1..=n {
        let block = rotation_block(mech, row)?;
        let p = inertial(mech, row)?;
        let revolute = mech.link(row).joint == JointKind::Revolute;
        let rate = joint_rate(row)?;
        let accel = Poly::atom(Atom::Accel(row as u32))?;
        budget.charge(row, (terms(&w) + terms(&wd) + terms(&a)) * 27)?;
        let (w_new, wd_new, a_new, step) = if standard {
            let (spin, spin_d) = if revolute {
                (scale(&rate, &z)?, scale(&accel, &z)?)
            } else {
                (zero.clone(), zero.clone())
            };
            let w_new = row_times(&add(&w, &spin)?, &block)?;
            let wd_new = row_times(&add(&add(&wd, &spin_d)?, &cross(&w, &spin)?)?, &block)?;
            let a_len = a_poly(mech, row)?;
            let d = d_poly(mech, row)?;
            let al = mech.sin_cos(Slot::Alpha(row))?;
            let r: Vec3 = [a_len, d.mul(&al.sin)?, d.mul(&al.cos)?];
            let mut a_new = add(
                &add(&row_times(&a, &block)?, &cross(&wd_new, &r)?)?,
                &cross(&w_new, &cross(&w_new, &r)?)?,
            )?;
            if !revolute {
                let u = joint_axis(mech, row)?;
                let two = Poly::constant(Rational::int(2));
                a_new = add(&a_new, &scale(&accel, &u)?)?;
                a_new = add(&a_new, &cross(&w_new, &scale(&two.mul(&rate)?, &u)?)?)?;
            }
            (w_new, wd_new, a_new, r)
        } else {
            let pstep = translation(mech, row)?;
            let w_rot = row_times(&w, &block)?;
            let (w_new, wd_new) = if revolute {
                (
                    add(&w_rot, &scale(&rate, &z)?)?,
                    add(
                        &add(
                            &row_times(&wd, &block)?,
                            &cross(&w_rot, &scale(&rate, &z)?)?,
                        )?,
                        &scale(&accel, &z)?,
                    )?,
                )
            } else {
                (w_rot, row_times(&wd, &block)?)
            };
            let mut a_new = row_times(
                &add(
                    &add(&a, &cross(&wd, &pstep)?)?,
                    &cross(&w, &cross(&w, &pstep)?)?,
                )?,
                &block,
            )?;
            if !revolute {
                let two = Poly::constant(Rational::int(2));
                a_new = add(&a_new, &cross(&w_new, &scale(&two.mul(&rate)?, &z)?)?)?;
                a_new = add(&a_new, &scale(&accel, &z)?)?;
            }
            (w_new, wd_new, a_new, pstep)
        };
        w = normal(w_new)?;
        wd = normal(wd_new)?;
        a = normal(a_new)?;
        let ac = add(
            &add(&a, &cross(&wd, &p.com)?)?,
            &cross(&w, &cross(&w, &p.com)?)?,
        )?;
        let force = scale(&p.mass, &ac)?;
        let moment = add(
            &mat_vec(&p.about_com, &wd)?,
            &cross(&w, &mat_vec(&p.about_com, &w)?)?,
        )?;
        budget.spend(terms(&force) + terms(&moment));
        budget.charge(row, 0)?;
        forces.push((force, moment));
        blocks.push(block);
        steps.push(step);
        params.push(p);
    }
    let mut f = zero.clone();
    let mut nm = zero.clone();
    let mut torque = vec![Poly::zero(); n];
    for i in (0..n).rev() {
        // The next link's force and moment brought into frame i.
        let (fr, nr) = if i + 1 < n {
            (mat_vec(&blocks[i + 1], &f)?, mat_vec(&blocks[i + 1], &nm)?)
        } else {
            (zero.clone(), zero.clone())
        };
        let (force, moment) = &forces[i];
        let c = &params[i].com;
        let f_new = add(force, &fr)?;
        let n_new = if standard {
            let r = &steps[i];
            add(
                &add(&add(moment, &nr)?, &cross(&add(r, c)?, force)?)?,
                &cross(r, &fr)?,
            )?
        } else {
            let lever = if i + 1 < n {
                steps[i + 1].clone()
            } else {
                zero.clone()
            };
            add(
                &add(&add(moment, &nr)?, &cross(c, force)?)?,
                &cross(&lever, &fr)?,
            )?
        };
        f = normal(f_new)?;
        nm = normal(n_new)?;
        budget.spend(terms(&f) + terms(&nm));
        budget.charge(i + 1, 0)?;
        let axis = if standard {
            joint_axis(mech, i + 1)?
        } else {
            z.clone()
        };
        let along = match mech.link(i + 1).joint {
            JointKind::Revolute => dot(&nm, &axis)?,
            JointKind::Prismatic => dot(&f, &axis)?,
        };
        // The drive train, joint by joint: Ia q̈ + F(q̇).
        let mut drive = super::drive::friction(mech, i + 1)?;
        if let Some(ia) = super::drive::rotor_inertia(mech, i + 1)? {
            drive = drive.add(&ia.mul(&Poly::atom(Atom::Accel(i as u32 + 1))?)?)?;
        }
        torque[i] = along.normal_form()?.add(&drive)?;
    }
    Ok(torque)
}
