//! Sparse polynomials with rational coefficients, canonical by construction, front-coded.
//!
//! Terms are sorted in lexicographic order with higher exponents first (over the packed
//! atom order), which is a monomial order: multiplying by a monomial keeps a polynomial
//! sorted, so the recursions never sort. Neighbours in this order share long leading
//! runs of factors, so each term stores only how many factors it shares with the term
//! before and the factors after them: about a fifth of the factors of a flat layout on
//! the recursion's results. The recursion's merge works on this form directly; other
//! operations decode into a [`Flat`] and encode the result.

use std::cmp::Ordering;

use super::AlgebraError;
use super::atom::{Angle, Atom, Factor, Trig};
use super::coefs::Coefs;
use super::flat::{
    Builder, Flat, cmp_from, cmp_monomials, common_prefix, factors_of, push_product,
};
use super::rational::{Overflow, Rational};

/// A polynomial over the atoms with exact rational coefficients.
///
/// Invariant (kept by every constructor and operation): terms are sorted strictly by
/// the monomial order (`cmp_monomials`), every factor run is sorted by atom with positive
/// powers, no coefficient is zero, `spans[k].shared` is exactly the length of the common
/// prefix of term k's run and term k−1's (0 for the first term), and the coefficients
/// are 32-bit exactly when all of them fit. The encoding is therefore unique, so the
/// derived `==` is equality of polynomials, and iteration order is print order.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Poly {
    coefs: Coefs,
    /// Where each term's run is: see [`Span`].
    spans: Vec<Span>,
    factors: Vec<Factor>,
}

/// Where a term's run is stored: its first `shared` factors are those of the previous
/// term's run, and the rest are `factors[previous end..end]`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default)]
struct Span {
    shared: u32,
    end: u32,
}

/// One term of a [`Poly`], decoded.
#[derive(Clone, Debug)]
pub struct Term {
    factors: Vec<Factor>,
    coef: Rational,
}

impl Term {
    pub fn coef(&self) -> Rational {
        self.coef.clone()
    }

    /// The factors `(atom, power)` in print order.
    pub fn factors(&self) -> impl ExactSizeIterator<Item = (Atom, u32)> + '_ {
        self.factors.iter().map(|f| (f.atom(), f.pow()))
    }

    /// The factors `(atom, power)` in print order, owned.
    pub fn into_factors(self) -> impl ExactSizeIterator<Item = (Atom, u32)> {
        self.factors.into_iter().map(|f| (f.atom(), f.pow()))
    }

    pub fn is_constant(&self) -> bool {
        self.factors.is_empty()
    }
}

/// `dst.extend_from_slice(src)` for the few factors a term stores, as an iterator extend
/// that the compiler inlines: at these lengths a call to `memmove` costs more than the copy.
#[inline]
fn append(dst: &mut Vec<Factor>, src: &[Factor]) {
    dst.extend(src.iter().copied());
}

/// Decodes the terms of a [`Poly`] in order, one run at a time.
struct Cursor<'a> {
    poly: &'a Poly,
    next: usize,
    run: Vec<Factor>,
}

impl<'a> Cursor<'a> {
    fn new(poly: &'a Poly) -> Cursor<'a> {
        Cursor {
            poly,
            next: 0,
            run: Vec::new(),
        }
    }

    /// Moves to the next term: its coefficient, with its run in `self.run`.
    fn advance(&mut self) -> Option<Rational> {
        let k = self.next;
        let coef = self.poly.coefs.get(k)?;
        self.run.truncate(self.poly.spans[k].shared as usize);
        append(&mut self.run, self.poly.suffix(k));
        self.next += 1;
        Some(coef)
    }
}

/// The terms of a [`Poly`] in print order.
pub struct Terms<'a> {
    cursor: Cursor<'a>,
}

impl Iterator for Terms<'_> {
    type Item = Term;

    fn next(&mut self) -> Option<Term> {
        let coef = self.cursor.advance()?;
        Some(Term {
            factors: self.cursor.run.clone(),
            coef,
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.cursor.poly.len() - self.cursor.next;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Terms<'_> {}

/// Writes a [`Poly`] term by term, in order, each run given after its shared prefix.
struct Encoder {
    poly: Poly,
}

impl Encoder {
    fn with_capacity(terms: usize, factors: usize) -> Encoder {
        Encoder {
            poly: Poly {
                coefs: Coefs::with_capacity(terms),
                spans: Vec::with_capacity(terms),
                factors: Vec::with_capacity(factors),
            },
        }
    }

    /// Ends a term whose run shares `shared` factors with the previous term's and goes
    /// on with the factors just pushed onto `self.poly.factors`.
    #[inline]
    fn close(&mut self, shared: usize, coef: Rational) -> Result<(), AlgebraError> {
        let too_large = |_| AlgebraError::TooLarge;
        let end = u32::try_from(self.poly.factors.len()).map_err(too_large)?;
        let shared = u32::try_from(shared).map_err(too_large)?;
        self.poly.spans.push(Span { shared, end });
        self.poly.coefs.push(coef);
        Ok(())
    }

    fn finish(mut self) -> Poly {
        self.poly.factors.shrink_to_fit();
        self.poly
    }
}

/// One stream of the appended merge: the terms of `poly` times a multiplier whose atoms
/// all come after the poly's, so each product is the term's run followed by `mult`.
struct Head<'a> {
    poly: &'a Poly,
    mult: &'a [Factor],
    coef: Rational,
    /// The current term, and its run decoded.
    k: usize,
    run: Vec<Factor>,
    /// The common prefix of `run` with the run of the last product taken.
    common: usize,
    /// The same with the run of the product being chosen now.
    rel: usize,
    /// Whether the product being chosen now includes this head's.
    taken: bool,
}

impl Head<'_> {
    fn live(&self) -> bool {
        self.k < self.poly.coefs.len()
    }

    /// Moves to the next term; its shared-prefix length becomes `common`, since the run
    /// before it is the one just taken. `false` when there is none.
    fn advance(&mut self) -> bool {
        self.k += 1;
        match self.poly.spans.get(self.k) {
            Some(&Span { shared: s, .. }) => {
                self.run.truncate(s as usize);
                append(&mut self.run, self.poly.suffix(self.k));
                self.common = s as usize;
                true
            }
            None => false,
        }
    }
}

impl Poly {
    pub fn zero() -> Poly {
        Poly::default()
    }

    pub fn constant(c: Rational) -> Poly {
        if c.is_zero() {
            Poly::zero()
        } else {
            Poly {
                coefs: Coefs::from_single(c),
                spans: vec![Span { shared: 0, end: 0 }],
                factors: Vec::new(),
            }
        }
    }

    pub fn one() -> Poly {
        Poly::constant(Rational::ONE)
    }

    pub fn atom(atom: Atom) -> Result<Poly, AlgebraError> {
        Poly::monomial(Rational::ONE, &[(atom, 1)])
    }

    /// `coef · Π atom^pow`.
    pub fn monomial(coef: Rational, factors: &[(Atom, u32)]) -> Result<Poly, AlgebraError> {
        if coef.is_zero() {
            return Ok(Poly::zero());
        }
        let factors = factors_of(factors)?;
        let end = u32::try_from(factors.len()).map_err(|_| AlgebraError::TooLarge)?;
        Ok(Poly {
            coefs: Coefs::from_single(coef),
            spans: vec![Span { shared: 0, end }],
            factors,
        })
    }

    /// Sums terms given in any order, combining like terms.
    pub fn from_terms<'f>(
        terms: impl IntoIterator<Item = (Rational, &'f [(Atom, u32)])>,
    ) -> Result<Poly, AlgebraError> {
        let mut raw = Builder::with_capacity(0, 0);
        for (coef, factors) in terms {
            let run = factors_of(factors)?;
            raw.push(&run, coef)?;
        }
        Poly::encode(&raw.finish().canonical()?)
    }

    /// The factors of term k after the ones it shares with term k − 1.
    fn suffix(&self, k: usize) -> &[Factor] {
        let start = if k == 0 {
            0
        } else {
            self.spans[k - 1].end as usize
        };
        &self.factors[start..self.spans[k].end as usize]
    }

    /// Front-codes a canonical flat term list.
    fn encode(flat: &Flat) -> Result<Poly, AlgebraError> {
        let mut out = Encoder::with_capacity(flat.len(), flat.factors.len());
        let mut prev: &[Factor] = &[];
        for k in 0..flat.len() {
            let run = flat.run(k);
            let shared = common_prefix(prev, run);
            out.poly.factors.extend_from_slice(&run[shared..]);
            out.close(shared, flat.coefs[k].clone())?;
            prev = run;
        }
        Ok(out.finish())
    }

    /// Every run written out whole.
    fn decode(&self) -> Result<Flat, AlgebraError> {
        let total: usize = (0..self.len())
            .map(|k| self.spans[k].shared as usize + self.suffix(k).len())
            .sum();
        let mut out = Builder::with_capacity(self.len(), total);
        let mut cursor = Cursor::new(self);
        while let Some(coef) = cursor.advance() {
            out.push(&cursor.run, coef)?;
        }
        Ok(out.finish())
    }

    pub fn is_zero(&self) -> bool {
        self.coefs.is_empty()
    }

    /// The number of terms (monomials with non-zero coefficient).
    pub fn len(&self) -> usize {
        self.coefs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.coefs.is_empty()
    }

    /// `Some(c)` when the polynomial is the constant `c` (zero included).
    pub fn as_constant(&self) -> Option<Rational> {
        match self.coefs.len() {
            0 => Some(Rational::ZERO),
            1 if self.factors.is_empty() => Some(self.first_coef()),
            _ => None,
        }
    }

    /// `Some(atom)` when the polynomial is that one atom (coefficient 1, power 1).
    pub fn as_atom(&self) -> Option<Atom> {
        match self.factors.as_slice() {
            [f] if self.len() == 1 && f.pow() == 1 && self.first_coef() == Rational::ONE => {
                Some(f.atom())
            }
            _ => None,
        }
    }

    /// The coefficient of term k.
    fn coef(&self, k: usize) -> Rational {
        self.coefs.get(k).unwrap_or(Rational::ZERO)
    }

    pub(crate) fn first_coef(&self) -> Rational {
        self.coef(0)
    }

    /// Terms in print order.
    /// Calls `each` with every term's coefficient and factor run, in order, until it fails.
    pub(crate) fn try_for_each_run<E>(
        &self,
        mut each: impl FnMut(Rational, &[Factor]) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut cursor = Cursor::new(self);
        while let Some(coef) = cursor.advance() {
            each(coef, &cursor.run)?;
        }
        Ok(())
    }

    /// Each term as it is stored: its coefficient, how many leading factors it shares with
    /// the term before, and its own factors after those; no run is built.
    pub(crate) fn try_for_each_stored<E>(
        &self,
        mut each: impl FnMut(Rational, usize, &[Factor]) -> Result<(), E>,
    ) -> Result<(), E> {
        for (k, span) in self.spans.iter().enumerate() {
            let coef = self.coefs.get(k).expect("a coefficient a term");
            each(coef, span.shared as usize, self.suffix(k))?;
        }
        Ok(())
    }

    pub fn terms(&self) -> Terms<'_> {
        Terms {
            cursor: Cursor::new(self),
        }
    }

    /// The factors of all terms together, Σ over terms of the atoms in each (with the shared
    /// ones counted in every term that shares them), read off the spans.
    pub fn factor_count(&self) -> usize {
        let mut previous_end = 0;
        self.spans
            .iter()
            .map(|span| {
                let own = span.end - previous_end;
                previous_end = span.end;
                (span.shared + own) as usize
            })
            .sum()
    }

    /// Every coefficient rounded to `digits` significant digits ([`Rational::round_significant`]):
    /// what `--digits` prints.
    pub fn rounded(&self, digits: u32) -> Result<Poly, AlgebraError> {
        let terms: Vec<(Rational, Vec<(Atom, u32)>)> = self
            .terms()
            .map(|t| {
                let coef = t.coef().round_significant(digits)?;
                Ok((coef, t.into_factors().collect()))
            })
            .collect::<Result<_, AlgebraError>>()?;
        Poly::from_terms(terms.iter().map(|(c, f)| (c.clone(), f.as_slice())))
    }

    /// Whether some term holds a parameter: an atom that is no joint's rate, acceleration,
    /// sign, slide, or sine or cosine (a mass, an inertia, a length symbol, g).
    pub fn has_parameters(&self) -> bool {
        self.factors.iter().any(|f| {
            !matches!(
                Atom::from_key(f.atom_key()),
                Atom::Rate(_) | Atom::Accel(_) | Atom::Sign(_) | Atom::Slide(_) | Atom::Trig(..)
            )
        })
    }

    /// Every distinct atom that occurs, in atom order.
    pub fn atoms(&self) -> Vec<Atom> {
        // Every factor of every run is stored once in some term's own factors.
        let mut keys: Vec<u32> = self.factors.iter().map(|f| f.atom_key()).collect();
        keys.sort_unstable();
        keys.dedup();
        keys.into_iter().map(Atom::from_key).collect()
    }

    pub fn add(&self, other: &Poly) -> Result<Poly, AlgebraError> {
        self.merge(other, false)
    }

    pub fn sub(&self, other: &Poly) -> Result<Poly, AlgebraError> {
        self.merge(other, true)
    }

    fn merge(&self, other: &Poly, negate_other: bool) -> Result<Poly, AlgebraError> {
        if other.is_zero() {
            return Ok(self.clone());
        }
        if self.is_zero() {
            return if negate_other {
                other.neg()
            } else {
                Ok(other.clone())
            };
        }
        Poly::encode(&self.decode()?.merge(&other.decode()?, negate_other)?)
    }

    pub fn neg(&self) -> Result<Poly, AlgebraError> {
        self.scale(Rational::MINUS_ONE)
    }

    pub fn scale(&self, k: Rational) -> Result<Poly, AlgebraError> {
        if k.is_zero() {
            return Ok(Poly::zero());
        }
        let mut coefs = Coefs::with_capacity(self.len());
        for c in self.coefs.iter() {
            coefs.push(c.checked_mul(&k)?);
        }
        Ok(Poly {
            coefs,
            spans: self.spans.clone(),
            factors: self.factors.clone(),
        })
    }

    pub fn mul(&self, other: &Poly) -> Result<Poly, AlgebraError> {
        if self.is_zero() || other.is_zero() {
            return Ok(Poly::zero());
        }
        if let Some(c) = other.as_constant() {
            return self.scale(c);
        }
        if let Some(c) = self.as_constant() {
            return other.scale(c);
        }
        Poly::encode(&self.decode()?.mul(&other.decode()?)?)
    }

    /// `Σ_r p_r · m_r`. Pairs whose `m_r` is one term are merged as streams without
    /// building the products; the others are multiplied and added.
    pub fn sum_of_products(pairs: &[(&Poly, &Poly)]) -> Result<Poly, AlgebraError> {
        let mut streams: Vec<(&Poly, &[Factor], Rational)> = Vec::with_capacity(pairs.len());
        let mut rest = Poly::zero();
        for &(p, m) in pairs {
            if p.is_zero() || m.is_zero() {
                continue;
            }
            if m.len() == 1 {
                streams.push((p, m.suffix(0), m.first_coef()));
            } else {
                rest = rest.add(&p.mul(m)?)?;
            }
        }
        if let Some(concatenated) = Poly::concatenated_prepended(&streams)? {
            return if rest.is_zero() {
                Ok(concatenated)
            } else {
                concatenated.add(&rest)
            };
        }
        // When every multiplier's atoms come after every atom of every stream (the new
        // row's sines and cosines in the recursion), a product is its run followed by the
        // multiplier: the merge runs on the front-coded form.
        let last_atom = streams.iter().filter_map(|s| s.0.max_atom_key()).max();
        let appends = streams.iter().all(|s| match (s.1.first(), last_atom) {
            (Some(first), Some(last)) => first.atom_key() > last,
            _ => true,
        });
        let merged = if appends {
            Poly::merge_appended(&streams)?
        } else {
            let flats = streams
                .iter()
                .map(|s| s.0.decode())
                .collect::<Result<Vec<Flat>, _>>()?;
            let flat_streams: Vec<(&Flat, &[Factor], Rational)> = flats
                .iter()
                .zip(&streams)
                .map(|(f, s)| (f, s.1, s.2.clone()))
                .collect();
            match Flat::concatenated_monomial_products(&flat_streams)? {
                Some(flat) => Poly::encode(&flat)?,
                None => Poly::encode(&Flat::sum_of_monomial_products(&flat_streams)?)?,
            }
        };
        if rest.is_zero() {
            Ok(merged)
        } else {
            merged.add(&rest)
        }
    }

    /// [`Poly::sum_of_products`] when every multiplier's atoms come before every atom of
    /// every stream and no two multipliers are alike (τ = G + Σ M_kj q̈_j + Σ E_kij q̇_i q̇_j,
    /// C_kj, T: the rates are the smallest atoms, and the streams hold none). Then a product
    /// is the multiplier followed by the term's run, the products of one stream are in order
    /// and together (their multiplier is the prefix no other stream's products have), and
    /// the streams come in the order of their multipliers: the sum is their concatenation in
    /// that order, written in the front-coded form as it is, with no term decoded. `None`
    /// when the multipliers do not allow it.
    fn concatenated_prepended(
        streams: &[(&Poly, &[Factor], Rational)],
    ) -> Result<Option<Poly>, AlgebraError> {
        let first_atom = streams
            .iter()
            .filter_map(|s| s.0.factors.iter().map(|f| f.atom_key()).min())
            .min();
        let last_mult = streams
            .iter()
            .filter_map(|s| s.1.last().map(|f| f.atom_key()))
            .max();
        match (first_atom, last_mult) {
            (Some(first), Some(last)) if last < first => {}
            _ => return Ok(None),
        }
        let mut order: Vec<usize> = (0..streams.len()).collect();
        order.sort_by(|&a, &b| cmp_monomials(streams[a].1, streams[b].1));
        if order.windows(2).any(|w| streams[w[0]].1 == streams[w[1]].1) {
            return Ok(None);
        }
        let terms: usize = streams.iter().map(|s| s.0.len()).sum();
        let factors: usize = streams.iter().map(|s| s.0.factors.len() + s.1.len()).sum();
        let mut out = Encoder::with_capacity(terms, factors);
        let mut previous: Option<&[Factor]> = None;
        for &r in &order {
            let (poly, mult, c) = &streams[r];
            for (k, span) in poly.spans.iter().enumerate() {
                let shared = if k == 0 {
                    // Where the multiplier departs from the last one (the runs after them
                    // start with atoms no multiplier holds).
                    let shared = previous.map_or(0, |p| common_prefix(p, mult));
                    out.poly.factors.extend_from_slice(&mult[shared..]);
                    shared
                } else {
                    mult.len() + span.shared as usize
                };
                out.poly.factors.extend_from_slice(poly.suffix(k));
                out.close(shared, poly.coef(k).checked_mul(c)?)?;
            }
            previous = Some(mult);
        }
        Ok(Some(out.finish()))
    }

    /// The appended case of [`Poly::sum_of_products`]; products compare as (run, multiplier).
    ///
    /// For every stream the merge knows the common prefix of its head run with the run of
    /// the last product taken. A longer one means a smaller head, so only heads tied for
    /// the longest are compared, from where they may first differ, and the front coding
    /// of the output comes from the same numbers; each product costs about its own
    /// stored factors, not its whole run.
    fn merge_appended(streams: &[(&Poly, &[Factor], Rational)]) -> Result<Poly, AlgebraError> {
        let terms: usize = streams.iter().map(|s| s.0.len()).sum();
        let factors: usize = streams
            .iter()
            .map(|s| s.0.factors.len() + s.0.len() * (s.1.len() + 1))
            .sum();
        let mut out = Encoder::with_capacity(terms, factors);
        let mut heads: Vec<Head<'_>> = streams
            .iter()
            .map(|(poly, mult, coef)| Head {
                poly,
                mult,
                coef: coef.clone(),
                k: 0,
                run: poly.suffix(0).to_vec(),
                common: 0,
                rel: 0,
                taken: false,
            })
            .collect();
        let mut live = heads.iter().filter(|h| h.live()).count();
        // The run length and multiplier of the last product taken.
        let mut prev: Option<(usize, &[Factor])> = None;
        // The common prefix of the last product written with the last one taken, when
        // the products between them cancelled.
        let mut pending = usize::MAX;
        while live > 0 {
            // One pass. A head with a longer common prefix with the last product is
            // smaller; heads tied with the best so far are compared from there.
            let mut best = usize::MAX;
            let mut top = 0;
            for r in 0..heads.len() {
                if !heads[r].live() {
                    continue;
                }
                let common = heads[r].common;
                heads[r].rel = common;
                if best == usize::MAX || common > top {
                    // Every head seen so far is larger and keeps its own prefix.
                    for h in &mut heads[..r] {
                        h.rel = h.common;
                        h.taken = false;
                    }
                    (best, top) = (r, common);
                    heads[r].taken = true;
                    heads[r].rel = usize::MAX;
                    continue;
                }
                if common < top {
                    continue;
                }
                let (b, h) = (&heads[best], &heads[r]);
                let (order, l) = cmp_from(&b.run, &h.run, top);
                match order.then_with(|| cmp_monomials(b.mult, h.mult)) {
                    Ordering::Less => heads[r].rel = l,
                    Ordering::Equal => {
                        heads[r].rel = l;
                        heads[r].taken = true;
                    }
                    Ordering::Greater => {
                        // The heads tied so far are at least the old best, which is
                        // larger than this one: their prefix with it is at most l.
                        for h in &mut heads[..r] {
                            if h.live() && h.common == top {
                                h.rel = h.rel.min(l);
                                h.taken = false;
                            }
                        }
                        best = r;
                        heads[r].taken = true;
                        heads[r].rel = usize::MAX;
                    }
                }
            }
            let mut coef = Rational::ZERO;
            for h in &heads {
                if h.taken {
                    coef = coef.checked_add(h.poly.coef(h.k).checked_mul(h.coef.clone())?)?;
                }
            }
            let (run_len, mult) = (heads[best].run.len(), heads[best].mult);
            let common = match prev {
                None => 0,
                Some((prev_len, prev_mult)) if top == run_len && top == prev_len => {
                    run_len + common_prefix(prev_mult, mult)
                }
                Some(_) => top,
            };
            let shared = common.min(pending);
            if coef.is_zero() {
                pending = shared;
            } else {
                if shared < run_len {
                    append(&mut out.poly.factors, &heads[best].run[shared..]);
                    append(&mut out.poly.factors, mult);
                } else {
                    append(&mut out.poly.factors, &mult[shared - run_len..]);
                }
                out.close(shared, coef)?;
                pending = usize::MAX;
            }
            prev = Some((run_len, mult));
            for h in &mut heads {
                if h.taken {
                    h.taken = false;
                    if !h.advance() {
                        live -= 1;
                    }
                } else {
                    h.common = h.rel;
                }
            }
        }
        Ok(out.finish())
    }

    /// The largest atom key in any term, if any term has a factor.
    fn max_atom_key(&self) -> Option<u32> {
        // Every factor of every run is stored once in some term's own factors.
        // The largest packed factor has the largest atom (the atom is in the high bits).
        if self.factors.is_empty() {
            return None;
        }
        let max = self.factors.iter().fold(0, |m, f| m.max(f.0));
        Some(Factor(max).atom_key())
    }

    pub fn pow(&self, n: u32) -> Result<Poly, AlgebraError> {
        let mut out = Poly::one();
        for _ in 0..n {
            out = out.mul(self)?;
        }
        Ok(out)
    }

    /// `self / d` when `d` divides `self` exactly as polynomials (no sin² + cos² = 1 is
    /// used), else `None`: the division algorithm on leading terms, which in a monomial order
    /// goes through exactly when the quotient exists.
    pub fn div_exact(&self, d: &Poly) -> Result<Option<Poly>, AlgebraError> {
        if d.is_zero() {
            return Ok(None);
        }
        if let Some(c) = d.as_constant() {
            return Ok(Some(self.scale(Rational::ONE.checked_div(c)?)?));
        }
        let Some(lead) = d.terms().next() else {
            return Ok(None);
        };
        let lead_factors: Vec<(Atom, u32)> = lead.factors().collect();
        let mut rest = self.clone();
        let mut quotient = Poly::zero();
        while let Some(t) = rest.terms().next() {
            let mut factors: Vec<(Atom, u32)> = t.factors().collect();
            for &(atom, pow) in &lead_factors {
                match factors.iter_mut().find(|(a, _)| *a == atom) {
                    Some((_, p)) if *p >= pow => *p -= pow,
                    _ => return Ok(None),
                }
            }
            let step = Poly::monomial(t.coef().checked_div(lead.coef())?, &factors)?;
            rest = rest.sub(&step.mul(d)?)?;
            quotient = quotient.add(&step)?;
        }
        Ok(Some(quotient))
    }

    /// The normal form modulo sin²x + cos²x = 1 for every angle x: each
    /// `cos^p x` with `p ≥ 2` becomes `cos^(p mod 2) x · (1 − sin² x)^(p div 2)`.
    ///
    /// The monomials `sin^a x` and `sin^a x · cos x` are a basis of the
    /// quotient ring, so two polynomials are equal as trigonometric functions
    /// (of independent angles) exactly when their normal forms are `==`.
    pub fn normal_form(&self) -> Result<Poly, AlgebraError> {
        if self
            .factors
            .iter()
            .all(|f| !is_cos(f.atom()) || f.pow() < 2)
        {
            return Ok(self.clone());
        }
        // Every term's expansion goes into one raw list, sorted and combined once. A term's
        // (1 − sin²x)^k is written out by the binomial theorem, Σ_i C(k, i) (−1)^i sin^(2i) x,
        // one run for every choice of i per angle: no polynomial products.
        let mut raw = Builder::with_capacity(2 * self.len(), 2 * self.factors.len());
        let mut cursor = Cursor::new(self);
        let (mut kept, mut sines, mut run) = (Vec::new(), Vec::new(), Vec::new());
        // Per expanded angle: the key of its sine and k.
        let mut halves: Vec<(u32, u32)> = Vec::new();
        let mut picks: Vec<u32> = Vec::new();
        while let Some(coef) = cursor.advance() {
            kept.clear();
            halves.clear();
            for &f in &cursor.run {
                match f.atom() {
                    Atom::Trig(Trig::Cos, angle) if f.pow() >= 2 => {
                        if f.pow() % 2 == 1 {
                            kept.push(Factor(f.atom_key() | 1));
                        }
                        let sine = Atom::sin(angle)
                            .key()
                            .ok_or(AlgebraError::IndexOutOfRange)?;
                        halves.push((sine, f.pow() / 2));
                    }
                    _ => kept.push(f),
                }
            }
            if halves.is_empty() {
                raw.push(&cursor.run, coef)?;
                continue;
            }
            picks.clear();
            picks.resize(halves.len(), 0);
            loop {
                let mut c = coef.clone();
                sines.clear();
                for (&(sine, k), &i) in halves.iter().zip(&picks) {
                    if i > 0 {
                        sines.push(Factor(sine | (2 * i)));
                    }
                    let b = binomial(k, i)?;
                    c = c.checked_mul(if i % 2 == 1 { b.checked_neg()? } else { b })?;
                }
                sines.sort_unstable();
                run.clear();
                push_product(&kept, &sines, &mut run)?;
                raw.push(&run, c)?;
                // The next choice, the first angle's i counting fastest.
                let Some(l) = (0..picks.len()).find(|&l| picks[l] < halves[l].1) else {
                    break;
                };
                picks[..l].fill(0);
                picks[l] += 1;
            }
        }
        Poly::encode(&raw.finish().canonical()?)
    }

    /// d/dt by the chain rule: d Θ̇_j/dt = Θ̈_j, d sin θ/dt = cos θ · θ̇ and d cos θ/dt =
    /// −sin θ · θ̇ for every angle that `rate_of` maps to its rate atom; other angles are constant.
    pub fn time_derivative(
        &self,
        rate_of: impl Fn(Angle) -> Option<Atom>,
    ) -> Result<Poly, AlgebraError> {
        let mut raw = Builder::with_capacity(0, 0);
        for t in self.terms() {
            let factors: Vec<(Atom, u32)> = t.factors().collect();
            for (k, &(atom, pow)) in factors.iter().enumerate() {
                // d(x^p) = p x^(p−1) dx, times the other factors.
                let (sign, replacement): (Rational, Vec<(Atom, u32)>) = match atom {
                    Atom::Rate(j) => (Rational::ONE, vec![(Atom::Accel(j), 1)]),
                    Atom::Accel(_) | Atom::Sign(_) => return Err(AlgebraError::NotDifferentiable),
                    Atom::Slide(j) => (Rational::ONE, vec![(Atom::Rate(j), 1)]),
                    Atom::Inertia(..)
                    | Atom::Mass(_)
                    | Atom::Com(..)
                    | Atom::Gravity
                    | Atom::FirstMoment(..)
                    | Atom::OriginInertia(..)
                    | Atom::Drive(..)
                    | Atom::Symbol(_) => continue,
                    Atom::Trig(trig, angle) => match rate_of(angle) {
                        None => continue,
                        Some(rate) => match trig {
                            Trig::Sin => (Rational::ONE, vec![(Atom::cos(angle), 1), (rate, 1)]),
                            Trig::Cos => {
                                (Rational::MINUS_ONE, vec![(Atom::sin(angle), 1), (rate, 1)])
                            }
                        },
                    },
                };
                let mut pairs: Vec<(Atom, u32)> = Vec::with_capacity(factors.len() + 2);
                for (m, &(other, p)) in factors.iter().enumerate() {
                    if m != k {
                        pairs.push((other, p));
                    } else if p > 1 {
                        pairs.push((other, p - 1));
                    }
                }
                pairs.extend(replacement);
                let coef = t
                    .coef
                    .checked_mul(sign)?
                    .checked_mul(Rational::int(i64::from(pow)))?;
                raw.push(&factors_of(&pairs)?, coef)?;
            }
        }
        Poly::encode(&raw.finish().canonical()?)
    }

    /// The derivative by the chain rule, where `d(atom)` is the derivative of an atom
    /// (`None` for a constant): d(x^p · rest) = p x^(p−1) d(x) · rest + x^p · d(rest).
    pub fn differentiate(&self, d: impl Fn(Atom) -> Option<Poly>) -> Result<Poly, AlgebraError> {
        let mut raw = Builder::with_capacity(0, 0);
        for t in self.terms() {
            let factors: Vec<(Atom, u32)> = t.factors().collect();
            for (k, &(atom, pow)) in factors.iter().enumerate() {
                let Some(dx) = d(atom) else { continue };
                let mut rest: Vec<(Atom, u32)> = Vec::with_capacity(factors.len() + 2);
                for (m, &(other, p)) in factors.iter().enumerate() {
                    if m != k {
                        rest.push((other, p));
                    } else if p > 1 {
                        rest.push((other, p - 1));
                    }
                }
                let coef = t.coef.checked_mul(Rational::int(i64::from(pow)))?;
                let base = rest.len();
                for dt in dx.terms() {
                    rest.truncate(base);
                    rest.extend(dt.factors());
                    raw.push(&factors_of(&rest)?, coef.checked_mul(dt.coef)?)?;
                }
            }
        }
        Poly::encode(&raw.finish().canonical()?)
    }

    /// ∂/∂θ_j: d sin θ_j = cos θ_j, d cos θ_j = −sin θ_j.
    pub fn partial_theta(&self, j: u32) -> Result<Poly, AlgebraError> {
        let angle = Angle::Theta(j);
        let (sin, cos) = (Poly::atom(Atom::sin(angle))?, Poly::atom(Atom::cos(angle))?);
        let minus_sin = sin.neg()?;
        self.differentiate(|atom| match atom {
            Atom::Trig(Trig::Sin, a) if a == angle => Some(cos.clone()),
            Atom::Trig(Trig::Cos, a) if a == angle => Some(minus_sin.clone()),
            _ => None,
        })
    }

    /// ∂/∂θ_j of a polynomial in normal form (no cos² of any angle), straight into normal
    /// form: R·s^a ↦ a·R·s^(a−1)·c and R·s^a·c ↦ a·R·s^(a−1) − (a+1)·R·s^(a+1), with s and c
    /// of θ_j and R free of both. The same as `partial_theta(j)?.normal_form()`, without
    /// forming the cos² that the normal form would rewrite.
    pub fn partial_theta_normal(&self, j: u32) -> Result<Poly, AlgebraError> {
        let angle = Angle::Theta(j);
        let sin = Atom::sin(angle)
            .key()
            .ok_or(AlgebraError::IndexOutOfRange)?;
        let cos = Atom::cos(angle)
            .key()
            .ok_or(AlgebraError::IndexOutOfRange)?;
        debug_assert!(
            self.factors
                .iter()
                .all(|f| !is_cos(f.atom()) || f.pow() < 2)
        );
        // Three streams, each the terms it takes times one monomial (c/s; 1/(s c); s/c), so
        // each is in order as the terms are (the order is a monomial order): their merge is
        // the derivative, with no sort. Each stream checks its order as it grows, and a
        // stream out of order (which the order's properties rule out) falls back to sorting.
        let capacity = self.factors.len() + self.len();
        let mut streams = [
            Builder::with_capacity(self.len(), capacity),
            Builder::with_capacity(self.len(), capacity),
            Builder::with_capacity(self.len(), capacity),
        ];
        let mut last: [Vec<Factor>; 3] = Default::default();
        let mut in_order = true;
        let mut push =
            |stream: usize, run: &[Factor], coef: Rational| -> Result<(), AlgebraError> {
                in_order &=
                    last[stream].is_empty() || cmp_monomials(&last[stream], run) == Ordering::Less;
                last[stream].clear();
                last[stream].extend_from_slice(run);
                streams[stream].push(run, coef)
            };
        let mut out: Vec<Factor> = Vec::new();
        // `run` with sin θ_j to the power `a` and cos θ_j to the power `c` in their place.
        let rebuild =
            |run: &[Factor], a: u32, c: u32, out: &mut Vec<Factor>| -> Result<(), AlgebraError> {
                if a > super::MAX_POW {
                    return Err(AlgebraError::PowerOverflow);
                }
                out.clear();
                let mut placed = false;
                for f in run {
                    let k = f.atom_key();
                    if k == sin || k == cos {
                        continue;
                    }
                    if !placed && k > cos {
                        if a > 0 {
                            out.push(Factor(sin | a));
                        }
                        if c > 0 {
                            out.push(Factor(cos | c));
                        }
                        placed = true;
                    }
                    out.push(*f);
                }
                if !placed {
                    if a > 0 {
                        out.push(Factor(sin | a));
                    }
                    if c > 0 {
                        out.push(Factor(cos | c));
                    }
                }
                Ok(())
            };
        let mut cursor = Cursor::new(self);
        while let Some(coef) = cursor.advance() {
            let run = &cursor.run;
            let a = run
                .iter()
                .find(|f| f.atom_key() == sin)
                .map_or(0, |f| f.pow());
            let has_cos = run.iter().any(|f| f.atom_key() == cos);
            if has_cos {
                if a > 0 {
                    rebuild(run, a - 1, 0, &mut out)?;
                    push(1, &out, coef.checked_mul(Rational::int(i64::from(a)))?)?;
                }
                rebuild(run, a + 1, 0, &mut out)?;
                push(2, &out, coef.checked_mul(Rational::int(-i64::from(a) - 1))?)?;
            } else if a > 0 {
                rebuild(run, a - 1, 1, &mut out)?;
                push(0, &out, coef.checked_mul(Rational::int(i64::from(a)))?)?;
            }
        }
        let [first, second, third] = streams.map(Builder::finish);
        debug_assert!(in_order, "a monomial times the terms in order is in order");
        if in_order {
            Poly::encode(&first.merge(&second, false)?.merge(&third, false)?)
        } else {
            let mut raw = Builder::with_capacity(self.len(), capacity);
            for flat in [&first, &second, &third] {
                for k in 0..flat.len() {
                    raw.push(flat.run(k), flat.coefs[k].clone())?;
                }
            }
            Poly::encode(&raw.finish().canonical()?)
        }
    }

    /// ∂/∂x for the atom `x`.
    pub fn partial_atom(&self, x: Atom) -> Result<Poly, AlgebraError> {
        self.differentiate(|atom| (atom == x).then(Poly::one))
    }

    /// The coefficient of `x^pow`: the terms in which `x` stands to exactly that power, with
    /// it taken out (`pow` 0: the terms without `x`).
    pub fn coefficient_of(&self, x: Atom, pow: u32) -> Result<Poly, AlgebraError> {
        let mut kept: Vec<(Rational, Vec<(Atom, u32)>)> = Vec::new();
        for t in self.terms() {
            let factors: Vec<(Atom, u32)> = t.factors().collect();
            let power = factors.iter().find(|(a, _)| *a == x).map_or(0, |(_, p)| *p);
            if power == pow {
                kept.push((
                    t.coef(),
                    factors.into_iter().filter(|(a, _)| *a != x).collect(),
                ));
            }
        }
        Poly::from_terms(kept.iter().map(|(c, f)| (c.clone(), f.as_slice())))
    }

    /// `true` when `self` and `other` are the same trigonometric polynomial.
    pub fn trig_eq(&self, other: &Poly) -> Result<bool, AlgebraError> {
        Ok(self.sub(other)?.normal_form()?.is_zero())
    }

    /// The value at a point given by `value(atom)`.
    pub fn eval(&self, mut value: impl FnMut(Atom) -> f64) -> f64 {
        // prefix[i]: the product of the first i factors of the current run, so a term
        // costs only the factors it does not share with the term before.
        let mut prefix: Vec<f64> = vec![1.0];
        let mut sum = 0.0;
        for k in 0..self.len() {
            prefix.truncate(self.spans[k].shared as usize + 1);
            for f in self.suffix(k) {
                let last = prefix.last().copied().unwrap_or(1.0);
                prefix.push(last * value(f.atom()).powi(f.pow() as i32));
            }
            sum += self.coef(k).to_f64() * prefix.last().copied().unwrap_or(1.0);
        }
        sum
    }
}

/// C(k, i) = Π_j (k − j)/(j + 1), each step exact (the products cross-cancel).
fn binomial(k: u32, i: u32) -> Result<Rational, Overflow> {
    (0..i).try_fold(Rational::ONE, |c, j| {
        c.checked_mul(Rational::new(i64::from(k - j), i64::from(j + 1))?)
    })
}

fn is_cos(atom: Atom) -> bool {
    matches!(atom, Atom::Trig(Trig::Cos, _))
}

/// The sine and cosine of one angle, as polynomials (constants for special angles).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SinCos {
    pub sin: Poly,
    pub cos: Poly,
}

impl SinCos {
    /// The atoms `sin x`, `cos x`.
    pub fn of(angle: Angle) -> Result<SinCos, AlgebraError> {
        Ok(SinCos {
            sin: Poly::atom(Atom::sin(angle))?,
            cos: Poly::atom(Atom::cos(angle))?,
        })
    }

    /// The exact values at `k` quarter turns (k·90°).
    pub fn quarter_turns(k: i64) -> SinCos {
        let (s, c) = match k.rem_euclid(4) {
            0 => (0, 1),
            1 => (1, 0),
            2 => (0, -1),
            _ => (-1, 0),
        };
        SinCos {
            sin: Poly::constant(Rational::int(s)),
            cos: Poly::constant(Rational::int(c)),
        }
    }
}

impl std::fmt::Debug for Poly {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let symbols = super::Symbols::default();
        let shown = super::display::Display::new(self, super::Notation::Ascii, &symbols);
        write!(f, "Poly({shown})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Poly {
        s.parse().unwrap()
    }

    #[test]
    fn the_order_is_a_monomial_order_so_products_stay_sorted() {
        // A monomial that extends another comes first; higher powers first.
        let a = p("Θ̇₁ + Θ̇₁ s₂ + Θ̇₁ s₂² + Θ̇₂ + 1");
        let printed: Vec<String> = a
            .terms()
            .map(|t| format!("{:?}", t.factors().collect::<Vec<_>>()))
            .collect();
        assert_eq!(printed.len(), 5);
        let b = a.mul(&p("c₃")).unwrap();
        let c = Poly::from_terms(
            b.terms()
                .map(|t| (t.coef(), t.factors().collect::<Vec<_>>()))
                .collect::<Vec<_>>()
                .iter()
                .map(|(c, f)| (c.clone(), f.as_slice())),
        )
        .unwrap();
        // Re-sorting the product changes nothing: it was already canonical.
        assert_eq!(b, c);
    }

    /// τ's and C's sums: streams free of rates times distinct rate monomials are concatenated
    /// in the front-coded form; the sum equals the products added one by one, with equal
    /// multipliers (no concatenation) too.
    #[test]
    fn a_sum_of_products_by_distinct_rate_monomials_is_their_sum() {
        let streams = [
            "s₂ c₃ + 2 s₂ − 1/2",
            "s₂² c₃ − s₃ + 7",
            "c₂ s₃ + s₂ s₃",
            "3",
            "s₁ s₂ s₃ c₄ + s₁ s₂ s₃ + s₁ s₂ + s₁ − 5",
        ];
        let multipliers = ["Θ̇₁ Θ̇₂", "Θ̇₁²", "1/2 Θ̇₁", "1", "Θ̇₂ Θ̈₃"];
        for rotate in 0..multipliers.len() {
            for repeat in [false, true] {
                let pairs: Vec<(Poly, Poly)> = streams
                    .iter()
                    .enumerate()
                    .map(|(n, t)| {
                        let m = if repeat && n == 4 {
                            multipliers[rotate % multipliers.len()]
                        } else {
                            multipliers[(n + rotate) % multipliers.len()]
                        };
                        (p(t), p(m))
                    })
                    .collect();
                let refs: Vec<(&Poly, &Poly)> = pairs.iter().map(|(a, b)| (a, b)).collect();
                let mut by_hand = Poly::zero();
                for (a, b) in &pairs {
                    by_hand = by_hand.add(&a.mul(b).unwrap()).unwrap();
                }
                assert_eq!(
                    Poly::sum_of_products(&refs).unwrap(),
                    by_hand,
                    "{rotate} {repeat}"
                );
            }
        }
    }

    #[test]
    fn the_factor_count_is_every_terms_factors_shared_ones_included() {
        for text in [
            "0",
            "1",
            "Θ̇₁ s₂ c₃ + Θ̇₁ s₂ c₄ + Θ̇₁ s₂ + Θ̇₂ s₃² c₃ − 2",
            "Θ̇₁ Θ̇₂ s₂ s₃ c₄ + Θ̇₁ Θ̇₂ s₂ s₃ c₅ + Θ̇₁ Θ̇₂ s₂ + Θ̇₂² c₁ + 1/2 s₁",
        ] {
            let poly = p(text);
            let counted: usize = poly.terms().map(|t| t.factors().count()).sum();
            assert_eq!(poly.factor_count(), counted, "{text}");
        }
    }

    #[test]
    fn exact_division_gives_the_quotient_or_nothing() {
        // As polynomials: s₁² − c₂² is (s₁ − c₂)(s₁ + c₂), and no sin² + cos² = 1 is used.
        let q = p("s₁² − c₂²").div_exact(&p("s₁ − c₂")).unwrap();
        assert_eq!(q, Some(p("s₁ + c₂")));
        assert_eq!(p("s₁² + 1").div_exact(&p("s₁")).unwrap(), None);
        assert_eq!(p("s₁² + c₁²").div_exact(&p("s₁")).unwrap(), None);
        assert_eq!(
            p("s₁ c₂ + s₁").div_exact(&p("c₂ + 1")).unwrap(),
            Some(p("s₁"))
        );
        assert_eq!(p("3 s₁").div_exact(&p("6")).unwrap(), Some(p("1/2 s₁")));
        assert_eq!(p("s₁").div_exact(&Poly::zero()).unwrap(), None);
    }

    /// A small deterministic generator, so the cases are the same on every run.
    struct Lcg(u64);

    impl Lcg {
        fn below(&mut self, n: u64) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 33) % n
        }
    }

    /// A random polynomial over rates 1..=3 and the sines and cosines of θ_1..θ_`rows`.
    fn random_poly(rng: &mut Lcg, rows: u32, terms: u64) -> Poly {
        let mut list: Vec<(Rational, Vec<(Atom, u32)>)> = Vec::new();
        for _ in 0..rng.below(terms) + 1 {
            let mut factors = vec![(Atom::Rate(1 + rng.below(3) as u32), 1)];
            for row in 1..=rows {
                match rng.below(4) {
                    0 => factors.push((Atom::sin(Angle::Theta(row)), 1 + rng.below(2) as u32)),
                    1 => factors.push((Atom::cos(Angle::Theta(row)), 1)),
                    _ => {}
                }
            }
            if rng.below(5) == 0 {
                factors.clear();
            }
            list.push((Rational::int(rng.below(5) as i64 - 2), factors));
        }
        Poly::from_terms(list.iter().map(|(c, f)| (c.clone(), f.as_slice()))).unwrap()
    }

    #[test]
    fn front_coding_round_trips_and_is_unique() {
        let mut rng = Lcg(7);
        for _ in 0..300 {
            let a = random_poly(&mut rng, 4, 30);
            let flat = a.decode().unwrap();
            assert_eq!(Poly::encode(&flat).unwrap(), a);
            // Rebuilding term by term gives the same encoding, so `==` is equality.
            let terms: Vec<Term> = a.terms().collect();
            let rebuilt = Poly::from_terms(
                terms
                    .iter()
                    .map(|t| (t.coef(), t.factors().collect::<Vec<_>>()))
                    .collect::<Vec<_>>()
                    .iter()
                    .map(|(c, f)| (c.clone(), f.as_slice())),
            )
            .unwrap();
            assert_eq!(rebuilt, a);
            for k in 1..a.len() {
                assert_eq!(
                    a.spans[k].shared as usize,
                    common_prefix(&terms[k - 1].factors, &terms[k].factors)
                );
            }
        }
    }

    #[test]
    fn equal_polynomials_are_equal_whatever_their_coefficients_went_through() {
        let mut rng = Lcg(3);
        let big = Rational::int(i64::from(i32::MAX) + 1);
        let half = Rational::new(1, 2).unwrap();
        for _ in 0..200 {
            let a = random_poly(&mut rng, 3, 20);
            // Through rational and wide coefficients and back: the same encoding.
            assert_eq!(
                a.scale(half.clone())
                    .unwrap()
                    .scale(Rational::int(2))
                    .unwrap(),
                a
            );
            let wide = a.scale(big.clone()).unwrap();
            assert_eq!(
                wide.scale(Rational::new(1, i64::from(i32::MAX) + 1).unwrap())
                    .unwrap(),
                a
            );
            assert_eq!(wide.sub(&wide).unwrap(), Poly::zero());
            // A sum that passes through a wide coefficient and comes back.
            let back = a.add(&wide).unwrap().sub(&wide).unwrap();
            assert_eq!(back, a);
            if !a.is_zero() {
                assert_ne!(wide, a);
                let first = wide.terms().next().map(|t| t.coef());
                assert_eq!(
                    first,
                    a.terms()
                        .next()
                        .map(|t| t.coef().checked_mul(&big).unwrap())
                );
            }
        }
    }

    #[test]
    fn the_front_coded_merge_equals_multiplying_and_adding() {
        let mut rng = Lcg(11);
        // Multipliers over rows after the streams' rows, constants included, some repeated
        // or negated so that products coincide and cancel.
        let multipliers = [
            p("c₅"),
            p("s₅"),
            p("-s₅"),
            p("2 s₅ cα₅"),
            p("-1"),
            p("1/2"),
            p("s₅ s₆"),
            p("s₅² c₆"),
        ];
        for case in 0..400 {
            let pool: Vec<Poly> = (0..3).map(|_| random_poly(&mut rng, 3, 40)).collect();
            let streams = 1 + rng.below(5) as usize;
            let pairs: Vec<(&Poly, &Poly)> = (0..streams)
                .map(|_| {
                    let m = &multipliers[rng.below(multipliers.len() as u64) as usize];
                    (&pool[rng.below(3) as usize], m)
                })
                .collect();
            let merged = Poly::sum_of_products(&pairs).unwrap();
            let mut expected = Poly::zero();
            for (a, m) in &pairs {
                expected = expected.add(&a.mul(m).unwrap()).unwrap();
            }
            assert_eq!(merged, expected, "case {case}");
        }
    }
}
