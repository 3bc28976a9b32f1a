//! Hairer's step-size controller and initial-step heuristic, exactly as in `dop853.f`.
//!
//! **Error norm.** With `sk_i = atol_i + rtol * max(|y_old_i|, |y_new_i|)` and the two embedded
//! estimators `e5 = sum_j E5_j k_j`, `e3 = sum_j E3_j k_j` (see `tableau.rs`), summed over the
//! `N` controlled components,
//!
//! ```text
//! err5² = Σ (e5_i / sk_i)²,   err3² = Σ (e3_i / sk_i)²
//! err   = |h| · err5² / sqrt(N · (err5² + 0.01 · err3²))      (denominator 0 → 1)
//! ```
//!
//! **Step-size update** (Lund-stabilised, `expo1 = 1/8 - 0.2 beta`):
//!
//! ```text
//! fac11 = err^expo1
//! fac   = clamp(fac11 / facold^beta / safety, 1/fac_max, 1/fac_min),   h_new = h / fac
//! err <= 1 : accept; facold = max(err, 1e-4); |h_new| <= h_max;
//!            if the previous attempt was rejected, |h_new| <= |h| (no growth after a rejection)
//! err >  1 : reject; h_new = h / min(1/fac_min, fac11 / safety)
//! ```
//!
//! **HINIT** (initial step): with `sk_i = atol_i + rtol |y0_i|`,
//! `dnf = Σ (f0_i/sk_i)²`, `dny = Σ (y0_i/sk_i)²` (sums, not means, as in Hairer's code),
//! `h = 0.01 sqrt(dny/dnf)` (or `1e-6` if either is <= 1e-10), `h = min(h, h_max)`; one explicit
//! Euler step gives `f1 = f(t0 + h, y0 + h f0)` (the extra RHS call), `der2 = |f1 - f0|_sk / h`,
//! `h1 = (0.01 / max(|der2|, sqrt(dnf)))^(1/8)` (or `max(1e-6, 1e-3 |h|)` if that max is
//! <= 1e-15), and finally `h = min(100 |h|, h1, h_max)`.

use crate::{OdeSystem, Options};

/// Hairer's unit roundoff `UROUND` (default of `WORK(1)` in `dop853.f`), used in the
/// step-size-too-small test `0.1 |h| <= |t| * UROUND`.
pub const UROUND: f64 = 2.3e-16;

/// Lower bound of `facold` after an accepted step (Hairer's `1.0D-4`).
const FACOLD_MIN: f64 = 1e-4;

/// Weight of the 3rd-order estimator in the combined error (Hairer's `0.01`).
const ERR3_WEIGHT: f64 = 0.01;

/// Absolute tolerance: one value for all components or one per component (Hairer's `ITOL`).
#[derive(Debug, Clone, Copy)]
pub enum Atol<'a> {
    /// Same absolute tolerance for every component.
    Scalar(f64),
    /// One absolute tolerance per component.
    Vector(&'a [f64]),
}

impl<'a> Atol<'a> {
    /// The absolute tolerance described by `options`.
    pub fn from_options(options: &'a Options) -> Self {
        match &options.atol_vec {
            Some(v) => Atol::Vector(v),
            None => Atol::Scalar(options.atol),
        }
    }

    /// Absolute tolerance of component `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Atol::Scalar(a) => *a,
            Atol::Vector(v) => v[i],
        }
    }
}

/// Combines the squared, scaled 5th- and 3rd-order estimator sums into Hairer's error measure
/// `|h| err5² / sqrt(n (err5² + 0.01 err3²))` over `n` controlled components.
#[inline]
pub fn combine_error(h: f64, err5_sq: f64, err3_sq: f64, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let mut deno = err5_sq + ERR3_WEIGHT * err3_sq;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * err5_sq * (1.0 / (n as f64 * deno)).sqrt()
}

/// Outcome of the error test of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decision {
    /// Accept the step; `h_new` is the raw proposal (before the `h_max` and
    /// no-growth-after-rejection limits, which [`Controller::accepted`] applies).
    Accept {
        /// Proposed next step size.
        h_new: f64,
    },
    /// Reject the step and retry with `h_new`.
    Reject {
        /// Step size for the retry.
        h_new: f64,
    },
}

/// State of Hairer's step-size controller (`FACOLD`, `REJECT` and the derived constants).
#[derive(Debug, Clone)]
pub struct Controller {
    safety: f64,
    facc1: f64,
    facc2: f64,
    expo1: f64,
    beta: f64,
    facold: f64,
    reject: bool,
}

impl Controller {
    /// A fresh controller (`facold = 1e-4`, no previous rejection).
    pub fn new(options: &Options) -> Self {
        Self {
            safety: options.safety,
            facc1: 1.0 / options.fac_min,
            facc2: 1.0 / options.fac_max,
            expo1: 1.0 / 8.0 - options.beta * 0.2,
            beta: options.beta,
            facold: FACOLD_MIN,
            reject: false,
        }
    }

    /// Error test and step-size proposal for a step of size `h` with error measure `err`.
    /// Does not change the controller state (see [`accepted`](Self::accepted),
    /// [`rejected`](Self::rejected)).
    pub fn decide(&self, err: f64, h: f64) -> Decision {
        let fac11 = err.powf(self.expo1);
        let fac = fac11 / self.facold.powf(self.beta);
        let fac = self.facc2.max(self.facc1.min(fac / self.safety));
        let h_new = h / fac;
        if err <= 1.0 {
            Decision::Accept { h_new }
        } else {
            Decision::Reject {
                h_new: h / self.facc1.min(fac11 / self.safety),
            }
        }
    }

    /// Records an accepted step and returns the next step size: the proposal limited to
    /// `h_max` and, right after a rejection, to `|h|`.
    pub fn accepted(&mut self, err: f64, h: f64, h_new: f64, h_max: f64, posneg: f64) -> f64 {
        self.facold = err.max(FACOLD_MIN);
        let mut h_next = h_new;
        if h_next.abs() > h_max {
            h_next = posneg * h_max;
        }
        if self.reject {
            h_next = posneg * h_next.abs().min(h.abs());
        }
        self.reject = false;
        h_next
    }

    /// Records a rejected step (the next accepted step may then not grow).
    pub fn rejected(&mut self) {
        self.reject = true;
    }

    /// Whether the last attempted step was rejected.
    pub fn last_rejected(&self) -> bool {
        self.reject
    }
}

/// Hairer's step-size-too-small test `0.1 |h| <= |t| uround`, plus `h` underflow or NaN.
#[inline]
pub fn step_too_small(t: f64, h: f64) -> bool {
    // written so that a NaN step size also counts as too small
    let resolvable = 0.1 * h.abs() > t.abs() * UROUND;
    !resolvable || h.abs() < f64::MIN_POSITIVE
}

/// Hairer's HINIT: initial step-size guess for an order-8 method (sign = `posneg`).
///
/// `f0 = f(t, y)` must be given; `f1` and `y1` are scratch vectors. Exactly one call of
/// `sys.rhs` is made. Only the first `nc` components enter the norms.
#[allow(clippy::too_many_arguments)]
pub fn hinit<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    f0: &[f64],
    f1: &mut [f64],
    y1: &mut [f64],
    posneg: f64,
    h_max: f64,
    rtol: f64,
    atol: Atol<'_>,
    nc: usize,
) -> f64 {
    const IORD: f64 = 8.0;
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..nc {
        let sk = atol.get(i) + rtol * y[i].abs();
        let q = f0[i] / sk;
        dnf += q * q;
        let q = y[i] / sk;
        dny += q * q;
    }
    let mut h = if dnf <= 1.0e-10 || dny <= 1.0e-10 {
        1.0e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    h = h.abs().copysign(posneg);
    // explicit Euler step
    for ((y1, y), f0) in y1.iter_mut().zip(y).zip(f0) {
        *y1 = y + h * f0;
    }
    sys.rhs(t + h, y1, f1);
    // estimate of the second derivative
    let mut der2 = 0.0;
    for i in 0..nc {
        let sk = atol.get(i) + rtol * y[i].abs();
        let q = (f1[i] - f0[i]) / sk;
        der2 += q * q;
    }
    let der2 = der2.sqrt() / h;
    // h^IORD * max(norm(f0), norm(der2)) = 0.01
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1.0e-15 {
        1.0e-6_f64.max(h.abs() * 1.0e-3)
    } else {
        (0.01 / der12).powf(1.0 / IORD)
    };
    let h = (100.0 * h.abs()).min(h1).min(h_max);
    h.copysign(posneg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_growth_after_rejection() {
        let opts = Options::default();
        let mut c = Controller::new(&opts);
        // tiny error proposes the maximal growth fac_max
        match c.decide(1e-20, 1.0) {
            Decision::Accept { h_new } => assert!((h_new - opts.fac_max).abs() < 1e-12),
            d => panic!("unexpected {d:?}"),
        }
        let Decision::Reject { h_new } = c.decide(10.0, 1.0) else {
            panic!("err > 1 must reject")
        };
        assert!(h_new < 1.0 && h_new >= opts.fac_min - 1e-15);
        c.rejected();
        let Decision::Accept { h_new } = c.decide(1e-20, h_new) else {
            panic!("must accept")
        };
        let h_next = c.accepted(1e-20, 0.5, h_new, f64::INFINITY, 1.0);
        assert_eq!(h_next, 0.5);
        // afterwards growth is allowed again
        let Decision::Accept { h_new } = c.decide(1e-20, 0.5) else {
            panic!("must accept")
        };
        assert!(c.accepted(1e-20, 0.5, h_new, f64::INFINITY, 1.0) > 2.9);
    }

    #[test]
    fn error_combination() {
        // err5² = 4, err3² = 0, n = 1: |h| * 4 / sqrt(4) = 2|h|
        assert!((combine_error(-0.5, 4.0, 0.0, 1) - 1.0).abs() < 1e-15);
        assert_eq!(combine_error(1.0, 0.0, 0.0, 3), 0.0);
    }
}
