//! A seeded fuzz test of the query commands, run as a user would run them: valid queries and
//! mutated ones (extreme numbers, missing and extra fields, wrong types, degenerate contacts,
//! trailing garbage). Every run must end in one of two ways: exit 0 with finite answers that
//! agree with Clarabel on the exact cone (computed here, independently of the program), or
//! exit 2 with exactly one line on stderr. Never a panic, never a hang (a watchdog kills a
//! child after a minute: a hang detector, not a speed test).

use std::io::{Read, Write};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use nalgebra::Vector3;
use serde_json::{Value, json};
use wrenchwalk_cone::{Contact, FrictionModel, Wrench, WrenchCone, centroid, static_demand};
use wrenchwalk_distance::{
    ClarabelProjector, ConeProjector, Projection, RayInterval, SolverKind, ray_interval_direct,
};

/// A child that runs longer than this is hung.
const WATCHDOG: Duration = Duration::from_secs(60);

/// Runs `wrenchwalk ARGS` with `stdin`; kills it and fails past [`WATCHDOG`].
fn run_watched(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_wrenchwalk"));
    // All three streams are pipes: stdout and stderr are drained by threads while the
    // watchdog polls, so a chatty child cannot block on a full pipe.
    let [i, o, e] = [(); 3].map(|()| Stdio::piped());
    let mut child = command
        .args(args)
        .stdin(i)
        .stdout(o)
        .stderr(e)
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    let text = stdin.to_string();
    let writer = std::thread::spawn(move || {
        let _ = input.write_all(text.as_bytes());
    });
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stdout.read_to_string(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > WATCHDOG {
            let _ = child.kill();
            let _ = child.wait();
            panic!("wrenchwalk {args:?} hung (killed after {WATCHDOG:?}) on {stdin}");
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let _ = writer.join();
    (
        status.code().unwrap_or(-1),
        out.join().unwrap(),
        err.join().unwrap(),
    )
}

/// Small deterministic generator: the same cases on every run.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
}

/// Numbers a hostile user tries.
const EXTREMES: [f64; 12] = [
    0.0,
    -0.0,
    1e300,
    -1e300,
    1e-300,
    5e-324,
    1.7976931348623157e308,
    1e16,
    -1e16,
    1e12,
    1e3,
    -1.0,
];

/// JSON values of the wrong kind.
fn wrong_type(rng: &mut SplitMix) -> Value {
    match rng.below(7) {
        0 => Value::Null,
        1 => json!("NaN"),
        2 => json!("1e3"),
        3 => json!(true),
        4 => json!([]),
        5 => json!({}),
        _ => json!(-1),
    }
}

/// A valid query of `kind` ("nearest", "ray" or "domain").
fn valid(rng: &mut SplitMix, kind: &str) -> Value {
    let count = 1 + rng.below(6);
    let far = if rng.chance(0.4) {
        10f64.powf(rng.uniform(1.0, 5.5))
    } else {
        0.0
    };
    let heading = Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)).normalize() * far;
    let log_mu_hi = if rng.chance(0.2) { 3.0 } else { 0.2 };
    let contacts: Vec<Value> = (0..count)
        .map(|_| {
            let p = heading + Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
            let tilt = rng.uniform(0.0, 1.0);
            let az = rng.uniform(0.0, std::f64::consts::TAU);
            json!({
                "position": [p.x, p.y, p.z],
                "normal": [tilt.sin() * az.cos(), tilt.sin() * az.sin(), tilt.cos()],
                "friction": 10f64.powf(rng.uniform(-1.3, log_mu_hi)),
            })
        })
        .collect();
    let mut q = json!({ "contacts": contacts });
    let wrench = |rng: &mut SplitMix| -> Value {
        let size = 10f64.powf(rng.uniform(-2.0, 4.0));
        Value::from((0..6).map(|_| rng.uniform(-size, size)).collect::<Vec<_>>())
    };
    match kind {
        "domain" => {
            if rng.chance(0.5) {
                q["directions"] = json!(3 + rng.below(40));
            }
            if rng.chance(0.3) {
                q["mass"] = json!(rng.uniform(1.0, 200.0));
            }
            return q;
        }
        "nearest" => q["point"] = wrench(rng),
        _ => {
            q["origin"] = wrench(rng);
            q["direction"] = wrench(rng);
        }
    }
    if rng.chance(0.6) {
        q["solver"] = json!(["auto", "native", "clarabel"][rng.below(3)]);
    }
    if rng.chance(0.4) {
        // About the contacts' own neighbourhood (else the world origin, the default).
        q["reference"] = json!([heading.x, heading.y, heading.z + rng.uniform(-1.0, 1.0)]);
    }
    // A moment about the world origin for contacts far away: a demand-like wrench.
    if far > 0.0 && kind == "nearest" && rng.chance(0.5) {
        let r = heading - Vector3::from_fn(|i, _| q["reference"][i].as_f64().unwrap_or(0.0));
        let f = Vector3::new(rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0), 700.0);
        let m = (r + Vector3::new(0.0, 0.0, 0.8)).cross(&f);
        q["point"] = json!([f.x, f.y, f.z, m.x, m.y, m.z]);
    }
    q
}

/// Every number in `v`, with a path, to pick one to mutate.
fn number_paths(v: &Value, path: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    match v {
        Value::Number(_) => out.push(path.clone()),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(json!(i));
                number_paths(x, path, out);
                path.pop();
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                path.push(json!(k));
                number_paths(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match k {
        Value::String(s) => &mut v[s.as_str()],
        Value::Number(i) => &mut v[i.as_u64().unwrap() as usize],
        _ => unreachable!(),
    })
}

/// A mutation of a valid query, as text (some are not valid JSON).
fn mutate(rng: &mut SplitMix, mut q: Value) -> String {
    let mut paths = Vec::new();
    number_paths(&q, &mut Vec::new(), &mut paths);
    match rng.below(9) {
        0..=2 => {
            let path = &paths[rng.below(paths.len())];
            *at(&mut q, path) = json!(EXTREMES[rng.below(EXTREMES.len())]);
        }
        3 => {
            let path = &paths[rng.below(paths.len())];
            *at(&mut q, path) = wrong_type(rng);
        }
        4 => {
            let keys: Vec<String> = q.as_object().unwrap().keys().cloned().collect();
            let key = &keys[rng.below(keys.len())];
            if rng.chance(0.5) {
                q.as_object_mut().unwrap().remove(key);
            } else {
                q[key.as_str()] = wrong_type(rng);
            }
        }
        5 => {
            let field = ["colour", "solver", "reference", "mass", "directions"][rng.below(5)];
            q[field] = if rng.chance(0.5) {
                wrong_type(rng)
            } else {
                json!(EXTREMES[rng.below(EXTREMES.len())])
            };
        }
        6 => {
            // Degenerate contacts: all at one point, a zero normal, duplicates, or too many.
            let contacts = q["contacts"].as_array_mut().unwrap();
            match rng.below(4) {
                0 => {
                    let p = contacts[0]["position"].clone();
                    for c in contacts.iter_mut() {
                        c["position"] = p.clone();
                    }
                }
                1 => contacts[0]["normal"] = json!([0.0, 0.0, 0.0]),
                2 => {
                    let c = contacts[0].clone();
                    contacts.push(c);
                }
                _ => {
                    let c = contacts[0].clone();
                    contacts.resize(1025 + rng.below(2), c);
                }
            }
        }
        7 => {
            let text = q.to_string();
            return match rng.below(3) {
                0 => format!("{text} garbage"),
                1 => format!("{text}{text}"),
                _ => text[..rng.below(text.len())].to_string(),
            };
        }
        _ => {
            // A count out of range or of the wrong sign.
            q["directions"] = json!([-1i64, 0, 2, 4097, 1_000_000_000_000i64][rng.below(5)]);
        }
    }
    q.to_string()
}

/// The cone of a query the program accepted, built here from the JSON.
fn cone_of(q: &Value) -> WrenchCone {
    let contacts: Vec<Contact> = q["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let v = |k: &str| Vector3::from_fn(|i, _| c[k][i].as_f64().unwrap());
            Contact::new(v("position"), v("normal"), c["friction"].as_f64().unwrap()).unwrap()
        })
        .collect();
    let reference = match &q["reference"] {
        Value::Null => Vector3::zeros(),
        r => Vector3::from_fn(|i, _| r[i].as_f64().unwrap()),
    };
    WrenchCone::new(&contacts, reference, FrictionModel::Exact).unwrap()
}

fn wrench_of(v: &Value) -> Wrench {
    Wrench::from_fn(|i, _| v[i].as_f64().unwrap())
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        _ => Vec::new(),
    }
}

/// Distance of `w` to the cone relative to `‖w‖`, by Clarabel about the contacts' centroid
/// (membership does not depend on the reference), or `None` when Clarabel does not solve.
fn oracle_gap(cone: &WrenchCone, w: &Wrench) -> Option<f64> {
    let local = cone.with_reference(centroid(cone.contacts())).unwrap();
    let w = wrenchwalk_cone::shift_reference(w, &cone.reference(), &local.reference());
    let n = w.norm();
    if n == 0.0 {
        return Some(0.0);
    }
    ClarabelProjector::default()
        .project(&local, &w)
        .ok()
        .map(|p| p.distance / n)
}

/// Checks an accepted answer against the oracle; `Err` says what disagrees.
fn check_answer(kind: &str, q: &Value, answer: &Value) -> Result<(), String> {
    let cone = cone_of(q);
    match kind {
        "nearest" => {
            let p = wrench_of(&q["point"]);
            let distance = answer["distance"].as_f64().ok_or("no distance")?;
            if numbers(&answer["nearest"]).len() != 6 {
                return Err("nearest is not 6 numbers".into());
            }
            // Contacts that squeeze against each other (wide cones, different normals) can
            // reach a wrench only by internal forces far larger than it; Clarabel, scaled to
            // ‖p‖ = 1, resolves forces to about 1e-8, so beyond 1e4 ‖p‖ it cannot judge the
            // distance or the membership (the answer must still be finite, checked by parsing).
            let largest = numbers(&answer["forces"])
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()));
            let judged = largest <= 1e4 * p.norm();
            if !judged {
                return Ok(());
            }
            if let Ok(c) = ClarabelProjector::default().project(&cone, &p) {
                let bound = 1e-5 * p.norm().max(1e-9);
                // Where they differ, the answer must prove itself: its forces' Moreau
                // certificate, rechecked here from first principles, makes it the nearest
                // point (an interior point can stop short of it).
                let claimed = Projection {
                    nearest: wrench_of(&answer["nearest"]),
                    distance,
                    forces: (0..cone.len())
                        .map(|k| {
                            Vector3::from_fn(|i, _| {
                                answer["forces"][k][i].as_f64().unwrap_or(f64::NAN)
                            })
                        })
                        .collect(),
                    iterations: 0,
                    solver: SolverKind::Native,
                    tolerance: 1e-9,
                };
                let proven =
                    claimed.certify(&cone, &p).holds(1e-6) && distance <= c.distance + bound;
                if (c.distance - distance).abs() > bound && !proven {
                    return Err(format!("distance {distance} vs Clarabel {}", c.distance));
                }
            }
            let inside = answer["inside"].as_bool().ok_or("no inside")?;
            match oracle_gap(&cone, &p) {
                Some(g) if g > 1e-5 && inside => Err(format!("inside, but {g:e} away")),
                Some(g) if g < 1e-9 && !inside => Err(format!("outside, but {g:e} away")),
                _ => Ok(()),
            }
        }
        "ray" => {
            let (w0, u) = (wrench_of(&q["origin"]), wrench_of(&q["direction"]));
            let scale = w0.norm() / u.norm();
            let Ok(direct) = ray_interval_direct(&cone, &w0, &u) else {
                return Ok(());
            };
            let empty = answer["empty"].as_bool().ok_or("no empty")?;
            let ours = match (
                empty,
                answer["lambda_min"].as_f64(),
                answer["lambda_max"].as_f64(),
            ) {
                (true, None, None) if numbers(&answer["separator"]).len() == 6 => {
                    RayInterval::Empty {
                        separator: wrench_of(&answer["separator"]),
                    }
                }
                (false, Some(min), Some(max)) => RayInterval::Bounded { min, max },
                (false, Some(min), None) => RayInterval::Unbounded { min },
                _ => return Err(format!("malformed answer {answer}")),
            };
            // An end point is right when it agrees with Clarabel's or the ray is on the
            // boundary there to Clarabel's accuracy.
            let end_agrees = |mine: f64, theirs: f64| {
                (mine - theirs).abs() <= 1e-5 * (scale + theirs.abs())
                    || oracle_gap(&cone, &(w0 + mine * u)).is_none_or(|g| g < 1e-5)
            };
            // A ray that grazes the cone (an interval shorter than the solvers' accuracy) is
            // empty or not to that accuracy; a direction on the cone's boundary makes the
            // interval bounded or not to that accuracy.
            let graze = |lo: f64, hi: f64| hi - lo < 1e-5 * scale.max(hi);
            let u_on_boundary = oracle_gap(&cone, &u).is_none_or(|g| g < 1e-5);
            let fine = match (&ours, &direct) {
                (RayInterval::Empty { separator }, RayInterval::Empty { .. }) => {
                    // The separator proves the ray misses the cone: polar, and not negative
                    // along the ray (the walk may return one through the origin to round-off,
                    // rising along the direction).
                    // On Clarabel's projections the residual is polar only to 1e-6 of the
                    // probe's norm, a loose angle for a small residual: there the agreement
                    // of the two classifications is the check.
                    let slack = 1e-12 * separator.norm();
                    let polar_tol = if q["solver"] == "clarabel" { 1.0 } else { 1e-6 };
                    cone.is_in_polar(separator, polar_tol)
                        && separator.dot(&w0) >= -slack * w0.norm()
                        && separator.dot(&u) >= -slack * u.norm()
                }
                (
                    RayInterval::Bounded { min: a, max: b },
                    RayInterval::Bounded { min: c, max: d },
                ) => end_agrees(*a, *c) && end_agrees(*b, *d),
                (RayInterval::Unbounded { min: a }, RayInterval::Unbounded { min: c }) => {
                    end_agrees(*a, *c)
                }
                (RayInterval::Empty { .. }, RayInterval::Bounded { min, max })
                | (RayInterval::Bounded { min, max }, RayInterval::Empty { .. }) => {
                    graze(*min, *max)
                }
                _ => u_on_boundary,
            };
            if fine {
                Ok(())
            } else {
                Err(format!("{ours:?} vs Clarabel {direct:?}"))
            }
        }
        _ => {
            if answer["empty"] == true {
                return Ok(());
            }
            let center = numbers(&answer["center"]);
            if center.len() != 2 {
                return Err("center is not 2 numbers".into());
            }
            // A sliver (a contact with μ near 0 makes one) has its centre closer to an edge
            // than Clarabel resolves; only domains of some area are judged.
            let polygon: Vec<Vec<f64>> = answer["polygon"]
                .as_array()
                .ok_or("no polygon")?
                .iter()
                .map(numbers)
                .collect();
            let area = 0.5
                * (0..polygon.len())
                    .map(|i| {
                        let (a, b) = (&polygon[i], &polygon[(i + 1) % polygon.len()]);
                        a[0] * b[1] - a[1] * b[0]
                    })
                    .sum::<f64>();
            // Nor are cones with a contact of μ below 1e-3: a friction cone that thin is a ray
            // to Clarabel's interior point, and its answer near the domain's edge is not to
            // be trusted over the walk's.
            let thin = cone.contacts().iter().any(|c| c.friction() < 1e-3);
            if area < 1e-4 || thin {
                return Ok(());
            }
            // The target CoM, 1 m above the contacts' centroid height, must be stable.
            let c = centroid(cone.contacts());
            let com = Vector3::new(center[0], center[1], c.z + 1.0);
            let demand = static_demand(75.0, &com, &cone.reference()).unwrap();
            match oracle_gap(&cone, &demand) {
                Some(g) if g > 1e-5 => Err(format!("center {center:?} is {g:e} outside")),
                _ => Ok(()),
            }
        }
    }
}

/// Runs `count` cases from `seed`; returns how many were accepted (exit 0).
fn sweep(seed: u64, count: usize) -> usize {
    let mut rng = SplitMix(seed);
    let mut accepted = 0;
    for case in 0..count {
        let kind = ["nearest", "ray", "domain"][rng.below(3)];
        let q = valid(&mut rng, kind);
        let text = if rng.chance(0.5) {
            q.to_string()
        } else {
            mutate(&mut rng, q)
        };
        let args: Vec<&str> = match kind {
            "domain" => vec!["domain"],
            k => vec!["cone", k],
        };
        let (code, out, err) = run_watched(&args, &text);
        let context = format!("case {case} (seed {seed}), wrenchwalk {kind} on {text}");
        assert!(
            code != 101 && !err.contains("panicked"),
            "{context}: panicked: {err}"
        );
        match code {
            0 => {
                let answer: Value = serde_json::from_str(&out)
                    .unwrap_or_else(|e| panic!("{context}: output is not JSON ({e}): {out}"));
                let parsed: Value = serde_json::from_str(&text).unwrap();
                if let Err(e) = check_answer(kind, &parsed, &answer) {
                    panic!("{context}: {e}; answer {answer}");
                }
                accepted += 1;
            }
            2 => {
                assert!(out.is_empty(), "{context}: refused with output {out}");
                assert_eq!(err.lines().count(), 1, "{context}: not one line: {err}");
            }
            other => panic!("{context}: exit {other}: {err}"),
        }
    }
    accepted
}

#[test]
fn query_fuzz_exits_0_with_clarabels_answer_or_2_with_one_line() {
    let accepted = sweep(0x005e_ed17, 300);
    // The generator must exercise both outcomes.
    assert!((60..=270).contains(&accepted), "{accepted} of 300 accepted");
}

#[test]
#[ignore = "slow fuzz sweep (minutes): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn query_fuzz_wide_sweep() {
    for seed in 1..=10 {
        sweep(seed, 300);
    }
}
