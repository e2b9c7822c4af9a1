//! Legs: the chain of joints from the root (pelvis) link to a sole link, and its sole frame.
//!
//! **Sole frame convention.** A leg's sole frame sits at the centre of the sole's bottom face,
//! with z along the sole's outward normal (up when standing on flat ground) and x toward the
//! toe. By default it is the frame of the sole link itself; a [`LegSpec::sole_offset`] places
//! it elsewhere on that link for URDFs whose foot link frame is at the ankle.

use std::borrow::Cow;

use nalgebra::{DVector, Isometry3};

use crate::chain::Chain;
use crate::error::{KinematicsError, NotClosedForm, Result};
use crate::ik::ClosedFormLeg;
use crate::model::{Robot, check_pose};

/// Link names tried, in order, for the left sole when no [`LegSpec`] is given.
pub const LEFT_SOLE_NAMES: &[&str] = &[
    "l_sole",
    "left_sole",
    "l_sole_link",
    "left_sole_link",
    "l_foot",
    "left_foot",
    "l_foot_link",
    "left_foot_link",
    "leftfoot",
    "l_ankle",
    "left_ankle",
];

/// Link names tried, in order, for the right sole when no [`LegSpec`] is given.
pub const RIGHT_SOLE_NAMES: &[&str] = &[
    "r_sole",
    "right_sole",
    "r_sole_link",
    "right_sole_link",
    "r_foot",
    "right_foot",
    "r_foot_link",
    "right_foot_link",
    "rightfoot",
    "r_ankle",
    "right_ankle",
];

/// What a leg is, by name: its sole link, where the sole frame is on it, and which joints of
/// the chain are held at their given value rather than solved for.
#[derive(Debug, Clone, PartialEq)]
pub struct LegSpec {
    /// The leg's name, used in errors (e.g. `"left"`).
    pub name: String,
    /// The URDF link at the end of the chain.
    pub sole_link: String,
    /// Pose of the sole frame in the sole link's frame (identity when the link frame already
    /// follows the sole convention).
    pub sole_offset: Isometry3<f64>,
    /// Joints of the chain that IK leaves at the value found in the configuration.
    pub held_joints: Vec<String>,
}

impl LegSpec {
    /// A leg ending at `sole_link`, whose frame is the sole frame; all joints solved.
    pub fn new(name: impl Into<String>, sole_link: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            sole_link: sole_link.into(),
            sole_offset: Isometry3::identity(),
            held_joints: Vec::new(),
        }
    }

    /// Places the sole frame at `offset` in the sole link's frame.
    pub fn with_sole_offset(mut self, offset: Isometry3<f64>) -> Self {
        self.sole_offset = offset;
        self
    }

    /// Holds `joint` at its given value during IK.
    pub fn holding(mut self, joint: impl Into<String>) -> Self {
        self.held_joints.push(joint.into());
        self
    }
}

/// A leg resolved against a robot: indices of its chain, the joints IK solves for, and the
/// sole frame. Built by [`Robot::leg`].
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    pub(crate) chain: Chain,
    /// The closed-form solver prepared once here rather than on every solve, with every value
    /// of [`Chain::held_dofs`] at zero (or why the leg has no closed form there).
    pub(crate) closed_form: std::result::Result<ClosedFormLeg, NotClosedForm>,
}

impl Robot {
    /// Resolves a leg specification against this robot.
    pub fn leg(&self, spec: &LegSpec) -> Result<Leg> {
        check_pose("sole offset", &spec.sole_offset)?;
        let invalid = |reason: String| KinematicsError::InvalidLeg {
            leg: spec.name.clone(),
            reason,
        };
        let sole_link = self.link_index(&spec.sole_link)?;
        if sole_link == 0 {
            return Err(invalid(format!(
                "sole link `{}` is the root link",
                spec.sole_link
            )));
        }
        let chain = self.chain_to(sole_link);
        let mut held = Vec::new();
        for h in &spec.held_joints {
            let Some(j) = self.joint_index(h).filter(|j| chain.contains(j)) else {
                return Err(invalid(format!("held joint `{h}` is not on the chain")));
            };
            held.push(j);
        }
        let free: Vec<usize> = chain
            .iter()
            .copied()
            .filter(|&j| self.joints[j].dof.is_some() && !held.contains(&j))
            .collect();
        for &j in &chain {
            let Some(m) = self.joints[j].mimic else {
                continue;
            };
            if free.contains(&m.master) {
                return Err(invalid(format!(
                    "joint `{}` mimics `{}`, which IK solves for; hold one of them",
                    self.joints[j].name, self.joints[m.master].name
                )));
            }
        }
        if free.is_empty() {
            return Err(invalid("no joint to solve for".to_owned()));
        }
        let held_dofs: Vec<usize> = chain
            .iter()
            .filter(|j| !free.contains(j))
            .filter_map(|&j| {
                let joint = &self.joints[j];
                joint
                    .dof
                    .or_else(|| joint.mimic.and_then(|m| self.joints[m.master].dof))
            })
            .collect();
        let chain = Chain {
            name: spec.name.clone(),
            sole_link,
            sole_offset: spec.sole_offset,
            joints: chain,
            free,
            held_dofs,
        };
        let closed_form = ClosedFormLeg::prepare(self, &chain, &self.zero_configuration());
        Ok(Leg { chain, closed_form })
    }

    /// The two legs' specifications by common sole-link names ([`LEFT_SOLE_NAMES`],
    /// [`RIGHT_SOLE_NAMES`], compared without case): `[left, right]`.
    pub fn default_leg_specs(&self) -> Result<[LegSpec; 2]> {
        let find = |side: &str, names: &[&str]| {
            names
                .iter()
                .find_map(|n| {
                    self.links
                        .iter()
                        .find(|l| l.name.eq_ignore_ascii_case(n))
                        .map(|l| LegSpec::new(side, l.name.clone()))
                })
                .ok_or_else(|| KinematicsError::NoDefaultSole {
                    side: side.to_owned(),
                    tried: names.iter().map(|s| (*s).to_owned()).collect(),
                })
        };
        Ok([
            find("left", LEFT_SOLE_NAMES)?,
            find("right", RIGHT_SOLE_NAMES)?,
        ])
    }

    /// The two legs found by [`Robot::default_leg_specs`]: `[left, right]`.
    pub fn default_legs(&self) -> Result<[Leg; 2]> {
        let [l, r] = self.default_leg_specs()?;
        Ok([self.leg(&l)?, self.leg(&r)?])
    }
}

impl Leg {
    /// The leg's name.
    pub fn name(&self) -> &str {
        &self.chain.name
    }

    /// Index of the sole link.
    pub fn sole_link(&self) -> usize {
        self.chain.sole_link
    }

    /// Pose of the sole frame in the sole link's frame.
    pub fn sole_offset(&self) -> &Isometry3<f64> {
        &self.chain.sole_offset
    }

    /// All joints from the root to the sole link (fixed ones included), root side first.
    pub fn chain(&self) -> &[usize] {
        &self.chain.joints
    }

    /// The joints IK solves for (indices into [`Robot::joints`]), root side first.
    pub fn free_joints(&self) -> &[usize] {
        &self.chain.free
    }

    /// Configuration indices of the joints IK solves for.
    pub fn free_dofs(&self, robot: &Robot) -> Vec<usize> {
        self.chain.free_dofs(robot)
    }

    /// Why the closed-form IK does not cover this leg, or `None` when it does (legs it does
    /// not cover are solved by damped least squares).
    pub fn closed_form_gap(&self) -> Option<&NotClosedForm> {
        self.closed_form.as_ref().err()
    }

    /// Names of the joints IK solves for.
    pub fn free_joint_names<'a>(&self, robot: &'a Robot) -> Vec<&'a str> {
        self.chain
            .free
            .iter()
            .map(|&j| robot.joints[j].name.as_str())
            .collect()
    }

    /// The sole frame's pose in the world for root (pelvis) pose `pelvis` and configuration `q`.
    pub fn sole_pose(
        &self,
        robot: &Robot,
        pelvis: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<Isometry3<f64>> {
        check_pose("pelvis pose", pelvis)?;
        robot.check_vector("configuration", q)?;
        self.chain.check_robot(robot)?;
        Ok(pelvis * self.chain.state(robot, q).sole)
    }

    /// The closed-form solver for the held values in `q` (already checked): the one prepared
    /// when the leg was built while those values are the ones it was prepared at (the usual
    /// case: no held joints), else prepared afresh.
    pub(crate) fn closed_form_at(
        &self,
        robot: &Robot,
        q: &DVector<f64>,
    ) -> Cow<'_, std::result::Result<ClosedFormLeg, NotClosedForm>> {
        if self.chain.held_dofs.iter().all(|&d| q[d] == 0.0) {
            Cow::Borrowed(&self.closed_form)
        } else {
            Cow::Owned(ClosedFormLeg::prepare(robot, &self.chain, q))
        }
    }
}
