//! Nonlinear and linear solvers.

pub mod ldlt;
pub mod linear;
pub mod newton;
pub mod relax;
pub mod system;

pub use linear::{LinearSolver, LinearSystemSolver};
pub use newton::{
    newton, newton_with, solve, solve_traced, NewtonFailure, NewtonInfo, NewtonParams,
};
pub use relax::{relax, RelaxParams, RelaxPoint, Relaxation};
pub use system::{NonlinearSystem, Static};
