//! Issue 29's drive train: each joint's rotor inertia Ia on M's diagonal and friction
//! F(q̇) = Fv q̇ + Fs(q̇) in τ = M q̈ + C q̇ + G + F, against the floating-point reference
//! (Kane's equations on the 4×4 transforms, with the friction of the rate's direction taken
//! by a branch, as Robotics Toolbox does), the routes against each other, and the motor side
//! converted exactly.

mod common;

use common::Rng;
use dhomega::derive::{dynamics, rnea};
use dhomega::mechanism::Mechanism;
use dhomega::numeric::{self, Point, random_dynamics_point};

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + scale)
}

/// Random arms with inertial data and a random drive train on each joint (some symbolic).
fn driven_mechanisms() -> Vec<(String, Mechanism)> {
    let mut rng = Rng(2029);
    let mut out = Vec::new();
    for k in 0..20 {
        let arm = common::random_numeric_dynamic_file(&mut rng, 1 + k % 4);
        let text = common::with_random_drives(&mut rng, &arm, k % 2 == 0);
        out.push((text.clone(), common::load_str(&text)));
    }
    assert!(
        out.iter().filter(|(_, m)| m.has_drive_train()).count() >= 15,
        "too few drive trains"
    );
    out
}

/// A random point with some joints at rest (Coulomb friction 0 there) and some moving
/// either way.
fn point_with_rests(mech: &Mechanism, rng: &mut Rng, k: usize) -> Point {
    let mut point = random_dynamics_point(mech, rng);
    for (j, r) in point.rates.iter_mut().enumerate() {
        if (j + k) % 3 == 0 {
            *r = 0.0;
        }
    }
    point
}

#[test]
fn tau_m_q_dd_plus_c_q_d_plus_g_plus_f_equals_the_reference_at_rest_and_in_motion() {
    let mut rng = Rng(29);
    for (text, mech) in driven_mechanisms() {
        let n = mech.len();
        let d = dynamics::lagrange(&mech, usize::MAX).unwrap();
        let programs = rnea::programs(&mech, usize::MAX).unwrap();
        for k in 0..6 {
            let point = point_with_rests(&mech, &mut rng, k);
            let at = |p: &dhomega::algebra::Poly| p.eval(|a| point.atom(&mech, a));
            let r = numeric::dynamics::kane(&mech, &point);
            let scale = r
                .torque
                .iter()
                .chain(r.mass.iter().flatten())
                .fold(0.0f64, |m, x| m.max(x.abs()));
            let tau = programs.inverse_dynamics.eval(|a| point.atom(&mech, a));
            let mass = programs.mass_matrix.eval(|a| point.atom(&mech, a));
            let friction = programs.friction.eval(|a| point.atom(&mech, a));
            for j in 0..n {
                assert!(
                    close(at(&d.torque[j]), r.torque[j], scale),
                    "{text}\nτ{} at {:?}",
                    j + 1,
                    point.rates
                );
                assert!(
                    close(tau[j], r.torque[j], scale),
                    "{text}\nnested τ{}",
                    j + 1
                );
                assert!(
                    close(at(&d.friction[j]), r.friction[j], scale),
                    "{text}\nF{}",
                    j + 1
                );
                assert!(
                    close(friction[j], r.friction[j], scale),
                    "{text}\nnested F{}",
                    j + 1
                );
                for c in 0..n {
                    assert!(
                        close(at(&d.mass[j][c]), r.mass[j][c], scale),
                        "{text}\nM{}{}",
                        j + 1,
                        c + 1
                    );
                    assert!(
                        close(mass[j * n + c], r.mass[j][c], scale),
                        "{text}\nnested M{}{}",
                        j + 1,
                        c + 1
                    );
                }
            }
            assert!(close(at(&d.kinetic), r.kinetic, scale), "{text}\nT");
        }
    }
}

#[test]
fn lagrange_and_newton_euler_give_the_same_tau_with_the_drive_train_in_normal_form() {
    for (text, mech) in driven_mechanisms().into_iter().take(10) {
        let d = dynamics::lagrange(&mech, usize::MAX).unwrap();
        let ne = dynamics::newton_euler(&mech, usize::MAX).unwrap();
        for (j, (a, b)) in d.torque.iter().zip(&ne).enumerate() {
            assert!(a.trig_eq(b).unwrap(), "{text}\nτ{}", j + 1);
        }
        // T = ½ q̇ᵀ M q̇ (rotors included) equals the links' and rotors' energies.
        let t = dynamics::kinetic_energy(&mech, usize::MAX).unwrap();
        assert!(d.kinetic.trig_eq(&t).unwrap(), "{text}\nT");
    }
}

#[test]
fn a_file_without_a_drive_train_and_no_drive_train_give_the_rigid_bodies_equations() {
    // The same arm with and without drive trains: --no-drive-train's mechanism is the bare
    // arm's, and its M, C, G and τ are the rigid bodies' (F zero).
    let mut rng = Rng(290);
    for k in 0..6 {
        let arm = common::random_numeric_dynamic_file(&mut rng, 1 + k % 3);
        let bare = common::load_str(&arm);
        let driven = common::load_str(&common::with_random_drives(&mut rng, &arm, false));
        let stripped = driven.without_drive_train();
        let (a, b) = (
            dynamics::lagrange(&bare, usize::MAX).unwrap(),
            dynamics::lagrange(&stripped, usize::MAX).unwrap(),
        );
        assert_eq!(a, b, "{arm}");
        assert!(a.friction.iter().all(|f| f.is_zero()));
    }
}

#[test]
fn the_motor_side_converts_exactly_as_robotics_toolbox_refers_it_to_the_joint() {
    // The PUMA 560's joint 1 in Robotics Toolbox: Jm = 200e-6, G = -62.6111, B = 1.48e-3,
    // Tc = [0.395, -0.435]. Joint side: Ia = G² Jm, Fv = G² B, Fs = |G| Tc, exactly.
    let mech = common::load_str(
        "[[link]]\nalpha = 90\nmass = 0\ncom = [0, 0, 0]\ninertia = { ixx = 0, iyy = 0.35, izz = 0, about = \"com\" }\n[link.motor]\ninertia = 200e-6\ngear = -62.6111\nviscous = 1.48e-3\ncoulomb = [0.395, -0.435]\n",
    );
    let d = mech.link(1).drive.as_ref().unwrap();
    let text = |w: &Option<dhomega::mechanism::Written<dhomega::mechanism::InertiaValue>>| {
        w.as_ref().unwrap().text.clone()
    };
    assert_eq!(text(&d.rotor_inertia), "0.784029968642");
    assert_eq!(text(&d.viscous), "5.8018217679508");
    match d.coulomb.as_ref().unwrap() {
        dhomega::mechanism::Coulomb::Directed { positive, negative } => {
            assert_eq!(positive.text, "24.7313845");
            assert_eq!(negative.text, "-27.2358285");
        }
        other => panic!("{other:?}"),
    }
    // τ at q̇ > 0, q̇ = 0 and q̇ < 0: Ia q̈ + Fv q̇ + Tc± |G| (M₁₁ = 0.35 + Ia, no gravity).
    let programs = rnea::programs(&mech, usize::MAX).unwrap();
    for (rate, coulomb) in [(0.5, 24.7313845), (0.0, 0.0), (-0.5, -27.2358285)] {
        let point = Point {
            q: vec![0.3],
            rates: vec![rate],
            accels: vec![2.0],
            symbols: [("g".to_owned(), 9.81)].into_iter().collect(),
        };
        let tau = programs.inverse_dynamics.eval(|a| point.atom(&mech, a))[0];
        let expected = (0.35 + 0.784029968642) * 2.0 + 5.8018217679508 * rate + coulomb;
        assert!(
            (tau - expected).abs() < 1e-12,
            "q̇ = {rate}: {tau} against {expected}"
        );
    }
}

#[test]
fn derive_dynamics_prints_f_beside_g_and_the_drive_train_in_the_legend() {
    let text = "name = \"one driven link\"\n[[link]]\na = 0.5\nalpha = 0\nmass = 2\ncom = [-0.25, 0, 0]\ninertia = { ixx = 0, iyy = 0.01, izz = 0.04, about = \"com\" }\nrotor_inertia = 0.3\nviscous = \"fv\"\ncoulomb = [0.5, -0.25]\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arm.toml"), text).unwrap();
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let (code, out, err) = run(&[
        "derive",
        "arm.toml",
        "--dynamics",
        "--parts",
        "all",
        "--width",
        "0",
    ]);
    assert_eq!((code, err.as_str()), (Some(0), ""));
    // By default what a paper prints: M, C, G and F, τ by reference to them.
    let (_, paper, _) = run(&["derive", "arm.toml", "--dynamics", "--width", "0"]);
    assert!(
        paper.contains("\nthe joint forces and torques: τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇), with M, C, G and F above (--parts tau prints τ expanded)\n")
            && paper.contains("F₁ = Θ̇₁ fv")
            && !paper.contains("τ₁ =")
            && !paper.contains("T = "),
        "{paper}"
    );
    for line in [
        "one driven link: equations of motion by Lagrange's equations, τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇), the drive train included (standard DH, 1 link)\n",
        "the mass matrix M(q), symmetric: entries j ≤ k, the rotor inertias Ia_j on its diagonal:\nM₁₁ = 0.465\n",
        "the drive train's friction F(q̇) = Fv q̇ + Fs(q̇), viscous and Coulomb:\nF₁ = Θ̇₁ fv + 3/8 sgn(Θ̇₁) + 1/8 sgn(Θ̇₁)²\n",
        "the joint forces and torques τ = M q̈ + C q̇ + G + F:\nτ₁ = Θ̇₁ fv + 3/8 sgn(Θ̇₁) + 1/8 sgn(Θ̇₁)² + 0.465 Θ̈₁\n",
        "      joint 1's drive train: rotor inertia Ia₁ = 0.3 (in M₁₁), viscous friction Fv₁ = fv, Coulomb friction Fs₁⁺ = 1/2 while the rate is above 0 and Fs₁⁻ = −1/4 while it is below\n",
        "      sgn(Θ̇ⱼ): 1, 0 or −1 as Θ̇ⱼ is above, at or below 0",
    ] {
        assert!(out.contains(line), "{line}\n---\n{out}");
    }
    // ASCII is SymPy's: sign(dtheta1), 0 at rest.
    let (_, ascii, _) = run(&["derive", "arm.toml", "--dynamics", "--format", "ascii"]);
    assert!(
        ascii.contains("F1 = dtheta1*fv + 3/8*sign(dtheta1) + 1/8*sign(dtheta1)^2\n"),
        "{ascii}"
    );
    // LaTeX: \operatorname{sgn}.
    let (_, latex, _) = run(&["derive", "arm.toml", "--dynamics", "--format", "latex"]);
    assert!(latex.contains("F_{1} &= \\dot{\\Theta}_{1} \\mathrm{fv} + \\frac{3}{8} \\operatorname{sgn}(\\dot{\\Theta}_{1}) + \\frac{1}{8} \\operatorname{sgn}(\\dot{\\Theta}_{1})^{2}"), "{latex}");
    // Markdown: the legend's drive train line in its math, with no LaTeX paragraph command
    // (the standalone LaTeX document's legend is \sloppy as a whole).
    let (_, markdown, _) = run(&["derive", "arm.toml", "--dynamics", "--format", "markdown"]);
    assert!(
        markdown.contains("- joint 1's drive train: rotor inertia $I_{a, 1} = 0.3$ (in $M_{1,1}$)"),
        "{markdown}"
    );
    assert!(!markdown.contains("\\sloppy"), "{markdown}");
    let (_, standalone, _) = run(&[
        "derive",
        "arm.toml",
        "--dynamics",
        "--format",
        "latex",
        "--standalone",
    ]);
    assert!(
        standalone.contains("\\begin{itemize}\\sloppy\n")
            && standalone.contains("\\item joint 1's drive train: rotor inertia $I_{a, 1} = 0.3$"),
        "{standalone}"
    );
    // JSON: the friction section, sign factors.
    let (_, json, _) = run(&["derive", "arm.toml", "--dynamics", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let sections = v["sections"].as_array().unwrap();
    assert!(sections.iter().any(|s| s["key"] == "friction"), "{json}");
    assert!(json.contains("\"fn\": \"sign\""), "{json}");
    // --no-drive-train: the rigid bodies, no F.
    let (_, rigid, _) = run(&[
        "derive",
        "arm.toml",
        "--dynamics",
        "--no-drive-train",
        "--width",
        "0",
    ]);
    assert!(
        rigid.contains("τ = M(q) q̈ + C(q, q̇) q̇ + G(q) (standard DH"),
        "{rigid}"
    );
    assert!(!rigid.contains("sgn") && !rigid.contains("F₁"), "{rigid}");
    // eval --dynamics adds F; the regressor has the drive train's columns.
    let (code, eval, _) = run(&[
        "eval",
        "arm.toml",
        "--dynamics",
        "--theta",
        "0",
        "--rate",
        "-2",
        "--accel",
        "1",
        "--set",
        "fv=0.1",
        "--set",
        "g=9.81",
    ]);
    assert_eq!(code, Some(0));
    assert!(eval.contains("F = [−0.45]\n"), "{eval}");
    let (code, out, err) = run(&["derive", "arm.toml", "--regressor"]);
    assert_eq!((code, err.as_str()), (Some(0), ""));
    for line in [
        "∂τ₁/∂Ia₁ = Θ̈₁\n",
        "∂τ₁/∂Fv₁ = Θ̇₁\n",
        "∂τ₁/∂Fs₁⁺ = 1/2 sgn(Θ̇₁) + 1/2 sgn(Θ̇₁)²\n",
        "∂τ₁/∂Fs₁⁻ = −1/2 sgn(Θ̇₁) + 1/2 sgn(Θ̇₁)²\n",
    ] {
        assert!(out.contains(line), "{line}\n---\n{out}");
    }
    // One link about a vertical axis: Ia₁ enters τ as ZZ₁ does, and joins it.
    let (code, out, _) = run(&["derive", "arm.toml", "--base-parameters"]);
    assert_eq!(code, Some(0));
    assert!(out.contains("+ ZZ₁ + Ia₁"), "{out}");
}

/// τ = Y π with the drive trains' columns: π the file's barycentric parameters and drive
/// values (a direction's Coulomb friction of a symmetric one 0), on random driven arms.
#[test]
fn the_regressor_with_drive_columns_times_the_files_parameters_is_tau() {
    use dhomega::algebra::{Atom, Poly};
    use dhomega::derive::inertial::{inertial, value_poly};
    for (text, mech) in driven_mechanisms() {
        let n = mech.len();
        let r = dynamics::regressor(&mech, usize::MAX).unwrap();
        let mut pi: Vec<Poly> = (1..=n)
            .flat_map(|j| inertial(&mech, j).unwrap().barycentric().values())
            .collect();
        for &c in &r.columns[10 * n..] {
            let Atom::Drive(j, p) = c else {
                panic!("{c:?} after the links' columns")
            };
            use dhomega::algebra::DriveParameter as D;
            use dhomega::mechanism::Coulomb;
            let d = mech.link(j as usize).drive.as_ref().unwrap();
            let w = match (p, &d.coulomb) {
                (D::RotorInertia, _) => d.rotor_inertia.as_ref(),
                (D::Viscous, _) => d.viscous.as_ref(),
                (D::Coulomb, Some(Coulomb::Symmetric(fs))) => Some(fs),
                (D::CoulombPositive, Some(Coulomb::Directed { positive, .. })) => Some(positive),
                (D::CoulombNegative, Some(Coulomb::Directed { negative, .. })) => Some(negative),
                _ => None,
            };
            pi.push(w.map_or(Poly::zero(), |w| value_poly(&mech, &w.value).unwrap()));
        }
        assert_eq!(pi.len(), r.columns.len(), "{text}");
        let tau = dynamics::lagrange(&mech, usize::MAX).unwrap().torque;
        for (k, row) in r.y.iter().enumerate() {
            let mut sum = Poly::zero();
            for (y, p) in row.iter().zip(&pi) {
                sum = sum.add(&y.mul(p).unwrap()).unwrap();
            }
            assert!(sum.trig_eq(&tau[k]).unwrap(), "{text}\n(Y π)[{k}] ≠ τ[{k}]");
        }
    }
}

#[test]
fn convert_carries_each_joints_drive_train_to_its_row() {
    let mut rng = Rng(2900);
    let mut checked = 0;
    for k in 0..8 {
        let arm = common::random_numeric_dynamic_file(&mut rng, 1 + k % 4);
        let text = common::with_random_drives(&mut rng, &arm, true);
        let mech = common::load_str(&text);
        let to = match mech.convention() {
            dhomega::mechanism::Convention::Standard => dhomega::mechanism::Convention::Modified,
            dhomega::mechanism::Convention::Modified => dhomega::mechanism::Convention::Standard,
        };
        let Ok(converted) = dhomega::convert::convert(&mech, to) else {
            continue;
        };
        checked += 1;
        let other = common::load_str(&converted.toml);
        for j in 1..=mech.len() {
            assert_eq!(
                mech.link(j).drive,
                other.link(j).drive,
                "{text}\n{}",
                converted.toml
            );
        }
    }
    assert!(checked >= 6, "only {checked} conversions");
}

/// Issue 29's target: the shipped PUMA 560 carries Robotics Toolbox's drive train (Jm, G, B,
/// Tc per joint, copied as the toolbox gives them), and its nested programs' τ and M equal
/// the toolbox's own `rne` and `inertia` with every motor and friction term on, at random
/// configurations with joints at rest and moving either way.
#[test]
fn the_puma_560s_tau_and_m_equal_robotics_toolboxs_rne_with_its_motors_and_friction() {
    if !common::python_package(
        "roboticstoolbox",
        "roboticstoolbox-python",
        "the PUMA 560's drive train against Robotics Toolbox's rne",
    ) {
        return;
    }
    let mech = common::load_str(dhomega::library::find("puma560").unwrap().text);
    assert!((1..=6).all(|j| mech.link(j).drive.is_some()));
    let programs = rnea::programs(&mech, usize::MAX).unwrap();
    let mut rng = Rng(560);
    let mut cases = Vec::new();
    for k in 0..12 {
        let q: Vec<f64> = (0..6).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let mut qd: Vec<f64> = (0..6).map(|_| rng.uniform(-2.0, 2.0)).collect();
        // Some joints at rest (Coulomb friction 0 there in both).
        for j in (k % 3..6).step_by(3) {
            qd[j] = 0.0;
        }
        let qdd: Vec<f64> = (0..6).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let point = Point {
            q: q.clone(),
            rates: qd.clone(),
            accels: qdd.clone(),
            ..Default::default()
        };
        let value = |a| point.atom(&mech, a);
        cases.push(serde_json::json!({
            "q": q, "qd": qd, "qdd": qdd,
            "tau": programs.inverse_dynamics.eval(value),
            "mass": programs.mass_matrix.eval(value),
            "friction": programs.friction.eval(value),
        }));
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cases.json");
    std::fs::write(&path, serde_json::to_string(&cases).unwrap()).unwrap();
    let script = r#"
import json, sys
import numpy as np
import roboticstoolbox as rtb
robot = rtb.models.DH.Puma560()
worst = [0.0, 0.0, 0.0]
for c in json.load(open(sys.argv[1])):
    q, qd, qdd = (np.array(c[k]) for k in ("q", "qd", "qdd"))
    tau = robot.rne(q, qd, qdd)
    m = robot.inertia(q).flatten()
    f = np.array([-link.friction(v) for link, v in zip(robot.links, qd)])
    for k, (ours, theirs) in enumerate([(c["tau"], tau), (c["mass"], m), (c["friction"], f)]):
        scale = 1.0 + np.max(np.abs(theirs))
        worst[k] = max(worst[k], np.max(np.abs(np.array(ours) - theirs)) / scale)
print(" ".join(repr(float(w)) for w in worst))
"#;
    let out = std::process::Command::new("python3")
        .args(["-c", script, path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let worst: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect();
    assert_eq!(worst.len(), 3);
    eprintln!(
        "PUMA 560 against Robotics Toolbox's rne: τ {:.1e}, M {:.1e}, F {:.1e} (relative)",
        worst[0], worst[1], worst[2]
    );
    for (what, w) in ["τ", "M", "F"].iter().zip(&worst) {
        assert!(
            *w < 1e-12,
            "{what}: relative difference {w} from Robotics Toolbox"
        );
    }
}

/// `derive --help` documents the keys with examples that are real: its motor-side block is
/// the shipped PUMA 560's joint 1 (so a reader can find it), and both blocks, taken out of
/// the help as written, load and give that joint its drive train.
#[test]
fn derive_help_documents_the_drive_train_keys_with_the_pumas_joint_1() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(["derive", "--help"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let help = String::from_utf8(out.stdout).unwrap();
    let at = help
        .find("The drive train (optional, per [[link]]")
        .expect("a drive train section in derive --help");
    // Each example line is `    key = value    what it means`.
    let example = |key: &str| -> String {
        let line = help[at..]
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{key} = ")))
            .unwrap_or_else(|| panic!("no `{key} =` in:\n{}", &help[at..]));
        let value = line.trim_start();
        let end = value.find("  ").unwrap_or(value.len());
        value[..end].to_owned()
    };
    let joint_side = ["rotor_inertia", "viscous", "coulomb"].map(&example);
    let motor_block = help[at..].split("[link.motor]").nth(1).unwrap();
    let motor: Vec<String> = ["inertia", "gear", "viscous", "coulomb"]
        .iter()
        .map(|key| {
            let line = motor_block
                .lines()
                .find(|l| l.trim_start().starts_with(&format!("{key} = ")))
                .unwrap();
            let value = line.trim_start();
            value[..value.find("  ").unwrap()].to_owned()
        })
        .collect();
    let puma = std::fs::read_to_string(common::root().join("mechanisms/puma560.toml")).unwrap();
    let first_motor = puma.split("\n[link.motor]\n").nth(1).unwrap();
    for line in &motor {
        assert!(
            first_motor.lines().take(5).any(|l| l.trim() == line),
            "`{line}` is not the PUMA's joint 1"
        );
    }
    let file = format!(
        "[[link]]\nalpha = 0\n{}\n[[link]]\nalpha = 0\n[link.motor]\n{}\n",
        joint_side.join("\n"),
        motor.join("\n")
    );
    let mech = common::load_str(&file);
    assert!(mech.link(1).drive.is_some() && mech.link(2).drive.is_some());
    let d = mech.link(2).drive.as_ref().unwrap();
    assert_eq!(
        d.rotor_inertia.as_ref().unwrap().text,
        "0.784029968642",
        "Ia = G² Jm"
    );
}
