//! Projection and ray-interval cost, native against Clarabel in one run.
//!
//! Also: ray intervals cold and warm-started along a CoM transfer, and the static CoM domain
//! over 64 directions.
//!
//! Cases: a single-support cone (one 0.31 m × 0.14 m sole, 4 contacts), a double-support cone
//! (two soles on different slopes, 8 contacts) and 16/32/64 contacts (soles of 4 corners spread
//! over rough ground). Query points are the demands `−w_G + w_L` of a 75 kg robot for random CoM
//! positions and accelerations, some inside the cone and some outside, fixed by a seed.
//! `cargo xtask bench` runs this with `WRENCHWALK_BENCH_OUT` set to a directory, where the
//! latency table is also written as `projection.json` (with every query's native time, for the
//! latency histograms); with criterion's estimates it becomes `docs/benchmarks.md`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group};
use nalgebra::Vector3;
use wrenchwalk_cone::{CentroidalState, FrictionModel, Wrench, WrenchCone, dynamic_demand};
use wrenchwalk_distance::{
    ClarabelProjector, ConeProjector, RayHint, RaySettings, ZhengChew, ray_interval_direct,
    ray_interval_warm, ray_interval_with,
};
use wrenchwalk_pattern::static_domain;

mod common;

use common::{Rng, contacts, cycle, demands};

fn projection(c: &mut Criterion) {
    let mut rng = Rng(7);
    let mut group = c.benchmark_group("projection");
    for soles in [1usize, 2, 4, 8, 16] {
        let cone =
            WrenchCone::about_centroid(&contacts(soles, &mut rng), FrictionModel::Exact).unwrap();
        let points = demands(&cone, &mut rng, 64);
        let m = cone.len();
        let native = ZhengChew::default();
        let clarabel = ClarabelProjector::default();
        let solvers: [(&str, &dyn ConeProjector); 2] =
            [("native", &native), ("clarabel", &clarabel)];
        for (name, solver) in solvers {
            group.bench_function(BenchmarkId::new(name, m), |b| {
                cycle(b, &points, |p| solver.project(&cone, p).ok())
            });
        }
    }
    group.finish();
}

fn rays(c: &mut Criterion) {
    let mut rng = Rng(11);
    let cone = WrenchCone::about_centroid(&contacts(2, &mut rng), FrictionModel::Exact).unwrap();
    let c0 = cone.reference();
    // −w_G at a statically stable CoM, along the linear-inertia wrench of a horizontal
    // acceleration: the query of the CoM transfer (paper §6).
    let rays: Vec<(Wrench, Wrench)> = (0..32)
        .map(|_| {
            let com = c0 + Vector3::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.8);
            let theta = rng.uniform(0.0, std::f64::consts::TAU);
            let a = Vector3::new(theta.cos(), theta.sin(), 0.0);
            let w0 = dynamic_demand(&CentroidalState::at_rest(75.0, com), &c0).unwrap();
            let wl = wrenchwalk_cone::linear_inertia_wrench(75.0, &com, &a, &c0).unwrap();
            (w0, wl)
        })
        .collect();
    let mut group = c.benchmark_group("ray");
    let native = ZhengChew::default();
    // The walk finished by Newton (`RaySettings::newton`, the default); the walk alone below.
    let newton = RaySettings::default();
    group.bench_function("native/8", |b| {
        cycle(b, &rays, |(w0, wl)| {
            ray_interval_with(&native, &cone, w0, wl, &newton).ok()
        })
    });
    group.bench_function("clarabel/8", |b| {
        cycle(b, &rays, |(w0, wl)| ray_interval_direct(&cone, w0, wl).ok())
    });
    // As in a CoM transfer: one ray per 5 ms time step, the CoM moving 1 mm along the
    // transfer's line between them, each warm-started from the one before (its `λmax` and
    // the active sets of its end points, `RayHint`). The first ray of the cycle is warm
    // started from the last one, 128 mm back along the line: a miss the hint must survive.
    let line = Vector3::new(1.0, 0.4, 0.0).normalize();
    let transfer: Vec<(Wrench, Wrench)> = (0..128)
        .map(|k| {
            let com = c0 + Vector3::new(-0.064, -0.0256, 0.8) + line * (k as f64 * 1e-3);
            let w0 = dynamic_demand(&CentroidalState::at_rest(75.0, com), &c0).unwrap();
            let wl = wrenchwalk_cone::linear_inertia_wrench(75.0, &com, &line, &c0).unwrap();
            (w0, wl)
        })
        .collect();
    let mut hint = RayHint::default();
    group.bench_function("native_warm/8", |b| {
        cycle(b, &transfer, |(w0, wl)| {
            ray_interval_warm(&native, &cone, w0, wl, &newton, &mut hint).ok()
        })
    });
    group.bench_function("native_cold_transfer/8", |b| {
        cycle(b, &transfer, |(w0, wl)| {
            ray_interval_with(&native, &cone, w0, wl, &newton).ok()
        })
    });
    // The same without Newton's finish (on by default): the walk of eq. (10)–(11) alone, warm
    // started likewise.
    let walk_only = RaySettings {
        newton: false,
        ..RaySettings::default()
    };
    group.bench_function("walk_only/8", |b| {
        cycle(b, &rays, |(w0, wl)| {
            ray_interval_with(&native, &cone, w0, wl, &walk_only).ok()
        })
    });
    let mut hint = RayHint::default();
    group.bench_function("walk_only_warm/8", |b| {
        cycle(b, &transfer, |(w0, wl)| {
            ray_interval_warm(&native, &cone, w0, wl, &walk_only, &mut hint).ok()
        })
    });
    group.finish();
}

/// The statically stable CoM domain of the double-support contacts over K = 64 directions
/// (paper §5: 64 ray intervals from the contacts' centroid), as the generator computes it
/// once per support.
fn domains(c: &mut Criterion) {
    let mut rng = Rng(11);
    let contacts = contacts(2, &mut rng);
    let native = ZhengChew::default();
    let mut group = c.benchmark_group("domain");
    group.bench_function("native/64", |b| {
        b.iter(|| static_domain(&native, black_box(&contacts), 75.0, 64).unwrap())
    });
    group.finish();
}

/// Per-query latency distribution (criterion reports means over the cycled queries; a
/// controller cares about the median and the tail), printed as a Markdown table with the
/// native-to-Clarabel ratio of medians, all measured in this one run.
fn latency_table() {
    let mut rng = Rng(7);
    println!(
        "\n| contacts | native median | native p90 | native p99 | native iterations (median / p90) | Clarabel median | Clarabel p99 | median ratio |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut rows = Vec::new();
    for soles in [1usize, 2, 4, 8, 16] {
        let cone =
            WrenchCone::about_centroid(&contacts(soles, &mut rng), FrictionModel::Exact).unwrap();
        let points = demands(&cone, &mut rng, 2000);
        let native = ZhengChew::default();
        let clarabel = ClarabelProjector::default();
        let time = |f: &dyn Fn(&Wrench) -> usize| -> (Vec<f64>, Vec<usize>) {
            let mut t = Vec::with_capacity(points.len());
            let mut it = Vec::with_capacity(points.len());
            for p in &points {
                let start = std::time::Instant::now();
                let n = f(black_box(p));
                t.push(start.elapsed().as_secs_f64() * 1e6);
                it.push(n);
            }
            t.sort_by(f64::total_cmp);
            it.sort();
            (t, it)
        };
        let q = |v: &[f64], f: f64| v[((v.len() - 1) as f64 * f) as usize];
        let (tn, itn) = time(&|p| native.project(&cone, p).map(|r| r.iterations).unwrap_or(0));
        let (tc, _) = time(&|p| {
            clarabel
                .project(&cone, p)
                .map(|r| r.iterations)
                .unwrap_or(0)
        });
        let (n50, n90, n99) = (q(&tn, 0.5), q(&tn, 0.9), q(&tn, 0.99));
        let (i50, i90) = (itn[itn.len() / 2], itn[itn.len() * 9 / 10]);
        let (c50, c90, c99) = (q(&tc, 0.5), q(&tc, 0.9), q(&tc, 0.99));
        let (m, queries) = (cone.len(), points.len());
        println!(
            "| {m} | {n50:.2} µs | {n90:.2} µs | {n99:.2} µs | {i50} / {i90} | {c50:.1} µs | {c99:.1} µs | {:.0}× |",
            c50 / n50
        );
        let all: Vec<String> = tn.iter().map(|t| format!("{t:.4}")).collect();
        rows.push(format!(
            r#"{{"contacts": {m}, "queries": {queries}, "native_us": {{"median": {n50}, "p90": {n90}, "p99": {n99}}}, "native_iterations": {{"median": {i50}, "p90": {i90}}}, "clarabel_us": {{"median": {c50}, "p90": {c90}, "p99": {c99}}}, "native_us_all": [{}]}}"#,
            all.join(", ")
        ));
    }
    common::write_report(
        "projection.json",
        &format!("{{\"latency\": [\n  {}\n]}}\n", rows.join(",\n  ")),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = projection, rays, domains
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // Skipped when criterion runs in test mode (`cargo test --benches`).
    if !std::env::args().any(|a| a == "--test") {
        latency_table();
    }
}
