//! Exact rational numbers on 128-bit integers that refuse to overflow silently.

use std::borrow::Borrow;
use std::cmp::Ordering;
use std::fmt;

/// Exact arithmetic left the range of 128-bit integers.
///
/// Every operation that could overflow returns this instead of wrapping, so a
/// printed coefficient is either exact or not printed at all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overflow;

impl fmt::Display for Overflow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("exact arithmetic overflowed: a coefficient does not fit in 128-bit integers")
    }
}

impl std::error::Error for Overflow {}

/// A rational number `num/den` in lowest terms with `den > 0`.
///
/// The fields are private so that every value is canonical: `==` is numeric
/// equality and `Hash`/`Ord` agree with it.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

/// The greatest common divisor, by Stein's binary algorithm (shifts and subtractions: a
/// 128-bit remainder is a slow library call), on 64 bits whenever both fit.
fn gcd(a: u128, b: u128) -> u128 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    if let (Ok(a), Ok(b)) = (u64::try_from(a), u64::try_from(b)) {
        return u128::from(gcd64(a, b));
    }
    let shift = (a | b).trailing_zeros();
    let (mut a, mut b) = (a >> a.trailing_zeros(), b);
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

fn gcd64(a: u64, b: u64) -> u64 {
    // A power of two on either side (1 included: an integer's denominator, a unit
    // numerator, the ½ of the Christoffel symbols) needs no loop.
    if b.is_power_of_two() || a.is_power_of_two() {
        return 1 << a.trailing_zeros().min(b.trailing_zeros());
    }
    let shift = (a | b).trailing_zeros();
    let (mut a, mut b) = (a >> a.trailing_zeros(), b);
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

impl Rational {
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    pub const ONE: Rational = Rational { num: 1, den: 1 };
    pub const MINUS_ONE: Rational = Rational { num: -1, den: 1 };

    /// The integer `n`.
    pub const fn int(n: i64) -> Rational {
        Rational {
            num: n as i128,
            den: 1,
        }
    }

    /// `num/den` reduced to lowest terms; an error when `den == 0` or the
    /// reduced value does not fit (only `i64::MIN` can cause that).
    pub fn new(num: i64, den: i64) -> Result<Rational, Overflow> {
        if den == 0 {
            return Err(Overflow);
        }
        Self::reduce(i128::from(num), i128::from(den))
    }

    /// `num/den` on 128-bit integers, reduced; an error when `den == 0`.
    pub fn from_i128(num: i128, den: i128) -> Result<Rational, Overflow> {
        if den == 0 {
            return Err(Overflow);
        }
        Self::reduce(num, den)
    }

    fn reduce(num: i128, den: i128) -> Result<Rational, Overflow> {
        // An integer is reduced already (and the 128-bit divisions by 1 are slow).
        if den == 1 {
            return if num == i128::MIN {
                Err(Overflow)
            } else {
                Ok(Rational { num, den })
            };
        }
        let (num, den) = if den < 0 {
            (
                num.checked_neg().ok_or(Overflow)?,
                den.checked_neg().ok_or(Overflow)?,
            )
        } else {
            (num, den)
        };
        // i128::MIN is refused, so that negation never overflows later.
        if num == i128::MIN {
            return Err(Overflow);
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs()).max(1) as i128;
        Ok(Rational {
            num: num / g,
            den: den / g,
        })
    }

    pub fn numer(&self) -> i128 {
        self.num
    }

    pub fn denom(&self) -> i128 {
        self.den
    }

    pub fn is_zero(&self) -> bool {
        self.num == 0
    }

    pub fn is_one(&self) -> bool {
        self.num == 1 && self.den == 1
    }

    pub fn is_negative(&self) -> bool {
        self.num < 0
    }

    pub fn is_integer(&self) -> bool {
        self.den == 1
    }

    pub fn abs(&self) -> Result<Rational, Overflow> {
        if self.num < 0 {
            self.checked_neg()
        } else {
            Ok(self.clone())
        }
    }

    pub fn checked_neg(&self) -> Result<Rational, Overflow> {
        Ok(Rational {
            num: self.num.checked_neg().ok_or(Overflow)?,
            den: self.den,
        })
    }

    pub fn checked_add(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        let other = other.borrow();
        if self.den == 1 && other.den == 1 {
            return Self::reduce(self.num.checked_add(other.num).ok_or(Overflow)?, 1);
        }
        // a/b + c/d over the least common denominator b·(d/g), g = gcd(b, d).
        let g = gcd(self.den as u128, other.den as u128) as i128;
        let (bg, dg) = (self.den / g, other.den / g);
        let num = self
            .num
            .checked_mul(dg)
            .and_then(|x| other.num.checked_mul(bg).and_then(|y| x.checked_add(y)))
            .ok_or(Overflow)?;
        let den = self.den.checked_mul(dg).ok_or(Overflow)?;
        Self::reduce(num, den)
    }

    pub fn checked_sub(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        self.checked_add(other.borrow().checked_neg()?)
    }

    pub fn checked_mul(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        let other = other.borrow();
        // Times one, the most common product of all (a stream's multiplier q̇_j, ∂ of s_j).
        if *other == Rational::ONE {
            return Ok(self.clone());
        }
        if *self == Rational::ONE {
            return Ok(other.clone());
        }
        if self.den == 1 && other.den == 1 {
            return Self::reduce(self.num.checked_mul(other.num).ok_or(Overflow)?, 1);
        }
        if let (Ok(a), Ok(b), Ok(c), Ok(d)) = (
            i64::try_from(self.num),
            i64::try_from(self.den),
            i64::try_from(other.num),
            i64::try_from(other.den),
        ) {
            // The same on 64-bit words: the common case, without 128-bit divisions.
            if a == 0 || c == 0 {
                return Ok(Rational::ZERO);
            }
            let g1 = gcd64(a.unsigned_abs(), d as u64) as i64;
            let g2 = gcd64(c.unsigned_abs(), b as u64) as i64;
            let num = i128::from(a / g1) * i128::from(c / g2);
            let den = i128::from(b / g2) * i128::from(d / g1);
            return Ok(Rational { num, den });
        }
        // Cross-cancel first, so that the products stay as small as the result.
        let g1 = gcd(self.num.unsigned_abs(), other.den as u128).max(1) as i128;
        let g2 = gcd(other.num.unsigned_abs(), self.den as u128).max(1) as i128;
        let num = (self.num / g1)
            .checked_mul(other.num / g2)
            .ok_or(Overflow)?;
        let den = (self.den / g2)
            .checked_mul(other.den / g1)
            .ok_or(Overflow)?;
        // Both factors were in lowest terms and the cross factors are cancelled, so the
        // product is too; only i128::MIN stays refused, and zero is 0/1.
        if num == 0 {
            return Ok(Rational::ZERO);
        }
        if num == i128::MIN {
            return Err(Overflow);
        }
        Ok(Rational { num, den })
    }

    pub fn checked_div(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        let other = other.borrow();
        if other.num == 0 {
            return Err(Overflow);
        }
        let inverse = Self::reduce(other.den, other.num)?;
        self.checked_mul(inverse)
    }

    pub fn to_f64(&self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

impl Default for Rational {
    fn default() -> Rational {
        Rational::ZERO
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        // The sign decides first; equal signs compare by a/b − c/d, which a wide product
        // would overflow on 128-bit numbers: compare as f64 and settle ties exactly.
        match self.num.signum().cmp(&other.num.signum()) {
            Ordering::Equal => {}
            unequal => return unequal,
        }
        match (
            self.num.checked_mul(other.den),
            other.num.checked_mul(self.den),
        ) {
            (Some(a), Some(b)) => a.cmp(&b),
            _ => self
                .to_f64()
                .partial_cmp(&other.to_f64())
                .unwrap_or(Ordering::Equal)
                .then_with(|| {
                    self.checked_sub(other)
                        .map_or(Ordering::Equal, |d| d.num.signum().cmp(&0))
                }),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// `p` or `p/q`, the form JSON's `coef` uses.
impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn binary_gcd_agrees_with_euclid_and_products_stay_in_lowest_terms() {
        fn euclid(mut a: u128, mut b: u128) -> u128 {
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        }
        let mut x: u128 = 0x9e37_79b9_7f4a_7c15_f39c_c060_5ced_c834;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for k in 0..2000u32 {
            // Mixed sizes: both 64-bit, one or both wider, shared powers of two, zeros.
            let (a, b) = (next() >> (k % 100), next() >> ((k * 7) % 120));
            let (a, b) = if k % 11 == 0 {
                (a << 5, b << 9)
            } else {
                (a, b)
            };
            let (a, b) = if k % 97 == 0 { (0, b) } else { (a, b) };
            assert_eq!(gcd(a, b), euclid(a, b), "{a} {b}");
            // Powers of two (1 among them) on either side, the shortcut's cases.
            let p = 1u128 << (k % 64);
            let small = a % (1 << 60);
            assert_eq!(gcd(small, p), euclid(small, p), "{small} {p}");
            assert_eq!(gcd(p, small), euclid(p, small), "{p} {small}");
        }
        for (a, b, c, d) in [(0, 3, 5, 7), (4, 9, 3, 8), (-6, 35, 14, 9), (7, 1, 0, 1)] {
            let p = Rational::new(a, b)
                .unwrap()
                .checked_mul(Rational::new(c, d).unwrap())
                .unwrap();
            let q =
                Rational::from_i128(i128::from(a) * i128::from(c), i128::from(b) * i128::from(d))
                    .unwrap();
            assert_eq!(p, q);
            assert_eq!((p.numer(), p.denom()), (q.numer(), q.denom()));
        }
    }

    use super::*;

    fn r(n: i64, d: i64) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn construction_reduces_to_lowest_terms_with_positive_denominator() {
        assert_eq!(r(2, 4), r(1, 2));
        assert_eq!(r(3, -6), r(-1, 2));
        assert_eq!(r(-3, -6).to_string(), "1/2");
        assert_eq!(r(0, -5), Rational::ZERO);
        assert_eq!(r(6, 3).to_string(), "2");
    }

    #[test]
    fn field_operations_are_exact() {
        assert_eq!(r(1, 2).checked_add(r(1, 3)).unwrap(), r(5, 6));
        assert_eq!(r(1, 2).checked_sub(r(1, 2)).unwrap(), Rational::ZERO);
        assert_eq!(r(2, 3).checked_mul(r(3, 4)).unwrap(), r(1, 2));
        assert_eq!(r(2, 3).checked_div(r(4, 3)).unwrap(), r(1, 2));
        assert!(r(1, 3) < r(1, 2));
    }

    #[test]
    fn overflow_is_an_error_not_a_wrap() {
        let big = Rational::int(i64::MAX)
            .checked_mul(Rational::int(i64::MAX))
            .unwrap();
        let huge = big.checked_mul(Rational::int(2)).unwrap();
        assert_eq!(huge.checked_add(&huge), Err(Overflow));
        assert_eq!(huge.checked_mul(Rational::int(4)), Err(Overflow));
        let tiny = Rational::ONE.checked_div(&huge).unwrap();
        assert_eq!(tiny.checked_mul(r(1, 4)), Err(Overflow));
        assert_eq!(Rational::new(1, 0), Err(Overflow));
        assert_eq!(Rational::ONE.checked_div(Rational::ZERO), Err(Overflow));
    }

    #[test]
    fn past_64_bits_stays_exact() {
        // 10^-20 + 10^-20 = 2·10^-20: denominators past 64 bits, exact.
        let e = r(1, 10_000_000_000)
            .checked_mul(r(1, 10_000_000_000))
            .unwrap();
        assert_eq!(
            e.checked_add(&e).unwrap(),
            r(1, 5_000_000_000)
                .checked_mul(r(1, 10_000_000_000))
                .unwrap()
        );
        assert_eq!(e.denom(), 100_000_000_000_000_000_000);
        // Cross-cancelling keeps products of large fractions exact.
        let x = r(1 << 62, 3);
        assert_eq!(x.clone().checked_add(x).unwrap().numer(), 1 << 63);
        assert!(e < r(1, 3) && r(-1, 3) < e);
        assert_eq!(huge_cmp(), Ordering::Less);
    }

    fn huge_cmp() -> Ordering {
        let big = Rational::int(i64::MAX)
            .checked_mul(Rational::int(i64::MAX))
            .unwrap();
        let a = big.checked_div(Rational::int(3)).unwrap();
        let b = big.checked_div(Rational::int(2)).unwrap();
        a.cmp(&b)
    }
}
