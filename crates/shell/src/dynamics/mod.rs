//! Dynamics of FE bodies (spec 3.6): the consistent axisymmetric mass
//! ([`mass`]) and implicit time integration by the generalized-alpha
//! method with adaptive steps ([`alpha`]). The FE array (crate `array`)
//! integrates many shells and their tubes as one [`crate::Problem`].

pub mod alpha;
pub mod mass;
pub mod modes;

pub use alpha::{Coefficients, Damping, DynamicsParams, Integrator, Motion, Step};
pub use mass::{reference_volume, MassMatrix, SparseRows};
pub use modes::{lowest_mode, Mode};
