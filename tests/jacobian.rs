//! The angular Jacobian: ω_ii = J_i Θ̇ exactly, in link and base frames, and its outputs.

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
    assert!(text.contains("     ⎡ −s₂ c₃  s₃  0 ⎤\n"), "{text}");
    assert!(text.contains("J₃ = ⎢  s₂ s₃  c₃  0 ⎥\n"), "{text}");
    assert!(text.contains("     ⎣     c₂   0  1 ⎦\n"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&run(dhomega::render::Format::Json)).unwrap();
    assert_eq!(json["jacobian"][2]["rows"][0][0]["text"], "−s₂ c₃");
    let latex = run(dhomega::render::Format::Latex);
    assert!(latex.contains("(J_{3})_{1,1} &= -s_{2} c_{3}"), "{latex}");
    let md = run(dhomega::render::Format::Markdown);
    assert!(
        md.contains("$$\n\\begin{aligned}\n(J_{1})_{2,1} &= -1"),
        "{md}"
    );
}
