//! Isothermal ideal gas in a closed tube (Boyle's law, spec section 4): the
//! shared law of the crate `gas`, which the FE shell and the theory use too.

pub use gas::{energy, gauge_pressure, linear_stiffness};
