//! What a replay found: whether and why the robot fell, how far the feet slipped, how closely
//! the simulated CoM followed the plan, and what it cost.

use std::fmt;

use nalgebra::{Isometry3, Vector3};

use crate::foot_model::FootCollision;

/// Why a replay counts as a fall.
#[derive(Debug, Clone, PartialEq)]
pub enum FallReason {
    /// The pelvis tilted from its planned orientation by `angle` rad (over the threshold).
    Tilt {
        /// The tilt, rad.
        angle: f64,
    },
    /// The pelvis sank `drop` m below its planned height (over the threshold).
    PelvisLow {
        /// The drop, m.
        drop: f64,
    },
    /// A link that is not part of a foot touched the terrain.
    BodyContact {
        /// The link's name.
        link: String,
    },
}

impl fmt::Display for FallReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FallReason::Tilt { angle } => write!(
                f,
                "pelvis tilted {:.1}° from its planned orientation",
                angle.to_degrees()
            ),
            FallReason::PelvisLow { drop } => {
                write!(f, "pelvis {:.3} m below its planned height", drop)
            }
            FallReason::BodyContact { link } => write!(f, "link `{link}` touched the terrain"),
        }
    }
}

/// A fall: when (reference time, s) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Fall {
    /// Reference time of the fall, s.
    pub time: f64,
    /// What crossed its threshold.
    pub reason: FallReason,
}

/// Per-axis deviation of one trajectory from another: largest absolute and root-mean-square.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// Largest |difference| per axis (x, y, z), m.
    pub max: Vector3<f64>,
    /// Root-mean-square difference per axis, m.
    pub rms: Vector3<f64>,
}

impl Deviation {
    /// The deviation of `a` from `b`, sample by sample (zero for no samples).
    pub fn between<'a>(pairs: impl Iterator<Item = (&'a Vector3<f64>, &'a Vector3<f64>)>) -> Self {
        let (mut max, mut sum, mut n) = (Vector3::zeros(), Vector3::zeros(), 0usize);
        for (a, b) in pairs {
            let d = (a - b).abs();
            max = max.sup(&d);
            sum += d.component_mul(&d);
            n += 1;
        }
        let rms = if n == 0 {
            Vector3::zeros()
        } else {
            (sum / n as f64).map(f64::sqrt)
        };
        Self { max, rms }
    }
}

/// How far a foot slid while it was in support.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootSlip {
    /// Largest horizontal distance of the sole frame from where it was at touch-down, m.
    pub max: f64,
    /// Largest rotation of the sole about the vertical since touch-down, rad.
    pub max_yaw: f64,
    /// Number of support phases (touch-downs, the start counted as one).
    pub supports: usize,
    /// The support phase in which the largest slip was measured (1 = the first; 0 when the
    /// foot never moved), so that a slip can be traced to a step of the plan.
    pub worst_support: usize,
    /// Reference time at which the largest slip was measured, s (0 when the foot never moved).
    pub time: f64,
}

/// A swinging foot touching the terrain again, after it had left it, before its planned
/// landing (a toe or heel catching a rim or a slope, or an early landing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingStrike {
    /// Reference time of the contact, s.
    pub time: f64,
    /// How long before the foot's planned landing, s (infinite when it was not to land again).
    pub lead: f64,
}

/// The largest joint tracking error seen.
#[derive(Debug, Clone, PartialEq)]
pub struct JointError {
    /// The joint.
    pub joint: String,
    /// |commanded − simulated|, rad (m for prismatic joints).
    pub error: f64,
    /// Reference time, s.
    pub time: f64,
}

/// The largest torque (force) a joint's servo asked for, against the joint's effort limit.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTorque {
    /// The joint.
    pub joint: String,
    /// Largest |k (q* − q) + d (q̇* − q̇)| seen after a step, N·m (N for prismatic joints):
    /// what the servo law demands, before any [`crate::SimSettings::max_torque`] cap.
    pub torque: f64,
    /// Reference time, s.
    pub time: f64,
    /// The URDF's effort limit, when it gives one.
    pub effort_limit: Option<f64>,
}

/// The state at one reference sample.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedSample {
    /// Reference time, s.
    pub t: f64,
    /// The reference's planned CoM.
    pub planned_com: Vector3<f64>,
    /// The whole-body CoM of the commanded joint angles at the planned pelvis pose (forward
    /// kinematics): what perfect joint tracking with the pelvis on plan would give.
    pub commanded_com: Vector3<f64>,
    /// The whole-body CoM of the simulated link poses.
    pub simulated_com: Vector3<f64>,
    /// The simulated pelvis pose.
    pub simulated_pelvis: Isometry3<f64>,
    /// The left and right sole poses, simulated.
    pub simulated_soles: [Isometry3<f64>; 2],
}

/// The outcome of [`crate::replay`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayReport {
    /// `None` when the robot stayed up to the end (hold time included).
    pub fell: Option<Fall>,
    /// One entry per reference sample reached (all of them unless it fell).
    pub samples: Vec<TrackedSample>,
    /// Simulated CoM against the planned CoM.
    pub com_vs_plan: Deviation,
    /// Simulated CoM against the commanded joint angles' CoM.
    pub com_vs_commanded: Deviation,
    /// Planned CoM against the commanded joint angles' CoM: how far the plan's CoM model is
    /// from the robot's whole-body CoM, with no simulation involved.
    pub plan_vs_commanded: Deviation,
    /// Foot slip, left and right.
    pub slip: [FootSlip; 2],
    /// Per foot, the swing contact with the terrain longest before the planned landing, if
    /// the foot touched the terrain while swinging.
    pub swing_strikes: [Option<SwingStrike>; 2],
    /// The largest joint tracking error (after the settle time).
    pub max_joint_error: Option<JointError>,
    /// Per servoed joint, the largest torque its servo demanded (after the settle time).
    pub peak_torques: Vec<JointTorque>,
    /// How the stabiliser's commands held (none: played open loop).
    pub stabiliser: Option<crate::stabiliser::StabiliserSummary>,
    /// Simulated time, s (settle and hold included).
    pub simulated_time: f64,
    /// Physics steps taken.
    pub steps: usize,
    /// Wall-clock time the simulation took, s.
    pub wall_time: f64,
    /// How each foot (left, right) collided: its URDF primitives, or the sole rectangle it fell
    /// back to.
    pub feet: [FootCollision; 2],
    /// The vertical shift of the planned start that put the lowest foot collision point on the
    /// terrain, m (positive: raised); zero when the feet's collision bottoms are their soles.
    pub start_lift: f64,
    /// Links other than the feet whose collision meshes are not simulated (no
    /// [`crate::SimSettings::meshes`], or a format other than STL and OBJ): they cannot touch
    /// the terrain, so a fall on them shows only as the pelvis's tilt or drop.
    pub meshes_left_out: Vec<String>,
}

impl ReplayReport {
    /// Simulated seconds per wall-clock second.
    pub fn real_time_factor(&self) -> f64 {
        if self.wall_time > 0.0 {
            self.simulated_time / self.wall_time
        } else {
            f64::INFINITY
        }
    }

    /// The larger of the two feet's slips, m.
    pub fn max_slip(&self) -> f64 {
        self.slip[0].max.max(self.slip[1].max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deviation_per_axis() {
        let a = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(-1.0, 2.0, 0.0)];
        let b = [Vector3::zeros(), Vector3::zeros()];
        let d = Deviation::between(a.iter().zip(b.iter()));
        assert_eq!(d.max, Vector3::new(1.0, 2.0, 0.0));
        assert!((d.rms - Vector3::new(1.0, 2f64.sqrt(), 0.0)).norm() < 1e-15);
        let none = Deviation::between(std::iter::empty());
        assert_eq!(none.max, Vector3::zeros());
    }
}
