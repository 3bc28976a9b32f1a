//! Tolerances and step-size-control parameters of [`Dop853`](crate::Dop853).
//!
//! The local error of a step is measured component-wise against the scale
//!
//! ```text
//! sk_i = atol_i + rtol * max(|y_old_i|, |y_new_i|)
//! ```
//!
//! and a step is accepted when the scaled error norm (see `controller.rs`) is at most 1.
//! The step-size factor is kept within `[fac_min, fac_max]` (Hairer's `FAC1`, `FAC2`).

use crate::OdeError;

/// Integrator options. Defaults follow Hairer's `dop853.f` except for the tolerances and the
/// step limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance (same for every component).
    pub rtol: f64,
    /// Absolute tolerance used for every component unless `atol_vec` is given. Must be positive.
    pub atol: f64,
    /// Per-component absolute tolerances (length = dimension); overrides `atol` when set.
    pub atol_vec: Option<Vec<f64>>,
    /// Initial step size (magnitude); `None` = Hairer's HINIT heuristic (one extra RHS call).
    pub h0: Option<f64>,
    /// Maximal step size (magnitude); `None` = the length of the integration interval.
    pub h_max: Option<f64>,
    /// Maximal number of attempted steps (accepted + rejected) per `integrate` call.
    pub max_steps: usize,
    /// Safety factor of the step-size prediction (Hairer's `SAFE`), in (1e-4, 1).
    pub safety: f64,
    /// Smallest allowed ratio h_new / h (Hairer's `FAC1`), in (0, 1].
    pub fac_min: f64,
    /// Largest allowed ratio h_new / h (Hairer's `FAC2`), at least 1.
    pub fac_max: f64,
    /// Lund stabilisation exponent of the PI controller (Hairer's `BETA`), in [0, 0.2].
    pub beta: f64,
    /// Only the first `n` components enter the error norm and HINIT; the others (e.g.
    /// quadratures) are integrated with the same weights but not error-controlled.
    /// `None` = all components.
    pub controlled_dim: Option<usize>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            atol_vec: None,
            h0: None,
            h_max: None,
            max_steps: 10_000_000,
            safety: 0.9,
            fac_min: 0.333,
            fac_max: 6.0,
            beta: 0.0,
            controlled_dim: None,
        }
    }
}

fn invalid(msg: String) -> Result<(), OdeError> {
    Err(OdeError::InvalidOptions(msg))
}

impl Options {
    /// Options with the given relative and absolute tolerances, defaults elsewhere.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    /// Checks every field that can be checked without knowing the system dimension.
    pub fn validate(&self) -> Result<(), OdeError> {
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return invalid(format!("rtol must be finite and >= 0, got {}", self.rtol));
        }
        match &self.atol_vec {
            None => {
                if !(self.atol.is_finite() && self.atol > 0.0) {
                    return invalid(format!(
                        "atol must be finite and > 0 (pure relative control is not supported: \
                         the error scale would vanish where the solution is zero), got {}",
                        self.atol
                    ));
                }
            }
            Some(v) => {
                if v.is_empty() {
                    return invalid("atol_vec must not be empty".into());
                }
                if let Some((i, a)) = v
                    .iter()
                    .enumerate()
                    .find(|(_, a)| !(a.is_finite() && **a > 0.0))
                {
                    return invalid(format!("atol_vec[{i}] must be finite and > 0, got {a}"));
                }
            }
        }
        if let Some(h0) = self.h0 {
            if !(h0.is_finite() && h0 > 0.0) {
                return invalid(format!("h0 must be finite and > 0, got {h0}"));
            }
        }
        if let Some(h_max) = self.h_max {
            if h_max.is_nan() || h_max <= 0.0 {
                return invalid(format!("h_max must be > 0, got {h_max}"));
            }
        }
        if self.max_steps == 0 {
            return invalid("max_steps must be at least 1".into());
        }
        if !(self.safety > 1e-4 && self.safety < 1.0) {
            return invalid(format!("safety must lie in (1e-4, 1), got {}", self.safety));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return invalid(format!("fac_min must lie in (0, 1], got {}", self.fac_min));
        }
        if !(self.fac_max >= 1.0 && self.fac_max.is_finite()) {
            return invalid(format!(
                "fac_max must be finite and >= 1, got {}",
                self.fac_max
            ));
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return invalid(format!("beta must lie in [0, 0.2], got {}", self.beta));
        }
        if self.controlled_dim == Some(0) {
            return invalid("controlled_dim must be at least 1".into());
        }
        Ok(())
    }

    /// [`validate`](Options::validate) plus the checks that need the system dimension.
    pub fn validate_for_dim(&self, dim: usize) -> Result<(), OdeError> {
        if dim == 0 {
            return invalid("the system dimension must be at least 1".into());
        }
        self.validate()?;
        if let Some(v) = &self.atol_vec {
            if v.len() != dim {
                return invalid(format!(
                    "atol_vec has {} entries but the system has {dim} components",
                    v.len()
                ));
            }
        }
        if let Some(nc) = self.controlled_dim {
            if nc > dim {
                return invalid(format!(
                    "controlled_dim = {nc} exceeds the system dimension {dim}"
                ));
            }
        }
        Ok(())
    }

    /// Absolute tolerance of component `i`.
    #[inline]
    pub fn atol_of(&self, i: usize) -> f64 {
        match &self.atol_vec {
            Some(v) => v[i],
            None => self.atol,
        }
    }
}
