//! Generated code is checked by its real consumers: gcc -Wall -Wextra -Werror, rustc -D warnings,
//! python3 -W error and GNU Octave compile and run it, and at random inputs it returns the
//! library's own numbers to 1e-12. `.ci/run` installs gcc and octave when missing.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::Rng;
use dhomega::codegen::{self, Form, Lang};
use dhomega::derive::{self, DEFAULT_MAX_TERMS};
use dhomega::mechanism::Mechanism;
use dhomega::numeric::Point;

struct Case {
    label: String,
    mech: Mechanism,
    form: Form,
    links: std::ops::RangeInclusive<usize>,
    point: Point,
    /// Values of the function's extra parameters, in order.
    params: Vec<f64>,
    expected: Vec<f64>,
}

fn cases() -> Vec<Case> {
    let mut mechs: Vec<(String, Mechanism)> = common::shipped()
        .iter()
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                common::load_path(p),
            )
        })
        .collect();
    mechs.push((
        "odd".into(),
        common::load_str(
            "[[link]]\nalpha = 30\ntheta = 90\n[[link]]\nalpha = \"alpha2\"\ntheta = \"-pi/2\"\n[[link]]\njoint = \"prismatic\"\ntheta = \"phi\"\nalpha = \"beta\"\n[[link]]\nalpha = \"q\"\ntheta = \"off4\"\n[[link]]\njoint = \"prismatic\"\ntheta = 20\nalpha = -45\n",
        ),
    ));
    mechs.push((
        "modified-odd".into(),
        common::load_str(
            "convention = \"modified\"\n[[link]]\nalpha = \"gamma\"\n[[link]]\nalpha = 90\ntheta = 0.3\n[[link]]\njoint = \"prismatic\"\ntheta = 0\nalpha = -90\n[[link]]\nalpha = 10\n",
        ),
    ));
    // Components of more than 64 terms, which the code accumulates over several statements.
    mechs.push((
        "symbolic-chain-7".into(),
        common::load_str(&dhomega::command::chain_toml(7, None)),
    ));
    let mut rng = Rng(1955);
    mechs.extend(adversarial(&mut rng));
    let mut out = Vec::new();
    for (name, mech) in mechs {
        for form in [Form::Closed, Form::Nested] {
            let n = mech.len();
            let links = if name == "puma560" && form == Form::Nested {
                2..=5
            } else {
                1..=n
            };
            let point = common::random_point(&mech, &mut rng);
            let params: Vec<f64> = codegen::parameters(&mech, form, links.clone())
                .unwrap()
                .iter()
                .map(|p| point.symbols[&p.symbol])
                .collect();
            let omegas = derive::omegas(&mech, n, DEFAULT_MAX_TERMS).unwrap();
            let expected = links
                .clone()
                .flat_map(|i| {
                    omegas[i - 1]
                        .iter()
                        .map(|p| p.eval(|a| point.atom(&mech, a)))
                        .collect::<Vec<_>>()
                })
                .collect();
            out.push(Case {
                label: format!(
                    "{name}-{}",
                    if form == Form::Closed {
                        "closed"
                    } else {
                        "nested"
                    }
                ),
                mech: mech.clone(),
                form,
                links,
                point,
                params,
                expected,
            });
        }
    }
    out
}

/// Symbol names chosen to collide: with the generated locals (`s1`, `c_a2`, `x1`, `u2`), with
/// each other once mangled (`q` and `q_2`, `_x` and `p_x`), with the unnamed inertia parameters
/// (`Ixx1`), and with keywords and built-ins of the five languages; and one of 64 characters.
const ADVERSARIAL: &[&str] = &[
    "q",
    "q_2",
    "q_sym",
    "s_q",
    "s_q_2",
    "qd",
    "s1",
    "c1",
    "sa1",
    "ca2",
    "s_a1",
    "x1",
    "y2",
    "z1",
    "v1",
    "v2",
    "u1",
    "p1",
    "_x",
    "p_x",
    "_",
    "__x",
    "Ixx1",
    "out",
    "w",
    "t",
    "math",
    "sin",
    "cos",
    "M_PI",
    "end",
    "fn",
    "None",
    "self",
    "Self",
    "i",
    "j",
    "e",
    "omega",
    "zeros",
    "double",
    "return",
    "lambda",
    "function",
    "let",
    "f64",
    "printf",
    "Math",
    "module",
    "var",
    "const",
    "new",
    "this",
    "arguments",
    "undefined",
    "a123456789b123456789c123456789d123456789e123456789f123456789g123",
];

/// Seeded random mechanisms whose every symbol comes from [`ADVERSARIAL`].
fn adversarial(rng: &mut Rng) -> Vec<(String, Mechanism)> {
    let pick = |rng: &mut Rng| ADVERSARIAL[rng.below(ADVERSARIAL.len() as u64) as usize];
    (0..12)
        .map(|m| {
            // A name that would end a C comment, open a MATLAB block comment, a Python string
            // or a Rust block comment, were it not escaped.
            let mut text = String::from("name = 'x */ int evil; /* %{ \"\"\" /* // \\\\ end'\n");
            let n = 2 + rng.below(4) as usize;
            for _ in 0..n {
                text += "[[link]]\n";
                let prismatic = rng.below(4) == 0;
                if prismatic {
                    text += "joint = \"prismatic\"\n";
                }
                match rng.below(3) {
                    0 => text += &format!("alpha = \"{}\"\n", pick(rng)),
                    1 => text += "alpha = 30\n",
                    _ => text += "alpha = -90\n",
                }
                if prismatic || rng.below(2) == 0 {
                    text += &format!("theta = \"{}\"\n", pick(rng));
                }
            }
            (format!("adversarial{m}"), common::load_str(&text))
        })
        .collect()
}

fn dir(lang: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dhomega-codegen-{lang}-{}", std::process::id()));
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

fn compare(case: &Case, printed: &str) {
    let values: Vec<f64> = printed
        .split_whitespace()
        .map(|v| {
            v.parse()
                .unwrap_or_else(|_| panic!("{}: not a number {v:?}", case.label))
        })
        .collect();
    assert_eq!(
        values.len(),
        case.expected.len(),
        "{}: {printed}",
        case.label
    );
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

fn source(case: &Case, lang: Lang) -> String {
    codegen::generate(
        &case.mech,
        lang,
        case.form,
        case.links.clone(),
        DEFAULT_MAX_TERMS,
    )
    .unwrap()
}

#[test]
fn long_sums_are_accumulated_over_statements_of_at_most_64_terms() {
    let mech = common::load_str(&dhomega::command::chain_toml(7, None));
    for lang in Lang::ALL {
        let code = codegen::generate(&mech, lang, Form::Closed, 7..=7, DEFAULT_MAX_TERMS).unwrap();
        let accumulated = match lang {
            Lang::Matlab => code.contains(" = w7_x + "),
            _ => code.contains(" += "),
        };
        assert!(accumulated, "{lang:?} does not accumulate:\n{code}");
        for line in code.lines() {
            let terms = line.matches(" + ").count() + line.matches(" - ").count() + 1;
            assert!(terms <= 64 + 1, "{lang:?}: a statement of {terms} terms");
        }
    }
    let energy = codegen::generate_energy(&mech, Lang::Python, DEFAULT_MAX_TERMS).unwrap();
    assert!(energy.contains("    total += "), "{energy}");
}

#[test]
fn generated_c_compiles_without_warnings_and_returns_the_librarys_numbers() {
    if !common::consumer(
        "gcc",
        "gcc and libc6-dev",
        "generated_c_compiles_without_warnings_and_returns_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("c");
    for case in cases() {
        let code = source(&case, Lang::C);
        let k = case.expected.len();
        let mut args = vec!["q".to_owned(), "qd".to_owned()];
        args.extend(case.params.iter().map(|v| format!("{v:?}")));
        args.push("out".to_owned());
        let main = format!(
            "{code}\n#include <stdio.h>\nint main(void)\n{{\n    const double q[] = {};\n    const double qd[] = {};\n    double out[{k}];\n    omega({});\n    for (int i = 0; i < {k}; i++) printf(\"%.17g\\n\", out[i]);\n    return 0;\n}}\n",
            list(&case.point.q, "{", "}"),
            list(&case.point.rates, "{", "}"),
            args.join(", ")
        );
        let src = d.join(format!("{}.c", case.label));
        let bin = d.join(&case.label);
        std::fs::write(&src, main).unwrap();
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
            &format!("gcc on {}", case.label),
        );
        compare(&case, &run(&mut Command::new(&bin), &case.label));
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generated_python_runs_under_w_error_and_returns_the_librarys_numbers() {
    if !common::consumer(
        "python3",
        "python3",
        "generated_python_runs_under_w_error_and_returns_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("python");
    for case in cases() {
        let module = format!("omega_{}", case.label.replace('-', "_"));
        std::fs::write(d.join(format!("{module}.py")), source(&case, Lang::Python)).unwrap();
        let mut args = vec![
            list(&case.point.q, "[", "]"),
            list(&case.point.rates, "[", "]"),
        ];
        args.extend(case.params.iter().map(|v| format!("{v:?}")));
        let script = format!(
            "import {module}\nfor w in {module}.omega({}):\n    for x in w:\n        print(repr(x))\n",
            args.join(", ")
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
fn generated_rust_compiles_with_deny_warnings_and_returns_the_librarys_numbers() {
    let d = dir("rust");
    let cases = cases();
    let mut main = String::from("#![deny(warnings)]\n");
    let mut body = String::new();
    for (n, case) in cases.iter().enumerate() {
        let file = d.join(format!("m{n}.rs"));
        std::fs::write(&file, source(case, Lang::Rust)).unwrap();
        main += &format!(
            "mod m{n} {{ include!({:?}); }}\n",
            file.display().to_string()
        );
        let mut args = vec![
            list(&case.point.q, "&[", "]"),
            list(&case.point.rates, "&[", "]"),
        ];
        args.extend(case.params.iter().map(|v| format!("{v:?}")));
        body += &format!(
            "    println!(\"case {n}\");\n    for w in m{n}::omega({}) {{ for x in w {{ println!(\"{{x:?}}\"); }} }}\n",
            args.join(", ")
        );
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

fn octave_name(case: &Case) -> String {
    format!("omega_{}", case.label.replace('-', "_"))
}

#[test]
fn generated_matlab_runs_in_octave_and_returns_the_librarys_numbers() {
    if !common::consumer(
        "octave",
        "octave",
        "generated_matlab_runs_in_octave_and_returns_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("octave");
    let cases = cases();
    let mut script = String::new();
    for case in &cases {
        let name = octave_name(case);
        let code = source(case, Lang::Matlab).replacen(
            "function w = omega(",
            &format!("function w = {name}("),
            1,
        );
        std::fs::write(d.join(format!("{name}.m")), code).unwrap();
        let mut args = vec![
            list(&case.point.q, "[", "]"),
            list(&case.point.rates, "[", "]"),
        ];
        args.extend(case.params.iter().map(|v| format!("{v:?}")));
        script += &format!(
            "disp('case'); w = {name}({}); printf('%.17g\\n', w(:));\n",
            args.join(", ")
        );
    }
    let script_path: &Path = &d.join("run_all.m");
    std::fs::write(script_path, script).unwrap();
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

#[test]
fn the_header_names_the_mechanism_version_and_counts() {
    let mech = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let code = codegen::generate(&mech, Lang::C, Form::Nested, 1..=6, DEFAULT_MAX_TERMS).unwrap();
    assert!(code.contains("of PUMA 560 (Corke), links 1..6"), "{code}");
    assert!(
        code.contains(&format!("dhomega {}", env!("CARGO_PKG_VERSION"))),
        "{code}"
    );
    // The nested form's own operation counts, plus nothing: offsets are zero here.
    assert!(
        code.contains(" * Operations: 18 multiplications, 12 additions, 10 sin/cos calls."),
        "{code}"
    );
    // No operation on a structural zero, and no multiplication by ±1.
    assert!(
        !code.contains("*1.0") && !code.contains("0.0*") && !code.contains("+ 0.0"),
        "{code}"
    );
}

#[test]
fn generated_energy_compiles_and_returns_the_librarys_number() {
    if !common::consumer(
        "gcc",
        "gcc and libc6-dev",
        "generated_energy_compiles_and_returns_the_librarys_number",
    ) {
        return;
    }
    if !common::consumer(
        "python3",
        "python3",
        "generated_energy_compiles_and_returns_the_librarys_number",
    ) {
        return;
    }
    let d = dir("energy");
    let mut rng = Rng(77);
    let mut mechs: Vec<(String, Mechanism)> = ["stepniewski-2001-fig1", "puma560", "scara"]
        .iter()
        .map(|name| {
            let path = common::root().join(format!("mechanisms/{name}.toml"));
            ((*name).to_owned(), common::load_path(&path))
        })
        .collect();
    // Inertia symbols next to the unnamed components' parameters (Ixx_2 beside Ixx2), the
    // trig locals (s_1 beside s1), and an angle symbol of the same name (Ixx_1 is both); the
    // exact spellings Ixx2 and s1 are refused by the loader (tests/errors).
    // An energy of more than 64 terms, accumulated over several statements.
    mechs.push((
        "symbolic-chain-4".into(),
        common::load_str(&dhomega::command::chain_toml(4, None)),
    ));
    mechs.push((
        "adversarial".into(),
        common::load_str(
            "[[link]]\nalpha = \"Ixx_1\"\n[link.inertia]\nixx = \"Ixx_2\"\niyy = \"s_1\"\nizz = \"Ixx_1\"\n[[link]]\nalpha = 90\ntheta = \"q\"\n[[link]]\nalpha = \"_x\"\n",
        ),
    ));
    for (name, mech) in &mechs {
        let (name, mech) = (name.as_str(), mech);
        let mut point = common::random_point(mech, &mut rng);
        let omegas = derive::omegas(mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
        let energy = derive::rotational_energy(mech, &omegas, usize::MAX).unwrap();
        let c_code = codegen::generate_energy(mech, Lang::C, DEFAULT_MAX_TERMS).unwrap();
        let params = codegen::energy_parameters(mech, DEFAULT_MAX_TERMS).unwrap();
        let values: Vec<f64> = params.iter().map(|_| rng.uniform(0.1, 2.0)).collect();
        for (p, v) in params.iter().zip(&values) {
            point.symbols.insert(p.symbol.clone(), *v);
        }
        let expected = energy.eval(|a| point.atom(mech, a));
        let args: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
        // C
        let mut call = vec!["q".to_owned(), "qd".to_owned()];
        call.extend(args.iter().cloned());
        let main = format!(
            "{c_code}\n#include <stdio.h>\nint main(void)\n{{\n    const double q[] = {};\n    const double qd[] = {};\n    printf(\"%.17g\\n\", energy({}));\n    return 0;\n}}\n",
            list(&point.q, "{", "}"),
            list(&point.rates, "{", "}"),
            call.join(", ")
        );
        let src = d.join(format!("{name}.c"));
        let bin = d.join(name);
        std::fs::write(&src, main).unwrap();
        run(
            Command::new("gcc")
                .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o"])
                .arg(&bin)
                .arg(&src)
                .arg("-lm"),
            "gcc on energy",
        );
        let c_value: f64 = run(&mut Command::new(&bin), name).trim().parse().unwrap();
        // Python
        let module = format!("energy_{}", name.replace('-', "_"));
        std::fs::write(
            d.join(format!("{module}.py")),
            codegen::generate_energy(mech, Lang::Python, DEFAULT_MAX_TERMS).unwrap(),
        )
        .unwrap();
        let mut py_args = vec![list(&point.q, "[", "]"), list(&point.rates, "[", "]")];
        py_args.extend(args.iter().cloned());
        let script = format!(
            "import {module}\nprint(repr({module}.energy({})))\n",
            py_args.join(", ")
        );
        let py_value: f64 = run(
            Command::new("python3")
                .current_dir(&d)
                .args(["-W", "error", "-c", &script]),
            "python3 on energy",
        )
        .trim()
        .parse()
        .unwrap();
        for (what, v) in [("C", c_value), ("Python", py_value)] {
            assert!(
                (v - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                "{name} {what}: {v} vs {expected}"
            );
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generated_javascript_runs_in_node_and_returns_the_librarys_numbers() {
    if !common::consumer(
        "node",
        "nodejs",
        "generated_javascript_runs_in_node_and_returns_the_librarys_numbers",
    ) {
        return;
    }
    let d = dir("javascript");
    for case in cases() {
        let file = format!("omega_{}.js", case.label.replace('-', "_"));
        std::fs::write(d.join(&file), source(&case, Lang::JavaScript)).unwrap();
        let mut args = vec![
            list(&case.point.q, "[", "]"),
            list(&case.point.rates, "[", "]"),
        ];
        args.extend(case.params.iter().map(|v| format!("{v:?}")));
        let script = format!(
            "const m = require('./{file}');\nfor (const w of m.omega({})) for (const x of w) console.log(String(x));\n",
            args.join(", ")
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
