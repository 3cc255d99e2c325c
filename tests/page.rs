//! The teaching page in a real browser: headless Chromium loads it with a configuration in its
//! query string, runs its scripts, and the numbers of its panel (from the generated `omega`)
//! and the frame origins of its drawing (from the generated `frames`) must be the library's
//! nested form and the 4×4 reference to 1e-12; every MathML formula must have been laid out;
//! a screenshot of each page is kept in target/tmp/pages/.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::Rng;
use dhomega::derive::DEFAULT_MAX_TERMS;
use dhomega::derive::rnea::{self, Function};
use dhomega::mechanism::{AngleUnit, JointKind, Mechanism};
use dhomega::numeric::{self, Point};

const CHROMIUM_FLAGS: &[&str] = &[
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
];

fn chromium(profile: &Path, args: &[&str]) -> String {
    let out = Command::new("chromium")
        .args(CHROMIUM_FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("chromium could not run: {e}"));
    assert!(
        out.status.success(),
        "chromium {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The value of attribute `name` of the element with id `id` in the DOM.
fn attribute<'d>(dom: &'d str, id: &str, name: &str) -> &'d str {
    let open = format!("id=\"{id}\"");
    let start = dom
        .find(&open)
        .unwrap_or_else(|| panic!("the page has no element #{id}"));
    let element_start = dom[..start].rfind('<').unwrap();
    let element = &dom[element_start..start + dom[start..].find('>').unwrap()];
    let key = format!(" {name}=\"");
    let at = element
        .find(&key)
        .unwrap_or_else(|| panic!("#{id} has no {name}: {element}"))
        + key.len();
    let len = element[at..].find('"').unwrap();
    &element[at..at + len]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

/// A configuration in the file's unit for the query string, and the same point for the library.
fn configuration(mech: &Mechanism, rng: &mut Rng) -> (String, Point) {
    configuration_scaled(mech, rng, 1.0)
}

/// [`configuration`] with every joint variable times `scale` (past the sliders' range when
/// `scale` is large).
fn configuration_scaled(mech: &Mechanism, rng: &mut Rng, scale: f64) -> (String, Point) {
    let mut point = common::random_point(mech, rng);
    for q in &mut point.q {
        *q *= scale;
    }
    let to_radians = match mech.angle_unit() {
        AngleUnit::Degree => std::f64::consts::PI / 180.0,
        AngleUnit::Radian => 1.0,
    };
    // The query gives angles in the file's unit; the point holds the radians the page uses.
    let q_file: Vec<f64> = mech
        .links()
        .iter()
        .zip(&point.q)
        .map(|(l, x)| match l.joint {
            JointKind::Revolute => x / to_radians,
            JointKind::Prismatic => *x,
        })
        .collect();
    for (x, (l, given)) in point.q.iter_mut().zip(mech.links().iter().zip(&q_file)) {
        if l.joint == JointKind::Revolute {
            *x = given * to_radians;
        }
    }
    let angles = numeric::angle_symbol_names(mech);
    let mut sets = Vec::new();
    for name in numeric::symbol_names(mech) {
        let file_value = point.symbol(&name);
        if angles.contains(&name) {
            let given = file_value / to_radians;
            point.symbols.insert(name.clone(), given * to_radians);
            sets.push(format!("{name}:{given:?}"));
        } else {
            sets.push(format!("{name}:{file_value:?}"));
        }
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut query = format!("q={}&qd={}", list(&q_file), list(&point.rates));
    if mech.has_inertial_data() {
        point.accels = (0..mech.len()).map(|_| rng.uniform(-2.0, 2.0)).collect();
        query += &format!("&qdd={}", list(&point.accels));
        let which = [Function::InverseDynamics, Function::Gravity];
        for p in dhomega::codegen::dynamics_parameters_of(mech, &which, DEFAULT_MAX_TERMS).unwrap()
        {
            if !point.symbols.contains_key(&p.symbol) {
                let v = rng.uniform(0.5, 2.0);
                point.symbols.insert(p.symbol.clone(), v);
                sets.push(format!("{}:{v:?}", p.symbol));
            }
        }
    }
    query += &format!("&set={}", sets.join(","));
    (query, point)
}

fn shots() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("pages");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_page_in_chromium_shows_the_librarys_numbers_and_renders_every_formula() {
    if !common::consumer("chromium", "chromium", "the teaching page in a browser") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("profile");
    let mut rng = Rng(0x9a9e);
    let mut dynamics = 0;
    let mut mechs = common::shipped_loaded();
    // Symbolic inertial data: the page's script calls parameters() first.
    mechs.push((
        "symbolic-inertia".to_owned(),
        common::load_str(
            "[[link]]\nalpha = 90\nmass = \"m_a\"\ncom = [0, \"y_a\", 0]\ninertia = { ixx = \"Ja\", iyy = 1, izz = 2, about = \"com\" }\n[[link]]\nalpha = 0\na = 0.5\nmass = \"m_b\"\ncom = [\"x_b\", 0, 0]\ninertia = { ixx = 1, iyy = \"Jb\", izz = 2, ixy = \"Kb\", about = \"com\" }\n",
        ),
    ));
    // A drive train with a symbolic viscous coefficient: friction() takes `par` too.
    mechs.push((
        "symbolic-drive-train".to_owned(),
        common::load_str(
            "gravity = [0, 0, \"-g\"]\n[[link]]\nalpha = 90\nmass = 2\ncom = [0, 0.1, 0]\ninertia = { ixx = 0.1, iyy = 0.1, izz = 0.1, about = \"com\" }\nviscous = \"fv1\"\ncoulomb = [0.5, -0.25]\nrotor_inertia = 0.3\n[[link]]\nalpha = 0\na = 0.5\nmass = 1\ncom = [-0.25, 0, 0]\ninertia = { ixx = 0.01, iyy = 0.02, izz = 0.02, about = \"com\" }\n[link.motor]\ninertia = 1e-4\ngear = -50\ncoulomb = 0.2\n",
        ),
    ));
    for (stem, mech) in mechs {
        assert!(
            stem != "symbolic-inertia"
                || dhomega::codegen::dynamics_signature_of(
                    &mech,
                    &[Function::InverseDynamics, Function::Gravity],
                    DEFAULT_MAX_TERMS
                )
                .unwrap()
                .setup
                .is_some(),
            "the symbolic case is grouped once"
        );
        let (query, point) = configuration(&mech, &mut rng);
        check_page(&profile, dir.path(), &stem, &mech, &query, &point);
        if mech.has_inertial_data() {
            dynamics += 1;
        }
    }
    assert!(
        dynamics >= 4,
        "the PUMA 560, the Panda and the symbolic cases carry inertial data"
    );
}

#[test]
fn the_page_is_one_offline_file_and_a_hostile_name_stays_text() {
    let text = "name = \"</title><script>alert(1)</script> & <!-- x\"\n\
        [[link]]\nalpha = \"beta\"\nd = \"L1\"\n\
        [[link]]\nalpha = 90\na = 2\ntheta = 0\njoint = \"prismatic\"\n";
    let mech = common::load_str(text);
    let html = dhomega::command::page(&mech, None, dhomega::render::page::MAX_PAGE_BYTES).unwrap();
    // Three scripts: the configuration, the generated code and the glue; nothing else runs.
    assert_eq!(html.matches("<script").count(), 3, "{html}");
    assert_eq!(html.matches("</script>").count(), 3);
    assert!(!html.contains("<script>alert"));
    assert!(html.contains("<title>&lt;/title&gt;&lt;script&gt;alert(1)&lt;/script&gt; &amp; &lt;!-- x: angular velocities (dhomega)</title>"));
    // Nothing is fetched: no source or link attributes, and no address but XML namespaces.
    for attr in [" src=", " href=", "@import", "url("] {
        assert!(!html.contains(attr), "the page fetches something: {attr}");
    }
    let addresses = html.matches("http").count();
    let namespaces = html.matches("http://www.w3.org/2000/svg").count()
        + html.matches("http://www.w3.org/1998/Math/MathML").count();
    assert_eq!(addresses, namespaces, "the page names an address");
    if !common::consumer("chromium", "chromium", "the teaching page in a browser") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("hostile.html");
    std::fs::write(&file, &html).unwrap();
    let dom = chromium(
        &dir.path().join("profile"),
        &["--dump-dom", &format!("file://{}", file.display())],
    );
    assert_eq!(attribute(&dom, "status", "data-ready"), "1");
    assert!(dom.contains("&lt;/title&gt;&lt;script&gt;alert(1)&lt;/script&gt;"));
}

#[test]
fn a_long_arms_page_keeps_the_numbers_of_g_when_its_formulas_pass_the_budget() {
    let arm = |n: usize| {
        let mut text = String::from("name = \"arm\"\ngravity = [0, 0, -9.81]\n");
        for i in 0..n {
            let twist = [-90, 90, 90, 0][i % 4];
            text += &format!(
                "[[link]]\nalpha = {twist}\na = 0.25\nd = 0.5\nmass = 1\ncom = [0.1, 0, 0]\n\
                 inertia = {{ ixx = 0.1, iyy = 0.1, izz = 0.1, about = \"com\" }}\n"
            );
        }
        let mech = common::load_str(&text);
        dhomega::command::page(&mech, Some("..3"), dhomega::render::page::MAX_PAGE_BYTES).unwrap()
    };
    let html = arm(12);
    assert!(html.contains("Its closed form is too long to show here"));
    assert!(!html.contains("id=\"gravity-1\""));
    assert!(html.contains("id=\"tau12\"") && html.contains("id=\"G12\""));
    // The mass matrix as a table up to 12 links, and not past them.
    assert_eq!(dhomega::render::page::MASS_TABLE_LINKS, 12);
    assert!(html.contains("id=\"M12_12\""));
    let html = arm(13);
    assert!(html.contains("id=\"tau13\"") && !html.contains("id=\"M1_1\""));
    assert!(!html.contains("function mass_matrix("));
}

/// Loads `mech`'s page at `query` in Chromium and checks what it shows against the library
/// at `point`: ω, τ, G and M, every formula laid out, the drawing's origins; keeps a
/// screenshot.
fn check_page(
    profile: &Path,
    dir: &Path,
    stem: &str,
    mech: &Mechanism,
    query: &str,
    point: &Point,
) {
    let mech = mech.clone();
    let point = point.clone();
    let html = dhomega::command::page(&mech, None, dhomega::render::page::MAX_PAGE_BYTES)
        .unwrap_or_else(|e| panic!("{stem}: {e}"));
    let file = dir.join(format!("{stem}.html"));
    std::fs::write(&file, &html).unwrap();
    let url = format!("file://{}?{query}", file.display());
    let dom = chromium(profile, &["--dump-dom", &url]);
    assert_eq!(
        attribute(&dom, "status", "data-ready"),
        "1",
        "{stem}: the scripts did not finish"
    );
    let total: usize = attribute(&dom, "status", "data-math-total")
        .parse()
        .unwrap();
    let rendered: usize = attribute(&dom, "status", "data-math-rendered")
        .parse()
        .unwrap();
    assert!(total >= 2 * mech.len(), "{stem}: only {total} formulas");
    assert_eq!(
        rendered,
        total,
        "{stem}: {} formulas were not laid out",
        total - rendered
    );
    // The panel: the generated omega() against the library's nested form.
    let program = dhomega::derive::nested(&mech, mech.len()).unwrap();
    let expected = program.eval(|atom| point.atom(&mech, atom));
    for (i, w) in expected.iter().enumerate() {
        for (c, axis) in ["x", "y", "z"].iter().enumerate() {
            let id = format!("w{}{axis}", i + 1);
            let got: f64 = attribute(&dom, &id, "data-value").parse().unwrap();
            assert!(
                close(got, w[c]),
                "{stem} at {query}: the page shows {got} for ω{}{axis}, the library {}",
                i + 1,
                w[c]
            );
        }
    }
    // The dynamics panel: the generated Newton–Euler code against the library's programs.
    if mech.has_inertial_data() {
        // A drive train: τ and M include it, and F(q̇) has its column.
        assert_eq!(
            dom.contains("id=\"F1\""),
            mech.has_drive_train(),
            "{stem}: the friction column"
        );
        let mut functions = vec![(Function::InverseDynamics, "tau"), (Function::Gravity, "G")];
        if mech.has_drive_train() {
            functions.push((Function::Friction, "F"));
        }
        for (f, id) in functions {
            let expected = rnea::program(&mech, f, DEFAULT_MAX_TERMS)
                .unwrap()
                .eval(|atom| point.atom(&mech, atom));
            for (j, want) in expected.iter().enumerate() {
                let got: f64 = attribute(&dom, &format!("{id}{}", j + 1), "data-value")
                    .parse()
                    .unwrap();
                assert!(
                    close(got, *want),
                    "{stem} at {query}: the page shows {got} for {id}{}, the library {want}",
                    j + 1
                );
            }
        }
        // M(q) as a table, for arms short enough to show it.
        let shown = mech.len() <= dhomega::render::page::MASS_TABLE_LINKS;
        assert_eq!(dom.contains("id=\"M1_1\""), shown, "{stem}: the mass table");
        if shown {
            let n = mech.len();
            let m = rnea::program(&mech, Function::MassMatrix, DEFAULT_MAX_TERMS)
                .unwrap()
                .eval(|atom| point.atom(&mech, atom));
            for i in 0..n {
                for j in 0..n {
                    let id = format!("M{}_{}", i + 1, j + 1);
                    let got: f64 = attribute(&dom, &id, "data-value").parse().unwrap();
                    assert!(
                        close(got, m[i * n + j]),
                        "{stem} at {query}: the page shows {got} for {id}, the library {}",
                        m[i * n + j]
                    );
                }
            }
        }
    }
    // The drawing: the generated frames() against the 4×4 products.
    let mut t = [[0.0; 4]; 4];
    for (k, row) in t.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    for i in 0..=mech.len() {
        if i > 0 {
            t = numeric::mul(&t, &numeric::transform(&mech, i, &point));
        }
        let got: Vec<f64> = attribute(&dom, &format!("O{i}"), "data-base")
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        for k in 0..3 {
            assert!(
                close(got[k], t[k][3]),
                "{stem}: the drawing puts O{i} at {got:?}, the 4×4 transforms at {:?}",
                [t[0][3], t[1][3], t[2][3]]
            );
        }
    }
    let shot = shots().join(format!("{stem}.png"));
    chromium(
        profile,
        &[
            "--window-size=1200,1600",
            &format!("--screenshot={}", shot.display()),
            &url,
        ],
    );
    assert!(
        std::fs::metadata(&shot).is_ok_and(|m| m.len() > 10_000),
        "{stem}: no screenshot"
    );
}

/// Issue 26, items 2 and 3: a symbol may be named like a property of every JavaScript object
/// (`__proto__`, `constructor`, `toString`, `hasOwnProperty`) and the page still computes
/// with its value; an address that asks for joint values past the sliders' range (q past ±π,
/// a prismatic joint past its slider) gets exactly that configuration, the sliders widened.
#[test]
fn the_page_shows_the_configuration_its_address_asks_for_whatever_the_names() {
    if !common::consumer("chromium", "chromium", "the teaching page in a browser") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("profile");
    let mut rng = Rng(0x26);
    let keys = common::load_str(
        "[[link]]\nalpha = \"constructor\"\nd = \"toString\"\nmass = \"__proto__\"\n\
         com = [\"hasOwnProperty\", 0, 0]\ninertia = { ixx = \"valueOf\", iyy = 1, izz = 2, about = \"com\" }\n\
         [[link]]\nalpha = 90\na = \"__proto__\"\nmass = 1\ncom = [0.1, 0, 0]\n\
         inertia = { ixx = 1, iyy = 1, izz = 1, about = \"com\" }\n",
    );
    let (query, point) = configuration(&keys, &mut rng);
    assert!(query.contains("__proto__:"), "{query}");
    check_page(&profile, dir.path(), "js-keys", &keys, &query, &point);
    for (stem, scale) in [("puma560", 3.0), ("stanford-arm", 40.0)] {
        let mech = common::load_str(
            &std::fs::read_to_string(common::root().join(format!("mechanisms/{stem}.toml")))
                .unwrap(),
        );
        let (query, point) = configuration_scaled(&mech, &mut rng, scale);
        check_page(
            &profile,
            dir.path(),
            &format!("{stem}-far"),
            &mech,
            &query,
            &point,
        );
    }
}

/// A joint's `limits` are its slider's range (a revolute joint's in the file's angle unit),
/// starting at 0 where the range holds it and at its nearer end where it does not.
#[test]
fn the_sliders_span_the_joints_limits() {
    let mech = common::load_str(
        "[[link]]\nalpha = 0\na = 1\nlimits = [-170, \"120deg\"]\n\
         [[link]]\nalpha = 0\na = 1\nlimits = [\"pi/4\", \"pi/2\"]\n\
         [[link]]\njoint = \"prismatic\"\ntheta = 0\nalpha = 0\nlimits = [0.1, 0.5]\n\
         [[link]]\nalpha = 0\n",
    );
    let html = dhomega::command::page(&mech, None, dhomega::render::page::MAX_PAGE_BYTES).unwrap();
    let slider = |i: usize| {
        let id = format!("id=\"q{i}\"");
        let at = html.find(&id).unwrap();
        let tag = &html[html[..at].rfind('<').unwrap()..at + html[at..].find('>').unwrap()];
        ["min", "max", "value"].map(|a| {
            let key = format!("{a}=\"");
            let from = tag.find(&key).unwrap() + key.len();
            tag[from..from + tag[from..].find('"').unwrap()].to_owned()
        })
    };
    assert_eq!(slider(1), ["-170.0", "120.0", "0"]);
    assert_eq!(slider(2), ["45.0", "90.0", "45"]);
    assert_eq!(slider(3), ["0.1", "0.5", "0.1"]);
    assert_eq!(slider(4), ["-180.0", "180.0", "0"]);
}
