//! The compact trigonometric notation folds only exact identities: every compact form expands
//! back to the same function (equal in the engine's normal form) and evaluates to the 4×4 reference.

mod common;

use common::Rng;
use dhomega::algebra::{Compact, Notation, Poly, Symbols};
use dhomega::derive::{self, DEFAULT_MAX_TERMS};
use dhomega::mechanism::Mechanism;
use pretty_assertions::assert_eq;

fn compact_text(s: &str) -> String {
    let p: Poly = s.parse().unwrap();
    Compact::new(&p)
        .unwrap()
        .to_text(Notation::Unicode, &Symbols::default())
}

#[test]
fn angle_sums_and_differences_fold_as_robotics_texts_write_them() {
    assert_eq!(compact_text("Θ̇₁ s₂ c₃ + Θ̇₁ c₂ s₃"), "Θ̇₁ s₂₃");
    assert_eq!(compact_text("Θ̇₁ c₂ c₃ − Θ̇₁ s₂ s₃"), "Θ̇₁ c₂₃");
    assert_eq!(compact_text("s₂ c₃ − c₂ s₃"), "s₂₋₃");
    assert_eq!(compact_text("c₂ c₃ + s₂ s₃"), "c₂₋₃");
    assert_eq!(compact_text("c₂ s₃ − s₂ c₃"), "−s₂₋₃");
    // Three parallel joints: s₂₃₄.
    assert_eq!(
        compact_text("−s₂ s₃ s₄ + s₂ c₃ c₄ + c₂ s₃ c₄ + c₂ c₃ s₄"),
        "s₂₃₄"
    );
    // sin² + cos² = 1 where it shortens.
    assert_eq!(compact_text("Θ̇₁ s₂² + Θ̇₁ c₂²"), "Θ̇₁");
    // 1 − sin² = cos², which the normal form writes out: the mass matrix's entries.
    assert_eq!(compact_text("Θ̇₁ − Θ̇₁ s₂²"), "Θ̇₁ c₂²");
    assert_eq!(compact_text("−Θ̇₁ c₃² + Θ̇₁"), "Θ̇₁ s₃²");
    assert_eq!(compact_text("Θ̇₂ s₂² + Θ̇₁ − Θ̇₁ s₂²"), "Θ̇₁ c₂² + Θ̇₂ s₂²");
    // Squares of angle sums, from their four (or five) normal-form terms.
    assert_eq!(
        compact_text("Θ̇₁ s₂² + Θ̇₁ s₃² − 2 Θ̇₁ s₂² s₃² + 2 Θ̇₁ s₂ c₂ s₃ c₃"),
        "Θ̇₁ s₂₃²"
    );
    assert_eq!(
        compact_text("3 s₂² + 3 s₃² − 6 s₂² s₃² − 6 s₂ c₂ s₃ c₃"),
        "3 s₂₋₃²"
    );
    assert_eq!(
        compact_text("Θ̇₁ − Θ̇₁ s₂² − Θ̇₁ s₃² + 2 Θ̇₁ s₂² s₃² − 2 Θ̇₁ s₂ c₂ s₃ c₃"),
        "Θ̇₁ c₂₃²"
    );
    // sin(a ± b) cos(a ± b), from its four normal-form terms.
    assert_eq!(
        compact_text("2 s₂ c₂ − 4 s₂ c₂ s₃² − 4 s₂² s₃ c₃ + 2 s₃ c₃"),
        "2 s₂₃ c₂₃"
    );
    assert_eq!(
        compact_text("Θ̇₁ s₂ c₂ − 2 Θ̇₁ s₂ c₂ s₃² + 2 Θ̇₁ s₂² s₃ c₃ − Θ̇₁ s₃ c₃"),
        "Θ̇₁ s₂₋₃ c₂₋₃"
    );
    // One term short of a square: left alone.
    assert_eq!(
        compact_text("Θ̇₁ s₂² + Θ̇₁ s₃² + 2 Θ̇₁ s₂ c₂ s₃ c₃"),
        "2 Θ̇₁ s₂ c₂ s₃ c₃ + Θ̇₁ s₂² + Θ̇₁ s₃²"
    );
    // Unequal coefficients or another factor: not a complement.
    assert_eq!(compact_text("Θ̇₁ − 2 Θ̇₁ s₂²"), "Θ̇₁ − 2 Θ̇₁ s₂²");
    assert_eq!(compact_text("Θ̇₁ − Θ̇₁ s₂² s₃"), "Θ̇₁ − Θ̇₁ s₂² s₃");
    // Nothing to fold: unchanged.
    assert_eq!(compact_text("Θ̇₁ s₂ c₃ + Θ̇₂ c₂ s₃"), "Θ̇₁ s₂ c₃ + Θ̇₂ c₂ s₃");
    assert_eq!(compact_text("0"), "0");
}

fn check(mech: &Mechanism, rng: &mut Rng, label: &str) {
    let omegas = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
    let compact: Vec<[Compact; 3]> = omegas
        .iter()
        .map(|w| w.each_ref().map(|p| Compact::new(p).unwrap()))
        .collect();
    for (w, c) in omegas.iter().zip(&compact) {
        for k in 0..3 {
            let back = c[k].expand().unwrap();
            assert!(
                back.trig_eq(&w[k]).unwrap(),
                "{label}: {:?} does not expand to {:?}",
                c[k],
                w[k]
            );
        }
    }
    for _ in 0..10 {
        let point = common::random_point(mech, rng);
        let reference = dhomega::numeric::omegas_classic(mech, &point);
        for (c, r) in compact.iter().zip(&reference) {
            for k in 0..3 {
                let v = c[k].eval(|a| point.atom(mech, a), |j| point.theta(mech, j as usize));
                assert!((v - r[k]).abs() < 1e-9, "{label}: {v} vs {}", r[k]);
            }
        }
    }
}

#[test]
fn compact_forms_equal_the_expanded_ones_on_shipped_and_random_mechanisms() {
    let mut rng = Rng(23);
    for path in common::shipped() {
        check(
            &common::load_path(&path),
            &mut rng,
            &path.display().to_string(),
        );
    }
    for case in 0..200 {
        let file = common::random_file(&mut rng);
        check(
            &common::load_str(&file),
            &mut rng,
            &format!("case {case}:\n{file}"),
        );
    }
}

#[test]
fn parallel_axes_of_puma_and_ur5_print_as_angle_sums() {
    let puma = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let text = dhomega::command::derive(&puma, &Default::default()).unwrap();
    assert!(
        text.contains("ω₃₃ = [Θ̇₁ s₂₃, −Θ̇₂ − Θ̇₃, Θ̇₁ c₂₃]\n"),
        "{text}"
    );
    assert!(
        text.contains("s₂₃ = sin(θ₂ + θ₃), c₂₃ = cos(θ₂ + θ₃)"),
        "{text}"
    );
    let ur5 = common::load_path(&common::root().join("mechanisms/ur5.toml"));
    let text = dhomega::command::derive(&ur5, &Default::default()).unwrap();
    assert!(
        text.contains("ω₄₄ = [Θ̇₁ s₂₃₄, Θ̇₂ + Θ̇₃ + Θ̇₄, −Θ̇₁ c₂₃₄]\n"),
        "{text}"
    );
    let expanded = dhomega::command::derive(
        &ur5,
        &dhomega::command::DeriveOptions {
            style: dhomega::render::Style {
                folding: dhomega::render::Folding::Expanded,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!expanded.contains("s₂₃"), "{expanded}");
}

#[test]
fn compact_mass_matrix_entries_equal_the_expanded_ones() {
    // The mass matrix is where squares appear (ω itself is linear in each sine and cosine).
    let mut rng = Rng(29);
    // Up to six links: the entries of longer arms grow into thousands of terms, which the
    // compact form leaves expanded anyway.
    let mut files: Vec<(String, Mechanism)> = common::shipped()
        .iter()
        .map(|p| (p.display().to_string(), common::load_path(p)))
        .filter(|(_, m)| m.len() <= 6)
        .collect();
    for case in 0..60 {
        let file = common::random_file(&mut rng);
        let mech = common::load_str(&file);
        if mech.len() <= 4 {
            files.push((format!("case {case}:\n{file}"), mech));
        }
    }
    let mut folded = 0;
    for (label, mech) in &files {
        let omegas = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
        let m = derive::mass_matrix(mech, &omegas, usize::MAX).unwrap();
        for p in m.iter().flatten() {
            let c = Compact::new(p).unwrap();
            assert!(
                c.expand().unwrap().trig_eq(p).unwrap(),
                "{label}: {c:?} does not expand to {p:?}"
            );
            folded += p.len() - c.terms().len();
        }
    }
    // The folds do happen (sums and complements), so this test is not vacuous.
    assert!(folded > 100, "only {folded} terms folded");
}

/// Issue 14, item 4: `--steps` ends every link with the formula `derive` prints, after a line
/// naming the identities that fold it; `--no-compact` keeps the steps expanded throughout.
#[test]
fn steps_end_each_link_with_derives_formula_after_the_compacting_identities() {
    use dhomega::command::{self, DeriveOptions, Form};
    use dhomega::render::{Folding, Format, Style};
    let mut folded_links = 0;
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let run = |form, format, folding| {
            command::derive(
                &mech,
                &DeriveOptions {
                    form,
                    format,
                    style: Style {
                        folding,
                        ..Default::default()
                    },
                    ..DeriveOptions::default()
                },
            )
            .unwrap()
        };
        for folding in [Folding::Expanded, Folding::Compact] {
            let closed = run(Form::Closed, Format::Text, folding);
            let steps = run(Form::Steps, Format::Text, folding);
            for (k, block) in steps.split("\n\n").skip(1).enumerate() {
                let label = dhomega::render::omega_label(
                    k + 1,
                    dhomega::render::Frame::Link,
                    Notation::Unicode,
                );
                let want = closed
                    .lines()
                    .find_map(|l| l.strip_prefix(&format!("{label} = ")))
                    .unwrap();
                let last = block
                    .lines()
                    .rev()
                    .find(|l| l.trim_start().starts_with(&format!("{label}ᵀ = ")))
                    .unwrap();
                assert_eq!(last.rsplit(" = ").next().unwrap(), want, "{folding:?}");
            }
        }
        let closed = run(Form::Closed, Format::Text, Folding::Compact);
        let steps = run(Form::Steps, Format::Text, Folding::Compact);
        let blocks: Vec<&str> = steps.split("\n\n").skip(1).collect();
        assert_eq!(blocks.len(), mech.len(), "{}", path.display());
        for (k, block) in blocks.iter().enumerate() {
            let i = k + 1;
            let label =
                dhomega::render::omega_label(i, dhomega::render::Frame::Link, Notation::Unicode);
            let want = closed
                .lines()
                .find_map(|l| l.strip_prefix(&format!("{label} = ")))
                .unwrap_or_else(|| panic!("{}: no {label} in derive's output", path.display()));
            let last = block
                .lines()
                .rev()
                .find(|l| l.trim_start().starts_with(&format!("{label}ᵀ = ")))
                .unwrap();
            let got = last.rsplit(" = ").next().unwrap();
            assert_eq!(
                got,
                want,
                "{}: link {i}'s steps end elsewhere",
                path.display()
            );
            let with = block.lines().any(|l| l.starts_with("  with "));
            assert!(
                !with || !last.contains(" · "),
                "{}: link {i}",
                path.display()
            );
            folded_links += usize::from(with);
        }
        let plain = run(Form::Steps, Format::Text, Folding::Expanded);
        assert!(!plain.contains("  with "), "{}", path.display());
        for format in [Format::Latex, Format::Markdown] {
            let doc = run(Form::Steps, format, Folding::Compact);
            assert_eq!(
                doc.matches("\\text{with }").count(),
                steps.matches("  with ").count(),
                "{} {format:?}",
                path.display()
            );
        }
    }
    assert!(folded_links >= 10, "only {folded_links} links fold");
}

/// The polynomial a printed form stands for: every factor multiplied out, a gathered sum of
/// rates and an angle sum expanded.
fn expanded(shown: &dhomega::render::Shown<'_>) -> Poly {
    use dhomega::algebra::{FactorView, expand_trig};
    let mut total = Poly::zero();
    for (coef, factors) in shown.iter_terms() {
        let mut term = Poly::constant(coef);
        for (factor, pow) in factors {
            let p = match factor {
                FactorView::Atom(a) => Poly::atom(a).unwrap(),
                FactorView::ThetaSum(t, parts) => expand_trig(t, parts).unwrap(),
                FactorView::Sum(inner) => inner.iter().fold(Poly::zero(), |acc, (c, a)| {
                    acc.add(&Poly::atom(*a).unwrap().scale(c.clone()).unwrap())
                        .unwrap()
                }),
            };
            for _ in 0..pow {
                term = term.mul(&p).unwrap();
            }
        }
        total = total.add(&term).unwrap();
    }
    total
}

/// Issue 14, item 2: the gathered sums (`−(Θ̇₂ + Θ̇₃) s₄`) are exact: every gathered form,
/// compact or not, expands to the derived ω in normal form, on the shipped mechanisms and
/// random ones; and the PUMA's ω₄₄ gathers as a textbook writes it.
#[test]
fn gathered_sums_expand_to_the_same_omega_in_normal_form() {
    use dhomega::render::Shown;
    let mut rng = Rng(0xc011);
    let mut mechs: Vec<Mechanism> = common::shipped()
        .iter()
        .map(|p| common::load_path(p))
        .collect();
    for _ in 0..60 {
        mechs.push(common::load_str(&common::random_file(&mut rng)));
    }
    let mut gathered = 0;
    for mech in &mechs {
        let omegas = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
        for omega in &omegas {
            for p in omega {
                for compact in [false, true] {
                    let shown = Shown::of(p, compact).collected();
                    if matches!(shown, Shown::Collected(_)) {
                        gathered += 1;
                    }
                    assert_eq!(
                        expanded(&shown).normal_form().unwrap(),
                        p.normal_form().unwrap(),
                        "{}",
                        shown.text(Notation::Unicode, mech.symbols())
                    );
                }
            }
        }
    }
    assert!(gathered >= 50, "only {gathered} components gather");
    let puma = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let omegas = derive::omegas(&puma, 4, DEFAULT_MAX_TERMS).unwrap();
    assert_eq!(
        Shown::of(&omegas[3][0], true)
            .collected()
            .text(Notation::Unicode, puma.symbols()),
        "Θ̇₁ s₂₃ c₄ − (Θ̇₂ + Θ̇₃) s₄"
    );
}

/// An angle sum under a shared factor that holds a square: −k s₂ c₂ s₃ + k c₂² c₃ = k c₂ c₂₃
/// (what the PUMA 560's M₁₁ holds), with its parameters and rates alongside.
#[test]
fn an_angle_sum_under_a_shared_square_folds() {
    assert_eq!(compact_text("−Θ̇₁ s₂ c₂ s₃ + Θ̇₁ c₂² c₃"), "Θ̇₁ c₂ c₂₃");
    assert_eq!(compact_text("2 s₂ c₂² c₃ + 2 c₂³ s₃"), "2 s₂₃ c₂²");
    // Another factor besides the pair: no fold.
    assert_eq!(
        compact_text("−Θ̇₁ s₂ c₂ s₃ + Θ̇₂ c₂² c₃"),
        "−Θ̇₁ s₂ c₂ s₃ + Θ̇₂ c₂² c₃"
    );
    for text in ["−Θ̇₁ s₂ c₂ s₃ + Θ̇₁ c₂² c₃", "2 s₂ c₂² c₃ + 2 c₂³ s₃"]
    {
        let p: Poly = text.parse().unwrap();
        let c = Compact::new(&p).unwrap();
        assert!(c.expand().unwrap().trig_eq(&p).unwrap(), "{text}");
    }
}

/// Issue 30, item 1 (a first part): a sum too long to fold whole is folded in parts, the terms
/// that share their parameters and rates together. Craig's PUMA 560 with symbolic inertias
/// prints M₁₁ with `Ixx₃ s₂₃²` where it printed its four expanded terms, and every entry of
/// its first row of M and of G expands back to the derived polynomial.
#[test]
fn a_long_symbolic_sum_folds_in_parts_and_expands_back() {
    let mech = common::load_path(&common::root().join("mechanisms/puma560-craig.toml"));
    let d = derive::dynamics::lagrange(&mech, DEFAULT_MAX_TERMS).unwrap();
    let m11 = &d.mass[0][0];
    assert!(
        m11.len() > dhomega::algebra::MAX_COMPACT_TERMS,
        "{}",
        m11.len()
    );
    let shown = dhomega::render::Shown::of(m11, true);
    assert!(
        shown.len() < m11.len() / 2,
        "{} of {}",
        shown.len(),
        m11.len()
    );
    let text = shown.text(Notation::Unicode, mech.symbols());
    assert!(text.contains(" Ixx₃ s₂₃² "), "{text}");
    assert!(!text.contains("Ixx₃ s₂² s₃²"), "{text}");
    for p in d.mass[0].iter().chain(&d.gravity) {
        let c = Compact::new(p).unwrap();
        assert!(c.expand().unwrap().trig_eq(p).unwrap());
    }
}
