//! `verify --urdf` and `import`'s proof: a table imported from a URDF against the URDF itself,
//! at random configurations, by routes that share nothing with the DH path: the tip's frame
//! by the URDF's own chain of transforms, and M, G, C q̇ and τ by the composite-rigid-body
//! algorithm and Newton–Euler on the URDF's frames and spatial inertias, against the table's
//! nested Newton–Euler programs (those `codegen --dynamics` writes; M by columns of τ).

use std::fmt::Write;

use crate::algebra::Atom;
use crate::derive::DeriveError;
use crate::derive::rnea::{Compiled, Function, program};
use crate::mechanism::Mechanism;
use crate::numeric::geometry::V3;
use crate::numeric::{self, Mat4, Point, Rng, mul};
use crate::urdf::{Chain, DhTable, WORLD_GRAVITY};

/// The largest difference accepted, relative to each quantity's scale, before the angles the
/// table snapped to quarter turns are added (four times their sum).
pub const URDF_TOLERANCE: f64 = 1e-9;

/// What is compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfQuantity {
    /// The tip link's frame, relative to the chain's size.
    Tip,
    /// M(q), relative to its largest entry.
    MassMatrix,
    /// G(q), relative to g times the mass times the chain's size.
    Gravity,
    /// C(q, q̇) q̇, relative to M's largest entry times the largest rate squared.
    VelocityTerms,
    /// τ(q, q̇, q̈), relative to the sum of the three scales above it.
    Torque,
}

impl UrdfQuantity {
    pub const ALL: [UrdfQuantity; 5] = [
        UrdfQuantity::Tip,
        UrdfQuantity::MassMatrix,
        UrdfQuantity::Gravity,
        UrdfQuantity::VelocityTerms,
        UrdfQuantity::Torque,
    ];

    /// Its name in the report and JSON.
    pub fn name(self) -> &'static str {
        match self {
            UrdfQuantity::Tip => "tip",
            UrdfQuantity::MassMatrix => "M",
            UrdfQuantity::Gravity => "G",
            UrdfQuantity::VelocityTerms => "C q̇",
            UrdfQuantity::Torque => "τ",
        }
    }

    fn key(self) -> &'static str {
        match self {
            UrdfQuantity::Tip => "tip",
            UrdfQuantity::MassMatrix => "mass_matrix",
            UrdfQuantity::Gravity => "gravity",
            UrdfQuantity::VelocityTerms => "coriolis_qd",
            UrdfQuantity::Torque => "tau",
        }
    }
}

/// One quantity's finding: its largest relative difference, and the joint (the row) where it
/// was found (none for the tip's frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrdfCheck {
    pub quantity: UrdfQuantity,
    pub error: f64,
    pub joint: Option<usize>,
}

impl UrdfCheck {
    /// Within `tolerance` (a difference that is not finite never is).
    pub fn agrees(&self, tolerance: f64) -> bool {
        self.error <= tolerance
    }
}

/// The whole comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfVerification {
    pub samples: usize,
    pub seed: u64,
    /// [`URDF_TOLERANCE`] plus four times the angles snapped.
    pub tolerance: f64,
    /// The chain's total mass: 0 when no link has an `<inertial>`, and the equations of
    /// motion are zero both ways.
    pub mass: f64,
    pub checks: Vec<UrdfCheck>,
}

impl UrdfVerification {
    pub fn passed(&self) -> bool {
        self.samples > 0 && self.checks.iter().all(|c| c.agrees(self.tolerance))
    }

    /// The quantity's check.
    pub fn check(&self, quantity: UrdfQuantity) -> Option<&UrdfCheck> {
        self.checks.iter().find(|c| c.quantity == quantity)
    }
}

/// The largest |ours − theirs| over a sample's entries, and the entry's index.
fn worst(ours: &[f64], theirs: &[f64]) -> (f64, usize) {
    ours.iter()
        .zip(theirs)
        .enumerate()
        .map(|(k, (a, b))| {
            // A value that is not finite fails the check.
            let d = (a - b).abs();
            (if d.is_nan() { f64::INFINITY } else { d }, k)
        })
        .fold(
            (0.0, 0),
            |best, next| if next.0 > best.0 { next } else { best },
        )
}

fn largest(xs: &[f64]) -> f64 {
    xs.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The reference's Newton–Euler runs and frames at one configuration, in products.
fn numeric_work(n: usize) -> usize {
    3 * 200 * n + 64 * n
}

/// What an imported table's file moved from its URDF: the angles it snapped to quarter
/// turns (radians, added up), and gravity in the base link's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub snapped: f64,
    pub gravity: V3,
}

impl Placement {
    /// An imported table's: the file holds its base and tool as `[base]` and `[tool]` (see
    /// [`crate::urdf::placement`]), so nothing is left outside it but what it snapped; and
    /// the URDF world's gravity.
    pub fn of(table: &DhTable) -> Placement {
        let held = |t: &Mat4| crate::urdf::placement(t).snapped;
        Placement {
            snapped: table
                .rows
                .iter()
                .flat_map(|r| r.snapped.iter().map(|(_, by)| by.abs()))
                .sum::<f64>()
                + held(&table.base)
                + held(&table.tool),
            gravity: WORLD_GRAVITY,
        }
    }
}

/// The chain's tip frame at `q` (its joints' variables, prismatic ones in metres) by the
/// URDF's own rule.
pub fn urdf_tip(chain: &Chain<'_>, q: &[f64]) -> Mat4 {
    numeric::urdf::frames(chain, q)
        .last()
        .copied()
        .unwrap_or_else(numeric::geometry::identity)
}

/// The largest entry of |T_0,n · tool − `tip`|, the table's
/// frames at `point` with their lengths turned into metres by `metres` (1 for a file in
/// metres); a difference that is not finite is infinite.
pub fn tip_difference(tip: &Mat4, mech: &Mechanism, point: &Point, metres: f64) -> f64 {
    let frames = numeric::dynamics::frames(mech, point);
    let tool = numeric::fixed_transform(mech, crate::mechanism::Fixed::Tool, point);
    let mut ours = mul(&frames[mech.len()], &tool);
    for row in ours.iter_mut().take(3) {
        row[3] *= metres;
    }
    worst(
        &ours.iter().flatten().copied().collect::<Vec<_>>(),
        &tip.iter().flatten().copied().collect::<Vec<_>>(),
    )
    .0
}

/// Compares `mech` (the mechanism file written from `table`, read back) with the URDF chain
/// it came from at `samples` random configurations from `seed`.
pub fn verify_urdf(
    chain: &Chain<'_>,
    table: &DhTable,
    mech: &Mechanism,
    samples: usize,
    seed: u64,
    max_terms: usize,
) -> Result<UrdfVerification, DeriveError> {
    verify_placed(chain, &Placement::of(table), mech, samples, seed, max_terms)
}

/// [`verify_urdf`] for a table placed by `placement` in the URDF (an exported one sits at its
/// root, with the file's gravity).
pub fn verify_placed(
    chain: &Chain<'_>,
    placement: &Placement,
    mech: &Mechanism,
    samples: usize,
    seed: u64,
    max_terms: usize,
) -> Result<UrdfVerification, DeriveError> {
    let n = mech.len();
    let size = chain.size();
    let mass: f64 = mech
        .links()
        .iter()
        .filter_map(|l| match l.mass.as_ref().map(|m| &m.value) {
            Some(crate::mechanism::InertiaValue::Exact(r)) => Some(r.to_f64()),
            _ => None,
        })
        .sum();
    let g = placement.gravity;
    let g_norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let run = |f| program(mech, f, max_terms).map(|p| p.compile());
    let (t_prog, g_prog, c_prog) = (
        run(Function::InverseDynamics)?,
        run(Function::Gravity)?,
        run(Function::VelocityTerms)?,
    );
    // Each configuration runs τ n + 1 times (M by columns), G, C q̇, and the reference's
    // composite-rigid-body algorithm (about 40 n² products) and Newton–Euler.
    let lines = t_prog.len();
    super::check_samples(samples, (n + 3) * lines + 40 * n * n + numeric_work(n))?;
    let mut rng = Rng(seed);
    // Per quantity: the largest absolute difference and its entry, then the scale.
    let mut found = [(0.0f64, 0usize); 5];
    let mut mass_scale = 0.0f64;
    let mut rate_scale = 0.0f64;
    let mut accel_scale = 0.0f64;
    let mut note = |k: usize, (d, at): (f64, usize)| {
        if d > found[k].0 || (d.is_infinite() && !found[k].0.is_infinite()) {
            found[k] = (d, at);
        }
    };
    for _ in 0..samples {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        // The tip by the URDF's rule, and by base · T_0,n · tool (the file's and the rest).
        let urdf_tip = urdf_tip(chain, &q);
        // A file without gravity has g along −z₀: 9.81, as the placement's gravity says.
        let point = Point {
            q: q.clone(),
            rates: qd.clone(),
            accels: qdd.clone(),
            symbols: std::iter::once(("g".to_owned(), 9.81)).collect(),
        };
        let d = tip_difference(&urdf_tip, mech, &point, 1.0);
        note(0, (d / size, 0));
        let reference = numeric::urdf::dynamics(chain, &q, &qd, &qdd, g);
        let values = |p: &Compiled, point: &Point| -> Vec<f64> {
            let atoms: Vec<f64> = p.atoms().iter().map(|&a| point.atom(mech, a)).collect();
            p.eval(&atoms)
        };
        let flat_mass: Vec<f64> = reference.mass.concat();
        mass_scale = mass_scale.max(largest(&flat_mass));
        rate_scale = rate_scale.max(largest(&qd));
        accel_scale = accel_scale.max(largest(&qdd));
        // M by columns: τ(q, 0, e_j) − G(q), the recursion the mass_matrix program folds;
        // only the accelerations' values change from one column to the next.
        let gravity = values(&g_prog, &point);
        let at_rest = Point {
            rates: vec![0.0; n],
            accels: vec![0.0; n],
            ..point.clone()
        };
        let mut atoms: Vec<f64> = t_prog
            .atoms()
            .iter()
            .map(|&a| at_rest.atom(mech, a))
            .collect();
        let mut ours_mass = vec![0.0; n * n];
        for j in 0..n {
            for (value, atom) in atoms.iter_mut().zip(t_prog.atoms()) {
                if let Atom::Accel(k) = *atom {
                    *value = if k as usize == j + 1 { 1.0 } else { 0.0 };
                }
            }
            let tau = t_prog.eval(&atoms);
            for (i, t) in tau.iter().enumerate() {
                ours_mass[i * n + j] = t - gravity[i];
            }
        }
        note(1, worst(&ours_mass, &flat_mass));
        note(2, worst(&gravity, &reference.gravity));
        note(
            3,
            worst(&values(&c_prog, &point), &reference.velocity_terms),
        );
        note(4, worst(&values(&t_prog, &point), &reference.torque));
    }
    let gravity_scale = g_norm * mass * size;
    let coriolis_scale = mass_scale * rate_scale * rate_scale;
    let scales = [
        1.0,
        mass_scale,
        gravity_scale,
        coriolis_scale,
        mass_scale * accel_scale + coriolis_scale + gravity_scale,
    ];
    let snapped = placement.snapped;
    let checks = UrdfQuantity::ALL
        .iter()
        .zip(found.iter().zip(scales))
        .map(|(&quantity, (&(d, at), s))| UrdfCheck {
            quantity,
            // A massless chain's dynamics are zero both ways: the differences are absolute.
            error: if s > 0.0 { d / s } else { d },
            joint: match quantity {
                UrdfQuantity::Tip => None,
                UrdfQuantity::MassMatrix => Some(at / n.max(1) + 1),
                _ => Some(at + 1),
            },
        })
        .collect();
    Ok(UrdfVerification {
        samples,
        seed,
        tolerance: URDF_TOLERANCE + 4.0 * snapped,
        mass,
        checks,
    })
}

/// The text report: what was compared, each quantity's largest difference, and the verdict.
pub fn render_urdf(heading: &str, v: &UrdfVerification) -> String {
    let mut out = format!("{heading}\n");
    let _ = writeln!(
        out,
        "numeric: {} random configurations (seed {}): the tip's frame by the URDF's chain of transforms against base · T_0,n(q) · tool; M by the composite-rigid-body algorithm and G, C q̇, τ by Newton–Euler on the URDF's frames and inertias against the table's nested Newton–Euler (codegen --dynamics; M as τ(q, 0, e_j) − G(q)); tolerance {:.1e}{}\n",
        v.samples,
        v.seed,
        v.tolerance,
        if v.tolerance > URDF_TOLERANCE {
            " (1e-9 and four times the angles snapped to quarter turns)"
        } else {
            ""
        }
    );
    for c in &v.checks {
        let verdict = if c.agrees(v.tolerance) {
            "ok"
        } else {
            "MISMATCH"
        };
        let place = match (c.quantity, c.joint) {
            (UrdfQuantity::Tip, _) | (_, None) => String::new(),
            _ if c.error == 0.0 => String::new(),
            (_, Some(j)) => format!(", at joint {j}"),
        };
        let _ = writeln!(
            out,
            "{:<4} {verdict} (max error {:.1e}{place})",
            format!("{}:", c.quantity.name()),
            c.error
        );
    }
    if v.mass == 0.0 {
        out += "no link has an <inertial>: M, G, C q̇ and τ are zero both ways\n";
    }
    out += "\n";
    match v.checks.iter().find(|c| !c.agrees(v.tolerance)) {
        None if v.samples > 0 => {
            out += "verdict: ok, the table moves and weighs as the URDF does\n";
        }
        None => out += "verdict: FAILED, no configuration was checked (0 samples)\n",
        Some(c) => {
            let _ = writeln!(
                out,
                "verdict: FAILED, first disagreement in {}",
                c.quantity.name()
            );
        }
    }
    out
}

#[derive(serde::Serialize)]
struct CheckJson {
    quantity: &'static str,
    error: f64,
    joint: Option<usize>,
    passed: bool,
}

#[derive(serde::Serialize)]
struct UrdfJson<'a> {
    dhomega: &'static str,
    mechanism: Option<&'a str>,
    check: &'static str,
    samples: usize,
    seed: u64,
    tolerance: f64,
    checks: Vec<CheckJson>,
    passed: bool,
}

/// `verify --urdf --format json`.
pub fn render_urdf_json(mech: &Mechanism, v: &UrdfVerification) -> String {
    let doc = UrdfJson {
        dhomega: crate::render::SCHEMA_VERSION,
        mechanism: mech.name(),
        check: "urdf",
        samples: v.samples,
        seed: v.seed,
        tolerance: v.tolerance,
        checks: v
            .checks
            .iter()
            .map(|c| CheckJson {
                quantity: c.quantity.key(),
                // Not finite: null.
                error: c.error,
                joint: c.joint,
                passed: c.agrees(v.tolerance),
            })
            .collect(),
        passed: v.passed(),
    };
    super::json(&doc)
}
