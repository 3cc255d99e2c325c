//! The coefficient column of a polynomial: 32-bit integers while every coefficient is one.
//!
//! The recursions' coefficients are almost always ±1, so storing them as exact
//! rationals (16 bytes) would be most of a term's memory. A [`Coefs`] holds 4-byte
//! integers until a coefficient does not fit, and then switches to rationals for good.

use super::rational::Rational;

/// Invariant: `Small` exactly when every coefficient is an integer that fits in `i32`,
/// so the derived `==` and `Hash` agree with the values.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(super) enum Coefs {
    Small(Vec<i32>),
    Exact(Vec<Rational>),
}

impl Default for Coefs {
    fn default() -> Self {
        Coefs::Small(Vec::new())
    }
}

#[inline]
fn small(c: Rational) -> Option<i32> {
    match c.small_parts() {
        Some((num, 1)) => i32::try_from(num).ok(),
        _ => None,
    }
}

impl Coefs {
    pub(super) fn with_capacity(n: usize) -> Coefs {
        Coefs::Small(Vec::with_capacity(n))
    }

    pub(super) fn from_single(c: Rational) -> Coefs {
        let mut coefs = Coefs::with_capacity(1);
        coefs.push(c);
        coefs
    }

    pub(super) fn len(&self) -> usize {
        match self {
            Coefs::Small(v) => v.len(),
            Coefs::Exact(v) => v.len(),
        }
    }

    pub(super) fn is_empty(&self) -> bool {
        self.len() == 0
    }

    #[inline]
    pub(super) fn get(&self, k: usize) -> Option<Rational> {
        match self {
            Coefs::Small(v) => v.get(k).map(|&c| Rational::int(i64::from(c))),
            Coefs::Exact(v) => v.get(k).cloned(),
        }
    }

    #[inline]
    pub(super) fn push(&mut self, c: Rational) {
        match (&mut *self, small(c.clone())) {
            (Coefs::Small(v), Some(c)) => v.push(c),
            (Coefs::Exact(v), _) => v.push(c),
            (Coefs::Small(_), None) => self.widen(c),
        }
    }

    /// Switches to rationals for good, at the first coefficient that is not small.
    #[cold]
    fn widen(&mut self, c: Rational) {
        if let Coefs::Small(v) = self {
            let mut exact: Vec<Rational> = Vec::with_capacity(v.capacity().max(1));
            exact.extend(v.iter().map(|&c| Rational::int(i64::from(c))));
            exact.push(c);
            *self = Coefs::Exact(exact);
        }
    }

    pub(super) fn iter(&self) -> impl Iterator<Item = Rational> + '_ {
        (0..self.len()).filter_map(|k| self.get(k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_exactly_while_every_coefficient_fits() {
        let mut a = Coefs::default();
        a.push(Rational::int(-1));
        a.push(Rational::int(i64::from(i32::MAX)));
        assert!(matches!(a, Coefs::Small(_)));
        a.push(Rational::int(i64::from(i32::MAX) + 1));
        assert!(matches!(a, Coefs::Exact(_)));
        let values: Vec<Rational> = a.iter().collect();
        assert_eq!(values[0], Rational::int(-1));
        assert_eq!(values[2], Rational::int(2_147_483_648));
        let mut b = Coefs::default();
        b.push(Rational::new(1, 2).unwrap());
        assert!(matches!(b, Coefs::Exact(_)));
    }
}
