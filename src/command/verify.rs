//! `dhomega verify`: the routes proven equal and the numeric check, as a report and a verdict.

use super::Error;
use crate::mechanism::Mechanism;
use crate::verify::VerifyOptions;

/// Runs `verify`: the report, and whether every link agreed.
pub fn verify(
    mech: &Mechanism,
    options: VerifyOptions,
    json: bool,
) -> Result<(String, bool), Error> {
    let v = crate::verify::verify(mech, options).map_err(super::budget(
        "verify compares closed forms: raise --max-terms, or check a shorter chain",
    ))?;
    let text = if json {
        crate::verify::render_json(mech, &v)
    } else {
        crate::verify::render(mech, &v)
    };
    Ok((text, v.passed()))
}

/// Runs `verify --dynamics`: the report, and whether every joint agreed.
pub fn verify_dynamics(
    mech: &Mechanism,
    options: VerifyOptions,
    json: bool,
) -> Result<(String, bool), Error> {
    let v = crate::verify::verify_dynamics(mech, options).map_err(super::budget(
        "verify --dynamics compares closed forms: raise --max-terms, or check a shorter chain",
    ))?;
    let text = if json {
        crate::verify::render_dynamics_json(mech, &v)
    } else {
        crate::verify::render_dynamics(mech, &v)
    };
    Ok((text, v.passed()))
}
