//! The stance: which footholds the feet stand on, and what the walk needs of it (the soles'
//! poses, both feet's contacts, the CoM height the gait's rule gives).

use nalgebra::{Isometry3, Vector3};
use wrenchwalk_cone::Contact;

use crate::body::angle_diff;
use crate::scenario::Gait;
use crate::walk::FootholdRecord;

/// The footholds under the two feet, with what follows from them.
#[derive(Debug, Clone)]
pub(crate) struct Stance {
    /// The foothold (index into the pattern's footholds) under the left and right foot.
    pub on: [usize; 2],
    /// The left and right soles' poses.
    pub soles: [Isometry3<f64>; 2],
    /// Both feet's contacts, left then right.
    pub contacts: Vec<Contact>,
    /// The CoM height the gait's rule gives for these feet.
    pub height: f64,
}

impl Stance {
    /// The feet on footholds `on` of `footholds`.
    pub(crate) fn new(on: [usize; 2], footholds: &[FootholdRecord], gait: &Gait) -> Self {
        let soles = [
            footholds[on[0]].placement.pose,
            footholds[on[1]].placement.pose,
        ];
        Stance {
            on,
            soles,
            contacts: on
                .iter()
                .flat_map(|&i| footholds[i].contacts.iter().copied())
                .collect(),
            height: gait
                .com_height
                .for_stance(soles[0].translation.vector.z, soles[1].translation.vector.z),
        }
    }

    /// The same feet with the one on `side` (0 left, 1 right) moved to foothold `to`.
    pub(crate) fn stepping(
        &self,
        side: usize,
        to: usize,
        footholds: &[FootholdRecord],
        gait: &Gait,
    ) -> Self {
        let mut on = self.on;
        on[side] = to;
        Stance::new(on, footholds, gait)
    }

    /// The middle of the two soles' origins.
    pub(crate) fn mid(&self) -> Vector3<f64> {
        0.5 * (self.soles[0].translation.vector + self.soles[1].translation.vector)
    }

    /// The heading halfway between the soles'.
    pub(crate) fn yaw(&self) -> f64 {
        mean_yaw(sole_yaw(&self.soles[0]), sole_yaw(&self.soles[1]))
    }

    /// Both footholds, (left, right), as a sample records them.
    pub(crate) fn both(&self) -> (Option<usize>, Option<usize>) {
        (Some(self.on[0]), Some(self.on[1]))
    }

    /// The footholds with the foot on `side` lifted.
    pub(crate) fn lifting(&self, side: usize) -> (Option<usize>, Option<usize>) {
        let (mut left, mut right) = self.both();
        if side == 0 {
            left = None;
        } else {
            right = None;
        }
        (left, right)
    }
}

/// One step of the plan: the foot on `side` swings from stance `before` to stance `after`.
pub(crate) struct Step<'s> {
    /// The step's number, from 1 (0 is the start).
    pub number: usize,
    /// The swinging foot (0 left, 1 right).
    pub side: usize,
    /// The feet before the step.
    pub before: &'s Stance,
    /// The feet after it.
    pub after: Stance,
}

impl Step<'_> {
    /// The foothold the other foot stands on throughout.
    pub(crate) fn support(&self) -> usize {
        self.before.on[1 - self.side]
    }

    /// The foothold the swinging foot lands on.
    pub(crate) fn landing(&self) -> usize {
        self.after.on[self.side]
    }
}

/// The heading halfway from `a` to `b`, the short way round.
pub(crate) fn mean_yaw(a: f64, b: f64) -> f64 {
    a + 0.5 * angle_diff(b, a)
}

/// The heading of a sole: its x axis's, about the vertical.
pub(crate) fn sole_yaw(pose: &Isometry3<f64>) -> f64 {
    let x = pose.rotation * Vector3::x();
    x.y.atan2(x.x)
}
