//! Dense output: accuracy, consistency with the step ends, laziness.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ode::problems::{Arenstorf, HarmonicOscillator};
use ode::{Control, Dop853, Grid, NoEvents, NoObserver, Observer, Options, StepView};

/// Compares the dense output at interior points of every step with the exact solution.
struct DenseChecker {
    problem: HarmonicOscillator,
    options: Options,
    interior: f64,
    endpoints: f64,
    buf: Vec<f64>,
}

impl DenseChecker {
    fn scaled(&self, y: &[f64], exact: &[f64; 2]) -> f64 {
        y.iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs() / (self.options.atol + self.options.rtol * b.abs()))
            .fold(0.0, f64::max)
    }
}

impl Observer for DenseChecker {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let (t0, t1) = (step.t_old(), step.t());
        let e = self.scaled(step.y(), &self.problem.exact(t1));
        self.endpoints = self.endpoints.max(e);
        self.buf.resize(2, 0.0);
        let mut buf = std::mem::take(&mut self.buf);
        for j in 1..20 {
            let t = t0 + (t1 - t0) * f64::from(j) / 20.0;
            step.dense().eval(t, &mut buf);
            let e = self.scaled(&buf, &self.problem.exact(t));
            self.interior = self.interior.max(e);
        }
        self.buf = buf;
        Control::Continue
    }
}

#[test]
fn dense_output_error_is_at_tolerance_level() {
    for tol in [1e-5, 1e-8, 1e-11] {
        let options = Options::with_tolerances(tol, tol);
        let mut checker = DenseChecker {
            problem: HarmonicOscillator::sine(10.0),
            options: options.clone(),
            interior: 0.0,
            endpoints: 0.0,
            buf: Vec::new(),
        };
        let mut p = HarmonicOscillator::sine(10.0);
        let mut y = p.y0;
        let mut solver = Dop853::new(2, options).unwrap();
        let out = solver
            .integrate(&mut p, 0.0, &mut y, 10.0, &mut NoEvents, &mut checker)
            .unwrap();
        assert_eq!(out.stats.dense_evaluations, out.stats.accepted_steps);
        // normalised errors O(1), interior no worse than a small multiple of the step ends
        assert!(
            checker.endpoints < 20.0,
            "tol {tol}: endpoints {}",
            checker.endpoints
        );
        assert!(
            checker.interior < 20.0,
            "tol {tol}: interior {}",
            checker.interior
        );
        assert!(
            checker.interior < 3.0 * checker.endpoints + 1.0,
            "tol {tol}: interior {} vs endpoints {}",
            checker.interior,
            checker.endpoints
        );
    }
}

/// Checks `dense(t_old) == y_old` (exactly) and `dense(t) ≈ y` in every step.
#[derive(Default)]
struct EndpointChecker {
    steps: usize,
    worst_end: f64,
}

impl Observer for EndpointChecker {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let n = step.y().len();
        let (t_old, t, h) = (step.t_old(), step.t(), step.h());
        let y_old = step.y_old().to_vec();
        let y = step.y().to_vec();
        let d = step.dense();
        assert_eq!(d.t_old(), t_old);
        let mut out = vec![0.0; n];
        d.eval(t_old, &mut out);
        assert_eq!(out, y_old, "theta = 0 reproduces y_old exactly");
        d.eval_theta(0.0, &mut out);
        assert_eq!(out, y_old);
        d.eval_theta(1.0, &mut out);
        for i in 0..n {
            let e = (out[i] - y[i]).abs() / y[i].abs().max(1.0);
            self.worst_end = self.worst_end.max(e);
        }
        // at the floating-point time t = fl(t_old + h) the polynomial differs from y_new by
        // the rounding of t times the slope: allow |dy/dt| * 4 ulp(t)
        d.eval(t, &mut out);
        for i in 0..n {
            assert_eq!(d.eval_component(i, t), out[i]);
            let slope = (y[i] - y_old[i]).abs() / h.abs();
            let allowed = 1e-15 * y[i].abs().max(1.0) + 4.0 * slope * f64::EPSILON * t.abs();
            assert!(
                (out[i] - y[i]).abs() <= 2.0 * allowed,
                "t = {t}: {} vs {}",
                out[i],
                y[i]
            );
        }
        self.steps += 1;
        Control::Continue
    }
}

#[test]
fn dense_output_agrees_with_step_ends() {
    let mut checker = EndpointChecker::default();
    let mut y = Arenstorf::Y0;
    let mut solver = Dop853::new(4, Options::with_tolerances(1e-9, 1e-9)).unwrap();
    let out = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut checker,
        )
        .unwrap();
    assert_eq!(checker.steps, out.stats.accepted_steps);
    assert!(
        checker.worst_end < 1e-14,
        "theta = 1: {}",
        checker.worst_end
    );
}

#[test]
fn dense_output_is_lazy() {
    let options = Options::with_tolerances(1e-8, 1e-8);
    // no observer, no events: no extra stages, 12 calls per accepted step (+ f(t0) + HINIT)
    let mut solver = Dop853::new(4, options.clone()).unwrap();
    let mut y = Arenstorf::Y0;
    let out = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap();
    let s = out.stats;
    assert_eq!(s.dense_evaluations, 0);
    assert_eq!(
        s.rhs_evaluations,
        2 + 12 * s.accepted_steps + 11 * s.rejected_steps
    );

    // an observer that only looks at the step ends does not trigger it either
    struct Ends(usize);
    impl Observer for Ends {
        fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
            assert!(!step.dense_ready());
            self.0 += step.y().len();
            Control::Continue
        }
    }
    let mut y = Arenstorf::Y0;
    let out2 = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut Ends(0),
        )
        .unwrap();
    assert_eq!(out2.stats, s);

    // asking twice in one step computes the extra stages once
    struct Twice;
    impl Observer for Twice {
        fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
            let t = 0.5 * (step.t_old() + step.t());
            let a = step.dense().eval_component(0, t);
            assert!(step.dense_ready());
            let b = step.dense().eval_component(0, t);
            assert_eq!(a, b);
            Control::Continue
        }
    }
    let mut y = Arenstorf::Y0;
    let out3 = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut Twice,
        )
        .unwrap();
    assert_eq!(out3.stats.dense_evaluations, s.accepted_steps);
    assert_eq!(
        out3.stats.rhs_evaluations,
        s.rhs_evaluations + 3 * s.accepted_steps
    );

    // a grid: dense output only in steps with an output time strictly inside
    let mut grid = Grid::uniform_states(0.0, Arenstorf::PERIOD, 5);
    let mut y = Arenstorf::Y0;
    let out4 = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut grid,
        )
        .unwrap();
    assert_eq!(
        out4.stats.dense_evaluations, 3,
        "t0 and t_end are step ends"
    );
    assert_eq!(out4.stats.rhs_evaluations, s.rhs_evaluations + 9);
    assert_eq!(grid.recorded_times(), grid.times());
    assert_eq!(
        grid.values()[0],
        Arenstorf::Y0.to_vec(),
        "first point is y0 exactly"
    );
    assert_eq!(
        grid.values()[4],
        y.to_vec(),
        "last point is the final state exactly"
    );
}

#[test]
fn grid_with_projection() {
    let mut p = HarmonicOscillator::sine(std::f64::consts::PI);
    let mut y = p.y0;
    let mut grid = Grid::uniform(0.0, std::f64::consts::PI, 7, |_t: f64, y: &[f64]| y[0]);
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-12)).unwrap();
    solver
        .integrate(
            &mut p,
            0.0,
            &mut y,
            std::f64::consts::PI,
            &mut NoEvents,
            &mut grid,
        )
        .unwrap();
    assert!(grid.is_complete());
    for (t, q) in grid.recorded_times().iter().zip(grid.values()) {
        assert!((q - t.sin()).abs() < 1e-11, "t = {t}: {q}");
    }
}

/// Per step, in turn: single components first (lazy coefficients of those components), then
/// the full state; the full state first; single components only. Checks bit-identity.
#[derive(Default)]
struct ComponentChecker {
    steps: usize,
    compared: usize,
}

impl Observer for ComponentChecker {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let n = step.y().len();
        let (t_old, t) = (step.t_old(), step.t());
        let times: Vec<f64> = (0..=8)
            .map(|j| t_old + (t - t_old) * f64::from(j) / 8.0)
            .chain([t_old, t]) // the exact ends
            .collect();
        let mode = self.steps % 3;
        self.steps += 1;
        let lazy = |step: &mut StepView<'_>| -> Vec<Vec<u64>> {
            times
                .iter()
                .map(|&tau| {
                    (0..n)
                        .map(|i| step.component_at(i, tau).to_bits())
                        .collect()
                })
                .collect()
        };
        let full = |step: &mut StepView<'_>| -> Vec<Vec<u64>> {
            let mut out = vec![0.0; n];
            times
                .iter()
                .map(|&tau| {
                    step.state_at(tau, &mut out);
                    out.iter().map(|x| x.to_bits()).collect()
                })
                .collect()
        };
        match mode {
            0 => {
                assert!(!step.dense_ready());
                // one component, then all of them one by one, then the full state
                let first = step.component_at(1, times[3]);
                assert!(step.dense_ready(), "the extra stages are computed");
                let a = lazy(step);
                assert_eq!(a[3][1], first.to_bits());
                let b = full(step);
                assert_eq!(a, b);
                // and the public dense output agrees component-wise too
                let d = step.dense();
                for (&tau, row) in times[1..8].iter().zip(&b[1..8]) {
                    for (i, &bits) in row.iter().enumerate() {
                        assert_eq!(d.eval_component(i, tau).to_bits(), bits);
                    }
                }
            }
            1 => {
                let b = full(step);
                let a = lazy(step);
                assert_eq!(a, b);
            }
            _ => {
                let a = lazy(step);
                let again = lazy(step);
                assert_eq!(a, again, "cached coefficients give the same values");
            }
        }
        self.compared += times.len() * n;
        Control::Continue
    }
}

#[test]
fn single_components_are_bit_identical_to_the_full_dense_output() {
    for backward in [false, true] {
        let mut checker = ComponentChecker::default();
        let mut y = Arenstorf::Y0;
        let mut solver = Dop853::new(4, Options::with_tolerances(1e-9, 1e-9)).unwrap();
        let t_end = if backward {
            -Arenstorf::PERIOD
        } else {
            Arenstorf::PERIOD
        };
        let out = solver
            .integrate(
                &mut Arenstorf::default(),
                0.0,
                &mut y,
                t_end,
                &mut NoEvents,
                &mut checker,
            )
            .unwrap();
        assert_eq!(checker.steps, out.stats.accepted_steps);
        assert!(checker.compared > 1000);
        // single components cost the same three extra stages as the full dense output
        assert_eq!(out.stats.dense_evaluations, out.stats.accepted_steps);
        let s = out.stats;
        assert_eq!(
            s.rhs_evaluations,
            2 + 12 * s.accepted_steps + 11 * s.rejected_steps + 3 * s.dense_evaluations
        );
    }
}
