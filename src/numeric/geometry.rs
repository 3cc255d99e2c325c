//! 3-vectors, 3×3 blocks and rigid 4×4 transforms in doubles: what the floating-point
//! references and the URDF import share.

use super::Mat4;

pub type V3 = [f64; 3];
pub type M3 = [[f64; 3]; 3];

pub fn identity() -> Mat4 {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale(k: f64, a: V3) -> V3 {
    [k * a[0], k * a[1], k * a[2]]
}

pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

pub fn unit(a: V3) -> V3 {
    scale(1.0 / norm(a), a)
}

pub fn mat_vec(m: &M3, v: V3) -> V3 {
    std::array::from_fn(|i| dot(m[i], v))
}

/// The rotation block of a transform.
pub fn rotation(t: &Mat4) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| t[i][j]))
}

/// The translation of a transform.
pub fn origin_of(t: &Mat4) -> V3 {
    [t[0][3], t[1][3], t[2][3]]
}

/// The point `v` of a frame, in the frame `t` is given in.
pub fn apply_point(t: &Mat4, v: V3) -> V3 {
    std::array::from_fn(|i| t[i][0] * v[0] + t[i][1] * v[1] + t[i][2] * v[2] + t[i][3])
}

/// A pure translation.
pub fn translation(v: V3) -> Mat4 {
    let mut m = identity();
    for (k, x) in v.iter().enumerate() {
        m[k][3] = *x;
    }
    m
}

/// A tensor turned by R: R I Rᵀ.
pub fn rotate(r: &M3, i: &M3) -> M3 {
    std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            (0..3)
                .map(|k| (0..3).map(|l| r[a][k] * i[k][l] * r[b][l]).sum::<f64>())
                .sum()
        })
    })
}

/// The inverse of a rigid transform: [Rᵀ, −Rᵀ p].
pub fn rigid_inverse(t: &Mat4) -> Mat4 {
    let mut out = [[0.0; 4]; 4];
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = t[c][r];
        }
        out[r][3] = -(0..3).map(|k| t[k][r] * t[k][3]).sum::<f64>();
    }
    out[3][3] = 1.0;
    out
}
