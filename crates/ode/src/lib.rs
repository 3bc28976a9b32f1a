//! placeholder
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
pub use observer::{Control, Grid, NoObserver, Observer, StepView};
pub use options::Options;
pub use stepper::{Dop853, Outcome, Stats, Status};
pub use system::{FnSystem, OdeSystem};
