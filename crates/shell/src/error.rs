//! Errors of the shell crate.

use thiserror::Error;

/// What went wrong, and where.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ShellError {
    /// The reference geometry of an element is invalid.
    #[error("element {element}: invalid reference geometry ({reason})")]
    InvalidElement {
        /// Element index.
        element: usize,
        /// What is wrong.
        reason: String,
    },
    /// The deformation inverted an element (J <= 0 or r <= 0 at a Gauss point).
    #[error("element {element} inverted (J = {jacobian:e} at a Gauss point)")]
    InvertedElement {
        /// Element index.
        element: usize,
        /// Determinant at the offending Gauss point.
        jacobian: f64,
    },
    /// The linear solve failed (singular or non-finite).
    #[error("linear solve failed: {reason}")]
    LinearSolve {
        /// Why.
        reason: String,
    },
    /// Newton's method did not converge.
    #[error("Newton did not converge at load step {step} (prescribed value {target:e}): {reason}")]
    NoConvergence {
        /// Load step index (0-based).
        step: usize,
        /// Prescribed quantity of that step (volume, or mean displacement).
        target: f64,
        /// Why (iterations exhausted, line search failed, ...).
        reason: String,
    },
    /// Invalid input (mesh, settings).
    #[error("invalid input: {0}")]
    InvalidInput(String),
}
