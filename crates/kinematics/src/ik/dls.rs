//! Damped least-squares IK for any leg chain, with faer for the linear algebra.
//!
//! Each step solves `(J Jᵀ + λ² I) y = e`, `Δθ = Jᵀ y` for the pose error `e` (position, then
//! rotation vector, root frame) and the sole's geometric Jacobian `J`, then projects θ into
//! the joint limits. λ shrinks after a step that reduces `|e|` and grows after one that does
//! not (Levenberg–Marquardt), so the iteration is robust far away and quadratic near the end.

use faer::Mat;
use faer::linalg::solvers::Solve;
use nalgebra::{DVector, Isometry3, Matrix6xX, Vector6};

use super::{IkMethod, IkReport, LegIk, pose_error, residual};
use crate::error::{KinematicsError, Result};
use crate::leg::Leg;
use crate::model::{Limits, Robot, check_pose};

/// Settings of the damped least-squares solver.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedLeastSquares {
    /// Most iterations before giving up.
    pub max_iterations: usize,
    /// Converged when the sole origin is this close, m.
    pub position_tolerance: f64,
    /// Converged when the sole orientation is this close, rad.
    pub orientation_tolerance: f64,
    /// Starting damping λ.
    pub initial_damping: f64,
    /// Project onto the joint limits (on by default).
    pub respect_limits: bool,
}

impl Default for DampedLeastSquares {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            position_tolerance: 1e-12,
            orientation_tolerance: 1e-12,
            initial_damping: 1e-2,
            respect_limits: true,
        }
    }
}

fn clamp(v: f64, l: Option<Limits>) -> f64 {
    match l {
        Some(l) => v.clamp(l.lower, l.upper),
        None => v,
    }
}

/// `Jᵀ (J Jᵀ + λ² I)⁻¹ e`, or `None` when the factorisation fails.
fn dls_step(jac: &Matrix6xX<f64>, e: &Vector6<f64>, lambda: f64) -> Option<DVector<f64>> {
    let jjt = jac * jac.transpose();
    let a = Mat::<f64>::from_fn(6, 6, |i, j| {
        jjt[(i, j)] + if i == j { lambda * lambda } else { 0.0 }
    });
    let rhs = Mat::<f64>::from_fn(6, 1, |i, _| e[i]);
    let llt = a.llt(faer::Side::Lower).ok()?;
    let y = llt.solve(&rhs);
    let y = Vector6::from_fn(|i, _| y[(i, 0)]);
    let step = jac.transpose() * y;
    step.iter().all(|x| x.is_finite()).then_some(step)
}

/// The free joint that moves most in the Jacobian's weakest direction (smallest singular
/// value): the joint at which the chain runs out of reach.
fn weakest_joint(jac: &Matrix6xX<f64>) -> usize {
    let m = Mat::<f64>::from_fn(6, jac.ncols(), |i, j| jac[(i, j)]);
    let Ok(svd) = m.thin_svd() else { return 0 };
    let v = svd.V();
    let last = v.ncols().saturating_sub(1);
    (0..v.nrows())
        .max_by(|&a, &b| v[(a, last)].abs().total_cmp(&v[(b, last)].abs()))
        .unwrap_or(0)
}

struct Outcome {
    q: DVector<f64>,
    converged: bool,
    iterations: usize,
    jac: Matrix6xX<f64>,
}

impl DampedLeastSquares {
    fn iterate(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &DVector<f64>,
        respect_limits: bool,
    ) -> Outcome {
        let dofs = leg.free_dofs(robot);
        let limits: Vec<Option<Limits>> =
            leg.free.iter().map(|&j| robot.joints[j].limits).collect();
        let mut q = q.clone();
        if respect_limits {
            for (k, &d) in dofs.iter().enumerate() {
                q[d] = clamp(q[d], limits[k]);
            }
        }
        let mut lambda = self.initial_damping.max(1e-12);
        let mut state = leg.state(robot, &q);
        let mut e = pose_error(target, &state.sole);
        let mut jac = Leg::jacobian(&state);
        for it in 0..self.max_iterations {
            if e.fixed_rows::<3>(0).norm() <= self.position_tolerance
                && e.fixed_rows::<3>(3).norm() <= self.orientation_tolerance
            {
                return Outcome {
                    q,
                    converged: true,
                    iterations: it,
                    jac,
                };
            }
            let mut improved = false;
            while lambda < 1e6 {
                if let Some(step) = dls_step(&jac, &e, lambda) {
                    let mut trial = q.clone();
                    for (k, &d) in dofs.iter().enumerate() {
                        let v = trial[d] + step[k];
                        trial[d] = if respect_limits {
                            clamp(v, limits[k])
                        } else {
                            v
                        };
                    }
                    let trial_state = leg.state(robot, &trial);
                    let trial_e = pose_error(target, &trial_state.sole);
                    if trial_e.norm() < e.norm() {
                        q = trial;
                        state = trial_state;
                        e = trial_e;
                        jac = Leg::jacobian(&state);
                        lambda = (lambda * 0.1).max(1e-12);
                        improved = true;
                        break;
                    }
                }
                lambda *= 10.0;
            }
            if !improved {
                return Outcome {
                    q,
                    converged: false,
                    iterations: it,
                    jac,
                };
            }
        }
        let converged = e.fixed_rows::<3>(0).norm() <= self.position_tolerance
            && e.fixed_rows::<3>(3).norm() <= self.orientation_tolerance;
        Outcome {
            q,
            converged,
            iterations: self.max_iterations,
            jac,
        }
    }
}

impl LegIk for DampedLeastSquares {
    fn solve_local(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        robot.check_vector("configuration", q)?;
        check_pose("sole target", target)?;
        let out = self.iterate(robot, leg, target, q, self.respect_limits);
        if out.converged {
            let (position_error, orientation_error) = residual(robot, leg, target, &out.q);
            *q = out.q;
            return Ok(IkReport {
                method: IkMethod::DampedLeastSquares,
                iterations: out.iterations,
                position_error,
                orientation_error,
            });
        }
        // Diagnose: reachable without limits means a limit is in the way.
        let name = |k: usize| robot.joints[leg.free[k]].name.clone();
        if self.respect_limits {
            let free = self.iterate(robot, leg, target, q, false);
            if free.converged {
                let dofs = leg.free_dofs(robot);
                let worst = leg
                    .free
                    .iter()
                    .enumerate()
                    .filter_map(|(k, &j)| {
                        let l = robot.joints[j].limits?;
                        let v = free.q[dofs[k]];
                        let over = (l.lower - v).max(v - l.upper);
                        (over > 0.0).then_some((over, k, v, l))
                    })
                    .max_by(|a, b| a.0.total_cmp(&b.0));
                if let Some((_, k, value, l)) = worst {
                    return Err(KinematicsError::JointLimit {
                        leg: leg.name.clone(),
                        joint: name(k),
                        value,
                        lower: l.lower,
                        upper: l.upper,
                    });
                }
            }
        }
        let (pe, oe) = residual(robot, leg, target, &out.q);
        Err(KinematicsError::OutOfReach {
            leg: leg.name.clone(),
            joint: name(weakest_joint(&out.jac)),
            detail: format!(
                "damped least squares stopped after {} iterations {pe:.3e} m and {oe:.3e} rad away",
                out.iterations
            ),
        })
    }
}

/// A few undamped Gauss–Newton steps from an accurate solution (kept only while they reduce
/// the error, and within limits). Returns the number of steps kept.
pub(crate) fn polish(
    robot: &Robot,
    leg: &Leg,
    target: &Isometry3<f64>,
    q: &mut DVector<f64>,
    steps: usize,
) -> usize {
    let dofs = leg.free_dofs(robot);
    let limits: Vec<Option<Limits>> = leg.free.iter().map(|&j| robot.joints[j].limits).collect();
    let mut kept = 0;
    for _ in 0..steps {
        let state = leg.state(robot, q);
        let e = pose_error(target, &state.sole);
        if e.norm() < 1e-14 {
            break;
        }
        let Some(step) = dls_step(&Leg::jacobian(&state), &e, 1e-9) else {
            break;
        };
        let mut trial = q.clone();
        for (k, &d) in dofs.iter().enumerate() {
            trial[d] = clamp(trial[d] + step[k], limits[k]);
        }
        if pose_error(target, &leg.sole_in_root(robot, &trial)).norm() < e.norm() {
            *q = trial;
            kept += 1;
        } else {
            break;
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_solves_a_well_posed_linear_problem() {
        // J = diag(1..6): the undamped step is e_i / i.
        let mut jac = Matrix6xX::zeros(6);
        for i in 0..6 {
            jac[(i, i)] = (i + 1) as f64;
        }
        let e = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let step = dls_step(&jac, &e, 1e-12).unwrap();
        assert!(step.iter().all(|s| (s - 1.0).abs() < 1e-12), "{step}");
    }

    #[test]
    fn the_weakest_joint_is_the_one_that_cannot_move_the_end() {
        let mut jac = Matrix6xX::zeros(3);
        jac[(0, 0)] = 1.0;
        jac[(1, 1)] = 1e-9;
        jac[(2, 2)] = 2.0;
        assert_eq!(weakest_joint(&jac), 1);
    }
}
