//! `dhomega eval`: every ω_ii as numbers at given joint values, rates and symbol values.
//!
//! It evaluates the nested form, whose size is linear in the links, so it needs no closed
//! form and works on any chain the loader accepts.

use super::{Error, EvalError};
use crate::derive;
use crate::mechanism::{self, InertiaValue, Length, Mechanism};
use crate::render::{self, Frame};

/// Options of `dhomega eval`: comma-separated joint values and rates, and symbol values;
/// with `accel`, the equations of motion instead of ω.
pub struct EvalOptions {
    pub theta: String,
    pub rate: String,
    pub set: Vec<String>,
    /// `--dynamics --accel LIST`: τ, G, C q̇ and M at the point, from the nested programs.
    pub accel: Option<String>,
    pub format: EvalFormat,
}

/// How `eval` prints its numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalFormat {
    /// `ω₁₁ = [0, −1, 0]`, the paper's notation.
    Text,
    /// `omega_1 = [0, -1, 0]`: ASCII that Python, Octave and a calculator read.
    Ascii,
    /// Numbers a program reads back exactly.
    Json,
}

#[derive(serde::Serialize)]
struct OmegaJson<'a> {
    dhomega: &'static str,
    mechanism: Option<&'a str>,
    /// ω_ii of each link in its own frame.
    omega: &'a [[f64; 3]],
}

#[derive(serde::Serialize)]
struct DynamicsJson<'a> {
    dhomega: &'static str,
    mechanism: Option<&'a str>,
    tau: &'a [f64],
    gravity: &'a [f64],
    /// C(q, q̇) q̇.
    coriolis_qd: &'a [f64],
    /// F(q̇), the drive train's friction, when the file gives a drive train.
    #[serde(skip_serializing_if = "Option::is_none")]
    friction: Option<&'a [f64]>,
    /// M(q), row by row.
    mass_matrix: Vec<&'a [f64]>,
}

fn json(doc: &impl serde::Serialize) -> String {
    // Every number was checked finite before, so serde_json writes it as the shortest
    // decimal that reads back to the same f64.
    let mut out = serde_json::to_string_pretty(doc).expect("finite numbers and strings only");
    out.push('\n');
    out
}

fn angle_values(option: &'static str, list: &str, mech: &Mechanism) -> Result<Vec<f64>, EvalError> {
    values(option, list, mech, false)
}

/// The entries of `list`: rates and accelerations as numbers, joint values (`--theta`, `--q`)
/// as angles in the file's unit, or (with `slides`) a prismatic joint's as a length.
pub(super) fn values(
    option: &'static str,
    list: &str,
    mech: &Mechanism,
    slides: bool,
) -> Result<Vec<f64>, EvalError> {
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
            let prismatic = mech.link(i + 1).joint == mechanism::JointKind::Prismatic;
            // ω does not read a prismatic joint's entry: any finite number stands there.
            if joint_values(option) && prismatic && !slides {
                return text
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .or_else(|| {
                        mechanism::parse_angle(text, mech.angle_unit())
                            .ok()?
                            .radians()
                    })
                    .ok_or_else(bad);
            }
            if !joint_values(option) || (slides && prismatic) {
                return text
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite() && x.abs() <= MAX_RATE)
                    .ok_or_else(bad);
            }
            mechanism::parse_angle(text, mech.angle_unit())
                .ok()
                .and_then(|v| v.radians())
                .ok_or_else(bad)
        })
        .collect()
}

/// Whether `option` lists joint values, read as angles in the file's unit.
pub(super) fn joint_values(option: &str) -> bool {
    matches!(option, "--theta" | "--q")
}

/// The largest joint rate `eval` takes: ω is a sum of rates times sines and cosines, so
/// its components stay far from overflow.
const MAX_RATE: f64 = 1e100;

/// Formats a value for reading: at most 12 significant decimals, no `-0`, and scientific
/// notation outside [1e-4, 1e15) so that a large rate never prints hundreds of digits.
fn number(x: f64, format: EvalFormat) -> String {
    if x.abs() < 1e-14 {
        return "0".to_owned();
    }
    let magnitude = x.abs();
    let digits = if (1e-4..1e15).contains(&magnitude) {
        let s = format!("{magnitude:.12}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        let s = format!("{magnitude:.11e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    };
    match (x < 0.0, format) {
        (false, _) => digits,
        (true, EvalFormat::Text) => format!("−{digits}"),
        (true, _) => format!("-{digits}"),
    }
}

/// What a symbol of the file stands for, which decides how its `--set` value is read.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum SymbolKind {
    /// An angle, read in the file's unit; ω depends on it.
    Angle,
    /// A length or an inertia component: accepted, and unused by ω.
    Other,
}

/// Every symbol of the file with its kind, in first-use order; with `dynamics`, the masses',
/// centres of mass' and gravity's symbols too, and the names of the parameters dhomega
/// generates for what the file leaves out (`m3`, `xc3`, `Ixx3`, `g`).
pub(super) fn file_symbols(mech: &Mechanism, dynamics: bool) -> Vec<(String, SymbolKind)> {
    let mut out: Vec<(String, SymbolKind)> = crate::numeric::angle_symbol_names(mech)
        .into_iter()
        .map(|n| (n, SymbolKind::Angle))
        .collect();
    let mut push = |name: &str| {
        if !out.iter().any(|(n, _)| n == name) {
            out.push((name.to_owned(), SymbolKind::Other));
        }
    };
    for link in mech.links() {
        for length in [&link.a.value, &link.d.value] {
            if let Length::Symbol(s) = length {
                push(s);
            }
        }
        for entry in link.inertia.iter().flat_map(|i| i.entries.iter()) {
            if let InertiaValue::Symbol(s) = &entry.value {
                push(s);
            }
        }
    }
    // The lengths of `[base]` and `[tool]`, which place the frames a figure draws.
    for t in mech.base().into_iter().chain(mech.tool()) {
        for w in t.xyz() {
            if let Length::Symbol(s) = &w.value {
                push(s);
            }
        }
    }
    if dynamics {
        for name in mech.quantity_symbol_names() {
            push(&name);
        }
        for c in mech.gravity().iter().flat_map(|g| g.iter()) {
            if let Some(name) = c.value.symbol() {
                push(name);
            }
        }
        for name in crate::numeric::generated_parameter_names(mech) {
            push(&name);
        }
    }
    out
}

/// Runs `eval`: ω_ii as numbers at the given joint angles (in the file's unit) and rates.
pub fn eval(mech: &Mechanism, options: &EvalOptions) -> Result<String, Error> {
    let dynamics = options.accel.is_some();
    let q = values("--theta", &options.theta, mech, dynamics).map_err(Error::Eval)?;
    let rates = angle_values("--rate", &options.rate, mech).map_err(Error::Eval)?;
    let accels = match &options.accel {
        Some(list) => values("--accel", list, mech, true).map_err(Error::Eval)?,
        None => Vec::new(),
    };
    let symbols = file_symbols(mech, dynamics);
    let mut point = crate::numeric::Point {
        q,
        rates,
        accels,
        ..Default::default()
    };
    apply_sets(mech, &mut point, &options.set, &symbols)?;
    // A length of `[base]` or `[tool]` alone places frames: no number `eval` prints reads it.
    let placement_only = |name: &str| {
        let in_placement = mech.base().into_iter().chain(mech.tool()).any(|t| {
            t.xyz()
                .iter()
                .any(|w| matches!(&w.value, Length::Symbol(s) if s == name))
        });
        let elsewhere = mech.links().iter().any(|l| {
            [&l.a.value, &l.d.value]
                .iter()
                .any(|v| matches!(v, Length::Symbol(s) if s == name))
                || l.mass
                    .iter()
                    .chain(l.com.iter().flatten())
                    .any(|w| w.value.symbol() == Some(name))
                || l.inertia
                    .iter()
                    .flat_map(|i| &i.entries)
                    .any(|w| w.value.symbol() == Some(name))
        }) || mech
            .gravity()
            .into_iter()
            .flatten()
            .any(|w| w.value.symbol() == Some(name));
        in_placement && !elsewhere
    };
    if let Some((missing, _)) = symbols.iter().find(|(n, k)| {
        (dynamics || *k == SymbolKind::Angle)
            && !point.symbols.contains_key(n)
            && !placement_only(n)
    }) {
        let generated = crate::numeric::generated_parameter_names(mech);
        return Err(Error::Eval(if generated.contains(missing) {
            EvalError::MissingParameter(missing.clone())
        } else {
            EvalError::MissingSymbol(missing.clone())
        }));
    }
    if dynamics {
        return eval_dynamics(mech, &point, options.format);
    }
    let program = derive::nested(mech, mech.len()).map_err(|e| Error::Derive(e.into()))?;
    let omegas = program.eval(|atom| point.atom(mech, atom));
    for (i, w) in omegas.iter().enumerate() {
        if let Some(c) = w.iter().position(|x| !x.is_finite()) {
            return Err(Error::Eval(EvalError::Overflow {
                quantity: render::omega_label(
                    i + 1,
                    Frame::Link,
                    crate::algebra::Notation::Unicode,
                ),
                entry: ["x", "y", "z"][c].to_owned(),
            }));
        }
    }
    let format = options.format;
    if format == EvalFormat::Json {
        return Ok(json(&OmegaJson {
            dhomega: render::SCHEMA_VERSION,
            mechanism: mech.name(),
            omega: &omegas,
        }));
    }
    let mut out = String::new();
    for (i, omega) in omegas.iter().enumerate() {
        let values: Vec<String> = omega.iter().map(|x| number(*x, format)).collect();
        let notation = match format {
            EvalFormat::Ascii => crate::algebra::Notation::Ascii,
            _ => crate::algebra::Notation::Unicode,
        };
        out += &format!(
            "{} = [{}]\n",
            render::omega_label(i + 1, Frame::Link, notation),
            values.join(", ")
        );
    }
    Ok(out)
}

/// Gives `point` the value of every `--set NAME=VALUE`: each name one of `symbols`, once.
pub(super) fn apply_sets(
    mech: &Mechanism,
    point: &mut crate::numeric::Point,
    set: &[String],
    symbols: &[(String, SymbolKind)],
) -> Result<(), Error> {
    for item in set {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| Error::Eval(EvalError::BadSet(item.clone())))?;
        let name = name.trim();
        let Some((_, kind)) = symbols.iter().find(|(n, _)| n == name) else {
            let known: Vec<&str> = symbols.iter().map(|(n, _)| n.as_str()).collect();
            return Err(Error::Eval(EvalError::UnknownSymbol {
                name: name.to_owned(),
                suggestion: known
                    .iter()
                    .map(|k| (strsim::osa_distance(name, k), *k))
                    .filter(|(d, k)| *d <= 2.max(k.len() / 3))
                    .min_by_key(|(d, _)| *d)
                    .map(|(_, k)| k.to_owned()),
                known: known.iter().map(|k| (*k).to_owned()).collect(),
            }));
        };
        if point.symbols.contains_key(name) {
            return Err(Error::Eval(EvalError::DuplicateSet(name.to_owned())));
        }
        let value = match kind {
            SymbolKind::Angle => mechanism::parse_angle(value, mech.angle_unit())
                .ok()
                .and_then(|v| v.radians()),
            SymbolKind::Other => value.trim().parse::<f64>().ok().filter(|x| x.is_finite()),
        }
        .ok_or_else(|| {
            Error::Eval(EvalError::BadValue {
                name: name.to_owned(),
                text: value.to_owned(),
                angle: *kind == SymbolKind::Angle,
            })
        })?;
        point.symbols.insert(name.to_owned(), value);
    }
    Ok(())
}

/// τ, G, C q̇, F (with a drive train) and M at `point`, from the nested Newton–Euler programs (no closed form is
/// formed, so a long chain takes time linear in its links for τ, G and C q̇).
fn eval_dynamics(
    mech: &Mechanism,
    point: &crate::numeric::Point,
    format: EvalFormat,
) -> Result<String, Error> {
    use derive::rnea::{Function, program};
    let n = mech.len();
    let run = |f: Function| -> Result<Vec<f64>, Error> {
        let p = program(mech, f, derive::DEFAULT_MAX_TERMS)
            .map_err(super::budget("check a shorter chain"))?;
        Ok(p.eval(|atom| point.atom(mech, atom)))
    };
    let list = |xs: &[f64]| -> Result<String, Error> {
        Ok(xs
            .iter()
            .map(|x| number(*x, format))
            .collect::<Vec<_>>()
            .join(", "))
    };
    let (tau, gravity, cq, mass) = (
        run(Function::InverseDynamics)?,
        run(Function::Gravity)?,
        run(Function::VelocityTerms)?,
        run(Function::MassMatrix)?,
    );
    // With a drive train: F(q̇) beside G (τ and M hold the rest).
    let friction = if mech.has_drive_train() {
        run(Function::Friction)?
    } else {
        Vec::new()
    };
    // The first entry that overflowed, named by its quantity and place, in the order printed.
    for (quantity, xs) in [
        ("τ", &tau),
        ("G", &gravity),
        ("C q̇", &cq),
        ("F", &friction),
        ("M", &mass),
    ] {
        if let Some(k) = xs.iter().position(|x| !x.is_finite()) {
            let entry = if quantity == "M" {
                format!("({}, {})", k / n + 1, k % n + 1)
            } else {
                (k + 1).to_string()
            };
            return Err(Error::Eval(EvalError::Overflow {
                quantity: quantity.to_owned(),
                entry,
            }));
        }
    }
    if format == EvalFormat::Json {
        return Ok(json(&DynamicsJson {
            dhomega: render::SCHEMA_VERSION,
            mechanism: mech.name(),
            tau: &tau,
            gravity: &gravity,
            coriolis_qd: &cq,
            friction: mech.has_drive_train().then_some(&friction[..]),
            mass_matrix: mass.chunks(n).collect(),
        }));
    }
    let mut out = String::new();
    if format == EvalFormat::Ascii {
        // Lists, and M as the list of its rows, as the ASCII formulas write them.
        out += &format!("tau = [{}]\n", list(&tau)?);
        out += &format!("G = [{}]\n", list(&gravity)?);
        out += &format!("Cqd = [{}]\n", list(&cq)?);
        if mech.has_drive_train() {
            out += &format!("F = [{}]\n", list(&friction)?);
        }
        let rows = mass
            .chunks(n)
            .map(|row| Ok(format!("[{}]", list(row)?)))
            .collect::<Result<Vec<_>, Error>>()?;
        out += &format!("M = [{}]\n", rows.join(", "));
        return Ok(out);
    }
    out += &format!("τ = [{}]\n", list(&tau)?);
    out += &format!("G = [{}]\n", list(&gravity)?);
    out += &format!("C q̇ = [{}]\n", list(&cq)?);
    if mech.has_drive_train() {
        out += &format!("F = [{}]\n", list(&friction)?);
    }
    for (j, row) in mass.chunks(n).enumerate() {
        let label = if j == 0 { "M = [" } else { "     " };
        let end = if j + 1 == n { "]" } else { ";" };
        out += &format!("{label}{}{end}\n", list(row)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::{EvalFormat, number};

    #[test]
    fn numbers_read_well_at_every_magnitude() {
        let text = |x| number(x, EvalFormat::Text);
        assert_eq!(text(0.5), "0.5");
        assert_eq!(text(-2.125), "−2.125");
        assert_eq!(text(1e-20), "0");
        assert_eq!(text(3.0e300), "3e300");
        assert_eq!(text(-1.5e20), "−1.5e20");
        assert_eq!(text(2.5e-7), "2.5e-7");
        assert_eq!(number(-2.125, EvalFormat::Ascii), "-2.125");
        assert_eq!(number(-1.5e20, EvalFormat::Ascii), "-1.5e20");
    }
}
