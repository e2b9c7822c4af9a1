//! Damped least-squares IK for any leg chain (nalgebra: the systems are 6 × n, n the leg's
//! joints).
//!
//! Each step solves `(J Jᵀ + λ² I) y = e`, `Δθ = Jᵀ y` for the pose error `e` (position, then
//! rotation vector, root frame) and the sole's geometric Jacobian `J`, then projects θ into
//! the joint limits. λ shrinks after a step that reduces `|e|` and grows after one that does
//! not (Levenberg–Marquardt), so the iteration is robust far away and quadratic near the end.

use nalgebra::{DVector, Matrix6xX};

use super::polish::{Problem, clamp, dls_step};
use super::report::{IkMethod, IkReport};
use crate::error::{KinematicsError, Result};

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

/// The free joint that moves most in the Jacobian's weakest direction (smallest singular
/// value): the joint at which the chain runs out of reach.
fn weakest_joint(jac: &Matrix6xX<f64>) -> usize {
    // An iteration cap: a Jacobian with a NaN would otherwise never converge.
    let Some(svd) = jac
        .clone()
        .try_svd_unordered(false, true, f64::EPSILON, 1000)
    else {
        return 0;
    };
    let (Some(v_t), Some(weakest)) = (
        svd.v_t,
        (0..svd.singular_values.len())
            .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b])),
    ) else {
        return 0;
    };
    let row = v_t.row(weakest);
    (0..row.len())
        .max_by(|&a, &b| row[a].abs().total_cmp(&row[b].abs()))
        .unwrap_or(0)
}

struct Outcome {
    q: DVector<f64>,
    converged: bool,
    iterations: usize,
    jac: Matrix6xX<f64>,
}

impl DampedLeastSquares {
    fn iterate(&self, problem: &Problem<'_>, q: &DVector<f64>, respect_limits: bool) -> Outcome {
        let (dofs, limits) = problem.free_joints();
        let mut q = q.clone();
        if respect_limits {
            for (k, &d) in dofs.iter().enumerate() {
                q[d] = clamp(q[d], limits[k]);
            }
        }
        let mut lambda = self.initial_damping.max(1e-12);
        let (mut state, mut e) = problem.state_and_error(&q);
        let mut jac = state.jacobian();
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
                    let (trial_state, trial_e) = problem.state_and_error(&trial);
                    if trial_e.norm() < e.norm() {
                        q = trial;
                        state = trial_state;
                        e = trial_e;
                        jac = state.jacobian();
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

impl DampedLeastSquares {
    /// Solves `problem` from the seed in `q`.
    pub(crate) fn solve_problem(
        &self,
        problem: &Problem<'_>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        let Problem { robot, chain, .. } = *problem;
        let out = self.iterate(problem, q, self.respect_limits);
        if out.converged {
            let (position_error, orientation_error) = problem.residual(&out.q);
            *q = out.q;
            return Ok(IkReport {
                method: IkMethod::DampedLeastSquares,
                iterations: out.iterations,
                position_error,
                orientation_error,
            });
        }
        // Diagnose: reachable without limits means a limit is in the way.
        if self.respect_limits {
            let free = self.iterate(problem, q, false);
            if free.converged {
                let dofs = chain.free_dofs(robot);
                let worst = chain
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
                        leg: chain.name.clone(),
                        joint: problem.joint(k),
                        value,
                        lower: l.lower,
                        upper: l.upper,
                    });
                }
            }
        }
        let (pe, oe) = problem.residual(&out.q);
        Err(KinematicsError::OutOfReach {
            leg: chain.name.clone(),
            joint: problem.joint(weakest_joint(&out.jac)),
            detail: format!(
                "damped least squares stopped after {} iterations {pe:.3e} m and {oe:.3e} rad away",
                out.iterations
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weakest_joint_is_the_one_that_cannot_move_the_end() {
        let mut jac = Matrix6xX::zeros(3);
        jac[(0, 0)] = 1.0;
        jac[(1, 1)] = 1e-9;
        jac[(2, 2)] = 2.0;
        assert_eq!(weakest_joint(&jac), 1);
    }
}
