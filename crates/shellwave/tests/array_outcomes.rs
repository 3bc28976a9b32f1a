//! The array outcomes that docs/status.md and docs/model.md report, through the
//! command line (`shellwave chain --json`). Each test says what it does:
//! * **pin**: a regression pin of the reported number (switched counts,
//!   first arrivals, final poles), at the digits the docs print;
//! * **property**: what must hold whatever the numbers (a mirror image, an
//!   ordering, a shell stopped between its saddle and its other state).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::shellwave;

struct Run {
    switched: usize,
    arrived_in_order: usize,
    arrivals: Vec<Option<f64>>,
    final_mm: Vec<f64>,
}

fn chain(args: &[&str]) -> Run {
    let mut all = vec!["chain", "--json"];
    all.extend_from_slice(args);
    let out = shellwave(&all);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    Run {
        switched: v["switched"].as_u64().unwrap() as usize,
        arrived_in_order: v["arrived_in_order"].as_u64().unwrap() as usize,
        arrivals: v["arrival_times_s"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_f64())
            .collect(),
        final_mm: v["final_u_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| u.as_f64().unwrap() * 1e3)
            .collect(),
    }
}

/// Mirror images agree to the integrator's tolerance (rtol 1e-9 in these
/// scenarios): measured 5e-12 s on the stand-in array and 2.7e-9 s with the
/// (mirrored) tunable table.
const MIRROR_TOLERANCE_S: f64 = 1e-7;

fn assert_close(got: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert!(got.len() >= expected.len(), "{what}: {got:?}");
    for (j, (g, e)) in got.iter().zip(expected).enumerate() {
        assert!((g - e).abs() <= tol, "{what}, shell {}: {g} vs {e}", j + 1);
    }
}

/// The reduced model before issue 20's default: the minimum energy path
/// with the paper coupling and a 1-DOF driven shell.
const MEP_PAPER: [&str; 4] = ["--landscape", "builtin:paper-double", "--coupling", "paper"];

fn chain_with(base: &[&str], args: &[&str]) -> Run {
    let all: Vec<&str> = base.iter().chain(args).copied().collect();
    chain(&all)
}

/// The FE array's shells 2 to 4 after the N = 10 tanh drive (32 x 4,
/// docs/fe-array.md), mm.
const FE_ARRAY_TANH_MM: [f64; 3] = [2.467, 1.177, 0.58];

/// Pin and property (docs/model.md, "The reduced model against the FE
/// array"): the default reduced model (pressure-loaded path, work
/// coupling, the driven shell's drive table) switches the FE array's one
/// shell on the published tanh drive, forward, backward and at N = 12 and
/// with the tunable shell, and puts shells 2 to 4 within 3 % of the FE
/// array's.
#[test]
fn the_default_reduced_model_matches_the_fe_array_on_the_tanh_drive() {
    let f = chain(&[]);
    assert_eq!((f.switched, f.arrived_in_order), (1, 1));
    assert_close(
        &f.final_mm,
        &[29.248, 2.429, 1.155, 0.567, 0.284],
        0.002,
        "final poles",
    );
    for (j, fe) in FE_ARRAY_TANH_MM.iter().enumerate() {
        let got = f.final_mm[j + 1];
        assert!(
            (got / fe - 1.0).abs() < 0.03,
            "shell {}: {got} vs FE {fe}",
            j + 2
        );
    }
    let b = chain(&["--scenario", "n10-backward"]);
    assert_eq!((b.switched, b.arrived_in_order), (1, 1));
    for j in 0..10 {
        assert!(
            (b.final_mm[9 - j] - (29.248 - f.final_mm[j])).abs() < 0.002,
            "backward shell {}: {:?}",
            10 - j,
            b.final_mm
        );
    }
    for scenario in ["n12-forward", "tunable-12p1-forward"] {
        let r = chain(&["--scenario", scenario]);
        assert_eq!((r.switched, r.arrived_in_order), (1, 1), "{scenario}");
        assert!(
            (r.final_mm[1] - 2.43).abs() < 0.01,
            "{scenario}: {:?}",
            r.final_mm
        );
    }
    // without the drive table the driven shell sweeps its table's volume
    // and shell 2 goes four times as far
    let one_dof = chain(&["--drive-table", "none"]);
    assert_close(
        &one_dof.final_mm[..2],
        &[29.248, 9.60],
        0.01,
        "1-DOF driven shell",
    );
}

/// Pin: the 10 psi pulse on the default reduced model. Two shells pass
/// their midpoints within the 10.1 ms the FE array runs (its front reaches
/// five before its Newton fails; docs/model.md says why no 1-DOF shell
/// follows it), five by 0.6 s.
#[test]
fn the_default_reduced_model_on_the_10_psi_pulse() {
    let r = chain(&["--scenario", "p10psi-forward"]);
    assert_eq!((r.switched, r.arrived_in_order), (5, 5));
    let t: Vec<f64> = r.arrivals[..5].iter().map(|t| t.unwrap() * 1e3).collect();
    assert_close(
        &t,
        &[3.063, 8.761, 17.991, 31.612, 106.956],
        0.002,
        "arrivals (ms)",
    );
}

/// Pin (docs/status.md "The arrays on the FE landscape", docs/model.md): on the FE
/// minimum energy path with the paper coupling (the model before issue
/// 20's default) the published N = 10 tanh drive reaches only the driven
/// shell; each shell ahead stops at about half the travel of the one
/// before it. Property: shell 2 ends past its saddle (9.86 mm) and short
/// of its other state (2 H_d = 29.25 mm), so the switched count is 2 with
/// one arrival.
#[test]
fn fe_table_n10_forward_reaches_only_the_driven_shell() {
    let r = chain(&MEP_PAPER);
    assert_eq!((r.switched, r.arrived_in_order), (2, 1));
    assert_eq!(r.arrivals[0], Some(0.136));
    assert!(
        r.arrivals[1..].iter().all(Option::is_none),
        "{:?}",
        r.arrivals
    );
    assert_close(
        &r.final_mm,
        &[29.25, 10.69, 5.88, 3.06, 1.51, 0.72],
        0.005,
        "final poles",
    );
    assert!(r.final_mm[1] > 9.86 && r.final_mm[1] < 29.25);
    // the screening: each of shells 2 to 6 ends below 0.6 of the one before
    for w in r.final_mm[1..6].windows(2) {
        assert!(w[1] < 0.6 * w[0], "{:?}", r.final_mm);
    }
}

/// Pin: backward on the FE table, the same outcome (one arrival, two
/// switched), the array read from each shell's initial state.
#[test]
fn fe_table_n10_backward_reaches_only_the_driven_shell() {
    let r = chain_with(&MEP_PAPER, &["--scenario", "n10-backward"]);
    assert_eq!((r.switched, r.arrived_in_order), (2, 1));
    assert_eq!(r.arrivals[9], Some(0.136));
    assert!(
        r.arrivals[..9].iter().all(Option::is_none),
        "{:?}",
        r.arrivals
    );
}

/// Pin: N = 12 and the charged tunable shell (12 + 1) on the FE table: one
/// arrival either way (docs/status.md "Tunable shells").
#[test]
fn fe_table_n12_and_tunable_arrays_reach_only_the_driven_shell() {
    for scenario in ["n12-forward", "tunable-12p1-forward"] {
        let r = chain_with(&MEP_PAPER, &["--scenario", scenario]);
        assert_eq!((r.switched, r.arrived_in_order), (2, 1), "{scenario}");
    }
}

/// Pin (docs/status.md, figure 8): on the analytic stand-in the same drive switches
/// all 10, with these arrival times. Property: the backward wave is the
/// forward one mirrored, arrival for arrival.
#[test]
fn stand_in_n10_switches_all_ten_and_mirrors() {
    let f = chain(&["--landscape", "builtin:paper-standin"]);
    assert_eq!((f.switched, f.arrived_in_order), (10, 10));
    let t: Vec<f64> = f.arrivals.iter().map(|t| t.unwrap()).collect();
    assert_close(
        &t,
        &[
            0.136, 0.142238, 0.148782, 0.155699, 0.162849, 0.169517, 0.174695, 0.178137, 0.180173,
            0.181117,
        ],
        2e-6,
        "arrival times (s)",
    );
    let b = chain(&[
        "--scenario",
        "n10-backward",
        "--landscape",
        "builtin:paper-standin",
    ]);
    assert_eq!(b.switched, 10);
    for j in 0..10 {
        let (tf, tb) = (f.arrivals[j].unwrap(), b.arrivals[9 - j].unwrap());
        assert!(
            (tf - tb).abs() < MIRROR_TOLERANCE_S,
            "shell {}: {tf} vs {tb}",
            j + 1
        );
    }
}

/// Pin (docs/status.md "Tunable shells", figure 14): on the stand-in array the
/// charged tunable shell at position 7 stops the wave from either end after
/// 4 of 13 shells, where the 12 shells alone switch all 12; the shells
/// ahead of it stop part-way (30, 25.5, 20.8, 15.8, 10.8, 5.9 mm) and the
/// tunable shell moves 0.8 mm. Property: the two launches stop at the same
/// count, at the mirrored arrival times.
#[test]
fn stand_in_tunable_array_stops_the_wave_after_four_shells() {
    let plain = chain(&[
        "--scenario",
        "n12-forward",
        "--landscape",
        "builtin:paper-standin",
    ]);
    assert_eq!((plain.switched, plain.arrived_in_order), (12, 12));
    let f = chain(&[
        "--scenario",
        "tunable-12p1-forward",
        "--landscape",
        "builtin:paper-standin",
    ]);
    assert_eq!((f.switched, f.arrived_in_order), (4, 4));
    assert_close(
        &f.final_mm,
        &[30.0, 25.5, 20.8, 15.8, 10.8, 5.9, 0.8],
        0.05,
        "final poles",
    );
    let b = chain(&[
        "--scenario",
        "tunable-12p1-backward",
        "--landscape",
        "builtin:paper-standin",
    ]);
    assert_eq!((b.switched, b.arrived_in_order), (4, 4));
    for j in 0..13 {
        match (f.arrivals[j], b.arrivals[12 - j]) {
            (Some(tf), Some(tb)) => assert!(
                (tf - tb).abs() < MIRROR_TOLERANCE_S,
                "shell {}: {tf} vs {tb}",
                j + 1
            ),
            (None, None) => {}
            other => panic!("shell {}: {other:?}", j + 1),
        }
    }
}

/// Pin (issue 18's starting point): the 10 psi pulse on the FE table moves
/// the first three shells in order and leaves none switched at t_end.
#[test]
fn fe_table_10_psi_pulse_leaves_no_shell_switched() {
    let r = chain_with(&MEP_PAPER, &["--scenario", "p10psi-forward"]);
    assert_eq!((r.switched, r.arrived_in_order), (0, 3));
    assert!(
        r.final_mm.iter().all(|u| u.abs() < 0.01),
        "{:?}",
        r.final_mm
    );
}

/// Property and pin (docs/model.md, "The path-consistent mass"): the FE
/// minimum energy path (paper coupling) carries its path mass, and on the tanh drive, whose response is
/// quasi-static, the path mass leaves the outcome as it is (2 switched,
/// shell 2 at 10.69 mm); under the 10 psi pulse it switches none either
/// but brings the first arrival earlier.
#[test]
fn fe_table_path_mass_changes_nothing_under_tanh_and_speeds_the_pulse() {
    let constant = chain_with(&MEP_PAPER, &["--t-end", "0.4s"]);
    let path = chain_with(&MEP_PAPER, &["--t-end", "0.4s", "--mass-model", "path"]);
    assert_eq!(path.switched, constant.switched);
    assert_close(&path.final_mm, &constant.final_mm, 0.01, "tanh, path mass");
    assert_close(
        &path.final_mm[..2],
        &[29.25, 10.69],
        0.005,
        "tanh, path mass",
    );
    let pc = chain_with(&MEP_PAPER, &["-s", "p10psi-forward", "--t-end", "0.2s"]);
    let pp = chain_with(
        &MEP_PAPER,
        &[
            "-s",
            "p10psi-forward",
            "--t-end",
            "0.2s",
            "--mass-model",
            "path",
        ],
    );
    assert_eq!((pc.switched, pp.switched), (0, 0));
    let (Some(tc), Some(tp)) = (pc.arrivals[0], pp.arrivals[0]) else {
        panic!("no first arrival: {:?} {:?}", pc.arrivals, pp.arrivals);
    };
    assert!(tp < 0.7 * tc, "path mass {tp} s against {tc} s");
}
