//! Golden outputs of every shipped mechanism in every format (rewrite with DHOMEGA_BLESS=1,
//! then review the diff), and the JSON read back into the same polynomials.

mod common;

use dhomega::algebra::Poly;
use dhomega::command::{self, DeriveOptions};
use dhomega::derive::{self, DEFAULT_MAX_TERMS};
use dhomega::mechanism::Mechanism;
use dhomega::render::Format;
use pretty_assertions::assert_eq;
use serde_json::Value;

fn output(mech: &Mechanism, format: Format) -> String {
    command::derive(
        mech,
        &DeriveOptions {
            format,
            ..DeriveOptions::default()
        },
    )
    .unwrap()
}

#[test]
fn every_shipped_mechanism_matches_its_golden_outputs() {
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        for (format, ext) in [
            (Format::Text, "txt"),
            (Format::Ascii, "ascii"),
            (Format::Json, "json"),
            (Format::Latex, "tex"),
            (Format::Markdown, "md"),
        ] {
            let out = output(&mech, format);
            assert_eq!(
                out,
                output(&mech, format),
                "{stem}: output must be deterministic"
            );
            common::golden(
                &common::root().join(format!("tests/golden/{stem}.{ext}")),
                &out,
            );
        }
    }
}

fn poly_of(expr: &Value, mech: &Mechanism) -> Poly {
    let poly = common::json_poly(expr, mech);
    // Without angle sums, the text field reads back as the same polynomial.
    let text = expr["text"].as_str().unwrap();
    let has_sums = expr["terms"].as_array().unwrap().iter().any(|t| {
        t["factors"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["arg"].as_str().is_some_and(|a| a.contains(['+', '-'])))
    });
    if !has_sums {
        assert_eq!(
            dhomega::algebra::parse_poly(text, mech.symbols()).unwrap(),
            poly,
            "{text}"
        );
    }
    poly
}

#[test]
fn json_reads_back_to_the_derived_polynomials() {
    let extra = common::load_str(
        "[[link]]\nalpha = 30\n[[link]]\nalpha = \"alpha2\"\ntheta = 15\n[[link]]\njoint = \"prismatic\"\ntheta = 20\nalpha = \"beta\"\n[[link]]\nalpha = \"pi/2\"\n",
    );
    let mut mechs: Vec<Mechanism> = common::shipped()
        .iter()
        .map(|p| common::load_path(p))
        .collect();
    mechs.push(extra);
    for mech in &mechs {
        let doc: Value = serde_json::from_str(&output(mech, Format::Json)).unwrap();
        assert_eq!(doc["dhomega"], "1");
        assert_eq!(doc["frame"], "link");
        assert_eq!(
            doc["mechanism"]["links"].as_u64().unwrap() as usize,
            mech.len()
        );
        let derived = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
        let omega = doc["omega"].as_array().unwrap();
        assert_eq!(omega.len(), mech.len());
        for (i, link) in omega.iter().enumerate() {
            assert_eq!(link["link"].as_u64().unwrap() as usize, i + 1);
            for (c, e) in link["components"].as_array().unwrap().iter().enumerate() {
                let read = poly_of(e, mech);
                assert!(
                    read.trig_eq(&derived[i][c]).unwrap(),
                    "link {}: {read:?}",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn json_constants_hold_the_radian_value_of_every_numeric_angle_used() {
    let mech = common::load_str(
        "[[link]]\nalpha = 30\n[[link]]\nalpha = \"alpha2\"\n[[link]]\njoint = \"prismatic\"\ntheta = 20\nalpha = 0\n[[link]]\nalpha = 0\n",
    );
    let doc: Value = serde_json::from_str(&output(&mech, Format::Json)).unwrap();
    let constants = doc["constants"].as_object().unwrap();
    let keys: Vec<&str> = constants.keys().map(String::as_str).collect();
    assert_eq!(keys, ["alpha1", "theta3"]);
    assert_eq!(constants["alpha1"].as_f64().unwrap(), 30f64.to_radians());
    assert_eq!(constants["theta3"].as_f64().unwrap(), 20f64.to_radians());
    // A symbolic twist is not a constant: it is listed by name only through its args.
    let text = output(&mech, Format::Text);
    assert!(
        text.contains("sα₁ = sin α₁, cα₁ = cos α₁, α₁ = 30°"),
        "{text}"
    );
    assert!(text.contains("α₂ symbolic"), "{text}");
    assert!(
        text.contains("joint 3 is prismatic: Θ̇₃ = 0, θ₃ = 20° fixed"),
        "{text}"
    );
}

/// For every shipped mechanism, `derive` with `options` against `tests/golden/<stem>.<suffix>`.
fn golden_derive(suffix: &str, options: DeriveOptions) {
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let out = command::derive(&mech, &options).unwrap();
        common::golden(
            &common::root().join(format!("tests/golden/{stem}.{suffix}")),
            &out,
        );
    }
}

#[test]
fn every_shipped_mechanism_matches_its_golden_steps() {
    golden_derive(
        "steps.txt",
        DeriveOptions {
            form: command::Form::Steps,
            ..DeriveOptions::default()
        },
    );
}

#[test]
fn every_shipped_mechanism_matches_its_golden_base_frame_and_ops() {
    golden_derive(
        "base.txt",
        DeriveOptions {
            frame: dhomega::render::Frame::Base,
            ..DeriveOptions::default()
        },
    );
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let ops = command::ops(Some(&mech), Some(&format!("..{}", mech.len())), false).unwrap();
        common::golden(
            &common::root().join(format!("tests/golden/{stem}.ops.txt")),
            &ops,
        );
    }
}

#[test]
fn every_shipped_mechanism_matches_its_golden_nested_form() {
    for (format, ext) in [(Format::Text, "txt"), (Format::Latex, "tex")] {
        golden_derive(
            &format!("nested.{ext}"),
            DeriveOptions {
                format,
                form: command::Form::Nested,
                ..DeriveOptions::default()
            },
        );
    }
}

#[test]
fn generated_code_matches_its_golden_files() {
    use dhomega::codegen::{self, Form, Lang};
    for (stem, form) in [
        ("stepniewski-2001-fig1", Form::Closed),
        ("puma560", Form::Nested),
    ] {
        let mech = common::load_path(&common::root().join(format!("mechanisms/{stem}.toml")));
        for lang in Lang::ALL {
            let code =
                codegen::generate(&mech, lang, form, 1..=mech.len(), DEFAULT_MAX_TERMS).unwrap();
            let form_name = if form == Form::Closed {
                "closed"
            } else {
                "nested"
            };
            let path = common::root().join(format!(
                "tests/golden/{stem}.{form_name}.{}",
                lang.extension()
            ));
            common::golden(&path, &code);
        }
    }
}

/// A shipped arm's base parameters and base regressor against `tests/golden/STEM.base-parameters.txt`;
/// its JSON's sections (the first headed `heading…`, with `count` entries); and README quoting
/// the golden's line that starts with `quoted`.
fn base_parameters_match_their_golden(stem: &str, heading: &str, count: usize, quoted: &str) {
    let mech = common::load_path(&common::root().join(format!("mechanisms/{stem}.toml")));
    let options = DeriveOptions {
        quantity: command::Quantity::BaseParameters,
        ..DeriveOptions::default()
    };
    let text = command::derive(&mech, &options).unwrap();
    common::golden(
        &common::root().join(format!("tests/golden/{stem}.base-parameters.txt")),
        &text,
    );
    assert_eq!(text.lines().filter(|l| l.starts_with('β')).count(), count);
    let json = command::derive(
        &mech,
        &DeriveOptions {
            format: Format::Json,
            ..options
        },
    )
    .unwrap();
    let v: Value = serde_json::from_str(&json).unwrap();
    let sections = v["sections"].as_array().unwrap();
    assert_eq!(sections[0]["key"], "base_parameters");
    let said = sections[0]["heading"].as_str().unwrap();
    assert!(said.starts_with(heading), "{stem}: {said}");
    assert_eq!(sections[0]["entries"].as_array().unwrap().len(), count);
    assert_eq!(sections[1]["key"], "base_regressor");
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let line = text.lines().find(|l| l.starts_with(quoted)).unwrap();
    assert!(
        readme.contains(&format!("\n{line}\n")),
        "README's quote is not {line}"
    );
}

/// The PUMA 560's 58 base parameters with Robotics Toolbox's numbers, its drive train
/// included (the rigid bodies' 36 and 22 of the drive trains'); README quotes β₁.
#[test]
fn the_puma_560s_base_parameters_match_their_golden() {
    base_parameters_match_their_golden(
        "puma560",
        "the base parameters, each regrouping the parameters that enter tau only with it",
        58,
        "β₁ = ",
    );
}

/// The PUMA 560's base parameters in Craig's table with his symbolic a₂, a₃, d₃, d₄: 36, as
/// with the numbers, in the textbook's form (ZZ₁ + YY₂ + m₃ a₂² + …), the JSON saying, as the
/// text does, that the lengths are in general position; README quotes β₂.
#[test]
fn the_craig_puma_560s_symbolic_base_parameters_match_their_golden() {
    base_parameters_match_their_golden(
        "puma560-craig",
        "the base parameters for symbolic lengths in general position",
        36,
        "β₂ = ",
    );
}

/// `codegen --dynamics` of the planar 3R in every language, and `ops --dynamics` of every
/// shipped mechanism: a change to the nested Newton–Euler program shows as a reviewable diff.
#[test]
fn generated_dynamics_and_their_operation_counts_match_their_golden_files() {
    use dhomega::codegen::{self, Lang};
    let mech = common::load_path(&common::root().join("mechanisms/planar-3r.toml"));
    for lang in Lang::ALL {
        let code = codegen::generate_dynamics(&mech, lang, DEFAULT_MAX_TERMS).unwrap();
        let path = common::root().join(format!(
            "tests/golden/planar-3r.dynamics.{}",
            lang.extension()
        ));
        common::golden(&path, &code);
    }
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let text = command::ops_dynamics(&mech, DEFAULT_MAX_TERMS, false).unwrap();
        common::golden(
            &common::root().join(format!("tests/golden/{stem}.ops-dynamics.txt")),
            &text,
        );
    }
}

#[test]
fn every_shipped_mechanism_matches_its_golden_conversion() {
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let to = match mech.convention() {
            dhomega::mechanism::Convention::Standard => dhomega::mechanism::Convention::Modified,
            dhomega::mechanism::Convention::Modified => dhomega::mechanism::Convention::Standard,
        };
        let out = command::convert(&mech, to, DEFAULT_MAX_TERMS).unwrap().toml;
        common::golden(
            &common::root().join(format!("tests/golden/{stem}.{}.toml", to.name())),
            &out,
        );
    }
}
