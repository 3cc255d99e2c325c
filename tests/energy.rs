//! Rotational kinetic energy: T_rot = ½ Σ_i ω_iiᵀ I_i ω_ii equals ½ Θ̇ᵀ M Θ̇ symbolically, and
//! the same sum computed from numbers; inertia in files is read exactly.
#![allow(clippy::needless_range_loop)] // index loops read like the sums they check

mod common;

use common::Rng;
use dhomega::algebra::{Atom, Poly, Rational};
use dhomega::derive::{self, DEFAULT_MAX_TERMS};
use dhomega::mechanism::Mechanism;
use dhomega::numeric;

fn with_inertia(mech_text: &str) -> Mechanism {
    common::load_str(mech_text)
}

const ARM: &str = "[[link]]\nalpha = -90\n[link.inertia]\nixx = 0.35\niyy = \"J1\"\nizz = 1.5e-1\n\n[[link]]\nalpha = 90\ntheta = 30\n[link.inertia]\nixx = 2\niyy = 3\nizz = 4\nixy = 0.1\nixz = -0.2\niyz = 0.3\n\n[[link]]\njoint = \"prismatic\"\ntheta = 0\nalpha = 0\n\n[[link]]\nalpha = \"beta\"\n";

fn check(mech: &Mechanism, rng: &mut Rng, label: &str) {
    let n = mech.len();
    let omegas = derive::omegas(mech, n, DEFAULT_MAX_TERMS).unwrap();
    let m = derive::mass_matrix(mech, &omegas, usize::MAX).unwrap();
    let direct = derive::rotational_energy(mech, &omegas, usize::MAX).unwrap();
    let mut from_m = Poly::zero();
    let half = Rational::new(1, 2).unwrap();
    for j in 0..n {
        for k in 0..n {
            let rates = Poly::monomial(
                half.clone(),
                &[(Atom::Rate(j as u32 + 1), 1), (Atom::Rate(k as u32 + 1), 1)],
            )
            .unwrap();
            from_m = from_m.add(&m[j][k].mul(&rates).unwrap()).unwrap();
        }
        for k in 0..n {
            assert_eq!(m[j][k], m[k][j], "{label}: M is not symmetric");
        }
    }
    assert!(
        from_m.trig_eq(&direct).unwrap(),
        "{label}: ½ Θ̇ᵀ M Θ̇ ≠ ½ Σ ωᵀ I ω"
    );
    for _ in 0..10 {
        let mut point = common::random_point(mech, rng);
        for i in 1..=n {
            for comp in dhomega::algebra::InertiaComponent::ALL {
                let v = rng.uniform(-1.0, 1.0);
                point
                    .symbols
                    .entry(format!("I{}{i}", comp.axes()))
                    .or_insert(v);
            }
        }
        point.symbols.entry("J1".into()).or_insert(0.7);
        let reference = numeric::omegas_classic(mech, &point);
        let mut expected = 0.0;
        for (i, w) in reference.iter().enumerate() {
            let c = point.inertia(mech, i + 1);
            let t = [[c[0], c[3], c[4]], [c[3], c[1], c[5]], [c[4], c[5], c[2]]];
            for r in 0..3 {
                for s in 0..3 {
                    expected += 0.5 * w[r] * t[r][s] * w[s];
                }
            }
        }
        let value = direct.eval(|a| point.atom(mech, a));
        assert!(
            (value - expected).abs() < 1e-9 * (1.0 + expected.abs()),
            "{label}: {value} vs {expected}"
        );
    }
}

#[test]
fn mass_matrix_equals_the_direct_sum_and_the_numbers() {
    let mut rng = Rng(8);
    check(&with_inertia(ARM), &mut rng, "arm with inertia");
    for name in [
        "puma560",
        "stanford-arm",
        "franka-panda",
        "stepniewski-2001-fig1",
    ] {
        let mech = common::load_path(&common::root().join(format!("mechanisms/{name}.toml")));
        check(&mech, &mut rng, name);
    }
}

#[test]
fn inertia_numbers_are_exact_and_bad_ones_are_located_errors() {
    let mech = with_inertia(ARM);
    let text = dhomega::command::derive(
        &mech,
        &dhomega::command::DeriveOptions {
            quantity: dhomega::command::Quantity::MassMatrix,
            ..Default::default()
        },
    )
    .unwrap();
    // Link 2's decimal products of inertia stay exact: 0.1 and 0.3 are 1/10 and 3/10, and
    // print as the decimals they are.
    assert!(text.contains(" − 0.1 s₂ + 0.3 c₂\n"), "{text}");
    assert!(text.contains("M₂₂ = 3 + Iyy₃"), "{text}");
    // A component the file names prints as the user's symbol, J1 as J₁, and the legend says
    // which component it is.
    assert!(text.contains("link 1: Iyy₁ = J₁"), "{text}");
    assert!(text.contains(" + J₁\n"), "{text}");
    assert!(
        !text.contains("Iyy₁ s") && !text.contains("Iyy₁ c"),
        "{text}"
    );
    for (bad, message) in [
        (
            "[[link]]\nalpha = 0\n[link.inertia]\nixx = 1\niyy = 1\n",
            "error: missing `izz` in [[link]] 1",
        ),
        (
            "[[link]]\nalpha = 0\n[link.inertia]\nixx = 1\niyy = 1\nizz = nan\n",
            "error: `inertia.izz` in [[link]] 1 must be a finite decimal number or a symbol name",
        ),
        (
            "[[link]]\nalpha = 0\n[link.inertia]\nixx = 1\niyy = 1\nizz = 1\nixyz = 0\n",
            "error: unknown key `ixyz` in [[link]] 1",
        ),
        (
            "[[link]]\nalpha = 0\ninertia = 3\n",
            "error: `inertia` in [[link]] 1 must be a table",
        ),
    ] {
        let e = dhomega::mechanism::load(bad.as_bytes()).unwrap_err();
        let rendered = e.render("arm.toml", bad.as_bytes());
        assert!(rendered.starts_with(message), "{rendered}");
        assert!(rendered.contains("--> arm.toml:"), "{rendered}");
    }
}

#[test]
fn the_array_layout_takes_one_inertia_table_per_link() {
    let rows = common::load_str(
        "alpha = [-90, 90, 0]\n\
         inertia = [\n\
         { ixx = 0.35, iyy = \"J2\", izz = 0.15 },\n\
         { ixx = 1, iyy = 2, izz = 3, ixy = 0.5 },\n\
         { ixx = 1, iyy = 1, izz = 1 },\n\
         ]\n",
    );
    let tables = common::load_str(
        "[[link]]\nalpha = -90\n[link.inertia]\nixx = 0.35\niyy = \"J2\"\nizz = 0.15\n\
         [[link]]\nalpha = 90\n[link.inertia]\nixx = 1\niyy = 2\nizz = 3\nixy = 0.5\n\
         [[link]]\nalpha = 0\n[link.inertia]\nixx = 1\niyy = 1\nizz = 1\n",
    );
    let energy = |mech: &Mechanism| {
        let all = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
        derive::mass_matrix(mech, &all, usize::MAX).unwrap()
    };
    let m = energy(&rows);
    assert_eq!(m, energy(&tables));
    // Link 2's ixy = 1/2 and link 3's numbers are inlined; link 1's iyy is the symbol J2.
    let j2 = rows.symbols().index("J2").unwrap();
    assert!(m[0][0].atoms().contains(&Atom::Symbol(j2)));
    assert!(
        !m[0][0]
            .atoms()
            .contains(&Atom::Inertia(1, dhomega::algebra::InertiaComponent::Iyy))
    );
    assert_eq!(m[2][2], Poly::constant(Rational::ONE));
    let mut rng = Rng(7);
    check(&rows, &mut rng, "array layout");
}

#[test]
fn energy_and_jacobian_json_carry_what_it_takes_to_evaluate_them() {
    let mech = common::load_str(
        "[[link]]\nalpha = 30\n[link.inertia]\nixx = 1\niyy = \"J\"\nizz = 2\n[[link]]\nalpha = \"beta\"\n",
    );
    for quantity in [
        dhomega::command::Quantity::MassMatrix,
        dhomega::command::Quantity::Jacobian,
    ] {
        let text = dhomega::command::derive(
            &mech,
            &dhomega::command::DeriveOptions {
                quantity,
                format: dhomega::render::Format::Json,
                ..Default::default()
            },
        )
        .unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(
            json["constants"]["alpha1"].as_f64(),
            Some(30f64.to_radians()),
            "{quantity:?}"
        );
        if quantity == dhomega::command::Quantity::MassMatrix {
            // The named component is the symbol J itself; the unnamed ones are atoms.
            assert_eq!(json["symbols"], serde_json::json!(["beta", "J"]));
            assert!(json["inertia"]["Iyy1"].is_null());
            assert!(json["inertia"]["Ixx2"].is_null());
        } else {
            assert_eq!(json["symbols"], serde_json::json!(["beta"]), "{quantity:?}");
        }
    }
}

/// Issue 14, item 6: symbols keep the names the user wrote, with their digits as the index
/// (`L1` is L₁, `d_2` is d₂, `J2` is J₂), in text and LaTeX; ASCII and code keep them as
/// written; a name that would print like a generated atom or another symbol stays literal.
#[test]
fn symbols_keep_the_names_the_user_wrote_in_every_format() {
    use dhomega::command::{self, DeriveOptions, Quantity};
    use dhomega::render::Format;
    let mech = common::load_str(
        "[[link]]\nalpha = 90\na = \"L1\"\nd = \"d_2\"\n[link.inertia]\nixx = 0.35\niyy = \"J2\"\nizz = 0.15\n\
         [[link]]\nalpha = 0\na = \"L_1\"\n\
         [[link]]\njoint = \"prismatic\"\ntheta = 0\nalpha = 0\nd = \"d_3\"\na = \"Lx12\"\n",
    );
    let run = |quantity, format| {
        command::derive(
            &mech,
            &DeriveOptions {
                quantity,
                format,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let text = run(Quantity::Position, Format::Text);
    // L1 and L_1 would both be L₁: both stay as written. Prismatic joint 3's variable is d₃
    // (the file's d_3 is its offset, inside it).
    assert!(text.contains("d₂") && text.contains("Lx₁₂"), "{text}");
    assert!(
        text.contains("L1") && text.contains("L_1") && !text.contains("L₁"),
        "{text}"
    );
    assert!(text.contains("t₃ = [Lx₁₂, 0, d₃]"), "{text}");
    let latex = run(Quantity::Position, Format::Latex);
    assert!(
        latex.contains("d_{2}") && latex.contains("\\mathit{Lx}_{12}"),
        "{latex}"
    );
    assert!(
        latex.contains("\\mathrm{L1}") && latex.contains("\\mathrm{L\\_1}"),
        "{latex}"
    );
    let ascii = run(Quantity::Position, Format::Ascii);
    assert!(ascii.contains("d_2") && ascii.contains("Lx12"), "{ascii}");
    let energy = run(Quantity::MassMatrix, Format::Text);
    assert!(
        energy.contains("J₂") && !energy.contains("Iyy₁ c"),
        "{energy}"
    );
    let code =
        dhomega::codegen::generate_energy(&mech, dhomega::codegen::Lang::Python, 1 << 20).unwrap();
    assert!(code.contains(", J2, ") && !code.contains("Iyy1"), "{code}");
}
