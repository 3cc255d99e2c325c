//! Text lines wrapped at a width: a vector that does not fit gets one component per line, and a
//! component that does not fit continues on lines that start, operator first, under its first
//! term. Only the Unicode text is wrapped; ASCII stays one line per quantity for pasting.

use std::fmt::{self, Write};
use std::num::NonZeroU16;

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

/// Calls `each` with the terms of a printed sum and the columns each takes, each term after
/// the first with its operator: `a + b − c` gives `a`, `+ b`, `− c`; the last call has `true`.
/// Text formulas put spaces around a sum's operators only, so one pass over the bytes finds
/// them (`−` is E2 88 92 in UTF-8) and counts the columns on the way, as [`columns`] does.
fn each_term(text: &str, mut each: impl FnMut(&str, usize, bool) -> fmt::Result) -> fmt::Result {
    let bytes = text.as_bytes();
    let mut start = 0;
    let mut own = 0;
    // A gathered sum, `(Θ̇₂ + Θ̇₃)`, is part of its term: no break inside parentheses.
    let mut depth = 0usize;
    let mut k = 0;
    while k < bytes.len() {
        // Eight bytes at a time while none can matter but for its columns: no parenthesis,
        // `+`, `−` after a space, or combining mark of the U+0340 block (0xCD).
        if let Some(chunk) = bytes.get(k..k + 8) {
            let x = u64::from_le_bytes(chunk.try_into().expect("eight bytes"));
            let after_space = if k > 0 && bytes[k - 1] == b' ' {
                0x80
            } else {
                0
            };
            let spaces = (equal_bytes(x, b' ') << 8) | after_space;
            // 0x28..=0x2B: `(`, `)`, `*`, `+` (the `*` only costs the byte-by-byte step).
            let special = equal_bytes(x & 0xFCFC_FCFC_FCFC_FCFC, 0x28)
                | equal_bytes(x, 0xCD)
                | (equal_bytes(x, 0xE2) & spaces);
            // The bytes before the first that matters count their columns alone:
            // continuation bytes (10xxxxxx) and combining marks' 0xCC take none.
            let plain = (special.trailing_zeros() / 8) as usize;
            let mask = u64::MAX
                .checked_shl(8 * plain as u32)
                .map_or(u64::MAX, |m| !m);
            let continuation = x & !(x << 1) & HIGH & mask;
            own += plain
                - continuation.count_ones() as usize
                - (equal_bytes(x, 0xCC) & mask).count_ones() as usize;
            k += plain;
            if plain == 8 {
                continue;
            }
        }
        let b = bytes[k];
        match b {
            b'(' => depth += 1,
            b')' => depth = depth.saturating_sub(1),
            // An operator at depth 0 after a term of its own, with a space on either side
            // (and, for `+`, something after it).
            b'+' | 0xE2 if depth == 0 && k > start + 1 && bytes[k - 1] == b' ' => {
                let len = if b == b'+' { 1 } else { 3 };
                let operator = b == b'+' || bytes[k..].starts_with(&[0xE2, 0x88, 0x92]);
                if operator && k + 2 < bytes.len() && bytes.get(k + len) == Some(&b' ') {
                    // The space before the operator is no part of either term.
                    each(&text[start..k - 1], own - 1, false)?;
                    start = k;
                    own = 0;
                }
            }
            _ => {}
        }
        let combining = b == 0xCC || (b == 0xCD && bytes.get(k + 1).is_some_and(|&x| x < 0xB0));
        if (b & 0xC0) != 0x80 && !combining {
            own += 1;
        }
        k += 1;
    }
    each(&text[start..], own, true)
}

/// The high bit of every byte.
const HIGH: u64 = 0x8080_8080_8080_8080;

/// 0x80 in each byte of `x` that is `b`, 0 in the others (exactly: no carry crosses a byte).
fn equal_bytes(x: u64, b: u8) -> u64 {
    const LOW: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    let y = x ^ (u64::from(b) * 0x0101_0101_0101_0101);
    !(((y & LOW) + LOW) | y | LOW)
}

/// Writes `label = [c₁, c₂, c₃]`, wrapped at `wrap` (no newline at the end).
pub fn write_vector(
    out: &mut impl Write,
    label: &str,
    components: &[String],
    wrap: Wrap,
) -> fmt::Result {
    let lead = format!("{label} = [");
    // Whether the one-line form is too wide, counted only as far as the width.
    let too_wide = |width: usize| {
        let mut used = columns(&lead) + 2 * components.len().saturating_sub(1) + 1;
        components.iter().any(|c| {
            used += columns_upto(c, width + 1 - used.min(width + 1));
            used > width
        })
    };
    match wrap.limit().filter(|&w| too_wide(w)) {
        None => {
            out.write_str(&lead)?;
            for (n, c) in components.iter().enumerate() {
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
                fill(out, start, &indent, c, end, width)?;
            }
            Ok(())
        }
    }
}

/// Writes `label = expression`, wrapped at `wrap` (no newline at the end).
pub fn write_scalar(
    out: &mut impl Write,
    label: &str,
    expression: &str,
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
            fill(out, &lead, &indent, expression, "", width)
        }
    }
}

/// Running text (a heading) wrapped between words at `wrap`, continuation lines indented by
/// two spaces (no newline at the end).
pub fn prose(text: &str, wrap: Wrap) -> String {
    let Some(width) = wrap.limit().filter(|w| columns(text) > *w) else {
        return text.to_owned();
    };
    let mut out = String::new();
    let mut used = 0;
    for word in text.split(' ') {
        if used > 0 && used + 1 + columns(word) > width {
            out.push_str("\n  ");
            used = 2;
        } else if used > 0 {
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
    text: &str,
    end: &str,
    width: usize,
) -> fmt::Result {
    out.write_str(start)?;
    let mut used = columns(start);
    let (indent_columns, end_columns) = (columns(indent), columns(end));
    let mut first = true;
    each_term(text, |term, own, last| {
        let need = own + if last { end_columns } else { 0 };
        if !first {
            if used + 1 + need > width {
                out.write_char('\n')?;
                out.write_str(indent)?;
                used = indent_columns;
            } else {
                out.write_char(' ')?;
                used += 1;
            }
        }
        first = false;
        out.write_str(term)?;
        used += own;
        Ok(())
    })?;
    out.write_str(end)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vector(label: &str, components: &[String], wrap: Wrap) -> String {
        let mut out = String::new();
        write_vector(&mut out, label, components, wrap).unwrap();
        out
    }

    fn scalar(label: &str, expression: &str, wrap: Wrap) -> String {
        let mut out = String::new();
        write_scalar(&mut out, label, expression, wrap).unwrap();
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

    /// The eight-byte steps of `each_term` give the terms and columns of a byte-by-byte
    /// scan, at every alignment and with every byte that matters at a chunk's edge.
    #[test]
    fn terms_and_columns_are_those_of_a_scan_byte_by_byte() {
        let pieces = [
            "Θ̇₁", " ", "+", " + ", " − ", "−", "(", ")", "x̄₂", "s₂₃", "a", "\u{341}", "\u{370}",
            "2", "/", "Iyy₄", "²",
        ];
        let mut state = 12345u64;
        for _ in 0..2000 {
            let mut text = String::new();
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            for _ in 0..(state >> 40) % 40 {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                text.push_str(pieces[(state >> 33) as usize % pieces.len()]);
            }
            let mut got = Vec::new();
            each_term(&text, |t, c, last| {
                got.push((t.to_owned(), c, last));
                Ok(())
            })
            .unwrap();
            // The reference: split where a byte-by-byte scan splits, columns by `columns`.
            let mut want = Vec::new();
            let bytes = text.as_bytes();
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
                    let term = &text[start..k - 1];
                    want.push((term.to_owned(), columns(term), false));
                    start = k;
                }
            }
            want.push((text[start..].to_owned(), columns(&text[start..]), true));
            assert_eq!(got, want, "{text:?}");
        }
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
