//! `dhomega verify`: prove the three routes equal in normal form, and check ω against the full 4×4 transforms.

use std::fmt::{self, Write};

use crate::algebra::{Notation, Poly};
use crate::derive::{self, DeriveError, Vec3};
use crate::mechanism::Mechanism;
use crate::numeric::{self, Rng};
use crate::render::{Frame, omega_label};

/// Settings of a verification run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerifyOptions {
    /// Random configurations for the numeric check.
    pub samples: usize,
    pub seed: u64,
    /// Largest accepted |symbolic − numeric| relative to 1 + |ω|.
    pub tolerance: f64,
    /// The closed form's term budget (see `derive --max-terms`).
    pub max_terms: usize,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            samples: 100,
            seed: 2001,
            tolerance: 1e-9,
            max_terms: derive::DEFAULT_MAX_TERMS,
        }
    }
}

/// What was found for one link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkCheck {
    pub link: usize,
    /// The first component where a route differs from (20) in normal form: (route, component, by20, other).
    pub symbolic_mismatch: Option<(&'static str, usize, Poly, Poly)>,
    /// Largest numeric error in the link frame and in the base frame.
    pub numeric_error: f64,
    pub base_error: f64,
}

impl LinkCheck {
    pub fn passed(&self, tolerance: f64) -> bool {
        self.symbolic_mismatch.is_none()
            && self.numeric_error <= tolerance
            && self.base_error <= tolerance
    }
}

/// The whole verification of a mechanism.
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    pub options: VerifyOptions,
    pub links: Vec<LinkCheck>,
}

impl Verification {
    /// Every link agreed, and the numeric check looked at one configuration at least.
    pub fn passed(&self) -> bool {
        self.options.samples > 0 && self.links.iter().all(|l| l.passed(self.options.tolerance))
    }
}

fn normal(v: &[Vec3]) -> Result<Vec<Vec3>, DeriveError> {
    v.iter()
        .map(|w| -> Result<Vec3, DeriveError> {
            Ok([
                w[0].normal_form()?,
                w[1].normal_form()?,
                w[2].normal_form()?,
            ])
        })
        .collect()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + b.abs())
}

/// The most products `verify`'s numeric check makes: `-k` times the factors of the closed
/// forms it evaluates at each configuration, and its reference's share. At about 12 ns a
/// factor (measured on the Panda's equations of motion, a 12-link symbolic chain's ω and an
/// 8-link chain's dynamics, release build) that is about a minute. Past it the check is
/// refused up front, with the largest `-k` that fits.
pub const MAX_SAMPLE_WORK: usize = 5_000_000_000;

/// About how long `work` products take, in whole seconds (12 ns each).
pub fn seconds_for(work: usize) -> u64 {
    (work as f64 * 12e-9).ceil() as u64
}

/// The numeric check's products at each configuration: every factor of `polys` (the
/// evaluation walks each term's factors), and `reference` for the floating-point route.
fn sample_work<'p>(polys: impl IntoIterator<Item = &'p Poly>, reference: usize) -> usize {
    polys.into_iter().map(Poly::factor_count).sum::<usize>() + reference
}

/// Refuses `samples` configurations when `work` products at each would pass
/// [`MAX_SAMPLE_WORK`].
fn check_samples(samples: usize, work: usize) -> Result<(), DeriveError> {
    if samples.saturating_mul(work) > MAX_SAMPLE_WORK {
        return Err(DeriveError::TooManySamples {
            samples,
            work,
            limit: MAX_SAMPLE_WORK,
        });
    }
    Ok(())
}

/// Derives by (20), (13) and (1)+(2), compares them in normal form, checks the base
/// frame by (6) against T_{1,i}·ω_ii, then compares with the 4×4 transforms numerically.
pub fn verify(mech: &Mechanism, options: VerifyOptions) -> Result<Verification, DeriveError> {
    let n = mech.len();
    let by20 = normal(&derive::omegas(mech, n, options.max_terms)?)?;
    let by13 = derive::omegas_by(derive::Method::Dependence13, mech, n, options.max_terms)?;
    let classic = derive::omegas_by(derive::Method::Classic, mech, n, options.max_terms)?;
    let base = derive::omegas_base(mech, n, options.max_terms)?;
    let mut links = Vec::with_capacity(n);
    let blocks = (1..=n)
        .map(|row| derive::rotation_block(mech, row))
        .collect::<Result<Vec<_>, _>>()?;
    let base_rotation = derive::inertial::fixed_rotation(mech, crate::mechanism::Fixed::Base)?;
    for i in 0..n {
        // R_b T_{1,i} ω_ii = R_b (B_1 (B_2 (⋯ (B_i ω_ii)))), reduced after each block so that
        // sin² + cos² never piles up (R_b of the file's `[base]`, else the identity).
        let mut turned = by20[i].clone();
        for block in std::iter::once(&base_rotation).chain(&blocks[..=i]).rev() {
            turned = normal(&[derive::mat_vec(block, &turned)?])?.remove(0);
        }
        let mut mismatch = None;
        'routes: for (route, other) in [
            ("(13)", &by13[i]),
            ("(1)+(2)", &classic[i]),
            ("(6) vs T·ω", &base[i]),
        ] {
            for c in 0..3 {
                let reference = if route.starts_with("(6)") {
                    turned[c].clone()
                } else {
                    by20[i][c].clone()
                };
                if reference != other[c] {
                    mismatch = Some((route, c, reference, other[c].clone()));
                    break 'routes;
                }
            }
        }
        links.push(LinkCheck {
            link: i + 1,
            symbolic_mismatch: mismatch,
            numeric_error: 0.0,
            base_error: 0.0,
        });
    }
    check_samples(
        options.samples,
        // The reference: n 4×4 products and inverses.
        sample_work(by20.iter().chain(&base).flatten(), 64 * n * n),
    )?;
    let mut rng = Rng(options.seed);
    for _ in 0..options.samples {
        let point = numeric::random_point(mech, &mut rng);
        let reference = numeric::classic(mech, &point);
        for (i, check) in links.iter_mut().enumerate() {
            for c in 0..3 {
                let value = |p: &Poly| p.eval(|atom| point.atom(mech, atom));
                let local = relative(value(&by20[i][c]), reference[i].local[c]);
                let in_base = relative(value(&base[i][c]), reference[i].base[c]);
                // NaN compares false: make it count as a failure.
                check.numeric_error = if local.is_nan() {
                    f64::INFINITY
                } else {
                    check.numeric_error.max(local)
                };
                check.base_error = if in_base.is_nan() {
                    f64::INFINITY
                } else {
                    check.base_error.max(in_base)
                };
            }
        }
    }
    Ok(Verification { options, links })
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The report `dhomega verify` prints: one line per link and a verdict.
pub fn render(mech: &Mechanism, v: &Verification) -> String {
    let mut out = String::new();
    write_report(&mut out, mech, v).expect("writing into a String does not fail");
    out
}

/// [`render`] into any writer.
pub fn write_report(out: &mut impl Write, mech: &Mechanism, v: &Verification) -> fmt::Result {
    let o = &v.options;
    writeln!(
        out,
        "{}: {} DH, {} links",
        mech.name().unwrap_or("mechanism"),
        mech.convention().name(),
        mech.len()
    )?;
    writeln!(
        out,
        "symbolic: dependences (20), (13) and (1)+(2) compared in normal form; base frame by (6) against T₁,ᵢ·ωᵢᵢ"
    )?;
    writeln!(
        out,
        "numeric:  {} random configurations (seed {}) against the full 4×4 transforms, tolerance {:e}",
        o.samples, o.seed, o.tolerance
    )?;
    out.write_char('\n')?;
    for l in &v.links {
        let label = omega_label(l.link, Frame::Link, Notation::Unicode);
        let symbolic = match &l.symbolic_mismatch {
            None => "(20) = (13) = (1)+(2), base frame ok".to_owned(),
            Some((route, c, reference, other)) => format!(
                "MISMATCH {route} in component {}: (20) gives {}, {route} gives {}",
                AXES[*c],
                reference.display(Notation::Unicode, mech.symbols()),
                other.display(Notation::Unicode, mech.symbols()),
            ),
        };
        let numeric = if l.numeric_error <= o.tolerance && l.base_error <= o.tolerance {
            "numeric ok"
        } else {
            "numeric MISMATCH"
        };
        writeln!(
            out,
            "link {}: {label} {symbolic}; {numeric} (max error {:.1e}, base {:.1e})",
            l.link, l.numeric_error, l.base_error
        )?;
    }
    out.write_char('\n')?;
    match v.links.iter().find(|l| !l.passed(o.tolerance)) {
        None if o.samples == 0 => {
            writeln!(
                out,
                "verdict: FAILED, no random configuration was checked numerically (0 samples)"
            )?;
        }
        None => {
            writeln!(
                out,
                "verdict: ok, all {} links agree symbolically and numerically",
                v.links.len()
            )?;
        }
        Some(l) => {
            writeln!(
                out,
                "verdict: FAILED, first disagreement at link {}",
                l.link
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disagreement_is_shown_with_its_component_and_fails_the_verdict() {
        let mech = crate::mechanism::load(b"[[link]]\nalpha = 90\n[[link]]\nalpha = 0\n").unwrap();
        let mut v = verify(&mech, VerifyOptions::default()).unwrap();
        assert!(v.passed());
        let wrong: Poly = "Θ̇₁ c₂".parse().unwrap();
        let right: Poly = "Θ̇₁ s₂".parse().unwrap();
        v.links[1].symbolic_mismatch = Some(("(13)", 1, right, wrong));
        v.links[0].numeric_error = 1e-3;
        assert!(!v.passed());
        let text = render(&mech, &v);
        assert!(text.contains("link 1: ω₁₁ (20) = (13) = (1)+(2), base frame ok; numeric MISMATCH (max error 1.0e-3"), "{text}");
        assert!(
            text.contains(
                "link 2: ω₂₂ MISMATCH (13) in component y: (20) gives Θ̇₁ s₂, (13) gives Θ̇₁ c₂;"
            ),
            "{text}"
        );
        assert!(
            text.ends_with("verdict: FAILED, first disagreement at link 1\n"),
            "{text}"
        );
    }

    #[test]
    fn a_dynamics_disagreement_fails_the_verdict_at_its_joint() {
        let mech = crate::mechanism::load(
            b"gravity = [0, 0, -9.81]\n[[link]]\nalpha = 90\na = 0.5\n[[link]]\njoint = \"prismatic\"\ntheta = 0\nalpha = 0\n",
        )
        .unwrap();
        let options = VerifyOptions {
            samples: 5,
            ..VerifyOptions::default()
        };
        let mut v = verify_dynamics(&mech, options).unwrap();
        assert!(v.passed(), "{}", render_dynamics(&mech, &v));
        assert!(
            render_dynamics(&mech, &v)
                .ends_with("verdict: ok, all 2 joints agree symbolically and numerically\n")
        );
        v.joints[1].numeric_error = 1e-3;
        assert!(!v.passed());
        let text = render_dynamics(&mech, &v);
        assert!(text.contains("joint 2: τ Lagrange = Newton–Euler; nested = Lagrange; Ṁ − 2C skew; numeric MISMATCH (max error 1.0e-3)"), "{text}");
        assert!(
            text.ends_with("verdict: FAILED, first disagreement at joint 2\n"),
            "{text}"
        );
        v.joints[1].numeric_error = 0.0;
        v.joints[0].newton_euler = false;
        assert!(
            render_dynamics(&mech, &v)
                .contains("joint 1: τ MISMATCH between Lagrange and Newton–Euler")
        );
        v.joints[0].newton_euler = true;
        v.joints[0].nested = false;
        assert!(!v.passed());
        let text = render_dynamics(&mech, &v);
        assert!(
            text.contains("joint 1: τ Lagrange = Newton–Euler; nested MISMATCH;"),
            "{text}"
        );
        assert!(
            text.ends_with("verdict: FAILED, first disagreement at joint 1\n"),
            "{text}"
        );
    }

    #[test]
    fn a_verification_of_no_sample_is_no_verdict_of_agreement() {
        let mech = crate::mechanism::load(b"[[link]]\nalpha = 90\n").unwrap();
        let options = VerifyOptions {
            samples: 0,
            ..VerifyOptions::default()
        };
        let v = verify(&mech, options).unwrap();
        assert!(!v.passed());
        assert!(render(&mech, &v).ends_with(
            "verdict: FAILED, no random configuration was checked numerically (0 samples)\n"
        ));
    }
}

/// What `verify --dynamics` found for one joint's row of the equations of motion.
#[derive(Clone, Debug, PartialEq)]
pub struct JointCheck {
    pub joint: usize,
    /// τ_j by Lagrange's equations equals τ_j by the expanded Newton–Euler recursion.
    pub newton_euler: bool,
    /// Row j of Ṁ − 2C is minus column j (the skew symmetry, in normal form).
    pub skew: bool,
    /// τ_j, G_j and rows j of M and C of the nested Newton–Euler programs (the code
    /// `codegen --dynamics` writes) expand to Lagrange's.
    pub nested: bool,
    /// The largest relative error of M_jk, (C q̇)_j, G_j and τ_j against the 4×4 reference.
    pub numeric_error: f64,
}

impl JointCheck {
    /// Every check of this joint passed.
    pub fn agrees(&self, tolerance: f64) -> bool {
        self.newton_euler && self.skew && self.nested && self.numeric_error <= tolerance
    }
}

/// The whole check of a mechanism's equations of motion.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsVerification {
    pub options: VerifyOptions,
    /// T = ½ q̇ᵀ M q̇ equals ½ Σ (m v̄ᵀ v̄ + ωᵀ I ω) from the velocities.
    pub energy: bool,
    pub joints: Vec<JointCheck>,
}

impl DynamicsVerification {
    pub fn passed(&self) -> bool {
        self.options.samples > 0
            && self.energy
            && self.joints.iter().all(|j| j.agrees(self.options.tolerance))
    }
}

/// The tolerance of the dynamics' numeric check, relative to the reference's largest entry:
/// the reference is Kane's equations on the 4×4 frames (nothing differenced), which agree
/// with a correct closed form to rounding, about 1e-14 on the shipped arms.
pub const DYNAMICS_TOLERANCE: f64 = 1e-9;

/// `verify --dynamics`: Lagrange's closed form against the Newton–Euler recursion and the
/// identities (symbolically), and against the floating-point reference (numerically).
pub fn verify_dynamics(
    mech: &Mechanism,
    options: VerifyOptions,
) -> Result<DynamicsVerification, DeriveError> {
    use crate::algebra::Atom;
    use crate::derive::dynamics::{kinetic_energy, lagrange, newton_euler, partial};
    let n = mech.len();
    let d = lagrange(mech, options.max_terms)?;
    let ne = newton_euler(mech, options.max_terms)?;
    let energy = d
        .kinetic
        .trig_eq(&kinetic_energy(mech, options.max_terms)?)?;
    let rates: Vec<Poly> = (1..=n)
        .map(|j| Poly::atom(Atom::Rate(j as u32)))
        .collect::<Result<_, _>>()?;
    // N = Ṁ − 2C.
    let two = crate::algebra::Rational::int(2);
    let mut skew_n = vec![vec![Poly::zero(); n]; n];
    for (j, row) in skew_n.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let mut mdot = Poly::zero();
            for (i, rate) in rates.iter().enumerate() {
                let dm = partial(mech, &d.mass[j][k], i + 1)?;
                if !dm.is_zero() {
                    mdot = mdot.add(&dm.mul(rate)?)?;
                }
            }
            *entry = mdot.sub(&d.coriolis[j][k].scale(two.clone())?)?;
        }
    }
    // The numeric check evaluates τ, G, C and M at each configuration, and its reference
    // differentiates M and V numerically: refused now, before the long work, when -k is
    // too many for them.
    let evaluated = d
        .torque
        .iter()
        .chain(&d.gravity)
        .chain(d.coriolis.iter().flatten())
        .chain(d.mass.iter().flatten());
    // The reference: geometric Jacobians and their time derivatives (Kane's equations).
    check_samples(options.samples, sample_work(evaluated, 8 * n.pow(4)))?;
    let programs = derive::rnea::programs(mech, options.max_terms)?;
    let tau = programs.inverse_dynamics.expand()?;
    let gravity = programs.gravity.expand()?;
    let mass = programs.mass_matrix.expand()?;
    let coriolis = programs.coriolis.expand()?;
    let friction = programs.friction.expand()?;
    let mut joints: Vec<JointCheck> = (0..n)
        .map(|j| -> Result<JointCheck, DeriveError> {
            // Lagrange's entries are in normal form already.
            let same =
                |p: &Poly, q: &Poly| -> Result<bool, DeriveError> { Ok(p.normal_form()? == *q) };
            let mut nested = same(&tau[j], &d.torque[j])?
                && same(&gravity[j], &d.gravity[j])?
                && same(&friction[j], &d.friction[j])?;
            for k in 0..n {
                nested = nested
                    && same(&mass[j * n + k], &d.mass[j][k])?
                    && same(&coriolis[j * n + k], &d.coriolis[j][k])?;
            }
            let skew = (0..n).try_fold(true, |ok, k| -> Result<bool, DeriveError> {
                Ok(ok && skew_n[j][k].add(&skew_n[k][j])?.normal_form()?.is_zero())
            })?;
            Ok(JointCheck {
                joint: j + 1,
                newton_euler: d.torque[j].trig_eq(&ne[j])?,
                skew,
                nested,
                numeric_error: 0.0,
            })
        })
        .collect::<Result<_, _>>()?;
    let mut rng = Rng(options.seed);
    for sample in 0..options.samples {
        let mut point = numeric::random_dynamics_point(mech, &mut rng);
        // With a drive train, every fifth configuration has a joint at rest, where Coulomb
        // friction is 0.
        if mech.has_drive_train() && sample % 5 == 4 {
            point.rates[sample % n] = 0.0;
        }
        let r = numeric::dynamics::kane(mech, &point);
        let value = |p: &Poly| p.eval(|atom| point.atom(mech, atom));
        let scale = 1.0
            + r.mass.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
            + r.gravity.iter().fold(0.0f64, |m, x| m.max(x.abs()))
            + r.coriolis.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (j, check) in joints.iter_mut().enumerate() {
            let cq: f64 = (0..n)
                .map(|k| value(&d.coriolis[j][k]) * point.rates[k])
                .sum();
            let mut worst = [
                (value(&d.torque[j]), r.torque[j]),
                (value(&d.gravity[j]), r.gravity[j]),
                (value(&d.friction[j]), r.friction[j]),
                (cq, r.coriolis[j]),
            ]
            .iter()
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / scale));
            for k in 0..n {
                worst = worst.max((value(&d.mass[j][k]) - r.mass[j][k]).abs() / scale);
            }
            check.numeric_error = check.numeric_error.max(worst);
        }
    }
    Ok(DynamicsVerification {
        options: VerifyOptions {
            tolerance: DYNAMICS_TOLERANCE,
            ..options
        },
        energy,
        joints,
    })
}

/// The report of `verify --dynamics`: one line per joint and a verdict.
pub fn render_dynamics(mech: &Mechanism, v: &DynamicsVerification) -> String {
    let o = &v.options;
    let mut out = format!(
        "{}: {} DH, {} links, equations of motion\n",
        mech.name().unwrap_or("mechanism"),
        mech.convention().name(),
        mech.len()
    );
    if mech.has_drive_train() {
        out += "symbolic: τ by Lagrange's equations against the Newton–Euler recursion, τ, M, C, G, F against the nested programs that codegen --dynamics writes, Ṁ − 2C skew-symmetric, T = ½ q̇ᵀ M q̇ against ½ Σ (m v̄ᵀ v̄ + ωᵀ I ω) + ½ Σ Ia q̇², in normal form\n";
        out += &format!(
            "numeric:  {} random configurations (seed {}, every fifth with a joint at rest) against M, C q̇, G, F and τ by Kane's equations on the full 4×4 transforms and the drive train's friction by its direction, tolerance {:e}\n\n",
            o.samples, o.seed, o.tolerance
        );
    } else {
        out += "symbolic: τ by Lagrange's equations against the Newton–Euler recursion, τ, M, C, G against the nested programs that codegen --dynamics writes, Ṁ − 2C skew-symmetric, T = ½ q̇ᵀ M q̇ against ½ Σ (m v̄ᵀ v̄ + ωᵀ I ω), in normal form\n";
        out += &format!(
            "numeric:  {} random configurations (seed {}) against M, C q̇, G and τ by Kane's equations on the full 4×4 transforms, tolerance {:e}\n\n",
            o.samples, o.seed, o.tolerance
        );
    }
    out += &format!(
        "energy: T {}\n",
        if v.energy {
            "agrees both ways"
        } else {
            "MISMATCH between ½ q̇ᵀ M q̇ and the velocities"
        }
    );
    for j in &v.joints {
        out += &format!(
            "joint {}: τ {}; nested {}; Ṁ − 2C {}; numeric {} (max error {:.1e})\n",
            j.joint,
            if j.newton_euler {
                "Lagrange = Newton–Euler"
            } else {
                "MISMATCH between Lagrange and Newton–Euler"
            },
            if j.nested { "= Lagrange" } else { "MISMATCH" },
            if j.skew { "skew" } else { "NOT skew" },
            if j.numeric_error <= o.tolerance {
                "ok"
            } else {
                "MISMATCH"
            },
            j.numeric_error
        );
    }
    out += "\n";
    match (v.passed(), v.joints.iter().find(|j| !j.agrees(o.tolerance))) {
        (true, _) => {
            out += &format!(
                "verdict: ok, all {} joints agree symbolically and numerically\n",
                v.joints.len()
            )
        }
        (false, _) if o.samples == 0 => {
            out += "verdict: FAILED, no random configuration was checked numerically (0 samples)\n"
        }
        (false, Some(j)) => {
            out += &format!("verdict: FAILED, first disagreement at joint {}\n", j.joint)
        }
        (false, None) => out += "verdict: FAILED, the kinetic energy disagrees\n",
    }
    out
}

#[derive(serde::Serialize)]
struct OptionsJson {
    samples: usize,
    seed: u64,
    tolerance: f64,
}

impl From<&VerifyOptions> for OptionsJson {
    fn from(o: &VerifyOptions) -> OptionsJson {
        OptionsJson {
            samples: o.samples,
            seed: o.seed,
            tolerance: o.tolerance,
        }
    }
}

#[derive(serde::Serialize)]
struct LinkJson {
    link: usize,
    /// The route that differs from (20) in normal form, if any, and its component.
    symbolic_mismatch: Option<(&'static str, usize)>,
    numeric_error: f64,
    base_error: f64,
    passed: bool,
}

#[derive(serde::Serialize)]
struct VerificationJson<'a> {
    dhomega: &'static str,
    mechanism: Option<&'a str>,
    check: &'static str,
    options: OptionsJson,
    links: Vec<LinkJson>,
    passed: bool,
}

#[derive(serde::Serialize)]
struct JointJson {
    joint: usize,
    newton_euler: bool,
    nested: bool,
    skew: bool,
    numeric_error: f64,
    passed: bool,
}

#[derive(serde::Serialize)]
struct DynamicsVerificationJson<'a> {
    dhomega: &'static str,
    mechanism: Option<&'a str>,
    check: &'static str,
    options: OptionsJson,
    energy: bool,
    joints: Vec<JointJson>,
    passed: bool,
}

fn json(doc: &impl serde::Serialize) -> String {
    let mut out = serde_json::to_string_pretty(doc).expect("finite numbers and strings only");
    out.push('\n');
    out
}

/// `verify --format json`: each link's findings and the verdict.
pub fn render_json(mech: &Mechanism, v: &Verification) -> String {
    let t = v.options.tolerance;
    json(&VerificationJson {
        dhomega: crate::render::SCHEMA_VERSION,
        mechanism: mech.name(),
        check: "omega",
        options: (&v.options).into(),
        links: v
            .links
            .iter()
            .map(|l| LinkJson {
                link: l.link,
                symbolic_mismatch: l.symbolic_mismatch.as_ref().map(|m| (m.0, m.1)),
                numeric_error: l.numeric_error,
                base_error: l.base_error,
                passed: l.passed(t),
            })
            .collect(),
        passed: v.passed(),
    })
}

/// `verify --dynamics --format json`: each joint's findings and the verdict.
pub fn render_dynamics_json(mech: &Mechanism, v: &DynamicsVerification) -> String {
    let t = v.options.tolerance;
    json(&DynamicsVerificationJson {
        dhomega: crate::render::SCHEMA_VERSION,
        mechanism: mech.name(),
        check: "dynamics",
        options: (&v.options).into(),
        energy: v.energy,
        joints: v
            .joints
            .iter()
            .map(|j| JointJson {
                joint: j.joint,
                newton_euler: j.newton_euler,
                nested: j.nested,
                skew: j.skew,
                numeric_error: j.numeric_error,
                passed: j.agrees(t),
            })
            .collect(),
        passed: v.passed(),
    })
}

mod urdf;
pub use urdf::{
    Placement, URDF_TOLERANCE, UrdfCheck, UrdfQuantity, UrdfVerification, render_urdf,
    render_urdf_json, tip_difference, urdf_tip, verify_placed, verify_urdf,
};
