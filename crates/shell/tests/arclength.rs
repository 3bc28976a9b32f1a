//! Pseudo-arc-length continuation of the fabricated shell (coarse 16 x 2
//! mesh) under deflation: it passes the volume limit point where volume
//! control stops (the snap of the experiments), follows the unstable
//! branch beyond it, the controlled inertia changes there, and the work
//! identity `dU = p d(dV)` holds along the whole trace.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::continuation::arclength::{trace_arc_length, ArcLengthParams};
use shell::continuation::{trace_volume_legs, SnapPathParams};
use shell::mesh::shell::ShellMeshParams;
use shell::{SingleShell, SingleShellParams};

#[test]
fn arc_length_passes_the_volume_limit_point() {
    let shell = SingleShell::new(SingleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            ..ShellMeshParams::default()
        },
        ..SingleShellParams::default()
    })
    .unwrap();
    let p = &shell.problem;
    let start = p.reference_state();
    let v0 = p.cavity_volume(&start);
    // volume control: where it stops
    let mut sp = SnapPathParams::for_scales(v0, 0.015);
    sp.land_snaps = false;
    let monitor = |s: &shell::State| shell.pole_displacement(s);
    let vc = trace_volume_legs(p, &start, &[-2.0 * v0], &sp, monitor).unwrap();
    let lim = vc.limit_point.unwrap();
    let dv_limit = vc.points[lim].volume_change;
    // arc length: through it
    let mut ap = ArcLengthParams::for_volume(v0);
    ap.max_steps = 200;
    let path = trace_arc_length(p, &start, -1.0, -2.0 * v0, 0.5 * v0, &ap).unwrap();
    let dv_min = path
        .points
        .iter()
        .map(|q| q.volume_change)
        .fold(f64::INFINITY, f64::min);
    let i_min = path
        .points
        .iter()
        .position(|q| q.volume_change == dv_min)
        .unwrap();
    println!(
        "volume control stops at {:.4} ml; arc length turns at {:.4} ml (point {i_min} of {}), \
         index changes at {:?}, stopped {:?}",
        dv_limit * 1e6,
        dv_min * 1e6,
        path.points.len(),
        path.index_changes,
        path.stopped
    );
    // it turned: points after the minimum have larger volumes
    assert!(i_min + 5 < path.points.len(), "no trace beyond the fold");
    assert!(path.points[path.points.len() - 1].volume_change > dv_min + 0.02 * v0);
    // the fold is where volume control stopped (within its minimum step and
    // the arc-length step)
    assert!(
        (dv_min - dv_limit).abs() < 0.01 * v0,
        "{dv_min:e} vs {dv_limit:e}"
    );
    // stable before, unstable after: the controlled index changes near the fold
    let before = path.points[1].controlled_index.unwrap();
    let after = path.points[i_min + 3].controlled_index.unwrap();
    assert_eq!(before, 0);
    assert!(after >= 1, "controlled index after the fold {after}");
    assert!(path.index_changes.iter().any(|&i| i.abs_diff(i_min) <= 3));
    // work identity along the whole trace
    let mut work = 0.0;
    let mut worst = 0.0_f64;
    let mut u_max = 0.0_f64;
    for w in path.points.windows(2) {
        work += 0.5 * (w[0].pressure + w[1].pressure) * (w[1].volume_change - w[0].volume_change);
        worst = worst.max((work - w[1].energy).abs());
        u_max = u_max.max(w[1].energy);
    }
    println!("work identity: worst {worst:e} J of U_max {u_max:e} J");
    assert!(worst < 5e-3 * u_max);
}
