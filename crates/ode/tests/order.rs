//! Observed convergence order of the fixed-step method.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ode::problems::HarmonicOscillator;
use ode::{Dop853, FnSystem, OdeSystem, Options};

/// Least-squares slope of log(error) against log(h) (h ∝ 1/n).
fn fitted_order(ns: &[usize], errors: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|&n| -(n as f64).ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let m = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / m, ys.iter().sum::<f64>() / m);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn errors<S: OdeSystem>(
    sys: &mut S,
    y0: &[f64],
    t1: f64,
    ns: &[usize],
    reference: &[f64],
) -> Vec<f64> {
    let mut solver = Dop853::new(y0.len(), Options::default()).unwrap();
    ns.iter()
        .map(|&n| {
            let mut y = y0.to_vec();
            let stats = solver.integrate_fixed(sys, 0.0, &mut y, t1, n).unwrap();
            assert_eq!(stats.rhs_evaluations, 12 * n);
            assert_eq!(stats.accepted_steps, n);
            y.iter()
                .zip(reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

#[test]
fn order_eight_on_linear_problem() {
    let p = HarmonicOscillator::sine(20.0);
    let ns = [16, 32, 64, 128];
    let errs = errors(&mut p.clone(), &p.y0, 20.0, &ns, &p.exact(20.0));
    let order = fitted_order(&ns, &errs);
    assert!(
        (7.5..=8.5).contains(&order),
        "order {order}, errors {errs:?}"
    );
}

#[test]
fn order_eight_on_nonlinear_problem() {
    // Brusselator; reference from 1000 fixed steps (truncation error ~1e-24)
    let mut sys = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = 1.0 + y[0] * y[0] * y[1] - 4.0 * y[0];
        dy[1] = 3.0 * y[0] - y[0] * y[0] * y[1];
    });
    let y0 = [1.5, 3.0];
    let mut reference = y0;
    Dop853::new(2, Options::default())
        .unwrap()
        .integrate_fixed(&mut sys, 0.0, &mut reference, 5.0, 1000)
        .unwrap();
    let ns = [20, 40, 80];
    let errs = errors(&mut sys, &y0, 5.0, &ns, &reference);
    let order = fitted_order(&ns, &errs);
    assert!(
        (7.5..=8.5).contains(&order),
        "order {order}, errors {errs:?}"
    );
}
