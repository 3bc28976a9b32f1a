//! Damping of the kink: the energy one shell dissipates as the kink passes,
//! the energy recursion along a damped array, its continuum limit and the
//! number of shells switched before the wave stops (spec section 5).
//!
//! # Energy dissipated by one shell
//! A shell at fixed position `x~` dissipates `beta u_t^2` (W) while the kink
//! `u = H [1 + tanh s]`, `s = (x~ - c t)/w`, passes it. With
//! `u_t = -(c H / w) sech^2 s` and, at fixed `x~`, `dt = -(w/c) ds`:
//!
//! ```text
//! E_damped(c) = integral beta u_t^2 dt
//!             = beta (c H / w)^2 (w / c) integral sech^4 s ds
//!             = (4/3) beta c H^2 / w(c)                                [J]
//! ```
//!
//! (`integral sech^4 s ds = [tanh s - tanh^3 s / 3] = 4/3`). Units: `beta`
//! kg/s, `c/w` 1/s, `H^2` m^2.
//!
//! **Difference from the published text.** The study writes
//! `E_damped = 4 beta c H^2 / w`, three times the integral above (it
//! appears to use `integral sech^4 = 4` instead of `4/3`). We use
//! `(4/3) beta c H^2 / w`, checked by quadrature in the tests; the published
//! form is kept as [`KinkModel::e_damped_published`] for comparison.
//! Every result below that depends on the damping (the stopping distance,
//! the velocity decay) is therefore 3 times longer/slower than with the
//! published formula.
//!
//! With `E(c) = 4 k H^2 / (3 w)` (see [`crate::kink`]),
//! `E_damped = (beta c / k) E(c)`.
//!
//! # Recursion along a damped array
//! The kink reaches shell `i` (0-based, shell 0 is the first free shell)
//! with energy `E_i`, speed `c(E_i)`, and leaves `E_damped(c(E_i))` there:
//!
//! ```text
//! E_0 = E_in,    E_{i+1} = E_i - E_damped(c(E_i)),
//! ```
//!
//! continued while `E_i >= E_min` ([`KinkModel::recursion`]).
//!
//! # Continuum limit
//! `dE/dx~ = -E_damped(c(E))`. Near `E_min` the right-hand side vanishes
//! like `c ~ sqrt(E - E_min)`, so we integrate in the speed instead, with
//! `dE = E'(c) dc`:
//!
//! ```text
//! x~(c) = integral_c^{c_in} E'(c') / E_damped(c') dc'        [shells]
//! N_stop = x~(0) = integral_{E_min}^{E_in} dE / E_damped(c(E))
//!        = integral_0^{c_in} E'(c) / E_damped(c) dc
//! ```
//!
//! whose integrand is regular at `c = 0` (both `E'` and `E_damped` are
//! `O(c)`; the ratio tends to `m/beta`). [`KinkModel::n_stop`] and
//! [`KinkModel::position_of_speed`] evaluate it by adaptive Gauss-Kronrod
//! quadrature; [`KinkModel::speed_at_position`] inverts it.
//!
//! **Closed forms.** With `b = c/c0`, `E = E_min (1 - b^2)^(-1/2)`:
//! `E'(c) = E_min b (1 - b^2)^(-3/2) / c0` and
//! `E_damped = beta c0 b E_min (1 - b^2)^(-1/2) / k`, so
//! `E'/E_damped = (m / beta) / (1 - b^2)` and
//!
//! ```text
//! x~(c)  = (m c0 / beta) [atanh(c_in/c0) - atanh(c/c0)]
//! c(x~)  = c0 tanh(atanh(c_in/c0) - beta x~ / (m c0))      (0 beyond N_stop)
//! N_stop = (m c0 / beta) atanh(c_in / c0)
//! ```
//!
//! For small `c_in/c0`, `atanh b ~ b` and `c_in ~ sqrt 2 c0 sqrt(E_in/E_min - 1)`:
//!
//! ```text
//! N_stop ~ m c_in / beta = sqrt 2 m c0 sqrt(E_in/E_min - 1) / beta
//! ```
//!
//! and the speed falls linearly, `c(x~) ~ c_in - beta x~ / m` (in time,
//! `dc/dt = -(beta/m) c`: the kink slows like a damped mass `m`). With the
//! published `E_damped` all three would be divided by 3.
//!
//! # No damping
//! `beta = 0`: nothing is dissipated, the wave never stops, and
//! [`KinkModel::n_stop`] (and its closed forms) return `f64::INFINITY`,
//! which means exactly that; never NaN. `beta < 0` is an error.

use crate::error::non_negative;
use crate::kink::KinkModel;
use crate::numerics::{brent, integrate};
use crate::TheoryError;
use serde::{Deserialize, Serialize};

/// Relative tolerance of the stopping-distance quadratures.
const QUAD_REL_TOL: f64 = 1e-12;
/// Panel limit of the stopping-distance quadratures.
const QUAD_PANELS: usize = 4000;

/// The kink as it reaches one shell of a damped array.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShellState {
    /// shell index along the array (0 = where `E_in` is given)
    pub index: usize,
    /// energy of the kink arriving there, J
    pub energy: f64,
    /// its speed `c(E)`, shells/s
    pub c: f64,
    /// its width `w(c)`, shells
    pub w: f64,
}

/// The continuum kink at one position of a damped array.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContinuumPoint {
    /// position `x~`, shells, from where `E_in` is given
    pub x: f64,
    /// energy `E(x~)`, J (`E_min` once stopped)
    pub energy: f64,
    /// speed `c(x~)`, shells/s (0 once stopped)
    pub c: f64,
    /// width `w(c)`, shells
    pub w: f64,
}

fn check_beta(beta: f64) -> Result<f64, TheoryError> {
    non_negative("beta", beta)
}

impl KinkModel {
    /// Energy one shell dissipates as the kink passes,
    /// `E_damped = (4/3) beta c H^2 / w(c)` (J), for `beta >= 0` (kg/s) and
    /// `0 <= c < c0` (see the module docs for the derivation).
    pub fn e_damped(&self, c: f64, beta: f64) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        let w = self.width(c)?;
        Ok(4.0 / 3.0 * beta * c * self.h * self.h / w)
    }

    /// The published `4 beta c H^2 / w` (J): three times
    /// [`e_damped`](Self::e_damped). For comparison only.
    pub fn e_damped_published(&self, c: f64, beta: f64) -> Result<f64, TheoryError> {
        Ok(3.0 * self.e_damped(c, beta)?)
    }

    /// `E_damped(c(E))` (J) for a kink of energy `e` (J).
    pub fn e_damped_at_energy(&self, e: f64, beta: f64) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        self.e_damped(self.speed(e)?, beta)
    }

    /// The energy recursion `E_{i+1} = E_i - E_damped(c(E_i))`, `E_0 = e_in`:
    /// the states of the kink at shells `0, 1, ...` while `E_i >= E_min`.
    /// The length is the number of shells the kink reaches (switches). An
    /// empty vector means `e_in < E_min` (no wave); a vector of `n_max`
    /// states means the recursion was cut off there (always for `beta = 0`).
    pub fn recursion(
        &self,
        e_in: f64,
        beta: f64,
        n_max: usize,
    ) -> Result<Vec<ShellState>, TheoryError> {
        let beta = check_beta(beta)?;
        let e_in = non_negative("e_in", e_in)?;
        let e_min = self.e_min();
        let mut out = Vec::new();
        let mut e = e_in;
        while e >= e_min && out.len() < n_max {
            let c = self.speed(e)?;
            let w = self.width(c)?;
            out.push(ShellState {
                index: out.len(),
                energy: e,
                c,
                w,
            });
            e -= self.e_damped(c, beta)?;
        }
        Ok(out)
    }

    /// Integrand `E'(c) / E_damped(c)` (shells per shells/s) of the
    /// continuum stopping distance; regular at `c -> 0` but never
    /// evaluated there by the quadrature.
    fn shells_per_speed(&self, c: f64, beta: f64) -> f64 {
        match (self.energy_slope(c), self.e_damped(c, beta)) {
            (Ok(de), Ok(d)) => de / d,
            _ => f64::NAN,
        }
    }

    /// Continuum distance (shells) over which the kink launched with
    /// `e_in` slows down to speed `c`: `x~(c) = integral_c^{c_in} E'/E_damped dc'`,
    /// by quadrature. `f64::INFINITY` for `beta = 0` and `c < c_in`.
    pub fn position_of_speed(&self, e_in: f64, beta: f64, c: f64) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        let c_in = self.speed(e_in)?;
        if !(c.is_finite() && (0.0..=c_in).contains(&c)) {
            return Err(TheoryError::InvalidParameter {
                name: "c",
                value: c,
                why: "must lie in [0, c(E_in)]: the kink only slows down",
            });
        }
        if c == c_in {
            return Ok(0.0);
        }
        if beta == 0.0 {
            return Ok(f64::INFINITY);
        }
        let q = integrate(
            |c| self.shells_per_speed(c, beta),
            c,
            c_in,
            QUAD_REL_TOL,
            0.0,
            QUAD_PANELS,
        )?;
        Ok(q.value)
    }

    /// Number of shells switched before the wave stops, continuum:
    /// `N_stop = integral_{E_min}^{E_in} dE / E_damped(c(E))`, evaluated in
    /// the speed variable by adaptive quadrature (module docs).
    /// `f64::INFINITY` for `beta = 0` (the wave never stops);
    /// [`TheoryError::BelowEmin`] for `e_in < E_min`; 0 at `e_in = E_min`.
    pub fn n_stop(&self, e_in: f64, beta: f64) -> Result<f64, TheoryError> {
        if self.speed(e_in)? == 0.0 {
            return Ok(0.0);
        }
        self.position_of_speed(e_in, beta, 0.0)
    }

    /// Closed form `N_stop = (m c0 / beta) atanh(c_in / c0)` with the exact
    /// `c_in = c(E_in)` (`f64::INFINITY` for `beta = 0`).
    pub fn n_stop_closed_form(&self, e_in: f64, beta: f64) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        let c_in = self.speed(e_in)?;
        if beta == 0.0 {
            return Ok(if c_in > 0.0 { f64::INFINITY } else { 0.0 });
        }
        let c0 = self.c0();
        Ok(self.m * c0 / beta * (c_in / c0).atanh())
    }

    /// Small-`c` closed form `N_stop ~ m c_in / beta` with
    /// `c_in ~ sqrt 2 c0 sqrt(E_in/E_min - 1)`
    /// ([`speed_small_c`](Self::speed_small_c)); `f64::INFINITY` for
    /// `beta = 0`.
    pub fn n_stop_small_c(&self, e_in: f64, beta: f64) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        let c_in = self.speed_small_c(e_in)?;
        if beta == 0.0 {
            return Ok(if c_in > 0.0 { f64::INFINITY } else { 0.0 });
        }
        Ok(self.m * c_in / beta)
    }

    /// Continuum speed (shells/s) at position `x~ >= 0` (shells) of a kink
    /// launched with `e_in` at `x~ = 0`: the root of
    /// `x~(c) =` [`position_of_speed`](Self::position_of_speed), 0 beyond
    /// `N_stop`, `c_in` everywhere for `beta = 0`.
    pub fn speed_at_position(&self, e_in: f64, beta: f64, x: f64) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        let x = non_negative("x", x)?;
        let c_in = self.speed(e_in)?;
        if beta == 0.0 || x == 0.0 {
            return Ok(c_in);
        }
        let n_stop = self.n_stop(e_in, beta)?;
        if x >= n_stop {
            return Ok(0.0);
        }
        let f = |c: f64| match self.position_of_speed(e_in, beta, c) {
            Ok(p) => p - x,
            Err(_) => f64::NAN,
        };
        brent(f, 0.0, c_in, 1e-13 * c_in)
    }

    /// Closed form `c(x~) = c0 tanh(atanh(c_in/c0) - beta x~ / (m c0))`,
    /// 0 beyond `N_stop` (shells/s).
    pub fn speed_at_position_closed_form(
        &self,
        e_in: f64,
        beta: f64,
        x: f64,
    ) -> Result<f64, TheoryError> {
        let beta = check_beta(beta)?;
        let x = non_negative("x", x)?;
        let c0 = self.c0();
        let arg = (self.speed(e_in)? / c0).atanh() - beta * x / (self.m * c0);
        Ok(c0 * arg.max(0.0).tanh())
    }

    /// The continuum kink at the given positions (shells): speed by
    /// [`speed_at_position`](Self::speed_at_position), energy `E(c)` and
    /// width `w(c)`.
    pub fn continuum_profile(
        &self,
        e_in: f64,
        beta: f64,
        positions: &[f64],
    ) -> Result<Vec<ContinuumPoint>, TheoryError> {
        positions
            .iter()
            .map(|&x| {
                let c = self.speed_at_position(e_in, beta, x)?;
                Ok(ContinuumPoint {
                    x,
                    energy: self.energy(c)?,
                    c,
                    w: self.width(c)?,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    fn model() -> KinkModel {
        KinkModel::new(4000.0, 250.0, 0.03, 0.015).unwrap()
    }

    #[test]
    fn damped_energy_is_a_third_of_the_published_one() {
        let km = model();
        let c = 0.4 * km.c0();
        let d = km.e_damped(c, 0.1).unwrap();
        let w = km.width(c).unwrap();
        assert_relative_eq!(
            d,
            4.0 / 3.0 * 0.1 * c * km.h * km.h / w,
            max_relative = 1e-15
        );
        assert_relative_eq!(km.e_damped_published(c, 0.1).unwrap(), 3.0 * d);
        // E_damped = beta c E / k
        assert_relative_eq!(
            d,
            0.1 * c * km.energy(c).unwrap() / km.k,
            max_relative = 1e-13
        );
        assert_eq!(km.e_damped(c, 0.0).unwrap(), 0.0);
        assert!(matches!(
            km.e_damped(c, -0.1),
            Err(TheoryError::InvalidParameter { name: "beta", .. })
        ));
    }

    #[test]
    fn negative_beta_is_refused_everywhere() {
        let km = model();
        let e = 2.0 * km.e_min();
        assert!(km.recursion(e, -1.0, 10).is_err());
        assert!(km.n_stop(e, -1.0).is_err());
        assert!(km.n_stop_closed_form(e, -1.0).is_err());
        assert!(km.n_stop_small_c(e, -1.0).is_err());
        assert!(km.speed_at_position(e, -1.0, 1.0).is_err());
        assert!(km.n_stop(e, f64::NAN).is_err());
    }

    #[test]
    fn undamped_wave_never_stops() {
        let km = model();
        let e = 1.5 * km.e_min();
        assert_eq!(km.n_stop(e, 0.0).unwrap(), f64::INFINITY);
        assert_eq!(km.n_stop_closed_form(e, 0.0).unwrap(), f64::INFINITY);
        assert_eq!(km.n_stop_small_c(e, 0.0).unwrap(), f64::INFINITY);
        let r = km.recursion(e, 0.0, 50).unwrap();
        assert_eq!(r.len(), 50);
        assert!(r.iter().all(|s| s.energy == e));
        let c_in = km.speed(e).unwrap();
        assert_eq!(km.speed_at_position(e, 0.0, 1e6).unwrap(), c_in);
    }

    #[test]
    fn numerical_n_stop_matches_the_closed_forms() {
        let km = model();
        for beta in [0.01, 0.1, 2.5] {
            for ratio in [1.0001, 1.01, 1.5, 2.0, 10.0] {
                let e = ratio * km.e_min();
                let num = km.n_stop(e, beta).unwrap();
                let exact = km.n_stop_closed_form(e, beta).unwrap();
                assert_relative_eq!(num, exact, max_relative = 1e-10);
            }
        }
        // small-c form: relative error -> 0 as E_in -> E_min, like (E/E_min - 1)
        let mut last = f64::INFINITY;
        for eps in [1e-1, 1e-2, 1e-3, 1e-4] {
            let e = (1.0 + eps) * km.e_min();
            let rel = (km.n_stop_small_c(e, 0.1).unwrap() / km.n_stop(e, 0.1).unwrap() - 1.0).abs();
            assert!(rel < 1.1 * eps, "eps {eps}: {rel}");
            assert!(rel < last);
            last = rel;
        }
        assert_eq!(km.n_stop(km.e_min(), 0.1).unwrap(), 0.0);
        assert!(matches!(
            km.n_stop(0.9 * km.e_min(), 0.1),
            Err(TheoryError::BelowEmin { .. })
        ));
    }

    #[test]
    fn recursion_agrees_with_the_continuum_for_small_beta() {
        let km = model();
        // the recursion is a forward-Euler step of one shell: its error in
        // N_stop shrinks with beta (~2.3 % at beta = 0.1, E_in = 2 E_min)
        let mut errors = Vec::new();
        for (ratio, beta) in [
            (2.0, 0.1),
            (2.0, 0.05),
            (2.0, 0.025),
            (2.0, 0.0125),
            (1.05, 0.01),
        ] {
            let e = ratio * km.e_min();
            let r = km.recursion(e, beta, 1_000_000).unwrap();
            let n = km.n_stop(e, beta).unwrap();
            let rel = (r.len() as f64 - n).abs() / n;
            assert!(
                rel < 0.03,
                "E/Emin {ratio}, beta {beta}: {} vs {n}",
                r.len()
            );
            errors.push(rel);
            // states are consecutive, energies decrease and stay >= E_min
            for (i, s) in r.iter().enumerate() {
                assert_eq!(s.index, i);
                assert!(s.energy >= km.e_min());
            }
            assert!(r.windows(2).all(|p| p[1].energy < p[0].energy));
            // speeds along the way follow the continuum c(x)
            let c_in = r[0].c;
            for s in r.iter().step_by(r.len() / 7) {
                let c = km
                    .speed_at_position_closed_form(e, beta, s.index as f64)
                    .unwrap();
                assert!((s.c - c).abs() < 0.03 * c_in, "{} vs {c}", s.c);
            }
        }
        assert!(errors[3] < errors[0] / 4.0, "{errors:?}");
        assert!(errors[4] < 0.01, "{errors:?}");
        assert!(km.recursion(0.5 * km.e_min(), 0.1, 10).unwrap().is_empty());
    }

    #[test]
    fn continuum_profile_matches_its_closed_form() {
        let km = model();
        let (e, beta) = (2.0 * km.e_min(), 0.5);
        let n = km.n_stop(e, beta).unwrap();
        let xs: Vec<f64> = (0..12).map(|i| i as f64 * n / 10.0).collect();
        let prof = km.continuum_profile(e, beta, &xs).unwrap();
        for p in &prof {
            let c = km.speed_at_position_closed_form(e, beta, p.x).unwrap();
            assert!(
                (p.c - c).abs() < 1e-9 * km.c0(),
                "x {}: {} vs {c}",
                p.x,
                p.c
            );
            assert_relative_eq!(p.energy, km.energy(p.c).unwrap());
        }
        assert_eq!(prof[11].c, 0.0);
        assert_relative_eq!(prof[11].energy, km.e_min());
        assert_relative_eq!(prof[11].w, km.width_at_rest());
        // position_of_speed and speed_at_position are inverse
        let c = 0.3 * km.c0();
        let x = km.position_of_speed(e, beta, c).unwrap();
        assert_relative_eq!(
            km.speed_at_position(e, beta, x).unwrap(),
            c,
            max_relative = 1e-9
        );
    }
}
