//! Centroidal angular momentum `L` of eq. (6) and its rate `L̇` (for `w_A = [0; L̇]`, eq. 5).
//!
//! `L = Σ_j m_j (c_j − p0) × ċ_j + R_j I_j R_jᵀ ω_j`, with `c_j` the world centre of mass of
//! link j, `p0` the whole-body centre of mass, `I_j` the link inertia about its own centre of
//! mass in link axes and `ω_j` its angular velocity. (The paper writes `p_j` for the link's
//! centre of mass and leaves the rotation of `I_j` into the world implicit.)

use nalgebra::{Isometry3, Vector3};

use crate::dynamics::RobotMotion;
use crate::error::{KinematicsError, Result};
use crate::model::Robot;
use crate::velocity::{RobotState, Twist};

impl Robot {
    /// The centroidal angular momentum `L` (kg m²/s, world axes, about the whole-body CoM).
    pub fn centroidal_angular_momentum(&self, state: RobotState<'_>) -> Result<Vector3<f64>> {
        let (poses, twists) = self.poses_and_twists(state)?;
        self.ensure_mass()?;
        let coms = self.link_coms(&poses);
        let p0 = self.com_from_link_coms(&coms);
        Ok(self.momentum_about(&poses, &twists, &coms, &p0))
    }

    /// `L` about `p0` (the whole-body CoM) from link poses, twists and world link CoMs already
    /// computed.
    pub(crate) fn momentum_about(
        &self,
        poses: &[Isometry3<f64>],
        twists: &[Twist],
        coms: &[Vector3<f64>],
        p0: &Vector3<f64>,
    ) -> Vector3<f64> {
        let mut l = Vector3::zeros();
        for (((link, pose), t), c) in self.links.iter().zip(poses).zip(twists).zip(coms) {
            let m = link.inertial.mass;
            let c_dot = t.point_velocity(&pose.translation.vector, c);
            let r = pose.rotation.to_rotation_matrix();
            let i_world = r.matrix() * link.inertial.inertia * r.matrix().transpose();
            l += m * (c - p0).cross(&c_dot) + i_world * t.angular;
        }
        l
    }

    /// The velocity of the whole-body centre of mass, m/s.
    pub fn com_velocity(&self, state: RobotState<'_>) -> Result<Vector3<f64>> {
        let (poses, twists) = self.poses_and_twists(state)?;
        self.com_from_poses(&poses)?;
        let coms = self.link_coms(&poses);
        let mut p = Vector3::zeros();
        for (((link, pose), t), c) in self.links.iter().zip(&poses).zip(&twists).zip(&coms) {
            p += link.inertial.mass * t.point_velocity(&pose.translation.vector, c);
        }
        Ok(p / self.total_mass)
    }

    /// The rate `L̇` of the centroidal angular momentum, from accelerations:
    /// `Σ m_j (c_j − p0) × c̈_j + R_j I_j R_jᵀ ω̇_j + ω_j × (R_j I_j R_jᵀ ω_j)`.
    ///
    /// `motion.root_acceleration` holds the acceleration of the root frame's origin and the
    /// root's angular acceleration (world). Use it where accelerations are known; along a
    /// sampled trajectory [`momentum_rates`] differences `L` instead.
    pub fn centroidal_angular_momentum_rate(&self, motion: &RobotMotion) -> Result<Vector3<f64>> {
        motion.check(self)?;
        let (poses, twists, acc) = self.link_motion_unchecked(motion);
        let p0 = self.com_from_poses(&poses)?;
        let coms = self.link_coms(&poses);
        let mut l_dot = Vector3::zeros();
        for (i, link) in self.links.iter().enumerate() {
            let (pose, t, a, c) = (&poses[i], &twists[i], &acc[i], &coms[i]);
            let s = c - pose.translation.vector;
            let c_ddot = a.linear + a.angular.cross(&s) + t.angular.cross(&t.angular.cross(&s));
            let r = pose.rotation.to_rotation_matrix();
            let i_world = r.matrix() * link.inertial.inertia * r.matrix().transpose();
            l_dot += link.inertial.mass * (c - p0).cross(&c_ddot)
                + i_world * a.angular
                + t.angular.cross(&(i_world * t.angular));
        }
        Ok(l_dot)
    }
}

/// `L̇` along a sampled trajectory by finite differences: second-order central differences
/// on the (possibly non-uniform) grid inside, second-order one-sided differences at the ends
/// (first order when there are only two samples).
///
/// `times` must be strictly increasing and finite, with one momentum per time.
pub fn momentum_rates(times: &[f64], momenta: &[Vector3<f64>]) -> Result<Vec<Vector3<f64>>> {
    let bad = |reason: String| Err(KinematicsError::InvalidTrajectory { reason });
    if times.len() != momenta.len() {
        return bad(format!(
            "{} times but {} momenta",
            times.len(),
            momenta.len()
        ));
    }
    let n = times.len();
    if n < 2 {
        return bad(format!("{n} samples; at least two are needed"));
    }
    if times.iter().any(|t| !t.is_finite())
        || momenta.iter().any(|l| !l.iter().all(|x| x.is_finite()))
    {
        return bad("a time or momentum is not finite".to_owned());
    }
    if let Some(k) = (1..n).find(|&k| times[k] <= times[k - 1]) {
        return bad(format!("times are not strictly increasing at sample {k}"));
    }
    if n == 2 {
        let d = (momenta[1] - momenta[0]) / (times[1] - times[0]);
        return Ok(vec![d, d]);
    }
    // Derivative at t_k of the parabola through three samples (a, b, c) at times (ta, tb, tc).
    let parabola = |t: f64,
                    ta: f64,
                    tb: f64,
                    tc: f64,
                    a: &Vector3<f64>,
                    b: &Vector3<f64>,
                    c: &Vector3<f64>| {
        let wa = (2.0 * t - tb - tc) / ((ta - tb) * (ta - tc));
        let wb = (2.0 * t - ta - tc) / ((tb - ta) * (tb - tc));
        let wc = (2.0 * t - ta - tb) / ((tc - ta) * (tc - tb));
        a * wa + b * wb + c * wc
    };
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let m = k.clamp(1, n - 2);
        out.push(parabola(
            times[k],
            times[m - 1],
            times[m],
            times[m + 1],
            &momenta[m - 1],
            &momenta[m],
            &momenta[m + 1],
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_of_a_quadratic_are_exact() {
        let times: Vec<f64> = vec![0.0, 0.1, 0.25, 0.3, 0.5];
        let l: Vec<Vector3<f64>> = times
            .iter()
            .map(|&t| Vector3::new(t * t, 3.0 * t - 1.0, -2.0 * t * t + t))
            .collect();
        let d = momentum_rates(&times, &l).unwrap();
        for (t, d) in times.iter().zip(&d) {
            let expect = Vector3::new(2.0 * t, 3.0, -4.0 * t + 1.0);
            assert!((d - expect).norm() < 1e-12, "{t}: {d} vs {expect}");
        }
    }

    #[test]
    fn rates_reject_bad_grids() {
        let l = vec![Vector3::zeros(); 3];
        assert!(momentum_rates(&[0.0, 0.0, 1.0], &l).is_err());
        assert!(momentum_rates(&[0.0, 1.0], &l).is_err());
        assert!(momentum_rates(&[0.0, f64::NAN, 1.0], &l).is_err());
        assert!(momentum_rates(&[0.0], &l[..1]).is_err());
    }
}
