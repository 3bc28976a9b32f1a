//! Errors of the continuum theory, each naming the offending field or value.

/// Why a theory quantity could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TheoryError {
    /// A parameter is outside its physical range (not finite, not positive, ...).
    #[error("invalid parameter '{name}' = {value}: {why}")]
    InvalidParameter {
        /// the parameter as named in the API (`k`, `ks`, `m`, `h`, `beta`, ...)
        name: &'static str,
        /// its value (SI)
        value: f64,
        /// what is wrong with it
        why: &'static str,
    },
    /// The exact-gas and lattice models need an array force with a
    /// potential and a tube that every kink compresses.
    #[error("landscape {label}: the exact-gas kink does not apply: {why}")]
    NoPotential {
        /// landscape label
        label: String,
        /// what is missing
        why: String,
    },
    /// The input energy is below the least energy that launches a kink.
    #[error(
        "no wave: input energy E_in = {e_in:e} J is below E_min = {e_min:e} J, \
         the least energy a kink carries"
    )]
    BelowEmin {
        /// the requested input energy, J
        e_in: f64,
        /// `E_min = (2 sqrt 2 / 3) H^2 sqrt(k_s k)`, J
        e_min: f64,
    },
    /// A kink speed at or beyond the linear sound speed `c0` (or negative).
    #[error(
        "kink speed c = {c} shells/s is outside [0, c0) with c0 = {c0} shells/s: \
         a kink moves slower than the linear waves"
    )]
    SpeedOutOfRange {
        /// the requested speed, shells/s
        c: f64,
        /// `c0 = sqrt(k/m)`, shells/s
        c0: f64,
    },
    /// The input energy is so large that `c(E_in)` cannot be told from `c0`
    /// in double precision (`E_in / E_min` beyond ~1e7).
    #[error(
        "input energy E_in = {e_in:e} J is {ratio:e} times E_min: the kink speed is \
         indistinguishable from c0 in double precision"
    )]
    EnergyTooLarge {
        /// the requested input energy, J
        e_in: f64,
        /// `E_in / E_min`
        ratio: f64,
    },
    /// The landscape is biased; the kink theory assumes symmetric shells.
    #[error(
        "landscape is asymmetric: energy release U(u_b) - U(u_a) = {release:e} J is more \
         than 1e-4 of the barrier {barrier:e} J; the kink theory assumes symmetric shells \
         (pass allow_asymmetric to fit the symmetric quartic anyway)"
    )]
    Asymmetric {
        /// `U(u_b) - U(u_a)`, J
        release: f64,
        /// `U(barrier) - U(u_a)`, J
        barrier: f64,
    },
    /// The landscape has no usable pair of stable states and barrier.
    #[error("landscape {label} is not bistable: {why}")]
    NotBistable {
        /// the landscape's label
        label: String,
        /// what was found
        why: String,
    },
    /// The requested relative displacement collapses a tube (V <= 0).
    #[error(
        "tube volume V = {volume:e} m^3 <= 0 at relative displacement delta = {delta:e} m: \
         the fit range is too large for this tube"
    )]
    TubeCollapsed {
        /// `u_i - u_{i+1}`, m
        delta: f64,
        /// `V0 + dV(u_{i+1}) - dV(u_i)`, m^3
        volume: f64,
    },
    /// The fit range exceeds the travel between the stable states.
    #[error(
        "fit range delta_max = {delta_max:e} m exceeds 2H = {limit:e} m, the largest \
         neighbour difference with both shells between their stable states"
    )]
    FitRangeTooLarge {
        /// requested `delta_max`, m
        delta_max: f64,
        /// `2H`, m
        limit: f64,
    },
    /// A least-squares fit gave a non-physical result.
    #[error("fit of {what} failed: {why} (value {value:e})")]
    BadFit {
        /// the fitted quantity (`k`, `k_s`)
        what: &'static str,
        /// the offending value
        value: f64,
        /// what is wrong
        why: &'static str,
    },
    /// An iterative numerical method did not converge.
    #[error("{what} did not converge: {why}")]
    NoConvergence {
        /// the method and its purpose
        what: &'static str,
        /// details
        why: String,
    },
}

/// `Ok(value)` if it is finite and `> 0`, else an [`TheoryError::InvalidParameter`].
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, TheoryError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TheoryError::InvalidParameter {
            name,
            value,
            why: "must be finite and > 0",
        })
    }
}

/// `Ok(value)` if it is finite and `>= 0`, else an [`TheoryError::InvalidParameter`].
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, TheoryError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(TheoryError::InvalidParameter {
            name,
            value,
            why: "must be finite and >= 0",
        })
    }
}
