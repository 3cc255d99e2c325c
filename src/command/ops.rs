//! `dhomega ops`: the paper's Tables 1 and 2, measured counts, and a file's nested-form counts.

use super::{Error, LinksError};
use crate::mechanism::Mechanism;
use crate::render;

/// The most rows `ops --links` prints (the measured (13) route costs O(N³) to count).
pub const MAX_OPS_LINKS: usize = 100;

/// The rows `ops` prints without --links.
const DEFAULT_OPS_LINKS: usize = 10;

/// Runs `ops`: Tables 1 and 2, the measured counts for links 1..=`links`, and the
/// nested form's counts of `mech` if given. `json` selects the format.
pub fn ops(mech: Option<&Mechanism>, links: Option<&str>, json: bool) -> Result<String, Error> {
    // The same RANGE as derive's --links, over the rows 1..=100 the tables can have.
    let rows = match links {
        None => 1..=DEFAULT_OPS_LINKS,
        Some(spec) => super::parse_links(spec, MAX_OPS_LINKS).map_err(|e| {
            Error::Links(match e {
                LinksError::OutOfRange { requested, .. } => LinksError::OpsRows {
                    requested,
                    max: MAX_OPS_LINKS,
                },
                other => other,
            })
        })?,
    };
    let nested = match mech {
        Some(m) => Some((
            m.name().unwrap_or("the mechanism"),
            crate::ops::nested_counts(m).map_err(|e| Error::Derive(e.into()))?,
            crate::ops::trig_calls(m),
        )),
        None => None,
    };
    let report = render::OpsReport {
        paper: rows
            .clone()
            .map(|i| crate::ops::paper_table1(i as u64))
            .collect(),
        table2: [5, 10].map(crate::ops::paper_table1).to_vec(),
        measured: rows.map(crate::ops::measured).collect(),
        nested,
    };
    Ok(if json {
        render::ops_json(&report)
    } else {
        render::ops_text(&report)
    })
}

/// Runs `ops FILE --dynamics`: the cost of the generated equations of motion, of the rigid
/// bodies (the recursion both columns compare; a drive train's few products per joint are
/// the same in either, and the text says they are left out).
pub fn ops_dynamics(mech: &Mechanism, max_terms: usize, json: bool) -> Result<String, Error> {
    let rigid = mech.without_drive_train();
    let counts = crate::ops::dynamics_counts(&rigid, max_terms)
        .map_err(super::budget("raise --max-terms"))?;
    let name = mech.name().unwrap_or("the mechanism");
    Ok(if json {
        render::dynamics_ops_json(name, &counts)
    } else if mech.has_drive_train() {
        render::dynamics_ops_text(name, &counts)
            + "The file's drive train (Ia q̈ + F(q̇), a few products per joint, the same beside either form) is left out of these counts.\n"
    } else {
        render::dynamics_ops_text(name, &counts)
    })
}
