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
    /// A continuation in a parameter (flattening, thickness, injection, a
    /// contact ramp) could not go on: where it got to, and why.
    #[error("{what} stalled {reason}")]
    Stalled {
        /// What was being continued.
        what: String,
        /// Where it stopped and the last failure.
        reason: String,
    },
    /// A state the analysis looks for (a stable state, a saddle, the
    /// inverted state) was not found.
    #[error("{what} not found: {reason}")]
    NotFound {
        /// What was looked for.
        what: String,
        /// Where it was looked for.
        reason: String,
    },
    /// Invalid input (mesh, settings).
    #[error("invalid input: {0}")]
    InvalidInput(String),
}
