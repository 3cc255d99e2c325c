//! Operation counts: the paper's Tables 1 and 2, counts measured in dhomega's own
//! implementation of each route, and the per-link cost of the nested form of a mechanism.

use crate::algebra::AlgebraError;
use crate::mechanism::{Mechanism, Slot};

/// Additions, multiplications and divisions (subtractions count as additions).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Count {
    pub add: u64,
    pub mul: u64,
    pub div: u64,
}

/// The three routes' counts for one link number i.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RouteCounts {
    pub i: u64,
    pub classic: Count,
    pub dep13: Count,
    pub dep20: Count,
}

/// Table 1 of the paper: the operations to obtain ω_ii of link i by each route.
pub fn paper_table1(i: u64) -> RouteCounts {
    assert!(i >= 1, "links are numbered from 1");
    // (1)+(2): 9 + 6 Σ_{k=2}^{i} (9k − 10) additions, 9 + 9 Σ_{k=2}^{i} (6k − 7) multiplications.
    let sum = |a: u64, b: u64| (2..=i).map(|k| a * k - b).sum::<u64>();
    RouteCounts {
        i,
        classic: Count {
            add: 9 + 6 * sum(9, 10),
            mul: 9 + 9 * sum(6, 7),
            div: 0,
        },
        dep13: Count {
            add: 9 * i * (3 * i - 1) / 2,
            mul: 9 * i * (3 * i - 1) / 2,
            div: 0,
        },
        dep20: Count {
            add: 3 * (4 * i - 1),
            mul: 9 * i,
            div: 0,
        },
    }
}

/// A number in a counted computation: `None` is a structural zero, which costs nothing.
type S = Option<f64>;
type M3 = [[S; 3]; 3];
type V3 = [S; 3];

#[derive(Default)]
struct Counter(Count);

impl Counter {
    fn add(&mut self, a: S, b: S) -> S {
        match (a, b) {
            (None, x) | (x, None) => x,
            (Some(x), Some(y)) => {
                self.0.add += 1;
                Some(x + y)
            }
        }
    }

    fn sub(&mut self, a: S, b: S) -> S {
        let neg = b.map(|y| -y);
        self.add(a, neg)
    }

    fn mul(&mut self, a: S, b: S) -> S {
        match (a, b) {
            (Some(x), Some(y)) => {
                self.0.mul += 1;
                Some(x * y)
            }
            _ => None,
        }
    }

    fn dot(&mut self, terms: [(S, S); 3]) -> S {
        let mut acc = None;
        for (a, b) in terms {
            let p = self.mul(a, b);
            acc = self.add(acc, p);
        }
        acc
    }

    fn mat_mul(&mut self, a: &M3, b: &M3) -> M3 {
        std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                self.dot([(a[r][0], b[0][c]), (a[r][1], b[1][c]), (a[r][2], b[2][c])])
            })
        })
    }

    fn row_times(&mut self, v: &V3, m: &M3) -> V3 {
        std::array::from_fn(|c| self.dot([(v[0], m[0][c]), (v[1], m[1][c]), (v[2], m[2][c])]))
    }

    fn mat_vec(&mut self, m: &M3, v: &V3) -> V3 {
        std::array::from_fn(|r| self.dot([(m[r][0], v[0]), (m[r][1], v[1]), (m[r][2], v[2])]))
    }

    fn vec_add(&mut self, a: &V3, b: &V3) -> V3 {
        std::array::from_fn(|k| self.add(a[k], b[k]))
    }
}

/// Dense rotation blocks Rz·Rx·Rz at fixed pseudo-random angles: general 3×3 blocks
/// whose routes must agree numerically, so the counted code is known to compute ω.
pub fn general_blocks(n: usize) -> Vec<[[f64; 3]; 3]> {
    (0..n)
        .map(|k| {
            let (a, b, c) = (
                0.7 + 0.3 * k as f64,
                -0.4 + 0.9 * k as f64,
                1.1 - 0.2 * k as f64,
            );
            let rz = |t: f64| {
                [
                    [t.cos(), -t.sin(), 0.0],
                    [t.sin(), t.cos(), 0.0],
                    [0.0, 0.0, 1.0],
                ]
            };
            let rx = |t: f64| {
                [
                    [1.0, 0.0, 0.0],
                    [0.0, t.cos(), -t.sin()],
                    [0.0, t.sin(), t.cos()],
                ]
            };
            let m = |p: [[f64; 3]; 3], q: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
                std::array::from_fn(|r| {
                    std::array::from_fn(|c| (0..3).map(|k| p[r][k] * q[k][c]).sum())
                })
            };
            m(m(rz(a), rx(b)), rz(c))
        })
        .collect()
}

fn dense(b: &[[f64; 3]; 3]) -> M3 {
    b.map(|row| row.map(Some))
}

fn rate(k: usize) -> V3 {
    [None, None, Some(0.5 + 0.25 * k as f64)]
}

/// ω_ii by dependence (20), counted: per link a vector addition and a row-vector product.
pub fn measured_20(blocks: &[[[f64; 3]; 3]]) -> (V3, Count) {
    let mut c = Counter::default();
    let mut omega: V3 = [None; 3];
    for (k, b) in blocks.iter().enumerate() {
        let v = c.vec_add(&omega, &rate(k + 1));
        omega = c.row_times(&v, &dense(b));
    }
    (omega, c.0)
}

/// ω_ii by dependence (13), counted: each T_{k,i} formed from its own blocks, as the paper does.
pub fn measured_13(blocks: &[[[f64; 3]; 3]]) -> (V3, Count) {
    let mut c = Counter::default();
    let i = blocks.len();
    let mut omega: V3 = [None; 3];
    for k in 1..=i {
        let mut t = dense(&blocks[k - 1]);
        for b in &blocks[k..i] {
            t = c.mat_mul(&t, &dense(b));
        }
        let term = c.row_times(&rate(k), &t);
        omega = c.vec_add(&omega, &term);
    }
    (omega, c.0)
}

/// ω_ii by dependences (1) and (2), counted: the running product T_{1,k}, base-frame ω_i,
/// then T_{1,i}^{-1} ω_i with the inverse as adjugate over determinant (one reciprocal).
pub fn measured_classic(blocks: &[[[f64; 3]; 3]]) -> (V3, Count) {
    let mut c = Counter::default();
    let mut t: Option<M3> = None;
    let mut omega: V3 = [None; 3];
    for (k, b) in blocks.iter().enumerate() {
        let axis = match &t {
            None => rate(k + 1),
            Some(t) => c.mat_vec(t, &rate(k + 1)),
        };
        omega = c.vec_add(&omega, &axis);
        t = Some(match t {
            None => dense(b),
            Some(t) => c.mat_mul(&t, &dense(b)),
        });
    }
    let Some(t) = t else {
        return ([None; 3], c.0);
    };
    let mut adj: M3 = [[None; 3]; 3];
    for (i, row) in adj.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let (r1, r2, c1, c2) = ((j + 1) % 3, (j + 2) % 3, (i + 1) % 3, (i + 2) % 3);
            let p = c.mul(t[r1][c1], t[r2][c2]);
            let q = c.mul(t[r1][c2], t[r2][c1]);
            *entry = c.sub(p, q);
        }
    }
    let det = c.dot([
        (t[0][0], adj[0][0]),
        (t[0][1], adj[1][0]),
        (t[0][2], adj[2][0]),
    ]);
    c.0.div += 1;
    let inv_det = det.map(|d| 1.0 / d);
    let local = c.mat_vec(&adj, &omega);
    let omega = local.map(|x| c.mul(x, inv_det));
    (omega, c.0)
}

/// All three measured routes for link i.
pub fn measured(i: usize) -> RouteCounts {
    let blocks = general_blocks(i);
    RouteCounts {
        i: i as u64,
        classic: measured_classic(&blocks).1,
        dep13: measured_13(&blocks).1,
        dep20: measured_20(&blocks).1,
    }
}

/// One link of the general recursive Newton–Euler algorithm: a dense rotation R_i (frame
/// i − 1 to frame i, columns the new axes), the step P_i to O_i in frame i − 1, the centre of
/// mass and the dense inertia about it in frame i, and the joint axis z_i (Craig's form, which
/// every textbook statement of the algorithm takes).
#[derive(Clone, Debug, PartialEq)]
pub struct DenseLink {
    pub rotation: [[f64; 3]; 3],
    pub step: [f64; 3],
    pub com: [f64; 3],
    pub mass: f64,
    pub inertia: [[f64; 3]; 3],
    pub prismatic: bool,
}

/// Pseudo-random dense links (the blocks of [`general_blocks`]), for counting.
pub fn general_links(prismatic: &[bool]) -> Vec<DenseLink> {
    let blocks = general_blocks(prismatic.len());
    blocks
        .into_iter()
        .zip(prismatic)
        .enumerate()
        .map(|(k, (rotation, &prismatic))| {
            let x = 0.3 + 0.1 * k as f64;
            DenseLink {
                rotation,
                step: [x, -0.2 * x, 0.7 - x],
                com: [0.1, x, -0.3],
                mass: 1.0 + x,
                inertia: [[0.5, 0.01, 0.02], [0.01, 0.6, 0.03], [0.02, 0.03, 0.4]],
                prismatic,
            }
        })
        .collect()
}

impl Counter {
    fn cross(&mut self, a: &V3, b: &V3) -> V3 {
        std::array::from_fn(|k| {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let p = self.mul(a[i], b[j]);
            let q = self.mul(a[j], b[i]);
            self.sub(p, q)
        })
    }

    fn scale(&mut self, k: S, v: &V3) -> V3 {
        v.map(|x| self.mul(k, x))
    }

    fn transpose_times(&mut self, m: &M3, v: &V3) -> V3 {
        self.row_times(v, m)
    }
}

/// τ by the general recursive Newton–Euler algorithm on dense 3×3 rotations, 3-vectors and
/// inertia tensors (Craig's equations 6.45–6.53: the centre-of-mass form), counted with
/// the arithmetic of Table 2: only the joint axis [0 0 1] and the base's ω_0 = ω̇_0 = 0 are
/// structural. Returns τ and each link's count, outward and inward passes together.
pub fn dense_rnea(
    links: &[DenseLink],
    qd: &[f64],
    qdd: &[f64],
    gravity: [f64; 3],
) -> (Vec<f64>, Vec<Count>) {
    let n = links.len();
    let mut counts = vec![Count::default(); n];
    let mut c = Counter::default();
    let mut w: V3 = [None; 3];
    let mut wd: V3 = [None; 3];
    let mut a: V3 = gravity.map(|g| Some(-g));
    let mut wrenches: Vec<(V3, V3)> = Vec::with_capacity(n);
    for (i, l) in links.iter().enumerate() {
        let before = c.0;
        let r = dense(&l.rotation);
        let p: V3 = l.step.map(Some);
        let z_rate: V3 = [None, None, Some(qd[i])];
        let z_accel: V3 = [None, None, Some(qdd[i])];
        // v̇_i = Rᵀ (ω̇_{i−1} × P + ω_{i−1} × (ω_{i−1} × P) + v̇_{i−1}).
        let wp = c.cross(&w, &p);
        let wwp = c.cross(&w, &wp);
        let wdp = c.cross(&wd, &p);
        let sum = c.vec_add(&wdp, &wwp);
        let sum = c.vec_add(&sum, &a);
        let mut a_new = c.transpose_times(&r, &sum);
        let w_rot = c.transpose_times(&r, &w);
        let wd_rot = c.transpose_times(&r, &wd);
        if l.prismatic {
            w = w_rot;
            wd = wd_rot;
            // + 2 ω_i × ḋ z + d̈ z.
            let two = c.scale(Some(2.0), &z_rate);
            let cor = c.cross(&w, &two);
            a_new = c.vec_add(&a_new, &cor);
            a_new = c.vec_add(&a_new, &z_accel);
        } else {
            w = c.vec_add(&w_rot, &z_rate);
            let spin = c.cross(&w_rot, &z_rate);
            let t = c.vec_add(&wd_rot, &spin);
            wd = c.vec_add(&t, &z_accel);
        }
        a = a_new;
        // The centre of mass, F = m v̇_c, N = I ω̇ + ω × I ω.
        let pc: V3 = l.com.map(Some);
        let wpc = c.cross(&w, &pc);
        let wwpc = c.cross(&w, &wpc);
        let wdpc = c.cross(&wd, &pc);
        let ac = c.vec_add(&wdpc, &wwpc);
        let ac = c.vec_add(&ac, &a);
        let force = c.scale(Some(l.mass), &ac);
        let inertia = dense(&l.inertia);
        let iwd = c.mat_vec(&inertia, &wd);
        let iw = c.mat_vec(&inertia, &w);
        let wiw = c.cross(&w, &iw);
        let moment = c.vec_add(&iwd, &wiw);
        wrenches.push((force, moment));
        counts[i] = diff(c.0, before);
    }
    let mut f: V3 = [None; 3];
    let mut nm: V3 = [None; 3];
    let mut tau = vec![0.0; n];
    for i in (0..n).rev() {
        let before = c.0;
        let (force, moment) = &wrenches[i];
        let (fr, nr, p_next) = match links.get(i + 1) {
            Some(next) => {
                let r = dense(&next.rotation);
                (c.mat_vec(&r, &f), c.mat_vec(&r, &nm), next.step.map(Some))
            }
            None => ([None; 3], [None; 3], [None; 3]),
        };
        // f_i = R f_{i+1} + F_i; n_i = N_i + R n_{i+1} + P_c × F_i + P_{i+1} × R f_{i+1}.
        let f_new = c.vec_add(&fr, force);
        let pc: V3 = links[i].com.map(Some);
        let t = c.vec_add(moment, &nr);
        let pcf = c.cross(&pc, force);
        let t = c.vec_add(&t, &pcf);
        let pf = c.cross(&p_next, &fr);
        nm = c.vec_add(&t, &pf);
        f = f_new;
        tau[i] = if links[i].prismatic { f[2] } else { nm[2] }.unwrap_or(0.0);
        let d = diff(c.0, before);
        counts[i].add += d.add;
        counts[i].mul += d.mul;
    }
    (tau, counts)
}

fn diff(after: Count, before: Count) -> Count {
    Count {
        add: after.add - before.add,
        mul: after.mul - before.mul,
        div: after.div - before.div,
    }
}

/// What `ops --dynamics` reports: each function's cost link by link in the nested form, and
/// the general algorithm's on dense data for the same joints.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DynamicsCounts {
    pub inverse_dynamics: Vec<Count>,
    /// inverse_dynamics' lines fixed for a robot (the grouped inertial parameters from
    /// symbolic ones, say), which the generated `parameters` computes once: not in the
    /// per-link counts.
    pub setup: Count,
    pub dense: Vec<Count>,
    pub mass_matrix: Count,
    pub gravity: Count,
    pub coriolis: Count,
    pub sin_cos: u64,
}

/// Counts the nested programs of `mech`.
pub fn dynamics_counts(
    mech: &Mechanism,
    max_terms: usize,
) -> Result<DynamicsCounts, crate::derive::DeriveError> {
    let n = mech.len();
    let programs = crate::derive::rnea::programs(mech, max_terms)?;
    let count = |c: crate::derive::rnea::Cost| Count {
        add: c.add,
        mul: c.mul,
        div: 0,
    };
    let prismatic: Vec<bool> = (1..=n)
        .map(|j| mech.link(j).joint == crate::mechanism::JointKind::Prismatic)
        .collect();
    let links = general_links(&prismatic);
    let ones = vec![1.0; n];
    let (_, dense) = dense_rnea(&links, &ones, &ones, [0.1, 0.2, -9.81]);
    Ok(DynamicsCounts {
        inverse_dynamics: programs
            .inverse_dynamics
            .costs(n)
            .into_iter()
            .map(count)
            .collect(),
        setup: count(programs.inverse_dynamics.setup_cost()),
        dense,
        mass_matrix: count(programs.mass_matrix.cost(n)),
        gravity: count(programs.gravity.cost(n)),
        coriolis: count(programs.coriolis.cost(n)),
        sin_cos: trig_calls(mech),
    })
}

/// The cost of each link in the nested form that dhomega emits (`derive --form nested`,
/// `codegen --form nested`): counted on the emitted program itself.
pub fn nested_counts(mech: &Mechanism) -> Result<Vec<Count>, AlgebraError> {
    let program = crate::derive::nested(mech, mech.len())?;
    Ok(crate::derive::counts(&program, mech.len())
        .into_iter()
        .map(|(mul, add)| Count { add, mul, div: 0 })
        .collect())
}

/// The number of distinct sin/cos evaluations the nested form needs.
pub fn trig_calls(mech: &Mechanism) -> u64 {
    let mut calls = 0;
    let mut symbols = std::collections::BTreeSet::new();
    for row in 1..=mech.len() {
        for slot in [Slot::Theta(row), Slot::Alpha(row)] {
            match mech.angle_atom(slot) {
                Some(crate::algebra::Angle::Symbol(k)) if !symbols.insert(k) => {}
                Some(_) => calls += 2,
                None => {}
            }
        }
    }
    calls
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table2_figures_follow_from_the_table1_formulas() {
        let five = paper_table1(5);
        assert_eq!((five.classic.add, five.classic.mul), (525, 513));
        assert_eq!((five.dep13.add, five.dep13.mul), (315, 315));
        assert_eq!((five.dep20.add, five.dep20.mul), (57, 45));
        let ten = paper_table1(10);
        assert_eq!((ten.classic.add, ten.classic.mul), (2385, 2358));
        assert_eq!((ten.dep13.add, ten.dep13.mul), (1305, 1305));
        assert_eq!((ten.dep20.add, ten.dep20.mul), (117, 90));
        // The footnote: for i = 1 every route costs 9 and 9.
        let one = paper_table1(1);
        for c in [one.classic, one.dep13, one.dep20] {
            assert_eq!((c.add, c.mul), (9, 9));
        }
    }

    #[test]
    fn measured_routes_compute_the_same_omega() {
        for i in 1..=8 {
            let blocks = general_blocks(i);
            let (a, _) = measured_20(&blocks);
            let (b, _) = measured_13(&blocks);
            let (c, _) = measured_classic(&blocks);
            for k in 0..3 {
                let (a, b, c) = (
                    a[k].unwrap_or(0.0),
                    b[k].unwrap_or(0.0),
                    c[k].unwrap_or(0.0),
                );
                assert!(
                    (a - b).abs() < 1e-12 && (a - c).abs() < 1e-12,
                    "i = {i}: {a} {b} {c}"
                );
            }
        }
    }

    #[test]
    fn measured_counts_have_the_expected_closed_forms() {
        for i in 1..=12u64 {
            let m = measured(i as usize);
            // (20): 3 multiplications for link 1, then 9 multiplications and 7 additions a link.
            assert_eq!(
                m.dep20,
                Count {
                    add: 7 * (i - 1),
                    mul: 9 * i - 6,
                    div: 0
                }
            );
            // (13): (i−k) block products of 27·18 for each k, 3 multiplications a rate, 3(i−1) sums.
            let products = i * (i - 1) / 2;
            assert_eq!(
                m.dep13,
                Count {
                    add: 18 * products + 3 * (i - 1),
                    mul: 27 * products + 3 * i,
                    div: 0
                }
            );
        }
    }
}
