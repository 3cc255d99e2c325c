//! `dhomega derive`: which quantity, in which form and format; refused combinations; the output.

use std::io::Write;
use std::ops::RangeInclusive;
use std::time::Instant;

use super::{Conflict, Error, NESTED_OR_MORE, budget, selected_links};
use crate::algebra::Poly;
use crate::derive::{self, DeriveError, Method, Vec3};
use crate::mechanism::Mechanism;
use crate::render::{self, Columns, Document, Format, Frame, Report, Style, Vector};

/// What `derive` derives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Quantity {
    /// ω_ii (or ω_i with `--frame base`).
    #[default]
    AngularVelocity,
    /// ε_ii = dω_ii/dt, with the joint accelerations as atoms (`--acceleration`).
    AngularAcceleration,
    /// The angular Jacobians J_i with ω_ii = J_i Θ̇ (`--jacobian`).
    Jacobian,
    /// The rotational kinetic energy as the mass matrix M (`--energy`).
    MassMatrix,
    /// A_i, T_0,i, the origins and the centres of mass in the base frame (`--position`).
    Position,
    /// The linear velocities of the origins and the centres of mass (`--velocity`).
    Velocity,
    /// Lagrange's equations: T, V, M, C, G and τ (`--dynamics`).
    Dynamics,
    /// The regressor Y of τ = Y π, π the barycentric parameters (`--regressor`).
    Regressor,
    /// The base parameters β and the base regressor of τ = Y_b β (`--base-parameters`).
    BaseParameters,
}

impl Quantity {
    pub const ALL: [Quantity; 9] = [
        Quantity::AngularVelocity,
        Quantity::AngularAcceleration,
        Quantity::Jacobian,
        Quantity::MassMatrix,
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Dynamics,
        Quantity::Regressor,
        Quantity::BaseParameters,
    ];

    /// The flag that asks for it, as conflict messages name it.
    pub fn flag(self) -> &'static str {
        match self {
            Quantity::AngularVelocity => "the angular velocity",
            Quantity::AngularAcceleration => "--acceleration",
            Quantity::Jacobian => "--jacobian",
            Quantity::MassMatrix => "--energy",
            Quantity::Position => "--position",
            Quantity::Velocity => "--velocity",
            Quantity::Dynamics => "--dynamics",
            Quantity::Regressor => "--regressor",
            Quantity::BaseParameters => "--base-parameters",
        }
    }
}

/// How the quantity is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Form {
    /// Every component as one expanded polynomial (compact notation unless --no-compact)
    #[default]
    Closed,
    /// Named intermediate quantities link by link (sizes grow linearly)
    Nested,
    /// The recursion link by link as the paper's Section 4 shows it (the same as --steps)
    Steps,
}

impl Form {
    pub const ALL: [Form; 3] = [Form::Closed, Form::Nested, Form::Steps];

    fn flag(self) -> &'static str {
        match self {
            Form::Closed => "--form closed",
            Form::Nested => "--form nested",
            Form::Steps => "--steps",
        }
    }
}

/// One part of the equations of motion that `--dynamics` can print.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The kinetic energy T.
    Kinetic,
    /// The potential energy V.
    Potential,
    /// The mass matrix M.
    Mass,
    /// The Coriolis matrix C.
    Coriolis,
    /// The gravity vector G.
    Gravity,
    /// The drive train's friction F (printed only where the file has one).
    Friction,
    /// τ, fully expanded.
    Torque,
}

impl Part {
    const ALL: [Part; 7] = [
        Part::Kinetic,
        Part::Potential,
        Part::Mass,
        Part::Coriolis,
        Part::Gravity,
        Part::Friction,
        Part::Torque,
    ];

    /// Its bit in [`Parts`].
    fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Its name in `--parts`.
    pub fn name(self) -> &'static str {
        match self {
            Part::Kinetic => "T",
            Part::Potential => "V",
            Part::Mass => "M",
            Part::Coriolis => "C",
            Part::Gravity => "G",
            Part::Friction => "F",
            Part::Torque => "tau",
        }
    }
}

/// Every part's bit.
const ALL_PARTS: u8 = (1 << Part::ALL.len()) - 1;

/// Which parts `--dynamics` prints: by default what a paper prints (M, C, G and F, with τ
/// written by reference to them) in text, LaTeX and Markdown, and every part in ASCII and
/// JSON, which programs read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Parts(Option<u8>);

/// A `--parts` list that names no part.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownPart(pub String);

impl std::fmt::Display for UnknownPart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "unknown part {:?}: the parts are M, C, G, F, tau, T and V (or all), separated by commas",
            self.0
        )
    }
}

impl std::error::Error for UnknownPart {}

impl Parts {
    /// The default of the format.
    pub const DEFAULT: Parts = Parts(None);

    /// Every part.
    pub fn all() -> Parts {
        Parts(Some(ALL_PARTS))
    }

    /// A `--parts` list: `M,C,G`, `tau`, `all`; order and repetition do not matter.
    pub fn parse(text: &str) -> Result<Parts, UnknownPart> {
        let mut bits = 0u8;
        for word in text.split(',').map(str::trim) {
            if word == "all" {
                bits |= ALL_PARTS;
                continue;
            }
            let part = Part::ALL
                .into_iter()
                .find(|p| p.name() == word || (*p == Part::Torque && word == "τ"))
                .ok_or_else(|| UnknownPart(word.to_owned()))?;
            bits |= part.bit();
        }
        Ok(Parts(Some(bits)))
    }

    /// Whether `part` is printed in `format`.
    pub fn has(self, part: Part, format: Format) -> bool {
        let bits = self.0.unwrap_or(match format {
            Format::Ascii | Format::Json => ALL_PARTS,
            Format::Text | Format::Latex | Format::Markdown => {
                Part::Mass.bit() | Part::Coriolis.bit() | Part::Gravity.bit() | Part::Friction.bit()
            }
        });
        bits & part.bit() != 0
    }

    /// Whether the list was given (`--parts`).
    pub fn given(self) -> bool {
        self.0.is_some()
    }
}

/// Options of `dhomega derive`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeriveOptions {
    pub quantity: Quantity,
    pub form: Form,
    pub format: Format,
    pub links: Option<String>,
    pub max_terms: usize,
    pub method: Method,
    pub frame: Frame,
    pub style: Style,
    /// The most bytes a closed form may print ([`render::estimated_bytes`], checked before
    /// anything is printed).
    pub max_bytes: u64,
    /// The parts `--dynamics` prints.
    pub parts: Parts,
}

/// The default of `--max-bytes`: 1 GiB.
pub const DEFAULT_MAX_BYTES: u64 = 1 << 30;

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            quantity: Quantity::default(),
            form: Form::default(),
            format: Format::Text,
            links: None,
            max_terms: derive::DEFAULT_MAX_TERMS,
            method: Method::Dependence20,
            frame: Frame::Link,
            style: Style::default(),
            max_bytes: DEFAULT_MAX_BYTES,
            parts: Parts::DEFAULT,
        }
    }
}

fn method_flag(method: Method) -> &'static str {
    match method {
        Method::Dependence20 => "--method 20",
        Method::Dependence13 => "--method 13",
        Method::Classic => "--method classic",
    }
}

fn format_flag(format: Format) -> &'static str {
    match format {
        Format::Text => "--format text",
        Format::Ascii => "--format ascii",
        Format::Json => "--format json",
        Format::Latex => "--format latex",
        Format::Markdown => "--format markdown",
    }
}

impl DeriveOptions {
    /// Refuses a combination of options that makes no sense, before any work, naming both.
    pub fn check(&self) -> Result<(), Conflict> {
        let conflict = |option, with, why| Err(Conflict { option, with, why });
        if self.style.standalone() && self.format != Format::Latex {
            return conflict(
                "--standalone",
                format_flag(self.format),
                "a standalone document is LaTeX: add --format latex",
            );
        }
        if !matches!(self.format, Format::Latex | Format::Markdown) {
            let option = match self.style.columns {
                Columns::One => None,
                Columns::Two => Some("--columns"),
                Columns::Width(_) => Some("--line-width"),
            };
            if let Some(option) = option {
                return conflict(
                    option,
                    format_flag(self.format),
                    "it breaks LaTeX and Markdown lines; text wraps at --width",
                );
            }
        }
        if self.frame == Frame::Base && self.method != Method::Dependence20 {
            return conflict(
                method_flag(self.method),
                "--frame base",
                "base-frame vectors are derived by dependence (6) alone",
            );
        }
        match self.form {
            Form::Closed => {}
            Form::Nested | Form::Steps => {
                let form = self.form.flag();
                if self.quantity != Quantity::AngularVelocity {
                    return conflict(
                        form,
                        self.quantity.flag(),
                        "it is the recursion of ω_ii itself; drop one of them",
                    );
                }
                if self.method != Method::Dependence20 {
                    return conflict(
                        form,
                        method_flag(self.method),
                        "it is the recursion of dependence (20)",
                    );
                }
                if self.frame == Frame::Base {
                    return conflict(form, "--frame base", "it works in link frames");
                }
                if self.form == Form::Nested && !self.style.compact() {
                    return conflict(
                        "--no-compact",
                        form,
                        "the nested form has no angle sums to fold",
                    );
                }
                match (self.form, self.format) {
                    (Form::Nested, Format::Json) => {
                        return conflict(
                            form,
                            "--format json",
                            "the nested form is printed as text, ascii, latex or markdown",
                        );
                    }
                    (Form::Steps, Format::Json | Format::Ascii) => {
                        return conflict(
                            form,
                            format_flag(self.format),
                            "the steps are printed as text, latex or markdown",
                        );
                    }
                    _ => {}
                }
            }
        }
        // The quantities of the link-frame kinetics, printed as sheets of named entries.
        let kinetic = matches!(
            self.quantity,
            Quantity::Position
                | Quantity::Velocity
                | Quantity::Dynamics
                | Quantity::Regressor
                | Quantity::BaseParameters
        );
        if self.style.digits.is_some() {
            if !kinetic {
                return conflict(
                    "--digits",
                    self.quantity.flag(),
                    "it rounds the numbers of --position, --velocity, --dynamics, --regressor and --base-parameters",
                );
            }
            if self.format == Format::Json {
                return conflict(
                    "--digits",
                    "--format json",
                    "JSON holds the exact values a program reads",
                );
            }
        }
        if self.parts.given() && self.quantity != Quantity::Dynamics {
            return conflict(
                "--parts",
                self.quantity.flag(),
                "the parts are those of the equations of motion: add --dynamics",
            );
        }
        if kinetic && self.method != Method::Dependence20 {
            return conflict(
                method_flag(self.method),
                self.quantity.flag(),
                "positions, velocities and dynamics are derived by the link-frame recursions of dependence (20)",
            );
        }
        match (self.quantity, self.frame) {
            (Quantity::Position, Frame::Base) => {
                return conflict(
                    "--position",
                    "--frame base",
                    "positions print both frames already: A_i link by link, T_0,i, p_i and p̄_i in the base frame",
                );
            }
            (
                q @ (Quantity::Dynamics | Quantity::Regressor | Quantity::BaseParameters),
                Frame::Base,
            ) => {
                return conflict(
                    q.flag(),
                    "--frame base",
                    "the equations of motion are in the joint variables and belong to no frame",
                );
            }
            _ => {}
        }
        if self.quantity == Quantity::MassMatrix && self.frame == Frame::Base {
            return conflict(
                "--energy",
                "--frame base",
                "the energy is ½ Σ ω_iiᵀ I_i ω_ii, from link-frame vectors",
            );
        }
        Ok(())
    }
}

/// What the derivation cost: `--stats` prints it on standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    pub links: usize,
    pub size: Size,
    pub seconds: f64,
}

/// The size of what was derived.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Size {
    Monomials(usize),
    Statements(usize),
}

impl Stats {
    /// The line `--stats` prints; `benches/compare/compare.py` reads it.
    pub fn line(&self) -> String {
        let size = match self.size {
            Size::Monomials(n) => format!("{n} monomials"),
            Size::Statements(n) => format!("{n} statements"),
        };
        format!(
            "stats: {} links, {size} in all, derived in {:.6} s\n",
            self.links, self.seconds
        )
    }
}

/// What `derive` prints. A closed form stays polynomials until it is written, and is
/// printed straight into the writer: a long chain's expansion is never held as text.
pub struct Output<'m> {
    body: Body<'m>,
    stats: Stats,
}

enum Body<'m> {
    Text(String),
    Closed(Report<'m>, Format),
}

impl Output<'_> {
    /// Writes the whole output to `out`.
    pub fn write_to(&self, out: &mut dyn Write) -> std::io::Result<()> {
        match &self.body {
            Body::Text(text) => out.write_all(text.as_bytes()),
            Body::Closed(report, format) => render::render_to(*format, report, out),
        }
    }

    pub fn into_string(self) -> String {
        match self.body {
            Body::Text(text) => text,
            Body::Closed(report, format) => render::render(format, &report),
        }
    }

    pub fn stats(&self) -> Stats {
        self.stats
    }
}

/// Runs `derive` on a loaded mechanism and returns the whole output.
pub fn derive(mech: &Mechanism, options: &DeriveOptions) -> Result<String, Error> {
    derive_output(mech, options).map(Output::into_string)
}

/// The components of the selected links' vectors.
fn selected<'v>(vectors: &'v [Vec3], links: &RangeInclusive<usize>) -> Vec<&'v Poly> {
    links.clone().flat_map(|i| vectors[i - 1].iter()).collect()
}

fn monomials(vectors: &[Vec3]) -> usize {
    vectors.iter().flat_map(|w| w.iter().map(|p| p.len())).sum()
}

/// ω of links 1..=`upto` by `options`' method, in its frame.
fn omegas(mech: &Mechanism, upto: usize, options: &DeriveOptions) -> Result<Vec<Vec3>, Error> {
    match options.frame {
        Frame::Link => derive::omegas_by(options.method, mech, upto, options.max_terms).map_err(
            budget(match options.quantity {
                Quantity::AngularVelocity => NESTED_OR_MORE,
                Quantity::MassMatrix => "raise --max-terms; the mass matrix has no nested form yet",
                _ => "raise --max-terms; the nested form, linear in the links, is for ω_ii itself",
            }),
        ),
        Frame::Base => derive::omegas_base(mech, upto, options.max_terms).map_err(budget(
            "raise --max-terms: base-frame vectors are products of whole blocks and have no nested form; ω_ii in link frames (the default) grows far slower",
        )),
    }
}

/// `dhomega derive`: the options are checked, then everything is derived before anything is
/// printed, so an error never leaves half an answer behind.
pub fn derive_output<'m>(
    mech: &'m Mechanism,
    options: &DeriveOptions,
) -> Result<Output<'m>, Error> {
    options.check().map_err(Error::Conflict)?;
    let links = selected_links(options.links.as_deref(), mech)?;
    if options.style.document == Document::StandaloneWithFigure {
        // Refused here rather than left out of the document: a chain too long to draw.
        crate::draw::figure_at_rest(mech).map_err(Error::Draw)?;
    }
    let started = Instant::now();
    let report = |omegas, links: RangeInclusive<usize>, vector| Report {
        mechanism: mech,
        omegas,
        links,
        frame: options.frame,
        method: options.method,
        style: options.style,
        vector,
    };
    let upto = *links.end();
    // The derivation's time is taken when its result is first checked against --max-bytes,
    // so --stats reports the derivation alone (benches/compare/ reads it).
    let derived = std::cell::Cell::new(None);
    let fits = |polys: Vec<&Poly>| {
        if derived.get().is_none() {
            derived.set(Some(started.elapsed()));
        }
        let estimate = render::estimated_bytes(options.format, polys);
        if estimate > options.max_bytes {
            return Err(Error::TooMuchOutput {
                estimate,
                limit: options.max_bytes,
                help: match options.format {
                    Format::Json => {
                        "JSON spells every factor as an object: --format text or ascii prints the same in a twentieth of the bytes; or raise --max-bytes"
                    }
                    _ => {
                        "print fewer links (--links), use --form nested for ω_ii, or raise --max-bytes"
                    }
                },
            });
        }
        Ok(())
    };
    let (body, size) = match options.form {
        Form::Steps => {
            let steps = derive::steps(mech, upto, options.max_terms).map_err(budget(
                "raise --max-terms, or show fewer links (--links); --form nested grows linearly",
            ))?;
            let shown: Vec<_> = steps
                .into_iter()
                .filter(|s| links.contains(&s.link))
                .collect();
            let size = shown
                .iter()
                .flat_map(|s| s.omega.iter().map(|p| p.len()))
                .sum();
            // The steps print each link's block, row vector and product.
            fits(
                shown
                    .iter()
                    .flat_map(|s| s.block.iter().flatten().chain(&s.row).chain(&s.omega))
                    .collect(),
            )?;
            let text = render::render_steps(options.format, mech, &shown, options.style)
                .ok_or(Error::Internal("--steps has no form in this format"))?;
            (Body::Text(text), Size::Monomials(size))
        }
        Form::Nested => {
            let program = derive::nested(mech, upto).map_err(|e| Error::Derive(e.into()))?;
            let size = Size::Statements(program.statements().len());
            let text = render::render_nested(
                options.format,
                &report(Vec::new(), links, Vector::AngularVelocity),
                &program,
            )
            .ok_or(Error::Internal("--form nested has no form in this format"))?;
            (Body::Text(text), size)
        }
        Form::Closed => match options.quantity {
            Quantity::AngularVelocity => {
                let omegas = omegas(mech, upto, options)?;
                let size = Size::Monomials(monomials(&omegas));
                fits(selected(&omegas, &links))?;
                let report = report(omegas, links, Vector::AngularVelocity);
                (Body::Closed(report, options.format), size)
            }
            Quantity::AngularAcceleration => {
                let omegas = omegas(mech, upto, options)?;
                let epsilons = derive::accelerations(mech, &omegas, options.max_terms)
                    .map_err(budget(
                        "raise --max-terms; the nested form, linear in the links, is for ω_ii itself",
                    ))?;
                let size = Size::Monomials(monomials(&epsilons));
                fits(selected(&epsilons, &links))?;
                let report = report(epsilons, links, Vector::AngularAcceleration);
                (Body::Closed(report, options.format), size)
            }
            Quantity::Jacobian => {
                let omegas = omegas(mech, upto, options)?;
                // The linear rows: the Jacobian of the origin's velocity, by the link-frame
                // recursion, turned into the base frame with --frame base.
                let motions = derive::kinematics::velocities(mech, upto, options.max_terms)
                    .map_err(budget("raise --max-terms, or print fewer links (--links)"))?;
                let velocities: Vec<Vec3> = match options.frame {
                    Frame::Link => motions.iter().map(|m| m.velocity.clone()).collect(),
                    Frame::Base => derive::kinematics::base_velocities(
                        mech,
                        &motions,
                        options.max_terms,
                    )
                    .map_err(budget(
                        "raise --max-terms: base-frame vectors are products of whole blocks; the link frames (the default) grow far slower",
                    ))?
                    .into_iter()
                    .map(|(_, v, _)| v)
                    .collect(),
                };
                let jacobians = links
                    .clone()
                    .map(|i| {
                        let [vx, vy, vz] = derive::jacobian(&velocities[i - 1], mech.len())?;
                        let [wx, wy, wz] = derive::jacobian(&omegas[i - 1], mech.len())?;
                        Ok((i, [vx, vy, vz, wx, wy, wz]))
                    })
                    .collect::<Result<Vec<_>, DeriveError>>()
                    .map_err(Error::Derive)?;
                let size = jacobians
                    .iter()
                    .flat_map(|(_, j)| j.iter().flatten().map(|p| p.len()))
                    .sum();
                fits(
                    jacobians
                        .iter()
                        .flat_map(|(_, j)| j.iter().flatten())
                        .collect(),
                )?;
                let report = report(omegas, links, Vector::AngularVelocity);
                let text = render::render_jacobian(options.format, &report, &jacobians);
                (Body::Text(text), Size::Monomials(size))
            }
            Quantity::Position => {
                let placements = derive::kinematics::placements(mech, upto, options.max_terms)
                    .map_err(budget("raise --max-terms, or print fewer links (--links)"))?;
                let size = placements.iter().map(placement_terms).sum();
                let shown: Vec<_> = placements
                    .iter()
                    .filter(|p| links.contains(&p.link))
                    .collect();
                // The tool frame, when the file has a `[tool]` and the last link is shown.
                let tool = match placements.last() {
                    Some(last) if links.contains(&mech.len()) => {
                        derive::kinematics::tool_placement(mech, last).map_err(Error::Derive)?
                    }
                    _ => None,
                };
                let sheet = position_sheet(mech, &shown, tool.as_ref(), options.style);
                fits(sheet.polys())?;
                (
                    Body::Text(render_sheet(options.format, &sheet)?),
                    Size::Monomials(size),
                )
            }
            Quantity::Velocity => {
                let motions = derive::kinematics::velocities(mech, upto, options.max_terms)
                    .map_err(budget("raise --max-terms, or print fewer links (--links)"))?;
                // The base frame's placements, derived once for the links and the tool.
                let base_help = "raise --max-terms: base-frame vectors are products of whole blocks; the link frames (the default) grow far slower";
                let placements = match options.frame {
                    Frame::Link => None,
                    Frame::Base => Some(
                        derive::kinematics::placements(mech, upto, options.max_terms)
                            .map_err(budget(base_help))?,
                    ),
                };
                let based = match &placements {
                    None => None,
                    Some(p) => Some(
                        derive::kinematics::base_velocities_in(&motions, p, options.max_terms)
                            .map_err(budget(base_help))?,
                    ),
                };
                let vectors: Vec<(usize, &Vec3, &Vec3)> = match &based {
                    None => motions
                        .iter()
                        .map(|m| (m.link, &m.velocity, &m.com_velocity))
                        .collect(),
                    Some(b) => b.iter().map(|(i, v, c)| (*i, v, c)).collect(),
                };
                let size = vectors
                    .iter()
                    .map(|(_, v, c)| monomials(&[(*v).clone(), (*c).clone()]))
                    .sum();
                let shown: Vec<_> = vectors
                    .into_iter()
                    .filter(|(i, _, _)| links.contains(i))
                    .collect();
                // The tool frame's origin, when the file has a `[tool]` and the last link is
                // shown.
                let tool = match motions.last() {
                    Some(last) if links.contains(&mech.len()) => {
                        let rotation = placements
                            .as_ref()
                            .and_then(|p| p.last())
                            .map(|p| &p.base_rotation);
                        derive::kinematics::tool_velocity(mech, last, rotation)
                            .map_err(Error::Derive)?
                    }
                    _ => None,
                };
                let mut sheet = velocity_sheet(mech, &shown, options.frame, options.style);
                if let Some(v) = &tool {
                    sheet.sections.push(Section {
                        key: "tool",
                        heading: match options.frame {
                            Frame::Link => "the velocity of the tool frame's origin ([tool]), in the tool frame",
                            Frame::Base => "the velocity of the tool frame's origin ([tool]), in the base frame",
                        },
                        heading_latex: match options.frame {
                            Frame::Link => "The velocity of the tool frame's origin (\\texttt{[tool]}), in the tool frame",
                            Frame::Base => "The velocity of the tool frame's origin (\\texttt{[tool]}), in the base frame",
                        },
                        heading_ascii: match options.frame {
                            Frame::Link => "the velocity of the tool frame's origin ([tool]), in the tool frame",
                            Frame::Base => "the velocity of the tool frame's origin ([tool]), in the base frame",
                        },
                        items: vec![Item {
                            name: Name::ToolVelocity(options.frame),
                            shape: Shape::Vector(v),
                        }],
                    });
                }
                fits(sheet.polys())?;
                (
                    Body::Text(render_sheet(options.format, &sheet)?),
                    Size::Monomials(size),
                )
            }
            Quantity::Dynamics => {
                let dynamics = derive::dynamics::lagrange(mech, options.max_terms).map_err(
                    budget("raise --max-terms: the equations of motion need every link, whatever --links prints (a nested Newton–Euler form, linear in the links, is not there yet)"),
                )?;
                let size = dynamics_terms(&dynamics);
                let sheet = dynamics_sheet(
                    mech,
                    &dynamics,
                    &links,
                    options.style,
                    options.parts,
                    options.format,
                );
                fits(sheet.polys())?;
                (
                    Body::Text(render_sheet(options.format, &sheet)?),
                    Size::Monomials(size),
                )
            }
            Quantity::Regressor => {
                let r = derive::dynamics::regressor(mech, options.max_terms).map_err(budget(
                    "raise --max-terms: the regressor needs every link, whatever --links prints",
                ))?;
                let size = r.y.iter().flatten().map(Poly::len).sum();
                let sheet = regressor_sheet(mech, &r, &links, options.style);
                fits(sheet.polys())?;
                (
                    Body::Text(render_sheet(options.format, &sheet)?),
                    Size::Monomials(size),
                )
            }
            Quantity::BaseParameters => {
                let b = derive::dynamics::base_parameters(mech, options.max_terms).map_err(
                    budget("raise --max-terms: the base parameters need the whole regressor"),
                )?;
                let size = b.y.iter().flatten().map(Poly::len).sum();
                let sheet = base_sheet(mech, &b, &links, options.style);
                fits(sheet.polys())?;
                (
                    Body::Text(render_sheet(options.format, &sheet)?),
                    Size::Monomials(size),
                )
            }
            Quantity::MassMatrix => {
                // M needs every link's ω, whichever rows and columns are printed.
                let all = omegas(mech, mech.len(), options)?;
                let m = derive::mass_matrix(mech, &all, options.max_terms).map_err(budget(
                    "raise --max-terms; the mass matrix has no nested form yet",
                ))?;
                let size = m.iter().flatten().map(|p| p.len()).sum();
                fits(
                    m.iter()
                        .enumerate()
                        .filter(|(j, _)| links.contains(&(j + 1)))
                        .flat_map(|(j, row)| {
                            row.iter()
                                .enumerate()
                                .skip(j)
                                .filter(|(k, _)| links.contains(&(k + 1)))
                                .map(|(_, p)| p)
                        })
                        .collect(),
                )?;
                let report = report(all, links, Vector::AngularVelocity);
                let text = render::render_energy(options.format, &report, &m);
                (Body::Text(text), Size::Monomials(size))
            }
        },
    };
    Ok(Output {
        body,
        stats: Stats {
            links: upto,
            size,
            seconds: derived
                .get()
                .unwrap_or_else(|| started.elapsed())
                .as_secs_f64(),
        },
    })
}

fn placement_terms(p: &derive::kinematics::Placement) -> usize {
    p.base_rotation
        .iter()
        .flatten()
        .chain(&p.origin)
        .chain(&p.com)
        .map(Poly::len)
        .sum()
}

fn dynamics_terms(d: &derive::dynamics::Dynamics) -> usize {
    d.kinetic.len()
        + d.potential.len()
        + d.mass.iter().flatten().map(Poly::len).sum::<usize>()
        + d.coriolis.iter().flatten().map(Poly::len).sum::<usize>()
        + d.gravity.iter().map(Poly::len).sum::<usize>()
        + d.friction.iter().map(Poly::len).sum::<usize>()
        + d.torque.iter().map(Poly::len).sum::<usize>()
}

use render::sheet::{Closing, Item, Name, Section, Shape, Sheet};

fn position_sheet<'a>(
    mech: &'a Mechanism,
    shown: &[&'a derive::kinematics::Placement],
    tool: Option<&'a (derive::Mat3, Vec3)>,
    style: Style,
) -> Sheet<'a> {
    let modified = mech.convention() == crate::mechanism::Convention::Modified;
    let item = |name, shape| Item { name, shape };
    let mut sheet = Sheet {
        mechanism: mech,
        quantity: "position",
        what: "positions: A_i = [B_i t_i; 0 1] link by link, R0_i of T_0,i, the origins p_i and the centres of mass p̄_i in the base frame",
        what_ascii: "positions: A_i = [B_i t_i; 0 1] link by link, R0_i of T_0,i, the origins p_i and the centres of mass pc_i in the base frame",
        what_latex: "Positions: $A_i$ (its rotation block and its translation $t_i$) link by link, the rotation ${}^{0}R_i$ of $T_{0,i}$, the origins $p_i$ and the centres of mass $\\bar{p}_i$ in the base frame",
        sections: vec![
            Section {
                key: "transforms",
                heading: "A_i: its rotation block and its translation t_i (O_i in frame i − 1)",
                heading_latex: "$A_i$: its rotation block and its translation $t_i$ ($O_i$ in frame $i-1$)",
                heading_ascii: "A_i: its rotation block and its translation t_i (O_i in frame i-1)",
                items: shown
                    .iter()
                    .flat_map(|p| {
                        [
                            item(Name::Rotation(p.link, modified), Shape::Matrix(&p.rotation)),
                            item(Name::Translation(p.link), Shape::Vector(&p.translation)),
                        ]
                    })
                    .collect(),
            },
            Section {
                key: "base_rotations",
                heading: "the rotation of T_0,i = A_1 ⋯ A_i",
                heading_latex: "The rotation of $T_{0,i} = A_1 \\cdots A_i$",
                heading_ascii: "the rotation of T_0,i = A_1 ... A_i",
                items: shown
                    .iter()
                    .map(|p| item(Name::BaseRotation(p.link), Shape::Matrix(&p.base_rotation)))
                    .collect(),
            },
            Section {
                key: "origins",
                heading: "the origin O_i in the base frame (the translation of T_0,i)",
                heading_latex: "The origin $O_i$ in the base frame (the translation of $T_{0,i}$)",
                heading_ascii: "the origin O_i in the base frame (the translation of T_0,i)",
                items: shown
                    .iter()
                    .map(|p| item(Name::Origin(p.link), Shape::Vector(&p.origin)))
                    .collect(),
            },
            Section {
                key: "centres_of_mass",
                heading: "the centre of mass of link i in the base frame",
                heading_latex: "The centre of mass of link $i$ in the base frame",
                heading_ascii: "the centre of mass of link i in the base frame",
                items: shown
                    .iter()
                    .map(|p| item(Name::ComPosition(p.link), Shape::Vector(&p.com)))
                    .collect(),
            },
        ],
        closing: None,
        style,
    };
    if let Some((rotation, origin)) = tool {
        sheet.sections.push(Section {
            key: "tool",
            heading: "the tool frame ([tool] in frame n) in the base frame",
            heading_latex: "The tool frame (\\texttt{[tool]} in frame $n$) in the base frame",
            heading_ascii: "the tool frame ([tool] in frame n) in the base frame",
            items: vec![
                item(Name::ToolRotation, Shape::Matrix(rotation)),
                item(Name::ToolOrigin, Shape::Vector(origin)),
            ],
        });
    }
    sheet
}

fn velocity_sheet<'a>(
    mech: &'a Mechanism,
    shown: &[(usize, &'a Vec3, &'a Vec3)],
    frame: Frame,
    style: Style,
) -> Sheet<'a> {
    Sheet {
        mechanism: mech,
        quantity: "velocity",
        what: match frame {
            Frame::Link => {
                "linear velocities of the origin O_i (v_ii) and the centre of mass (v̄_ii) of link i in its own frame"
            }
            Frame::Base => {
                "linear velocities of the origin O_i (v_i) and the centre of mass (v̄_i) of link i in the base frame"
            }
        },
        what_ascii: match frame {
            Frame::Link => {
                "linear velocities of the origin O_i (v_i) and the centre of mass (vc_i) of link i in its own frame"
            }
            Frame::Base => {
                "linear velocities of the origin O_i (v0_i) and the centre of mass (vc0_i) of link i in the base frame"
            }
        },
        what_latex: match frame {
            Frame::Link => {
                "Linear velocities of the origin $O_i$ ($v_{i,i}$) and the centre of mass ($\\bar{v}_{i,i}$) of link $i$ in its own frame"
            }
            Frame::Base => {
                "Linear velocities of the origin $O_i$ (${}^{0}v_{i}$) and the centre of mass (${}^{0}\\bar{v}_{i}$) of link $i$ in the base frame"
            }
        },
        sections: vec![
            Section {
                key: "origins",
                heading: "the velocity of the frame origin O_i",
                heading_latex: "The velocity of the frame origin $O_i$",
                heading_ascii: "the velocity of the frame origin O_i",
                items: shown
                    .iter()
                    .map(|(i, v, _)| Item {
                        name: Name::Velocity(*i, frame),
                        shape: Shape::Vector(v),
                    })
                    .collect(),
            },
            Section {
                key: "centres_of_mass",
                heading: "the velocity of the centre of mass",
                heading_latex: "The velocity of the centre of mass",
                heading_ascii: "the velocity of the centre of mass",
                items: shown
                    .iter()
                    .map(|(i, _, c)| Item {
                        name: Name::ComVelocity(*i, frame),
                        shape: Shape::Vector(c),
                    })
                    .collect(),
            },
        ],
        closing: None,
        style,
    }
}

/// A sheet printed, its coefficients rounded first where the style asks (`--digits`).
fn render_sheet(format: Format, sheet: &Sheet<'_>) -> Result<String, Error> {
    match sheet.style.digits {
        None => Ok(render::sheet::render(format, sheet)),
        Some(digits) => {
            let shapes = sheet
                .rounded_shapes(digits)
                .map_err(|e| Error::Derive(DeriveError::Algebra(e)))?;
            Ok(render::sheet::render(
                format,
                &sheet.with_shapes(&shapes, digits),
            ))
        }
    }
}

fn dynamics_sheet<'a>(
    mech: &'a Mechanism,
    d: &'a derive::dynamics::Dynamics,
    links: &RangeInclusive<usize>,
    style: Style,
    parts: Parts,
    format: Format,
) -> Sheet<'a> {
    let n = mech.len();
    let rows: Vec<usize> = links.clone().collect();
    let scalar = |name, p| Item {
        name,
        shape: Shape::Scalar(p),
    };
    // With a drive train: the rotor inertias on M's diagonal (and in T), F(q̇) beside G.
    let drive = mech.has_drive_train();
    let pick = |rigid: &'static str, driven: &'static str| if drive { driven } else { rigid };
    let mut sheet = Sheet {
        mechanism: mech,
        quantity: "dynamics",
        what: pick(
            "equations of motion by Lagrange's equations, τ = M(q) q̈ + C(q, q̇) q̇ + G(q)",
            "equations of motion by Lagrange's equations, τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇), the drive train included",
        ),
        what_ascii: pick(
            "equations of motion by Lagrange's equations, tau = M(q)*ddtheta + C(q, dtheta)*dtheta + G(q)",
            "equations of motion by Lagrange's equations, tau = M(q)*ddtheta + C(q, dtheta)*dtheta + G(q) + F(dtheta), the drive train included",
        ),
        what_latex: pick(
            "The equations of motion by Lagrange's equations, $\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + G(q)$",
            "The equations of motion by Lagrange's equations, $\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + G(q) + F(\\dot{q})$, the drive train included",
        ),
        sections: vec![
            Section {
                key: "energy",
                heading: pick(
                    "kinetic energy T = ½ Σ (m_i v̄_iiᵀ v̄_ii + ω_iiᵀ I_i ω_ii) = ½ q̇ᵀ M q̇, potential energy V = −Σ m_i gᵀ p̄_i",
                    "kinetic energy T = ½ Σ (m_i v̄_iiᵀ v̄_ii + ω_iiᵀ I_i ω_ii) + ½ Σ Ia_j q̇_j² = ½ q̇ᵀ M q̇ (the rotors' share with Ia_j), potential energy V = −Σ m_i gᵀ p̄_i",
                ),
                heading_latex: pick(
                    "The kinetic energy $T = \\tfrac{1}{2} \\sum_i (m_i \\bar{v}_{i,i}^{T} \\bar{v}_{i,i} + \\omega_{i,i}^{T} I_i \\omega_{i,i}) = \\tfrac{1}{2} \\dot{q}^{T} M \\dot{q}$ and the potential energy $V = -\\sum_i m_i g^{T} \\bar{p}_i$",
                    "The kinetic energy $T = \\tfrac{1}{2} \\sum_i (m_i \\bar{v}_{i,i}^{T} \\bar{v}_{i,i} + \\omega_{i,i}^{T} I_i \\omega_{i,i}) + \\tfrac{1}{2} \\sum_j I_{a,j} \\dot{q}_j^{2} = \\tfrac{1}{2} \\dot{q}^{T} M \\dot{q}$ (the rotors' share with $I_{a,j}$) and the potential energy $V = -\\sum_i m_i g^{T} \\bar{p}_i$",
                ),
                heading_ascii: pick(
                    "kinetic energy T = 1/2 sum_i (m_i vc_i^T vc_i + omega_i^T I_i omega_i) = 1/2 dtheta^T M dtheta, potential energy V = -sum_i m_i g^T pc_i",
                    "kinetic energy T = 1/2 sum_i (m_i vc_i^T vc_i + omega_i^T I_i omega_i) + 1/2 sum_j Ia_j dtheta_j^2 = 1/2 dtheta^T M dtheta (the rotors' share with Ia_j), potential energy V = -sum_i m_i g^T pc_i",
                ),
                items: vec![
                    scalar(Name::Kinetic, &d.kinetic),
                    scalar(Name::Potential, &d.potential),
                ],
            },
            Section {
                key: "mass_matrix",
                heading: pick(
                    "the mass matrix M(q), symmetric: entries j ≤ k",
                    "the mass matrix M(q), symmetric: entries j ≤ k, the rotor inertias Ia_j on its diagonal",
                ),
                heading_latex: pick(
                    "The mass matrix $M(q)$, symmetric: the entries $j \\le k$",
                    "The mass matrix $M(q)$, symmetric: the entries $j \\le k$, the rotor inertias $I_{a,j}$ on its diagonal",
                ),
                heading_ascii: pick(
                    "the mass matrix M(q), symmetric: entries j <= k",
                    "the mass matrix M(q), symmetric: entries j <= k, the rotor inertias Ia_j on its diagonal",
                ),
                items: rows
                    .iter()
                    .flat_map(|&j| (j..=n).map(move |k| (j, k)))
                    .map(|(j, k)| scalar(Name::Mass(j, k), &d.mass[j - 1][k - 1]))
                    .collect(),
            },
            Section {
                key: "coriolis",
                heading: "the Coriolis matrix C(q, q̇), C_kj = Σ_i Γ_kji q̇_i with Γ_kji = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k)",
                heading_latex: "The Coriolis matrix $C(q, \\dot{q})$, $C_{k,j} = \\sum_i \\Gamma_{kji} \\dot{q}_i$ with $\\Gamma_{kji} = \\tfrac{1}{2} (\\partial M_{k,j}/\\partial q_i + \\partial M_{k,i}/\\partial q_j - \\partial M_{i,j}/\\partial q_k)$",
                heading_ascii: "the Coriolis matrix C(q, dtheta), C_kj = sum_i Gamma_kji dtheta_i with Gamma_kji = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k)",
                // Every entry, zeros too, so that every label a paper cites exists.
                items: rows
                    .iter()
                    .flat_map(|&j| (1..=n).map(move |k| (j, k)))
                    .map(|(j, k)| scalar(Name::Coriolis(j, k), &d.coriolis[j - 1][k - 1]))
                    .collect(),
            },
            Section {
                key: "gravity",
                heading: "the gravity vector G(q) = ∂V/∂q",
                heading_latex: "The gravity vector $G(q) = \\partial V/\\partial q$",
                heading_ascii: "the gravity vector G(q) = dV/dq",
                items: rows
                    .iter()
                    .map(|&j| scalar(Name::Gravity(j), &d.gravity[j - 1]))
                    .collect(),
            },
            Section {
                key: "torque",
                heading: pick(
                    "the joint forces and torques τ = M q̈ + C q̇ + G",
                    "the joint forces and torques τ = M q̈ + C q̇ + G + F",
                ),
                heading_latex: pick(
                    "The joint forces and torques $\\tau = M \\ddot{q} + C \\dot{q} + G$",
                    "The joint forces and torques $\\tau = M \\ddot{q} + C \\dot{q} + G + F$",
                ),
                heading_ascii: pick(
                    "the joint forces and torques tau = M*ddtheta + C*dtheta + G",
                    "the joint forces and torques tau = M*ddtheta + C*dtheta + G + F",
                ),
                items: rows
                    .iter()
                    .map(|&j| scalar(Name::Torque(j), &d.torque[j - 1]))
                    .collect(),
            },
        ],
        closing: None,
        style,
    };
    if drive {
        sheet.sections.insert(
            4,
            Section {
                key: "friction",
                heading: "the drive train's friction F(q̇) = Fv q̇ + Fs(q̇), viscous and Coulomb",
                heading_latex: "The drive train's friction $F(\\dot{q}) = F_v \\dot{q} + F_s(\\dot{q})$, viscous and Coulomb",
                heading_ascii: "the drive train's friction F(dtheta) = Fv*dtheta + Fs(dtheta), viscous and Coulomb",
                items: rows
                    .iter()
                    .map(|&j| scalar(Name::Friction(j), &d.friction[j - 1]))
                    .collect(),
            },
        );
    }
    // The parts asked for (by default, what a paper prints: M, C, G and F, τ by reference).
    let has = |part| parts.has(part, format);
    for section in &mut sheet.sections {
        match section.key {
            "energy" => section.items.retain(|item| match item.name {
                Name::Kinetic => has(Part::Kinetic),
                _ => has(Part::Potential),
            }),
            "mass_matrix" if !has(Part::Mass) => section.items.clear(),
            "coriolis" if !has(Part::Coriolis) => section.items.clear(),
            "gravity" if !has(Part::Gravity) => section.items.clear(),
            "friction" if !has(Part::Friction) => section.items.clear(),
            "torque" if !has(Part::Torque) => section.items.clear(),
            _ => {}
        }
    }
    sheet.sections.retain(|s| !s.items.is_empty());
    if !parts.given() && !has(Part::Torque) {
        sheet.closing = Some(if drive {
            Closing {
                text: "the joint forces and torques: τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇), with M, C, G and F above (--parts tau prints τ expanded)",
                ascii: "the joint forces and torques: tau = M(q)*ddtheta + C(q, dtheta)*dtheta + G(q) + F(dtheta), with M, C, G and F above (--parts tau prints tau expanded)",
                latex_sentence: "The joint forces and torques, with $M$, $C$, $G$ and $F$ above:",
                latex: "\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + G(q) + F(\\dot{q})",
                label: "tau",
            }
        } else {
            Closing {
                text: "the joint forces and torques: τ = M(q) q̈ + C(q, q̇) q̇ + G(q), with M, C and G above (--parts tau prints τ expanded)",
                ascii: "the joint forces and torques: tau = M(q)*ddtheta + C(q, dtheta)*dtheta + G(q), with M, C and G above (--parts tau prints tau expanded)",
                latex_sentence: "The joint forces and torques, with $M$, $C$ and $G$ above:",
                latex: "\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + G(q)",
                label: "tau",
            }
        });
    }
    sheet
}

fn regressor_sheet<'a>(
    mech: &'a Mechanism,
    r: &'a derive::dynamics::Regressor,
    links: &RangeInclusive<usize>,
    style: Style,
) -> Sheet<'a> {
    let drive = mech.has_drive_train();
    Sheet {
        mechanism: mech,
        quantity: "regressor",
        what: if drive {
            "the regressor Y(q, q̇, q̈) of τ = Y π, π the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m of every link and the drive trains' Ia, Fv, Fs of every driven joint"
        } else {
            "the regressor Y(q, q̇, q̈) of τ = Y π, π the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m of every link"
        },
        what_ascii: if drive {
            "the regressor Y(q, dtheta, ddtheta) of tau = Y*pi, pi the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m of every link and the drive trains' Ia, Fv, Fs of every driven joint"
        } else {
            "the regressor Y(q, dtheta, ddtheta) of tau = Y*pi, pi the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m of every link"
        },
        what_latex: if drive {
            "The regressor $Y(q, \\dot{q}, \\ddot{q})$ of $\\tau = Y \\pi$, $\\pi$ the barycentric parameters $\\mathit{XX}$, $\\mathit{XY}$, $\\mathit{XZ}$, $\\mathit{YY}$, $\\mathit{YZ}$, $\\mathit{ZZ}$, $\\mathit{MX}$, $\\mathit{MY}$, $\\mathit{MZ}$, $m$ of every link and the drive trains' $I_a$, $F_v$, $F_s$ of every driven joint"
        } else {
            "The regressor $Y(q, \\dot{q}, \\ddot{q})$ of $\\tau = Y \\pi$, $\\pi$ the barycentric parameters $\\mathit{XX}$, $\\mathit{XY}$, $\\mathit{XZ}$, $\\mathit{YY}$, $\\mathit{YZ}$, $\\mathit{ZZ}$, $\\mathit{MX}$, $\\mathit{MY}$, $\\mathit{MZ}$, $m$ of every link"
        },
        sections: vec![Section {
            key: "regressor",
            heading: "the non-zero entries Y_jc = ∂τ_j/∂π_c",
            heading_latex: "The non-zero entries $Y_{j,c} = \\partial\\tau_j/\\partial\\pi_c$",
            heading_ascii: "the non-zero entries Y_jc = dtau_j/dpi_c",
            items: nonzero_entries(&r.y, links, |joint, c| match r.columns[c] {
                column @ crate::algebra::Atom::Drive(..) => Name::RegressorDrive { joint, column },
                _ => Name::Regressor {
                    joint,
                    link: c / 10 + 1,
                    parameter: c % 10,
                },
            }),
        }],
        closing: None,
        style,
    }
}

/// The non-zero entries of rows `links` of a regressor, each named by `name(joint, column)`.
fn nonzero_entries<'a>(
    y: &'a [Vec<Poly>],
    links: &RangeInclusive<usize>,
    name: impl Fn(usize, usize) -> Name + Copy + 'a,
) -> Vec<Item<'a>> {
    links
        .clone()
        .flat_map(|j| {
            y[j - 1]
                .iter()
                .enumerate()
                .filter(|(_, p)| !p.is_zero())
                .map(move |(c, p)| Item {
                    name: name(j, c),
                    shape: Shape::Scalar(p),
                })
        })
        .collect()
}

fn base_sheet<'a>(
    mech: &'a Mechanism,
    b: &'a derive::dynamics::BaseParameters,
    links: &RangeInclusive<usize>,
    style: Style,
) -> Sheet<'a> {
    let drive = mech.has_drive_train();
    let pick = |rigid: &'static str, driven: &'static str| if drive { driven } else { rigid };
    Sheet {
        mechanism: mech,
        quantity: "base_parameters",
        what: pick(
            "the base parameters β, the fewest combinations of the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m that τ depends on, and the base regressor of τ = Y_b β",
            "the base parameters β, the fewest combinations of the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m and the drive trains' Ia, Fv, Fs that τ depends on, and the base regressor of τ = Y_b β",
        ),
        what_ascii: pick(
            "the base parameters beta, the fewest combinations of the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m that tau depends on, and the base regressor of tau = Y_b*beta",
            "the base parameters beta, the fewest combinations of the barycentric parameters XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, m and the drive trains' Ia, Fv, Fs that tau depends on, and the base regressor of tau = Y_b*beta",
        ),
        what_latex: pick(
            "The base parameters $\\beta$, the fewest combinations of the barycentric parameters that $\\tau$ depends on, and the base regressor of $\\tau = Y_b \\beta$",
            "The base parameters $\\beta$, the fewest combinations of the barycentric parameters and the drive trains' $I_a$, $F_v$, $F_s$ that $\\tau$ depends on, and the base regressor of $\\tau = Y_b \\beta$",
        ),
        sections: vec![
            // With symbolic lengths the elimination holds for lengths in general position.
            Section {
                key: "base_parameters",
                heading: if b.lengths.is_empty() {
                    "the base parameters, each regrouping the parameters that enter τ only with it"
                } else {
                    "the base parameters for symbolic lengths in general position (a length that is 0 may regroup more), each regrouping the parameters that enter τ only with it"
                },
                heading_latex: if b.lengths.is_empty() {
                    "The base parameters, each regrouping the parameters that enter $\\tau$ only with it"
                } else {
                    "The base parameters for symbolic lengths in general position (a length that is 0 may regroup more), each regrouping the parameters that enter $\\tau$ only with it"
                },
                heading_ascii: if b.lengths.is_empty() {
                    "the base parameters, each regrouping the parameters that enter tau only with it"
                } else {
                    "the base parameters for symbolic lengths in general position (a length that is 0 may regroup more), each regrouping the parameters that enter tau only with it"
                },
                items: b
                    .parameters
                    .iter()
                    .enumerate()
                    .map(|(k, p)| Item {
                        name: Name::Base(k + 1),
                        shape: Shape::Scalar(p),
                    })
                    .collect(),
            },
            Section {
                key: "base_regressor",
                heading: "the non-zero entries of the base regressor Y_b,jk = ∂τ_j/∂β_k",
                heading_latex: "The non-zero entries of the base regressor $Y_{b,jk} = \\partial\\tau_j/\\partial\\beta_k$",
                heading_ascii: "the non-zero entries of the base regressor Y_b,jk = dtau_j/dbeta_k",
                items: nonzero_entries(&b.y, links, |joint, k| Name::BaseRegressor {
                    joint,
                    base: k + 1,
                }),
            },
        ],
        closing: None,
        style,
    }
}
