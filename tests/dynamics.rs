//! Lagrange's equations (issue 13): the closed forms against the independent floating-point
//! reference built from 4×4 transforms, against the Newton–Euler recursion expanded into
//! polynomials, and against the identities every mechanical system obeys.

mod common;

use common::Rng;
use dhomega::algebra::Poly;
use dhomega::derive::dynamics::{Dynamics, kinetic_energy, lagrange, newton_euler, partial};
use dhomega::mechanism::Mechanism;
use dhomega::numeric::{Point, dynamics as reference, random_dynamics_point};

const MAX_TERMS: usize = 5_000_000;

fn eval(mech: &Mechanism, p: &Poly, point: &Point) -> f64 {
    p.eval(|atom| point.atom(mech, atom))
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + scale)
}

fn mechanisms() -> Vec<(String, Mechanism)> {
    let mut out: Vec<(String, Mechanism)> = common::shipped()
        .iter()
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                common::load_path(p),
            )
        })
        .collect();
    let mut rng = Rng(2026);
    for k in 0..12 {
        let text = common::random_dynamic_file(&mut rng, 1 + k % 4);
        out.push((format!("random {k}:\n{text}"), common::load_str(&text)));
    }
    for k in 0..8 {
        let text = common::random_numeric_dynamic_file(&mut rng, 1 + k % 4);
        out.push((
            format!("random numeric {k}:\n{text}"),
            common::load_str(&text),
        ));
    }
    out
}

fn check_against_reference(name: &str, mech: &Mechanism, dynamics: &Dynamics, rng: &mut Rng) {
    let n = mech.len();
    for _ in 0..3 {
        let point = random_dynamics_point(mech, rng);
        let r = reference::inverse_dynamics(mech, &point);
        let scale = r.mass.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
            + r.gravity.iter().fold(0.0f64, |m, x| m.max(x.abs()))
            + r.coriolis.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for j in 0..n {
            for k in 0..n {
                let got = eval(mech, &dynamics.mass[j][k], &point);
                assert!(
                    close(got, r.mass[j][k], scale),
                    "{name}: M[{j}][{k}] = {got}, reference {}",
                    r.mass[j][k]
                );
            }
            let g = eval(mech, &dynamics.gravity[j], &point);
            assert!(
                close(g, r.gravity[j], scale),
                "{name}: G[{j}] = {g}, reference {}",
                r.gravity[j]
            );
            let cq: f64 = (0..n)
                .map(|k| eval(mech, &dynamics.coriolis[j][k], &point) * point.rates[k])
                .sum();
            assert!(
                close(cq, r.coriolis[j], scale),
                "{name}: (C q̇)[{j}] = {cq}, reference {}",
                r.coriolis[j]
            );
            let tau = eval(mech, &dynamics.torque[j], &point);
            assert!(
                close(tau, r.torque[j], scale),
                "{name}: τ[{j}] = {tau}, reference {}",
                r.torque[j]
            );
        }
        let t = eval(mech, &dynamics.kinetic, &point);
        assert!(
            close(t, r.kinetic, scale),
            "{name}: T = {t}, reference {}",
            r.kinetic
        );
        let v = eval(mech, &dynamics.potential, &point);
        assert!(
            close(v, r.potential, scale),
            "{name}: V = {v}, reference {}",
            r.potential
        );
    }
}

#[test]
fn lagrange_closed_forms_agree_with_the_4x4_reference_on_every_mechanism() {
    let mut rng = Rng(13);
    for (name, mech) in mechanisms() {
        let dynamics = lagrange(&mech, MAX_TERMS).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_against_reference(&name, &mech, &dynamics, &mut rng);
    }
}

#[test]
fn lagrange_tau_equals_the_expanded_newton_euler_recursion_in_normal_form() {
    for (name, mech) in mechanisms() {
        let dynamics = lagrange(&mech, MAX_TERMS).unwrap();
        let ne = newton_euler(&mech, MAX_TERMS).unwrap();
        for (j, (a, b)) in dynamics.torque.iter().zip(&ne).enumerate() {
            assert!(
                a.trig_eq(b).unwrap(),
                "{name}: τ[{j}] differs between Lagrange and Newton–Euler"
            );
        }
    }
}

/// The nested form's four programs, expanded back into polynomials, are Lagrange's τ, M, G
/// and Christoffel C in normal form: two derivations that share nothing but the model.
#[test]
fn the_nested_newton_euler_programs_expand_to_lagranges_tau_m_g_and_c() {
    for (name, mech) in mechanisms() {
        let d = lagrange(&mech, MAX_TERMS).unwrap();
        let p = dhomega::derive::rnea::programs(&mech, MAX_TERMS).unwrap();
        let n = mech.len();
        let same = |what: &str, program: &dhomega::derive::rnea::Program, want: Vec<&Poly>| {
            let got = program.expand().unwrap();
            assert_eq!(got.len(), want.len(), "{name}: {what} has the wrong shape");
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                assert!(
                    g.trig_eq(w).unwrap(),
                    "{name}: {what}[{k}] of the nested form differs from Lagrange's"
                );
            }
        };
        same("τ", &p.inverse_dynamics, d.torque.iter().collect());
        same("G", &p.gravity, d.gravity.iter().collect());
        same("M", &p.mass_matrix, d.mass.iter().flatten().collect());
        same("C", &p.coriolis, d.coriolis.iter().flatten().collect());
        assert_eq!(p.mass_matrix.shape(), (n, n));
    }
}

/// The lines fixed for a robot come first and are all of them: each of the first `setup`
/// lines reads only parameters, sines of constant angles and earlier fixed lines, and each
/// line after them reads a joint's variable, rate or acceleration, directly or through a
/// line. So `parameters()` computes exactly what does not change between calls, and the
/// per-call cost plus the setup cost is every line's.
#[test]
fn every_programs_lines_fixed_for_a_robot_come_first_and_are_all_of_them() {
    use dhomega::algebra::{Angle, Atom, Rational};
    use dhomega::derive::rnea::{Program, Read, Val};
    use dhomega::mechanism::JointKind;
    let mut with_setup = 0;
    for (name, mech) in mechanisms() {
        let per_call = |a: Atom| match a {
            Atom::Rate(_) | Atom::Accel(_) | Atom::Slide(_) | Atom::Sign(_) => true,
            Atom::Trig(_, Angle::Theta(j)) => mech.link(j as usize).joint == JointKind::Revolute,
            _ => false,
        };
        let p = dhomega::derive::rnea::programs(&mech, MAX_TERMS).unwrap();
        let all: [(&str, &Program); 4] = [
            ("τ", &p.inverse_dynamics),
            ("M", &p.mass_matrix),
            ("G", &p.gravity),
            ("C", &p.coriolis),
        ];
        for (what, program) in all {
            let setup = program.setup();
            with_setup += usize::from(setup > 0);
            for (k, line) in program.lines().iter().enumerate() {
                let moves = line.sum.iter().any(|pr| {
                    std::iter::once(pr.a).chain(pr.b).any(|r| match r {
                        Read::Atom(a) => per_call(a),
                        Read::Line(j) => j >= setup,
                    })
                });
                assert_eq!(
                    moves,
                    k >= setup,
                    "{name}: {what}'s line {k} of {} (setup {setup})",
                    program.lines().len()
                );
            }
            // Every line's products and sums, and the scaled outputs, counted here.
            let unit = |c: Rational| c == Rational::ONE || c == Rational::MINUS_ONE;
            let (mut mul, mut add) = (0u64, 0u64);
            for line in program.lines() {
                for pr in &line.sum {
                    mul += u64::from(pr.b.is_some()) + u64::from(!unit(pr.coef.clone()));
                }
                add += line.sum.len().saturating_sub(1) as u64;
                add += u64::from(!line.constant.is_zero());
            }
            for v in program.outputs() {
                if let Val::Ref(c, _) = v {
                    mul += u64::from(!unit(c.clone()));
                }
            }
            let (call, once) = (program.cost(mech.len()), program.setup_cost());
            assert_eq!(
                (call.mul + once.mul, call.add + once.add),
                (mul, add),
                "{name}: {what}'s costs"
            );
        }
    }
    assert!(with_setup > 0, "some mechanism has symbolic parameters");
}

#[test]
fn kinetic_energy_from_the_velocities_equals_half_qdot_m_qdot() {
    for (name, mech) in mechanisms() {
        let dynamics = lagrange(&mech, MAX_TERMS).unwrap();
        let direct = kinetic_energy(&mech, MAX_TERMS).unwrap();
        assert!(
            dynamics.kinetic.trig_eq(&direct).unwrap(),
            "{name}: T differs"
        );
    }
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric_and_m_is_symmetric() {
    for (name, mech) in mechanisms() {
        let d = lagrange(&mech, MAX_TERMS).unwrap();
        let n = mech.len();
        let rate = |i: usize| Poly::atom(dhomega::algebra::Atom::Rate(i as u32)).unwrap();
        let mdot = |j: usize, k: usize| -> Poly {
            let mut acc = Poly::zero();
            for i in 1..=n {
                acc = acc
                    .add(
                        &partial(&mech, &d.mass[j][k], i)
                            .unwrap()
                            .mul(&rate(i))
                            .unwrap(),
                    )
                    .unwrap();
            }
            acc
        };
        let two = dhomega::algebra::Rational::int(2);
        for j in 0..n {
            for k in 0..n {
                assert_eq!(d.mass[j][k], d.mass[k][j], "{name}: M is not symmetric");
                let njk = mdot(j, k)
                    .sub(&d.coriolis[j][k].scale(two.clone()).unwrap())
                    .unwrap();
                let nkj = mdot(k, j)
                    .sub(&d.coriolis[k][j].scale(two.clone()).unwrap())
                    .unwrap();
                assert!(
                    njk.add(&nkj).unwrap().normal_form().unwrap().is_zero(),
                    "{name}: (Ṁ − 2C)[{j}][{k}] + (Ṁ − 2C)[{k}][{j}] ≠ 0"
                );
            }
        }
    }
}

fn run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(args)
        .output()
        .unwrap()
}

/// The documents of positions, velocities and dynamics, pinned for the shipped arms that
/// cover numeric inertial data (PUMA 560), a prismatic joint (Stanford arm), symbolic lengths
/// and generated parameters (planar 3R) and Craig's convention (KUKA KR 16).
#[test]
fn position_velocity_and_dynamics_documents_match_their_goldens() {
    let cases: &[(&str, &[&str], &str)] = &[
        ("puma560", &["--dynamics"], "dynamics.txt"),
        (
            "puma560",
            &["--dynamics", "--parts", "all"],
            "dynamics.all.txt",
        ),
        (
            "puma560",
            &["--dynamics", "--format", "latex", "--links", "2"],
            "dynamics.tex",
        ),
        ("puma560", &["--position", "--links", "6"], "position.txt"),
        ("stanford-arm", &["--velocity"], "velocity.txt"),
        (
            "stanford-arm",
            &["--velocity", "--frame", "base", "--links", "3"],
            "velocity.base.txt",
        ),
        (
            "stanford-arm",
            &["--position", "--format", "markdown", "--links", "3"],
            "position.md",
        ),
        (
            "planar-3r",
            &["--dynamics", "--format", "ascii"],
            "dynamics.ascii",
        ),
        (
            "planar-3r",
            &["--dynamics", "--notation", "q", "--format", "markdown"],
            "dynamics.md",
        ),
        (
            "kuka-kr16",
            &["--velocity", "--links", "1..3"],
            "velocity.txt",
        ),
        ("planar-3r", &["--regressor"], "regressor.txt"),
        (
            "stanford-arm",
            &["--regressor", "--links", "3", "--format", "latex"],
            "regressor.tex",
        ),
    ];
    for (mech, flags, ext) in cases {
        let mut args = vec!["derive", mech];
        args.extend_from_slice(flags);
        let out = run(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.stderr.is_empty(), "{args:?}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert_eq!(
            text,
            String::from_utf8(run(&args).stdout).unwrap(),
            "{args:?}: deterministic"
        );
        common::golden(
            &common::root().join(format!("tests/golden/{mech}.{ext}")),
            &text,
        );
    }
}

/// Every EXPR of the JSON documents reads back into the library's own polynomials.
#[test]
fn the_json_of_positions_velocities_and_dynamics_reads_back_exactly() {
    use dhomega::command::{self, DeriveOptions, Quantity};
    use dhomega::render::{Format, Frame};
    // Numeric inertial data, a prismatic joint, symbolic lengths and parameters; the symbolic
    // 6-axis models' documents are large, and read back through the same code.
    // The rigid bodies (the regressor has no drive-train columns yet; tests/drive.rs reads
    // the drive train's JSON).
    for name in ["puma560", "stanford-arm", "planar-3r"] {
        let mech = common::load_path(&common::root().join(format!("mechanisms/{name}.toml")))
            .without_drive_train();
        let n = mech.len();
        let d = lagrange(&mech, MAX_TERMS).unwrap();
        let motions = dhomega::derive::kinematics::velocities(&mech, n, MAX_TERMS).unwrap();
        let places = dhomega::derive::kinematics::placements(&mech, n, MAX_TERMS).unwrap();
        let reg = dhomega::derive::dynamics::regressor(&mech, MAX_TERMS).unwrap();
        for (quantity, frame) in [
            (Quantity::Regressor, Frame::Link),
            (Quantity::Dynamics, Frame::Link),
            (Quantity::Velocity, Frame::Link),
            (Quantity::Position, Frame::Link),
        ] {
            let json = command::derive(
                &mech,
                &DeriveOptions {
                    quantity,
                    frame,
                    format: Format::Json,
                    ..DeriveOptions::default()
                },
            )
            .unwrap();
            let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
            let mut read = 0;
            for section in doc["sections"].as_array().unwrap() {
                let key = section["key"].as_str().unwrap();
                for (k, entry) in section["entries"].as_array().unwrap().iter().enumerate() {
                    let label = entry["name"].as_str().unwrap();
                    let value = &entry["value"];
                    let got: Vec<Poly> = if value.is_array() {
                        value
                            .as_array()
                            .unwrap()
                            .iter()
                            .flat_map(|v| match v.as_array() {
                                Some(row) => {
                                    row.iter().map(|e| common::json_poly(e, &mech)).collect()
                                }
                                None => vec![common::json_poly(v, &mech)],
                            })
                            .collect()
                    } else {
                        vec![common::json_poly(value, &mech)]
                    };
                    let want: Vec<Poly> = match (quantity, key) {
                        (Quantity::Dynamics, "energy") => {
                            vec![[&d.kinetic, &d.potential][k].clone()]
                        }
                        (Quantity::Dynamics, "gravity") => vec![d.gravity[k].clone()],
                        (Quantity::Dynamics, "torque") => vec![d.torque[k].clone()],
                        (Quantity::Dynamics, "mass_matrix") => {
                            let (j, c) = label[1..].split_once('_').unwrap();
                            vec![
                                d.mass[j.parse::<usize>().unwrap() - 1]
                                    [c.parse::<usize>().unwrap() - 1]
                                    .clone(),
                            ]
                        }
                        (Quantity::Dynamics, "coriolis") => {
                            let (j, c) = label[1..].split_once('_').unwrap();
                            vec![
                                d.coriolis[j.parse::<usize>().unwrap() - 1]
                                    [c.parse::<usize>().unwrap() - 1]
                                    .clone(),
                            ]
                        }
                        (Quantity::Regressor, "regressor") => {
                            // dtau<j>_d<P><link>
                            let (joint, rest) = label
                                .strip_prefix("dtau")
                                .unwrap()
                                .split_once("_d")
                                .unwrap();
                            let split = rest.find(|c: char| c.is_ascii_digit()).unwrap();
                            let (p, link) = rest.split_at(split);
                            let column = (link.parse::<usize>().unwrap() - 1) * 10
                                + dhomega::render::sheet::PARAMETERS
                                    .iter()
                                    .position(|x| *x == p)
                                    .unwrap();
                            vec![reg.y[joint.parse::<usize>().unwrap() - 1][column].clone()]
                        }
                        (Quantity::Velocity, "origins") => motions[k].velocity.to_vec(),
                        (Quantity::Velocity, "centres_of_mass") => motions[k].com_velocity.to_vec(),
                        (Quantity::Position, "transforms") if k % 2 == 0 => {
                            places[k / 2].rotation.iter().flatten().cloned().collect()
                        }
                        (Quantity::Position, "transforms") => places[k / 2].translation.to_vec(),
                        (Quantity::Position, "base_rotations") => {
                            places[k].base_rotation.iter().flatten().cloned().collect()
                        }
                        (Quantity::Position, "origins") => places[k].origin.to_vec(),
                        (Quantity::Position, "centres_of_mass") => places[k].com.to_vec(),
                        other => panic!("unexpected section {other:?}"),
                    };
                    assert_eq!(got.len(), want.len(), "{name} {label}");
                    for (g, w) in got.iter().zip(&want) {
                        assert!(
                            g.trig_eq(w).unwrap(),
                            "{name} {label}: the JSON reads back as another polynomial"
                        );
                        read += 1;
                    }
                }
            }
            assert!(
                read > n,
                "{name} {quantity:?}: only {read} expressions in the JSON"
            );
        }
    }
}

#[test]
fn verify_dynamics_passes_on_the_puma_560_and_says_what_it_checked() {
    let out = run(&["verify", "puma560", "--dynamics", "-k", "20"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stderr.is_empty());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("PUMA 560 (Corke): standard DH, 6 links, equations of motion\n"),
        "{text}"
    );
    assert!(
        text.contains("numeric:  20 random configurations (seed 2001"),
        "{text}"
    );
    for j in 1..=6 {
        assert!(
            text.contains(&format!(
                "joint {j}: τ Lagrange = Newton–Euler; nested = Lagrange; Ṁ − 2C skew; numeric ok"
            )),
            "{text}"
        );
    }
    assert!(
        text.ends_with("verdict: ok, all 6 joints agree symbolically and numerically\n"),
        "{text}"
    );
}

/// Robotics Toolbox's `p560.gravload(qz)` is [0, 37.4837, 0.2489, 0, 0, 0] for the data the
/// PUMA 560 ships with; README quotes G₂ and G₃, which must be the golden's own lines.
#[test]
fn puma_560_gravity_at_qz_is_robotics_toolbox_gravload() {
    let mech = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let d = lagrange(&mech, MAX_TERMS).unwrap();
    let point = Point {
        q: vec![0.0; 6],
        rates: vec![0.0; 6],
        accels: vec![0.0; 6],
        symbols: Default::default(),
    };
    let g: Vec<f64> = d.gravity.iter().map(|p| eval(&mech, p, &point)).collect();
    let toolbox = [0.0, 37.4837, 0.2489, 0.0, 0.0, 0.0];
    for (j, (ours, theirs)) in g.iter().zip(toolbox).enumerate() {
        assert!(
            (ours - theirs).abs() < 5e-5,
            "G[{j}] = {ours}, the toolbox gives {theirs}"
        );
    }
    let golden =
        std::fs::read_to_string(common::root().join("tests/golden/puma560.dynamics.txt")).unwrap();
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    for label in ["G₂ = ", "G₃ = "] {
        let line = golden.lines().find(|l| l.starts_with(label)).unwrap();
        assert!(
            readme.contains(line),
            "README's {label} line is not the golden's: {line}"
        );
    }
}

/// `convert` carries masses, centres of mass, tensors about the centre of mass and gravity
/// across conventions when the step between the frames is exact (right-angle twists, numeric
/// lengths): the equations of motion it derives are the original's, symbol for symbol.
#[test]
fn converting_a_mechanism_with_inertial_data_keeps_its_equations_of_motion() {
    use dhomega::mechanism::Convention;
    let mut cases: Vec<(String, Mechanism)> = ["puma560", "franka-panda"]
        .iter()
        .map(|n| {
            (
                n.to_string(),
                common::load_path(&common::root().join(format!("mechanisms/{n}.toml"))),
            )
        })
        .collect();
    let mut rng = Rng(77);
    for k in 0..8 {
        let mut text = String::from(if k % 2 == 0 {
            ""
        } else {
            "convention = \"modified\"\n"
        });
        text += "gravity = [0.5, 0, -9.81]\n";
        for _ in 0..3 {
            text += &format!(
                "[[link]]\nalpha = {}\na = {}\nd = 0.25\nmass = 1.5\ncom = [0.1, -0.2, 0.3]\ninertia = {{ ixx = 0.5, iyy = 0.4, izz = 0.3, ixy = 0.01, iyz = -0.02, about = \"com\" }}\n",
                90 * (rng.below(3) as i64 - 1),
                rng.below(3) as f64 / 4.0
            );
        }
        cases.push((format!("random {k}:\n{text}"), common::load_str(&text)));
    }
    for (name, mech) in cases {
        let to = match mech.convention() {
            Convention::Standard => Convention::Modified,
            Convention::Modified => Convention::Standard,
        };
        let converted = dhomega::command::convert(&mech, to, MAX_TERMS)
            .unwrap()
            .toml;
        assert!(!converted.contains("left out"), "{name}: {converted}");
        let other = common::load_str(&converted);
        let (a, b) = (
            lagrange(&mech, MAX_TERMS).unwrap(),
            lagrange(&other, MAX_TERMS).unwrap(),
        );
        for (j, (x, y)) in a.torque.iter().zip(&b.torque).enumerate() {
            assert!(
                x.trig_eq(y).unwrap(),
                "{name}: τ[{j}] changes under convert --to {}\n{converted}",
                to.name()
            );
        }
    }
}

/// τ = Y π: the regressor times the file's barycentric parameters (m, m·c, the inertia about
/// the frame origin, generated where the file gives none) is Lagrange's τ, in normal form.
#[test]
fn the_regressor_times_the_barycentric_parameters_is_tau() {
    use dhomega::derive::dynamics::regressor;
    use dhomega::derive::inertial::inertial;
    // The rigid bodies: the regressor has no drive-train columns yet.
    for (name, mech) in mechanisms() {
        let mech = mech.without_drive_train();
        let n = mech.len();
        let r = regressor(&mech, MAX_TERMS).unwrap();
        assert_eq!(r.columns.len(), 10 * n);
        let pi: Vec<Poly> = (1..=n)
            .flat_map(|j| inertial(&mech, j).unwrap().barycentric().values())
            .collect();
        let tau = lagrange(&mech, MAX_TERMS).unwrap().torque;
        for (k, row) in r.y.iter().enumerate() {
            let mut y_pi = Poly::zero();
            for (y, p) in row.iter().zip(&pi) {
                y_pi = y_pi.add(&y.mul(p).unwrap()).unwrap();
            }
            assert!(
                y_pi.trig_eq(&tau[k]).unwrap(),
                "{name}: (Y π)[{k}] ≠ τ[{k}]"
            );
            // Y holds no inertial parameter of its own.
            for y in row {
                assert!(
                    y.atoms().iter().all(|a| !matches!(
                        a,
                        dhomega::algebra::Atom::Mass(_)
                            | dhomega::algebra::Atom::FirstMoment(..)
                            | dhomega::algebra::Atom::OriginInertia(..)
                            | dhomega::algebra::Atom::Com(..)
                            | dhomega::algebra::Atom::Inertia(..)
                    )),
                    "{name}: Y[{k}] holds an inertial parameter"
                );
            }
        }
    }
}

/// `eval --dynamics` prints τ, G, C q̇ and M at a configuration from the closed form: at the
/// toolbox's zero pose, at rest, τ = G = Robotics Toolbox's gravload(qz); a generated
/// parameter left without `--set` is named.
#[test]
fn eval_dynamics_prints_tau_g_and_m_at_a_configuration() {
    let zeros = "0,0,0,0,0,0";
    let out = run(&[
        "eval",
        "puma560",
        "--dynamics",
        "--theta",
        zeros,
        "--rate",
        zeros,
        "--accel",
        zeros,
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // M₁₁ holds the rotor's G² Jm = 0.784029968642: Robotics Toolbox's p560.inertia(qz) is
    // 3.9611261 there. F is 0 at rest.
    assert!(text.starts_with("τ = [0, 37.48366665, 0.24892875, 0, 0, 0]\nG = [0, 37.48366665, 0.24892875, 0, 0, 0]\nC q̇ = [0, 0, 0, 0, 0, 0]\nF = [0, 0, 0, 0, 0, 0]\nM = [3.961126104267, "), "{text}");
    // The values agree with the library's closed form at another point.
    let mech = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let out = run(&[
        "eval",
        "puma560",
        "--dynamics",
        "--theta",
        "0.3,-0.2,0.5,0.1,0.7,-0.4",
        "--rate",
        "1,-0.5,0.25,2,0,1",
        "--accel",
        "0.5,1,-1,0,2,0.5",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let point = Point {
        q: vec![0.3, -0.2, 0.5, 0.1, 0.7, -0.4],
        rates: vec![1.0, -0.5, 0.25, 2.0, 0.0, 1.0],
        accels: vec![0.5, 1.0, -1.0, 0.0, 2.0, 0.5],
        symbols: Default::default(),
    };
    let reference = reference::inverse_dynamics(&mech, &point);
    let tau_line = text.lines().next().unwrap();
    let printed: Vec<f64> = tau_line
        .trim_start_matches("τ = [")
        .trim_end_matches(']')
        .split(", ")
        .map(|x| x.replace('−', "-").parse().unwrap())
        .collect();
    for (a, b) in printed.iter().zip(&reference.torque) {
        assert!((a - b).abs() < 1e-6, "eval τ {a}, reference {b}");
    }
    // A symbolic model needs every parameter.
    let out = run(&[
        "eval",
        "planar-3r",
        "--dynamics",
        "--theta",
        "0,0,0",
        "--rate",
        "0,0,0",
        "--accel",
        "0,0,0",
        "--set",
        "L1=1",
        "--set",
        "L2=1",
        "--set",
        "L3=1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            == "error: `g`, a parameter the file does not give, has no value: add --set g=VALUE\n",
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // --accel belongs to --dynamics.
    let out = run(&[
        "eval", "puma560", "--theta", zeros, "--rate", zeros, "--accel", zeros,
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_one_link_mechanism_is_one_link_in_every_header() {
    let mech = common::load_str("gravity = [0, 0, \"-g0\"]\n[[link]]\nalpha = 0\na = 1\n");
    for quantity in [
        dhomega::command::Quantity::Dynamics,
        dhomega::command::Quantity::Jacobian,
        dhomega::command::Quantity::MassMatrix,
        dhomega::command::Quantity::AngularVelocity,
    ] {
        for format in [
            dhomega::render::Format::Text,
            dhomega::render::Format::Latex,
        ] {
            let text = dhomega::command::derive(
                &mech,
                &dhomega::command::DeriveOptions {
                    quantity,
                    format,
                    style: dhomega::render::Style {
                        document: if format == dhomega::render::Format::Latex {
                            dhomega::render::Document::Standalone
                        } else {
                            dhomega::render::Document::Equations
                        },
                        ..Default::default()
                    },
                    ..Default::default()
                },
            );
            let text = text.unwrap();
            assert!(!text.contains("1 links"), "{quantity:?} {format}: {text}");
            assert!(text.contains("1 link"), "{quantity:?} {format}: {text}");
        }
    }
}

/// One revolute joint has no Coriolis term: its section says `C₁₁ = 0` instead of a
/// heading over nothing, in every format (a heading with no entry under it reads as lost
/// output).
#[test]
fn a_coriolis_matrix_that_is_zero_prints_its_first_entry_as_zero() {
    let dir = std::env::temp_dir().join(format!("dhomega-zero-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("one.toml");
    std::fs::write(
        &file,
        "name = \"one\"\n[[link]]\nalpha = 0\na = 1\nmass = 2\ncom = [-0.5, 0, 0]\n\
         inertia = { ixx = 0, iyy = 0, izz = 1, about = \"com\" }\n",
    )
    .unwrap();
    let path = file.to_str().unwrap();
    for (format, line) in [
        ("text", "C₁₁ = 0"),
        ("ascii", "C1_1 = 0"),
        ("latex", "C_{1,1} &= 0"),
    ] {
        let out = run(&["derive", path, "--dynamics", "--format", format]);
        assert_eq!(out.status.code(), Some(0), "{format}");
        let text = String::from_utf8(out.stdout).unwrap();
        let at = text.find("Coriolis").expect("a Coriolis section");
        let gravity = text[at..].find("ravity").unwrap() + at;
        assert!(
            text[at..gravity].contains(line),
            "{format}: no `{line}` under the Coriolis heading:\n{text}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
/// The general algorithm that `ops --dynamics` counts as the baseline computes τ: on every
/// modified-convention mechanism (its frames are the ones Craig's equations use), fed the
/// 4×4 reference's rotations and steps, it returns the reference's τ.
#[test]
fn the_counted_dense_newton_euler_baseline_computes_the_reference_tau() {
    use dhomega::mechanism::{Convention, JointKind};
    use dhomega::ops::{DenseLink, dense_rnea};
    let mut rng = Rng(61);
    let mut checked = 0;
    for (name, mech) in mechanisms() {
        if mech.convention() != Convention::Modified {
            continue;
        }
        let point = random_dynamics_point(&mech, &mut rng);
        let links: Vec<DenseLink> = (1..=mech.len())
            .map(|j| {
                let a = dhomega::numeric::transform(&mech, j, &point);
                let (mass, com, inertia) = reference::parameters(&mech, j, &point);
                DenseLink {
                    rotation: std::array::from_fn(|r| std::array::from_fn(|c| a[r][c])),
                    step: [a[0][3], a[1][3], a[2][3]],
                    com,
                    mass,
                    inertia,
                    prismatic: mech.link(j).joint == JointKind::Prismatic,
                }
            })
            .collect();
        let (tau, counts) = dense_rnea(
            &links,
            &point.rates,
            &point.accels,
            reference::gravity(&mech, &point),
        );
        let want = reference::inverse_dynamics(&mech, &point).torque;
        let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (j, (g, w)) in tau.iter().zip(&want).enumerate() {
            assert!(close(*g, *w, scale), "{name}: τ[{j}] {g} vs {w}");
        }
        assert!(counts.iter().all(|c| c.mul > 0));
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} modified mechanisms");
}

/// The numeric rank of Y: Gaussian elimination with partial pivoting on Y stacked at
/// `points` random configurations (rates and accelerations too, a quarter of the rates 0),
/// relative tolerance 1e-9.
fn numeric_rank(mech: &Mechanism, y: &[Vec<Poly>], points: usize, rng: &mut Rng) -> usize {
    let cols = y[0].len();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    // One value per symbol (a length, gravity) for all the points: the rank is that of one
    // mechanism's regressor, over its configurations.
    let symbols = random_dynamics_point(mech, rng).symbols;
    for k in 0..points {
        let mut point = random_dynamics_point(mech, rng);
        point.symbols = symbols.clone();
        // Some joints at rest: there sgn² is 0, which tells a Coulomb friction of each
        // direction from a constant (a prismatic joint's gravity) that motion alone does not.
        for (j, rate) in point.rates.iter_mut().enumerate() {
            if (j + k) % 4 == 0 {
                *rate = 0.0;
            }
        }
        for row in y {
            rows.push(row.iter().map(|p| eval(mech, p, &point)).collect());
        }
    }
    let scale = rows.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut rank = 0;
    for c in 0..cols {
        let Some(pivot) =
            (rank..rows.len()).max_by(|&a, &b| rows[a][c].abs().total_cmp(&rows[b][c].abs()))
        else {
            break;
        };
        if rows[pivot][c].abs() <= 1e-9 * scale {
            continue;
        }
        rows.swap(rank, pivot);
        let p = rows[rank].clone();
        for row in rows.iter_mut().skip(rank + 1) {
            let f = row[c] / p[c];
            for k in c..cols {
                row[k] -= f * p[k];
            }
        }
        rank += 1;
    }
    rank
}

/// The base parameters: Y_b β = τ exactly (τ derived with every barycentric parameter an
/// atom), each β_k is its own column's parameter plus regrouped ones, there are as many as
/// the numeric rank of the full regressor (at random values of any symbolic length too), and
/// the counts known for the planar 3R (7) and the PUMA 560 (36) come out, with numbers and
/// with symbolic lengths.
#[test]
fn base_parameters_regroup_tau_exactly_and_are_as_many_as_the_regressors_rank() {
    use dhomega::derive::dynamics::{base_parameters, lagrange_with, regressor};
    use dhomega::derive::inertial::Barycentric;
    let planar =
        "[[link]]\nalpha = 0\na = 1\n[[link]]\nalpha = 0\na = 0.5\n[[link]]\nalpha = 0\na = 0.25\n";
    let mut cases: Vec<(String, Mechanism, Option<usize>)> = vec![
        ("planar 3R".to_owned(), common::load_str(planar), Some(7)),
        (
            "puma560, rigid bodies".to_owned(),
            common::load_path(&common::root().join("mechanisms/puma560.toml"))
                .without_drive_train(),
            Some(36),
        ),
        // With Robotics Toolbox's drive train: Ia, Fv, Fs⁺, Fs⁻ of every joint, two rotor
        // inertias regrouped into their links' parameters (Ia₁ into YY₁'s β).
        (
            "puma560".to_owned(),
            common::load_path(&common::root().join("mechanisms/puma560.toml")),
            Some(58),
        ),
        (
            "stanford-arm".to_owned(),
            common::load_path(&common::root().join("mechanisms/stanford-arm.toml")),
            None,
        ),
        // Symbolic lengths: the planar 3R's L₁, L₂, L₃ and Craig's a₂, a₃, d₃, d₄.
        (
            "planar-3r, symbolic lengths".to_owned(),
            common::load_path(&common::root().join("mechanisms/planar-3r.toml")),
            Some(7),
        ),
        (
            "puma560-craig, symbolic lengths".to_owned(),
            common::load_path(&common::root().join("mechanisms/puma560-craig.toml")),
            Some(36),
        ),
    ];
    let mut rng = Rng(77);
    let mut refused = 0;
    for k in 0..48 {
        let text = common::random_dynamic_file(&mut rng, 2 + k % 3);
        cases.push((
            format!("random {k}:\n{text}"),
            common::load_str(&text),
            None,
        ));
    }
    // Drive trains on random arms (symbolic drive values stay out: the base parameters take
    // numbers).
    let mut drives = Rng(7729);
    for k in 0..8 {
        let arm = common::random_numeric_dynamic_file(&mut drives, 2 + k % 3);
        let text = common::with_random_drives(&mut drives, &arm, false);
        cases.push((
            format!("driven {k}:\n{text}"),
            common::load_str(&text),
            None,
        ));
    }
    let mut checked = 0;
    let mut symbolic = 0;
    for (name, mech, count) in cases {
        let n = mech.len();
        let b = match base_parameters(&mech, MAX_TERMS) {
            Ok(b) => b,
            Err(dhomega::derive::DeriveError::BaseParametersNeedNumbers { .. }) => {
                assert!(count.is_none(), "{name} was refused");
                refused += 1;
                continue;
            }
            Err(e) => panic!("{name}: {e}"),
        };
        checked += 1;
        if !b.lengths.is_empty() {
            symbolic += 1;
        }
        if let Some(count) = count {
            assert_eq!(b.columns.len(), count, "{name}");
        }
        let atoms: Vec<Barycentric> = (1..=n as u32)
            .map(|j| Barycentric::atoms(j).unwrap())
            .collect();
        let mut tau = lagrange_with(&mech, &atoms, MAX_TERMS).unwrap().torque;
        // The drive trains' terms, their parameters atoms too.
        for (j, t) in tau.iter_mut().enumerate() {
            let columns = dhomega::derive::drive::parameter_columns(&mech, j + 1);
            *t = t
                .add(&dhomega::derive::drive::as_atoms(j + 1, &columns).unwrap())
                .unwrap();
        }
        for (k, t) in tau.iter().enumerate() {
            let mut sum = Poly::zero();
            for (y, beta) in b.y[k].iter().zip(&b.parameters) {
                sum = sum.add(&y.mul(beta).unwrap()).unwrap();
            }
            assert!(
                sum.trig_eq(t).unwrap(),
                "{name}: Y_b β ≠ τ at joint {}",
                k + 1
            );
        }
        for (column, beta) in b.columns.iter().zip(&b.parameters) {
            let own = beta
                .terms()
                .find(|t| t.factors().collect::<Vec<_>>() == [(*column, 1)]);
            assert_eq!(
                own.map(|t| t.coef()),
                Some(dhomega::algebra::Rational::ONE),
                "{name}"
            );
        }
        let full = regressor(&mech, MAX_TERMS).unwrap();
        assert_eq!(
            numeric_rank(&mech, &full.y, 16, &mut rng),
            b.columns.len(),
            "{name}: the numeric rank of Y"
        );
        assert_eq!(
            numeric_rank(&mech, &b.y, 16, &mut rng),
            b.columns.len(),
            "{name}: Y_b has dependent columns"
        );
    }
    assert!(
        checked >= 6 && refused >= 1 && symbolic >= 5,
        "{checked} checked ({symbolic} with symbolic lengths), {refused} refused"
    );
}

/// The grouping rules the nested form applies (a revolute link's m, MZ and YY carried to the
/// link before, a prismatic link's inertia, the first link reduced to ZZ): Lagrange's τ from
/// the grouped parameters is τ from the file's, on random all-number mechanisms (both
/// conventions, prismatic joints, gravity along and across the first axis) and the shipped
/// arms; and with every parameter a symbol the rules leave exactly as many non-zero
/// parameters as the exact elimination's base set has.
#[test]
fn grouped_parameters_give_lagranges_tau_and_are_as_many_as_the_base_parameters() {
    use dhomega::derive::dynamics::{base_parameters, lagrange_with};
    use dhomega::derive::inertial::Barycentric;
    use dhomega::derive::regroup::{grouped, grouped_from};
    let strip = without_inertial_data;
    let mut cases: Vec<(String, Mechanism, bool)> = vec![
        (
            "puma560".to_owned(),
            common::load_path(&common::root().join("mechanisms/puma560.toml"))
                .without_drive_train(),
            true,
        ),
        (
            "franka-panda".to_owned(),
            common::load_path(&common::root().join("mechanisms/franka-panda.toml")),
            true,
        ),
        ("symbolic puma560".to_owned(), strip("puma560.toml"), true),
        (
            "symbolic franka-panda".to_owned(),
            strip("franka-panda.toml"),
            false,
        ),
        (
            "symbolic stanford-arm".to_owned(),
            strip("stanford-arm.toml"),
            true,
        ),
    ];
    let mut rng = Rng(4242);
    for k in 0..16 {
        let text = common::random_numeric_dynamic_file(&mut rng, 1 + k % 5);
        cases.push((
            format!("random numeric {k}:\n{text}"),
            common::load_str(&text),
            true,
        ));
    }
    let mut numeric = 0;
    for (name, mech, check_tau) in cases {
        let g = grouped(&mech).unwrap();
        let values: Vec<Poly> = g.iter().flat_map(|l| l.values()).collect();
        if values.iter().all(|v| v.as_constant().is_some()) {
            numeric += 1;
        } else {
            // From the barycentric parameters as atoms, every grouped value is linear in
            // them: the rank of those linear forms is how many parameters are left.
            let atoms: Vec<Barycentric> = (1..=mech.len() as u32)
                .map(|j| Barycentric::atoms(j).unwrap())
                .collect();
            let forms: Vec<Poly> = grouped_from(&mech, atoms)
                .unwrap()
                .iter()
                .flat_map(|l| l.values())
                .collect();
            let base = base_parameters(&mech, MAX_TERMS).unwrap();
            assert_eq!(
                linear_rank(&forms),
                base.columns.len(),
                "{name}: grouped vs base"
            );
        }
        if check_tau {
            let want = lagrange(&mech, MAX_TERMS).unwrap().torque;
            let got = lagrange_with(&mech, &g, MAX_TERMS).unwrap().torque;
            for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                assert!(
                    a.trig_eq(b).unwrap(),
                    "{name}: τ{} differs once grouped",
                    k + 1
                );
            }
        }
    }
    assert_eq!(numeric, 18, "every all-number case groups into numbers");
}

/// The rank of linear forms (each term one atom to the first power), by exact elimination.
fn linear_rank(forms: &[Poly]) -> usize {
    use dhomega::algebra::{Atom, Rational};
    use std::collections::BTreeMap;
    let mut basis: Vec<(Atom, BTreeMap<Atom, Rational>)> = Vec::new();
    for f in forms {
        let mut v: BTreeMap<Atom, Rational> = f
            .terms()
            .map(|t| {
                let factors: Vec<_> = t.factors().collect();
                assert!(factors.len() == 1 && factors[0].1 == 1, "not linear: {f:?}");
                (factors[0].0, t.coef())
            })
            .collect();
        for (pivot, w) in &basis {
            if let Some(x) = v.get(pivot).cloned() {
                let k = x.checked_div(w[pivot].clone()).unwrap();
                for (a, y) in w {
                    let e = v.entry(*a).or_insert(Rational::ZERO);
                    *e = e.checked_sub(y.checked_mul(&k).unwrap()).unwrap();
                }
                v.retain(|_, x| !x.is_zero());
            }
        }
        if let Some(&pivot) = v.keys().next() {
            basis.push((pivot, v));
        }
    }
    basis.len()
}

/// A shipped mechanism with its inertial data and gravity left out: every inertial
/// parameter a symbol (m1, xc1, Ixx1, …) and g symbolic.
fn without_inertial_data(name: &str) -> Mechanism {
    let text = std::fs::read_to_string(common::root().join("mechanisms").join(name)).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| {
            !["mass", "com", "inertia", "gravity"]
                .iter()
                .any(|k| l.starts_with(k))
        })
        .collect();
    common::load_str(&kept.join("\n")).without_drive_train()
}

/// Issue 13's bound on the generated code: `inverse_dynamics` (the nested Newton–Euler
/// program, what runs at every call) takes at most half the multiplications and half the
/// additions of the general algorithm on dense rotations, vectors and inertias, counted the
/// same way, for the PUMA 560 and the Panda, with their numbers and with symbols.
#[test]
fn generated_inverse_dynamics_takes_at_most_half_the_dense_algorithms_operations() {
    for name in ["puma560.toml", "franka-panda.toml"] {
        for symbolic in [false, true] {
            let mech = if symbolic {
                without_inertial_data(name)
            } else {
                common::load_path(&common::root().join("mechanisms").join(name))
                    .without_drive_train()
            };
            let counts = dhomega::ops::dynamics_counts(&mech, MAX_TERMS).unwrap();
            let total = |c: &[dhomega::ops::Count]| {
                c.iter()
                    .fold((0, 0), |(mul, add), c| (mul + c.mul, add + c.add))
            };
            let (mul, add) = total(&counts.inverse_dynamics);
            let (dense_mul, dense_add) = total(&counts.dense);
            assert!(
                2 * mul <= dense_mul && 2 * add <= dense_add,
                "{name} (symbolic: {symbolic}): {mul}/{add} against the dense {dense_mul}/{dense_add}"
            );
        }
    }
}

/// The worst of |closed − reference| over pairs, relative to 1 + the largest reference value.
fn worst_relative(pairs: &[(f64, f64)]) -> f64 {
    let scale = 1.0 + pairs.iter().fold(0.0f64, |m, (_, r)| m.max(r.abs()));
    pairs
        .iter()
        .fold(0.0f64, |m, (x, r)| m.max((x - r).abs() / scale))
}

/// One full-precision arm against the floating-point reference, quantity by quantity, at
/// 1e-12 relative: positions (base rotation, origin, centre of mass) against the 4×4
/// products; ω, v and v̄ (link and base frame) against the joint axes' Jacobians; M, C q̇,
/// G, τ, T and V against Kane's equations; Y π and Y_b β against Kane's τ. Returns whether
/// the base parameters were derived (they need quarter-turn twists).
fn check_full_precision_arm(name: &str, mech: &Mechanism, rng: &mut Rng) -> bool {
    use dhomega::derive::dynamics::{base_parameters, regressor};
    use dhomega::derive::inertial::{Barycentric, inertial};
    use dhomega::derive::kinematics::{base_velocities, placements, velocities};
    const TOLERANCE: f64 = 1e-12;
    let n = mech.len();
    let d = lagrange(mech, MAX_TERMS).unwrap_or_else(|e| panic!("{name}: {e}"));
    let placed = placements(mech, n, MAX_TERMS).unwrap();
    let motions = velocities(mech, n, MAX_TERMS).unwrap();
    let base = base_velocities(mech, &motions, MAX_TERMS).unwrap();
    let y = regressor(mech, MAX_TERMS).unwrap();
    let pi: Vec<f64> = (1..=n)
        .flat_map(|j| inertial(mech, j).unwrap().barycentric().values())
        .map(|p| p.eval(|_| f64::NAN))
        .collect();
    let based = match base_parameters(mech, MAX_TERMS) {
        Ok(b) => Some(b),
        Err(dhomega::derive::DeriveError::BaseParametersNeedNumbers { .. }) => None,
        Err(e) => panic!("{name}: {e}"),
    };
    // β in the file's barycentric values: each atom of Barycentric::atoms(j) is π's entry.
    let atoms: Vec<dhomega::algebra::Atom> = (1..=n as u32)
        .flat_map(|j| Barycentric::atoms(j).unwrap().values())
        .map(|p| p.atoms()[0])
        .collect();
    let beta: Vec<f64> = based.as_ref().map_or_else(Vec::new, |b| {
        b.parameters
            .iter()
            .map(|p| p.eval(|a| pi[atoms.iter().position(|&x| x == a).unwrap()]))
            .collect()
    });
    let check = |what: &str, pairs: Vec<(f64, f64)>| {
        let worst = worst_relative(&pairs);
        assert!(
            worst <= TOLERANCE,
            "{name}: {what} off by {worst:e}: {pairs:?}"
        );
    };
    for _ in 0..2 {
        let point = random_dynamics_point(mech, rng);
        let value = |p: &Poly| eval(mech, p, &point);
        let frames = reference::frames(mech, &point);
        let coms = reference::centres_of_mass(mech, &point);
        let mut positions = Vec::new();
        for (i, p) in placed.iter().enumerate() {
            for r in 0..3 {
                positions.push((value(&p.origin[r]), frames[i + 1][r][3]));
                positions.push((value(&p.com[r]), coms[i][r]));
                for (entry, reference) in p.base_rotation[r].iter().zip(&frames[i + 1][r]) {
                    positions.push((value(entry), *reference));
                }
            }
        }
        check("positions", positions);
        let moving = reference::link_velocities(mech, &point);
        let (mut own, mut in_base) = (Vec::new(), Vec::new());
        for (i, (m, (_, v, vc))) in motions.iter().zip(&base).enumerate() {
            let r = &frames[i + 1];
            // The reference's base-frame vectors in link frame i: R_{0,i}ᵀ x.
            let own_frame = |x: [f64; 3]| -> [f64; 3] {
                std::array::from_fn(|c| (0..3).map(|k| r[k][c] * x[k]).sum())
            };
            let (w, o, c) = (
                own_frame(moving[i].omega),
                own_frame(moving[i].origin),
                own_frame(moving[i].com),
            );
            for k in 0..3 {
                own.extend([
                    (value(&m.omega[k]), w[k]),
                    (value(&m.velocity[k]), o[k]),
                    (value(&m.com_velocity[k]), c[k]),
                ]);
                in_base.extend([
                    (value(&v[k]), moving[i].origin[k]),
                    (value(&vc[k]), moving[i].com[k]),
                ]);
            }
        }
        check("ω, v and v̄ in the link frames", own);
        check("v and v̄ in the base frame", in_base);
        let r = reference::kane(mech, &point);
        let mut dynamics = vec![
            (value(&d.kinetic), r.kinetic),
            (value(&d.potential), r.potential),
        ];
        for j in 0..n {
            let cq: f64 = (0..n)
                .map(|k| value(&d.coriolis[j][k]) * point.rates[k])
                .sum();
            dynamics.extend([
                (value(&d.torque[j]), r.torque[j]),
                (value(&d.gravity[j]), r.gravity[j]),
                (cq, r.coriolis[j]),
            ]);
            dynamics.extend((0..n).map(|k| (value(&d.mass[j][k]), r.mass[j][k])));
        }
        check("M, C q̇, G, τ, T and V", dynamics);
        let y_pi: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let row = y.y[k].iter().zip(&pi).map(|(p, x)| value(p) * x).sum();
                (row, r.torque[k])
            })
            .collect();
        check("Y π", y_pi);
        if let Some(b) = &based {
            let yb_beta: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let row = b.y[k].iter().zip(&beta).map(|(p, x)| value(p) * x).sum();
                    (row, r.torque[k])
                })
                .collect();
            check("Y_b β", yb_beta);
        }
    }
    if let Some(b) = &based {
        assert_eq!(
            numeric_rank(mech, &y.y, 8, rng),
            b.columns.len(),
            "{name}: the base parameters are as many as the regressor's rank"
        );
    }
    // The nested Newton–Euler programs (what codegen writes) give Lagrange's τ, G and M,
    // and compiled to doubles the same numbers.
    use dhomega::derive::rnea::{Function, program};
    let point = random_dynamics_point(mech, rng);
    for (f, closed) in [
        (Function::InverseDynamics, d.torque.clone()),
        (Function::Gravity, d.gravity.clone()),
        (
            Function::MassMatrix,
            d.mass.iter().flatten().cloned().collect(),
        ),
    ] {
        let p = program(mech, f, MAX_TERMS).unwrap();
        let nested = p.eval(|a| point.atom(mech, a));
        // Compiled once for many points, it computes the same doubles.
        let compiled = p.compile();
        let atoms: Vec<f64> = compiled
            .atoms()
            .iter()
            .map(|&a| point.atom(mech, a))
            .collect();
        assert_eq!(compiled.eval(&atoms), nested, "{name}: {f:?} compiled");
        let pairs: Vec<(f64, f64)> = closed
            .iter()
            .map(|p| eval(mech, p, &point))
            .zip(nested)
            .collect();
        check(&format!("{f:?}, nested against closed"), pairs);
    }
    let v = dhomega::verify::verify_dynamics(
        mech,
        dhomega::verify::VerifyOptions {
            samples: 2,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(v.passed(), "{name}: verify --dynamics failed");
    based.is_some()
}

/// Issue 27: random arms of 2 to 7 links, standard and modified, prismatic joints, with
/// every number a 17-digit double (CAD precision, far past what 128-bit fractions hold):
/// positions, ω, v, v̄, M, C, G, τ, T, V, the regressor and the base parameters agree with
/// the floating-point reference to 1e-12 ([`check_full_precision_arm`]), the nested
/// programs with the closed forms, and `verify --dynamics` passes. Half the arms have
/// quarter-turn twists, so that their base parameters are derived too (the 7-link one has
/// only those: with general twists it takes minutes in the test profile).
#[test]
fn full_precision_arms_agree_with_the_floating_point_reference() {
    let mut rng = Rng(1727);
    let (mut big, mut based, mut arms) = (0, 0, 0);
    for links in 2u64..=7 {
        // A 7-link arm with general twists takes seconds in a release build but minutes
        // in the test profile: the seventh link is tried with quarter turns only.
        let kinds: &[bool] = if links == 7 { &[true] } else { &[false, true] };
        for &quarter_turns in kinds {
            let text = match quarter_turns {
                false => common::random_full_precision_dynamic_file(&mut rng, links),
                true => common::random_full_precision_quarter_turn_file(&mut rng, links),
            };
            let name = format!("full precision, {links} links:\n{text}");
            let mech = common::load_str(&text);
            let d = lagrange(&mech, MAX_TERMS).unwrap();
            big += usize::from(
                d.torque
                    .iter()
                    .any(|p| p.terms().any(|t| t.coef().is_big())),
            );
            based += usize::from(check_full_precision_arm(&name, &mech, &mut rng));
            arms += 1;
        }
    }
    assert!(
        big >= arms - 1 && based >= 6,
        "{big} of {arms} arms needed coefficients past 128 bits, {based} had base parameters"
    );
}

/// The two routes of the floating-point reference agree: Kane's equations with the
/// Jacobians' time derivatives (nothing differenced) give the central differences' C q̇, G
/// and τ to their accuracy, and the closed forms' to 1e-12, on the shipped mechanisms and
/// random ones (both conventions, prismatic joints, symbols and numbers).
#[test]
fn kanes_equations_give_the_differences_c_g_and_tau_and_the_closed_forms_to_rounding() {
    let mut rng = Rng(2712);
    for (name, mech) in mechanisms() {
        let d = lagrange(&mech, MAX_TERMS).unwrap();
        let n = mech.len();
        for _ in 0..2 {
            let point = random_dynamics_point(&mech, &mut rng);
            let (exact, differences) = (
                reference::kane(&mech, &point),
                reference::inverse_dynamics(&mech, &point),
            );
            let scale = 1.0
                + [&exact.torque, &exact.gravity, &exact.coriolis]
                    .iter()
                    .flat_map(|v| v.iter())
                    .chain(exact.mass.iter().flatten())
                    .fold(0.0f64, |m, x| m.max(x.abs()));
            for j in 0..n {
                let cq: f64 = (0..n)
                    .map(|k| eval(&mech, &d.coriolis[j][k], &point) * point.rates[k])
                    .sum();
                for (what, closed, kane, differenced) in [
                    (
                        "τ",
                        eval(&mech, &d.torque[j], &point),
                        exact.torque[j],
                        differences.torque[j],
                    ),
                    (
                        "G",
                        eval(&mech, &d.gravity[j], &point),
                        exact.gravity[j],
                        differences.gravity[j],
                    ),
                    ("C q̇", cq, exact.coriolis[j], differences.coriolis[j]),
                ] {
                    assert!(
                        (closed - kane).abs() <= 1e-12 * scale,
                        "{name}: {what}[{j}] closed {closed}, Kane {kane}"
                    );
                    assert!(
                        (differenced - kane).abs() <= 1e-6 * scale,
                        "{name}: {what}[{j}] differences {differenced}, Kane {kane}"
                    );
                }
            }
        }
    }
}

/// Issue 30, item 2: `--parts` picks what `--dynamics` prints. By default text, LaTeX and
/// Markdown print M, C, G (and F) with τ by reference to them, ASCII and JSON every part;
/// `--parts G` prints G alone; an unknown part and `--parts` without `--dynamics` are refused.
#[test]
fn parts_pick_what_the_equations_of_motion_print() {
    let text = |args: &[&str]| {
        let out = run(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let paper = text(&["derive", "planar-3r", "--dynamics", "--width", "0"]);
    for (part, shown) in [
        ("\nM₁₁ = ", true),
        ("\nC₁₁ = ", true),
        ("\nG₁ = ", true),
        ("\nτ₁ = ", false),
        ("\nT = ", false),
        ("\nV = ", false),
        (
            "\nthe joint forces and torques: τ = M(q) q̈ + C(q, q̇) q̇ + G(q), with M, C and G above (--parts tau prints τ expanded)\n",
            true,
        ),
    ] {
        assert_eq!(paper.contains(part), shown, "{part:?} in\n{paper}");
    }
    let all = text(&["derive", "planar-3r", "--dynamics", "--parts", "all"]);
    assert!(all.contains("\nτ₁ = ") && all.contains("\nT = ") && !all.contains("--parts tau"));
    let g = text(&["derive", "planar-3r", "--dynamics", "--parts", "G"]);
    assert!(g.contains("\nG₁ = ") && !g.contains("\nM₁₁ = ") && !g.contains("--parts tau"));
    let tau = text(&["derive", "planar-3r", "--dynamics", "--parts", "τ,M"]);
    assert!(tau.contains("\nτ₁ = ") && tau.contains("\nM₁₁ = ") && !tau.contains("\nG₁ = "));
    // Programs read every part.
    let json = text(&["derive", "planar-3r", "--dynamics", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let keys: Vec<&str> = v["sections"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["key"].as_str().unwrap())
        .collect();
    assert_eq!(
        keys,
        ["energy", "mass_matrix", "coriolis", "gravity", "torque"]
    );
    let ascii = text(&["derive", "planar-3r", "--dynamics", "--format", "ascii"]);
    assert!(ascii.contains("\ntau1 = "), "{ascii}");
    // LaTeX: τ as one labelled equation.
    let latex = text(&["derive", "planar-3r", "--dynamics", "--format", "latex"]);
    assert!(latex.contains("\\begin{equation}\n\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + G(q) \\label{eq:planar-3r:tau}\n\\end{equation}\n"), "{latex}");
    for (args, stderr) in [
        (
            &["derive", "planar-3r", "--dynamics", "--parts", "M,Q"][..],
            "error: invalid value 'M,Q' for '--parts <LIST>': unknown part \"Q\": the parts are M, C, G, F, tau, T and V (or all), separated by commas\n\nFor more information, try '--help'.\n",
        ),
        (
            &["derive", "planar-3r", "--energy", "--parts", "M"][..],
            "error: --parts cannot be used with --energy: the parts are those of the equations of motion: add --dynamics\n",
        ),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
        assert_eq!(String::from_utf8_lossy(&out.stderr), stderr, "{args:?}");
    }
}

/// Issue 30, item 5: `--digits N` prints every coefficient rounded to N significant digits,
/// and says so in the first line and the legend; the rounded equations read back (ASCII)
/// within the rounding of the exact ones at random configurations; the default stays exact.
#[test]
fn digits_round_the_coefficients_and_say_so() {
    let text = |args: &[&str]| {
        let out = run(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let four = text(&[
        "derive",
        "puma560",
        "--dynamics",
        "--digits",
        "4",
        "--links",
        "2",
        "--width",
        "0",
    ]);
    assert!(
        four.starts_with("PUMA 560 (Corke): equations of motion by Lagrange's equations, τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇), the drive train included (standard DH, 6 links, coefficients rounded to 4 significant digits)\n"),
        "{four}"
    );
    assert!(
        four.contains("\nM₂₂ = 4.432 − 0.7698 s₃ − 0.002487 s₃ c₅ + 0.02191 c₃ − 0.002487 c₃ c₄ s₅ − 0.0001 s₄² − 0.0002022 s₄² s₅² − 0.0001169 c₄ s₅ + 0.002487 c₅\n"),
        "{four}"
    );
    assert!(
        four.contains(
            "the equations' coefficients are rounded to 4 significant digits (--digits 4)"
        )
    );
    let exact = text(&[
        "derive",
        "puma560",
        "--dynamics",
        "--links",
        "2",
        "--width",
        "0",
    ]);
    assert!(exact.contains("\nM₂₂ = 4.4322210775 − 0.769752588 s₃") && !exact.contains("rounded"));
    // ASCII at 6 digits: each entry within 1e-5 (relative to its terms) of the exact one.
    let mech = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let d = lagrange(&mech, dhomega::derive::DEFAULT_MAX_TERMS).unwrap();
    let ascii = text(&[
        "derive",
        "puma560",
        "--dynamics",
        "--digits",
        "6",
        "--format",
        "ascii",
        "--no-compact",
    ]);
    let mut rng = Rng(0xd161);
    let mut checked = 0;
    for line in ascii.lines() {
        let Some((name, value)) = line.split_once(" = ") else {
            continue;
        };
        let Some(index) = name.strip_prefix("G") else {
            continue;
        };
        let Ok(j) = index.parse::<usize>() else {
            continue;
        };
        let rounded: Poly = value.parse().unwrap();
        for (coef, _) in rounded.terms().map(|t| (t.coef(), ())) {
            let digits = coef
                .decimal_text()
                .unwrap()
                .trim_start_matches(['-', '0', '.'])
                .replace('.', "")
                .trim_end_matches('0')
                .len();
            assert!(digits <= 6, "{coef:?} in {line}");
        }
        for _ in 0..5 {
            let point = common::random_point(&mech, &mut rng);
            let (a, b) = (
                eval(&mech, &rounded, &point),
                eval(&mech, &d.gravity[j - 1], &point),
            );
            let scale: f64 = d.gravity[j - 1]
                .terms()
                .map(|t| t.coef().to_f64().abs())
                .sum();
            assert!((a - b).abs() <= 1e-5 * scale, "G{j}: {a} against {b}");
        }
        checked += 1;
    }
    assert_eq!(checked, 6, "{ascii}");
}
