//! Event location: roots of event functions `g_k(t, y(t))` along the solution.
//!
//! **Detection.** After every accepted step each event function is evaluated once at the new
//! point (values at the step start are cached from the previous step, never re-evaluated).
//! For each event the integrator keeps the sign `σ_k` of the most recent *non-zero* value.
//! A crossing is detected in the step `(t_old, t_new]` when `g_k(t_new)` is non-zero with the
//! sign opposite to `σ_k`; it is *rising* when `σ_k < 0` ("rising" and "falling" refer to the
//! direction of integration). Only crossings allowed by [`EventFunctions::direction`] are
//! reported, but `σ_k` follows every sign change.
//!
//! **Exact zeros (the rule that never reports a crossing twice).** A value that is exactly `0`
//! does not change `σ_k`: "touching" zero and returning is not a crossing, and a crossing
//! through an exact zero at a step end `t*` is reported once, with time `t*`, in the step where
//! the value on the far side appears. A value of exactly 0 at the initial time only leaves
//! `σ_k` undefined (the first non-zero value sets it), so an event sitting exactly at `t0` — a
//! restart at an event — is not reported. Special case: an exact zero at `t_end` reached from a
//! non-zero sign is reported at `t_end` (there is no later step to confirm it).
//!
//! **Refinement.** Only for detected crossings is the dense output computed, and the root of
//! `t ↦ g_k(t, dense(t))` (for an event declared through [`EventFunctions::component`]:
//! `t ↦ dense_i(t) - level`, component `i` alone) on `[t_old, t_new]` is refined by the
//! Illinois variant of regula falsi (with bisection safeguards) until the bracket is narrower than
//! `1e-12 · max(|t_old|, |t_new|, |h|) + 1e-300`. The reported time is the bracket end on the
//! *far* side of the crossing, so `g_k` evaluated at the reported time and state already has
//! the new sign (or is 0): restarting the integration there does not detect the same crossing
//! again.
//!
//! Two sign changes of one event function inside a single step cancel and are not seen; limit
//! `h_max` if event functions oscillate faster than the solution.

/// Which sign changes of an event function are reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to positive (in the direction of integration).
    Rising,
    /// From positive to negative.
    Falling,
    /// Both.
    Either,
}

impl Direction {
    /// Whether a crossing with the given orientation is reported.
    pub fn allows(self, rising: bool) -> bool {
        match self {
            Direction::Rising => rising,
            Direction::Falling => !rising,
            Direction::Either => true,
        }
    }
}

/// A set of `count()` scalar event functions `g_k(t, y)`.
pub trait EventFunctions {
    /// Number of event functions.
    fn count(&self) -> usize;

    /// Value of event function `k` at `(t, y)`.
    fn eval(&mut self, k: usize, t: f64, y: &[f64]) -> f64;

    /// Which crossings of event `k` are reported (default: both).
    fn direction(&self, k: usize) -> Direction {
        let _ = k;
        Direction::Either
    }

    /// Whether the integration stops at a crossing of event `k` (default: no).
    fn terminal(&self, k: usize) -> bool {
        let _ = k;
        false
    }

    /// Declares event `k` to be a threshold on one component (default: `None`, a generic
    /// event function).
    ///
    /// `Some((i, level))` declares that `g_k(t, y) = y[i] - level` exactly, for every `t` and
    /// `y`. The integrator then never calls [`eval`](Self::eval) for event `k`: it takes the
    /// values at the step ends from the state directly and refines a crossing on component `i`
    /// of the dense output alone (eight coefficients and an O(1) polynomial per iteration,
    /// instead of the dense output of the whole state). Since the values are computed as
    /// `y[i] - level` with the same dense output, the located times, the detected crossings and
    /// all statistics are identical to those of an `eval` that returns `y[i] - level`.
    ///
    /// Queried once per event at the start of every [`integrate`](crate::Dop853::integrate)
    /// call (the declaration holds for the whole call). A component index `i` outside the
    /// system is an [`OdeError::InvalidOptions`](crate::OdeError::InvalidOptions).
    ///
    /// ```
    /// use ode::{Direction, EventFunctions};
    ///
    /// /// `y[k] - level[k]` for each `k`: arrival of a front at component `k`.
    /// struct Arrivals {
    ///     level: Vec<f64>,
    /// }
    ///
    /// impl EventFunctions for Arrivals {
    ///     fn count(&self) -> usize {
    ///         self.level.len()
    ///     }
    ///     fn eval(&mut self, k: usize, _t: f64, y: &[f64]) -> f64 {
    ///         y[k] - self.level[k]
    ///     }
    ///     fn direction(&self, _k: usize) -> Direction {
    ///         Direction::Rising
    ///     }
    ///     fn component(&self, k: usize) -> Option<(usize, f64)> {
    ///         Some((k, self.level[k]))
    ///     }
    /// }
    /// # let a = Arrivals { level: vec![0.5] };
    /// # assert_eq!(a.component(0), Some((0, 0.5)));
    /// ```
    fn component(&self, k: usize) -> Option<(usize, f64)> {
        let _ = k;
        None
    }
}

impl<E: EventFunctions + ?Sized> EventFunctions for &mut E {
    fn count(&self) -> usize {
        (**self).count()
    }
    fn eval(&mut self, k: usize, t: f64, y: &[f64]) -> f64 {
        (**self).eval(k, t, y)
    }
    fn direction(&self, k: usize) -> Direction {
        (**self).direction(k)
    }
    fn terminal(&self, k: usize) -> bool {
        (**self).terminal(k)
    }
    fn component(&self, k: usize) -> Option<(usize, f64)> {
        (**self).component(k)
    }
}

/// No event functions.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoEvents;

impl EventFunctions for NoEvents {
    fn count(&self) -> usize {
        0
    }
    fn eval(&mut self, _k: usize, _t: f64, _y: &[f64]) -> f64 {
        0.0
    }
}

/// A single event function given by a closure `g(t, y)`.
#[derive(Debug, Clone)]
pub struct FnEvent<G> {
    g: G,
    direction: Direction,
    terminal: bool,
}

impl<G: FnMut(f64, &[f64]) -> f64> FnEvent<G> {
    /// Event `g(t, y) = 0` with the given direction filter and terminal flag.
    pub fn new(g: G, direction: Direction, terminal: bool) -> Self {
        Self {
            g,
            direction,
            terminal,
        }
    }
}

impl<G: FnMut(f64, &[f64]) -> f64> EventFunctions for FnEvent<G> {
    fn count(&self) -> usize {
        1
    }
    fn eval(&mut self, _k: usize, t: f64, y: &[f64]) -> f64 {
        (self.g)(t, y)
    }
    fn direction(&self, _k: usize) -> Direction {
        self.direction
    }
    fn terminal(&self, _k: usize) -> bool {
        self.terminal
    }
}

/// One located crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit {
    /// Index of the event function.
    pub index: usize,
    /// Time of the crossing.
    pub t: f64,
    /// Whether the function went from negative to positive (in the direction of integration).
    pub rising: bool,
}

/// Relative bracket width at which root refinement stops.
pub const EVENT_RTOL: f64 = 1e-12;

/// Absolute floor added to the bracket tolerance (only matters for `t` and `h` near 0).
pub const EVENT_ATOL: f64 = 1e-300;

/// Maximal number of refinement iterations (never reached in practice).
const MAX_ITER: usize = 200;

/// Fraction of the tolerance by which trial points are kept away from the bracket ends.
const NUDGE: f64 = 0.1;

/// After this many iterations the refinement switches to pure bisection.
const BISECT_AFTER: usize = 60;

/// Bracket tolerance for a crossing in the step `[t_old, t_new]` of size `h`.
pub(crate) fn root_tolerance(t_old: f64, t_new: f64, h: f64) -> f64 {
    EVENT_RTOL * t_old.abs().max(t_new.abs()).max(h.abs()) + EVENT_ATOL
}

/// Sign of `g` as -1, 0 or +1 (NaN counts as 0: no information).
#[inline]
pub(crate) fn sign_of(g: f64) -> i8 {
    if g > 0.0 {
        1
    } else if g < 0.0 {
        -1
    } else {
        0
    }
}

/// Illinois refinement of a root of `f` bracketed by `(a, fa)` (old side, `fa != 0`) and
/// `(b, fb)` (other sign). Returns a time on the far side of the root (where `f` has the sign
/// of `fb` or is zero) within `tol` of the near side.
pub(crate) fn locate_root<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
    tol: f64,
) -> f64 {
    if fb == 0.0 {
        return b;
    }
    let old_sign = sign_of(fa);
    let mut side = 0i8;
    for iter in 0..MAX_ITER {
        let width = (b - a).abs();
        if width <= tol {
            break;
        }
        let dir = (b - a).signum();
        let lo = a.min(b);
        let hi = a.max(b);
        let mut c = if iter < BISECT_AFTER {
            b - fb * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        if !(c > lo && c < hi) {
            c = 0.5 * (a + b);
        }
        // keep c at least NUDGE * tol inside the bracket: once the secant iterate has
        // converged on one side, the next point lands just across the root and the bracket
        // collapses below tol, with the far end within about NUDGE * tol of the root
        let delta = NUDGE * tol;
        if (c - a).abs() < delta {
            c = a + dir * delta;
        } else if (b - c).abs() < delta {
            c = b - dir * delta;
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if sign_of(fc) == old_sign {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_roots_on_the_far_side() {
        let mut calls = 0;
        let tol = 1e-14;
        let r = locate_root(
            |t: f64| {
                calls += 1;
                t.cos()
            },
            1.0,
            1f64.cos(),
            2.0,
            2f64.cos(),
            tol,
        );
        assert!((r - std::f64::consts::FRAC_PI_2).abs() <= 2.0 * tol);
        assert!(r.cos() <= 0.0, "must be on the far side");
        assert!(calls < 20, "{calls} iterations");
        // backward bracket, function with a flat side
        let f = |t: f64| (t - 0.3).powi(3);
        let r = locate_root(f, 1.0, f(1.0), -1.0, f(-1.0), tol);
        assert!((r - 0.3).abs() <= 1e-13 && f(r) <= 0.0);
    }
}
