//! `dhomega convert`: every shipped mechanism rewritten in the other convention (and back)
//! gives identical base-frame angular velocities, in normal form.

mod common;

use dhomega::convert::{Converted, same_base_omegas};
use dhomega::mechanism::{self, Convention};

/// The conversion, which every table of these tests has.
fn convert(mech: &mechanism::Mechanism, to: Convention) -> Converted {
    dhomega::convert::convert(mech, to).unwrap_or_else(|e| panic!("{e}"))
}

fn other(c: Convention) -> Convention {
    match c {
        Convention::Standard => Convention::Modified,
        Convention::Modified => Convention::Standard,
    }
}

fn round_trip(mech: &mechanism::Mechanism, label: &str) {
    let to = other(mech.convention());
    let once = convert(mech, to);
    let converted = mechanism::load(once.toml.as_bytes()).unwrap_or_else(|e| {
        panic!(
            "{label}: the output is not a valid mechanism:\n{}\n{}",
            e.render("out", once.toml.as_bytes()),
            once.toml
        )
    });
    assert_eq!(converted.convention(), to);
    assert!(
        same_base_omegas(mech, &converted, once.base_twist.as_ref(), usize::MAX).unwrap(),
        "{label}: base-frame ω changed:\n{}",
        once.toml
    );
    let twice = convert(&converted, mech.convention());
    let back = mechanism::load(twice.toml.as_bytes()).unwrap();
    assert_eq!(back.convention(), mech.convention());
    assert!(
        same_base_omegas(&converted, &back, twice.base_twist.as_ref(), usize::MAX).unwrap(),
        "{label}: back conversion"
    );
    assert!(
        same_base_omegas(mech, &back, once.base_twist.as_ref(), usize::MAX).unwrap(),
        "{label}: round trip"
    );
}

#[test]
fn every_shipped_mechanism_converts_and_round_trips() {
    for path in common::shipped() {
        round_trip(&common::load_path(&path), &path.display().to_string());
    }
}

#[test]
fn random_mechanisms_convert_and_round_trip() {
    let mut rng = common::Rng(1234);
    for case in 0..100 {
        let file = common::random_file(&mut rng);
        round_trip(&common::load_str(&file), &format!("case {case}:\n{file}"));
    }
}

#[test]
fn the_check_can_fail() {
    // Converting without the shift of α by one row is wrong, and the check says so.
    let puma = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let wrong = std::fs::read_to_string(common::root().join("mechanisms/puma560.toml"))
        .unwrap()
        .replace("convention = \"standard\"", "convention = \"modified\"");
    let wrong = mechanism::load(wrong.as_bytes()).unwrap();
    assert!(!same_base_omegas(&puma, &wrong, None, usize::MAX).unwrap());
}

#[test]
fn the_fixed_transforms_that_fall_off_an_end_are_noted() {
    let panda = common::load_path(&common::root().join("mechanisms/franka-panda.toml"));
    let to_standard = convert(&panda, Convention::Standard);
    assert!(to_standard.base_twist.is_none(), "the Panda's α₀ is 0");
    let craig = common::load_str(
        "convention = \"modified\"\n[[link]]\nalpha = 90\na = 1\n[[link]]\nalpha = 0\n",
    );
    let c = convert(&craig, Convention::Standard);
    assert!(
        c.toml
            .contains("# The modified table's first row also held alpha_0 = 90 deg and a_0 = 1"),
        "{}",
        c.toml
    );
    let puma = common::load_path(&common::root().join("mechanisms/stanford-arm.toml"));
    let m = convert(&puma, Convention::Modified);
    assert!(
        !m.toml.contains("tool transform"),
        "the Stanford arm's last row has α = 0, a = 0"
    );
    let ur5 = common::load_str("[[link]]\nalpha = 90\n[[link]]\nalpha = 30\na = 0.4\n");
    let m = convert(&ur5, Convention::Modified);
    assert!(
        m.toml
            .contains("held a_2 = 0.4 and alpha_2 = 30 deg: a fixed"),
        "{}",
        m.toml
    );
}

#[test]
fn inertia_is_not_carried_into_another_convention_silently() {
    let arm = common::load_str("[[link]]\nalpha = 90\n[link.inertia]\nixx = 1\niyy = 2\nizz = 3\n");
    let m = convert(&arm, Convention::Modified);
    assert!(m.toml.contains("# [link.inertia] left out"), "{}", m.toml);
    assert!(!m.toml.contains("ixx"), "{}", m.toml);
    let same = convert(&arm, Convention::Standard);
    assert!(
        same.toml
            .contains("[link.inertia]\nixx = 1\niyy = 2\nizz = 3\n"),
        "{}",
        same.toml
    );
}

/// Issue 26, item 8: a name of up to 200 characters converts (the suffix is left off where it
/// would pass the limit), and a round trip gives back the name it started from instead of
/// piling suffixes up.
#[test]
fn a_converted_name_fits_the_limit_and_a_round_trip_restores_it() {
    let name_of = |toml: &str| {
        mechanism::load(toml.as_bytes())
            .unwrap()
            .name()
            .unwrap()
            .to_owned()
    };
    for len in [1, 185, 186, 187, 199, 200] {
        let name = "x".repeat(len);
        let mech = common::load_str(&format!("name = \"{name}\"\n[[link]]\nalpha = 90\na = 1\n"));
        let once = convert(&mech, Convention::Modified);
        let converted = name_of(&once.toml);
        assert!(
            converted.chars().count() <= mechanism::MAX_NAME_LEN,
            "{len}"
        );
        assert!(
            converted == format!("{name} (modified DH)") || (len > 185 && converted == name),
            "{len}: {converted}"
        );
        let back = convert(
            &mechanism::load(once.toml.as_bytes()).unwrap(),
            Convention::Standard,
        );
        assert_eq!(name_of(&back.toml), name, "{len}");
    }
    let puma = common::load_str(
        &std::fs::read_to_string(common::root().join("mechanisms/puma560.toml")).unwrap(),
    );
    let mut toml = convert(&puma, Convention::Modified).toml;
    assert_eq!(name_of(&toml), "PUMA 560 (Corke) (modified DH)");
    for to in [
        Convention::Standard,
        Convention::Modified,
        Convention::Standard,
    ] {
        toml = convert(&mechanism::load(toml.as_bytes()).unwrap(), to).toml;
    }
    assert_eq!(name_of(&toml), "PUMA 560 (Corke)");
}

/// A joint's `limits` belong to its variable: `convert` writes them on the same row, as the
/// file wrote them, both ways.
#[test]
fn limits_stay_on_their_joint_in_either_convention() {
    let text = "[[link]]\nalpha = 90\na = 1\nlimits = [-170, \"120deg\"]\n\
                [[link]]\njoint = \"prismatic\"\ntheta = 0\nalpha = 0\nlimits = [0.1, 0.5]\n\
                [[link]]\nalpha = 0\n";
    let mech = mechanism::load(text.as_bytes()).unwrap();
    let there = dhomega::command::convert(&mech, Convention::Modified, 1 << 20).unwrap();
    let modified = mechanism::load(there.toml.as_bytes()).unwrap();
    let back = dhomega::command::convert(&modified, Convention::Standard, 1 << 20).unwrap();
    let back = mechanism::load(back.toml.as_bytes()).unwrap();
    for m in [&modified, &back] {
        for j in 1..=3 {
            assert_eq!(
                m.link(j).limits,
                mech.link(j).limits,
                "row {j}:\n{}",
                there.toml
            );
        }
    }
    assert!(
        there.toml.contains("limits = [-170, \"120deg\"]"),
        "{}",
        there.toml
    );
}
