//! Scenario and footstep-plan files: errors name the file, the field and the line; plans that
//! break their rules are refused with the step named.

use std::path::{Path, PathBuf};

use wrenchwalk_cone::FlatSole;
use wrenchwalk_pattern::{
    DEFAULT_DIRECTIONS, DEFAULT_K, DEFAULT_TIME_STEP, FootstepPlan, PatternError, Scenario,
};
use wrenchwalk_terrain::{FileError, FootholdLimits, Terrain, TerrainError};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// A scratch directory with a stand-in URDF, unique to the test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wrenchwalk-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("robot.urdf"), "<robot name=\"stand-in\"/>").unwrap();
    dir
}

fn scenario(robot: &str, gait: &str) -> String {
    let f = fixtures();
    format!(
        "terrain = \"{}/terrains/flat.toml\"\nfootsteps = \"{}/footsteps/flat.toml\"\n\n[robot]\n{robot}\n\n[gait]\n{gait}\n",
        f.display(),
        f.display()
    )
}

const ROBOT: &str = "urdf = \"robot.urdf\"\nleft_sole = \"l_sole\"\nright_sole = \"r_sole\"";

fn load(dir: &Path, text: &str) -> Result<Scenario, PatternError> {
    let path = dir.join("s.toml");
    std::fs::write(&path, text).unwrap();
    Scenario::from_file(&path)
}

fn file_error(e: &PatternError) -> (String, usize, String) {
    match e {
        PatternError::File(FileError {
            file, line, field, ..
        }) => (file.clone(), *line, field.clone()),
        other => panic!("expected a file error, got {other}"),
    }
}

#[test]
fn minimal_scenarios_take_the_documented_defaults() {
    let dir = scratch("defaults");
    let s = load(&dir, &scenario(ROBOT, "com_height = 0.7")).unwrap();
    assert_eq!(s.gait.k, DEFAULT_K);
    assert_eq!(s.gait.time_step, DEFAULT_TIME_STEP);
    assert_eq!(s.gait.directions, DEFAULT_DIRECTIONS);
    assert_eq!(s.gait.friction, 0.5);
    assert_eq!((s.robot.sole_length, s.robot.sole_width), (0.31, 0.14));
    assert!((s.gait.max_slope.to_degrees() - 30.0).abs() < 1e-12);
    assert!(
        s.robot.urdf.ends_with("robot.urdf") && s.robot.urdf.is_absolute() == dir.is_absolute()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_missing_and_bad_fields_name_file_field_and_line() {
    let dir = scratch("errors");
    let file = dir.join("s.toml").display().to_string();
    // Unknown field in [gait], line 11.
    let e = load(&dir, &scenario(ROBOT, "com_height = 0.7\nstep_time = 0.1")).unwrap_err();
    assert_eq!(
        file_error(&e),
        (file.clone(), 11, "step_time".into()),
        "{e}"
    );
    assert!(e.to_string().starts_with(&format!("{file}:11:")), "{e}");
    // Missing field in [robot] (its table starts on line 4).
    let e = load(
        &dir,
        &scenario(
            "urdf = \"robot.urdf\"\nleft_sole = \"l_sole\"",
            "com_height = 0.7",
        ),
    )
    .unwrap_err();
    let (_, line, field) = file_error(&e);
    assert_eq!(field, "right_sole", "{e}");
    assert!(line >= 4, "{e}");
    // Neither CoM rule.
    let e = load(&dir, &scenario(ROBOT, "friction = 0.5")).unwrap_err();
    assert_eq!(file_error(&e).2, "gait.com_height", "{e}");
    // Both CoM rules.
    let e = load(
        &dir,
        &scenario(ROBOT, "com_height = 0.7\ncom_height_above_feet = 0.7"),
    )
    .unwrap_err();
    assert_eq!(file_error(&e).1, 11, "{e}");
    // Out-of-range values, each on its line.
    for (gait, field) in [
        ("com_height = 0.7\nfriction = -0.5", "gait.friction"),
        ("com_height = 0.7\nk = 1.5", "gait.k"),
        ("com_height = 0.7\ndirections = 2", "gait.directions"),
        ("com_height = 0.7\ntime_step = 0", "gait.time_step"),
        ("com_height = 0.7\nmax_slope_deg = 95", "gait.max_slope_deg"),
        ("com_height = -0.7", "gait.com_height"),
    ] {
        let e = load(&dir, &scenario(ROBOT, gait)).unwrap_err();
        let (f, line, got) = file_error(&e);
        assert_eq!((f.as_str(), got.as_str()), (file.as_str(), field), "{e}");
        assert!(line == 10 || line == 11, "{e}");
    }
    // Wrong type: the key on the offending line.
    let e = load(&dir, &scenario(ROBOT, "com_height = \"tall\"")).unwrap_err();
    assert_eq!(file_error(&e).1, 10, "{e}");
    assert_eq!(file_error(&e).2, "com_height", "{e}");
    // Missing files are named with the field that names them.
    let e = load(
        &dir,
        &scenario(
            "urdf = \"nope.urdf\"\nleft_sole = \"l\"\nright_sole = \"r\"",
            "com_height = 0.7",
        ),
    )
    .unwrap_err();
    assert_eq!(file_error(&e).2, "robot.urdf", "{e}");
    let e = load(&dir, "terrain = \"none.toml\"\nfootsteps = \"none.toml\"\n[robot]\nurdf = \"robot.urdf\"\nleft_sole = \"l\"\nright_sole = \"r\"\n[gait]\ncom_height = 0.7\n").unwrap_err();
    assert_eq!(
        (file_error(&e).1, file_error(&e).2.as_str()),
        (1, "terrain"),
        "{e}"
    );
    // A broken terrain file reports the terrain file's own line.
    std::fs::write(dir.join("bad-terrain.toml"), "[flat]\n\nheigth = 0\n").unwrap();
    let text = scenario(ROBOT, "com_height = 0.7").replacen(
        &format!("{}/terrains/flat.toml", fixtures().display()),
        "bad-terrain.toml",
        1,
    );
    let e = load(&dir, &text).unwrap_err();
    assert!(
        matches!(&e, PatternError::Terrain(TerrainError::File(FileError { line: 3, field, .. })) if field == "heigth"),
        "{e}"
    );
    assert!(matches!(
        Scenario::from_file(dir.join("absent.toml")),
        Err(PatternError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

const PLAN_HEAD: &str = "max_step_length = 0.45\n[start]\nleft = { x = 0.0, y = 0.1, yaw_deg = 0 }\nright = { x = 0.0, y = -0.1, yaw_deg = 0 }\n";

fn step(foot: &str, x: f64, y: f64) -> String {
    format!("\n[[step]]\nfoot = \"{foot}\"\nx = {x}\ny = {y}\nyaw_deg = 0\n")
}

fn place(plan: &str, terrain: &Terrain) -> Result<(), PatternError> {
    let plan = FootstepPlan::from_toml_str(plan, "plan.toml")?;
    plan.place(
        terrain,
        &FlatSole::new(0.31, 0.14).unwrap(),
        &FootholdLimits::default(),
    )
    .map(|_| ())
}

#[test]
fn plans_that_break_their_rules_name_the_step() {
    let flat = Terrain::from_file(fixtures().join("terrains/flat.toml")).unwrap();
    let ok = format!(
        "{PLAN_HEAD}{}{}",
        step("left", 0.25, 0.1),
        step("right", 0.25, -0.1)
    );
    place(&ok, &flat).unwrap();
    // Too long: step 1 lands 0.6 m from the stance foot (its table starts on line 6).
    let long = format!(
        "{PLAN_HEAD}{}{}",
        step("left", 0.6, 0.1),
        step("right", 0.6, -0.1)
    );
    let e = place(&long, &flat).unwrap_err();
    assert!(
        matches!(&e, PatternError::Footstep { line: 6, step, .. } if step == "step 1 (left foot)"),
        "{e}"
    );
    // The same foot twice.
    let twice = format!(
        "{PLAN_HEAD}{}{}{}",
        step("left", 0.2, 0.1),
        step("left", 0.3, 0.1),
        step("right", 0.3, -0.1)
    );
    let e = place(&twice, &flat).unwrap_err();
    assert!(
        matches!(&e, PatternError::Footstep { step, .. } if step == "step 2 (left foot)"),
        "{e}"
    );
    // Not ending side by side.
    let staggered = format!("{PLAN_HEAD}{}", step("left", 0.25, 0.1));
    let e = place(&staggered, &flat).unwrap_err();
    assert!(e.to_string().contains("side by side"), "{e}");
    // Unknown foot, missing coordinate, unknown field: file, field and line.
    for (bad, line, field) in [
        (
            format!("{PLAN_HEAD}{}", step("middle", 0.2, 0.0)),
            7,
            "foot",
        ),
        (
            format!("{PLAN_HEAD}\n[[step]]\nfoot = \"left\"\nx = 0.2\nyaw_deg = 0\n"),
            6,
            "y",
        ),
        (
            format!(
                "{PLAN_HEAD}\n[[step]]\nfoot = \"left\"\nx = 0.2\ny = 0.1\nz = 0.3\nyaw_deg = 0\n"
            ),
            10,
            "z",
        ),
    ] {
        match FootstepPlan::from_toml_str(&bad, "plan.toml").unwrap_err() {
            PatternError::File(FileError {
                file,
                line: l,
                field: f,
                ..
            }) => {
                assert_eq!(
                    (file.as_str(), l, f.as_str()),
                    ("plan.toml", line, field),
                    "{bad}"
                );
            }
            other => panic!("{other}"),
        }
    }
}

#[test]
fn a_foothold_the_terrain_refuses_names_the_plan_line_and_step() {
    let slopes = Terrain::from_file(fixtures().join("terrains/slope-set-1.toml")).unwrap();
    // Step 1 across the crease at x = 0 (the foot of the first slope).
    let plan = format!(
        "max_step_length = 0.45\n[start]\nleft = {{ x = -0.17, y = 0.1, yaw_deg = 0 }}\nright = {{ x = -0.17, y = -0.1, yaw_deg = 0 }}\n{}",
        step("left", 0.0, 0.1)
    );
    let e = place(&plan, &slopes).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(
            e,
            PatternError::Terrain(TerrainError::Straddle { .. } | TerrainError::Overhang { .. })
        ),
        "{text}"
    );
    assert!(
        text.starts_with("plan.toml:6: step 1 (left foot at x = 0.000 m"),
        "{text}"
    );
    // A starting foot off the run.
    let plan = "max_step_length = 0.45\n[start]\nleft = { x = -0.17, y = 0.6, yaw_deg = 0 }\nright = { x = -0.17, y = -0.1, yaw_deg = 0 }\n";
    let e = place(plan, &slopes).unwrap_err();
    assert!(
        e.to_string().starts_with("plan.toml:2: start (left foot"),
        "{e}"
    );
}

/// A plan built in code places like the same plan read from a file, and its errors name the
/// step under `PLAN_BUILT_IN_CODE`.
#[test]
fn plans_built_in_code_place_like_files() {
    use wrenchwalk_pattern::{Foot, PLAN_BUILT_IN_CODE};
    use wrenchwalk_terrain::Foothold;
    let flat = Terrain::from_file(fixtures().join("terrains/flat.toml")).unwrap();
    let sole = FlatSole::new(0.31, 0.14).unwrap();
    let limits = FootholdLimits::default();
    let file = FootstepPlan::from_toml_str(
        &format!(
            "{PLAN_HEAD}{}{}",
            step("left", 0.25, 0.1),
            step("right", 0.25, -0.1)
        ),
        "plan.toml",
    )
    .unwrap();
    let steps = file.steps.iter().map(|s| (s.foot, s.foothold));
    let code = FootstepPlan::new(
        file.start_left,
        file.start_right,
        steps,
        file.max_step_length,
    )
    .unwrap();
    assert_eq!(
        code.place(&flat, &sole, &limits).unwrap(),
        file.place(&flat, &sole, &limits).unwrap()
    );
    let twice = FootstepPlan::new(
        file.start_left,
        file.start_right,
        [
            (Foot::Left, Foothold::new(0.2, 0.1, 0.0)),
            (Foot::Left, Foothold::new(0.3, 0.1, 0.0)),
        ],
        0.4,
    )
    .unwrap();
    let e = twice.place(&flat, &sole, &limits).unwrap_err();
    assert!(
        matches!(&e, PatternError::Footstep { file, step, .. }
            if file == PLAN_BUILT_IN_CODE && step == "step 2 (left foot)"),
        "{e}"
    );
    for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            FootstepPlan::new(file.start_left, file.start_right, [], bad),
            Err(PatternError::InvalidParameter {
                name: "max_step_length",
                ..
            })
        ));
    }
}
