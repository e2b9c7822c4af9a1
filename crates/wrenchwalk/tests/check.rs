//! The auditor (`wrenchwalk check`): it passes every generated pattern of the four scenarios,
//! sees the paper model's CoM deviation, and fails — naming the sample and the reason — on
//! patterns corrupted in three ways.

use crate::cli;

use cli::scratch;
use nalgebra::{DVector, Isometry3, Translation3, Vector3};
use wrenchwalk::distance::AutoProjector;
use wrenchwalk::io::{LoadedScenario, PatternTable, load_scenario, read_pattern, to_csv};
use wrenchwalk::kinematics::Leg;
use wrenchwalk::pattern::{Generated, Options, Pattern, generate};
use wrenchwalk::{AuditReport, AuditSettings, FailureKind, audit};

fn generated(loaded: &LoadedScenario, whole_body_com: bool) -> Generated {
    let options = Options {
        whole_body_com,
        ..Options::default()
    };
    generate(&loaded.scenario, &AutoProjector::default(), &options).unwrap()
}

fn table_of(pattern: &Pattern) -> PatternTable {
    read_pattern(&to_csv(pattern), "generated").unwrap()
}

fn run(table: &PatternTable, loaded: &LoadedScenario) -> AuditReport {
    audit(table, loaded, &AuditSettings::default()).unwrap()
}

#[test]
fn the_csv_reads_back_exactly() {
    let loaded = load_scenario("flat").unwrap();
    let g = generated(&loaded, true);
    let t = table_of(&g.pattern);
    assert_eq!(t.len(), g.pattern.samples.len());
    assert_eq!(t.joint_names, g.pattern.joint_names);
    for (r, s) in t.rows.iter().zip(&g.pattern.samples) {
        assert_eq!(r.t, s.t);
        assert_eq!(r.phase, s.phase);
        assert_eq!(r.com, s.com.position);
        assert_eq!(r.com_acceleration, s.com.acceleration);
        assert_eq!(r.joints, s.q.as_slice());
        assert_eq!(r.footholds, [s.left_foothold, s.right_foothold]);
        assert_eq!(r.pelvis.position, s.pelvis.translation.vector);
        assert_eq!(r.pelvis.quaternion, *s.pelvis.rotation.quaternion());
    }
}

#[test]
#[ignore = "slow scenario sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn every_scenario_passes_and_tracking_puts_the_planned_com_on_the_whole_body_com() {
    for name in ["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"] {
        let loaded = load_scenario(name).unwrap();
        let report = run(&table_of(&generated(&loaded, true).pattern), &loaded);
        assert!(report.passed(), "{name}: {}", report.table());
        for (phase, p) in &report.phases {
            assert!(
                p.min_margin > 0.0,
                "{name} {phase}: margin {}",
                p.min_margin
            );
        }
        let worst = report.com_deviation_max.max();
        assert!(
            worst < 1e-3,
            "{name}: planned and audited CoM {worst} m apart"
        );
        println!(
            "{name}: tracked, max CoM deviation {:.2e} m; margins {:?}",
            worst,
            report
                .phases
                .iter()
                .map(|(n, p)| (n.clone(), p.min_margin))
                .collect::<Vec<_>>()
        );
    }
}

#[test]
#[ignore = "slow scenario sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn without_tracking_the_auditor_sees_the_paper_models_deviation() {
    let loaded = load_scenario("slope-set-1").unwrap();
    let report = run(&table_of(&generated(&loaded, false).pattern), &loaded);
    let worst = report.com_deviation_max.max();
    println!(
        "slope-set-1 with the CoM fixed at the hip: max deviation {:?} m, {} failures",
        report.com_deviation_max.as_slice(),
        report.failures.len()
    );
    assert!(
        worst > 1e-2,
        "the paper model's CoM is off by only {worst} m"
    );
}

/// The first sample of the first swing, its swing side, and the last sample of that swing.
fn first_swing(pattern: &Pattern) -> (usize, usize, usize) {
    crate::check_tamper::first_swing(&PatternTable::from_pattern(pattern, ""))
}

/// The scenario robot's legs, left and right, for rewriting a sample's joints by IK.
pub(crate) fn legs(loaded: &LoadedScenario) -> [Leg; 2] {
    let spec = &loaded.scenario.robot;
    spec.leg_specs().map(|leg| loaded.robot.leg(&leg).unwrap())
}

/// Rewrites row `k`'s pelvis and joint columns for a new pelvis pose and sole poses (by IK).
fn rewrite(
    loaded: &LoadedScenario,
    pattern: &mut Pattern,
    k: usize,
    pelvis: Isometry3<f64>,
    soles: [Isometry3<f64>; 2],
) {
    let robot = &loaded.robot;
    let mut q: DVector<f64> = pattern.samples[k].q.clone();
    for (leg, sole) in legs(loaded).iter().zip(&soles) {
        leg.solve(robot, &pelvis, sole, &mut q).unwrap();
    }
    let s = &mut pattern.samples[k];
    s.pelvis = pelvis;
    s.q = q;
}

#[test]
fn a_com_pushed_outside_the_support_fails_at_that_sample() {
    let loaded = load_scenario("flat").unwrap();
    let mut pattern = generated(&loaded, true).pattern;
    let (start, side, end) = first_swing(&pattern);
    let k = (start + end) / 2;
    // Move the pelvis 12 cm toward the lifted foot, holding both soles where they are: the CoM
    // leaves the support sole, whose half-width is 7 cm.
    let s = pattern.samples[k].clone();
    let toward = if side == 0 { 1.0 } else { -1.0 };
    let shift = s.pelvis.rotation * Vector3::new(0.0, 0.12 * toward, 0.0);
    let pelvis = Translation3::from(shift) * s.pelvis;
    rewrite(&loaded, &mut pattern, k, pelvis, s.soles);
    let report = run(&table_of(&pattern), &loaded);
    assert!(!report.passed());
    assert!(
        report
            .failures
            .iter()
            .any(|f| f.sample == k && f.kind == FailureKind::OutsideCone),
        "{}",
        report.table()
    );
    assert!(report.phases["swing"].min_margin < 0.0);
}

#[test]
fn a_joint_jump_fails_as_a_joint_speed() {
    let loaded = load_scenario("flat").unwrap();
    let mut pattern = generated(&loaded, true).pattern;
    let knee = pattern
        .joint_names
        .iter()
        .position(|n| n.contains("knee"))
        .expect("the fixture robot has knees");
    let k = pattern.samples.len() / 2;
    for s in &mut pattern.samples[k..] {
        s.q[knee] += 0.2;
    }
    let report = run(&table_of(&pattern), &loaded);
    let named = report
        .failures
        .iter()
        .find(|f| f.kind == FailureKind::JointVelocity)
        .expect("a joint speed failure");
    assert_eq!(named.sample, k - 1);
    assert!(
        named.message.contains(&pattern.joint_names[knee]),
        "{}",
        named.message
    );
}

#[test]
fn a_foot_lifted_during_support_fails_as_lift_off() {
    let loaded = load_scenario("flat").unwrap();
    let mut pattern = generated(&loaded, true).pattern;
    let (start, side, _) = first_swing(&pattern);
    let support = 1 - side;
    // The support foot lifted 5 mm for the first ten samples of the swing.
    for k in start..start + 10 {
        let s = pattern.samples[k].clone();
        let mut soles = s.soles;
        soles[support] = Translation3::new(0.0, 0.0, 0.005) * soles[support];
        rewrite(&loaded, &mut pattern, k, s.pelvis, soles);
    }
    let report = run(&table_of(&pattern), &loaded);
    let lifted: Vec<usize> = report
        .failures
        .iter()
        .filter(|f| f.kind == FailureKind::LiftOff)
        .map(|f| f.sample)
        .collect();
    assert!(
        lifted.contains(&start) && lifted.contains(&(start + 9)),
        "{lifted:?}"
    );
    assert!(
        lifted.iter().all(|k| (start..start + 10).contains(k)),
        "{lifted:?}"
    );
}

#[test]
fn the_command_exits_zero_on_a_good_pattern_one_on_a_bad_one_two_on_bad_input() {
    let dir = scratch("check-cli");
    let out = dir.to_str().unwrap();
    assert_eq!(cli::run(&["walk", "flat", "--out", out]).0, 0);
    let pattern = dir.join("pattern.csv");
    let p = pattern.to_str().unwrap();
    let (code, stdout, _) = cli::run(&["check", p, "--scenario", "flat"]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.starts_with("audit: PASSED"), "{stdout}");
    let (code, stdout, _) = cli::run(&["check", p, "--scenario", "flat", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["passed"], true);
    assert!(v["phases"]["transfer"]["min_margin"].as_f64().unwrap() > 0.0);
    assert!(v["jerk"]["max"].as_f64().unwrap() > 0.0);

    // --out: the report and the torque pictures of both legs and of the rest (the fixture's
    // arms bear their own weight; its toes, at a thousandth of their limit, are left out);
    // the same report as --json.
    let pictures = dir.join("audit");
    let out = ["--out", pictures.to_str().unwrap()];
    let flat_check = ["check", p, "--scenario", "flat"];
    let (code, stdout, stderr) = cli::run(&[&flat_check[..], &out].concat());
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("torques-left-leg.svg"), "{stdout}");
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(pictures.join("audit.json")).unwrap())
            .unwrap();
    assert_eq!(written, v);
    for (file, joint) in [
        ("torques-left-leg.svg", "l_knee_pitch"),
        ("torques-right-leg.svg", "r_knee_pitch"),
        ("torques-rest.svg", "l_shoulder_pitch"),
    ] {
        let svg = std::fs::read_to_string(pictures.join(file)).unwrap();
        assert!(
            svg.contains(joint) && svg.contains("effort limit"),
            "{file}"
        );
    }
    let rest = std::fs::read_to_string(pictures.join("torques-rest.svg")).unwrap();
    let toe = v["torques"]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["joint"] == "l_toe_pitch")
        .unwrap();
    let ratio = toe["ratio"].as_f64().unwrap();
    assert_eq!(
        rest.contains("l_toe_pitch"),
        ratio >= 0.01,
        "toe at {ratio}"
    );
    let left = std::fs::read_to_string(pictures.join("torques-left-leg.svg")).unwrap();
    assert!(!left.contains("r_knee_pitch"));
    // Skipping the torques leaves nothing to draw: refused together.
    let (code, _, stderr) = cli::run(&[&flat_check[..], &["--no-torques"], &out].concat());
    assert_eq!(code, 2, "{stderr}");

    // Push one joint far in one row: the auditor fails and names the sample.
    let text = std::fs::read_to_string(&pattern).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let knee = lines[0]
        .split(',')
        .position(|c| c == "l_knee_pitch")
        .unwrap();
    let row = lines.len() / 2;
    let mut fields: Vec<String> = lines[row].split(',').map(str::to_string).collect();
    fields[knee] = format!("{}", fields[knee].parse::<f64>().unwrap() + 0.3);
    lines[row] = fields.join(",");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let (code, stdout, _) = cli::run(&["check", bad.to_str().unwrap(), "--scenario", "flat"]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains(&format!("sample {}", row - 1)), "{stdout}");
    assert!(stdout.contains("joint_velocity"), "{stdout}");

    // Cut after a whole line during the walk: incomplete, exit 1.
    let cut: String = text.lines().take(400).map(|l| format!("{l}\n")).collect();
    let cut_file = dir.join("cut.csv");
    std::fs::write(&cut_file, cut).unwrap();
    let (code, stdout, _) = cli::run(&["check", cut_file.to_str().unwrap(), "--scenario", "flat"]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("incomplete"), "{stdout}");

    // Bad input: one line, exit 2.
    let (code, _, stderr) = cli::run(&["check", "no/such.csv", "--scenario", "flat"]);
    assert_eq!(code, 2);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let (code, _, stderr) = cli::run(&["check", p, "--scenario", "no-such-scenario"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("not a built-in"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tolerance_options_not_finite_negative_or_too_large_are_refused_in_one_line() {
    for option in [
        "--contact-tolerance",
        "--column-tolerance",
        "--torque-tolerance",
    ] {
        for bad in [
            "nan", "NaN", "inf", "-inf", "-1", "-0.001", "0.5", "1e300", "abc", "",
        ] {
            // Refused before the pattern is read: the file need not exist.
            let (code, stdout, stderr) =
                cli::run(&["check", "no/such.csv", "--scenario", "flat", option, bad]);
            assert_eq!(code, 2, "{option} {bad}: {stdout}{stderr}");
            assert_eq!(stderr.lines().count(), 1, "{option} {bad}: {stderr}");
            assert!(stderr.contains(option), "{option} {bad}: {stderr}");
        }
    }
    for bad in ["nan", "0", "-1", "-inf", "abc", ""] {
        let (code, stdout, stderr) = cli::run(&[
            "check",
            "no/such.csv",
            "--scenario",
            "flat",
            "--max-jerk",
            bad,
        ]);
        assert_eq!(code, 2, "--max-jerk {bad}: {stdout}{stderr}");
        assert_eq!(stderr.lines().count(), 1, "--max-jerk {bad}: {stderr}");
        assert!(stderr.contains("--max-jerk"), "--max-jerk {bad}: {stderr}");
    }
}

#[test]
fn the_validation_page_documents_every_check_with_its_tolerance() {
    let page = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation.md"),
    )
    .unwrap();
    let section = AuditSettings::documentation();
    assert!(
        page.contains(&section),
        "docs/validation.md lacks the current checks section (cargo xtask docs):\n{section}"
    );
    for kind in [
        FailureKind::OutsideCone,
        FailureKind::Incomplete,
        FailureKind::TimeStep,
        FailureKind::ComMismatch,
        FailureKind::DerivativeMismatch,
        FailureKind::FootholdMismatch,
        FailureKind::NonFinite,
        FailureKind::JointTorque,
        FailureKind::Jerk,
    ] {
        assert!(
            section.contains(&format!("`{}`", kind.name())),
            "{}",
            kind.name()
        );
    }
}

/// The generated landings keep within the scenario's set-down speed (and come near it: the
/// bound is what shapes them), one landing per step; the same walk planned without the slow
/// set-down (`landing_height = 0`) comes down at the descent's full speed, and the audit
/// against the scenario's soft landing fails it as `landing_speed`.
#[test]
fn landings_keep_the_set_down_speed_and_a_hard_landing_fails() {
    let loaded = load_scenario("flat").unwrap();
    let gait = loaded.scenario.gait;
    let report = run(&table_of(&generated(&loaded, true).pattern), &loaded);
    assert!(report.passed(), "{}", report.table());
    let landing = report.landing;
    assert_eq!(landing.landings, loaded.scenario.footsteps.steps.len());
    assert_eq!(landing.limit, Some(gait.landing_speed));
    assert!(landing.max_approach_speed <= gait.landing_speed * (1.0 + 1e-6));
    assert!(landing.max_approach_speed >= 0.9 * gait.landing_speed);
    assert!(landing.max_touchdown_speed < 0.3 * gait.landing_speed);

    let mut hard = load_scenario("flat").unwrap();
    hard.scenario.gait.landing_height = 0.0;
    let pattern = generated(&hard, true).pattern;
    let report = run(&table_of(&pattern), &loaded);
    let kinds: Vec<FailureKind> = report.failures.iter().map(|f| f.kind).collect();
    assert!(
        kinds.contains(&FailureKind::LandingSpeed),
        "{}",
        report.table()
    );
    assert!(
        kinds.iter().all(|k| *k == FailureKind::LandingSpeed),
        "only the landings fail: {}",
        report.table()
    );
    assert!(report.landing.max_approach_speed > 2.0 * gait.landing_speed);
    // Audited against its own scenario (no soft landing asked), the same pattern passes and
    // only reports its speeds.
    let own = run(&table_of(&pattern), &hard);
    assert!(own.passed(), "{}", own.table());
    assert_eq!(own.landing.limit, None);
}
