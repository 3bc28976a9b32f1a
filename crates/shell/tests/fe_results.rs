//! The FE results that docs/status.md and docs/fe.md state, checked on the
//! meshes they were made on (release mode: `cargo test --release -p shell
//! --test fe_results -- --ignored`; CI runs them).
//!
//! Each analysis runs once per test binary (the fixtures below) and is
//! shared by the tests that read it. Two kinds of check:
//! * **regression pins**: the stated number, at a tolerance of the order
//!   of its printed digits (the runs are deterministic);
//! * **independent checks**: properties the number must have whatever it
//!   is: mirror symmetry of a double shell's states and saddles, the index
//!   of every stationary state, `U_b` against the volume-controlled path's
//!   integral of `p dV` (a different route to the same number), equal and
//!   opposite limit pressures, Boyle's law in the tunable shell's sealed
//!   cavities.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::OnceLock;

use shell::analysis::{
    analyse_double, analyse_tunable, barriers_on_meshes, Branch, DoubleShellAnalysis, MeshBarrier,
    PathRecord, StationaryKind, StationaryState, TunableShellAnalysis,
};
use shell::mesh::shell::ShellMeshParams;
use shell::shells::{DoubleShell, DoubleShellParams, TunableShell, TunableShellParams};
use shell::solver::NewtonParams;
use shell::{analyse_single, AnalysisParams, ShellAnalysis, SingleShell, SingleShellParams};

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn of_kind(a: &ShellAnalysis, kind: StationaryKind) -> Vec<&StationaryState> {
    a.stationary.iter().filter(|s| s.kind == kind).collect()
}

/// `int p d(dV)` along the records of one branch and leg, from the sample
/// nearest `dv_from` to the point where `p` crosses zero nearest `dv_to`
/// (a stationary state: the end piece is integrated linearly to `p = 0`).
/// Trapezoid rule; the records are the adaptive path's own points.
fn work_to_zero_crossing(records: &[&PathRecord], dv_from: f64, dv_to: f64) -> f64 {
    let start = (0..records.len())
        .min_by(|&i, &j| {
            (records[i].dv_m3 - dv_from)
                .abs()
                .total_cmp(&(records[j].dv_m3 - dv_from).abs())
        })
        .unwrap();
    // the crossing: consecutive records with p of opposite signs, nearest dv_to
    let crossing = (0..records.len() - 1)
        .filter(|&i| records[i].p_pa * records[i + 1].p_pa <= 0.0 && i + 1 != start)
        .min_by(|&i, &j| {
            (records[i].dv_m3 - dv_to)
                .abs()
                .total_cmp(&(records[j].dv_m3 - dv_to).abs())
        })
        .unwrap();
    let (lo, hi, sign) = if crossing >= start {
        (start, crossing, 1.0)
    } else {
        (crossing + 1, start, -1.0)
    };
    let mut w = 0.0;
    for k in lo..hi {
        let (a, b) = (records[k], records[k + 1]);
        w += 0.5 * (a.p_pa + b.p_pa) * (b.dv_m3 - a.dv_m3);
    }
    // the end piece to the zero of p, linear in p
    let (a, b) = (records[crossing], records[crossing + 1]);
    let dv0 = a.dv_m3 - a.p_pa * (b.dv_m3 - a.dv_m3) / (b.p_pa - a.p_pa);
    let end = if crossing >= start { a } else { b };
    w * sign + 0.5 * end.p_pa * (dv0 - end.dv_m3)
}

/// The records of `branch` on `leg` (0: the deflation from the natural
/// state, 1: the inflation from the inverted state), landed snaps left out.
fn records(a: &ShellAnalysis, branch: Branch, leg: usize) -> Vec<&PathRecord> {
    a.path
        .iter()
        .filter(|r| r.leg == leg && r.branch == branch && !r.snap)
        .collect()
}

/// `int p d(dV)` along `branch` (natural: the deflation leg from the
/// natural minimum; inverted: the inflation leg from the inverted one) to
/// the saddle found on it, and that saddle's energy above the minimum.
fn saddle_work(a: &ShellAnalysis, branch: Branch) -> (f64, f64) {
    let (leg, name) = match branch {
        Branch::Natural => (0, "Natural"),
        Branch::Inverted => (1, "Inverted"),
    };
    let minimum = of_kind(a, StationaryKind::Minimum)[leg];
    let saddle = of_kind(a, StationaryKind::Saddle)
        .into_iter()
        .find(|s| s.source.contains(name))
        .unwrap_or_else(|| panic!("no saddle on the {name} branch: {:?}", a.stationary));
    let w = work_to_zero_crossing(&records(a, branch, leg), minimum.dv_m3, saddle.dv_m3);
    (w, saddle.energy_j - minimum.energy_j)
}

// ---------------------------------------------------------------------------
// The fabricated single shell (R 25.4, H 15, T 2, S 20 mm, mu 83 kPa,
// clamped rim), default 32 x 4 mesh: `shellwave shell`.

fn single() -> &'static ShellAnalysis {
    static A: OnceLock<ShellAnalysis> = OnceLock::new();
    A.get_or_init(|| {
        let s = SingleShell::new(SingleShellParams::default()).unwrap();
        analyse_single(&s, &AnalysisParams::default()).unwrap()
    })
}

/// Regression pin of docs/fe.md "The fabricated shell" and docs/status.md's
/// Status: the inverted pole, U_b, U_r and the limit pressures.
#[test]
#[ignore = "release, 15 s: the fabricated single shell on the default mesh"]
fn fabricated_shell_headline_numbers() {
    let a = single();
    assert!(a.bistable);
    let minima = of_kind(a, StationaryKind::Minimum);
    assert_eq!(minima.len(), 2, "{:?}", a.stationary);
    let inverted = minima[1];
    let (ub, ur) = (a.energy_barrier_j.unwrap(), a.energy_release_j.unwrap());
    let (pmax, pmin) = (a.p_max_pa.unwrap(), a.p_min_pa.unwrap());
    println!(
        "inverted pole {:.4} mm, dV {:.3} ml, U_b {:.4} mJ, U_r {:.4} mJ, p_i,max {pmax:.1} Pa, \
         p_d,min {pmin:.1} Pa",
        inverted.u_pole_m * 1e3,
        inverted.dv_m3 * 1e6,
        ub * 1e3,
        ur * 1e3
    );
    assert!((inverted.u_pole_m - -28.547e-3).abs() < 0.002e-3);
    assert!(rel(ub, 6.735e-3) < 2e-4, "U_b {ub:e}");
    assert!(rel(ur, 5.952e-3) < 2e-4, "U_r {ur:e}");
    assert!(rel(pmax, 180.0) < 1e-3, "p_i,max {pmax}");
    assert!(rel(pmin, -879.2) < 1e-3, "p_d,min {pmin}");
}

/// The saddle the pressure-loaded path crosses (p = 0 on the natural
/// branch) lies 20.4 % above the lowest saddle (on the inverted branch);
/// both are saddles of index 1 with a global unstable mode.
#[test]
#[ignore = "release, 15 s (shared): the fabricated single shell on the default mesh"]
fn fabricated_shell_loaded_path_saddle_is_20_percent_above_the_lowest() {
    let a = single();
    let natural_energy = of_kind(a, StationaryKind::Minimum)[0].energy_j;
    let ub = a.energy_barrier_j.unwrap();
    let saddles = of_kind(a, StationaryKind::Saddle);
    assert!(saddles.len() >= 2, "{:?}", a.stationary);
    for s in &saddles {
        assert_eq!(s.index, 1, "{s:?}");
        assert_eq!(s.global_index, Some(1), "{s:?}");
    }
    let on = |b: &str| {
        saddles
            .iter()
            .find(|s| s.source.contains(b))
            .unwrap_or_else(|| panic!("no saddle on the {b} branch: {saddles:?}"))
    };
    let loaded = (on("Natural").energy_j - natural_energy) / ub;
    println!("loaded-path saddle / U_b = {loaded:.4}");
    assert!((on("Inverted").energy_j - natural_energy - ub).abs() < 1e-12);
    assert!((loaded - 1.204).abs() < 1e-3, "{loaded}");
}

/// Independent route to U_b and U_r: the work `int p d(dV)` along the
/// volume-controlled inverted branch from the inverted minimum to the
/// lowest saddle equals U_b - U_r (the saddle's energy above the inverted
/// state), and along the natural branch from the natural state to its
/// saddle it equals that saddle's energy.
#[test]
#[ignore = "release, 15 s (shared): the fabricated single shell on the default mesh"]
fn fabricated_shell_barrier_is_the_work_of_the_path() {
    let a = single();
    let (ub, ur) = (a.energy_barrier_j.unwrap(), a.energy_release_j.unwrap());
    let (w_inv, _) = saddle_work(a, Branch::Inverted);
    let (w_nat, e_nat) = saddle_work(a, Branch::Natural);
    println!(
        "inverted branch: int p dV = {:.5} mJ against U_b - U_r = {:.5} mJ ({:.1e}); natural \
         branch: {:.5} against {:.5} mJ ({:.1e})",
        w_inv * 1e3,
        (ub - ur) * 1e3,
        rel(w_inv, ub - ur),
        w_nat * 1e3,
        e_nat * 1e3,
        rel(w_nat, e_nat)
    );
    assert!((w_inv - (ub - ur)).abs() < 2e-3 * ub);
    assert!((w_nat - e_nat).abs() < 2e-3 * ub);
}

// ---------------------------------------------------------------------------
// The array's double shell (two R 25.4, H 15, T 2, S 20 mm halves), default
// 32 x 4 mesh per half: `shellwave shell --kind double`, and its barrier
// re-solved on 48 x 6 and 64 x 8 (`--refine 48,6 --refine 64,8`).

struct Double {
    shell: DoubleShell,
    analysis: DoubleShellAnalysis,
}

fn double() -> &'static Double {
    static D: OnceLock<Double> = OnceLock::new();
    D.get_or_init(|| {
        let mut shell = DoubleShell::new(DoubleShellParams::default()).unwrap();
        let analysis = analyse_double(&mut shell, &AnalysisParams::default()).unwrap();
        Double { shell, analysis }
    })
}

/// Regression pin of docs/status.md and data/README.md: H_d, U_b and
/// the limit pressures of `builtin:paper-double`'s analysis.
#[test]
#[ignore = "release, 60 s: the array's double shell on the default mesh"]
fn double_shell_headline_numbers() {
    let d = &double().analysis;
    let a = &d.analysis;
    let ub = a.energy_barrier_j.unwrap();
    println!(
        "H_d {:.4} mm, U_b {:.4} mJ, p {:.2} / {:.2} Pa",
        d.half_travel_m * 1e3,
        ub * 1e3,
        a.p_max_pa.unwrap(),
        a.p_min_pa.unwrap()
    );
    assert!(a.bistable);
    assert!((d.half_travel_m - 14.624e-3).abs() < 0.001e-3);
    assert!(rel(ub, 21.869e-3) < 1e-4, "U_b {ub:e}");
    assert!(rel(a.p_max_pa.unwrap(), 2636.0) < 5e-4);
    assert!(rel(a.barrier_normalised.unwrap(), 0.1729) < 5e-4);
}

/// The double shell is its own mirror image: the two minima, and the two
/// saddles, have equal energies, and the mirror pairs' poles add up to the
/// inverted pole; the limit pressures are equal and opposite.
#[test]
#[ignore = "release, 60 s (shared): the array's double shell on the default mesh"]
fn double_shell_is_mirror_symmetric() {
    let d = &double().analysis;
    let a = &d.analysis;
    let ub = a.energy_barrier_j.unwrap();
    let minima = of_kind(a, StationaryKind::Minimum);
    let saddles = of_kind(a, StationaryKind::Saddle);
    assert_eq!((minima.len(), saddles.len()), (2, 2), "{:?}", a.stationary);
    let u_inv = minima[1].u_pole_m;
    assert!((u_inv + 2.0 * d.half_travel_m).abs() < 1e-9);
    assert!((minima[0].energy_j - minima[1].energy_j).abs() < 1e-12 * ub);
    assert!((saddles[0].energy_j - saddles[1].energy_j).abs() < 1e-9 * ub);
    let sum = saddles[0].u_pole_m + saddles[1].u_pole_m;
    assert!(
        (sum - u_inv).abs() < 1e-6 * d.half_travel_m,
        "{sum} vs {u_inv}"
    );
    let (pmax, pmin) = (a.p_max_pa.unwrap(), a.p_min_pa.unwrap());
    println!("limit pressures {pmax:.3} / {pmin:.3} Pa");
    // sampled extremes of two adaptive paths: equal to their sampling
    assert!(rel(-pmin, pmax) < 3e-4, "{pmax} vs {pmin}");
}

/// Index 0 at both stable states and 1 at both saddles (pressure control,
/// every mode counted), each saddle's unstable mode global; U_b equals the
/// work `int p d(dV)` of the volume-controlled natural branch from the up
/// state to its saddle.
#[test]
#[ignore = "release, 60 s (shared): the array's double shell on the default mesh"]
fn double_shell_indices_and_barrier_by_the_work_of_the_path() {
    let a = &double().analysis.analysis;
    let ub = a.energy_barrier_j.unwrap();
    for s in &a.stationary {
        let expected = match s.kind {
            StationaryKind::Minimum => 0,
            _ => 1,
        };
        assert_eq!(s.index, expected, "{s:?}");
        assert_eq!(s.global_index, Some(expected), "{s:?}");
    }
    let (w, _) = saddle_work(a, Branch::Natural);
    println!(
        "int p dV = {:.5} mJ, U_b = {:.5} mJ ({:.1e})",
        w * 1e3,
        ub * 1e3,
        rel(w, ub)
    );
    assert!(rel(w, ub) < 2e-3);
}

/// Mesh convergence of U_b (docs/status.md: -0.17 and -0.26 % on 48 x 6 and
/// 64 x 8), with the up state of index 0 and the saddle of index 1 on
/// every refined mesh.
#[test]
#[ignore = "release, 100 s (60 s shared): the double shell's barrier on 48 x 6 and 64 x 8"]
fn double_shell_barrier_under_refinement() {
    let d = double();
    let mesh = |n_along, n_through| ShellMeshParams {
        n_along,
        n_through,
        ..d.shell.params.mesh
    };
    let refined: Vec<MeshBarrier> = barriers_on_meshes(
        &d.shell,
        &d.analysis,
        &[mesh(48, 6), mesh(64, 8)],
        &NewtonParams::default(),
    )
    .unwrap()
    .into_iter()
    .map(|r| r.unwrap())
    .collect();
    let ub = d.analysis.analysis.energy_barrier_j.unwrap();
    for (b, expected) in refined.iter().zip([21.832e-3, 21.813e-3]) {
        println!(
            "{:?}: U_b {:.4} mJ ({:+.3} %), index {} / {}",
            b.mesh,
            b.energy_barrier_j * 1e3,
            100.0 * (b.energy_barrier_j / ub - 1.0),
            b.stable_index,
            b.saddle_index
        );
        assert_eq!((b.stable_index, b.saddle_index), (0, 1), "{b:?}");
        assert!(rel(b.energy_barrier_j, expected) < 1e-4, "{b:?}");
    }
}

// ---------------------------------------------------------------------------
// The tunable shell, 10 ml of water in cavity 2, on coarse meshes (16 x 2
// per half of the double shell, 16 x 2 caps): the water stays what was
// injected and each sealed cavity obeys Boyle's law at the stable states.

fn tunable() -> &'static (TunableShell, TunableShellAnalysis) {
    static T: OnceLock<(TunableShell, TunableShellAnalysis)> = OnceLock::new();
    T.get_or_init(|| {
        let mut p = TunableShellParams::default();
        p.double.mesh.n_along = 16;
        p.double.mesh.n_through = 2;
        p.cap_mesh.n_along = 16;
        p.prefill = [0.0, 10e-6];
        let mut t = TunableShell::new(p).unwrap();
        let a = analyse_tunable(
            &mut t,
            &AnalysisParams {
                classify_path: false,
                mep: false,
                ..AnalysisParams::default()
            },
            &shell::NoObserver,
        )
        .unwrap();
        (t, a)
    })
}

#[test]
#[ignore = "release, 30 s: the tunable shell with 10 ml on 16 x 2 meshes"]
fn tunable_shell_keeps_its_water_and_obeys_boyle() {
    let (t, a) = tunable();
    assert_eq!(a.prefill_m3, [0.0, 10e-6]);
    let cavities = t.problem.sealed_cavities();
    assert_eq!(cavities.len(), 2);
    for (k, c) in cavities.iter().enumerate() {
        assert_eq!(c.water_volume, a.prefill_m3[k]);
        assert_eq!(c.air_volume, a.sealed_air_m3[k]);
    }
    // the stable states reported, re-solved: their cavity pressures satisfy
    // (p + p_atm) (V - W) = p_atm A0, with V the geometric cavity volume
    let (nat, inv, _) = t.clone().stable_states(&NewtonParams::default()).unwrap();
    for (state, reported) in [
        (&nat, a.natural_cavity_pressures_pa),
        (&inv, a.inverted_cavity_pressures_pa),
    ] {
        for (k, c) in cavities.iter().enumerate() {
            let v = t.problem.sealed_volume(k, state);
            let p_atm = c.atmospheric_pressure;
            let boyle = (reported[k] + p_atm) * (v - c.water_volume) / (p_atm * c.air_volume);
            println!(
                "cavity {}: V {:.4} ml, W {:.1} ml, p {:.1} Pa, (p + p_atm)(V - W)/(p_atm A0) = {boyle:.12}",
                k + 1,
                v * 1e6,
                c.water_volume * 1e6,
                reported[k]
            );
            assert!((boyle - 1.0).abs() < 1e-9, "cavity {k}: {boyle}");
        }
    }
    // the water compresses cavity 2's air in both states
    assert!(a.natural_cavity_pressures_pa[1] > 0.0 && a.inverted_cavity_pressures_pa[1] > 0.0);
    // every stationary state classified by its index
    for s in &a.analysis.stationary {
        let expected = match s.kind {
            StationaryKind::Minimum => 0,
            StationaryKind::Saddle => 1,
            StationaryKind::HigherSaddle => 2,
        };
        assert!(
            s.index >= expected && (s.kind == StationaryKind::HigherSaddle || s.index == expected)
        );
    }
    assert_eq!(of_kind(&a.analysis, StationaryKind::Minimum).len(), 2);
}
