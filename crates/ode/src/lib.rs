//! Explicit Runge–Kutta integrator DOP853 (Hairer & Wanner's Dormand–Prince 8(5,3)) with
//! 7th-order dense output, event location and observers.
//!
//! The step, error estimate, step-size controller, initial-step heuristic (HINIT) and dense
//! output (CONTD8) follow Hairer's `dop853.f` operation for operation; on Hairer's own driver
//! problem (Van der Pol, `dr_dop853.f`) the step counts, the final state and the dense output
//! agree with his published output to all printed digits.
//!
//! * [`OdeSystem`] — the right-hand side `y' = f(t, y)` ([`FnSystem`] wraps a closure);
//! * [`Options`] — tolerances (`sk = atol + rtol max(|y_old|, |y_new|)`) and controller
//!   parameters;
//! * [`Dop853`] — the integrator: [`Dop853::integrate`] (adaptive, with events and an
//!   observer) and [`Dop853::integrate_fixed`] (constant step, for convergence studies);
//! * [`EventFunctions`] — scalar functions `g_k(t, y)` whose sign changes are located on the
//!   dense output (see [`events`] for the exact rules); thresholds `y[i] - level` declared
//!   through [`EventFunctions::component`] are located on component `i` alone;
//! * [`Observer`] / [`StepView`] — a callback after every step with lazy access to the
//!   [`DenseOutput`] (of all components, or of single ones with
//!   [`StepView::component_at`]), and at every event with the state, or lazily an
//!   [`EventState`]; [`Grid`] records the solution at given output times;
//! * [`problems`] — reference problems (Arenstorf, Pleiades, Van der Pol, …) and a checker.
//!
//! Each `integrate` call is a fresh start (new `f(t0)`, HINIT and controller state), as after a
//! discontinuity of the right-hand side; statistics accumulate in [`Dop853::stats`].
//! Integration backward in time (`t_end < t0`) is supported.
//!
//! ```
//! use ode::{Direction, Dop853, FnEvent, FnSystem, Grid, Options, Status};
//!
//! // y'' = -y with y(0) = 0, y'(0) = 1, i.e. y = sin t
//! let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], dy: &mut [f64]| {
//!     dy[0] = y[1];
//!     dy[1] = -y[0];
//! });
//! let mut solver = Dop853::new(2, Options::with_tolerances(1e-10, 1e-12))?;
//!
//! // stop when sin t falls through zero; record y at 11 uniform times on the way
//! let mut zero = FnEvent::new(|_t: f64, y: &[f64]| y[0], Direction::Falling, true);
//! let mut grid = Grid::uniform(0.0, 3.0, 11, |_t: f64, y: &[f64]| y[0]);
//! let mut y = [0.0, 1.0];
//! let out = solver.integrate(&mut sys, 0.0, &mut y, 10.0, &mut zero, &mut grid)?;
//!
//! assert_eq!(out.status, Status::TerminalEvent(0));
//! assert!((out.t - std::f64::consts::PI).abs() < 1e-10);
//! assert!((y[1] + 1.0).abs() < 1e-9); // y'(pi) = -1
//! for (t, q) in grid.recorded_times().iter().zip(grid.values()) {
//!     assert!((q - t.sin()).abs() < 1e-9);
//! }
//! // 12 RHS calls per accepted step, 11 per rejected one, 2 at the start, 3 per dense output
//! let s = out.stats;
//! assert_eq!(
//!     s.rhs_evaluations,
//!     2 + 12 * s.accepted_steps + 11 * s.rejected_steps + 3 * s.dense_evaluations
//! );
//! # Ok::<(), ode::OdeError>(())
//! ```

pub mod controller;
pub mod dense;
pub mod error;
pub mod events;
pub mod observer;
pub mod options;
pub mod problems;
pub mod stepper;
pub mod system;
pub mod tableau;

pub use dense::DenseOutput;
pub use error::OdeError;
pub use events::{Direction, EventFunctions, EventHit, FnEvent, NoEvents};
pub use observer::{Control, EventState, Grid, NoObserver, Observer, StepView};
pub use options::Options;
pub use stepper::{Dop853, Outcome, Stats, Status};
pub use system::{FnSystem, OdeSystem};
