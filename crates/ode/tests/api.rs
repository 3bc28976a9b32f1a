//! Behaviour of the public API: restarts, statistics, options, helpers.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ode::problems::{Arenstorf, HarmonicOscillator};
use ode::{
    Control, Dop853, FnSystem, Grid, NoEvents, NoObserver, Observer, OdeSystem, Options, Stats,
    Status, StepView,
};

#[test]
fn stats_accumulate_until_reset_and_each_call_restarts() {
    let mut solver = Dop853::new(4, Options::with_tolerances(1e-9, 1e-9)).unwrap();
    let mut y = Arenstorf::Y0;
    let half = 0.5 * Arenstorf::PERIOD;
    let a = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            half,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap();
    let b = solver
        .integrate(
            &mut Arenstorf::default(),
            half,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap();
    assert_eq!(solver.stats(), a.stats + b.stats);
    // each call is a fresh start: f(t0) + HINIT again
    for s in [a.stats, b.stats] {
        assert_eq!(
            s.rhs_evaluations,
            2 + 12 * s.accepted_steps + 11 * s.rejected_steps
        );
    }
    assert!(y
        .iter()
        .zip(Arenstorf::Y0)
        .all(|(a, b)| (a - b).abs() < 1e-4));
    solver.reset_stats();
    assert_eq!(solver.stats(), Stats::default());
}

#[test]
fn empty_interval_does_nothing() {
    let mut solver = Dop853::new(4, Options::default()).unwrap();
    let mut p = Arenstorf::default();
    let mut y = Arenstorf::Y0;
    let out = solver
        .integrate(&mut p, 1.0, &mut y, 1.0, &mut NoEvents, &mut NoObserver)
        .unwrap();
    assert_eq!(out.status, Status::Finished);
    assert_eq!(out.t, 1.0);
    assert_eq!(p.calls, 0);
    assert_eq!(y, Arenstorf::Y0);
}

#[test]
fn given_initial_step_skips_hinit_and_h_max_is_respected() {
    struct MaxStep(f64);
    impl Observer for MaxStep {
        fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
            self.0 = self.0.max(step.h().abs());
            Control::Continue
        }
    }
    let options = Options {
        h0: Some(1e-3),
        h_max: Some(0.05),
        ..Options::with_tolerances(1e-8, 1e-8)
    };
    let mut solver = Dop853::new(2, options).unwrap();
    let mut p = HarmonicOscillator::sine(5.0);
    let mut y = p.y0;
    let mut obs = MaxStep(0.0);
    let out = solver
        .integrate(&mut p, 0.0, &mut y, 5.0, &mut NoEvents, &mut obs)
        .unwrap();
    let s = out.stats;
    assert_eq!(
        s.rhs_evaluations,
        1 + 12 * s.accepted_steps + 11 * s.rejected_steps
    );
    assert!(obs.0 <= 0.05 + 1e-15, "max |h| = {}", obs.0);
    assert!(s.accepted_steps >= 100);
}

#[test]
fn per_component_absolute_tolerances() {
    let run = |options: Options| {
        let mut solver = Dop853::new(4, options).unwrap();
        let mut y = Arenstorf::Y0;
        solver
            .integrate(
                &mut Arenstorf::default(),
                0.0,
                &mut y,
                Arenstorf::PERIOD,
                &mut NoEvents,
                &mut NoObserver,
            )
            .unwrap()
            .stats
    };
    let scalar = run(Options::with_tolerances(1e-8, 1e-8));
    let vector = run(Options {
        atol_vec: Some(vec![1e-8; 4]),
        ..Options::with_tolerances(1e-8, 1e-8)
    });
    assert_eq!(scalar, vector, "a uniform vector is the same as the scalar");
    let loose_velocities = run(Options {
        atol_vec: Some(vec![1e-8, 1e-8, 1e-4, 1e-4]),
        ..Options::with_tolerances(0.0, 1.0)
    });
    let tight = run(Options {
        atol_vec: Some(vec![1e-8; 4]),
        ..Options::with_tolerances(0.0, 1.0)
    });
    assert!(loose_velocities.accepted_steps < tight.accepted_steps);
}

#[test]
fn interval_below_the_resolution_of_t() {
    // t_end - t0 is a few ulps of t0: one tiny step instead of StepSizeTooSmall
    let mut solver = Dop853::new(2, Options::default()).unwrap();
    let mut p = HarmonicOscillator::sine(1.0);
    let t0 = 1.0e6;
    let t1 = t0 + 4.0 * f64::EPSILON * t0;
    let mut y = [0.0, 1.0];
    let out = solver
        .integrate(&mut p, t0, &mut y, t1, &mut NoEvents, &mut NoObserver)
        .unwrap();
    assert_eq!(out.t, t1);
    assert_eq!(out.stats.accepted_steps, 1);
    assert!((y[0] - (t1 - t0)).abs() < 1e-20);
}

/// Harmonic oscillator plus the quadrature `E' = p²` (like a dissipated energy).
struct WithQuadrature(HarmonicOscillator);

impl OdeSystem for WithQuadrature {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(t, &y[..2], &mut dy[..2]);
        dy[2] = y[1] * y[1];
    }
}

#[test]
fn uncontrolled_quadrature_component() {
    let tol = 1e-9;
    let t1 = 2.0 * std::f64::consts::PI;
    // reference: the oscillator alone
    let mut solver2 = Dop853::new(2, Options::with_tolerances(tol, tol)).unwrap();
    let mut y2 = [0.0, 1.0];
    let out2 = solver2
        .integrate(
            &mut HarmonicOscillator::sine(t1),
            0.0,
            &mut y2,
            t1,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap();
    // with the quadrature excluded from control: the very same steps
    let options = Options {
        controlled_dim: Some(2),
        ..Options::with_tolerances(tol, tol)
    };
    let mut solver3 = Dop853::new(3, options).unwrap();
    let mut y3 = [0.0, 1.0, 0.0];
    let out3 = solver3
        .integrate(
            &mut WithQuadrature(HarmonicOscillator::sine(t1)),
            0.0,
            &mut y3,
            t1,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap();
    assert_eq!(out2.stats, out3.stats);
    assert_eq!(&y3[..2], &y2[..]);
    // ∫_0^{2π} cos² = π, integrated with the same 8th-order weights
    assert!((y3[2] - std::f64::consts::PI).abs() < 1e-8, "{}", y3[2]);
}

#[test]
fn closures_tuples_and_grids() {
    let mut sys = FnSystem::new(1, |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = t.cos());
    let mut solver = Dop853::new(1, Options::with_tolerances(1e-10, 1e-10)).unwrap();
    let mut y = [0.0];
    let mut grid_a = Grid::uniform_states(0.0, 3.0, 4);
    let mut grid_b = Grid::uniform(0.0, 3.0, 7, |t: f64, y: &[f64]| (t, y[0]));
    let mut both = (&mut grid_a, &mut grid_b);
    let out = solver
        .integrate(&mut sys, 0.0, &mut y, 3.0, &mut NoEvents, &mut both)
        .unwrap();
    assert_eq!(out.status, Status::Finished);
    assert_eq!(grid_a.values().len(), 4);
    for &(t, v) in grid_b.values() {
        assert!((v - t.sin()).abs() < 1e-9);
    }
    // grids are reusable
    grid_a.reset();
    assert!(grid_a.values().is_empty() && !grid_a.is_complete());
}

#[test]
fn observer_stop_ends_the_integration_at_a_step() {
    struct StopAfter(usize);
    impl Observer for StopAfter {
        fn on_step(&mut self, _step: &mut StepView<'_>) -> Control {
            self.0 -= 1;
            if self.0 == 0 {
                Control::Stop
            } else {
                Control::Continue
            }
        }
    }
    struct Last(f64, Vec<f64>);
    impl Observer for Last {
        fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
            self.0 = step.t();
            self.1 = step.y().to_vec();
            Control::Continue
        }
    }
    let mut solver = Dop853::new(4, Options::default()).unwrap();
    let mut y = Arenstorf::Y0;
    let mut obs = (StopAfter(5), Last(0.0, vec![]));
    let out = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut obs,
        )
        .unwrap();
    assert_eq!(out.status, Status::StoppedByObserver);
    assert_eq!(out.stats.accepted_steps, 5);
    assert_eq!(out.t, obs.1 .0);
    assert_eq!(y.to_vec(), obs.1 .1);
}
