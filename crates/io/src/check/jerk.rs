//! The CoM's jerk: the largest `|Δp̈|/Δt` between consecutive samples of the pattern's own
//! acceleration columns (`com_ax`, `com_ay`, `com_az`, the Euclidean norm of the step), and a
//! failure where it exceeds the bound. A step in the planned acceleration is a step in the
//! contact forces: stiff servos answer it with a kick that can lift a foot.
//!
//! The walk starts from rest: before its first sample the robot stands still, so the first
//! sample's acceleration counts as a step from zero over the first time step.
//!
//! The bound is the scenario's `gait.max_jerk` (m/s³; infinite: the paper's generator, which
//! switches `λ` at once) or [`AuditSettings::max_jerk`]. A step is allowed
//! `bound · jerk_tolerance` more, and what the printed numbers may be off: half a unit in the
//! last place of each acceleration and time (the CSV `wrenchwalk walk` writes prints every
//! bit, so this is round-off; a tool printing fewer digits is allowed its own rounding only
//! through `jerk_tolerance`).

use crate::PatternRow;
use wrenchwalk_pattern::Gait;

use super::audit::{FailureKind, Findings};
use super::settings::AuditSettings;

/// The largest CoM jerk of a pattern, and its bound.
#[derive(Debug, Clone, PartialEq)]
pub struct JerkAudit {
    /// The largest `|Δp̈|/Δt` over consecutive samples (and from rest to the first), m/s³.
    pub max: f64,
    /// The sample it ends at (the later of the two).
    pub sample: usize,
    /// Its time, s.
    pub t: f64,
    /// Its phase.
    pub phase: String,
    /// The bound, m/s³ (`f64::INFINITY`: unbounded, only reported).
    pub bound: f64,
    /// Where the bound comes from: `gait.max_jerk` or `--max-jerk` (the settings).
    pub source: &'static str,
}

impl JerkAudit {
    /// Whether a bound applies (a finite one).
    pub fn bounded(&self) -> bool {
        self.bound.is_finite()
    }
}

/// The scenario's bound on the CoM jerk, m/s³ (`gait.max_jerk`; infinite: none).
pub(super) fn jerk_bound(gait: &Gait) -> f64 {
    gait.max_jerk
}

/// Half a unit in the last place of `x`: how far a shortest round-trip print of `x` may be
/// from the number the writer had.
fn half_ulp(x: f64) -> f64 {
    0.5 * f64::EPSILON * x.abs()
}

/// The jerk of every step of `rows`, failing the steps above the bound.
pub(super) fn check_jerk(
    rows: &[PatternRow],
    gait: &Gait,
    settings: &AuditSettings,
    findings: &mut Findings,
) -> JerkAudit {
    let (bound, source) = match settings.max_jerk {
        Some(b) => (b, "--max-jerk"),
        None => (jerk_bound(gait), "gait.max_jerk"),
    };
    let mut audit = JerkAudit {
        max: 0.0,
        sample: 0,
        t: rows.first().map_or(0.0, |r| r.t),
        phase: rows
            .first()
            .map_or_else(String::new, |r| r.phase.name().to_string()),
        bound,
        source,
    };
    if rows.len() < 2 {
        return audit;
    }
    for k in 0..rows.len() {
        // Sample 0 steps from rest over the first time step.
        let (before, dt) = if k == 0 {
            (None, rows[1].t - rows[0].t)
        } else {
            (Some(&rows[k - 1]), rows[k].t - rows[k - 1].t)
        };
        if !(dt > 0.0) {
            continue; // the time step check reports it
        }
        let a = rows[k].com_acceleration;
        let a_before = before.map_or_else(nalgebra::Vector3::zeros, |r| r.com_acceleration);
        let step = (a - a_before).norm();
        let jerk = step / dt;
        if !jerk.is_finite() {
            continue; // the derivative and finiteness checks report it
        }
        if jerk > audit.max {
            audit.max = jerk;
            audit.sample = k;
            audit.t = rows[k].t;
            audit.phase = rows[k].phase.name().to_string();
        }
        if !bound.is_finite() {
            continue;
        }
        let printed: f64 = a
            .iter()
            .chain(a_before.iter())
            .map(|x| half_ulp(*x))
            .sum::<f64>()
            / dt
            + jerk * (half_ulp(rows[k].t) + before.map_or(half_ulp(rows[0].t), |r| half_ulp(r.t)))
                / dt;
        let allowed = bound * (1.0 + settings.jerk_tolerance) + printed;
        if jerk > allowed {
            let message = if k == 0 {
                format!(
                    "the first sample's CoM acceleration {step:.4} m/s² follows rest within the \
                     first time step ({dt} s): a jerk of {jerk:.2} m/s³, above {bound} m/s³ \
                     ({source})"
                )
            } else {
                format!(
                    "the CoM acceleration changes by {step:.4} m/s² over the {dt:.4} s step from \
                     the previous sample: a jerk of {jerk:.2} m/s³, above {bound} m/s³ ({source})"
                )
            };
            findings.fail(k, FailureKind::Jerk, message);
        }
    }
    audit
}
