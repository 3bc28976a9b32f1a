//! The array resolved by finite elements (issue 18): N full FE double
//! shells ([`shell`]) in a tube, coupled by the air between them (Boyle's
//! law, crate `gas`), integrated in time by the generalized-alpha method
//! of [`shell::dynamics`]. The model the 1-DOF chain (crate `chain`)
//! reduces, and the reference it is judged by.
//!
//! [`build`] lays out the shells and tubes as one problem; [`run`]
//! integrates it under the chain's drives and reports the chain's
//! observables and the energy ledger.

pub mod build;
pub mod error;
pub mod run;

pub use build::{ArrayParams, ArrayShell, FeArray, Template, Tube};
pub use error::ArrayError;
pub use run::{simulate, Ledger, Observer, Outcome, Record, RunParams, Silent};
