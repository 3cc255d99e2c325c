//! Lagrange's equations (issue 13): the closed forms against the independent floating-point
//! reference built from 4×4 transforms, against the Newton–Euler recursion expanded into
//! polynomials, and against the identities every mechanical system obeys.

mod common;

use common::Rng;
use dhomega::algebra::Poly;
use dhomega::derive::dynamics::{Dynamics, kinetic_energy, lagrange, newton_euler, partial};
use dhomega::mechanism::Mechanism;
use dhomega::numeric::{Point, dynamics as reference, random_dynamics_point};

const MAX_TERMS: usize = 5_000_000;

fn eval(mech: &Mechanism, p: &Poly, point: &Point) -> f64 {
    p.eval(|atom| point.atom(mech, atom))
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + scale)
}

/// A random mechanism whose numbers stay small fractions (exact arithmetic multiplies their
/// denominators): both conventions, revolute and prismatic joints, special, numeric and
/// symbolic twists, symbolic lengths, given and generated inertial parameters, gravity
/// given or not.
fn random_dynamic_file(rng: &mut Rng, links: u64) -> String {
    let mut text = String::new();
    if rng.below(2) == 0 {
        text += "convention = \"modified\"\n";
    }
    match rng.below(3) {
        0 => text += "gravity = [0, 0, -9.81]\n",
        1 => text += "gravity = [\"gx\", 0, \"-gz\"]\n",
        _ => {}
    }
    let given = rng.below(2) == 0;
    let about = if rng.below(2) == 0 { "com" } else { "origin" };
    let small = |rng: &mut Rng| format!("{}", (rng.below(9) as f64 - 4.0) / 4.0);
    for j in 1..=links {
        text += "[[link]]\n";
        if rng.below(4) == 0 {
            text += "joint = \"prismatic\"\ntheta = 0\n";
        }
        let alpha = match rng.below(6) {
            0..=2 => format!("\"{}deg\"", 90 * (rng.below(5) as i64 - 2)),
            3 => "30".to_owned(),
            4 => format!("\"alpha{j}\""),
            _ => "\"beta\"".to_owned(),
        };
        text += &format!("alpha = {alpha}\n");
        text += &format!("a = {}\n", small(rng));
        if rng.below(3) == 0 {
            text += &format!("d = \"L{j}\"\n");
        } else {
            text += &format!("d = {}\n", small(rng));
        }
        if given {
            text += &format!("mass = {}\n", 0.5 + rng.below(4) as f64 / 2.0);
            text += &format!("com = [{}, {}, \"cz{j}\"]\n", small(rng), small(rng));
            text += &format!(
                "inertia = {{ ixx = {}, iyy = \"J{j}\", izz = 0.5, ixy = {}, about = \"{about}\" }}\n",
                1.0 + rng.below(3) as f64 / 2.0,
                (rng.below(3) as f64 - 1.0) / 10.0
            );
        }
    }
    text
}

fn mechanisms() -> Vec<(String, Mechanism)> {
    let mut out: Vec<(String, Mechanism)> = common::shipped()
        .iter()
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                common::load_path(p),
            )
        })
        .collect();
    let mut rng = Rng(2026);
    for k in 0..12 {
        let text = random_dynamic_file(&mut rng, 1 + k % 4);
        out.push((format!("random {k}:\n{text}"), common::load_str(&text)));
    }
    out
}

fn check_against_reference(name: &str, mech: &Mechanism, dynamics: &Dynamics, rng: &mut Rng) {
    let n = mech.len();
    for _ in 0..3 {
        let point = random_dynamics_point(mech, rng);
        let r = reference::inverse_dynamics(mech, &point);
        let scale = r.mass.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
            + r.gravity.iter().fold(0.0f64, |m, x| m.max(x.abs()))
            + r.coriolis.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for j in 0..n {
            for k in 0..n {
                let got = eval(mech, &dynamics.mass[j][k], &point);
                assert!(
                    close(got, r.mass[j][k], scale),
                    "{name}: M[{j}][{k}] = {got}, reference {}",
                    r.mass[j][k]
                );
            }
            let g = eval(mech, &dynamics.gravity[j], &point);
            assert!(
                close(g, r.gravity[j], scale),
                "{name}: G[{j}] = {g}, reference {}",
                r.gravity[j]
            );
            let cq: f64 = (0..n)
                .map(|k| eval(mech, &dynamics.coriolis[j][k], &point) * point.rates[k])
                .sum();
            assert!(
                close(cq, r.coriolis[j], scale),
                "{name}: (C q̇)[{j}] = {cq}, reference {}",
                r.coriolis[j]
            );
            let tau = eval(mech, &dynamics.torque[j], &point);
            assert!(
                close(tau, r.torque[j], scale),
                "{name}: τ[{j}] = {tau}, reference {}",
                r.torque[j]
            );
        }
        let t = eval(mech, &dynamics.kinetic, &point);
        assert!(
            close(t, r.kinetic, scale),
            "{name}: T = {t}, reference {}",
            r.kinetic
        );
        let v = eval(mech, &dynamics.potential, &point);
        assert!(
            close(v, r.potential, scale),
            "{name}: V = {v}, reference {}",
            r.potential
        );
    }
}

#[test]
fn lagrange_closed_forms_agree_with_the_4x4_reference_on_every_mechanism() {
    let mut rng = Rng(13);
    for (name, mech) in mechanisms() {
        let dynamics = lagrange(&mech, MAX_TERMS).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_against_reference(&name, &mech, &dynamics, &mut rng);
    }
}

#[test]
fn lagrange_tau_equals_the_expanded_newton_euler_recursion_in_normal_form() {
    for (name, mech) in mechanisms() {
        let dynamics = lagrange(&mech, MAX_TERMS).unwrap();
        let ne = newton_euler(&mech, MAX_TERMS).unwrap();
        for (j, (a, b)) in dynamics.torque.iter().zip(&ne).enumerate() {
            assert!(
                a.trig_eq(b).unwrap(),
                "{name}: τ[{j}] differs between Lagrange and Newton–Euler"
            );
        }
    }
}

#[test]
fn kinetic_energy_from_the_velocities_equals_half_qdot_m_qdot() {
    for (name, mech) in mechanisms() {
        let dynamics = lagrange(&mech, MAX_TERMS).unwrap();
        let direct = kinetic_energy(&mech, MAX_TERMS).unwrap();
        assert!(
            dynamics.kinetic.trig_eq(&direct).unwrap(),
            "{name}: T differs"
        );
    }
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric_and_m_is_symmetric() {
    for (name, mech) in mechanisms() {
        let d = lagrange(&mech, MAX_TERMS).unwrap();
        let n = mech.len();
        let rate = |i: usize| Poly::atom(dhomega::algebra::Atom::Rate(i as u32)).unwrap();
        let mdot = |j: usize, k: usize| -> Poly {
            let mut acc = Poly::zero();
            for i in 1..=n {
                acc = acc
                    .add(
                        &partial(&mech, &d.mass[j][k], i)
                            .unwrap()
                            .mul(&rate(i))
                            .unwrap(),
                    )
                    .unwrap();
            }
            acc
        };
        let two = dhomega::algebra::Rational::int(2);
        for j in 0..n {
            for k in 0..n {
                assert_eq!(d.mass[j][k], d.mass[k][j], "{name}: M is not symmetric");
                let njk = mdot(j, k)
                    .sub(&d.coriolis[j][k].scale(two).unwrap())
                    .unwrap();
                let nkj = mdot(k, j)
                    .sub(&d.coriolis[k][j].scale(two).unwrap())
                    .unwrap();
                assert!(
                    njk.add(&nkj).unwrap().normal_form().unwrap().is_zero(),
                    "{name}: (Ṁ − 2C)[{j}][{k}] + (Ṁ − 2C)[{k}][{j}] ≠ 0"
                );
            }
        }
    }
}
