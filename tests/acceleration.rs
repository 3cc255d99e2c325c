//! Angular acceleration ε_ii = dω_ii/dt: symbolic differentiation equals the acceleration
//! recursion in normal form, and matches finite differences of the 4×4 reference.

mod common;

use common::Rng;
use dhomega::derive::{self, DEFAULT_MAX_TERMS};
use dhomega::mechanism::{JointKind, Mechanism};
use dhomega::numeric::{self, Point};

fn check_symbolic(mech: &Mechanism, label: &str) {
    let n = mech.len();
    let omegas = derive::omegas(mech, n, DEFAULT_MAX_TERMS).unwrap();
    let by_derivative = derive::accelerations(mech, &omegas, usize::MAX).unwrap();
    let by_recursion = derive::accelerations_recursive(mech, n).unwrap();
    for (i, (a, b)) in by_derivative.iter().zip(&by_recursion).enumerate() {
        for c in 0..3 {
            assert!(
                a[c].trig_eq(&b[c]).unwrap(),
                "{label}: ε_{} component {c}: {:?} vs {:?}",
                i + 1,
                a[c],
                b[c]
            );
        }
    }
}

#[test]
fn differentiation_equals_the_acceleration_recursion() {
    for path in common::shipped() {
        check_symbolic(&common::load_path(&path), &path.display().to_string());
    }
    let mut rng = Rng(4);
    for case in 0..100 {
        let file = common::random_file(&mut rng);
        check_symbolic(&common::load_str(&file), &format!("case {case}:\n{file}"));
    }
}

#[test]
fn epsilon_matches_finite_differences_along_a_trajectory() {
    let mut rng = Rng(11);
    let h = 1e-5;
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let n = mech.len();
        let eps = derive::accelerations(
            &mech,
            &derive::omegas(&mech, n, DEFAULT_MAX_TERMS).unwrap(),
            usize::MAX,
        )
        .unwrap();
        for _ in 0..5 {
            let mut p0 = common::random_point(&mech, &mut rng);
            p0.accels = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            // q(t) = q0 + qd0 t + qdd0 t²/2 for revolute joints; ω(t) from the 4×4 reference.
            let at = |t: f64| -> Vec<[f64; 3]> {
                let mut p: Point = p0.clone();
                for j in 0..n {
                    if mech.link(j + 1).joint == JointKind::Revolute {
                        p.q[j] = p0.q[j] + p0.rates[j] * t + 0.5 * p0.accels[j] * t * t;
                        p.rates[j] = p0.rates[j] + p0.accels[j] * t;
                    }
                }
                numeric::omegas_classic(&mech, &p)
            };
            let (plus, minus) = (at(h), at(-h));
            for i in 0..n {
                for c in 0..3 {
                    let fd = (plus[i][c] - minus[i][c]) / (2.0 * h);
                    let symbolic = eps[i][c].eval(|a| p0.atom(&mech, a));
                    assert!(
                        (fd - symbolic).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{}: ε_{} {c}: {fd} vs {symbolic}",
                        path.display(),
                        i + 1
                    );
                }
            }
        }
    }
}

#[test]
fn acceleration_prints_with_epsilon_labels() {
    let mech = common::load_path(&common::root().join("mechanisms/stepniewski-2001-fig1.toml"));
    let text = dhomega::command::derive(
        &mech,
        &dhomega::command::DeriveOptions {
            quantity: dhomega::command::Quantity::AngularAcceleration,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(text.contains("ε₁₁ = [0, −Θ̈₁, 0]\n"), "{text}");
    assert!(
        text.contains("ε₂₂ = [−Θ̇₁ Θ̇₂ c₂ − Θ̈₁ s₂, Θ̈₂, −Θ̇₁ Θ̇₂ s₂ + Θ̈₁ c₂]\n"),
        "{text}"
    );
    assert!(text.contains("Θ̈ⱼ = d²θⱼ/dt²"), "{text}");
    let json: serde_json::Value = serde_json::from_str(
        &dhomega::command::derive(
            &mech,
            &dhomega::command::DeriveOptions {
                quantity: dhomega::command::Quantity::AngularAcceleration,
                format: dhomega::render::Format::Json,
                ..Default::default()
            },
        )
        .unwrap(),
    )
    .unwrap();
    assert_eq!(
        json["epsilon"][0]["components"][1]["terms"][0]["factors"][0]["fn"],
        "accel"
    );
    assert!(json.get("omega").is_none());
}
