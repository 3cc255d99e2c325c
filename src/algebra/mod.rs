//! Exact polynomials over joint rates and sines/cosines of angles: the engine's number system.
//!
//! No I/O and no knowledge of mechanism files happen here. A [`Poly`] is
//! canonical by construction (sorted terms, no zero coefficients), so `==`
//! is polynomial equality and iteration order is print order;
//! [`Poly::normal_form`] reduces modulo sin² + cos² = 1 so that `==` on
//! normal forms is equality of trigonometric functions.

mod atom;
mod coefs;
mod compact;
mod display;
mod flat;
mod parse;
mod poly;
mod rational;

use std::collections::BTreeMap;
use std::fmt;

pub use atom::{
    Angle, Atom, Axis, DriveParameter, InertiaComponent, MAX_INDEX, MAX_POW, PLACEMENT_ANGLES, Trig,
};
pub use compact::{Combo, Compact, CompactTerm, MAX_COMPACT_TERMS, expand_trig};
pub use display::{
    Display, FactorView, MINUS, TermSpans, ascii_name, columns, decimal, greek_name,
    greek_name_of_char, latex_name, placement_name, subscript, superscript, write_atom,
    write_factor, write_poly, write_poly_spans, write_terms, write_terms_spans,
};
pub use parse::{ParseError, parse_poly};
pub use poly::{Poly, SinCos, Term, Terms};
pub use rational::{Overflow, Rational};

/// Why an exact operation could not be carried out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlgebraError {
    /// A coefficient left the range of 64-bit integers.
    CoefficientOverflow,
    /// A power of one atom exceeded [`MAX_POW`].
    PowerOverflow,
    /// A joint, row or symbol index exceeded [`MAX_INDEX`].
    IndexOutOfRange,
    /// A polynomial outgrew its storage (2³² factors).
    TooLarge,
    /// A time derivative of a joint acceleration (there are no jerk atoms).
    NotDifferentiable,
}

impl fmt::Display for AlgebraError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AlgebraError::CoefficientOverflow => fmt::Display::fmt(&Overflow, f),
            AlgebraError::PowerOverflow => {
                write!(
                    f,
                    "a power exceeded {MAX_POW}, the largest one a monomial holds"
                )
            }
            AlgebraError::IndexOutOfRange => {
                write!(
                    f,
                    "an index exceeded {MAX_INDEX}, the largest one an atom holds"
                )
            }
            AlgebraError::TooLarge => {
                f.write_str("a polynomial outgrew its storage of 2^32 factors")
            }
            AlgebraError::NotDifferentiable => {
                f.write_str("a joint acceleration cannot be differentiated (there is no jerk atom)")
            }
        }
    }
}

impl std::error::Error for AlgebraError {}

impl From<Overflow> for AlgebraError {
    fn from(_: Overflow) -> Self {
        AlgebraError::CoefficientOverflow
    }
}

/// How atoms are spelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Notation {
    /// The paper's: `−Θ̇₁ s₂ c₃ + Θ̇₂ s₃`.
    Unicode,
    /// The common robotics style: `−q̇₁ S₂ C₃ + q̇₂ S₃`.
    UnicodeQ,
    /// Plain names that SymPy, Octave and Maxima read as written:
    /// `-dtheta1*sin(theta2)*cos(theta3) + dtheta2*sin(theta3)`.
    Ascii,
    /// LaTeX in the paper's notation: `-\dot{\Theta}_{1} s_{2} c_{3}`.
    Latex,
    /// LaTeX in the robotics style: `-\dot{q}_{1} S_{2} C_{3}`.
    LatexQ,
}

/// The character set of a notation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Syntax {
    Unicode,
    Ascii,
    Latex,
}

impl Notation {
    pub fn syntax(self) -> Syntax {
        match self {
            Notation::Unicode | Notation::UnicodeQ => Syntax::Unicode,
            Notation::Ascii => Syntax::Ascii,
            Notation::Latex | Notation::LatexQ => Syntax::Latex,
        }
    }

    /// `true` for the q̇ / S / C style.
    pub fn is_q(self) -> bool {
        matches!(self, Notation::UnicodeQ | Notation::LatexQ)
    }
}

/// What the printer needs to know beyond an atom itself: the names of user symbols
/// (`Angle::Symbol(k)` and `Atom::Symbol(k)` are the `k`-th, in order of first use), and which
/// joints slide (their rates print as ḋ_j, not Θ̇_j).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Symbols {
    names: Vec<String>,
    /// name → index, so that interning stays O(log n) on long chains.
    index: BTreeMap<String, u32>,
    /// The prismatic joints, in increasing order.
    prismatic: Vec<u32>,
    /// How many names share each indexed spelling (`L1` and `L_1` are both `L_1`): a spelling
    /// two names share is not used, so no two symbols print alike.
    indexed: BTreeMap<String, u32>,
    /// A modified (Craig) table: row j's twist prints with Craig's index, α_{j−1}.
    craig: bool,
}

impl Symbols {
    /// Marks joint `j` as prismatic.
    pub fn set_prismatic(&mut self, j: u32) {
        if let Err(at) = self.prismatic.binary_search(&j) {
            self.prismatic.insert(at, j);
        }
    }

    /// Row j's twist prints as Craig's α_{j−1} (a modified table).
    pub fn set_craig(&mut self) {
        self.craig = true;
    }

    /// The index a row's twist prints with: its row, or Craig's row − 1.
    pub fn twist_index(&self, row: u32) -> u32 {
        if self.craig {
            row.saturating_sub(1)
        } else {
            row
        }
    }

    /// `true` when joint `j` is prismatic.
    pub fn is_prismatic(&self, j: u32) -> bool {
        self.prismatic.binary_search(&j).is_ok()
    }

    /// The index of `name`, adding it if new.
    pub fn intern(&mut self, name: &str) -> u32 {
        match self.index(name) {
            Some(k) => k,
            None => {
                let k = self.names.len() as u32;
                self.names.push(name.to_owned());
                self.index.insert(name.to_owned(), k);
                if let Some((base, digits)) = display::split_indexed(name) {
                    *self.indexed.entry(format!("{base}_{digits}")).or_default() += 1;
                }
                k
            }
        }
    }

    pub fn index(&self, name: &str) -> Option<u32> {
        self.index.get(name).copied()
    }

    pub fn name(&self, k: u32) -> Option<&str> {
        self.names.get(k as usize).map(String::as_str)
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    /// A quantity symbol's name (a length, an inertial parameter, gravity) as the user wrote
    /// it, in `syntax`: a name of letters and digits takes the digits as its index (`L1` is
    /// L₁ and `L_{1}`, `J2` is J₂, `d_2` is d₂), a Greek one its letter; a name that would then
    /// print like an atom dhomega generates (`s2` like s₂ = sin θ₂, `d3` like a prismatic
    /// joint's d₃, `m2`, `Ixx1`) or like another symbol keeps its letters as written.
    pub fn quantity_name(&self, name: &str, syntax: Syntax) -> String {
        if syntax == Syntax::Ascii {
            return name.to_owned();
        }
        if let Some(greek) = greek_name(name) {
            return match syntax {
                Syntax::Latex => latex_name(name),
                _ => greek,
            };
        }
        match display::split_indexed(name) {
            Some((base, digits)) if self.indexes(base, digits) => match syntax {
                Syntax::Latex if base.len() == 1 => format!("{base}_{{{digits}}}"),
                Syntax::Latex => format!("\\mathit{{{base}}}_{{{digits}}}"),
                _ => format!("{base}{}", display::subscript_digits(digits)),
            },
            _ => match syntax {
                Syntax::Latex => latex_name(name),
                _ => name.to_owned(),
            },
        }
    }

    /// Whether `base` with the index `digits` is free: no generated atom and no other name
    /// prints so.
    fn indexes(&self, base: &str, digits: &str) -> bool {
        const GENERATED: &[&str] = &[
            "s", "c", "S", "C", "m", "q", "g", "dd", "ddd", "dtheta", "ddtheta", "Ixx", "Iyy",
            "Izz", "Ixy", "Ixz", "Iyz", "MX", "MY", "MZ", "XX", "YY", "ZZ", "XY", "XZ", "YZ", "Ia",
            "Fv", "Fs", "Fsp", "Fsn",
        ];
        if GENERATED.contains(&base) {
            return false;
        }
        if base == "d" && digits.parse::<u32>().is_ok_and(|j| self.is_prismatic(j)) {
            return false;
        }
        self.indexed.get(&format!("{base}_{digits}")).copied() == Some(1)
    }
}

impl Compact {
    /// The compact form printed in `notation`.
    pub fn to_text(&self, notation: Notation, symbols: &Symbols) -> String {
        let mut out = String::new();
        let _ = write_terms(
            &mut out,
            self.terms().iter().map(|t| (t.coef.clone(), t.factors())),
            notation,
            symbols,
        );
        out
    }
}

impl Poly {
    /// A printable view in `notation`.
    pub fn display<'a>(&'a self, notation: Notation, symbols: &'a Symbols) -> Display<'a> {
        Display::new(self, notation, symbols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Poly {
        s.parse().unwrap_or_else(|e| panic!("{s:?}: {e}"))
    }

    fn text(poly: &Poly) -> String {
        poly.display(Notation::Unicode, &Symbols::default())
            .to_string()
    }

    fn ascii(poly: &Poly) -> String {
        poly.display(Notation::Ascii, &Symbols::default())
            .to_string()
    }

    #[test]
    fn canonical_form_makes_equal_polynomials_equal() {
        assert_eq!(p("s2 c3 Θ̇1"), p("Θ̇₁ s₂ c₃"));
        assert_eq!(p("Θ̇₂ s₃ − Θ̇₁ s₂ c₃"), p("-Θ̇₁ s₂ c₃ + Θ̇₂ s₃"));
        assert_eq!(p("Θ̇₁ + Θ̇₁"), p("2 Θ̇₁"));
        assert_eq!(p("Θ̇₁ s₂ − s₂ Θ̇₁"), Poly::zero());
        assert!(p("Θ̇₁ s₂ − s₂ Θ̇₁").is_zero());
        assert_ne!(p("Θ̇₁ s₂"), p("Θ̇₁ c₂"));
    }

    #[test]
    fn print_order_is_rate_index_then_trig_factors_in_joint_order() {
        let omega33 = p("Θ̇₂ s₃ - c₃ s₂ Θ̇₁");
        assert_eq!(text(&omega33), "−Θ̇₁ s₂ c₃ + Θ̇₂ s₃");
        assert_eq!(
            ascii(&omega33),
            "-dtheta1*sin(theta2)*cos(theta3) + dtheta2*sin(theta3)"
        );
        assert_eq!(
            p("-dtheta1*sin(theta2)*cos(theta3) + dtheta2*sin(theta3)"),
            omega33
        );
        assert_eq!(text(&p("Θ̇₃ + c₂ Θ̇₁")), "Θ̇₁ c₂ + Θ̇₃");
        assert_eq!(text(&p("sα₂ s₂ Θ̇₁ + c₁")), "Θ̇₁ s₂ sα₂ + c₁");
    }

    #[test]
    fn arithmetic_is_exact() {
        let a = p("Θ̇₁ s₂ + Θ̇₂");
        let b = p("Θ̇₁ s₂ − Θ̇₂");
        assert_eq!(a.mul(&b).unwrap(), p("Θ̇₁² s₂² − Θ̇₂²"));
        assert_eq!(a.add(&b).unwrap(), p("2 Θ̇₁ s₂"));
        assert_eq!(a.sub(&b).unwrap(), p("2 Θ̇₂"));
        assert_eq!(a.neg().unwrap(), p("−Θ̇₁ s₂ − Θ̇₂"));
        let half = Rational::new(1, 2).unwrap();
        assert_eq!(a.scale(half.clone()).unwrap(), p("1/2 Θ̇₁ s₂ + 1/2 Θ̇₂"));
        assert_eq!(text(&a.scale(half).unwrap()), "1/2 Θ̇₁ s₂ + 1/2 Θ̇₂");
        assert_eq!(a.scale(Rational::ZERO).unwrap(), Poly::zero());
        assert_eq!(text(&Poly::zero()), "0");
        assert_eq!(text(&p("-1/3")), "−1/3");
    }

    #[test]
    fn decimal_coefficients_print_as_the_exact_decimals_they_are_and_parse_back() {
        assert_eq!(decimal(203, 10_000).as_deref(), Some("0.0203"));
        assert_eq!(
            decimal(5_048_291_657, 1_600_000_000).as_deref(),
            Some("3.155182285625")
        );
        assert_eq!(decimal(1, 3 * 10), None);
        assert_eq!(decimal(1, 2), None);
        for text in ["0.0203 Θ̇₁ s₂ − 12.5 c₃", "−0.001 Θ̇₂ + 3/4 Θ̇₁"] {
            let poly = p(text);
            let printed = poly
                .display(Notation::Unicode, &Symbols::default())
                .to_string();
            assert_eq!(p(&printed), poly, "{printed}");
            let ascii = poly
                .display(Notation::Ascii, &Symbols::default())
                .to_string();
            assert_eq!(p(&ascii), poly, "{ascii}");
        }
        assert_eq!(text(&p("0.0203 Θ̇₁")), "0.0203 Θ̇₁");
        assert_eq!(text(&p("1/8 Θ̇₁")), "1/8 Θ̇₁");
        assert_eq!(text(&p("1/16 Θ̇₁")), "0.0625 Θ̇₁");
    }

    #[test]
    fn normal_form_applies_sin2_plus_cos2_equals_one() {
        let lhs = p("Θ̇₁ s₂² + Θ̇₁ c₂²");
        assert_eq!(lhs.normal_form().unwrap(), p("Θ̇₁"));
        assert!(lhs.trig_eq(&p("Θ̇₁")).unwrap());
        assert_eq!(p("c₂⁴").normal_form().unwrap(), p("1 - 2 s₂² + s₂⁴"));
        assert_eq!(p("c₂³").normal_form().unwrap(), p("c₂ - s₂² c₂"));
        assert!(!p("Θ̇₁ s₂").trig_eq(&p("Θ̇₁ c₂")).unwrap());
        // Already reduced polynomials come back unchanged.
        let reduced = p("-Θ̇₁ s₂ c₃ + Θ̇₂ s₃");
        assert_eq!(reduced.normal_form().unwrap(), reduced);
    }

    #[test]
    fn coefficients_past_i128_stay_exact_up_to_the_bound_on_their_bits() {
        // 2^126 + 2^126 = 2^127 is past i128: held in big integers, exact.
        let two63 = Rational::int(1 << 62)
            .checked_mul(Rational::int(2))
            .unwrap();
        let two126 = two63.clone().checked_mul(two63).unwrap();
        let big = Poly::constant(two126);
        let sum = big.add(&big).unwrap();
        assert_eq!(
            sum.as_constant().unwrap().to_string(),
            "170141183460469231731687303715884105728"
        );
        assert_eq!(sum.sub(&big).unwrap().sub(&big).unwrap(), Poly::zero());
        assert_eq!(big.mul(&p("2 Θ̇₁")).unwrap(), sum.mul(&p("Θ̇₁")).unwrap());
        // A coefficient of 2^65536 passes the bound on its bits: a clear error.
        let mut x = Rational::int(1 << 62)
            .checked_mul(Rational::int(4))
            .unwrap();
        for _ in 0..9 {
            x = x.checked_mul(&x).unwrap();
        }
        assert_eq!(x.checked_mul(&x), Err(Overflow));
        let s = p("s₁");
        assert_eq!(s.pow(MAX_POW).unwrap().len(), 1);
        assert_eq!(s.pow(MAX_POW + 1), Err(AlgebraError::PowerOverflow));
    }

    #[test]
    fn symbols_print_and_parse_by_name() {
        let mut symbols = Symbols::default();
        let beta = symbols.intern("beta");
        let foo = symbols.intern("foo");
        let poly = Poly::from_terms([
            (
                Rational::MINUS_ONE,
                &[(Atom::Rate(1), 1), (Atom::sin(Angle::Symbol(beta)), 1)][..],
            ),
            (
                Rational::ONE,
                &[(Atom::Rate(2), 1), (Atom::cos(Angle::Symbol(foo)), 2)][..],
            ),
        ])
        .unwrap();
        let unicode = poly.display(Notation::Unicode, &symbols).to_string();
        let plain = poly.display(Notation::Ascii, &symbols).to_string();
        assert_eq!(unicode, "−Θ̇₁ sβ + Θ̇₂ cos(foo)²");
        assert_eq!(plain, "-dtheta1*sin(beta) + dtheta2*cos(foo)^2");
        assert_eq!(parse_poly(&unicode, &symbols).unwrap(), poly);
        assert_eq!(parse_poly(&plain, &symbols).unwrap(), poly);
        assert!(parse_poly("sin(bar)", &symbols).is_err());
    }

    #[test]
    fn parse_errors_say_where_reading_stopped() {
        assert_eq!(
            "Θ̇₁ s₂ +".parse::<Poly>(),
            Err(ParseError::Syntax { offset: 14 })
        );
        assert!("x₁".parse::<Poly>().is_err());
        assert!("".parse::<Poly>().is_err());
        assert!("1/0".parse::<Poly>().is_err());
    }

    /// A small deterministic generator for the round-trip property.
    struct SplitMix(u64);

    impl SplitMix {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }

        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
    }

    fn random_poly(rng: &mut SplitMix, symbols: &Symbols) -> Poly {
        let mut terms = Vec::new();
        for _ in 0..rng.below(6) {
            let num = rng.below(21) as i64 - 10;
            let den = rng.below(4) as i64 + 1;
            let mut factors = Vec::new();
            for _ in 0..rng.below(5) {
                let j = rng.below(12) as u32 + 1;
                let atom = match rng.below(10) {
                    0 => Atom::Rate(j),
                    1 => Atom::Accel(j),
                    2 => Atom::sin(Angle::Theta(j)),
                    3 => Atom::cos(Angle::Theta(j)),
                    4 => Atom::sin(Angle::Alpha(j)),
                    5 => Atom::cos(Angle::Alpha(j)),
                    6 => Atom::sin(Angle::Placement(j % 6)),
                    7 => Atom::cos(Angle::Placement(j % 6)),
                    8 => Atom::Sign(j),
                    _ if symbols.is_empty() => Atom::Rate(j),
                    _ => Atom::sin(Angle::Symbol(rng.below(symbols.len() as u64) as u32)),
                };
                factors.push((atom, rng.below(3) as u32 + 1));
            }
            terms.push((Rational::new(num, den).unwrap(), factors));
        }
        Poly::from_terms(terms.iter().map(|(c, f)| (c.clone(), f.as_slice()))).unwrap()
    }

    #[test]
    fn print_then_parse_gives_the_same_polynomial() {
        let mut symbols = Symbols::default();
        for name in ["beta", "phi_1", "gripper"] {
            symbols.intern(name);
        }
        let mut rng = SplitMix(2001);
        for _ in 0..2000 {
            let poly = random_poly(&mut rng, &symbols);
            for notation in [Notation::Unicode, Notation::Ascii] {
                let printed = poly.display(notation, &symbols).to_string();
                let back = parse_poly(&printed, &symbols)
                    .unwrap_or_else(|e| panic!("{printed:?} does not parse: {e}"));
                assert_eq!(back, poly, "{printed:?}");
            }
        }
    }

    #[test]
    fn normal_form_agrees_with_evaluation() {
        // Normal form changes the polynomial but not its value as a function.
        let symbols = Symbols::default();
        let mut rng = SplitMix(7);
        for _ in 0..300 {
            let poly = random_poly(&mut rng, &symbols);
            let nf = poly.normal_form().unwrap();
            let angle = |atom: Atom, x: f64| match atom {
                Atom::Trig(Trig::Sin, _) => x.sin(),
                Atom::Trig(Trig::Cos, _) => x.cos(),
                _ => 0.3 * f64::from(atom.key().unwrap_or(0) >> 10) - 1.0,
            };
            let value = |atom: Atom| {
                let x = match atom {
                    Atom::Trig(_, Angle::Theta(j)) => 0.7 * f64::from(j),
                    Atom::Trig(_, Angle::Alpha(j)) => -0.4 * f64::from(j),
                    Atom::Trig(_, Angle::Placement(k)) => 0.25 + f64::from(k),
                    Atom::Trig(_, Angle::Symbol(k)) => 1.1 + f64::from(k),
                    _ => 0.0,
                };
                angle(atom, x)
            };
            let (a, b) = (poly.eval(value), nf.eval(value));
            assert!(
                (a - b).abs() < 1e-9 * (1.0 + a.abs()),
                "{poly:?}: {a} vs {b}"
            );
        }
    }
}

#[cfg(test)]
mod overflow {
    use super::*;

    #[test]
    fn binomial_coefficients_are_exact_below_and_past_128_bits() {
        let x: Poly = "Θ̇₁ + Θ̇₂".parse().unwrap();
        // C(60, 30) = 118 264 581 564 861 424: the right answer.
        let p = x.pow(60).unwrap();
        let middle = p
            .terms()
            .find(|t| t.factors().any(|(a, k)| a == Atom::Rate(1) && k == 30))
            .unwrap();
        assert_eq!(middle.coef(), Rational::int(118_264_581_564_861_424));
        // C(70, 35) ≈ 1.1e20 is past 64 bits and still exact.
        let p = x.pow(70).unwrap();
        let middle = p
            .terms()
            .find(|t| t.factors().any(|(a, k)| a == Atom::Rate(1) && k == 35))
            .unwrap();
        assert_eq!(
            middle.coef().small_parts(),
            Some((112_186_277_816_662_845_432, 1))
        );
        // C(132, 66) ≈ 3.8e38 is past i128, and exact.
        let p = x.pow(132).unwrap();
        let middle = p
            .terms()
            .find(|t| t.factors().any(|(a, k)| a == Atom::Rate(1) && k == 66))
            .unwrap();
        assert!(middle.coef().is_big());
        assert_eq!(
            middle.coef().to_string(),
            "377389666165540953244592352291892721700"
        );
        assert_eq!(
            AlgebraError::CoefficientOverflow.to_string(),
            "exact arithmetic stopped: a coefficient would pass 65 536 bits (about 19 700 digits)"
        );
    }
}
