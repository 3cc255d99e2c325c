//! The floating-point reference of the dynamics, independent of the algebra: positions by
//! products of the full 4×4 A_i, geometric Jacobians of the centres of mass from the joint
//! axes, M from the Jacobians; then two routes to C, G and τ: central differences of M
//! (Christoffel symbols) and of V ([`inverse_dynamics`]), and Kane's equations with the
//! Jacobians' time derivatives, exact to rounding ([`kane`]).

// The loops run over the formulas' own subscripts (M_jk, Γ_kji), as the equations read.
#![allow(clippy::needless_range_loop)]

use super::{Mat4, Point, mul, transform};
use crate::algebra::{Axis, InertiaComponent};
use crate::mechanism::{About, InertiaValue, JointKind, Mechanism};

use super::geometry::{
    M3, V3, add, apply_point, cross, dot, mat_vec, origin_of, rotate, rotation, scale, sub,
};

/// One link's mass, centre of mass (own frame) and inertia about the centre of mass (own
/// axes), at a point: the file's numbers, or the point's values of its symbols.
pub fn parameters(mech: &Mechanism, j: usize, p: &Point) -> (f64, V3, M3) {
    let link = mech.link(j);
    let value = |v: &InertiaValue| match v {
        InertiaValue::Exact(r) => r.to_f64(),
        InertiaValue::Symbol(name) => p.symbol(name),
        InertiaValue::Negated(name) => -p.symbol(name),
    };
    let m = link
        .mass
        .as_ref()
        .map_or_else(|| p.symbol(&format!("m{j}")), |m| value(&m.value));
    let c: V3 = std::array::from_fn(|k| match &link.com {
        Some(c) => value(&c[k].value),
        None => p.symbol(&format!("{}c{j}", Axis::ALL[k].name())),
    });
    let mut t = [[0.0; 3]; 3];
    for (k, comp) in InertiaComponent::ALL.iter().enumerate() {
        let x = match link.inertia.as_ref().map(|i| &i.entries[k].value) {
            Some(v) => value(v),
            None => p.symbol(&format!("I{}{j}", comp.axes())),
        };
        let (r, col) = comp.position();
        t[r][col] = x;
        t[col][r] = x;
    }
    if mech.inertia_about() == About::Origin {
        // The parallel-axis theorem backwards: I_c = I_o − m (cᵀc E − c cᵀ).
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        for r in 0..3 {
            for col in 0..3 {
                let e = if r == col { 1.0 } else { 0.0 };
                t[r][col] -= m * (cc * e - c[r] * c[col]);
            }
        }
    }
    (m, c, t)
}

/// Gravity in the base frame at a point, as the file gives it (`[base]`'s axes).
pub fn gravity(mech: &Mechanism, p: &Point) -> V3 {
    match mech.gravity() {
        Some(g) => std::array::from_fn(|k| match &g[k].value {
            InertiaValue::Exact(r) => r.to_f64(),
            InertiaValue::Symbol(name) => p.symbol(name),
            InertiaValue::Negated(name) => -p.symbol(name),
        }),
        None => [0.0, 0.0, -p.symbol("g")],
    }
}

/// T_{0,i} for i = 0..=n in the base frame (T_{0,0} = `[base]`, the identity without one), by
/// products of the full A_i.
pub fn frames(mech: &Mechanism, p: &Point) -> Vec<Mat4> {
    let mut out = vec![super::fixed_transform(
        mech,
        crate::mechanism::Fixed::Base,
        p,
    )];
    for row in 1..=mech.len() {
        let next = mul(
            out.last().expect("starts with the base"),
            &transform(mech, row, p),
        );
        out.push(next);
    }
    out
}

/// The base-frame centres of mass r_ci.
pub fn centres_of_mass(mech: &Mechanism, p: &Point) -> Vec<V3> {
    let t = frames(mech, p);
    (1..=mech.len())
        .map(|i| apply_point(&t[i], parameters(mech, i, p).1))
        .collect()
}

/// V = −Σ m_i gᵀ r_ci.
pub fn potential(mech: &Mechanism, p: &Point) -> f64 {
    let g = gravity(mech, p);
    centres_of_mass(mech, p)
        .iter()
        .enumerate()
        .map(|(i, r)| -parameters(mech, i + 1, p).0 * dot(g, *r))
        .sum()
}

/// M(q) = Σ_i m_i J_viᵀ J_vi + J_ωiᵀ R_0i I_ci R_0iᵀ J_ωi, with the geometric Jacobians
/// (joint j's axis z from T_{0,j−1} in standard DH, T_{0,j} in modified).
pub fn mass_matrix(mech: &Mechanism, p: &Point) -> Vec<Vec<f64>> {
    let n = mech.len();
    let t = frames(mech, p);
    let axis_frame = |j: usize| match mech.convention() {
        crate::mechanism::Convention::Standard => &t[j - 1],
        crate::mechanism::Convention::Modified => &t[j],
    };
    let mut m = vec![vec![0.0; n]; n];
    for i in 1..=n {
        let (mass, c, ic) = parameters(mech, i, p);
        let rc = apply_point(&t[i], c);
        let r = rotation(&t[i]);
        // I in the base frame: R I Rᵀ.
        let ib = rotate(&r, &ic);
        let mut jv = vec![[0.0; 3]; n];
        let mut jw = vec![[0.0; 3]; n];
        for j in 1..=i {
            let f = axis_frame(j);
            let z = [f[0][2], f[1][2], f[2][2]];
            let o = [f[0][3], f[1][3], f[2][3]];
            match mech.link(j).joint {
                JointKind::Revolute => {
                    jw[j - 1] = z;
                    jv[j - 1] = cross(z, [rc[0] - o[0], rc[1] - o[1], rc[2] - o[2]]);
                }
                JointKind::Prismatic => jv[j - 1] = z,
            }
        }
        for a in 0..n {
            for b in 0..n {
                let iw: V3 = std::array::from_fn(|k| dot(ib[k], jw[b]));
                m[a][b] += mass * dot(jv[a], jv[b]) + dot(jw[a], iw);
            }
        }
    }
    m
}

fn shifted(mech: &Mechanism, p: &Point, j: usize, h: f64) -> Point {
    let mut q = p.clone();
    q.q[j] += h;
    let _ = mech;
    q
}

/// The step of the central differences.
const H: f64 = 1e-5;

/// τ = M q̈ + C q̇ + G with C from the Christoffel symbols of central differences of M, and
/// G from central differences of V; also returns M, C q̇ and G.
pub fn inverse_dynamics(mech: &Mechanism, p: &Point) -> Reference {
    let n = mech.len();
    let m = mass_matrix(mech, p);
    // dm[i][j][k] = ∂M_jk/∂q_i.
    let dm: Vec<Vec<Vec<f64>>> = (0..n)
        .map(|i| {
            let plus = mass_matrix(mech, &shifted(mech, p, i, H));
            let minus = mass_matrix(mech, &shifted(mech, p, i, -H));
            (0..n)
                .map(|j| {
                    (0..n)
                        .map(|k| (plus[j][k] - minus[j][k]) / (2.0 * H))
                        .collect()
                })
                .collect()
        })
        .collect();
    let qd = &p.rates;
    let mut coriolis = vec![0.0; n];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let gamma = 0.5 * (dm[i][k][j] + dm[j][k][i] - dm[k][i][j]);
                coriolis[k] += gamma * qd[i] * qd[j];
            }
        }
    }
    let gravity: Vec<f64> = (0..n)
        .map(|i| {
            (potential(mech, &shifted(mech, p, i, H)) - potential(mech, &shifted(mech, p, i, -H)))
                / (2.0 * H)
        })
        .collect();
    let torque = (0..n)
        .map(|k| {
            (0..n)
                .map(|j| m[k][j] * p.accels.get(j).copied().unwrap_or(0.0))
                .sum::<f64>()
                + coriolis[k]
                + gravity[k]
        })
        .collect();
    let kinetic = 0.5
        * (0..n)
            .map(|j| (0..n).map(|k| m[j][k] * qd[j] * qd[k]).sum::<f64>())
            .sum::<f64>();
    Reference {
        mass: m,
        coriolis,
        gravity,
        friction: vec![0.0; n],
        torque,
        kinetic,
        potential: potential(mech, p),
    }
    .with_drive_train(mech, p)
}

/// The reference's numbers at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// M(q), the rotor inertias on its diagonal.
    pub mass: Vec<Vec<f64>>,
    /// C(q, q̇) q̇.
    pub coriolis: Vec<f64>,
    pub gravity: Vec<f64>,
    /// The drive train's friction F(q̇).
    pub friction: Vec<f64>,
    pub torque: Vec<f64>,
    pub kinetic: f64,
    pub potential: f64,
}

/// Every joint's rotor inertia Ia_j (0 without one) and friction F_j(q̇) at `p`, as
/// Robotics Toolbox computes a joint's: Fv q̇ plus the Coulomb value of the rate's direction
/// (Fs⁺ while q̇ > 0, Fs⁻ while q̇ < 0, ±Fs when symmetric) and nothing at rest.
pub fn drive_train(mech: &Mechanism, p: &Point) -> (Vec<f64>, Vec<f64>) {
    use crate::mechanism::Coulomb;
    let value = |v: &InertiaValue| match v {
        InertiaValue::Exact(r) => r.to_f64(),
        InertiaValue::Symbol(name) => p.symbol(name),
        InertiaValue::Negated(name) => -p.symbol(name),
    };
    let n = mech.len();
    let mut rotor = vec![0.0; n];
    let mut friction = vec![0.0; n];
    for j in 0..n {
        let Some(d) = &mech.link(j + 1).drive else {
            continue;
        };
        let qd = p.rates[j];
        rotor[j] = d.rotor_inertia.as_ref().map_or(0.0, |ia| value(&ia.value));
        let viscous = d.viscous.as_ref().map_or(0.0, |fv| value(&fv.value));
        let (up, down) = match &d.coulomb {
            None => (0.0, 0.0),
            Some(Coulomb::Symmetric(fs)) => (value(&fs.value), -value(&fs.value)),
            Some(Coulomb::Directed { positive, negative }) => {
                (value(&positive.value), value(&negative.value))
            }
        };
        friction[j] = viscous * qd;
        if qd > 0.0 {
            friction[j] += up;
        } else if qd < 0.0 {
            friction[j] += down;
        }
    }
    (rotor, friction)
}

impl Reference {
    /// The rigid bodies' numbers with the drive train added: Ia on M's diagonal, in T and in
    /// τ (Ia q̈), and F in τ.
    fn with_drive_train(mut self, mech: &Mechanism, p: &Point) -> Reference {
        let (rotor, friction) = drive_train(mech, p);
        for j in 0..mech.len() {
            let accel = p.accels.get(j).copied().unwrap_or(0.0);
            self.mass[j][j] += rotor[j];
            self.kinetic += 0.5 * rotor[j] * p.rates[j] * p.rates[j];
            self.torque[j] += rotor[j] * accel + friction[j];
        }
        self.friction = friction;
        self
    }
}

/// The velocities of one link in the base frame, from the joint axes of the 4×4 frames: ω_i,
/// the origin's velocity v_i and the centre of mass's v̄_i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkVelocity {
    pub omega: V3,
    pub origin: V3,
    pub com: V3,
}

/// The joint axes of a configuration: joint j's unit axis z_j and a point o_j on it (the z
/// axis and origin of T_{0,j−1} in standard DH, of T_{0,j} in modified), and the frames.
struct Axes {
    frames: Vec<Mat4>,
    z: Vec<V3>,
    o: Vec<V3>,
    revolute: Vec<bool>,
}

impl Axes {
    fn new(mech: &Mechanism, p: &Point) -> Axes {
        let frames = frames(mech, p);
        let at = |j: usize| match mech.convention() {
            crate::mechanism::Convention::Standard => &frames[j - 1],
            crate::mechanism::Convention::Modified => &frames[j],
        };
        let n = mech.len();
        let z = (1..=n)
            .map(|j| [at(j)[0][2], at(j)[1][2], at(j)[2][2]])
            .collect();
        let o = (1..=n).map(|j| origin_of(at(j))).collect();
        let revolute = (1..=n)
            .map(|j| mech.link(j).joint == JointKind::Revolute)
            .collect();
        Axes {
            frames,
            z,
            o,
            revolute,
        }
    }

    /// Column j (0-based) of the geometric Jacobian of a point r: z_j × (r − o_j), or z_j.
    fn column(&self, j: usize, r: V3) -> V3 {
        match self.revolute[j] {
            true => cross(self.z[j], sub(r, self.o[j])),
            false => self.z[j],
        }
    }

    /// The velocity of a point r carried by link `link` (1-based; 0 is the base).
    fn velocity(&self, link: usize, r: V3, rates: &[f64]) -> V3 {
        (0..link).fold([0.0; 3], |v, j| add(v, scale(rates[j], self.column(j, r))))
    }

    /// ω of link `link` (1-based; 0 is the base): Σ z_j q̇_j over its revolute joints.
    fn omega(&self, link: usize, rates: &[f64]) -> V3 {
        (0..link)
            .filter(|&j| self.revolute[j])
            .fold([0.0; 3], |w, j| add(w, scale(rates[j], self.z[j])))
    }

    /// J̇ q̇ of a point r carried by link `link`: its acceleration at q̈ = 0. With ż_j = ω_{j−1} ×
    /// z_j (the frame holding axis j turns with link j − 1, or about z_j itself on top):
    /// d/dt [z_j × (r − o_j)] = ż_j × (r − o_j) + z_j × (ṙ − ȯ_j), and d/dt z_j = ż_j.
    fn velocity_product(&self, link: usize, r: V3, rates: &[f64]) -> V3 {
        let r_dot = self.velocity(link, r, rates);
        (0..link).fold([0.0; 3], |a, j| {
            let z_dot = cross(self.omega(j, rates), self.z[j]);
            let term = match self.revolute[j] {
                true => {
                    let o_dot = self.velocity(j, self.o[j], rates);
                    add(
                        cross(z_dot, sub(r, self.o[j])),
                        cross(self.z[j], sub(r_dot, o_dot)),
                    )
                }
                false => z_dot,
            };
            add(a, scale(rates[j], term))
        })
    }

    /// ω̇ of link `link` at q̈ = 0: Σ ż_j q̇_j over its revolute joints.
    fn omega_product(&self, link: usize, rates: &[f64]) -> V3 {
        (0..link)
            .filter(|&j| self.revolute[j])
            .fold([0.0; 3], |a, j| {
                add(a, scale(rates[j], cross(self.omega(j, rates), self.z[j])))
            })
    }
}

/// ω_i, v_i and v̄_i of every link in the base frame, as sums of Jacobian columns times q̇.
pub fn link_velocities(mech: &Mechanism, p: &Point) -> Vec<LinkVelocity> {
    let axes = Axes::new(mech, p);
    (1..=mech.len())
        .map(|i| {
            let t = &axes.frames[i];
            let com = apply_point(t, parameters(mech, i, p).1);
            LinkVelocity {
                omega: axes.omega(i, &p.rates),
                origin: axes.velocity(i, origin_of(t), &p.rates),
                com: axes.velocity(i, com, &p.rates),
            }
        })
        .collect()
}

/// Kane's equations at a point, with nothing differenced: τ_k = Σ_i J_vi,kᵀ m_i (a_ci − g) +
/// J_ωi,kᵀ (I_i α_i + ω_i × I_i ω_i), every quantity in the base frame from the 4×4 frames,
/// a_ci = J_vi q̈ + J̇_vi q̇ and α_i = J_ωi q̈ + J̇_ωi q̇. C q̇ is τ at q̈ = 0 without gravity,
/// G is τ at rest. Agrees with [`inverse_dynamics`] to its differences' accuracy and with the
/// closed forms to rounding.
pub fn kane(mech: &Mechanism, p: &Point) -> Reference {
    let n = mech.len();
    let axes = Axes::new(mech, p);
    let g = gravity(mech, p);
    let zero = vec![0.0; n];
    let accels: Vec<f64> = (0..n)
        .map(|j| p.accels.get(j).copied().unwrap_or(0.0))
        .collect();
    let torque = |rates: &[f64], accels: &[f64], gravity: V3| -> Vec<f64> {
        let mut tau = vec![0.0; n];
        for i in 1..=n {
            let (mass, c, ic) = parameters(mech, i, p);
            let t = &axes.frames[i];
            let rc = apply_point(t, c);
            let r = rotation(t);
            let ib = rotate(&r, &ic);
            let a_c = add(
                axes.velocity(i, rc, accels),
                axes.velocity_product(i, rc, rates),
            );
            let w = axes.omega(i, rates);
            let alpha = add(axes.omega(i, accels), axes.omega_product(i, rates));
            let force = scale(mass, sub(a_c, gravity));
            let moment = add(mat_vec(&ib, alpha), cross(w, mat_vec(&ib, w)));
            for k in 0..i {
                tau[k] += dot(axes.column(k, rc), force);
                if axes.revolute[k] {
                    tau[k] += dot(axes.z[k], moment);
                }
            }
        }
        tau
    };
    let m = mass_matrix(mech, p);
    let qd = &p.rates;
    let kinetic = 0.5
        * (0..n)
            .map(|j| (0..n).map(|k| m[j][k] * qd[j] * qd[k]).sum::<f64>())
            .sum::<f64>();
    Reference {
        coriolis: torque(qd, &zero, [0.0; 3]),
        gravity: torque(&zero, &zero, g),
        friction: vec![0.0; n],
        torque: torque(qd, &accels, g),
        mass: m,
        kinetic,
        potential: potential(mech, p),
    }
    .with_drive_train(mech, p)
}
