//! The nested form of the equations of motion: the recursive Newton–Euler algorithm written
//! out as a straight-line program, every vector in its link's own frame, with zeros, ±1 and
//! rational constants folded while it is built and repeated lines computed once.
//!
//! Forward, standard DH (r_i = [a_i, d_i sα_i, d_i cα_i] is O_{i−1} → O_i in frame i,
//! u_i = [0, sα_i, cα_i] the joint axis z_{i−1} in frame i, R_i = Rz(θ_i) Rx(α_i)):
//! ω_i = R_iᵀ (ω_{i−1} + z Θ̇_i), ω̇_i = R_iᵀ (ω̇_{i−1} + z Θ̈_i + ω_{i−1} × z Θ̇_i),
//! a_i = R_iᵀ a_{i−1} + ω̇_i × r_i + ω_i × (ω_i × r_i) (+ d̈_i u_i + 2 ω_i × ḋ_i u_i), a_0 = −g.
//! Modified DH (Craig), with p_i = [a_{i−1}, −sα d_i, cα d_i] in frame i − 1:
//! ω_i = R_iᵀ ω_{i−1} + z Θ̇_i, a_i = R_iᵀ (a_{i−1} + ω̇_{i−1} × p_i + ω_{i−1} × (ω_{i−1} × p_i)).
//! Each link's wrench about its own origin, from its ten barycentric parameters (m, h = m c,
//! the inertia I about the origin): F_i = m a_i + ω̇_i × h + ω_i × (ω_i × h),
//! N_i = I ω̇_i + ω_i × I ω_i + h × a_i. Backward: f_i = F_i + R_{i+1} f_{i+1}; standard
//! n_i = N_i + R_{i+1} m_{i+1} with m_i = n_i + r_i × f_i (the moment about O_{i−1}) and
//! τ_i = m_i · u_i; modified n_i = N_i + R_{i+1} n_{i+1} + p_{i+1} × R_{i+1} f_{i+1}, τ_i = n_{i,z}.
//! A prismatic joint reads f instead of the moment.
//!
//! From the same recursion: G is τ at q̇ = q̈ = 0; column j of M is τ at q̈ = e_j with no
//! gravity (rows below j only, M being symmetric); Coriolis C_ij = Σ_k Γ_ijk q̇_k with the
//! Christoffel symbols read off the velocity terms, Γ_ijj = h_i(e_j) and
//! Γ_ijk = (h_i(e_j + e_k) − h_i(e_j) − h_i(e_k)) / 2.

// The loops run over the formulas' own subscripts (U_ij, I_jk), as the equations read.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use super::inertial::{Barycentric, a_poly, d_poly, gravity, inertial};
use super::regroup::grouped;
use super::{Budget, DeriveError};
use crate::algebra::{AlgebraError, Angle, Atom, Poly, Rational};
use crate::mechanism::{About, Convention, JointKind, Mechanism, Slot};

/// What a line reads: an atom of the model (a joint variable's sine, a rate, a parameter) or
/// an earlier line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Read {
    Atom(Atom),
    Line(usize),
}

/// A value while the program is built: a structural zero, a constant, or `coef · read`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Val {
    #[default]
    Zero,
    Const(Rational),
    Ref(Rational, Read),
}

/// One product of a line: `coef · a` or `coef · a · b`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Product {
    pub coef: Rational,
    pub a: Read,
    pub b: Option<Read>,
}

/// Which quantity a line computes (for naming it in code and text).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A parameter of the link computed from the file's (h = m c, the inertia about O_i).
    Parameter,
    /// ω_i.
    Omega,
    /// ω̇_i.
    OmegaDot,
    /// The acceleration of O_i (gravity included).
    Accel,
    /// The link's force F_i or the force f_i through its joint.
    Force,
    /// The link's moment N_i or the moment n_i through its joint.
    Moment,
    /// A joint's generalized force, or an entry of M, C, G.
    Output,
    /// A partial result inside one of the above.
    Temp,
}

/// `Σ products + constant`, for link `link`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Line {
    pub link: usize,
    pub quantity: Quantity,
    /// 0, 1, 2 for x, y, z of a vector.
    pub component: Option<u8>,
    pub sum: Vec<Product>,
    pub constant: Rational,
    /// The grouped inertial parameter the line computes and its link, if it is one (so that
    /// generated code can call it XX2 rather than a number; the line itself may have been
    /// built for an earlier link, as a part of that link's parameters).
    pub inertial: Option<(Inertial, usize)>,
}

/// A link's inertial parameter about its own origin, in Khalil's names: the inertia XX … ZZ,
/// the first moment MX, MY, MZ, the mass M.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inertial {
    XX,
    XY,
    XZ,
    YY,
    YZ,
    ZZ,
    MX,
    MY,
    MZ,
    M,
}

impl Inertial {
    /// The inertia tensor's entry (r, c), r ≤ c.
    const TENSOR: [[Inertial; 3]; 3] = [
        [Inertial::XX, Inertial::XY, Inertial::XZ],
        [Inertial::XY, Inertial::YY, Inertial::YZ],
        [Inertial::XZ, Inertial::YZ, Inertial::ZZ],
    ];
    const MOMENT: [Inertial; 3] = [Inertial::MX, Inertial::MY, Inertial::MZ];

    pub fn name(self) -> &'static str {
        match self {
            Inertial::XX => "XX",
            Inertial::XY => "XY",
            Inertial::XZ => "XZ",
            Inertial::YY => "YY",
            Inertial::YZ => "YZ",
            Inertial::ZZ => "ZZ",
            Inertial::MX => "MX",
            Inertial::MY => "MY",
            Inertial::MZ => "MZ",
            Inertial::M => "M",
        }
    }
}

/// One function of the dynamics: lines, then the returned values.
///
/// Invariants: line j reads only lines k < j; the first `setup` lines, and only they, read
/// no joint variable, rate or acceleration (the grouped parameters and other values fixed
/// for a robot, which generated code computes once). The fields are private and the builder
/// refers to a line only after pushing it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Program {
    lines: Vec<Line>,
    setup: usize,
    outputs: Vec<Val>,
    /// Rows and columns of the returned values (n × 1 for a vector).
    shape: (usize, usize),
}

/// The functions `codegen --dynamics` writes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Programs {
    /// τ(q, q̇, q̈), the drive train included.
    pub inverse_dynamics: Program,
    /// M(q), row-major, the rotor inertias on its diagonal.
    pub mass_matrix: Program,
    /// G(q).
    pub gravity: Program,
    /// C(q, q̇) from the Christoffel symbols, row-major.
    pub coriolis: Program,
    /// F(q̇), the drive train's friction (zeros without one).
    pub friction: Program,
}

/// Multiplications and additions (subtractions count as additions; ±1 and 0 are free).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cost {
    pub mul: u64,
    pub add: u64,
}

impl std::ops::AddAssign for Cost {
    fn add_assign(&mut self, o: Cost) {
        self.mul += o.mul;
        self.add += o.add;
    }
}

fn unit(c: Rational) -> bool {
    c == Rational::ONE || c == Rational::MINUS_ONE
}

fn line_cost(line: &Line) -> Cost {
    let mut c = Cost::default();
    for p in &line.sum {
        c.mul += u64::from(p.b.is_some()) + u64::from(!unit(p.coef.clone()));
    }
    c.add += line.sum.len().saturating_sub(1) as u64 + u64::from(!line.constant.is_zero());
    c
}

impl Program {
    pub fn lines(&self) -> &[Line] {
        &self.lines
    }

    /// The returned values, row-major.
    pub fn outputs(&self) -> &[Val] {
        &self.outputs
    }

    /// (rows, columns) of the returned values.
    pub fn shape(&self) -> (usize, usize) {
        self.shape
    }

    /// How many leading lines are fixed for a robot: they read no joint variable, rate or
    /// acceleration, only parameters, the sines and cosines of constant angles, and each
    /// other.
    pub fn setup(&self) -> usize {
        self.setup
    }

    /// The cost of the lines fixed for a robot ([`Program::setup`]), which generated code
    /// computes once.
    pub fn setup_cost(&self) -> Cost {
        let mut c = Cost::default();
        for line in &self.lines[..self.setup] {
            c += line_cost(line);
        }
        c
    }

    /// The cost of each link's lines run at every call (index 0 is link 1; the lines fixed
    /// for a robot are not counted), and of scaling the returned values, which counts for
    /// the last link.
    pub fn costs(&self, links: usize) -> Vec<Cost> {
        let mut out = vec![Cost::default(); links.max(1)];
        for line in &self.lines[self.setup..] {
            out[line.link.clamp(1, links.max(1)) - 1] += line_cost(line);
        }
        let last = out.len() - 1;
        for v in &self.outputs {
            if let Val::Ref(c, _) = v {
                out[last].mul += u64::from(!unit(c.clone()));
            }
        }
        out
    }

    /// How many products its lines hold.
    pub fn products(&self) -> usize {
        self.lines.iter().map(|l| l.sum.len()).sum()
    }

    /// The total cost.
    pub fn cost(&self, links: usize) -> Cost {
        let mut total = Cost::default();
        for c in self.costs(links) {
            total += c;
        }
        total
    }

    /// Every returned value expanded into a polynomial, for proving the program right.
    pub fn expand(&self) -> Result<Vec<Poly>, AlgebraError> {
        use std::borrow::Cow;
        let mut values: Vec<Poly> = Vec::with_capacity(self.lines.len());
        fn read(r: Read, values: &[Poly]) -> Result<Cow<'_, Poly>, AlgebraError> {
            match r {
                Read::Atom(a) => Ok(Cow::Owned(Poly::atom(a)?)),
                Read::Line(k) => Ok(Cow::Borrowed(&values[k])),
            }
        }
        let one = Poly::one();
        for line in &self.lines {
            let mut factors: Vec<(Cow<'_, Poly>, Cow<'_, Poly>)> =
                Vec::with_capacity(line.sum.len() + 1);
            for p in &line.sum {
                let x = read(p.a, &values)?;
                let y = match p.b {
                    Some(b) => read(b, &values)?,
                    None => Cow::Borrowed(&one),
                };
                // The coefficient scales the smaller factor.
                let (x, y) = if x.len() <= y.len() { (x, y) } else { (y, x) };
                let x = if p.coef == Rational::ONE {
                    x
                } else {
                    Cow::Owned(x.scale(p.coef.clone())?)
                };
                factors.push((x, y));
            }
            let constant = Poly::constant(line.constant.clone());
            if !line.constant.is_zero() {
                factors.push((Cow::Borrowed(&constant), Cow::Borrowed(&one)));
            }
            let pairs: Vec<(&Poly, &Poly)> = factors
                .iter()
                .map(|(x, y)| (x.as_ref(), y.as_ref()))
                .collect();
            let acc = Poly::sum_of_products(&pairs)?;
            drop(pairs);
            drop(factors);
            // sin² + cos² = 1 applied line by line keeps every expansion as small as the
            // function it is (the closed forms it is compared with are in normal form).
            values.push(acc.normal_form()?);
        }
        self.outputs
            .iter()
            .map(|v| match v {
                Val::Zero => Ok(Poly::zero()),
                Val::Const(c) => Ok(Poly::constant(c.clone())),
                Val::Ref(c, r) => read(*r, &values)?.scale(c.clone()),
            })
            .collect()
    }

    /// Every returned value at a point, `atom` giving the value of each atom.
    pub fn eval(&self, mut atom: impl FnMut(Atom) -> f64) -> Vec<f64> {
        let mut values: Vec<f64> = Vec::with_capacity(self.lines.len());
        let mut read = |r: Read, values: &[f64]| match r {
            Read::Atom(a) => atom(a),
            Read::Line(k) => values[k],
        };
        for line in &self.lines {
            let mut acc = line.constant.to_f64();
            for p in &line.sum {
                let mut term = read(p.a, &values);
                if let Some(b) = p.b {
                    term *= read(b, &values);
                }
                acc += p.coef.to_f64() * term;
            }
            values.push(acc);
        }
        self.outputs
            .iter()
            .map(|v| match v {
                Val::Zero => 0.0,
                Val::Const(c) => c.to_f64(),
                Val::Ref(c, r) => c.to_f64() * read(*r, &values),
            })
            .collect()
    }
}

/// Where a compiled product reads a value: nothing (a product of one factor), an atom's
/// value or an earlier line.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Src {
    One,
    Atom(u32),
    Line(u32),
}

/// A [`Program`] ready to run at many points: its coefficients as their nearest doubles and
/// its atoms numbered, so that a point is one slice of values and a run does no conversion.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    atoms: Vec<Atom>,
    /// Each line's constant and the end of its products.
    lines: Vec<(f64, usize)>,
    products: Vec<(f64, Src, Src)>,
    outputs: Vec<(f64, Src)>,
}

impl Program {
    /// The program with doubles for coefficients, for [`Compiled::eval`].
    pub fn compile(&self) -> Compiled {
        let mut index = BTreeMap::new();
        let mut atoms = Vec::new();
        let mut src = |r: Read| match r {
            Read::Line(k) => Src::Line(k as u32),
            Read::Atom(a) => Src::Atom(*index.entry(a).or_insert_with(|| {
                atoms.push(a);
                atoms.len() as u32 - 1
            })),
        };
        let mut products = Vec::new();
        let mut lines = Vec::with_capacity(self.lines.len());
        for line in &self.lines {
            for p in &line.sum {
                let b = p.b.map_or(Src::One, &mut src);
                products.push((p.coef.to_f64(), src(p.a), b));
            }
            lines.push((line.constant.to_f64(), products.len()));
        }
        let outputs = self
            .outputs
            .iter()
            .map(|v| match v {
                Val::Zero => (0.0, Src::One),
                Val::Const(c) => (c.to_f64(), Src::One),
                Val::Ref(c, r) => (c.to_f64(), src(*r)),
            })
            .collect();
        Compiled {
            atoms,
            lines,
            products,
            outputs,
        }
    }
}

impl Compiled {
    /// Its lines and products: the work of one run.
    pub fn len(&self) -> usize {
        self.lines.len() + self.products.len()
    }

    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// The atoms the program reads, in the order [`Compiled::eval`] takes their values.
    pub fn atoms(&self) -> &[Atom] {
        &self.atoms
    }

    /// Every returned value, row-major, with `values[k]` the value of `atoms()[k]`: the same
    /// numbers as [`Program::eval`] (the same operations in the same order).
    pub fn eval(&self, values: &[f64]) -> Vec<f64> {
        assert_eq!(values.len(), self.atoms.len(), "one value per atom");
        let mut lines: Vec<f64> = Vec::with_capacity(self.lines.len());
        let read = |s: Src, lines: &[f64]| match s {
            Src::One => 1.0,
            Src::Atom(k) => values[k as usize],
            Src::Line(k) => lines[k as usize],
        };
        let mut start = 0;
        for &(constant, end) in &self.lines {
            let mut acc = constant;
            for &(coef, a, b) in &self.products[start..end] {
                let mut term = read(a, &lines);
                if b != Src::One {
                    term *= read(b, &lines);
                }
                acc += coef * term;
            }
            lines.push(acc);
            start = end;
        }
        self.outputs
            .iter()
            .map(|&(c, s)| {
                if s == Src::One {
                    c
                } else {
                    c * read(s, &lines)
                }
            })
            .collect()
    }
}

/// A hash of a line's products and constant: lines with the same hash are compared whole.
fn key(products: &[Product], constant: Rational) -> u64 {
    use std::hash::{Hash, Hasher};
    // A fixed hasher, so that the program built never depends on a random seed (it would
    // not anyway: the hash only finds candidates, equality decides).
    let mut h = std::hash::DefaultHasher::new();
    for p in products {
        p.coef.hash(&mut h);
        p.a.hash(&mut h);
        p.b.hash(&mut h);
    }
    constant.hash(&mut h);
    h.finish()
}

struct Builder {
    lines: Vec<Line>,
    /// The lines of each hash (see [`key`]), for sharing equal lines.
    seen: std::collections::HashMap<u64, Vec<usize>>,
    /// Sums known to equal a value already built (by a hash as `seen`): each is that value,
    /// never a line of its own, so that every line reads one form of it.
    aliases: std::collections::HashMap<u64, Vec<(Vec<Product>, Rational, Val)>>,
    link: usize,
    budget: Budget,
}

/// A sum as [`Builder::shape`] folds it.
enum Shaped {
    Val(Val),
    Line {
        products: Vec<Product>,
        constant: Rational,
        scale: Rational,
        hash: u64,
    },
}

/// `k · v`.
fn scaled(k: Rational, v: Val) -> Result<Val, DeriveError> {
    Ok(match v {
        Val::Zero => Val::Zero,
        Val::Const(c) => Val::Const(mul(k, c)?),
        Val::Ref(c, r) => Val::Ref(mul(k, c)?, r),
    })
}

/// One item of a sum: `coef · x · y`.
type Item = (Rational, Val, Val);

const ONE: Val = Val::Const(Rational::ONE);

fn item(x: Val) -> Item {
    (Rational::ONE, x, ONE)
}

fn times(x: Val, y: Val) -> Item {
    (Rational::ONE, x, y)
}

fn minus(x: Val, y: Val) -> Item {
    (Rational::MINUS_ONE, x, y)
}

fn mul(a: Rational, b: Rational) -> Result<Rational, AlgebraError> {
    a.checked_mul(b).map_err(AlgebraError::from)
}

fn neg(a: Rational) -> Result<Rational, AlgebraError> {
    a.checked_neg().map_err(AlgebraError::from)
}

impl Builder {
    /// Σ coef·x·y, folded: zeros vanish, constants multiply out, equal products merge, and a
    /// sum of one unscaled read is that read. A new line is shared with an equal earlier one.
    fn sum(
        &mut self,
        quantity: Quantity,
        component: Option<u8>,
        items: &[Item],
    ) -> Result<Val, DeriveError> {
        let (products, constant, scale, hash) = match self.shape(items)? {
            Shaped::Val(v) => return Ok(v),
            Shaped::Line {
                products,
                constant,
                scale,
                hash,
            } => (products, constant, scale, hash),
        };
        if let Some(v) = self.aliases.get(&hash).and_then(|known| {
            known
                .iter()
                .find(|(p, c, _)| *p == products && *c == constant)
                .map(|(_, _, v)| v.clone())
        }) {
            return scaled(scale, v);
        }
        if let Some(&k) = self.seen.get(&hash).and_then(|ks| {
            ks.iter()
                .find(|&&k| self.lines[k].sum == products && self.lines[k].constant == constant)
        }) {
            return Ok(Val::Ref(scale, Read::Line(k)));
        }
        self.budget.charge(self.link, products.len())?;
        self.budget.spend(products.len());
        self.lines.push(Line {
            link: self.link,
            quantity,
            component,
            sum: products,
            constant,
            inertial: None,
        });
        self.seen
            .entry(hash)
            .or_default()
            .push(self.lines.len() - 1);
        Ok(Val::Ref(scale, Read::Line(self.lines.len() - 1)))
    }

    /// Records that a sum, as [`Builder::shape`] gave it, equals `value`: a later
    /// [`Builder::sum`] of the same items gives `value` (an equal line already built is left
    /// as it is). A sum that is no line (zero, a constant, one read) needs no record.
    fn alias(&mut self, shaped: Shaped, value: Val) -> Result<(), DeriveError> {
        if let Shaped::Line {
            products,
            constant,
            scale,
            hash,
        } = shaped
        {
            let value = scaled(
                Rational::ONE
                    .checked_div(scale)
                    .map_err(AlgebraError::from)?,
                value,
            )?;
            self.aliases
                .entry(hash)
                .or_default()
                .push((products, constant, value));
        }
        Ok(())
    }

    /// The folded form of Σ items: a value when it needs no line, else the line's products
    /// and constant, divided by `scale` (the line's value times `scale` is the sum).
    fn shape(&mut self, items: &[Item]) -> Result<Shaped, DeriveError> {
        let mut constant = Rational::ZERO;
        let mut products: Vec<Product> = Vec::with_capacity(items.len());
        for (k, x, y) in items {
            let (k, x, y) = (k.clone(), x.clone(), y.clone());
            let (coef, a, b) = match (x, y) {
                (Val::Zero, _) | (_, Val::Zero) => continue,
                (Val::Const(p), Val::Const(q)) => {
                    constant = constant
                        .checked_add(mul(k, mul(p, q)?)?)
                        .map_err(AlgebraError::from)?;
                    continue;
                }
                (Val::Const(p), Val::Ref(c, r)) | (Val::Ref(c, r), Val::Const(p)) => {
                    (mul(k, mul(p, c)?)?, r, None)
                }
                (Val::Ref(c, r), Val::Ref(d, s)) => (mul(k, mul(c, d)?)?, r.min(s), Some(r.max(s))),
            };
            match products.iter_mut().find(|p| p.a == a && p.b == b) {
                Some(p) => p.coef = p.coef.checked_add(coef).map_err(AlgebraError::from)?,
                None => products.push(Product { coef, a, b }),
            }
        }
        products.retain(|p| !p.coef.is_zero());
        let mut products = self.collect(products)?;
        products.sort_by_key(|p| (p.a, p.b));
        match products.as_slice() {
            [] if constant.is_zero() => return Ok(Shaped::Val(Val::Zero)),
            [] => return Ok(Shaped::Val(Val::Const(constant))),
            [p] if constant.is_zero() && p.b.is_none() => {
                return Ok(Shaped::Val(Val::Ref(p.coef.clone(), p.a)));
            }
            _ => {}
        }
        // The first coefficient moves to the reference when it divides every other one to ±1
        // (c·x + c·y is c·(x + y)); otherwise only its sign does.
        let first = products[0].coef.clone();
        let opposite = neg(first.clone())?;
        let common = products
            .iter()
            .all(|p| p.coef == first || p.coef == opposite)
            && (constant.is_zero() || constant == first || constant == opposite);
        let scale = if common {
            first
        } else if first.is_negative() {
            Rational::MINUS_ONE
        } else {
            Rational::ONE
        };
        if scale != Rational::ONE {
            for p in &mut products {
                p.coef = p.coef.checked_div(&scale).map_err(AlgebraError::from)?;
            }
            constant = constant.checked_div(&scale).map_err(AlgebraError::from)?;
        }
        let hash = key(&products, constant.clone());
        Ok(Shaped::Line {
            products,
            constant,
            scale,
            hash,
        })
    }

    /// Collects common factors, each saving multiplications: a read in several products
    /// (a·x + a·y = a·(x + y)), then a coefficient other than ±1 in several
    /// (c·x + c·y·z = c·(x + y·z)). The inner sums become lines of their own.
    fn collect(&mut self, mut products: Vec<Product>) -> Result<Vec<Product>, DeriveError> {
        loop {
            // The read found in the most two-factor products, the smallest on a tie.
            let mut counts: BTreeMap<Read, usize> = BTreeMap::new();
            for p in &products {
                if let Some(b) = p.b {
                    *counts.entry(p.a).or_default() += 1;
                    if b != p.a {
                        *counts.entry(b).or_default() += 1;
                    }
                }
            }
            let best = counts
                .iter()
                .filter(|(_, n)| **n >= 2)
                .max_by(|(r, n), (s, m)| n.cmp(m).then(s.cmp(r)))
                .map(|(r, _)| *r);
            if let Some(r) = best {
                let (with_r, rest): (Vec<Product>, Vec<Product>) = products
                    .into_iter()
                    .partition(|p| p.b.is_some() && (p.a == r || p.b == Some(r)));
                let inner: Vec<Item> = with_r
                    .iter()
                    .map(|p| {
                        let other = if p.a == r { p.b.unwrap_or(p.a) } else { p.a };
                        (p.coef.clone(), Val::Ref(Rational::ONE, other), ONE)
                    })
                    .collect();
                let inner = self.sum(Quantity::Temp, None, &inner)?;
                products = rest;
                self.push_product(
                    &mut products,
                    Rational::ONE,
                    Val::Ref(Rational::ONE, r),
                    inner,
                )?;
                continue;
            }
            // The coefficient (up to sign) found most often, other than ±1.
            let mut coefs: Vec<(Rational, usize)> = Vec::new();
            for p in &products {
                let c = p.coef.abs().map_err(AlgebraError::from)?;
                if c == Rational::ONE {
                    continue;
                }
                match coefs.iter_mut().find(|(d, _)| *d == c) {
                    Some(e) => e.1 += 1,
                    None => coefs.push((c, 1)),
                }
            }
            let Some((c, _)) = coefs
                .iter()
                .filter(|(_, n)| *n >= 2)
                .max_by_key(|(_, n)| *n)
                .cloned()
            else {
                return Ok(products);
            };
            let (with_c, rest): (Vec<Product>, Vec<Product>) = products
                .into_iter()
                .partition(|p| p.coef == c || p.coef == neg(c.clone()).unwrap_or(c.clone()));
            let inner: Vec<Item> = with_c
                .iter()
                .map(|p| {
                    let sign = if p.coef.is_negative() {
                        Rational::MINUS_ONE
                    } else {
                        Rational::ONE
                    };
                    let b = p.b.map_or(ONE, |b| Val::Ref(Rational::ONE, b));
                    (sign, Val::Ref(Rational::ONE, p.a), b)
                })
                .collect();
            let inner = self.sum(Quantity::Temp, None, &inner)?;
            products = rest;
            self.push_product(&mut products, c, inner, ONE)?;
        }
    }

    /// Adds `coef · x · y` (x and y references or constants) to `products`.
    fn push_product(
        &mut self,
        products: &mut Vec<Product>,
        coef: Rational,
        x: Val,
        y: Val,
    ) -> Result<(), DeriveError> {
        let (coef, a, b) = match (x, y) {
            (Val::Zero, _) | (_, Val::Zero) => return Ok(()),
            (Val::Ref(c, r), Val::Ref(d, s)) => (mul(coef, mul(c, d)?)?, r.min(s), Some(r.max(s))),
            (Val::Ref(c, r), Val::Const(k)) | (Val::Const(k), Val::Ref(c, r)) => {
                (mul(coef, mul(c, k)?)?, r, None)
            }
            (Val::Const(_), Val::Const(_)) => {
                unreachable!("an inner sum of products is never constant")
            }
        };
        match products.iter_mut().find(|p| p.a == a && p.b == b) {
            Some(p) => p.coef = p.coef.checked_add(coef).map_err(AlgebraError::from)?,
            None => products.push(Product { coef, a, b }),
        }
        products.retain(|p| !p.coef.is_zero());
        Ok(())
    }

    /// A polynomial of the model as a value: a constant, an atom, or lines for its monomials.
    fn poly(&mut self, p: &Poly) -> Result<Val, DeriveError> {
        let mut items: Vec<Item> = Vec::with_capacity(p.len());
        for t in p.terms() {
            let mut factors: Vec<Atom> = Vec::new();
            for (atom, pow) in t.factors() {
                factors.extend(std::iter::repeat_n(atom, pow as usize));
            }
            let mut value = ONE;
            let mut rest = factors.as_slice();
            while let [first, tail @ ..] = rest {
                let atom = Val::Ref(Rational::ONE, Read::Atom(*first));
                value = if value == ONE {
                    atom
                } else {
                    self.sum(Quantity::Parameter, None, &[times(value, atom)])?
                };
                rest = tail;
            }
            items.push((t.coef(), value, ONE));
        }
        self.sum(Quantity::Parameter, None, &items)
    }

    /// `p` as [`Builder::poly`] gives it, its line named as inertial parameter `what` when
    /// it is a line of its own that no other name has claimed.
    fn inertial(&mut self, p: &Poly, what: Inertial) -> Result<Val, DeriveError> {
        let v = self.poly(p)?;
        if let Val::Ref(c, Read::Line(k)) = &v
            && *c == Rational::ONE
            && self.lines[*k].inertial.is_none()
        {
            self.lines[*k].inertial = Some((what, self.link));
        }
        Ok(v)
    }

    fn vector(&mut self, q: Quantity, items: [Vec<Item>; 3]) -> Result<V3, DeriveError> {
        let [x, y, z] = items;
        Ok([
            self.sum(q, Some(0), &x)?,
            self.sum(q, Some(1), &y)?,
            self.sum(q, Some(2), &z)?,
        ])
    }
}

type V3 = [Val; 3];

/// The two products of component `k` of a × b.
fn cross(a: &V3, b: &V3, k: usize) -> [Item; 2] {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    [
        times(a[i].clone(), b[j].clone()),
        minus(a[j].clone(), b[i].clone()),
    ]
}

/// Items of `x` plus further items, for component `k`.
fn with(x: &V3, k: usize, more: &[Item]) -> Vec<Item> {
    let mut v = vec![item(x[k].clone())];
    v.extend_from_slice(more);
    v
}

/// One link's constants as values.
struct LinkData {
    revolute: bool,
    st: Val,
    ct: Val,
    sa: Val,
    ca: Val,
    /// Standard: r_i in frame i. Modified: p_i in frame i − 1.
    step: V3,
    /// The joint axis in frame i: standard u_i, modified z.
    axis: V3,
    mass: Val,
    /// Where the inertia is taken about: the centre of mass c (the file's tensors, the
    /// usual case), or O_i with the first moment h = m c (a file whose tensors are about
    /// the origin). Both cost the same in the recursion; neither needs the other computed.
    about: Point,
    /// The inertia about that point, symmetric.
    inertia: [V3; 3],
    /// I_jj − I_ii for the component k = (i + 2) mod 3 of ω × I ω.
    spread: V3,
}

#[derive(Clone)]
enum Point {
    CentreOfMass(V3),
    Origin(V3),
}

/// The mechanism's constants, built once per function.
struct Model {
    standard: bool,
    links: Vec<LinkData>,
    gravity: V3,
}

fn model(mech: &Mechanism, b: &mut Builder) -> Result<Model, DeriveError> {
    let n = mech.len();
    let standard = mech.convention() == Convention::Standard;
    let mut links = Vec::with_capacity(n);
    let grouped = grouped_numeric_kinematics(mech);
    for row in 1..=n {
        b.link = row;
        let t = mech.sin_cos(Slot::Theta(row))?;
        let al = mech.sin_cos(Slot::Alpha(row))?;
        let (st, ct, sa, ca) = (
            b.poly(&t.sin)?,
            b.poly(&t.cos)?,
            b.poly(&al.sin)?,
            b.poly(&al.cos)?,
        );
        let a = b.poly(&a_poly(mech, row)?)?;
        let d = b.poly(&d_poly(mech, row)?)?;
        let step = if standard {
            [
                a,
                b.sum(Quantity::Parameter, None, &[times(d.clone(), sa.clone())])?,
                b.sum(Quantity::Parameter, None, &[times(d, ca.clone())])?,
            ]
        } else {
            [
                a,
                b.sum(Quantity::Parameter, None, &[minus(d.clone(), sa.clone())])?,
                b.sum(Quantity::Parameter, None, &[times(d, ca.clone())])?,
            ]
        };
        let axis = if standard {
            [Val::Zero, sa.clone(), ca.clone()]
        } else {
            [Val::Zero, Val::Zero, ONE]
        };
        let p = inertial(mech, row)?;
        let (mass, (about, tensor)) = if let Some(g) = &grouped {
            let g = &g[row - 1];
            let h = &g.first_moment;
            let moment = |b: &mut Builder, k: usize| b.inertial(&h[k], Inertial::MOMENT[k]);
            (
                b.inertial(&g.mass, Inertial::M)?,
                (
                    Point::Origin([moment(b, 0)?, moment(b, 1)?, moment(b, 2)?]),
                    &g.about_origin,
                ),
            )
        } else {
            (
                b.poly(&p.mass)?,
                match mech.inertia_about() {
                    About::CentreOfMass => (
                        Point::CentreOfMass([
                            b.poly(&p.com[0])?,
                            b.poly(&p.com[1])?,
                            b.poly(&p.com[2])?,
                        ]),
                        &p.about_com,
                    ),
                    About::Origin => (
                        Point::Origin([
                            b.poly(&p.first_moment[0])?,
                            b.poly(&p.first_moment[1])?,
                            b.poly(&p.first_moment[2])?,
                        ]),
                        &p.about_origin,
                    ),
                },
            )
        };
        let mut inertia: [[Val; 3]; 3] = Default::default();
        for r in 0..3 {
            for c in r..3 {
                let v = b.inertial(&tensor[r][c], Inertial::TENSOR[r][c])?;
                inertia[r][c] = v.clone();
                inertia[c][r] = v;
            }
        }
        let mut spread: [Val; 3] = Default::default();
        for (k, slot) in spread.iter_mut().enumerate() {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            *slot = b.sum(
                Quantity::Parameter,
                None,
                &[
                    item(inertia[j][j].clone()),
                    (Rational::MINUS_ONE, inertia[i][i].clone(), ONE),
                ],
            )?;
        }
        links.push(LinkData {
            revolute: mech.link(row).joint == JointKind::Revolute,
            st,
            ct,
            sa,
            ca,
            step,
            axis,
            mass,
            about,
            inertia,
            spread,
        });
    }
    b.link = 1;
    let g = gravity(mech)?;
    let gravity = [b.poly(&g[0])?, b.poly(&g[1])?, b.poly(&g[2])?];
    Ok(Model {
        standard,
        links,
        gravity,
    })
}

/// The longest chain whose symbolic inertial parameters are grouped: a link's grouped mass
/// and first moments sum those of every link after it, so their terms grow as the square of
/// the length (a few hundred thousand at 64 links).
const GROUPED_SYMBOLIC_LINKS: usize = 64;

/// The grouped parameters ([`grouped`]) when the kinematics is numeric (lengths, twists and
/// prismatic joints' angles): the program then reads fewer parameters and computes the same
/// τ. Each grouped parameter is then a linear combination of the file's (with symbolic
/// inertial data, lines that depend on no joint and `codegen` computes once per robot). With
/// symbolic lengths or twists they would grow with every link they pass (products of the
/// lengths and of sin/cos of the twists), and the file's parameters are read as they are.
fn grouped_numeric_kinematics(mech: &Mechanism) -> Option<Vec<Barycentric>> {
    // Checked first, so that `grouped` never builds the growing polynomials.
    let number = |p: &Poly| p.as_constant().is_some();
    if mech.len() > GROUPED_SYMBOLIC_LINKS {
        let numeric = (1..=mech.len()).all(|row| {
            inertial(mech, row).is_ok_and(|p| p.barycentric().values().iter().all(number))
        });
        if !numeric {
            return None;
        }
    }
    for row in 1..=mech.len() {
        let revolute = mech.link(row).joint == JointKind::Revolute;
        let al = mech.sin_cos(Slot::Alpha(row)).ok()?;
        let th = mech.sin_cos(Slot::Theta(row)).ok()?;
        let numeric = number(&a_poly(mech, row).ok()?)
            && (!revolute || number(&d_poly(mech, row).ok()?))
            && number(&al.sin)
            && number(&al.cos)
            && (revolute || (number(&th.sin) && number(&th.cos)));
        if !numeric {
            return None;
        }
    }
    grouped(mech).ok()
}

/// Rz(θ)ᵀ x.
fn rz_t(b: &mut Builder, l: &LinkData, x: &V3, q: Quantity, last: bool) -> Result<V3, DeriveError> {
    // The first of the two stages is named after the quantity too, without a component.
    let c = |k: u8| if last { Some(k) } else { None };
    Ok([
        b.sum(
            q,
            c(0),
            &[
                times(l.ct.clone(), x[0].clone()),
                times(l.st.clone(), x[1].clone()),
            ],
        )?,
        b.sum(
            q,
            c(1),
            &[
                minus(l.st.clone(), x[0].clone()),
                times(l.ct.clone(), x[1].clone()),
            ],
        )?,
        x[2].clone(),
    ])
}

/// Rx(α)ᵀ x.
fn rx_t(b: &mut Builder, l: &LinkData, x: &V3, q: Quantity, last: bool) -> Result<V3, DeriveError> {
    let c = |k: u8| if last { Some(k) } else { None };
    Ok([
        x[0].clone(),
        b.sum(
            q,
            c(1),
            &[
                times(l.ca.clone(), x[1].clone()),
                times(l.sa.clone(), x[2].clone()),
            ],
        )?,
        b.sum(
            q,
            c(2),
            &[
                minus(l.sa.clone(), x[1].clone()),
                times(l.ca.clone(), x[2].clone()),
            ],
        )?,
    ])
}

/// Rz(θ) x.
fn rz(b: &mut Builder, l: &LinkData, x: &V3, q: Quantity) -> Result<V3, DeriveError> {
    Ok([
        b.sum(
            q,
            None,
            &[
                times(l.ct.clone(), x[0].clone()),
                minus(l.st.clone(), x[1].clone()),
            ],
        )?,
        b.sum(
            q,
            None,
            &[
                times(l.st.clone(), x[0].clone()),
                times(l.ct.clone(), x[1].clone()),
            ],
        )?,
        x[2].clone(),
    ])
}

/// Rx(α) x.
fn rx(b: &mut Builder, l: &LinkData, x: &V3, q: Quantity) -> Result<V3, DeriveError> {
    Ok([
        x[0].clone(),
        b.sum(
            q,
            None,
            &[
                times(l.ca.clone(), x[1].clone()),
                minus(l.sa.clone(), x[2].clone()),
            ],
        )?,
        b.sum(
            q,
            None,
            &[
                times(l.sa.clone(), x[1].clone()),
                times(l.ca.clone(), x[2].clone()),
            ],
        )?,
    ])
}

/// R_iᵀ x, from frame i − 1 into frame i.
fn rot_t(b: &mut Builder, m: &Model, l: &LinkData, x: &V3, q: Quantity) -> Result<V3, DeriveError> {
    if m.standard {
        let y = rz_t(b, l, x, q, false)?;
        rx_t(b, l, &y, q, true)
    } else {
        let y = rx_t(b, l, x, q, false)?;
        rz_t(b, l, &y, q, true)
    }
}

/// R_i x, from frame i into frame i − 1; its lines are named after `q`.
fn rot(b: &mut Builder, m: &Model, l: &LinkData, x: &V3, q: Quantity) -> Result<V3, DeriveError> {
    if m.standard {
        let y = rx(b, l, x, q)?;
        rz(b, l, &y, q)
    } else {
        let y = rz(b, l, x, q)?;
        rx(b, l, &y, q)
    }
}

/// A link's ω and ω̇ with the products ω_a ω_b and U = ω̇˜ + ω˜ω˜ (so that
/// ω̇ × x + ω × (ω × x) = U x), computed once and read by its acceleration, its force and
/// ω × I ω.
struct Motion {
    /// ω_a ω_b, symmetric.
    products: [V3; 3],
    /// ω_i² + ω_j² for (i, j) = (k + 1, k + 2): U_kk = −sums[k].
    sums: V3,
    u: [V3; 3],
}

/// Which of a link's [`Motion::sums`] its predecessor's gives for free, when the twist is a
/// quarter turn: (the sum `k` of this link, the sum of the previous link it equals).
///
/// A rotation about z keeps ω_x² + ω_y², and a joint rate adds only to ω_z; a twist of 0 or
/// π keeps that pair of axes, one of ±π/2 turns y into ∓z. Standard DH, ω_i = R_xᵀ R_zᵀ
/// (ω_{i−1} + z Θ̇_i): link i's x, y (twist 0, π) or x, z (±π/2) sum is link i − 1's x, y.
/// Modified DH, ω_i = R_zᵀ R_xᵀ ω_{i−1} + z Θ̇_i: link i's x, y sum is link i − 1's x, y
/// (0, π) or x, z (±π/2). For the symbolic PUMA 560's τ this turns one addition into a
/// multiplication (Θ̇₁², link 1 turning about its own axis only) and shares another.
fn inherited_sum(standard: bool, l: &LinkData) -> Option<(usize, usize)> {
    // Only a quarter turn makes sin α or cos α a structural zero (and the other ±1).
    let turned = match (l.sa.clone(), l.ca.clone()) {
        (Val::Zero, _) => false,
        (_, Val::Zero) => true,
        _ => return None,
    };
    let pair = if turned { 1 } else { 2 };
    Some(if standard { (pair, 2) } else { (2, pair) })
}

impl Motion {
    fn rest() -> Motion {
        Motion {
            products: Default::default(),
            sums: Default::default(),
            u: Default::default(),
        }
    }

    /// The motion of ω and ω̇; `inherited` is a sum known from the previous link (its
    /// index `k` in [`Motion::sums`] and its value), taken instead of forming it again.
    fn of(
        b: &mut Builder,
        w: V3,
        wd: V3,
        inherited: Option<(usize, Val)>,
    ) -> Result<Motion, DeriveError> {
        let mut products: [[Val; 3]; 3] = Default::default();
        for r in 0..3 {
            for c in r..3 {
                let v = b.sum(Quantity::Temp, None, &[times(w[r].clone(), w[c].clone())])?;
                products[r][c] = v.clone();
                products[c][r] = v;
            }
        }
        let mut sums: [Val; 3] = Default::default();
        for (k, sum) in sums.iter_mut().enumerate() {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let items = [item(products[i][i].clone()), item(products[j][j].clone())];
            *sum = match &inherited {
                Some((at, value)) if *at == k => match b.shape(&items)? {
                    // Only a sum that would cost an addition is replaced. A constant (the
                    // Coriolis runs' unit rates) is no line to read instead.
                    shaped @ Shaped::Line { .. } => {
                        if let Val::Ref(..) = value {
                            b.alias(shaped, value.clone())?;
                        }
                        value.clone()
                    }
                    Shaped::Val(v) => v,
                },
                _ => b.sum(Quantity::Temp, None, &items)?,
            };
        }
        let mut u: [[Val; 3]; 3] = Default::default();
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            // U_kk = −(ω_i² + ω_j²); U_ij = ω_i ω_j − ω̇_k, U_ji = ω_i ω_j + ω̇_k.
            u[k][k] = b.sum(
                Quantity::Temp,
                None,
                &[(Rational::MINUS_ONE, sums[k].clone(), ONE)],
            )?;
            u[i][j] = b.sum(
                Quantity::Temp,
                None,
                &[
                    item(products[i][j].clone()),
                    (Rational::MINUS_ONE, wd[k].clone(), ONE),
                ],
            )?;
            u[j][i] = b.sum(
                Quantity::Temp,
                None,
                &[item(products[i][j].clone()), item(wd[k].clone())],
            )?;
        }
        Ok(Motion { products, sums, u })
    }

    /// The items of component `k` of U x.
    fn u_times(&self, x: &V3, k: usize) -> Vec<Item> {
        (0..3)
            .map(|j| times(self.u[k][j].clone(), x[j].clone()))
            .collect()
    }

    /// The items of component k of ω × I ω from the products:
    /// I_jk P_ik − I_ik P_jk + (I_jj − I_ii) P_ij + I_ij (P_ii − P_jj), (i, j) = (k + 1, k + 2).
    fn w_iw(&self, b: &mut Builder, l: &LinkData, k: usize) -> Result<Vec<Item>, DeriveError> {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let p = &self.products;
        let mut v = vec![
            times(l.inertia[j][k].clone(), p[i][k].clone()),
            minus(l.inertia[i][k].clone(), p[j][k].clone()),
            times(l.spread[k].clone(), p[i][j].clone()),
        ];
        // I_ij (P_ii − P_jj), the difference formed first when I_ij is not a number.
        match &l.inertia[i][j] {
            Val::Zero => {}
            Val::Const(_) => {
                v.push(times(l.inertia[i][j].clone(), p[i][i].clone()));
                v.push(minus(l.inertia[i][j].clone(), p[j][j].clone()));
            }
            iij => {
                let diff = b.sum(
                    Quantity::Temp,
                    None,
                    &[
                        item(p[i][i].clone()),
                        (Rational::MINUS_ONE, p[j][j].clone(), ONE),
                    ],
                )?;
                v.push(times(iij.clone(), diff));
            }
        }
        Ok(v)
    }
}

/// What one run of the recursion is given.
struct Run<'a> {
    qd: &'a [Val],
    qdd: &'a [Val],
    gravity: bool,
    /// The lowest row whose τ is wanted (rows below it are not run backward).
    lowest: usize,
}

/// τ of rows `run.lowest..=n` (index 0 is row `lowest`).
fn recursion(b: &mut Builder, m: &Model, run: &Run<'_>) -> Result<Vec<Val>, DeriveError> {
    let n = m.links.len();
    let zero: [Val; 3] = Default::default();
    let mut w = zero.clone();
    let mut wd = zero.clone();
    let mut a = if run.gravity {
        let mut a0 = zero.clone();
        for k in 0..3 {
            a0[k] = b.sum(
                Quantity::Accel,
                Some(k as u8),
                &[(Rational::MINUS_ONE, m.gravity[k].clone(), ONE)],
            )?;
        }
        a0
    } else {
        zero.clone()
    };
    let mut wrenches: Vec<(V3, V3)> = Vec::with_capacity(n);
    // The base does not move: its U is zero.
    let mut motion = Motion::rest();
    for (i, l) in m.links.iter().enumerate() {
        b.link = i + 1;
        let (qd, qdd) = (run.qd[i].clone(), run.qdd[i].clone());
        let (w_new, wd_new, a_new);
        if m.standard {
            if l.revolute {
                let v = [
                    w[0].clone(),
                    w[1].clone(),
                    b.sum(
                        Quantity::Omega,
                        None,
                        &[item(w[2].clone()), item(qd.clone())],
                    )?,
                ];
                w_new = rot_t(b, m, l, &v, Quantity::Omega)?;
                let vd = [
                    b.sum(
                        Quantity::OmegaDot,
                        None,
                        &[item(wd[0].clone()), times(w[1].clone(), qd.clone())],
                    )?,
                    b.sum(
                        Quantity::OmegaDot,
                        None,
                        &[item(wd[1].clone()), minus(w[0].clone(), qd.clone())],
                    )?,
                    b.sum(
                        Quantity::OmegaDot,
                        None,
                        &[item(wd[2].clone()), item(qdd.clone())],
                    )?,
                ];
                wd_new = rot_t(b, m, l, &vd, Quantity::OmegaDot)?;
            } else {
                w_new = rot_t(b, m, l, &w, Quantity::Omega)?;
                wd_new = rot_t(b, m, l, &wd, Quantity::OmegaDot)?;
            }
            let ra = rot_t(b, m, l, &a, Quantity::Accel)?;
            let r = &l.step;
            let inherited = inherited_sum(true, l).map(|(k, from)| (k, motion.sums[from].clone()));
            motion = Motion::of(b, w_new.clone(), wd_new.clone(), inherited)?;
            let mut extra: [Vec<Item>; 3] = Default::default();
            if !l.revolute {
                // d̈ u + 2 ω × ḋ u.
                let e: V3 = [
                    Val::Zero,
                    b.sum(
                        Quantity::Temp,
                        None,
                        &[times(qd.clone(), l.axis[1].clone())],
                    )?,
                    b.sum(Quantity::Temp, None, &[times(qd, l.axis[2].clone())])?,
                ];
                for (k, x) in extra.iter_mut().enumerate() {
                    x.push(times(qdd.clone(), l.axis[k].clone()));
                    let [p, q] = cross(&w_new, &e, k);
                    x.push((Rational::int(2), p.1, p.2));
                    x.push((Rational::int(-2), q.1, q.2));
                }
            }
            a_new = b.vector(
                Quantity::Accel,
                [0, 1, 2].map(|k| {
                    let mut v = with(&ra, k, &motion.u_times(r, k));
                    v.extend(extra[k].iter().cloned());
                    v
                }),
            )?;
        } else {
            let p = &l.step;
            // The previous link's U carries its origin's acceleration to this one's.
            let before = b.vector(
                Quantity::Accel,
                [0, 1, 2].map(|k| with(&a, k, &motion.u_times(p, k))),
            )?;
            let rotated = rot_t(b, m, l, &before, Quantity::Accel)?;
            if l.revolute {
                let w_rot = rot_t(b, m, l, &w, Quantity::Omega)?;
                w_new = [
                    w_rot[0].clone(),
                    w_rot[1].clone(),
                    b.sum(
                        Quantity::Omega,
                        Some(2),
                        &[item(w_rot[2].clone()), item(qd.clone())],
                    )?,
                ];
                let wd_rot = rot_t(b, m, l, &wd, Quantity::OmegaDot)?;
                wd_new = b.vector(
                    Quantity::OmegaDot,
                    [
                        vec![item(wd_rot[0].clone()), times(w_rot[1].clone(), qd.clone())],
                        vec![item(wd_rot[1].clone()), minus(w_rot[0].clone(), qd)],
                        vec![item(wd_rot[2].clone()), item(qdd)],
                    ],
                )?;
                a_new = rotated;
            } else {
                w_new = rot_t(b, m, l, &w, Quantity::Omega)?;
                wd_new = rot_t(b, m, l, &wd, Quantity::OmegaDot)?;
                // + 2 ω × ḋ z + d̈ z.
                a_new = b.vector(
                    Quantity::Accel,
                    [
                        vec![
                            item(rotated[0].clone()),
                            (Rational::int(2), w_new[1].clone(), qd.clone()),
                        ],
                        vec![
                            item(rotated[1].clone()),
                            (Rational::int(-2), w_new[0].clone(), qd),
                        ],
                        vec![item(rotated[2].clone()), item(qdd)],
                    ],
                )?;
            }
        }
        w = w_new;
        wd = wd_new;
        a = a_new;
        if !m.standard {
            let inherited = inherited_sum(false, l).map(|(k, from)| (k, motion.sums[from].clone()));
            motion = Motion::of(b, w.clone(), wd.clone(), inherited)?;
        }
        // The link's wrench about O_i.
        let spin = [
            motion.w_iw(b, l, 0)?,
            motion.w_iw(b, l, 1)?,
            motion.w_iw(b, l, 2)?,
        ];
        let (force, moment) = match &l.about {
            Point::CentreOfMass(c) => {
                // F = m (a + U c), N = I_c ω̇ + ω × I_c ω + c × F.
                let ac = b.vector(
                    Quantity::Temp,
                    [0, 1, 2].map(|k| with(&a, k, &motion.u_times(c, k))),
                )?;
                let force = b.vector(
                    Quantity::Force,
                    [0, 1, 2].map(|k| vec![times(l.mass.clone(), ac[k].clone())]),
                )?;
                let moment = b.vector(
                    Quantity::Moment,
                    [0, 1, 2].map(|k| {
                        let mut v: Vec<Item> = (0..3)
                            .map(|j| times(l.inertia[k][j].clone(), wd[j].clone()))
                            .collect();
                        v.extend(spin[k].iter().cloned());
                        v.extend(cross(c, &force, k));
                        v
                    }),
                )?;
                (force, moment)
            }
            Point::Origin(h) => {
                // F = m a + U h, N = I_o ω̇ + ω × I_o ω + h × a.
                let force = b.vector(
                    Quantity::Force,
                    [0, 1, 2].map(|k| {
                        let mut v = vec![times(l.mass.clone(), a[k].clone())];
                        v.extend(motion.u_times(h, k));
                        v
                    }),
                )?;
                let moment = b.vector(
                    Quantity::Moment,
                    [0, 1, 2].map(|k| {
                        let mut v: Vec<Item> = (0..3)
                            .map(|j| times(l.inertia[k][j].clone(), wd[j].clone()))
                            .collect();
                        v.extend(spin[k].iter().cloned());
                        v.extend(cross(h, &a, k));
                        v
                    }),
                )?;
                (force, moment)
            }
        };
        wrenches.push((force, moment));
    }
    // Backward, from the tip to row `lowest`.
    let mut f = zero.clone();
    let mut nm = zero.clone();
    let mut torque = vec![Val::Zero; n + 1 - run.lowest];
    for i in (run.lowest - 1..n).rev() {
        b.link = i + 1;
        let l = &m.links[i];
        let (force, moment) = &wrenches[i];
        let (fr, nr, lever) = if i + 1 < n {
            let next = &m.links[i + 1];
            (
                rot(b, m, next, &f, Quantity::Force)?,
                rot(b, m, next, &nm, Quantity::Moment)?,
                next.step.clone(),
            )
        } else {
            (zero.clone(), zero.clone(), zero.clone())
        };
        f = b.vector(
            Quantity::Force,
            [0, 1, 2].map(|k| vec![item(force[k].clone()), item(fr[k].clone())]),
        )?;
        nm = if m.standard {
            b.vector(
                Quantity::Moment,
                [0, 1, 2].map(|k| vec![item(moment[k].clone()), item(nr[k].clone())]),
            )?
        } else {
            b.vector(
                Quantity::Moment,
                [0, 1, 2].map(|k| {
                    let mut v = vec![item(moment[k].clone()), item(nr[k].clone())];
                    v.extend(cross(&lever, &fr, k));
                    v
                }),
            )?
        };
        if m.standard && (l.revolute || i + 1 > run.lowest) {
            // The moment about O_{i−1}, which the joint and the link before read.
            nm = b.vector(
                Quantity::Moment,
                [0, 1, 2].map(|k| with(&nm, k, &cross(&l.step, &f, k))),
            )?;
        }
        let along = if l.revolute { &nm } else { &f };
        torque[i + 1 - run.lowest] = b.sum(
            Quantity::Output,
            None,
            &(0..3)
                .map(|k| times(along[k].clone(), l.axis[k].clone()))
                .collect::<Vec<_>>(),
        )?;
    }
    Ok(torque)
}

fn atom(a: Atom) -> Val {
    Val::Ref(Rational::ONE, Read::Atom(a))
}

/// The program of `outputs`: only the lines they read, directly or not (the last link's
/// moments about x and y, say, are never read by τ), renumbered in order with the lines
/// fixed for a robot first. A line is fixed when it reads only atoms for which `per_call` is
/// false and fixed lines.
fn finish(
    b: Builder,
    mut outputs: Vec<Val>,
    shape: (usize, usize),
    per_call: &dyn Fn(Atom) -> bool,
) -> Program {
    let mut used = vec![false; b.lines.len()];
    let mark = |v: &Val, used: &mut Vec<bool>| {
        if let Val::Ref(_, Read::Line(k)) = v {
            used[*k] = true;
        }
    };
    for v in &outputs {
        mark(v, &mut used);
    }
    for k in (0..b.lines.len()).rev() {
        if !used[k] {
            continue;
        }
        for p in &b.lines[k].sum {
            for r in std::iter::once(p.a).chain(p.b) {
                if let Read::Line(j) = r {
                    used[j] = true;
                }
            }
        }
    }
    let mut fixed = vec![false; b.lines.len()];
    for k in 0..b.lines.len() {
        fixed[k] = b.lines[k].sum.iter().all(|p| {
            std::iter::once(p.a).chain(p.b).all(|r| match r {
                Read::Atom(a) => !per_call(a),
                Read::Line(j) => fixed[j],
            })
        });
    }
    let mut index = vec![usize::MAX; b.lines.len()];
    let mut lines = Vec::with_capacity(used.iter().filter(|u| **u).count());
    let renumber = |r: Read, index: &[usize]| match r {
        Read::Line(k) => Read::Line(index[k]),
        atom => atom,
    };
    // Fixed lines read only fixed lines, so moving them first keeps every read backward.
    let mut slots: Vec<Option<Line>> = b.lines.into_iter().map(Some).collect();
    for pass_fixed in [true, false] {
        for k in 0..slots.len() {
            if !used[k] || fixed[k] != pass_fixed {
                continue;
            }
            let Some(mut line) = slots[k].take() else {
                continue;
            };
            for p in &mut line.sum {
                p.a = renumber(p.a, &index);
                p.b = p.b.map(|r| renumber(r, &index));
            }
            index[k] = lines.len();
            lines.push(line);
        }
    }
    let setup = (0..used.len()).filter(|&k| used[k] && fixed[k]).count();
    for v in &mut outputs {
        if let Val::Ref(c, r) = &*v {
            *v = Val::Ref(c.clone(), renumber(*r, &index));
        }
    }
    Program {
        lines,
        setup,
        outputs,
        shape,
    }
}

fn builder(max_terms: usize) -> Builder {
    Builder {
        lines: Vec::new(),
        seen: std::collections::HashMap::new(),
        aliases: std::collections::HashMap::new(),
        link: 1,
        budget: Budget::new(max_terms),
    }
}

/// Which program to build.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// τ(q, q̇, q̈).
    InverseDynamics,
    /// M(q), row-major.
    MassMatrix,
    /// G(q).
    Gravity,
    /// C(q, q̇), row-major: n (n + 1) / 2 runs of the recursion.
    Coriolis,
    /// C(q, q̇) q̇, one run: what a simulation needs without the matrix.
    VelocityTerms,
    /// F(q̇), the drive train's friction: Fv q̇ + Fs(q̇).
    Friction,
}

impl Function {
    /// Its name in generated code and messages.
    pub fn name(self) -> &'static str {
        match self {
            Function::InverseDynamics => "inverse_dynamics",
            Function::MassMatrix => "mass_matrix",
            Function::Gravity => "gravity",
            Function::Coriolis => "coriolis",
            Function::VelocityTerms => "velocity_terms",
            Function::Friction => "friction",
        }
    }
}

/// One program of `mech`, within `max_terms` products in all. The matrices, which run the
/// recursion n and n (n + 1) / 2 times, are refused at once when that many runs of one
/// velocity-only recursion would pass the bound.
pub fn program(mech: &Mechanism, f: Function, max_terms: usize) -> Result<Program, DeriveError> {
    let n = mech.len();
    let runs = match f {
        Function::MassMatrix => n,
        Function::Coriolis => n * (n + 1) / 2,
        _ => 1,
    };
    if runs > 1 {
        let one = build(mech, Function::VelocityTerms, max_terms)?;
        let estimate = one.products().saturating_mul(runs);
        if estimate > max_terms {
            return Err(DeriveError::ProgramTooLarge {
                function: f.name(),
                estimate,
                limit: max_terms,
            });
        }
    }
    build(mech, f, max_terms).map_err(|e| match e {
        DeriveError::TooManyTerms {
            so_far,
            needed,
            limit,
            ..
        } => DeriveError::ProgramTooLarge {
            function: f.name(),
            estimate: so_far.saturating_add(needed),
            limit,
        },
        other => other,
    })
}

fn build(mech: &Mechanism, f: Function, max_terms: usize) -> Result<Program, DeriveError> {
    let n = mech.len();
    let rates: Vec<Val> = (1..=n).map(|j| atom(Atom::Rate(j as u32))).collect();
    let accels: Vec<Val> = (1..=n).map(|j| atom(Atom::Accel(j as u32))).collect();
    let zeros = vec![Val::Zero; n];
    let unit = |j: usize| -> Vec<Val> {
        (0..n)
            .map(|k| if k == j { ONE } else { Val::Zero })
            .collect()
    };
    let mut b = builder(max_terms);
    // What changes from call to call: the joints' variables, rates and accelerations (a
    // revolute joint's angle through its sine and cosine, a prismatic one's length d).
    let per_call = |a: Atom| match a {
        Atom::Rate(_) | Atom::Accel(_) | Atom::Slide(_) | Atom::Sign(_) => true,
        Atom::Trig(_, Angle::Theta(j)) => mech.link(j as usize).joint == JointKind::Revolute,
        _ => false,
    };
    // Friction is the drive train's alone: no links' model (whose grouped parameters are
    // most of a small arm's build).
    if let Function::Friction = f {
        let friction = friction_outputs(mech, &mut b)?;
        return Ok(finish(b, friction, (n, 1), &per_call));
    }
    let m = model(mech, &mut b)?;
    let run = |qd: &[Val], qdd: &[Val], gravity: bool, lowest: usize, b: &mut Builder| {
        recursion(
            b,
            &m,
            &Run {
                qd,
                qdd,
                gravity,
                lowest,
            },
        )
    };
    match f {
        Function::InverseDynamics => {
            let mut tau = run(&rates, &accels, true, 1, &mut b)?;
            // The drive train, joint by joint: τ_j + Ia_j q̈_j + F_j(q̇_j).
            for j in 1..=n {
                b.link = j;
                let mut items = drive_friction(mech, &mut b, j)?;
                if let Some(ia) = drive_rotor(mech, &mut b, j)? {
                    items.push(times(ia, accels[j - 1].clone()));
                }
                if !items.is_empty() {
                    items.push(item(tau[j - 1].clone()));
                    tau[j - 1] = b.sum(Quantity::Output, None, &items)?;
                }
            }
            Ok(finish(b, tau, (n, 1), &per_call))
        }
        Function::Friction => {
            let friction = friction_outputs(mech, &mut b)?;
            Ok(finish(b, friction, (n, 1), &per_call))
        }
        Function::Gravity => {
            let g = run(&zeros, &zeros, true, 1, &mut b)?;
            Ok(finish(b, g, (n, 1), &per_call))
        }
        Function::VelocityTerms => {
            let h = run(&rates, &zeros, false, 1, &mut b)?;
            Ok(finish(b, h, (n, 1), &per_call))
        }
        Function::MassMatrix => {
            let mut mass = vec![Val::Zero; n * n];
            for j in 0..n {
                let col = run(&zeros, &unit(j), false, j + 1, &mut b)?;
                for (k, v) in col.into_iter().enumerate() {
                    let i = j + k;
                    mass[i * n + j] = v.clone();
                    mass[j * n + i] = v;
                }
            }
            // The rotor inertias on the diagonal.
            for j in 1..=n {
                if let Some(ia) = drive_rotor(mech, &mut b, j)? {
                    b.link = j;
                    let d = (j - 1) * (n + 1);
                    mass[d] = b.sum(Quantity::Output, None, &[item(mass[d].clone()), item(ia)])?;
                }
            }
            Ok(finish(b, mass, (n, n), &per_call))
        }
        Function::Coriolis => {
            // h(e_j) for every j, then Γ_ijk for j < k.
            let mut single: Vec<Vec<Val>> = Vec::with_capacity(n);
            for j in 0..n {
                single.push(run(&unit(j), &zeros, false, 1, &mut b)?);
            }
            let half = Rational::new(1, 2).map_err(AlgebraError::from)?;
            let minus_half = neg(half.clone())?;
            // gamma[i][j][k], symmetric in j and k.
            let mut gamma = vec![vec![vec![Val::Zero; n]; n]; n];
            for j in 0..n {
                for i in 0..n {
                    gamma[i][j][j] = single[j][i].clone();
                }
                for k in j + 1..n {
                    let mut both = zeros.clone();
                    both[j] = ONE;
                    both[k] = ONE;
                    let h = run(&both, &zeros, false, 1, &mut b)?;
                    for i in 0..n {
                        b.link = i + 1;
                        let v = b.sum(
                            Quantity::Temp,
                            None,
                            &[
                                (half.clone(), h[i].clone(), ONE),
                                (minus_half.clone(), single[j][i].clone(), ONE),
                                (minus_half.clone(), single[k][i].clone(), ONE),
                            ],
                        )?;
                        gamma[i][j][k] = v.clone();
                        gamma[i][k][j] = v;
                    }
                }
            }
            let mut coriolis = vec![Val::Zero; n * n];
            for i in 0..n {
                b.link = i + 1;
                for j in 0..n {
                    let items: Vec<Item> = (0..n)
                        .map(|k| times(gamma[i][j][k].clone(), rates[k].clone()))
                        .collect();
                    coriolis[i * n + j] = b.sum(Quantity::Output, None, &items)?;
                }
            }
            Ok(finish(b, coriolis, (n, n), &per_call))
        }
    }
}

/// The programs `codegen --dynamics` writes, within `max_terms` products each.
pub fn programs(mech: &Mechanism, max_terms: usize) -> Result<Programs, DeriveError> {
    Ok(Programs {
        inverse_dynamics: program(mech, Function::InverseDynamics, max_terms)?,
        mass_matrix: program(mech, Function::MassMatrix, max_terms)?,
        gravity: program(mech, Function::Gravity, max_terms)?,
        coriolis: program(mech, Function::Coriolis, max_terms)?,
        friction: program(mech, Function::Friction, max_terms)?,
    })
}

/// F(q̇), joint by joint: the friction program's outputs.
fn friction_outputs(mech: &Mechanism, b: &mut Builder) -> Result<Vec<Val>, DeriveError> {
    (1..=mech.len())
        .map(|j| {
            b.link = j;
            let items = drive_friction(mech, b, j)?;
            b.sum(Quantity::Output, None, &items)
        })
        .collect()
}

/// Joint j's rotor inertia Ia_j as a value of the program, if it has one.
fn drive_rotor(mech: &Mechanism, b: &mut Builder, j: usize) -> Result<Option<Val>, DeriveError> {
    super::drive::rotor_inertia(mech, j)?
        .map(|ia| b.poly(&ia))
        .transpose()
}

/// The items of joint j's friction F_j(q̇_j), in the closed form's polynomial: Fv q̇, and
/// Coulomb's terms in sgn(q̇) and sgn(q̇)² (see [`super::drive`]); none without friction.
fn drive_friction(mech: &Mechanism, b: &mut Builder, j: usize) -> Result<Vec<Item>, DeriveError> {
    let f = super::drive::friction(mech, j)?;
    let rate = Atom::Rate(j as u32);
    let sign = Atom::Sign(j as u32);
    // F is Σ c·x with x one of q̇, sgn, sgn² and c a polynomial in the file's parameters:
    // each c a value (fixed for a robot) times its variable.
    let mut items = Vec::new();
    for (var, pow) in [(rate, 1), (sign, 1), (sign, 2)] {
        let coef = f.coefficient_of(var, pow)?;
        if coef.is_zero() {
            continue;
        }
        let c = b.poly(&coef)?;
        let x = match pow {
            1 => atom(var),
            _ => b.sum(Quantity::Temp, None, &[times(atom(var), atom(var))])?,
        };
        items.push(times(c, x));
    }
    Ok(items)
}
