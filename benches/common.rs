//! What the benches share: criterion's configuration, loading a fixture scenario with its
//! robot, and writing a report where `cargo xtask bench` asks for it.

// Each bench includes this module and uses only part of it.
#![allow(dead_code)]

use criterion::Criterion;
use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{Body, Scenario};

/// Criterion with `samples` samples, `warm_up_ms` of warm-up and `measurement_s` of
/// measurement per bench, then the command line's settings.
pub(crate) fn criterion(samples: usize, warm_up_ms: u64, measurement_s: u64) -> Criterion {
    Criterion::default()
        .sample_size(samples)
        .warm_up_time(std::time::Duration::from_millis(warm_up_ms))
        .measurement_time(std::time::Duration::from_secs(measurement_s))
        .configure_from_args()
}

/// The fixture scenario `name` (`fixtures/scenarios/<name>.toml`), its robot and their body.
pub(crate) fn load(name: &str) -> (Scenario, Robot, Body) {
    let s = Scenario::from_file(format!(
        "{}/../fixtures/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let robot = Robot::from_urdf_file(&s.robot.urdf).unwrap();
    let body = Body::new(robot.clone(), &s.robot).unwrap();
    (s, robot, body)
}

/// Writes `text` as `name` into the directory `WRENCHWALK_BENCH_OUT` names, if it is set (by
/// `cargo xtask bench`).
pub(crate) fn write_report(name: &str, text: &str) {
    if let Some(dir) = std::env::var_os("WRENCHWALK_BENCH_OUT") {
        let path = std::path::Path::new(&dir).join(name);
        if let Err(e) = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, text)) {
            eprintln!("bench: cannot write {}: {e}", path.display());
        }
    }
}
