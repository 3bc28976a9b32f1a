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
