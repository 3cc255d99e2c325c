//! `codegen --dynamics`: inverse_dynamics, mass_matrix, gravity and coriolis (and friction
//! with a drive train), each the nested
//! Newton–Euler program of `derive::rnea` printed line by line in every language, and (with
//! symbols) parameters(), the values fixed for a robot computed once.

use std::collections::BTreeSet;
use std::fmt::Write;

use super::{Builder, Expr, Idents, Lang, ParamKey, Parameter, Ref, Syntax, names};
use crate::algebra::{Atom, Rational};
use crate::derive::rnea::{self, Program, Quantity, Read, Val};
use crate::derive::{DeriveError, inertial};
use crate::mechanism::Mechanism;

/// One generated function.
struct Function {
    name: &'static str,
    /// What it is, for the header.
    about: &'static str,
    /// The arrays it reads before the parameters.
    reads: &'static [&'static str],
    /// Its result's identifier.
    result: &'static str,
    /// Lines, as (wanted identifier, expression).
    lets: Vec<(String, Expr)>,
    /// Offset of its first line among all functions' lines.
    first: usize,
    outputs: Vec<Expr>,
    shape: (usize, usize),
    /// The sin/cos locals and prismatic displacements it reads.
    trig: BTreeSet<usize>,
    slides: BTreeSet<usize>,
    cost: rnea::Cost,
    /// How many of its first lines are fixed for a robot ([`Program::setup`]).
    setup: usize,
}

/// A generated function's name, what it returns, the arrays it reads, and its result.
type Spec = (
    &'static str,
    &'static str,
    &'static [&'static str],
    &'static str,
);

/// Converts programs into expressions with one registry of parameters and sin/cos locals.
struct Converter<'m> {
    b: Builder<'m>,
    mech: &'m Mechanism,
    /// Each prismatic joint's displacement local: (joint, offset expression).
    slides: Vec<(usize, Expr)>,
}

impl Converter<'_> {
    fn atom(&mut self, atom: Atom, f: &mut Function) -> Ref {
        match atom {
            Atom::Rate(j) => Ref::Rate(j),
            Atom::Accel(j) => Ref::Accel(j),
            Atom::Sign(j) => Ref::Sign(j),
            Atom::Slide(j) => {
                let j = j as usize;
                let k = match self.slides.iter().position(|(joint, _)| *joint == j) {
                    Some(k) => k,
                    None => {
                        let link = self.mech.link(j);
                        let offset = inertial::length_poly(self.mech, &link.d, j, "d")
                            .map(|p| self.b.poly(&p))
                            .unwrap_or_default();
                        self.slides.push((j, offset));
                        self.slides.len() - 1
                    }
                };
                f.slides.insert(k);
                Ref::Slide(k)
            }
            Atom::Trig(t, angle) => {
                let r = self.b.trig(t, angle);
                if let Ref::Trig(k) = r {
                    f.trig.insert(k);
                }
                r
            }
            other => {
                // Parameters and symbols: the closed form's own conversion names them.
                let p = crate::algebra::Poly::atom(other).expect("atoms of a program pack");
                let e = self.b.poly(&p);
                match e.terms.first() {
                    Some((_, refs)) if refs.len() == 1 => refs[0],
                    // No parameter is a number; were one ever, its value is the literal.
                    Some((coef, _)) => Ref::Literal(*coef),
                    None => Ref::Literal(0.0),
                }
            }
        }
    }

    fn read(&mut self, r: Read, f: &mut Function) -> Ref {
        match r {
            Read::Atom(a) => self.atom(a, f),
            Read::Line(k) => Ref::Let(f.first + k),
        }
    }

    fn product(&mut self, coef: Rational, reads: &[Read], f: &mut Function) -> (f64, Vec<Ref>) {
        let mut c = self.b.double(&coef);
        let mut refs = Vec::with_capacity(reads.len());
        for r in reads {
            match self.read(*r, f) {
                Ref::Literal(x) => c *= x,
                other => refs.push(other),
            }
        }
        (c, refs)
    }

    fn value(&mut self, v: &Val, f: &mut Function) -> Expr {
        match v {
            Val::Zero => Expr::default(),
            Val::Const(c) => Expr {
                terms: vec![(self.b.double(c), Vec::new())],
            },
            Val::Ref(c, r) => Expr {
                terms: vec![self.product(c.clone(), &[*r], f)],
            },
        }
    }

    fn function(&mut self, program: &Program, spec: Spec, first: usize, links: usize) -> Function {
        let (name, about, reads, result) = spec;
        let mut f = Function {
            name,
            about,
            reads,
            result,
            lets: Vec::with_capacity(program.lines().len()),
            first,
            outputs: Vec::new(),
            shape: program.shape(),
            trig: BTreeSet::new(),
            slides: BTreeSet::new(),
            cost: program.cost(links),
            setup: program.setup(),
        };
        for (k, line) in program.lines().iter().enumerate() {
            let mut terms = Vec::with_capacity(line.sum.len() + 1);
            for p in &line.sum {
                let reads: Vec<Read> = std::iter::once(p.a).chain(p.b).collect();
                terms.push(self.product(p.coef.clone(), &reads, &mut f));
            }
            if !line.constant.is_zero() {
                terms.push((self.b.double(&line.constant), Vec::new()));
            }
            // A line fixed for a robot is a parameter of the link, whatever it was part of;
            // a grouped inertial parameter goes by its name (XX2, MX3, M2).
            let want = match line.inertial {
                Some((what, link)) => format!("{}{link}", what.name()),
                None if k < program.setup() => want(Quantity::Parameter, line.link, None),
                None => want(line.quantity, line.link, line.component),
            };
            f.lets.push((want, Expr { terms }));
        }
        f.outputs = program
            .outputs()
            .iter()
            .map(|v| self.value(v, &mut f))
            .collect();
        f
    }
}

/// The identifier a line would like: `w3x` for ω₃ₓ, `f2z`, `t4` for a partial result.
fn want(q: Quantity, link: usize, component: Option<u8>) -> String {
    let stem = match q {
        Quantity::Parameter => "k",
        Quantity::Omega => "w",
        Quantity::OmegaDot => "wd",
        Quantity::Accel => "a",
        Quantity::Force => "f",
        Quantity::Moment => "n",
        Quantity::Output => "o",
        Quantity::Temp => "t",
    };
    match component {
        Some(c) => format!("{stem}{link}{}", ["x", "y", "z"][c as usize]),
        None => format!("{stem}{link}"),
    }
}

/// Everything the file's four functions need, named.
struct Generated {
    functions: Vec<Function>,
    params: Vec<ParamKey>,
    idents: Idents,
    /// Identifiers of the prismatic displacement locals, and their expressions.
    slides: Vec<(usize, Expr, String)>,
    trig: Vec<super::TrigLocal>,
    /// `parameters`, when some function reads a value fixed for a robot.
    setup: Option<Setup>,
    /// Some line is a grouped inertial parameter (named XX2, MX3, M2, …).
    grouped: bool,
}

/// The function `parameters`: every value fixed for a robot that the other functions read
/// (the grouped inertial parameters, the file's symbols, sines of constant angles), computed
/// once from the file's parameters and passed to them as one array.
struct Setup {
    /// What each entry of the array is: a parameter, a sin/cos local or a line.
    slots: Vec<Ref>,
    /// The sin/cos locals it computes.
    trig: BTreeSet<usize>,
    /// The lines it computes (by their global index), reading canonical lines only.
    lets: Vec<(usize, Expr)>,
    /// The identifiers in its scope: the functions' own, with its lines named afresh (two
    /// functions' lines may share a name, not in `parameters`).
    idents: Idents,
    /// For each function, the identifiers it unpacks from the array and their entries.
    unpack: Vec<Vec<(String, usize)>>,
    /// Multiplications and additions of `parameters`.
    cost: (u64, u64),
}

/// The function that computes the values fixed for a robot, and the array it returns.
const SETUP_NAME: &str = "parameters";
const SETUP_ARRAY: &str = "par";
const SETUP_ABOUT: &str =
    "par, the values fixed for a robot that the other functions read, from the parameters";

/// Every reference of `e`.
fn refs(e: &Expr) -> impl Iterator<Item = &Ref> {
    e.terms.iter().flat_map(|(_, r)| r.iter())
}

fn setup(
    functions: &[Function],
    trig: &[super::TrigLocal],
    slides: &[(usize, Expr, String)],
    idents: &Idents,
    names: &names::Names,
) -> Option<Setup> {
    let total: usize = functions.iter().map(|f| f.lets.len()).sum();
    let mut hoisted = vec![false; total];
    for f in functions {
        hoisted[f.first..f.first + f.setup].fill(true);
    }
    let fixed_trig = |k: usize| matches!(trig[k].arg, super::TrigArg::Param(_));
    // Equal lines of different functions are computed once: a line's key is its
    // expression with the lines it reads replaced by their canonical ones.
    let mut canon: Vec<usize> = (0..total).collect();
    let mut seen: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
    let mut lets = Vec::new();
    // parameters() holds lines of several functions, so it names them in a scope of its own.
    let mut scope = names.clone();
    let mut own = idents.clone();
    for f in functions {
        for (k, (want, e)) in f.lets.iter().enumerate().take(f.setup) {
            let i = f.first + k;
            let e = Expr {
                terms: e
                    .terms
                    .iter()
                    .map(|(c, r)| {
                        let r = r
                            .iter()
                            .map(|r| match r {
                                Ref::Let(j) => Ref::Let(canon[*j]),
                                other => *other,
                            })
                            .collect();
                        (*c, r)
                    })
                    .collect(),
            };
            let key = format!("{:?}", e.terms);
            match seen.get(&key) {
                Some(&j) => canon[i] = j,
                None => {
                    seen.insert(key, i);
                    own.lets[i] = scope.fresh(want);
                    lets.push((i, e));
                }
            }
        }
    }
    // The order of the array's entries: parameters, sin/cos locals, lines.
    let rank = |r: &Ref| match r {
        Ref::Param(k) => (0, *k),
        Ref::Trig(k) => (1, *k),
        Ref::Let(k) => (2, *k),
        _ => (3, 0),
    };
    // What each function reads at every call that is fixed for a robot.
    let mut wanted: Vec<Vec<(Ref, Ref)>> = Vec::with_capacity(functions.len());
    for f in functions {
        let mut reads: Vec<Ref> = Vec::new();
        for (_, e) in &f.lets[f.setup..] {
            reads.extend(refs(e).copied());
        }
        for e in &f.outputs {
            reads.extend(refs(e).copied());
        }
        for &k in &f.slides {
            reads.extend(refs(&slides[k].1).copied());
        }
        for &k in &f.trig {
            if let super::TrigArg::Joint {
                offset: super::Offset::Param(p),
                ..
            } = trig[k].arg
            {
                reads.push(Ref::Param(p));
            }
        }
        // (what the function names it, the array entry's value)
        let mut mine: Vec<(Ref, Ref)> = Vec::new();
        let mut had = BTreeSet::new();
        for r in reads {
            let entry = match r {
                Ref::Param(_) => (r, r),
                Ref::Trig(k) if fixed_trig(k) => (r, r),
                Ref::Let(i) if hoisted[i] => (r, Ref::Let(canon[i])),
                _ => continue,
            };
            if had.insert(rank(&entry.0)) {
                mine.push(entry);
            }
        }
        wanted.push(mine);
    }
    let mut slots: Vec<Ref> = wanted.iter().flatten().map(|(_, v)| *v).collect();
    slots.sort_by_key(rank);
    slots.dedup();
    if slots.is_empty() {
        return None;
    }
    let slot = |v: &Ref| {
        slots
            .binary_search_by_key(&rank(v), rank)
            .expect("every entry is a slot")
    };
    let unpack = wanted
        .iter()
        .map(|mine| {
            let mut out: Vec<(String, usize)> = mine
                .iter()
                .map(|(name, v)| {
                    let ident = match name {
                        Ref::Param(k) => idents.params[*k].clone(),
                        Ref::Trig(k) => idents.trig[*k].clone(),
                        Ref::Let(i) => idents.lets[*i].clone(),
                        _ => unreachable!("only parameters, sin/cos locals and lines are entries"),
                    };
                    (ident, slot(v))
                })
                .collect();
            out.sort_by_key(|(_, s)| *s);
            out
        })
        .collect();
    let mut trig_used = BTreeSet::new();
    for (_, e) in &lets {
        for r in refs(e) {
            if let Ref::Trig(k) = r {
                trig_used.insert(*k);
            }
        }
    }
    for v in &slots {
        if let Ref::Trig(k) = v {
            trig_used.insert(*k);
        }
    }
    let mut cost = (0, 0);
    for (_, e) in &lets {
        let (m, a) = super::count(e);
        cost.0 += m;
        cost.1 += a;
    }
    Some(Setup {
        slots,
        trig: trig_used,
        lets,
        idents: own,
        unpack,
        cost,
    })
}

/// What each generated function is: its name, what it returns, its arrays, its result.
fn spec(f: rnea::Function, drive: bool) -> Spec {
    match f {
        rnea::Function::InverseDynamics if drive => (
            "inverse_dynamics",
            "tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd), the generalized forces, the drive train included",
            &["q", "qd", "qdd"],
            "tau",
        ),
        rnea::Function::MassMatrix if drive => (
            "mass_matrix",
            "M(q), the mass matrix, the rotor inertias on its diagonal",
            &["q"],
            "M",
        ),
        rnea::Function::InverseDynamics => (
            "inverse_dynamics",
            "tau = M(q) qdd + C(q, qd) qd + G(q), the generalized forces",
            &["q", "qd", "qdd"],
            "tau",
        ),
        rnea::Function::MassMatrix => ("mass_matrix", "M(q), the mass matrix", &["q"], "M"),
        rnea::Function::Gravity => ("gravity", "G(q), the gravity forces", &["q"], "G"),
        rnea::Function::Coriolis => (
            "coriolis",
            "C(q, qd), the Coriolis matrix from the Christoffel symbols (C qd is the velocity term)",
            &["q", "qd"],
            "C",
        ),
        rnea::Function::VelocityTerms => (
            "velocity_terms",
            "C(q, qd) qd, the velocity terms (Coriolis and centrifugal)",
            &["q", "qd"],
            "cqd",
        ),
        rnea::Function::Friction => (
            "friction",
            "F(qd) = Fv qd + Fs(qd), the drive train's friction (Coulomb's sign is 0 at rest)",
            &["qd"],
            "F",
        ),
    }
}

/// The functions `codegen --dynamics` writes unless told which: [`ALL_FUNCTIONS`], and
/// `friction` for a mechanism with a drive train.
pub fn default_functions(mech: &Mechanism) -> Vec<rnea::Function> {
    let mut out = ALL_FUNCTIONS.to_vec();
    if mech.has_drive_train() {
        out.push(rnea::Function::Friction);
    }
    out
}

/// The four functions `codegen --dynamics` writes unless told which.
pub const ALL_FUNCTIONS: [rnea::Function; 4] = [
    rnea::Function::InverseDynamics,
    rnea::Function::MassMatrix,
    rnea::Function::Gravity,
    rnea::Function::Coriolis,
];

fn generated(
    mech: &Mechanism,
    which: &[rnea::Function],
    max_terms: usize,
) -> Result<Generated, DeriveError> {
    let n = mech.len();
    let programs = which
        .iter()
        .map(|&f| rnea::program(mech, f, max_terms))
        .collect::<Result<Vec<Program>, _>>()?;
    let mut conv = Converter {
        b: Builder::new(mech),
        mech,
        slides: Vec::new(),
    };
    let mut functions = Vec::with_capacity(which.len());
    let mut first = 0;
    for (program, &f) in programs.iter().zip(which) {
        let f = conv.function(program, spec(f, mech.has_drive_train()), first, n);
        conv.b.check_doubles(f.name)?;
        first += f.lets.len();
        functions.push(f);
    }
    let params = conv.b.params.clone();
    let trig = conv.b.trig.clone();
    let mut names = names::Names::new();
    let param_idents: Vec<String> = params
        .iter()
        .map(|p| names.parameter(&p.symbol()))
        .collect();
    let trig_idents: Vec<String> = trig.iter().map(|t| names.fresh(&t.want)).collect();
    let slides: Vec<(usize, Expr, String)> = conv
        .slides
        .iter()
        .map(|(j, e)| (*j, e.clone(), names.fresh(&format!("d{j}"))))
        .collect();
    // Each function's lines are named in its own scope (every function reads w2, not w2_3),
    // after the parameters and locals every function shares.
    let lets: Vec<String> = functions
        .iter()
        .flat_map(|f| {
            let mut scope = names.clone();
            f.lets
                .iter()
                .map(|(w, _)| scope.fresh(w))
                .collect::<Vec<_>>()
        })
        .collect();
    let idents = Idents {
        params: param_idents,
        trig: trig_idents,
        lets,
        sums: Vec::new(),
        slides: slides.iter().map(|(_, _, name)| name.clone()).collect(),
    };
    let setup = setup(&functions, &trig, &slides, &idents, &names);
    let grouped = programs
        .iter()
        .any(|p| p.lines().iter().any(|l| l.inertial.is_some()));
    Ok(Generated {
        functions,
        params,
        idents,
        slides,
        trig,
        setup,
        grouped,
    })
}

/// The file's parameters the generated dynamics functions take, in order (after their
/// arrays, or through `parameters`: see [`dynamics_signature_of`]).
pub fn dynamics_parameters(
    mech: &Mechanism,
    max_terms: usize,
) -> Result<Vec<Parameter>, DeriveError> {
    dynamics_parameters_of(mech, &default_functions(mech), max_terms)
}

/// The file's parameters of [`generate_dynamics_of`]'s functions, in order.
pub fn dynamics_parameters_of(
    mech: &Mechanism,
    which: &[rnea::Function],
    max_terms: usize,
) -> Result<Vec<Parameter>, DeriveError> {
    Ok(dynamics_signature_of(mech, which, max_terms)?.parameters)
}

/// How the generated dynamics functions are called.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DynamicsSignature {
    /// The file's parameters, in order: what every function takes after its arrays, or,
    /// with `setup`, what `parameters` takes.
    pub parameters: Vec<Parameter>,
    /// `Some(k)`: the code has a function `parameters(…)` that returns the k values fixed
    /// for a robot (the grouped inertial parameters, say), and every other function takes
    /// that array `par` after its own arrays instead of the parameters.
    pub setup: Option<usize>,
}

/// The calling convention of [`generate_dynamics_of`]'s functions.
pub fn dynamics_signature_of(
    mech: &Mechanism,
    which: &[rnea::Function],
    max_terms: usize,
) -> Result<DynamicsSignature, DeriveError> {
    Ok(signature(&generated(mech, which, max_terms)?))
}

fn signature(g: &Generated) -> DynamicsSignature {
    DynamicsSignature {
        parameters: g.idents.parameters(&g.params),
        setup: g.setup.as_ref().map(|s| s.slots.len()),
    }
}

/// An argument of a generated function: an array of n numbers (`q`, `par`) or a number.
#[derive(Clone)]
enum Arg {
    Array(&'static str, usize),
    Scalar(String),
}

impl Arg {
    fn name(&self) -> &str {
        match self {
            Arg::Array(a, _) => a,
            Arg::Scalar(p) => p,
        }
    }
}

/// One generated function, ready to print in any language: its arguments, the statements of
/// its body, and the values it returns, row by row.
struct Emitted {
    name: &'static str,
    about: &'static str,
    args: Vec<Arg>,
    result: &'static str,
    /// Rows and columns of the result (n × 1 for a vector).
    shape: (usize, usize),
    body: String,
    values: Vec<String>,
}

impl Emitted {
    /// The result as Python, Rust and JavaScript write it: `[a, b]`, or a list of rows,
    /// after `lead`.
    fn list(&self, lead: &str) -> String {
        let (r, c) = self.shape;
        if c == 1 {
            return format!("    {lead}[{}]\n", self.values.join(", "));
        }
        let mut out = format!("    {lead}[\n");
        for row in self.values.chunks(c).take(r) {
            out += &format!("        [{}],\n", row.join(", "));
        }
        out += "    ]\n";
        out
    }

    fn print(&self, lang: Lang) -> String {
        let (r, c) = self.shape;
        let names: Vec<&str> = self.args.iter().map(Arg::name).collect();
        let mut out = String::new();
        match lang {
            Lang::C => {
                let mut args: Vec<String> = self
                    .args
                    .iter()
                    .map(|a| match a {
                        Arg::Array(a, len) => format!("const double {a}[{len}]"),
                        Arg::Scalar(p) => format!("double {p}"),
                    })
                    .collect();
                args.push(format!("double {}[{}]", self.result, r * c));
                let _ = writeln!(
                    out,
                    "\n/* {}. */\nvoid {}({})\n{{",
                    self.about,
                    self.name,
                    args.join(", ")
                );
                for a in &names {
                    let _ = writeln!(out, "    (void){a};");
                }
                out += &self.body;
                for (k, v) in self.values.iter().enumerate() {
                    let _ = writeln!(out, "    {}[{k}] = {v};", self.result);
                }
                out += "}\n";
            }
            Lang::Python => {
                let _ = writeln!(
                    out,
                    "\n\ndef {}({}):\n    \"\"\"{}.\"\"\"",
                    self.name,
                    names.join(", "),
                    self.about
                );
                out += &self.body;
                out += &self.list("return ");
            }
            Lang::Rust => {
                let args: Vec<String> = self
                    .args
                    .iter()
                    .map(|a| match a {
                        Arg::Array(a, len) => format!("{a}: &[f64; {len}]"),
                        Arg::Scalar(p) => format!("{p}: f64"),
                    })
                    .collect();
                let ret = if c == 1 {
                    format!("[f64; {r}]")
                } else {
                    format!("[[f64; {c}]; {r}]")
                };
                let _ = writeln!(
                    out,
                    "\n/// {}.\n#[allow(clippy::all, non_snake_case, unused_variables)]\npub fn {}({}) -> {ret} {{",
                    self.about,
                    self.name,
                    args.join(", ")
                );
                out += &self.body;
                out += &self.list("");
                out += "}\n";
            }
            Lang::Matlab => {
                let _ = writeln!(
                    out,
                    "    function {} = {}({})\n      % {}.",
                    self.result,
                    self.name,
                    names.join(", "),
                    self.about
                );
                out += &self.body;
                let rows: Vec<String> = (0..r)
                    .map(|row| self.values[row * c..(row + 1) * c].join(", "))
                    .collect();
                let _ = writeln!(
                    out,
                    "      {} = [{}];\n    end",
                    self.result,
                    rows.join("; ")
                );
            }
            Lang::JavaScript => {
                let _ = writeln!(
                    out,
                    "\n// {}.\nfunction {}({}) {{",
                    self.about,
                    self.name,
                    names.join(", ")
                );
                out += &self.body;
                out += self.list("return ").trim_end();
                out += ";\n}\n";
            }
        }
        out
    }
}

/// The source of the four functions; the header names the mechanism, dhomega's version,
/// each function's operation count and the parameters.
pub fn generate_dynamics(
    mech: &Mechanism,
    lang: Lang,
    max_terms: usize,
) -> Result<String, DeriveError> {
    generate_dynamics_of(mech, lang, &default_functions(mech), max_terms)
}

/// [`generate_dynamics`] for the functions `which` alone, in that order (a long chain's
/// `inverse_dynamics` without the n³ lines of its `coriolis`, say).
pub fn generate_dynamics_of(
    mech: &Mechanism,
    lang: Lang,
    which: &[rnea::Function],
    max_terms: usize,
) -> Result<String, DeriveError> {
    Ok(print(mech, lang, &generated(mech, which, max_terms)?))
}

/// [`generate_dynamics_of`] and [`dynamics_signature_of`] from one build of the programs.
pub fn generate_dynamics_signed_of(
    mech: &Mechanism,
    lang: Lang,
    which: &[rnea::Function],
    max_terms: usize,
) -> Result<(String, DynamicsSignature), DeriveError> {
    let g = generated(mech, which, max_terms)?;
    Ok((print(mech, lang, &g), signature(&g)))
}

/// The source of the functions of `g`.
fn print(mech: &Mechanism, lang: Lang, g: &Generated) -> String {
    let sx = Syntax {
        lang,
        idents: &g.idents,
    };
    let n = mech.len();
    let name = mech.name().unwrap_or("mechanism");
    let mut about = vec![
        format!("The equations of motion of {name}: tau = M(q) qdd + C(q, qd) qd + G(q)."),
        format!(
            "Generated by dhomega {} from the {} DH table (nested form: the recursive Newton-Euler algorithm as straight-line code).",
            env!("CARGO_PKG_VERSION"),
            mech.convention().name()
        ),
        "q: joint variables (radians for a revolute joint, the displacement for a prismatic one); qd: joint rates; qdd: joint accelerations.".to_owned(),
        format!("Matrices are {n}-by-{n}; C and Rust store them row by row (M[i*{n} + j] in C)."),
    ];
    for f in &g.functions {
        about.push(format!(
            "{}: {}; {} multiplications, {} additions.",
            f.name, f.about, f.cost.mul, f.cost.add
        ));
    }
    match &g.setup {
        Some(setup) => {
            about.push(format!(
                "parameters: the {} values fixed for a robot that the other functions read (the grouped inertial parameters and other constants); {} multiplications, {} additions. Call it once per robot and pass its result par after the arrays.",
                setup.slots.len(),
                setup.cost.0,
                setup.cost.1
            ));
            about.push(if g.params.is_empty() {
                "parameters() takes no parameters: every value of the file is a number, and what it computes (sines and cosines of the numeric angles, their products) is fixed for the robot.".to_owned()
            } else {
                format!(
                    "Parameters of parameters(): {}.",
                    g.idents.parameter_doc(&g.params)
                )
            });
            if g.grouped {
                about.push("XX2, XY2, ..., MX2, MY2, MZ2, M2 are link 2's inertial parameters about its frame's origin, in its frame, grouped by Khalil and Gautier's rules (the part its own joint cannot move carried to the link before); the same for every link.".to_owned());
            }
        }
        None if !g.params.is_empty() => about.push(format!(
            "Parameters after the arrays, in every function: {}.",
            g.idents.parameter_doc(&g.params)
        )),
        None => {}
    }
    let takes_g = g.params.contains(&ParamKey::Generated("g".to_owned()));
    let gravity_note = match (mech.gravity(), takes_g) {
        (Some(_), _) => "Gravity is the file's vector, in the base frame.",
        (None, true) => "Gravity is g along -z0 (the parameter g, e.g. 9.81).",
        (None, false) => "Gravity is along -z0 and does not enter these equations.",
    };
    about.push(gravity_note.to_owned());
    let lines: Vec<&String> = about.iter().collect();
    let mut out = String::new();
    // An entry of the array `parameters` returns.
    let entry = |slot: usize| match lang {
        Lang::Matlab => format!("{SETUP_ARRAY}({})", slot + 1),
        _ => format!("{SETUP_ARRAY}[{slot}]"),
    };
    let preamble = |index: usize, f: &Function| -> String {
        let mut body = String::new();
        if let Some(setup) = &g.setup {
            for (ident, slot) in &setup.unpack[index] {
                body += &sx.local(ident, &entry(*slot));
            }
        }
        for k in &f.trig {
            let t = &g.trig[*k];
            if g.setup.is_some() && matches!(t.arg, super::TrigArg::Param(_)) {
                continue;
            }
            body += &sx.local(&g.idents.trig[*k], &sx.call(t.trig, &sx.trig_arg(&t.arg)));
        }
        for k in &f.slides {
            let (j, offset, ident) = &g.slides[*k];
            let q = sx.q(*j);
            let value = if offset.terms.is_empty() {
                q
            } else {
                format!("{q} + {}", sx.expr(offset))
            };
            body += &sx.local(ident, &value);
        }
        let skip = if g.setup.is_some() { f.setup } else { 0 };
        for (k, (_, e)) in f.lets.iter().enumerate().skip(skip) {
            body += &sx.local(&g.idents.lets[f.first + k], &sx.expr(e));
        }
        body
    };
    // The body of `parameters` and the values it returns.
    let setup_body = |setup: &Setup| -> (String, Vec<String>) {
        let sx = Syntax {
            lang,
            idents: &setup.idents,
        };
        let mut body = String::new();
        for &k in &setup.trig {
            let t = &g.trig[k];
            body += &sx.local(&g.idents.trig[k], &sx.call(t.trig, &sx.trig_arg(&t.arg)));
        }
        for (i, e) in &setup.lets {
            body += &sx.local(&setup.idents.lets[*i], &sx.expr(e));
        }
        let values = setup.slots.iter().map(|r| sx.reference(r)).collect();
        (body, values)
    };
    let all_params = &g.idents.params;
    // What each function takes after its arrays: par, or the parameters themselves.
    let setup_len = g.setup.as_ref().map(|s| s.slots.len());
    let after: Vec<Arg> = match setup_len {
        Some(k) => vec![Arg::Array(SETUP_ARRAY, k)],
        None => all_params.iter().map(|p| Arg::Scalar(p.clone())).collect(),
    };
    let mut emitted: Vec<Emitted> = Vec::with_capacity(g.functions.len() + 1);
    if let Some(setup) = &g.setup {
        let (body, values) = setup_body(setup);
        emitted.push(Emitted {
            name: SETUP_NAME,
            about: SETUP_ABOUT,
            args: all_params.iter().map(|p| Arg::Scalar(p.clone())).collect(),
            result: SETUP_ARRAY,
            shape: (values.len(), 1),
            body,
            values,
        });
    }
    for (index, f) in g.functions.iter().enumerate() {
        let mut args: Vec<Arg> = f.reads.iter().map(|a| Arg::Array(a, n)).collect();
        args.extend(after.iter().cloned());
        emitted.push(Emitted {
            name: f.name,
            about: f.about,
            args,
            result: f.result,
            shape: f.shape,
            body: preamble(index, f),
            values: f.outputs.iter().map(|e| sx.expr(e)).collect(),
        });
    }
    match lang {
        Lang::C => {
            out += &sx.comments(&lines);
            out += " */\n#include <math.h>\n";
        }
        Lang::Python => {
            out += &sx.comments(&lines);
            out += "\nimport math\n";
        }
        Lang::Rust => out += &sx.comments(&lines),
        Lang::Matlab => {
            out += "classdef dynamics\n";
            out += &sx.comments(&lines);
            let _ = writeln!(
                out,
                "% Call as dynamics.{}(...), each function as a static method; save the file as dynamics.m.",
                g.functions.first().map_or("inverse_dynamics", |f| f.name)
            );
            out += "  methods (Static)\n";
        }
        Lang::JavaScript => {
            out += &sx.comments(&lines);
            out += "\"use strict\";\n";
        }
    }
    for e in &emitted {
        out += &e.print(lang);
    }
    match lang {
        Lang::Matlab => out += "  end\nend\n",
        Lang::JavaScript => {
            let names: Vec<&str> = emitted.iter().map(|e| e.name).collect();
            out += &super::js_exports(&names);
        }
        _ => {}
    }
    out
}
