//! `dhomega verify`: the routes proven equal and the numeric check, as a report and a verdict.

use super::Error;
use crate::mechanism::Mechanism;
use crate::verify::VerifyOptions;

/// Runs `verify`: the report, and whether every link agreed.
pub fn verify(mech: &Mechanism, options: VerifyOptions) -> Result<(String, bool), Error> {
    let v = crate::verify::verify(mech, options).map_err(super::budget(
        "verify compares closed forms: raise --max-terms, or check a shorter chain",
    ))?;
    Ok((crate::verify::render(mech, &v), v.passed()))
}

/// Runs `verify --dynamics`: the report, and whether every joint agreed.
pub fn verify_dynamics(mech: &Mechanism, options: VerifyOptions) -> Result<(String, bool), Error> {
    let v = crate::verify::verify_dynamics(mech, options).map_err(super::budget(
        "verify --dynamics compares closed forms: raise --max-terms, or check a shorter chain",
    ))?;
    Ok((crate::verify::render_dynamics(mech, &v), v.passed()))
}
