//! The command line: defaults, JSON, outputs and bad input.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::shellwave;

use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let d = common::tmp("cli", name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn default_run_is_the_published_n10_case() {
    let out = shellwave(&["chain", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.trim().lines().count(), 1, "exactly one JSON object");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in [
        "switched",
        "arrival_times_s",
        "velocity_shells_per_s",
        "rhs_evaluations",
        "accepted_steps",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["input_J", "dissipated_J", "final_J", "balance_error"] {
        assert!(v["energy"].get(key).is_some(), "missing energy.{key}");
    }
    assert_eq!(v["arrival_times_s"].as_array().unwrap().len(), 10);
    assert_eq!(v["arrival_times_s"][0].as_f64().unwrap(), 0.136);
    // the default landscape is the FE double shell, not a stand-in
    assert_eq!(v["stand_in"], serde_json::Value::Bool(false));
    // the default reduced model, labelled; the study's outcome beside ours
    assert_eq!(v["coupling"], "work");
    assert_eq!(v["drive_table"], "builtin:paper-double");
    assert_eq!(v["study"]["switched"], 10);
    assert_eq!(v["study"]["n"], 10);
    let out = shellwave(&["chain"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("builtin:paper-double-loaded"), "{text}");
    assert!(text.contains("drive table builtin:paper-double"), "{text}");
    assert!(
        text.contains("the study: 10 of 10 switched; here 1 of 10: a known disagreement"),
        "{text}"
    );
    assert!(!text.contains("stand-in"), "{text}");
    assert!(
        !text.contains("modified by the command-line flags"),
        "{text}"
    );
    // the stand-in is still available by name, and says so; the header,
    // the scenario's description, says that a flag changed the case
    let out = shellwave(&["chain", "--landscape", "builtin:paper-standin"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("stand-in"), "{text}");
    // a modified case is not compared with the study
    assert!(!text.contains("the study:"), "{text}");
    assert!(
        text.contains("(modified by the command-line flags)"),
        "{text}"
    );
}

#[test]
fn out_writes_csvs_and_plots() {
    let d = tmp("out");
    // the stand-in carries the wave: a velocity to plot
    let out = shellwave(&[
        "chain",
        "--n",
        "6",
        "--landscape",
        "builtin:paper-standin",
        "--t-end",
        "0.4s",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "arrivals.csv",
        "energy.csv",
        "series.csv",
        "result.json",
        "waterfall.png",
        "waterfall.svg",
        "velocity.png",
        "velocity.svg",
    ] {
        let p = d.join(f);
        assert!(
            p.exists() && std::fs::metadata(&p).unwrap().len() > 100,
            "{f}"
        );
    }
    let arrivals = std::fs::read_to_string(d.join("arrivals.csv")).unwrap();
    assert_eq!(arrivals.lines().count(), 7);
}

#[test]
fn out_succeeds_when_no_velocity_was_measured() {
    // the default N = 10 drive on the FE landscape reaches only the driven
    // shell: everything is written, the velocity plot is skipped with a note
    let d = tmp("out-no-wave");
    let out = shellwave(&["chain", "--out", d.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["arrivals.csv", "series.csv", "result.json", "waterfall.png"] {
        assert!(d.join(f).exists(), "{f}");
    }
    assert!(!d.join("velocity.png").exists());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no velocity plot"));
}

#[test]
fn flags_with_units_override_the_scenario() {
    let out = shellwave(&[
        "chain",
        "--scenario",
        "n10-backward",
        "--n",
        "8",
        "--lt",
        "22mm",
        "--m",
        "25 g",
        "--beta",
        "1kg/s",
        "--landscape",
        "quartic:ks=250N/m,h=15mm,a=1.1e-3m2",
        "--excite",
        "pressure",
        "--dp",
        "10psi",
        "--pulse",
        "100ms",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["arrival_times_s"].as_array().unwrap().len(), 8);
    assert_eq!(v["stand_in"], serde_json::Value::Bool(false));
}

#[test]
fn bad_input_fails_cleanly_naming_the_problem() {
    let d = tmp("bad");
    let nan_csv = d.join("nan.csv");
    std::fs::write(&nan_csv, "u_pole_m,U_J,dV_m3\n0,0,0\n0.001,NaN,0\n0.002,0,0\n0.003,0,0\n0.004,0,0\n0.005,0,0\n0.006,0,0\n0.007,0,0\n").unwrap();
    let dec_csv = d.join("dec.csv");
    std::fs::write(&dec_csv, "u_pole_m,U_J,dV_m3\n0,0,0\n0.002,0,0\n0.001,0,0\n0.003,0,0\n0.004,0,0\n0.005,0,0\n0.006,0,0\n0.007,0,0\n").unwrap();
    let nan_spec = format!("file:{}", nan_csv.display());
    let dec_spec = format!("file:{}", dec_csv.display());
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["chain", "--n", "0"], "n = 0"),
        (
            vec!["chain", "--orientation", "sideways"],
            "'sideways' is not initial-state | as-tabulated",
        ),
        (vec!["chain", "--lt=-28mm"], "'lt'"),
        (vec!["chain", "--m=-30g"], "'m (shell 1)'"),
        (vec!["chain", "--r", "25.4 furlongs"], "furlongs"),
        (
            vec!["chain", "--dp", "10 psx", "--excite", "pressure"],
            "psx",
        ),
        (vec!["chain", "--landscape", nan_spec.as_str()], "line 3"),
        (
            vec!["chain", "--landscape", dec_spec.as_str()],
            "strictly increasing",
        ),
        (
            vec!["chain", "--landscape", "file:/no/such/file.csv"],
            "/no/such/file.csv",
        ),
        (vec!["chain", "--landscape", "builtin:nonesuch"], "nonesuch"),
        (
            vec!["chain", "--scenario", "/no/such/scenario.toml"],
            "no/such/scenario.toml",
        ),
        (vec!["chain", "--excite", "laser"], "laser"),
        (vec!["chain", "--t-end", "NaN"], "t_end"),
        (
            vec!["chain", "--drive-table", "builtin:nonesuch"],
            "nonesuch",
        ),
        (
            vec!["chain", "--drive-table", "file:/no/such/drive.csv"],
            "/no/such/drive.csv",
        ),
        (
            vec![
                "chain",
                "--drive-table",
                "builtin:paper-double",
                "--excite",
                "pressure",
            ],
            "needs excite = tanh",
        ),
        (vec!["figure", "fig99", "--out", "/tmp"], "fig99"),
    ];
    for (args, needle) in cases {
        let out = shellwave(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected '{needle}' in: {err}"
        );
    }
}

#[test]
fn theory_json_and_its_bad_input() {
    let out = shellwave(&["theory", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "k_N_per_m",
        "ks_N_per_m",
        "c0_shells_per_s",
        "cs_shells_per_s",
        "E_min_J",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    let out = shellwave(&["theory", "--e-in", "300mJ", "--beta", "0.1kg/s", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "c_shells_per_s",
        "c_small_c_shells_per_s",
        "w_shells",
        "N_stop",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // below E_min: a labelled "no wave", no NaN
    let out = shellwave(&["theory", "--e-in", "1mJ", "--json"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("NaN"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["no_wave"], serde_json::Value::Bool(true));
    // negative damping, a biased landscape: clear errors
    for (args, needle) in [
        (vec!["theory", "--e-in", "300mJ", "--beta=-1"], "beta"),
        (
            vec!["theory", "--landscape", "builtin:tunable"],
            "symmetric",
        ),
        (vec!["theory", "--e-in", "3 furlongs"], "furlongs"),
    ] {
        let out = shellwave(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(err.to_lowercase().contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn sweep_appends_and_resumes() {
    let d = tmp("sweep");
    let dir = d.to_str().unwrap();
    let out = shellwave(&[
        "sweep",
        "--set",
        "f=20,40",
        "--set",
        "beta=0,1kg/s",
        "--n",
        "6",
        "--t-end",
        "0.4s",
        "--out",
        dir,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("4 points: 4 computed, 0 reused"));
    // a larger grid: only the new points run
    let out = shellwave(&[
        "sweep",
        "--set",
        "f=20,40,80",
        "--set",
        "beta=0,1kg/s",
        "--n",
        "6",
        "--t-end",
        "0.4s",
        "--out",
        dir,
    ]);
    assert!(out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("6 points: 2 computed, 4 reused"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let csv = std::fs::read_to_string(d.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "one header and six rows");
    assert!(d.join("sweep.summary.json").exists());
    let out = shellwave(&["sweep", "--set", "colour=red", "--out", dir]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot sweep 'colour'"));
}

/// `shellwave shell` refuses bad geometry, material and meshes with a
/// message naming the problem (no FE run starts).
#[test]
fn shell_bad_input_is_refused_clearly() {
    let cases: &[(&[&str], &str)] = &[
        (&["shell", "--t", "-2mm"], "T = -0.002 must be positive"),
        (&["shell", "--t", "0mm"], "T = 0 must be positive"),
        (&["shell", "--h", "0mm"], "H = 0 must be positive"),
        (&["shell", "--s", "-1mm"], "S = -0.001 must be non-negative"),
        (&["shell", "--mu", "0kPa"], "--mu"),
        (&["shell", "--mu", "NaN kPa"], "mu"),
        (&["shell", "--mesh", "4,1"], "too coarse"),
        (&["shell", "--mesh", "32"], "N_ALONG,N_THROUGH"),
        (
            &["shell", "--mesh", "32,4,1.5"],
            "grading = 1.5 must lie in [0, 1)",
        ),
        (&["shell", "--mesh", "32,4,x"], "GRADING"),
        (&["shell", "--h", "20mm", "--t", "6mm"], "self-intersects"),
        (
            &["shell", "--kind", "double", "--support", "outer-edge"],
            "rim clamped",
        ),
        (
            &["shell", "--kind", "double", "--mass", "-3g"],
            "positive mass",
        ),
        (&["shell", "--refine", "64,8"], "use it with --kind double"),
        (
            &["shell", "--kind", "double", "--refine", "64"],
            "N_ALONG,N_THROUGH",
        ),
        (&["shell", "--kind", "sphere"], "--inner-radius"),
        (
            &[
                "shell",
                "--kind",
                "sphere",
                "--inner-radius",
                "2mm",
                "--outer-radius",
                "1mm",
                "--dv-max",
                "1ml",
            ],
            "inner radius < outer radius",
        ),
    ];
    for (args, needle) in cases {
        let out = shellwave(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(
            err.to_lowercase().contains(&needle.to_lowercase()),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
}

/// The thick sphere through the CLI: path.csv with the schema columns and
/// pressures within 0.5 % of the closed form.
#[test]
fn shell_sphere_runs_and_matches_the_closed_form() {
    let dir = tmp("sphere");
    let out = shellwave(&[
        "shell",
        "--kind",
        "sphere",
        "--inner-radius",
        "10mm",
        "--outer-radius",
        "15mm",
        "--mu",
        "83kPa",
        "--dv-max",
        "20ml",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let err = v["max_relative_pressure_error"].as_f64().unwrap();
    assert!(err < 5e-3, "sphere error {err}");
    let csv = std::fs::read_to_string(dir.join("path.csv")).unwrap();
    assert!(csv.starts_with("dv_m3,p_Pa,p_exact_Pa,u_pole_m,U_J,stable"));
}

/// `shellwave shell --meridian FILE`: bad files are refused naming the
/// problem; a file of the cubic's points gives the built-in shell's
/// numbers, and the run records the meridian.
#[test]
fn shell_meridian_files_are_read_and_checked() {
    let dir = std::env::temp_dir().join(format!("shellwave-meridian-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let cubic: String = std::iter::once("# the cubic dome, H = 15 mm\nr_mm,z_mm\n".to_string())
        .chain((0..=8).map(|i| {
            let x = i as f64 / 8.0;
            format!(
                "{},{}\n",
                25.4 * x,
                15.0 * (1.0 + 2.0 * x.powi(3) - 3.0 * x * x)
            )
        }))
        .collect();
    let good = write("cubic.csv", &cubic);
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![dir.join("none.csv").display().to_string()],
            "cannot read the meridian file",
        ),
        (
            vec![write("h.csv", "x,y\n0,1\n1,0\n")],
            "r_m,z_m or r_mm,z_mm",
        ),
        (
            vec![write("n.csv", "r_m,z_m\n0,0.01\n0.01,abc\n0.02,0\n")],
            "'abc' is not a number",
        ),
        (
            vec![write(
                "i.csv",
                "r_m,z_m\n0,0.01\n0.01,0.005\n0.005,0.002\n0.02,0\n",
            )],
            "increase strictly",
        ),
        (
            vec![write("p.csv", "r_m,z_m\n0.001,0.01\n0.01,0.005\n0.02,0\n")],
            "pole on the axis",
        ),
        (
            vec![good.clone(), "--t".into(), "8mm".into()],
            "self-intersects",
        ),
        (
            vec![good.clone(), "--h".into(), "12mm".into()],
            "cannot be used with",
        ),
        (
            vec![good.clone(), "--kind".into(), "double".into()],
            "use it with --kind single",
        ),
    ];
    for (extra, expect) in &cases {
        let mut args = vec!["shell".to_string(), "--meridian".into()];
        args.extend(extra.iter().cloned());
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = shellwave(&refs);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(
            err.contains(expect),
            "{args:?}: expected '{expect}' in: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let quick = ["--mesh", "12,2", "--no-mep", "--no-classify", "--json"];
    let run = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["shell"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&quick);
        let out = shellwave(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let out_dir = dir.join("run");
    let a = run(&["--meridian", &good, "--out", out_dir.to_str().unwrap()]);
    let b = run(&[]);
    let (ua, ub) = (
        a["energy_release_J"].as_f64().unwrap(),
        b["energy_release_J"].as_f64().unwrap(),
    );
    assert!((ua / ub - 1.0).abs() < 1e-9, "U_r {ua} vs {ub}");
    assert_eq!(a["meridian"]["points"], 9);
    assert!((a["meridian"]["H_m"].as_f64().unwrap() - 0.015).abs() < 1e-12);
    assert!(out_dir.join("meridian.csv").exists());
    // branches are written as they are traced
    let branches = std::fs::read_to_string(out_dir.join("branches.csv")).unwrap();
    assert!(branches.starts_with("branch,dv_m3,p_Pa,u_pole_m,U_J"));
    assert!(branches.contains("\nnatural,") && branches.contains("\ninverted,"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 22 (strict inputs, the drive): every drive value is parsed
/// whatever the drive, and one the drive does not use is a warning.
#[test]
fn drive_values_are_parsed_whatever_the_drive_and_unused_ones_warned() {
    let bad = shellwave(&["chain", "--dp", "10parsec", "--t-end", "0.01s"]);
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("dp") && err.contains("parsec"), "{err}");
    let unused = shellwave(&["chain", "--dp", "10psi", "--t-end", "0.01s", "--json"]);
    assert!(unused.status.success());
    let err = String::from_utf8_lossy(&unused.stderr);
    assert!(
        err.contains("warning") && err.contains("dp is ignored") && err.contains("tanh"),
        "{err}"
    );
    // and the other way round: a pulse ignores the tanh's f
    let unused = shellwave(&[
        "chain",
        "-s",
        "p10psi-forward",
        "--f",
        "50 Hz",
        "--t-end",
        "0.01s",
        "--json",
    ]);
    assert!(
        unused.status.success(),
        "{}",
        String::from_utf8_lossy(&unused.stderr)
    );
    let err = String::from_utf8_lossy(&unused.stderr);
    assert!(
        err.contains("f is ignored") && err.contains("pressure"),
        "{err}"
    );
}

/// Issue 23: writing to a closed stdout (`shellwave chain --list | head
/// -1`) ends quietly with exit 0, not the standard library's panic.
#[test]
fn a_closed_stdout_ends_quietly() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_shellwave"))
        .args(["chain", "--list"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // close the reading end before the child writes everything
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

/// Issue 23 (units): a bare number far outside what the quantity can be is
/// an error with the unit it was likely meant in; a negative one reaches
/// the model's validation and gets its message.
#[test]
fn implausible_bare_numbers_are_refused_with_a_hint() {
    for (args, hint) in [
        (["--lt", "22"], "did you mean 22mm?"),
        (["--m", "30"], "did you mean 30g?"),
    ] {
        let out = shellwave(&["chain", args[0], args[1], "--t-end", "0.01s"]);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("not a plausible") && err.contains(hint),
            "{err}"
        );
    }
    let out = shellwave(&["chain", "--lt", "-5mm", "--t-end", "0.01s"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("'lt'") && err.contains("must be a finite number > 0"),
        "{err}"
    );
    // and the same numbers with their units run
    let out = shellwave(&["chain", "--lt", "22mm", "--m", "30g", "--t-end", "0.01s"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Issue 23 (energy honesty): on the stand-in with the default (paper)
/// coupling the summary and the JSON warn of the work done beyond the
/// potential; the work coupling does not warn.
#[test]
fn the_paper_couplings_extra_work_is_warned_about() {
    let stand_in = "quartic:ks=250,h=0.015,a=1.1e-3";
    let text = shellwave(&["chain", "--landscape", stand_in]);
    assert!(text.status.success());
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert!(
        stdout.contains("the paper coupling did") && stdout.contains("--coupling work"),
        "{stdout}"
    );
    let json = shellwave(&["chain", "--landscape", stand_in, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let warned = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap_or("").contains("beyond the potential"));
    assert!(warned, "{}", v["warnings"]);
    let work = shellwave(&[
        "chain",
        "--landscape",
        stand_in,
        "--coupling",
        "work",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&work.stdout).unwrap();
    assert!(
        !v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap_or("").contains("beyond the potential")),
        "{}",
        v["warnings"]
    );
}

#[test]
fn negative_fe_values_reach_their_validation_and_are_named() {
    // a leading '-' is a value, not a flag: each is refused by the FE
    // array's own check, naming the flag or the quantity
    for (flag, value, named) in [
        ("--density", "-1000kg/m3", "--density"),
        ("--alpha", "-1", "alpha"),
        ("--rho-inf", "-0.5", "rho_inf"),
        ("--dt-max", "-1ms", "--dt-max"),
    ] {
        let out = shellwave(&[
            "chain", "--model", "fe", "--n", "2", "--mesh", "16,2", "--t-end", "1ms", flag, value,
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{flag} {value}: {err}");
        assert!(err.contains(named), "{flag} {value}: {err}");
        assert!(!err.contains("unexpected argument"), "{err}");
    }
}

#[test]
fn an_error_says_its_reason_once() {
    // the reason is in each error's message; it must not come back as the
    // source at the end of the report
    for (args, reason) in [
        (
            vec![
                "chain",
                "--landscape",
                "quartic:ks=10parsec,h=15mm,a=1e-3m2",
            ],
            "unknown unit 'parsec'",
        ),
        (
            vec![
                "chain",
                "--n",
                "2",
                "--landscape",
                "file:/nonexistent/table.csv",
            ],
            "No such file or directory",
        ),
    ] {
        let out = shellwave(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert_eq!(err.matches(reason).count(), 1, "{err}");
    }
}
