//! Meridian profiles of the shells (spec section 1).
//!
//! [`single`]: the single shell of spec 1.1, a cubic dome on a flat rim.
//! [`meridian`]: the inner curve behind the mesh ([`InnerCurve`]): that
//! cubic, or a dome given by the user as points of its meridian
//! ([`MeridianTable`]).

pub mod meridian;
pub mod single;

pub use meridian::{CosineDome, InnerCurve, MeridianError, MeridianTable};
pub use single::{ShellProfile, ShellProfileError};
