//! `--format ascii` is one syntax that SymPy and Octave read as written (issue 14): every
//! document of every shipped mechanism is pure ASCII, and the ω and dynamics lines, parsed by
//! SymPy's `sympify` and evaluated by GNU Octave, give `dhomega eval`'s numbers.

mod common;

use std::collections::BTreeMap;
use std::io::Write;
use std::process::{Command, Stdio};

use dhomega::mechanism::{AngleUnit, AngleValue, Mechanism};

fn dhomega(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(args)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "dhomega {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn names() -> Vec<String> {
    common::shipped()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn every_ascii_document_of_every_shipped_mechanism_is_pure_ascii() {
    let modes: &[&[&str]] = &[
        &[],
        &["--form", "nested"],
        &["--no-compact"],
        &["--frame", "base"],
        &["--acceleration"],
        &["--energy"],
        &["--jacobian"],
        &["--jacobian", "--frame", "base"],
        &["--position"],
        &["--velocity"],
        &["--velocity", "--frame", "base"],
        &["--dynamics"],
        &["--regressor"],
    ];
    for name in names() {
        for mode in modes {
            let mut args = vec!["derive", name.as_str(), "--format", "ascii"];
            args.extend_from_slice(mode);
            let text = dhomega(&args);
            if let Some((n, line)) = text.lines().enumerate().find(|(_, l)| !l.is_ascii()) {
                panic!("dhomega {args:?}: line {} is not ASCII: {line}", n + 1);
            }
        }
    }
}

/// The values of one configuration: joint variables and symbols in the file's unit (what
/// `eval` reads) and in radians (what the ASCII formulas mean).
struct Values {
    theta: Vec<f64>,
    rate: Vec<f64>,
    accel: Vec<f64>,
    /// `--set` arguments.
    set: Vec<String>,
    /// Every name a formula may read, in SI units and radians.
    names: BTreeMap<String, f64>,
}

fn values(mech: &Mechanism) -> Values {
    let n = mech.len();
    let degrees = mech.angle_unit() == AngleUnit::Degree;
    let to_rad = |x: f64| if degrees { x.to_radians() } else { x };
    let angle = |k: usize| {
        if degrees {
            10.0 * k as f64 + 5.0
        } else {
            0.1 * k as f64 + 0.05
        }
    };
    let theta: Vec<f64> = (1..=n).map(angle).collect();
    let rate: Vec<f64> = (1..=n).map(|j| 0.3 * j as f64 - 1.0).collect();
    let accel: Vec<f64> = (1..=n).map(|j| 0.2 * j as f64 - 0.5).collect();
    let mut names = BTreeMap::new();
    for j in 1..=n {
        names.insert(format!("theta{j}"), to_rad(theta[j - 1]));
        names.insert(format!("dtheta{j}"), rate[j - 1]);
        names.insert(format!("ddtheta{j}"), accel[j - 1]);
    }
    let mut set = Vec::new();
    let mut k = 0;
    for link in mech.links() {
        for v in [&link.alpha.value, &link.theta.value] {
            if let AngleValue::Symbol(s) = v
                && !names.contains_key(s.as_str())
            {
                k += 1;
                let x = angle(k + 3);
                set.push(format!("{s}={x}"));
                names.insert(s.clone(), to_rad(x));
            }
        }
    }
    for s in mech.quantity_symbol_names() {
        k += 1;
        let x = 0.1 + 0.05 * k as f64;
        set.push(format!("{s}={x}"));
        names.insert(s, x);
    }
    Values {
        theta,
        rate,
        accel,
        set,
        names,
    }
}

fn list(xs: &[f64]) -> String {
    xs.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// `name = expression` lines of an ASCII document whose name matches `wanted`.
fn equations(text: &str, wanted: impl Fn(&str) -> bool) -> Vec<(String, String)> {
    text.lines()
        .filter_map(|l| l.split_once(" = "))
        .filter(|(name, _)| wanted(name))
        .map(|(n, e)| (n.to_owned(), e.to_owned()))
        .collect()
}

/// Each expression's numbers, read by SymPy (`sympify`, every name a plain symbol).
fn sympy(
    equations: &[(String, String)],
    names: &BTreeMap<String, f64>,
) -> BTreeMap<String, Vec<f64>> {
    let script = r#"
import json, sys
import sympy
job = json.load(sys.stdin)
symbols = {name: sympy.Symbol(name) for name in job["names"]}
values = {symbols[name]: value for name, value in job["names"].items()}
out = {}
def terms(text):
    """The top-level terms of a long sum, signs kept: Python's parser nests a long sum too
    deeply, so each term is read on its own."""
    depth, start, out = 0, 0, []
    for k, ch in enumerate(text):
        depth += ch in "(["
        depth -= ch in ")]"
        if depth == 0 and k > start and text[k - 1 : k + 2] in (" + ", " - "):
            out.append(text[start : k - 1])
            start = k
    out.append(text[start:])
    return out

def read(text):
    if len(text) < 2000:
        return sympy.sympify(text, locals=symbols)
    return sum(sympy.sympify(t, locals=symbols) for t in terms(text))

def items(text):
    """A vector's components, or the one scalar."""
    if not text.startswith("["):
        return [text]
    depth, start, out = 0, 1, []
    for k, ch in enumerate(text):
        depth += ch in "(["
        depth -= ch in ")]"
        if depth == 1 and ch == ",":
            out.append(text[start:k].strip())
            start = k + 1
    out.append(text[start:-1].strip())
    return out

for name, text in job["equations"]:
    out[name] = [float(read(x).subs(values)) for x in items(text)]
print(json.dumps(out))
"#;
    let job = serde_json::json!({ "names": names, "equations": equations });
    let mut child = Command::new("python3")
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(job.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "sympy: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Each expression's numbers, evaluated by GNU Octave: the lines are the script.
fn octave(
    equations: &[(String, String)],
    names: &BTreeMap<String, f64>,
) -> BTreeMap<String, Vec<f64>> {
    let dir = std::env::temp_dir().join(format!("dhomega-ascii-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut script = String::new();
    for (name, value) in names {
        script += &format!("{name} = {value:e};\n");
    }
    for (name, expr) in equations {
        script += &format!(
            "{name} = {expr};\nprintf('%s', '{name}'); printf(' %.17g', {name}); printf('\\n');\n"
        );
    }
    let path = dir.join("ascii_check.m");
    std::fs::write(&path, script).unwrap();
    let out = Command::new("octave")
        .args(["--no-gui", "--quiet", "--no-window-system", "ascii_check.m"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        out.status.success(),
        "octave: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let mut words = l.split_whitespace();
            let name = words.next()?.to_owned();
            Some((name, words.map(|w| w.parse().unwrap()).collect()))
        })
        .collect()
}

fn close(got: f64, want: f64, scale: f64) -> bool {
    (got - want).abs() <= 1e-12 * (1.0 + scale)
}

/// What `eval` says, keyed like the ASCII lines.
fn expected(name: &str, v: &Values, dynamics: bool) -> BTreeMap<String, Vec<f64>> {
    let (theta, rate, accel) = (list(&v.theta), list(&v.rate), list(&v.accel));
    let mut args = vec![
        "eval", name, "--theta", &theta, "--rate", &rate, "--format", "json",
    ];
    if dynamics {
        args.extend(["--dynamics", "--accel", &accel]);
    }
    for s in &v.set {
        args.extend(["--set", s]);
    }
    let doc: serde_json::Value = serde_json::from_str(&dhomega(&args)).unwrap();
    let numbers = |x: &serde_json::Value| -> Vec<f64> {
        match x.as_array() {
            Some(a) => a.iter().map(|y| y.as_f64().unwrap()).collect(),
            None => vec![x.as_f64().unwrap()],
        }
    };
    let mut out = BTreeMap::new();
    if dynamics {
        for (j, t) in doc["tau"].as_array().unwrap().iter().enumerate() {
            out.insert(format!("tau{}", j + 1), numbers(t));
        }
        for (j, g) in doc["gravity"].as_array().unwrap().iter().enumerate() {
            out.insert(format!("G{}", j + 1), numbers(g));
        }
        for (j, row) in doc["mass_matrix"].as_array().unwrap().iter().enumerate() {
            for (k, m) in row.as_array().unwrap().iter().enumerate() {
                out.insert(format!("M{}_{}", j + 1, k + 1), numbers(m));
            }
        }
    } else {
        for (i, w) in doc["omega"].as_array().unwrap().iter().enumerate() {
            out.insert(format!("omega_{}", i + 1), numbers(w));
        }
    }
    out
}

fn check(
    reader: &str,
    name: &str,
    eqs: &[(String, String)],
    got: &BTreeMap<String, Vec<f64>>,
    want: &BTreeMap<String, Vec<f64>>,
) {
    assert_eq!(got.len(), eqs.len(), "{reader} read every line of {name}");
    for (key, g) in got {
        let w = &want[key];
        let scale = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert_eq!(g.len(), w.len(), "{reader}: {name} {key}");
        for (a, b) in g.iter().zip(w) {
            assert!(
                close(*a, *b, scale),
                "{reader}: {name} {key}: {g:?} against eval's {w:?}"
            );
        }
    }
}

#[test]
fn sympy_and_octave_read_the_ascii_omega_and_dynamics_as_written_and_agree_with_eval() {
    let with_sympy = common::consumer("python3", "python3", "ascii read by SymPy")
        && common::python_module("sympy", "ascii read by SymPy");
    let with_octave = common::consumer("octave", "octave", "ascii read by Octave");
    if !with_sympy && !with_octave {
        return;
    }
    let mut lines = 0;
    for name in names() {
        let mech = common::load_path(
            &common::root()
                .join("mechanisms")
                .join(format!("{name}.toml")),
        );
        let v = values(&mech);
        let mut jobs = vec![(false, dhomega(&["derive", &name, "--format", "ascii"]))];
        // The arm whose every inertial parameter is a number (the Panda's are too, but its
        // M and τ run to megabytes that SymPy reads slowly).
        if name == "puma560" {
            jobs.push((
                true,
                dhomega(&["derive", &name, "--format", "ascii", "--dynamics"]),
            ));
        }
        for (dynamics, text) in jobs {
            let eqs = equations(&text, |n| {
                if dynamics {
                    n.starts_with("tau") || n.starts_with('G') || n.starts_with('M')
                } else {
                    n.starts_with("omega_")
                }
            });
            assert!(!eqs.is_empty(), "{name}: no equations in\n{text}");
            lines += eqs.len();
            let want = expected(&name, &v, dynamics);
            if with_sympy {
                check("sympy", &name, &eqs, &sympy(&eqs, &v.names), &want);
            }
            if with_octave {
                check("octave", &name, &eqs, &octave(&eqs, &v.names), &want);
            }
        }
    }
    assert!(lines > 80, "only {lines} lines were read");
}
