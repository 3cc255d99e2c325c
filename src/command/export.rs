//! `dhomega export`: a mechanism as a URDF, read back by dhomega's own URDF reader and checked
//! against the table before it is returned.

use super::Error;
use crate::mechanism::Mechanism;
use crate::numeric::{self, Point, Rng};
use crate::urdf;

/// The configurations the export's check tries.
pub const EXPORT_CHECKS: usize = 8;

/// The formats `export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    Urdf,
}

/// Runs `export`: the URDF of `mech` (read from the file shown as `shown`), after checking at
/// [`EXPORT_CHECKS`] seeded configurations that the URDF read back gives the table's last
/// frame, and (in a file in metres) the same M, G, C q̇ and τ as the table's 4×4 reference.
pub fn export(mech: &Mechanism, shown: &str, format: ExportFormat) -> Result<String, Error> {
    let ExportFormat::Urdf = format;
    let text = urdf::export(mech, shown).map_err(|error| Error::Export {
        path: shown.to_owned(),
        error,
    })?;
    let robot = urdf::parse(text.as_bytes())
        .map_err(|_| Error::Internal("export: the URDF written does not read back"))?;
    let n = mech.len();
    let tip = match mech.convention() {
        crate::mechanism::Convention::Standard => format!("frame{n}"),
        crate::mechanism::Convention::Modified => format!("link{n}"),
    };
    let chain = robot
        .chain(Some("link0"), Some(&tip))
        .map_err(|_| Error::Internal("export: the URDF written has no chain to its last frame"))?;
    let scale = urdf::metres(mech.length_unit());
    let mut rng = Rng(2029);
    let mut worst = 0.0f64;
    let mut size = 1.0f64;
    for k in 0..n {
        let link = mech.link(k + 1);
        for l in [&link.a.value, &link.d.value] {
            if let crate::mechanism::Length::Number(x) = l {
                size += x.abs() * scale;
            }
        }
    }
    let symbols: std::collections::BTreeMap<String, f64> =
        [("g".to_owned(), 9.81)].into_iter().collect();
    for _ in 0..EXPORT_CHECKS {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let rates: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let accels: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        // A prismatic joint's variable is a length in the file's unit.
        let urdf_q: Vec<f64> = (0..n)
            .map(|k| match mech.link(k + 1).joint {
                crate::mechanism::JointKind::Prismatic => q[k] * scale,
                crate::mechanism::JointKind::Revolute => q[k],
            })
            .collect();
        let theirs = *numeric::urdf::frames(&chain, &urdf_q)
            .last()
            .ok_or(Error::Internal("export: a chain without joints"))?;
        let point = Point {
            q,
            rates,
            accels,
            symbols: symbols.clone(),
        };
        let ours = numeric::dynamics::frames(mech, &point)[n];
        let mut note = |a: f64, b: f64, s: f64| {
            let d = (a - b).abs() / s;
            worst = if d.is_nan() {
                f64::INFINITY
            } else {
                worst.max(d)
            };
        };
        for r in 0..3 {
            for c in 0..4 {
                let unit = if c == 3 { scale } else { 1.0 };
                note(ours[r][c] * unit, theirs[r][c], size);
            }
        }
        if scale == 1.0 && mech.has_inertial_data() {
            let g = numeric::dynamics::gravity(mech, &point);
            let reference = numeric::dynamics::kane(mech, &point);
            let moved = numeric::urdf::dynamics(&chain, &point.q, &point.rates, &point.accels, g);
            let largest = reference
                .mass
                .iter()
                .flatten()
                .chain(&reference.torque)
                .fold(1.0f64, |m, x| m.max(x.abs()));
            for (a, b) in reference
                .mass
                .iter()
                .flatten()
                .zip(moved.mass.iter().flatten())
            {
                note(*a, *b, largest);
            }
            for (a, b) in reference.torque.iter().zip(&moved.torque) {
                note(*a, *b, largest);
            }
        }
    }
    if worst > 1e-9 {
        return Err(Error::Internal(
            "export: the URDF written does not move or weigh as the table does",
        ));
    }
    let heading = format!(
        "<!-- Checked: read back, at {EXPORT_CHECKS} seeded random configurations, its last frame by the URDF's rule{} the table's (largest relative difference {worst:.1e}). -->\n",
        if scale == 1.0 && mech.has_inertial_data() {
            ", and M and τ from its frames and inertias (composite rigid bodies, Newton–Euler), equal"
        } else {
            " equals"
        }
    );
    let mut text = text;
    let after_declaration = text.find('\n').map_or(0, |at| at + 1);
    text.insert_str(after_declaration, &heading);
    Ok(text)
}
