//! The pattern's own columns against what its joint columns say, and against each other: the
//! CoM and sole columns are the forward kinematics of the pelvis and joint columns, the
//! velocity and acceleration columns are the rates of change of the position and velocity
//! columns, and every quaternion is a unit one. Tools downstream (replay, export, a robot's
//! controller) read these columns; the audit's own verdicts use the recomputed motion.

use crate::PatternRow;
use nalgebra::Vector3;
use wrenchwalk_cone::FlatSole;

use super::audit::{FailureKind, Findings, Motion, SIDES, corner_distance};
use super::settings::AuditSettings;

/// The CoM columns are the whole-body CoM of the joint columns, to `column_tolerance`.
pub(super) fn check_com_columns(
    rows: &[PatternRow],
    motion: &Motion,
    settings: &AuditSettings,
    findings: &mut Findings,
) {
    for (k, (row, com)) in rows.iter().zip(&motion.com).enumerate() {
        let off = (row.com - com).norm();
        if !(off <= settings.column_tolerance) {
            findings.fail(
                k,
                FailureKind::ComMismatch,
                format!(
                    "the CoM columns are {:.3} mm from the whole-body CoM of the pelvis and joint columns",
                    off * 1e3
                ),
            );
        }
    }
}

/// Each sole's columns are the sole pose of the joint columns: no corner further than
/// `column_tolerance`.
pub(super) fn check_sole_columns(
    rows: &[PatternRow],
    (motion, sole): (&Motion, &FlatSole),
    settings: &AuditSettings,
    findings: &mut Findings,
) {
    for (k, (row, soles)) in rows.iter().zip(&motion.soles).enumerate() {
        for side in 0..2 {
            let off = corner_distance(sole, &row.soles[side].isometry(), &soles[side]);
            if !(off <= settings.column_tolerance) {
                findings.fail(
                    k,
                    FailureKind::SoleMismatch,
                    format!(
                        "the {} sole columns are {:.3} mm (at a corner) from the sole of the pelvis and joint columns",
                        SIDES[side],
                        off * 1e3
                    ),
                );
            }
        }
    }
}

/// Column names of the CoM's position, velocity and acceleration, per axis.
const COLUMNS: [[&str; 3]; 3] = [
    ["com_x", "com_y", "com_z"],
    ["com_vx", "com_vy", "com_vz"],
    ["com_ax", "com_ay", "com_az"],
];

/// Over every time step the mean rate of the position (velocity) columns lies between the
/// velocity (acceleration) columns at its two ends, per axis, to `derivative_tolerance` of the
/// largest rate in the pattern. The generator's profiles are polynomials between samples with
/// at most a jump of acceleration, so the mean of a rate over a step lies between its end
/// values (to the step squared); a tampered position or rate moves a mean out.
pub(super) fn check_derivatives(
    rows: &[PatternRow],
    settings: &AuditSettings,
    findings: &mut Findings,
) {
    type Column = fn(&PatternRow) -> Vector3<f64>;
    let pairs: [(usize, Column, Column); 2] = [
        (0, |r| r.com, |r| r.com_velocity),
        (1, |r| r.com_velocity, |r| r.com_acceleration),
    ];
    for (level, value, rate) in pairs {
        for axis in 0..3 {
            let largest = rows.iter().map(|r| rate(r)[axis].abs()).fold(0.0, f64::max);
            let slack = settings.derivative_tolerance * largest.max(1e-9);
            for (k, pair) in rows.windows(2).enumerate() {
                let dt = pair[1].t - pair[0].t;
                let mean = (value(&pair[1])[axis] - value(&pair[0])[axis]) / dt;
                let (a, b) = (rate(&pair[0])[axis], rate(&pair[1])[axis]);
                let (low, high) = (a.min(b) - slack, a.max(b) + slack);
                if !(low <= mean && mean <= high) {
                    findings.fail(
                        k + 1,
                        FailureKind::DerivativeMismatch,
                        format!(
                            "{} changes at {mean:.6} per s over the step from the previous sample, outside [{:.6}, {:.6}] of its rate {}",
                            COLUMNS[level][axis],
                            a.min(b),
                            a.max(b),
                            COLUMNS[level + 1][axis]
                        ),
                    );
                }
            }
        }
    }
}

/// Every pose's quaternion columns have norm 1, to [`AuditSettings::QUATERNION_NORM_TOLERANCE`].
pub(super) fn check_quaternions(rows: &[PatternRow], findings: &mut Findings) {
    for (k, row) in rows.iter().enumerate() {
        let poses = [
            ("pelvis", &row.pelvis),
            ("left_sole", &row.soles[0]),
            ("right_sole", &row.soles[1]),
        ];
        for (name, pose) in poses {
            let norm = pose.quaternion.norm();
            if !((norm - 1.0).abs() <= AuditSettings::QUATERNION_NORM_TOLERANCE) {
                findings.fail(
                    k,
                    FailureKind::Quaternion,
                    format!("{name}_qw..{name}_qz have norm {norm:.9}, not 1"),
                );
            }
        }
    }
}
