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
//! (modulo 2π), and the one nearest the seed configuration is kept, then polished by a few
//! Newton steps to remove rounding left by near-singular branches.

use std::borrow::Cow;

use nalgebra::{DVector, Isometry3, Translation3, Vector3};

use super::subproblems::{rot, sp1, sp2, sp3};
use super::{IkMethod, IkReport, LegIk, dls, residual};
use crate::error::{KinematicsError, Result};
use crate::leg::Leg;
use crate::model::{Limits, Robot};

/// The analytic solver for the common 6-DoF leg. Fails with
/// [`KinematicsError::NotClosedForm`] on other chains.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClosedForm;

/// The screws of a 6-DoF leg with intersecting hip and ankle axes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Structure {
    w: [Vector3<f64>; 6],
    r: [Vector3<f64>; 6],
    hip: Vector3<f64>,
    ankle: Vector3<f64>,
    m: Isometry3<f64>,
    /// Configuration index and limits of each free joint, chain order.
    dofs: [usize; 6],
    limits: [Option<Limits>; 6],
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

/// Checks the structure and returns the screws. `q` must have been checked.
pub(crate) fn structure(
    robot: &Robot,
    leg: &Leg,
    q: &DVector<f64>,
) -> std::result::Result<Structure, String> {
    if leg.free.len() != 6 {
        return Err(format!(
            "it has {} joints to solve for, not 6",
            leg.free.len()
        ));
    }
    let mut q_ref = q.clone();
    for &j in &leg.free {
        if let Some(d) = robot.joints[j].dof {
            q_ref[d] = 0.0;
        }
    }
    let state = leg.state(robot, &q_ref);
    let mut w = [Vector3::zeros(); 6];
    let mut r = [Vector3::zeros(); 6];
    for (k, (axis, point, rotational)) in state.axes.iter().enumerate() {
        if !rotational {
            return Err(format!(
                "joint `{}` is prismatic",
                robot.joints[leg.free[k]].name
            ));
        }
        w[k] = axis.normalize();
        r[k] = *point;
    }
    let name = |k: usize| robot.joints[leg.free[k]].name.clone();
    let meet = |a: usize, b: usize| -> std::result::Result<Vector3<f64>, String> {
        let (p, q) = closest_points(&r[a], &w[a], &r[b], &w[b])
            .ok_or_else(|| format!("axes of `{}` and `{}` are parallel", name(a), name(b)))?;
        if (p - q).norm() > MEET {
            return Err(format!(
                "axes of `{}` and `{}` do not meet ({:.3e} m apart)",
                name(a),
                name(b),
                (p - q).norm()
            ));
        }
        Ok((p + q) * 0.5)
    };
    let hip = meet(0, 1)?;
    if line_distance(&r[2], &w[2], &hip) > MEET {
        return Err(format!(
            "axis of `{}` misses the point where `{}` and `{}` meet",
            name(2),
            name(0),
            name(1)
        ));
    }
    if w[1].cross(&w[2]).norm() < 1e-6 {
        return Err(format!(
            "axes of `{}` and `{}` are parallel",
            name(1),
            name(2)
        ));
    }
    let ankle = meet(4, 5)?;
    if line_distance(&r[3], &w[3], &hip) < 1e-6 || line_distance(&r[3], &w[3], &ankle) < 1e-6 {
        return Err(format!(
            "the axis of `{}` passes through the hip or the ankle",
            name(3)
        ));
    }
    let mut dofs = [0; 6];
    let mut limits = [None; 6];
    for (k, &j) in leg.free.iter().enumerate() {
        // Free joints have a degree of freedom (`Robot::leg` keeps only those).
        dofs[k] = robot.joints[j].dof.unwrap_or(usize::MAX);
        limits[k] = robot.joints[j].limits;
    }
    Ok(Structure {
        w,
        r,
        hip,
        ankle,
        m: state.sole,
        dofs,
        limits,
    })
}

/// The leg's structure at `q`: the one found when the leg was built while the held values
/// in `q` are those it was found at (the usual case: no held joints), else found afresh.
pub(crate) fn structure_at<'a>(
    robot: &Robot,
    leg: &'a Leg,
    q: &DVector<f64>,
) -> Cow<'a, std::result::Result<Structure, String>> {
    if leg.screws.held.iter().all(|&(d, v)| q[d] == v) {
        Cow::Borrowed(&leg.screws.structure)
    } else {
        Cow::Owned(structure(robot, leg, q))
    }
}

/// Rotation by `theta` about the line through `point` along `w`.
fn screw(w: &Vector3<f64>, point: &Vector3<f64>, theta: f64) -> Isometry3<f64> {
    let rq = rot(w, theta);
    Isometry3::from_parts(Translation3::from(point - rq * point), rq)
}

/// The angle equivalent to `theta` modulo 2π that lies within `limits` (nearest the seed when
/// several do), or the nearest to the seed when none does.
fn fit(theta: f64, seed: f64, limits: Option<Limits>) -> f64 {
    let tau = std::f64::consts::TAU;
    let base = theta + ((seed - theta) / tau).round() * tau;
    let options = [base - tau, base, base + tau];
    let by_seed = |a: &&f64, b: &&f64| (**a - seed).abs().total_cmp(&(**b - seed).abs());
    match limits {
        Some(l) => options
            .iter()
            .filter(|x| l.contains(**x, 1e-12))
            .min_by(by_seed)
            .copied()
            .unwrap_or(base),
        None => base,
    }
}

impl LegIk for ClosedForm {
    fn solve_local(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        robot.check_vector("configuration", q)?;
        crate::model::check_pose("sole target", target)?;
        let s = structure_at(robot, leg, q);
        let s = s
            .as_ref()
            .as_ref()
            .map_err(|reason| KinematicsError::NotClosedForm {
                leg: leg.name.clone(),
                reason: reason.clone(),
            })?;
        let (dofs, limits) = (&s.dofs, &s.limits);
        let seed: [f64; 6] = std::array::from_fn(|k| q[dofs[k]]);
        let name = |k: usize| robot.joints[leg.free[k]].name.clone();
        let (w, r, h, a) = (&s.w, &s.r, &s.hip, &s.ankle);

        let g1 = target * s.m.inverse();
        let g1_inv = g1.inverse();
        // 1. Knee.
        let delta = (g1 * nalgebra::Point3::from(*a)).coords - h;
        let knees = sp3(&w[3], &(a - r[3]), &(h - r[3]), delta.norm()).map_err(|(lo, hi)| {
            KinematicsError::OutOfReach {
                leg: leg.name.clone(),
                joint: name(3),
                detail: format!(
                    "hip-to-ankle distance {:.6} m is outside the reachable [{lo:.6}, {hi:.6}] m",
                    delta.norm()
                ),
            }
        })?;
        // Every branch: at most 2 knees × 2 ankles × 2 hips. With `prune`, branches leave as
        // soon as an angle cannot be fitted into its limits: the answer is the nearest branch
        // within limits, so the others matter only for saying why there is none.
        let in_limits = |k: usize, theta: f64| {
            limits[k].is_none_or(|l| l.contains(fit(theta, seed[k], limits[k]), 1e-12))
        };
        let branches = |prune: bool| {
            let mut candidates = [[0.0; 6]; 8];
            let mut count = 0;
            let mut failure = (3usize, "no knee angle");
            for &t4 in knees.as_slice() {
                if prune && !in_limits(3, t4) {
                    continue;
                }
                let e4 = screw(&w[3], &r[3], t4);
                // 2. Ankle.
                let x = (g1_inv * nalgebra::Point3::from(*h)).coords;
                let y = (e4.inverse() * nalgebra::Point3::from(*h)).coords;
                let ankles = sp2(&w[4], &w[5], &(x - a), &(y - a), (seed[4], seed[5]));
                if ankles.is_empty() {
                    failure = (4, "no ankle angles point the shank at the hip");
                }
                for &(t5, t6) in ankles.as_slice() {
                    if prune && !(in_limits(4, t5) && in_limits(5, t6)) {
                        continue;
                    }
                    let e456 = e4 * screw(&w[4], &r[4], t5) * screw(&w[5], &r[5], t6);
                    let g2 = g1 * e456.inverse();
                    // 3. Hip: a point on axis 3, then a point off it.
                    let p = h + w[2];
                    let v = (g2 * nalgebra::Point3::from(p)).coords - h;
                    let hips = sp2(&w[0], &w[1], &w[2], &v, (seed[0], seed[1]));
                    if hips.is_empty() {
                        failure = (0, "no hip angles reach the orientation");
                    }
                    for &(t1, t2) in hips.as_slice() {
                        if prune && !(in_limits(0, t1) && in_limits(1, t2)) {
                            continue;
                        }
                        let n = w[2].cross(&w[0]);
                        let n = if n.norm() > 1e-6 {
                            n.normalize()
                        } else {
                            w[2].cross(&w[1]).normalize()
                        };
                        let e12 = screw(&w[0], &r[0], t1) * screw(&w[1], &r[1], t2);
                        let target_pt = (e12.inverse() * g2 * nalgebra::Point3::from(h + n)).coords;
                        let t3 = sp1(&w[2], &n, &(target_pt - h)).unwrap_or(seed[2]);
                        candidates[count] = [t1, t2, t3, t4, t5, t6];
                        count += 1;
                    }
                }
            }
            (candidates, count, failure)
        };
        // Each branch fitted into the limits: its angles, squared distance from the seed, and
        // total and worst limit violation.
        #[derive(Clone, Copy)]
        struct Fitted {
            angles: [f64; 6],
            dist: f64,
            violation: f64,
            worst: Option<(f64, usize, f64)>,
        }
        type Best = Option<((f64, f64), DVector<f64>)>;
        // Fits the branches into the limits and verifies them by forward kinematics in order of
        // preference (within limits nearest the seed, then least violation), stopping at the
        // first that reaches the target: the choice verifying all would make, at one evaluation
        // of the chain in the usual case. Returns the best within limits, else the least
        // violation among those that reach.
        let choose = |candidates: &[[f64; 6]]| -> (Best, Option<(f64, usize, f64)>) {
            let mut fitted: [Fitted; 8] = [Fitted {
                angles: [0.0; 6],
                dist: 0.0,
                violation: 0.0,
                worst: None,
            }; 8];
            for (f, c) in fitted.iter_mut().zip(candidates) {
                for k in 0..6 {
                    let v = fit(c[k], seed[k], limits[k]);
                    f.angles[k] = v;
                    f.dist += (v - seed[k]).powi(2);
                    if let Some(l) = limits[k] {
                        let over = (l.lower - v).max(v - l.upper).max(0.0);
                        if over > 1e-12 {
                            f.violation += over;
                            if f.worst.is_none_or(|(o, _, _)| over > o) {
                                f.worst = Some((over, k, v));
                            }
                        }
                    }
                }
            }
            let fitted = &mut fitted[..candidates.len()];
            fitted.sort_by(|x, y| {
                (x.worst.is_some(), x.violation, x.dist)
                    .partial_cmp(&(y.worst.is_some(), y.violation, y.dist))
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
            let mut trial = q.clone();
            for f in fitted.iter() {
                for k in 0..6 {
                    trial[dofs[k]] = f.angles[k];
                }
                let (pe, oe) = residual(robot, leg, target, &trial);
                if pe > 1e-6 || oe > 1e-6 {
                    continue;
                }
                return match f.worst {
                    Some((_, k, v)) => (None, Some((f.violation, k, v))),
                    None => (Some(((pe, oe), trial)), None),
                };
            }
            (None, None)
        };
        let (candidates, count, mut failure) = branches(true);
        let (mut best, mut least_violation) = choose(&candidates[..count]);
        if best.is_none() {
            let (candidates, count, why) = branches(false);
            (best, least_violation) = choose(&candidates[..count]);
            failure = why;
        }
        let Some(((pe, oe), mut solution)) = best else {
            if let Some((_, k, v)) = least_violation {
                let l = limits[k].unwrap_or(Limits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                });
                return Err(KinematicsError::JointLimit {
                    leg: leg.name.clone(),
                    joint: name(k),
                    value: v,
                    lower: l.lower,
                    upper: l.upper,
                });
            }
            return Err(KinematicsError::OutOfReach {
                leg: leg.name.clone(),
                joint: name(failure.0),
                detail: failure.1.to_owned(),
            });
        };
        // Near-singular branches leave rounding; an exact one needs no polish.
        let (iterations, (position_error, orientation_error)) = if pe.hypot(oe) < 1e-14 {
            (0, (pe, oe))
        } else {
            let iterations = dls::polish(robot, leg, target, &mut solution, 3);
            (iterations, residual(robot, leg, target, &solution))
        };
        *q = solution;
        Ok(IkReport {
            method: IkMethod::ClosedForm,
            iterations,
            position_error,
            orientation_error,
        })
    }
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
    fn fit_wraps_into_limits_near_the_seed() {
        let tau = std::f64::consts::TAU;
        let l = Some(Limits {
            lower: -1.0,
            upper: 7.0,
        });
        assert!((fit(0.5, 6.0, l) - (0.5 + tau)).abs() < 1e-15);
        assert!((fit(0.5 + tau, 0.0, l) - 0.5).abs() < 1e-15);
        assert!((fit(3.0, 0.0, None) - 3.0).abs() < 1e-15);
        // Outside the limits whatever the wrap: the value nearest the seed.
        let narrow = Some(Limits {
            lower: -0.1,
            upper: 0.1,
        });
        assert!((fit(0.5, 0.0, narrow) - 0.5).abs() < 1e-15);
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
