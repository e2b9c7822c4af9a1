//! Closed-form IK for the common 6-DoF leg, by Paden–Kahan subproblems.
//!
//! With the free joints at zero and held joints at their given values, each free joint i is a
//! screw `(ω_i, r_i)` in the root frame and the sole sits at `M`; then
//! `sole(θ) = e1 e2 e3 e4 e5 e6 M` (product of exponentials). With `H` the point where the
//! hip axes (1–3) meet and `A` the point where the ankle axes (5, 6) meet, and
//! `g1 = target · M⁻¹`:
//! 1. knee: `|e4 A − H| = |g1 A − H|` (subproblem 3), at most two angles;
//! 2. ankle: `e5 e6 (g1⁻¹ H) = e4⁻¹ H` (subproblem 2), at most two pairs;
//! 3. hip: `e1 e2 e3 = g1 (e4 e5 e6)⁻¹`, a rotation about `H`, split into subproblem 2 for
//!    the first two axes (on a point of axis 3) and subproblem 1 for the third.
//!
//! All (up to eight) branches are checked by forward kinematics, fitted into the joint limits
//! (modulo 2π), and the one within limits nearest the seed configuration is kept, then
//! polished by a few Newton steps to remove rounding left by near-singular branches. A branch
//! whose knee is on the other side of straight than the seed's (hyper-extended where the seed
//! is bent, or bent where it is hyper-extended; bent for a straight seed) is kept only when no
//! branch on the seed's side is within limits.

use nalgebra::{DVector, Isometry3, Point3, Translation3, Vector3};

use super::knee::{Knee, Side};
use super::polish::{Problem, fit, polish};
use super::report::{IkMethod, IkReport};
use super::subproblems::{UpToTwo, rot, sp1, sp2, sp3};
use crate::chain::Chain;
use crate::error::{KinematicsError, NotClosedForm, Result};
use crate::model::{Limits, Robot};

/// The analytic solver for the common 6-DoF leg, for any leg: it uses the [`ClosedFormLeg`]
/// the leg prepared when it was built. Fails with [`KinematicsError::NotClosedForm`] on other
/// chains.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClosedForm;

/// The closed-form solver prepared for one leg: the screws of a 6-DoF chain with intersecting
/// hip and ankle axes, found once (by [`ClosedFormLeg::new`]) rather than on every solve.
/// Valid while the configuration's values that move the chain other than its free joints (held
/// joints, masters of mimic joints) are those it was prepared at; a solve with other values
/// prepares afresh.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedFormLeg {
    w: [Vector3<f64>; 6],
    r: [Vector3<f64>; 6],
    hip: Vector3<f64>,
    ankle: Vector3<f64>,
    m: Isometry3<f64>,
    /// Joint index, configuration index and limits of each free joint, chain order.
    joints: [usize; 6],
    dofs: [usize; 6],
    limits: [Option<Limits>; 6],
    /// The knee (free joint 3) and where the leg is straight, `None` when the knee axis meets
    /// the hip or ankle point.
    knee: Option<Knee>,
    /// `(configuration index, value)` of every held value it was prepared at.
    held: Vec<(usize, f64)>,
}

/// The closest points of two lines, or `None` for parallel lines.
fn closest_points(
    p1: &Vector3<f64>,
    d1: &Vector3<f64>,
    p2: &Vector3<f64>,
    d2: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let b = d1.dot(d2);
    let den = 1.0 - b * b;
    if den < 1e-12 {
        return None;
    }
    let w0 = p1 - p2;
    let (d, e) = (d1.dot(&w0), d2.dot(&w0));
    let s = (b * e - d) / den;
    let t = (e - b * d) / den;
    Some((p1 + d1 * s, p2 + d2 * t))
}

fn line_distance(p: &Vector3<f64>, d: &Vector3<f64>, x: &Vector3<f64>) -> f64 {
    let v = x - p;
    (v - d * d.dot(&v)).norm()
}

const MEET: f64 = 1e-9;

/// Rotation by `theta` about the line through `point` along `w`.
fn screw(w: &Vector3<f64>, point: &Vector3<f64>, theta: f64) -> Isometry3<f64> {
    let rq = rot(w, theta);
    Isometry3::from_parts(Translation3::from(point - rq * point), rq)
}

/// The unit axes and points of a chain's free joints at `q`, all rotational, and the sole.
type Screws = ([Vector3<f64>; 6], [Vector3<f64>; 6], Isometry3<f64>);

/// The screws of the six free joints with the free joints at zero and the other values of `q`.
fn screws(
    robot: &Robot,
    chain: &Chain,
    q: &DVector<f64>,
) -> std::result::Result<Screws, NotClosedForm> {
    if chain.free.len() != 6 {
        return Err(NotClosedForm::JointCount {
            count: chain.free.len(),
        });
    }
    let mut q_ref = q.clone();
    for &j in &chain.free {
        if let Some(d) = robot.joints[j].dof {
            q_ref[d] = 0.0;
        }
    }
    let state = chain.state(robot, &q_ref);
    let mut w = [Vector3::zeros(); 6];
    let mut r = [Vector3::zeros(); 6];
    for (k, (axis, point, rotational)) in state.axes.iter().enumerate() {
        if !rotational {
            return Err(NotClosedForm::Prismatic {
                joint: chain.free_name(robot, k),
            });
        }
        w[k] = axis.normalize();
        r[k] = *point;
    }
    Ok((w, r, state.sole))
}

/// The point where the axes of free joints `a` and `b` meet.
fn meeting_point(
    robot: &Robot,
    chain: &Chain,
    (w, r): (&[Vector3<f64>; 6], &[Vector3<f64>; 6]),
    (a, b): (usize, usize),
) -> std::result::Result<Vector3<f64>, NotClosedForm> {
    let names = || (chain.free_name(robot, a), chain.free_name(robot, b));
    let Some((p, q)) = closest_points(&r[a], &w[a], &r[b], &w[b]) else {
        let (first, second) = names();
        return Err(NotClosedForm::ParallelAxes { first, second });
    };
    if (p - q).norm() > MEET {
        let (first, second) = names();
        return Err(NotClosedForm::AxesApart {
            first,
            second,
            gap: (p - q).norm(),
        });
    }
    Ok((p + q) * 0.5)
}

impl ClosedFormLeg {
    /// Checks the structure of `chain` with the values of `q` (already checked) that move it
    /// other than its free joints, and finds its screws.
    pub(crate) fn prepare(
        robot: &Robot,
        chain: &Chain,
        q: &DVector<f64>,
    ) -> std::result::Result<Self, NotClosedForm> {
        let (w, r, m) = screws(robot, chain, q)?;
        let name = |k: usize| chain.free_name(robot, k);
        let hip = meeting_point(robot, chain, (&w, &r), (0, 1))?;
        if line_distance(&r[2], &w[2], &hip) > MEET {
            return Err(NotClosedForm::HipAxisMisses {
                joint: name(2),
                first: name(0),
                second: name(1),
            });
        }
        if w[1].cross(&w[2]).norm() < 1e-6 {
            return Err(NotClosedForm::ParallelAxes {
                first: name(1),
                second: name(2),
            });
        }
        let ankle = meeting_point(robot, chain, (&w, &r), (4, 5))?;
        if line_distance(&r[3], &w[3], &hip) < 1e-6 || line_distance(&r[3], &w[3], &ankle) < 1e-6 {
            return Err(NotClosedForm::KneeThroughHipOrAnkle { joint: name(3) });
        }
        let mut joints = [0; 6];
        let mut dofs = [0; 6];
        let mut limits = [None; 6];
        for (k, &j) in chain.free.iter().enumerate() {
            joints[k] = j;
            // Free joints have a degree of freedom (`Robot::leg` keeps only those).
            dofs[k] = robot.joints[j].dof.unwrap_or(usize::MAX);
            limits[k] = robot.joints[j].limits;
        }
        let knee = Knee::between(3, (&w[3], &r[3]), (&hip, &ankle), 0.0, limits[3]);
        Ok(Self {
            w,
            r,
            hip,
            ankle,
            m,
            joints,
            dofs,
            limits,
            knee,
            held: chain.held_dofs.iter().map(|&d| (d, q[d])).collect(),
        })
    }

    /// True when this was prepared for `chain` with the held values in `q` (already checked).
    pub(crate) fn prepared_for(&self, chain: &Chain, q: &DVector<f64>) -> bool {
        chain.free == self.joints && self.held.iter().all(|&(d, v)| q[d] == v)
    }

    /// Solves `problem` (for the chain this was prepared for) near the seed in `q`: every
    /// branch, the nearest within limits, polished.
    pub(crate) fn solve_problem(
        &self,
        problem: &Problem<'_>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        let seed: [f64; 6] = std::array::from_fn(|k| q[self.dofs[k]]);
        let g1 = problem.target * self.m.inverse();
        let goal = Goal {
            g1,
            g1_inv: g1.inverse(),
            seed,
        };
        let knees = self.knees(problem, &goal)?;
        // With pruning, branches leave as soon as an angle cannot be fitted into its limits:
        // the answer is the nearest branch within limits, so the others matter only for
        // saying why there is none.
        let pruned = self.branches(&goal, &knees, true);
        let mut choice = self.choose(problem, q, &seed, pruned.as_slice());
        let mut failure = pruned.failure;
        if !matches!(choice, Choice::Reached { .. }) {
            let all = self.branches(&goal, &knees, false);
            choice = self.choose(problem, q, &seed, all.as_slice());
            failure = all.failure;
        }
        match choice {
            Choice::Reached {
                residual,
                q: solution,
            } => Ok(finish(problem, q, residual, solution)),
            Choice::Violating { joint, value } => {
                let l = self.limits[joint].unwrap_or(Limits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                });
                Err(KinematicsError::JointLimit {
                    leg: problem.chain.name.clone(),
                    joint: problem.joint(joint),
                    value,
                    lower: l.lower,
                    upper: l.upper,
                })
            }
            Choice::Unreached => Err(KinematicsError::OutOfReach {
                leg: problem.chain.name.clone(),
                joint: problem.joint(failure.0),
                detail: failure.1.to_owned(),
            }),
        }
    }

    /// Step 1, the knee: every angle that puts the ankle at the target's hip distance.
    fn knees(&self, problem: &Problem<'_>, goal: &Goal) -> Result<UpToTwo<f64>> {
        let (w, r, h, a) = (&self.w, &self.r, &self.hip, &self.ankle);
        let delta = (goal.g1 * Point3::from(*a)).coords - h;
        sp3(&w[3], &(a - r[3]), &(h - r[3]), delta.norm()).map_err(|(lo, hi)| {
            KinematicsError::OutOfReach {
                leg: problem.chain.name.clone(),
                joint: problem.joint(3),
                detail: format!(
                    "hip-to-ankle distance {:.6} m is outside the reachable [{lo:.6}, {hi:.6}] m",
                    delta.norm()
                ),
            }
        })
    }

    /// True when `theta` for free joint `k` fits into its limits (modulo 2π).
    fn in_limits(&self, k: usize, theta: f64, seed: &[f64; 6]) -> bool {
        self.limits[k].is_none_or(|l| l.contains(fit(theta, seed[k], self.limits[k]), 1e-12))
    }

    /// Every branch: at most 2 knees × 2 ankles × 2 hips; with `prune`, only those whose
    /// angles all fit into the limits.
    fn branches(&self, goal: &Goal, knees: &UpToTwo<f64>, prune: bool) -> Branches {
        let seed = &goal.seed;
        let mut out = Branches {
            candidates: [[0.0; 6]; 8],
            count: 0,
            failure: (3, "no knee angle"),
        };
        for &t4 in knees.as_slice() {
            if prune && !self.in_limits(3, t4, seed) {
                continue;
            }
            let (e4, ankles) = self.ankles(goal, t4);
            if ankles.is_empty() {
                out.failure = (4, "no ankle angles point the shank at the hip");
            }
            for &(t5, t6) in ankles.as_slice() {
                if prune && !(self.in_limits(4, t5, seed) && self.in_limits(5, t6, seed)) {
                    continue;
                }
                let (g2, hips) = self.hips(goal, &e4, t5, t6);
                if hips.is_empty() {
                    out.failure = (0, "no hip angles reach the orientation");
                }
                for &(t1, t2) in hips.as_slice() {
                    if prune && !(self.in_limits(0, t1, seed) && self.in_limits(1, t2, seed)) {
                        continue;
                    }
                    let t3 = self.third_hip(&g2, t1, t2, seed);
                    out.candidates[out.count] = [t1, t2, t3, t4, t5, t6];
                    out.count += 1;
                }
            }
        }
        out
    }

    /// Step 2, the ankle for knee angle `t4`: the knee's motion and every ankle pair that
    /// points the shank at the hip.
    fn ankles(&self, goal: &Goal, t4: f64) -> (Isometry3<f64>, UpToTwo<(f64, f64)>) {
        let (w, r, h, a) = (&self.w, &self.r, &self.hip, &self.ankle);
        let e4 = screw(&w[3], &r[3], t4);
        let x = (goal.g1_inv * Point3::from(*h)).coords;
        let y = (e4.inverse() * Point3::from(*h)).coords;
        let ankles = sp2(
            &w[4],
            &w[5],
            &(x - a),
            &(y - a),
            (goal.seed[4], goal.seed[5]),
        );
        (e4, ankles)
    }

    /// Step 3, the first two hip angles: the rotation left for the hip, and every pair that
    /// turns a point of axis 3 where it must go.
    fn hips(
        &self,
        goal: &Goal,
        e4: &Isometry3<f64>,
        t5: f64,
        t6: f64,
    ) -> (Isometry3<f64>, UpToTwo<(f64, f64)>) {
        let (w, r, h) = (&self.w, &self.r, &self.hip);
        let e456 = e4 * screw(&w[4], &r[4], t5) * screw(&w[5], &r[5], t6);
        let g2 = goal.g1 * e456.inverse();
        let p = h + w[2];
        let v = (g2 * Point3::from(p)).coords - h;
        let hips = sp2(&w[0], &w[1], &w[2], &v, (goal.seed[0], goal.seed[1]));
        (g2, hips)
    }

    /// Step 3, the third hip angle: the one that turns a point off axis 3 where it must go.
    fn third_hip(&self, g2: &Isometry3<f64>, t1: f64, t2: f64, seed: &[f64; 6]) -> f64 {
        let (w, r, h) = (&self.w, &self.r, &self.hip);
        let n = w[2].cross(&w[0]);
        let n = if n.norm() > 1e-6 {
            n.normalize()
        } else {
            w[2].cross(&w[1]).normalize()
        };
        let e12 = screw(&w[0], &r[0], t1) * screw(&w[1], &r[1], t2);
        let target_pt = (e12.inverse() * g2 * Point3::from(h + n)).coords;
        sp1(&w[2], &n, &(target_pt - h)).unwrap_or(seed[2])
    }

    /// A branch fitted into the limits: its angles, squared distance from the seed, total
    /// and worst limit violation, and whether its knee is on the other side than `side`.
    fn fitted(&self, angles: &[f64; 6], seed: &[f64; 6], side: Option<Side>) -> Fitted {
        let mut f = Fitted {
            angles: [0.0; 6],
            dist: 0.0,
            violation: 0.0,
            worst: None,
            crosses: false,
        };
        for k in 0..6 {
            let v = fit(angles[k], seed[k], self.limits[k]);
            f.angles[k] = v;
            f.dist += (v - seed[k]).powi(2);
            if let Some(l) = self.limits[k] {
                let over = (l.lower - v).max(v - l.upper).max(0.0);
                if over > 1e-12 {
                    f.violation += over;
                    if f.worst.is_none_or(|(o, _, _)| over > o) {
                        f.worst = Some((over, k, v));
                    }
                }
            }
        }
        if let (Some(knee), Some(side)) = (self.knee, side) {
            f.crosses = knee.crosses(f.angles[3], side);
        }
        f
    }

    /// Fits the branches into the limits and verifies them by forward kinematics in order of
    /// preference (within limits, on the seed's knee side, nearest the seed; then least
    /// violation), stopping at the
    /// first that reaches the target: the choice verifying all would make, at one evaluation
    /// of the chain in the usual case.
    fn choose(
        &self,
        problem: &Problem<'_>,
        q: &DVector<f64>,
        seed: &[f64; 6],
        candidates: &[[f64; 6]],
    ) -> Choice {
        let mut fitted = [Fitted {
            angles: [0.0; 6],
            dist: 0.0,
            violation: 0.0,
            worst: None,
            crosses: false,
        }; 8];
        let side = self.knee.map(|k| k.preferred(seed[3]));
        for (f, c) in fitted.iter_mut().zip(candidates) {
            *f = self.fitted(c, seed, side);
        }
        let fitted = &mut fitted[..candidates.len()];
        fitted.sort_by(|x, y| {
            (x.worst.is_some(), x.violation, x.crosses, x.dist)
                .partial_cmp(&(y.worst.is_some(), y.violation, y.crosses, y.dist))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let mut trial = q.clone();
        for f in fitted.iter() {
            for k in 0..6 {
                trial[self.dofs[k]] = f.angles[k];
            }
            let (pe, oe) = problem.residual(&trial);
            if pe > 1e-6 || oe > 1e-6 {
                continue;
            }
            return match f.worst {
                Some((_, joint, value)) => Choice::Violating { joint, value },
                None => Choice::Reached {
                    residual: (pe, oe),
                    q: trial,
                },
            };
        }
        Choice::Unreached
    }
}

/// Polishes the chosen branch and writes it into `q`. Near-singular branches leave rounding;
/// an exact one needs no polish.
fn finish(
    problem: &Problem<'_>,
    q: &mut DVector<f64>,
    (pe, oe): (f64, f64),
    mut solution: DVector<f64>,
) -> IkReport {
    let (iterations, (position_error, orientation_error)) = if pe.hypot(oe) < 1e-14 {
        (0, (pe, oe))
    } else {
        let iterations = polish(problem, &mut solution, 3);
        (iterations, problem.residual(&solution))
    };
    *q = solution;
    IkReport {
        method: IkMethod::ClosedForm,
        iterations,
        position_error,
        orientation_error,
    }
}

/// The target as the steps use it: `g1 = target · M⁻¹`, its inverse, and the seed angles.
struct Goal {
    g1: Isometry3<f64>,
    g1_inv: Isometry3<f64>,
    seed: [f64; 6],
}

/// The branches found, and why the last step that found none failed.
struct Branches {
    candidates: [[f64; 6]; 8],
    count: usize,
    failure: (usize, &'static str),
}

impl Branches {
    fn as_slice(&self) -> &[[f64; 6]] {
        &self.candidates[..self.count]
    }
}

/// A branch fitted into the limits (see [`ClosedFormLeg::fitted`]).
#[derive(Clone, Copy)]
struct Fitted {
    angles: [f64; 6],
    dist: f64,
    violation: f64,
    worst: Option<(f64, usize, f64)>,
    /// The knee is on the other side of straight than the seed's.
    crosses: bool,
}

/// The first branch in order of preference that reaches the target.
enum Choice {
    /// Within limits: its residual and configuration.
    Reached {
        residual: (f64, f64),
        q: DVector<f64>,
    },
    /// Only branches outside the limits reach; the worst joint of the best of them.
    Violating { joint: usize, value: f64 },
    /// No branch reaches.
    Unreached,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_of_skew_lines() {
        let (p, q) = closest_points(
            &Vector3::new(0.0, 0.0, 1.0),
            &Vector3::x(),
            &Vector3::new(0.0, 0.0, -1.0),
            &Vector3::y(),
        )
        .unwrap();
        assert!((p - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
        assert!((q - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
        assert!(
            closest_points(
                &Vector3::zeros(),
                &Vector3::x(),
                &Vector3::y(),
                &Vector3::x()
            )
            .is_none()
        );
    }

    #[test]
    fn screws_rotate_about_their_line() {
        let s = screw(
            &Vector3::z(),
            &Vector3::new(1.0, 0.0, 0.0),
            std::f64::consts::PI,
        );
        let p = s * nalgebra::Point3::new(0.0, 0.0, 0.5);
        assert!((p.coords - Vector3::new(2.0, 0.0, 0.5)).norm() < 1e-15);
    }
}
