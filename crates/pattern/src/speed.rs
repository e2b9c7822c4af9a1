//! Joint speed limits, tested as `wrenchwalk check` tests them: the speed of a joint between
//! two consecutive samples is `|q[k+1] − q[k]| / (t[k+1] − t[k])` (a forward difference of
//! the written samples), and it must not exceed the URDF's `velocity` (no tolerance). The
//! generator slows a phase down until every such speed is within [`SPEED_ACCEPT`] of its
//! limit, aiming at [`SPEED_TARGET`] of it.

use nalgebra::DVector;
use wrenchwalk_kinematics::{Joint, Robot};

/// A phase is accepted when no joint moves faster than this fraction of its limit: the
/// 1e-6 left absorbs the round-off of the times (`t[k+1] − t[k]` of accumulated times
/// differs from the step by ~1e-12 relative), so that `check`, which allows nothing, passes.
pub(crate) const SPEED_ACCEPT: f64 = 1.0 - 1e-6;

/// A phase slowed down for a joint's speed is replanned for this fraction of the limit: the
/// margin covers what the slowing estimate misses (a slower transfer brakes later, a longer
/// swing is sampled on another grid).
pub(crate) const SPEED_TARGET: f64 = 0.97;

/// How many times one phase is replanned slower before the generator gives up.
pub(crate) const SPEED_RETRIES: usize = 12;

/// `(dof, joint name, limit)` of every degree of freedom of `robot` whose joint has a positive,
/// finite `limit` (a velocity or an effort limit, say): a URDF's 0 means "not given".
pub(crate) fn dof_limits(
    robot: &Robot,
    limit: impl Fn(&Joint) -> Option<f64>,
) -> Vec<(usize, String, f64)> {
    robot
        .dof_names()
        .enumerate()
        .filter_map(|(dof, name)| {
            let l = limit(robot.dof_joint(dof)?)?;
            (l > 0.0 && l.is_finite()).then(|| (dof, name.to_string(), l))
        })
        .collect()
}

/// The robot's joint speed limits, by degree of freedom.
#[derive(Debug, Clone)]
pub(crate) struct SpeedLimits {
    /// `(dof, joint name, limit)` of every degree of freedom with a URDF velocity limit.
    limits: Vec<(usize, String, f64)>,
}

/// The joint that moves fastest against its limit over one step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Excess {
    /// The joint's URDF name.
    pub joint: String,
    /// Its speed over the step, rad/s (or m/s).
    pub rate: f64,
    /// Its URDF velocity limit.
    pub limit: f64,
    /// The index of the step's later sample in the sequence tested.
    pub sample: usize,
}

impl Excess {
    /// `rate / limit`.
    pub(crate) fn ratio(&self) -> f64 {
        self.rate / self.limit
    }
}

impl SpeedLimits {
    /// The limits of `robot`'s joints.
    pub(crate) fn of(robot: &Robot) -> Self {
        Self {
            limits: dof_limits(robot, |j| j.velocity_limit),
        }
    }

    /// The fastest joint (relative to its limit) over the step from `a` to `b` lasting `dt`.
    pub(crate) fn step(&self, a: &DVector<f64>, b: &DVector<f64>, dt: f64) -> Option<Excess> {
        if !(dt > 0.0) {
            return None;
        }
        let mut worst: Option<Excess> = None;
        for (dof, name, limit) in &self.limits {
            let rate = (b[*dof] - a[*dof]).abs() / dt;
            if worst.as_ref().is_none_or(|w| rate / limit > w.ratio()) {
                worst = Some(Excess {
                    joint: name.clone(),
                    rate,
                    limit: *limit,
                    sample: 0,
                });
            }
        }
        worst
    }

    /// Over the steps of `qs` (each configuration with the time since the one before; the
    /// first's is ignored): the fastest joint of every step, as `(step index, excess)`.
    pub(crate) fn steps<'q>(
        &self,
        qs: impl IntoIterator<Item = (&'q DVector<f64>, f64)>,
    ) -> Vec<Excess> {
        let mut out = Vec::new();
        let mut previous: Option<&DVector<f64>> = None;
        for (i, (q, dt)) in qs.into_iter().enumerate() {
            if let Some(a) = previous
                && let Some(e) = self.step(a, q, dt)
            {
                out.push(Excess { sample: i, ..e });
            }
            previous = Some(q);
        }
        out
    }

    /// The worst of `excesses` when it is over [`SPEED_ACCEPT`] of its limit.
    pub(crate) fn over(excesses: &[Excess]) -> Option<&Excess> {
        excesses
            .iter()
            .filter(|e| e.ratio() > SPEED_ACCEPT)
            .max_by(|a, b| a.ratio().total_cmp(&b.ratio()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> SpeedLimits {
        SpeedLimits {
            limits: vec![(0, "a".into(), 2.0), (2, "c".into(), 1.0)],
        }
    }

    #[test]
    fn the_fastest_joint_is_the_one_nearest_its_limit_not_the_fastest() {
        let a = DVector::from_vec(vec![0.0, 0.0, 0.0]);
        // Joint a moves at 1.8/s (0.9 of 2), joint b (no limit) at 100/s, joint c at 0.95/s.
        let b = DVector::from_vec(vec![0.018, 1.0, -0.0095]);
        let e = limits().step(&a, &b, 0.01).unwrap();
        assert_eq!(e.joint, "c");
        assert!((e.rate - 0.95).abs() < 1e-12);
        assert!(SpeedLimits::over(&[e]).is_none());
    }

    #[test]
    fn over_picks_the_worst_step_past_the_limit() {
        let q = [0.0, 0.01, 0.0301, 0.0401].map(|x| DVector::from_vec(vec![x, 0.0, 0.0]));
        let steps = limits().steps(q.iter().map(|q| (q, 0.01)));
        assert_eq!(steps.len(), 3);
        let worst = SpeedLimits::over(&steps).unwrap();
        assert_eq!(worst.sample, 2);
        assert!((worst.rate - 2.01).abs() < 1e-9);
        // Just under the limit passes; at it, within round-off of the times, does not.
        let under = [0.0, 0.0199].map(|x| DVector::from_vec(vec![x, 0.0, 0.0]));
        assert!(SpeedLimits::over(&limits().steps(under.iter().map(|q| (q, 0.01)))).is_none());
        let at = [0.0, 0.02].map(|x| DVector::from_vec(vec![x, 0.0, 0.0]));
        assert!(SpeedLimits::over(&limits().steps(at.iter().map(|q| (q, 0.01)))).is_some());
    }
}
