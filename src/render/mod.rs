//! Output formats: the paper's Unicode text, plain ASCII, and JSON; each a pure function to a `String`.

mod energy;
mod jacobian;
mod json;
mod latex;
mod legend;
pub mod mathml;
pub mod measure;
mod nested;
mod omega;
mod ops;
pub mod page;
mod preset;
pub mod sheet;
mod steps;
mod tex_metrics;
mod wrap;

use std::fmt;
use std::io;
use std::ops::RangeInclusive;

use crate::algebra::{
    Atom, Compact, FactorView, MAX_COMPACT_TERMS, Notation, Poly, Rational, Symbols, TermSpans,
    write_poly_spans, write_terms_spans,
};
use crate::derive::{Method, Vec3};
use crate::mechanism::Mechanism;

pub use jacobian::Jacobians;
pub use json::{SCHEMA_VERSION, dynamics_ops_json, ops_json};
pub use legend::legend;
pub use ops::{OpsReport, dynamics_text as dynamics_ops_text, render_text as ops_text};
pub use preset::Preset;
pub use preset::{omega_label, symbol_name, written_angle};
pub use steps::paper_notes;
pub use wrap::Wrap;

/// An output format of `derive`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Format {
    /// The paper's notation in Unicode: ω₃₃ = [−Θ̇₁ s₂ c₃ + Θ̇₂ s₃, …]
    Text,
    /// Plain names that SymPy, Octave and Maxima read as written: -dtheta1*sin(theta2)*cos(theta3)
    Ascii,
    /// A stable JSON schema for tools (see README)
    Json,
    /// amsmath equations for papers (add --standalone for a whole document)
    Latex,
    /// The DH table and every ω_ii with $…$ math, for GitHub and Jupyter
    Markdown,
}

impl Format {
    pub const ALL: [Format; 5] = [
        Format::Text,
        Format::Ascii,
        Format::Json,
        Format::Latex,
        Format::Markdown,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Format::Text => "text",
            Format::Ascii => "ascii",
            Format::Json => "json",
            Format::Latex => "latex",
            Format::Markdown => "markdown",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An upper estimate of the bytes `format` prints for `polys`: a fixed cost per term (sign,
/// coefficient) and per factor, measured on long chains with room to spare (JSON spells
/// every factor as an object, about 145 bytes; text about 7). Closed forms are checked
/// against `derive --max-bytes` with it before anything is printed.
pub fn estimated_bytes<'p>(format: Format, polys: impl IntoIterator<Item = &'p Poly>) -> u64 {
    let (per_term, per_factor): (u64, u64) = match format {
        Format::Text => (48, 16),
        Format::Ascii => (48, 12),
        Format::Latex | Format::Markdown => (64, 24),
        Format::Json => (160, 200),
    };
    let mut bytes = 0u64;
    for p in polys {
        bytes = bytes
            .saturating_add(per_term.saturating_mul(p.len() as u64))
            .saturating_add(per_factor.saturating_mul(p.factor_count() as u64));
    }
    bytes
}

/// `1 link`, `6 links`: a document's count of links.
pub(crate) fn links_phrase(n: usize) -> String {
    if n == 1 {
        "1 link".to_owned()
    } else {
        format!("{n} links")
    }
}

/// How formulas are dressed, independent of what they are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Style {
    pub letters: Letters,
    pub document: Document,
    pub folding: Folding,
    /// Where Unicode text wraps (ASCII and the other formats never do).
    pub wrap: Wrap,
    /// Whether text, LaTeX and Markdown gather sums that share all but a rate.
    pub collect: Collect,
    /// What LaTeX labels start with after `eq:` (`eq:puma560:M-2-3`); none: `eq:M-2-3`.
    pub labels: Option<LabelPrefix>,
    /// The significant digits the coefficients were rounded to (`--digits`); none: exact.
    pub digits: Option<u32>,
    /// How wide LaTeX lines may be (`--columns`, `--line-width`).
    pub columns: Columns,
}

/// How wide a LaTeX line may be: a page's column, or a width of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Columns {
    /// One column: the standalone page's, or a fragment's for any one-column article
    /// ([`Columns::ONE_COLUMN`]).
    #[default]
    One,
    /// Two columns: a two-column standalone page, or a fragment's for a two-column article
    /// ([`Columns::TWO_COLUMN`]).
    Two,
    /// A line width of its own (`--line-width`); a standalone page takes it as its text width.
    Width(Ems),
}

impl Columns {
    /// A fragment's one-column line: `article`'s text width at 12 pt (390 pt), the narrowest
    /// of its 10, 11 and 12 point classes in ems (34.5, 32.9 and 32.5).
    pub const ONE_COLUMN: f64 = 32.5;
    /// A fragment's two-column line: `article`'s two-column 10 point page (229.5 pt), narrower
    /// than IEEEtran's (25.2 em) and acmart's (26.8 em).
    pub const TWO_COLUMN: f64 = 22.9;
    /// The standalone page's text width: 8.5 in less two 2 cm margins (500.484 pt) at 10.95 pt.
    pub const STANDALONE: f64 = 45.7;
    /// The standalone two-column page's column: (500.484 pt − 10 pt) / 2 at 10.95 pt.
    pub const STANDALONE_TWO: f64 = 22.39;
    /// The body font's size on the standalone page, in points.
    pub const STANDALONE_POINTS: f64 = 10.95;

    /// The line's width in ems of the body font, for `document`.
    pub fn line(self, document: Document) -> f64 {
        let standalone = document != Document::Equations;
        match (self, standalone) {
            (Columns::One, false) => Self::ONE_COLUMN,
            (Columns::One, true) => Self::STANDALONE,
            (Columns::Two, false) => Self::TWO_COLUMN,
            (Columns::Two, true) => Self::STANDALONE_TWO,
            (Columns::Width(w), _) => w.get(),
        }
    }
}

/// A LaTeX line width in ems of the body font, from 10 to [`Ems::MAX`], to a hundredth.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ems(u16);

/// A `--line-width` that is not one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadLineWidth;

impl fmt::Display for BadLineWidth {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "a line width is a number with a unit, em, pt, mm, cm or in (pt, mm, cm and in at a 10 pt body font), from 10em to {}em, such as 25.2em or 252pt",
            Ems::MAX
        )
    }
}

impl std::error::Error for BadLineWidth {}

impl Ems {
    pub const MAX: u16 = 120;

    /// `text` as a width: `25.2em`, or `252pt`, `8.9cm`, `89mm`, `3.5in` at a 10 pt body font.
    pub fn parse(text: &str) -> Result<Ems, BadLineWidth> {
        let text = text.trim();
        let split = text
            .find(|c: char| c.is_ascii_alphabetic())
            .ok_or(BadLineWidth)?;
        let (number, unit) = text.split_at(split);
        if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit() || b == b'.') {
            return Err(BadLineWidth);
        }
        let value: f64 = number.parse().map_err(|_| BadLineWidth)?;
        // TeX's points: 72.27 to the inch, 2.54 cm to the inch.
        let points_per = match unit {
            "em" => return Ems::new(value),
            "pt" => 1.0,
            "in" => 72.27,
            "cm" => 72.27 / 2.54,
            "mm" => 72.27 / 25.4,
            _ => return Err(BadLineWidth),
        };
        Ems::new(value * points_per / 10.0)
    }

    pub fn new(ems: f64) -> Result<Ems, BadLineWidth> {
        if ems.is_finite() && (10.0..=f64::from(Self::MAX)).contains(&ems) {
            // Within 1000..=12000 hundredths, so the cast is exact.
            Ok(Ems((ems * 100.0).round() as u16))
        } else {
            Err(BadLineWidth)
        }
    }

    pub fn get(self) -> f64 {
        f64::from(self.0) / 100.0
    }
}

/// A LaTeX label's prefix: 1 to [`LabelPrefix::MAX`] letters, digits, `.`, `_` or `-`, so
/// that no label it starts can break out of `\label{…}` or collide across the colon.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct LabelPrefix {
    bytes: [u8; LabelPrefix::MAX],
    len: u8,
}

/// A `--label-prefix` that is not one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadLabelPrefix;

impl fmt::Display for BadLabelPrefix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "a label prefix is 1 to {} ASCII letters, digits, '.', '_' or '-'",
            LabelPrefix::MAX
        )
    }
}

impl std::error::Error for BadLabelPrefix {}

impl LabelPrefix {
    pub const MAX: usize = 40;

    fn allowed(c: u8) -> bool {
        c.is_ascii_alphanumeric() || matches!(c, b'.' | b'_' | b'-')
    }

    /// The prefix `text`, if it is one.
    pub fn new(text: &str) -> Result<LabelPrefix, BadLabelPrefix> {
        if text.is_empty() || text.len() > Self::MAX || !text.bytes().all(Self::allowed) {
            return Err(BadLabelPrefix);
        }
        let mut bytes = [0; Self::MAX];
        bytes[..text.len()].copy_from_slice(text.as_bytes());
        Ok(LabelPrefix {
            bytes,
            len: text.len() as u8,
        })
    }

    /// A prefix made from a file's stem (`puma560` from `mechanisms/puma560.toml`): other
    /// characters become `-`, and it is cut to [`LabelPrefix::MAX`]; none if nothing is left.
    pub fn from_stem(stem: &str) -> Option<LabelPrefix> {
        let cleaned: String = stem
            .bytes()
            .map(|c| if Self::allowed(c) { c as char } else { '-' })
            .take(Self::MAX)
            .collect();
        let cleaned = cleaned.trim_matches('-');
        LabelPrefix::new(cleaned).ok()
    }

    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..usize::from(self.len)]).unwrap_or("")
    }
}

impl fmt::Debug for LabelPrefix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "LabelPrefix({:?})", self.as_str())
    }
}

impl Style {
    /// What LaTeX lines are broken by: the line's width, in ems of the body font.
    pub(crate) fn ruler(&self) -> latex::Ruler {
        latex::Ruler::new(self.columns.line(self.document))
    }

    /// The LaTeX label of `key` (`M-2-3`): `eq:puma560:M-2-3` with a prefix, else `eq:M-2-3`.
    pub fn label(&self, key: &str) -> String {
        match &self.labels {
            Some(p) => format!("eq:{}:{key}", p.as_str()),
            None => format!("eq:{key}"),
        }
    }

    /// The comment a LaTeX fragment opens with: what its preamble needs.
    pub fn fragment_header(&self) -> String {
        let labels = match &self.labels {
            Some(p) => format!("eq:{}:", p.as_str()),
            None => "eq:".to_owned(),
        };
        let rounded = match self.digits {
            Some(n) => format!("; coefficients rounded to {n} significant digits"),
            None => String::new(),
        };
        format!(
            "% dhomega {}: paste into a document whose preamble has \\usepackage{{amsmath}} and \\allowdisplaybreaks (long equations break across pages); labels start {labels}{rounded}\n",
            env!("CARGO_PKG_VERSION")
        )
    }
}

/// The letters of the formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Letters {
    /// The paper's Θ̇_i, s_i, c_i.
    #[default]
    Paper,
    /// The robotics style q̇_i, S_i, C_i.
    Robotics,
}

/// What LaTeX output is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Document {
    /// The equations alone, to paste into a paper.
    #[default]
    Equations,
    /// A complete document: title, DH table, the equations, the legend.
    Standalone,
    /// A complete document with a TikZ figure of the frames (`draw`'s, at q = 0) after the table.
    StandaloneWithFigure,
}

/// Which math markup a LaTeX-flavoured document is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Markup {
    /// amsmath, for papers.
    Latex,
    /// `$…$` and `$$…$$` in Markdown, for GitHub and Jupyter.
    Markdown,
}

/// Whether sums of angles are folded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Folding {
    /// Angle sums (s₂c₃ + c₂s₃ → s₂₃) and sin² + cos² = 1 folded: the default.
    #[default]
    Compact,
    /// Every component fully expanded.
    Expanded,
}

impl Document {
    /// Whether this is a whole document rather than the equations alone.
    pub fn standalone(self) -> bool {
        matches!(self, Document::Standalone | Document::StandaloneWithFigure)
    }
}

impl Style {
    pub fn compact(self) -> bool {
        self.folding == Folding::Compact
    }

    pub fn standalone(self) -> bool {
        self.document.standalone()
    }
}

/// A printed term: its coefficient, and its factors with powers.
pub type ShownTerm<'a> = (Rational, Vec<(FactorView<'a>, u32)>);

/// One component as printed: the polynomial itself, or its compact form, or either with the
/// terms that differ in one rate alone gathered (`−(Θ̇₂ + Θ̇₃) s₄`).
pub enum Shown<'a> {
    Plain(&'a Poly),
    Compact(Compact),
    Collected(Box<Collected<'a>>),
}

/// A component's terms gathered by what they share besides one rate: each printed term is
/// a group of `base`'s terms, and a group of two or more prints as ±(its rates) · the rest.
pub struct Collected<'a> {
    base: Shown<'a>,
    /// The base terms of each printed term, in print order.
    groups: Vec<Vec<usize>>,
    /// Per group: whether its sign was taken out, and its rates with their coefficients
    /// (empty for a term left alone).
    sums: Vec<(bool, Vec<(Rational, Atom)>)>,
}

/// A term's one rate and the factors besides it.
type RateAndRest<'a> = (Atom, Vec<(FactorView<'a>, u32)>);

/// Whether sums sharing everything but a rate are gathered (`−(Θ̇₂ + Θ̇₃) s₄`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Collect {
    /// Gathered, in text, LaTeX, Markdown and the page: the default.
    #[default]
    Rates,
    /// Every term on its own.
    Off,
}

/// A matrix's entries as printed (compact when `compact`), row by row.
pub(crate) fn cell_texts<R: AsRef<[Poly]>>(
    rows: &[R],
    compact: bool,
    notation: Notation,
    symbols: &Symbols,
) -> Vec<Vec<String>> {
    rows.iter()
        .map(|row| {
            row.as_ref()
                .iter()
                .map(|p| Shown::of(p, compact).text(notation, symbols))
                .collect()
        })
        .collect()
}

impl<'a> Shown<'a> {
    /// The compact form of `poly` when `compact`, else `poly`. A sum longer than
    /// [`MAX_COMPACT_TERMS`] is folded (in parts) only when it holds parameters (masses,
    /// inertias, lengths: the symbolic equations of motion a paper prints, where the parts
    /// are short); a long sum of numbers and joint variables is printed as it is.
    pub fn of(poly: &'a Poly, compact: bool) -> Shown<'a> {
        if compact && (poly.len() <= MAX_COMPACT_TERMS || poly.has_parameters()) {
            match Compact::new(poly) {
                Ok(c) => Shown::Compact(c),
                Err(_) => Shown::Plain(poly),
            }
        } else {
            Shown::Plain(poly)
        }
    }

    /// The same terms with those that differ in one rate alone gathered; `self` when no two do,
    /// or when the component has more than [`MAX_COMPACT_TERMS`] terms (the grouping compares
    /// terms pairwise, and a sum that long is read by no one).
    pub fn collected(self) -> Shown<'a> {
        if self.len() > MAX_COMPACT_TERMS {
            return self;
        }
        let (groups, sums) = {
            let terms: Vec<ShownTerm<'_>> = self.iter_terms().collect();
            // Each term's one rate (to the first power) and the factors besides it.
            let split: Vec<Option<RateAndRest<'_>>> = terms
                .iter()
                .map(|(_, factors)| {
                    let rates: Vec<usize> = (0..factors.len())
                        .filter(|&k| matches!(factors[k].0, FactorView::Atom(Atom::Rate(_))))
                        .collect();
                    match (rates.as_slice(), factors.len()) {
                        ([k], n) if n > 1 && factors[*k].1 == 1 => {
                            let FactorView::Atom(rate) = factors[*k].0 else {
                                return None;
                            };
                            let mut rest = factors.clone();
                            rest.remove(*k);
                            Some((rate, rest))
                        }
                        _ => None,
                    }
                })
                .collect();
            let mut taken = vec![false; terms.len()];
            let mut groups: Vec<Vec<usize>> = Vec::new();
            for i in 0..terms.len() {
                if taken[i] {
                    continue;
                }
                taken[i] = true;
                let mut group = vec![i];
                if let Some((_, rest)) = &split[i] {
                    for k in i + 1..terms.len() {
                        if !taken[k] && split[k].as_ref().is_some_and(|(_, r)| r == rest) {
                            taken[k] = true;
                            group.push(k);
                        }
                    }
                }
                groups.push(group);
            }
            let sums: Vec<(bool, Vec<(Rational, Atom)>)> = groups
                .iter()
                .map(|group| {
                    if group.len() < 2 {
                        return (false, Vec::new());
                    }
                    let negative = group.iter().all(|&k| terms[k].0.is_negative());
                    let inner = group
                        .iter()
                        .filter_map(|&k| {
                            let rate = split[k].as_ref()?.0;
                            let c = terms[k].0.clone();
                            Some((if negative { c.checked_neg().ok()? } else { c }, rate))
                        })
                        .collect();
                    (negative, inner)
                })
                .collect();
            (groups, sums)
        };
        if groups.iter().all(|g| g.len() == 1) {
            return self;
        }
        Shown::Collected(Box::new(Collected {
            base: self,
            groups,
            sums,
        }))
    }

    pub fn len(&self) -> usize {
        match self {
            Shown::Plain(p) => p.len(),
            Shown::Compact(c) => c.terms().len(),
            Shown::Collected(c) => c.groups.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The terms as (coefficient, factors with powers), in print order, one at a time.
    pub fn iter_terms(&self) -> Box<dyn Iterator<Item = ShownTerm<'_>> + '_> {
        match self {
            Shown::Plain(p) => Box::new(p.terms().map(|t| {
                let coef = t.coef();
                (
                    coef,
                    t.into_factors()
                        .map(|(a, k)| (FactorView::Atom(a), k))
                        .collect(),
                )
            })),
            Shown::Compact(c) => Box::new(c.terms().iter().map(|t| (t.coef.clone(), t.factors()))),
            Shown::Collected(c) => {
                let terms: Vec<ShownTerm<'_>> = c.base.iter_terms().collect();
                let minus_one = Rational::ONE.checked_neg().unwrap_or(Rational::ONE);
                let out: Vec<ShownTerm<'_>> = c
                    .groups
                    .iter()
                    .zip(&c.sums)
                    .map(|(group, (negative, inner))| {
                        if group.len() < 2 {
                            return terms[group[0]].clone();
                        }
                        let mut factors = vec![(FactorView::Sum(inner), 1)];
                        factors.extend(
                            terms[group[0]]
                                .1
                                .iter()
                                .filter(|(f, _)| !matches!(f, FactorView::Atom(Atom::Rate(_))))
                                .copied(),
                        );
                        (
                            if *negative {
                                minus_one.clone()
                            } else {
                                Rational::ONE
                            },
                            factors,
                        )
                    })
                    .collect();
                Box::new(out.into_iter())
            }
        }
    }

    /// The joints of the first angle sum the compact form printed, if any.
    pub fn first_angle_sum(&self) -> Option<Vec<(u32, i8)>> {
        match self {
            // A plain polynomial holds atoms only.
            Shown::Plain(_) => None,
            Shown::Collected(c) => c.base.first_angle_sum(),
            Shown::Compact(c) => c.terms().iter().find_map(|t| {
                t.factors().into_iter().find_map(|(f, _)| match f {
                    FactorView::ThetaSum(_, parts) => Some(parts.to_vec()),
                    FactorView::Atom(_) | FactorView::Sum(_) => None,
                })
            }),
        }
    }

    /// The text, and where its terms are (for wrapping it).
    pub fn text_spans(&self, notation: Notation, symbols: &Symbols) -> (String, TermSpans) {
        // About what a term prints, so that a long sum's text is not copied as it grows.
        let mut out = String::with_capacity(self.len().saturating_mul(48).min(1 << 24));
        let spans = self.write_spans(&mut out, notation, symbols, true);
        (out, spans.unwrap_or_default())
    }

    pub fn text(&self, notation: Notation, symbols: &Symbols) -> String {
        let mut out = String::new();
        let _ = self.write(&mut out, notation, symbols);
        out
    }

    /// Writes the terms in `notation`, one at a time.
    pub fn write(
        &self,
        out: &mut impl fmt::Write,
        notation: Notation,
        symbols: &Symbols,
    ) -> fmt::Result {
        self.write_spans(out, notation, symbols, false).map(drop)
    }

    /// [`Shown::write`], and where the terms are when `spans`.
    fn write_spans(
        &self,
        out: &mut impl fmt::Write,
        notation: Notation,
        symbols: &Symbols,
        spans: bool,
    ) -> Result<TermSpans, fmt::Error> {
        match self {
            Shown::Plain(p) => write_poly_spans(out, p, notation, symbols, spans),
            Shown::Compact(c) => write_terms_spans(
                out,
                c.terms().iter().map(|t| (t.coef.clone(), t.factors())),
                notation,
                symbols,
                spans,
            ),
            Shown::Collected(_) => {
                write_terms_spans(out, self.iter_terms(), notation, symbols, spans)
            }
        }
    }
}

impl Style {
    /// The notation of `format` in this style.
    pub fn notation(self, format: Format) -> Notation {
        match (format, self.letters == Letters::Robotics) {
            (Format::Ascii | Format::Json, _) => Notation::Ascii,
            (Format::Text, false) => Notation::Unicode,
            (Format::Text, true) => Notation::UnicodeQ,
            (Format::Latex | Format::Markdown, false) => Notation::Latex,
            (Format::Latex | Format::Markdown, true) => Notation::LatexQ,
        }
    }
}

/// The frame the printed vectors are expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Frame {
    /// ω_ii, in link frame i
    Link,
    /// ω_i, in the immobile base frame
    Base,
}

impl Frame {
    pub fn name(self) -> &'static str {
        match self {
            Frame::Link => "link",
            Frame::Base => "base",
        }
    }
}

/// Which rotational vector a report holds: ω_ii, or its time derivative ε_ii.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Vector {
    AngularVelocity,
    AngularAcceleration,
}

/// What to print: the mechanism, its derived vectors (index i − 1), which links,
/// the frame they are in, and the dependence that derived them.
pub struct Report<'a> {
    pub mechanism: &'a Mechanism,
    pub omegas: Vec<Vec3>,
    pub links: RangeInclusive<usize>,
    pub frame: Frame,
    pub method: Method,
    pub style: Style,
    pub vector: Vector,
}

impl Report<'_> {
    /// The symbol of link i's vector: ω₃₃ or ε₃₃ (ω₃, ε₃ in the base frame).
    pub fn label(&self, i: usize, notation: Notation) -> String {
        Preset::new(notation).vector(self.vector, i, self.frame)
    }

    fn selected(&self) -> impl Iterator<Item = (usize, &Vec3)> {
        self.links.clone().map(|i| (i, &self.omegas[i - 1]))
    }

    /// [`Report::shown`] with the sums that share all but a rate gathered when the style asks:
    /// what text, LaTeX and Markdown print (JSON and ASCII print every term).
    pub fn printed(&self) -> Vec<(usize, [Shown<'_>; 3])> {
        let collect = self.style.collect == Collect::Rates;
        self.shown()
            .into_iter()
            .map(|(i, c)| (i, if collect { c.map(Shown::collected) } else { c }))
            .collect()
    }

    /// The components of every selected link as printed: compact when the style asks.
    pub fn shown(&self) -> Vec<(usize, [Shown<'_>; 3])> {
        self.selected()
            .map(|(i, omega)| {
                (
                    i,
                    omega.each_ref().map(|p| Shown::of(p, self.style.compact())),
                )
            })
            .collect()
    }
}

/// [`render`] straight into `out`. Text and JSON are written as they are printed, so a
/// long chain's expansion is never held whole as text.
pub fn render_to(format: Format, report: &Report<'_>, out: &mut dyn io::Write) -> io::Result<()> {
    let notation = report.style.notation(format);
    match format {
        Format::Text | Format::Ascii => {
            let mut sink = IoSink {
                out,
                buffer: String::with_capacity(IoSink::CHUNK),
                error: None,
            };
            let formatted = omega::render_into(report, notation, &mut sink);
            match (formatted, sink.error.take()) {
                (_, Some(error)) => Err(error),
                (Err(fmt::Error), None) => Err(io::Error::other("the text could not be formatted")),
                (Ok(()), None) => sink.out.write_all(sink.buffer.as_bytes()),
            }
        }
        Format::Json => json::write(report, out),
        Format::Latex | Format::Markdown => out.write_all(render(format, report).as_bytes()),
    }
}

/// A `fmt::Write` over an `io::Write`: the many small pieces of a formula are gathered
/// into chunks, and the first I/O error is kept.
struct IoSink<'w> {
    out: &'w mut dyn io::Write,
    buffer: String,
    error: Option<io::Error>,
}

impl IoSink<'_> {
    const CHUNK: usize = 1 << 16;
}

impl fmt::Write for IoSink<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.buffer.push_str(s);
        if self.buffer.len() >= Self::CHUNK {
            if let Err(e) = self.out.write_all(self.buffer.as_bytes()) {
                self.error = Some(e);
                return Err(fmt::Error);
            }
            self.buffer.clear();
        }
        Ok(())
    }
}

/// Renders a report; the result ends with a newline.
pub fn render(format: Format, report: &Report<'_>) -> String {
    let notation = report.style.notation(format);
    match format {
        Format::Text | Format::Ascii => omega::text(report, notation),
        Format::Json => json::render(report),
        Format::Latex => omega::latex(report, notation, report.style.document),
        Format::Markdown => omega::markdown(report, notation),
    }
}

/// `--energy` in `format`: the rotational mass matrix M (T_rot = ½ Θ̇ᵀ M Θ̇).
pub fn render_energy(format: Format, report: &Report<'_>, m: &[Vec<Poly>]) -> String {
    energy::render(format, report, m)
}

/// `--jacobian` in `format`.
pub fn render_jacobian(format: Format, report: &Report<'_>, jacobians: &Jacobians) -> String {
    match jacobian::render(format, report, jacobians) {
        Some(text) => text,
        None => json::jacobian(report, jacobians),
    }
}

/// `--form nested` in `format`; `None` for JSON, which has no nested form.
pub fn render_nested(
    format: Format,
    report: &Report<'_>,
    program: &crate::derive::Program,
) -> Option<String> {
    let notation = report.style.notation(format);
    match format {
        Format::Text | Format::Ascii | Format::Latex => {
            Some(nested::render(report, program, notation, Markup::Latex))
        }
        Format::Markdown => Some(nested::render(report, program, notation, Markup::Markdown)),
        Format::Json => None,
    }
}

/// `--steps` in `format` (text, LaTeX or Markdown); `None` for formats that have no steps.
pub fn render_steps(
    format: Format,
    mech: &Mechanism,
    steps: &[crate::derive::Step],
    style: Style,
) -> Option<String> {
    let notation = style.notation(format);
    match format {
        Format::Text => Some(steps::text(mech, steps, notation, style)),
        Format::Latex => Some(steps::latex(
            mech,
            steps,
            notation,
            Markup::Latex,
            style.document,
            style,
        )),
        Format::Markdown => Some(steps::latex(
            mech,
            steps,
            notation,
            Markup::Markdown,
            Document::Equations,
            style,
        )),
        Format::Ascii | Format::Json => None,
    }
}
