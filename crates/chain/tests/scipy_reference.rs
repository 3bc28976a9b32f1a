//! Arrival times agree with an independent scipy `solve_ivp(method="DOP853")`
//! solution of the same scenario (`scripts/peer/chain_scipy.py`) to 1e-6 s.
//! Needs python3 with scipy and numpy: `#[ignore]`d so that `cargo test`
//! runs on a machine without them, run by `.ci/run` (which installs them and
//! fails if it cannot) with `--ignored`, and failing, not skipping, when
//! they are missing.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use chain::testing::{published, standin_quartic};
use chain::{simulate, Coupling, Direction, Excitation, Outlet, Scenario};
use landscape::{Interpolation, Landscape};
use std::path::PathBuf;
use std::process::Command;
use std::sync::Arc;

fn script() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/peer/chain_scipy.py")
}

fn scipy_available() -> Result<(), String> {
    let out = Command::new("python3")
        .args(["-c", "import scipy, numpy; print(scipy.__version__)"])
        .output()
        .map_err(|e| format!("python3 not runnable: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err("python3 has no scipy/numpy (pip install scipy numpy)".into())
    }
}

fn args_for(sc: &Scenario, landscape_arg: &[String]) -> Vec<String> {
    let s0 = &sc.shells[0];
    let mut a: Vec<String> = vec![
        script().display().to_string(),
        "--n".into(),
        sc.shells.len().to_string(),
        "--m".into(),
        s0.mass.to_string(),
        "--beta".into(),
        s0.damping.to_string(),
        "--lt".into(),
        sc.tubes.length.to_string(),
        "--r".into(),
        sc.tubes.radius.to_string(),
        "--coupling".into(),
        match sc.coupling {
            Coupling::Paper => "paper".into(),
            Coupling::Work => "work".into(),
        },
        "--outlet".into(),
        match sc.outlet {
            Outlet::Vented => "vented".into(),
            Outlet::Sealed => "sealed".into(),
        },
        "--from".into(),
        match sc.direction {
            Direction::Forward => "left".into(),
            Direction::Backward => "right".into(),
        },
        "--t-end".into(),
        sc.solver.t_end.to_string(),
        "--rtol".into(),
        sc.solver.rtol.to_string(),
        "--atol".into(),
        sc.solver.atol.to_string(),
    ];
    match sc.excitation {
        Excitation::Tanh { f, t0 } => a.extend(
            [
                "--excite",
                "tanh",
                "--f",
                &f.to_string(),
                "--t0",
                &t0.to_string(),
            ]
            .map(String::from),
        ),
        Excitation::Pressure {
            dp,
            start,
            duration,
        } => a.extend(
            [
                "--excite",
                "pressure",
                "--dp",
                &dp.to_string(),
                "--pulse-start",
                &start.to_string(),
                "--pulse",
                &duration.to_string(),
            ]
            .map(String::from),
        ),
        Excitation::None => unreachable!(),
    }
    a.extend(landscape_arg.iter().cloned());
    a
}

fn compare(name: &str, sc: &Scenario, landscape_arg: &[String]) {
    let ours = simulate(sc).unwrap();
    let out = Command::new("python3")
        .args(args_for(sc, landscape_arg))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{name}: scipy script failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let theirs = v["arrival_times_s"].as_array().unwrap();
    assert_eq!(theirs.len(), ours.n);
    let mut worst = 0.0f64;
    let mut compared = 0;
    for (j, t) in theirs.iter().enumerate() {
        match (ours.arrival_times_s[j], t.as_f64()) {
            (Some(a), Some(b)) => {
                worst = worst.max((a - b).abs());
                compared += 1;
            }
            (None, None) => {}
            other => panic!("{name}: shell {} arrival differs: {other:?}", j + 1),
        }
    }
    println!("{name}: {compared} arrivals, max |t_rust - t_scipy| = {worst:.3e} s");
    assert!(compared >= 3, "{name}: the wave must travel");
    assert!(worst < 1e-6, "{name}: max difference {worst:e} s");
}

#[test]
#[ignore = "needs python3 with scipy and numpy (pip install scipy numpy); CI runs it"]
fn arrival_times_match_scipy_dop853() {
    if let Err(why) = scipy_available() {
        panic!("the scipy cross-check cannot run: {why}");
    }
    let quartic = vec![
        "--landscape".to_string(),
        "quartic:ks=250,h=0.015,a=0.0011".to_string(),
    ];
    let tight = |mut sc: Scenario| {
        sc.solver.rtol = 1e-10;
        sc.solver.atol = 1e-13;
        sc.solver.t_end = 0.6;
        sc
    };
    compare(
        "n10 forward tanh",
        &tight(published(10, standin_quartic(), Direction::Forward)),
        &quartic,
    );
    compare(
        "n10 backward tanh",
        &tight(published(10, standin_quartic(), Direction::Backward)),
        &quartic,
    );
    let mut sc = tight(published(10, standin_quartic(), Direction::Forward));
    sc.excitation = Excitation::Pressure {
        dp: 68_947.57,
        start: 0.0,
        duration: 0.1,
    };
    compare("n10 forward 10 psi", &sc, &quartic);
    let mut sc = tight(published(12, standin_quartic(), Direction::Backward));
    sc.coupling = Coupling::Work;
    sc.outlet = Outlet::Sealed;
    sc.excitation = Excitation::Pressure {
        dp: 103_421.4,
        start: 0.01,
        duration: 0.1,
    };
    compare("n12 backward 15 psi work sealed", &sc, &quartic);

    // a tabulated landscape, identical interpolant (not-a-knot splines)
    let q = standin_quartic();
    let h = q.half_travel();
    let data = q.sample(-0.5 * h, 2.5 * h, 121);
    let dir = std::env::temp_dir().join(format!("shellwave-scipy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("table.csv");
    std::fs::write(&csv, data.to_csv_string()).unwrap();
    let table = Arc::new(Landscape::from_table(data, Interpolation::Spline, "table").unwrap());
    compare(
        "n10 forward tanh, tabulated",
        &tight(published(10, table, Direction::Forward)),
        &["--landscape-csv".to_string(), csv.display().to_string()],
    );
}
