//! Helpers shared by the integration tests: a seeded generator, shipped mechanisms, golden files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use dhomega::algebra::{Angle, Atom, Axis, InertiaComponent, Poly, Rational, Trig, expand_trig};
use dhomega::mechanism::{self, Mechanism};
use dhomega::numeric::Point;
use serde_json::Value;

pub use dhomega::numeric::Rng;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every shipped mechanism file, sorted by name.
pub fn shipped() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("mechanisms"))
        .expect("mechanisms/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "the shipped mechanisms are missing");
    files
}

/// Every shipped mechanism, loaded, by its file's stem.
pub fn shipped_loaded() -> Vec<(String, Mechanism)> {
    shipped()
        .iter()
        .map(|path| {
            let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
            (stem, load_path(path))
        })
        .collect()
}

pub fn load_path(path: &Path) -> Mechanism {
    let bytes = std::fs::read(path).expect("readable mechanism");
    mechanism::load(&bytes)
        .unwrap_or_else(|e| panic!("{}", e.render(&path.display().to_string(), &bytes)))
}

pub fn load_str(text: &str) -> Mechanism {
    mechanism::load(text.as_bytes())
        .unwrap_or_else(|e| panic!("{}", e.render("<test>", text.as_bytes())))
}

pub fn random_point(mech: &Mechanism, rng: &mut Rng) -> Point {
    dhomega::numeric::random_point(mech, rng)
}

/// Compares `actual` with the golden file, or rewrites it when DHOMEGA_BLESS=1.
pub fn golden(path: &Path, actual: &str) {
    if std::env::var_os("DHOMEGA_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().expect("golden files live in a folder"))
            .expect("mkdir");
        std::fs::write(path, actual).expect("write golden file");
        return;
    }
    let expected = std::fs::read_to_string(path).unwrap_or_else(|_| {
        panic!(
            "missing golden file {}; run DHOMEGA_BLESS=1 cargo test and review the diff",
            path.display()
        )
    });
    pretty_assertions::assert_eq!(expected, actual, "{} differs", path.display());
}

/// A random spatial mechanism file: both conventions, both units, revolute and
/// prismatic joints, special, numeric and symbolic twists, offsets, symbolic lengths.
pub fn random_file(rng: &mut Rng) -> String {
    let n = 1 + rng.below(8);
    let mut text = String::new();
    let convention = if rng.below(2) == 0 {
        "standard"
    } else {
        "modified"
    };
    let radian = rng.below(2) == 0;
    text += &format!("convention = \"{convention}\"\n");
    if radian {
        text += "angle_unit = \"radian\"\n";
    }
    let number = |rng: &mut Rng| {
        let deg = rng.uniform(-179.0, 179.0);
        if radian {
            format!("{}", deg.to_radians())
        } else {
            format!("{deg}")
        }
    };
    for j in 1..=n {
        text += "[[link]]\n";
        let prismatic = rng.below(4) == 0;
        if prismatic {
            text += "joint = \"prismatic\"\n";
        }
        let alpha = match rng.below(8) {
            0..=3 => format!("\"{}deg\"", 90 * (rng.below(7) as i64 - 3)),
            4 => number(rng),
            5 => format!("\"alpha{j}\""),
            6 => "\"beta\"".to_owned(),
            _ => "\"-pi/2\"".to_owned(),
        };
        text += &format!("alpha = {alpha}\n");
        let theta = match rng.below(5) {
            0 => None,
            1 => Some(format!("\"{}deg\"", 90 * (rng.below(5) as i64 - 2))),
            2 => Some(number(rng)),
            3 if prismatic => Some(format!("\"theta{j}\"")),
            3 => Some(format!("\"off{j}\"")),
            _ => Some("\"gamma\"".to_owned()),
        };
        match (theta, prismatic) {
            (Some(t), _) => text += &format!("theta = {t}\n"),
            (None, true) => text += "theta = 0\n",
            (None, false) => {}
        }
        text += &format!("a = {}\n", rng.uniform(-1.0, 1.0));
        if rng.below(2) == 0 {
            text += &format!("d = \"L{j}\"\n");
        } else {
            text += &format!("d = {}\n", rng.uniform(-1.0, 1.0));
        }
    }
    text
}

/// Whether an outside consumer of dhomega's output (pdflatex, gcc, python3, octave) is on the
/// PATH for the check `check`. A missing one is not a silent pass: the check says so on the
/// real standard error (past the test harness's capture), and with DHOMEGA_REQUIRE_CONSUMERS=1
/// (as `.ci/run` sets) it fails instead.
pub fn consumer(program: &str, package: &str, check: &str) -> bool {
    // Most programs answer --version; poppler's (pdftoppm) only -v.
    let found = ["--version", "-v"].iter().any(|flag| {
        std::process::Command::new(program)
            .arg(flag)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    });
    present(
        found,
        check,
        &format!("`{program}` is not on the PATH"),
        &format!("install {package}"),
    )
}

/// Whether the TeX installation has `file` (e.g. `tikz.sty`) for the check `check`; missing,
/// it says so as [`consumer`] does.
pub fn tex_file(file: &str, package: &str, check: &str) -> bool {
    let found = std::process::Command::new("kpsewhich")
        .arg(file)
        .output()
        .is_ok_and(|o| o.status.success() && !o.stdout.is_empty());
    present(
        found,
        check,
        &format!("the TeX installation has no {file}"),
        &format!("install {package}"),
    )
}

/// Whether python3 can import `module`, which the PyPI package `package` installs, for the
/// check `check`; missing, it says so as [`consumer`] does.
pub fn python_package(module: &str, package: &str, check: &str) -> bool {
    let found = std::process::Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    present(
        found,
        check,
        &format!("python3 cannot import {module}"),
        &format!("python3 -m pip install {package}"),
    )
}

/// Whether python3 can import `module` for the check `check`; missing, it says so as
/// [`consumer`] does (and fails under DHOMEGA_REQUIRE_CONSUMERS=1).
pub fn python_module(module: &str, check: &str) -> bool {
    python_package(module, module, check)
}

/// A consumer that is `found`, or the loud skip (or, under DHOMEGA_REQUIRE_CONSUMERS=1, the
/// failure) that says `why` and how to `install` it.
pub fn present(found: bool, check: &str, why: &str, install: &str) -> bool {
    use std::io::Write;
    if found {
        return true;
    }
    if std::env::var_os("DHOMEGA_REQUIRE_CONSUMERS").is_some_and(|v| v == "1") {
        panic!(
            "{check}: {why} and DHOMEGA_REQUIRE_CONSUMERS=1 requires it ({install}, as .ci/run does)"
        );
    }
    let _ = writeln!(
        std::io::stderr().lock(),
        "\n*** NOT RUN: {check}: {why}, so this check did not run. To run it: {install} (as .ci/run does). ***"
    );
    false
}

/// A factor of the JSON as a polynomial: an atom to a power, or sin/cos of an angle sum expanded.
pub fn factor_of(factor: &Value, mech: &Mechanism) -> Poly {
    let pow = factor["pow"].as_u64().unwrap() as u32;
    let arg = factor["arg"].as_str().unwrap_or("");
    if arg.contains(['+', '-']) {
        let mut combo = Vec::new();
        let mut sign = 1i8;
        let mut rest = arg;
        while !rest.is_empty() {
            let end = rest[1..].find(['+', '-']).map_or(rest.len(), |e| e + 1);
            let (piece, tail) = rest.split_at(end);
            let (s, name) = match piece.as_bytes()[0] {
                b'+' => (1, &piece[1..]),
                b'-' => (-1, &piece[1..]),
                _ => (sign, piece),
            };
            sign = 1;
            combo.push((
                name.strip_prefix("theta").unwrap().parse::<u32>().unwrap(),
                s,
            ));
            rest = tail;
        }
        let t = if factor["fn"] == "sin" {
            Trig::Sin
        } else {
            Trig::Cos
        };
        return expand_trig(t, &combo).unwrap().pow(pow).unwrap();
    }
    let (atom, pow) = atom_of(factor, mech);
    Poly::monomial(Rational::ONE, &[(atom, pow)]).unwrap()
}

pub fn atom_of(factor: &Value, mech: &Mechanism) -> (Atom, u32) {
    let pow = factor["pow"].as_u64().unwrap() as u32;
    let func = factor["fn"].as_str().unwrap();
    if func == "rate" || func == "accel" {
        let j = factor["joint"].as_u64().unwrap() as u32;
        return (
            if func == "rate" {
                Atom::Rate(j)
            } else {
                Atom::Accel(j)
            },
            pow,
        );
    }
    let arg = factor["arg"].as_str().unwrap();
    let link = |prefix: &str| -> u32 { arg.strip_prefix(prefix).unwrap().parse().unwrap() };
    match func {
        "mass" => return (Atom::Mass(link("m")), pow),
        "slide" => return (Atom::Slide(link("d")), pow),
        "gravity" => return (Atom::Gravity, pow),
        "first_moment" => {
            let axis = Axis::ALL[(arg.as_bytes()[1] - b'X') as usize];
            return (Atom::FirstMoment(link(&arg[..2]), axis), pow);
        }
        "origin_inertia" => {
            let comp = InertiaComponent::ALL
                .into_iter()
                .find(|c| arg[..2].eq_ignore_ascii_case(c.axes()))
                .unwrap();
            return (Atom::OriginInertia(link(&arg[..2]), comp), pow);
        }
        "symbol" => {
            return (
                Atom::Symbol(mech.symbols().index(arg).expect("a symbol")),
                pow,
            );
        }
        "com" => {
            let axis = match &arg[..1] {
                "x" => Axis::X,
                "y" => Axis::Y,
                _ => Axis::Z,
            };
            return (Atom::Com(link(&arg[..2]), axis), pow);
        }
        "inertia" => {
            let comp = InertiaComponent::ALL
                .into_iter()
                .find(|c| arg[1..].starts_with(c.axes()))
                .unwrap();
            return (Atom::Inertia(link(&arg[..3]), comp), pow);
        }
        _ => {}
    }
    let angle = if let Some(j) = arg.strip_prefix("theta").and_then(|j| j.parse().ok()) {
        Angle::Theta(j)
    } else if let Some(j) = arg.strip_prefix("alpha").and_then(|j| j.parse().ok()) {
        Angle::Alpha(j)
    } else {
        Angle::Symbol(mech.symbols().index(arg).expect("a symbol of the file"))
    };
    match func {
        "sin" => (Atom::sin(angle), pow),
        "cos" => (Atom::cos(angle), pow),
        other => panic!("unknown fn {other}"),
    }
}

pub fn rational(s: &str) -> Rational {
    match s.split_once('/') {
        Some((n, d)) => Rational::from_i128(n.parse().unwrap(), d.parse().unwrap()).unwrap(),
        None => Rational::from_i128(s.parse().unwrap(), 1).unwrap(),
    }
}

/// An EXPR of the JSON schema read back into a polynomial (angle sums expanded).
pub fn json_poly(expr: &Value, mech: &Mechanism) -> Poly {
    let mut poly = Poly::zero();
    for t in expr["terms"].as_array().unwrap() {
        let mut term = Poly::constant(rational(t["coef"].as_str().unwrap()));
        for f in t["factors"].as_array().unwrap() {
            term = term.mul(&factor_of(f, mech)).unwrap();
        }
        poly = poly.add(&term).unwrap();
    }
    poly
}

/// A random mechanism whose numbers stay small fractions (exact arithmetic multiplies their
/// denominators): both conventions, revolute and prismatic joints, special, numeric and
/// symbolic twists, symbolic lengths, given and generated inertial parameters, gravity
/// given or not.
/// A random mechanism whose every inertial parameter and length is a number, and every twist
/// a multiple of 90°: the case where the nested form groups the parameters.
pub fn random_numeric_dynamic_file(rng: &mut Rng, links: u64) -> String {
    let mut text = String::new();
    if rng.below(2) == 0 {
        text += "convention = \"modified\"\n";
    }
    match rng.below(3) {
        0 => text += "gravity = [0, 0, -9.81]\n",
        1 => text += "gravity = [1.5, 0, -9.81]\n",
        _ => {}
    }
    let about = if rng.below(2) == 0 { "com" } else { "origin" };
    let small = |rng: &mut Rng| format!("{}", (rng.below(9) as f64 - 4.0) / 4.0);
    let tenth = |rng: &mut Rng| format!("{}", (rng.below(5) as f64 - 2.0) / 10.0);
    for _ in 1..=links {
        text += "[[link]]\n";
        if rng.below(4) == 0 {
            text += &format!(
                "joint = \"prismatic\"\ntheta = \"{}deg\"\n",
                90 * rng.below(4)
            );
        }
        text += &format!("alpha = \"{}deg\"\n", 90 * (rng.below(5) as i64 - 2));
        text += &format!("a = {}\nd = {}\n", small(rng), small(rng));
        text += &format!("mass = {}\n", 0.5 + rng.below(4) as f64 / 2.0);
        text += &format!("com = [{}, {}, {}]\n", small(rng), small(rng), small(rng));
        text += &format!(
            "inertia = {{ ixx = {}, iyy = {}, izz = {}, ixy = {}, ixz = {}, iyz = {}, about = \"{about}\" }}\n",
            1.0 + rng.below(3) as f64 / 2.0,
            1.0 + rng.below(3) as f64 / 2.0,
            1.0 + rng.below(3) as f64 / 2.0,
            tenth(rng),
            tenth(rng),
            tenth(rng),
        );
    }
    text
}

pub fn random_dynamic_file(rng: &mut Rng, links: u64) -> String {
    let mut text = String::new();
    if rng.below(2) == 0 {
        text += "convention = \"modified\"\n";
    }
    match rng.below(3) {
        0 => text += "gravity = [0, 0, -9.81]\n",
        1 => text += "gravity = [\"gx\", 0, \"-gz\"]\n",
        _ => {}
    }
    let given = rng.below(2) == 0;
    let about = if rng.below(2) == 0 { "com" } else { "origin" };
    let small = |rng: &mut Rng| format!("{}", (rng.below(9) as f64 - 4.0) / 4.0);
    for j in 1..=links {
        text += "[[link]]\n";
        if rng.below(4) == 0 {
            text += "joint = \"prismatic\"\ntheta = 0\n";
        }
        let alpha = match rng.below(6) {
            0..=2 => format!("\"{}deg\"", 90 * (rng.below(5) as i64 - 2)),
            3 => "30".to_owned(),
            4 => format!("\"alpha{j}\""),
            _ => "\"beta\"".to_owned(),
        };
        text += &format!("alpha = {alpha}\n");
        text += &format!("a = {}\n", small(rng));
        if rng.below(3) == 0 {
            text += &format!("d = \"L{j}\"\n");
        } else {
            text += &format!("d = {}\n", small(rng));
        }
        if given {
            text += &format!("mass = {}\n", 0.5 + rng.below(4) as f64 / 2.0);
            text += &format!("com = [{}, {}, \"cz{j}\"]\n", small(rng), small(rng));
            text += &format!(
                "inertia = {{ ixx = {}, iyy = \"J{j}\", izz = 0.5, ixy = {}, about = \"{about}\" }}\n",
                1.0 + rng.below(3) as f64 / 2.0,
                (rng.below(3) as f64 - 1.0) / 10.0
            );
        }
    }
    text
}

/// A random mechanism with every number as a CAD program or a URDF writes it: a double in
/// 17 significant digits (`3.7871393278897186e-2`), lengths, offsets, masses, centres of
/// mass, inertia tensors and gravity alike; twists quarter turns or numeric.
pub fn random_full_precision_dynamic_file(rng: &mut Rng, links: u64) -> String {
    full_precision_file(rng, links, Twists::Any)
}

/// The same with every twist and every prismatic joint's angle a quarter turn, as an
/// industrial arm's are (what `--base-parameters` needs).
pub fn random_full_precision_quarter_turn_file(rng: &mut Rng, links: u64) -> String {
    full_precision_file(rng, links, Twists::QuarterTurns)
}

#[derive(Clone, Copy, PartialEq)]
enum Twists {
    Any,
    QuarterTurns,
}

fn full_precision_file(rng: &mut Rng, links: u64, twists: Twists) -> String {
    let digits = |rng: &mut Rng, lo: f64, hi: f64| format!("{:.16e}", rng.uniform(lo, hi));
    let mut text = String::new();
    if rng.below(2) == 0 {
        text += "convention = \"modified\"\n";
    }
    text += &format!(
        "gravity = [{}, {}, {}]\n",
        digits(rng, -0.5, 0.5),
        digits(rng, -0.5, 0.5),
        digits(rng, -9.9, -9.7)
    );
    for _ in 1..=links {
        text += "[[link]]\n";
        if rng.below(4) == 0 {
            let theta = match twists {
                Twists::Any => digits(rng, -3.0, 3.0),
                Twists::QuarterTurns => format!("\"{}deg\"", 90 * (rng.below(4) as i64 - 1)),
            };
            text += &format!("joint = \"prismatic\"\ntheta = {theta}\n");
        }
        match rng.below(3) {
            0 if twists == Twists::Any => {
                text += &format!("alpha = {}\n", digits(rng, -170.0, 170.0))
            }
            _ => text += &format!("alpha = \"{}deg\"\n", 90 * (rng.below(5) as i64 - 2)),
        }
        text += &format!(
            "a = {}\nd = {}\n",
            digits(rng, -1.0, 1.0),
            digits(rng, -1.0, 1.0)
        );
        text += &format!("mass = {}\n", digits(rng, 0.2, 5.0));
        text += &format!(
            "com = [{}, {}, {}]\n",
            digits(rng, -0.2, 0.2),
            digits(rng, -0.2, 0.2),
            digits(rng, -0.2, 0.2)
        );
        text += &format!(
            "inertia = {{ ixx = {}, iyy = {}, izz = {}, ixy = {}, ixz = {}, iyz = {}, about = \"com\" }}\n",
            digits(rng, 0.5, 1.0),
            digits(rng, 0.5, 1.0),
            digits(rng, 0.5, 1.0),
            digits(rng, -0.05, 0.05),
            digits(rng, -0.05, 0.05),
            digits(rng, -0.05, 0.05),
        );
    }
    text
}

/// `[base]` and `[tool]` tables for a random file: angles that are quarter turns (in degrees
/// or as radians of the file's unit-free strings) or not (atoms of their own), and lengths
/// that are numbers or symbols.
pub fn random_placements(rng: &mut Rng) -> String {
    let mut text = String::new();
    for (key, symbol) in [("base", "bz"), ("tool", "tx")] {
        if rng.below(4) == 0 {
            continue;
        }
        let length = |rng: &mut Rng, k: usize| match rng.below(5) {
            0 if k == if key == "base" { 2 } else { 0 } => format!("\"{symbol}\""),
            _ => format!("{}", (rng.below(9) as f64 - 4.0) / 4.0),
        };
        let quarter = |rng: &mut Rng| match rng.below(20) {
            17 => "\"30deg\"",
            18 => "\"-0.7rad\"",
            19 => "\"3*pi/4\"",
            k => ["0", "\"90deg\"", "\"-90deg\"", "\"180deg\"", "\"pi/2\""][k as usize % 5],
        };
        text += &format!(
            "\n[{key}]\nxyz = [{}, {}, {}]\nrpy = [{}, {}, {}]\n",
            length(rng, 0),
            length(rng, 1),
            length(rng, 2),
            quarter(rng),
            quarter(rng),
            quarter(rng)
        );
    }
    text
}

/// A random drive train for one joint, as lines of its `[[link]]` table: nothing, joint-side
/// values (numbers or, with `symbols`, the symbols `iaK`, `fvK`, `fsK`), or Robotics Toolbox's
/// motor side as an inline `motor` table; Coulomb friction symmetric or one per direction.
pub fn random_drive(rng: &mut Rng, k: usize, symbols: bool) -> String {
    let number = |rng: &mut Rng| format!("{}", rng.below(8) as f64 / 4.0);
    let value = |rng: &mut Rng, name: &str| {
        if symbols && rng.below(3) == 0 {
            format!("\"{name}{k}\"")
        } else {
            number(rng)
        }
    };
    match rng.below(4) {
        0 => String::new(),
        1 | 2 => {
            let mut out = String::new();
            if rng.below(3) > 0 {
                out += &format!("rotor_inertia = {}\n", value(rng, "ia"));
            }
            if rng.below(3) > 0 {
                out += &format!("viscous = {}\n", value(rng, "fv"));
            }
            match rng.below(3) {
                0 => out += &format!("coulomb = {}\n", value(rng, "fs")),
                1 => {
                    out += &format!(
                        "coulomb = [{}, -{}]\n",
                        number(rng),
                        rng.below(8) as f64 / 4.0
                    )
                }
                _ => {}
            }
            if out.is_empty() {
                out += "viscous = 0.5\n";
            }
            out
        }
        _ => format!(
            "motor = {{ inertia = {}e-4, gear = {}, viscous = {}e-3, coulomb = [{}, -{}] }}\n",
            1 + rng.below(9),
            [-62.6111, 107.815, 53.7063, 76.0364][rng.below(4) as usize],
            1 + rng.below(9),
            rng.below(5) as f64 / 10.0,
            rng.below(5) as f64 / 10.0
        ),
    }
}

/// `text` (a mechanism file of `[[link]]` tables) with a random drive train in each link.
pub fn with_random_drives(rng: &mut Rng, text: &str, symbols: bool) -> String {
    let mut out = String::new();
    for (k, part) in text.split("[[link]]\n").enumerate() {
        if k > 0 {
            out += "[[link]]\n";
            out += &random_drive(rng, k, symbols);
        }
        out += part;
    }
    out
}
