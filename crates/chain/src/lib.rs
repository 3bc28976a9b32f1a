//! Arrays of bistable shells coupled by air-filled tubes (spec section 4).
//!
//! `N` shells in a tube of radius `R`, separated by segments of length
//! `L_t`. Each shell is a 1-DOF [`landscape::Landscape`]; the air between
//! neighbours is an isothermal ideal gas ([`gas`]); the shells move by
//! `m u'' + beta u' + U'(u) = F` ([`model`]). The array is driven by a
//! prescribed tanh displacement of its first or last shell, or by a pressure
//! pulse in its inlet tube ([`params::Excitation`]); [`simulate()`] integrates
//! it with DOP853 and reports arrival times, wave speed, switched shells and
//! the energy budget ([`result::ChainResult`]).
//!
//! Module map: [`params`] (inputs), [`layout`] (shell/tube indexing),
//! [`gas`] (Boyle's law), [`model`] (right-hand side, energy),
//! [`mod@simulate`] (driver, events, observers), [`result`] (records).

pub mod error;
pub mod gas;
pub mod layout;
pub mod measure;
pub mod model;
pub mod params;
pub mod result;
pub mod simulate;
pub mod testing;

pub use error::ChainError;
pub use params::{
    Coupling, Direction, Excitation, InitialState, MassModel, Orientation, Outlet, Scenario, Shell,
    Solver, Tubes, P_ATM,
};
pub use result::ChainResult;
pub use simulate::{simulate, validate};
