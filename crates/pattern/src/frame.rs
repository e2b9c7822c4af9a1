//! The frame the generator computes in: the world translated so that its origin is the centre
//! of the start stance. Positions far from the world origin (a terrain 10⁵ m out) then keep
//! their digits: the CoM tracking, the inverse kinematics and the cone queries work to ~1e-11 m,
//! finer than an `f64` resolves at 10⁵ m. The pattern is translated back at the end, so a
//! translated scenario gives the same walk translated.

use nalgebra::{Isometry3, Translation3, Vector2, Vector3};
use wrenchwalk_terrain::{Foothold, Placement};

use crate::domain::StaticDomain;
use crate::scenario::{ComHeight, Gait, PlacedPlan};
use crate::walk::Sample;

/// A translation of the world: local = world − `origin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LocalFrame {
    origin: Vector3<f64>,
}

impl LocalFrame {
    /// The frame centred between the two start soles of `plan`.
    pub(crate) fn at_start(plan: &PlacedPlan) -> Self {
        Self {
            origin: 0.5
                * (plan.start_left.pose.translation.vector
                    + plan.start_right.pose.translation.vector),
        }
    }

    /// `plan` in this frame.
    pub(crate) fn plan(&self, plan: &PlacedPlan) -> PlacedPlan {
        PlacedPlan {
            start_left: self.placement(&plan.start_left),
            start_right: self.placement(&plan.start_right),
            steps: plan
                .steps
                .iter()
                .map(|(foot, p)| (*foot, self.placement(p)))
                .collect(),
        }
    }

    fn placement(&self, p: &Placement) -> Placement {
        Placement {
            foothold: Foothold::new(
                p.foothold.x - self.origin.x,
                p.foothold.y - self.origin.y,
                p.foothold.yaw,
            ),
            pose: self.local_pose(&p.pose),
            ..*p
        }
    }

    /// `gait` in this frame: a constant CoM height is a world height.
    pub(crate) fn gait(&self, gait: &Gait) -> Gait {
        Gait {
            com_height: match gait.com_height {
                ComHeight::Constant(h) => ComHeight::Constant(h - self.origin.z),
                above => above,
            },
            ..*gait
        }
    }

    /// A height of this frame in the world.
    pub(crate) fn world_z(&self, z: f64) -> f64 {
        z + self.origin.z
    }

    /// A world pose in this frame.
    pub(crate) fn local_pose(&self, pose: &Isometry3<f64>) -> Isometry3<f64> {
        Translation3::from(-self.origin) * pose
    }

    /// A pose of this frame in the world.
    pub(crate) fn world_pose(&self, pose: &Isometry3<f64>) -> Isometry3<f64> {
        Translation3::from(self.origin) * pose
    }

    /// A sample computed in this frame, in the world.
    pub(crate) fn sample_to_world(&self, s: &mut Sample) {
        s.com.position += self.origin;
        s.pelvis = self.world_pose(&s.pelvis);
        s.soles = s.soles.map(|p| self.world_pose(&p));
    }

    /// A domain computed in this frame, in the world.
    pub(crate) fn domain_to_world(&self, d: &mut StaticDomain) {
        let o = Vector2::new(self.origin.x, self.origin.y);
        d.interior += o;
        d.center += o;
        for p in &mut d.polygon {
            *p += o;
        }
    }
}
