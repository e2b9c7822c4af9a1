//! The motion of a sampled pattern at one sample: the pelvis' twist and acceleration and the
//! joints' rates and accelerations by finite differences over the samples, the way
//! `wrenchwalk check` differentiates a pattern file (three-point stencils on the possibly
//! non-uniform grid, one-sided at the ends).

use nalgebra::{DVector, Isometry3, Vector3};

use crate::dynamics::RobotMotion;
use crate::error::KinematicsError;
use crate::velocity::Twist;

/// The first and second derivative weights at `t[k]` of the parabola through three
/// neighbouring samples (the centred triple, or the first or last three at the ends): the
/// indices, first-derivative weights and second-derivative weights.
fn stencil(t: &[f64], k: usize) -> [(usize, f64, f64); 3] {
    let n = t.len();
    let c = k.clamp(1, n - 2);
    let (a, b) = (c - 1, c + 1);
    let (h0, h1) = (t[c] - t[a], t[b] - t[c]);
    let second = [
        2.0 / (h0 * (h0 + h1)),
        -2.0 / (h0 * h1),
        2.0 / (h1 * (h0 + h1)),
    ];
    let first = if k == a {
        [
            -(2.0 * h0 + h1) / (h0 * (h0 + h1)),
            (h0 + h1) / (h0 * h1),
            -h0 / (h1 * (h0 + h1)),
        ]
    } else if k == b {
        [
            h1 / (h0 * (h0 + h1)),
            -(h0 + h1) / (h0 * h1),
            (2.0 * h1 + h0) / (h1 * (h0 + h1)),
        ]
    } else {
        [
            -h1 / (h0 * (h0 + h1)),
            (h1 - h0) / (h0 * h1),
            h0 / (h1 * (h0 + h1)),
        ]
    };
    [
        (a, first[0], second[0]),
        (c, first[1], second[1]),
        (b, first[2], second[2]),
    ]
}

/// The robot's motion at sample `k` of a pattern: pose and joint angles as sampled, rates and
/// accelerations from the samples around it. The root's angular rates come from the rotation
/// vectors `log(R_i R_kᵀ)` of the neighbouring pelvis orientations relative to sample `k`'s
/// (world axes), whose first and second derivatives at `t_k` are `ω` and `ω̇`.
///
/// Errors: fewer than three samples, lengths that differ, `k` out of range, times that are not
/// finite and strictly increasing around `k`.
pub fn sampled_motion(
    times: &[f64],
    pelvis: &[Isometry3<f64>],
    qs: &[DVector<f64>],
    k: usize,
) -> Result<RobotMotion, KinematicsError> {
    let bad = |reason: String| KinematicsError::InvalidTrajectory { reason };
    let n = times.len();
    if pelvis.len() != n || qs.len() != n {
        return Err(bad(format!(
            "{n} times, {} pelvis poses and {} configurations: one each per sample",
            pelvis.len(),
            qs.len()
        )));
    }
    if n < 3 {
        return Err(bad(format!("{n} samples: differences need at least three")));
    }
    if k >= n {
        return Err(bad(format!("sample {k} of {n}")));
    }
    let weights = stencil(times, k);
    let (a, b) = (weights[0].0, weights[2].0);
    if !(times[a].is_finite()
        && times[b].is_finite()
        && times[a] < times[a + 1]
        && times[a + 1] < times[b])
    {
        return Err(bad(format!(
            "times around sample {k} are not finite and strictly increasing"
        )));
    }
    let dof = qs[k].len();
    if let Some(i) = (a..=b).find(|&i| qs[i].len() != dof) {
        return Err(bad(format!(
            "configuration {i} has {} entries, sample {k}'s has {dof}",
            qs[i].len()
        )));
    }
    Ok(combine(
        weights.map(|(i, first, second)| (&pelvis[i], &qs[i], first, second)),
        &pelvis[k],
        &qs[k],
    ))
}

/// The motion at the middle of three samples `(t, pelvis, q)`: as [`sampled_motion`] at an
/// interior sample, without copying the configurations around it. The caller checks that the
/// times are finite and strictly increasing and the configurations of one length (the answer
/// is not finite otherwise).
pub fn window_motion(window: [(f64, &Isometry3<f64>, &DVector<f64>); 3]) -> RobotMotion {
    let times = window.map(|(t, _, _)| t);
    let weights = stencil(&times, 1);
    combine(
        weights.map(|(i, first, second)| (window[i].1, window[i].2, first, second)),
        window[1].1,
        window[1].2,
    )
}

/// The motion at `(root, q)` from three samples with their first- and second-derivative
/// weights.
fn combine(
    terms: [(&Isometry3<f64>, &DVector<f64>, f64, f64); 3],
    root: &Isometry3<f64>,
    q: &DVector<f64>,
) -> RobotMotion {
    let dof = q.len();
    let mut twist = Twist::zero();
    let mut acceleration = Twist::zero();
    let mut qd = DVector::zeros(dof);
    let mut qdd = DVector::zeros(dof);
    for (pose, qi, first, second) in terms {
        let p = pose.translation.vector;
        let phi: Vector3<f64> = (pose.rotation * root.rotation.inverse()).scaled_axis();
        twist.linear += first * p;
        twist.angular += first * phi;
        acceleration.linear += second * p;
        acceleration.angular += second * phi;
        qd.axpy(first, qi, 1.0);
        qdd.axpy(second, qi, 1.0);
    }
    RobotMotion {
        root: *root,
        root_twist: twist,
        root_acceleration: acceleration,
        q: q.clone(),
        qd,
        qdd,
    }
}
