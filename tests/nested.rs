//! The nested form (`--form nested`): it expands to the closed form exactly, it is linear in
//! the number of links, and it meets the per-link operation budgets.

mod common;

use common::Rng;
use dhomega::derive::{self, DEFAULT_MAX_TERMS};
use dhomega::mechanism::Mechanism;
use pretty_assertions::assert_eq;

fn check_expands_to_closed_form(mech: &Mechanism, label: &str) {
    let program = derive::nested(mech, mech.len()).unwrap();
    let closed = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
    assert_eq!(program.expand().unwrap(), closed, "{label}");
    assert!(
        program.statements().len() <= 5 * mech.len(),
        "{label}: not linear"
    );
}

#[test]
fn nested_form_expands_to_the_closed_form_on_shipped_mechanisms() {
    for path in common::shipped() {
        check_expands_to_closed_form(&common::load_path(&path), &path.display().to_string());
    }
}

#[test]
fn nested_form_expands_to_the_closed_form_on_random_mechanisms() {
    let mut rng = Rng(77);
    for case in 0..200 {
        let file = common::random_file(&mut rng);
        check_expands_to_closed_form(&common::load_str(&file), &format!("case {case}:\n{file}"));
    }
}

#[test]
fn nested_form_evaluates_to_the_4x4_reference() {
    let mut rng = Rng(3);
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let program = derive::nested(&mech, mech.len()).unwrap();
        for _ in 0..20 {
            let point = common::random_point(&mech, &mut rng);
            let values = program.eval(|atom| point.atom(&mech, atom));
            let reference = dhomega::numeric::omegas_classic(&mech, &point);
            for (a, b) in values.iter().zip(&reference) {
                for k in 0..3 {
                    assert!(
                        (a[k] - b[k]).abs() < 1e-9,
                        "{}: {a:?} vs {b:?}",
                        path.display()
                    );
                }
            }
        }
    }
}

fn chain(n: usize, twists: &[&str]) -> Mechanism {
    let text: String = (0..n)
        .map(|i| format!("[[link]]\nalpha = {}\n", twists[i % twists.len()]))
        .collect();
    common::load_str(&text)
}

#[test]
fn per_link_costs_meet_the_budgets_and_stay_constant() {
    // Special twists (the paper's Table 3, then a parallel joint): ≤ 4 multiplications, ≤ 3 additions.
    let special = chain(40, &["-90", "90", "90", "0"]);
    let counts = derive::counts(&derive::nested(&special, 40).unwrap(), 40);
    assert!(counts.iter().all(|&(m, a)| m <= 4 && a <= 3), "{counts:?}");
    // The work per link is constant: the cost repeats with the twists' period of 4.
    for k in 8..36 {
        assert_eq!(counts[k], counts[k + 4], "link {}", k + 1);
    }
    // General (symbolic) twists: ≤ 8 multiplications, ≤ 5 additions.
    let names: Vec<String> = (1..=40).map(|j| format!("\"alpha{j}\"")).collect();
    let text: String = names
        .iter()
        .map(|a| format!("[[link]]\nalpha = {a}\n"))
        .collect();
    let general = common::load_str(&text);
    let counts = derive::counts(&derive::nested(&general, 40).unwrap(), 40);
    assert!(counts.iter().all(|&(m, a)| m <= 8 && a <= 5), "{counts:?}");
    assert_eq!(counts[5], (8, 5));
    // The same holds in Craig's convention.
    let modified = common::load_str(&format!("convention = \"modified\"\n{text}"));
    let counts = derive::counts(&derive::nested(&modified, 40).unwrap(), 40);
    assert!(counts.iter().all(|&(m, a)| m <= 8 && a <= 5), "{counts:?}");
}
