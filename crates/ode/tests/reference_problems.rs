//! Accuracy and pinned work counts on published reference problems.
#![allow(clippy::unwrap_used, clippy::expect_used)]
// reference digits are copied verbatim from Hairer's printed output
#![allow(clippy::excessive_precision)]

use ode::problems::{check, Arenstorf, HarmonicOscillator, Pleiades, ReferenceProblem, VanDerPol};
use ode::{Dop853, Grid, NoEvents, NoObserver, Options, Stats};

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn arenstorf_orbit_closes_at_several_tolerances() {
    // (tol, bound on max |y(T) - y0|); the orbit is very sensitive near the close approach
    // to the moon, so the global error is ~1e4 times the tolerance (scipy's DOP853 gives
    // 6.7e-4 and 1.3e-6 for the first two, we 6.7e-4 and 8.6e-7).
    let mut previous = f64::INFINITY;
    for (tol, bound) in [(1e-7, 2e-3), (1e-10, 3e-6), (1e-13, 1e-8)] {
        let report = check(
            &mut Arenstorf::default(),
            Options::with_tolerances(tol, tol),
        )
        .unwrap();
        let err = max_abs_diff(&report.y, &Arenstorf::Y0);
        assert!(err < bound, "tol {tol}: error {err}");
        assert!(err < previous);
        previous = err;
        // the shared checker's normalised error is the same quantity scaled by atol + rtol|y|
        assert!(report.error > 0.0 && report.error < bound / tol);
    }
}

#[test]
fn arenstorf_pinned_counts() {
    // Exact work counts of Hairer's controller (assert_eq!, so that efficiency regressions
    // fail loudly). rhs = 2 (f(t0) + HINIT) + 12 * accepted + 11 * rejected.
    // For comparison, scipy 1.17 `solve_ivp(method="DOP853")` (a different controller and
    // initial-step rule) needs 84 steps / 1406 RHS calls at 1e-7 and 176 steps / 2870 calls at
    // 1e-10.
    let expected = [
        (
            1e-7,
            Stats {
                rhs_evaluations: 1361,
                accepted_steps: 83,
                rejected_steps: 33,
                dense_evaluations: 0,
            },
        ),
        (
            1e-10,
            Stats {
                rhs_evaluations: 2785,
                accepted_steps: 176,
                rejected_steps: 61,
                dense_evaluations: 0,
            },
        ),
    ];
    for (tol, stats) in expected {
        let mut problem = Arenstorf::default();
        let report = check(&mut problem, Options::with_tolerances(tol, tol)).unwrap();
        assert_eq!(report.stats, stats, "tol {tol}");
        assert_eq!(
            problem.calls, stats.rhs_evaluations,
            "every RHS call is counted"
        );
        assert_eq!(
            stats.rhs_evaluations,
            2 + 12 * stats.accepted_steps + 11 * stats.rejected_steps
        );
    }
}

/// Dense output printed by Hairer's driver `dr_dop853.f` at x = 0.1, 0.2, ..., 1.9 (XOUT
/// accumulated by repeated addition of 0.1), from the `russell` project's log
/// `fortran_dop853_van_der_pol.txt`.
const HAIRER_VDP_DENSE: [[f64; 2]; 19] = [
    [1.931611417501184E+00, -7.070951240604973E-01],
    [1.858493744364602E+00, -7.571048730691862E-01],
    [1.779738552663070E+00, -8.207783428730331E-01],
    [1.693630125574239E+00, -9.059325720860119E-01],
    [1.597323684590663E+00, -1.028599021502069E+00],
    [1.485399833444327E+00, -1.229027713191856E+00],
    [1.344513388516560E+00, -1.655964097245392E+00],
    [1.102733648413240E+00, -4.482889108091831E+00],
    [-1.959570969570627E+00, 6.898639929483857E-01],
    [-1.888370653007531E+00, 7.357375003150176E-01],
    [-1.812037940682048E+00, 7.932568811217787E-01],
    [-1.729133704161278E+00, 8.685148673473582E-01],
    [-1.637364675331517E+00, 9.733118754352394E-01],
    [-1.532633806061223E+00, 1.134615914816403E+00],
    [-1.406045188743373E+00, 1.434684142405845E+00],
    [-1.227570508060995E+00, 2.379082947865465E+00],
    [1.986867061114394E+00, -6.739232474182355E-01],
    [1.917429871210668E+00, -7.162099941399320E-01],
    [1.843292936171062E+00, -7.685214701753735E-01],
];

#[test]
fn van_der_pol_reproduces_hairers_driver_output() {
    // dr_dop853.f: eps = 1e-3, y0 = (2, 0), [0, 2], rtol = atol = 1e-9, WORK(7) = h0 = 1e-6.
    let options = Options {
        rtol: 1e-9,
        atol: 1e-9,
        h0: Some(1e-6),
        ..Options::default()
    };
    let mut solver = Dop853::new(2, options).unwrap();
    let mut y = [2.0, 0.0];
    let mut times = Vec::new();
    let mut x = 0.1_f64;
    while x < 2.0 {
        times.push(x);
        x += 0.1;
    }
    let mut grid = Grid::states(times);
    let out = solver
        .integrate(
            &mut VanDerPol::default(),
            0.0,
            &mut y,
            2.0,
            &mut NoEvents,
            &mut grid,
        )
        .unwrap();

    // Hairer: 1469 steps, 1348 accepted, 121 rejected
    assert_eq!(out.stats.accepted_steps, 1348);
    assert_eq!(out.stats.rejected_steps, 121);
    // Hairer's NFCN = 21553 counts 2 start-up calls even when h0 is given (we make 1) and
    // computes the dense output in every accepted step (IOUT = 2); we only in the 19 steps
    // containing an output point.
    assert_eq!(out.stats.dense_evaluations, 19);
    assert_eq!(out.stats.rhs_evaluations, 21553 - 1 - 3 * (1348 - 19));

    for (yi, hi) in y.iter().zip(VanDerPol::HAIRER_DRIVER_Y_END) {
        assert!((yi - hi).abs() <= 1e-15 * hi.abs().max(1.0), "{yi} vs {hi}");
    }
    assert_eq!(grid.values().len(), 19);
    for (v, h) in grid.values().iter().zip(HAIRER_VDP_DENSE) {
        for (vi, hi) in v.iter().zip(h) {
            assert!((vi - hi).abs() <= 2e-15 * hi.abs().max(1.0), "{vi} vs {hi}");
        }
    }
}

#[test]
fn pleiades_against_published_reference() {
    let mut previous = f64::INFINITY;
    for (tol, bound) in [(1e-6, 2e-3), (1e-10, 2e-7), (1e-13, 1e-10)] {
        let report = check(&mut Pleiades, Options::with_tolerances(tol, tol)).unwrap();
        let err = max_abs_diff(&report.y, &Pleiades::REFERENCE);
        assert!(err < bound, "tol {tol}: error {err}");
        assert!(err < previous);
        previous = err;
        assert!(report.error < 1e3, "normalised error {}", report.error);
    }
}

#[test]
fn harmonic_oscillator_exact_solution() {
    for tol in [1e-6, 1e-9, 1e-12] {
        let mut p = HarmonicOscillator::sine(30.0);
        let report = check(&mut p, Options::with_tolerances(tol, tol)).unwrap();
        assert!(
            report.error < 100.0,
            "tol {tol}: normalised error {}",
            report.error
        );
        assert_eq!(report.y.len(), p.reference().len());
    }
}

#[test]
fn arenstorf_backward_in_time() {
    // integrating back over one period from (T, y0) returns to y0 as well
    let mut solver = Dop853::new(4, Options::with_tolerances(1e-10, 1e-10)).unwrap();
    let mut y = Arenstorf::Y0;
    let out = solver
        .integrate(
            &mut Arenstorf::default(),
            Arenstorf::PERIOD,
            &mut y,
            0.0,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap();
    assert_eq!(out.t, 0.0);
    assert!(max_abs_diff(&y, &Arenstorf::Y0) < 3e-6);
}
