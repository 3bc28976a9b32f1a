//! Forward and backward waves in an array of symmetric shells are mirror
//! images: `t_j(forward) = t_{N+1-j}(backward)` (spec section 4).
#![allow(clippy::unwrap_used)]

use std::sync::Arc;

use chain::testing::{published, standin_quartic};
use chain::{simulate, Direction, Excitation, Orientation, Outlet};
use landscape::{Interpolation, Landscape, TableData};

fn check(excitation: Excitation, outlet: Outlet, n: usize) {
    check_on(standin_quartic(), excitation, outlet, n, 1e-9);
}

fn check_on(land: Arc<Landscape>, excitation: Excitation, outlet: Outlet, n: usize, tol: f64) {
    let mut runs = Vec::new();
    for direction in [Direction::Forward, Direction::Backward] {
        let mut sc = published(n, land.clone(), direction);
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
                assert!((tf - tb).abs() < tol, "shell {}: {tf} vs {tb}", j + 1);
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

/// A double shell's table with its barrier off the midpoint: the quartic
/// stand-in (k_s = 250 N/m, H = 15 mm) read through a monotone map that
/// puts the barrier at 0.7 H, and a swept volume that is not linear.
fn skewed_table() -> Arc<Landscape> {
    let (ks, h, a) = (250.0, 0.015, 1.1e-3);
    let n = 301;
    let (mut u, mut energy, mut dv) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let x = -0.2 * h + 2.4 * h * i as f64 / (n - 1) as f64;
        // s(x): s(0) = 0, s(2H) = 2H, s(0.7 H) = H, s' > 0
        let t = x / (2.0 * h);
        let s = 2.0 * h * (t + 0.3 * t * (1.0 - t) * (1.0 + 0.5 * t));
        let q = s / h - 2.0;
        u.push(x);
        energy.push(ks / 4.0 * s * s * q * q);
        dv.push(a * (x + 0.1 * x * x / h));
    }
    let data = TableData {
        u,
        energy,
        dv,
        pressure: None,
        mass: None,
        metadata: [("mass_kg".to_string(), "0.03".to_string())].into(),
    };
    Arc::new(Landscape::from_table(data, Interpolation::Spline, "skewed").unwrap())
}

#[test]
fn a_double_shells_table_is_read_from_the_initial_state() {
    let land = skewed_table();
    assert!(
        land.needs_orientation(),
        "barrier at {}",
        land.barrier_position()
    );
    // oriented (the default): the backward wave mirrors the forward one
    check_on(
        land.clone(),
        Excitation::Tanh { f: 43.4, t0: 0.136 },
        Outlet::Vented,
        10,
        1e-7,
    );
    // as tabulated, the backward shells meet the barrier late: the two
    // waves differ
    let mut times = Vec::new();
    for (direction, orientation) in [
        (Direction::Forward, Orientation::InitialState),
        (Direction::Backward, Orientation::AsTabulated),
    ] {
        let mut sc = published(10, land.clone(), direction);
        sc.orientation = orientation;
        sc.solver.t_end = 0.6;
        let r = simulate(&sc).unwrap();
        times.push(r.arrival_times_s.clone());
    }
    let differ = (0..10).any(|j| match (times[0][j], times[1][9 - j]) {
        (Some(a), Some(b)) => (a - b).abs() > 1e-4,
        (a, b) => a.is_some() != b.is_some(),
    });
    assert!(
        differ,
        "as tabulated, the backward wave should not mirror the forward one"
    );
}
