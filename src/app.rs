//! The commands behind the CLI, as plain functions: read input, run, render to a string, write atomically.

use std::fmt;
use std::io::{Read, Write};
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use crate::derive::{self, DeriveError, Method};
use crate::mechanism::{self, LoadError, Mechanism};
use crate::render::{self, Format, Frame, Report, Style};
use crate::verify::VerifyOptions;

/// Everything a command can fail with; [`Error::exit_code`] maps it to the process status.
#[derive(Debug)]
pub enum Error {
    /// The mechanism file is malformed; rendered with its source line.
    Load(Box<LoadFailure>),
    /// Reading the input failed.
    Read {
        path: String,
        error: std::io::Error,
    },
    /// Writing the output failed.
    Write {
        path: String,
        error: std::io::Error,
    },
    /// `--links` does not name links of the mechanism.
    Links(LinksError),
    Derive(DeriveError),
    /// `eval` got values it cannot use.
    Eval(EvalError),
    /// Options that do not go together.
    Conflict(&'static str),
    /// Neither a file nor a shipped mechanism's name.
    UnknownName(String),
}

/// Why `eval`'s values were refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// `--theta` or `--rate` has the wrong number of entries.
    Count {
        option: &'static str,
        given: usize,
        links: usize,
    },
    /// An entry is not a number (or, for angles, not a numeric angle).
    Value {
        option: &'static str,
        index: usize,
        text: String,
    },
    /// A symbol of the file has no `--set NAME=VALUE`.
    MissingSymbol(String),
    /// `--set` names a symbol the file does not use, or is not `NAME=VALUE`.
    BadSet(String),
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::Count {
                option,
                given,
                links,
            } => write!(
                f,
                "{option} has {given} values but the mechanism has {links} joints: give one per joint, comma-separated"
            ),
            EvalError::Value {
                option,
                index,
                text,
            } => write!(
                f,
                "{option} value {index} \"{text}\" is not a number{}",
                if *option == "--theta" {
                    " or a numeric angle such as 90, \"pi/2\" or \"0.5rad\""
                } else {
                    ""
                }
            ),
            EvalError::MissingSymbol(name) => write!(
                f,
                "the file's symbol `{name}` has no value: add --set {name}=VALUE"
            ),
            EvalError::BadSet(text) => write!(
                f,
                "invalid --set \"{text}\": expected NAME=VALUE for a symbol of the file"
            ),
        }
    }
}

/// A malformed file, with what it takes to show the error in place.
#[derive(Debug)]
pub struct LoadFailure {
    pub path: String,
    pub source: Vec<u8>,
    pub error: LoadError,
}

/// Why a `--links` argument was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinksError {
    Syntax(String),
    Empty {
        first: usize,
        last: usize,
    },
    OutOfRange {
        requested: usize,
        links: usize,
    },
    /// `ops --links N` outside 1..=MAX_OPS_LINKS.
    OpsRows {
        requested: usize,
        max: usize,
    },
}

impl fmt::Display for LinksError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinksError::Syntax(s) => write!(
                f,
                "invalid --links \"{s}\": expected a link number or a range such as 2..3, 2.. or ..3"
            ),
            LinksError::Empty { first, last } => {
                write!(f, "invalid --links {first}..{last}: the range is empty")
            }
            LinksError::OpsRows { requested, max } => write!(
                f,
                "invalid --links {requested}: ops prints tables for 1 to {max} links"
            ),
            LinksError::OutOfRange { requested, links } => write!(
                f,
                "invalid --links: link {requested} does not exist, the mechanism has links 1..{links}"
            ),
        }
    }
}

impl Error {
    /// 2 for bad input (file or arguments), 1 for I/O and derivation failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Load(_) | Error::Links(_) | Error::Eval(_) | Error::Conflict(_) => 2,
            Error::Read { .. } | Error::Write { .. } | Error::Derive(_) | Error::UnknownName(_) => {
                1
            }
        }
    }

    /// The message for stderr, ending with a newline.
    pub fn render(&self) -> String {
        match self {
            Error::Load(f) => f.error.render(&f.path, &f.source),
            Error::Derive(e @ DeriveError::TooManyTerms { .. }) => format!(
                "error: {e}\n  = help: use --form nested, whose size grows only linearly with the links, or raise --max-terms\n"
            ),
            Error::UnknownName(name) => {
                let names: Vec<&str> = crate::library::SHIPPED.iter().map(|s| s.name).collect();
                let close = names
                    .iter()
                    .find(|n| n.starts_with(name.as_str()) || name.starts_with(*n))
                    .map(|n| format!("did you mean `{n}`? "))
                    .unwrap_or_default();
                format!(
                    "error: {self}\n  = help: {close}shipped mechanisms: {}\n",
                    names.join(", ")
                )
            }
            other => format!("error: {other}\n"),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Load(failure) => write!(f, "{}: {}", failure.path, failure.error),
            Error::Read { path, error } => write!(f, "cannot read {path}: {}", lower(error)),
            Error::Write { path, error } => write!(f, "cannot write {path}: {}", lower(error)),
            Error::Links(e) => e.fmt(f),
            Error::Derive(e) => e.fmt(f),
            Error::Eval(e) => e.fmt(f),
            Error::Conflict(why) => f.write_str(why),
            Error::UnknownName(name) => write!(
                f,
                "cannot read {name}: no such file, and no shipped mechanism has that name"
            ),
        }
    }
}

impl std::error::Error for Error {}

/// The OS message, without its `(os error N)` tail, starting lowercase.
fn lower(e: &std::io::Error) -> String {
    let text = e.to_string();
    let text = text.split(" (os error").next().unwrap_or(&text).to_owned();
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => text,
    }
}

/// The bytes of `path`, or of standard input for `-`.
pub fn read_input(path: &str) -> Result<Vec<u8>, Error> {
    let read_error = |error| Error::Read {
        path: path.to_owned(),
        error,
    };
    if path == "-" {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .map_err(read_error)?;
        return Ok(bytes);
    }
    if Path::new(path).is_dir() {
        return Err(read_error(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "it is a directory, expected a mechanism file",
        )));
    }
    std::fs::read(path).map_err(read_error)
}

/// Reads and validates a mechanism file (`-` for standard input), or a shipped mechanism
/// by name (`puma560`); a path that exists always wins over a name.
pub fn load_mechanism(path: &str) -> Result<Mechanism, Error> {
    if path != "-" && !Path::new(path).exists() {
        if let Some(shipped) = crate::library::find(path) {
            let shown = format!("{path} (shipped)");
            return mechanism::load(shipped.text.as_bytes()).map_err(|error| {
                Error::Load(Box::new(LoadFailure {
                    path: shown,
                    source: shipped.text.as_bytes().to_vec(),
                    error,
                }))
            });
        }
        if !path.contains(['/', '.']) {
            return Err(Error::UnknownName(path.to_owned()));
        }
    }
    let bytes = read_input(path)?;
    let shown = if path == "-" { "<stdin>" } else { path };
    mechanism::load(&bytes).map_err(|error| {
        Error::Load(Box::new(LoadFailure {
            path: shown.to_owned(),
            source: bytes,
            error,
        }))
    })
}

/// Parses `--links`: `3`, `2..3`, `2..=3`, `2..`, `..3` (inclusive, 1-based).
pub fn parse_links(spec: &str, links: usize) -> Result<RangeInclusive<usize>, LinksError> {
    let syntax = || LinksError::Syntax(spec.to_owned());
    let number = |s: &str| s.trim().parse::<usize>().map_err(|_| syntax());
    let spec_t = spec.trim();
    let (first, last) = match spec_t.split_once("..") {
        None => {
            let n = number(spec_t)?;
            (n, n)
        }
        Some((a, b)) => {
            let b = b.strip_prefix('=').unwrap_or(b);
            let first = if a.trim().is_empty() { 1 } else { number(a)? };
            let last = if b.trim().is_empty() {
                links
            } else {
                number(b)?
            };
            (first, last)
        }
    };
    for requested in [first, last] {
        if requested == 0 || requested > links {
            return Err(LinksError::OutOfRange { requested, links });
        }
    }
    if first > last {
        return Err(LinksError::Empty { first, last });
    }
    Ok(first..=last)
}

/// Options of `dhomega derive`.
pub struct DeriveOptions {
    pub format: Format,
    pub links: Option<String>,
    pub max_terms: usize,
    pub method: Method,
    pub frame: Frame,
    /// Print the recursion link by link (B_i, the row vector, the product).
    pub steps: bool,
    /// Print the nested form (a straight-line program) instead of the closed form.
    pub nested: bool,
    /// Report the derivation's time and monomial count on standard error.
    pub stats: bool,
    /// Print the angular Jacobians J_i (ω = J_i Θ̇) instead of ω.
    pub jacobian: bool,
    /// Print the angular accelerations ε = dω/dt instead of ω.
    pub acceleration: bool,
    /// Print the rotational kinetic energy as the mass matrix M (T = ½ Θ̇ᵀ M Θ̇).
    pub energy: bool,
    pub style: Style,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            format: Format::Text,
            links: None,
            max_terms: derive::DEFAULT_MAX_TERMS,
            method: Method::Dependence20,
            frame: Frame::Link,
            steps: false,
            nested: false,
            stats: false,
            jacobian: false,
            acceleration: false,
            energy: false,
            style: Style::default(),
        }
    }
}

/// Runs `derive` on a loaded mechanism and returns the whole output.
pub fn derive(mech: &Mechanism, options: &DeriveOptions) -> Result<String, Error> {
    derive_output(mech, options).map(Output::into_string)
}

/// What `derive` prints. A closed form stays polynomials until it is written, and is
/// printed straight into the writer: a long chain's expansion is never held as text.
pub enum Output<'m> {
    Text(String),
    Closed(ClosedForm<'m>),
}

/// The derived vectors of a closed-form `derive`, with what it takes to print them.
pub struct ClosedForm<'m> {
    mechanism: &'m Mechanism,
    omegas: Vec<derive::Vec3>,
    links: RangeInclusive<usize>,
    frame: Frame,
    method: Method,
    style: Style,
    acceleration: bool,
    format: Format,
}

impl ClosedForm<'_> {
    fn report(&self) -> Report<'_> {
        Report {
            mechanism: self.mechanism,
            omegas: &self.omegas,
            links: self.links.clone(),
            frame: self.frame,
            method: self.method,
            style: self.style,
            acceleration: self.acceleration,
        }
    }
}

impl Output<'_> {
    /// Writes the whole output to `out`.
    pub fn write_to(&self, out: &mut dyn Write) -> std::io::Result<()> {
        match self {
            Output::Text(text) => out.write_all(text.as_bytes()),
            Output::Closed(closed) => render::render_to(closed.format, &closed.report(), out),
        }
    }

    pub fn into_string(self) -> String {
        match self {
            Output::Text(text) => text,
            Output::Closed(closed) => render::render(closed.format, &closed.report()),
        }
    }
}

/// `dhomega derive`: everything is derived before anything is printed, so an error
/// never leaves half an answer behind.
pub fn derive_output<'m>(
    mech: &'m Mechanism,
    options: &DeriveOptions,
) -> Result<Output<'m>, Error> {
    let links = match &options.links {
        Some(spec) => parse_links(spec, mech.len()).map_err(Error::Links)?,
        None => 1..=mech.len(),
    };
    let upto = *links.end();
    if options.steps {
        if options.frame != Frame::Link || options.method != Method::Dependence20 {
            return Err(Error::Conflict(
                "--steps shows the recursion of dependence (20) in link frames: drop --method and --frame",
            ));
        }
        if matches!(options.format, Format::Ascii | Format::Json) {
            return Err(Error::Conflict(
                "--steps is printed with --format text, latex or markdown",
            ));
        }
        let steps = derive::steps(mech, upto, options.max_terms).map_err(Error::Derive)?;
        let shown: Vec<_> = steps
            .into_iter()
            .filter(|s| links.contains(&s.link))
            .collect();
        return render::render_steps(options.format, mech, &shown, options.style)
            .map(Output::Text)
            .ok_or(Error::Conflict("--steps has no form in this format"));
    }
    if options.nested {
        if options.frame != Frame::Link || options.method != Method::Dependence20 {
            return Err(Error::Conflict(
                "--form nested is the program of dependence (20) in link frames: drop --method and --frame",
            ));
        }
        let program = derive::nested(mech, upto).map_err(|e| Error::Derive(e.into()))?;
        let omegas = Vec::new();
        let report = Report {
            mechanism: mech,
            omegas: &omegas,
            links,
            frame: options.frame,
            method: options.method,
            style: options.style,
            acceleration: false,
        };
        return render::render_nested(options.format, &report, &program)
            .map(Output::Text)
            .ok_or(Error::Conflict(
                "--form nested is printed as text, ascii, latex or markdown",
            ));
    }
    let started = std::time::Instant::now();
    let omegas = match options.frame {
        Frame::Link => derive::omegas_by(options.method, mech, upto, options.max_terms),
        Frame::Base => derive::omegas_base(mech, upto),
    }
    .map_err(Error::Derive)?;
    if options.stats {
        let monomials: usize = omegas.iter().flat_map(|w| w.iter().map(|p| p.len())).sum();
        eprintln!(
            "stats: {} links, {monomials} monomials in all, derived in {:.6} s",
            omegas.len(),
            started.elapsed().as_secs_f64()
        );
    }
    let omegas = if options.acceleration {
        derive::accelerations(mech, &omegas).map_err(Error::Derive)?
    } else {
        omegas
    };
    let report = Report {
        mechanism: mech,
        omegas: &omegas,
        links: links.clone(),
        frame: options.frame,
        method: options.method,
        style: options.style,
        acceleration: options.acceleration,
    };
    if [options.jacobian, options.acceleration, options.energy]
        .iter()
        .filter(|x| **x)
        .count()
        > 1
    {
        return Err(Error::Conflict(
            "--jacobian, --acceleration and --energy go one at a time",
        ));
    }
    if options.energy {
        if options.frame != Frame::Link {
            return Err(Error::Conflict(
                "--energy uses ω_ii in link frames: drop --frame base",
            ));
        }
        let all = derive::omegas(mech, mech.len(), options.max_terms).map_err(Error::Derive)?;
        let m = derive::mass_matrix(mech, &all).map_err(Error::Derive)?;
        let report = Report {
            mechanism: mech,
            omegas: &all,
            links: 1..=mech.len(),
            frame: options.frame,
            method: options.method,
            style: options.style,
            acceleration: false,
        };
        return Ok(Output::Text(render::render_energy(
            options.format,
            &report,
            &m,
        )));
    }
    if options.jacobian {
        let jacobians = links
            .map(|i| Ok((i, derive::jacobian(&omegas[i - 1], mech.len())?)))
            .collect::<Result<Vec<_>, DeriveError>>()
            .map_err(Error::Derive)?;
        return Ok(Output::Text(render::render_jacobian(
            options.format,
            &report,
            &jacobians,
        )));
    }
    Ok(Output::Closed(ClosedForm {
        mechanism: mech,
        omegas,
        links,
        frame: options.frame,
        method: options.method,
        style: options.style,
        acceleration: options.acceleration,
        format: options.format,
    }))
}

/// Options of `dhomega eval`: comma-separated joint values and rates, and symbol values.
pub struct EvalOptions {
    pub theta: String,
    pub rate: String,
    pub set: Vec<String>,
}

fn angle_values(option: &'static str, list: &str, mech: &Mechanism) -> Result<Vec<f64>, EvalError> {
    let entries: Vec<&str> = list.split(',').map(str::trim).collect();
    if entries.len() != mech.len() {
        return Err(EvalError::Count {
            option,
            given: entries.len(),
            links: mech.len(),
        });
    }
    entries
        .iter()
        .enumerate()
        .map(|(i, text)| {
            let bad = || EvalError::Value {
                option,
                index: i + 1,
                text: (*text).to_owned(),
            };
            if option == "--rate" {
                return text
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(bad);
            }
            mechanism::parse_angle(text, mech.angle_unit())
                .ok()
                .and_then(|v| v.radians())
                .ok_or_else(bad)
        })
        .collect()
}

/// Formats a value for reading: at most 12 significant decimals, no `-0`.
fn number(x: f64) -> String {
    if x.abs() < 1e-14 {
        return "0".to_owned();
    }
    let s = format!("{x:.12}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.replace('-', "−")
}

/// Runs `eval`: ω_ii as numbers at the given joint angles (in the file's unit) and rates.
pub fn eval(mech: &Mechanism, options: &EvalOptions) -> Result<String, Error> {
    let q = angle_values("--theta", &options.theta, mech).map_err(Error::Eval)?;
    let rates = angle_values("--rate", &options.rate, mech).map_err(Error::Eval)?;
    let names = crate::numeric::angle_symbol_names(mech);
    let mut point = crate::numeric::Point {
        q,
        rates,
        ..Default::default()
    };
    for item in &options.set {
        let bad = || Error::Eval(EvalError::BadSet(item.clone()));
        let (name, value) = item.split_once('=').ok_or_else(bad)?;
        let name = name.trim();
        if !names.iter().any(|n| n == name) {
            return Err(bad());
        }
        let value = mechanism::parse_angle(value, mech.angle_unit())
            .ok()
            .and_then(|v| v.radians())
            .ok_or_else(bad)?;
        point.symbols.insert(name.to_owned(), value);
    }
    if let Some(missing) = names.iter().find(|n| !point.symbols.contains_key(*n)) {
        return Err(Error::Eval(EvalError::MissingSymbol(missing.clone())));
    }
    let omegas =
        derive::omegas(mech, mech.len(), derive::DEFAULT_MAX_TERMS).map_err(Error::Derive)?;
    let mut out = String::new();
    for (i, omega) in omegas.iter().enumerate() {
        let values: Vec<String> = omega
            .iter()
            .map(|p| number(p.eval(|atom| point.atom(mech, atom))))
            .collect();
        out += &format!(
            "{} = [{}]\n",
            render::omega_label(i + 1, Frame::Link, crate::algebra::Notation::Unicode),
            values.join(", ")
        );
    }
    Ok(out)
}

/// The most rows `ops --links` prints (the measured (13) route costs O(N³) to count).
pub const MAX_OPS_LINKS: usize = 100;

/// Runs `ops`: Tables 1 and 2, the measured counts for links 1..=`links`, and the
/// nested form's counts of `mech` if given. `json` selects the format.
pub fn ops(mech: Option<&Mechanism>, links: usize, json: bool) -> Result<String, Error> {
    if links == 0 || links > MAX_OPS_LINKS {
        return Err(Error::Links(LinksError::OpsRows {
            requested: links,
            max: MAX_OPS_LINKS,
        }));
    }
    let nested = match mech {
        Some(m) => Some((
            m.name().unwrap_or("the mechanism"),
            crate::ops::nested_counts(m).map_err(|e| Error::Derive(e.into()))?,
            crate::ops::trig_calls(m),
        )),
        None => None,
    };
    let report = render::OpsReport {
        paper: (1..=links as u64).map(crate::ops::paper_table1).collect(),
        table2: [5, 10].map(crate::ops::paper_table1).to_vec(),
        measured: (1..=links).map(crate::ops::measured).collect(),
        nested,
    };
    Ok(if json {
        render::ops_json(&report)
    } else {
        render::ops_text(&report)
    })
}

/// Options of `dhomega codegen`.
pub struct CodegenOptions {
    pub lang: crate::codegen::Lang,
    pub form: crate::codegen::Form,
    pub links: Option<String>,
    pub max_terms: usize,
    /// Generate the rotational kinetic energy instead of ω.
    pub energy: bool,
}

/// Runs `codegen`: the source of one function returning ω_ii of the chosen links.
pub fn codegen(mech: &Mechanism, options: &CodegenOptions) -> Result<String, Error> {
    let links = match &options.links {
        Some(spec) => parse_links(spec, mech.len()).map_err(Error::Links)?,
        None => 1..=mech.len(),
    };
    if options.energy {
        return crate::codegen::generate_energy(mech, options.lang, options.max_terms)
            .map_err(Error::Derive);
    }
    crate::codegen::generate(mech, options.lang, options.form, links, options.max_terms)
        .map_err(Error::Derive)
}

/// Runs `convert`: the table in convention `to`, checked before it is returned: every
/// link's base-frame ω must be the same function in both files.
pub fn convert(mech: &Mechanism, to: crate::mechanism::Convention) -> Result<String, Error> {
    let converted = crate::convert::convert(mech, to);
    let reloaded = mechanism::load(converted.toml.as_bytes()).map_err(|error| {
        Error::Load(Box::new(LoadFailure {
            path: "the converted table".to_owned(),
            source: converted.toml.as_bytes().to_vec(),
            error,
        }))
    })?;
    let same = crate::convert::same_base_omegas(mech, &reloaded, converted.base_twist.as_ref())
        .map_err(Error::Derive)?;
    if !same {
        return Err(Error::Conflict(
            "convert: the converted table does not reproduce the base-frame angular velocities (please report this)",
        ));
    }
    Ok(converted.toml)
}

/// `dhomega mechanisms`: one line per shipped mechanism.
pub fn list_mechanisms() -> Result<String, Error> {
    let mut out = String::new();
    for s in crate::library::SHIPPED {
        let mech = mechanism::load(s.text.as_bytes()).map_err(|error| {
            Error::Load(Box::new(LoadFailure {
                path: s.name.to_owned(),
                source: s.text.as_bytes().to_vec(),
                error,
            }))
        })?;
        out += &format!(
            "{:<24} {:>2} links  {:<8}  {}\n",
            s.name,
            mech.len(),
            mech.convention().name(),
            mech.name().unwrap_or("")
        );
    }
    Ok(out)
}

/// The mechanism TOML of the benchmark chain: `n` revolute links in standard DH whose
/// twists (degrees) cycle through `twists`, or are all symbolic (`alpha1`, …) for `None`.
pub fn chain_toml(n: usize, twists: Option<&[i64]>) -> String {
    let mut out = String::new();
    let kind = match twists {
        Some(t) => {
            let list: Vec<String> = t.iter().map(i64::to_string).collect();
            format!("twists cycling {} deg", list.join(", "))
        }
        None => "every twist symbolic".to_owned(),
    };
    out += &format!(
        "# A benchmark chain generated by `dhomega chain`: {n} revolute links, standard DH, {kind}.\n"
    );
    out += &format!(
        "name = \"chain of {n} links, {kind}\"\nconvention = \"standard\"\nangle_unit = \"degree\"\n"
    );
    for i in 0..n {
        out += "\n[[link]]\n";
        match twists {
            Some(t) if !t.is_empty() => out += &format!("alpha = {}\n", t[i % t.len()]),
            _ => out += &format!("alpha = \"alpha{}\"\n", i + 1),
        }
    }
    out
}

/// Why `chain` refused its arguments.
pub fn chain(n: usize, twists: Option<&str>, symbolic: bool) -> Result<String, Error> {
    if n == 0 || n > crate::mechanism::MAX_LINKS {
        return Err(Error::Conflict("chain: N must be between 1 and 100000"));
    }
    if symbolic {
        if twists.is_some() {
            return Err(Error::Conflict(
                "chain: give --twists or --symbolic, not both",
            ));
        }
        return Ok(chain_toml(n, None));
    }
    let list: Vec<i64> = match twists {
        None => vec![-90, 90, 90, 0],
        Some(text) => text
            .split(',')
            .map(|t| t.trim().parse::<i64>())
            .collect::<Result<_, _>>()
            .map_err(|_| {
                Error::Conflict(
                    "chain: --twists takes whole degrees, comma-separated, such as -90,90,90,0",
                )
            })?,
    };
    Ok(chain_toml(n, Some(&list)))
}

/// Runs `verify`: the report, and whether every link agreed.
pub fn verify(mech: &Mechanism, options: VerifyOptions) -> Result<(String, bool), Error> {
    let v = crate::verify::verify(mech, options).map_err(Error::Derive)?;
    Ok((crate::verify::render(mech, &v), v.passed()))
}

/// Writes `contents` to `path` atomically: a temporary file beside it, then a rename,
/// so that a failure leaves any existing file untouched and no partial file behind.
pub fn write_atomically(path: &str, contents: &str) -> Result<(), Error> {
    write_atomically_with(path, |w| w.write_all(contents.as_bytes()))
}

/// [`write_atomically`] of whatever `write` writes, through a buffer.
pub fn write_atomically_with(
    path: &str,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    let write_error = |error| Error::Write {
        path: path.to_owned(),
        error,
    };
    let target = PathBuf::from(path);
    // A device, FIFO or socket (`-o /dev/null`, `-o /dev/stdout`) is written in place:
    // renaming a file over it would replace the device itself.
    if let Ok(meta) = std::fs::metadata(&target)
        && !meta.is_file()
    {
        if meta.is_dir() {
            return Err(write_error(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "it is a directory",
            )));
        }
        return std::fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .and_then(|f| {
                let mut out = std::io::BufWriter::new(f);
                write(&mut out)?;
                out.flush()
            })
            .map_err(write_error);
    }
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = target
        .file_name()
        .ok_or_else(|| {
            write_error(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a file name",
            ))
        })?
        .to_string_lossy()
        .into_owned();
    let temp = dir.join(format!(".{file_name}.dhomega-{}.tmp", std::process::id()));
    let result = (|| {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&temp)?);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&temp, &target)
    })();
    if let Err(error) = result {
        let _ = std::fs::remove_file(&temp);
        return Err(write_error(error));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_accepts_numbers_and_inclusive_ranges() {
        assert_eq!(parse_links("2..3", 6), Ok(2..=3));
        assert_eq!(parse_links("2..=3", 6), Ok(2..=3));
        assert_eq!(parse_links("4", 6), Ok(4..=4));
        assert_eq!(parse_links("5..", 6), Ok(5..=6));
        assert_eq!(parse_links("..2", 6), Ok(1..=2));
        assert_eq!(
            parse_links("0..2", 6),
            Err(LinksError::OutOfRange {
                requested: 0,
                links: 6
            })
        );
        assert_eq!(
            parse_links("3..9", 6),
            Err(LinksError::OutOfRange {
                requested: 9,
                links: 6
            })
        );
        assert_eq!(
            parse_links("3..2", 6),
            Err(LinksError::Empty { first: 3, last: 2 })
        );
        assert_eq!(
            parse_links("a..b", 6),
            Err(LinksError::Syntax("a..b".into()))
        );
        assert_eq!(parse_links("", 6), Err(LinksError::Syntax("".into())));
    }
}
