//! Leg inverse kinematics: given the root (pelvis) pose and a sole pose, the angles of the
//! leg's joints.
//!
//! [`LegIk`] is the solver interface. Implement [`LegIk::solve_goal`] (an [`IkGoal`]: the
//! target in the root link's frame, inputs already validated); the entry points
//! [`LegIk::solve_local`] and [`LegIk::solve`] (world frame) are default methods that validate
//! the inputs once, by building the goal.
//! Three solvers exist:
//! - [`ClosedForm`]: the analytic solution for the common 6-DoF leg (three hip axes through one
//!   point, a knee, two ankle axes through one point), by Paden–Kahan subproblems on the
//!   leg's screw axes; all branches are enumerated and the one within limits nearest the
//!   given configuration wins. It uses the [`ClosedFormLeg`] each leg prepares when built.
//! - [`DampedLeastSquares`]: Levenberg–Marquardt-damped least squares on the geometric
//!   Jacobian (nalgebra's Cholesky), for any chain: the solution within limits nearest the
//!   seed, on the seed's side of the knee's straight-leg singularity (bent when the seed is
//!   straight), from any sole offset.
//! - [`AutoIk`] (the default): closed form when the leg has that structure, else DLS.
//!
//! Every solver reads the configuration `q` for the seed (the branch to stay near, or the
//! starting point) and for held joints, and on success overwrites only the leg's free joints.
//! On error `q` is left unchanged.

mod closed_form;
mod dls;
mod knee;
mod polish;
mod report;
mod subproblems;

pub use closed_form::{ClosedForm, ClosedFormLeg};
pub use dls::DampedLeastSquares;
pub use report::{IkMethod, IkReport};

use nalgebra::{DVector, Isometry3};

use self::polish::Problem;
use crate::error::{KinematicsError, NotClosedForm, Result};
use crate::leg::Leg;
use crate::model::{Robot, check_pose};

/// One leg IK problem with its inputs validated: a leg of `robot` (built for it), and the sole
/// frame's target in the root link's frame. Made by [`IkGoal::new`], so that a solver's
/// [`LegIk::solve_goal`] need not check anything again.
#[derive(Debug, Clone, Copy)]
pub struct IkGoal<'a> {
    robot: &'a Robot,
    leg: &'a Leg,
    target: Isometry3<f64>,
}

impl<'a> IkGoal<'a> {
    /// Checks that `q` fits `robot` and is finite, that `target` is finite and that `leg` was
    /// built for `robot`.
    pub fn new(
        robot: &'a Robot,
        leg: &'a Leg,
        target: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<Self> {
        robot.check_vector("configuration", q)?;
        check_pose("sole target", target)?;
        leg.chain.check_robot(robot)?;
        Ok(Self {
            robot,
            leg,
            target: *target,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &'a Robot {
        self.robot
    }

    /// The leg.
    pub fn leg(&self) -> &'a Leg {
        self.leg
    }

    /// The sole frame's target in the root link's frame.
    pub fn target(&self) -> &Isometry3<f64> {
        &self.target
    }

    /// The problem as the crate's solvers take it.
    fn problem(&self) -> Problem<'_> {
        Problem {
            robot: self.robot,
            chain: &self.leg.chain,
            target: &self.target,
        }
    }
}

/// A leg IK solver.
pub trait LegIk {
    /// Solves `goal` from the seed in `q` (which [`IkGoal::new`] checked). Writes the leg's free
    /// joints into `q` on success.
    fn solve_goal(&self, goal: &IkGoal<'_>, q: &mut DVector<f64>) -> Result<IkReport>;

    /// Solves for the sole frame at `target`, given in the root link's frame. Writes the leg's
    /// free joints into `q` on success.
    fn solve_local(
        &self,
        robot: &Robot,
        leg: &Leg,
        target: &Isometry3<f64>,
        q: &mut DVector<f64>,
    ) -> Result<IkReport> {
        self.solve_goal(&IkGoal::new(robot, leg, target, q)?, q)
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
    fn solve_goal(&self, goal: &IkGoal<'_>, q: &mut DVector<f64>) -> Result<IkReport> {
        let prepared = goal.leg.closed_form_at(goal.robot, q);
        let solver =
            prepared
                .as_ref()
                .as_ref()
                .map_err(|reason| KinematicsError::NotClosedForm {
                    leg: goal.leg.chain.name.clone(),
                    reason: reason.clone(),
                })?;
        solver.solve_problem(&goal.problem(), q)
    }
}

/// Solves with this prepared solver when it was prepared for the goal's leg at the held values
/// in `q`; otherwise as [`ClosedForm`] does.
impl LegIk for ClosedFormLeg {
    fn solve_goal(&self, goal: &IkGoal<'_>, q: &mut DVector<f64>) -> Result<IkReport> {
        if self.prepared_for(&goal.leg.chain, q) {
            self.solve_problem(&goal.problem(), q)
        } else {
            ClosedForm.solve_goal(goal, q)
        }
    }
}

impl LegIk for DampedLeastSquares {
    fn solve_goal(&self, goal: &IkGoal<'_>, q: &mut DVector<f64>) -> Result<IkReport> {
        self.solve_problem(&goal.problem(), q)
    }
}

/// Closed form where the leg allows it, damped least squares elsewhere.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AutoIk {
    /// Settings of the fallback solver.
    pub dls: DampedLeastSquares,
}

impl LegIk for AutoIk {
    fn solve_goal(&self, goal: &IkGoal<'_>, q: &mut DVector<f64>) -> Result<IkReport> {
        match goal.leg.closed_form_at(goal.robot, q).as_ref() {
            Ok(solver) => solver.solve_problem(&goal.problem(), q),
            Err(_) => self.dls.solve_problem(&goal.problem(), q),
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
