//! The nested form: dependence (20) as a straight-line program, linear in the number of links,
//! with zeros and ±1 entries of B_i exploited and the shared difference computed once.

use crate::algebra::{AlgebraError, Angle, Atom, Poly, Rational, Trig};
use crate::mechanism::{Convention, Mechanism, Slot};

use super::Vec3;

/// Something a statement reads: a joint rate, a sine or cosine, or an earlier statement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Operand {
    Rate(u32),
    Trig(Trig, Angle),
    /// The result of statement `k` of the program.
    Var(usize),
}

/// A signed reference: the value of `operand` times `sign` (±1); negation costs nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Signed {
    pub negative: bool,
    pub operand: Operand,
}

/// A value that may be structurally zero.
pub type Value = Option<Signed>;

/// One product of a sum: `sign · a` or `sign · a · b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Product {
    pub negative: bool,
    pub a: Operand,
    pub b: Option<Operand>,
}

/// What a statement computes, and its name in the paper's spirit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// v_i = ω_{i−1,i−1,z} + Θ̇_i (standard) or p_i = v₁ cα + v₂ sα (modified).
    Input,
    /// u_i = v₀ sθ − v₁ cθ, the shared difference (standard only).
    Shared,
    /// A component (0 = x, 1 = y, 2 = z) of ω_ii.
    Component(usize),
}

/// `name = Σ products`, for link `link`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Statement {
    pub link: usize,
    pub role: Role,
    pub sum: Vec<Product>,
}

/// The whole program, with each link's ω_ii as three (possibly zero) signed values.
///
/// Invariant: statement j reads only statements k < j, and the values read only existing
/// statements. It holds by construction: the fields are private, and [`nested`], the only
/// constructor, refers to a statement by its index only after pushing it. So every
/// consumer (evaluation, expansion, printing, code) can run the statements in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Program {
    statements: Vec<Statement>,
    omegas: Vec<[Value; 3]>,
}

impl Program {
    /// The statements, in an order in which each reads only earlier ones.
    pub fn statements(&self) -> &[Statement] {
        &self.statements
    }

    /// Each link's ω_ii as three signed values (`None` is a structural zero).
    pub fn omegas(&self) -> &[[Value; 3]] {
        &self.omegas
    }
}

/// A factor of a block entry: zero, ±1, or an operand.
#[derive(Clone, Copy)]
enum Entry {
    Zero,
    One(bool),
    Op(Operand),
}

fn entry(p: &Poly) -> Result<Entry, AlgebraError> {
    if let Some(c) = p.as_constant() {
        return Ok(if c.is_zero() {
            Entry::Zero
        } else if c == Rational::ONE {
            Entry::One(false)
        } else if c == Rational::MINUS_ONE {
            Entry::One(true)
        } else {
            // Sines and cosines of special angles are 0 or ±1; nothing else is constant.
            return Err(AlgebraError::CoefficientOverflow);
        });
    }
    match p.as_atom() {
        Some(Atom::Trig(t, angle)) => Ok(Entry::Op(Operand::Trig(t, angle))),
        Some(Atom::Rate(j)) => Ok(Entry::Op(Operand::Rate(j))),
        _ => Err(AlgebraError::CoefficientOverflow),
    }
}

struct Builder {
    statements: Vec<Statement>,
}

impl Builder {
    /// Σ value·entry, folding zeros and ±1; a single unit term becomes an alias, not a statement.
    fn sum(&mut self, link: usize, role: Role, terms: &[(Value, Entry, bool)]) -> Value {
        let mut products = Vec::new();
        for &(value, factor, negate) in terms {
            let Some(v) = value else { continue };
            let (negative, b) = match factor {
                Entry::Zero => continue,
                Entry::One(neg) => (v.negative ^ neg ^ negate, None),
                Entry::Op(op) => (v.negative ^ negate, Some(op)),
            };
            products.push(Product {
                negative,
                a: v.operand,
                b,
            });
        }
        match products.as_slice() {
            [] => None,
            [
                Product {
                    negative,
                    a,
                    b: None,
                },
            ] => Some(Signed {
                negative: *negative,
                operand: *a,
            }),
            _ => {
                // Keep a positive leading term where one exists; the sign moves to the reference.
                let flip = products.iter().all(|p| p.negative);
                if flip {
                    for p in &mut products {
                        p.negative = false;
                    }
                }
                self.statements.push(Statement {
                    link,
                    role,
                    sum: products,
                });
                Some(Signed {
                    negative: flip,
                    operand: Operand::Var(self.statements.len() - 1),
                })
            }
        }
    }
}

fn rate_value(mech: &Mechanism, row: usize) -> Value {
    mech.rate(row).map(|atom| match atom {
        Atom::Rate(j) => Signed {
            negative: false,
            operand: Operand::Rate(j),
        },
        _ => {
            unreachable!("rates are rate atoms")
        }
    })
}

/// Builds the nested form of links 1..=`upto`.
///
/// Standard, with v = ω_{i−1,i−1} + [0 0 Θ̇_i] and u = v₀ sθ − v₁ cθ:
/// ω_ii = [v₀ cθ + v₁ sθ, −cα u + sα v₂, sα u + cα v₂].
/// Modified, with p = v₁ cα + v₂ sα:
/// ω_ii = [v₀ cθ + p sθ, −v₀ sθ + p cθ, −v₁ sα + v₂ cα + Θ̇_i].
pub fn nested(mech: &Mechanism, upto: usize) -> Result<Program, AlgebraError> {
    let upto = upto.min(mech.len());
    let mut b = Builder {
        statements: Vec::new(),
    };
    let mut omegas = Vec::with_capacity(upto);
    let mut w: [Value; 3] = [None; 3];
    for row in 1..=upto {
        let t = mech.sin_cos(Slot::Theta(row))?;
        let a = mech.sin_cos(Slot::Alpha(row))?;
        let (st, ct, sa, ca) = (
            entry(&t.sin)?,
            entry(&t.cos)?,
            entry(&a.sin)?,
            entry(&a.cos)?,
        );
        let one = Entry::One(false);
        let rate = rate_value(mech, row);
        let next = match mech.convention() {
            Convention::Standard => {
                let v2 = b.sum(row, Role::Input, &[(w[2], one, false), (rate, one, false)]);
                let (v0, v1) = (w[0], w[1]);
                let x = b.sum(row, Role::Component(0), &[(v0, ct, false), (v1, st, false)]);
                let u = b.sum(row, Role::Shared, &[(v0, st, false), (v1, ct, true)]);
                let y = b.sum(row, Role::Component(1), &[(u, ca, true), (v2, sa, false)]);
                let z = b.sum(row, Role::Component(2), &[(u, sa, false), (v2, ca, false)]);
                [x, y, z]
            }
            Convention::Modified => {
                let [v0, v1, v2] = w;
                let p = b.sum(row, Role::Input, &[(v1, ca, false), (v2, sa, false)]);
                let x = b.sum(row, Role::Component(0), &[(v0, ct, false), (p, st, false)]);
                let y = b.sum(row, Role::Component(1), &[(v0, st, true), (p, ct, false)]);
                let z = b.sum(
                    row,
                    Role::Component(2),
                    &[(v1, sa, true), (v2, ca, false), (rate, one, false)],
                );
                [x, y, z]
            }
        };
        omegas.push(next);
        w = next;
    }
    Ok(Program {
        statements: b.statements,
        omegas,
    })
}

/// Operation counts of a program: (multiplications, additions) for each link.
pub fn counts(program: &Program, links: usize) -> Vec<(u64, u64)> {
    let mut out = vec![(0u64, 0u64); links];
    for s in &program.statements {
        let c = &mut out[s.link - 1];
        c.0 += s.sum.iter().filter(|p| p.b.is_some()).count() as u64;
        c.1 += s.sum.len().saturating_sub(1) as u64;
    }
    out
}

impl Program {
    /// Expands every ω_ii back into a polynomial, for proving the program right.
    pub fn expand(&self) -> Result<Vec<Vec3>, AlgebraError> {
        let mut values: Vec<Poly> = Vec::with_capacity(self.statements.len());
        let operand = |op: Operand, values: &[Poly]| -> Result<Poly, AlgebraError> {
            match op {
                Operand::Rate(j) => Poly::atom(Atom::Rate(j)),
                Operand::Trig(t, a) => Poly::atom(Atom::Trig(t, a)),
                Operand::Var(k) => Ok(values[k].clone()),
            }
        };
        for s in &self.statements {
            let mut acc = Poly::zero();
            for p in &s.sum {
                let mut term = operand(p.a, &values)?;
                if let Some(b) = p.b {
                    term = term.mul(&operand(b, &values)?)?;
                }
                acc = if p.negative {
                    acc.sub(&term)?
                } else {
                    acc.add(&term)?
                };
            }
            values.push(acc);
        }
        let value = |v: &Value| -> Result<Poly, AlgebraError> {
            match v {
                None => Ok(Poly::zero()),
                Some(s) => {
                    let p = operand(s.operand, &values)?;
                    if s.negative { p.neg() } else { Ok(p) }
                }
            }
        };
        self.omegas
            .iter()
            .map(|w| Ok([value(&w[0])?, value(&w[1])?, value(&w[2])?]))
            .collect()
    }

    /// Evaluates every ω_ii numerically with `atom` giving the value of rates and trig atoms.
    pub fn eval(&self, mut atom: impl FnMut(Atom) -> f64) -> Vec<[f64; 3]> {
        let mut values: Vec<f64> = Vec::with_capacity(self.statements.len());
        let mut operand = |op: Operand, values: &[f64]| match op {
            Operand::Rate(j) => atom(Atom::Rate(j)),
            Operand::Trig(t, a) => atom(Atom::Trig(t, a)),
            Operand::Var(k) => values[k],
        };
        for s in &self.statements {
            let mut acc = 0.0;
            for p in &s.sum {
                let mut term = operand(p.a, &values);
                if let Some(b) = p.b {
                    term *= operand(b, &values);
                }
                acc += if p.negative { -term } else { term };
            }
            values.push(acc);
        }
        self.omegas
            .iter()
            .map(|w| {
                w.map(|v| match v {
                    None => 0.0,
                    Some(s) => {
                        let x = operand(s.operand, &values);
                        if s.negative { -x } else { x }
                    }
                })
            })
            .collect()
    }
}
