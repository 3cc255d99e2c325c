//! Atoms (joint rates, sines and cosines of angles) and their packed, ordered encoding.
//!
//! A factor `atom^pow` is packed into one `u32` so that comparing two packed
//! factors as integers is the print order: rates before trigonometric
//! factors, rates by joint, trigonometric factors by DH row (θ_j before α_j,
//! sin before cos), user symbols last; for one atom, lower powers first.
//!
//! ```text
//! bits 30..31  kind   0 joint rate or acceleration, 1 link parameter (index 32·link +
//!                     slot: 0..=5 inertia, 6 mass, 7..=9 centre of mass, 10 slide d_j,
//!                     12..=14 first moment MX..MZ, 16..=21 inertia about the origin XX..ZZ,
//!                     22..=26 the drive train's Ia, Fv, Fs, Fs⁺, Fs⁻;
//!                     gravity g is slot 11 of link 0), 2 row angle, 3 user symbol
//! bits 10..29  index  joint / row / symbol number
//! bit  9       class  kind 0: 0 Θ̇_j, 1 Θ̈_j; row angles: 0 θ_j, 1 α_j (and, at the
//!                     top indices, the placements' roll, pitch and yaw);
//!                     user symbols: 0 inside sin/cos, 1 the symbol itself
//! bit  8       fn     0 sin, 1 cos; kind 0 class 0: 1 sgn(Θ̇_j)
//! bits 0..7    pow    1..=255
//! ```

use std::fmt;

/// The largest joint, row or symbol index an atom can carry.
pub const MAX_INDEX: u32 = (1 << 20) - 1;
/// The largest power of one atom inside a monomial.
pub const MAX_POW: u32 = 255;

/// An angle that appears inside sin or cos.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Angle {
    /// θ_j, the whole joint angle of row j (offset included).
    Theta(u32),
    /// α_j, the twist written in row j of the table.
    Alpha(u32),
    /// A roll, pitch or yaw of `[base]` or `[tool]` that is no quarter turn, by its index in
    /// [`PLACEMENT_ANGLES`].
    Placement(u32),
    /// A user's symbol, by its number in the mechanism's symbol table.
    Symbol(u32),
}

/// The placement angles' names (ASCII, JSON and code), by [`Angle::Placement`] index:
/// `[base]`'s roll, pitch and yaw, then `[tool]`'s.
pub const PLACEMENT_ANGLES: [&str; 6] = [
    "base_roll",
    "base_pitch",
    "base_yaw",
    "tool_roll",
    "tool_pitch",
    "tool_yaw",
];

/// The packed row index of the first placement angle: past every row a table can have, so
/// the placements print after the rows' angles.
const PLACEMENT_INDEX: u32 = MAX_INDEX - 7;

/// The six independent entries of a symmetric inertia tensor, in file order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum InertiaComponent {
    Ixx = 0,
    Iyy = 1,
    Izz = 2,
    Ixy = 3,
    Ixz = 4,
    Iyz = 5,
}

impl InertiaComponent {
    pub const ALL: [InertiaComponent; 6] = [
        InertiaComponent::Ixx,
        InertiaComponent::Iyy,
        InertiaComponent::Izz,
        InertiaComponent::Ixy,
        InertiaComponent::Ixz,
        InertiaComponent::Iyz,
    ];

    /// `ixx`, `iyy`, …: the key in a mechanism file.
    pub fn key(self) -> &'static str {
        ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"][self as usize]
    }

    /// `xx`, `xy`, …: the subscript.
    pub fn axes(self) -> &'static str {
        ["xx", "yy", "zz", "xy", "xz", "yz"][self as usize]
    }

    /// The tensor entry (row, column) this component fills, and its mirror.
    pub fn position(self) -> (usize, usize) {
        [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)][self as usize]
    }
}

/// A joint's drive-train parameter as a column of the regressor (Khalil's Ia, Fv, Fs, and
/// for a Coulomb friction of each direction Fs⁺ and Fs⁻).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DriveParameter {
    RotorInertia = 0,
    Viscous = 1,
    Coulomb = 2,
    CoulombPositive = 3,
    CoulombNegative = 4,
}

impl DriveParameter {
    pub const ALL: [DriveParameter; 5] = [
        DriveParameter::RotorInertia,
        DriveParameter::Viscous,
        DriveParameter::Coulomb,
        DriveParameter::CoulombPositive,
        DriveParameter::CoulombNegative,
    ];

    /// Its ASCII name before the joint's number: `Ia`, `Fv`, `Fs`, `Fsp`, `Fsn`.
    pub fn ascii(self) -> &'static str {
        ["Ia", "Fv", "Fs", "Fsp", "Fsn"][self as usize]
    }

    /// JSON's name of the factor.
    pub fn json(self) -> &'static str {
        [
            "rotor_inertia",
            "viscous",
            "coulomb",
            "coulomb_positive",
            "coulomb_negative",
        ][self as usize]
    }
}

/// A coordinate axis of a link frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    X = 0,
    Y = 1,
    Z = 2,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// `x`, `y`, `z`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self as usize]
    }
}

/// The slots of a link parameter (kind 1) after the six inertia components.
const MASS_SLOT: u32 = 6;
const COM_SLOT: u32 = 7;
const SLIDE_SLOT: u32 = 10;
const GRAVITY_SLOT: u32 = 11;
const FIRST_MOMENT_SLOT: u32 = 12;
const ORIGIN_INERTIA_SLOT: u32 = 16;
const DRIVE_SLOT: u32 = 22;
/// Link parameters per link in the packed index.
const SLOTS: u32 = 32;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Trig {
    Sin,
    Cos,
}

/// An indeterminate of the polynomial ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Atom {
    /// Θ̇_j, the rate of joint j.
    Rate(u32),
    /// Θ̈_j, the acceleration of joint j.
    Accel(u32),
    /// sgn(Θ̇_j): 1, 0 or −1 as joint j's rate is above, at or below zero (Coulomb friction's
    /// direction). Its square is 1 in motion and 0 at rest, so no power of it is reduced.
    Sign(u32),
    /// A component of link j's inertia tensor, symbolic (about its own frame for `--energy`,
    /// about its centre of mass for the dynamics).
    Inertia(u32, InertiaComponent),
    /// m_j, link j's mass, symbolic.
    Mass(u32),
    /// A coordinate of link j's centre of mass in frame j (x̄_j, ȳ_j, z̄_j), symbolic.
    Com(u32, Axis),
    /// d_j, the whole length d of prismatic joint j (its variable, offset included).
    Slide(u32),
    /// g, the magnitude of gravity when the file gives none.
    Gravity,
    /// A component of link j's first moment of mass m·c (Khalil's MX_j, MY_j, MZ_j): a
    /// barycentric parameter of the regressor.
    FirstMoment(u32, Axis),
    /// A component of link j's inertia about its frame origin (Khalil's XX_j, XY_j, …): a
    /// barycentric parameter of the regressor.
    OriginInertia(u32, InertiaComponent),
    /// A parameter of joint j's drive train (Ia_j, Fv_j, Fs_j, …): a column of the regressor.
    Drive(u32, DriveParameter),
    /// A user's symbol as a quantity of its own (a length, a mass, a component of gravity).
    Symbol(u32),
    /// sin or cos of an angle.
    Trig(Trig, Angle),
}

/// The print order (the packed order); atoms too large to pack, which no polynomial holds,
/// come last in an order of their own.
impl Ord for Atom {
    fn cmp(&self, other: &Atom) -> std::cmp::Ordering {
        match (self.key(), other.key()) {
            (Some(a), Some(b)) => a.cmp(&b),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => format!("{self:?}").cmp(&format!("{other:?}")),
        }
    }
}

impl PartialOrd for Atom {
    fn partial_cmp(&self, other: &Atom) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Atom {
    pub fn sin(angle: Angle) -> Atom {
        Atom::Trig(Trig::Sin, angle)
    }

    pub fn cos(angle: Angle) -> Atom {
        Atom::Trig(Trig::Cos, angle)
    }

    /// The packed key of this atom with power 0; `None` if an index exceeds [`MAX_INDEX`].
    pub(crate) fn key(self) -> Option<u32> {
        let (kind, index, class, func) = match self {
            Atom::Rate(j) => (0, j, 0, 0),
            Atom::Accel(j) => (0, j, 1, 0),
            Atom::Sign(j) => (0, j, 0, 1),
            Atom::Inertia(j, c) => return parameter_key(j, c as u32),
            Atom::Mass(j) => return parameter_key(j, MASS_SLOT),
            Atom::Com(j, axis) => return parameter_key(j, COM_SLOT + axis as u32),
            Atom::Slide(j) => return parameter_key(j, SLIDE_SLOT),
            Atom::Gravity => return parameter_key(0, GRAVITY_SLOT),
            Atom::FirstMoment(j, axis) => return parameter_key(j, FIRST_MOMENT_SLOT + axis as u32),
            Atom::OriginInertia(j, c) => return parameter_key(j, ORIGIN_INERTIA_SLOT + c as u32),
            Atom::Drive(j, p) => return parameter_key(j, DRIVE_SLOT + p as u32),
            Atom::Symbol(k) => (3, k, 1, 0),
            Atom::Trig(t, angle) => {
                let func = match t {
                    Trig::Sin => 0,
                    Trig::Cos => 1,
                };
                match angle {
                    Angle::Theta(j) => (2, j, 0, func),
                    // Twist indices stop short of the placements' (no table is that long).
                    Angle::Alpha(j) if j >= PLACEMENT_INDEX => return None,
                    Angle::Alpha(j) => (2, j, 1, func),
                    Angle::Placement(k) if k as usize >= PLACEMENT_ANGLES.len() => return None,
                    Angle::Placement(k) => (2, PLACEMENT_INDEX + k, 1, func),
                    Angle::Symbol(k) => (3, k, 0, func),
                }
            }
        };
        if index > MAX_INDEX {
            return None;
        }
        Some((kind << 30) | (index << 10) | (class << 9) | (func << 8))
    }

    pub(crate) fn from_key(key: u32) -> Atom {
        let kind = key >> 30;
        let index = (key >> 10) & MAX_INDEX;
        let class = (key >> 9) & 1;
        let func = if (key >> 8) & 1 == 0 {
            Trig::Sin
        } else {
            Trig::Cos
        };
        match (kind, class) {
            (0, 0) if func == Trig::Cos => Atom::Sign(index),
            (0, 0) => Atom::Rate(index),
            (0, _) => Atom::Accel(index),
            (1, _) => {
                let (j, slot) = (index / SLOTS, index % SLOTS);
                match slot {
                    0..=5 => Atom::Inertia(j, InertiaComponent::ALL[slot as usize]),
                    MASS_SLOT => Atom::Mass(j),
                    7..=9 => Atom::Com(j, Axis::ALL[(slot - COM_SLOT) as usize]),
                    SLIDE_SLOT => Atom::Slide(j),
                    12..=14 => Atom::FirstMoment(j, Axis::ALL[(slot - FIRST_MOMENT_SLOT) as usize]),
                    16..=21 => Atom::OriginInertia(
                        j,
                        InertiaComponent::ALL[(slot - ORIGIN_INERTIA_SLOT) as usize],
                    ),
                    22..=26 => Atom::Drive(j, DriveParameter::ALL[(slot - DRIVE_SLOT) as usize]),
                    _ => Atom::Gravity,
                }
            }
            (2, 0) => Atom::Trig(func, Angle::Theta(index)),
            (2, _) if index >= PLACEMENT_INDEX => {
                Atom::Trig(func, Angle::Placement(index - PLACEMENT_INDEX))
            }
            (2, _) => Atom::Trig(func, Angle::Alpha(index)),
            (_, 0) => Atom::Trig(func, Angle::Symbol(index)),
            _ => Atom::Symbol(index),
        }
    }
}

/// The packed key of link `j`'s parameter in `slot`; `None` past [`MAX_INDEX`].
fn parameter_key(j: u32, slot: u32) -> Option<u32> {
    match j.checked_mul(SLOTS).map(|x| x + slot) {
        Some(index) if index <= MAX_INDEX => Some((1 << 30) | (index << 10)),
        _ => None,
    }
}

/// A packed factor `atom^pow`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Factor(pub(crate) u32);

impl Factor {
    pub(crate) const ATOM_MASK: u32 = !0xff;

    #[cfg(test)]
    pub(crate) fn new(atom: Atom, pow: u32) -> Option<Factor> {
        if pow == 0 || pow > MAX_POW {
            return None;
        }
        Some(Factor(atom.key()? | pow))
    }

    pub(crate) fn atom_key(self) -> u32 {
        self.0 & Self::ATOM_MASK
    }

    #[inline]
    pub(crate) fn atom(self) -> Atom {
        Atom::from_key(self.0)
    }

    pub(crate) fn pow(self) -> u32 {
        self.0 & 0xff
    }
}

impl fmt::Debug for Factor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}^{}", self.atom(), self.pow())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_round_trips_every_kind_of_atom() {
        for atom in [
            Atom::Rate(1),
            Atom::Rate(MAX_INDEX),
            Atom::sin(Angle::Theta(7)),
            Atom::cos(Angle::Theta(7)),
            Atom::sin(Angle::Alpha(3)),
            Atom::cos(Angle::Alpha(3)),
            Atom::sin(Angle::Symbol(0)),
            Atom::cos(Angle::Symbol(12)),
            Atom::Inertia(4, InertiaComponent::Iyz),
            Atom::Mass(3),
            Atom::Com(2, Axis::X),
            Atom::Com(2, Axis::Z),
            Atom::Slide(5),
            Atom::Gravity,
            Atom::Symbol(0),
            Atom::Symbol(7),
            Atom::FirstMoment(3, Axis::Y),
            Atom::OriginInertia(2, InertiaComponent::Ixz),
            Atom::OriginInertia(6, InertiaComponent::Iyz),
        ] {
            let f = Factor::new(atom, 3).unwrap();
            assert_eq!(f.atom(), atom);
            assert_eq!(f.pow(), 3);
        }
        assert_eq!(Factor::new(Atom::Rate(MAX_INDEX + 1), 1), None);
        assert_eq!(Factor::new(Atom::Rate(1), 0), None);
        assert_eq!(Factor::new(Atom::Rate(1), MAX_POW + 1), None);
    }

    #[test]
    fn packed_order_is_print_order() {
        let order = [
            Atom::Rate(1),
            Atom::Rate(2),
            Atom::Gravity,
            Atom::Inertia(1, InertiaComponent::Ixx),
            Atom::Mass(1),
            Atom::Com(1, Axis::X),
            Atom::Com(1, Axis::Y),
            Atom::Slide(1),
            Atom::Mass(2),
            Atom::sin(Angle::Theta(1)),
            Atom::cos(Angle::Theta(1)),
            Atom::sin(Angle::Alpha(1)),
            Atom::cos(Angle::Alpha(1)),
            Atom::sin(Angle::Theta(2)),
            Atom::sin(Angle::Symbol(0)),
            Atom::cos(Angle::Symbol(0)),
            Atom::Symbol(0),
            Atom::sin(Angle::Symbol(1)),
        ];
        for pair in order.windows(2) {
            let a = Factor::new(pair[0], 1).unwrap();
            let b = Factor::new(pair[1], 1).unwrap();
            assert!(a < b, "{a:?} should sort before {b:?}");
        }
        let s2 = Atom::sin(Angle::Theta(2));
        assert!(Factor::new(s2, 1).unwrap() < Factor::new(s2, 2).unwrap());
    }
}
