//! Nonlinear and linear solvers.

pub mod linear;
pub mod newton;

pub use newton::{newton, NewtonInfo, NewtonParams};
