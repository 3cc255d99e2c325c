//! The floating-point reference of a URDF chain, independent of DH: each link's frame by the
//! URDF's own rule, child = parent · origin · motion(axis, q), with 4×4 products, and its
//! equations of motion from those frames and the links' spatial inertias (the
//! composite-rigid-body algorithm for M, Newton–Euler for τ, G and C q̇).

use std::collections::HashMap;

use super::geometry::{
    M3, V3, add, cross, dot, identity, mat_vec, origin_of, rotate, rotation as block, scale,
    translation,
};
use super::{Mat4, mul};
use crate::urdf::{Chain, JointType, Origin};

/// The rotation by `angle` about the unit vector `u` (Rodrigues).
fn rotation(u: [f64; 3], angle: f64) -> Mat4 {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let [x, y, z] = u;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.0],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.0],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// `<origin xyz rpy>`: translate, then R = Rz(yaw) Ry(pitch) Rx(roll).
pub fn origin(o: &Origin) -> Mat4 {
    let [roll, pitch, yaw] = o.rpy.clone().map(|n| n.value);
    let r = mul(
        &rotation([0.0, 0.0, 1.0], yaw),
        &mul(
            &rotation([0.0, 1.0, 0.0], pitch),
            &rotation([1.0, 0.0, 0.0], roll),
        ),
    );
    mul(&translation(o.xyz.clone().map(|n| n.value)), &r)
}

/// The frame of each joint's child link in the base link's frame, in the chain's order, at
/// the moving joints' values `q` (a fixed joint takes none).
pub fn frames(chain: &Chain<'_>, q: &[f64]) -> Vec<Mat4> {
    let mut at = identity();
    let mut values = q.iter();
    chain
        .joints
        .iter()
        .map(|j| {
            let axis = j.axis.clone().map(|n| n.value);
            let length = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
            let u = axis.map(|x| x / length);
            let motion = match j.kind {
                JointType::Fixed => identity(),
                JointType::Revolute | JointType::Continuous => {
                    rotation(u, values.next().copied().unwrap_or(0.0))
                }
                JointType::Prismatic => {
                    let s = values.next().copied().unwrap_or(0.0);
                    translation(u.map(|x| x * s))
                }
            };
            at = mul(&mul(&at, &origin(&j.origin)), &motion);
            at
        })
        .collect()
}

/// A spatial vector in the base link's axes about its origin: a motion [ω; v] (v the
/// velocity of the body's point at the origin) or a force [n; f] (n the moment about it).
type Spatial = [V3; 2];

fn spatial_add(a: Spatial, b: Spatial) -> Spatial {
    [add(a[0], b[0]), add(a[1], b[1])]
}

fn spatial_scale(k: f64, a: Spatial) -> Spatial {
    [scale(k, a[0]), scale(k, a[1])]
}

/// The motion cross product a ×m b.
fn cross_motion(a: Spatial, b: Spatial) -> Spatial {
    [cross(a[0], b[0]), add(cross(a[0], b[1]), cross(a[1], b[0]))]
}

/// The force cross product a ×f b.
fn cross_force(a: Spatial, b: Spatial) -> Spatial {
    [add(cross(a[0], b[0]), cross(a[1], b[1])), cross(a[0], b[1])]
}

/// The power of a force on a motion.
fn power(motion: Spatial, force: Spatial) -> f64 {
    dot(motion[0], force[0]) + dot(motion[1], force[1])
}

/// A rigid body's (or a composite's) inertia about the base origin: its mass, first moment
/// m·c and rotational inertia about the origin, each additive.
#[derive(Clone, Copy, Debug, Default)]
struct Inertia {
    mass: f64,
    moment: V3,
    about_origin: M3,
}

impl Inertia {
    /// A body of `mass` with its centre at `com` and `tensor` about it, all in base axes.
    fn body(mass: f64, com: V3, tensor: &M3) -> Inertia {
        let cc = dot(com, com);
        let about_origin = std::array::from_fn(|a| {
            std::array::from_fn(|b| {
                let e = if a == b { cc } else { 0.0 };
                tensor[a][b] + mass * (e - com[a] * com[b])
            })
        });
        Inertia {
            mass,
            moment: scale(mass, com),
            about_origin,
        }
    }

    fn add(&mut self, other: &Inertia) {
        self.mass += other.mass;
        self.moment = add(self.moment, other.moment);
        for a in 0..3 {
            for b in 0..3 {
                self.about_origin[a][b] += other.about_origin[a][b];
            }
        }
    }

    /// The momentum of this body moving by `v`: [J ω + h × v; m v − h × ω].
    fn apply(&self, v: Spatial) -> Spatial {
        let [w, lin] = v;
        [
            add(mat_vec(&self.about_origin, w), cross(self.moment, lin)),
            add(scale(self.mass, lin), scale(-1.0, cross(self.moment, w))),
        ]
    }
}

/// The chain at a configuration: each moving joint's motion subspace, and what moves with
/// it (its child link and every link fixed to that, beside the chain too; links moved by a
/// joint off the chain are left out, as the import leaves them).
fn bodies(chain: &Chain<'_>, q: &[f64]) -> (Vec<Spatial>, Vec<Inertia>) {
    let robot = chain.robot;
    let moving: HashMap<&str, usize> = chain
        .moving()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let n = moving.len();
    let mut axes = vec![[[0.0; 3]; 2]; n];
    let mut inertias = vec![Inertia::default(); n + 1];
    let mut stack: Vec<(&str, Mat4, usize)> = vec![(chain.base, identity(), 0)];
    while let Some((name, at, body)) = stack.pop() {
        if let Some(inertial) = robot.link(name).and_then(|l| l.inertial.as_ref()) {
            let frame = mul(&at, &origin(&inertial.origin));
            let [xx, yy, zz, xy, xz, yz] = inertial.inertia.clone().map(|n| n.value);
            let tensor = rotate(&block(&frame), &[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]);
            inertias[body].add(&Inertia::body(
                inertial.mass.value,
                origin_of(&frame),
                &tensor,
            ));
        }
        for j in robot.child_joints(name) {
            let placed = mul(&at, &origin(&j.origin));
            if j.kind == JointType::Fixed {
                stack.push((&j.child, placed, body));
                continue;
            }
            // A moving joint beside the chain: what it moves is not carried.
            let Some(&i) = moving.get(j.name.as_str()) else {
                continue;
            };
            let axis = j.axis.clone().map(|n| n.value);
            let unit = scale(1.0 / dot(axis, axis).sqrt(), axis);
            let u = mat_vec(&block(&placed), unit);
            let (motion, s) = match j.kind {
                JointType::Prismatic => (translation(scale(q[i], unit)), [[0.0; 3], u]),
                _ => (rotation(unit, q[i]), [u, cross(origin_of(&placed), u)]),
            };
            axes[i] = s;
            stack.push((&j.child, mul(&placed, &motion), i + 1));
        }
    }
    inertias.remove(0);
    (axes, inertias)
}

/// The equations of motion of a URDF chain at one state, by its own frames and inertias.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamics {
    /// M(q), by the composite-rigid-body algorithm, rows by moving joint.
    pub mass: Vec<Vec<f64>>,
    /// G(q): Newton–Euler at rest.
    pub gravity: Vec<f64>,
    /// C(q, q̇) q̇: Newton–Euler without gravity or acceleration.
    pub velocity_terms: Vec<f64>,
    /// τ(q, q̇, q̈).
    pub torque: Vec<f64>,
}

/// Newton–Euler over the bodies: τ for the rates `qd`, accelerations `qdd` and gravity `g`
/// (in the base link's axes), with the base's acceleration −g standing for gravity.
fn newton_euler(axes: &[Spatial], bodies: &[Inertia], qd: &[f64], qdd: &[f64], g: V3) -> Vec<f64> {
    let mut v: Spatial = [[0.0; 3]; 2];
    let mut a: Spatial = [[0.0; 3], scale(-1.0, g)];
    let forces: Vec<Spatial> = axes
        .iter()
        .zip(bodies)
        .enumerate()
        .map(|(i, (s, body))| {
            let moved = spatial_scale(qd[i], *s);
            v = spatial_add(v, moved);
            a = spatial_add(
                spatial_add(a, spatial_scale(qdd[i], *s)),
                cross_motion(v, moved),
            );
            spatial_add(body.apply(a), cross_force(v, body.apply(v)))
        })
        .collect();
    let mut carried: Spatial = [[0.0; 3]; 2];
    let mut tau = vec![0.0; axes.len()];
    for i in (0..axes.len()).rev() {
        carried = spatial_add(carried, forces[i]);
        tau[i] = power(axes[i], carried);
    }
    tau
}

/// The chain's M, G, C q̇ and τ at `q`, `qd`, `qdd`, with gravity `g` in the base link's
/// axes, from the URDF's frames and inertias alone.
pub fn dynamics(chain: &Chain<'_>, q: &[f64], qd: &[f64], qdd: &[f64], g: V3) -> Dynamics {
    let (axes, inertias) = bodies(chain, q);
    let n = axes.len();
    // The composite inertia of body i and every body after it.
    let mut composite = inertias.clone();
    for i in (0..n.saturating_sub(1)).rev() {
        let after = composite[i + 1];
        composite[i].add(&after);
    }
    let mut mass = vec![vec![0.0; n]; n];
    for j in 0..n {
        let force = composite[j].apply(axes[j]);
        for i in 0..=j {
            mass[i][j] = power(axes[i], force);
            mass[j][i] = mass[i][j];
        }
    }
    let zero = vec![0.0; n];
    // τ pays each joint's <dynamics>: damping q̇ + friction sgn(q̇), sgn(0) = 0, in the
    // URDF's own joint variable.
    let mut torque = newton_euler(&axes, &inertias, qd, qdd, g);
    for ((t, joint), &rate) in torque.iter_mut().zip(chain.moving()).zip(qd) {
        let value = |n: &Option<crate::urdf::Number>| n.as_ref().map_or(0.0, |n| n.value);
        let sign = if rate > 0.0 {
            1.0
        } else if rate < 0.0 {
            -1.0
        } else {
            0.0
        };
        *t += value(&joint.friction.damping) * rate + value(&joint.friction.friction) * sign;
    }
    Dynamics {
        mass,
        gravity: newton_euler(&axes, &inertias, &zero, &zero, g),
        velocity_terms: newton_euler(&axes, &inertias, qd, &zero, [0.0; 3]),
        torque,
    }
}
