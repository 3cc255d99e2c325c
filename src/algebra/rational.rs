//! Exact rational numbers of any size: two 128-bit integers while a value fits them (every
//! operation's fast path), big integers only for a value that does not.

use std::borrow::Borrow;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering as AtomicOrdering};
use std::sync::{LazyLock, Mutex, OnceLock};

use num_bigint::{BigInt, BigUint};
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Exact arithmetic could not go on: a coefficient would pass [`MAX_BITS`] bits in its
/// numerator or denominator (about 19 700 decimal digits), or a division by zero.
///
/// No value is ever rounded or wrapped: a printed coefficient is exact or not printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overflow;

/// The most bits a coefficient's numerator or denominator may take: a bound on the digits
/// alone (a million-digit numerator is refused), far past what a mechanism's decimals need.
pub const MAX_BITS: u64 = 1 << 16;

impl fmt::Display for Overflow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "exact arithmetic stopped: a coefficient would pass 65 536 bits (about 19 700 digits)",
        )
    }
}

impl std::error::Error for Overflow {}

/// A rational number `num/den` in lowest terms with `den > 0`.
///
/// The fields are private so that every value is canonical: a value that fits two i128
/// (the numerator above `i128::MIN`) is held in them; any other is interned in [`ARENA`]
/// and held as `den == 0` with `num` its index there. Interning gives an equal value the
/// same index, so `==` is numeric equality and `Hash`/`Ord` agree with it; and a value is
/// two integers, with nothing to drop, whatever its size: the small path costs what it
/// did before big integers existed.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

/// Every big value made so far, each once, for the life of the process: a value is an index.
/// What a derivation leaves here is bounded by its terms (`--max-terms`) and each value by
/// [`MAX_BITS`].
///
/// Reading a value takes no lock (the threads of a derivation read big values all the
/// time): slot i lives in a chunk that is allocated once and never moves, and is written
/// once, before its index is handed out. Interning locks one of [`SHARDS`] maps, chosen by
/// the value's hash, so that threads making different values seldom wait for each other.
struct Arena {
    /// Chunk k holds `FIRST_CHUNK << k` slots, from index `FIRST_CHUNK · (2^k − 1)` on.
    chunks: [OnceLock<Box<[OnceLock<Big>]>>; CHUNKS],
    next: AtomicUsize,
    shards: [Mutex<HashMap<&'static Big, usize>>; SHARDS],
}

const FIRST_CHUNK: usize = 1024;
/// Room for FIRST_CHUNK · (2⁴⁰ − 1) values: memory runs out long before.
const CHUNKS: usize = 40;
const SHARDS: usize = 16;

static ARENA: LazyLock<Arena> = LazyLock::new(|| Arena {
    chunks: std::array::from_fn(|_| OnceLock::new()),
    next: AtomicUsize::new(0),
    shards: std::array::from_fn(|_| Mutex::new(HashMap::new())),
});

impl Arena {
    /// The slot of index `at`, its chunk allocated on first use.
    fn slot(&'static self, at: usize) -> &'static OnceLock<Big> {
        let run = at / FIRST_CHUNK + 1;
        let k = (usize::BITS - 1 - run.leading_zeros()) as usize;
        let offset = at - FIRST_CHUNK * ((1 << k) - 1);
        let chunk = self.chunks[k].get_or_init(|| {
            (0..FIRST_CHUNK << k)
                .map(|_| OnceLock::new())
                .collect::<Vec<_>>()
                .into_boxed_slice()
        });
        &chunk[offset]
    }
}

/// The interned value `big`.
fn intern(big: Big) -> Rational {
    let arena: &'static Arena = &ARENA;
    // The shard by the low words of the parts, mixed (the map hashes the whole value).
    let low = |n: &BigInt| n.iter_u64_digits().next().unwrap_or(0);
    let mixed = (low(&big.num) ^ low(&big.den).rotate_left(29)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    let mut shard = arena.shards[(mixed >> 60) as usize % SHARDS]
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    let at = match shard.get(&big) {
        Some(&at) => at,
        None => {
            let at = arena.next.fetch_add(1, AtomicOrdering::Relaxed);
            let slot = arena.slot(at);
            // The index is new, so its slot is empty.
            let _ = slot.set(big);
            let stored = slot.get().expect("the slot was just set");
            shard.insert(stored, at);
            at
        }
    };
    Rational {
        num: at as i128,
        den: 0,
    }
}

/// A value's numerator and denominator as big integers, borrowed from the arena when it is
/// big (no copy of its digits) and made when it is small.
enum Parts {
    Small(BigInt, BigInt),
    Big(&'static Big),
}

impl Parts {
    fn num(&self) -> &BigInt {
        match self {
            Parts::Small(n, _) => n,
            Parts::Big(b) => &b.num,
        }
    }

    fn den(&self) -> &BigInt {
        match self {
            Parts::Small(_, d) => d,
            Parts::Big(b) => &b.den,
        }
    }
}

/// `n / g`, without a division (or a copy) when `g` is 1, as it mostly is.
fn divided<'a>(n: &'a BigInt, g: &BigInt) -> std::borrow::Cow<'a, BigInt> {
    match g.is_one() {
        true => std::borrow::Cow::Borrowed(n),
        false => std::borrow::Cow::Owned(n / g),
    }
}

/// A value too large for [`Rational`]'s small fields, reduced, with `den > 0`.
#[derive(PartialEq, Eq, Hash)]
struct Big {
    num: BigInt,
    den: BigInt,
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
    let (small, large) = if a < b { (a, b) } else { (b, a) };
    if let Ok(word) = u64::try_from(small) {
        // One remainder brings the wide side down to a word.
        return match (large % small) as u64 {
            0 => small,
            rest => u128::from(gcd64(word, rest)),
        };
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
        // Both odd parts in a word: finish on 64 bits.
        if let (Ok(x), Ok(y)) = (u64::try_from(a), u64::try_from(b)) {
            return u128::from(gcd64(x, y)) << shift;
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

/// The greatest common divisor of big integers, by Lehmer's algorithm: Euclid's steps run on
/// the leading 63 bits in machine words, and their cofactors are applied to the whole
/// numbers once per run, so a step costs a few word multiplications per limb instead of a
/// shift and a subtraction per bit (the binary algorithm). A divisor that fits 128 bits
/// ends it in words; one much shorter than the dividend takes a plain division first.
fn gcd_big(a: &BigUint, b: &BigUint) -> BigUint {
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    // A short divisor (the common case: a small factor, a unit, a power of ten) needs no
    // copy of the long side: one remainder, then words.
    if let Some(small) = b.to_u64() {
        if small == 0 {
            return a.clone();
        }
        let rest = (a % small).to_u64().unwrap_or(0);
        return BigUint::from(gcd(u128::from(small), u128::from(rest)));
    }
    let (mut a, mut b) = (a.clone(), b.clone());
    loop {
        // a ≥ b throughout.
        if let Some(small) = b.to_u128() {
            if small == 0 {
                return a;
            }
            let rest = (&a % &b).to_u128().unwrap_or(0);
            return BigUint::from(gcd(small, rest));
        }
        let shift = a.bits() - 63;
        let (mut x, mut y) = (
            (&a >> shift).to_i128().unwrap_or(0),
            (&b >> shift).to_i128().unwrap_or(0),
        );
        // Cofactors: a' = p·a + q·b, b' = r·a + t·b; Collins' condition keeps each quotient
        // the true one (Knuth, TAOCP 4.5.2, Algorithm L).
        let (mut p, mut q, mut r, mut t) = (1i128, 0i128, 0i128, 1i128);
        while y + r != 0 && y + t != 0 {
            let quotient = (x + p) / (y + r);
            if quotient != (x + q) / (y + t) {
                break;
            }
            (p, r) = (r, p - quotient * r);
            (q, t) = (t, q - quotient * t);
            (x, y) = (y, x - quotient * y);
        }
        if q == 0 {
            // No word step was sure: one division of the whole numbers.
            let rest = &a % &b;
            (a, b) = (b, rest);
        } else {
            let (big_a, big_b) = (BigInt::from(a), BigInt::from(b));
            let next_a = &big_a * p + &big_b * q;
            let next_b = big_a * r + big_b * t;
            (a, b) = (next_a.into_parts().1, next_b.into_parts().1);
        }
    }
}

impl Rational {
    pub const ZERO: Rational = Rational::small(0, 1);
    pub const ONE: Rational = Rational::small(1, 1);
    pub const MINUS_ONE: Rational = Rational::small(-1, 1);

    const fn small(num: i128, den: i128) -> Rational {
        Rational { num, den }
    }

    /// The big value this is, if it is one.
    fn big(&self) -> Option<&'static Big> {
        (self.den == 0).then(|| {
            let arena: &'static Arena = &ARENA;
            arena
                .slot(self.num as usize)
                .get()
                .expect("an index is handed out after its slot is set")
        })
    }

    /// The integer `n`.
    pub const fn int(n: i64) -> Rational {
        Rational::small(n as i128, 1)
    }

    /// `num/den` reduced to lowest terms; an error when `den == 0`.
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
        Self::reduce(num, den).or_else(|_| Self::from_bigint(BigInt::from(num), BigInt::from(den)))
    }

    /// `num/den` of any size, reduced to its canonical value (small when it fits); an error
    /// when `den == 0` or a part would pass [`MAX_BITS`].
    pub fn from_bigint(num: BigInt, den: BigInt) -> Result<Rational, Overflow> {
        if den.is_zero() {
            return Err(Overflow);
        }
        let (mut num, mut den) = if den.is_negative() {
            (-num, -den)
        } else {
            (num, den)
        };
        if num.is_zero() {
            return Ok(Rational::ZERO);
        }
        let g = gcd_big(num.magnitude(), den.magnitude());
        if !g.is_one() {
            let g = BigInt::from(g);
            num /= &g;
            den /= &g;
        }
        Self::from_reduced(num, den)
    }

    /// `num/den` already in lowest terms with `den > 0`, held small when it fits.
    fn from_reduced(num: BigInt, den: BigInt) -> Result<Rational, Overflow> {
        if num.is_zero() {
            return Ok(Rational::ZERO);
        }
        if let (Some(n), Some(d)) = (num.to_i128(), den.to_i128())
            && n != i128::MIN
        {
            return Ok(Rational::small(n, d));
        }
        if num.bits() > MAX_BITS || den.bits() > MAX_BITS {
            return Err(Overflow);
        }
        Ok(intern(Big { num, den }))
    }

    fn parts(&self) -> Parts {
        match self.big() {
            Some(b) => Parts::Big(b),
            None => Parts::Small(BigInt::from(self.num), BigInt::from(self.den)),
        }
    }

    /// The value rounded to `digits` significant decimal digits (half away from zero), exactly:
    /// 3.155182285625 to 4 digits is 3.155, −0.0000584641 to 3 is −0.0000585. Zero stays zero,
    /// and `digits` 0 is taken as 1.
    pub fn round_significant(&self, digits: u32) -> Result<Rational, Overflow> {
        if self.is_zero() {
            return Ok(self.clone());
        }
        let digits = i64::from(digits.max(1));
        let (num, den) = self.to_bigint_parts();
        let negative = num.is_negative();
        let a = num.abs();
        let ten = BigInt::from(10u32);
        let pow10 = |k: i64| ten.pow(k.unsigned_abs() as u32);
        // e with 10^e ≤ a/den < 10^(e+1), from the digit counts and one comparison.
        let count = |x: &BigInt| x.to_string().len() as i64;
        let mut e = count(&a) - count(&den);
        let at_least = |e: i64| {
            if e >= 0 {
                a >= &den * pow10(e)
            } else {
                &a * pow10(e) >= den
            }
        };
        if !at_least(e) {
            e -= 1;
        }
        // a/den · 10^k, rounded to an integer of `digits` digits, over 10^k.
        let k = digits - 1 - e;
        let (top, bottom) = if k >= 0 {
            (&a * pow10(k), den)
        } else {
            (a, den * pow10(k))
        };
        let (q, r) = top.div_rem(&bottom);
        let q = if &r * 2 >= bottom { q + 1 } else { q };
        let q = if negative { -q } else { q };
        if k >= 0 {
            Rational::from_bigint(q, pow10(k))
        } else {
            Rational::from_bigint(q * pow10(k), BigInt::one())
        }
    }

    /// The numerator and denominator as big integers.
    pub fn to_bigint_parts(&self) -> (BigInt, BigInt) {
        match self.big() {
            Some(b) => (b.num.clone(), b.den.clone()),
            None => (BigInt::from(self.num), BigInt::from(self.den)),
        }
    }

    /// The numerator and denominator when they fit 128-bit integers (the common case).
    #[inline]
    pub fn small_parts(&self) -> Option<(i128, i128)> {
        (self.den != 0).then_some((self.num, self.den))
    }

    fn reduce(num: i128, den: i128) -> Result<Rational, Overflow> {
        // An integer is reduced already (and the 128-bit divisions by 1 are slow).
        if den == 1 {
            return if num == i128::MIN {
                Err(Overflow)
            } else {
                Ok(Rational::small(num, den))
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
        Ok(Rational::small(num / g, den / g))
    }

    #[inline]
    pub fn is_zero(&self) -> bool {
        self.num == 0 && self.den != 0
    }

    #[inline]
    pub fn is_one(&self) -> bool {
        self.num == 1 && self.den == 1
    }

    #[inline]
    pub fn is_negative(&self) -> bool {
        match self.den {
            0 => self.big().is_some_and(|b| b.num.is_negative()),
            _ => self.num < 0,
        }
    }

    #[inline]
    pub fn is_integer(&self) -> bool {
        match self.den {
            0 => self.big().is_some_and(|b| b.den.is_one()),
            d => d == 1,
        }
    }

    /// Whether the value needed big integers (it does not fit two i128).
    pub fn is_big(&self) -> bool {
        self.den == 0
    }

    pub fn abs(&self) -> Result<Rational, Overflow> {
        if self.is_negative() {
            self.checked_neg()
        } else {
            Ok(self.clone())
        }
    }

    #[inline]
    pub fn checked_neg(&self) -> Result<Rational, Overflow> {
        match self.big() {
            Some(b) => Ok(Self::neg_big(b)),
            // i128::MIN is never held, so the negation fits.
            None => Ok(Rational::small(-self.num, self.den)),
        }
    }

    /// Whether `self == −other`, without forming −other.
    #[inline]
    pub fn is_negation_of(&self, other: &Rational) -> bool {
        match (self.den, other.den) {
            // The negation of a small value is small and of a big one big (canonical forms).
            (0, 0) => Self::negation_big(self, other),
            (0, _) | (_, 0) => false,
            _ => self.num == -other.num && self.den == other.den,
        }
    }

    #[cold]
    #[inline(never)]
    fn negation_big(a: &Rational, b: &Rational) -> bool {
        let (x, y) = (a.parts(), b.parts());
        x.den() == y.den()
            && x.num().magnitude() == y.num().magnitude()
            && x.num().sign() != y.num().sign()
    }

    #[cold]
    #[inline(never)]
    fn neg_big(b: &Big) -> Rational {
        intern(Big {
            num: -&b.num,
            den: b.den.clone(),
        })
    }

    #[inline]
    pub fn checked_add(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        let other = other.borrow();
        if self.den != 0
            && other.den != 0
            && let Ok(sum) = self.add_small(other)
        {
            return Ok(sum);
        }
        self.add_big(other)
    }

    #[cold]
    #[inline(never)]
    fn add_big(&self, other: &Rational) -> Result<Rational, Overflow> {
        let (x, y) = (self.parts(), other.parts());
        let ((a, b), (c, d)) = ((x.num(), x.den()), (y.num(), y.den()));
        // Henrici: over the least common denominator, and only the common factor g of the
        // denominators can divide the sum's numerator, so the gcds are of the short parts.
        let g = BigInt::from(gcd_big(b.magnitude(), d.magnitude()));
        if g.is_one() {
            return Self::from_reduced(a * d + c * b, b * d);
        }
        let (bg, dg) = (b / &g, d / &g);
        let sum = a * &dg + c * &bg;
        let h = BigInt::from(gcd_big(sum.magnitude(), g.magnitude()));
        Self::from_reduced(
            divided(&sum, &h).into_owned(),
            bg * (dg * divided(&g, &h).as_ref()),
        )
    }

    /// The sum on 128-bit integers; `Err` when it does not fit them.
    #[inline]
    fn add_small(&self, other: &Rational) -> Result<Rational, Overflow> {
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

    #[inline]
    pub fn checked_sub(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        self.checked_add(other.borrow().checked_neg()?)
    }

    #[inline]
    pub fn checked_mul(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        let other = other.borrow();
        // Times one, the most common product of all (a stream's multiplier q̇_j, ∂ of s_j).
        if other.is_one() {
            return Ok(self.clone());
        }
        if self.is_one() {
            return Ok(other.clone());
        }
        if self.den != 0
            && other.den != 0
            && let Ok(product) = self.mul_small(other)
        {
            return Ok(product);
        }
        self.mul_big(other)
    }

    #[cold]
    #[inline(never)]
    fn mul_big(&self, other: &Rational) -> Result<Rational, Overflow> {
        if self.is_zero() || other.is_zero() {
            return Ok(Rational::ZERO);
        }
        let (x, y) = (self.parts(), other.parts());
        let ((a, b), (c, d)) = ((x.num(), x.den()), (y.num(), y.den()));
        // Cross-cancel: both factors are in lowest terms, so only a with d and c with b
        // share factors, and those gcds are of half the product's length.
        let g1 = BigInt::from(gcd_big(a.magnitude(), d.magnitude()));
        let g2 = BigInt::from(gcd_big(c.magnitude(), b.magnitude()));
        Self::from_reduced(
            divided(a, &g1).as_ref() * divided(c, &g2).as_ref(),
            divided(b, &g2).as_ref() * divided(d, &g1).as_ref(),
        )
    }

    /// The product on 128-bit integers; `Err` when it does not fit them.
    #[inline]
    fn mul_small(&self, other: &Rational) -> Result<Rational, Overflow> {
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
            return Ok(Rational::small(num, den));
        }
        // Cross-cancel first, so that the products stay as small as the result.
        let g1 = gcd(self.num.unsigned_abs(), other.den as u128).max(1) as i128;
        let g2 = gcd(other.num.unsigned_abs(), self.den as u128).max(1) as i128;
        let (a, d) = (self.num / g1, other.den / g1);
        let (c, b) = (other.num / g2, self.den / g2);
        let (Some(num), Some(den)) = (a.checked_mul(c), b.checked_mul(d)) else {
            // Past 128 bits: the cancelled parts are the product's, in lowest terms already.
            return Self::product_past_128_bits([a, c, b, d]);
        };
        // Both factors were in lowest terms and the cross factors are cancelled, so the
        // product is too; only i128::MIN stays refused, and zero is 0/1.
        if num == 0 {
            return Ok(Rational::ZERO);
        }
        if num == i128::MIN {
            return Err(Overflow);
        }
        Ok(Rational::small(num, den))
    }

    #[cold]
    #[inline(never)]
    fn product_past_128_bits([a, c, b, d]: [i128; 4]) -> Result<Rational, Overflow> {
        Self::from_reduced(
            BigInt::from(a) * BigInt::from(c),
            BigInt::from(b) * BigInt::from(d),
        )
    }

    pub fn checked_div(&self, other: impl Borrow<Rational>) -> Result<Rational, Overflow> {
        let other = other.borrow();
        if other.is_zero() {
            return Err(Overflow);
        }
        let inverse = match other.big() {
            None => Self::reduce(other.den, other.num)
                .or_else(|_| Self::from_bigint(BigInt::from(other.den), BigInt::from(other.num)))?,
            Some(b) => Self::from_bigint(b.den.clone(), b.num.clone())?,
        };
        self.checked_mul(inverse)
    }

    /// The nearest double (ties to even), the value a generated program computes with; ±∞
    /// past the doubles' range.
    #[inline]
    pub fn to_f64(&self) -> f64 {
        const EXACT: u128 = 1 << 53;
        if self.den != 0 && self.num.unsigned_abs() <= EXACT && (self.den as u128) <= EXACT {
            // Both exact in a double: one division, correctly rounded.
            return self.num as f64 / self.den as f64;
        }
        self.to_f64_exact()
    }

    #[cold]
    #[inline(never)]
    fn to_f64_exact(&self) -> f64 {
        if let Some((num, den)) = self.small_parts() {
            let magnitude = nearest_f64_u128(num.unsigned_abs(), den as u128);
            return if num < 0 { -magnitude } else { magnitude };
        }
        let (num, den) = self.to_bigint_parts();
        let magnitude = nearest_f64(&num.magnitude().clone().into(), &den);
        if num.is_negative() {
            -magnitude
        } else {
            magnitude
        }
    }

    /// The value as a decimal (`0.037871393278897186`, `-3`) when its denominator is 2ᵃ5ᵇ,
    /// in as many digits as it takes; `None` otherwise.
    pub fn decimal_text(&self) -> Option<String> {
        let parts = self.parts();
        let (places, scaled) = decimal_digits(parts.num().magnitude(), parts.den().magnitude())?;
        let digits = scaled.to_string();
        let sign = if parts.num().is_negative() { "-" } else { "" };
        if places == 0 {
            return Some(format!("{sign}{digits}"));
        }
        let padded = format!("{digits:0>width$}", width = places + 1);
        let (whole, fraction) = padded.split_at(padded.len() - places);
        let fraction = fraction.trim_end_matches('0');
        Some(if fraction.is_empty() {
            format!("{sign}{whole}")
        } else {
            format!("{sign}{whole}.{fraction}")
        })
    }
}

/// `num/den` as `digits · 10^-places` when `den` is 2ᵃ5ᵇ (places = max(a, b)); `None`
/// otherwise. The twos are the trailing zero bits and the fives come off 5²⁷ at a time, so
/// a denominator of hundreds of digits costs a few word divisions, not one per factor.
fn decimal_digits(num: &BigUint, den: &BigUint) -> Option<(usize, BigUint)> {
    const FIVE_27: u64 = 7_450_580_596_923_828_125;
    let twos = den.trailing_zeros().unwrap_or(0);
    let mut rest = den >> twos;
    let mut fives = 0u64;
    let chunk = BigUint::from(FIVE_27);
    loop {
        let (quotient, remainder) = rest.div_rem(&chunk);
        if !remainder.is_zero() {
            break;
        }
        rest = quotient;
        fives += 27;
    }
    // What is left is 5^k with k < 27 (which fits a word), or the denominator is not 2ᵃ5ᵇ.
    let mut rest = rest.to_u64()?;
    while rest % 5 == 0 {
        rest /= 5;
        fives += 1;
    }
    if rest != 1 {
        return None;
    }
    let places = twos.max(fives);
    let scaled = (num << (places - twos)) * BigUint::from(5u32).pow((places - fives) as u32);
    Some((usize::try_from(places).ok()?, scaled))
}

/// [`nearest_f64`] on 128-bit integers (`den < 2^127`), without big integers: the quotient's
/// bits one at a time after its integer part, the remainder as the sticky bit. Every such
/// value is a normal double (between 2^-127 and 2^127).
fn nearest_f64_u128(num: u128, den: u128) -> f64 {
    if num == 0 {
        return 0.0;
    }
    let (mut q, mut r) = (num / den, num % den);
    let mut exponent: i32 = 0; // value = (q + r/den) · 2^exponent
    let mut sticky = false;
    // Drop integer bits past 54, into the sticky bit.
    while q >> 54 != 0 {
        sticky |= q & 1 == 1;
        q >>= 1;
        exponent += 1;
    }
    if q == 0 {
        // Skip the quotient's leading zero bits at once: r < den, so r·2^k < den for the
        // k that keeps r's top bit below den's.
        let skip = (r.leading_zeros() as i32 - den.leading_zeros() as i32 - 1).max(0);
        r <<= skip;
        exponent -= skip;
    }
    // Then fraction bits until the quotient has 54 (53 of mantissa and a guard bit).
    while q >> 53 == 0 {
        // r < den < 2^127, so 2r fits.
        r <<= 1;
        q <<= 1;
        if r >= den {
            r -= den;
            q |= 1;
        }
        exponent -= 1;
    }
    sticky |= r != 0;
    let guard = q & 1 == 1;
    let mut mantissa = (q >> 1) as u64;
    exponent += 1;
    if guard && (sticky || mantissa & 1 == 1) {
        mantissa += 1;
    }
    mantissa as f64 * 2f64.powi(exponent)
}

/// The double nearest `num/den` (both positive; `num` may be 0), ties to even, by integer
/// division on 54 quotient bits and a sticky remainder: exact, whatever the sizes.
fn nearest_f64(num: &BigInt, den: &BigInt) -> f64 {
    if num.is_zero() {
        return 0.0;
    }
    // num/den lies in [2^(e−1), 2^(e+1)).
    let e = num.bits() as i64 - den.bits() as i64;
    // Scale so that the quotient has 54 or 55 bits: 53 of mantissa, a guard bit, maybe one more.
    let shift = 54 - e;
    let (n, d) = if shift >= 0 {
        (num << shift as usize, den.clone())
    } else {
        (num.clone(), den << (-shift) as usize)
    };
    let (mut q, r) = n.div_rem(&d);
    let mut sticky = !r.is_zero();
    let mut exponent = -shift; // value ≈ q · 2^exponent
    while q.bits() > 54 {
        sticky |= q.is_odd();
        q >>= 1;
        exponent += 1;
    }
    // The value is in [2^(exponent+53), 2^(exponent+54)); a double's least exponent of its
    // last mantissa bit is −1074 (subnormals): drop the bits below it into the sticky bit.
    let lowest = -1074 - 1; // q's guard bit sits one below the last mantissa bit
    while exponent < lowest {
        sticky |= q.is_odd();
        q >>= 1;
        exponent += 1;
    }
    let guard = q.is_odd();
    let mut mantissa = (&q >> 1usize).to_u64().unwrap_or(u64::MAX);
    exponent += 1;
    if guard && (sticky || mantissa & 1 == 1) {
        mantissa += 1;
    }
    // mantissa · 2^exponent, with mantissa ≤ 2^54: scaled in steps that stay exact.
    let mut x = mantissa as f64;
    let mut k = exponent;
    while k > 0 {
        let step = k.min(1000);
        x *= 2f64.powi(step as i32);
        k -= step;
    }
    while k < 0 {
        let step = k.max(-1000);
        x *= 2f64.powi(step as i32);
        k -= step;
    }
    x
}

impl Default for Rational {
    fn default() -> Rational {
        Rational::ZERO
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        // The sign decides first.
        let sign = |r: &Rational| match (r.is_negative(), r.is_zero()) {
            (true, _) => -1,
            (false, true) => 0,
            (false, false) => 1,
        };
        match sign(self).cmp(&sign(other)) {
            Ordering::Equal => {}
            unequal => return unequal,
        }
        if self.den != 0
            && other.den != 0
            && let (Some(a), Some(b)) = (
                self.num.checked_mul(other.den),
                other.num.checked_mul(self.den),
            )
        {
            return a.cmp(&b);
        }
        cmp_big(self, other)
    }
}

#[cold]
#[inline(never)]
fn cmp_big(x: &Rational, y: &Rational) -> Ordering {
    let (x, y) = (x.parts(), y.parts());
    (x.num() * y.den()).cmp(&(y.num() * x.den()))
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// `p` or `p/q`, the form JSON's `coef` uses.
impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.big() {
            Some(b) if b.den.is_one() => write!(f, "{}", b.num),
            Some(b) => write!(f, "{}/{}", b.num, b.den),
            None if self.den == 1 => write!(f, "{}", self.num),
            None => write!(f, "{}/{}", self.num, self.den),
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
    fn rounding_to_significant_digits_is_exact_and_half_away_from_zero() {
        use super::{BigInt, Rational};
        let r = |n: i64, d: i64| Rational::new(n, d).unwrap();
        let text = |x: Rational| x.decimal_text().unwrap_or_else(|| format!("{x:?}"));
        for (x, digits, expected) in [
            (r(3155182285625, 1000000000000), 4, "3.155"),
            (r(-584641, 10000000000), 3, "-0.0000585"),
            (r(995, 1000), 2, "1"),
            (r(125, 100), 2, "1.3"),
            (r(-125, 100), 2, "-1.3"),
            (r(37234737900, 1000000000), 3, "37.2"),
            (r(1, 3), 4, "0.3333"),
            (r(2, 3), 1, "0.7"),
            (r(123456, 1), 2, "120000"),
            (r(1, 1), 6, "1"),
            (r(0, 1), 3, "0"),
        ] {
            assert_eq!(
                text(x.round_significant(digits).unwrap()),
                expected,
                "{x:?} to {digits}"
            );
        }
        // Past 128 bits.
        let big = Rational::from_bigint(
            "123456789012345678901234567890123456789".parse().unwrap(),
            BigInt::from(7u32),
        )
        .unwrap();
        assert_eq!(
            text(big.round_significant(3).unwrap()),
            "17600000000000000000000000000000000000"
        );
    }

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
            // A wide multiple of a word: the remainder is zero.
            let (word, wide) = ((a >> 64).max(1), (b >> 70).max(1));
            assert_eq!(gcd(word * wide, word), word, "{word} {wide}");
            assert_eq!(gcd(word, word * wide + 1), 1, "{word} {wide}");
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
            assert_eq!(p.small_parts(), q.small_parts());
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
    fn past_128_bits_stays_exact_and_only_division_by_zero_fails() {
        let big = Rational::int(i64::MAX)
            .checked_mul(Rational::int(i64::MAX))
            .unwrap();
        let huge = big.checked_mul(Rational::int(2)).unwrap();
        let m = BigInt::from(i64::MAX) * BigInt::from(i64::MAX) * 2;
        let sum = huge.checked_add(&huge).unwrap();
        assert!(sum.is_big());
        assert_eq!(sum.to_bigint_parts(), (&m * 2, BigInt::from(1)));
        assert_eq!(sum.checked_sub(&huge).unwrap(), huge);
        assert!(!huge.checked_sub(&huge).unwrap().is_big());
        let tiny = Rational::ONE.checked_div(&huge).unwrap();
        assert_eq!(tiny.checked_mul(&huge).unwrap(), Rational::ONE);
        let quarter = tiny.checked_mul(r(1, 4)).unwrap();
        assert_eq!(quarter.to_bigint_parts(), (BigInt::from(1), &m * 4));
        assert!(quarter < tiny && quarter.checked_neg().unwrap() < tiny);
        assert_eq!(quarter.to_string(), format!("1/{}", &m * 4));
        assert_eq!(Rational::new(1, 0), Err(Overflow));
        assert_eq!(Rational::ONE.checked_div(Rational::ZERO), Err(Overflow));
        // i128::MIN itself is held in big integers, so negation never overflows.
        let min = Rational::from_i128(i128::MIN, 1).unwrap();
        assert!(min.is_big());
        assert_eq!(min.checked_neg().unwrap().checked_neg().unwrap(), min);
    }

    #[test]
    fn to_f64_is_the_nearest_double() {
        // Parts past 2^53, where dividing two rounded doubles could be off by one ulp.
        let cases: [(&str, &str); 5] = [
            ("37871393278897186", "1000000000000000000"),
            ("1", "3"),
            ("9007199254740993", "1"),
            ("123456789012345678901234567890", "7"),
            ("1", "100000000000000000000000000000000000000000000000000"),
        ];
        for (n, d) in cases {
            let x = Rational::from_bigint(n.parse().unwrap(), d.parse().unwrap()).unwrap();
            // The reference: the decimal expansion to 80 places, read by Rust's correctly
            // rounded parser (none of these values is within 1e-80 of a tie).
            let (num, den) = x.to_bigint_parts();
            let scaled = num * BigInt::from(10).pow(80) / den;
            let text = format!("{scaled}e-80");
            assert_eq!(x.to_f64(), text.parse::<f64>().unwrap(), "{n}/{d}");
            assert_eq!(x.checked_neg().unwrap().to_f64(), -x.to_f64());
        }
        // Past the doubles: infinite; below them: zero or subnormal, never a wrong normal.
        let two = Rational::int(2);
        let mut x = Rational::ONE;
        for _ in 0..1100 {
            x = x.checked_mul(&two).unwrap();
        }
        assert_eq!(x.to_f64(), f64::INFINITY);
        let inverse = Rational::ONE.checked_div(&x).unwrap();
        assert_eq!(inverse.to_f64(), 0.0);
        let mut y = Rational::ONE;
        for _ in 0..1074 {
            y = y.checked_div(&two).unwrap();
        }
        assert_eq!(y.to_f64(), f64::from_bits(1));
        assert_eq!(y.checked_mul(r(3, 2)).unwrap().to_f64(), f64::from_bits(2));
    }

    proptest::proptest! {
        /// The 128-bit conversion and the big-integer one agree, and both are the nearest
        /// double (checked against Rust's correctly rounded parser of a long expansion).
        #[test]
        fn to_f64_on_128_bits_agrees_with_big_integers(num in 1u128..(1 << 126), den in 1u128..(1 << 126), shift in 0u32..60) {
            let num = (num >> shift).max(1);
            let fast = nearest_f64_u128(num, den);
            let slow = nearest_f64(&BigInt::from(num), &BigInt::from(den));
            proptest::prop_assert_eq!(fast.to_bits(), slow.to_bits());
            let scaled = BigInt::from(num) * BigInt::from(10).pow(120) / BigInt::from(den);
            let text = format!("{scaled}e-120");
            proptest::prop_assert_eq!(fast, text.parse::<f64>().unwrap());
        }
    }

    #[test]
    fn decimal_text_is_exact_at_any_length() {
        let x = Rational::from_bigint(
            "-37871393278897186".parse().unwrap(),
            BigInt::from(10).pow(18),
        )
        .unwrap();
        assert_eq!(x.decimal_text().as_deref(), Some("-0.037871393278897186"));
        assert_eq!(Rational::int(5).decimal_text().as_deref(), Some("5"));
        assert_eq!(r(1, 8).decimal_text().as_deref(), Some("0.125"));
        assert_eq!(r(1, 3).decimal_text(), None);
    }

    proptest::proptest! {
        /// Lehmer's gcd agrees with the binary one of num-integer on big integers of every
        /// shape: random limbs of unequal lengths, shared factors (powers of 2, 5 and 10, a
        /// random common part) and one side much shorter than the other.
        #[test]
        fn lehmer_gcd_agrees_with_the_binary_gcd(
            x in proptest::collection::vec(proptest::num::u64::ANY, 0..12),
            y in proptest::collection::vec(proptest::num::u64::ANY, 0..12),
            common in proptest::collection::vec(proptest::num::u64::ANY, 0..4),
            twos in 0usize..200, fives in 0u32..100,
        ) {
            let limbs = |v: &[u64]| v.iter().fold(BigUint::from(0u32), |n, &l| (n << 64usize) + l);
            let shared = (limbs(&common) + 1u32) * (BigUint::from(1u32) << twos) * BigUint::from(5u32).pow(fives);
            for (a, b) in [
                (limbs(&x), limbs(&y)),
                (limbs(&x) * &shared, limbs(&y) * &shared),
                (limbs(&x) * &shared, shared.clone()),
                (BigUint::from(10u32).pow(fives + 40), limbs(&y) * &shared),
            ] {
                proptest::prop_assert_eq!(gcd_big(&a, &b), a.gcd(&b), "{} {}", a, b);
                proptest::prop_assert_eq!(gcd_big(&b, &a), a.gcd(&b));
            }
        }
    }

    proptest::proptest! {
        /// The big paths (Henrici's sum, the cross-cancelled product) give the canonical value
        /// the naive formula reduces to, on fractions past 128 bits whose denominators share
        /// powers of ten and small factors, as a mechanism's decimals do.
        #[test]
        fn big_sums_and_products_are_canonical(
            x in proptest::collection::vec(proptest::num::u64::ANY, 1..6),
            y in proptest::collection::vec(proptest::num::u64::ANY, 1..6),
            (k, l) in (0u32..60, 0u32..60), (s, t) in (1u32..40, 1u32..40), negative: bool,
        ) {
            let limbs = |v: &[u64]| -> BigInt { v.iter().fold(BigInt::from(0), |n, &l| (n << 64usize) + l) };
            let (a, b) = (limbs(&x) + BigInt::from(1), BigInt::from(10).pow(k) * s);
            let (c, d) = (if negative { -limbs(&y) } else { limbs(&y) }, BigInt::from(10).pow(l) * t);
            let (p, q) = (Rational::from_bigint(a.clone(), b.clone()).unwrap(), Rational::from_bigint(c.clone(), d.clone()).unwrap());
            let sum = Rational::from_bigint(&a * &d + &c * &b, &b * &d).unwrap();
            let product = Rational::from_bigint(&a * &c, &b * &d).unwrap();
            proptest::prop_assert_eq!(p.checked_add(&q).unwrap(), sum.clone());
            proptest::prop_assert_eq!(p.checked_mul(&q).unwrap(), product);
            proptest::prop_assert_eq!(sum.checked_sub(&q).unwrap(), p.clone());
            // And every result is in lowest terms with a positive denominator.
            for r in [p.checked_add(&q).unwrap(), p.checked_mul(&q).unwrap(), p.checked_sub(&p).unwrap()] {
                let (n, m) = r.to_bigint_parts();
                proptest::prop_assert!(m.is_positive() && n.gcd(&m).is_one(), "{}", r);
            }
        }
    }

    proptest::proptest! {
        /// `decimal_text` gives the value exactly for a denominator 2ᵃ5ᵇ of any size (read back
        /// as digits · 10^-places), and `None` for any other denominator.
        #[test]
        fn decimal_text_reads_back_as_the_value(
            n in -(1i64 << 62)..(1i64 << 62), a in 0u32..200, b in 0u32..200, other in 1u32..4,
        ) {
            let den = (BigInt::from(1) << a as usize) * BigInt::from(5).pow(b) * BigInt::from(other);
            let x = Rational::from_bigint(BigInt::from(n), den).unwrap();
            let (num, den) = x.to_bigint_parts();
            let is_decimal = {
                let mut d = den.clone() >> den.trailing_zeros().unwrap_or(0) as usize;
                while (&d % 5u32).is_zero() {
                    d /= 5u32;
                }
                d.is_one()
            };
            match x.decimal_text() {
                None => proptest::prop_assert!(!is_decimal, "{x} has a decimal"),
                Some(text) => {
                    proptest::prop_assert!(is_decimal, "{x} printed as {text}");
                    let places = text.split_once('.').map_or(0, |(_, f)| f.len());
                    let digits: BigInt = text.replace('.', "").parse().unwrap();
                    proptest::prop_assert_eq!(digits * &den, num * BigInt::from(10).pow(places as u32));
                    proptest::prop_assert!(!text.contains('.') || !text.ends_with('0'), "{text}");
                }
            }
        }
    }

    proptest::proptest! {
        /// Big-integer arithmetic agrees with the i128 path wherever both fit: each
        /// operation on small values, done again on their big-integer parts.
        #[test]
        fn big_arithmetic_agrees_with_the_128_bit_path(
            a in -(1i64 << 40)..(1i64 << 40), b in 1i64..(1 << 40),
            c in -(1i64 << 40)..(1i64 << 40), d in 1i64..(1 << 40),
        ) {
            let (x, y) = (r(a, b), r(c, d));
            let via_big = |f: fn(BigInt, BigInt, BigInt, BigInt) -> (BigInt, BigInt)| {
                let ((p, q), (s, t)) = (x.to_bigint_parts(), y.to_bigint_parts());
                let (n, m) = f(p, q, s, t);
                Rational::from_bigint(n, m).unwrap()
            };
            proptest::prop_assert_eq!(x.checked_add(&y).unwrap(), via_big(|p, q, s, t| (p * &t + s * &q, q * t)));
            proptest::prop_assert_eq!(x.checked_mul(&y).unwrap(), via_big(|p, q, s, t| (p * s, q * t)));
            if !y.is_zero() {
                proptest::prop_assert_eq!(x.checked_div(&y).unwrap(), via_big(|p, q, s, t| (p * t, q * s)));
            }
            proptest::prop_assert_eq!(x.cmp(&y), (BigInt::from(a) * d).cmp(&(BigInt::from(c) * b)));
            // And past i128: (x·2^100) op (y·2^100), scaled back, is x op y.
            let scale = Rational::from_bigint(BigInt::from(1) << 100usize, BigInt::from(1)).unwrap();
            let (xs, ys) = (x.checked_mul(&scale).unwrap(), y.checked_mul(&scale).unwrap());
            proptest::prop_assert_eq!(xs.checked_add(&ys).unwrap().checked_div(&scale).unwrap(), x.checked_add(&y).unwrap());
            proptest::prop_assert_eq!(xs.checked_mul(&ys).unwrap().checked_div(&scale).unwrap().checked_div(&scale).unwrap(), x.checked_mul(&y).unwrap());
            proptest::prop_assert_eq!(xs.cmp(&ys), x.cmp(&y));
            // −x is recognised without forming it, big or small, and nothing else is.
            let minus_xs = xs.checked_neg().unwrap();
            proptest::prop_assert!(minus_xs.is_negation_of(&xs) && xs.is_negation_of(&minus_xs));
            proptest::prop_assert_eq!(xs.is_negation_of(&ys), xs.checked_add(&ys).unwrap().is_zero());
            proptest::prop_assert_eq!(x.is_negation_of(&y), x.checked_add(&y).unwrap().is_zero());
        }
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
        assert_eq!(e.small_parts(), Some((1, 100_000_000_000_000_000_000)));
        // Cross-cancelling keeps products of large fractions exact.
        let x = r(1 << 62, 3);
        assert_eq!(x.checked_add(&x).unwrap().small_parts(), Some((1 << 63, 3)));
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
