//! The document of named expressions that positions, linear velocities and the equations
//! of motion print: sections of scalars, vectors and 3×3 matrices, each entry labelled by the
//! preset, in text, ASCII, LaTeX, Markdown and JSON.

use std::fmt::{self, Write};

use super::latex::{Ruler, broken_terms, escape, whole_document};

use super::legend::{Motion, legend_for};
use super::preset::{Preset, write_markdown_legend};
use super::{Format, Shown, Style};
use crate::algebra::{Notation, Poly, Syntax, subscript, superscript};
use crate::derive::{Mat3, Vec3};
use crate::mechanism::Mechanism;
use crate::par;

/// What an entry of a sheet stands for, with its links and indices (1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Name {
    /// The rotation block of A_i: B_i (standard), R_i (modified, `true`).
    Rotation(usize, bool),
    /// The translation of A_i: O_i in frame i − 1.
    Translation(usize),
    /// R_{0,i}, the rotation of T_{0,i}.
    BaseRotation(usize),
    /// p_i, the origin O_i in the base frame.
    Origin(usize),
    /// p̄_i = r_ci, the centre of mass in the base frame.
    ComPosition(usize),
    /// The rotation of the tool frame (`[tool]`) in the base frame.
    ToolRotation,
    /// The origin of the tool frame in the base frame.
    ToolOrigin,
    /// The velocity of the tool frame's origin, in the tool frame or the base frame.
    ToolVelocity(super::Frame),
    /// v_ii (link frame) or v_i (base frame): the velocity of the origin O_i.
    Velocity(usize, super::Frame),
    /// v̄_ii or v̄_i: the velocity of the centre of mass.
    ComVelocity(usize, super::Frame),
    /// T, the kinetic energy.
    Kinetic,
    /// V, the potential energy.
    Potential,
    /// M_jk.
    Mass(usize, usize),
    /// C_jk.
    Coriolis(usize, usize),
    /// G_j.
    Gravity(usize),
    /// F_j, the drive train's friction.
    Friction(usize),
    /// τ_j.
    Torque(usize),
    /// Y_{j,c} = ∂τ_j/∂π_c for the c-th (0..10) barycentric parameter of `link`, in
    /// Khalil's order XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m.
    Regressor {
        joint: usize,
        link: usize,
        parameter: usize,
    },
    /// Y_{j,c} = ∂τ_j/∂π_c for a drive train's parameter π_c (Ia₂, Fv₂, Fs₂⁺, …).
    RegressorDrive {
        joint: usize,
        column: crate::algebra::Atom,
    },
    /// β_k, the k-th base parameter.
    Base(usize),
    /// ∂τ_j/∂β_k, an entry of the base regressor.
    BaseRegressor { joint: usize, base: usize },
}

/// The barycentric parameters' letters, in the regressor's order.
pub const PARAMETERS: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "m"];

/// An entry's value.
#[derive(Clone, Copy, Debug)]
pub enum Shape<'a> {
    Scalar(&'a Poly),
    Vector(&'a Vec3),
    Matrix(&'a Mat3),
}

impl<'a> Shape<'a> {
    fn polys(self) -> Vec<&'a Poly> {
        match self {
            Shape::Scalar(p) => vec![p],
            Shape::Vector(v) => v.iter().collect(),
            Shape::Matrix(m) => m.iter().flatten().collect(),
        }
    }
}

/// One labelled entry.
#[derive(Clone, Copy, Debug)]
pub struct Item<'a> {
    pub name: Name,
    pub shape: Shape<'a>,
}

/// A group of entries under one heading.
#[derive(Clone, Debug)]
pub struct Section<'a> {
    /// The JSON key: `mass_matrix`.
    pub key: &'static str,
    /// The heading in text: `mass matrix M(q), symmetric; entries j ≤ k`.
    pub heading: &'static str,
    /// The same heading in LaTeX (text with inline math).
    pub heading_latex: &'static str,
    /// The same heading in ASCII, in the names the ASCII formulas use.
    pub heading_ascii: &'static str,
    pub items: Vec<Item<'a>>,
}

/// A whole document.
#[derive(Clone, Debug)]
pub struct Sheet<'a> {
    pub mechanism: &'a Mechanism,
    /// The JSON `quantity`: `position`, `velocity`, `dynamics`.
    pub quantity: &'static str,
    /// What the document holds, for its first line: `positions A_i, T_0,i, …`.
    pub what: &'static str,
    /// The same in LaTeX, for a standalone document's introduction.
    pub what_latex: &'static str,
    /// The same in ASCII.
    pub what_ascii: &'static str,
    pub sections: Vec<Section<'a>>,
    /// An equation after the sections that refers to them (τ = M q̈ + C q̇ + G when τ is not
    /// printed expanded), in text, ASCII and LaTeX.
    pub closing: Option<Closing>,
    pub style: Style,
}

/// A sentence with its equation, after a sheet's sections.
#[derive(Clone, Copy, Debug)]
pub struct Closing {
    pub text: &'static str,
    pub ascii: &'static str,
    /// The sentence before the equation, and the equation (its LaTeX label's key `label`).
    pub latex_sentence: &'static str,
    pub latex: &'static str,
    pub label: &'static str,
}

/// An entry's polynomials, owned: a sheet's entries with their coefficients rounded
/// (`--digits`), which the sheet printed then borrows.
pub enum OwnedShape {
    Scalar(Poly),
    Vector(Box<Vec3>),
    Matrix(Box<Mat3>),
}

impl<'a> Sheet<'a> {
    /// Every entry with its coefficients rounded to `digits` significant digits, section by
    /// section: the store of [`Sheet::with_shapes`].
    pub fn rounded_shapes(
        &self,
        digits: u32,
    ) -> Result<Vec<Vec<OwnedShape>>, crate::algebra::AlgebraError> {
        let round = |p: &Poly| p.rounded(digits);
        self.sections
            .iter()
            .map(|section| {
                section
                    .items
                    .iter()
                    .map(|item| {
                        Ok(match item.shape {
                            Shape::Scalar(p) => OwnedShape::Scalar(round(p)?),
                            Shape::Vector(v) => OwnedShape::Vector(Box::new([
                                round(&v[0])?,
                                round(&v[1])?,
                                round(&v[2])?,
                            ])),
                            Shape::Matrix(m) => {
                                let row = |r: &[Poly; 3]| -> Result<[Poly; 3], crate::algebra::AlgebraError> {
                                    Ok([round(&r[0])?, round(&r[1])?, round(&r[2])?])
                                };
                                OwnedShape::Matrix(Box::new([
                                    row(&m[0])?,
                                    row(&m[1])?,
                                    row(&m[2])?,
                                ]))
                            }
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// The same sheet with its entries' polynomials taken from `shapes` (as
    /// [`Sheet::rounded_shapes`] gives them, in order) and `digits` in its style, so that its
    /// heading and legend say the values are rounded.
    pub fn with_shapes<'b>(&self, shapes: &'b [Vec<OwnedShape>], digits: u32) -> Sheet<'b>
    where
        'a: 'b,
    {
        Sheet {
            mechanism: self.mechanism,
            quantity: self.quantity,
            what: self.what,
            what_latex: self.what_latex,
            what_ascii: self.what_ascii,
            sections: self
                .sections
                .iter()
                .zip(shapes)
                .map(|(section, owned)| Section {
                    key: section.key,
                    heading: section.heading,
                    heading_latex: section.heading_latex,
                    heading_ascii: section.heading_ascii,
                    items: section
                        .items
                        .iter()
                        .zip(owned)
                        .map(|(item, shape)| Item {
                            name: item.name,
                            shape: match shape {
                                OwnedShape::Scalar(p) => Shape::Scalar(p),
                                OwnedShape::Vector(v) => Shape::Vector(v),
                                OwnedShape::Matrix(m) => Shape::Matrix(m),
                            },
                        })
                        .collect(),
                })
                .collect(),
            closing: self.closing,
            style: Style {
                digits: Some(digits),
                ..self.style
            },
        }
    }
}

impl Item<'_> {
    /// The terms an entry prints, the work of printing it.
    fn cost(&self) -> usize {
        self.shape.polys().into_iter().map(Poly::len).sum()
    }
}

impl<'a> Sheet<'a> {
    /// `f` of every entry (with its section's index), the whole sheet's entries in one map
    /// over the cores (largest first), grouped by section in order.
    pub(super) fn map_items<'s, R: Send>(
        &'s self,
        f: impl Fn(usize, &'s Item<'a>) -> R + Sync,
    ) -> Vec<Vec<R>> {
        let items: Vec<(usize, &'s Item<'a>)> = self
            .sections
            .iter()
            .enumerate()
            .flat_map(|(k, s)| s.items.iter().map(move |item| (k, item)))
            .collect();
        let mut done =
            par::map(&items, |(_, item)| item.cost(), |&(k, item)| f(k, item)).into_iter();
        self.sections
            .iter()
            .map(|s| done.by_ref().take(s.items.len()).collect())
            .collect()
    }

    /// Every polynomial printed, for the size estimate.
    pub fn polys(&self) -> Vec<&Poly> {
        self.sections
            .iter()
            .flat_map(|s| s.items.iter().flat_map(|i| i.shape.polys()))
            .collect()
    }
}

impl Preset {
    /// The label of a sheet's entry: `B₃`, `R⁰₃`, `p₃`, `p̄₃`, `v₃₃`, `v̄₃`, `M₁₂`, `τ₂`, …
    pub fn name(self, name: Name) -> String {
        let syntax = self.syntax();
        let sub = |i: usize| match syntax {
            Syntax::Unicode => subscript(i as u32),
            Syntax::Ascii => i.to_string(),
            Syntax::Latex => format!("_{{{i}}}"),
        };
        let pair = |j: usize, k: usize| match syntax {
            Syntax::Unicode if j < 10 && k < 10 => {
                format!("{}{}", subscript(j as u32), subscript(k as u32))
            }
            Syntax::Unicode => format!("{},{}", subscript(j as u32), subscript(k as u32)),
            Syntax::Ascii => format!("{j}_{k}"),
            Syntax::Latex => format!("_{{{j},{k}}}"),
        };
        let bar = |letter: &str| match syntax {
            Syntax::Unicode => format!("{letter}\u{304}"),
            Syntax::Ascii => format!("{letter}c"),
            Syntax::Latex => format!("\\bar{{{letter}}}"),
        };
        let base = |letter: &str, i: usize| match syntax {
            Syntax::Unicode => format!("{letter}{}{}", superscript(0), subscript(i as u32)),
            Syntax::Ascii => format!("{letter}0_{i}"),
            Syntax::Latex => format!("{{}}^{{0}}{letter}_{{{i}}}"),
        };
        use super::Frame;
        match name {
            Name::Rotation(i, modified) => {
                format!("{}{}", if modified { "R" } else { "B" }, sub(i))
            }
            Name::Translation(i) => format!("t{}", sub(i)),
            Name::BaseRotation(i) => base("R", i),
            Name::Origin(i) => format!("p{}", sub(i)),
            Name::ComPosition(i) => format!("{}{}", bar("p"), sub(i)),
            Name::ToolRotation => match syntax {
                Syntax::Unicode => format!("R{}_tool", superscript(0)),
                Syntax::Ascii => "R0_tool".to_owned(),
                Syntax::Latex => "{}^{0}R_{\\mathrm{tool}}".to_owned(),
            },
            Name::ToolOrigin => match syntax {
                Syntax::Latex => "p_{\\mathrm{tool}}".to_owned(),
                _ => "p_tool".to_owned(),
            },
            Name::ToolVelocity(Frame::Link) => match syntax {
                Syntax::Latex => "v_{\\mathrm{tool}}".to_owned(),
                _ => "v_tool".to_owned(),
            },
            Name::ToolVelocity(Frame::Base) => match syntax {
                Syntax::Unicode => format!("v{}_tool", superscript(0)),
                Syntax::Ascii => "v0_tool".to_owned(),
                Syntax::Latex => "{}^{0}v_{\\mathrm{tool}}".to_owned(),
            },
            Name::Velocity(i, Frame::Link) => format!("v{}", pair(i, i)),
            Name::Velocity(i, Frame::Base) => base("v", i),
            Name::ComVelocity(i, Frame::Link) => format!("{}{}", bar("v"), pair(i, i)),
            Name::ComVelocity(i, Frame::Base) => match syntax {
                Syntax::Ascii => format!("vc0_{i}"),
                _ => base(&bar("v"), i),
            },
            Name::Kinetic => "T".to_owned(),
            Name::Potential => "V".to_owned(),
            Name::Mass(j, k) => format!("M{}", pair(j, k)),
            Name::Coriolis(j, k) => format!("C{}", pair(j, k)),
            Name::Gravity(j) => format!("G{}", sub(j)),
            Name::Friction(j) => format!("F{}", sub(j)),
            Name::Torque(j) => match syntax {
                Syntax::Unicode => format!("τ{}", sub(j)),
                Syntax::Ascii => format!("tau{j}"),
                Syntax::Latex => format!("\\tau{}", sub(j)),
            },
            Name::Base(k) => match syntax {
                Syntax::Unicode => format!("β{}", sub(k)),
                Syntax::Ascii => format!("beta{k}"),
                Syntax::Latex => format!("\\beta{}", sub(k)),
            },
            Name::BaseRegressor { joint, base } => match syntax {
                Syntax::Unicode => format!("∂τ{}/∂β{}", sub(joint), sub(base)),
                Syntax::Ascii => format!("dtau{joint}_dbeta{base}"),
                Syntax::Latex => {
                    format!("\\partial\\tau{}/\\partial\\beta{}", sub(joint), sub(base))
                }
            },
            Name::RegressorDrive { joint, column } => {
                let mut p = String::new();
                let _ = crate::algebra::write_factor(
                    &mut p,
                    crate::algebra::FactorView::Atom(column),
                    match syntax {
                        Syntax::Unicode => Notation::Unicode,
                        Syntax::Ascii => Notation::Ascii,
                        Syntax::Latex => Notation::Latex,
                    },
                    &crate::algebra::Symbols::default(),
                );
                match syntax {
                    Syntax::Unicode => format!("∂τ{}/∂{p}", sub(joint)),
                    Syntax::Ascii => format!("dtau{joint}_d{p}"),
                    Syntax::Latex => format!("\\partial\\tau{}/\\partial {p}", sub(joint)),
                }
            }
            Name::Regressor {
                joint,
                link,
                parameter,
            } => {
                let p = PARAMETERS[parameter];
                match syntax {
                    Syntax::Unicode => format!("∂τ{}/∂{p}{}", sub(joint), sub(link)),
                    Syntax::Ascii => format!("dtau{joint}_d{p}{link}"),
                    Syntax::Latex if p == "m" => {
                        format!("\\partial\\tau{}/\\partial m{}", sub(joint), sub(link))
                    }
                    Syntax::Latex => format!(
                        "\\partial\\tau{}/\\partial \\mathit{{{p}}}{}",
                        sub(joint),
                        sub(link)
                    ),
                }
            }
        }
    }
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// `label = expr` lines of a text or ASCII sheet.
fn write_text(out: &mut String, sheet: &Sheet<'_>, notation: Notation) -> fmt::Result {
    let mech = sheet.mechanism;
    let ascii = notation.syntax() == Syntax::Ascii;
    let wrap = sheet.style.wrap;
    let title = format!(
        "{}: {} ({} DH, {}{})",
        mech.name().unwrap_or("mechanism"),
        if ascii { sheet.what_ascii } else { sheet.what },
        mech.convention().name(),
        super::links_phrase(mech.len()),
        rounded_phrase(sheet)
    );
    // The first line fits the width as every other does (ASCII never wraps).
    let title = if ascii {
        title
    } else {
        super::wrap::prose(&title, wrap)
    };
    writeln!(out, "{title}")?;
    // Every entry's lines at once, over the cores; written below in order.
    let texts = sheet.map_items(|_, item| {
        // About what a term prints, line breaks included: no copy as the text grows.
        let mut text = String::with_capacity(item.cost().saturating_mul(52).min(1 << 24));
        write_text_item(&mut text, sheet, item, notation).map(|()| text)
    });
    let mut length = 0;
    for text in texts.iter().flatten() {
        length += text.as_ref().map_or(0, String::len);
    }
    out.reserve(length);
    for (section, texts) in sheet.sections.iter().zip(texts) {
        let heading = if ascii {
            section.heading_ascii
        } else {
            section.heading
        };
        let heading = if ascii {
            format!("{heading}:")
        } else {
            super::wrap::prose(&format!("{heading}:"), wrap)
        };
        writeln!(out, "\n{heading}")?;
        for text in texts {
            out.push_str(&text?);
        }
    }
    if let Some(c) = &sheet.closing {
        let line = if ascii {
            c.ascii.to_owned()
        } else {
            super::wrap::prose(c.text, wrap)
        };
        writeln!(out, "\n{line}")?;
    }
    out.write_char('\n')?;
    let wrap = if ascii { super::Wrap::Off } else { wrap };
    super::preset::write_legend_wrapped(out, &sheet_legend(sheet, notation), wrap)
}

/// One entry's `label = expr` line (or lines, wrapped) of a text or ASCII sheet.
fn write_text_item(
    out: &mut impl Write,
    sheet: &Sheet<'_>,
    item: &Item<'_>,
    notation: Notation,
) -> fmt::Result {
    let preset = Preset::new(notation);
    let symbols = sheet.mechanism.symbols();
    let compact = sheet.style.compact();
    let ascii = notation.syntax() == Syntax::Ascii;
    let wrap = sheet.style.wrap;
    let label = preset.name(item.name);
    match item.shape {
        Shape::Scalar(p) if !ascii && wrap != super::Wrap::Off => {
            let (text, spans) = Shown::of(p, compact).text_spans(notation, symbols);
            super::wrap::write_scalar_spans(out, &label, &text, &spans, wrap)?;
        }
        Shape::Vector(v) if !ascii && wrap != super::Wrap::Off => {
            let texts: Vec<_> = v
                .iter()
                .map(|p| Shown::of(p, compact).text_spans(notation, symbols))
                .collect();
            super::wrap::write_vector_spans(out, &label, &texts, wrap)?;
        }
        Shape::Scalar(p) => {
            write!(out, "{label} = ")?;
            Shown::of(p, compact).write(out, notation, symbols)?;
        }
        Shape::Vector(v) => {
            write!(out, "{label} = [")?;
            for (c, p) in v.iter().enumerate() {
                if c > 0 {
                    out.write_str(", ")?;
                }
                Shown::of(p, compact).write(out, notation, symbols)?;
            }
            out.write_char(']')?;
        }
        Shape::Matrix(m) if ascii => {
            let cells = super::cell_texts(m, compact, notation, symbols);
            write!(out, "{label} = {}", nested_list(&cells))?;
        }
        Shape::Matrix(m) => {
            let lead = format!("{label} = [");
            let indent = " ".repeat(super::wrap::columns(&lead));
            out.write_str(&lead)?;
            for (r, row) in m.iter().enumerate() {
                if r > 0 {
                    out.write_str(";\n")?;
                    out.write_str(&indent)?;
                }
                for (c, p) in row.iter().enumerate() {
                    if c > 0 {
                        out.write_str(", ")?;
                    }
                    Shown::of(p, compact).write(out, notation, symbols)?;
                }
            }
            out.write_char(']')?;
        }
    }
    out.write_char('\n')
}

/// A matrix as the list of its rows, `[[a, b], [c, d]]`: how ASCII writes matrices, so that
/// SymPy, Python and Maxima read them as written.
pub fn nested_list(cells: &[Vec<String>]) -> String {
    let rows: Vec<String> = cells
        .iter()
        .map(|row| format!("[{}]", row.join(", ")))
        .collect();
    format!("[{}]", rows.join(", "))
}

/// The aligned LaTeX lines of every section, the entries printed over the cores, each
/// section's broken for its `align`'s label column: the widest of its left-hand sides.
fn latex_lines(sheet: &Sheet<'_>, notation: Notation) -> Vec<Vec<String>> {
    let rulers: Vec<Ruler> = sheet
        .sections
        .iter()
        .map(|section| {
            section
                .items
                .iter()
                .flat_map(item_latex_labels)
                .fold(sheet.style.ruler(), |ruler, label| ruler.beside(&label))
        })
        .collect();
    sheet
        .map_items(|k, item| item_latex_lines(sheet, item, notation, rulers[k]))
        .into_iter()
        .map(|lines| lines.into_iter().flatten().collect())
        .collect()
}

/// The left-hand sides of an entry's equations: its name, or one per component or entry.
fn item_latex_labels(item: &Item<'_>) -> Vec<String> {
    let label = Preset::new(Notation::Latex).name(item.name);
    match item.shape {
        Shape::Scalar(_) => vec![label],
        Shape::Vector(_) => AXES
            .iter()
            .map(|axis| format!("({label})_{{{axis}}}"))
            .collect(),
        Shape::Matrix(m) => (0..m.len())
            .flat_map(|r| (0..m[r].len()).map(move |c| (r, c)))
            .map(|(r, c)| format!("({label})_{{{}{}}}", r + 1, c + 1))
            .collect(),
    }
}

/// The aligned LaTeX lines of one entry.
fn item_latex_lines(
    sheet: &Sheet<'_>,
    item: &Item<'_>,
    notation: Notation,
    ruler: Ruler,
) -> Vec<String> {
    let symbols = sheet.mechanism.symbols();
    let compact = sheet.style.compact();
    let labels = item_latex_labels(item);
    let broken = |label: &str, p: &Poly| {
        broken_terms(label, &Shown::of(p, compact), notation, symbols, ruler)
    };
    match item.shape {
        Shape::Scalar(p) => broken(&labels[0], p),
        Shape::Vector(v) => v
            .iter()
            .zip(&labels)
            .flat_map(|(p, l)| broken(l, p))
            .collect(),
        Shape::Matrix(m) => {
            // The whole matrix where it fits the page, else its entries one by one.
            let cells = super::cell_texts(m, compact, notation, symbols);
            let label = Preset::new(Notation::Latex).name(item.name);
            if let Some(line) = super::latex::fitting_matrix(&label, &cells, ruler) {
                return vec![line];
            }
            m.iter()
                .flatten()
                .zip(&labels)
                .flat_map(|(p, l)| broken(l, p))
                .collect()
        }
    }
}

fn write_latex(out: &mut impl Write, sheet: &Sheet<'_>, notation: Notation) -> fmt::Result {
    let mut body = String::new();
    // One number and label per equation, unique over the whole document.
    let mut used = std::collections::BTreeSet::new();
    for (section, lines) in sheet.sections.iter().zip(latex_lines(sheet, notation)) {
        if lines.is_empty() {
            continue;
        }
        if sheet.style.standalone() {
            writeln!(body, "\\noindent {}:", section.heading_latex)?;
        } else {
            writeln!(body, "% {}", section.heading)?;
        }
        body +=
            &super::latex::align_blocks(&super::latex::numbered(&lines, &mut used, &sheet.style));
    }
    if let Some(c) = &sheet.closing {
        if sheet.style.standalone() {
            writeln!(body, "\\noindent {}", c.latex_sentence)?;
        } else {
            writeln!(body, "% {}", c.text)?;
        }
        writeln!(
            body,
            "\\begin{{equation}}\n{} \\label{{{}}}\n\\end{{equation}}",
            c.latex,
            sheet.style.label(c.label)
        )?;
    }
    if !sheet.style.standalone() {
        out.write_str(&sheet.style.fragment_header())?;
        return out.write_str(&body);
    }
    let mech = sheet.mechanism;
    let intro = format!(
        "{}, {} Denavit--Hartenberg convention, {}, derived exactly by dhomega {}{}.",
        sheet.what_latex,
        mech.convention().name(),
        super::links_phrase(mech.len()),
        env!("CARGO_PKG_VERSION"),
        match sheet.style.digits {
            Some(n) => format!(
                " and printed with every coefficient rounded to {n} significant digit{}",
                if n == 1 { "" } else { "s" }
            ),
            None => String::new(),
        }
    );
    out.write_str(&whole_document(
        mech,
        (sheet.style.document, sheet.style.columns),
        sheet_legend(sheet, notation),
        &intro,
        &body,
    ))
}

fn write_markdown(out: &mut impl Write, sheet: &Sheet<'_>, notation: Notation) -> fmt::Result {
    let mech = sheet.mechanism;
    writeln!(
        out,
        "# {}: {}{}\n",
        crate::escape::markdown(mech.name().unwrap_or("mechanism")),
        crate::escape::markdown(sheet.what),
        rounded_phrase(sheet)
    )?;
    for (section, lines) in sheet.sections.iter().zip(latex_lines(sheet, notation)) {
        if lines.is_empty() {
            continue;
        }
        writeln!(
            out,
            "## {}\n\n$$\n\\begin{{aligned}}\n{}\n\\end{{aligned}}\n$$\n",
            crate::escape::markdown(section.heading),
            lines.join(" \\\\\n")
        )?;
    }
    if let Some(c) = &sheet.closing {
        writeln!(
            out,
            "{}\n\n$$\n{}\n$$\n",
            crate::escape::markdown(c.text),
            c.latex
        )?;
    }
    out.write_str("where\n\n")?;
    write_markdown_legend(out, &sheet_legend(sheet, notation))
}

/// `, coefficients rounded to 4 significant digits` after the first line's counts, when
/// `--digits` rounded them; nothing otherwise.
fn rounded_phrase(sheet: &Sheet<'_>) -> String {
    match sheet.style.digits {
        Some(n) => format!(
            ", coefficients rounded to {n} significant digit{}",
            if n == 1 { "" } else { "s" }
        ),
        None => String::new(),
    }
}

/// The legend: the ω legend's atoms and joints, then what the dynamics' atoms mean.
fn sheet_legend(sheet: &Sheet<'_>, notation: Notation) -> Vec<String> {
    let mech = sheet.mechanism;
    let mut lines = legend_for(mech, notation, Motion::Whole);
    if let Some(n) = sheet.style.digits {
        lines.push(format!(
            "the equations' coefficients are rounded to {n} significant digit{} (--digits {n}); without it they are exact, as this legend's values are",
            if n == 1 { "" } else { "s" }
        ));
    }
    if matches!(sheet.quantity, "regressor" | "base_parameters") {
        lines.push(Preset::new(notation).acceleration_definition());
        lines.push(regressor_legend(notation));
        if mech.has_drive_train() {
            lines.push(match notation.syntax() {
                Syntax::Ascii => "Iaj, Fvj, Fsj (Fspj, Fsnj while the rate is above and below 0): joint j's rotor inertia, viscous and Coulomb friction, columns of the joints with a drive train".to_owned(),
                Syntax::Unicode => "Iaⱼ, Fvⱼ, Fsⱼ (Fsⱼ⁺, Fsⱼ⁻ while the rate is above and below 0): joint j's rotor inertia, viscous and Coulomb friction, columns of the joints with a drive train".to_owned(),
                Syntax::Latex => "$I_{a,j}$, $F_{v,j}$, $F_{s,j}$ ($F_{s,j}^{+}$, $F_{s,j}^{-}$ while the rate is above and below 0): joint j's rotor inertia, viscous and Coulomb friction, columns of the joints with a drive train".to_owned(),
            });
            lines.extend(drive_legend(mech, notation));
        }
    } else {
        lines.extend(parameter_legend(
            mech,
            notation,
            sheet.quantity == "dynamics",
        ));
        if sheet.quantity == "dynamics" {
            lines.extend(drive_legend(mech, notation));
        }
    }
    lines
}

/// What each joint's drive train is (its values, and the motor side they came from), and
/// what sgn means: nothing for a mechanism without one.
fn drive_legend(mech: &Mechanism, notation: Notation) -> Vec<String> {
    use crate::mechanism::{Coulomb, InertiaValue, Written};
    let p = Preset::new(notation);
    let syntax = notation.syntax();
    let value = |w: &Written<InertiaValue>| -> String {
        crate::derive::inertial::value_poly(mech, &w.value)
            .map(|v| v.display(notation, mech.symbols()).to_string())
            .unwrap_or_else(|_| w.text.clone())
    };
    // Ia₂, Fv₂, Fs₂, Fs₂⁺ (direction "+" or "-" for a directed Coulomb friction).
    let label = |name: &str, j: usize, direction: &str| -> String {
        match syntax {
            Syntax::Unicode => format!(
                "{name}{}{}",
                subscript(j as u32),
                direction.replace('+', "⁺").replace('-', "⁻")
            ),
            Syntax::Ascii => format!("{name}{j}{direction}"),
            Syntax::Latex => {
                format!("{}_{{{}, {j}}}^{{{direction}}}", &name[..1], &name[1..]).replace("^{}", "")
            }
        }
    };
    let named = |name: &str, j: usize, direction: &str, v: String| -> String {
        p.math(&format!("{} = {v}", label(name, j, direction)))
    };
    let mut lines = Vec::new();
    let mut coulomb = false;
    for j in 1..=mech.len() {
        let Some(d) = &mech.link(j).drive else {
            continue;
        };
        let mut parts = Vec::new();
        if let Some(ia) = &d.rotor_inertia {
            parts.push(format!(
                "rotor inertia {} (in {})",
                named("Ia", j, "", value(ia)),
                p.math(&p.name(Name::Mass(j, j)))
            ));
        }
        if let Some(fv) = &d.viscous {
            parts.push(format!(
                "viscous friction {}",
                named("Fv", j, "", value(fv))
            ));
        }
        match &d.coulomb {
            None => {}
            Some(Coulomb::Symmetric(fs)) => {
                coulomb = true;
                parts.push(format!(
                    "Coulomb friction {}",
                    named("Fs", j, "", value(fs))
                ));
            }
            Some(Coulomb::Directed { positive, negative }) => {
                coulomb = true;
                parts.push(format!(
                    "Coulomb friction {} while the rate is above 0 and {} while it is below",
                    named("Fs", j, "+", value(positive)),
                    named("Fs", j, "-", value(negative))
                ));
            }
        }
        if parts.is_empty() {
            continue;
        }
        let mut line = format!("joint {j}'s drive train: {}", parts.join(", "));
        if let Some(m) = &d.motor {
            // The motor side's names: Jm, Tc (LaTeX J_m, T_c).
            let (jm, tc, rule) = match syntax {
                Syntax::Unicode => ("Jm", "Tc", "Ia = G² Jm, Fv = G² B, Fs = |G| Tc".to_owned()),
                Syntax::Ascii => (
                    "Jm",
                    "Tc",
                    "Ia = G^2*Jm, Fv = G^2*B, Fs = |G|*Tc".to_owned(),
                ),
                Syntax::Latex => (
                    "J_{m}",
                    "T_{c}",
                    format!(
                        "{}, {}, {}",
                        p.math("I_{a} = G^{2} J_{m}"),
                        p.math("F_{v} = G^{2} B"),
                        p.math("F_{s} = |G| T_{c}")
                    ),
                ),
            };
            let mut given = vec![p.math(&format!("G = {}", value(&m.gear)))];
            if let Some(inertia) = &m.inertia {
                given.push(p.math(&format!("{jm} = {}", value(inertia))));
            }
            if let Some(b) = &m.viscous {
                given.push(p.math(&format!("B = {}", value(b))));
            }
            match &m.coulomb {
                Some(Coulomb::Symmetric(t)) => given.push(p.math(&format!("{tc} = {}", value(t)))),
                Some(Coulomb::Directed { positive, negative }) => given.push(p.math(&format!(
                    "{tc} = [{}, {}]",
                    value(positive),
                    value(negative)
                ))),
                None => {}
            }
            line += &format!(
                ", from the motor side ([link.motor], Robotics Toolbox's Jm, G, B, Tc): {rule} with {}",
                given.join(", ")
            );
        }
        lines.push(line);
    }
    if coulomb {
        let (sgn, rate) = match syntax {
            Syntax::Unicode => ("sgn(Θ̇ⱼ)".to_owned(), "Θ̇ⱼ".to_owned()),
            Syntax::Ascii => ("sign(dthetaj)".to_owned(), "dthetaj".to_owned()),
            Syntax::Latex => (
                "\\operatorname{sgn}(\\dot{\\Theta}_j)".to_owned(),
                "\\dot{\\Theta}_j".to_owned(),
            ),
        };
        let (values, rest, directed, square) = match syntax {
            Syntax::Unicode => (
                "1, 0 or −1".to_owned(),
                "Fs sgn".to_owned(),
                "½ (Fs⁺ − Fs⁻) sgn + ½ (Fs⁺ + Fs⁻) sgn²".to_owned(),
                "sgn²".to_owned(),
            ),
            Syntax::Ascii => (
                "1, 0 or -1".to_owned(),
                "Fs*sign".to_owned(),
                "1/2*(Fs+ - Fs-)*sign + 1/2*(Fs+ + Fs-)*sign^2".to_owned(),
                "sign^2".to_owned(),
            ),
            Syntax::Latex => (
                p.math("1, 0, -1"),
                p.math("F_{s} \\operatorname{sgn}"),
                p.math("\\tfrac{1}{2} (F_{s}^{+} - F_{s}^{-}) \\operatorname{sgn} + \\tfrac{1}{2} (F_{s}^{+} + F_{s}^{-}) \\operatorname{sgn}^{2}"),
                p.math("\\operatorname{sgn}^{2}"),
            ),
        };
        lines.push(format!(
            "{}: {values} as {} is above, at or below 0, so Coulomb friction is 0 at rest ({rest}); a friction of each direction enters as {directed}, {square} being 1 in motion and 0 at rest",
            p.math(&sgn),
            p.math(&rate)
        ));
    }
    lines
}

/// What the regressor's parameters are.
fn regressor_legend(notation: Notation) -> String {
    let p = Preset::new(notation);
    let latex = notation.syntax() == Syntax::Latex;
    // Each name in math of its own, so that a LaTeX line can break between them.
    let names = |list: &[&str]| {
        list.iter()
            .map(|n| {
                if latex {
                    p.math(&format!("\\mathit{{{n}}}_j"))
                } else {
                    format!("{n}{}", p.index_j())
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "{}: link j's inertia about its frame origin, in frame j's axes; {}: its first moment of mass, its mass times its centre of mass; {}: its mass (Khalil's barycentric parameters, {})",
        names(&["XX", "XY", "XZ", "YY", "YZ", "ZZ"]),
        names(&["MX", "MY", "MZ"]),
        p.math(&format!("m{}", p.index_j())),
        p.math(match notation.syntax() {
            Syntax::Latex => "\\tau = Y \\pi",
            Syntax::Unicode => "τ = Y π",
            Syntax::Ascii => "tau = Y*pi",
        })
    )
}

/// What the atoms of positions, velocities and dynamics mean, and which parameters the file
/// left out (they are symbols here).
fn parameter_legend(mech: &Mechanism, notation: Notation, dynamics: bool) -> Vec<String> {
    let p = Preset::new(notation);
    let latex = notation.syntax() == Syntax::Latex;
    let list = |rows: Vec<usize>| {
        rows.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut lines = Vec::new();
    if dynamics {
        lines.push(p.acceleration_definition());
    }
    let missing = |f: &dyn Fn(&crate::mechanism::Link) -> bool| -> Vec<usize> {
        (1..=mech.len()).filter(|&j| f(mech.link(j))).collect()
    };
    let no_mass = missing(&|l| l.mass.is_none());
    if dynamics && !no_mass.is_empty() {
        lines.push(format!(
            "{}: link j's mass, symbolic where the file gives none (links {})",
            p.math(&format!("m{}", p.index_j())),
            list(no_mass)
        ));
    }
    let no_com = missing(&|l| l.com.is_none());
    if !no_com.is_empty() {
        lines.push(format!(
            "{}: link j's centre of mass in frame j, symbolic where the file gives none (links {})",
            p.math(match notation.syntax() {
                Syntax::Latex => "\\bar{x}_j, \\bar{y}_j, \\bar{z}_j",
                Syntax::Unicode => "x̄ⱼ, ȳⱼ, z̄ⱼ",
                Syntax::Ascii => "xcj, ycj, zcj",
            }),
            list(no_com)
        ));
    }
    let no_inertia = missing(&|l| l.inertia.is_none());
    if dynamics && !no_inertia.is_empty() {
        let about = match mech.inertia_about() {
            crate::mechanism::About::CentreOfMass => "its centre of mass",
            crate::mechanism::About::Origin => "its frame origin",
        };
        lines.push(format!(
            "{}: link j's inertia tensor about {about}, in frame j's axes, symbolic where the file gives none (links {})",
            p.math(match notation.syntax() {
                Syntax::Latex => "I_{ab,j}",
                Syntax::Unicode => "Iabⱼ",
                Syntax::Ascii => "Iabj",
            }),
            list(no_inertia)
        ));
    }
    if dynamics {
        lines.push(match mech.gravity() {
            None => format!(
                "{}: the magnitude of gravity, which acts along {}",
                p.math("g"),
                p.math(match notation.syntax() {
                    Syntax::Latex => "-z_0",
                    Syntax::Unicode => "−z₀",
                    Syntax::Ascii => "-z0",
                })
            ),
            Some(g) => {
                let text = g
                    .iter()
                    .map(|c| c.text.as_str())
                    .collect::<Vec<_>>()
                    .join(", ");
                format!(
                    "gravity in the base frame: [{}] (the file's)",
                    if latex { escape(&text) } else { text }
                )
            }
        });
    }
    lines
}

/// `format`'s document of `sheet`.
pub fn render(format: Format, sheet: &Sheet<'_>) -> String {
    let notation = sheet.style.notation(format);
    let mut out = String::new();
    let written = match format {
        Format::Text | Format::Ascii => write_text(&mut out, sheet, notation),
        Format::Latex => write_latex(&mut out, sheet, notation),
        Format::Markdown => write_markdown(&mut out, sheet, notation),
        Format::Json => {
            return super::json::sheet(sheet);
        }
    };
    written.expect("writing into a String does not fail");
    out
}
