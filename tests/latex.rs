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
/// cites them, compile with no label defined twice, none undefined and no line overfull: in
/// one column at 11 pt with 2 cm margins and at 12 pt (the narrowest one-column `article`),
/// and with `--columns 2` in a two-column `article` at 10 pt.
#[test]
fn two_mechanisms_fragments_share_one_article() {
    if !common::consumer("pdflatex", "texlive-latex-base", "fragments in one article") {
        return;
    }
    let layouts: [(&str, &[&str]); 3] = [
        (
            "\\documentclass[11pt]{article}\n\\usepackage[margin=2cm]{geometry}",
            &[],
        ),
        ("\\documentclass[12pt]{article}", &[]),
        (
            "\\documentclass[10pt,twocolumn]{article}",
            &["--columns", "2"],
        ),
    ];
    for (class, columns) in layouts {
        let dir = tempfile::tempdir().unwrap();
        let fragment = |args: &[&str], name: &str| {
            let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
                .current_dir(common::root())
                .args(args)
                .args(columns)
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
        assert!(
            puma.contains("\\label{eq:puma560:M-1-1}") && puma.contains("\\label{eq:puma560:tau}")
        );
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
        let article = format!(
            "{class}\n\\usepackage{{amsmath}}\n\\allowdisplaybreaks\n\\begin{{document}}\nThe PUMA's (\\ref{{eq:puma560:omega-3}}), (\\ref{{eq:puma560:M-1-1}}) and (\\ref{{eq:puma560:tau}}); the planar arm's (\\ref{{eq:planar-3r:M-1-1}}) and (\\ref{{eq:planar-3r:tau}}).\n\\input{{puma-omega}}\n\\input{{puma-dynamics}}\n\\input{{planar-dynamics}}\n\\end{{document}}\n"
        );
        // Twice, so that the references resolve.
        pdflatex(dir.path(), "article", &article);
        pdflatex(dir.path(), "article", &article);
        let log = std::fs::read_to_string(dir.path().join("article.log")).unwrap();
        assert!(!log.contains("multiply defined"), "{class}\n{log}");
        assert!(!log.contains("undefined"), "{class}\n{log}");
    }
    let refused = Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(["derive", "planar-3r", "--label-prefix", "a}b"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr)
            .contains("a label prefix is 1 to 40 ASCII letters, digits, '.', '_' or '-'")
    );
}

/// The align bodies of a LaTeX output: per `align`, its equations, each as its lines' label
/// (the first line's left-hand side) and right-hand sides, without numbers and labels.
fn align_equations(tex: &str) -> Vec<Vec<(String, Vec<String>)>> {
    let mut blocks = Vec::new();
    // An equation too long for one `align` goes on in the next.
    let mut last = String::new();
    for body in tex.split("\\begin{align}\n").skip(1) {
        let body = body.split("\n\\end{align}").next().unwrap();
        let mut equations: Vec<(String, Vec<String>)> = Vec::new();
        for line in body.split(" \\\\\n") {
            let line = line.replace(" \\nonumber", "");
            let line = match line.find(" \\label{") {
                Some(k) => line[..k].to_owned(),
                None => line,
            };
            if let Some(rhs) = line.strip_prefix("&\\quad ") {
                if equations.is_empty() {
                    equations.push((last.clone(), Vec::new()));
                }
                equations
                    .last_mut()
                    .unwrap()
                    .1
                    .push(format!("{{}}\\quad {rhs}"));
            } else {
                let (label, rhs) = line.split_once(" &= ").unwrap();
                last = label.to_owned();
                equations.push((last.clone(), vec![format!("{{}}= {rhs}")]));
            }
        }
        blocks.push(equations);
    }
    blocks
}

/// The first term of a continuation line with its sign (` - a b` of `{}\quad - a b + c`).
fn first_term(rhs: &str) -> String {
    let rest = rhs.strip_prefix("{}\\quad ").unwrap();
    let (mut braces, mut parens) = (0i32, 0i32);
    for (k, c) in rest.char_indices() {
        match c {
            '{' => braces += 1,
            '}' => braces -= 1,
            '(' => parens += 1,
            ')' => parens -= 1,
            _ => {}
        }
        if k > 1
            && braces == 0
            && parens == 0
            && (rest[k..].starts_with(" + ") || rest[k..].starts_with(" - "))
        {
            return format!(" {}", &rest[..k]);
        }
    }
    format!(" {rest}")
}

/// Issue 30, item 4: LaTeX lines use the width they have. pdflatex sets every line of the
/// shipped arms' equations of motion, ω and velocities, each with its `align`'s label column,
/// in the document each is meant for: a standalone page, a one-column `article` at 12 pt (the
/// narrowest), and `--columns 2`'s two-column `article`. No line is wider than the line; each
/// line but an equation's last fills at least 80 % of it, or the next term would not have
/// fitted (the line with it takes over 90 %: the margin the breaker keeps for its ruler; with
/// the equation's number beside it, before the last line).
#[test]
fn broken_lines_fill_the_width_pdflatex_gives_them() {
    if !common::consumer("pdflatex", "texlive-latex-base", "line fill") {
        return;
    }
    let layouts: [(&str, &[&str]); 3] = [
        (
            "\\documentclass[11pt]{article}\n\\usepackage[margin=2cm]{geometry}",
            &["--standalone"],
        ),
        ("\\documentclass[12pt]{article}", &[]),
        (
            "\\documentclass[10pt,twocolumn]{article}",
            &["--columns", "2"],
        ),
    ];
    let outputs: [&[&str]; 6] = [
        &["puma560", "--dynamics"],
        &["stanford-arm", "--dynamics"],
        &["three-link-symbolic", "--dynamics"],
        &["scara", "--dynamics", "--parts", "all"],
        &["franka-panda"],
        &["franka-panda", "--velocity"],
    ];
    let dir = tempfile::tempdir().unwrap();
    for (class, layout) in layouts {
        // What to measure: (block, label) widths and (block, line, with next) widths.
        let mut probes = String::new();
        let mut lines: Vec<(usize, usize, Option<usize>, bool, String)> = Vec::new();
        let mut labels: Vec<usize> = Vec::new();
        let mut n = 0usize;
        let mut probe = |tex: &str, probes: &mut String| {
            probes.push_str(&format!(
                "\\sbox0{{$\\displaystyle {tex}$}}\\typeout{{W{n}=\\the\\wd0}}\n"
            ));
            n += 1;
            n - 1
        };
        let mut block_of_label: Vec<usize> = Vec::new();
        let mut block = 0;
        for args in outputs {
            let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
                .current_dir(common::root())
                .arg("derive")
                .args(args)
                .args(["--format", "latex"])
                .args(layout)
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(0), "{args:?}");
            let tex = String::from_utf8(out.stdout).unwrap();
            for equations in align_equations(&tex) {
                for (label, rhs) in &equations {
                    labels.push(probe(label, &mut probes));
                    block_of_label.push(block);
                    for (k, line) in rhs.iter().enumerate() {
                        let alone = probe(line, &mut probes);
                        let next = rhs
                            .get(k + 1)
                            .map(|next| probe(&format!("{line}{}", first_term(next)), &mut probes));
                        lines.push((block, alone, next, k + 2 == rhs.len(), line.clone()));
                    }
                }
                block += 1;
            }
        }
        let source = format!(
            "{class}\n\\usepackage{{amsmath}}\n\\begin{{document}}\n\\typeout{{LW=\\the\\linewidth}}\\typeout{{EM=\\the\\fontdimen6\\font}}\n{probes}\\mbox{{}}\n\\end{{document}}\n"
        );
        pdflatex(dir.path(), "fill", &source);
        let log = std::fs::read_to_string(dir.path().join("fill.log")).unwrap();
        let points = |key: &str| -> f64 {
            let at = log
                .find(&format!("\n{key}="))
                .unwrap_or_else(|| panic!("{key}"));
            let rest = &log[at + key.len() + 2..];
            rest[..rest.find("pt").unwrap()].parse().unwrap()
        };
        let width = points("LW");
        let em = points("EM");
        let mut column = vec![0.0f64; block];
        for (k, &id) in labels.iter().enumerate() {
            let b = block_of_label[k];
            column[b] = column[b].max(points(&format!("W{id}")));
        }
        let (mut filled, mut broken) = (0.0, 0usize);
        for (b, alone, next, before_last, tex) in &lines {
            let (b, alone, next) = (*b, *alone, *next);
            // The line before an equation's last gives its last term away where the
            // equation's number has no room beside it: 3.3 em.
            let tag = if *before_last { 3.3 * em } else { 0.0 };
            let line = column[b] + points(&format!("W{alone}"));
            assert!(
                line <= width + 0.1,
                "{class} {layout:?}: a line of {line} pt on {width} pt"
            );
            let Some(next) = next else { continue };
            let with_next = column[b] + points(&format!("W{next}"));
            assert!(
                line >= 0.8 * width || with_next + tag > 0.9 * width,
                "{class} {layout:?}: a line fills {:.0} % and {:.0} % with the next term: {tex}",
                100.0 * line / width,
                100.0 * with_next / width
            );
            filled += line / width;
            broken += 1;
        }
        assert!(broken > 100, "{class}: {broken} broken lines");
        println!(
            "{class} {layout:?}: {broken} broken lines fill {:.1} % of {width} pt on average",
            100.0 * filled / broken as f64
        );
    }
}

/// Issue 30, item 4: `--columns` and `--line-width` are checked where they are given: a
/// width is a number with a unit (252pt at a 10 pt body font is 25.2em, byte for byte), one
/// outside 10em to 120em or without a unit is refused, and either with a format that does
/// not break LaTeX lines is a conflict; nothing reaches standard output.
#[test]
fn columns_and_line_width_are_checked_where_given() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .arg("derive")
            .args(args)
            .output()
            .unwrap()
    };
    let em = run(&[
        "puma560",
        "--dynamics",
        "--format",
        "latex",
        "--line-width",
        "25.2em",
    ]);
    let pt = run(&[
        "puma560",
        "--dynamics",
        "--format",
        "latex",
        "--line-width",
        "252pt",
    ]);
    assert_eq!(em.status.code(), Some(0));
    assert_eq!(em.stdout, pt.stdout);
    let narrow = run(&[
        "puma560",
        "--dynamics",
        "--format",
        "latex",
        "--columns",
        "2",
    ]);
    assert!(narrow.stdout.len() > em.stdout.len() / 2);
    assert_ne!(narrow.stdout, em.stdout);
    let width_message = "a line width is a number with a unit, em, pt, mm, cm or in (pt, mm, cm and in at a 10 pt body font), from 10em to 120em, such as 25.2em or 252pt";
    for bad in ["5em", "25", "25.2 furlongs", "0em", "200em", "nanem"] {
        let out = run(&["puma560", "--format", "latex", "--line-width", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(out.stdout.is_empty(), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(width_message), "{bad}: {err}");
    }
    for (args, option) in [
        (&["--columns", "2"][..], "--columns"),
        (
            &["--line-width", "30em", "--format", "json"][..],
            "--line-width",
        ),
    ] {
        let out = run(&[&["planar-3r"][..], args].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(option)
                && err.contains("it breaks LaTeX and Markdown lines; text wraps at --width"),
            "{err}"
        );
    }
    let both = run(&[
        "planar-3r",
        "--format",
        "latex",
        "--columns",
        "2",
        "--line-width",
        "30em",
    ]);
    assert_eq!(both.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&both.stderr).contains("cannot be used with"));
    let three = run(&["planar-3r", "--format", "latex", "--columns", "3"]);
    assert_eq!(three.status.code(), Some(2));
}

/// Issue 30, item 3: zero entries are listed, so that every label a paper cites exists: the
/// PUMA 560's fragment labels every M_{j,k} (j ≤ k), every C_{j,k} and every F_j, and its
/// zeros read `M_{4,5} &= 0` as in the text's `M₄₅ = 0`.
#[test]
fn every_entry_of_m_c_and_f_has_its_label_zeros_included() {
    let run = |format: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .args(["derive", "puma560", "--dynamics", "--format", format])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0));
        String::from_utf8(out.stdout).unwrap()
    };
    let tex = run("latex");
    for j in 1..=6 {
        for k in 1..=6 {
            if j <= k {
                assert!(
                    tex.contains(&format!("\\label{{eq:puma560:M-{j}-{k}}}")),
                    "M {j} {k}"
                );
            }
            assert!(
                tex.contains(&format!("\\label{{eq:puma560:C-{j}-{k}}}")),
                "C {j} {k}"
            );
        }
        assert!(
            tex.contains(&format!("\\label{{eq:puma560:F-{j}}}")),
            "F {j}"
        );
    }
    assert!(
        tex.contains("M_{4,5} &= 0 \\label{eq:puma560:M-4-5}"),
        "{tex}"
    );
    assert!(run("text").contains("\nM₄₅ = 0\n"));
}

/// Issue 30, item 4: a standalone document set in two columns (`--columns 2`) has no line
/// overfull where the line can be broken: short ω as row vectors only where the row fits the
/// column (the spherical wrist's ω₃₃ does not), and the regressor's entries broken for the
/// widest left-hand side of their `align` (∂τ₂/∂MY₃ beside ∂τ₂/∂m₃).
#[test]
fn two_column_standalone_documents_break_for_their_column() {
    if !common::consumer("pdflatex", "texlive-latex-base", "two-column standalone") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, args) in [
        ("wrist", &["spherical-wrist"][..]),
        (
            "fig1-regressor",
            &["stepniewski-2001-fig1", "--regressor"][..],
        ),
        ("puma-dynamics", &["puma560", "--dynamics"][..]),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .arg("derive")
            .args(args)
            .args(["--format", "latex", "--standalone", "--columns", "2"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let tex = String::from_utf8(out.stdout).unwrap();
        assert!(
            tex.starts_with("\\documentclass[11pt,twocolumn]{article}\n"),
            "{tex}"
        );
        pdflatex(dir.path(), name, &tex);
    }
}
