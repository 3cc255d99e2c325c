//! How wide TeX sets a line of LaTeX math, in ems of the body font, from Computer Modern's
//! glyph widths and TeX's rules for math spacing: the ruler that LaTeX lines are broken by.
//!
//! It reads the LaTeX that dhomega writes (letters, digits, `+ - = , ( )`, Greek letters,
//! accents, scripts, `\frac`, `\mathit`, `\text`, spacing commands); anything else counts a
//! whole em, so an unknown command can only make a line break early, never overflow. Each
//! glyph is as wide as in the widest of LaTeX's 10, 11 and 12 point classes
//! ([`super::tex_metrics`]). Kerns and italic corrections are left out: they are hundredths
//! of an em, inside the margin the breaker keeps.

use super::tex_metrics::{MI, RM, SY, TI};

/// TeX's math atom classes, as far as spacing needs them.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Class {
    Ord,
    Op,
    Bin,
    Rel,
    Open,
    Close,
    Punct,
    Inner,
    /// A space: no atom for TeX's spacing (its neighbours are spaced as if it were not there).
    Glue,
}

/// One atom of a math list: its class and its width with its scripts.
#[derive(Clone, Copy, Debug)]
struct Atom {
    class: Class,
    width: f64,
    sub: f64,
    sup: f64,
    scripted: bool,
}

impl Atom {
    fn new(class: Class, width: f64) -> Atom {
        Atom {
            class,
            width,
            sub: 0.0,
            sup: 0.0,
            scripted: false,
        }
    }

    fn total(&self) -> f64 {
        // TeX's \scriptspace (0.5 pt) after a script, taken at its widest (at 10 pt).
        let scripts = if self.scripted {
            self.sub.max(self.sup) + 0.05
        } else {
            0.0
        };
        self.width + scripts
    }
}

/// Display, text, script and scriptscript styles: 0 and 1 set at full size, 2 and 3 smaller.
type Style = u8;
const DISPLAY: Style = 0;
const TEXT: Style = 1;

/// The size row of the glyph tables for a style.
fn row(style: Style) -> usize {
    usize::from(style.saturating_sub(1).min(2))
}

/// The width of `tex`, set as display math (as an `align` line is), in ems of the body font.
pub fn width(tex: &str) -> f64 {
    let mut reader = Reader {
        bytes: tex.as_bytes(),
        at: 0,
    };
    let atoms = reader.list(DISPLAY, false);
    spaced(&atoms, DISPLAY)
}

/// What a `+` or `-` between two terms adds to a line: the sign and TeX's medium space
/// (4 mu) on each side.
pub fn sign() -> f64 {
    glyph(RM, TEXT, b'+').max(glyph(SY, TEXT, 0)) + 8.0 / 18.0
}

fn glyph(table: [[u16; 128]; 3], style: Style, code: u8) -> f64 {
    let w = table[row(style)][usize::from(code & 0x7f)];
    if w == 0 { 1.0 } else { f64::from(w) / 1000.0 }
}

/// A list's width: its atoms and the spaces TeX puts between them (none in script styles
/// but the thin space that an operator keeps).
fn spaced(atoms: &[Atom], style: Style) -> f64 {
    let mut classes: Vec<Class> = atoms
        .iter()
        .map(|a| a.class)
        .filter(|c| *c != Class::Glue)
        .collect();
    // A binary sign with nothing to bind on its left, or before a relation, closing or
    // punctuation (or the end), is an ordinary symbol (TeXbook, appendix G, rules 5 and 6).
    for k in 0..classes.len() {
        if classes[k] == Class::Bin {
            let left = k.checked_sub(1).map(|p| classes[p]);
            let right = classes.get(k + 1).copied();
            let unary = matches!(
                left,
                None | Some(Class::Bin | Class::Op | Class::Rel | Class::Open | Class::Punct)
            ) || matches!(right, None | Some(Class::Rel | Class::Close | Class::Punct));
            if unary {
                classes[k] = Class::Ord;
            }
        }
    }
    let mut total: f64 = atoms.iter().map(Atom::total).sum();
    for pair in classes.windows(2) {
        total += space(pair[0], pair[1], style);
    }
    total
}

/// TeX's inter-atom space in ems (thin 3 mu, medium 4 mu, thick 5 mu); the ones in
/// parentheses in the TeXbook's table only in display and text styles.
fn space(left: Class, right: Class, style: Style) -> f64 {
    use Class::*;
    let full = style <= TEXT;
    let mu = match (left, right) {
        (Ord | Close, Op) | (Op, Ord | Op) | (Inner, Op) => 3,
        (Ord | Close | Inner, Inner) | (Inner, Ord | Open | Punct | Inner) if full => 3,
        (Punct, _) if full => 3,
        (Ord | Op | Close | Inner, Bin) if full => 4,
        (Bin, Ord | Op | Open | Inner) if full => 4,
        (Ord | Op | Close | Inner, Rel) if full => 5,
        (Rel, Ord | Op | Open | Inner) if full => 5,
        _ => 0,
    };
    f64::from(mu) / 18.0
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.at).copied()
    }

    /// The atoms up to the end, or up to the `}` that closes a group (consumed).
    fn list(&mut self, style: Style, group: bool) -> Vec<Atom> {
        let mut atoms: Vec<Atom> = Vec::new();
        while let Some(b) = self.peek() {
            match b {
                b'}' => {
                    self.at += 1;
                    if group {
                        break;
                    }
                }
                b'_' | b'^' => {
                    self.at += 1;
                    let w = self.argument_width(style.max(TEXT) + 1);
                    let atom = match atoms.last_mut() {
                        Some(a) => a,
                        None => {
                            atoms.push(Atom::new(Class::Ord, 0.0));
                            atoms.last_mut().expect("just pushed")
                        }
                    };
                    atom.scripted = true;
                    if b == b'_' {
                        atom.sub = atom.sub.max(w);
                    } else {
                        atom.sup = atom.sup.max(w);
                    }
                }
                _ => {
                    if let Some(atom) = self.atom(style) {
                        atoms.push(atom);
                    }
                }
            }
        }
        atoms
    }

    /// The width of a script or a command's argument: a group, or one token.
    fn argument_width(&mut self, style: Style) -> f64 {
        self.skip_spaces();
        match self.peek() {
            Some(b'{') => {
                self.at += 1;
                if let Some(w) = self.plain_group(style) {
                    return w;
                }
                let atoms = self.list(style, true);
                spaced(&atoms, style)
            }
            Some(_) => self.atom(style).map_or(0.0, |a| a.total()),
            None => 0.0,
        }
    }

    /// The width of a group of letters and digits (`2`, `23`, `xx,3` in a script), consumed
    /// with its closing brace, without building its list: the most common argument, where
    /// no two atoms are spaced. `None`, consuming nothing, for any other group.
    fn plain_group(&mut self, style: Style) -> Option<f64> {
        let rest = &self.bytes[self.at..];
        let end = rest.iter().position(|&b| b == b'}')?;
        let script = style > TEXT;
        let mut w = 0.0;
        for &b in &rest[..end] {
            w += match b {
                b'a'..=b'z' | b'A'..=b'Z' => glyph(MI, style, b),
                b'0'..=b'9' => glyph(RM, style, b),
                // Punctuation is spaced only at full size.
                b',' if script => glyph(MI, style, b),
                _ => return None,
            };
        }
        self.at += end + 1;
        Some(w)
    }

    /// A group's raw characters (for font commands and names), consumed with its braces.
    fn raw_group(&mut self) -> &[u8] {
        self.skip_spaces();
        if self.peek() != Some(b'{') {
            let start = self.at;
            self.at = (self.at + 1).min(self.bytes.len());
            return &self.bytes[start..self.at];
        }
        self.at += 1;
        let start = self.at;
        let mut depth = 1;
        while let Some(b) = self.peek() {
            self.at += 1;
            match b {
                b'{' => depth += 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        return &self.bytes[start..self.at - 1];
                    }
                }
                _ => {}
            }
        }
        &self.bytes[start..]
    }

    fn skip_spaces(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\n' | b'\t')) {
            self.at += 1;
        }
    }

    /// The next atom, or `None` for what sets nothing (spaces, labels).
    fn atom(&mut self, style: Style) -> Option<Atom> {
        let b = self.peek()?;
        self.at += 1;
        let class_of = |c: u8| match c {
            b'+' | b'-' | b'*' => Class::Bin,
            b'=' | b'<' | b'>' | b':' => Class::Rel,
            b'(' | b'[' => Class::Open,
            b')' | b']' | b'!' | b'?' => Class::Close,
            b',' | b';' => Class::Punct,
            _ => Class::Ord,
        };
        Some(match b {
            b' ' | b'\n' | b'\t' | b'&' => return None,
            b'{' => {
                let atoms = self.list(style, true);
                Atom::new(Class::Ord, spaced(&atoms, style))
            }
            b'\\' => return self.command(style),
            b'a'..=b'z' | b'A'..=b'Z' => Atom::new(Class::Ord, glyph(MI, style, b)),
            b'0'..=b'9' => Atom::new(Class::Ord, glyph(RM, style, b)),
            b'-' => Atom::new(Class::Bin, glyph(SY, style, 0)),
            b'*' => Atom::new(Class::Bin, glyph(SY, style, 3)),
            b'.' | b',' | b'/' | b'<' | b'>' => Atom::new(class_of(b), glyph(MI, style, b)),
            b'|' => Atom::new(Class::Ord, glyph(SY, style, 106)),
            b'\'' => Atom::new(Class::Ord, glyph(SY, style.max(TEXT) + 1, 48)),
            0x80.. => {
                // A character outside ASCII (the escapes keep them out): a whole em.
                while matches!(self.peek(), Some(0x80..=0xBF)) {
                    self.at += 1;
                }
                Atom::new(Class::Ord, 1.0)
            }
            _ => Atom::new(class_of(b), glyph(RM, style, b)),
        })
    }

    fn command(&mut self, style: Style) -> Option<Atom> {
        let start = self.at;
        while matches!(self.peek(), Some(b) if b.is_ascii_alphabetic()) {
            self.at += 1;
        }
        let name = &self.bytes[start..self.at];
        if name.is_empty() {
            // A one-character command: a space or an escaped character.
            let c = self.peek()?;
            self.at += 1;
            let mu = match c {
                b',' => 3.0,
                b':' | b'>' => 4.0,
                b';' => 5.0,
                b'!' => -3.0,
                b' ' => 6.0,
                _ => return Some(Atom::new(Class::Ord, glyph(RM, style, c))),
            };
            return Some(Atom::new(Class::Glue, mu / 18.0));
        }
        let ord = |w: f64| Some(Atom::new(Class::Ord, w));
        if let Some(code) = greek_lower(name) {
            return ord(glyph(MI, style, code));
        }
        if let Some(code) = greek_upper(name) {
            return ord(glyph(RM, style, code));
        }
        match name {
            b"label" | b"tag" | b"begin" | b"end" | b"eqref" => {
                self.raw_group();
                None
            }
            b"nonumber" | b"notag" | b"left" | b"right" | b"displaystyle" => {
                if matches!(name, b"left" | b"right") {
                    // A delimiter, grown to its contents: counted as a big one.
                    let delimiter = self.atom(style);
                    let class = if name == b"left" {
                        Class::Open
                    } else {
                        Class::Close
                    };
                    return delimiter.map(|_| Atom::new(class, 0.5));
                }
                None
            }
            b"dot" | b"ddot" | b"bar" | b"hat" | b"tilde" | b"vec" | b"overline" => {
                ord(self.argument_width(style))
            }
            b"frac" | b"tfrac" | b"dfrac" => {
                let inner = match name {
                    b"tfrac" => style.max(TEXT) + 1,
                    b"dfrac" => TEXT,
                    _ if style == DISPLAY => TEXT,
                    _ => style.max(TEXT) + 1,
                };
                let num = self.argument_width(inner);
                let den = self.argument_width(inner);
                // \nulldelimiterspace (1.2 pt) on each side.
                ord(num.max(den) + 0.24)
            }
            b"sin" | b"cos" | b"tan" | b"cot" | b"sec" | b"csc" | b"exp" | b"log" | b"ln"
            | b"sgn" | b"arctan" | b"atan" | b"max" | b"min" | b"det" => {
                // An operator's name, upright, spaced as an operator.
                let w = name.iter().map(|&b| glyph(RM, style, b)).sum();
                Some(Atom::new(Class::Op, w))
            }
            b"mathit" | b"mathrm" | b"text" | b"operatorname" | b"mathbf" => {
                let table = if name == b"mathit" { TI } else { RM };
                let scale = if name == b"mathbf" { 1.15 } else { 1.0 };
                let text_style = if name == b"text" {
                    style.max(TEXT)
                } else {
                    style
                };
                let raw = self.raw_group().to_vec();
                let w: f64 = raw
                    .iter()
                    .filter(|b| !matches!(b, b'\\' | b'{' | b'}'))
                    .map(|&b| {
                        if b == b' ' {
                            0.333
                        } else if b == b'_' {
                            // `\_`: a rule half an em long.
                            0.5
                        } else {
                            glyph(table, text_style, b) * scale
                        }
                    })
                    .sum();
                let class = if name == b"operatorname" {
                    Class::Op
                } else {
                    Class::Ord
                };
                Some(Atom::new(class, w))
            }
            b"quad" => Some(Atom::new(Class::Glue, 1.0)),
            b"qquad" => Some(Atom::new(Class::Glue, 2.0)),
            b"cdot" => Some(Atom::new(Class::Bin, glyph(SY, style, 1))),
            b"times" => Some(Atom::new(Class::Bin, glyph(SY, style, 2))),
            b"pm" => Some(Atom::new(Class::Bin, glyph(SY, style, 6))),
            b"mp" => Some(Atom::new(Class::Bin, glyph(SY, style, 7))),
            b"circ" => Some(Atom::new(Class::Bin, glyph(SY, style, 14))),
            b"le" | b"leq" => Some(Atom::new(Class::Rel, glyph(SY, style, 20))),
            b"ge" | b"geq" => Some(Atom::new(Class::Rel, glyph(SY, style, 21))),
            b"partial" => ord(glyph(MI, style, 64)),
            b"ell" => ord(glyph(MI, style, 96)),
            b"infty" => ord(glyph(SY, style, 49)),
            b"cdots" | b"ldots" | b"dots" => Some(Atom::new(Class::Inner, 1.17)),
            b"sum" | b"prod" => Some(Atom::new(
                Class::Op,
                if style == DISPLAY { 1.445 } else { 1.056 },
            )),
            // Anything else: a whole em, so that a line can only break early.
            _ => ord(1.0),
        }
    }
}

fn greek_lower(name: &[u8]) -> Option<u8> {
    const NAMES: [&[u8]; 29] = [
        b"alpha",
        b"beta",
        b"gamma",
        b"delta",
        b"epsilon",
        b"zeta",
        b"eta",
        b"theta",
        b"iota",
        b"kappa",
        b"lambda",
        b"mu",
        b"nu",
        b"xi",
        b"pi",
        b"rho",
        b"sigma",
        b"tau",
        b"upsilon",
        b"phi",
        b"chi",
        b"psi",
        b"omega",
        b"varepsilon",
        b"vartheta",
        b"varpi",
        b"varrho",
        b"varsigma",
        b"varphi",
    ];
    let k = NAMES.iter().position(|n| *n == name)?;
    u8::try_from(11 + k).ok()
}

fn greek_upper(name: &[u8]) -> Option<u8> {
    const NAMES: [&[u8]; 11] = [
        b"Gamma", b"Delta", b"Theta", b"Lambda", b"Xi", b"Pi", b"Sigma", b"Upsilon", b"Phi",
        b"Psi", b"Omega",
    ];
    let k = NAMES.iter().position(|n| *n == name)?;
    u8::try_from(k).ok()
}

#[cfg(test)]
mod tests {
    use super::width;

    fn near(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn a_letter_is_its_glyph_at_its_widest_class() {
        // cmmi10's m is 0.878 em; cmmi12's is narrower in ems.
        assert!(near(width("m"), 0.879));
        assert!(near(width("mm"), 2.0 * 0.879));
    }

    #[test]
    fn a_binary_sign_gets_medium_spaces_and_a_leading_one_none() {
        let (a, b) = (width("a"), width("b"));
        let plus = width("+");
        assert!(near(width("a + b"), a + b + plus + 8.0 / 18.0));
        // A leading minus sign is unary: no space; after a relation too.
        assert!(near(width("-a"), width("-") + a));
        assert!(near(
            width("a = -b"),
            a + width("=") + 10.0 / 18.0 + width("-") + b
        ));
    }

    #[test]
    fn scripts_are_set_smaller_and_followed_by_the_script_space() {
        let s2 = width("s_{2}");
        assert!(s2 > width("s") && s2 < width("s2"));
        // A subscript and a superscript share their width: the wider one counts.
        assert!(near(width("s_{2}^{2}"), s2));
        assert!(near(width("\\dot{\\Theta}_{1}"), width("\\Theta_{1}")));
        // A plain group measures as its list does.
        assert!(near(width("I_{xx,3}"), width("I_{x{}x{},{}3}")));
    }

    #[test]
    fn what_the_ruler_does_not_know_is_a_whole_em_and_labels_are_nothing() {
        assert!(near(width("\\unknowncommand"), 1.0));
        assert!(near(width("a \\label{eq:x} \\nonumber"), width("a")));
    }
}
