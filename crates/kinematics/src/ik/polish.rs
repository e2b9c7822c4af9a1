//! What both IK solvers share: the problem they solve, the pose error of a sole against its
//! target, the damped least-squares step on the chain's Jacobian, and the Newton polish the
//! closed form ends with.

use nalgebra::{DVector, Isometry3, Matrix6, Matrix6xX, Vector6};

use crate::chain::{Chain, ChainState};
use crate::model::{Limits, Robot};

/// `[p_d − p; log(R_d Rᵀ)]`: the position and orientation error of `current` from `target`.
pub(crate) fn pose_error(target: &Isometry3<f64>, current: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// One leg IK problem as the solvers see it, inputs checked: the chain of a leg of `robot`
/// and the sole's target in the root frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Problem<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// The leg's chain, built for `robot`.
    pub chain: &'a Chain,
    /// The sole frame's target in the root frame.
    pub target: &'a Isometry3<f64>,
}

impl Problem<'_> {
    /// Position and orientation error norms of the chain at `q` against the target.
    pub(crate) fn residual(&self, q: &DVector<f64>) -> (f64, f64) {
        let e = pose_error(self.target, &self.chain.sole_in_root(self.robot, q));
        (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
    }

    /// Name of the `k`-th free joint.
    pub(crate) fn joint(&self, k: usize) -> String {
        self.chain.free_name(self.robot, k)
    }

    /// Configuration indices and limits of the free joints, chain order.
    pub(crate) fn free_joints(&self) -> (Vec<usize>, Vec<Option<Limits>>) {
        (
            self.chain.free_dofs(self.robot),
            self.chain.free_limits(self.robot),
        )
    }

    /// The chain at `q` (already checked) and its sole's error against the target.
    pub(crate) fn state_and_error(&self, q: &DVector<f64>) -> (ChainState, Vector6<f64>) {
        let state = self.chain.state(self.robot, q);
        let e = pose_error(self.target, &state.sole);
        (state, e)
    }
}

/// `v` clamped into `l` when there are limits.
pub(crate) fn clamp(v: f64, l: Option<Limits>) -> f64 {
    match l {
        Some(l) => v.clamp(l.lower, l.upper),
        None => v,
    }
}

/// The angle equivalent to `theta` modulo 2π that lies within `limits` (nearest `seed` when
/// several do), or the one nearest `seed` when none does.
pub(crate) fn fit(theta: f64, seed: f64, limits: Option<Limits>) -> f64 {
    let tau = std::f64::consts::TAU;
    let base = theta + ((seed - theta) / tau).round() * tau;
    let Some(l) = limits else {
        return base;
    };
    if l.contains(base, 1e-12) {
        return base;
    }
    // The representatives within the limits are `base + k τ` for k in a range that does not
    // hold 0; the one nearest the seed is at an end of it (both ends checked, and their
    // neighbours, against rounding).
    let k_lo = ((l.lower - base) / tau).ceil();
    let k_hi = ((l.upper - base) / tau).floor();
    if !(k_lo.is_finite() && k_hi.is_finite()) {
        return base;
    }
    [k_lo - 1.0, k_lo, k_hi, k_hi + 1.0]
        .iter()
        .map(|k| base + k * tau)
        .filter(|x| l.contains(*x, 1e-12))
        .min_by(|a, b| (a - seed).abs().total_cmp(&(b - seed).abs()))
        .unwrap_or(base)
}

/// `Jᵀ (J Jᵀ + λ² I)⁻¹ e`, or `None` when the factorisation fails.
pub(crate) fn dls_step(
    jac: &Matrix6xX<f64>,
    e: &Vector6<f64>,
    lambda: f64,
) -> Option<DVector<f64>> {
    let a: Matrix6<f64> = jac * jac.transpose() + Matrix6::identity() * (lambda * lambda);
    let y = a.cholesky()?.solve(e);
    let step = jac.transpose() * y;
    step.iter().all(|x| x.is_finite()).then_some(step)
}

/// A few undamped Gauss–Newton steps from an accurate solution (kept only while they reduce
/// the error, and within limits). Returns the number of steps kept.
pub(crate) fn polish(problem: &Problem<'_>, q: &mut DVector<f64>, steps: usize) -> usize {
    let (dofs, limits) = problem.free_joints();
    let mut kept = 0;
    for _ in 0..steps {
        let (state, e) = problem.state_and_error(q);
        if e.norm() < 1e-14 {
            break;
        }
        let Some(step) = dls_step(&state.jacobian(), &e, 1e-9) else {
            break;
        };
        let mut trial = q.clone();
        for (k, &d) in dofs.iter().enumerate() {
            trial[d] = clamp(trial[d] + step[k], limits[k]);
        }
        let reached = problem.chain.sole_in_root(problem.robot, &trial);
        if pose_error(problem.target, &reached).norm() < e.norm() {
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
        // A seed far outside the limits: still the representative within them.
        assert!((fit(0.05, 0.05 + 3.0 * tau, narrow) - 0.05).abs() < 1e-12);
        // Limits several turns wide: the representative nearest the seed.
        let wide = Some(Limits {
            lower: -20.0,
            upper: 20.0,
        });
        assert!((fit(0.5, 12.0, wide) - (0.5 + 2.0 * tau)).abs() < 1e-12);
    }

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
}
