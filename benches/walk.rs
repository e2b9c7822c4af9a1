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
    let linearity = steps_against_cost();
    let several = several_at_once();
    common::write_report(
        "walk.json",
        &format!(
            "{{\"walks\": [\n  {}\n],\n\"linearity\": {linearity},\n\"several\": {several}}}\n",
            rows.join(",\n  ")
        ),
    );
}

/// The four scenarios generated in one call, scheduled as `wrenchwalk walk S1 S2 S3 S4 --jobs
/// N` and the Python package's `walk_many` schedule them (`wrenchwalk_io::longest_first`), on 1
/// and on 2 threads, in turn; median of 5 runs each, as JSON.
fn several_at_once() -> String {
    let loaded: Vec<_> = SCENARIOS.iter().map(|name| common::load(name)).collect();
    let pools = [1, 2].map(|threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    });
    let once = |pool: &rayon::ThreadPool| {
        let t = Instant::now();
        let samples = wrenchwalk_io::longest_first(
            pool,
            &loaded,
            |(s, _, _)| s.footsteps.steps.len(),
            |(s, _, body)| {
                generate_with_body(s, body, &AutoProjector::default(), &Options::default())
                    .unwrap()
                    .pattern
                    .samples
                    .len()
            },
        );
        black_box(samples);
        t.elapsed().as_secs_f64()
    };
    // One thread and two in turn, five times, so that the machine's load moves both alike.
    let mut runs: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for _ in 0..5 {
        for (times, pool) in runs.iter_mut().zip(&pools) {
            times.push(once(pool));
        }
    }
    let [one, two] = runs.map(|mut times| {
        times.sort_by(f64::total_cmp);
        times[2]
    });
    println!(
        "{} scenarios in one call: {:.0} ms on 1 thread, {:.0} ms on 2 ({:.2}x)",
        SCENARIOS.len(),
        one * 1e3,
        two * 1e3,
        one / two
    );
    format!(
        r#"{{"scenarios": {}, "one_thread_s": {one}, "two_threads_s": {two}}}"#,
        SCENARIOS.len()
    )
}

/// Slope set 1 with its five slopes walked `sets` times over (the set returns to its starting
/// height, so the copies join): the terrain's slope pieces repeated between its flat approach
/// and exit, the ten steps on the slopes repeated one set's run further on each time, the two
/// exit steps after the last.
fn repeated_slope_set(sets: usize) -> wrenchwalk_pattern::Scenario {
    let (mut s, _, _) = common::load("slope-set-1");
    let text = std::fs::read_to_string(&s.terrain_file).unwrap();
    let pieces: Vec<&str> = text.split("[[slopes.piece]]").collect();
    // pieces[0]: the header; [1]: the flat approach; [2..7]: the slopes; [7]: the flat exit.
    assert_eq!(pieces.len(), 8, "slope set 1's terrain has changed shape");
    let mut repeated = format!("{}[[slopes.piece]]{}", pieces[0], pieces[1]);
    for _ in 0..sets {
        for piece in &pieces[2..7] {
            repeated += &format!("[[slopes.piece]]{piece}");
        }
    }
    repeated += &format!("[[slopes.piece]]{}", pieces[7]);
    let dir = s.terrain_file.parent().unwrap().to_path_buf();
    s.terrain = wrenchwalk_terrain::Terrain::from_toml_str(&repeated, "repeated slope set 1", &dir)
        .unwrap();
    // One set's horizontal run: the five slopes' lengths along their surfaces, projected.
    let run: f64 = [
        (20.0f64, 0.35),
        (-10.0, 0.4),
        (10.0, 0.4),
        (-15.0, 0.35),
        (-5.0, 0.334),
    ]
    .iter()
    .map(|(deg, len)| len * deg.to_radians().cos())
    .sum();
    let (on_slopes, exit) = s.footsteps.steps.split_at(10);
    let mut steps = Vec::new();
    for k in 0..sets {
        for step in on_slopes {
            let mut step = *step;
            step.foothold.x += k as f64 * run;
            steps.push(step);
        }
    }
    for step in exit {
        let mut step = *step;
        step.foothold.x += (sets - 1) as f64 * run;
        steps.push(step);
    }
    s.footsteps.steps = steps;
    s
}

/// The generator's cost per step on slope set 1 and on the same walked six times over (62
/// steps), median of 3 runs each, as JSON.
fn steps_against_cost() -> String {
    let (short, _, body) = common::load("slope-set-1");
    let long = repeated_slope_set(6);
    let time = |s: &wrenchwalk_pattern::Scenario| {
        let mut runs: Vec<(f64, f64)> = (0..3)
            .map(|_| {
                let t = Instant::now();
                let g =
                    generate_with_body(s, &body, &AutoProjector::default(), &Options::default())
                        .unwrap();
                (t.elapsed().as_secs_f64(), g.pattern.duration())
            })
            .collect();
        runs.sort_by(|a, b| a.0.total_cmp(&b.0));
        runs[1]
    };
    let row = |s: &wrenchwalk_pattern::Scenario| {
        let (generation, walked) = time(s);
        let steps = s.footsteps.steps.len();
        println!(
            "{steps} steps: {:.0} ms, {:.2} ms per step, {walked:.1} s walked",
            generation * 1e3,
            generation / steps as f64 * 1e3
        );
        format!(r#"{{"steps": {steps}, "generation_s": {generation}, "walked_s": {walked}}}"#)
    };
    format!("[{}, {}]", row(&short), row(&long))
}
