//! `dhomega import` and `verify --urdf`: a URDF's serial chain as a mechanism file, checked
//! against the URDF before it is returned.

use super::{Error, LoadFailure, UrdfFailure};
use crate::derive::DEFAULT_MAX_TERMS;
use crate::mechanism::{Convention, Mechanism};
use crate::urdf::{self, Chain, DhTable};
use crate::verify::{UrdfVerification, render_urdf, render_urdf_json, verify_urdf};

/// Where the chain runs in the URDF's tree (the root and its one tip by default), and the
/// table's convention (standard by default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportOptions {
    pub base: Option<String>,
    pub tip: Option<String>,
    pub convention: Convention,
}

/// The configurations the import's check tries, seeded by [`IMPORT_SEED`].
pub const IMPORT_CHECKS: usize = 8;
pub const IMPORT_SEED: u64 = 2028;

/// What `import` builds before any check: the chain's table, its mechanism file and the file
/// read back.
struct Imported<'a> {
    chain: Chain<'a>,
    table: DhTable,
    file: String,
    mech: Mechanism,
}

/// Reads the URDF, extracts the chain and its table, writes the file and reads it back, then
/// hands them to `then`.
fn with_import<T>(
    shown: &str,
    source: &[u8],
    options: &ImportOptions,
    then: impl FnOnce(Imported<'_>) -> Result<T, Error>,
) -> Result<T, Error> {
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
    let table = urdf::dh_table_in(&chain, options.convention);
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
            "import: the table holds a value that is not a number (degenerate axes)",
        ));
    }
    let file = urdf::mechanism_file(&chain, &table, shown);
    let mech = crate::mechanism::load(file.as_bytes()).map_err(|error| {
        Error::Load(Box::new(LoadFailure {
            path: "the imported table".to_owned(),
            source: file.as_bytes().to_vec(),
            error,
        }))
    })?;
    then(Imported {
        chain,
        table,
        file,
        mech,
    })
}

fn check(imported: &Imported<'_>, samples: usize, seed: u64) -> Result<UrdfVerification, Error> {
    verify_urdf(
        &imported.chain,
        &imported.table,
        &imported.mech,
        samples,
        seed,
        DEFAULT_MAX_TERMS,
    )
    .map_err(super::budget("check a shorter chain (--tip)"))
}

/// Runs `import`: the mechanism file of the chain, after checking at [`IMPORT_CHECKS`]
/// seeded random configurations that the file read back moves the tip, and weighs, as the
/// URDF does (`verify --urdf`'s check).
pub fn import(shown: &str, source: &[u8], options: &ImportOptions) -> Result<String, Error> {
    with_import(shown, source, options, |imported| {
        let v = check(&imported, IMPORT_CHECKS, IMPORT_SEED)?;
        if !v.passed() {
            return Err(Error::Internal(
                "import: the table does not move or weigh as the URDF does (dhomega verify --urdf FILE shows where)",
            ));
        }
        let n = imported.mech.len();
        let error = |q| v.check(q).map_or(0.0, |c| c.error);
        use crate::verify::UrdfQuantity::*;
        let dynamics = [MassMatrix, Gravity, VelocityTerms, Torque]
            .map(error)
            .iter()
            .fold(0.0f64, |m, e| m.max(*e));
        let heading = format!(
            "# Checked at {IMPORT_CHECKS} seeded random configurations: the tip's frame by the URDF's own rule equals\n\
             # base · T_0,{n}(q) · tool (largest difference {:.1e} of the chain's size){}\n",
            error(Tip),
            if v.mass == 0.0 {
                "; the URDF has no\n# <inertial>, so M, G, C q̇ and τ are zero both ways.".to_owned()
            } else {
                format!(
                    ", and M, G, C q̇ and τ from the\n# URDF's frames and inertias (composite rigid bodies, Newton–Euler) equal this table's\n\
                     # (largest relative difference {dynamics:.1e})."
                )
            }
        );
        // The check's lines go under the file's first (a comment: the table is unchanged).
        let mut file = imported.file;
        let second_line = file.find('\n').map_or(file.len(), |at| at + 1);
        file.insert_str(second_line, &heading);
        Ok(file)
    })
}

/// Runs `verify --urdf`: the report of the import's check at `samples` configurations, and
/// whether every quantity agreed.
pub fn verify_import(
    shown: &str,
    source: &[u8],
    options: &ImportOptions,
    samples: usize,
    seed: u64,
    json: bool,
) -> Result<(String, bool), Error> {
    with_import(shown, source, options, |imported| {
        let v = check(&imported, samples, seed)?;
        let text = if json {
            render_urdf_json(&imported.mech, &v)
        } else {
            let heading = format!(
                "{}: URDF {}, the chain from link {} to link {}, {} moving joints, as imported ({} DH)",
                crate::escape::visible(&imported.chain.robot.name),
                crate::escape::visible(shown),
                crate::escape::visible(imported.chain.base),
                crate::escape::visible(imported.chain.tip),
                imported.mech.len(),
                imported.table.convention.name()
            );
            render_urdf(&heading, &v)
        };
        Ok((text, v.passed()))
    })
}
