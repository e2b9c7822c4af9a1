//! The time column: strictly increasing, in steps of the scenario's `gait.time_step`. The
//! generator samples each motion segment every `T` and ends it at its exact time, so a step
//! may be shorter than `T` but never longer: a longer one is rows missing (the finite
//! differences of the other checks would bridge the gap without complaint).

use crate::PatternRow;

use super::audit::{FailureKind, Findings};
use super::settings::AuditSettings;

/// Every step of `t` is positive and at most `step` (`settings.time_step_tolerance` relative).
pub(super) fn check_time_step(
    rows: &[PatternRow],
    step: f64,
    settings: &AuditSettings,
    findings: &mut Findings,
) {
    let longest = step * (1.0 + settings.time_step_tolerance);
    for (k, pair) in rows.windows(2).enumerate() {
        let dt = pair[1].t - pair[0].t;
        if !(dt > 0.0) {
            findings.fail(
                k + 1,
                FailureKind::TimeStep,
                format!("t = {} s does not follow {} s", pair[1].t, pair[0].t),
            );
        } else if !(dt <= longest) {
            let steps = dt / step;
            findings.fail(
                k + 1,
                FailureKind::TimeStep,
                format!(
                    "t jumps by {dt:.6} s from the previous sample, {steps:.1} time steps of {step} s (gait.time_step): about {} rows missing",
                    (steps.ceil() - 1.0).max(1.0)
                ),
            );
        }
    }
}
