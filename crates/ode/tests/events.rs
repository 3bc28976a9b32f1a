//! Event location on problems with known crossings.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;

use ode::problems::{Ballistic, HarmonicOscillator};
use ode::{
    Control, Direction, Dop853, EventFunctions, EventHit, FnEvent, NoObserver, Observer, Options,
    Status, StepView,
};

fn sine_zeros(direction: Direction, t_end: f64, tol: f64) -> (Vec<EventHit>, ode::Outcome) {
    let mut p = HarmonicOscillator::sine(t_end);
    let mut y = p.y0;
    let mut solver = Dop853::new(2, Options::with_tolerances(tol, tol)).unwrap();
    let mut ev = FnEvent::new(|_t, y: &[f64]| y[0], direction, false);
    let out = solver
        .integrate(&mut p, 0.0, &mut y, t_end, &mut ev, &mut NoObserver)
        .unwrap();
    (out.events.clone(), out)
}

#[test]
fn sine_zero_crossings_at_multiples_of_pi() {
    let (hits, out) = sine_zeros(Direction::Either, 20.0, 1e-13);
    assert_eq!(out.status, Status::Finished);
    assert_eq!(out.t, 20.0);
    assert_eq!(hits.len(), 6, "{hits:?}");
    for (k, hit) in hits.iter().enumerate() {
        let exact = (k + 1) as f64 * PI;
        assert!(
            (hit.t - exact).abs() <= 1e-12 * exact,
            "zero {}: {} vs {exact} ({:e})",
            k + 1,
            hit.t,
            (hit.t - exact) / exact
        );
        assert_eq!(hit.index, 0);
        // sin falls through pi, 3pi, 5pi and rises through 2pi, 4pi, 6pi
        assert_eq!(hit.rising, k % 2 == 1);
    }
    assert!(hits.windows(2).all(|w| w[0].t < w[1].t), "time order");
    // the dense output is computed only in the 6 steps with a crossing
    assert_eq!(out.stats.dense_evaluations, 6);
}

#[test]
fn direction_filters() {
    let (rising, _) = sine_zeros(Direction::Rising, 20.0, 1e-12);
    let (falling, _) = sine_zeros(Direction::Falling, 20.0, 1e-12);
    let ks = |hits: &[EventHit]| -> Vec<usize> {
        hits.iter().map(|h| (h.t / PI).round() as usize).collect()
    };
    assert_eq!(ks(&rising), vec![2, 4, 6]);
    assert!(rising.iter().all(|h| h.rising));
    assert_eq!(ks(&falling), vec![1, 3, 5]);
    assert!(falling.iter().all(|h| !h.rising));
}

#[test]
fn terminal_event_stops_at_the_right_time_and_state() {
    let mut p = Ballistic { g: 9.81, x0: 10.0 };
    let t_hit = p.impact_time();
    let mut y = [10.0, 0.0];
    let mut solver = Dop853::new(2, Options::default()).unwrap();
    let mut ground = FnEvent::new(|_t, y: &[f64]| y[0], Direction::Falling, true);
    let out = solver
        .integrate(&mut p, 0.0, &mut y, 5.0, &mut ground, &mut NoObserver)
        .unwrap();
    assert_eq!(out.status, Status::TerminalEvent(0));
    assert_eq!(out.events.len(), 1);
    assert_eq!(out.t, out.events[0].t);
    assert!(
        (out.t - t_hit).abs() <= 1e-12 * t_hit,
        "{} vs {t_hit}",
        out.t
    );
    let exact = p.exact(out.t);
    assert!(
        y[0].abs() < 1e-11 && y[0] <= 0.0,
        "height {} (far side of the crossing)",
        y[0]
    );
    assert!((y[1] - exact[1]).abs() < 1e-11, "{} vs {}", y[1], exact[1]);
}

/// Two thresholds of the ballistic drop, indexed in the *opposite* of their time order.
struct Heights;

impl EventFunctions for Heights {
    fn count(&self) -> usize {
        2
    }
    fn eval(&mut self, k: usize, _t: f64, y: &[f64]) -> f64 {
        if k == 0 {
            y[0] - 2.0
        } else {
            y[0] - 5.0
        }
    }
}

#[derive(Default)]
struct Recorder {
    steps: usize,
    events: Vec<(usize, EventHit, f64)>,
}

impl Observer for Recorder {
    fn on_step(&mut self, _step: &mut StepView<'_>) -> Control {
        self.steps += 1;
        Control::Continue
    }
    fn on_event(&mut self, hit: &EventHit, y: &[f64]) -> Control {
        self.events.push((self.steps, *hit, y[0]));
        Control::Continue
    }
}

#[test]
fn two_events_in_one_step_are_reported_in_time_order() {
    let mut p = Ballistic { g: 9.81, x0: 10.0 };
    let mut y = [10.0, 0.0];
    // the solution is quadratic (zero error estimate): one step covers [0, 1.4]
    let options = Options {
        h0: Some(2.0),
        ..Options::default()
    };
    let mut solver = Dop853::new(2, options).unwrap();
    let mut rec = Recorder::default();
    let out = solver
        .integrate(&mut p, 0.0, &mut y, 1.4, &mut Heights, &mut rec)
        .unwrap();
    assert_eq!(out.stats.accepted_steps, 1);
    assert_eq!(out.events.len(), 2);
    let (first, second) = (out.events[0], out.events[1]);
    assert_eq!(
        (first.index, second.index),
        (1, 0),
        "time order, not index order"
    );
    let t5 = (2.0 * 5.0 / 9.81_f64).sqrt();
    let t2 = (2.0 * 8.0 / 9.81_f64).sqrt();
    assert!((first.t - t5).abs() < 1e-12 * t5, "{} vs {t5}", first.t);
    assert!((second.t - t2).abs() < 1e-12 * t2, "{} vs {t2}", second.t);
    assert!(!first.rising && !second.rising);
    // both reported during the same step, before its on_step, with the state at the event
    assert_eq!(rec.events.len(), 2);
    assert_eq!(rec.events[0].0, 0);
    assert_eq!(rec.events[1].0, 0);
    // |dx| <= |v| * |dt| with |v| ~ 12.5 and |dt| <~ 1e-12 * t
    assert!((rec.events[0].2 - 5.0).abs() < 5e-11, "{:?}", rec.events);
    assert!((rec.events[1].2 - 2.0).abs() < 5e-11, "{:?}", rec.events);
    // on the far side of each crossing
    assert!(rec.events[0].2 <= 5.0 && rec.events[1].2 <= 2.0);
    assert_eq!(rec.steps, 1);
}

#[test]
fn non_terminal_events_all_reported_then_terminal_one_stops() {
    struct SineAndStop;
    impl EventFunctions for SineAndStop {
        fn count(&self) -> usize {
            2
        }
        fn eval(&mut self, k: usize, t: f64, y: &[f64]) -> f64 {
            if k == 0 {
                y[0]
            } else {
                t - 10.0
            }
        }
        fn terminal(&self, k: usize) -> bool {
            k == 1
        }
    }
    let mut p = HarmonicOscillator::sine(20.0);
    let mut y = p.y0;
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-12)).unwrap();
    let out = solver
        .integrate(&mut p, 0.0, &mut y, 20.0, &mut SineAndStop, &mut NoObserver)
        .unwrap();
    assert_eq!(out.status, Status::TerminalEvent(1));
    assert!((out.t - 10.0).abs() < 1e-11);
    let idx: Vec<usize> = out.events.iter().map(|h| h.index).collect();
    assert_eq!(idx, vec![0, 0, 0, 1]);
    assert!((y[0] - 10f64.sin()).abs() < 1e-10);
}

#[test]
fn restart_after_terminal_event_does_not_repeat_it() {
    let mut p = HarmonicOscillator::sine(20.0);
    let mut y = p.y0;
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-12)).unwrap();
    let mut ev = FnEvent::new(|_t, y: &[f64]| y[0], Direction::Either, true);
    let mut t = 0.0;
    let mut found = Vec::new();
    for _ in 0..3 {
        let out = solver
            .integrate(&mut p, t, &mut y, 20.0, &mut ev, &mut NoObserver)
            .unwrap();
        assert_eq!(out.status, Status::TerminalEvent(0));
        t = out.t;
        found.push(t);
    }
    for (k, t) in found.iter().enumerate() {
        let exact = (k + 1) as f64 * PI;
        assert!((t - exact).abs() < 1e-11, "{t} vs {exact}");
    }
}

#[test]
fn observer_can_stop_at_an_event() {
    struct StopAtSecond(usize);
    impl Observer for StopAtSecond {
        fn on_event(&mut self, _hit: &EventHit, _y: &[f64]) -> Control {
            self.0 += 1;
            if self.0 == 2 {
                Control::Stop
            } else {
                Control::Continue
            }
        }
    }
    let mut p = HarmonicOscillator::sine(20.0);
    let mut y = p.y0;
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-12)).unwrap();
    let mut ev = FnEvent::new(|_t, y: &[f64]| y[0], Direction::Either, false);
    let out = solver
        .integrate(&mut p, 0.0, &mut y, 20.0, &mut ev, &mut StopAtSecond(0))
        .unwrap();
    assert_eq!(out.status, Status::StoppedByObserver);
    assert!((out.t - 2.0 * PI).abs() < 1e-11);
    assert!(y[0].abs() < 1e-11);
}

/// `g(t) = t - 0.5` (or a variant), with the ballistic drop stepping exactly onto t = 0.5.
fn exact_zero_run(g: fn(f64) -> f64, terminal: bool) -> (ode::Outcome, [f64; 2]) {
    let mut p = Ballistic { g: 1.0, x0: 1.0 };
    let mut y = [1.0, 0.0];
    let options = Options {
        h0: Some(0.5),
        h_max: Some(0.5),
        ..Options::default()
    };
    let mut solver = Dop853::new(2, options).unwrap();
    struct OnStepEnds(f64);
    impl Observer for OnStepEnds {
        fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
            // steps end at 0.5, 1.0, 1.5: exactly representable
            assert_eq!(step.t_old(), self.0);
            self.0 = step.t();
            Control::Continue
        }
    }
    let mut ev = FnEvent::new(move |t, _y: &[f64]| g(t), Direction::Either, terminal);
    let out = solver
        .integrate(&mut p, 0.0, &mut y, 2.0, &mut ev, &mut OnStepEnds(0.0))
        .unwrap();
    (out, y)
}

#[test]
fn exact_zero_at_a_step_end_is_reported_once() {
    let (out, _) = exact_zero_run(|t| t - 0.5, false);
    assert_eq!(out.events.len(), 1, "{:?}", out.events);
    assert_eq!(out.events[0].t, 0.5);
    assert!(out.events[0].rising);

    let (out, y) = exact_zero_run(|t| 0.5 - t, true);
    assert_eq!(out.status, Status::TerminalEvent(0));
    assert_eq!(out.t, 0.5);
    assert!(
        (y[0] - 0.875).abs() < 1e-15 && (y[1] + 0.5).abs() < 1e-15,
        "{y:?}"
    );
    assert!(!out.events[0].rising);
}

#[test]
fn touching_zero_or_starting_at_zero_is_not_a_crossing() {
    let (out, _) = exact_zero_run(|t| (t - 0.5) * (t - 0.5), false);
    assert!(out.events.is_empty(), "{:?}", out.events);
    let (out, _) = exact_zero_run(|t| t, false);
    assert!(out.events.is_empty(), "{:?}", out.events);
    // zero at t_end reached from a definite sign: reported at t_end
    let (out, _) = exact_zero_run(|t| t - 2.0, false);
    assert_eq!(out.events.len(), 1);
    assert_eq!(out.events[0].t, 2.0);
}

#[test]
fn events_backward_in_time() {
    let mut p = HarmonicOscillator::sine(10.0);
    let mut y = p.exact(10.0);
    let mut solver = Dop853::new(2, Options::with_tolerances(1e-12, 1e-12)).unwrap();
    let mut ev = FnEvent::new(|_t, y: &[f64]| y[0], Direction::Either, false);
    let out = solver
        .integrate(&mut p, 10.0, &mut y, 0.5, &mut ev, &mut NoObserver)
        .unwrap();
    let ts: Vec<f64> = out.events.iter().map(|h| h.t).collect();
    assert_eq!(ts.len(), 3);
    for (t, k) in ts.iter().zip([3.0, 2.0, 1.0]) {
        assert!((t - k * PI).abs() < 1e-11, "{t}");
    }
    // "rising" refers to the direction of integration: going back from t = 10
    // (sin 10 < 0), sin becomes positive through 3pi, negative through 2pi, positive through pi
    assert_eq!(
        out.events.iter().map(|h| h.rising).collect::<Vec<_>>(),
        vec![true, false, true]
    );
    assert!((y[0] - 0.5f64.sin()).abs() < 1e-11);
}
