//! Nonlinear and linear solvers.

pub mod ldlt;
pub mod linear;
pub mod newton;
pub mod relax;

pub use linear::{LinearSolver, LinearSystemSolver};
pub use newton::{newton, newton_with, NewtonInfo, NewtonParams};
pub use relax::{relax, RelaxParams, RelaxPoint, Relaxation};
