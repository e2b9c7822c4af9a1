//! `check` fails a pattern a real robot cannot execute (issue #14 item 5): a joint torque
//! beyond the URDF's effort limit (`joint_torque`), a step in the CoM acceleration columns
//! faster than the jerk bound (`jerk`); joints without an effort limit are reported, never
//! failed; the torque pass can be skipped, leaving the same report without its torques.
//!
//! On the two-step flat pattern of `check_tamper` (generated once for the test binary).

use wrenchwalk::io::{LoadedScenario, PatternTable};
use wrenchwalk::kinematics::Robot;
use wrenchwalk::{AuditReport, AuditSettings, FailureKind, audit};

use crate::check_tamper::{pattern, scenario};

const KNEE: &str = "l_knee_pitch";

/// The scenario with the fixture robot's left knee given `effort` (300 N·m in the file)
/// instead: the URDF text edited in the knee's `<joint>` element only.
fn with_knee_effort(effort: &str) -> LoadedScenario {
    let mut loaded = scenario();
    let text = &loaded.scenario.robot.urdf_text;
    let start = text
        .find(&format!("<joint name=\"{KNEE}\""))
        .expect("the fixture robot has a left knee");
    let end = start + text[start..].find("</joint>").unwrap();
    let joint = &text[start..end];
    assert_eq!(joint.matches("effort=\"300\"").count(), 1, "{joint}");
    let edited = format!(
        "{}{}{}",
        &text[..start],
        joint.replace("effort=\"300\"", &format!("effort=\"{effort}\"")),
        &text[end..]
    );
    loaded.robot = Robot::from_urdf_str(&edited).unwrap();
    loaded.scenario.robot.urdf_text = edited;
    loaded
}

fn audited(table: &PatternTable, loaded: &LoadedScenario, settings: &AuditSettings) -> AuditReport {
    audit(table, loaded, settings).unwrap()
}

/// The untampered pattern's audit, with torques.
fn good() -> AuditReport {
    audited(&pattern(), &scenario(), &AuditSettings::default())
}

use crate::check_tamper::failed;

/// The left knee's peak in `report`'s torque pass.
fn knee(report: &AuditReport) -> &wrenchwalk::JointTorque {
    let torques = report.torques.as_ref().expect("the torque pass ran");
    torques.joints.iter().find(|j| j.joint == KNEE).unwrap()
}

/// The left knee's torque per audited sample (sample, τ).
fn knee_torques(report: &AuditReport) -> Vec<(usize, f64)> {
    let torques = report.torques.as_ref().expect("the torque pass ran");
    let d = torques.joints.iter().position(|j| j.joint == KNEE).unwrap();
    torques
        .samples
        .iter()
        .map(|s| (s.sample, s.torques[d]))
        .collect()
}

/// With the knee's effort limit below what the walk needs, the audit fails as `joint_torque`
/// at exactly the samples where the knee's `|τ|` exceeds the new limit, naming the knee, the
/// torque and the limit, and nothing else fails; at 1 % above the peak it passes.
#[test]
fn a_knee_weaker_than_the_walk_needs_fails_as_joint_torque_at_the_samples_where_it_is_exceeded() {
    let table = pattern();
    let good = good();
    assert!(good.passed(), "{}", good.table());
    let peak = knee(&good).peak;
    assert!(peak > 20.0, "the knee carries weight: {peak}");
    let limit = (0.8 * peak).round();
    let weak = audited(
        &table,
        &with_knee_effort(&format!("{limit}")),
        &AuditSettings::default(),
    );
    // The torques are those of the good robot (the effort limit changes no dynamics).
    assert_eq!(knee_torques(&weak), knee_torques(&good));
    let expected: Vec<usize> = knee_torques(&good)
        .into_iter()
        .filter(|(_, tau)| tau.abs() > limit * (1.0 + 1e-6))
        .map(|(k, _)| k)
        .collect();
    assert!(expected.len() > 10, "{expected:?}");
    assert_eq!(failed(&weak, FailureKind::JointTorque), expected);
    assert!(
        weak.failures
            .iter()
            .all(|f| f.kind == FailureKind::JointTorque),
        "only the knee fails: {}",
        weak.table()
    );
    let first = &weak.failures[0];
    let tau = knee_torques(&good)
        .into_iter()
        .find(|(k, _)| *k == first.sample)
        .unwrap()
        .1;
    for part in [
        KNEE.to_string(),
        format!("{:.1} N·m", tau.abs()),
        format!("limit {limit} N·m"),
    ] {
        assert!(first.message.contains(&part), "{part}: {}", first.message);
    }
    let torques = weak.torques.as_ref().unwrap();
    assert_eq!(
        torques
            .over_limit()
            .map(|j| j.joint.as_str())
            .collect::<Vec<_>>(),
        [KNEE]
    );
    let json = weak.to_json();
    assert_eq!(json["passed"], false);
    assert_eq!(json["torques"]["over_limit"], 1);
    assert_eq!(json["failures"][0]["kind"], "joint_torque");

    // 1 % above the peak: passes; exactly at the peak (the tolerance): passes too.
    for effort in [1.01 * peak, peak] {
        let strong = audited(
            &table,
            &with_knee_effort(&format!("{effort}")),
            &AuditSettings::default(),
        );
        assert!(strong.passed(), "effort {effort}: {}", strong.table());
    }
    // No tolerance, and the limit a little below the peak: the peak's sample fails.
    let sample = knee(&good).sample;
    let strict = AuditSettings {
        torque_tolerance: 0.0,
        ..AuditSettings::default()
    };
    let tight = audited(
        &table,
        &with_knee_effort(&format!("{}", peak * (1.0 - 1e-9))),
        &strict,
    );
    assert!(
        failed(&tight, FailureKind::JointTorque).contains(&sample),
        "{}",
        tight.table()
    );
}

/// A joint whose URDF gives no effort (`effort="0"`: none) is reported with its peak and no
/// limit, and never fails, however large its torque.
#[test]
fn a_joint_without_an_effort_limit_is_reported_never_failed() {
    let report = audited(
        &pattern(),
        &with_knee_effort("0"),
        &AuditSettings::default(),
    );
    assert!(report.passed(), "{}", report.table());
    let knee = knee(&report).clone();
    assert_eq!(knee.limit, None);
    assert!(knee.peak > 20.0, "{knee:?}");
    assert!(
        report.table().contains("1 without one"),
        "{}",
        report.table()
    );
}

/// Off, the torque pass leaves the report as it was without it: the same figures and
/// failures, no torques; on a robot whose knee is too weak, the same failures minus the
/// `joint_torque` ones.
#[test]
fn skipping_the_torque_pass_gives_the_same_report_without_torques() {
    let table = pattern();
    let skip = AuditSettings {
        torques: false,
        ..AuditSettings::default()
    };
    let mut full = good();
    let skipped = audited(&table, &scenario(), &skip);
    assert!(skipped.torques.is_none());
    assert!(full.torques.is_some());
    full.torques = None;
    assert_eq!(skipped, full);
    assert!(
        skipped.table().contains("not computed"),
        "{}",
        skipped.table()
    );
    assert!(skipped.to_json()["torques"].is_null());

    let weak = with_knee_effort("20");
    let full = audited(&table, &weak, &AuditSettings::default());
    let skipped = audited(&table, &weak, &skip);
    assert!(!full.passed());
    assert!(skipped.passed(), "{}", skipped.table());
    let others: Vec<_> = full
        .failures
        .iter()
        .filter(|f| f.kind != FailureKind::JointTorque)
        .cloned()
        .collect();
    assert_eq!(skipped.failures, others);
}

/// `|Δp̈|/Δt` at every sample of the acceleration columns, by its own loop here (the first
/// sample steps from rest over the first time step).
fn jerks(table: &PatternTable) -> Vec<f64> {
    let rows = &table.rows;
    let mut out = vec![rows[0].com_acceleration.norm() / (rows[1].t - rows[0].t)];
    for k in 1..rows.len() {
        out.push(
            (rows[k].com_acceleration - rows[k - 1].com_acceleration).norm()
                / (rows[k].t - rows[k - 1].t),
        );
    }
    out
}

/// The largest `|Δp̈|/Δt` of the acceleration columns, by its own loop here: the sample, and
/// the jerk (the first sample steps from rest over the first time step).
fn largest_jerk(table: &PatternTable) -> (usize, f64) {
    jerks(table).into_iter().enumerate().fold(
        (0, f64::MIN),
        |best, (k, j)| if j > best.1 { (k, j) } else { best },
    )
}

/// The report's jerk is the largest step of the acceleration columns; against a bound at it
/// the pattern passes, against one a little below it fails at that sample alone.
#[test]
fn the_largest_jerk_is_reported_and_a_bound_below_it_fails_there() {
    let table = pattern();
    let report = good();
    let (k, jerk) = largest_jerk(&table);
    assert_eq!(report.jerk.sample, k);
    assert!(
        (report.jerk.max - jerk).abs() <= 1e-12 * jerk,
        "{:?}",
        report.jerk
    );
    assert_eq!(report.jerk.phase, table.rows[k].phase.name());
    // The scenario's bound (`gait.max_jerk`, 20 m/s³ by default), which the generator keeps.
    let gait = scenario().scenario.gait;
    assert!(report.jerk.bounded());
    assert_eq!(report.jerk.bound, gait.max_jerk);
    assert!(jerk <= gait.max_jerk * (1.0 + 1e-6), "{:?}", report.jerk);
    assert!(report.table().contains("CoM jerk"), "{}", report.table());
    assert_eq!(
        report.to_json()["jerk"]["max_touchdown_speed"],
        report.landing.max_touchdown_speed
    );
    let at = |bound: f64| {
        audited(
            &table,
            &scenario(),
            &AuditSettings {
                max_jerk: Some(bound),
                ..AuditSettings::default()
            },
        )
    };
    let report = at(jerk);
    assert!(report.passed(), "{}", report.table());
    assert!(report.jerk.bounded());
    // The generator ramps at the bound, so many samples share the largest jerk: a bound a
    // little below it fails exactly those above it.
    let bound = jerk * (1.0 - 1e-3);
    let jerks = jerks(&table);
    assert!(jerks.iter().all(|j| (j - bound).abs() > 1e-5 * bound));
    let above: Vec<usize> = (0..jerks.len()).filter(|&i| jerks[i] > bound).collect();
    assert!(above.contains(&k));
    let report = at(bound);
    assert_eq!(
        failed(&report, FailureKind::Jerk),
        above,
        "{}",
        report.table()
    );
    assert!(
        report.failures.iter().all(|f| f.kind == FailureKind::Jerk),
        "{}",
        report.table()
    );
}

/// A step put into `com_ax` from one mid-swing sample on (four times the walk's largest jerk
/// over that time step) fails as `jerk` at that sample, against a bound of twice the walk's
/// largest jerk and against the scenario's own.
#[test]
fn a_tampered_acceleration_step_fails_as_jerk_at_that_sample() {
    let mut table = pattern();
    let (_, own) = largest_jerk(&table);
    let (start, _, end) = crate::check_tamper::first_swing(&table);
    let k = (start + end) / 2;
    let dt = table.rows[k].t - table.rows[k - 1].t;
    let step = 4.0 * own * dt;
    for row in &mut table.rows[k..] {
        row.com_acceleration.x += step;
    }
    // At k the jerk is at least 4·own − own; elsewhere at most own.
    let bound = 2.0 * own;
    let report = audited(
        &table,
        &scenario(),
        &AuditSettings {
            max_jerk: Some(bound),
            ..AuditSettings::default()
        },
    );
    assert_eq!(
        failed(&report, FailureKind::Jerk),
        [k],
        "{}",
        report.table()
    );
    let f = report
        .failures
        .iter()
        .find(|f| f.kind == FailureKind::Jerk)
        .unwrap();
    assert!(f.message.contains("--max-jerk"), "{}", f.message);
    assert_eq!(report.jerk.sample, k);
    assert_eq!(report.jerk.phase, "swing");
    // Against the scenario's own bound (`gait.max_jerk`) it fails there too, and the
    // derivative columns see the tampering.
    let report = audited(&table, &scenario(), &AuditSettings::default());
    assert_eq!(
        failed(&report, FailureKind::Jerk),
        [k],
        "{}",
        report.table()
    );
    assert_eq!(report.jerk.sample, k);
    assert!(!failed(&report, FailureKind::DerivativeMismatch).is_empty());
}

/// A jerk bound that is no positive number is refused, naming the field.
#[test]
fn a_jerk_bound_that_is_no_positive_number_is_refused() {
    for bad in [f64::NAN, 0.0, -1.0, f64::NEG_INFINITY] {
        let settings = AuditSettings {
            max_jerk: Some(bad),
            ..AuditSettings::default()
        };
        let err = audit(&pattern(), &scenario(), &settings).unwrap_err();
        assert!(err.to_string().contains("max_jerk"), "{bad}: {err}");
        assert_eq!(wrenchwalk::CliError::from(err).exit_code(), 2);
    }
    let unbounded = AuditSettings {
        max_jerk: Some(f64::INFINITY),
        ..AuditSettings::default()
    };
    assert!(audit(&pattern(), &scenario(), &unbounded).unwrap().passed());
}
