//! Events declared as thresholds on one component (`EventFunctions::component`) against the
//! generic path, and the lazy state at events (`Observer::on_event_state`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ode::{
    Control, Direction, Dop853, EventFunctions, EventHit, EventState, NoObserver, Observer,
    OdeError, OdeSystem, Options, Outcome, Status, StepView,
};

/// A bistable chain `x_i'' = 5 (x_{i-1} - 2 x_i + x_{i+1}) + x_i - x_i^3 - 0.05 v_i`, pushed at
/// the left end: a switching front runs along it (`y = [x_0..x_m, v_0..v_m]`).
struct Chain {
    m: usize,
}

impl Chain {
    fn y0(&self) -> Vec<f64> {
        let mut y = vec![-1.0; 2 * self.m];
        for v in &mut y[self.m..] {
            *v = 0.0;
        }
        y[0] = 1.5;
        y[1] = 0.5;
        y
    }
}

impl OdeSystem for Chain {
    fn dim(&self) -> usize {
        2 * self.m
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let m = self.m;
        let (x, v) = y.split_at(m);
        let (dx, dv) = dy.split_at_mut(m);
        for i in 0..m {
            let left = if i == 0 { 1.0 } else { x[i - 1] };
            let right = if i + 1 == m { x[i] } else { x[i + 1] };
            dx[i] = v[i];
            dv[i] = 5.0 * (left - 2.0 * x[i] + right) + x[i] - x[i] * x[i] * x[i] - 0.05 * v[i];
        }
    }
}

/// Events `y[comp[k]] - level[k]`, declared through `component` or not.
struct Levels {
    comp: Vec<usize>,
    level: Vec<f64>,
    dir: Vec<Direction>,
    terminal: Option<usize>,
    declared: bool,
    evals: usize,
}

impl Levels {
    /// Arrival of the front at each shell, plus velocity thresholds in both directions, two
    /// levels on one component and an event that is exactly zero at `t0`.
    fn for_chain(chain: &Chain, declared: bool) -> Self {
        let m = chain.m;
        let mut comp: Vec<usize> = (0..m).collect();
        let mut level = vec![0.0; m];
        let mut dir = vec![Direction::Rising; m];
        for i in (0..m).step_by(3) {
            comp.push(m + i);
            level.push(0.1);
            dir.push(Direction::Either);
        }
        comp.push(m / 2);
        level.push(0.5);
        dir.push(Direction::Either);
        comp.push(m / 2);
        level.push(-0.5);
        dir.push(Direction::Falling);
        comp.push(m - 1);
        level.push(-1.0); // exactly zero at t0
        dir.push(Direction::Either);
        Levels {
            comp,
            level,
            dir,
            terminal: None,
            declared,
            evals: 0,
        }
    }
}

impl EventFunctions for Levels {
    fn count(&self) -> usize {
        self.comp.len()
    }
    fn eval(&mut self, k: usize, _t: f64, y: &[f64]) -> f64 {
        self.evals += 1;
        y[self.comp[k]] - self.level[k]
    }
    fn direction(&self, k: usize) -> Direction {
        self.dir[k]
    }
    fn terminal(&self, k: usize) -> bool {
        self.terminal == Some(k)
    }
    fn component(&self, k: usize) -> Option<(usize, f64)> {
        self.declared.then(|| (self.comp[k], self.level[k]))
    }
}

/// Records the full state at every event (through the default `on_event_state`).
#[derive(Default)]
struct FullStates {
    states: Vec<(EventHit, Vec<f64>)>,
    steps: usize,
}

impl Observer for FullStates {
    fn on_step(&mut self, _step: &mut StepView<'_>) -> Control {
        self.steps += 1;
        Control::Continue
    }
    fn on_event(&mut self, hit: &EventHit, y: &[f64]) -> Control {
        self.states.push((*hit, y.to_vec()));
        Control::Continue
    }
}

fn run<O: Observer>(
    declared: bool,
    terminal: Option<usize>,
    backward: bool,
    observer: &mut O,
) -> (Outcome, Vec<f64>, usize) {
    let mut chain = Chain { m: 24 };
    let mut events = Levels::for_chain(&chain, declared);
    events.terminal = terminal;
    let options = Options::with_tolerances(1e-9, 1e-9);
    let mut solver = Dop853::new(chain.dim(), options).unwrap();
    let mut y = chain.y0();
    let (t0, t1) = if backward { (0.0, -30.0) } else { (0.0, 30.0) };
    let out = solver
        .integrate(&mut chain, t0, &mut y, t1, &mut events, observer)
        .unwrap();
    (out, y, events.evals)
}

/// Same hits (bit for bit), same statistics, same final state.
fn assert_same(a: &Outcome, b: &Outcome) {
    assert_eq!(a.events.len(), b.events.len());
    for (x, y) in a.events.iter().zip(&b.events) {
        assert_eq!((x.index, x.rising), (y.index, y.rising));
        assert_eq!(x.t.to_bits(), y.t.to_bits(), "{x:?} vs {y:?}");
        assert!((x.t - y.t).abs() <= 1e-14 * x.t.abs());
    }
    assert_eq!(a.status, b.status);
    assert_eq!(a.t.to_bits(), b.t.to_bits());
    assert_eq!(a.stats, b.stats);
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn declared_components_give_the_generic_results() {
    for backward in [false, true] {
        let mut full_g = FullStates::default();
        let mut full_c = FullStates::default();
        let (generic, y_g, evals_g) = run(false, None, backward, &mut full_g);
        let (declared, y_c, evals_c) = run(true, None, backward, &mut full_c);
        assert_same(&generic, &declared);
        assert_eq!(bits(&y_g), bits(&y_c));
        assert!(evals_g > 0);
        assert_eq!(
            evals_c, 0,
            "declared events are never evaluated generically"
        );
        // the run is interesting: many crossings, of most kinds, dense output in many steps
        let n_events = Levels::for_chain(&Chain { m: 24 }, false).comp.len();
        assert!(generic.events.len() > 40, "{}", generic.events.len());
        assert!(generic.events.iter().any(|h| h.rising));
        assert!(generic.events.iter().any(|h| !h.rising));
        assert!(generic.events.iter().any(|h| h.index >= 24));
        // starting exactly at zero is not a crossing by itself (the last event starts at 0)
        assert!(generic.events.iter().all(|h| h.t != 0.0));
        assert!(generic.events.iter().any(|h| h.index == n_events - 1));
        assert!(generic.stats.dense_evaluations > 10);
        assert!(generic.stats.dense_evaluations < generic.stats.accepted_steps);
        // the states handed to the observer are the same
        assert_eq!(full_g.steps, full_c.steps);
        assert_eq!(full_g.states.len(), full_c.states.len());
        for ((ha, ya), (hb, yb)) in full_g.states.iter().zip(&full_c.states) {
            assert_eq!(ha, hb);
            assert_eq!(bits(ya), bits(yb));
        }
    }
}

/// Looks only at the component of each event, lazily.
struct Lazy<'a> {
    comp: &'a [usize],
    values: Vec<(EventHit, f64)>,
    check_full: bool,
}

impl Observer for Lazy<'_> {
    fn on_event_state(&mut self, hit: &EventHit, state: &mut EventState<'_>) -> Control {
        assert_eq!(state.t(), hit.t);
        let i = self.comp[hit.index];
        let v = state.component(i);
        if self.check_full {
            // every component alone, then the full state: bit-identical
            let each: Vec<f64> = (0..state.dim()).map(|j| state.component(j)).collect();
            let y = state.y().to_vec();
            assert_eq!(bits(&each), bits(&y));
            assert_eq!(state.component(i).to_bits(), v.to_bits());
        }
        self.values.push((*hit, v));
        Control::Continue
    }
}

#[test]
fn lazy_event_state_matches_the_full_state() {
    let comp = Levels::for_chain(&Chain { m: 24 }, true).comp;
    let mut full = FullStates::default();
    let (reference, y_ref, _) = run(false, None, false, &mut full);
    for (declared, check_full) in [(true, false), (true, true), (false, false)] {
        let mut lazy = Lazy {
            comp: &comp,
            values: Vec::new(),
            check_full,
        };
        let (out, y, _) = run(declared, None, false, &mut lazy);
        assert_same(&reference, &out);
        assert_eq!(bits(&y_ref), bits(&y));
        assert_eq!(lazy.values.len(), full.states.len());
        for ((h, v), (hf, yf)) in lazy.values.iter().zip(&full.states) {
            assert_eq!(h, hf);
            assert_eq!(v.to_bits(), yf[comp[h.index]].to_bits());
        }
    }
    // an observer that ignores the state entirely changes nothing either
    let (out, y, _) = run(true, None, false, &mut NoObserver);
    assert_same(&reference, &out);
    assert_eq!(bits(&y_ref), bits(&y));
}

#[test]
fn terminal_declared_event_stops_with_the_generic_state() {
    // stop at the arrival of the front at shell 10
    struct Ignore(usize);
    impl Observer for Ignore {
        fn on_event_state(&mut self, _hit: &EventHit, _state: &mut EventState<'_>) -> Control {
            self.0 += 1;
            Control::Continue
        }
    }
    let mut a = FullStates::default();
    let mut b = Ignore(0);
    let (generic, y_g, _) = run(false, Some(10), false, &mut a);
    let (declared, y_c, _) = run(true, Some(10), false, &mut b);
    assert_eq!(b.0, a.states.len());
    assert_eq!(generic.status, Status::TerminalEvent(10));
    assert_same(&generic, &declared);
    // the final state is the dense output at the event although the observer never asked
    assert_eq!(bits(&y_g), bits(&y_c));
    assert_eq!(bits(&a.states.last().unwrap().1), bits(&y_c));
    assert!(y_c[10] >= 0.0 && y_c[10].abs() < 1e-9);
}

#[test]
fn observer_stop_at_a_lazy_event_keeps_the_state() {
    struct StopAtThird(usize);
    impl Observer for StopAtThird {
        fn on_event_state(&mut self, _hit: &EventHit, _state: &mut EventState<'_>) -> Control {
            self.0 += 1;
            if self.0 == 3 {
                Control::Stop
            } else {
                Control::Continue
            }
        }
    }
    struct StopAtThirdFull(usize);
    impl Observer for StopAtThirdFull {
        fn on_event(&mut self, _hit: &EventHit, _y: &[f64]) -> Control {
            self.0 += 1;
            if self.0 == 3 {
                Control::Stop
            } else {
                Control::Continue
            }
        }
    }
    let (a, ya, _) = run(false, None, false, &mut StopAtThirdFull(0));
    let (b, yb, _) = run(true, None, false, &mut StopAtThird(0));
    assert_eq!(a.status, Status::StoppedByObserver);
    assert_same(&a, &b);
    assert_eq!(bits(&ya), bits(&yb));
}

#[test]
fn declared_component_out_of_range_is_an_error() {
    struct Bad;
    impl EventFunctions for Bad {
        fn count(&self) -> usize {
            1
        }
        fn eval(&mut self, _k: usize, _t: f64, y: &[f64]) -> f64 {
            y[0]
        }
        fn component(&self, _k: usize) -> Option<(usize, f64)> {
            Some((2, 0.0))
        }
    }
    let mut chain = Chain { m: 1 };
    let mut solver = Dop853::new(2, Options::default()).unwrap();
    let mut y = chain.y0();
    let err = solver
        .integrate(&mut chain, 0.0, &mut y, 1.0, &mut Bad, &mut NoObserver)
        .unwrap_err();
    assert!(matches!(err, OdeError::InvalidOptions(_)), "{err:?}");
    assert!(err.to_string().contains("component 2"), "{err}");
}
