//! A seeded fuzz test over scenario fields: the built-in scenarios with one field set to an
//! extreme, zero, negative, non-finite, huge, mistyped or missing value. Loading and walking
//! either succeeds with finite samples at strictly increasing times, or fails with one line that
//! names a file; it never panics.

use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::walk_scenarios::{Files, assert_sane};

/// The fields mutated: (file, table, key); `""` is the file's top level.
const FIELDS: &[(&str, &str, &str)] = &[
    ("scenario", "gait", "com_height"),
    ("scenario", "gait", "k"),
    ("scenario", "gait", "time_step"),
    ("scenario", "gait", "directions"),
    ("scenario", "gait", "friction"),
    ("scenario", "gait", "swing_height"),
    ("scenario", "gait", "swing_duration"),
    ("scenario", "gait", "landing_height"),
    ("scenario", "gait", "landing_speed"),
    ("scenario", "gait", "max_slope_deg"),
    ("scenario", "robot", "sole_length"),
    ("scenario", "robot", "sole_width"),
    ("scenario", "robot", "root_link"),
    ("scenario", "robot", "left_sole"),
    ("plan", "", "max_step_length"),
];

/// The values tried (`None`: the field removed).
const VALUES: &[Option<&str>] = &[
    Some("0"),
    Some("-1"),
    Some("-0.0"),
    Some("nan"),
    Some("inf"),
    Some("-inf"),
    Some("1e300"),
    Some("1e-300"),
    Some("1e7"),
    Some("1e-9"),
    Some("9223372036854775807"),
    Some("\"0.5\""),
    Some("true"),
    Some("[1]"),
    Some("0.5"),
    Some("3"),
    None,
];

const SCENARIOS: &[&str] = &["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"];

/// A small deterministic generator (xorshift64*): the same cases on every run.
struct Seeded(u64);

impl Seeded {
    fn next(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) as usize % n
    }
}

/// The plan file a built-in scenario walks.
fn plan_of(name: &str) -> String {
    format!("footsteps/{name}.toml")
}

/// Runs `cases` mutations from `seed`; walks at most `walks` of those that load (a walk takes
/// seconds). Returns the failures.
fn fuzz(seed: u64, cases: usize, walks: usize) -> Vec<String> {
    let mut rng = Seeded(seed);
    let mut failures = Vec::new();
    let mut walked = 0;
    for case in 0..cases {
        let name = SCENARIOS[rng.next(SCENARIOS.len())];
        let (file, table, key) = FIELDS[rng.next(FIELDS.len())];
        let value = VALUES[rng.next(VALUES.len())];
        let what = format!("case {case}: {name} {file} {table}.{key} = {value:?}");
        let mut files = Files::fixtures();
        let path = match file {
            "scenario" => format!("scenarios/{name}.toml"),
            _ => plan_of(name),
        };
        match value {
            Some(v) => files.set(&path, table, key, v),
            None => files.remove(&path, table, key),
        };
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let scenario = files.load(name);
            match scenario {
                Ok(_) if walked < walks => {
                    walked += 1;
                    Some(files.walk(name))
                }
                Ok(_) => None,
                Err(e) => Some(Err(e)),
            }
        }));
        match outcome {
            Err(_) => failures.push(format!("{what}: panicked")),
            Ok(None) => {}
            Ok(Some(Ok(g))) => assert_sane(&g, &what),
            Ok(Some(Err(e))) => {
                let message = e.to_string();
                let names_file = [".toml", ".urdf", ".obj", ".stl"]
                    .iter()
                    .any(|ext| message.contains(ext));
                if message.lines().count() != 1 || !names_file {
                    failures.push(format!("{what}: `{message}`"));
                }
            }
        }
    }
    failures
}

#[test]
fn mutated_scenario_fields_load_and_walk_or_fail_with_one_line_naming_a_file() {
    let failures = fuzz(0x5EED_0017, 120, 3);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
#[ignore = "slow (every mutation walked): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn a_larger_sweep_of_mutated_scenario_fields() {
    let failures = fuzz(0x0017_5EED, 400, 400);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
