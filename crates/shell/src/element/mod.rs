//! Finite elements.
//!
//! [`q9p1`]: axisymmetric 9-node quadratic displacement with discontinuous
//! linear pressure (inf-sup stable, free of volumetric locking; spec section 2).

pub mod harmonic;
pub mod q9p1;
pub mod quadrature;
pub mod shape;

pub use q9p1::{evaluate, ElementOutput, DISPLACEMENT_DOFS, PRESSURE_DOFS};
