//! The `wrenchwalk cone` scripting interface, run as a user would run it.

use crate::cli;

use serde_json::Value;

fn fixture(name: &str) -> String {
    format!(
        "{}/../../fixtures/queries/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Runs `wrenchwalk args…` with `stdin`; returns (exit code, stdout, stderr).
fn run(args: &[&str], stdin: &str) -> (i32, String, String) {
    cli::wrenchwalk(args, Some(stdin))
}

#[test]
fn nearest_on_the_bundled_example() {
    for solver in ["auto", "native", "clarabel"] {
        let text = std::fs::read_to_string(fixture("single-support.json")).unwrap();
        let mut doc: Value = serde_json::from_str(&text).unwrap();
        doc["solver"] = Value::from(solver);
        let (code, out, err) = run(&["cone", "nearest"], &doc.to_string());
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["inside"], true);
        assert!(v["distance"].as_f64().unwrap() < 1e-6);
        assert_eq!(v["forces"].as_array().unwrap().len(), 4);
        assert_eq!(v["nearest"].as_array().unwrap().len(), 6);
        let expected = if solver == "clarabel" {
            "clarabel"
        } else {
            "native"
        };
        assert_eq!(v["solver"], expected);
    }
}

#[test]
fn ray_gives_the_zmp_bound_of_the_bundled_example() {
    let (code, out, err) = run(
        &[
            "cone",
            "ray",
            "--input",
            &fixture("single-support-ray.json"),
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["empty"], false);
    assert_eq!(v["lambda_min"].as_f64().unwrap(), 0.0);
    // CoM 0.05 m ahead of the sole centre, 0.8 m high: a ≤ g (0.05 + 0.155) / 0.8.
    let zmp = 9.81 * 0.205 / 0.8;
    assert!((v["lambda_max"].as_f64().unwrap() - zmp).abs() < 1e-9 * zmp);
}

/// The forces in an answer produce its nearest point about the stated reference.
fn check_certificate(answer: &Value, positions: &[[f64; 3]], reference: [f64; 3]) {
    let mut sum = [0.0; 6];
    for (k, r) in positions.iter().enumerate() {
        let f: Vec<f64> = (0..3)
            .map(|j| answer["forces"][k][j].as_f64().unwrap())
            .collect();
        let d = [
            r[0] - reference[0],
            r[1] - reference[1],
            r[2] - reference[2],
        ];
        let m = [
            d[1] * f[2] - d[2] * f[1],
            d[2] * f[0] - d[0] * f[2],
            d[0] * f[1] - d[1] * f[0],
        ];
        for j in 0..3 {
            sum[j] += f[j];
            sum[3 + j] += m[j];
        }
    }
    for j in 0..6 {
        let v = answer["nearest"][j].as_f64().unwrap();
        assert!(
            (sum[j] - v).abs() < 1e-9 * 1e3,
            "component {j}: {} vs {v}",
            sum[j]
        );
    }
}

#[test]
fn reference_point_keeps_membership_and_states_moments_about_itself() {
    let one = r#"{"position":[10.1,0.0,0.0],"normal":[0,0,1],"friction":0.5}"#;
    let two = r#"{"position":[9.9,0.0,0.0],"normal":[0,0,1],"friction":0.5}"#;
    let positions = [[10.1, 0.0, 0.0], [9.9, 0.0, 0.0]];
    // 100 N down through (10.2, 0, 0) (outside the segment) and through (10.05, 0, 0) (inside),
    // once with moments about the origin and once about (10, 0, 0).
    for (x, inside) in [(10.2, false), (10.05, true)] {
        let about_origin = format!(
            r#"{{"contacts":[{one},{two}],"point":[0,0,100,0,{},0]}}"#,
            -100.0 * x
        );
        let about_ten = format!(
            r#"{{"contacts":[{one},{two}],"point":[0,0,100,0,{},0],"reference":[10,0,0]}}"#,
            -100.0 * (x - 10.0)
        );
        let (_, a, _) = run(&["cone", "nearest"], &about_origin);
        let (_, b, _) = run(&["cone", "nearest"], &about_ten);
        let (a, b): (Value, Value) = (
            serde_json::from_str(&a).unwrap(),
            serde_json::from_str(&b).unwrap(),
        );
        assert_eq!(a["inside"], inside);
        assert_eq!(b["inside"], inside);
        check_certificate(&a, &positions, [0.0; 3]);
        check_certificate(&b, &positions, [10.0, 0.0, 0.0]);
    }
}

#[test]
fn unbounded_and_empty_rays() {
    let c = r#"[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}]"#;
    let (_, out, _) = run(
        &["cone", "ray"],
        &format!(r#"{{"contacts":{c},"origin":[0,0,1,0,0,0],"direction":[0,0,1,0,0,0]}}"#),
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["lambda_max"], Value::Null);
    assert_eq!(v["empty"], false);
    let (_, out, _) = run(
        &["cone", "ray"],
        &format!(r#"{{"contacts":{c},"origin":[0,0,-1,0,0,0],"direction":[0,0,-1,0,0,0]}}"#),
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["empty"], true);
    assert_eq!(v["separator"].as_array().unwrap().len(), 6);
}

#[test]
fn bad_input_names_the_field_and_exits_2() {
    let good = r#"{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}"#;
    let cases = [
        ("{", "(document)"),
        (r#"{"contacts":[]}"#.to_string().leak(), "point"),
        (format!(r#"{{"contacts":[{good}],"point":[1,2,3]}}"#).leak(), "point"),
        (format!(r#"{{"contacts":[{good},{{"position":[0,0],"normal":[0,0,1],"friction":0.5}}],"point":[0,0,1,0,0,0]}}"#).leak(), "contacts[1].position"),
        (r#"{"contacts":[{"position":[0,0,0],"normal":[0,0,0],"friction":0.5}],"point":[0,0,1,0,0,0]}"#, "contacts[0].normal"),
        (r#"{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0}],"point":[0,0,1,0,0,0]}"#, "contacts[0].friction"),
        (r#"{"contacts":[],"point":[0,0,1,0,0,0]}"#, "contacts"),
        (format!(r#"{{"contacts":[{good}],"point":[0,0,1,0,0,0],"solver":"fast"}}"#).leak(), "solver"),
        (format!(r#"{{"contacts":[{good}],"point":[0,0,1,0,0,0],"colour":1}}"#).leak(), "colour"),
    ];
    for (input, field) in cases {
        let (code, out, err) = run(&["cone", "nearest"], input);
        assert_eq!(code, 2, "{input}: {err}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "one line: {err}");
        assert!(err.contains(field), "{input}: {err} should name {field}");
    }
    let (code, _, err) = run(
        &["cone", "ray"],
        &format!(r#"{{"contacts":[{good}],"origin":[0,0,1,0,0,0],"direction":[0,0,0,0,0,0]}}"#),
    );
    assert_eq!(code, 2);
    assert!(err.contains("direction"));
    let (code, _, err) = run(&["cone", "nearest", "--input", "/no/such/file.json"], "");
    assert_eq!(code, 2);
    assert!(err.contains("/no/such/file.json"));
}

#[test]
fn help_explains_with_an_example() {
    let (code, out, _) = run(&["cone", "nearest", "--help"], "");
    assert_eq!(code, 0);
    assert!(out.contains("Example") && out.contains("wrenchwalk cone nearest"));
}
