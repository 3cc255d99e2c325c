//! `[base]` and `[tool]`: fixed placements of frame 0 in the base frame and of the tool frame
//! in frame n, as URDF's `<origin xyz rpy>` (Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)). Positions,
//! base-frame ω and velocities, and the equations of motion (gravity given in the base frame)
//! against the floating-point reference's full 4×4 transforms, which start from the same
//! placement computed from the angles' sines and cosines.

mod common;

use dhomega::algebra::Poly;
use dhomega::derive::{self, kinematics};
use dhomega::mechanism::{Convention, Fixed, Mechanism};
use dhomega::numeric::{self, Mat4, Point, Rng, mul, random_dynamics_point};

fn eval(mech: &Mechanism, p: &Poly, point: &Point) -> f64 {
    p.eval(|atom| point.atom(mech, atom))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Random arms with inertial data and random placements, both conventions.
fn placed_mechanisms() -> Vec<(String, Mechanism)> {
    let mut rng = Rng(2030);
    let mut out = Vec::new();
    for k in 0..24 {
        let mut text = common::random_numeric_dynamic_file(&mut rng, 1 + k % 4);
        text += &common::random_placements(&mut rng);
        out.push((text.clone(), common::load_str(&text)));
    }
    // Some placements are turned by quarter turns only (exact signed permutations), others by
    // other angles too (atoms of their own).
    let turned = out
        .iter()
        .filter(|(_, m)| m.constants().iter().any(|(name, _)| name.contains('_')))
        .count();
    assert!(
        (6..=18).contains(&turned),
        "{turned} of 24 turned by other angles"
    );
    out
}

fn reference_tip(mech: &Mechanism, point: &Point) -> Mat4 {
    let frames = numeric::dynamics::frames(mech, point);
    mul(
        &frames[mech.len()],
        &numeric::fixed_transform(mech, Fixed::Tool, point),
    )
}

#[test]
fn positions_and_the_tool_frame_are_the_base_times_the_4x4_products_times_the_tool() {
    let mut rng = Rng(7);
    for (text, mech) in placed_mechanisms() {
        let n = mech.len();
        let placements = kinematics::placements(&mech, n, usize::MAX).unwrap();
        let tool = kinematics::tool_placement(&mech, placements.last().unwrap()).unwrap();
        assert_eq!(tool.is_some(), mech.tool().is_some(), "{text}");
        for _ in 0..4 {
            let point = random_dynamics_point(&mech, &mut rng);
            let frames = numeric::dynamics::frames(&mech, &point);
            let coms = numeric::dynamics::centres_of_mass(&mech, &point);
            for (i, p) in placements.iter().enumerate() {
                let t = &frames[i + 1];
                for r in 0..3 {
                    let origin = eval(&mech, &p.origin[r], &point);
                    assert!(
                        close(origin, t[r][3]),
                        "{text}\np{}[{r}] = {origin}, reference {}",
                        i + 1,
                        t[r][3]
                    );
                    let com = eval(&mech, &p.com[r], &point);
                    assert!(close(com, coms[i][r]), "{text}\np̄{}[{r}]", i + 1);
                    for (c, entry) in p.base_rotation[r].iter().enumerate() {
                        let e = eval(&mech, entry, &point);
                        assert!(close(e, t[r][c]), "{text}\nR0_{}[{r}][{c}]", i + 1);
                    }
                }
            }
            if let Some((rotation, origin)) = &tool {
                let tip = reference_tip(&mech, &point);
                for r in 0..3 {
                    assert!(
                        close(eval(&mech, &origin[r], &point), tip[r][3]),
                        "{text}\np_tool[{r}]"
                    );
                    for c in 0..3 {
                        assert!(
                            close(eval(&mech, &rotation[r][c], &point), tip[r][c]),
                            "{text}\nR_tool[{r}][{c}]"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn base_frame_omega_and_velocities_are_the_reference_jacobians_in_the_base_frame() {
    let mut rng = Rng(8);
    for (text, mech) in placed_mechanisms() {
        let n = mech.len();
        let omegas = derive::omegas_base(&mech, n, usize::MAX).unwrap();
        let motions = kinematics::velocities(&mech, n, usize::MAX).unwrap();
        let based = kinematics::base_velocities(&mech, &motions, usize::MAX).unwrap();
        // ω_ii in link frames does not depend on the placements: the file without them.
        let bare = common::load_str(
            text.split("\n[base]")
                .next()
                .unwrap()
                .split("\n[tool]")
                .next()
                .unwrap(),
        );
        assert_eq!(
            derive::omegas(&mech, n, usize::MAX).unwrap(),
            derive::omegas(&bare, n, usize::MAX).unwrap(),
            "{text}"
        );
        for _ in 0..4 {
            let point = random_dynamics_point(&mech, &mut rng);
            let classic = numeric::classic(&mech, &point);
            let reference = numeric::dynamics::link_velocities(&mech, &point);
            for i in 0..n {
                for c in 0..3 {
                    let w = eval(&mech, &omegas[i][c], &point);
                    assert!(
                        close(w, classic[i].base[c]),
                        "{text}\nω{}[{c}] = {w}, (1)+(2) {}",
                        i + 1,
                        classic[i].base[c]
                    );
                    assert!(close(w, reference[i].omega[c]), "{text}\nω{}[{c}]", i + 1);
                    let (_, v, vc) = &based[i];
                    assert!(
                        close(eval(&mech, &v[c], &point), reference[i].origin[c]),
                        "{text}\nv{}[{c}]",
                        i + 1
                    );
                    assert!(
                        close(eval(&mech, &vc[c], &point), reference[i].com[c]),
                        "{text}\nv̄{}[{c}]",
                        i + 1
                    );
                }
            }
        }
    }
}

#[test]
fn gravity_in_the_base_frame_gives_the_reference_equations_of_motion() {
    // M, C, G, τ, T and V by Lagrange against the reference's Kane equations and differences,
    // every quantity in the base frame with the file's gravity as given.
    let mut rng = Rng(9);
    for (text, mech) in placed_mechanisms() {
        let n = mech.len();
        let d = derive::dynamics::lagrange(&mech, usize::MAX).unwrap();
        for _ in 0..3 {
            let point = random_dynamics_point(&mech, &mut rng);
            let r = numeric::dynamics::kane(&mech, &point);
            for j in 0..n {
                assert!(
                    close(eval(&mech, &d.gravity[j], &point), r.gravity[j]),
                    "{text}\nG{}",
                    j + 1
                );
                assert!(
                    close(eval(&mech, &d.torque[j], &point), r.torque[j]),
                    "{text}\nτ{}",
                    j + 1
                );
            }
            assert!(
                close(eval(&mech, &d.potential, &point), r.potential),
                "{text}\nV"
            );
            assert!(
                close(eval(&mech, &d.kinetic, &point), r.kinetic),
                "{text}\nT"
            );
        }
        // The nested Newton–Euler programs (codegen --dynamics) agree in normal form.
        let v = dhomega::verify::verify_dynamics(&mech, dhomega::verify::VerifyOptions::default());
        assert!(v.map(|v| v.passed()).unwrap_or(false), "{text}");
    }
}

#[test]
fn a_joint_laid_horizontal_by_the_base_feels_gravity_as_m_g_l_cos_q() {
    // A vertical joint feels no gravity; turned by roll 90° its axis is horizontal (−y of
    // the base frame) and the link swings in the vertical x-z plane: V = m g l s₁, G₁ = m g l c₁.
    let upright = "[[link]]\nalpha = 0\na = \"l\"\nmass = \"m\"\ncom = [0, 0, 0]\ninertia = { ixx = 0, iyy = 0, izz = 0, about = \"com\" }\n";
    let laid = format!("{upright}\n[base]\nrpy = [\"90deg\", 0, 0]\n");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("laid.toml");
    std::fs::write(&file, &laid).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(["derive", "--dynamics", "--format", "ascii"])
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.lines().any(|l| l == "V = g*sin(theta1)*l*m"),
        "{stdout}"
    );
    assert!(
        stdout.lines().any(|l| l == "G1 = g*cos(theta1)*l*m"),
        "{stdout}"
    );
    let mech = common::load_str(upright);
    let d = derive::dynamics::lagrange(&mech, usize::MAX).unwrap();
    assert!(d.gravity[0].is_zero());
}

#[test]
fn convert_moves_the_transform_off_the_tables_end_into_the_tool_or_the_base() {
    // Standard → modified leaves the last Tx(a_n) Rx(α_n) to [tool]; modified → standard the
    // first Rx(α_0) Tx(a_0) to [base]. Either way the converted file is the same mechanism in
    // the same base frame: the tool frame's placement and τ agree at random configurations.
    let mut rng = Rng(2031);
    let mut folded = 0;
    for (text, mech) in placed_mechanisms() {
        let to = match mech.convention() {
            Convention::Standard => Convention::Modified,
            Convention::Modified => Convention::Standard,
        };
        // A placement's length can be a number or a symbol, not a sum: a symbolic one that
        // the transform would add to is refused, which the other test pins. A tensor about the
        // frame origin is left out (with a comment) by design.
        let symbolic = text.contains("\"tx\"") || text.contains("\"bz\"");
        // A placement turned by other than quarter turns keeps its angles, and takes only a
        // translation after it.
        let placements = &text[text
            .find("\n[base]")
            .or(text.find("\n[tool]"))
            .unwrap_or(text.len())..];
        let turned = ["30deg", "-0.7rad", "3*pi/4"]
            .iter()
            .any(|a| placements.contains(a));
        let convert = |m: &Mechanism, to| match dhomega::convert::convert(m, to) {
            Ok(c) => Some((common::load_str(&c.toml), !c.toml.contains("left out"))),
            Err(e) if turned && e.to_string().contains("other than quarter turns") => None,
            Err(e) if symbolic => {
                assert!(
                    e.to_string().contains("a sum or a negated symbol"),
                    "{text}\n{e}"
                );
                None
            }
            Err(e) => panic!("{text}\n{e}"),
        };
        let Some((other, kept)) = convert(&mech, to) else {
            continue;
        };
        let Some((back, _)) = convert(&other, mech.convention()) else {
            continue;
        };
        folded += usize::from(other.base() != mech.base() || other.tool() != mech.tool());
        for _ in 0..3 {
            let point = random_dynamics_point(&mech, &mut rng);
            let tip = reference_tip(&mech, &point);
            for m in [&other, &back] {
                let theirs = reference_tip(m, &point);
                for r in 0..3 {
                    for c in 0..4 {
                        assert!(close(tip[r][c], theirs[r][c]), "{text}\ntip[{r}][{c}]");
                    }
                }
                if !kept {
                    continue;
                }
                let (a, b) = (
                    numeric::dynamics::kane(&mech, &point),
                    numeric::dynamics::kane(m, &point),
                );
                for j in 0..mech.len() {
                    assert!(close(a.torque[j], b.torque[j]), "{text}\nτ{}", j + 1);
                }
            }
        }
    }
    assert!(
        folded >= 8,
        "only {folded} conversions moved a transform into a placement"
    );
}

#[test]
fn convert_refuses_a_twist_that_is_no_quarter_turn_where_the_file_has_that_placement() {
    let text = "convention = \"modified\"\n\n[[link]]\nalpha = 30\na = 0.1\n\n[[link]]\nalpha = 0\n\n[base]\nxyz = [0, 0, 0.5]\n";
    let mech = common::load_str(text);
    let error = dhomega::convert::convert(&mech, Convention::Standard).unwrap_err();
    assert_eq!(
        error.to_string(),
        "the file's [base] cannot take the fixed transform the other convention moves into it: Rx(alpha_0) Tx(a_0) with alpha_0 = 30 deg, not a quarter turn, which a [base] cannot hold"
    );
    // The command: nothing on standard output, the error and a way out, exit 2.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arm.toml"), text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(["convert", "arm.toml", "--to", "standard"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        format!(
            "error: {error}\n  = help: convert a copy without that [base] or [tool]: the converted file names in a comment the fixed transform to compose it with\n"
        )
    );
    // Without a [base], the base frame moves with the transform, as a comment says.
    let bare = common::load_str(text.split("\n[base]").next().unwrap());
    let converted = dhomega::convert::convert(&bare, Convention::Standard).unwrap();
    assert!(
        converted
            .toml
            .contains("turn its base-frame vectors by Rx(alpha_0)"),
        "{}",
        converted.toml
    );
    assert!(!converted.toml.contains("[base]"), "{}", converted.toml);
}

#[test]
fn readmes_mechanism_file_example_loads_with_its_base_and_tool() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let section = readme.split("## Mechanism files").nth(1).unwrap();
    let block = section
        .split("```toml\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .unwrap();
    let mech = common::load_str(block);
    let base = mech.base().expect("the example has a [base]");
    assert_eq!(
        base.quarter_rotation(),
        Some([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    );
    let tool = mech.tool().expect("the example has a [tool]");
    assert_eq!(
        tool.quarter_rotation(),
        Some([[1, 0, 0], [0, -1, 0], [0, 0, -1]])
    );
    assert_eq!(tool.xyz()[2].text, "0.1");
}

#[test]
fn the_tool_frames_velocity_is_the_rate_of_its_reference_position() {
    // v_tool in the base frame is d/dt of the tool origin's position by the 4×4 reference
    // (central differences along q̇), and in the tool frame it is that turned by R_tipᵀ.
    let mut rng = Rng(10);
    let mut checked = 0;
    for (text, mech) in placed_mechanisms() {
        if mech.tool().is_none() {
            continue;
        }
        let n = mech.len();
        let motions = kinematics::velocities(&mech, n, usize::MAX).unwrap();
        let placements = kinematics::placements(&mech, n, usize::MAX).unwrap();
        let last = motions.last().unwrap();
        let base = kinematics::tool_velocity(&mech, last, Some(&placements[n - 1].base_rotation))
            .unwrap()
            .unwrap();
        let own = kinematics::tool_velocity(&mech, last, None)
            .unwrap()
            .unwrap();
        for _ in 0..3 {
            let point = random_dynamics_point(&mech, &mut rng);
            let h = 1e-6;
            let at = |s: f64| {
                let mut p = point.clone();
                for (q, r) in p.q.iter_mut().zip(&point.rates) {
                    *q += s * r;
                }
                reference_tip(&mech, &p)
            };
            let (plus, minus, tip) = (at(h), at(-h), reference_tip(&mech, &point));
            let rate: [f64; 3] = std::array::from_fn(|r| (plus[r][3] - minus[r][3]) / (2.0 * h));
            for r in 0..3 {
                let got = eval(&mech, &base[r], &point);
                assert!(
                    (got - rate[r]).abs() <= 1e-6 * (1.0 + rate[r].abs()),
                    "{text}\nv0_tool[{r}] = {got}, d/dt {}",
                    rate[r]
                );
                let turned: f64 = (0..3).map(|k| tip[k][r] * rate[k]).sum();
                let got = eval(&mech, &own[r], &point);
                assert!(
                    (got - turned).abs() <= 1e-6 * (1.0 + turned.abs()),
                    "{text}\nv_tool[{r}] = {got}, {turned}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "{checked}");
}

#[test]
fn eval_dynamics_needs_no_value_for_a_placements_own_symbol() {
    // The joint laid horizontal by roll 90° and lifted by a symbolic h: G₁ = m g r cos q with
    // r = l + 0.5 = 1.5, M₁₁ = izz + m r² = 4.6; neither reads h or the tool's w.
    let text = "[[link]]\nalpha = 0\na = \"l\"\nmass = 2\ncom = [0.5, 0, 0]\ninertia = { ixx = 0, iyy = 0, izz = 0.1, about = \"com\" }\n\n[base]\nxyz = [0, 0, \"h\"]\nrpy = [\"90deg\", 0, 0]\n\n[tool]\nxyz = [\"w\", 0, 0]\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arm.toml"), text).unwrap();
    let run = |extra: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .args([
                "eval",
                "arm.toml",
                "--dynamics",
                "--theta",
                "30",
                "--rate",
                "1",
                "--accel",
                "0",
            ])
            .args(["--set", "l=1", "--set", "g=9.81"])
            .args(extra)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let stdout = run(&[]);
    assert_eq!(
        stdout,
        "τ = [25.487127633376]\nG = [25.487127633376]\nC q̇ = [0]\nM = [4.6]\n"
    );
    // Setting them is accepted and changes nothing.
    assert_eq!(run(&["--set", "h=3", "--set", "w=0.2"]), stdout);
}

/// A base pitched by 30° and a tool turned by −45°: their angles print by their names in
/// every syntax (text and ASCII `cos(base_pitch)`, LaTeX `\cos(\mathrm{base\_pitch})`), the
/// legend and the LaTeX placement note state their values, and JSON lists them as constants;
/// a convert keeps them as written.
#[test]
fn a_placement_turned_by_other_than_quarter_turns_prints_its_angles_by_name() {
    let text = "angle_unit = \"degree\"\n[[link]]\na = 0.5\nalpha = 0\n\n[base]\nxyz = [0, 0, 0.4]\nrpy = [0, \"30deg\", 0]\n\n[tool]\nxyz = [0.1, 0, 0]\nrpy = [0, 0, -45]\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arm.toml"), text).unwrap();
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(out.stderr.is_empty(), "{args:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let unicode = run(&["derive", "arm.toml", "--position"]);
    assert!(
        unicode.contains("p₁ = [1/2 c₁ cos(base_pitch), 1/2 s₁, 2/5 − 1/2 c₁ sin(base_pitch)]"),
        "{unicode}"
    );
    assert!(
        unicode.contains("      sin(base_pitch), cos(base_pitch): base_pitch = 30°, the pitch of [base]\n      sin(tool_yaw), cos(tool_yaw): tool_yaw = −45°, the yaw of [tool]\n"),
        "{unicode}"
    );
    let ascii = run(&["derive", "arm.toml", "--position", "--format", "ascii"]);
    assert!(
        ascii.contains("p1 = [1/2*cos(theta1)*cos(base_pitch), 1/2*sin(theta1), 2/5 - 1/2*cos(theta1)*sin(base_pitch)]"),
        "{ascii}"
    );
    let latex = run(&[
        "derive",
        "arm.toml",
        "--position",
        "--format",
        "latex",
        "--standalone",
    ]);
    assert!(
        latex.contains(
            "(p_{1})_{z} &= \\frac{2}{5} - \\frac{1}{2} c_{1} \\sin(\\mathrm{base\\_pitch})"
        ),
        "{latex}"
    );
    assert!(
        latex.contains("turned by roll, pitch, yaw $(0^\\circ, 30^{\\circ}, 0^\\circ)$"),
        "{latex}"
    );
    assert!(
        latex.contains("\\item $\\sin(\\mathrm{base\\_pitch})$, $\\cos(\\mathrm{base\\_pitch})$: $\\mathrm{base\\_pitch} = 30^{\\circ}$, the pitch of [base]\n"),
        "{latex}"
    );
    let json: serde_json::Value = serde_json::from_str(&run(&[
        "derive",
        "arm.toml",
        "--position",
        "--format",
        "json",
    ]))
    .unwrap();
    assert_eq!(
        json["mechanism"]["base"]["rpy_degrees"],
        serde_json::json!([0, 30.0, 0])
    );
    assert_eq!(
        json["constants"]["base_pitch"],
        serde_json::json!(30f64.to_radians())
    );
    assert_eq!(
        json["constants"]["tool_yaw"],
        serde_json::json!((-45f64).to_radians())
    );
    let converted = run(&["convert", "arm.toml", "--to", "modified"]);
    assert!(
        converted.contains("\n[tool]\nxyz = [0.6, 0, 0]\nrpy = [0, 0, -45]\n"),
        "{converted}"
    );
    assert!(
        converted.contains("\n[base]\nxyz = [0, 0, 0.4]\nrpy = [0, \"30deg\", 0]\n"),
        "{converted}"
    );
}
