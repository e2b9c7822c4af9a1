//! Whole-walk generation per scenario, and its real-time factor (duration walked ÷ generation
//! time), printed after criterion's timings; also written as `walk.json` into the directory
//! `WRENCHWALK_BENCH_OUT` names, when set (by `cargo xtask bench`, which writes
//! `docs/benchmarks.md`).

use std::hint::black_box;
use std::time::Instant;

use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::{Options, generate_with_body};

mod common;

const SCENARIOS: [&str; 4] = ["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"];

fn main() {
    let mut c = common::criterion(10, 500, 5);
    let test_mode = std::env::args().any(|a| a == "--test");
    let mut group = c.benchmark_group("walk");
    for name in SCENARIOS {
        let (s, _, body) = common::load(name);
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
        let (s, _, body) = common::load(name);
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
    common::write_report(
        "walk.json",
        &format!("{{\"walks\": [\n  {}\n]}}\n", rows.join(",\n  ")),
    );
}
