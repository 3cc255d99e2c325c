//! The paper's claim, checked symbolically: dependences (20), (13) and (1)+(2) give the
//! same ω_ii in the engine's normal form, and base-frame ω by (6) is T_{1,i} ω_ii.

mod common;

use dhomega::derive::{self, DEFAULT_MAX_TERMS, Method, Vec3};
use dhomega::mechanism::Mechanism;
use pretty_assertions::assert_eq;

fn normal(v: &[Vec3]) -> Vec<Vec3> {
    v.iter()
        .map(|w| w.clone().map(|p| p.normal_form().unwrap()))
        .collect()
}

fn check_routes_agree(mech: &Mechanism, label: &str) {
    let n = mech.len();
    let by20 =
        normal(&derive::omegas_by(Method::Dependence20, mech, n, DEFAULT_MAX_TERMS).unwrap());
    let by13 = derive::omegas_by(Method::Dependence13, mech, n, DEFAULT_MAX_TERMS).unwrap();
    let classic = derive::omegas_by(Method::Classic, mech, n, DEFAULT_MAX_TERMS).unwrap();
    assert_eq!(by13, by20, "{label}: dependence (13) vs (20)");
    assert_eq!(classic, by20, "{label}: dependences (1)+(2) vs (20)");
}

#[test]
fn dependences_20_13_and_classic_agree_on_every_shipped_mechanism() {
    for path in common::shipped() {
        let mech = common::load_path(&path);
        check_routes_agree(&mech, &path.display().to_string());
    }
}

#[test]
fn dependences_agree_with_symbolic_twists_shared_symbols_and_prismatic_joints() {
    for (label, text) in [
        (
            "symbolic twists",
            "[[link]]\nalpha = \"alpha1\"\n[[link]]\nalpha = \"alpha2\"\n[[link]]\nalpha = \"alpha3\"\n[[link]]\nalpha = \"alpha4\"\n",
        ),
        (
            "shared symbol and numeric twist",
            "[[link]]\nalpha = \"beta\"\n[[link]]\nalpha = 30\n[[link]]\njoint = \"prismatic\"\ntheta = \"beta\"\nalpha = \"beta\"\n[[link]]\nalpha = -90\n",
        ),
        (
            "modified with symbols",
            "convention = \"modified\"\n[[link]]\nalpha = \"alpha1\"\n[[link]]\nalpha = 45\n[[link]]\njoint = \"prismatic\"\ntheta = 10\nalpha = \"gamma\"\n[[link]]\nalpha = \"gamma\"\n",
        ),
    ] {
        check_routes_agree(&common::load_str(text), label);
    }
}

#[test]
fn base_frame_omega_by_dependence_6_is_t1i_times_omega_ii() {
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let n = mech.len();
        let local = derive::omegas(&mech, n, DEFAULT_MAX_TERMS).unwrap();
        let base = derive::omegas_base(&mech, n, usize::MAX).unwrap();
        let mut t = derive::identity();
        for i in 1..=n {
            t = derive::mat_mul(&t, &derive::rotation_block(&mech, i).unwrap()).unwrap();
            let turned = derive::mat_vec(&t, &local[i - 1]).unwrap();
            let turned = turned.map(|p| p.normal_form().unwrap());
            assert_eq!(turned, base[i - 1], "{}: link {i}", path.display());
        }
    }
}

#[test]
fn the_comparison_in_normal_form_is_not_vacuous() {
    // A wrong ω (one sign flipped) must not compare equal after reduction.
    let mech = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let mut by20 = normal(&derive::omegas(&mech, 6, DEFAULT_MAX_TERMS).unwrap());
    by20[5][0] = by20[5][0].neg().unwrap();
    let classic = derive::omegas_classic(&mech, 6).unwrap();
    assert_ne!(classic[5], by20[5]);
    assert_eq!(classic[4], by20[4]);
}
