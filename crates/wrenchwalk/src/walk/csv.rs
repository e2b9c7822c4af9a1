//! The pattern as CSV (one row per sample) and as JSON.

use std::fmt::Write as _;

use nalgebra::Isometry3;
use serde_json::{Value, json};
use wrenchwalk_pattern::{Pattern, Sample};

use super::read::FIXED_COLUMNS;

fn pose_values(p: &Isometry3<f64>) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
}

/// The CSV header: `t, phase, step, left_foothold, right_foothold`, the CoM's position,
/// velocity and acceleration, the angular momentum rate used, the pelvis and both sole poses
/// (position and unit quaternion), then one column per joint under its URDF name.
pub fn header(pattern: &Pattern) -> Vec<String> {
    FIXED_COLUMNS
        .iter()
        .map(|c| c.to_string())
        .chain(pattern.joint_names.iter().cloned())
        .collect()
}

fn foothold(index: Option<usize>) -> i64 {
    index.map_or(-1, |i| i as i64)
}

fn numbers(s: &Sample) -> Vec<f64> {
    let mut v = vec![s.t];
    v.extend(s.com.position.iter());
    v.extend(s.com.velocity.iter());
    v.extend(s.com.acceleration.iter());
    v.extend(s.angular_momentum_rate.iter());
    v.extend(pose_values(&s.pelvis));
    v.extend(pose_values(&s.soles[0]));
    v.extend(pose_values(&s.soles[1]));
    v.extend(s.q.iter());
    v
}

/// The whole pattern as CSV text.
pub fn to_csv(pattern: &Pattern) -> String {
    let mut out = header(pattern).join(",");
    out.push('\n');
    for s in &pattern.samples {
        let n = numbers(s);
        let _ = write!(
            out,
            "{},{},{},{},{}",
            n[0],
            s.phase.name(),
            s.step,
            foothold(s.left_foothold),
            foothold(s.right_foothold)
        );
        for x in &n[1..] {
            let _ = write!(out, ",{x}");
        }
        out.push('\n');
    }
    out
}

/// The whole pattern as JSON: `{"columns": [...], "phases": [...], "rows": [[...], ...]}` with
/// the same columns as the CSV (phase as a name).
pub fn to_json(pattern: &Pattern) -> Value {
    let rows: Vec<Value> = pattern
        .samples
        .iter()
        .map(|s| {
            let n = numbers(s);
            let mut row = vec![
                json!(n[0]),
                json!(s.phase.name()),
                json!(s.step),
                json!(foothold(s.left_foothold)),
                json!(foothold(s.right_foothold)),
            ];
            row.extend(n[1..].iter().map(|x| json!(x)));
            Value::Array(row)
        })
        .collect();
    json!({"columns": header(pattern), "rows": rows})
}
