//! Leg inverse kinematics: given the root (pelvis) pose and a sole pose, the angles of the
//! leg's joints.
//!
//! [`LegIk`] is the solver interface. Implement [`LegIk::solve_local`] (the target expressed in
//! the root link's frame); the world-frame entry point [`LegIk::solve`] is a default method.
//! Three solvers exist:
//! - [`ClosedForm`]: the analytic solution for the common 6-DoF leg (three hip axes through one
//!   point, a knee, two ankle axes through one point), by Paden–Kahan subproblems on the
//!   leg's screw axes; all branches are enumerated and the one within limits nearest the
//!   given configuration wins.
//! - [`DampedLeastSquares`]: Levenberg–Marquardt-damped least squares on the geometric
//!   Jacobian (solved with faer), for any chain; limits enforced by projection.
//! - [`AutoIk`] (the default): closed form when the leg has that structure, else DLS.
//!
//! Every solver reads the configuration `q` for the seed (the branch to stay near, or the
//! starting point) and for held joints, and on success overwrites only the leg's free joints.
//! On error `q` is left unchanged.

mod closed_form;
mod dls;
mod subproblems;

pub use closed_form::ClosedForm;
pub(crate) use closed_form::{Structure, structure};
pub use dls::DampedLeastSquares;

use nalgebra::{DVector, Isometry3, Vector6};

use crate::error::Result;
use crate::leg::Leg;
use crate::model::{Robot, check_pose};

/// Which algorithm produced a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkMethod {
    /// The analytic 6-DoF solution.
    ClosedForm,
    /// Damped least squares.
    DampedLeastSquares,
}

/// What a successful solve reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// The algorithm that answered.
    pub method: IkMethod,
    /// Iterations taken (Newton polish steps for the closed form).
    pub iterations: usize,
    /// Distance between the reached and the wanted sole origin, m.
    pub position_error: f64,
    /// Angle between the reached and the wanted sole orientation, rad.
    pub orientation_error: f64,
}

/// A leg IK solver.
pub trait LegIk {
    /// Solves for the sole frame at `target`, given in the root link's frame. Writes the leg's
    /// free joints into `q` on success.
    fn solve_local(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport>;

    /// Solves for the sole frame at world pose `sole` with the root (pelvis) link at world
    /// pose `pelvis`. Writes the leg's free joints into `q` on success.
    fn solve(
        &self,
        robot: &Robot,
        leg: &Leg,
        pelvis: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        check_pose("pelvis pose", pelvis)?;
        check_pose("sole pose", sole)?;
        self.solve_local(robot, leg, &pelvis.inv_mul(sole), q)
    }
}

/// Closed form where the leg allows it, damped least squares elsewhere.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AutoIk {
    /// Settings of the fallback solver.
    pub dls: DampedLeastSquares,
}

impl LegIk for AutoIk {
    fn solve_local(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        robot.check_vector("configuration", q)?;
        if closed_form::structure_at(robot, leg, q).is_ok() {
            ClosedForm.solve_local(robot, leg, target, q)
        } else {
            self.dls.solve_local(robot, leg, target, q)
        }
    }
}

impl Leg {
    /// Sets this leg's joints in `q` so that its sole frame is at world pose `sole` when the
    /// root (pelvis) link is at world pose `pelvis`: closed form when the leg has the common
    /// 6-DoF structure, else damped least squares ([`AutoIk`]). Other joints of `q` (held
    /// joints such as a toe, the other leg, the arms) are left as given.
    pub fn solve(
        &self,
        robot: &Robot,
        pelvis: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        AutoIk::default().solve(robot, self, pelvis, sole, q)
    }

    /// True when the closed-form solver applies to this leg (with held joints at their values
    /// in `q`).
    pub fn has_closed_form(&self, robot: &Robot, q: &DVector<f64>) -> bool {
        robot.check_vector("configuration", q).is_ok()
            && closed_form::structure_at(robot, self, q).is_ok()
    }
}

/// `[p_d − p; log(R_d Rᵀ)]`: the position and orientation error of `current` from `target`.
pub(crate) fn pose_error(target: &Isometry3<f64>, current: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Position and orientation error norms of the leg at `q` against `target`.
pub(crate) fn residual(
    robot: &Robot,
    leg: &Leg,
    target: &Isometry3<f64>,
    q: &DVector<f64>,
) -> (f64, f64) {
    let e = pose_error(target, &leg.sole_in_root(robot, q));
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}
