//! `summary.json` and the short table printed on stdout.

use std::fmt::Write as _;

use serde_json::{Value, json};
use wrenchwalk_pattern::{ComHeightUsed, Generated, Phase, Slowdown, SlowdownCause};

/// How the margin is defined, written into the summary so that a reader of the file knows.
pub const MARGIN_DEFINITION: &str = "smallest extra force (N, along ±x, ±y, ±z) or moment (N·m, about ±x, ±y, ±z through the support centroid) that the support contacts could still absorb on top of the demand −w_G + w_L + w_A, by ray intervals; taken over every 20th sample and each phase's first and last";

/// The summary as JSON: the same inputs give the same bytes, run after run (the time the run
/// took is in [`timing`], a file of its own).
pub fn summary(generated: &Generated, scenario: &str) -> Value {
    let p = &generated.pattern;
    let footholds: Vec<Value> = p
        .footholds
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let pose = f.placement.pose;
            let t = pose.translation.vector;
            let q = pose.rotation.quaternion();
            json!({
                "index": i,
                "side": f.foot.to_string(),
                "sole": {
                    "position": [t.x, t.y, t.z],
                    "quaternion_wxyz": [q.w, q.i, q.j, q.k],
                    "yaw_deg": f.placement.foothold.yaw.to_degrees(),
                    "slope_deg": f.placement.slope.to_degrees(),
                },
                "contacts": f.contacts.iter().map(|c| json!({
                    "position": c.position().as_slice(),
                    "normal": c.normal().as_slice(),
                    "friction": c.friction(),
                })).collect::<Vec<_>>(),
                "static_domain": f.domain.as_ref().map(|d| json!({
                    "center": [d.center.x, d.center.y],
                    "polygon": d.polygon.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
                })),
            })
        })
        .collect();
    let phases: serde_json::Map<String, Value> = generated
        .stats
        .iter()
        .map(|(phase, s)| {
            (
                phase.name().to_string(),
                json!({
                    "samples": s.samples,
                    "min_margin": s.min_margin,
                    "lambda_min": s.lambda_range.0,
                    "lambda_max": s.lambda_range.1,
                }),
            )
        })
        .collect();
    let duration = p.duration();
    let com_heights: Vec<Value> = generated
        .com_heights
        .iter()
        .map(|h| {
            json!({
                "part": part(h.phase, h.step),
                "phase": h.phase.name(),
                "step": h.step,
                "height_m": h.height,
                "above_feet_m": h.above_feet,
                "rule_m": h.rule,
                "reason": h.reason,
            })
        })
        .collect();
    let slowdowns: Vec<Value> = generated
        .slowdowns
        .iter()
        .map(|s| {
            json!({
                "phase": s.phase.name(),
                "step": s.step,
                "t_s": s.t,
                "planned_s": s.planned,
                "duration_s": s.duration,
                "causes": s.causes.iter().map(|c| match c {
                    SlowdownCause::JointSpeed { joint, rate, limit } => json!({
                        "kind": "joint_speed",
                        "joint": joint,
                        "rate": rate,
                        "limit": limit,
                    }),
                    SlowdownCause::SwingMargin => json!({ "kind": "swing_margin" }),
                    SlowdownCause::Torque { joint, torque, limit } => json!({
                        "kind": "torque",
                        "joint": joint,
                        "torque": torque,
                        "limit": limit,
                    }),
                    _ => json!({ "kind": "other" }),
                }).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "scenario": scenario,
        "mass_kg": p.mass,
        "steps": p.steps,
        "samples": p.samples.len(),
        "walked_distance_m": p.walked_distance(),
        "duration_s": duration,
        "margin_definition": MARGIN_DEFINITION,
        "phases": phases,
        "com_heights": com_heights,
        "slowdowns": slowdowns,
        "footholds": footholds,
    })
}

/// A part of the walk as the summary names it: `start`, `step 3`, `end`.
fn part(phase: Phase, step: usize) -> String {
    match phase {
        Phase::Start => "start".into(),
        Phase::End => "end".into(),
        _ => format!("step {step}"),
    }
}

/// The printed lines about the CoM heights: all of them on one line, then one line per
/// height that is not the rule's, with why.
fn com_height_lines(s: &mut String, heights: &[ComHeightUsed]) {
    if heights.is_empty() {
        return;
    }
    let all: Vec<String> = heights
        .iter()
        .map(|h| match h.phase {
            Phase::Start | Phase::End => format!("{} {:.3}", part(h.phase, h.step), h.height),
            _ => format!("{:.3}", h.height),
        })
        .collect();
    let _ = writeln!(s, "CoM height (m, world z): {}", all.join(" "));
    for h in heights {
        if let Some(reason) = &h.reason {
            let _ = writeln!(
                s,
                "  {}: {:.3} m ({:.3} m above the feet), not the rule's {:.3} m: {reason}",
                part(h.phase, h.step),
                h.height,
                h.above_feet,
                h.rule
            );
        }
    }
}

/// The printed lines about the phases made slower than planned, one each.
fn slowdown_lines(s: &mut String, slowdowns: &[Slowdown]) {
    for d in slowdowns {
        let causes: Vec<String> = d
            .causes
            .iter()
            .map(|c| match c {
                SlowdownCause::JointSpeed { joint, rate, limit } => {
                    format!("joint {joint} would move at {rate:.2}/s, its limit is {limit}/s")
                }
                SlowdownCause::SwingMargin => {
                    "the swing leg's momentum took the support's margin below the floor".into()
                }
                SlowdownCause::Torque {
                    joint,
                    torque,
                    limit,
                } => format!(
                    "joint {joint} would need {:.1} N·m, its effort limit is {limit} N·m",
                    torque.abs()
                ),
                _ => "another cause".into(),
            })
            .collect();
        let what = if d.phase == Phase::Start {
            "start (squat)".to_string()
        } else {
            format!("{} of {}", d.phase.name(), part(Phase::Transfer, d.step))
        };
        let what = if d.phase == Phase::End {
            "end".to_string()
        } else {
            what
        };
        let _ = writeln!(
            s,
            "slowed: {what} at t = {:.3} s lasts {:.2} s, not {:.2} s ({:.2}x): {}",
            d.t,
            d.duration,
            d.planned,
            d.duration / d.planned.max(1e-12),
            causes.join("; ")
        );
    }
}

/// `timing.json`: how long generation took, the one output that differs between two runs of
/// the same walk. `real_time_factor` (seconds of motion per second of generation) is `null`
/// when the clock measured no time at all.
pub fn timing(generated: &Generated, generation_seconds: f64) -> Value {
    let duration = generated.pattern.duration();
    json!({
        "generation_seconds": generation_seconds,
        "duration_s": duration,
        "real_time_factor": (generation_seconds > 0.0).then(|| duration / generation_seconds),
    })
}

/// The short human table `wrenchwalk walk` prints.
pub fn summary_table(generated: &Generated, generation_seconds: f64) -> String {
    let p = &generated.pattern;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} steps, {:.2} m walked in {:.2} s of motion; {} samples; generated in {:.3} s ({:.0}x real time); robot {:.1} kg",
        p.steps,
        p.walked_distance(),
        p.duration(),
        p.samples.len(),
        generation_seconds,
        p.duration() / generation_seconds.max(1e-9),
        p.mass
    );
    let _ = writeln!(
        s,
        "{:<9} {:>8} {:>12} {:>22}",
        "phase", "samples", "min margin", "λ range (m/s²)"
    );
    for phase in [Phase::Start, Phase::Transfer, Phase::Swing, Phase::End] {
        if let Some(st) = generated.stats.get(&phase) {
            let lambda = if phase == Phase::Swing {
                "-".to_string()
            } else {
                format!("[{:.3}, {:.3}]", st.lambda_range.0, st.lambda_range.1)
            };
            let _ = writeln!(
                s,
                "{:<9} {:>8} {:>12.2} {:>22}",
                phase.name(),
                st.samples,
                st.min_margin,
                lambda
            );
        }
    }
    com_height_lines(&mut s, &generated.com_heights);
    slowdown_lines(&mut s, &generated.slowdowns);
    s
}
