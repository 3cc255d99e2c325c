//! `codegen --dynamics` (issue 13): the four generated functions compiled and run by their
//! real consumers (gcc, rustc, python3, octave), returning the library's numbers for τ, M, G
//! and C at random configurations; and the library's numbers against the 4×4 reference.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::Rng;
use dhomega::codegen::{self, Lang};
use dhomega::derive::rnea::{Programs, programs};
use dhomega::mechanism::Mechanism;
use dhomega::numeric::{Point, dynamics as reference, random_dynamics_point};

const MAX_TERMS: usize = 5_000_000;

struct Case {
    label: String,
    mech: Mechanism,
    point: Point,
    /// The values of the file's parameters, in order.
    params: Vec<f64>,
    /// Some(k): the functions take `par`, the k values `parameters(…)` returns.
    setup: Option<usize>,
    /// τ, M (row by row), G, C (row by row) and, with a drive train, F, from the library's
    /// programs.
    expected: Vec<f64>,
}

fn eval(mech: &Mechanism, p: &Programs, point: &Point) -> Vec<f64> {
    let value = |atom| point.atom(mech, atom);
    let mut out = p.inverse_dynamics.eval(value);
    out.extend(p.mass_matrix.eval(value));
    out.extend(p.gravity.eval(value));
    out.extend(p.coriolis.eval(value));
    // With a drive train, the friction function too.
    if mech.has_drive_train() {
        out.extend(p.friction.eval(value));
    }
    out
}

fn cases() -> Vec<Case> {
    let mut mechs: Vec<(String, Mechanism)> = ["puma560", "franka-panda", "stanford-arm"]
        .iter()
        .map(|name| {
            let path = common::root()
                .join("mechanisms")
                .join(format!("{name}.toml"));
            ((*name).to_owned(), common::load_path(&path))
        })
        .collect();
    // The PUMA with every inertial parameter a symbol (m1, xc1, Ixx1, …, g).
    let puma = std::fs::read_to_string(common::root().join("mechanisms/puma560.toml")).unwrap();
    let bare: String = puma
        .lines()
        .filter(|l| {
            !["mass", "com", "inertia", "gravity"]
                .iter()
                .any(|k| l.starts_with(k))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    mechs.push(("puma560_symbolic".to_owned(), common::load_str(&bare)));
    // A parameter spelled like a function or an output of the generated code.
    mechs.push((
        "reserved_names".to_owned(),
        common::load_str(
            "gravity = [\"G\", \"tau\", 0]\n[[link]]\nalpha = 90\na = \"M\"\nmass = \"coriolis\"\ncom = [\"C\", 0, 0.1]\ninertia = { ixx = 1, iyy = \"qdd\", izz = 2, about = \"com\" }\n[[link]]\njoint = \"prismatic\"\ntheta = 0\nd = \"inverse_dynamics\"\nalpha = -90\na = \"par\"\nmass = \"parameters\"\ncom = [\"mass_matrix\", 0, 0]\ninertia = { ixx = 1, iyy = 1, izz = 1, about = \"com\" }\n",
        ),
    ));
    // The PUMA on a base tilted by 30° and turned by 100°: gravity in frame 0 holds the
    // sines and cosines of angles that are no quarter turns, which the code writes as numbers.
    mechs.push((
        "puma560_tilted".to_owned(),
        common::load_str(&format!(
            "{puma}\n[base]\nxyz = [0, 0, 0.5]\nrpy = [\"30deg\", 0, \"100deg\"]\n"
        )),
    ));
    // Drive trains (issue 29): rotor inertias, viscous and Coulomb friction, symbolic and
    // numeric, motor side too; one joint at rest, where every language's sign is 0.
    let mut drives = Rng(2929);
    for k in 0..2 {
        let arm = common::random_numeric_dynamic_file(&mut drives, 3 + k);
        let text = common::with_random_drives(&mut drives, &arm, k == 0);
        let mech = common::load_str(&text);
        assert!(
            mech.has_drive_train() && mech.link(2).drive.is_some(),
            "{text}"
        );
        mechs.push((format!("drive_train{k}"), mech));
    }
    let mut rng = Rng(1313);
    for k in 0..6 {
        let text = common::random_dynamic_file(&mut rng, 2 + k % 3);
        mechs.push((format!("random{k}"), common::load_str(&text)));
    }
    // Every number a 17-digit double (issue 27): coefficients past 128 bits, written in the
    // code as their nearest doubles.
    for k in 0..2 {
        let text = common::random_full_precision_dynamic_file(&mut rng, 3 + k);
        mechs.push((format!("full_precision{k}"), common::load_str(&text)));
    }
    mechs
        .into_iter()
        .map(|(label, mech)| {
            let mut point = random_dynamics_point(&mech, &mut rng);
            if label.starts_with("drive_train") {
                point.rates[1] = 0.0;
            }
            let p = programs(&mech, MAX_TERMS).unwrap();
            let signature =
                codegen::dynamics_signature_of(&mech, &codegen::ALL_FUNCTIONS, MAX_TERMS).unwrap();
            let params = signature
                .parameters
                .iter()
                .map(|p| point.symbol(&p.symbol))
                .collect();
            let expected = eval(&mech, &p, &point);
            Case {
                label,
                mech,
                point,
                params,
                setup: signature.setup,
                expected,
            }
        })
        .collect()
}

fn source(case: &Case, lang: Lang) -> String {
    codegen::generate_dynamics(&case.mech, lang, MAX_TERMS).unwrap()
}

fn dir(lang: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "dhomega-codegen-dynamics-{lang}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what} could not run ({e}); .ci/run installs it"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{what} failed:\n{stderr}");
    assert!(stderr.trim().is_empty(), "{what} warned:\n{stderr}");
    String::from_utf8(out.stdout).unwrap()
}

/// Writes `source` to `<dir>/<label>.c` and compiles it with gcc -Werror -pedantic: the binary.
fn compile_c(dir: &std::path::Path, label: &str, source: &str) -> PathBuf {
    let src = dir.join(format!("{label}.c"));
    let bin = dir.join(label);
    std::fs::write(&src, source).unwrap();
    run(
        Command::new("gcc")
            .args([
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
                "-O1",
                "-o",
            ])
            .arg(&bin)
            .arg(&src)
            .arg("-lm"),
        &format!("gcc on {label}"),
    );
    bin
}

fn compare(case: &Case, printed: &str) {
    let values: Vec<f64> = printed
        .split_whitespace()
        .map(|v| {
            v.parse()
                .unwrap_or_else(|_| panic!("{}: not a number {v:?}", case.label))
        })
        .collect();
    assert_eq!(values.len(), case.expected.len(), "{}", case.label);
    for (k, (a, b)) in values.iter().zip(&case.expected).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{}: value {k} is {a}, the library gives {b}",
            case.label
        );
    }
}

fn list(values: &[f64], open: &str, close: &str) -> String {
    let items: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
    format!("{open}{}{close}", items.join(", "))
}

/// The arguments after the arrays, and the statement that computes them first when the
/// code has `parameters` (`setup` writes it from the file's parameters' values): the
/// array `par` (`par_arg` as the functions take it), else the values themselves.
fn params(
    case: &Case,
    par_arg: &str,
    setup: impl Fn(&str, usize) -> String,
) -> (String, Vec<String>) {
    let values: Vec<String> = case.params.iter().map(|v| format!("{v:?}")).collect();
    match case.setup {
        Some(k) => (setup(&values.join(", "), k), vec![par_arg.to_owned()]),
        None => (String::new(), values),
    }
}

fn with(arrays: &[String], params: &[String], out: Option<&str>) -> String {
    let mut args: Vec<String> = arrays.to_vec();
    args.extend(params.iter().cloned());
    args.extend(out.map(str::to_owned));
    args.join(", ")
}

/// The library's τ, M, G and C at the point agree with the 4×4 reference (M, G, τ, and C q̇,
/// which is all the reference gives of C), so the numbers the code is held to are right.
#[test]
fn the_programs_numbers_agree_with_the_4x4_reference() {
    for case in cases() {
        let n = case.mech.len();
        let r = reference::inverse_dynamics(&case.mech, &case.point);
        let e = &case.expected;
        let (tau, m, g, c) = (
            &e[..n],
            &e[n..n + n * n],
            &e[n + n * n..2 * n + n * n],
            &e[2 * n + n * n..],
        );
        let scale = 1.0
            + r.mass
                .iter()
                .flatten()
                .chain(&r.gravity)
                .fold(0.0f64, |m, x| m.max(x.abs()));
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-6 * scale,
                "{}: {what}: {a} vs the reference's {b}",
                case.label
            );
        };
        for i in 0..n {
            close(tau[i], r.torque[i], "τ");
            close(g[i], r.gravity[i], "G");
            let cq: f64 = (0..n).map(|j| c[i * n + j] * case.point.rates[j]).sum();
            close(cq, r.coriolis[i], "C q̇");
            for j in 0..n {
                close(m[i * n + j], r.mass[i][j], "M");
            }
        }
    }
}

#[test]
fn generated_dynamics_in_c_compile_without_warnings_and_return_the_librarys_numbers() {
    if !common::consumer(
        "gcc",
        "gcc and libc6-dev",
        "generated_dynamics_in_c_compile_without_warnings_and_return_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("c");
    for case in cases() {
        let n = case.mech.len();
        let (setup, p) = params(&case, "par", |v, k| {
            let args = if v.is_empty() {
                "par".to_owned()
            } else {
                format!("{v}, par")
            };
            format!("    double par[{k}];\n    parameters({args});\n")
        });
        let q = ["q".to_owned()];
        let qd = ["q".to_owned(), "qd".to_owned()];
        let all = ["q".to_owned(), "qd".to_owned(), "qdd".to_owned()];
        let friction = if case.mech.has_drive_train() {
            format!(
                "    double F[{n}];\n    friction({});\n    for (int i = 0; i < {n}; i++) printf(\"%.17g\\n\", F[i]);\n",
                with(&["qd".to_owned()], &p, Some("F"))
            )
        } else {
            String::new()
        };
        let main = format!(
            "{}\n#include <stdio.h>\nint main(void)\n{{\n    const double q[] = {};\n    const double qd[] = {};\n    const double qdd[] = {};\n    double tau[{n}], M[{nn}], G[{n}], C[{nn}];\n{setup}    inverse_dynamics({});\n    mass_matrix({});\n    gravity({});\n    coriolis({});\n    for (int i = 0; i < {n}; i++) printf(\"%.17g\\n\", tau[i]);\n    for (int i = 0; i < {nn}; i++) printf(\"%.17g\\n\", M[i]);\n    for (int i = 0; i < {n}; i++) printf(\"%.17g\\n\", G[i]);\n    for (int i = 0; i < {nn}; i++) printf(\"%.17g\\n\", C[i]);\n{friction}    return 0;\n}}\n",
            source(&case, Lang::C),
            list(&case.point.q, "{", "}"),
            list(&case.point.rates, "{", "}"),
            list(&case.point.accels, "{", "}"),
            with(&all, &p, Some("tau")),
            with(&q, &p, Some("M")),
            with(&q, &p, Some("G")),
            with(&qd, &p, Some("C")),
            nn = n * n,
        );
        let bin = compile_c(&d, &case.label, &main);
        compare(&case, &run(&mut Command::new(&bin), &case.label));
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generated_dynamics_in_python_run_under_w_error_and_return_the_librarys_numbers() {
    if !common::consumer(
        "python3",
        "python3",
        "generated_dynamics_in_python_run_under_w_error_and_return_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("python");
    for case in cases() {
        let module = format!("dyn_{}", case.label.replace('-', "_"));
        std::fs::write(d.join(format!("{module}.py")), source(&case, Lang::Python)).unwrap();
        let (setup, p) = params(&case, "par", |v, _| format!("par = m.parameters({v})\n"));
        let q = [list(&case.point.q, "[", "]")];
        let qd = [q[0].clone(), list(&case.point.rates, "[", "]")];
        let all = [
            qd[0].clone(),
            qd[1].clone(),
            list(&case.point.accels, "[", "]"),
        ];
        let friction = if case.mech.has_drive_train() {
            format!(", m.friction({})", with(&qd[1..], &p, None))
        } else {
            String::new()
        };
        let script = format!(
            "import {module} as m\n{setup}def flat(x):\n    for v in x:\n        if isinstance(v, list):\n            yield from v\n        else:\n            yield v\nfor part in (m.inverse_dynamics({}), m.mass_matrix({}), m.gravity({}), m.coriolis({}){friction}):\n    for x in flat(part):\n        print(repr(x))\n",
            with(&all, &p, None),
            with(&q, &p, None),
            with(&q, &p, None),
            with(&qd, &p, None),
        );
        let out = run(
            Command::new("python3")
                .current_dir(&d)
                .args(["-W", "error", "-c", &script]),
            &format!("python3 on {}", case.label),
        );
        compare(&case, &out);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generated_dynamics_in_rust_compile_with_deny_warnings_and_return_the_librarys_numbers() {
    let d = dir("rust");
    let cases = cases();
    let mut main = String::from("#![deny(warnings)]\n");
    let mut body = String::new();
    for (k, case) in cases.iter().enumerate() {
        let file = d.join(format!("m{k}.rs"));
        std::fs::write(&file, source(case, Lang::Rust)).unwrap();
        main += &format!(
            "mod m{k} {{ include!({:?}); }}\n",
            file.display().to_string()
        );
        let (setup, p) = params(case, "&par", |v, _| {
            format!("    let par = m{k}::parameters({v});\n")
        });
        let q = [list(&case.point.q, "&[", "]")];
        let qd = [q[0].clone(), list(&case.point.rates, "&[", "]")];
        let all = [
            qd[0].clone(),
            qd[1].clone(),
            list(&case.point.accels, "&[", "]"),
        ];
        body += &format!(
            "    println!(\"case {k}\");\n{setup}    for x in m{k}::inverse_dynamics({}) {{ println!(\"{{x:?}}\"); }}\n    for x in m{k}::mass_matrix({}).iter().flatten() {{ println!(\"{{x:?}}\"); }}\n    for x in m{k}::gravity({}) {{ println!(\"{{x:?}}\"); }}\n    for x in m{k}::coriolis({}).iter().flatten() {{ println!(\"{{x:?}}\"); }}\n",
            with(&all, &p, None),
            with(&q, &p, None),
            with(&q, &p, None),
            with(&qd, &p, None),
        );
        if case.mech.has_drive_train() {
            body += &format!(
                "    for x in m{k}::friction({}) {{ println!(\"{{x:?}}\"); }}\n",
                with(&qd[1..], &p, None)
            );
        }
    }
    main += &format!("fn main() {{\n{body}}}\n");
    let src = d.join("main.rs");
    std::fs::write(&src, main).unwrap();
    let bin = d.join("main");
    run(
        Command::new("rustc")
            .args(["--edition", "2021", "-D", "warnings", "-o"])
            .arg(&bin)
            .arg(&src),
        "rustc",
    );
    let printed = run(&mut Command::new(&bin), "the rust harness");
    let blocks: Vec<&str> = printed.split("case ").filter(|b| !b.is_empty()).collect();
    assert_eq!(blocks.len(), cases.len());
    for (case, block) in cases.iter().zip(blocks) {
        compare(case, block.split_once('\n').unwrap().1);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generated_dynamics_in_matlab_run_in_octave_and_return_the_librarys_numbers() {
    if !common::consumer(
        "octave",
        "octave",
        "generated_dynamics_in_matlab_run_in_octave_and_return_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("octave");
    let cases = cases();
    let mut script = String::new();
    for case in &cases {
        let class = format!("dyn_{}", case.label.replace('-', "_"));
        let code = source(case, Lang::Matlab).replacen(
            "classdef dynamics",
            &format!("classdef {class}"),
            1,
        );
        std::fs::write(d.join(format!("{class}.m")), code).unwrap();
        let (setup, p) = params(case, "par", |v, _| {
            format!("par = {class}.parameters({v}); ")
        });
        let q = [list(&case.point.q, "[", "]")];
        let qd = [q[0].clone(), list(&case.point.rates, "[", "]")];
        let all = [
            qd[0].clone(),
            qd[1].clone(),
            list(&case.point.accels, "[", "]"),
        ];
        // Matrices print row by row, as the other targets store them.
        let friction = if case.mech.has_drive_train() {
            format!(
                " F = {class}.friction({}); printf('%.17g\\n', F(:));",
                with(&qd[1..], &p, None)
            )
        } else {
            String::new()
        };
        script += &format!(
            "disp('case'); {setup}t = {class}.inverse_dynamics({}); M = {class}.mass_matrix({}); G = {class}.gravity({}); C = {class}.coriolis({}); printf('%.17g\\n', t(:), M'(:), G(:), C'(:));{friction}\n",
            with(&all, &p, None),
            with(&q, &p, None),
            with(&q, &p, None),
            with(&qd, &p, None),
        );
    }
    std::fs::write(d.join("run_all.m"), script).unwrap();
    let printed = run(
        Command::new("octave").current_dir(&d).args([
            "--no-gui",
            "--no-window-system",
            "--quiet",
            "--norc",
            "--no-history",
            "run_all.m",
        ]),
        "octave",
    );
    let blocks: Vec<&str> = printed
        .split("case")
        .filter(|b| !b.trim().is_empty())
        .collect();
    assert_eq!(blocks.len(), cases.len(), "{printed}");
    for (case, block) in cases.iter().zip(blocks) {
        compare(case, block);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// The header says what each function returns, what it costs, and which parameters it takes:
/// the PUMA with its drive train (a `friction` function, the rotor inertias in M) and without.
#[test]
fn the_dynamics_header_names_every_function_its_cost_and_the_parameters() {
    let path = common::root().join("mechanisms/puma560.toml");
    let driven = common::load_path(&path);
    let rigid = driven.without_drive_train();
    for (mech, tau, functions) in [
        (
            &rigid,
            "inverse_dynamics: tau = M(q) qdd + C(q, qd) qd + G(q), the generalized forces;",
            &[
                "void inverse_dynamics(",
                "void mass_matrix(",
                "void gravity(",
                "void coriolis(",
            ][..],
        ),
        (
            &driven,
            "inverse_dynamics: tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd), the generalized forces, the drive train included;",
            &[
                "void inverse_dynamics(",
                "void mass_matrix(",
                "void gravity(",
                "void coriolis(",
                "void friction(",
            ][..],
        ),
    ] {
        let code = codegen::generate_dynamics(mech, Lang::C, MAX_TERMS).unwrap();
        let p = programs(mech, MAX_TERMS).unwrap();
        let cost = p.inverse_dynamics.cost(mech.len());
        assert!(
            code.contains(&format!(
                "{tau} {} multiplications, {} additions.",
                cost.mul, cost.add
            )),
            "{code}"
        );
        for f in functions {
            assert!(code.contains(f), "{f} missing");
        }
        assert_eq!(
            code.contains("friction: F(qd) = Fv qd + Fs(qd), the drive train's friction"),
            mech.has_drive_train(),
            "{code}"
        );
    }
    let symbolic = common::load_str("[[link]]\nalpha = 90\n[[link]]\nalpha = 0\na = 1\n");
    // Symbolic inertial parameters: `parameters` computes the grouped ones once, and the
    // header counts it apart.
    let code = codegen::generate_dynamics(&symbolic, Lang::Python, MAX_TERMS).unwrap();
    let signature =
        codegen::dynamics_signature_of(&symbolic, &codegen::ALL_FUNCTIONS, MAX_TERMS).unwrap();
    let k = signature
        .setup
        .expect("symbolic inertial parameters are grouped once");
    assert!(
        code.contains(&format!(
            "# parameters: the {k} values fixed for a robot that the other functions read"
        )),
        "{code}"
    );
    let names: Vec<&str> = signature
        .parameters
        .iter()
        .map(|p| p.ident.as_str())
        .collect();
    assert!(names.contains(&"g") && names.contains(&"m2"), "{names:?}");
    assert!(
        code.contains(&format!(
            "# Parameters of parameters(): {}.",
            names.join(", ")
        )),
        "{code}"
    );
    assert!(
        code.contains(&format!("def parameters({}):", names.join(", ")))
            && code.contains("def gravity(q, par):")
            && code.contains("def inverse_dynamics(q, qd, qdd, par):"),
        "{code}"
    );
    // The grouped parameters go by Khalil's names, computed in parameters() and unpacked.
    let puma = cases()
        .into_iter()
        .find(|c| c.label == "puma560_symbolic")
        .unwrap();
    let c = codegen::generate_dynamics(&puma.mech, Lang::C, MAX_TERMS).unwrap();
    assert!(c.contains("are link 2's inertial parameters about its frame's origin"));
    let setup = &c[c.find("void parameters(").unwrap()..c.find("void inverse_dynamics(").unwrap()];
    for name in ["XX2", "XY2", "MX2", "MY2", "XX6", "MX6"] {
        assert!(
            setup.contains(&format!("    const double {name} = ")),
            "{name} in {setup}"
        );
    }
    assert!(c.contains("    const double XX2 = par["), "{c}");
    // The per-call cost in the header is the program's without its fixed lines.
    let p = programs(&symbolic, MAX_TERMS).unwrap();
    let cost = p.inverse_dynamics.cost(symbolic.len());
    assert!(p.inverse_dynamics.setup() > 0);
    assert!(
        code.contains(&format!(
            "the generalized forces; {} multiplications, {} additions.",
            cost.mul, cost.add
        )),
        "{code}"
    );
}

/// A symbol spelled like a function, an argument or an output of the generated code is a
/// parameter under another identifier, and every one of them reaches the code.
#[test]
fn symbols_named_like_the_generated_functions_become_distinct_parameters() {
    let case = cases()
        .into_iter()
        .find(|c| c.label == "reserved_names")
        .unwrap();
    let params = codegen::dynamics_parameters(&case.mech, MAX_TERMS).unwrap();
    assert!(case.setup.is_some(), "the symbolic case has parameters()");
    let mut symbols: Vec<&str> = params.iter().map(|p| p.symbol.as_str()).collect();
    symbols.sort_unstable();
    assert_eq!(
        symbols,
        [
            "C",
            "G",
            "M",
            "coriolis",
            "inverse_dynamics",
            "mass_matrix",
            "par",
            "parameters",
            "qdd",
            "tau"
        ]
    );
    for p in &params {
        assert_ne!(p.ident, p.symbol, "{} kept a reserved name", p.symbol);
    }
    let mut idents: Vec<&str> = params.iter().map(|p| p.ident.as_str()).collect();
    idents.sort_unstable();
    idents.dedup();
    assert_eq!(idents.len(), params.len());
}

/// The fenced block of `lang` that follows `heading` in README.
fn readme_block(readme: &str, heading: &str, lang: &str, nth: usize) -> String {
    let section = &readme[readme.find(heading).expect("README has the section")..];
    let fence = format!("```{lang}\n");
    let mut rest = section;
    for _ in 0..nth {
        rest = &rest[rest.find(&fence).unwrap() + fence.len()..];
    }
    let start = rest.find(&fence).unwrap() + fence.len();
    let end = rest[start..].find("```").unwrap();
    rest[start..start + end].to_owned()
}

/// README's walk-through from the PUMA 560's file to a compiled inverse_dynamics, run as
/// written: its commands, its C program against the generated file, its printed output.
#[test]
fn readmes_puma_560_walk_through_runs_as_written() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let heading = "### From the PUMA 560's file to its equations of motion";
    let d = dir("readme");
    let latex = common::consumer(
        "pdflatex",
        "texlive-latex-base",
        "readmes_puma_560_walk_through_runs_as_written (pdflatex)",
    );
    for line in readme_block(&readme, heading, "sh", 0).lines() {
        let command = line.split('#').next().unwrap().trim();
        let words: Vec<&str> = command.split_whitespace().collect();
        match words.first() {
            Some(&"dhomega") => {
                run(
                    Command::new(env!("CARGO_BIN_EXE_dhomega"))
                        .current_dir(&d)
                        .args(&words[1..]),
                    command,
                );
            }
            Some(&"pdflatex") if latex => {
                let out = Command::new("pdflatex")
                    .current_dir(&d)
                    .args(["-interaction=nonstopmode", "-halt-on-error"])
                    .args(&words[1..])
                    .output()
                    .unwrap();
                assert!(
                    out.status.success(),
                    "{command}: {}",
                    String::from_utf8_lossy(&out.stdout)
                );
            }
            Some(&"pdflatex") => {}
            other => panic!("README's walk-through runs {other:?}, which this test does not know"),
        }
    }
    assert!(d.join("puma560_dynamics.c").is_file());
    if !common::consumer(
        "gcc",
        "gcc and libc6-dev",
        "readmes_puma_560_walk_through_runs_as_written",
    ) {
        return;
    }
    std::fs::write(d.join("main.c"), readme_block(&readme, heading, "c", 0)).unwrap();
    let shown = readme_block(&readme, heading, "text", 0);
    let (prompt, printed) = shown.split_once('\n').unwrap();
    let build = prompt.strip_prefix("$ ").unwrap();
    let (compile, program) = build.split_once(" && ").unwrap();
    let words: Vec<&str> = compile.split_whitespace().collect();
    assert_eq!(words[0], "gcc");
    run(
        Command::new("gcc").current_dir(&d).args(&words[1..]),
        compile,
    );
    let out = run(
        Command::new(d.join(program.trim_start_matches("./"))).current_dir(&d),
        program,
    );
    assert_eq!(out, printed, "README's output of the walk-through");
    std::fs::remove_dir_all(&d).unwrap();
}

/// `--functions` writes only the functions asked for, in that order, and `velocity_terms`
/// (C q̇ in one run) returns the library's numbers, compiled by gcc.
#[test]
fn selected_dynamics_functions_alone_compile_and_return_the_librarys_numbers() {
    use dhomega::derive::rnea::{Function, program};
    let which = [Function::VelocityTerms, Function::InverseDynamics];
    let cases: Vec<Case> = cases()
        .into_iter()
        .filter(|c| c.label.starts_with("random") || c.label == "puma560")
        .collect();
    for case in &cases {
        let code = codegen::generate_dynamics_of(&case.mech, Lang::C, &which, MAX_TERMS).unwrap();
        assert!(
            code.find("void velocity_terms(").unwrap()
                < code.find("void inverse_dynamics(").unwrap()
        );
        assert!(!code.contains("void coriolis(") && !code.contains("void mass_matrix("));
    }
    if !common::consumer(
        "gcc",
        "gcc and libc6-dev",
        "selected_dynamics_functions_alone_compile_and_return_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("c-selected");
    for case in &cases {
        let n = case.mech.len();
        let code = codegen::generate_dynamics_of(&case.mech, Lang::C, &which, MAX_TERMS).unwrap();
        let signature = codegen::dynamics_signature_of(&case.mech, &which, MAX_TERMS).unwrap();
        let values: Vec<String> = signature
            .parameters
            .iter()
            .map(|p| format!("{:?}", case.point.symbol(&p.symbol)))
            .collect();
        let (setup, params) = match signature.setup {
            Some(k) => (
                format!(
                    "    double par[{k}];\n    parameters({}, par);\n",
                    values.join(", ")
                ),
                vec!["par".to_owned()],
            ),
            None => (String::new(), values),
        };
        let q = list(&case.point.q, "{", "}");
        let qd = list(&case.point.rates, "{", "}");
        let qdd = list(&case.point.accels, "{", "}");
        let main = format!(
            "{code}\n#include <stdio.h>\nint main(void)\n{{\n    const double q[] = {q};\n    const double qd[] = {qd};\n    const double qdd[] = {qdd};\n    double h[{n}], tau[{n}];\n{setup}    velocity_terms({});\n    inverse_dynamics({});\n    for (int i = 0; i < {n}; i++) printf(\"%.17g\\n\", h[i]);\n    for (int i = 0; i < {n}; i++) printf(\"%.17g\\n\", tau[i]);\n    return 0;\n}}\n",
            with(&["q".to_owned(), "qd".to_owned()], &params, Some("h")),
            with(
                &["q".to_owned(), "qd".to_owned(), "qdd".to_owned()],
                &params,
                Some("tau")
            ),
        );
        let bin = compile_c(&d, &case.label, &main);
        let value = |atom| case.point.atom(&case.mech, atom);
        let mut expected = program(&case.mech, Function::VelocityTerms, MAX_TERMS)
            .unwrap()
            .eval(value);
        expected.extend(
            program(&case.mech, Function::InverseDynamics, MAX_TERMS)
                .unwrap()
                .eval(value),
        );
        let printed = run(&mut Command::new(&bin), &case.label);
        let got: Vec<f64> = printed
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(got.len(), expected.len(), "{}", case.label);
        for (k, (a, b)) in got.iter().zip(&expected).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "{}: value {k}: {a} vs {b}",
                case.label
            );
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generated_dynamics_in_javascript_run_in_node_and_return_the_librarys_numbers() {
    if !common::consumer(
        "node",
        "nodejs",
        "generated_dynamics_in_javascript_run_in_node_and_return_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("javascript");
    for case in cases() {
        let file = format!("dyn_{}.js", case.label.replace('-', "_"));
        std::fs::write(d.join(&file), source(&case, Lang::JavaScript)).unwrap();
        let (setup, p) = params(&case, "par", |v, _| {
            format!("const par = m.parameters({v});\n")
        });
        let q = [list(&case.point.q, "[", "]")];
        let qd = [q[0].clone(), list(&case.point.rates, "[", "]")];
        let all = [
            qd[0].clone(),
            qd[1].clone(),
            list(&case.point.accels, "[", "]"),
        ];
        let friction = if case.mech.has_drive_train() {
            format!(", m.friction({})", with(&qd[1..], &p, None))
        } else {
            String::new()
        };
        let script = format!(
            "const m = require('./{file}');\n{setup}for (const part of [m.inverse_dynamics({}), m.mass_matrix({}), m.gravity({}), m.coriolis({}){friction}]) for (const x of part.flat()) console.log(String(x));\n",
            with(&all, &p, None),
            with(&q, &p, None),
            with(&q, &p, None),
            with(&qd, &p, None),
        );
        let out = run(
            Command::new("node")
                .current_dir(&d)
                .args(["--throw-deprecation", "-e", &script]),
            &format!("node on {}", case.label),
        );
        compare(&case, &out);
    }
    std::fs::remove_dir_all(&d).unwrap();
}
