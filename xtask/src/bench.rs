//! `cargo xtask bench`: runs the criterion benches and writes `docs/benchmarks.md` from what
//! they measured, with the machine it ran on.
//!
//! The benches print their tables and, with `WRENCHWALK_BENCH_OUT` set, write them as JSON
//! (`projection.json`, `walk.json`); criterion's own estimates are read from
//! `target/criterion/**/new/`. Only results written during this run are used, so a bench that
//! failed cannot leave an old figure in the page.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

use serde_json::Value;

use crate::generated::GeneratedFile;

/// This generator, as the generated page names it.
const SOURCE: &str = "xtask/src/bench.rs";

/// The benches, as `(package, bench)`, in the order they run.
const BENCHES: [(&str, &str); 5] = [
    ("wrenchwalk-benches", "projection"),
    ("wrenchwalk-benches", "walk"),
    ("wrenchwalk-benches", "ik"),
    ("wrenchwalk-benches", "torques"),
    ("wrenchwalk-benches", "queries"),
];

/// The Python bench, run after `queries` on the cone and demands it wrote.
const PYTHON_BENCH: &str = "benches/python/queries.py";

/// The goals the benches are held to (the performance issue, re-scoped; the ratio is the core
/// issue's): the 8-contact cone's median and p99, the 64-contact p99, Clarabel over native,
/// the ray interval's mean cold and warm-started, the static domain over 64 directions, the
/// walk's real-time factor on slope set 1.
const GOAL_NATIVE_MEDIAN_US: f64 = 1.5;
const GOAL_NATIVE_P99_US: f64 = 5.0;
const GOAL_P99_64_US: f64 = 10.0;
const GOAL_RATIO: f64 = 100.0;
const GOAL_RAY_MEAN_US: f64 = 8.0;
const GOAL_WARM_RAY_US: f64 = 2.0;
const GOAL_DOMAIN_MS: f64 = 0.3;
const GOAL_REAL_TIME: f64 = 400.0;
/// The longest walk's cost per step may differ from the 12-step walk's by this fraction.
const GOAL_PER_STEP: f64 = 0.10;
/// Least speed-up of several scenarios in one call on 2 threads over 1.
const GOAL_TWO_THREADS: f64 = 1.8;

/// The p99 goals by number of contacts, as the latency figure marks them.
pub(crate) const P99_GOALS: [(u64, f64); 2] = [(8, GOAL_NATIVE_P99_US), (64, GOAL_P99_64_US)];

/// One row of the projection bench's latency table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Latency {
    pub contacts: u64,
    pub queries: u64,
    pub native_median: f64,
    pub native_p90: f64,
    pub native_p99: f64,
    pub iterations_median: u64,
    pub iterations_p90: u64,
    pub clarabel_median: f64,
    pub clarabel_p99: f64,
    /// Every query's native time, µs, sorted (empty when the bench did not write them).
    pub samples: Vec<f64>,
}

/// One row of the walk bench: seconds walked and generation times (median of the runs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WalkTiming {
    pub scenario: String,
    pub walked: f64,
    /// Samples of the pattern (one per time step).
    pub samples: u64,
    pub runs: u64,
    pub full: f64,
    pub no_margins: f64,
    pub point_mass: f64,
}

/// One query's cost (µs per query): the Rust loop, one `(n, 6)` call from Python, and one
/// call per wrench from Python.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PythonQuery {
    pub rust: f64,
    pub batched: f64,
    pub single: f64,
    /// The median of the per-repeat difference single − batched: the cost of one call.
    pub per_call: f64,
}

/// What the Python bench measured, with the same queries' cost from Rust.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PythonCalls {
    /// The interpreter, numpy and package versions, as one line.
    pub versions: String,
    pub queries: u64,
    pub contacts: u64,
    /// `(query, costs)` for `contains` and `nearest`.
    pub rows: Vec<(String, PythonQuery)>,
}

/// Parses the Python bench's output.
pub(crate) fn parse_python(text: &str) -> Result<PythonCalls, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("python.json: {e}"))?;
    let text_field = |key: &str| {
        v[key]
            .as_str()
            .map(str::to_string)
            .ok_or_else(|| format!("python.json: no `{key}`"))
    };
    let rows = ["contains", "nearest"]
        .into_iter()
        .map(|q| {
            Ok((
                q.to_string(),
                PythonQuery {
                    rust: field(&v, &["rust_us", q])?,
                    batched: field(&v, &[q, "batched_us"])?,
                    single: field(&v, &[q, "single_us"])?,
                    per_call: field(&v, &[q, "per_call_us"])?,
                },
            ))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(PythonCalls {
        versions: format!(
            "Python {}, numpy {}, wrenchwalk {}",
            text_field("python")?,
            text_field("numpy")?,
            text_field("wrenchwalk")?
        ),
        queries: field(&v, &["queries"])? as u64,
        contacts: field(&v, &["contacts"])? as u64,
        rows,
    })
}

/// Everything one `cargo xtask bench` measured.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Report {
    /// Lines describing the machine and the toolchain.
    pub machine: Vec<String>,
    pub latency: Vec<Latency>,
    /// Criterion's mean time per call, seconds, by benchmark id (`projection/native/8`).
    pub means: Vec<(String, f64)>,
    pub walks: Vec<WalkTiming>,
    /// Slope set 1 and the same walked several times over: `(steps, generation s, walked s)`.
    pub by_steps: Vec<(u64, f64, f64)>,
    /// The four scenarios in one call: `(scenarios, seconds on 1 thread, seconds on 2)`.
    pub several: Option<(u64, f64, f64)>,
    /// The Python bench, when `WRENCHWALK_PYTHON` named an interpreter.
    pub python: Option<PythonCalls>,
}

impl Report {
    fn mean(&self, id: &str) -> Option<f64> {
        self.means.iter().find(|(k, _)| k == id).map(|(_, v)| *v)
    }
}

fn field(v: &Value, path: &[&str]) -> Result<f64, String> {
    let mut at = v;
    for key in path {
        at = &at[*key];
    }
    at.as_f64()
        .ok_or_else(|| format!("bench output: no number at {}", path.join(".")))
}

/// Parses the projection bench's `projection.json`.
pub(crate) fn parse_latency(text: &str) -> Result<Vec<Latency>, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("projection.json: {e}"))?;
    let rows = v["latency"]
        .as_array()
        .ok_or("projection.json: no `latency` array")?;
    rows.iter()
        .map(|r| {
            Ok(Latency {
                contacts: field(r, &["contacts"])? as u64,
                queries: field(r, &["queries"])? as u64,
                native_median: field(r, &["native_us", "median"])?,
                native_p90: field(r, &["native_us", "p90"])?,
                native_p99: field(r, &["native_us", "p99"])?,
                iterations_median: field(r, &["native_iterations", "median"])? as u64,
                iterations_p90: field(r, &["native_iterations", "p90"])? as u64,
                clarabel_median: field(r, &["clarabel_us", "median"])?,
                clarabel_p99: field(r, &["clarabel_us", "p99"])?,
                samples: match r.get("native_us_all") {
                    None => Vec::new(),
                    Some(all) => {
                        let mut all = all
                            .as_array()
                            .and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<_>>>())
                            .ok_or("projection.json: `native_us_all` is not a list of numbers")?;
                        all.sort_by(f64::total_cmp);
                        all
                    }
                },
            })
        })
        .collect()
}

/// The walk bench's cost against the number of steps (`walk.json`'s `linearity`), if written.
pub(crate) fn parse_by_steps(text: &str) -> Result<Vec<(u64, f64, f64)>, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("walk.json: {e}"))?;
    let Some(rows) = v.get("linearity") else {
        return Ok(Vec::new());
    };
    rows.as_array()
        .ok_or("walk.json: `linearity` is not a list")?
        .iter()
        .map(|r| {
            Ok((
                field(r, &["steps"])? as u64,
                field(r, &["generation_s"])?,
                field(r, &["walked_s"])?,
            ))
        })
        .collect()
}

/// The walk bench's several-scenarios-in-one-call timing, when it has one.
pub(crate) fn parse_several(text: &str) -> Result<Option<(u64, f64, f64)>, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("walk.json: {e}"))?;
    let Some(r) = v.get("several") else {
        return Ok(None);
    };
    Ok(Some((
        field(r, &["scenarios"])? as u64,
        field(r, &["one_thread_s"])?,
        field(r, &["two_threads_s"])?,
    )))
}

/// Parses the walk bench's `walk.json`.
pub(crate) fn parse_walks(text: &str) -> Result<Vec<WalkTiming>, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("walk.json: {e}"))?;
    let rows = v["walks"].as_array().ok_or("walk.json: no `walks` array")?;
    rows.iter()
        .map(|r| {
            Ok(WalkTiming {
                scenario: r["scenario"]
                    .as_str()
                    .ok_or("walk.json: a row without `scenario`")?
                    .to_string(),
                walked: field(r, &["walked_s"])?,
                samples: field(r, &["samples"])? as u64,
                runs: field(r, &["runs"])? as u64,
                full: field(r, &["generation_s", "full"])?,
                no_margins: field(r, &["generation_s", "no_margins"])?,
                point_mass: field(r, &["generation_s", "no_margins_no_angular"])?,
            })
        })
        .collect()
}

/// Criterion's mean per call (seconds) of every benchmark under `criterion_dir` whose results
/// were written at or after `since`, by full id.
fn criterion_means(criterion_dir: &Path, since: SystemTime) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let mut stack = vec![criterion_dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let in_new = path.parent().and_then(Path::file_name) == Some("new".as_ref());
            if !(in_new && path.file_name() == Some("estimates.json".as_ref())) {
                continue;
            }
            let fresh = entry
                .metadata()
                .and_then(|m| m.modified())
                .is_ok_and(|t| t >= since);
            let read = |p: PathBuf| -> Option<Value> {
                serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
            };
            let id = path
                .parent()
                .map(|d| d.join("benchmark.json"))
                .and_then(read)
                .and_then(|v| v["full_id"].as_str().map(str::to_string));
            let mean = read(path.clone()).and_then(|v| v["mean"]["point_estimate"].as_f64());
            if let (true, Some(id), Some(ns)) = (fresh, id, mean) {
                out.push((id, ns * 1e-9));
            }
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn first_line(cmd: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(cmd).args(args).output().ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    text.lines()
        .next()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(str::to_string)
}

/// `YYYY-MM-DD` (UTC) of a time since the Unix epoch (the civil-from-days algorithm).
fn utc_date(t: SystemTime) -> String {
    let days = t
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400) as i64;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

/// The machine: CPU model and count, memory, kernel, rustc, date, commit.
fn machine(root: &Path) -> Vec<String> {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find_map(|l| l.strip_prefix("model name"))
        .and_then(|l| l.split_once(':'))
        .map_or("unknown CPU".to_string(), |(_, m)| m.trim().to_string());
    let cpus = cpuinfo
        .lines()
        .filter(|l| l.starts_with("processor"))
        .count();
    let memory = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            m.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or("unknown".to_string(), |kb| {
            format!("{:.0} GiB", kb / 1024.0 / 1024.0)
        });
    let kernel = std::fs::read_to_string("/proc/sys/kernel/osrelease")
        .map_or("unknown".to_string(), |k| k.trim().to_string());
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let rustc = first_line(&rustc, &["-V"]).unwrap_or_else(|| "rustc (unknown version)".into());
    let root_s = root.display().to_string();
    let commit = first_line("git", &["-C", &root_s, "rev-parse", "--short", "HEAD"]);
    let dirty = first_line("git", &["-C", &root_s, "status", "--porcelain"]).is_some();
    let mut lines = vec![
        format!("CPU: {model}, {cpus} logical CPUs; memory {memory}; Linux {kernel}"),
        format!("Toolchain: {rustc}; release profile"),
        format!("Date: {}", utc_date(SystemTime::now())),
    ];
    if let Some(c) = commit {
        let note = if dirty {
            " (with uncommitted changes)"
        } else {
            ""
        };
        lines.push(format!("Commit: {c}{note}"));
    }
    lines
}

fn us(seconds: f64) -> String {
    let us = seconds * 1e6;
    if us >= 1000.0 {
        format!("{:.2} ms", us / 1000.0)
    } else {
        format!("{us:.1} µs")
    }
}

fn verdict(met: bool) -> &'static str {
    if met { "**met**" } else { "**not met**" }
}

/// The leg IK section: the numeric solver's cost against the closed form's.
/// The walk's cost per step: the generator's work should grow with the steps walked, not
/// faster.
fn steps_section(s: &mut String, r: &Report) {
    let Some(&(base_steps, base_time, _)) = r.by_steps.first() else {
        return;
    };
    s.push_str(
        "\n### Cost against the number of steps\n\n\
         Slope set 1 and the same terrain with its five slopes walked six times over (the \
         set returns to its starting height, so the copies join; the ten steps on the slopes \
         repeated, then the two exit steps), defaults as above, median of 3 runs:\n\n\
         | steps | walked | generation | per step | per step × the first walk's |\n\
         |---:|---:|---:|---:|---:|\n",
    );
    let per_step = |steps: u64, t: f64| t / steps.max(1) as f64;
    let base = per_step(base_steps, base_time);
    for &(steps, time, walked) in &r.by_steps {
        let _ = writeln!(
            s,
            "| {steps} | {walked:.1} s | {:.0} ms | {:.1} ms | {:.2} |",
            time * 1e3,
            per_step(steps, time) * 1e3,
            per_step(steps, time) / base
        );
    }
}

fn ik_section(s: &mut String, r: &Report) {
    let ik = |id: &str| r.mean(&format!("ik/{id}"));
    let rows: Vec<(&str, f64, f64)> = [
        (
            "near (every joint up to 0.01 rad away, as in a walk)",
            "near",
        ),
        ("far (up to 0.1 rad away)", "far"),
    ]
    .into_iter()
    .filter_map(|(label, id)| {
        Some((
            label,
            ik(&format!("closed_form/{id}"))?,
            ik(&format!("numeric/{id}"))?,
        ))
    })
    .collect();
    if rows.is_empty() {
        return;
    }
    s.push_str(
        "\n## Leg IK\n\n\
         The fixture robot's left leg, which both solvers cover, from a previous posture (knee\n\
         bent, the other joints spread over their ranges) to the sole pose of a configuration\n\
         near it; criterion's mean over 64 cycled (posture, target) pairs, one solve each. The\n\
         numeric solver (damped least squares, `DampedLeastSquares`) is what `AutoIk` uses for\n\
         legs the closed form does not cover; it returns the same angles here.\n\n\
         | targets | closed form | numeric | numeric ÷ closed form |\n|---|---:|---:|---:|\n",
    );
    for (label, cf, num) in &rows {
        let _ = writeln!(
            s,
            "| {label} | {} | {} | {:.1}× |",
            us(*cf),
            us(*num),
            num / cf
        );
    }
    if let Some(offset) = ik("numeric_hip_offset/near") {
        let _ = writeln!(
            s,
            "\nOn a leg the closed form does not cover (the fixture with its hip pitch joint 2 cm \
             below the other hip axes), near targets: {} per solve.",
            us(offset)
        );
    }
}

/// The Python section: each query's cost from Python against the same queries from Rust.
fn python_section(s: &mut String, r: &Report) {
    let Some(p) = &r.python else {
        s.push_str(
            "\n## From Python\n\nNot measured in this run: `cargo xtask bench` runs \
             `benches/python/queries.py` when `WRENCHWALK_PYTHON` names a Python with the \
             `wrenchwalk` package installed.\n",
        );
        return;
    };
    let _ = write!(
        s,
        "\n## From Python\n\n\
         The Python package's `WrenchCone` on the cone and the {} demands of the `queries` bench\n\
         (a double support, {} contacts, moments about the world origin; the same\n\
         `PreparedCone` calls the command line makes), timed by `benches/python/queries.py`\n\
         ({}): one call with all the demands as an `(n, 6)` array, looped in Rust\n\
         with the GIL released, and one call per demand from a Python loop, the two in turn\n\
         in each repeat. Rust is the loop over the same demands in the `queries` bench, timed\n\
         the same way just before. Each time is the median over repeats of the whole set, per\n\
         query; the cost of a call is the median of the repeats' differences between one call\n\
         each and the batched call (timed in turn, so that the machine's load moves both\n\
         alike). Every answer is checked equal to the Rust bench's.\n\n\
         | query | Rust loop | Python, batched | Python, one call each | cost of a call from Python | batched ÷ Rust |\n\
         |---|---:|---:|---:|---:|---:|\n",
        p.queries, p.contacts, p.versions
    );
    for (query, c) in &p.rows {
        let _ = writeln!(
            s,
            "| `{query}` | {:.2} µs | {:.2} µs | {:.2} µs | {:.2} µs | {:.2} |",
            c.rust,
            c.batched,
            c.single,
            c.per_call,
            c.batched / c.rust
        );
    }
    s.push_str(
        "\nA batched call does the Rust loop's work plus one array conversion each way: its \
         difference from the Rust loop, timed in another process, is within this machine's \
         run-to-run noise. The cost of a call is the figure to budget for: the crossing into \
         Rust, the argument's conversion and the result's objects (for `nearest` a dict of \
         numpy arrays), paid once per call, so a controller that asks one wrench per tick \
         pays it every tick and a batch pays it once.\n",
    );
}

/// The page, from one run's measurements.
pub(crate) fn page(r: &Report) -> String {
    let mut s = String::from(
        "# Benchmarks\n\n\
         Written by `cargo xtask bench`, which runs `cargo bench -p wrenchwalk-benches --bench\n\
         projection`, `--bench walk`, `--bench ik`, `--bench torques` and `--bench queries` (criterion,\n\
         release build), then `benches/python/queries.py`, and reads what they measured. Every\n\
         figure on this page comes from that one run, so the ratios compare like with like; absolute times move with the machine's load\n\
         (rerun on a quiet machine before quoting them).\n\n",
    );
    for line in &r.machine {
        let _ = writeln!(s, "- {line}");
    }
    s.push_str(
        "\n## Projection onto a contact wrench cone\n\n\
         Query points are the demands `−w_G + w_L + w_A` of a 75 kg robot with its CoM 0.8 m\n\
         above the support, displaced up to ±0.25 m, accelerating up to 3 m/s² and with `L̇` up\n\
         to 5 N·m, so both inside and outside points occur. Contacts are 0.31 m × 0.14 m soles (4\n\
         corners each), tilted up to ±14° and yawed, side by side: 1 sole = single support (4\n\
         contacts), 2 soles = double support (8 contacts), then 16, 32 and 64 contacts. Exact\n\
         (second-order) friction cones, μ = 0.5.\n\n\
         Per-query latency (each query timed on its own; iterations are the native solver's,\n\
         counted up to the Newton polish where one finished the query):\n\n\
         | contacts | queries | native median | native p90 | native p99 | native iterations (median / p90) | Clarabel median | Clarabel p99 | ratio of medians |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for l in &r.latency {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} µs | {:.2} µs | {:.2} µs | {} / {} | {:.1} µs | {:.1} µs | {:.0}× |",
            l.contacts,
            l.queries,
            l.native_median,
            l.native_p90,
            l.native_p99,
            l.iterations_median,
            l.iterations_p90,
            l.clarabel_median,
            l.clarabel_p99,
            l.clarabel_median / l.native_median
        );
    }
    if r.latency.iter().any(|l| !l.samples.is_empty()) {
        let _ = writeln!(
            s,
            "\nEvery query's native time, per number of contacts (quarter-microsecond bins; the \
             median, the p99 and the p99 goals marked):\n\n![Per-query latency histograms of \
             the native projection]({})",
            crate::latency_figure::PATH.trim_start_matches("docs/")
        );
    }
    s.push_str(
        "\nCriterion's means over 64 cycled queries per case (the mean weighs the tail in):\n\n\
         | contacts | native mean | Clarabel mean | ratio of means |\n|---:|---:|---:|---:|\n",
    );
    for l in &r.latency {
        let n = r.mean(&format!("projection/native/{}", l.contacts));
        let c = r.mean(&format!("projection/clarabel/{}", l.contacts));
        if let (Some(n), Some(c)) = (n, c) {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.0}× |",
                l.contacts,
                us(n),
                us(c),
                c / n
            );
        }
    }
    if let Some(base) = r.latency.first() {
        s.push_str(
            "\n### Cost against the number of contacts\n\n\
             Medians relative to the single-support cone's, and per contact:\n\n\
             | contacts | native median | × 4-contact | per contact | Clarabel median | × 4-contact | per contact |\n\
             |---:|---:|---:|---:|---:|---:|---:|\n",
        );
        for l in &r.latency {
            let k = l.contacts as f64;
            let _ = writeln!(
                s,
                "| {} | {:.2} µs | {:.2} | {:.3} µs | {:.1} µs | {:.2} | {:.2} µs |",
                l.contacts,
                l.native_median,
                l.native_median / base.native_median,
                l.native_median / k,
                l.clarabel_median,
                l.clarabel_median / base.clarabel_median,
                l.clarabel_median / k
            );
        }
        let last = &r.latency[r.latency.len() - 1];
        let growth =
            |a: f64, b: f64| (b / a).ln() / (last.contacts as f64 / base.contacts as f64).ln();
        let _ = writeln!(
            s,
            "\nFrom {} to {} contacts the native median grows as the number of contacts to the \
             power {:.2}, Clarabel's to the power {:.2} (1 would be linear).",
            base.contacts,
            last.contacts,
            growth(base.native_median, last.native_median),
            growth(base.clarabel_median, last.clarabel_median)
        );
    }
    s.push_str(
        "\nWhere the native time goes: most queries end after a handful of iterations of the\n\
         generator-by-generator iteration; the tail comes from contacts whose force slides on the\n\
         friction cone's surface, which that iteration refines one direction at a time, and which\n\
         the Newton polish of the sliding contacts' forces (`ZhengChew::polish`, tried after 8\n\
         iterations) attacks.\n",
    );
    if let (Some(n), Some(c)) = (r.mean("ray/native/8"), r.mean("ray/clarabel/8")) {
        let _ = write!(
            s,
            "\n## Ray intervals (double support, 8 contacts)\n\n\
             Rays from `−w_G` of a statically stable CoM along the linear-inertia wrench of a\n\
             unit horizontal acceleration in a random direction (the CoM-transfer query of\n\
             paper §6); criterion's mean over 32 cycled rays:\n\n\
             | method | mean per ray |\n|---|---:|\n\
             | native iteration of eq. (10)–(11) on `ZhengChew` (entry, unboundedness test, exit) | {} |\n\
             | the two conic programs solved directly by Clarabel | {} |\n\n\
             Ratio {:.0}×. The walk approaches each end point by hyperplane steps, each a\n\
             projection within a hair of the cone's boundary, where the native solver is slowest.\n\
             With `RaySettings::newton` (on by default, in the generator too), once a probe is\n\
             near an end point Newton's method on its\n\
             optimality conditions finishes it (the `ray_exit` module): with each contact's role\n\
             (no force, sliding on its friction cone's surface, sticking inside it) taken from the\n\
             probe, the separator `d` (polar, `⟨d, ū⟩ = 1`), `λ` and the forces solve a small smooth\n\
             system, kept only when its certificate holds (`d` polar by the closed-form test, the\n\
             forces in their cones making the exit point), else the walk goes on.\n",
            us(n),
            us(c),
            c / n
        );
        if let Some(walk) = r.mean("ray/walk_only/8") {
            let _ = writeln!(
                s,
                "The walk alone, without Newton's finish, on the same rays: {} ({:.1}× the time).",
                us(walk),
                walk / n
            );
        }
        if let (Some(warm), Some(cold)) = (
            r.mean("ray/native_warm/8"),
            r.mean("ray/native_cold_transfer/8"),
        ) {
            let _ = write!(
                s,
                "\nAlong a CoM transfer (128 rays, one per 5 ms time step, the CoM 1 mm further \
                 along the transfer's line each time, accelerating along it), each ray \
                 warm-started from the one before (`ray_interval_warm`: the previous `λmax`, \
                 the active sets of its end points and its exit's certificate, which Newton \
                 continues to this ray's exit without a projection while the contacts keep their \
                 roles) against each solved cold:\n\n\
                 | method | mean per ray |\n|---|---:|\n\
                 | warm-started from the previous time step's ray | {} |\n\
                 | cold | {} |\n",
                us(warm),
                us(cold)
            );
            if let Some(walk) = r.mean("ray/walk_only_warm/8") {
                let _ = writeln!(
                    s,
                    "| warm-started, the walk alone (no Newton) | {} |",
                    us(walk)
                );
            }
        }
    }
    if let Some(d) = r.mean("domain/native/64") {
        let _ = write!(
            s,
            "\n## Static CoM domain\n\n\
             The double-support contacts' statically stable CoM region over K = 64 directions \
             (paper §5: 64 ray intervals from the contacts' centroid, their convex hull), \
             computed once per support as the generator does (each ray finished by Newton's \
             method, warm-started from the previous direction's); criterion's mean: {}.\n",
            us(d)
        );
    }
    if !r.walks.is_empty() {
        s.push_str(
            "\n## Whole-walk generation\n\n\
             The default generator: exact cones, the native solver with Clarabel fallback, the\n\
             angular-momentum check on (IK of both legs and `L` of eq. 6 at every candidate\n\
             step), the pelvis placed so that the whole-body CoM follows the plan, margins on\n\
             every 20th sample; T = 5 ms. The real-time factor is the duration\n\
             walked over the generation time (median of the runs); per sample is the\n\
             generation time over the pattern's samples (one per time step).\n\n\
             | scenario | walked | samples | generation | per sample | real-time factor | without margins | without margins and `w_A` | criterion mean |\n\
             |---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        );
        for w in &r.walks {
            let mean = r
                .mean(&format!("walk/{}", w.scenario))
                .map_or("–".to_string(), |m| format!("{:.0} ms", m * 1e3));
            let _ = writeln!(
                s,
                "| {} | {:.1} s | {} | {:.0} ms (median of {}) | {:.0} µs | {:.0}× | {:.0}× | {:.0}× | {mean} |",
                w.scenario,
                w.walked,
                w.samples,
                w.full * 1e3,
                w.runs,
                w.full / w.samples.max(1) as f64 * 1e6,
                w.walked / w.full,
                w.walked / w.no_margins,
                w.walked / w.point_mass
            );
        }
    }
    steps_section(&mut s, r);
    if let Some((n, one, two)) = r.several {
        let _ = write!(
            s,
            "\n### Several scenarios in one call\n\n\
             The {n} scenarios above generated in one call, scheduled as `wrenchwalk walk S1 S2 \
             … --jobs N` and the Python package's `walk_many` schedule them \
             (`wrenchwalk_io::longest_first`: the most steps first, one scenario at a time per \
             thread), one thread and two in turn, median of 5 runs each: {:.0} ms on 1 thread, \
             {:.0} ms on 2, {:.2}× faster.\n",
            one * 1e3,
            two * 1e3,
            one / two
        );
    }
    ik_section(&mut s, r);
    python_section(&mut s, r);
    if let (Some(single), Some(double), Some(rnea)) = (
        r.mean("torques/single"),
        r.mean("torques/double"),
        r.mean("torques/rnea"),
    ) {
        let _ = write!(
            s,
            "\n## Joint torques per sample\n\n\
             What `wrenchwalk check` computes per sample for its torque check (`joint_torque`;\n\
             `--no-torques` skips it, as `wrenchwalk init` does for its candidate gaits)\n\
             (`wrenchwalk_pattern::sample_torques`): inverse dynamics of the motion (recursive\n\
             Newton–Euler, no external wrench) for the contact wrench the motion needs, the stance\n\
             sole's share (single support) or the ankles' torque-minimising split kept within the\n\
             friction cones (double support: membership tests, and when the split leaves the cones a\n\
             projection and two ray intervals), then inverse dynamics with the sole wrenches. On the\n\
             samples of the built-in walk (slope set 1, the fixture robot, 33 links, cycled);\n\
             criterion's means:\n\n\
             | case | mean per sample |\n|---|---:|\n\
             | single support | {} |\n\
             | double support | {} |\n\
             | one recursive Newton–Euler pass alone | {} |\n",
            us(single),
            us(double),
            us(rnea)
        );
    }
    s.push_str("\n## Against the goals\n\n");
    if let Some(l) = r.latency.iter().find(|l| l.contacts == 8) {
        let ratio = l.clarabel_median / l.native_median;
        let _ = writeln!(
            s,
            "- Native median on the 8-contact (double-support) cone: {:.2} µs against a goal of \
             at most {GOAL_NATIVE_MEDIAN_US} µs: {}.\n- Native p99 there: {:.2} µs against a \
             goal of at most {GOAL_NATIVE_P99_US} µs: {}.\n- Clarabel's median over the native \
             median there: {ratio:.0}× against a goal of at least {GOAL_RATIO}×: {}.",
            l.native_median,
            verdict(l.native_median <= GOAL_NATIVE_MEDIAN_US),
            l.native_p99,
            verdict(l.native_p99 <= GOAL_NATIVE_P99_US),
            verdict(ratio >= GOAL_RATIO)
        );
    }
    if let Some(l) = r.latency.iter().find(|l| l.contacts == 64) {
        let _ = writeln!(
            s,
            "- Native p99 on 64 contacts: {:.2} µs against a goal of at most {GOAL_P99_64_US} \
             µs: {}.",
            l.native_p99,
            verdict(l.native_p99 <= GOAL_P99_64_US)
        );
    }
    if let Some(n) = r.mean("ray/native/8") {
        let _ = writeln!(
            s,
            "- Ray interval on 8 contacts, mean: {} against a goal of at most \
             {GOAL_RAY_MEAN_US} µs: {}.",
            us(n),
            verdict(n * 1e6 <= GOAL_RAY_MEAN_US)
        );
    }
    if let Some(n) = r.mean("ray/native_warm/8") {
        let _ = writeln!(
            s,
            "- Ray interval warm-started from the previous time step's: {} against a goal of \
             at most {GOAL_WARM_RAY_US} µs: {}.",
            us(n),
            verdict(n * 1e6 <= GOAL_WARM_RAY_US)
        );
    }
    if let Some(d) = r.mean("domain/native/64") {
        let _ = writeln!(
            s,
            "- Static domain with K = 64 directions: {} against a goal of at most \
             {GOAL_DOMAIN_MS} ms: {}.",
            us(d),
            verdict(d * 1e3 <= GOAL_DOMAIN_MS)
        );
    }
    if let Some(w) = r.walks.iter().find(|w| w.scenario == "slope-set-1") {
        let rtf = w.walked / w.full;
        let step = w.walked / w.samples.max(1) as f64;
        let budget = step / GOAL_REAL_TIME * 1e6;
        let projections = r
            .latency
            .iter()
            .find(|l| l.contacts == 8)
            .map_or(String::new(), |l| {
                format!(
                    ", the time of {:.0} native projections onto the double-support cone (median above)",
                    budget / l.native_median
                )
            });
        let _ = writeln!(
            s,
            "- Real-time factor on slope set 1 with the angular check on: {rtf:.0}× against a \
             goal of {GOAL_REAL_TIME}×: {}. Per {:.0} ms sample the generator spends {:.0} µs; \
             the goal leaves {budget:.0} µs{projections}, while a sample needs a ray interval \
             (the walk finished by Newton's method, warm-started along each transfer, see the ray \
             section), the \
             stability test, the legs' IK and the whole-body CoM about twice \
             (the pelvis placed by Newton steps), the legs' Jacobians for the velocities of \
             `L`, and in a swing twelve margin-floor tests.",
            verdict(rtf >= GOAL_REAL_TIME),
            step * 1e3,
            w.full / w.samples.max(1) as f64 * 1e6,
        );
    }
    if let Some((n, one, two)) = r.several {
        let _ = writeln!(
            s,
            "- {n} scenarios in one call on 2 threads against 1: {:.2}×, against a goal of at \
             least {GOAL_TWO_THREADS}×: {}.",
            one / two,
            verdict(one / two >= GOAL_TWO_THREADS)
        );
    }
    if let (Some(&(s0, t0, _)), Some(&(s1, t1, _))) = (r.by_steps.first(), r.by_steps.last()) {
        let ratio = (t1 / s1.max(1) as f64) / (t0 / s0.max(1) as f64);
        let _ = writeln!(
            s,
            "- Cost per step of the {s1}-step walk against the {s0}-step walk's: {ratio:.2}×, \
             against a goal of within {:.0} %: {}.",
            GOAL_PER_STEP * 100.0,
            verdict((ratio - 1.0).abs() <= GOAL_PER_STEP)
        );
    }
    s.push_str(&levers(r));
    s
}

/// The levers' before and after, and what they changed in the patterns. The before column is
/// issue 19's figures from one `cargo xtask bench` run at commit 1491dda on this machine (the
/// two-thread ratio timed by hand there); the after column is this run's.
fn levers(r: &Report) -> String {
    let latency = |n: u64| r.latency.iter().find(|l| l.contacts == n);
    let mut rows: Vec<(&str, &str, Option<String>)> = vec![
        (
            "projection, 8 contacts, median",
            "1.82 µs",
            latency(8).map(|l| format!("{:.2} µs", l.native_median)),
        ),
        (
            "projection, 8 contacts, p99",
            "21.3 µs",
            latency(8).map(|l| format!("{:.1} µs", l.native_p99)),
        ),
        (
            "projection, 64 contacts, p99",
            "62 µs",
            latency(64).map(|l| format!("{:.0} µs", l.native_p99)),
        ),
        (
            "ray interval, 8 contacts, mean (cold)",
            "36.8 µs",
            r.mean("ray/native/8").map(us),
        ),
        (
            "ray interval warm-started along a transfer",
            "35.2 µs",
            r.mean("ray/native_warm/8").map(us),
        ),
        (
            "static domain, K = 64",
            "579.5 µs",
            r.mean("domain/native/64").map(us),
        ),
        (
            "slope set 1, real-time factor",
            "88×",
            r.walks
                .iter()
                .find(|w| w.scenario == "slope-set-1")
                .map(|w| format!("{:.0}×", w.walked / w.full)),
        ),
    ];
    // The two-thread row only when this run measured it.
    if let Some((_, one, two)) = r.several {
        rows.push((
            "several scenarios, 2 threads against 1",
            "1.47× (by hand)",
            Some(format!("{:.2}×", one / two)),
        ));
    }
    let mut s = String::from(
        "\n## The levers, before and after\n\n\
         Before: one `cargo xtask bench` run at 1491dda on this machine. After: this run. The \
         levers: Newton's finish of ray end points with warm starts along each transfer and \
         from one static-domain direction to the next (the `ray_exit` module, \
         `RaySettings::newton`), and the exit walk started at the bound of the direction's \
         projection.\n\n| measure | before | after |\n|---|---:|---:|\n",
    );
    for (name, before, now) in rows {
        let _ = writeln!(
            s,
            "| {name} | {before} | {} |",
            now.as_deref().unwrap_or("—")
        );
    }
    s.push_str(
        "\nThe projection itself was not changed. **The patterns are not byte-identical:** \
         Newton's exits are exact where the walk alone stops up to a few 1e-6 short, inside the \
         cone, and the four built-in walks moved by at most 5.7e-7 N·m in `L̇`, 5.1e-8 m/s² in \
         CoM acceleration and 2.3e-8 rad in joint angles, with the same sample counts. \
         Re-validated: `wrenchwalk check` passes all four, and the closed-loop replays as \
         built walk to the end within the bounds (docs/validation.md). The replay's slip had \
         first turned out to depend on such round-off (slope set 2: 2.6 mm with the walk's \
         pattern, 5.3 mm with Newton's, against a bound of 5); the stabiliser's forces are now \
         the nearest ones that keep a friction reserve, continuous in the wish, and the same \
         patterns slide 1.7–2.2 mm.\n",
    );
    s
}

/// Runs the benches, then writes `docs/benchmarks.md` and its latency figure.
pub(crate) fn run(root: &Path) -> Result<Vec<GeneratedFile>, String> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let out = target.join("wrenchwalk-bench");
    let _ = std::fs::remove_dir_all(&out);
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let start = SystemTime::now();
    for (package, bench) in BENCHES {
        eprintln!("xtask: cargo bench -p {package} --bench {bench}");
        let status = Command::new(&cargo)
            .args(["bench", "-p", package, "--bench", bench])
            .env("WRENCHWALK_BENCH_OUT", &out)
            .current_dir(root)
            .status()
            .map_err(|e| format!("cannot run {cargo}: {e}"))?;
        if !status.success() {
            return Err(format!("cargo bench -p {package} --bench {bench} failed"));
        }
    }
    let read = |name: &str| {
        std::fs::read_to_string(out.join(name))
            .map_err(|e| format!("{}: {e} (did the bench finish?)", out.join(name).display()))
    };
    let python = match std::env::var_os(crate::walkthrough::PYTHON) {
        Some(python) => {
            eprintln!("xtask: {} {PYTHON_BENCH}", python.to_string_lossy());
            let status = Command::new(&python)
                .arg(PYTHON_BENCH)
                .arg(out.join("queries.json"))
                .arg(out.join("python.json"))
                .current_dir(root)
                .status()
                .map_err(|e| format!("cannot run {}: {e}", python.to_string_lossy()))?;
            if !status.success() {
                return Err(format!("{PYTHON_BENCH} failed"));
            }
            Some(parse_python(&read("python.json")?)?)
        }
        None => {
            eprintln!(
                "xtask: {PYTHON_BENCH} not run: set {} to a Python with the wrenchwalk package",
                crate::walkthrough::PYTHON
            );
            None
        }
    };
    let walk = read("walk.json")?;
    let report = Report {
        machine: machine(root),
        latency: parse_latency(&read("projection.json")?)?,
        means: criterion_means(&target.join("criterion"), start),
        walks: parse_walks(&walk)?,
        by_steps: parse_by_steps(&walk)?,
        several: parse_several(&walk)?,
        python,
    };
    Ok(vec![
        GeneratedFile::markdown("docs/benchmarks.md", &page(&report), "bench", SOURCE),
        GeneratedFile::svg(
            crate::latency_figure::PATH,
            &crate::latency_figure::histograms(&report.latency, &P99_GOALS),
            "bench",
            SOURCE,
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROJECTION: &str = r#"{"latency": [
      {"contacts": 4, "queries": 2000, "native_us": {"median": 1.5, "p90": 6.0, "p99": 16.0}, "native_iterations": {"median": 6, "p90": 8}, "clarabel_us": {"median": 150.0, "p90": 200.0, "p99": 290.0}},
      {"contacts": 8, "queries": 2000, "native_us": {"median": 2.5, "p90": 7.0, "p99": 18.0}, "native_iterations": {"median": 6, "p90": 8}, "clarabel_us": {"median": 200.0, "p90": 300.0, "p99": 340.0}}
    ]}"#;
    const WALK: &str = r#"{"walks": [
      {"scenario": "slope-set-1", "walked_s": 30.0, "samples": 6000, "runs": 5, "generation_s": {"full": 0.5, "no_margins": 0.25, "no_margins_no_angular": 0.2}}
    ]}"#;

    #[test]
    fn parses_the_benches_output() {
        let l = parse_latency(PROJECTION).unwrap();
        assert_eq!(l.len(), 2);
        assert_eq!((l[1].contacts, l[1].iterations_p90), (8, 8));
        assert_eq!(l[1].clarabel_median, 200.0);
        let w = parse_walks(WALK).unwrap();
        assert_eq!(w[0].scenario, "slope-set-1");
        assert_eq!(w[0].point_mass, 0.2);
        assert!(parse_latency(r#"{"latency": [{"contacts": 4}]}"#).is_err());
        assert!(parse_walks("not json").is_err());
    }

    #[test]
    fn the_page_computes_ratios_growth_and_verdicts_from_the_measurements() {
        let report = Report {
            machine: vec!["CPU: test".into()],
            latency: parse_latency(PROJECTION).unwrap(),
            means: vec![
                ("projection/clarabel/8".into(), 180e-6),
                ("projection/native/8".into(), 3e-6),
                ("walk/slope-set-1".into(), 0.6),
                ("ik/closed_form/near".into(), 2e-6),
                ("ik/numeric/near".into(), 9e-6),
                ("ik/numeric_hip_offset/near".into(), 12e-6),
            ],
            walks: parse_walks(WALK).unwrap(),
            by_steps: vec![(12, 0.5, 30.0), (62, 2.4, 150.0)],
            several: Some((4, 2.0, 1.1)),
            python: None,
        };
        let page = page(&report);
        // 200 / 2.5 = 80×, under the 100× goal; 2.5 µs over the 2 µs goal; 30 / 0.5 = 60×.
        assert!(page.contains("| 8 | 2000 | 2.50 µs |"), "{page}");
        assert!(page.contains("| 80× |"), "{page}");
        assert!(page.contains("| 8 | 3.0 µs | 180.0 µs | 60× |"), "{page}");
        assert!(page.contains("2.50 µs against a goal of at most 1.5 µs: **not met**"));
        assert!(page.contains("p99 there: 18.00 µs against a goal of at most 5 µs: **not met**"));
        // No per-query times in the output: no figure named.
        assert!(!page.contains("bench-latency.svg"), "{page}");
        assert!(page.contains("80× against a goal of at least 100×: **not met**"));
        assert!(
            page.contains(
                "| slope-set-1 | 30.0 s | 6000 | 500 ms (median of 5) | 83 µs | 60× | 120× | 150× | 600 ms |"
            ),
            "{page}"
        );
        // 30 s over 6000 samples: 5 ms each; 400× leaves 12.5 µs, five 2.5 µs projections.
        assert!(
            page.contains("Per 5 ms sample the generator spends 83 µs; the goal leaves 12 µs, the time of 5 native projections"),
            "{page}"
        );
        // Native 1.5 → 2.5 µs from 4 to 8 contacts: exponent ln(5/3)/ln 2 = 0.74.
        assert!(page.contains("to the power 0.74"), "{page}");
        // The numeric IK against the closed form: 9 / 2 µs; no far pair measured, no row.
        assert!(
            page.contains(
                "| near (every joint up to 0.01 rad away, as in a walk) | 2.0 µs | 9.0 µs | 4.5× |"
            ),
            "{page}"
        );
        assert!(!page.contains("| far "), "{page}");
        assert!(page.contains("below the other hip axes), near targets: 12.0 µs per solve."));
        // No ray means were measured: no ray section rather than a made-up one.
        assert!(!page.contains("## Ray intervals"));
        assert!(!page.contains("## Static CoM domain"));
        // 0.5 s over 12 steps, 2.4 s over 62: 41.7 and 38.7 ms per step, 0.93×.
        assert!(
            page.contains("| 62 | 150.0 s | 2400 ms | 38.7 ms | 0.93 |"),
            "{page}"
        );
        assert!(
            page.contains("62-step walk against the 12-step walk's: 0.93×, against a goal of within 10 %: **met**"),
            "{page}"
        );
    }

    #[test]
    fn the_python_section_subtracts_the_rust_cost_of_the_same_queries() {
        let python = parse_python(
            r#"{"queries": 1000, "contacts": 8, "python": "3.11.2", "numpy": "2.4.6",
                "wrenchwalk": "0.1.0",
                "rust_us": {"contains": 4.5, "nearest": 9.0},
                "contains": {"batched_us": 4.7, "single_us": 5.2, "per_call_us": 0.6},
                "nearest": {"batched_us": 9.9, "single_us": 11.5, "per_call_us": 2.0}}"#,
        )
        .unwrap();
        assert_eq!(
            python.versions,
            "Python 3.11.2, numpy 2.4.6, wrenchwalk 0.1.0"
        );
        let page = page(&measured_nothing_but(Some(python)));
        assert!(
            page.contains("| `contains` | 4.50 µs | 4.70 µs | 5.20 µs | 0.60 µs | 1.04 |"),
            "{page}"
        );
        assert!(
            page.contains("| `nearest` | 9.00 µs | 9.90 µs | 11.50 µs | 2.00 µs | 1.10 |"),
            "{page}"
        );
        assert!(parse_python(r#"{"queries": 1}"#).is_err());
        let without = page_without_python();
        assert!(without.contains("Not measured in this run"), "{without}");
    }

    /// A report of no measurement but the Python bench's, if any.
    fn measured_nothing_but(python: Option<PythonCalls>) -> Report {
        Report {
            machine: vec![],
            latency: vec![],
            means: vec![],
            walks: vec![],
            by_steps: Vec::new(),
            several: None,
            python,
        }
    }

    fn page_without_python() -> String {
        page(&measured_nothing_but(None))
    }

    #[test]
    fn utc_dates() {
        let day = |d: u64| SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(d * 86_400);
        assert_eq!(utc_date(day(0)), "1970-01-01");
        assert_eq!(utc_date(day(11_016)), "2000-02-29");
        assert_eq!(utc_date(day(20_454)), "2026-01-01");
    }
}
