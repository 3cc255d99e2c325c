//! The floating-point reference of a URDF chain, independent of DH: each link's frame by the
//! URDF's own rule, child = parent · origin · motion(axis, q), with 4×4 products.

use super::geometry::{identity, translation};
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
