//! `walk` on broken and extreme scenarios (issue #17): coarse time steps, feet on one spot,
//! root links that are not there, scenarios far from the origin, unbounded durations and
//! rates; every error names the file, the field or step, and the likely cause.

use crate::walk_scenarios::{Files, assert_sane};

use wrenchwalk_pattern::bounds::{MAX_TIME_STEP, MIN_SWING_SAMPLES};

const FLAT: &str = "scenarios/flat.toml";
const FLAT_PLAN: &str = "footsteps/flat.toml";

fn error(files: &Files, name: &str) -> String {
    match files.walk(name) {
        Ok(_) => panic!("{name}: walked, expected an error"),
        Err(e) => e.to_string(),
    }
}

/// Walking the flat scenario with `[table] key = value` fails naming the scenario file and
/// `table.key`.
fn assert_refused(table: &str, key: &str, value: &str) {
    let mut files = Files::fixtures();
    files.set(FLAT, table, key, value);
    let e = error(&files, "flat");
    assert!(
        e.contains("fixtures/scenarios/flat.toml") && e.contains(&format!("{table}.{key}")),
        "{key} = {value}: {e}"
    );
}

#[test]
fn the_longest_time_step_allowed_walks_at_increasing_times_and_a_longer_one_is_refused() {
    // At T = 0.15 s the rise (11 cm) was "braked" from rest in no time: two samples at one
    // time, which `check` refused.
    let mut files = Files::fixtures();
    files.set(FLAT, "gait", "time_step", &MAX_TIME_STEP.to_string());
    let g = files.walk("flat").unwrap();
    assert_sane(&g, "flat at the longest time step");
    for t in ["0.15", "0.051", "1e300"] {
        assert_refused("gait", "time_step", t);
    }
    // Relative to the swing: fewer than MIN_SWING_SAMPLES samples per swing.
    let mut files = Files::fixtures();
    files.set(FLAT, "gait", "time_step", "0.04");
    files.set(
        FLAT,
        "gait",
        "swing_duration",
        &(0.04 * (MIN_SWING_SAMPLES - 1.0)).to_string(),
    );
    let e = error(&files, "flat");
    assert!(e.contains("gait.time_step") && e.contains("swing"), "{e}");
}

#[test]
fn a_short_transfer_at_a_long_time_step_never_repeats_a_time() {
    use nalgebra::{Isometry3, Vector3};
    use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone};
    use wrenchwalk_distance::AutoProjector;
    use wrenchwalk_pattern::{PointMass, TransferSettings, transfer};

    let sole = FlatSole::new(0.31, 0.14).unwrap();
    let feet = [0.1, -0.1].map(|y| Isometry3::translation(0.0, y, 0.0));
    let contacts = sole.contacts_at(&feet, 0.5).unwrap();
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    for (length, t) in [(0.11, 0.15), (0.01, 0.05), (1e-6, 0.05), (0.3, 0.02)] {
        let settings = TransferSettings {
            k: 0.3,
            time_step: t,
            max_samples: 10_000,
            max_speed: f64::INFINITY,
            max_jerk: 20.0,
        };
        let from = Vector3::new(0.0, 0.0, 0.72);
        let samples = transfer(
            &AutoProjector::default(),
            &cone,
            75.0,
            from,
            from + Vector3::new(0.0, 0.0, length),
            &settings,
            &mut PointMass,
        )
        .unwrap();
        assert!(samples.len() >= 2, "{length} m at {t} s");
        for s in &samples[1..] {
            assert!(
                s.dt > 0.0,
                "{length} m at {t} s: a sample {} s after the last",
                s.dt
            );
        }
    }
}

#[test]
fn two_feet_on_one_spot_are_refused_naming_the_step_and_the_plan() {
    // At the start: the right foot 5 cm beside the left (soles 14 cm wide); then step 2
    // (right) landing on the left foot of step 1.
    for (from, to, step) in [
        (
            "right = { x = 0.000000, y = -0.100000",
            "right = { x = 0.000000, y = 0.050000",
            "start",
        ),
        (
            "x = 0.500000\ny = -0.100000",
            "x = 0.300000\ny = 0.050000",
            "step 2",
        ),
    ] {
        let mut files = Files::fixtures();
        let plan = files.text(FLAT_PLAN);
        *plan = plan.replacen(from, to, 1);
        let e = error(&files, "flat");
        assert!(
            e.contains("footsteps/flat.toml") && e.contains(step) && e.contains("overlap"),
            "{e}"
        );
    }
}

#[test]
fn a_root_link_that_is_not_the_urdf_root_is_refused() {
    for root in ["\"nothing\"", "\"l_sole\""] {
        assert_refused("robot", "root_link", root);
    }
}

/// `text` with every `x = …` and `y = …` number moved by `dx`, `dy`.
fn shifted(text: &str, dx: f64, dy: f64) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let mut rest = line;
        let mut done = String::new();
        while let Some(i) = rest.find(" = ") {
            let key_start = rest[..i].rfind([' ', '{']).map_or(0, |j| j + 1);
            let key = &rest[key_start..i];
            let value_end = rest[i + 3..]
                .find([',', ' ', '}'])
                .map_or(rest.len(), |j| i + 3 + j);
            let shift = match key {
                "x" => Some(dx),
                "y" => Some(dy),
                _ => None,
            };
            match (shift, rest[i + 3..value_end].parse::<f64>()) {
                (Some(d), Ok(v)) => {
                    done.push_str(&rest[..i + 3]);
                    done.push_str(&format!("{:.6}", v + d));
                }
                _ => done.push_str(&rest[..value_end]),
            }
            rest = &rest[value_end..];
        }
        done.push_str(rest);
        out.push_str(&done);
        out.push('\n');
    }
    out
}

#[test]
fn a_walk_translated_far_from_the_origin_is_the_same_walk_translated() {
    let files = Files::fixtures();
    let home = files.walk("flat").unwrap();
    for d in [1e3, 1e5] {
        let (dx, dy) = (d, -0.5 * d);
        let mut far = Files::fixtures();
        let plan = far.text(FLAT_PLAN);
        *plan = shifted(plan, dx, dy);
        assert!(plan.contains(&format!("{:.6}", dx + 0.25)), "{plan}");
        let g = far
            .walk("flat")
            .unwrap_or_else(|e| panic!("translated by {d} m: {e}"));
        let (a, b) = (&home.pattern.samples, &g.pattern.samples);
        assert_eq!(a.len(), b.len(), "{d} m: samples");
        // The footholds are given to 1e-6 m in the file and an f64 keeps 1e5 m to ~1e-11 m:
        // the walk is computed about the start stance, so it moves by that much and no more.
        // 1e-7 m (and rad) is a thousand times the CoM tracking tolerance.
        let tol = 1e-7;
        let shift = nalgebra::Vector3::new(dx, dy, 0.0);
        for (k, (sa, sb)) in a.iter().zip(b).enumerate() {
            assert!((sa.t - sb.t).abs() < tol, "{d} m: sample {k} time");
            assert_eq!(
                (sa.phase, sa.step),
                (sb.phase, sb.step),
                "{d} m: sample {k}"
            );
            let off = |p: nalgebra::Vector3<f64>, q: nalgebra::Vector3<f64>| (q - p - shift).norm();
            assert!(
                off(sa.com.position, sb.com.position) < tol,
                "{d} m: {k} CoM"
            );
            assert!(
                off(sa.pelvis.translation.vector, sb.pelvis.translation.vector) < tol,
                "{d} m: {k} pelvis"
            );
            for side in 0..2 {
                assert!(
                    off(
                        sa.soles[side].translation.vector,
                        sb.soles[side].translation.vector
                    ) < tol,
                    "{d} m: {k} sole {side}"
                );
            }
            assert!(
                (sa.com.velocity - sb.com.velocity).norm() < tol,
                "{d} m: {k}"
            );
            assert!((&sa.q - &sb.q).amax() < tol, "{d} m: sample {k} joints");
        }
    }
}

#[test]
fn durations_and_rates_beyond_their_bounds_are_refused_on_loading() {
    // Each value once panicked, aborted, ran for minutes or never ended.
    for (table, key, value) in [
        ("gait", "swing_duration", "1e300"),
        ("gait", "swing_duration", "1e7"),
        ("gait", "swing_duration", "1e4"),
        ("gait", "friction", "1e-9"),
        ("gait", "friction", "1e12"),
        ("gait", "directions", "100000"),
        ("gait", "com_height", "1e300"),
        ("gait", "swing_height", "1e9"),
        ("robot", "sole_length", "1e9"),
        ("gait", "time_step", "1e-9"),
    ] {
        let mut files = Files::fixtures();
        files.set(FLAT, table, key, value);
        let e = files
            .load("flat")
            .map(|_| ())
            .expect_err(&format!("{key} = {value} loaded"))
            .to_string();
        assert!(
            e.contains("fixtures/scenarios/flat.toml") && e.contains(&format!("{table}.{key}")),
            "{key} = {value}: {e}"
        );
    }
    // The plan's counts and coordinates.
    let mut files = Files::fixtures();
    let plan = files.text(FLAT_PLAN);
    *plan = plan.replacen("x = 0.250000", "x = 1e300", 1);
    let e = files.load("flat").map(|_| ()).unwrap_err().to_string();
    assert!(
        e.contains("footsteps/flat.toml") && e.contains("step[0].x"),
        "{e}"
    );
    let mut files = Files::fixtures();
    let plan = files.text(FLAT_PLAN);
    let step = "\n[[step]]\nfoot = \"right\"\nx = 1.5\ny = -0.1\nyaw_deg = 0\n[[step]]\nfoot = \"left\"\nx = 1.5\ny = 0.1\nyaw_deg = 0\n";
    plan.push_str(&step.repeat(501));
    let e = files.load("flat").map(|_| ()).unwrap_err().to_string();
    assert!(
        e.contains("footsteps/flat.toml") && e.contains("at most"),
        "{e}"
    );
}
