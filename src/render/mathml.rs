//! MathML Core from the LaTeX that the printer's LaTeX preset writes: a translator for exactly
//! that subset (scripts, `\dot`, `\frac`, Greek letters, `\mathrm`, `bmatrix`, …), which refuses
//! anything else rather than guess, so a browser shows the formulas `--format latex` prints.

use std::fmt;

use crate::escape::xml;

/// Why a LaTeX string has no MathML.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MathMlError {
    /// A command or character the translator does not know.
    Unsupported(String),
    /// A brace, group or environment that does not close.
    Unbalanced,
}

impl fmt::Display for MathMlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MathMlError::Unsupported(what) => {
                write!(f, "the LaTeX `{what}` has no MathML translation")
            }
            MathMlError::Unbalanced => f.write_str("unbalanced braces in LaTeX for MathML"),
        }
    }
}

impl std::error::Error for MathMlError {}

/// The MathML of `tex` (the children of a `<math>` element).
pub fn from_latex(tex: &str) -> Result<String, MathMlError> {
    let chars: Vec<char> = tex.chars().collect();
    let mut p = Parser { s: &chars, i: 0 };
    let out = p.sequence(Stop::End)?;
    if p.i != chars.len() {
        return Err(MathMlError::Unbalanced);
    }
    Ok(out)
}

/// A `<math display="block">` element around [`from_latex`]'s translation.
pub fn block(tex: &str) -> Result<String, MathMlError> {
    Ok(format!(
        "<math display=\"block\"><mrow>{}</mrow></math>",
        from_latex(tex)?
    ))
}

/// A `<math>` element in running text.
pub fn inline(tex: &str) -> Result<String, MathMlError> {
    Ok(format!("<math><mrow>{}</mrow></math>", from_latex(tex)?))
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Stop {
    /// The end of the input.
    End,
    /// A closing brace.
    Brace,
    /// A matrix cell: `&`, `\\` or `\end`.
    Cell,
}

struct Parser<'a> {
    s: &'a [char],
    i: usize,
}

const GREEK: &[(&str, char)] = &[
    ("alpha", 'α'),
    ("beta", 'β'),
    ("gamma", 'γ'),
    ("delta", 'δ'),
    ("epsilon", 'ϵ'),
    ("varepsilon", 'ε'),
    ("zeta", 'ζ'),
    ("eta", 'η'),
    ("theta", 'θ'),
    ("vartheta", 'ϑ'),
    ("iota", 'ι'),
    ("kappa", 'κ'),
    ("lambda", 'λ'),
    ("mu", 'μ'),
    ("nu", 'ν'),
    ("xi", 'ξ'),
    ("pi", 'π'),
    ("rho", 'ρ'),
    ("sigma", 'σ'),
    ("tau", 'τ'),
    ("upsilon", 'υ'),
    ("phi", 'ϕ'),
    ("varphi", 'φ'),
    ("chi", 'χ'),
    ("psi", 'ψ'),
    ("omega", 'ω'),
    ("Gamma", 'Γ'),
    ("Delta", 'Δ'),
    ("Theta", 'Θ'),
    ("Lambda", 'Λ'),
    ("Xi", 'Ξ'),
    ("Pi", 'Π'),
    ("Sigma", 'Σ'),
    ("Upsilon", 'Υ'),
    ("Phi", 'Φ'),
    ("Psi", 'Ψ'),
    ("Omega", 'Ω'),
];

impl Parser<'_> {
    fn peek(&self) -> Option<char> {
        self.s.get(self.i).copied()
    }

    fn at(&self, text: &str) -> bool {
        (self.i..)
            .zip(text.chars())
            .all(|(k, c)| self.s.get(k) == Some(&c))
    }

    /// Items up to `stop`, as MathML.
    fn sequence(&mut self, stop: Stop) -> Result<String, MathMlError> {
        let mut out = String::new();
        loop {
            match self.peek() {
                None if stop == Stop::End => return Ok(out),
                None => return Err(MathMlError::Unbalanced),
                Some('}') if stop == Stop::Brace => {
                    self.i += 1;
                    return Ok(out);
                }
                Some('}') => return Err(MathMlError::Unbalanced),
                Some('&') if stop == Stop::Cell => return Ok(out),
                Some('\\') if stop == Stop::Cell && (self.at("\\\\") || self.at("\\end")) => {
                    return Ok(out);
                }
                Some(c) if c.is_whitespace() => self.i += 1,
                Some('^' | '_') => {
                    return Err(MathMlError::Unsupported("a script with no base".into()));
                }
                Some(_) => {
                    let base = self.item()?;
                    out += &self.scripts(base)?;
                }
            }
        }
    }

    /// `base` with the `_{…}` and `^{…}` that follow it.
    fn scripts(&mut self, base: String) -> Result<String, MathMlError> {
        let (mut sub, mut sup) = (None, None);
        loop {
            while self.peek().is_some_and(char::is_whitespace) {
                self.i += 1;
            }
            match self.peek() {
                Some('_') if sub.is_none() => {
                    self.i += 1;
                    sub = Some(self.argument()?);
                }
                Some('^') if sup.is_none() => {
                    self.i += 1;
                    sup = Some(self.argument()?);
                }
                _ => break,
            }
        }
        Ok(match (sub, sup) {
            (None, None) => base,
            (Some(b), None) => format!("<msub>{base}{b}</msub>"),
            (None, Some(p)) => format!("<msup>{base}{p}</msup>"),
            (Some(b), Some(p)) => format!("<msubsup>{base}{b}{p}</msubsup>"),
        })
    }

    /// One argument: a braced group (as one `<mrow>`) or a single item.
    fn argument(&mut self) -> Result<String, MathMlError> {
        while self.peek().is_some_and(char::is_whitespace) {
            self.i += 1;
        }
        match self.peek() {
            Some('{') => {
                self.i += 1;
                Ok(format!("<mrow>{}</mrow>", self.sequence(Stop::Brace)?))
            }
            Some(_) => self.item(),
            None => Err(MathMlError::Unbalanced),
        }
    }

    /// The raw text of a braced group, with `\_`-style escapes undone (for `\mathrm{…}`).
    fn text_argument(&mut self) -> Result<String, MathMlError> {
        if self.peek() != Some('{') {
            return Err(MathMlError::Unbalanced);
        }
        self.i += 1;
        let mut out = String::new();
        loop {
            match self.peek() {
                None => return Err(MathMlError::Unbalanced),
                Some('}') => {
                    self.i += 1;
                    return Ok(out);
                }
                Some('\\') => {
                    match self.s.get(self.i + 1) {
                        Some(c) if "_&%$#{}".contains(*c) => out.push(*c),
                        _ => {
                            return Err(MathMlError::Unsupported(
                                "a command inside \\mathrm".into(),
                            ));
                        }
                    }
                    self.i += 2;
                }
                Some(c) => {
                    out.push(c);
                    self.i += 1;
                }
            }
        }
    }

    fn item(&mut self) -> Result<String, MathMlError> {
        let c = self.peek().ok_or(MathMlError::Unbalanced)?;
        match c {
            '{' => {
                self.i += 1;
                Ok(format!("<mrow>{}</mrow>", self.sequence(Stop::Brace)?))
            }
            '\\' => self.command(),
            '0'..='9' | '.' => {
                let start = self.i;
                while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
                    self.i += 1;
                }
                let digits: String = self.s[start..self.i].iter().collect();
                Ok(format!("<mn>{digits}</mn>"))
            }
            c if c.is_alphabetic() => {
                self.i += 1;
                Ok(format!("<mi>{}</mi>", xml(&c.to_string())))
            }
            '-' => {
                self.i += 1;
                Ok("<mo>−</mo>".to_owned())
            }
            '+' | '=' | '(' | ')' | '[' | ']' | ',' | '/' | '|' | ';' | ':' | '<' | '>' => {
                self.i += 1;
                Ok(format!("<mo>{}</mo>", xml(&c.to_string())))
            }
            '\'' => {
                self.i += 1;
                Ok("<mo>′</mo>".to_owned())
            }
            other => Err(MathMlError::Unsupported(other.to_string())),
        }
    }

    fn command(&mut self) -> Result<String, MathMlError> {
        self.i += 1;
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_alphabetic()) {
            self.i += 1;
        }
        if self.i == start {
            // A one-character command: a space or an escaped character.
            let c = self.peek().ok_or(MathMlError::Unbalanced)?;
            self.i += 1;
            return match c {
                ',' | ' ' | ';' => Ok("<mspace width=\"0.25em\"/>".to_owned()),
                '{' | '}' | '_' | '&' | '%' | '$' | '#' => {
                    Ok(format!("<mo>{}</mo>", xml(&c.to_string())))
                }
                other => Err(MathMlError::Unsupported(format!("\\{other}"))),
            };
        }
        let name: String = self.s[start..self.i].iter().collect();
        if let Some((_, letter)) = GREEK.iter().find(|(n, _)| *n == name) {
            return Ok(if letter.is_uppercase() {
                format!("<mi mathvariant=\"normal\">{letter}</mi>")
            } else {
                format!("<mi>{letter}</mi>")
            });
        }
        let accent = |mark: &str, arg: String| {
            format!("<mover accent=\"true\">{arg}<mo>{mark}</mo></mover>")
        };
        match name.as_str() {
            "dot" => Ok(accent("˙", self.argument()?)),
            "ddot" => Ok(accent("¨", self.argument()?)),
            "bar" | "overline" => Ok(accent("¯", self.argument()?)),
            "hat" => Ok(accent("^", self.argument()?)),
            "frac" | "tfrac" => {
                let num = self.argument()?;
                let den = self.argument()?;
                Ok(format!("<mfrac>{num}{den}</mfrac>"))
            }
            "mathrm" | "operatorname" => Ok(format!(
                "<mi mathvariant=\"normal\">{}</mi>",
                xml(&self.text_argument()?)
            )),
            "mathit" => Ok(format!("<mi>{}</mi>", xml(&self.text_argument()?))),
            "text" => Ok(format!("<mtext>{}</mtext>", xml(&self.text_argument()?))),
            "sin" | "cos" | "tan" => Ok(format!("<mi>{name}</mi><mo>&#x2061;</mo>")),
            "quad" => Ok("<mspace width=\"1em\"/>".to_owned()),
            "qquad" => Ok("<mspace width=\"2em\"/>".to_owned()),
            "cdot" => Ok("<mo>·</mo>".to_owned()),
            "circ" => Ok("<mo>∘</mo>".to_owned()),
            "partial" => Ok("<mo>∂</mo>".to_owned()),
            "sum" => Ok("<mo movablelimits=\"true\">∑</mo>".to_owned()),
            "le" => Ok("<mo>≤</mo>".to_owned()),
            "texttt" => Ok(format!(
                "<mtext style=\"font-family:monospace\">{}</mtext>",
                xml(&self.text_argument()?)
            )),
            "times" => Ok("<mo>×</mo>".to_owned()),
            "ldots" | "dots" | "cdots" => Ok("<mo>…</mo>".to_owned()),
            "left" | "right" => {
                let c = self.peek().ok_or(MathMlError::Unbalanced)?;
                self.i += 1;
                match c {
                    '(' | ')' | '[' | ']' | '|' => Ok(format!("<mo>{c}</mo>")),
                    '.' => Ok(String::new()),
                    other => Err(MathMlError::Unsupported(format!("\\{name}{other}"))),
                }
            }
            "begin" => self.environment(),
            other => Err(MathMlError::Unsupported(format!("\\{other}"))),
        }
    }

    /// `\begin{bmatrix} a & b \\ c & d \end{bmatrix}` (and `pmatrix`, `matrix`).
    fn environment(&mut self) -> Result<String, MathMlError> {
        let env = self.text_argument()?;
        let (open, close) = match env.as_str() {
            "bmatrix" => ("[", "]"),
            "pmatrix" => ("(", ")"),
            "matrix" => ("", ""),
            other => return Err(MathMlError::Unsupported(format!("\\begin{{{other}}}"))),
        };
        let mut rows: Vec<Vec<String>> = vec![Vec::new()];
        loop {
            let cell = self.sequence(Stop::Cell)?;
            rows.last_mut().expect("one row at least").push(cell);
            if self.at("&") {
                self.i += 1;
            } else if self.at("\\\\") {
                self.i += 2;
                rows.push(Vec::new());
            } else if self.at("\\end") {
                self.i += 4;
                if self.text_argument()? != env {
                    return Err(MathMlError::Unbalanced);
                }
                break;
            } else {
                return Err(MathMlError::Unbalanced);
            }
        }
        let mut out = String::from("<mrow>");
        if !open.is_empty() {
            out += &format!("<mo>{open}</mo>");
        }
        out += "<mtable>";
        for row in rows {
            out += "<mtr>";
            for cell in row {
                out += &format!("<mtd>{cell}</mtd>");
            }
            out += "</mtr>";
        }
        out += "</mtable>";
        if !close.is_empty() {
            out += &format!("<mo>{close}</mo>");
        }
        out += "</mrow>";
        Ok(out)
    }
}

/// LaTeX running text (a legend line between its `$…$`) as HTML: the escapes
/// `render::latex::escape` writes are undone, `\emph` and `\texttt` become `<em>` and `<code>`,
/// dashes become – and —; any other command is refused.
pub fn text_to_html(tex: &str) -> Result<String, MathMlError> {
    let mut out = String::new();
    let mut rest = tex;
    while let Some(at) = rest.find('\\') {
        out += &xml(&dashes(&rest[..at]));
        rest = &rest[at..];
        let literal = [
            ("\\textbackslash{}", "\\"),
            ("\\textasciitilde{}", "~"),
            ("\\textasciicircum{}", "^"),
            ("\\_", "_"),
            ("\\&", "&"),
            ("\\%", "%"),
            ("\\$", "$"),
            ("\\#", "#"),
            ("\\{", "{"),
            ("\\}", "}"),
        ];
        if let Some((from, to)) = literal.iter().find(|(from, _)| rest.starts_with(from)) {
            out += &xml(to);
            rest = &rest[from.len()..];
            continue;
        }
        let tags = [("\\emph{", "em"), ("\\texttt{", "code")];
        let Some((open, tag)) = tags.iter().find(|(open, _)| rest.starts_with(open)) else {
            let name: String = rest.chars().take(12).collect();
            return Err(MathMlError::Unsupported(name));
        };
        let body = &rest[open.len()..];
        let end = body.find('}').ok_or(MathMlError::Unbalanced)?;
        out += &format!("<{tag}>{}</{tag}>", text_to_html(&body[..end])?);
        rest = &body[end + 1..];
    }
    out += &xml(&dashes(rest));
    Ok(out)
}

fn dashes(text: &str) -> String {
    text.replace("---", "—").replace("--", "–")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_printers_latex_becomes_mathml() {
        assert_eq!(
            from_latex("-\\dot{\\Theta}_{1} s_{2} c_{3}").unwrap(),
            "<mo>−</mo><msub><mover accent=\"true\"><mrow><mi mathvariant=\"normal\">Θ</mi></mrow><mo>˙</mo></mover><mrow><mn>1</mn></mrow></msub><msub><mi>s</mi><mrow><mn>2</mn></mrow></msub><msub><mi>c</mi><mrow><mn>3</mn></mrow></msub>"
        );
        assert_eq!(
            from_latex("\\frac{1}{2} x^{2}").unwrap(),
            "<mfrac><mrow><mn>1</mn></mrow><mrow><mn>2</mn></mrow></mfrac><msup><mi>x</mi><mrow><mn>2</mn></mrow></msup>"
        );
        assert_eq!(
            from_latex("\\mathrm{d\\_2}").unwrap(),
            "<mi mathvariant=\"normal\">d_2</mi>"
        );
        assert_eq!(
            from_latex("\\begin{bmatrix} 0 & 1 \\\\ a & b \\end{bmatrix}").unwrap(),
            "<mrow><mo>[</mo><mtable><mtr><mtd><mn>0</mn></mtd><mtd><mn>1</mn></mtd></mtr><mtr><mtd><mi>a</mi></mtd><mtd><mi>b</mi></mtd></mtr></mtable><mo>]</mo></mrow>"
        );
    }

    #[test]
    fn anything_else_is_refused_not_guessed() {
        assert_eq!(
            from_latex("\\input{x}"),
            Err(MathMlError::Unsupported("\\input".into()))
        );
        assert_eq!(
            from_latex("a & b"),
            Err(MathMlError::Unsupported("&".into()))
        );
        assert_eq!(from_latex("{a"), Err(MathMlError::Unbalanced));
        assert_eq!(from_latex("a}"), Err(MathMlError::Unbalanced));
        assert_eq!(
            from_latex("\\mathrm{<script>}").unwrap(),
            "<mi mathvariant=\"normal\">&lt;script&gt;</mi>"
        );
    }

    #[test]
    fn legend_text_undoes_the_latex_escapes_and_refuses_other_commands() {
        assert_eq!(
            text_to_html("Denavit--Hartenberg \\emph{x} a\\_b <i>").unwrap(),
            "Denavit–Hartenberg <em>x</em> a_b &lt;i&gt;"
        );
        assert!(text_to_html("\\input{x}").is_err());
    }
}
