//! What a replay plays: a time series of joint angles with the plan it came from (pelvis pose,
//! CoM, feet in support), independent of any file format or generator.

use nalgebra::{DVector, Isometry3, Vector3};
use wrenchwalk_kinematics::SoleFrame;

use crate::error::{Result, SimError};

/// A reference motion: per sample, the joint angles to command and the planned state the
/// simulation is compared with. Index `i` of every per-sample vector is sample `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Sample times, s, strictly increasing.
    pub times: Vec<f64>,
    /// Joint names (URDF), in the order of each `q`.
    pub joint_names: Vec<String>,
    /// Joint angles (rad; m for prismatic joints) per sample.
    pub q: Vec<DVector<f64>>,
    /// Planned pelvis (root link) pose per sample, world; the first places the robot.
    pub pelvis: Vec<Isometry3<f64>>,
    /// Planned centre of mass per sample, world.
    pub com: Vec<Vector3<f64>>,
    /// Whether the left and right foot are in support per sample (foot slip is measured only
    /// while a foot is in support).
    pub support: Vec<[bool; 2]>,
    /// The left and right sole frames (the centre of each sole's bottom face): a link each,
    /// with the sole's pose in it (`"l_sole".into()` for a link whose frame is the sole).
    pub sole_links: [SoleFrame; 2],
}

/// Most samples a reference may have: 100 000 is 500 s at the generator's 5 ms, ten times its
/// longest bundled walk; the replay keeps a tracked sample for each.
pub const MAX_SAMPLES: usize = 100_000;

/// Longest reference, s, and the largest magnitude of its first time: 2000 s about fills
/// [`crate::MAX_STEPS`] at the default time step. Time is counted in f64 from the first
/// sample, so a start far from zero would lose the step's precision (at 1e300, `t + dt` is
/// `t`).
pub const MAX_DURATION: f64 = 2000.0;

fn invalid(field: impl Into<String>, message: impl Into<String>) -> SimError {
    SimError::InvalidReference {
        field: field.into(),
        message: message.into(),
    }
}

fn finite(values: impl IntoIterator<Item = f64>) -> bool {
    values.into_iter().all(f64::is_finite)
}

impl Reference {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Duration from the first to the last sample, s.
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Checks lengths, finiteness and time order; the error names the field and sample.
    pub fn validate(&self) -> Result<()> {
        let n = self.times.len();
        if n < 2 {
            return Err(invalid(
                "times",
                format!("needs at least 2 samples, got {n}"),
            ));
        }
        if n > MAX_SAMPLES {
            return Err(invalid(
                "times",
                format!("{n} samples, more than the {MAX_SAMPLES} a replay takes"),
            ));
        }
        for (name, len) in [
            ("q", self.q.len()),
            ("pelvis", self.pelvis.len()),
            ("com", self.com.len()),
            ("support", self.support.len()),
        ] {
            if len != n {
                return Err(invalid(name, format!("{len} samples, but {n} times")));
            }
        }
        for (i, w) in self.times.windows(2).enumerate() {
            if !(w[1] > w[0]) || !w[0].is_finite() || !w[1].is_finite() {
                return Err(invalid(
                    format!("times[{}]", i + 1),
                    format!("{} does not follow {} (finite, increasing)", w[1], w[0]),
                ));
            }
        }
        if !(self.times[0].abs() <= MAX_DURATION) {
            return Err(invalid(
                "times[0]",
                format!(
                    "the reference starts at {:?} s; its times must start within ±{MAX_DURATION} s",
                    self.times[0]
                ),
            ));
        }
        if !(self.duration() <= MAX_DURATION) {
            return Err(invalid(
                format!("times[{}]", n - 1),
                format!(
                    "the reference lasts {:?} s, longer than {MAX_DURATION} s",
                    self.duration()
                ),
            ));
        }
        let m = self.joint_names.len();
        for (i, q) in self.q.iter().enumerate() {
            if q.len() != m {
                return Err(invalid(
                    format!("q[{i}]"),
                    format!("{} values for {m} joints", q.len()),
                ));
            }
            if let Some(j) = q.iter().position(|x| !x.is_finite()) {
                return Err(invalid(
                    format!("q[{i}]"),
                    format!("joint `{}` is {}", self.joint_names[j], q[j]),
                ));
            }
        }
        for (i, p) in self.pelvis.iter().enumerate() {
            let (t, r) = (p.translation.vector, p.rotation.coords);
            if !finite(t.iter().chain(r.iter()).copied()) {
                return Err(invalid(format!("pelvis[{i}]"), "not finite"));
            }
        }
        if let Some(i) = self.com.iter().position(|c| !finite(c.iter().copied())) {
            return Err(invalid(format!("com[{i}]"), "not finite"));
        }
        let mut seen = std::collections::BTreeSet::new();
        for name in &self.joint_names {
            if !seen.insert(name) {
                return Err(invalid("joint_names", format!("`{name}` appears twice")));
            }
        }
        if self.sole_links[0].link == self.sole_links[1].link {
            return Err(invalid(
                "sole_links",
                format!("left and right are both on `{}`", self.sole_links[0].link),
            ));
        }
        Ok(())
    }

    /// The segment `[i, i + 1]` holding time `t` and the fraction of it elapsed, clamped to the
    /// reference's span (before the start: sample 0; after the end: the last sample).
    pub(crate) fn segment(&self, t: f64) -> (usize, f64) {
        let n = self.times.len();
        if t <= self.times[0] {
            return (0, 0.0);
        }
        if t >= self.times[n - 1] {
            return (n - 2, 1.0);
        }
        let i = self.times.partition_point(|&s| s <= t) - 1;
        let (a, b) = (self.times[i], self.times[i + 1]);
        (i, (t - a) / (b - a))
    }

    /// Joint targets at time `t`: angles interpolated linearly between samples, and the
    /// segment's rate (zero outside the reference's span). Written into `q` and `rate`.
    pub(crate) fn target_at(&self, t: f64, q: &mut DVector<f64>, rate: &mut DVector<f64>) {
        let (i, s) = self.segment(t);
        let (a, b) = (&self.q[i], &self.q[i + 1]);
        let dt = self.times[i + 1] - self.times[i];
        let inside = t > self.times[0] && t < self.times[self.times.len() - 1];
        for k in 0..q.len() {
            q[k] = a[k] + s * (b[k] - a[k]);
            rate[k] = if inside { (b[k] - a[k]) / dt } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_joint(times: Vec<f64>) -> Reference {
        let n = times.len();
        Reference {
            q: (0..n)
                .map(|i| DVector::from_vec(vec![i as f64, -(i as f64)]))
                .collect(),
            times,
            joint_names: vec!["a".into(), "b".into()],
            pelvis: vec![Isometry3::identity(); n],
            com: vec![Vector3::zeros(); n],
            support: vec![[true, true]; n],
            sole_links: ["l".into(), "r".into()],
        }
    }

    #[test]
    fn interpolates_and_holds_the_ends() {
        let r = two_joint(vec![0.0, 0.1, 0.3]);
        r.validate().unwrap();
        let (mut q, mut v) = (DVector::zeros(2), DVector::zeros(2));
        r.target_at(0.2, &mut q, &mut v);
        assert!((q[0] - 1.5).abs() < 1e-12 && (q[1] + 1.5).abs() < 1e-12);
        assert!((v[0] - 5.0).abs() < 1e-9 && (v[1] + 5.0).abs() < 1e-9);
        r.target_at(-1.0, &mut q, &mut v);
        assert_eq!((q[0], v[0]), (0.0, 0.0));
        r.target_at(9.0, &mut q, &mut v);
        assert_eq!((q[0], v[0]), (2.0, 0.0));
    }

    #[test]
    fn malformed_references_name_the_field() {
        let mut r = two_joint(vec![0.0, 0.1, 0.1]);
        assert!(r.validate().unwrap_err().to_string().contains("times[2]"));
        r.times[2] = 0.2;
        r.q[1][1] = f64::NAN;
        assert!(r.validate().unwrap_err().to_string().contains("q[1]"));
        r.q[1][1] = 0.0;
        r.com.pop();
        assert!(r.validate().unwrap_err().to_string().contains("com"));
        let mut r = two_joint(vec![0.0, 0.1]);
        r.joint_names[1] = "a".into();
        assert!(r.validate().unwrap_err().to_string().contains("twice"));
        let r = two_joint(vec![0.0]);
        assert!(r.validate().is_err());
        let r = two_joint(vec![0.0, 0.1, 1e300]);
        assert!(r.validate().unwrap_err().to_string().contains("times[2]"));
        let r = two_joint(vec![1e300, 2e300]);
        assert!(r.validate().unwrap_err().to_string().contains("times[0]"));
    }
}
