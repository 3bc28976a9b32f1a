//! Verification of the dynamics: the radial oscillation of a thick
//! incompressible neo-Hookean sphere released from rest under a step in
//! internal pressure. Incompressibility leaves one degree of freedom, the
//! inner radius `a(t)`, which obeys exactly the ODE of
//! [`shell::reference::ThickSphere::radial_acceleration`] (derived, and
//! checked against its energy integral, in that module). The ODE is
//! integrated by DOP853 (crate `ode`) at tolerance 1e-12; the FE sphere
//! (quarter annulus, pressure control, consistent mass, generalized-alpha)
//! must follow it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ode::{Dop853, FnSystem, Grid, NoEvents, Options};
use shell::dynamics::{Damping, DynamicsParams, Integrator, MassMatrix, Motion};
use shell::mesh::sphere::spherical_shell_quarter;
use shell::reference::ThickSphere;
use shell::{NeoHookean, Problem};

const RATIO: f64 = 1.5;
const RHO: f64 = 1.0;

fn sphere() -> ThickSphere {
    ThickSphere {
        inner: 1.0,
        outer: RATIO,
        shear_modulus: 1.0,
    }
}

/// The step: half the pressure maximum (the motion stays below the peak).
fn step_pressure() -> f64 {
    0.5 * sphere().peak().1
}

/// `a(t)` of the ODE at `times`, from rest at `a = A`.
fn ode_radius(times: &[f64]) -> Vec<f64> {
    let s = sphere();
    let dp = step_pressure();
    let mut sys = FnSystem::new(2, move |_t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = s.radial_acceleration(y[0], y[1], dp, RHO);
    });
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-14)).unwrap();
    let mut grid = Grid::new(times.to_vec(), |_t: f64, y: &[f64]| y[0]);
    let mut y = [1.0, 0.0];
    let t_end = *times.last().unwrap();
    solver
        .integrate(&mut sys, 0.0, &mut y, t_end, &mut NoEvents, &mut grid)
        .unwrap();
    assert_eq!(grid.values().len(), times.len());
    grid.into_values()
}

/// The FE sphere's history `(t, a)` with `a` at the pole of the inner
/// surface, and the largest departure of the equator's inner radius from it
/// (spherical symmetry).
fn fe_radius(n_radial: usize, n_angular: usize, t_end: f64, params: DynamicsParams) -> Fe {
    let mesh = spherical_shell_quarter(1.0, RATIO, n_radial, n_angular).unwrap();
    let on_inner = |set: &str| {
        mesh.node_set(set)
            .iter()
            .copied()
            .find(|n| mesh.node_set("inner").contains(n))
            .unwrap()
    };
    let (pole, equator) = (on_inner("axis"), on_inner("symmetry"));
    let problem = Problem::new(
        mesh,
        NeoHookean::new(1.0),
        &[("axis", 0), ("symmetry", 1)],
        "inner",
    )
    .unwrap()
    .with_pressure_control();
    let mass = MassMatrix::consistent(&problem, RHO).unwrap();
    let mut it = Integrator::new(&problem, mass, Damping::default(), None, params).unwrap();
    let dp = step_pressure();
    let mut m: Motion = it
        .at_rest(&problem, problem.reference_state(), 0.0, dp)
        .unwrap();
    let mut hist = Vec::new();
    let mut asymmetry: f64 = 0.0;
    let mut h = params.dt_initial;
    let mut steps = 0;
    while m.time < t_end * (1.0 - 1e-12) {
        let s = it
            .advance(&problem, &m, h, t_end - m.time, &|_| dp)
            .unwrap();
        h = s.h_next;
        steps += 1;
        m = s.motion;
        let a = 1.0 + m.state.displacement[pole][1];
        let a_eq = 1.0 + m.state.displacement[equator][0];
        asymmetry = asymmetry.max((a - a_eq).abs());
        hist.push((m.time, a));
    }
    Fe {
        hist,
        asymmetry,
        steps,
    }
}

struct Fe {
    hist: Vec<(f64, f64)>,
    asymmetry: f64,
    steps: usize,
}

/// Times and values of the interior maxima of a sampled history, each
/// refined by the parabola through the sample and its neighbours.
fn maxima(hist: &[(f64, f64)]) -> Vec<(f64, f64)> {
    hist.windows(3)
        .filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1)
        .map(|w| {
            let [(x0, y0), (x1, y1), (x2, y2)] = [w[0], w[1], w[2]];
            let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
            let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
            let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
            let c = y1 - a * x1 * x1 - b * x1;
            (-b / (2.0 * a), c - b * b / (4.0 * a))
        })
        .collect()
}

/// The ODE's period and amplitude (`a_max - A`), from a dense sampling.
fn ode_period_amplitude(t_end: f64) -> (f64, f64) {
    let times: Vec<f64> = (1..=60_000).map(|i| t_end * i as f64 / 60_000.0).collect();
    let a = ode_radius(&times);
    let hist: Vec<(f64, f64)> = times.into_iter().zip(a).collect();
    let m = maxima(&hist);
    (m[1].0 - m[0].0, m[0].1 - 1.0)
}

#[test]
fn fe_sphere_follows_the_radial_ode_in_period_and_amplitude() {
    let (period, amplitude) = ode_period_amplitude(30.0);
    let t_end = 2.3 * period;
    // the adaptive defaults of the FE array: rho_inf 0.9, tolerance 1e-5
    let params = DynamicsParams {
        rho_inf: 0.9,
        tolerance: 1e-5,
        dt_initial: 1e-4 * period,
        dt_max: period / 20.0,
        ..DynamicsParams::default()
    };
    let fe = fe_radius(3, 4, t_end, params);
    let m = maxima(&fe.hist);
    assert!(m.len() >= 2, "{} maxima", m.len());
    let fe_period = m[1].0 - m[0].0;
    let fe_amplitude = m[0].1 - 1.0;
    let (dt, da) = (fe_period / period - 1.0, fe_amplitude / amplitude - 1.0);
    eprintln!(
        "ODE: period {period:.6} sqrt(rho/mu) A, amplitude {amplitude:.6} A; FE 3x4: period \
         {fe_period:.6} ({dt:+.2e}), amplitude {fe_amplitude:.6} ({da:+.2e}), {} steps, pole \
         and equator radii differ by at most {:.1e} A",
        fe.steps, fe.asymmetry
    );
    // the issue asks 0.5 %; achieved +6.4e-4 and +5.7e-5
    assert!(dt.abs() < 5e-3 && da.abs() < 5e-3);
    assert!(fe.asymmetry < 1e-3 * amplitude);
}

#[test]
fn the_fe_sphere_error_in_time_falls_at_second_order() {
    // fixed steps T/n over one period; the error is the largest |a_FE -
    // a_ODE| at the step times, against the amplitude, on a mesh fine
    // enough (6 x 8) that the time error dominates
    let (period, amplitude) = ode_period_amplitude(30.0);
    let mut errors = Vec::new();
    for n in [20.0, 40.0, 80.0] {
        let h = period / n;
        let params = DynamicsParams {
            rho_inf: 0.9,
            tolerance: 1e9,
            dt_initial: h,
            dt_max: h,
            ..DynamicsParams::default()
        };
        let fe = fe_radius(6, 8, period, params);
        let times: Vec<f64> = fe.hist.iter().map(|x| x.0).collect();
        let exact = ode_radius(&times);
        let err = fe
            .hist
            .iter()
            .zip(&exact)
            .map(|(x, e)| (x.1 - e).abs())
            .fold(0.0, f64::max)
            / amplitude;
        eprintln!(
            "T/{n}: {} steps, error {err:.3e} of the amplitude",
            fe.steps
        );
        errors.push(err);
    }
    let rates: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    eprintln!("observed orders {rates:.2?}");
    assert!(
        rates.iter().all(|&r| r > 1.8 && r < 2.3),
        "orders {rates:?}"
    );
}
