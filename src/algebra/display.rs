//! Printing polynomials in the paper's Unicode notation and in plain ASCII.

use std::fmt::{self, Write};

use super::atom::{Angle, Atom, Trig};
use super::poly::Poly;
use super::{Notation, Rational, Symbols, Syntax};

const SUBSCRIPTS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// The Unicode minus sign used in text output (the parser also takes `-`).
pub const MINUS: char = '−';

/// Writes `n` in decimal, each digit spelled by `digit` (plain or subscript), with no
/// allocation: the text of a long chain has tens of millions of indices.
fn write_digits(out: &mut impl Write, n: u32, digit: impl Fn(u8) -> char) -> fmt::Result {
    let mut buf = [0u8; 10];
    let mut at = buf.len();
    let mut n = n;
    loop {
        at -= 1;
        buf[at] = (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    buf[at..].iter().try_for_each(|&d| out.write_char(digit(d)))
}

fn write_plain(out: &mut impl Write, n: u32) -> fmt::Result {
    write_digits(out, n, |d| char::from(b'0' + d))
}

fn write_subscript(out: &mut impl Write, n: u32) -> fmt::Result {
    write_digits(out, n, |d| SUBSCRIPTS[usize::from(d)])
}

pub fn subscript(n: u32) -> String {
    n.to_string()
        .bytes()
        .map(|b| SUBSCRIPTS[(b - b'0') as usize])
        .collect()
}

pub fn superscript(n: u32) -> String {
    n.to_string()
        .bytes()
        .map(|b| SUPERSCRIPTS[(b - b'0') as usize])
        .collect()
}

pub(crate) const GREEK: [(&str, char); 24] = [
    ("alpha", 'α'),
    ("beta", 'β'),
    ("gamma", 'γ'),
    ("delta", 'δ'),
    ("epsilon", 'ε'),
    ("zeta", 'ζ'),
    ("eta", 'η'),
    ("theta", 'θ'),
    ("iota", 'ι'),
    ("kappa", 'κ'),
    ("lambda", 'λ'),
    ("mu", 'μ'),
    ("nu", 'ν'),
    ("xi", 'ξ'),
    ("omicron", 'ο'),
    ("pi", 'π'),
    ("rho", 'ρ'),
    ("sigma", 'σ'),
    ("tau", 'τ'),
    ("upsilon", 'υ'),
    ("phi", 'φ'),
    ("chi", 'χ'),
    ("psi", 'ψ'),
    ("omega", 'ω'),
];

/// `β` → `beta`: the name of a Greek letter.
pub fn greek_name_of_char(c: char) -> Option<&'static str> {
    GREEK.iter().find(|(_, g)| *g == c).map(|(n, _)| *n)
}

/// `L1` → (`L`, `1`), `d_2` → (`d`, `2`): a name of ASCII letters, an optional `_` and digits.
pub(crate) fn split_indexed(name: &str) -> Option<(&str, &str)> {
    let letters_end = name.find(|c: char| !c.is_ascii_alphabetic())?;
    let (letters, rest) = name.split_at(letters_end);
    let digits = rest.strip_prefix('_').unwrap_or(rest);
    (!letters.is_empty() && !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
        .then_some((letters, digits))
}

/// ASCII digits as subscript digits.
pub(crate) fn subscript_digits(digits: &str) -> String {
    digits
        .bytes()
        .map(|b| SUBSCRIPTS[(b - b'0') as usize])
        .collect()
}

/// The name of placement angle `k` (`base_roll`, …, `tool_yaw`).
pub fn placement_name(k: u32) -> &'static str {
    super::atom::PLACEMENT_ANGLES
        .get(k as usize)
        .copied()
        .unwrap_or("placement")
}

/// `beta` → `β`, `alpha2` → `α₂`, `phi_1` → `φ₁`; `None` for other names.
pub fn greek_name(name: &str) -> Option<String> {
    let letters_end = name
        .find(|c: char| !c.is_ascii_alphabetic())
        .unwrap_or(name.len());
    let (letters, rest) = name.split_at(letters_end);
    let greek = GREEK.iter().find(|(n, _)| *n == letters)?.1;
    let digits = rest.strip_prefix('_').unwrap_or(rest);
    if !digits.bytes().all(|b| b.is_ascii_digit()) || (rest.starts_with('_') && digits.is_empty()) {
        return None;
    }
    let mut out = String::from(greek);
    for b in digits.bytes() {
        out.push(SUBSCRIPTS[(b - b'0') as usize]);
    }
    Some(out)
}

/// A factor as printed: an atom, or the sine/cosine of a signed sum of joint angles
/// (`s₂₃ = sin(θ₂ + θ₃)`), which only the compact notation produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FactorView<'a> {
    Atom(Atom),
    ThetaSum(Trig, &'a [(u32, i8)]),
    /// A parenthesised sum of rates a collected term shares (`(Θ̇₂ + Θ̇₃)` in `−(Θ̇₂ + Θ̇₃) s₄`),
    /// which only the collected notation produces.
    Sum(&'a [(Rational, Atom)]),
}

/// A polynomial paired with what it needs to print itself.
pub struct Display<'a> {
    poly: &'a Poly,
    notation: Notation,
    symbols: &'a Symbols,
}

impl<'a> Display<'a> {
    pub fn new(poly: &'a Poly, notation: Notation, symbols: &'a Symbols) -> Display<'a> {
        Display {
            poly,
            notation,
            symbols,
        }
    }
}

/// `\mathrm{foo}`, `\beta`, `\phi_{1}` for a symbol name in LaTeX.
pub fn latex_name(name: &str) -> String {
    let letters_end = name
        .find(|c: char| !c.is_ascii_alphabetic())
        .unwrap_or(name.len());
    let (letters, rest) = name.split_at(letters_end);
    let digits = rest.strip_prefix('_').unwrap_or(rest);
    if greek_name(name).is_some() {
        let mut out = format!("\\{letters}");
        if !digits.is_empty() {
            out += &format!("_{{{digits}}}");
        }
        return out;
    }
    format!("\\mathrm{{{}}}", name.replace('_', "\\_"))
}

fn join_indices(parts: &[(u32, i8)], unicode: bool) -> String {
    let wide = parts.iter().any(|(j, _)| *j >= 10);
    let mut out = String::new();
    for (n, (j, sign)) in parts.iter().enumerate() {
        if *sign < 0 {
            out.push_str(if unicode { "₋" } else { "-" });
        } else if n > 0 && wide {
            out.push(',');
        }
        out += &if unicode {
            subscript(*j)
        } else {
            j.to_string()
        };
    }
    out
}

/// An atom's ASCII spelling (`m3`, `xc3`, `Ixx3`, `dtheta2`): the name JSON and generated
/// code give it.
pub fn ascii_name(atom: Atom, symbols: &Symbols) -> String {
    let mut out = String::new();
    write_factor(&mut out, FactorView::Atom(atom), Notation::Ascii, symbols)
        .expect("writing into a String does not fail");
    out
}

/// `num/den` as the exact decimal it is, when `den` is at least 10 and has no prime factor
/// but 2 and 5 (as every coefficient made from a file's decimals has): `203/10000` is
/// `0.0203`. Smaller denominators (`1/2`, `3/4`) stay fractions.
pub fn decimal(num: u128, den: u128) -> Option<String> {
    if den < 10 {
        return None;
    }
    let (mut twos, mut fives, mut rest) = (0u32, 0u32, den);
    while rest % 2 == 0 {
        rest /= 2;
        twos += 1;
    }
    while rest % 5 == 0 {
        rest /= 5;
        fives += 1;
    }
    if rest != 1 {
        return None;
    }
    let places = twos.max(fives);
    let scale = 10u128.checked_pow(places)?;
    let scaled = num.checked_mul(scale / den)?;
    let (whole, fraction) = (scaled / scale, scaled % scale);
    let digits = format!("{fraction:0width$}", width = places as usize);
    Some(format!("{whole}.{}", digits.trim_end_matches('0')))
}

/// |coef| of a coefficient past 128 bits, in the printer's rules: an integer, a decimal
/// where the denominator is 2ᵃ5ᵇ (and at least 10), a fraction otherwise.
fn big_magnitude_text(coef: &Rational, syntax: Syntax) -> String {
    // The magnitude from the parts, not |coef| as a value: that would intern a new big
    // value in the arena for every negative coefficient printed.
    let (num, den) = coef.to_bigint_parts();
    let num = num.magnitude();
    if den == 1.into() {
        return num.to_string();
    }
    if den >= 10.into()
        && let Some(d) = coef.decimal_text()
    {
        return d.trim_start_matches('-').to_owned();
    }
    match syntax {
        Syntax::Latex => format!("\\frac{{{num}}}{{{den}}}"),
        _ => format!("{num}/{den}"),
    }
}

/// Writes one factor, without its power.
pub fn write_factor(
    out: &mut impl Write,
    factor: FactorView<'_>,
    notation: Notation,
    symbols: &Symbols,
) -> fmt::Result {
    let q = notation.is_q();
    let (sin_letter, cos_letter) = if q { ('S', 'C') } else { ('s', 'c') };
    let letter = |t: Trig| match t {
        Trig::Sin => sin_letter,
        Trig::Cos => cos_letter,
    };
    let long = |t: Trig| match t {
        Trig::Sin => "sin",
        Trig::Cos => "cos",
    };
    match (factor, notation.syntax()) {
        // sgn(Θ̇_j): `sgn(Θ̇₁)`, ASCII `sign(dtheta1)` (SymPy's, Octave's and Maxima's sign,
        // 0 at 0), LaTeX `\operatorname{sgn}(\dot{\Theta}_{1})`.
        (FactorView::Atom(Atom::Sign(j)), syntax) => {
            out.write_str(match syntax {
                Syntax::Unicode => "sgn(",
                Syntax::Ascii => "sign(",
                Syntax::Latex => "\\operatorname{sgn}(",
            })?;
            write_factor(out, FactorView::Atom(Atom::Rate(j)), notation, symbols)?;
            out.write_char(')')
        }
        (FactorView::Sum(inner), _) => {
            out.write_char('(')?;
            write_terms(
                out,
                inner
                    .iter()
                    .map(|(c, a)| (c.clone(), std::iter::once((FactorView::Atom(*a), 1)))),
                notation,
                symbols,
            )?;
            out.write_char(')')
        }
        // A prismatic joint's rate and acceleration: ḋ_j, d̈_j (q̇_j, q̈_j in the q style).
        (FactorView::Atom(Atom::Rate(j) | Atom::Accel(j)), syntax)
            if symbols.is_prismatic(j) && !(q && syntax != Syntax::Ascii) =>
        {
            let accel = matches!(factor, FactorView::Atom(Atom::Accel(_)));
            match (syntax, accel) {
                (Syntax::Unicode, false) => write!(out, "ḋ{}", subscript(j)),
                (Syntax::Unicode, true) => write!(out, "d̈{}", subscript(j)),
                (Syntax::Ascii, false) => write!(out, "dd{j}"),
                (Syntax::Ascii, true) => write!(out, "ddd{j}"),
                (Syntax::Latex, false) => write!(out, "\\dot{{d}}_{{{j}}}"),
                (Syntax::Latex, true) => write!(out, "\\ddot{{d}}_{{{j}}}"),
            }
        }
        (FactorView::Atom(Atom::Mass(j)), Syntax::Unicode) => write!(out, "m{}", subscript(j)),
        (FactorView::Atom(Atom::Mass(j)), Syntax::Ascii) => write!(out, "m{j}"),
        (FactorView::Atom(Atom::Mass(j)), Syntax::Latex) => write!(out, "m_{{{j}}}"),
        (FactorView::Atom(Atom::Com(j, axis)), Syntax::Unicode) => {
            write!(out, "{}\u{304}{}", axis.name(), subscript(j))
        }
        (FactorView::Atom(Atom::Com(j, axis)), Syntax::Ascii) => {
            write!(out, "{}c{j}", axis.name())
        }
        (FactorView::Atom(Atom::Com(j, axis)), Syntax::Latex) => {
            write!(out, "\\bar{{{}}}_{{{j}}}", axis.name())
        }
        (FactorView::Atom(Atom::Slide(j)), Syntax::Unicode) => write!(out, "d{}", subscript(j)),
        (FactorView::Atom(Atom::Slide(j)), Syntax::Ascii) => write!(out, "d{j}"),
        (FactorView::Atom(Atom::Slide(j)), Syntax::Latex) => write!(out, "d_{{{j}}}"),
        (FactorView::Atom(Atom::Gravity), _) => out.write_char('g'),
        (FactorView::Atom(Atom::FirstMoment(j, axis)), syntax) => {
            let name = format!("M{}", axis.name().to_uppercase());
            match syntax {
                Syntax::Unicode => write!(out, "{name}{}", subscript(j)),
                Syntax::Ascii => write!(out, "{name}{j}"),
                Syntax::Latex => write!(out, "\\mathit{{{name}}}_{{{j}}}"),
            }
        }
        // Ia₂, Fv₂, Fs₂, Fs₂⁺, Fs₂⁻ (ASCII Ia2, Fv2, Fs2, Fsp2, Fsn2; LaTeX I_{a,2}, …).
        (FactorView::Atom(Atom::Drive(j, p)), syntax) => {
            use super::atom::DriveParameter as D;
            let (head, tail, sign) = match p {
                D::RotorInertia => ("I", "a", ""),
                D::Viscous => ("F", "v", ""),
                D::Coulomb => ("F", "s", ""),
                D::CoulombPositive => ("F", "s", "+"),
                D::CoulombNegative => ("F", "s", "-"),
            };
            match syntax {
                Syntax::Unicode => write!(
                    out,
                    "{head}{tail}{}{}",
                    subscript(j),
                    match sign {
                        "+" => "⁺",
                        "-" => "⁻",
                        _ => "",
                    }
                ),
                Syntax::Ascii => write!(out, "{}{j}", p.ascii()),
                Syntax::Latex if sign.is_empty() => write!(out, "{head}_{{{tail},{j}}}"),
                Syntax::Latex => write!(out, "{head}_{{{tail},{j}}}^{{{sign}}}"),
            }
        }
        (FactorView::Atom(Atom::OriginInertia(j, c)), syntax) => {
            let name = c.axes().to_uppercase();
            match syntax {
                Syntax::Unicode => write!(out, "{name}{}", subscript(j)),
                Syntax::Ascii => write!(out, "{name}{j}"),
                Syntax::Latex => write!(out, "\\mathit{{{name}}}_{{{j}}}"),
            }
        }
        (FactorView::Atom(Atom::Symbol(k)), syntax) => {
            out.write_str(&symbols.quantity_name(symbols.name(k).unwrap_or("?"), syntax))
        }
        (FactorView::Atom(Atom::Rate(j)), Syntax::Unicode) => {
            out.write_str(if q { "q̇" } else { "Θ̇" })?;
            write_subscript(out, j)
        }
        (FactorView::Atom(Atom::Rate(j)), Syntax::Ascii) => {
            out.write_str("dtheta")?;
            write_plain(out, j)
        }
        (FactorView::Atom(Atom::Accel(j)), Syntax::Unicode) => {
            write!(out, "{}{}", if q { "q̈" } else { "Θ̈" }, subscript(j))
        }
        (FactorView::Atom(Atom::Accel(j)), Syntax::Ascii) => write!(out, "ddtheta{j}"),
        (FactorView::Atom(Atom::Inertia(j, c)), Syntax::Unicode) => {
            write!(out, "I{}{}", c.axes(), subscript(j))
        }
        (FactorView::Atom(Atom::Inertia(j, c)), Syntax::Ascii) => write!(out, "I{}{j}", c.axes()),
        (FactorView::Atom(Atom::Inertia(j, c)), Syntax::Latex) => {
            write!(out, "I_{{{},{j}}}", c.axes())
        }
        (FactorView::Atom(Atom::Accel(j)), Syntax::Latex) => {
            write!(
                out,
                "{}_{{{j}}}",
                if q { "\\ddot{q}" } else { "\\ddot{\\Theta}" }
            )
        }
        (FactorView::Atom(Atom::Rate(j)), Syntax::Latex) => {
            write!(
                out,
                "{}_{{{j}}}",
                if q { "\\dot{q}" } else { "\\dot{\\Theta}" }
            )
        }
        (FactorView::Atom(Atom::Trig(t, angle)), syntax) => match (angle, syntax) {
            (Angle::Theta(j), Syntax::Unicode) => {
                out.write_char(letter(t))?;
                write_subscript(out, j)
            }
            // ASCII spells every sine and cosine as the call it is, so that SymPy, Octave
            // and Maxima read the text as written.
            (Angle::Theta(j), Syntax::Ascii) => {
                write!(out, "{}(theta", long(t))?;
                write_plain(out, j)?;
                out.write_char(')')
            }
            (Angle::Theta(j), Syntax::Latex) => write!(out, "{}_{{{j}}}", letter(t)),
            // A modified table's twists print with Craig's index (row 2's is α₁); ASCII, JSON
            // and code name it by its row, as the file's `alpha2` does.
            (Angle::Alpha(j), Syntax::Unicode) => {
                write!(out, "{}α{}", letter(t), subscript(symbols.twist_index(j)))
            }
            (Angle::Alpha(j), Syntax::Ascii) => write!(out, "{}(alpha{j})", long(t)),
            (Angle::Alpha(j), Syntax::Latex) => {
                write!(
                    out,
                    "{}_{{\\alpha_{{{}}}}}",
                    letter(t),
                    symbols.twist_index(j)
                )
            }
            // A placement angle prints as a non-Greek symbol does, by its name (`sin(tool_yaw)`).
            (Angle::Placement(k), Syntax::Latex) => {
                write!(out, "\\{}({})", long(t), latex_name(placement_name(k)))
            }
            (Angle::Placement(k), _) => write!(out, "{}({})", long(t), placement_name(k)),
            (Angle::Symbol(k), syntax) => {
                let name = symbols.name(k).unwrap_or("?");
                match (greek_name(name), syntax) {
                    (Some(g), Syntax::Unicode) => write!(out, "{}{g}", letter(t)),
                    (Some(_), Syntax::Latex) => {
                        write!(out, "{}_{{{}}}", letter(t), latex_name(name))
                    }
                    (None, Syntax::Latex) => write!(out, "\\{}({})", long(t), latex_name(name)),
                    _ => write!(out, "{}({name})", long(t)),
                }
            }
        },
        (FactorView::ThetaSum(t, parts), Syntax::Unicode) => {
            write!(out, "{}{}", letter(t), join_indices(parts, true))
        }
        (FactorView::ThetaSum(t, parts), Syntax::Latex) => {
            write!(out, "{}_{{{}}}", letter(t), join_indices(parts, false))
        }
        (FactorView::ThetaSum(t, parts), Syntax::Ascii) => {
            let mut arg = String::new();
            for (n, (j, sign)) in parts.iter().enumerate() {
                match (n, *sign < 0) {
                    (0, true) => arg.push('-'),
                    (0, false) => {}
                    (_, true) => arg.push_str(" - "),
                    (_, false) => arg.push_str(" + "),
                }
                arg += &format!("theta{j}");
            }
            write!(out, "{}({arg})", long(t))
        }
    }
}

/// Writes one atom, without its power.
pub fn write_atom(
    out: &mut impl Write,
    atom: Atom,
    notation: Notation,
    symbols: &Symbols,
) -> fmt::Result {
    write_factor(out, FactorView::Atom(atom), notation, symbols)
}

/// log2 of the most slots of [`write_terms`]'s cache of atom texts (a short sum gets fewer:
/// a slot per two factors it could hold, at least 16).
const CACHE_BITS: u32 = 10;
/// The same for coefficients.
const COEF_BITS: u32 = 6;

/// `^pow` in the syntax, nothing for a first power.
fn write_power(f: &mut impl Write, pow: u32, syntax: Syntax) -> fmt::Result {
    if pow > 1 {
        match syntax {
            Syntax::Unicode => f.write_str(&superscript(pow))?,
            Syntax::Ascii => write!(f, "^{pow}")?,
            Syntax::Latex => write!(f, "^{{{pow}}}")?,
        }
    }
    Ok(())
}

/// A coefficient's magnitude, |numerator| and denominator.
type Magnitude = (u128, i128);

/// One sum being written: the syntax's signs, and texts written once and copied after (a long
/// sum repeats a few dozen atoms to a power, and a few lengths, thousands of times).
struct Printer<'s> {
    notation: Notation,
    symbols: &'s Symbols,
    /// The minus operator, with its spaces: ` − ` (Unicode) or ` - `.
    minus: &'static str,
    times: &'static str,
    /// Keyed by the atom's packed key and the power; u64::MAX is no code (powers stay small).
    /// Each text with its columns.
    atoms: Vec<(u64, String, usize)>,
    /// log2 of the slots of `atoms`.
    bits: u32,
    coefs: Vec<(Option<Magnitude>, String, usize)>,
    terms: usize,
    /// The bytes written so far, and the columns of the term being written.
    bytes: usize,
    columns: usize,
    /// Each term's first byte and columns, when asked for ([`TermSpans`]).
    spans: Option<Vec<(usize, usize)>>,
    /// A factor the cache does not hold, written before it is measured.
    scratch: String,
}

/// Where the terms of a printed sum are: each term's first byte (its operator; the space
/// before it separates it from the term before and belongs to neither) and the columns it
/// takes on a terminal. What wrapping a long sum needs, without reading the text again.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TermSpans(Vec<(usize, usize)>);

impl TermSpans {
    /// Spans from each term's first byte and columns, as a test finds them in a text.
    #[cfg(test)]
    pub(crate) fn from_pairs(pairs: Vec<(usize, usize)>) -> TermSpans {
        TermSpans(pairs)
    }

    /// Each term of `text` (printed with these spans) and its columns, in order.
    pub fn terms<'t>(&'t self, text: &'t str) -> impl Iterator<Item = (&'t str, usize)> + 't {
        self.0
            .iter()
            .enumerate()
            .map(move |(n, &(start, columns))| {
                let end = self.0.get(n + 1).map_or(text.len(), |next| next.0 - 1);
                (&text[start..end], columns)
            })
    }
}

/// The columns `s` takes on a terminal: its characters, combining marks (the dot of Θ̇, the bar
/// of x̄) taking none.
pub fn columns(s: &str) -> usize {
    // Counted on the bytes: one column per character's first byte, none for a combining mark
    // (U+0300..U+033F is 0xCC 0x80..0xBF, U+0340..U+036F is 0xCD 0x80..0xAF).
    let bytes = s.as_bytes();
    let mut n = 0;
    for (k, &b) in bytes.iter().enumerate() {
        let combining = b == 0xCC || (b == 0xCD && bytes.get(k + 1).is_some_and(|&x| x < 0xB0));
        if (b & 0xC0) != 0x80 && !combining {
            n += 1;
        }
    }
    n
}

impl<'s> Printer<'s> {
    /// A printer for a sum of about `terms` terms.
    fn new(notation: Notation, symbols: &'s Symbols, terms: usize) -> Printer<'s> {
        let syntax = notation.syntax();
        let bits = terms
            .saturating_mul(8)
            .next_power_of_two()
            .trailing_zeros()
            .clamp(4, CACHE_BITS);
        Printer {
            notation,
            symbols,
            minus: if syntax == Syntax::Unicode {
                " − "
            } else {
                " - "
            },
            times: if syntax == Syntax::Ascii { "*" } else { " " },
            atoms: vec![(u64::MAX, String::new(), 0); 1 << bits],
            bits,
            coefs: vec![(None, String::new(), 0); 1 << COEF_BITS],
            terms: 0,
            bytes: 0,
            columns: 0,
            spans: None,
            scratch: String::new(),
        }
    }

    /// Writes `text` of `columns` columns.
    fn put(&mut self, f: &mut impl Write, text: &str, columns: usize) -> fmt::Result {
        self.bytes += text.len();
        self.columns += columns;
        f.write_str(text)
    }

    /// Closes the term being written, whose columns are now known.
    fn close_term(&mut self) {
        if let Some(last) = self.spans.as_mut().and_then(|s| s.last_mut()) {
            last.1 = self.columns;
        }
    }

    /// The separator between a term's factors.
    fn times(&mut self, f: &mut impl Write) -> fmt::Result {
        let times = self.times;
        self.put(f, times, times.len())
    }

    /// A term's sign (or operator) and its coefficient, which a term of factors omits when it
    /// is ±1; whether the coefficient was written.
    fn start(
        &mut self,
        f: &mut impl Write,
        coef: Rational,
        factors: bool,
    ) -> Result<bool, fmt::Error> {
        if self.terms > 0 {
            self.close_term();
        }
        // A term begins at its operator: the space before it belongs to neither term.
        let first = usize::from(self.terms > 0);
        if let Some(spans) = self.spans.as_mut() {
            spans.push((self.bytes + first, 0));
        }
        self.columns = 0;
        let (sign, width) = match (self.terms, coef.is_negative()) {
            (0, true) => (&self.minus[1..self.minus.len() - 1], 1),
            (0, false) => ("", 0),
            (_, true) => (self.minus, 2),
            (_, false) => (" + ", 2),
        };
        self.put(f, sign, width)?;
        self.terms += 1;
        let Some((num, den)) = coef.small_parts() else {
            // A coefficient past 128 bits: written out, not cached (each is long and rare).
            let text = big_magnitude_text(&coef, self.notation.syntax());
            self.bytes += text.len();
            self.columns += text.len();
            return f.write_str(&text).map(|()| true);
        };
        let magnitude = (num.unsigned_abs(), den);
        if magnitude == (1, 1) && factors {
            return Ok(false);
        }
        // A direct-mapped cache: one slot per hash, a miss rewrites it (denominators are
        // positive).
        let code = magnitude.0.wrapping_mul(31) ^ magnitude.1.unsigned_abs();
        let slot = ((code as u64 ^ (code >> 64) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            >> (64 - COEF_BITS)) as usize;
        let entry = &mut self.coefs[slot];
        if entry.0 != Some(magnitude) {
            entry.2 = usize::MAX;
            entry.1.clear();
            let text = &mut entry.1;
            match (
                magnitude.1,
                decimal(magnitude.0, magnitude.1 as u128),
                self.notation.syntax(),
            ) {
                (1, _, _) => write!(text, "{}", magnitude.0)?,
                (_, Some(d), _) => text.push_str(&d),
                (d, None, Syntax::Latex) => write!(text, "\\frac{{{}}}{{{d}}}", magnitude.0)?,
                (d, None, _) => write!(text, "{}/{d}", magnitude.0)?,
            }
            entry.0 = Some(magnitude);
            entry.2 = columns(&entry.1);
        }
        self.bytes += entry.1.len();
        self.columns += entry.2;
        f.write_str(&entry.1)?;
        Ok(true)
    }

    /// An atom to a power, by its packed key, from the cache.
    fn packed(
        &mut self,
        f: &mut impl Write,
        key: u32,
        pow: u32,
        atom: impl FnOnce() -> Atom,
    ) -> fmt::Result {
        let (text, width) = self.atom_text(key, pow, atom)?;
        let len = text.len();
        f.write_str(text)?;
        self.bytes += len;
        self.columns += width;
        Ok(())
    }

    /// The text of an atom to a power and its columns, from the cache (written on a miss).
    fn atom_text(
        &mut self,
        key: u32,
        pow: u32,
        atom: impl FnOnce() -> Atom,
    ) -> Result<(&str, usize), fmt::Error> {
        let code = (u64::from(key) << 32) | u64::from(pow);
        let slot = (code.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - self.bits)) as usize;
        let entry = &mut self.atoms[slot];
        if entry.0 != code {
            entry.1.clear();
            write_factor(
                &mut entry.1,
                FactorView::Atom(atom()),
                self.notation,
                self.symbols,
            )?;
            write_power(&mut entry.1, pow, self.notation.syntax())?;
            entry.0 = code;
            entry.2 = columns(&entry.1);
        }
        Ok((&entry.1, entry.2))
    }

    fn factor(&mut self, f: &mut impl Write, factor: FactorView<'_>, pow: u32) -> fmt::Result {
        if let FactorView::Atom(atom) = factor
            && let Some(key) = atom.key()
        {
            return self.packed(f, key, pow, || atom);
        }
        // Written aside first, for its columns; the buffer is the printer's, reused.
        let mut text = std::mem::take(&mut self.scratch);
        text.clear();
        write_factor(&mut text, factor, self.notation, self.symbols)?;
        write_power(&mut text, pow, self.notation.syntax())?;
        let width = columns(&text);
        let written = self.put(f, &text, width);
        self.scratch = text;
        written
    }

    /// `0` for a sum of no terms; the spans, when asked for.
    fn finish(mut self, f: &mut impl Write) -> Result<TermSpans, fmt::Error> {
        if self.terms == 0 {
            if let Some(spans) = self.spans.as_mut() {
                spans.push((0, 0));
            }
            self.columns = 0;
            self.put(f, "0", 1)?;
        }
        self.close_term();
        Ok(TermSpans(self.spans.unwrap_or_default()))
    }
}

/// Writes a sum of terms `coef · Π factor^pow` in `notation`; `0` when there are none.
pub fn write_terms<'f, F>(
    f: &mut impl Write,
    terms: impl Iterator<Item = (Rational, F)>,
    notation: Notation,
    symbols: &Symbols,
) -> fmt::Result
where
    F: IntoIterator<Item = (FactorView<'f>, u32)>,
    F::IntoIter: ExactSizeIterator,
{
    write_terms_spans(f, terms, notation, symbols, false).map(drop)
}

/// [`write_terms`], and where its terms are when `spans`.
pub fn write_terms_spans<'f, F>(
    f: &mut impl Write,
    terms: impl Iterator<Item = (Rational, F)>,
    notation: Notation,
    symbols: &Symbols,
    spans: bool,
) -> Result<TermSpans, fmt::Error>
where
    F: IntoIterator<Item = (FactorView<'f>, u32)>,
    F::IntoIter: ExactSizeIterator,
{
    let mut printer = Printer::new(notation, symbols, terms.size_hint().0);
    if spans {
        printer.spans = Some(Vec::with_capacity(terms.size_hint().0.max(1)));
    }
    for (coef, factors) in terms {
        let factors = factors.into_iter();
        let mut first = !printer.start(f, coef, factors.len() != 0)?;
        for (factor, pow) in factors {
            if !first {
                printer.times(f)?;
            }
            first = false;
            printer.factor(f, factor, pow)?;
        }
    }
    printer.finish(f)
}

/// [`write_terms`] of a polynomial's own terms, read in place (no term is copied out).
pub fn write_poly(
    f: &mut impl Write,
    poly: &Poly,
    notation: Notation,
    symbols: &Symbols,
) -> fmt::Result {
    write_poly_spans(f, poly, notation, symbols, false).map(drop)
}

/// [`write_poly`], and where its terms are when `spans`.
pub fn write_poly_spans(
    f: &mut impl Write,
    poly: &Poly,
    notation: Notation,
    symbols: &Symbols,
    spans: bool,
) -> Result<TermSpans, fmt::Error> {
    let mut printer = Printer::new(notation, symbols, poly.len());
    if spans {
        printer.spans = Some(Vec::with_capacity(poly.len().max(1)));
    }
    // A term's factors are printed into `factors`, which keeps the text of the factors it
    // shares with the next term (the polynomial is stored that way): each term writes only
    // its own factors, then the whole run at once. `ends[i]` is where factor i's text ends
    // in `factors`, in bytes and columns.
    let mut factors = String::new();
    let mut ends: Vec<(usize, usize)> = Vec::new();
    let times = printer.times;
    poly.try_for_each_stored(|coef, shared, own| {
        ends.truncate(shared);
        let (mut len, mut width) = ends.last().copied().unwrap_or((0, 0));
        factors.truncate(len);
        for factor in own {
            if !ends.is_empty() {
                factors.push_str(times);
                (len, width) = (len + times.len(), width + times.len());
            }
            let (text, w) = printer.atom_text(factor.atom_key(), factor.pow(), || factor.atom())?;
            factors.push_str(text);
            (len, width) = (len + text.len(), width + w);
            ends.push((len, width));
        }
        let wrote = printer.start(f, coef, !ends.is_empty())?;
        if !ends.is_empty() {
            if wrote {
                printer.times(f)?;
            }
            printer.put(f, &factors, width)?;
        }
        Ok(())
    })?;
    printer.finish(f)
}

impl fmt::Display for Display<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_poly(f, self.poly, self.notation, self.symbols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greek_names_print_as_letters_with_subscripts() {
        assert_eq!(greek_name("beta").as_deref(), Some("β"));
        assert_eq!(greek_name("alpha12").as_deref(), Some("α₁₂"));
        assert_eq!(greek_name("phi_1").as_deref(), Some("φ₁"));
        assert_eq!(greek_name("phi_"), None);
        assert_eq!(greek_name("foo"), None);
        assert_eq!(greek_name("beta_x"), None);
    }
}
