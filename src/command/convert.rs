//! `dhomega convert`: a table in the other DH convention, checked before it is returned.

use super::{Error, LoadFailure};
use crate::convert::Converted;
use crate::mechanism::{self, Convention, Mechanism};

/// Runs `convert`: the table in convention `to`, checked before it is returned: every
/// link's base-frame ω must be the same function in both files.
///
/// The check derives both files' base-frame ω, whose products grow with the chain; it stops
/// with an error past `max_terms` terms, before memory runs out.
pub fn convert(mech: &Mechanism, to: Convention, max_terms: usize) -> Result<Converted, Error> {
    let converted = crate::convert::convert(mech, to).map_err(Error::Convert)?;
    let reloaded = mechanism::load(converted.toml.as_bytes()).map_err(|error| {
        Error::Load(Box::new(LoadFailure {
            path: "the converted table".to_owned(),
            source: converted.toml.as_bytes().to_vec(),
            error,
        }))
    })?;
    let same = crate::convert::same_base_omegas(
        mech,
        &reloaded,
        converted.base_twist.as_ref(),
        max_terms,
    )
    .map_err(super::budget(
        "raise --max-terms: the check derives both tables' base-frame ω, whose products grow fast",
    ))?;
    if !same {
        return Err(Error::Internal(
            "convert: the converted table does not reproduce the base-frame angular velocities",
        ));
    }
    Ok(converted)
}
