//! The auditor against tampered patterns: a real generated pattern (the flat scenario cut to
//! two steps, generated once for the test binary) changed in one way per test, and `audit`
//! failing with that check's kind at the tampered samples; the untampered pattern passing
//! every check; tolerances that are no finite number in their bounds refused.

use std::sync::OnceLock;

use nalgebra::{DVector, Isometry3, Quaternion, UnitQuaternion, Vector3};
use wrenchwalk::distance::AutoProjector;
use wrenchwalk::io::{LoadedScenario, PatternTable, load_scenario, read_pattern, write_csv};
use wrenchwalk::pattern::{Options, Phase, generate};
use wrenchwalk::{AuditReport, AuditSettings, CliError, Failure, FailureKind, audit};

/// The flat scenario with its plan cut to two steps: the left foot forward, then the right
/// beside it (a plan ends with the feet side by side). Two swings with a transfer between
/// them, short enough that each audit takes a second or two.
pub(crate) fn scenario() -> LoadedScenario {
    let mut loaded = load_scenario("flat").unwrap();
    let steps = &mut loaded.scenario.footsteps.steps;
    steps.truncate(2);
    steps[1].foothold.x = steps[0].foothold.x;
    loaded
}

/// Its generated pattern, as `wrenchwalk walk` writes it and `check` reads it back.
pub(crate) fn pattern() -> PatternTable {
    static TABLE: OnceLock<PatternTable> = OnceLock::new();
    TABLE
        .get_or_init(|| {
            let g = generate(
                &scenario().scenario,
                &AutoProjector::default(),
                &Options::default(),
            )
            .unwrap();
            read_pattern(
                &write_csv(&PatternTable::from_pattern(&g.pattern, "")),
                "short",
            )
            .unwrap()
        })
        .clone()
}

fn run(table: &PatternTable) -> AuditReport {
    audit(table, &scenario(), &AuditSettings::default()).unwrap()
}

/// The samples where `kind` failed.
pub(crate) fn failed(report: &AuditReport, kind: FailureKind) -> Vec<usize> {
    report
        .failures
        .iter()
        .filter(|f| f.kind == kind)
        .map(|f| f.sample)
        .collect()
}

/// The first failure of `kind`; there must be one.
fn first_failure(report: &AuditReport, kind: FailureKind) -> &Failure {
    report
        .failures
        .iter()
        .find(|f| f.kind == kind)
        .unwrap_or_else(|| panic!("no `{}`: {}", kind.name(), report.table()))
}

/// `kind` failed at exactly `samples`.
fn assert_fails_at(report: &AuditReport, kind: FailureKind, samples: &[usize]) {
    let found = failed(report, kind);
    assert_eq!(found, samples, "{}: {}", kind.name(), report.table());
}

/// `kind` failed at sample `k`, among others perhaps.
fn assert_fails_including(report: &AuditReport, kind: FailureKind, k: usize) {
    let found = failed(report, kind);
    assert!(
        found.contains(&k),
        "{} {k}: {}",
        kind.name(),
        report.table()
    );
}

/// The first sample of the first swing, the swinging side (0 left) and the swing's last
/// sample.
pub(crate) fn first_swing(table: &PatternTable) -> (usize, usize, usize) {
    let start = table
        .rows
        .iter()
        .position(|r| r.phase == Phase::Swing)
        .unwrap();
    let side = usize::from(table.rows[start].footholds[0].is_some());
    let end = start
        + table.rows[start..]
            .iter()
            .position(|r| r.phase != Phase::Swing)
            .unwrap()
        - 1;
    (start, side, end)
}

const NEW_KINDS: [FailureKind; 11] = [
    FailureKind::Incomplete,
    FailureKind::PhaseOrder,
    FailureKind::NotDoubleSupport,
    FailureKind::NotAtRest,
    FailureKind::TimeStep,
    FailureKind::ComMismatch,
    FailureKind::SoleMismatch,
    FailureKind::DerivativeMismatch,
    FailureKind::FootholdMismatch,
    FailureKind::Quaternion,
    FailureKind::NonFinite,
];

#[test]
fn the_untampered_pattern_passes_every_check() {
    let report = run(&pattern());
    assert!(report.passed(), "{}", report.table());
    // Each check ran on it: the kinds exist and none fired.
    for kind in NEW_KINDS {
        assert!(failed(&report, kind).is_empty(), "{}", kind.name());
    }
}

#[test]
fn a_pattern_cut_at_a_line_boundary_is_incomplete() {
    let table = pattern();
    let (start, _, end) = first_swing(&table);
    let text = write_csv(&table);
    // Header plus the rows up to mid-swing: a file cut after a whole line.
    let keep = 1 + (start + end) / 2;
    let cut: String = text
        .lines()
        .take(keep + 1)
        .map(|l| format!("{l}\n"))
        .collect();
    let cut = read_pattern(&cut, "cut").unwrap();
    let report = run(&cut);
    let last = cut.len() - 1;
    let incomplete = first_failure(&report, FailureKind::Incomplete);
    assert_eq!(incomplete.sample, last);
    assert!(
        incomplete.message.contains("`end`"),
        "{}",
        incomplete.message
    );
    assert_fails_at(&report, FailureKind::NotDoubleSupport, &[last]);
}

#[test]
fn a_pattern_without_its_first_rows_is_incomplete_and_not_at_rest() {
    let mut table = pattern();
    let (start, _, _) = first_swing(&table);
    // Everything before the middle of the first transfer gone.
    table.rows.drain(..start / 2);
    let report = run(&table);
    assert_fails_including(&report, FailureKind::Incomplete, 0);
    assert_fails_including(&report, FailureKind::NotAtRest, 0);
}

#[test]
fn com_columns_moved_5_cm_in_six_rows_fail_at_those_rows() {
    let mut table = pattern();
    let (start, _, end) = first_swing(&table);
    let k = (start + end) / 2;
    for row in &mut table.rows[k..k + 6] {
        row.com.x += 0.05;
    }
    let report = run(&table);
    let rows: Vec<usize> = (k..k + 6).collect();
    assert_fails_at(&report, FailureKind::ComMismatch, &rows);
}

#[test]
fn twenty_rows_deleted_mid_swing_fail_as_a_time_step() {
    let mut table = pattern();
    let (start, _, end) = first_swing(&table);
    let k = (start + end) / 2;
    table.rows.drain(k..k + 20);
    let report = run(&table);
    let named: Vec<_> = report
        .failures
        .iter()
        .filter(|f| f.kind == FailureKind::TimeStep)
        .collect();
    assert_eq!(named.len(), 1, "{}", report.table());
    assert_eq!(named[0].sample, k);
    assert!(
        named[0].message.contains("20 rows missing"),
        "{}",
        named[0].message
    );
}

#[test]
fn a_velocity_column_off_fails_as_a_derivative_mismatch() {
    let mut table = pattern();
    let (start, _, _) = first_swing(&table);
    // Mid-transfer, the CoM moving: its y velocity 1 cm/s off in one row.
    let k = start / 2;
    table.rows[k].com_velocity.y += 0.01;
    let report = run(&table);
    let named = failed(&report, FailureKind::DerivativeMismatch);
    assert!(!named.is_empty(), "{}", report.table());
    assert!(named.iter().all(|&s| s == k || s == k + 1), "{named:?}");
}

/// Rewrites row `k`'s joint columns for its pelvis and new sole poses (by IK), and the sole
/// columns to match.
fn move_soles(table: &mut PatternTable, k: usize, soles: [Isometry3<f64>; 2]) {
    let loaded = scenario();
    let robot = &loaded.robot;
    let row = &mut table.rows[k];
    let mut q: DVector<f64> = robot.zero_configuration();
    for (name, v) in table.joint_names.iter().zip(&row.joints) {
        q[robot.dof_index(name).unwrap()] = *v;
    }
    let pelvis = row.pelvis.isometry();
    for (leg, sole) in crate::check::legs(&loaded).iter().zip(&soles) {
        leg.solve(robot, &pelvis, sole, &mut q).unwrap();
    }
    for (name, v) in table.joint_names.iter().zip(&mut row.joints) {
        *v = q[robot.dof_index(name).unwrap()];
    }
    row.soles = soles.map(|p| wrenchwalk::io::PoseColumns::from_isometry(&p));
}

#[test]
fn a_support_foot_turning_in_place_fails_as_slip() {
    let mut table = pattern();
    let (start, side, _) = first_swing(&table);
    let support = 1 - side;
    // The support sole turned 1° about its own vertical axis for ten samples: its origin
    // stays, its corners move about 1.4 mm.
    for k in start + 5..start + 15 {
        let mut soles = table.rows[k].soles.map(|p| p.isometry());
        soles[support].rotation *=
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1f64.to_radians());
        move_soles(&mut table, k, soles);
    }
    let report = run(&table);
    let rows: Vec<usize> = (start + 5..start + 15).collect();
    assert_fails_at(&report, FailureKind::SupportSlip, &rows);
}

#[test]
fn a_transfer_row_with_a_foot_in_the_air_fails_as_a_foothold_mismatch() {
    let mut table = pattern();
    let (start, side, _) = first_swing(&table);
    let k = start / 2;
    table.rows[k].footholds[side] = None;
    let report = run(&table);
    assert_fails_at(&report, FailureKind::FootholdMismatch, &[k]);
}

#[test]
fn a_foot_relabelled_onto_another_foothold_fails_as_a_foothold_mismatch() {
    let mut table = pattern();
    let (start, side, end) = first_swing(&table);
    let support = 1 - side;
    // The support foot claims, for the second half of the swing, the foothold its swing
    // foot's partner stood on before: another foothold of the wrong foot, elsewhere.
    let other = table.rows[start - 1].footholds[side].unwrap();
    let k = (start + end) / 2;
    for row in &mut table.rows[k..=end] {
        row.footholds[support] = Some(other);
    }
    let report = run(&table);
    assert_fails_including(&report, FailureKind::FootholdMismatch, k);
}

#[test]
fn a_sole_quaternion_not_of_unit_norm_fails() {
    let mut table = pattern();
    let k = table.len() / 2;
    let q = table.rows[k].soles[0].quaternion;
    table.rows[k].soles[0].quaternion = Quaternion::new(2.0 * q.w, 2.0 * q.i, 2.0 * q.j, 2.0 * q.k);
    let report = run(&table);
    assert_fails_at(&report, FailureKind::Quaternion, &[k]);
}

#[test]
fn a_zero_pelvis_quaternion_is_refused_naming_the_sample() {
    let mut table = pattern();
    let k = table.len() / 3;
    table.rows[k].pelvis.quaternion = Quaternion::new(0.0, 0.0, 0.0, 0.0);
    let err = audit(&table, &scenario(), &AuditSettings::default()).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, wrenchwalk::io::IoError::Invalid { .. }),
        "{text}"
    );
    assert!(
        text.contains(&format!("sample {k}")) && text.contains("pelvis_qw"),
        "{text}"
    );
    assert_eq!(CliError::from(err).exit_code(), 2);
}

#[test]
fn a_joint_beyond_its_limit_fails_as_a_joint_limit() {
    let loaded = scenario();
    let mut table = pattern();
    let (dof, name, upper) = table
        .joint_names
        .iter()
        .enumerate()
        .find_map(|(i, n)| {
            let joint = loaded.robot.dof_joint(loaded.robot.dof_index(n).ok()?)?;
            Some((i, n.clone(), joint.limits?.upper))
        })
        .expect("a joint with limits");
    let k = table.len() / 2;
    table.rows[k].joints[dof] = upper + 0.01;
    let report = run(&table);
    let named = first_failure(&report, FailureKind::JointLimit);
    assert_eq!(named.sample, k);
    assert!(named.message.contains(&name), "{}", named.message);
}

#[test]
fn tolerances_not_finite_negative_or_beyond_their_bound_are_refused() {
    let table = pattern();
    type Field = fn(&mut AuditSettings) -> &mut f64;
    let fields: [(&str, Field); 10] = [
        ("contact_tolerance", |s| &mut s.contact_tolerance),
        ("slip_tolerance", |s| &mut s.slip_tolerance),
        ("joint_limit_tolerance", |s| &mut s.joint_limit_tolerance),
        ("cone_tolerance", |s| &mut s.cone_tolerance),
        ("column_tolerance", |s| &mut s.column_tolerance),
        ("time_step_tolerance", |s| &mut s.time_step_tolerance),
        ("derivative_tolerance", |s| &mut s.derivative_tolerance),
        ("rest_tolerance", |s| &mut s.rest_tolerance),
        ("torque_tolerance", |s| &mut s.torque_tolerance),
        ("jerk_tolerance", |s| &mut s.jerk_tolerance),
    ];
    for (name, field) in fields {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0, 1.0] {
            let mut settings = AuditSettings::default();
            *field(&mut settings) = bad;
            let err = audit(&table, &scenario(), &settings).unwrap_err();
            let text = err.to_string();
            assert!(text.contains(name), "{name} = {bad}: {text}");
            assert_eq!(CliError::from(err).exit_code(), 2, "{text}");
        }
    }
}

/// The torque report of a good pattern: every joint with its URDF limit, the knees and ankles
/// carrying weight, the sole wrenches explaining the motion (base residual round-off) within
/// their cones, no sample left out, every sample's torques kept; within the limits, it passes.
#[test]
fn the_torque_report_is_certified_and_a_pattern_within_the_limits_passes() {
    let report = run(&pattern());
    let torques = report
        .torques
        .as_ref()
        .expect("the torque pass runs by default");
    assert_eq!(torques.samples.len(), report.samples);
    assert_eq!(torques.skipped, 0);
    assert!(
        torques.max_residual < 1e-6,
        "residual {}",
        torques.max_residual
    );
    assert!(
        torques.max_cone_excess < 1e-3,
        "excess {}",
        torques.max_cone_excess
    );
    assert!(
        torques
            .joints
            .iter()
            .all(|j| j.limit.is_some() && j.peak.is_finite())
    );
    let knee = torques
        .joints
        .iter()
        .find(|j| j.joint == "l_knee_pitch")
        .unwrap();
    // Half the weight of a 60-odd kg robot on a bent knee: tens of N·m at least.
    assert!(knee.peak > 20.0, "{knee:?}");
    assert!(
        report
            .table()
            .contains("0 of 30 joints above their URDF effort limit"),
        "{}",
        report.table()
    );
    assert_eq!(torques.over_limit().count(), 0);
    assert!(
        report.to_json()["torques"]["joints"]
            .as_array()
            .unwrap()
            .len()
            == torques.joints.len()
    );
    assert!(report.passed(), "{}", report.table());
}
