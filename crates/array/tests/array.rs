//! The FE array on coarse meshes: bad input, the ledger, the limit of
//! infinite tubes, mirror symmetry, touching shells.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use array::{simulate, ArrayParams, ArrayShell, FeArray, Outcome, RunParams, Silent};
use chain::{Direction, Excitation, Outlet};
use shell::dynamics::{Integrator, MassMatrix};
use shell::mesh::shell::ShellMeshParams;
use shell::shells::double::double_names::BOND_CURVE;

/// `base` coarsened to 16 x 2.
fn coarsened(base: ShellMeshParams) -> ShellMeshParams {
    ShellMeshParams {
        n_along: 16,
        n_through: 2,
        ..base
    }
}

/// The double shell of the array on the coarse mesh.
fn coarse_double() -> shell::shells::DoubleShellParams {
    let mut d = shell::shells::DoubleShellParams::default();
    d.mesh = coarsened(d.mesh);
    d
}

fn coarse(n: usize) -> ArrayParams {
    ArrayParams {
        n,
        shell: ArrayShell::Double(coarse_double()),
        ..ArrayParams::default()
    }
}

fn tanh() -> Excitation {
    Excitation::Tanh { f: 43.4, t0: 0.136 }
}

fn run(params: ArrayParams, t_end: f64) -> (FeArray, Outcome) {
    run_with(params, t_end, 0.9, 1e-5)
}

const FIXED_STEP: f64 = 2e-5;

fn fixed(a: &FeArray, t_end: f64, step: f64) -> RunParams {
    let mut r = RunParams::study(a, t_end);
    r.dynamics.rho_inf = 0.9;
    r.dynamics.tolerance = 1e9;
    r.dynamics.dt_initial = step;
    r.dynamics.dt_max = step;
    r
}

/// A run on fixed steps (shortened only where Newton fails).
fn run_fixed(params: ArrayParams, t_end: f64, step: f64) -> (FeArray, Outcome) {
    let a = FeArray::build(params, &Default::default()).unwrap();
    let o = simulate(&a, &fixed(&a, t_end, step), &mut Silent).unwrap();
    (a, o)
}

fn run_with(params: ArrayParams, t_end: f64, rho_inf: f64, tol: f64) -> (FeArray, Outcome) {
    let a = FeArray::build(params, &Default::default()).unwrap();
    let mut r = RunParams::study(&a, t_end);
    r.dynamics.rho_inf = rho_inf;
    r.dynamics.tolerance = tol;
    let o = simulate(&a, &r, &mut Silent).unwrap();
    (a, o)
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let nd = Default::default();
    let msg = |p: ArrayParams| FeArray::build(p, &nd).unwrap_err().to_string();
    assert!(msg(coarse(0)).contains("at least one shell"));
    assert!(msg(ArrayParams {
        density: Some(-1.0),
        ..coarse(2)
    })
    .contains("density"));
    assert!(msg(ArrayParams {
        spacing: Some(0.0),
        ..coarse(2)
    })
    .contains("spacing"));
    assert!(msg(ArrayParams {
        tube_length: f64::NAN,
        ..coarse(2)
    })
    .contains("tube length"));
    let a = FeArray::build(coarse(1), &nd).unwrap();
    let mut r = RunParams::study(&a, 0.01);
    r.dynamics.rho_inf = 1.5;
    assert!(simulate(&a, &r, &mut Silent)
        .unwrap_err()
        .to_string()
        .contains("rho_inf"));
    let mut r = RunParams::study(&a, 0.01);
    r.damping.mass = -1.0;
    assert!(simulate(&a, &r, &mut Silent)
        .unwrap_err()
        .to_string()
        .contains("damping"));
    let mut r = RunParams::study(&a, 0.01);
    r.dynamics.dt_max = 0.0;
    assert!(simulate(&a, &r, &mut Silent)
        .unwrap_err()
        .to_string()
        .contains("dt_max"));
    let r = RunParams::study(&a, -1.0);
    assert!(simulate(&a, &r, &mut Silent)
        .unwrap_err()
        .to_string()
        .contains("t_end"));
}

#[test]
fn the_driven_ledger_balances() {
    // the balance error is the time discretisation's: it falls with the
    // step tolerance (7.5e-4 at 1e-5, 1.7e-4 at 1e-6 on this coarse case)
    let (_, o) = run_with(
        ArrayParams {
            excitation: tanh(),
            ..coarse(2)
        },
        0.2,
        0.9,
        1e-7,
    );
    eprintln!("tanh: {:?}, {} steps", o.energy, o.time_steps);
    assert!(o.stopped.is_none());
    assert!(o.energy.input_j > 0.0);
    assert!(o.energy.balance_error < 1e-4, "{:?}", o.energy);
}

#[test]
fn one_shell_between_endless_tubes_is_the_shell_alone() {
    // one shell, sealed outlet of V0 -> infinity, a 1 kPa step from t = 0:
    // the same motion as the shell alone under the step
    let step = Excitation::Pressure {
        dp: 1e3,
        start: 0.0,
        duration: 1.0,
    };
    let t_end = 0.02;
    let params = ArrayParams {
        excitation: step,
        outlet: Outlet::Sealed,
        tube_length: 1e7,
        ..coarse(1)
    };
    // fixed steps on both sides, so that only the tube differs
    let (a, o) = run_fixed(params.clone(), t_end, FIXED_STEP);
    assert!(o.stopped.is_none());
    // the shell alone: the same double shell, its cavity under the step
    let mut one = shell::shells::DoubleShell::new(coarse_double()).unwrap();
    let (_, down, _) = one.stable_states(&Default::default()).unwrap();
    let p = one.problem.clone().with_pressure_control();
    let down_start = down.clone();
    let mass = MassMatrix::consistent(&p, a.density).unwrap();
    let r = fixed(&a, t_end, FIXED_STEP);
    let mut it = Integrator::new(&p, mass, r.damping, None, r.dynamics).unwrap();
    let mut m = it.at_rest(&p, down_start, 0.0, 1e3).unwrap();
    let mut h = r.dynamics.dt_initial;
    while m.time < t_end * (1.0 - 1e-12) {
        let s = it.advance(&p, &m, h, t_end - m.time, &|_| 1e3).unwrap();
        h = s.h_next;
        m = s.motion;
    }
    // the array's pole coordinate: the area mean of u_z over the exact cap
    // r <= T of the bond surface
    let (nodes, weights) = one
        .problem
        .cap_weights(BOND_CURVE, coarse_double().profile.thickness)
        .unwrap();
    let pole = |s: &shell::State| -> f64 {
        nodes
            .iter()
            .zip(&weights)
            .map(|(&n, &w)| w * s.displacement[n][1])
            .sum()
    };
    let alone = pole(&m.state) - pole(&down);
    let in_array = o.shells[0].final_u_m;
    eprintln!("u alone {alone:.9e}, in the array {in_array:.9e}");
    assert!(
        (alone - in_array).abs() < 1e-6 * a.half_travel,
        "{alone} vs {in_array}"
    );
}

#[test]
fn a_backward_wave_mirrors_a_forward_one() {
    // fixed steps: adaptive runs would take different steps on round-off
    // and differ by the time discretisation's error
    let t_end = 0.2;
    let (af, f) = run_fixed(
        ArrayParams {
            excitation: tanh(),
            ..coarse(2)
        },
        t_end,
        2e-4,
    );
    let (_, b) = run_fixed(
        ArrayParams {
            excitation: tanh(),
            direction: Direction::Backward,
            ..coarse(2)
        },
        t_end,
        2e-4,
    );
    let h2 = 2.0 * af.half_travel;
    for j in 0..2 {
        let (uf, ub) = (f.shells[j].final_u_m, b.shells[1 - j].final_u_m);
        eprintln!(
            "shell {j}: forward {uf:.9e}, backward mirrored {:.9e}",
            h2 - ub
        );
        assert!((uf - (h2 - ub)).abs() < 1e-9 * h2);
        assert!(
            (f.shells[j].max_swept_volume_m3 - b.shells[1 - j].max_swept_volume_m3).abs()
                < 1e-9 * f.shells[j].max_swept_volume_m3.max(1e-9)
        );
    }
    assert_eq!(f.switched, b.switched);
    assert_eq!(f.time_steps, b.time_steps);
    for (a, b) in f.arrival_times_s.iter().zip(b.arrival_times_s.iter().rev()) {
        match (a, b) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "{a} vs {b}"),
            (None, None) => {}
            other => panic!("arrivals differ: {other:?}"),
        }
    }
}

#[test]
fn shells_that_touch_stop_the_run_with_their_names() {
    let (_, o) = run(
        ArrayParams {
            excitation: tanh(),
            spacing: Some(5e-3),
            ..coarse(2)
        },
        0.2,
    );
    let why = o.stopped.expect("stopped");
    assert!(why.contains("shells 1 and 2 touch"), "{why}");
    assert!(o.t_reached < 0.2);
}

#[test]
fn single_shells_sit_in_the_array() {
    // two fabricated single shells (16 x 2), inverted at the start, the
    // first driven back to its natural state: the second follows (the
    // inverted state lies U_r above the natural one, behind a barrier of
    // U_b - U_r), and each sweeps the volume between its two states
    let mut single = shell::SingleShellParams::default();
    single.mesh = coarsened(single.mesh);
    let params = ArrayParams {
        n: 2,
        shell: ArrayShell::Single(single),
        excitation: tanh(),
        ..ArrayParams::default()
    };
    let (a, o) = run(params, 0.3);
    eprintln!(
        "single shells: H_d {:.3} mm, switched {}, arrivals {:?}, final u {:?} mm, swept {:?} \
         ml, balance {:.2e}",
        a.half_travel * 1e3,
        o.switched,
        o.arrival_times_s,
        o.shells
            .iter()
            .map(|s| s.final_u_m * 1e3)
            .collect::<Vec<_>>(),
        o.shells
            .iter()
            .map(|s| s.max_swept_volume_m3 * 1e6)
            .collect::<Vec<_>>(),
        o.energy.balance_error
    );
    assert!(o.stopped.is_none());
    assert_eq!(o.switched, 2);
    assert!(o.arrival_times_s.iter().all(|t| t.is_some()));
    for s in &o.shells {
        assert!((s.final_u_m / (2.0 * a.half_travel) - 1.0).abs() < 0.02);
    }
}

#[test]
fn a_newton_failure_names_the_time_the_shell_and_the_residual() {
    // 25 psi balloons the first shell's flank within a millisecond and
    // the mesh gives out there: the run stops, keeps what it computed, and
    // says when, where and how far out of balance
    let (_, o) = run(
        ArrayParams {
            excitation: Excitation::Pressure {
                dp: 25.0 * 6894.757,
                start: 0.0,
                duration: 0.1,
            },
            ..coarse(2)
        },
        5e-3,
    );
    let why = o.stopped.expect("stopped");
    assert!(why.contains("failed"), "{why}");
    assert!(why.contains("is at shell 1 "), "{why}");
    assert!(why.contains("the largest residual"), "{why}");
    assert!(o.t_reached > 0.0 && o.t_reached < 5e-3, "{}", o.t_reached);
    assert!(o.time_steps > 10);
}
