//! The working form of a polynomial for general operations: every term's whole factor run, flat.
//!
//! A [`Poly`](super::Poly) stores each run front-coded against the run before it, which
//! halves the memory of the recursions but gives no random access. Sorting, general
//! products and merges of several-term multipliers decode into a [`Flat`], work on whole
//! runs, and encode the result back. The recursion's hot path never comes here.

use std::cmp::Ordering;

use super::AlgebraError;
use super::atom::{Atom, Factor, MAX_POW};
use super::rational::{Overflow, Rational};

/// The print and storage order of two monomials (sorted factor runs): at the first
/// difference the smaller atom, or the higher power of the same atom, comes first;
/// a monomial that extends another comes before it.
pub(super) fn cmp_monomials(a: &[Factor], b: &[Factor]) -> Ordering {
    cmp_from(a, b, 0).0
}

/// [`cmp_monomials`] of two runs known to agree on their first `from` factors, and the
/// length of their longest common prefix.
pub(super) fn cmp_from(a: &[Factor], b: &[Factor], from: usize) -> (Ordering, usize) {
    let n = a.len().min(b.len());
    match a[from..n].iter().zip(&b[from..n]).position(|(x, y)| x != y) {
        Some(i) => {
            let (x, y) = (a[from + i], b[from + i]);
            let order = match x.atom_key().cmp(&y.atom_key()) {
                Ordering::Equal => y.pow().cmp(&x.pow()),
                other => other,
            };
            (order, from + i)
        }
        None => (b.len().cmp(&a.len()), n),
    }
}

/// The length of the longest common prefix of two runs.
pub(super) fn common_prefix(a: &[Factor], b: &[Factor]) -> usize {
    a.iter().zip(b).take_while(|(x, y)| x == y).count()
}

/// Appends the product of two monomials (a merge of sorted factor runs) to `out`.
pub(super) fn push_product(
    a: &[Factor],
    b: &[Factor],
    out: &mut Vec<Factor>,
) -> Result<(), AlgebraError> {
    if b.len() == 1 {
        // One factor: find its place and copy the two halves around it.
        let key = b[0].atom_key();
        let at = a.partition_point(|f| f.atom_key() < key);
        out.extend_from_slice(&a[..at]);
        match a.get(at) {
            Some(f) if f.atom_key() == key => {
                let pow = f.pow() + b[0].pow();
                if pow > MAX_POW {
                    return Err(AlgebraError::PowerOverflow);
                }
                out.push(Factor(key | pow));
                out.extend_from_slice(&a[at + 1..]);
            }
            _ => {
                out.push(b[0]);
                out.extend_from_slice(&a[at..]);
            }
        }
        return Ok(());
    }
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].atom_key().cmp(&b[j].atom_key()) {
            Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            Ordering::Equal => {
                let pow = a[i].pow() + b[j].pow();
                if pow > MAX_POW {
                    return Err(AlgebraError::PowerOverflow);
                }
                out.push(Factor(a[i].atom_key() | pow));
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    Ok(())
}

/// A sorted factor run from `(atom, pow)` pairs in any order; zero powers vanish.
pub(super) fn factors_of(pairs: &[(Atom, u32)]) -> Result<Vec<Factor>, AlgebraError> {
    let mut factors = Vec::with_capacity(pairs.len());
    for &(atom, pow) in pairs {
        if pow == 0 {
            continue;
        }
        let key = atom.key().ok_or(AlgebraError::IndexOutOfRange)?;
        if pow > MAX_POW {
            return Err(AlgebraError::PowerOverflow);
        }
        factors.push(Factor(key | pow));
    }
    factors.sort_unstable();
    let mut merged: Vec<Factor> = Vec::with_capacity(factors.len());
    for f in factors {
        match merged.last_mut() {
            Some(last) if last.atom_key() == f.atom_key() => {
                let pow = last.pow() + f.pow();
                if pow > MAX_POW {
                    return Err(AlgebraError::PowerOverflow);
                }
                *last = Factor(f.atom_key() | pow);
            }
            _ => merged.push(f),
        }
    }
    Ok(merged)
}

/// Terms with whole factor runs, flat.
///
/// Canonical (terms strictly sorted by [`cmp_monomials`], sorted runs, no zero
/// coefficient) when it comes out of [`Flat::canonical`] or an operation on canonical
/// inputs; raw while a [`Builder`] fills it.
#[derive(Clone, Default, Debug)]
pub(super) struct Flat {
    pub(super) coefs: Vec<Rational>,
    /// `ends[k]`: the end of term k's factor run in `factors` (it starts at `ends[k-1]`).
    pub(super) ends: Vec<u32>,
    pub(super) factors: Vec<Factor>,
}

/// Builds a flat term list term by term.
pub(super) struct Builder {
    flat: Flat,
}

impl Builder {
    pub(super) fn with_capacity(terms: usize, factors: usize) -> Builder {
        let flat = Flat {
            coefs: Vec::with_capacity(terms),
            ends: Vec::with_capacity(terms),
            factors: Vec::with_capacity(factors),
        };
        Builder { flat }
    }

    /// Ends the term whose factors were just pushed onto `factors()`.
    fn close(&mut self, coef: Rational) -> Result<(), AlgebraError> {
        let end = u32::try_from(self.flat.factors.len()).map_err(|_| AlgebraError::TooLarge)?;
        self.flat.coefs.push(coef);
        self.flat.ends.push(end);
        Ok(())
    }

    fn factors(&mut self) -> &mut Vec<Factor> {
        &mut self.flat.factors
    }

    pub(super) fn push(&mut self, factors: &[Factor], coef: Rational) -> Result<(), AlgebraError> {
        self.flat.factors.extend_from_slice(factors);
        self.close(coef)
    }

    pub(super) fn finish(self) -> Flat {
        self.flat
    }
}

impl Flat {
    pub(super) fn len(&self) -> usize {
        self.coefs.len()
    }

    pub(super) fn run(&self, k: usize) -> &[Factor] {
        let start = if k == 0 { 0 } else { self.ends[k - 1] as usize };
        &self.factors[start..self.ends[k] as usize]
    }

    /// Sorts and combines terms that may be out of order or repeated.
    pub(super) fn canonical(self) -> Result<Flat, AlgebraError> {
        let mut order: Vec<usize> = (0..self.coefs.len()).collect();
        order.sort_by(|&a, &b| cmp_monomials(self.run(a), self.run(b)));
        let mut out = Builder::with_capacity(self.coefs.len(), self.factors.len());
        let mut k = 0;
        while k < order.len() {
            let run = self.run(order[k]);
            let mut coef = self.coefs[order[k]].clone();
            let mut next = k + 1;
            while next < order.len() && self.run(order[next]) == run {
                coef = coef.checked_add(self.coefs[order[next]].clone())?;
                next += 1;
            }
            if !coef.is_zero() {
                out.push(run, coef)?;
            }
            k = next;
        }
        Ok(out.finish())
    }

    /// `self ± other` as a linear merge of two sorted term lists.
    pub(super) fn merge(&self, other: &Flat, negate_other: bool) -> Result<Flat, AlgebraError> {
        let sign = |c: Rational| -> Result<Rational, Overflow> {
            if negate_other { c.checked_neg() } else { Ok(c) }
        };
        let (n, m) = (self.len(), other.len());
        let mut out = Builder::with_capacity(n + m, self.factors.len() + other.factors.len());
        let (mut i, mut j) = (0, 0);
        while i < n && j < m {
            let (a, b) = (self.run(i), other.run(j));
            match cmp_monomials(a, b) {
                Ordering::Less => {
                    out.push(a, self.coefs[i].clone())?;
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b, sign(other.coefs[j].clone())?)?;
                    j += 1;
                }
                Ordering::Equal => {
                    let c = self.coefs[i].checked_add(sign(other.coefs[j].clone())?)?;
                    if !c.is_zero() {
                        out.push(a, c)?;
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        for k in i..n {
            out.push(self.run(k), self.coefs[k].clone())?;
        }
        for k in j..m {
            out.push(other.run(k), sign(other.coefs[k].clone())?)?;
        }
        Ok(out.finish())
    }

    /// The product of two canonical term lists.
    pub(super) fn mul(&self, other: &Flat) -> Result<Flat, AlgebraError> {
        if self.len() == 0 || other.len() == 0 {
            return Ok(Flat::default());
        }
        let (big, small) = if other.len() <= self.len() {
            (self, other)
        } else {
            (other, self)
        };
        if small.len() == 1 {
            // The order is a monomial order: a product with one monomial stays sorted
            // and distinct, so this is one pass with no sort.
            let (run, c) = (small.run(0), small.coefs[0].clone());
            let mut out =
                Builder::with_capacity(big.len(), big.factors.len() + big.len() * run.len());
            for k in 0..big.len() {
                push_product(big.run(k), run, out.factors())?;
                out.close(big.coefs[k].checked_mul(&c)?)?;
            }
            return Ok(out.finish());
        }
        let mut raw = Builder::with_capacity(
            big.len() * small.len(),
            big.factors.len() * small.len() + small.factors.len() * big.len(),
        );
        for i in 0..self.len() {
            for j in 0..other.len() {
                push_product(self.run(i), other.run(j), raw.factors())?;
                raw.close(self.coefs[i].checked_mul(other.coefs[j].clone())?)?;
            }
        }
        raw.finish().canonical()
    }

    /// `Σ_r p_r · m_r` for canonical `p_r` and single-term `m_r` (given as its run and
    /// coefficient), in one merge of the product streams: each stays sorted (a monomial
    /// order), and only the head of each is built.
    /// `Σ_r p_r · m_r` when the products of different streams never meet and, taken in
    /// the order of their first terms, each stream's products all come before the next
    /// one's (C_kj = Σ_i E_i q̇_i, each stream carrying its own rate): their concatenation,
    /// with no comparison per term. `None` when the streams interleave.
    pub(super) fn concatenated_monomial_products(
        streams: &[(&Flat, &[Factor], Rational)],
    ) -> Result<Option<Flat>, AlgebraError> {
        let mut bounds: Vec<(Vec<Factor>, Vec<Factor>, usize)> = Vec::with_capacity(streams.len());
        for (r, (p, run, _)) in streams.iter().enumerate() {
            if p.len() == 0 {
                continue;
            }
            let (mut first, mut last) = (Vec::new(), Vec::new());
            push_product(p.run(0), run, &mut first)?;
            push_product(p.run(p.len() - 1), run, &mut last)?;
            bounds.push((first, last, r));
        }
        bounds.sort_by(|a, b| cmp_monomials(&a.0, &b.0));
        if bounds
            .windows(2)
            .any(|w| cmp_monomials(&w[0].1, &w[1].0) != Ordering::Less)
        {
            return Ok(None);
        }
        let terms: usize = streams.iter().map(|s| s.0.len()).sum();
        let factors: usize = streams
            .iter()
            .map(|s| s.0.factors.len() + s.0.len() * s.1.len())
            .sum();
        let mut out = Builder::with_capacity(terms, factors);
        for (_, _, r) in &bounds {
            let (p, run, c) = &streams[*r];
            for k in 0..p.len() {
                push_product(p.run(k), run, out.factors())?;
                out.close(p.coefs[k].checked_mul(c)?)?;
            }
        }
        Ok(Some(out.finish()))
    }

    pub(super) fn sum_of_monomial_products(
        streams: &[(&Flat, &[Factor], Rational)],
    ) -> Result<Flat, AlgebraError> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        /// A stream's head product, smallest first by the monomial order.
        struct Head(Vec<Factor>, usize);
        impl PartialEq for Head {
            fn eq(&self, other: &Self) -> bool {
                self.cmp(other) == Ordering::Equal
            }
        }
        impl Eq for Head {}
        impl PartialOrd for Head {
            fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
                Some(self.cmp(other))
            }
        }
        impl Ord for Head {
            fn cmp(&self, other: &Self) -> Ordering {
                cmp_monomials(&self.0, &other.0).then(self.1.cmp(&other.1))
            }
        }
        let terms: usize = streams.iter().map(|s| s.0.len()).sum();
        let factors: usize = streams
            .iter()
            .map(|s| s.0.factors.len() + s.0.len() * s.1.len())
            .sum();
        let mut out = Builder::with_capacity(terms, factors);
        let mut pos = vec![0usize; streams.len()];
        // The product of stream r's term k, into `run` (emptied first).
        let product = |r: usize, k: usize, run: &mut Vec<Factor>| -> Result<(), AlgebraError> {
            let (p, mult, _) = streams[r];
            run.clear();
            push_product(p.run(k), mult, run)
        };
        let mut heap: BinaryHeap<Reverse<Head>> = BinaryHeap::with_capacity(streams.len());
        for (r, s) in streams.iter().enumerate() {
            if s.0.len() > 0 {
                let mut run = Vec::new();
                product(r, 0, &mut run)?;
                heap.push(Reverse(Head(run, r)));
            }
        }
        // Takes stream r's head's coefficient and moves it on, back into the heap if it has
        // more.
        let take = |heap: &mut BinaryHeap<Reverse<Head>>,
                    Head(mut run, r): Head,
                    pos: &mut [usize]|
         -> Result<Rational, AlgebraError> {
            let (p, _, c) = &streams[r];
            let coef = p.coefs[pos[r]].checked_mul(c)?;
            pos[r] += 1;
            if pos[r] < p.len() {
                product(r, pos[r], &mut run)?;
                heap.push(Reverse(Head(run, r)));
            }
            Ok(coef)
        };
        while let Some(Reverse(head)) = heap.pop() {
            // Copy the smallest into the output first, then fold in every equal head.
            let mark = out.flat.factors.len();
            out.flat.factors.extend_from_slice(&head.0);
            let mut coef = take(&mut heap, head, &mut pos)?;
            while heap
                .peek()
                .is_some_and(|Reverse(h)| h.0 == out.flat.factors[mark..])
            {
                let Some(Reverse(h)) = heap.pop() else { break };
                coef = coef.checked_add(take(&mut heap, h, &mut pos)?)?;
            }
            if coef.is_zero() {
                out.flat.factors.truncate(mark);
            } else {
                out.close(coef)?;
            }
        }
        Ok(out.finish())
    }
}
