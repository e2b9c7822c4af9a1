//! Whole-walk generation per scenario, and its real-time factor (duration walked ÷ generation
//! time), printed after criterion's timings; also written as `walk.json` into the directory
//! `WRENCHWALK_BENCH_OUT` names, when set (by `cargo xtask bench`, which writes
//! `docs/benchmarks.md`).

use std::hint::black_box;
use std::time::Instant;

use criterion::Criterion;
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::{Body, Options, Scenario, generate_with_body};

const SCENARIOS: [&str; 4] = ["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"];

fn load(name: &str) -> (Scenario, Body) {
    let s = Scenario::from_file(format!(
        "{}/../fixtures/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let robot = wrenchwalk_kinematics::Robot::from_urdf_file(&s.robot.urdf).unwrap();
    let body = Body::new(robot, &s.robot).unwrap();
    (s, body)
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(5))
        .configure_from_args();
    let test_mode = std::env::args().any(|a| a == "--test");
    let mut group = c.benchmark_group("walk");
    for name in SCENARIOS {
        let (s, body) = load(name);
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    generate_with_body(&s, &body, &AutoProjector::default(), &Options::default())
                        .unwrap(),
                )
            })
        });
    }
    group.finish();
    c.final_summary();
    if test_mode {
        return;
    }
    println!(
        "\n| scenario | walked | generation (median of 5) | real-time factor | without margins | without margins and w_A |"
    );
    println!("|---|---:|---:|---:|---:|---:|");
    let mut rows = Vec::new();
    for name in SCENARIOS {
        let (s, body) = load(name);
        let time = |o: Options| {
            let mut runs: Vec<(f64, f64, usize)> = (0..5)
                .map(|_| {
                    let t = Instant::now();
                    let g = generate_with_body(&s, &body, &AutoProjector::default(), &o).unwrap();
                    (
                        t.elapsed().as_secs_f64(),
                        g.pattern.duration(),
                        g.pattern.samples.len(),
                    )
                })
                .collect();
            runs.sort_by(|a, b| a.0.total_cmp(&b.0));
            runs[2]
        };
        let (full, walked, samples) = time(Options::default());
        let (lean, _, _) = time(Options {
            margin_stride: usize::MAX,
            ..Options::default()
        });
        let (point, _, _) = time(Options {
            margin_stride: usize::MAX,
            angular_momentum: false,
            ..Options::default()
        });
        println!(
            "| {name} | {walked:.1} s | {:.0} ms | {:.0}× | {:.0}× | {:.0}× |",
            full * 1e3,
            walked / full,
            walked / lean,
            walked / point
        );
        rows.push(format!(
            r#"{{"scenario": "{name}", "walked_s": {walked}, "samples": {samples}, "runs": 5, "generation_s": {{"full": {full}, "no_margins": {lean}, "no_margins_no_angular": {point}}}}}"#
        ));
    }
    if let Some(dir) = std::env::var_os("WRENCHWALK_BENCH_OUT") {
        let path = std::path::Path::new(&dir).join("walk.json");
        let text = format!("{{\"walks\": [\n  {}\n]}}\n", rows.join(",\n  "));
        if let Err(e) = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, text)) {
            eprintln!("bench: cannot write {}: {e}", path.display());
        }
    }
}
