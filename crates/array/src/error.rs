//! Errors of the FE array.

use thiserror::Error;

/// What went wrong.
#[derive(Debug, Error)]
pub enum ArrayError {
    /// Invalid parameters.
    #[error("{0}")]
    Input(String),
    /// The shell FE failed (set-up, or a solve).
    #[error(transparent)]
    Shell(#[from] shell::ShellError),
    /// The run stopped: where and why (the records so far are kept).
    #[error("stopped at t = {time:.6e} s: {reason}")]
    Stopped {
        /// Simulated time reached (s).
        time: f64,
        /// Why.
        reason: String,
    },
}
