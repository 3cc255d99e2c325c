//! The validated mechanism: a DH table whose every angle is classified and every symbol named.

use std::collections::BTreeMap;

use crate::algebra::{AlgebraError, Angle, Atom, SinCos, Symbols, greek_name};

pub use super::angle::{AngleUnit, AngleValue};

/// The largest number of links a file may hold.
pub const MAX_LINKS: usize = 100_000;

/// The longest mechanism `name` accepted, in characters: a title, not a document.
pub const MAX_NAME_LEN: usize = 200;

/// Which Denavit-Hartenberg convention the rows follow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Convention {
    /// The paper's (distal) DH: A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)
    #[default]
    Standard,
    /// Craig's DH: row i holds α_{i−1}, a_{i−1}, θ_i, d_i; A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)
    Modified,
}

impl Convention {
    pub fn name(self) -> &'static str {
        match self {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
}

impl JointKind {
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// A length (`a` or `d`): ω does not depend on it, but the model keeps it.
#[derive(Clone, Debug, PartialEq)]
pub enum Length {
    Number(f64),
    Symbol(String),
}

/// A parameter as the file wrote it, for tables and legends.
#[derive(Clone, Debug, PartialEq)]
pub struct Written<T> {
    pub value: T,
    /// The literal as it stood in the file (a TOML number or the string's content).
    pub text: String,
}

/// One row of the DH table.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub joint: JointKind,
    /// The twist in this row (α_i standard, α_{i-1} modified).
    pub alpha: Written<AngleValue>,
    /// The length in this row (a_i standard, a_{i-1} modified).
    pub a: Written<Length>,
    pub d: Written<Length>,
    /// Revolute: the constant offset added to the joint variable. Prismatic: the fixed angle.
    pub theta: Written<AngleValue>,
    /// The link's inertia tensor, when the file gives one.
    pub inertia: Option<Inertia>,
    /// The link's mass, when the file gives it.
    pub mass: Option<Written<InertiaValue>>,
    /// The link's centre of mass in its own frame, when the file gives it.
    pub com: Option<[Written<InertiaValue>; 3]>,
    /// The range of the joint variable q_i (offset not included), when the file gives one.
    pub limits: Option<Limits>,
    /// The joint's drive train (rotor inertia, friction), when the file gives one.
    pub drive: Option<DriveTrain>,
}

/// A joint's drive train on the joint side, in Khalil's names: the rotor inertia Ia (added to
/// M's diagonal), viscous friction Fv (Fv q̇) and Coulomb friction Fs; at least one is given.
/// `τ = M q̈ + C q̇ + G + Ia q̈ + Fv q̇ + Fs(q̇)`.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveTrain {
    pub rotor_inertia: Option<Written<InertiaValue>>,
    pub viscous: Option<Written<InertiaValue>>,
    pub coulomb: Option<Coulomb>,
    /// The motor-side values the joint-side ones were converted from, if the file gave
    /// `[link.motor]`.
    pub motor: Option<Motor>,
}

/// Coulomb friction: Fs sgn(q̇), or a value for each direction (0 at rest either way).
#[derive(Clone, Debug, PartialEq)]
pub enum Coulomb {
    Symmetric(Written<InertiaValue>),
    /// The friction torque while q̇ > 0 and while q̇ < 0 (usually negative), as Robotics
    /// Toolbox's `Tc = [Tc+, Tc-]` gives them.
    Directed {
        positive: Written<InertiaValue>,
        negative: Written<InertiaValue>,
    },
}

/// `[link.motor]` as the file wrote it, in Robotics Toolbox's names and signs: the motor's
/// inertia Jm, the gear ratio G (joint rate = motor rate / G), viscous friction B and Coulomb
/// friction Tc = [Tc+, Tc-], all on the motor side. The joint side is Ia = G² Jm,
/// Fv = G² B, Fs = |G| Tc.
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    pub inertia: Option<Written<InertiaValue>>,
    pub gear: Written<InertiaValue>,
    pub viscous: Option<Written<InertiaValue>>,
    pub coulomb: Option<Coulomb>,
}

impl DriveTrain {
    /// Every value it holds, joint side.
    pub fn values(&self) -> Vec<&Written<InertiaValue>> {
        let mut out: Vec<&Written<InertiaValue>> = Vec::new();
        out.extend(&self.rotor_inertia);
        out.extend(&self.viscous);
        match &self.coulomb {
            Some(Coulomb::Symmetric(f)) => out.push(f),
            Some(Coulomb::Directed { positive, negative }) => {
                out.push(positive);
                out.push(negative);
            }
            None => {}
        }
        out
    }
}

/// A joint's range, lower below upper: radians for a revolute joint, the file's length unit
/// for a prismatic one, and each as the file wrote it.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    pub lower: f64,
    pub upper: f64,
    pub text: [String; 2],
}

/// One inertial parameter (an inertia component, a mass, a coordinate of a centre of mass,
/// a component of gravity): an exact number (decimal literals are exact) or a symbol,
/// possibly negated (`"-g"`).
#[derive(Clone, Debug, PartialEq)]
pub enum InertiaValue {
    Exact(crate::algebra::Rational),
    Symbol(String),
    /// `"-name"`: the negative of a symbol.
    Negated(String),
}

impl InertiaValue {
    /// The symbol's name, if the value is one (negated or not).
    pub fn symbol(&self) -> Option<&str> {
        match self {
            InertiaValue::Exact(_) => None,
            InertiaValue::Symbol(name) | InertiaValue::Negated(name) => Some(name),
        }
    }
}

/// The point an inertia tensor is taken about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum About {
    /// The link's centre of mass (URDF's and Robotics Toolbox's convention): `about = "com"`.
    CentreOfMass,
    /// The origin of the link's own frame: `about = "origin"`, and the meaning of a tensor in
    /// a file that gives no masses or centres of mass.
    Origin,
}

impl About {
    pub fn word(self) -> &'static str {
        match self {
            About::CentreOfMass => "com",
            About::Origin => "origin",
        }
    }
}

/// `[link.inertia]`: ixx, iyy, izz, ixy, ixz, iyz, the entries of the symmetric tensor
/// [[ixx ixy ixz] [ixy iyy iyz] [ixz iyz izz]] (URDF's convention), in the link's frame
/// axes, about the point `about`.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertia {
    pub entries: [Written<InertiaValue>; 6],
    pub about: About,
}

/// Which fixed placement a [`Transform`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fixed {
    /// `[base]`: DH frame 0 in the base frame (a URDF's root link).
    Base,
    /// `[tool]`: the tool frame (a URDF's tip link) in the last DH frame.
    Tool,
}

impl Fixed {
    /// The table's name in the file.
    pub fn key(self) -> &'static str {
        match self {
            Fixed::Base => "base",
            Fixed::Tool => "tool",
        }
    }
}

/// A fixed placement as URDF's `<origin xyz rpy>` gives it: translation by `xyz` (lengths in
/// the table's unit, numbers or symbols), then the rotation Rz(yaw) Ry(pitch) Rx(roll) of
/// `rpy`. A quarter turn's sine and cosine are exact; any other angle is an atom
/// ([`Angle::Placement`]) whose value the outputs report, as a numeric twist's is.
#[derive(Clone, Debug, PartialEq)]
pub struct Transform {
    xyz: [Written<Length>; 3],
    rpy: [Written<AngleValue>; 3],
}

impl Transform {
    /// The placement of `xyz` and `rpy` (roll, pitch, yaw); `None` when an angle is a symbol.
    pub fn new(xyz: [Written<Length>; 3], rpy: [Written<AngleValue>; 3]) -> Option<Transform> {
        if rpy.iter().any(|a| matches!(a.value, AngleValue::Symbol(_))) {
            return None;
        }
        Some(Transform { xyz, rpy })
    }

    /// The translation, as the file wrote it.
    pub fn xyz(&self) -> &[Written<Length>; 3] {
        &self.xyz
    }

    /// Roll, pitch and yaw, as the file wrote them: quarter turns or other numbers, never
    /// symbols.
    pub fn rpy(&self) -> &[Written<AngleValue>; 3] {
        &self.rpy
    }

    /// Roll, pitch and yaw in radians.
    pub fn rpy_radians(&self) -> [f64; 3] {
        self.rpy
            .each_ref()
            .map(|a| a.value.radians().unwrap_or(0.0))
    }

    /// The rotation matrix row by row when every angle is a quarter turn (entries 0 and ±1,
    /// one non-zero per row and column); `None` otherwise.
    pub fn quarter_rotation(&self) -> Option<[[i8; 3]; 3]> {
        let turns = |a: &Written<AngleValue>| match a.value {
            AngleValue::QuarterTurns(k) => Some(k),
            _ => None,
        };
        Some(quarter_rpy(
            turns(&self.rpy[0])?,
            turns(&self.rpy[1])?,
            turns(&self.rpy[2])?,
        ))
    }

    /// `true` when the rotation is the identity and every length is the number 0.
    pub fn is_identity(&self) -> bool {
        self.quarter_rotation() == Some([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
            && self
                .xyz
                .iter()
                .all(|w| matches!(w.value, Length::Number(x) if x == 0.0))
    }
}

/// What `name` is when it is a placement angle's (`tool_yaw`: "the yaw of [tool]").
pub fn placement_angle_owner(name: &str) -> Option<String> {
    let k = crate::algebra::PLACEMENT_ANGLES
        .iter()
        .position(|p| *p == name)?;
    let which = if k < 3 { "base" } else { "tool" };
    Some(format!(
        "the {} of [{which}]",
        ["roll", "pitch", "yaw"][k % 3]
    ))
}

/// The [`Angle::Placement`] index of `which`'s roll (`n` = 0), pitch (1) or yaw (2).
pub fn placement_index(which: Fixed, n: usize) -> u32 {
    let first = match which {
        Fixed::Base => 0,
        Fixed::Tool => 3,
    };
    first + n as u32
}

/// The roll, pitch and yaw in quarter turns that give `rotation` (a signed permutation), the
/// fewest and smallest first: `None` for a matrix that is no rotation.
pub fn quarter_rpy_of(rotation: [[i8; 3]; 3]) -> Option<[i64; 3]> {
    let mut turns: Vec<[i64; 3]> = Vec::with_capacity(64);
    for r in [0, 1, -1, 2] {
        for p in [0, 1, -1, 2] {
            for y in [0, 1, -1, 2] {
                turns.push([r, p, y]);
            }
        }
    }
    turns.sort_by_key(|k| {
        (
            k.iter().filter(|x| **x != 0).count(),
            k.iter().map(|x| x.abs()).sum::<i64>(),
        )
    });
    turns
        .into_iter()
        .find(|k| quarter_rpy(k[0], k[1], k[2]) == rotation)
}

/// Rz(k_y·90°) Ry(k_p·90°) Rx(k_r·90°), exactly.
fn quarter_rpy(roll: i64, pitch: i64, yaw: i64) -> [[i8; 3]; 3] {
    let sc = |k: i64| -> (i8, i8) {
        match k.rem_euclid(4) {
            0 => (0, 1),
            1 => (1, 0),
            2 => (0, -1),
            _ => (-1, 0),
        }
    };
    let (sr, cr) = sc(roll);
    let (sp, cp) = sc(pitch);
    let (sy, cy) = sc(yaw);
    let rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]];
    let ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]];
    let rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]];
    let mul = |a: [[i8; 3]; 3], b: [[i8; 3]; 3]| -> [[i8; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    };
    mul(mul(rz, ry), rx)
}

/// Where a file wrote its symbols: provenance for error messages, not part of what the
/// mechanism is, so two mechanisms equal as tables are `==` however their files were laid out.
#[derive(Clone, Debug, Default)]
struct Provenance(Vec<(String, std::ops::Range<usize>)>);

impl PartialEq for Provenance {
    fn eq(&self, _: &Provenance) -> bool {
        true
    }
}

/// A validated mechanism. Built only by the loader (or [`Mechanism::new`]),
/// so every name it holds is legal and unambiguous.
#[derive(Clone, Debug, PartialEq)]
pub struct Mechanism {
    name: Option<String>,
    convention: Convention,
    angle_unit: AngleUnit,
    links: Vec<Link>,
    /// Gravity in the base frame, when the file gives it (else [0, 0, −g]).
    gravity: Option<[Written<InertiaValue>; 3]>,
    /// The unit of the table's lengths, when the file names one (`length_unit = "m"`).
    length_unit: Option<&'static str>,
    /// `[base]`, when the file gives one (else frame 0 is the base frame).
    base: Option<Transform>,
    /// `[tool]`, when the file gives one (else the tool frame is frame n).
    tool: Option<Transform>,
    /// Where each symbol is first written in the file (byte ranges), when it came from one.
    symbol_spans: Provenance,
    symbols: Symbols,
    /// How many of `symbols` appear inside sin/cos (they come first).
    angle_symbols: usize,
}

/// A name that cannot be a user symbol.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NameError {
    /// `alpha3` used anywhere but as row 3's twist (and alike for `theta`).
    Reserved { name: String, owner: String },
    /// Two symbols that would print alike (`phi1` and `phi_1`).
    Ambiguous { name: String, other: String },
}

/// Where an angle sits in the table, for naming its atom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    Alpha(usize),
    Theta(usize),
}

/// `Some((class, j))` when `name` is spelled like a generated row name (`alpha3`, `theta_2`).
fn generated_name(name: &str) -> Option<(&'static str, u64)> {
    for class in ["alpha", "theta"] {
        if let Some(rest) = name.strip_prefix(class) {
            let digits = rest.strip_prefix('_').unwrap_or(rest);
            if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
                return Some((class, digits.parse().unwrap_or(u64::MAX)));
            }
        }
    }
    None
}

/// `true` when a symbol named `name` in `slot` is that slot's own angle (`alpha2` as row 2's
/// twist); in a modified table Craig's name for it counts too (`alpha1` in row 2, `alpha0` in
/// row 1).
fn is_own_name(name: &str, slot: Slot, convention: Convention) -> bool {
    match slot {
        Slot::Alpha(row) => {
            name == format!("alpha{row}")
                || (convention == Convention::Modified && name == format!("alpha{}", row - 1))
        }
        Slot::Theta(row) => name == format!("theta{row}"),
    }
}

impl Mechanism {
    /// Validates names and builds the symbol table; `links` must be 1..=MAX_LINKS long.
    pub fn new(
        name: Option<String>,
        convention: Convention,
        angle_unit: AngleUnit,
        links: Vec<Link>,
    ) -> Result<Mechanism, (usize, Slot, NameError)> {
        let mut symbols = Symbols::default();
        // Printed form → name, to refuse two symbols that would print alike.
        let mut printed: BTreeMap<String, String> = BTreeMap::new();
        for (i, link) in links.iter().enumerate() {
            let row = i + 1;
            for (slot, value) in [
                (Slot::Alpha(row), &link.alpha.value),
                (Slot::Theta(row), &link.theta.value),
            ] {
                let AngleValue::Symbol(name) = value else {
                    continue;
                };
                if let Some(owner) = placement_angle_owner(name) {
                    return Err((
                        row,
                        slot,
                        NameError::Reserved {
                            name: name.clone(),
                            owner,
                        },
                    ));
                }
                if let Some((class, j)) = generated_name(name) {
                    // Craig's `alpha1` in row 2 cannot also be row 1's own `alpha1`.
                    let taken = row >= 2
                        && convention == Convention::Modified
                        && matches!(slot, Slot::Alpha(_))
                        && *name == format!("alpha{}", row - 1)
                        && matches!(&links[row - 2].alpha.value, AngleValue::Symbol(n) if n == name);
                    if taken {
                        return Err((
                            row,
                            slot,
                            NameError::Reserved {
                                name: name.clone(),
                                owner: format!("the twist of row {}", row - 1),
                            },
                        ));
                    }
                    if is_own_name(name, slot, convention)
                        && !(link.joint == JointKind::Revolute && matches!(slot, Slot::Theta(_)))
                    {
                        continue;
                    }
                    let owner = match class {
                        "alpha" => format!("the twist of row {j}"),
                        _ => format!("joint angle {j}"),
                    };
                    return Err((
                        row,
                        slot,
                        NameError::Reserved {
                            name: name.clone(),
                            owner,
                        },
                    ));
                }
                let offset_only =
                    link.joint == JointKind::Revolute && matches!(slot, Slot::Theta(_));
                if offset_only {
                    continue;
                }
                if symbols.index(name).is_none() {
                    if let Some(pretty) = greek_name(name) {
                        if let Some(other) = printed.get(&pretty) {
                            return Err((
                                row,
                                slot,
                                NameError::Ambiguous {
                                    name: name.clone(),
                                    other: other.clone(),
                                },
                            ));
                        }
                        printed.insert(pretty, name.clone());
                    }
                    symbols.intern(name);
                }
            }
        }
        let angle_symbols = symbols.len();
        if convention == Convention::Modified {
            symbols.set_craig();
        }
        for (i, link) in links.iter().enumerate() {
            if link.joint == JointKind::Prismatic {
                symbols.set_prismatic(i as u32 + 1);
            }
        }
        let mut mech = Mechanism {
            name,
            convention,
            angle_unit,
            links,
            gravity: None,
            length_unit: None,
            base: None,
            tool: None,
            symbol_spans: Provenance::default(),
            symbols,
            angle_symbols,
        };
        // The symbols that stand as quantities (lengths, inertial parameters) come after
        // the angles, so that an angle's index does not depend on them.
        for name in mech.quantity_symbol_names() {
            mech.symbols.intern(&name);
        }
        Ok(mech)
    }

    /// Sets gravity (base frame), interning its symbols.
    pub(crate) fn with_gravity(mut self, gravity: Option<[Written<InertiaValue>; 3]>) -> Mechanism {
        if let Some(g) = &gravity {
            for c in g {
                if let Some(name) = c.value.symbol() {
                    self.symbols.intern(name);
                }
            }
        }
        self.gravity = gravity;
        self
    }

    /// Sets the base and tool placements, interning the symbols of their lengths.
    pub(crate) fn with_placements(
        mut self,
        base: Option<Transform>,
        tool: Option<Transform>,
    ) -> Mechanism {
        for t in base.iter().chain(&tool) {
            for w in &t.xyz {
                if let Length::Symbol(name) = &w.value {
                    self.symbols.intern(name);
                }
            }
        }
        self.base = base;
        self.tool = tool;
        self
    }

    /// Records where the file writes each symbol first (the loader's spans).
    pub(crate) fn with_symbol_spans(
        mut self,
        spans: Vec<(String, std::ops::Range<usize>)>,
    ) -> Mechanism {
        for (name, span) in spans {
            if !self.symbol_spans.0.iter().any(|(n, _)| *n == name) {
                self.symbol_spans.0.push((name, span));
            }
        }
        self
    }

    /// Where the file first writes the symbol `name` (a byte range of its text), if it does.
    pub fn symbol_span(&self, name: &str) -> Option<std::ops::Range<usize>> {
        self.symbol_spans
            .0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| s.clone())
    }

    /// `[base]`: where frame 0 sits in the base frame, when the file says.
    pub fn base(&self) -> Option<&Transform> {
        self.base.as_ref()
    }

    /// `[tool]`: where the tool frame sits in the last DH frame, when the file says.
    pub fn tool(&self) -> Option<&Transform> {
        self.tool.as_ref()
    }

    /// The placement `which`, when the file gives it.
    pub fn placement(&self, which: Fixed) -> Option<&Transform> {
        match which {
            Fixed::Base => self.base(),
            Fixed::Tool => self.tool(),
        }
    }

    /// Sets the unit of the table's lengths.
    pub(crate) fn with_length_unit(mut self, unit: Option<&'static str>) -> Mechanism {
        self.length_unit = unit;
        self
    }

    /// The unit of the table's lengths, when the file names one.
    pub fn length_unit(&self) -> Option<&'static str> {
        self.length_unit
    }

    /// Gravity in the base frame as the file gave it; `None` means [0, 0, −g].
    pub fn gravity(&self) -> Option<&[Written<InertiaValue>; 3]> {
        self.gravity.as_ref()
    }

    /// The names of every symbol that stands for a quantity (lengths, masses, centres of
    /// mass, inertia components), in row order.
    pub fn quantity_symbol_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        let mut push = |name: &str| {
            if !names.iter().any(|n| n == name) {
                names.push(name.to_owned());
            }
        };
        for link in &self.links {
            for len in [&link.a.value, &link.d.value] {
                if let Length::Symbol(s) = len {
                    push(s);
                }
            }
            if let Some(m) = &link.mass
                && let Some(name) = m.value.symbol()
            {
                push(name);
            }
            for c in link.com.iter().flatten() {
                if let Some(name) = c.value.symbol() {
                    push(name);
                }
            }
            for e in link.inertia.iter().flat_map(|i| &i.entries) {
                if let Some(name) = e.value.symbol() {
                    push(name);
                }
            }
            for v in link.drive.iter().flat_map(|d| d.values()) {
                if let Some(name) = v.value.symbol() {
                    push(name);
                }
            }
        }
        for c in self.gravity.iter().flatten() {
            if let Some(name) = c.value.symbol() {
                push(name);
            }
        }
        for t in self.base.iter().chain(&self.tool) {
            for w in &t.xyz {
                if let Length::Symbol(s) = &w.value {
                    push(s);
                }
            }
        }
        names
    }

    /// The user symbols that appear inside sin/cos, in order of first use.
    pub fn angle_symbols(&self) -> impl Iterator<Item = &str> {
        self.symbols.iter().take(self.angle_symbols)
    }

    /// The point every inertia tensor of the file is about: the file's (the loader makes them
    /// agree), else the centre of mass, the point of the parameters dhomega generates.
    pub fn inertia_about(&self) -> About {
        self.links
            .iter()
            .find_map(|l| l.inertia.as_ref().map(|i| i.about))
            .unwrap_or(About::CentreOfMass)
    }

    /// `true` when some joint has a drive train.
    pub fn has_drive_train(&self) -> bool {
        self.links.iter().any(|l| l.drive.is_some())
    }

    /// The rigid-body model alone: the same mechanism with every drive train left out
    /// (`--no-drive-train`).
    pub fn without_drive_train(&self) -> Mechanism {
        let mut out = self.clone();
        for link in &mut out.links {
            link.drive = None;
        }
        out
    }

    /// The same mechanism with each joint's drive train replaced by `keep`'s part of it (none
    /// where it returns `None`): what a URDF can hold of it, for instance.
    pub fn with_drive_trains(&self, keep: impl Fn(&DriveTrain) -> Option<DriveTrain>) -> Mechanism {
        let mut out = self.clone();
        for link in &mut out.links {
            link.drive = link.drive.as_ref().and_then(&keep);
        }
        out
    }

    /// `true` when some link gives a mass or a centre of mass.
    pub fn has_inertial_data(&self) -> bool {
        self.links
            .iter()
            .any(|l| l.mass.is_some() || l.com.is_some())
    }

    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    pub fn convention(&self) -> Convention {
        self.convention
    }

    pub fn angle_unit(&self) -> AngleUnit {
        self.angle_unit
    }

    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Row `row` (1-based).
    pub fn link(&self, row: usize) -> &Link {
        &self.links[row - 1]
    }

    pub fn len(&self) -> usize {
        self.links.len()
    }

    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    /// The user symbols that appear inside sin/cos.
    pub fn symbols(&self) -> &Symbols {
        &self.symbols
    }

    /// The angle (atom) that stands for a slot's value, if it is not special.
    pub fn angle_atom(&self, slot: Slot) -> Option<Angle> {
        let (row, value) = match slot {
            Slot::Alpha(row) => (row, &self.link(row).alpha.value),
            Slot::Theta(row) => {
                if self.link(row).joint == JointKind::Revolute {
                    return Some(Angle::Theta(row as u32));
                }
                (row, &self.link(row).theta.value)
            }
        };
        match value {
            AngleValue::QuarterTurns(_) => None,
            AngleValue::Numeric(_) => Some(match slot {
                Slot::Alpha(_) => Angle::Alpha(row as u32),
                Slot::Theta(_) => Angle::Theta(row as u32),
            }),
            AngleValue::Symbol(name) if is_own_name(name, slot, self.convention) => {
                Some(match slot {
                    Slot::Alpha(_) => Angle::Alpha(row as u32),
                    Slot::Theta(_) => Angle::Theta(row as u32),
                })
            }
            AngleValue::Symbol(name) => self.symbols.index(name).map(Angle::Symbol),
        }
    }

    /// sin and cos of a slot's angle: exact constants or atoms.
    pub fn sin_cos(&self, slot: Slot) -> Result<SinCos, AlgebraError> {
        match self.angle_atom(slot) {
            Some(angle) => SinCos::of(angle),
            None => {
                let value = match slot {
                    Slot::Alpha(row) => &self.link(row).alpha.value,
                    Slot::Theta(row) => &self.link(row).theta.value,
                };
                match value {
                    AngleValue::QuarterTurns(k) => Ok(SinCos::quarter_turns(*k)),
                    _ => unreachable!("only quarter turns have no atom"),
                }
            }
        }
    }

    /// sin and cos of `[base]`'s or `[tool]`'s roll (`n` = 0), pitch (1) or yaw (2): exact for
    /// a quarter turn (and for a placement the file does not give), else the atoms of
    /// [`Angle::Placement`].
    pub fn placement_sin_cos(&self, which: Fixed, n: usize) -> Result<SinCos, AlgebraError> {
        match self.placement(which).map(|t| &t.rpy()[n].value) {
            None => Ok(SinCos::quarter_turns(0)),
            Some(AngleValue::QuarterTurns(k)) => Ok(SinCos::quarter_turns(*k)),
            Some(_) => SinCos::of(Angle::Placement(placement_index(which, n))),
        }
    }

    /// The placement angle an [`Angle::Placement`] stands for, if the file gives it.
    pub fn placement_angle(&self, k: u32) -> Option<&Written<AngleValue>> {
        let which = match k / 3 {
            0 => Fixed::Base,
            1 => Fixed::Tool,
            _ => return None,
        };
        self.placement(which).map(|t| &t.rpy()[(k % 3) as usize])
    }

    /// The joints that have a rate Θ̇_j (the revolute ones).
    pub fn rate(&self, row: usize) -> Option<Atom> {
        (self.link(row).joint == JointKind::Revolute).then_some(Atom::Rate(row as u32))
    }

    /// Every non-special numeric angle that names an atom: `(name, radians)`, in row order.
    pub fn constants(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (i, link) in self.links.iter().enumerate() {
            let row = i + 1;
            if let AngleValue::Numeric(r) = link.theta.value
                && link.joint == JointKind::Prismatic
            {
                out.push((format!("theta{row}"), r));
            }
            if let AngleValue::Numeric(r) = link.alpha.value {
                out.push((format!("alpha{row}"), r));
            }
        }
        for (k, name) in crate::algebra::PLACEMENT_ANGLES.iter().enumerate() {
            if let Some(Written {
                value: AngleValue::Numeric(r),
                ..
            }) = self.placement_angle(k as u32)
            {
                out.push(((*name).to_owned(), *r));
            }
        }
        out
    }

    /// Whether `name` is row `row`'s own twist atom (`alpha2`, or Craig's `alpha1` in a
    /// modified table) rather than a symbol.
    pub fn is_own_twist(&self, row: usize, name: &str) -> bool {
        is_own_name(name, Slot::Alpha(row), self.convention)
    }

    /// The name JSON and the legend use for an angle atom.
    pub fn angle_name(&self, angle: Angle) -> String {
        match angle {
            Angle::Theta(j) => format!("theta{j}"),
            Angle::Alpha(j) => format!("alpha{j}"),
            Angle::Placement(k) => crate::algebra::placement_name(k).to_owned(),
            Angle::Symbol(k) => self.symbols.name(k).unwrap_or("?").to_owned(),
        }
    }
}
