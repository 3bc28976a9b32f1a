//! `shellwave verify`: every verification case passes, as one JSON object,
//! and the table, the output files and the exit status agree with it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::shellwave;

fn number(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

#[test]
fn quick_verification_passes_as_one_json_object() {
    let dir = std::env::temp_dir().join(format!("shellwave-verify-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = shellwave(&[
        "verify",
        "--quick",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.trim().lines().count(), 1, "exactly one JSON object");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["quick"], true);
    assert_eq!(v["passed"], true);
    let cases = v["cases"].as_array().unwrap();
    for c in cases {
        assert_eq!(c["passed"], true, "{c}");
    }
    let has = |name: &str, quantity: &str| {
        cases
            .iter()
            .any(|c| c["name"].as_str() == Some(name) && c["quantity"].as_str() == Some(quantity))
    };
    for ratio in ["1.1", "1.5", "2"] {
        let name = format!("sphere B/A = {ratio}");
        for q in [
            "max rel. p error before peak",
            "max rel. p error after peak",
            "rel. peak pressure error",
        ] {
            assert!(has(&name, q), "missing {name} / {q}");
        }
        assert!(has(
            &format!("{name} convergence"),
            "observed rate of max p error"
        ));
    }
    for name in [
        "material FD",
        "element FD, off axis",
        "element FD, on axis",
        "assembly FD",
    ] {
        assert!(has(name, "tangent vs FD of residual") || has(name, "tangent vs FD of stress"));
    }
    assert!(has("Newton", "observed order"));
    assert!(has("patch test", "interior force / max boundary force"));

    // sphere cases: points on both sides of the peak, errors within 0.5%,
    // at most 4 Newton iterations a point (as crates/shell/tests/sphere.rs)
    let spheres = v["sphere"].as_array().unwrap();
    assert_eq!(spheres.len(), 3);
    for s in spheres {
        assert!(number(s, "points_before_peak") >= 3.0 && number(s, "points_after_peak") >= 3.0);
        for key in [
            "max_error_before_peak",
            "max_error_after_peak",
            "peak_error",
        ] {
            assert!(number(s, key) < 5e-3, "{key} in {s}");
        }
        assert!(number(s, "max_newton_iterations") <= 4.0);
    }
    // the closed-form peaks printed by crates/shell/tests/sphere.rs:
    // p_max/mu = 0.11801, 0.49352, 0.81642 at a/A = 1.4264, 1.6034, 1.8281
    for (s, (p, a)) in spheres
        .iter()
        .zip([(0.11801, 1.4264), (0.49352, 1.6034), (0.81642, 1.8281)])
    {
        assert!((number(s, "peak_pressure_exact") - p).abs() < 1e-5);
        assert!((number(s, "peak_stretch_exact") - a).abs() < 1e-4);
    }
    // the observed mesh-convergence rate is about 4 (Q9/P1 pressure)
    for c in v["convergence"].as_array().unwrap() {
        let rate = number(c, "observed_rate");
        assert!(rate > 3.0 && rate < 5.0, "{c}");
    }
    let newton = &v["newton"];
    assert!(number(newton, "observed_order") > 1.8);

    // the files
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("verify.json")).unwrap()).unwrap();
    assert_eq!(json["cases"].as_array().unwrap().len(), cases.len());
    let csv = std::fs::read_to_string(dir.join("verify.csv")).unwrap();
    assert!(csv.starts_with("case,quantity,value,bound,tolerance,rate,passed,detail"));
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    assert_eq!(reader.records().count(), cases.len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn quick_verification_prints_the_table() {
    let out = shellwave(&["verify", "--quick"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut lines = stdout.lines();
    let header = lines.next().unwrap();
    for col in ["case", "quantity", "value", "tolerance", "rate", "result"] {
        assert!(header.contains(col), "{header}");
    }
    assert!(stdout.contains("sphere B/A = 2"));
    assert!(!stdout.contains("FAIL"));
    assert!(stdout.contains("0 failed"));
}

#[test]
fn a_failed_case_shows_in_the_table() {
    use shell::verification::{Bound, VerificationCase};
    let case = |value: f64, passed: bool| VerificationCase {
        name: "sphere B/A = 2".into(),
        quantity: "rel. peak pressure error".into(),
        value,
        tolerance: 5e-3,
        bound: Bound::AtMost,
        passed,
        rate: Some(4.0),
        detail: String::new(),
    };
    let t = shellwave::commands::verify::table(&[case(1e-4, true), case(f64::NAN, false)]);
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(lines.len(), 4, "{t}");
    assert!(
        lines[2].ends_with("pass") && lines[2].contains("1.00e-4") && lines[2].contains("4.00")
    );
    assert!(
        lines[3].ends_with("FAIL") && lines[3].contains(" - "),
        "{t}"
    );
    // columns aligned: every row as long as the header rule
    assert!(lines[2].len() == lines[3].len());
}
