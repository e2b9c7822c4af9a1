//! The swing (Algorithm 1, line 5): the CoM held over the support foot while the other foot
//! lifts off along its surface normal, travels through the air above the terrain, and sets down
//! along the new surface's normal.
//!
//! **Soft landing.** The descent stops [`SwingPath::landing_height`] above the foothold, at
//! rest, and the last of it is a separate, slow set-down whose speed never exceeds the gait's
//! landing speed. A foot that meets its foothold early (the stance leg crept a few millimetres,
//! a servo lagged) then strikes at that speed at most, not at the descent's full speed; and
//! since the CoM is held over the support foot throughout, the early contact only adds support.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_terrain::{Surface, Terrain};

use crate::error::PatternError;

/// The peak speed of [`smoothstep`] over a unit move in unit time (at its middle): 15/8. A
/// set-down of height `h` at peak speed `v` takes `SMOOTHSTEP_PEAK_SPEED · h / v`.
pub const SMOOTHSTEP_PEAK_SPEED: f64 = 1.875;

/// Quintic smoothstep: 0 → 1 with zero velocity and acceleration at both ends.
pub fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

/// A swing-foot path from sole pose `from` to sole pose `to`: lift by `lift` along the start
/// normal (first quarter), travel (middle half) with a bump that clears `apex` (a world height
/// the sole must pass above), descend along the target normal to `landing_height` above it
/// (last quarter), each stage from rest to rest. With a `landing_fraction` the stages share
/// the first `1 − landing_fraction` of the progress and the set-down from `landing_height`
/// takes the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingPath {
    /// Start sole pose.
    pub from: Isometry3<f64>,
    /// Target sole pose.
    pub to: Isometry3<f64>,
    /// Lift along the normals at both ends, m.
    pub lift: f64,
    /// Extra height of the travel bump at its middle, m.
    pub bump: f64,
    /// Height above the target, along its normal, from which the sole sets down on its own
    /// (at most `lift`), m; unused when `landing_fraction` is 0.
    pub landing_height: f64,
    /// Fraction of the progress the set-down takes, the last part of `[0, 1]` (0: none;
    /// at most 0.9).
    pub landing_fraction: f64,
}

impl SwingPath {
    /// The sole pose at progress `tau ∈ [0, 1]`.
    pub fn at(&self, tau: f64) -> Isometry3<f64> {
        let n0 = self.from.rotation * Vector3::z();
        let n1 = self.to.rotation * Vector3::z();
        let up0 = self.from.translation.vector + self.lift * n0;
        let up1 = self.to.translation.vector + self.lift * n1;
        let landing = self.landing_fraction.clamp(0.0, 0.9);
        let height = if landing > 0.0 {
            self.landing_height.clamp(0.0, self.lift.max(0.0))
        } else {
            0.0
        };
        if landing > 0.0 && tau >= 1.0 - landing {
            let s = smoothstep((tau - (1.0 - landing)) / landing);
            let p = self.to.translation.vector + (1.0 - s) * height * n1;
            return Isometry3::from_parts(Translation3::from(p), self.to.rotation);
        }
        let tau = tau / (1.0 - landing);
        if tau <= 0.25 {
            let s = smoothstep(tau / 0.25);
            let p = self.from.translation.vector + s * self.lift * n0;
            Isometry3::from_parts(Translation3::from(p), self.from.rotation)
        } else if tau >= 0.75 {
            let s = smoothstep((tau - 0.75) / 0.25);
            let p = up1 - s * (self.lift - height) * n1;
            Isometry3::from_parts(Translation3::from(p), self.to.rotation)
        } else {
            let u = (tau - 0.25) / 0.5;
            let s = smoothstep(u);
            // 64 u³ (1 − u)³ peaks at 1 for u = ½ with zero slope at both ends.
            let bump = 64.0 * (u * (1.0 - u)).powi(3) * self.bump;
            let p = up0 + s * (up1 - up0) + Vector3::new(0.0, 0.0, bump);
            let r: UnitQuaternion<f64> = self.from.rotation.slerp(&self.to.rotation, s);
            Isometry3::from_parts(Translation3::from(p), r)
        }
    }
}

/// Plans the swing path over `terrain`: lift `lift`, and a bump high enough that the sole's
/// box (half extents `half`) stays at least `margin` above the terrain along the way.
pub fn plan_swing(
    terrain: &Terrain,
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    lift: f64,
    half: &Vector3<f64>,
    margin: f64,
) -> Result<SwingPath, PatternError> {
    // Highest terrain under the straight line between the two soles, widened by the sole.
    let (a, b) = (from.translation.vector, to.translation.vector);
    let reach = half.x.max(half.y);
    let mut highest = f64::NEG_INFINITY;
    for i in 0..=40 {
        let p = a + (b - a) * (i as f64 / 40.0);
        for (dx, dy) in [
            (0.0, 0.0),
            (reach, 0.0),
            (-reach, 0.0),
            (0.0, reach),
            (0.0, -reach),
        ] {
            if let Some(h) = terrain.height_at(p.x + dx, p.y + dy) {
                highest = highest.max(h);
            }
        }
    }
    let base = a.z.max(b.z) + lift;
    let mut bump = (highest + lift - base).max(0.0) + 0.5 * lift;
    for _ in 0..8 {
        let path = SwingPath {
            from: *from,
            to: *to,
            lift,
            bump,
            landing_height: 0.0,
            landing_fraction: 0.0,
        };
        // Lift-off and touch-down move along the foothold's own normal; check the rest of the
        // path, from where the sole is well off its foothold (τ = 0.15: 68 % of the lift).
        let poses: Vec<Isometry3<f64>> = (0..=40)
            .map(|i| box_pose(&path.at(0.15 + 0.7 * i as f64 / 40.0), half))
            .collect();
        let clearance = terrain.clearance(&poses, half)?;
        if clearance.is_clear(margin) {
            return Ok(path);
        }
        bump += lift.max(0.02);
    }
    Err(PatternError::Infeasible {
        message: "no swing path clears the terrain (bump raised 8 times)".into(),
    })
}

/// The sole's box centre: half its height above the sole frame, along the sole normal.
pub(crate) fn box_pose(sole: &Isometry3<f64>, half: &Vector3<f64>) -> Isometry3<f64> {
    sole * Isometry3::translation(0.0, 0.0, half.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_starts_and_ends_on_the_soles_and_is_continuous() {
        let from = Isometry3::translation(0.0, 0.1, 0.0);
        let to = Isometry3::from_parts(
            Translation3::new(0.3, 0.1, 0.1),
            UnitQuaternion::from_euler_angles(0.0, 0.2, 0.1),
        );
        let path = SwingPath {
            from,
            to,
            lift: 0.04,
            bump: 0.05,
            landing_height: 0.01,
            landing_fraction: 0.2,
        };
        assert!((path.at(0.0).translation.vector - from.translation.vector).norm() < 1e-12);
        assert!((path.at(1.0).translation.vector - to.translation.vector).norm() < 1e-12);
        assert!(path.at(1.0).rotation.angle_to(&to.rotation) < 1e-12);
        let mut prev = path.at(0.0);
        for i in 1..=1000 {
            let p = path.at(i as f64 / 1000.0);
            assert!((p.translation.vector - prev.translation.vector).norm() < 2e-3);
            prev = p;
        }
    }

    /// The set-down's speed along the normal never exceeds its bound, `SMOOTHSTEP_PEAK_SPEED ·
    /// h / t_landing`, and it starts at rest `landing_height` above the target: the descent
    /// before it ends there, so no speed carries into the last centimetre.
    #[test]
    fn the_set_down_starts_at_rest_and_its_speed_is_bounded() {
        let to = Isometry3::from_parts(
            Translation3::new(0.3, 0.1, 0.1),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
        );
        let (height, fraction, duration) = (0.01, 0.2, 1.0);
        let path = SwingPath {
            from: Isometry3::translation(0.0, 0.1, 0.0),
            to,
            lift: 0.06,
            bump: 0.02,
            landing_height: height,
            landing_fraction: fraction,
        };
        let n1 = to.rotation * Vector3::z();
        let along = |tau: f64| (path.at(tau).translation.vector - to.translation.vector).dot(&n1);
        // Where the set-down begins, the sole is `height` above the target along its normal,
        // directly over it, and at rest (central difference).
        let start = path.at(1.0 - fraction).translation.vector;
        assert!((start - (to.translation.vector + height * n1)).norm() < 1e-12);
        let dtau = 1e-6;
        let speed_at =
            |tau: f64| (along(tau + dtau) - along(tau - dtau)).abs() / (2.0 * dtau) / duration;
        assert!(speed_at(1.0 - fraction) < 1e-6);
        let bound = SMOOTHSTEP_PEAK_SPEED * height / (fraction * duration);
        let mut peak: f64 = 0.0;
        for i in 1..2000 {
            let tau = 1.0 - fraction + fraction * i as f64 / 2000.0;
            let v = speed_at(tau.min(1.0 - dtau));
            peak = peak.max(v);
        }
        assert!(peak <= bound * (1.0 + 1e-6), "{peak} > {bound}");
        assert!(
            peak >= bound * 0.999,
            "the bound is attained at the middle: {peak} vs {bound}"
        );
        // Without a landing fraction the path is the three-stage one, landing height ignored.
        let plain = SwingPath {
            landing_fraction: 0.0,
            ..path
        };
        assert!((plain.at(1.0).translation.vector - to.translation.vector).norm() < 1e-12);
        assert!(
            (plain.at(0.875).translation.vector - to.translation.vector).dot(&n1)
                > 0.5 * 0.06 - 1e-12
        );
    }
}
