//! Dynamics of one FE shell: small oscillations against the lowest mode of
//! (K, M), single and double; energy conservation of the undamped
//! trapezoidal rule (double shell, 100 periods); the quasi-static limit of
//! a slow volume ramp.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::dynamics::{lowest_mode, Damping, DynamicsParams, Integrator, MassMatrix, Motion};
use shell::mesh::shell::ShellMeshParams;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::{Problem, SingleShell, SingleShellParams, State};

const DENSITY: f64 = 1100.0;

fn coarse_shell() -> Problem<shell::NeoHookean> {
    let params = SingleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            ..ShellMeshParams::default()
        },
        ..SingleShellParams::default()
    };
    SingleShell::new(params)
        .unwrap()
        .problem
        .with_pressure_control()
}

/// The array's double shell on a 16 x 2 mesh per half, under pressure
/// control at zero cavity pressure (free), and its up state.
fn coarse_double_shell() -> (Problem<shell::NeoHookean>, State) {
    let mut params = DoubleShellParams::default();
    params.mesh.n_along = 16;
    params.mesh.n_through = 2;
    let mut shell = DoubleShell::new(params).unwrap();
    let (up, _, _) = shell.stable_states(&Default::default()).unwrap();
    (shell.problem.clone().with_pressure_control(), up)
}

/// Free dof with the largest mode amplitude.
fn largest(v: &[f64]) -> usize {
    (0..v.len())
        .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
        .unwrap()
}

/// Integrates free motion from `start` (at rest) for `t_end`, returning the
/// history of (t, dof value, total energy).
fn free_motion(
    problem: &Problem<shell::NeoHookean>,
    start: State,
    dof: usize,
    t_end: f64,
    params: DynamicsParams,
) -> (Vec<(f64, f64, f64)>, usize, usize) {
    let mass = MassMatrix::consistent(problem, DENSITY).unwrap();
    let mut it = Integrator::new(problem, mass, Damping::default(), None, params).unwrap();
    let mut m: Motion = it.at_rest(problem, start, 0.0, 0.0).unwrap();
    let e0 = problem.evaluate(&m.state, 0.0, false).unwrap().energy;
    let mut hist = vec![(0.0, problem.free_displacement_vector(&m.state)[dof], e0)];
    let mut h = params.dt_initial;
    let (mut steps, mut rejected) = (0, 0);
    while m.time < t_end * (1.0 - 1e-12) {
        let s = it
            .advance(problem, &m, h, t_end - m.time, &|_| 0.0)
            .unwrap_or_else(|e| panic!("at t = {} after {steps} steps: {e}", m.time));
        h = s.h_next;
        steps += 1;
        rejected += s.rejected;
        m = s.motion;
        let e = s.evaluation.energy + it.kinetic_energy(&m);
        hist.push((m.time, problem.free_displacement_vector(&m.state)[dof], e));
    }
    (hist, steps, rejected)
}

/// Times of the upward zero crossings of `x - mean`, interpolated.
fn crossings(hist: &[(f64, f64, f64)], mean: f64) -> Vec<f64> {
    hist.windows(2)
        .filter(|w| w[0].1 < mean && w[1].1 >= mean)
        .map(|w| w[0].0 + (mean - w[0].1) * (w[1].0 - w[0].0) / (w[1].1 - w[0].1))
        .collect()
}

/// Period of free motion released along the lowest mode about `rest`
/// (amplitude 1 um), relative to `2 pi / omega`, minus one.
fn small_oscillation_error(p: &Problem<shell::NeoHookean>, rest: State) -> f64 {
    let mass = MassMatrix::consistent(p, DENSITY).unwrap();
    let mode = lowest_mode(p, &rest, 0.0, &mass).unwrap();
    let omega = mode.omega();
    let dof = largest(&mode.shape[..mass.size()]);
    let amp = 1e-6 / mode.shape[dof].abs();
    let start = p.update(&rest, &mode.shape, amp);
    let period = 2.0 * std::f64::consts::PI / omega;
    let params = DynamicsParams {
        rho_inf: 0.9,
        tolerance: 1e-8,
        dt_initial: 1e-3 * period,
        dt_max: period / 20.0,
        ..DynamicsParams::default()
    };
    let mean = p.free_displacement_vector(&rest)[dof];
    let (hist, steps, rejected) = free_motion(p, start, dof, 3.2 * period, params);
    let c = crossings(&hist, mean);
    let measured = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    eprintln!(
        "omega {omega:.4} rad/s, period {period:.6e} s, measured {measured:.6e} s ({:+.3e}), \
         {steps} steps, {rejected} rejected",
        measured / period - 1.0
    );
    measured / period - 1.0
}

#[test]
fn small_oscillations_ring_at_the_lowest_eigenfrequency() {
    let p = coarse_shell();
    let rest = p.reference_state();
    // measured +2.2e-3 (the rho_inf = 0.9 phase error at T/20)
    assert!(small_oscillation_error(&p, rest).abs() < 5e-3);
}

#[test]
fn the_double_shell_rings_at_its_lowest_eigenfrequency_about_its_stable_state() {
    let (p, up) = coarse_double_shell();
    let err = small_oscillation_error(&p, up);
    assert!(err.abs() < 5e-3, "period error {err:e}");
}

/// Largest `|E - E0|` over the history, and over its first tenth, in units
/// of the oscillation's energy `E0 - e_rest`.
fn drift(hist: &[(f64, f64, f64)], e_rest: f64) -> (f64, f64) {
    let e0 = hist[0].2;
    let d = |h: &[(f64, f64, f64)]| {
        h.iter().map(|x| (x.2 - e0).abs()).fold(0.0, f64::max) / (e0 - e_rest)
    };
    (d(hist), d(&hist[..hist.len() / 10]))
}

#[test]
#[ignore = "release, 100 s: 16 000 time steps of a double shell"]
fn undamped_trapezoidal_motion_conserves_energy_to_second_order() {
    // the double shell released from rest in its static state under a
    // small cavity pressure (50 Pa: 42 um at the largest dof of the lowest
    // mode; 15 Pa: 13 um), undamped, rho_inf = 1, no drive, fixed steps,
    // 100 periods. The trapezoidal rule conserves the energy of a linear
    // system exactly; on this nonlinear one its error falls at second order
    // with the step and, relative to the oscillation's energy, in
    // proportion to the amplitude (the linear limit conserves). Measured:
    // 42 um: 1.37e-4 at T/40 (6.7e-5 after 10 periods), 2.67e-5 at T/80
    // (order 2.36); 13 um: 4.4e-5 at T/40 (power 0.94).
    //
    // The start must satisfy the incompressibility constraints: released
    // from the up state displaced along the mode shape (off the constraint
    // manifold at second order), the first step's projection excites an
    // undamped constraint noise at rho_inf = 1 whose energy error per step
    // does not fall with the step (measured: 8.4e-4 at T/40, 1.7e-3 at
    // T/80 for 20 um; at 0.3 mm the energy blows up after 35 periods and
    // Newton fails). The FE array always starts from static states.
    let (p, up) = coarse_double_shell();
    let mass = MassMatrix::consistent(&p, DENSITY).unwrap();
    let mode = lowest_mode(&p, &up, 0.0, &mass).unwrap();
    let dof = largest(&mode.shape[..mass.size()]);
    let e_rest = p.evaluate(&up, 0.0, false).unwrap().energy;
    let period = 2.0 * std::f64::consts::PI / mode.omega();
    let run = |load: f64, steps_per_period: f64| {
        // the static state under a cavity pressure `load`, released: it
        // satisfies the incompressibility constraints exactly
        let (start, _, _) = shell::solver::newton(&p, &up, load, &Default::default()).unwrap();
        let amplitude =
            (p.free_displacement_vector(&start)[dof] - p.free_displacement_vector(&up)[dof]).abs();
        // fixed steps: with rho_inf = 1 the constraint noise of the mixed
        // element is undamped and an error control would chase it (adaptive
        // runs use rho_inf < 1)
        let h = period / steps_per_period;
        let params = DynamicsParams {
            rho_inf: 1.0,
            tolerance: 1e9,
            dt_initial: h,
            dt_max: h,
            newton: shell::solver::NewtonParams {
                max_iterations: 12,
                ..Default::default()
            },
            ..DynamicsParams::default()
        };
        let (hist, steps, rejected) = free_motion(&p, start, dof, 100.0 * period, params);
        let (all, first) = drift(&hist, e_rest);
        eprintln!(
            "{:.0} um, T/{steps_per_period}: oscillation energy {:.6e} J, drift {all:.3e} of it \
             (first tenth {first:.3e}), {steps} steps, {rejected} rejected",
            amplitude * 1e6,
            hist[0].2 - e_rest
        );
        assert_eq!(rejected, 0);
        all
    };
    let loads = [50.0, 15.0];
    let coarse = run(loads[0], 40.0);
    let fine = run(loads[0], 80.0);
    let small = run(loads[1], 40.0);
    let order = (coarse / fine).log2();
    let power = (coarse / small).ln() / (loads[0] / loads[1]).ln();
    eprintln!("energy error: order {order:.2} in the step, power {power:.2} of the amplitude");
    assert!(order > 1.8, "energy error falls at order {order:.2}");
    assert!(
        (0.6..1.4).contains(&power),
        "energy error grows as amplitude^{power:.2}"
    );
    assert!(fine < 5e-5, "drift {fine:e}");
}

#[test]
fn a_slow_volume_ramp_follows_the_quasi_static_path() {
    // the coarse single shell under volume control, its cavity volume
    // drawn from 0 over 10 s to the last volume of its quasi-static path
    // before the snap, undamped: the pressure follows the quasi-static path
    // up to 97 % of that volume.
    // That path is traced by Newton in steps of 0.1 ml, each from the
    // last; under volume control it ends where the volume folds (the
    // snap: the next step finds no neighbouring state)
    let shell = SingleShell::new(SingleShellParams {
        mesh: ShellMeshParams {
            n_along: 16,
            n_through: 2,
            ..ShellMeshParams::default()
        },
        ..SingleShellParams::default()
    })
    .unwrap();
    let p = shell.problem.clone().with_volume_control();
    let mut path = vec![(0.0, 0.0)];
    let mut state = p.reference_state();
    // the volume control's target is the cavity volume itself
    let v0 = p.cavity_volume(&state);
    for k in 1..=400 {
        let dv = -0.1e-6 * k as f64;
        match shell::solver::newton(&p, &state, v0 + dv, &Default::default()) {
            Ok((s, _, _)) => {
                path.push((dv, s.cavity_pressure));
                state = s;
            }
            Err(_) => break,
        }
    }
    let &(v_snap, _) = path.last().unwrap();
    let suction = path.iter().map(|x| x.1).fold(0.0, f64::min);
    assert!(
        path.len() > 20 && path.len() < 400,
        "{} path points",
        path.len()
    );
    let (v_end, t_end) = (v_snap, 10.0);
    let mass = MassMatrix::consistent(&p, DENSITY).unwrap();
    let params = DynamicsParams {
        rho_inf: 0.9,
        tolerance: 1e-5,
        dt_initial: 1e-4,
        dt_max: 0.05,
        ..DynamicsParams::default()
    };
    let mut it = Integrator::new(&p, mass, Damping::default(), None, params).unwrap();
    // a ramp whose rate rises smoothly from zero, `x - sin(2 pi x)/(2 pi)`
    // of `x = t / t_end`: a rate that jumps at t = 0 would demand a jump of
    // the velocity, an impulse that rings in the pressure multiplier
    let ramp = |t: f64| {
        let x = t / t_end;
        v0 + v_end * (x - (2.0 * std::f64::consts::PI * x).sin() / (2.0 * std::f64::consts::PI))
    };
    let mut m = it.at_rest(&p, p.reference_state(), 0.0, v0).unwrap();
    let mut h = params.dt_initial;
    let (mut worst, mut steps, mut compared): (f64, usize, usize) = (0.0, 0, 0);
    while m.time < t_end * (1.0 - 1e-12) {
        let s = it.advance(&p, &m, h, t_end - m.time, &ramp).unwrap();
        h = s.h_next;
        steps += 1;
        m = s.motion;
        let dv = ramp(m.time) - v0;
        if dv < 0.97 * v_snap {
            // the last 3 %: near the fold the path's stiffness vanishes
            // and the slow ramp is no longer slow against the motion
            continue;
        }
        // the quasi-static pressure at dv, linear between path points
        let Some(w) = path.windows(2).find(|w| w[1].0 <= dv && dv <= w[0].0) else {
            continue;
        };
        let x = (dv - w[0].0) / (w[1].0 - w[0].0);
        let quasi = w[0].1 + x * (w[1].1 - w[0].1);
        worst = worst.max((m.state.cavity_pressure - quasi).abs());
        compared += 1;
    }
    eprintln!(
        "quasi-static path to the snap at {:.2} ml, largest suction {suction:.2} Pa; ramp over \
         {t_end} s in {steps} steps: largest difference from the path {worst:.3e} Pa ({:.2e} \
         of the largest suction) over {compared} steps",
        v_snap * 1e6,
        worst / suction.abs()
    );
    assert!(compared > 20);
    // measured 0.12 Pa, 1.3e-4 of the largest suction
    assert!(worst < 1e-3 * suction.abs());
}
