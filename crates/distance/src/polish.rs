//! Newton polishing of a native answer once its active set has settled.
//!
//! The GJK-like iteration refines a sliding contact's force direction one generator at a time,
//! so with several contacts sliding its error only halves per iteration, and near the cone's
//! boundary nearly parallel generators of one contact make its small least-squares problems
//! ill-conditioned. Once the set of active contacts is known, the nearest point solves a smooth
//! problem instead: a sliding contact's force is `α (n + μ (cos θ t1 + sin θ t2))` with two
//! unknowns `(α, θ)`, a sticking contact's force is any 3-vector. Newton's method on
//! `½‖q − Σ G_i f_i‖²` over these few unknowns converges quadratically. The result is kept only
//! if it is valid (every `α > 0`, sticking forces inside their cones) and passes the polar test
//! to the solver's tolerance, so polishing can speed an answer up but never make it wrong.

use nalgebra::{SMatrix, SVector, Vector3, Vector6};
use wrenchwalk_cone::{ContactFrame, WrenchCone};

use crate::nnls::ActiveSet;

/// Most unknowns polished (six sliding contacts, or four sticking ones, in 6-D).
const MAX_UNKNOWNS: usize = 12;
/// Newton steps at most (it converges quadratically, in three to five from a settled set).
const NEWTON_STEPS: usize = 8;
/// A contact whose force is within this fraction of its cone's surface is treated as sliding.
const SLIDING: f64 = 1e-2;

type Mat = SMatrix<f64, MAX_UNKNOWNS, MAX_UNKNOWNS>;
type Vec12 = SVector<f64, MAX_UNKNOWNS>;

#[derive(Debug, Clone, Copy)]
enum Block {
    /// `(α, θ)` at `offset`, `offset + 1`.
    Sliding { contact: usize, offset: usize },
    /// `(fx, fy, fz)` at `offset..offset + 3`.
    Sticking { contact: usize, offset: usize },
}

/// A polished answer: per active contact its force (in the unit-scaled problem), and the
/// residual `q − v`.
pub(crate) struct Polished {
    pub len: usize,
    pub contact: [usize; MAX_UNKNOWNS],
    pub force: [Vector3<f64>; MAX_UNKNOWNS],
    pub residual: Vector6<f64>,
}

fn sliding_force(fr: &ContactFrame, alpha: f64, theta: f64) -> Vector3<f64> {
    alpha * fr.generator_at(theta)
}

/// Tries to polish the active set's answer for the unit query `q`. `None` when the structure
/// does not fit (too many unknowns), Newton fails, or the result is invalid.
pub(crate) fn polish(cone: &WrenchCone, set: &ActiveSet, q: &Vector6<f64>) -> Option<Polished> {
    // Group the active columns by contact, in order of first appearance.
    let mut contacts = [0usize; MAX_UNKNOWNS];
    let mut forces = [Vector3::zeros(); MAX_UNKNOWNS];
    let mut columns = [0usize; MAX_UNKNOWNS];
    let mut count = 0;
    for j in 0..set.len {
        let c = set.contact[j];
        let f = set.weight[j] * set.force[j];
        match contacts[..count].iter().position(|&k| k == c) {
            Some(k) => {
                forces[k] += f;
                columns[k] += 1;
            }
            None => {
                contacts[count] = c;
                forces[count] = f;
                columns[count] = 1;
                count += 1;
            }
        }
    }
    let mut blocks = [Block::Sliding {
        contact: 0,
        offset: 0,
    }; MAX_UNKNOWNS];
    let mut x = Vec12::zeros();
    let mut n = 0;
    for k in 0..count {
        let fr = &cone.frames()[contacts[k]];
        let f = forces[k];
        let a = fr.n.dot(&f);
        let (s1, s2) = (f.dot(&fr.t1), f.dot(&fr.t2));
        let b = (s1 * s1 + s2 * s2).sqrt();
        // One or two boundary generators make a force on the cone's surface or on a chord near
        // it: sliding. Only three or more can hold a force well inside: sticking.
        if columns[k] <= 2 || b >= fr.reach * a * (1.0 - SLIDING) {
            if n + 2 > MAX_UNKNOWNS {
                return None;
            }
            blocks[k] = Block::Sliding {
                contact: contacts[k],
                offset: n,
            };
            x[n] = a;
            x[n + 1] = s2.atan2(s1);
            n += 2;
        } else {
            if n + 3 > MAX_UNKNOWNS {
                return None;
            }
            blocks[k] = Block::Sticking {
                contact: contacts[k],
                offset: n,
            };
            x[n] = f.x;
            x[n + 1] = f.y;
            x[n + 2] = f.z;
            n += 3;
        }
    }
    let blocks = &blocks[..count];
    let residual = |x: &Vec12| -> Vector6<f64> {
        let mut v = Vector6::zeros();
        for blk in blocks {
            let (fr, f) = force_of(cone, blk, x);
            v += fr.wrench_of(&f);
        }
        q - v
    };
    let mut r = residual(&x);
    let mut damping = 0.0;
    for _ in 0..NEWTON_STEPS {
        // Jacobian of v (6 × n), Hessian of ½‖r‖² (n × n) and gradient.
        let mut jac = SMatrix::<f64, 6, MAX_UNKNOWNS>::zeros();
        let mut curvature = Mat::zeros();
        for blk in blocks {
            match *blk {
                Block::Sliding { contact, offset } => {
                    let fr = &cone.frames()[contact];
                    let (alpha, theta) = (x[offset], x[offset + 1]);
                    let (s, c) = theta.sin_cos();
                    let tangent = c * fr.t1 + s * fr.t2;
                    let dtangent = -s * fr.t1 + c * fr.t2;
                    let g = fr.wrench_of(&(fr.n + fr.reach * tangent));
                    let dg = fr.wrench_of(&(fr.reach * dtangent));
                    jac.set_column(offset, &g);
                    jac.set_column(offset + 1, &(alpha * dg));
                    // −Σ r_k ∂²v_k: v's second derivatives are ∂α∂θ = dg, ∂θ² = −α reach G t.
                    let cross = -r.dot(&dg);
                    curvature[(offset, offset + 1)] = cross;
                    curvature[(offset + 1, offset)] = cross;
                    curvature[(offset + 1, offset + 1)] =
                        alpha * r.dot(&fr.wrench_of(&(fr.reach * tangent)));
                }
                Block::Sticking { contact, offset } => {
                    let fr = &cone.frames()[contact];
                    for axis in 0..3 {
                        let mut e = Vector3::zeros();
                        e[axis] = 1.0;
                        jac.set_column(offset + axis, &fr.wrench_of(&e));
                    }
                }
            }
        }
        let gradient: Vec12 = -(jac.transpose() * r);
        let mut hessian: Mat = jac.transpose() * jac + curvature;
        let scale = (0..n)
            .map(|i| hessian[(i, i)].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for i in 0..MAX_UNKNOWNS {
            if i < n {
                hessian[(i, i)] += damping * scale;
            } else {
                hessian[(i, i)] = 1.0;
            }
        }
        let Some(chol) = hessian.cholesky() else {
            damping = if damping == 0.0 {
                1e-10
            } else {
                damping * 100.0
            };
            if damping > 1.0 {
                return None;
            }
            continue;
        };
        if gradient.norm() <= 1e-15 {
            break;
        }
        let step = chol.solve(&(-gradient));
        let trial = x + step;
        let r_trial = residual(&trial);
        if r_trial.norm_squared() <= r.norm_squared() * (1.0 + 1e-12) {
            x = trial;
            r = r_trial;
            damping *= 0.1;
            // Quadratic convergence: after a step this small the next is round-off.
            if step.norm() <= 1e-9 * (1.0 + x.norm()) {
                break;
            }
        } else {
            damping = if damping == 0.0 {
                1e-10
            } else {
                damping * 100.0
            };
            if damping > 1.0 {
                break;
            }
        }
    }
    // Validity: positive normal force on sliding contacts, sticking forces in their cones.
    let mut out = Polished {
        len: count,
        contact: [0; MAX_UNKNOWNS],
        force: [Vector3::zeros(); MAX_UNKNOWNS],
        residual: r,
    };
    for (k, blk) in blocks.iter().enumerate() {
        let (fr, f) = force_of(cone, blk, &x);
        match *blk {
            Block::Sliding { offset, .. } if !(x[offset] > 0.0) => return None,
            Block::Sticking { .. } => {
                let a = fr.n.dot(&f);
                if !((f - a * fr.n).norm() <= fr.reach * a) {
                    return None;
                }
            }
            _ => {}
        }
        out.contact[k] = match *blk {
            Block::Sliding { contact, .. } | Block::Sticking { contact, .. } => contact,
        };
        out.force[k] = f;
    }
    Some(out)
}

fn force_of<'a>(cone: &'a WrenchCone, blk: &Block, x: &Vec12) -> (&'a ContactFrame, Vector3<f64>) {
    match *blk {
        Block::Sliding { contact, offset } => {
            let fr = &cone.frames()[contact];
            (fr, sliding_force(fr, x[offset], x[offset + 1]))
        }
        Block::Sticking { contact, offset } => (
            &cone.frames()[contact],
            Vector3::new(x[offset], x[offset + 1], x[offset + 2]),
        ),
    }
}
