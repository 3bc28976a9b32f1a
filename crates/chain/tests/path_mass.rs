//! The path-consistent mass (issue 20): `M u'' + M' u'^2 / 2 + beta u' +
//! U'(u) = F` with `M(u)` from the table's `M_kg` column.
#![allow(clippy::unwrap_used)]

use chain::testing::published;
use chain::{simulate, Coupling, Direction, Excitation, InitialState, MassModel, Outlet};
use landscape::{Interpolation, Landscape, TableData};
use ode::{Dop853, FnSystem, Grid, NoEvents, Options};
use std::sync::Arc;

const KS: f64 = 250.0;
const H: f64 = 0.015;
const M0: f64 = 0.03;
/// `q(u) = u + ALPHA u^2`: monotone over the table (`2 ALPHA |u| < 0.3`).
const ALPHA: f64 = 4.0;

fn q(u: f64) -> f64 {
    u + ALPHA * u * u
}

/// A table whose energy is the quartic in `q(u)` and whose mass is
/// `M0 q'(u)^2`, so that in `q` the shell is the constant-mass quartic
/// oscillator; `a` is the swept volume's slope (0: no coupling).
fn coordinate_table(a: f64) -> Arc<Landscape> {
    let n = 801;
    let (lo, hi) = (-0.03, 0.03);
    let u: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    let energy = u
        .iter()
        .map(|&x| {
            let y = q(x);
            KS / (4.0 * H * H) * (y * y - H * H).powi(2)
        })
        .collect();
    let mass = u
        .iter()
        .map(|&x| M0 * (1.0 + 2.0 * ALPHA * x).powi(2))
        .collect();
    let data = TableData {
        dv: u.iter().map(|&x| a * x).collect(),
        u,
        energy,
        pressure: None,
        mass: Some(mass),
        metadata: [("mass_kg".to_string(), M0.to_string())].into(),
    };
    Arc::new(Landscape::from_table(data, Interpolation::Spline, "coordinate change").unwrap())
}

/// A single decoupled shell (no swept volume) released from rest: with the
/// path mass its `u(t)` is the constant-mass quartic oscillator's `q(t)`
/// mapped back through `q(u)`, integrated separately by DOP853.
#[test]
fn the_path_mass_is_a_change_of_coordinates() {
    let land = coordinate_table(0.0);
    let mut sc = published(1, land, Direction::Forward);
    sc.excitation = Excitation::None;
    sc.coupling = Coupling::Work;
    sc.outlet = Outlet::Sealed;
    sc.mass_model = MassModel::Path;
    sc.shells[0].damping = 0.0;
    // from rest at u = -27.5 mm (q = -24.5 mm, above the barrier's energy):
    // an orbit through both wells
    let u_start = -0.0275;
    sc.initial = Some(InitialState {
        u: vec![u_start],
        v: vec![0.0],
    });
    sc.solver.t_end = 0.3;
    sc.solver.rtol = 1e-11;
    sc.solver.atol = 1e-14;
    sc.solver.dt_out = Some(1e-3);
    let r = simulate(&sc).unwrap();
    let series = r.series.as_ref().unwrap();
    // the reference in q: M0 q'' = -dU/dq
    let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -KS / (H * H) * y[0] * (y[0] * y[0] - H * H) / M0;
    });
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-15)).unwrap();
    let mut grid = Grid::new(series.t.clone(), |_t: f64, y: &[f64]| y[0]);
    let mut y = [q(u_start), 0.0];
    solver
        .integrate(
            &mut sys,
            0.0,
            &mut y,
            *series.t.last().unwrap(),
            &mut NoEvents,
            &mut grid,
        )
        .unwrap();
    let q_ref = grid.into_values();
    let mut worst = 0.0_f64;
    for (u, qr) in series.u[0].iter().zip(&q_ref) {
        worst = worst.max((q(*u) - qr).abs());
    }
    eprintln!(
        "largest |q(u(t)) - q_ref(t)| = {worst:e} m over {} samples",
        q_ref.len()
    );
    assert!(worst < 1e-6 * H, "{worst:e}");
    // and the orbit crossed the barrier, M varying by a factor of 2
    assert!(series.u[0].iter().any(|&u| u > 0.015));
}

/// Coupled shells with the path mass, work coupling, no damping, no drive:
/// `E = sum M(u) v^2 / 2 + U + gas` is conserved. The mass is a monotone
/// cubic, whose `M'` is only continuous: the right-hand side's derivative
/// jumps at the nodes and DOP853's error there is larger than on smooth
/// problems (drift 7e-8 at rtol 1e-10, 1.5e-8 at 1e-12): the drift is
/// the integrator's, falling with its tolerance.
#[test]
fn the_path_mass_conserves_energy_in_the_array() {
    let n = 8;
    let land = coordinate_table(1.1e-3);
    let u0 = land.stable_states().0;
    let mut sc = published(n, land, Direction::Forward);
    sc.excitation = Excitation::None;
    sc.coupling = Coupling::Work;
    sc.outlet = Outlet::Sealed;
    sc.mass_model = MassModel::Path;
    for s in &mut sc.shells {
        s.damping = 0.0;
    }
    let mut v = vec![0.0; n];
    v[2] = 1.5;
    v[6] = -0.7;
    sc.initial = Some(InitialState { u: vec![u0; n], v });
    sc.solver.t_end = 2.0;
    sc.solver.rtol = 1e-12;
    sc.solver.atol = 1e-15;
    let r = simulate(&sc).unwrap();
    let e = r.energy;
    let e0 = r.energy_history[0].total_j;
    let drift = r
        .energy_history
        .iter()
        .map(|h| (h.total_j - e0).abs() / e0.abs())
        .fold(0.0, f64::max);
    eprintln!("{} steps, drift {drift:e}", r.stats.accepted_steps);
    assert!(drift < 2e-8, "relative energy drift {drift:e}");
    assert!(e.balance_error < 2e-8, "{}", e.balance_error);
    assert_eq!(r.mass_model, MassModel::Path);
}

/// A path mass asked of a landscape without one is refused by name.
#[test]
fn the_path_mass_needs_a_mass_column() {
    let mut sc = published(3, chain::testing::standin_quartic(), Direction::Forward);
    sc.mass_model = MassModel::Path;
    let e = simulate(&sc).unwrap_err().to_string();
    assert!(e.contains("M_kg"), "{e}");
}
