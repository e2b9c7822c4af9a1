//! The MuJoCo section of `docs/validation.md`: every setting of the scene `wrenchwalk export
//! mjcf` writes (from the library's own list, so that the page cannot drift from the scenes)
//! and what playing the built-in walks in MuJoCo measured.
//!
//! MuJoCo is not a Rust dependency: the measurements are MuJoCo's Python package's, taken by
//! `crates/wrenchwalk/tests/mujoco/test_export_walks.py` (which prints them with `pytest -s`,
//! and which CI runs) and, for the settings that were rejected, by the same playback with one
//! setting changed in the loaded model. They are stated here with the versions they were
//! measured with; rerun the test and update [`DEFAULTS_MEASURED`] when the scene changes.

use std::fmt::Write as _;

/// The versions the measurements were taken with.
const MEASURED_WITH: &str =
    "MuJoCo 4.1.0 and numpy 2.4.6 from PyPI, Python 3.11, on this project's 2-core machine kind";

/// One playback: the scenario, whether and when it fell, the pelvis − plan at the end and its
/// largest absolute value per axis (mm), the largest tilt (degrees), the steps, the wall time of
/// the README's code (s).
struct Played {
    scenario: &'static str,
    fell: Option<f64>,
    end_mm: [f64; 3],
    max_mm: [f64; 3],
    tilt_deg: f64,
    steps: usize,
    wall_s: f64,
}

/// The built-in walks with the export's defaults, played by the README's code (the CI test's
/// printout).
const DEFAULTS_MEASURED: [Played; 2] = [
    Played {
        scenario: "flat",
        fell: None,
        end_mm: [-0.3, -1.9, -0.1],
        max_mm: [4.4, 6.1, 1.3],
        tilt_deg: 0.41,
        steps: 123_775,
        wall_s: 4.2,
    },
    Played {
        scenario: "slope-set-1",
        fell: None,
        end_mm: [1.5, 2.9, -0.1],
        max_mm: [5.6, 6.8, 2.1],
        tilt_deg: 0.53,
        steps: 198_951,
        wall_s: 8.4,
    },
];

/// The settings tried on the way, one row each: what differed from the defaults, then flat's
/// and slope set 1's largest pelvis − plan (mm, x / y / z) or the time of the fall.
const ALTERNATIVES: [(&str, &str, &str); 13] = [
    (
        "the export before #15: kp 2e4, 1 ms steps, impratio 1, solref 0.02",
        "16.8 / 54.2 / 6.1 (tilts 3.7°)",
        "**falls at 10.6 s**",
    ),
    (
        "kp 2e4, 1 ms steps, solref 0.02 (impratio 10)",
        "17.3 / 79.6 / 8.7",
        "24.7 / 88.6 / 9.5",
    ),
    (
        "kp 2e4, impratio 1, solref 0.02 (0.2 ms steps)",
        "18.7 / 53.7 / 5.7",
        "**falls at 10.9 s**",
    ),
    (
        "impratio 1, solref 0.02 (kp 1e5, 0.2 ms steps)",
        "7.9 / 9.0 / 1.7",
        "**falls at 12.6 s** (stance feet 38 mm off their footholds)",
    ),
    (
        "solref 0.02 (MuJoCo's default)",
        "5.3 / 6.5 / 1.8",
        "7.7 / 10.6 / 2.9",
    ),
    ("solref 0.005", "3.1 / 5.3 / 1.1", "6.5 / 10.8 / 1.7"),
    ("solref 0.002", "2.8 / 12.0 / 1.0", "**falls at 19.4 s**"),
    ("kp 5e4", "8.3 / 10.7 / 2.3", "10.9 / 15.8 / 3.7"),
    ("kp 2e5", "2.9 / 2.8 / 0.8", "4.8 / 8.3 / 1.6"),
    ("0.5 ms steps", "5.0 / 5.6 / 1.3", "7.7 / 11.0 / 2.1"),
    ("damping ratio 0.5", "4.4 / 6.1 / 1.3", "5.5 / 5.6 / 2.1"),
    ("damping ratio 2", "6.0 / 6.0 / 2.1", "6.6 / 9.7 / 2.3"),
    ("armature 0.1 kg·m²", "4.2 / 6.1 / 1.3", "5.7 / 6.1 / 2.2"),
];

fn mm(v: [f64; 3]) -> String {
    format!("{:.1} / {:.1} / {:.1}", v[0], v[1], v[2])
}

/// The section, Markdown, starting with its heading.
pub(crate) fn section() -> String {
    let mut s = String::from(
        "\n## MuJoCo: the exported scene, played as its README says\n\n\
         `wrenchwalk export mjcf PATTERN --scenario S --out DIR` writes a MuJoCo scene\n\
         (`DIR/scene.xml`), the joint references (`DIR/reference.csv`) and a README whose\n\
         Python block plays them open loop: reset to the pattern's first sample, then at every\n\
         time step each position servo's target is the reference interpolated at that time.\n\
         Every joint the pattern drives is servoed, within the URDF's effort limits; nothing\n\
         corrects the balance. The scene's settings and the reason for each value (the README of\n\
         every export has the same table):\n\n\
         | setting | default | why |\n|---|---|---|\n",
    );
    for setting in wrenchwalk::mjcf_scene_settings() {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} |",
            setting.name, setting.value, setting.reason
        );
    }
    let _ = write!(
        s,
        "\nThe built-in walks with these defaults, exported and played by the README's own code\n\
         (`crates/wrenchwalk/tests/mujoco`, which CI runs; measured with {MEASURED_WITH}). Pelvis −\n\
         plan is the simulated pelvis position against the pattern's at the same time:\n\n\
         | scenario | fell | pelvis − plan at the end, x / y / z (mm) | largest, x / y / z (mm) | largest tilt | time steps | wall time of the playback |\n\
         |---|---|---|---|---:|---:|---:|\n"
    );
    for p in &DEFAULTS_MEASURED {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.2}° | {} | {:.1} s |",
            p.scenario,
            p.fell
                .map_or("no".to_string(), |t| format!("**at {t:.1} s**")),
            mm(p.end_mm),
            mm(p.max_mm),
            p.tilt_deg,
            p.steps,
            p.wall_s,
        );
    }
    s.push_str(
        "\nA published robot, by hand (not in CI's test): TALOS (`talos_reduced.urdf` of\n\
         example-robot-data 6.0.0, 95 kg), its flat-ground scenario written by `wrenchwalk init`,\n\
         walked and exported with the defaults, played by the README's code: it walks to the end\n\
         (27.6 s, 138 100 steps, 7.2 s of wall time), the pelvis − plan largest 10.4 / 25.4 /\n\
         1.1 mm and −0.4 mm in height at the end, tilting 1.3° at most; the export before these\n\
         settings falls at 4.7 s.\n",
    );
    s.push_str(
        "\nThe test fails a walk whose pelvis leaves the plan's height by 5 cm or tilts by 10° at\n\
         any step (a fall), or strays more than 2 cm from the plan on any axis. The export before\n\
         these settings fails it: slope set 1 falls at 10.6 s, and flat ground, which stands to\n\
         the end with MuJoCo 4.1, rocks 5 cm sideways off the plan; its README's playback, a\n\
         Python loop over the actuators at every step, took 18.8 s on flat ground against\n\
         4.2 s now at five times as many steps.\n\n\
         Why the defaults are what they are: the same playback with one setting changed (the\n\
         others as the defaults; the largest pelvis − plan, mm):\n\n\
         | changed | flat ground | slope set 1 |\n|---|---|---|\n",
    );
    for (changed, flat, slope) in ALTERNATIVES {
        let _ = writeln!(s, "| {changed} | {flat} | {slope} |");
    }
    s.push_str(
        "\nTwo causes, each needed: with soft servos (kp 2e4) the whole robot rocks on its\n\
         stance foot during every swing, its centre of pressure running from heel to toe, and\n\
         the walks drift centimetres sideways; with MuJoCo's default friction impedance\n\
         (impratio 1) the loaded feet creep down slope set 1's 20° slopes until it falls,\n\
         whatever the servos. The contact time constant is second order: at 20 ms the loaded\n\
         sole sinks 0.8 mm and the other 0.3 mm, which leans the rigid robot towards its loaded\n\
         foot in double support; 10 ms halves that; 2 ms turns touch-downs into impacts.\n",
    );
    s
}
