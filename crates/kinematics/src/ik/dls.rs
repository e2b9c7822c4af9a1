//! Damped least-squares IK for any leg chain (nalgebra: the systems are 6 × n, n the leg's
//! joints), returning the solution within limits nearest the previous posture.
//!
//! Each step solves `(J Jᵀ + λ² I) y = e`, `Δθ = Jᵀ y` for the pose error `e` (position, then
//! rotation vector, root frame) and the sole's geometric Jacobian `J`, with the columns of
//! joints that sit on a bound and would be pushed past it removed (an active set, so that a
//! clamped joint does not stall the others), then projects θ into the bounds. λ shrinks after a
//! step that reduces `|e|` and grows after one that does not (Levenberg–Marquardt).
//!
//! Staying on the previous posture's branch:
//! - The bounds are the joint limits intersected, for the knee ([`super::knee`]), with the
//!   half turn on the previous posture's side of straight: the iteration cannot fold the knee
//!   through the straight-leg singularity. A hyper-extended branch is searched for only when
//!   the bent side has no solution within limits (and the other way round for a previous
//!   posture that was hyper-extended).
//! - A seed whose knee is (nearly) straight, where the Jacobian cannot shorten the leg, is
//!   bent first to the angle that gives the target's hip-to-ankle distance.
//! - A target far from the seed's sole is approached by continuation: the sole's target moves
//!   from where the seed puts it to the goal in stages, each solved from the last.
//! - A leg with more than six joints has a curve of solutions; the one nearest the previous
//!   posture is found by steps along the Jacobian's null space toward it (bounds respected),
//!   each brought back onto the target.
//! - At the end every rotational joint is taken modulo 2π to its value within limits nearest
//!   the previous posture (a hip yaw never comes back a turn away), and the answer must be
//!   within limits and reach the target; a stalled iteration is a solution only when it
//!   reached the target to round-off.

use nalgebra::{DVector, Isometry3, Matrix6, Matrix6xX, Point3, UnitQuaternion};

use super::knee::{Knee, Side};
use super::polish::{Problem, dls_step, fit, pose_error};
use super::report::{IkMethod, IkReport};
use crate::error::{KinematicsError, Result};
use crate::model::Limits;

/// Settings of the damped least-squares solver.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedLeastSquares {
    /// Most iterations of one descent before giving up.
    pub max_iterations: usize,
    /// Converged when the sole origin is this close, m.
    pub position_tolerance: f64,
    /// Converged when the sole orientation is this close, rad.
    pub orientation_tolerance: f64,
    /// Starting damping λ.
    pub initial_damping: f64,
    /// Keep within the joint limits (on by default).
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

/// A descent that stalls this close to the target (m and rad) has reached it to round-off.
const STALL_ACCEPT: f64 = 1e-10;
/// A target farther than this from the seed's sole (m, rad) is approached by continuation.
const FAR: (f64, f64) = (0.05, 0.25);
/// Largest move of the sole's target per continuation stage (m, rad), and most stages.
const STAGE: (f64, f64) = (0.03, 0.15);
const MAX_STAGES: usize = 24;
/// Iterations of an intermediate stage, which only needs to end near its target.
const STAGE_ITERATIONS: usize = 30;
const STAGE_TOLERANCE: f64 = 1e-6;
/// A seed's knee folded less than this (rad) is bent to the target's distance first.
const NEARLY_STRAIGHT: f64 = 0.05;
/// Most null-space steps toward the previous posture (legs with more than six joints).
const NULL_STEPS: usize = 60;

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

/// Box bounds on the free joints, chain order.
#[derive(Debug, Clone)]
struct Bounds {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Bounds {
    fn clamp(&self, k: usize, v: f64) -> f64 {
        v.clamp(self.lo[k], self.hi[k])
    }
}

/// Where one search runs: the solve's setup and the bounds in force (the limits and the knee's
/// side being tried).
#[derive(Clone, Copy)]
struct Within<'s, 'a> {
    setup: &'s Setup<'a>,
    bounds: &'s Bounds,
}

/// The other side of straight.
fn other(side: Side) -> Side {
    match side {
        Side::Bent => Side::Hyper,
        Side::Hyper => Side::Bent,
    }
}

/// A sole target a fraction `s` of the way from `from` to `to`.
fn between(from: &Isometry3<f64>, to: &Isometry3<f64>, s: f64) -> Isometry3<f64> {
    let t = from.translation.vector.lerp(&to.translation.vector, s);
    let turn = (from.rotation.inverse() * to.rotation).scaled_axis();
    let r = from.rotation * UnitQuaternion::from_scaled_axis(turn * s);
    Isometry3::from_parts(t.into(), r)
}

/// One solve's view of its leg: the problem, the free joints, the seed and the knee.
struct Setup<'a> {
    problem: Problem<'a>,
    dofs: Vec<usize>,
    limits: Vec<Option<Limits>>,
    rotational: Vec<bool>,
    /// The configuration given (the previous posture).
    q: DVector<f64>,
    /// Its free joints' values.
    seed: Vec<f64>,
    knee: Option<Knee>,
}

/// How a descent ended.
struct Descent {
    converged: bool,
    iterations: usize,
    jac: Matrix6xX<f64>,
}

impl<'a> Setup<'a> {
    fn new(problem: &Problem<'a>, q: &DVector<f64>) -> Self {
        let (dofs, limits) = problem.free_joints();
        let state = problem.chain.state(problem.robot, q);
        let w: Vec<_> = state.axes.iter().map(|a| a.0.normalize()).collect();
        let r: Vec<_> = state.axes.iter().map(|a| a.1).collect();
        let rotational: Vec<bool> = state.axes.iter().map(|a| a.2).collect();
        let seed: Vec<f64> = dofs.iter().map(|&d| q[d]).collect();
        let knee = Knee::find(&w, &r, &rotational, &seed, &limits);
        Self {
            problem: *problem,
            dofs,
            limits,
            rotational,
            q: q.clone(),
            seed,
            knee,
        }
    }

    /// The joint limits (when `with_limits`) intersected with the knee's half turn on `side`,
    /// or `None` when that leaves the knee no room.
    fn bounds(&self, side: Option<Side>, with_limits: bool) -> Option<Bounds> {
        let n = self.dofs.len();
        let mut b = Bounds {
            lo: vec![f64::NEG_INFINITY; n],
            hi: vec![f64::INFINITY; n],
        };
        if with_limits {
            for (k, l) in self.limits.iter().enumerate() {
                if let Some(l) = l {
                    b.lo[k] = l.lower;
                    b.hi[k] = l.upper;
                }
            }
        }
        if let (Some(knee), Some(side)) = (self.knee, side) {
            let k = knee.index;
            let (lo, hi) = knee.half(side, self.seed[k]);
            b.lo[k] = b.lo[k].max(lo);
            b.hi[k] = b.hi[k].min(hi);
            if b.hi[k] - b.lo[k] < 1e-6 {
                return None;
            }
        }
        (0..n).all(|k| b.lo[k] <= b.hi[k]).then_some(b)
    }

    /// The problem with another target (a continuation stage).
    fn toward<'t>(&self, target: &'t Isometry3<f64>) -> Problem<'t>
    where
        'a: 't,
    {
        Problem {
            target,
            ..self.problem
        }
    }

    /// Bends the knee of `q` on `side` to the fold that puts the ankle at the target's
    /// distance from the hip (by the law of cosines on the knee's axis; at least
    /// [`NEARLY_STRAIGHT`], so that the Jacobian can shorten the leg), within `bounds`.
    fn bend_knee(&self, q: &mut DVector<f64>, knee: &Knee, side: Side, bounds: &Bounds) {
        let k = knee.index;
        let state = self.problem.chain.state(self.problem.robot, q);
        let (w, p) = (state.axes[k].0.normalize(), state.axes[k].1);
        let (h, a) = (state.axes[k - 1].1, state.axes[k + 1].1);
        let ankle_in_sole = state.sole.inverse_transform_point(&Point3::from(a));
        let d = (self.problem.target * ankle_in_sole).coords - h;
        let (u, v) = (a - p, h - p);
        let perp = |x: nalgebra::Vector3<f64>| x - w * w.dot(&x);
        let (nu, nv) = (perp(u).norm(), perp(v).norm());
        let axial = w.dot(&(u - v));
        let c = (d.norm_squared() - axial * axial - nu * nu - nv * nv) / (2.0 * nu * nv);
        let fold = if c.is_finite() {
            c.clamp(-1.0, 1.0).acos()
        } else {
            0.0
        }
        .max(NEARLY_STRAIGHT);
        let (lo, hi) = knee.half(side, q[self.dofs[k]]);
        let toward_bent = (side == Side::Bent) == (knee.bent > 0.0);
        let value = if toward_bent { lo + fold } else { hi - fold };
        q[self.dofs[k]] = bounds.clamp(k, value);
    }

    /// The seed clamped into `bounds`, its knee bent first when it is nearly straight; and
    /// whether it was.
    fn start(&self, bounds: &Bounds, side: Option<Side>) -> (DVector<f64>, bool) {
        let mut q = self.q.clone();
        for (k, &d) in self.dofs.iter().enumerate() {
            q[d] = bounds.clamp(k, q[d]);
        }
        if let (Some(knee), Some(side)) = (self.knee, side)
            && knee.fold(q[self.dofs[knee.index]]).abs() < NEARLY_STRAIGHT
        {
            self.bend_knee(&mut q, &knee, side, bounds);
            return (q, true);
        }
        (q, false)
    }

    /// Squared distance of `q`'s free joints from the seed.
    fn distance(&self, q: &DVector<f64>) -> f64 {
        self.dofs
            .iter()
            .zip(&self.seed)
            .map(|(&d, s)| (q[d] - s).powi(2))
            .sum()
    }

    /// Every rotational joint of `q` taken modulo 2π to its value within limits nearest the
    /// seed (nearest the seed without `with_limits`).
    fn wrapped(&self, mut q: DVector<f64>, with_limits: bool) -> DVector<f64> {
        for (k, &d) in self.dofs.iter().enumerate() {
            if self.rotational[k] {
                let l = if with_limits { self.limits[k] } else { None };
                q[d] = fit(q[d], self.seed[k], l);
            }
        }
        q
    }

    /// The worst limit violation of `q`: `(amount, joint, value, limits)`.
    fn worst_violation(&self, q: &DVector<f64>) -> Option<(f64, usize, f64, Limits)> {
        self.limits
            .iter()
            .enumerate()
            .filter_map(|(k, l)| {
                let l = (*l)?;
                let v = q[self.dofs[k]];
                let over = (l.lower - v).max(v - l.upper);
                (over > 1e-12).then_some((over, k, v, l))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
    }
}

impl DampedLeastSquares {
    fn reached(&self, e: &nalgebra::Vector6<f64>, tolerance: (f64, f64)) -> bool {
        e.fixed_rows::<3>(0).norm() <= tolerance.0 && e.fixed_rows::<3>(3).norm() <= tolerance.1
    }

    /// The damped step with the columns of joints on a bound that it would push past removed,
    /// until no such joint is left.
    fn projected_step(
        jac: &Matrix6xX<f64>,
        e: &nalgebra::Vector6<f64>,
        lambda: f64,
        q: &DVector<f64>,
        dofs: &[usize],
        bounds: &Bounds,
    ) -> Option<DVector<f64>> {
        let mut j = jac.clone();
        let n = j.ncols();
        let mut fixed = vec![false; n];
        for _ in 0..=n {
            let step = dls_step(&j, e, lambda)?;
            let mut changed = false;
            for k in 0..n {
                let v = q[dofs[k]];
                let outward =
                    (v <= bounds.lo[k] && step[k] < 0.0) || (v >= bounds.hi[k] && step[k] > 0.0);
                if !fixed[k] && outward {
                    fixed[k] = true;
                    j.column_mut(k).fill(0.0);
                    changed = true;
                }
            }
            if !changed {
                return Some(step);
            }
        }
        None
    }

    /// Levenberg–Marquardt from `q` toward `problem`'s target within `bounds`.
    fn descend(
        &self,
        setup: &Setup<'_>,
        problem: &Problem<'_>,
        q: &mut DVector<f64>,
        bounds: &Bounds,
        (max_iterations, tolerance): (usize, (f64, f64)),
    ) -> Descent {
        let dofs = &setup.dofs;
        let mut lambda = self.initial_damping.max(1e-12);
        let (mut state, mut e) = problem.state_and_error(q);
        let mut jac = state.jacobian();
        for it in 0..max_iterations {
            if self.reached(&e, tolerance) {
                return Descent {
                    converged: true,
                    iterations: it,
                    jac,
                };
            }
            let mut improved = false;
            while lambda < 1e6 {
                if let Some(step) = Self::projected_step(&jac, &e, lambda, q, dofs, bounds) {
                    let mut trial = q.clone();
                    for (k, &d) in dofs.iter().enumerate() {
                        trial[d] = bounds.clamp(k, trial[d] + step[k]);
                    }
                    let (trial_state, trial_e) = problem.state_and_error(&trial);
                    if trial_e.norm() < e.norm() {
                        *q = trial;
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
                return Descent {
                    converged: self.reached(&e, (STALL_ACCEPT, STALL_ACCEPT)),
                    iterations: it,
                    jac,
                };
            }
        }
        Descent {
            converged: self.reached(&e, tolerance)
                || self.reached(&e, (STALL_ACCEPT, STALL_ACCEPT)),
            iterations: max_iterations,
            jac,
        }
    }

    fn tolerance(&self) -> (f64, f64) {
        (self.position_tolerance, self.orientation_tolerance)
    }

    /// Continuation from `q`: the target moved in stages from where `q` puts the sole.
    fn track(
        &self,
        within: Within<'_, '_>,
        q: &mut DVector<f64>,
        iterations: &mut usize,
        jac: &mut Option<Matrix6xX<f64>>,
    ) -> bool {
        let Within { setup, bounds } = within;
        let goal = *setup.problem.target;
        let from = setup.problem.chain.sole_in_root(setup.problem.robot, q);
        let e = pose_error(&goal, &from);
        let (dp, dr) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        let stages = ((dp / STAGE.0).max(dr / STAGE.1).ceil() as usize).clamp(1, MAX_STAGES);
        for i in 1..=stages {
            let last = i == stages;
            let target = if last {
                goal
            } else {
                between(&from, &goal, i as f64 / stages as f64)
            };
            let settings = if last {
                (self.max_iterations, self.tolerance())
            } else {
                (STAGE_ITERATIONS, (STAGE_TOLERANCE, STAGE_TOLERANCE))
            };
            let d = self.descend(setup, &setup.toward(&target), q, bounds, settings);
            *iterations += d.iterations;
            let converged = d.converged;
            if !converged || last {
                jac.get_or_insert(d.jac);
            }
            if !converged {
                return false;
            }
        }
        true
    }

    /// A solution within `bounds` on the knee's `side`: by descent from the seed when the
    /// target is near, else (or when that fails) by continuation, then by continuation from
    /// the seed with its knee bent to the target's distance.
    fn attempt(
        &self,
        within: Within<'_, '_>,
        side: Option<Side>,
        iterations: &mut usize,
        jac: &mut Option<Matrix6xX<f64>>,
    ) -> Option<DVector<f64>> {
        let Within { setup, bounds } = within;
        let (start, bent) = setup.start(bounds, side);
        let from = setup
            .problem
            .chain
            .sole_in_root(setup.problem.robot, &start);
        let e = pose_error(setup.problem.target, &from);
        let far = e.fixed_rows::<3>(0).norm() > FAR.0 || e.fixed_rows::<3>(3).norm() > FAR.1;
        if !far {
            let mut q = start.clone();
            let settings = (self.max_iterations, self.tolerance());
            let d = self.descend(setup, &setup.problem, &mut q, bounds, settings);
            *iterations += d.iterations;
            if d.converged {
                return Some(q);
            }
            jac.get_or_insert(d.jac);
        }
        let mut q = start.clone();
        if self.track(within, &mut q, iterations, jac) {
            return Some(q);
        }
        if let (false, Some(knee), Some(side)) = (bent, setup.knee, side) {
            let mut q = start;
            setup.bend_knee(&mut q, &knee, side, bounds);
            if self.track(within, &mut q, iterations, jac) {
                return Some(q);
            }
        }
        None
    }

    /// For a leg with more than six joints: moves the solution `q` along the solution curve
    /// (steps in the Jacobian's null space, each brought back onto the target) toward the
    /// seed until no step within `bounds` brings it nearer.
    fn toward_seed(&self, within: Within<'_, '_>, q: &mut DVector<f64>, iterations: &mut usize) {
        let Within { setup, bounds } = within;
        let n = setup.dofs.len();
        if n <= 6 {
            return;
        }
        let problem = &setup.problem;
        let mut alpha = 1.0;
        for _ in 0..NULL_STEPS {
            let jac = problem.chain.state(problem.robot, q).jacobian();
            let pull: DVector<f64> =
                DVector::from_iterator(n, (0..n).map(|k| setup.seed[k] - q[setup.dofs[k]]));
            let mut j = jac.clone();
            let mut fixed = vec![false; n];
            let mut direction = DVector::zeros(n);
            for _ in 0..=n {
                let mut d = pull.clone();
                for k in 0..n {
                    if fixed[k] {
                        d[k] = 0.0;
                    }
                }
                let a: Matrix6<f64> = &j * j.transpose() + Matrix6::identity() * 1e-12;
                let Some(chol) = a.cholesky() else {
                    return;
                };
                direction = &d - j.transpose() * chol.solve(&(&j * &d));
                let mut changed = false;
                for k in 0..n {
                    let v = q[setup.dofs[k]];
                    let outward = (v <= bounds.lo[k] && direction[k] < 0.0)
                        || (v >= bounds.hi[k] && direction[k] > 0.0);
                    if !fixed[k] && outward {
                        fixed[k] = true;
                        j.column_mut(k).fill(0.0);
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
            if direction.norm() < 1e-12 {
                return;
            }
            let here = setup.distance(q);
            let mut moved = false;
            while alpha >= 1e-3 {
                let mut trial = q.clone();
                for (k, &d) in setup.dofs.iter().enumerate() {
                    trial[d] = bounds.clamp(k, trial[d] + alpha * direction[k]);
                }
                let settings = (20, self.tolerance());
                let d = self.descend(setup, problem, &mut trial, bounds, settings);
                *iterations += d.iterations;
                if d.converged && setup.distance(&trial) < here {
                    *q = trial;
                    moved = true;
                    alpha = (alpha * 2.0).min(1.0);
                    break;
                }
                alpha *= 0.5;
            }
            if !moved {
                return;
            }
        }
    }

    /// Solves `problem` from the seed in `q`.
    pub(crate) fn solve_problem(
        &self,
        problem: &Problem<'_>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        let setup = Setup::new(problem, q);
        let preferred = setup.knee.map(|k| k.preferred(setup.seed[k.index]));
        let sides = match preferred {
            Some(p) => [Some(p), Some(other(p))],
            None => [None, None],
        };
        let mut iterations = 0;
        let mut jac = None;
        let limits = self.respect_limits;
        let tol = (
            self.position_tolerance.max(STALL_ACCEPT),
            self.orientation_tolerance.max(STALL_ACCEPT),
        );
        // The first side (the previous posture's) that has a solution within limits; the
        // other side only when it has none.
        let n_sides = if preferred.is_some() { 2 } else { 1 };
        for &side in &sides[..n_sides] {
            let Some(bounds) = setup.bounds(side, limits) else {
                continue;
            };
            let within = Within {
                setup: &setup,
                bounds: &bounds,
            };
            let Some(mut solution) = self.attempt(within, side, &mut iterations, &mut jac) else {
                continue;
            };
            self.toward_seed(within, &mut solution, &mut iterations);
            let solution = setup.wrapped(solution, limits);
            let (position_error, orientation_error) = problem.residual(&solution);
            let within = !limits || setup.worst_violation(&solution).is_none();
            if within && position_error <= tol.0 && orientation_error <= tol.1 {
                *q = solution;
                return Ok(IkReport {
                    method: IkMethod::DampedLeastSquares,
                    iterations,
                    position_error,
                    orientation_error,
                });
            }
        }
        // Diagnose: reachable without limits means a limit is in the way.
        if limits
            && let Some(bounds) = setup.bounds(preferred, false)
            && let Some(free) = self.attempt(
                Within {
                    setup: &setup,
                    bounds: &bounds,
                },
                preferred,
                &mut iterations,
                &mut None,
            )
        {
            let free = setup.wrapped(free, true);
            if let Some((_, k, value, l)) = setup.worst_violation(&free) {
                return Err(KinematicsError::JointLimit {
                    leg: problem.chain.name.clone(),
                    joint: problem.joint(k),
                    value,
                    lower: l.lower,
                    upper: l.upper,
                });
            }
        }
        let jac = jac.unwrap_or_else(|| problem.state_and_error(q).0.jacobian());
        let (pe, oe) = problem.residual(q);
        Err(KinematicsError::OutOfReach {
            leg: problem.chain.name.clone(),
            joint: problem.joint(weakest_joint(&jac)),
            detail: format!(
                "damped least squares found no solution within the joint limits after {iterations} iterations (the seed is {pe:.3e} m and {oe:.3e} rad away)"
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

    #[test]
    fn continuation_targets_run_from_one_pose_to_the_other() {
        let a = Isometry3::translation(0.0, 0.0, 0.0);
        let b = Isometry3::from_parts(
            nalgebra::Translation3::new(1.0, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0),
        );
        let mid = between(&a, &b, 0.5);
        assert!((mid.translation.vector.x - 0.5).abs() < 1e-15);
        assert!((mid.rotation.angle() - 0.5).abs() < 1e-12);
        let end = between(&a, &b, 1.0);
        assert!(end.rotation.angle_to(&b.rotation) < 1e-12);
    }
}
