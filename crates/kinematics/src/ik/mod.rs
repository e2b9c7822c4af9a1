//! Leg inverse kinematics: given the root (pelvis) pose and a sole pose, the angles of the
//! leg's joints.
//!
//! [`LegIk`] is the solver interface. Implement [`LegIk::solve_checked`] (the target expressed
//! in the root link's frame, inputs already validated); the entry points [`LegIk::solve_local`]
//! and [`LegIk::solve`] (world frame) are default methods that validate the inputs once.
//! Three solvers exist:
//! - [`ClosedForm`]: the analytic solution for the common 6-DoF leg (three hip axes through one
//!   point, a knee, two ankle axes through one point), by Paden–Kahan subproblems on the
//!   leg's screw axes; all branches are enumerated and the one within limits nearest the
//!   given configuration wins. It uses the [`ClosedFormLeg`] each leg prepares when built.
//! - [`DampedLeastSquares`]: Levenberg–Marquardt-damped least squares on the geometric
//!   Jacobian (solved with faer), for any chain; limits enforced by projection.
//! - [`AutoIk`] (the default): closed form when the leg has that structure, else DLS.
//!
//! Every solver reads the configuration `q` for the seed (the branch to stay near, or the
//! starting point) and for held joints, and on success overwrites only the leg's free joints.
//! On error `q` is left unchanged.

mod closed_form;
mod dls;
mod polish;
mod report;
mod subproblems;

pub use closed_form::{ClosedForm, ClosedFormLeg};
pub use dls::DampedLeastSquares;
pub use report::{IkMethod, IkReport};

use nalgebra::{DVector, Isometry3};

use crate::error::{KinematicsError, NotClosedForm, Result};
use crate::leg::Leg;
use crate::model::{Robot, check_pose};

/// A leg IK solver.
pub trait LegIk {
    /// Solves for the sole frame at `target`, given in the root link's frame, with the inputs
    /// already validated (`q` fits the robot and is finite, `target` is finite, the leg was
    /// built for this robot). Writes the leg's free joints into `q` on success.
    fn solve_checked(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport>;

    /// Solves for the sole frame at `target`, given in the root link's frame. Writes the leg's
    /// free joints into `q` on success.
    fn solve_local(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        robot.check_vector("configuration", q)?;
        check_pose("sole target", target)?;
        leg.chain.check_robot(robot)?;
        self.solve_checked(robot, leg, target, q)
    }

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

impl ClosedFormLeg {
    /// Prepares the closed form for `leg` with its held joints at zero, or says which
    /// structural condition of the common 6-DoF leg it fails.
    pub fn new(robot: &Robot, leg: &Leg) -> std::result::Result<Self, NotClosedForm> {
        if leg.chain.check_robot(robot).is_err() {
            return Err(NotClosedForm::OtherRobot);
        }
        Self::prepare(robot, &leg.chain, &robot.zero_configuration())
    }
}

impl LegIk for ClosedForm {
    fn solve_checked(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        let prepared = leg.closed_form_at(robot, q);
        let solver =
            prepared
                .as_ref()
                .as_ref()
                .map_err(|reason| KinematicsError::NotClosedForm {
                    leg: leg.chain.name.clone(),
                    reason: reason.clone(),
                })?;
        solver.solve_chain(robot, &leg.chain, target, q)
    }
}

/// Solves with this prepared solver when it was prepared for `leg` at the held values in `q`;
/// otherwise as [`ClosedForm`] does.
impl LegIk for ClosedFormLeg {
    fn solve_checked(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        if self.prepared_for(&leg.chain, q) {
            self.solve_chain(robot, &leg.chain, target, q)
        } else {
            ClosedForm.solve_checked(robot, leg, target, q)
        }
    }
}

impl LegIk for DampedLeastSquares {
    fn solve_checked(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        self.solve_chain(robot, &leg.chain, target, q)
    }
}

/// Closed form where the leg allows it, damped least squares elsewhere.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AutoIk {
    /// Settings of the fallback solver.
    pub dls: DampedLeastSquares,
}

impl LegIk for AutoIk {
    fn solve_checked(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        match leg.closed_form_at(robot, q).as_ref() {
            Ok(solver) => solver.solve_chain(robot, &leg.chain, target, q),
            Err(_) => self.dls.solve_chain(robot, &leg.chain, target, q),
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
            && self.chain.check_robot(robot).is_ok()
            && self.closed_form_at(robot, q).is_ok()
    }
}
