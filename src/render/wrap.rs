//! Text lines wrapped at a width: a vector that does not fit gets one component per line, and a
//! component that does not fit continues on lines that start, operator first, under its first
//! term. Only the Unicode text is wrapped; ASCII stays one line per quantity for pasting.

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
    s.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

/// The terms of a printed sum, each after the first with its operator: `a + b − c` gives
/// `a`, `+ b`, `− c`. Text formulas put spaces around a sum's operators only.
fn terms(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let bytes = text.as_bytes();
    let mut k = 0;
    while k < text.len() {
        let rest = &text[k..];
        let operator = rest.starts_with(" + ") || rest.starts_with(" − ");
        if operator && k > start {
            out.push(&text[start..k]);
            start = k + 1;
            k += 1;
            continue;
        }
        k += 1;
        while k < bytes.len() && !text.is_char_boundary(k) {
            k += 1;
        }
    }
    out.push(&text[start..]);
    out
}

/// `label = [c₁, c₂, c₃]`, wrapped at `wrap` (no newline at the end).
pub fn vector(label: &str, components: &[String], wrap: Wrap) -> String {
    let line = format!("{label} = [{}]", components.join(", "));
    let Some(width) = wrap.limit().filter(|w| columns(&line) > *w) else {
        return line;
    };
    let lead = format!("{label} = [");
    let indent = " ".repeat(columns(&lead));
    let mut out = String::new();
    for (n, c) in components.iter().enumerate() {
        let end = if n + 1 == components.len() { "]" } else { "," };
        let start = if n == 0 {
            lead.as_str()
        } else {
            indent.as_str()
        };
        if n > 0 {
            out.push('\n');
        }
        fill(&mut out, start, &indent, c, end, width);
    }
    out
}

/// `label = expression`, wrapped at `wrap` (no newline at the end).
pub fn scalar(label: &str, expression: &str, wrap: Wrap) -> String {
    let line = format!("{label} = {expression}");
    let Some(width) = wrap.limit().filter(|w| columns(&line) > *w) else {
        return line;
    };
    let lead = format!("{label} = ");
    let indent = " ".repeat(columns(&lead));
    let mut out = String::new();
    fill(&mut out, &lead, &indent, expression, "", width);
    out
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

/// Appends `start` and the terms of `text`, as many a line as fit in `width` (at least one),
/// continuation lines beginning with `indent`; `end` closes the last line.
fn fill(out: &mut String, start: &str, indent: &str, text: &str, end: &str, width: usize) {
    let terms = terms(text);
    out.push_str(start);
    let mut used = columns(start);
    for (k, term) in terms.iter().enumerate() {
        let last = k + 1 == terms.len();
        let need = columns(term) + if last { columns(end) } else { 0 };
        if k > 0 {
            if used + 1 + need > width {
                out.push('\n');
                out.push_str(indent);
                used = columns(indent);
            } else {
                out.push(' ');
                used += 1;
            }
        }
        out.push_str(term);
        used += columns(term);
    }
    out.push_str(end);
}

#[cfg(test)]
mod tests {
    use super::*;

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
