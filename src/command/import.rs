//! `dhomega import`: a URDF's serial chain as a mechanism file, checked before it is returned.

use super::{Error, LoadFailure, UrdfFailure};
use crate::numeric::{self, Point, mul};
use crate::urdf;

/// Where the chain runs in the URDF's tree (the root and its one tip by default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportOptions {
    pub base: Option<String>,
    pub tip: Option<String>,
}

/// The configurations the check tries, seeded.
pub const IMPORT_CHECKS: usize = 8;
/// The largest difference, relative to the chain's size, between the tip's frame by the
/// URDF's rule and by the table, before the import is refused (plus twice the angles the
/// table snapped to quarter turns).
pub const IMPORT_TOLERANCE: f64 = 1e-9;

/// Runs `import`: the mechanism file of the chain, after checking, at [`IMPORT_CHECKS`]
/// seeded random configurations, that the file read back moves the tip as the URDF does.
pub fn import(shown: &str, source: &[u8], options: &ImportOptions) -> Result<String, Error> {
    let fail = |error| {
        Error::Urdf(Box::new(UrdfFailure {
            path: shown.to_owned(),
            source: source.to_vec(),
            error,
        }))
    };
    let robot = urdf::parse(source).map_err(fail)?;
    let chain = robot
        .chain(options.base.as_deref(), options.tip.as_deref())
        .map_err(fail)?;
    let table = urdf::dh_table(&chain);
    let finite =
        table
            .rows
            .iter()
            .all(|r| [r.theta, r.d, r.a, r.alpha].iter().all(|x| x.is_finite()))
            && table.inertials.iter().flatten().all(|i| {
                i.mass.is_finite() && i.com.iter().chain(&i.inertia).all(|x| x.is_finite())
            })
            && table
                .base
                .iter()
                .chain(&table.tool)
                .flatten()
                .all(|x| x.is_finite());
    if !finite {
        return Err(Error::Internal(
            "import: the table holds a value that is not a number (degenerate axes): a bug to report, with the file",
        ));
    }
    let mut file = urdf::mechanism_file(&chain, &table, shown);
    let mech = crate::mechanism::load(file.as_bytes()).map_err(|error| {
        Error::Load(Box::new(LoadFailure {
            path: "the imported table".to_owned(),
            source: file.as_bytes().to_vec(),
            error,
        }))
    })?;
    let n = mech.len();
    let size = chain.size();
    let mut rng = numeric::Rng(2028);
    let mut worst = 0.0f64;
    for _ in 0..IMPORT_CHECKS {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let urdf_tip = *numeric::urdf::frames(&chain, &q)
            .last()
            .ok_or(Error::Internal("import: a chain without joints"))?;
        let point = Point {
            q,
            rates: vec![0.0; n],
            ..Default::default()
        };
        let frames = numeric::dynamics::frames(&mech, &point);
        let ours = mul(&mul(&table.base, &frames[n]), &table.tool);
        for (a, b) in ours.iter().flatten().zip(urdf_tip.iter().flatten()) {
            // f64::max would pass over a NaN: a frame that is not finite fails the check.
            let d = (a - b).abs() / size;
            worst = if d.is_nan() {
                f64::INFINITY
            } else {
                worst.max(d)
            };
        }
    }
    // A snapped quarter turn moves the tip by up to its angle times the chain's size.
    let snapped: f64 = table
        .rows
        .iter()
        .flat_map(|r| r.snapped.iter().map(|(_, by)| by.abs()))
        .sum();
    let agrees = worst <= IMPORT_TOLERANCE + 2.0 * snapped;
    if !agrees {
        return Err(Error::Internal(
            "import: the table does not move the tip as the URDF does (a bug to report, with the file)",
        ));
    }
    let heading = format!(
        "Checked: at {IMPORT_CHECKS} seeded random configurations the tip's frame by the URDF's own rule equals base · T_0,{n}(q) · tool (largest difference {worst:.1e} of the chain's size)."
    );
    // The check's line goes under the file's first (a comment: the table is unchanged).
    let second_line = file.find('\n').map_or(file.len(), |at| at + 1);
    file.insert_str(second_line, &format!("# {heading}\n"));
    Ok(file)
}
