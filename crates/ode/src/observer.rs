//! Observers: callbacks after every accepted step and at every reported event.
//!
//! Within one accepted step the order of callbacks is: first [`Observer::on_event`] for each
//! reported crossing in time order, then [`Observer::on_step`] for the step. If the step ends
//! early (terminal event, or `on_event` returned [`Control::Stop`]), `on_step` sees the
//! truncated step: [`StepView::t`] is the stop time and [`StepView::y`] the dense-output state
//! there (a zero-length truncated step is not shown).
//!
//! [`StepView::dense`] gives the 7th-order dense output of the step; the three extra stages are
//! computed only when it is first requested in a step. [`StepView::component_at`] and
//! [`EventState::component`] give single components without computing the dense output of the
//! whole state.

use crate::dense::{DenseOutput, DenseSource};
use crate::EventHit;

/// Whether the integration should go on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop the integration ([`Status::StoppedByObserver`](crate::Status::StoppedByObserver)).
    Stop,
}

/// Callbacks of an integration. Both methods default to doing nothing.
pub trait Observer {
    /// Called after each accepted step (see the module docs for truncated steps).
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let _ = step;
        Control::Continue
    }

    /// Called for each reported event, in time order, with the state `y` at the event.
    /// Returning [`Control::Stop`] stops the integration at the event.
    fn on_event(&mut self, hit: &EventHit, y: &[f64]) -> Control {
        let _ = (hit, y);
        Control::Continue
    }

    /// What the integrator calls for each reported event; the default calls
    /// [`on_event`](Self::on_event) with the full state [`EventState::y`].
    ///
    /// Override it instead of `on_event` to receive the state lazily: for an event strictly
    /// inside a step the full state is then computed only if [`EventState::y`] is called
    /// (it needs the dense output of every component), and [`EventState::component`] costs
    /// O(1). An observer that does not look at the state at all saves the dense output of the
    /// whole state in every step with an event (with events declared through
    /// [`EventFunctions::component`](crate::EventFunctions::component)). Values and
    /// statistics are the same either way.
    fn on_event_state(&mut self, hit: &EventHit, state: &mut EventState<'_>) -> Control {
        let y = state.y();
        self.on_event(hit, y)
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        (**self).on_step(step)
    }
    fn on_event(&mut self, hit: &EventHit, y: &[f64]) -> Control {
        (**self).on_event(hit, y)
    }
    fn on_event_state(&mut self, hit: &EventHit, state: &mut EventState<'_>) -> Control {
        (**self).on_event_state(hit, state)
    }
}

/// Two observers called in turn; the integration stops if either asks for it.
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let a = self.0.on_step(step);
        let b = self.1.on_step(step);
        if a == Control::Stop || b == Control::Stop {
            Control::Stop
        } else {
            Control::Continue
        }
    }
    fn on_event(&mut self, hit: &EventHit, y: &[f64]) -> Control {
        let a = self.0.on_event(hit, y);
        let b = self.1.on_event(hit, y);
        if a == Control::Stop || b == Control::Stop {
            Control::Stop
        } else {
            Control::Continue
        }
    }
    fn on_event_state(&mut self, hit: &EventHit, state: &mut EventState<'_>) -> Control {
        let a = self.0.on_event_state(hit, state);
        let b = self.1.on_event_state(hit, state);
        if a == Control::Stop || b == Control::Stop {
            Control::Stop
        } else {
            Control::Continue
        }
    }
}

/// An observer that does nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {}

/// View of one accepted step, handed to [`Observer::on_step`].
pub struct StepView<'a> {
    pub(crate) t_old: f64,
    pub(crate) t: f64,
    pub(crate) h: f64,
    pub(crate) y_old: &'a [f64],
    pub(crate) y: &'a [f64],
    pub(crate) src: DenseSource<'a>,
}

impl StepView<'_> {
    /// Start of the step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }

    /// End of the step (the stop time if the step was truncated by an event).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Step size taken by the integrator (`t_old + h` may lie beyond [`t`](Self::t) in a
    /// truncated step).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// State at [`t`](Self::t).
    pub fn y(&self) -> &[f64] {
        self.y
    }

    /// State at [`t_old`](Self::t_old).
    pub fn y_old(&self) -> &[f64] {
        self.y_old
    }

    /// Dense output of the step (computes the three extra stages on first use in this step).
    pub fn dense(&mut self) -> &DenseOutput {
        self.src.get()
    }

    /// Whether the dense output of this step has already been computed, i.e. its three extra
    /// stages (by an earlier request or by the location of an event): asking for it costs no
    /// more right-hand-side calls.
    pub fn dense_ready(&self) -> bool {
        self.src.is_ready()
    }

    /// Component `i` of the state at `t` in `[t_old, t]`: the exact step-end values at the
    /// ends, dense output inside — bit-identical to component `i` of
    /// [`state_at`](Self::state_at), but computing only the dense-output coefficients of
    /// component `i` (the three extra stages are computed on first use, as for
    /// [`dense`](Self::dense)).
    pub fn component_at(&mut self, i: usize, t: f64) -> f64 {
        if t == self.t {
            self.y[i]
        } else if t == self.t_old {
            self.y_old[i]
        } else {
            self.src.component(i, t)
        }
    }

    /// State at `t` in `[t_old, t]`: the exact step-end values at the ends, dense output inside.
    pub fn state_at(&mut self, t: f64, out: &mut [f64]) {
        if t == self.t {
            out.copy_from_slice(self.y);
        } else if t == self.t_old {
            out.copy_from_slice(self.y_old);
        } else {
            self.src.get().eval(t, out);
        }
    }
}

/// Where the state at an event lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StateAt {
    /// At the start of the step.
    Old,
    /// At the end of the step.
    New,
    /// Strictly inside the step (dense output).
    Event,
}

/// The state at a reported event, handed to [`Observer::on_event_state`] and computed on
/// demand.
pub struct EventState<'a> {
    pub(crate) t: f64,
    pub(crate) at: StateAt,
    pub(crate) y_old: &'a [f64],
    pub(crate) y_new: &'a [f64],
    /// Full state at `t` when `at == Event` (valid once `computed`).
    pub(crate) y_event: &'a mut [f64],
    pub(crate) computed: bool,
    pub(crate) src: DenseSource<'a>,
}

impl EventState<'_> {
    /// Time of the event.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Makes the full state at an event inside the step available.
    pub(crate) fn compute(&mut self) {
        if self.at == StateAt::Event && !self.computed {
            self.src.get().eval(self.t, self.y_event);
            self.computed = true;
        }
    }

    /// The full state at the event (at an event strictly inside the step computed on first
    /// call, from the dense output of all components).
    pub fn y(&mut self) -> &[f64] {
        self.compute();
        match self.at {
            StateAt::Old => self.y_old,
            StateAt::New => self.y_new,
            StateAt::Event => self.y_event,
        }
    }

    /// Component `i` of the state at the event, bit-identical to `y()[i]`, computing only the
    /// dense output of component `i` if the full state has not been computed.
    pub fn component(&mut self, i: usize) -> f64 {
        match self.at {
            StateAt::Old => self.y_old[i],
            StateAt::New => self.y_new[i],
            StateAt::Event if self.computed => self.y_event[i],
            StateAt::Event => self.src.component(i, self.t),
        }
    }

    /// Dimension of the state.
    pub fn dim(&self) -> usize {
        self.y_new.len()
    }
}

/// The projection used by [`Grid::states`]: a copy of the full state.
pub type StateCopy = fn(f64, &[f64]) -> Vec<f64>;

fn copy_state(_t: f64, y: &[f64]) -> Vec<f64> {
    y.to_vec()
}

/// Records `project(t, y(t))` at a list of output times, using the dense output inside steps
/// (so dense output is computed only in steps that contain an output time strictly inside).
///
/// Output times must be ordered in the direction of integration; times outside the integrated
/// range are not recorded (compare [`recorded_times`](Grid::recorded_times) with
/// [`times`](Grid::times)).
#[derive(Debug, Clone)]
pub struct Grid<T, F> {
    times: Vec<f64>,
    next: usize,
    project: F,
    buf: Vec<f64>,
    recorded: Vec<f64>,
    values: Vec<T>,
}

impl Grid<Vec<f64>, StateCopy> {
    /// Records the full state at the given times.
    pub fn states(times: Vec<f64>) -> Self {
        Grid::new(times, copy_state as StateCopy)
    }

    /// Records the full state at `count` uniformly spaced times from `t0` to `t1` (inclusive).
    pub fn uniform_states(t0: f64, t1: f64, count: usize) -> Self {
        Grid::uniform(t0, t1, count, copy_state as StateCopy)
    }
}

/// `count` uniformly spaced times from `t0` to `t1`, both included (`t1` exactly).
pub fn uniform_times(t0: f64, t1: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![t0],
        _ => {
            let dt = (t1 - t0) / (count - 1) as f64;
            (0..count)
                .map(|i| {
                    if i + 1 == count {
                        t1
                    } else {
                        t0 + i as f64 * dt
                    }
                })
                .collect()
        }
    }
}

impl<T, F: FnMut(f64, &[f64]) -> T> Grid<T, F> {
    /// Records `project(t, y)` at the given times.
    pub fn new(times: Vec<f64>, project: F) -> Self {
        Self {
            times,
            next: 0,
            project,
            buf: Vec::new(),
            recorded: Vec::new(),
            values: Vec::new(),
        }
    }

    /// Records `project(t, y)` at `count` uniformly spaced times from `t0` to `t1`.
    pub fn uniform(t0: f64, t1: f64, count: usize, project: F) -> Self {
        Self::new(uniform_times(t0, t1, count), project)
    }

    /// The requested output times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The times recorded so far.
    pub fn recorded_times(&self) -> &[f64] {
        &self.recorded
    }

    /// The recorded values, in the order of [`recorded_times`](Self::recorded_times).
    pub fn values(&self) -> &[T] {
        &self.values
    }

    /// Consumes the grid, returning the recorded values.
    pub fn into_values(self) -> Vec<T> {
        self.values
    }

    /// Whether every requested time has been passed.
    pub fn is_complete(&self) -> bool {
        self.next == self.times.len()
    }

    /// Forgets the recorded values (to reuse the grid for another integration).
    pub fn reset(&mut self) {
        self.next = 0;
        self.recorded.clear();
        self.values.clear();
    }
}

impl<T, F: FnMut(f64, &[f64]) -> T> Observer for Grid<T, F> {
    fn on_step(&mut self, step: &mut StepView<'_>) -> Control {
        let (t_old, t) = (step.t_old(), step.t());
        let dir = if t >= t_old { 1.0 } else { -1.0 };
        while let Some(&tau) = self.times.get(self.next) {
            if (tau - t) * dir > 0.0 {
                break;
            }
            self.next += 1;
            if (tau - t_old) * dir < 0.0 {
                continue; // before the integrated range
            }
            let value = if tau == t {
                (self.project)(tau, step.y())
            } else if tau == t_old {
                (self.project)(tau, step.y_old())
            } else {
                self.buf.resize(step.y().len(), 0.0);
                step.dense().eval(tau, &mut self.buf);
                (self.project)(tau, &self.buf)
            };
            self.recorded.push(tau);
            self.values.push(value);
        }
        Control::Continue
    }
}
