//! The compact trigonometric notation: exact folds of angle sums (s₂c₃ + c₂s₃ → s₂₃) and of
//! sin² + cos² = 1 (either way: s² + c² → 1, 1 − s² → c²) and of squares and products of
//! two-joint sums (s₂² + s₃² − 2 s₂² s₃² + 2 s₂c₂s₃c₃ → s₂₃², and likewise s₂₃ c₂₃), as robotics
//! texts write them; and the expansion back, to prove them exact.

use std::cmp::Ordering;
use std::collections::BTreeMap;

use super::AlgebraError;
use super::atom::{Angle, Atom, Trig};
use super::display::FactorView;
use super::poly::Poly;
use super::rational::Rational;

/// A signed sum of joint angles, e.g. θ₂ + θ₃ − θ₅: (joint, ±1), sorted by joint, the first
/// positive. Most are one or two joints, held without an allocation of their own.
pub type Combo = smallvec::SmallVec<[(u32, i8); 2]>;

/// One term: `coef · Π rest · Π trig(combo)`; `rest` holds every factor not folded (rates,
/// twists, symbols, powers above one), `trig` the sines and cosines of joint-angle sums.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompactTerm {
    pub coef: Rational,
    pub rest: Vec<(Atom, u32)>,
    pub trig: Vec<(Trig, Combo)>,
}

/// A polynomial in the compact notation. Its terms are in print order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Compact {
    terms: Vec<CompactTerm>,
}

/// Above this many terms a sum is folded in parts (and a part that long left expanded):
/// folding is quadratic in the terms.
pub const MAX_COMPACT_TERMS: usize = 400;

/// Trig factors in the order a term keeps them: by first joint, then as written.
fn sort_trig(trig: &mut [(Trig, Combo)]) {
    trig.sort_by(|p, q| first_joint(&p.1).cmp(&first_joint(&q.1)).then(p.cmp(q)));
}

fn first_joint(c: &Combo) -> u32 {
    c.first().map_or(0, |(j, _)| *j)
}

/// The angle sum of a factor's sort key: a single joint, or a borrowed sum; compared as the
/// sequence of (joint, sign) it stands for, so that θ_j sorts as the one-joint sum [(j, 1)].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SumKey<'a> {
    One(u32),
    Many(&'a [(u32, i8)]),
}

impl Ord for SumKey<'_> {
    fn cmp(&self, other: &Self) -> Ordering {
        match (self, other) {
            (SumKey::One(a), SumKey::One(b)) => a.cmp(b),
            (SumKey::Many(a), SumKey::Many(b)) => a.cmp(b),
            (SumKey::One(a), SumKey::Many(b)) => [(*a, 1i8)].as_slice().cmp(b),
            (SumKey::Many(a), SumKey::One(b)) => (*a).cmp([(*b, 1i8)].as_slice()),
        }
    }
}

impl PartialOrd for SumKey<'_> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Sort key of a factor in print order: (class, index, α after θ, cos after sin, the sum).
type FactorKey<'a> = (u8, u32, u32, u8, SumKey<'a>);

/// Sort key of a factor in print order: rates, then row angles by row, then symbols.
fn factor_key<'a>(f: &FactorView<'a>) -> FactorKey<'a> {
    const NONE: SumKey<'static> = SumKey::Many(&[]);
    match f {
        FactorView::Atom(Atom::Rate(j)) => (0, *j, 0, 0, NONE),
        FactorView::Atom(Atom::Accel(j)) => (0, *j, 1, 0, NONE),
        // sgn(Θ̇_j) after Θ̇_j and before Θ̈_j, as packed.
        FactorView::Atom(Atom::Sign(j)) => (0, *j, 0, 1, NONE),
        // Parameters after the rates, in packed order (inertia by link, then component).
        FactorView::Atom(
            a @ (Atom::Inertia(..)
            | Atom::Mass(_)
            | Atom::Com(..)
            | Atom::Slide(_)
            | Atom::Gravity
            | Atom::FirstMoment(..)
            | Atom::OriginInertia(..)
            | Atom::Drive(..)),
        ) => (0, u32::MAX, a.key().unwrap_or(u32::MAX), 0, NONE),
        FactorView::Atom(Atom::Symbol(k)) => (2, *k, 1, 0, NONE),
        FactorView::Atom(Atom::Trig(t, angle)) => {
            let func = u8::from(*t == Trig::Cos);
            match angle {
                Angle::Theta(j) => (1, *j, 0, func, SumKey::One(*j)),
                Angle::Alpha(j) => (1, *j, 1, func, NONE),
                // After every row's angles, as packed.
                Angle::Placement(k) => (1, u32::MAX, *k, func, NONE),
                Angle::Symbol(k) => (2, *k, 0, func, NONE),
            }
        }
        // A collected sum of rates stands where its rates would, first.
        FactorView::Sum(inner) => (
            0,
            inner.first().map_or(0, |(_, a)| a.key().unwrap_or(0)),
            0,
            0,
            NONE,
        ),
        FactorView::ThetaSum(t, parts) => {
            let func = u8::from(*t == Trig::Cos);
            (
                1,
                parts.first().map_or(0, |p| p.0),
                0,
                func,
                SumKey::Many(parts),
            )
        }
    }
}

impl CompactTerm {
    /// The factors in print order, with powers.
    pub fn factors(&self) -> Vec<(FactorView<'_>, u32)> {
        self.keyed().into_iter().map(|(_, f, p)| (f, p)).collect()
    }

    /// The factors in print order with their sort keys. Each factor's key is its own (no two
    /// factors of a term share one), so the order does not depend on the sort's stability.
    fn keyed(&self) -> Vec<(FactorKey<'_>, FactorView<'_>, u32)> {
        let mut out: Vec<(FactorKey<'_>, FactorView<'_>, u32)> =
            Vec::with_capacity(self.rest.len() + self.trig.len());
        for (a, p) in &self.rest {
            let f = FactorView::Atom(*a);
            out.push((factor_key(&f), f, *p));
        }
        for (t, combo) in &self.trig {
            let f = if combo.len() == 1 && combo[0].1 == 1 {
                FactorView::Atom(Atom::Trig(*t, Angle::Theta(combo[0].0)))
            } else {
                FactorView::ThetaSum(*t, combo)
            };
            out.push((factor_key(&f), f, 1));
        }
        out.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.2.cmp(&b.2)));
        // A sine or cosine of a sum held twice is its square.
        out.dedup_by(|next, kept| {
            let same = kept.1 == next.1 && matches!(next.1, FactorView::ThetaSum(..));
            if same {
                kept.2 += next.2;
            }
            same
        });
        out
    }

    fn key(&self) -> Vec<(FactorKey<'_>, u32)> {
        self.keyed().into_iter().map(|(k, _, p)| (k, p)).collect()
    }
}

fn normalize(mut combo: Combo) -> (bool, Combo) {
    combo.sort();
    let flip = combo.first().is_some_and(|(_, s)| *s < 0);
    if flip {
        for (_, s) in &mut combo {
            *s = -*s;
        }
    }
    (flip, combo)
}

fn plus(a: &Combo, b: &Combo, sign: i8) -> Combo {
    a.iter()
        .copied()
        .chain(b.iter().map(|(j, s)| (*j, s * sign)))
        .collect()
}

/// Tries to fold `a + b` into one term; `None` when no identity applies.
fn fold(a: &CompactTerm, b: &CompactTerm) -> Result<Option<CompactTerm>, AlgebraError> {
    // Every angle-sum identity pairs equal or opposite coefficients.
    let same = a.coef == b.coef;
    let opposite = a.coef.is_negation_of(&b.coef);
    if !(same || opposite)
        || a.rest != b.rest
        || a.trig.len() != b.trig.len()
        || has_square(a)
        || has_square(b)
    {
        return Ok(None);
    }
    let (Some(only_a), Some(only_b)) = (two_not_in(&a.trig, &b.trig), two_not_in(&b.trig, &a.trig))
    else {
        return Ok(None);
    };
    let (x, y) = (&only_a[0].1, &only_a[1].1);
    let same_angles = |p: &Combo, q: &Combo| (p == x && q == y) || (p == y && q == x);
    if !same_angles(&only_b[0].1, &only_b[1].1) {
        return Ok(None);
    }
    // Joints may not overlap: θ₂ + θ₂ is not an angle sum we print.
    if x.iter().any(|(j, _)| y.iter().any(|(k, _)| j == k)) {
        return Ok(None);
    }
    let func = |side: &[&(Trig, Combo)], angle: &Combo| {
        side.iter().find(|(_, c)| c == angle).map(|(t, _)| *t)
    };
    let (ax, ay) = (func(&only_a, x), func(&only_a, y));
    let (bx, by) = (func(&only_b, x), func(&only_b, y));
    let (Some(ax), Some(ay), Some(bx), Some(by)) = (ax, ay, bx, by) else {
        return Ok(None);
    };
    use Trig::{Cos, Sin};
    // Let a = k·f(x)g(y) with the sine (if any) on x, and b its partner.
    let (result_trig, combo, coef) = match ((ax, ay), (bx, by)) {
        // sx cy + cx sy = s(x+y); sx cy − cx sy = s(x−y).
        ((Sin, Cos), (Cos, Sin)) if same => (Sin, plus(x, y, 1), a.coef.clone()),
        ((Sin, Cos), (Cos, Sin)) if opposite => (Sin, plus(x, y, -1), a.coef.clone()),
        ((Cos, Sin), (Sin, Cos)) if same => (Sin, plus(x, y, 1), a.coef.clone()),
        ((Cos, Sin), (Sin, Cos)) if opposite => (Sin, plus(y, x, -1), a.coef.clone()),
        // cx cy − sx sy = c(x+y); cx cy + sx sy = c(x−y).
        ((Cos, Cos), (Sin, Sin)) if opposite => (Cos, plus(x, y, 1), a.coef.clone()),
        ((Cos, Cos), (Sin, Sin)) if same => (Cos, plus(x, y, -1), a.coef.clone()),
        ((Sin, Sin), (Cos, Cos)) if opposite => (Cos, plus(x, y, 1), b.coef.clone()),
        ((Sin, Sin), (Cos, Cos)) if same => (Cos, plus(x, y, -1), a.coef.clone()),
        _ => return Ok(None),
    };
    let (flip, combo) = normalize(combo);
    let coef = if flip && result_trig == Sin {
        coef.checked_neg()?
    } else {
        coef
    };
    let mut trig: Vec<(Trig, Combo)> = a
        .trig
        .iter()
        .filter(|f| !only_a.contains(f))
        .cloned()
        .collect();
    trig.push((result_trig, combo));
    sort_trig(&mut trig);
    Ok(Some(CompactTerm {
        coef,
        rest: a.rest.clone(),
        trig,
    }))
}

/// A term's sines and cosines as a multiset: each factor (a joint's from `rest` with its
/// power, a sum's from `trig` counted) and how many times it occurs.
fn trig_counts(t: &CompactTerm) -> Vec<((Trig, Combo), u32)> {
    let mut out: Vec<((Trig, Combo), u32)> = Vec::with_capacity(t.trig.len() + 2);
    let mut add = |key: (Trig, Combo), n: u32| match out.iter_mut().find(|(k, _)| *k == key) {
        Some((_, c)) => *c += n,
        None => out.push((key, n)),
    };
    for &(atom, pow) in &t.rest {
        if let Atom::Trig(tr, Angle::Theta(j)) = atom {
            add((tr, smallvec::smallvec![(j, 1)]), pow);
        }
    }
    for f in &t.trig {
        add(f.clone(), 1);
    }
    out
}

/// The angle-sum identities of [`fold`] under a shared factor that holds a square:
/// `s₂ c₂ s₃` and `c₂² c₃` share c₂, and −k s₂ c₂ s₃ + k c₂² c₃ = k c₂ c₂₃. Each term's
/// sines and cosines, less those both hold, must be two of one power over the same two
/// angles; what they share stays as it is.
fn fold_shared(a: &CompactTerm, b: &CompactTerm) -> Result<Option<CompactTerm>, AlgebraError> {
    if !(a.coef == b.coef || a.coef.is_negation_of(&b.coef)) {
        return Ok(None);
    }
    let others = |t: &CompactTerm| -> Vec<(Atom, u32)> {
        t.rest
            .iter()
            .filter(|(atom, _)| !matches!(atom, Atom::Trig(_, Angle::Theta(_))))
            .copied()
            .collect()
    };
    let rest = others(a);
    if rest != others(b) {
        return Ok(None);
    }
    let (ca, cb) = (trig_counts(a), trig_counts(b));
    let count = |c: &[((Trig, Combo), u32)], key: &(Trig, Combo)| {
        c.iter().find(|(k, _)| k == key).map_or(0, |(_, n)| *n)
    };
    let shared: Vec<((Trig, Combo), u32)> = ca
        .iter()
        .filter_map(|(k, n)| {
            let m = (*n).min(count(&cb, k));
            (m > 0).then(|| (k.clone(), m))
        })
        .collect();
    // Only a shared square is new here: without one, `fold` has seen the pair.
    if !shared.iter().any(|(_, n)| *n > 1) && !ca.iter().chain(&cb).any(|(_, n)| *n > 1) {
        return Ok(None);
    }
    let left = |c: &[((Trig, Combo), u32)]| -> Option<Vec<(Trig, Combo)>> {
        let mut out = Vec::new();
        for (k, n) in c {
            match n - count(&shared, k) {
                0 => {}
                1 => out.push(k.clone()),
                _ => return None,
            }
        }
        (out.len() == 2).then_some(out)
    };
    let (Some(mut la), Some(mut lb)) = (left(&ca), left(&cb)) else {
        return Ok(None);
    };
    sort_trig(&mut la);
    sort_trig(&mut lb);
    let pair = |coef: &Rational, trig: Vec<(Trig, Combo)>| CompactTerm {
        coef: coef.clone(),
        rest: Vec::new(),
        trig,
    };
    let Some(folded) = fold(&pair(&a.coef, la), &pair(&b.coef, lb))? else {
        return Ok(None);
    };
    // The shared factors back: a joint's square into `rest`, the rest into `trig`.
    let mut rest = rest;
    let mut trig = folded.trig;
    for ((tr, combo), n) in shared {
        match (combo.as_slice(), n) {
            (&[(j, 1)], n) if n > 1 => rest.push((Atom::Trig(tr, Angle::Theta(j)), n)),
            _ => trig.extend(std::iter::repeat_n((tr, combo), n as usize)),
        }
    }
    rest.sort_by_key(|(atom, _)| *atom);
    sort_trig(&mut trig);
    Ok(Some(CompactTerm {
        coef: folded.coef,
        rest,
        trig,
    }))
}

/// The factors of `a` that `b` does not hold, when there are exactly two.
fn two_not_in<'t>(a: &'t [(Trig, Combo)], b: &[(Trig, Combo)]) -> Option<[&'t (Trig, Combo); 2]> {
    let mut found: [Option<&(Trig, Combo)>; 2] = [None, None];
    let mut count = 0;
    for f in a {
        if !b.contains(f) {
            if count == 2 {
                return None;
            }
            found[count] = Some(f);
            count += 1;
        }
    }
    match found {
        [Some(x), Some(y)] => Some([x, y]),
        _ => None,
    }
}

/// sin²x·R + cos²x·R = R, for a joint angle x held in `rest` with power 2.
fn fold_pythagoras(a: &CompactTerm, b: &CompactTerm) -> Option<CompactTerm> {
    if a.coef != b.coef || a.trig != b.trig || a.rest.len() != b.rest.len() {
        return None;
    }
    let diff: Vec<(usize, &(Atom, u32))> = a
        .rest
        .iter()
        .enumerate()
        .filter(|(_, f)| !b.rest.contains(f))
        .collect();
    let [(k, (Atom::Trig(t, angle), 2))] = diff.as_slice() else {
        return None;
    };
    let partner = match t {
        Trig::Sin => Atom::cos(*angle),
        Trig::Cos => Atom::sin(*angle),
    };
    let mut expected = a.rest.clone();
    expected[*k] = (partner, 2);
    let mut sorted_expected = expected.clone();
    sorted_expected.sort_by_key(|(a, _)| a.key());
    let mut sorted_b = b.rest.clone();
    sorted_b.sort_by_key(|(a, _)| a.key());
    if sorted_expected != sorted_b {
        return None;
    }
    let mut rest = a.rest.clone();
    rest.remove(*k);
    Some(CompactTerm {
        coef: a.coef.clone(),
        rest,
        trig: a.trig.clone(),
    })
}

/// R − R·sin²x = R·cos²x (and R − R·cos²x = R·sin²x), for a joint angle or twist x: the
/// normal form writes every cos² as 1 − sin², and this folds it back.
fn fold_complement(a: &CompactTerm, b: &CompactTerm) -> Result<Option<CompactTerm>, AlgebraError> {
    // `short` is R, `long` is R·f²x with the opposite coefficient, in either order.
    let (short, long) = if a.rest.len() + 1 == b.rest.len() {
        (a, b)
    } else if b.rest.len() + 1 == a.rest.len() {
        (b, a)
    } else {
        return Ok(None);
    };
    if short.trig != long.trig || long.coef != short.coef.checked_neg()? {
        return Ok(None);
    }
    let extra: Vec<&(Atom, u32)> = long
        .rest
        .iter()
        .filter(|f| !short.rest.contains(f))
        .collect();
    let [(Atom::Trig(t, angle), 2)] = extra.as_slice() else {
        return Ok(None);
    };
    // Every factor of R must be in R·f²x as it is, so that only f²x differs.
    if short.rest.iter().any(|f| !long.rest.contains(f)) {
        return Ok(None);
    }
    let partner = match t {
        Trig::Sin => Atom::cos(*angle),
        Trig::Cos => Atom::sin(*angle),
    };
    if short.rest.iter().any(|(a, _)| *a == partner) {
        return Ok(None);
    }
    let rest: Vec<(Atom, u32)> = long
        .rest
        .iter()
        .map(|&(a, p)| {
            if a == Atom::Trig(*t, *angle) {
                (partner, 2)
            } else {
                (a, p)
            }
        })
        .collect();
    Ok(Some(CompactTerm {
        coef: short.coef.clone(),
        rest,
        trig: short.trig.clone(),
    }))
}

/// Whether a term holds some sine or cosine of a sum twice (a square).
fn has_square(t: &CompactTerm) -> bool {
    t.trig
        .iter()
        .enumerate()
        .any(|(k, f)| t.trig[k + 1..].contains(f))
}

fn sorted<T: Clone + Ord>(v: &[T]) -> Vec<T> {
    let mut v = v.to_vec();
    v.sort();
    v
}

/// A term's factors in a comparable form: rest by packed key, trig sorted.
type Signature = (Vec<(u32, u32)>, Vec<(Trig, Combo)>);

fn sorted_rest(v: &[(Atom, u32)]) -> Vec<(u32, u32)> {
    let mut keys: Vec<(u32, u32)> = v
        .iter()
        .map(|(a, p)| (a.key().unwrap_or(u32::MAX), *p))
        .collect();
    keys.sort_unstable();
    keys
}

/// Powers of s_a, c_a, s_b, c_b in a term.
type Powers = [u32; 4];

/// An identity over two joints a < b and a sign σ: `k · Σ coef_i · (factors_i)` equals
/// `k · result`, where each factors_i is a monomial in s_a, c_a, s_b, c_b (its [`Powers`]).
struct Identity {
    terms: &'static [(i64, i64, Powers)],
    /// The result, a product of two factors of a ± b: sin·sin or sin·cos.
    result: [Trig; 2],
}

/// The normal form spreads these over several terms; robotics texts write the right side.
/// Each entry: (coefficient, coefficient when σ = −1, powers of s_a c_a s_b c_b).
const IDENTITIES: [Identity; 2] = [
    // sin²(a ± b) = s_a² + s_b² − 2 s_a² s_b² ± 2 s_a c_a s_b c_b
    Identity {
        terms: &[
            (1, 1, [2, 0, 0, 0]),
            (1, 1, [0, 0, 2, 0]),
            (-2, -2, [2, 0, 2, 0]),
            (2, -2, [1, 1, 1, 1]),
        ],
        result: [Trig::Sin, Trig::Sin],
    },
    // sin(a ± b) cos(a ± b) = s_a c_a ± s_b c_b − 2 s_a c_a s_b² ∓ 2 s_a² s_b c_b
    Identity {
        terms: &[
            (1, 1, [1, 1, 0, 0]),
            (1, -1, [0, 0, 1, 1]),
            (-2, -2, [1, 1, 2, 0]),
            (-2, 2, [2, 0, 1, 1]),
        ],
        result: [Trig::Sin, Trig::Cos],
    },
];

/// A term split at joints a and b: what it holds besides their sines and cosines.
struct Split {
    rest: Vec<(Atom, u32)>,
    trig: Vec<(Trig, Combo)>,
    signature: Signature,
}

/// A 64-bit mix (splitmix64's finalizer).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The powers of s_a, c_a, s_b, c_b in a term; `None` for a term that holds no sine or
/// cosine of a or b, or a sum of angles that mentions one of them.
fn split_powers(t: &CompactTerm, a: u32, b: u32) -> Option<Powers> {
    let slot = |f: Trig, j: u32| usize::from(f == Trig::Cos) + if j == a { 0 } else { 2 };
    let mut powers = [0u32; 4];
    for &(atom, p) in &t.rest {
        if let Atom::Trig(f, Angle::Theta(j)) = atom
            && (j == a || j == b)
        {
            powers[slot(f, j)] += p;
        }
    }
    for (f, c) in &t.trig {
        match c.as_slice() {
            [(j, 1)] if *j == a || *j == b => powers[slot(*f, *j)] += 1,
            _ if c.iter().any(|(j, _)| *j == a || *j == b) => return None,
            _ => {}
        }
    }
    // A term with no sine or cosine of a or b is no entry of any identity.
    (powers != [0; 4]).then_some(powers)
}

/// What [`split`] gives as its signature, without building it, for a term that has
/// [`split_powers`]: a hash, the sum of its factors' hashes (so that the order of the factors
/// does not matter, as the signature sorts them). Equal signatures hash alike; equal hashes
/// are confirmed on the split.
fn split_hash(t: &CompactTerm, a: u32, b: u32) -> u64 {
    let mut hash = 0u64;
    for &(atom, p) in &t.rest {
        match atom {
            Atom::Trig(_, Angle::Theta(j)) if j == a || j == b => {}
            _ => {
                let key = u64::from(atom.key().unwrap_or(u32::MAX));
                hash = hash.wrapping_add(mix((key << 32) | u64::from(p)));
            }
        }
    }
    for (f, c) in &t.trig {
        if let [(j, 1)] = c.as_slice()
            && (*j == a || *j == b)
        {
            continue;
        }
        let mut h = mix(u64::from(*f == Trig::Cos) | 1 << 40);
        for &(j, sign) in c {
            h = mix(h ^ (u64::from(j) << 8) ^ u64::from(sign as u8));
        }
        hash = hash.wrapping_add(h);
    }
    hash
}

/// `None` when a sum of angles mentions a or b (it cannot be taken apart).
fn split(t: &CompactTerm, a: u32, b: u32) -> Option<Split> {
    let of = |j: u32| j == a || j == b;
    let rest: Vec<(Atom, u32)> = t
        .rest
        .iter()
        .copied()
        .filter(|(atom, _)| !matches!(atom, Atom::Trig(_, Angle::Theta(j)) if of(*j)))
        .collect();
    let mut trig = Vec::new();
    for (f, c) in &t.trig {
        match c.as_slice() {
            [(j, 1)] if of(*j) => {}
            _ if c.iter().any(|(j, _)| *j == a || *j == b) => return None,
            _ => trig.push((*f, c.clone())),
        }
    }
    let signature = (sorted_rest(&rest), sorted(&trig));
    Some(Split {
        rest,
        trig,
        signature,
    })
}

/// One application of an [`IDENTITIES`] entry: the indices of the terms it replaces and
/// the folded term.
fn find_identity(terms: &[CompactTerm]) -> Result<Option<(Vec<usize>, CompactTerm)>, AlgebraError> {
    // The joints whose own sine or cosine some term holds. Each identity has a term s_a² and
    // one s_b² (sin² of a sum), or one s_a c_a and one s_b c_b (sin·cos of a sum), with
    // nothing else of a or b: per joint, whether some term holds s_j² or s_j c_j; joints with
    // neither cannot pair, and the pairs below are looked at only where they can.
    let mut shapes: BTreeMap<u32, (bool, bool)> = BTreeMap::new();
    for t in terms {
        for &(atom, p) in &t.rest {
            if let Atom::Trig(f, Angle::Theta(j)) = atom {
                shapes.entry(j).or_default().0 |= p == 2 && f == Trig::Sin;
            }
        }
        for (f, c) in &t.trig {
            if let [(j, 1)] = c.as_slice() {
                let both = *f == Trig::Sin
                    && t.trig
                        .iter()
                        .any(|(g, d)| *g == Trig::Cos && d.as_slice() == [(*j, 1)]);
                shapes.entry(*j).or_default().1 |= both;
            }
        }
    }
    let joints: Vec<u32> = shapes.keys().copied().collect();
    let shapes: Vec<(bool, bool)> = shapes.into_values().collect();
    for (n, &a) in joints.iter().enumerate() {
        for (m, &b) in joints.iter().enumerate().skip(n + 1) {
            let (sa, pa) = shapes[n];
            let (sb, pb) = shapes[m];
            if !(sa && sb || pa && pb) {
                continue;
            }
            // An identity needs a term of each of its four shapes (powers of s_a, c_a, s_b,
            // c_b): without them all the pair goes no further, and no hash is formed.
            // Only the terms of such a shape are looked at below.
            let shaped = |p: &Powers| IDENTITIES.iter().any(|i| i.terms.iter().any(|e| e.2 == *p));
            let powers: Vec<Option<Powers>> = terms
                .iter()
                .map(|t| split_powers(t, a, b).filter(shaped))
                .collect();
            let possible = IDENTITIES
                .iter()
                .any(|i| i.terms.iter().all(|entry| powers.contains(&Some(entry.2))));
            if !possible {
                continue;
            }
            // Each term's powers of a and b and a hash of the rest (its split's signature):
            // no split is built until a hash and a coefficient match.
            let keys: Vec<Option<(Powers, u64)>> = terms
                .iter()
                .zip(&powers)
                .map(|(t, p)| p.map(|p| (p, split_hash(t, a, b))))
                .collect();
            // The terms by key, each key's in term order.
            let mut by_shape: Vec<((Powers, u64), usize)> = keys
                .iter()
                .enumerate()
                .filter_map(|(k, key)| key.map(|key| (key, k)))
                .collect();
            by_shape.sort_unstable();
            let of_shape = |key: (Powers, u64)| {
                let from = by_shape.partition_point(|(k, _)| *k < key);
                by_shape[from..]
                    .iter()
                    .take_while(move |(k, _)| *k == key)
                    .map(|(_, y)| *y)
            };
            for identity in &IDENTITIES {
                for sign in [1i8, -1] {
                    let coef_of = |entry: &(i64, i64, Powers)| {
                        Rational::int(if sign > 0 { entry.0 } else { entry.1 })
                    };
                    // The first entry fixes k: k = coefficient of the term / its multiple.
                    let first = &identity.terms[0];
                    for (x, key) in keys.iter().enumerate() {
                        let Some((powers, hash)) = *key else { continue };
                        if powers != first.2 {
                            continue;
                        }
                        let k = terms[x].coef.checked_div(coef_of(first))?;
                        let mut used = vec![x];
                        // x's split, built only once a partner's shape and coefficient match.
                        let mut sx: Option<Split> = None;
                        for entry in &identity.terms[1..] {
                            let want = k.checked_mul(coef_of(entry))?;
                            // The first term of that shape, in order, with that coefficient
                            // and the same rest (the hash only narrows the search).
                            let mut found = None;
                            for y in of_shape((entry.2, hash)) {
                                if used.contains(&y) || terms[y].coef != want {
                                    continue;
                                }
                                if sx.is_none() {
                                    sx = split(&terms[x], a, b);
                                }
                                let Some(s) = sx.as_ref() else { break };
                                if split(&terms[y], a, b)
                                    .is_some_and(|t| t.signature == s.signature)
                                {
                                    found = Some(y);
                                    break;
                                }
                            }
                            match found {
                                Some(y) => used.push(y),
                                None => break,
                            }
                        }
                        if used.len() != identity.terms.len() {
                            continue;
                        }
                        let Some(s) = sx else { continue };
                        let combo: Combo = smallvec::smallvec![(a, 1), (b, sign)];
                        let mut trig = s.trig.clone();
                        for f in identity.result {
                            trig.push((f, combo.clone()));
                        }
                        sort_trig(&mut trig);
                        let folded = CompactTerm {
                            coef: k,
                            rest: s.rest.clone(),
                            trig,
                        };
                        return Ok(Some((used, folded)));
                    }
                }
            }
        }
    }
    Ok(None)
}

/// R − R·sin²(sum) = R·cos²(sum), and the other way: [`fold_complement`] for sums.
fn fold_complement_sum(
    a: &CompactTerm,
    b: &CompactTerm,
) -> Result<Option<CompactTerm>, AlgebraError> {
    let (short, long) = if a.trig.len() + 2 == b.trig.len() {
        (a, b)
    } else if b.trig.len() + 2 == a.trig.len() {
        (b, a)
    } else {
        return Ok(None);
    };
    if short.rest != long.rest || long.coef != short.coef.checked_neg()? {
        return Ok(None);
    }
    let mut extra = long.trig.clone();
    for f in &short.trig {
        match extra.iter().position(|g| g == f) {
            Some(k) => {
                extra.remove(k);
            }
            None => return Ok(None),
        }
    }
    let [(t, c), (u, d)] = extra.as_slice() else {
        return Ok(None);
    };
    if t != u || c != d || c.len() < 2 {
        return Ok(None);
    }
    let partner = match t {
        Trig::Sin => Trig::Cos,
        Trig::Cos => Trig::Sin,
    };
    if short.trig.iter().any(|(f, e)| e == c && *f == partner) {
        return Ok(None);
    }
    let mut trig = short.trig.clone();
    trig.push((partner, c.clone()));
    trig.push((partner, c.clone()));
    sort_trig(&mut trig);
    Ok(Some(CompactTerm {
        coef: short.coef.clone(),
        rest: short.rest.clone(),
        trig,
    }))
}

/// What decides whether two terms can fold at all: hashes of `rest` and of `trig` (in order,
/// as the folds compare them), their lengths, and the coefficient.
struct Shape {
    rest: u64,
    trig: u64,
    rest_len: usize,
    trig_len: usize,
    coef: Rational,
    /// The hash of `rest` without its sines and cosines, the number of sine and cosine
    /// factors in all, and whether one of them is squared: what [`fold_shared`] needs.
    params: u64,
    degree: u32,
    squared: bool,
}

fn shape(t: &CompactTerm) -> Shape {
    let rest = t.rest.iter().fold(0u64, |h, (atom, p)| {
        let key = u64::from(atom.key().unwrap_or(u32::MAX));
        mix(h ^ (key << 32) ^ u64::from(*p))
    });
    let trig = t.trig.iter().fold(0u64, |h, (f, c)| {
        let h = mix(h ^ u64::from(*f == Trig::Cos) ^ 1 << 40);
        c.iter().fold(h, |h, &(j, sign)| {
            mix(h ^ (u64::from(j) << 8) ^ u64::from(sign as u8))
        })
    });
    let params = t
        .rest
        .iter()
        .filter(|(atom, _)| !matches!(atom, Atom::Trig(_, Angle::Theta(_))))
        .fold(0u64, |h, (atom, p)| {
            let key = u64::from(atom.key().unwrap_or(u32::MAX));
            mix(h ^ (key << 32) ^ u64::from(*p))
        });
    let squares: Vec<u32> = t
        .rest
        .iter()
        .filter(|(atom, _)| matches!(atom, Atom::Trig(_, Angle::Theta(_))))
        .map(|(_, p)| *p)
        .collect();
    Shape {
        rest,
        trig,
        rest_len: t.rest.len(),
        trig_len: t.trig.len(),
        coef: t.coef.clone(),
        params,
        degree: squares.iter().sum::<u32>() + t.trig.len() as u32,
        squared: squares.iter().any(|p| *p > 1) || has_square(t),
    }
}

/// False only for a pair that no fold takes: every fold needs equal `rest` and `trig` of
/// equal length or two longer (angle sums; sums' complements, opposite coefficients), or
/// equal `trig` and `rest` of equal length or one longer (sin² + cos², equal coefficients;
/// complements, opposite ones), or (an angle sum under a shared square) equal parameters
/// and as many sines and cosines, one squared.
#[inline(always)]
fn may_fold(a: &Shape, b: &Shape) -> bool {
    let opposite = || a.coef.is_negation_of(&b.coef);
    let by_rest = a.rest == b.rest
        && (a.trig_len == b.trig_len || a.trig_len.abs_diff(b.trig_len) == 2 && opposite());
    by_rest
        || a.trig == b.trig
            && (a.rest_len == b.rest_len && a.coef == b.coef
                || a.rest_len.abs_diff(b.rest_len) == 1 && opposite())
        || (a.squared || b.squared)
            && a.params == b.params
            && a.degree == b.degree
            && (a.coef == b.coef || opposite())
}

/// Applies the folds to `terms` until none applies.
fn fold_all(terms: &mut Vec<CompactTerm>) -> Result<(), AlgebraError> {
    // Squares of angle sums first: their four terms are what the other folds would
    // otherwise pair up.
    while let Some((mut used, folded)) = find_identity(terms)? {
        used.sort_unstable();
        for k in used.iter().rev() {
            terms.remove(*k);
        }
        terms.push(folded);
    }
    let merge = |a: &CompactTerm, b: &CompactTerm| -> Result<_, AlgebraError> {
        Ok(match fold(a, b)? {
            Some(m) => Some(m),
            None => match fold_pythagoras(a, b) {
                Some(m) => Some(m),
                None => match fold_complement(a, b)? {
                    Some(m) => Some(m),
                    None => match fold_complement_sum(a, b)? {
                        Some(m) => Some(m),
                        None => fold_shared(a, b)?,
                    },
                },
            },
        })
    };
    // The first pair (i, j), i < j, in order that merges is merged, until none does.
    // After a merge at (i, j) the term at i is new, and every other pair in the rows
    // before it had failed already: those rows need checking against it alone. A row
    // after it whose every pair has failed stays failed (a merge there only removes
    // terms, and a term changed after it is checked against it at once): it is
    // skipped. So each pass looks at the new term's row and the rows not yet
    // checked, and the result is the same as rescanning from (0, 1).
    //
    // A pair that [`may_fold`] rules out is skipped without calling the folds.
    let mut shapes: Vec<Shape> = terms.iter().map(shape).collect();
    let mut failed = vec![false; terms.len()];
    // A merged pair's second term is struck out, not removed, so that no merge moves
    // the terms after it; the live ones, in order, are the list.
    let mut live = vec![true; terms.len()];
    let n = terms.len();
    let mut fresh: Option<usize> = None;
    'outer: loop {
        if let Some(f) = fresh {
            for i in 0..f {
                if !live[i] || !may_fold(&shapes[i], &shapes[f]) {
                    continue;
                }
                if let Some(m) = merge(&terms[i], &terms[f])? {
                    live[f] = false;
                    shapes[i] = shape(&m);
                    terms[i] = m;
                    failed[i] = false;
                    fresh = Some(i);
                    continue 'outer;
                }
            }
        }
        for i in fresh.unwrap_or(0)..n {
            if !live[i] || failed[i] {
                continue;
            }
            for j in i + 1..n {
                if !live[j] || !may_fold(&shapes[i], &shapes[j]) {
                    continue;
                }
                if let Some(m) = merge(&terms[i], &terms[j])? {
                    live[j] = false;
                    shapes[i] = shape(&m);
                    terms[i] = m;
                    fresh = Some(i);
                    continue 'outer;
                }
            }
            failed[i] = true;
        }
        break;
    }
    let mut k = 0;
    terms.retain(|_| {
        k += 1;
        live[k - 1]
    });
    Ok(())
}

impl Compact {
    /// The compact form of `poly`: exact folds only, applied until none applies. A component
    /// with more than [`MAX_COMPACT_TERMS`] terms is folded in parts, the terms that share
    /// their factors besides sines and cosines together; a part that long is left expanded.
    pub fn new(poly: &Poly) -> Result<Compact, AlgebraError> {
        let mut terms: Vec<CompactTerm> = Vec::with_capacity(poly.len());
        poly.try_for_each_run(|coef, run| -> Result<(), AlgebraError> {
            let singles = run
                .iter()
                .filter(|f| f.pow() == 1 && matches!(f.atom(), Atom::Trig(_, Angle::Theta(_))))
                .count();
            let mut rest = Vec::with_capacity(run.len() - singles);
            let mut trig = Vec::with_capacity(singles);
            for f in run {
                match (f.atom(), f.pow()) {
                    (Atom::Trig(tr, Angle::Theta(j)), 1) => {
                        trig.push((tr, smallvec::smallvec![(j, 1)]))
                    }
                    (atom, pow) => rest.push((atom, pow)),
                }
            }
            terms.push(CompactTerm { coef, rest, trig });
            Ok(())
        })?;
        if terms.len() <= MAX_COMPACT_TERMS {
            fold_all(&mut terms)?;
        } else {
            // Every fold keeps a term's factors other than sines and cosines (its rates and
            // its parameters: m₃, Ixx₂, a₂, g): the folds of a long sum are those of its parts
            // that share them, each folded alone while it is short enough.
            let mut parts: BTreeMap<Vec<(Atom, u32)>, Vec<CompactTerm>> = BTreeMap::new();
            for t in terms.drain(..) {
                let key: Vec<(Atom, u32)> = t
                    .rest
                    .iter()
                    .filter(|(a, _)| !matches!(a, Atom::Trig(..)))
                    .copied()
                    .collect();
                parts.entry(key).or_default().push(t);
            }
            for (_, mut part) in parts {
                if part.len() <= MAX_COMPACT_TERMS {
                    fold_all(&mut part)?;
                }
                terms.append(&mut part);
            }
        }
        // Each term's key is built once (it allocates), not once per comparison.
        let keys: Vec<_> = terms.iter().map(CompactTerm::key).collect();
        let mut order: Vec<usize> = (0..terms.len()).collect();
        order.sort_by(|&a, &b| match keys[a].cmp(&keys[b]) {
            Ordering::Equal => terms[a].coef.cmp(&terms[b].coef),
            other => other,
        });
        drop(keys);
        let mut slots: Vec<Option<CompactTerm>> = terms.into_iter().map(Some).collect();
        let terms = order
            .into_iter()
            .map(|k| slots[k].take().expect("each index once"))
            .collect();
        Ok(Compact { terms })
    }

    pub fn terms(&self) -> &[CompactTerm] {
        &self.terms
    }

    /// The value at a point: `atom` gives rates and trig atoms, `theta(j)` joint angle j.
    pub fn eval(
        &self,
        mut atom: impl FnMut(Atom) -> f64,
        mut theta: impl FnMut(u32) -> f64,
    ) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                let mut v = t.coef.to_f64();
                for (a, p) in &t.rest {
                    v *= atom(*a).powi(*p as i32);
                }
                for (trig, combo) in &t.trig {
                    let x: f64 = combo.iter().map(|(j, s)| f64::from(*s) * theta(*j)).sum();
                    v *= match trig {
                        Trig::Sin => x.sin(),
                        Trig::Cos => x.cos(),
                    };
                }
                v
            })
            .sum()
    }

    /// Back to an ordinary polynomial by the addition formulas, for proofs and evaluation.
    pub fn expand(&self) -> Result<Poly, AlgebraError> {
        let mut acc = Poly::zero();
        for t in &self.terms {
            let mut term = Poly::monomial(t.coef.clone(), &t.rest)?;
            for (trig, combo) in &t.trig {
                term = term.mul(&expand_trig(*trig, combo)?)?;
            }
            acc = acc.add(&term)?;
        }
        Ok(acc)
    }
}

/// sin or cos of a signed sum of joint angles, expanded by the addition formulas.
pub fn expand_trig(t: Trig, combo: &[(u32, i8)]) -> Result<Poly, AlgebraError> {
    let (mut sin, mut cos) = (Poly::zero(), Poly::one());
    for &(j, sign) in combo {
        let sj = Poly::atom(Atom::sin(Angle::Theta(j)))?;
        let sj = if sign < 0 { sj.neg()? } else { sj };
        let cj = Poly::atom(Atom::cos(Angle::Theta(j)))?;
        let next_sin = sin.mul(&cj)?.add(&cos.mul(&sj)?)?;
        let next_cos = cos.mul(&cj)?.sub(&sin.mul(&sj)?)?;
        (sin, cos) = (next_sin, next_cos);
    }
    Ok(match t {
        Trig::Sin => sin,
        Trig::Cos => cos,
    })
}
