//! Floating-point reference: ω_ii from the full 4×4 transforms by dependences (1) and (2), independent of the algebra.

pub mod dynamics;
pub mod geometry;
pub mod urdf;

use std::collections::BTreeMap;

use crate::algebra::{Angle, Atom, Trig};
use crate::mechanism::{AngleValue, Convention, Fixed, JointKind, Length, Mechanism};

pub type Mat4 = [[f64; 4]; 4];

/// A configuration: joint variables q_j (radians for revolute joints, lengths
/// for prismatic ones), joint rates, and a value for every symbol.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Point {
    pub q: Vec<f64>,
    pub rates: Vec<f64>,
    /// Joint accelerations (empty when none are needed).
    pub accels: Vec<f64>,
    pub symbols: BTreeMap<String, f64>,
}

impl Point {
    /// The value of a symbol (the file's, or a generated parameter such as `m3`), 0 if unset.
    pub fn symbol(&self, name: &str) -> f64 {
        self.symbols.get(name).copied().unwrap_or(0.0)
    }

    fn angle(&self, value: &AngleValue) -> f64 {
        match value {
            AngleValue::Symbol(name) => self.symbol(name),
            other => other.radians().unwrap_or(0.0),
        }
    }

    fn length(&self, value: &Length) -> f64 {
        match value {
            Length::Number(x) => *x,
            Length::Symbol(name) => self.symbol(name),
        }
    }

    /// Link j's inertia components (ixx, iyy, izz, ixy, ixz, iyz): the file's numbers, symbols
    /// valued from `symbols`, and an unnamed symbolic component `Ixx3` read as `symbols["Ixx3"]`.
    pub fn inertia(&self, mech: &Mechanism, j: usize) -> [f64; 6] {
        use crate::mechanism::InertiaValue;
        let link = mech.link(j);
        std::array::from_fn(|c| {
            let comp = crate::algebra::InertiaComponent::ALL[c];
            match link.inertia.as_ref().map(|i| &i.entries[c].value) {
                Some(InertiaValue::Exact(r)) => r.to_f64(),
                Some(InertiaValue::Symbol(name)) => self.symbol(name),
                Some(InertiaValue::Negated(name)) => -self.symbol(name),
                None => self.symbol(&format!("I{}{j}", comp.axes())),
            }
        })
    }

    /// Joint j's drive-train parameter `p`, the file's value (symbols valued from `symbols`;
    /// 0 where the file gives none, or for a direction's Coulomb friction of a symmetric one).
    pub fn drive(&self, mech: &Mechanism, j: usize, p: crate::algebra::DriveParameter) -> f64 {
        use crate::algebra::DriveParameter as D;
        use crate::mechanism::{Coulomb, InertiaValue};
        let value = |v: &InertiaValue| match v {
            InertiaValue::Exact(r) => r.to_f64(),
            InertiaValue::Symbol(name) => self.symbol(name),
            InertiaValue::Negated(name) => -self.symbol(name),
        };
        let Some(d) = &mech.link(j).drive else {
            return 0.0;
        };
        match (p, &d.coulomb) {
            (D::RotorInertia, _) => d.rotor_inertia.as_ref().map_or(0.0, |w| value(&w.value)),
            (D::Viscous, _) => d.viscous.as_ref().map_or(0.0, |w| value(&w.value)),
            (D::Coulomb, Some(Coulomb::Symmetric(fs))) => value(&fs.value),
            (D::CoulombPositive, Some(Coulomb::Directed { positive, .. })) => {
                value(&positive.value)
            }
            (D::CoulombNegative, Some(Coulomb::Directed { negative, .. })) => {
                value(&negative.value)
            }
            _ => 0.0,
        }
    }

    /// The whole joint angle θ_j (offset included; fixed for a prismatic joint).
    pub fn theta(&self, mech: &Mechanism, row: usize) -> f64 {
        let link = mech.link(row);
        let offset = self.angle(&link.theta.value);
        match link.joint {
            JointKind::Revolute => self.q[row - 1] + offset,
            JointKind::Prismatic => offset,
        }
    }

    /// The value of an atom of `mech`'s formulas at this point.
    pub fn atom(&self, mech: &Mechanism, atom: Atom) -> f64 {
        let trig = |t: Trig, x: f64| match t {
            Trig::Sin => x.sin(),
            Trig::Cos => x.cos(),
        };
        match atom {
            Atom::Rate(j) => self.rates[j as usize - 1],
            Atom::Accel(j) => self.accels.get(j as usize - 1).copied().unwrap_or(0.0),
            Atom::Sign(j) => sign(self.rates[j as usize - 1]),
            Atom::Inertia(j, c) => self.inertia(mech, j as usize)[c as usize],
            Atom::Mass(j) => self.symbol(&format!("m{j}")),
            Atom::Com(j, axis) => self.symbol(&format!("{}c{j}", axis.name())),
            Atom::Slide(j) => self.length(&mech.link(j as usize).d.value) + self.q[j as usize - 1],
            Atom::Gravity => self.symbol("g"),
            Atom::FirstMoment(..) | Atom::OriginInertia(..) => {
                self.symbol(&crate::algebra::ascii_name(atom, mech.symbols()))
            }
            // A drive-train parameter as a regressor's column: the file's value (0 where it
            // gives none).
            Atom::Drive(j, p) => self.drive(mech, j as usize, p),
            Atom::Symbol(k) => self.symbol(mech.symbols().name(k).unwrap_or("")),
            Atom::Trig(t, Angle::Theta(j)) => trig(t, self.theta(mech, j as usize)),
            Atom::Trig(t, Angle::Alpha(j)) => {
                trig(t, self.angle(&mech.link(j as usize).alpha.value))
            }
            Atom::Trig(t, Angle::Placement(k)) => trig(
                t,
                mech.placement_angle(k)
                    .and_then(|a| a.value.radians())
                    .unwrap_or(0.0),
            ),
            Atom::Trig(t, Angle::Symbol(k)) => {
                trig(t, self.symbol(mech.symbols().name(k).unwrap_or("")))
            }
        }
    }
}

/// sgn(x): 1, 0 or −1 as x is above, at or below zero (0 for NaN).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

pub fn mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut out = [[0.0; 4]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

use geometry::identity;

fn rot_z(t: f64) -> Mat4 {
    let (s, c) = t.sin_cos();
    [
        [c, -s, 0.0, 0.0],
        [s, c, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn rot_x(t: f64) -> Mat4 {
    let (s, c) = t.sin_cos();
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c, -s, 0.0],
        [0.0, s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn trans(x: f64, y: f64, z: f64) -> Mat4 {
    geometry::translation([x, y, z])
}

/// The full transform A_i of row `row`, lengths included.
pub fn transform(mech: &Mechanism, row: usize, p: &Point) -> Mat4 {
    let link = mech.link(row);
    let theta = p.theta(mech, row);
    let alpha = p.angle(&link.alpha.value);
    let a = p.length(&link.a.value);
    let d = p.length(&link.d.value)
        + match link.joint {
            JointKind::Prismatic => p.q[row - 1],
            JointKind::Revolute => 0.0,
        };
    match mech.convention() {
        Convention::Standard => mul(
            &mul(&rot_z(theta), &trans(0.0, 0.0, d)),
            &mul(&trans(a, 0.0, 0.0), &rot_x(alpha)),
        ),
        Convention::Modified => mul(
            &mul(&rot_x(alpha), &trans(a, 0.0, 0.0)),
            &mul(&rot_z(theta), &trans(0.0, 0.0, d)),
        ),
    }
}

fn rot_y(t: f64) -> Mat4 {
    let (s, c) = t.sin_cos();
    [
        [c, 0.0, s, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [-s, 0.0, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// `[base]` (frame 0 in the base frame) or `[tool]` (the tool frame in frame n) as URDF
/// reads an origin, Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll), in floating point from the angles'
/// radians: the identity when the file gives none.
pub fn fixed_transform(mech: &Mechanism, which: Fixed, p: &Point) -> Mat4 {
    let Some(t) = mech.placement(which) else {
        return identity();
    };
    let [x, y, z] = t.xyz().each_ref().map(|w| p.length(&w.value));
    let [roll, pitch, yaw] = t.rpy_radians();
    mul(
        &mul(&trans(x, y, z), &rot_z(yaw)),
        &mul(&rot_y(pitch), &rot_x(roll)),
    )
}

/// The inverse by Gauss-Jordan elimination with partial pivoting: a general
/// inverse, deliberately not the transpose that the paper's (11) allows.
pub fn inverse(m: &Mat4) -> Mat4 {
    let mut a = *m;
    let mut inv = identity();
    for col in 0..4 {
        let pivot = (col..4)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for k in 0..4 {
            a[col][k] /= d;
            inv[col][k] /= d;
        }
        for r in 0..4 {
            if r != col {
                let f = a[r][col];
                for k in 0..4 {
                    a[r][k] -= f * a[col][k];
                    inv[r][k] -= f * inv[col][k];
                }
            }
        }
    }
    inv
}

fn apply(m: &Mat4, v: [f64; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (i, x) in out.iter_mut().enumerate() {
        *x = (0..4).map(|k| m[i][k] * v[k]).sum();
    }
    out
}

/// ω of one link from the full transforms: in its own frame and in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Omega {
    pub local: [f64; 3],
    pub base: [f64; 3],
}

/// ω_ii of every link by the classic route: dependence (1),
/// ω_i = ω_{i-1} + T_{1,i-1} ω_{i,i-1}, in the base frame, then (2),
/// ω_ii = T_{1,i}^{-1} ω_i, with 4-vectors [ω 0] and a computed inverse.
///
/// In Craig's convention joint i turns about z_i, so T_{1,i} carries its axis.
pub fn omegas_classic(mech: &Mechanism, p: &Point) -> Vec<[f64; 3]> {
    classic(mech, p).into_iter().map(|o| o.local).collect()
}

/// Both ω_ii and ω_i of every link by dependences (1) and (2).
pub fn classic(mech: &Mechanism, p: &Point) -> Vec<Omega> {
    let base = fixed_transform(mech, Fixed::Base, p);
    let mut t = base;
    let mut omega_base = [0.0; 4];
    let mut out = Vec::with_capacity(mech.len());
    for row in 1..=mech.len() {
        let before = t;
        t = mul(&t, &transform(mech, row, p));
        let rate = match mech.link(row).joint {
            JointKind::Revolute => p.rates[row - 1],
            JointKind::Prismatic => 0.0,
        };
        let axis_frame = match mech.convention() {
            Convention::Standard => &before,
            Convention::Modified => &t,
        };
        let added = apply(axis_frame, [0.0, 0.0, rate, 0.0]);
        for k in 0..3 {
            omega_base[k] += added[k];
        }
        // ω_ii from the base-frame ω_i through T_{b,i} = T_b T_{0,i}, inverted as a whole.
        let local = apply(&inverse(&t), omega_base);
        out.push(Omega {
            local: [local[0], local[1], local[2]],
            base: [omega_base[0], omega_base[1], omega_base[2]],
        });
    }
    out
}

/// SplitMix64: a small seeded generator, the same on every machine.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
}

/// The symbol names among a mechanism's angles (the only ones ω depends on), in first-use order.
pub fn angle_symbol_names(mech: &Mechanism) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for link in mech.links() {
        for value in [&link.alpha.value, &link.theta.value] {
            if let AngleValue::Symbol(s) = value
                && !names.contains(s)
            {
                names.push(s.clone());
            }
        }
    }
    names
}

/// Every symbol name a mechanism uses (angles and lengths, `[base]` and `[tool]`'s too), in
/// first-use order.
pub fn symbol_names(mech: &Mechanism) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    let mut push = |s: &String| {
        if !names.contains(s) {
            names.push(s.clone());
        }
    };
    for link in mech.links() {
        for value in [&link.alpha.value, &link.theta.value] {
            if let AngleValue::Symbol(s) = value {
                push(s);
            }
        }
        for len in [&link.a.value, &link.d.value] {
            if let Length::Symbol(s) = len {
                push(s);
            }
        }
    }
    for t in mech.base().into_iter().chain(mech.tool()) {
        for w in t.xyz() {
            if let Length::Symbol(s) = &w.value {
                push(s);
            }
        }
    }
    names
}

/// A random configuration: joint angles in [−π, π), prismatic displacements in
/// [0, 1), rates in [−2, 2), and every symbol in [−3, 3).
pub fn random_point(mech: &Mechanism, rng: &mut Rng) -> Point {
    use std::f64::consts::PI;
    let mut point = Point::default();
    for link in mech.links() {
        point.q.push(match link.joint {
            JointKind::Revolute => rng.uniform(-PI, PI),
            JointKind::Prismatic => rng.uniform(0.0, 1.0),
        });
        point.rates.push(rng.uniform(-2.0, 2.0));
    }
    for name in symbol_names(mech) {
        let v = rng.uniform(-3.0, 3.0);
        point.symbols.insert(name, v);
    }
    point
}

/// The names of the parameters dhomega generates for what the file leaves out of the
/// dynamics: `m3`, `xc3`, `Ixx3`, and `g` when the file gives no gravity.
pub fn generated_parameter_names(mech: &Mechanism) -> Vec<String> {
    let mut out = Vec::new();
    if mech.gravity().is_none() {
        out.push("g".to_owned());
    }
    for (n, link) in mech.links().iter().enumerate() {
        let j = n + 1;
        if link.mass.is_none() {
            out.push(format!("m{j}"));
        }
        if link.com.is_none() {
            out.extend(["x", "y", "z"].map(|a| format!("{a}c{j}")));
        }
        if link.inertia.is_none() {
            out.extend(crate::algebra::InertiaComponent::ALL.map(|c| format!("I{}{j}", c.axes())));
        }
    }
    out
}

/// [`random_point`] for the dynamics: joint accelerations in [−2, 2), and every symbol the
/// model needs, the generated ones included (masses in [0.5, 3), the rest in [−1, 1)); the
/// file's quantity symbols in [−3, 3).
pub fn random_dynamics_point(mech: &Mechanism, rng: &mut Rng) -> Point {
    let mut point = random_point(mech, rng);
    point.accels = (0..mech.len()).map(|_| rng.uniform(-2.0, 2.0)).collect();
    for name in mech.quantity_symbol_names() {
        point
            .symbols
            .entry(name)
            .or_insert_with(|| rng.uniform(-3.0, 3.0));
    }
    if let Some(g) = mech.gravity() {
        for c in g {
            if let Some(name) = c.value.symbol() {
                point
                    .symbols
                    .entry(name.to_owned())
                    .or_insert_with(|| rng.uniform(-3.0, 3.0));
            }
        }
    }
    for name in generated_parameter_names(mech) {
        let v = if name.starts_with('m') || name == "g" {
            rng.uniform(0.5, 3.0)
        } else {
            rng.uniform(-1.0, 1.0)
        };
        point.symbols.insert(name, v);
    }
    point
}
