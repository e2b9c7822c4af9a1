//! `wrenchwalk init`: a scenario folder for a robot as it comes, which `walk` walks and
//! `check` passes with no edits.

use std::path::{Path, PathBuf};

use crate::cli::{run, run_out, scratch};
use crate::urdf::soleless;

fn fixture_robot() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots/paper_humanoid.urdf")
}

/// `init URDF` → `walk` → `check`, every command at its defaults; returns init's stdout.
fn init_walk_check(urdf: &Path, terrain: &str, name: &str) -> String {
    init_walk_check_replay(urdf, terrain, name, (false, false), None).init
}

/// What [`init_walk_check_replay`] saw: init's stdout, and (with `replay`) the ideal replay's
/// table and its `replay.json`.
struct Walked {
    init: String,
    ideal_replay: Option<(String, serde_json::Value)>,
}

/// [`init_walk_check`] on flat ground of a robot file holding `text`, written into the scratch
/// folder `name`; `walk` names the walk's scratch folder.
fn init_walk_check_text(text: &str, name: &str, walk: &str) -> String {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("robot.urdf");
    std::fs::write(&urdf, text).unwrap();
    let printed = init_walk_check(&urdf, "flat", walk);
    let _ = std::fs::remove_dir_all(&dir);
    printed
}

/// As [`init_walk_check`], then (with `replay`) `replay --ideal`, which must walk to the end
/// (exit 0: a fall exits 1), and (with `as_built`) `replay` at its defaults, the robot as
/// built (every joint servoed at a real position controller's gains, capped at its effort
/// limit, closed loop), which must walk to the end with the feet slipping under 5 mm and the
/// CoM within 2 cm of the plan on every axis. With `figures`, the pictures `init` and `walk` drew
/// (`feet.svg`, `top.svg`, `com.svg`) must be the ones docs/robot.md shows as
/// `docs/figures/FIGURES-*.svg` (see [`same_figure`]).
fn init_walk_check_replay(
    urdf: &Path,
    terrain: &str,
    name: &str,
    (replay, as_built): (bool, bool),
    figures: Option<&str>,
) -> Walked {
    let dir = scratch(name);
    let path = |p: &Path| p.to_str().unwrap().to_owned();
    let (out, walked) = (dir.join("scenario"), dir.join("walk"));
    let scenario = path(&out.join(format!("scenarios/{terrain}.toml")));
    let urdf = path(urdf);
    let pattern = path(&walked.join("pattern.csv"));
    let init = succeeds(
        "init",
        &["init", &urdf, "--out", &path(&out), "--terrain", terrain],
    );
    for sub in ["terrains", "footsteps"] {
        let file = out.join(format!("{sub}/{terrain}.toml"));
        assert!(file.is_file(), "{sub} missing");
    }
    let text = std::fs::read_to_string(&scenario).unwrap();
    assert!(
        text.contains(&format!("urdf = \"{urdf}\"")) || text.contains("urdf = \"/"),
        "the URDF is referenced by its path, not copied:\n{text}"
    );
    succeeds("walk", &["walk", &scenario, "--out", &path(&walked)]);
    succeeds(
        "check must pass what walk wrote",
        &["check", &pattern, "--scenario", &scenario],
    );
    let mut ideal_replay = None;
    if replay {
        let replayed = path(&dir.join("replay"));
        let args = [
            "replay",
            &pattern,
            "--scenario",
            &scenario,
            "--out",
            &replayed,
        ];
        // A fall exits 1. The ideal robot first: the pattern's balance alone.
        let ideal = [&args[..], &["--ideal"]].concat();
        let table = succeeds("replay must not fall", &ideal);
        assert!(table.contains("walked to the end"), "{table}");
        let report = std::fs::read_to_string(dir.join("replay/replay.json")).unwrap();
        ideal_replay = Some((table, serde_json::from_str(&report).unwrap()));
        if as_built {
            // The robot as built, replay's default: every joint servoed at a real position
            // controller's gains, every servo capped at its effort limit, closed loop.
            let args = [&args[..], &["--json"]].concat();
            let json = succeeds("replay as built must not fall", &args);
            let report: serde_json::Value = serde_json::Deserializer::from_str(&json)
                .into_iter()
                .next()
                .unwrap()
                .unwrap();
            assert!(report["fell"].is_null(), "{json}");
            for slip in report["slip"].as_array().unwrap() {
                assert!(slip["max"].as_f64().unwrap() < 5e-3, "slip {slip}");
            }
            for axis in report["com_vs_plan"]["max"].as_array().unwrap() {
                assert!(
                    axis.as_f64().unwrap() < 0.02,
                    "CoM off the plan: {report:#}"
                );
            }
        }
    }
    if let Some(prefix) = figures {
        same_figure(&out.join("feet.svg"), &format!("{prefix}-feet.svg"));
        same_figure(
            &walked.join("top.svg"),
            &format!("{prefix}-{terrain}-top.svg"),
        );
        same_figure(
            &walked.join("com.svg"),
            &format!("{prefix}-{terrain}-com.svg"),
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    Walked { init, ideal_replay }
}

/// The picture at `drawn` is `docs/figures/NAME` byte for byte, or, with
/// `WRENCHWALK_UPDATE_FIGURES=1`, is copied there: the pictures docs/robot.md shows of a
/// published robot come from the commands it quotes, as they run today.
fn same_figure(drawn: &Path, name: &str) {
    let committed = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/figures")
        .join(name);
    let text = std::fs::read_to_string(drawn).unwrap();
    if std::env::var_os("WRENCHWALK_UPDATE_FIGURES").is_some_and(|v| v == "1") {
        std::fs::write(&committed, &text).unwrap();
        return;
    }
    let shown = std::fs::read_to_string(&committed).unwrap_or_default();
    assert!(
        shown == text,
        "docs/figures/{name} is not what the commands of docs/robot.md draw today: rerun this test \
         with WRENCHWALK_UPDATE_FIGURES=1 to update it"
    );
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn the_fixture_robot_is_surveyed_and_its_folder_walks_and_passes_check() {
    let init = init_walk_check(&fixture_robot(), "flat", "init-fixture");
    for line in [
        "root link `pelvis`: forward +x, left +y, up +z",
        "left leg: 6 joints (l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee_pitch, l_ankle_pitch, \
         l_ankle_roll); IK: closed form",
        "mass 75.00 kg over 33 links; standing CoM 0.840 m above the soles",
    ] {
        assert!(init.contains(line), "missing `{line}` in:\n{init}");
    }
    // The fixture's feet are boxes: the sole rectangle is the part centred on the sole frame.
    assert!(
        init.contains("from the collision boxes of `l_foot` and `r_foot`"),
        "{init}"
    );
    assert!(init.contains("chosen: CoM height"), "{init}");
}

/// Runs `wrenchwalk ARGS`, which must exit 0 (`what` says why); returns stdout.
fn succeeds(what: &str, args: &[&str]) -> String {
    let (code, stdout, err) = run(args);
    assert_eq!(code, 0, "{what}: {stdout}{err}");
    stdout
}

/// `init` on a robot file of `text` that it must refuse: exit 2, one line on stderr, nothing
/// written. Returns stdout and stderr.
fn refused(name: &str, text: &str) -> (String, String) {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("robot.urdf");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let (code, stdout, err) = run_out(&["init", file.to_str().unwrap()], &out);
    assert_eq!(code, 2, "{stdout}{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("robot.urdf"),
        "the error names the file: {err}"
    );
    assert!(!out.exists(), "nothing written on failure");
    let _ = std::fs::remove_dir_all(&dir);
    (stdout, err)
}

fn fixture_text() -> String {
    std::fs::read_to_string(fixture_robot()).unwrap()
}

/// The fixture's URDF with `from` replaced by `to` in the two joints whose names end in
/// `suffix` (one per leg), and only there.
fn fixture_with_limit(suffix: &str, from: &str, to: &str) -> String {
    let changed: String = fixture_text()
        .split_inclusive("</joint>")
        .map(|joint| {
            if joint.contains(&format!("{suffix}\" type")) {
                joint.replace(from, to)
            } else {
                joint.to_string()
            }
        })
        .collect();
    assert_eq!(
        changed.matches(to).count(),
        2,
        "the fixture's two {suffix}s"
    );
    changed
}

/// `init` on the fixture with its two `suffix` joints' limits changed (`[from, to]`, as
/// [`fixture_with_limit`]), which must rule out every gait it tries. Returns the error line.
fn no_gait_with_limit(name: &str, suffix: &str, [from, to]: [&str; 2]) -> String {
    let (_, err) = refused(name, &fixture_with_limit(suffix, from, to));
    assert!(err.contains("none of the"), "{err}");
    err
}

/// The swing height (m) of init's `chosen:` line.
fn chosen_swing_height(init: &str) -> f64 {
    let line = init
        .lines()
        .find(|l| l.starts_with("chosen:"))
        .unwrap_or_else(|| panic!("no chosen line in:\n{init}"));
    let after = line.split("swing height ").nth(1).unwrap();
    after.split(' ').next().unwrap().parse().unwrap()
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn a_held_joint_whose_range_excludes_zero_is_held_at_its_nearest_limit_and_walks() {
    // Elbows that cannot be straight: the URDF's zero is outside their range, so the held
    // posture puts them at the nearest limit (−0.1), and the robot walks and passes check.
    let text = fixture_text();
    let bent = "<limit lower=\"-2.6\" upper=\"-0.1\" effort=\"80\"";
    let elbows = text.replace("<limit lower=\"-2.6\" upper=\"0\" effort=\"80\"", bent);
    assert_eq!(elbows.matches(bent).count(), 2, "the fixture's two elbows");
    let init = init_walk_check_text(&elbows, "init-bent-elbows", "init-bent-elbows-walk");
    assert!(
        init.contains("elbow_pitch"),
        "the held elbows are named:\n{init}"
    );
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn a_leg_joint_outside_its_limits_at_the_start_rules_out_every_gait_naming_it() {
    // Hip yaws that cannot point the feet straight ahead: every gait starts from the same
    // squat, feet parallel, which needs hip yaw 0, outside [0.1, 0.5]. Each gait fails at its
    // first sample (in a second for all of them), and init names the joint and its limits.
    let err = no_gait_with_limit(
        "init-turned-hips",
        "_hip_yaw",
        [
            "<limit lower=\"-1\" upper=\"1\" ",
            "<limit lower=\"0.1\" upper=\"0.5\" ",
        ],
    );
    assert!(err.contains("start (squat)"), "the phase is named: {err}");
    assert!(
        err.contains("joint `l_hip_yaw` would need 0.000000 (limits [0.1, 0.5])"),
        "the joint, the value it needs and its limits: {err}"
    );
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn ankles_with_thirty_degrees_of_dorsiflexion_walk_on_a_lower_swing() {
    // The fixture robot with Romeo's ankle pitch range below zero (30° of dorsiflexion). Its
    // rear foot lifts flat, straight up, behind the hip: the knee folds and the shank tilts
    // forward over the foot, more the higher the lift. No step length saves the scaled
    // 0.06 m swing at any CoM height; a lower one walks.
    let text = fixture_text();
    let narrowed = text.replace(
        "<limit lower=\"-1.5\" upper=\"1.2\"",
        "<limit lower=\"-0.5236\" upper=\"1.2\"",
    );
    assert_eq!(
        text.matches("lower=\"-1.5\" upper=\"1.2\"").count(),
        2,
        "the fixture's two ankle pitch joints"
    );
    let init = init_walk_check_text(&narrowed, "init-stiff-ankles", "init-stiff-ankles-walk");
    let swing = chosen_swing_height(&init);
    assert!(swing < 0.06 - 1e-9, "swing height {swing}:\n{init}");
    let higher = init
        .lines()
        .find(|l| l.starts_with("a higher swing fails:"))
        .unwrap_or_else(|| panic!("the lower swing is explained:\n{init}"));
    assert!(higher.contains("ankle_pitch"), "{higher}");
}

#[test]
fn a_file_that_is_no_robot_is_one_line_naming_it() {
    let (_, err) = refused("init-not-urdf", "<robox name=\"r\"></robox>");
    assert!(err.contains("<robox>"), "{err}");
}

#[test]
fn a_robot_without_sole_links_is_refused_saying_how_soles_are_found() {
    let text = fixture_text()
        .replace("\"l_sole\"", "\"l_plate\"")
        .replace("\"r_sole\"", "\"r_plate\"");
    let (_, err) = refused("init-no-soles", &text);
    // `l_foot` is among the names tried, but its frame is the ankle's: refused, not walked on.
    assert!(err.contains("is not at the bottom of its foot"), "{err}");
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn a_root_frame_that_is_not_x_forward_z_up_is_detected_written_and_walked() {
    // The fixture robot with its root link turned 90° about z: forward is then the root's +y.
    let dir = scratch("init-rotated-root-urdf");
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("rotated.urdf");
    std::fs::write(&urdf, rotate_root_children(&fixture_text())).unwrap();
    let init = init_walk_check(&urdf, "flat", "init-rotated-root");
    assert!(
        init.contains("root link `pelvis`: forward +y, left -x, up +z (from the feet"),
        "{init}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn a_robot_without_sole_links_gets_soles_from_its_feet_collision_and_walks() {
    // No link named like a sole: the sole links removed, the feet renamed.
    let text = soleless(&fixture_text());
    let init = init_walk_check_text(&text, "init-collision-soles-urdf", "init-collision-soles");
    assert!(
        init.contains("left sole: `l_foot_roll` at xyz [-0.0300, 0.0000, -0.1100] m"),
        "{init}"
    );
    assert!(
        init.contains("no sole link: the left leg's last link"),
        "{init}"
    );
    assert!(init.contains("0.250 × 0.140 m"), "{init}");
    assert!(init.contains("feet.svg"), "{init}");
}

/// The URDF with every joint whose parent is the root link `pelvis` turned 90° about the
/// root's z (positions and orientations): the same robot, its root frame rotated.
fn rotate_root_children(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("<joint ") {
        let end = start + rest[start..].find("</joint>").unwrap() + "</joint>".len();
        out.push_str(&rest[..start]);
        let joint = &rest[start..end];
        out.push_str(&if joint.contains("<parent link=\"pelvis\"/>") {
            turn(joint)
        } else {
            joint.to_string()
        });
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// A joint's `<origin xyz rpy>` turned 90° about z: (x, y, z) → (−y, x, z), yaw + 90°, and
/// its axis likewise (the axis is in the child frame, which turns with it: unchanged).
fn turn(joint: &str) -> String {
    let attr = |name: &str| -> Vec<f64> {
        let key = format!("{name}=\"");
        joint
            .find("<origin")
            .and_then(|o| joint[o..].find(&key).map(|k| o + k + key.len()))
            .map(|s| {
                let e = s + joint[s..].find('"').unwrap();
                joint[s..e]
                    .split_whitespace()
                    .map(|v| v.parse().unwrap())
                    .collect()
            })
            .unwrap_or_else(|| vec![0.0; 3])
    };
    let (xyz, rpy) = (attr("xyz"), attr("rpy"));
    assert!(
        rpy[0] == 0.0 && rpy[1] == 0.0,
        "the fixture's root joints only yaw"
    );
    let origin = format!(
        "<origin xyz=\"{} {} {}\" rpy=\"0 0 {}\"/>",
        -xyz[1],
        xyz[0],
        xyz[2],
        rpy[2] + std::f64::consts::FRAC_PI_2
    );
    let o = joint.find("<origin").unwrap();
    let e = o + joint[o..].find("/>").unwrap() + 2;
    format!("{}{}{}", &joint[..o], origin, &joint[e..])
}

/// The robots directory of example-robot-data 6.0.0 (CI downloads it; see .ci/run).
fn example_robot_data() -> PathBuf {
    let dir = std::env::var_os("WRENCHWALK_EXAMPLE_ROBOT_DATA").expect(
        "WRENCHWALK_EXAMPLE_ROBOT_DATA must name example-robot-data's robots/ directory \
         (.ci/run downloads it from PyPI)",
    );
    PathBuf::from(dir)
}

/// `init` → `walk` → `check` → `replay` on example-robot-data's `file`, whose root link
/// `base_link` is x forward, z up and whose soles are the links `soles` (left, right); init's
/// stdout. Both robots' feet collide as meshes: the replay must say that each fell back to its
/// sole rectangle, in its table and in `replay.json`.
fn published_walks_and_replays(
    file: &str,
    name: &str,
    soles: [&str; 2],
    (figures, as_built): (Option<&str>, bool),
) -> String {
    let walked = init_walk_check_replay(
        &example_robot_data().join(file),
        "flat",
        name,
        (true, as_built),
        figures,
    );
    let init = walked.init;
    assert!(
        init.contains("root link `base_link`: forward +x, left +y, up +z"),
        "{init}"
    );
    assert!(
        init.contains(&format!("left sole: link `{}`", soles[0])),
        "{init}"
    );
    let (table, report) = walked.ideal_replay.expect("replayed");
    assert!(table.contains("(fell back)"), "{table}");
    let feet = report["feet"].as_array().unwrap();
    assert_eq!(feet.len(), 2, "{report}");
    for (foot, sole) in feet.iter().zip(soles) {
        assert_eq!(foot["sole_link"], sole, "{foot}");
        assert_eq!(foot["collision"], "sole_rectangle", "{foot}");
        assert!(foot["meshes_replaced"].as_u64().unwrap() >= 1, "{foot}");
    }
    init
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn talos_as_published_walks_flat_ground_passes_check_and_replays_without_falling() {
    published_walks_and_replays(
        "talos_data/robots/talos_reduced.urdf",
        "init-talos",
        ["left_sole_link", "right_sole_link"],
        (Some("talos"), true),
    );
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn romeo_as_published_walks_flat_ground_passes_check_and_replays_without_falling() {
    let init = published_walks_and_replays(
        "romeo_description/urdf/romeo.urdf",
        "init-romeo",
        ["l_sole", "r_sole"],
        (None, false),
    );
    // Its ankles allow 30° of dorsiflexion (`LAnklePitch` ≥ −0.5236): the scaled swing
    // (0.050 m) lifts the rear foot too high behind the hip; init says so.
    assert!(chosen_swing_height(&init) < 0.05, "{init}");
    assert!(init.contains("a higher swing fails:"), "{init}");
    assert!(init.contains("AnklePitch"), "{init}");
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn talos_on_the_slopes_stops_naming_the_limit_that_rules_it_out() {
    let urdf = example_robot_data().join("talos_data/robots/talos_reduced.urdf");
    for terrain in ["slope-set-1", "slope-set-2"] {
        let dir = scratch(&format!("init-talos-{terrain}"));
        let out = dir.join("scenario");
        let init = ["init", urdf.to_str().unwrap(), "--terrain", terrain];
        let (code, stdout, err) = run_out(&init, &out);
        // Today no gait of TALOS passes the slope sets (its reach at a high CoM, its ankle
        // pitch range at a low one); should one, it must walk and pass check like any other.
        if code == 0 {
            init_walk_check(&urdf, terrain, &format!("init-talos-{terrain}-walk"));
        } else {
            assert_eq!(code, 2, "{terrain}: {stdout}{err}");
            assert!(err.contains("would make it feasible"), "{terrain}: {err}");
            assert!(
                err.contains("leg_right_") || err.contains("leg_left_"),
                "{terrain}: the joint or the reach is named: {err}"
            );
            assert!(!out.exists());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// `init` on a published robot on flat ground: its printed survey, and, when a gait passes,
/// the folder walked and checked; when none does, the error names what rules it out.
fn init_survey_then_walk(urdf: &Path, name: &str) -> String {
    let dir = scratch(name);
    let out = dir.join("scenario");
    let (code, stdout, err) = run_out(&["init", urdf.to_str().unwrap()], &out);
    let _ = std::fs::remove_dir_all(&dir);
    if code == 0 {
        init_walk_check(urdf, "flat", &format!("{name}-walk"))
    } else {
        assert_eq!(code, 2, "{stdout}{err}");
        assert!(err.contains("would make it feasible"), "{err}");
        stdout
    }
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn icub_s_rotated_root_is_detected_from_its_feet() {
    let urdf = example_robot_data().join("icub_description/robots/icub_reduced.urdf");
    let init = init_survey_then_walk(&urdf, "init-icub");
    assert!(
        init.contains("root link `base_link`: forward -x, left -y, up +z (from the feet"),
        "{init}"
    );
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn g1_without_sole_links_gets_its_soles_from_its_foot_spheres() {
    let urdf = example_robot_data().join("g1_description/urdf/g1_29dof_rev_1_0.urdf");
    let init = init_survey_then_walk(&urdf, "init-g1");
    // Four 5 mm spheres 3 cm below the ankle roll link, from 5 cm behind it to 12 cm ahead.
    for side in ["left", "right"] {
        assert!(
            init.contains(&format!(
                "{side} sole: `{side}_ankle_roll_link` at xyz [0.0350, 0.0000, -0.0350] m, rpy \
                 [0.0000, 0.0000, 0.0000] rad (no sole link"
            )),
            "{init}"
        );
    }
    assert!(init.contains("0.170 × 0.050 m"), "{init}");
}

#[test]
#[ignore = "init tries gaits by walking and auditing them (seconds each): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn knees_too_weak_for_the_squat_rule_out_each_com_height_naming_the_torque() {
    // Knees rated 5 N·m: the squat to any CoM height loads each with tens of N·m. Every CoM
    // height is ruled out by its squat's torque once (not again for each step and swing), and
    // init says so, naming the knee, the torque it needs and its limit.
    let err = no_gait_with_limit(
        "init-weak-knees",
        "_knee_pitch",
        [
            "<limit lower=\"0\" upper=\"2.6\" effort=\"300\"",
            "<limit lower=\"0\" upper=\"2.6\" effort=\"5\"",
        ],
    );
    assert!(
        err.contains("needs more torque than a joint's URDF effort limit"),
        "{err}"
    );
    // The generator keeps within the limits, and stops at the squat, naming the knee.
    assert!(
        err.contains("start at t = ") && err.contains("_knee_pitch` would need"),
        "{err}"
    );
    assert!(err.contains("beyond its URDF effort limit 5 N·m"), "{err}");
    // A CoM height whose squat fails is left at its first gait that gets that far: far fewer
    // tries than the 13 × 4 × 3 × 3 gaits of the whole search.
    let number = |after: &str| -> usize {
        err.split(after)
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no number after `{after}`: {err}"))
    };
    let (tried, squats) = (number("none of the "), number("The squat of "));
    assert!(
        squats >= 1 && tried < 13 * 4 * 3 * 3 / 2,
        "{tried}, {squats}: {err}"
    );
}
