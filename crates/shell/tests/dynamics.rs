//! Dynamics of one FE shell: small oscillations against the lowest mode of
//! (K, M), and energy conservation of the undamped trapezoidal rule.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::dynamics::{lowest_mode, Damping, DynamicsParams, Integrator, MassMatrix, Motion};
use shell::mesh::shell::ShellMeshParams;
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
            .unwrap();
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

#[test]
fn small_oscillations_ring_at_the_lowest_eigenfrequency() {
    let p = coarse_shell();
    let mass = MassMatrix::consistent(&p, DENSITY).unwrap();
    let rest = p.reference_state();
    let mode = lowest_mode(&p, &rest, 0.0, &mass).unwrap();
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
    let (hist, steps, rejected) = free_motion(&p, start, dof, 3.2 * period, params);
    let c = crossings(&hist, 0.0);
    let measured = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    eprintln!(
        "omega {omega:.4} rad/s, period {period:.6e} s, measured {measured:.6e} s ({:+.3e}), \
         {steps} steps, {rejected} rejected",
        measured / period - 1.0
    );
    assert!((measured / period - 1.0).abs() < 5e-3);
}

/// Largest `|E - E0| / E0` over the history, and over its first tenth.
fn drift(hist: &[(f64, f64, f64)]) -> (f64, f64) {
    let e0 = hist[0].2;
    let d = |h: &[(f64, f64, f64)]| h.iter().map(|x| (x.2 - e0).abs()).fold(0.0, f64::max) / e0;
    (d(hist), d(&hist[..hist.len() / 10]))
}

#[test]
#[ignore = "release, 25 s: 6000 time steps"]
fn undamped_trapezoidal_motion_conserves_energy() {
    // a shell released from its static state under 30 Pa, undamped,
    // rho_inf = 1, fixed steps, 50 periods of its lowest mode: the energy
    // error of the trapezoidal rule on a nonlinear system stays bounded
    // (no growth from the first tenth to the end) and falls at second
    // order with the step
    let p = coarse_shell();
    let mass = MassMatrix::consistent(&p, DENSITY).unwrap();
    let rest = p.reference_state();
    let mode = lowest_mode(&p, &rest, 0.0, &mass).unwrap();
    let dof = largest(&mode.shape[..mass.size()]);
    let (start, _, _) = shell::solver::newton(&p, &rest, 30.0, &Default::default()).unwrap();
    let period = 2.0 * std::f64::consts::PI / mode.omega();
    let mut drifts = Vec::new();
    for steps_per_period in [40.0, 80.0] {
        // fixed steps: with rho_inf = 1 the constraint noise of the mixed
        // element is undamped and an error control would chase it (adaptive
        // runs use rho_inf < 1)
        let h = period / steps_per_period;
        let params = DynamicsParams {
            rho_inf: 1.0,
            tolerance: 1e9,
            dt_initial: h,
            dt_max: h,
            ..DynamicsParams::default()
        };
        let (hist, steps, rejected) = free_motion(&p, start.clone(), dof, 50.0 * period, params);
        let (all, first) = drift(&hist);
        eprintln!(
            "T/{steps_per_period}: E0 {:.6e} J, drift {all:.3e} (first tenth {first:.3e}), {steps} \
             steps, {rejected} rejected",
            hist[0].2
        );
        assert!(
            all < 1.5 * first,
            "the energy error grows: {all:e} after {first:e}"
        );
        drifts.push(all);
    }
    let order = (drifts[0] / drifts[1]).log2();
    eprintln!("energy error order {order:.2}");
    assert!(order > 1.7, "energy error falls at order {order:.2}");
}
