//! URDF robot descriptions: the XML read into links and joints, each located in the file, and
//! the serial chain from a base link to a tip; its DH table (`dh`), the mechanism file of it
//! (`file`), and a mechanism written as a URDF (`export`).

mod dh;
mod exact;
mod export;
mod file;

pub use dh::{
    ANGLE_SNAP, DhRow, DhTable, LENGTH_DIGITS_TOLERANCE, LENGTH_SNAP, LinkInertial, dh_table,
    dh_table_in,
};
pub use export::{ExportError, held_by_urdf, metres, urdf as export};
pub use file::{PlacementAngle, WORLD_GRAVITY, WrittenPlacement, mechanism_file, placement};

use std::collections::{HashMap, HashSet};
use std::fmt;
use std::ops::Range;

/// The largest URDF read (real arms' descriptions are tens of kilobytes).
pub const MAX_URDF_BYTES: usize = 16 << 20;
/// The most XML nodes parsed (elements, attributes' text, comments).
pub const MAX_NODES: u32 = 2_000_000;
/// The most links and joints, each.
pub const MAX_PARTS: usize = 100_000;
/// The most moving joints in a chain: its check (M in full at each configuration) grows as
/// the square of their number, and no arm comes near it.
pub const MAX_CHAIN_JOINTS: usize = 1000;

/// A number as the file writes it, and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    pub text: String,
    pub value: f64,
}

/// `<origin xyz rpy>`: a translation, then roll about x, pitch about y and yaw about z of
/// the fixed axes (R = Rz(yaw) Ry(pitch) Rx(roll)); zeros where absent.
#[derive(Clone, Debug, PartialEq)]
pub struct Origin {
    pub xyz: [Number; 3],
    pub rpy: [Number; 3],
}

impl Default for Origin {
    fn default() -> Origin {
        let zero = || Number {
            text: "0".into(),
            value: 0.0,
        };
        Origin {
            xyz: [zero(), zero(), zero()],
            rpy: [zero(), zero(), zero()],
        }
    }
}

/// `<inertial>`: the centre of mass and the axes of the tensor (`origin`, in the link's
/// frame), the mass and the inertia about the centre of mass in those axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    pub origin: Origin,
    pub mass: Number,
    /// ixx, iyy, izz, ixy, ixz, iyz.
    pub inertia: [Number; 6],
}

#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub name: String,
    pub inertial: Option<Inertial>,
    /// The `<link>` element in the file.
    pub span: Range<usize>,
}

/// The joint types a serial arm's chain may hold; `floating` and `planar` are refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

impl JointType {
    pub fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
        }
    }

    /// Whether the joint moves (takes a joint variable).
    pub fn moves(self) -> bool {
        self != JointType::Fixed
    }
}

/// `<limit lower upper>`, kept for the teaching page's sliders.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    pub lower: Number,
    pub upper: Number,
}

/// `<dynamics damping friction>`: the joint's viscous friction coefficient (N m s/rad, or
/// N s/m for a prismatic joint) and its Coulomb (static) friction (N m or N), each 0 or
/// more; the import writes them as the row's `viscous` and `coulomb`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointFriction {
    pub damping: Option<Number>,
    pub friction: Option<Number>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointType,
    pub parent: String,
    pub child: String,
    /// The child link's frame in the parent's at q = 0.
    pub origin: Origin,
    /// The axis in the joint's (the child link's) frame, of length 1 after normalising.
    pub axis: [Number; 3],
    pub limit: Option<Limit>,
    /// `<dynamics>`, its values above 0 (a 0 is no friction).
    pub friction: JointFriction,
    /// The `<joint>` element in the file.
    pub span: Range<usize>,
}

/// A URDF robot: its links and joints in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// Indexes, so that a walk up or down the tree costs its length.
    link_index: HashMap<String, usize>,
    parent_of: HashMap<String, usize>,
    children_of: HashMap<String, Vec<usize>>,
}

/// What is wrong with a URDF, with the byte range it concerns.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfError {
    pub kind: UrdfErrorKind,
    pub span: Option<Range<usize>>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum UrdfErrorKind {
    TooLarge {
        bytes: usize,
    },
    TooManyNodes,
    NotText,
    /// The XML parser's own message.
    Xml(String),
    NotUrdf {
        root: String,
    },
    Xacro {
        element: String,
    },
    MissingAttribute {
        element: &'static str,
        attribute: &'static str,
    },
    MissingElement {
        parent: &'static str,
        element: &'static str,
    },
    BadNumber {
        attribute: String,
        text: String,
    },
    WrongCount {
        attribute: String,
        found: usize,
    },
    Duplicate {
        what: &'static str,
        name: String,
    },
    UnknownLink {
        joint: String,
        name: String,
    },
    UnsupportedJoint {
        joint: String,
        kind: String,
    },
    UnknownJointType {
        joint: String,
        kind: String,
    },
    Mimic {
        joint: String,
    },
    ZeroAxis {
        joint: String,
    },
    NegativeFriction {
        joint: String,
        attribute: &'static str,
        text: String,
    },
    NonPositiveMass {
        link: String,
        text: String,
    },
    ImpossibleInertia {
        link: String,
        why: &'static str,
    },
    TwoParents {
        link: String,
        first: String,
    },
    Cycle {
        link: String,
    },
    Roots {
        roots: Vec<String>,
    },
    Tips {
        base: String,
        tips: Vec<String>,
    },
    NotBelow {
        base: String,
        tip: String,
    },
    NoSuchLink {
        option: &'static str,
        name: String,
    },
    NoMovingJoint {
        base: String,
        tip: String,
    },
    TooManyParts {
        what: &'static str,
        count: usize,
    },
    LongChain {
        base: String,
        tip: String,
        joints: usize,
    },
}

/// Names as a list, the first ten of them (a tree may have thousands of tips).
fn names(items: &[String]) -> String {
    let mut list = items
        .iter()
        .take(10)
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if items.len() > 10 {
        list += &format!(" and {} more", items.len() - 10);
    }
    list
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfErrorKind::*;
        match &self.kind {
            TooLarge { bytes } => write!(
                f,
                "the URDF is {bytes} bytes, past the {MAX_URDF_BYTES} bytes dhomega reads"
            ),
            TooManyNodes => write!(
                f,
                "the URDF holds more than {MAX_NODES} XML nodes, past what dhomega reads"
            ),
            NotText => f.write_str("the file is not UTF-8 text, so not a URDF"),
            Xml(message) => write!(f, "the file is not well-formed XML: {message}"),
            NotUrdf { root } => write!(
                f,
                "the file's root element is <{root}>, not <robot>: not a URDF"
            ),
            Xacro { element } => write!(f, "<{element}> is a xacro macro, not URDF"),
            MissingAttribute { element, attribute } => {
                write!(f, "<{element}> needs the attribute `{attribute}`")
            }
            MissingElement { parent, element } => {
                write!(f, "<{parent}> needs a <{element}> element")
            }
            BadNumber { attribute, text } => {
                write!(f, "`{attribute}` holds {text:?}, not a finite number")
            }
            WrongCount { attribute, found } => write!(
                f,
                "`{attribute}` holds {found} numbers, where a URDF writes 3"
            ),
            Duplicate { what, name } => write!(f, "two {what}s are named `{name}`"),
            UnknownLink { joint, name } => {
                write!(
                    f,
                    "joint `{joint}` names the link `{name}`, which the file does not have"
                )
            }
            UnsupportedJoint { joint, kind } => write!(
                f,
                "joint `{joint}` is {kind}: a DH table holds revolute, continuous, prismatic and fixed joints only"
            ),
            UnknownJointType { joint, kind } => {
                write!(f, "joint `{joint}` has the unknown type {kind:?}")
            }
            Mimic { joint } => write!(
                f,
                "joint `{joint}` mimics another: every joint of a DH table moves on its own"
            ),
            ZeroAxis { joint } => write!(f, "joint `{joint}` has an axis of length 0"),
            NegativeFriction {
                joint,
                attribute,
                text,
            } => write!(
                f,
                "joint `{joint}` has the {attribute} {text}, below 0: friction resists the motion"
            ),
            NonPositiveMass { link, text } => {
                write!(
                    f,
                    "link `{link}` has the mass {text}, not above 0 (and no massless inertia)"
                )
            }
            ImpossibleInertia { link, why } => {
                write!(f, "link `{link}` has an inertia no body can have: {why}")
            }
            TwoParents { link, first } => write!(
                f,
                "link `{link}` is the child of two joints (`{first}` and this one): a closed chain, not a serial one"
            ),
            Cycle { link } => write!(f, "the joints form a loop through link `{link}`"),
            Roots { roots } => write!(
                f,
                "the links form {} trees, with the roots {}: a URDF has one root",
                roots.len(),
                names(roots)
            ),
            Tips { base, tips } => write!(
                f,
                "the tree below `{base}` has {} tips ({}): say which with --tip",
                tips.len(),
                names(tips)
            ),
            NotBelow { base, tip } => {
                write!(f, "link `{tip}` is not below link `{base}`")
            }
            NoSuchLink { option, name } => {
                write!(
                    f,
                    "{option} names the link `{name}`, which the file does not have"
                )
            }
            NoMovingJoint { base, tip } => {
                write!(f, "the chain from `{base}` to `{tip}` has no moving joint")
            }
            TooManyParts { what, count } => write!(
                f,
                "the file has {count} {what}s, past the {MAX_PARTS} dhomega reads"
            ),
            LongChain { base, tip, joints } => write!(
                f,
                "the chain from `{base}` to `{tip}` has {joints} moving joints, past the {MAX_CHAIN_JOINTS} an import checks"
            ),
        }
    }
}

impl std::error::Error for UrdfError {}

impl UrdfError {
    fn new(kind: UrdfErrorKind, span: impl Into<Option<Range<usize>>>) -> UrdfError {
        UrdfError {
            kind,
            span: span.into(),
        }
    }

    /// The hint under the caret, if any.
    pub fn help(&self) -> Option<String> {
        use UrdfErrorKind::*;
        match &self.kind {
            Xacro { .. } => {
                Some("expand it with xacro first: `xacro robot.urdf.xacro > robot.urdf`".into())
            }
            UnsupportedJoint { .. } | Mimic { .. } => {
                Some("take the serial chain that does not hold it, with --base and --tip".into())
            }
            Tips { tips, .. } => tips.first().map(|t| format!("for instance --tip {t}")),
            LongChain { .. } => Some("take a shorter chain, with --base and --tip".into()),
            Xml(_) | NotUrdf { .. } => Some(
                "a URDF is XML: <robot name=\"…\"> holding <link> and <joint> elements; a mechanism file (TOML) needs no import".into(),
            ),
            UnknownJointType { .. } => {
                Some("a joint's type is revolute, continuous, prismatic or fixed".into())
            }
            NonPositiveMass { .. } => Some("a link without mass has no <inertial> element".into()),
            NegativeFriction { .. } => Some(
                "<dynamics damping friction> are the joint's viscous coefficient and Coulomb friction, 0 or more".into(),
            ),
            ImpossibleInertia { .. } => Some(
                "the inertia is about the centre of mass, in the axes of <inertial>'s <origin>"
                    .into(),
            ),
            _ => None,
        }
    }

    /// The diagnostic with the file's line, column and excerpt, as the loader prints its own;
    /// an error of the chain's options (`--tip`, `--base`) or of the whole tree names the file
    /// alone, with no line it could point at.
    pub fn render(&self, path: &str, source: &[u8]) -> String {
        if self.span.is_none() {
            let mut out = format!(
                "error: {}\n --> {path}\n",
                crate::escape::visible(&self.to_string())
            );
            if let Some(help) = self.help() {
                out += &format!("  = help: {}\n", crate::escape::visible(&help));
            }
            return out;
        }
        crate::mechanism::render_diagnostic(
            &self.to_string(),
            self.help(),
            self.span.clone(),
            path,
            source,
        )
    }
}

/// Reads a URDF: its links and joints, every value checked and located.
pub fn parse(source: &[u8]) -> Result<Robot, UrdfError> {
    use UrdfErrorKind::*;
    if source.len() > MAX_URDF_BYTES {
        return Err(UrdfError::new(
            TooLarge {
                bytes: source.len(),
            },
            None,
        ));
    }
    let text = std::str::from_utf8(source).map_err(|e| {
        let at = e.valid_up_to();
        UrdfError::new(NotText, at..at + 1)
    })?;
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_NODES,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        if matches!(e, roxmltree::Error::NodesLimitReached) {
            return UrdfError::new(TooManyNodes, None);
        }
        let pos = e.pos();
        let at = offset_of(text, pos.row, pos.col);
        // The message without roxmltree's own " at row:col": the excerpt says where.
        let message = e.to_string();
        let message = match message.rsplit_once(" at ") {
            Some((text, place)) if place.split(':').all(|n| n.parse::<u32>().is_ok()) => text,
            _ => &message,
        };
        UrdfError::new(Xml(message.to_owned()), at..at)
    })?;
    let root = doc.root_element();
    // xacro anywhere is refused first: its macros are not URDF elements.
    for node in doc.descendants().filter(|n| n.is_element()) {
        if node
            .tag_name()
            .namespace()
            .is_some_and(|ns| ns.contains("xacro"))
        {
            return Err(UrdfError::new(
                Xacro {
                    element: qualified_name(text, &node),
                },
                node.range(),
            ));
        }
    }
    if root.tag_name().name() != "robot" {
        return Err(UrdfError::new(
            NotUrdf {
                root: root.tag_name().name().to_owned(),
            },
            root.range(),
        ));
    }
    let name = root.attribute("name").unwrap_or("").to_owned();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => links.push(link(&node)?),
            "joint" => joints.push(joint(&node)?),
            _ => {}
        }
        if links.len() > MAX_PARTS || joints.len() > MAX_PARTS {
            let (what, count) = match links.len() > MAX_PARTS {
                true => ("link", links.len()),
                false => ("joint", joints.len()),
            };
            return Err(UrdfError::new(TooManyParts { what, count }, node.range()));
        }
    }
    let mut seen: HashSet<&str> = HashSet::new();
    for l in &links {
        if !seen.insert(&l.name) {
            return Err(UrdfError::new(
                Duplicate {
                    what: "link",
                    name: l.name.clone(),
                },
                l.span.clone(),
            ));
        }
    }
    let mut parent_joint: HashMap<&str, &str> = HashMap::new();
    let mut joint_names: HashSet<&str> = HashSet::new();
    for j in &joints {
        if !joint_names.insert(&j.name) {
            return Err(UrdfError::new(
                Duplicate {
                    what: "joint",
                    name: j.name.clone(),
                },
                j.span.clone(),
            ));
        }
        for end in [&j.parent, &j.child] {
            if !seen.contains(end.as_str()) {
                return Err(UrdfError::new(
                    UnknownLink {
                        joint: j.name.clone(),
                        name: end.clone(),
                    },
                    j.span.clone(),
                ));
            }
        }
        if let Some(first) = parent_joint.insert(&j.child, &j.name) {
            return Err(UrdfError::new(
                TwoParents {
                    link: j.child.clone(),
                    first: first.to_owned(),
                },
                j.span.clone(),
            ));
        }
    }
    let link_index = links
        .iter()
        .enumerate()
        .map(|(k, l)| (l.name.clone(), k))
        .collect();
    let parent_of = joints
        .iter()
        .enumerate()
        .map(|(k, j)| (j.child.clone(), k))
        .collect();
    let mut children_of: HashMap<String, Vec<usize>> = HashMap::new();
    for (k, j) in joints.iter().enumerate() {
        children_of.entry(j.parent.clone()).or_default().push(k);
    }
    let robot = Robot {
        name,
        links,
        joints,
        link_index,
        parent_of,
        children_of,
    };
    // Every link's way up ends at a root: no loops. Each link is walked once (a link whose
    // way up is known to end is not walked again).
    let mut ends: HashSet<&str> = HashSet::new();
    for l in &robot.links {
        let mut walked = Vec::new();
        let mut at = l.name.as_str();
        // A link has one parent at most, so a walk longer than the joints goes round a loop.
        let looped = loop {
            if ends.contains(at) {
                break false;
            }
            walked.push(at);
            if walked.len() > robot.joints.len() + 1 {
                break true;
            }
            match robot.parent_joint(at) {
                Some(j) => at = &j.parent,
                None => break false,
            }
        };
        if looped {
            return Err(UrdfError::new(
                Cycle {
                    link: l.name.clone(),
                },
                l.span.clone(),
            ));
        }
        ends.extend(walked);
    }
    Ok(robot)
}

/// The byte offset of a 1-based row and column (in characters) of `text`.
fn offset_of(text: &str, row: u32, col: u32) -> usize {
    let line_start = text
        .split_inclusive('\n')
        .take(row.saturating_sub(1) as usize)
        .map(str::len)
        .sum::<usize>();
    let line = &text[line_start.min(text.len())..];
    line_start
        + line
            .char_indices()
            .nth(col.saturating_sub(1) as usize)
            .map_or(line.len(), |(i, _)| i)
}

/// An element's name as written, prefix included (`xacro:macro`).
fn qualified_name(text: &str, node: &roxmltree::Node<'_, '_>) -> String {
    let start = node.range().start + 1;
    text[start..]
        .split(|c: char| c.is_whitespace() || c == '>' || c == '/')
        .next()
        .unwrap_or("")
        .to_owned()
}

fn required<'a>(
    node: &roxmltree::Node<'a, '_>,
    element: &'static str,
    attribute: &'static str,
) -> Result<&'a str, UrdfError> {
    node.attribute(attribute).ok_or_else(|| {
        UrdfError::new(
            UrdfErrorKind::MissingAttribute { element, attribute },
            node.range(),
        )
    })
}

/// The attribute's value range in the file, or the element's.
fn value_span(node: &roxmltree::Node<'_, '_>, attribute: &str) -> Range<usize> {
    node.attributes()
        .find(|a| a.name() == attribute)
        .map_or_else(|| node.range(), |a| a.range_value())
}

fn number(
    node: &roxmltree::Node<'_, '_>,
    attribute: &str,
    text: &str,
) -> Result<Number, UrdfError> {
    let trimmed = text.trim();
    match trimmed.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(Number {
            text: trimmed.to_owned(),
            value,
        }),
        _ => Err(UrdfError::new(
            UrdfErrorKind::BadNumber {
                attribute: attribute.to_owned(),
                text: trimmed.to_owned(),
            },
            value_span(node, attribute),
        )),
    }
}

/// Three numbers of an attribute (`xyz="0 0 0.089159"`), or `default` when it is absent.
fn triple(
    node: &roxmltree::Node<'_, '_>,
    attribute: &str,
    default: [f64; 3],
) -> Result<[Number; 3], UrdfError> {
    let Some(text) = node.attribute(attribute) else {
        return Ok(default.map(|value| Number {
            text: value.to_string(),
            value,
        }));
    };
    let parts: Vec<&str> = text.split_whitespace().collect();
    if parts.len() != 3 {
        return Err(UrdfError::new(
            UrdfErrorKind::WrongCount {
                attribute: attribute.to_owned(),
                found: parts.len(),
            },
            value_span(node, attribute),
        ));
    }
    Ok([
        number(node, attribute, parts[0])?,
        number(node, attribute, parts[1])?,
        number(node, attribute, parts[2])?,
    ])
}

fn child<'a, 'input>(
    node: &roxmltree::Node<'a, 'input>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'input>> {
    node.children()
        .find(|n| n.is_element() && n.tag_name().name() == name)
}

fn origin(node: &roxmltree::Node<'_, '_>) -> Result<Origin, UrdfError> {
    match child(node, "origin") {
        None => Ok(Origin::default()),
        Some(o) => Ok(Origin {
            xyz: triple(&o, "xyz", [0.0; 3])?,
            rpy: triple(&o, "rpy", [0.0; 3])?,
        }),
    }
}

fn link(node: &roxmltree::Node<'_, '_>) -> Result<Link, UrdfError> {
    let name = required(node, "link", "name")?.to_owned();
    let inertial = match child(node, "inertial") {
        None => None,
        Some(i) => {
            let mass_node = child(&i, "mass").ok_or_else(|| {
                UrdfError::new(
                    UrdfErrorKind::MissingElement {
                        parent: "inertial",
                        element: "mass",
                    },
                    i.range(),
                )
            })?;
            let mass = number(&mass_node, "value", required(&mass_node, "mass", "value")?)?;
            let tensor = child(&i, "inertia").ok_or_else(|| {
                UrdfError::new(
                    UrdfErrorKind::MissingElement {
                        parent: "inertial",
                        element: "inertia",
                    },
                    i.range(),
                )
            })?;
            let mut inertia = Vec::with_capacity(6);
            for key in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"] {
                inertia.push(number(&tensor, key, required(&tensor, "inertia", key)?)?);
            }
            let inertia: [Number; 6] = inertia.try_into().expect("six components");
            // A mass of 0 is refused, but for a massless inertia (Robotics Toolbox's PUMA 560
            // link 1: m = 0, Iyy = 0.35, a rotor's share), which its models give and
            // `export` writes.
            if mass.value < 0.0 || (mass.value == 0.0 && inertia.iter().all(|n| n.value == 0.0)) {
                return Err(UrdfError::new(
                    UrdfErrorKind::NonPositiveMass {
                        link: name,
                        text: mass.text,
                    },
                    value_span(&mass_node, "value"),
                ));
            }
            if let Some(why) = impossible(&inertia.clone().map(|n| n.value)) {
                return Err(UrdfError::new(
                    UrdfErrorKind::ImpossibleInertia { link: name, why },
                    tensor.range(),
                ));
            }
            Some(Inertial {
                origin: origin(&i)?,
                mass,
                inertia,
            })
        }
    };
    Ok(Link {
        name,
        inertial,
        span: node.range(),
    })
}

/// Why a tensor about the centre of mass (ixx, iyy, izz, ixy, ixz, iyz) belongs to no
/// distribution of mass, if it does not: it must be positive semidefinite (its principal
/// minors not below 0, to a relative 1e-12 for the file's rounding). A rigid body's moments
/// also obey the triangle inequality, but published identified models break it (Robotics
/// Toolbox's PUMA 560 link 3), and the mechanism loader takes such a tensor as given: so does
/// the import, for `export` and `import` to round-trip every shipped mechanism.
pub(crate) fn impossible(i: &[f64; 6]) -> Option<&'static str> {
    let [xx, yy, zz, xy, xz, yz] = *i;
    let scale = xx.abs().max(yy.abs()).max(zz.abs()).max(f64::MIN_POSITIVE);
    let tol = 1e-12 * scale;
    if xx < -tol || yy < -tol || zz < -tol {
        return Some("a moment of inertia below 0");
    }
    let det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    if xx * yy - xy * xy < -tol * scale
        || xx * zz - xz * xz < -tol * scale
        || yy * zz - yz * yz < -tol * scale
        || det < -tol * scale * scale
    {
        return Some("its products of inertia are too large for its moments");
    }
    None
}

fn joint(node: &roxmltree::Node<'_, '_>) -> Result<Joint, UrdfError> {
    use UrdfErrorKind::*;
    let name = required(node, "joint", "name")?.to_owned();
    let kind_text = required(node, "joint", "type")?;
    let kind = match kind_text {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        "floating" | "planar" => {
            return Err(UrdfError::new(
                UnsupportedJoint {
                    joint: name,
                    kind: kind_text.to_owned(),
                },
                value_span(node, "type"),
            ));
        }
        other => {
            return Err(UrdfError::new(
                UnknownJointType {
                    joint: name,
                    kind: other.to_owned(),
                },
                value_span(node, "type"),
            ));
        }
    };
    if let Some(m) = child(node, "mimic") {
        return Err(UrdfError::new(Mimic { joint: name }, m.range()));
    }
    let end = |element: &'static str| -> Result<String, UrdfError> {
        let e = child(node, element).ok_or_else(|| {
            UrdfError::new(
                MissingElement {
                    parent: "joint",
                    element,
                },
                node.range(),
            )
        })?;
        Ok(required(&e, element, "link")?.to_owned())
    };
    let (parent, child_link) = (end("parent")?, end("child")?);
    // URDF's default axis is x.
    let axis = match child(node, "axis") {
        None => [1.0, 0.0, 0.0].map(|value| Number {
            text: value.to_string(),
            value,
        }),
        Some(a) => {
            let axis = triple(&a, "xyz", [1.0, 0.0, 0.0])?;
            let length = axis.iter().map(|n| n.value * n.value).sum::<f64>().sqrt();
            if kind.moves() && length <= 1e-12 {
                return Err(UrdfError::new(
                    ZeroAxis { joint: name },
                    value_span(&a, "xyz"),
                ));
            }
            axis
        }
    };
    let limit = match child(node, "limit") {
        Some(l) if l.attribute("lower").is_some() || l.attribute("upper").is_some() => {
            let bound = |key: &str| match l.attribute(key) {
                Some(t) => number(&l, key, t),
                None => Ok(Number {
                    text: "0".into(),
                    value: 0.0,
                }),
            };
            Some(Limit {
                lower: bound("lower")?,
                upper: bound("upper")?,
            })
        }
        _ => None,
    };
    let mut friction = JointFriction {
        damping: None,
        friction: None,
    };
    if let Some(d) = child(node, "dynamics") {
        for (attribute, slot) in [
            ("damping", &mut friction.damping),
            ("friction", &mut friction.friction),
        ] {
            let Some(text) = d.attribute(attribute) else {
                continue;
            };
            let value = number(&d, attribute, text)?;
            if value.value < 0.0 {
                return Err(UrdfError::new(
                    NegativeFriction {
                        joint: name,
                        attribute,
                        text: value.text,
                    },
                    value_span(&d, attribute),
                ));
            }
            if value.value > 0.0 {
                *slot = Some(value);
            }
        }
    }
    Ok(Joint {
        name,
        kind,
        parent,
        child: child_link,
        origin: origin(node)?,
        axis,
        limit,
        friction,
        span: node.range(),
    })
}

/// The serial chain from a base link to a tip: its joints in order, fixed ones included.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain<'a> {
    pub robot: &'a Robot,
    pub base: &'a str,
    pub tip: &'a str,
    pub joints: Vec<&'a Joint>,
}

impl<'a> Chain<'a> {
    /// The chain's length scale: 1 plus the sum of its joints' offsets (|x| + |y| + |z| of
    /// each origin), against which the import's rounding is measured.
    pub fn size(&self) -> f64 {
        1.0 + self
            .joints
            .iter()
            .map(|j| j.origin.xyz.iter().map(|x| x.value.abs()).sum::<f64>())
            .sum::<f64>()
    }

    /// The moving joints, in order: the DH table's rows.
    pub fn moving(&self) -> impl Iterator<Item = &'a Joint> + '_ {
        self.joints.iter().copied().filter(|j| j.kind.moves())
    }
}

impl Robot {
    /// The joint whose child `link` is.
    pub fn parent_joint(&self, link: &str) -> Option<&Joint> {
        self.parent_of.get(link).map(|&k| &self.joints[k])
    }

    /// The joints whose parent `link` is, in file order.
    pub fn child_joints(&self, link: &str) -> impl Iterator<Item = &Joint> {
        self.children_of
            .get(link)
            .into_iter()
            .flatten()
            .map(|&k| &self.joints[k])
    }

    /// The link named `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.link_index.get(name).map(|&k| &self.links[k])
    }

    fn link_named(&self, option: &'static str, name: &str) -> Result<&Link, UrdfError> {
        self.link(name).ok_or_else(|| {
            UrdfError::new(
                UrdfErrorKind::NoSuchLink {
                    option,
                    name: name.to_owned(),
                },
                None,
            )
        })
    }

    /// The joints from `base` down to `link`, if `link` is below `base` (or is it): each
    /// link's way up ends at a root, since [`parse`] refused loops.
    fn path_up(&self, base: &str, link: &str) -> Option<Vec<&Joint>> {
        let mut joints = Vec::new();
        let mut at = self.link(link)?.name.as_str();
        while at != base {
            let j = self.parent_joint(at)?;
            joints.push(j);
            at = &j.parent;
        }
        joints.reverse();
        Some(joints)
    }

    /// The chain from `base` (the root by default) to `tip`. By default the tip is the leaf
    /// below `base` with the most moving joints: a leaf whose moving joints all lead on to a
    /// farther leaf (a part fixed to a link midway) is passed over, and two leaves with other
    /// moving joints (a tree), or the same ones (a camera and a flange on the last link), are
    /// refused, listed, for `--tip` to choose.
    pub fn chain(&self, base: Option<&str>, tip: Option<&str>) -> Result<Chain<'_>, UrdfError> {
        use UrdfErrorKind::*;
        let base: &str = match base {
            Some(b) => &self.link_named("--base", b)?.name,
            None => {
                let roots: Vec<&Link> = self
                    .links
                    .iter()
                    .filter(|l| self.parent_joint(&l.name).is_none())
                    .collect();
                if roots.len() != 1 {
                    return Err(UrdfError::new(
                        Roots {
                            roots: roots.iter().map(|l| l.name.clone()).collect(),
                        },
                        roots.get(1).map(|l| l.span.clone()),
                    ));
                }
                &roots[0].name
            }
        };
        let path_up = |link: &str| self.path_up(base, link);
        let tip: &str = match tip {
            Some(t) => &self.link_named("--tip", t)?.name,
            None => {
                // The leaves below the base; one whose moving joints all lead on to another
                // leaf (a sensor or a part fixed to a link midway) is not a tip of its own.
                let moving_path = |l: &Link| -> Option<Vec<&str>> {
                    Some(
                        path_up(&l.name)?
                            .into_iter()
                            .filter(|j| j.kind.moves())
                            .map(|j| j.name.as_str())
                            .collect(),
                    )
                };
                let leaves: Vec<(&Link, Vec<&str>)> = self
                    .links
                    .iter()
                    .filter(|l| self.child_joints(&l.name).next().is_none())
                    .filter_map(|l| Some((l, moving_path(l)?)))
                    .collect();
                let tips: Vec<&Link> = leaves
                    .iter()
                    .filter(|(_, path)| {
                        !leaves
                            .iter()
                            .any(|(_, other)| other.len() > path.len() && other.starts_with(path))
                    })
                    .map(|(l, _)| *l)
                    .collect();
                if tips.len() != 1 {
                    return Err(UrdfError::new(
                        Tips {
                            base: base.to_owned(),
                            tips: tips.iter().map(|l| l.name.clone()).collect(),
                        },
                        None,
                    ));
                }
                &tips[0].name
            }
        };
        let joints = path_up(tip).ok_or_else(|| {
            UrdfError::new(
                NotBelow {
                    base: base.to_owned(),
                    tip: tip.to_owned(),
                },
                None,
            )
        })?;
        let moving = joints.iter().filter(|j| j.kind.moves()).count();
        if moving > MAX_CHAIN_JOINTS {
            return Err(UrdfError::new(
                LongChain {
                    base: base.to_owned(),
                    tip: tip.to_owned(),
                    joints: moving,
                },
                None,
            ));
        }
        if moving == 0 {
            return Err(UrdfError::new(
                NoMovingJoint {
                    base: base.to_owned(),
                    tip: tip.to_owned(),
                },
                None,
            ));
        }
        Ok(Chain {
            robot: self,
            base,
            tip,
            joints,
        })
    }
}
