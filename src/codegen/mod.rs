//! Code generation: a function that returns every ω_ii, in C, Python, Rust, MATLAB/Octave or JavaScript,
//! from the closed or the nested form, with constants inlined and each sin/cos evaluated once.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::ops::RangeInclusive;

use crate::algebra::{Angle, Atom, Poly, Trig};
use crate::derive::{self, DeriveError, Operand, Program, Role, Value};
use crate::mechanism::{AngleValue, Convention, JointKind, Mechanism};

mod dynamics;
mod frames;
mod names;

pub use dynamics::{
    ALL_FUNCTIONS, DynamicsSignature, default_functions, dynamics_parameters,
    dynamics_parameters_of, dynamics_signature_of, generate_dynamics, generate_dynamics_of,
    generate_dynamics_signed_of,
};
pub use frames::{Frames, frames_javascript};

/// A target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
// The variants' docs are also `codegen --lang`'s help, where `q[n]` must read as C.
#[allow(rustdoc::broken_intra_doc_links)]
pub enum Lang {
    /// C99: void omega(const double q[n], const double qd[n], …, double out[3k])
    C,
    /// Python 3: def omega(q, qd, …) returning a list of [x, y, z]
    Python,
    /// Rust: pub fn omega(q: &[f64; n], qd: &[f64; n], …) -> [[f64; 3]; k]
    Rust,
    /// MATLAB / GNU Octave: function w = omega(q, qd, …), w is 3-by-k
    Matlab,
    /// JavaScript (browsers and Node.js): function omega(q, qd, …) returning an array of [x, y, z]
    #[cfg_attr(feature = "cli", value(name = "javascript", alias = "js"))]
    JavaScript,
}

impl Lang {
    pub const ALL: [Lang; 5] = [
        Lang::C,
        Lang::Python,
        Lang::Rust,
        Lang::Matlab,
        Lang::JavaScript,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Lang::C => "c",
            Lang::Python => "python",
            Lang::Rust => "rust",
            Lang::Matlab => "matlab",
            Lang::JavaScript => "javascript",
        }
    }

    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Lang::C => "c",
            Lang::Python => "py",
            Lang::Rust => "rs",
            Lang::Matlab => "m",
            Lang::JavaScript => "js",
        }
    }
}

/// Which form the function evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Form {
    /// Every component of every ω_ii as one expanded polynomial
    Closed,
    /// Named intermediate quantities link by link (sizes grow linearly)
    Nested,
}

/// A value the generated code reads. Names are given only when the function is printed
/// ([`names`]), so no two of them can meet.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Ref {
    Rate(u32),
    /// q̈_j.
    Accel(u32),
    /// sgn(q̇_j): 1, 0 or −1, written the same way in every language, `(qd > 0) - (qd < 0)`
    /// (0 at rest and for NaN).
    Sign(u32),
    /// The k-th prismatic displacement local (q_j plus the file's offset d).
    Slide(usize),
    /// Parameter k of the function.
    Param(usize),
    /// The k-th sin/cos local.
    Trig(usize),
    /// The k-th intermediate quantity of the nested form.
    Let(usize),
    Literal(f64),
}

/// `Σ coef · Π refs`; an empty sum is zero.
#[derive(Clone, Debug, PartialEq, Default)]
struct Expr {
    terms: Vec<(f64, Vec<Ref>)>,
}

/// How a sine or cosine local is computed at run time.
#[derive(Clone, Debug, PartialEq)]
enum TrigArg {
    /// q_j plus an optional offset: a number of radians or a parameter.
    Joint { index: usize, offset: Offset },
    /// Parameter k of the function.
    Param(usize),
}

#[derive(Clone, Debug, PartialEq)]
enum Offset {
    None,
    Radians(f64),
    Param(usize),
}

#[derive(Clone)]
struct TrigLocal {
    /// The name it would like: `s2`, `c_a3`, `s_beta`.
    want: String,
    trig: Trig,
    arg: TrigArg,
}

/// What a parameter stands for.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum ParamKey {
    /// A symbol of the file: an angle, or an inertia component the file names.
    Symbol(String),
    /// A parameter the file does not give, by its ASCII name: `Ixx3`, `m3`, `xc3`, `g`.
    Generated(String),
}

impl ParamKey {
    /// The symbol a parameter's value is given by: its own name, or `Ixx3`.
    fn symbol(&self) -> String {
        match self {
            ParamKey::Symbol(name) => name.clone(),
            ParamKey::Generated(name) => name.clone(),
        }
    }
}

/// A parameter of a generated function after q and qd.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Parameter {
    /// Its identifier in the generated code.
    pub ident: String,
    /// The symbol of the file whose value it takes (`Ixx3` for an unnamed inertia component).
    pub symbol: String,
}

/// The language-neutral function.
struct Function<'m> {
    joints: usize,
    params: Vec<ParamKey>,
    trig: Vec<TrigLocal>,
    lets: Vec<(String, Expr)>,
    outputs: Outputs,
    /// Turns the closed form's polynomials into expressions when they are printed; every
    /// sine, cosine and parameter they name was registered while the function was built.
    builder: std::cell::RefCell<Builder<'m>>,
    muls: u64,
    adds: u64,
    /// Some expression reads a joint rate (Rust names an unread parameter `_qd`).
    uses_qd: bool,
}

/// The returned components of each link.
enum Outputs {
    /// Built expressions: the nested form's, a term or two each.
    Built(Vec<(usize, [Expr; 3])>),
    /// The closed form's polynomials, each turned into an expression only while it is
    /// printed, so a long chain's expansion is never held as expressions all at once.
    Closed(Vec<(usize, derive::Vec3)>),
}

impl Function<'_> {
    fn links(&self) -> usize {
        match &self.outputs {
            Outputs::Built(o) => o.len(),
            Outputs::Closed(o) => o.len(),
        }
    }

    /// Component `c` of the `slot`-th returned link.
    fn expr(&self, slot: usize, c: usize) -> std::borrow::Cow<'_, Expr> {
        match &self.outputs {
            Outputs::Built(o) => std::borrow::Cow::Borrowed(&o[slot].1[c]),
            Outputs::Closed(o) => {
                std::borrow::Cow::Owned(self.builder.borrow_mut().poly(&o[slot].1[c]))
            }
        }
    }

    /// How many terms that component has.
    fn terms(&self, slot: usize, c: usize) -> usize {
        match &self.outputs {
            Outputs::Built(o) => o[slot].1[c].terms.len(),
            Outputs::Closed(o) => o[slot].1[c].len(),
        }
    }
}

/// The identifiers of a function's parameters, sin/cos locals, intermediate quantities, and
/// the accumulators of sums too long for one expression.
#[derive(Clone)]
struct Idents {
    params: Vec<String>,
    trig: Vec<String>,
    lets: Vec<String>,
    sums: Vec<String>,
    /// Prismatic displacement locals (the dynamics only).
    slides: Vec<String>,
}

/// The most terms one generated statement holds. A longer sum is accumulated over several
/// statements: CPython's compiler recurses once per `+` and fails on a few thousand
/// (`RecursionError`), and C and Rust compilers slow down on huge expressions too.
const CHUNK: usize = 64;

impl Idents {
    fn of(
        params: &[ParamKey],
        trig: &[TrigLocal],
        lets: &[(String, Expr)],
        sums: &[String],
    ) -> Idents {
        let mut names = names::Names::new();
        Idents {
            params: params
                .iter()
                .map(|p| names.parameter(&p.symbol()))
                .collect(),
            trig: trig.iter().map(|t| names.fresh(&t.want)).collect(),
            lets: lets.iter().map(|(want, _)| names.fresh(want)).collect(),
            sums: sums.iter().map(|want| names.fresh(want)).collect(),
            slides: Vec::new(),
        }
    }

    fn parameters(&self, keys: &[ParamKey]) -> Vec<Parameter> {
        self.params
            .iter()
            .zip(keys)
            .map(|(ident, key)| Parameter {
                ident: ident.clone(),
                symbol: key.symbol(),
            })
            .collect()
    }

    /// `Symbols of the file, as parameters: beta, q_2 (for q).`
    fn parameter_doc(&self, keys: &[ParamKey]) -> String {
        let list: Vec<String> = self
            .parameters(keys)
            .into_iter()
            .map(|p| {
                if p.ident == p.symbol {
                    p.ident
                } else {
                    format!("{} (for {})", p.ident, p.symbol)
                }
            })
            .collect();
        list.join(", ")
    }
}

struct Builder<'m> {
    mech: &'m Mechanism,
    params: Vec<ParamKey>,
    /// Where each parameter sits in `params`: a chain of 100 000 symbols stays linear.
    param_index: BTreeMap<ParamKey, usize>,
    trig: Vec<TrigLocal>,
    seen: BTreeMap<(u8, Angle), usize>,
    /// The first coefficient whose nearest double is infinite, or zero though it is not.
    not_double: Option<String>,
}

impl<'m> Builder<'m> {
    fn new(mech: &'m Mechanism) -> Builder<'m> {
        Builder {
            mech,
            params: Vec::new(),
            param_index: BTreeMap::new(),
            trig: Vec::new(),
            seen: BTreeMap::new(),
            not_double: None,
        }
    }

    /// `c` as the double the code writes (the nearest); one past the doubles' range (or
    /// nonzero and below it) is noted, so that no code computes with ±∞ or a lost term.
    fn double(&mut self, c: &crate::algebra::Rational) -> f64 {
        let x = c.to_f64();
        if (!x.is_finite() || (x == 0.0 && !c.is_zero())) && self.not_double.is_none() {
            let text = c.to_string();
            self.not_double = Some(if text.len() > 40 {
                format!(
                    "{}…{} ({} digits)",
                    &text[..12],
                    &text[text.len() - 8..],
                    text.len()
                )
            } else {
                text
            });
        }
        x
    }

    /// Refuses the code of `function` when a coefficient of it has no double.
    fn check_doubles(&mut self, function: &str) -> Result<(), DeriveError> {
        match self.not_double.take() {
            Some(value) => Err(DeriveError::NotADouble {
                function: function.to_owned(),
                value,
            }),
            None => Ok(()),
        }
    }

    fn param(&mut self, key: ParamKey) -> usize {
        if let Some(&k) = self.param_index.get(&key) {
            return k;
        }
        self.params.push(key.clone());
        self.param_index.insert(key, self.params.len() - 1);
        self.params.len() - 1
    }

    fn symbol(&mut self, name: &str) -> usize {
        self.param(ParamKey::Symbol(name.to_owned()))
    }

    /// The reference that stands for sin or cos of `angle`: a literal for numeric
    /// constants, a local computed once otherwise.
    fn trig(&mut self, t: Trig, angle: Angle) -> Ref {
        let value = |v: &AngleValue| v.radians();
        let (constant, arg, local) = match angle {
            Angle::Theta(j) => {
                let link = self.mech.link(j as usize);
                match link.joint {
                    JointKind::Revolute => {
                        let offset = match &link.theta.value {
                            AngleValue::Symbol(s) => Offset::Param(self.symbol(s)),
                            v if v.is_zero() => Offset::None,
                            v => Offset::Radians(value(v).unwrap_or(0.0)),
                        };
                        (
                            None,
                            Some(TrigArg::Joint {
                                index: j as usize,
                                offset,
                            }),
                            format!("{j}"),
                        )
                    }
                    JointKind::Prismatic => match &link.theta.value {
                        AngleValue::Symbol(s) => {
                            (None, Some(TrigArg::Param(self.symbol(s))), format!("{j}"))
                        }
                        v => (value(v), None, format!("{j}")),
                    },
                }
            }
            Angle::Alpha(j) => match &self.mech.link(j as usize).alpha.value {
                AngleValue::Symbol(s) => {
                    (None, Some(TrigArg::Param(self.symbol(s))), format!("a{j}"))
                }
                v => (value(v), None, format!("a{j}")),
            },
            // A placement's angle is a number (the loader refuses symbols there).
            Angle::Placement(k) => (
                Some(
                    self.mech
                        .placement_angle(k)
                        .and_then(|a| a.value.radians())
                        .unwrap_or(0.0),
                ),
                None,
                String::new(),
            ),
            Angle::Symbol(k) => {
                let name = self.mech.symbols().name(k).unwrap_or("x").to_owned();
                (
                    None,
                    Some(TrigArg::Param(self.symbol(&name))),
                    format!("_{name}"),
                )
            }
        };
        if let Some(x) = constant {
            return Ref::Literal(match t {
                Trig::Sin => x.sin(),
                Trig::Cos => x.cos(),
            });
        }
        let key = (u8::from(t == Trig::Cos), angle);
        if let Some(&k) = self.seen.get(&key) {
            return Ref::Trig(k);
        }
        let want = format!("{}{local}", if t == Trig::Sin { "s" } else { "c" });
        self.trig.push(TrigLocal {
            want,
            trig: t,
            arg: arg.expect("non-constant angles have an argument"),
        });
        self.seen.insert(key, self.trig.len() - 1);
        Ref::Trig(self.trig.len() - 1)
    }

    /// The parameter of inertia component `c` of link `j`: the file's symbol, or `Ixx3`.
    fn inertia(&mut self, j: u32, c: crate::algebra::InertiaComponent) -> Ref {
        use crate::mechanism::InertiaValue;
        let named = self.mech.link(j as usize).inertia.as_ref().and_then(|i| {
            match &i.entries[c as usize].value {
                InertiaValue::Symbol(name) => Some(name.clone()),
                // A negated symbol is asked for as the component itself.
                InertiaValue::Exact(_) | InertiaValue::Negated(_) => None,
            }
        });
        Ref::Param(match named {
            Some(name) => self.symbol(&name),
            None => self.param(ParamKey::Generated(format!("I{}{j}", c.axes()))),
        })
    }

    fn poly(&mut self, p: &Poly) -> Expr {
        let mut terms = Vec::with_capacity(p.len());
        // Each sine or cosine is resolved once per polynomial, not once per factor.
        let mut trigs: BTreeMap<(bool, Angle), Ref> = BTreeMap::new();
        for t in p.terms() {
            let mut refs = Vec::new();
            let mut coef = self.double(&t.coef());
            for (atom, pow) in t.factors() {
                let r = match atom {
                    Atom::Rate(j) => Ref::Rate(j),
                    Atom::Inertia(j, c) => self.inertia(j, c),
                    Atom::Symbol(k) => {
                        let name = self.mech.symbols().name(k).unwrap_or("?").to_owned();
                        Ref::Param(self.symbol(&name))
                    }
                    Atom::Mass(_)
                    | Atom::Com(..)
                    | Atom::Slide(_)
                    | Atom::Gravity
                    | Atom::FirstMoment(..)
                    | Atom::OriginInertia(..)
                    | Atom::Drive(..) => {
                        let name = crate::algebra::ascii_name(atom, self.mech.symbols());
                        Ref::Param(self.param(ParamKey::Generated(name)))
                    }
                    Atom::Accel(_) | Atom::Sign(_) => {
                        unreachable!("angular velocities hold no joint accelerations or signs")
                    }
                    Atom::Trig(tr, angle) => match trigs.get(&(tr == Trig::Cos, angle)) {
                        Some(r) => *r,
                        None => {
                            let r = self.trig(tr, angle);
                            trigs.insert((tr == Trig::Cos, angle), r);
                            r
                        }
                    },
                };
                for _ in 0..pow {
                    match r {
                        Ref::Literal(x) => coef *= x,
                        other => refs.push(other),
                    }
                }
            }
            terms.push((coef, refs));
        }
        Expr { terms }
    }
}

fn count(e: &Expr) -> (u64, u64) {
    let mut muls = 0;
    for (coef, refs) in &e.terms {
        let n = refs.len() as u64;
        muls += n.saturating_sub(1) + u64::from(coef.abs() != 1.0 && n > 0);
    }
    (muls, e.terms.len().saturating_sub(1) as u64)
}

fn statement_local(program: &Program, k: usize, mech: &Mechanism) -> String {
    let s = &program.statements()[k];
    let letter = match s.role {
        Role::Input if mech.convention() == Convention::Modified => "p",
        Role::Input => "v",
        Role::Shared => "u",
        Role::Component(0) => "x",
        Role::Component(1) => "y",
        Role::Component(_) => "z",
    };
    format!("{letter}{}", s.link)
}

fn build<'m>(
    mech: &'m Mechanism,
    form: Form,
    links: &RangeInclusive<usize>,
    max_terms: usize,
    max_bytes: u64,
) -> Result<Function<'m>, DeriveError> {
    let mut b = Builder::new(mech);
    let upto = *links.end();
    let mut lets = Vec::new();
    let (mut muls, mut adds) = (0, 0);
    let mut uses_qd = false;
    let mut tally = |e: &Expr| {
        let (m, a) = count(e);
        muls += m;
        adds += a;
        uses_qd |= e
            .terms
            .iter()
            .any(|(_, refs)| refs.iter().any(|r| matches!(r, Ref::Rate(_))));
    };
    let outputs = match form {
        Form::Closed => {
            let mut omegas = derive::omegas(mech, upto, max_terms)?;
            let estimate = crate::render::estimated_bytes(
                crate::render::Format::Text,
                links.clone().flat_map(|i| omegas[i - 1].iter()),
            );
            if estimate > max_bytes {
                return Err(DeriveError::OutputTooLarge {
                    estimate,
                    limit: max_bytes,
                });
            }
            // Every sine, cosine and parameter is registered now; the expressions themselves
            // are built again, one at a time, when they are printed.
            for i in links.clone() {
                for p in &omegas[i - 1] {
                    tally(&b.poly(p));
                }
            }
            b.check_doubles("omega")?;
            let kept = omegas.split_off(*links.start() - 1);
            Outputs::Closed(links.clone().zip(kept).collect())
        }
        Form::Nested => {
            let program = derive::nested(mech, upto).map_err(DeriveError::from)?;
            let operand = |b: &mut Builder<'_>, op: Operand| match op {
                Operand::Rate(j) => Ref::Rate(j),
                Operand::Trig(t, a) => b.trig(t, a),
                Operand::Var(k) => Ref::Let(k),
            };
            for (k, s) in program.statements().iter().enumerate() {
                let mut terms = Vec::new();
                for p in &s.sum {
                    let mut coef = if p.negative { -1.0 } else { 1.0 };
                    let mut refs = Vec::new();
                    for op in std::iter::once(p.a).chain(p.b) {
                        match operand(&mut b, op) {
                            Ref::Literal(x) => coef *= x,
                            r => refs.push(r),
                        }
                    }
                    terms.push((coef, refs));
                }
                let e = Expr { terms };
                tally(&e);
                lets.push((statement_local(&program, k, mech), e));
            }
            let value = |b: &mut Builder<'_>, v: &Value| match v {
                None => Expr::default(),
                Some(s) => match operand(b, s.operand) {
                    Ref::Literal(x) => Expr {
                        terms: vec![(if s.negative { -x } else { x }, Vec::new())],
                    },
                    r => Expr {
                        terms: vec![(if s.negative { -1.0 } else { 1.0 }, vec![r])],
                    },
                },
            };
            let mut outputs = Vec::new();
            for i in links.clone() {
                let w = program.omegas()[i - 1];
                let built = [
                    value(&mut b, &w[0]),
                    value(&mut b, &w[1]),
                    value(&mut b, &w[2]),
                ];
                built.iter().for_each(&mut tally);
                outputs.push((i, built));
            }
            Outputs::Built(outputs)
        }
    };
    // Offsets added at run time are additions too.
    adds += b
        .trig
        .iter()
        .filter(|t| {
            matches!(
                t.arg,
                TrigArg::Joint {
                    offset: Offset::Radians(_) | Offset::Param(_),
                    ..
                }
            )
        })
        .count() as u64;
    Ok(Function {
        joints: mech.len(),
        params: b.params.clone(),
        trig: b.trig.clone(),
        lets,
        outputs,
        builder: std::cell::RefCell::new(b),
        muls,
        adds,
        uses_qd,
    })
}

/// The lines that export `names` to Node.js (CommonJS) and leave a browser's classic
/// `<script>` with plain global functions.
pub(crate) fn js_exports(names: &[&str]) -> String {
    format!(
        "\nif (typeof module !== \"undefined\" && module.exports) {{\n    module.exports = {{ {} }};\n}}\n",
        names.join(", ")
    )
}

/// A float literal every target reads back exactly (shortest round-trip form).
fn literal(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

struct Syntax<'a> {
    lang: Lang,
    idents: &'a Idents,
}

impl Syntax<'_> {
    fn q(&self, j: usize) -> String {
        match self.lang {
            Lang::Matlab => format!("q({j})"),
            _ => format!("q[{}]", j - 1),
        }
    }

    fn qd(&self, j: u32) -> String {
        match self.lang {
            Lang::Matlab => format!("qd({j})"),
            _ => format!("qd[{}]", j - 1),
        }
    }

    fn call(&self, t: Trig, arg: &str) -> String {
        let f = match t {
            Trig::Sin => "sin",
            Trig::Cos => "cos",
        };
        match self.lang {
            Lang::Python => format!("math.{f}({arg})"),
            Lang::JavaScript => format!("Math.{f}({arg})"),
            Lang::Rust => {
                if arg
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '[' || c == ']')
                {
                    format!("{arg}.{f}()")
                } else {
                    format!("({arg}).{f}()")
                }
            }
            _ => format!("{f}({arg})"),
        }
    }

    fn reference(&self, r: &Ref) -> String {
        match r {
            Ref::Rate(j) => self.qd(*j),
            Ref::Sign(j) => {
                let qd = self.qd(*j);
                match self.lang {
                    Lang::Rust => format!(
                        "(f64::from(u8::from({qd} > 0.0)) - f64::from(u8::from({qd} < 0.0)))"
                    ),
                    Lang::C => format!("((double)({qd} > 0) - (double)({qd} < 0))"),
                    _ => format!("(({qd} > 0) - ({qd} < 0))"),
                }
            }
            Ref::Accel(j) => match self.lang {
                Lang::Matlab => format!("qdd({j})"),
                _ => format!("qdd[{}]", j - 1),
            },
            Ref::Slide(k) => self.idents.slides[*k].clone(),
            Ref::Param(k) => self.idents.params[*k].clone(),
            Ref::Trig(k) => self.idents.trig[*k].clone(),
            Ref::Let(k) => self.idents.lets[*k].clone(),
            Ref::Literal(x) => literal(*x),
        }
    }

    /// The identifier of a parameter, local or intermediate quantity.
    fn ident(&self, r: &Ref) -> Option<&str> {
        match r {
            Ref::Param(k) => Some(&self.idents.params[*k]),
            Ref::Trig(k) => Some(&self.idents.trig[*k]),
            Ref::Let(k) => Some(&self.idents.lets[*k]),
            Ref::Slide(k) => Some(&self.idents.slides[*k]),
            Ref::Rate(_) | Ref::Sign(_) | Ref::Accel(_) | Ref::Literal(_) => None,
        }
    }

    fn expr(&self, e: &Expr) -> String {
        if e.terms.is_empty() {
            return "0.0".to_owned();
        }
        let mut out = String::new();
        for (n, (coef, refs)) in e.terms.iter().enumerate() {
            let negative = *coef < 0.0;
            let magnitude = coef.abs();
            match (n, negative) {
                (0, true) => out.push('-'),
                (0, false) => {}
                (_, true) => out += " - ",
                (_, false) => out += " + ",
            }
            let mut first = true;
            if magnitude != 1.0 || refs.is_empty() {
                out += &literal(magnitude);
                first = false;
            }
            for r in refs {
                if !first {
                    out.push('*');
                }
                first = false;
                match self.ident(r) {
                    Some(name) => out += name,
                    None => out += &self.reference(r),
                }
            }
        }
        out
    }

    /// The statements that accumulate `e` into `target`, [`CHUNK`] terms each; `declare`
    /// makes `target` a new local (else it is an existing place such as `out[3]`).
    fn accumulate(&self, target: &str, e: &Expr, declare: bool) -> String {
        let indent = if self.lang == Lang::Matlab {
            "  "
        } else {
            "    "
        };
        let mut out = String::new();
        // An empty sum is one statement too: the zero.
        let chunks: Vec<&[(f64, Vec<Ref>)]> = if e.terms.is_empty() {
            vec![&[]]
        } else {
            e.terms.chunks(CHUNK).collect()
        };
        for (n, chunk) in chunks.into_iter().enumerate() {
            let part = self.expr(&Expr {
                terms: chunk.to_vec(),
            });
            let line = match (n, self.lang, declare) {
                (0, Lang::C, true) => format!("double {target} = {part};"),
                (0, Lang::Rust, true) => format!("let mut {target} = {part};"),
                (0, Lang::JavaScript, true) => format!("let {target} = {part};"),
                (0, Lang::Python, _) => format!("{target} = {part}"),
                (0, _, _) => format!("{target} = {part};"),
                (_, Lang::Python, _) => format!("{target} += {part}"),
                (_, Lang::Matlab, _) => format!("{target} = {target} + {part};"),
                (_, _, _) => format!("{target} += {part};"),
            };
            let _ = writeln!(out, "{indent}{line}");
        }
        out
    }

    /// One line binding a local: `    const double s2 = sin(q[1]);` and the like.
    fn local(&self, name: &str, value: &str) -> String {
        match self.lang {
            Lang::C => format!("    const double {name} = {value};\n"),
            Lang::Python => format!("    {name} = {value}\n"),
            Lang::Rust => format!("    let {name} = {value};\n"),
            Lang::Matlab => format!("  {name} = {value};\n"),
            Lang::JavaScript => format!("    const {name} = {value};\n"),
        }
    }

    /// The lines binding every sin/cos local, each evaluated once.
    fn trig_locals(&self, trig: &[TrigLocal]) -> String {
        trig.iter()
            .zip(&self.idents.trig)
            .map(|(t, name)| self.local(name, &self.call(t.trig, &self.trig_arg(&t.arg))))
            .collect()
    }

    /// A comment block in the language's style (C's is closed by the caller).
    fn comments(&self, lines: &[&String]) -> String {
        let lead = match self.lang {
            Lang::C => " * ",
            Lang::Python => "# ",
            Lang::Rust | Lang::JavaScript => "// ",
            Lang::Matlab => "% ",
        };
        let mut out = if self.lang == Lang::C {
            "/*\n".to_owned()
        } else {
            String::new()
        };
        for l in lines {
            out += &format!("{lead}{}\n", crate::escape::comment(l));
        }
        out
    }

    fn trig_arg(&self, arg: &TrigArg) -> String {
        match arg {
            TrigArg::Param(k) => self.idents.params[*k].clone(),
            TrigArg::Joint { index, offset } => {
                let q = self.q(*index);
                match offset {
                    Offset::None => q,
                    Offset::Radians(r) if *r < 0.0 => format!("{q} - {}", literal(-r)),
                    Offset::Radians(r) => format!("{q} + {}", literal(*r)),
                    Offset::Param(k) => format!("{q} + {}", self.idents.params[*k]),
                }
            }
        }
    }
}

/// Generates the function; the header comment names the mechanism, dhomega's version,
/// and the operation counts.
pub fn generate(
    mech: &Mechanism,
    lang: Lang,
    form: Form,
    links: RangeInclusive<usize>,
    max_terms: usize,
) -> Result<String, DeriveError> {
    generate_within(mech, lang, form, links, max_terms, u64::MAX)
}

/// [`generate`], refused with [`DeriveError::OutputTooLarge`] when the code is estimated
/// (from the closed form's terms and factors, as `derive --format text` would print them)
/// at more than `max_bytes`.
pub fn generate_within(
    mech: &Mechanism,
    lang: Lang,
    form: Form,
    links: RangeInclusive<usize>,
    max_terms: usize,
    max_bytes: u64,
) -> Result<String, DeriveError> {
    let f = build(mech, form, &links, max_terms, max_bytes)?;
    // Components too long for one statement, accumulated in locals first.
    let k = f.links();
    let long: Vec<(usize, usize)> = (0..k)
        .flat_map(|slot| (0..3).map(move |c| (slot, c)))
        .filter(|(slot, c)| f.terms(*slot, *c) > CHUNK)
        .collect();
    let link_of = |slot: usize| links.start() + slot;
    let wants: Vec<String> = long
        .iter()
        .map(|(slot, c)| format!("w{}_{}", link_of(*slot), ["x", "y", "z"][*c]))
        .collect();
    let idents = Idents::of(&f.params, &f.trig, &f.lets, &wants);
    let sx = Syntax {
        lang,
        idents: &idents,
    };
    let n = f.joints;
    let trig_calls = f.trig.len();
    let name = mech.name().unwrap_or("mechanism");
    let form_name = match form {
        Form::Closed => "closed form",
        Form::Nested => "nested form",
    };
    let first = *links.start();
    let last = *links.end();
    let about = [
        format!("omega: angular velocities omega_ii of {name}, links {first}..{last}, each in its own frame."),
        format!(
            "Generated by dhomega {} from the {} DH table ({form_name}, dependence (20) of Stepniewski 2001).",
            env!("CARGO_PKG_VERSION"),
            mech.convention().name()
        ),
        format!(
            "Operations: {} multiplications, {} additions, {trig_calls} sin/cos calls.",
            f.muls, f.adds
        ),
        "q: joint variables (radians for revolute joints; a prismatic joint's entry is unused); qd: joint rates.".to_owned(),
    ];
    let params_doc = if f.params.is_empty() {
        None
    } else {
        Some(format!(
            "Symbols of the file, as parameters: {}.",
            idents.parameter_doc(&f.params)
        ))
    };
    let mut out = String::new();
    let lines: Vec<&String> = about.iter().chain(params_doc.iter()).collect();
    // A component as the return value reads it: its accumulator, or the expression itself.
    let component = |slot: usize, c: usize| match long.iter().position(|l| *l == (slot, c)) {
        Some(k) => idents.sums[k].clone(),
        None => sx.expr(&f.expr(slot, c)),
    };
    let sums: String = long
        .iter()
        .zip(&idents.sums)
        .map(|((slot, c), name)| sx.accumulate(name, &f.expr(*slot, *c), true))
        .collect();
    match lang {
        Lang::C => {
            out += &sx.comments(&lines);
            let _ = writeln!(
                out,
                " * out[3*k + c]: component c (x, y, z) of the k-th returned link, k = 0..{}.",
                k - 1
            );
            out += " */\n#include <math.h>\n\n";
            let mut params = vec![
                format!("const double q[{n}]"),
                format!("const double qd[{n}]"),
            ];
            params.extend(idents.params.iter().map(|p| format!("double {p}")));
            params.push(format!("double out[{}]", 3 * k));
            let _ = writeln!(out, "void omega({})\n{{", params.join(", "));
            out += "    (void)q;\n    (void)qd;\n";
            for p in &idents.params {
                let _ = writeln!(out, "    (void){p};");
            }
            out += &sx.trig_locals(&f.trig);
            for (name, (_, e)) in idents.lets.iter().zip(&f.lets) {
                let _ = writeln!(out, "    const double {name} = {};", sx.expr(e));
            }
            for slot in 0..k {
                for c in 0..3 {
                    out +=
                        &sx.accumulate(&format!("out[{}]", 3 * slot + c), &f.expr(slot, c), false);
                }
            }
            out += "}\n";
        }
        Lang::Python => {
            out += &sx.comments(&lines);
            out +=
                "# Returns a list of [x, y, z] lists, one per returned link.\n\nimport math\n\n\n";
            let mut params = vec!["q".to_owned(), "qd".to_owned()];
            params.extend(idents.params.iter().cloned());
            let _ = writeln!(out, "def omega({}):", params.join(", "));
            out += &sx.trig_locals(&f.trig);
            for (name, (_, e)) in idents.lets.iter().zip(&f.lets) {
                let _ = writeln!(out, "    {name} = {}", sx.expr(e));
            }
            out += &sums;
            out += "    return [\n";
            for slot in 0..k {
                let comps: Vec<String> = (0..3).map(|c| component(slot, c)).collect();
                let _ = writeln!(out, "        [{}],", comps.join(", "));
            }
            out += "    ]\n";
        }
        Lang::Rust => {
            out += &sx.comments(&lines);
            out += "// Returns one [x, y, z] per returned link.\n";
            let uses_q = f
                .trig
                .iter()
                .any(|t| matches!(t.arg, TrigArg::Joint { .. }));
            let q = if uses_q { "q" } else { "_q" };
            let qd = if f.uses_qd { "qd" } else { "_qd" };
            let mut params = vec![format!("{q}: &[f64; {n}]"), format!("{qd}: &[f64; {n}]")];
            params.extend(idents.params.iter().map(|p| format!("{p}: f64")));
            out += "#[allow(clippy::all, non_snake_case)]\n";
            let _ = writeln!(
                out,
                "pub fn omega({}) -> [[f64; 3]; {k}] {{",
                params.join(", ")
            );
            out += &sx.trig_locals(&f.trig);
            for (name, (_, e)) in idents.lets.iter().zip(&f.lets) {
                let _ = writeln!(out, "    let {name} = {};", sx.expr(e));
            }
            out += &sums;
            out += "    [\n";
            for slot in 0..k {
                let comps: Vec<String> = (0..3).map(|c| component(slot, c)).collect();
                let _ = writeln!(out, "        [{}],", comps.join(", "));
            }
            out += "    ]\n}\n";
        }
        Lang::Matlab => {
            let mut params = vec!["q".to_owned(), "qd".to_owned()];
            params.extend(idents.params.iter().cloned());
            let _ = writeln!(out, "function w = omega({})", params.join(", "));
            out += &sx.comments(&lines);
            let _ = writeln!(
                out,
                "% w(:, k) is omega of the k-th returned link (3-by-{k})."
            );
            out += &sx.trig_locals(&f.trig);
            for (name, (_, e)) in idents.lets.iter().zip(&f.lets) {
                let _ = writeln!(out, "  {name} = {};", sx.expr(e));
            }
            out += &sums;
            let _ = writeln!(out, "  w = zeros(3, {k});");
            for slot in 0..k {
                let comps: Vec<String> = (0..3).map(|c| component(slot, c)).collect();
                let _ = writeln!(out, "  w(:, {}) = [{}];", slot + 1, comps.join("; "));
            }
            out += "end\n";
        }
        Lang::JavaScript => {
            out += &sx.comments(&lines);
            out += "// Returns an array of [x, y, z] arrays, one per returned link.\n\"use strict\";\n\n";
            let mut params = vec!["q".to_owned(), "qd".to_owned()];
            params.extend(idents.params.iter().cloned());
            let _ = writeln!(out, "function omega({}) {{", params.join(", "));
            out += &sx.trig_locals(&f.trig);
            for (name, (_, e)) in idents.lets.iter().zip(&f.lets) {
                let _ = writeln!(out, "    const {name} = {};", sx.expr(e));
            }
            out += &sums;
            out += "    return [\n";
            for slot in 0..k {
                let comps: Vec<String> = (0..3).map(|c| component(slot, c)).collect();
                let _ = writeln!(out, "        [{}],", comps.join(", "));
            }
            out += "    ];\n}\n";
            out += &js_exports(&["omega"]);
        }
    }
    Ok(out)
}

/// A function `energy(q, qd, …)` returning the rotational kinetic energy
/// T_rot = ½ Σ_i ω_iiᵀ I_i ω_ii as one expression; symbolic inertia components become
/// parameters named `Ixx3`, … (numbers from the file are inlined).
pub fn generate_energy(
    mech: &Mechanism,
    lang: Lang,
    max_terms: usize,
) -> Result<String, DeriveError> {
    generate_energy_within(mech, lang, max_terms, u64::MAX)
}

/// [`generate_energy`], refused past `max_bytes` as [`generate_within`] is.
pub fn generate_energy_within(
    mech: &Mechanism,
    lang: Lang,
    max_terms: usize,
    max_bytes: u64,
) -> Result<String, DeriveError> {
    let omegas = derive::omegas(mech, mech.len(), max_terms)?;
    let energy = derive::rotational_energy(mech, &omegas, max_terms)?;
    let estimate =
        crate::render::estimated_bytes(crate::render::Format::Text, std::iter::once(&energy));
    if estimate > max_bytes {
        return Err(DeriveError::OutputTooLarge {
            estimate,
            limit: max_bytes,
        });
    }
    let mut b = Builder::new(mech);
    let e = b.poly(&energy);
    let (muls, adds) = count(&e);
    let idents = Idents::of(&b.params, &b.trig, &[], &["total".to_owned()]);
    let sx = Syntax {
        lang,
        idents: &idents,
    };
    let total = &idents.sums[0];
    let long = e.terms.len() > CHUNK;
    let n = mech.len();
    let name = mech.name().unwrap_or("mechanism");
    let about = [
        format!("energy: rotational kinetic energy T_rot = 1/2 sum_i omega_ii^T I_i omega_ii of {name}."),
        format!("Generated by dhomega {} (closed form).", env!("CARGO_PKG_VERSION")),
        format!("Operations: {muls} multiplications, {adds} additions, {} sin/cos calls.", b.trig.len()),
        "q: joint variables (radians for revolute joints; a prismatic joint's entry is unused); qd: joint rates.".to_owned(),
        format!("Parameters after qd: {}.", if b.params.is_empty() { "none".to_owned() } else { idents.parameter_doc(&b.params) }),
    ];
    let body = sx.expr(&e);
    let mut out = String::new();
    match lang {
        Lang::C => {
            out += &sx.comments(&about.iter().collect::<Vec<_>>());
            out += " */\n#include <math.h>\n\n";
            let mut params = vec![
                format!("const double q[{n}]"),
                format!("const double qd[{n}]"),
            ];
            params.extend(idents.params.iter().map(|p| format!("double {p}")));
            let _ = writeln!(
                out,
                "double energy({})\n{{\n    (void)q;\n    (void)qd;",
                params.join(", ")
            );
            out += &sx.trig_locals(&b.trig);
            if long {
                out += &sx.accumulate(total, &e, true);
                let _ = writeln!(out, "    return {total};\n}}");
            } else {
                let _ = writeln!(out, "    return {body};\n}}");
            }
        }
        Lang::Python => {
            out += &sx.comments(&about.iter().collect::<Vec<_>>());
            out += "\nimport math\n\n\n";
            let mut params = vec!["q".to_owned(), "qd".to_owned()];
            params.extend(idents.params.iter().cloned());
            let _ = writeln!(out, "def energy({}):", params.join(", "));
            out += &sx.trig_locals(&b.trig);
            if long {
                out += &sx.accumulate(total, &e, true);
                let _ = writeln!(out, "    return {total}");
            } else {
                let _ = writeln!(out, "    return {body}");
            }
        }
        Lang::Rust => {
            out += &sx.comments(&about.iter().collect::<Vec<_>>());
            let q = if body.contains("q[")
                || b.trig.iter().any(|t| sx.trig_arg(&t.arg).contains("q["))
            {
                "q"
            } else {
                "_q"
            };
            let qd = if body.contains("qd[") { "qd" } else { "_qd" };
            let mut params = vec![format!("{q}: &[f64; {n}]"), format!("{qd}: &[f64; {n}]")];
            params.extend(idents.params.iter().map(|p| format!("{p}: f64")));
            let _ = writeln!(
                out,
                "#[allow(clippy::all, non_snake_case)]\npub fn energy({}) -> f64 {{",
                params.join(", ")
            );
            out += &sx.trig_locals(&b.trig);
            if long {
                out += &sx.accumulate(total, &e, true);
                let _ = writeln!(out, "    {total}\n}}");
            } else {
                let _ = writeln!(out, "    {body}\n}}");
            }
        }
        Lang::Matlab => {
            let mut params = vec!["q".to_owned(), "qd".to_owned()];
            params.extend(idents.params.iter().cloned());
            let _ = writeln!(out, "function t = energy({})", params.join(", "));
            out += &sx.comments(&about.iter().collect::<Vec<_>>());
            out += &sx.trig_locals(&b.trig);
            if long {
                out += &sx.accumulate("t", &e, true);
                out += "end\n";
            } else {
                let _ = writeln!(out, "  t = {body};\nend");
            }
        }
        Lang::JavaScript => {
            out += &sx.comments(&about.iter().collect::<Vec<_>>());
            out += "\"use strict\";\n\n";
            let mut params = vec!["q".to_owned(), "qd".to_owned()];
            params.extend(idents.params.iter().cloned());
            let _ = writeln!(out, "function energy({}) {{", params.join(", "));
            out += &sx.trig_locals(&b.trig);
            if long {
                out += &sx.accumulate(total, &e, true);
                let _ = writeln!(out, "    return {total};\n}}");
            } else {
                let _ = writeln!(out, "    return {body};\n}}");
            }
            out += &js_exports(&["energy"]);
        }
    }
    Ok(out)
}

/// The parameters the generated function takes after q and qd, in order, with the symbol
/// each one takes its value from.
pub fn parameters(
    mech: &Mechanism,
    form: Form,
    links: RangeInclusive<usize>,
) -> Result<Vec<Parameter>, DeriveError> {
    let f = build(mech, form, &links, usize::MAX, u64::MAX)?;
    Ok(Idents::of(&f.params, &f.trig, &f.lets, &[]).parameters(&f.params))
}

/// The parameters of [`generate_energy`]'s function, in order.
pub fn energy_parameters(
    mech: &Mechanism,
    max_terms: usize,
) -> Result<Vec<Parameter>, DeriveError> {
    let omegas = derive::omegas(mech, mech.len(), max_terms)?;
    let energy = derive::rotational_energy(mech, &omegas, max_terms)?;
    let mut b = Builder::new(mech);
    b.poly(&energy);
    Ok(Idents::of(&b.params, &b.trig, &[], &[]).parameters(&b.params))
}
