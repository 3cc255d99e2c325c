//! Text lines wrapped at a width: a vector that does not fit gets one component per line, and a
//! component that does not fit continues on lines that start, operator first, under its first
//! term. Only the Unicode text is wrapped; ASCII stays one line per quantity for pasting.

use std::fmt::{self, Write};
use std::num::NonZeroU16;

use crate::algebra::TermSpans;

/// Where text output wraps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    /// One line per quantity, however long (the library's default).
    #[default]
    Off,
    /// At most this many columns a line, where the terms allow it.
    At(NonZeroU16),
}

impl Wrap {
    /// `0` turns wrapping off, as `--width 0` does.
    pub fn columns(n: u16) -> Wrap {
        NonZeroU16::new(n).map_or(Wrap::Off, Wrap::At)
    }

    fn limit(self) -> Option<usize> {
        match self {
            Wrap::Off => None,
            Wrap::At(n) => Some(usize::from(n.get())),
        }
    }
}

pub use crate::algebra::columns;

/// [`columns`], but counting stops at `limit`.
fn columns_upto(s: &str, limit: usize) -> usize {
    if s.len() <= limit {
        return columns(s);
    }
    let mut n = 0;
    for (k, _) in s.char_indices() {
        if n >= limit {
            return n;
        }
        n += columns(&s[k..k + s[k..].chars().next().map_or(0, char::len_utf8)]);
    }
    n
}

/// Writes `label = [c₁, c₂, c₃]` of components printed with their [`TermSpans`], wrapped at
/// `wrap` (no newline at the end): a vector that does not fit gets a line per component.
pub fn write_vector_spans(
    out: &mut impl Write,
    label: &str,
    components: &[(String, TermSpans)],
    wrap: Wrap,
) -> fmt::Result {
    let lead = format!("{label} = [");
    // Whether the one-line form is too wide, counted only as far as the width.
    let too_wide = |width: usize| {
        let mut used = columns(&lead) + 2 * components.len().saturating_sub(1) + 1;
        components.iter().any(|(c, _)| {
            used += columns_upto(c, width + 1 - used.min(width + 1));
            used > width
        })
    };
    match wrap.limit().filter(|&w| too_wide(w)) {
        None => {
            out.write_str(&lead)?;
            for (n, (c, _)) in components.iter().enumerate() {
                if n > 0 {
                    out.write_str(", ")?;
                }
                out.write_str(c)?;
            }
            out.write_char(']')
        }
        Some(width) => {
            let indent = " ".repeat(columns(&lead));
            for (n, c) in components.iter().enumerate() {
                let end = if n + 1 == components.len() { "]" } else { "," };
                let start = if n == 0 {
                    lead.as_str()
                } else {
                    indent.as_str()
                };
                if n > 0 {
                    out.write_char('\n')?;
                }
                fill(out, start, &indent, (&c.0, &c.1), end, width)?;
            }
            Ok(())
        }
    }
}

/// Writes `label = expression` for an expression printed with its [`TermSpans`], wrapped at
/// `wrap` (no newline at the end): the terms, as many a line as fit, read off the spans.
pub fn write_scalar_spans(
    out: &mut impl Write,
    label: &str,
    expression: &str,
    spans: &TermSpans,
    wrap: Wrap,
) -> fmt::Result {
    let lead = format!("{label} = ");
    match wrap.limit() {
        None => {
            out.write_str(&lead)?;
            out.write_str(expression)
        }
        // A sum that fits stays on one line: fill breaks only where it must.
        Some(width) => {
            let indent = " ".repeat(columns(&lead));
            fill(out, &lead, &indent, (expression, spans), "", width)
        }
    }
}

/// Running text (a heading) wrapped between words at `wrap`, continuation lines indented by
/// two spaces (no newline at the end).
pub fn prose(text: &str, wrap: Wrap) -> String {
    hanging("", text, wrap, "  ")
}

/// `lead` then the words of `text`, broken at spaces so that each line fits `wrap`, every
/// line after the first starting with `indent` (a legend line: `      ` then its words, its
/// continuation lines under them).
pub fn hanging(lead: &str, text: &str, wrap: Wrap, indent: &str) -> String {
    let mut out = lead.to_owned();
    let mut used = columns(lead);
    let Some(width) = wrap.limit().filter(|w| used + columns(text) > *w) else {
        out.push_str(text);
        return out;
    };
    for (n, word) in text.split(' ').enumerate() {
        if n > 0 && used + 1 + columns(word) > width {
            out.push('\n');
            out.push_str(indent);
            used = columns(indent);
        } else if n > 0 {
            out.push(' ');
            used += 1;
        }
        out.push_str(word);
        used += columns(word);
    }
    out
}

/// Writes `start` and the terms of `text`, as many a line as fit in `width` (at least one),
/// continuation lines beginning with `indent`; `end` closes the last line.
fn fill(
    out: &mut impl Write,
    start: &str,
    indent: &str,
    (text, spans): (&str, &TermSpans),
    end: &str,
    width: usize,
) -> fmt::Result {
    let mut filler = Filler::new(out, start, indent, end, width)?;
    let mut terms = spans.terms(text).peekable();
    while let Some((term, own)) = terms.next() {
        filler.term(term, own, terms.peek().is_none())?;
    }
    filler.end()
}

/// A line being filled with terms: [`fill`]'s state.
struct Filler<'a, W: Write> {
    out: &'a mut W,
    indent: &'a str,
    end: &'a str,
    width: usize,
    used: usize,
    indent_columns: usize,
    end_columns: usize,
    first: bool,
}

impl<'a, W: Write> Filler<'a, W> {
    fn new(
        out: &'a mut W,
        start: &str,
        indent: &'a str,
        end: &'a str,
        width: usize,
    ) -> Result<Self, fmt::Error> {
        out.write_str(start)?;
        Ok(Filler {
            out,
            indent,
            end,
            width,
            used: columns(start),
            indent_columns: columns(indent),
            end_columns: columns(end),
            first: true,
        })
    }

    /// The next term, of `own` columns; `last` for the last one.
    fn term(&mut self, term: &str, own: usize, last: bool) -> fmt::Result {
        let need = own + if last { self.end_columns } else { 0 };
        if !self.first {
            if self.used + 1 + need > self.width {
                self.out.write_char('\n')?;
                self.out.write_str(self.indent)?;
                self.used = self.indent_columns;
            } else {
                self.out.write_char(' ')?;
                self.used += 1;
            }
        }
        self.first = false;
        self.out.write_str(term)?;
        self.used += own;
        Ok(())
    }

    fn end(self) -> fmt::Result {
        self.out.write_str(self.end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::{Angle, Atom, Axis, InertiaComponent, Notation, Poly, Rational, Symbols};
    use crate::render::Shown;

    /// The terms of a printed sum as a byte-by-byte scan finds them: split before each `+` or
    /// `−` that has a space on either side, outside parentheses, the space belonging to
    /// neither term; columns by [`columns`]. What the printer's spans must be.
    fn scanned(text: &str) -> TermSpans {
        let bytes = text.as_bytes();
        let mut spans = Vec::new();
        let (mut start, mut depth) = (0, 0usize);
        for k in 0..bytes.len() {
            match bytes[k] {
                b'(' => depth += 1,
                b')' => depth = depth.saturating_sub(1),
                _ => {}
            }
            let spaced = k > 0 && bytes[k - 1] == b' ';
            let plus = spaced && bytes[k..].starts_with(b"+ ") && k + 2 < bytes.len();
            let minus = spaced && bytes[k..].starts_with(&[0xE2, 0x88, 0x92, b' ']);
            if (plus || minus) && depth == 0 && k > start + 1 {
                spans.push((start, columns(&text[start..k - 1])));
                start = k;
            }
        }
        spans.push((start, columns(&text[start..])));
        TermSpans::from_pairs(spans)
    }

    fn vector(label: &str, components: &[String], wrap: Wrap) -> String {
        let pieces: Vec<(String, TermSpans)> =
            components.iter().map(|c| (c.clone(), scanned(c))).collect();
        let mut out = String::new();
        write_vector_spans(&mut out, label, &pieces, wrap).unwrap();
        out
    }

    fn scalar(label: &str, expression: &str, wrap: Wrap) -> String {
        let mut out = String::new();
        write_scalar_spans(&mut out, label, expression, &scanned(expression), wrap).unwrap();
        out
    }

    fn w(n: u16) -> Wrap {
        Wrap::columns(n)
    }

    #[test]
    fn a_vector_that_fits_stays_on_one_line() {
        let c = ["a + b".to_owned(), "−c".to_owned(), "0".to_owned()];
        assert_eq!(vector("ω₁₁", &c, w(100)), "ω₁₁ = [a + b, −c, 0]");
        assert_eq!(vector("ω₁₁", &c, Wrap::Off), "ω₁₁ = [a + b, −c, 0]");
    }

    #[test]
    fn a_long_vector_gets_a_line_per_component_and_continues_under_the_first_term() {
        let c = [
            "−Θ̇₁ s₂ c₃ + Θ̇₂ s₃ − Θ̇₃ c₄".to_owned(),
            "Θ̇₁".to_owned(),
            "Θ̇₂ c₂ + Θ̇₃".to_owned(),
        ];
        assert_eq!(
            vector("ω₃₃", &c, w(24)),
            "ω₃₃ = [−Θ̇₁ s₂ c₃ + Θ̇₂ s₃\n       − Θ̇₃ c₄,\n       Θ̇₁,\n       Θ̇₂ c₂ + Θ̇₃]"
        );
    }

    /// The printer counts each term's bytes and columns as it writes them (cached atoms and
    /// coefficients carry their columns); on random sums, plain, compact and with rates
    /// gathered, in both Unicode notations, its spans are those a scan of the text finds.
    #[test]
    fn the_printers_term_spans_are_those_a_scan_of_its_text_finds() {
        let mut symbols = Symbols::default();
        let (l1, alpha) = (symbols.intern("L1"), symbols.intern("alpha"));
        let atoms = [
            Atom::Rate(1),
            Atom::Rate(2),
            Atom::Rate(3),
            Atom::Accel(2),
            Atom::sin(Angle::Theta(1)),
            Atom::cos(Angle::Theta(2)),
            Atom::sin(Angle::Theta(2)),
            Atom::sin(Angle::Theta(3)),
            Atom::cos(Angle::Theta(3)),
            Atom::cos(Angle::Alpha(2)),
            Atom::sin(Angle::Symbol(alpha)),
            Atom::Mass(2),
            Atom::Com(3, Axis::X),
            Atom::Inertia(2, InertiaComponent::Ixy),
            Atom::Symbol(l1),
            Atom::Gravity,
        ];
        let mut state = 2024u64;
        let mut next = |n: u64| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) % n
        };
        let mut checked = 0;
        for _ in 0..400 {
            let mut p = Poly::zero();
            for _ in 0..1 + next(24) {
                let num = next(41) as i64 - 20;
                let den = [1, 2, 3, 4, 10, 100][next(6) as usize];
                let Ok(coef) = Rational::new(if num == 0 { 7 } else { num }, den) else {
                    continue;
                };
                let mut term = Poly::constant(coef);
                for _ in 0..next(5) {
                    let atom = Poly::atom(atoms[next(atoms.len() as u64) as usize]).unwrap();
                    term = term.mul(&atom).unwrap();
                }
                p = p.add(&term).unwrap();
            }
            for shown in [
                Shown::of(&p, false),
                Shown::of(&p, true),
                Shown::of(&p, true).collected(),
            ] {
                for notation in [Notation::Unicode, Notation::UnicodeQ] {
                    let (text, spans) = shown.text_spans(notation, &symbols);
                    assert_eq!(text, shown.text(notation, &symbols));
                    assert_eq!(spans, scanned(&text), "{text}");
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 400 * 6);
    }

    #[test]
    fn combining_marks_take_no_column_and_other_characters_one() {
        assert_eq!(columns("Θ̇₁ x̄₂"), 5);
        assert_eq!(columns("abc"), 3);
        // U+0370, a Greek letter after the combining block, takes a column.
        assert_eq!(columns("\u{370}a"), 2);
    }

    #[test]
    fn a_heading_wraps_between_words() {
        assert_eq!(
            prose("the gravity vector G(q) = ∂V/∂q:", w(20)),
            "the gravity vector\n  G(q) = ∂V/∂q:"
        );
        assert_eq!(prose("short", w(20)), "short");
    }

    #[test]
    fn a_term_longer_than_the_width_gets_its_own_line() {
        assert_eq!(
            scalar("M₁₁", "a b c d e f g + h", w(8)),
            "M₁₁ = a b c d e f g\n      + h"
        );
    }

    #[test]
    fn wrapped_text_is_the_same_text_with_line_breaks() {
        let long: Vec<String> = (0..3)
            .map(|k| {
                (1..40)
                    .map(|j| format!("Θ̇{j} s{k}"))
                    .collect::<Vec<_>>()
                    .join(" − ")
            })
            .collect();
        for width in [20, 40, 100] {
            let wrapped = vector("ω₆₆", &long, w(width));
            for line in wrapped.lines() {
                assert!(columns(line) <= usize::from(width), "{line}");
            }
            let joined: Vec<&str> = wrapped.split_whitespace().collect();
            let plain = vector("ω₆₆", &long, Wrap::Off);
            assert_eq!(joined, plain.split_whitespace().collect::<Vec<_>>());
        }
    }
}
