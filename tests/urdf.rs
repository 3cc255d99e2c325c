//! The URDF reader (issue 28's first slice): a DH table written as a URDF has the DH frames
//! by the URDF's own rule, and every malformed or unsupported description is a located error.

mod common;

use common::Rng;
use dhomega::numeric::{self, Point};
use dhomega::urdf::{self, UrdfError};

/// A random standard-DH arm of numbers, as a mechanism file and as a URDF: per row a fixed
/// joint for θ's offset, the moving joint about z, and a fixed joint for Tz(d) Tx(a) Rx(α).
fn random_arm(rng: &mut Rng, links: usize) -> (String, String, Vec<bool>) {
    let mut toml = String::from("angle_unit = \"radian\"\n");
    let mut xml =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n  <link name=\"base\"/>\n");
    let mut prismatic = Vec::new();
    let mut parent = "base".to_owned();
    for i in 1..=links {
        let slides = rng.below(4) == 0;
        let (theta, d, a, alpha) = (
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-3.0, 3.0),
        );
        toml += &format!(
            "[[link]]\n{}theta = {theta:e}\nd = {d:e}\na = {a:e}\nalpha = {alpha:e}\n",
            if slides {
                "joint = \"prismatic\"\n"
            } else {
                ""
            }
        );
        let kind = if slides { "prismatic" } else { "revolute" };
        xml += &format!(
            "  <link name=\"pre{i}\"/>\n  <link name=\"moved{i}\"/>\n  <link name=\"end{i}\"/>\n\
             \x20 <joint name=\"offset{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"pre{i}\"/>\
             <origin xyz=\"0 0 0\" rpy=\"0 0 {theta:e}\"/></joint>\n\
             \x20 <joint name=\"q{i}\" type=\"{kind}\"><parent link=\"pre{i}\"/><child link=\"moved{i}\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n\
             \x20 <joint name=\"fixed{i}\" type=\"fixed\"><parent link=\"moved{i}\"/><child link=\"end{i}\"/>\
             <origin xyz=\"{a:e} 0 {d:e}\" rpy=\"{alpha:e} 0 0\"/></joint>\n"
        );
        prismatic.push(slides);
        parent = format!("end{i}");
    }
    xml += "</robot>\n";
    (toml, xml, prismatic)
}

/// Asserts that two transforms agree entry by entry within `tolerance`.
fn assert_close(
    ours: &numeric::Mat4,
    theirs: &numeric::Mat4,
    tolerance: f64,
    what: &dyn Fn() -> String,
) {
    for r in 0..4 {
        for c in 0..4 {
            assert!(
                (ours[r][c] - theirs[r][c]).abs() <= tolerance,
                "{} [{r}][{c}]: {} against {}",
                what(),
                ours[r][c],
                theirs[r][c]
            );
        }
    }
}

/// The tip's frame base · T_0n(q) · tool by a table, with T_0n from the mechanism file that
/// `import` writes of it (read back through the loader and dhomega's 4×4 reference).
fn table_tip(chain: &urdf::Chain<'_>, table: &urdf::DhTable, q: &[f64]) -> (numeric::Mat4, String) {
    let toml = urdf::mechanism_file(chain, table, "test.urdf");
    let mech = common::load_str(&toml);
    let point = Point {
        q: q.to_vec(),
        rates: vec![0.0; q.len()],
        ..Default::default()
    };
    let tip = placed_tip(&mech, &point);
    (tip, toml)
}

/// The tip's frame by an imported mechanism file: its own `[base]`, T_0n and `[tool]`.
fn placed_tip(mech: &dhomega::mechanism::Mechanism, point: &Point) -> numeric::Mat4 {
    let dh = numeric::dynamics::frames(mech, point);
    let tool = numeric::fixed_transform(mech, dhomega::mechanism::Fixed::Tool, point);
    numeric::mul(&dh[mech.len()], &tool)
}

#[test]
fn a_dh_table_written_as_a_urdf_has_the_dh_frames_by_the_urdfs_own_rule() {
    let mut rng = Rng(2028);
    for links in 1..=7 {
        let (toml, xml, _) = random_arm(&mut rng, links);
        let mech = common::load_str(&toml);
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        assert_eq!(
            (chain.base, chain.tip),
            ("base", format!("end{links}").as_str())
        );
        assert_eq!(chain.joints.len(), 3 * links);
        assert_eq!(chain.moving().count(), links);
        for _ in 0..3 {
            let q: Vec<f64> = (0..links).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let point = Point {
                q: q.clone(),
                rates: vec![0.0; links],
                ..Default::default()
            };
            let dh = numeric::dynamics::frames(&mech, &point);
            let frames = numeric::urdf::frames(&chain, &q);
            for i in 1..=links {
                assert_close(&frames[3 * i - 1], &dh[i], 1e-12, &|| {
                    format!("{links} links, frame {i} (URDF against DH)\n{xml}")
                });
            }
        }
    }
}

const ARM: &str = r#"<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.1" iyy="0.1" izz="0.05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="fore"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="3.15"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.425 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
"#;

#[test]
fn a_urdf_is_read_with_its_origins_axes_limits_and_inertials() {
    let robot = urdf::parse(ARM.as_bytes()).unwrap();
    assert_eq!(robot.name, "arm");
    let chain = robot.chain(None, None).unwrap();
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    let shoulder = chain.joints[0];
    assert_eq!(shoulder.origin.xyz[2].text, "0.089159");
    assert_eq!(shoulder.limit.as_ref().unwrap().upper.value, 3.05);
    assert_eq!(chain.joints[1].kind, urdf::JointType::Continuous);
    assert_eq!(chain.joints[1].origin.rpy[1].text, "1.5707963267948966");
    let upper = robot.links.iter().find(|l| l.name == "upper").unwrap();
    let inertial = upper.inertial.as_ref().unwrap();
    assert_eq!(
        (inertial.mass.value, inertial.inertia[2].value),
        (2.5, 0.05)
    );
    // The elbow's frame: up 0.089159, along x 0.425, pitched a quarter turn.
    let f = numeric::urdf::frames(&chain, &[0.0, 0.0]);
    assert!((f[1][0][3] - 0.425).abs() < 1e-15 && (f[1][2][3] - 0.089159).abs() < 1e-15);
    assert!((f[1][0][2] - 1.0).abs() < 1e-15 && f[1][2][0] + 1.0 < 1e-15);
    // --base and --tip pick a sub-chain; a tip not below the base is refused.
    let sub = robot.chain(Some("upper"), Some("fore")).unwrap();
    assert_eq!(sub.joints.len(), 1);
    let err = robot.chain(Some("fore"), Some("upper")).unwrap_err();
    assert_eq!(err.to_string(), "link `upper` is not below link `fore`");
    let err = robot.chain(None, Some("hand")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "--tip names the link `hand`, which the file does not have"
    );
}

/// Renders an error as the command line will, for the file `robot.urdf`.
fn rendered(source: &str, err: &UrdfError) -> String {
    err.render("robot.urdf", source.as_bytes())
}

fn refused(source: &str) -> String {
    let err = urdf::parse(source.as_bytes())
        .and_then(|robot| robot.chain(None, None).map(|_| ()))
        .expect_err("refused");
    rendered(source, &err)
}

/// Every malformed or unsupported description: its message, line and column, and hint.
#[test]
fn every_unsupported_or_malformed_urdf_is_a_located_error_with_a_way_out() {
    let joint = |kind: &str, extra: &str| {
        format!(
            "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"{kind}\">\n<parent link=\"a\"/><child link=\"b\"/>{extra}\n</joint>\n</robot>\n"
        )
    };
    let inertial = |mass: &str, tensor: &str| {
        format!(
            "<robot name=\"r\">\n<link name=\"a\">\n<inertial><mass value=\"{mass}\"/>\n<inertia {tensor}/></inertial>\n</link>\n</robot>\n"
        )
    };
    let cases: Vec<(&str, String, &str)> = vec![
        ("not xml", "robot name=\"r\"".into(), "error: the file is not well-formed XML"),
        ("unclosed", "<robot name=\"r\">\n<link name=\"a\">\n</robot>\n".into(), "error: the file is not well-formed XML: expected 'link' tag, not 'robot'\n --> robot.urdf:3:1"),
        ("not urdf", "<sdf version=\"1.6\"/>\n".into(), "error: the file's root element is <sdf>, not <robot>: not a URDF"),
        (
            "xacro",
            "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"r\">\n  <xacro:property name=\"l\" value=\"1\"/>\n</robot>\n".into(),
            "error: <xacro:property> is a xacro macro, not URDF\n --> robot.urdf:2:3",
        ),
        ("xacro help", "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:macro/></robot>".into(), "= help: expand it with xacro first"),
        ("floating", joint("floating", ""), "error: joint `j` is floating: a DH table holds revolute, continuous, prismatic and fixed joints only\n --> robot.urdf:4:23"),
        ("planar", joint("planar", ""), "= help: take the serial chain that does not hold it, with --base and --tip"),
        ("unknown type", joint("hinge", ""), "error: joint `j` has the unknown type \"hinge\""),
        ("unknown type's help", joint("revolut", ""), "= help: a joint's type is revolute, continuous, prismatic or fixed"),
        ("a mechanism file", "# PUMA 560\n[[link]]\nalpha = 90\n".into(), "= help: a URDF is XML: <robot name=\"…\"> holding <link> and <joint> elements; a mechanism file (TOML) needs no import"),
        ("mimic", joint("revolute", "<mimic joint=\"k\"/>"), "error: joint `j` mimics another: every joint of a DH table moves on its own"),
        ("zero axis", joint("revolute", "<axis xyz=\"0 0 0\"/>"), "error: joint `j` has an axis of length 0\n --> robot.urdf:5:47"),
        ("axis of two", joint("revolute", "<axis xyz=\"0 1\"/>"), "error: `xyz` holds 2 numbers, where a URDF writes 3\n --> robot.urdf:5:47"),
        ("axis not a number", joint("revolute", "<axis xyz=\"0 0 one\"/>"), "error: `xyz` holds \"one\", not a finite number"),
        ("origin nan", joint("revolute", "<origin xyz=\"0 0 nan\"/>"), "error: `xyz` holds \"nan\", not a finite number"),
        ("negative damping", joint("revolute", "<dynamics damping=\"-0.5\"/>"), "error: joint `j` has the damping -0.5, below 0: friction resists the motion\n --> robot.urdf:5:55"),
        ("negative friction's help", joint("revolute", "<dynamics friction=\"-1\"/>"), "= help: <dynamics damping friction> are the joint's viscous coefficient and Coulomb friction, 0 or more"),
        ("damping not a number", joint("revolute", "<dynamics damping=\"lots\"/>"), "error: `damping` holds \"lots\", not a finite number"),
        ("no parent", "<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><child link=\"a\"/></joint></robot>".into(), "error: <joint> needs a <parent> element"),
        ("no type", "<robot name=\"r\"><joint name=\"j\"/></robot>".into(), "error: <joint> needs the attribute `type`"),
        ("unknown link", joint("revolute", "").replace("<link name=\"b\"/>\n", ""), "error: joint `j` names the link `b`, which the file does not have"),
        ("duplicate link", "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"a\"/>\n</robot>\n".into(), "error: two links are named `a`\n --> robot.urdf:3:1"),
        (
            "closed chain",
            "<robot name=\"r\">\n<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n<joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n</robot>\n".into(),
            "error: link `c` is the child of two joints (`j` and this one): a closed chain, not a serial one\n --> robot.urdf:4:1",
        ),
        (
            "loop",
            "<robot name=\"r\">\n<link name=\"a\"/><link name=\"b\"/>\n<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n<joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>\n".into(),
            "error: the joints form a loop through link `a`",
        ),
        (
            "tree without a tip",
            "<robot name=\"r\">\n<link name=\"a\"/><link name=\"left\"/><link name=\"right\"/>\n<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"left\"/><axis xyz=\"0 0 1\"/></joint>\n<joint name=\"k\" type=\"revolute\"><parent link=\"a\"/><child link=\"right\"/><axis xyz=\"0 0 1\"/></joint>\n</robot>\n".into(),
            "error: the tree below `a` has 2 tips (`left`, `right`): say which with --tip",
        ),
        ("two roots", "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n</robot>\n".into(), "error: the links form 2 trees, with the roots `a`, `b`: a URDF has one root\n --> robot.urdf:3:1"),
        ("no moving joint", joint("fixed", ""), "error: the chain from `a` to `b` has no moving joint"),
        ("zero mass", inertial("0", "ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\""), "error: link `a` has the mass 0, not above 0 (and no massless inertia)\n --> robot.urdf:3:24"),
        ("negative mass", inertial("-2.5", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\""), "= help: a link without mass has no <inertial> element"),
        ("products too large", inertial("1", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"1.5\" ixz=\"0\" iyz=\"0\""), "error: link `a` has an inertia no body can have: its products of inertia are too large for its moments\n --> robot.urdf:4:1"),
        ("negative moment", inertial("1", "ixx=\"-1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\""), "a moment of inertia below 0"),
        ("missing component", inertial("1", "ixx=\"1\" iyy=\"1\" izz=\"1\""), "error: <inertia> needs the attribute `ixy`"),
        (
            "entity expansion",
            "<?xml version=\"1.0\"?>\n<!DOCTYPE r [<!ENTITY a \"aaaa\">]>\n<robot name=\"&a;\"/>\n".into(),
            "error: the file is not well-formed XML",
        ),
        ("a name with a newline and a bidi control", "<robot name=\"r\">\n<link name=\"a&#10;&#x202E;b\"/>\n<link name=\"a&#10;&#x202E;b\"/>\n</robot>\n".into(), "error: two links are named `a\\u{a}\\u{202e}b`"),
    ];
    let mut wrong = Vec::new();
    for (what, source, expected) in cases {
        let got = refused(&source);
        if !got.contains(expected) || got.contains('\u{1b}') || got.contains('\u{202e}') {
            wrong.push(format!("{what}: expected {expected:?} in\n{got}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn a_urdf_past_the_bounds_is_refused_without_reading_it_all() {
    let huge = vec![b' '; urdf::MAX_URDF_BYTES + 1];
    let err = urdf::parse(&huge).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("the URDF is 16777217 bytes, past the 16777216"),
        "{err}"
    );
    // Deep nesting is read without a stack overflow (the reader walks only <robot>'s own
    // children), and past the node bound the file is refused, not parsed on.
    let deep = format!(
        "<robot>{}{}</robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    let robot = urdf::parse(deep.as_bytes()).unwrap();
    assert!(robot.links.is_empty() && robot.joints.is_empty());
    let many = format!("<robot name=\"r\">{}</robot>", "<x/>".repeat(2_100_000));
    let err = urdf::parse(many.as_bytes()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the URDF holds more than 2000000 XML nodes, past what dhomega reads"
    );
    let not_text = [b'<', b'r', 0xff, b'>'];
    assert_eq!(
        urdf::parse(&not_text).unwrap_err().to_string(),
        "the file is not UTF-8 text, so not a URDF"
    );
}

/// Every prefix of a valid URDF, and the same with a byte changed at each position, is read
/// or refused with a rendered error: never a panic.
#[test]
fn every_prefix_and_every_byte_change_of_a_urdf_is_read_or_refused_cleanly() {
    let bytes = ARM.as_bytes();
    let mut refusals = 0;
    for end in 0..=bytes.len() {
        for change in [None, Some(b'"'), Some(b'<'), Some(0xff)] {
            let mut source = bytes[..end].to_vec();
            if let (Some(c), Some(last)) = (change, source.last_mut()) {
                *last = c;
            }
            match urdf::parse(&source).and_then(|r| r.chain(None, None).map(|c| c.joints.len())) {
                Ok(n) => assert!(n <= 2),
                Err(e) => {
                    let text = e.render("robot.urdf", &source);
                    assert!(text.starts_with("error: ") && text.contains("--> robot.urdf:"));
                    refusals += 1;
                }
            }
        }
    }
    assert!(refusals > 3 * bytes.len(), "{refusals}");
}

/// A random serial URDF: joints with arbitrary axes and origins (rpy in every direction),
/// fixed joints among them, a quarter of them prismatic.
fn random_urdf(rng: &mut Rng, moving: usize) -> String {
    let mut xml = String::from("<robot name=\"random\">\n  <link name=\"l0\"/>\n");
    let mut k = 0;
    let mut left = moving;
    while left > 0 {
        k += 1;
        let fixed = rng.below(4) == 0;
        let kind = match (fixed, rng.below(4)) {
            (true, _) => "fixed",
            (false, 0) => "prismatic",
            (false, _) => "revolute",
        };
        if !fixed {
            left -= 1;
        }
        let v = |rng: &mut Rng, r: f64| format!("{:e}", rng.uniform(-r, r));
        xml += &format!(
            "  <link name=\"l{k}\"/>\n  <joint name=\"j{k}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{k}\"/>\
             <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/></joint>\n",
            k - 1,
            v(rng, 0.5),
            v(rng, 0.5),
            v(rng, 0.5),
            v(rng, 3.1),
            v(rng, 1.5),
            v(rng, 3.1),
            v(rng, 1.0),
            v(rng, 1.0),
            v(rng, 1.0),
        );
    }
    // A tool flange at the end.
    xml += &format!(
        "  <link name=\"tool\"/>\n  <joint name=\"flange\" type=\"fixed\"><parent link=\"l{k}\"/><child link=\"tool\"/>\
         <origin xyz=\"0.1 0.02 0.3\" rpy=\"0.3 -0.2 1.0\"/></joint>\n</robot>\n"
    );
    xml
}

/// The DH table of a URDF chain: the tip's frame by the URDF's rule equals base · T_{0,n}(q)
/// · tool, with T_{0,n} both from the rows directly and from the mechanism file they make
/// (through dhomega's own 4×4 reference), on random serial URDFs (arbitrary axes and
/// origins, fixed and prismatic joints) and on DH arms written as URDFs, whose own table
/// comes back (twists, offsets, lengths) up to the sign conventions DH leaves free.
#[test]
fn the_dh_table_of_a_urdf_chain_moves_its_tip_as_the_urdf_does() {
    let mut rng = Rng(282);
    for k in 0..40 {
        let xml = random_urdf(&mut rng, 1 + k % 7);
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        let table = urdf::dh_table(&chain);
        let n = table.rows.len();
        assert_eq!(n, chain.moving().count());
        for _ in 0..3 {
            let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let urdf_tip = *numeric::urdf::frames(&chain, &q).last().unwrap();
            let (ours, toml) = table_tip(&chain, &table, &q);
            assert_close(&ours, &urdf_tip, 1e-9, &|| {
                format!("random URDF {k} (DH against URDF)\n{xml}\n{toml}")
            });
        }
    }
}

/// A UR5's kinematics as its ROS description writes them (joint origins and axes only):
/// parallel shoulder, elbow and first wrist axes, intersecting wrist axes.
const UR5: &str = r#"<robot name="ur5">
  <link name="base_link"/><link name="shoulder_link"/><link name="upper_arm_link"/>
  <link name="forearm_link"/><link name="wrist_1_link"/><link name="wrist_2_link"/>
  <link name="wrist_3_link"/><link name="ee_link"/>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0.0 0.0 0.089159" rpy="0.0 0.0 0.0"/><axis xyz="0 0 1"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0.0 0.13585 0.0" rpy="0.0 1.570796325 0.0"/><axis xyz="0 1 0"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0.0 -0.1197 0.425" rpy="0.0 0.0 0.0"/><axis xyz="0 1 0"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0.0 0.0 0.39225" rpy="0.0 1.570796325 0.0"/><axis xyz="0 1 0"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0.0 0.093 0.0" rpy="0.0 0.0 0.0"/><axis xyz="0 0 1"/></joint>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0.0 0.0 0.09465" rpy="0.0 0.0 0.0"/><axis xyz="0 1 0"/></joint>
  <joint name="ee_fixed_joint" type="fixed"><parent link="wrist_3_link"/><child link="ee_link"/>
    <origin xyz="0.0 0.0823 0.0" rpy="0.0 0.0 1.570796325"/></joint>
</robot>
"#;

/// The UR5's URDF gives the textbook table's lengths, quarter-turn twists snapped exactly,
/// and the URDF's motion.
#[test]
fn a_ur5_urdf_gives_the_textbook_dh_lengths_and_quarter_turn_twists() {
    let robot = urdf::parse(UR5.as_bytes()).unwrap();
    let chain = robot.chain(None, None).unwrap();
    let table = urdf::dh_table(&chain);
    let rows: Vec<String> = table
        .rows
        .iter()
        .map(|r| {
            format!(
                "{} θ={} d={} a={} α={}",
                r.joint, r.theta, r.d, r.a, r.alpha
            )
        })
        .collect();
    let quarter = std::f64::consts::FRAC_PI_2;
    for r in &table.rows {
        for angle in [r.alpha, r.theta] {
            let k = angle / quarter;
            assert_eq!(k, k.round(), "{rows:?}");
        }
    }
    // The lengths read as the file's decimals and their sums (0.13585 − 0.1197 + 0.093).
    let lengths: Vec<String> = table
        .rows
        .iter()
        .map(|r| format!("{} {}", r.d, r.a))
        .collect();
    assert_eq!(
        lengths,
        [
            "0.089159 0",
            "0 0.425",
            "0 0.39225",
            "0.10915 0",
            "0.09465 0",
            "0.0823 0"
        ],
        "{rows:?}"
    );
    // And the table moves the tip as the URDF does (the URDF's 1.570796325 is 1.8e-9 short
    // of a quarter turn; the table's is exact).
    let q = [0.3, -1.1, 0.7, 2.0, -0.4, 1.3];
    let theirs = *numeric::urdf::frames(&chain, &q).last().unwrap();
    let (ours, toml) = table_tip(&chain, &table, &q);
    assert_close(&ours, &theirs, 1e-8, &|| toml.clone());
    let close = |x: f64, y: f64| (x.abs() - y).abs() < 1e-9;
    let (d, a): (Vec<f64>, Vec<f64>) = table.rows.iter().map(|r| (r.d, r.a)).unzip();
    assert!(
        close(d[0], 0.089159) && close(a[1], 0.425) && close(a[2], 0.39225),
        "{rows:?}"
    );
    assert!(
        close(d[3], 0.10915) && close(d[4], 0.09465) && close(d[5], 0.0823),
        "{rows:?}"
    );
    assert!(
        a[0] == 0.0 && a[3] == 0.0 && a[4] == 0.0 && a[5] == 0.0,
        "{rows:?}"
    );
}

/// A random standard-DH arm with inertial data, as a mechanism file and as a URDF whose
/// `end{i}` link (DH frame i) carries the link's inertial; with `halves`, each body is split
/// in two, the second half on a link fixed to it, so that the import must merge them.
fn random_dynamic_arm(rng: &mut Rng, links: usize, halves: bool) -> (String, String) {
    let (mut toml, mut xml, _) = random_arm(rng, links);
    toml = format!("gravity = [0.5, -0.3, -9.81]\n{toml}");
    let mut bodies = String::new();
    let mut inertials = Vec::new();
    for _ in 1..=links {
        let m = rng.uniform(0.5, 5.0);
        let c: [f64; 3] = std::array::from_fn(|_| rng.uniform(-0.2, 0.2));
        let (ixx, iyy, izz) = (
            rng.uniform(0.5, 1.0),
            rng.uniform(0.5, 1.0),
            rng.uniform(0.5, 1.0),
        );
        let (ixy, ixz, iyz) = (
            rng.uniform(-0.05, 0.05),
            rng.uniform(-0.05, 0.05),
            rng.uniform(-0.05, 0.05),
        );
        inertials.push((m, c, [ixx, iyy, izz, ixy, ixz, iyz]));
    }
    // The file's own links, with `mass`, `com` and `inertia` inserted after each [[link]].
    let mut out = String::new();
    let mut k = 0;
    for line in toml.lines() {
        out += line;
        out += "\n";
        if line == "[[link]]" {
            let (m, c, i) = inertials[k];
            out += &format!(
                "mass = {m:e}\ncom = [{:e}, {:e}, {:e}]\ninertia = {{ ixx = {:e}, iyy = {:e}, izz = {:e}, ixy = {:e}, ixz = {:e}, iyz = {:e}, about = \"com\" }}\n",
                c[0], c[1], c[2], i[0], i[1], i[2], i[3], i[4], i[5]
            );
            k += 1;
        }
    }
    for (j, (m, c, i)) in inertials.iter().enumerate() {
        let link = j + 1;
        let inertial = |m: f64, c: [f64; 3], i: [f64; 6]| {
            format!(
                "<inertial><origin xyz=\"{:e} {:e} {:e}\" rpy=\"0 0 0\"/><mass value=\"{m:e}\"/>\
                 <inertia ixx=\"{:e}\" iyy=\"{:e}\" izz=\"{:e}\" ixy=\"{:e}\" ixz=\"{:e}\" iyz=\"{:e}\"/></inertial>",
                c[0], c[1], c[2], i[0], i[1], i[2], i[3], i[4], i[5]
            )
        };
        if halves {
            // Halves at c ± δ, each with I/2 − (m/2)(δᵀδ E − δ δᵀ): together m, c and I.
            let delta = [0.05, -0.02, 0.03];
            let dd: f64 = delta.iter().map(|x| x * x).sum();
            let shifted = |sign: f64| std::array::from_fn(|k| c[k] + sign * delta[k]);
            let e = |a: usize, b: usize| if a == b { 1.0 } else { 0.0 };
            let part = |a: usize, b: usize, v: f64| {
                v / 2.0 - m / 2.0 * (dd * e(a, b) - delta[a] * delta[b])
            };
            let half = [
                part(0, 0, i[0]),
                part(1, 1, i[1]),
                part(2, 2, i[2]),
                part(0, 1, i[3]),
                part(0, 2, i[4]),
                part(1, 2, i[5]),
            ];
            bodies += &format!(
                "  <link name=\"end{link}\">{}</link>\n  <link name=\"half{link}\">{}</link>\n\
                 \x20 <joint name=\"glue{link}\" type=\"fixed\"><parent link=\"end{link}\"/><child link=\"half{link}\"/></joint>\n",
                inertial(m / 2.0, shifted(1.0), half),
                inertial(m / 2.0, shifted(-1.0), half),
            );
        } else {
            bodies += &format!(
                "  <link name=\"end{link}\">{}</link>\n",
                inertial(*m, *c, *i)
            );
        }
    }
    for link in 1..=links {
        xml = xml.replace(&format!("  <link name=\"end{link}\"/>\n"), "");
    }
    xml = xml.replace("</robot>\n", &format!("{bodies}</robot>\n"));
    (out, xml)
}

/// The import's mechanism file, from the table: rows, inertials about the centre of mass in
/// the DH frames, gravity turned into frame 0.
fn imported(table: &urdf::DhTable, gravity: [f64; 3]) -> String {
    let b = &table.base;
    let g0: Vec<f64> = (0..3)
        .map(|c| (0..3).map(|r| b[r][c] * gravity[r]).sum())
        .collect();
    let mut toml = format!(
        "angle_unit = \"radian\"\ngravity = [{:e}, {:e}, {:e}]\n",
        g0[0], g0[1], g0[2]
    );
    for (row, inertial) in table.rows.iter().zip(&table.inertials) {
        toml += &format!(
            "[[link]]\n{}theta = {:e}\nd = {:e}\na = {:e}\nalpha = {:e}\n",
            if row.prismatic {
                "joint = \"prismatic\"\n"
            } else {
                ""
            },
            row.theta,
            row.d,
            row.a,
            row.alpha
        );
        let i = inertial.as_ref().expect("every link carries a body");
        toml += &format!(
            "mass = {:e}\ncom = [{:e}, {:e}, {:e}]\ninertia = {{ ixx = {:e}, iyy = {:e}, izz = {:e}, ixy = {:e}, ixz = {:e}, iyz = {:e}, about = \"com\" }}\n",
            i.mass,
            i.com[0],
            i.com[1],
            i.com[2],
            i.inertia[0],
            i.inertia[1],
            i.inertia[2],
            i.inertia[3],
            i.inertia[4],
            i.inertia[5]
        );
    }
    toml
}

/// The inertials moved into the DH frames (merged across fixed joints by the parallel-axis
/// theorem) give the original arm's M(q) and G(q), whatever frames the table chose.
#[test]
fn the_imported_inertials_give_the_original_mass_matrix_and_gravity() {
    let mut rng = Rng(2829);
    for k in 0..12 {
        let links = 1 + k % 6;
        let halves = k % 2 == 1;
        let (original, xml) = random_dynamic_arm(&mut rng, links, halves);
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        let table = urdf::dh_table(&chain);
        // The last DH link carries its joint's child, the body, and the body's other half.
        let last = table.carried.last().unwrap();
        let mut expected = vec![format!("moved{links}"), format!("end{links}")];
        if halves {
            expected.push(format!("half{links}"));
        }
        assert_eq!(*last, expected);
        assert!(table.off_chain.is_empty());
        let toml = imported(&table, [0.5, -0.3, -9.81]);
        let (a, b) = (common::load_str(&original), common::load_str(&toml));
        for _ in 0..3 {
            let q: Vec<f64> = (0..links).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let point = Point {
                q,
                rates: vec![0.0; links],
                ..Default::default()
            };
            let (ra, rb) = (
                numeric::dynamics::kane(&a, &point),
                numeric::dynamics::kane(&b, &point),
            );
            for j in 0..links {
                assert!(
                    (ra.gravity[j] - rb.gravity[j]).abs() <= 1e-9 * (1.0 + ra.gravity[j].abs()),
                    "arm {k}: G[{j}] {} vs {}\n{original}\n{toml}",
                    ra.gravity[j],
                    rb.gravity[j]
                );
                for c in 0..links {
                    assert!(
                        (ra.mass[j][c] - rb.mass[j][c]).abs() <= 1e-9 * (1.0 + ra.mass[j][c].abs()),
                        "arm {k}: M[{j}][{c}] {} vs {}\n{original}\n{toml}",
                        ra.mass[j][c],
                        rb.mass[j][c]
                    );
                }
            }
        }
    }
}

/// The URDF's own equations of motion (composite rigid bodies for M, Newton–Euler for τ, G
/// and C q̇, on the URDF's frames and spatial inertias) equal Kane's equations on the 4×4
/// frames of the DH arm the URDF was written from, bodies split in halves across fixed
/// joints included: the two references share nothing but the geometry helpers.
#[test]
fn the_urdf_reference_equals_kanes_equations_on_the_dh_arm_it_describes() {
    let mut rng = Rng(2830);
    for k in 0..12 {
        let links = 1 + k % 6;
        let (original, xml) = random_dynamic_arm(&mut rng, links, k % 2 == 1);
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        let mech = common::load_str(&original);
        for _ in 0..3 {
            let mut draw =
                |lo, hi| -> Vec<f64> { (0..links).map(|_| rng.uniform(lo, hi)).collect() };
            let point = Point {
                q: draw(-3.0, 3.0),
                rates: draw(-2.0, 2.0),
                accels: draw(-2.0, 2.0),
                ..Default::default()
            };
            let kane = numeric::dynamics::kane(&mech, &point);
            let ours = numeric::urdf::dynamics(
                &chain,
                &point.q,
                &point.rates,
                &point.accels,
                [0.5, -0.3, -9.81],
            );
            let pairs = [
                ("M", kane.mass.concat(), ours.mass.concat()),
                ("G", kane.gravity.clone(), ours.gravity.clone()),
                ("C q̇", kane.coriolis.clone(), ours.velocity_terms.clone()),
                ("τ", kane.torque.clone(), ours.torque.clone()),
            ];
            for (name, a, b) in pairs {
                let scale = 1.0 + a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for (x, y) in a.iter().zip(&b) {
                    assert!(
                        (x - y).abs() <= 1e-12 * scale,
                        "arm {k}: {name} {a:?} vs {b:?}\n{xml}"
                    );
                }
            }
        }
    }
}

/// The import's proof fails when the table is wrong: a mass off by a thousandth fails M, G
/// and τ, a length off by a micrometre fails the tip's frame, on random URDFs whose true
/// tables pass.
#[test]
fn the_import_proof_fails_on_a_wrong_mass_or_length() {
    use dhomega::verify::{UrdfQuantity, verify_urdf};
    let mut rng = Rng(2831);
    for k in 0..6 {
        let links = 2 + k % 5;
        let (_, xml) = random_dynamic_arm(&mut rng, links, k % 2 == 0);
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        let table = urdf::dh_table(&chain);
        let file = urdf::mechanism_file(&chain, &table, "random.urdf");
        let check = |file: &str| {
            let mech = common::load_str(file);
            verify_urdf(&chain, &table, &mech, 20, 7, 1 << 22).unwrap()
        };
        let v = check(&file);
        assert!(v.passed(), "arm {k}: {v:?}\n{file}");
        // The first link's mass, a thousandth heavier.
        let at = file.find("\nmass = ").unwrap() + 8;
        let end = at + file[at..].find('\n').unwrap();
        let mass: f64 = file[at..end].parse().unwrap();
        let heavier = format!("{}{}{}", &file[..at], mass * 1.001, &file[end..]);
        let v = check(&heavier);
        assert!(!v.passed());
        let failed = |q| v.check(q).unwrap().error > v.tolerance;
        assert!(
            failed(UrdfQuantity::MassMatrix) && failed(UrdfQuantity::Torque),
            "arm {k}: {v:?}"
        );
        assert!(!failed(UrdfQuantity::Tip));
        // The last row's d, a micrometre longer.
        let at = file.rfind("\nd = ").unwrap() + 5;
        let end = at + file[at..].find('\n').unwrap();
        let d: f64 = file[at..end].parse().unwrap();
        let longer = format!("{}{:e}{}", &file[..at], d + 1e-6, &file[end..]);
        let v = check(&longer);
        assert!(
            v.check(UrdfQuantity::Tip).unwrap().error > v.tolerance,
            "arm {k}: {v:?}"
        );
    }
}

/// What the chain leaves out is said: a finger that moves with a joint of its own beside the
/// chain is not carried, and a camera and a flange fixed to the last link need --tip.
#[test]
fn parts_beside_the_chain_are_named_and_two_fixed_ends_need_a_tip() {
    let xml = r#"<robot name="r">
  <link name="base"/><link name="arm"/><link name="hand"/><link name="finger"/><link name="camera"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
  <joint name="wrist" type="fixed"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.1"/></joint>
  <joint name="grip" type="prismatic"><parent link="hand"/><child link="finger"/><axis xyz="0 1 0"/></joint>
  <joint name="eye" type="fixed"><parent link="hand"/><child link="camera"/></joint>
</robot>"#;
    let robot = urdf::parse(xml.as_bytes()).unwrap();
    let chain = robot.chain(None, Some("hand")).unwrap();
    let table = urdf::dh_table(&chain);
    assert_eq!(table.carried, [["arm", "hand", "camera"]]);
    assert_eq!(table.off_chain, ["finger"]);
    let two_ends = xml
        .replace("type=\"prismatic\"", "type=\"fixed\"")
        .replace("<joint name=\"grip\"", "<joint name=\"flange\"");
    let robot = urdf::parse(two_ends.as_bytes()).unwrap();
    assert_eq!(
        robot.chain(None, None).unwrap_err().to_string(),
        "the tree below `base` has 2 tips (`finger`, `camera`): say which with --tip"
    );
}

fn dhomega(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(args)
        .current_dir(common::root())
        .output()
        .unwrap()
}

/// A joint's `<dynamics damping friction>` becomes its row's `viscous` and `coulomb`: the UR5
/// with friction on every joint (its zeros made 0.5 and 1.25, on joint 3 a friction of 21
/// digits, written as the URDF writes it) imports with
/// them, passes the import's proof (which adds them to the URDF side's τ), and `verify
/// --dynamics` and `eval` take them; the shipped description's zeros give no friction.
#[test]
fn a_urdfs_joint_damping_and_friction_become_the_rows_viscous_and_coulomb_friction() {
    let source = std::fs::read_to_string(common::root().join("tests/urdf/ur5.urdf")).unwrap();
    assert!(source.contains("<dynamics damping=\"0.0\" friction=\"0.0\"/>"));
    let plain = dhomega(&["import", "tests/urdf/ur5.urdf", "--tip", "tool0"]);
    assert_eq!(plain.status.code(), Some(0));
    let plain = String::from_utf8(plain.stdout).unwrap();
    assert!(
        !plain.contains("viscous") && !plain.contains("coulomb"),
        "{plain}"
    );
    let mut k = 0;
    let with_friction = source
        .split("<dynamics damping=\"0.0\" friction=\"0.0\"/>")
        .map(|s| s.to_owned())
        .reduce(|a, b| {
            k += 1;
            // Joint 3's friction has more digits than a double keeps.
            let friction = if k == 3 {
                "0.25000000000000000001"
            } else {
                "1.25"
            };
            format!("{a}<dynamics damping=\"0.5\" friction=\"{friction}\"/>{b}")
        })
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let urdf_path = dir.path().join("ur5-friction.urdf");
    std::fs::write(&urdf_path, &with_friction).unwrap();
    let out = dhomega(&["import", urdf_path.to_str().unwrap(), "--tip", "tool0"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.matches("# the URDF's <dynamics damping friction>: viscous and Coulomb friction\nviscous = 0.5\ncoulomb = 1.25\n").count(),
        5,
        "{text}"
    );
    assert!(
        text.contains("viscous = 0.5\ncoulomb = 0.25000000000000000001\n"),
        "{text}"
    );
    let mech = common::load_str(&text);
    let f3 = dhomega::derive::drive::friction(&mech, 3).unwrap();
    assert_eq!(
        f3.display(dhomega::algebra::Notation::Unicode, mech.symbols())
            .to_string(),
        "1/2 Θ̇₃ + 0.25000000000000000001 sgn(Θ̇₃)",
        "joint 3's F = Fv q̇ + Fs sgn(q̇)"
    );
    let toml_path = dir.path().join("ur5-friction.toml");
    std::fs::write(&toml_path, &text).unwrap();
    let verified = dhomega(&["verify", toml_path.to_str().unwrap(), "--dynamics"]);
    assert_eq!(verified.status.code(), Some(0));
    let proof = dhomega(&[
        "verify",
        "--urdf",
        urdf_path.to_str().unwrap(),
        "--tip",
        "tool0",
    ]);
    assert_eq!(proof.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&proof.stdout).contains("τ:   ok"));
}

/// `dhomega import`: the UR5's description gives its golden mechanism file, which every
/// command reads; the heading says what was checked and where frame 0 and the tip are.
#[test]
fn import_prints_the_ur5s_mechanism_file_and_it_derives() {
    let out = dhomega(&["import", "tests/urdf/ur5-kinematics.urdf"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
    let text = String::from_utf8(out.stdout).unwrap();
    common::golden(
        &common::root().join("tests/golden/ur5-kinematics.import.toml"),
        &text,
    );
    let mech = common::load_str(&text);
    assert_eq!(mech.len(), 6);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ur5.toml");
    let written = dhomega(&[
        "import",
        "tests/urdf/ur5-kinematics.urdf",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(written.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    let derived = dhomega(&["derive", path.to_str().unwrap()]);
    assert_eq!(derived.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&derived.stdout).contains("ω₆₆ = "));
}

/// A refused URDF: exit 2, the located error on stderr, nothing on stdout or in `-o`'s file;
/// a hostile name cannot open a line of its own in the mechanism file.
#[test]
fn import_refuses_with_the_urdfs_line_and_column_and_escapes_names() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("arm.urdf.xacro");
    std::fs::write(
        &bad,
        "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"arm\">\n  <xacro:include filename=\"arm.xacro\"/>\n</robot>\n",
    )
    .unwrap();
    let target = dir.path().join("out.toml");
    let out = dhomega(&[
        "import",
        bad.to_str().unwrap(),
        "-o",
        target.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty() && !target.exists());
    let stderr = String::from_utf8(out.stderr).unwrap();
    let expected = format!(
        "error: <xacro:include> is a xacro macro, not URDF\n --> {}:2:3\n  |\n2 |   <xacro:include filename=\"arm.xacro\"/>\n  |   {}\n  = help: expand it with xacro first: `xacro robot.urdf.xacro > robot.urdf`\n",
        bad.display(),
        "^".repeat("<xacro:include filename=\"arm.xacro\"/>".len())
    );
    assert_eq!(stderr, expected);
    let unknown = dhomega(&["import", "tests/urdf/ur5-kinematics.urdf", "--tip", "hand"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&unknown.stderr)
            .starts_with("error: --tip names the link `hand`, which the file does not have\n"),
        "{}",
        String::from_utf8_lossy(&unknown.stderr)
    );
    // Names with a newline, a quote and a bidi control, in the robot, a joint and a link.
    let hostile = std::fs::read_to_string(common::root().join("tests/urdf/ur5-kinematics.urdf"))
        .unwrap()
        .replace(
            "name=\"ur5\"",
            "name=\"ur5&#10;[[link]]&#10;alpha = 0 &quot;\"",
        )
        .replace("\"elbow_joint\"", "\"elbow&#10;[[link]]&#x202E;\"")
        .replace("\"forearm_link\"", "\"fore&#10;[[link]]\"");
    let path = dir.path().join("hostile.urdf");
    std::fs::write(&path, hostile).unwrap();
    let out = dhomega(&["import", path.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(common::load_str(&text).len(), 6, "{text}");
    assert!(
        !text.contains('\u{202e}') && text.contains("elbow\\u{a}[[link]]\\u{202e}"),
        "{text}"
    );
    assert!(
        text.contains("name = \"ur5\\\\u{a}[[link]]\\\\u{a}alpha = 0 \\\"\""),
        "{text}"
    );
}

/// Axes a rounding away from parallel (a URDF's `3.141592653` for π, as the Lynxmotion AL5D's
/// description writes it) are parallel: no far-off common normal, no 0/0, a quarter-turn
/// twist, and `import` checks the motion.
#[test]
fn axes_a_rounding_away_from_parallel_are_parallel() {
    for pitch in ["3.141592653", "3.141592653589793", "1e-9", "0"] {
        let xml = format!(
            r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0" rpy="0 {pitch} 0"/><axis xyz="0 0 1"/></joint>
</robot>"#
        );
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let table = urdf::dh_table(&robot.chain(None, None).unwrap());
        let alpha = table.rows[0].alpha.abs();
        assert!(
            alpha == 0.0 || alpha == std::f64::consts::PI,
            "{pitch}: {:?}",
            table.rows
        );
        assert!(
            (table.rows[0].a - 0.3).abs() < 1e-12,
            "{pitch}: {:?}",
            table.rows
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.urdf");
        std::fs::write(&path, &xml).unwrap();
        let out = dhomega(&["import", path.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{pitch}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// `verify --urdf`: the import's check on demand, at `-k` configurations, as a report (each
/// quantity's largest difference, the verdict) or JSON; `--base` and `--tip` need `--urdf`,
/// and a chain past the joints an import checks is refused with a way out.
#[test]
fn verify_urdf_reports_the_imports_check() {
    let out = dhomega(&[
        "verify",
        "--urdf",
        "tests/urdf/ur5-kinematics.urdf",
        "-k",
        "20",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    common::golden(
        &common::root().join("tests/golden/ur5-kinematics.verify-urdf.txt"),
        &text,
    );
    let out = dhomega(&[
        "verify",
        "--urdf",
        "tests/urdf/ur5-kinematics.urdf",
        "--tip",
        "wrist_3_link",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["check"], "urdf");
    assert_eq!(json["passed"], true);
    assert_eq!(json["samples"], 100);
    let quantities: Vec<&str> = json["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["quantity"].as_str().unwrap())
        .collect();
    assert_eq!(
        quantities,
        ["tip", "mass_matrix", "gravity", "coriolis_qd", "tau"]
    );
    let out = dhomega(&["verify", "planar-3r", "--tip", "x"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--urdf"));
    let mut xml = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for k in 1..=1001 {
        xml += &format!(
            "<link name=\"l{k}\"/><joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{k}\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/></joint>",
            k - 1
        );
    }
    xml += "</robot>";
    let robot = urdf::parse(xml.as_bytes()).unwrap();
    let err = robot.chain(None, None).unwrap_err();
    assert_eq!(
        err.render("long.urdf", xml.as_bytes()),
        "error: the chain from `l0` to `l1001` has 1001 moving joints, past the 1000 an import checks\n --> long.urdf\n  = help: take a shorter chain, with --base and --tip\n"
    );
    assert!(robot.chain(None, Some("l1000")).is_ok());
}

/// Issue 28's real arms: the UR5 and the KUKA KR 16-2 (with their inertials) and the Panda
/// (kinematics only), as their makers' ROS packages describe them (`tests/urdf/README.md`
/// names the sources and licences). Each import has a golden, passes `verify --urdf`, and
/// turns as the shipped hand-written table does: every link's |ω| equal at random
/// configurations and rates (the two tables' link frames differ by fixed rotations). The
/// shipped KR 16 table counts joint 3 from KUKA's A3 − 90°, which the comparison adds. The
/// Panda imported in the modified convention to its link 7 is Franka's published table.
#[test]
fn real_arms_import_to_their_goldens_and_turn_as_the_shipped_tables() {
    use std::f64::consts::FRAC_PI_2;
    /// A URDF in tests/urdf, its --tip, its golden, the shipped table, and what that table
    /// adds to each joint variable.
    struct Case {
        file: &'static str,
        tip: Option<&'static str>,
        golden: &'static str,
        shipped: &'static str,
        offsets: [f64; 7],
    }
    let cases = [
        Case {
            file: "ur5",
            tip: Some("tool0"),
            golden: "ur5",
            shipped: "ur5",
            offsets: [0.0; 7],
        },
        Case {
            file: "panda_arm",
            tip: None,
            golden: "panda-arm",
            shipped: "franka-panda",
            offsets: [0.0; 7],
        },
        Case {
            file: "kr16_2",
            tip: None,
            golden: "kr16-2",
            shipped: "kuka-kr16",
            offsets: [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0],
        },
    ];
    let mut rng = Rng(2832);
    for Case {
        file,
        tip,
        golden,
        shipped,
        offsets,
    } in cases
    {
        let path = format!("tests/urdf/{file}.urdf");
        let mut args = vec!["import", path.as_str()];
        if let Some(t) = tip {
            args.extend(["--tip", t]);
        }
        let out = dhomega(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        common::golden(
            &common::root().join(format!("tests/golden/{golden}.import.toml")),
            &text,
        );
        args[0] = "verify";
        args.insert(1, "--urdf");
        let out = dhomega(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{file}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        let imported = common::load_str(&text);
        let table = common::load_str(dhomega::library::find(shipped).unwrap().text);
        if shipped == "franka-panda" {
            // Franka's own table (modified, without the flange) is the import's, row for row.
            let out = dhomega(&[
                "import",
                &path,
                "--convention",
                "modified",
                "--tip",
                "panda_link7",
            ]);
            let modified = common::load_str(&String::from_utf8(out.stdout).unwrap());
            for j in 1..=table.len() {
                let (x, y) = (table.link(j), modified.link(j));
                assert_eq!(
                    (
                        x.alpha.value.radians(),
                        x.theta.value.radians(),
                        &x.a.value,
                        &x.d.value
                    ),
                    (
                        y.alpha.value.radians(),
                        y.theta.value.radians(),
                        &y.a.value,
                        &y.d.value
                    ),
                    "{file}: row {j}"
                );
            }
        }
        let n = imported.len();
        assert_eq!(n, table.len(), "{file}");
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let rates: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let at = |q: Vec<f64>| Point {
                q,
                rates: rates.clone(),
                ..Default::default()
            };
            let ours = numeric::classic(&imported, &at(q.clone()));
            let theirs = numeric::classic(
                &table,
                &at(q.iter().zip(offsets).map(|(x, o)| x + o).collect()),
            );
            for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
                let norm = |w: [f64; 3]| w.iter().map(|x| x * x).sum::<f64>().sqrt();
                assert!(
                    (norm(a.local) - norm(b.local)).abs() < 1e-12,
                    "{file}: |ω| of link {} {:?} against {shipped}'s {:?}",
                    i + 1,
                    a.local,
                    b.local
                );
            }
        }
    }
}

/// A random arm of numbers for `export`: standard or modified, prismatic joints, general
/// and quarter-turn angles, lengths, and inertial data about the centre of mass or the
/// origin (made so that the tensor about the centre of mass is a body's), in metres and
/// with gravity [0, 0, -9.81] or another.
fn random_export_file(rng: &mut Rng, links: usize) -> String {
    let mut text = String::from("angle_unit = \"radian\"\n");
    if rng.below(2) == 0 {
        text += "convention = \"modified\"\n";
    }
    if rng.below(2) == 0 {
        text += "gravity = [0, 0, -9.81]\n";
    } else {
        text += "gravity = [1.5, -2, -9]\n";
    }
    let about = if rng.below(2) == 0 { "com" } else { "origin" };
    for _ in 0..links {
        text += "[[link]]\n";
        let angle = |rng: &mut Rng| {
            if rng.below(2) == 0 {
                format!("\"{}deg\"", 90 * (rng.below(5) as i64 - 2))
            } else {
                format!("{:e}", rng.uniform(-3.0, 3.0))
            }
        };
        if rng.below(4) == 0 {
            text += "joint = \"prismatic\"\n";
        }
        if rng.below(2) == 0 {
            text += &format!(
                "limits = [{:e}, {:e}]\n",
                rng.uniform(-3.0, -0.1),
                rng.uniform(0.1, 3.0)
            );
        }
        text += &format!("theta = {}\nalpha = {}\n", angle(rng), angle(rng));
        text += &format!(
            "a = {:e}\nd = {:e}\n",
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5)
        );
        let m = rng.uniform(0.5, 3.0);
        let c: [f64; 3] = std::array::from_fn(|_| rng.uniform(-0.2, 0.2));
        let mut i = [
            rng.uniform(0.5, 1.0),
            rng.uniform(0.5, 1.0),
            rng.uniform(0.5, 1.0),
            rng.uniform(-0.05, 0.05),
            rng.uniform(-0.05, 0.05),
            rng.uniform(-0.05, 0.05),
        ];
        if about == "origin" {
            // I_O = I_c + m (cᵀc E − c cᵀ).
            let cc = c.iter().map(|x| x * x).sum::<f64>();
            let shift = [
                cc - c[0] * c[0],
                cc - c[1] * c[1],
                cc - c[2] * c[2],
                -c[0] * c[1],
                -c[0] * c[2],
                -c[1] * c[2],
            ];
            for (t, s) in i.iter_mut().zip(shift) {
                *t += m * s;
            }
        }
        text += &format!(
            "mass = {m:e}\ncom = [{:e}, {:e}, {:e}]\ninertia = {{ ixx = {:e}, iyy = {:e}, izz = {:e}, ixy = {:e}, ixz = {:e}, iyz = {:e}, about = \"{about}\" }}\n",
            c[0], c[1], c[2], i[0], i[1], i[2], i[3], i[4], i[5]
        );
    }
    text
}

/// `count` random arms of `least` to `least + spread − 1` links ([`random_export_file`]), half
/// of them with drive trains: a URDF keeps a viscous and a one-valued Coulomb friction
/// (`<dynamics damping friction>`) and leaves the rest out.
fn random_export_files(rng: &mut Rng, count: usize, least: usize, spread: usize) -> Vec<String> {
    (0..count)
        .map(|k| {
            let file = random_export_file(rng, least + k % spread);
            if k % 2 == 0 {
                common::with_random_drives(rng, &file, false)
            } else {
                file
            }
        })
        .collect()
}

/// Every shipped mechanism of numbers and random arms, exported and imported back: the tip
/// frame (the import's base · T_0,n · tool against the original's T_0,n, in metres), every
/// link's |ω|, and M, C q̇, G and τ are the same at random states (G where the original's
/// gravity is the [0, 0, −9.81] a URDF's tools assume). The PUMA 560's, the UR5's and the
/// Panda's tables come back row for row; others may differ by DH's own freedom (the
/// direction of x_i where θ_i is ±90°, the last row's α in the tool).
#[test]
fn export_then_import_keeps_the_kinematics_and_the_dynamics() {
    use dhomega::command::{ExportFormat, ImportOptions, export, import};
    let mut files: Vec<(String, String)> = common::shipped_loaded()
        .into_iter()
        .filter_map(|(name, _)| {
            let text =
                std::fs::read_to_string(common::root().join(format!("mechanisms/{name}.toml")))
                    .ok()?;
            Some((name, text))
        })
        .collect();
    let mut rng = Rng(2833);
    for (k, file) in random_export_files(&mut rng, 12, 1, 7)
        .into_iter()
        .enumerate()
    {
        files.push((format!("random {k}"), file));
    }
    let mut exported = 0;
    let mut frictions = 0;
    for (name, text) in &files {
        let driven = common::load_str(text);
        let held = urdf::held_by_urdf(&driven);
        // The rigid bodies, compared below; the friction the URDF holds, compared apart.
        let mech = driven.without_drive_train();
        let xml = match export(&driven, name, ExportFormat::Urdf) {
            Ok(xml) => xml,
            Err(e) => {
                // Only a symbol stops an export of a shipped mechanism.
                assert!(e.to_string().contains("is the symbol"), "{name}: {e}");
                continue;
            }
        };
        exported += 1;
        let n = mech.len();
        let tip = match mech.convention() {
            dhomega::mechanism::Convention::Standard => format!("frame{n}"),
            dhomega::mechanism::Convention::Modified => format!("link{n}"),
        };
        let options = ImportOptions {
            base: None,
            tip: Some(tip.clone()),
            convention: mech.convention(),
        };
        let toml = import("x.urdf", xml.as_bytes(), &options)
            .unwrap_or_else(|e| panic!("{name}: {e}\n{xml}"));
        let back_driven = common::load_str(&toml);
        // Each joint's viscous and one-valued Coulomb friction come back, exactly.
        for j in 1..=n {
            let (x, y) = (
                dhomega::derive::drive::friction(&held, j).unwrap(),
                dhomega::derive::drive::friction(&back_driven, j).unwrap(),
            );
            assert_eq!(x, y, "{name}: joint {j}'s friction\n{text}\n{xml}\n{toml}");
            assert!(
                back_driven
                    .link(j)
                    .drive
                    .as_ref()
                    .is_none_or(|d| d.rotor_inertia.is_none())
            );
            frictions += usize::from(!x.is_zero());
        }
        let back = back_driven.without_drive_train();
        // Limits come back (a prismatic joint's in metres).
        for j in 1..=n {
            let unit = match mech.link(j).joint {
                dhomega::mechanism::JointKind::Prismatic => urdf::metres(mech.length_unit()),
                dhomega::mechanism::JointKind::Revolute => 1.0,
            };
            let range = |m: &dhomega::mechanism::Mechanism, u: f64| {
                m.link(j)
                    .limits
                    .as_ref()
                    .map(|l| [l.lower * u, l.upper * u])
            };
            let (x, y) = (range(&mech, unit), range(&back, 1.0));
            assert_eq!(x.is_some(), y.is_some(), "{name}: row {j}'s limits\n{toml}");
            if let (Some(x), Some(y)) = (x, y) {
                assert!(
                    (x[0] - y[0]).abs() < 1e-12 && (x[1] - y[1]).abs() < 1e-12,
                    "{name}: row {j}"
                );
            }
        }
        // Tables the import's rules reproduce (zero offsets, x_i's direction from them) come
        // back row for row.
        if ["puma560", "ur5", "franka-panda"].contains(&name.as_str()) {
            for j in 1..=n {
                let (x, y) = (mech.link(j), back.link(j));
                let length = |l: &dhomega::mechanism::Length| match l {
                    dhomega::mechanism::Length::Number(v) => *v,
                    dhomega::mechanism::Length::Symbol(_) => f64::NAN,
                };
                let pairs = [
                    (x.theta.value.radians(), y.theta.value.radians()),
                    (x.alpha.value.radians(), y.alpha.value.radians()),
                    (Some(length(&x.a.value)), Some(length(&y.a.value))),
                    (Some(length(&x.d.value)), Some(length(&y.d.value))),
                ];
                for (u, v) in pairs {
                    assert!(
                        (u.unwrap() - v.unwrap()).abs() < 1e-12,
                        "{name}: row {j}\n{toml}"
                    );
                }
            }
        }
        let scale = urdf::metres(mech.length_unit());
        let g = [("g".to_owned(), 9.81)]
            .into_iter()
            .collect::<std::collections::BTreeMap<_, _>>();
        for _ in 0..4 {
            let draw = |rng: &mut Rng, r: f64| -> Vec<f64> {
                (0..n).map(|_| rng.uniform(-r, r)).collect()
            };
            let q = draw(&mut rng, 3.0);
            let point = Point {
                q: q.clone(),
                rates: draw(&mut rng, 1.0),
                accels: draw(&mut rng, 1.0),
                symbols: g.clone(),
            };
            // A prismatic joint's variable, in metres.
            let back_point = Point {
                q: (0..n)
                    .map(|j| match mech.link(j + 1).joint {
                        dhomega::mechanism::JointKind::Prismatic => q[j] * scale,
                        dhomega::mechanism::JointKind::Revolute => q[j],
                    })
                    .collect(),
                rates: point
                    .rates
                    .iter()
                    .enumerate()
                    .map(|(j, r)| match mech.link(j + 1).joint {
                        dhomega::mechanism::JointKind::Prismatic => r * scale,
                        dhomega::mechanism::JointKind::Revolute => *r,
                    })
                    .collect(),
                ..point.clone()
            };
            let ours = numeric::dynamics::frames(&mech, &point)[n];
            let theirs = placed_tip(&back, &back_point);
            for r in 0..3 {
                for c in 0..4 {
                    let unit = if c == 3 { scale } else { 1.0 };
                    assert!(
                        (ours[r][c] * unit - theirs[r][c]).abs() < 1e-9,
                        "{name}: tip {ours:?} against {theirs:?}\n{toml}"
                    );
                }
            }
            let (a, b) = (
                numeric::classic(&mech, &point),
                numeric::classic(&back, &back_point),
            );
            for (x, y) in a.iter().zip(&b) {
                let norm = |w: [f64; 3]| w.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(
                    (norm(x.local) - norm(y.local)).abs() < 1e-9,
                    "{name}: |ω|\n{toml}"
                );
            }
            if scale != 1.0 || !mech.has_inertial_data() {
                continue;
            }
            let (ra, rb) = (
                numeric::dynamics::kane(&mech, &point),
                numeric::dynamics::kane(&back, &point),
            );
            let same_gravity = numeric::dynamics::gravity(&mech, &point) == [0.0, 0.0, -9.81];
            let pairs = [
                ("M", ra.mass.concat(), rb.mass.concat(), true),
                ("C q̇", ra.coriolis.clone(), rb.coriolis.clone(), true),
                ("G", ra.gravity.clone(), rb.gravity.clone(), same_gravity),
                ("τ", ra.torque.clone(), rb.torque.clone(), same_gravity),
            ];
            for (what, x, y, compared) in pairs {
                if !compared {
                    continue;
                }
                let s = 1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (u, v) in x.iter().zip(&y) {
                    assert!(
                        (u - v).abs() <= 1e-9 * s,
                        "{name}: {what} {x:?} against {y:?}\n{text}\n{toml}"
                    );
                }
            }
        }
    }
    assert!(exported >= 15, "{exported} exported");
    assert!(
        frictions >= 5,
        "only {frictions} joints with friction came back"
    );
}

/// `dhomega export`: the shipped PUMA 560 (standard, a massless inertia on link 1) and Panda
/// (modified) as URDFs, pinned; a symbolic table is refused, naming the symbol, exit 2.
#[test]
fn export_writes_the_shipped_arms_as_urdf_and_refuses_symbols() {
    for name in ["puma560", "franka-panda"] {
        let out = dhomega(&["export", name]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        common::golden(
            &common::root().join(format!("tests/golden/{name}.export.urdf")),
            &String::from_utf8(out.stdout).unwrap(),
        );
    }
    let out = dhomega(&["export", "planar-3r", "--format", "urdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: link 1's a is the symbol `L1`, and a URDF holds numbers only\n --> planar-3r:8:10\n  |\n8 | a     = [\"L1\", \"L2\", \"L3\"]\n  |          ^^^^\n  = help: give it a number in the file (or in a copy of it for the export)\n"
    );
    // A symbol in a [base] is located as well.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sym.toml");
    std::fs::write(
        &path,
        "[[link]]\nalpha = 0\na = 0.5\n\n[base]\nxyz = [0, \"h\", 0]\n",
    )
    .unwrap();
    let out = dhomega(&["export", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        format!(
            "error: the file's [base] xyz is the symbol `h`, and a URDF holds numbers only\n --> {}:6:11\n  |\n6 | xyz = [0, \"h\", 0]\n  |           ^^^\n  = help: give it a number in the file (or in a copy of it for the export)\n",
            path.display()
        )
    );
}

/// urdfdom, the parser RViz, robot_state_publisher and MoveIt load a robot description with,
/// reads every URDF `export` writes: each shipped mechanism of numbers, one with a `[base]` and
/// a `[tool]`, and random arms. `check_urdf` prints the tree, which must be the chain of links
/// from the root to the last frame.
#[test]
fn urdfdoms_check_urdf_reads_every_exported_urdf_as_one_chain() {
    use dhomega::command::{ExportFormat, export};
    let dir = tempfile::tempdir().unwrap();
    let probe = dir.path().join("probe.urdf");
    std::fs::write(&probe, "<robot name=\"p\"><link name=\"a\"/></robot>\n").unwrap();
    let found = std::process::Command::new("check_urdf")
        .arg(&probe)
        .output()
        .is_ok_and(|o| o.status.success());
    if !common::present(
        found,
        "exported URDFs read by urdfdom (RViz's parser)",
        "`check_urdf` is not on the PATH",
        "install liburdfdom-tools",
    ) {
        return;
    }
    let mut files: Vec<(String, String)> = dhomega::library::SHIPPED
        .iter()
        .map(|m| (m.name.to_owned(), m.text.to_owned()))
        .filter(|(_, text)| {
            let mech = common::load_str(text);
            export(&mech, "x", ExportFormat::Urdf).is_ok()
        })
        .collect();
    assert!(files.len() >= 6, "{}", files.len());
    files.push(placed_puma());
    let mut rng = Rng(2835);
    for k in 0..6 {
        files.push((format!("random{k}"), random_export_file(&mut rng, 1 + k)));
    }
    for (name, text) in &files {
        let mech = common::load_str(text);
        let xml = export(&mech, name, ExportFormat::Urdf).unwrap();
        let path = dir.path().join(format!("{name}.urdf"));
        std::fs::write(&path, &xml).unwrap();
        let out = std::process::Command::new("check_urdf")
            .arg(&path)
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{name}: {said}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let root = if mech.base().is_some() {
            "base"
        } else {
            "link0"
        };
        assert!(
            said.contains(&format!("root Link: {root} has 1 child(ren)")),
            "{name}: {said}"
        );
        // One child per link down the chain: link0 … link n, the last frame, the tool.
        let n = mech.len();
        let last = match (mech.tool(), mech.convention()) {
            (Some(_), _) => "tool".to_owned(),
            (None, dhomega::mechanism::Convention::Standard) => format!("frame{n}"),
            (None, dhomega::mechanism::Convention::Modified) => format!("link{n}"),
        };
        assert!(
            said.contains(&format!("child(1):  {last}\n")),
            "{name}: {said}"
        );
        assert!(!said.contains("child(2)"), "{name}: {said}");
    }
}

/// The PUMA 560 laid on its side, turned by 60° and lifted by a `[base]`, with a `[tool]`
/// turned by 15° more than a half turn: the base turns gravity in frame 0, and the angles that
/// are no quarter turns are atoms of their own.
fn placed_puma() -> (String, String) {
    (
        "puma560-placed".to_owned(),
        format!(
            "{}\n[base]\nxyz = [0.1, -0.2, 0.672]\nrpy = [\"90deg\", 0, \"-60deg\"]\n\n[tool]\nxyz = [0, 0.05, 0.1]\nrpy = [0, \"180deg\", \"15deg\"]\n",
            dhomega::library::find("puma560").unwrap().text
        ),
    )
}

/// Runs a consumer's Python `script` on the cases file; what it prints, once it succeeded.
fn run_python(script: &str, cases: &std::path::Path) -> String {
    let out = std::process::Command::new("python3")
        .args(["-c", script, cases.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The URDFs `export` writes of three shipped arms, the PUMA placed by a `[base]` and a
/// `[tool]`, and eight random arms, in `dir`, each with a random state and dhomega's numbers
/// there (its nested programs' τ, M and G, and the tip's frame by the 4×4 reference), as
/// JSON cases for an outside consumer.
fn exported_cases(dir: &std::path::Path) -> std::path::PathBuf {
    use dhomega::command::{ExportFormat, export};
    use dhomega::derive::rnea::{Function, program};
    let mut files: Vec<(String, String)> = ["puma560", "franka-panda", "stanford-arm"]
        .iter()
        .map(|n| {
            (
                n.to_string(),
                dhomega::library::find(n).unwrap().text.to_owned(),
            )
        })
        .collect();
    files.push(placed_puma());
    let mut rng = Rng(2834);
    for (k, file) in random_export_files(&mut rng, 8, 2, 6)
        .into_iter()
        .enumerate()
    {
        files.push((format!("random{k}"), file));
    }
    let mut cases = Vec::new();
    for (name, text) in &files {
        // The file as it is, drive train and all: the URDF holds the rigid bodies, which its
        // readers' dynamics compute, and each joint's <dynamics damping friction>.
        let driven = common::load_str(text);
        let xml = export(&driven, name, ExportFormat::Urdf).unwrap();
        let held = urdf::held_by_urdf(&driven);
        let mech = driven.without_drive_train();
        // Fv and Fs of each joint from F(q̇) at q̇ = 1 and 2 (F = Fv q̇ + Fs sgn q̇).
        let (damping, friction): (Vec<f64>, Vec<f64>) = (1..=mech.len())
            .map(|j| {
                let f = dhomega::derive::drive::friction(&held, j).unwrap();
                let at = |rate: f64| {
                    let mut rates = vec![0.0; mech.len()];
                    rates[j - 1] = rate;
                    let point = Point {
                        q: vec![0.0; mech.len()],
                        rates,
                        ..Default::default()
                    };
                    f.eval(|a| point.atom(&held, a))
                };
                let fv = at(2.0) - at(1.0);
                (fv, at(1.0) - fv)
            })
            .unzip();
        let path = dir.join(format!("{name}.urdf"));
        std::fs::write(&path, &xml).unwrap();
        let n = mech.len();
        let draw =
            |rng: &mut Rng, r: f64| -> Vec<f64> { (0..n).map(|_| rng.uniform(-r, r)).collect() };
        let point = Point {
            q: draw(&mut rng, 3.0),
            rates: draw(&mut rng, 1.0),
            accels: draw(&mut rng, 1.0),
            ..Default::default()
        };
        let run = |f| {
            program(&mech, f, 1 << 22)
                .unwrap()
                .eval(|a| point.atom(&mech, a))
        };
        let g = numeric::dynamics::gravity(&mech, &point);
        let tip = numeric::mul(
            &numeric::dynamics::frames(&mech, &point)[n],
            &numeric::fixed_transform(&mech, dhomega::mechanism::Fixed::Tool, &point),
        );
        let tip_link = match (mech.tool(), mech.convention()) {
            (Some(_), _) => "tool".to_owned(),
            (None, dhomega::mechanism::Convention::Standard) => format!("frame{n}"),
            (None, dhomega::mechanism::Convention::Modified) => format!("link{n}"),
        };
        cases.push(serde_json::json!({
            "name": name,
            "urdf": path.to_str().unwrap(),
            "placed": mech.base().is_some(),
            "massive": mech.has_inertial_data(),
            "tip_link": tip_link,
            "tip": tip,
            "q": point.q, "v": point.rates, "a": point.accels, "g": g,
            "tau": run(Function::InverseDynamics),
            "mass": run(Function::MassMatrix),
            "gravity": run(Function::Gravity),
            "damping": damping,
            "friction": friction,
            // τ with the friction the URDF holds, which Robotics Toolbox's rne adds.
            "tau_with_friction": program(&held, Function::InverseDynamics, 1 << 22)
                .unwrap()
                .eval(|a| point.atom(&held, a)),
        }));
    }
    let cases_path = dir.join("cases.json");
    std::fs::write(&cases_path, serde_json::to_string(&cases).unwrap()).unwrap();
    cases_path
}

/// The exported URDFs in their real consumer: Pinocchio loads each (shipped arms with
/// inertial data and random ones, standard and modified, prismatic joints), and its
/// composite-rigid-body M, Newton–Euler τ and gravity, with the file's gravity, equal the
/// numbers of dhomega's own nested programs (those `codegen --dynamics` writes).
#[test]
fn pinocchio_reads_the_exported_urdfs_with_dhomegas_dynamics() {
    if !common::python_package("pinocchio", "pin", "exported URDFs read by Pinocchio") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cases_path = exported_cases(dir.path());
    let script = r#"
import json, sys
import numpy as np
import pinocchio as pin
worst = 0.0
frictions = 0
for case in json.load(open(sys.argv[1])):
    model = pin.buildModelFromUrdf(case["urdf"])
    data = model.createData()
    model.gravity.linear = np.array(case["g"])
    q = pin.integrate(model, pin.neutral(model), np.array(case["q"]))
    v, a = np.array(case["v"]), np.array(case["a"])
    n = model.nv
    assert n == len(case["q"]), (case["name"], n)
    tau = pin.rnea(model, data, q, v, a)
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    gravity = pin.computeGeneralizedGravity(model, data, q)
    checked = (("tau", tau), ("mass", mass.reshape(-1)), ("gravity", gravity),
               ("damping", model.damping), ("friction", model.friction))
    frictions += int(np.count_nonzero(model.friction) + np.count_nonzero(model.damping))
    for key, ours in checked:
        theirs = np.array(case[key])
        scale = 1.0 + np.max(np.abs(theirs))
        error = float(np.max(np.abs(ours - theirs)) / scale)
        if not error <= 1e-9:
            print("MISMATCH", case["name"], key, list(ours), list(theirs))
            sys.exit(1)
        worst = max(worst, error)
print("pinocchio", pin.__version__, "cases", len(json.load(open(sys.argv[1]))), "worst", worst, "frictions", frictions)
"#;
    let said = run_python(script, &cases_path.clone());
    assert!(said.contains("cases 12"), "{said}");
    let frictions: usize = said
        .split("frictions ")
        .nth(1)
        .and_then(|t| t.trim().parse().ok())
        .unwrap_or(0);
    assert!(
        frictions >= 10,
        "Pinocchio read only {frictions} damping and friction values: {said}"
    );
}

/// Robotics Toolbox for Python reads the URDFs `export` writes (`Robot.URDF`): its forward
/// kinematics of the last link equals the table's tip frame (base · T_0n · tool), and its
/// Newton–Euler `rne`, with the file's gravity, equals dhomega's τ. The toolbox's `rne` takes
/// gravity in the frame of its first moving link's parent and does not turn it by a URDF's
/// fixed root joint, so τ is compared on the arms without a `[base]` (Pinocchio, above, checks
/// the placed one), and it refuses an arm without masses (the Stanford arm's file has none).
#[test]
fn robotics_toolbox_reads_the_exported_urdfs_with_dhomegas_kinematics_and_dynamics() {
    if !common::python_package(
        "roboticstoolbox",
        "roboticstoolbox-python",
        "exported URDFs read by Robotics Toolbox",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cases_path = exported_cases(dir.path());
    let script = r#"
import json, sys, warnings
import numpy as np
import roboticstoolbox as rtb
warnings.simplefilter("ignore")
worst, compared = 0.0, 0
cases = json.load(open(sys.argv[1]))
for case in cases:
    robot = rtb.Robot.URDF(case["urdf"])
    q, v, a = (np.array(case[k]) for k in ("q", "v", "a"))
    assert robot.n == len(q), (case["name"], robot.n)
    pairs = [("tip", robot.fkine(q, end=case["tip_link"]).A.reshape(-1), np.array(case["tip"]).reshape(-1))]
    if case["massive"] and not case["placed"]:
        # The toolbox 1.5 reads a URDF's <dynamics friction> as its viscous B and leaves
        # damping out (the URDF's friction is Coulomb's): B and Tc set here as URDF means
        # them, its rne adds B q̇ + Tc sgn(q̇) to the bodies' τ.
        for link, damping, friction in zip([l for l in robot.links if l.isjoint], case["damping"], case["friction"]):
            link.B, link.Tc = damping, [friction, -friction]
        pairs.append(("tau", robot.rne(q, v, a, gravity=case["g"]), np.array(case["tau_with_friction"])))
        compared += 1
    for key, ours, theirs in pairs:
        scale = 1.0 + np.max(np.abs(theirs))
        error = float(np.max(np.abs(ours - theirs)) / scale)
        if not error <= 1e-9:
            print("MISMATCH", case["name"], key, list(ours), list(theirs))
            sys.exit(1)
        worst = max(worst, error)
print("roboticstoolbox", rtb.__version__, "cases", len(cases), "tau", compared, "worst", worst)
"#;
    let said = run_python(script, &cases_path);
    assert!(said.contains("cases 12 tau 10"), "{said}");
}

/// `import --convention modified`: on random URDFs (arbitrary axes and origins, prismatic
/// and fixed joints, an inertial on every link) the modified table passes the import's proof
/// as the standard one does (tip frame, M, G, C q̇, τ), and it is the standard table with α
/// and a one row later.
#[test]
fn the_modified_import_is_proven_as_the_standard_one() {
    use dhomega::mechanism::Convention;
    use dhomega::verify::verify_urdf;
    let mut rng = Rng(2835);
    for k in 0..10 {
        let mut xml = random_urdf(&mut rng, 1 + k % 6);
        for l in 1..=20 {
            let inertial = format!(
                "<link name=\"l{l}\"><inertial><origin xyz=\"{:e} {:e} {:e}\" rpy=\"{:e} {:e} {:e}\"/><mass value=\"{:e}\"/>\
                 <inertia ixx=\"0.8\" iyy=\"0.6\" izz=\"0.5\" ixy=\"0.01\" ixz=\"-0.02\" iyz=\"0.03\"/></inertial></link>",
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-3.0, 3.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.0, 3.0),
                rng.uniform(0.5, 3.0),
            );
            xml = xml.replace(&format!("<link name=\"l{l}\"/>"), &inertial);
        }
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        let standard = urdf::dh_table(&chain);
        let modified = urdf::dh_table_in(&chain, Convention::Modified);
        for (j, row) in modified.rows.iter().enumerate() {
            let before = j.checked_sub(1).map(|i| &standard.rows[i]);
            assert_eq!(row.alpha, before.map_or(0.0, |b| b.alpha), "{xml}");
            assert_eq!(row.a, before.map_or(0.0, |b| b.a), "{xml}");
            assert_eq!(
                (row.theta, row.d),
                (standard.rows[j].theta, standard.rows[j].d)
            );
        }
        for table in [&standard, &modified] {
            let file = urdf::mechanism_file(&chain, table, "random.urdf");
            let mech = common::load_str(&file);
            assert_eq!(mech.convention(), table.convention);
            let v = verify_urdf(&chain, table, &mech, 10, 3, 1 << 22).unwrap();
            assert!(v.passed(), "arm {k}, {:?}: {v:?}\n{file}", table.convention);
        }
    }
}

/// A decimal of at most 17 fractional digits as an exact integer count of 1e-17.
fn e17(text: &str) -> i128 {
    let (negative, digits) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text),
    };
    let (whole, fraction) = digits.split_once('.').unwrap_or((digits, ""));
    assert!(fraction.len() <= 17, "{text}");
    let value: i128 = format!("{whole}{fraction:0<17}").parse().unwrap();
    if negative { -value } else { value }
}

/// CAD precision comes through exactly: a chain whose rotations are quarter turns, with
/// 17-digit origins (as CAD exports write them, past what a double holds), imports to the
/// table it was written from, every length the decimal written, digit for digit; and a sum
/// of two (the last link's d and a flange on its axis) is their exact sum.
#[test]
fn cad_precision_lengths_come_through_exactly() {
    let mut rng = Rng(2836);
    for k in 0..8 {
        let links = 2 + k % 5;
        let digits = |rng: &mut Rng| format!("{:.17}", rng.uniform(-0.5, 0.5));
        let mut xml = String::from("<robot name=\"cad\"><link name=\"base\"/>\n");
        let mut parent = "base".to_owned();
        let mut rows = Vec::new();
        for i in 1..=links {
            // Twists of ±90° (no two axes parallel, so each row keeps its own d and a), and 0
            // on the last row, whose z a flange then continues.
            let alpha = match (i == links, rng.below(2)) {
                (true, _) => "0",
                (false, 0) => "1.5707963267948966",
                (false, _) => "-1.5707963267948966",
            };
            let (a, d) = (digits(&mut rng), digits(&mut rng));
            xml += &format!(
                "<link name=\"moved{i}\"/><link name=\"end{i}\"/>\
                 <joint name=\"q{i}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"moved{i}\"/><axis xyz=\"0 0 1\"/></joint>\
                 <joint name=\"f{i}\" type=\"fixed\"><parent link=\"moved{i}\"/><child link=\"end{i}\"/><origin xyz=\"{a} 0 {d}\" rpy=\"{alpha} 0 0\"/></joint>\n"
            );
            rows.push((a, d));
            parent = format!("end{i}");
        }
        let flange = digits(&mut rng);
        xml += &format!(
            "<link name=\"flange\"/><joint name=\"f\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"flange\"/><origin xyz=\"0 0 {flange}\"/></joint>\n</robot>\n"
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cad.urdf");
        std::fs::write(&path, &xml).unwrap();
        let out = dhomega(&["import", path.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let file = String::from_utf8(out.stdout).unwrap();
        let value = |key: &str, row: usize| -> i128 {
            let block = file.split("[[link]]").nth(row).unwrap();
            let line = block
                .lines()
                .find(|l| l.starts_with(&format!("{key} = ")))
                .unwrap();
            e17(&line[key.len() + 3..])
        };
        for (i, (a, d)) in rows.iter().enumerate() {
            let row = i + 1;
            let (want_a, want_d) = if row < links {
                (e17(a), e17(d))
            } else {
                // Frame n: the flange's foot on the last axis, x_n = x_{n−1}.
                (0, e17(d) + e17(&flange))
            };
            assert_eq!(
                value("a", row),
                want_a,
                "arm {k} row {row} a\n{xml}\n{file}"
            );
            assert_eq!(
                value("d", row),
                want_d,
                "arm {k} row {row} d\n{xml}\n{file}"
            );
        }
    }
}

/// The exact path's rules are the floating-point table's: on random chains whose rotations
/// are quarter turns (axes along frame axes, parallel, perpendicular, intersecting and
/// coincident ones, fixed and prismatic joints, 17-digit and short origins), every table
/// whose angles are quarter turns is exact, and the import's proof holds in both
/// conventions.
#[test]
fn quarter_turn_chains_are_exact_and_proven() {
    use dhomega::mechanism::Convention;
    use dhomega::verify::verify_urdf;
    let mut rng = Rng(2837);
    let mut exact_rows = 0;
    for k in 0..24 {
        let mut xml = String::from("<robot name=\"q\"><link name=\"l0\"/>\n");
        let moving = 1 + k % 6;
        let (mut left, mut i) = (moving, 0);
        while left > 0 {
            i += 1;
            let kind = match rng.below(5) {
                0 => "fixed",
                1 => "prismatic",
                _ => "revolute",
            };
            if kind != "fixed" {
                left -= 1;
            }
            let q = |rng: &mut Rng| {
                [
                    "0",
                    "1.5707963267948966",
                    "-1.5707963267948966",
                    "3.141592653589793",
                ][rng.below(4) as usize]
            };
            let x = |rng: &mut Rng| match rng.below(3) {
                0 => "0".to_owned(),
                1 => format!("{:.17}", rng.uniform(-0.5, 0.5)),
                _ => format!("{:.3}", rng.uniform(-0.5, 0.5)),
            };
            let axis = ["1 0 0", "0 1 0", "0 0 1", "0 0 -1", "-1 0 0"][rng.below(5) as usize];
            xml += &format!(
                "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
                 <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{axis}\"/></joint>\n",
                i - 1,
                x(&mut rng),
                x(&mut rng),
                x(&mut rng),
                q(&mut rng),
                q(&mut rng),
                q(&mut rng),
            );
        }
        xml += "</robot>\n";
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        for convention in [Convention::Standard, Convention::Modified] {
            let table = urdf::dh_table_in(&chain, convention);
            // An offset across two axes between parallel joints makes a θ that is no quarter
            // turn: that table is not exact, and says so by its doubles.
            let quarter = |x: f64| (x / std::f64::consts::FRAC_PI_2).fract() == 0.0;
            if table
                .rows
                .iter()
                .all(|r| quarter(r.theta) && quarter(r.alpha))
            {
                assert!(
                    table
                        .rows
                        .iter()
                        .all(|r| r.exact_d.is_some() && r.exact_a.is_some()),
                    "arm {k}: not exact\n{xml}"
                );
                exact_rows += table.rows.len();
            }
            let file = urdf::mechanism_file(&chain, &table, "q.urdf");
            let mech = common::load_str(&file);
            let v = verify_urdf(&chain, &table, &mech, 6, 5, 1 << 22).unwrap();
            assert!(v.passed(), "arm {k} {convention:?}: {v:?}\n{xml}\n{file}");
        }
    }
    assert!(exact_rows > 60, "{exact_rows}");
}

/// CAD precision in the placements: a 17-digit offset of joint 1 and a 17-digit flange
/// across the last axis come through as `[base]` and `[tool]` translations digit for digit,
/// in both conventions, and the import's proof holds.
#[test]
fn cad_precision_base_and_tool_translations_come_through_exactly() {
    let xml = "<robot name=\"cad2\"><link name=\"base\"/><link name=\"l1\"/><link name=\"l2\"/><link name=\"flange\"/>\n\
        <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/><origin xyz=\"0.12345678901234567 0.29876543210987654 0.4\"/><axis xyz=\"0 0 1\"/></joint>\n\
        <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/><origin xyz=\"0.3 0 0.19721534296244503\" rpy=\"1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n\
        <joint name=\"f\" type=\"fixed\"><parent link=\"l2\"/><child link=\"flange\"/><origin xyz=\"0.11111111111111117 0 0.05\" rpy=\"0 0 1.5707963267948966\"/></joint>\n</robot>\n";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cad2.urdf");
    std::fs::write(&path, xml).unwrap();
    for convention in ["standard", "modified"] {
        let out = dhomega(&["import", path.to_str().unwrap(), "--convention", convention]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let file = String::from_utf8(out.stdout).unwrap();
        assert!(
            file.contains("[base]\nxyz = [0.12345678901234567, 0.29876543210987654, 0]\n"),
            "{convention}\n{file}"
        );
        assert!(
            file.contains(
                "[tool]\nxyz = [0.11111111111111117, 0, 0]\nrpy = [\"0deg\", \"0deg\", \"90deg\"]\n"
            ),
            "{convention}\n{file}"
        );
    }
}

/// A "{:.17}" decimal (17 places, which an i128 holds with a one-digit integer part) exactly.
fn decimal17(text: &str) -> dhomega::algebra::Rational {
    let places = text.split_once('.').map_or(0, |(_, f)| f.len());
    assert_eq!(places, 17, "{text}");
    let digits: i128 = text.replace('.', "").parse().unwrap();
    dhomega::algebra::Rational::from_i128(digits, 10i128.pow(17)).unwrap()
}

/// CAD precision in the inertial data: on random chains whose rotations (origins and
/// inertial frames) are quarter turns, with 17-digit masses, centres and tensors and links
/// fixed to moving ones, every DH link's inertial data is exact. A link that carries one
/// `<inertial>` has its mass as written and each tensor entry one of the URDF's, signed,
/// digit for digit; a merged one its masses' exact sum. The import's proof (tip, M, G, C q̇,
/// τ) holds in both conventions.
#[test]
fn cad_precision_inertials_come_through_exactly_and_merged_exactly() {
    use dhomega::mechanism::Convention;
    use dhomega::verify::verify_urdf;
    let mut rng = Rng(2838);
    let (mut single, mut merged) = (0, 0);
    for k in 0..16 {
        let digits = |rng: &mut Rng, lo: f64, hi: f64| format!("{:.17}", rng.uniform(lo, hi));
        let q = |rng: &mut Rng| {
            [
                "0",
                "1.5707963267948966",
                "-1.5707963267948966",
                "3.141592653589793",
            ][rng.below(4) as usize]
        };
        let mut xml = String::from("<robot name=\"cad\"><link name=\"l0\"/>\n");
        // Per moving joint: the URDF texts of its links' masses, and of their tensors.
        let mut carried: Vec<(Vec<String>, Vec<String>)> = Vec::new();
        let moving = 1 + k % 5;
        let mut parent = "l0".to_owned();
        for i in 1..=moving {
            let axis = ["1 0 0", "0 1 0", "0 0 1", "0 0 -1"][rng.below(4) as usize];
            let xyz = |rng: &mut Rng| {
                format!(
                    "{} {} {}",
                    digits(rng, -0.5, 0.5),
                    digits(rng, -0.5, 0.5),
                    digits(rng, -0.5, 0.5)
                )
            };
            let rpy = |rng: &mut Rng| format!("{} {} {}", q(rng), q(rng), q(rng));
            let inertial = |rng: &mut Rng, texts: &mut (Vec<String>, Vec<String>)| {
                let m = digits(rng, 0.5, 3.0);
                // A principal tensor with a product of inertia well inside its bounds.
                let (a, b, c) = (
                    digits(rng, 1.0, 2.0),
                    digits(rng, 1.0, 2.0),
                    digits(rng, 1.0, 2.0),
                );
                let p = digits(rng, -0.1, 0.1);
                texts.0.push(m.clone());
                texts.1.extend([a.clone(), b.clone(), c.clone(), p.clone()]);
                format!(
                    "<inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{m}\"/><inertia ixx=\"{a}\" iyy=\"{b}\" izz=\"{c}\" ixy=\"{p}\" ixz=\"0\" iyz=\"0\"/></inertial>",
                    xyz(rng),
                    rpy(rng)
                )
            };
            let mut texts = (Vec::new(), Vec::new());
            let body = inertial(&mut rng, &mut texts);
            xml += &format!(
                "<link name=\"m{i}\">{body}</link><joint name=\"q{i}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"m{i}\"/>\
                 <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{axis}\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
                xyz(&mut rng),
                rpy(&mut rng)
            );
            parent = format!("m{i}");
            if rng.below(2) == 0 {
                let body = inertial(&mut rng, &mut texts);
                xml += &format!(
                    "<link name=\"f{i}\">{body}</link><joint name=\"g{i}\" type=\"fixed\"><parent link=\"m{i}\"/><child link=\"f{i}\"/><origin xyz=\"{}\" rpy=\"{}\"/></joint>\n",
                    xyz(&mut rng),
                    rpy(&mut rng)
                );
                parent = format!("f{i}");
            }
            carried.push(texts);
        }
        xml += "</robot>\n";
        let robot = urdf::parse(xml.as_bytes()).unwrap();
        let chain = robot.chain(None, None).unwrap();
        for convention in [Convention::Standard, Convention::Modified] {
            let table = urdf::dh_table_in(&chain, convention);
            let file = urdf::mechanism_file(&chain, &table, "cad.urdf");
            let mech = common::load_str(&file);
            let v = verify_urdf(&chain, &table, &mech, 6, 5, 1 << 22).unwrap();
            assert!(v.passed(), "arm {k} {convention:?}: {v:?}\n{xml}\n{file}");
            // An offset across parallel axes makes a θ that is no quarter turn: that table,
            // and its inertial data, are in doubles.
            let quarter = |x: f64| (x / std::f64::consts::FRAC_PI_2).fract() == 0.0;
            if !table
                .rows
                .iter()
                .all(|r| quarter(r.theta) && quarter(r.alpha))
            {
                continue;
            }
            for (j, (inertial, (masses, tensor))) in
                table.inertials.iter().zip(&carried).enumerate()
            {
                let exact = inertial
                    .as_ref()
                    .and_then(|i| i.exact.as_ref())
                    .unwrap_or_else(|| panic!("arm {k} link {}: not exact\n{xml}\n{file}", j + 1));
                let sum = masses
                    .iter()
                    .map(|t| decimal17(t))
                    .fold(dhomega::algebra::Rational::ZERO, |a, b| {
                        a.checked_add(&b).unwrap()
                    });
                assert_eq!(exact.mass, sum, "arm {k} link {}", j + 1);
                if masses.len() == 1 {
                    single += 1;
                    for e in &exact.inertia {
                        let bare = e.abs().unwrap();
                        assert!(
                            bare.is_zero()
                                || tensor.iter().any(|t| decimal17(t).abs().unwrap() == bare),
                            "arm {k} link {}: {e} is none of {tensor:?}\n{file}",
                            j + 1
                        );
                    }
                } else {
                    merged += 1;
                }
            }
        }
    }
    assert!(
        single >= 10 && merged >= 10,
        "{single} single, {merged} merged"
    );
}

/// Limits through export and import: a quarter turn stays one (`"-90deg"`), a prismatic
/// joint's range in millimetres comes back in metres.
#[test]
fn limits_survive_export_and_import() {
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("limits.toml");
    std::fs::write(
        &toml,
        "length_unit = \"mm\"\n[[link]]\nalpha = 0\na = 100\nlimits = [-90, \"90deg\"]\n\
         [[link]]\nalpha = 90\nd = 50\njoint = \"prismatic\"\ntheta = 0\nlimits = [0, 300]\n",
    )
    .unwrap();
    let urdf_path = dir.path().join("limits.urdf");
    let out = dhomega(&[
        "export",
        toml.to_str().unwrap(),
        "-o",
        urdf_path.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let xml = std::fs::read_to_string(&urdf_path).unwrap();
    assert!(
        xml.contains("<limit lower=\"-1.5707963267948966\" upper=\"1.5707963267948966\""),
        "{xml}"
    );
    assert!(xml.contains("<limit lower=\"0\" upper=\"0.3\""), "{xml}");
    let out = dhomega(&["import", urdf_path.to_str().unwrap()]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("limits = [\"-90deg\", \"90deg\"]"), "{text}");
    assert!(text.contains("limits = [0, 0.3]"), "{text}");
}

/// Past a double's digits through export: a file's 21-digit length and a centre of mass
/// moved by a quarter turn are written to their last digit, and the import reads the length
/// back as written.
#[test]
fn export_writes_a_files_decimals_to_their_last_digit() {
    let mech = common::load_str(
        "[[link]]\nalpha = 90\na = 0.19721534296244503\nd = 0.123456789012345678901\nmass = 1.5\n\
         com = [0.10000000000000000001, 0, 0]\ninertia = { ixx = 1, iyy = 1, izz = 1, about = \"com\" }\n\
         [[link]]\nalpha = 0\na = 0.1\n",
    );
    let xml =
        dhomega::command::export(&mech, "x.toml", dhomega::command::ExportFormat::Urdf).unwrap();
    assert!(
        xml.contains("<origin xyz=\"0.19721534296244503 0 0.123456789012345678901\""),
        "{xml}"
    );
    // a + x̄ along x, and d along z: the centre in link 1's URDF frame.
    assert!(
        xml.contains("<origin xyz=\"0.29721534296244503001 0 0.123456789012345678901\""),
        "{xml}"
    );
    let toml = dhomega::command::import("x.urdf", xml.as_bytes(), &Default::default()).unwrap();
    assert!(toml.contains("\nd = 0.123456789012345678901\n"), "{toml}");
}

/// Franka's hand sits on the flange turned by −45° about z (`panda_hand_joint`, rpy
/// "0 0 -0.785398163397"): the import writes that yaw as the URDF wrote it in the file's
/// `[tool]`, an angle of its own (`tool_yaw`), and the tool frame that `derive --position`
/// prints, evaluated, is the hand's frame by the URDF's rule.
#[test]
fn a_franka_hand_turned_by_45_degrees_is_a_tool_with_the_urdfs_yaw() {
    let arm = std::fs::read_to_string(common::root().join("tests/urdf/panda_arm.urdf")).unwrap();
    let hand = "  <link name=\"panda_hand\"><inertial><origin rpy=\"0 0 0\" xyz=\"0 0 0.03\"/>\
        <mass value=\"0.73\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.0025\" iyz=\"0\" izz=\"0.0017\"/>\
        </inertial></link>\n  <joint name=\"panda_hand_joint\" type=\"fixed\"><parent link=\"panda_link8\"/>\
        <child link=\"panda_hand\"/><origin rpy=\"0 0 -0.785398163397\" xyz=\"0 0 0\"/></joint>\n</robot>";
    let xml = arm.replace("</robot>", hand);
    let options = dhomega::command::ImportOptions {
        tip: Some("panda_hand".to_owned()),
        ..Default::default()
    };
    let toml = dhomega::command::import("panda_hand.urdf", xml.as_bytes(), &options).unwrap();
    assert!(
        toml.contains("\n[tool]\nxyz = [0, 0, 0]\nrpy = [\"0deg\", \"0deg\", -0.785398163397]\n"),
        "{toml}"
    );
    let mech = common::load_str(&toml);
    #[allow(clippy::approx_constant)] // the URDF's own digits, not π/4
    let yaw = -0.785398163397;
    assert_eq!(mech.constants(), [("tool_yaw".to_owned(), yaw)]);
    let n = mech.len();
    let placements = dhomega::derive::kinematics::placements(&mech, n, usize::MAX).unwrap();
    let (rotation, origin) =
        dhomega::derive::kinematics::tool_placement(&mech, placements.last().unwrap())
            .unwrap()
            .unwrap();
    let printed = format!("{:?}", rotation[0][0]);
    assert!(printed.contains("tool_yaw"), "{printed}");
    let robot = urdf::parse(xml.as_bytes()).unwrap();
    let chain = robot.chain(None, Some("panda_hand")).unwrap();
    let mut rng = Rng(45);
    for _ in 0..4 {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-2.5, 2.5)).collect();
        let tip = *numeric::urdf::frames(&chain, &q).last().unwrap();
        let point = Point {
            q,
            rates: vec![0.0; n],
            ..Default::default()
        };
        for r in 0..3 {
            let at = |p: &dhomega::algebra::Poly| p.eval(|a| point.atom(&mech, a));
            assert!((at(&origin[r]) - tip[r][3]).abs() < 1e-12, "p_tool[{r}]");
            for c in 0..3 {
                assert!(
                    (at(&rotation[r][c]) - tip[r][c]).abs() < 1e-12,
                    "R0_tool[{r}][{c}]"
                );
            }
        }
    }
}
