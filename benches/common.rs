//! What the benches share: criterion's configuration, loading a fixture scenario with its
//! robot, and writing a report where `cargo xtask bench` asks for it.

// Each bench includes this module and uses only part of it.
#![allow(dead_code)]

use std::hint::black_box;

use criterion::Criterion;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_cone::{CentroidalState, Contact, FlatSole, Wrench, WrenchCone, dynamic_demand};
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

/// A seeded linear congruential generator: the benches' inputs are the same in every run.
pub(crate) struct Rng(pub u64);
impl Rng {
    /// Uniform in `[lo, hi)`.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// `soles` soles of 0.31 × 0.14 m, each tilted up to 15° and yawed, spread along x and y.
pub(crate) fn contacts(soles: usize, rng: &mut Rng) -> Vec<Contact> {
    let sole = FlatSole::new(0.31, 0.14).unwrap();
    (0..soles)
        .flat_map(|k| {
            let side = if k % 2 == 0 { 0.1 } else { -0.1 };
            let pose = Isometry3::from_parts(
                Translation3::new(0.15 * (k / 2) as f64, side, rng.uniform(0.0, 0.1)),
                UnitQuaternion::from_euler_angles(
                    rng.uniform(-0.25, 0.25),
                    rng.uniform(-0.25, 0.25),
                    rng.uniform(-0.3, 0.3),
                ),
            );
            sole.contacts(&pose, 0.5).unwrap()
        })
        .collect()
}

/// `count` demands `−w_G + w_L + w_A` of a 75 kg robot about the cone's reference: the CoM 0.8 m
/// above it, displaced up to ±0.25 m, accelerating up to 3 m/s², `L̇` up to 5 N·m.
pub(crate) fn demands(cone: &WrenchCone, rng: &mut Rng, count: usize) -> Vec<Wrench> {
    let c = cone.reference();
    (0..count)
        .map(|_| {
            let state = CentroidalState {
                mass: 75.0,
                com: c + Vector3::new(rng.uniform(-0.25, 0.25), rng.uniform(-0.2, 0.2), 0.8),
                acceleration: Vector3::new(
                    rng.uniform(-3.0, 3.0),
                    rng.uniform(-3.0, 3.0),
                    rng.uniform(-2.0, 2.0),
                ),
                angular_momentum_rate: Vector3::new(
                    rng.uniform(-5.0, 5.0),
                    rng.uniform(-5.0, 5.0),
                    rng.uniform(-5.0, 5.0),
                ),
            };
            dynamic_demand(&state, &c).unwrap()
        })
        .collect()
}

/// Times `query` on each of `inputs` in turn, one per iteration, so that criterion's mean is
/// over the whole set rather than one warm repeat.
pub(crate) fn cycle<T, R>(
    b: &mut criterion::Bencher<'_>,
    inputs: &[T],
    mut query: impl FnMut(&T) -> R,
) {
    let mut k = 0;
    b.iter(|| {
        k = (k + 1) % inputs.len();
        black_box(query(black_box(&inputs[k])))
    })
}
