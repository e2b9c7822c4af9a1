//! Is the pattern whole? A walk begins with `start` and ends with `end`, its phases follow one
//! another in the generator's order, and it begins and ends standing still on both feet: a
//! file cut at a line boundary, or with its first rows gone, fails here.

use crate::PatternRow;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_pattern::Phase;

use super::audit::{FailureKind, Findings, Motion, SIDES, corner_distance};
use super::settings::AuditSettings;

/// Whether phase `next` may follow phase `previous`: start → transfer ⇄ swing → end (a plan
/// without steps goes from start or transfer straight to end).
fn may_follow(previous: Phase, next: Phase) -> bool {
    use Phase::{End, Start, Swing, Transfer};
    previous == next
        || matches!(
            (previous, next),
            (Start, Transfer | End) | (Transfer, Swing | End) | (Swing, Transfer | End)
        )
}

/// The first sample is in `start`, the last in `end`, and every change of phase is one a walk
/// makes.
pub(super) fn check_phase_order(rows: &[PatternRow], findings: &mut Findings) {
    let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
        return;
    };
    if first.phase != Phase::Start {
        findings.fail(
            0,
            FailureKind::Incomplete,
            format!(
                "the pattern begins in phase `{}` at t = {} s, not in `start`: its beginning is missing",
                first.phase.name(),
                first.t
            ),
        );
    }
    if last.phase != Phase::End {
        findings.fail(
            rows.len() - 1,
            FailureKind::Incomplete,
            format!(
                "the pattern ends in phase `{}` at t = {} s, not in `end`: it is cut short (the end phase is missing)",
                last.phase.name(),
                last.t
            ),
        );
    }
    for (k, pair) in rows.windows(2).enumerate() {
        let (previous, next) = (pair[0].phase, pair[1].phase);
        if !may_follow(previous, next) {
            findings.fail(
                k + 1,
                FailureKind::PhaseOrder,
                format!(
                    "phase `{}` follows `{}`: a walk goes start → transfer ⇄ swing → end",
                    next.name(),
                    previous.name()
                ),
            );
        }
    }
}

/// Both feet are in support at the first and the last sample.
pub(super) fn check_ends_in_double_support(rows: &[PatternRow], findings: &mut Findings) {
    let n = rows.len();
    for (k, end) in [(0, "begins"), (n.saturating_sub(1), "ends")] {
        let Some(row) = rows.get(k) else { return };
        for side in 0..2 {
            if row.footholds[side].is_none() {
                findings.fail(
                    k,
                    FailureKind::NotDoubleSupport,
                    format!(
                        "the pattern {end} with the {} foot in the air: a walk {end} on both feet",
                        SIDES[side]
                    ),
                );
            }
        }
    }
}

/// The first and the last sample stand still: the CoM velocity columns are zero at both, the
/// acceleration columns at the last (the first carries the acceleration the walk starts
/// with), and no sole corner moves over the first and the last time step.
pub(super) fn check_ends_at_rest(
    rows: &[PatternRow],
    (motion, sole): (&Motion, &FlatSole),
    settings: &AuditSettings,
    findings: &mut Findings,
) {
    let n = rows.len();
    if n == 0 {
        return;
    }
    let tolerance = settings.rest_tolerance;
    for (k, end) in [(0, "first"), (n - 1, "last")] {
        let speed = rows[k].com_velocity.norm();
        if !(speed <= tolerance) {
            findings.fail(
                k,
                FailureKind::NotAtRest,
                format!("the CoM moves at {speed:.3e} m/s at the {end} sample: a walk starts and ends at rest"),
            );
        }
    }
    let acceleration = rows[n - 1].com_acceleration.norm();
    if !(acceleration <= tolerance) {
        findings.fail(
            n - 1,
            FailureKind::NotAtRest,
            format!(
                "the CoM accelerates at {acceleration:.3e} m/s² at the last sample: a walk ends at rest"
            ),
        );
    }
    if n < 2 {
        return;
    }
    for (a, b, end) in [(0, 1, "first"), (n - 2, n - 1, "last")] {
        for side in 0..2 {
            let moved = corner_distance(sole, &motion.soles[a][side], &motion.soles[b][side]);
            if !(moved <= settings.slip_tolerance) {
                findings.fail(
                    b,
                    FailureKind::NotAtRest,
                    format!(
                        "the {} sole moves {:.3} mm over the {end} time step: a walk starts and ends with the feet still",
                        SIDES[side],
                        moved * 1e3
                    ),
                );
            }
        }
    }
}
