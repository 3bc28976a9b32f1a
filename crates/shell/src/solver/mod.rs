//! Nonlinear and linear solvers.

pub mod linear;
pub mod newton;

pub use linear::{LinearSolver, LinearSystemSolver};
pub use newton::{newton, newton_with, NewtonInfo, NewtonParams};
