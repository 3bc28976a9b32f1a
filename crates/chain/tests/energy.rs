//! Energy budget of the array model (spec section 4).
#![allow(clippy::unwrap_used)]

use chain::testing::{published, standin_quartic};
use chain::{simulate, Coupling, Direction, Excitation, InitialState, Outlet};

/// Work coupling, beta = 0, no drive: E = kinetic + shell + gas is
/// conserved to the integrator tolerance over more than 10^4 steps.
#[test]
fn work_coupling_conserves_energy_over_many_steps() {
    let n = 12;
    let mut sc = published(n, standin_quartic(), Direction::Forward);
    sc.coupling = Coupling::Work;
    sc.outlet = Outlet::Sealed;
    sc.excitation = Excitation::None;
    for s in &mut sc.shells {
        s.damping = 0.0;
    }
    // kick two shells hard enough to switch and bounce around the array
    let mut v = vec![0.0; n];
    v[3] = 1.5;
    v[8] = -0.7;
    sc.initial = Some(InitialState { u: vec![0.0; n], v });
    sc.solver.t_end = 8.0;
    sc.solver.rtol = 1e-10;
    sc.solver.atol = 1e-13;
    let r = simulate(&sc).unwrap();
    assert!(
        r.stats.accepted_steps >= 10_000,
        "{} steps",
        r.stats.accepted_steps
    );
    let e = r.energy;
    assert_eq!(e.dissipated_j, 0.0);
    assert_eq!(e.input_j, 0.0);
    assert_eq!(e.nonconservative_j, 0.0);
    let e0 = 0.5 * 0.03 * (1.5f64.powi(2) + 0.7f64.powi(2));
    let drift = r
        .energy_history
        .iter()
        .map(|h| (h.total_j - e0).abs() / e0)
        .fold(0.0, f64::max);
    println!(
        "{} steps, relative energy drift {drift:e}",
        r.stats.accepted_steps
    );
    assert!(drift < 2e-8, "relative energy drift {drift:e}");
    assert!(e.balance_error < 2e-8, "{}", e.balance_error);
    // the kick actually did something: energy moved into the gas and shells
    assert!(r.energy_history.iter().any(|h| h.gas_j > 1e-3 * e0));
}

/// With damping, a drive and the (non-conservative) paper coupling, the
/// budget `E(t) - E(0) + D - W - N` still closes.
#[test]
fn budget_closes_with_damping_drive_and_paper_coupling() {
    for coupling in [Coupling::Paper, Coupling::Work] {
        for direction in [Direction::Forward, Direction::Backward] {
            let mut sc = published(10, standin_quartic(), direction);
            sc.coupling = coupling;
            sc.solver.t_end = 0.6;
            let r = simulate(&sc).unwrap();
            let e = r.energy;
            assert!(e.input_j > 0.0, "{coupling:?}: input {}", e.input_j);
            assert!(e.dissipated_j > 0.0);
            assert!(
                e.balance_error < 1e-7,
                "{coupling:?} {direction:?}: {}",
                e.balance_error
            );
            match coupling {
                Coupling::Work => assert_eq!(e.nonconservative_j, 0.0),
                Coupling::Paper => assert!(e.nonconservative_j.abs() > 1e-3 * e.input_j),
            }
        }
    }
}

/// Pressure pulses: the drive is the inlet tube's pressure times the swept
/// volume; restarts at the pulse edges keep the budget closed.
#[test]
fn budget_closes_for_pressure_pulses() {
    for direction in [Direction::Forward, Direction::Backward] {
        let mut sc = published(10, standin_quartic(), direction);
        sc.excitation = Excitation::Pressure {
            dp: 68_947.57,
            start: 0.01,
            duration: 0.1,
        };
        sc.solver.t_end = 0.5;
        let r = simulate(&sc).unwrap();
        assert!(r.energy.input_j > 0.0);
        assert!(r.energy.balance_error < 1e-7, "{}", r.energy.balance_error);
    }
}
