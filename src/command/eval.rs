//! `dhomega eval`: every ω_ii as numbers at given joint values, rates and symbol values.

use super::{Error, EvalError};
use crate::derive;
use crate::mechanism::{self, Mechanism};
use crate::render::{self, Frame};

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
