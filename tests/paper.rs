//! The paper's worked example (Section 4) and Table 3, exactly as printed, by dependence (20).

mod common;

use dhomega::algebra::Poly;
use dhomega::derive::{self, DEFAULT_MAX_TERMS, Mat3, Vec3};
use pretty_assertions::assert_eq;

fn p(s: &str) -> Poly {
    s.parse().unwrap_or_else(|e| panic!("{s:?}: {e}"))
}

fn mat(rows: [[&str; 3]; 3]) -> Mat3 {
    rows.map(|r| r.map(p))
}

fn vec3(c: [&str; 3]) -> Vec3 {
    c.map(p)
}

fn fig1() -> dhomega::mechanism::Mechanism {
    common::load_path(&common::root().join("mechanisms/stepniewski-2001-fig1.toml"))
}

#[test]
fn section4_b_matrices_of_fig1_are_those_printed() {
    let mech = fig1();
    // B_1, B_2, B_3 as Section 4 prints them, from (22) with α = −90°, 90°, 0°.
    assert_eq!(
        derive::rotation_block(&mech, 1).unwrap(),
        mat([["c₁", "0", "−s₁"], ["s₁", "0", "c₁"], ["0", "−1", "0"]])
    );
    assert_eq!(
        derive::rotation_block(&mech, 2).unwrap(),
        mat([["c₂", "0", "s₂"], ["s₂", "0", "−c₂"], ["0", "1", "0"]])
    );
    assert_eq!(
        derive::rotation_block(&mech, 3).unwrap(),
        mat([["c₃", "−s₃", "0"], ["s₃", "c₃", "0"], ["0", "0", "1"]])
    );
}

#[test]
fn section4_omegas_of_fig1_by_dependence_20() {
    let omegas = derive::omegas(&fig1(), 3, DEFAULT_MAX_TERMS).unwrap();
    assert_eq!(omegas[0], vec3(["0", "−Θ̇₁", "0"]));
    // The paper prints the i = 2 step as [−Θ̇₂ s₂  Θ̇₂  Θ̇₁ c₂]. The algebra,
    // [0 −Θ̇₁ Θ̇₂]·B₂, gives −Θ̇₁ s₂ in the first place, and so does the
    // paper's own i = 3 step, which starts from [−Θ̇₁ s₂  Θ̇₂  Θ̇₁ c₂ + Θ̇₃].
    // The test follows the algebra.
    assert_eq!(omegas[1], vec3(["−Θ̇₁ s₂", "Θ̇₂", "Θ̇₁ c₂"]));
    assert_eq!(
        omegas[2],
        vec3(["−Θ̇₁ s₂ c₃ + Θ̇₂ s₃", "Θ̇₁ s₂ s₃ + Θ̇₂ c₃", "Θ̇₁ c₂ + Θ̇₃"])
    );
}

#[test]
fn section4_i3_input_row_is_omega22_plus_theta3_dot() {
    // (ω₂₂ + ω₃₂)ᵀ as printed in the i = 3 step.
    let omegas = derive::omegas(&fig1(), 2, DEFAULT_MAX_TERMS).unwrap();
    let mut row = omegas[1].clone();
    row[2] = row[2].add(&p("Θ̇₃")).unwrap();
    assert_eq!(row, vec3(["−Θ̇₁ s₂", "Θ̇₂", "Θ̇₁ c₂ + Θ̇₃"]));
}

#[test]
fn table3_as_printed_turns_section4_omega33_by_rx90() {
    let mech = common::load_path(&common::root().join("mechanisms/stepniewski-2001-table3.toml"));
    // Table 3's α₃ = 90° gives B₃ = [c₃ 0 s₃; s₃ 0 −c₃; 0 1 0], not Section 4's.
    assert_eq!(
        derive::rotation_block(&mech, 3).unwrap(),
        mat([["c₃", "0", "s₃"], ["s₃", "0", "−c₃"], ["0", "1", "0"]])
    );
    let omegas = derive::omegas(&mech, 3, DEFAULT_MAX_TERMS).unwrap();
    assert_eq!(omegas[0], vec3(["0", "−Θ̇₁", "0"]));
    assert_eq!(omegas[1], vec3(["−Θ̇₁ s₂", "Θ̇₂", "Θ̇₁ c₂"]));
    assert_eq!(
        omegas[2],
        vec3(["−Θ̇₁ s₂ c₃ + Θ̇₂ s₃", "Θ̇₁ c₂ + Θ̇₃", "−Θ̇₁ s₂ s₃ − Θ̇₂ c₃"])
    );
    // Section 4's ω₃₃ = (x, y, z) becomes (x, z, −y) under Rx(90°).
    let section4 = derive::omegas(&fig1(), 3, DEFAULT_MAX_TERMS).unwrap();
    let [x, y, z] = section4[2].clone();
    assert_eq!(omegas[2], [x, z, y.neg().unwrap()]);
}

#[test]
fn table3_layout_and_link_tables_give_the_same_model() {
    let arrays = common::load_str("alpha = [-90, 90, 0]\nl = [1, 1, 1]\nlambda = [1, 1, 1]\n");
    let tables = common::load_str(
        "[[link]]\nalpha = -90\na = 1\nd = 1\n[[link]]\nalpha = 90\na = 1\nd = 1\n[[link]]\nalpha = 0\na = 1\nd = 1\n",
    );
    assert_eq!(arrays.links(), tables.links());
    assert_eq!(arrays.links(), fig1().links());
}

#[test]
fn table2_is_reproduced_exactly_by_ops() {
    let json = dhomega::command::ops(None, Some("1..10"), true).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    let rows = doc["paper_table2"].as_array().unwrap();
    let pick = |r: &serde_json::Value, route: &str| {
        (
            r[route]["add"].as_u64().unwrap(),
            r[route]["mul"].as_u64().unwrap(),
        )
    };
    assert_eq!(rows[0]["i"], 5);
    assert_eq!(pick(&rows[0], "classic"), (525, 513));
    assert_eq!(pick(&rows[0], "13"), (315, 315));
    assert_eq!(pick(&rows[0], "20"), (57, 45));
    assert_eq!(rows[1]["i"], 10);
    assert_eq!(pick(&rows[1], "classic"), (2385, 2358));
    assert_eq!(pick(&rows[1], "13"), (1305, 1305));
    assert_eq!(pick(&rows[1], "20"), (117, 90));
    // Table 1 at i = 5 and 10 is Table 2.
    let table1 = doc["paper_table1"].as_array().unwrap();
    assert_eq!(table1[4], rows[0]);
    assert_eq!(table1[9], rows[1]);
}

#[test]
fn section4_steps_show_b_matrices_and_flag_both_misprints() {
    let fig1 = dhomega::command::derive(
        &fig1(),
        &dhomega::command::DeriveOptions {
            form: dhomega::command::Form::Steps,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(fig1.contains("  B₁ = ⎢ s₁   0   c₁ ⎥\n"), "{fig1}");
    assert!(
        fig1.contains("  ω₂₂ᵀ = [0, −Θ̇₁, Θ̇₂] · B₂ = [−Θ̇₁ s₂, Θ̇₂, Θ̇₁ c₂]\n"),
        "{fig1}"
    );
    assert!(
        fig1.contains("the paper prints this result as [−Θ̇₂ s₂, Θ̇₂, Θ̇₁ c₂]"),
        "{fig1}"
    );
    assert!(fig1.contains("  B₃ = ⎢ s₃   c₃  0 ⎥\n"), "{fig1}");
    let table3 = common::load_path(&common::root().join("mechanisms/stepniewski-2001-table3.toml"));
    let steps = dhomega::command::derive(
        &table3,
        &dhomega::command::DeriveOptions {
            form: dhomega::command::Form::Steps,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(steps.contains("  B₃ = ⎢ s₃  0  −c₃ ⎥\n"), "{steps}");
    assert!(
        steps.contains("Table 3 prints α₃ = 90° as used here, but Section 4 computes with"),
        "{steps}"
    );
}
