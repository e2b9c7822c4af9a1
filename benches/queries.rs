//! The cone queries as the command line and the Python package make them (`wrenchwalk_io`'s
//! `PreparedCone`: the input checks, then the native solver with Clarabel as fallback), so
//! that the Python bench (`benches/python/queries.py`) has the Rust cost of the very same
//! queries to subtract.
//!
//! The cone is a double support (two tilted, yawed soles, 8 contacts, μ = 0.5) with moments
//! about the world origin, as the package's default; the queries are 1000 demands of a 75 kg
//! robot, inside and outside. With `WRENCHWALK_BENCH_OUT` set (by `cargo xtask bench`) the
//! contacts, the demands, each demand's `contains` answer and the cost per query of the loop
//! over them (timed as the Python bench times its calls: the median over repeats of the whole
//! set) are written there as `queries.json`, which the Python bench reads.

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use nalgebra::Vector3;
use wrenchwalk_cone::{FrictionModel, Wrench, WrenchCone};
use wrenchwalk_io::query::{ContactIn, PreparedCone, SolverChoice};

mod common;

use common::{Rng, contacts, cycle, demands};

/// The number of demands.
const QUERIES: usize = 1000;

/// The cone, as the package builds it, and the demands.
fn case() -> (Vec<ContactIn>, PreparedCone, Vec<[f64; 6]>) {
    let mut rng = Rng(19);
    let contacts: Vec<ContactIn> = contacts(2, &mut rng)
        .iter()
        .map(|c| ContactIn {
            position: c.position().into(),
            normal: c.normal().into(),
            friction: c.friction(),
        })
        .collect();
    let prepared = PreparedCone::new(
        &contacts,
        None,
        SolverChoice::Auto,
        FrictionModel::Exact,
        "bench",
    )
    .expect("a valid cone");
    // Demands about the world origin: the reference of the prepared cone.
    let about_origin = WrenchCone::new(
        prepared.cone().contacts(),
        Vector3::zeros(),
        FrictionModel::Exact,
    )
    .expect("a valid cone");
    let points = demands(&about_origin, &mut rng, QUERIES)
        .iter()
        .map(|w: &Wrench| std::array::from_fn(|i| w[i]))
        .collect();
    (contacts, prepared, points)
}

/// Repeats of the whole set of queries for [`per_query_us`] (the Python bench's).
const REPEATS: [(&str, usize); 2] = [("contains", 25), ("nearest", 7)];

/// The median over `repeats` runs of `query` on every point, per query, µs.
fn per_query_us(points: &[[f64; 6]], repeats: usize, query: impl Fn(&[f64; 6]) -> bool) -> f64 {
    let mut times: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = std::time::Instant::now();
            for p in points {
                black_box(query(black_box(p)));
            }
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2] / points.len() as f64 * 1e6
}

/// `queries.json`: what the Python bench needs to ask the same queries, check the answers and
/// compare its times.
fn write_case(contacts: &[ContactIn], prepared: &PreparedCone, points: &[[f64; 6]]) {
    let inside: Vec<bool> = points
        .iter()
        .map(|p| prepared.contains(p).expect("a finite demand"))
        .collect();
    let rust_us: serde_json::Map<String, serde_json::Value> = REPEATS
        .iter()
        .map(|&(name, repeats)| {
            let us = if name == "contains" {
                per_query_us(points, repeats, |p| prepared.contains(p).is_ok())
            } else {
                per_query_us(points, repeats, |p| prepared.nearest(p).is_ok())
            };
            (name.to_string(), us.into())
        })
        .collect();
    let json = serde_json::json!({
        "positions": contacts.iter().map(|c| c.position).collect::<Vec<_>>(),
        "normals": contacts.iter().map(|c| c.normal).collect::<Vec<_>>(),
        "friction": contacts.iter().map(|c| c.friction).collect::<Vec<_>>(),
        "wrenches": points,
        "inside": inside,
        "rust_us": rust_us,
    });
    common::write_report("queries.json", &json.to_string());
}

fn queries(c: &mut Criterion) {
    let (contacts, prepared, points) = case();
    if std::env::var_os("WRENCHWALK_BENCH_OUT").is_some() {
        write_case(&contacts, &prepared, &points);
    }
    let mut group = c.benchmark_group("queries");
    group.bench_function("contains/8", |b| {
        cycle(b, &points, |p| prepared.contains(p).ok())
    });
    group.bench_function("nearest/8", |b| {
        cycle(b, &points, |p| prepared.nearest(p).ok())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion(30, 500, 3);
    targets = queries
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
