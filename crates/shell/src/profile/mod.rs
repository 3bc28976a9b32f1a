//! Meridian profiles of the shells (spec section 1).
//!
//! [`single`]: the single shell of spec 1.1, a cubic dome on a flat rim.

pub mod single;

pub use single::{ShellProfile, ShellProfileError};
