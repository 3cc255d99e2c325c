//! The LaTeX output compiles with a real pdflatex (Debian's texlive-latex-base; `.ci/run`
//! installs it), for every shipped mechanism, in both notations, and for the steps.

mod common;

use std::process::Command;

use dhomega::command::{self, DeriveOptions, Form, Quantity};
use dhomega::render::{Document, Folding, Format, Letters, Style};

fn pdflatex(dir: &std::path::Path, name: &str, source: &str) {
    let tex = dir.join(format!("{name}.tex"));
    std::fs::write(&tex, source).unwrap();
    let out = Command::new("pdflatex")
        .current_dir(dir)
        .args([
            "-interaction=nonstopmode",
            "-halt-on-error",
            "-no-shell-escape",
        ])
        .arg(&tex)
        .output()
        .unwrap_or_else(|e| {
            panic!("pdflatex could not run ({e}): install texlive-latex-base, as .ci/run does")
        });
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{name}.tex does not compile:\n{log}");
    assert!(
        !log.contains("Overfull \\hbox"),
        "{name}.tex runs off the page:\n{log}"
    );
    assert!(dir.join(format!("{name}.pdf")).exists());
}

#[test]
fn standalone_latex_of_every_shipped_mechanism_compiles() {
    if !common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "standalone_latex_of_every_shipped_mechanism_compiles",
    ) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dhomega-latex-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        for q in [false, true] {
            let style = Style {
                letters: if q { Letters::Robotics } else { Letters::Paper },
                document: Document::Standalone,
                folding: if q {
                    Folding::Expanded
                } else {
                    Folding::Compact
                },
                ..Default::default()
            };
            for steps in [false, true] {
                let source = command::derive(
                    &mech,
                    &DeriveOptions {
                        format: Format::Latex,
                        style,
                        form: if steps { Form::Steps } else { Form::Closed },
                        ..DeriveOptions::default()
                    },
                )
                .unwrap();
                assert!(source.starts_with("\\documentclass"), "{stem}");
                let name = format!(
                    "{stem}{}{}",
                    if q { "-q" } else { "" },
                    if steps { "-steps" } else { "" }
                );
                pdflatex(&dir, &name, &source);
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_symbolic_and_odd_mechanism_compiles_too() {
    if !common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "a_symbolic_and_odd_mechanism_compiles_too",
    ) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dhomega-latex-odd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mech = common::load_str(
        "name = \"odd_arm & co: 100% ~Greek β\"\nconvention = \"modified\"\n[[link]]\nalpha = 30\ntheta = 90\n[[link]]\nalpha = \"alpha2\"\ntheta = \"-pi/2\"\n[[link]]\njoint = \"prismatic\"\ntheta = \"phi\"\nalpha = \"beta\"\nd = \"L_3\"\n[[link]]\nalpha = \"foo_bar\"\ntheta = \"off4\"\n",
    );
    let source = command::derive(
        &mech,
        &DeriveOptions {
            format: Format::Latex,
            style: Style {
                document: Document::Standalone,
                ..Style::default()
            },
            ..DeriveOptions::default()
        },
    )
    .unwrap();
    pdflatex(&dir, "odd", &source);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn standalone_jacobian_energy_and_nested_documents_compile() {
    if !common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "standalone_jacobian_energy_and_nested_documents_compile",
    ) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dhomega-latex-more-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut mechs = common::shipped_loaded();
    // The energy's legend names the file's inertia symbols, underscores and signs included.
    mechs.push((
        "named-inertia".to_owned(),
        common::load_str(
            "[[link]]\nalpha = 90\n[link.inertia]\nixx = 1\niyy = \"J_2\"\nizz = 1\nixy = \"-K\"\n",
        ),
    ));
    for (stem, mech) in mechs {
        for (what, options) in [
            (
                "jacobian",
                DeriveOptions {
                    quantity: Quantity::Jacobian,
                    ..DeriveOptions::default()
                },
            ),
            (
                "energy",
                DeriveOptions {
                    quantity: Quantity::MassMatrix,
                    ..DeriveOptions::default()
                },
            ),
            (
                "nested",
                DeriveOptions {
                    form: Form::Nested,
                    ..DeriveOptions::default()
                },
            ),
        ] {
            let source = command::derive(
                &mech,
                &DeriveOptions {
                    format: Format::Latex,
                    style: Style {
                        document: Document::Standalone,
                        ..Style::default()
                    },
                    ..options
                },
            )
            .unwrap();
            assert!(source.starts_with("\\documentclass"), "{stem} {what}");
            assert!(source.ends_with("\\end{document}\n"), "{stem} {what}");
            pdflatex(&dir, &format!("{stem}-{what}"), &source);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn angle_strings_are_spelled_from_their_grammar_in_every_notation() {
    // Patching the text once turned "π/2" into "\\pi  /2" and "2 π" into "2 \\pi", which
    // LaTeX reads as a line break.
    let mech = common::load_str(
        "[[link]]\nalpha = \"3*pi/4\"\ntheta = \"90deg\"\n[[link]]\nalpha = \"-90 deg\"\ntheta = \"0.5rad\"\n[[link]]\nalpha = \"2 π\"\ntheta = \"-pi\"\n[[link]]\njoint = \"prismatic\"\nalpha = \"π/2\"\ntheta = \"1.5\"\n",
    );
    let show = |format| {
        command::derive(
            &mech,
            &DeriveOptions {
                format,
                ..DeriveOptions::default()
            },
        )
        .unwrap()
    };
    let markdown = show(Format::Markdown);
    for cell in [
        "$3\\pi /4$",
        "$-90^{\\circ}$",
        "$2\\pi$",
        "$\\pi /2$",
        "$q_{3} - \\pi$",
    ] {
        assert!(markdown.contains(cell), "{cell} missing:\n{markdown}");
    }
    assert!(!markdown.contains("\\\\pi"), "{markdown}");
    let text = show(Format::Text);
    for spelled in ["q₁ + 90°", "α₁ = 3π/4", "q₂ + 0.5 rad"] {
        assert!(text.contains(spelled), "{spelled} missing:\n{text}");
    }
    let ascii = show(Format::Ascii);
    for spelled in ["q1 + 90 deg", "alpha1 = 3*pi/4", "q2 + 0.5 rad"] {
        assert!(ascii.contains(spelled), "{spelled} missing:\n{ascii}");
    }
    // The standalone document compiles (it did not while "π/2" became "\\pi  /2").
    if common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "angle_strings_are_spelled_from_their_grammar_in_every_notation",
    ) {
        let dir = tempfile::tempdir().unwrap();
        let source = command::derive(
            &mech,
            &DeriveOptions {
                format: Format::Latex,
                style: Style {
                    document: Document::Standalone,
                    ..Style::default()
                },
                ..DeriveOptions::default()
            },
        )
        .unwrap();
        pdflatex(dir.path(), "angles", &source);
    }
}

#[test]
fn the_standalone_latex_of_positions_velocities_and_dynamics_compiles() {
    if !common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "the_standalone_latex_of_positions_velocities_and_dynamics_compiles",
    ) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dhomega-latex-dyn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for stem in ["puma560", "stanford-arm", "kuka-kr16", "puma560-craig"] {
        let mech = common::load_path(&common::root().join(format!("mechanisms/{stem}.toml")));
        for (what, quantity, links, letters) in [
            ("dynamics", Quantity::Dynamics, Some("2"), Letters::Paper),
            ("position", Quantity::Position, Some("3"), Letters::Paper),
            ("velocity", Quantity::Velocity, None, Letters::Robotics),
            ("regressor", Quantity::Regressor, Some("3"), Letters::Paper),
            ("base", Quantity::BaseParameters, Some("6"), Letters::Paper),
        ] {
            let source = command::derive(
                &mech,
                &DeriveOptions {
                    quantity,
                    format: Format::Latex,
                    links: links.map(str::to_owned),
                    style: Style {
                        letters,
                        document: Document::Standalone,
                        ..Style::default()
                    },
                    ..DeriveOptions::default()
                },
            )
            .unwrap();
            pdflatex(&dir, &format!("{stem}-{what}"), &source);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn standalone_documents_with_the_frames_figure_compile_and_show_draws_figure() {
    if !common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "the documents with a figure",
    ) || !common::tex_file(
        "tikz.sty",
        "texlive-pictures",
        "the documents with a figure",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let style = Style {
        document: Document::StandaloneWithFigure,
        ..Default::default()
    };
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let figure = command::draw(
            &mech,
            &command::DrawOptions {
                q: None,
                set: Vec::new(),
                view: dhomega::draw::View::Isometric,
                axes: dhomega::draw::Axes::XZ,
                format: command::DrawFormat::Tikz,
            },
        )
        .unwrap();
        for (what, quantity, form) in [
            ("omega", Quantity::AngularVelocity, Form::Closed),
            ("steps", Quantity::AngularVelocity, Form::Steps),
            ("position", Quantity::Position, Form::Closed),
        ] {
            let source = command::derive(
                &mech,
                &DeriveOptions {
                    format: Format::Latex,
                    style,
                    quantity,
                    form,
                    ..DeriveOptions::default()
                },
            )
            .unwrap();
            assert!(source.contains("\\usepackage{tikz}\n"), "{stem} {what}");
            assert!(
                source.contains(&format!(
                    "\\begin{{figure}}[ht]\n\\centering\n{figure}\\caption{{"
                )),
                "{stem} {what}: the document's figure is not `draw --format tikz`'s"
            );
            pdflatex(dir.path(), &format!("{stem}-{what}-figure"), &source);
        }
    }
}

/// Issue 14, item 1: one numbered `align` with a `\label` per link, one layout for every ω,
/// and no lone term on a component's last line when the line before could give it one.
#[test]
fn omega_is_one_numbered_align_with_a_label_per_link_and_no_lone_terms() {
    let terms = |line: &str| line.matches(" + ").count() + line.matches(" - ").count() + 1;
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let tex = command::derive(
            &mech,
            &DeriveOptions {
                format: Format::Latex,
                ..DeriveOptions::default()
            },
        )
        .unwrap();
        let name = path.display();
        assert_eq!(tex.matches("\\begin{align}").count(), 1, "{name}");
        assert!(!tex.contains("align*"), "{name}");
        for i in 1..=mech.len() {
            assert_eq!(
                tex.matches(&format!("\\label{{eq:omega-{i}}}")).count(),
                1,
                "{name}: link {i}"
            );
        }
        let lines: Vec<&str> = tex.lines().collect();
        let rows = lines
            .iter()
            .filter(|l| l.contains("^{T} &= \\begin{bmatrix}"))
            .count();
        assert!(rows == 0 || rows == mech.len(), "{name}: two layouts");
        for (k, line) in lines.iter().enumerate() {
            let next_continues = lines.get(k + 1).is_some_and(|n| n.starts_with("&\\quad"));
            if line.starts_with("&\\quad") && !next_continues {
                let previous = lines[k - 1];
                assert!(
                    terms(line) > 1 || terms(previous) <= 2,
                    "{name}: a lone term on its line: {line}"
                );
            }
        }
    }
}

/// A document too big for one `align` (the Panda's whole dynamics: 7.7 MB, about 2 000 pages)
/// compiles: its equations are split over `align`s of at most 120 lines, numbered on, each
/// label once.
#[test]
fn the_pandas_whole_dynamics_compiles_in_bounded_aligns() {
    if !common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "the Panda's dynamics document",
    ) {
        return;
    }
    let mech = common::load_path(&common::root().join("mechanisms/franka-panda.toml"));
    let source = command::derive(
        &mech,
        &DeriveOptions {
            quantity: Quantity::Dynamics,
            format: Format::Latex,
            // Every part, τ expanded too: the largest document.
            parts: command::Parts::all(),
            style: Style {
                document: Document::Standalone,
                ..Style::default()
            },
            ..DeriveOptions::default()
        },
    )
    .unwrap();
    let mut labels = std::collections::BTreeSet::new();
    for label in source.split("\\label{").skip(1) {
        let name = label.split('}').next().unwrap();
        assert!(labels.insert(name.to_owned()), "label {name} twice");
    }
    assert!(
        labels.contains("eq:M-7-7") && labels.contains("eq:tau-7"),
        "{labels:?}"
    );
    for block in source.split("\\begin{align}").skip(1) {
        let body = block.split("\\end{align}").next().unwrap();
        assert!(
            body.lines().count() <= 122,
            "an align of {} lines",
            body.lines().count()
        );
    }
    let dir = tempfile::tempdir().unwrap();
    pdflatex(dir.path(), "panda-dynamics", &source);
}

/// Issue 30, item 4: fragments paste. Each fragment opens with a comment saying what its
/// preamble needs, and its labels carry the mechanism's name (`eq:puma560:M-2-3`), so that the
/// PUMA 560's ω and equations of motion and the planar 3R's, `\input` into one article that
/// cites them, compile with no label defined twice and none undefined.
#[test]
fn two_mechanisms_fragments_share_one_article() {
    if !common::consumer("pdflatex", "texlive-latex-base", "fragments in one article") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let fragment = |args: &[&str], name: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .current_dir(common::root())
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            text.starts_with("% dhomega ")
                && text
                    .lines()
                    .next()
                    .unwrap()
                    .contains("\\usepackage{amsmath} and \\allowdisplaybreaks"),
            "{text}"
        );
        std::fs::write(dir.path().join(format!("{name}.tex")), &text).unwrap();
        text
    };
    let omega = fragment(&["derive", "puma560", "--format", "latex"], "puma-omega");
    let puma = fragment(
        &[
            "derive",
            "mechanisms/puma560.toml",
            "--dynamics",
            "--format",
            "latex",
        ],
        "puma-dynamics",
    );
    let planar = fragment(
        &["derive", "planar-3r", "--dynamics", "--format", "latex"],
        "planar-dynamics",
    );
    assert!(omega.contains("\\label{eq:puma560:omega-3}"), "{omega}");
    assert!(puma.contains("\\label{eq:puma560:M-1-1}") && puma.contains("\\label{eq:puma560:tau}"));
    assert!(planar.contains("\\label{eq:planar-3r:M-1-1}"), "{planar}");
    // A prefix of one's own; one that could break out of \label is refused.
    let own = fragment(
        &[
            "derive",
            "planar-3r",
            "--format",
            "latex",
            "--label-prefix",
            "arm.B_2",
        ],
        "own",
    );
    assert!(own.contains("\\label{eq:arm.B_2:omega-3}"), "{own}");
    let refused = Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(["derive", "planar-3r", "--label-prefix", "a}b"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr)
            .contains("a label prefix is 1 to 40 ASCII letters, digits, '.', '_' or '-'")
    );
    let article = "\\documentclass[11pt]{article}\n\\usepackage[margin=2cm]{geometry}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n\\begin{document}\nThe PUMA's (\\ref{eq:puma560:omega-3}), (\\ref{eq:puma560:M-1-1}) and (\\ref{eq:puma560:tau}); the planar arm's (\\ref{eq:planar-3r:M-1-1}) and (\\ref{eq:planar-3r:tau}).\n\\input{puma-omega}\n\\input{puma-dynamics}\n\\input{planar-dynamics}\n\\end{document}\n";
    // Twice, so that the references resolve.
    pdflatex(dir.path(), "article", article);
    pdflatex(dir.path(), "article", article);
    let log = std::fs::read_to_string(dir.path().join("article.log")).unwrap();
    assert!(!log.contains("multiply defined"), "{log}");
    assert!(!log.contains("undefined"), "{log}");
}
