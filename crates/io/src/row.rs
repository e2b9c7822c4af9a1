//! One sample of a pattern file as a typed row, and the column schema that ties its fields to
//! the file's columns: the one place that says which column holds what.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_pattern::{Phase, Sample};

/// The columns every pattern file has before the joint columns, in order.
pub const FIXED_COLUMNS: [&str; 38] = [
    "t",
    "phase",
    "step",
    "left_foothold",
    "right_foothold",
    "com_x",
    "com_y",
    "com_z",
    "com_vx",
    "com_vy",
    "com_vz",
    "com_ax",
    "com_ay",
    "com_az",
    "ldot_x",
    "ldot_y",
    "ldot_z",
    "pelvis_x",
    "pelvis_y",
    "pelvis_z",
    "pelvis_qw",
    "pelvis_qx",
    "pelvis_qy",
    "pelvis_qz",
    "left_sole_x",
    "left_sole_y",
    "left_sole_z",
    "left_sole_qw",
    "left_sole_qx",
    "left_sole_qy",
    "left_sole_qz",
    "right_sole_x",
    "right_sole_y",
    "right_sole_z",
    "right_sole_qw",
    "right_sole_qx",
    "right_sole_qy",
    "right_sole_qz",
];

/// The columns before the numbers: `t`, `phase`, `step` and the two footholds.
pub(crate) const LEADING: usize = 5;

/// How many plain numbers follow the leading columns (vectors and poses).
pub(crate) const NUMBERS: usize = FIXED_COLUMNS.len() - LEADING;

/// The phases a pattern file may name, in walking order.
pub const PHASES: [Phase; 4] = [Phase::Start, Phase::Transfer, Phase::Swing, Phase::End];

/// The phase a pattern file calls `name`.
pub fn phase_named(name: &str) -> Option<Phase> {
    PHASES.into_iter().find(|p| p.name() == name)
}

/// A pose as a pattern file holds it: the position and the quaternion `w, x, y, z` exactly as
/// written (not normalised, so that a tool copying the pose keeps its bits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseColumns {
    /// Position, m.
    pub position: Vector3<f64>,
    /// Orientation as written; [`PoseColumns::isometry`] normalises it.
    pub quaternion: Quaternion<f64>,
}

impl PoseColumns {
    /// The columns of a pose.
    pub fn from_isometry(pose: &Isometry3<f64>) -> Self {
        Self {
            position: pose.translation.vector,
            quaternion: *pose.rotation.quaternion(),
        }
    }

    /// The pose, its quaternion normalised.
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.position),
            UnitQuaternion::from_quaternion(self.quaternion),
        )
    }

    /// The seven numbers in file order: `x, y, z, qw, qx, qy, qz`.
    pub fn values(&self) -> [f64; 7] {
        let (t, q) = (self.position, self.quaternion);
        [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
    }

    fn from_values(v: &[f64]) -> Self {
        Self {
            position: Vector3::new(v[0], v[1], v[2]),
            quaternion: Quaternion::new(v[3], v[4], v[5], v[6]),
        }
    }
}

/// One row of a pattern file: one sample, typed.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternRow {
    /// Time, s.
    pub t: f64,
    /// Phase.
    pub phase: Phase,
    /// Index of the footstep being prepared or made.
    pub step: usize,
    /// The foothold index of the left and the right foot, `None` in the air.
    pub footholds: [Option<usize>; 2],
    /// CoM position, m.
    pub com: Vector3<f64>,
    /// CoM velocity, m/s.
    pub com_velocity: Vector3<f64>,
    /// CoM acceleration, m/s².
    pub com_acceleration: Vector3<f64>,
    /// The centroidal angular momentum rate the generator used, N·m.
    pub angular_momentum_rate: Vector3<f64>,
    /// Pelvis pose, world.
    pub pelvis: PoseColumns,
    /// Left and right sole poses, world.
    pub soles: [PoseColumns; 2],
    /// Joint angles in the file's joint-column order.
    pub joints: Vec<f64>,
}

impl PatternRow {
    /// The row of a generated sample (joints in the pattern's joint order).
    pub fn from_sample(s: &Sample) -> Self {
        Self {
            t: s.t,
            phase: s.phase,
            step: s.step,
            footholds: [s.left_foothold, s.right_foothold],
            com: s.com.position,
            com_velocity: s.com.velocity,
            com_acceleration: s.com.acceleration,
            angular_momentum_rate: s.angular_momentum_rate,
            pelvis: PoseColumns::from_isometry(&s.pelvis),
            soles: s.soles.map(|p| PoseColumns::from_isometry(&p)),
            joints: s.q.as_slice().to_vec(),
        }
    }

    /// The numbers after the leading columns, in [`FIXED_COLUMNS`] order.
    pub(crate) fn numbers(&self) -> [f64; NUMBERS] {
        let mut out = [0.0; NUMBERS];
        let vectors = [
            self.com,
            self.com_velocity,
            self.com_acceleration,
            self.angular_momentum_rate,
        ];
        let poses = [self.pelvis, self.soles[0], self.soles[1]];
        let values = vectors
            .iter()
            .flat_map(|v| v.iter().copied())
            .chain(poses.iter().flat_map(|p| p.values()));
        for (slot, v) in out.iter_mut().zip(values) {
            *slot = v;
        }
        out
    }

    /// The inverse of [`PatternRow::numbers`]: the row from its leading cells, its numbers in
    /// [`FIXED_COLUMNS`] order and its joints.
    pub(crate) fn from_numbers(
        (t, phase, step, footholds): (f64, Phase, usize, [Option<usize>; 2]),
        n: &[f64; NUMBERS],
        joints: Vec<f64>,
    ) -> Self {
        let vector = |k: usize| Vector3::new(n[k], n[k + 1], n[k + 2]);
        Self {
            t,
            phase,
            step,
            footholds,
            com: vector(0),
            com_velocity: vector(3),
            com_acceleration: vector(6),
            angular_momentum_rate: vector(9),
            pelvis: PoseColumns::from_values(&n[12..19]),
            soles: [
                PoseColumns::from_values(&n[19..26]),
                PoseColumns::from_values(&n[26..33]),
            ],
            joints,
        }
    }

    /// The foothold as a file writes it: its index, or −1 in the air.
    pub(crate) fn foothold_cell(index: Option<usize>) -> i64 {
        index.map_or(-1, |i| i as i64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_from_numbers_agree_on_every_column() {
        let mut n = [0.0; NUMBERS];
        for (k, v) in n.iter_mut().enumerate() {
            *v = k as f64 + 0.5;
        }
        let row = PatternRow::from_numbers((0.0, Phase::Swing, 1, [Some(0), None]), &n, vec![]);
        assert_eq!(row.numbers(), n);
        assert_eq!(row.com.x, n[0]);
        assert_eq!(row.pelvis.quaternion.w, n[15]);
        assert_eq!(row.soles[1].quaternion.k, n[32]);
        // The names say the same: column LEADING + k holds number k.
        assert_eq!(FIXED_COLUMNS[LEADING], "com_x");
        assert_eq!(FIXED_COLUMNS[LEADING + 15], "pelvis_qw");
        assert_eq!(FIXED_COLUMNS[LEADING + 32], "right_sole_qz");
    }

    #[test]
    fn every_phase_is_named_back() {
        for p in PHASES {
            assert_eq!(phase_named(p.name()), Some(p));
        }
        assert_eq!(phase_named("walk"), None);
    }
}
