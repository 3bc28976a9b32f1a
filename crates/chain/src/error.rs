//! Errors of array simulations.

/// Why a simulation could not be set up or finished.
#[derive(Debug, thiserror::Error)]
pub enum ChainError {
    /// A parameter is out of range; `name` is the user-facing field.
    #[error("invalid parameter '{name}' = {value}: {why}")]
    InvalidParameter {
        /// field name (as in scenario files and flags)
        name: String,
        /// its value
        value: String,
        /// what is wrong
        why: String,
    },
    /// A tube's gas volume reached zero: the model left its range.
    #[error("tube {tube} collapsed (volume <= 0) at t = {t} s: the shells overlap; reduce the drive or lengthen the tubes")]
    TubeCollapsed {
        /// tube index 0..=N
        tube: usize,
        /// time, s
        t: f64,
    },
    /// The integrator failed. Its message is in this one's, so it is not
    /// also the error's source (a report of the chain would say it twice).
    #[error("integration failed: {0}")]
    Integrator(ode::OdeError),
    /// A landscape could not be oriented (mirrored) for its shell.
    #[error("landscape: {0}")]
    Landscape(landscape::LandscapeError),
}

pub(crate) fn invalid(name: &str, value: impl ToString, why: &str) -> ChainError {
    ChainError::InvalidParameter {
        name: name.to_string(),
        value: value.to_string(),
        why: why.to_string(),
    }
}

impl From<ode::OdeError> for ChainError {
    fn from(e: ode::OdeError) -> Self {
        ChainError::Integrator(e)
    }
}

impl From<landscape::LandscapeError> for ChainError {
    fn from(e: landscape::LandscapeError) -> Self {
        ChainError::Landscape(e)
    }
}
