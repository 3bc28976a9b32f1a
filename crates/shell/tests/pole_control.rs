//! Pole-cap displacement control of the fabricated single shell (clamped
//! rim, no cavity pressure) and the inertia of the tangent along the path.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::{
    DisplacementControlParams, RimSupport, SingleShell, SingleShellParams, SingleShellPolePath,
};

fn print(path: &SingleShellPolePath) {
    println!(
        "{} unknowns, {} pole-cap nodes, {}",
        path.unknowns, path.pole_cap_nodes, path.support
    );
    println!("w [mm]   F [N]   U [mJ]   dV [ml]   Newton   n_neg(pole held)  n_neg(force fixed)");
    for p in &path.points {
        let (c, f) = p
            .stability
            .map(|s| {
                (
                    format!("{}/{}", s.controlled.negative, s.controlled.zero),
                    format!("{}/{}", s.free.negative, s.free.zero),
                )
            })
            .unwrap_or_default();
        println!(
            "{:9.4} {:10.5} {:12.6} {:10.5} {:3} {:>8} {:>8}",
            p.pole_displacement * 1e3,
            p.pole_force,
            p.energy * 1e3,
            p.volume_change * 1e6,
            p.newton_iterations,
            c,
            f
        );
    }
    println!("stopped: {:?}", path.stopped);
}

/// Short push (1 mm): converges, force negative (pushing down), U > 0
/// growing, dV < 0, and stable (no negative eigenvalue) at every point.
/// Work identity: dU = F dw (F the multiplier, upward positive), so U = int F dw.
#[test]
fn short_pole_push_is_stable_and_obeys_work_identity() {
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let mut params = DisplacementControlParams::for_span(1e-3);
    params.initial_step = 0.25e-3;
    params.max_step = 0.25e-3;
    let path = shell.trace_pole(-1e-3, &params, true).unwrap();
    print(&path);
    assert_eq!(path.support, RimSupport::ClampedRim);
    assert!(path.stopped.is_none());
    let last = path.points.last().unwrap();
    assert!((last.pole_displacement + 1e-3).abs() < 1e-12);
    assert!(last.pole_force < 0.0 && last.energy > 0.0 && last.volume_change < 0.0);
    for p in &path.points {
        let s = p.stability.unwrap();
        assert!(s.stable_controlled() && s.stable_free(), "{s:?}");
    }
    // Simpson over the 4 equal steps: U = int F dw
    let f: Vec<f64> = path.points.iter().map(|p| p.pole_force).collect();
    let h = -0.25e-3;
    let simpson = h / 3.0 * (f[0] + 4.0 * f[1] + 2.0 * f[2] + 4.0 * f[3] + f[4]);
    let rel = (simpson - last.energy).abs() / last.energy;
    println!(
        "Simpson int F dw = {simpson:e} J vs U = {:e} J ({rel:.1e})",
        last.energy
    );
    assert!(rel < 1e-3);
}

/// The long push toward and through the base plane (run with --ignored, release).
#[test]
#[ignore]
fn long_pole_push_landscape() {
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let h = shell.params.profile.height;
    let params = DisplacementControlParams::for_span(2.0 * h);
    let path = shell.trace_pole(-2.0 * h, &params, true).unwrap();
    print(&path);
}

/// Diagnostic: lowest restricted eigenvalues (pole held) where the long push stalls.
#[test]
#[ignore]
fn stall_diagnostic() {
    use shell::continuation::trace_displacement_controlled;
    use shell::stability::{participation_ratio, restricted_eigen, scaled_dense_tangent};
    let shell = SingleShell::new(SingleShellParams::default()).unwrap();
    let problem = shell.pole_problem().unwrap();
    let params = DisplacementControlParams::for_span(30e-3);
    let path =
        trace_displacement_controlled(&problem, &problem.reference_state(), 0.0, -30e-3, &params)
            .unwrap();
    let (pt, st) = (path.points.last().unwrap(), path.states.last().unwrap());
    println!("stall at w = {:e}", pt.displacement);
    let a = scaled_dense_tangent(&problem, st, pt.displacement).unwrap();
    let m = 3 * problem.mesh.elements.len() + 1;
    let (vals, modes) = restricted_eigen(&a, m).unwrap();
    for c in 0..6 {
        let v: Vec<f64> = (0..modes.nrows()).map(|i| modes[(i, c)]).collect();
        let imax = (0..v.len())
            .max_by(|&i, &j| v[i].abs().total_cmp(&v[j].abs()))
            .unwrap();
        println!(
            "lambda_{c} = {:e}, PR = {:.3}, max dof eq {imax}",
            vals[c],
            participation_ratio(&v)
        );
    }
    let n = problem.mesh.nodes.len();
    for node in 0..n {
        for k in 0..2 {
            if problem.equation(node, k)
                == Some(
                    (0..modes.nrows())
                        .max_by(|&i, &j| modes[(i, 0)].abs().total_cmp(&modes[(j, 0)].abs()))
                        .unwrap(),
                )
            {
                println!(
                    "mode 0 peaks at node {node} comp {k}, X = {:?}, u = {:?}",
                    problem.mesh.nodes[node], st.displacement[node]
                );
            }
        }
    }
    println!("stopped: {:?}", path.stopped);
}
