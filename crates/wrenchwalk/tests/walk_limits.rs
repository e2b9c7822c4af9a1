//! Everything `check` enforces, `walk` respects by default (issue #13, item 5): joints off the
//! legs are held within their limits (at `[robot.posture]`, or the URDF's zero clamped into
//! the limits), and no joint moves faster than its URDF velocity limit — the audit, which
//! measures both from the written pattern alone, passes. And nothing changes silently (item
//! 7): every slowed phase and every CoM height off the rule is in the result, with why.

use wrenchwalk::distance::AutoProjector;
use wrenchwalk::io::{LoadedScenario, read_pattern, summary, to_csv};
use wrenchwalk::pattern::{Generated, Options, Phase, SlowdownCause, generate};
use wrenchwalk::{AuditSettings, FailureKind, audit};

use crate::walk_scenarios::Files;

const URDF: &str = "robots/paper_humanoid.urdf";

/// Walks `scenarios/<name>.toml` of `files` as `wrenchwalk walk` does, and audits the CSV it
/// would write as `wrenchwalk check` does: the walk and the audit's failures.
fn walk_and_check(files: &Files, name: &str) -> (Generated, Vec<(FailureKind, String)>) {
    let loaded = LoadedScenario::from_source(
        &files.memory(),
        format!("fixtures/scenarios/{name}.toml").as_ref(),
        name,
    )
    .unwrap();
    let g = generate(
        &loaded.scenario,
        &AutoProjector::default(),
        &Options::default(),
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let table = read_pattern(&to_csv(&g.pattern), "generated").unwrap();
    let report = audit(&table, &loaded, &AuditSettings::default()).unwrap();
    let failures = report
        .failures
        .iter()
        .map(|f| (f.kind, format!("{} at t = {}: {}", f.phase, f.t, f.message)))
        .collect();
    (g, failures)
}

/// The fixture robot with every joint's velocity limit `limit` (10 rad/s in the file).
fn with_speed_limits(limit: &str) -> Files {
    let mut files = Files::fixtures();
    let urdf = files.text(URDF);
    assert!(urdf.contains("velocity=\"10\""));
    *urdf = urdf.replace("velocity=\"10\"", &format!("velocity=\"{limit}\""));
    files
}

/// The largest joint speed of the pattern between consecutive samples, as `check` measures
/// it, and the joint.
fn fastest_joint(g: &Generated) -> (f64, String) {
    let p = &g.pattern;
    let mut best = (0.0, String::new());
    for w in p.samples.windows(2) {
        for (j, name) in p.joint_names.iter().enumerate() {
            let v = (w[1].q[j] - w[0].q[j]).abs() / (w[1].t - w[0].t);
            if v > best.0 {
                best = (v, name.clone());
            }
        }
    }
    best
}

#[test]
fn with_tightened_speed_limits_walk_slows_down_and_check_passes_on_flat_ground() {
    tightened_speed_limits_pass_check("flat");
}

#[test]
#[ignore = "a 47 s walk audited (~1 min): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn with_tightened_speed_limits_walk_slows_down_and_check_passes_on_a_slope() {
    tightened_speed_limits_pass_check("slope-set-1");
}

/// At the file's 10 rad/s the built-in walks reach 4–8 rad/s in the squat and the swings: at
/// 2 rad/s the unslowed patterns fail check (joint_velocity from the squat's 10th sample on).
fn tightened_speed_limits_pass_check(name: &str) {
    let files = with_speed_limits("2");
    {
        let (g, failures) = walk_and_check(&files, name);
        assert!(failures.is_empty(), "{name}: {failures:#?}");
        let (fastest, joint) = fastest_joint(&g);
        assert!(fastest <= 2.0, "{name}: {joint} at {fastest}");
        // It is slow because it had to be: the squat, the end and every swing were slowed,
        // each for a joint that would have passed its limit at the planned pace.
        for phase in [Phase::Start, Phase::Swing, Phase::End] {
            assert!(
                g.slowdowns.iter().any(|s| s.phase == phase),
                "{name}: no {phase:?} slowed"
            );
        }
        let mut for_speed = 0;
        for s in &g.slowdowns {
            assert!(
                s.duration > s.planned && !s.causes.is_empty(),
                "{name}: {s:?}"
            );
            for c in &s.causes {
                if let SlowdownCause::JointSpeed { rate, limit, .. } = c {
                    assert!(*rate > *limit && *limit == 2.0, "{name}: {s:?}");
                    for_speed += 1;
                }
            }
        }
        assert!(for_speed > g.pattern.steps / 2, "{name}: {:?}", g.slowdowns);
        for phase in [Phase::Start, Phase::End] {
            let s = g.slowdowns.iter().find(|s| s.phase == phase).unwrap();
            assert!(
                matches!(s.causes[..], [SlowdownCause::JointSpeed { .. }]),
                "{s:?}"
            );
        }
        // ... and says so in summary.json.
        let json = summary(&g, name);
        let slowed = json["slowdowns"].as_array().unwrap();
        assert_eq!(slowed.len(), g.slowdowns.len());
        assert_eq!(slowed[0]["phase"], "start");
        assert_eq!(slowed[0]["causes"][0]["kind"], "joint_speed");
        assert_eq!(slowed[0]["causes"][0]["limit"], 2.0);
    }
}

#[test]
fn built_in_walks_at_the_files_limits_are_not_slowed_for_speed() {
    let (g, failures) = walk_and_check(&Files::fixtures(), "flat");
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(
        g.slowdowns.iter().all(|s| s
            .causes
            .iter()
            .all(|c| !matches!(c, SlowdownCause::JointSpeed { .. }))),
        "{:?}",
        g.slowdowns
    );
    // Every height is the rule's on flat ground, the summary lists them all, start to end.
    assert_eq!(g.com_heights.len(), g.pattern.steps + 2);
    for h in &g.com_heights {
        assert!(
            (h.height - 0.72).abs() < 1e-12 && h.reason.is_none(),
            "{h:?}"
        );
    }
    let json = summary(&g, "flat");
    assert_eq!(json["com_heights"][0]["part"], "start");
    assert_eq!(json["com_heights"][1]["part"], "step 1");
    assert_eq!(json["com_heights"][1]["height_m"], 0.72);
}

/// A held joint (the left elbow, off the legs) whose range excludes the URDF's zero.
fn elbow_without_zero() -> Files {
    let mut files = Files::fixtures();
    let urdf = files.text(URDF);
    let elbow = "<limit lower=\"-2.6\" upper=\"0\" effort=\"80\" velocity=\"10\"/>";
    assert_eq!(urdf.matches(elbow).count(), 2, "both elbows' limits");
    *urdf = urdf.replacen(
        elbow,
        "<limit lower=\"-2.6\" upper=\"-0.4\" effort=\"80\" velocity=\"10\"/>",
        1,
    );
    files
}

fn column<'g>(g: &'g Generated, joint: &str) -> impl Iterator<Item = f64> + 'g {
    let j = g
        .pattern
        .joint_names
        .iter()
        .position(|n| n == joint)
        .unwrap();
    g.pattern.samples.iter().map(move |s| s.q[j])
}

#[test]
fn held_joints_stay_within_their_limits_by_default_and_at_the_posture_given() {
    // Default: the URDF's zero clamped into [-2.6, -0.4], the nearest value within limits.
    let files = elbow_without_zero();
    let (g, failures) = walk_and_check(&files, "flat");
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(column(&g, "l_elbow_pitch").all(|q| q == -0.4));
    assert!(column(&g, "r_elbow_pitch").all(|q| q == 0.0));
    // Given: both elbows bent, held there all walk long; the walk differs (the arms' mass
    // moved the standing CoM), and check passes.
    let mut posed = files.clone();
    let scenario = posed.text("scenarios/flat.toml");
    *scenario = scenario.replace(
        "[gait]",
        "[robot.posture]\nl_elbow_pitch = -1.2\nr_elbow_pitch = -1.2\n\n[gait]",
    );
    let (bent, failures) = walk_and_check(&posed, "flat");
    assert!(failures.is_empty(), "{failures:#?}");
    for joint in ["l_elbow_pitch", "r_elbow_pitch"] {
        assert!(column(&bent, joint).all(|q| q == -1.2), "{joint}");
    }
    assert_ne!(
        bent.pattern.samples[10].pelvis,
        g.pattern.samples[10].pelvis
    );
}
