//! The audit's report: JSON for tools, a short table for people.

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::audit::AuditReport;
use super::torques::TorqueAudit;

/// How many failures the human table lists (the JSON lists all).
const LISTED_FAILURES: usize = 12;

/// The report as JSON: `passed`, per-phase margins, CoM deviation, every failure.
fn to_json(report: &AuditReport) -> Value {
    let phases: serde_json::Map<String, Value> = report
        .phases
        .iter()
        .map(|(name, p)| {
            (
                name.clone(),
                json!({
                    "samples": p.samples,
                    "min_margin": finite_or_null(p.min_margin),
                    "min_margin_sample": p.min_margin_sample,
                    "max_com_deviation": p.max_com_deviation,
                }),
            )
        })
        .collect();
    let failures: Vec<Value> = report
        .failures
        .iter()
        .map(|f| {
            json!({
                "sample": f.sample,
                "t": f.t,
                "phase": f.phase,
                "kind": f.kind.name(),
                "message": f.message,
            })
        })
        .collect();
    let torques = report.torques.as_ref().map_or(Value::Null, torques_json);
    let jerk = &report.jerk;
    json!({
        "passed": report.passed(),
        "samples": report.samples,
        "mass": report.mass,
        "margin_definition": AuditReport::MARGIN_DEFINITION,
        "phases": phases,
        "com_deviation": {
            "max": [report.com_deviation_max.x, report.com_deviation_max.y, report.com_deviation_max.z],
            "rms": [report.com_deviation_rms.x, report.com_deviation_rms.y, report.com_deviation_rms.z],
        },
        "sole_column_mismatch": report.sole_column_mismatch,
        "clarabel_fallbacks": report.clarabel_fallbacks,
        "landing": {
            "landings": report.landing.landings,
            "window": report.landing.window,
            "limit": report.landing.limit,
            "max_approach_speed": report.landing.max_approach_speed,
            "max_touchdown_speed": report.landing.max_touchdown_speed,
        },
        "jerk": {
            "max": jerk.max,
            "sample": jerk.sample,
            "t": jerk.t,
            "phase": jerk.phase,
            "bound": finite_or_null(jerk.bound),
            "bound_from": jerk.source,
            "max_touchdown_speed": report.landing.max_touchdown_speed,
        },
        "failures": failures,
        "torques": torques,
    })
}

/// The torque figures as JSON: every joint's peak against its limit.
fn torques_json(torques: &TorqueAudit) -> Value {
    let joints: Vec<Value> = torques
        .joints
        .iter()
        .map(|j| {
            json!({
                "joint": j.joint,
                "peak": j.peak,
                "sample": j.sample,
                "t": j.t,
                "effort_limit": j.limit,
                "ratio": j.ratio(),
            })
        })
        .collect();
    json!({
        "note": TorqueAudit::NOTE,
        "tolerance": torques.tolerance,
        "joints": joints,
        "over_limit": torques.over_limit().count(),
        "max_cone_excess": torques.max_cone_excess,
        "max_residual": torques.max_residual,
        "skipped_samples": torques.skipped,
    })
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// A few lines for stdout: the verdict, per phase the smallest margin, the CoM deviation, and
/// the first failures.
fn table(report: &AuditReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "audit: {} ({} samples, {} failures)",
        if report.passed() { "PASSED" } else { "FAILED" },
        report.samples,
        report.failures.len()
    );
    let _ = writeln!(
        out,
        "  {:<9} {:>8} {:>14} {:>9}",
        "phase", "samples", "min margin", "at"
    );
    for (name, p) in &report.phases {
        let _ = writeln!(
            out,
            "  {:<9} {:>8} {:>14.2} {:>9}",
            name, p.samples, p.min_margin, p.min_margin_sample
        );
    }
    let (m, r) = (report.com_deviation_max, report.com_deviation_rms);
    let _ = writeln!(
        out,
        "  planned vs whole-body CoM: max [{:.2}, {:.2}, {:.2}] mm, rms [{:.2}, {:.2}, {:.2}] mm",
        m.x * 1e3,
        m.y * 1e3,
        m.z * 1e3,
        r.x * 1e3,
        r.y * 1e3,
        r.z * 1e3
    );
    let l = &report.landing;
    let _ = writeln!(
        out,
        "  landings: {}, fastest within {:.0} mm of the foothold {:.3} m/s{}, last step before contact {:.3} m/s",
        l.landings,
        l.window * 1e3,
        l.max_approach_speed,
        l.limit
            .map_or(" (no limit set)".to_string(), |v| format!(" (limit {v})")),
        l.max_touchdown_speed
    );
    let j = &report.jerk;
    let _ = writeln!(
        out,
        "  CoM jerk: largest |Δp̈|/Δt {:.2} m/s³ at sample {} (t = {:.3} s, {}){}; largest touch-down speed {:.3} m/s",
        j.max,
        j.sample,
        j.t,
        j.phase,
        if j.bounded() {
            format!(" (bound {} m/s³, {})", j.bound, j.source)
        } else {
            format!(" (unbounded: no {})", j.source)
        },
        l.max_touchdown_speed
    );
    match &report.torques {
        Some(torques) => torque_lines(&mut out, torques),
        None => {
            let _ = writeln!(
                out,
                "  joint torques: not computed (the torque pass was skipped)"
            );
        }
    }
    for f in report.failures.iter().take(LISTED_FAILURES) {
        let _ = writeln!(
            out,
            "  sample {} (t = {:.3} s, {}): {}: {}",
            f.sample,
            f.t,
            f.phase,
            f.kind.name(),
            f.message
        );
    }
    if report.failures.len() > LISTED_FAILURES {
        let _ = writeln!(
            out,
            "  … and {} more (all in --json)",
            report.failures.len() - LISTED_FAILURES
        );
    }
    out
}

/// How many joints the human table lists by torque (the JSON lists all).
const LISTED_TORQUES: usize = 6;

/// The joints with the highest peak torque relative to their limit (absolute peak for joints
/// without one), and how many exceed their limit (each such sample is a `joint_torque`
/// failure).
fn torque_lines(out: &mut String, torques: &TorqueAudit) {
    let mut order: Vec<_> = torques.joints.iter().collect();
    order.sort_by(|a, b| {
        let key = |j: &super::torques::JointTorque| (j.ratio().unwrap_or(0.0), j.peak);
        key(b)
            .partial_cmp(&key(a))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let over = torques.over_limit().count();
    let _ = writeln!(
        out,
        "  joint torques: {over} of {} joints above their URDF effort limit ({} without one: reported, not tested)",
        torques.joints.len(),
        torques.joints.iter().filter(|j| j.limit.is_none()).count()
    );
    if torques.skipped > 0 {
        let _ = writeln!(
            out,
            "    ({} samples left out: their motion could not be computed)",
            torques.skipped
        );
    }
    for j in order.iter().take(LISTED_TORQUES) {
        let limit = j.limit.map_or_else(
            || "no limit".to_owned(),
            |l| format!("limit {l:.1}, {:.0}%", 100.0 * j.peak / l),
        );
        let _ = writeln!(
            out,
            "    {:<24} peak {:>8.1} N·m at t = {:.3} s ({limit})",
            j.joint, j.peak, j.t
        );
    }
}

impl AuditReport {
    /// The report as JSON (`wrenchwalk check --json`): `passed`, per-phase margins, CoM
    /// deviation, every failure.
    pub fn to_json(&self) -> Value {
        to_json(self)
    }

    /// The short table `wrenchwalk check` prints.
    pub fn table(&self) -> String {
        table(self)
    }
}
