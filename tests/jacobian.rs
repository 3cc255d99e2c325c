//! The geometric Jacobian: [v_ii; ω_ii] = J_i q̇ exactly, in link and base frames, and its
//! outputs.

mod common;

use dhomega::algebra::{Atom, Poly};
use dhomega::derive::{self, DEFAULT_MAX_TERMS};

fn check(mech: &dhomega::mechanism::Mechanism, label: &str) {
    let n = mech.len();
    for omegas in [
        derive::omegas(mech, n, DEFAULT_MAX_TERMS).unwrap(),
        derive::omegas_base(mech, n, usize::MAX).unwrap(),
    ] {
        for (i, w) in omegas.iter().enumerate() {
            let j = derive::jacobian(w, n).unwrap();
            for c in 0..3 {
                let mut back = Poly::zero();
                for (k, entry) in j[c].iter().enumerate() {
                    back = back
                        .add(
                            &entry
                                .mul(&Poly::atom(Atom::Rate(k as u32 + 1)).unwrap())
                                .unwrap(),
                        )
                        .unwrap();
                    if k > i {
                        assert!(
                            entry.is_zero(),
                            "{label}: J_{} has a column past the link",
                            i + 1
                        );
                    }
                }
                assert_eq!(back, w[c], "{label}: J_{} Θ̇ ≠ ω", i + 1);
            }
        }
    }
}

#[test]
fn omega_equals_j_times_theta_dot_on_shipped_and_random_mechanisms() {
    for path in common::shipped() {
        check(&common::load_path(&path), &path.display().to_string());
    }
    let mut rng = common::Rng(99);
    for case in 0..100 {
        let file = common::random_file(&mut rng);
        check(&common::load_str(&file), &format!("case {case}:\n{file}"));
    }
}

#[test]
fn jacobian_prints_in_every_format() {
    let mech = common::load_path(&common::root().join("mechanisms/stepniewski-2001-fig1.toml"));
    let run = |format| {
        dhomega::command::derive(
            &mech,
            &dhomega::command::DeriveOptions {
                format,
                quantity: dhomega::command::Quantity::Jacobian,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let text = run(dhomega::render::Format::Text);
    // Rows 1–3: the velocity of O₃ (the file's a = d = 1); rows 4–6: ω₃₃.
    assert!(
        text.contains("     ⎡      c₂ s₃ − c₂₃ + s₃       c₃  0 ⎤\n"),
        "{text}"
    );
    assert!(
        text.contains("J₃ = ⎢                −s₂ c₃       s₃  0 ⎥\n"),
        "{text}"
    );
    assert!(
        text.contains("     ⎣                    c₂        0  1 ⎦\n"),
        "{text}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&run(dhomega::render::Format::Json)).unwrap();
    assert_eq!(json["jacobian"][2]["rows"][0][0]["text"], "−s₂ c₃");
    assert_eq!(json["jacobian"][0]["linear"][2][0]["text"], "1");
    let latex = run(dhomega::render::Format::Latex);
    // Issue 14, item 1: a Jacobian that fits the page is a matrix.
    assert!(
        latex.contains("J_{3} &= \\begin{bmatrix} c_{2} s_{3} - c_{23} + s_{3} & c_{3} & 0 \\\\ "),
        "{latex}"
    );
    assert!(
        latex.contains(" \\\\ -s_{2} c_{3} & s_{3} & 0 \\\\ "),
        "{latex}"
    );
    let md = run(dhomega::render::Format::Markdown);
    assert!(
        md.contains("$$\n\\begin{aligned}\nJ_{1} &= \\begin{bmatrix} 0 & 0 & 0 \\\\ 0 & 0 & 0 \\\\ 1 & 0 & 0"),
        "{md}"
    );
    // One too wide for the page lists its non-zero entries.
    let panda = common::load_path(&common::root().join("mechanisms/franka-panda.toml"));
    let wide = dhomega::command::derive(
        &panda,
        &dhomega::command::DeriveOptions {
            format: dhomega::render::Format::Latex,
            quantity: dhomega::command::Quantity::Jacobian,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(wide.contains("(J_{7})_{1,1} &= "), "{wide}");
}

/// The linear rows: J_v q̇ is the velocity of the frame origin, link and base frame, and the
/// base-frame one is the time derivative of the origin's position from the 4×4 transforms.
#[test]
fn the_linear_rows_give_the_velocity_of_the_origin_the_transforms_differentiate_to() {
    use dhomega::derive::kinematics::{base_velocities, velocities};
    let mut rng = common::Rng(61);
    let mut mechs: Vec<_> = common::shipped()
        .iter()
        .map(|p| common::load_path(p))
        .collect();
    // Base-frame vectors are products of whole blocks: random chains of up to four links.
    while mechs.len() < 40 {
        let mech = common::load_str(&common::random_file(&mut rng));
        if mech.len() <= 4 {
            mechs.push(mech);
        }
    }
    for mech in &mechs {
        let n = mech.len();
        let motions = velocities(mech, n, DEFAULT_MAX_TERMS).unwrap();
        let base = base_velocities(mech, &motions, DEFAULT_MAX_TERMS).unwrap();
        for (m, (_, vb, _)) in motions.iter().zip(&base) {
            for v in [&m.velocity, vb] {
                let j = derive::jacobian(v, n).unwrap();
                for c in 0..3 {
                    let mut back = Poly::zero();
                    for (k, entry) in j[c].iter().enumerate() {
                        back = back
                            .add(
                                &entry
                                    .mul(&Poly::atom(Atom::Rate(k as u32 + 1)).unwrap())
                                    .unwrap(),
                            )
                            .unwrap();
                    }
                    assert_eq!(back, v[c]);
                }
            }
        }
        let point = common::random_point(mech, &mut rng);
        let h = 1e-6;
        let at = |t: f64| {
            let mut p = point.clone();
            for (q, r) in p.q.iter_mut().zip(&point.rates) {
                *q += t * r;
            }
            dhomega::numeric::dynamics::frames(mech, &p)
        };
        let (plus, minus) = (at(h), at(-h));
        for (i, (_, vb, _)) in base.iter().enumerate() {
            for c in 0..3 {
                let numeric = (plus[i + 1][c][3] - minus[i + 1][c][3]) / (2.0 * h);
                let ours = vb[c].eval(|a| point.atom(mech, a));
                assert!(
                    (numeric - ours).abs() < 1e-5 * (1.0 + numeric.abs()),
                    "link {}: v = {ours}, d/dt p = {numeric}",
                    i + 1
                );
            }
        }
    }
}
