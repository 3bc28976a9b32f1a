//! Forward and backward waves in an array of symmetric shells are mirror
//! images: `t_j(forward) = t_{N+1-j}(backward)` (spec section 4).
#![allow(clippy::unwrap_used)]

use chain::testing::{published, standin_quartic};
use chain::{simulate, Direction, Excitation, Outlet};

fn check(excitation: Excitation, outlet: Outlet, n: usize) {
    let mut runs = Vec::new();
    for direction in [Direction::Forward, Direction::Backward] {
        let mut sc = published(n, standin_quartic(), direction);
        sc.excitation = excitation;
        sc.outlet = outlet;
        sc.solver.t_end = 0.6;
        sc.solver.rtol = 1e-11;
        sc.solver.atol = 1e-14;
        runs.push(simulate(&sc).unwrap());
    }
    let (f, b) = (&runs[0], &runs[1]);
    assert_eq!(f.switched, b.switched);
    let mut compared = 0;
    for j in 0..n {
        match (f.arrival_times_s[j], b.arrival_times_s[n - 1 - j]) {
            (Some(tf), Some(tb)) => {
                assert!((tf - tb).abs() < 1e-9, "shell {}: {tf} vs {tb}", j + 1);
                compared += 1;
            }
            (None, None) => {}
            other => panic!("shell {}: {other:?}", j + 1),
        }
    }
    assert!(
        compared >= 3,
        "the wave must travel for the test to mean something"
    );
}

#[test]
fn tanh_waves_are_mirror_images() {
    check(Excitation::Tanh { f: 43.4, t0: 0.136 }, Outlet::Vented, 10);
    check(Excitation::Tanh { f: 43.4, t0: 0.136 }, Outlet::Sealed, 10);
}

#[test]
fn pressure_waves_are_mirror_images() {
    check(
        Excitation::Pressure {
            dp: 68_947.57,
            start: 0.0,
            duration: 0.1,
        },
        Outlet::Vented,
        10,
    );
}
