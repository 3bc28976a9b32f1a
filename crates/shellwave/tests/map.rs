//! `shellwave map --kind single`: a tiny map with a self-intersecting point,
//! resuming, and bad input. Coarse meshes keep the analyses short.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::shellwave;

use std::path::{Path, PathBuf};

use shellwave::commands::map::{parse_mesh, parse_range};
use units::Dimension;

fn tmp(name: &str) -> PathBuf {
    common::tmp("map", name)
}

/// H/R = 0.39 and 0.78 at T/R = 0.24: the second is past T = R^2/(6H)
/// (T/R limit 0.214), the first is a valid, thick shell.
const TINY: [&str; 8] = [
    "map",
    "--kind",
    "single",
    "--h-over-r",
    "0.39:0.78:2",
    "--t-over-r",
    "0.24:0.24:1",
    "--mesh=12,2",
];

fn run_tiny(out: &Path) -> serde_json::Value {
    let mut args = TINY.to_vec();
    let dir = out.to_str().unwrap();
    args.extend(["--out", dir, "--json"]);
    let o = shellwave(&args);
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert_eq!(
        stdout.trim().lines().count(),
        1,
        "one JSON object: {stdout}"
    );
    serde_json::from_str(&stdout).unwrap()
}

/// (header, rows) of map.csv, each row as a map from column to cell.
fn read_csv(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut rdr = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn tiny_map_records_the_self_intersecting_point() {
    let d = tmp("tiny");
    let v = run_tiny(&d);
    assert_eq!(v["points"], 2);
    assert_eq!(v["computed"], 2);
    assert_eq!(v["counts"]["invalid_geometry"], 1);
    assert_eq!(v["counts"]["total"], 2);
    assert_eq!(v["support"], "clamped_rim");
    assert_eq!(v["mesh"]["n_along"], 12);
    let text = std::fs::read_to_string(d.join("map.csv")).unwrap();
    assert!(!text.to_ascii_lowercase().contains("nan"), "{text}");
    let rows = read_csv(&d.join("map.csv"));
    assert_eq!(rows.len(), 2, "{text}");
    for col in [
        "key",
        "H_m",
        "T_m",
        "R_m",
        "H_over_R",
        "T_over_R",
        "status",
        "bistable",
        "U_b_J",
        "U_r_J",
        "U_b_norm",
        "U_r_norm",
        "p_max_Pa",
        "p_min_Pa",
        "inverted_pole_m",
        "steps",
        "newton_iterations",
        "wall_s",
        "message",
    ] {
        assert!(rows[0].contains_key(col), "missing column {col}");
    }
    let invalid = rows
        .iter()
        .find(|r| r["status"] == "invalid_geometry")
        .expect("an invalid row");
    assert!((invalid["H_over_R"].parse::<f64>().unwrap() - 0.78).abs() < 1e-12);
    assert!((invalid["T_m"].parse::<f64>().unwrap() - 0.24 * 0.0254).abs() < 1e-12);
    for col in ["bistable", "U_r_J", "U_b_norm", "p_max_Pa"] {
        assert_eq!(invalid[col], "", "{col} of the invalid point");
    }
    assert!(
        invalid["message"].contains("self-intersects"),
        "{invalid:?}"
    );
    let valid = rows
        .iter()
        .find(|r| r["status"] != "invalid_geometry")
        .unwrap();
    assert!((valid["H_over_R"].parse::<f64>().unwrap() - 0.39).abs() < 1e-12);
    assert_eq!(valid["status"], "ok", "{valid:?}");
    // H/R = 0.39, T/R = 0.24 is shallow and thick: monostable (figure 2's
    // map puts the threshold of H/R = 0.39 near T/R = 0.12)
    assert_eq!(valid["bistable"], "false", "{valid:?}");
    assert_eq!(v["counts"]["monostable"], 1);
    for f in [
        "map.json",
        "map_release.png",
        "map_release.svg",
        "map_barrier.png",
        "map_barrier.svg",
        "map_bistability.png",
        "map_bistability.svg",
    ] {
        let p = d.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 0).unwrap_or(false),
            "{f} missing"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("map.json")).unwrap()).unwrap();
    assert_eq!(summary["counts"], v["counts"]);
    assert!(summary["wall_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn rerun_computes_only_the_missing_point() {
    let d = tmp("resume");
    let v = run_tiny(&d);
    assert_eq!(v["computed"], 2);
    let path = d.join("map.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "header and two rows: {text}");
    // drop the last data row, as a killed run would have
    std::fs::write(&path, format!("{}\n{}\n", lines[0], lines[1])).unwrap();
    let v = run_tiny(&d);
    assert_eq!(v["points"], 2);
    assert_eq!(v["reused"], 1);
    assert_eq!(v["computed"], 1);
    assert_eq!(v["counts"]["total"], 2);
    let after = std::fs::read_to_string(&path).unwrap();
    let after: Vec<&str> = after.lines().collect();
    assert_eq!(after.len(), 3, "{after:?}");
    assert_eq!(after[1], lines[1], "the kept row is not recomputed");
    let keys: std::collections::HashSet<String> = read_csv(&path)
        .into_iter()
        .map(|r| r["key"].clone())
        .collect();
    assert_eq!(keys.len(), 2);
    // nothing left to do
    let v = run_tiny(&d);
    assert_eq!(v["computed"], 0);
    assert_eq!(v["reused"], 2);
}

#[test]
fn bad_input_is_refused_with_a_clear_message() {
    let d = tmp("bad");
    let out = d.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--t", "-2mm:6mm:10"], "must be positive"),
        (&["--t", "2mm:6mm:0"], "COUNT must be at least 1"),
        (&["--h", "10mm-20mm"], "expected START:END:COUNT"),
        (&["--h", "10mm:20mm"], "expected START:END:COUNT"),
        (&["--h", "10mm:20mm:ten"], "whole number"),
        (&["--h", "10 furlongs:20mm:3"], "furlongs"),
        (&["--t", "6mm:2mm:3"], "START must be below END"),
        (&["--kind", "banana"], "banana"),
        (&["--kind", "double", "--mesh", "4,2"], "too coarse"),
        (
            &["--h-over-r", "0.4:-0.6:2", "--t-over-r", "0.1:0.2:2"],
            "must be positive",
        ),
        (
            &["--h-over-r", "0.4mm:0.6:2", "--t-over-r", "0.1:0.2:2"],
            "--h-over-r",
        ),
        (&["--mesh", "4,2"], "too coarse"),
        (&["--mesh", "32x4"], "N_ALONG,N_THROUGH"),
        (&["--threads", "0"], "--threads"),
        (
            &["--kind", "double", "--support", "on-base"],
            "analysed with the rim clamped",
        ),
        (&["--support", "hanging"], "invalid value"),
        (&["--mu", "83mm"], "pressure"),
        (&["--r", "0mm"], "--r"),
        // clap's own checks
        (&["--h-over-r", "0.4:0.6:2"], "--t-over-r"),
        (
            &[
                "--h-over-r",
                "0.4:0.6:2",
                "--t-over-r",
                "0.1:0.2:2",
                "--h",
                "10mm:20mm:2",
            ],
            "cannot be used with",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["map", "--out", out];
        args.extend_from_slice(extra);
        let o = shellwave(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{extra:?} was accepted");
        assert!(stderr.contains(want), "{extra:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{extra:?}: {stderr}");
    }
    // nothing ran, so nothing was written
    assert!(!d.join("map.csv").exists());
    // --out is required
    let o = shellwave(&["map"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
}

#[test]
fn ranges_in_ratios_and_lengths() {
    let a = parse_range("--h", "height H", "10mm:20mm:11", Dimension::Length).unwrap();
    assert_eq!(a.values.len(), 11);
    assert!((a.values[0] - 0.010).abs() < 1e-15);
    assert_eq!(a.values[10], 0.020);
    assert!((a.values[5] - 0.015).abs() < 1e-15);
    let r = parse_range("--t-over-r", "T/R", "0.04:0.25:8", Dimension::Dimensionless).unwrap();
    assert_eq!(r.values.len(), 8);
    assert_eq!(r.values[7], 0.25);
    assert!(r.values.windows(2).all(|w| w[1] > w[0]));
    let one = parse_range("--t", "thickness T", "2mm:2mm:1", Dimension::Length).unwrap();
    assert_eq!(one.values, vec![0.002]);
    assert!(parse_range("--t", "thickness T", "2mm:3mm:1", Dimension::Length).is_err());
    assert!(parse_range("--t", "T/R", "0.1mm:0.2:2", Dimension::Dimensionless).is_err());
    let m = parse_mesh("24, 3").unwrap();
    assert_eq!((m.n_along, m.n_through), (24, 3));
    assert!(parse_mesh("24").is_err());
    assert!(parse_mesh("24,1").is_err());
}
