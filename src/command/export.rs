//! `dhomega export`: a mechanism as a URDF, read back by dhomega's own URDF reader and checked
//! against the table before it is returned.

use super::Error;
use crate::derive::DEFAULT_MAX_TERMS;
use crate::mechanism::{Convention, JointKind, Length, Mechanism};
use crate::numeric::{self, Point, Rng};
use crate::urdf::{self, ExportError};
use crate::verify::{Placement, UrdfQuantity, tip_difference, urdf_tip, verify_placed};

/// The configurations the export's check tries.
pub const EXPORT_CHECKS: usize = 8;
pub const EXPORT_SEED: u64 = 2029;

/// The formats `export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    Urdf,
}

/// [`export`] of a mechanism read from `source`: a refused symbol is located in it.
pub fn export_from(
    mech: &Mechanism,
    shown: &str,
    source: &[u8],
    format: ExportFormat,
) -> Result<String, Error> {
    export(mech, shown, format).map_err(|e| match e {
        Error::Export {
            path,
            error: error @ ExportError::Symbol { .. },
            at: None,
        } => {
            let ExportError::Symbol { name, .. } = &error else {
                unreachable!("matched above");
            };
            let at = mech
                .symbol_span(name)
                .map(|span| Box::new((span, source.to_vec())));
            Error::Export { path, error, at }
        }
        other => other,
    })
}

/// Runs `export`: the URDF of `mech` (read from the file shown as `shown`), after checking at
/// [`EXPORT_CHECKS`] seeded configurations that the URDF read back gives the table's last
/// frame and, in a file in metres, its M, G, C q̇ and τ (`verify --urdf`'s check, the URDF's
/// composite rigid bodies and Newton–Euler against the table's nested programs).
pub fn export(mech: &Mechanism, shown: &str, format: ExportFormat) -> Result<String, Error> {
    let ExportFormat::Urdf = format;
    let refuse = |error| Error::Export {
        path: shown.to_owned(),
        error,
        at: None,
    };
    let n = mech.len();
    if n > urdf::MAX_CHAIN_JOINTS {
        return Err(refuse(ExportError::TooLong { joints: n }));
    }
    let text = urdf::export(mech, shown).map_err(refuse)?;
    // A URDF holds the rigid bodies and each joint's viscous and one-valued Coulomb friction
    // (its heading names what it leaves out): the check reads it back against those.
    let held = urdf::held_by_urdf(mech);
    let mech = &held;
    let robot = urdf::parse(text.as_bytes())
        .map_err(|_| Error::Internal("export: the URDF written does not read back"))?;
    let tip = match (mech.tool(), mech.convention()) {
        (Some(_), _) => "tool".to_owned(),
        (None, Convention::Standard) => format!("frame{n}"),
        (None, Convention::Modified) => format!("link{n}"),
    };
    let root = if mech.base().is_some() {
        "base"
    } else {
        "link0"
    };
    let chain = robot
        .chain(Some(root), Some(&tip))
        .map_err(|_| Error::Internal("export: the URDF written has no chain to its last frame"))?;
    let scale = urdf::metres(mech.length_unit());
    let (worst, weighed) = if scale == 1.0 {
        let point = Point {
            q: vec![0.0; n],
            symbols: std::iter::once(("g".to_owned(), 9.81)).collect(),
            ..Default::default()
        };
        let placement = Placement {
            snapped: 0.0,
            gravity: numeric::dynamics::gravity(mech, &point),
        };
        let v = verify_placed(
            &chain,
            &placement,
            mech,
            EXPORT_CHECKS,
            EXPORT_SEED,
            DEFAULT_MAX_TERMS,
        )
        .map_err(super::budget("export a shorter chain"))?;
        if !v.passed() {
            return Err(Error::Internal(
                "export: the URDF written does not move or weigh as the table does",
            ));
        }
        let error = |q| v.check(q).map_or(0.0, |c| c.error);
        use UrdfQuantity::*;
        let worst = [Tip, MassMatrix, Gravity, VelocityTerms, Torque]
            .map(error)
            .iter()
            .fold(0.0f64, |m, e| m.max(*e));
        (worst, v.mass > 0.0)
    } else {
        (tip_error(mech, &chain, scale)?, false)
    };
    let heading = format!(
        "<!-- Checked: read back, at {EXPORT_CHECKS} seeded random configurations, its last frame by the URDF's rule{} the table's (largest relative difference {worst:.1e}). -->\n",
        if weighed {
            ", and M, G, C q̇ and τ from its frames and inertias (composite rigid bodies, Newton–Euler), equal"
        } else {
            " equals"
        }
    );
    let mut text = text;
    let after_declaration = text.find('\n').map_or(0, |at| at + 1);
    text.insert_str(after_declaration, &heading);
    Ok(text)
}

/// A file in other units than metres: its last frame against the URDF's, lengths turned into
/// metres (its masses and inertias, in units the file does not name, are not compared).
fn tip_error(mech: &Mechanism, chain: &urdf::Chain<'_>, scale: f64) -> Result<f64, Error> {
    let n = mech.len();
    let size = 1.0
        + (1..=n)
            .flat_map(|j| {
                let link = mech.link(j);
                [&link.a.value, &link.d.value].map(|l| match l {
                    Length::Number(x) => x.abs() * scale,
                    Length::Symbol(_) => 0.0,
                })
            })
            .sum::<f64>();
    let mut rng = Rng(EXPORT_SEED);
    let mut worst = 0.0f64;
    for _ in 0..EXPORT_CHECKS {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        // A prismatic joint's variable is a length in the file's unit.
        let urdf_q: Vec<f64> = (0..n)
            .map(|k| match mech.link(k + 1).joint {
                JointKind::Prismatic => q[k] * scale,
                JointKind::Revolute => q[k],
            })
            .collect();
        let point = Point {
            q,
            ..Default::default()
        };
        let tip = urdf_tip(chain, &urdf_q);
        worst = worst.max(tip_difference(&tip, mech, &point, scale) / size);
    }
    if worst > 1e-9 {
        return Err(Error::Internal(
            "export: the URDF written does not move as the table does",
        ));
    }
    Ok(worst)
}
