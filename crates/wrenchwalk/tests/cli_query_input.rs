//! The query commands on hostile input: documents with trailing text, null where a name is
//! expected, numbers beyond the documented bounds, contacts far from the origin, unbounded
//! domains. Each case was answered wrongly (or silently) before.

use crate::cli;

use serde_json::{Value, json};

/// Runs `wrenchwalk args…` with `stdin`.
fn run(args: &[&str], stdin: &str) -> (i32, String, String) {
    cli::wrenchwalk(args, Some(stdin))
}

/// A 0.31 m × 0.14 m sole centred at `(x, y, 0)`, flat, friction `mu`.
fn sole(x: f64, y: f64, mu: f64) -> Value {
    let corners = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
    Value::from(
        corners
            .iter()
            .map(|(sx, sy)| {
                json!({"position": [x + sx * 0.155, y + sy * 0.07, 0.0], "normal": [0, 0, 1], "friction": mu})
            })
            .collect::<Vec<_>>(),
    )
}

/// Asserts a refusal: exit 2, nothing on stdout, one line on stderr naming every `needle`.
fn refused(args: &[&str], input: &str, needles: &[&str]) {
    let (code, out, err) = run(args, input);
    assert_eq!(code, 2, "{input}: {out}{err}");
    assert!(out.is_empty(), "{input}: {out}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    for needle in needles {
        assert!(
            err.contains(needle),
            "{input}: `{err}` should name {needle}"
        );
    }
}

#[test]
fn trailing_text_and_second_documents_are_errors_with_file_line_and_column() {
    let good = json!({"contacts": sole(0.0, 0.0, 0.5), "point": [0, 0, 700, 0, 0, 0]}).to_string();
    let dir = cli::scratch("trailing");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in [
        ("garbage.json", format!("{good}\n xyz")),
        ("two.json", format!("{good}\n{good}")),
        ("comma.json", format!("{good}\n,")),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let path = path.display().to_string();
        refused(
            &["cone", "nearest", "--input", &path],
            "",
            &[&path, "line 2", "column"],
        );
    }
    // Trailing whitespace is fine.
    let (code, _, err) = run(&["cone", "nearest"], &format!("{good}\n\n  "));
    assert_eq!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_solver_that_is_not_a_name_lists_the_names() {
    for solver in [json!(null), json!(1), json!("fast"), json!(["auto"])] {
        let q =
            json!({"contacts": sole(0.0, 0.0, 0.5), "point": [0, 0, 1, 0, 0, 0], "solver": solver});
        refused(
            &["cone", "nearest"],
            &q.to_string(),
            &["solver", "\"auto\"", "\"native\"", "\"clarabel\""],
        );
    }
}

#[test]
fn friction_above_the_bound_is_refused_by_field_in_every_query() {
    for mu in [1e12, 1.7e308, 1000.5] {
        let mut contacts = sole(0.0, 0.0, 0.5);
        contacts[2]["friction"] = json!(mu);
        let point = [0, 0, 700, 0, 0, 0];
        refused(
            &["cone", "nearest"],
            &json!({"contacts": contacts, "point": point}).to_string(),
            &["contacts[2].friction", "1e3"],
        );
        refused(
            &["cone", "ray"],
            &json!({"contacts": contacts, "origin": point, "direction": [1, 0, 0, 0, 0, 0]})
                .to_string(),
            &["contacts[2].friction"],
        );
        refused(
            &["domain"],
            &json!({"contacts": contacts}).to_string(),
            &["contacts[2].friction"],
        );
    }
    // Past f64's range the number itself is refused, by field.
    let text = json!({"contacts": sole(0.0, 0.0, 0.5), "point": [0, 0, 1, 0, 0, 0]})
        .to_string()
        .replacen("0.5", "1.8e308", 1);
    refused(&["cone", "nearest"], &text, &["contacts[0].friction"]);
    // At the bound the cone is answered, and an inside point is inside.
    let q = json!({"contacts": sole(0.0, 0.0, 1e3), "point": [300, -200, 700, 0, 0, 0]});
    let (code, out, err) = run(&["cone", "nearest"], &q.to_string());
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["inside"], true, "{v}");
}

#[test]
fn numbers_beyond_their_bounds_are_refused_never_written_as_null() {
    let contacts = sole(0.0, 0.0, 0.5);
    let cases = [
        (
            "nearest",
            json!({"contacts": contacts, "point": [0, 0, 1e300, 0, 0, 0]}),
            "point",
        ),
        (
            "nearest",
            json!({"contacts": contacts, "point": [0, 0, 1, 0, 0, 0], "reference": [1.1e7, 0, 0]}),
            "reference",
        ),
        (
            "ray",
            json!({"contacts": contacts, "origin": [0, 0, 1e16, 0, 0, 0], "direction": [1, 0, 0, 0, 0, 0]}),
            "origin",
        ),
        (
            "ray",
            json!({"contacts": contacts, "origin": [0, 0, 1, 0, 0, 0], "direction": [1e-300, 0, 0, 0, 0, 0]}),
            "direction",
        ),
    ];
    for (kind, q, field) in cases {
        refused(&["cone", kind], &q.to_string(), &[field]);
    }
    let mut far = sole(0.0, 0.0, 0.5);
    far[1]["position"][0] = json!(-2e7);
    refused(
        &["domain"],
        &json!({"contacts": far}).to_string(),
        &["contacts[1].position"],
    );
    // Tiny numbers are answered, with finite numbers.
    let q = json!({"contacts": contacts, "point": [0, 0, -1e-300, 0, 0, 0]});
    let (code, out, err) = run(&["cone", "nearest"], &q.to_string());
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("null"), "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["inside"], false);
    assert!(v["distance"].as_f64().unwrap() > 0.0);
}

#[test]
fn counts_beyond_their_bounds_are_refused() {
    let contacts = sole(0.0, 0.0, 0.5);
    for directions in [
        json!(-1),
        json!(2),
        json!(4097),
        json!(1_000_000_000_000i64),
        json!(1.5),
    ] {
        refused(
            &["domain"],
            &json!({"contacts": contacts, "directions": directions}).to_string(),
            &["directions"],
        );
    }
    for mass in [json!(0), json!(-75), json!(1e7), json!("75")] {
        refused(
            &["domain"],
            &json!({"contacts": contacts, "mass": mass}).to_string(),
            &["mass"],
        );
    }
    let many: Vec<Value> = (0..1025).map(|_| contacts[0].clone()).collect();
    refused(
        &["cone", "nearest"],
        &json!({"contacts": many, "point": [0, 0, 1, 0, 0, 0]}).to_string(),
        &["contacts", "1024"],
    );
}

/// The ZMP bound of one sole 60 m from the origin, moments about the origin (the default
/// reference): `g (0.05 + 0.155) / 0.8` whichever solver walks the ray.
#[test]
fn a_ray_far_from_the_reference_is_as_accurate_as_at_it() {
    let zmp: f64 = 9.81 * 0.205 / 0.8;
    for (x, y) in [(0.0, 0.0), (60.0, -35.0), (2e3, 1e3)] {
        let com = [x + 0.05, y, 0.8];
        let (m, a) = (75.0 * 9.81, 75.0);
        // −w_G and w_L for a forward acceleration, about the origin: [f; com × f].
        let origin = [0.0, 0.0, m, com[1] * m, -com[0] * m, 0.0];
        let direction = [a, 0.0, 0.0, 0.0, com[2] * a, -com[1] * a];
        for solver in ["native", "clarabel", "auto"] {
            let q = json!({"contacts": sole(x, y, 0.5), "origin": origin, "direction": direction, "solver": solver});
            let (code, out, err) = run(&["cone", "ray"], &q.to_string());
            assert_eq!(code, 0, "{solver} at ({x}, {y}): {err}");
            let v: Value = serde_json::from_str(&out).unwrap();
            let max = v["lambda_max"].as_f64().unwrap();
            let tol = if solver == "clarabel" { 1e-6 } else { 1e-7 };
            assert!(
                (max - zmp).abs() <= tol * zmp,
                "{solver} at ({x}, {y}): {max} vs {zmp}"
            );
        }
    }
}

#[test]
fn the_domain_far_from_the_origin_is_the_domain_at_it_moved() {
    let at = |x: f64, y: f64| {
        let (code, out, err) = run(
            &["domain"],
            &json!({"contacts": sole(x, y, 0.5)}).to_string(),
        );
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    let here = at(0.0, 0.0);
    for (x, y) in [(1e6, 1e6), (-3e5, 7e5)] {
        let there = at(x, y);
        assert_eq!(there["clipped"], false);
        assert_eq!(there["clip_radius"], 10.0);
        for (k, shift) in [(0, x), (1, y)] {
            let (a, b) = (
                here["center"][k].as_f64().unwrap(),
                there["center"][k].as_f64().unwrap(),
            );
            assert!(
                (b - shift - a).abs() < 1e-6,
                "center {k}: {b} vs {a} + {shift}"
            );
        }
        let (p, q) = (
            here["polygon"].as_array().unwrap(),
            there["polygon"].as_array().unwrap(),
        );
        assert_eq!(p.len(), q.len());
    }
}

#[test]
fn an_unbounded_domain_says_it_is_clipped() {
    // Two walls facing each other, touched low and high: they hold the CoM anywhere along y.
    let contacts: Vec<Value> = [(-0.2, 1.0), (0.2, -1.0)]
        .iter()
        .flat_map(|&(x, nx)| {
            [0.0, 1.0].map(
                |z| json!({"position": [x, 0.0, z], "normal": [nx, 0.0, 0.0], "friction": 1.0}),
            )
        })
        .collect();
    let (code, out, err) = run(&["domain"], &json!({"contacts": contacts}).to_string());
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["empty"], false, "{v}");
    assert_eq!(v["clipped"], true, "{v}");
    assert_eq!(v["clip_radius"], 10.0);
}
