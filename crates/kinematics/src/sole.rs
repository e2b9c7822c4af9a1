//! A sole frame named the way a scenario names it: a link of the robot and, optionally, the
//! sole's pose in that link's frame (for URDFs without a link at the sole).

use std::fmt;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::error::Result;
use crate::leg::LegSpec;
use crate::model::Robot;

/// Where a sole frame is: on link `link`, at `offset` in that link's frame (identity: the
/// link's frame is the sole frame). The sole frame convention is [`crate::Leg`]'s: centre of
/// the sole's bottom face, x toward the toe, z along the outward normal.
#[derive(Debug, Clone, PartialEq)]
pub struct SoleFrame {
    /// The URDF link the sole is fixed to.
    pub link: String,
    /// Pose of the sole frame in the link's frame.
    pub offset: Isometry3<f64>,
}

impl SoleFrame {
    /// The frame of link `link` itself.
    pub fn link(link: impl Into<String>) -> Self {
        Self {
            link: link.into(),
            offset: Isometry3::identity(),
        }
    }

    /// The sole at `offset` in the frame of `link`.
    pub fn with_offset(link: impl Into<String>, offset: Isometry3<f64>) -> Self {
        Self {
            link: link.into(),
            offset,
        }
    }

    /// The sole at position `xyz` (m) and URDF-style roll-pitch-yaw `rpy` (rad, fixed axes
    /// x, y, z) in the frame of `link`.
    pub fn from_xyz_rpy(link: impl Into<String>, xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self::with_offset(
            link,
            Isometry3::from_parts(
                Translation3::new(xyz[0], xyz[1], xyz[2]),
                UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
            ),
        )
    }

    /// True when the sole frame is the link's own frame.
    pub fn is_link_frame(&self) -> bool {
        self.offset == Isometry3::identity()
    }

    /// The leg specification, named `leg`, that ends at this sole (no held joints).
    pub fn leg_spec(&self, leg: impl Into<String>) -> LegSpec {
        LegSpec::new(leg, self.link.clone()).with_sole_offset(self.offset)
    }

    /// The link's index in `robot` and the offset: the sole's world pose is
    /// `poses[index] * offset` for the link poses `poses` of [`Robot::forward_kinematics`].
    pub fn resolve(&self, robot: &Robot) -> Result<(usize, Isometry3<f64>)> {
        Ok((robot.link_index(&self.link)?, self.offset))
    }
}

impl From<&str> for SoleFrame {
    fn from(link: &str) -> Self {
        Self::link(link)
    }
}

impl From<String> for SoleFrame {
    fn from(link: String) -> Self {
        Self::link(link)
    }
}

impl fmt::Display for SoleFrame {
    /// `` `l_sole` ``, or `` `l_ankle` at xyz [0, 0, -0.05] m, rpy [0, 0, 0] rad ``.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`", self.link)?;
        if !self.is_link_frame() {
            // What rounds to zero prints as 0, never -0.
            let z = |v: f64| if v.abs() < 5e-5 { 0.0 } else { v };
            let t = self.offset.translation.vector.map(z);
            let (r, p, y) = self.offset.rotation.euler_angles();
            let (r, p, y) = (z(r), z(p), z(y));
            write!(
                f,
                " at xyz [{:.4}, {:.4}, {:.4}] m, rpy [{:.4}, {:.4}, {:.4}] rad",
                t.x, t.y, t.z, r, p, y
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_is_the_urdf_convention_and_display_names_the_offset() {
        let s = SoleFrame::from_xyz_rpy("foot", [0.1, 0.0, -0.05], [0.0, 0.0, 0.5]);
        let x = s.offset.rotation * nalgebra::Vector3::x();
        assert!((x - nalgebra::Vector3::new(0.5f64.cos(), 0.5f64.sin(), 0.0)).norm() < 1e-15);
        assert_eq!(SoleFrame::link("l_sole").to_string(), "`l_sole`");
        assert!(
            s.to_string()
                .starts_with("`foot` at xyz [0.1000, 0.0000, -0.0500] m")
        );
        assert!(!s.is_link_frame());
    }
}
