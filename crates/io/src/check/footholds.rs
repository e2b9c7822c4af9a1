//! The foothold columns against the phase, the footstep plan and the soles: which feet are
//! down is what the stability test trusts, so a row that says a foot stands where it does
//! not, or stands in a phase that lifts it, must fail.

use crate::PatternRow;
use nalgebra::Isometry3;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_pattern::{Foot, Phase, PlacedPlan};

use super::audit::{FailureKind, Findings, Motion, SIDES, corner_distance};
use super::settings::AuditSettings;

/// The plan's footholds in the pattern's numbering (the two starting ones, then one per step):
/// which foot stands on each, and where.
fn numbered(plan: &PlacedPlan) -> Vec<(Foot, Isometry3<f64>)> {
    [
        (Foot::Left, plan.start_left.pose),
        (Foot::Right, plan.start_right.pose),
    ]
    .into_iter()
    .chain(plan.steps.iter().map(|(foot, p)| (*foot, p.pose)))
    .collect()
}

const FEET: [Foot; 2] = [Foot::Left, Foot::Right];

/// Both feet are down outside `swing`; a foot's foothold is one of the plan's, for that foot;
/// and a foot changes foothold only through the air.
pub(super) fn check_phase_footholds(
    rows: &[PatternRow],
    plan: &PlacedPlan,
    findings: &mut Findings,
) {
    let footholds = numbered(plan);
    for (k, row) in rows.iter().enumerate() {
        for side in 0..2 {
            let Some(index) = row.footholds[side] else {
                if row.phase != Phase::Swing {
                    findings.fail(
                        k,
                        FailureKind::FootholdMismatch,
                        format!(
                            "the {} foot is in the air in phase `{}`: only a swing lifts a foot",
                            SIDES[side],
                            row.phase.name()
                        ),
                    );
                }
                continue;
            };
            match footholds.get(index) {
                None => findings.fail(
                    k,
                    FailureKind::FootholdMismatch,
                    format!(
                        "{}_foothold {index} is not a foothold of the plan (it has {})",
                        SIDES[side],
                        footholds.len()
                    ),
                ),
                Some((foot, _)) if *foot != FEET[side] => findings.fail(
                    k,
                    FailureKind::FootholdMismatch,
                    format!(
                        "{}_foothold {index} is a foothold of the {foot} foot",
                        SIDES[side]
                    ),
                ),
                Some(_) => {}
            }
            if let Some(previous) = k.checked_sub(1).and_then(|p| rows[p].footholds[side])
                && previous != index
            {
                findings.fail(
                    k,
                    FailureKind::FootholdMismatch,
                    format!(
                        "the {} foot goes from foothold {previous} to {index} without a swing",
                        SIDES[side]
                    ),
                );
            }
        }
    }
}

/// A sole in support stands on its foothold as the plan places it: no corner further than
/// `contact_tolerance` from the placement's.
pub(super) fn check_foothold_placement(
    rows: &[PatternRow],
    (motion, sole): (&Motion, &FlatSole),
    plan: &PlacedPlan,
    settings: &AuditSettings,
    findings: &mut Findings,
) {
    let footholds = numbered(plan);
    for (k, row) in rows.iter().enumerate() {
        for side in 0..2 {
            let Some((_, placement)) = row.footholds[side].and_then(|i| footholds.get(i)) else {
                continue;
            };
            let off = corner_distance(sole, placement, &motion.soles[k][side]);
            if !(off <= settings.contact_tolerance) {
                findings.fail(
                    k,
                    FailureKind::FootholdMismatch,
                    format!(
                        "the {} sole is {:.3} mm (at a corner) from foothold {} it stands on",
                        SIDES[side],
                        off * 1e3,
                        row.footholds[side].unwrap_or_default()
                    ),
                );
            }
        }
    }
}
