//! Errors reported by the integrator.
//!
//! Every failure leaves the caller's state vector at the last accepted point (the time in the
//! error), so a caller may inspect it or restart from it.

use std::fmt;

/// Why an integration (or the construction of an integrator) failed.
#[derive(Debug, Clone, PartialEq)]
pub enum OdeError {
    /// An [`Options`](crate::Options) field (or an argument such as the step count) is out of range.
    InvalidOptions(String),
    /// A vector or system does not have the dimension the integrator was built for.
    DimensionMismatch {
        /// The dimension the integrator was built for.
        expected: usize,
        /// The dimension that was passed.
        got: usize,
    },
    /// The step size fell below what the floating-point resolution of `t` allows
    /// (Hairer's criterion `0.1 |h| <= |t| * uround`), usually because the tolerance cannot be
    /// met or the solution has a singularity.
    StepSizeTooSmall {
        /// Time of the last accepted point.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// More than `max_steps` steps (accepted + rejected) were attempted in one call.
    MaxStepsExceeded {
        /// Time of the last accepted point.
        t: f64,
        /// Number of steps attempted.
        steps: usize,
    },
    /// A NaN or infinity appeared in the state or in the right-hand side and could not be avoided
    /// by reducing the step size.
    NonFinite {
        /// Time of the last accepted (finite) point.
        t: f64,
    },
}

impl fmt::Display for OdeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OdeError::InvalidOptions(msg) => write!(f, "invalid integrator options: {msg}"),
            OdeError::DimensionMismatch { expected, got } => write!(
                f,
                "dimension mismatch: the integrator was built for {expected} components, got {got}"
            ),
            OdeError::StepSizeTooSmall { t, h } => write!(
                f,
                "step size too small at t = {t:e} (h = {h:e}); the tolerance may be unattainable \
                 or the solution may be singular"
            ),
            OdeError::MaxStepsExceeded { t, steps } => write!(
                f,
                "maximum number of steps exceeded at t = {t:e} after {steps} steps"
            ),
            OdeError::NonFinite { t } => write!(
                f,
                "non-finite value (NaN or infinity) in the state or the right-hand side after \
                 t = {t:e}"
            ),
        }
    }
}

impl std::error::Error for OdeError {}
