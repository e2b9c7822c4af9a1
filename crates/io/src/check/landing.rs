//! How the swing feet land: the speed of each sole along its landing foothold's normal over the
//! last `gait.landing_height` of its approach, and over the last time step before contact. A
//! sole that comes down fast strikes hard the moment the stance creeps or a servo lags, so a
//! pattern whose approach is faster than `gait.landing_speed` fails.
//!
//! Speeds are differences of the recomputed sole positions over each time step: the mean speed
//! over a step never exceeds the largest within it, so a pattern planned within the bound
//! passes, to the forward kinematics' accuracy (`column_tolerance` per time step).

use crate::PatternRow;
use nalgebra::Isometry3;
use wrenchwalk_pattern::{DEFAULT_LANDING_HEIGHT, Gait};

use super::audit::{FailureKind, Findings, Motion, SIDES};
use super::settings::AuditSettings;

/// What the landings of a pattern came to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandingAudit {
    /// Landings found (a foot in the air, then on a foothold).
    pub landings: usize,
    /// The approach window, m above the landing foothold along its normal: the scenario's
    /// `gait.landing_height`, or [`DEFAULT_LANDING_HEIGHT`] to report on when that is 0.
    pub window: f64,
    /// The bound on the speed within the window, m/s (`None`: the scenario sets no soft
    /// landing, `gait.landing_height = 0`, and only reports).
    pub limit: Option<f64>,
    /// The largest speed along the normal within the window, m/s.
    pub max_approach_speed: f64,
    /// The largest speed along the normal over the last time step in which the sole came down
    /// (the last it started above the foothold by more than `contact_tolerance`), m/s.
    pub max_touchdown_speed: f64,
}

/// Finds every landing of both feet and checks its approach against `gait`.
pub(super) fn check_landings(
    rows: &[PatternRow],
    motion: &Motion,
    gait: &Gait,
    settings: &AuditSettings,
    findings: &mut Findings,
) -> LandingAudit {
    let limit = (gait.landing_height > 0.0).then_some(gait.landing_speed);
    let mut audit = LandingAudit {
        landings: 0,
        window: if gait.landing_height > 0.0 {
            gait.landing_height
        } else {
            DEFAULT_LANDING_HEIGHT
        },
        limit,
        max_approach_speed: 0.0,
        max_touchdown_speed: 0.0,
    };
    for side in 0..2 {
        for k in 1..rows.len() {
            if rows[k - 1].footholds[side].is_none() && rows[k].footholds[side].is_some() {
                audit.landings += 1;
                approach(rows, motion, (side, k), settings, &mut audit, findings);
            }
        }
    }
    audit
}

/// The approach of `side`'s sole to where it stands at sample `land`, walked back from there
/// through the window.
fn approach(
    rows: &[PatternRow],
    motion: &Motion,
    (side, land): (usize, usize),
    settings: &AuditSettings,
    audit: &mut LandingAudit,
    findings: &mut Findings,
) {
    let target: Isometry3<f64> = motion.soles[land][side];
    let normal = target.rotation * nalgebra::Vector3::z();
    let height = |k: usize| {
        (motion.soles[k][side].translation.vector - target.translation.vector).dot(&normal)
    };
    let mut k = land;
    let mut touched = false;
    while k > 0 {
        let (a, b) = (k - 1, k);
        let above = height(a).max(height(b));
        if above > audit.window + settings.contact_tolerance {
            break;
        }
        let dt = rows[b].t - rows[a].t;
        if !(dt > 0.0) {
            break; // the time step check reports it
        }
        let speed = (height(a) - height(b)).abs() / dt;
        if !touched && height(a) > settings.contact_tolerance {
            touched = true;
            audit.max_touchdown_speed = audit.max_touchdown_speed.max(speed);
        }
        audit.max_approach_speed = audit.max_approach_speed.max(speed);
        if let Some(limit) = audit.limit
            && speed > limit + settings.column_tolerance / dt
        {
            findings.fail(
                a,
                FailureKind::LandingSpeed,
                format!(
                    "{} sole approaches its foothold at {speed:.3} m/s {:.1} mm above it, faster \
                     than gait.landing_speed {limit} m/s within gait.landing_height {} m",
                    SIDES[side],
                    1e3 * height(a),
                    audit.window
                ),
            );
        }
        k -= 1;
    }
}
