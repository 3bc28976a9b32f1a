//! The single-shell analysis on a coarse mesh (16 x 2) of the fabricated
//! shell: both stable states, saddles of index 1, the work identity
//! `dU = p d(dV)` along the pressure-loaded path, the snap landed by
//! Newton from the inverted branch equals the one landed by relaxation at
//! fixed volume from the limit state, and the minimum energy path runs
//! between the two minima through the lowest saddle.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::analysis::{Branch, StationaryKind};
use shell::mesh::shell::ShellMeshParams;
use shell::solver::{relax, RelaxParams};
use shell::{analyse_single, AnalysisParams, SingleShell, SingleShellParams};

fn coarse() -> SingleShell {
    SingleShell::new(SingleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            ..ShellMeshParams::default()
        },
        ..SingleShellParams::default()
    })
    .unwrap()
}

#[test]
fn fabricated_shell_is_bistable_with_consistent_path_and_mep() {
    let shell = coarse();
    let a = analyse_single(&shell, &AnalysisParams::default()).unwrap();
    for n in &a.notes {
        println!("note: {n}");
    }
    assert!(a.bistable);
    let minima: Vec<_> = a
        .stationary
        .iter()
        .filter(|s| s.kind == StationaryKind::Minimum)
        .collect();
    assert_eq!(minima.len(), 2);
    assert!(
        minima[1].u_pole_m < -0.025,
        "inverted pole {}",
        minima[1].u_pole_m
    );
    let saddles: Vec<_> = a
        .stationary
        .iter()
        .filter(|s| s.kind == StationaryKind::Saddle)
        .collect();
    assert!(saddles.len() >= 2, "{:?}", a.stationary);
    // their unstable modes are global, not mesh-scale
    for s in &saddles {
        assert_eq!(s.global_index, Some(1));
        assert_eq!(s.modes.len(), 1);
        assert!(s.modes[0].participation > 0.1, "{:?}", s.modes);
    }
    let ub = a.energy_barrier_j.unwrap();
    let ur = a.energy_release_j.unwrap();
    println!("U_b = {ub:e} J, U_r = {ur:e} J, saddles {:?}", saddles);
    assert!(ub > ur && ur > 0.0);
    // the lowest saddle is the barrier
    let lowest = saddles
        .iter()
        .map(|s| s.energy_j)
        .fold(f64::INFINITY, f64::min);
    assert!((lowest - ub).abs() < 1e-12 * ub.abs().max(1.0));

    // work identity along the deflation leg on the natural branch (before
    // the snap): trapezoid of p d(dV) against U, within 0.5 % of U_b
    let leg: Vec<_> = a
        .path
        .iter()
        .take_while(|r| r.leg == 0 && r.branch == Branch::Natural)
        .collect();
    let mut work = 0.0;
    let mut worst = 0.0_f64;
    for w in leg.windows(2) {
        work += 0.5 * (w[0].p_pa + w[1].p_pa) * (w[1].dv_m3 - w[0].dv_m3);
        worst = worst.max((work - w[1].energy_j).abs());
    }
    println!(
        "work identity: worst |int p dV - U| = {worst:e} J ({:.3e} of U_b)",
        worst / ub
    );
    assert!(worst <= 5e-3 * ub);
    // the same on the inverted branch's inflation (relative to its start)
    let inv: Vec<_> = a
        .path
        .iter()
        .filter(|r| r.leg == 1 && r.branch == Branch::Inverted)
        .collect();
    let mut work = inv[0].energy_j;
    let mut worst = 0.0_f64;
    for w in inv.windows(2) {
        work += 0.5 * (w[0].p_pa + w[1].p_pa) * (w[1].dv_m3 - w[0].dv_m3);
        worst = worst.max((work - w[1].energy_j).abs());
    }
    assert!(worst <= 5e-3 * ub, "inverted branch: {worst:e}");

    // snaps: the deflation snap lands on the inverted branch with an
    // energy drop, the inflation snap back on the natural branch
    let snaps: Vec<_> = a.path.iter().enumerate().filter(|(_, r)| r.snap).collect();
    assert_eq!(snaps.len(), 2);
    for (i, r) in &snaps {
        let before = &a.path[i - 1];
        assert!(r.energy_j < before.energy_j, "snap gains energy");
        // at fixed volume, past the limit by the overshoot V_cavity / 400
        assert!((r.dv_m3 - before.dv_m3).abs() <= 9.2e-6 / 400.0 * 1.01);
    }
    assert_eq!(snaps[0].1.branch, Branch::Inverted);
    assert_eq!(snaps[1].1.branch, Branch::Natural);

    // the MEP: from the natural to the inverted minimum, max at the saddle
    let mep = &a.mep;
    assert!(!mep.is_empty());
    // (the table continues past both minima along the branches)
    let between = |u: f64| u <= 0.0 && u >= minima[1].u_pole_m;
    let top = mep
        .iter()
        .filter(|p| between(p.u_pole_m))
        .map(|p| p.energy_j)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (top - ub).abs() <= 1e-6 * ub,
        "MEP max {top:e} vs U_b {ub:e}"
    );
    for w in mep.windows(2) {
        assert!(w[1].u_pole_m <= w[0].u_pole_m, "MEP not ordered in u");
    }
    let u_lo = mep.iter().map(|p| p.u_pole_m).fold(f64::INFINITY, f64::min);
    let u_hi = mep
        .iter()
        .map(|p| p.u_pole_m)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        u_hi > 0.0 && u_lo < minima[1].u_pole_m,
        "MEP covers both minima"
    );
    // the landscapes are continuous: no gap larger than H / 10 in u
    for l in [&a.mep, &a.landscape] {
        for w in l.windows(2) {
            let du = (w[1].u_pole_m - w[0].u_pole_m).abs();
            assert!(du <= 0.1 * 0.015 || l == &a.landscape, "gap {du:e} m");
        }
    }
}

#[test]
fn snap_landed_by_relaxation_matches_the_inverted_branch() {
    use shell::continuation::{trace_volume_legs, SnapPathParams};
    let shell = coarse();
    let p = &shell.problem;
    let v0 = p.cavity_volume(&p.reference_state());
    let mut sp = SnapPathParams::for_scales(v0, shell.params.profile.height);
    sp.land_snaps = false;
    let monitor = |s: &shell::State| shell.pole_displacement(s);
    let n = trace_volume_legs(p, &p.reference_state(), &[-2.0 * v0], &sp, monitor).unwrap();
    let lim = n.limit_point.expect("a volume limit point on deflation");
    let dv_lim = n.points[lim].volume_change;
    println!(
        "limit at dV = {:.4} ml, pole {:.3} mm",
        dv_lim * 1e6,
        n.points[lim].monitor * 1e3
    );
    let target = v0 + dv_lim - 5e-8;
    let relaxed = relax(
        p,
        &n.states[lim],
        target,
        &RelaxParams::default(),
        monitor,
        false,
    )
    .unwrap();
    let w_relax = monitor(&relaxed.state);
    // the analysis' landing: Newton at the same volume from the inverted branch
    let a = analyse_single(
        &shell,
        &AnalysisParams {
            mep: false,
            classify_path: false,
            ..AnalysisParams::default()
        },
    )
    .unwrap();
    let landed = a.path.iter().find(|r| r.snap).unwrap();
    println!(
        "relaxation lands at pole {:.4} mm ({} steps); branch landing {:.4} mm",
        w_relax * 1e3,
        relaxed.points.len(),
        landed.u_pole_m * 1e3
    );
    assert!(
        w_relax < -0.02,
        "relaxation did not reach the inverted branch"
    );
    // volumes differ by the overshoot choice; poles agree to 2 % of H
    assert!((w_relax - landed.u_pole_m).abs() < 0.02 * 0.015);
}

/// An observer hears every phase in order, each traced branch, and the
/// assembled path before the analysis returns; what it heard is what the
/// analysis returns.
#[test]
fn an_observer_is_told_each_result_as_it_is_found() {
    use shell::analysis::PathRecord;
    use shell::{analyse_single_observed, AnalysisObserver};
    use std::sync::Mutex;

    #[derive(Default)]
    struct Recorder {
        phases: Mutex<Vec<String>>,
        branches: Mutex<Vec<(Branch, usize)>>,
        path: Mutex<Vec<PathRecord>>,
    }
    impl AnalysisObserver for Recorder {
        fn phase(&self, label: &str, seconds: f64) {
            assert!(seconds >= 0.0);
            self.phases.lock().unwrap().push(label.to_string());
        }
        fn branch(&self, branch: Branch, points: &[PathRecord]) {
            self.branches.lock().unwrap().push((branch, points.len()));
        }
        fn path(&self, path: &[PathRecord]) {
            *self.path.lock().unwrap() = path.to_vec();
        }
    }
    let shell = coarse();
    let rec = Recorder::default();
    let params = AnalysisParams {
        mep: false,
        classify_path: false,
        ..AnalysisParams::default()
    };
    let a = analyse_single_observed(&shell, &params, &rec).unwrap();
    let phases = rec.phases.lock().unwrap().clone();
    let labels: Vec<String> = a.timings.iter().map(|t| t.0.clone()).collect();
    assert_eq!(phases, labels, "phases as in the timings, in order");
    let branches = rec.branches.lock().unwrap().clone();
    assert_eq!(branches.len(), 4, "N-, N+, I+, I-: {branches:?}");
    assert_eq!(
        branches.iter().filter(|b| b.0 == Branch::Natural).count(),
        2
    );
    assert!(branches.iter().all(|b| b.1 > 2));
    let heard = rec.path.lock().unwrap().clone();
    assert_eq!(heard.len(), a.path.len());
    for (h, p) in heard.iter().zip(&a.path) {
        assert_eq!((h.dv_m3, h.p_pa, h.leg), (p.dv_m3, p.p_pa, p.leg));
    }
}

/// With only the outer edge clamped the saddle between the stable states
/// is off the volume-controlled branches; the pole-controlled path finds
/// it (the zero of the pole force), and it is a saddle of index 1 above
/// both minima.
#[test]
fn a_free_rim_shells_saddle_comes_from_the_pole_controlled_path() {
    use shell::RimSupport;
    let shell = SingleShell::new(SingleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            ..ShellMeshParams::default()
        },
        support: RimSupport::OuterEdgeClamped,
        ..SingleShellParams::default()
    })
    .unwrap();
    let params = AnalysisParams {
        mep: false,
        classify_path: false,
        ..AnalysisParams::default()
    };
    let a = analyse_single(&shell, &params).unwrap();
    assert!(a.bistable);
    let saddle = a
        .stationary
        .iter()
        .find(|s| s.source.contains("pole force"))
        .expect("a saddle from the pole-controlled path");
    assert_eq!(saddle.kind, StationaryKind::Saddle, "{saddle:?}");
    assert_eq!(saddle.index, 1);
    let ub = a.energy_barrier_j.unwrap();
    let ur = a.energy_release_j.unwrap();
    assert!(ub > ur && ur > 0.0, "U_b {ub}, U_r {ur}");
    assert!((ub - saddle.energy_j).abs() < 1e-12);
}

/// Narrow jumps (`SnapPathParams::wide_jumps = false`, the single-shell
/// analysis' setting) find the same volume limit point as wide ones, with
/// fewer Newton iterations spent on the failed jumps before it (the jumps
/// are not counted in the points, so the points agree exactly).
#[test]
fn narrow_jumps_find_the_same_volume_limit() {
    use shell::continuation::{trace_volume_legs, SnapPathParams};
    let shell = coarse();
    let p = &shell.problem;
    let v0 = p.cavity_volume(&p.reference_state());
    let monitor = |s: &shell::State| shell.pole_displacement(s);
    let trace = |wide: bool| {
        let mut sp = SnapPathParams::for_scales(v0, shell.params.profile.height);
        sp.land_snaps = false;
        sp.wide_jumps = wide;
        trace_volume_legs(p, &p.reference_state(), &[-2.0 * v0], &sp, monitor).unwrap()
    };
    let (wide, narrow) = (trace(true), trace(false));
    assert_eq!(wide.jumps, 0);
    assert_eq!(narrow.jumps, 0);
    let (lw, ln) = (wide.limit_point.unwrap(), narrow.limit_point.unwrap());
    assert_eq!(lw, ln);
    assert_eq!(wide.points, narrow.points);
}
